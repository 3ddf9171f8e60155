//! The one-stage integrators and the predicted midpoint against the linearly
//! implicit midpoint rule (called the default here: it was, until the
//! extrapolated midpoint) on the coupled problem: accuracy against the default's own
//! Δt error, and stability at long steps (docs/performance.md, "One flow solve
//! a step").
//!
//! ```sh
//! RAYON_NUM_THREADS=1 cargo run --release --example integrator_study -- accuracy [CASE ...] [--schemes=a,b]
//! RAYON_NUM_THREADS=1 cargo run --release --example integrator_study -- stability
//! ```
//!
//! `accuracy`: each case (`default`, the default mission, 20 s; `swim`,
//! `lua/missions/seed_acceleration_1_swim.lua`, 20 s; `cstart`,
//! `lua/missions/seed_acceleration_1.lua`, the fast start, 6 s; default: all
//! three) with each integrator at Δt = 2.5 ms and 1.25 ms. The reference is
//! the default integrator at 1.25 ms; every run is compared with it at the
//! 2.5 ms sample times (force and moment relative RMS over the history, final
//! position and heading, final actuator energy), and each one-stage run at
//! 2.5 ms also with the default at 2.5 ms. `stability`: the swimming start
//! (5 s) at Δt = 2.5, 5 and 10 ms with the default tail, a lightly damped
//! tail (a tenth of the damping) and a soft one (a tenth of the stiffness and
//! of the damping): completed or where it stopped, and the largest tail angle.

use std::path::PathBuf;
use std::time::Instant;

use biofish::coupling::{Deviation, Outputs, SimConfig, Simulation};
use biofish::dynamics::Integrator;
use biofish::mission::fly;
use biofish::scripting::{MissionSource, ModuleRoot, Pilot};

/// The scheme the others are compared with: the linearly implicit midpoint
/// rule (the default integrator until the extrapolated midpoint; the study's
/// "default" below).
const REFERENCE: Integrator = Integrator::LinearlyImplicitMidpoint;

/// The schemes compared: the reference first.
const SCHEMES: [Integrator; 5] = [
    Integrator::LinearlyImplicitMidpoint,
    Integrator::PredictedMidpoint,
    Integrator::ExtrapolatedMidpoint,
    Integrator::LinearlyImplicitEuler,
    Integrator::LinearlyImplicitMidpointStart,
];

/// The schemes named by `--schemes=a,b` among `args` (the default always
/// first, as the reference), else all of them; the other arguments.
fn schemes(args: &[String]) -> (Vec<Integrator>, Vec<String>) {
    let mut rest = Vec::new();
    let mut chosen = None;
    for a in args {
        match a.strip_prefix("--schemes=") {
            Some(list) => {
                let mut v = vec![REFERENCE];
                for name in list.split(',') {
                    let i: Integrator = name.parse().unwrap_or_else(|e| panic!("{e}"));
                    if !v.contains(&i) {
                        v.push(i);
                    }
                }
                chosen = Some(v);
            }
            None => rest.push(a.clone()),
        }
    }
    (chosen.unwrap_or_else(|| SCHEMES.to_vec()), rest)
}

/// A study case: a shipped mission and its duration, s.
struct Case {
    name: &'static str,
    file: &'static str,
    duration: f64,
}

const CASES: [Case; 3] = [
    Case {
        name: "default",
        file: "default.lua",
        duration: 20.0,
    },
    Case {
        name: "swim",
        file: "seed_acceleration_1_swim.lua",
        duration: 20.0,
    },
    Case {
        name: "cstart",
        file: "seed_acceleration_1.lua",
        duration: 6.0,
    },
];

/// A run's outputs at every step (the initial state first), its CPU-free wall
/// time and how it ended.
struct Run {
    history: Vec<Outputs>,
    wall: f64,
    error: Option<String>,
}

/// Runs `file` (under lua/missions/) for `duration` s with `change` applied to
/// its configuration.
fn run(file: &str, duration: f64, change: impl Fn(&mut SimConfig)) -> Run {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("lua/missions")
        .join(file);
    let (mut mission, mut pilot) = Pilot::load_with(
        MissionSource::File(path),
        vec![ModuleRoot::Shipped],
        Default::default(),
    )
    .expect("a shipped mission loads");
    change(&mut mission.config);
    let start = Instant::now();
    let mut sim = Simulation::new(mission.config.clone()).expect("a valid configuration");
    let steps = (duration / sim.dt()).round() as u64;
    let mut history = Vec::with_capacity(steps as usize + 1);
    let mut error = None;
    for step in 0..=steps {
        fly(&mut pilot, &mut sim).expect("the fallback command is accepted");
        history.push(sim.outputs().clone());
        if step == steps {
            break;
        }
        if let Err(e) = sim.step() {
            error = Some(e.to_string());
            break;
        }
    }
    Run {
        history,
        wall: start.elapsed().as_secs_f64(),
        error,
    }
}

/// Every `every`-th sample: a finer run at the coarser run's sample times.
fn thin(history: &[Outputs], every: usize) -> Vec<Outputs> {
    history.iter().step_by(every).cloned().collect()
}

