//! Time integrators for `q̈ = a(t, q, q̇)`, generic over a fallible acceleration closure.
//!
//! - [`Integrator::ExplicitEuler`]: the seed's scheme (Eqs. 2–5, 23–24): position
//!   and velocity both advanced with the rates at the start of the step. First order;
//!   its energy grows for an oscillator.
//! - [`Integrator::SemiImplicitEuler`]: velocity first, then position with the new
//!   velocity. First order but symplectic: the energy error stays bounded.
//! - [`Integrator::Heun`]: the explicit trapezoidal rule, second order, two
//!   acceleration evaluations per step.
//! - [`Integrator::Rk4`]: classical fourth-order Runge–Kutta, four evaluations. The
//!   default: with the actuated joints prescribed by smooth ramps and the tail stiff,
//!   RK4 keeps the integration error far below the modelling error at the seed's
//!   Δt = 0.0025 s; its stability interval (|λΔt| < 2.8 on the imaginary axis) covers
//!   the stiffest tail mode at that step. A coupled loop that must solve the flow at
//!   every stage may prefer [`Integrator::Heun`] (half the flow solves).
//!
//! Each scheme's convergence order is measured in `tests/dynamics_integrators.rs`.
//!
//! ## Reference
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! Springer 1993, §II.1; Hairer, Lubich, Wanner, *Geometric Numerical Integration*,
//! §I.1.2 (symplectic Euler).

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// A one-step scheme for second-order systems.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    ExplicitEuler,
    SemiImplicitEuler,
    Heun,
    #[default]
    Rk4,
}

impl Integrator {
    /// Every scheme, first-order ones first.
    pub const ALL: [Integrator; 4] = [
        Integrator::ExplicitEuler,
        Integrator::SemiImplicitEuler,
        Integrator::Heun,
        Integrator::Rk4,
    ];

    /// Global order of accuracy.
    pub fn order(self) -> u32 {
        match self {
            Integrator::ExplicitEuler | Integrator::SemiImplicitEuler => 1,
            Integrator::Heun => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// Acceleration evaluations per step.
    pub fn stages(self) -> usize {
        match self {
            Integrator::ExplicitEuler | Integrator::SemiImplicitEuler => 1,
            Integrator::Heun => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// Name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SemiImplicitEuler => "semi-implicit-euler",
            Integrator::Heun => "heun",
            Integrator::Rk4 => "rk4",
        }
    }

    /// Advances `(q, q̇)` from `t` to `t + dt`. `accel(t, q, q̇)` returns `q̈`.
    pub fn step<E, F>(
        self,
        t: f64,
        dt: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        mut accel: F,
    ) -> Result<(DVector<f64>, DVector<f64>), E>
    where
        F: FnMut(f64, &DVector<f64>, &DVector<f64>) -> Result<DVector<f64>, E>,
    {
        match self {
            Integrator::ExplicitEuler => {
                let a = accel(t, q, qd)?;
                Ok((q + qd * dt, qd + a * dt))
            }
            Integrator::SemiImplicitEuler => {
                let a = accel(t, q, qd)?;
                let v = qd + a * dt;
                Ok((q + &v * dt, v))
            }
            Integrator::Heun => {
                let a1 = accel(t, q, qd)?;
                let q2 = q + qd * dt;
                let v2 = qd + &a1 * dt;
                let a2 = accel(t + dt, &q2, &v2)?;
                Ok((q + (qd + &v2) * (0.5 * dt), qd + (a1 + a2) * (0.5 * dt)))
            }
            Integrator::Rk4 => {
                let h = 0.5 * dt;
                let a1 = accel(t, q, qd)?;
                let (q2, v2) = (q + qd * h, qd + &a1 * h);
                let a2 = accel(t + h, &q2, &v2)?;
                let (q3, v3) = (q + &v2 * h, qd + &a2 * h);
                let a3 = accel(t + h, &q3, &v3)?;
                let (q4, v4) = (q + &v3 * dt, qd + &a3 * dt);
                let a4 = accel(t + dt, &q4, &v4)?;
                let s = dt / 6.0;
                let qn = q + (qd + &v2 * 2.0 + &v3 * 2.0 + &v4) * s;
                let vn = qd + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * s;
                Ok((qn, vn))
            }
        }
    }
}

impl std::str::FromStr for Integrator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Integrator::ALL.iter().map(|i| i.name()).collect();
                format!(
                    "unknown integrator `{s}`, expected one of {}",
                    names.join(", ")
                )
            })
    }
}
