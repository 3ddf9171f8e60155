//! `biofish airfoil`: a rigid section (symmetric NACA, or from a coordinate
//! file) in canonical motions, written as CSV.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use biofish::check;
use biofish::geometry::{BodyGeometry, CoordinateSection, NacaSection};
use biofish::hydro::{Flow, FlowParams};
use biofish::io::{SnapshotHeader, SnapshotSchedule, SnapshotWriter};
use biofish::render::snapshot_path_for;
use biofish::validation::{AirfoilCase, AirfoilMotion, AirfoilSample, RigidFoil};
use clap::ValueEnum;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Motion {
    /// The steady solution at --alpha-deg (a straight wake to infinity; one row at t = 0).
    Steady,
    /// Impulsive start from rest to --speed at --alpha-deg (Wagner's problem).
    Impulsive,
    /// Harmonic plunge y = H sin(ωt) of the pivot (positive up), H = --amplitude.
    Plunge,
    /// Harmonic pitch α = A + P sin(ωt) about --pivot, P = --pitch-amplitude-deg.
    Pitch,
    /// Pitch ramp about --pivot from A to A + P over --ramp-time, α = A + P(3τ² − 2τ³).
    Ramp,
}

const COLUMNS: &str = "\
The foil flies at --speed towards −x through still water and starts impulsively
from rest at t = 0. CSV columns:
  t            time, s
  cl, ct       lift and thrust (= −drag) on ½ρU²c
  cm           moment about the quarter chord, nose-up positive, on ½ρU²c²
  gamma_bound  bound circulation, m²/s (counter-clockwise positive)
  gamma_wake   total wake circulation, m²/s
  n_wake       number of wake vortices
  cpow         power put into the fluid on ½ρU³c
  h            pivot height, m
  alpha_deg    nose-up incidence, degrees";

