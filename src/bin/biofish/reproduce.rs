//! `biofish reproduce --out DIR`: the seed's training grids, its two networks and
//! its navigation and acceleration cases, with a markdown report
//! (library: `biofish::training::reproduce`).

use std::path::PathBuf;
use std::process::ExitCode;

use biofish::training::{reproduce, ReproduceOptions};

#[derive(clap::Args)]
pub struct Args {
    /// Output folder: data/, lua/ann/, cases/, report.md and the figures. A folder
    /// already holding the grids' cases (same settings) reuses them.
    #[arg(long)]
    out: PathBuf,
    /// Time step of the grids and the cases, s (the seed's 0.0025).
    #[arg(long, default_value_t = 0.0025)]
    dt: f64,
    /// Surface panels (the seed's 40).
    #[arg(long, default_value_t = 40)]
    panels: usize,
    /// Grid cases run in parallel [default: all cores].
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let opts = ReproduceOptions {
        out: args.out,
        dt: args.dt,
        panels: args.panels,
        jobs: args.jobs,
    };
    let report = reproduce(&opts, &mut |message| eprintln!("{message}"))?;
    println!("report: {}", report.display());
    Ok(ExitCode::SUCCESS)
}
