//! The top-level error: one variant per subsystem, each carrying that
//! subsystem's own error with the context a user needs.

use thiserror::Error;

/// Any error biofish reports.
#[derive(Debug, Error)]
pub enum Error {
    #[error("geometry: {0}")]
    Geometry(#[from] crate::geometry::GeometryError),
    #[error("flow solver: {0}")]
    Hydro(#[from] crate::hydro::HydroError),
    #[error("vehicle: {0}")]
    Body(#[from] crate::body::BodyError),
    #[error("dynamics: {0}")]
    Dynamics(#[from] crate::dynamics::DynamicsError),
    #[error("simulation: {0}")]
    Coupling(#[from] crate::coupling::CouplingError),
    #[error("control: {0}")]
    Control(#[from] crate::control::ControlError),
    #[error("script: {0}")]
    Script(#[from] crate::scripting::ScriptError),
    #[error("{0}")]
    Io(#[from] crate::io::IoError),
}

/// Shorthand for results carrying [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
