//! The [`Pilot`]: one mission's Lua state, its guidance object and its path.
//!
//! Every pilot owns its own Lua state (no globals shared between pilots, any
//! number per process). The host calls [`Pilot::update`] after every step;
//! the pilot advances the path and, when a sample is due (every
//! `sample_time` of simulation time, from t = 0), calls the guidance
//! object's `update(self, state)` under the instruction budget.
//!
//! A failing script is disabled, as ArduPilot does: a runtime error, a
//! budget overrun, a memory-limit hit or an invalid command keeps its
//! `file:line: message` as [`Pilot::fault`], the pilot returns the
//! straight, zero-deflection [`fallback_command`] once, and then nothing; the
//! vehicle keeps running.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use mlua::{AnyUserData, Function, Lua, Table, Value};
use serde::{Deserialize, Serialize};

use super::api::{self, LogBuffer, LogEntry, LuaPath};
use super::command::{self, fallback_command};
use super::hardening;
use super::limits::{self, Budget, Limits};
use super::mission::{self, Mission};
use super::modules::{self, ModuleRoot, Roots};
use super::sandbox::{self, describe, has_position, lua_position, MEMORY_MESSAGE};
use super::shipped;
use super::state::state_table;
use super::ScriptError;
use crate::check::{self, InvalidParameter};
use crate::coupling::{Outputs, SpineCommand};
use crate::outputs::{Progress, Sample};

/// Where a mission's text comes from.
#[derive(Clone, Debug)]
pub enum MissionSource {
    /// A file on disk.
    File(PathBuf),
    /// Text with the name used in messages (e.g. `lua/missions/default.lua`).
    Text {
        /// The name used in messages.
        name: String,
        /// The Lua source.
        text: String,
    },
}

impl MissionSource {
    /// The embedded default mission (`lua/missions/default.lua`).
    pub fn default_mission() -> Self {
        MissionSource::Text {
            name: format!("lua/{}", shipped::DEFAULT_MISSION),
            text: shipped::file(shipped::DEFAULT_MISSION)
                .expect("the default mission is shipped")
                .to_string(),
        }
    }
}

/// Extra memory granted to the error handler so that it can build its message
/// after the script hit the limit, bytes.
const HANDLER_HEADROOM: usize = 1 << 20;

/// Slack on "a sample is due" for time accumulated step by step, s.
const SAMPLE_TOLERANCE: f64 = 1e-9;

/// What a pilot was shown that changed its Lua state or its path: replayed,
/// in order, into a freshly loaded pilot to rebuild it ([`Pilot::restore`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Event {
    /// The path advanced its active waypoint at this position, m.
    Switch([f64; 2]),
    /// A guidance call on these outputs and this progress.
    Call {
        outputs: Box<Outputs>,
        #[serde(with = "ProgressDef")]
        progress: Progress,
    },
}

/// serde for [`Progress`] (which the output schema owns).
#[derive(Serialize, Deserialize)]
#[serde(remote = "Progress")]
struct ProgressDef {
    cross_track_error: f64,
    along_track: f64,
    waypoint_index: usize,
    finished: bool,
    script_ok: bool,
}

/// A pilot's state without its Lua state: the events that built it and the
/// host-side fields. [`Pilot::restore`] rebuilds the Lua state by replaying
/// the events into a fresh load of the same mission; guidance being
/// deterministic given what it was shown, the restored pilot continues bit
/// for bit as the saved one would. One event per guidance call (and per
/// waypoint switch), so the state grows with the calls made; taking one is
/// O(1) (the events are shared until the next call).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PilotState {
    #[serde(with = "shared_events")]
    events: Arc<Vec<Event>>,
    next_sample: u64,
    fault: Option<String>,
    fallback_pending: bool,
    cross_track: f64,
    along_track: f64,
    waypoint_index: usize,
    finished: bool,
}

/// serde for the shared event list (serde's `rc` feature is off).
mod shared_events {
    use super::Event;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::sync::Arc;

