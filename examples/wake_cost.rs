//! Cost and accuracy of the wake sums, measured (not asserted).
//!
//! ```sh
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_cost -- tradeoff
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_cost -- scaling [OUT_DIR]
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_cost -- foil [REPEATS] [OUT.csv]
//! ```
//!
//! `tradeoff`: error against the direct sum and time of one treecode sum
//! (build + all targets) on a rolled-up Kármán street of 8 000 vortices, over
//! order p and θ. `scaling`: one panel step (solve + advance, 40 panels) against
//! the wake size N_w, direct and treecode, as a table, `wake_scaling.csv` and
//! `wake_scaling.svg` (log–log) in OUT_DIR (default `out`). Every time is the
//! minimum of several repeats: other jobs on the machine only add. `foil`: the
//! rigid plunging foil of `biofish bench` at the defaults (amalgamated wake,
//! 1 600 steps), the minimum wall and CPU time of REPEATS runs (default 5), and
//! with OUT.csv its coefficient history at full precision (to compare builds).

use std::path::PathBuf;
use std::time::Instant;

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::treecode::samples::{karman_street, relative_rms};
use biofish::hydro::treecode::{direct_velocities, BlobTreecode};
use biofish::hydro::{Flow, FlowParams, FlowSolver, PointVortex, TreecodeParams, WakeSummation};
use biofish::io::plot::{line_chart, Chart, Series};
use nalgebra::Vector2;

const DELTA: f64 = 0.02;

fn min_time(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn tradeoff() {
    let n = 8_000;
    let w = karman_street(n);
    let targets = w.points();
    let mut direct = vec![Vector2::zeros(); n];
    let t_direct = min_time(3, || {
        direct_velocities(&w.x, &w.y, &w.gamma, DELTA * DELTA, &targets, &mut direct)
    });
    println!("Kármán street, N = {n}: direct {:.2} ms", 1e3 * t_direct);
    println!("| p | θ | leaf | relative RMS error | time, ms | speed-up |");
    println!("|---|---|---|---|---|---|");
    let mut tree = BlobTreecode::new();
    let mut fast = vec![Vector2::zeros(); n];
    for theta in [0.3, 0.4, 0.5, 0.6] {
        for order in [6, 8, 10, 12, 14, 16] {
            for leaf in [32] {
                let params = TreecodeParams {
                    order,
                    theta,
                    leaf,
                    ..TreecodeParams::default()
                };
                let t = min_time(3, || {
                    tree.build(&params, &w.x, &w.y, &w.gamma, DELTA * DELTA);
                    tree.velocities(&targets, &mut fast);
                });
                let e = relative_rms(&fast, &direct);
                println!(
                    "| {order} | {theta} | {leaf} | {e:.1e} | {:.2} | {:.1} |",
                    1e3 * t,
                    t_direct / t
                );
            }
        }
    }
}

/// One solve + advance at 40 panels with `n` wake vortices trailing the foil.
fn step_time(n: usize, wake: WakeSummation) -> f64 {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let dt = 0.0025;
    let w = karman_street(n);
    let vortices = (0..n)
        .map(|i| PointVortex {
            position: Vector2::new(1.01 + w.x[i], w.y[i]),
            gamma: w.gamma[i],
        })
        .collect();
    let params = FlowParams {
        wake_summation: wake,
        ..FlowParams::default()
    };
    let flow = Flow::with_wake(params, vortices).unwrap();
    let geom = shape.geometry(&[0.0, 0.0, 0.0]).unwrap();
    let qd = [-1.0, 0.05, 0.0];
    let mut solver = FlowSolver::new();
    let repeats = if n > 5_000 { 3 } else { 10 };
    min_time(repeats, || {
        let mut f = flow.clone();
        let sol = solver.solve(&f, &geom, &qd, dt).unwrap();
        solver.advance(&mut f, &geom, &sol, dt).unwrap();
    })
}

fn scaling(out: PathBuf) {
    let sizes = [100, 200, 500, 1_000, 2_000, 5_000, 10_000, 20_000];
    let forced = WakeSummation::Treecode(TreecodeParams {
        direct_below: 0,
        ..TreecodeParams::default()
    });
    let mut rows = Vec::new();
    println!("| N_w | direct, ms | treecode at every size, ms | default, ms | direct / default | default / (N_w log₂ N_w), ns |");
    println!("|---|---|---|---|---|---|");
    for n in sizes {
        let d = step_time(n, WakeSummation::Direct);
        let t = step_time(n, forced);
        let f = step_time(n, WakeSummation::default());
        let per = 1e9 * f / (n as f64 * (n as f64).log2());
        println!(
            "| {n} | {:.3} | {:.3} | {:.3} | {:.1} | {per:.1} |",
            1e3 * d,
            1e3 * t,
            1e3 * f,
            d / f
        );
        rows.push([n as f64, d, t, f]);
    }
    std::fs::create_dir_all(&out).unwrap();
    let mut csv = String::from("n_wake,direct_s,treecode_s,default_s\n");
    for r in &rows {
        csv += &format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]);
    }
    std::fs::write(out.join("wake_scaling.csv"), csv).unwrap();
    let log = |k: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r[0].log10(), (1e3 * r[k]).log10()))
            .collect()
    };
    let (direct, tree, default) = (log(1), log(2), log(3));
    line_chart(
        &out.join("wake_scaling.svg"),
        &Chart {
            title: "One panel step (40 panels) against the wake size",
            x_label: "log10 N_w",
            y_label: "log10 wall time per step, ms",
            equal_axes: false,
        },
        &[
            Series {
                name: "direct",
                points: &direct,
            },
            Series {
                name: "treecode at every size",
                points: &tree,
            },
            Series {
                name: "default (direct below direct_below)",
                points: &default,
            },
        ],
    )
    .unwrap();
    println!("wrote {}", out.join("wake_scaling.{csv,svg}").display());
}

/// Time the calling thread has spent on a CPU, s (Linux).
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn foil(repeats: usize, out: Option<PathBuf>) {
    let case = biofish::validation::cost::plunging_foil_amalgamated(1600);
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    let mut samples = Vec::new();
    for _ in 0..repeats {
        let (t, c) = (Instant::now(), thread_cpu());
        samples = case.run(|_, _| {}).unwrap();
        cpu = cpu.min(thread_cpu() - c);
        wall = wall.min(t.elapsed().as_secs_f64());
    }
    println!(
        "rigid foil, 1600 steps, amalgamated: min of {repeats}: wall {wall:.4} s, CPU {cpu:.4} s; {:.0}× (CPU) the NumPy code's 94 s",
        94.0 / cpu
    );
    if let Some(out) = out {
        let mut csv = String::from("t,cl,ct,cm,cpow,gamma_bound,gamma_wake,n_wake\n");
        for s in &samples {
            csv += &format!(
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}\n",
                s.t, s.cl, s.ct, s.cm, s.cpow, s.gamma_bound, s.gamma_wake, s.n_wake
            );
        }
        std::fs::write(&out, csv).unwrap();
        println!("wrote {}", out.display());
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("tradeoff") => tradeoff(),
        Some("scaling") => scaling(PathBuf::from(args.get(1).map_or("out", |s| s.as_str()))),
        // On a worker of a one-thread pool, as `biofish bench` runs it.
        Some("foil") => rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| {
                foil(
                    args.get(1).map_or(5, |s| s.parse().unwrap()),
                    args.get(2).map(PathBuf::from),
                )
            }),
        _ => eprintln!("usage: wake_cost tradeoff | scaling [OUT_DIR] | foil [REPEATS] [OUT.csv]"),
    }
}
