use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the multibody solvers.
#[derive(Debug, Error)]
pub enum DynamicsError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A vector or matrix argument of the wrong size.
    #[error("`{what}` has length {got}, expected {expected}")]
    Dimension {
        /// The argument.
        what: &'static str,
        /// The size the model needs.
        expected: usize,
        /// The size given.
        got: usize,
    },
    /// A non-finite entry of a coordinate-sized argument.
    #[error("`{what}`[{index}] = {value} is not finite")]
    NonFinite {
        /// The argument.
        what: &'static str,
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A prescribed coordinate outside the model or given twice.
    #[error(
        "prescribed coordinate {index} is out of range or listed twice (model has {n} coordinates)"
    )]
    BadPrescribed {
        /// The coordinate.
        index: usize,
        /// The model's number of coordinates.
        n: usize,
    },
    /// A mass matrix that cannot be factorised.
    #[error("the {what} mass matrix is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix (`joint-space`, `articulated-body`, …).
        what: &'static str,
    },
}
