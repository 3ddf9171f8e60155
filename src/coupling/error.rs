use thiserror::Error;

/// Errors of the coupled simulation. Every variant raised during a run carries
/// the simulation time at which it happened.
#[derive(Debug, Error)]
pub enum CouplingError {
    #[error("invalid parameter `{name}` = {value}: {limit}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        limit: String,
    },
    #[error("invalid command at t = {t} s: {message}")]
    InvalidCommand { t: f64, message: String },
    #[error("non-finite state at t = {t} s: {what}")]
    NonFinite { t: f64, what: String },
    #[error("the body intersects itself at t = {t} s: {detail}")]
    SelfIntersection { t: f64, detail: String },
    #[error("wake vortex {index} entered the body at t = {t} s")]
    VortexInsideBody { t: f64, index: usize },
    #[error("at t = {t} s: {source}")]
    Solver { t: f64, source: Box<crate::Error> },
    #[error("{0}")]
    Setup(Box<crate::Error>),
    #[error("saved state: {0}")]
    State(String),
}
