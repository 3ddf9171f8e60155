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
        for i in 1..n {
            let (a, b, c, d) = row(i);
            let denom = b - a * self.c[i - 1];
            self.c[i] = c / denom;
            self.m[i] = (d - self.m[i - 1] * a) / denom;
        }
        // Back substitution.
        for i in (0..n - 1).rev() {
            let next = self.m[i + 1];
            self.m[i] -= next * self.c[i];
        }
    }

    /// Index of the interval `[t_i, t_{i+1}]` holding `x` (clamped to the ends).
    fn interval(&self, x: f64) -> usize {
        let n = self.t.len();
        self.t[1..n - 1].partition_point(|&ti| ti <= x)
    }

    /// Value, first and second derivative at `x` (clamped to the knot range).
    /// At a knot the value is the knot's datum exactly.
    pub fn eval(&self, x: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let i = self.interval(x);
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let h = t1 - t0;
        let x = x.clamp(t0, t1);
        let a = (t1 - x) / h;
        let b = (x - t0) / h;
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
}
