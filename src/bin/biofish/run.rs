//! Not available in this build yet.

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    Err("this subcommand is not available in this build yet".into())
}

pub fn run_default() -> Result<ExitCode, Box<dyn std::error::Error>> {
    run(Args {})
}
