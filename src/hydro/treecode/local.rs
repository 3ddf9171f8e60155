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
//!
//! ## The near panels in blocks
//!
//! The near runs are cut into blocks of at most [`NEAR_BLOCK`] consecutive
//! panels, nodes s..=e, each with the multipole of its nodes about the centre
//! c_b of their bounding box (radius r_b). At a target z with
//! t_n = (x_n − c_b)/(z − c_b), |t_n| ≤ ½, each panel's angle is
//! β = Im[Log(1 − t_b) − Log(1 − t_a)] with no 2π jump (|arg(1 − t)| < π/6),
//! so, with W_n = μ(panel leaving n) − μ(panel reaching n) within the block,
//!
//! ```text
//! Σ_block μ β = Im Σ_{k≥1} M_k / (z − c_b)ᵏ,   M_k = (1/k) Σ_n W_n (x_n − c_b)ᵏ,
//! ```
//!
//! whose tail beyond order p is at most Σ|W_n| t^(p+1)/((p+1)(1 − t)),
//! t = r_b/|z − c_b|: the bound of the far field, met in the same way (1e-16
//! Σ|W_n|) at the lowest order for the batch's nearest target
//! ([`ChainLocal::add4_blocks`]). A block is expanded for a batch of targets
//! when every one of them has r_b < θ|z − c_b| ([`LOCAL_THETA`]), else its
//! panels are summed directly, in the same order as [`ChainLocal::add4`]: with
//! every block direct the two give the same bits. No arctangent is needed
//! for an expanded block: p complex multiply–adds a target instead of one
//! arctangent a panel.

use nalgebra::{Complex, Vector2};

use super::kernels::{chain_run4, fast_atan2, LANES};

/// A chain node is expanded when the targets' radius is below θ times its
/// distance from their centre.
pub const LOCAL_THETA: f64 = 0.5;

/// Truncation bound per unit |W_n| of every node's expansion.
pub const LOCAL_TOLERANCE: f64 = 1e-16;

/// Highest order: θ^(p+1)/((p+1)(1 − θ)) < [`LOCAL_TOLERANCE`] at θ = 0.5.
pub const LOCAL_MAX_ORDER: usize = 48;

/// Most panels in a block of the near runs (module documentation): eight
/// nodes, two lanes of four in the build.
pub const NEAR_BLOCK: usize = 7;

