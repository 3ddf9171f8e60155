//! The far field of the body's source panels as one complex multipole.
//!
//! A source panel a → b of strength σ (unit tangent t, as a complex number)
//! induces the complex velocity u − iv = (σ/2π) ∫ ds / (z − ζ). Beyond a disc
//! of radius r about c that holds the whole body, with w = z − c,
//!
//! ```text
//! u − iv = (1/2π) Σ_{n≥0} D_n / w^(n+1),   D_n = Σ σ ((b − c)^(n+1) − (a − c)^(n+1)) / ((n+1) t)
//! ```
//!
//! (∫ (ζ − c)ⁿ ds along the straight panel, dζ = t ds); node k, the end of
//! panel k − 1 and the start of panel k, enters D_n once, with the weight
//! σ_{k−1}/t_{k−1} − σ_k/t_k, so a build costs one power sequence a node. Truncated at n = p − 1
//! its error is below Σ σ l θ^p / (1 − θ) / 2π|w| when r < θ|w|. Targets nearer
//! than r/θ are summed panel by panel.

use nalgebra::{Complex, Vector2};

use super::blob::MAX_ORDER;
use super::kernels::LANES;
use crate::hydro::influence::INV_2PI;

/// Order of the body's source expansion: one cluster, so the highest order
/// costs little and keeps its error (θ^p) far below the wake sums'.
const ORDER: usize = MAX_ORDER;

/// The multipole of the source panels about the centre of their bounding box.
#[derive(Clone, Debug, Default)]
pub struct SourceExpansion {
    centre: Vector2<f64>,
    radius: f64,
    coeffs: Vec<Complex<f64>>,
}

