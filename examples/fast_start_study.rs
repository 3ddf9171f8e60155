//! The fast start's open candidates (docs/reproduction/fast_start.md): what the
//! seed's "velocity" measures, the reading of its mass properties, and the ramp
//! shape and timing of the spine schedule. One run per row, one change each,
//! from 0.11 m/s with θmax = 80°, ΔTa = 2 s from t = 0.25 s, every vortex kept:
//!
//! ```sh
//! cargo run --release --example fast_start_study -- [DT] [ROW ...]
//! ```
//!
//! DT defaults to the seed's 0.0025 s; ROW names choose rows (default: all).
//! The alternative tail-root schedules are driven through the joint-angle servo
//! with feed-forward, setpoint = q + 2 q̇/ω + q̈/ω², which a critically damped
//! servo of natural frequency ω follows exactly; the row `servo, quintic`
//! drives the shipped C-start that way and checks the harness against the
//! scheduled run.

use std::f64::consts::PI;

use biofish::body::Vehicle;
use biofish::control::{fifth_order_ramp, SpineSchedule, SpineShape};
use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use nalgebra::Vector2;

const BEGIN: f64 = 0.25;
const DTA: f64 = 2.0;
const DURATION: f64 = 4.0;
const THETA_MAX: f64 = 80.0 * PI / 180.0;

/// How the tail root is driven.
#[derive(Clone, Copy)]
enum Drive {
    /// The shipped `SpineCommand::CStart`.
    Schedule,
    /// θ_TE(t) through the servo with feed-forward, bend shape Eq. 1 with (s1, s2)
    /// (None: the default shape).
    Servo(fn(f64) -> (f64, f64, f64), Option<(f64, f64)>),
}

/// The C-start's four targets and the times they are reached.
fn targets() -> [(f64, f64); 4] {
    let q = DTA / 4.0;
    [
        (BEGIN + q, THETA_MAX),
        (BEGIN + 2.0 * q, -THETA_MAX),
        (BEGIN + 3.0 * q, THETA_MAX / 2.0),
        (BEGIN + 4.0 * q, 0.0),
    ]
}

/// Piecewise ramps: each transition over `ramp` s, ending `lag` s before its
/// quarter ends (lag 0: reached at the quarter's end), `shape` the ramp in u ∈ [0, 1].
fn ramps(t: f64, ramp: f64, lag: f64, shape: fn(f64) -> (f64, f64, f64)) -> (f64, f64, f64) {
    let mut from = 0.0;
    for (end, target) in targets() {
        let (t1, t0) = (end - lag, end - lag - ramp);
        if t < t0 {
            return (from, 0.0, 0.0);
        }
        if t < t1 {
            let (p, dp, ddp) = shape((t - t0) / ramp);
            let d = target - from;
            return (from + d * p, d * dp / ramp, d * ddp / (ramp * ramp));
        }
        from = target;
    }
    (from, 0.0, 0.0)
}

fn linear(u: f64) -> (f64, f64, f64) {
    (u, 1.0, 0.0)
}
fn cosine(u: f64) -> (f64, f64, f64) {
    let w = PI;
    (
        0.5 - 0.5 * (w * u).cos(),
        0.5 * w * (w * u).sin(),
        0.5 * w * w * (w * u).cos(),
    )
}

fn quintic_quarters(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 4.0, 0.0, fifth_order_ramp)
}
fn linear_quarters(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 4.0, 0.0, linear)
}
fn cosine_quarters(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 4.0, 0.0, cosine)
}
/// Hold, then switch in the last half of each quarter (targets at the same times).
fn late_switch(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 8.0, 0.0, fifth_order_ramp)
}
/// Hold, then switch in the last eighth of each quarter.
fn late_switch_16(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 16.0, 0.0, fifth_order_ramp)
}
/// Switch in the first half of each quarter, then hold (targets reached ΔTa/8 early).
fn early_switch(t: f64) -> (f64, f64, f64) {
    ramps(t, DTA / 8.0, DTA / 8.0, fifth_order_ramp)
}

struct Row {
    name: &'static str,
    config: SimConfig,
    drive: Drive,
}

