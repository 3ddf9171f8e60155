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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::model::tests::three_link_chain;

    /// The kept matrix is the one of the last position pass: a new q (or
    /// another model) gets a fresh M, the same q again its bits, and a
    /// return to an earlier q that q's matrix, not the last one.
    #[test]
    fn the_kept_mass_matrix_belongs_to_the_last_position_pass() {
        let (model, other) = (three_link_chain(0.4), three_link_chain(0.5));
        let fresh = |m: &PlanarModel, q: &[f64]| crba_unchecked(m, &mut Workspace::new(m), q);
        let (a, b) = ([0.3, -0.2, 0.7], [0.3, -0.2, 0.9]);
        let mut ws = Workspace::new(&model);
        let mut m = DMatrix::zeros(0, 0);
        for (model, q) in [
            (&model, a),
            (&model, a),
            (&model, b),
            (&model, a),
            (&other, a),
        ] {
            crba_into(model, &mut ws, &q, &mut m);
            assert_eq!(m, fresh(model, &q));
        }
        assert_ne!(fresh(&model, &a), fresh(&model, &b));
        assert_ne!(fresh(&model, &a), fresh(&other, &a));
    }
}
