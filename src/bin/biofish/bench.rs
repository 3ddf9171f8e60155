//! `biofish bench [--quick] [--threads N]`: the cost tables of
//! docs/performance.md — the default mission at the seed's Δt, the cost of one
//! panel step against the wake size, and the rigid plunging foil the NumPy
//! Basu–Hancock code is compared on. Wall times are the minimum of repeats
//! where a case is short; `--quick` is a smoke test (tiny sizes, no meaning).

use std::process::ExitCode;
use std::time::{Duration, Instant};

use biofish::dynamics::Integrator;
use biofish::hydro::FlowSolver;
use biofish::hydro::{TreecodeParams, WakeSummation};
use biofish::mission::{run_mission, RunOptions};
use biofish::scripting::{MissionSource, ModuleRoot, Pilot};
use biofish::validation::cost::{
    bench_foil, bench_motion, plunging_foil, plunging_foil_amalgamated, plunging_foil_with,
    street_wake, COARSE_FOIL_AMALGAMATION,
};

/// The NumPy Basu–Hancock code (mjfairch/ubem2d_python) on the rigid-foil
/// case, 1 600 steps, as measured in one run beside biofish (issue 10).
const NUMPY_RIGID_FOIL_S: f64 = 94.0;

#[derive(clap::Args)]
pub struct Args {
    /// Tiny sizes, for a smoke test: the figures mean nothing.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads of the wake sums.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Internal time step of the default mission, s (the seed's 2.5 ms).
    #[arg(long, default_value_t = 0.0025, allow_negative_numbers = true)]
    pub dt: f64,
    /// Simulated time of the default mission, s [default: 20, --quick 0.1].
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Time integrator of the default mission [default: extrapolated-midpoint].
    #[arg(long)]
    pub integrator: Option<Integrator>,
    /// Skip the default mission (the longest table).
    #[arg(long)]
    pub no_mission: bool,
    /// Only the default mission (for profiling its step).
    #[arg(long, conflicts_with = "no_mission")]
    pub mission_only: bool,
    /// Also run the default mission with the direct wake sums and no
    /// amalgamation (the reference; many minutes at the seed's Δt), and print
    /// the ratio.
    #[arg(long)]
    pub compare_direct: bool,
}

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    if args.threads == 0 {
        return Err("--threads 0: must be at least 1".into());
    }
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(format!("--dt {}: must be finite and > 0", args.dt).into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    pool.install(|| -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
        println!("biofish bench: {} thread(s)\n", args.threads);
        if !args.no_mission {
            mission_table(&args)?;
        }
        if args.mission_only {
            return Ok(());
        }
        wake_table(args.quick);
        rigid_foil_table(args.quick)
    })
    .map_err(|e| e.to_string())?;
    Ok(ExitCode::SUCCESS)
}

/// The default mission at `args.dt`, wall time against simulated time: with
/// the default wake settings and, with `--compare-direct`, the direct sums
/// without amalgamation.
fn mission_table(args: &Args) -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let duration = args.duration.unwrap_or(if args.quick { 0.1 } else { 20.0 });
    if !(duration.is_finite() && duration > 0.0) {
        return Err(format!("--duration {duration}: must be finite and > 0").into());
    }
    let (mission, _) = Pilot::load_with(
        MissionSource::default_mission(),
        vec![ModuleRoot::Shipped],
        Default::default(),
    )?;
    println!("## Default mission ({} panels)\n", mission.config.panels);
    println!(
        "integrator: {}\n",
        args.integrator.unwrap_or(mission.config.integrator).name()
    );
    println!(
        "| wake | dt (s) | simulated (s) | steps | final x, y (m) | wall (s) | faster than real time | CPU (s) | on CPU time |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut runs = vec![("default", None)];
    if args.compare_direct {
        runs.push(("direct, no amalgamation", Some(WakeSummation::Direct)));
    }
    let mut walls = Vec::new();
    for (label, wake) in runs {
        let (mut mission, mut pilot) = Pilot::load_with(
            MissionSource::default_mission(),
            vec![ModuleRoot::Shipped],
            Default::default(),
        )?;
        mission.duration = duration;
        mission.config.dt = args.dt;
        if let Some(integrator) = args.integrator {
            mission.config.integrator = integrator;
        }
        if let Some(w) = wake {
            mission.config.wake = w;
            mission.config.amalgamation = None;
        }
        let out_dir = std::env::temp_dir().join(format!("biofish-bench-{}", std::process::id()));
        let options = RunOptions {
            out_dir: out_dir.clone(),
            plots: false,
            snapshots: None,
        };
        let start = Instant::now();
        let cpu_start = thread_cpu();
        let report = run_mission(&mission, &mut pilot, &options, &mut ());
        let cpu = cpu_since(cpu_start);
        let wall = start.elapsed().as_secs_f64();
        // The run's files are of no interest here.
        let _ = std::fs::remove_dir_all(&out_dir);
        let report = report?;
        let s = &report.summary;
        let steps = (s.duration / args.dt).round();
        let (cpu, cpu_ratio) = match cpu {
            Some(c) => (format!("{c:.2}"), format!("{:.2}×", s.duration / c)),
            None => ("—".into(), "—".into()),
        };
        println!(
            "| {label} | {} | {:.2} | {steps} | {:.4}, {:.4} | {wall:.2} | {:.2}× | {cpu} | {cpu_ratio} |",
            args.dt,
            s.duration,
            s.final_x,
            s.final_y,
            s.duration / wall
        );
        if let Some(e) = &s.simulation_error {
            println!("\nthe simulation stopped early: {e}");
        }
        walls.push(wall);
    }
    if let [fast, direct] = walls[..] {
        println!(
            "\nthe direct run took {:.1}× the default's wall time",
            direct / fast
        );
    }
    println!();
    Ok(())
}

