//! The unsteady Dirichlet source–doublet panel solve with a linear (Morino)
//! Kutta condition, the Kirchhoff unit potentials on the same factorisation,
//! and unsteady Bernoulli pressures. See the module documentation of
//! [`crate::hydro`] for the formulation.

use nalgebra::{DMatrix, Vector2};

use super::influence::{cross, linear_doublet_potential, source_entry, PanelFrame, INV_2PI};
use super::lu::{blocked_sums, row_times_block, Lu};
use super::treecode::kernels::{fast_atan2, fast_ln};
use super::wake::WakeBuffers;
use super::{Flow, FlowParams, FlowSolution, HydroError};
use crate::buffer::{sized, sized_matrix};
use crate::check::{self, InvalidParameter};
use crate::geometry::BodyGeometry;

/// Smallest panel count the solver accepts (the surface gradient needs three
/// control points on each side of the trailing edge). This is the algebra's
/// bound for any closed body; the vehicle's skin needs more,
/// [`geometry::MIN_SKIN_PANELS`](crate::geometry::MIN_SKIN_PANELS).
pub const MIN_PANELS: usize = 6;

/// Scratch buffers of the panel solver; they are reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct FlowSolver {
    /// Doublet influence matrix D, factorised in place.
    lu: Lu,
    /// Source influence matrix S, N × N row-major.
    src: Vec<f64>,
    /// n_i · J_ij, N × nQ row-major.
    normal_jac: Vec<f64>,
    /// The body's right-hand sides before −S, row-major, a row [n·J | σ |
    /// n_x, n_y where not shared] per panel, laid out as `block` without its
    /// last (Kutta) column ([`Columns`]).
    body_rhs: Vec<f64>,
    /// The right-hand sides of one solve, n × w row-major ([`Columns`]): the
    /// Kirchhoff problems, the flow's, the translation potentials where not
    /// shared, and the Kutta column.
    block: Vec<f64>,
    /// Scratch of the block solve.
    acc: Vec<f64>,
    /// The added-mass sums, nQ × nQ row-major.
    mass: Vec<f64>,
    /// The load's sums, nQ.
    load: Vec<f64>,
    /// The nodes' coordinates and each panel's length and tangent, as
    /// arrays for the assembly's row loops.
    node_x: Vec<f64>,
    node_y: Vec<f64>,
    panel_l: Vec<f64>,
    panel_tx: Vec<f64>,
    panel_ty: Vec<f64>,
    /// Per row of the assembly: x − node, |x − node|², its logarithm, and
    /// each panel's (cross, dot) of x − a and x − b and the angle it subtends.
    row_dx: Vec<f64>,
    row_dy: Vec<f64>,
    row_rs: Vec<f64>,
    row_ln: Vec<f64>,
    row_cross: Vec<f64>,
    row_dot: Vec<f64>,
    row_beta: Vec<f64>,
    kutta: Vec<f64>,
    rhs: Vec<f64>,
    arc: Vec<f64>,
    /// dφ/dt at the control points of the last solve.
    dphi: Vec<f64>,
    /// The added-mass matrix before symmetrisation, its transpose and their
    /// difference, nQ × nQ, kept between solves.
    m: DMatrix<f64>,
    m_t: DMatrix<f64>,
    m_diff: DMatrix<f64>,
    /// For a rigid body ([`FlowSolver::for_rigid_body`]): its nodes in its own
    /// frame and the solution operators kept from them.
    rigid: Option<RigidBody>,
    /// The wake's buffers (predicted positions, the wake sums).
    pub(crate) wake: WakeBuffers,
}

/// What a rigid body keeps: its nodes in its own frame, and the solution
/// operators of its influence matrices, K = D⁻¹S and D⁻¹ (N × N row-major),
/// which a rigid motion keeps.
#[derive(Clone, Debug)]
struct RigidBody {
    nodes: Vec<Vector2<f64>>,
    d_inv_s: Vec<f64>,
    d_inv: Vec<f64>,
}

impl RigidBody {
    /// K and D⁻¹ from the factorised doublet matrix and the source matrix.
    fn new(nodes: &[Vector2<f64>], lu: &Lu, src: &[f64], n: usize) -> Self {
        let mut acc = Vec::new();
        let mut d_inv_s = src.to_vec();
        lu.solve_block(&mut d_inv_s, n, &mut acc);
        let mut d_inv = vec![0.0; n * n];
        for i in 0..n {
            d_inv[i * n + i] = 1.0;
        }
        lu.solve_block(&mut d_inv, n, &mut acc);
        Self {
            nodes: nodes.to_vec(),
            d_inv_s,
            d_inv,
        }
    }

    /// The solved block of [`FlowSolver::run`] (n × w row-major, laid out
    /// as `cols` says) by two products instead of a factorised solve:
    /// −K·[n·J | σ | n_x, n_y where not shared] with D⁻¹·(the wake's
    /// right-hand side, the Kutta column) added to the flow's and the Kutta
    /// columns. `b` is scratch.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        geom: &BodyGeometry,
        cols: &Columns,
        normal_jac: &[f64],
        sigma: &[f64],
        wake_rhs: &[f64],
        kutta: &[f64],
        block: &mut [f64],
        b: &mut Vec<f64>,
    ) {
        let n = sigma.len();
        let (nq, w) = (cols.nq, cols.w);
        // The right-hand sides column by column (each contiguous), so that
        // every entry is one dot product of a row of K or D⁻¹ with a column.
        b.clear();
        for j in 0..nq {
            b.extend((0..n).map(|k| normal_jac[k * nq + j]));
        }
        b.extend_from_slice(sigma);
        cols.extend_translations(geom, |v| b.push(v));
        for i in 0..n {
            let out = &mut block[i * w..(i + 1) * w];
            let row = &self.d_inv_s[i * n..(i + 1) * n];
            for (c, col) in out[..cols.kutta].iter_mut().zip(b.chunks_exact(n)) {
                *c = -dot(row, col);
            }
            let row = &self.d_inv[i * n..(i + 1) * n];
            out[cols.flow] += dot(row, wake_rhs);
            out[cols.kutta] = dot(row, kutta);
        }
    }
}

