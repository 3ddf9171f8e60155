//! Harmonic plunge: lift amplitude and phase follow Theodorsen's function,
//! C_L/h* = 2πik C(k) − πk², and of harmonic pitch about the quarter chord,
//! once the response is periodic.

use biofish::geometry::NacaSection;
use biofish::validation::theory::{pitch_lift, plunge_lift};
use biofish::validation::{AirfoilCase, AirfoilMotion, AirfoilSample, RigidFoil};
use nalgebra::Complex;
use std::f64::consts::PI;

/// Plunge of a unit-chord foil at unit speed: y = H sin ωt, so the downward
/// plunge of Theodorsen's convention is h = −H sin ωt = Re[i H e^{iωt}].
pub fn plunge(
    thickness: f64,
    panels: usize,
    k: f64,
    h_star: f64,
    steps_per_cycle: f64,
    cycles: f64,
) -> (AirfoilCase, Vec<AirfoilSample>) {
    let period = PI / k;
    let case = AirfoilCase {
        motion: AirfoilMotion::Plunge,
        plunge_amplitude: 0.5 * h_star,
        foil: RigidFoil {
            section: NacaSection::new(thickness).unwrap(),
            panels,
            dt: period / steps_per_cycle,
            duration: cycles * period,
            reduced_frequency: k,
            ..RigidFoil::default()
        },
        ..AirfoilCase::default()
    };
    let run = case.run(|_, _| {}).unwrap();
    (case, run)
}

/// The complex lift per complex h* = i h*, fitted over the last cycle.
fn lift_response(case: &AirfoilCase, run: &[AirfoilSample], h_star: f64) -> Complex<f64> {
    let w = case.omega();
    let t0 = case.foil.duration - 2.0 * PI / w;
    let last: Vec<_> = run.iter().filter(|r| r.t > t0 + 1e-9).collect();
    let n = last.len() as f64;
    let a = 2.0 / n * last.iter().map(|r| r.cl * (w * r.t).cos()).sum::<f64>();
    let b = 2.0 / n * last.iter().map(|r| r.cl * (w * r.t).sin()).sum::<f64>();
    // C_L = a cos ωt + b sin ωt = Re[(a − ib) e^{iωt}].
    Complex::new(a, -b) / Complex::new(0.0, h_star)
}

#[test]
fn plunge_lift_follows_theodorsen_at_k_0_1_0_5_and_1() {
    // h* = 0.02: small amplitude (linear); 64 steps a cycle; 3 cycles at k = 0.1
    // and 4 otherwise, the last one fitted (the start transient has decayed to
    // well under 1 % by then). NACA 0004 is the thin section thin-plate theory
    // describes; measured ratios 1.030 / 1.042 / 1.032 and phase errors within
    // 1°, the excess being the 4 % section's larger lift slope (≈ 1 + 0.77 t/c).
    for (k, cycles) in [(0.1, 3.0), (0.5, 4.0), (1.0, 4.0)] {
        let h_star = 0.02;
        let (case, run) = plunge(0.04, 120, k, h_star, 64.0, cycles);
        let got = lift_response(&case, &run, h_star);
        let theory = plunge_lift(k);
        let ratio = got.norm() / theory.norm();
        let dphase = (got / theory).arg().to_degrees();
        println!("k = {k}: |C_L|/h* = {:.4} (Theodorsen {:.4}, ratio {ratio:.4}), phase {:.2}° (Theodorsen {:.2}°)",
            got.norm(), theory.norm(), got.arg().to_degrees(), theory.arg().to_degrees());
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "k = {k}: amplitude ratio {ratio}"
        );
        assert!(dphase.abs() < 5.0, "k = {k}: phase error {dphase}°");
    }
}

#[test]
fn naca0012_plunge_lift_amplitude_and_phase() {
    // Reported for the 12 % section, which thin-plate theory covers less well:
    // measured ratios 1.070 (k = 0.1, its steady lift slope at 80 panels is
    // 1.078 × 2π), 1.032 (0.5), 0.998 (1.0); phases within 2.5°.
    for (k, cycles, tol) in [(0.1, 3.0, 0.09), (0.5, 4.0, 0.05), (1.0, 4.0, 0.05)] {
        let h_star = 0.02;
        let (case, run) = plunge(0.12, 80, k, h_star, 64.0, cycles);
        let got = lift_response(&case, &run, h_star);
        let theory = plunge_lift(k);
        let ratio = got.norm() / theory.norm();
        let dphase = (got / theory).arg().to_degrees();
        println!("NACA 0012, k = {k}: amplitude ratio {ratio:.4}, phase error {dphase:.2}°");
        assert!((ratio - 1.0).abs() < tol, "k = {k}: {ratio}");
        assert!(dphase.abs() < 5.0, "k = {k}: {dphase}°");
    }
}

#[test]
fn pitch_lift_about_the_quarter_chord_follows_theodorsen() {
    // α = 1° sin ωt about x/c = 0.25 (a = −½), NACA 0004, 120 panels, 160 steps a
    // cycle, 4 cycles, the last fitted. Measured amplitude ratios 1.036 (k = 0.5)
    // and 1.029 (k = 1), phase errors −0.5° and −1.0°. Pitch converges more
    // slowly in Δt than plunge: at k = 0.5 the ratio is 1.051 with 64 steps a
    // cycle, 1.036 with 160, 1.030 with 314.
    for k in [0.5, 1.0] {
        let period = PI / k;
        let amp = 1f64.to_radians();
        let case = AirfoilCase {
            motion: AirfoilMotion::Pitch,
            foil: RigidFoil {
                section: NacaSection::new(0.04).unwrap(),
                panels: 120,
                dt: period / 160.0,
                duration: 4.0 * period,
                pitch_amplitude: amp,
                pivot: 0.25,
                reduced_frequency: k,
                ..RigidFoil::default()
            },
            ..AirfoilCase::default()
        };
        let run = case.run(|_, _| {}).unwrap();
        // α = P sin ωt = Re[−iP e^{iωt}]; reuse the plunge fit with h* → −P.
        let got = lift_response(&case, &run, -amp);
        let theory = pitch_lift(k, -0.5);
        let ratio = got.norm() / theory.norm();
        let dphase = (got / theory).arg().to_degrees();
        println!(
            "pitch k = {k}: |C_L|/α₀ = {:.4} (Theodorsen {:.4}), phase error {dphase:.2}°",
            got.norm(),
            theory.norm()
        );
        assert!((ratio - 1.0).abs() < 0.05, "k = {k}: {ratio}");
        assert!(dphase.abs() < 5.0, "k = {k}: {dphase}°");
    }
}
