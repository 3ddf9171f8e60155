//! Shared helpers: the packaged FMUs and running a system given as text.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use biofish_cosim::{load_text, CosimError, Options, Outcome};

fn packaged(var: &str, file: &str) -> PathBuf {
    let path = std::env::var_os(var).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../target/fmu")
            .join(file)
    });
    assert!(
        path.is_file(),
        "{} is missing: run `cargo xtask fmu` (or `cargo xtask test`, which packages it)",
        path.display()
    );
    path
}

/// `target/fmu/CurrentModel.fmu` (or `$BIOFISH_CURRENT_FMU`).
pub fn current_fmu() -> String {
    packaged("BIOFISH_CURRENT_FMU", "CurrentModel.fmu")
        .display()
        .to_string()
}

/// `target/fmu/BioFish.fmu` (or `$BIOFISH_FMU`).
pub fn biofish_fmu() -> String {
    packaged("BIOFISH_FMU", "BioFish.fmu").display().to_string()
}

/// Evaluates `text` as `system.lua` in `dir`.
pub fn load(text: &str, dir: &Path) -> Result<biofish_cosim::system::Loaded, CosimError> {
    load_text("system.lua", text, dir)
}

/// Runs `text` with output into `dir`.
pub fn run(text: &str, dir: &Path) -> Result<Outcome, CosimError> {
    run_with(text, dir, None)
}

/// Runs `text` with output into `dir` and snapshots every `snapshots` s.
pub fn run_with(text: &str, dir: &Path, snapshots: Option<f64>) -> Result<Outcome, CosimError> {
    let loaded = load(text, dir)?;
    biofish_cosim::run(
        loaded,
        &Options {
            out: dir.to_path_buf(),
            progress: false,
            snapshots,
        },
    )
}

/// The columns of `dir/results.csv`: header and rows of numbers.
pub fn csv(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The error message of a failed run or load.
pub fn message<T: std::fmt::Debug>(r: Result<T, CosimError>) -> String {
    r.expect_err("expected an error").to_string()
}
