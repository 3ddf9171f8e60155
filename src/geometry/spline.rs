//! Interpolating cubic spline of a planar curve, `p(t) ∈ ℝ²`, over strictly
//! increasing knots.
//!
//! The second derivatives `M_i` at the knots solve the usual tridiagonal system
//! (continuity of the first derivative at every interior knot),
//!
//! ```text
//! h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1}
//!     = 6 [ (p_{i+1} − p_i) / h_i − (p_i − p_{i-1}) / h_{i-1} ],
//! ```
//!
//! closed at each end either by a prescribed first derivative (clamped) or by
//! `M = 0` (natural), and solved by the Thomas algorithm (the matrix is strictly
//! diagonally dominant, so no pivoting is needed). The spline is linear in the
//! data `p_i`: it commutes exactly with negating a coordinate, which the skin's
//! mirror symmetry relies on, and it reproduces a straight line exactly when the
//! clamped derivatives are the line's slope.
//!
//! ## Reference
//! de Boor, *A Practical Guide to Splines*, ch. IV; Press et al., *Numerical
//! Recipes*, §3.3.

use nalgebra::Vector2;

/// Condition closing the spline system at one end.
#[derive(Clone, Copy, Debug)]
pub(crate) enum End {
    /// Prescribed first derivative dp/dt.
    Clamped(Vector2<f64>),
    /// Zero second derivative.
    Natural,
}

/// A cubic spline with its buffers; refitting reuses them.
#[derive(Clone, Debug, Default)]
pub(crate) struct Spline {
    /// Knots, strictly increasing.
    pub t: Vec<f64>,
    /// Data at the knots.
    pub p: Vec<Vector2<f64>>,
    /// Second derivatives at the knots.
    m: Vec<Vector2<f64>>,
    /// Thomas-algorithm scratch: modified super-diagonal.
    c: Vec<f64>,
    /// The factorisation's sub-diagonal and pivots (kept for [`Spline::fit_tangent`]).
    sub: Vec<f64>,
    den: Vec<f64>,
    /// [`Spline::fit_tangent`]'s scratch: ∂h and ∂slope of every interval.
    dh: Vec<f64>,
    ds: Vec<Vector2<f64>>,
}

/// Tangents of a spline's data along `dirs` directions, each array laid out
/// point-major: entry `i * dirs + j` is the derivative of point `i`'s quantity
/// along direction `j` (the general forms' argument, the tests' oracle).
#[cfg(test)]
pub(crate) struct Tangent<'a> {
    /// Number of directions.
    pub dirs: usize,
    /// ∂t_i (knots), `None` when the knots are fixed.
    pub t: Option<&'a [f64]>,
    /// ∂p_i (data).
    pub p: &'a [Vector2<f64>],
}

/// Tangent of the end condition at one end: ∂(dp/dt) of a clamped end (one
/// per direction), nothing for a natural one.
#[derive(Clone, Copy, Debug)]
pub(crate) enum EndTangent<'a> {
    /// Derivatives of the prescribed first derivative.
    Clamped(&'a [Vector2<f64>]),
    /// Zero second derivative whatever the data.
    Natural,
}

