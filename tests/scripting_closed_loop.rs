//! Closed-loop guidance through the coupled simulation: LOS holds a square path
//! within a stated cross-track error, corrects an offset, and bursts raise speed.
//!
//! These tests drive the coupled fluid–structure `Simulation` through the Lua
//! pilot. To keep them to seconds they run at Δt = 0.01 s, four times the
//! seed's 2.5 ms. The last test asserts what that costs over the square
//! mission's first leg and turn; over the whole 12 s mission the two tracks were
//! measured (once, a three-minute run, not asserted here) to agree to about 2 mm.
//! The bounds and measured values are regression values from this code
//! (docs/references.md).

mod scripting_support;

use biofish::mission::{csv_columns, run_mission, RunOptions, RunReport};
use biofish::scripting::Limits;
use scripting_support::*;

fn run(tag: &str, mission: &str) -> (RunReport, Vec<Vec<f64>>) {
    let dir = temp_dir(tag);
    write_files(&dir, &[("mission.lua", mission)]);
    let (m, mut pilot) = load(&dir, Limits::default()).unwrap();
    let options = RunOptions {
        out_dir: dir.join("out"),
        plots: false,
        snapshots: None,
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
    csv_columns().iter().position(|c| c == name).unwrap()
}

/// A 4 m square (four body lengths a side) from the seed's 1.14 m/s, LOS with a
/// 1.5 m lookahead sampled every ΔT4 = 0.5 s, waypoints switched along track
/// 1 m before each corner. The last leg stops at (0, 2), short of the start,
/// where the vehicle would swim into its own starting wake.
///
/// Stated bound: |e| ≤ 1.2 m throughout, rms ≤ 0.5 m, and the last waypoint
/// reached. Right after each switch the error is the 1 m to the next leg; the
/// turns (tail root up to ~55°, turning radius about one body length) must not
/// overshoot beyond it. Measured: max 0.994 m, rms 0.369 m, reached at ~11 s.
/// The square mission of the test below, for `duration` s at step `dt`.
fn square(duration: f64, dt: f64) -> String {
    format!(
        "return {{ duration = {duration}, sample_time = 0.5, initial_speed = 1.14, dt = {dt},\n\
         waypoints = {{ {{0, 0}}, {{4, 0}}, {{4, 4}}, {{0, 4}}, {{0, 2}} }},\n\
         switching = require('path.switching').along_track{{ margin = 1.0 }},\n\
         guidance = require('guidance.los').new{{ lookahead = 1.5 }} }}"
    )
}

#[test]
fn los_holds_a_square_path_within_the_stated_cross_track_error() {
    let (report, _) = run("closed-square", &square(12.0, 0.01));
    let s = &report.summary;
    assert!(s.simulation_error.is_none(), "{:?}", s.simulation_error);
    assert!(
        s.max_cross_track_error <= 1.2,
        "max |e| = {} m",
        s.max_cross_track_error
    );
    assert!(
        s.rms_cross_track_error <= 0.5,
        "rms e = {} m",
        s.rms_cross_track_error
    );
    assert!(
        s.reached_final_waypoint,
        "stopped at waypoint {}",
        s.final_waypoint_index
    );
}

/// Starting 1 m to the left of a straight path, LOS must bring the vehicle back:
/// the cross-track error over the last 5 s stays within 0.05 m (measured: 5 mm;
/// the approach is slightly underdamped, a 6 cm undershoot at t ≈ 5 s).
#[test]
fn los_removes_an_initial_offset() {
    let (_, rows) = run(
        "closed-offset",
        "return { duration = 15.0, sample_time = 0.5, initial_y = 1.0, dt = 0.01,\n\
         waypoints = { {0, 0}, {40, 0} },\n\
         guidance = require('guidance.los').new{ lookahead = 2.0 } }",
    );
    let (t, e) = (column("t"), column("cross_track_error"));
    let late: Vec<f64> = rows.iter().filter(|r| r[t] >= 10.0).map(|r| r[e]).collect();
    let worst = late.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(worst <= 0.05, "|e| over the last 5 s up to {worst} m");
}

/// A C-start burst (θmax = 40°, ΔTa = 2 s) from 0.8 m/s: the seed's Fig. 13
/// reports a speed gain for every θmax tested; demand a gain of at least 20 %
/// one second after the burst (measured: 0.8 → 1.26 m/s).
#[test]
fn a_burst_raises_the_speed() {
    let (_, rows) = run(
        "closed-burst",
        "return { duration = 4.0, sample_time = 0.5, initial_speed = 0.8, dt = 0.01,\n\
         waypoints = { {0, 0}, {40, 0} },\n\
         guidance = require('guidance.speed_schedule').new{\n\
           inner = require('guidance.los').new{}, target_speed = 1.2, band = 0.1,\n\
           theta_max = math.rad(40), duration = 2.0, coast = 10.0 } }",
    );
    let (t, speed) = (column("t"), column("speed"));
    let after: f64 = rows.iter().find(|r| r[t] >= 3.0).unwrap()[speed];
    assert!(after >= 0.96, "speed 1 s after the burst: {after} m/s");
}

/// The Δt = 0.01 s these tests use against the seed's 2.5 ms, over the square
/// mission's first 3.5 s: the straight first leg, the waypoint switch at
/// x = 3 m and the start of the turn (tail root up to ≈ 0.5 rad).
#[test]
fn the_coarse_step_follows_the_seeds_step_through_the_first_turn() {
    let (_, coarse) = run("closed-dt-coarse", &square(3.5, 0.01));
    let (_, fine) = run("closed-dt-fine", &square(3.5, 0.0025));
    let (t, x, y, root) = (
        column("t"),
        column("x"),
        column("y"),
        column("tail_root_angle"),
    );
    let mut worst = 0.0f64;
    let mut compared = 0;
    for c in &coarse {
        if let Some(f) = fine.iter().find(|f| (f[t] - c[t]).abs() < 1e-9) {
            worst = worst.max((c[x] - f[x]).hypot(c[y] - f[y]));
            compared += 1;
        }
    }
    let turned = coarse.iter().fold(0.0f64, |m, r| m.max(r[root].abs()));
    println!("Δt 0.01 vs 0.0025 s over 3.5 s: largest track difference {worst:.3e} m over {compared} rows; tail root up to {turned:.3} rad");
    assert!(compared > 300, "{compared} common rows");
    assert!(turned > 0.2, "the first turn has begun ({turned} rad)");
    // Measured 3.15e-4 m with the extrapolated midpoint, the default (1.06e-4 m
    // with the implicit midpoint; tail root up to 1.05 rad); bound twice that.
    assert!(worst < 6.3e-4, "track difference {worst} m");
}
