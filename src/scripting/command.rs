//! The command table a guidance object returns, checked and turned into a
//! [`SpineCommand`].
//!
//! ```lua
//! { tail_root = 0.3 }                          -- rad, ramped over ramp_time (default: sample_time)
//! { tail_root = 0.3, ramp_time = 0.5 }
//! { joint_angles = { q1, q2, q3, q4, q5, q6 } } -- rad
//! { cstart = { theta_max = 1.2, duration = 2.0 } }
//! { undulate = { amplitude = 0.3, frequency = 1.0 } }  -- rad, Hz: θ_TEroot = a·sin(2π f t′)
//! nil                                          -- keep the current command
//! ```

use mlua::{Lua, LuaSerdeExt, Value};
use serde::Deserialize;

use crate::check;
use crate::control::{
    FAST_START_LIMIT, FAST_START_LIMIT_DEG, NAVIGATION_LIMIT, NAVIGATION_LIMIT_DEG,
};
use crate::coupling::SpineCommand;

/// Navigation limit of the tail-root deflection, rad: [`NAVIGATION_LIMIT`]
/// (±60°, the seed's limit).
pub const TAIL_ROOT_LIMIT: f64 = NAVIGATION_LIMIT;
/// Limit of a C-start's θmax and of the summed joint angles, rad:
/// [`FAST_START_LIMIT`] (±80°).
pub const CSTART_LIMIT: f64 = FAST_START_LIMIT;
/// ΔTa of a C-start when the command gives none, s (the seed's 2.0 s).
pub const DEFAULT_CSTART_DURATION: f64 = 2.0;
/// Ramp time of the fallback command, s.
pub const FALLBACK_RAMP_TIME: f64 = 0.5;

