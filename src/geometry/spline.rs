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
    /// [`Spline::fit_tangent`]'s scratch: ∂h and ∂slope of every interval
    /// (the slope's x and y apart); `ds` is also
    /// [`Spline::fit_tangent_chord`]'s carried `u_{i−1}`.
    #[cfg(test)]
    dh: Vec<f64>,
    ds: Lanes,
}

/// A planar quantity's tangents along `dirs` directions with x and y in
/// separate arrays, each point-major (entry `i * dirs + j` is point `i`'s
/// along direction `j`): the loops over the directions then run on plain
/// `f64` slices and vectorise, with no lane shuffles for the dot products
/// and perpendiculars.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lanes {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Lanes {
    /// Sets both arrays to `len` entries (new ones zero).
    pub fn resize(&mut self, len: usize) {
        self.x.resize(len, 0.0);
        self.y.resize(len, 0.0);
    }

    /// Both arrays' `len` entries from `start`.
    pub fn rows(&self, start: usize, len: usize) -> (&[f64], &[f64]) {
        (&self.x[start..][..len], &self.y[start..][..len])
    }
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

/// A point located among a spline's knots ([`Spline::locate_at`]): its
/// interval `i`, the interval's length `h` and the weights `a`, `b`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Located {
    i: usize,
    h: f64,
    a: f64,
    b: f64,
}

/// Tangent of the end condition at one end: ∂(dp/dt) of a clamped end (one
/// per direction), nothing for a natural one.
#[derive(Clone, Copy, Debug)]
pub(crate) enum EndTangent<'a> {
    /// Derivatives of the prescribed first derivative, x and y apart.
    Clamped(&'a [f64], &'a [f64]),
    /// Zero second derivative whatever the data.
    Natural,
}

