//! The pressure split p_rest − ρ Σ Q̈_j φ_j equals unsteady Bernoulli with the
//! full finite-difference ∂φ/∂t to O(Δt); and, as a bookkeeping check, the wake
//! keeps the total circulation at zero to round-off over a deforming run.
//!
//! Kelvin's theorem holds here by construction: each step's shed vortex is
//! defined as minus the change of bound circulation (docs/references.md,
//! "Kelvin's theorem"). The circulation test therefore checks the bookkeeping
//! (no vortex lost, doubled or mis-signed when the wake is advanced), not the
//! physics.

mod common;

use biofish::hydro::{Flow, FlowParams, FlowSolver};
use common::{plunge_pitch_bend as motion, DeformingFoil};

#[test]
fn bookkeeping_total_circulation_stays_zero_to_round_off_over_a_deforming_run() {
    let foil = DeformingFoil::new(0.12, 40);
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let dt = 0.02;
    let mut worst: f64 = 0.0;
    for step in 1..=300 {
        let t = step as f64 * dt;
        let (q, qd, _) = motion(t);
        let geom = foil.geometry(&q);
        let sol = solver.solve(&flow, &geom, &qd, dt).unwrap();
        solver.advance(&mut flow, &geom, &sol, dt).unwrap();
        let total = flow.bound_circulation() + flow.wake_circulation();
        worst = worst.max(total.abs() / flow.max_shed_circulation());
    }
    println!("max |Γ_b + Γ_w| / max |Γ_shed| = {worst:.2e} over 300 steps");
    assert!(
        flow.max_shed_circulation() > 1e-3,
        "the run must shed vorticity"
    );
    assert!(worst < 1e-12, "{worst}");
}

/// max |p_split − p_full| / max |p| at t = 1 for a step `dt`.
fn pressure_split_error(dt: f64) -> f64 {
    let foil = DeformingFoil::new(0.12, 40);
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let steps = (1.0 / dt).round() as usize;
    let mut prev_mu: Vec<f64> = vec![];
    let mut err = 0.0;
    for step in 1..=steps {
        let t = step as f64 * dt;
        let (q, qd, qdd) = motion(t);
        let geom = foil.geometry(&q);
        let sol = solver.solve(&flow, &geom, &qd, dt).unwrap();
        if step == steps {
            let rho = flow.params().density;
            let split = sol.pressure(&qdd);
            let full: Vec<f64> = (0..geom.n_panels())
                .map(|i| {
                    let g = sol.fluid_velocity[i];
                    let dphi = (sol.potential[i] - prev_mu[i]) / dt;
                    -rho * (dphi - sol.surface_velocity[i].dot(&g) + 0.5 * g.norm_squared())
                })
                .collect();
            let scale = full.iter().fold(0.0_f64, |m, p| m.max(p.abs()));
            err = split
                .iter()
                .zip(&full)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
                / scale;
        }
        prev_mu = sol.potential.clone();
        solver.advance(&mut flow, &geom, &sol, dt).unwrap();
    }
    err
}

#[test]
fn added_mass_pressure_split_matches_finite_difference_bernoulli_to_first_order() {
    let e1 = pressure_split_error(0.02);
    let e2 = pressure_split_error(0.01);
    println!(
        "pressure split error: {e1:.3e} (dt 0.02), {e2:.3e} (dt 0.01), ratio {:.2}",
        e1 / e2
    );
    // The two differ only in where Q̈ is taken (at tₙ against the backward
    // difference at tₙ₋½): O(Δt), so halving Δt halves the difference.
    assert!(e1 < 0.05, "{e1}");
    assert!(e1 / e2 > 1.6 && e1 / e2 < 2.5, "{e1} {e2}");
}
