//! Vectorisable direct kernels of the wake sums.
//!
//! Every kernel keeps its data as structure-of-arrays and runs its targets in
//! lanes of [`LANES`]: one source is loaded once and broadcast against four
//! targets, with no branch in the loop body, so LLVM turns each lane loop into
//! packed SIMD (two SSE2 registers on the baseline x86-64 target, one AVX
//! register with `-C target-cpu=native`). A target's sum is still sequential
//! over the sources, in source order, and lanes never mix: the value a target
//! receives does not depend on which other targets share its lanes, so results
//! are bit-identical whatever the thread count or the batching.
//!
//! The transcendental functions are replaced by branch-free polynomial forms
//! (`atan2` by an octant reduction and a degree-11 polynomial in q², `ln` by the
//! exponent and a degree-7 polynomial of atanh); their error bounds are stated
//! on [`fast_atan2`] and [`fast_ln`] and checked against `std` in the tests.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Targets evaluated together, one per SIMD lane.
pub const LANES: usize = 4;

/// tan(π/8): above it the octant-reduced argument q is shifted by π/4.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// atan(√t)/√t on t ∈ [0, tan²(π/8)], Chebyshev-economised to degree 11
/// (mpmath `chebyfit`, 50 digits; truncation error 1.3e-18), highest first.
const ATAN_POLY: [f64; 12] = [
    -0.017_805_397_205_419_446,
    0.037_965_257_453_865_93,
    -0.050_351_024_566_015_52,
    0.058_468_782_973_308_72,
    -0.066_629_518_136_291_91,
    0.076_920_453_309_022_25,
    -0.090_908_968_090_640_27,
    0.111_111_107_449_196_58,
    -0.142_857_142_792_502_45,
    0.199_999_999_999_408_93,
    -0.333_333_333_333_331_2,
    1.0,
];

/// (atanh(√u)/√u − 1)/u on u ∈ [0, ((√2 − 1)/(√2 + 1))²], degree 6 (the
/// degree-7 fit of atanh(√u)/√u, truncation error 1.2e-18, without its
/// constant 1), highest first.
const ATANH_TAIL: [f64; 7] = [
    0.074_048_551_803_276_38,
    0.076_562_640_741_820_95,
    0.090_918_158_401_146_64,
    0.111_110_985_283_630_24,
    0.142_857_143_803_208_4,
    0.199_999_999_996_511_7,
    0.333_333_333_333_338_26,
];

/// ln 2 split for the exponent's term: `LN_2` (its double) and the rest.
const LN2_HI: f64 = std::f64::consts::LN_2;
const LN2_LO: f64 = 2.319_046_813_846_299_6e-17;

/// Estrin's scheme for the degree-11 polynomial `c` (highest first) at t:
/// dependency depth 5 instead of Horner's 11, so the multiply–add latency
/// does not bound the lanes.
#[inline(always)]
fn estrin12(c: &[f64; 12], t: f64) -> f64 {
    let t2 = t * t;
    let t4 = t2 * t2;
    let t8 = t4 * t4;
    let p = |k: usize| c[11 - k] + c[10 - k] * t;
    let q0 = p(0) + p(2) * t2;
    let q1 = p(4) + p(6) * t2;
    let q2 = p(8) + p(10) * t2;
    (q0 + q1 * t4) + q2 * t8
}

/// Estrin's scheme for the degree-6 polynomial `c` (highest first) at u:
/// dependency depth 3.
#[inline(always)]
fn estrin7(c: &[f64; 7], u: f64) -> f64 {
    let u2 = u * u;
    let u4 = u2 * u2;
    let q0 = (c[6] + c[5] * u) + (c[4] + c[3] * u) * u2;
    let q1 = (c[2] + c[1] * u) + c[0] * u2;
    q0 + q1 * u4
}

#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// The IEEE sign bit of an f64.
const SIGN: u64 = 0x8000_0000_0000_0000;

/// The smallest positive subnormal: `if hi > TINY { hi } else { TINY }` is
/// `hi` for every positive `hi` and keeps 0/0 out of [`fast_atan2`].
const TINY: f64 = f64::from_bits(1);

