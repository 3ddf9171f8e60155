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
    /// The joint angles bend the body so far that its skin crosses itself.
    #[error(
        "joint angles `q` make the skin intersect itself ({detail}); \
         the bend must stay below the point where the skin folds or touches"
    )]
    SelfIntersection { detail: String },
    /// A section coordinate file that cannot be used, at `file` or `file:line`.
    #[error("section file {location}: {detail}")]
    SectionFile { location: String, detail: String },
}