/// The columns of a solve's block of right-hand sides, n × w row-major:
/// the nQ Kirchhoff problems (D Φ_j = −S (n·J_j)), the flow's, the
/// translation potentials φ_X, φ_Y (D φ_X = −S n_x) where they are not one of
/// the Kirchhoff problems, and the Kutta column last.
///
/// A column of n·J whose every entry has the bits of n_x (a coordinate that
/// translates the body along x with unit Jacobian, as the vehicle's x0 and a
/// rigid foil's pivot: n·(1, 0) = n_x + 0·n_y = n_x) has the same right-hand
/// side as φ_X, and so the same solution bit for bit, each column of the
/// product with S and of the triangular solves being its own sums; φ_X is
/// then read from that column and not solved again. Likewise φ_Y.
struct Columns {
    nq: usize,
    /// The block's width.
    w: usize,
    /// The flow's column (nQ).
    flow: usize,
    /// The columns φ_X and φ_Y are read from.
    phi_x: usize,
    phi_y: usize,
    /// Whether φ_X, φ_Y are columns of their own (in that order after the flow's).
    own_x: bool,
    own_y: bool,
    /// The Kutta column, w − 1; the columns before it are the body's (−S or
    /// −K times [n·J | σ | n_x, n_y where own]).
    kutta: usize,
}

impl Columns {
    fn new(normal_jac: &[f64], normals: &[Vector2<f64>], nq: usize) -> Self {
        let shared = |component: fn(&Vector2<f64>) -> f64| {
            (0..nq).find(|&j| {
                normal_jac
                    .chunks_exact(nq)
                    .zip(normals)
                    .all(|(nj, v)| nj[j].to_bits() == component(v).to_bits())
            })
        };
        let (sx, sy) = (shared(|v| v.x), shared(|v| v.y));
        let flow = nq;
        let phi_x = sx.unwrap_or(flow + 1);
        let phi_y = sy.unwrap_or(flow + 1 + usize::from(sx.is_none()));
        let kutta = flow + 1 + usize::from(sx.is_none()) + usize::from(sy.is_none());
        Self {
            nq,
            w: kutta + 1,
            flow,
            phi_x,
            phi_y,
            own_x: sx.is_none(),
            own_y: sy.is_none(),
            kutta,
        }
    }

    /// Pushes, column by column, n_x and n_y where they are columns of their own.
    fn extend_translations(&self, geom: &BodyGeometry, mut push: impl FnMut(f64)) {
        if self.own_x {
            geom.normals.iter().for_each(|v| push(v.x));
        }
        if self.own_y {
            geom.normals.iter().for_each(|v| push(v.y));
        }
    }
}

/// Σ a_k b_k over four interleaved partial sums (so it vectorises), added in
/// a fixed order: the same bits on every run.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// How the wake enters a solve.
enum WakeMode<'a> {
    /// A semi-infinite straight wake of constant doublet strength along `dir`.
    Steady { dir: Vector2<f64> },
    /// A shed sheet from the trailing edge to `shed`, then the free wake.
    Unsteady {
        flow: &'a Flow,
        shed: Vector2<f64>,
        dt: f64,
    },
}

/// The ambient current of a solve: its velocity now and its rate since the
/// last committed step (m/s, m/s²; inertial frame).
#[derive(Clone, Copy)]
struct Ambient {
    velocity: Vector2<f64>,
    rate: Vector2<f64>,
}

impl FlowSolver {
    /// A solver with empty buffers; they are sized on the first solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// A solver for a rigid body, `body` being it in its own frame (any fixed
    /// placement). The doublet and source influence matrices depend only on
    /// the relative geometry of the panels, which a rigid motion keeps, so
    /// they are built and the doublet matrix factorised once, here; every
    /// solve then costs O(N²) for the body instead of N² logarithms and
    /// arctangents and an O(N³) factorisation; K = D⁻¹S and D⁻¹ are kept
    /// too, so a solve is dot products of their rows with its right-hand
    /// sides, with no triangular solve. `body` is checked not to intersect
    /// itself here; each solve checks only that its body is a rigid motion of
    /// `body` (to 1e-10 of its size) and fails with [`HydroError::Invalid`]
    /// otherwise. The results differ from
    /// [`FlowSolver::new`]'s at round-off: the matrices are those of `body`,
    /// not of the moved copy.
    pub fn for_rigid_body(body: &BodyGeometry) -> Result<Self, HydroError> {
        check::ensure(
            body.n_panels() >= MIN_PANELS,
            "panels",
            body.n_panels(),
            format!("must be at least {MIN_PANELS}"),
        )?;
        if let Some((a, b)) = crossing_panels(body) {
            return Err(crossing_error(a, b));
        }
        let mut solver = Self::default();
        solver.assemble(body)?;
        let n = body.n_panels();
        solver.rigid = Some(RigidBody::new(&body.nodes, &solver.lu, &solver.src, n));
        Ok(solver)
    }

