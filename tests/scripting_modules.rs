//! Each shipped Lua module computes its guidance law's formula: LOS (Fossen
//! Eq. 10.73), pure pursuit, the Eq. 40 network law, burst-coast, waypoint switching.

mod scripting_support;

use std::f64::consts::PI;
use std::path::Path;

use biofish::control::Mlp;
use biofish::coupling::SpineCommand;
use biofish::scripting::{shipped, Limits, MissionSource, ModuleRoot, Pilot};
use scripting_support::*;

fn tail_root(cmd: Option<SpineCommand>) -> (f64, f64) {
    match cmd {
        Some(SpineCommand::TailRoot { angle, ramp_time }) => (angle, ramp_time),
        other => panic!("expected a tail-root command, got {other:?}"),
    }
}

fn network(rel: &str) -> Mlp {
    Mlp::load(&lua_dir().join(rel)).unwrap()
}

#[test]
fn the_shipped_copy_matches_the_lua_folder_file_for_file() {
    fn walk(dir: &Path, base: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, base, out);
            } else {
                out.push(
                    path.strip_prefix(base)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/"),
                );
            }
        }
    }
    let mut on_disk = Vec::new();
    walk(&lua_dir(), &lua_dir(), &mut on_disk);
    on_disk.retain(|p| !p.starts_with("types/") && !p.starts_with('.'));
    on_disk.sort();
    let mut built_in: Vec<String> = shipped::FILES.iter().map(|(p, _)| p.to_string()).collect();
    built_in.sort();
    assert_eq!(on_disk, built_in, "update src/scripting/shipped.rs");
    for (rel, text) in shipped::FILES {
        assert_eq!(
            std::fs::read_to_string(lua_dir().join(rel)).unwrap(),
            *text,
            "{rel}"
        );
    }
}

#[test]
fn every_shipped_mission_loads() {
    for (rel, _) in shipped::FILES
        .iter()
        .filter(|(p, _)| p.starts_with("missions/"))
    {
        let (mission, pilot) =
            Pilot::load(&lua_dir().join(rel), &lua_dir()).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(mission.duration > 0.0 && pilot.fault().is_none(), "{rel}");
    }
    let (mission, _) = Pilot::load_default().unwrap();
    assert_eq!(mission.name, "default");
    assert!(
        mission.duration <= 30.0,
        "keep the default mission's simulated time moderate"
    );
}

#[test]
fn los_steers_by_the_lookahead_formula() {
    // Path along +x; the vehicle 1 m left of it, on course 0, at rest in yaw:
    // course_d = −atan(e/Δ), tail = turn_sign · kp · (course_d − 0) with turn_sign = −1.
    let (_, mut pilot) = load_mission(
        "mod-los",
        "return { duration = 5, waypoints = { {0, 0}, {10, 0} },\n\
         guidance = require('guidance.los').new{ lookahead = 1.5, kp = 0.8, kd = 0.3 } }",
    );
    let (angle, ramp) = tail_root(pilot.update(&state(0.0, 2.0, 1.0, 0.0, 1.0)));
    let expected = 0.8 * (1.0f64 / 1.5).atan();
    assert!((angle - expected).abs() < 1e-14, "{angle} vs {expected}");
    assert_eq!(ramp, 0.5, "ramp defaults to the sample time");
    // A yaw rate adds the damping term −turn_sign · kd · ω.
    let mut s = state(0.5, 2.0, 1.0, 0.0, 1.0);
    s.omega = 0.2;
    let (angle, _) = tail_root(pilot.update(&s));
    assert!((angle - (expected + 0.3 * 0.2)).abs() < 1e-14, "{angle}");
    // Far off the path the demand saturates at the ±60° navigation limit.
    let (angle, _) = tail_root(pilot.update(&state(1.0, 2.0, -50.0, PI, 1.0)));
    assert!((angle.abs() - PI / 3.0).abs() < 1e-15, "{angle}");
}

