//! The results of a run in `--out DIR`: `results.csv` (streamed, flushed
//! after every row, so a run that stops keeps what it wrote), the plots
//! (`trajectory.svg`, one `<column>.svg` per plotted variable) and
//! `summary.json`.

use std::path::{Path, PathBuf};

use biofish::io::plot::{line_chart, Chart, Series};
use biofish::io::{write_json, CsvWriter};

use crate::error::CosimError;

/// The CSV of the run and the columns kept for the plots.
pub struct Recorder {
    dir: PathBuf,
    csv: CsvWriter,
    /// Column names after `time`.
    pub columns: Vec<String>,
    times: Vec<f64>,
    data: Vec<Vec<f64>>,
}

impl Recorder {
    /// Creates `dir/results.csv` with the header `time,<columns>`.
    pub fn create(dir: &Path, columns: Vec<String>) -> Result<Recorder, CosimError> {
        std::fs::create_dir_all(dir).map_err(|e| CosimError::output(dir, e))?;
        let path = dir.join("results.csv");
        let mut header = vec!["time".to_string()];
        header.extend(columns.iter().cloned());
        let csv = CsvWriter::create(&path, &header).map_err(|e| CosimError::output(&path, e))?;
        Ok(Recorder {
            dir: dir.to_path_buf(),
            csv,
            data: vec![Vec::new(); columns.len()],
            columns,
            times: Vec::new(),
        })
    }

    /// Writes (and flushes) one row.
    pub fn row(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        let mut line = Vec::with_capacity(values.len() + 1);
        line.push(time);
        line.extend_from_slice(values);
        let path = self.dir.join("results.csv");
        self.csv
            .row(&line)
            .map_err(|e| CosimError::output(&path, e))?;
        self.times.push(time);
        for (column, v) in self.data.iter_mut().zip(values) {
            column.push(*v);
        }
        Ok(())
    }

    /// The last row's values, by column name.
    pub fn last(&self) -> Vec<(String, f64)> {
        self.columns
            .iter()
            .zip(&self.data)
            .filter_map(|(c, d)| d.last().map(|v| (c.clone(), *v)))
            .collect()
    }

    fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(&self.data[i])
    }

    /// Draws the trajectory (if given) and each variable against time;
    /// returns the files written.
    pub fn plots(
        &self,
        trajectory: Option<&(String, String)>,
        variables: &[String],
    ) -> Result<Vec<String>, CosimError> {
        let mut written = Vec::new();
        if let Some((x, y)) = trajectory {
            if let (Some(xs), Some(ys)) = (self.column(x), self.column(y)) {
                let points: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
                let path = self.dir.join("trajectory.svg");
                line_chart(
                    &path,
                    &Chart {
                        title: "Trajectory",
                        x_label: x,
                        y_label: y,
                        equal_axes: true,
                    },
                    &[Series {
                        name: "path",
                        points: &points,
                    }],
                )
                .map_err(|e| CosimError::output(&path, e))?;
                written.push("trajectory.svg".to_string());
            }
        }
        for name in variables {
            let Some(values) = self.column(name) else {
                continue;
            };
            let points: Vec<(f64, f64)> = self
                .times
                .iter()
                .copied()
                .zip(values.iter().copied())
                .collect();
            let file = format!("{}.svg", file_stem(name));
            let path = self.dir.join(&file);
            line_chart(
                &path,
                &Chart {
                    title: name,
                    x_label: "time (s)",
                    y_label: name,
                    equal_axes: false,
                },
                &[Series {
                    name,
                    points: &points,
                }],
            )
            .map_err(|e| CosimError::output(&path, e))?;
            written.push(file);
        }
        Ok(written)
    }

    /// Writes `summary.json`.
    pub fn summary(&self, summary: &serde_json::Value) -> Result<(), CosimError> {
        let path = self.dir.join("summary.json");
        write_json(&path, summary).map_err(|e| CosimError::output(&path, e))
    }
}

/// A file name for a column: `fish.joint_angle[1]` → `fish.joint_angle_1`.
pub fn file_stem(column: &str) -> String {
    column
        .chars()
        .filter_map(|c| match c {
            '[' => Some('_'),
            ']' => None,
            c if c.is_ascii_alphanumeric() || c == '.' || c == '_' || c == '-' => Some(c),
            _ => Some('_'),
        })
        .collect()
}
