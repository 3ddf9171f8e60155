//! A NACA 0012 pitched about its quarter chord and free in plunge (the seed's
//! Fig. 4) follows Theodorsen's free-plunge response in phase and amplitude,
//! and the implicit added-mass coupling stays bounded for a light foil where
//! the seed's lagged explicit scheme diverges.

use biofish::coupling::CouplingScheme;
use biofish::geometry::NacaSection;
use biofish::validation::{FreePlunge, FreePlungeCase, FreePlungeSample, RigidFoil};
use nalgebra::{Complex, Matrix4, Vector4};
use std::f64::consts::PI;

/// The Fig. 4 case (the seed gives no parameters, so they are chosen like its
/// vehicle's): a unit-chord NACA 00TT at unit speed in water, pitched about its
/// quarter chord at k = 0.3 (the vehicle's tail beats at k ≈ 0.2–0.5) with
/// α₀ = 2° (small: the linear regime), mass ratio μ = m/(ρπb²) (the vehicle's
/// body is of order 1–10), 80 panels, `steps` time steps a cycle and `cycles`
/// pitch cycles. The run starts from the linear-theory plunge velocity, which
/// leaves linear theory no drift; the fit removes what remains (the Wagner
/// transient of the impulsive start shifts the mean position).
fn case(thickness: f64, mass_ratio: f64, steps: f64, cycles: f64) -> FreePlungeCase {
    let mut c = FreePlungeCase::default();
    c.foil.section = NacaSection::new(thickness).unwrap();
    let period = 2.0 * PI / c.omega();
    c.mass = mass_ratio * c.foil.flow.density * PI * 0.25;
    c.foil.dt = period / steps;
    c.foil.duration = cycles * period;
    c.initial_velocity = c.linear_initial_velocity();
    c
}

/// Least-squares fit y ≈ A sin ωt + B cos ωt + c₀ + c₁ t over the samples with
/// t > t0; returns the complex amplitude A + iB, so that the periodic part is
/// Im[(A + iB) e^{iωt}] (the mean and the linear drift are removed).
fn harmonic_fit(run: &[FreePlungeSample], omega: f64, t0: f64) -> Complex<f64> {
    let mut n = Matrix4::<f64>::zeros();
    let mut r = Vector4::<f64>::zeros();
    for s in run.iter().filter(|s| s.t > t0) {
        let (sn, cs) = (omega * s.t).sin_cos();
        let phi = Vector4::new(sn, cs, 1.0, s.t - t0);
        n += phi * phi.transpose();
        r += phi * s.y;
    }
    let c = n.lu().solve(&r).expect("the fit basis is independent");
    Complex::new(c[0], c[1])
}

/// Measured periodic response against linear theory: (amplitude ratio
/// |Y_panel| / |Y_Theodorsen|, phase error in degrees), fitted over the last
/// two of four cycles; also checks that the response is periodic by then (the
/// last cycle alone gives the same amplitude within 0.5 %).
fn response(c: &FreePlungeCase, run: &[FreePlungeSample]) -> (f64, f64) {
    let w = c.omega();
    let period = 2.0 * PI / w;
    let two = harmonic_fit(run, w, c.foil.duration - 2.0 * period);
    let one = harmonic_fit(run, w, c.foil.duration - period);
    assert!(
        (one / two - 1.0).norm() < 5e-3,
        "not yet periodic: last cycle {one}, last two {two}"
    );
    let lin = c.linear_amplitude();
    (two.norm() / lin.norm(), (two / lin).arg().to_degrees())
}

#[test]
fn naca0012_free_plunge_matches_theodorsen_phase_and_amplitude() {
    // μ = 4: linear theory gives |Y| = 2.73, the plunge lagging the pitch by
    // 116.9°. Measured (80 panels, 64 steps a cycle): amplitude ratio 1.050,
    // phase error +0.3°. The panel method gives the LARGER displacement: the
    // inviscid lift slope of a 12 % section exceeds the thin plate's 2π by
    // ≈ 1 + 0.77 t/c (1.078 at 80 panels, 1.10 converged; the ratio is 1.056 at
    // 160 panels). The seed reports the opposite (linear theory slightly
    // larger); its Fig. 4 parameters are not given. Tolerances: phase 5° (the
    // seed: "the phase information is matched"), amplitude 0.95–1.10 (thickness
    // up to +9 %, the free curved wake and the discrete wake a few per cent).
    let c = case(0.12, 4.0, 64.0, 4.0);
    let run = c.run().unwrap();
    let (ratio, dphase) = response(&c, &run);
    println!("NACA 0012, μ = 4, k = 0.3: amplitude ratio {ratio:.4}, phase error {dphase:.2}°");
    assert!(dphase.abs() < 5.0, "phase error {dphase}°");
    assert!((0.95..1.10).contains(&ratio), "amplitude ratio {ratio}");
}

#[test]
fn thinner_section_is_closer_to_thin_aerofoil_theory() {
    // The excess over linear theory is the section's thickness: NACA 0004
    // (120 panels) measures 1.026 against NACA 0012's 1.050, phase +0.8°.
    let thin = case(0.04, 4.0, 64.0, 4.0);
    let thin = FreePlungeCase {
        foil: RigidFoil {
            panels: 120,
            ..thin.foil
        },
        ..thin
    };
    let (ratio_thin, dphase_thin) = response(&thin, &thin.run().unwrap());
    let thick = case(0.12, 4.0, 64.0, 4.0);
    let (ratio_thick, _) = response(&thick, &thick.run().unwrap());
    println!(
        "NACA 0004: ratio {ratio_thin:.4}, phase {dphase_thin:.2}°; NACA 0012: {ratio_thick:.4}"
    );
    assert!(dphase_thin.abs() < 5.0, "phase error {dphase_thin}°");
    assert!(
        (ratio_thin - 1.0).abs() < 0.05,
        "NACA 0004 ratio {ratio_thin}"
    );
    assert!(
        ratio_thin < ratio_thick,
        "NACA 0004 {ratio_thin} vs NACA 0012 {ratio_thick}"
    );
}

