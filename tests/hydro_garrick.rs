//! Plunging propulsion: mean thrust of pure plunge against Garrick's
//! C_T = π k² h*² (F² + G²), h* = 0.2, k = 0.5 and 1.

use biofish::geometry::NacaSection;
use biofish::validation::theory::{garrick_plunge_thrust, theodorsen};
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use std::f64::consts::PI;

/// Mean thrust and propulsive efficiency over cycles 3 and 4 of a plunge from
/// an impulsive start (64 steps a cycle).
fn mean_thrust(thickness: f64, panels: usize, k: f64, h_star: f64) -> (f64, f64) {
    let period = PI / k;
    let case = AirfoilCase {
        motion: AirfoilMotion::Plunge,
        plunge_amplitude: 0.5 * h_star,
        foil: RigidFoil {
            section: NacaSection::new(thickness).unwrap(),
            panels,
            dt: period / 64.0,
            duration: 4.0 * period,
            reduced_frequency: k,
            ..RigidFoil::default()
        },
        ..AirfoilCase::default()
    };
    let run = case.run(|_, _| {}).unwrap();
    let last: Vec<_> = run.iter().filter(|r| r.t > 2.0 * period + 1e-9).collect();
    let n = last.len() as f64;
    let ct = last.iter().map(|r| r.ct).sum::<f64>() / n;
    let cpow = last.iter().map(|r| r.cpow).sum::<f64>() / n;
    // The power put into the fluid is the heaving power less the useful T·U, so
    // Froude's efficiency T·U / P_heave is ct / (cpow + ct).
    (ct, ct / (cpow + ct))
}

#[test]
fn thin_section_plunge_thrust_is_within_ten_percent_of_garrick() {
    // Measured C_T / Garrick = 1.024 (k = 0.5) and 1.021 (k = 1), 160 panels;
    // efficiency 0.627 / 0.539 against Garrick's 0.636 / 0.558.
    for k in [0.5, 1.0] {
        let (ct, eta) = mean_thrust(0.04, 160, k, 0.2);
        let garrick = garrick_plunge_thrust(k, 0.2);
        let c = theodorsen(k);
        let eta_garrick = c.norm_sqr() / c.re;
        println!("NACA 0004, k = {k}: C_T = {ct:.5}, Garrick {garrick:.5}, ratio {:.3}; efficiency {eta:.3} (Garrick {eta_garrick:.3})", ct / garrick);
        assert!(
            (ct / garrick - 1.0).abs() < 0.10,
            "k = {k}: {}",
            ct / garrick
        );
        assert!(
            (eta / eta_garrick - 1.0).abs() < 0.10,
            "k = {k}: efficiency {eta}"
        );
    }
}

#[test]
fn naca0012_plunge_thrust_ratio_and_its_panel_convergence() {
    // Reported, not tuned: C_T / Garrick at k = 0.5, h* = 0.2 for 40, 80, 160
    // panels (measured 0.976, 0.993, 0.987). An independent Basu–Hancock code
    // (REFERENCES.md) reports 0.64 → 0.73 → 0.76 for 40 → 100 → 200 panels; this
    // Dirichlet formulation resolves the leading-edge suction already at 40 panels,
    // so its ratio is near 1 and changes by < 2 % with panel count. The assertion
    // pins that: within 10 % of Garrick and within 3 % between 80 and 160 panels.
    let garrick = garrick_plunge_thrust(0.5, 0.2);
    let ratios: Vec<f64> = [40, 80, 160]
        .into_iter()
        .map(|n| {
            let (ct, eta) = mean_thrust(0.12, n, 0.5, 0.2);
            println!(
                "NACA 0012, {n} panels: C_T = {ct:.5}, ratio to Garrick {:.3}, efficiency {eta:.3}",
                ct / garrick
            );
            ct / garrick
        })
        .collect();
    assert!(ratios.iter().all(|r| (r - 1.0).abs() < 0.10), "{ratios:?}");
    assert!((ratios[2] / ratios[1] - 1.0).abs() < 0.03, "{ratios:?}");
}
