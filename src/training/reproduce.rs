//! `biofish reproduce`: the seed's training, networks and cases end to end, and
//! a markdown report setting every number the seed states beside ours.
//!
//! 1. the navigation and acceleration grids into `OUT/data/` (resumable: a
//!    folder already holding the cases is reused);
//! 2. the two networks into `OUT/lua/ann/` with their training records;
//! 3. the seed's cases (the shipped `lua/missions/seed_*.lua`) with those
//!    networks (`OUT/lua/` is searched before the shipped modules), at the
//!    grids' time step and panels, into `OUT/cases/NAME/`;
//! 4. `OUT/report.md` and its figures `OUT/*.svg`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::acceleration::{AccelerationGrid, AccelerationSettings};
use super::dataset::{train_law, Law, TrainingRecord};
use super::navigation::{
    train_navigation_networks, write_navigation_networks, NavigationGrid, NavigationSettings,
};
use super::store::{generate, read_samples, write_atomic, Experiment};
use super::TrainSettings;
use crate::io::plot::{line_chart, samples_and_lines, scatter_chart, Chart, Series};
use crate::mission::{run_mission, RunOptions};
use crate::scripting::{shipped, MissionSource, ModuleRoot, Pilot};

/// The seed's cases, in report order.
pub const SEED_MISSIONS: [&str; 7] = [
    "seed_navigation_1",
    "seed_navigation_1_slow",
    "seed_navigation_2",
    "seed_navigation_3",
    "seed_acceleration_1",
    "seed_acceleration_1_swim",
    "seed_acceleration_2",
];

/// What to run.
#[derive(Clone, Debug)]
pub struct ReproduceOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Time step of the grids and the cases, s.
    pub dt: f64,
    /// Surface panels of the grids and the cases.
    pub panels: usize,
    /// Grid cases run in parallel (0: all cores).
    pub jobs: usize,
}

/// A progress message sink.
pub type Progress<'a> = &'a mut dyn FnMut(&str);

/// One column of a mission's `trajectory.csv`.
struct Run {
    name: String,
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    waypoints: Vec<[f64; 2]>,
    error: Option<String>,
}

