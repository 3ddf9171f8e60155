//! Closed-loop guidance through the coupled simulation: LOS holds a square path
//! within a stated cross-track error, corrects an offset, and bursts raise speed.
//!
//! These tests drive the real `Simulation` facade. They need the coupled
//! fluid–structure solver: with the interim kinematic model (a straight glide)
//! the vehicle cannot turn or accelerate and they fail by design.

mod scripting_support;

use biofish::scripting::{run_mission, Limits, RunOptions, RunReport};
use scripting_support::*;

fn run(tag: &str, mission: &str) -> (RunReport, Vec<Vec<f64>>) {
    let dir = temp_dir(tag);
    write_files(&dir, &[("mission.lua", mission)]);
    let (m, mut pilot) = load(&dir, Limits::default()).unwrap();
    let options = RunOptions {
        out_dir: dir.join("out"),
        plots: false,
    };
    let report = run_mission(&m, &mut pilot, &options, &mut ()).unwrap();
    assert!(pilot.fault().is_none(), "{:?}", pilot.fault());
    let text = std::fs::read_to_string(&report.csv).unwrap();
    let rows = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (report, rows)
}

fn column(name: &str) -> usize {
    biofish::scripting::CSV_COLUMNS
        .iter()
        .position(|c| *c == name)
        .unwrap()
}

/// A 6 m square (six body lengths a side) at the seed's 1.14 m/s, LOS with a
/// 2 m lookahead sampled every ΔT4 = 0.5 s, waypoints switched 1 m before each
/// corner. Stated bound: |e| ≤ 1.5 m (1.5 body lengths) throughout, rms ≤ 0.6 m.
/// At a corner the error jumps to the distance from the next leg (≤ the 1 m
/// switching margin) plus the overshoot of a turn whose radius the seed's
/// Figs. 14–15 put at 1–2 body lengths; on the legs it decays to ~0.
#[test]
fn los_holds_a_square_path_within_the_stated_cross_track_error() {
    let (report, _) = run(
        "closed-square",
        "return { duration = 24.0, sample_time = 0.5, initial_speed = 1.14,\n\
         waypoints = { {0, 0}, {6, 0}, {6, 6}, {0, 6}, {0, 0} },\n\
         switching = require('path.switching').along_track{ margin = 1.0 },\n\
         guidance = require('guidance.los').new{ lookahead = 2.0 } }",
    );
    let s = &report.summary;
    assert!(
        s.max_cross_track_error <= 1.5,
        "max |e| = {} m",
        s.max_cross_track_error
    );
    assert!(
        s.rms_cross_track_error <= 0.6,
        "rms e = {} m",
        s.rms_cross_track_error
    );
    assert!(
        s.final_waypoint_index >= 3,
        "only reached waypoint {}",
        s.final_waypoint_index
    );
}

/// Starting 1 m to the left of a straight path, LOS must bring the vehicle back:
/// the cross-track error over the last 5 s stays within 0.2 m.
#[test]
fn los_removes_an_initial_offset() {
    let (_, rows) = run(
        "closed-offset",
        "return { duration = 15.0, sample_time = 0.5, initial_y = 1.0,\n\
         waypoints = { {0, 0}, {40, 0} },\n\
         guidance = require('guidance.los').new{ lookahead = 2.0 } }",
    );
    let (t, e) = (column("t"), column("cross_track_error"));
    let late: Vec<f64> = rows.iter().filter(|r| r[t] >= 10.0).map(|r| r[e]).collect();
    let worst = late.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(worst <= 0.2, "|e| over the last 5 s up to {worst} m");
}

/// A C-start burst (θmax = 40°, ΔTa = 2 s) from 0.8 m/s: the seed's Fig. 13
/// reports a speed gain for every θmax tested; demand a gain of at least 5 %.
#[test]
fn a_burst_raises_the_speed() {
    let (_, rows) = run(
        "closed-burst",
        "return { duration = 4.0, sample_time = 0.5, initial_speed = 0.8,\n\
         waypoints = { {0, 0}, {40, 0} },\n\
         guidance = require('guidance.speed_schedule').new{\n\
           inner = require('guidance.los').new{}, target_speed = 1.2, band = 0.1,\n\
           theta_max = math.rad(40), duration = 2.0, coast = 10.0 } }",
    );
    let (t, speed) = (column("t"), column("speed"));
    let after: f64 = rows.iter().find(|r| r[t] >= 3.0).unwrap()[speed];
    assert!(after >= 0.84, "speed 1 s after the burst: {after} m/s");
}