/// Speeds of one run: per step (t, centre of mass, its forward component u,
/// nose, base body's centre of mass), m/s.
struct Trace {
    t: Vec<f64>,
    com: Vec<f64>,
    u: Vec<f64>,
    nose: Vec<f64>,
    base: Vec<f64>,
    heading: Vec<f64>,
}

fn run(row: &Row) -> Result<Trace, String> {
    let mut sim = Simulation::new(row.config.clone()).map_err(|e| e.to_string())?;
    let chain = sim.vehicle().chain.clone();
    let base_com = sim.vehicle().base.com;
    let w = row.config.servo_frequency;
    let dt = sim.dt();
    let mut schedule = SpineSchedule::straight(&chain).map_err(|e| e.to_string())?;
    let steps = (DURATION / dt).round() as usize;
    let mut tr = Trace {
        t: vec![],
        com: vec![],
        u: vec![],
        nose: vec![],
        base: vec![],
        heading: vec![],
    };
    let mut commanded = false;
    for _ in 0..steps {
        let t = sim.time();
        match row.drive {
            Drive::Schedule => {
                if !commanded && t >= BEGIN - 1e-9 {
                    sim.command(SpineCommand::CStart {
                        theta_max: THETA_MAX,
                        duration: DTA,
                    })
                    .map_err(|e| e.to_string())?;
                    commanded = true;
                }
            }
            Drive::Servo(profile, shape) => {
                if let Some((s1, s2)) = shape {
                    schedule.shape = SpineShape::new(&chain, s1, s2).map_err(|e| e.to_string())?;
                }
                // The setpoint at mid-step, with feed-forward.
                let (q, qd, qdd) = schedule
                    .shape
                    .joints((0.0, 0.0, 0.0), profile(t + 0.5 * dt));
                let angles = std::array::from_fn(|i| q[i] + 2.0 * qd[i] / w + qdd[i] / (w * w));
                sim.command(SpineCommand::JointAngles { angles })
                    .map_err(|e| e.to_string())?;
            }
        }
        sim.step()
            .map_err(|e| format!("t = {:.3} s: {e}", sim.time()))?;
        let o = sim.outputs();
        let (q, qd) = sim.coordinates();
        let nose = Vector2::new(qd[0], qd[1]);
        let (s, c) = q[2].sin_cos();
        let r = Vector2::new(
            c * base_com.x - s * base_com.y,
            s * base_com.x + c * base_com.y,
        );
        let base = nose + qd[2] * Vector2::new(-r.y, r.x);
        tr.t.push(o.t);
        tr.com.push(o.speed);
        tr.u.push(o.u);
        tr.nose.push(nose.norm());
        tr.base.push(base.norm());
        tr.heading.push(o.theta);
    }
    Ok(tr)
}

fn at(t: &[f64], v: &[f64], when: f64) -> f64 {
    let k = t
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - when).abs().total_cmp(&(b.1 - when).abs()))
        .map_or(0, |(k, _)| k);
    v[k]
}

fn peak(t: &[f64], v: &[f64]) -> (f64, f64) {
    t.iter()
        .zip(v)
        .filter(|(t, _)| **t >= BEGIN)
        .fold((f64::NEG_INFINITY, 0.0), |m, (t, v)| {
            if *v > m.0 {
                (*v, *t)
            } else {
                m
            }
        })
}

