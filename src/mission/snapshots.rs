//! Recording a [`Simulation`]'s body and wake into a snapshot file
//! ([`crate::io::SnapshotWriter`], the format in docs/outputs.md), for the
//! command line's runs and for BioFish.fmu.
//!
//! A run without snapshots holds no recorder and does no snapshot work; a run
//! with one asks [`SnapshotRecorder::record_if_due`] after each step, which
//! compares one time unless a snapshot is due.

use std::path::Path;

use crate::coupling::Simulation;
use crate::io::{IoError, SnapshotHeader, SnapshotSchedule, SnapshotWriter};

/// The file a run's snapshots go to inside its output folder.
pub const SNAPSHOT_FILE: &str = "snapshots.jsonl";

/// A snapshot file being written from a simulation at a fixed interval.
pub struct SnapshotRecorder {
    writer: SnapshotWriter,
    schedule: SnapshotSchedule,
}

impl SnapshotRecorder {
    /// Creates `path` for snapshots of `sim` every `every` seconds (finite and
    /// > 0); `source` and `name` go into the header, with a mission's
    /// `waypoints`. Records nothing yet: call [`record_if_due`](Self::record_if_due)
    /// at t = 0 and after each step.
    pub fn create(
        path: &Path,
        every: f64,
        sim: &Simulation,
        source: &str,
        name: &str,
        waypoints: &[[f64; 2]],
    ) -> crate::Result<Self> {
        crate::check::ensure(
            every.is_finite() && every > 0.0,
            "snapshot interval",
            every,
            "must be finite and > 0 s",
        )?;
        let config = sim.config();
        let mut header = SnapshotHeader::new(source, name, every, config.dt);
        header.chord = config.chord;
        header.core_radius = sim.flow().map_or(0.0, |f| f.params().core_radius);
        header.panels = config.panels;
        header.waypoints = waypoints.to_vec();
        Ok(Self {
            writer: SnapshotWriter::create(path, &header)?,
            schedule: SnapshotSchedule::new(every, config.dt),
        })
    }

    /// Writes a frame of `sim` if one is due at its time; `waypoint` is a
    /// mission's active waypoint. Returns whether it wrote one.
    pub fn record_if_due(
        &mut self,
        sim: &Simulation,
        waypoint: Option<usize>,
    ) -> Result<bool, IoError> {
        if !self.schedule.due(sim.time()) {
            return Ok(false);
        }
        self.record(sim, waypoint)?;
        Ok(true)
    }

    /// Writes a frame of `sim` now.
    pub fn record(&mut self, sim: &Simulation, waypoint: Option<usize>) -> Result<(), IoError> {
        let o = sim.outputs();
        let vortices = sim.flow().map_or(&[][..], |f| f.vortices());
        self.writer.write(
            sim.time(),
            [o.x, o.y, o.theta],
            sim.body_circulation(),
            waypoint,
            sim.body_outline().iter().map(|p| (p.x, p.y)),
            vortices
                .iter()
                .map(|v| (v.position.x, v.position.y, v.gamma)),
        )
    }

    /// After a state at time `t` was restored: the next snapshot is due at the
    /// first multiple of the interval after `t`.
    pub fn restart_at(&mut self, t: f64) {
        self.schedule.restart_at(t);
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.writer.frames()
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        self.writer.path()
    }
}