/// The safe command after a script fault: a straight spine, zero deflection.
pub fn fallback_command() -> SpineCommand {
    SpineCommand::TailRoot {
        angle: 0.0,
        ramp_time: FALLBACK_RAMP_TIME,
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CommandTable {
    tail_root: Option<f64>,
    ramp_time: Option<f64>,
    joint_angles: Option<Vec<f64>>,
    cstart: Option<CStartTable>,
    undulate: Option<UndulateTable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UndulateTable {
    amplitude: f64,
    frequency: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CStartTable {
    theta_max: f64,
    duration: Option<f64>,
}

/// Converts a returned value; `default_ramp` is the ramp time of a
/// `tail_root` command that gives none.
pub(crate) fn from_lua(
    lua: &Lua,
    value: Value,
    default_ramp: f64,
) -> Result<Option<SpineCommand>, String> {
    if value.is_nil() {
        return Ok(None);
    }
    if !value.is_table() {
        let kind = match value {
            Value::Integer(_) | Value::Number(_) => "number",
            _ => value.type_name(),
        };
        return Err(format!(
            "returned {}, expected a command table or nil",
            super::with_article(kind)
        ));
    }
    let table: CommandTable = lua
        .from_value(value)
        .map_err(|e| format!("bad command: {}", super::sandbox::describe(&e)))?;
    let given = [
        table.tail_root.is_some(),
        table.joint_angles.is_some(),
        table.cstart.is_some(),
        table.undulate.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(
            "a command sets exactly one of tail_root, joint_angles, cstart, undulate".into(),
        );
    }
    if table.ramp_time.is_some() && table.tail_root.is_none() {
        return Err("ramp_time goes with tail_root only".into());
    }
    let deg = |a: f64| a.to_degrees();
    if let Some(angle) = table.tail_root {
        if !(angle.is_finite() && angle.abs() <= TAIL_ROOT_LIMIT) {
            return Err(format!(
                "tail_root = {angle} rad ({:.1}°) exceeds the navigation limit ±{NAVIGATION_LIMIT_DEG}°",
                deg(angle)
            ));
        }
        let ramp_time = table.ramp_time.unwrap_or(default_ramp);
        check::positive("ramp_time", ramp_time).map_err(|e| e.to_string())?;
        return Ok(Some(SpineCommand::TailRoot { angle, ramp_time }));
    }
    if let Some(angles) = table.joint_angles {
        let angles: [f64; 6] = angles
            .try_into()
            .map_err(|a: Vec<f64>| format!("joint_angles has {} values, expected 6", a.len()))?;
        check::finite_slice("joint_angles", &angles).map_err(|e| e.to_string())?;
        let sum: f64 = angles.iter().sum();
        if sum.abs() > CSTART_LIMIT {
            return Err(format!(
                "joint_angles sum to a tail-root deflection of {:.1}°, beyond ±{FAST_START_LIMIT_DEG}°",
                deg(sum)
            ));
        }
        return Ok(Some(SpineCommand::JointAngles { angles }));
    }
    if let Some(u) = table.undulate {
        if !(u.amplitude.is_finite() && u.amplitude.abs() <= TAIL_ROOT_LIMIT) {
            return Err(format!(
                "undulate.amplitude = {} rad ({:.1}°) exceeds the navigation limit ±{NAVIGATION_LIMIT_DEG}°",
                u.amplitude,
                deg(u.amplitude)
            ));
        }
        check::positive("undulate.frequency", u.frequency).map_err(|e| e.to_string())?;
        return Ok(Some(SpineCommand::Undulate {
            amplitude: u.amplitude,
            frequency: u.frequency,
        }));
    }
    let cstart = table.cstart.expect("one field is set");
    if !(cstart.theta_max.is_finite() && cstart.theta_max.abs() <= CSTART_LIMIT) {
        return Err(format!(
            "cstart.theta_max = {} rad ({:.1}°) exceeds ±{FAST_START_LIMIT_DEG}°",
            cstart.theta_max,
            deg(cstart.theta_max)
        ));
    }
    let duration = cstart.duration.unwrap_or(DEFAULT_CSTART_DURATION);
    check::positive("cstart.duration", duration).map_err(|e| e.to_string())?;
    Ok(Some(SpineCommand::CStart {
        theta_max: cstart.theta_max,
        duration,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn convert(src: &str) -> Result<Option<SpineCommand>, String> {
        let lua = Lua::new();
        let v: Value = lua.load(src).eval().unwrap();
        from_lua(&lua, v, 0.5)
    }

    #[test]
    fn each_command_kind_converts() {
        assert_eq!(
            convert("return { tail_root = 0.3 }").unwrap(),
            Some(SpineCommand::TailRoot {
                angle: 0.3,
                ramp_time: 0.5
            })
        );
        assert_eq!(
            convert("return { joint_angles = {0.1, 0.1, 0.1, 0, 0, 0} }").unwrap(),
            Some(SpineCommand::JointAngles {
                angles: [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]
            })
        );
        assert_eq!(
            convert("return { cstart = { theta_max = 1.2 } }").unwrap(),
            Some(SpineCommand::CStart {
                theta_max: 1.2,
                duration: 2.0
            })
        );
        assert_eq!(
            convert("return { undulate = { amplitude = 0.3, frequency = 1.5 } }").unwrap(),
            Some(SpineCommand::Undulate {
                amplitude: 0.3,
                frequency: 1.5
            })
        );
        assert_eq!(convert("return nil").unwrap(), None);
    }

    #[test]
    fn bad_commands_name_the_field_and_limit() {
        let e = convert("return { tail_root = 1.1 }").unwrap_err();
        assert!(e.contains("tail_root") && e.contains("60°"), "{e}");
        let e = convert("return { tail_rot = 0.1 }").unwrap_err();
        assert!(e.contains("tail_rot"), "{e}");
        let e = convert("return { joint_angles = {0, 0} }").unwrap_err();
        assert!(e.contains("expected 6"), "{e}");
        let e = convert("return { cstart = { theta_max = 1.5 } }").unwrap_err();
        assert!(e.contains("80°"), "{e}");
        let e = convert("return { tail_root = 0.1, cstart = { theta_max = 1 } }").unwrap_err();
        assert!(e.contains("exactly one"), "{e}");
        let e = convert("return { tail_root = 0.1, ramp_time = 0 }").unwrap_err();
        assert!(e.contains("ramp_time"), "{e}");
        let e = convert("return { undulate = { amplitude = 0.3, frequency = 0 } }").unwrap_err();
        assert!(e.contains("frequency"), "{e}");
        let e = convert("return 3").unwrap_err();
        assert!(e.contains("number"), "{e}");
    }
}
