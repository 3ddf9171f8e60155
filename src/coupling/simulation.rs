//! The [`Simulation`] facade: one vehicle in one fluid, stepped by a fixed
//! internal time step.
//!
//! INTERIM: until the coupled fluid–structure loop lands, the vehicle glides at
//! its initial velocity and the actuated joints follow their setpoints through
//! the servo; no loads are computed. The public API below is the contract that
//! the CLI, the Lua layer and the FMU are written against.

use serde::{Deserialize, Serialize};

use super::{CouplingError, SimConfig, SpineCommand};

/// Version of the serialized state layout; bump it whenever `Simulation`'s
/// serialized form changes.
pub const STATE_FORMAT_VERSION: u32 = 1;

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
    pub omega: f64,
    pub speed: f64,
    /// Tail-root deflection θ_TEroot = θ_6 against the body frame, rad.
    pub tail_root: f64,
    /// Relative joint angles q1…q6, rad.
    pub joint_angles: [f64; 6],
    /// Actuated joint torques Q1…Q6, N·m.
    pub joint_torques: [f64; 6],
    /// Passive tail joint angles q7…q16, rad.
    pub tail_angles: [f64; 10],
    /// Total fluid force (inertial frame), N, and moment about the centre of mass, N·m.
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
    t: f64,
    pos: [f64; 2],
    vel: [f64; 2],
    heading: f64,
    q: [f64; 6],
    qd: [f64; 6],
    setpoint: [f64; 6],
    last: Outputs,
}

impl Simulation {
    pub fn new(config: SimConfig) -> Result<Self, CouplingError> {
        config.validate()?;
        let (s, c) = config.initial_heading.sin_cos();
        let mut sim = Self {
            t: 0.0,
            pos: [config.initial_x, config.initial_y],
            vel: [config.initial_speed * c, config.initial_speed * s],
            heading: config.initial_heading,
            q: [0.0; 6],
            qd: [0.0; 6],
            setpoint: [0.0; 6],
            last: Outputs::default(),
            config,
        };
        sim.update_outputs();
        Ok(sim)
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The internal time step, s.
    pub fn dt(&self) -> f64 {
        self.config.dt
    }

    /// Applies a spine command from now on. Angles beyond the limits (±60° for
    /// navigation commands, ±80° for a C-start) are an error.
    pub fn command(&mut self, cmd: SpineCommand) -> Result<(), CouplingError> {
        let bad = |message: String| CouplingError::InvalidCommand { t: self.t, message };
        match cmd {
            SpineCommand::JointAngles { angles } => {
                if let Some(a) = angles.iter().find(|a| !a.is_finite()) {
                    return Err(bad(format!("joint angle {a} is not finite")));
                }
                self.setpoint = angles;
            }
            SpineCommand::TailRoot { angle, ramp_time } => {
                if !angle.is_finite() || angle.abs() > 60f64.to_radians() {
                    return Err(bad(format!("tail-root angle {angle} rad exceeds ±60°")));
                }
                if !(ramp_time.is_finite() && ramp_time >= 0.0) {
                    return Err(bad(format!("ramp_time {ramp_time} must be >= 0")));
                }
                self.setpoint = [angle / 6.0; 6];
            }
            SpineCommand::CStart {
                theta_max,
                duration,
            } => {
                if !theta_max.is_finite() || theta_max.abs() > 80f64.to_radians() {
                    return Err(bad(format!("C-start θmax {theta_max} rad exceeds ±80°")));
                }
                if !(duration.is_finite() && duration > 0.0) {
                    return Err(bad(format!("duration {duration} must be > 0")));
                }
            }
            SpineCommand::Undulate {
                amplitude,
                frequency,
            } => {
                if !amplitude.is_finite() || amplitude.abs() > 60f64.to_radians() {
                    return Err(bad(format!(
                        "undulation amplitude {amplitude} rad exceeds ±60°"
                    )));
                }
                if !(frequency.is_finite() && frequency > 0.0) {
                    return Err(bad(format!("frequency {frequency} must be > 0")));
                }
            }
        }
        Ok(())
    }

    /// Advances one internal step of `config.dt`.
    pub fn step(&mut self) -> Result<(), CouplingError> {
        self.step_by(self.config.dt)
    }

    /// Advances by `dt`, which may be shorter than `config.dt` (a shortened last
    /// sub-step of a communication step). `dt` must be finite and > 0.
    pub fn step_by(&mut self, dt: f64) -> Result<(), CouplingError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CouplingError::InvalidParameter {
                name: "dt",
                value: dt.to_string(),
                limit: "must be finite and > 0".into(),
            });
        }
        let w = self.config.servo_frequency;
        for i in 0..6 {
            let qdd = w * w * (self.setpoint[i] - self.q[i]) - 2.0 * w * self.qd[i];
            self.qd[i] += dt * qdd;
            self.q[i] += dt * self.qd[i];
        }
        self.pos[0] += dt * self.vel[0];
        self.pos[1] += dt * self.vel[1];
        self.t += dt;
        self.update_outputs();
        Ok(())
    }

    /// The outputs after the last step.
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
        serde_json::from_slice(body).map_err(|e| CouplingError::State(e.to_string()))
    }

    fn update_outputs(&mut self) {
        let (s, c) = self.heading.sin_cos();
        let (vx, vy) = (self.vel[0], self.vel[1]);
        let com = self.config.com_fraction * self.config.chord;
        self.last = Outputs {
            t: self.t,
            x: self.pos[0] + com * c,
            y: self.pos[1] + com * s,
            theta: self.heading,
            u: c * vx + s * vy,
            v: -s * vx + c * vy,
            omega: 0.0,
            speed: vx.hypot(vy),
            tail_root: self.q.iter().sum(),
            joint_angles: self.q,
            ..Outputs::default()
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trips_bit_identically() {
        let mut sim = Simulation::new(SimConfig::default()).unwrap();
        sim.command(SpineCommand::JointAngles { angles: [0.1; 6] })
            .unwrap();
        for _ in 0..10 {
            sim.step().unwrap();
        }
        let saved = sim.save_state();
        let mut copy = Simulation::load_state(&saved).unwrap();
        sim.step().unwrap();
        copy.step().unwrap();
        assert_eq!(sim.outputs(), copy.outputs());
    }

    #[test]
    fn a_truncated_state_is_an_error() {
        assert!(Simulation::load_state(&[1, 0]).is_err());
        assert!(Simulation::load_state(&[9, 0, 0, 0, b'{']).is_err());
    }
}