    pub fn serialize<S: Serializer>(events: &Arc<Vec<Event>>, s: S) -> Result<S::Ok, S::Error> {
        events.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Arc<Vec<Event>>, D::Error> {
        Vec::<Event>::deserialize(d).map(Arc::new)
    }
}

impl PilotState {
    /// Guidance calls recorded.
    pub fn calls(&self) -> usize {
        self.events
            .iter()
            .filter(|e| matches!(e, Event::Call { .. }))
            .count()
    }
}

struct Guidance {
    object: Table,
    update: Function,
    /// `file:line` where `update` is defined, for errors Lua gives no line for.
    defined_at: String,
}

/// One mission's script state.
pub struct Pilot {
    lua: Lua,
    budget: Arc<Budget>,
    limits: Limits,
    xpcall: Function,
    handler: Function,
    guidance: Option<Guidance>,
    path: AnyUserData,
    sample_time: f64,
    /// The host-side state, with everything replayed by [`Pilot::restore`]:
    /// what [`Pilot::save`] returns.
    record: PilotState,
}

impl Pilot {
    /// Loads a mission file; `require` and data files are read from
    /// `search_root` only. Syntax and load errors read `file:line: message`.
    pub fn load(mission: &Path, search_root: &Path) -> Result<(Mission, Pilot), ScriptError> {
        Self::load_with(
            MissionSource::File(mission.to_path_buf()),
            vec![ModuleRoot::Dir(search_root.to_path_buf())],
            Limits::default(),
        )
    }

    /// The embedded default mission with the shipped modules.
    pub fn load_default() -> Result<(Mission, Pilot), ScriptError> {
        Self::load_with(
            MissionSource::default_mission(),
            vec![ModuleRoot::Shipped],
            Limits::default(),
        )
    }

    /// Loads a mission with explicit module roots (searched in order) and budgets.
    pub fn load_with(
        source: MissionSource,
        roots: Vec<ModuleRoot>,
        limits: Limits,
    ) -> Result<(Mission, Pilot), ScriptError> {
        check_limits(&limits)?;
        let (name, text) = match source {
            MissionSource::File(path) => {
                let text = std::fs::read_to_string(&path).map_err(|e| ScriptError::File {
                    path: modules::display(&path),
                    message: e.to_string(),
                })?;
                (modules::display(&path), text)
            }
            MissionSource::Text { name, text } => (name, text),
        };
        let lua = sandbox::new_state(limits.memory)?;
        let budget = limits::install(&lua);
        hardening::install(&lua, &budget, limits.memory)?;
        lua.set_app_data(Roots(roots));
        modules::register(&lua)?;
        api::register_all(&lua)?;
        let xpcall: Function = lua.globals().raw_get("xpcall")?;
        let handler = error_handler(&lua, limits.memory)?;

        let chunk = lua
            .load(text)
            .set_name(format!("@{name}"))
            .into_function()
            .map_err(|e| ScriptError::Load(describe(&e)))?;
        budget.start(limits.instructions_load, limits.wall_clock_load);
        let defined_at = format!("{name}:1");
        let returned = protected_call(
            &lua,
            &budget,
            &limits,
            &xpcall,
            &handler,
            &chunk,
            Value::Nil,
            Value::Nil,
            &defined_at,
        )
        .map_err(ScriptError::Load)?;
        let (mission, object) = mission::parse(&lua, &name, returned)?;
        let update = match object.get::<Value>("update")? {
            Value::Function(f) => f,
            other => {
                return Err(ScriptError::Mission {
                    file: name,
                    field: "guidance".into(),
                    message: format!(
                        "has no update method (its `update` is a {})",
                        other.type_name()
                    ),
                })
            }
        };
        let info = update.info();
        let defined_at = format!(
            "{}:{}",
            info.short_src.unwrap_or_else(|| name.clone()),
            info.line_defined.unwrap_or(0)
        );
        let path = mission::path_userdata(&lua, &mission)?;
        let pilot = Pilot {
            lua,
            budget,
            limits,
            xpcall,
            handler,
            guidance: Some(Guidance {
                object,
                update,
                defined_at,
            }),
            path,
            sample_time: mission.sample_time,
            record: PilotState {
                events: Arc::new(Vec::new()),
                next_sample: 0,
                fault: None,
                fallback_pending: false,
                cross_track: 0.0,
                along_track: 0.0,
                waypoint_index: mission.path.waypoint_index(),
                finished: false,
            },
        };
        Ok((mission, pilot))
    }

