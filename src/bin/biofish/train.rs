//! `biofish train-data` and `biofish train`: the seed's training grids and the
//! Levenberg–Marquardt training of its networks (library: `biofish::training`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use biofish::training::{
    self, AccelerationGrid, AccelerationSettings, Experiment, Law, NavigationGrid,
    NavigationSettings, TrainSettings, TrainingRecord,
};
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Kind {
    /// Eq. 40: the tail-root schedules of the seed's Fig. 10.
    Navigation,
    /// Eq. 42: the C-starts of the seed's Fig. 12.
    Acceleration,
}

impl Kind {
    fn law(self) -> Law {
        match self {
            Kind::Navigation => Law::Navigation,
            Kind::Acceleration => Law::Acceleration,
        }
    }
}

#[derive(clap::Args)]
pub struct DataArgs {
    /// Which grid.
    #[arg(value_enum)]
    kind: Kind,
    /// Data folder (created; a folder with finished cases is resumed).
    #[arg(long)]
    out: PathBuf,
    /// Cases run in parallel [default: all cores].
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Internal time step, s (the seed's 0.0025).
    #[arg(long, default_value_t = 0.0025)]
    dt: f64,
    /// Surface panels (the seed's 40).
    #[arg(long, default_value_t = 40)]
    panels: usize,
}

#[derive(clap::Args)]
pub struct TrainArgs {
    /// Which network.
    #[arg(value_enum)]
    kind: Kind,
    /// A data folder written by `biofish train-data`.
    #[arg(long)]
    data: PathBuf,
    /// The network file (biofish-mlp-1); NAME.training.json beside it gets the
    /// settings, the split and the errors. Navigation: a folder, which gets one
    /// network per sampling interval ΔT of the data, `navigation_dt{ΔT}.json`,
    /// each with its `.training.json`.
    #[arg(long)]
    out: PathBuf,
    /// Seed of the split and the initial weights.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Neurons of the two tanh layers, e.g. 10,10 [default: the shipped
    /// network's, `shipped_settings`: 10,10 for navigation, the acceleration
    /// network's in docs/training.md].
    #[arg(long, value_delimiter = ',')]
    hidden: Option<Vec<usize>>,
    /// Independent starts; the lowest validation error wins [default: the
    /// shipped network's].
    #[arg(long)]
    restarts: Option<usize>,
    /// Navigation: the axes of Δȳ to try, velocity or body [default: both,
    /// the lower validation error kept for each ΔT].
    #[arg(long, value_enum)]
    axes: Option<AxesArg>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum AxesArg {
    /// Along the velocity at t_i.
    Velocity,
    /// Along the body's heading at t_i.
    Body,
}

fn bar(total: usize, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} cases (eta {{eta}})"
        ))
        .expect("a valid template"),
    );
    bar
}

/// Runs a grid into `out` with a progress bar; returns (cases, computed).
pub fn generate<E: Experiment>(
    exp: &E,
    out: &Path,
    jobs: usize,
) -> Result<(usize, usize), Box<dyn std::error::Error>> {
    let bar = bar(exp.n_cases(), E::KIND);
    let g = training::generate(exp, out, jobs, &|done, _| bar.set_position(done as u64))?;
    bar.finish();
    Ok((g.cases, g.computed))
}

pub fn run_data(args: DataArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let (cases, computed) = match args.kind {
        Kind::Navigation => {
            let grid = NavigationGrid::new(NavigationSettings {
                dt: args.dt,
                panels: args.panels,
                ..NavigationSettings::default()
            })?;
            generate(&grid, &args.out, args.jobs)?
        }
        Kind::Acceleration => {
            let grid = AccelerationGrid::new(AccelerationSettings {
                dt: args.dt,
                panels: args.panels,
                ..AccelerationSettings::default()
            })?;
            generate(&grid, &args.out, args.jobs)?
        }
    };
    println!(
        "{cases} cases in {} ({computed} computed now); samples in {}",
        args.out.display(),
        args.out.join("samples.csv").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Trains and writes the network and its record; returns the record.
pub fn train_to(
    law: Law,
    data: &Path,
    out: &Path,
    settings: &TrainSettings,
) -> Result<TrainingRecord, Box<dyn std::error::Error>> {
    let (mlp, record) = training::train_law(law, data, settings)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    training::write_atomic(out, &(serde_json::to_string_pretty(&mlp)? + "\n"))?;
    training::write_atomic(
        &record_path(out),
        &(serde_json::to_string_pretty(&record)? + "\n"),
    )?;
    Ok(record)
}

/// `NAME.training.json` beside `NAME.json`.
pub fn record_path(network: &Path) -> PathBuf {
    let stem = network
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("network");
    network.with_file_name(format!("{stem}.training.json"))
}

pub fn run_train(args: TrainArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let law = args.kind.law();
    let shipped = training::shipped_settings(law);
    let settings = TrainSettings {
        seed: args.seed,
        hidden: args.hidden.unwrap_or_else(|| shipped.hidden.clone()),
        restarts: args.restarts.unwrap_or(shipped.restarts),
        ..shipped
    };
    if law == Law::Navigation {
        let axes = match args.axes {
            None => vec![training::Axes::Velocity, training::Axes::Body],
            Some(AxesArg::Velocity) => vec![training::Axes::Velocity],
            Some(AxesArg::Body) => vec![training::Axes::Body],
        };
        return train_navigation(&args.data, &args.out, &settings, &axes);
    }
    let record = train_to(law, &args.data, &args.out, &settings)?;
    print_errors(&record);
    println!(
        "wrote {} and {}",
        args.out.display(),
        record_path(&args.out).display()
    );
    Ok(ExitCode::SUCCESS)
}

/// One network per ΔT of the data into the folder `out` (docs/training.md).
fn train_navigation(
    data: &Path,
    out: &Path,
    settings: &TrainSettings,
    axes: &[training::Axes],
) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let networks = training::train_navigation_networks_in(data, settings, axes)?;
    let files = training::write_navigation_networks(out, &networks)?;
    for ((_, record), file) in networks.iter().zip(&files) {
        let axes = record.navigation.map_or("velocity", |n| n.axes.name());
        print!("{}: {axes} axes, ", file.display());
        print_errors(record);
    }
    println!(
        "wrote {} networks and their records into {}",
        files.len(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn print_errors(record: &TrainingRecord) {
    let r = &record.report;
    let (scale, unit) = (180.0 / std::f64::consts::PI, "deg");
    println!(
        "{} epochs ({}); error rms / max, {unit}: train {:.3} / {:.3} ({} samples), validation {:.3} / {:.3} ({}), test {:.3} / {:.3} ({})",
        r.epochs,
        r.stop,
        r.train.rms * scale,
        r.train.max_abs * scale,
        r.train.samples,
        r.validation.rms * scale,
        r.validation.max_abs * scale,
        r.validation.samples,
        r.test.rms * scale,
        r.test.max_abs * scale,
        r.test.samples
    );
}
