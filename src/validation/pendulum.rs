//! The double compound pendulum in closed form: the analytic test problem for
//! the multibody code (the seed's Figs. 6 and 8 validation case).
//!
//! Two uniform bars (m1, L1), (m2, L2); bar 1 pinned at the origin; θ1 from the
//! downward vertical, q2 = θ2 − θ1 the relative angle; h = m2 L1 L2 / 2:
//!
//! ```text
//! M11 = m1 L1²/3 + m2 L1² + m2 L2²/3 + 2h cos q2
//! M12 = m2 L2²/3 + h cos q2            M22 = m2 L2²/3
//! c   = ( −h sin q2 (2 q̇1 q̇2 + q̇2²),  h sin q2 q̇1² )
//! g   = ( (m1/2 + m2) g L1 sin q1 + m2 g (L2/2) sin(q1 + q2),  m2 g (L2/2) sin(q1 + q2) )
//! τ   = M q̈ + c + g
//! E   = ½ q̇ᵀ M q̇ − (m1/2 + m2) g L1 cos θ1 − m2 g (L2/2) cos θ2
//! ```
//!
//! ## Reference
//! J. H. Ginsberg, *Advanced Engineering Dynamics*, Harper & Row 1988,
//! pp. 305–307 (the seed's ref. 22); the formulas and the values the tests use
//! are in `docs/references.md`.

use nalgebra::{Matrix2, Vector2};

use crate::dynamics::{PlanarModel, RigidBody};

/// Parameters of the double compound pendulum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoublePendulum {
    /// Mass of bar 1, kg.
    pub m1: f64,
    /// Mass of bar 2, kg.
    pub m2: f64,
    /// Length of bar 1, m.
    pub l1: f64,
    /// Length of bar 2, m.
    pub l2: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

impl Default for DoublePendulum {
    /// The validation case: m = L = 1, g = 9.81.
    fn default() -> Self {
        Self {
            m1: 1.0,
            m2: 1.0,
            l1: 1.0,
            l2: 1.0,
            g: 9.81,
        }
    }
}

impl DoublePendulum {
    /// The same pendulum as a fixed-base [`PlanarModel`]: root frame pointing down
    /// (so joint 1's angle is θ1 from the downward vertical), gravity −g ŷ.
    pub fn model(&self) -> PlanarModel {
        let bar = |m: f64, l: f64| RigidBody {
            mass: m,
            com: nalgebra::Vector2::new(l / 2.0, 0.0),
            inertia: m * l * l / 12.0,
        };
        PlanarModel::fixed_chain(
            -std::f64::consts::FRAC_PI_2,
            &[0.0, self.l1],
            &[bar(self.m1, self.l1), bar(self.m2, self.l2)],
            nalgebra::Vector2::new(0.0, -self.g),
        )
        .expect("a pendulum with positive masses and lengths is valid")
    }

    fn h(&self) -> f64 {
        self.m2 * self.l1 * self.l2 / 2.0
    }

    /// The mass matrix `M(q)` (module docs).
    pub fn mass_matrix(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let (m1, m2, l1, l2) = (self.m1, self.m2, self.l1, self.l2);
        let hc = self.h() * q.y.cos();
        let m22 = m2 * l2 * l2 / 3.0;
        Matrix2::new(
            m1 * l1 * l1 / 3.0 + m2 * l1 * l1 + m22 + 2.0 * hc,
            m22 + hc,
            m22 + hc,
            m22,
        )
    }

    /// The Coriolis and centrifugal torques `c(q, q̇)`.
    pub fn coriolis(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> Vector2<f64> {
        let hs = self.h() * q.y.sin();
        Vector2::new(-hs * (2.0 * qd.x * qd.y + qd.y * qd.y), hs * qd.x * qd.x)
    }

    /// The gravity torques `g(q)`.
    pub fn gravity(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let (m1, m2, l1, l2, g) = (self.m1, self.m2, self.l1, self.l2, self.g);
        let s12 = (q.x + q.y).sin();
        Vector2::new(
            (m1 / 2.0 + m2) * g * l1 * q.x.sin() + m2 * g * (l2 / 2.0) * s12,
            m2 * g * (l2 / 2.0) * s12,
        )
    }

    /// `τ = M q̈ + c + g`.
    pub fn torque(&self, q: &Vector2<f64>, qd: &Vector2<f64>, qdd: &Vector2<f64>) -> Vector2<f64> {
        self.mass_matrix(q) * qdd + self.coriolis(q, qd) + self.gravity(q)
    }

    /// `q̈ = M⁻¹ (τ − c − g)`.
    pub fn acceleration(
        &self,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        tau: &Vector2<f64>,
    ) -> Vector2<f64> {
        let m = self.mass_matrix(q);
        m.lu()
            .solve(&(tau - self.coriolis(q, qd) - self.gravity(q)))
            .expect("M is SPD")
    }

    /// Total energy; θ2 = q1 + q2.
    pub fn energy(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> f64 {
        let (m1, m2, l1, l2, g) = (self.m1, self.m2, self.l1, self.l2, self.g);
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
            - (m1 / 2.0 + m2) * g * l1 * q.x.cos()
            - m2 * g * (l2 / 2.0) * (q.x + q.y).cos()
    }
}

/// The prescribed validation motion q1 = 0.5 sin 2t, q2 = 0.8 sin(2t + 0.3):
/// `(q, q̇, q̈)` at time `t`.
pub fn prescribed_motion(t: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
    let (a1, a2, w, phi) = (0.5, 0.8, 2.0, 0.3);
    let (s1, c1) = (w * t).sin_cos();
    let (s2, c2) = (w * t + phi).sin_cos();
    (
        Vector2::new(a1 * s1, a2 * s2),
        Vector2::new(a1 * w * c1, a2 * w * c2),
        Vector2::new(-a1 * w * w * s1, -a2 * w * w * s2),
    )
}
