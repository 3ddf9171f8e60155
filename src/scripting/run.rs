//! Running a mission: the simulation, the pilot, and the results files.
//!
//! Every internal step: the pilot sees the outputs (and may return a
//! command), one row goes to `trajectory.csv`, then the simulation steps.
//! At the end `summary.json` and the SVG plots are written. The loop is the
//! same for every mission, so a mission run twice writes identical files.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{LogEntry, Mission, Pilot};
use crate::coupling::{Outputs, Simulation};
use crate::io::plot::{line_chart, Chart, Series};
use crate::io::{write_json, CsvWriter};

/// The columns of `trajectory.csv`, in order. Angles in rad, SI units;
/// `waypoint_index` is 0-based; `script_ok` is 1 until the script faults.
pub const CSV_COLUMNS: [&str; 30] = [
    "t",
    "x",
    "y",
    "theta",
    "u",
    "v",
    "omega",
    "speed",
    "tail_root",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
    "q6",
    "torque1",
    "torque2",
    "torque3",
    "torque4",
    "torque5",
    "torque6",
    "force_x",
    "force_y",
    "moment",
    "power",
    "energy",
    "cross_track_error",
    "along_track",
    "waypoint_index",
    "script_ok",
];

/// Where results go.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// Write the SVG plots.
    pub plots: bool,
}

/// Hooks for the host: progress and script messages.
pub trait RunObserver {
    /// Before the first step: the number of steps the run will take.
    fn started(&mut self, _mission: &Mission, _steps: u64) {}
    /// After each step.
    fn progress(&mut self, _step: u64, _t: f64) {}
    /// A message the script logged (or the note that it was disabled).
    fn log(&mut self, _entry: &LogEntry) {}
}

/// An observer that ignores everything.
impl RunObserver for () {}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MissionSummary {
    pub mission: String,
    pub file: String,
    /// Simulated time, s.
    pub duration: f64,
    pub steps: u64,
    /// max |e| and √(mean e²) over every step of the cross-track error, m.
    pub max_cross_track_error: f64,
    pub rms_cross_track_error: f64,
    pub reached_final_waypoint: bool,
    /// 0-based index of the waypoint steered to at the end.
    pub final_waypoint_index: usize,
    pub waypoints: usize,
    /// Actuator energy, J.
    pub energy: f64,
    pub final_x: f64,
    pub final_y: f64,
    pub final_speed: f64,
    /// The script's `file:line: message` if it was disabled.
    pub script_fault: Option<String>,
    /// Why the simulation stopped before `duration`, if it did (e.g. a wake
    /// vortex entering the body); the files hold everything up to then.
    pub simulation_error: Option<String>,
}

/// What a run wrote.
#[derive(Clone, Debug)]
pub struct RunReport {
    pub summary: MissionSummary,
    pub csv: PathBuf,
    pub summary_json: PathBuf,
    pub plots: Vec<PathBuf>,
}

#[derive(Default)]
struct History {
    xy: Vec<(f64, f64)>,
    tail_root: Vec<(f64, f64)>,
    torque6: Vec<(f64, f64)>,
    speed: Vec<(f64, f64)>,
}

