//! The mission file: a Lua chunk that returns a table.
//!
//! ```lua
//! return {
//!   name = "square",              -- optional, for reports
//!   duration = 20.0,              -- s, simulated time
//!   sample_time = 0.5,            -- s, how often guidance runs
//!   waypoints = { {0, 0}, {6, 0}, {6, 4} },   -- m, inertial frame
//!   switching = require("path.switching").circle{ radius = 1.0 },   -- optional
//!   guidance = require("guidance.los").new{ lookahead = 1.5 },
//!   initial_speed = 1.14,         -- any SimConfig field overrides the vehicle
//! }
//! ```
//!
//! Every key other than the mission keys is a [`SimConfig`] field; an unknown
//! one is an error naming it.

use mlua::{Lua, LuaSerdeExt, Table, Value};

use super::api::LuaPath;
use super::ScriptError;
use crate::control::PathTracker;
use crate::coupling::SimConfig;

/// Keys of the mission table that are not vehicle parameters.
const MISSION_KEYS: [&str; 6] = [
    "name",
    "duration",
    "sample_time",
    "waypoints",
    "switching",
    "guidance",
];

/// Longest mission accepted, s of simulated time.
pub const MAX_DURATION: f64 = 1.0e5;

/// A loaded mission: everything but the guidance object, which the pilot keeps.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// `name` from the table, else the file name.
    pub name: String,
    /// The file it was read from, as used in messages.
    pub file: String,
    /// Simulated time to run, s.
    pub duration: f64,
    /// Interval between guidance calls, s.
    pub sample_time: f64,
    /// The path, with its switching rule.
    pub path: PathTracker,
    /// The vehicle and solver parameters, defaults overridden by the mission.
    pub config: SimConfig,
}

impl Mission {
    /// The path's waypoints, m.
    pub fn waypoints(&self) -> &[[f64; 2]] {
        self.path.waypoints()
    }
}

/// Splits the returned table into the [`Mission`] and the guidance table.
pub(crate) fn parse(lua: &Lua, file: &str, value: Value) -> Result<(Mission, Table), ScriptError> {
    let err = |field: &str, message: String| ScriptError::Mission {
        file: file.to_string(),
        field: field.to_string(),
        message,
    };
    let Value::Table(table) = value else {
        return Err(err(
            "(return value)",
            format!(
                "the mission returned a {}, expected a table",
                value.type_name()
            ),
        ));
    };
    let mut overrides: Vec<(String, Value)> = Vec::new();
    for pair in table.clone().pairs::<Value, Value>() {
        let (key, value) = pair?;
        let Value::String(key) = key else {
            return Err(err(
                "(keys)",
                format!(
                    "{} key; mission keys are names",
                    super::with_article(key.type_name())
                ),
            ));
        };
        let key = key.to_str()?.to_string();
        if !MISSION_KEYS.contains(&key.as_str()) {
            overrides.push((key, value));
        }
    }
    overrides.sort_by(|a, b| a.0.cmp(&b.0));
    let config_table = lua.create_table()?;
    for (k, v) in overrides {
        config_table.raw_set(k, v)?;
    }
    let config: SimConfig = lua
        .from_value(Value::Table(config_table))
        .map_err(|e| err("(vehicle)", super::sandbox::describe(&e)))?;
    config
        .validate()
        .map_err(|e| err("(vehicle)", e.to_string()))?;

    let number = |key: &str, default: Option<f64>| -> Result<f64, ScriptError> {
        match (table.raw_get::<Value>(key)?, default) {
            (Value::Nil, Some(d)) => Ok(d),
            (Value::Integer(i), _) => Ok(i as f64),
            (Value::Number(n), _) => Ok(n),
            (Value::Nil, None) => Err(err(key, "is required".into())),
            (other, _) => Err(err(
                key,
                format!(
                    "{}, expected a number",
                    super::with_article(other.type_name())
                ),
            )),
        }
    };
    let duration = number("duration", None)?;
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
        return Err(err(
            "duration",
            format!("{duration} s must be finite, > 0 and <= {MAX_DURATION}"),
        ));
    }
    let sample_time = number("sample_time", Some(0.5))?;
    if !(sample_time.is_finite() && sample_time >= config.dt) {
        return Err(err(
            "sample_time",
            format!("{sample_time} s must be finite and >= dt = {} s", config.dt),
        ));
    }
    let name = match table.raw_get::<Value>("name")? {
        Value::Nil => file
            .rsplit(['/', '\\'])
            .next()
            .unwrap_or(file)
            .trim_end_matches(".lua")
            .to_string(),
        Value::String(s) => s.to_str()?.to_string(),
        other => {
            return Err(err(
                "name",
                format!(
                    "{}, expected a string",
                    super::with_article(other.type_name())
                ),
            ))
        }
    };
    let waypoints = table.raw_get::<Value>("waypoints")?;
    if waypoints.is_nil() {
        return Err(err("waypoints", "is required".into()));
    }
    let path = super::api::tracker_from_lua(lua, waypoints, table.raw_get("switching")?)
        .map_err(|m| err("waypoints", m))?;
    let guidance = match table.raw_get::<Value>("guidance")? {
        Value::Table(g) => g,
        Value::Nil => return Err(err("guidance", "is required".into())),
        other => {
            return Err(err(
                "guidance",
                format!(
                    "{}, expected a guidance object",
                    super::with_article(other.type_name())
                ),
            ))
        }
    };
    Ok((
        Mission {
            name,
            file: file.to_string(),
            duration,
            sample_time,
            path,
            config,
        },
        guidance,
    ))
}

/// The mission path as the userdata that guidance reads.
pub(crate) fn path_userdata(lua: &Lua, mission: &Mission) -> mlua::Result<mlua::AnyUserData> {
    lua.create_userdata(LuaPath {
        tracker: mission.path.clone(),
        mission: true,
    })
}
