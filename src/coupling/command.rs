//! What the pilot (CLI maneuver, Lua guidance, FMU inputs) asks the spine to do.

use serde::{Deserialize, Serialize};

/// A command to the six actuated joints. It takes effect at the simulation time
/// it is given and holds until the next one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SpineCommand {
    /// Relative joint angles q1…q6, rad, followed by the critically damped servo
    /// of natural frequency `SimConfig::servo_frequency`.
    JointAngles {
        /// The setpoints q1…q6, rad.
        angles: [f64; 6],
    },
    /// Ramp the tail-root deflection θ_TEroot (= θ_6) to `angle` over `ramp_time`
    /// with the fifth-order ramp, the spine shaped by Eq. 1 between s1 and s2.
    TailRoot {
        /// The new tail-root deflection, rad.
        angle: f64,
        /// Duration of the ramp, s.
        ramp_time: f64,
    },
    /// The C-start burst: +θmax, −θmax, +θmax/2, 0 over `duration` (ΔTa).
    CStart {
        /// The first deflection θmax, rad.
        theta_max: f64,
        /// The whole sequence ΔTa, s.
        duration: f64,
    },
    /// Continuous undulation: the tail-root deflection θ_TEroot = amplitude·sin(2π f t′)
    /// (t′ from the command), the spine shaped by Eq. 1 (navigation limit ±60°).
    Undulate {
        /// Amplitude of the tail-root deflection, rad.
        amplitude: f64,
        /// Frequency f, Hz.
        frequency: f64,
    },
}