impl Run {
    fn col(&self, name: &str) -> Vec<f64> {
        let i = self.header.iter().position(|h| h == name).unwrap_or(0);
        self.rows.iter().map(|r| r[i]).collect()
    }
    fn series(&self, x: &str, y: &str, scale: f64) -> Vec<(f64, f64)> {
        self.col(x)
            .into_iter()
            .zip(self.col(y))
            .map(|(a, b)| (a, b * scale))
            .collect()
    }
    /// The value of `y` at the sample nearest to time `t`.
    fn at(&self, y: &str, t: f64) -> f64 {
        let ts = self.col("t");
        let k = ts
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
            .map_or(0, |(k, _)| k);
        self.col(y).get(k).copied().unwrap_or(f64::NAN)
    }
    fn max_abs(&self, y: &str) -> f64 {
        self.col(y).iter().fold(0.0, |m, v| m.max(v.abs()))
    }
    fn rms(&self, y: &str) -> f64 {
        self.rms_from(y, f64::NEG_INFINITY)
    }
    /// The rms of `y` over the samples at or after `from`.
    fn rms_from(&self, y: &str, from: f64) -> f64 {
        let v: Vec<f64> = self
            .col("t")
            .iter()
            .zip(self.col(y))
            .filter(|(t, _)| **t >= from)
            .map(|(_, v)| v)
            .collect();
        (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
    }
    /// max |y|, leaving out the last [`STOP_MARGIN`] s of a run that stopped
    /// on an error (a vortex entering the body spikes the forces there).
    fn peak_before_stop(&self, y: &str) -> f64 {
        let to = match self.error {
            Some(_) => self.end() - STOP_MARGIN,
            None => f64::INFINITY,
        };
        self.col("t")
            .iter()
            .zip(self.col(y))
            .filter(|(t, _)| **t <= to)
            .fold(0.0, |m, (_, v)| m.max(v.abs()))
    }
    /// The times at which the waypoint steered to changes, with the new index.
    fn switches(&self) -> Vec<(f64, usize)> {
        let (t, w) = (self.col("t"), self.col("waypoint_index"));
        (1..t.len())
            .filter(|&k| w[k] != w[k - 1])
            .map(|k| (t[k], w[k] as usize))
            .collect()
    }
    fn end(&self) -> f64 {
        self.col("t").last().copied().unwrap_or(0.0)
    }
}

/// What a peak leaves out at the end of a run that stopped early, s.
const STOP_MARGIN: f64 = 0.5;

/// Runs everything and writes the report; returns its path.
pub fn reproduce(opts: &ReproduceOptions, progress: Progress) -> crate::Result<PathBuf> {
    let out = &opts.out;
    let nav = NavigationGrid::new(NavigationSettings {
        dt: opts.dt,
        panels: opts.panels,
        ..NavigationSettings::default()
    })?;
    let acc = AccelerationGrid::new(AccelerationSettings {
        dt: opts.dt,
        panels: opts.panels,
        ..AccelerationSettings::default()
    })?;
    let (nav_dir, acc_dir) = (out.join("data/navigation"), out.join("data/acceleration"));
    progress(&format!(
        "navigation grid: {} cases into {}",
        nav.n_cases(),
        nav_dir.display()
    ));
    generate(&nav, &nav_dir, opts.jobs, &|_, _| {})?;
    progress(&format!(
        "acceleration grid: {} cases into {}",
        acc.n_cases(),
        acc_dir.display()
    ));
    generate(&acc, &acc_dir, opts.jobs, &|_, _| {})?;
    let lua = out.join("lua");
    let nav_nets = train_navigation_networks(&nav_dir, &shipped_settings(Law::Navigation))?;
    write_navigation_networks(&lua.join("ann"), &nav_nets)?;
    let nav_rec: Vec<TrainingRecord> = nav_nets.into_iter().map(|(_, r)| r).collect();
    let acc_rec = train_into(
        Law::Acceleration,
        &acc_dir,
        &lua.join("ann/acceleration.json"),
        &shipped_settings(Law::Acceleration),
    )?;
    progress("networks trained");
    let mut runs = Vec::new();
    for name in SEED_MISSIONS {
        progress(&format!("case {name}"));
        runs.push(run_case(name, &lua, &out.join("cases").join(name), opts)?);
    }
    let report = write_report(out, opts, (&nav_dir, &acc_dir), (&nav_rec, &acc_rec), &runs)?;
    Ok(report)
}

/// The training settings of the shipped networks: 10–10 tanh units for Eq. 40
/// (one network per sampling interval, the Δȳ axes with the lower validation
/// error: [`train_navigation_networks`]), 8–8 for Eq. 42 (64 cases; the size
/// with the lowest validation error of 3–3 to 12–12, docs/training.md), seed 1,
/// five starts.
pub fn shipped_settings(law: Law) -> TrainSettings {
    TrainSettings {
        hidden: match law {
            Law::Navigation => vec![10, 10],
            Law::Acceleration => vec![8, 8],
        },
        ..TrainSettings::default()
    }
}

fn train_into(
    law: Law,
    data: &Path,
    file: &Path,
    s: &TrainSettings,
) -> crate::Result<TrainingRecord> {
    let (mlp, record) = train_law(law, data, s)?;
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| super::error::file_error(dir, e))?;
    }
    let text = serde_json::to_string_pretty(&mlp).expect("a network serialises") + "\n";
    write_atomic(file, &text)?;
    let rec = serde_json::to_string_pretty(&record).expect("a record serialises") + "\n";
    write_atomic(
        &file.with_file_name(format!("{}.training.json", law.kind())),
        &rec,
    )?;
    Ok(record)
}

/// The case whose body profile is drawn (the seed's Fig. 17a), its snapshot
/// interval and the times of the outlines: the fast start's +θmax at 0.75 s,
/// −θmax at 1.25 s, θmax/2 and the end of the maneuver at 2.25 s.
const PROFILE_CASE: &str = "seed_acceleration_1";
const PROFILE_SNAPSHOTS: f64 = 0.05;
const PROFILE_TIMES: [f64; 8] = [0.0, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25];

/// Fig. 17a: the fast start's body outlines at [`PROFILE_TIMES`] over its
/// path, `fig17a_profile.svg` (`biofish render --profile` of the case's run).
fn profile_figure(out: &Path) -> crate::Result<String> {
    let case = out.join("cases").join(PROFILE_CASE);
    let options = crate::render::RenderOptions {
        gif: false,
        profile: true,
        trajectory: false,
        html: false,
        profile_times: PROFILE_TIMES.to_vec(),
        to: Some(2.5),
        ..Default::default()
    };
    crate::render::render(&case, &options)?;
    let file = "fig17a_profile.svg";
    let from = case.join(crate::render::PROFILE_FILE);
    std::fs::rename(&from, out.join(file)).map_err(|source| crate::io::IoError::File {
        path: from.clone(),
        source,
    })?;
    Ok(file.to_string())
}