impl Spline {
    /// Solves for the knot second derivatives from `t` and `p` (filled by the
    /// caller, same length ≥ 2, `t` strictly increasing).
    pub fn fit(&mut self, start: End, end: End) {
        let n = self.t.len();
        debug_assert!(n >= 2 && self.p.len() == n);
        // Every entry is written below except `sub[0]`, which row 0 does
        // not have.
        self.m.resize(n, Vector2::zeros());
        self.c.resize(n, 0.0);
        self.sub.resize(n, 0.0);
        self.den.resize(n, 0.0);
        self.sub[0] = 0.0;
        let (t, p) = (&self.t, &self.p);
        // Row i: a_i M_{i-1} + b_i M_i + c_i M_{i+1} = d_i, with the
        // interval lengths h and slopes (p_{i+1} − p_i) / h of each interval
        // formed once and carried to the next row.
        let mut h_prev = t[1] - t[0];
        let mut slope_prev = (p[1] - p[0]) / h_prev;
        let (b0, c0, d0) = match start {
            End::Clamped(d0) => (2.0 * h_prev, h_prev, 6.0 * (slope_prev - d0)),
            End::Natural => (1.0, 0.0, Vector2::zeros()),
        };
        // Forward sweep.
        self.c[0] = c0 / b0;
        self.m[0] = d0 / b0;
        self.den[0] = b0;
        for i in 1..n {
            let (a, b, c, d) = if i == n - 1 {
                match end {
                    End::Clamped(dn) => (h_prev, 2.0 * h_prev, 0.0, 6.0 * (dn - slope_prev)),
                    End::Natural => (0.0, 1.0, 0.0, Vector2::zeros()),
                }
            } else {
                let h = t[i + 1] - t[i];
                let slope = (p[i + 1] - p[i]) / h;
                let row = (h_prev, 2.0 * (h_prev + h), h, 6.0 * (slope - slope_prev));
                (h_prev, slope_prev) = (h, slope);
                row
            };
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
        self.dh.resize((n - 1) * k, 0.0);
        self.ds.resize((n - 1) * k);
        for i in 0..n - 1 {
            let inv_h = 1.0 / (self.t[i + 1] - self.t[i]);
            let slope = (self.p[i + 1] - self.p[i]) * inv_h;
            for j in 0..k {
                let (p0, p1) = (d.p[i * k + j], d.p[(i + 1) * k + j]);
                let e = i * k + j;
                let ds = match d.t {
                    Some(dt) => {
                        let dhj = dt[(i + 1) * k + j] - dt[i * k + j];
                        self.dh[e] = dhj;
                        ((p1 - p0) - slope * dhj) * inv_h
                    }
                    None => {
                        self.dh[e] = 0.0;
                        (p1 - p0) * inv_h
                    }
                };
                (self.ds.x[e], self.ds.y[e]) = (ds.x, ds.y);
            }
        }
        let mut lanes = Lanes::default();
        self.solve_tangent(k, start, end, &mut lanes);
        dm.clear();
        dm.extend(
            lanes
                .x
                .iter()
                .zip(&lanes.y)
                .map(|(&x, &y)| Vector2::new(x, y)),
        );
    }

    /// [`Spline::fit_tangent`] of a spline whose knots are the cumulative
    /// chord lengths of its data (`t_0 = 0`, `t_{i+1} = t_i + |p_{i+1} − p_i|`),
    /// from the data tangents `dp` alone (`dirs` directions, point-major):
    /// the knots' tangents follow from them, `∂h_i = û_i·∂Δ_i` with
    /// `û_i = Δ_i / h_i` the interval's slope, and are written to `dt` for
    /// [`Spline::value_tangent_at_fraction`]; the slope's tangent is the
    /// normal part, `∂slope_i = (∂Δ_i − û_i ∂h_i) / h_i`.
    ///
    /// The right-hand side `∂r − ∂A M` of interior row `i` splits into a part
    /// of interval `i` and one of interval `i − 1`,
    ///
    /// ```text
    /// q_i = 6 ∂slope_i − ∂h_i (2 M_i + M_{i+1})   = e_i ∂Δ_i − ∂h_i (Û_i + 2 M_i + M_{i+1}),
    /// u_i = 6 ∂slope_i + ∂h_i (M_i + 2 M_{i+1})   = e_i ∂Δ_i − ∂h_i (Û_i − M_i − 2 M_{i+1}),
    /// row i:  q_i − u_{i−1},   clamped start: q_0 − 6 ∂d_0,   clamped end: 6 ∂d_n − u_{n−2},
    /// ```
    ///
    /// with `e_i = 6 / h_i` and `Û_i = e_i û_i`: the two vector coefficients
    /// are made once an interval, and a direction's interval costs two
    /// products and a difference a coordinate for each part, carried to the
    /// next row in one buffer. Each interval is formed in the loop of the
    /// forward sweep's row that first reads it.
    pub fn fit_tangent_chord(
        &mut self,
        dirs: usize,
        dp: &Lanes,
        start: EndTangent,
        end: EndTangent,
        dt: &mut Vec<f64>,
        dm: &mut Lanes,
    ) {
        let n = self.t.len();
        let k = dirs;
        // (`dp` may hold rows past the last point, unread.)
        debug_assert!(n >= 2 && dp.x.len() >= n * k && dp.y.len() >= n * k);
        dt.resize(n * k, 0.0);
        dt[..k].fill(0.0);
        dm.resize(n * k);
        // `carry` holds u_{i−1}: before row 0, 6 ∂d_0 of a clamped start.
        // (Taken out of `self` for the loop, which reads the spline.)
        let mut carry = std::mem::take(&mut self.ds);
        carry.resize(k);
        let clamped_start = match start {
            EndTangent::Clamped(ddx, ddy) => {
                for (c, &d) in carry.x.iter_mut().zip(&ddx[..k]) {
                    *c = d * 6.0;
                }
                for (c, &d) in carry.y.iter_mut().zip(&ddy[..k]) {
                    *c = d * 6.0;
                }
                true
            }
            EndTangent::Natural => false,
        };
        // The rows walked in step with iterators (no index arithmetic or
        // bounds checks a row); row i − 1 of `dm` and knot i are the
        // previous items. Row 0 has no sub-diagonal: its `prev` (any finite
        // row, here ∂p_0) is read times zero.
        let coefs = (0..n - 1).map(|i| self.chord_row(i));
        let data =
            dp.x.chunks_exact(k)
                .zip(dp.x.chunks_exact(k).skip(1))
                .zip(dp.y.chunks_exact(k).zip(dp.y.chunks_exact(k).skip(1)));
        let (mut rows_x, mut rows_y) = (dm.x.chunks_exact_mut(k), dm.y.chunks_exact_mut(k));
        let mut knots = dt.chunks_exact_mut(k);
        let (mut prev_x, mut prev_y): (&[f64], &[f64]) = (&dp.x[..k], &dp.y[..k]);
        let mut t0: &[f64] = knots.next().unwrap_or_default();
        let rows = coefs
            .zip(data)
            .zip(rows_x.by_ref().zip(rows_y.by_ref()).zip(knots));
        for (i, ((coef, ((p0x, p1x), (p0y, p1y))), ((row_x, row_y), t1))) in rows.enumerate() {
            chord_row(
                &coef,
                [p0x, p0y, p1x, p1y, t0, prev_x, prev_y],
                t1,
                &mut carry.x,
                &mut carry.y,
                row_x,
                row_y,
            );
            if i == 0 && !clamped_start {
                // A natural end's row is M = 0 whatever the data.
                row_x.fill(0.0);
                row_y.fill(0.0);
            }
            (prev_x, prev_y, t0) = (row_x, row_y, t1);
        }
        let (done_x, last_x) = dm.x.split_at_mut((n - 1) * k);
        let (done_y, last_y) = dm.y.split_at_mut((n - 1) * k);
        match end {
            EndTangent::Clamped(ddx, ddy) => {
                let (inv, sub) = (1.0 / self.den[n - 1], self.sub[n - 1]);
                let (prev_x, prev_y) = (&done_x[(n - 2) * k..], &done_y[(n - 2) * k..]);
                let rows = [
                    (ddx, &carry.x, prev_x, last_x),
                    (ddy, &carry.y, prev_y, last_y),
                ];
                for (dd, u, prev, last) in rows {
                    for (((o, &d), &u), &p) in last.iter_mut().zip(&dd[..k]).zip(u).zip(prev) {
                        *o = (d * 6.0 - u - p * sub) * inv;
                    }
                }
            }
            // A natural end's row is M = 0 whatever the data.
            EndTangent::Natural => {
                last_x.fill(0.0);
                last_y.fill(0.0);
            }
        }
        self.ds = carry;
        self.back_substitute(k, dm);
    }

    /// Row `i`'s coefficients of [`Spline::fit_tangent_chord`]'s sweep.
    fn chord_row(&self, i: usize) -> ChordRow {
        let (inv_h, slope) = self.chord_slope(i);
        let e = 6.0 * inv_h;
        let scaled = slope * e;
        let (mi, mn) = (self.m[i], self.m[i + 1]);
        ChordRow {
            slope,
            e,
            q: scaled + mi * 2.0 + mn,
            u: scaled - mi - mn * 2.0,
            sub: self.sub[i],
            inv: 1.0 / self.den[i],
        }
    }

    /// `1 / h_i` and the unit slope `(p_{i+1} − p_i) / h_i` of interval `i`.
    fn chord_slope(&self, i: usize) -> (f64, Vector2<f64>) {
        let inv_h = 1.0 / (self.t[i + 1] - self.t[i]);
        (inv_h, (self.p[i + 1] - self.p[i]) * inv_h)
    }

    /// The back substitution of the tangents' solve on `fit`'s
    /// factorisation, both coordinates: `∂M_i −= c_i ∂M_{i+1}`.
    fn back_substitute(&self, k: usize, dm: &mut Lanes) {
        let n = self.t.len();
        for i in (0..n - 1).rev() {
            let (head_x, tail_x) = dm.x.split_at_mut((i + 1) * k);
            let (head_y, tail_y) = dm.y.split_at_mut((i + 1) * k);
            back_row(
                self.c[i],
                [&tail_x[..k], &tail_y[..k]],
                &mut head_x[i * k..],
                &mut head_y[i * k..],
            );
        }
    }

    /// The tangents `dm` of the second derivatives from the intervals'
    /// `∂h` and `∂slope` (in `self.dh`, `self.ds`, every interval's) and the
    /// end conditions', on `fit`'s factorisation: `A ∂M = ∂r − ∂A M`, row by
    /// row as `fit` builds it (the general form's solve, the tests' oracle).
    #[cfg(test)]
    fn solve_tangent(&mut self, k: usize, start: EndTangent, end: EndTangent, dm: &mut Lanes) {
        let n = self.t.len();
        dm.resize(n * k);
        // Forward sweep with the right-hand side ∂r_i − ∂A_i M of each row.
        match start {
            EndTangent::Clamped(ddx, ddy) => {
                let (m, dh, ds) = (&self.m, &self.dh, &self.ds);
                let inv = 1.0 / self.den[0];
                let w = m[0] * 2.0 + m[1];
                let (dh, (dsx, dsy)) = (&dh[..k], ds.rows(0, k));
                let (ddx, ddy) = (&ddx[..k], &ddy[..k]);
                let (rx, ry) = (&mut dm.x[..k], &mut dm.y[..k]);
                for j in 0..k {
                    rx[j] = ((dsx[j] - ddx[j]) * 6.0 - w.x * dh[j]) * inv;
                    ry[j] = ((dsy[j] - ddy[j]) * 6.0 - w.y * dh[j]) * inv;
                }
            }
            // A natural end's row is M = 0 whatever the data.
            EndTangent::Natural => {
                dm.x[..k].fill(0.0);
                dm.y[..k].fill(0.0);
            }
        }
        for i in 1..n - 1 {
            let (mp, mi, mn) = (self.m[i - 1], self.m[i], self.m[i + 1]);
            let (sub, inv) = (self.sub[i], 1.0 / self.den[i]);
            let (done_x, rest_x) = dm.x.split_at_mut(i * k);
            let (done_y, rest_y) = dm.y.split_at_mut(i * k);
            let prev = [&done_x[(i - 1) * k..][..k], &done_y[(i - 1) * k..][..k]];
            let row = (&mut rest_x[..k], &mut rest_y[..k]);
            let row_m = [mp, mi, mn];
            let (dha, dhc) = (&self.dh[(i - 1) * k..][..k], &self.dh[i * k..][..k]);
            let (dsax, dsay) = self.ds.rows((i - 1) * k, k);
            let (dscx, dscy) = self.ds.rows(i * k, k);
            let m_x = row_m.map(|v| v.x);
            let m_y = row_m.map(|v| v.y);
            sweep_row(m_x, sub, inv, [dha, dhc, dsax, dscx, prev[0]], row.0);
            sweep_row(m_y, sub, inv, [dha, dhc, dsay, dscy, prev[1]], row.1);
        }
        let (m, dh, ds) = (&self.m, &self.dh, &self.ds);
        match end {
            EndTangent::Clamped(ddx, ddy) => {
                let (i, inv, sub) = (n - 1, 1.0 / self.den[n - 1], self.sub[n - 1]);
                let w = m[n - 2] + m[n - 1] * 2.0;
                let (dh, (dsx, dsy)) = (&dh[(n - 2) * k..][..k], ds.rows((n - 2) * k, k));
                let (ddx, ddy) = (&ddx[..k], &ddy[..k]);
                let (done_x, last_x) = dm.x.split_at_mut(i * k);
                let (done_y, last_y) = dm.y.split_at_mut(i * k);
                let (prev_x, prev_y) = (&done_x[(i - 1) * k..][..k], &done_y[(i - 1) * k..][..k]);
                let (last_x, last_y) = (&mut last_x[..k], &mut last_y[..k]);
                for j in 0..k {
                    let rx = (ddx[j] - dsx[j]) * 6.0 - w.x * dh[j];
                    let ry = (ddy[j] - dsy[j]) * 6.0 - w.y * dh[j];
                    last_x[j] = (rx - prev_x[j] * sub) * inv;
                    last_y[j] = (ry - prev_y[j] * sub) * inv;
                }
            }
            // A natural end's row is M = 0 whatever the data: r = 0, sub = 0.
            EndTangent::Natural => {
                dm.x[(n - 1) * k..].fill(0.0);
                dm.y[(n - 1) * k..].fill(0.0);
            }
        }
        self.back_substitute(k, dm);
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
    /// [`Spline::fit_tangent_chord`]): `∂x = f ∂t_end`, for the first
    /// `dv.0.len()` of the `dirs` directions (x and y apart), without the
    /// first derivative's tangent, which the skin's nodes do not need.
    ///
    /// `eval_tangent`'s value is linear in the seven tangents it reads; with
    /// `∂b = (f ∂t_end − a ∂t_i − b ∂t_{i+1}) / h` (`a + b = 1`) and
    /// `∂h = ∂t_{i+1} − ∂t_i` its terms regroup to
    ///
    /// ```text
    /// ∂v = a ∂p_i + b ∂p_{i+1} + w ca ∂M_i + w cb ∂M_{i+1}
    ///    + G (f/h) ∂t_end − (G a/h + H) ∂t_i − (G b/h − H) ∂t_{i+1},
    /// G = (p_{i+1} − p_i) + w (M_{i+1} sb − M_i sa),   H = (M_i ca + M_{i+1} cb) h / 3,
    /// ```
    ///
    /// `w = h²/6`: one product and a sum a coefficient a coordinate and
    /// direction, the coefficients made once a node.
    pub fn value_tangent_at_fraction(
        &self,
        f: f64,
        dirs: usize,
        dt: &[f64],
        dp: &Lanes,
        dm: &Lanes,
        dv: (&mut [f64], &mut [f64]),
    ) {
        let k = dirs;
        let n = self.t.len();
        let (i, h, a, b) = self.locate(f * self.t_end());
        let (p0, p1) = (self.p[i], self.p[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (ca, cb) = (a * a * a - a, b * b * b - b);
        let (sa, sb) = (3.0 * a * a - 1.0, 3.0 * b * b - 1.0);
        let w = h * h / 6.0;
        let g = (p1 - p0) + (m1 * sb - m0 * sa) * w;
        let stretch = (m0 * ca + m1 * cb) * (h / 3.0);
        let inv_h = 1.0 / h;
        let coef = ValueWeights {
            a,
            b,
            ma: w * ca,
            mb: w * cb,
            end: g * (f * inv_h),
            t0: -(g * (a * inv_h) + stretch),
            t1: -(g * (b * inv_h) - stretch),
        };
        let used = dv.0.len();
        debug_assert!(used <= k);
        let (dt0, dt1, dt_end) = (
            &dt[i * k..][..used],
            &dt[(i + 1) * k..][..used],
            &dt[(n - 1) * k..][..used],
        );
        let ((dp0x, dp0y), (dp1x, dp1y)) = (dp.rows(i * k, used), dp.rows((i + 1) * k, used));
        let ((dm0x, dm0y), (dm1x, dm1y)) = (dm.rows(i * k, used), dm.rows((i + 1) * k, used));
        value_tangents(
            &coef,
            [dt0, dt1, dt_end],
            [dp0x, dp0y, dp1x, dp1y, dm0x, dm0y, dm1x, dm1y],
            dv,
        );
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

    /// Where `x` falls among the knots, for [`Spline::eval_at`]: valid while
    /// the knots stay as they are (e.g. the fixed knots of the camber).
    pub fn locate_at(&self, x: f64) -> Located {
        let (i, h, a, b) = self.locate(x);
        Located { i, h, a, b }
    }

    /// Value, first and second derivative at `x` (clamped to the knot range).
    /// At a knot the value is the knot's datum exactly.
    pub fn eval(&self, x: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        self.eval_at(self.locate_at(x))
    }

    /// [`Spline::eval`] at a point located once ([`Spline::locate_at`]),
    /// the same bits.
    pub fn eval_at(&self, at: Located) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let Located { i, h, a, b } = at;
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

/// The coefficients of [`Spline::value_tangent_at_fraction`]'s node: of the
/// data `∂p_i`, `∂p_{i+1}`, of `∂M_i`, `∂M_{i+1}` and of the knots `∂t_end`,
/// `∂t_i`, `∂t_{i+1}`.
struct ValueWeights {
    a: f64,
    b: f64,
    ma: f64,
    mb: f64,
    end: Vector2<f64>,
    t0: Vector2<f64>,
    t1: Vector2<f64>,
}

/// One row of [`Spline::fit_tangent_chord`]'s forward sweep: interval `i`'s
/// unit slope `û`, `e = 6 / h`, the coefficients of `q_i` and `u_i`, the
/// row's sub-diagonal and `1 / den`.
struct ChordRow {
    slope: Vector2<f64>,
    e: f64,
    q: Vector2<f64>,
    u: Vector2<f64>,
    sub: f64,
    inv: f64,
}

// The loops over the directions below take the slices they write as
// parameters: the compiler then knows those overlap nothing else (a
// function's `&mut` slice aliases none of its other pointers, also once
// inlined) and vectorises the loops without run-time overlap checks, which
// it gives up on beyond a few arrays.

/// Row `i` of [`Spline::fit_tangent_chord`]'s forward sweep with its interval
/// `i` formed in the same loop: from the data `[∂p_i x, y, ∂p_{i+1} x, y,
/// ∂t_i]` and the previous row `[prev x, prev y]`, it writes `∂t_{i+1}`,
/// replaces `u_{i−1}` in `carry` by `u_i` and writes the row's x and y.
#[inline(always)]
fn chord_row(
    r: &ChordRow,
    [p0x, p0y, p1x, p1y, t0, prev_x, prev_y]: [&[f64]; 7],
    t1: &mut [f64],
    carry_x: &mut [f64],
    carry_y: &mut [f64],
    row_x: &mut [f64],
    row_y: &mut [f64],
) {
    let k = row_x.len();
    let (p0x, p0y, p1x, p1y, t0) = (&p0x[..k], &p0y[..k], &p1x[..k], &p1y[..k], &t0[..k]);
    let (prev_x, prev_y) = (&prev_x[..k], &prev_y[..k]);
    let (t1, carry_x, carry_y, row_y) = (
        &mut t1[..k],
        &mut carry_x[..k],
        &mut carry_y[..k],
        &mut row_y[..k],
    );
    let ChordRow {
        slope,
        e,
        q,
        u,
        sub,
        inv,
    } = *r;
    for j in 0..k {
        let (delta_x, delta_y) = (p1x[j] - p0x[j], p1y[j] - p0y[j]);
        let dh = slope.x * delta_x + slope.y * delta_y;
        t1[j] = t0[j] + dh;
        let (ex, ey) = (delta_x * e, delta_y * e);
        let rx = (ex - dh * q.x) - carry_x[j];
        let ry = (ey - dh * q.y) - carry_y[j];
        carry_x[j] = ex - dh * u.x;
        carry_y[j] = ey - dh * u.y;
        row_x[j] = (rx - prev_x[j] * sub) * inv;
        row_y[j] = (ry - prev_y[j] * sub) * inv;
    }
}

/// One direction of an interior row of [`Spline::solve_tangent`]'s forward
/// sweep, one coordinate: `(6 (∂s_c − ∂s_a) − (M_{i−1} ∂h_a + 2 M_i (∂h_a +
/// ∂h_c) + M_{i+1} ∂h_c) − sub · prev) / den`.
#[cfg(test)]
#[inline(always)]
fn sweep_entry(
    [mp, mi, mn]: [f64; 3],
    sub: f64,
    inv: f64,
    [da, dc, dsa, dsc, prev]: [f64; 5],
) -> f64 {
    let r = (dsc - dsa) * 6.0 - (mp * da + mi * (2.0 * (da + dc)) + mn * dc);
    (r - prev * sub) * inv
}

/// An interior row of the forward sweep, one coordinate, from
/// `[∂h_a, ∂h_c, ∂s_a, ∂s_c, prev]`.
#[cfg(test)]
#[inline(always)]
fn sweep_row(
    m: [f64; 3],
    sub: f64,
    inv: f64,
    [dha, dhc, dsa, dsc, prev]: [&[f64]; 5],
    row: &mut [f64],
) {
    let k = row.len();
    let (dha, dhc, dsa, dsc, prev) = (&dha[..k], &dhc[..k], &dsa[..k], &dsc[..k], &prev[..k]);
    for j in 0..k {
        row[j] = sweep_entry(m, sub, inv, [dha[j], dhc[j], dsa[j], dsc[j], prev[j]]);
    }
}

/// One row of the back substitution, both coordinates: `row −= c · next`.
#[inline(always)]
fn back_row(c: f64, [next_x, next_y]: [&[f64]; 2], row_x: &mut [f64], row_y: &mut [f64]) {
    let k = next_x.len();
    let (next_y, row_x, row_y) = (&next_y[..k], &mut row_x[..k], &mut row_y[..k]);
    for j in 0..k {
        row_x[j] -= next_x[j] * c;
        row_y[j] -= next_y[j] * c;
    }
}

/// [`Spline::value_tangent_at_fraction`]'s loop over the directions, from
/// the knots' `[∂t_i, ∂t_{i+1}, ∂t_end]` and `[∂p_i x, y, ∂p_{i+1} x, y,
/// ∂M_i x, y, ∂M_{i+1} x, y]`.
#[inline(always)]
fn value_tangents(
    w: &ValueWeights,
    [dt0, dt1, dt_end]: [&[f64]; 3],
    [dp0x, dp0y, dp1x, dp1y, dm0x, dm0y, dm1x, dm1y]: [&[f64]; 8],
    (dv_x, dv_y): (&mut [f64], &mut [f64]),
) {
    let k = dv_x.len();
    let dv_y = &mut dv_y[..k];
    let (dt0, dt1, dt_end) = (&dt0[..k], &dt1[..k], &dt_end[..k]);
    let (dp0x, dp0y, dp1x, dp1y) = (&dp0x[..k], &dp0y[..k], &dp1x[..k], &dp1y[..k]);
    let (dm0x, dm0y, dm1x, dm1y) = (&dm0x[..k], &dm0y[..k], &dm1x[..k], &dm1y[..k]);
    let ValueWeights {
        a,
        b,
        ma,
        mb,
        end,
        t0,
        t1,
    } = *w;
    for j in 0..k {
        let (dt0, dt1, dte) = (dt0[j], dt1[j], dt_end[j]);
        let x = dp0x[j] * a
            + dp1x[j] * b
            + dm0x[j] * ma
            + dm1x[j] * mb
            + end.x * dte
            + t0.x * dt0
            + t1.x * dt1;
        let y = dp0y[j] * a
            + dp1y[j] * b
            + dm0y[j] * ma
            + dm1y[j] * mb
            + end.y * dte
            + t0.y * dt0
            + t1.y * dt1;
        (dv_x[j], dv_y[j]) = (x, y);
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
        let d0 = lanes(&[Vector2::new(1.0, 0.0), Vector2::zeros()]);
        fitted.fit_tangent(
            &d,
            EndTangent::Clamped(&d0.x, &d0.y),
            EndTangent::Natural,
            &mut dm,
        );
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
        let d0 = lanes(&[
            Vector2::new(0.1, 0.2),
            Vector2::new(-0.3, 0.0),
            Vector2::zeros(),
        ]);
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
        let (mut general, mut chord_lanes, mut dt_chord) =
            (Vec::new(), Lanes::default(), Vec::new());
        let mut other = sp.clone();
        sp.fit_tangent(
            &d,
            EndTangent::Clamped(&d0.x, &d0.y),
            EndTangent::Natural,
            &mut general,
        );
        let dp_lanes = lanes(&dp);
        other.fit_tangent_chord(
            k,
            &dp_lanes,
            EndTangent::Clamped(&d0.x, &d0.y),
            EndTangent::Natural,
            &mut dt_chord,
            &mut chord_lanes,
        );
        let chord = points(&chord_lanes);
        for (a, b) in dt.iter().zip(&dt_chord) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
        for (a, b) in general.iter().zip(&chord) {
            assert!((a - b).norm() < 1e-12 * (1.0 + a.norm()), "{a} vs {b}");
        }
        // The value at a fraction of the length is the general evaluation's
        // value with ∂x = f ∂t_end, regrouped: to the round-off of its seven
        // terms (coefficients up to |G| / h ≈ 5 here, so a few ε).
        let d = Tangent {
            dirs: k,
            t: Some(&dt_chord),
            p: &dp,
        };
        let mut dv = Lanes::default();
        dv.resize(k);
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
            other.value_tangent_at_fraction(
                f,
                k,
                &dt_chord,
                &dp_lanes,
                &chord_lanes,
                (&mut dv.x, &mut dv.y),
            );
            let dv = points(&dv);
            for (a, b) in dv.iter().zip(&want) {
                assert!(
                    (a - b).norm() < 1e-14 * (1.0 + b.norm()),
                    "f = {f}: {a} vs {b}"
                );
            }
            // Fewer directions than the stride: the leading ones, the same bits.
            let mut lead = Lanes::default();
            lead.resize(k - 1);
            other.value_tangent_at_fraction(
                f,
                k,
                &dt_chord,
                &dp_lanes,
                &chord_lanes,
                (&mut lead.x, &mut lead.y),
            );
            assert_eq!(points(&lead)[..], dv[..k - 1], "f = {f}");
        }
    }

    /// Point-major vectors as x and y lanes.
    fn lanes(v: &[Vector2<f64>]) -> Lanes {
        Lanes {
            x: v.iter().map(|p| p.x).collect(),
            y: v.iter().map(|p| p.y).collect(),
        }
    }

    /// Lanes back as vectors.
    fn points(l: &Lanes) -> Vec<Vector2<f64>> {
        l.x.iter()
            .zip(&l.y)
            .map(|(&x, &y)| Vector2::new(x, y))
            .collect()
    }
}
