//! Committing a step: shedding the new vortex and convecting the free wake.
//!
//! The wake vortices move with the local fluid velocity (body sources, body
//! doublets as node vortices, the wake itself; all vortices desingularised with
//! the Krasny blob of [`super::FlowParams::core_radius`]) by Heun's method, a
//! second-order predictor–corrector:
//!
//! ```text
//! x* = xⁿ + Δt uⁿ          (uⁿ stored in the flow from the last step)
//! xⁿ⁺¹ = xⁿ + ½Δt (uⁿ + uⁿ⁺¹(x*))
//! ```
//!
//! The body solution at tₙ₊₁ was computed with the wake at x*, and uⁿ⁺¹(x*) is
//! kept as the next step's uⁿ⁺¹; both differ from the exact Heun values by
//! O(Δt²) in position, which keeps the scheme second order with one wake sum a
//! step. The wake sum is direct, O(N_w²), parallel over target vortices.
//!
//! The wake's data live here too ([`WakeBuffers`], held by [`FlowSolver`]), and
//! its two sums over the vortices are one function each, the place for a faster
//! far field: [`induced_velocity`] (of a vortex set at targets) and
//! [`wake_potential`] (of the free wake at the body's control points).
//!
//! ## Reference
//! Krasny, R., "Desingularization of periodic vortex sheet roll-up",
//! J. Comput. Phys. 65 (1986); Katz & Plotkin, *Low-Speed Aerodynamics*, §13.8.

use nalgebra::Vector2;
use rayon::prelude::*;

use super::flow::SurfaceHistory;
use super::influence::{doublet_potential, source_velocity, INV_2PI};
use super::{Flow, FlowSolution, FlowSolver, HydroError, PointVortex};
use crate::check::InvalidParameter;
use crate::geometry::BodyGeometry;

/// Point vortices as parallel arrays of positions and circulations.
#[derive(Clone, Debug, Default)]
pub(crate) struct VortexSet {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub gamma: Vec<f64>,
}

impl VortexSet {
    fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.gamma.clear();
    }

    fn push(&mut self, p: &Vector2<f64>, gamma: f64) {
        self.x.push(p.x);
        self.y.push(p.y);
        self.gamma.push(gamma);
    }
}

/// Scratch buffers of the wake, reused from step to step.
#[derive(Clone, Debug, Default)]
pub(crate) struct WakeBuffers {
    /// Predicted wake positions x + Δt u.
    predicted: Vec<Vector2<f64>>,
    /// The doublet chain's strengths: the circulation of each vortex and all
    /// older ones.
    chain_mu: Vec<f64>,
    /// Where the wake sum is evaluated: the predicted wake and the newborn vortex.
    targets: Vec<Vector2<f64>>,
    /// Fluid velocity at the targets.
    target_vel: Vec<Vector2<f64>>,
    /// The vortices that induce it: wake, newborn vortex, body node vortices.
    sources: VortexSet,
    /// Corrected wake positions.
    new_pos: Vec<Vector2<f64>>,
}

impl WakeBuffers {
    /// Predicts the wake of `flow` a time `dt` ahead (the positions a solve sees).
    pub(crate) fn predict(&mut self, flow: &Flow, dt: f64) {
        flow.predict(dt, &mut self.predicted);
    }

    /// Forgets the prediction (a steady solve has no free wake).
    pub(crate) fn clear_prediction(&mut self) {
        self.predicted.clear();
    }

    /// Subtracts the potential of the free wake of `flow`, at its predicted
    /// positions behind the shed element ending at `shed`, from `rhs` at
    /// `points`. Call after [`WakeBuffers::predict`].
    pub(crate) fn subtract_potential(
        &mut self,
        flow: &Flow,
        shed: Vector2<f64>,
        points: &[Vector2<f64>],
        rhs: &mut [f64],
    ) {
        if flow.n_wake() == 0 {
            return;
        }
        self.chain_mu.clear();
        let mut acc = 0.0;
        for v in flow.vortices() {
            acc += v.gamma;
            self.chain_mu.push(acc);
        }
        wake_potential(shed, &self.predicted, &self.chain_mu, points, rhs);
    }
}

