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
//! σ_{k−1}/t_{k−1} − σ_k/t_k, so a build costs one power sequence a node.
//! Truncated at n = p − 1 its error is below Σ σ l t^p / (1 − t) / 2π|w|
//! at a target with r = t|w|. Targets nearer than r/θ are summed panel by
//! panel (or by [`SourceGroups`]).
//!
//! ## Cost
//!
//! Both the build and the evaluation are chains of complex multiply–adds,
//! which one at a time are bound by the multiply's latency, not by the
//! arithmetic: a build runs the power sequences of [`BUILD_LANES`] nodes
//! side by side (their sums added lane by lane in a fixed order), and an
//! evaluation splits Horner's rule into [`CHAINS`] independent chains in
//! w^(−CHAINS) ([`multipole_sum4`]). The whole body's expansion is
//! evaluated at each batch of targets to the lowest order whose bound at
//! the batch's nearest target stays under the bound of the full
//! [`ORDER`] terms at the acceptance limit t = θ: far batches take fewer
//! terms, none is less accurate than with a fixed order. Both are the
//! same sums as one chain in another order: round-off.

use nalgebra::Vector2;

use super::blob::MAX_ORDER;
use super::kernels::{blob_sum4, SourcePanels, LANES};
use super::local::{order_at, LOCAL_MAX_ORDER, LOCAL_THETA};
use crate::hydro::influence::INV_2PI;

/// Most terms of the body's source expansion: one cluster, so the highest
/// order costs little and keeps its error (θ^p) far below the wake sums'.
const ORDER: usize = MAX_ORDER;

/// Nodes whose power sequences a multipole build runs side by side.
pub const BUILD_LANES: usize = 2 * LANES;

/// Independent Horner chains of a multipole's evaluation.
pub const CHAINS: usize = 2;

/// The nodes of an expansion about its centre, z_k, and their weights W_k,
/// as structure-of-arrays padded to whole [`BUILD_LANES`] batches (the
/// padding at z = 0 with zero weight).
#[derive(Clone, Debug, Default)]
struct Nodes {
    zr: Vec<f64>,
    zi: Vec<f64>,
    wr: Vec<f64>,
    wi: Vec<f64>,
}

impl Nodes {
    fn clear(&mut self) {
        self.zr.clear();
        self.zi.clear();
        self.wr.clear();
        self.wi.clear();
    }

    fn push(&mut self, z: Vector2<f64>, w: (f64, f64)) {
        self.zr.push(z.x);
        self.zi.push(z.y);
        self.wr.push(w.0);
        self.wi.push(w.1);
    }

    fn pad(&mut self) {
        let n = self.zr.len().next_multiple_of(BUILD_LANES);
        for v in [&mut self.zr, &mut self.zi, &mut self.wr, &mut self.wi] {
            v.resize(n, 0.0);
        }
    }

    /// D_n = (1/(n+1)) Σ_k W_k z_k^(n+1) into `re[n]`, `im[n]`, n below
    /// their length: [`BUILD_LANES`] nodes at a time, each batch's lanes
    /// added pairwise and the batches in order.
    fn power_sums(&self, re: &mut [f64], im: &mut [f64]) {
        re.fill(0.0);
        im.fill(0.0);
        let batches = self
            .zr
            .chunks_exact(BUILD_LANES)
            .zip(self.zi.chunks_exact(BUILD_LANES))
            .zip(self.wr.chunks_exact(BUILD_LANES))
            .zip(self.wi.chunks_exact(BUILD_LANES));
        for (((zr, zi), wr), wi) in batches {
            let (mut kr, mut ki) = ([0.0; BUILD_LANES], [0.0; BUILD_LANES]);
            for l in 0..BUILD_LANES {
                kr[l] = wr[l] * zr[l] - wi[l] * zi[l];
                ki[l] = wr[l] * zi[l] + wi[l] * zr[l];
            }
            for (re, im) in re.iter_mut().zip(im.iter_mut()) {
                *re += lane_sum(&kr);
                *im += lane_sum(&ki);
                for l in 0..BUILD_LANES {
                    let r = kr[l] * zr[l] - ki[l] * zi[l];
                    ki[l] = kr[l] * zi[l] + ki[l] * zr[l];
                    kr[l] = r;
                }
            }
        }
        for (n, (re, im)) in re.iter_mut().zip(im.iter_mut()).enumerate() {
            let inv = 1.0 / (n + 1) as f64;
            *re *= inv;
            *im *= inv;
        }
    }
}

/// The lanes of a build batch added pairwise.
#[inline(always)]
fn lane_sum(a: &[f64; BUILD_LANES]) -> f64 {
    ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]))
}

