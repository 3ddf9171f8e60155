//! The [`Simulation`]: one vehicle in one fluid, stepped by a fixed internal
//! time step — the fluid–structure time loop.
//!
//! # The coupled step (added mass implicit)
//! From `(Q, Q̇)` at tₙ, with the flow committed at tₙ₋₁:
//! 1. build the skin and its Jacobian ∂x/∂Q at tₙ ([`crate::geometry::SkinBuilder`]), solve the flow
//!    ([`crate::hydro::FlowSolver::solve`]): Kirchhoff unit potentials, the added-mass matrix M_a,
//!    and the generalised load F_rest of the pressure without its Σ Q̈_j φ_j part;
//! 2. commit it ([`crate::hydro::FlowSolver::advance`]): shed the new vortex, convect the wake;
//! 3. advance the structure by the integrator. At each stage the hybrid dynamics
//!    solves (M_s + M_a) Q̈ = τ_tail + F_rest + F_friction − h for the base and the
//!    tail with the spine prescribed, and returns the actuator torques Q1…Q6
//!    (the seed's Eq. 21). A stage at tₙ reuses step 1's flow; a stage at a later
//!    time solves the flow again about the stage's body (not committed), so every
//!    stage sees loads consistent with its own state, except with
//!    [`crate::dynamics::Integrator::ExtrapolatedMidpoint`], whose stage takes the
//!    loads and the added mass extrapolated in time from the solves at tₙ₋₁ and tₙ
//!    (`extrapolation.rs`);
//! 4. solve the flow about the new state at tₙ₊₁ for the outputs and the next step.
//!
//! Only the circulatory and velocity-dependent parts of the load (the wake, dΓ/dt,
//! ½|∇φ|², the geometry change of φ_j) are explicit. The seed's explicit
//! staggered scheme ([`super::CouplingScheme::Explicit`], its ref. 23) instead lags the
//! added-mass force by one step, −M_a Q̈ₙ₋₁: its error is multiplied by
//! −M_s⁻¹M_a each step, so it diverges once the added mass exceeds the structural
//! mass, at any Δt. Here the sway added mass alone is ≈ 9.5× the vehicle's mass.
//!
//! Outputs after a step are those of the new state: pose and velocities at tₙ₊₁;
//! fluid loads, torques and power from the flow about that state with the
//! accelerations the hybrid dynamics gives there.
//!
//! The parts, one file each in `src/coupling/`: `state.rs` (the evolving
//! state), `stepper.rs` (the step and its buffers), `stage.rs` (one integrator
//! stage, on [`crate::body::vehicle_stage`]), `outputs.rs` ([`Outputs`]) and
//! `snapshot.rs` (saved states); `Simulation` is the facade over them.
//!
//! ## Reference
//! Causin, Gerbeau & Nobile, CMAME 194 (2005) (the added-mass instability);
//! Galls & Rediniotis, AIAA J. 45(5) (2007), Eqs. 2–34 and its ref. 23.

use serde::{Deserialize, Serialize};

use super::outputs::{self, Outputs};
use super::snapshot;
use super::state::State;
use super::stepper::{self, Work};
use super::{CouplingError, SimConfig, SpineCommand};
use crate::body::Vehicle;
use crate::check;
use crate::geometry::{N_ACTUATED, N_BASE};
use crate::hydro::Flow;

