//! BioFish.fmu: the biofish vehicle as an FMI 2.0 Co-Simulation FMU. Glue only:
//! the physics lives in the `biofish` library.
//!
//! - [`variables`]: the variable table, the single source of modelDescription.xml;
//! - [`instance`]: one slave, safe Rust behind every `fmi2*` call, with its
//!   [`state`] machine, [`logger`], [`parameters`] and FMU-state [`model`];
//! - [`stepping`]: how the fixed internal step serves any communication step;
//! - [`uri`]: the resource-location URI;
//! - [`model_description`], [`documentation`]: generated descriptions;
//! - [`error`]: [`FmuError`], why a call failed, turned into a status and a
//!   log message by the instance;
//! - `ffi`: the C boundary, the only place with `unsafe` and `extern "C"`.

#![deny(unsafe_code)]

pub mod documentation;
pub mod error;
#[allow(unsafe_code)]
mod ffi;
pub mod instance;
pub mod logger;
pub mod mission;
pub mod model;
pub mod model_description;
pub mod parameters;
pub mod pilot;
pub mod state;
mod status;
pub mod stepping;
pub mod uri;
pub mod variables;

pub use error::FmuError;
pub use status::Status;
