//! biofish: a simulator of a biomimetic, fish-like underwater vehicle.
//!
//! A six-vertebra actuated spine and a passive ten-link flexible tail swim in a
//! 2-D unsteady panel-method flow with a free vortex wake, following Galls &
//! Rediniotis, "Development of a Computational Hydrodynamic Model for a
//! Biomimetic Underwater Autonomous Vehicle", AIAA J. 45(5), 2007.
//!
//! Layout (see `docs/` and the README): data apart from algorithms.
//! - [`geometry`]: NACA thickness, link chain, spline skin, panelling;
//! - [`hydro`]: the unsteady panel solver, wake and loads;
//! - [`body`]: the `Vehicle` description (links, masses, springs) and shape kinematics;
//! - [`dynamics`]: floating-base multibody (CRBA, RNEA, hybrid dynamics, integrators);
//! - [`coupling`]: the fluid–structure time loop and the [`coupling::Simulation`] facade;
//! - [`control`]: maneuvers, guidance laws and networks;
//! - [`outputs`]: the output schema, one name per quantity for the CSVs, Lua and the FMU;
//! - [`scripting`]: the embedded Lua;
//! - [`mission`]: the closed guidance loop, results CSVs and standard plots;
//! - [`training`]: the navigation and acceleration training grids and Levenberg–Marquardt;
//! - [`io`]: results files and plots (no simulation types);
//! - [`validation`]: the validation cases (rigid foils, thin-aerofoil theory,
//!   the double pendulum) shared by tests, CLI and benchmarks;
//! - [`check`]: the one invalid-parameter error and its checks.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod body;
mod buffer;
pub mod check;
pub mod control;
pub mod coupling;
pub mod dynamics;
pub mod error;
pub mod geometry;
pub mod hydro;
pub mod io;
pub mod mission;
pub mod outputs;
pub mod render;
pub mod scripting;
pub mod training;
pub mod validation;

pub use error::{Error, Result};