    /// Advances the path to the vehicle's position and runs guidance if a
    /// sample is due. Returns a command to apply from now on, or `None` to
    /// keep the current one. Call it after every step (and once at t = 0).
    pub fn update(&mut self, outputs: &Outputs) -> Option<SpineCommand> {
        self.track(outputs);
        if self.record.fallback_pending {
            self.record.fallback_pending = false;
            return Some(fallback_command());
        }
        let guidance = self.guidance.as_ref()?;
        let t = outputs.t;
        let slack = t + SAMPLE_TOLERANCE * t.abs().max(1.0);
        // Samples fall at k·sample_time; a host that restored an earlier state
        // (time went back) gets its schedule from there.
        let current = (slack / self.sample_time).floor().max(0.0) as u64;
        if current + 1 < self.record.next_sample {
            self.record.next_sample = current;
        }
        if slack < self.record.next_sample as f64 * self.sample_time {
            return None;
        }
        self.record.next_sample = current + 1;
        let progress = self.progress();
        Arc::make_mut(&mut self.record.events).push(Event::Call {
            outputs: Box::new(outputs.clone()),
            progress,
        });
        let result = self.call_guidance(guidance, outputs, progress);
        match result {
            Ok(cmd) => cmd,
            Err(message) => {
                self.disable(message);
                self.record.fallback_pending = false;
                Some(fallback_command())
            }
        }
    }

    /// Runs guidance's `update` on `outputs` and turns its result into a command.
    fn call_guidance(
        &self,
        guidance: &Guidance,
        outputs: &Outputs,
        progress: Progress,
    ) -> Result<Option<SpineCommand>, String> {
        let t = outputs.t;
        if let Some(mut log) = self.lua.app_data_mut::<LogBuffer>() {
            log.t = t;
        }
        let sample = Sample::new(outputs, Some(&progress));
        state_table(&self.lua, &sample, self.sample_time, &self.path)
            .map_err(|e| format!("{}: {}", guidance.defined_at, describe(&e)))
            .and_then(|state| {
                self.budget.start(
                    self.limits.instructions_per_call,
                    self.limits.wall_clock_per_call,
                );
                protected_call(
                    &self.lua,
                    &self.budget,
                    &self.limits,
                    &self.xpcall,
                    &self.handler,
                    &guidance.update,
                    Value::Table(guidance.object.clone()),
                    Value::Table(state),
                    &guidance.defined_at,
                )
            })
            .and_then(|value| {
                command::from_lua(&self.lua, value, self.sample_time).map_err(|m| {
                    format!("{}: guidance update at t = {t} s: {m}", guidance.defined_at)
                })
            })
    }

    /// The pilot's state for a later [`restore`](Self::restore).
    pub fn save(&self) -> PilotState {
        self.record.clone()
    }

    /// Puts a freshly loaded pilot of the same mission into the `saved` state:
    /// the waypoint switches and guidance calls are replayed in order (their
    /// commands and messages dropped; they were delivered when first made),
    /// then the host-side fields are set. An error if this pilot has already
    /// run, or if the replay does not end where the saved pilot was (the
    /// mission files changed, or the script is not deterministic).
    pub fn restore(&mut self, saved: &PilotState) -> Result<(), ScriptError> {
        if !self.record.events.is_empty() || self.record.fault.is_some() {
            return Err(ScriptError::Lua(
                "a pilot can be restored only right after it was loaded".into(),
            ));
        }
        for event in saved.events.iter() {
            match event {
                Event::Switch(p) => {
                    if let Ok(mut path) = self.path.borrow_mut::<LuaPath>() {
                        path.tracker.update(*p);
                    }
                }
                Event::Call { outputs, progress } => {
                    if let Some(guidance) = self.guidance.as_ref() {
                        if self
                            .call_guidance(guidance, outputs, (*progress).into())
                            .is_err()
                        {
                            self.guidance = None;
                        }
                    }
                }
            }
        }
        let faulted_now = self.guidance.is_none();
        if faulted_now != saved.fault.is_some() {
            return Err(ScriptError::Lua(format!(
                "restoring the mission state: the replayed script {} where the saved one {}",
                if faulted_now { "failed" } else { "ran" },
                if faulted_now { "ran" } else { "failed" },
            )));
        }
        if saved.fault.is_some() {
            self.guidance = None;
            let _ = self.lua.gc_collect();
        }
        self.take_log();
        self.record = saved.clone();
        Ok(())
    }

