//! `biofish-cosim`: a co-simulation master for FMI 2.0 Co-Simulation FMUs,
//! driven by a system file written in Lua (`docs/cosim.md`).
//!
//! - [`system`]: the system file, evaluated in the project's Lua sandbox
//!   ([`biofish::scripting::Sandbox`]) and checked key by key;
//! - [`master`]: loads the FMUs (the `fmi` crate), resolves names, types and
//!   causalities, initializes as libcosim does and steps by Jacobi or
//!   Gauss–Seidel ([`graph`] orders the latter), rolling back on `fmi2Discard`;
//! - [`callback`]: the per-step Lua callback `on_step(t, sys)`;
//! - [`output`]: the CSV, plots and summary of a run;
//! - [`ssp`]: the same system as an SSP 1.0 package for libcosim.
//!
//! This crate is apart from `biofish` because the `fmi` crate needs libclang
//! to build; `biofish cosim` runs the `biofish-cosim` executable.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod callback;
pub mod error;
pub mod graph;
pub mod logsink;
pub mod master;
pub mod output;
pub mod slave;
pub mod ssp;
pub mod system;
pub mod value;

pub use error::CosimError;
pub use master::{run, Options, Outcome};
pub use system::{load, load_text, Algorithm, System};
