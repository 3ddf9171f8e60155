//! System momentum, energy and the mapping of point loads to generalised forces.

use nalgebra::{DVector, Vector2};
use serde::{Deserialize, Serialize};

use super::model::{positions, velocities, PlanarModel, Workspace};
use super::spatial::{point_force, Force};
use super::DynamicsError;
use crate::check::InvalidParameter;

/// Linear momentum (inertial frame) and angular momentum about `point` of the
/// whole system: `Σ_k I_k v_k`, shifted from the world origin to `point`.
pub fn momentum(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    point: &Vector2<f64>,
) -> Result<(Vector2<f64>, f64), DynamicsError> {
    model.check("q", q)?;
    model.check("qd", qd)?;
    velocities(model, ws, q, qd);
    let h: Force = (0..model.n_coords())
        .map(|k| ws.inertia[k] * ws.vel[k])
        .sum();
    let p = Vector2::new(h.y, h.z);
    let r = point - ws.reference;
    let l = h.x - (r.x * p.y - r.y * p.x);
    Ok((p, l))
}

/// Kinetic energy `½ Σ v_kᵀ I_k v_k` and potential energy `−Σ m_k g·c_k`, J.
pub fn energy(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<(f64, f64), DynamicsError> {
    model.check("q", q)?;
    model.check("qd", qd)?;
    velocities(model, ws, q, qd);
    let mut kinetic = 0.0;
    let mut potential = 0.0;
    for k in 0..model.n_coords() {
        kinetic += 0.5 * ws.vel[k].dot(&(ws.inertia[k] * ws.vel[k]));
        potential -= model.joints[k].body.mass * model.gravity.dot(&ws.body_com(model, k));
    }
    Ok((kinetic, potential))
}

/// A force applied at a world point of one body, plus a free moment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointLoad {
    /// Index of the body (= of the joint that carries it).
    pub body: usize,
    /// Point of application, inertial frame, m.
    pub point: Vector2<f64>,
    /// Force, inertial frame, N.
    pub force: Vector2<f64>,
    /// Free moment, N·m.
    pub moment: f64,
}

/// Generalised force `Σ_loads J_bodyᵀ F`: `τ_j = S_jᵀ f` for every joint `j`
/// between the root and the loaded body.
pub fn generalised_force(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    loads: &[PointLoad],
) -> Result<DVector<f64>, DynamicsError> {
    model.check("q", q)?;
    let n = model.n_coords();
    positions(model, ws, q);
    let mut per_body = vec![Force::zeros(); n];
    for load in loads {
        if load.body >= n {
            return Err(
                InvalidParameter::new("loads.body", load.body, format!("must be < {n}")).into(),
            );
        }
        let vals = [
            load.point.x,
            load.point.y,
            load.force.x,
            load.force.y,
            load.moment,
        ];
        if let Some(v) = vals.iter().find(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "loads",
                index: load.body,
                value: *v,
            });
        }
        let r = load.point - ws.reference;
        per_body[load.body] += point_force(&r, &load.force, load.moment);
    }
    let mut tau = DVector::zeros(n);
    let mut acc = Force::zeros();
    for k in (0..n).rev() {
        acc += per_body[k];
        tau[k] = ws.axis[k].dot(&acc);
    }
    Ok(tau)
}
