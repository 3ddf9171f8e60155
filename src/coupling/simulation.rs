//! The [`Simulation`]: one vehicle in one fluid, stepped by a fixed internal
//! time step — the fluid–structure time loop.
//!
//! # The coupled step (added mass implicit)
//! From `(Q, Q̇)` at tₙ, with the flow committed at tₙ₋₁:
//! 1. build the skin and its Jacobian ∂x/∂Q at tₙ ([`SkinBuilder`]), solve the flow
//!    ([`FlowSolver::solve`]): Kirchhoff unit potentials, the added-mass matrix M_a,
//!    and the generalised load F_rest of the pressure without its Σ Q̈_j φ_j part;
//! 2. commit it ([`FlowSolver::advance`]): shed the new vortex, convect the wake;
//! 3. advance the structure by the integrator. At each stage the hybrid dynamics
//!    solves (M_s + M_a) Q̈ = τ_tail + F_rest + F_friction − h for the base and the
//!    tail with the spine prescribed, and returns the actuator torques Q1…Q6
//!    (the seed's Eq. 21). A stage at tₙ reuses step 1's flow; a stage at a later
//!    time solves the flow again about the stage's body (not committed), so every
//!    stage sees loads consistent with its own state;
//! 4. solve the flow about the new state at tₙ₊₁ for the outputs and the next step.
//!
//! Only the circulatory and velocity-dependent parts of the load (the wake, dΓ/dt,
//! ½|∇φ|², the geometry change of φ_j) are explicit. The seed's explicit
//! staggered scheme ([`CouplingScheme::Explicit`], its ref. 23) instead lags the
//! added-mass force by one step, −M_a Q̈ₙ₋₁: its error is multiplied by
//! −M_s⁻¹M_a each step, so it diverges once the added mass exceeds the structural
//! mass, at any Δt. Here the sway added mass alone is ≈ 9.5× the vehicle's mass.
//!
//! Outputs after a step are those of the new state: pose and velocities at tₙ₊₁;
//! fluid loads, torques and power from the flow about that state with the
//! accelerations the hybrid dynamics gives there.
//!
//! ## Reference
//! Causin, Gerbeau & Nobile, CMAME 194 (2005) (the added-mass instability);
//! Galls & Rediniotis, AIAA J. 45(5) (2007), Eqs. 2–34 and its ref. 23.

use nalgebra::{DMatrix, DVector, Vector2};
use serde::{Deserialize, Serialize};

use super::drag::friction_load;
use super::drive::{Prescribed, SpineDrive};
use super::{CouplingError, CouplingScheme, SimConfig, SpineCommand};
use crate::body::Vehicle;
use crate::dynamics::{
    hybrid_dynamics, impose_rates, DynamicsError, Implicit, PlanarModel, Stage, Workspace,
};
use crate::geometry::{BodyGeometry, GeometryError, SkinBuilder, SkinParams, N_ACTUATED, N_BASE};
use crate::hydro::{integrate_loads, Flow, FlowParams, FlowSolution, FlowSolver, HydroError};

/// Version of the serialized state layout; bump it whenever `Simulation`'s
/// serialized form changes.
pub const STATE_FORMAT_VERSION: u32 = 2;

/// The chain's frame (`Q[2]`) points from the nose to the tail; the body frame
/// points forward, from the tail to the nose: heading = `Q[2]` − π.
pub const HEADING_OFFSET: f64 = std::f64::consts::PI;

/// Core radius of the wake vortices as a fraction of chord.
const CORE_RADIUS_FRACTION: f64 = 0.02;

/// Everything a user reads after a step. Pose `x`, `y` is the vehicle's centre
/// of mass in the inertial frame; `theta` is the body pitch.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    /// Velocity of the centre of mass in body axes (u forward, v to port), m/s.
    pub u: f64,
    pub v: f64,
    /// Body pitch rate, rad/s.
    pub omega: f64,
    /// Speed of the centre of mass, m/s.
    pub speed: f64,
    /// Tail-root deflection θ_TEroot = θ_6 against the body frame, rad.
    pub tail_root: f64,
    /// Relative joint angles q1…q6, rad.
    pub joint_angles: [f64; 6],
    /// Actuated joint torques Q1…Q6, N·m.
    pub joint_torques: [f64; 6],
    /// Passive tail joint angles q7…q16, rad.
    pub tail_angles: [f64; 10],
    /// Total fluid force (inertial frame, friction included), N, and moment about
    /// the centre of mass, N·m.
    pub force_x: f64,
    pub force_y: f64,
    pub moment: f64,
    /// Actuator power Σ Q_i q̇_i, W.
    pub power: f64,
    /// Actuator energy spent so far, ∫ Σ |Q_i q̇_i| dt, J.
    pub energy: f64,
    /// Bound plus wake circulation, m²/s (zero by Kelvin's theorem).
    pub gamma_total: f64,
    pub n_wake: usize,
}

