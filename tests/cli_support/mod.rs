//! Running the `biofish` binary from the CLI tests.

use std::process::{Command, Output};

/// Runs `biofish` with `args` and returns what it printed and its status.
pub fn biofish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biofish"))
        .args(args)
        .output()
        .expect("biofish runs")
}
