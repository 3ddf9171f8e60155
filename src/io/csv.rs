//! A small CSV writer for results: a header of named columns, then rows of
//! numbers. Rows are flushed as they are written, so a run that stops early
//! keeps everything written up to then.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::IoError;

/// Writes rows of `f64` under a fixed header.
pub struct CsvWriter {
    path: PathBuf,
    out: BufWriter<File>,
    columns: usize,
    /// The row being formatted, kept between rows.
    line: String,
}

impl CsvWriter {
    /// Creates (or truncates) `path`, making its parent folders, and writes the header.
    pub fn create<S: AsRef<str>>(path: &Path, header: &[S]) -> Result<Self, IoError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| file_error(dir, e))?;
        }
        let file = File::create(path).map_err(|e| file_error(path, e))?;
        let mut writer = Self {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            columns: header.len(),
            line: String::new(),
        };
        for (i, name) in header.iter().enumerate() {
            if i > 0 {
                writer.line.push(',');
            }
            writer.line.push_str(name.as_ref());
        }
        writer.write_line()?;
        Ok(writer)
    }

    /// Writes one row; its length must match the header.
    pub fn row(&mut self, values: &[f64]) -> Result<(), IoError> {
        if values.len() != self.columns {
            return Err(IoError::Format {
                path: self.path.clone(),
                message: format!(
                    "row has {} values for {} columns",
                    values.len(),
                    self.columns
                ),
            });
        }
        // Each number as `format!("{v}")` writes it, into one buffer: no
        // string a value.
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            write!(self.line, "{v}").expect("formatting into a String cannot fail");
        }
        self.write_line()
    }

    /// Writes the buffered line and its newline, and flushes.
    fn write_line(&mut self) -> Result<(), IoError> {
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .and_then(|_| self.out.flush())
            .map_err(|e| file_error(&self.path, e))
    }
}

fn file_error(path: &Path, source: std::io::Error) -> IoError {
    IoError::File {
        path: path.to_path_buf(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_rows_round_trip_exactly() {
        let dir = std::env::temp_dir().join(format!("biofish-csv-{}", std::process::id()));
        let path = dir.join("sub/a.csv");
        let mut w = CsvWriter::create(&path, &["t", "x"]).unwrap();
        w.row(&[0.1, 1.0 / 3.0]).unwrap();
        assert!(w.row(&[1.0]).is_err());
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,x"));
        let x: f64 = lines
            .next()
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(x, 1.0 / 3.0);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
