//! The far wake's doublet-chain potential at the body as one local (Taylor)
//! expansion about the body.
//!
//! The body's control points lie in a disc of radius ρ about c (the centre of
//! their bounding box). A panel a → b of the wake's doublet chain, strength μ,
//! has potential φ = (μ/2π) β with β = Im ln((z − b)/(z − a)) the angle it
//! subtends; if the panel does not meet the disc, β is harmonic in it and,
//! with A = 1/(a − c), B = 1/(b − c) and w = z − c,
//!
//! ```text
//! β(z) = β(c) + Im Σ_{k≥1} (Aᵏ − Bᵏ) wᵏ / k      (|w| < |a − c|, |b − c|).
//! ```
//!
//! Over the far panels, each node n carries the weight W_n = μ(panel leaving
//! n) − μ(panel reaching n) (far panels only; inside a run of far panels it is
//! minus the circulation of the vortex at n), so the far field is
//!
//! ```text
//! Σ μ β = Σ_far μ β(c) + Im Σ_k L_k wᵏ,   L_k = (1/k) Σ_n W_n X_nᵏ,  X_n = 1/(x_n − c).
//! ```
//!
//! A node is far when ρ < θ|x_n − c| ([`LOCAL_THETA`]); a panel is far when
//! both its nodes are and it keeps clear of the disc. Node n's terms beyond
//! order p contribute at most |W_n| t^(p+1) / ((p+1)(1 − t)), t = ρ/|x_n − c|
//! ≤ θ (the tail of Σ tᵏ/k), and each node is expanded to the lowest order
//! that puts this under [`LOCAL_TOLERANCE`] |W_n| (capped at
//! [`LOCAL_MAX_ORDER`], which meets it at t = θ): the far field is exact to
//! 1e-16 Σ|W_n| / 2π, round-off. The near panels are summed directly
//! ([`chain_run4`]). The cost is O(N_w p) to build and O(N_cp p) to evaluate,
//! against O(N_w N_cp) arctangents for the direct sum.
//!
//! It is the chain potential's M2L step of a fast multipole method with one
//! target box (Greengard & Rokhlin, J. Comput. Phys. 73, 1987), with the
//! sources' own powers in place of their multipoles.

use nalgebra::{Complex, Vector2};

use super::kernels::{chain_run4, fast_atan2, LANES};

/// A chain node is expanded when the targets' radius is below θ times its
/// distance from their centre.
pub const LOCAL_THETA: f64 = 0.5;

/// Truncation bound per unit |W_n| of every node's expansion.
pub const LOCAL_TOLERANCE: f64 = 1e-16;

/// Highest order: θ^(p+1)/((p+1)(1 − θ)) < [`LOCAL_TOLERANCE`] at θ = 0.5.
pub const LOCAL_MAX_ORDER: usize = 48;

/// The local expansion of the far chain about the targets and the runs of
/// near panels. Buffers are reused by [`ChainLocal::build`].
#[derive(Clone, Debug, Default)]
pub struct ChainLocal {
    centre: Vector2<f64>,
    /// L_1 … L_p, real and imaginary parts.
    re: Vec<f64>,
    im: Vec<f64>,
    /// Σ_far μ β(c).
    constant: f64,
    /// The runs [s, e) of consecutive near panels.
    near: Vec<(usize, usize)>,
    far_node: Vec<bool>,
    far_panel: Vec<bool>,
}

impl ChainLocal {
    /// An empty expansion (buffers only).
    pub fn new() -> Self {
        Self::default()
    }

