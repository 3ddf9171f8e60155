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
//! step.
//!
//! The wake's data live here too ([`WakeBuffers`], held by [`FlowSolver`]), and
//! its sums over the vortices: the velocity the vortices and the body's source
//! panels induce at the wake (`WakeBuffers::velocities`) and the potential of
//! the free wake at the body's control points (`WakeBuffers::subtract_potential`).
//! With [`WakeSummation::Treecode`] (the default) they run through the treecodes
//! of [`super::treecode`] once a sum has at least
//! [`super::TreecodeParams::direct_below`] sources, else directly (O(N_w²) a
//! step), except the potential at the body, whose far wake is one local
//! expansion about the body below that size and its near wake blocks of
//! panels with their multipoles ([`super::treecode::ChainLocal`]), and the
//! body's source panels, by one multipole far from the body and by groups
//! of panels with theirs nearer ([`super::treecode::SourceGroups`]; the
//! body's whole part, with its node vortices, in
//! [`super::treecode::BodyAtWake`], its multipoles built to the orders the
//! step's targets need); all parallel over targets, each target's sum
//! sequential. After the
//! commit the far wake may be amalgamated ([`super::Amalgamation`]).
//!
//! Below `direct_below` (and always with [`WakeSummation::Direct`], which
//! is still the exact direct sum, the treecodes' oracle) the wake's vortices
//! and the newborn one act on each other pair by pair
//! ([`super::treecode::kernels::BlobPairs`]): the pair (i, j) shares its
//! 1/(r² + δ²) between i and j, so a step computes half the divisions and
//! squared distances of a one-sided sum, and only the body's node vortices,
//! which are not targets, stay one-sided. That sum is sequential (its
//! additions in an order fixed by the wake's size, so the same bits on any
//! thread count), runs beside the parallel sums of the body at the wake
//! (`rayon::join`) and differs from the one-sided sum by round-off.
//!
//! ## Reference
//! Krasny, R., "Desingularization of periodic vortex sheet roll-up",
//! J. Comput. Phys. 65 (1986); Katz & Plotkin, *Low-Speed Aerodynamics*, §13.8.

use nalgebra::Vector2;
use rayon::prelude::*;

use super::flow::SurfaceHistory;
use super::influence::INV_2PI;
use super::near_body::{self, Outline, CLEARANCE};
use super::treecode::kernels::{chain_sum4, for_lanes, BlobPairs, LANES};
use super::treecode::{BlobTreecode, BodyAtWake, ChainLocal, ChainTreecode, DoubletSegment};
use super::{
    Flow, FlowSolution, FlowSolver, HydroError, NearBody, NearBodyEvent, NearBodyStage,
    PointVortex, TreecodeParams, WakeSummation,
};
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
    /// The targets as structure-of-arrays, for the lane kernels.
    tx: Vec<f64>,
    ty: Vec<f64>,
    /// Fluid velocity at the targets.
    target_vel: Vec<Vector2<f64>>,
    /// Below the treecode's size, the body's part of it times 2π (the node
    /// vortices and the source panels near the body), before the pair sum.
    scaled_vel: Vec<Vector2<f64>>,
    /// The vortices that induce it: wake, newborn vortex, body node vortices
    /// (the first `targets.len()` of them are the targets themselves).
    sources: VortexSet,
    /// The direct sum of the targets' vortices on each other, each pair once.
    pairs: BlobPairs,
    /// Corrected wake positions.
    new_pos: Vec<Vector2<f64>>,
    /// The treecode of the vortices' velocity.
    blobs: BlobTreecode,
    /// The body's node vortices and source panels at the wake (its
    /// multipoles with the treecode).
    body: BodyAtWake,
    /// The wake's predicted positions as structure-of-arrays (the chain's nodes).
    px: Vec<f64>,
    py: Vec<f64>,
    /// The treecode of the wake's potential, the segments and parameters it
    /// was built from (the stage solves of a step share it), and scratch.
    chain: ChainTreecode,
    chain_input: Vec<DoubletSegment>,
    chain_params: Option<TreecodeParams>,
    segments: Vec<DoubletSegment>,
    /// The far chain's local expansion about the body (below `direct_below`)
    /// and the chain's strengths in chain order.
    local: ChainLocal,
    segments_mu: Vec<f64>,
    /// The vortices the near-body rule moved in the last prediction and
    /// correction (their `step` is set when committed).
    moved: Vec<NearBodyEvent>,
    /// The chain panels found crossing the body in the last solve, and the
    /// chain's strengths they were found with.
    crossings: Vec<NearBodyEvent>,
    crossing_mu: Vec<f64>,
}

