//! The seed's multibody validations on the double compound pendulum: joint
//! torques from a prescribed motion match the analytic pendulum (its Fig. 6),
//! and forward dynamics driven by those torques reproduces the motion with an
//! error falling at the integrator's order (its Fig. 8).

use biofish::dynamics::Integrator;
use biofish::validation::{prescribed_motion, DoublePendulum};
use biofish::validation::{replay_torques, torque_history};

#[test]
fn torques_from_prescribed_motion_match_the_analytic_pendulum() {
    let p = DoublePendulum::default();
    let rows = torque_history(&p, 0.0025, 3.0).unwrap();
    assert_eq!(rows.len(), 1201);
    let mut worst = 0.0f64;
    for r in &rows {
        let (q, qd, qdd) = prescribed_motion(r[0]);
        let exact = p.torque(&q, &qd, &qdd);
        worst = worst
            .max((r[3] - exact.x).abs())
            .max((r[4] - exact.y).abs());
    }
    // Same physics two ways; only round-off separates them.
    assert!(worst < 1e-9, "{worst}");
    // REFERENCES.md values at t = 0 and 0.7 s (given to 6 decimals).
    assert!((rows[0][3] + 0.257686).abs() < 1e-6 && (rows[0][4] - 0.950738).abs() < 1e-6);
    let r = rows[280];
    assert!((r[0] - 0.7).abs() < 1e-12);
    assert!(
        (r[3] - 4.839791).abs() < 1e-6 && (r[4] - 2.311784).abs() < 1e-6,
        "{r:?}"
    );
}

#[test]
fn forward_dynamics_from_those_torques_reproduces_the_motion_at_the_integrators_order() {
    let p = DoublePendulum::default();
    for integ in Integrator::ALL {
        let errors: Vec<f64> = [0.01, 0.005, 0.0025]
            .iter()
            .map(|&dt| {
                replay_torques(&p, integ, dt, 3.0)
                    .unwrap()
                    .iter()
                    .map(|r| {
                        let (q, _, _) = prescribed_motion(r[0]);
                        (r[1] - q.x).abs().max((r[2] - q.y).abs())
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let order = (errors[1] / errors[2]).log2();
        eprintln!(
            "{:>20}: max angle error {errors:?} rad, order {order:.2}",
            integ.name()
        );
        assert!(
            (order - integ.order() as f64).abs() < 0.3,
            "{}: {order}",
            integ.name()
        );
    }
    // At the seed's Δt = 0.0025 s the default scheme follows to well under 1e-3 rad.
    let rows = replay_torques(&p, Integrator::default(), 0.0025, 3.0).unwrap();
    let last = rows.last().unwrap();
    let (q, _, _) = prescribed_motion(3.0);
    assert!((last[1] - q.x).abs() < 1e-3 && (last[2] - q.y).abs() < 1e-3);
}
