use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors building the body geometry.
#[derive(Debug, Error)]
pub enum GeometryError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The joint angles bend the body so far that its skin crosses itself.
    #[error(
        "joint angles `q` make the skin intersect itself ({detail}); \
         the bend must stay below the point where the skin folds or touches"
    )]
    SelfIntersection {
        /// Where the skin crosses.
        detail: String,
    },
    /// A section coordinate file that cannot be used, at `file` or `file:line`.
    #[error("section file {location}: {detail}")]
    SectionFile {
        /// The file, or `file:line`.
        location: String,
        /// What is wrong with it.
        detail: String,
    },
}
