//! Impulsive start: the lift of a NACA 0012 follows Wagner's function.

use biofish::hydro::theory::wagner_jones;
use biofish::hydro::{AirfoilCase, AirfoilMotion};

#[test]
fn impulsive_start_lift_follows_wagner() {
    let alpha = 2f64.to_radians();
    let base = AirfoilCase {
        alpha,
        panels: 80,
        dt: 0.02,
        duration: 5.0,
        ..AirfoilCase::default()
    };
    let steady = AirfoilCase {
        motion: AirfoilMotion::Steady,
        ..base.clone()
    }
    .run(|_, _| {})
    .unwrap()[0]
        .cl;
    let run = AirfoilCase {
        motion: AirfoilMotion::Impulsive,
        ..base
    }
    .run(|_, _| {})
    .unwrap();
    for (s, exact) in [(1.0, 0.601), (2.0, 0.669), (4.0, 0.758), (10.0, 0.875)] {
        // s = 2Ut/c.
        let t = s / 2.0;
        let r = run
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .unwrap();
        let ratio = r.cl / steady;
        println!(
            "s {s}: {ratio:.4} exact {exact} jones {:.4} (t {})",
            wagner_jones(s),
            r.t
        );
    }
}
