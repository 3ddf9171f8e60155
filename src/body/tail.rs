//! Natural modes of the passive tail in water, the basis of the default
//! stiffness and damping.
//!
//! The body and spine are held (base and actuated joints fixed); the tail's
//! joints 7…n move about the straight configuration. The structure contributes
//! the tail block of the CRBA mass matrix; the water an added-mass matrix from
//! thin-plate theory: the whole vehicle as a flat plate of its chord c
//! (half-chord b), its front held still, the tail's joint rotations prescribing the
//! normal velocity `w(x) = Σ_j q̇_j (x − x_j)₊`. For a plate with
//! `w(cos φ) = Σ_n a_n U_(n−1)(cos φ)` (Chebyshev polynomials of the second kind,
//! `x = b(1 + cos φ)`) the non-circulatory potential jump is
//! `Δφ = b Σ (2a_n/n) sin φ U_(n−1)` and the kinetic energy of the water
//! `T = ½ ρ π b² s Σ_n a_n²/n` per span s; hence
//!
//! ```text
//! M_a,jk = ρ π b² s Σ_n a_n^(j) a_n^(k) / n,   a_n^(j) = (2/π) ∫₀^π w_j(φ) sin φ sin nφ dφ
//! ```
//!
//! which gives ρπb² in heave and ρπb⁴/8 in pitch (the unit tests check both).
//! The generalised eigenproblem `K x = ω² (M_s + M_a) x` gives the frequencies;
//! `ζ = xᵀDx / (2ω xᵀMx)` the modal damping ratio (proportional damping assumed).
//! The real section is 12 % thick and the wake adds circulatory damping, so these
//! numbers are estimates; the coupled solver's panel added mass supersedes them.
//!
//! ## Reference
//! T. Theodorsen, NACA Report 496, 1935 (non-circulatory flat-plate potential);
//! J. N. Newman, *Marine Hydrodynamics*, MIT Press 1977, §4.13 (added mass of a plate).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::{BodyError, Vehicle};
use crate::check;
use crate::dynamics::{mass_matrix, Workspace};

/// Natural frequencies (Hz, ascending) and modal damping ratios of the tail in water.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TailModes {
    /// Natural frequencies of the tail modes in water, Hz, ascending.
    pub frequencies_hz: Vec<f64>,
    /// Damping ratio of each mode, in the order of `frequencies_hz`.
    pub damping_ratios: Vec<f64>,
    /// The structural and added tail mass matrices used.
    pub structural_mass: DMatrix<f64>,
    /// The fluid's added-mass matrix over the tail coordinates.
    pub added_mass: DMatrix<f64>,
}

/// Added-mass matrix of a flat plate of `chord` whose normal velocity field is
/// `Σ_j q̇_j (x − x_j)₊`, hinges `x_j` measured from the leading edge.
pub fn flat_plate_added_mass(
    chord: f64,
    hinges: &[f64],
    fluid_density: f64,
    span: f64,
) -> DMatrix<f64> {
    modal_added_mass(
        chord,
        fluid_density,
        span,
        |x| hinges.iter().map(|&xj| (x - xj).max(0.0)).collect(),
        hinges.len(),
    )
}

/// `M_a` for normal-velocity shape functions `shapes(x) -> [w_1(x), …]`.
fn modal_added_mass<F>(chord: f64, rho: f64, span: f64, shapes: F, n_modes: usize) -> DMatrix<f64>
where
    F: Fn(f64) -> Vec<f64>,
{
    const N_PHI: usize = 4000;
    const N_CHEB: usize = 300;
    let b = chord / 2.0;
    let dphi = std::f64::consts::PI / N_PHI as f64;
    let mut a = DMatrix::<f64>::zeros(N_CHEB, n_modes);
    for k in 0..N_PHI {
        let phi = (k as f64 + 0.5) * dphi;
        let w = shapes(b * (1.0 + phi.cos()));
        let weight = 2.0 / std::f64::consts::PI * phi.sin() * dphi;
        for n in 0..N_CHEB {
            let basis = weight * ((n + 1) as f64 * phi).sin();
            for (j, wj) in w.iter().enumerate() {
                a[(n, j)] += basis * wj;
            }
        }
    }
    let mut m = DMatrix::zeros(n_modes, n_modes);
    for n in 0..N_CHEB {
        let row = a.row(n);
        m += row.transpose() * row / (n + 1) as f64;
    }
    m * (rho * std::f64::consts::PI * b * b * span)
}