impl SourceExpansion {
    /// Builds the expansion of the panels `nodes[k] → nodes[k+1]` with strengths `sigma[k]`.
    pub fn build(&mut self, nodes: &[Vector2<f64>], sigma: &[f64]) {
        let (mut lo, mut hi) = (nodes[0], nodes[0]);
        for p in nodes {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        self.centre = 0.5 * (lo + hi);
        self.radius = nodes
            .iter()
            .fold(0.0_f64, |r, p| r.max((p - self.centre).norm()));
        let c = Complex::new(self.centre.x, self.centre.y);
        self.coeffs.clear();
        self.coeffs.resize(ORDER, Complex::new(0.0, 0.0));
        // Node k ends panel k − 1 and starts panel k: one power sequence a
        // node, weighted by σ/t of the panel it ends less that of the one it
        // starts (σ/t = σ t̄, |t| = 1).
        let scale = |k: usize| -> Complex<f64> {
            match (sigma.get(k), nodes.get(k + 1)) {
                (Some(s), Some(b)) => {
                    let d = b - nodes[k];
                    let l = d.norm();
                    if l == 0.0 {
                        Complex::new(0.0, 0.0)
                    } else {
                        Complex::new(d.x, -d.y) * (*s / l)
                    }
                }
                _ => Complex::new(0.0, 0.0),
            }
        };
        // The scale of the panel ending at the node (none before node 0).
        let mut ending = Complex::new(0.0, 0.0);
        for k in 0..nodes.len() {
            let starting = scale(k);
            let weight = ending - starting;
            ending = starting;
            if weight.re == 0.0 && weight.im == 0.0 {
                continue;
            }
            let z = Complex::new(nodes[k].x, nodes[k].y) - c;
            let mut zn = z * weight;
            for d in self.coeffs.iter_mut() {
                *d += zn;
                zn *= z;
            }
        }
        for (n, d) in self.coeffs.iter_mut().enumerate() {
            *d *= 1.0 / (n + 1) as f64;
        }
    }

    /// Velocity at `x` from the expansion, or `None` when `x` is nearer than
    /// radius/θ to the centre.
    pub fn velocity(&self, x: &Vector2<f64>, theta: f64) -> Option<Vector2<f64>> {
        let r = x - self.centre;
        if self.radius >= theta * r.norm() {
            return None;
        }
        let iw = Complex::new(r.x, r.y).inv();
        let mut acc = Complex::new(0.0, 0.0);
        for d in self.coeffs.iter().rev() {
            acc = (acc + d) * iw;
        }
        Some(Vector2::new(acc.re * INV_2PI, -acc.im * INV_2PI))
    }

    /// [`SourceExpansion::velocity`] at four targets in lanes (the same bits
    /// a lane), or `None` when any of them is nearer than radius/θ.
    #[inline]
    pub fn velocity4(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
        theta: f64,
    ) -> Option<([f64; LANES], [f64; LANES])> {
        let rx: [f64; LANES] = std::array::from_fn(|l| tx[l] - self.centre.x);
        let ry: [f64; LANES] = std::array::from_fn(|l| ty[l] - self.centre.y);
        let near = (0..LANES).any(|l| self.radius >= theta * Vector2::new(rx[l], ry[l]).norm());
        if near {
            return None;
        }
        let (mut ir, mut ii) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            let n2 = rx[l] * rx[l] + ry[l] * ry[l];
            ir[l] = rx[l] / n2;
            ii[l] = -ry[l] / n2;
        }
        let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
        for d in self.coeffs.iter().rev() {
            for l in 0..LANES {
                let (r, i) = (ar[l] + d.re, ai[l] + d.im);
                ar[l] = r * ir[l] - i * ii[l];
                ai[l] = r * ii[l] + i * ir[l];
            }
        }
        Some((
            std::array::from_fn(|l| ar[l] * INV_2PI),
            std::array::from_fn(|l| -ai[l] * INV_2PI),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::treecode::kernels::SourcePanels;

    /// The expansion against the panels at targets beyond radius/θ, within its
    /// bound Σ|σ| l θ^p / (1 − θ) / 2π|w| (θ = 0.4 at the nearest accepted
    /// target, 2e-10 relative there) and to round-off farther out.
    #[test]
    fn the_expansion_matches_the_panels_beyond_radius_over_theta() {
        let nodes: Vec<Vector2<f64>> = (0..=40)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / 40.0;
                Vector2::new(0.3 + 0.5 * t.cos(), -0.2 + 0.06 * t.sin())
            })
            .collect();
        let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin() - 0.1).collect();
        let mut exp = SourceExpansion::default();
        exp.build(&nodes, &sigma);
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let theta = 0.4;
        let strength: f64 = sigma
            .iter()
            .zip(nodes.windows(2))
            .map(|(s, w)| s.abs() * (w[1] - w[0]).norm())
            .sum();
        for (k, r) in [1.26, 1.5, 3.0, 10.0, 100.0].iter().enumerate() {
            let tx: [f64; LANES] =
                std::array::from_fn(|l| 0.3 + r * (0.7 * (k * LANES + l) as f64).cos());
            let ty: [f64; LANES] =
                std::array::from_fn(|l| -0.2 + r * (0.7 * (k * LANES + l) as f64).sin());
            let (u, v) = panels.velocity4(&tx, &ty);
            let (fu, fv) = exp.velocity4(&tx, &ty, theta).unwrap();
            for l in 0..LANES {
                let one = exp.velocity(&Vector2::new(tx[l], ty[l]), theta).unwrap();
                assert_eq!(
                    (fu[l].to_bits(), fv[l].to_bits()),
                    (one.x.to_bits(), one.y.to_bits())
                );
                let far = exp.velocity(&Vector2::new(tx[l], ty[l]), theta).unwrap();
                let direct = Vector2::new(u[l], v[l]) * INV_2PI;
                let t = 0.5 / r;
                let bound = strength * t.powi(ORDER as i32) / (1.0 - t) * INV_2PI / r;
                let err = (far - direct).norm();
                assert!(
                    err <= bound + 1e-15 * strength,
                    "r = {r}: {err:e} > {bound:e}"
                );
            }
        }
        assert!(exp
            .velocity(&Vector2::new(0.3 + 1.2, -0.2), theta)
            .is_none());
        let (mut tx, ty) = ([5.0; LANES], [0.0; LANES]);
        tx[3] = 1.5;
        assert!(exp.velocity4(&tx, &ty, theta).is_none());
    }
}
