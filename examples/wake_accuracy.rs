//! The reference maneuvers with the fast wake sums (with and without far-wake
//! amalgamation) against the direct full-wake run: force and moment history
//! deviations, final pose and wall time.
//!
//! ```sh
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- cruise 10
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- turn 12
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- cstart 4
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- turn 12 0.0025 reference
//! RAYON_NUM_THREADS=1 cargo run --release --example wake_accuracy -- turn 12 0.0025 amalgamation 1.0 0.05
//! ```
//!
//! Arguments: the maneuver (`cruise`, `turn`, `cstart`), its duration in s,
//! optionally the step in s (default 0.0025) and what to run: `all` (default:
//! the fast sums without and with the default amalgamation), `reference` (the
//! direct full-wake run only) or `amalgamation MIN_DISTANCE RATIO` (the fast
//! sums with that amalgamation only). The direct run is O(N_w²) a step, minutes
//! at the seed's step, so its history is kept in
//! `out/wake_accuracy/CASE_DURATION_DT_direct.json` (with its wall time) and
//! reused by later runs of the same case.

use std::path::PathBuf;
use std::time::Instant;

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::hydro::{Amalgamation, WakeSummation};

type Run = (Vec<Outputs>, f64);

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (maneuver, name) = match args.first().map(String::as_str) {
        Some("cruise") => (Maneuver::Cruise, "cruise"),
        Some("turn") => (Maneuver::Turn, "turn"),
        Some("cstart") => (Maneuver::FastStart, "cstart"),
        _ => {
            eprintln!("usage: wake_accuracy cruise|turn|cstart DURATION [DT] [all|reference|fast]");
            std::process::exit(2);
        }
    };
    let duration: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let dt: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.0025);
    let what = args.get(3).map_or("all", String::as_str);
    let run = |wake: WakeSummation, amalgamation: Option<Amalgamation>| -> Run {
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
    let dir = PathBuf::from("out/wake_accuracy");
    let file = dir.join(format!("{name}_{duration}_{dt}_direct.json"));
    let (reference, t_direct): Run = match std::fs::read(&file) {
        Ok(bytes) if what != "reference" => {
            serde_json::from_slice(&bytes).expect("a stored reference run")
        }
        _ => {
            let r = run(WakeSummation::Direct, None);
            std::fs::create_dir_all(&dir).expect("the output directory");
            std::fs::write(&file, serde_json::to_vec(&r).expect("serialisable"))
                .expect("the reference file");
            r
        }
    };
    println!(
        "{maneuver:?}, {duration} s at dt = {dt} s: direct {t_direct:.2} s, {} vortices at the end",
        reference.last().map_or(0, |o| o.n_wake)
    );
    if what == "reference" {
        return;
    }
    println!("| wake | force RMS | moment RMS | final position, mm | final heading, deg | vortices | wall, s | speed-up |");
    println!("|---|---|---|---|---|---|---|---|");
    let number = |i: usize| args.get(i).and_then(|s| s.parse::<f64>().ok());
    let variants = match (what, number(4), number(5)) {
        ("amalgamation", Some(min_distance), Some(ratio)) => vec![(
            format!("fast + amalgamation ({min_distance} m, {ratio})"),
            Some(Amalgamation {
                min_distance,
                ratio,
                ..Amalgamation::default()
            }),
        )],
        _ => vec![
            ("fast, no amalgamation".to_string(), None),
            (
                "fast + amalgamation (default)".to_string(),
                Some(Amalgamation::default()),
            ),
        ],
    };
    for (label, amalgamation) in variants {
        let wake = WakeSummation::default();
        let (h, t) = run(wake, amalgamation);
        let d = Deviation::between(&h, &reference);
        println!(
            "| {label} | {:.2e} | {:.2e} | {:.3} | {:.4} | {} | {t:.2} | {:.1} |",
            d.force,
            d.moment,
            1e3 * d.position,
            d.heading.to_degrees(),
            h.last().map_or(0, |o| o.n_wake),
            t_direct / t
        );
    }
}
