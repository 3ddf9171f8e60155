use std::path::PathBuf;

use thiserror::Error;

/// Errors of the vehicle description and its shape kinematics.
#[derive(Debug, Error)]
pub enum BodyError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
    /// A field of a vehicle description, named by its path (`links[3].mass`).
    #[error("invalid field `{field}` = {value}: {limit}")]
    InvalidField {
        field: String,
        value: String,
        limit: String,
    },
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

impl BodyError {
    pub(crate) fn field(field: impl Into<String>, value: f64, limit: &str) -> Self {
        BodyError::InvalidField {
            field: field.into(),
            value: value.to_string(),
            limit: limit.into(),
        }
    }
}
