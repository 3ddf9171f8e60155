use thiserror::Error;

use crate::body::BodyError;
use crate::check::InvalidParameter;
use crate::dynamics::DynamicsError;
use crate::geometry::GeometryError;
use crate::hydro::HydroError;

/// Errors of the coupled simulation. Every variant raised during a run carries
/// the simulation time at which it happened.
#[derive(Debug, Error)]
pub enum CouplingError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error("invalid command at t = {t} s: {message}")]
    InvalidCommand { t: f64, message: String },
    #[error("non-finite state at t = {t} s: {what}")]
    NonFinite { t: f64, what: String },
    #[error("the body intersects itself at t = {t} s: {detail}")]
    SelfIntersection { t: f64, detail: String },
    #[error("wake vortex {index} entered the body at t = {t} s")]
    VortexInsideBody { t: f64, index: usize },
    /// A solver the loop calls failed at `t`.
    #[error("at t = {t} s: {source}")]
    Solver { t: f64, source: SolverError },
    /// Building the vehicle, the flow or the buffers failed.
    #[error("{0}")]
    Setup(SolverError),
    #[error("saved state: {0}")]
    State(String),
}

/// An error of one of the solvers the coupled loop calls. It holds the lower
/// subsystems' errors directly (not the top-level [`crate::Error`], which wraps
/// [`CouplingError`] itself), with the same prefixes as [`crate::Error`].
#[derive(Debug, Error)]
pub enum SolverError {
    /// The skin or the panelling.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The panel method.
    #[error("flow solver: {0}")]
    Hydro(#[from] HydroError),
    /// The vehicle description.
    #[error("vehicle: {0}")]
    Body(#[from] BodyError),
    /// The multibody solvers.
    #[error("dynamics: {0}")]
    Dynamics(#[from] DynamicsError),
}