    /// Disables the script with `message` (for a command the host rejected);
    /// the next [`update`](Self::update) returns the fallback command.
    pub fn disable(&mut self, message: impl Into<String>) {
        if self.record.fault.is_some() {
            return;
        }
        let message = message.into();
        if let Some(mut log) = self.lua.app_data_mut::<LogBuffer>() {
            log.push(format!("script disabled: {message}"));
        }
        self.record.fault = Some(message);
        self.guidance = None;
        self.record.fallback_pending = true;
        // Free what the script held; the state stays for reading the path.
        let _ = self.lua.gc_collect();
    }

    /// Disables the script because the host rejected its command at time `t`:
    /// the message names the guidance `update` (`file:line`) that returned it.
    pub fn reject(&mut self, t: f64, error: &dyn std::fmt::Display) {
        let at = self
            .guidance
            .as_ref()
            .map_or("(disabled script)", |g| g.defined_at.as_str())
            .to_owned();
        self.disable(format!(
            "{at}: guidance update at t = {t} s: command rejected: {error}"
        ));
    }

    /// The mission outputs of the output schema.
    pub fn progress(&self) -> Progress {
        Progress {
            cross_track_error: self.record.cross_track,
            along_track: self.record.along_track,
            waypoint_index: self.record.waypoint_index,
            finished: self.record.finished,
            script_ok: self.record.fault.is_none(),
        }
    }

    /// The `file:line: message` that disabled the script, if it was.
    pub fn fault(&self) -> Option<&str> {
        self.record.fault.as_deref()
    }

    /// Signed cross-track error of the vehicle's centre of mass against the
    /// active segment, m (positive left of the path).
    pub fn cross_track_error(&self) -> f64 {
        self.record.cross_track
    }

    /// Along-track distance on the active segment, m.
    pub fn along_track_distance(&self) -> f64 {
        self.record.along_track
    }

    /// Index (0-based) of the waypoint being steered to.
    pub fn waypoint_index(&self) -> usize {
        self.record.waypoint_index
    }

    /// True once the last waypoint has been reached.
    pub fn reached_final_waypoint(&self) -> bool {
        self.record.finished
    }

    /// Messages logged by the script since the last call (and the fault note).
    pub fn take_log(&mut self) -> Vec<LogEntry> {
        self.lua
            .app_data_mut::<LogBuffer>()
            .map(|mut b| b.take())
            .unwrap_or_default()
    }

    /// Bytes of Lua heap in use.
    pub fn memory_used(&self) -> usize {
        self.lua.used_memory()
    }

    /// The script's CPU and memory budgets.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    fn track(&mut self, outputs: &Outputs) {
        let Ok(mut path) = self.path.borrow_mut::<LuaPath>() else {
            return;
        };
        let p = [outputs.x, outputs.y];
        if path.tracker.update(p) {
            Arc::make_mut(&mut self.record.events).push(Event::Switch(p));
        }
        let proj = path.tracker.project(p);
        self.record.cross_track = proj.cross_track;
        self.record.along_track = proj.along_track;
        self.record.waypoint_index = path.tracker.waypoint_index();
        self.record.finished = path.tracker.finished();
    }
}

impl std::fmt::Debug for Pilot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pilot")
            .field("sample_time", &self.sample_time)
            .field("limits", &self.limits)
            .field("fault", &self.record.fault)
            .field("waypoint_index", &self.record.waypoint_index)
            .finish_non_exhaustive()
    }
}

