//! The coupled step (see [`super::Simulation`] for the scheme) and the buffers
//! it reuses from step to step.

use nalgebra::{DMatrix, DVector, Vector2};

use super::drive::Prescribed;
use super::extrapolation::{extrapolate_into, CommittedLoads};
use super::stage::{accelerations, friction_at, Context, StageFluid};
use super::state::State;
use super::{CouplingError, SimConfig};
use crate::body::Vehicle;
use crate::buffer::sized;
use crate::dynamics::{
    impose_rates, DynamicsError, HybridSolution, Integrator, PlanarModel, Stage, StepBuffers,
    Workspace,
};
use crate::geometry::{BodyGeometry, GeometryError, SkinBuilder, SkinParams, N_ACTUATED, N_BASE};
use crate::hydro::{FlowSolution, FlowSolver, HydroError, Loads};

/// Scratch space of the time loop.
#[derive(Default)]
pub(super) struct Work(Option<Buffers>);

pub(super) struct Buffers {
    pub model: PlanarModel,
    pub ws: Workspace,
    pub skin: SkinBuilder,
    pub solver: FlowSolver,
    /// The body and its flow at the current time (not yet committed).
    pub current: Option<Current>,
    /// The last committed step's body and flow, kept as the buffers the next
    /// state's are built into, and the integrator stages' body and flow:
    /// refilled in place, so a step allocates no body and no solution.
    spare: Option<Current>,
    stage_body: Current,
    /// The integrator's vectors, the last stage's acceleration and a
    /// stage's hybrid solution, external force and relative surface
    /// velocities (`stage::accelerations`), kept between steps.
    step: StepBuffers,
    qdd_next: DVector<f64>,
    pub hybrid: HybridSolution,
    pub f_ext: DVector<f64>,
    pub relative: Vec<Vector2<f64>>,
    /// The outputs' pressure, link centres and loads (`outputs::compute`).
    pub pressure: Vec<f64>,
    pub link_points: Vec<Vector2<f64>>,
    pub loads: Loads,
    /// The extrapolated midpoint's record of the solve being committed (the
    /// state keeps the last one), and its stage's load and added mass.
    record: Option<CommittedLoads>,
    stage_load: DVector<f64>,
    stage_mass: DMatrix<f64>,
    /// Skin builds (each with its Jacobian) and flow solves since the
    /// buffers were made: the cost model of a step, checked by the tests.
    pub counts: WorkCounts,
}

/// How often the time loop built the skin and solved the flow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct WorkCounts {
    pub skin_builds: u64,
    pub flow_solves: u64,
}

/// The body at one instant and the flow about it (`None` in vacuum).
#[derive(Default)]
pub(super) struct Current {
    pub geom: BodyGeometry,
    pub sol: Option<FlowSolution>,
}

impl Work {
    /// Builds the buffers and solves the flow about the current state if needed.
    pub fn ensure_current(
        &mut self,
        config: &SimConfig,
        vehicle: &Vehicle,
        state: &State,
    ) -> Result<(), CouplingError> {
        if self.0.is_none() {
            let model = vehicle.model();
            let skin = SkinBuilder::new(
                &vehicle.chain,
                &SkinParams {
                    panels: config.panels,
                    ..SkinParams::default()
                },
            )
            .map_err(|e| CouplingError::Setup(e.into()))?;
            self.0 = Some(Buffers {
                ws: Workspace::new(&model),
                model,
                skin,
                solver: FlowSolver::new(),
                current: None,
                spare: None,
                stage_body: Current::default(),
                step: StepBuffers::default(),
                qdd_next: DVector::zeros(0),
                hybrid: HybridSolution::default(),
                f_ext: DVector::zeros(0),
                relative: Vec::new(),
                pressure: Vec::new(),
                link_points: Vec::new(),
                loads: Loads::default(),
                record: None,
                stage_load: DVector::zeros(0),
                stage_mass: DMatrix::zeros(0, 0),
                counts: WorkCounts::default(),
            });
        }
        let buffers = self.0.as_mut().expect("built above");
        if buffers.current.is_none() {
            buffers.counts.skin_builds += 1;
            let mut body = buffers.spare.take().unwrap_or_default();
            buffers
                .skin
                .build_into(state.q.as_slice(), &mut body.geom)
                .map_err(|e| geometry_error(state.t, e))?;
            match &state.flow {
                Some(flow) => {
                    buffers.counts.flow_solves += 1;
                    let Current { geom, sol } = &mut body;
                    buffers
                        .solver
                        .solve_in_current_into(
                            flow,
                            geom,
                            state.qd.as_slice(),
                            state.flow_dt,
                            state.current.now,
                            sol.get_or_insert_with(FlowSolution::default),
                        )
                        .map_err(|e| hydro_error(state.t, e))?;
                }
                None => body.sol = None,
            }
            buffers.current = Some(body);
        }
        Ok(())
    }