/// Subtracts from `rhs[i]` the potential at `points[i]` of the free wake: a
/// chain of constant doublet panels `shed` → `pos[m−1]` → … → `pos[0]` (newest
/// vortex last), panel j carrying `mu[j]`, the circulation of the vortices it
/// leads to and all older ones. It is the same field as the point vortices with
/// their branch cuts along the chain. Direct, O(m) per point, parallel over points.
pub(crate) fn wake_potential(
    shed: Vector2<f64>,
    pos: &[Vector2<f64>],
    mu: &[f64],
    points: &[Vector2<f64>],
    rhs: &mut [f64],
) {
    let m = pos.len();
    if m == 0 {
        return;
    }
    rhs.par_iter_mut()
        .zip(points.par_iter())
        .for_each(|(r, cp)| {
            let mut w = mu[m - 1] * doublet_potential(&shed, &pos[m - 1], cp);
            for j in (1..m).rev() {
                w += mu[j - 1] * doublet_potential(&pos[j], &pos[j - 1], cp);
            }
            *r -= w;
        });
}

/// The velocity `vortices` induce at each of `targets`, Krasny blobs with
/// δ² = `delta2`, written into `out` (resized to the targets). Direct,
/// O(N) per target, parallel over targets, each sum sequential (deterministic).
pub(crate) fn induced_velocity(
    vortices: &VortexSet,
    delta2: f64,
    targets: &[Vector2<f64>],
    out: &mut Vec<Vector2<f64>>,
) {
    out.clear();
    out.resize(targets.len(), Vector2::zeros());
    let (sx, sy, sg) = (&vortices.x, &vortices.y, &vortices.gamma);
    out.par_iter_mut()
        .zip(targets.par_iter())
        .for_each(|(u, x)| *u = vortex_sum(x, sx, sy, sg, delta2));
}

impl FlowSolver {
    /// Commits a solution: sheds the new vortex and convects the wake over `dt`.
    /// `geom` and `sol` must be the body and the solution of the last
    /// [`FlowSolver::solve`] on this `flow` with this `dt`. On error `flow` is
    /// left unchanged.
    pub fn advance(
        &mut self,
        flow: &mut Flow,
        geom: &BodyGeometry,
        sol: &FlowSolution,
        dt: f64,
    ) -> Result<(), HydroError> {
        if sol.steady {
            return Err(InvalidParameter::new(
                "sol",
                "a steady solution",
                "only an unsteady solution can be committed",
            )
            .into());
        }
        if dt != sol.dt {
            return Err(InvalidParameter::new(
                "dt",
                dt,
                format!("must equal the dt of the solution ({})", sol.dt),
            )
            .into());
        }
        if sol.n_wake != flow.n_wake() || sol.potential.len() != geom.n_panels() {
            return Err(InvalidParameter::new(
                "sol",
                format!(
                    "{} wake vortices, {} panels",
                    sol.n_wake,
                    sol.potential.len()
                ),
                format!(
                    "must come from solving this flow ({} vortices) about this body ({} panels)",
                    flow.n_wake(),
                    geom.n_panels()
                ),
            )
            .into());
        }
        let delta2 = flow.params().core_radius.powi(2);
        let w = &mut self.wake;
        w.predict(flow, dt);
        let m = w.predicted.len();

        // Targets: the predicted wake and the newborn vortex.
        w.targets.clear();
        w.targets.extend_from_slice(&w.predicted);
        w.targets.push(sol.shed_position);

        // Vortex sources: the wake, the newborn vortex and the body's doublet
        // panels as node vortices (+μ at a panel's end, −μ at its start; at the
        // trailing edge the wake doublet cancels the body's, by the Kutta condition).
        w.sources.clear();
        let mu = &sol.potential;
        let n = mu.len();
        let wake = w
            .predicted
            .iter()
            .zip(flow.vortices().iter().map(|v| v.gamma));
        let newborn = std::iter::once((&sol.shed_position, sol.shed_gamma));
        let te = std::iter::once((&geom.nodes[0], mu[n - 1] - mu[0] - sol.wake_doublet));
        let nodes = (1..n).map(|k| (&geom.nodes[k], mu[k - 1] - mu[k]));
        for (p, g) in wake.chain(newborn).chain(te).chain(nodes) {
            w.sources.push(p, g);
        }

        // The vortices' velocity, then the body's source panels' on top.
        induced_velocity(&w.sources, delta2, &w.targets, &mut w.target_vel);
        debug_assert_eq!(w.target_vel.len(), m + 1);
        let sigma = &sol.source_strength;
        w.target_vel
            .par_iter_mut()
            .zip(w.targets.par_iter())
            .for_each(|(u, x)| {
                for (s, p) in sigma.iter().zip(geom.nodes.windows(2)) {
                    *u += *s * source_velocity(&p[0], &p[1], x);
                }
            });

        // Corrector, then a check that nothing entered the body.
        w.new_pos.clear();
        for (k, v) in flow.vortices().iter().enumerate() {
            let u0 = flow.vortex_velocities()[k];
            w.new_pos
                .push(v.position + 0.5 * dt * (u0 + w.target_vel[k]));
        }
        if let Some(i) = first_inside(geom, &w.new_pos) {
            let p = w.new_pos[i];
            return Err(HydroError::VortexInsideBody {
                index: i,
                x: p.x,
                y: p.y,
            });
        }
        if w.target_vel
            .iter()
            .any(|u| !(u.x.is_finite() && u.y.is_finite()))
        {
            return Err(HydroError::NonFinite {
                what: "wake velocity",
            });
        }
        let history = flow.take_history();
        let history = refill_history(history, geom, sol);
        let shed = PointVortex {
            position: sol.shed_position,
            gamma: sol.shed_gamma,
        };
        flow.commit(&w.new_pos, &w.target_vel, shed, history);
        Ok(())
    }
}