#[test]
fn pure_pursuit_aims_at_the_waypoint_or_the_carrot() {
    let (_, mut pilot) = load_mission(
        "mod-pp",
        "return { duration = 5, waypoints = { {0, 0}, {4, 3} },\n\
         guidance = require('guidance.pure_pursuit').new{ kp = 1.0, kd = 0.0 } }",
    );
    // From the origin on course 0 the waypoint bears atan2(3, 4).
    let (angle, _) = tail_root(pilot.update(&state(0.0, 0.0, 0.0, 0.0, 1.0)));
    assert!((angle + (3.0f64).atan2(4.0)).abs() < 1e-14, "{angle}");

    let (_, mut pilot) = load_mission(
        "mod-pp-carrot",
        "return { duration = 5, waypoints = { {0, 0}, {10, 0} },\n\
         guidance = require('guidance.pure_pursuit').new{ lookahead = 2.0, kp = 1.0, kd = 0.0 } }",
    );
    // At (3, 1) the carrot is (5, 0): bearing atan2(−1, 2).
    let (angle, _) = tail_root(pilot.update(&state(0.0, 3.0, 1.0, 0.0, 1.0)));
    assert!((angle - (1.0f64).atan2(2.0)).abs() < 1e-14, "{angle}");
}

#[test]
fn ann_navigation_feeds_eq_36_and_38_inputs_to_the_network() {
    let net = network("data/navigation_test.json");
    let (_, mut pilot) = load_mission(
        "mod-ann-nav",
        "return { duration = 5, sample_time = 0.5, waypoints = { {0, 0}, {10, 0} },\n\
         guidance = require('guidance.ann_navigation').new{ network = 'data/navigation_test.json' } }",
    );
    // V = 1 m/s, ΔT = 0.5 s: the target is V·ΔT = 0.5 m ahead of the projection
    // (2, 0), i.e. (2.5, 0); from (2, 0.5) on course 0 that is Δy = −0.5 m,
    // Δȳ = Δy/(V ΔT) = −1. First sample: θ_i = θ_i−1 = 0, so K_root = 0.
    let s = state(0.0, 2.0, 0.5, 0.0, 1.0);
    let (first, ramp) = tail_root(pilot.update(&s));
    let expected = net.eval(&[0.0, 0.0, -1.0]).unwrap()[0];
    assert!((first - expected).abs() < 1e-14, "{first} vs {expected}");
    assert_eq!(ramp, 0.5, "ramped over ΔT4");
    // Second sample: K_root = (θ_i − θ_i−1)·c/(V ΔT4) = first/0.5.
    let mut s = s;
    s.t = 0.5;
    let (second, _) = tail_root(pilot.update(&s));
    let expected = net.eval(&[first, first / 0.5, -1.0]).unwrap()[0];
    assert!((second - expected).abs() < 1e-14, "{second} vs {expected}");
}

#[test]
fn ann_navigation_limits_the_tail_root_to_60_degrees() {
    // A linear network y = 10·x̂₃ scaled to ±3 rad: saturates for any offset.
    let dir = temp_dir("mod-ann-limit");
    write_files(
        &dir,
        &[
            (
                "big.json",
                r#"{"format": "biofish-mlp-1", "input_min": [-1, -1, -1], "input_max": [1, 1, 1],
                    "output_min": [-3], "output_max": [3],
                    "layers": [{"activation": "linear", "weights": [[0, 0, 10]], "biases": [0]}]}"#,
            ),
            (
                "mission.lua",
                "return { duration = 5, waypoints = { {0, 0}, {10, 0} },\n\
                 guidance = require('guidance.ann_navigation').new{ network = 'big.json' } }",
            ),
        ],
    );
    let (_, mut pilot) = load(&dir, Limits::default()).unwrap();
    let (angle, _) = tail_root(pilot.update(&state(0.0, 2.0, -1.0, 0.0, 1.0)));
    assert!((angle - PI / 3.0).abs() < 1e-15, "{angle}");
    let (angle, _) = tail_root(pilot.update(&state(0.5, 2.0, 1.0, 0.0, 1.0)));
    assert!((angle + PI / 3.0).abs() < 1e-15, "{angle}");
}

