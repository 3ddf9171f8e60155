//! The stage loads of [`Integrator::ExtrapolatedMidpoint`]: the fluid's
//! generalised load and added mass at the stage, extrapolated in time from the
//! last two committed flow solves instead of solved about the stage's body.
//!
//! # Why pieces
//! The predicted midpoint's stage sits at t + h, h = Δt/2, and solves the flow
//! there; the committed solve at tₙ₊₁ is needed anyway (it sheds the wake and
//! gives the outputs), so a step costs two skin builds and two flow solves.
//! Extrapolating the stage's load linearly from the solves at tₙ₋₁ and tₙ
//! saves one of each, but the load is not one function of time. Bernoulli's
//! ∂φ/∂t is a backward difference over the step that ended at the solve, a
//! value at cₙ = tₙ − Δt/2, multiplied by the load's weights (panel length,
//! normal and Jacobian) at tₙ, and its unit potentials' part by the velocity
//! at tₙ: extrapolating that product carries one factor's half-step lag, a
//! first-order error (docs/performance.md measured 71 mm over 12 s of the
//! default mission at Δt = 2.5 ms). So a record ([`CommittedLoads`]) keeps
//! the pieces, and the stage recombines them at its own velocity q̇:
//!
//! ```text
//! F = R + ρ Σ_k (Σ_j q̇_j D_kj + U_k + C_k) W_kj
//! R   the load without the rate terms (friction included), at tₙ
//! W   the weights l_k n_k·J_kj, at tₙ; the added mass M_a, at tₙ
//! D   the unit potentials' rates (φ_j − φ_j,prev)/Δt, at cₙ
//! U   the current's potential's rate (φ_U − φ_U,prev)/Δt, at cₙ
//! C   the other rates (circulatory, the current's acceleration term), at cₙ
//! ```
//!
//! each taken linearly past its own time, `x + f (x − x_prev)`: R, W and M_a
//! to the stage (f = α = h/(tₙ − tₙ₋₁), ½ at a constant step), D to the stage
//! too (D q̇ is ∂φ_j/∂q q̇, the rate at the stage's velocity; β = 1 at a
//! constant step), C half way to the stage, which is what a backward
//! difference from tₙ to the stage gives (β = ¾). U goes with D: the
//! current's potential is φ_U = −U·(φ_X, φ_Y), the unit potentials of the
//! inertial translations times the current, so in a steady current U + D q̇
//! is D (q̇ − U), the rates at the velocity through the water. Taken to C's
//! time instead, a run in a steady current would differ from the same run in
//! still water seen from a frame moving with the current (by 2e-3 of the
//! force in `tests/hydro_current.rs`, instead of round-off).
//!
//! C is extrapolated from the means of consecutive records, (Cₙ + Cₙ₋₁)/2
//! at (cₙ + cₙ₋₁)/2, not from the records themselves. The solve's
//! circulatory rate carries a small odd–even wobble (the backward difference
//! of the newest wake element's potential), which extrapolating the records
//! multiplies by 1 + 2β = 2.5 and the stage feeds back into the next solve:
//! the force's and moment's step-to-step roughness on the fast start was 3–4
//! times the implicit midpoint's (`tests/coupling_one_stage.rs`). The mean
//! cancels a pure alternation and is second order for a smooth C; at a
//! constant step the stage's C is then 1.25 mean intervals past the last
//! mean. The measured alternatives
//! and the convergence are in docs/performance.md, "One flow solve a step,
//! second order". The added mass stays implicit in the stage and symmetric.
//!
//! # When it is not used
//! The stage is solved as the predicted midpoint's instead when there are not
//! two records (a run's first two steps: the first solve's ∂φ/∂t was taken
//! from rest), on the third (the first two records' means are half a step
//! apart, so the stage's circulatory rates would be 2.5 of that interval
//! ahead), and when the step is longer than the last one allows (α > 1 or
//! a rate's factor > 2: a full step after a short last sub-step of a
//! communication step), where extrapolation would amplify the records'
//! differences.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::buffer::{sized, sized_matrix};
use crate::geometry::BodyGeometry;
use crate::hydro::{Flow, FlowSolution};

#[cfg(doc)]
use crate::dynamics::Integrator;

/// Largest extrapolation factors: the values at most one last interval
/// ahead, the rates at most two.
const MAX_ALPHA: f64 = 1.0;
const MAX_BETA: f64 = 2.0;

