//! The FMUs' log messages. The `fmi` crate hands every FMU logger call to the
//! `log` facade (target = the instance name, module path `logger`), on the
//! thread that made the FMI call; they are collected per thread, so that
//! systems run on different threads (tests) keep their messages apart, and
//! the master takes them after each call.

use std::cell::RefCell;

use log::{Level, LevelFilter, Log, Metadata, Record};

/// One message of an FMU.
#[derive(Clone, Debug)]
pub struct Message {
    /// The instance that logged it.
    pub instance: String,
    /// Error, Warn, Info; Trace for fmi2Discard (the `fmi` crate's mapping).
    pub level: Level,
    /// The text.
    pub text: String,
}

thread_local! {
    static MESSAGES: RefCell<Vec<Message>> = const { RefCell::new(Vec::new()) };
}

struct Sink;

impl Log for Sink {
    fn enabled(&self, _: &Metadata) -> bool {
        true
    }

    fn log(&self, record: &Record) {
        if record.module_path() != Some("logger") {
            return;
        }
        let message = Message {
            instance: record.target().to_string(),
            level: record.level(),
            text: record.args().to_string(),
        };
        MESSAGES.with(|m| m.borrow_mut().push(message));
    }

    fn flush(&self) {}
}

/// Installs the collector as the process's logger (once; a logger installed
/// by the host program first keeps the messages instead).
pub fn install() {
    if log::set_boxed_logger(Box::new(Sink)).is_ok() {
        log::set_max_level(LevelFilter::Trace);
    }
}

/// Takes this thread's messages so far.
pub fn take() -> Vec<Message> {
    MESSAGES.with(|m| std::mem::take(&mut *m.borrow_mut()))
}
