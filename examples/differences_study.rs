//! Where our reproduction of the seed differs by more than 20 %, and why
//! (docs/reproduction/differences.md). Each section varies one thing:
//!
//! ```sh
//! cargo run --release --example differences_study -- SECTION [OUT]
//! ```
//!
//! SECTION is one of
//! - `case1`: navigation case 1, the network (one per ΔT, or the fast case's
//!   for both sampling rates) and the ramp of each command, against the peak
//!   tail root, the joint-6 torque and the energy;
//! - `case3`: navigation case 3, the look-ahead horizon, the run's length, and
//!   its return leg alone from a lateral offset at two speeds;
//! - `case2`: navigation case 2, the look-ahead at each turn for horizons 1.5–3;
//! - `speed`: the map of Eq. 40 at other starting speeds than the grid's 1.14
//!   c/s (grid cases θ_i−1 = θ_i = 0), and what the shipped ΔT = 0.5 s network
//!   answers for the Δȳ each speed gives;
//! - `fig11 DIR`: the linearity of Fig. 11 in DIR/samples.csv (default
//!   docs/reproduction/data/navigation), pooled and at a fixed history;
//! - `steady`: the fast start's and the swimming start's time to steady speed
//!   under several definitions of "steady", and the swimming start's length,
//!   amplitude and frequency.
//!
//! Missions are the shipped `lua/missions/seed_*.lua` with one edit each (the
//! study panics if an edit does not find its text, so it follows the shipped
//! missions); runs write to OUT/NAME/ (default `target/differences_study`), at
//! the missions' own Δt = 2.5 ms and 40 panels, one thread.

use std::path::{Path, PathBuf};

use biofish::control::Mlp;
use biofish::mission::{run_mission, RunOptions};
use biofish::scripting::{shipped, MissionSource, ModuleRoot, Pilot};
use biofish::training::{read_samples, Experiment, NavigationGrid, NavigationSettings};

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// One mission run: its trajectory.csv and how it ended.
struct Run {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    stopped: Option<String>,
}

impl Run {
    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
    fn t(&self) -> Vec<f64> {
        self.col("t")
    }
    fn end(&self) -> f64 {
        self.t().last().copied().unwrap_or(0.0)
    }
    /// The values of `y` at the samples with t in [from, to].
    fn values_in(&self, y: &str, from: f64, to: f64) -> Vec<f64> {
        let t = self.t();
        let v = self.col(y);
        (0..t.len())
            .filter(|&k| (from..=to).contains(&t[k]))
            .map(|k| v[k])
            .collect()
    }
    /// max |y| over samples with t in [from, to].
    fn max_abs_in(&self, y: &str, from: f64, to: f64) -> f64 {
        self.values_in(y, from, to)
            .iter()
            .fold(0.0, |m, v| m.max(v.abs()))
    }
    fn rms_in(&self, y: &str, from: f64, to: f64) -> f64 {
        let v = self.values_in(y, from, to);
        (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
    }
    fn at(&self, y: &str, when: f64) -> f64 {
        let t = self.t();
        let k = (0..t.len())
            .min_by(|&a, &b| (t[a] - when).abs().total_cmp(&(t[b] - when).abs()))
            .unwrap_or(0);
        self.col(y)[k]
    }
    /// The peak |joint-6 torque|, leaving out the last 0.5 s of a run that
    /// stopped on a vortex entering the body (the torque spikes there).
    fn peak_torque(&self) -> f64 {
        let to = if self.stopped.is_some() {
            self.end() - 0.5
        } else {
            f64::INFINITY
        };
        self.max_abs_in("joint_torque[6]", 0.0, to)
    }
    /// ∫|τ6| dt, N·m·s.
    fn torque_integral(&self) -> f64 {
        let t = self.t();
        let dt = t.get(1).copied().unwrap_or(0.0) - t[0];
        self.col("joint_torque[6]")
            .iter()
            .map(|x| x.abs())
            .sum::<f64>()
            * dt
    }
    fn energy(&self) -> f64 {
        self.col("energy").last().copied().unwrap_or(f64::NAN)
    }
    fn ended(&self) -> String {
        match &self.stopped {
            Some(_) => format!("stopped at {:.2} s (vortex in the body)", self.end()),
            None => format!("{:.0} s", self.end()),
        }
    }
}

/// The shipped mission `name` with each (from, to) replaced once.
fn edited(name: &str, edits: &[(&str, &str)]) -> String {
    let rel = format!("missions/{name}.lua");
    let mut text = shipped::file(&rel)
        .unwrap_or_else(|| panic!("no shipped {rel}"))
        .to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{rel} has no `{from}`");
        text = text.replacen(from, to, 1);
    }
    text
}

