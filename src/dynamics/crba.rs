//! Joint-space mass matrix by the composite-rigid-body algorithm (CRBA).
//!
//! For a serial chain the composite inertia of the subtree at joint j is
//! `I^c_j = Σ_{k≥j} I_k`; the force needed to accelerate that subtree along
//! joint j's axis is `F_j = I^c_j S_j`, and `M_ij = S_iᵀ F_j` for `i ≤ j`.
//! All inertias are world-frame planar inertias, so no transforms are needed.
//!
//! ## Reference
//! R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, §6.2.

use nalgebra::DMatrix;

use super::model::{positions, PlanarModel, Workspace};
use super::DynamicsError;
use crate::buffer::sized_matrix;

/// The symmetric positive definite mass matrix `M(q)`.
pub fn mass_matrix(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<DMatrix<f64>, DynamicsError> {
    model.check("q", q)?;
    Ok(crba_unchecked(model, ws, q))
}

pub(crate) fn crba_unchecked(model: &PlanarModel, ws: &mut Workspace, q: &[f64]) -> DMatrix<f64> {
    let n = model.n_coords();
    let mut m = DMatrix::zeros(n, n);
    crba_into(model, ws, q, &mut m);
    m
}

/// [`crba_unchecked`] into `m` (resized to n × n if it is not; every entry
/// is written). The matrix of the last position pass is kept in the
/// workspace, so a second call for the same model and `q` copies it.
pub(crate) fn crba_into(model: &PlanarModel, ws: &mut Workspace, q: &[f64], m: &mut DMatrix<f64>) {
    let n = model.n_coords();
    sized_matrix(m, n, n);
    positions(model, ws, q);
    let kept = match ws.mass.take() {
        Some(kept) if kept.shape() == (n, n) => kept,
        _ => {
            let mut fresh = std::mem::replace(&mut ws.spare_mass, DMatrix::zeros(0, 0));
            sized_matrix(&mut fresh, n, n);
            composite_rigid_body(ws, n, fresh.as_mut_slice());
            fresh
        }
    };
    m.as_mut_slice().copy_from_slice(kept.as_slice());
    ws.mass = Some(kept);
}

/// The CRBA on the frames of the workspace's position pass into the
/// column-major n × n slice `m` (entry (i, j) at i + j n).
fn composite_rigid_body(ws: &mut Workspace, n: usize, m: &mut [f64]) {
    let mut composite = nalgebra::Matrix3::zeros();
    for k in (0..n).rev() {
        composite += ws.inertia[k];
        ws.comp[k] = composite;
    }
    for j in 0..n {
        let f = ws.comp[j] * ws.axis[j];
        for (i, axis) in ws.axis[..=j].iter().enumerate() {
            let mij = axis.dot(&f);
            m[i + j * n] = mij;
            m[j + i * n] = mij;
        }
    }
}
