use thiserror::Error;

/// Errors building the body geometry.
#[derive(Debug, Error)]
pub enum GeometryError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
}
