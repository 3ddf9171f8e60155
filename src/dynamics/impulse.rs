//! Imposing prescribed joint velocities by an impulse.

use nalgebra::{DMatrix, DVector};

use super::crba::mass_matrix;
use super::model::{PlanarModel, Workspace};
use super::DynamicsError;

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
    let mut m = mass_matrix(model, ws, q)?;
    if let Some(extra) = extra_mass {
        m += extra;
    }
    let mut is_prescribed = vec![false; n];
    let mut jump = DVector::zeros(n);
    for &(i, v) in prescribed {
        if i >= n || is_prescribed[i] {
            return Err(DynamicsError::BadPrescribed { index: i, n });
        }
        is_prescribed[i] = true;
        jump[i] = v - qd[i];
    }
    let free: Vec<usize> = (0..n).filter(|&i| !is_prescribed[i]).collect();
    let mff = DMatrix::from_fn(free.len(), free.len(), |a, b| m[(free[a], free[b])]);
    let rhs = DVector::from_fn(free.len(), |a, _| {
        -(0..n).map(|j| m[(free[a], j)] * jump[j]).sum::<f64>()
    });
    let dv = mff
        .cholesky()
        .ok_or(DynamicsError::NotPositiveDefinite {
            what: "free-coordinate",
        })?
        .solve(&rhs);
    for (a, &i) in free.iter().enumerate() {
        qd[i] += dv[a];
    }
    for &(i, v) in prescribed {
        qd[i] = v;
    }
    Ok(())
}