/// atan2(y, x) in [−π, π] without a branch or a library call: the octant
/// reduction q = min/max (shifted to (min − max)/(min + max) above tan(π/8), one
/// division either way) and a polynomial in q². For finite arguments its
/// absolute error is below 2e-15 (a few units in the last place of π; checked
/// against `f64::atan2` in the tests); atan2(±0, ±0) gives ±0, where `std`
/// gives ±π for x = −0.
///
/// Written for a short dependency chain, which is what bounds the lane loops
/// (their iterations are independent, but a chain of ~75 cycles fills the
/// out-of-order window long before the arithmetic units): the shift is
/// tested on |x| and |y| beside the min and max and enters the division's
/// operands as a masked term (lo − (hi if shifted), hi + (lo if shifted)),
/// and the three reflections of the reduced angle p (by π/4, π/2 − ·, π − ·)
/// are folded into one constant K = kπ/4, k ∈ 0 … 4, and one sign, computed
/// from the comparisons beside the division, so that after the polynomial
/// only K ± p (one rounding where there were three) and the sign of y remain.
#[inline(always)]
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let lo = select(swap, ax, ay);
    let hi = select(swap, ay, ax);
    // lo > tan(π/8)·hi, from |x| and |y| beside the min and max (the other
    // comparison always holds when this one does).
    let shift = (ax > TAN_PI_8 * ay) & (ay > TAN_PI_8 * ax);
    // lo > 0 when shifted, so there hi ≥ lo > 0 and the guard changes nothing.
    let num = lo - select(shift, hi, 0.0);
    let den = select(hi > TINY, hi, TINY) + select(shift, lo, 0.0);
    let q = num / den;
    let p = q * estrin12(&ATAN_POLY, q * q);
    // |atan2| = c + σ(b + p), b = π/4 if shifted, then σ₁ = −1, c = π/2 if
    // swapped, then σ₂ = −1, c = π − c if x < 0: K + σ₁σ₂ p with
    // K = c + σ₁σ₂ b ≥ 0, never below |p| (K = 0 only with σ₁σ₂ = +1).
    let neg = x < 0.0;
    let flip = swap != neg;
    let c = select(swap, FRAC_PI_2, select(neg, PI, 0.0));
    let b = select(shift, FRAC_PI_4, 0.0);
    let k = c + select(flip, -b, b);
    let flip_bit = if flip { SIGN } else { 0 };
    let a = k + f64::from_bits(p.to_bits() ^ flip_bit);
    // a ≥ +0, so its sign bit is clear: y's is or-ed in.
    f64::from_bits(a.to_bits() | (y.to_bits() & SIGN))
}

/// ln x for a positive normal x without a library call: x = m 2ᵉ with
/// m ∈ [√½, √2), ln m = 2 atanh((m − 1)/(m + 1)) by a polynomial. Its error is
/// below 2 ulp of the result plus 1e-17 |e| (checked against `f64::ln` in the
/// tests). Zero, subnormal, negative and non-finite x give garbage: the callers
/// clamp to `f64::MIN_POSITIVE`.
///
/// Written for a short dependency chain (see [`fast_atan2`]): m and e come
/// from one integer addition to the bits (the carry out of the mantissa is
/// the m > √2 test), and the polynomial runs as 2s + 2s·u·R(u), u = s², with
/// R by Estrin's scheme, so that the 1 of 2s·P(u) is added once, last.
#[inline(always)]
pub fn fast_ln(x: f64) -> f64 {
    // Adding 2⁵² − (√2's mantissa) + 1 carries into the exponent exactly when
    // the mantissa is above √2's: then m = f/2 and e + 1.
    let bits = x.to_bits().wrapping_add(LN_CARRY);
    // The biased exponent as a float: 2⁵² + e_b read back and offset.
    let e =
        f64::from_bits((bits >> 52) | 0x4330_0000_0000_0000) - (4_503_599_627_370_496.0 + 1023.0);
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff).wrapping_add(LN_MANTISSA));
    let s = (m - 1.0) / (m + 1.0);
    let u = s * s;
    let s2 = s + s;
    let t = s2 + (s2 * u) * estrin7(&ATANH_TAIL, u);
    e * LN2_HI + (e * LN2_LO + t)
}

