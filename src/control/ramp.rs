//! The fifth-order ramp of the seed's Eq. 1 and quintic time profiles.
//!
//! `P(u) = (10 − 15u + 6u²) u³` rises from 0 to 1 on `u ∈ [0, 1]` with zero
//! first and second derivatives at both ends, so angles blended by it have no
//! kinks in space (Eq. 1) and, used in time, no jumps in angular velocity or
//! acceleration (the actuator torques stay continuous).
//!
//! ## Reference
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Eq. 1.

use serde::{Deserialize, Serialize};

/// `(P, dP/du, d²P/du²)` at `u`, clamped to `[0, 1]` (constant outside).
pub fn fifth_order_ramp(u: f64) -> (f64, f64, f64) {
    if u <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if u >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let u2 = u * u;
    (
        u2 * u * (10.0 - 15.0 * u + 6.0 * u2),
        30.0 * u2 * (1.0 - u) * (1.0 - u),
        60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
    )
}

/// A quintic in time from `(p0, v0, a0)` at `t0` to `(p1, 0, 0)` at `t0 + duration`.
/// From rest (`v0 = a0 = 0`) it is exactly `p0 + (p1 − p0) P((t − t0)/T)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuinticSegment {
    /// Start time, s.
    pub t0: f64,
    /// Duration T, s.
    pub duration: f64,
    /// The angle held after the end.
    pub end: f64,
    /// Polynomial coefficients in `τ = t − t0`, constant term first.
    coeffs: [f64; 6],
}

impl QuinticSegment {
    /// `duration` must be > 0 (checked by the caller).
    pub fn new(t0: f64, duration: f64, start: (f64, f64, f64), end: f64) -> Self {
        let (p0, v0, a0) = start;
        let t = duration;
        let d = end - p0 - v0 * t - 0.5 * a0 * t * t;
        // Solve for c3, c4, c5 with p(T) = end, p'(T) = 0, p''(T) = 0.
        let e1 = d / t.powi(3);
        let e2 = (-v0 - a0 * t) / t.powi(2);
        let e3 = -a0 / t;
        let c3 = 10.0 * e1 - 4.0 * e2 + 0.5 * e3;
        let c4 = (-15.0 * e1 + 7.0 * e2 - e3) / t;
        let c5 = (6.0 * e1 - 3.0 * e2 + 0.5 * e3) / (t * t);
        Self {
            t0,
            duration,
            end,
            coeffs: [p0, v0, 0.5 * a0, c3, c4, c5],
        }
    }

    /// The time the ramp ends, s.
    pub fn end_time(&self) -> f64 {
        self.t0 + self.duration
    }

    /// `(p, ṗ, p̈)` at `t`, held constant after the end.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t >= self.end_time() {
            return (self.end, 0.0, 0.0);
        }
        let tau = (t - self.t0).max(0.0);
        let c = &self.coeffs;
        let p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let v =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        (p, v, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_derivatives_match_finite_differences() {
        let h = 1e-6;
        for i in 1..20 {
            let u = i as f64 / 20.0;
            let (_, d1, d2) = fifth_order_ramp(u);
            let fd1 = (fifth_order_ramp(u + h).0 - fifth_order_ramp(u - h).0) / (2.0 * h);
            let fd2 = (fifth_order_ramp(u + h).1 - fifth_order_ramp(u - h).1) / (2.0 * h);
            // Central differences: error O(h²) ≈ 1e-11 times the fifth derivative.
            assert!(
                (d1 - fd1).abs() < 1e-8 && (d2 - fd2).abs() < 1e-7,
                "u = {u}"
            );
        }
        assert_eq!(fifth_order_ramp(0.5).0, 0.5);
    }

    #[test]
    fn quintic_from_rest_is_the_ramp_and_meets_its_end_conditions() {
        let s = QuinticSegment::new(0.25, 0.5, (0.1, 0.0, 0.0), 0.7);
        for i in 0..=10 {
            let t = 0.25 + 0.05 * i as f64;
            let (p, v, a) = s.eval(t);
            let (r, r1, r2) = fifth_order_ramp((t - 0.25) / 0.5);
            assert!((p - (0.1 + 0.6 * r)).abs() < 1e-14);
            assert!((v - 0.6 * r1 / 0.5).abs() < 1e-12);
            assert!((a - 0.6 * r2 / 0.25).abs() < 1e-11);
        }
        // From a moving start.
        let s = QuinticSegment::new(1.0, 0.4, (0.3, -2.0, 5.0), -0.2);
        let (p, v, a) = s.eval(1.0);
        assert!((p - 0.3).abs() < 1e-14 && (v + 2.0).abs() < 1e-12 && (a - 5.0).abs() < 1e-11);
        let (p, v, a) = s.eval(1.4 - 1e-12);
        assert!(
            (p + 0.2).abs() < 1e-9 && v.abs() < 1e-8 && a.abs() < 1e-6,
            "{p} {v} {a}"
        );
    }
}