#[test]
fn free_plunge_response_converges_as_the_step_halves() {
    // 64 → 128 steps a cycle: amplitude ratio 1.0498 → 1.0423, phase
    // +0.29° → +0.17°. The change bounds the time-discretisation error of the
    // 64-step runs above.
    let coarse = case(0.12, 4.0, 64.0, 4.0);
    let fine = case(0.12, 4.0, 128.0, 4.0);
    let (r0, p0) = response(&coarse, &coarse.run().unwrap());
    let (r1, p1) = response(&fine, &fine.run().unwrap());
    println!("64 steps: {r0:.4}, {p0:.2}°; 128 steps: {r1:.4}, {p1:.2}°");
    assert!((r0 - r1).abs() < 0.015, "amplitude {r0} vs {r1}");
    assert!((p0 - p1).abs() < 1.0, "phase {p0}° vs {p1}°");
}

#[test]
fn light_foil_stays_bounded_with_implicit_added_mass() {
    // μ = 0.1: the added mass (M_a,yy = 0.9985 ρπb² at 80 panels) is ten times
    // the foil's. The implicit scheme still follows linear theory (measured
    // ratio 1.011, phase −0.2°; Theodorsen: |Y| = 3.59, lag 75.0°) and stays
    // within 2.5 × the linear amplitude (measured peak 1.98 ×: the amplitude
    // plus the offset the impulsive start's Wagner transient leaves).
    let c = case(0.12, 0.1, 64.0, 4.0);
    let run = c.run().unwrap();
    let (ratio, dphase) = response(&c, &run);
    let bound = 2.5 * c.linear_amplitude().norm();
    let peak = run.iter().map(|s| s.y.abs()).fold(0.0, f64::max);
    println!("μ = 0.1 implicit: ratio {ratio:.4}, phase {dphase:.2}°, peak |y| {peak:.4} (bound {bound:.4})");
    assert!(peak < bound, "peak |y| {peak} above {bound}");
    assert!(dphase.abs() < 5.0, "phase error {dphase}°");
    assert!((0.95..1.10).contains(&ratio), "amplitude ratio {ratio}");
}

#[test]
fn light_foil_diverges_with_the_lagged_explicit_scheme() {
    // The seed's scheme: the added-mass force of step n acts in step n+1, so an
    // acceleration error is multiplied by about −M_a,yy/m = −10 each step (more
    // with the explicit circulatory force). Measured: ÿ = 0.59, −8.2, 127,
    // −1.1e4, 4.1e6, … until the panelled body becomes invalid at step 9.
    let mut c = case(0.12, 0.1, 64.0, 1.0);
    let implicit_peak = {
        let mut sim = FreePlunge::new(c.clone()).unwrap();
        (0..10)
            .map(|_| sim.step().unwrap().ay.abs())
            .fold(0.0, f64::max)
    };
    c.scheme = CouplingScheme::Explicit;
    c.corrector_solves = 1;
    let mut sim = FreePlunge::new(c.clone()).unwrap();
    let mut acc = Vec::new();
    for _ in 0..10 {
        match sim.step() {
            Ok(s) => acc.push(s.ay),
            Err(_) => break, // the diverged state is no longer a valid body
        }
    }
    println!("explicit ÿ: {acc:?}; implicit peak |ÿ| {implicit_peak:.3}");
    assert!(acc.len() >= 6, "stopped after {} steps", acc.len());
    for w in acc[1..6].windows(2) {
        let gain = w[1] / w[0];
        assert!(gain < -5.0, "step gain {gain} (expected ≈ −M_a/m = −10)");
    }
    let peak = acc.iter().map(|a| a.abs()).fold(0.0, f64::max);
    assert!(peak > 1e3 * implicit_peak, "explicit peak {peak}");
}

#[test]
fn lagged_explicit_scheme_agrees_for_a_heavy_foil() {
    // μ = 4: the lag multiplies errors by −M_a/m ≈ −0.25, so the seed's scheme
    // converges to about the implicit result: measured amplitude ratio 1.034
    // against 1.050, phase +1.1° against +0.3° (its lag is a first-order error
    // in Δt; tolerance 3 % and 2°). The divergence above is the mass ratio.
    let implicit = case(0.12, 4.0, 64.0, 4.0);
    let explicit = FreePlungeCase {
        scheme: CouplingScheme::Explicit,
        corrector_solves: 1,
        ..implicit.clone()
    };
    let (ri, pi) = response(&implicit, &implicit.run().unwrap());
    let (re, pe) = response(&explicit, &explicit.run().unwrap());
    println!("μ = 4: implicit {ri:.4}, {pi:.2}°; explicit {re:.4}, {pe:.2}°");
    assert!((ri - re).abs() < 0.03, "amplitude {ri} vs {re}");
    assert!((pi - pe).abs() < 2.0, "phase {pi}° vs {pe}°");
}
