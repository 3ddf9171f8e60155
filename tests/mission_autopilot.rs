//! The closed guidance loop (`biofish::mission::fly`): a command the simulation
//! rejects disables the script with the `file:line` of its guidance, the vehicle
//! gets the straight fallback once and keeps running, and a run writes the
//! mission CSV of the output schema.

mod scripting_support;

use biofish::coupling::Simulation;
use biofish::mission::{csv_columns, fly, run_mission, RunOptions};
use biofish::outputs::Record;
use biofish::scripting::Limits;
use scripting_support::*;

/// Valid for the script's command checks (amplitude, frequency > 0) but beyond
/// what the simulation accepts at dt = 0.01 s: ten steps per beat is 10 Hz.
const TOO_FAST: &str = "local G = {}\n\
    function G:update(s)\n\
      return { undulate = { amplitude = 0.3, frequency = 50 } }\n\
    end\n\
    return { duration = 0.2, dt = 0.01, waypoints = { {0, 0}, {5, 0} }, guidance = G }\n";

#[test]
fn a_rejected_command_disables_the_script_with_its_line_and_the_vehicle_goes_straight() {
    let (mission, mut pilot) = load_mission("autopilot-reject", TOO_FAST);
    let mut sim = Simulation::new(mission.config.clone()).unwrap();
    let exchange = fly(&mut pilot, &mut sim).unwrap();
    let fault = exchange
        .disabled
        .clone()
        .expect("disabled in this exchange");
    assert!(
        fault.contains("mission.lua:2:") && fault.contains("command rejected"),
        "{fault}"
    );
    assert!(fault.contains("undulation frequency 50 Hz"), "{fault}");
    assert_eq!(pilot.fault(), Some(fault.as_str()));
    assert!(exchange
        .log
        .iter()
        .any(|e| e.message.contains("script disabled")));
    // Disabled once: later exchanges report nothing new and the vehicle steps on.
    for _ in 0..5 {
        sim.step().unwrap();
        let later = fly(&mut pilot, &mut sim).unwrap();
        assert_eq!(later.disabled, None);
    }
    assert!(sim.outputs().tail_root.abs() < 1e-12, "straight fallback");
}

#[test]
fn a_mission_run_records_the_rejection_in_the_csv_and_the_summary() {
    let dir = temp_dir("autopilot-run");
    write_files(&dir, &[("mission.lua", TOO_FAST)]);
    let (mission, mut pilot) = load(&dir, Limits::default()).unwrap();
    let options = RunOptions {
        out_dir: dir.join("out"),
        plots: false,
        snapshots: None,
    };
    let report = run_mission(&mission, &mut pilot, &options, &mut ()).unwrap();
    let fault = report.summary.script_fault.unwrap();
    assert!(fault.contains("mission.lua:2:"), "{fault}");
    let text = std::fs::read_to_string(&report.csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, Record::Mission.columns());
    let ok = csv_columns().iter().position(|c| c == "script_ok").unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21, "0.2 s at 10 ms, rows from t = 0");
    assert!(rows.iter().all(|r| r[ok] == 0.0), "disabled from t = 0");
}
