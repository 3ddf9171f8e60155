use std::path::PathBuf;

use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the vehicle description and its shape kinematics.
#[derive(Debug, Error)]
pub enum BodyError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A commanded angle beyond its maneuver's limit.
    #[error("`{name}` = {value_deg:.3}° exceeds the {maneuver} limit of ±{limit_deg}°")]
    JointLimit {
        /// The commanded angle (`tail_root`, `theta_max`, …).
        name: String,
        /// Its value, degrees.
        value_deg: f64,
        /// The limit, degrees.
        limit_deg: f64,
        /// The maneuver whose limit applies (`navigation`, `fast-start`).
        maneuver: &'static str,
    },
    /// A vehicle file could not be read or parsed.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}
