//! Time integrators for `M(q) q̈ = F(t, q, q̇)`, generic over a fallible
//! acceleration closure.
//!
//! - [`Integrator::ExplicitEuler`]: the seed's scheme (Eqs. 2–5, 23–24): position
//!   and velocity both advanced with the rates at the start of the step. First
//!   order; the energy of an oscillator grows.
//! - [`Integrator::SemiImplicitEuler`]: velocity first, then position with the new
//!   velocity. First order, symplectic: the energy error stays bounded.
//! - [`Integrator::Heun`]: the explicit trapezoidal rule; second order, two stages.
//! - [`Integrator::Rk4`]: classical Runge–Kutta; fourth order, four stages.
//! - [`Integrator::LinearlyImplicitMidpoint`]: the implicit midpoint
//!   rule for the linear passive forces `−K q − D q̇` of the tail, the rest explicit
//!   with a predictor–corrector; second order, two stages. The tail is stiff: its ten
//!   links taper to a trailing-edge joint whose inertia (its added mass included) is
//!   ten thousand times the root's smaller, so with the default springs its highest
//!   mode in water lies near 600 Hz and its overdamped modes decay at rates of
//!   10⁵–10⁶ s⁻¹; every explicit scheme above is unstable at the seed's Δt = 0.0025 s
//!   (RK4 needs |λΔt| < 2.8). The implicit midpoint rule is A-stable and, for the
//!   linear undamped part, conserves energy. Explicit schemes remain right for
//!   systems without stiff springs (the pendulum, a vacuum test).
//! - [`Integrator::LinearlyImplicitEuler`]: backward Euler for the tail's springs
//!   and dampers, the rest explicit at the start of the step; first order, one
//!   stage at `t`, L-stable on the linear part (the stiff modes are damped out, not
//!   merely kept bounded). In the coupled loop its one stage reuses the flow solved
//!   about the current state, so a step costs one skin build and one flow solve
//!   instead of three (docs/performance.md, "One flow solve a step").
//! - [`Integrator::LinearlyImplicitMidpointStart`]: the implicit midpoint rule for
//!   the springs and dampers with every other force at the start of the step; one
//!   stage at `t`, first order (second order on the linear part only), A-stable but
//!   not L-stable. Kept as the alternative the study of docs/performance.md
//!   compares.
//! - [`Integrator::PredictedMidpoint`]: the linearly implicit midpoint step's
//!   stage 2 alone, placed with the last step's acceleration (the `prediction` of
//!   [`Integrator::step_predicted`]) instead of stage 1's; second order, one stage at
//!   `t + Δt/2`, so a coupled step costs two skin builds and two flow solves instead
//!   of three (docs/performance.md, "Two flow solves a step"). Without a prediction
//!   (a run's first step, or [`Integrator::step`]) it takes both stages.
//! - [`Integrator::ExtrapolatedMidpoint`]: on an ODE given by its acceleration
//!   closure, the predicted midpoint step exactly. The coupled loop
//!   ([`crate::coupling`]) gives its one stage the fluid's loads and added mass
//!   extrapolated from the last two committed flow solves instead of a flow
//!   solved about the stage's body, so a coupled step costs one skin build and
//!   one flow solve (docs/performance.md, "One flow solve a step, second
//!   order"). It is the default: as accurate as the implicit midpoint at the
//!   seed's Δt (docs/performance.md, "The extrapolated midpoint as the
//!   default") at about half its cost.
//!
//! ## The linearly implicit midpoint step
//! With `W = (Δt/2) D + (Δt²/4) K`, each stage solves `(M + W) a = F(q̃, ṽ) + W a_ref`:
//! stage 1 at `q̃ = q + (Δt/2) q̇`, `ṽ = q̇`, `a_ref = 0`; stage 2 at
//! `q̃ = q + (Δt/2) q̇ + (Δt²/4) a₁`, `ṽ = q̇ + (Δt/2) a₁`, `a_ref = a₁`. Then
//! `q̇ₙ₊₁ = q̇ + Δt a₂`, `qₙ₊₁ = q + Δt q̇ + (Δt²/2) a₂`. For a linear system both stages
//! give exactly the implicit midpoint rule; for the nonlinear part stage 2 is the
//! midpoint rule with a first-order predictor, hence second order overall. The
//! closure receives `W`'s weights in [`Stage::implicit`] and is responsible for adding
//! `W` to the mass matrix (e.g. as part of `extra_mass` in
//! [`hybrid_dynamics`](super::hybrid_dynamics)) and `W a_ref` to the applied force;
//! [`Implicit::apply`] does both for diagonal `K`, `D`. The predicted midpoint
//! takes the last step's `a₂` for `a₁`: O(Δt) off, which moves stage 2's velocity
//! by O(Δt²) and its position by O(Δt³), so the step stays second order; on the
//! linear part stage 2 is the implicit midpoint rule whatever `a₁` is.
//!
//! ## The one-stage linearly implicit steps
//! Both solve one stage at the start, `(q, q̇)` at `t`, with the springs taken at a
//! shifted position: `(M + W) a = F(q, q̇) − c K q̇` ([`Implicit::spring_shift`]
//! is `c q̇`), `W = c D + c² K`. For the linear part `M a = −K q − D q̇` this is
//! `M a = −K (q + c q̇ + c² a) − D (q̇ + c a)`:
//! - linearly implicit Euler, `c = Δt`: `q̇ₙ₊₁ = q̇ + Δt a`, `qₙ₊₁ = q + Δt q̇ₙ₊₁`,
//!   so the springs act at `qₙ₊₁` and the dampers at `q̇ₙ₊₁`: backward Euler, whose
//!   amplification factor on an oscillator, `1/(1 + iωΔt)` undamped, goes to 0 as
//!   `ωΔt → ∞`. Without springs it is the semi-implicit (symplectic) Euler step.
//!   (Dropping the `−Δt K q̇` term would leave the springs at `q + Δt² a`: a
//!   scheme whose undamped amplification matrix has determinant 1 at every `Δt`,
//!   bounded but not damping the stiff modes.)
//! - the start-evaluated midpoint, `c = Δt/2`: `q̇ₙ₊₁ = q̇ + Δt a`,
//!   `qₙ₊₁ = q + Δt q̇ + (Δt²/2) a`, so the springs act at `(qₙ + qₙ₊₁)/2` and the
//!   dampers at `(q̇ₙ + q̇ₙ₊₁)/2`: the implicit midpoint rule on the linear part.
//!   Without springs it is explicit Euler on the velocity.
//!
//! Each scheme's convergence order is measured in `tests/dynamics_integrators.rs`.
//!
//! ## Reference
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! Springer 1993, §II.1; E. Hairer, G. Wanner, *Solving ODEs II*, §IV.7 (linearly
//! implicit methods); E. Hairer, C. Lubich, G. Wanner, *Geometric Numerical
//! Integration*, §I.1 (symplectic Euler, implicit midpoint).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::buffer::sized;

/// A one-step scheme for second-order systems.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// The seed's explicit Euler: position and velocity advanced with the rates at the start of the step (first order).
    ExplicitEuler,
    /// Symplectic Euler: rates first, then positions with the new rates (first order).
    SemiImplicitEuler,
    /// Heun's method, the explicit trapezoidal rule (second order).
    Heun,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// The linearly implicit midpoint rule, tail springs and dampers implicit (second order).
    LinearlyImplicitMidpoint,
    /// The linearly implicit Euler: backward Euler on the tail springs and dampers,
    /// one stage at the start of the step (first order, L-stable on the linear part).
    LinearlyImplicitEuler,
    /// The implicit midpoint rule on the tail springs and dampers, every other force
    /// at the start of the step (one stage, first order).
    LinearlyImplicitMidpointStart,
    /// The linearly implicit midpoint rule with one stage: the implicit midpoint's
    /// second stage, placed with the last step's acceleration instead of a first
    /// stage (second order; without a prediction, the implicit midpoint's two stages).
    PredictedMidpoint,
    /// The predicted midpoint step, its stage's fluid loads extrapolated in
    /// time from the committed flow solves in the coupled loop (second order,
    /// one flow solve a step; the default).
    #[default]
    ExtrapolatedMidpoint,
}

