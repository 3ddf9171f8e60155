//! Inverse dynamics by the recursive Newton–Euler algorithm (RNEA).
//!
//! Outward pass: body velocities `v_k = v_(k−1) + S_k q̇_k` and accelerations
//! `a_k = a_(k−1) + S_k q̈_k + v_k ×ₘ S_k q̇_k`, the root accelerating at `−g`
//! so that gravity needs no separate term. Inward pass: body forces
//! `f_k = I_k a_k + v_k ×f I_k v_k`, accumulated toward the root, projected on
//! each joint axis `τ_k = S_kᵀ f_k`. This is the seed's Featherstone recursion
//! (Eqs. 8–10, 16–21) written in world-frame planar vectors: its Q_i of Eq. 21
//! is `τ_k` of a revolute joint, the moment about the joint point.
//!
//! ## Reference
//! R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, §5.3.
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Eqs. 8–21.

use nalgebra::DVector;

use super::model::{
    root_acceleration, to_dvector, velocities, velocity_pass, PlanarModel, Workspace,
};
use super::spatial::cross_force;
use super::DynamicsError;

/// Generalised forces `τ = M(q) q̈ + h(q, q̇) − f_ext` that produce `qdd`.
/// `f_ext` is an external generalised force (same coordinates as `q`).
pub fn inverse_dynamics(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f_ext: Option<&DVector<f64>>,
) -> Result<DVector<f64>, DynamicsError> {
    model.check("q", q)?;
    model.check("qd", qd)?;
    model.check("qdd", qdd)?;
    if let Some(f) = f_ext {
        model.check("f_ext", f.as_slice())?;
    }
    let mut tau = rnea_unchecked(model, ws, q, qd, qdd);
    if let Some(f) = f_ext {
        tau -= f;
    }
    Ok(tau)
}

/// Bias forces `h(q, q̇)`: Coriolis, centrifugal and gravity (RNEA with `q̈ = 0`).
pub fn bias_forces(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<DVector<f64>, DynamicsError> {
    let zero = vec![0.0; model.n_coords()];
    inverse_dynamics(model, ws, q, qd, &zero, None)
}

pub(crate) fn rnea_unchecked(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> DVector<f64> {
    velocities(model, ws, q, qd);
    rnea_pass(model, ws, qdd)
}

/// [`rnea_unchecked`] on the frames of the last position pass, which the
/// caller ran for the same `q` (e.g. [`super::crba::crba_into`] just
/// before): the same numbers without repeating it.
/// The generalised forces go into `tau` (resized to n), so that a caller
/// keeping the vector allocates nothing.
pub(crate) fn rnea_on_positions(
    model: &PlanarModel,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: &[f64],
    tau: &mut Vec<f64>,
) {
    velocity_pass(model, ws, qd);
    rnea_pass_into(model, ws, qdd, tau);
}

/// The acceleration and force passes of the RNEA after the velocities.
fn rnea_pass(model: &PlanarModel, ws: &mut Workspace, qdd: &[f64]) -> DVector<f64> {
    let mut tau = Vec::new();
    rnea_pass_into(model, ws, qdd, &mut tau);
    to_dvector(&tau)
}

/// [`rnea_pass`] into `tau` (resized to n; every entry written).
fn rnea_pass_into(model: &PlanarModel, ws: &mut Workspace, qdd: &[f64], tau: &mut Vec<f64>) {
    let n = model.n_coords();
    let mut a = root_acceleration(model);
    for (k, &qddk) in qdd.iter().enumerate().take(n) {
        a += ws.axis[k] * qddk + ws.cor[k];
        ws.acc[k] = a;
        let iv = ws.inertia[k] * ws.vel[k];
        ws.force[k] = ws.inertia[k] * a + cross_force(&ws.vel[k], &iv);
    }
    tau.clear();
    tau.resize(n, 0.0);
    for k in (0..n).rev() {
        tau[k] = ws.axis[k].dot(&ws.force[k]);
        if k > 0 {
            let f = ws.force[k];
            ws.force[k - 1] += f;
        }
    }
}
