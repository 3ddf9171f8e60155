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
//! step. The wake sum is the treecode of [`super::treecode`] (the body's source
//! panels by one multipole beyond twice the body's radius) or, with
//! [`WakeSummation::Direct`], direct, O(N_w²); both parallel over target vortices.
//! After the commit the far wake may be amalgamated ([`super::Amalgamation`]).
//!
//! ## Reference
//! Krasny, R., "Desingularization of periodic vortex sheet roll-up",
//! J. Comput. Phys. 65 (1986); Katz & Plotkin, *Low-Speed Aerodynamics*, §13.8.

use nalgebra::Vector2;
use rayon::prelude::*;

use super::flow::SurfaceHistory;
use super::influence::{source_velocity, INV_2PI};
use super::treecode::blob_sum;
use super::{Flow, FlowSolution, FlowSolver, HydroError, PointVortex, WakeSummation};
use crate::geometry::BodyGeometry;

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
            return Err(HydroError::invalid(
                "sol",
                "a steady solution",
                "only an unsteady solution can be committed",
            ));
        }
        if dt != sol.dt {
            return Err(HydroError::invalid(
                "dt",
                dt,
                format!("must equal the dt of the solution ({})", sol.dt),
            ));
        }
        if sol.n_wake != flow.n_wake() || sol.potential.len() != geom.n_panels() {
            return Err(HydroError::invalid(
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
            ));
        }
        let delta2 = flow.params().core_radius.powi(2);
        flow.predict(dt, &mut self.wake_pos);
        let m = self.wake_pos.len();

        // Targets: the predicted wake and the newborn vortex.
        self.targets.clear();
        self.targets.extend_from_slice(&self.wake_pos);
        self.targets.push(sol.shed_position);

        // Vortex sources: the wake, the newborn vortex and the body's doublet
        // panels as node vortices (+μ at a panel's end, −μ at its start; at the
        // trailing edge the wake doublet cancels the body's, by the Kutta condition).
        let (sx, sy, sg) = (&mut self.src_x, &mut self.src_y, &mut self.src_g);
        sx.clear();
        sy.clear();
        sg.clear();
        let mu = &sol.potential;
        let n = mu.len();
        let wake = self
            .wake_pos
            .iter()
            .zip(flow.vortices().iter().map(|v| v.gamma));
        let newborn = std::iter::once((&sol.shed_position, sol.shed_gamma));
        let te = std::iter::once((&geom.nodes[0], mu[n - 1] - mu[0] - sol.wake_doublet));
        let nodes = (1..n).map(|k| (&geom.nodes[k], mu[k - 1] - mu[k]));
        for (p, g) in wake.chain(newborn).chain(te).chain(nodes) {
            sx.push(p.x);
            sy.push(p.y);
            sg.push(g);
        }

        let sigma = &sol.source_strength;
        self.target_vel.clear();
        self.target_vel.resize(m + 1, Vector2::zeros());
        // The treecode's θ when it pays (enough sources), else direct sums.
        let tree = match flow.params().wake_summation {
            WakeSummation::Treecode(tp) if self.src_x.len() >= tp.direct_below => {
                self.blobs
                    .build(&tp, &self.src_x, &self.src_y, &self.src_g, delta2);
                self.body_sources.build(&geom.nodes, sigma);
                Some(tp.theta)
            }
            _ => None,
        };
        let (sx, sy, sg) = (&self.src_x, &self.src_y, &self.src_g);
        let (blobs, body) = (&self.blobs, &self.body_sources);
        self.target_vel
            .par_iter_mut()
            .zip(self.targets.par_iter())
            .for_each(|(u, x)| {
                let mut v = match tree {
                    Some(_) => blobs.velocity(x),
                    None => {
                        let (a, b) = blob_sum(x, sx, sy, sg, delta2);
                        Vector2::new(a, b) * INV_2PI
                    }
                };
                match tree.and_then(|theta| body.velocity(x, theta)) {
                    Some(b) => v += b,
                    None => {
                        for (s, w) in sigma.iter().zip(geom.nodes.windows(2)) {
                            v += *s * source_velocity(&w[0], &w[1], x);
                        }
                    }
                }
                *u = v;
            });

        // Corrector, then a check that nothing entered the body.
        self.new_pos.clear();
        for (k, v) in flow.vortices().iter().enumerate() {
            let u0 = flow.vortex_velocities()[k];
            self.new_pos
                .push(v.position + 0.5 * dt * (u0 + self.target_vel[k]));
        }
        if let Some(i) = first_inside(geom, &self.new_pos) {
            let p = self.new_pos[i];
            return Err(HydroError::VortexInsideBody {
                index: i,
                x: p.x,
                y: p.y,
            });
        }
        if self
            .target_vel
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
        flow.commit(&self.new_pos, &self.target_vel, shed, history);
        flow.amalgamate(&body_centre(geom));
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

/// Centre of the body's bounding box.
fn body_centre(geom: &BodyGeometry) -> Vector2<f64> {
    let (mut lo, mut hi) = (geom.nodes[0], geom.nodes[0]);
    for p in &geom.nodes {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    0.5 * (lo + hi)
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
