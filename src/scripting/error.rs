use thiserror::Error;

/// Errors of this subsystem.
#[derive(Debug, Error)]
pub enum ScriptError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
}
