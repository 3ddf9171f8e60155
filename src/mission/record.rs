//! Results CSVs written from the output schema ([`crate::outputs`]): one row of
//! [`Record`] columns per call.

use std::path::Path;

use crate::coupling::Outputs;
use crate::io::{CsvWriter, IoError};
use crate::outputs::{Progress, Record, Sample};

/// A CSV of the vehicle outputs (and, for a mission, the mission columns).
pub struct TrajectoryCsv {
    record: Record,
    out: CsvWriter,
    /// The row's values, kept: writing a row allocates nothing.
    row: Vec<f64>,
}

impl TrajectoryCsv {
    /// Creates `path` and writes the header of `record`.
    pub fn create(path: &Path, record: Record) -> Result<Self, IoError> {
        Ok(Self {
            record,
            out: CsvWriter::create(path, &record.columns())?,
            row: Vec::new(),
        })
    }

    /// Writes one row; `progress` is the mission's (ignored by [`Record::Vehicle`]).
    pub fn write(&mut self, outputs: &Outputs, progress: Option<&Progress>) -> Result<(), IoError> {
        self.record
            .row_into(&Sample::new(outputs, progress), &mut self.row);
        self.out.row(&self.row)
    }
}
