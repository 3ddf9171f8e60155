//! Pictures of a run from its snapshot file (`biofish render`), in pure Rust:
//!
//! - `wake.gif`: the body and its wake, one frame per snapshot
//!   ([`animation`], drawn on an indexed raster and encoded with the `gif` crate);
//! - `profile.svg`: the body outline at chosen times over the path, the seed's
//!   Fig. 17a ([`figures::profile`]);
//! - `vehicle_path.svg`: the trajectory with the outline every few seconds and
//!   the waypoints ([`figures::trajectory`]);
//! - `index.html`: the results page ([`page`]): the summary, every plot, the
//!   animation and a time slider drawing any snapshot on a canvas.
//!
//! Reads the snapshot file ([`crate::io::read_snapshots`]) and, when present
//! beside it, `summary.json`, the trajectory CSV (for the full-rate path) and
//! the run's other SVG plots. Writes next to the snapshot file.

mod animation;
mod figures;
mod page;
mod raster;

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::io::{read_snapshots, Frame, IoError};

pub use page::base64;

/// The snapshot file a run folder holds ([`crate::mission::SNAPSHOT_FILE`]).
const SNAPSHOT_FILE: &str = "snapshots.jsonl";
/// Suffix of the snapshot file of a maneuver or airfoil run (`NAME.snapshots.jsonl`).
pub const SNAPSHOT_SUFFIX: &str = ".snapshots.jsonl";

/// The snapshot file of a maneuver or airfoil run writing `csv`: beside it,
/// `NAME.snapshots.jsonl` for `NAME.csv`.
pub fn snapshot_path_for(csv: &Path) -> PathBuf {
    csv.with_extension(&SNAPSHOT_SUFFIX[1..])
}

/// Files `render` writes.
pub const GIF_FILE: &str = "wake.gif";
/// The profile plot.
pub const PROFILE_FILE: &str = "profile.svg";
/// The trajectory with outlines.
pub const TRAJECTORY_FILE: &str = "vehicle_path.svg";
/// The results page.
pub const PAGE_FILE: &str = "index.html";

/// Where the animation's camera looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Camera {
    /// Centred on the vehicle's centre of mass, four chords across.
    Follow,
    /// One view of every body position in the time window.
    Fixed,
}

/// What to render.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// The animation, `wake.gif`.
    pub gif: bool,
    /// The profile plot, `profile.svg`.
    pub profile: bool,
    /// The trajectory with outlines, `vehicle_path.svg`.
    pub trajectory: bool,
    /// The results page, `index.html`.
    pub html: bool,
    /// Animation size, pixels.
    pub size: (usize, usize),
    /// Animation frames per second (one frame per snapshot).
    pub fps: f64,
    /// Start of the time window, s.
    pub from: Option<f64>,
    /// End of the time window, s.
    pub to: Option<f64>,
    /// The animation's camera.
    pub camera: Camera,
    /// Times of the profile plot's outlines; empty: eight spread over the window.
    pub profile_times: Vec<f64>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            gif: true,
            profile: true,
            trajectory: true,
            html: true,
            size: (640, 400),
            fps: 10.0,
            from: None,
            to: None,
            camera: Camera::Follow,
            profile_times: Vec::new(),
        }
    }
}

/// What `render` wrote.
#[derive(Clone, Debug, Default)]
pub struct RenderReport {
    /// The snapshot file read.
    pub snapshots: PathBuf,
    /// Frames in the time window.
    pub frames: usize,
    /// Every file written.
    pub files: Vec<PathBuf>,
}

/// Errors of `render`.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No snapshot file in the folder.
    #[error("{0}: no snapshot file (snapshots.jsonl or *.snapshots.jsonl); record one with --snapshots EVERY")]
    NoSnapshots(PathBuf),
    /// More than one `*.snapshots.jsonl`.
    #[error("{0}: several snapshot files ({1}); give the one to render")]
    Several(PathBuf, String),
    /// The snapshot file could not be read.
    #[error("{0}")]
    Read(#[from] IoError),
    /// No frame in the time window.
    #[error("no snapshot in the time window")]
    Empty,
    /// A bad option.
    #[error("{0}: {1}")]
    Option(&'static str, String),
    /// A file could not be written.
    #[error("{}: {}", .0.display(), .1)]
    File(PathBuf, String),
}

/// The snapshot file of `run`: the file itself, `run/snapshots.jsonl`, or
/// the one `run/*.snapshots.jsonl`.
pub fn find_snapshots(run: &Path) -> Result<PathBuf, RenderError> {
    if run.is_file() {
        return Ok(run.to_path_buf());
    }
    let plain = run.join(SNAPSHOT_FILE);
    if plain.is_file() {
        return Ok(plain);
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(run)
        .map_err(|_| RenderError::NoSnapshots(run.to_path_buf()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.ends_with(SNAPSHOT_SUFFIX))
        })
        .collect();
    found.sort();
    match found.len() {
        0 => Err(RenderError::NoSnapshots(run.to_path_buf())),
        1 => Ok(found.remove(0)),
        _ => Err(RenderError::Several(
            run.to_path_buf(),
            found
                .iter()
                .filter_map(|p| p.file_name()?.to_str().map(str::to_owned))
                .collect::<Vec<_>>()
                .join(", "),
        )),
    }
}

/// The (x, y) columns of a results CSV, if it has them.
fn csv_track(path: &Path) -> Option<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next()?.split(',').collect();
    let ix = header.iter().position(|c| *c == "x")?;
    let iy = header.iter().position(|c| *c == "y")?;
    let track = lines
        .filter_map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            Some((cells.get(ix)?.parse().ok()?, cells.get(iy)?.parse().ok()?))
        })
        .collect();
    Some(track)
}

