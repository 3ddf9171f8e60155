use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the flow solver.
#[derive(Debug, Error)]
pub enum HydroError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The panel system could not be solved (degenerate or self-intersecting body).
    #[error("the panel system is singular: {0}")]
    Singular(String),
    /// A wake vortex was convected into the body.
    #[error("wake vortex {index} at ({x}, {y}) entered the body")]
    VortexInsideBody {
        /// The vortex's index in the wake.
        index: usize,
        /// Its position, m.
        x: f64,
        /// Its position, m.
        y: f64,
    },
    /// A non-finite number appeared in the solution.
    #[error("non-finite {what} in the flow solution")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
}