    /// Builds the expansion about `targets` of the chain of doublet panels
    /// `nodes[s] → nodes[s+1]` (nodes (`nx`, `ny`), one more than `mu`)
    /// carrying `mu[s]`.
    pub fn build(&mut self, targets: &[Vector2<f64>], nx: &[f64], ny: &[f64], mu: &[f64]) {
        debug_assert_eq!(nx.len(), mu.len() + 1);
        debug_assert_eq!(ny.len(), nx.len());
        self.re.clear();
        self.im.clear();
        self.near.clear();
        self.constant = 0.0;
        let Some(first) = targets.first() else {
            return;
        };
        let (mut lo, mut hi) = (*first, *first);
        for p in targets {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let c = 0.5 * (lo + hi);
        self.centre = c;
        let rho2 = targets
            .iter()
            .fold(0.0_f64, |r, p| r.max((p - c).norm_squared()));
        let (rho, theta2) = (rho2.sqrt(), LOCAL_THETA * LOCAL_THETA);
        // Far nodes and far panels (both ends far, the panel clear of the disc).
        self.far_node.clear();
        self.far_node.extend(
            nx.iter()
                .zip(ny)
                .map(|(x, y)| rho2 < theta2 * ((x - c.x).powi(2) + (y - c.y).powi(2))),
        );
        self.far_panel.clear();
        self.far_panel.extend((0..mu.len()).map(|s| {
            self.far_node[s] && self.far_node[s + 1] && {
                let a = Vector2::new(nx[s], ny[s]);
                let b = Vector2::new(nx[s + 1], ny[s + 1]);
                segment_distance(&c, &a, &b) > rho
            }
        }));
        // The runs of near panels.
        let mut s = 0;
        while s < mu.len() {
            if self.far_panel[s] {
                s += 1;
                continue;
            }
            let start = s;
            while s < mu.len() && !self.far_panel[s] {
                s += 1;
            }
            self.near.push((start, s));
        }
        // The constant and the coefficients, node by node in chain order.
        let mut constant = 0.0;
        for s in (0..mu.len()).filter(|&s| self.far_panel[s]) {
            let (ax, ay) = (nx[s] - c.x, ny[s] - c.y);
            let (bx, by) = (nx[s + 1] - c.x, ny[s + 1] - c.y);
            // The angle the panel subtends at c: β = atan2(ra × rb, ra · rb), ra = c − a.
            constant += mu[s] * fast_atan2(ax * by - ay * bx, ax * bx + ay * by);
        }
        self.constant = constant;
        let mut order = 0;
        for n in 0..nx.len() {
            let leaving = if n < mu.len() && self.far_panel[n] {
                mu[n]
            } else {
                0.0
            };
            let reaching = if n > 0 && self.far_panel[n - 1] {
                mu[n - 1]
            } else {
                0.0
            };
            let weight = leaving - reaching;
            if weight == 0.0 {
                continue;
            }
            let d = Complex::new(nx[n] - c.x, ny[n] - c.y);
            let t = rho / d.norm_sqr().sqrt();
            let p = node_order(t);
            if p > order {
                self.re.resize(p, 0.0);
                self.im.resize(p, 0.0);
                order = p;
            }
            let x = d.inv();
            let mut xk = x * weight;
            for (re, im) in self.re.iter_mut().zip(self.im.iter_mut()).take(p) {
                *re += xk.re;
                *im += xk.im;
                xk *= x;
            }
        }
        for (k, (re, im)) in self.re.iter_mut().zip(self.im.iter_mut()).enumerate() {
            let inv = 1.0 / (k + 1) as f64;
            *re *= inv;
            *im *= inv;
        }
    }

    /// Adds the chain's Σ μ β at four targets to `w` (without the 1/2π): the
    /// near runs directly, from the chain (`nx`, `ny`, `mu`) the expansion was
    /// built from, then the far field. The targets must lie in the disc the
    /// expansion was built for (those of [`ChainLocal::build`]).
    pub fn add4(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
        nx: &[f64],
        ny: &[f64],
        mu: &[f64],
        w: &mut [f64; LANES],
    ) {
        for &(s, e) in &self.near {
            chain_run4(tx, ty, &nx[s..=e], &ny[s..=e], &mu[s..e], w);
        }
        let p = self.re.len();
        if p == 0 && self.constant == 0.0 {
            return;
        }
        let (wr, wi): ([f64; LANES], [f64; LANES]) = (
            std::array::from_fn(|l| tx[l] - self.centre.x),
            std::array::from_fn(|l| ty[l] - self.centre.y),
        );
        // Horner: Σ_k L_k wᵏ = w (L_1 + w (L_2 + … + w L_p)).
        let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
        for k in (0..p).rev() {
            for l in 0..LANES {
                let r = ar[l] + self.re[k];
                let i = ai[l] + self.im[k];
                ar[l] = r * wr[l] - i * wi[l];
                ai[l] = r * wi[l] + i * wr[l];
            }
        }
        for l in 0..LANES {
            w[l] += self.constant + ai[l];
        }
    }

    /// The number of far panels' orders in use (the highest order of any
    /// node), for diagnostics.
    pub fn order(&self) -> usize {
        self.re.len()
    }

    /// The number of panels summed directly.
    pub fn near_panels(&self) -> usize {
        self.near.iter().map(|(s, e)| e - s).sum()
    }
}

/// The lowest order p ≥ 1 with t^(p+1)/((p+1)(1 − t)) ≤ [`LOCAL_TOLERANCE`],
/// at most [`LOCAL_MAX_ORDER`].
fn node_order(t: f64) -> usize {
    let mut tail = t * t / (1.0 - t); // (p + 1) · bound at p = 1
    let mut p = 1;
    while p < LOCAL_MAX_ORDER && tail > LOCAL_TOLERANCE * (p + 1) as f64 {
        tail *= t;
        p += 1;
    }
    p
}

/// The distance from `c` to the segment a–b.
fn segment_distance(c: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let d = b - a;
    let l2 = d.norm_squared();
    let s = if l2 > 0.0 {
        ((c - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + s * d - c).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_node_order_meets_the_tolerance_and_is_the_lowest() {
        let bound = |t: f64, p: usize| t.powi(p as i32 + 1) / ((p + 1) as f64 * (1.0 - t));
        for t in [1e-3, 0.01, 0.1, 0.2, 0.3, 0.4, LOCAL_THETA] {
            let p = node_order(t);
            assert!(bound(t, p) <= LOCAL_TOLERANCE, "t = {t}, p = {p}");
            assert!(
                p == 1 || bound(t, p - 1) > LOCAL_TOLERANCE,
                "t = {t}, p = {p}"
            );
        }
        assert!(node_order(LOCAL_THETA) <= LOCAL_MAX_ORDER);
    }

    #[test]
    fn segment_distance_is_to_the_nearest_point() {
        let c = Vector2::new(0.0, 0.0);
        let (a, b) = (Vector2::new(-1.0, 2.0), Vector2::new(1.0, 2.0));
        assert_eq!(segment_distance(&c, &a, &b), 2.0);
        let (a, b) = (Vector2::new(3.0, 4.0), Vector2::new(6.0, 8.0));
        assert_eq!(segment_distance(&c, &a, &b), 5.0);
    }
}