/// One solve + advance of the 40-panel foil against the wake size: the direct
/// sums, the treecode at every size and the default (the treecode above
/// `direct_below` sources, the body's multipole always), the minimum over repeats.
fn wake_table(quick: bool) {
    let sizes: &[usize] = if quick {
        &[100, 1000]
    } else {
        &[100, 300, 1000, 3000, 10000, 20000]
    };
    let dt = 0.0025;
    let shape = bench_foil(40);
    let (q, qd) = bench_motion(0.0);
    let geom = shape.geometry(&q).expect("the bench foil");
    let mut solver = FlowSolver::new();
    println!("## One step against the wake size (40 panels)\n");
    println!("| N_w | wake sum | ms per step (wall, min) | ms per step (CPU, mean) |");
    println!("|---|---|---|---|");
    let methods = [
        ("direct", WakeSummation::Direct),
        (
            "treecode at every size",
            WakeSummation::Treecode(TreecodeParams {
                direct_below: 0,
                ..TreecodeParams::default()
            }),
        ),
        ("default", WakeSummation::default()),
    ];
    for (&n, (method, wake)) in sizes
        .iter()
        .flat_map(|n| methods.iter().map(move |m| (n, m)))
    {
        let flow = street_wake(n, dt, *wake);
        // The minimum wall time of the repeats, and the mean time on a CPU
        // over at least 0.2 s of them (the kernel counts it in ticks).
        let (mut wall, mut repeats) = (Duration::MAX, 0);
        let cpu_start = thread_cpu();
        let cpu = loop {
            let mut f = flow.clone();
            let start = Instant::now();
            let sol = solver.solve(&f, &geom, &qd, dt).expect("the bench solve");
            solver
                .advance(&mut f, &geom, &sol, dt)
                .expect("the bench advance");
            wall = wall.min(start.elapsed());
            repeats += 1;
            let cpu = cpu_since(cpu_start);
            if quick || repeats >= 1000 || (repeats >= 3 && cpu.is_none_or(|c| c >= 0.2)) {
                break cpu;
            }
        };
        let cpu = cpu.map_or("—".into(), |c| format!("{:.3}", c * 1e3 / repeats as f64));
        println!("| {n} | {method} | {:.3} | {cpu} |", ms(wall));
    }
    println!();
}

/// The rigid plunging foil with the full wake (like for like with the NumPy
/// code, which sums it all) and with the far wake amalgamated (the vehicle's
/// default settings, and coarser, [`COARSE_FOIL_AMALGAMATION`]): total wall and CPU time, the cost of a step early and
/// late, the wake at the end, and the ratio to the NumPy code's measured time.
fn rigid_foil_table(quick: bool) -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let steps = if quick { 60 } else { 1600 };
    println!(
        "## Rigid foil (NACA 0012, 40 panels, plunge h = 0.1 c, k = 0.5, 100 steps a cycle)\n"
    );
    println!("| wake | steps | vortices at the end | wall (s) | CPU (s) | ms per step at 50 | ms per step at the end | NumPy code, 1600 steps (s) | ratio (wall) | ratio (CPU) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (label, case) in [
        ("full", plunging_foil(steps)),
        ("amalgamated", plunging_foil_amalgamated(steps)),
        (
            "amalgamated, ratio 0.1",
            plunging_foil_with(steps, Some(COARSE_FOIL_AMALGAMATION)),
        ),
    ] {
        let mut marks = Vec::with_capacity(steps + 1);
        let start = Instant::now();
        let cpu_start = thread_cpu();
        marks.push(start);
        let samples = case.run(|_, _| marks.push(Instant::now()))?;
        let cpu = cpu_since(cpu_start);
        let wall = start.elapsed().as_secs_f64();
        let step_ms = |k: usize| {
            // The mean of the ten steps ending at step k.
            let k = k.min(steps);
            let from = k.saturating_sub(10);
            ms(marks[k] - marks[from]) / (k - from) as f64
        };
        let n_wake = samples.last().map_or(0, |s| s.n_wake);
        let ratio = |t: f64| {
            if steps == 1600 {
                format!("{:.0}×", NUMPY_RIGID_FOIL_S / t)
            } else {
                "—".into()
            }
        };
        let (cpu, cpu_ratio) = match cpu {
            Some(c) => (format!("{c:.3}"), ratio(c)),
            None => ("—".into(), "—".into()),
        };
        println!(
            "| {label} | {steps} | {n_wake} | {wall:.3} | {cpu} | {:.3} | {:.3} | {NUMPY_RIGID_FOIL_S} | {} | {cpu_ratio} |",
            step_ms(50),
            step_ms(steps),
            ratio(wall)
        );
    }
    println!();
    Ok(())
}

/// Time the calling thread has spent on a CPU, ns (Linux
/// /proc/thread-self/schedstat); on one worker thread it is the run's cost
/// without the waits of a loaded machine.
fn thread_cpu() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Seconds on a CPU since `start` (a [`thread_cpu`] reading).
fn cpu_since(start: Option<u64>) -> Option<f64> {
    Some((thread_cpu()? - start?) as f64 * 1e-9)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}