/// Σ_{n<p} D_n xⁿ⁺¹ at four points x (complex, in lanes; p = `re.len()`,
/// D_n = (`re[n]`, `im[n]`)): Horner's rule split into [`CHAINS`] chains
/// in y = x^CHAINS, chain r summing the D_n with n ≡ r, so that each step
/// has CHAINS independent products, and Σ_r x^(r+1) A_r(y) at the end.
#[inline(always)]
pub fn multipole_sum4(
    re: &[f64],
    im: &[f64],
    xr: &[f64; LANES],
    xi: &[f64; LANES],
) -> ([f64; LANES], [f64; LANES]) {
    debug_assert_eq!(re.len(), im.len());
    // x, x², …, x^CHAINS.
    let (mut pr, mut pi) = ([*xr; CHAINS], [*xi; CHAINS]);
    for c in 1..CHAINS {
        for l in 0..LANES {
            pr[c][l] = pr[c - 1][l] * xr[l] - pi[c - 1][l] * xi[l];
            pi[c][l] = pr[c - 1][l] * xi[l] + pi[c - 1][l] * xr[l];
        }
    }
    let (yr, yi) = (pr[CHAINS - 1], pi[CHAINS - 1]);
    let q = re.len() / CHAINS;
    let (mut ar, mut ai) = ([[0.0; LANES]; CHAINS], [[0.0; LANES]; CHAINS]);
    for r in 0..re.len() - q * CHAINS {
        ar[r] = [re[q * CHAINS + r]; LANES];
        ai[r] = [im[q * CHAINS + r]; LANES];
    }
    let steps = re[..q * CHAINS]
        .chunks_exact(CHAINS)
        .zip(im[..q * CHAINS].chunks_exact(CHAINS))
        .rev();
    for (dr, di) in steps {
        for r in 0..CHAINS {
            for l in 0..LANES {
                let (a, b) = (ar[r][l], ai[r][l]);
                ar[r][l] = (a * yr[l] - b * yi[l]) + dr[r];
                ai[r][l] = (a * yi[l] + b * yr[l]) + di[r];
            }
        }
    }
    let (mut sr, mut si) = ([0.0; LANES], [0.0; LANES]);
    for r in 0..CHAINS {
        for l in 0..LANES {
            sr[l] += pr[r][l] * ar[r][l] - pi[r][l] * ai[r][l];
            si[l] += pr[r][l] * ai[r][l] + pi[r][l] * ar[r][l];
        }
    }
    (sr, si)
}

/// The weight σ t̄ of panel k (σ/t with |t| = 1), zero beyond the panels
/// or on a panel of zero length.
fn panel_scale(nodes: &[Vector2<f64>], sigma: &[f64], k: usize) -> (f64, f64) {
    match (sigma.get(k), nodes.get(k + 1)) {
        (Some(s), Some(b)) => {
            let d = b - nodes[k];
            let l = d.norm();
            if l == 0.0 {
                (0.0, 0.0)
            } else {
                (d.x * (*s / l), -d.y * (*s / l))
            }
        }
        _ => (0.0, 0.0),
    }
}

/// The multipole of the source panels about the centre of their bounding box.
#[derive(Clone, Debug, Default)]
pub struct SourceExpansion {
    centre: Vector2<f64>,
    radius: f64,
    /// D_0 … D_{order−1}.
    re: Vec<f64>,
    im: Vec<f64>,
    /// The acceptance θ the orders of [`SourceExpansion::velocity4`] are for
    /// and its bound per unit Σσl/2π|w|, θ^ORDER/(1 − θ).
    theta: f64,
    tolerance: f64,
    nodes: Nodes,
}

impl SourceExpansion {
    /// Builds the expansion of the panels `nodes[k] → nodes[k+1]` with
    /// strengths `sigma[k]`, for targets beyond radius/`theta`.
    pub fn build(&mut self, nodes: &[Vector2<f64>], sigma: &[f64], theta: f64) {
        self.set_theta(theta);
        self.build_runs(nodes, sigma, &[(0, sigma.len())], |_| ORDER);
    }

    /// [`SourceExpansion::build`] to the order that the nearest of the
    /// targets (`tx`, `ty`) beyond radius/θ needs (none if no target is):
    /// what [`SourceExpansion::velocity4`] reads at those targets.
    pub fn build_for(
        &mut self,
        nodes: &[Vector2<f64>],
        sigma: &[f64],
        theta: f64,
        tx: &[f64],
        ty: &[f64],
    ) {
        self.set_theta(theta);
        self.build_runs(nodes, sigma, &[(0, sigma.len())], |e| {
            let nearest = tx.iter().zip(ty).fold(f64::INFINITY, |m, (x, y)| {
                let n2 = e.distance2(*x, *y);
                if e.radius < theta * n2.sqrt() {
                    m.min(n2)
                } else {
                    m
                }
            });
            if nearest.is_finite() {
                e.order_for(e.radius / nearest.sqrt())
            } else {
                0
            }
        });
    }

    fn set_theta(&mut self, theta: f64) {
        self.theta = theta;
        self.tolerance = theta.powi(ORDER as i32) / (1.0 - theta);
    }

    /// |x − c|², as every acceptance test computes it.
    #[inline(always)]
    fn distance2(&self, x: f64, y: f64) -> f64 {
        let (rx, ry) = (x - self.centre.x, y - self.centre.y);
        rx * rx + ry * ry
    }

