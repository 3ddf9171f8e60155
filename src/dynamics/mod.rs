//! Floating-base planar multibody dynamics: one serial-chain model type
//! ([`PlanarModel`]) for fixed-base chains and the free-swimming vehicle, and
//! algorithms as free functions over `(model, workspace, q, q̇, …)`:
//! CRBA ([`mass_matrix`]), RNEA ([`inverse_dynamics`], [`bias_forces`]), ABA
//! ([`forward_dynamics`]), [`hybrid_dynamics`] (prescribed spine, free base and
//! tail), [`momentum`], [`energy`], [`generalised_force`] and the time
//! [`Integrator`]s.

mod aba;
mod crba;
mod error;
mod hybrid;
mod integrators;
mod model;
mod momentum;
mod pendulum;
mod rnea;
pub mod spatial;

pub use aba::forward_dynamics;
pub use crba::mass_matrix;
pub use error::DynamicsError;
pub use hybrid::{hybrid_dynamics, HybridSolution};
pub use integrators::{Implicit, Integrator, Stage};
pub use model::{Joint, JointKind, PlanarModel, RigidBody, Workspace};
pub use momentum::{energy, generalised_force, momentum, PointLoad};
pub use pendulum::{prescribed_motion, DoublePendulum};
pub use rnea::{bias_forces, inverse_dynamics};
