//! The instance's logger: log categories, `loggingOn` and `fmi2SetDebugLogging`.
//!
//! A message goes to the importer's `fmi2CallbackLogger` when
//! - its status is `fmi2Discard`, `fmi2Error` or `fmi2Fatal` (the importer must
//!   learn why a call failed, as the FMI SDK's FMUs do for errors), or
//! - logging is on (`loggingOn` of `fmi2Instantiate`, then `fmi2SetDebugLogging`)
//!   and its category, or `logAll`, is enabled.
//!
//! The importer's logger treats the message as a printf format, so every `%` is
//! escaped as `%%` ([`escape_percent`]).
//!
//! ## Reference
//! FMI 2.0 standard, section 2.1.5 (`fmi2CallbackLogger`, `fmi2SetDebugLogging`)
//! and section 2.2.4 (`LogCategories`).

use crate::error::FmuError;
use crate::Status;

/// The log categories declared in modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    All,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::All => "logAll",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Category::Events => {
                "Calls that change the instance's state: initialization, steps, resets, FMU states"
            }
            Category::StatusWarning => "Messages of calls returning fmi2Warning",
            Category::StatusDiscard => {
                "Messages of calls returning fmi2Discard (a step that diverged)"
            }
            Category::StatusError => "Messages of calls returning fmi2Error",
            Category::StatusFatal => "Messages of calls returning fmi2Fatal",
            Category::All => "Every message",
        }
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The category of a message about a call that returns `status`.
    pub fn of_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
            Status::Ok | Status::Pending => Category::Events,
        }
    }
}

/// Where messages go: the importer's callback, wrapped by the FFI layer.
pub type Sink = Box<dyn FnMut(Status, &str, &str)>;

/// The logger of one instance.
pub struct Logger {
    sink: Option<Sink>,
    on: bool,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    pub fn new(sink: Option<Sink>, logging_on: bool) -> Self {
        Self {
            sink,
            on: logging_on,
            enabled: [logging_on; Category::ALL.len()],
        }
    }

    /// A logger that drops everything.
    pub fn silent() -> Self {
        Self::new(None, false)
    }

    /// `fmi2SetDebugLogging`: with no categories, every category follows
    /// `logging_on`; otherwise the named ones do. An unknown name is an error
    /// and changes nothing.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<(), FmuError> {
        let mut enabled = self.enabled;
        if categories.is_empty() {
            enabled = [logging_on; Category::ALL.len()];
        }
        for name in categories {
            let category = Category::from_name(name).ok_or_else(|| {
                let known: Vec<_> = Category::ALL.iter().map(|c| c.name()).collect();
                FmuError::LogCategory {
                    name: (*name).to_owned(),
                    known: known.join(", "),
                }
            })?;
            enabled[category as usize] = logging_on;
        }
        self.enabled = enabled;
        self.on = logging_on || enabled.iter().any(|&e| e);
        Ok(())
    }

    /// Whether a message of this status and category would be sent.
    pub fn passes(&self, status: Status, category: Category) -> bool {
        if self.sink.is_none() {
            return false;
        }
        status >= Status::Discard
            || (self.on
                && (self.enabled[category as usize] || self.enabled[Category::All as usize]))
    }

    pub fn log(&mut self, status: Status, category: Category, message: &str) {
        if self.passes(status, category) {
            if let Some(sink) = self.sink.as_mut() {
                sink(status, category.name(), &escape_percent(message));
            }
        }
    }

    /// A message about a call returning `status`, in that status's category.
    pub fn status(&mut self, status: Status, message: &str) {
        self.log(status, Category::of_status(status), message);
    }

    pub fn event(&mut self, message: &str) {
        self.log(Status::Ok, Category::Events, message);
    }
}

/// Escapes `%` as `%%` (the importer formats the message like printf) and
/// replaces NUL, which cannot cross the C boundary, by U+FFFD.
pub fn escape_percent(message: &str) -> String {
    message.replace('%', "%%").replace('\0', "\u{FFFD}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    type Seen = Rc<RefCell<Vec<(Status, String, String)>>>;

    fn recording(on: bool) -> (Logger, Seen) {
        let seen: Seen = Rc::default();
        let s = seen.clone();
        let sink: Sink =
            Box::new(move |st, cat, msg| s.borrow_mut().push((st, cat.to_owned(), msg.to_owned())));
        (Logger::new(Some(sink), on), seen)
    }

    #[test]
    fn percent_is_escaped() {
        let (mut log, seen) = recording(true);
        log.event("100% of 5%d");
        assert_eq!(seen.borrow()[0].2, "100%% of 5%%d");
    }

    #[test]
    fn logging_off_drops_events_and_warnings_but_not_failures() {
        let (mut log, seen) = recording(false);
        log.event("step");
        log.status(Status::Warning, "careful");
        log.status(Status::Discard, "diverged");
        log.status(Status::Error, "broken");
        let seen = seen.borrow();
        assert_eq!(seen.len(), 2);
        assert_eq!(seen[0].1, "logStatusDiscard");
        assert_eq!(seen[1].0, Status::Error);
        assert_eq!(seen[1].1, "logStatusError");
    }

    #[test]
    fn set_debug_logging_enables_named_categories_only() {
        let (mut log, seen) = recording(false);
        log.set_debug_logging(true, &["logStatusWarning"]).unwrap();
        log.event("step");
        log.status(Status::Warning, "careful");
        assert_eq!(seen.borrow().len(), 1);
        log.set_debug_logging(true, &[]).unwrap();
        log.event("step");
        assert_eq!(seen.borrow().len(), 2);
        log.set_debug_logging(false, &[]).unwrap();
        log.event("step");
        assert_eq!(seen.borrow().len(), 2);
    }

    #[test]
    fn unknown_category_is_an_error_and_changes_nothing() {
        let (mut log, _) = recording(true);
        let e = log
            .set_debug_logging(false, &["logEvents", "logNope"])
            .unwrap_err();
        assert!(e.to_string().contains("logNope"), "{e}");
        assert!(log.passes(Status::Ok, Category::Events));
    }
}
