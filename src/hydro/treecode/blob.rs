//! The Taylor treecode for the velocity induced by Krasny-blob vortices.
//!
//! The kernel K_δ(d) = ẑ × d / (2π(|d|² + δ²)) is expanded itself (not the point
//! vortex), so the far field keeps the blob's δ²/r² correction exactly up to the
//! truncation of the series. With g(d) = 1/(|d|² + δ²), K_δ = (−d_y g, d_x g)/2π.
//! For a cluster with centre c and a target x, R = x − c and h_j = c − y_j:
//!
//! ```text
//! u(x) = Σ_j Γ_j K_δ(R + h_j) ≈ Σ_{|k|≤p} M_k T_k(R),   M_k = Σ_j Γ_j h_j^k
//! ```
//!
//! (multi-indices k = (k₁, k₂), h^k = h₁^k₁ h₂^k₂). The Taylor coefficients
//! a_k = D^k g / k! follow from g·ρ² = 1, ρ²(R + h) = ρ² + 2R₁h₁ + h₁² + 2R₂h₂ + h₂²:
//!
//! ```text
//! a_0 = 1/ρ²,   a_k = −(2R₁ a_{k−e₁} + a_{k−2e₁} + 2R₂ a_{k−e₂} + a_{k−2e₂}) / ρ²
//! ```
//!
//! and those of d₁g and d₂g are R₁a_k + a_{k−e₁} and R₂a_k + a_{k−e₂}, so
//! 2π u = (−(R₂ A + B₂), R₁ A + B₁) with A = Σ M_k a_k, B_i = Σ M_{k+e_i} a_k.
//! Leaf moments are summed directly, parents' by the binomial shift of their
//! children's (h = (c − c′) + h′).
//!
//! A cluster of radius r (largest |y_j − c|) is used through its expansion when
//! r < θ|R| (the multipole acceptance criterion), and summed directly when it
//! holds fewer vortices than its expansion has terms. The truncation error
//! falls as θ^(p+1); see `tests` and docs/performance.md for the measured
//! error against order p.
//!
//! ## Reference
//! Lindsay, K. & Krasny, R., "A particle method and adaptive treecode for vortex
//! sheet motion in three-dimensional flow", J. Comput. Phys. 172 (2001) 879–907
//! (Cartesian Taylor treecode for a regularised kernel, with recurrence relations
//! for the coefficients); Barnes, J. & Hut, P., Nature 324 (1986) 446–449.

use nalgebra::Vector2;
use rayon::prelude::*;

use super::kernels::{blob_sum4, for_lanes, LANES};
use super::tree::{Node, Tree, Visit};
use super::TreecodeParams;
use crate::hydro::influence::INV_2PI;

/// Largest order the treecode accepts.
pub const MAX_ORDER: usize = 24;
const SIDE: usize = MAX_ORDER + 1;

/// Buffers of the blob treecode: the tree, the sources in tree order and the
/// moments of every cluster. Rebuilt by [`BlobTreecode::build`] for each set of sources.
#[derive(Clone, Debug, Default)]
pub struct BlobTreecode {
    tree: Tree,
    sx: Vec<f64>,
    sy: Vec<f64>,
    sg: Vec<f64>,
    /// (p+1)² moments per node, M[k₁(p+1) + k₂], zero outside k₁ + k₂ ≤ p.
    moments: Vec<f64>,
    params: TreecodeParams,
    delta2: f64,
    points: Vec<Vector2<f64>>,
}

impl BlobTreecode {
    /// An empty treecode (buffers only).
    pub fn new() -> Self {
        Self::default()
    }

