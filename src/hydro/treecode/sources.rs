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
use super::kernels::{SourcePanels, LANES};
use super::local::{order_at, LOCAL_MAX_ORDER, LOCAL_THETA};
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
        self.build_to(nodes, sigma, ORDER);
    }

    /// [`SourceExpansion::build`] to `order` terms.
    fn build_to(&mut self, nodes: &[Vector2<f64>], sigma: &[f64], order: usize) {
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
        self.coeffs.resize(order, Complex::new(0.0, 0.0));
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

/// Most panels in a group of [`SourceGroups`].
pub const SOURCE_GROUP: usize = 5;

/// One group of [`SourceGroups`]: its centre and radius² (its coefficients
/// D_0 … D_{P−1} at `g·P..(g + 1)·P`, P = [`LOCAL_MAX_ORDER`]).
#[derive(Clone, Copy, Debug, Default)]
struct SourceGroup {
    centre: Vector2<f64>,
    radius2: f64,
}

/// The body's source panels in groups of at most [`SOURCE_GROUP`]
/// consecutive panels, each with its own multipole (the expansion of
/// [`SourceExpansion`] about the group's centre c_g, radius r_g), for the
/// targets near the body as a whole.
///
/// Per node of a group, the multipole's terms beyond order p add up to at
/// most |W_k| t^(p+1)/((p+1)(1 − t)), t = r_g/|z − c_g|, W_k the node's weight
/// (σ t̄ of the panel it ends less that of the one it starts, within the
/// group): the bound of [`super::ChainLocal`], met in the same way, at the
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
        let n = sigma.len();
        debug_assert_eq!(nodes.len(), n + 1);
        let count = n.div_ceil(SOURCE_GROUP);
        self.groups.resize(count, SourceGroup::default());
        self.panels.resize_with(count, SourcePanels::default);
        self.re.clear();
        self.im.clear();
        self.re.resize(count * LOCAL_MAX_ORDER, 0.0);
        self.im.resize(count * LOCAL_MAX_ORDER, 0.0);
        let expansion = &mut self.expansion;
        for g in 0..count {
            let (k0, k1) = (g * SOURCE_GROUP, ((g + 1) * SOURCE_GROUP).min(n));
            let (nodes, sigma) = (&nodes[k0..=k1], &sigma[k0..k1]);
            self.panels[g].load(nodes, sigma);
            expansion.build_to(nodes, sigma, LOCAL_MAX_ORDER);
            self.groups[g] = SourceGroup {
                centre: expansion.centre,
                radius2: expansion.radius * expansion.radius,
            };
            let range = g * LOCAL_MAX_ORDER..(g + 1) * LOCAL_MAX_ORDER;
            for ((re, im), d) in self.re[range.clone()]
                .iter_mut()
                .zip(&mut self.im[range])
                .zip(&expansion.coeffs)
            {
                *re = d.re;
                *im = d.im;
            }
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
        for (g, group) in self.groups.iter().enumerate() {
            let (a, b) = if far(group) {
                self.multipole4(g, tx, ty)
            } else {
                self.panels[g].velocity4(tx, ty)
            };
            for l in 0..LANES {
                u[l] += a[l];
                v[l] += b[l];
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
        let t2 = n2.iter().fold(0.0_f64, |t, n2| t.max(group.radius2 / n2));
        let p = order_at(t2);
        let offset = g * LOCAL_MAX_ORDER;
        let (re, im) = (&self.re[offset..offset + p], &self.im[offset..offset + p]);
        let ir: [f64; LANES] = std::array::from_fn(|l| rx[l] / n2[l]);
        let ii: [f64; LANES] = std::array::from_fn(|l| -ry[l] / n2[l]);
        // Σ_{n<p} D_n wⁿ⁺¹ by Horner in 1/w, as SourceExpansion::velocity4.
        let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
        for (dr, di) in re.iter().zip(im).rev() {
            for l in 0..LANES {
                let (r, i) = (ar[l] + dr, ai[l] + di);
                ar[l] = r * ir[l] - i * ii[l];
                ai[l] = r * ii[l] + i * ir[l];
            }
        }
        (ar, std::array::from_fn(|l| -ai[l]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::treecode::kernels::SourcePanels;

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
