//! The [`State`] of a coupled run: what changes from step to step (time, `Q`,
//! `Q̇`, the wake, the spine drive), apart from the fixed description
//! ([`SimConfig`], [`Vehicle`]) and the solvers' buffers.

use nalgebra::{DVector, Vector2};
use serde::{Deserialize, Serialize};

use super::drive::SpineDrive;
use super::extrapolation::CommittedLoads;
use super::{CouplingError, SimConfig};
use crate::body::Vehicle;
use crate::hydro::{Flow, FlowParams};

#[cfg(doc)]
use crate::dynamics::Integrator;

/// The chain's frame (`Q[2]`) points from the nose to the tail; the body frame
/// points forward, from the tail to the nose: heading = `Q[2]` − π.
pub const HEADING_OFFSET: f64 = std::f64::consts::PI;

/// Core radius of the wake vortices as a fraction of chord.
const CORE_RADIUS_FRACTION: f64 = 0.02;

/// The evolving state of one vehicle in one fluid. Its fields serialize in this
/// order inside [`super::Simulation`]'s saved state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct State {
    /// `None` without fluid (`fluid_density == 0`): the vehicle in vacuum.
    pub flow: Option<Flow>,
    /// Simulation time, s.
    pub t: f64,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub drive: SpineDrive,
    /// Time since the last committed flow solution (the `dt` of the next solve).
    pub flow_dt: f64,
    /// Accelerations of the last stage, lagged into the loads by the explicit scheme.
    pub qdd_last: DVector<f64>,
    /// Actuator energy spent so far, J.
    pub energy: f64,
    /// The ambient current (zero in states saved without it).
    #[serde(default)]
    pub current: AmbientCurrent,
    /// The loads of the last committed flow solve with a backward difference
    /// behind it, kept by [`Integrator::ExtrapolatedMidpoint`] to extrapolate
    /// its stage from (`None` for the other schemes, and before such a solve).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub committed: Option<CommittedLoads>,
}

/// The uniform ambient current (inertial frame, m/s) over the next step: `now`
/// at the state's time, `next` at the end of the next step, linear in
/// between; after the step it holds at `next` until changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct AmbientCurrent {
    pub now: Vector2<f64>,
    pub next: Vector2<f64>,
}

impl AmbientCurrent {
    /// A current steady at `u`.
    pub fn steady(u: Vector2<f64>) -> Self {
        Self { now: u, next: u }
    }

    /// The current a fraction `f` ∈ [0, 1] of the way through the next step.
    pub fn at(&self, f: f64) -> Vector2<f64> {
        self.now + f * (self.next - self.now)
    }
}

impl State {
    /// A vehicle at rest in shape (spine straight), moving at `initial_speed`
    /// through the water along `initial_heading`, its leading edge at
    /// (`initial_x`, `initial_y`), in fluid moving with the configured current
    /// (none if `fluid_density` is 0).
    pub fn initial(config: &SimConfig, vehicle: &Vehicle) -> Result<Self, CouplingError> {
        let flow = if config.fluid_density > 0.0 {
            let params = FlowParams {
                density: config.fluid_density,
                core_radius: CORE_RADIUS_FRACTION * config.chord,
                wake_summation: config.wake,
                amalgamation: config.amalgamation,
                near_body: config.near_body,
                ..FlowParams::default()
            };
            Some(Flow::new(params).map_err(|e| CouplingError::Setup(e.into()))?)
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
        // The initial speed is through the water: the current adds to it.
        let current = Vector2::new(config.current_u, config.current_v);
        qd[0] = config.initial_speed * c + current.x;
        qd[1] = config.initial_speed * s + current.y;
        Ok(Self {
            flow,
            t: 0.0,
            q,
            qd,
            drive: SpineDrive::straight(),
            flow_dt: config.dt,
            qdd_last: DVector::zeros(n),
            energy: 0.0,
            current: AmbientCurrent::steady(current),
            committed: None,
        })
    }
}
