//! The reference maneuvers with the treecode (with and without far-wake
//! amalgamation) against the direct full-wake run: force and moment history
//! deviations, final pose and wall time.
//!
//! ```sh
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- cruise 10
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- turn 12
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- cstart 4
//! ```
//!
//! Arguments: the maneuver (`cruise`, `turn`, `cstart`), its duration in s
//! and optionally the step in s (default 0.0025). The direct runs are
//! O(N_w²) a step: minutes at the seed's step.

use std::time::Instant;

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::hydro::{Amalgamation, WakeSummation};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let maneuver = match args.first().map(String::as_str) {
        Some("cruise") => Maneuver::Cruise,
        Some("turn") => Maneuver::Turn,
        Some("cstart") => Maneuver::FastStart,
        _ => {
            eprintln!("usage: wake_accuracy cruise|turn|cstart DURATION [DT]");
            std::process::exit(2);
        }
    };
    let duration: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let dt: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.0025);
    let run = |wake: WakeSummation, amalgamation: Option<Amalgamation>| -> (Vec<Outputs>, f64) {
        let base = SimConfig {
            dt,
            wake,
            amalgamation,
            ..SimConfig::default()
        };
        let t = Instant::now();
        let h = maneuver.run(base, duration).expect("the maneuver runs");
        (h, t.elapsed().as_secs_f64())
    };
    let (reference, t_direct) = run(WakeSummation::Direct, None);
    println!(
        "{maneuver:?}, {duration} s at dt = {dt} s: direct {t_direct:.2} s, {} vortices at the end",
        reference.last().unwrap().n_wake
    );
    println!("| wake | force RMS | moment RMS | final position, mm | final heading, deg | vortices | wall, s | speed-up |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, wake, amalgamation) in [
        ("treecode", WakeSummation::default(), None),
        (
            "treecode + amalgamation",
            WakeSummation::default(),
            Some(Amalgamation::default()),
        ),
    ] {
        let (h, t) = run(wake, amalgamation);
        let d = Deviation::between(&h, &reference);
        println!(
            "| {name} | {:.2e} | {:.2e} | {:.3} | {:.4} | {} | {t:.2} | {:.1} |",
            d.force,
            d.moment,
            1e3 * d.position,
            d.heading.to_degrees(),
            h.last().unwrap().n_wake,
            t_direct / t
        );
    }
}
