//! Hybrid dynamics: some coordinates prescribed, the rest free.
//!
//! Partition `Q` into prescribed rows P (the actuated spine, whose `q̈` the
//! maneuver dictates) and free rows F (the base pose and the passive tail).
//! With `M = M_s + M_extra` (the structure's CRBA mass matrix plus, e.g., the
//! fluid's added mass) and `h` from RNEA,
//!
//! ```text
//! M_FF q̈_F = τ_F + f_F − h_F − M_FP q̈_P           (Cholesky of M_FF)
//! τ_P      = M_PF q̈_F + M_PP q̈_P + h_P − f_P − τ_applied,P
//! ```
//!
//! `τ_P` is the actuator torque the seed computes with its Featherstone
//! recursion (Q_i, Eq. 21); here it also carries the actuators' share of the
//! added-mass reaction when `M_extra` is given, which the seed's explicit
//! scheme lags by one step.
//!
//! ## Reference
//! R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, §9.2.
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Eqs. 8–21 (actuated), 22–34 (tail).

use nalgebra::{Cholesky, DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::crba::crba_into;
use super::model::{PlanarModel, Workspace};
use super::rnea::rnea_on_positions;
use super::DynamicsError;
use crate::buffer::{sized, sized_matrix, zeroed};

/// Result of [`hybrid_dynamics`] (`Default`: empty, a buffer for
/// [`hybrid_dynamics_into`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HybridSolution {
    /// Accelerations of every coordinate (the prescribed ones as given).
    pub qdd: DVector<f64>,
    /// Actuator generalised forces of the prescribed coordinates, in the order given.
    pub torques: Vec<f64>,
}

/// Solves the hybrid problem. `prescribed_qdd` lists `(coordinate, q̈)`;
/// `tau_free` is the applied generalised force on every row (springs, dampers;
/// its prescribed rows are applied torques on top of which the actuators act);
/// `f_ext` the external generalised force; `extra_mass` an added mass matrix.
#[allow(clippy::too_many_arguments)]
pub fn hybrid_dynamics(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    prescribed_qdd: &[(usize, f64)],
    tau_free: &DVector<f64>,
    f_ext: &DVector<f64>,
    extra_mass: Option<&DMatrix<f64>>,
) -> Result<HybridSolution, DynamicsError> {
    let mut out = HybridSolution::default();
    hybrid_dynamics_into(
        model,
        ws,
        q,
        qd,
        prescribed_qdd,
        tau_free,
        f_ext,
        extra_mass,
        &mut out,
    )?;
    Ok(out)
}

/// [`hybrid_dynamics`] into `out`, reusing its vectors: with the workspace's
/// buffers sized, a call allocates nothing (a time loop keeps one solution).
/// The bits are those of `hybrid_dynamics`. On an error `out` is left
/// partly written.
#[allow(clippy::too_many_arguments)]
pub fn hybrid_dynamics_into(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    prescribed_qdd: &[(usize, f64)],
    tau_free: &DVector<f64>,
    f_ext: &DVector<f64>,
    extra_mass: Option<&DMatrix<f64>>,
    out: &mut HybridSolution,
) -> Result<(), DynamicsError> {
    model.check("q", q)?;
    model.check("qd", qd)?;
    model.check("tau_free", tau_free.as_slice())?;
    model.check("f_ext", f_ext.as_slice())?;
    // The matrices and lists live in the workspace between calls.
    let mut scratch = std::mem::take(&mut ws.hybrid);
    let s = &mut scratch;
    let result = (|| {
        let n = model.n_coords();
        let is_prescribed = &mut s.is_prescribed;
        is_prescribed.clear();
        is_prescribed.resize(n, false);
        for &(i, a) in prescribed_qdd {
            if i >= n || is_prescribed[i] {
                return Err(DynamicsError::BadPrescribed { index: i, n });
            }
            if !a.is_finite() {
                return Err(DynamicsError::NonFinite {
                    what: "prescribed_qdd",
                    index: i,
                    value: a,
                });
            }
            is_prescribed[i] = true;
        }
        crba_into(model, ws, q, &mut s.mass);
        let m = &mut s.mass;
        if let Some(extra) = extra_mass {
            if extra.nrows() != n || extra.ncols() != n {
                return Err(DynamicsError::Dimension {
                    what: "extra_mass",
                    expected: n,
                    got: extra.nrows().max(extra.ncols()),
                });
            }
            // As slices: the matrices' iterators cost more than the sums.
            if let Some(v) = extra.as_slice().iter().find(|v| !v.is_finite()) {
                return Err(DynamicsError::NonFinite {
                    what: "extra_mass",
                    index: 0,
                    value: *v,
                });
            }
            for (a, b) in m.as_mut_slice().iter_mut().zip(extra.as_slice()) {
                *a += b;
            }
        }
        s.zero.clear();
        s.zero.resize(n, 0.0);
        // `crba_into` ran the position pass for this `q`.
        rnea_on_positions(model, ws, qd, &s.zero, &mut s.bias);
        let h = &s.bias;
        s.free.clear();
        s.free.extend((0..n).filter(|&i| !is_prescribed[i]));
        let free = &s.free;
        let qdd = &mut out.qdd;
        zeroed(qdd, n);
        for &(i, a) in prescribed_qdd {
            qdd[i] = a;
        }
        if !free.is_empty() {
            let nf = free.len();
            let mut mff = std::mem::replace(&mut s.mff, DMatrix::zeros(0, 0));
            sized_matrix(&mut mff, nf, nf);
            let rhs = &mut s.rhs;
            sized(rhs, nf);
            // M is column-major: entry (i, j) at i + j n.
            let mass = m.as_slice();
            for (b, col) in mff.as_mut_slice().chunks_exact_mut(nf).enumerate() {
                let column = &mass[free[b] * n..][..n];
                for (v, &i) in col.iter_mut().zip(free.iter()) {
                    *v = column[i];
                }
            }
            for (a, &i) in free.iter().enumerate() {
                let coupling: f64 = prescribed_qdd
                    .iter()
                    .map(|&(j, aj)| mass[i + j * n] * aj)
                    .sum();
                rhs[a] = tau_free[i] + f_ext[i] - h[i] - coupling;
            }
            let chol = Cholesky::new(mff).ok_or(DynamicsError::NotPositiveDefinite {
                what: "free-coordinate",
            })?;
            chol.solve_mut(rhs);
            for (a, &i) in free.iter().enumerate() {
                qdd[i] = rhs[a];
            }
            s.mff = chol.unpack_dirty();
        }
        // Row i of M dotted with q̈, summed in the order of `m.row(i).dot(..)`
        // (from zero, column by column), on the column-major slice.
        let mass = m.as_slice();
        out.torques.clear();
        out.torques.extend(prescribed_qdd.iter().map(|&(i, _)| {
            let row = qdd
                .iter()
                .enumerate()
                .fold(0.0, |acc, (j, a)| acc + mass[i + j * n] * a);
            row + h[i] - f_ext[i] - tau_free[i]
        }));
        Ok(())
    })();
    ws.hybrid = scratch;
    result
}