#[test]
fn ann_navigation_loads_the_network_of_its_sample_time_in_its_axes() {
    // Two linear networks: ΔT = 0.5 s returns Δȳ in body axes (its third input
    // is named dy_bar_body), ΔT = 1.5 s returns −Δȳ in velocity axes.
    let net = |sign: i32, dy: &str| {
        format!(
            r#"{{"format": "biofish-mlp-1", "inputs": ["theta_root", "k_root", "{dy}"],
                "input_min": [-1, -1, -1], "input_max": [1, 1, 1], "output_min": [-1], "output_max": [1],
                "layers": [{{"activation": "linear", "weights": [[0, 0, {sign}]], "biases": [0]}}]}}"#
        )
    };
    let (body, velocity) = (net(1, "dy_bar_body"), net(-1, "dy_bar"));
    let mission = |dt: f64| {
        format!(
            "return {{ duration = 5, sample_time = {dt}, waypoints = {{ {{0, 0}}, {{10, 0}} }},\n\
             guidance = require('guidance.ann_navigation').new{{ networks = 'nets/nav' }} }}"
        )
    };
    // At (2, 0.2), heading 0.3 rad, swimming along x (course 0) at 1 m/s.
    let mut s = state(0.0, 2.0, 0.2, 0.0, 1.0);
    (s.theta, s.u, s.v) = (0.3, 0.3f64.cos(), -(0.3f64.sin()));
    let fly = |dt: f64| {
        let dir = temp_dir(&format!("mod-ann-dt{dt}"));
        let m = mission(dt);
        write_files(
            &dir,
            &[
                ("nets/nav_dt0.5.json", body.as_str()),
                ("nets/nav_dt1.5.json", velocity.as_str()),
                ("mission.lua", m.as_str()),
            ],
        );
        let (_, mut pilot) = load(&dir, Limits::default()).unwrap();
        let cmd = pilot.update(&s);
        (cmd, pilot.fault().map(str::to_string))
    };
    // ΔT = 0.5 s: the target (2.5, 0) is (0.5, −0.2) away, laterally
    // −0.5 sin 0.3 − 0.2 cos 0.3 in body axes; Δȳ = that / 0.5.
    let (angle, _) = tail_root(fly(0.5).0);
    let expected = (-0.5 * 0.3f64.sin() - 0.2 * 0.3f64.cos()) / 0.5;
    assert!((angle - expected).abs() < 1e-12, "{angle} vs {expected}");
    // ΔT = 1.5 s: the target (3.5, 0), laterally −0.2 in velocity axes.
    let (angle, _) = tail_root(fly(1.5).0);
    assert!((angle - 0.2 / 1.5).abs() < 1e-12, "{angle}");
    // No network for 0.3 s: the script stops with the reason (and the tail
    // is straightened).
    let (cmd, fault) = fly(0.3);
    assert_eq!(tail_root(cmd).0, 0.0);
    let fault = fault.expect("a fault");
    assert!(
        fault.contains("no navigation network for sample_time = 0.3 s")
            && fault.contains("nets/nav_dt0.3.json"),
        "{fault}"
    );
}

#[test]
fn controllers_ann_evaluates_the_weights_file_in_rust() {
    let net = network("data/navigation_test.json");
    let (_, mut pilot) = load_mission(
        "mod-controller",
        "local ann = require('controllers.ann')\n\
         local net = ann.load('data/navigation_test.json')\n\
         local y = net:eval({ 0.1, -0.2, 0.3 })\n\
         biofish.log(string.format('%.17g', y[1]))\n\
         return { duration = 5, waypoints = { {0, 0}, {10, 0} },\n\
         guidance = ann.new{ network = net, inputs = { 'tail_root_angle', 'omega', function(s) return s.y end } } }",
    );
    let logged: f64 = pilot.take_log()[0].message.parse().unwrap();
    assert_eq!(logged, net.eval(&[0.1, -0.2, 0.3]).unwrap()[0]);
    let mut s = state(0.0, 1.0, 0.4, 0.0, 1.0);
    s.tail_root = 0.05;
    s.omega = 0.1;
    let (angle, _) = tail_root(pilot.update(&s));
    assert_eq!(angle, net.eval(&[0.05, 0.1, 0.4]).unwrap()[0]);
}