impl Spline {
    /// Solves for the knot second derivatives from `t` and `p` (filled by the
    /// caller, same length ≥ 2, `t` strictly increasing).
    pub fn fit(&mut self, start: End, end: End) {
        let n = self.t.len();
        debug_assert!(n >= 2 && self.p.len() == n);
        self.m.clear();
        self.m.resize(n, Vector2::zeros());
        self.c.clear();
        self.c.resize(n, 0.0);
        self.sub.clear();
        self.sub.resize(n, 0.0);
        self.den.clear();
        self.den.resize(n, 0.0);
        let t = &self.t;
        let p = &self.p;
        let h = |i: usize| t[i + 1] - t[i];
        let slope = |i: usize| (p[i + 1] - p[i]) / h(i);
        // Row i: a_i M_{i-1} + b_i M_i + c_i M_{i+1} = d_i.
        let row = |i: usize| -> (f64, f64, f64, Vector2<f64>) {
            if i == 0 {
                match start {
                    End::Clamped(d0) => (0.0, 2.0 * h(0), h(0), 6.0 * (slope(0) - d0)),
                    End::Natural => (0.0, 1.0, 0.0, Vector2::zeros()),
                }
            } else if i == n - 1 {
                match end {
                    End::Clamped(dn) => (h(n - 2), 2.0 * h(n - 2), 0.0, 6.0 * (dn - slope(n - 2))),
                    End::Natural => (0.0, 1.0, 0.0, Vector2::zeros()),
                }
            } else {
                (
                    h(i - 1),
                    2.0 * (h(i - 1) + h(i)),
                    h(i),
                    6.0 * (slope(i) - slope(i - 1)),
                )
            }
        };
        // Forward sweep.
        let (_, b0, c0, d0) = row(0);
        self.c[0] = c0 / b0;
        self.m[0] = d0 / b0;
        self.den[0] = b0;
        for i in 1..n {
            let (a, b, c, d) = row(i);
            let denom = b - a * self.c[i - 1];
            self.c[i] = c / denom;
            self.m[i] = (d - self.m[i - 1] * a) / denom;
            self.sub[i] = a;
            self.den[i] = denom;
        }
        // Back substitution.
        for i in (0..n - 1).rev() {
            let next = self.m[i + 1];
            self.m[i] -= next * self.c[i];
        }
    }

    /// Forward-mode derivative of [`Spline::fit`]: from the tangents of the
    /// knots and data (`d`) and of the end conditions, the tangents of the knot
    /// second derivatives, `dm[i * d.dirs + j] = ∂M_i` along direction `j`. Call
    /// after `fit` with the same end conditions' kinds. Differentiating the
    /// system `A(t) M = r(t, p)` gives `A ∂M = ∂r − ∂A M`, solved on `fit`'s
    /// factorisation (the rows' derivatives follow the rows of `fit`). The
    /// skin uses the chord-length form ([`Spline::fit_tangent_chord`]); this
    /// general one is its oracle in the tests.
    #[cfg(test)]
    pub fn fit_tangent(
        &mut self,
        d: &Tangent,
        start: EndTangent,
        end: EndTangent,
        dm: &mut Vec<Vector2<f64>>,
    ) {
        let n = self.t.len();
        let k = d.dirs;
        debug_assert!(d.p.len() == n * k && d.t.map_or(true, |dt| dt.len() == n * k));
        // ∂h_i and ∂slope_i of every interval, interval-major (every entry
        // written, so the buffers are only resized).
        let (dh, ds) = (&mut self.dh, &mut self.ds);
        dh.resize((n - 1) * k, 0.0);
        ds.resize((n - 1) * k, Vector2::zeros());
        for (i, (dh, ds)) in dh
            .chunks_exact_mut(k)
            .zip(ds.chunks_exact_mut(k))
            .enumerate()
        {
            let inv_h = 1.0 / (self.t[i + 1] - self.t[i]);
            let slope = (self.p[i + 1] - self.p[i]) * inv_h;
            let (p0, p1) = (&d.p[i * k..(i + 1) * k], &d.p[(i + 1) * k..(i + 2) * k]);
            match d.t {
                Some(dt) => {
                    let (t0, t1) = (&dt[i * k..(i + 1) * k], &dt[(i + 1) * k..(i + 2) * k]);
                    for j in 0..k {
                        let dhj = t1[j] - t0[j];
                        dh[j] = dhj;
                        ds[j] = ((p1[j] - p0[j]) - slope * dhj) * inv_h;
                    }
                }
                None => {
                    dh.fill(0.0);
                    for j in 0..k {
                        ds[j] = (p1[j] - p0[j]) * inv_h;
                    }
                }
            }
        }
        self.solve_tangent(k, start, end, dm);
    }

