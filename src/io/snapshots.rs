//! The snapshot file: the body outline and the wake vortices at regular
//! instants of a run, for pictures (`biofish render`) and for checks (Kelvin's
//! theorem from the recorded circulations).
//!
//! JSON lines (docs/outputs.md, "Snapshots"): a first header line
//! `{"format":"biofish-snapshots","version":1,...}` ([`SnapshotHeader`]), then one
//! line per instant ([`Frame`]). The writer flushes every line, so a run that is
//! interrupted keeps every instant written before it stopped. Positions are
//! written to 1 µm, times, poses and circulations to the shortest text that
//! reads back to the same bits.
//!
//! [`read_snapshots`] refuses a file that is not a snapshot file, a newer
//! version, a malformed or truncated line, each with the line number.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::IoError;

/// The `format` of the header line.
pub const SNAPSHOT_FORMAT: &str = "biofish-snapshots";
/// The layout version this library writes and reads.
pub const SNAPSHOT_VERSION: u32 = 1;

/// The first line of a snapshot file: what the frames describe.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SnapshotHeader {
    /// Always [`SNAPSHOT_FORMAT`].
    pub format: String,
    /// [`SNAPSHOT_VERSION`] when written by this library.
    pub version: u32,
    /// What wrote it: `run`, `maneuver`, `airfoil` or `fmu`.
    pub source: String,
    /// A name for the run (the mission's or the maneuver's).
    pub name: String,
    /// Interval between snapshots, s.
    pub interval: f64,
    /// Internal time step of the run, s.
    pub dt: f64,
    /// Body length, m.
    pub chord: f64,
    /// Core radius of the wake vortices, m.
    pub core_radius: f64,
    /// Number of surface panels (`body` holds panels + 1 nodes).
    pub panels: usize,
    /// A mission's waypoints (x, y), m; empty without a mission.
    #[serde(default)]
    pub waypoints: Vec<[f64; 2]>,
}

impl SnapshotHeader {
    /// A header of the current format and version.
    pub fn new(source: &str, name: &str, interval: f64, dt: f64) -> Self {
        Self {
            format: SNAPSHOT_FORMAT.into(),
            version: SNAPSHOT_VERSION,
            source: source.into(),
            name: name.into(),
            interval,
            dt,
            chord: 1.0,
            core_radius: 0.0,
            panels: 0,
            waypoints: Vec::new(),
        }
    }
}

/// One instant.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Simulation time, s.
    pub t: f64,
    /// Centre of mass x, y (m) and heading (rad) of the vehicle; for a rigid
    /// foil its pivot and nose-up incidence.
    pub pose: [f64; 3],
    /// Circulation of the body not yet in the free wake (bound plus the
    /// vortex being shed), m²/s: with the wake's, it sums to zero (Kelvin).
    pub gamma_body: f64,
    /// A mission's active waypoint (0-based), if any.
    #[serde(default)]
    pub waypoint: Option<usize>,
    /// The panel nodes in the inertial frame, flat `[x0, y0, x1, y1, ...]`, m;
    /// the last node equals the first (a closed outline).
    pub body: Vec<f64>,
    /// The free wake vortices, flat `[x, y, Γ, x, y, Γ, ...]` (m, m, m²/s;
    /// Γ counter-clockwise positive).
    pub wake: Vec<f64>,
}

impl Frame {
    /// The body nodes as (x, y) pairs.
    pub fn body_nodes(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.body.chunks_exact(2).map(|p| (p[0], p[1]))
    }

    /// The wake vortices as (x, y, Γ).
    pub fn vortices(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.wake.chunks_exact(3).map(|v| (v[0], v[1], v[2]))
    }

    /// Total circulation of the free wake, m²/s.
    pub fn wake_circulation(&self) -> f64 {
        self.vortices().map(|v| v.2).sum()
    }
}

/// Writes a snapshot file line by line, each line flushed.
pub struct SnapshotWriter {
    path: PathBuf,
    out: BufWriter<File>,
    line: String,
    frames: u64,
}