/// One vehicle in one fluid.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    config: SimConfig,
    vehicle: Vehicle,
    /// `None` without fluid (`fluid_density == 0`): the vehicle in vacuum.
    flow: Option<Flow>,
    t: f64,
    q: DVector<f64>,
    qd: DVector<f64>,
    drive: SpineDrive,
    /// Time since the last committed flow solution (the `dt` of the next solve).
    flow_dt: f64,
    /// Accelerations of the last stage, lagged into the loads by the explicit scheme.
    qdd_last: DVector<f64>,
    energy: f64,
    last: Outputs,
    /// Buffers and the flow about the current state; rebuilt on demand, so a
    /// clone or a restored state recomputes them (deterministically).
    #[serde(skip)]
    work: Work,
}

/// Scratch space of the time loop.
#[derive(Default)]
struct Work(Option<Buffers>);

struct Buffers {
    model: PlanarModel,
    ws: Workspace,
    skin: SkinBuilder,
    solver: FlowSolver,
    /// The body and its flow at the current time (not yet committed).
    current: Option<Current>,
}

/// The body at one instant and the flow about it (`None` in vacuum).
struct Current {
    geom: BodyGeometry,
    sol: Option<FlowSolution>,
}

impl Work {
    /// The buffers and, taken out of them, the flow about the current state.
    /// Call after [`Simulation::ensure_current`].
    fn take_current(&mut self) -> (&mut Buffers, Current) {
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

/// The fixed parts of the problem a stage needs.
struct Context<'a> {
    config: &'a SimConfig,
    vehicle: &'a Vehicle,
    drive: &'a SpineDrive,
    qdd_last: &'a DVector<f64>,
}

impl Simulation {
    /// A vehicle at rest in shape (spine straight), moving at `initial_speed` along
    /// `initial_heading`, its leading edge at (`initial_x`, `initial_y`), in fluid at rest.
    pub fn new(config: SimConfig) -> Result<Self, CouplingError> {
        config.validate()?;
        let vehicle = Vehicle::from_totals(
            config.mass,
            config.inertia,
            config.com_fraction,
            config.chord,
            config.tail_stiffness,
            config.tail_damping,
        )
        .map_err(|e| CouplingError::Setup(Box::new(e.into())))?;
        let flow = if config.fluid_density > 0.0 {
            let params = FlowParams {
                density: config.fluid_density,
                core_radius: CORE_RADIUS_FRACTION * config.chord,
                wake_summation: config.wake,
                amalgamation: config.amalgamation,
                ..FlowParams::default()
            };
            Some(Flow::new(params).map_err(|e| CouplingError::Setup(Box::new(e.into())))?)
        } else {
            None
        };
        let n = vehicle.n_coords();
        let mut q = DVector::zeros(n);
        let mut qd = DVector::zeros(n);
        let (s, c) = config.initial_heading.sin_cos();
        q[0] = config.initial_x;
        q[1] = config.initial_y;
        q[2] = config.initial_heading + HEADING_OFFSET;
        qd[0] = config.initial_speed * c;
        qd[1] = config.initial_speed * s;
        let mut sim = Self {
            flow_dt: config.dt,
            vehicle,
            flow,
            t: 0.0,
            q,
            qd,
            drive: SpineDrive::straight(),
            qdd_last: DVector::zeros(n),
            energy: 0.0,
            last: Outputs::default(),
            work: Work(None),
            config,
        };
        sim.refresh()?;
        Ok(sim)
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The vehicle description the run uses.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The internal time step, s.
    pub fn dt(&self) -> f64 {
        self.config.dt
    }

    /// Generalised coordinates `Q` and rates `Q̇` (see `geometry::chain`).
    pub fn coordinates(&self) -> (&DVector<f64>, &DVector<f64>) {
        (&self.q, &self.qd)
    }

    /// The flow state (wake), `None` in vacuum.
    pub fn flow(&self) -> Option<&Flow> {
        self.flow.as_ref()
    }

    /// Applies a spine command from now on. Angles beyond the limits (±60° for
    /// navigation commands, ±80° for a C-start) are an error and change nothing.
    pub fn command(&mut self, cmd: SpineCommand) -> Result<(), CouplingError> {
        if let SpineCommand::Undulate { frequency, .. } = cmd {
            // At least ten steps per tail beat.
            let limit = 0.1 / self.config.dt;
            if frequency > limit {
                return Err(CouplingError::InvalidCommand {
                    t: self.t,
                    message: format!(
                        "undulation frequency {frequency} Hz exceeds {limit} Hz, ten steps per beat at dt = {} s",
                        self.config.dt
                    ),
                });
            }
        }
        let a = N_BASE..N_BASE + N_ACTUATED;
        let mut drive = self.drive.clone();
        drive.command(
            &cmd,
            self.t,
            &self.q.as_slice()[a.clone()],
            &self.qd.as_slice()[a],
            &self.vehicle.chain,
            self.config.servo_frequency,
        )?;
        self.drive = drive;
        self.refresh()
    }

    /// Advances one internal step of `config.dt`.
    pub fn step(&mut self) -> Result<(), CouplingError> {
        self.step_by(self.config.dt)
    }

    /// Advances by `dt`, which may be shorter than `config.dt` (a shortened last
    /// sub-step of a communication step). `dt` must be finite and > 0. On error
    /// the time of the failure is in the message; the state may be part-way
    /// through the step, so restore a saved state to continue.
    pub fn step_by(&mut self, dt: f64) -> Result<(), CouplingError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CouplingError::InvalidParameter {
                name: "dt",
                value: dt.to_string(),
                limit: "must be finite and > 0".into(),
            });
        }
        let t = self.t;
        self.ensure_current()?;
        let (buffers, current) = self.work.take_current();
        if let (Some(flow), Some(sol)) = (self.flow.as_mut(), current.sol.as_ref()) {
            buffers
                .solver
                .advance(flow, &current.geom, sol, self.flow_dt)
                .map_err(|e| hydro_error(t, e))?;
        }
        let ctx = Context {
            config: &self.config,
            vehicle: &self.vehicle,
            drive: &self.drive,
            qdd_last: &self.qdd_last,
        };
        let flow = self.flow.as_ref();
        let mut qdd_last = self.qdd_last.clone();
        let (mut q, mut qd) =
            self.config
                .integrator
                .step(t, dt, &self.q, &self.qd, |stage: &Stage| {
                    check_finite(stage.t, stage.q, stage.qd)?;
                    let tau = stage.t - t;
                    let solved;
                    let body = match flow {
                        Some(flow) if tau > 1e-12 * dt => {
                            let geom = buffers
                                .skin
                                .build(stage.q.as_slice())
                                .map_err(|e| geometry_error(stage.t, e))?;
                            let sol = buffers
                                .solver
                                .solve(flow, &geom, stage.qd.as_slice(), tau)
                                .map_err(|e| hydro_error(stage.t, e))?;
                            solved = Current {
                                geom,
                                sol: Some(sol),
                            };
                            &solved
                        }
                        _ => &current,
                    };
                    let (hybrid, _) = accelerations(&ctx, buffers, stage, body)?;
                    qdd_last.copy_from(&hybrid.qdd);
                    Ok(hybrid.qdd)
                })?;
        // Prescribed kinematics hold exactly at the end of the step.
        let a = N_BASE..N_BASE + N_ACTUATED;
        check_finite(t + dt, &q, &qd)?;
        // The spine's rates are imposed by an impulse that leaves the momentum of
        // the free coordinates unchanged, so imposing them does not push the body.
        if let Prescribed::Kinematics((qa, qda, _)) = self.drive.eval(
            t + dt,
            &q.as_slice()[a.clone()],
            &qd.as_slice()[a.clone()],
            self.config.servo_frequency,
        ) {
            // Likewise the angles, with the base shifted so the centre of mass stays.
            let before = self.vehicle.centre_of_mass(q.as_slice());
            q.as_mut_slice()[a.clone()].copy_from_slice(&qa);
            let shift = before - self.vehicle.centre_of_mass(q.as_slice());
            q[0] += shift.x;
            q[1] += shift.y;
            let rates: Vec<(usize, f64)> = a.zip(qda).collect();
            impose_rates(
                &buffers.model,
                &mut buffers.ws,
                q.as_slice(),
                &mut qd,
                &rates,
                None,
            )
            .map_err(|e| dynamics_error(t + dt, e))?;
        }
        let rates = &self.qd.as_slice()[N_BASE..N_BASE + N_ACTUATED];
        let actuator_power: f64 = self
            .last
            .joint_torques
            .iter()
            .zip(rates)
            .map(|(f, w)| (f * w).abs())
            .sum();
        self.energy += dt * actuator_power;
        self.q = q;
        self.qd = qd;
        self.qdd_last = qdd_last;
        self.t = t + dt;
        self.flow_dt = dt;
        self.refresh()
    }

    /// The outputs of the current state.
    pub fn outputs(&self) -> &Outputs {
        &self.last
    }

    /// The whole state as versioned, pointer-free bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let body = serde_json::to_vec(self).expect("a Simulation always serializes");
        let mut bytes = STATE_FORMAT_VERSION.to_le_bytes().to_vec();
        bytes.extend(body);
        bytes
    }

    /// Restores a state written by [`save_state`](Self::save_state).
    pub fn load_state(bytes: &[u8]) -> Result<Self, CouplingError> {
        let (version, body) = bytes
            .split_first_chunk::<4>()
            .ok_or_else(|| CouplingError::State("shorter than its 4-byte header".into()))?;
        let version = u32::from_le_bytes(*version);
        if version != STATE_FORMAT_VERSION {
            return Err(CouplingError::State(format!(
                "format version {version}, expected {STATE_FORMAT_VERSION}"
            )));
        }
        let mut sim: Simulation =
            serde_json::from_slice(body).map_err(|e| CouplingError::State(e.to_string()))?;
        sim.config.validate()?;
        sim.ensure_current()?;
        Ok(sim)
    }

    /// Builds the buffers and solves the flow about the current state if needed.
    fn ensure_current(&mut self) -> Result<(), CouplingError> {
        if self.work.0.is_none() {
            let model = self.vehicle.model();
            let skin = SkinBuilder::new(
                &self.vehicle.chain,
                &SkinParams {
                    panels: self.config.panels,
                    ..SkinParams::default()
                },
            )
            .map_err(|e| CouplingError::Setup(Box::new(e.into())))?;
            self.work.0 = Some(Buffers {
                ws: Workspace::new(&model),
                model,
                skin,
                solver: FlowSolver::new(),
                current: None,
            });
        }
        let buffers = self.work.0.as_mut().expect("built above");
        if buffers.current.is_none() {
            let geom = buffers
                .skin
                .build(self.q.as_slice())
                .map_err(|e| geometry_error(self.t, e))?;
            let sol = match &self.flow {
                Some(flow) => Some(
                    buffers
                        .solver
                        .solve(flow, &geom, self.qd.as_slice(), self.flow_dt)
                        .map_err(|e| hydro_error(self.t, e))?,
                ),
                None => None,
            };
            buffers.current = Some(Current { geom, sol });
        }
        Ok(())
    }

    /// Recomputes the outputs of the current state.
    fn refresh(&mut self) -> Result<(), CouplingError> {
        self.ensure_current()?;
        let (buffers, current) = self.work.take_current();
        let ctx = Context {
            config: &self.config,
            vehicle: &self.vehicle,
            drive: &self.drive,
            qdd_last: &self.qdd_last,
        };
        let stage = Stage {
            t: self.t,
            q: &self.q,
            qd: &self.qd,
            implicit: None,
        };
        let result = accelerations(&ctx, buffers, &stage, &current);
        buffers.current = Some(current);
        let (hybrid, friction) = result?;
        let Current { geom, sol } = buffers.current.as_ref().expect("restored above");
        let q = self.q.as_slice();
        let qd = self.qd.as_slice();
        let span = self.config.span;
        let com = self.vehicle.centre_of_mass(q);
        let (mut force, mut moment) = (Vector2::zeros(), 0.0);
        if let Some(sol) = sol {
            let pressure = sol.pressure(hybrid.qdd.as_slice());
            let link_points = self.vehicle.link_com_positions(q);
            let loads = integrate_loads(geom, &pressure, qd, &link_points, com)
                .map_err(|e| hydro_error(self.t, e))?;
            force = span * loads.force;
            moment = span * loads.moment;
        }
        if let Some((_, total)) = friction {
            force += span * total;
        }
        let v = self.vehicle.com_velocity(q, qd);
        let heading = q[2] - HEADING_OFFSET;
        let (s, c) = heading.sin_cos();
        let a = N_BASE..N_BASE + N_ACTUATED;
        let joint_angles: [f64; 6] = std::array::from_fn(|i| q[N_BASE + i]);
        let joint_torques: [f64; 6] = std::array::from_fn(|i| hybrid.torques[i]);
        let power = joint_torques.iter().zip(&qd[a]).map(|(f, w)| f * w).sum();
        let (gamma_total, n_wake) = match (&self.flow, sol) {
            (Some(flow), Some(sol)) => (
                sol.gamma_bound + sol.shed_gamma + flow.wake_circulation(),
                flow.n_wake(),
            ),
            _ => (0.0, 0),
        };
        self.last = Outputs {
            t: self.t,
            x: com.x,
            y: com.y,
            theta: heading,
            u: c * v.x + s * v.y,
            v: -s * v.x + c * v.y,
            omega: qd[2],
            speed: v.norm(),
            tail_root: joint_angles.iter().sum(),
            joint_angles,
            joint_torques,
            tail_angles: std::array::from_fn(|i| {
                q.get(N_BASE + N_ACTUATED + i).copied().unwrap_or(0.0)
            }),
            force_x: force.x,
            force_y: force.y,
            moment,
            power,
            energy: self.energy,
            gamma_total,
            n_wake,
        };
        Ok(())
    }
}