/// [`fast_ln`]'s bit offsets: `LN_CARRY` + `LN_MANTISSA` is 1.0's bits, and
/// `LN_MANTISSA` is √2's (`f64::consts::SQRT_2`, 0x3ff6a09e667f3bcd) one
/// above, shifted to the exponent of [½, 1).
const LN_MANTISSA: u64 = 0x3fe6_a09e_667f_3bce;
const LN_CARRY: u64 = 0x3ff0_0000_0000_0000 - LN_MANTISSA;

/// Σ_k Γ_k (−(y − y_k), x − x_k) / (|x − x_k|² + δ²) at four targets (without
/// the 1/2π). Each lane's sum runs over the sources in order.
#[inline]
pub fn blob_sum4(
    tx: &[f64; LANES],
    ty: &[f64; LANES],
    sx: &[f64],
    sy: &[f64],
    sg: &[f64],
    delta2: f64,
) -> ([f64; LANES], [f64; LANES]) {
    let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
    for ((px, py), g) in sx.iter().zip(sy).zip(sg) {
        for l in 0..LANES {
            let dx = tx[l] - px;
            let dy = ty[l] - py;
            let f = g / (dx * dx + dy * dy + delta2);
            u[l] -= dy * f;
            v[l] += dx * f;
        }
    }
    (u, v)
}

/// Vortices a batch of [`BlobPairs::sum`] takes against each later vortex:
/// two lane batches, so that one later vortex's load and its accumulator's
/// update serve eight pairs.
const PAIR_BATCH: usize = 2 * LANES;

