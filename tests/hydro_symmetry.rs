//! A motion symmetric about the chord line (surge and a breathing section at
//! zero incidence) gives zero lift and sheds no circulation.

mod common;

use biofish::hydro::{integrate_loads, Flow, FlowParams, FlowSolver};
use common::DeformingFoil;
use nalgebra::Vector2;

#[test]
fn symmetric_motion_gives_zero_lift() {
    let foil = DeformingFoil::new(0.12, 40);
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let dt = 0.02;
    let w = 3.0;
    let mut max_lift: f64 = 0.0;
    let mut max_drag: f64 = 0.0;
    for step in 1..=200 {
        let t = step as f64 * dt;
        let (s, c) = (w * t).sin_cos();
        let q = [-t + 0.1 * s, 0.0, 0.0, 0.0, 0.2 * s];
        let qd = [-1.0 + 0.1 * w * c, 0.0, 0.0, 0.0, 0.2 * w * c];
        let qdd = [-0.1 * w * w * s, 0.0, 0.0, 0.0, -0.2 * w * w * s];
        let geom = foil.geometry(&q);
        let sol = solver.solve(&flow, &geom, &qd, dt).unwrap();
        let loads =
            integrate_loads(&geom, &sol.pressure(&qdd), &qd, &[], Vector2::zeros()).unwrap();
        max_lift = max_lift.max(loads.force.y.abs());
        max_drag = max_drag.max(loads.force.x.abs());
        assert!(
            sol.gamma_bound.abs() < 1e-12,
            "step {step}: Γ_b = {}",
            sol.gamma_bound
        );
        solver.advance(&mut flow, &geom, &sol, dt).unwrap();
    }
    println!("max |lift| {max_lift:.2e} N/m against max |drag| {max_drag:.2e} N/m");
    // Mirror-image panels give the same numbers up to round-off.
    assert!(max_drag > 1.0, "the surge must load the foil");
    assert!(max_lift < 1e-9 * max_drag, "{max_lift}");
}
