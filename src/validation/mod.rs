//! The validation cases: analytic and published results the solvers are
//! checked against, each with the driver that reproduces it. Tests, the CLI
//! (`biofish airfoil`, `biofish validate`) and benchmarks share them.
//!
//! - Rigid foils in a flow, one [`RigidFoil`] (section, chord, speed, panels,
//!   time step, pitch, pivot, flow parameters) stepped by one loop
//!   ([`FoilRun`]): the canonical motions of the panel method
//!   ([`AirfoilCase`]: steady incidence, Wagner's impulsive start, Theodorsen's
//!   and Garrick's plunge, pitch) and the seed's Fig. 4 free plunge
//!   ([`FreePlungeCase`]);
//! - thin-aerofoil theory ([`theory`]: Theodorsen, Garrick, Wagner–Jones) and
//!   the linear free plunge ([`theodorsen_free_plunge`]);
//! - the double compound pendulum in closed form ([`DoublePendulum`]) and the
//!   seed's two multibody validations on it (its Figs. 6 and 8:
//!   [`torque_history`], [`replay_torques`]).

mod airfoil;
mod free_plunge;
mod pendulum;
mod pendulum_cases;
mod rigid_foil;
pub mod theory;

pub use airfoil::{AirfoilCase, AirfoilMotion, AirfoilSample};
pub use free_plunge::{theodorsen_free_plunge, FreePlunge, FreePlungeCase, FreePlungeSample};
pub use pendulum::{prescribed_motion, DoublePendulum};
pub use pendulum_cases::{prescribed_torques, replay_torques, torque_history, AngleRow, TorqueRow};
pub use rigid_foil::{FoilRun, RigidFoil};