/// Weights of the implicit linear part at one stage: the closure must solve
/// `(M + W) q̈ = F + W a_ref − K s` with `W = damping_weight · D + stiffness_weight · K`
/// and `s` the [`spring_shift`](Self::spring_shift) (zero if `None`).
#[derive(Clone, Copy, Debug)]
pub struct Implicit<'a> {
    /// Weight of the damping matrix D in `W`.
    pub damping_weight: f64,
    /// Weight of the stiffness matrix K in `W`.
    pub stiffness_weight: f64,
    /// The reference acceleration the implicit correction is taken about.
    pub a_ref: &'a DVector<f64>,
    /// The springs act at the stage's `q` plus this (`None`: at `q`); the
    /// one-stage schemes use `c q̇` (module docs).
    pub spring_shift: Option<&'a DVector<f64>>,
}

impl Implicit<'_> {
    /// For diagonal `K`, `D` (full coordinate length): adds `W` to `mass` and
    /// `W a_ref − K s` to `force`.
    pub fn apply(
        &self,
        stiffness: &DVector<f64>,
        damping: &DVector<f64>,
        mass: &mut DMatrix<f64>,
        force: &mut DVector<f64>,
    ) {
        for i in 0..stiffness.len() {
            let w = self.damping_weight * damping[i] + self.stiffness_weight * stiffness[i];
            mass[(i, i)] += w;
            force[i] += w * self.a_ref[i];
            if let Some(shift) = self.spring_shift {
                force[i] -= stiffness[i] * shift[i];
            }
        }
    }
}