    /// Solves the flow about `geom` (the body a time `dt` after the state in
    /// `flow`), moving with generalised velocities `qdot`. Does not mutate `flow`,
    /// so it may be called several times per step; [`FlowSolver::advance`]
    /// commits one solution.
    ///
    /// The wake enters at its Heun-predicted positions x + Δt u. On the first
    /// step (no history in `flow`) the fluid is taken to have been at rest: the
    /// circulatory potential rises from zero within the step and the unit
    /// potentials have no history (their rate is zero); the Q̈ part of a start is
    /// the caller's (Q̈ = Q̇/Δt for an impulsive start).
    pub fn solve(
        &mut self,
        flow: &Flow,
        geom: &BodyGeometry,
        qdot: &[f64],
        dt: f64,
    ) -> Result<FlowSolution, HydroError> {
        self.solve_in_current(flow, geom, qdot, dt, Vector2::zeros())
    }

    /// [`FlowSolver::solve`] in a uniform ambient current: the fluid far from
    /// the body moves with `current` (m/s, inertial frame) at the time of the
    /// solve. The body sees the relative flow (σ = n·(v_s − U)), the element
    /// shed over the step lies along the trailing edge's path through the
    /// water, and the pressure holds the current's acceleration: with
    /// a = (U − U_prev)/Δt, U_prev the current of the last committed step, the
    /// ambient pressure gradient −ρa and the rate of the current's potential
    /// about the body give the Froude–Krylov and added-mass force
    /// (ρA + M_a) a on a body held still. On the first step the current is
    /// taken to have been steady (no rate), its flow about the body
    /// established. The potentials are the perturbation of the current: the
    /// fluid velocity is U + ∇φ.
    pub fn solve_in_current(
        &mut self,
        flow: &Flow,
        geom: &BodyGeometry,
        qdot: &[f64],
        dt: f64,
        current: Vector2<f64>,
    ) -> Result<FlowSolution, HydroError> {
        let mut sol = FlowSolution::default();
        self.solve_in_current_into(flow, geom, qdot, dt, current, &mut sol)?;
        Ok(sol)
    }

    /// [`FlowSolver::solve_in_current`] into `sol`, reusing its vectors and
    /// matrices: once `sol` holds a solution of this body's size, a solve of a
    /// deforming body allocates nothing in the solver (a time loop keeps one
    /// solution per stage and refills it). The bits are those of
    /// `solve_in_current`. On an error `sol` is left partly written.
    pub fn solve_in_current_into(
        &mut self,
        flow: &Flow,
        geom: &BodyGeometry,
        qdot: &[f64],
        dt: f64,
        current: Vector2<f64>,
        sol: &mut FlowSolution,
    ) -> Result<(), HydroError> {
        check::positive("dt", dt)?;
        check::finite("current.x", current.x)?;
        check::finite("current.y", current.y)?;
        self.check_inputs(flow.params(), geom, qdot)?;
        if let Some(prev) = flow.previous() {
            if prev.unit_potentials.shape() != (geom.n_panels(), geom.n_coords()) {
                return Err(InvalidParameter::new(
                    "geom",
                    format!(
                        "{} panels, {} coordinates",
                        geom.n_panels(),
                        geom.n_coords()
                    ),
                    format!(
                        "must keep the {} panels and {} coordinates of the previous step",
                        prev.unit_potentials.nrows(),
                        prev.unit_potentials.ncols()
                    ),
                )
                .into());
            }
        }
        let te = geom.nodes[0];
        // Where the water that touched the trailing edge at the last step is
        // now: the trailing edge's path through the water.
        let (te_prev, rate) = match flow.previous() {
            Some(p) => (
                p.te + 0.5 * dt * (p.current + current),
                (current - p.current) / dt,
            ),
            None => (
                te - dt * (node_velocity(geom, 0, qdot) - current),
                Vector2::zeros(),
            ),
        };
        let shed = shed_point(geom, te, te_prev, flow.params().shed_fraction);
        self.wake.predict(flow, dt, geom);
        let ambient = Ambient {
            velocity: current,
            rate,
        };
        self.run(
            flow.params(),
            geom,
            qdot,
            WakeMode::Unsteady { flow, shed, dt },
            ambient,
            sol,
        )
    }

    /// Steady flow about `geom` moving with constant `qdot` (a translation;
    /// rotation rates are allowed but the wake is straight), with a straight
    /// semi-infinite wake leaving the trailing edge opposite to its velocity.
    /// ∂φ/∂t = 0 in the body frame. The result cannot be committed.
    pub fn solve_steady(
        &mut self,
        params: &FlowParams,
        geom: &BodyGeometry,
        qdot: &[f64],
    ) -> Result<FlowSolution, HydroError> {
        params.validate()?;
        self.check_inputs(params, geom, qdot)?;
        let v = node_velocity(geom, 0, qdot);
        if v.norm().is_nan() || v.norm() == 0.0 {
            return Err(InvalidParameter::new(
                "qdot",
                "a trailing edge at rest",
                "a steady solution needs a moving trailing edge",
            )
            .into());
        }
        self.wake.clear_prediction();
        let still = Ambient {
            velocity: Vector2::zeros(),
            rate: Vector2::zeros(),
        };
        let mut sol = FlowSolution::default();
        self.run(
            params,
            geom,
            qdot,
            WakeMode::Steady { dir: -v / v.norm() },
            still,
            &mut sol,
        )?;
        Ok(sol)
    }