/// The seed's totals read as the base body's own (10 kg, 0.5 kg·m²), the links'
/// default masses on top: (mass, inertia about the centre of mass, com fraction).
fn base_body_totals() -> (f64, f64, f64) {
    let mut v = Vehicle::default();
    v.base.mass = 10.0;
    v.base.inertia = 0.5;
    let v = Vehicle::from_spec(v.into()).expect("a valid vehicle");
    let mut q = vec![0.0; v.n_coords()];
    q[2] = PI;
    let c = v.centre_of_mass(&q);
    (
        v.total_mass(),
        v.inertia_about_com(&q),
        c.norm() / v.chain.total_length(),
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dt: f64 = args
        .next()
        .map_or(0.0025, |s| s.parse().expect("a time step in s"));
    let only: Vec<String> = args.collect();
    let base = SimConfig {
        dt,
        initial_speed: 0.11,
        amalgamation: None,
        ..SimConfig::default()
    };
    let with = |f: &dyn Fn(&mut SimConfig)| {
        let mut c = base.clone();
        f(&mut c);
        c
    };
    let (bm, bi, bc) = base_body_totals();
    let rows = vec![
        Row {
            name: "default (schedule)",
            config: base.clone(),
            drive: Drive::Schedule,
        },
        Row {
            name: "servo, quintic quarters",
            config: base.clone(),
            drive: Drive::Servo(quintic_quarters, None),
        },
        Row {
            name: "servo, linear quarters",
            config: base.clone(),
            drive: Drive::Servo(linear_quarters, None),
        },
        Row {
            name: "servo, cosine quarters",
            config: base.clone(),
            drive: Drive::Servo(cosine_quarters, None),
        },
        Row {
            name: "servo, hold then switch in ΔTa/8",
            config: base.clone(),
            drive: Drive::Servo(late_switch, None),
        },
        Row {
            name: "servo, switch in ΔTa/8 then hold",
            config: base.clone(),
            drive: Drive::Servo(early_switch, None),
        },
        Row {
            name: "servo, bend in the rear half (s1 = 0.25 c)",
            config: base.clone(),
            drive: Drive::Servo(quintic_quarters, Some((0.25, 0.55))),
        },
        Row {
            name: "servo, hold then switch in ΔTa/16",
            config: base.clone(),
            drive: Drive::Servo(late_switch_16, None),
        },
        Row {
            name: "servo, hold then switch in ΔTa/8, inertia 0.83",
            config: with(&|c| c.inertia = 0.83),
            drive: Drive::Servo(late_switch, None),
        },
        Row {
            name: "servo, hold then switch in ΔTa/8, rear-half bend, inertia 0.83",
            config: with(&|c| c.inertia = 0.83),
            drive: Drive::Servo(late_switch, Some((0.25, 0.55))),
        },
        Row {
            name: "base-body inertia 0.5 (total 0.83)",
            config: with(&|c| c.inertia = 0.83),
            drive: Drive::Schedule,
        },
        Row {
            name: "base body 10 kg, 0.5 kg m2, links on top",
            config: with(&|c| {
                c.mass = bm;
                c.inertia = bi;
                c.com_fraction = bc;
            }),
            drive: Drive::Schedule,
        },
    ];
    println!("dt = {dt} s; base body 10 kg + links: {bm:.3} kg, {bi:.4} kg m2, com {bc:.4} c");
    println!("| row | V com 2.25 s | u com 2.25 s | V com peak (t) | V nose 2.25 s | V nose peak (t) | V base 2.25 s | V base peak (t) | V com 4 s | heading swing |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for row in rows
        .iter()
        .filter(|r| only.is_empty() || only.iter().any(|o| r.name.contains(o.as_str())))
    {
        match run(row) {
            Ok(tr) => {
                let a = |v: &[f64]| at(&tr.t, v, 2.25);
                let (pc, tc) = peak(&tr.t, &tr.com);
                let (pn, tn) = peak(&tr.t, &tr.nose);
                let (pb, tb) = peak(&tr.t, &tr.base);
                let man: Vec<f64> =
                    tr.t.iter()
                        .zip(&tr.heading)
                        .filter(|(t, _)| (BEGIN..=BEGIN + DTA).contains(*t))
                        .map(|(_, h)| *h)
                        .collect();
                let swing = man.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - man.iter().cloned().fold(f64::INFINITY, f64::min);
                println!(
                    "| {} | {:.3} | {:.3} | {pc:.3} ({tc:.2} s) | {:.3} | {pn:.3} ({tn:.2} s) | {:.3} | {pb:.3} ({tb:.2} s) | {:.3} | {:.0}° |",
                    row.name,
                    a(&tr.com),
                    a(&tr.u),
                    a(&tr.nose),
                    a(&tr.base),
                    tr.com.last().copied().unwrap_or(f64::NAN),
                    swing.to_degrees()
                );
            }
            Err(e) => println!("| {} | stopped: {e} |", row.name),
        }
    }
}