/// One vehicle in one fluid: the fixed description, the evolving [`State`],
/// the outputs of that state and the buffers of the time loop.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    config: SimConfig,
    vehicle: Vehicle,
    #[serde(flatten)]
    state: State,
    last: Outputs,
    /// Buffers and the flow about the current state; rebuilt on demand, so a
    /// clone or a restored state recomputes them (deterministically).
    #[serde(skip)]
    work: Work,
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
        .map_err(|e| CouplingError::Setup(e.into()))?;
        let state = State::initial(&config, &vehicle)?;
        let mut sim = Self {
            vehicle,
            state,
            last: Outputs::default(),
            work: Work::default(),
            config,
        };
        sim.refresh()?;
        Ok(sim)
    }

    /// The configuration the simulation was built from.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The vehicle description the run uses.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// The internal time step, s.
    pub fn dt(&self) -> f64 {
        self.config.dt
    }

    /// Generalised coordinates `Q` and rates `Q̇` (see `geometry::chain`).
    pub fn coordinates(&self) -> (&nalgebra::DVector<f64>, &nalgebra::DVector<f64>) {
        (&self.state.q, &self.state.qd)
    }

    /// The flow state (wake), `None` in vacuum.
    pub fn flow(&self) -> Option<&Flow> {
        self.state.flow.as_ref()
    }

    /// The panel nodes of the body at the current time, in the inertial frame,
    /// clockwise from the trailing edge, the last equal to the first.
    pub fn body_outline(&self) -> &[nalgebra::Vector2<f64>] {
        self.work.current().map_or(&[], |c| c.geom.nodes.as_slice())
    }

    /// Circulation of the body not yet in the free wake at the current time:
    /// the bound circulation plus that of the vortex being shed, m²/s (0 in
    /// vacuum). With the wake's it sums to `Outputs::gamma_total`.
    pub fn body_circulation(&self) -> f64 {
        self.work
            .current()
            .and_then(|c| c.sol.as_ref())
            .map_or(0.0, |s| s.gamma_bound + s.shed_gamma)
    }

    /// Applies a spine command from now on. Angles beyond the limits (±60° for
    /// navigation commands, ±80° for a C-start) are an error and change nothing.
    pub fn command(&mut self, cmd: SpineCommand) -> Result<(), CouplingError> {
        let t = self.state.t;
        if let SpineCommand::Undulate { frequency, .. } = cmd {
            // At least ten steps per tail beat.
            let limit = 0.1 / self.config.dt;
            if frequency > limit {
                return Err(CouplingError::InvalidCommand {
                    t,
                    message: format!(
                        "undulation frequency {frequency} Hz exceeds {limit} Hz, ten steps per beat at dt = {} s",
                        self.config.dt
                    ),
                });
            }
        }
        let a = N_BASE..N_BASE + N_ACTUATED;
        let mut drive = self.state.drive.clone();
        drive.command(
            &cmd,
            t,
            &self.state.q.as_slice()[a.clone()],
            &self.state.qd.as_slice()[a],
            &self.vehicle.chain,
            self.config.servo_frequency,
        )?;
        self.state.drive = drive;
        self.refresh()
    }

    /// Sets the uniform ambient current (inertial frame, m/s): it changes
    /// linearly over the next step, from its value now to (`u`, `v`) at the
    /// step's end, and then holds. Set it before every step to follow a
    /// prescribed U(t) (piecewise linear through the step times). A value
    /// that is not finite or faster than `MAX_SPEED` is an error and changes
    /// nothing.
    pub fn set_current(&mut self, u: f64, v: f64) -> Result<(), CouplingError> {
        check::finite("current_u", u)?;
        check::finite("current_v", v)?;
        super::config::check_current(u, v)?;
        self.state.current.next = nalgebra::Vector2::new(u, v);
        Ok(())
    }

    /// The ambient current now, m/s (inertial frame).
    pub fn current(&self) -> nalgebra::Vector2<f64> {
        self.state.current.now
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
        check::positive("dt", dt)?;
        stepper::advance(
            &self.config,
            &self.vehicle,
            &mut self.state,
            &mut self.work,
            &self.last.joint_torques,
            dt,
        )?;
        self.refresh()
    }

    /// The outputs of the current state.
    pub fn outputs(&self) -> &Outputs {
        &self.last
    }

    /// The whole state as versioned, pointer-free bytes.
    pub fn save_state(&self) -> Vec<u8> {
        snapshot::save(self)
    }

    /// Restores a state written by [`save_state`](Self::save_state).
    pub fn load_state(bytes: &[u8]) -> Result<Self, CouplingError> {
        let mut sim = snapshot::load(bytes)?;
        sim.work
            .ensure_current(&sim.config, &sim.vehicle, &sim.state)?;
        Ok(sim)
    }

    /// Recomputes the outputs of the current state.
    fn refresh(&mut self) -> Result<(), CouplingError> {
        self.last = outputs::compute(&self.config, &self.vehicle, &self.state, &mut self.work)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Integrator;

    /// Skin builds and flow solves of `sim` so far.
    fn counts(sim: &Simulation) -> (u64, u64) {
        let c = sim.work.counts();
        (c.skin_builds, c.flow_solves)
    }

    /// A simulation at the default settings with `integrator`, at Δt = 0.01 s.
    fn quick(integrator: Integrator) -> Simulation {
        Simulation::new(SimConfig {
            dt: 0.01,
            integrator,
            ..SimConfig::default()
        })
        .unwrap()
    }

    /// The cost model of a step of the implicit midpoint (two stages, both at
    /// t + Δt/2): three skin builds (each with its Jacobian) and three flow
    /// solves, two for the stages and one about the state reached, which the
    /// outputs, a command and the next step's commit all reuse. A fourth solve
    /// anywhere (outputs, energy, a command, a restored state) fails this.
    #[test]
    fn a_step_builds_the_skin_and_solves_the_flow_three_times() {
        let mut sim = quick(Integrator::LinearlyImplicitMidpoint);
        assert_eq!(counts(&sim), (1, 1), "the initial state is solved once");
        for n in 1..=4 {
            sim.step().unwrap();
            assert_eq!(counts(&sim), (1 + 3 * n, 1 + 3 * n), "after {n} steps");
        }
        // Reading the outputs, commanding the spine and setting the current
        // reuse the flow about the current state.
        let _ = sim.outputs().clone();
        sim.command(SpineCommand::Undulate {
            frequency: 1.0,
            amplitude: 0.2,
        })
        .unwrap();
        sim.set_current(0.1, 0.0).unwrap();
        assert_eq!(counts(&sim), (13, 13));
        sim.step().unwrap();
        assert_eq!(counts(&sim), (16, 16));
        // Restoring a state solves its flow once, then steps as before.
        let mut restored = Simulation::load_state(&sim.save_state()).unwrap();
        assert_eq!(counts(&restored), (1, 1));
        restored.step().unwrap();
        assert_eq!(counts(&restored), (4, 4));
        // In vacuum the stages need no skin: one build a step (the outline).
        let mut vacuum = Simulation::new(SimConfig {
            dt: 0.01,
            fluid_density: 0.0,
            ..SimConfig::default()
        })
        .unwrap();
        vacuum.step().unwrap();
        vacuum.step().unwrap();
        assert_eq!(counts(&vacuum), (3, 0));
    }

    /// The one-stage schemes' only stage is at t, where the flow about the
    /// current state is already solved: one skin build and one flow solve a
    /// step, the one about the state reached.
    #[test]
    fn a_one_stage_step_builds_the_skin_and_solves_the_flow_once() {
        for integrator in [
            Integrator::LinearlyImplicitEuler,
            Integrator::LinearlyImplicitMidpointStart,
        ] {
            let mut sim = quick(integrator);
            assert_eq!(counts(&sim), (1, 1));
            for n in 1..=4 {
                sim.step().unwrap();
                assert_eq!(
                    counts(&sim),
                    (1 + n, 1 + n),
                    "{integrator:?} after {n} steps"
                );
            }
            let mut restored = Simulation::load_state(&sim.save_state()).unwrap();
            restored.step().unwrap();
            assert_eq!(counts(&restored), (2, 2));
        }
    }

    /// The predicted midpoint: the default's two stages on the first step,
    /// then one stage placed with the last step's acceleration, so two skin
    /// builds and two solves a step; a restored state keeps its prediction
    /// and continues bit for bit.
    #[test]
    fn a_predicted_midpoint_step_builds_the_skin_and_solves_the_flow_twice() {
        let mut sim = quick(Integrator::PredictedMidpoint);
        sim.step().unwrap();
        assert_eq!(counts(&sim), (4, 4), "the first step has two stages");
        for n in 1..=3 {
            sim.step().unwrap();
            assert_eq!(counts(&sim), (4 + 2 * n, 4 + 2 * n), "after {n} more steps");
        }
        let mut restored = Simulation::load_state(&sim.save_state()).unwrap();
        restored.step().unwrap();
        assert_eq!(counts(&restored), (3, 3));
        sim.step().unwrap();
        assert_eq!(restored.state.q, sim.state.q);
        assert_eq!(restored.state.qd, sim.state.qd);
    }

    /// The extrapolated midpoint: the two stages of the implicit midpoint on
    /// the first step, the predicted midpoint's solved stage on the second
    /// (the first solve's ∂φ/∂t was from rest, so there are not yet two
    /// records to extrapolate from) and the third (the circulatory rates'
    /// means of the first two records are half a step apart, so the stage
    /// would be 2.5 of that interval ahead, beyond the bound of 2), then one
    /// skin build and one solve a step; a restored state keeps its record and
    /// continues bit for bit, and a clone too.
    #[test]
    fn an_extrapolated_midpoint_step_builds_the_skin_and_solves_the_flow_once() {
        let mut sim = quick(Integrator::ExtrapolatedMidpoint);
        sim.step().unwrap();
        assert_eq!(counts(&sim), (4, 4), "the first step has two stages");
        sim.step().unwrap();
        assert_eq!(counts(&sim), (6, 6), "the second step solves its stage");
        sim.step().unwrap();
        assert_eq!(counts(&sim), (8, 8), "the third step solves its stage");
        for n in 1..=3 {
            sim.step().unwrap();
            assert_eq!(counts(&sim), (8 + n, 8 + n), "after {n} more steps");
        }
        assert!(sim.state.committed.is_some());
        let mut restored = Simulation::load_state(&sim.save_state()).unwrap();
        let mut cloned = sim.clone();
        restored.step().unwrap();
        cloned.step().unwrap();
        assert_eq!(
            counts(&restored),
            (2, 2),
            "one solve restoring, one stepping"
        );
        sim.step().unwrap();
        for other in [&restored, &cloned] {
            assert_eq!(other.state.q, sim.state.q);
            assert_eq!(other.state.qd, sim.state.qd);
        }
    }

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
        sim.state.qd[5] = f64::NAN;
        let e = sim.step().unwrap_err();
        assert!(matches!(e, CouplingError::NonFinite { .. }), "{e}");
        assert!(
            e.to_string().contains("t = 0.01") && e.to_string().contains("Q̇[5]"),
            "{e}"
        );
    }
}
