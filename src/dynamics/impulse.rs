//! Imposing prescribed joint velocities by an impulse.

use nalgebra::{Cholesky, DMatrix, DVector};

use super::crba::crba_into;
use super::model::{PlanarModel, StageScratch, Workspace};
use super::DynamicsError;
use crate::buffer::{sized, sized_matrix, zeroed};

/// Sets the prescribed coordinates' rates to `prescribed` (index, q̇) and lets the
/// free coordinates respond as to an actuator impulse: M Δq̇ = Sᵀλ, so the free
/// rows satisfy M_ff Δq̇_f = −M_fp Δq̇_p and the generalised momentum of every free
/// coordinate (for a floating base: the linear and angular momentum) is unchanged.
/// `extra_mass` (e.g. the fluid's added mass) joins M when given.
pub fn impose_rates(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &mut DVector<f64>,
    prescribed: &[(usize, f64)],
    extra_mass: Option<&DMatrix<f64>>,
) -> Result<(), DynamicsError> {
    let n = model.n_coords();
    model.check("q", q)?;
    // The matrices, vectors and lists live in the workspace between calls;
    // the arithmetic is that of `mass_matrix`, `from_fn`, `cholesky` and
    // `solve` on fresh ones.
    let mut scratch = std::mem::take(&mut ws.stage);
    let result = impose_on(model, ws, q, qd, prescribed, extra_mass, n, &mut scratch);
    ws.stage = scratch;
    result
}

#[allow(clippy::too_many_arguments)]
fn impose_on(
    model: &PlanarModel,
    ws: &mut Workspace,
    q: &[f64],
    qd: &mut DVector<f64>,
    prescribed: &[(usize, f64)],
    extra_mass: Option<&DMatrix<f64>>,
    n: usize,
    s: &mut StageScratch,
) -> Result<(), DynamicsError> {
    crba_into(model, ws, q, &mut s.mass);
    let m = &mut s.mass;
    if let Some(extra) = extra_mass {
        *m += extra;
    }
    let m = &*m;
    let is_prescribed = &mut s.is_prescribed;
    is_prescribed.clear();
    is_prescribed.resize(n, false);
    let jump = &mut s.jump;
    zeroed(jump, n);
    for &(i, v) in prescribed {
        if i >= n || is_prescribed[i] {
            return Err(DynamicsError::BadPrescribed { index: i, n });
        }
        is_prescribed[i] = true;
        jump[i] = v - qd[i];
    }
    s.free.clear();
    s.free.extend((0..n).filter(|&i| !is_prescribed[i]));
    let free = &s.free;
    let nf = free.len();
    let mut mff = std::mem::replace(&mut s.mff, DMatrix::zeros(0, 0));
    sized_matrix(&mut mff, nf, nf);
    // M is column-major, entry (i, j) at i + j n: indexing the slice costs
    // less than indexing the matrix.
    let mass = m.as_slice();
    for (b, col) in mff.as_mut_slice().chunks_exact_mut(nf.max(1)).enumerate() {
        let column = &mass[free[b] * n..][..n];
        for (v, &i) in col.iter_mut().zip(free.iter()) {
            *v = column[i];
        }
    }
    let rhs = &mut s.rhs;
    sized(rhs, nf);
    for (r, &i) in rhs.iter_mut().zip(free.iter()) {
        *r = -(0..n).map(|j| mass[i + j * n] * jump[j]).sum::<f64>();
    }
    let chol = Cholesky::new(mff).ok_or(DynamicsError::NotPositiveDefinite {
        what: "free-coordinate",
    })?;
    chol.solve_mut(rhs);
    s.mff = chol.unpack_dirty();
    let dv = &s.rhs;
    for (a, &i) in free.iter().enumerate() {
        qd[i] += dv[a];
    }
    for &(i, v) in prescribed {
        qd[i] = v;
    }
    Ok(())
}
