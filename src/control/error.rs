use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the control subsystem: path geometry and networks.
#[derive(Debug, Error)]
pub enum ControlError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error("network weights: {0}")]
    Weights(String),
}
