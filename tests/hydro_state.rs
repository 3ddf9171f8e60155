//! The flow state round-trips bit-exactly through serde_json, and solving
//! leaves it untouched, so a restored run continues identically.

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::{Flow, FlowParams, FlowSolver};

fn step(solver: &mut FlowSolver, flow: &mut Flow, shape: &RigidShape, n: usize) -> f64 {
    let dt = 0.05;
    let t = n as f64 * dt;
    let q = [-t, 0.1 * (2.0 * t).sin(), -0.05];
    let qd = [-1.0, 0.2 * (2.0 * t).cos(), 0.0];
    let geom = shape.geometry(&q).unwrap();
    let sol = solver.solve(flow, &geom, &qd, dt).unwrap();
    solver.advance(flow, &geom, &sol, dt).unwrap();
    sol.pressure_rest.iter().sum()
}

#[test]
fn flow_state_round_trips_bit_exactly_and_continues_identically() {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let mut solver = FlowSolver::new();
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    for n in 1..=30 {
        step(&mut solver, &mut flow, &shape, n);
    }
    let json = serde_json::to_string(&flow).unwrap();
    let mut restored: Flow = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, flow);
    assert_eq!(serde_json::to_string(&restored).unwrap(), json);
    // A fresh solver (scratch only) on the restored state gives the same numbers.
    let mut other = FlowSolver::new();
    for n in 31..=40 {
        let a = step(&mut solver, &mut flow, &shape, n);
        let b = step(&mut other, &mut restored, &shape, n);
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert_eq!(restored, flow);
}

#[test]
fn solve_does_not_mutate_the_flow_and_is_repeatable() {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let mut solver = FlowSolver::new();
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    for n in 1..=10 {
        step(&mut solver, &mut flow, &shape, n);
    }
    let before = flow.clone();
    let geom = shape.geometry(&[-0.55, 0.02, -0.05]).unwrap();
    let a = solver.solve(&flow, &geom, &[-1.0, 0.1, 0.3], 0.05).unwrap();
    let _ = solver.solve(&flow, &geom, &[-1.2, 0.0, 0.0], 0.05).unwrap();
    let b = solver.solve(&flow, &geom, &[-1.0, 0.1, 0.3], 0.05).unwrap();
    assert_eq!(flow, before);
    assert_eq!(a.potential, b.potential);
    assert_eq!(a.pressure_rest, b.pressure_rest);
}
