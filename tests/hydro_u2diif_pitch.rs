//! Against U2DIIF (Teng 1987) and Theodorsen: the lift, leading-edge moment
//! and thrust of the 8.4 % von Mises section (read from its coordinate file)
//! pitching about its leading edge, α = 0.01 sin ωt, k = 10.

mod reference_data;

use biofish::validation::theory::{pitch_lift, theodorsen};
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use nalgebra::Complex;
use reference_data::*;
use std::f64::consts::PI;

const SET: &str = "u2diif-pitch-vonmises";
const K: f64 = 10.0;
const AMPLITUDE: f64 = 0.01;

/// Theodorsen's moment about the pivot a (half chords behind mid-chord),
/// nose-up positive, per α₀ of α = α₀ e^{iωt}, on ½ρU²c²:
/// C_M/α₀ = (π/2)[(⅛ + a²)k² − ik(½ − a)] + π(a + ½) C(k) (1 + ik(½ − a))
/// (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, Eq. 5-311, with h = 0).
fn pitch_moment(k: f64, a: f64) -> Complex<f64> {
    let i = Complex::<f64>::i();
    0.5 * PI * ((0.125 + a * a) * k * k - i * k * (0.5 - a))
        + PI * (a + 0.5) * theodorsen(k) * (1.0 + i * k * (0.5 - a))
}

#[test]
fn pitching_von_mises_against_u2diif_and_theodorsen() {
    let period = PI / K;
    let run = AirfoilCase {
        motion: AirfoilMotion::Pitch,
        foil: RigidFoil {
            coordinates: Some(von_mises()),
            panels: 120,
            dt: period / 64.0,
            duration: 3.0 * period,
            pitch_amplitude: AMPLITUDE,
            pivot: 0.0,
            reduced_frequency: K,
            ..RigidFoil::default()
        },
        ..AirfoilCase::default()
    }
    .run(|_, _| {})
    .unwrap();
    // The third cycle, as the digitised U2DIIF curves (t/T from 2 to 3).
    let (_, cl) = fit_cycle(&run, period, 2.0, |s| s.cl);
    let (_, cm) = fit_cycle(&run, period, 2.0, cm_leading_edge);
    let (ct, _) = fit_cycle(&run, period, 2.0, |s| s.ct);
    let (_, cl_u) = harmonic(&read(SET, "u2diif_CL.txt"));
    let (_, cm_u) = harmonic(&read(SET, "u2diif_CM.txt"));
    let cd = read(SET, "u2diif_100CD.txt");
    let (cd_u, _) = harmonic(&cd.iter().map(|(t, v)| (*t, v / 100.0)).collect::<Vec<_>>());
    let ct_u = -cd_u;
    // The power series of theory.rs at k = 10 (beyond the range it documents):
    // C(10) = 0.500618 − 0.012447i by quadrature of the Bessel integrals.
    assert!((theodorsen(K) - Complex::new(0.500618, -0.012447)).norm() < 1e-5);
    // α = α₀ sin 2πτ has the complex amplitude −iα₀ in the fit's convention.
    let alpha = Complex::new(0.0, -AMPLITUDE);
    let (cl_t, cm_t) = (pitch_lift(K, -1.0) * alpha, pitch_moment(K, -1.0) * alpha);
    println!(
        "C_L: ours {:.4} at {:.1}°, U2DIIF {:.4} at {:.1}°, Theodorsen {:.4} at {:.1}° (phases against α)",
        cl.norm(),
        phase_deg(cl, alpha),
        cl_u.norm(),
        phase_deg(cl_u, alpha),
        cl_t.norm(),
        phase_deg(cl_t, alpha)
    );
    println!(
        "C_M,LE: ours {:.4} at {:.1}°, U2DIIF {:.4} at {:.1}°, Theodorsen {:.4} at {:.1}°",
        cm.norm(),
        phase_deg(cm, alpha),
        cm_u.norm(),
        phase_deg(cm_u, alpha),
        cm_t.norm(),
        phase_deg(cm_t, alpha)
    );
    println!("mean C_T: ours {ct:.5}, U2DIIF {ct_u:.5}");
    // Theodorsen's thin plate: thickness (8.4 %) changes the added mass that
    // dominates at k = 10 by ~1 % (an ellipse's m_θθ ∝ (a² − b²)²), so the
    // section should follow it closely. Measured (120 panels, T/64): |C_L|
    // −2.2 %, |C_M| −2.4 %, phases within 0.2°; asserted within 5 % and 2°.
    assert!((cl.norm() / cl_t.norm() - 1.0).abs() < 0.05);
    assert!((cm.norm() / cm_t.norm() - 1.0).abs() < 0.05);
    assert!(phase_deg(cl, cl_t).abs() < 2.0 && phase_deg(cm, cm_t).abs() < 2.0);
    // U2DIIF sits well below both (its curves are digitised with noise of a
    // few per cent, far less than the gap). Measured, converged to < 1 % in
    // panels (80 → 320) and step (T/64 → T/256), see docs/validation.md:
    // |C_L| +14.3…16.0 %, |C_M| +21.2…23.6 %, both 11–12° ahead, mean thrust
    // +28…30 % (here, 120 panels and T/64: +15.1 %, +22.3 %, 10.9°, +29.0 %).
    // Asserted: the gap within ±5 points and ±4°, so a change either way shows.
    let ratio = |a: f64, b: f64| a / b - 1.0;
    assert!((ratio(cl.norm(), cl_u.norm()) - 0.145).abs() < 0.05);
    assert!((ratio(cm.norm(), cm_u.norm()) - 0.215).abs() < 0.05);
    assert!((phase_deg(cl, cl_u) - 11.5).abs() < 4.0);
    assert!((phase_deg(cm, cm_u) - 11.5).abs() < 4.0);
    assert!(ct > 0.0 && (ratio(ct, ct_u) - 0.29).abs() < 0.08);
}
