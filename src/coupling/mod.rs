//! The fluid–structure time loop and the [`Simulation`] facade that the CLI,
//! the Lua layer and the FMU drive.

mod cases;
mod command;
mod config;
mod drag;
mod drive;
mod error;
mod free_plunge;
mod simulation;

pub use cases::{Deviation, Maneuver};
pub use command::SpineCommand;
pub use config::{CouplingScheme, DragModel, SimConfig};
pub use drag::ittc57;
pub use error::CouplingError;
pub use free_plunge::{theodorsen_free_plunge, FreePlunge, FreePlungeCase, FreePlungeSample};
pub use simulation::{Outputs, Simulation, HEADING_OFFSET, STATE_FORMAT_VERSION};
