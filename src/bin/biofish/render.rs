//! `biofish render RUN_DIR`: the animation, the profile and trajectory plots
//! and the results page of a run recorded with `--snapshots`.

use std::path::PathBuf;
use std::process::ExitCode;

use biofish::render::{render, Camera, RenderOptions};
use clap::ValueEnum;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum CameraArg {
    /// Centred on the vehicle, four chords across the smaller side.
    Follow,
    /// One view of every body position in the time window.
    Fixed,
}

#[derive(clap::Args)]
pub struct Args {
    /// The run's folder (holding snapshots.jsonl or one NAME.snapshots.jsonl), or the snapshot file.
    pub run_dir: PathBuf,
    /// Make the animation wake.gif (with none of --gif, --profile, --trajectory, --html: all four).
    #[arg(long)]
    pub gif: bool,
    /// Make the profile plot profile.svg (the seed's Fig. 17a).
    #[arg(long)]
    pub profile: bool,
    /// Make the trajectory plot vehicle_path.svg (outlines every few seconds, waypoints).
    #[arg(long)]
    pub trajectory: bool,
    /// Make the results page index.html (summary, plots, animation, time slider).
    #[arg(long)]
    pub html: bool,
    /// Animation size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "640x400")]
    pub size: String,
    /// Animation frames per second (one frame per snapshot).
    #[arg(long, default_value_t = 10.0)]
    pub fps: f64,
    /// Start of the time window, s.
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// End of the time window, s.
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// The animation's camera.
    #[arg(long, value_enum, default_value_t = CameraArg::Follow)]
    pub camera: CameraArg,
    /// Times of the profile plot's outlines, s, comma-separated [default: eight spread over the window].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub profile_times: Vec<f64>,
}

/// `WIDTHxHEIGHT`.
fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--size {s}: expected WIDTHxHEIGHT in pixels, e.g. 640x400");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok((
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    ))
}

/// The options of `args`.
pub fn options(args: &Args) -> Result<RenderOptions, String> {
    let all = !(args.gif || args.profile || args.trajectory || args.html);
    Ok(RenderOptions {
        gif: all || args.gif,
        profile: all || args.profile,
        trajectory: all || args.trajectory,
        html: all || args.html,
        size: parse_size(&args.size)?,
        fps: args.fps,
        from: args.from,
        to: args.to,
        camera: match args.camera {
            CameraArg::Follow => Camera::Follow,
            CameraArg::Fixed => Camera::Fixed,
        },
        profile_times: args.profile_times.clone(),
    })
}

pub fn run(args: Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let report = render(&args.run_dir, &options(&args)?)?;
    println!(
        "{} frames from {}",
        report.frames,
        report.snapshots.display()
    );
    for f in &report.files {
        println!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
