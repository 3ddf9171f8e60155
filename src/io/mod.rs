//! Results files (CSV, JSON), plots and configuration files.

mod error;
pub use error::IoError;