#[test]
fn speed_schedule_bursts_below_the_band_then_coasts() {
    let (_, mut pilot) = load_mission(
        "mod-speed",
        "return { duration = 20, waypoints = { {0, 0}, {50, 0} },\n\
         guidance = require('guidance.speed_schedule').new{\n\
           inner = require('guidance.los').new{}, target_speed = 1.2, band = 0.1,\n\
           theta_max = 0.7, duration = 2.0, coast = 1.0 } }",
    );
    let slow = |t| state(t, t, 0.0, 0.0, 1.0);
    let burst = Some(SpineCommand::CStart {
        theta_max: 0.7,
        duration: 2.0,
    });
    assert_eq!(pilot.update(&slow(0.0)), burst);
    for k in 1..4 {
        // During the burst (t < 2 s) guidance stays quiet.
        let t = 0.5 * k as f64;
        assert_eq!(pilot.update(&slow(t)), None, "t = {t}");
    }
    // Coasting (2 s ≤ t < 3 s): the inner law steers.
    tail_root(pilot.update(&slow(2.0)));
    tail_root(pilot.update(&slow(2.5)));
    assert_eq!(pilot.update(&slow(3.0)), burst);
    // At speed no burst.
    let (_, mut pilot2) = load_mission(
        "mod-speed-fast",
        "return { duration = 20, waypoints = { {0, 0}, {50, 0} },\n\
         guidance = require('guidance.speed_schedule').new{\n\
           inner = require('guidance.los').new{}, target_speed = 1.2, theta_max = 0.7 } }",
    );
    tail_root(pilot2.update(&state(0.0, 0.0, 0.0, 0.0, 1.19)));
}