fn row(label: &str, run: &[Outputs], reference: &[Outputs]) {
    let d = Deviation::between(run, reference);
    let (e, e_ref) = (run.last().unwrap().energy, reference.last().unwrap().energy);
    println!(
        "| {label} | {:.2e} | {:.2e} | {:.2} | {:.3} | {:.2e} |",
        d.force,
        d.moment,
        1e3 * d.position,
        d.heading.to_degrees(),
        (e - e_ref).abs() / e_ref.abs()
    );
}

fn accuracy(args: &[String]) {
    let (schemes, names) = schemes(args);
    for case in CASES
        .iter()
        .filter(|c| names.is_empty() || names.iter().any(|n| n == c.name))
    {
        println!(
            "## {} (lua/missions/{}, {} s)\n",
            case.name, case.file, case.duration
        );
        let mut runs = Vec::new();
        for &integrator in &schemes {
            for dt in [0.0025, 0.00125] {
                let r = run(case.file, case.duration, |c| {
                    c.dt = dt;
                    c.integrator = integrator;
                });
                let last = r.history.last().unwrap();
                eprintln!(
                    "{} {} dt {dt}: {} steps, {:.1} s wall, final ({:.4}, {:.4}) m, θ {:.3}°, energy {:.4} J{}",
                    case.name,
                    integrator.name(),
                    r.history.len() - 1,
                    r.wall,
                    last.x,
                    last.y,
                    last.theta.to_degrees(),
                    last.energy,
                    r.error.as_deref().map(|e| format!(", stopped: {e}")).unwrap_or_default()
                );
                runs.push((integrator, dt, r));
            }
        }
        let get = |i: Integrator, dt: f64| {
            let (_, _, r) = runs
                .iter()
                .find(|(a, b, _)| *a == i && *b == dt)
                .expect("run above");
            if dt < 0.002 {
                thin(&r.history, 2)
            } else {
                r.history.clone()
            }
        };
        let reference = get(REFERENCE, 0.00125);
        println!("Final pose and energy:\n");
        println!("| run | x (m) | y (m) | heading (°) | energy (J) | wall (s) |");
        println!("|---|---|---|---|---|---|");
        for (i, dt, r) in &runs {
            let last = r.history.last().unwrap();
            println!(
                "| {} at {} ms{} | {:.4} | {:.4} | {:.3} | {:.4} | {:.1} |",
                i.name(),
                1e3 * dt,
                if r.error.is_some() { " (stopped)" } else { "" },
                last.x,
                last.y,
                last.theta.to_degrees(),
                last.energy,
                r.wall
            );
        }
        println!("\nAgainst the reference (the default at 1.25 ms), at the 2.5 ms samples:\n");
        println!("| run | force RMS | moment RMS | final position (mm) | heading (°) | energy |");
        println!("|---|---|---|---|---|---|");
        for &i in &schemes {
            for dt in [0.0025, 0.00125] {
                if i == REFERENCE && dt < 0.002 {
                    continue;
                }
                row(
                    &format!("{} at {} ms", i.name(), 1e3 * dt),
                    &get(i, dt),
                    &reference,
                );
            }
        }
        println!("\nAgainst the default at 2.5 ms:\n");
        println!("| run | force RMS | moment RMS | final position (mm) | heading (°) | energy |");
        println!("|---|---|---|---|---|---|");
        let default = get(REFERENCE, 0.0025);
        for i in &schemes[1..] {
            row(
                &format!("{} at 2.5 ms", i.name()),
                &get(*i, 0.0025),
                &default,
            );
        }
        println!();
    }
}

fn stability(args: &[String]) {
    let (schemes, _) = schemes(args);
    let tails = [
        ("default tail (K 80, D 2.6)", 80.0, 2.6),
        ("lightly damped (K 80, D 0.26)", 80.0, 0.26),
        ("soft (K 8, D 0.26)", 8.0, 0.26),
    ];
    println!("## Stability: the swimming start, 5 s\n");
    println!("| tail | integrator | dt (ms) | result | max tail angle (°) | final x (m) |");
    println!("|---|---|---|---|---|---|");
    for (label, k, d) in tails {
        for &integrator in &schemes {
            for dt in [0.0025, 0.005, 0.01] {
                let r = run("seed_acceleration_1_swim.lua", 5.0, |c| {
                    c.dt = dt;
                    c.integrator = integrator;
                    c.tail_stiffness = k;
                    c.tail_damping = d;
                });
                let max_tail = r
                    .history
                    .iter()
                    .flat_map(|o| o.tail_angles.iter())
                    .fold(0.0f64, |m, a| m.max(a.abs()));
                let result = match &r.error {
                    None => "completed".to_string(),
                    Some(e) => format!("stopped at t = {:.3} s: {e}", r.history.last().unwrap().t),
                };
                println!(
                    "| {label} | {} | {} | {result} | {:.2} | {:.4} |",
                    integrator.name(),
                    1e3 * dt,
                    max_tail.to_degrees(),
                    r.history.last().unwrap().x
                );
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("accuracy") => accuracy(&args[1..]),
        Some("stability") => stability(&args[1..]),
        _ => {
            eprintln!(
                "usage: integrator_study accuracy [default|swim|cstart ...] [--schemes=a,b] \
                 | stability [--schemes=a,b]"
            );
            std::process::exit(2);
        }
    }
}
