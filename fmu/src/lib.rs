//! BioFish.fmu: the biofish vehicle as an FMI 2.0 Co-Simulation FMU. Glue only:
//! the physics lives in the `biofish` library.
//!
//! - [`variables`]: the variable table, the single source of modelDescription.xml;
//! - [`instance`]: one slave, safe Rust behind every `fmi2*` call, with its
//!   [`state`] machine, [`logger`], [`parameters`] and FMU-state [`model`];
//! - [`stepping`]: how the fixed internal step serves any communication step;
//! - [`uri`]: the resource-location URI;
//! - [`model_description`], [`documentation`]: generated descriptions;
//! - `ffi`: the C boundary, the only place with `unsafe` and `extern "C"`.

pub mod documentation;
mod ffi;
pub mod instance;
pub mod logger;
pub mod mission;
pub mod model;
pub mod model_description;
pub mod parameters;
pub mod state;
mod status;
pub mod stepping;
pub mod uri;
pub mod variables;

pub use status::Status;
