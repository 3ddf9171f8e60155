//! A mission run is repeatable bit for bit, writes its results files, and
//! survives a script fault: the vehicle keeps running and the CLI exits non-zero.

mod scripting_support;

use std::path::Path;
use std::process::Command;

use biofish::mission::{csv_columns, run_mission, RunOptions};
use biofish::scripting::Limits;
use scripting_support::*;

/// LOS with a random perturbation of the lookahead: the seeded `math.random`
/// and every guidance call must repeat exactly.
const MISSION: &str =
    "local los = require('guidance.los').new{ lookahead = 1.0 + math.random() }\n\
    return { name = 'repeat', duration = 1.5, sample_time = 0.25, initial_heading = 0.3,\n\
    waypoints = { {0, 0}, {2, 0}, {2, 2} }, guidance = los }";

fn run(dir: &Path, out: &str, plots: bool) -> biofish::mission::RunReport {
    let (mission, mut pilot) = load(dir, Limits::default()).unwrap();
    let options = RunOptions {
        out_dir: dir.join(out),
        plots,
        snapshots: None,
    };
    run_mission(&mission, &mut pilot, &options, &mut ()).unwrap()
}

fn column(name: &str) -> usize {
    csv_columns().iter().position(|c| c == name).unwrap()
}

#[test]
fn the_same_mission_twice_gives_bit_identical_csv() {
    let dir = temp_dir("run-repeat");
    write_files(&dir, &[("mission.lua", MISSION)]);
    let a = run(&dir, "a", false);
    let b = run(&dir, "b", false);
    let (ta, tb) = (
        std::fs::read(&a.csv).unwrap(),
        std::fs::read(&b.csv).unwrap(),
    );
    assert!(ta.len() > 1000);
    assert_eq!(ta, tb);
    assert_eq!(
        std::fs::read(&a.summary_json).unwrap(),
        std::fs::read(&b.summary_json).unwrap()
    );
    // The guidance did act: the joint angles are not all zero.
    let text = String::from_utf8(ta).unwrap();
    let last = text.lines().last().unwrap();
    let q6 = column("spine_angle[6]");
    let q6: f64 = last.split(',').nth(q6).unwrap().parse().unwrap();
    assert!(q6 != 0.0);
}

#[test]
fn the_run_writes_the_columns_the_summary_and_the_plots() {
    let dir = temp_dir("run-files");
    write_files(&dir, &[("mission.lua", MISSION)]);
    let report = run(&dir, "out", true);
    let text = std::fs::read_to_string(&report.csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, csv_columns());
    for needed in [
        "t",
        "x",
        "y",
        "theta",
        "speed",
        "tail_root_angle",
        "joint_torque[1]",
        "joint_torque[6]",
        "cross_track_error",
        "waypoint_index",
    ] {
        assert!(header.contains(&needed), "{needed}");
    }
    // 1.5 s at 2.5 ms: 600 steps, rows at t = 0 … 1.5 s.
    assert_eq!(lines.count(), 601);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report.summary_json).unwrap()).unwrap();
    for key in [
        "max_cross_track_error",
        "rms_cross_track_error",
        "reached_final_waypoint",
        "energy",
        "duration",
    ] {
        assert!(summary.get(key).is_some(), "{key}");
    }
    assert!((summary["duration"].as_f64().unwrap() - 1.5).abs() < 1e-9);
    assert!(summary["simulation_error"].is_null() && summary["script_fault"].is_null());
    let (max, rms) = (
        summary["max_cross_track_error"].as_f64().unwrap(),
        summary["rms_cross_track_error"].as_f64().unwrap(),
    );
    assert!(rms <= max && max > 0.0, "rms {rms}, max {max}");
    assert_eq!(report.plots.len(), 4);
    for plot in &report.plots {
        let svg = std::fs::read_to_string(plot).unwrap();
        assert!(svg.contains("<svg"), "{}", plot.display());
    }
}