    fn run(
        &mut self,
        params: &FlowParams,
        geom: &BodyGeometry,
        qdot: &[f64],
        mode: WakeMode<'_>,
        ambient: Ambient,
        out: &mut FlowSolution,
    ) -> Result<(), HydroError> {
        let current = ambient.velocity;
        let n = geom.n_panels();
        let nq = geom.n_coords();
        let rho = params.density;
        self.assemble(geom)?;

        // n·J and the source strengths σ = n·v_s.
        self.normal_jac.resize(n * nq, 0.0);
        let rows = geom.normals.iter().zip(&geom.jacobian);
        for (out, (normal, jac)) in self.normal_jac.chunks_exact_mut(nq).zip(rows) {
            for (v, j) in out.iter_mut().zip(jac) {
                *v = normal.dot(j);
            }
        }
        // σ = n·(v_s − U): the body sees the flow relative to the current.
        let sigma = &mut out.source_strength;
        sigma.clear();
        sigma.extend(
            self.normal_jac
                .chunks_exact(nq)
                .zip(&geom.normals)
                .map(|(nj, normal)| {
                    let v: f64 = nj.iter().zip(qdot).map(|(a, q)| a * q).sum();
                    v - normal.dot(&current)
                }),
        );
        let sigma = &out.source_strength[..];

        // Kirchhoff potentials: D Φ_j = −S (n·J_j), no circulation, no wake;
        // the right-hand sides −S (n·J) as one n × nq block (the columns in
        // the inner loop), solved below with the flow's two and the
        // translation potentials φ_X, φ_Y (D φ_X = −S n_x) the current needs,
        // where they are not Kirchhoff problems already ([`Columns`]). With
        // the flow's −S σ, all are one product −S·[n·J | σ | n_x, n_y] in the
        // block's layout (the Kutta column, last, is written below), each
        // entry the sum over k in order from −0.0, as one `Iterator::sum` each.
        let cols = Columns::new(&self.normal_jac, &geom.normals, nq);
        let w = cols.w;
        // Every entry of `block` is written below, on either path.
        self.block.resize(n * w, 0.0);
        let rigid = self.rigid.is_some();
        self.rhs.clear();
        if rigid {
            // The body's part, −K σ, comes with the unit potentials below.
            self.rhs.resize(n, 0.0);
        } else {
            let wb = cols.kutta;
            self.body_rhs.clear();
            for (k, nj) in self.normal_jac.chunks_exact(nq).enumerate() {
                let normal = geom.normals[k];
                self.body_rhs.extend_from_slice(nj);
                self.body_rhs.push(sigma[k]);
                if cols.own_x {
                    self.body_rhs.push(normal.x);
                }
                if cols.own_y {
                    self.body_rhs.push(normal.y);
                }
            }
            for (s_i, out) in self.src.chunks_exact(n).zip(self.block.chunks_exact_mut(w)) {
                let out = &mut out[..wb];
                row_times_block(s_i, &self.body_rhs, wb, out);
                for v in out.iter_mut() {
                    *v = -*v;
                }
                self.rhs.push(out[cols.flow]);
            }
        }

        // Right-hand side −S σ − (free-wake potential), and the Kutta column:
        // the potential of the unit wake doublet at the trailing edge.
        let te = geom.nodes[0];
        self.kutta.clear();
        let (shed, dt, n_wake) = match &mode {
            WakeMode::Steady { dir } => {
                for cp in &geom.control_points {
                    let a = cp - te;
                    let b = -dir;
                    self.kutta.push(INV_2PI * cross(&a, &b).atan2(a.dot(&b)));
                }
                (te, 0.0, 0)
            }
            WakeMode::Unsteady { flow, shed, dt } => {
                // The element shed over this step: a doublet panel from the
                // trailing edge (μ_w, unknown) falling linearly to the wake's
                // total at its far end, i.e. a uniform vortex sheet.
                let mu_far = flow.wake_circulation();
                for (cp, r) in geom.control_points.iter().zip(&mut self.rhs) {
                    let (pa, pb) = linear_doublet_potential(&te, shed, cp);
                    self.kutta.push(pa);
                    *r -= mu_far * pb;
                }
                self.wake
                    .subtract_potential(flow, *shed, &geom.control_points, &mut self.rhs);
                self.wake.unwrap_crossings(flow, *shed, geom, &mut self.rhs);
                (te + 0.5 * (shed - te), *dt, flow.n_wake())
            }
        };

        // Sherman–Morrison on the one factorisation: (D + c eᵀ) μ = r with
        // eᵀμ = μ_upper − μ_lower = μ_N−1 − μ_0 (Morino's Kutta condition).
        match &self.rigid {
            Some(rigid) => rigid.solve(
                geom,
                &cols,
                &self.normal_jac,
                sigma,
                &self.rhs,
                &self.kutta,
                &mut self.block,
                &mut self.acc,
            ),
            None => {
                for i in 0..n {
                    self.block[i * w + cols.flow] = self.rhs[i];
                    self.block[i * w + cols.kutta] = self.kutta[i];
                }
                self.lu.solve_block(&mut self.block, w, &mut self.acc);
            }
        }
        let block = &self.block;
        let unit = &mut out.unit_potentials;
        sized_matrix(unit, n, nq);
        // The block's rows read in order, each entry stored down its column
        // of the column-major unit potentials.
        let u = &mut unit.as_mut_slice()[..n * nq];
        for (i, row) in block.chunks_exact(w).enumerate() {
            for (j, v) in row[..nq].iter().enumerate() {
                u[j * n + i] = *v;
            }
        }
        let unit = &out.unit_potentials;
        // The current's potential about the body, φ_U = −U·(φ_X, φ_Y).
        let current_potential = &mut out.current_potential;
        current_potential.clear();
        for (i, row) in block.chunks_exact(w).enumerate() {
            self.rhs[i] = row[cols.flow];
            self.kutta[i] = row[cols.kutta];
            current_potential.push(-(current.x * row[cols.phi_x] + current.y * row[cols.phi_y]));
        }
        let current_potential = &out.current_potential[..];
        // Row i of the unit potentials, contiguous.
        let unit_row = |i: usize| &block[i * w..i * w + nq];
        let e_y = self.rhs[n - 1] - self.rhs[0];
        let e_z = self.kutta[n - 1] - self.kutta[0];
        let denom = 1.0 + e_z;
        if denom.is_nan() || denom.abs() <= 1e-12 {
            return Err(HydroError::Singular(
                "the Kutta condition is degenerate for this trailing edge".into(),
            ));
        }
        let factor = e_y / denom;
        let mu = &mut out.potential;
        mu.clear();
        mu.extend(
            self.rhs
                .iter()
                .zip(&self.kutta)
                .map(|(y, z)| y - z * factor),
        );
        let mu = &out.potential[..];
        let wake_doublet = mu[n - 1] - mu[0];
        let gamma_bound = -wake_doublet;
        let shed_gamma = match &mode {
            WakeMode::Steady { .. } => 0.0,
            WakeMode::Unsteady { flow, .. } => wake_doublet - flow.wake_circulation(),
        };

        // Circulatory potential (neither the body's motion nor the current's)
        // and the surface velocity of the fluid.
        let circ = &mut out.circulatory_potential;
        circ.clear();
        circ.extend((0..n).map(|i| {
            let motion: f64 = unit_row(i).iter().zip(qdot).map(|(u, q)| u * q).sum();
            mu[i] - motion - current_potential[i]
        }));
        let circ = &out.circulatory_potential[..];
        let fluid = &mut out.fluid_velocity;
        fluid.clear();
        fluid.extend((0..n).map(|i| {
            let dmu = surface_derivative(&self.arc, mu, i);
            dmu * geom.tangents[i] + sigma[i] * geom.normals[i]
        }));
        let fluid = &out.fluid_velocity[..];
        let vs = &mut out.surface_velocity;
        vs.clear();
        vs.extend((0..n).map(|k| geom.control_point_velocity(k, qdot)));
        let vs = &out.surface_velocity[..];

        // dφ/dt following each control point, without the Σ Q̈_j φ_j part.
        let dphi = &mut self.dphi;
        dphi.clear();
        match &mode {
            WakeMode::Steady { .. } => dphi.resize(n, 0.0),
            WakeMode::Unsteady { flow, dt, .. } => match flow.previous() {
                Some(prev) => dphi.extend((0..n).map(|i| {
                    // Row i of the previous unit potentials (column-major).
                    let prev_row = prev.unit_potentials.as_slice()[i..].iter().step_by(n);
                    let geo: f64 = unit_row(i)
                        .iter()
                        .zip(qdot)
                        .zip(prev_row)
                        .map(|((u, q), p)| q * (u - p))
                        .sum();
                    let old = prev.current_potential.get(i).copied().unwrap_or(0.0);
                    let cur = current_potential[i] - old;
                    (geo + cur + circ[i] - prev.circulatory[i]) / dt
                })),
                // From rest: the unit potentials had no history to change from,
                // the current's flow is established (steady so far), the
                // circulatory potential rises from zero.
                None => dphi.extend(circ.iter().map(|c| c / dt)),
            },
        }
        let dphi = &self.dphi[..];
        // p/ρ = −a·(x − x̄) − dφ/dt + (v_s − U)·∇φ − ½|∇φ|²: the first term is
        // the ambient pressure of an accelerating current (−ρa its gradient;
        // its reference, p = 0, the mean control point x̄, so that it moves
        // with the body as the still-water gauge p∞ = 0 does).
        let centre = geom.mean_control_point();
        let pressure_rest = &mut out.pressure_rest;
        pressure_rest.clear();
        pressure_rest.extend((0..n).map(|i| {
            let g = fluid[i];
            let ambient_rate = ambient.rate.dot(&(geom.control_points[i] - centre));
            -rho * (dphi[i] + ambient_rate - (vs[i] - current).dot(&g) + 0.5 * g.norm_squared())
        }));
        let pressure_rest = &out.pressure_rest[..];

        // Added mass M_jk = −ρ Σ_i φ_j,i (n·J_k)_i l_i, then symmetrised.
        // Summed over i in order for every entry, as one sum each would be:
        // row j is the column sums of n·J weighted by φ_j,i l_i (the unit
        // potentials' column j, contiguous in the column-major `unit`).
        self.mass.resize(nq * nq, 0.0);
        let unit_columns = unit.as_slice().chunks_exact(n);
        for (row, phi) in self.mass.chunks_exact_mut(nq).zip(unit_columns) {
            let coef = phi.iter().zip(&geom.lengths).map(|(u, l)| (*u, *l));
            blocked_sums(coef, &self.normal_jac, nq, row, |(u, l), v| u * v * l);
        }
        // M and its transpose, both read from the same sums (M's entry (j, k)
        // is sum j·nq + k), in matrices kept between solves.
        for m in [&mut self.m, &mut self.m_t, &mut self.m_diff] {
            sized_matrix(m, nq, nq);
        }
        // Mᵀ's column-major storage is −ρ times the sums in their own
        // (row-major) order; M's is its transpose, copied from it.
        for (v_t, sum) in self.m_t.as_mut_slice().iter_mut().zip(&self.mass) {
            *v_t = -rho * sum;
        }
        let m_t = self.m_t.as_slice();
        for (c, col) in self.m.as_mut_slice().chunks_exact_mut(nq).enumerate() {
            for (v, v_t) in col.iter_mut().zip(m_t[c..].iter().step_by(nq)) {
                *v = *v_t;
            }
        }
        let (m, m_t) = (&self.m, &self.m_t);
        let norm = m.norm();
        let asym = if norm > 0.0 {
            let diff = self.m_diff.as_mut_slice().iter_mut();
            for (d, (a, b)) in diff.zip(m.as_slice().iter().zip(m_t.as_slice())) {
                *d = a - b;
            }
            self.m_diff.norm() / norm
        } else {
            0.0
        };
        // 0.5 (M + Mᵀ), entry by entry.
        let added_mass = &mut out.added_mass;
        sized_matrix(added_mass, nq, nq);
        let sums = m.as_slice().iter().zip(m_t.as_slice());
        for (o, (a, b)) in added_mass.as_mut_slice().iter_mut().zip(sums) {
            *o = 0.5 * (a + b);
        }
        // F_j = −Σ_k p_k l_k (n·J)_kj, summed over k in order.
        let coef = pressure_rest
            .iter()
            .zip(&geom.lengths)
            .map(|(p, l)| (*p, *l));
        self.load.resize(nq, 0.0);
        blocked_sums(coef, &self.normal_jac, nq, &mut self.load, |(p, l), v| {
            p * l * v
        });
        let load_rest = &mut out.load_rest;
        sized(load_rest, nq);
        for (o, f) in load_rest.iter_mut().zip(&self.load) {
            *o = -f;
        }

        if mu.iter().chain(pressure_rest).any(|v| !v.is_finite()) {
            return Err(HydroError::NonFinite {
                what: "surface potential or pressure",
            });
        }
        out.gamma_bound = gamma_bound;
        out.shed_gamma = shed_gamma;
        out.shed_position = shed;
        out.wake_doublet = wake_doublet;
        out.added_mass_asymmetry = asym;
        out.current = current;
        out.density = rho;
        out.dt = dt;
        out.n_wake = n_wake;
        out.steady = matches!(mode, WakeMode::Steady { .. });
        Ok(())
    }