    /// The expansion of the runs of panels [a, b) of `runs` (their nodes
    /// a..=b) about the centre of their nodes' bounding box, to the order
    /// `order` gives with the centre and radius set.
    fn build_runs(
        &mut self,
        nodes: &[Vector2<f64>],
        sigma: &[f64],
        runs: &[(usize, usize)],
        order: impl FnOnce(&Self) -> usize,
    ) {
        let (mut lo, mut hi) = (nodes[runs[0].0], nodes[runs[0].0]);
        for &(a, b) in runs {
            for p in &nodes[a..=b] {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
        self.centre = 0.5 * (lo + hi);
        self.radius = runs.iter().fold(0.0_f64, |r, &(a, b)| {
            nodes[a..=b]
                .iter()
                .fold(r, |r, p| r.max((p - self.centre).norm()))
        });
        // Node k ends panel k − 1 and starts panel k: one power sequence a
        // node, weighted by σ/t of the panel it ends less that of the one it
        // starts (σ/t = σ t̄, |t| = 1), within its run.
        self.nodes.clear();
        for &(a, b) in runs {
            let (nodes, sigma) = (&nodes[a..=b], &sigma[a..b]);
            let mut ending = (0.0, 0.0);
            for (k, p) in nodes.iter().enumerate() {
                let starting = panel_scale(nodes, sigma, k);
                let weight = (ending.0 - starting.0, ending.1 - starting.1);
                ending = starting;
                if weight != (0.0, 0.0) {
                    self.nodes.push(p - self.centre, weight);
                }
            }
        }
        self.nodes.pad();
        let order = order(self);
        // Room for the most terms at once, so that a step whose targets
        // need more terms than the last one's allocates nothing.
        for c in [&mut self.re, &mut self.im] {
            c.clear();
            c.reserve(LOCAL_MAX_ORDER.max(ORDER));
            c.resize(order, 0.0);
        }
        self.nodes.power_sums(&mut self.re, &mut self.im);
    }

    /// The lowest order p ≤ [`ORDER`] with t^p/(1 − t) within the bound at
    /// the acceptance limit, θ^ORDER/(1 − θ) (t < θ).
    fn order_for(&self, t: f64) -> usize {
        let limit = self.tolerance * (1.0 - t);
        let (mut p, mut tp) = (1, t);
        while p < ORDER && tp > limit {
            tp *= t;
            p += 1;
        }
        p
    }

    /// Velocity at `x` from the expansion, or `None` when `x` is nearer than
    /// radius/θ to the centre ([`SourceExpansion::velocity4`]'s lane).
    pub fn velocity(&self, x: &Vector2<f64>) -> Option<Vector2<f64>> {
        self.velocity4(&[x.x; LANES], &[x.y; LANES])
            .map(|(u, v)| Vector2::new(u[0], v[0]))
    }

    /// The velocity at four targets in lanes, or `None` when any of them is
    /// nearer than radius/θ, to the order that keeps the nearest within the
    /// bound of [`ORDER`] terms at t = θ.
    #[inline]
    pub fn velocity4(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
    ) -> Option<([f64; LANES], [f64; LANES])> {
        let rx: [f64; LANES] = std::array::from_fn(|l| tx[l] - self.centre.x);
        let ry: [f64; LANES] = std::array::from_fn(|l| ty[l] - self.centre.y);
        let n2: [f64; LANES] = std::array::from_fn(|l| self.distance2(tx[l], ty[l]));
        let nearest = n2.iter().fold(f64::INFINITY, |m, n2| m.min(*n2));
        if self.radius >= self.theta * nearest.sqrt() {
            return None;
        }
        // Never above the built order (`build_for` took it at the nearest
        // of all the accepted targets).
        let p = self.order_for(self.radius / nearest.sqrt());
        debug_assert!(p <= self.re.len());
        let p = p.min(self.re.len());
        let inv: [f64; LANES] = std::array::from_fn(|l| 1.0 / n2[l]);
        let xr: [f64; LANES] = std::array::from_fn(|l| rx[l] * inv[l]);
        let xi: [f64; LANES] = std::array::from_fn(|l| -ry[l] * inv[l]);
        let (ar, ai) = multipole_sum4(&self.re[..p], &self.im[..p], &xr, &xi);
        Some((
            std::array::from_fn(|l| ar[l] * INV_2PI),
            std::array::from_fn(|l| -ai[l] * INV_2PI),
        ))
    }
}

/// Most panels of a group of [`SourceGroups`] on each side of the section.
pub const SOURCE_GROUP: usize = 5;

/// One group of [`SourceGroups`]: its centre and radius² (its coefficients
/// D_0 … D_{P−1} at `g·P..(g + 1)·P`, P = [`LOCAL_MAX_ORDER`]), and its
/// runs of panels (the second may be empty), loaded at `2g` and `2g + 1`
/// of the groups' panels.
#[derive(Clone, Copy, Debug, Default)]
struct SourceGroup {
    centre: Vector2<f64>,
    radius2: f64,
    runs: [(usize, usize); 2],
    /// The terms built.
    order: usize,
}

/// The body's source panels in groups, each with its own multipole (the
/// expansion of [`SourceExpansion`] about the group's centre c_g, radius
/// r_g), for the targets near the body as a whole.
///
/// The panels run from the trailing edge along one side of the section and
/// back along the other, so panel k and panel n − 1 − k lie across the
/// section from each other: group g holds the runs of at most
/// [`SOURCE_GROUP`] panels starting at 5g from either end, a slice across
/// a thin body whose radius is hardly larger than one side's. Four groups
/// of ten panels for the 40-panel body (eight of five, one side each,
/// before): half the multipoles a batch evaluates, at nearly the same order.
///
/// Per node of a group, the multipole's terms beyond order p add up to at
/// most |W_k| t^(p+1)/((p+1)(1 − t)), t = r_g/|z − c_g|, W_k the node's weight
/// (σ t̄ of the panel it ends less that of the one it starts, within its
/// run): the bound of [`super::ChainLocal`], met in the same way, at the
/// lowest order that puts it under 1e-16 |W_k| (1e-16 Σ|W_k|/2π in the
/// velocity, below the direct kernel's own 1e-14). A group is expanded for a
/// batch of four targets when r_g < θ|z − c_g| at every one of them (θ =
/// [`LOCAL_THETA`]), to the order of the nearest; its panels are summed
/// directly otherwise. A batch that no group is far from is the whole body's
/// [`SourcePanels::velocity4`], bit for bit.
#[derive(Clone, Debug, Default)]
pub struct SourceGroups {
    groups: Vec<SourceGroup>,
    re: Vec<f64>,
    im: Vec<f64>,
    panels: Vec<SourcePanels>,
    /// One group's expansion, kept so that a build allocates nothing.
    expansion: SourceExpansion,
}

impl SourceGroups {
    /// Builds the groups of the panels `nodes[k] → nodes[k+1]` with strengths `sigma[k]`.
    pub fn build(&mut self, nodes: &[Vector2<f64>], sigma: &[f64]) {
        self.build_orders(nodes, sigma, |_| LOCAL_MAX_ORDER);
    }

    /// [`SourceGroups::build`], each group to the order that the nearest of
    /// the targets (`tx`, `ty`) far from it needs (none if no target is):
    /// what [`SourceGroups::velocity4`] reads at those targets.
    pub fn build_for(&mut self, nodes: &[Vector2<f64>], sigma: &[f64], tx: &[f64], ty: &[f64]) {
        let theta2 = LOCAL_THETA * LOCAL_THETA;
        self.build_orders(nodes, sigma, |e| {
            let r2 = e.radius * e.radius;
            let t2 = tx.iter().zip(ty).fold(0.0_f64, |t, (x, y)| {
                let n2 = e.distance2(*x, *y);
                if r2 < theta2 * n2 {
                    t.max(r2 * (1.0 / n2))
                } else {
                    t
                }
            });
            if t2 > 0.0 {
                order_at(t2)
            } else {
                0
            }
        });
    }

    fn build_orders(
        &mut self,
        nodes: &[Vector2<f64>],
        sigma: &[f64],
        order: impl Fn(&SourceExpansion) -> usize,
    ) {
        let n = sigma.len();
        debug_assert_eq!(nodes.len(), n + 1);
        // The first side [0, m), the other [m, n).
        let m = n.div_ceil(2);
        let count = m.div_ceil(SOURCE_GROUP);
        self.groups.resize(count, SourceGroup::default());
        self.panels.resize_with(2 * count, SourcePanels::default);
        self.re.resize(count * LOCAL_MAX_ORDER, 0.0);
        self.im.resize(count * LOCAL_MAX_ORDER, 0.0);
        let expansion = &mut self.expansion;
        for g in 0..count {
            let first = (g * SOURCE_GROUP, ((g + 1) * SOURCE_GROUP).min(m));
            let e = n - g * SOURCE_GROUP;
            let second = (n.saturating_sub((g + 1) * SOURCE_GROUP).max(m).min(e), e);
            let runs = [first, second];
            for (panels, &(a, b)) in self.panels[2 * g..2 * g + 2].iter_mut().zip(&runs) {
                panels.load(&nodes[a..=b], &sigma[a..b]);
            }
            let used = if second.0 < second.1 { 2 } else { 1 };
            expansion.build_runs(nodes, sigma, &runs[..used], &order);
            let p = expansion.re.len();
            self.groups[g] = SourceGroup {
                centre: expansion.centre,
                radius2: expansion.radius * expansion.radius,
                runs,
                order: p,
            };
            let start = g * LOCAL_MAX_ORDER;
            self.re[start..start + p].copy_from_slice(&expansion.re);
            self.im[start..start + p].copy_from_slice(&expansion.im);
        }
    }

    /// The velocity (times 2π) of the panels at four targets: each group by
    /// its multipole where every target is far from it, else by its panels;
    /// `whole`'s [`SourcePanels::velocity4`] (the same panels loaded whole)
    /// when no group is far.
    #[inline]
    pub fn velocity4(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
        whole: &SourcePanels,
    ) -> ([f64; LANES], [f64; LANES]) {
        let theta2 = LOCAL_THETA * LOCAL_THETA;
        let far = |g: &SourceGroup| {
            (0..LANES).all(|l| {
                let d2 = (tx[l] - g.centre.x).powi(2) + (ty[l] - g.centre.y).powi(2);
                g.radius2 < theta2 * d2
            })
        };
        if !self.groups.iter().any(far) {
            return whole.velocity4(tx, ty);
        }
        let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
        let mut add = |(a, b): ([f64; LANES], [f64; LANES])| {
            for l in 0..LANES {
                u[l] += a[l];
                v[l] += b[l];
            }
        };
        for (g, group) in self.groups.iter().enumerate() {
            if far(group) {
                add(self.multipole4(g, tx, ty));
            } else {
                for (panels, (a, b)) in self.panels[2 * g..2 * g + 2].iter().zip(group.runs) {
                    if a < b {
                        add(panels.velocity4(tx, ty));
                    }
                }
            }
        }
        (u, v)
    }
    /// Group g's multipole (times 2π) at four targets far from it, to the
    /// order of the nearest.
    #[inline]
    fn multipole4(
        &self,
        g: usize,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
    ) -> ([f64; LANES], [f64; LANES]) {
        let group = &self.groups[g];
        let rx: [f64; LANES] = std::array::from_fn(|l| tx[l] - group.centre.x);
        let ry: [f64; LANES] = std::array::from_fn(|l| ty[l] - group.centre.y);
        let n2: [f64; LANES] = std::array::from_fn(|l| rx[l] * rx[l] + ry[l] * ry[l]);
        let inv: [f64; LANES] = std::array::from_fn(|l| 1.0 / n2[l]);
        let t2 = inv
            .iter()
            .fold(0.0_f64, |t, inv| t.max(group.radius2 * inv));
        // Never above the built order (`build_for` took it at the nearest
        // of all the targets far from the group).
        let p = order_at(t2);
        debug_assert!(p <= group.order);
        let p = p.min(group.order);
        let offset = g * LOCAL_MAX_ORDER;
        let (re, im) = (&self.re[offset..offset + p], &self.im[offset..offset + p]);
        let xr: [f64; LANES] = std::array::from_fn(|l| rx[l] * inv[l]);
        let xi: [f64; LANES] = std::array::from_fn(|l| -ry[l] * inv[l]);
        let (ar, ai) = multipole_sum4(re, im, &xr, &xi);
        (ar, std::array::from_fn(|l| -ai[l]))
    }
}

/// The body's part of the velocity at the wake's vortices: its doublet
/// panels as node vortices (Krasny blobs, [`blob_sum4`]) and its source
/// panels, by the whole body's multipole at a batch of targets far from it
/// (beyond radius/θ), else by its groups ([`SourceGroups`]); with the
/// direct sum (no θ, the oracle) panel by panel everywhere.
#[derive(Clone, Debug, Default)]
pub struct BodyAtWake {
    x: Vec<f64>,
    y: Vec<f64>,
    gamma: Vec<f64>,
    delta2: f64,
    fast: bool,
    panels: SourcePanels,
    whole: SourceExpansion,
    groups: SourceGroups,
}

impl BodyAtWake {
    /// Loads the body: the source panels `nodes[k] → nodes[k+1]` with
    /// strengths `sigma[k]` and the node vortices (`x`, `y`, `gamma`), blobs
    /// of δ² = `delta2`; with `theta` the multipoles (the whole body's
    /// accepted beyond radius/θ) to the orders that the targets (`tx`, `ty`)
    /// need, with `None` the panels alone.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &mut self,
        nodes: &[Vector2<f64>],
        sigma: &[f64],
        x: &[f64],
        y: &[f64],
        gamma: &[f64],
        delta2: f64,
        theta: Option<f64>,
        (tx, ty): (&[f64], &[f64]),
    ) {
        for (to, from) in [(&mut self.x, x), (&mut self.y, y), (&mut self.gamma, gamma)] {
            to.clear();
            to.extend_from_slice(from);
        }
        self.delta2 = delta2;
        self.panels.load(nodes, sigma);
        self.fast = theta.is_some();
        if let Some(theta) = theta {
            self.whole.build_for(nodes, sigma, theta, tx, ty);
            self.groups.build_for(nodes, sigma, tx, ty);
        }
    }

    /// Adds to (`u`, `v`) the velocity (times 2π) at four targets of the
    /// node vortices (with `vortices`) and of the source panels, or, when
    /// the batch is far from the whole body, returns its multipole's
    /// velocity (divided by 2π) in their place.
    #[inline]
    pub fn add4(
        &self,
        tx: &[f64; LANES],
        ty: &[f64; LANES],
        vortices: bool,
        u: &mut [f64; LANES],
        v: &mut [f64; LANES],
    ) -> Option<([f64; LANES], [f64; LANES])> {
        if vortices {
            let (x, y, g, d2) = (&self.x, &self.y, &self.gamma, self.delta2);
            let (a, b) = if self.fast {
                node_sum4(tx, ty, x, y, g, d2)
            } else {
                blob_sum4(tx, ty, x, y, g, d2)
            };
            for l in 0..LANES {
                u[l] += a[l];
                v[l] += b[l];
            }
        }
        let far = if self.fast {
            self.whole.velocity4(tx, ty)
        } else {
            None
        };
        if far.is_none() {
            let (a, b) = if self.fast {
                self.groups.velocity4(tx, ty, &self.panels)
            } else {
                self.panels.velocity4(tx, ty)
            };
            for l in 0..LANES {
                u[l] += a[l];
                v[l] += b[l];
            }
        }
        far
    }
}

/// [`blob_sum4`] over the node vortices two at a time, the two divisions
/// of a pair as one: with d = |x − x_k|² + δ², 1/d_a = d_b q and 1/d_b =
/// d_a q, q = 1/(d_a d_b) (d ≥ δ², so on any body-scale distance the product
/// neither overflows nor underflows). The divisions bound the kernel; this
/// halves them for three products, and each term moves by about an ulp.
#[inline]
fn node_sum4(
    tx: &[f64; LANES],
    ty: &[f64; LANES],
    x: &[f64],
    y: &[f64],
    g: &[f64],
    delta2: f64,
) -> ([f64; LANES], [f64; LANES]) {
    let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
    let pairs = x
        .chunks_exact(2)
        .zip(y.chunks_exact(2))
        .zip(g.chunks_exact(2));
    for ((x, y), g) in pairs {
        for l in 0..LANES {
            let (ax, ay) = (tx[l] - x[0], ty[l] - y[0]);
            let (bx, by) = (tx[l] - x[1], ty[l] - y[1]);
            let da = ax * ax + ay * ay + delta2;
            let db = bx * bx + by * by + delta2;
            let q = 1.0 / (da * db);
            let (fa, fb) = (g[0] * (db * q), g[1] * (da * q));
            u[l] -= ay * fa;
            v[l] += ax * fa;
            u[l] -= by * fb;
            v[l] += bx * fb;
        }
    }
    let last = x.len() / 2 * 2;
    let (a, b) = blob_sum4(tx, ty, &x[last..], &y[last..], &g[last..], delta2);
    for l in 0..LANES {
        u[l] += a[l];
        v[l] += b[l];
    }
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::treecode::kernels::{for_lanes, SourcePanels};

    /// The groups against the whole body's panels at targets from the
    /// surface out to far away: to round-off (the groups' truncation is
    /// 1e-16 of Σ|W|, the panels' own error 1e-14), and bit for bit at a
    /// batch that no group is far from.
    #[test]
    fn the_groups_match_the_panels_near_the_body() {
        let nodes: Vec<Vector2<f64>> = (0..=40)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / 40.0;
                Vector2::new(0.5 * t.cos(), 0.06 * t.sin())
            })
            .collect();
        let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin() - 0.1).collect();
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let mut groups = SourceGroups::default();
        groups.build(&nodes, &sigma);
        let mut worst: f64 = 0.0;
        let mut mixed = 0;
        for i in 0..400 {
            // Batches of four neighbours on rings from 1 mm off the surface to 3 m.
            let r = 1e-3 * 3000f64.powf((i % 40) as f64 / 39.0);
            let a = 0.37 * i as f64;
            let tx: [f64; LANES] = std::array::from_fn(|l| (0.5 + r) * (a + 0.01 * l as f64).cos());
            let ty: [f64; LANES] =
                std::array::from_fn(|l| (0.06 + r) * (a + 0.01 * l as f64).sin());
            let (u, v) = panels.velocity4(&tx, &ty);
            let (gu, gv) = groups.velocity4(&tx, &ty, &panels);
            if (gu, gv) != (u, v) {
                mixed += 1;
            }
            for l in 0..LANES {
                worst = worst.max((gu[l] - u[l]).abs().max((gv[l] - v[l]).abs()) * INV_2PI);
            }
        }
        assert!(worst < 1e-14, "{worst:e}");
        assert!(
            mixed > 100,
            "{mixed} of 400 batches used a group's multipole"
        );
        // Across the body: every group is near some target, the panels' bits.
        let tx = [-0.45, -0.15, 0.15, 0.45];
        let ty = [0.0; LANES];
        assert_eq!(
            groups.velocity4(&tx, &ty, &panels),
            panels.velocity4(&tx, &ty)
        );
    }

    /// A 40-panel ellipse centred off the origin, with strengths of both signs.
    fn ellipse() -> (Vec<Vector2<f64>>, Vec<f64>) {
        let nodes: Vec<Vector2<f64>> = (0..=40)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / 40.0;
                Vector2::new(0.3 + 0.5 * t.cos(), -0.2 + 0.06 * t.sin())
            })
            .collect();
        let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin() - 0.1).collect();
        (nodes, sigma)
    }

    /// Σ|σ| l of the panels: the bound's scale.
    fn strength(nodes: &[Vector2<f64>], sigma: &[f64]) -> f64 {
        sigma
            .iter()
            .zip(nodes.windows(2))
            .map(|(s, w)| s.abs() * (w[1] - w[0]).norm())
            .sum()
    }

    /// The expansion against the panels at targets beyond radius/θ, within its
    /// bound Σ|σ| l θ^ORDER / (1 − θ) / 2π|w| (θ = 0.4 at the nearest accepted
    /// target, 2e-10 relative there) at the order its rule takes, and the
    /// scalar evaluation the bits of a lane.
    #[test]
    fn the_expansion_matches_the_panels_beyond_radius_over_theta() {
        let (nodes, sigma) = ellipse();
        let theta = 0.4;
        let mut exp = SourceExpansion::default();
        exp.build(&nodes, &sigma, theta);
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let strength = strength(&nodes, &sigma);
        for (k, r) in [1.26, 1.5, 3.0, 10.0, 100.0].iter().enumerate() {
            let tx: [f64; LANES] =
                std::array::from_fn(|l| 0.3 + r * (0.7 * (k * LANES + l) as f64).cos());
            let ty: [f64; LANES] =
                std::array::from_fn(|l| -0.2 + r * (0.7 * (k * LANES + l) as f64).sin());
            let (u, v) = panels.velocity4(&tx, &ty);
            let (fu, fv) = exp.velocity4(&tx, &ty).unwrap();
            for l in 0..LANES {
                let one = exp.velocity(&Vector2::new(tx[l], ty[l])).unwrap();
                assert_eq!(
                    (fu[l].to_bits(), fv[l].to_bits()),
                    (one.x.to_bits(), one.y.to_bits())
                );
                let direct = Vector2::new(u[l], v[l]) * INV_2PI;
                let bound = strength * exp.tolerance * INV_2PI / r;
                let err = (one - direct).norm();
                assert!(
                    err <= bound + 1e-15 * strength,
                    "r = {r}: {err:e} > {bound:e}"
                );
            }
        }
        assert!(exp.velocity(&Vector2::new(0.3 + 1.2, -0.2)).is_none());
        let (mut tx, ty) = ([5.0; LANES], [0.0; LANES]);
        tx[3] = 1.5;
        assert!(exp.velocity4(&tx, &ty).is_none());
    }

    /// The order rule: all [`ORDER`] terms at the acceptance limit, fewer
    /// farther out, and at every order it picks the expansion's tail
    /// t^p/(1 − t) within the bound at the limit; on random batches from
    /// just beyond radius/θ to 300 radii, for θ = 0.4 (the default) and 0.7,
    /// the velocity within Σ|σ| l θ^ORDER/(1 − θ)/2π|w| of the panels, and
    /// within 1e-9 relative RMS of a full-order expansion with θ = 0.4
    /// (measured 1.1e-10: the lower orders' extra truncation).
    #[test]
    fn the_body_order_rule_keeps_the_velocity_within_its_bound() {
        let (nodes, sigma) = ellipse();
        let strength = strength(&nodes, &sigma);
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let mut next = crate::hydro::treecode::samples::uniform(0x9e37_79b9_7f4a_7c15);
        for theta in [0.4, 0.7] {
            let mut exp = SourceExpansion::default();
            exp.build(&nodes, &sigma, theta);
            assert_eq!(exp.order_for(theta * (1.0 - 1e-12)), ORDER);
            let mut last = ORDER;
            for i in 1..=200 {
                let t = theta * (1.0 - i as f64 / 200.0);
                let p = exp.order_for(t);
                assert!(p <= last, "θ = {theta}, t = {t}: order {p} above {last}");
                assert!(t.powi(p as i32) / (1.0 - t) <= exp.tolerance * (1.0 + 1e-12));
                last = p;
            }
            assert!(last <= 2, "{last} terms at t = 0");
            let (mut err2, mut ref2, mut batches) = (0.0, 0.0, 0);
            for _ in 0..400 {
                // A batch of four about a point at 1.0001 radius/θ to 300 radii.
                let r = exp.radius / theta * (1.0001 + (300.0 * theta).powf(next()));
                let a = 2.0 * std::f64::consts::PI * next();
                let tx: [f64; LANES] = std::array::from_fn(|l| {
                    exp.centre.x + (r + 0.01 * r * l as f64) * (a + 0.002 * l as f64).cos()
                });
                let ty: [f64; LANES] = std::array::from_fn(|l| {
                    exp.centre.y + (r + 0.01 * r * l as f64) * (a + 0.002 * l as f64).sin()
                });
                let Some((fu, fv)) = exp.velocity4(&tx, &ty) else {
                    panic!("θ = {theta}: a batch beyond radius/θ was refused");
                };
                batches += 1;
                let (u, v) = panels.velocity4(&tx, &ty);
                for l in 0..LANES {
                    let w = Vector2::new(tx[l], ty[l]) - exp.centre;
                    let direct = Vector2::new(u[l], v[l]) * INV_2PI;
                    let err = (Vector2::new(fu[l], fv[l]) - direct).norm();
                    let bound = strength * exp.tolerance * INV_2PI / w.norm();
                    assert!(
                        err <= bound + 1e-15 * strength,
                        "θ = {theta}, |w| = {}: {err:e} > {bound:e}",
                        w.norm()
                    );
                    if theta == 0.4 {
                        // Against the full ORDER terms: the lower orders' extra
                        // truncation stays below the full order's at θ.
                        let p = exp.re.len();
                        let inv = 1.0 / w.norm_squared();
                        let x = ([w.x * inv; LANES], [-w.y * inv; LANES]);
                        let (ar, ai) = multipole_sum4(&exp.re[..p], &exp.im[..p], &x.0, &x.1);
                        let full = Vector2::new(ar[0], -ai[0]) * INV_2PI;
                        err2 += (Vector2::new(fu[l], fv[l]) - full).norm_squared();
                        ref2 += full.norm_squared();
                    }
                }
            }
            assert_eq!(batches, 400);
            if theta == 0.4 {
                let rms = (err2 / ref2).sqrt();
                println!("θ = 0.4: relative RMS against the full order {rms:e}");
                assert!(rms < 1e-9, "{rms:e}");
            }
        }
    }

    /// The node vortices two at a time against [`blob_sum4`], at 0 to 41
    /// sources (odd and even) and targets from on a node to 10 m away:
    /// round-off (asserted 1e-14 relative RMS).
    #[test]
    fn the_node_pairs_match_the_blob_sum() {
        let delta2 = 0.02 * 0.02;
        let (mut err2, mut ref2) = (0.0, 0.0);
        for n in 0..=41 {
            let x: Vec<f64> = (0..n).map(|k| 0.5 * (0.15 * k as f64).cos()).collect();
            let y: Vec<f64> = (0..n).map(|k| 0.06 * (0.15 * k as f64).sin()).collect();
            let g: Vec<f64> = (0..n)
                .map(|k| 0.01 * (0.4 * k as f64).sin() - 0.002)
                .collect();
            for r in [0.0, 1e-3, 0.1, 1.0, 10.0] {
                let tx: [f64; LANES] = std::array::from_fn(|l| 0.5 + r * (1.0 + l as f64));
                let ty: [f64; LANES] = std::array::from_fn(|l| 0.01 * r * l as f64);
                let (u, v) = node_sum4(&tx, &ty, &x, &y, &g, delta2);
                let (bu, bv) = blob_sum4(&tx, &ty, &x, &y, &g, delta2);
                for l in 0..LANES {
                    err2 += (u[l] - bu[l]).powi(2) + (v[l] - bv[l]).powi(2);
                    ref2 += bu[l].powi(2) + bv[l].powi(2);
                }
                if n == 0 {
                    assert_eq!((u, v), ([0.0; LANES], [0.0; LANES]));
                }
            }
        }
        let rms = (err2 / ref2).sqrt();
        println!("node pairs against the blob sum: relative RMS {rms:e}");
        assert!(rms < 1e-14, "{rms:e}");
    }

    /// The multipoles built to the orders the targets need give the bits
    /// of the full builds at those targets (D_n does not depend on how many
    /// terms are built), on a street from the trailing edge out to 3 m; with
    /// no target, no term is built.
    #[test]
    fn the_builds_for_the_targets_give_the_full_builds_bits() {
        let (nodes, sigma) = ellipse();
        let n = 400;
        let tx: Vec<f64> = (0..n).map(|i| 0.8 + 0.0075 * i as f64).collect();
        let ty: Vec<f64> = (0..n)
            .map(|i| -0.2 + 0.05 * (0.2 * i as f64).sin())
            .collect();
        let (mut full, mut fitted) = (SourceGroups::default(), SourceGroups::default());
        full.build(&nodes, &sigma);
        fitted.build_for(&nodes, &sigma, &tx, &ty);
        let (mut whole, mut whole_for) = (SourceExpansion::default(), SourceExpansion::default());
        whole.build(&nodes, &sigma, 0.4);
        whole_for.build_for(&nodes, &sigma, 0.4, &tx, &ty);
        assert!(whole_for.re.len() > 1);
        assert!(fitted.groups.iter().all(|g| g.order > 0));
        assert!(fitted.groups.iter().any(|g| g.order < LOCAL_MAX_ORDER));
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let (mut far, mut near) = (0, 0);
        for_lanes(&tx, &ty, |_, bx, by| {
            let w = whole_for.velocity4(bx, by);
            assert_eq!(w, whole.velocity4(bx, by));
            if w.is_some() {
                far += 1;
            } else {
                near += 1;
                assert_eq!(
                    fitted.velocity4(bx, by, &panels),
                    full.velocity4(bx, by, &panels)
                );
            }
        });
        assert!(far > 10 && near > 10, "{far} far, {near} near batches");
        // No targets: no terms.
        fitted.build_for(&nodes, &sigma, &[], &[]);
        assert!(fitted.groups.iter().all(|g| g.order == 0));
        whole_for.build_for(&nodes, &sigma, 0.4, &[], &[]);
        assert!(whole_for.re.is_empty());
    }

    /// The split Horner sum against the plain one-chain sum of the same
    /// coefficients, at every length up to 50: round-off.
    #[test]
    fn the_split_horner_sum_matches_one_chain() {
        let re: Vec<f64> = (0..50)
            .map(|n| (0.7 * n as f64).sin() / (n + 1) as f64)
            .collect();
        let im: Vec<f64> = (0..50)
            .map(|n| (1.3 * n as f64).cos() / (n + 1) as f64)
            .collect();
        let xr = [0.9, -0.3, 0.01, 0.5];
        let xi = [0.1, 0.6, -0.95, 0.0];
        for p in 0..=50 {
            let (sr, si) = multipole_sum4(&re[..p], &im[..p], &xr, &xi);
            for l in 0..LANES {
                let (mut ar, mut ai) = (0.0_f64, 0.0_f64);
                for n in (0..p).rev() {
                    let (r, i) = (ar + re[n], ai + im[n]);
                    ar = r * xr[l] - i * xi[l];
                    ai = r * xi[l] + i * xr[l];
                }
                let scale = 1.0 + ar.abs() + ai.abs();
                assert!(
                    (sr[l] - ar).abs() < 1e-14 * scale,
                    "p = {p}: {} {ar}",
                    sr[l]
                );
                assert!(
                    (si[l] - ai).abs() < 1e-14 * scale,
                    "p = {p}: {} {ai}",
                    si[l]
                );
            }
        }
    }
}
