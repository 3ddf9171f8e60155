//! See the crate documentation and DESIGN.md.

mod error;
pub use error::ScriptError;
