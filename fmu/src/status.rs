//! The FMI 2.0 status codes (`fmi2Status`) as a Rust enum.

use serde::{Deserialize, Serialize};

/// Result of an FMI call, ordered by severity as in the standard.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    /// The more severe of two statuses (the status of a call that did both).
    pub fn worst(self, other: Status) -> Status {
        self.max(other)
    }
}
