//! Influence of constant-strength straight panels and of desingularised point
//! vortices in 2-D.
//!
//! For a panel from `a` to `b` with unit tangent t and normal n = t rotated by
//! +90° (its left side), in local coordinates (ξ along t from `a`, η along n):
//!
//! - unit source, φ = (1/2π) ∫ ln r ds
//!   = (1/2π) [u₂ ln r₂ − u₁ ln r₁ − l + η β], with u₁ = −ξ, u₂ = l − ξ,
//!   r₁ = |x − a|, r₂ = |x − b| and β the angle the panel subtends at x
//!   (positive on the left side); its velocity is (1/2π)[ln(r₁/r₂) t + β n];
//! - unit doublet (normal n), φ = β / 2π: it jumps by +1 from the right side to
//!   the left side, and equals a vortex of circulation +1 at `b` and −1 at `a`.
//!
//! ## Reference
//! Katz, J. & Plotkin, A., *Low-Speed Aerodynamics*, 2nd ed., Cambridge UP 2001,
//! §10.2 (constant-strength source and doublet elements).

use std::f64::consts::PI;

use nalgebra::Vector2;

#[cfg(test)]
use super::treecode::kernels::{fast_atan2, fast_ln};

pub(crate) const INV_2PI: f64 = 0.5 / PI;

#[inline]
pub(crate) fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Angle subtended at `x` by the segment `a → b`, in (−π, π], positive when
/// `x` lies on the left of the segment.
#[inline]
pub(crate) fn subtended_angle(a: &Vector2<f64>, b: &Vector2<f64>, x: &Vector2<f64>) -> f64 {
    let ra = x - a;
    let rb = x - b;
    cross(&ra, &rb).atan2(ra.dot(&rb))
}

/// Potential at `x` of a unit doublet panel `a → b` (normal on its left). The
/// wake sums use the lane kernels of `treecode::kernels`; this is their oracle.
#[cfg(test)]
pub(crate) fn doublet_potential(a: &Vector2<f64>, b: &Vector2<f64>, x: &Vector2<f64>) -> f64 {
    INV_2PI * subtended_angle(a, b, x)
}

/// Potential at `x` of a doublet panel `a → b` whose strength varies linearly
/// from μ_a at `a` to μ_b at `b`, as the coefficients `(of μ_a, of μ_b)`:
/// φ = (1/2π)[μ_a β + (μ_b − μ_a)(ξ β + η ln(r₂/r₁)) / l]. It equals a uniform
/// vortex sheet of circulation μ_a − μ_b with point vortices −μ_a at `a` and
/// +μ_b at `b`.
#[inline]
pub(crate) fn linear_doublet_potential(
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    x: &Vector2<f64>,
) -> (f64, f64) {
    let d = b - a;
    let l = d.norm();
    let t = d / l;
    let r = x - a;
    let xi = r.dot(&t);
    let eta = cross(&t, &r);
    let beta = subtended_angle(a, b, x);
    let r1s = r.norm_squared().max(f64::MIN_POSITIVE);
    let r2s = (x - b).norm_squared().max(f64::MIN_POSITIVE);
    let ramp = (xi * beta + 0.5 * eta * (r2s / r1s).ln()) / l;
    (INV_2PI * (beta - ramp), INV_2PI * ramp)
}

/// Potential at `x` of a unit source panel `a → b`.
#[cfg(test)]
pub(crate) fn source_potential(a: &Vector2<f64>, b: &Vector2<f64>, x: &Vector2<f64>) -> f64 {
    panel_potentials(a, b, x).1
}

/// Potentials at `x` of a unit doublet panel and a unit source panel `a → b`,
/// `(doublet, source)`: the two share the subtended angle, the one arctangent
/// of an influence entry. Bit-identical to [`doublet_potential`] and
/// [`source_potential`] one by one, with the library's `atan2` and `ln`: the
/// oracle of the assembly, which uses [`PanelFrame`] with the lane kernels'
/// `fast_atan2` and `fast_ln`.
#[cfg(test)]
pub(crate) fn panel_potentials(a: &Vector2<f64>, b: &Vector2<f64>, x: &Vector2<f64>) -> (f64, f64) {
    let log = |rs: f64| (rs, if rs > 0.0 { rs.ln() } else { 0.0 });
    PanelFrame::new(a, b).potentials(
        a,
        x,
        subtended_angle(a, b, x),
        log((x - a).norm_squared()),
        log((x - b).norm_squared()),
    )
}

