//! Bad input to the multibody solvers (negative masses, wrong lengths, NaN
//! states, bad prescribed rows) is an error naming the parameter, never a panic.

use biofish::dynamics::{
    forward_dynamics, hybrid_dynamics, inverse_dynamics, mass_matrix, PlanarModel, RigidBody,
    Workspace,
};
use biofish::validation::torque_history;
use biofish::validation::DoublePendulum;
use nalgebra::{DMatrix, DVector, Vector2};

fn body(mass: f64, inertia: f64) -> RigidBody {
    RigidBody {
        mass,
        com: Vector2::new(0.5, 0.0),
        inertia,
    }
}

#[test]
fn invalid_models_name_the_field() {
    let g = Vector2::new(0.0, -9.81);
    let e = PlanarModel::fixed_chain(0.0, &[0.0, 1.0], &[body(-1.0, 0.1), body(1.0, 0.1)], g)
        .unwrap_err();
    assert!(e.to_string().contains("joints.body"), "{e}");
    let e = PlanarModel::fixed_chain(0.0, &[0.0, 1.0], &[body(1.0, 0.1), body(f64::NAN, 0.1)], g)
        .unwrap_err();
    assert!(e.to_string().contains("joints.body"), "{e}");
    let e =
        PlanarModel::fixed_chain(0.0, &[0.0], &[body(1.0, 0.1), body(1.0, 0.1)], g).unwrap_err();
    assert!(e.to_string().contains("offsets"), "{e}");
    let e = PlanarModel::fixed_chain(0.0, &[0.0], &[body(1.0, 0.0)], g).unwrap_err();
    assert!(e.to_string().contains("inertia"), "{e}");
    let e = PlanarModel::fixed_chain(0.0, &[0.0], &[body(1.0, 0.1)], Vector2::new(f64::NAN, 0.0))
        .unwrap_err();
    assert!(e.to_string().contains("gravity"), "{e}");
}

#[test]
fn wrong_lengths_and_nan_states_name_the_argument() {
    let model = DoublePendulum::default().model();
    let mut ws = Workspace::new(&model);
    let e = mass_matrix(&model, &mut ws, &[0.1]).unwrap_err();
    assert!(
        e.to_string().contains("`q`") && e.to_string().contains("expected 2"),
        "{e}"
    );
    let e = inverse_dynamics(
        &model,
        &mut ws,
        &[0.1, 0.2],
        &[f64::NAN, 0.0],
        &[0.0, 0.0],
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("`qd`[0]"), "{e}");
    let e = forward_dynamics(
        &model,
        &mut ws,
        &[0.1, 0.2],
        &[0.0, 0.0],
        &[0.0, f64::INFINITY],
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("`tau`[1]"), "{e}");
    let bad_f = DVector::from_vec(vec![0.0, 0.0, 0.0]);
    let e = forward_dynamics(
        &model,
        &mut ws,
        &[0.1, 0.2],
        &[0.0; 2],
        &[0.0; 2],
        Some(&bad_f),
    )
    .unwrap_err();
    assert!(e.to_string().contains("f_ext"), "{e}");
}

#[test]
fn bad_prescribed_rows_and_extra_mass_are_errors() {
    let model = DoublePendulum::default().model();
    let mut ws = Workspace::new(&model);
    let z = DVector::zeros(2);
    let (q, qd) = ([0.1, 0.2], [0.0, 0.0]);
    let e = hybrid_dynamics(&model, &mut ws, &q, &qd, &[(2, 0.0)], &z, &z, None).unwrap_err();
    assert!(e.to_string().contains("prescribed coordinate 2"), "{e}");
    let e = hybrid_dynamics(
        &model,
        &mut ws,
        &q,
        &qd,
        &[(0, 0.0), (0, 1.0)],
        &z,
        &z,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("listed twice"), "{e}");
    let e = hybrid_dynamics(&model, &mut ws, &q, &qd, &[(0, f64::NAN)], &z, &z, None).unwrap_err();
    assert!(e.to_string().contains("prescribed_qdd"), "{e}");
    let extra = DMatrix::zeros(3, 3);
    let e = hybrid_dynamics(&model, &mut ws, &q, &qd, &[], &z, &z, Some(&extra)).unwrap_err();
    assert!(e.to_string().contains("extra_mass"), "{e}");
    // A negative-definite "added mass" that makes the free block indefinite.
    let extra = DMatrix::from_diagonal_element(2, 2, -100.0);
    let e = hybrid_dynamics(&model, &mut ws, &q, &qd, &[], &z, &z, Some(&extra)).unwrap_err();
    assert!(e.to_string().contains("not positive definite"), "{e}");
}

#[test]
fn validation_case_rejects_bad_steps() {
    let p = DoublePendulum::default();
    assert!(torque_history(&p, 0.0, 3.0)
        .unwrap_err()
        .to_string()
        .contains("`dt`"));
    assert!(torque_history(&p, 0.1, f64::NAN)
        .unwrap_err()
        .to_string()
        .contains("t_end"));
}
