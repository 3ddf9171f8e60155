//! Closed-loop missions: the guidance loop, the results CSVs and the standard
//! plots, one copy each for the command line and BioFish.fmu.
//!
//! - [`fly`]: one guidance exchange (pilot update → command → rejection →
//!   fallback), run by [`run_mission`] and by the FMU's `fmi2DoStep`;
//! - [`TrajectoryCsv`]: a results CSV of the output schema
//!   ([`crate::outputs::Record`]), for maneuvers and missions;
//! - [`standard_plots`]: trajectory, tail root, joint-6 torque, speed;
//! - [`SnapshotRecorder`]: the body and wake at regular instants into a snapshot file;
//! - [`run_mission`]: the command line's mission run (CSV, `summary.json`, plots, snapshots).
//!
//! Layering: `io` writes files and knows nothing of the simulation;
//! `scripting` runs Lua and knows nothing of files; this module joins them.

mod autopilot;
mod plots;
mod record;
mod run;
mod snapshots;

pub use autopilot::{fly, Exchange};
pub use plots::{standard_plots, PLOT_FILES};
pub use record::TrajectoryCsv;
pub use run::{csv_columns, run_mission, MissionSummary, RunObserver, RunOptions, RunReport};
pub use snapshots::{SnapshotRecorder, SNAPSHOT_FILE};