    /// The body and its flow at the current state, when solved.
    pub fn current(&self) -> Option<&Current> {
        self.0.as_ref().and_then(|b| b.current.as_ref())
    }

    /// Skin builds and flow solves so far (zero before the buffers exist).
    #[cfg(test)]
    pub fn counts(&self) -> WorkCounts {
        self.0
            .as_ref()
            .map_or_else(WorkCounts::default, |b| b.counts)
    }

    /// The buffers and, taken out of them, the flow about the current state.
    /// Call after [`Work::ensure_current`].
    pub fn take_current(&mut self) -> (&mut Buffers, Current) {
        let buffers = self.0.as_mut().expect("ensure_current built the buffers");
        let current = buffers
            .current
            .take()
            .expect("ensure_current solved the flow");
        (buffers, current)
    }
}

impl Clone for Work {
    fn clone(&self) -> Self {
        Work(None)
    }
}

impl std::fmt::Debug for Work {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Work")
    }
}

/// Advances `state` by `dt` (finite, > 0): commits the current flow, integrates
/// the structure, imposes the prescribed spine at the end of the step and adds
/// the actuator energy at the torques `joint_torques` of the last outputs. The
/// flow about the new state is left for the caller to solve (the buffers hold
/// none after this).
pub(super) fn advance(
    config: &SimConfig,
    vehicle: &Vehicle,
    state: &mut State,
    work: &mut Work,
    joint_torques: &[f64; N_ACTUATED],
    dt: f64,
) -> Result<(), CouplingError> {
    let t = state.t;
    work.ensure_current(config, vehicle, state)?;
    let (buffers, current) = work.take_current();
    let ctx = Context {
        config,
        vehicle,
        drive: &state.drive,
        qdd_last: &state.qdd_last,
    };
    let record = committed_record(&ctx, buffers, state, &current)?;
    if let (Some(flow), Some(sol)) = (state.flow.as_mut(), current.sol.as_ref()) {
        buffers
            .solver
            .advance(flow, &current.geom, sol, state.flow_dt)
            .map_err(|e| hydro_error(t, e))?;
    }
    let flow = state.flow.as_ref();
    let ambient = state.current;
    // The last stage's acceleration, in a kept vector swapped into the state
    // at the end of the step.
    sized(&mut buffers.qdd_next, state.qdd_last.len());
    buffers.qdd_next.copy_from(&state.qdd_last);
    // The last step's acceleration (none before the first step).
    let prediction = (state.t > 0.0).then_some(&state.qdd_last);
    // The last two solves' records, when the stage may be extrapolated from them.
    let records = match (&state.committed, &record) {
        (Some(prev), Some(cur)) if prediction.is_some() => Some((prev, cur)),
        _ => None,
    };
    let (mut stage_load, mut stage_mass) = (
        std::mem::take(&mut buffers.stage_load),
        std::mem::take(&mut buffers.stage_mass),
    );
    let mut step = std::mem::take(&mut buffers.step);
    let stepped = config.integrator.step_predicted_into(
        t,
        dt,
        &state.q,
        &state.qd,
        prediction,
        &mut step,
        |stage: &Stage, qdd: &mut DVector<f64>| {
            check_finite(stage.t, stage.q, stage.qd)?;
            let tau = stage.t - t;
            let extrapolated = records.is_some_and(|(prev, cur)| {
                let qd = stage.qd.as_slice();
                extrapolate_into(prev, cur, stage.t, qd, &mut stage_load, &mut stage_mass)
            });
            // A stage after t solves the flow about its own body, in the
            // buffers' stage body, unless its loads were extrapolated; a
            // stage at t reuses the current one.
            let mut solved = None;
            if let Some(flow) = flow.filter(|_| tau > 1e-12 * dt && !extrapolated) {
                buffers.counts.skin_builds += 1;
                buffers.counts.flow_solves += 1;
                let mut body = std::mem::take(&mut buffers.stage_body);
                let Current { geom, sol } = &mut body;
                buffers
                    .skin
                    .build_into(stage.q.as_slice(), geom)
                    .map_err(|e| geometry_error(stage.t, e))?;
                buffers
                    .solver
                    .solve_in_current_into(
                        flow,
                        geom,
                        stage.qd.as_slice(),
                        tau,
                        ambient.at(tau / dt),
                        sol.get_or_insert_with(FlowSolution::default),
                    )
                    .map_err(|e| hydro_error(stage.t, e))?;
                solved = Some(body);
            }
            let fluid = match &solved {
                Some(body) => StageFluid::Solved(body),
                None if extrapolated => StageFluid::Extrapolated {
                    load: &stage_load,
                    added_mass: &stage_mass,
                },
                None => StageFluid::Solved(&current),
            };
            let result = accelerations(&ctx, buffers, stage, fluid);
            if let Some(body) = solved {
                buffers.stage_body = body;
            }
            result?;
            buffers.qdd_next.copy_from(&buffers.hybrid.qdd);
            qdd.copy_from(&buffers.hybrid.qdd);
            Ok::<_, CouplingError>(())
        },
    );
    buffers.stage_load = stage_load;
    buffers.stage_mass = stage_mass;
    stepped?;
    let StepBuffers { q, qd, .. } = &mut step;
    // Prescribed kinematics hold exactly at the end of the step.
    let a = N_BASE..N_BASE + N_ACTUATED;
    check_finite(t + dt, q, qd)?;
    // The spine's rates are imposed by an impulse that leaves the momentum of
    // the free coordinates unchanged, so imposing them does not push the body.
    if let Prescribed::Kinematics((qa, qda, _)) = state.drive.eval(
        t + dt,
        &q.as_slice()[a.clone()],
        &qd.as_slice()[a.clone()],
        config.servo_frequency,
    ) {
        // Likewise the angles, with the base shifted so the centre of mass stays.
        let before = vehicle.centre_of_mass(q.as_slice());
        q.as_mut_slice()[a.clone()].copy_from_slice(&qa);
        let shift = before - vehicle.centre_of_mass(q.as_slice());
        q[0] += shift.x;
        q[1] += shift.y;
        let rates: [(usize, f64); N_ACTUATED] = std::array::from_fn(|i| (N_BASE + i, qda[i]));
        impose_rates(
            &buffers.model,
            &mut buffers.ws,
            q.as_slice(),
            qd,
            &rates,
            None,
        )
        .map_err(|e| dynamics_error(t + dt, e))?;
    }
    let rates = &state.qd.as_slice()[N_BASE..N_BASE + N_ACTUATED];
    let actuator_power: f64 = joint_torques
        .iter()
        .zip(rates)
        .map(|(f, w)| (f * w).abs())
        .sum();
    state.energy += dt * actuator_power;
    // The committed body and flow become the buffers of the next state's.
    buffers.spare = Some(current);
    // The new state by swapping vectors: the old ones are the next step's buffers.
    std::mem::swap(&mut state.q, q);
    std::mem::swap(&mut state.qd, qd);
    std::mem::swap(&mut state.qdd_last, &mut buffers.qdd_next);
    buffers.step = step;
    state.t = t + dt;
    state.flow_dt = dt;
    state.current.now = state.current.next;
    // The committed solve's loads become the last record; a step whose solve
    // had no backward difference clears it.
    buffers.record = std::mem::replace(&mut state.committed, record);
    Ok(())
}

