//! Panel and time-step convergence of our numbers where they differ from
//! U2DIIF by more than its digitisation noise: the mean thrust of the plunging
//! NACA 0015 and the loads of the pitching von Mises section.
//!
//! A study, not a quick check (a few minutes in release): run with
//! `cargo test --release --test validation_convergence -- --ignored --nocapture --test-threads 1`.
//! It prints the tables of docs/validation.md and asserts that the finest two
//! resolutions agree, so the converged side is ours.

mod reference_data;

use biofish::geometry::NacaSection;
use biofish::hydro::FlowParams;
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use reference_data::*;
use std::f64::consts::PI;

/// The mean of `f` over the digitised cycle of a U2DIIF file, scaled by 1/`scale`.
fn u2diif_mean(set: &str, file: &str, scale: f64) -> f64 {
    let points: Vec<_> = read(set, file)
        .iter()
        .map(|(t, v)| (*t, v / scale))
        .collect();
    harmonic(&points).0
}

/// Relative change from `a` to `b`, per cent.
fn pct(b: f64, a: f64) -> f64 {
    100.0 * (b / a - 1.0)
}

#[test]
#[ignore = "a convergence study of several minutes; see the module docs"]
fn plunging_naca0015_mean_thrust_converges() {
    let k = 2.15;
    let period = PI / k;
    let ct_u = -u2diif_mean("u2diif-plunge-naca0015", "u2diif_50CD.txt", 50.0);
    let thrust = |panels: usize, per_period: f64, core: f64, cycles: f64| {
        let run = AirfoilCase {
            motion: AirfoilMotion::Plunge,
            foil: RigidFoil {
                section: NacaSection::new(0.15).unwrap(),
                panels,
                dt: period / per_period,
                duration: cycles * period,
                reduced_frequency: k,
                flow: FlowParams {
                    core_radius: core,
                    ..FlowParams::default()
                },
                ..RigidFoil::default()
            },
            plunge_amplitude: -0.018,
            ..AirfoilCase::default()
        }
        .run(|_, _| {})
        .unwrap();
        let ct = fit_cycle(&run, period, cycles - 1.0, |s| s.ct).0;
        println!(
            "| {panels} | T/{per_period} | {core} c | {} | {ct:.5} | {:+.1} % |",
            cycles as usize,
            pct(ct, ct_u)
        );
        ct
    };
    println!("U2DIIF mean C_T {ct_u:.5}\n");
    println!(
        "| panels | Δt | core | cycle | mean C_T | against U2DIIF |\n|---|---|---|---|---|---|"
    );
    let panels: Vec<f64> = [40, 80, 160, 320, 640]
        .iter()
        .map(|&n| thrust(n, 64.0, 0.02, 3.0))
        .collect();
    let steps: Vec<f64> = [32.0, 128.0, 256.0]
        .iter()
        .map(|&p| thrust(160, p, 0.02, 3.0))
        .collect();
    let core = [thrust(160, 64.0, 0.01, 3.0), thrust(160, 64.0, 0.04, 3.0)];
    let fourth = thrust(160, 64.0, 0.02, 4.0);
    // Converged: 320 → 640 panels and T/128 → T/256 change it by < 1 %, and
    // the wake core and the cycle by < 3 %; all stay > 20 % above U2DIIF.
    assert!(pct(panels[4], panels[3]).abs() < 1.0);
    assert!(pct(steps[2], steps[1]).abs() < 1.0);
    for c in core.iter().chain([&fourth]) {
        assert!(pct(*c, panels[2]).abs() < 3.0);
    }
    for c in panels[1..].iter().chain(&steps).chain(&core) {
        assert!(pct(*c, ct_u) > 20.0);
    }
}

#[test]
#[ignore = "a convergence study of several minutes; see the module docs"]
fn pitching_von_mises_loads_converge() {
    let k = 10.0;
    let period = PI / k;
    let set = "u2diif-pitch-vonmises";
    let (_, cl_u) = harmonic(&read(set, "u2diif_CL.txt"));
    let (_, cm_u) = harmonic(&read(set, "u2diif_CM.txt"));
    let ct_u = -u2diif_mean(set, "u2diif_100CD.txt", 100.0);
    let loads = |panels: usize, per_period: f64| {
        let run = AirfoilCase {
            motion: AirfoilMotion::Pitch,
            foil: RigidFoil {
                coordinates: Some(von_mises()),
                panels,
                dt: period / per_period,
                duration: 3.0 * period,
                pitch_amplitude: 0.01,
                pivot: 0.0,
                reduced_frequency: k,
                ..RigidFoil::default()
            },
            ..AirfoilCase::default()
        }
        .run(|_, _| {})
        .unwrap();
        let cl = fit_cycle(&run, period, 2.0, |s| s.cl).1;
        let cm = fit_cycle(&run, period, 2.0, cm_leading_edge).1;
        let ct = fit_cycle(&run, period, 2.0, |s| s.ct).0;
        println!(
            "| {panels} | T/{per_period} | {:.4} ({:+.1} %, {:+.1}°) | {:.4} ({:+.1} %, {:+.1}°) | {ct:.5} ({:+.1} %) |",
            cl.norm(),
            pct(cl.norm(), cl_u.norm()),
            phase_deg(cl, cl_u),
            cm.norm(),
            pct(cm.norm(), cm_u.norm()),
            phase_deg(cm, cm_u),
            pct(ct, ct_u)
        );
        (cl.norm(), cm.norm(), ct)
    };
    println!(
        "U2DIIF |C_L| {:.4}, |C_M,LE| {:.4}, mean C_T {ct_u:.5}\n",
        cl_u.norm(),
        cm_u.norm()
    );
    println!(
        "| panels | Δt | abs C_L (against U2DIIF) | abs C_M,LE | mean C_T |\n|---|---|---|---|---|"
    );
    let runs: Vec<_> = [
        (80, 64.0),
        (160, 64.0),
        (320, 64.0),
        (160, 128.0),
        (160, 256.0),
    ]
    .iter()
    .map(|&(n, p)| loads(n, p))
    .collect();
    // 160 → 320 panels and T/128 → T/256 change each by < 1 %.
    for (a, b) in [(1, 2), (3, 4)] {
        let (x, y) = (runs[a], runs[b]);
        assert!(
            pct(y.0, x.0).abs() < 1.0 && pct(y.1, x.1).abs() < 1.0 && pct(y.2, x.2).abs() < 1.0
        );
    }
}
