//! `biofish.log(...)` and `print(...)`: messages kept with the simulation time,
//! read by the host (the CLI prints them, the FMU logs them).

use mlua::{Lua, MultiValue};

use super::namespace;

/// At most this many bytes of log text are kept between two reads; beyond it
/// messages are dropped and one note says so.
const MAX_LOG_BYTES: usize = 1 << 20;

/// One message.
#[derive(Clone, Debug, PartialEq)]
pub struct LogEntry {
    /// Simulation time, s.
    pub t: f64,
    /// The text.
    pub message: String,
}

/// Messages not yet read by the host.
#[derive(Debug, Default)]
pub(crate) struct LogBuffer {
    pub t: f64,
    pub entries: Vec<LogEntry>,
    bytes: usize,
    dropped: bool,
}

impl LogBuffer {
    pub(crate) fn push(&mut self, message: String) {
        if self.bytes + message.len() > MAX_LOG_BYTES {
            if !self.dropped {
                self.dropped = true;
                let t = self.t;
                self.entries.push(LogEntry {
                    t,
                    message: "log full: further messages dropped".into(),
                });
            }
            return;
        }
        self.bytes += message.len();
        let t = self.t;
        self.entries.push(LogEntry { t, message });
    }

    pub(crate) fn take(&mut self) -> Vec<LogEntry> {
        self.bytes = 0;
        self.dropped = false;
        std::mem::take(&mut self.entries)
    }
}

pub(super) fn register(lua: &Lua) -> mlua::Result<()> {
    lua.set_app_data(LogBuffer::default());
    let log = lua.create_function(|lua, args: MultiValue| {
        let parts: Vec<String> = args
            .iter()
            .map(|v| v.to_string())
            .collect::<mlua::Result<_>>()?;
        if let Some(mut buffer) = lua.app_data_mut::<LogBuffer>() {
            buffer.push(parts.join("\t"));
        }
        Ok(())
    })?;
    namespace(lua)?.raw_set("log", log.clone())?;
    lua.globals().raw_set("print", log)
}
