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
        name: String,
        value_deg: f64,
        limit_deg: f64,
        maneuver: &'static str,
    },
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
}
