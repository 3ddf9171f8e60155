//! `biofish maneuver turn|cstart|swim|cruise`: the vehicle's canonical maneuvers.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use biofish::check;
use biofish::coupling::{CouplingScheme, DragModel, Outputs, SimConfig, Simulation, SpineCommand};
use biofish::dynamics::Integrator;
use biofish::hydro::{Amalgamation, TreecodeParams, WakeSummation};
use biofish::mission::{standard_plots, SnapshotRecorder, TrajectoryCsv};
use biofish::outputs::Record;
use biofish::render::snapshot_path_for;
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Kind {
    /// Tail root ramped to a fixed deflection; the vehicle settles into a steady turn.
    Turn,
    /// The seed's fast start (acceleration case 1): +θmax, −θmax, +θmax/2, 0 over ΔTa.
    Cstart,
    /// A swimming start: continuous undulation of the tail root.
    Swim,
    /// Straight cruise with the spine straight and the tail passive.
    Cruise,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Scheme {
    /// Added mass solved with the structure (stable for any mass ratio).
    Implicit,
    /// The seed's explicit staggered scheme (diverges once added mass > structural mass).
    Explicit,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Drag {
    /// No skin friction (the seed's inviscid model).
    Paper,
    /// ITTC-57 friction line × form factor 1.25 on the wetted surface.
    Ittc,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Wake {
    /// The treecode at its default order, θ and leaf size.
    Treecode,
    /// The direct O(N_w²) sum, the reference.
    Direct,
}

#[derive(clap::Args)]
pub struct Args {
    /// Which maneuver.
    #[arg(value_enum)]
    kind: Kind,
    /// Results CSV, one row per time step.
    #[arg(long)]
    csv: PathBuf,
    /// Folder for the SVG plots (trajectory, tail root, joint-6 torque, speed).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Record the body and the wake every EVERY seconds of simulated time into
    /// NAME.snapshots.jsonl beside the --csv NAME.csv (docs/outputs.md), at t = 0
    /// and at the first step at or after each multiple of EVERY; `biofish render`
    /// draws it.
    #[arg(long, value_name = "EVERY")]
    snapshots: Option<f64>,
    /// Simulated time, s [default: turn 12, cstart 4, swim 4, cruise 5].
    #[arg(long)]
    duration: Option<f64>,
    /// Internal time step, s [default: 0.0025].
    #[arg(long)]
    dt: Option<f64>,
    /// Surface panels [default: 40].
    #[arg(long)]
    panels: Option<usize>,
    /// Initial speed, m/s [default: cstart and swim 0.11, turn and cruise 1.14].
    #[arg(long)]
    initial_speed: Option<f64>,
    /// Turn: tail-root deflection, degrees (limit ±60).
    #[arg(long, default_value_t = 30.0)]
    angle_deg: f64,
    /// Turn: time to ramp the tail root to its deflection, s.
    #[arg(long, default_value_t = 1.0)]
    ramp_time: f64,
    /// C-start: θmax, degrees (limit ±80).
    #[arg(long, default_value_t = 80.0)]
    theta_max_deg: f64,
    /// C-start: maneuver time ΔTa, s; it starts at 0.25 s so +θmax is reached at 0.75 s.
    #[arg(long, default_value_t = 2.0)]
    maneuver_time: f64,
    /// Swim: tail-root amplitude, degrees (limit ±60).
    #[arg(long, default_value_t = 30.0)]
    amplitude_deg: f64,
    /// Swim: tail-beat frequency, Hz.
    #[arg(long, default_value_t = 1.0)]
    frequency: f64,
    /// Coupling scheme [default: implicit].
    #[arg(long, value_enum)]
    scheme: Option<Scheme>,
    /// Skin-friction model [default: paper].
    #[arg(long, value_enum)]
    drag: Option<Drag>,
    /// Wake summation [default: treecode].
    #[arg(long, value_enum)]
    wake: Option<Wake>,
    /// Far-wake amalgamation at its default parameters [default: true].
    #[arg(long)]
    amalgamation: Option<bool>,
    /// Time integrator of the structure: extrapolated-midpoint (the default;
    /// one flow solve a step, second order), implicit-midpoint (three flow
    /// solves a step), predicted-midpoint (two), linearly-implicit-euler (one
    /// flow solve a step, first order), or the
    /// explicit ones (explicit-euler, semi-implicit-euler, heun, rk4, unstable
    /// with the default tail) [default: extrapolated-midpoint].
    #[arg(long)]
    integrator: Option<Integrator>,
    /// A JSON (.json) or TOML (.toml) file of simulation parameters (the fields of
    /// SimConfig). Precedence: the maneuver's defaults, then the file, then the
    /// options given on the command line.
    #[arg(long)]
    config: Option<PathBuf>,
}

/// When the C-start begins, s: +θmax is then reached a quarter of ΔTa later (0.75 s).
const CSTART_BEGIN: f64 = 0.25;

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let defaults = SimConfig {
        initial_speed: match args.kind {
            Kind::Cstart | Kind::Swim => 0.11,
            Kind::Turn | Kind::Cruise => 1.14,
        },
        ..SimConfig::default()
    };
    let mut config = match &args.config {
        Some(path) => load_config(path, &defaults)?,
        None => defaults,
    };
    if let Some(dt) = args.dt {
        config.dt = dt;
    }
    if let Some(panels) = args.panels {
        config.panels = panels;
    }
    if let Some(speed) = args.initial_speed {
        config.initial_speed = speed;
    }
    match args.scheme {
        Some(Scheme::Implicit) => config.coupling = CouplingScheme::AddedMassImplicit,
        Some(Scheme::Explicit) => config.coupling = CouplingScheme::Explicit,
        None => {}
    }
    match args.drag {
        Some(Drag::Ittc) => {
            config.drag = DragModel::Ittc57 {
                form_factor: 1.25,
                kinematic_viscosity: 1.0e-6,
            }
        }
        Some(Drag::Paper) => config.drag = DragModel::Paper,
        None => {}
    }
    match args.wake {
        Some(Wake::Treecode) => config.wake = WakeSummation::Treecode(TreecodeParams::default()),
        Some(Wake::Direct) => config.wake = WakeSummation::Direct,
        None => {}
    }
    match args.amalgamation {
        Some(true) => config.amalgamation = Some(Amalgamation::default()),
        Some(false) => config.amalgamation = None,
        None => {}
    }
    if let Some(integrator) = args.integrator {
        config.integrator = integrator;
    }
    let duration = args.duration.unwrap_or(match args.kind {
        Kind::Turn => 12.0,
        Kind::Cstart | Kind::Swim => 4.0,
        Kind::Cruise => 5.0,
    });
    check::positive("--duration", duration)?;
    if duration < config.dt {
        return Err(format!(
            "--duration {duration} is shorter than one time step (dt = {})",
            config.dt
        )
        .into());
    }

    let mut sim = Simulation::new(config)?;
    let mut schedule = commands(&args);
    let mut writer = TrajectoryCsv::create(&args.csv, Record::Vehicle)
        .map_err(|e| format!("--csv {}: {e}", args.csv.display()))?;
    let mut history = vec![sim.outputs().clone()];
    writer.write(sim.outputs(), None)?;
    let name = format!("{:?}", args.kind).to_lowercase();
    let mut recorder = match args.snapshots {
        Some(every) => {
            check::ensure(
                every.is_finite() && every > 0.0,
                "--snapshots",
                every,
                "must be finite and > 0 s",
            )?;
            let path = snapshot_path_for(&args.csv);
            let mut r = SnapshotRecorder::create(&path, every, &sim, "maneuver", &name, &[])?;
            r.record_if_due(&sim, None)?;
            Some(r)
        }
        None => None,
    };
    let steps = (duration / sim.dt()).round() as u64;
    let progress = progress_bar(steps);
    let mut failure = None;
    for _ in 0..steps {
        while let Some((t, _)) = schedule.first() {
            if *t > sim.time() + 1e-9 {
                break;
            }
            sim.command(schedule.remove(0).1)?;
        }
        if let Err(e) = sim.step() {
            failure = Some(e);
            break;
        }
        writer.write(sim.outputs(), None)?;
        if let Some(r) = recorder.as_mut() {
            r.record_if_due(&sim, None)?;
        }
        history.push(sim.outputs().clone());
        progress.inc(1);
    }
    progress.finish_and_clear();
    if let Some(dir) = &args.plot {
        standard_plots(dir, "", &history, None)
            .map_err(|e| format!("--plot {}: {e}", dir.display()))?;
    }
    report(args.kind, &history);
    match failure {
        Some(e) => {
            eprintln!(
                "biofish: the run stopped: {e}; results up to then are in {}",
                args.csv.display()
            );
            Ok(ExitCode::FAILURE)
        }
        None => Ok(ExitCode::SUCCESS),
    }
}

/// Timed commands of each maneuver, in time order.
fn commands(args: &Args) -> Vec<(f64, SpineCommand)> {
    match args.kind {
        Kind::Turn => vec![(
            0.0,
            SpineCommand::TailRoot {
                angle: args.angle_deg.to_radians(),
                ramp_time: args.ramp_time,
            },
        )],
        Kind::Cstart => vec![(
            CSTART_BEGIN,
            SpineCommand::CStart {
                theta_max: args.theta_max_deg.to_radians(),
                duration: args.maneuver_time,
            },
        )],
        Kind::Swim => vec![(
            0.0,
            SpineCommand::Undulate {
                amplitude: args.amplitude_deg.to_radians(),
                frequency: args.frequency,
            },
        )],
        Kind::Cruise => vec![],
    }
}

/// Reads a JSON or TOML parameter file over `defaults`: fields the file names
/// replace the defaults, the others keep them; unknown fields are an error.
fn load_config(path: &Path, defaults: &SimConfig) -> Result<SimConfig, Box<dyn std::error::Error>> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("--config {shown}: {e}"))?;
    let file: serde_json::Value = match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => toml::from_str(&text).map_err(|e| format!("--config {shown}: {e}"))?,
        Some("json") => {
            serde_json::from_str(&text).map_err(|e| format!("--config {shown}: {e}"))?
        }
        _ => return Err(format!("--config {shown}: expected a .json or .toml file").into()),
    };
    let serde_json::Value::Object(fields) = file else {
        return Err(format!("--config {shown}: expected a table of SimConfig fields").into());
    };
    let mut merged = serde_json::to_value(defaults)?;
    if let serde_json::Value::Object(base) = &mut merged {
        base.extend(fields);
    }
    serde_json::from_value(merged).map_err(|e| format!("--config {shown}: {e}").into())
}

