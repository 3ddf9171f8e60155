//! Forward dynamics by the articulated-body algorithm (ABA).
//!
//! Three passes over the chain: velocities and velocity-product terms
//! outward; articulated inertias `I^A` and bias forces `p^A` inward, each joint
//! removing its own degree of freedom (`I^a = I^A − U Uᵀ/D`, `U = I^A S`,
//! `D = Sᵀ U`); accelerations outward, `q̈ = (τ − Sᵀp^A − Uᵀ a')/D`. O(n), and
//! independent of the CRBA + Cholesky route, so each checks the other.
//!
//! ## Reference
//! R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, §7.3.

use nalgebra::DVector;

use super::model::{root_acceleration, to_dvector, velocities, PlanarModel, Workspace};
use super::spatial::cross_force;
use super::DynamicsError;

/// Accelerations `q̈` solving `M q̈ = τ + f_ext − h`.
pub fn forward_dynamics(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    f_ext: Option<&DVector<f64>>,
) -> Result<DVector<f64>, DynamicsError> {
    model.check("q", q)?;
    model.check("qd", qd)?;
    model.check("tau", tau)?;
    let n = model.n_coords();
    let mut applied = to_dvector(tau);
    if let Some(f) = f_ext {
        model.check("f_ext", f.as_slice())?;
        applied += f;
    }
    velocities(model, ws, q, qd);
    for k in 0..n {
        ws.comp[k] = ws.inertia[k];
        let iv = ws.inertia[k] * ws.vel[k];
        ws.force[k] = cross_force(&ws.vel[k], &iv);
    }
    let mut u_vec = vec![nalgebra::Vector3::zeros(); n];
    let mut d = vec![0.0; n];
    let mut u = vec![0.0; n];
    for k in (0..n).rev() {
        let uk = ws.comp[k] * ws.axis[k];
        let dk = ws.axis[k].dot(&uk);
        if !(dk > 0.0 && dk.is_finite()) {
            return Err(DynamicsError::NotPositiveDefinite {
                what: "articulated-body",
            });
        }
        let rk = applied[k] - ws.axis[k].dot(&ws.force[k]);
        u_vec[k] = uk;
        d[k] = dk;
        u[k] = rk;
        if k > 0 {
            let ia = ws.comp[k] - uk * uk.transpose() / dk;
            let pa = ws.force[k] + ia * ws.cor[k] + uk * (rk / dk);
            ws.comp[k - 1] += ia;
            ws.force[k - 1] += pa;
        }
    }
    let mut qdd = vec![0.0; n];
    let mut a = root_acceleration(model);
    for k in 0..n {
        let a_prime = a + ws.cor[k];
        qdd[k] = (u[k] - u_vec[k].dot(&a_prime)) / d[k];
        a = a_prime + ws.axis[k] * qdd[k];
    }
    Ok(to_dvector(&qdd))
}