impl WakeBuffers {
    /// Predicts the wake of `flow` a time `dt` ahead (the positions a solve
    /// sees), about the body `geom` at that time: with
    /// [`NearBody::Reflect`] a predicted position inside it is moved out
    /// (and recorded in `moved`), so that no solve sees a vortex inside the body.
    pub(crate) fn predict(&mut self, flow: &Flow, dt: f64, geom: &BodyGeometry) {
        flow.predict(dt, &mut self.predicted);
        self.moved.clear();
        if flow.params().near_body == NearBody::Reflect {
            let clearance = CLEARANCE * flow.params().core_radius;
            reflect(
                &Outline::new(geom),
                clearance,
                NearBodyStage::Predicted,
                &mut self.predicted,
                &mut self.moved,
            );
        }
    }

    /// With [`NearBody::Reflect`], removes from `rhs` (minus the free wake's
    /// potential at the control points of `geom`, from
    /// [`WakeBuffers::subtract_potential`]) the jumps of the chain panels
    /// that cross the body (see [`super::near_body::unwrap_crossings`]),
    /// recording them for the commit.
    pub(crate) fn unwrap_crossings(
        &mut self,
        flow: &Flow,
        shed: Vector2<f64>,
        geom: &BodyGeometry,
        rhs: &mut [f64],
    ) {
        self.crossings.clear();
        if flow.params().near_body != NearBody::Reflect || self.predicted.is_empty() {
            return;
        }
        let (pos, cumulative) = (&self.predicted, &mut self.crossing_mu);
        let m = pos.len();
        cumulative.clear();
        let mut mu = 0.0;
        cumulative.extend(flow.vortices().iter().map(|v| {
            mu += v.gamma;
            mu
        }));
        // Chain panel j runs from the next newer node to vortex j, with μ_j.
        let links = (0..m).map(|j| {
            let a = if j + 1 == m { shed } else { pos[j + 1] };
            (a, pos[j], cumulative[j], j)
        });
        near_body::unwrap_crossings(geom, links, rhs, &mut self.crossings);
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
        let (pos, mu) = (&self.predicted, &self.chain_mu);
        let m = pos.len();
        match flow.params().wake_summation {
            WakeSummation::Treecode(tp) if m >= tp.direct_below => {
                self.segments.clear();
                self.segments.push(DoubletSegment {
                    a: shed,
                    b: pos[m - 1],
                    mu: mu[m - 1],
                });
                self.segments.extend((1..m).rev().map(|j| DoubletSegment {
                    a: pos[j],
                    b: pos[j - 1],
                    mu: mu[j - 1],
                }));
                if self.chain_params != Some(tp) || !same_bits(&self.chain_input, &self.segments) {
                    self.chain.build(&tp, &self.segments);
                    std::mem::swap(&mut self.chain_input, &mut self.segments);
                    self.chain_params = Some(tp);
                }
                let chain = &self.chain;
                rhs.par_iter_mut()
                    .zip(points.par_iter())
                    .for_each(|(r, cp)| *r -= chain.potential(cp));
            }
            WakeSummation::Treecode(_) => {
                // The chain in chain order: shed → newest → … → oldest.
                self.px.clear();
                self.py.clear();
                self.px.push(shed.x);
                self.py.push(shed.y);
                self.px.extend(pos.iter().rev().map(|p| p.x));
                self.py.extend(pos.iter().rev().map(|p| p.y));
                self.segments_mu.clear();
                self.segments_mu.extend(mu.iter().rev());
                self.local
                    .build(points, &self.px, &self.py, &self.segments_mu);
                let (local, nx, ny, cmu) = (&self.local, &self.px, &self.py, &self.segments_mu);
                rhs.par_chunks_mut(LANES)
                    .zip(points.par_chunks(LANES))
                    .for_each(|(r, cp)| {
                        let (bx, by) = lanes_of(cp);
                        let mut w = [0.0; LANES];
                        local.add4_blocks(&bx, &by, nx, ny, cmu, &mut w);
                        for (r, w) in r.iter_mut().zip(w) {
                            *r -= INV_2PI * w;
                        }
                    });
            }
            WakeSummation::Direct => {
                self.px.clear();
                self.py.clear();
                self.px.extend(pos.iter().map(|p| p.x));
                self.py.extend(pos.iter().map(|p| p.y));
                wake_potential(shed, &self.px, &self.py, mu, points, rhs)
            }
        }
    }

