//! What Lua sees of biofish, one `register` per API area (the `biofish`
//! global table): logging, path helpers, networks.

mod ann;
mod log;
mod path;

use mlua::Lua;

pub(crate) use log::LogBuffer;
pub use log::LogEntry;
pub(crate) use path::{segment_table, tracker_from_lua, LuaPath};

/// Registers every API area in a fresh state. Called once, by [`super::pilot`].
pub(crate) fn register_all(lua: &Lua) -> mlua::Result<()> {
    let biofish = lua.create_table()?;
    lua.globals().raw_set("biofish", biofish)?;
    log::register(lua)?;
    path::register(lua)?;
    ann::register(lua)?;
    Ok(())
}

/// The `biofish` table of `lua`.
fn namespace(lua: &Lua) -> mlua::Result<mlua::Table> {
    lua.globals().raw_get("biofish")
}