impl SnapshotWriter {
    /// Creates (truncates) `path`, its folder if needed, and writes the header.
    pub fn create(path: &Path, header: &SnapshotHeader) -> Result<Self, IoError> {
        let file_error = |source| IoError::File {
            path: path.to_path_buf(),
            source,
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(file_error)?;
        }
        let file = File::create(path).map_err(file_error)?;
        let mut w = Self {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            line: String::new(),
            frames: 0,
        };
        let text = serde_json::to_string(header).map_err(|e| IoError::Format {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        w.line = text;
        w.finish_line()?;
        Ok(w)
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Writes one frame from its parts: `body` nodes and `wake` vortices
    /// (x, y, Γ) as iterators, so the caller copies nothing.
    pub fn write(
        &mut self,
        t: f64,
        pose: [f64; 3],
        gamma_body: f64,
        waypoint: Option<usize>,
        body: impl Iterator<Item = (f64, f64)>,
        wake: impl Iterator<Item = (f64, f64, f64)>,
    ) -> Result<(), IoError> {
        let l = &mut self.line;
        l.clear();
        // `{}` of an f64 is the shortest text that reads back to the same bits.
        let _ = write!(
            l,
            "{{\"t\":{},\"pose\":[{},{},{}],\"gamma_body\":{},\"waypoint\":",
            num(t),
            num(pose[0]),
            num(pose[1]),
            num(pose[2]),
            num(gamma_body)
        );
        match waypoint {
            Some(i) => {
                let _ = write!(l, "{i}");
            }
            None => l.push_str("null"),
        }
        l.push_str(",\"body\":[");
        for (i, (x, y)) in body.enumerate() {
            if i > 0 {
                l.push(',');
            }
            let _ = write!(l, "{},{}", pos(x), pos(y));
        }
        l.push_str("],\"wake\":[");
        for (i, (x, y, g)) in wake.enumerate() {
            if i > 0 {
                l.push(',');
            }
            let _ = write!(l, "{},{},{}", pos(x), pos(y), num(g));
        }
        l.push_str("]}");
        self.finish_line()?;
        self.frames += 1;
        Ok(())
    }

    /// Writes a [`Frame`].
    pub fn write_frame(&mut self, f: &Frame) -> Result<(), IoError> {
        self.write(
            f.t,
            f.pose,
            f.gamma_body,
            f.waypoint,
            f.body_nodes(),
            f.vortices(),
        )
    }

    fn finish_line(&mut self) -> Result<(), IoError> {
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .and_then(|()| self.out.flush())
            .map_err(|source| IoError::File {
                path: self.path.clone(),
                source,
            })
    }
}

/// A finite number as JSON (non-finite values, which no valid state has, as null).
struct Num(f64, bool);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.0.is_finite(), self.1) {
            (false, _) => f.write_str("null"),
            (true, true) => write!(f, "{:.6}", self.0),
            (true, false) => write!(f, "{}", self.0),
        }
    }
}

fn num(x: f64) -> Num {
    Num(x, false)
}

fn pos(x: f64) -> Num {
    Num(x, true)
}

/// A snapshot file read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshots {
    /// The header line.
    pub header: SnapshotHeader,
    /// The frames, in time order.
    pub frames: Vec<Frame>,
}

/// Reads a snapshot file. A frame whose time is not after the one before it
/// replaces the frames from its time on: an FMU rolled back to an earlier state
/// records that stretch again. Errors name the file, the line and the problem.
pub fn read_snapshots(path: &Path) -> Result<Snapshots, IoError> {
    let file = File::open(path).map_err(|source| IoError::File {
        path: path.to_path_buf(),
        source,
    })?;
    parse_snapshots(BufReader::new(file), path)
}

