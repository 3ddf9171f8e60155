//! Results files (CSV, JSON), plots and configuration files.

mod csv;
mod error;
mod json;
pub mod plot;
mod trajectory;

pub use csv::CsvWriter;
pub use error::IoError;
pub use json::write_json;
pub use trajectory::{outputs_header, outputs_row, TrajectoryWriter};
