//! The `state` table a guidance object's `update(self, state)` receives, and
//! its LuaLS stub, both generated from the output schema
//! ([`crate::outputs::OUTPUTS`], every quantity whose `sinks.lua` is set) plus
//! the mission context below ([`CONTEXT`]).
//!
//! Scalars are Lua numbers, counts and indices Lua integers (indices 1-based),
//! flags booleans, indexed quantities 1-based arrays (`state.joint_torque[6]`
//! is the FMU's `joint_torque[6]`).

use mlua::{AnyUserData, Lua, Table};

use super::api::{self, LuaPath};
use crate::outputs::{Kind, OutputSpec, Sample, OUTPUTS};

/// Fields of `state` beyond the outputs: (name, LuaLS type, description).
pub const CONTEXT: [(&str, &str, &str); 3] = [
    ("sample_time", "number", "s between guidance calls"),
    ("segment", "biofish.Segment", "the active segment"),
    ("path", "biofish.Path", "the mission path (read only)"),
];

/// Markers around the generated class in `lua/types/biofish.lua`.
pub const STUB_BEGIN: &str =
    "-- biofish.State: generated from the output schema by `cargo xtask docs`, do not edit";
/// End marker of the generated class in `lua/types/biofish.lua`.
pub const STUB_END: &str = "-- end of biofish.State";

fn lua_outputs() -> impl Iterator<Item = &'static OutputSpec> {
    OUTPUTS.iter().filter(|s| s.sinks.lua)
}

/// Builds the `state` table.
pub(crate) fn state_table(
    lua: &Lua,
    sample: &Sample,
    sample_time: f64,
    path: &AnyUserData,
) -> mlua::Result<Table> {
    let s = lua.create_table()?;
    for spec in lua_outputs() {
        let get = |i| (spec.get)(sample, i);
        if spec.is_indexed() {
            s.raw_set(spec.name, lua.create_sequence_from((0..spec.len).map(get))?)?;
            continue;
        }
        match spec.kind {
            Kind::Real => s.raw_set(spec.name, get(0))?,
            Kind::Integer => s.raw_set(spec.name, get(0) as i64)?,
            Kind::Index => s.raw_set(spec.name, get(0) as i64 + 1)?,
            Kind::Boolean => s.raw_set(spec.name, get(0) != 0.0)?,
        }
    }
    s.raw_set(CONTEXT[0].0, sample_time)?;
    {
        let p = path.borrow::<LuaPath>()?;
        s.raw_set(CONTEXT[1].0, api::segment_table(lua, &p.tracker)?)?;
    }
    s.raw_set(CONTEXT[2].0, path.clone())?;
    Ok(s)
}

fn lua_type(spec: &OutputSpec) -> &'static str {
    match (spec.is_indexed(), spec.kind) {
        (true, _) => "number[]",
        (false, Kind::Real) => "number",
        (false, Kind::Integer | Kind::Index) => "integer",
        (false, Kind::Boolean) => "boolean",
    }
}

/// The `biofish.State` class of the LuaLS stub, between [`STUB_BEGIN`] and [`STUB_END`].
pub fn state_stub() -> String {
    let mut s = format!(
        "{STUB_BEGIN}\n---What guidance sees at every sample (docs/outputs.md lists every output).\n---@class biofish.State\n"
    );
    for spec in lua_outputs() {
        let mut text = spec.summary();
        if spec.kind == Kind::Index {
            text.push_str(" (1-based)");
        }
        let unit = if spec.unit.is_empty() {
            String::new()
        } else {
            format!(", {}", spec.unit)
        };
        s.push_str(&format!(
            "---@field {} {} # {text}{unit}\n",
            spec.name,
            lua_type(spec)
        ));
    }
    for (name, ty, text) in CONTEXT {
        s.push_str(&format!("---@field {name} {ty} # {text}\n"));
    }
    s.push_str(STUB_END);
    s.push('\n');
    s
}