    /// The velocity at the targets of the vortex sources (Krasny blobs with
    /// δ² = `delta2`) and of the body's source panels (`sigma` on the panels
    /// between `nodes`), into `target_vel`.
    fn velocities(
        &mut self,
        summation: WakeSummation,
        delta2: f64,
        nodes: &[Vector2<f64>],
        sigma: &[f64],
    ) {
        // The blob treecode when it pays (enough sources), else the direct
        // sum; the body's one multipole at every target far enough from it
        // (its expansion costs less than 40 panels at any wake size), its
        // groups' multipoles nearer.
        let nt = self.targets.len();
        debug_assert!(self.sources.x.len() >= nt);
        let s = &self.sources;
        let (node_x, node_y, node_g) = (&s.x[nt..], &s.y[nt..], &s.gamma[nt..]);
        let (tree, theta) = match summation {
            WakeSummation::Treecode(tp) => {
                let big = s.x.len() >= tp.direct_below;
                if big {
                    self.blobs.build(&tp, &s.x, &s.y, &s.gamma, delta2);
                }
                (big, Some(tp.theta))
            }
            WakeSummation::Direct => (false, None),
        };
        self.tx.clear();
        self.ty.clear();
        self.tx.extend(self.targets.iter().map(|p| p.x));
        self.ty.extend(self.targets.iter().map(|p| p.y));
        let targets = (&self.tx[..], &self.ty[..]);
        self.body
            .build(nodes, sigma, node_x, node_y, node_g, delta2, theta, targets);
        // Below the treecode's size the targets' own vortices act on each
        // other pair by pair (half the divisions and squares of a one-sided
        // sum), a sequential sum that runs beside the parallel one of the
        // body's node vortices and source panels at the targets; the two
        // are added at the end, in a fixed order.
        let (s, blobs, body) = (&self.sources, &self.blobs, &self.body);
        let (out, scaled, tx, ty, pairs) = (
            &mut self.target_vel,
            &mut self.scaled_vel,
            &self.tx,
            &self.ty,
            &mut self.pairs,
        );
        out.clear();
        out.resize(nt, Vector2::zeros());
        scaled.clear();
        scaled.resize(nt, Vector2::zeros());
        // Parallel over blocks of targets; within a block, lanes of targets.
        // `out` gets the velocity (the treecode) or the body's far
        // multipole (else zero), `scaled` the rest times 2π.
        const BLOCK: usize = 16 * LANES;
        let mut others = || {
            out.par_chunks_mut(BLOCK)
                .zip(scaled.par_chunks_mut(BLOCK))
                .zip(tx.par_chunks(BLOCK))
                .zip(ty.par_chunks(BLOCK))
                .for_each(|(((out, scaled), tx), ty)| {
                    for_lanes(tx, ty, |i, bx, by| {
                        let m = (tx.len() - i).min(LANES);
                        let (mut u, mut v) = if tree {
                            blobs.velocity4(bx, by)
                        } else {
                            ([0.0; LANES], [0.0; LANES])
                        };
                        // The body's multipole when every target of the batch
                        // is far from it (a short batch's padding copies its
                        // first target), else its groups (the panels directly
                        // with `WakeSummation::Direct`), and its node vortices
                        // when the treecode does not hold them.
                        let far = body.add4(bx, by, !tree, &mut u, &mut v);
                        for l in 0..m {
                            let far =
                                far.map_or(Vector2::zeros(), |(fu, fv)| Vector2::new(fu[l], fv[l]));
                            let w = Vector2::new(u[l], v[l]);
                            if tree {
                                out[i + l] = w * INV_2PI + far;
                            } else {
                                (out[i + l], scaled[i + l]) = (far, w);
                            }
                        }
                    });
                });
        };
        if tree {
            others();
            return;
        }
        rayon::join(
            || pairs.sum(&s.x[..nt], &s.y[..nt], &s.gamma[..nt], delta2),
            others,
        );
        for (k, (o, w)) in out.iter_mut().zip(scaled.iter()).enumerate() {
            let w = Vector2::new(pairs.u()[k] + w.x, pairs.v()[k] + w.y);
            *o += w * INV_2PI;
        }
    }
}

/// Whether two segment lists are identical bit for bit.
fn same_bits(a: &[DoubletSegment], b: &[DoubletSegment]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(s, t)| {
            [s.a.x, s.a.y, s.b.x, s.b.y, s.mu]
                .iter()
                .zip([t.a.x, t.a.y, t.b.x, t.b.y, t.mu])
                .all(|(x, y)| x.to_bits() == y.to_bits())
        })
}

