//! The fluid–structure time loop and the [`Simulation`] facade that the CLI,
//! the Lua layer and the FMU drive.

mod cases;
mod command;
mod config;
mod drag;
mod drive;
mod error;
mod extrapolation;
mod outputs;
mod simulation;
mod snapshot;
mod stage;
mod state;
mod stepper;

/// The near-body rule's setting ([`SimConfig::near_body`]) and its log.
pub use crate::hydro::{NearBody, NearBodyEvent, NearBodyStage};
pub use cases::{Deviation, Maneuver};
pub use command::SpineCommand;
pub use config::{CouplingScheme, DragModel, SimConfig, MAX_SPEED};
pub use drag::ittc57;
pub use drive::SpineSetpoints;
pub use error::{CouplingError, SolverError};
pub use outputs::Outputs;
pub use simulation::Simulation;
pub use snapshot::STATE_FORMAT_VERSION;
pub use state::HEADING_OFFSET;