/// The Krasny-blob velocity every vortex of a set induces on every other, each
/// pair evaluated once: the pair (i, j) gives i the term Γ_j (−Δy, Δx) f and j
/// the term −Γ_i (−Δy, Δx) f with the same f = 1/(Δx² + Δy² + δ²),
/// (Δx, Δy) = x_i − x_j, so one division and one |Δ|² serve both (a one-sided
/// sum computes them twice). The sums are kept between steps, so that a
/// steady step allocates nothing.
///
/// The vortices run in batches of [`PAIR_BATCH`] consecutive ones (the
/// targets i, two lane batches); each batch sums its own vortices by
/// [`blob_sum4`] and then every later vortex j in order, its half of each pair
/// going to the batch's lanes in registers and the other half to j's
/// accumulator, one partial sum per lane (the two lane batches' terms added
/// first), so no lane is reduced inside the loop. A vortex's velocity is then
/// its batch's sum plus its accumulator's lanes in order. The order of every
/// addition depends only on the number of vortices, so the result is the same,
/// bit for bit, on any thread count (the sum is sequential). Against
/// [`blob_sum4`] over all the vortices it differs by round-off only (the same
/// terms in another order, and Γ_j·(Δy·(1/r²)) for Δy·(Γ_j/r²)).
#[derive(Clone, Debug, Default)]
pub struct BlobPairs {
    /// Per vortex, the lanes' partial sums of the earlier batches' side (u in
    /// the first four, v in the last four).
    acc: Vec<[f64; 2 * LANES]>,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl BlobPairs {
    /// Sums Σ_(k≠i) Γ_k (−(y_i − y_k), x_i − x_k) / (|x_i − x_k|² + δ²) (without
    /// the 1/2π) at every vortex i of (`x`, `y`, `g`), into [`BlobPairs::u`]
    /// and [`BlobPairs::v`].
    pub fn sum(&mut self, x: &[f64], y: &[f64], g: &[f64], delta2: f64) {
        let n = x.len();
        debug_assert!(y.len() == n && g.len() == n);
        self.acc.clear();
        self.acc.resize(n, [0.0; 2 * LANES]);
        self.u.clear();
        self.u.resize(n, 0.0);
        self.v.clear();
        self.v.resize(n, 0.0);
        let mut i0 = 0;
        while i0 < n {
            let m = (n - i0).min(PAIR_BATCH);
            let end = i0 + m;
            // A short last batch: padded with its first vortex at zero
            // strength (it has no later vortex, so the padding adds nothing).
            let mut bx = [[x[i0]; LANES]; 2];
            let mut by = [[y[i0]; LANES]; 2];
            let mut bg = [[0.0; LANES]; 2];
            for k in 0..m {
                let (h, l) = (k / LANES, k % LANES);
                bx[h][l] = x[i0 + k];
                by[h][l] = y[i0 + k];
                bg[h][l] = g[i0 + k];
            }
            // The batch on itself (each self term is exactly zero).
            let (mut u, mut v) = ([[0.0; LANES]; 2], [[0.0; LANES]; 2]);
            for h in 0..2 {
                let own = (&x[i0..end], &y[i0..end], &g[i0..end]);
                (u[h], v[h]) = blob_sum4(&bx[h], &by[h], own.0, own.1, own.2, delta2);
            }
            let later = x[end..].iter().zip(&y[end..]).zip(&g[end..]);
            for (((xj, yj), gj), a) in later.zip(&mut self.acc[end..]) {
                let (mut hu, mut hv) = ([[0.0; LANES]; 2], [[0.0; LANES]; 2]);
                for h in 0..2 {
                    for l in 0..LANES {
                        let dx = bx[h][l] - xj;
                        let dy = by[h][l] - yj;
                        let f = 1.0 / (dx * dx + dy * dy + delta2);
                        let (fy, fx) = (dy * f, dx * f);
                        u[h][l] -= gj * fy;
                        v[h][l] += gj * fx;
                        hu[h][l] = bg[h][l] * fy;
                        hv[h][l] = bg[h][l] * fx;
                    }
                }
                for l in 0..LANES {
                    a[l] += hu[0][l] + hu[1][l];
                    a[LANES + l] -= hv[0][l] + hv[1][l];
                }
            }
            for k in 0..m {
                let (h, l) = (k / LANES, k % LANES);
                let a = &self.acc[i0 + k];
                let au = (a[0] + a[1]) + (a[2] + a[3]);
                let av = (a[4] + a[5]) + (a[6] + a[7]);
                self.u[i0 + k] = u[h][l] + au;
                self.v[i0 + k] = v[h][l] + av;
            }
            i0 = end;
        }
    }

    /// The first component of the last [`BlobPairs::sum`], per vortex.
    pub fn u(&self) -> &[f64] {
        &self.u
    }

    /// The second component of the last [`BlobPairs::sum`], per vortex.
    pub fn v(&self) -> &[f64] {
        &self.v
    }
}

/// Calls `f` with every target of (`x`, `y`) in lane batches: the batch's
/// first index and its coordinates (a short last batch is padded with copies
/// of its first target, whose lanes the caller ignores).
#[inline]
pub fn for_lanes(x: &[f64], y: &[f64], mut f: impl FnMut(usize, &[f64; LANES], &[f64; LANES])) {
    let n = x.len();
    let mut i = 0;
    while i < n {
        let m = (n - i).min(LANES);
        let (mut bx, mut by) = ([x[i]; LANES], [y[i]; LANES]);
        bx[..m].copy_from_slice(&x[i..i + m]);
        by[..m].copy_from_slice(&y[i..i + m]);
        f(i, &bx, &by);
        i += m;
    }
}

/// The body's source panels as structure-of-arrays: nodes, and per panel its
/// strength σ, unit tangent and the node coefficients of the logarithmic part.
#[derive(Clone, Debug, Default)]
pub struct SourcePanels {
    nx: Vec<f64>,
    ny: Vec<f64>,
    /// Per node: ½ Σ ±σ t of the panels meeting there (the ln r² coefficient).
    cx: Vec<f64>,
    cy: Vec<f64>,
    /// Per panel: σ n (the subtended-angle coefficient).
    bx: Vec<f64>,
    by: Vec<f64>,
}

impl SourcePanels {
    /// Loads the panels `nodes[k] → nodes[k+1]` with strengths `sigma[k]`.
    pub fn load(&mut self, nodes: &[nalgebra::Vector2<f64>], sigma: &[f64]) {
        let n = sigma.len();
        debug_assert_eq!(nodes.len(), n + 1);
        self.nx.clear();
        self.ny.clear();
        self.nx.extend(nodes.iter().map(|p| p.x));
        self.ny.extend(nodes.iter().map(|p| p.y));
        self.cx.clear();
        self.cy.clear();
        self.cx.resize(n + 1, 0.0);
        self.cy.resize(n + 1, 0.0);
        self.bx.clear();
        self.by.clear();
        for (k, (s, w)) in sigma.iter().zip(nodes.windows(2)).enumerate() {
            let d = w[1] - w[0];
            let t = d / d.norm();
            // Panel k: ½ σ ln(r_k²/r_{k+1}²) t + σ β n.
            self.cx[k] += 0.5 * s * t.x;
            self.cy[k] += 0.5 * s * t.y;
            self.cx[k + 1] -= 0.5 * s * t.x;
            self.cy[k + 1] -= 0.5 * s * t.y;
            self.bx.push(-s * t.y);
            self.by.push(s * t.x);
        }
    }

