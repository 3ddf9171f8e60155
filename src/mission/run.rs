//! Running a mission from the command line: the simulation, the pilot, and
//! the results files.
//!
//! Every internal step: one guidance exchange ([`fly`]), one row of
//! [`Record::Mission`] to `trajectory.csv`, then the simulation steps. At the
//! end `summary.json` and the standard plots are written. The loop is the
//! same for every mission, so a mission run twice writes identical files.

use std::path::PathBuf;

use serde::Serialize;

use super::{fly, standard_plots, SnapshotRecorder, TrajectoryCsv, SNAPSHOT_FILE};
use crate::coupling::{NearBodyEvent, NearBodyStage, Outputs, Simulation};
use crate::io::write_json;
use crate::outputs::Record;
use crate::scripting::{LogEntry, Mission, Pilot};

/// The columns of `trajectory.csv`, in order (the schema's [`Record::Mission`]).
pub fn csv_columns() -> Vec<String> {
    Record::Mission.columns()
}

/// Where results go.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Folder for the CSV, the summary and the plots (created if missing).
    pub out_dir: PathBuf,
    /// Write the SVG plots.
    pub plots: bool,
    /// Record the body and wake every this many seconds into
    /// `snapshots.jsonl` ([`super::SNAPSHOT_FILE`]); `None` records nothing.
    pub snapshots: Option<f64>,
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
    /// The mission's name.
    pub mission: String,
    /// The mission file, as given.
    pub file: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Time steps taken.
    pub steps: u64,
    /// max |e| over every step of the cross-track error, m.
    pub max_cross_track_error: f64,
    /// √(mean e²) of the cross-track error, m.
    pub rms_cross_track_error: f64,
    /// Whether the last waypoint was reached.
    pub reached_final_waypoint: bool,
    /// 0-based index of the waypoint steered to at the end.
    pub final_waypoint_index: usize,
    /// Number of waypoints of the path.
    pub waypoints: usize,
    /// Actuator energy, J.
    pub energy: f64,
    /// Centre of mass at the end, inertial x, m.
    pub final_x: f64,
    /// Centre of mass at the end, inertial y, m.
    pub final_y: f64,
    /// Speed at the end, m/s.
    pub final_speed: f64,
    /// The script's `file:line: message` if it was disabled.
    pub script_fault: Option<String>,
    /// Why the simulation stopped before `duration`, if it did (e.g. a wake
    /// vortex entering the body); the files hold everything up to then.
    pub simulation_error: Option<String>,
    /// Wake vortices the near-body rule moved out of the body
    /// (`hydro::near_body`): committed (corrected) positions, and predicted
    /// positions of committed steps. Each event is also logged with its time
    /// and the vortex's index.
    pub near_body_events: NearBodyCounts,
}

/// How often the near-body rule acted in a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct NearBodyCounts {
    /// Corrected (committed) positions moved out of the body.
    pub corrected: usize,
    /// Predicted positions moved out of the body.
    pub predicted: usize,
    /// Chain panels crossing the body whose potential jump was removed
    /// (counted once a committed step and panel).
    pub crossings: usize,
}

impl NearBodyCounts {
    fn of(events: &[NearBodyEvent]) -> Self {
        let count = |stage| events.iter().filter(|e| e.stage == stage).count();
        Self {
            corrected: count(NearBodyStage::Corrected),
            predicted: count(NearBodyStage::Predicted),
            crossings: count(NearBodyStage::Crossing),
        }
    }
}

/// The log line of the near-body events of one step.
fn near_body_message(events: &[NearBodyEvent]) -> String {
    let list: Vec<String> = events
        .iter()
        .map(|e| match e.stage {
            NearBodyStage::Crossing => format!(
                "chain panel at vortex {} crosses the body (cut taken around it, mu {:.4} m^2/s)",
                e.index, e.depth
            ),
            stage => format!(
                "vortex {} moved out of the body ({}, {:.2} mm deep, moved {:.2} mm)",
                e.index,
                if stage == NearBodyStage::Predicted {
                    "predicted"
                } else {
                    "corrected"
                },
                1e3 * e.depth,
                1e3 * (e.to - e.from).norm()
            ),
        })
        .collect();
    format!("near-body rule: {}", list.join("; "))
}

/// What a run wrote.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// What `summary.json` holds.
    pub summary: MissionSummary,
    /// The trajectory CSV.
    pub csv: PathBuf,
    /// `summary.json`.
    pub summary_json: PathBuf,
    /// The SVG plots written.
    pub plots: Vec<PathBuf>,
    /// The snapshot file, if snapshots were recorded.
    pub snapshots: Option<PathBuf>,
}

/// The near-body events of the run so far.
fn near_body_events(sim: &Simulation) -> &[NearBodyEvent] {
    sim.flow().map_or(&[], |f| f.near_body_events())
}

/// Runs `mission` with its `pilot` and writes `trajectory.csv`, `summary.json`
/// and (if asked) `trajectory.svg`, `tail_root.svg`, `torque6.svg`, `speed.svg`
/// and `snapshots.jsonl` into `options.out_dir`. A script fault does not stop the run; it is in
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
    let mut csv = TrajectoryCsv::create(&csv_path, Record::Mission)?;
    let mut recorder = match options.snapshots {
        Some(every) => Some(SnapshotRecorder::create(
            &options.out_dir.join(SNAPSHOT_FILE),
            every,
            &sim,
            "run",
            &mission.name,
            mission.waypoints(),
        )?),
        None => None,
    };
    observer.started(mission, steps);
    let mut history: Vec<Outputs> = Vec::new();
    let (mut max_e, mut sum_e2, mut rows) = (0.0f64, 0.0f64, 0u64);
    let mut simulation_error = None;
    for step in 0..=steps {
        let exchange = fly(pilot, &mut sim)?;
        for entry in &exchange.log {
            observer.log(entry);
        }
        let progress = pilot.progress();
        let e = progress.cross_track_error;
        max_e = max_e.max(e.abs());
        sum_e2 += e * e;
        rows += 1;
        csv.write(sim.outputs(), Some(&progress))?;
        if let Some(r) = recorder.as_mut() {
            r.record_if_due(&sim, Some(progress.waypoint_index))?;
        }
        if options.plots {
            history.push(sim.outputs().clone());
        }
        if step == steps {
            break;
        }
        // A step commits the wake at its start time, where the rule acts.
        let (before, t) = (near_body_events(&sim).len(), sim.time());
        if let Err(e) = sim.step() {
            simulation_error = Some(e.to_string());
            break;
        }
        let events = &near_body_events(&sim)[before..];
        if !events.is_empty() {
            observer.log(&LogEntry {
                t,
                message: near_body_message(events),
            });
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
        near_body_events: NearBodyCounts::of(near_body_events(&sim)),
    };
    let summary_json = options.out_dir.join("summary.json");
    write_json(&summary_json, &summary)?;
    let plots = if options.plots {
        standard_plots(
            &options.out_dir,
            &mission.name,
            &history,
            Some(mission.waypoints()),
        )?
    } else {
        Vec::new()
    };
    Ok(RunReport {
        summary,
        csv: csv_path,
        summary_json,
        plots,
        snapshots: recorder.map(|r| r.path().to_path_buf()),
    })
}