/// The fluid's loads of one committed flow solve, per unit span, with the
/// pressure's rate terms as the pieces the stage recombines.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct CommittedLoads {
    /// Time of the solve, s.
    pub t: f64,
    /// Time its rates belong to: the solve's time less half the step their
    /// backward differences span.
    pub t_rates: f64,
    /// The generalised load without the rate terms (friction included).
    pub rest: DVector<f64>,
    /// The unit potentials' rates, (φ_j − φ_j,prev)/Δt, N × nQ.
    pub unit_rates: DMatrix<f64>,
    /// The current's potential's rate at the control points,
    /// (φ_U − φ_U,prev)/Δt.
    pub current_rates: DVector<f64>,
    /// The rest of ∂φ/∂t at the control points (the circulatory potential's
    /// rate) and the current's acceleration term.
    pub other_rates: DVector<f64>,
    /// The mean of `other_rates` and the last record's, the piece the stage
    /// extrapolates (module docs); the record's own when it is the first.
    pub other_mean: DVector<f64>,
    /// Time `other_mean` belongs to: the mean of the two records' `t_rates`.
    pub t_mean: f64,
    /// The load's weights l_k n_k·J_kj, N × nQ.
    pub weights: DMatrix<f64>,
    /// The added-mass matrix.
    pub added_mass: DMatrix<f64>,
    /// Fluid density, kg/m³.
    pub density: f64,
}

impl Default for CommittedLoads {
    fn default() -> Self {
        Self {
            t: 0.0,
            t_rates: 0.0,
            rest: DVector::zeros(0),
            unit_rates: DMatrix::zeros(0, 0),
            current_rates: DVector::zeros(0),
            other_rates: DVector::zeros(0),
            other_mean: DVector::zeros(0),
            t_mean: 0.0,
            weights: DMatrix::zeros(0, 0),
            added_mass: DMatrix::zeros(0, 0),
            density: 0.0,
        }
    }
}

impl CommittedLoads {
    /// Refills `self` from the solve `sol` about `geom` moving with `qd` at
    /// `t`, in `flow` before the solve is committed (its last committed step
    /// the solve's backward differences start from), `dt` after it, with the
    /// friction load `friction` (per unit span) if a drag model is on.
    /// `false` (and `self` partly written) if the flow has no committed step
    /// yet (the solve's ∂φ/∂t was taken from rest), or if the solve, its
    /// committed step and `qd` disagree in size (no record then, the stage
    /// is solved).
    #[allow(clippy::too_many_arguments)]
    pub fn fill(
        &mut self,
        last: Option<&CommittedLoads>,
        t: f64,
        dt: f64,
        flow: &Flow,
        geom: &BodyGeometry,
        qd: &[f64],
        sol: &FlowSolution,
        friction: Option<&DVector<f64>>,
    ) -> bool {
        let Some(prev) = flow.previous() else {
            return false;
        };
        let (n, nq) = sol.unit_potentials.shape();
        if n == 0 || prev.unit_potentials.shape() != (n, nq) || qd.len() != nq {
            return false;
        }
        self.t = t;
        self.t_rates = t - 0.5 * dt;
        self.density = sol.density;
        sized_matrix(&mut self.unit_rates, n, nq);
        sized_matrix(&mut self.weights, n, nq);
        sized(&mut self.current_rates, n);
        sized(&mut self.other_rates, n);
        // The same terms as the solve's ∂φ/∂t and its current's acceleration.
        let rate = (sol.current - prev.current) / dt;
        let centre = geom.mean_control_point();
        for k in 0..n {
            let old = prev.current_potential.get(k).copied().unwrap_or(0.0);
            self.current_rates[k] = (sol.current_potential[k] - old) / dt;
            let circulatory = sol.circulatory_potential[k] - prev.circulatory[k];
            self.other_rates[k] = circulatory / dt + rate.dot(&(geom.control_points[k] - centre));
        }
        // The matrices column by column (column-major, so contiguous; the
        // indexing of `DMatrix` costs more than the arithmetic).
        let potentials = sol.unit_potentials.as_slice().chunks_exact(n);
        let previous = prev.unit_potentials.as_slice().chunks_exact(n);
        let columns = self.unit_rates.as_mut_slice().chunks_exact_mut(n);
        for (column, (now, before)) in columns.zip(potentials.zip(previous)) {
            for (d, (a, b)) in column.iter_mut().zip(now.iter().zip(before)) {
                *d = (a - b) / dt;
            }
        }
        // The weights panel by panel, along each panel's Jacobian row.
        let weights = self.weights.as_mut_slice();
        let panels = geom.lengths.iter().zip(&geom.normals).zip(&geom.jacobian);
        for (k, ((length, normal), jacobian)) in panels.enumerate().take(n) {
            for (w, dx) in weights[k..].iter_mut().step_by(n).zip(jacobian) {
                *w = length * normal.dot(dx);
            }
        }
        // The other rates' mean with the last record's (module docs).
        sized(&mut self.other_mean, n);
        match last.filter(|r| r.other_rates.len() == n) {
            Some(r) => {
                for k in 0..n {
                    self.other_mean[k] = 0.5 * (self.other_rates[k] + r.other_rates[k]);
                }
                self.t_mean = 0.5 * (self.t_rates + r.t_rates);
            }
            None => {
                self.other_mean.copy_from(&self.other_rates);
                self.t_mean = self.t_rates;
            }
        }
        // The rest: the solve's load less the rate terms at its own velocity.
        sized(&mut self.rest, nq);
        self.rest.fill(0.0);
        let mut rates = std::mem::take(&mut self.rest);
        add_rates_load(self, self, Ahead::AT_RECORD, qd, &mut rates);
        for j in 0..nq {
            rates[j] = (sol.load_rest[j] - rates[j]) + friction.map_or(0.0, |f| f[j]);
        }
        self.rest = rates;
        sized_matrix(&mut self.added_mass, nq, nq);
        self.added_mass
            .as_mut_slice()
            .copy_from_slice(sol.added_mass.as_slice());
        true
    }
}