    /// [`Spline::fit_tangent`] of a spline whose knots are the cumulative
    /// chord lengths of its data (`t_0 = 0`, `t_{i+1} = t_i + |p_{i+1} − p_i|`),
    /// from the data tangents `dp` alone (`dirs` directions, point-major):
    /// the knots' tangents follow from them, `∂h_i = û_i·∂Δ_i` with
    /// `û_i = Δ_i / h_i` the interval's slope, and are written to `dt` for
    /// [`Spline::eval_tangent`]; the slope's tangent is the normal part,
    /// `∂slope_i = (∂Δ_i − û_i ∂h_i) / h_i`.
    pub fn fit_tangent_chord(
        &mut self,
        dirs: usize,
        dp: &[Vector2<f64>],
        start: EndTangent,
        end: EndTangent,
        dt: &mut Vec<f64>,
        dm: &mut Vec<Vector2<f64>>,
    ) {
        let n = self.t.len();
        let k = dirs;
        debug_assert!(dp.len() == n * k);
        let (dh, ds) = (&mut self.dh, &mut self.ds);
        dh.resize((n - 1) * k, 0.0);
        ds.resize((n - 1) * k, Vector2::zeros());
        dt.resize(n * k, 0.0);
        dt[..k].fill(0.0);
        for i in 0..n - 1 {
            let inv_h = 1.0 / (self.t[i + 1] - self.t[i]);
            let slope = (self.p[i + 1] - self.p[i]) * inv_h;
            let (p0, p1) = (&dp[i * k..(i + 1) * k], &dp[(i + 1) * k..(i + 2) * k]);
            let (dh, ds) = (&mut dh[i * k..(i + 1) * k], &mut ds[i * k..(i + 1) * k]);
            let (t0, t1) = dt[i * k..(i + 2) * k].split_at_mut(k);
            for j in 0..k {
                let delta = p1[j] - p0[j];
                let dhj = slope.dot(&delta);
                dh[j] = dhj;
                t1[j] = t0[j] + dhj;
                ds[j] = (delta - slope * dhj) * inv_h;
            }
        }
        self.solve_tangent(k, start, end, dm);
    }

    /// The tangents `dm` of the second derivatives from the intervals'
    /// `∂h` and `∂slope` (in `self.dh`, `self.ds`) and the end conditions',
    /// on `fit`'s factorisation: `A ∂M = ∂r − ∂A M`.
    fn solve_tangent(
        &self,
        k: usize,
        start: EndTangent,
        end: EndTangent,
        dm: &mut Vec<Vector2<f64>>,
    ) {
        let n = self.t.len();
        let (dh, ds, m) = (&self.dh, &self.ds, &self.m);
        dm.resize(n * k, Vector2::zeros());
        // Forward sweep with the right-hand side ∂r_i − ∂A_i M of each row.
        match start {
            EndTangent::Clamped(dd) => {
                let inv = 1.0 / self.den[0];
                for j in 0..k {
                    let r = (ds[j] - dd[j]) * 6.0 - (m[0] * 2.0 + m[1]) * dh[j];
                    dm[j] = r * inv;
                }
            }
            // A natural end's row is M = 0 whatever the data.
            EndTangent::Natural => dm[..k].fill(Vector2::zeros()),
        }
        for i in 1..n - 1 {
            let (mp, mi, mn) = (m[i - 1], m[i], m[i + 1]);
            let (sub, inv) = (self.sub[i], 1.0 / self.den[i]);
            let (dha, dhc) = (&dh[(i - 1) * k..i * k], &dh[i * k..(i + 1) * k]);
            let (dsa, dsc) = (&ds[(i - 1) * k..i * k], &ds[i * k..(i + 1) * k]);
            let (done, rest) = dm.split_at_mut(i * k);
            let (prev, row) = (&done[(i - 1) * k..], &mut rest[..k]);
            for j in 0..k {
                let (da, dc) = (dha[j], dhc[j]);
                let r = (dsc[j] - dsa[j]) * 6.0 - (mp * da + mi * (2.0 * (da + dc)) + mn * dc);
                row[j] = (r - prev[j] * sub) * inv;
            }
        }
        match end {
            EndTangent::Clamped(dd) => {
                let (i, inv) = (n - 1, 1.0 / self.den[n - 1]);
                let (done, last) = dm.split_at_mut(i * k);
                let prev = &done[(i - 1) * k..];
                for j in 0..k {
                    let r = (dd[j] - ds[(n - 2) * k + j]) * 6.0
                        - (m[n - 2] + m[n - 1] * 2.0) * dh[(n - 2) * k + j];
                    last[j] = (r - prev[j] * self.sub[i]) * inv;
                }
            }
            // A natural end's row is M = 0 whatever the data: r = 0, sub = 0.
            EndTangent::Natural => dm[(n - 1) * k..].fill(Vector2::zeros()),
        }
        // Back substitution.
        for i in (0..n - 1).rev() {
            let c = self.c[i];
            let (head, tail) = dm.split_at_mut((i + 1) * k);
            for (v, next) in head[i * k..].iter_mut().zip(&tail[..k]) {
                *v -= next * c;
            }
        }
    }

