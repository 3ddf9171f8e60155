//! Results files (CSV, JSON, snapshots) and plots: plain numbers and names, no simulation
//! types (the results CSVs of the output schema are `mission::TrajectoryCsv`).

mod csv;
mod error;
mod json;
pub mod plot;
mod snapshots;

pub use csv::CsvWriter;
pub use error::IoError;
pub use json::write_json;
pub use snapshots::{
    parse_snapshots, read_snapshots, Frame, SnapshotHeader, SnapshotSchedule, SnapshotWriter,
    Snapshots, SNAPSHOT_FORMAT, SNAPSHOT_VERSION,
};
