use thiserror::Error;

/// Errors of the control subsystem: path geometry and networks.
#[derive(Debug, Error)]
pub enum ControlError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: String,
        value: String,
        limit: String,
    },
    #[error("network weights: {0}")]
    Weights(String),
}

pub(crate) fn invalid(name: impl Into<String>, value: impl ToString, limit: &str) -> ControlError {
    ControlError::InvalidParameter {
        name: name.into(),
        value: value.to_string(),
        limit: limit.into(),
    }
}