/// Up to [`LANES`] points as lanes, a short batch padded with its first point.
fn lanes_of(points: &[Vector2<f64>]) -> ([f64; LANES], [f64; LANES]) {
    let (mut bx, mut by) = ([points[0].x; LANES], [points[0].y; LANES]);
    for (l, p) in points.iter().enumerate() {
        bx[l] = p.x;
        by[l] = p.y;
    }
    (bx, by)
}

/// Subtracts from `rhs[i]` the potential at `points[i]` of the free wake: a
/// chain of constant doublet panels `shed` → `pos[m−1]` → … → `pos[0]` (newest
/// vortex last, positions (`px`, `py`)), panel j carrying `mu[j]`, the
/// circulation of the vortices it leads to and all older ones. It is the same
/// field as the point vortices with their branch cuts along the chain. Direct,
/// O(m) per point, in lanes of points, parallel over lane batches.
pub(crate) fn wake_potential(
    shed: Vector2<f64>,
    px: &[f64],
    py: &[f64],
    mu: &[f64],
    points: &[Vector2<f64>],
    rhs: &mut [f64],
) {
    if px.is_empty() {
        return;
    }
    rhs.par_chunks_mut(LANES)
        .zip(points.par_chunks(LANES))
        .for_each(|(r, cp)| {
            let (bx, by) = lanes_of(cp);
            let w = chain_sum4(&bx, &by, (shed.x, shed.y), px, py, mu);
            for (r, w) in r.iter_mut().zip(w) {
                *r -= INV_2PI * w;
            }
        });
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
        w.predict(flow, dt, geom);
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

        // The vortices' velocity and the body's source panels'.
        w.velocities(
            flow.params().wake_summation,
            delta2,
            &geom.nodes,
            &sol.source_strength,
        );
        debug_assert_eq!(w.target_vel.len(), m + 1);
        // The current carries the whole wake.
        for u in &mut w.target_vel {
            *u += sol.current;
        }

        // Corrector, then a check that nothing entered the body.
        w.new_pos.clear();
        for (k, v) in flow.vortices().iter().enumerate() {
            let u0 = flow.vortex_velocities()[k];
            w.new_pos
                .push(v.position + 0.5 * dt * (u0 + w.target_vel[k]));
        }
        let outline = Outline::new(geom);
        if flow.params().near_body == NearBody::Reflect {
            let clearance = CLEARANCE * flow.params().core_radius;
            let stage = NearBodyStage::Corrected;
            reflect(&outline, clearance, stage, &mut w.new_pos, &mut w.moved);
        }
        if let Some(i) = outline.first_inside(&w.new_pos) {
            let p = w.new_pos[i];
            return Err(HydroError::VortexInsideBody {
                index: i,
                x: p.x,
                y: p.y,
            });
        }
        // The solution committed was the last solve's: its chain crossings.
        w.moved.extend_from_slice(&w.crossings);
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
        flow.commit(&w.new_pos, &w.target_vel, shed, history, &w.moved);
        let potential_scale = sol.potential.iter().fold(0.0, |m: f64, p| m.max(p.abs()));
        flow.amalgamate(&outline.bounds(), potential_scale);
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
            h.current = sol.current;
            h.current_potential.clear();
            h.current_potential
                .extend_from_slice(&sol.current_potential);
            h
        }
        _ => SurfaceHistory {
            te: geom.nodes[0],
            unit_potentials: sol.unit_potentials.clone(),
            circulatory: sol.circulatory_potential.clone(),
            gamma_bound: sol.gamma_bound,
            current: sol.current,
            current_potential: sol.current_potential.clone(),
        },
    }
}

/// [`NearBody::Reflect`] on `points`: each one inside the body is moved out
/// (left where it is if the rule cannot place it, for the caller's check) and
/// recorded in `moved`.
fn reflect(
    outline: &Outline<'_>,
    clearance: f64,
    stage: NearBodyStage,
    points: &mut [Vector2<f64>],
    moved: &mut Vec<NearBodyEvent>,
) {
    for (index, p) in points.iter_mut().enumerate() {
        if !outline.contains(p) {
            continue;
        }
        if let Some((to, depth)) = outline.move_out(p, clearance) {
            moved.push(NearBodyEvent {
                step: 0,
                index,
                stage,
                from: *p,
                to,
                depth,
            });
            *p = to;
        }
    }
}
