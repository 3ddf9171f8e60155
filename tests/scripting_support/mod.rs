//! Shared helpers of the scripting tests: temporary script folders and
//! synthetic vehicle states.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use biofish::coupling::Outputs;
use biofish::scripting::{Limits, Mission, MissionSource, ModuleRoot, Pilot, ScriptError};

/// The repository's `lua/` folder.
pub fn lua_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("lua")
}

/// A fresh, empty folder under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `files` (path relative to `dir`, text) and returns `dir`.
pub fn write_files(dir: &Path, files: &[(&str, &str)]) -> PathBuf {
    for (rel, text) in files {
        let path = dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir.to_path_buf()
}

/// Loads `mission.lua` from `dir`, with `dir` then the shipped `lua/` as roots.
pub fn load(dir: &Path, limits: Limits) -> Result<(Mission, Pilot), ScriptError> {
    Pilot::load_with(
        MissionSource::File(dir.join("mission.lua")),
        vec![
            ModuleRoot::Dir(dir.to_path_buf()),
            ModuleRoot::Dir(lua_dir()),
        ],
        limits,
    )
}

/// Writes a mission whose body is `mission_table` and loads it.
pub fn load_mission(tag: &str, mission_table: &str) -> (Mission, Pilot) {
    let dir = temp_dir(tag);
    write_files(&dir, &[("mission.lua", mission_table)]);
    load(&dir, Limits::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// A vehicle at (x, y) swimming along `course` at `speed`, body aligned with it.
pub fn state(t: f64, x: f64, y: f64, course: f64, speed: f64) -> Outputs {
    Outputs {
        t,
        x,
        y,
        theta: course,
        u: speed,
        v: 0.0,
        speed,
        ..Outputs::default()
    }
}
