//! Added mass from the Kirchhoff unit potentials: a circle (ρπa² in any
//! direction) and an ellipse of axis ratio 0.12 (ρπb², ρπa², ρπ(a² − b²)²/8),
//! symmetric positive definite.

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::{Flow, FlowParams, FlowSolver};
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn added_mass(shape: &RigidShape, q: [f64; 3]) -> (DMatrix<f64>, f64) {
    let geom = shape.geometry(&q).unwrap();
    let flow = Flow::new(FlowParams::default()).unwrap();
    let sol = FlowSolver::new()
        .solve(&flow, &geom, &[-1.0, 0.0, 0.0], 0.01)
        .unwrap();
    (sol.added_mass, sol.added_mass_asymmetry)
}

#[test]
fn circle_added_mass_is_rho_pi_a_squared_in_every_direction() {
    let rho = FlowParams::default().density;
    let a = 0.3;
    // Placed anywhere and turned by any angle: the added mass is the same.
    let (m, asym) = added_mass(&RigidShape::circle(a, 128).unwrap(), [1.3, -0.4, 0.7]);
    let exact = rho * PI * a * a;
    println!("circle: {m:.6} exact {exact:.6}, asymmetry {asym:.1e}");
    assert!((m[(0, 0)] / exact - 1.0).abs() < 0.01);
    assert!((m[(1, 1)] / exact - 1.0).abs() < 0.01);
    // No coupling between modes, and rotation of a circle moves no fluid.
    assert!(m[(0, 1)].abs() < 1e-3 * exact);
    assert!(m[(2, 2)].abs() < 1e-3 * exact * a * a);
    assert!(m[(0, 2)].abs() < 1e-3 * exact * a && m[(1, 2)].abs() < 1e-3 * exact * a);
    assert!(asym < 0.01);
}

#[test]
fn thin_ellipse_added_mass_matches_every_mode() {
    let rho = FlowParams::default().density;
    let (a, b) = (0.5, 0.06);
    let shape = RigidShape::ellipse(a, b, 200).unwrap();
    let (m, asym) = added_mass(&shape, [0.0, 0.0, 0.0]);
    let exact = [
        rho * PI * b * b,
        rho * PI * a * a,
        rho * PI * (a * a - b * b).powi(2) / 8.0,
    ];
    for i in 0..3 {
        let r = m[(i, i)] / exact[i];
        println!(
            "ellipse mode {i}: {:.6e} / exact {:.6e} = {r:.5}",
            m[(i, i)],
            exact[i]
        );
        assert!((r - 1.0).abs() < 0.01, "mode {i}: ratio {r}");
    }
    assert!(asym < 0.01, "{asym}");
    // The off-diagonal terms vanish by symmetry.
    assert!(m[(0, 1)].abs() < 1e-6 * exact[1] && m[(1, 2)].abs() < 1e-6 * exact[1] * a);
}

#[test]
fn foil_added_mass_is_symmetric_positive_definite() {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.3).unwrap();
    let (m, asym) = added_mass(&shape, [0.2, 0.1, 0.4]);
    assert_eq!(m, m.transpose());
    let eig = m.symmetric_eigen().eigenvalues;
    println!("NACA 0012 added mass eigenvalues {eig}, asymmetry {asym:.1e}");
    assert!(eig.iter().all(|e| *e > 0.0), "{eig}");
    assert!(asym < 0.05);
}
