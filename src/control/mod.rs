//! Maneuvers (Eq. 1 ramps, C-start), guidance laws and networks.

mod circle;

pub use circle::fit_circle;