#[derive(clap::Args, Debug)]
#[command(after_long_help = COLUMNS)]
pub struct Args {
    /// The prescribed motion.
    #[arg(long, value_enum)]
    motion: Motion,
    /// Mean nose-up incidence, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    alpha_deg: f64,
    /// Plunge amplitude H of the pivot, metres (plunge).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    amplitude: f64,
    /// Pitch amplitude P, degrees (pitch; the rise of a ramp).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pitch_amplitude_deg: f64,
    /// Pivot of the pitch (and the point the plunge moves) as a fraction of chord from the LE.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pivot: f64,
    /// Reduced frequency k = ωc/2U (plunge, pitch).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    reduced_frequency: f64,
    /// Symmetric NACA 4-digit section 00TT.
    #[arg(long, default_value = "0012")]
    naca: String,
    /// Section coordinate file instead of --naca: Selig (name line, then x y from
    /// the TE over the upper surface to the LE and back; the reverse order too),
    /// Lednicer, or a first line `n le` (U2DIIF). Normalised to --chord, re-panelled
    /// with --panels; a trailing-edge gap of up to 0.5 % chord is closed.
    #[arg(long, value_name = "FILE", conflicts_with = "naca")]
    section: Option<PathBuf>,
    /// Duration of the ramp, s [default: 1.5 c/U].
    #[arg(long, allow_negative_numbers = true)]
    ramp_time: Option<f64>,
    /// Flight speed U, m/s.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    speed: f64,
    /// Chord c, m.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    chord: f64,
    /// Number of surface panels (even, at least 8), cosine-clustered at LE and TE.
    #[arg(long, default_value_t = 80)]
    panels: usize,
    /// Time step, s [default: 0.02 c/U, and at most a 64th of the period].
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Simulated time, s [default: 10 c/U for impulsive and ramp, 4 periods for plunge and pitch].
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Core radius of the wake vortices as a fraction of chord.
    #[arg(long, default_value_t = 0.02, allow_negative_numbers = true)]
    core_radius: f64,
    /// Fluid density, kg/m³.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    density: f64,
    /// Output CSV file.
    #[arg(long)]
    csv: PathBuf,
    /// Record the foil and its wake every EVERY seconds into NAME.snapshots.jsonl
    /// beside the --csv NAME.csv (docs/outputs.md); `biofish render` draws it.
    #[arg(long, value_name = "EVERY")]
    snapshots: Option<f64>,
}

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let motion = match args.motion {
        Motion::Steady => AirfoilMotion::Steady,
        Motion::Impulsive => AirfoilMotion::Impulsive,
        Motion::Plunge => AirfoilMotion::Plunge,
        Motion::Pitch => AirfoilMotion::Pitch,
        Motion::Ramp => AirfoilMotion::Ramp,
    };
    let section = NacaSection::from_designation(&args.naca)?;
    let coordinates = args
        .section
        .as_deref()
        .map(CoordinateSection::from_file)
        .transpose()?;
    check_options(&args, motion)?;
    let mut case = AirfoilCase {
        motion,
        foil: RigidFoil {
            section,
            coordinates,
            chord: args.chord,
            speed: args.speed,
            panels: args.panels,
            dt: 0.0,
            duration: 0.0,
            pitch_amplitude: args.pitch_amplitude_deg.to_radians(),
            reduced_frequency: args.reduced_frequency,
            pivot: args.pivot,
            flow: FlowParams {
                density: args.density,
                core_radius: args.core_radius * args.chord,
                ..FlowParams::default()
            },
        },
        alpha: args.alpha_deg.to_radians(),
        plunge_amplitude: args.amplitude,
        ramp_time: args.ramp_time.unwrap_or(1.5 * args.chord / args.speed),
    };
    let convective = args.chord / args.speed;
    let oscillating = matches!(motion, AirfoilMotion::Plunge | AirfoilMotion::Pitch);
    let period = 2.0 * std::f64::consts::PI / case.omega();
    case.foil.dt = args.dt.unwrap_or(if oscillating {
        (0.02 * convective).min(period / 64.0)
    } else {
        0.02 * convective
    });
    case.foil.duration = args.duration.unwrap_or(if oscillating {
        4.0 * period
    } else {
        10.0 * convective
    });
    case.validate()?;

    let mut recorder = match args.snapshots {
        Some(every) => {
            check::ensure(
                every.is_finite() && every > 0.0,
                "--snapshots",
                every,
                "must be finite and > 0 s",
            )?;
            let mut header = SnapshotHeader::new("airfoil", &args.naca, every, case.foil.dt);
            header.chord = args.chord;
            header.core_radius = args.core_radius * args.chord;
            header.panels = args.panels;
            let path = snapshot_path_for(&args.csv);
            Some((
                SnapshotWriter::create(&path, &header)?,
                SnapshotSchedule::new(every, case.foil.dt),
            ))
        }
        None => None,
    };
    let mut write_error = None;
    let mut observe = |s: &AirfoilSample, q: &[f64; 3], geom: &BodyGeometry, flow: &Flow| {
        let Some((writer, schedule)) = recorder.as_mut() else {
            return;
        };
        if write_error.is_some() || !schedule.due(s.t) {
            return;
        }
        let result = writer.write(
            s.t,
            *q,
            s.gamma_bound,
            None,
            geom.nodes.iter().map(|p| (p.x, p.y)),
            flow.vortices()
                .iter()
                .map(|v| (v.position.x, v.position.y, v.gamma)),
        );
        if let Err(e) = result {
            write_error = Some(e);
        }
    };
    let bar = indicatif::ProgressBar::new(1);
    let samples = case.run_observed(
        |step, steps| {
            bar.set_length(steps as u64);
            bar.set_position(step as u64);
        },
        if args.snapshots.is_some() {
            Some(&mut observe)
        } else {
            None
        },
    )?;
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e.into());
    }

    let mut out = BufWriter::new(
        File::create(&args.csv)
            .map_err(|e| format!("cannot create --csv {}: {e}", args.csv.display()))?,
    );
    writeln!(
        out,
        "t,cl,ct,cm,gamma_bound,gamma_wake,n_wake,cpow,h,alpha_deg"
    )?;
    for s in &samples {
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            s.t,
            s.cl,
            s.ct,
            s.cm,
            s.gamma_bound,
            s.gamma_wake,
            s.n_wake,
            s.cpow,
            s.h,
            s.alpha.to_degrees()
        )?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// Checks the options the defaults are derived from, so an error names the
/// option the user gave rather than a derived quantity.
fn check_options(args: &Args, motion: AirfoilMotion) -> Result<(), check::InvalidParameter> {
    let positive = [
        ("--chord", args.chord),
        ("--speed", args.speed),
        ("--core-radius", args.core_radius),
    ];
    for (name, v) in positive {
        check::positive(name, v)?;
    }
    if matches!(motion, AirfoilMotion::Plunge | AirfoilMotion::Pitch) {
        check::positive("--reduced-frequency", args.reduced_frequency)?;
    }
    for (name, v) in [
        ("--alpha-deg", args.alpha_deg),
        ("--pitch-amplitude-deg", args.pitch_amplitude_deg),
    ] {
        check::in_range(name, v, -90.0, 90.0)?;
    }
    check::in_range("--pivot", args.pivot, -1.0, 2.0)?;
    check::ensure(
        args.amplitude.is_finite() && args.amplitude.abs() <= 10.0 * args.chord,
        "--amplitude",
        args.amplitude,
        "must be finite and at most 10 chords",
    )?;
    check::ensure(
        args.panels <= biofish::geometry::MAX_PANELS,
        "--panels",
        args.panels,
        format!("at most {}", biofish::geometry::MAX_PANELS),
    )?;
    for (name, v) in [
        ("--dt", args.dt),
        ("--duration", args.duration),
        ("--ramp-time", args.ramp_time),
    ] {
        if let Some(v) = v {
            check::positive(name, v)?;
        }
    }
    Ok(())
}