/// The angle the segment `a → b` subtends at `x` by the lane kernels'
/// `fast_atan2` (within 2e-15 of [`subtended_angle`]), as the assembly
/// computes it row by row.
#[cfg(test)]
pub(crate) fn fast_subtended_angle(a: &Vector2<f64>, b: &Vector2<f64>, x: &Vector2<f64>) -> f64 {
    let ra = x - a;
    let rb = x - b;
    fast_atan2(cross(&ra, &rb), ra.dot(&rb))
}

/// `(|x − p|², ln |x − p|²)` by the lane kernels' `fast_ln` (within 2 ulp of
/// `f64::ln`; the logarithm of a zero distance is 0 and never used), as the
/// assembly computes them row by row.
#[cfg(test)]
pub(crate) fn fast_log_distance(x: &Vector2<f64>, p: &Vector2<f64>) -> (f64, f64) {
    let rs = (x - p).norm_squared();
    (rs, if rs > 0.0 { fast_ln(rs) } else { 0.0 })
}

/// A panel's length and unit tangent, kept while a matrix is assembled.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PanelFrame {
    l: f64,
    t: Vector2<f64>,
}

impl PanelFrame {
    #[inline]
    pub(crate) fn new(a: &Vector2<f64>, b: &Vector2<f64>) -> Self {
        let d = b - a;
        let l = d.norm();
        Self { l, t: d / l }
    }

    /// [`panel_potentials`] of this panel `a → b` at `x`, given the angle
    /// `beta` it subtends there, `(|x − a|², ln |x − a|²)` and the same for
    /// `b` (the logarithm of a zero distance is never used): an assembly
    /// shares the logarithms between the two panels meeting at a node. With
    /// the library's `atan2` and `ln` the same operations as one by one, so
    /// the same bits. (The assembly evaluates its rows with
    /// [`source_entry`]; this is the per-entry form the tests check it by.)
    #[cfg(test)]
    pub(crate) fn potentials(
        &self,
        a: &Vector2<f64>,
        x: &Vector2<f64>,
        beta: f64,
        (r1s, ln_r1s): (f64, f64),
        (r2s, ln_r2s): (f64, f64),
    ) -> (f64, f64) {
        let r = x - a;
        let source = source_entry(
            self.l,
            (self.t.x, self.t.y),
            (r.x, r.y),
            beta,
            (r1s, ln_r1s),
            (r2s, ln_r2s),
        );
        (INV_2PI * beta, source)
    }

    /// The panel's length.
    #[inline]
    pub(crate) fn length(&self) -> f64 {
        self.l
    }

    /// The panel's unit tangent.
    #[inline]
    pub(crate) fn tangent(&self) -> Vector2<f64> {
        self.t
    }
}

/// The source entry of [`PanelFrame::potentials`] on scalars, as the
/// assembly's rows evaluate it (the same operations in the same order): a
/// panel of length `l` and unit tangent `(tx, ty)`, `(rx, ry)` = x − a, the
/// angle `beta` it subtends at x and `(|x − a|², ln |x − a|²)`,
/// `(|x − b|², ln |x − b|²)`.
#[inline(always)]
pub(crate) fn source_entry(
    l: f64,
    (tx, ty): (f64, f64),
    (rx, ry): (f64, f64),
    beta: f64,
    (r1s, ln_r1s): (f64, f64),
    (r2s, ln_r2s): (f64, f64),
) -> f64 {
    // ξ = r·t, η = t × r.
    let xi = rx * tx + ry * ty;
    let eta = tx * ry - ty * rx;
    let log_term = |u: f64, rs: f64, ln: f64| if rs > 0.0 { 0.5 * u * ln } else { 0.0 };
    let beta_s = if eta == 0.0 { 0.0 } else { beta };
    INV_2PI * (log_term(l - xi, r2s, ln_r2s) - log_term(-xi, r1s, ln_r1s) - l + eta * beta_s)
}