    /// Builds the tree and the moments for vortices at (`x`, `y`) with
    /// circulations `gamma`, core radius² `delta2`.
    pub fn build(
        &mut self,
        params: &TreecodeParams,
        x: &[f64],
        y: &[f64],
        gamma: &[f64],
        delta2: f64,
    ) {
        debug_assert!(params.order <= MAX_ORDER);
        debug_assert!(x.len() == y.len() && y.len() == gamma.len());
        self.params = *params;
        self.delta2 = delta2;
        self.points.clear();
        self.points
            .extend(x.iter().zip(y).map(|(a, b)| Vector2::new(*a, *b)));
        let pts = &self.points;
        self.tree
            .build(pts, params.leaf, &|i, c: &Vector2<f64>| (pts[i] - c).norm());
        self.sx.clear();
        self.sy.clear();
        self.sg.clear();
        for &i in &self.tree.order {
            self.sx.push(x[i]);
            self.sy.push(y[i]);
            self.sg.push(gamma[i]);
        }
        let p = params.order;
        let w = (p + 1) * (p + 1);
        self.moments.clear();
        self.moments.resize(self.tree.nodes.len() * w, 0.0);
        // Pre-order: children follow their parent, so a reverse sweep meets
        // every child before its parent.
        for id in (0..self.tree.nodes.len()).rev() {
            let node = self.tree.nodes[id];
            let (head, tail) = self.moments.split_at_mut((id + 1) * w);
            let m = &mut head[id * w..];
            if node.is_leaf() {
                leaf_moments(
                    p,
                    &node.centre,
                    &self.sx[node.start..node.end],
                    &self.sy[node.start..node.end],
                    &self.sg[node.start..node.end],
                    m,
                );
            } else {
                for child in [node.first, node.second] {
                    let c = &tail[(child - id - 1) * w..(child - id) * w];
                    shift_moments(p, &(node.centre - self.tree.nodes[child].centre), c, m);
                }
            }
        }
    }

    /// Velocity at `x` induced by the sources of the last build.
    pub fn velocity(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let p = self.params.order;
        let w = (p + 1) * (p + 1);
        let n_terms = (p + 1) * (p + 2) / 2;
        let theta2 = self.params.theta * self.params.theta;
        let (mut u, mut v) = (0.0, 0.0);
        let accept =
            |node: &Node| node.radius * node.radius < theta2 * (x - node.centre).norm_squared();
        self.tree.traverse(n_terms, accept, |id, node, visit| {
            let (du, dv) = match visit {
                Visit::Far => taylor(
                    p,
                    &(x - node.centre),
                    self.delta2,
                    &self.moments[id * w..(id + 1) * w],
                ),
                Visit::Near => blob_sum(
                    x,
                    &self.sx[node.start..node.end],
                    &self.sy[node.start..node.end],
                    &self.sg[node.start..node.end],
                    self.delta2,
                ),
            };
            u += du;
            v += dv;
        });
        Vector2::new(u * INV_2PI, v * INV_2PI)
    }

    /// Velocities (times 2π) at four targets that share one traversal: a
    /// cluster is expanded only if it is accepted for all four, and a leaf or
    /// small cluster is summed directly for all four in SIMD lanes. A target's
    /// value depends on the batch it is evaluated in (which clusters are
    /// expanded for it), never on the thread count.
    pub fn velocity4(&self, tx: &[f64; LANES], ty: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
        let p = self.params.order;
        let w = (p + 1) * (p + 1);
        let n_terms = (p + 1) * (p + 2) / 2;
        let theta2 = self.params.theta * self.params.theta;
        let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
        let accept = |node: &Node| {
            let rr2 = node.radius * node.radius;
            (0..LANES).all(|l| {
                let (dx, dy) = (tx[l] - node.centre.x, ty[l] - node.centre.y);
                rr2 < theta2 * (dx * dx + dy * dy)
            })
        };
        self.tree
            .traverse(n_terms, accept, |id, node, visit| match visit {
                Visit::Far => {
                    let m = &self.moments[id * w..(id + 1) * w];
                    for l in 0..LANES {
                        let r = Vector2::new(tx[l], ty[l]) - node.centre;
                        let (du, dv) = taylor(p, &r, self.delta2, m);
                        u[l] += du;
                        v[l] += dv;
                    }
                }
                Visit::Near => {
                    let (du, dv) = blob_sum4(
                        tx,
                        ty,
                        &self.sx[node.start..node.end],
                        &self.sy[node.start..node.end],
                        &self.sg[node.start..node.end],
                        self.delta2,
                    );
                    for l in 0..LANES {
                        u[l] += du[l];
                        v[l] += dv[l];
                    }
                }
            });
        (u, v)
    }