/// The tail's modes with the body and spine held, straight, in a fluid of
/// `fluid_density` over `span`.
pub fn tail_modes_in_water(
    vehicle: &Vehicle,
    fluid_density: f64,
    span: f64,
) -> Result<TailModes, BodyError> {
    for (name, v) in [("fluid_density", fluid_density), ("span", span)] {
        check::non_negative(name, v)?;
    }
    let model = vehicle.model();
    let q = vec![0.0; vehicle.n_coords()];
    let m_full = mass_matrix(&model, &mut Workspace::new(&model), &q)
        .expect("the straight configuration is valid");
    let tail = vehicle.tail_coords();
    let nt = tail.len();
    let ms = m_full.view((tail.start, tail.start), (nt, nt)).into_owned();
    let s = vehicle.chain.joint_arc_lengths();
    let hinges = &s[tail.start - 3..tail.start - 3 + nt];
    let ma = flat_plate_added_mass(vehicle.chain.total_length(), hinges, fluid_density, span);
    let m = &ms + &ma;
    let l = m.clone().cholesky().expect("M_s + M_a is SPD").l();
    let linv = l
        .clone()
        .try_inverse()
        .expect("Cholesky factor is invertible");
    let k = DMatrix::from_diagonal(&DVector::from_column_slice(&vehicle.tail_stiffness));
    let d = DMatrix::from_diagonal(&DVector::from_column_slice(&vehicle.tail_damping));
    let a = &linv * k * linv.transpose();
    let eig = nalgebra::SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..nt).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut frequencies_hz = Vec::with_capacity(nt);
    let mut damping_ratios = Vec::with_capacity(nt);
    for i in order {
        let w2 = eig.eigenvalues[i].max(0.0);
        let omega = w2.sqrt();
        let x = linv.transpose() * eig.eigenvectors.column(i);
        let modal_mass = x.dot(&(&m * &x));
        frequencies_hz.push(omega / (2.0 * std::f64::consts::PI));
        damping_ratios.push(if omega > 0.0 {
            x.dot(&(&d * &x)) / (2.0 * omega * modal_mass)
        } else {
            f64::INFINITY
        });
    }
    Ok(TailModes {
        frequencies_hz,
        damping_ratios,
        structural_mass: ms,
        added_mass: ma,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heave_and_pitch_added_mass_of_a_plate() {
        // Heave w = 1 and pitch about mid-chord w = x − b: ρπb² and ρπb⁴/8.
        let (c, rho, span) = (0.8, 1000.0, 0.5);
        let b = c / 2.0;
        let m = modal_added_mass(c, rho, span, |x| vec![1.0, x - b], 2);
        let pi = std::f64::consts::PI;
        // The midpoint rule in φ is spectrally accurate for these smooth shapes.
        assert!(
            (m[(0, 0)] / (rho * pi * b * b * span) - 1.0).abs() < 1e-9,
            "{m}"
        );
        assert!((m[(1, 1)] / (rho * pi * b.powi(4) / 8.0 * span) - 1.0).abs() < 1e-9);
        assert!(m[(0, 1)].abs() < 1e-9 * m[(0, 0)]);
    }

    #[test]
    fn hinge_at_the_leading_edge_is_pitch_about_the_leading_edge() {
        // w = x: pitch about the leading edge, ρπb²(b² + b²/8) = 9/8 ρπb⁴.
        let (c, rho, span) = (1.0, 1000.0, 0.1);
        let b = c / 2.0;
        let m = flat_plate_added_mass(c, &[0.0], rho, span);
        let exact = 9.0 / 8.0 * rho * std::f64::consts::PI * b.powi(4) * span;
        assert!(
            (m[(0, 0)] / exact - 1.0).abs() < 1e-9,
            "{} vs {exact}",
            m[(0, 0)]
        );
    }
}
