//! Maneuvers (Eq. 1 ramps, C-start), guidance laws and networks.

mod ann;
mod error;
mod path;

pub use ann::{Activation, Layer, Mlp};
pub use error::ControlError;
pub use path::{PathTracker, Projection, Segment, Switching};