#[test]
fn a_faulted_script_does_not_stop_the_run() {
    let dir = temp_dir("run-fault");
    write_files(
        &dir,
        &[(
            "mission.lua",
            "local G = {}\nfunction G:update(s)\n  if s.t >= 1 then\n    local x = nil + 1\n  end\n  \
             return { tail_root = 0.3 }\nend\nreturn { duration = 2.0, waypoints = { {0, 0}, {5, 0} }, guidance = G }",
        )],
    );
    let report = run(&dir, "out", false);
    let fault = report.summary.script_fault.clone().unwrap();
    assert!(
        fault.contains("mission.lua:4:") && fault.contains("arithmetic"),
        "{fault}"
    );
    let text = std::fs::read_to_string(&report.csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 801, "the run went on to the end");
    let (ok, tail) = (column("script_ok"), column("tail_root_angle"));
    let at = |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap();
    assert_eq!(at(0.5)[ok], 1.0);
    assert_eq!(at(1.5)[ok], 0.0);
    // Before the fault the tail root has ramped to the commanded 0.3 rad; the
    // fallback ramps it back to zero over 0.5 s (the fifth-order ramp ends on
    // its target), so it is straight by the end.
    assert!((at(0.99)[tail] - 0.3).abs() < 1e-6, "{}", at(0.99)[tail]);
    assert!(rows.last().unwrap()[tail].abs() < 1e-6);
}

#[test]
fn the_cli_runs_the_default_mission_and_exits_non_zero_after_a_fault() {
    let exe = env!("CARGO_BIN_EXE_biofish");
    let dir = temp_dir("run-cli");
    // The embedded default mission, cut short (the full one simulates 20 s).
    let status = Command::new(exe)
        .current_dir(&dir)
        .args(["run", "--duration", "0.25"])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for file in [
        "trajectory.csv",
        "summary.json",
        "trajectory.svg",
        "tail_root.svg",
        "torque6.svg",
        "speed.svg",
    ] {
        assert!(dir.join("out").join(file).is_file(), "{file}");
    }
    write_files(
        &dir,
        &[(
            "bad.lua",
            "return { duration = 0.25, waypoints = { {0, 0}, {5, 0} },\n\
             guidance = require('guidance.los').new{ lookahead = 1 },\n\
             } -- fine so far\n",
        )],
    );
    let ok = Command::new(exe)
        .current_dir(&dir)
        .args(["run", "bad.lua", "--out", "good", "--no-plots"])
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    write_files(
        &dir,
        &[(
            "bad.lua",
            "local G = {}\nfunction G:update(s)\n  error('no fix')\nend\n\
             return { duration = 0.25, waypoints = { {0, 0}, {5, 0} }, guidance = G }\n",
        )],
    );
    let failed = Command::new(exe)
        .current_dir(&dir)
        .args(["run", "bad.lua", "--out", "bad", "--no-plots"])
        .output()
        .unwrap();
    assert!(!failed.status.success());
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("bad.lua:3: no fix"), "{stderr}");
    assert!(
        dir.join("bad/summary.json").is_file(),
        "results written before exiting"
    );
}

/// Every shipped mission (`lua/missions/*.lua`) loads and flies its first
/// second at its own Δt through the mission runner, with its own guidance and
/// networks: no script fault, no simulation error, a step per Δt and the
/// vehicle swimming. A mission that only loaded (a bad `require`, a network file
/// renamed, a guidance that errors on its first call) fails here.
#[test]
fn every_shipped_mission_flies_its_first_second() {
    use biofish::scripting::{MissionSource, ModuleRoot, Pilot};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("lua/missions");
    let mut files: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "lua"))
        .collect();
    files.sort();
    assert!(files.len() >= 12, "{files:?}");
    let dir = temp_dir("run-shipped");
    for file in files {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        let (mut mission, mut pilot) = Pilot::load_with(
            MissionSource::File(file.clone()),
            vec![ModuleRoot::Shipped],
            Default::default(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        mission.duration = 1.0;
        let options = RunOptions {
            out_dir: dir.join(&name),
            plots: false,
            snapshots: None,
        };
        let report = run_mission(&mission, &mut pilot, &options, &mut ())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = &report.summary;
        assert_eq!(s.script_fault, None, "{name}");
        assert_eq!(s.simulation_error, None, "{name}");
        let steps = (1.0 / mission.config.dt).round() as u64;
        assert_eq!(s.steps, steps, "{name}");
        assert!(
            s.final_speed > 0.05 && s.energy.is_finite(),
            "{name}: {} m/s, {} J",
            s.final_speed,
            s.energy
        );
    }
}
