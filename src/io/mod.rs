//! Results files (CSV, JSON), plots and configuration files.

mod csv;
mod error;
pub mod plot;

pub use csv::CsvWriter;
pub use error::IoError;