fn progress_bar(steps: u64) -> ProgressBar {
    // Short runs finish before a bar is worth drawing.
    if steps < 400 {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(steps);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    bar
}

/// Prints the maneuver's key numbers.
fn report(kind: Kind, h: &[Outputs]) {
    let Some(last) = h.last() else { return };
    let peak_torque = h
        .iter()
        .map(|o| o.joint_torques[5].abs())
        .fold(0.0, f64::max);
    println!(
        "t = {:.3} s: speed {:.4} m/s, energy {:.4} J, |Q6| max {:.4} N·m",
        last.t, last.speed, last.energy, peak_torque
    );
    match kind {
        Kind::Turn => {
            let tail: Vec<_> = h[h.len() * 3 / 5..].iter().map(|o| (o.x, o.y)).collect();
            match biofish::control::fit_circle(&tail) {
                Some((_, r)) => {
                    println!("turning radius {r:.4} m (circle fit over the last 40 % of the run)")
                }
                None => println!("turning radius: the path is straight"),
            }
        }
        Kind::Cstart | Kind::Swim => {
            let at = |t: f64| {
                h.iter()
                    .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            };
            if let Some(o) = at(2.25) {
                println!(
                    "speed at t = {:.3} s: {:.4} m/s (seed, fast start: 3.76 c/s)",
                    o.t, o.speed
                );
            }
            let accel = h
                .windows(2)
                .map(|w| (w[1].speed - w[0].speed) / (w[1].t - w[0].t))
                .fold(f64::NEG_INFINITY, f64::max);
            println!("peak acceleration {accel:.4} m/s²");
        }
        Kind::Cruise => {
            println!(
                "speed change {:.4} m/s over the run",
                last.speed - h[0].speed
            );
        }
    }
}
