//! `biofish validate …`: multibody validation cases.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use biofish::dynamics::Integrator;
use biofish::io::plot::{line_chart, Chart, Series};
use biofish::io::{CsvWriter, IoError};
use biofish::validation::{prescribed_motion, replay_torques, torque_history, DoublePendulum};

#[derive(clap::Subcommand)]
pub enum Case {
    /// The double compound pendulum of the seed's Figs. 6 and 8: m1 = m2 = 1 kg,
    /// L1 = L2 = 1 m, q1 = 0.5 sin 2t, q2 = 0.8 sin(2t + 0.3), 0 ≤ t ≤ 3 s.
    /// Writes `t,q1,q2,tau1,tau2` (torques by RNEA), or with `--from-torques`
    /// `t,q1,q2` from forward dynamics driven by those torques. SVG plots are
    /// written beside the CSV.
    Pendulum(PendulumArgs),
}

#[derive(clap::Args)]
pub struct PendulumArgs {
    /// Output CSV file.
    #[arg(long)]
    csv: PathBuf,
    /// Drive forward dynamics with the prescribed-motion torques and write the angles.
    #[arg(long)]
    from_torques: bool,
    /// Time step, s.
    #[arg(long, default_value_t = 0.0025, allow_hyphen_values = true)]
    dt: f64,
    /// Integrator for `--from-torques`: explicit-euler, semi-implicit-euler, heun,
    /// rk4, implicit-midpoint, linearly-implicit-euler, implicit-midpoint-start.
    #[arg(long, default_value = "implicit-midpoint")]
    integrator: Integrator,
}

pub fn run(case: Case) -> Result<ExitCode, Box<dyn std::error::Error>> {
    match case {
        Case::Pendulum(args) => pendulum(args),
    }
}

const T_END: f64 = 3.0;

fn pendulum(args: PendulumArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let p = DoublePendulum::default();
    if args.from_torques {
        let rows = replay_torques(&p, args.integrator, args.dt, T_END)?;
        write_csv(&args.csv, "t,q1,q2", rows.iter().map(|r| r.as_slice()))?;
        let reference = |r: &[f64; 3]| prescribed_motion(r[0]).0;
        let pick = |f: &dyn Fn(&[f64; 3]) -> f64| rows.iter().map(|r| (r[0], f(r))).collect();
        plot(
            &beside(&args.csv, "angles"),
            &format!(
                "Torques → angles ({}, Δt = {} s)",
                args.integrator.name(),
                args.dt
            ),
            "t, s",
            "joint angle, rad",
            &[
                ("q1 forward dynamics", pick(&|r| r[1])),
                ("q2 forward dynamics", pick(&|r| r[2])),
                ("q1 prescribed", pick(&|r| reference(r).x)),
                ("q2 prescribed", pick(&|r| reference(r).y)),
            ],
        )?;
        let e1: Vec<(f64, f64)> = pick(&|r| r[1] - reference(r).x);
        let e2: Vec<(f64, f64)> = pick(&|r| r[2] - reference(r).y);
        let worst = e1.iter().chain(&e2).fold(0.0f64, |a, p| a.max(p.1.abs()));
        plot(
            &beside(&args.csv, "error"),
            "Round-trip error: forward dynamics − prescribed",
            "t, s",
            "angle error, rad",
            &[("q1", e1), ("q2", e2)],
        )?;
        println!(
            "wrote {} ({} rows); max |q − q_prescribed| = {worst:.3e} rad ({}, dt = {} s)",
            args.csv.display(),
            rows.len(),
            args.integrator.name(),
            args.dt
        );
    } else {
        let rows = torque_history(&p, args.dt, T_END)?;
        write_csv(
            &args.csv,
            "t,q1,q2,tau1,tau2",
            rows.iter().map(|r| r.as_slice()),
        )?;
        let pick = |i: usize| rows.iter().map(|r| (r[0], r[i])).collect();
        plot(
            &beside(&args.csv, "angles"),
            "Prescribed motion",
            "t, s",
            "joint angle, rad",
            &[("q1", pick(1)), ("q2", pick(2))],
        )?;
        let exact = |r: &[f64; 5]| {
            let (q, qd, qdd) = prescribed_motion(r[0]);
            p.torque(&q, &qd, &qdd)
        };
        let worst = rows.iter().fold(0.0f64, |a, r| {
            let e = exact(r);
            a.max((r[3] - e.x).abs()).max((r[4] - e.y).abs())
        });
        plot(
            &beside(&args.csv, "torques"),
            "Joint torques: RNEA and closed form",
            "t, s",
            "torque, N·m",
            &[
                ("tau1 RNEA", pick(3)),
                ("tau2 RNEA", pick(4)),
                (
                    "tau1 closed form",
                    rows.iter().map(|r| (r[0], exact(r).x)).collect(),
                ),
                (
                    "tau2 closed form",
                    rows.iter().map(|r| (r[0], exact(r).y)).collect(),
                ),
            ],
        )?;
        println!(
            "wrote {} ({} rows); max |τ_RNEA − τ_closed form| = {worst:.3e} N·m",
            args.csv.display(),
            rows.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `dir/stem_suffix.svg` for `dir/stem.csv`.
fn beside(csv: &Path, suffix: &str) -> PathBuf {
    let stem = csv
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("pendulum");
    csv.with_file_name(format!("{stem}_{suffix}.svg"))
}

/// A line chart of named curves.
fn plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[(&str, Vec<(f64, f64)>)],
) -> Result<(), IoError> {
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, points)| Series {
            name,
            points: points.as_slice(),
        })
        .collect();
    let chart = Chart {
        title,
        x_label,
        y_label,
        equal_axes: false,
    };
    line_chart(path, &chart, &series)
}

fn write_csv<'a>(
    path: &Path,
    header: &str,
    rows: impl Iterator<Item = &'a [f64]>,
) -> Result<(), IoError> {
    let columns: Vec<&str> = header.split(',').collect();
    let mut w = CsvWriter::create(path, &columns)?;
    for r in rows {
        w.row(r)?;
    }
    Ok(())
}