fn run(out: &Path, tag: &str, text: String) -> Run {
    let dir = out.join(tag);
    std::fs::create_dir_all(&dir).expect("an output folder");
    let source = MissionSource::Text {
        name: format!("{tag}.lua"),
        text,
    };
    let (mission, mut pilot) =
        Pilot::load_with(source, vec![ModuleRoot::Shipped], Default::default())
            .unwrap_or_else(|e| panic!("{tag}: {e}"));
    let options = RunOptions {
        out_dir: dir,
        plots: false,
        snapshots: None,
    };
    let report = run_mission(&mission, &mut pilot, &options, &mut ())
        .unwrap_or_else(|e| panic!("{tag}: {e}"));
    let (header, rows) = read_samples(&report.csv).expect("the run's trajectory.csv");
    Run {
        header,
        rows,
        stopped: report
            .summary
            .simulation_error
            .or(report.summary.script_fault),
    }
}

const LAW: &str = r#"require("guidance.ann_navigation").new({ horizon = 2.0 })"#;

/// The shipped mission `name` with its `guidance = ...` entry (up to the
/// line that closes it) replaced by `guidance`, and each of `edits` applied.
fn with_guidance(name: &str, guidance: &str, edits: &[(&str, &str)]) -> String {
    let text = edited(name, edits);
    let start = text.find("  guidance = ").expect("a guidance entry");
    let rest = &text[start..];
    let end = rest.find("\n}").expect("the mission table's end");
    format!("{}  guidance = {guidance},{}", &text[..start], &rest[end..])
}

/// The law with `opts` added to the shipped `horizon = 2.0`.
fn law(opts: &str) -> String {
    format!(r#"require("guidance.ann_navigation").new({{ horizon = 2.0{opts} }})"#)
}

/// The law with every command ramped over the sample time instead of ΔT4.
fn law_ramped_over_sample(opts: &str) -> String {
    format!(
        r#"(function()
    local nav = {}
    return {{ update = function(_, state)
      local c = nav:update(state)
      c.ramp_time = state.sample_time
      return c
    end }}
  end)()"#,
        law(opts)
    )
}

