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
    /// A spine command refused at simulation time `t`.
    #[error("invalid command at t = {t:.6} s: {message}")]
    InvalidCommand {
        /// Simulation time, s.
        t: f64,
        /// Why the command was refused.
        message: String,
    },
    /// A coordinate, rate or output became NaN or infinite.
    #[error("non-finite state at t = {t:.6} s: {what}")]
    NonFinite {
        /// Simulation time, s.
        t: f64,
        /// Which value, and its value.
        what: String,
    },
    /// The skin crossed itself.
    #[error("the body intersects itself at t = {t:.6} s: {detail}")]
    SelfIntersection {
        /// Simulation time, s.
        t: f64,
        /// Where the skin crosses.
        detail: String,
    },
    /// A wake vortex was convected into the body.
    #[error("wake vortex {index} entered the body at t = {t:.6} s")]
    VortexInsideBody {
        /// Simulation time, s.
        t: f64,
        /// The vortex's index in the wake.
        index: usize,
    },
    /// A solver the loop calls failed at `t`.
    #[error("at t = {t:.6} s: {source}")]
    Solver {
        /// Simulation time, s.
        t: f64,
        /// The solver's error.
        source: SolverError,
    },
    /// Building the vehicle, the flow or the buffers failed.
    #[error("{0}")]
    Setup(SolverError),
    /// A saved state could not be read (format, version).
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