/// Runs `mission` with its `pilot` and writes `trajectory.csv`, `summary.json`
/// and (if asked) `trajectory.svg`, `tail_root.svg`, `torque6.svg`, `speed.svg`
/// into `options.out_dir`. A script fault does not stop the run; it is in
/// the summary and in [`Pilot::fault`]. A simulation error mid-run ends it
/// early: the files are still written and the summary's `simulation_error`
/// says why. Errors setting up the run or writing files are returned.
pub fn run_mission(
    mission: &Mission,
    pilot: &mut Pilot,
    options: &RunOptions,
    observer: &mut dyn RunObserver,
) -> crate::Result<RunReport> {
    let mut sim = Simulation::new(mission.config.clone())?;
    let dt = sim.dt();
    let steps = (mission.duration / dt - 1e-9).ceil().max(1.0) as u64;
    let csv_path = options.out_dir.join("trajectory.csv");
    let mut csv = CsvWriter::create(&csv_path, &CSV_COLUMNS)?;
    observer.started(mission, steps);
    let mut history = History::default();
    let (mut max_e, mut sum_e2, mut rows) = (0.0f64, 0.0f64, 0u64);
    let mut simulation_error = None;
    for step in 0..=steps {
        if let Some(cmd) = pilot.update(sim.outputs()) {
            if let Err(e) = sim.command(cmd) {
                pilot.disable(format!("{}: command rejected: {e}", mission.file));
                if let Some(fallback) = pilot.update(sim.outputs()) {
                    sim.command(fallback)?;
                }
            }
        }
        for entry in pilot.take_log() {
            observer.log(&entry);
        }
        let e = pilot.cross_track_error();
        max_e = max_e.max(e.abs());
        sum_e2 += e * e;
        rows += 1;
        let out = sim.outputs();
        csv.row(&row(out, pilot))?;
        history.push(out);
        if step == steps {
            break;
        }
        if let Err(e) = sim.step() {
            simulation_error = Some(e.to_string());
            break;
        }
        observer.progress(step + 1, sim.time());
    }
    let out = sim.outputs();
    let summary = MissionSummary {
        mission: mission.name.clone(),
        file: mission.file.clone(),
        duration: sim.time(),
        steps,
        max_cross_track_error: max_e,
        rms_cross_track_error: (sum_e2 / rows as f64).sqrt(),
        reached_final_waypoint: pilot.reached_final_waypoint(),
        final_waypoint_index: pilot.waypoint_index(),
        waypoints: mission.waypoints().len(),
        energy: out.energy,
        final_x: out.x,
        final_y: out.y,
        final_speed: out.speed,
        script_fault: pilot.fault().map(str::to_string),
        simulation_error,
    };
    let summary_json = options.out_dir.join("summary.json");
    write_json(&summary_json, &summary)?;
    let plots = if options.plots {
        write_plots(&options.out_dir, mission, &history)?
    } else {
        Vec::new()
    };
    Ok(RunReport {
        summary,
        csv: csv_path,
        summary_json,
        plots,
    })
}

fn row(o: &Outputs, pilot: &Pilot) -> Vec<f64> {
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
    r.extend(o.joint_torques);
    r.extend([
        o.force_x,
        o.force_y,
        o.moment,
        o.power,
        o.energy,
        pilot.cross_track_error(),
        pilot.along_track_distance(),
        pilot.waypoint_index() as f64,
        if pilot.fault().is_some() { 0.0 } else { 1.0 },
    ]);
    r
}

impl History {
    fn push(&mut self, o: &Outputs) {
        self.xy.push((o.x, o.y));
        self.tail_root.push((o.t, o.tail_root.to_degrees()));
        self.torque6.push((o.t, o.joint_torques[5]));
        self.speed.push((o.t, o.speed));
    }
}

fn write_plots(dir: &Path, mission: &Mission, h: &History) -> crate::Result<Vec<PathBuf>> {
    let path: Vec<(f64, f64)> = mission.waypoints().iter().map(|w| (w[0], w[1])).collect();
    let title = |what: &str| format!("{}: {what}", mission.name);
    let titles = [
        title("trajectory"),
        title("tail-root deflection"),
        title("joint-6 torque"),
        title("speed"),
    ];
    let one = |name, points| vec![Series { name, points }];
    let plots = [
        (
            "trajectory.svg",
            Chart {
                title: &titles[0],
                x_label: "x (m)",
                y_label: "y (m)",
                equal_axes: true,
            },
            vec![
                Series {
                    name: "waypoints",
                    points: &path,
                },
                Series {
                    name: "centre of mass",
                    points: &h.xy,
                },
            ],
        ),
        (
            "tail_root.svg",
            time_chart(&titles[1], "tail root (deg)"),
            one("tail root", &h.tail_root),
        ),
        (
            "torque6.svg",
            time_chart(&titles[2], "Q6 (N m)"),
            one("Q6", &h.torque6),
        ),
        (
            "speed.svg",
            time_chart(&titles[3], "speed (m/s)"),
            one("speed", &h.speed),
        ),
    ];
    let mut written = Vec::new();
    for (file, chart, series) in &plots {
        let out = dir.join(file);
        line_chart(&out, chart, series)?;
        written.push(out);
    }
    Ok(written)
}

fn time_chart<'a>(title: &'a str, y_label: &'a str) -> Chart<'a> {
    Chart {
        title,
        x_label: "t (s)",
        y_label,
        equal_axes: false,
    }
}