fn case1(out: &Path) {
    println!("## Navigation case 1: network and ramp against tail root, torque, energy\n");
    println!("| sampling ΔT | network | command ramp | ended | peak tail root | peak \\|τ6\\| (N·m) | ∫\\|τ6\\|dt (N·m·s) | energy (J) | cross-track rms / max (m) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let net = |dt: &str| format!(r#", network = "ann/navigation_dt{dt}.json""#);
    let rows: Vec<(&str, &str, &str, String)> = vec![
        (
            "0.5 s",
            "seed_navigation_1",
            "0.5 s (shipped)",
            law(&net("0.5")),
        ),
        (
            "1.5 s",
            "seed_navigation_1_slow",
            "1.5 s (its own ΔT's)",
            law(&net("1.5")),
        ),
        (
            "1.5 s",
            "seed_navigation_1_slow",
            "0.5 s (shipped)",
            law(&net("0.5")),
        ),
        ("0.5 s", "seed_navigation_1", "0.75 s", law(&net("0.75"))),
        (
            "1.5 s",
            "seed_navigation_1_slow",
            "0.75 s",
            law(&net("0.75")),
        ),
        ("0.5 s", "seed_navigation_1", "1 s", law(&net("1"))),
        ("1.5 s", "seed_navigation_1_slow", "1 s", law(&net("1"))),
        ("0.5 s", "seed_navigation_1", "1.5 s", law(&net("1.5"))),
    ];
    let mut peaks = Vec::new();
    for (k, (dt, mission, network, guidance)) in rows.iter().enumerate() {
        let r = run(
            out,
            &format!("case1_{k}"),
            with_guidance(mission, guidance, &[]),
        );
        print_case1_row(dt, network, "ΔT4 = 0.5 s", &r);
        peaks.push((*dt, *network, r.peak_torque()));
    }
    for (k, (network, opts)) in [
        ("1.5 s (its own ΔT's)", net("1.5")),
        ("0.5 s (shipped)", net("0.5")),
    ]
    .iter()
    .enumerate()
    {
        let r = run(
            out,
            &format!("case1_ramp{k}"),
            with_guidance("seed_navigation_1_slow", &law_ramped_over_sample(opts), &[]),
        );
        print_case1_row("1.5 s", network, "the sample time, 1.5 s", &r);
    }
    println!("\nPeak |τ6| ratio slow / fast (the seed: ≈ 1.25):");
    let get = |dt: &str, n: &str| {
        peaks
            .iter()
            .find(|p| p.0 == dt && p.1.starts_with(n))
            .map(|p| p.2)
    };
    let pairs = [
        (
            "each ΔT its own network",
            ("1.5 s", "1.5"),
            ("0.5 s", "0.5"),
        ),
        (
            "the 0.5 s network for both (shipped)",
            ("1.5 s", "0.5"),
            ("0.5 s", "0.5"),
        ),
        (
            "the 0.75 s network for both",
            ("1.5 s", "0.75"),
            ("0.5 s", "0.75"),
        ),
        ("the 1 s network for both", ("1.5 s", "1 "), ("0.5 s", "1 ")),
        (
            "the 1.5 s network for both",
            ("1.5 s", "1.5"),
            ("0.5 s", "1.5"),
        ),
    ];
    for (what, s, f) in pairs {
        if let (Some(a), Some(b)) = (get(s.0, s.1), get(f.0, f.1)) {
            println!("- {what}: {:.2} ({a:.2} / {b:.2} N·m)", a / b);
        }
    }
}

fn print_case1_row(dt: &str, network: &str, ramp: &str, r: &Run) {
    println!(
        "| {dt} | {network} | {ramp} | {} | {:.1}° | {:.2} | {:.2} | {:.1} | {:.2} / {:.2} |",
        r.ended(),
        r.max_abs_in("tail_root_angle", 0.0, f64::INFINITY) * DEG,
        r.peak_torque(),
        r.torque_integral(),
        r.energy(),
        r.rms_in("cross_track_error", 0.0, f64::INFINITY),
        r.max_abs_in("cross_track_error", 0.0, f64::INFINITY),
    );
}

/// Case 3's return leg alone: from `offset` m left of y = 0 at x = −3.27,
/// heading +x at `speed` c/s, the shipped law, 12 s.
fn return_leg(offset: f64, speed: f64) -> String {
    edited(
        "seed_navigation_3",
        &[
            ("duration = 15.0", "duration = 12.0"),
            (
                "initial_speed = 1.14",
                &format!("initial_speed = {speed}, initial_x = -3.27, initial_y = {offset}"),
            ),
            ("initial_heading = math.pi", "initial_heading = 0.0"),
            (
                "{ { 0, 0 }, { -3.27, 0 }, { 8, 0 } }",
                "{ { -3.27, 0 }, { 12, 0 } }",
            ),
        ],
    )
}

fn case3(out: &Path) {
    println!("## Navigation case 3: the U-turn and the return onto y/c = 0\n");
    println!("| run | ended | \\|cross-track\\| at the end (m) | last 5 s: rms / max \\|cross-track\\| (m) | guidance samples at ±60° after t = 9 s | speed at the end (c/s) | max y (m) |");
    println!("|---|---|---|---|---|---|---|");
    let mut rows: Vec<(String, String)> = vec![
        ("shipped (15 s)".into(), edited("seed_navigation_3", &[])),
        (
            "shipped, 25 s".into(),
            edited(
                "seed_navigation_3",
                &[("duration = 15.0", "duration = 25.0")],
            ),
        ),
        (
            "horizon 1".into(),
            edited(
                "seed_navigation_3",
                &[(LAW, &LAW.replace("horizon = 2.0", "horizon = 1.0"))],
            ),
        ),
        (
            "horizon 3".into(),
            edited(
                "seed_navigation_3",
                &[(LAW, &LAW.replace("horizon = 2.0", "horizon = 3.0"))],
            ),
        ),
    ];
    for (offset, speed) in [
        (0.5, 1.14),
        (1.0, 1.14),
        (1.6, 1.14),
        (2.3, 1.14),
        (0.0, 2.0),
        (1.0, 2.0),
    ] {
        rows.push((
            format!("return leg alone: {offset} m off the line, {speed} c/s"),
            return_leg(offset, speed),
        ));
    }
    for (k, (what, text)) in rows.into_iter().enumerate() {
        let r = run(out, &format!("case3_{k}"), text);
        let end = r.end();
        let (t, root) = (r.t(), r.col("tail_root_angle"));
        // Commands reach their target 0.5 s after each sample; count the
        // samples after the first 9 s at which the tail root sits at a limit.
        let at_limit = (0..t.len())
            .filter(|&i| t[i] > 9.0 && ((t[i] / 0.5).round() - t[i] / 0.5).abs() < 1e-6)
            .filter(|&i| root[i].abs() > 59.9 / DEG)
            .count();
        println!(
            "| {what} | {} | {:.2} | {:.2} / {:.2} | {at_limit} | {:.2} | {:.2} |",
            r.ended(),
            r.col("cross_track_error")
                .last()
                .copied()
                .unwrap_or(f64::NAN)
                .abs(),
            r.rms_in("cross_track_error", end - 5.0, end),
            r.max_abs_in("cross_track_error", end - 5.0, end),
            r.col("speed").last().copied().unwrap_or(f64::NAN),
            r.max_abs_in("y", 0.0, end),
        );
    }
}

/// The corners of case 2's path.
const CASE2_PATH: [[f64; 2]; 6] = [
    [0., 0.],
    [5., 0.],
    [5., 4.],
    [10., 4.],
    [10., 8.],
    [15., 8.],
];

fn case2(out: &Path) {
    println!("## Navigation case 2: the look-ahead at each turn\n");
    println!("Look-ahead d = horizon·V·ΔT at the last guidance sample before each waypoint switch (ΔT = 0.5 s); the distance to the corner then.\n");
    println!("| horizon | ended | reached the last waypoint | turn 1: V (c/s), d (c) | turn 2 | turn 3 | turn 4 | last 5 s: rms cross-track (m) |");
    println!("|---|---|---|---|---|---|---|---|");
    for (k, h) in [1.5, 2.0, 2.5, 3.0].iter().enumerate() {
        let law_h = LAW.replace("horizon = 2.0", &format!("horizon = {h:.1}"));
        let r = run(
            out,
            &format!("case2_{k}"),
            edited("seed_navigation_2", &[(LAW, &law_h)]),
        );
        let (t, w) = (r.t(), r.col("waypoint_index"));
        let mut turns = Vec::new();
        for i in 1..t.len() {
            if w[i] != w[i - 1] && w[i] >= 2.0 {
                let sample = (t[i] / 0.5).floor() * 0.5;
                let v = r.at("speed", sample);
                let c = CASE2_PATH[w[i] as usize - 1];
                let dist = (r.at("x", sample) - c[0]).hypot(r.at("y", sample) - c[1]);
                turns.push(format!(
                    "{v:.2}, {:.2} (corner {dist:.2} away)",
                    h * v * 0.5
                ));
            }
        }
        turns.resize(4, "—".into());
        let end = r.end();
        println!(
            "| {h} | {} | {} | {} | {:.2} |",
            r.ended(),
            r.col("finished").last().copied().unwrap_or(0.0) > 0.5,
            turns.join(" | "),
            r.rms_in("cross_track_error", end - 5.0, end),
        );
    }
}

fn speed() {
    println!("## Eq. 40's map at other speeds (grid cases θ_i−1 = θ_i = 0, ΔT = 0.5 s)\n");
    let text = shipped::file("ann/navigation_dt0.5.json").expect("the shipped network");
    let net = Mlp::from_json(text).expect("a valid network");
    println!("| V0 (c/s) | θ_i+1 | Δȳ (velocity axes) | Δθ over ΔT | the 0.5 s network's θ_i+1 for that Δȳ |");
    println!("|---|---|---|---|---|");
    for v0 in [0.8, 1.14, 1.6, 2.0] {
        let grid = NavigationGrid::new(NavigationSettings {
            initial_speed: v0,
            angles_deg: vec![0.0, 20.0, 40.0, 60.0],
            sample_intervals: vec![0.5],
            ..NavigationSettings::default()
        })
        .expect("valid settings");
        for case in 1..4 {
            let rec = grid.run_case(case);
            let Some(s) = rec.samples.first() else {
                println!("| {v0} | case {case}: no sample ({:?}) |", rec.error);
                continue;
            };
            let k_root = 0.0;
            let answer = net
                .eval(&[s.theta_root, k_root, s.dy_bar])
                .map_or(f64::NAN, |o| o[0]);
            println!(
                "| {v0} | {:.0}° | {:.3} | {:.1}° | {:.1}° |",
                s.theta_root_next * DEG,
                s.dy_bar_course,
                s.dtheta * DEG,
                answer * DEG
            );
        }
    }
}

/// Least squares y ≈ X·b (X with a column of ones added); (b, rms residual).
fn least_squares(x: &[Vec<f64>], y: &[f64]) -> (Vec<f64>, f64) {
    let n = x.first().map_or(0, |r| r.len()) + 1;
    let row = |i: usize| {
        let mut r = x[i].clone();
        r.push(1.0);
        r
    };
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut b = nalgebra::DVector::<f64>::zeros(n);
    for i in 0..y.len() {
        let r = row(i);
        for p in 0..n {
            b[p] += r[p] * y[i];
            for q in 0..n {
                a[(p, q)] += r[p] * r[q];
            }
        }
    }
    let c = a.lu().solve(&b).expect("a regular fit");
    let res = (0..y.len())
        .map(|i| {
            let r = row(i);
            (r.iter().zip(c.iter()).map(|(u, v)| u * v).sum::<f64>() - y[i]).powi(2)
        })
        .sum::<f64>()
        / y.len() as f64;
    (c.iter().copied().collect(), res.sqrt())
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

fn fig11(dir: &Path) {
    println!(
        "## Fig. 11: how linear Δθ is in θ_TEroot,i+1 ({})\n",
        dir.display()
    );
    let (h, rows) = read_samples(&dir.join("samples.csv")).expect("the grid's samples.csv");
    let col = |name: &str| h.iter().position(|c| c == name).expect("a column");
    let (ci, cp, cr, cn, cd, cdp) = (
        col("interval"),
        col("theta_root_prev"),
        col("theta_root"),
        col("theta_root_next"),
        col("dtheta"),
        col("dtheta_prev"),
    );
    println!("| ΔT (s) | std Δθ | pooled: slope, residual rms, r | + θ_i: residual | + θ_i, θ_i−1: residual | at a fixed (θ_i−1, θ_i): median r, residual rms (max) | Eq. 37 as written, θ_i − θ_i−1 against θ_TEroot,i: r, residual |");
    println!("|---|---|---|---|---|---|---|");
    for target in [0.5, 1.0, 1.5] {
        let s: Vec<&Vec<f64>> = rows
            .iter()
            .filter(|r| (r[ci] - target).abs() < 1e-9)
            .collect();
        let g = |c: usize| s.iter().map(|r| r[c] * DEG).collect::<Vec<f64>>();
        let (prev, cur, next, d, dp) = (g(cp), g(cr), g(cn), g(cd), g(cdp));
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let std = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64).sqrt();
        let one: Vec<Vec<f64>> = next.iter().map(|x| vec![*x]).collect();
        let (c1, r1) = least_squares(&one, &d);
        let two: Vec<Vec<f64>> = next.iter().zip(&cur).map(|(a, b)| vec![*a, *b]).collect();
        let (_, r2) = least_squares(&two, &d);
        let three: Vec<Vec<f64>> = (0..d.len())
            .map(|i| vec![next[i], cur[i], prev[i]])
            .collect();
        let (_, r3) = least_squares(&three, &d);
        // Groups of one history.
        let mut keys: Vec<(i64, i64)> = (0..d.len())
            .map(|i| (prev[i].round() as i64, cur[i].round() as i64))
            .collect();
        keys.sort();
        keys.dedup();
        let (mut rs, mut res) = (Vec::new(), Vec::new());
        for key in &keys {
            let idx: Vec<usize> = (0..d.len())
                .filter(|&i| (prev[i].round() as i64, cur[i].round() as i64) == *key)
                .collect();
            let x: Vec<f64> = idx.iter().map(|&i| next[i]).collect();
            let y: Vec<f64> = idx.iter().map(|&i| d[i]).collect();
            let xs: Vec<Vec<f64>> = x.iter().map(|v| vec![*v]).collect();
            rs.push(correlation(&x, &y));
            res.push(least_squares(&xs, &y).1);
        }
        rs.sort_by(f64::total_cmp);
        let pooled_group = (res.iter().map(|r| r * r).sum::<f64>() / res.len() as f64).sqrt();
        let worst = res.iter().cloned().fold(0.0, f64::max);
        let curs: Vec<Vec<f64>> = cur.iter().map(|x| vec![*x]).collect();
        let (_, rw) = least_squares(&curs, &dp);
        println!(
            "| {target} | {std:.1}° | {:.3}, {r1:.2}°, {:.3} | {r2:.2}° | {r3:.2}° | {:.4}, {pooled_group:.2}° ({worst:.2}°) | {:.3}, {rw:.2}° |",
            c1[0],
            correlation(&next, &d),
            rs[rs.len() / 2],
            correlation(&cur, &dp),
        );
    }
}

/// Time from `t0` after which `v` stays within `tol` (relative) of `reference`.
fn stays_within(t: &[f64], v: &[f64], reference: f64, tol: f64, t0: f64) -> f64 {
    let k = (0..v.len())
        .rev()
        .find(|&k| (v[k] - reference).abs() > tol * reference)
        .map_or(0, |k| k + 1);
    t.get(k).copied().unwrap_or(f64::NAN) - t0
}

/// The running mean of `v` over the last `window` s.
fn running_mean(t: &[f64], v: &[f64], window: f64) -> Vec<f64> {
    let dt = t[1] - t[0];
    let n = (window / dt).round() as usize;
    let mut sum = 0.0;
    (0..v.len())
        .map(|i| {
            sum += v[i];
            if i >= n {
                sum -= v[i - n];
            }
            sum / (i + 1).min(n) as f64
        })
        .collect()
}

fn steady(out: &Path) {
    println!("## Time to steady speed, fast start against swimming start\n");
    let fast = run(out, "steady_fast", edited("seed_acceleration_1", &[]));
    let swim = |amp: u32, freq: &str, duration: &str, tag: &str| {
        let mut edits = vec![("duration = 20.0", duration)];
        let undulate = format!("amplitude = math.rad({amp}), frequency = {freq}");
        if amp != 30 || freq != "1.0" {
            edits.push(("amplitude = math.rad(30), frequency = 1.0", &undulate));
        }
        run(out, tag, edited("seed_acceleration_1_swim", &edits))
    };
    let runs = [
        ("fast start (shipped, 6 s)", fast),
        (
            "swimming 30°, 1 Hz (shipped, 20 s)",
            swim(30, "1.0", "duration = 20.0", "steady_swim20"),
        ),
        (
            "swimming 30°, 1 Hz, 40 s",
            swim(30, "1.0", "duration = 40.0", "steady_swim40"),
        ),
        (
            "swimming 20°, 1 Hz, 40 s",
            swim(20, "1.0", "duration = 40.0", "steady_swim_a20"),
        ),
        (
            "swimming 45°, 1 Hz, 40 s",
            swim(45, "1.0", "duration = 40.0", "steady_swim_a45"),
        ),
        (
            "swimming 30°, 0.5 Hz, 40 s",
            swim(30, "0.5", "duration = 40.0", "steady_swim_f05"),
        ),
    ];
    println!("Times from the start of the maneuver (0.25 s), s. \"Steady\" is the mean speed over the run's last second; \"1-s mean\" the running mean over one second.\n");
    println!("| run | ended | steady (c/s) | stays within 5 % | within 2 % | within 10 % | 1-s mean within 5 % | first reaches 95 % |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut fast_times: Option<[f64; 5]> = None;
    for (what, r) in &runs {
        let (t, v) = (r.t(), r.col("speed"));
        let last = r.values_in("speed", r.end() - 1.0, f64::INFINITY);
        let reference = last.iter().sum::<f64>() / last.len() as f64;
        let mean = running_mean(&t, &v, 1.0);
        let first = t
            .iter()
            .zip(&v)
            .find(|(t, v)| **t >= 0.25 && **v >= 0.95 * reference)
            .map_or(f64::NAN, |(t, _)| t - 0.25);
        let times = [
            stays_within(&t, &v, reference, 0.05, 0.25),
            stays_within(&t, &v, reference, 0.02, 0.25),
            stays_within(&t, &v, reference, 0.10, 0.25),
            stays_within(&t, &mean, reference, 0.05, 0.25),
            first,
        ];
        // NaN: the speed never stays within the band (the stroke's own
        // oscillation is wider), or never reaches it.
        let ratio = |k: usize| match fast_times {
            _ if times[k].is_nan() => "never".to_string(),
            None => format!("{:.2}", times[k]),
            Some(f) => format!("{:.2} ({:.3})", times[k], f[k] / times[k]),
        };
        println!(
            "| {what} | {} | {reference:.3} | {} | {} | {} | {} | {} |",
            r.ended(),
            ratio(0),
            ratio(1),
            ratio(2),
            ratio(3),
            ratio(4)
        );
        if fast_times.is_none() {
            fast_times = Some(times);
        }
    }
    println!(
        "\n(in brackets: fast / swimming under the same definition; the seed: about 1/8 = 0.125)"
    );
}

fn main() {
    let mut args = std::env::args().skip(1);
    let section = args.next().unwrap_or_default();
    let arg = args.next();
    let out = || PathBuf::from(arg.clone().unwrap_or("target/differences_study".into()));
    match section.as_str() {
        "case1" => case1(&out()),
        "case2" => case2(&out()),
        "case3" => case3(&out()),
        "speed" => speed(),
        "fig11" => fig11(&PathBuf::from(
            arg.clone()
                .unwrap_or("docs/reproduction/data/navigation".into()),
        )),
        "steady" => steady(&out()),
        _ => {
            eprintln!("usage: differences_study case1|case2|case3|speed|fig11 [DIR]|steady [OUT]");
            std::process::exit(2);
        }
    }
}
