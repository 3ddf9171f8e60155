//! What a user reads after a step ([`Outputs`]), computed from the state and the
//! flow about it.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::stage::{accelerations, com_velocity, Context, StageFluid};
use super::state::{State, HEADING_OFFSET};
use super::stepper::{hydro_error, Buffers, Current, Work};
use super::{CouplingError, SimConfig};
use crate::body::Vehicle;
use crate::dynamics::Stage;
use crate::geometry::{N_ACTUATED, N_BASE};
use crate::hydro::integrate_loads_into;

/// Everything a user reads after a step. Pose `x`, `y` is the vehicle's centre
/// of mass in the inertial frame; `theta` is the heading (the seed's body pitch).
/// The names users see are the output schema's (`crate::outputs`, docs/outputs.md).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Simulation time, s.
    pub t: f64,
    /// Centre of mass, inertial x, m.
    pub x: f64,
    /// Centre of mass, inertial y, m.
    pub y: f64,
    /// Heading θ (the body pitch) in the inertial frame, rad.
    pub theta: f64,
    /// Velocity of the centre of mass in body axes (u forward, v to port), m/s.
    pub u: f64,
    /// Velocity of the centre of mass across the body axis (to port), m/s.
    pub v: f64,
    /// Yaw rate dθ/dt (the heading's rate), rad/s.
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
    /// Total fluid force, inertial y, N.
    pub force_y: f64,
    /// Fluid moment about the centre of mass, N·m.
    pub moment: f64,
    /// Actuator power Σ Q_i q̇_i, W.
    pub power: f64,
    /// Actuator energy spent so far, ∫ Σ |Q_i q̇_i| dt, J.
    pub energy: f64,
    /// Bound plus wake circulation, m²/s (zero by Kelvin's theorem).
    pub gamma_total: f64,
    /// Number of free vortices in the wake.
    pub n_wake: usize,
    /// The uniform ambient current, inertial x, m/s.
    pub current_u: f64,
    /// The uniform ambient current, inertial y, m/s.
    pub current_v: f64,
}

/// The outputs of `state`: pose and velocities, and the fluid loads, torques and
/// power from the flow about it with the accelerations the hybrid dynamics
/// gives there. Solves that flow if the buffers do not hold it.
pub(super) fn compute(
    config: &SimConfig,
    vehicle: &Vehicle,
    state: &State,
    work: &mut Work,
) -> Result<Outputs, CouplingError> {
    work.ensure_current(config, vehicle, state)?;
    let (buffers, current) = work.take_current();
    let ctx = Context {
        config,
        vehicle,
        drive: &state.drive,
        qdd_last: &state.qdd_last,
    };
    let stage = Stage {
        t: state.t,
        q: &state.q,
        qd: &state.qd,
        implicit: None,
    };
    let result = accelerations(&ctx, buffers, &stage, StageFluid::Solved(&current));
    buffers.current = Some(current);
    let friction = result?;
    let v = com_velocity(vehicle, buffers, &state.q, &state.qd, state.t)?;
    let Buffers {
        hybrid,
        current,
        pressure,
        link_points,
        loads,
        ..
    } = buffers;
    let Current { geom, sol } = current.as_ref().expect("restored above");
    let q = state.q.as_slice();
    let qd = state.qd.as_slice();
    let span = config.span;
    let com = vehicle.centre_of_mass(q);
    let (mut force, mut moment) = (Vector2::zeros(), 0.0);
    if let Some(sol) = sol {
        // Into the buffers' vectors: reading the outputs allocates nothing.
        sol.pressure_into(hybrid.qdd.as_slice(), pressure);
        vehicle.link_com_positions_into(q, link_points);
        integrate_loads_into(geom, pressure, qd, link_points, com, loads)
            .map_err(|e| hydro_error(state.t, e))?;
        force = span * loads.force;
        moment = span * loads.moment;
    }
    if let Some((_, total)) = friction {
        force += span * total;
    }
    let (gamma_total, n_wake) = match (&state.flow, sol) {
        (Some(flow), Some(sol)) => (
            sol.gamma_bound + sol.shed_gamma + flow.wake_circulation(),
            flow.n_wake(),
        ),
        _ => (0.0, 0),
    };
    let heading = q[2] - HEADING_OFFSET;
    let (s, c) = heading.sin_cos();
    let a = N_BASE..N_BASE + N_ACTUATED;
    let joint_angles: [f64; 6] = std::array::from_fn(|i| q[N_BASE + i]);
    let joint_torques: [f64; 6] = std::array::from_fn(|i| hybrid.torques[i]);
    let power = joint_torques.iter().zip(&qd[a]).map(|(f, w)| f * w).sum();
    Ok(Outputs {
        t: state.t,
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
        energy: state.energy,
        gamma_total,
        n_wake,
        current_u: state.current.now.x,
        current_v: state.current.now.y,
    })
}
