//! The seed's two multibody validations on the double compound pendulum
//! (its Figs. 6 and 8), shared by the tests and `biofish validate pendulum`.
//!
//! 1. Prescribed motion → joint torques: q1 = 0.5 sin 2t, q2 = 0.8 sin(2t + 0.3)
//!    (m = L = 1, g = 9.81), torques by RNEA on the 2-link chain; the closed form
//!    of [`DoublePendulum::torque`] checks them.
//! 2. Torques → angles: forward dynamics driven by those torques from the same
//!    initial state reproduces the prescribed history; the error falls at the
//!    integrator's order.
//!
//! ## Reference
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Figs. 6 and 8 and the text around them.

use nalgebra::DVector;

use super::pendulum::{prescribed_motion, DoublePendulum};
use crate::check;
use crate::dynamics::{forward_dynamics, inverse_dynamics, DynamicsError, Integrator, Workspace};

/// One row `t, q1, q2, τ1, τ2`.
pub type TorqueRow = [f64; 5];
/// One row `t, q1, q2`.
pub type AngleRow = [f64; 3];

/// Number of steps of `dt` in `[0, t_end]` (rounded; `t_end` must be a whole
/// number of steps within 1e-9).
fn steps(dt: f64, t_end: f64) -> Result<usize, DynamicsError> {
    check::positive("dt", dt)?;
    check::at_least("t_end", t_end, dt)?;
    Ok((t_end / dt).round() as usize)
}

/// RNEA torques of the prescribed motion at time `t`.
pub fn prescribed_torques(
    pendulum: &DoublePendulum,
    ws: &mut Workspace,
    t: f64,
) -> Result<[f64; 2], DynamicsError> {
    let (q, qd, qdd) = prescribed_motion(t);
    let tau = inverse_dynamics(
        &pendulum.model(),
        ws,
        q.as_slice(),
        qd.as_slice(),
        qdd.as_slice(),
        None,
    )?;
    Ok([tau[0], tau[1]])
}

/// Validation 1: `t, q1, q2, τ1, τ2` every `dt` on `[0, t_end]`.
pub fn torque_history(
    pendulum: &DoublePendulum,
    dt: f64,
    t_end: f64,
) -> Result<Vec<TorqueRow>, DynamicsError> {
    let n = steps(dt, t_end)?;
    let mut ws = Workspace::new(&pendulum.model());
    (0..=n)
        .map(|k| {
            let t = k as f64 * dt;
            let (q, _, _) = prescribed_motion(t);
            let tau = prescribed_torques(pendulum, &mut ws, t)?;
            Ok([t, q.x, q.y, tau[0], tau[1]])
        })
        .collect()
}

/// Validation 2: forward dynamics driven by the prescribed-motion torques
/// (evaluated by RNEA at every integrator stage time) from the prescribed
/// initial state; `t, q1, q2` every `dt`.
pub fn replay_torques(
    pendulum: &DoublePendulum,
    integrator: Integrator,
    dt: f64,
    t_end: f64,
) -> Result<Vec<AngleRow>, DynamicsError> {
    let n = steps(dt, t_end)?;
    let model = pendulum.model();
    let mut ws = Workspace::new(&model);
    let mut torque_ws = Workspace::new(&model);
    let (q0, qd0, _) = prescribed_motion(0.0);
    let mut q = DVector::from_column_slice(q0.as_slice());
    let mut qd = DVector::from_column_slice(qd0.as_slice());
    let mut rows = Vec::with_capacity(n + 1);
    rows.push([0.0, q[0], q[1]]);
    for k in 0..n {
        (q, qd) = integrator.step(k as f64 * dt, dt, &q, &qd, |s| {
            let tau = prescribed_torques(pendulum, &mut torque_ws, s.t)?;
            forward_dynamics(&model, &mut ws, s.q.as_slice(), s.qd.as_slice(), &tau, None)
        })?;
        rows.push([(k + 1) as f64 * dt, q[0], q[1]]);
    }
    Ok(rows)
}