pub(crate) fn check_limits(limits: &Limits) -> Result<(), ScriptError> {
    let min_instructions = 10 * limits::HOOK_INTERVAL as i64;
    for (name, value) in [
        ("instructions_per_call", limits.instructions_per_call),
        ("instructions_load", limits.instructions_load),
    ] {
        check::ensure(
            value >= min_instructions,
            name,
            value,
            format!("must be >= {min_instructions}"),
        )?;
    }
    for (name, value) in [
        ("wall_clock_per_call", limits.wall_clock_per_call),
        ("wall_clock_load", limits.wall_clock_load),
    ] {
        check::ensure(!value.is_zero(), name, format!("{value:?}"), "must be > 0")?;
    }
    if limits.memory < 1 << 20 {
        return Err(InvalidParameter::new("memory", limits.memory, "must be >= 1 MiB").into());
    }
    Ok(())
}

/// The message handler given to `xpcall`: runs where the error was raised and
/// prefixes the `file:line` of the innermost Lua code when the message has none.
pub(crate) fn error_handler(lua: &Lua, memory: usize) -> mlua::Result<Function> {
    lua.create_function(move |lua, message: Value| {
        let _ = lua.set_memory_limit(memory + HANDLER_HEADROOM);
        let text = match &message {
            Value::String(s) => s.to_string_lossy(),
            Value::Error(e) => describe(e),
            other => format!("(error object is a {} value)", other.type_name()),
        };
        Ok(match lua_position(lua) {
            Some(at) if !has_position(&text) => format!("{at}: {text}"),
            _ => text,
        })
    })
}

/// Calls `f(a, b)` through `xpcall` and turns a failure into `file:line: message`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn protected_call(
    lua: &Lua,
    budget: &Budget,
    limits: &Limits,
    xpcall: &Function,
    handler: &Function,
    f: &Function,
    a: Value,
    b: Value,
    defined_at: &str,
) -> Result<Value, String> {
    let result = xpcall.call::<(bool, Value)>((f.clone(), handler.clone(), a, b));
    let _ = lua.set_memory_limit(limits.memory);
    let memory_hit = |position: Option<String>| {
        format!(
            "{}: memory limit of {} MiB exceeded",
            position.unwrap_or_else(|| defined_at.to_string()),
            limits.memory >> 20
        )
    };
    // A budget exhausted inside code that swallowed the error still ends the call.
    if budget.exhausted() {
        let text = match &result {
            Ok((false, Value::String(s))) if has_position(&s.to_string_lossy()) => {
                s.to_string_lossy()
            }
            _ => format!(
                "{}: {}",
                budget
                    .last_position()
                    .unwrap_or_else(|| defined_at.to_string()),
                budget.message()
            ),
        };
        return Err(text);
    }
    match result {
        Ok((true, value)) => Ok(value),
        Ok((false, Value::String(s))) => {
            let text = s.to_string_lossy();
            if text == MEMORY_MESSAGE || text == "error in error handling" {
                Err(memory_hit(budget.last_position()))
            } else if let Some(at) = text.strip_suffix(&format!(": {MEMORY_MESSAGE}")) {
                // A memory error raised through a Rust function, located by the handler.
                Err(memory_hit(Some(at.to_string())))
            } else {
                Err(text)
            }
        }
        Ok((false, other)) => Err(format!(
            "{defined_at}: (error object is a {} value)",
            other.type_name()
        )),
        Err(mlua::Error::MemoryError(_)) => Err(memory_hit(budget.last_position())),
        Err(e) => Err(format!("{defined_at}: {}", describe(&e))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pilot_can_move_to_another_thread() {
        fn assert_send<T: Send>() {}
        assert_send::<Pilot>();
        let (_, mut pilot) = Pilot::load_default().unwrap();
        let handle = std::thread::spawn(move || {
            pilot.update(&Outputs::default());
            pilot.fault().map(str::to_string)
        });
        assert_eq!(handle.join().unwrap(), None);
    }
}
