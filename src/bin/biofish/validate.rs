//! Not available in this build yet.

use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum Case {}

pub fn run(case: Case) -> Result<ExitCode, Box<dyn std::error::Error>> {
    match case {}
}