    /// The velocity (times 2π) the panels induce at four targets.
    #[inline]
    pub fn velocity4(&self, tx: &[f64; LANES], ty: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
        let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
        let (mut ax, mut ay) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            ax[l] = tx[l] - self.nx[0];
            ay[l] = ty[l] - self.ny[0];
            let ln = fast_ln((ax[l] * ax[l] + ay[l] * ay[l]).max(f64::MIN_POSITIVE));
            u[l] += self.cx[0] * ln;
            v[l] += self.cy[0] * ln;
        }
        for k in 0..self.bx.len() {
            let (nx, ny) = (self.nx[k + 1], self.ny[k + 1]);
            let (cx, cy, bx, by) = (self.cx[k + 1], self.cy[k + 1], self.bx[k], self.by[k]);
            for l in 0..LANES {
                let rx = tx[l] - nx;
                let ry = ty[l] - ny;
                let ln = fast_ln((rx * rx + ry * ry).max(f64::MIN_POSITIVE));
                let beta = fast_atan2(ax[l] * ry - ay[l] * rx, ax[l] * rx + ay[l] * ry);
                u[l] += cx * ln + bx * beta;
                v[l] += cy * ln + by * beta;
                ax[l] = rx;
                ay[l] = ry;
            }
        }
        (u, v)
    }
}

/// Σ_j μ_j β_j at four points (without the 1/2π): the doublet chain
/// `shed → p[m−1] → … → p[0]`, panel j ≥ 1 from p[j] to p[j−1] carrying
/// `mu[j−1]` and the first panel (shed → p[m−1]) `mu[m−1]`; β_j is the angle
/// the panel subtends at the point. Each node's offset is computed once and
/// shared by its two panels.
#[inline]
pub fn chain_sum4(
    tx: &[f64; LANES],
    ty: &[f64; LANES],
    shed: (f64, f64),
    px: &[f64],
    py: &[f64],
    mu: &[f64],
) -> [f64; LANES] {
    let m = px.len();
    let mut w = [0.0; LANES];
    if m == 0 {
        return w;
    }
    let (mut ax, mut ay) = offsets4(tx, ty, shed.0, shed.1);
    doublet_panel4(
        tx,
        ty,
        px[m - 1],
        py[m - 1],
        mu[m - 1],
        &mut ax,
        &mut ay,
        &mut w,
    );
    for j in (1..m).rev() {
        doublet_panel4(
            tx,
            ty,
            px[j - 1],
            py[j - 1],
            mu[j - 1],
            &mut ax,
            &mut ay,
            &mut w,
        );
    }
    w
}

/// Adds Σ_s μ_s β_s at four points to `w` (without the 1/2π): the chain of
/// doublet panels `nodes[s] → nodes[s+1]` (nodes (`nx`, `ny`), one more than
/// `mu`) carrying `mu[s]`, in that order, each node's offset shared by its two
/// panels. A run of [`chain_sum4`]'s chain in chain order gives the same sums,
/// bit for bit.
#[inline]
pub fn chain_run4(
    tx: &[f64; LANES],
    ty: &[f64; LANES],
    nx: &[f64],
    ny: &[f64],
    mu: &[f64],
    w: &mut [f64; LANES],
) {
    debug_assert_eq!(nx.len(), mu.len() + 1);
    if mu.is_empty() {
        return;
    }
    let (mut ax, mut ay) = offsets4(tx, ty, nx[0], ny[0]);
    for ((bx, by), g) in nx[1..].iter().zip(&ny[1..]).zip(mu) {
        doublet_panel4(tx, ty, *bx, *by, *g, &mut ax, &mut ay, w);
    }
}