/// Velocity at `x` induced by a unit source panel `a → b` (the wake sums use
/// the lane kernel `treecode::kernels::SourcePanels`; this is its oracle).
#[cfg(test)]
pub(crate) fn source_velocity(
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    x: &Vector2<f64>,
) -> Vector2<f64> {
    let d = b - a;
    let t = d / d.norm();
    let n = Vector2::new(-t.y, t.x);
    let r1s = (x - a).norm_squared().max(f64::MIN_POSITIVE);
    let r2s = (x - b).norm_squared().max(f64::MIN_POSITIVE);
    INV_2PI * (0.5 * (r1s / r2s).ln() * t + subtended_angle(a, b, x) * n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn source_velocity_is_the_gradient_of_its_potential() {
        let (a, b) = (Vector2::new(0.2, -0.1), Vector2::new(1.0, 0.4));
        let h = 1e-6;
        for x in [
            Vector2::new(0.3, 0.8),
            Vector2::new(1.5, -0.7),
            Vector2::new(0.6, 0.1),
        ] {
            let gx = (source_potential(&a, &b, &(x + Vector2::x() * h))
                - source_potential(&a, &b, &(x - Vector2::x() * h)))
                / (2.0 * h);
            let gy = (source_potential(&a, &b, &(x + Vector2::y() * h))
                - source_potential(&a, &b, &(x - Vector2::y() * h)))
                / (2.0 * h);
            let v = source_velocity(&a, &b, &x);
            assert!((v - Vector2::new(gx, gy)).norm() < 1e-7, "{v} vs {gx} {gy}");
        }
    }

    #[test]
    fn doublet_jumps_by_one_and_source_flux_is_one() {
        let (a, b) = (Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0));
        let e = 1e-9;
        let left = doublet_potential(&a, &b, &Vector2::new(0.4, e));
        let right = doublet_potential(&a, &b, &Vector2::new(0.4, -e));
        assert!((left - 0.5).abs() < 1e-8 && (right + 0.5).abs() < 1e-8);
        let up = source_velocity(&a, &b, &Vector2::new(0.4, e)).y;
        let down = source_velocity(&a, &b, &Vector2::new(0.4, -e)).y;
        assert!((up - down - 1.0).abs() < 1e-8);
        // Far away a unit source panel of length 1 looks like a point source.
        let x = Vector2::new(300.0, 400.0);
        let far = source_potential(&a, &b, &x);
        assert!((far - INV_2PI * (x - Vector2::new(0.5, 0.0)).norm().ln()).abs() < 1e-6);
    }

    /// The assembly's entries (fast arctangent and logarithm) against the
    /// library-call oracle on a 40-panel ellipse, at every control point:
    /// the doublet within 2e-15/2π (the arctangent's bound), the source
    /// within 1e-15 (a few ulp of its logarithm terms and the angle's bound).
    #[test]
    fn fast_entries_match_the_panel_formulas() {
        let nodes: Vec<Vector2<f64>> = (0..=40)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / 40.0;
                Vector2::new(0.5 * t.cos(), 0.06 * t.sin())
            })
            .collect();
        let (mut dd, mut ds): (f64, f64) = (0.0, 0.0);
        for i in 0..40 {
            let cp = 0.5 * (nodes[i] + nodes[i + 1]) - 1e-9 * Vector2::new(0.0, 1.0);
            for k in 0..40 {
                let (a, b) = (&nodes[k], &nodes[k + 1]);
                let (d0, s0) = panel_potentials(a, b, &cp);
                let (d1, s1) = PanelFrame::new(a, b).potentials(
                    a,
                    &cp,
                    fast_subtended_angle(a, b, &cp),
                    fast_log_distance(&cp, a),
                    fast_log_distance(&cp, b),
                );
                dd = dd.max((d1 - d0).abs());
                ds = ds.max((s1 - s0).abs());
            }
        }
        println!("doublet {dd:e}, source {ds:e}");
        assert!(dd <= 2e-15 * INV_2PI, "{dd:e}");
        assert!(ds <= 1e-15, "{ds:e}");
    }

    #[test]
    fn linear_doublet_reduces_to_constant_and_matches_quadrature() {
        let (a, b) = (Vector2::new(0.1, 0.2), Vector2::new(0.9, -0.3));
        let x = Vector2::new(0.7, 0.6);
        let (pa, pb) = linear_doublet_potential(&a, &b, &x);
        assert!((pa + pb - doublet_potential(&a, &b, &x)).abs() < 1e-14);
        // Midpoint quadrature of (1/2π) ∫ μ(s) n·(x − ξ)/|x − ξ|² ds with μ = s/l.
        let (d, m) = (b - a, 20000);
        let n = Vector2::new(-d.y, d.x) / d.norm();
        let q: f64 = (0..m)
            .map(|i| {
                let f = (i as f64 + 0.5) / m as f64;
                let r = x - (a + f * d);
                f * n.dot(&r) / r.norm_squared() * d.norm() / m as f64
            })
            .sum();
        assert!((INV_2PI * q - pb).abs() < 1e-8, "{} {}", INV_2PI * q, pb);
    }
}