    /// Builds the doublet (factorised) and source influence matrices and the
    /// arc length of every control point.
    fn assemble(&mut self, geom: &BodyGeometry) -> Result<(), HydroError> {
        if let Some(rigid) = &self.rigid {
            return check_rigid_motion(&rigid.nodes, &geom.nodes);
        }
        let n = geom.n_panels();
        let nodes = &geom.nodes;
        // The nodes and the panel frames as arrays, once per body rather than
        // once per entry.
        self.node_x.clear();
        self.node_x.extend(nodes.iter().map(|p| p.x));
        self.node_y.clear();
        self.node_y.extend(nodes.iter().map(|p| p.y));
        self.panel_l.clear();
        self.panel_tx.clear();
        self.panel_ty.clear();
        for w in nodes.windows(2) {
            let frame = PanelFrame::new(&w[0], &w[1]);
            let t = frame.tangent();
            self.panel_l.push(frame.length());
            self.panel_tx.push(t.x);
            self.panel_ty.push(t.y);
        }
        for row in [
            &mut self.row_dx,
            &mut self.row_dy,
            &mut self.row_rs,
            &mut self.row_ln,
        ] {
            row.resize(n + 1, 0.0);
        }
        for row in [&mut self.row_cross, &mut self.row_dot, &mut self.row_beta] {
            row.resize(n, 0.0);
        }
        // Every entry of both matrices is written below.
        let doublet = self.lu.matrix_mut(n);
        self.src.resize(n * n, 0.0);
        let rows = doublet
            .chunks_exact_mut(n)
            .zip(self.src.chunks_exact_mut(n));
        for (i, (cp, (d_row, s_row))) in geom.control_points.iter().zip(rows).enumerate() {
            // x − node_k and |x − node_k|² (as nalgebra's norm_squared), and
            // the logarithm, shared by the two panels meeting at node k: N + 1
            // logarithms a row instead of 2N. The logarithms and the
            // arctangents are the lane kernels' (within 2 ulp and 2e-15 of the
            // library's; no library call); each pass is a loop over the row's
            // arrays of its own, so that it vectorises.
            let (x, y) = (cp.x, cp.y);
            let nodes_xy = self.node_x.iter().zip(&self.node_y);
            let diffs = self.row_dx.iter_mut().zip(&mut self.row_dy);
            for ((dx, dy), (rs, (px, py))) in diffs.zip(self.row_rs.iter_mut().zip(nodes_xy)) {
                (*dx, *dy) = (x - px, y - py);
                *rs = *dx * *dx + *dy * *dy;
            }
            for (ln, &rs) in self.row_ln.iter_mut().zip(&self.row_rs) {
                let v = fast_ln(rs.max(f64::MIN_POSITIVE));
                *ln = if rs > 0.0 { v } else { 0.0 };
            }
            // (x − a) × (x − b) and (x − a)·(x − b) of each panel a → b.
            let (dx, dy) = (&self.row_dx[..], &self.row_dy[..]);
            let ends = dx.windows(2).zip(dy.windows(2));
            let out = self.row_cross.iter_mut().zip(&mut self.row_dot);
            for ((c, d), (ex, ey)) in out.zip(ends) {
                *c = ex[0] * ey[1] - ey[0] * ex[1];
                *d = ex[0] * ex[1] + ey[0] * ey[1];
            }
            for (b, (&c, &d)) in self
                .row_beta
                .iter_mut()
                .zip(self.row_cross.iter().zip(&self.row_dot))
            {
                *b = fast_atan2(c, d);
            }
            let (rs, ln) = (&self.row_rs[..n + 1], &self.row_ln[..n + 1]);
            let (dx, dy, beta) = (&dx[..n], &dy[..n], &self.row_beta[..n]);
            let (l, tx, ty) = (&self.panel_l[..n], &self.panel_tx[..n], &self.panel_ty[..n]);
            for k in 0..n {
                d_row[k] = INV_2PI * beta[k];
                s_row[k] = source_entry(
                    l[k],
                    (tx[k], ty[k]),
                    (dx[k], dy[k]),
                    beta[k],
                    (rs[k], ln[k]),
                    (rs[k + 1], ln[k + 1]),
                );
            }
            // The control point sits just inside the body: the doublet's own
            // panel contributes −1/2 there.
            d_row[i] = -0.5;
        }
        self.lu.factor().map_err(|k| {
            HydroError::Singular(format!(
                "zero pivot at panel {k}: the body is degenerate or intersects itself"
            ))
        })?;
        self.arc.clear();
        let mut s = 0.5 * geom.lengths[0];
        self.arc.push(s);
        for k in 1..n {
            s += 0.5 * (geom.lengths[k - 1] + geom.lengths[k]);
            self.arc.push(s);
        }
        Ok(())
    }
}

