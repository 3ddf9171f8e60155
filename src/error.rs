//! The top-level error: one variant per subsystem, each carrying that
//! subsystem's own error with the context a user needs.

use thiserror::Error;

/// Any error biofish reports.
#[derive(Debug, Error)]
pub enum Error {
    /// The skin and the panelling.
    #[error("geometry: {0}")]
    Geometry(#[from] crate::geometry::GeometryError),
    /// The panel method.
    #[error("flow solver: {0}")]
    Hydro(#[from] crate::hydro::HydroError),
    /// The vehicle description.
    #[error("vehicle: {0}")]
    Body(#[from] crate::body::BodyError),
    /// The multibody solvers.
    #[error("dynamics: {0}")]
    Dynamics(#[from] crate::dynamics::DynamicsError),
    /// The coupled time loop.
    #[error("simulation: {0}")]
    Coupling(#[from] crate::coupling::CouplingError),
    /// Path geometry and networks.
    #[error("control: {0}")]
    Control(#[from] crate::control::ControlError),
    /// The Lua layer.
    #[error("script: {0}")]
    Script(#[from] crate::scripting::ScriptError),
    /// Results and configuration files.
    #[error("{0}")]
    Io(#[from] crate::io::IoError),
    /// Pictures of a run.
    #[error("render: {0}")]
    Render(#[from] crate::render::RenderError),
    /// An option or parameter out of its range.
    #[error("{0}")]
    Invalid(#[from] crate::check::InvalidParameter),
    /// Training data and network training.
    #[error("{0}")]
    Training(#[from] crate::training::TrainingError),
}

/// Shorthand for results carrying [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