#[test]
fn speed_schedule_takes_theta_max_from_the_eq_42_network() {
    let net = network("data/acceleration_test.json");
    let (_, mut pilot) = load_mission(
        "mod-speed-ann",
        "return { duration = 20, waypoints = { {0, 0}, {50, 0} },\n\
         guidance = require('guidance.speed_schedule').new{\n\
           inner = require('guidance.los').new{}, target_speed = 1.5,\n\
           network = 'data/acceleration_test.json' } }",
    );
    match pilot.update(&state(0.0, 0.0, 0.0, 0.0, 0.9)) {
        Some(SpineCommand::CStart {
            theta_max,
            duration,
        }) => {
            let expected = net.eval(&[1.5 - 0.9, 0.9]).unwrap()[0];
            assert!(
                (theta_max - expected).abs() < 1e-14,
                "{theta_max} vs {expected}"
            );
            assert_eq!(duration, 2.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn switching_modules_set_the_mission_rule() {
    // Along track with no margin: switches at the perpendicular however far off.
    let (_, mut pilot) = load_mission(
        "mod-switch-along",
        "return { duration = 5, waypoints = { {0, 0}, {4, 0}, {4, 4} },\n\
         switching = require('path.switching').along_track{},\n\
         guidance = { update = function() end } }",
    );
    pilot.update(&state(0.0, 3.9, -2.0, 0.0, 1.0));
    assert_eq!(pilot.waypoint_index(), 1);
    pilot.update(&state(0.1, 4.1, -2.0, 0.0, 1.0));
    assert_eq!(pilot.waypoint_index(), 2);
    // Circle: only inside the radius.
    let (_, mut pilot) = load_mission(
        "mod-switch-circle",
        "return { duration = 5, waypoints = { {0, 0}, {4, 0}, {4, 4} },\n\
         switching = require('path.switching').circle{ radius = 0.5 },\n\
         guidance = { update = function() end } }",
    );
    pilot.update(&state(0.0, 4.1, -2.0, 0.0, 1.0));
    assert_eq!(pilot.waypoint_index(), 1);
    pilot.update(&state(0.1, 4.1, -0.3, 0.0, 1.0));
    assert_eq!(pilot.waypoint_index(), 2);
    pilot.update(&state(0.2, 4.0, 3.8, 0.0, 1.0));
    assert!(pilot.reached_final_waypoint());
}

#[test]
fn lua_sees_the_state_and_path_helpers() {
    let (_, mut pilot) = load_mission(
        "mod-state",
        "local checked = false\n\
         return { duration = 5, sample_time = 0.25, waypoints = { {0, 0}, {4, 0}, {4, 4} },\n\
         guidance = { update = function(self, s)\n\
           assert(s.t == 0 and s.x == 1 and s.y == 0.5 and s.speed == 2 and s.sample_time == 0.25)\n\
           assert(#s.spine_angle == 6 and #s.joint_torque == 6 and #s.tail_angle == 10 and s.spine_angle[6] == 0.06)\n\
           assert(s.waypoint_index == 2 and s.segment.index == 1 and s.segment.to[1] == 4)\n\
           assert(s.cross_track_error == 0.5 and s.along_track == 1 and s.finished == false)\n\
           local a, e = s.path:project(2, -1)\n\
           assert(a == 2 and e == -1)\n\
           local lx, ly = s.path:lookahead(3, 0, 2)\n\
           assert(math.abs(lx - 4) < 1e-12 and math.abs(ly - 1) < 1e-12)\n\
           assert(not pcall(s.path.update, s.path, 0, 0), 'the mission path is read-only')\n\
           local mine = biofish.path.new({ {0, 0}, {1, 0}, {1, 1} }, require('path.switching').circle{ radius = 0.1 })\n\
           assert(mine:update(1, 0.05) and mine:waypoint_index() == 3)\n\
           return { joint_angles = { 0.1, 0, 0, 0, 0, -0.1 } }\n\
         end } }",
    );
    let mut s = state(0.0, 1.0, 0.5, 0.0, 2.0);
    s.joint_angles[5] = 0.06;
    let cmd = pilot.update(&s);
    assert!(pilot.fault().is_none(), "{:?}", pilot.fault());
    assert_eq!(
        cmd,
        Some(SpineCommand::JointAngles {
            angles: [0.1, 0.0, 0.0, 0.0, 0.0, -0.1]
        })
    );
}

#[test]
fn mission_fields_override_the_vehicle() {
    let (mission, _) = load_mission(
        "mod-override",
        "return { duration = 12, sample_time = 1.0, waypoints = { {0, 0}, {4, 0} },\n\
         initial_speed = 0.5, mass = 12, drag = { model = 'ittc57', form_factor = 1.2, kinematic_viscosity = 1e-6 },\n\
         guidance = { update = function() end } }",
    );
    assert_eq!(mission.config.initial_speed, 0.5);
    assert_eq!(mission.config.mass, 12.0);
    assert_eq!(mission.duration, 12.0);
    assert_eq!(mission.sample_time, 1.0);
    let e = Pilot::load_with(
        MissionSource::Text {
            name: "bad.lua".into(),
            text: "return { duration = 1, waypoints = { {0, 0}, {4, 0} }, mass = -1, \
                   guidance = { update = function() end } }"
                .into(),
        },
        vec![ModuleRoot::Shipped],
        Limits::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("bad.lua") && e.contains("`mass`"), "{e}");
}

#[test]
fn math_random_is_seeded_the_same_in_every_pilot() {
    let mission = "biofish.log(string.format('%.17g', math.random()))\n\
                   return { duration = 1, waypoints = { {0, 0}, {4, 0} }, guidance = { update = function() end } }";
    let (_, mut a) = load_mission("mod-random-a", mission);
    let (_, mut b) = load_mission("mod-random-b", mission);
    assert_eq!(a.take_log()[0].message, b.take_log()[0].message);
}

/// A unicycle stand-in for the vehicle: constant speed V, the tail root
/// following its command with a first-order lag τ, and a path curvature
/// κ = −δ / R₁ (positive δ turns clockwise, the sign convention of
/// `guidance.steering`; R₁ = 1 m per rad puts the ±60° turn at about one body
/// length, as the seed's Case 3 turn on the spot). Integrated by explicit Euler
/// at the solver's 2.5 ms. Returns (max |e| after the first 2 s, last waypoint reached).
/// Runs `mission` on the unicycle stand-in: the largest |cross-track error|
/// after the first 2 s, whether the last waypoint was reached, and the distance
/// from the start at each whole second.
fn unicycle_run(tag: &str, mission: &str, duration: f64) -> (f64, bool, Vec<f64>) {
    let (_, mut pilot) = load_mission(tag, mission);
    let (v, tau, r1, dt) = (1.14, 0.3, 1.0, 0.0025);
    let (mut x, mut y, mut psi, mut delta, mut target) = (0.0f64, 0.0f64, 0.0f64, 0.0, 0.0);
    let mut max_e = 0.0f64;
    let mut distance = Vec::new();
    let steps = (duration / dt) as usize;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let omega = -v * delta / r1;
        let mut s = state(t, x, y, psi, v);
        s.omega = omega;
        s.tail_root = delta;
        if let Some(cmd) = pilot.update(&s) {
            target = tail_root(Some(cmd)).0;
        }
        assert!(pilot.fault().is_none(), "{:?}", pilot.fault());
        if t > 2.0 {
            max_e = max_e.max(pilot.cross_track_error().abs());
        }
        if k % 400 == 0 {
            distance.push(x.hypot(y));
        }
        delta += dt * (target - delta) / tau;
        psi += dt * omega;
        x += dt * v * psi.cos();
        y += dt * v * psi.sin();
    }
    (max_e, pilot.reached_final_waypoint(), distance)
}

const SQUARE: &str = "waypoints = { {0, 0}, {6, 0}, {6, 6}, {0, 6}, {0, 0} }";

/// 6 m legs. LOS switches 1 m (about one turning radius) before each corner:
/// right after a switch the error is that 1 m to the next leg, and the turn
/// must not overshoot beyond it. Pure pursuit switches inside 0.5 m of the
/// corner and cuts it. Measured max |e|: 1.00 m (LOS), 0.86 m (pure pursuit);
/// bound 1.2 m. With the turn sign flipped the vehicle spirals away
/// (|e| ≈ 20 m), so the bound is a real check.
#[test]
fn los_follows_a_square_on_a_unicycle_stand_in() {
    let (max_e, done, _) = unicycle_run(
        "mod-unicycle-los",
        &format!(
            "return {{ duration = 30, {SQUARE},\n\
             switching = require('path.switching').along_track{{ margin = 1.0 }},\n\
             guidance = require('guidance.los').new{{ lookahead = 2.0 }} }}"
        ),
        26.0,
    );
    assert!(done, "did not reach the last waypoint");
    assert!(max_e < 1.2, "max |e| = {max_e} m");
}

#[test]
fn pure_pursuit_follows_a_square_on_a_unicycle_stand_in() {
    let (max_e, done, _) = unicycle_run(
        "mod-unicycle-pp",
        &format!(
            "return {{ duration = 30, {SQUARE},\n\
             switching = require('path.switching').circle{{ radius = 0.5 }},\n\
             guidance = require('guidance.pure_pursuit').new{{ lookahead = 2.0 }} }}"
        ),
        26.0,
    );
    assert!(done, "did not reach the last waypoint");
    assert!(max_e < 1.2, "max |e| = {max_e} m");
}

#[test]
fn a_flipped_turn_sign_diverges_on_the_unicycle_stand_in() {
    // Flipped, every correction turns the vehicle further off the path: it must
    // leave the 6 m square for good, not merely overshoot. Measured: max |e| =
    // 19.0 m, the distance from the start growing every second to 26.3 m at 26 s.
    // Asserted: |e| beyond 5 m, the distance growing through the last 10 s and
    // ending beyond 13 m (half the measured, 1.5 × the square's diagonal).
    let (max_e, _, distance) = unicycle_run(
        "mod-unicycle-flipped",
        &format!(
            "return {{ duration = 30, {SQUARE},\n\
             guidance = require('guidance.los').new{{ lookahead = 2.0, turn_sign = 1 }} }}"
        ),
        26.0,
    );
    println!("flipped turn sign: max |e| = {max_e:.2} m, distance from the start each second {distance:.1?}");
    assert!(max_e > 5.0, "max |e| = {max_e} m");
    let late = &distance[distance.len() - 11..];
    assert!(
        late.windows(2).all(|w| w[1] > w[0]),
        "distance not growing: {late:?}"
    );
    assert!(*late.last().unwrap() > 13.0, "{late:?}");
}

#[test]
fn the_type_stubs_list_every_state_field() {
    let (_, mut pilot) = load_mission(
        "mod-stub-fields",
        "return { duration = 5, waypoints = { {0, 0}, {4, 0} },\n\
         guidance = { update = function(self, s)\n\
           local keys = {}\n\
           for k in pairs(s) do keys[#keys + 1] = k end\n\
           table.sort(keys)\n\
           biofish.log(table.concat(keys, ' '))\n\
         end } }",
    );
    pilot.update(&state(0.0, 0.0, 0.0, 0.0, 1.0));
    let keys = pilot.take_log().pop().unwrap().message;
    let stubs = std::fs::read_to_string(lua_dir().join("types/biofish.lua")).unwrap();
    let state_class = stubs
        .split("---@class biofish.State")
        .nth(1)
        .unwrap()
        .split("---@class")
        .next()
        .unwrap();
    let documented: Vec<&str> = state_class
        .lines()
        .filter_map(|l| l.strip_prefix("---@field "))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let mut seen: Vec<&str> = keys.split(' ').collect();
    seen.sort();
    let mut documented = documented;
    documented.sort();
    assert_eq!(seen, documented, "lua/types/biofish.lua is out of date");
}
