//! Floating-base planar multibody dynamics: one serial-chain model type
//! ([`PlanarModel`]) for fixed-base chains and the free-swimming vehicle, and
//! algorithms as free functions over `(model, workspace, q, q̇, …)`:
//! CRBA ([`mass_matrix`]), RNEA ([`inverse_dynamics`], [`bias_forces`]), ABA
//! ([`forward_dynamics`]), [`hybrid_dynamics`] (prescribed spine, free base and
//! tail), [`momentum`], [`energy`], [`generalised_force`] and the time
//! [`Integrator`]s.
//!
//! Sign conventions: the equations of motion are `M(q) q̈ + h(q, q̇) = τ + f_ext`,
//! where `h` holds Coriolis, centrifugal and gravity terms, `τ` the joint (actuator,
//! spring, damper) forces and `f_ext` any external generalised force, e.g. the
//! flow's loads mapped through [`generalised_force`] or delivered directly in `Q`
//! coordinates. For the vehicle, [`crate::body::Vehicle::model`] builds the model and
//! [`crate::body::vehicle_stage`] evaluates one integrator stage of the hybrid
//! problem (spine prescribed, base and tail free, tail springs implicit when the
//! integrator asks for it).

mod aba;
mod crba;
mod error;
mod hybrid;
mod impulse;
mod integrators;
mod model;
mod momentum;
mod rnea;
pub mod spatial;

pub use aba::forward_dynamics;
pub use crba::mass_matrix;
pub use error::DynamicsError;
pub use hybrid::{hybrid_dynamics, hybrid_dynamics_into, HybridSolution};
pub use impulse::impose_rates;
pub use integrators::{Implicit, Integrator, Stage, StepBuffers};
pub use model::{Joint, JointKind, PlanarModel, RigidBody, Workspace};
pub use momentum::{energy, generalised_force, momentum, PointLoad};
pub use rnea::{bias_forces, inverse_dynamics};