    /// Velocities at every target, in lane batches of consecutive targets
    /// ([`BlobTreecode::velocity4`]), in parallel over blocks of batches (the
    /// result does not depend on the thread count).
    pub fn velocities(&self, targets: &[Vector2<f64>], out: &mut [Vector2<f64>]) {
        lane_map(targets, out, |bx, by| self.velocity4(bx, by));
    }
}

/// Applies a lane kernel (velocity times 2π at four targets) to every target,
/// in parallel over blocks of lane batches.
fn lane_map(
    targets: &[Vector2<f64>],
    out: &mut [Vector2<f64>],
    f: impl Fn(&[f64; LANES], &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) + Sync,
) {
    out.par_chunks_mut(16 * LANES)
        .zip(targets.par_chunks(16 * LANES))
        .for_each(|(o, t)| {
            let tx: Vec<f64> = t.iter().map(|p| p.x).collect();
            let ty: Vec<f64> = t.iter().map(|p| p.y).collect();
            for_lanes(&tx, &ty, |i, bx, by| {
                let (u, v) = f(bx, by);
                let m = (t.len() - i).min(LANES);
                for l in 0..m {
                    o[i + l] = Vector2::new(u[l] * INV_2PI, v[l] * INV_2PI);
                }
            });
        });
}

/// The direct sum Σ_k Γ_k ẑ × (x − x_k) / (2π(|x − x_k|² + δ²)), the oracle of
/// the treecode, in lanes of targets, parallel over blocks of lanes.
pub fn direct_velocities(
    x: &[f64],
    y: &[f64],
    gamma: &[f64],
    delta2: f64,
    targets: &[Vector2<f64>],
    out: &mut [Vector2<f64>],
) {
    lane_map(targets, out, |bx, by| {
        blob_sum4(bx, by, x, y, gamma, delta2)
    });
}

/// Σ_k Γ_k (−(y − y_k), x − x_k) / (|x − x_k|² + δ²) (without the 1/2π) at one
/// target.
#[inline]
fn blob_sum(x: &Vector2<f64>, sx: &[f64], sy: &[f64], sg: &[f64], delta2: f64) -> (f64, f64) {
    let (mut u, mut v) = (0.0, 0.0);
    for ((px, py), g) in sx.iter().zip(sy).zip(sg) {
        let dx = x.x - px;
        let dy = x.y - py;
        let f = g / (dx * dx + dy * dy + delta2);
        u -= dy * f;
        v += dx * f;
    }
    (u, v)
}

/// M_k = Σ_j Γ_j h_j^k, h_j = c − y_j, for k₁ + k₂ ≤ p.
fn leaf_moments(p: usize, c: &Vector2<f64>, x: &[f64], y: &[f64], g: &[f64], m: &mut [f64]) {
    let mut px = [0.0; SIDE];
    let mut py = [0.0; SIDE];
    m.fill(0.0);
    for ((xj, yj), gj) in x.iter().zip(y).zip(g) {
        let (h1, h2) = (c.x - xj, c.y - yj);
        px[0] = *gj;
        py[0] = 1.0;
        for k in 1..=p {
            px[k] = px[k - 1] * h1;
            py[k] = py[k - 1] * h2;
        }
        for k1 in 0..=p {
            let row = &mut m[k1 * (p + 1)..k1 * (p + 1) + (p + 1 - k1)];
            for (k2, mk) in row.iter_mut().enumerate() {
                *mk += px[k1] * py[k2];
            }
        }
    }
}

