//! Packaging of `target/fmu/CurrentModel.fmu`, the plain-C FMU of
//! `examples/cosim/current_model/`, compiled with the system's C compiler.

use std::fs;
use std::path::PathBuf;
use std::process::Command;

use crate::package::start_archive;
use crate::{root, run, target_dir};

const SOURCE_DIR: &str = "examples/cosim/current_model";

/// Compiles `current_model.c` (`$CC`, else `gcc`) and writes
/// `target/fmu/CurrentModel.fmu`; returns its path.
pub fn current_model() -> Result<PathBuf, String> {
    let src = root().join(SOURCE_DIR);
    let build = target_dir().join("c_fmu");
    fs::create_dir_all(&build).map_err(|e| format!("{}: {e}", build.display()))?;
    let so = build.join("CurrentModel.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "gcc".into());
    run(Command::new(&cc)
        .args([
            "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-fPIC", "-shared",
        ])
        .arg("-I")
        .arg(src.join("include"))
        .arg(src.join("current_model.c"))
        .arg("-o")
        .arg(&so)
        .arg("-lm"))
    .map_err(|e| format!("{e} (the C FMU needs a C compiler: set CC or install gcc)"))?;
    let xml = fs::read(src.join("modelDescription.xml")).map_err(|e| e.to_string())?;
    let out_dir = target_dir().join("fmu");
    fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let path = out_dir.join("CurrentModel.fmu");
    let (zip, _) = start_archive(&path, &xml, &so, "CurrentModel")?;
    zip.finish().map_err(|e| e.to_string())?;
    Ok(path)
}
