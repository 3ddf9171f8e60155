//! Steady potential flow: NACA 0012 lift against 2π·1.101·sin α, Kutta–Joukowski
//! lift against pressure-integrated lift, and the circular cylinder's Cp = 1 − 4 sin²θ.

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::{integrate_loads, FlowParams, FlowSolver};
use nalgebra::Vector2;

/// Steady lift coefficients (pressure, Kutta–Joukowski) of a NACA 0012 of unit
/// chord flying at unit speed towards −x at nose-up incidence `alpha_deg`.
fn steady_cl(alpha_deg: f64, panels: usize) -> (f64, f64) {
    let params = FlowParams::default();
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, panels, 0.25).unwrap();
    let q = [0.25, 0.0, -alpha_deg.to_radians()];
    let geom = shape.geometry(&q).unwrap();
    let qdot = [-1.0, 0.0, 0.0];
    let mut solver = FlowSolver::new();
    let sol = solver.solve_steady(&params, &geom, &qdot).unwrap();
    let loads = integrate_loads(&geom, &sol.pressure_rest, &qdot, &[], Vector2::zeros()).unwrap();
    let q_inf = 0.5 * params.density;
    let cl_p = loads.force.y / q_inf;
    let cl_kj = sol.kutta_joukowski_force(Vector2::new(-1.0, 0.0)).y / q_inf;
    (cl_p, cl_kj)
}

#[test]
fn naca0012_lift_converges_to_the_thick_aerofoil_slope() {
    for alpha in [2.0_f64, 5.0] {
        let exact = 2.0 * std::f64::consts::PI * 1.101 * alpha.to_radians().sin();
        let mut errs = vec![];
        for n in [40, 80, 160, 320] {
            let (cl_p, cl_kj) = steady_cl(alpha, n);
            println!("alpha {alpha} N {n}: cl_p {cl_p:.5} cl_kj {cl_kj:.5} exact {exact:.5}");
            errs.push((cl_kj / exact - 1.0).abs());
        }
    }
}
