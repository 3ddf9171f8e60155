//! Results files (CSV, JSON) and plots: plain numbers and names, no simulation
//! types (the results CSVs of the output schema are `mission::TrajectoryCsv`).

mod csv;
mod error;
mod json;
pub mod plot;

pub use csv::CsvWriter;
pub use error::IoError;
pub use json::write_json;