/// A block of consecutive near panels [s, e) and its multipole, M_1 … M_order
/// at `start..start + order` of the blocks' coefficient arrays (order 0: no
/// target is far from it).
#[derive(Clone, Copy, Debug)]
struct NearBlock {
    s: usize,
    e: usize,
    centre: Vector2<f64>,
    radius2: f64,
    start: usize,
    order: usize,
}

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
    /// The near runs in blocks, and the blocks' multipoles.
    blocks: Vec<NearBlock>,
    block_re: Vec<f64>,
    block_im: Vec<f64>,
    /// Scratch: a block's sums in lanes of nodes.
    lanes_re: Vec<[f64; LANES]>,
    lanes_im: Vec<[f64; LANES]>,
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
        self.blocks.clear();
        self.block_re.clear();
        self.block_im.clear();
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
        self.build_blocks(targets, nx, ny, mu);
    }

    /// Cuts the near runs into blocks and builds each block's multipole to
    /// the order its nearest far target needs.
    fn build_blocks(&mut self, targets: &[Vector2<f64>], nx: &[f64], ny: &[f64], mu: &[f64]) {
        let theta2 = LOCAL_THETA * LOCAL_THETA;
        for &(run_s, run_e) in &self.near {
            let mut s = run_s;
            while s < run_e {
                let e = (s + NEAR_BLOCK).min(run_e);
                let (mut lo, mut hi) = (Vector2::new(nx[s], ny[s]), Vector2::new(nx[s], ny[s]));
                for n in s..=e {
                    let p = Vector2::new(nx[n], ny[n]);
                    lo = lo.inf(&p);
                    hi = hi.sup(&p);
                }
                let c = 0.5 * (lo + hi);
                let radius2 = (s..=e).fold(0.0_f64, |r, n| {
                    r.max((nx[n] - c.x).powi(2) + (ny[n] - c.y).powi(2))
                });
                // The nearest target far from the block: the largest t².
                let nearest = targets.iter().fold(f64::INFINITY, |m, p| {
                    let d2 = (p.x - c.x) * (p.x - c.x) + (p.y - c.y) * (p.y - c.y);
                    if radius2 < theta2 * d2 && d2 < m {
                        d2
                    } else {
                        m
                    }
                });
                let order = if nearest.is_finite() {
                    order_at(radius2 / nearest)
                } else {
                    0
                };
                let start = self.block_re.len();
                self.block_re.resize(start + order, 0.0);
                self.block_im.resize(start + order, 0.0);
                if order > 0 {
                    // The nodes' power sequences in lanes of four nodes,
                    // the lanes summed in order at the end.
                    let (acc_re, acc_im) = (&mut self.lanes_re, &mut self.lanes_im);
                    acc_re.clear();
                    acc_im.clear();
                    acc_re.resize(order, [0.0; LANES]);
                    acc_im.resize(order, [0.0; LANES]);
                    for n0 in (s..=e).step_by(LANES) {
                        let (mut dr, mut di) = ([0.0; LANES], [0.0; LANES]);
                        let (mut kr, mut ki) = ([0.0; LANES], [0.0; LANES]);
                        for l in 0..LANES {
                            let n = n0 + l;
                            if n > e {
                                continue;
                            }
                            let leaving = if n < e { mu[n] } else { 0.0 };
                            let reaching = if n > s { mu[n - 1] } else { 0.0 };
                            let weight = leaving - reaching;
                            dr[l] = nx[n] - c.x;
                            di[l] = ny[n] - c.y;
                            kr[l] = dr[l] * weight;
                            ki[l] = di[l] * weight;
                        }
                        for (ar, ai) in acc_re.iter_mut().zip(acc_im.iter_mut()) {
                            for l in 0..LANES {
                                ar[l] += kr[l];
                                ai[l] += ki[l];
                                let r = kr[l] * dr[l] - ki[l] * di[l];
                                ki[l] = kr[l] * di[l] + ki[l] * dr[l];
                                kr[l] = r;
                            }
                        }
                    }
                    let (re, im) = (&mut self.block_re[start..], &mut self.block_im[start..]);
                    for (k, ((re, im), (ar, ai))) in re
                        .iter_mut()
                        .zip(im.iter_mut())
                        .zip(acc_re.iter().zip(acc_im.iter()))
                        .enumerate()
                    {
                        let inv = 1.0 / (k + 1) as f64;
                        *re = ((ar[0] + ar[1]) + (ar[2] + ar[3])) * inv;
                        *im = ((ai[0] + ai[1]) + (ai[2] + ai[3])) * inv;
                    }
                }
                self.blocks.push(NearBlock {
                    s,
                    e,
                    centre: c,
                    radius2,
                    start,
                    order,
                });
                s = e;
            }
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
        self.add_far4(tx, ty, w);
    }

    /// [`ChainLocal::add4`] with the near runs in blocks (module
    /// documentation): a block every target of the batch is far from by its
    /// multipole, the others directly. The targets must be those of
    /// [`ChainLocal::build`].
    pub fn add4_blocks(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
        nx: &[f64],
        ny: &[f64],
        mu: &[f64],
        w: &mut [f64; LANES],
    ) {
        let theta2 = LOCAL_THETA * LOCAL_THETA;
        for b in &self.blocks {
            let (s, e) = (b.s, b.e);
            let wr: [f64; LANES] = std::array::from_fn(|l| tx[l] - b.centre.x);
            let wi: [f64; LANES] = std::array::from_fn(|l| ty[l] - b.centre.y);
            let d2: [f64; LANES] = std::array::from_fn(|l| wr[l] * wr[l] + wi[l] * wi[l]);
            let far = b.order > 0 && d2.iter().all(|d2| b.radius2 < theta2 * d2);
            if !far {
                chain_run4(tx, ty, &nx[s..=e], &ny[s..=e], &mu[s..e], w);
                continue;
            }
            let t2 = d2.iter().fold(0.0_f64, |t, d2| t.max(b.radius2 / d2));
            let p = order_at(t2).min(b.order);
            let (re, im) = (&self.block_re[b.start..], &self.block_im[b.start..]);
            // u = 1/(z − c); Horner: Σ_k M_k uᵏ = u (M_1 + u (M_2 + … + u M_p)).
            let ur: [f64; LANES] = std::array::from_fn(|l| wr[l] / d2[l]);
            let ui: [f64; LANES] = std::array::from_fn(|l| -wi[l] / d2[l]);
            let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
            for k in (0..p).rev() {
                for l in 0..LANES {
                    let r = ar[l] + re[k];
                    let i = ai[l] + im[k];
                    ar[l] = r * ur[l] - i * ui[l];
                    ai[l] = r * ui[l] + i * ur[l];
                }
            }
            for l in 0..LANES {
                w[l] += ai[l];
            }
        }
        self.add_far4(tx, ty, w);
    }

    /// Adds the far field (the constant and the local expansion) at four
    /// targets to `w`.
    fn add_far4(&self, tx: &[f64; LANES], ty: &[f64; LANES], w: &mut [f64; LANES]) {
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

    /// The number of near blocks and of those with a multipole (some target
    /// far from them), for diagnostics.
    pub fn near_blocks(&self) -> (usize, usize) {
        let expanded = self.blocks.iter().filter(|b| b.order > 0).count();
        (self.blocks.len(), expanded)
    }
}

/// Bins per unit t of [`ORDER_TABLE`].
const ORDER_BINS: usize = 256;

/// `node_order` at the upper edge of each bin of t below [`LOCAL_THETA`].
const ORDER_TABLE: [u8; ORDER_BINS / 2 + 1] = {
    let mut table = [0; ORDER_BINS / 2 + 1];
    let mut i = 0;
    while i < table.len() {
        table[i] = node_order((i + 1) as f64 / ORDER_BINS as f64) as u8;
        i += 1;
    }
    table
};

/// An order that meets the bound of `node_order` at every t with t² ≤ `t2`
/// (t < [`LOCAL_THETA`]): the lowest order at the upper edge of t's bin of
/// width 1/256, from a table (at most two above the lowest from t = 1/64;
/// test below).
#[inline]
pub(super) fn order_at(t2: f64) -> usize {
    let bin = (t2.sqrt() * ORDER_BINS as f64) as usize;
    ORDER_TABLE
        .get(bin)
        .map_or(LOCAL_MAX_ORDER, |&p| p as usize)
}

/// The lowest order p ≥ 1 with t^(p+1)/((p+1)(1 − t)) ≤ [`LOCAL_TOLERANCE`],
/// at most [`LOCAL_MAX_ORDER`].
pub(super) const fn node_order(t: f64) -> usize {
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
    fn the_order_table_meets_the_bound_a_few_orders_above_the_lowest() {
        let bound = |t: f64, p: usize| t.powi(p as i32 + 1) / ((p + 1) as f64 * (1.0 - t));
        for i in 1..50_000 {
            let t = LOCAL_THETA * i as f64 / 50_000.0;
            let p = order_at(t * t);
            assert!(bound(t, p) <= LOCAL_TOLERANCE, "t = {t}, p = {p}");
            // At most the order of a bin further on, and from t = 1/64 at
            // most two orders more than needed.
            assert!(p <= node_order(t + 1.0 / 128.0), "t = {t}, p = {p}");
            assert!(t < 1.0 / 64.0 || p <= node_order(t) + 2, "t = {t}, p = {p}");
        }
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
