//! Impulsive start: the lift of a thin section follows Wagner's function; a
//! 12 % section lags it by the documented thickness effect.

use biofish::geometry::NacaSection;
use biofish::validation::theory::wagner_jones;
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};

/// Cl(s)/Cl(∞) at s = 2Ut/c for s = 1, 2, 4, 10, with Cl(∞) from the steady solve.
fn wagner_ratios(thickness: f64, panels: usize) -> Vec<f64> {
    let base = AirfoilCase {
        alpha: 2f64.to_radians(),
        foil: RigidFoil {
            section: NacaSection::new(thickness).unwrap(),
            panels,
            // Δt = 0.02 c/U: Δs = 0.04; halving it changes the ratios by < 0.2 %.
            dt: 0.02,
            duration: 5.0,
            ..RigidFoil::default()
        },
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
    [1.0, 2.0, 4.0, 10.0]
        .iter()
        .map(|s| {
            let t = s / 2.0;
            let r = run
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .unwrap();
            assert!((r.t - t).abs() < 1e-9);
            r.cl / steady
        })
        .collect()
}

const EXACT: [f64; 4] = [0.601, 0.669, 0.758, 0.875];

#[test]
fn thin_section_lift_follows_wagner_within_five_percent() {
    let r = wagner_ratios(0.04, 160);
    for (i, (got, exact)) in r.iter().zip(EXACT).enumerate() {
        println!(
            "NACA 0004, s = {}: {got:.4} (Wagner {exact}, Jones {:.4})",
            [1, 2, 4, 10][i],
            wagner_jones([1.0, 2.0, 4.0, 10.0][i])
        );
        // Measured within 1 %: the discrete start (the first shed sheet spans one
        // step) and the 4 % thickness account for it.
        assert!(
            (got / exact - 1.0).abs() < 0.05,
            "s index {i}: {got} vs {exact}"
        );
    }
}

#[test]
fn thick_section_lift_lags_wagner_by_the_thickness_effect() {
    let r = wagner_ratios(0.12, 80);
    for (i, (got, exact)) in r.iter().zip(EXACT).enumerate() {
        println!(
            "NACA 0012, s = {}: {got:.4} (Wagner {exact})",
            [1, 2, 4, 10][i]
        );
    }
    // A 12 % section builds up its circulation more slowly than the flat plate:
    // measured −6.2 %, −4.9 %, −3.6 %, −1.9 % at s = 1, 2, 4, 10 (unchanged by
    // halving Δt; 40 → 160 panels moves them by < 1.5 %). The thin section above
    // shows the solver itself follows Wagner; here the ratio must stay below
    // Wagner at every s, approach it as s grows, and be within 8 %, 6 %, 5 %, 3 %.
    for (i, tol) in [0.08, 0.06, 0.05, 0.03].iter().enumerate() {
        let rel = r[i] / EXACT[i] - 1.0;
        assert!(rel < 0.0 && rel > -tol, "s index {i}: {rel}");
    }
    for i in 1..4 {
        assert!(r[i] / EXACT[i] > r[i - 1] / EXACT[i - 1]);
    }
}