fn run_case(name: &str, lua: &Path, dir: &Path, opts: &ReproduceOptions) -> crate::Result<Run> {
    let rel = format!("missions/{name}.lua");
    let text = shipped::file(&rel)
        .ok_or_else(|| super::TrainingError::Train(format!("no shipped mission {rel}")))?;
    let source = MissionSource::Text {
        name: format!("lua/{rel}"),
        text: text.to_string(),
    };
    let roots = vec![ModuleRoot::Dir(lua.to_path_buf()), ModuleRoot::Shipped];
    let (mut mission, mut pilot) = Pilot::load_with(source, roots, Default::default())?;
    mission.config.dt = opts.dt;
    mission.config.panels = opts.panels;
    mission.config.integrator = super::GRID_INTEGRATOR;
    mission.config.amalgamation = Some(super::CASE_AMALGAMATION);
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        plots: false,
        snapshots: (name == PROFILE_CASE).then_some(PROFILE_SNAPSHOTS),
    };
    let report = run_mission(&mission, &mut pilot, &options, &mut ())?;
    let (header, rows) = read_samples(&report.csv)?;
    Ok(Run {
        name: name.to_string(),
        header,
        rows,
        waypoints: mission.waypoints().to_vec(),
        error: report
            .summary
            .simulation_error
            .or(report.summary.script_fault),
    })
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The samples of Fig. 11 at one ΔT, deg, and their least-squares line (slope, intercept).
struct Fig11Set {
    interval: f64,
    points: Vec<(f64, f64)>,
    line: (f64, f64),
}

/// Fig. 11 as the seed draws it: every sample a point (one colour and marker
/// per ΔT), with its least-squares line in the same colour.
fn fig11_figure(out: &Path, sets: &[Fig11Set]) -> crate::Result<()> {
    let names: Vec<(String, String)> = sets
        .iter()
        .map(|s| {
            let (a, b) = s.line;
            (
                format!("ΔT = {} s", s.interval),
                format!("fit {a:.2} x {b:+.1}"),
            )
        })
        .collect();
    let samples: Vec<Series> = sets
        .iter()
        .zip(&names)
        .map(|(s, (name, _))| Series {
            name,
            points: &s.points,
        })
        .collect();
    let lines: Vec<Vec<(f64, f64)>> = sets
        .iter()
        .map(|s| {
            let (a, b) = s.line;
            let (lo, hi) = s
                .points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
                    (m.0.min(p.0), m.1.max(p.0))
                });
            vec![(lo, a * lo + b), (hi, a * hi + b)]
        })
        .collect();
    let fits: Vec<Series> = lines
        .iter()
        .zip(&names)
        .map(|(p, (_, name))| Series { name, points: p })
        .collect();
    let chart = Chart {
        title: "Fig. 11: pitch change against the next tail-root deflection",
        x_label: "theta_TEroot,i+1 (deg)",
        y_label: "delta theta over dT (deg)",
        equal_axes: false,
    };
    samples_and_lines(
        &out.join("fig11_pitch_vs_tail_root.svg"),
        &chart,
        &samples,
        &fits,
    )?;
    Ok(())
}

fn chart(
    out: &Path,
    file: &str,
    title: &str,
    x: &str,
    y: &str,
    equal: bool,
    series: &[Series],
) -> crate::Result<String> {
    let c = Chart {
        title,
        x_label: x,
        y_label: y,
        equal_axes: equal,
    };
    line_chart(&out.join(file), &c, series)?;
    Ok(file.to_string())
}

/// Trajectory (with waypoints), tail root and joint-6 torque of `runs`.
fn case_figures(out: &Path, tag: &str, title: &str, runs: &[&Run]) -> crate::Result<Vec<String>> {
    let wp: Vec<(f64, f64)> = runs[0].waypoints.iter().map(|w| (w[0], w[1])).collect();
    let traj: Vec<Vec<(f64, f64)>> = runs.iter().map(|r| r.series("x", "y", 1.0)).collect();
    let mut s: Vec<Series> = vec![Series {
        name: "waypoints",
        points: &wp,
    }];
    s.extend(runs.iter().zip(&traj).map(|(r, p)| Series {
        name: &r.name,
        points: p,
    }));
    let a = chart(
        out,
        &format!("{tag}a_trajectory.svg"),
        &format!("{title}: trajectory"),
        "x (m = chords)",
        "y (m)",
        true,
        &s,
    )?;
    let mut figures = vec![a];
    let panels = [
        (
            "b_tail_root",
            "tail-root deflection",
            "tail_root_angle",
            "tail root (deg)",
            DEG,
        ),
        (
            "c_torque6",
            "joint-6 torque",
            "joint_torque[6]",
            "Q6 (N m)",
            1.0,
        ),
        ("d_speed", "speed", "speed", "V (m/s = c/s)", 1.0),
    ];
    for (suffix, what, column, y_label, scale) in panels {
        let points: Vec<Vec<(f64, f64)>> =
            runs.iter().map(|r| r.series("t", column, scale)).collect();
        let s: Vec<Series> = runs
            .iter()
            .zip(&points)
            .map(|(r, p)| Series {
                name: &r.name,
                points: p,
            })
            .collect();
        let file = format!("{tag}{suffix}.svg");
        figures.push(chart(
            out,
            &file,
            &format!("{title}: {what}"),
            "t (s)",
            y_label,
            false,
            &s,
        )?);
    }
    Ok(figures)
}