/// The hybrid dynamics at one stage: the prescribed spine, the tail springs and
/// dampers, the fluid (added mass implicit or lagged) and friction. Returns the
/// solution and the friction force (per unit span) if a drag model is on.
fn accelerations(
    ctx: &Context,
    buffers: &mut Buffers,
    stage: &Stage,
    body: &Current,
) -> Result<
    (
        crate::dynamics::HybridSolution,
        Option<(DVector<f64>, Vector2<f64>)>,
    ),
    CouplingError,
> {
    let n = stage.q.len();
    let config = ctx.config;
    let a = N_BASE..N_BASE + N_ACTUATED;
    let prescribed: Vec<(usize, f64)> = match ctx.drive.eval(
        stage.t,
        &stage.q.as_slice()[a.clone()],
        &stage.qd.as_slice()[a.clone()],
        config.servo_frequency,
    ) {
        Prescribed::Accelerations(qdd) | Prescribed::Kinematics((_, _, qdd)) => {
            a.clone().zip(qdd).collect()
        }
    };
    let mut tau = ctx
        .vehicle
        .passive_torques(stage.q.as_slice(), stage.qd.as_slice());
    let mut extra = DMatrix::zeros(n, n);
    let mut f_ext = DVector::zeros(n);
    let mut friction = None;
    if let Some(sol) = &body.sol {
        let geom = &body.geom;
        let span = config.span;
        f_ext += span * &sol.load_rest;
        match config.coupling {
            CouplingScheme::AddedMassImplicit => extra += span * &sol.added_mass,
            CouplingScheme::Explicit => f_ext -= span * (&sol.added_mass * ctx.qdd_last),
        }
        let speed = ctx
            .vehicle
            .com_velocity(stage.q.as_slice(), stage.qd.as_slice())
            .norm();
        friction = friction_load(
            &config.drag,
            config.fluid_density,
            config.chord,
            speed,
            geom,
            &sol.fluid_velocity,
            &sol.surface_velocity,
        );
        if let Some((load, _)) = &friction {
            f_ext += span * load;
        }
    }
    if let Some(implicit) = &stage.implicit {
        apply_implicit(implicit, ctx.vehicle, &mut extra, &mut tau);
    }
    let hybrid = hybrid_dynamics(
        &buffers.model,
        &mut buffers.ws,
        stage.q.as_slice(),
        stage.qd.as_slice(),
        &prescribed,
        &tau,
        &f_ext,
        Some(&extra),
    )
    .map_err(|e| dynamics_error(stage.t, e))?;
    Ok((hybrid, friction))
}