/// Checks that `nodes` are a rigid motion of `local` (same count; every node
/// within 1e-10 of the body's size of `local` turned and moved so that its
/// trailing edge and its leading-edge node land on those of `nodes`).
fn check_rigid_motion(local: &[Vector2<f64>], nodes: &[Vector2<f64>]) -> Result<(), HydroError> {
    let moved = || {
        HydroError::from(InvalidParameter::new(
            "geom",
            "a body that is not a rigid motion of the solver's rigid body",
            "a solver built by FlowSolver::for_rigid_body solves only that body, moved rigidly",
        ))
    };
    if local.len() != nodes.len() {
        return Err(moved());
    }
    let mid = local.len() / 2;
    let (u, v) = (local[mid] - local[0], nodes[mid] - nodes[0]);
    let size = u.norm();
    let scale = size * v.norm();
    if !(scale > 0.0) {
        return Err(moved());
    }
    let (c, s) = (u.dot(&v) / scale, cross(&u, &v) / scale);
    let tol = 1e-10 * size;
    let congruent = local.iter().zip(nodes).all(|(b, p)| {
        let r = b - local[0];
        let turned = Vector2::new(c * r.x - s * r.y, s * r.x + c * r.y);
        (p - nodes[0] - turned).norm() <= tol
    });
    if congruent {
        Ok(())
    } else {
        Err(moved())
    }
}

