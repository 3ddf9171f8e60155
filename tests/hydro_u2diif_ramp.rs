//! Against U2DIIF (Teng 1987, Fig. 5.8): the lift history of the 8.4 % von
//! Mises section (read from its coordinate file) ramped in pitch about
//! mid-chord from 0 to 0.1 rad over 1.5 c/U.

mod reference_data;

use biofish::validation::{AirfoilCase, AirfoilMotion, AirfoilSample, RigidFoil};
use reference_data::*;

fn case(motion: AirfoilMotion) -> AirfoilCase {
    AirfoilCase {
        motion,
        foil: RigidFoil {
            coordinates: Some(von_mises()),
            panels: 160,
            dt: 0.02,
            duration: 6.1,
            pitch_amplitude: 0.1,
            pivot: 0.5,
            ..RigidFoil::default()
        },
        alpha: if motion == AirfoilMotion::Steady {
            0.1
        } else {
            0.0
        },
        ramp_time: 1.5,
        ..AirfoilCase::default()
    }
}

/// Linear interpolation of the lift of the samples at time t.
fn cl_at(run: &[AirfoilSample], t: f64) -> f64 {
    let i = run.partition_point(|r| r.t < t).clamp(1, run.len() - 1);
    let (a, b) = (&run[i - 1], &run[i]);
    let w = (t - a.t) / (b.t - a.t);
    (1.0 - w) * a.cl + w * b.cl
}

#[test]
fn ramped_von_mises_lift_matches_u2diif() {
    // The digitised ordinate is C_L over the steady lift at the final 0.1 rad
    // (it tends to 1; ubem2d's validation script plots it so).
    let data = read("u2diif-ramp-vonmises", "u2diif_CL.txt");
    let steady = case(AirfoilMotion::Steady).run(|_, _| {}).unwrap()[0].cl;
    let run = case(AirfoilMotion::Ramp).run(|_, _| {}).unwrap();
    let diffs: Vec<f64> = data
        .iter()
        .map(|(t, v)| cl_at(&run, *t) / steady - v)
        .collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
    let worst = diffs.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    let last = data.last().unwrap();
    println!(
        "C_L,ss {steady:.4}; C_L/C_L,ss: rms difference {rms:.4}, worst {worst:.4}; at t = {:.2}: ours {:.4}, U2DIIF {:.4}",
        last.0,
        cl_at(&run, last.0) / steady,
        last.1
    );
    // Measured (160 panels, Δt = 0.02 c/U): rms 0.016, worst 0.030 (ours
    // ahead during the ramp, t < 1.5), 0.0016 at t = 6; with 320 panels and
    // Δt = 0.005: rms 0.011, worst 0.030. Asserted within 2× of that.
    assert!(rms < 0.03, "{rms}");
    assert!(worst < 0.06, "{worst}");
    assert!((cl_at(&run, last.0) / steady - last.1).abs() < 0.01);
    // The steady lift of the 8.4 % section: 2π(1 + 0.77 t/c) α within 1 %.
    let thick = 2.0 * std::f64::consts::PI * (1.0 + 0.77 * 0.084) * 0.1_f64.sin();
    assert!((steady / thick - 1.0).abs() < 0.01, "{steady} vs {thick}");
}
