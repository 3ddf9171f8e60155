//! The embedded Lua layer: mission files, guidance laws and controllers.
//! This is the only module that uses mlua.
//!
//! - [`Pilot`] loads a mission ([`Mission`]) and runs its guidance object in a
//!   sandboxed Lua 5.4 state (`docs/lua.md`, "Sandbox, budgets and faults"):
//!   no `io`, `os`, `load`, `loadfile`, `dofile`; `require` only from the
//!   pilot's [`ModuleRoot`]s; a memory limit, an instruction budget and a
//!   wall-clock watchdog per call ([`Limits`]); no `__gc` finalizers, budgeted
//!   string patterns and library loops, `pcall` that cannot catch the budget
//!   (`hardening`, `pattern`); a failing script is disabled and reported as
//!   `file:line: message` while the vehicle continues on a safe command.
//! - [`Sandbox`] is the same hardened state and budgets for a host program's
//!   own scripts (the co-simulation master's system files, `cosim/`);
//! - the guidance `state` table is generated from the output schema
//!   ([`crate::outputs`]), and so is its LuaLS stub ([`state_stub`]);
//! - the closed loop around a pilot (commands, rejection, fallback) and the
//!   command line's mission run are in [`crate::mission`]; this module reads
//!   and writes no files of results.
//!
//! The Lua API (`biofish.log`, `biofish.path`, `biofish.ann`, `require`) is
//! registered one area per file under `api/`, all listed in `api::register_all`; `docs/lua.md` and
//! `lua/types/biofish.lua` document it for script authors.

mod api;
mod command;
mod error;
mod hardening;
mod host;
mod limits;
mod mission;
mod modules;
mod pattern;
mod pilot;
mod sandbox;
pub mod shipped;
mod state;

pub use api::LogEntry;
pub use command::{
    fallback_command, CSTART_LIMIT, DEFAULT_CSTART_DURATION, FALLBACK_RAMP_TIME, TAIL_ROOT_LIMIT,
};
pub use error::ScriptError;
pub use host::Sandbox;
pub use limits::{Limits, HOOK_INTERVAL};
pub use mission::{Mission, MAX_DURATION};
pub use modules::ModuleRoot;
pub use pilot::{MissionSource, Pilot, PilotState};
pub use sandbox::RANDOM_SEED;
pub use state::{state_stub, CONTEXT, STUB_BEGIN, STUB_END};

/// "a number", "an integer": a Lua type name with its indefinite article.
pub(crate) fn with_article(word: &str) -> String {
    let article = if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {word}")
}
