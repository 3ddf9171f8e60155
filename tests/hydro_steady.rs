//! Steady potential flow: NACA 0012 lift against 2π·1.101·sin α with its panel
//! convergence, Kutta–Joukowski against pressure-integrated lift, and the
//! circular cylinder's Cp = 1 − 4 sin²θ.

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::{integrate_loads, FlowParams, FlowSolver};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Steady lift coefficients (pressure, Kutta–Joukowski) of a NACA 0012 of unit
/// chord flying at unit speed towards −x at nose-up incidence `alpha_deg`.
fn steady_cl(alpha_deg: f64, panels: usize) -> (f64, f64) {
    let params = FlowParams::default();
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, panels, 0.25).unwrap();
    let geom = shape
        .geometry(&[0.25, 0.0, -alpha_deg.to_radians()])
        .unwrap();
    let qdot = [-1.0, 0.0, 0.0];
    let sol = FlowSolver::new()
        .solve_steady(&params, &geom, &qdot)
        .unwrap();
    let loads = integrate_loads(&geom, &sol.pressure_rest, &qdot, &[], Vector2::zeros()).unwrap();
    let q_inf = 0.5 * params.density;
    let cl_kj = sol.kutta_joukowski_force(Vector2::new(-1.0, 0.0)).y / q_inf;
    (loads.force.y / q_inf, cl_kj)
}

#[test]
fn naca0012_lift_converges_to_the_thick_aerofoil_slope() {
    for alpha in [2.0_f64, 5.0] {
        let exact = 2.0 * PI * 1.101 * alpha.to_radians().sin();
        let errs: Vec<f64> = [40, 80, 160, 320]
            .into_iter()
            .map(|n| {
                let (cl_p, cl_kj) = steady_cl(alpha, n);
                println!("alpha {alpha}°, {n} panels: Cl pressure {cl_p:.5}, KJ {cl_kj:.5}, formula {exact:.5}");
                (cl_kj - exact) / exact
            })
            .collect();
        // Constant-strength panels converge at first order in 1/N (measured error
        // ratios ≈ 2.1 per doubling: −3.2 %, −1.5 %, −0.7 %, −0.3 %); the trend must
        // hold, and 320 panels are converged to within 1 %.
        for w in errs.windows(2) {
            assert!(w[1].abs() < 0.6 * w[0].abs(), "not converging: {errs:?}");
        }
        assert!(errs[3].abs() < 0.01, "{errs:?}");
    }
}

#[test]
fn kutta_joukowski_lift_agrees_with_pressure_lift() {
    // The two differ by the discretisation error of the surface pressure: ~1 % at
    // 40 panels (measured 1.2 % at 5°), within 0.5 % from 160 panels (0.1 %).
    for (n, tol) in [(40, 0.02), (160, 0.005), (320, 0.005)] {
        let (cl_p, cl_kj) = steady_cl(5.0, n);
        assert!((cl_p / cl_kj - 1.0).abs() < tol, "{n}: {cl_p} vs {cl_kj}");
    }
}

#[test]
fn cylinder_pressure_matches_potential_flow() {
    let params = FlowParams::default();
    let (a, u) = (0.5, 2.0);
    let geom = RigidShape::circle(a, 128)
        .unwrap()
        .geometry(&[0.0, 0.0, 0.0])
        .unwrap();
    let qdot = [-u, 0.0, 0.0];
    let sol = FlowSolver::new()
        .solve_steady(&params, &geom, &qdot)
        .unwrap();
    // A symmetric translation sheds no circulation.
    assert!(sol.gamma_bound.abs() < 1e-12 * u * a);
    let mut worst: f64 = 0.0;
    for (cp, p) in geom.control_points.iter().zip(&sol.pressure_rest) {
        let theta = cp.y.atan2(cp.x);
        let cp_exact = 1.0 - 4.0 * theta.sin().powi(2);
        worst = worst.max((p / (0.5 * params.density * u * u) - cp_exact).abs());
    }
    // "Within 1 %": |ΔCp| < 0.01 of the free-stream dynamic pressure everywhere
    // (measured below; the error is second order in the panel size).
    println!("cylinder, 128 panels: max |ΔCp| = {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
}