/// How far past `cur` (from `prev`) each part of a record is taken: the
/// fraction of the last interval between the two records' times.
#[derive(Clone, Copy)]
struct Ahead {
    /// The values at tₙ: the rest of the load, the weights, the added mass.
    values: f64,
    /// The unit potentials' and the current's potential's rates.
    unit_rates: f64,
    /// The other rates (their means when extrapolating, the record's own at it).
    other_rates: f64,
    /// Whether the other rates are their means.
    mean: bool,
}

impl Ahead {
    /// Every piece at the record's own times.
    const AT_RECORD: Ahead = Ahead {
        values: 0.0,
        unit_rates: 0.0,
        other_rates: 0.0,
        mean: false,
    };
}

/// `a` taken `f` of the way past itself from `b`.
#[inline]
fn ahead(a: f64, b: f64, f: f64) -> f64 {
    a + f * (a - b)
}

/// Control points a block of [`add_rates_load`] holds on the stack.
const BLOCK: usize = 64;

/// Adds the rate terms' load ρ Σ_k (Σ_j q̇_j D_kj + U_k + C_k) W_kj at the
/// velocities `qd` to `load`, with D, U, C and W taken `by` past `cur` from
/// `prev` (the same record twice: `cur`'s own). The records' shapes and
/// `qd`'s length are the caller's to check ([`extrapolate_into`]).
///
/// The matrices are column-major, so the sums run down their columns, a
/// block of control points at a time: first each point's ρ ∂φ/∂t, summed
/// over j in order, then each load entry over the block's points in order.
/// Every sum takes its terms in the order of the point-by-point loop
/// (k outer, j inner), so the bits are that loop's; the contiguous columns
/// cost a third of the strided walk.
fn add_rates_load(
    prev: &CommittedLoads,
    cur: &CommittedLoads,
    by: Ahead,
    qd: &[f64],
    load: &mut DVector<f64>,
) {
    let (n, nq) = cur.unit_rates.shape();
    let (d_cur, d_prev) = (cur.unit_rates.as_slice(), prev.unit_rates.as_slice());
    let (w_cur, w_prev) = (cur.weights.as_slice(), prev.weights.as_slice());
    let load = &mut load.as_mut_slice()[..nq];
    let (c_cur, c_prev) = if by.mean {
        (&cur.other_mean, &prev.other_mean)
    } else {
        (&cur.other_rates, &prev.other_rates)
    };
    let mut dphi = [0.0; BLOCK];
    for start in (0..n).step_by(BLOCK) {
        let points = start..n.min(start + BLOCK);
        let dphi = &mut dphi[..points.len()];
        for (p, k) in dphi.iter_mut().zip(points.clone()) {
            *p = ahead(c_cur[k], c_prev[k], by.other_rates)
                + ahead(cur.current_rates[k], prev.current_rates[k], by.unit_rates);
        }
        for (j, v) in qd.iter().enumerate() {
            let column = j * n + points.start..j * n + points.end;
            let rates = d_cur[column.clone()].iter().zip(&d_prev[column]);
            for (p, (a, b)) in dphi.iter_mut().zip(rates) {
                *p += v * ahead(*a, *b, by.unit_rates);
            }
        }
        for p in dphi.iter_mut() {
            *p *= cur.density;
        }
        for (j, l) in load.iter_mut().enumerate() {
            let column = j * n + points.start..j * n + points.end;
            let weights = w_cur[column.clone()].iter().zip(&w_prev[column]);
            let mut sum = *l;
            for (p, (a, b)) in dphi.iter().zip(weights) {
                sum += p * ahead(*a, *b, by.values);
            }
            *l = sum;
        }
    }
}