/// Velocity of node k for generalised velocities `qdot`.
pub(crate) fn node_velocity(geom: &BodyGeometry, k: usize, qdot: &[f64]) -> Vector2<f64> {
    geom.node_jacobian[k]
        .iter()
        .zip(qdot)
        .map(|(j, v)| j * *v)
        .sum()
}

impl FlowSolver {
    /// [`check_inputs`], and for a rigid body that `geom` is a rigid motion
    /// of it, which cannot cross itself as the body was checked not to.
    fn check_inputs(
        &self,
        params: &FlowParams,
        geom: &BodyGeometry,
        qdot: &[f64],
    ) -> Result<(), HydroError> {
        match &self.rigid {
            Some(rigid) => {
                check_inputs(params, geom, qdot, false)?;
                check_rigid_motion(&rigid.nodes, &geom.nodes)
            }
            // A skin builder's body was checked for crossings when built.
            None => check_inputs(params, geom, qdot, !geom.checked_simple()),
        }
    }
}

fn crossing_error(a: usize, b: usize) -> HydroError {
    InvalidParameter::new(
        "geom",
        format!("panels {a} and {b} cross"),
        "the body surface must not intersect itself",
    )
    .into()
}

/// The checks of every solve's inputs; `crossing`: also that the body does
/// not intersect itself (O(N²)).
fn check_inputs(
    params: &FlowParams,
    geom: &BodyGeometry,
    qdot: &[f64],
    crossing: bool,
) -> Result<(), HydroError> {
    params.validate()?;
    let n = geom.n_panels();
    if n < MIN_PANELS {
        return Err(
            InvalidParameter::new("panels", n, format!("must be at least {MIN_PANELS}")).into(),
        );
    }
    if geom.jacobian.len() != n || geom.jacobian.iter().any(|r| r.len() != geom.n_coords()) {
        return Err(InvalidParameter::new(
            "geom",
            "inconsistent Jacobian",
            "one row of nQ entries per control point",
        )
        .into());
    }
    if qdot.len() != geom.n_coords() {
        return Err(InvalidParameter::new(
            "qdot",
            format!("{} entries", qdot.len()),
            format!(
                "must have one per generalised coordinate ({})",
                geom.n_coords()
            ),
        )
        .into());
    }
    check::finite_slice("qdot", qdot)?;
    if crossing {
        if let Some((a, b)) = crossing_panels(geom) {
            return Err(crossing_error(a, b));
        }
    }
    Ok(())
}