/// One evaluation of the acceleration.
#[derive(Clone, Copy, Debug)]
pub struct Stage<'a> {
    /// Time of the stage, s.
    pub t: f64,
    /// Generalised coordinates at the stage.
    pub q: &'a DVector<f64>,
    /// Generalised velocities at the stage.
    pub qd: &'a DVector<f64>,
    /// `None` for explicit schemes.
    pub implicit: Option<Implicit<'a>>,
}

impl Integrator {
    /// Every scheme.
    pub const ALL: [Integrator; 9] = [
        Integrator::ExplicitEuler,
        Integrator::SemiImplicitEuler,
        Integrator::Heun,
        Integrator::Rk4,
        Integrator::LinearlyImplicitMidpoint,
        Integrator::LinearlyImplicitEuler,
        Integrator::LinearlyImplicitMidpointStart,
        Integrator::PredictedMidpoint,
        Integrator::ExtrapolatedMidpoint,
    ];

    /// Global order of accuracy.
    pub fn order(self) -> u32 {
        match self {
            Integrator::ExplicitEuler
            | Integrator::SemiImplicitEuler
            | Integrator::LinearlyImplicitEuler
            | Integrator::LinearlyImplicitMidpointStart => 1,
            Integrator::Heun
            | Integrator::LinearlyImplicitMidpoint
            | Integrator::PredictedMidpoint
            | Integrator::ExtrapolatedMidpoint => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// Acceleration evaluations per step.
    pub fn stages(self) -> usize {
        match self {
            Integrator::ExplicitEuler
            | Integrator::SemiImplicitEuler
            | Integrator::LinearlyImplicitEuler
            | Integrator::LinearlyImplicitMidpointStart
            | Integrator::PredictedMidpoint
            | Integrator::ExtrapolatedMidpoint => 1,
            Integrator::Heun | Integrator::LinearlyImplicitMidpoint => 2,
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
            Integrator::LinearlyImplicitMidpoint => "implicit-midpoint",
            Integrator::LinearlyImplicitEuler => "linearly-implicit-euler",
            Integrator::LinearlyImplicitMidpointStart => "implicit-midpoint-start",
            Integrator::PredictedMidpoint => "predicted-midpoint",
            Integrator::ExtrapolatedMidpoint => "extrapolated-midpoint",
        }
    }

    /// Advances `(q, q̇)` from `t` to `t + dt`; `accel(stage)` returns `q̈`.
    pub fn step<E, F>(
        self,
        t: f64,
        dt: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        accel: F,
    ) -> Result<(DVector<f64>, DVector<f64>), E>
    where
        F: FnMut(&Stage) -> Result<DVector<f64>, E>,
    {
        self.step_predicted(t, dt, q, qd, None, accel)
    }

    /// [`Integrator::step`] with `prediction`, the acceleration of the last step
    /// (its last stage's), which [`Integrator::PredictedMidpoint`] places its
    /// one stage with; the other schemes ignore it.
    pub fn step_predicted<E, F>(
        self,
        t: f64,
        dt: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        prediction: Option<&DVector<f64>>,
        mut accel: F,
    ) -> Result<(DVector<f64>, DVector<f64>), E>
    where
        F: FnMut(&Stage) -> Result<DVector<f64>, E>,
    {
        let mut explicit = |t: f64, q: &DVector<f64>, qd: &DVector<f64>| {
            accel(&Stage {
                t,
                q,
                qd,
                implicit: None,
            })
        };
        match self {
            Integrator::ExplicitEuler => {
                let a = explicit(t, q, qd)?;
                Ok((q + qd * dt, qd + a * dt))
            }
            Integrator::SemiImplicitEuler => {
                let a = explicit(t, q, qd)?;
                let v = qd + a * dt;
                Ok((q + &v * dt, v))
            }
            Integrator::Heun => {
                let a1 = explicit(t, q, qd)?;
                let q2 = q + qd * dt;
                let v2 = qd + &a1 * dt;
                let a2 = explicit(t + dt, &q2, &v2)?;
                Ok((q + (qd + &v2) * (0.5 * dt), qd + (a1 + a2) * (0.5 * dt)))
            }
            Integrator::Rk4 => {
                let h = 0.5 * dt;
                let a1 = explicit(t, q, qd)?;
                let (q2, v2) = (q + qd * h, qd + &a1 * h);
                let a2 = explicit(t + h, &q2, &v2)?;
                let (q3, v3) = (q + &v2 * h, qd + &a2 * h);
                let a3 = explicit(t + h, &q3, &v3)?;
                let (q4, v4) = (q + &v3 * dt, qd + &a3 * dt);
                let a4 = explicit(t + dt, &q4, &v4)?;
                let s = dt / 6.0;
                let qn = q + (qd + &v2 * 2.0 + &v3 * 2.0 + &v4) * s;
                let vn = qd + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * s;
                Ok((qn, vn))
            }
            Integrator::LinearlyImplicitMidpoint
            | Integrator::PredictedMidpoint
            | Integrator::ExtrapolatedMidpoint => {
                // The one implementation of the midpoint schemes, on fresh buffers.
                let mut b = StepBuffers::default();
                b.size(q.len());
                self.midpoint_into(t, dt, q, qd, prediction, &mut b, |stage, out| {
                    out.copy_from(&accel(stage)?);
                    Ok(())
                })?;
                Ok((b.q, b.qd))
            }
            Integrator::LinearlyImplicitEuler => {
                let a = one_stage(t, dt, q, qd, &mut accel)?;
                let v = qd + a * dt;
                Ok((q + &v * dt, v))
            }
            Integrator::LinearlyImplicitMidpointStart => {
                let a = one_stage(t, 0.5 * dt, q, qd, &mut accel)?;
                Ok((q + qd * dt + &a * (0.5 * dt * dt), qd + a * dt))
            }
        }
    }
}

/// The vectors of [`Integrator::step_predicted_into`], kept by a time loop so
/// that a step of the midpoint schemes allocates nothing: the stage points,
/// the stage accelerations and the step's result.
#[derive(Clone, Debug, Default)]
pub struct StepBuffers {
    /// The result of the last step: `q` and `q̇` at `t + dt`.
    pub q: DVector<f64>,
    /// See [`StepBuffers::q`].
    pub qd: DVector<f64>,
    zero: DVector<f64>,
    q1: DVector<f64>,
    a1: DVector<f64>,
    q2: DVector<f64>,
    v2: DVector<f64>,
    a2: DVector<f64>,
}

impl StepBuffers {
    /// Every vector n long (reallocated only when its length differs).
    fn size(&mut self, n: usize) {
        for v in [
            &mut self.q,
            &mut self.qd,
            &mut self.zero,
            &mut self.q1,
            &mut self.a1,
            &mut self.q2,
            &mut self.v2,
            &mut self.a2,
        ] {
            sized(v, n);
        }
    }
}

impl Integrator {
    /// [`Integrator::step_predicted`] into `buffers` (the result in
    /// `buffers.q`, `buffers.qd`), with `accel(stage, qdd)` writing `q̈` into
    /// `qdd` (n long) instead of returning it. For the two midpoint schemes
    /// (the implicit and the predicted midpoint) the stage points and
    /// accelerations live in `buffers`, so a step allocates nothing; the
    /// other schemes go through `step_predicted`. The bits are those of
    /// `step_predicted`: every entry gets the same operations in the same
    /// order.
    #[allow(clippy::too_many_arguments)]
    pub fn step_predicted_into<E, F>(
        self,
        t: f64,
        dt: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        prediction: Option<&DVector<f64>>,
        buffers: &mut StepBuffers,
        mut accel: F,
    ) -> Result<(), E>
    where
        F: FnMut(&Stage, &mut DVector<f64>) -> Result<(), E>,
    {
        let n = q.len();
        buffers.size(n);
        match self {
            Integrator::LinearlyImplicitMidpoint
            | Integrator::PredictedMidpoint
            | Integrator::ExtrapolatedMidpoint => {
                self.midpoint_into(t, dt, q, qd, prediction, buffers, accel)
            }
            _ => {
                let (qn, vn) = self.step_predicted(t, dt, q, qd, prediction, |stage| {
                    let mut a = DVector::zeros(n);
                    accel(stage, &mut a)?;
                    Ok(a)
                })?;
                buffers.q = qn;
                buffers.qd = vn;
                Ok(())
            }
        }
    }

    /// The linearly implicit and the predicted midpoint step into `b`
    /// (sized), the one implementation of both for
    /// [`Integrator::step_predicted`] and [`Integrator::step_predicted_into`].
    #[allow(clippy::too_many_arguments)]
    fn midpoint_into<E, F>(
        self,
        t: f64,
        dt: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        prediction: Option<&DVector<f64>>,
        b: &mut StepBuffers,
        mut accel: F,
    ) -> Result<(), E>
    where
        F: FnMut(&Stage, &mut DVector<f64>) -> Result<(), E>,
    {
        let h = 0.5 * dt;
        let weights = |a_ref| Implicit {
            damping_weight: h,
            stiffness_weight: h * h,
            a_ref,
            spring_shift: None,
        };
        b.zero.fill(0.0);
        // q1 = q + q̇ h
        for ((o, x), v) in b.q1.iter_mut().zip(q.iter()).zip(qd.iter()) {
            *o = x + v * h;
        }
        match (self, prediction) {
            (Integrator::PredictedMidpoint | Integrator::ExtrapolatedMidpoint, Some(a)) => {
                b.a1.copy_from(a)
            }
            _ => accel(
                &Stage {
                    t: t + h,
                    q: &b.q1,
                    qd,
                    implicit: Some(weights(&b.zero)),
                },
                &mut b.a1,
            )?,
        }
        // q2 = q1 + a1 h², v2 = q̇ + a1 h
        let stage_1 = b.q1.iter().zip(qd.iter()).zip(b.a1.iter());
        for ((o, w), ((x, v), a)) in b.q2.iter_mut().zip(b.v2.iter_mut()).zip(stage_1) {
            *o = x + a * (h * h);
            *w = v + a * h;
        }
        accel(
            &Stage {
                t: t + h,
                q: &b.q2,
                qd: &b.v2,
                implicit: Some(weights(&b.a1)),
            },
            &mut b.a2,
        )?;
        // q + q̇ Δt + a2 Δt²/2, q̇ + a2 Δt
        let c = 0.5 * dt * dt;
        let start = q.iter().zip(qd.iter()).zip(b.a2.iter());
        for ((o, w), ((x, v), a)) in b.q.iter_mut().zip(b.qd.iter_mut()).zip(start) {
            *o = x + v * dt + a * c;
            *w = v + a * dt;
        }
        Ok(())
    }
}

/// The one stage of the one-stage linearly implicit schemes: `(M + c D + c² K) a
/// = F(q, q̇) − c K q̇` at the start of the step (module docs).
fn one_stage<E, F>(
    t: f64,
    c: f64,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    accel: &mut F,
) -> Result<DVector<f64>, E>
where
    F: FnMut(&Stage) -> Result<DVector<f64>, E>,
{
    let zero = DVector::zeros(q.len());
    let shift = qd * c;
    accel(&Stage {
        t,
        q,
        qd,
        implicit: Some(Implicit {
            damping_weight: c,
            stiffness_weight: c * c,
            a_ref: &zero,
            spring_shift: Some(&shift),
        }),
    })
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