/// The committed surface history, reusing the previous allocation when the
/// shape matches.
fn refill_history(
    old: Option<SurfaceHistory>,
    geom: &BodyGeometry,
    sol: &FlowSolution,
) -> SurfaceHistory {
    match old {
        Some(mut h) if h.unit_potentials.shape() == sol.unit_potentials.shape() => {
            h.te = geom.nodes[0];
            h.unit_potentials.copy_from(&sol.unit_potentials);
            h.circulatory.clear();
            h.circulatory.extend_from_slice(&sol.circulatory_potential);
            h.gamma_bound = sol.gamma_bound;
            h
        }
        _ => SurfaceHistory {
            te: geom.nodes[0],
            unit_potentials: sol.unit_potentials.clone(),
            circulatory: sol.circulatory_potential.clone(),
            gamma_bound: sol.gamma_bound,
        },
    }
}

/// Σ_k Γ_k ẑ × (x − x_k) / (2π(|x − x_k|² + δ²)), with four independent
/// accumulators so the loop vectorises.
#[inline]
fn vortex_sum(x: &Vector2<f64>, sx: &[f64], sy: &[f64], sg: &[f64], delta2: f64) -> Vector2<f64> {
    const L: usize = 4;
    let (mut u, mut v) = ([0.0; L], [0.0; L]);
    let n = sx.len() / L * L;
    for ((px, py), g) in sx[..n]
        .chunks_exact(L)
        .zip(sy[..n].chunks_exact(L))
        .zip(sg[..n].chunks_exact(L))
    {
        for l in 0..L {
            let dx = x.x - px[l];
            let dy = x.y - py[l];
            let f = g[l] / (dx * dx + dy * dy + delta2);
            u[l] -= dy * f;
            v[l] += dx * f;
        }
    }
    let (mut us, mut vs) = (u.iter().sum::<f64>(), v.iter().sum::<f64>());
    for k in n..sx.len() {
        let dx = x.x - sx[k];
        let dy = x.y - sy[k];
        let f = sg[k] / (dx * dx + dy * dy + delta2);
        us -= dy * f;
        vs += dx * f;
    }
    Vector2::new(us * INV_2PI, vs * INV_2PI)
}

/// Index of the first point inside the body polygon (even–odd rule), if any.
fn first_inside(geom: &BodyGeometry, points: &[Vector2<f64>]) -> Option<usize> {
    let (mut lo, mut hi) = (geom.nodes[0], geom.nodes[0]);
    for p in &geom.nodes {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    points.iter().position(|p| {
        if p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y {
            return false;
        }
        let mut inside = false;
        for w in geom.nodes.windows(2) {
            let (a, b) = (w[0], w[1]);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    })
}