/// The load and added mass at the stage at `t` moving with `qd`, from the
/// records `prev` and `cur` (module docs), into `load` and `added_mass`;
/// `false` (and nothing written) when the factors are out of bounds or the
/// records' sizes differ.
pub(crate) fn extrapolate_into(
    prev: &CommittedLoads,
    cur: &CommittedLoads,
    t: f64,
    qd: &[f64],
    load: &mut DVector<f64>,
    added_mass: &mut DMatrix<f64>,
) -> bool {
    let alpha = (t - cur.t) / (cur.t - prev.t);
    // The unit potentials' rates at the stage's time (module docs), the
    // other rates' means half way to it.
    let rates_at = |target: f64| (target - cur.t_rates) / (cur.t_rates - prev.t_rates);
    let by = Ahead {
        values: alpha,
        unit_rates: rates_at(t),
        other_rates: (cur.t + 0.5 * (t - cur.t) - cur.t_mean) / (cur.t_mean - prev.t_mean),
        mean: true,
    };
    let in_range = |f: f64, max: f64| (0.0..=max).contains(&f);
    if !(in_range(by.values, MAX_ALPHA)
        && in_range(by.unit_rates, MAX_BETA)
        && in_range(by.other_rates, MAX_BETA))
        || prev.rest.len() != cur.rest.len()
        || prev.unit_rates.shape() != cur.unit_rates.shape()
        || prev.weights.shape() != cur.unit_rates.shape()
        || cur.weights.shape() != cur.unit_rates.shape()
        || prev.other_mean.len() != cur.other_mean.len()
        || prev.current_rates.len() != cur.current_rates.len()
        || prev.added_mass.shape() != cur.added_mass.shape()
        || qd.len() != cur.rest.len()
    {
        return false;
    }
    let n = cur.rest.len();
    sized(load, n);
    for i in 0..n {
        load[i] = ahead(cur.rest[i], prev.rest[i], alpha);
    }
    add_rates_load(prev, cur, by, qd, load);
    let (r, c) = cur.added_mass.shape();
    sized_matrix(added_mass, r, c);
    let entries = cur
        .added_mass
        .as_slice()
        .iter()
        .zip(prev.added_mass.as_slice());
    for (o, (a, b)) in added_mass.as_mut_slice().iter_mut().zip(entries) {
        *o = ahead(*a, *b, alpha);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: f64 = 1000.0;

    /// A record whose parts are linear in time: the rest, the weights and
    /// the added mass at `t`, the rates at their centre c = t − dt/2.
    fn linear(t: f64, dt: f64) -> CommittedLoads {
        let c = t - 0.5 * dt;
        let other = |c: f64| DVector::from_vec(vec![4.0 - 7.0 * c, 0.25 * c, 1.0 + c]);
        CommittedLoads {
            t,
            t_rates: c,
            rest: DVector::from_vec(vec![1.0 + 2.0 * t, -3.0 + 0.5 * t]),
            unit_rates: DMatrix::from_row_slice(
                3,
                2,
                &[
                    1.0 + c,
                    2.0 - 3.0 * c,
                    0.5 * c,
                    -1.0,
                    4.0 - 2.0 * c,
                    3.0 * c,
                ],
            ),
            current_rates: DVector::from_vec(vec![-2.0 + 5.0 * c, 0.5, 3.0 * c]),
            other_rates: other(c),
            other_mean: other(c - 0.5 * dt),
            t_mean: c - 0.5 * dt,
            weights: DMatrix::from_row_slice(
                3,
                2,
                &[0.1 + t, 0.2, -0.3 * t, 0.4 + 0.1 * t, 0.5, -0.6 + t],
            ),
            added_mass: DMatrix::from_row_slice(2, 2, &[5.0 + t, 1.0 - t, 1.0 - t, 2.0 + 3.0 * t]),
            density: RHO,
        }
    }

    /// ρ Σ_k (Σ_j q̇_j D_kj + U_k + C_k) W_kj with D and U at `t_unit`, C at
    /// `t_other` and W at `t`, from the linear parts' closed forms.
    fn rates_at(t: f64, t_unit: f64, t_other: f64, qd: &[f64]) -> DVector<f64> {
        // `linear(x, 0)` holds every part at x.
        let (w, d, c) = (linear(t, 0.0), linear(t_unit, 0.0), linear(t_other, 0.0));
        let mut load = DVector::zeros(2);
        for k in 0..3 {
            let dphi = c.other_rates[k]
                + d.current_rates[k]
                + qd[0] * d.unit_rates[(k, 0)]
                + qd[1] * d.unit_rates[(k, 1)];
            for j in 0..2 {
                load[j] += RHO * dphi * w.weights[(k, j)];
            }
        }
        load
    }

    /// Parts linear in time are extrapolated exactly, at equal and unequal
    /// steps, each from its own time and to its own target: the values, the
    /// unit potentials' and the current's rates to the stage, the other rates half way to
    /// it (module docs). The unit potentials' rates taken half way would be
    /// a different load.
    #[test]
    fn linear_parts_are_extrapolated_exactly_each_to_its_own_time() {
        let qd = [0.7, -1.3];
        for (t0, dt0, dt1) in [
            (0.5, 0.01, 0.01),
            (1.0, 0.004, 0.0025),
            (2.0, 0.0025, 0.002),
        ] {
            let prev = linear(t0, dt0);
            let cur = linear(t0 + dt1, dt1);
            let t = cur.t + 0.5 * dt1;
            let (mut load, mut mass) = (DVector::zeros(0), DMatrix::zeros(0, 0));
            assert!(extrapolate_into(&prev, &cur, t, &qd, &mut load, &mut mass));
            let at_stage = linear(t, 0.0);
            let expected = &at_stage.rest + rates_at(t, t, 0.5 * (cur.t + t), &qd);
            let scale = expected.amax();
            assert!(
                (&load - &expected).amax() < 1e-12 * scale,
                "{load} vs {expected}"
            );
            assert!((&mass - &at_stage.added_mass).amax() < 1e-12);
            assert_eq!(
                mass,
                mass.transpose(),
                "a symmetric added mass stays symmetric"
            );
            let half = &at_stage.rest + rates_at(t, 0.5 * (cur.t + t), 0.5 * (cur.t + t), &qd);
            assert!((&load - &half).amax() > 1e-6 * scale);
        }
    }

    /// A record's own rates at its own velocity, added back to its rest,
    /// give the rest plus the rates' load at the record's times.
    #[test]
    fn a_record_adds_its_own_rates_at_their_own_times() {
        let cur = linear(1.0, 0.0025);
        let qd = [0.3, 0.9];
        let mut load = cur.rest.clone();
        add_rates_load(&cur, &cur, Ahead::AT_RECORD, &qd, &mut load);
        let expected = &cur.rest + rates_at(1.0, 1.0 - 0.00125, 1.0 - 0.00125, &qd);
        assert!((&load - &expected).amax() < 1e-12 * expected.amax());
    }

    /// A record of `n` control points and `nq` coordinates with every piece
    /// drawn from `next` (values of both signs and several magnitudes).
    fn random_record(n: usize, nq: usize, next: &mut impl FnMut() -> f64) -> CommittedLoads {
        let mut vector = |len: usize| DVector::from_fn(len, |_, _| next());
        let (rest, current_rates, other_rates, other_mean) =
            (vector(nq), vector(n), vector(n), vector(n));
        let mut matrix = |r: usize, c: usize| DMatrix::from_fn(r, c, |_, _| next());
        CommittedLoads {
            t: 1.0,
            t_rates: 0.99875,
            rest,
            unit_rates: matrix(n, nq),
            current_rates,
            other_rates,
            other_mean,
            t_mean: 0.9975,
            weights: matrix(n, nq),
            added_mass: matrix(nq, nq),
            density: RHO,
        }
    }

    /// The column-wise sums in blocks give the bits of the point-by-point
    /// loop (k outer, j inner) they replace, over several blocks and a
    /// partial one, at the record and extrapolated.
    #[test]
    fn the_rates_load_by_columns_has_the_bits_of_the_loop_by_points() {
        let mut uniform = crate::hydro::treecode::samples::uniform(0x2545_F491_4F6C_DD1D);
        let mut next = move || {
            let u = uniform() - 0.5;
            u * [1e-3, 1.0, 1e3][(3.0 * uniform()) as usize]
        };
        let (n, nq) = (2 * BLOCK + 17, 7);
        let (prev, cur) = (
            random_record(n, nq, &mut next),
            random_record(n, nq, &mut next),
        );
        let qd: Vec<f64> = (0..nq).map(|_| next()).collect();
        let by_points = |prev: &CommittedLoads, cur: &CommittedLoads, by: Ahead| {
            let mut load = cur.rest.clone();
            for k in 0..n {
                let (c, p) = if by.mean {
                    (cur.other_mean[k], prev.other_mean[k])
                } else {
                    (cur.other_rates[k], prev.other_rates[k])
                };
                let mut dphi = ahead(c, p, by.other_rates)
                    + ahead(cur.current_rates[k], prev.current_rates[k], by.unit_rates);
                for (j, v) in qd.iter().enumerate() {
                    let d = ahead(
                        cur.unit_rates[(k, j)],
                        prev.unit_rates[(k, j)],
                        by.unit_rates,
                    );
                    dphi += v * d;
                }
                for j in 0..nq {
                    let w = ahead(cur.weights[(k, j)], prev.weights[(k, j)], by.values);
                    load[j] += cur.density * dphi * w;
                }
            }
            load
        };
        let bits = |v: &DVector<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let ahead_by = Ahead {
            values: 0.5,
            unit_rates: 1.0,
            other_rates: 0.75,
            mean: true,
        };
        for (p, c, by) in [(&cur, &cur, Ahead::AT_RECORD), (&prev, &cur, ahead_by)] {
            let mut load = c.rest.clone();
            add_rates_load(p, c, by, &qd, &mut load);
            assert_eq!(bits(&load), bits(&by_points(p, c, by)));
        }
    }

    /// A step longer than the records allow, records out of order, and
    /// records or velocities of different sizes are refused and write nothing.
    #[test]
    fn extrapolation_far_beyond_the_records_is_refused() {
        let qd = [0.0, 0.0];
        let prev = linear(1.0, 0.0025);
        let cur = linear(1.0005, 0.0005);
        let (mut load, mut mass) = (DVector::zeros(0), DMatrix::zeros(0, 0));
        let mut try_at = |prev: &CommittedLoads, cur: &CommittedLoads, t: f64, qd: &[f64]| {
            extrapolate_into(prev, cur, t, qd, &mut load, &mut mass)
        };
        // A full step after a short one: α = 0.00125/0.0005 = 2.5.
        assert!(!try_at(&prev, &cur, 1.0005 + 0.00125, &qd));
        assert!(!try_at(&cur, &prev, 1.002, &qd));
        let mut other = linear(1.0025, 0.0025);
        other.rest = DVector::zeros(3);
        assert!(!try_at(&prev, &other, 1.00375, &qd));
        assert!(!try_at(&prev, &linear(1.0025, 0.0025), 1.00375, &[0.0]));
        assert_eq!((load.len(), mass.shape()), (0, (0, 0)));
        // The same step after an equal one is accepted.
        let mut try_at = |prev: &CommittedLoads, cur: &CommittedLoads, t: f64, qd: &[f64]| {
            extrapolate_into(prev, cur, t, qd, &mut load, &mut mass)
        };
        assert!(try_at(&prev, &linear(1.0025, 0.0025), 1.00375, &qd));
    }
}
