use thiserror::Error;

/// Errors of the flow solver.
#[derive(Debug, Error)]
pub enum HydroError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
    /// The panel system could not be solved (degenerate or self-intersecting body).
    #[error("the panel system is singular: {0}")]
    Singular(String),
    /// A wake vortex was convected into the body.
    #[error("wake vortex {index} at ({x}, {y}) entered the body")]
    VortexInsideBody { index: usize, x: f64, y: f64 },
    /// A non-finite number appeared in the solution.
    #[error("non-finite {what} in the flow solution")]
    NonFinite { what: &'static str },
}

impl HydroError {
    pub(crate) fn invalid(
        name: &'static str,
        value: impl ToString,
        limit: impl Into<String>,
    ) -> Self {
        Self::InvalidParameter {
            name,
            value: value.to_string(),
            limit: limit.into(),
        }
    }
}