/// Least-squares line y = a x + b: (a, b, rms residual, correlation).
fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let a = sxy / sxx;
    let b = my - a * mx;
    let res = (x
        .iter()
        .zip(y)
        .map(|(u, v)| (a * u + b - v).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (a, b, res, sxy / (sxx * syy).sqrt())
}

/// Fig. 11 at a fixed history: the samples grouped by (θ_i−1, θ_i) (the
/// entries of `history`), a line of `y` against `x` fitted in each group;
/// returns the median correlation of the groups and the rms residual over all
/// their samples. Groups of fewer than three samples are left out.
fn fixed_history_fit(history: &[(f64, f64)], x: &[f64], y: &[f64]) -> (f64, f64) {
    let mut keys: Vec<(f64, f64)> = history.to_vec();
    keys.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    keys.dedup();
    let (mut rs, mut sq, mut n) = (Vec::new(), 0.0, 0usize);
    for key in keys {
        let (gx, gy): (Vec<f64>, Vec<f64>) = history
            .iter()
            .zip(x.iter().zip(y))
            .filter(|(h, _)| **h == key)
            .map(|(_, (a, b))| (*a, *b))
            .unzip();
        if gx.len() < 3 {
            continue;
        }
        let (_, _, res, r) = fit_line(&gx, &gy);
        rs.push(r);
        sq += res * res * gx.len() as f64;
        n += gx.len();
    }
    rs.sort_by(f64::total_cmp);
    let median = rs.get(rs.len() / 2).copied().unwrap_or(f64::NAN);
    (median, (sq / n.max(1) as f64).sqrt())
}

fn std_dev(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt()
}

/// Time from `t0` after which `speed` stays within `tol` (relative) of its
/// mean over the last second.
fn time_to_steady(run: &Run, t0: f64, tol: f64) -> f64 {
    let (t, v) = (run.col("t"), run.col("speed"));
    let end = run.end();
    let last: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= end - 1.0)
        .map(|(_, v)| *v)
        .collect();
    let steady = last.iter().sum::<f64>() / last.len().max(1) as f64;
    let k = (0..v.len())
        .rev()
        .find(|&k| (v[k] - steady).abs() > tol * steady)
        .map_or(0, |k| k + 1);
    t.get(k).copied().unwrap_or(end) - t0
}

