//! Project tasks: `cargo xtask test` runs every test.

use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    match task.as_str() {
        "test" => test(),
        _ => {
            eprintln!("usage: cargo xtask test");
            ExitCode::FAILURE
        }
    }
}

/// All tests: the Rust workspace in the release profile.
fn test() -> ExitCode {
    let ok = Command::new(env!("CARGO"))
        .args(["test", "--workspace", "--release"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
