//! Maneuvers (Eq. 1 ramps, C-start), guidance laws and networks.

mod ann;
mod circle;
mod error;
mod path;
mod ramp;
mod schedule;
mod spine;

pub use ann::{Activation, Layer, Mlp, MLP_FORMAT};
pub use circle::fit_circle;
pub use error::ControlError;
pub use path::{PathTracker, Projection, Segment, Switching};
pub use ramp::{fifth_order_ramp, QuinticSegment};
pub use schedule::{
    AngleProfile, SpineSchedule, FAST_START_LIMIT, FAST_START_LIMIT_DEG, NAVIGATION_LIMIT,
    NAVIGATION_LIMIT_DEG,
};
pub use spine::{SpineShape, SpineState};
