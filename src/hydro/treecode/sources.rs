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
}
