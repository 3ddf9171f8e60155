use thiserror::Error;

/// Errors of this subsystem.
#[derive(Debug, Error)]
pub enum HydroError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
}
