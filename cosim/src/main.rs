//! `biofish-cosim SYSTEM.lua [--out DIR]`: runs a system of FMUs;
//! `biofish-cosim --export-ssp SYSTEM.ssp SYSTEM.lua`: writes it as an SSP package.

#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

/// A Lua-scripted FMI 2.0 Co-Simulation master (docs/cosim.md).
#[derive(Parser)]
#[command(name = "biofish cosim", version)]
struct Cli {
    /// The system file (a Lua table).
    system: PathBuf,
    /// Output directory (results.csv, plots, summary.json).
    #[arg(long, default_value = "cosim-out")]
    out: PathBuf,
    /// Write the system as an SSP 1.0 package instead of running it.
    #[arg(long, value_name = "SYSTEM.ssp")]
    export_ssp: Option<PathBuf>,
    /// Override the system file's stop time, s.
    #[arg(long, value_name = "T")]
    stop: Option<f64>,
    /// Snapshots of every BioFish.fmu instance every EVERY s, into OUT/<instance>.snapshots.jsonl.
    #[arg(long, value_name = "EVERY")]
    snapshots: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = (|| -> Result<(), biofish_cosim::CosimError> {
        let mut loaded = biofish_cosim::load(&cli.system)?;
        if let Some(stop) = cli.stop {
            loaded.system.set_stop(stop)?;
        }
        if let Some(ssp) = &cli.export_ssp {
            for warning in biofish_cosim::ssp::export(loaded, ssp)? {
                eprintln!("warning: {warning}");
            }
            println!("wrote {}", ssp.display());
            return Ok(());
        }
        let opts = biofish_cosim::Options {
            out: cli.out.clone(),
            progress: !cli.quiet,
            snapshots: cli.snapshots,
        };
        let outcome = biofish_cosim::run(loaded, &opts)?;
        println!(
            "{}: {} steps to t = {} s{}{}; results in {}",
            cli.system.display(),
            outcome.steps,
            outcome.end_time,
            if outcome.retries.is_empty() {
                String::new()
            } else {
                format!(", {} rollbacks", outcome.retries.len())
            },
            outcome
                .stopped
                .map(|r| format!(", stopped: {r}"))
                .unwrap_or_default(),
            cli.out.display()
        );
        Ok(())
    })();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("biofish cosim: {e}");
            ExitCode::FAILURE
        }
    }
}
