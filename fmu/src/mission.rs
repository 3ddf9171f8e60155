//! A Lua mission driving the spine inside the FMU (`mission_script`).
//!
//! When `mission_script` is set, the script's guidance commands the spine and the
//! `joint_angle` inputs are ignored. The path is `resources/`-relative unless
//! absolute; `require` finds modules in `resources/lua/`, beside the mission, and
//! among the modules built into the binary. The FMU's parameters define the
//! vehicle: the mission contributes waypoints, sample time and guidance; its
//! `duration` and vehicle overrides are not used (the importer's experiment and
//! the FMU's parameters rule). The script sees simulation time, which is 0 at the
//! experiment's start time; its `sample_time` may not be shorter than `dt`. A
//! script that fails is disabled (logged,
//! fmi2Warning from the step in which it failed) and the vehicle continues on
//! the straight, zero-deflection command.

use std::path::{Path, PathBuf};

use biofish::outputs::Progress;
use biofish::scripting::{Limits, Mission, MissionSource, ModuleRoot, Pilot};

use crate::error::FmuError;

/// The mission's progress for the output variables (`None` without a mission:
/// the mission outputs then read 0).
pub fn progress(pilot: Option<&Pilot>) -> Option<Progress> {
    pilot.map(Pilot::progress)
}

/// Where the mission file is: an absolute path, or relative to `resources/`.
pub fn resolve(script: &str, resources: Option<&Path>) -> Result<PathBuf, FmuError> {
    let path = Path::new(script);
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(path)),
        None => Err(FmuError::Mission {
            script: script.into(),
            message: "the path is relative, but the importer gave no resource location".into(),
        }),
    }
}

/// Loads the mission's pilot for an FMU stepping internally by `dt`.
pub fn load(script: &str, resources: Option<&Path>, dt: f64) -> Result<Pilot, FmuError> {
    load_mission(script, resources, dt).map(|(_, pilot)| pilot)
}

/// [`load`], with the mission (its waypoints for the snapshots).
pub fn load_mission(
    script: &str,
    resources: Option<&Path>,
    dt: f64,
) -> Result<(Mission, Pilot), FmuError> {
    let file = resolve(script, resources)?;
    let mut roots = Vec::new();
    if let Some(dir) = resources {
        roots.push(ModuleRoot::Dir(dir.join("lua")));
    }
    if let Some(parent) = file.parent() {
        roots.push(ModuleRoot::Dir(parent.to_path_buf()));
    }
    roots.push(ModuleRoot::Shipped);
    let (mission, pilot) = Pilot::load_with(MissionSource::File(file), roots, Limits::default())
        .map_err(|e| FmuError::Mission {
            script: script.into(),
            message: e.to_string(),
        })?;
    // Guidance can act only between internal steps.
    if mission.sample_time < dt {
        return Err(FmuError::Mission {
            script: script.into(),
            message: format!(
                "sample_time = {} s is shorter than the internal step dt = {dt} s",
                mission.sample_time
            ),
        });
    }
    Ok((mission, pilot))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_scripts_need_a_resource_directory() {
        assert!(resolve("lua/missions/default.lua", None).is_err());
        let p = resolve("lua/missions/default.lua", Some(Path::new("/r"))).unwrap();
        assert_eq!(p, Path::new("/r/lua/missions/default.lua"));
        assert_eq!(
            resolve("/abs/m.lua", None).unwrap(),
            Path::new("/abs/m.lua")
        );
    }

    #[test]
    fn a_missing_script_names_itself() {
        let e = load("/nonexistent/m.lua", None, 0.01).err().unwrap();
        assert!(e.to_string().contains("/nonexistent/m.lua"), "{e}");
    }
}
