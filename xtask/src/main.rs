//! Project tasks.
//!
//! - `cargo xtask fmu`: builds `biofish-fmu` in release and packages `target/fmu/BioFish.fmu`,
//!   and compiles the C FMU of `examples/cosim/current_model/` into `target/fmu/CurrentModel.fmu`;
//! - `cargo xtask test`: every test (the FMU, the Rust workspace in release, the Python importer tests);
//! - `cargo xtask model-description`: regenerates `modelDescription/modelDescription.xml`;
//! - `cargo xtask docs`: regenerates the variable tables of `docs/fmu.md` and `README.md`,
//!   the output table of `docs/outputs.md` and the `biofish.State` class of `lua/types/biofish.lua`.

#![forbid(unsafe_code)]

mod c_fmu;
mod package;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "fmu" => package::fmu().and_then(|path| {
            println!("wrote {}", path.display());
            c_fmu::current_model().map(|path| println!("wrote {}", path.display()))
        }),
        "test" => test(),
        "model-description" => package::write_model_description(),
        "docs" => package::write_docs(),
        _ => Err("usage: cargo xtask fmu | test | model-description | docs".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {task}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// The cargo target directory.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

/// Runs a command with inherited output; an error unless it succeeds.
pub fn run(cmd: &mut Command) -> Result<(), String> {
    eprintln!("xtask: running {cmd:?}");
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {cmd:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{cmd:?} failed: {status}"))
    }
}

/// All tests: package the FMU, the Rust workspace in the release profile,
/// then the Python importer tests. Fails on the first failure.
fn test() -> Result<(), String> {
    let fmu = package::fmu()?;
    let current = c_fmu::current_model()?;
    // `cargo test --workspace` also builds the binaries, `biofish-cosim`
    // included, into target/release/ (the Python tests run it from there).
    run(Command::new(env!("CARGO"))
        .current_dir(root())
        .args(["test", "--workspace", "--release"])
        .env("BIOFISH_FMU", &fmu)
        .env("BIOFISH_CURRENT_FMU", &current)
        .env("BIOFISH_REQUIRE_FMU", "1"))?;
    let venv = root().join(".venv/bin/python");
    let python = if venv.exists() {
        venv
    } else {
        PathBuf::from("python3")
    };
    run(Command::new(python)
        .current_dir(root())
        .args(["-m", "pytest", "tests/python", "-ra"])
        .env("BIOFISH_FMU", &fmu)
        .env("BIOFISH_CURRENT_FMU", &current)
        .env("BIOFISH_BIN", target_dir().join("release/biofish")))
}
