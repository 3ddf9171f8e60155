use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the multibody solvers.
#[derive(Debug, Error)]
pub enum DynamicsError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error("`{what}` has length {got}, expected {expected}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("`{what}`[{index}] = {value} is not finite")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    #[error(
        "prescribed coordinate {index} is out of range or listed twice (model has {n} coordinates)"
    )]
    BadPrescribed { index: usize, n: usize },
    #[error("the {what} mass matrix is not positive definite")]
    NotPositiveDefinite { what: &'static str },
}