fn write_report(
    out: &Path,
    opts: &ReproduceOptions,
    (nav_dir, acc_dir): (&Path, &Path),
    (nav_rec, acc_rec): (&[TrainingRecord], &TrainingRecord),
    runs: &[Run],
) -> crate::Result<PathBuf> {
    let run = |name: &str| {
        runs.iter()
            .find(|r| r.name == name)
            .expect("every seed case ran")
    };
    let mut md = String::new();
    let mut table: Vec<[String; 4]> = Vec::new();
    let mut row = |what: &str, seed: &str, ours: String, note: &str| {
        table.push([what.into(), seed.into(), ours, note.into()]);
    };

    // Order reduction (Fig. 11) from the navigation samples.
    let (h, rows) = read_samples(&nav_dir.join("samples.csv"))?;
    let col = |name: &str| {
        let i = h.iter().position(|c| c == name).unwrap_or(0);
        rows.iter().map(|r| r[i]).collect::<Vec<f64>>()
    };
    let (dxb, dyb) = (col("dx_bar_course"), col("dy_bar_course"));
    row(
        "order reduction: spread of Δx̄ against Δȳ (std, velocity axes)",
        "Δx̄ varies little against Δȳ",
        format!("{:.3} against {:.3}", std_dev(&dxb), std_dev(&dyb)),
        "all samples",
    );
    let (interval, next, dth) = (col("interval"), col("theta_root_next"), col("dtheta"));
    let (prev, cur) = (col("theta_root_prev"), col("theta_root"));
    let mut fig11: Vec<Fig11Set> = Vec::new();
    let mut fits = String::new();
    for target in [0.5, 1.0, 1.5] {
        let points: Vec<(f64, f64)> = interval
            .iter()
            .zip(next.iter().zip(&dth))
            .filter(|(i, _)| (**i - target).abs() < 1e-9)
            .map(|(_, (a, b))| (a * DEG, b * DEG))
            .collect();
        if points.len() < 2 {
            continue;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        let (a, b, res, r) = fit_line(&x, &y);
        let history: Vec<(f64, f64)> = interval
            .iter()
            .zip(prev.iter().zip(&cur))
            .filter(|(i, _)| (**i - target).abs() < 1e-9)
            .map(|(_, (p, c))| (*p, *c))
            .collect();
        let (r_fixed, res_fixed) = fixed_history_fit(&history, &x, &y);
        let _ = writeln!(
            fits,
            "| {target} | {a:.3} | {b:.3} | {res:.2} | {r:.3} | {r_fixed:.4} | {res_fixed:.2} |"
        );
        if target == 0.5 {
            row(
                "Fig. 11: Δθ against θ_TEroot,i+1 (ΔT = 0.5 s)",
                "close to linear",
                format!("slope {a:.3}, residual {res:.2}° rms, r = {r:.3}; at a fixed (θ_TEroot,i−1, θ_TEroot,i): residual {res_fixed:.2}° rms, median r = {r_fixed:.4}"),
                "pitch change over the predicted interval (differences.md)",
            );
        }
        fig11.push(Fig11Set {
            interval: target,
            points,
            line: (a, b),
        });
    }
    fig11_figure(out, &fig11)?;

    // Fig. 13 from the acceleration samples.
    let (h, rows) = read_samples(&acc_dir.join("samples.csv"))?;
    let col = |name: &str| {
        let i = h.iter().position(|c| c == name).unwrap_or(0);
        rows.iter().map(|r| r[i]).collect::<Vec<f64>>()
    };
    let (tm, v0, dv) = (col("theta_max"), col("speed"), col("delta_v"));
    let mut levels = tm.clone();
    levels.dedup();
    let fig13: Vec<(String, Vec<(f64, f64)>)> = levels
        .iter()
        .map(|l| {
            let pts = tm
                .iter()
                .zip(v0.iter().zip(&dv))
                .filter(|(a, _)| *a == l)
                .map(|(_, (v, d))| (*v, *d))
                .collect();
            (format!("θmax = {:.0}°", l * DEG), pts)
        })
        .collect();
    let s: Vec<Series> = fig13
        .iter()
        .map(|(n, p)| Series { name: n, points: p })
        .collect();
    // Points, as the seed's: one marker per simulated case, one shape and
    // colour per θmax.
    scatter_chart(
        &out.join("fig13_delta_v.svg"),
        &Chart {
            title: "Fig. 13: speed change of the C-start against the starting speed",
            x_label: "V (c/s)",
            y_label: "delta V (c/s)",
            equal_axes: false,
        },
        &s,
    )?;
    let falls = fig13
        .iter()
        .all(|(_, p)| p.windows(2).all(|w| w[1].1 <= w[0].1 + 1e-9));
    row(
        "Fig. 13: ΔV against V for a fixed θmax",
        "ΔV decreases with V",
        format!("decreases for every θmax: {falls}"),
        "",
    );

    // Training errors.
    for rec in nav_rec {
        let (nr, net) = (&rec.report, rec.navigation);
        row(
            &format!(
                "navigation network error, ΔT = {} s",
                net.map_or(f64::NAN, |n| n.interval)
            ),
            "< 3° (training data)",
            format!("rms {:.2}° / max {:.1}° (train), rms {:.2}° / max {:.1}° (validation), rms {:.2}° / max {:.1}° (test)", nr.train.rms * DEG, nr.train.max_abs * DEG, nr.validation.rms * DEG, nr.validation.max_abs * DEG, nr.test.rms * DEG, nr.test.max_abs * DEG),
            &format!(
                "Eq. 40 inputs, one network per ΔT, Δȳ in {} axes",
                net.map_or("velocity", |n| n.axes.name())
            ),
        );
    }
    let ar = &acc_rec.report;
    let range = 80.0 - 20.0;
    row("acceleration network error", "< 0.1 %", format!("rms {:.4}° = {:.3} % of the θmax range (train), {:.3} % (validation), {:.3} % (test); max {:.3} % (test)", ar.train.rms * DEG, 100.0 * ar.train.rms * DEG / range, 100.0 * ar.validation.rms * DEG / range, 100.0 * ar.test.rms * DEG / range, 100.0 * ar.test.max_abs * DEG / range), "% of 60°");

    // Navigation case 1.
    let (fast, slow) = (run("seed_navigation_1"), run("seed_navigation_1_slow"));
    row(
        "case 1: cross-track, ΔT = 0.5 s",
        "path closely followed",
        format!(
            "rms {:.2} m, max {:.2} m",
            fast.rms("cross_track_error"),
            fast.max_abs("cross_track_error")
        ),
        "",
    );
    row(
        "case 1: cross-track, ΔT = 1.5 s",
        "large oscillations",
        format!(
            "rms {:.2} m, max {:.2} m",
            slow.rms("cross_track_error"),
            slow.max_abs("cross_track_error")
        ),
        "",
    );
    row(
        "case 1: peak tail root, ΔT = 0.5 s / 1.5 s",
        "inside ±60° at 0.5 s; limits reached at 1.5 s",
        format!(
            "{:.1}° / {:.1}°",
            fast.max_abs("tail_root_angle") * DEG,
            slow.max_abs("tail_root_angle") * DEG
        ),
        "",
    );
    let (peak_slow, peak_fast) = (
        slow.peak_before_stop("joint_torque[6]"),
        fast.peak_before_stop("joint_torque[6]"),
    );
    row(
        "case 1: peak joint-6 torque, slow / fast",
        "≈ 1.25",
        format!(
            "{:.2} ({peak_slow:.2} / {peak_fast:.2} N·m)",
            peak_slow / peak_fast
        ),
        "the same network at both rates; a run that stopped early without its last 0.5 s",
    );
    row(
        "case 1: energy, slow / fast",
        "less at 0.5 s",
        format!(
            "{:.1} J / {:.1} J",
            slow.col("energy").last().copied().unwrap_or(0.0),
            fast.col("energy").last().copied().unwrap_or(0.0)
        ),
        "",
    );

    // Navigation case 2.
    let c2 = run("seed_navigation_2");
    let speeds: Vec<String> = c2
        .switches()
        .iter()
        .map(|(t, _)| format!("{:.2}", c2.at("speed", *t)))
        .collect();
    row(
        "case 2: speed at each waypoint switch",
        "rises with each turn",
        format!("{} c/s (start 1.14)", speeds.join(", ")),
        "",
    );
    // The law's look-ahead at its last sample before a waypoint switch.
    let look = |t: f64| {
        let (horizon, sample) = (2.0, 0.5);
        horizon * c2.at("speed", (t / sample).floor() * sample) * sample
    };
    let turns = c2.switches();
    row(
        "case 2: look-ahead at the third turn / the last",
        "about 2.45 chords as the third turn is reached",
        format!(
            "{} / {} chords",
            turns
                .get(2)
                .map_or("not reached".into(), |s| format!("{:.2}", look(s.0))),
            turns
                .last()
                .map_or("not reached".into(), |s| format!("{:.2}", look(s.0)))
        ),
        "horizon·V·ΔT, horizon 2, V at the law's sample",
    );
    row(
        "case 2: reached the last waypoint",
        "yes, no overshoot",
        format!(
            "{}",
            c2.col("finished").last().copied().unwrap_or(0.0) > 0.5
        ),
        "",
    );

    // Navigation case 3.
    let c3 = run("seed_navigation_3");
    row(
        "case 3: peak tail root",
        "reaches the 60° limit",
        format!("{:.1}°", c3.max_abs("tail_root_angle") * DEG),
        "",
    );
    row(
        "case 3: absolute cross-track at the end; rms over the last 5 s",
        "on y/c = 0",
        format!(
            "{:.2} m; {:.2} m",
            c3.col("cross_track_error")
                .last()
                .copied()
                .unwrap_or(f64::NAN)
                .abs(),
            c3.rms_from("cross_track_error", c3.end() - 5.0)
        ),
        c3.error.as_deref().unwrap_or(""),
    );

    // Acceleration case 1.
    let (cs, sw) = (run("seed_acceleration_1"), run("seed_acceleration_1_swim"));
    let v225 = cs.at("speed", 2.25);
    row(
        "acceleration case 1: speed at 2.25 s",
        "3.76 c/s",
        format!("{v225:.2} c/s"),
        "θmax = 80°, from 0.11 c/s",
    );
    row(
        "acceleration case 1: mean acceleration",
        "1.83 c/s²",
        format!("{:.2} c/s²", (v225 - 0.11) / 2.0),
        "over ΔTa = 2 s",
    );
    let (tf, ts) = (
        time_to_steady(cs, 0.25, 0.05),
        time_to_steady(sw, 0.25, 0.05),
    );
    row(
        "acceleration case 1: time to steady speed, fast / swimming",
        "≈ 1/8",
        format!("{:.2} s / {:.2} s = {:.2}", tf, ts, tf / ts),
        "within 5 % of the last second's mean",
    );

    // Acceleration case 2.
    let a2 = run("seed_acceleration_2");
    let corner = a2.switches().iter().find(|(_, w)| *w == 3).map(|s| s.0);
    row(
        "acceleration case 2: speed at the upper-left corner",
        "2.12 c/s",
        corner.map_or("not reached".into(), |t| {
            format!("{:.2} c/s (t = {t:.1} s)", a2.at("speed", t))
        }),
        a2.error.as_deref().unwrap_or(""),
    );
    row(
        "acceleration case 2: reached the last waypoint",
        "returns to the path",
        format!(
            "{}",
            a2.col("finished").last().copied().unwrap_or(0.0) > 0.5
        ),
        "",
    );

    // Figures of the cases.
    let f14 = case_figures(out, "fig14", "Navigation case 1", &[fast, slow])?;
    let f15 = case_figures(out, "fig15", "Navigation case 2", &[c2])?;
    let f16 = case_figures(out, "fig16", "Navigation case 3", &[c3])?;
    let mut f17 = vec![profile_figure(out)?];
    f17.extend(case_figures(
        out,
        "fig17",
        "Acceleration case 1",
        &[cs, sw],
    )?);
    let f18 = case_figures(out, "fig18", "Acceleration case 2", &[a2])?;

    let _ = writeln!(
        md,
        "# Reproduction of Galls & Rediniotis 2007: navigation and acceleration\n"
    );
    let _ = writeln!(md, "Written by `biofish reproduce --out {} --dt {} --panels {}`. The seed used Δt = 0.0025 s and 40 panels; docs/training.md says what each choice costs and how it was checked. The grids keep every shed vortex; the seed's cases run with the library's default far-wake amalgamation (docs/training.md: under a millimetre and 1e-4 m/s on two cases).\n", out.display(), opts.dt, opts.panels);
    let _ = writeln!(md, "## The seed's numbers beside ours\n");
    let _ = writeln!(
        md,
        "| quantity | seed | biofish | note |\n|---|---|---|---|"
    );
    for [a, b, c, d] in &table {
        let _ = writeln!(md, "| {a} | {b} | {c} | {d} |");
    }
    let _ = writeln!(md, "\n## Order reduction\n\nFig. 11: the pitch change over the predicted interval against θ_TEroot,i+1, with least-squares lines:\n\n| ΔT (s) | slope (deg/deg) | intercept (deg) | residual rms (deg) | r | at a fixed (θ_TEroot,i−1, θ_TEroot,i): median r | and the residual rms (deg) |\n|---|---|---|---|---|---|---|\n{fits}\nThe pooled scatter mixes every history (θ_TEroot,i−1, θ_TEroot,i); at one history Δθ is linear in θ_TEroot,i+1, which is what lets Eq. 40 drop Δθ (docs/reproduction/differences.md).\n");
    let _ = writeln!(
        md,
        "![Fig. 11](fig11_pitch_vs_tail_root.svg)\n\n![Fig. 13](fig13_delta_v.svg)\n"
    );
    let _ = writeln!(md, "## Training\n\n| network | samples train / validation / test | epochs | stop |\n|---|---|---|---|");
    let mut networks: Vec<(String, &super::TrainReport)> = nav_rec
        .iter()
        .map(|rec| {
            let dt = rec.navigation.map_or(f64::NAN, |n| n.interval);
            (format!("navigation (Eq. 40), ΔT = {dt} s"), &rec.report)
        })
        .collect();
    networks.push(("acceleration (Eq. 42)".into(), ar));
    for (name, r) in networks {
        let _ = writeln!(
            md,
            "| {name} | {} / {} / {} | {} | {} |",
            r.train.samples, r.validation.samples, r.test.samples, r.epochs, r.stop
        );
    }
    for (title, figs) in [
        ("Navigation case 1 (Fig. 14)", f14),
        ("Navigation case 2 (Fig. 15)", f15),
        ("Navigation case 3 (Fig. 16)", f16),
        ("Acceleration case 1 (Fig. 17)", f17),
        ("Acceleration case 2 (Fig. 18)", f18),
    ] {
        let _ = writeln!(md, "\n## {title}\n");
        for f in figs {
            let _ = writeln!(md, "![{f}]({f})");
        }
    }
    let _ = writeln!(
        md,
        "\n## The fast start: why ours is slower\n\nSee [fast_start.md](fast_start.md), the sensitivity study."
    );
    let errors: Vec<String> = runs
        .iter()
        .filter_map(|r| r.error.as_ref().map(|e| format!("- `{}`: {e}", r.name)))
        .collect();
    if !errors.is_empty() {
        let _ = writeln!(md, "\n## Runs that stopped early\n\n{}", errors.join("\n"));
    }
    let path = out.join("report.md");
    write_atomic(&path, &md)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::plot::colours;

    /// At a fixed history the fit is exact when Δθ is linear in θ_i+1 with an
    /// offset set by the history, while the pooled line is not.
    #[test]
    fn fig11_at_a_fixed_history_removes_the_offset_of_each_history() {
        let levels = [-40.0, 0.0, 40.0];
        let (mut history, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new());
        for p in levels {
            for c in levels {
                for n in levels {
                    history.push((p, c));
                    x.push(n);
                    y.push(-1.1 * n + 0.5 * c + 0.1 * p);
                }
            }
        }
        let (_, _, pooled, _) = fit_line(&x, &y);
        let (r, res) = fixed_history_fit(&history, &x, &y);
        assert!(pooled > 10.0, "pooled residual {pooled}");
        assert!(
            res < 1e-9 && (r + 1.0).abs() < 1e-12,
            "r {r}, residual {res}"
        );
        // One history off its line by ±1 on two of its three points.
        y[1] += 1.0;
        y[2] -= 1.0;
        let (_, res) = fixed_history_fit(&history, &x, &y);
        assert!(res > 0.1 && res < 1.0, "residual {res}");
    }

    /// A run that stopped early loses its last STOP_MARGIN s from the peak;
    /// a finished one keeps every sample.
    #[test]
    fn the_peak_of_a_stopped_run_leaves_out_its_last_half_second() {
        let rows: Vec<Vec<f64>> = (0..=40)
            .map(|k| {
                let t = k as f64 * 0.05;
                vec![t, if t > 1.8 { -50.0 } else { t }]
            })
            .collect();
        let mut run = Run {
            name: "r".into(),
            header: vec!["t".into(), "joint_torque[6]".into()],
            rows,
            waypoints: vec![],
            error: None,
        };
        assert_eq!(run.peak_before_stop("joint_torque[6]"), 50.0);
        run.error = Some("a vortex entered the body".into());
        let peak = run.peak_before_stop("joint_torque[6]");
        assert!((peak - 1.5).abs() < 1e-9, "{peak}");
        assert!((run.rms_from("joint_torque[6]", 1.85) - 50.0).abs() < 1e-9);
    }

    /// Fig. 11 draws one marker per sample (circles for the first ΔT, triangles
    /// for the second) and one line per ΔT, each fit in its samples' colour.
    #[test]
    fn fig11_is_a_scatter_with_its_fit_lines() {
        let dir = std::env::temp_dir().join(format!("biofish-fig11-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let set = |interval: f64, n: usize| {
            let points: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    (
                        k as f64 * 20.0 - 60.0,
                        0.5 * (k as f64 * 20.0 - 60.0) + k as f64,
                    )
                })
                .collect();
            let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
            let (a, b, _, _) = fit_line(&x, &y);
            Fig11Set {
                interval,
                points,
                line: (a, b),
            }
        };
        fig11_figure(&dir, &[set(0.5, 7), set(1.5, 5)]).unwrap();
        let svg = std::fs::read_to_string(dir.join("fig11_pitch_vs_tail_root.svg")).unwrap();
        // Seven circles and five triangles, and a legend marker of each.
        assert_eq!(svg.matches("<circle").count(), 8, "{svg}");
        assert_eq!(svg.matches("<polygon").count(), 6, "{svg}");
        // Two fit lines in the first two colours of the cycle.
        for c in &colours::CYCLE[..2] {
            let stroke = format!("stroke=\"{}\"", c.hex());
            assert!(svg.to_lowercase().contains(&stroke), "{stroke}");
        }
        assert!(
            svg.contains("ΔT = 0.5 s") && svg.contains("fit 0.55 x"),
            "{svg}"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