/// [`read_snapshots`] of any reader; `path` names it in errors.
pub fn parse_snapshots(reader: impl BufRead, path: &Path) -> Result<Snapshots, IoError> {
    let bad = |message: String| IoError::Format {
        path: path.to_path_buf(),
        message,
    };
    let mut lines = LinesWithEnds(reader);
    let first = lines
        .next()
        .map_err(|e| bad(e.to_string()))?
        .ok_or_else(|| bad("empty file: no snapshot header".into()))?;
    let value: serde_json::Value = serde_json::from_str(first.0.trim_end())
        .map_err(|_| bad("not a biofish snapshot file: the first line is not JSON".into()))?;
    let format = value.get("format").and_then(|f| f.as_str());
    if format != Some(SNAPSHOT_FORMAT) {
        return Err(bad(format!(
            "not a biofish snapshot file: format {}, expected \"{SNAPSHOT_FORMAT}\"",
            format.map_or("missing".to_string(), |f| format!("\"{f}\""))
        )));
    }
    match value.get("version").and_then(|v| v.as_u64()) {
        Some(v) if v == SNAPSHOT_VERSION as u64 => {}
        Some(v) => {
            return Err(bad(format!(
                "snapshot format version {v}; this biofish reads version {SNAPSHOT_VERSION}"
            )))
        }
        None => return Err(bad("line 1: the header has no version".into())),
    }
    let header: SnapshotHeader =
        serde_json::from_value(value).map_err(|e| bad(format!("line 1: header: {e}")))?;
    let mut frames: Vec<Frame> = Vec::new();
    let mut n = 1;
    while let Some((line, ended)) = lines.next().map_err(|e| bad(e.to_string()))? {
        n += 1;
        if line.trim().is_empty() {
            continue;
        }
        let frame: Frame = match serde_json::from_str(line.trim_end()) {
            Ok(f) => f,
            Err(_) if !ended => {
                return Err(bad(format!(
                    "line {n}: truncated (the run stopped while writing it); {} complete frames before it",
                    frames.len()
                )))
            }
            Err(e) => return Err(bad(format!("line {n}: {e}"))),
        };
        if frame.body.len() % 2 != 0 || frame.wake.len() % 3 != 0 {
            return Err(bad(format!(
                "line {n}: `body` needs (x, y) pairs and `wake` (x, y, gamma) triples"
            )));
        }
        if !frame.t.is_finite() {
            return Err(bad(format!("line {n}: non-finite time")));
        }
        while frames.last().is_some_and(|last| last.t >= frame.t) {
            frames.pop();
        }
        frames.push(frame);
    }
    Ok(Snapshots { header, frames })
}

/// Lines with whether each ended in a newline (a last line without one may
/// have been cut short).
struct LinesWithEnds<R>(R);

impl<R: BufRead> LinesWithEnds<R> {
    fn next(&mut self) -> std::io::Result<Option<(String, bool)>> {
        let mut s = String::new();
        if self.0.read_line(&mut s)? == 0 {
            return Ok(None);
        }
        let ended = s.ends_with('\n');
        Ok(Some((s, ended)))
    }
}

/// When snapshots are due: at t = 0 and at the first step at or after each
/// multiple of the interval (every step if the interval is shorter than it).
#[derive(Clone, Debug)]
pub struct SnapshotSchedule {
    every: f64,
    tolerance: f64,
    next: f64,
}

impl SnapshotSchedule {
    /// A schedule of one snapshot every `every` seconds (finite, > 0) of a run
    /// stepping by `dt`.
    pub fn new(every: f64, dt: f64) -> Self {
        Self {
            every,
            // Times are sums of steps: round-off far below a step.
            tolerance: 1e-6 * every.min(dt),
            next: 0.0,
        }
    }

    /// The interval, s.
    pub fn every(&self) -> f64 {
        self.every
    }

    /// Whether a snapshot is due at `t`; if so, the next one is scheduled.
    pub fn due(&mut self, t: f64) -> bool {
        if t + self.tolerance < self.next {
            return false;
        }
        self.next = (((t + self.tolerance) / self.every).floor() + 1.0) * self.every;
        true
    }

    /// Schedules from `t` on again (after a state at `t` was restored): the
    /// next snapshot at the first multiple of the interval after `t` (one at
    /// `t` itself was written before the state was saved).
    pub fn restart_at(&mut self, t: f64) {
        self.next = (((t + self.tolerance) / self.every).floor() + 1.0) * self.every;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schedule_gives_floor_t_over_every_plus_one_snapshots() {
        // 1000 steps of 0.01 s, every 0.25 s: t = 0, 0.25, ..., 10.
        let mut s = SnapshotSchedule::new(0.25, 0.01);
        let mut t = 0.0;
        let mut n = u32::from(s.due(t));
        for _ in 0..1000 {
            t += 0.01;
            n += u32::from(s.due(t));
        }
        assert_eq!(n, 41);
        // Shorter than a step: every step.
        let mut s = SnapshotSchedule::new(0.001, 0.01);
        assert!(s.due(0.0) && s.due(0.01) && s.due(0.02));
        // Restarted at 0.5 after a rollback: due again at 0.75.
        let mut s = SnapshotSchedule::new(0.25, 0.01);
        assert!(s.due(0.0) && !s.due(0.2) && s.due(0.75) && s.due(1.0));
        s.restart_at(0.5);
        assert!(!s.due(0.6) && s.due(0.75));
    }
}
