//! How the six actuated joints move: prescribed kinematics from a command.
//!
//! - Joint-angle setpoints (the FMU's inputs, a Lua `joint_angles` command) are
//!   followed by a critically damped second-order servo,
//!   q̈ = ω²(q_set − q) − 2ω q̇, evaluated at each integrator stage.
//! - Tail-root ramps, the C-start and undulation are exact kinematics: the Eq. 1
//!   spine shape driven by a θ_TE(t) profile with exact first and second
//!   derivatives ([`SpineSchedule`]). When a schedule takes over from the servo,
//!   the difference between the joints' actual state and the schedule's decays to
//!   zero by a quintic over a blend time, so the motion never jumps.

use serde::{Deserialize, Serialize};

use super::{CouplingError, SpineCommand};
use crate::control::{
    fifth_order_ramp, QuinticSegment, SpineSchedule, SpineState, NAVIGATION_LIMIT,
    NAVIGATION_LIMIT_DEG,
};
use crate::geometry::{LinkChain, N_ACTUATED};

/// Continuous undulation of the tail root, ramped in over one period.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Undulation {
    pub t0: f64,
    pub amplitude: f64,
    pub frequency: f64,
}

impl Undulation {
    /// θ_TE(t) = A E(t) sin(2πf(t − t0)), E the fifth-order ramp over one period.
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        let period = 1.0 / self.frequency;
        let tau = (t - self.t0).max(0.0);
        let (e, de, dde) = fifth_order_ramp(tau / period);
        let (de, dde) = (de / period, dde / (period * period));
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let (s, c) = (w * tau).sin_cos();
        let a = self.amplitude;
        (
            a * e * s,
            a * (de * s + e * w * c),
            a * (dde * s + 2.0 * de * w * c - e * w * w * s),
        )
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) enum SpineDrive {
    Servo {
        setpoint: [f64; N_ACTUATED],
    },
    Scheduled {
        schedule: SpineSchedule,
        undulation: Option<Undulation>,
        /// Per-joint decaying offsets from the schedule (empty when none).
        blend: Vec<QuinticSegment>,
    },
}

/// What the drive prescribes at one instant.
pub(crate) enum Prescribed {
    /// Accelerations only (servo): positions and rates are integrated.
    Accelerations([f64; N_ACTUATED]),
    /// Exact kinematics.
    Kinematics(SpineState),
}

impl SpineDrive {
    pub fn straight() -> Self {
        SpineDrive::Servo {
            setpoint: [0.0; N_ACTUATED],
        }
    }

    /// The prescribed motion at `t` for the actuated state `(qa, qda)`.
    pub fn eval(&self, t: f64, qa: &[f64], qda: &[f64], servo_frequency: f64) -> Prescribed {
        match self {
            SpineDrive::Servo { setpoint } => {
                let w = servo_frequency;
                Prescribed::Accelerations(std::array::from_fn(|i| {
                    w * w * (setpoint[i] - qa[i]) - 2.0 * w * qda[i]
                }))
            }
            SpineDrive::Scheduled {
                schedule,
                undulation,
                blend,
            } => {
                let (mut q, mut qd, mut qdd) = match undulation {
                    Some(u) => schedule.shape.joints((0.0, 0.0, 0.0), u.eval(t)),
                    None => schedule.eval(t),
                };
                for (i, b) in blend.iter().enumerate() {
                    let (p, v, a) = b.eval(t);
                    q[i] += p;
                    qd[i] += v;
                    qdd[i] += a;
                }
                Prescribed::Kinematics((q, qd, qdd))
            }
        }
    }

