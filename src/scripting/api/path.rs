//! `biofish.path`: waypoint paths as userdata over [`PathTracker`].
//!
//! Indices seen from Lua are 1-based: `path:waypoint_index()` is the position
//! of the target waypoint in the waypoint table.

use mlua::{Lua, LuaSerdeExt, Table, UserData, UserDataMethods, Value};

use super::namespace;
use crate::control::{PathTracker, Switching};
use crate::scripting::sandbox::located;

/// A path seen from Lua. The mission's own path is advanced by the host
/// every step; scripts only read it.
pub(crate) struct LuaPath {
    pub tracker: PathTracker,
    pub mission: bool,
}

fn point(lua: &Lua, p: [f64; 2]) -> mlua::Result<Table> {
    lua.create_sequence_from(p)
}

pub(crate) fn segment_table(lua: &Lua, tracker: &PathTracker) -> mlua::Result<Table> {
    let seg = tracker.segment();
    let t = lua.create_table()?;
    t.raw_set("index", seg.index + 1)?;
    t.raw_set("from", point(lua, seg.start)?)?;
    t.raw_set("to", point(lua, seg.end)?)?;
    t.raw_set("course", seg.course())?;
    t.raw_set("length", seg.length())?;
    Ok(t)
}

impl UserData for LuaPath {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("project", |_, this, (x, y): (f64, f64)| {
            let p = this.tracker.project([x, y]);
            Ok((p.along_track, p.cross_track))
        });
        methods.add_method("lookahead", |_, this, (x, y, d): (f64, f64, f64)| {
            let q = this.tracker.lookahead_point([x, y], d);
            Ok((q[0], q[1]))
        });
        methods.add_method("segment", |lua, this, ()| segment_table(lua, &this.tracker));
        methods.add_method("waypoint_index", |_, this, ()| {
            Ok(this.tracker.waypoint_index() + 1)
        });
        methods.add_method("finished", |_, this, ()| Ok(this.tracker.finished()));
        methods.add_method("waypoints", |lua, this, ()| {
            let list = this
                .tracker
                .waypoints()
                .iter()
                .map(|w| point(lua, *w))
                .collect::<mlua::Result<Vec<_>>>()?;
            lua.create_sequence_from(list)
        });
        methods.add_method_mut("update", |lua, this, (x, y): (f64, f64)| {
            if this.mission {
                return Err(located(
                    lua,
                    "the mission path is advanced by the vehicle; make your own with biofish.path.new",
                ));
            }
            Ok(this.tracker.update([x, y]))
        });
    }
}

/// A tracker from a Lua waypoint table and an optional switching table.
pub(crate) fn tracker_from_lua(
    lua: &Lua,
    waypoints: Value,
    switching: Value,
) -> Result<PathTracker, String> {
    let waypoints: Vec<[f64; 2]> = lua.from_value(waypoints).map_err(|e| {
        format!(
            "waypoints: {} (expected {{ {{x, y}}, ... }})",
            first_line(&e)
        )
    })?;
    let switching = match switching {
        Value::Nil => Switching::default(),
        other => lua
            .from_value(other)
            .map_err(|e| format!("switching: {}", first_line(&e)))?,
    };
    PathTracker::new(waypoints, switching).map_err(|e| e.to_string())
}

fn first_line(e: &mlua::Error) -> String {
    crate::scripting::sandbox::describe(e)
}

pub(super) fn register(lua: &Lua) -> mlua::Result<()> {
    let module = lua.create_table()?;
    module.raw_set(
        "new",
        lua.create_function(|lua, (waypoints, switching): (Value, Value)| {
            let tracker =
                tracker_from_lua(lua, waypoints, switching).map_err(|m| located(lua, m))?;
            Ok(LuaPath {
                tracker,
                mission: false,
            })
        })?,
    )?;
    namespace(lua)?.raw_set("path", module)
}