/// Adds to `parent` the moments `child` shifted by d = c_parent − c_child:
/// M_k = Σ_{l≤k} C(k₁,l₁) C(k₂,l₂) d^(k−l) M′_l, separably in the two axes.
fn shift_moments(p: usize, d: &Vector2<f64>, child: &[f64], parent: &mut [f64]) {
    let s = p + 1;
    let mut dx = [0.0; SIDE];
    let mut dy = [0.0; SIDE];
    dx[0] = 1.0;
    dy[0] = 1.0;
    for k in 1..=p {
        dx[k] = dx[k - 1] * d.x;
        dy[k] = dy[k - 1] * d.y;
    }
    let binom = binomials();
    // Along x: t[k₁][l₂] = Σ_{l₁≤k₁} C(k₁,l₁) dx^(k₁−l₁) M′[l₁][l₂].
    let mut t = [0.0; SIDE * SIDE];
    for k1 in 0..=p {
        for l2 in 0..=p - k1 {
            let mut acc = 0.0;
            for l1 in 0..=k1 {
                acc += binom[k1][l1] * dx[k1 - l1] * child[l1 * s + l2];
            }
            t[k1 * s + l2] = acc;
        }
    }
    // Along y.
    for k1 in 0..=p {
        for k2 in 0..=p - k1 {
            let mut acc = 0.0;
            for l2 in 0..=k2 {
                acc += binom[k2][l2] * dy[k2 - l2] * t[k1 * s + l2];
            }
            parent[k1 * s + k2] += acc;
        }
    }
}

/// Pascal's triangle up to [`MAX_ORDER`].
fn binomials() -> &'static [[f64; SIDE]; SIDE] {
    static TABLE: std::sync::OnceLock<[[f64; SIDE]; SIDE]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut b = [[0.0; SIDE]; SIDE];
        for n in 0..SIDE {
            b[n][0] = 1.0;
            for k in 1..=n {
                b[n][k] = b[n - 1][k - 1] + if k < n { b[n - 1][k] } else { 0.0 };
            }
        }
        b
    })
}

/// The far-field sum (without 1/2π) of a cluster with moments `m` at R: the
/// coefficients a_k row by row (k₁ fixed, k₂ rising) by the recurrence, then the
/// three contractions A, B₁, B₂.
#[inline]
fn taylor(p: usize, r: &Vector2<f64>, delta2: f64, m: &[f64]) -> (f64, f64) {
    let s = p + 1;
    let ninv = -1.0 / (r.norm_squared() + delta2);
    let (tx, ty) = (2.0 * r.x, 2.0 * r.y);
    let mut a = [0.0; SIDE * SIDE];
    for k1 in 0..=p {
        let row = k1 * s;
        let len = s - k1;
        // The part from the lower rows (k − e₁, k − 2e₁).
        if k1 == 0 {
            a[0] = -ninv;
        } else if k1 == 1 {
            for k2 in 0..len {
                a[row + k2] = tx * a[k2];
            }
        } else {
            for k2 in 0..len {
                a[row + k2] = tx * a[row - s + k2] + a[row - 2 * s + k2];
            }
        }
        // Along the row (k − e₂, k − 2e₂), then the scaling by −1/ρ².
        let start = if k1 == 0 { 1 } else { 0 };
        for k2 in start..len {
            let mut acc = a[row + k2];
            if k2 >= 1 {
                acc += ty * a[row + k2 - 1];
            }
            if k2 >= 2 {
                acc += a[row + k2 - 2];
            }
            a[row + k2] = acc * ninv;
        }
    }
    let (mut big_a, mut b1, mut b2) = (0.0, 0.0, 0.0);
    for k1 in 0..=p {
        let row = k1 * s;
        let len = s - k1;
        for k2 in 0..len {
            big_a += m[row + k2] * a[row + k2];
        }
        for k2 in 0..len - 1 {
            b1 += m[row + s + k2] * a[row + k2];
            b2 += m[row + k2 + 1] * a[row + k2];
        }
    }
    (-(r.y * big_a + b2), r.x * big_a + b1)
}