    /// Applies `cmd` at time `t`, the actuated joints being at `(qa, qda)`.
    pub fn command(
        &mut self,
        cmd: &SpineCommand,
        t: f64,
        qa: &[f64],
        qda: &[f64],
        chain: &LinkChain,
        servo_frequency: f64,
    ) -> Result<(), CouplingError> {
        let bad = |message: String| CouplingError::InvalidCommand { t, message };
        if let SpineCommand::JointAngles { angles } = cmd {
            if let Some(a) = angles.iter().find(|a| !a.is_finite()) {
                return Err(bad(format!("joint angle {a} is not finite")));
            }
            *self = SpineDrive::Servo { setpoint: *angles };
            return Ok(());
        }
        // A schedule: continue the current one, or start one from the current state.
        let mut next = match self {
            SpineDrive::Scheduled { schedule, .. } => schedule.clone(),
            SpineDrive::Servo { .. } => {
                SpineSchedule::straight(chain).map_err(|e| bad(e.to_string()))?
            }
        };
        let mut undulation = None;
        let blend_time = match *cmd {
            SpineCommand::JointAngles { .. } => unreachable!("handled above"),
            SpineCommand::TailRoot { angle, ramp_time } => {
                next.command_tail_root(t, angle, ramp_time)
                    .map_err(|e| bad(e.to_string()))?;
                ramp_time
            }
            SpineCommand::CStart {
                theta_max,
                duration,
            } => {
                next.command_c_start(t, theta_max, duration)
                    .map_err(|e| bad(e.to_string()))?;
                duration / 4.0
            }
            SpineCommand::Undulate {
                amplitude,
                frequency,
            } => {
                if !amplitude.is_finite() || amplitude.abs() > NAVIGATION_LIMIT {
                    return Err(bad(format!(
                        "undulation amplitude {amplitude} rad exceeds ±{NAVIGATION_LIMIT_DEG}°"
                    )));
                }
                if !(frequency.is_finite() && frequency > 0.0) {
                    return Err(bad(format!(
                        "undulation frequency {frequency} Hz must be > 0"
                    )));
                }
                undulation = Some(Undulation {
                    t0: t,
                    amplitude,
                    frequency,
                });
                1.0 / frequency
            }
        };
        // The offset between where the joints are and where the new schedule starts.
        let current = self.eval(t, qa, qda, servo_frequency);
        let mut candidate = SpineDrive::Scheduled {
            schedule: next,
            undulation,
            blend: Vec::new(),
        };
        let Prescribed::Kinematics((qs, qds, qdds)) = candidate.eval(t, qa, qda, servo_frequency)
        else {
            unreachable!("a schedule prescribes kinematics")
        };
        let qdd_now = match current {
            Prescribed::Kinematics((_, _, a)) | Prescribed::Accelerations(a) => a,
        };
        if let SpineDrive::Scheduled { blend, .. } = &mut candidate {
            *blend = (0..N_ACTUATED)
                .map(|i| {
                    let start = (qa[i] - qs[i], qda[i] - qds[i], qdd_now[i] - qdds[i]);
                    QuinticSegment::new(t, blend_time.max(1e-3), start, 0.0)
                })
                .collect();
        }
        *self = candidate;
        Ok(())
    }
}

/// The joint-angle setpoints that spine commands prescribe over time, for a
/// guidance loop outside the simulation (BioFishPilot.fmu): the drive the
/// simulation runs, stepped along the pilot's own record of the joints. The
/// joints are taken to be where the drive last put them (exact for schedules;
/// a joint-angle command is taken as reached).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpineSetpoints {
    drive: SpineDrive,
    chain: LinkChain,
    servo_frequency: f64,
    q: [f64; N_ACTUATED],
    qd: [f64; N_ACTUATED],
}

impl SpineSetpoints {
    /// A straight spine of `chain`, at rest.
    pub fn new(chain: LinkChain, servo_frequency: f64) -> Self {
        Self {
            drive: SpineDrive::straight(),
            chain,
            servo_frequency,
            q: [0.0; N_ACTUATED],
            qd: [0.0; N_ACTUATED],
        }
    }

    /// Applies `cmd` from time `t` on, as [`crate::coupling::Simulation::command`] does.
    pub fn command(&mut self, cmd: &SpineCommand, t: f64) -> Result<(), CouplingError> {
        let mut drive = self.drive.clone();
        drive.command(cmd, t, &self.q, &self.qd, &self.chain, self.servo_frequency)?;
        self.drive = drive;
        Ok(())
    }

    /// The setpoints q1…q6 at `t`, rad; the joints are recorded there.
    pub fn at(&mut self, t: f64) -> [f64; N_ACTUATED] {
        match self.drive.eval(t, &self.q, &self.qd, self.servo_frequency) {
            Prescribed::Kinematics((q, qd, _)) => {
                self.q = q;
                self.qd = qd;
            }
            Prescribed::Accelerations(_) => {
                if let SpineDrive::Servo { setpoint } = &self.drive {
                    self.q = *setpoint;
                    self.qd = [0.0; N_ACTUATED];
                }
            }
        }
        self.q
    }
}