fn apply_implicit(
    implicit: &Implicit,
    vehicle: &Vehicle,
    mass: &mut DMatrix<f64>,
    force: &mut DVector<f64>,
) {
    implicit.apply(
        &vehicle.stiffness_diagonal(),
        &vehicle.damping_diagonal(),
        mass,
        force,
    );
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
            source: Box::new(e.into()),
        },
    }
}

fn hydro_error(t: f64, e: HydroError) -> CouplingError {
    match e {
        HydroError::VortexInsideBody { index, .. } => CouplingError::VortexInsideBody { t, index },
        e => CouplingError::Solver {
            t,
            source: Box::new(e.into()),
        },
    }
}

fn dynamics_error(t: f64, e: DynamicsError) -> CouplingError {
    CouplingError::Solver {
        t,
        source: Box::new(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_state_stops_the_run_at_the_time_it_happened() {
        // Nothing a user sets reaches a NaN before the geometry or the flow
        // solver refuses the body, so corrupt the state directly.
        let mut sim = Simulation::new(SimConfig {
            dt: 0.01,
            ..SimConfig::default()
        })
        .unwrap();
        sim.step().unwrap();
        sim.qd[5] = f64::NAN;
        let e = sim.step().unwrap_err();
        assert!(matches!(e, CouplingError::NonFinite { .. }), "{e}");
        assert!(
            e.to_string().contains("t = 0.01") && e.to_string().contains("Q̇[5]"),
            "{e}"
        );
    }
}