    /// Forward-mode derivative of [`Spline::eval`] at `x`: the tangents of the
    /// value and of the first derivative, into `dv` and `dd1` (one per
    /// direction), from the tangents `d` of the knots and data, `dm` of the
    /// second derivatives ([`Spline::fit_tangent`]) and `dx` of `x` itself
    /// (`None` when `x` is fixed). The interval is the one `eval` uses. The
    /// skin uses its value part at a fraction of the length
    /// ([`Spline::value_tangent_at_fraction`]); this general form is its
    /// oracle in the tests.
    #[cfg(test)]
    pub fn eval_tangent(
        &self,
        x: f64,
        dx: Option<&[f64]>,
        d: &Tangent,
        dm: &[Vector2<f64>],
        dv: &mut [Vector2<f64>],
        dd1: &mut [Vector2<f64>],
    ) {
        let k = d.dirs;
        let (i, h, a, b) = self.locate(x);
        let (p0, p1) = (self.p[i], self.p[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (ca, cb) = (a * a * a - a, b * b * b - b);
        let (sa, sb) = (3.0 * a * a - 1.0, 3.0 * b * b - 1.0);
        let curve = m0 * ca + m1 * cb;
        let bend = m1 * sb - m0 * sa;
        if d.t.is_none() && dx.is_none() {
            // Fixed knots and abscissa: only the data and M move.
            let w = h * h / 6.0;
            let (wa, wb) = (sa * h / 6.0, sb * h / 6.0);
            for j in 0..k {
                let (dp0, dp1) = (d.p[i * k + j], d.p[(i + 1) * k + j]);
                let (dm0, dm1) = (dm[i * k + j], dm[(i + 1) * k + j]);
                dv[j] = dp0 * a + dp1 * b + (dm0 * ca + dm1 * cb) * w;
                dd1[j] = (dp1 - dp0) / h + dm1 * wb - dm0 * wa;
            }
            return;
        }
        let zeros = [0.0; 0];
        let (dt0, dt1) = match d.t {
            Some(dt) => (&dt[i * k..(i + 1) * k], &dt[(i + 1) * k..(i + 2) * k]),
            None => (&zeros[..], &zeros[..]),
        };
        let at = |v: &[f64], j: usize| if v.is_empty() { 0.0 } else { v[j] };
        let dx = dx.unwrap_or(&zeros);
        for j in 0..k {
            let (dt0, dt1) = (at(dt0, j), at(dt1, j));
            let dh = dt1 - dt0;
            let dxj = at(dx, j);
            // a + b = 1, so ∂a = −∂b.
            let db = (dxj - dt0 - b * dh) / h;
            let da = -db;
            let (dp0, dp1) = (d.p[i * k + j], d.p[(i + 1) * k + j]);
            let (dm0, dm1) = (dm[i * k + j], dm[(i + 1) * k + j]);
            dv[j] = dp0 * a
                + dp1 * b
                + (p1 - p0) * db
                + (dm0 * ca + dm1 * cb + m0 * (sa * da) + m1 * (sb * db)) * (h * h / 6.0)
                + curve * (h * dh / 3.0);
            dd1[j] = (dp1 - dp0) / h - (p1 - p0) * (dh / (h * h))
                + (dm1 * sb - dm0 * sa + m1 * (6.0 * b * db) - m0 * (6.0 * a * da)) * (h / 6.0)
                + bend * (dh / 6.0);
        }
    }

    /// The value part of [`Spline::eval_tangent`] at `x = f t_end`, a fixed
    /// fraction `f` of the length of a spline whose knots move (`dt`, from
    /// [`Spline::fit_tangent_chord`]): `∂x = f ∂t_end`. The same operations
    /// as `eval_tangent`'s value in the same order, so the same bits, without
    /// the first derivative's tangent, which the skin's nodes do not need.
    pub fn value_tangent_at_fraction(
        &self,
        f: f64,
        dirs: usize,
        dt: &[f64],
        dp: &[Vector2<f64>],
        dm: &[Vector2<f64>],
        dv: &mut [Vector2<f64>],
    ) {
        let k = dirs;
        let n = self.t.len();
        let (i, h, a, b) = self.locate(f * self.t_end());
        let (p0, p1) = (self.p[i], self.p[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (ca, cb) = (a * a * a - a, b * b * b - b);
        let (sa, sb) = (3.0 * a * a - 1.0, 3.0 * b * b - 1.0);
        let curve = m0 * ca + m1 * cb;
        let w2 = h * h / 6.0;
        let (dt0, dt1, dt_end) = (
            &dt[i * k..(i + 1) * k],
            &dt[(i + 1) * k..(i + 2) * k],
            &dt[(n - 1) * k..n * k],
        );
        let (dp0, dp1) = (&dp[i * k..(i + 1) * k], &dp[(i + 1) * k..(i + 2) * k]);
        let (dm0, dm1) = (&dm[i * k..(i + 1) * k], &dm[(i + 1) * k..(i + 2) * k]);
        for j in 0..k {
            let (dt0, dt1) = (dt0[j], dt1[j]);
            let dh = dt1 - dt0;
            let dxj = f * dt_end[j];
            let db = (dxj - dt0 - b * dh) / h;
            let da = -db;
            dv[j] = dp0[j] * a
                + dp1[j] * b
                + (p1 - p0) * db
                + (dm0[j] * ca + dm1[j] * cb + m0 * (sa * da) + m1 * (sb * db)) * w2
                + curve * (h * dh / 3.0);
        }
    }

    /// Index of the interval `[t_i, t_{i+1}]` holding `x` (clamped to the ends).
    fn interval(&self, x: f64) -> usize {
        let n = self.t.len();
        self.t[1..n - 1].partition_point(|&ti| ti <= x)
    }

    /// The interval `i` holding `x`, its length `h` and the weights
    /// `a = (t_{i+1} − x)/h`, `b = (x − t_i)/h` (`x` clamped to the interval).
    fn locate(&self, x: f64) -> (usize, f64, f64, f64) {
        let i = self.interval(x);
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let h = t1 - t0;
        let x = x.clamp(t0, t1);
        (i, h, (t1 - x) / h, (x - t0) / h)
    }

    /// Value, first and second derivative at `x` (clamped to the knot range).
    /// At a knot the value is the knot's datum exactly.
    pub fn eval(&self, x: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let (i, h, a, b) = self.locate(x);
        let (p0, p1) = (self.p[i], self.p[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let value = p0 * a + p1 * b + (m0 * (a * a * a - a) + m1 * (b * b * b - b)) * (h * h / 6.0);
        let d1 = (p1 - p0) / h + (m1 * (3.0 * b * b - 1.0) - m0 * (3.0 * a * a - 1.0)) * (h / 6.0);
        let d2 = m0 * a + m1 * b;
        (value, d1, d2)
    }

    /// A spline over the knots `t` with data `p` (to be fitted).
    pub fn new(t: Vec<f64>, p: Vec<Vector2<f64>>) -> Self {
        Self {
            t,
            p,
            ..Self::default()
        }
    }

    /// Last knot.
    pub fn t_end(&self) -> f64 {
        self.t[self.t.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clamped spline reproduces a cubic exactly: p(t) = (t³ − t, 2t²).
    #[test]
    fn clamped_spline_reproduces_a_cubic() {
        let f = |t: f64| Vector2::new(t * t * t - t, 2.0 * t * t);
        let df = |t: f64| Vector2::new(3.0 * t * t - 1.0, 4.0 * t);
        let mut s = Spline::default();
        s.t = vec![0.0, 0.3, 0.45, 1.0, 1.7, 2.0];
        s.p = s.t.iter().map(|&t| f(t)).collect();
        s.fit(End::Clamped(df(0.0)), End::Clamped(df(2.0)));
        for k in 0..=40 {
            let x = 2.0 * k as f64 / 40.0;
            let (v, d, dd) = s.eval(x);
            // Exact up to the round-off of a 6×6 solve.
            assert!((v - f(x)).norm() < 1e-13, "{x}");
            assert!((d - df(x)).norm() < 1e-12, "{x}");
            assert!((dd - Vector2::new(6.0 * x, 4.0)).norm() < 1e-11, "{x}");
        }
    }

    #[test]
    fn natural_spline_has_zero_end_curvature_and_hits_its_knots() {
        let mut s = Spline::default();
        s.t = (0..8).map(|i| i as f64 * 0.5).collect();
        s.p =
            s.t.iter()
                .map(|&t| Vector2::new(t.sin(), t.cos()))
                .collect();
        s.fit(End::Natural, End::Natural);
        assert!(s.eval(0.0).2.norm() < 1e-15);
        assert!(s.eval(s.t_end()).2.norm() < 1e-15);
        for (t, p) in s.t.iter().zip(&s.p) {
            assert_eq!(s.eval(*t).0, *p);
        }
    }

    /// The tangents of a fit and an evaluation with moving knots, data, end
    /// slope and abscissa match central differences of `fit` + `eval` to
    /// their truncation error (h² × O(1) third derivatives ≈ 1e-10 at h = 1e-5,
    /// round-off ε/h ≈ 2e-11).
    #[test]
    fn tangents_match_central_differences() {
        // Two directions: s moves the data and end slope, u the knots and x.
        let build = |s: f64, u: f64| {
            let mut sp = Spline::default();
            sp.t = (0..7)
                .map(|i| i as f64 * 0.4 + u * (i as f64).sin())
                .collect();
            sp.p = (0..7)
                .map(|i| {
                    let x = i as f64;
                    Vector2::new(x.cos() + s * x * x, (0.7 * x).sin() - s)
                })
                .collect();
            sp.fit(End::Clamped(Vector2::new(1.0 + s, -0.5)), End::Natural);
            sp
        };
        let x_at = |u: f64| 1.3 + 0.8 * u;
        let base = build(0.0, 0.0);
        let k = 2;
        let mut dt = vec![0.0; 7 * k];
        let mut dp = vec![Vector2::zeros(); 7 * k];
        for i in 0..7 {
            let x = i as f64;
            dp[i * k] = Vector2::new(x * x, -1.0);
            dt[i * k + 1] = x.sin();
        }
        let d = Tangent {
            dirs: k,
            t: Some(&dt),
            p: &dp,
        };
        let mut fitted = base.clone();
        let mut dm = Vec::new();
        let d0 = [Vector2::new(1.0, 0.0), Vector2::zeros()];
        fitted.fit_tangent(&d, EndTangent::Clamped(&d0), EndTangent::Natural, &mut dm);
        let (mut dv, mut dd1) = ([Vector2::zeros(); 2], [Vector2::zeros(); 2]);
        fitted.eval_tangent(x_at(0.0), Some(&[0.0, 0.8]), &d, &dm, &mut dv, &mut dd1);
        let h = 1e-5;
        for (j, (ds, du)) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
            let (plus, minus) = (build(ds, du), build(-ds, -du));
            let (vp, d1p, _) = plus.eval(x_at(du));
            let (vm, d1m, _) = minus.eval(x_at(-du));
            let fd_v = (vp - vm) / (2.0 * h);
            let fd_d1 = (d1p - d1m) / (2.0 * h);
            assert!((dv[j] - fd_v).norm() < 1e-8, "{j}: {} vs {fd_v}", dv[j]);
            assert!((dd1[j] - fd_d1).norm() < 1e-8, "{j}: {} vs {fd_d1}", dd1[j]);
        }
    }

    /// The chord-length form derives the knots' tangents from the data's and
    /// agrees with the general form given those knot tangents explicitly.
    #[test]
    fn chord_length_tangents_match_the_general_form() {
        let k = 3;
        let p: Vec<Vector2<f64>> = (0..9)
            .map(|i| {
                let x = i as f64 * 0.3;
                Vector2::new(x + 0.1 * x.sin(), (1.3 * x).cos())
            })
            .collect();
        let mut sp = Spline::new(vec![0.0; 9], p);
        for i in 1..9 {
            sp.t[i] = sp.t[i - 1] + (sp.p[i] - sp.p[i - 1]).norm();
        }
        let start = Vector2::new(0.6, -0.8);
        sp.fit(End::Clamped(start), End::Natural);
        let dp: Vec<Vector2<f64>> = (0..9 * k)
            .map(|e| Vector2::new((e as f64 * 0.7).sin(), (e as f64 * 0.4).cos()))
            .collect();
        let d0 = [
            Vector2::new(0.1, 0.2),
            Vector2::new(-0.3, 0.0),
            Vector2::zeros(),
        ];
        let mut dt = vec![0.0; 9 * k];
        for i in 1..9 {
            let u = (sp.p[i] - sp.p[i - 1]).normalize();
            for j in 0..k {
                dt[i * k + j] = dt[(i - 1) * k + j] + u.dot(&(dp[i * k + j] - dp[(i - 1) * k + j]));
            }
        }
        let d = Tangent {
            dirs: k,
            t: Some(&dt),
            p: &dp,
        };
        let (mut general, mut chord, mut dt_chord) = (Vec::new(), Vec::new(), Vec::new());
        let mut other = sp.clone();
        sp.fit_tangent(
            &d,
            EndTangent::Clamped(&d0),
            EndTangent::Natural,
            &mut general,
        );
        other.fit_tangent_chord(
            k,
            &dp,
            EndTangent::Clamped(&d0),
            EndTangent::Natural,
            &mut dt_chord,
            &mut chord,
        );
        for (a, b) in dt.iter().zip(&dt_chord) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
        for (a, b) in general.iter().zip(&chord) {
            assert!((a - b).norm() < 1e-12 * (1.0 + a.norm()), "{a} vs {b}");
        }
        // The value at a fraction of the length is the general evaluation's
        // value, bit for bit, with ∂x = f ∂t_end.
        let d = Tangent {
            dirs: k,
            t: Some(&dt_chord),
            p: &dp,
        };
        let mut dv = vec![Vector2::zeros(); k];
        let (mut want, mut dd1) = (vec![Vector2::zeros(); k], vec![Vector2::zeros(); k]);
        for f in [0.0, 0.013, 0.25, 0.5, 0.77, 0.999, 1.0] {
            let dx: Vec<f64> = dt_chord[8 * k..].iter().map(|d| f * d).collect();
            other.eval_tangent(
                f * other.t_end(),
                Some(&dx),
                &d,
                &chord,
                &mut want,
                &mut dd1,
            );
            other.value_tangent_at_fraction(f, k, &dt_chord, &dp, &chord, &mut dv);
            assert_eq!(dv, want, "f = {f}");
        }
    }
}
