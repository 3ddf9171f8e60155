//! `biofish run [MISSION.lua] [--out DIR]`: a Lua mission, with a progress bar.
//! Without a file, the embedded default mission (also `biofish` alone).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use biofish::check;
use biofish::dynamics::Integrator;
use biofish::mission::{run_mission, RunObserver, RunOptions};
use biofish::scripting::{LogEntry, Mission, MissionSource, ModuleRoot, Pilot, MAX_DURATION};
use indicatif::{ProgressBar, ProgressStyle};

#[derive(clap::Args)]
pub struct Args {
    /// The mission file (a Lua chunk returning a mission table). Default: the
    /// embedded `lua/missions/default.lua`.
    pub mission: Option<PathBuf>,
    /// Folder for trajectory.csv, summary.json and the plots.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Folder `require` and network files are read from. Default: the
    /// nearest folder named `lua` holding the mission, else the mission's
    /// folder; the shipped modules are searched after it.
    #[arg(long)]
    pub lua: Option<PathBuf>,
    /// Skip the SVG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Simulate this many seconds instead of the mission's `duration`.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Time integrator of the structure, overriding the mission's (e.g.
    /// linearly-implicit-euler: one flow solve a step; see `maneuver --help`).
    #[arg(long)]
    pub integrator: Option<Integrator>,
    /// Record the body and the wake every EVERY seconds of simulated time into
    /// OUT/snapshots.jsonl (docs/outputs.md), at t = 0 and at the first step at or
    /// after each multiple of EVERY.
    #[arg(long, value_name = "EVERY")]
    pub snapshots: Option<f64>,
    /// With --snapshots: also render the pictures and the results page
    /// OUT/index.html (`biofish render OUT`).
    #[arg(long)]
    pub render: bool,
}

/// Snapshot interval of the default run (`biofish` alone), s: 100 frames over
/// the 20 s mission for its results page.
pub const DEFAULT_SNAPSHOTS: f64 = 0.2;

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let (source, roots) = match &args.mission {
        Some(file) => {
            let root = match &args.lua {
                Some(dir) if !dir.is_dir() => {
                    return Err(format!("--lua {}: not a folder", dir.display()).into())
                }
                Some(dir) => dir.clone(),
                None => module_root(file),
            };
            (
                MissionSource::File(file.clone()),
                vec![ModuleRoot::Dir(root), ModuleRoot::Shipped],
            )
        }
        None => (MissionSource::default_mission(), vec![ModuleRoot::Shipped]),
    };
    let (mut mission, mut pilot) = Pilot::load_with(source, roots, Default::default())?;
    if let Some(duration) = args.duration {
        check::ensure(
            duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION,
            "--duration",
            duration,
            format!("must be finite, > 0 and <= {MAX_DURATION} s"),
        )?;
        mission.duration = duration;
    }
    if let Some(integrator) = args.integrator {
        mission.config.integrator = integrator;
    }
    if args.render && args.snapshots.is_none() {
        return Err("--render needs --snapshots EVERY".into());
    }
    let options = RunOptions {
        out_dir: args.out.clone(),
        plots: !args.no_plots,
        snapshots: args.snapshots,
    };
    let mut bar = Bar(None);
    let report = run_mission(&mission, &mut pilot, &options, &mut bar)?;
    if let Some(b) = bar.0.take() {
        b.finish_and_clear();
    }
    let s = &report.summary;
    println!(
        "{}: {:.2} s simulated, max |cross-track| {:.3} m, rms {:.3} m, final waypoint {}, \
         energy {:.3} J",
        s.mission,
        s.duration,
        s.max_cross_track_error,
        s.rms_cross_track_error,
        if s.reached_final_waypoint {
            "reached"
        } else {
            "not reached"
        },
        s.energy
    );
    if args.render {
        let page = biofish::render::render(&args.out, &biofish::render::RenderOptions::default())?;
        if let Some(html) = page.files.last() {
            println!("results page {}", html.display());
        }
    }
    println!("results in {}", args.out.display());
    let mut code = ExitCode::SUCCESS;
    if let Some(error) = &s.simulation_error {
        eprintln!(
            "biofish: the simulation stopped at t = {:.3} s: {error}",
            s.duration
        );
        code = ExitCode::FAILURE;
    }
    if let Some(fault) = pilot.fault() {
        eprintln!("biofish: the mission script was disabled: {fault}");
        code = ExitCode::FAILURE;
    }
    Ok(code)
}

pub fn run_default() -> Result<ExitCode, Box<dyn std::error::Error>> {
    run(Args {
        mission: None,
        out: PathBuf::from("out"),
        lua: None,
        no_plots: false,
        duration: None,
        integrator: None,
        snapshots: Some(DEFAULT_SNAPSHOTS),
        render: true,
    })
}

/// The nearest ancestor folder of `mission` named `lua`, else its own folder.
fn module_root(mission: &Path) -> PathBuf {
    // Resolve `m.lua` or `./m.lua` first, so the search sees the real ancestors.
    let mission = std::fs::canonicalize(mission).unwrap_or_else(|_| mission.to_path_buf());
    let dir = mission
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    dir.ancestors()
        .find(|a| a.file_name().is_some_and(|n| n == "lua"))
        .unwrap_or(dir)
        .to_path_buf()
}

struct Bar(Option<ProgressBar>);

impl RunObserver for Bar {
    fn started(&mut self, mission: &Mission, steps: u64) {
        let bar = ProgressBar::new(steps);
        let style = ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} steps, {elapsed_precise} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_message(mission.name.clone());
        self.0 = Some(bar);
    }

    fn progress(&mut self, step: u64, _t: f64) {
        if let Some(b) = &self.0 {
            b.set_position(step);
        }
    }

    fn log(&mut self, entry: &LogEntry) {
        let line = format!("[t = {:8.3} s] {}", entry.t, entry.message);
        match &self.0 {
            Some(b) if !b.is_hidden() => b.println(line),
            _ => eprintln!("{line}"),
        }
    }
}
