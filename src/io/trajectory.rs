//! Per-step results of a coupled run as CSV: one row of [`Outputs`] a step.

use std::path::Path;

use super::{CsvWriter, IoError};
use crate::coupling::Outputs;

/// Column names, in the order [`outputs_row`] writes them.
pub fn outputs_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "t",
        "x",
        "y",
        "theta",
        "u",
        "v",
        "omega",
        "speed",
        "tail_root",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend((1..=6).map(|i| format!("q{i}")));
    h.extend((7..=16).map(|i| format!("q{i}")));
    h.extend((1..=6).map(|i| format!("torque{i}")));
    h.extend(
        [
            "force_x",
            "force_y",
            "moment",
            "power",
            "energy",
            "gamma_total",
            "n_wake",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    h
}

/// The values of one row, matching [`outputs_header`].
pub fn outputs_row(o: &Outputs) -> Vec<f64> {
    let mut r = vec![
        o.t,
        o.x,
        o.y,
        o.theta,
        o.u,
        o.v,
        o.omega,
        o.speed,
        o.tail_root,
    ];
    r.extend(o.joint_angles);
    r.extend(o.tail_angles);
    r.extend(o.joint_torques);
    r.extend([
        o.force_x,
        o.force_y,
        o.moment,
        o.power,
        o.energy,
        o.gamma_total,
        o.n_wake as f64,
    ]);
    r
}

/// A CSV of [`Outputs`], one row per call to [`write`](Self::write).
pub struct TrajectoryWriter(CsvWriter);

impl TrajectoryWriter {
    pub fn create(path: &Path) -> Result<Self, IoError> {
        Ok(Self(CsvWriter::create(path, &outputs_header())?))
    }

    pub fn write(&mut self, o: &Outputs) -> Result<(), IoError> {
        self.0.row(&outputs_row(o))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_row_have_the_same_width() {
        assert_eq!(
            outputs_header().len(),
            outputs_row(&Outputs::default()).len()
        );
        assert!(outputs_header().contains(&"torque6".to_string()));
    }
}