/// The first pair of non-adjacent panels that cross, if any (O(N²), small
/// against the influence matrices).
fn crossing_panels(geom: &BodyGeometry) -> Option<(usize, usize)> {
    let n = geom.n_panels();
    let p = &geom.nodes;
    let orient = |a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>| cross(&(b - a), &(c - a));
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (a, b, c, d) = (&p[i], &p[i + 1], &p[j], &p[j + 1]);
            let (d1, d2) = (orient(a, b, c), orient(a, b, d));
            let (d3, d4) = (orient(c, d, a), orient(c, d, b));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return Some((i, j));
            }
        }
    }
    None
}

/// The far end of the element shed over the last step: a fraction of the way
/// from the trailing edge back along its path; along the trailing-edge bisector
/// when the trailing edge has not moved. The element's vorticity is committed
/// as one vortex at its midpoint.
fn shed_point(
    geom: &BodyGeometry,
    te: Vector2<f64>,
    te_prev: Vector2<f64>,
    fraction: f64,
) -> Vector2<f64> {
    let n = geom.n_panels();
    let d = te_prev - te;
    let scale = geom.lengths[0].min(geom.lengths[n - 1]);
    if d.norm() > 1e-6 * scale {
        te + fraction * d
    } else {
        let b = geom.tangents[n - 1] - geom.tangents[0];
        let b = if b.norm() > 0.0 {
            b / b.norm()
        } else {
            geom.normals[0]
        };
        te + 0.5 * scale * b
    }
}

/// dμ/ds at control point i by the three-point formula on the arc lengths,
/// one-sided at the two trailing-edge panels (μ jumps across the trailing edge).
fn surface_derivative(s: &[f64], f: &[f64], i: usize) -> f64 {
    let n = f.len();
    if i == 0 {
        let (h1, h2) = (s[1] - s[0], s[2] - s[1]);
        -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * f[0] + (h1 + h2) / (h1 * h2) * f[1]
            - h1 / (h2 * (h1 + h2)) * f[2]
    } else if i == n - 1 {
        let (h1, h2) = (s[n - 2] - s[n - 3], s[n - 1] - s[n - 2]);
        h2 / (h1 * (h1 + h2)) * f[n - 3] - (h1 + h2) / (h1 * h2) * f[n - 2]
            + (h1 + 2.0 * h2) / (h2 * (h1 + h2)) * f[n - 1]
    } else {
        let (h1, h2) = (s[i] - s[i - 1], s[i + 1] - s[i]);
        -h2 / (h1 * (h1 + h2)) * f[i - 1]
            + (h2 - h1) / (h1 * h2) * f[i]
            + h1 / (h2 * (h1 + h2)) * f[i + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RigidShape;

    /// φ_X and φ_Y read from the Kirchhoff columns of the coordinates that
    /// translate the body (n·J_j = n_x bit for bit) are the bits of their
    /// own solves: a copy of the body with every Jacobian entry doubled has
    /// no such column, so it solves φ_X, φ_Y on their own, and its current
    /// potential (−U·(φ_X, φ_Y)) and surface potential must be the shared
    /// body's, bit for bit, and its unit potentials exactly twice the shared
    /// body's (a factor of two commutes with every rounding). On a deforming
    /// and on a rigid body's solver.
    #[test]
    fn shared_translation_columns_give_the_bits_of_their_own_solves() {
        let shape = RigidShape::ellipse(0.5, 0.08, 40).unwrap();
        let geom = shape.geometry(&[0.1, -0.05, 0.2]).unwrap();
        let mut doubled = geom.clone();
        for row in doubled
            .jacobian
            .iter_mut()
            .chain(&mut doubled.node_jacobian)
        {
            for j in row.iter_mut() {
                *j *= 2.0;
            }
        }
        let n = geom.n_panels();
        let column = |g: &BodyGeometry| {
            let nj: Vec<f64> = (0..n)
                .flat_map(|k| g.jacobian[k].iter().map(move |j| g.normals[k].dot(j)))
                .collect();
            let c = Columns::new(&nj, &g.normals, 3);
            (c.own_x, c.own_y, c.w)
        };
        assert_eq!(column(&geom), (false, false, 5));
        assert_eq!(column(&doubled), (true, true, 7));
        let flow = Flow::new(FlowParams::default()).unwrap();
        let current = Vector2::new(0.3, -0.2);
        let qdot = [0.0; 3];
        for rigid in [false, true] {
            let solver = || match rigid {
                true => FlowSolver::for_rigid_body(&geom).unwrap(),
                false => FlowSolver::new(),
            };
            let solve = |g: &BodyGeometry| {
                solver()
                    .solve_in_current(&flow, g, &qdot, 0.01, current)
                    .unwrap()
            };
            let (a, b) = (solve(&geom), solve(&doubled));
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert!(a.current_potential.iter().any(|v| *v != 0.0));
            assert_eq!(bits(&a.current_potential), bits(&b.current_potential));
            assert_eq!(bits(&a.potential), bits(&b.potential));
            let twice: Vec<f64> = a.unit_potentials.iter().map(|v| 2.0 * v).collect();
            assert_eq!(bits(&twice), bits(b.unit_potentials.as_slice()));
        }
    }

    #[test]
    fn surface_derivative_is_exact_for_quadratics() {
        let s = [0.1, 0.3, 0.7, 1.2, 1.3];
        let f: Vec<f64> = s.iter().map(|x| 2.0 * x * x - x + 3.0).collect();
        for i in 0..s.len() {
            let d = surface_derivative(&s, &f, i);
            assert!((d - (4.0 * s[i] - 1.0)).abs() < 1e-12, "{i}: {d}");
        }
    }
}
