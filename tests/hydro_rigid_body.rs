//! A solver that keeps a rigid body's influence matrices
//! (`FlowSolver::for_rigid_body`) gives the numbers of the solver that builds
//! them every solve, to round-off, over a plunging and pitching run with a
//! growing wake; and it refuses a body that is not a rigid motion of its own.

use biofish::geometry::{BodyGeometry, NacaSection, RigidShape};
use biofish::hydro::{Flow, FlowParams, FlowSolver, HydroError};

fn motion(t: f64) -> ([f64; 3], [f64; 3]) {
    let w = 2.0;
    (
        [-t, 0.1 * (w * t).sin(), -0.05 + 0.1 * (w * t).cos()],
        [-1.0, 0.1 * w * (w * t).cos(), -0.1 * w * (w * t).sin()],
    )
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn kept_influence_matches_assembled_to_round_off() {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let body = shape.geometry(&[0.0; 3]).unwrap();
    let mut kept = FlowSolver::for_rigid_body(&body).unwrap();
    let mut built = FlowSolver::new();
    let mut flow_kept = Flow::new(FlowParams::default()).unwrap();
    let mut flow_built = flow_kept.clone();
    let dt = 0.05;
    let (mut worst_mu, mut worst_p, mut worst_m) = (0.0_f64, 0.0_f64, 0.0_f64);
    for n in 1..=120 {
        let (q, qd) = motion(n as f64 * dt);
        let geom = shape.geometry(&q).unwrap();
        let a = kept.solve(&flow_kept, &geom, &qd, dt).unwrap();
        let b = built.solve(&flow_built, &geom, &qd, dt).unwrap();
        // Relative to the size of each quantity.
        let scale = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        worst_mu = worst_mu.max(max_diff(&a.potential, &b.potential) / scale(&b.potential));
        worst_p =
            worst_p.max(max_diff(&a.pressure_rest, &b.pressure_rest) / scale(&b.pressure_rest));
        worst_m = worst_m.max((&a.added_mass - &b.added_mass).norm() / b.added_mass.norm());
        kept.advance(&mut flow_kept, &geom, &a, dt).unwrap();
        built.advance(&mut flow_built, &geom, &b, dt).unwrap();
    }
    assert_eq!(flow_kept.n_wake(), 120);
    // Round-off: the matrices of the body frame against those of the moved
    // copy (its nodes carry ~1e-16 of their distance from the origin), carried
    // through 120 steps of wake.
    assert!(worst_mu < 1e-11, "potential {worst_mu:e}");
    assert!(worst_p < 1e-10, "pressure {worst_p:e}");
    assert!(worst_m < 1e-12, "added mass {worst_m:e}");
    let gap = (flow_kept.wake_circulation() - flow_built.wake_circulation()).abs();
    assert!(gap < 1e-12, "{gap:e}");
}

#[test]
fn a_body_that_is_not_a_rigid_motion_is_refused() {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let mut solver = FlowSolver::for_rigid_body(&shape.geometry(&[0.0; 3]).unwrap()).unwrap();
    let flow = Flow::new(FlowParams::default()).unwrap();
    let qd = [-1.0, 0.0, 0.0];
    // A rigid motion is accepted.
    let moved = shape.geometry(&[3.0, -2.0, 0.7]).unwrap();
    solver.solve(&flow, &moved, &qd, 0.01).unwrap();
    let refused =
        |geom: &BodyGeometry, solver: &mut FlowSolver| match solver.solve(&flow, geom, &qd, 0.01) {
            Err(HydroError::Invalid(e)) => assert_eq!(e.name, "geom"),
            other => panic!("accepted: {other:?}"),
        };
    // A thicker section, a longer chord, and another panel count.
    let thick = RigidShape::naca(NacaSection::new(0.15).unwrap(), 1.0, 40, 0.25).unwrap();
    refused(&thick.geometry(&[0.0; 3]).unwrap(), &mut solver);
    let long = RigidShape::naca(NacaSection::naca0012(), 1.2, 40, 0.25).unwrap();
    refused(&long.geometry(&[0.0; 3]).unwrap(), &mut solver);
    let finer = RigidShape::naca(NacaSection::naca0012(), 1.0, 60, 0.25).unwrap();
    refused(&finer.geometry(&[0.0; 3]).unwrap(), &mut solver);
}

/// A self-intersecting body (a figure of eight) is refused when a rigid solver
/// is built for it, as every solve of the rebuilding solver refuses it: a
/// rigid solver checks the crossing once, its solves only the rigid motion.
#[test]
fn a_self_intersecting_rigid_body_is_refused_at_construction() {
    let n = 40;
    let nodes: Vec<nalgebra::Vector2<f64>> = (0..=n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            nalgebra::Vector2::new(0.5 * t.cos(), 0.1 * (2.0 * t).sin())
        })
        .collect();
    let jac = nodes
        .iter()
        .map(|p| {
            vec![
                nalgebra::Vector2::new(1.0, 0.0),
                nalgebra::Vector2::new(0.0, 1.0),
                nalgebra::Vector2::new(-p.y, p.x),
            ]
        })
        .collect();
    let eight = BodyGeometry::from_nodes(nodes, jac, Vec::new()).unwrap();
    let crossing = |r: Result<_, HydroError>| match r {
        Err(HydroError::Invalid(e)) => {
            assert_eq!(e.name, "geom");
            assert!(e.to_string().contains("cross"), "{e}");
        }
        Err(other) => panic!("another error: {other}"),
        Ok(_) => panic!("accepted"),
    };
    crossing(FlowSolver::for_rigid_body(&eight).map(|_| ()));
    let flow = Flow::new(FlowParams::default()).unwrap();
    let qd = [-1.0, 0.0, 0.0];
    crossing(
        FlowSolver::new()
            .solve(&flow, &eight, &qd, 0.01)
            .map(|_| ()),
    );
}
