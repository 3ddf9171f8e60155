//! `biofish cosim SYSTEM.lua [--out DIR] [--export-ssp SYSTEM.ssp]`: runs the
//! co-simulation master, the `biofish-cosim` executable beside this one,
//! with the arguments passed through (docs/cosim.md). The master is its own
//! crate (`cosim/`) because its FMU importer needs libclang to build, and
//! `biofish` must build without it.

use std::ffi::OsString;
use std::process::{Command, ExitCode};

#[derive(clap::Args)]
#[command(disable_help_flag = true)]
pub struct Args {
    /// Arguments of `biofish-cosim` (`SYSTEM.lua [--out DIR] [--export-ssp FILE] [--quiet]`; `--help` for all).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    pub args: Vec<OsString>,
}

/// The name of the master's executable.
const MASTER: &str = "biofish-cosim";

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let exe = std::env::current_exe()?;
    let dir = exe
        .parent()
        .ok_or("the biofish executable has no directory")?;
    let master = dir.join(format!("{MASTER}{}", std::env::consts::EXE_SUFFIX));
    if !master.is_file() {
        return Err(format!(
            "the co-simulation master {} is not built: run `cargo build --release -p biofish-cosim` \
             (it needs libclang, e.g. the Debian/Ubuntu package libclang-dev, to build its FMU importer)",
            master.display()
        )
        .into());
    }
    let status = Command::new(&master)
        .args(&args.args)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", master.display()))?;
    Ok(match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(c) => ExitCode::from(u8::try_from(c).unwrap_or(1)),
        None => ExitCode::FAILURE,
    })
}
