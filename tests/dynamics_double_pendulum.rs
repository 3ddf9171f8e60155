//! The multibody recursions (CRBA, RNEA, ABA) reproduce the closed-form double
//! compound pendulum and RBDL's planar-chain accelerations to round-off.

use biofish::dynamics::{
    bias_forces, forward_dynamics, inverse_dynamics, mass_matrix, PlanarModel, RigidBody, Workspace,
};
use biofish::validation::DoublePendulum;
use nalgebra::{DVector, Vector2};

/// Round-off of a few O(10) terms; the formulas are exact, so 1e-9 has margin.
const TOL: f64 = 1e-9;

fn states() -> Vec<([f64; 2], [f64; 2], [f64; 2])> {
    vec![
        ([0.3, -0.5], [0.7, -1.1], [0.2, 0.4]),
        ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
        ([1.2, 2.5], [-2.0, 3.0], [1.5, -0.7]),
        ([-2.9, 0.4], [0.1, 5.0], [-3.0, 2.0]),
        ([std::f64::consts::PI, -1.0], [4.0, -4.0], [0.0, 10.0]),
    ]
}

fn pendulums() -> Vec<DoublePendulum> {
    vec![
        DoublePendulum::default(),
        DoublePendulum {
            m1: 2.0,
            l2: 0.5,
            ..DoublePendulum::default()
        },
        DoublePendulum {
            m1: 0.7,
            m2: 3.1,
            l1: 1.4,
            l2: 0.3,
            g: 1.62,
        },
    ]
}

#[test]
fn mass_matrix_matches_the_closed_form_at_several_states() {
    for p in pendulums() {
        let model = p.model();
        let mut ws = Workspace::new(&model);
        for (q, _, _) in states() {
            let m = mass_matrix(&model, &mut ws, &q).unwrap();
            let exact = p.mass_matrix(&Vector2::from(q));
            for i in 0..2 {
                for j in 0..2 {
                    assert!((m[(i, j)] - exact[(i, j)]).abs() < TOL, "{m} vs {exact}");
                }
            }
        }
    }
}

#[test]
fn inverse_dynamics_matches_the_closed_form_torque() {
    for p in pendulums() {
        let model = p.model();
        let mut ws = Workspace::new(&model);
        for (q, qd, qdd) in states() {
            let tau = inverse_dynamics(&model, &mut ws, &q, &qd, &qdd, None).unwrap();
            let exact = p.torque(&q.into(), &qd.into(), &qdd.into());
            assert!((tau[0] - exact.x).abs() < TOL && (tau[1] - exact.y).abs() < TOL);
            // h = τ(q̈ = 0) = c + g.
            let h = bias_forces(&model, &mut ws, &q, &qd).unwrap();
            let hx = p.coriolis(&q.into(), &qd.into()) + p.gravity(&q.into());
            assert!((h[0] - hx.x).abs() < TOL && (h[1] - hx.y).abs() < TOL);
        }
    }
}

#[test]
fn published_pendulum_torques() {
    // REFERENCES.md, given to 6 decimals.
    let q = [0.3, -0.5];
    let qd = [0.7, -1.1];
    let qdd = [0.2, 0.4];
    let cases = [
        (DoublePendulum::default(), [4.112701, -0.804174]),
        (
            DoublePendulum {
                m1: 2.0,
                l2: 0.5,
                ..DoublePendulum::default()
            },
            [5.830167, -0.452087],
        ),
    ];
    for (p, expected) in cases {
        let model = p.model();
        let tau =
            inverse_dynamics(&model, &mut Workspace::new(&model), &q, &qd, &qdd, None).unwrap();
        for i in 0..2 {
            assert!((tau[i] - expected[i]).abs() < 1e-6, "{tau} vs {expected:?}");
        }
    }
    let model = DoublePendulum::default().model();
    let qdd = forward_dynamics(
        &model,
        &mut Workspace::new(&model),
        &q,
        &qd,
        &[0.0; 2],
        None,
    )
    .unwrap();
    assert!(
        (qdd[0] + 7.706988).abs() < 1e-6 && (qdd[1] - 21.128063).abs() < 1e-6,
        "{qdd}"
    );
}

#[test]
fn forward_dynamics_matches_the_closed_form_and_crba() {
    for p in pendulums() {
        let model = p.model();
        let mut ws = Workspace::new(&model);
        for (q, qd, tau) in states() {
            let qdd = forward_dynamics(&model, &mut ws, &q, &qd, &tau, None).unwrap();
            let exact = p.acceleration(&q.into(), &qd.into(), &tau.into());
            assert!((qdd[0] - exact.x).abs() < TOL && (qdd[1] - exact.y).abs() < TOL);
            // The same from CRBA + RNEA: M q̈ = τ − h.
            let m = mass_matrix(&model, &mut ws, &q).unwrap();
            let h = bias_forces(&model, &mut ws, &q, &qd).unwrap();
            let alt = m
                .cholesky()
                .unwrap()
                .solve(&(DVector::from_row_slice(&tau) - h));
            assert!((alt - &qdd).norm() < TOL);
        }
    }
}

/// RBDL's planar chains: unit masses with the centre of mass 1 m along each link,
/// I_zz = 1, joints 1 m apart, q = 0 (links along x), τ = 0, gravity −9.81 ŷ.
fn rbdl_chain(n: usize) -> PlanarModel {
    let body = RigidBody {
        mass: 1.0,
        com: Vector2::new(1.0, 0.0),
        inertia: 1.0,
    };
    let mut offsets = vec![1.0; n];
    offsets[0] = 0.0;
    PlanarModel::fixed_chain(0.0, &offsets, &vec![body; n], Vector2::new(0.0, -9.81)).unwrap()
}

#[test]
fn rbdl_two_and_three_link_chain_accelerations() {
    // Published to 3 and 14 digits respectively.
    let cases: [(usize, &[f64], f64); 2] = [
        (2, &[-5.886, 3.924], 1e-12),
        (
            3,
            &[-6.03692307692308, 3.77307692307692, 1.50923076923077],
            1e-12,
        ),
    ];
    for (n, expected, tol) in cases {
        let model = rbdl_chain(n);
        let zero = vec![0.0; n];
        let qdd = forward_dynamics(
            &model,
            &mut Workspace::new(&model),
            &zero,
            &zero,
            &zero,
            None,
        )
        .unwrap();
        for i in 0..n {
            assert!((qdd[i] - expected[i]).abs() < tol, "{n} links: {qdd}");
        }
    }
}