/// The extrapolated midpoint's record of the solve about `state` that the step
/// commits, if a backward difference stands behind it (module docs of
/// `extrapolation`); `None` for the other schemes and in vacuum.
fn committed_record(
    ctx: &Context,
    buffers: &mut Buffers,
    state: &State,
    current: &Current,
) -> Result<Option<CommittedLoads>, CouplingError> {
    let (Some(flow), Some(sol)) = (&state.flow, &current.sol) else {
        return Ok(None);
    };
    if ctx.config.integrator != Integrator::ExtrapolatedMidpoint {
        return Ok(None);
    }
    let now = Stage {
        t: state.t,
        q: &state.q,
        qd: &state.qd,
        implicit: None,
    };
    let friction = friction_at(ctx, buffers, &now, current)?;
    let friction = friction.as_ref().map(|(load, _)| load);
    let mut record = buffers.record.take().unwrap_or_default();
    let qd = state.qd.as_slice();
    if record.fill(
        state.committed.as_ref(),
        state.t,
        state.flow_dt,
        flow,
        &current.geom,
        qd,
        sol,
        friction,
    ) {
        Ok(Some(record))
    } else {
        buffers.record = Some(record);
        Ok(None)
    }
}

/// A non-finite coordinate or rate stops the run at `t`.
fn check_finite(t: f64, q: &DVector<f64>, qd: &DVector<f64>) -> Result<(), CouplingError> {
    match (0..q.len()).find(|&i| !(q[i].is_finite() && qd[i].is_finite())) {
        Some(i) => Err(CouplingError::NonFinite {
            t,
            what: format!("Q[{i}] = {}, Q̇[{i}] = {}", q[i], qd[i]),
        }),
        None => Ok(()),
    }
}

fn geometry_error(t: f64, e: GeometryError) -> CouplingError {
    match e {
        GeometryError::SelfIntersection { detail } => CouplingError::SelfIntersection { t, detail },
        e => CouplingError::Solver {
            t,
            source: e.into(),
        },
    }
}

pub(super) fn hydro_error(t: f64, e: HydroError) -> CouplingError {
    match e {
        HydroError::VortexInsideBody { index, .. } => CouplingError::VortexInsideBody { t, index },
        e => CouplingError::Solver {
            t,
            source: e.into(),
        },
    }
}

pub(super) fn dynamics_error(t: f64, e: DynamicsError) -> CouplingError {
    CouplingError::Solver {
        t,
        source: e.into(),
    }
}
