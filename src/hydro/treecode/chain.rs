//! The potential of the free wake's doublet chain at the body, by a treecode
//! on complex multipole expansions.
//!
//! The wake enters the body problem as a chain of constant doublet panels
//! (see [`crate::hydro::FlowSolver::solve`]); a panel a → b of strength μ has
//! potential φ = (μ/2π) Im[ln(z − b) − ln(z − a)]. Outside a disc about c that
//! holds both ends, with a′ = a − c, b′ = b − c and w = z − c,
//!
//! ```text
//! ln(z − b) − ln(z − a) = Σ_{n≥1} (a′ⁿ − b′ⁿ) / (n wⁿ),
//! ```
//!
//! analytic, with no logarithmic term, so a cluster of panels has the ordinary
//! multipole expansion φ = (1/2π) Im Σ_{n=1}^{p} C_n w⁻ⁿ with
//! C_n = Σ μ (a′ⁿ − b′ⁿ)/n, and its imaginary part is the principal subtended
//! angle the direct formula gives. Parents' coefficients come from their
//! children's by the shift C_m = Σ_{n≤m} binom(m−1, n−1) dᵐ⁻ⁿ C′_n
//! (d = c′ − c). The truncation error is below 2 Σ|μ| θ^(p+1) / ((p+1)(1 − θ))
//! / 2π for a cluster accepted with r < θ|w| (Greengard & Rokhlin's bound).
//!
//! ## Reference
//! Greengard, L. & Rokhlin, V., "A fast algorithm for particle simulations",
//! J. Comput. Phys. 73 (1987) 325–348 (2-D complex multipole expansions and
//! their translation).

use nalgebra::{Complex, Vector2};

use super::kernels::fast_atan2;
use super::tree::{Node, Tree, Visit};
use super::TreecodeParams;
use crate::hydro::influence::{cross, INV_2PI};

/// The chain's acceptance parameter as a fraction of [`TreecodeParams::theta`].
pub const CHAIN_THETA_FACTOR: f64 = 0.5;

/// A constant doublet panel from `a` to `b` of strength `mu`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubletSegment {
    /// Start of the panel.
    pub a: Vector2<f64>,
    /// End of the panel.
    pub b: Vector2<f64>,
    /// Doublet strength (the circulation beyond the panel), m²/s.
    pub mu: f64,
}

/// Buffers of the chain treecode. Rebuilt by [`ChainTreecode::build`].
#[derive(Clone, Debug, Default)]
pub struct ChainTreecode {
    tree: Tree,
    segments: Vec<DoubletSegment>,
    mids: Vec<Vector2<f64>>,
    /// p coefficients per node (C_1 … C_p).
    coeffs: Vec<Complex<f64>>,
    params: TreecodeParams,
}

impl ChainTreecode {
    /// An empty treecode (buffers only).
    pub fn new() -> Self {
        Self::default()
    }

    /// Builds the tree and the expansions of `segments`.
    pub fn build(&mut self, params: &TreecodeParams, segments: &[DoubletSegment]) {
        self.params = *params;
        self.mids.clear();
        self.mids.extend(segments.iter().map(|s| 0.5 * (s.a + s.b)));
        self.tree
            .build(&self.mids, params.leaf, &|i, c: &Vector2<f64>| {
                (segments[i].a - c).norm().max((segments[i].b - c).norm())
            });
        self.segments.clear();
        self.segments
            .extend(self.tree.order.iter().map(|&i| segments[i]));
        let p = params.order.max(1);
        self.coeffs.clear();
        self.coeffs
            .resize(self.tree.nodes.len() * p, Complex::new(0.0, 0.0));
        for id in (0..self.tree.nodes.len()).rev() {
            let node = self.tree.nodes[id];
            let (head, tail) = self.coeffs.split_at_mut((id + 1) * p);
            let c = &mut head[id * p..];
            let centre = Complex::new(node.centre.x, node.centre.y);
            if node.is_leaf() {
                for s in &self.segments[node.start..node.end] {
                    let a = Complex::new(s.a.x, s.a.y) - centre;
                    let b = Complex::new(s.b.x, s.b.y) - centre;
                    let (mut an, mut bn) = (a, b);
                    for (n, cn) in c.iter_mut().enumerate() {
                        *cn += (an - bn) * (s.mu / (n + 1) as f64);
                        an *= a;
                        bn *= b;
                    }
                }
            } else {
                for child in [node.first, node.second] {
                    let cc = &tail[(child - id - 1) * p..(child - id) * p];
                    let ch = self.tree.nodes[child].centre;
                    let d = Complex::new(ch.x, ch.y) - centre;
                    shift(d, cc, c);
                }
            }
        }
    }

    /// Potential at `x` of the segments of the last build.
    pub fn potential(&self, x: &Vector2<f64>) -> f64 {
        let p = self.params.order.max(1);
        // Half the velocity treecode's θ: a solve has few targets, so the
        // cost is in the build and the tighter criterion is nearly free.
        let theta = CHAIN_THETA_FACTOR * self.params.theta;
        let theta2 = theta * theta;
        let z = Complex::new(x.x, x.y);
        let (mut far, mut near) = (0.0, 0.0);
        let accept =
            |node: &Node| node.radius * node.radius < theta2 * (x - node.centre).norm_squared();
        self.tree
            .traverse(p, accept, |id, node, visit| match visit {
                Visit::Far => {
                    let w = z - Complex::new(node.centre.x, node.centre.y);
                    let iw = w.inv();
                    let mut acc = Complex::new(0.0, 0.0);
                    for cn in self.coeffs[id * p..(id + 1) * p].iter().rev() {
                        acc = (acc + cn) * iw;
                    }
                    far += acc.im;
                }
                Visit::Near => {
                    for s in &self.segments[node.start..node.end] {
                        let (ra, rb) = (x - s.a, x - s.b);
                        near += s.mu * fast_atan2(cross(&ra, &rb), ra.dot(&rb));
                    }
                }
            });
        (near + far) * INV_2PI
    }
}

/// Adds to `parent` (about c) the expansion `child` (about c′ = c + d).
fn shift(d: Complex<f64>, child: &[Complex<f64>], parent: &mut [Complex<f64>]) {
    let p = child.len();
    // C_m = Σ_{n=1}^{m} binom(m−1, n−1) d^(m−n) C′_n, by rows of Pascal's triangle.
    let mut dpow = vec![Complex::new(1.0, 0.0); p];
    for k in 1..p {
        dpow[k] = dpow[k - 1] * d;
    }
    let mut binom = vec![0.0; p];
    for m in 1..=p {
        // binom holds binom(m−1, j) for j = 0..m−1.
        if m == 1 {
            binom[0] = 1.0;
        } else {
            for j in (1..m).rev() {
                binom[j] += binom[j - 1];
            }
        }
        let mut acc = Complex::new(0.0, 0.0);
        for n in 1..=m {
            acc += child[n - 1] * dpow[m - n] * binom[n - 1];
        }
        parent[m - 1] += acc;
    }
}