fn check_options(o: &RenderOptions) -> Result<(), RenderError> {
    let (w, h) = o.size;
    if !(16..=4096).contains(&w) || !(16..=4096).contains(&h) {
        return Err(RenderError::Option(
            "--size",
            format!("{w}x{h}: each side 16 to 4096 pixels"),
        ));
    }
    if !(o.fps.is_finite() && o.fps > 0.0 && o.fps <= 50.0) {
        return Err(RenderError::Option(
            "--fps",
            format!("{}: must be > 0 and at most 50", o.fps),
        ));
    }
    if let (Some(a), Some(b)) = (o.from, o.to) {
        if !(a <= b) {
            return Err(RenderError::Option(
                "--from/--to",
                format!("{a} > {b}: the window is empty"),
            ));
        }
    }
    if o.profile_times.iter().any(|t| !t.is_finite()) {
        return Err(RenderError::Option(
            "--profile-times",
            "every time must be finite".into(),
        ));
    }
    Ok(())
}

/// Renders the run in `run` (a folder, or a snapshot file) next to its snapshot file.
pub fn render(run: &Path, options: &RenderOptions) -> Result<RenderReport, RenderError> {
    check_options(options)?;
    let file = find_snapshots(run)?;
    let snapshots = read_snapshots(&file)?;
    let dir = file
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let from = options.from.unwrap_or(f64::NEG_INFINITY);
    let to = options.to.unwrap_or(f64::INFINITY);
    let frames: Vec<&Frame> = snapshots
        .frames
        .iter()
        .filter(|f| f.t >= from - 1e-9 && f.t <= to + 1e-9)
        .collect();
    if frames.is_empty() {
        return Err(RenderError::Empty);
    }
    // The path at the CSV's full rate when the run wrote one beside the snapshots.
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let csv = match name.strip_suffix(SNAPSHOT_SUFFIX) {
        Some(stem) => dir.join(format!("{stem}.csv")),
        None => dir.join("trajectory.csv"),
    };
    let track: Vec<(f64, f64)> = match csv_track(&csv) {
        Some(all) if !all.is_empty() => {
            // Rows are one per step from t = 0: keep those in the window.
            let dt = snapshots.header.dt;
            all.into_iter()
                .enumerate()
                .filter(|(i, _)| {
                    let t = *i as f64 * dt;
                    t >= from - 1e-9 && t <= to + 1e-9
                })
                .map(|(_, p)| p)
                .collect()
        }
        _ => frames.iter().map(|f| (f.pose[0], f.pose[1])).collect(),
    };
    let mut report = RenderReport {
        snapshots: file.clone(),
        frames: frames.len(),
        files: Vec::new(),
    };
    let mut gif = None;
    if options.gif {
        let path = dir.join(GIF_FILE);
        animation::write_gif(
            &path,
            &snapshots,
            &frames,
            options.camera,
            options.size,
            options.fps,
        )?;
        gif =
            Some(std::fs::read(&path).map_err(|e| RenderError::File(path.clone(), e.to_string()))?);
        report.files.push(path);
    }
    if options.profile {
        let path = dir.join(PROFILE_FILE);
        let times = if options.profile_times.is_empty() {
            figures::spread_times(&frames, 8)
        } else {
            options.profile_times.clone()
        };
        figures::profile(&path, &snapshots, &frames, &times, &track)?;
        report.files.push(path);
    }
    if options.trajectory {
        let path = dir.join(TRAJECTORY_FILE);
        figures::trajectory(&path, &snapshots, &frames, &track)?;
        report.files.push(path);
    }
    if options.html {
        let summary = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok());
        let mut svgs: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| RenderError::File(dir.clone(), e.to_string()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "svg"))
            .collect();
        // Render's own pictures first, then the run's plots by name.
        svgs.sort_by_key(|p| {
            let n = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            (n != TRAJECTORY_FILE, n != PROFILE_FILE, n.to_owned())
        });
        let plots = svgs
            .iter()
            .filter_map(|p| {
                let text = std::fs::read_to_string(p).ok()?;
                let name = p.file_name()?.to_str()?.to_owned();
                Some((name, text))
            })
            .collect();
        let path = dir.join(PAGE_FILE);
        page::write_page(
            &path,
            &snapshots,
            &frames,
            &page::PageParts {
                summary,
                plots,
                gif,
                source: name,
            },
        )?;
        report.files.push(path);
    }
    Ok(report)
}
