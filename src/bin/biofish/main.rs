//! The `biofish` command line. With no subcommand it runs the default case.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod airfoil;
mod bench;
mod cosim;
mod maneuver;
mod render;
mod reproduce;
mod run;
mod train;
mod validate;

#[derive(Parser)]
#[command(
    name = "biofish",
    version,
    about = "Simulator of a biomimetic fish-like underwater vehicle"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// A rigid section (NACA or a coordinate file) in canonical motions (steady, impulsive, plunge, pitch, ramp).
    Airfoil(airfoil::Args),
    /// The cost tables of docs/performance.md (single thread by default).
    Bench(bench::Args),
    /// Run a system of FMUs described in Lua (the `biofish-cosim` master, docs/cosim.md).
    Cosim(cosim::Args),
    /// Multibody validation cases.
    #[command(subcommand)]
    Validate(validate::Case),
    /// A free-swimming maneuver of the vehicle.
    Maneuver(maneuver::Args),
    /// Run a Lua mission (the embedded default mission without a file).
    Run(run::Args),
    /// Animation, profile and trajectory plots and the results page of a run recorded with --snapshots.
    Render(render::Args),
    /// The seed's grids, networks and cases end to end, with a markdown report.
    Reproduce(reproduce::Args),
    /// Simulate the seed's navigation or acceleration training grid (resumable).
    TrainData(train::DataArgs),
    /// Train the navigation (Eq. 40) or acceleration (Eq. 42) network on a data folder.
    Train(train::TrainArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Airfoil(args)) => airfoil::run(args),
        Some(Command::Bench(args)) => bench::run(args),
        Some(Command::Cosim(args)) => cosim::run(args),
        Some(Command::Validate(case)) => validate::run(case),
        Some(Command::Maneuver(args)) => maneuver::run(args),
        Some(Command::Run(args)) => run::run(args),
        Some(Command::Render(args)) => render::run(args),
        Some(Command::Reproduce(args)) => reproduce::run(args),
        Some(Command::TrainData(args)) => train::run_data(args),
        Some(Command::Train(args)) => train::run_train(args),
        None => run::run_default(),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("biofish: {e}");
            ExitCode::FAILURE
        }
    }
}
