use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the control subsystem: path geometry and networks.
#[derive(Debug, Error)]
pub enum ControlError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A weights file could not be read or parsed.
    #[error("network weights: {0}")]
    Weights(String),
}