/// The offsets of four targets from the point (x, y).
#[inline(always)]
fn offsets4(tx: &[f64; LANES], ty: &[f64; LANES], x: f64, y: f64) -> ([f64; LANES], [f64; LANES]) {
    (
        std::array::from_fn(|l| tx[l] - x),
        std::array::from_fn(|l| ty[l] - y),
    )
}

/// One doublet panel a → b of strength g at four targets, `(ax, ay)` holding
/// their offsets from a (replaced by those from b): w += g β with
/// β = atan2(ra × rb, ra · rb), the angle the panel subtends.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn doublet_panel4(
    tx: &[f64; LANES],
    ty: &[f64; LANES],
    bx: f64,
    by: f64,
    g: f64,
    ax: &mut [f64; LANES],
    ay: &mut [f64; LANES],
    w: &mut [f64; LANES],
) {
    for l in 0..LANES {
        let rx = tx[l] - bx;
        let ry = ty[l] - by;
        w[l] += g * fast_atan2(ax[l] * ry - ay[l] * rx, ax[l] * rx + ay[l] * ry);
        ax[l] = rx;
        ay[l] = ry;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic sequence in [0, 1).
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn fast_atan2_is_within_2e_15_of_std() {
        let mut s = 7;
        let mut worst: f64 = 0.0;
        for i in 0..2_000_000 {
            // Magnitudes over 40 decades, every quadrant, and the octant edges.
            let r = 10f64.powf(40.0 * lcg(&mut s) - 20.0);
            let a = if i % 10 == 0 {
                (i / 10 % 16) as f64 * std::f64::consts::FRAC_PI_8
            } else {
                2.0 * PI * lcg(&mut s)
            };
            let (y, x) = (r * a.sin(), r * a.cos());
            worst = worst.max((fast_atan2(y, x) - y.atan2(x)).abs());
        }
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (0.0, 0.0),
        ] {
            worst = worst.max((fast_atan2(y, x) - f64::atan2(y, x)).abs());
        }
        println!("fast_atan2: worst absolute error {worst:e}");
        assert!(worst < 2e-15, "{worst:e}");
        // The ±π side of the cut follows the sign of y, as in std.
        assert_eq!(fast_atan2(-0.0, -1.0), -PI);
        assert_eq!(fast_atan2(0.0, -1.0), PI);
    }

    #[test]
    fn source_panels_match_the_panel_formula() {
        use crate::hydro::influence::source_velocity;
        use nalgebra::Vector2;
        // A closed 40-panel ellipse with varying strengths, targets near and far.
        let nodes: Vec<Vector2<f64>> = (0..=40)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / 40.0;
                Vector2::new(0.5 * t.cos(), 0.06 * t.sin())
            })
            .collect();
        let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin()).collect();
        let mut panels = SourcePanels::default();
        panels.load(&nodes, &sigma);
        let mut s = 3;
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let tx: [f64; LANES] = std::array::from_fn(|_| 4.0 * lcg(&mut s) - 2.0);
            let ty: [f64; LANES] = std::array::from_fn(|_| 0.1 + lcg(&mut s));
            let (u, v) = panels.velocity4(&tx, &ty);
            for l in 0..LANES {
                let x = Vector2::new(tx[l], ty[l]);
                let e: Vector2<f64> = sigma
                    .iter()
                    .zip(nodes.windows(2))
                    .map(|(s, p)| *s * source_velocity(&p[0], &p[1], &x))
                    .sum();
                let f = Vector2::new(u[l], v[l]) / (2.0 * PI);
                worst = worst.max((f - e).norm());
            }
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn chain_sum_matches_the_doublet_panels() {
        use crate::hydro::influence::doublet_potential;
        use nalgebra::Vector2;
        let mut s = 5;
        let m = 301;
        let px: Vec<f64> = (0..m).map(|j| 0.01 * j as f64).collect();
        let py: Vec<f64> = (0..m).map(|j| 0.05 * (0.1 * j as f64).sin()).collect();
        let mu: Vec<f64> = (0..m).map(|j| 0.01 * (0.07 * j as f64).cos()).collect();
        let shed = (-0.003, 0.001);
        let p = |j: usize| Vector2::new(px[j], py[j]);
        for _ in 0..50 {
            let tx: [f64; LANES] = std::array::from_fn(|_| 4.0 * lcg(&mut s) - 1.0);
            let ty: [f64; LANES] = std::array::from_fn(|_| 0.4 * lcg(&mut s) - 0.2);
            let w = chain_sum4(&tx, &ty, shed, &px, &py, &mu);
            for l in 0..LANES {
                let x = Vector2::new(tx[l], ty[l]);
                let mut e =
                    mu[m - 1] * doublet_potential(&Vector2::new(shed.0, shed.1), &p(m - 1), &x);
                for j in (1..m).rev() {
                    e += mu[j - 1] * doublet_potential(&p(j), &p(j - 1), &x);
                }
                let scale: f64 = mu.iter().map(|v| v.abs()).sum();
                assert!(
                    (w[l] / (2.0 * PI) - e).abs() < 1e-15 * scale,
                    "{} {e}",
                    w[l]
                );
            }
        }
    }

    /// The pairwise sum against the one-sided lane kernel over all the
    /// vortices, on random clouds of every size about the batch lengths (0 to
    /// 4 vortices, odd sizes, short last batches) and larger ones, with a few
    /// coincident vortices: the same terms in another order, so round-off
    /// (measured ≤ 1.1e-15 relative RMS; asserted 1e-13).
    #[test]
    fn pair_sum_matches_the_one_sided_sum() {
        let mut s = 13;
        let mut pairs = BlobPairs::default();
        let delta2 = 0.02 * 0.02;
        let mut worst: f64 = 0.0;
        for n in (0..=19).chain([31, 100, 301, 1000]) {
            let mut x: Vec<f64> = (0..n).map(|_| 2.0 * lcg(&mut s) - 1.0).collect();
            let mut y: Vec<f64> = (0..n).map(|_| 0.2 * lcg(&mut s) - 0.1).collect();
            let g: Vec<f64> = (0..n).map(|_| 0.02 * (lcg(&mut s) - 0.5)).collect();
            if n > 5 {
                // Two vortices at one point: their pair's term is zero.
                (x[3], y[3]) = (x[1], y[1]);
            }
            pairs.sum(&x, &y, &g, delta2);
            assert_eq!((pairs.u().len(), pairs.v().len()), (n, n));
            let (mut err2, mut ref2) = (0.0, 0.0);
            for_lanes(&x, &y, |i, bx, by| {
                let (u, v) = blob_sum4(bx, by, &x, &y, &g, delta2);
                for l in 0..(n - i).min(LANES) {
                    let (du, dv) = (pairs.u()[i + l] - u[l], pairs.v()[i + l] - v[l]);
                    err2 += du * du + dv * dv;
                    ref2 += u[l] * u[l] + v[l] * v[l];
                }
            });
            if n == 1 {
                assert_eq!((pairs.u()[0], pairs.v()[0]), (0.0, 0.0));
            }
            if n > 1 {
                let e = (err2 / ref2).sqrt();
                assert!(e < 1e-13, "{n} vortices: {e:e}");
                worst = worst.max(e);
            }
        }
        println!("pairs against one-sided: worst relative RMS {worst:e}");
    }

    #[test]
    fn fast_ln_is_within_2_ulp_of_std() {
        let mut s = 11;
        let mut worst: f64 = 0.0;
        for i in 0..2_000_000 {
            let x = if i % 3 == 0 {
                // Near 1, where the result is small and cancellation would show.
                1.0 + 1e-3 * (lcg(&mut s) - 0.5)
            } else {
                10f64.powf(600.0 * lcg(&mut s) - 300.0)
            };
            let (f, e) = (fast_ln(x), x.ln());
            worst = worst.max((f - e).abs() / (f64::EPSILON * e.abs()).max(f64::MIN_POSITIVE));
        }
        println!("fast_ln: worst error {worst} ulp");
        assert!(worst <= 2.0, "{worst} ulp");
        assert_eq!(fast_ln(1.0), 0.0);
        assert!((fast_ln(f64::MIN_POSITIVE) - f64::MIN_POSITIVE.ln()).abs() < 1e-13);
    }
}
