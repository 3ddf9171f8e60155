//! The articulated vehicle: links, base body, mass properties, tail springs
//! and dampers ([`Vehicle`]), the default mass distribution
//! ([`distribution`]) and the tail's natural modes in water ([`tail_modes_in_water`]).

pub mod distribution;
mod error;
mod link;
mod stage;
mod tail;
mod vehicle;

pub use error::BodyError;
pub use link::{BaseBody, Link};
pub(crate) use stage::stage_with_extra;
pub use stage::vehicle_stage;
pub use tail::{flat_plate_added_mass, tail_modes_in_water, TailModes};
pub use vehicle::{Vehicle, VehicleSpec, DEFAULT_TAIL_DAMPING, DEFAULT_TAIL_STIFFNESS};
