//! Results files (CSV, JSON), plots and configuration files.

mod error;
pub mod plot;
pub use error::IoError;
