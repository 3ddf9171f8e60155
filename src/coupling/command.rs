//! What the pilot (CLI maneuver, Lua guidance, FMU inputs) asks the spine to do.

use serde::{Deserialize, Serialize};

/// A command to the six actuated joints. It takes effect at the simulation time
/// it is given and holds until the next one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SpineCommand {
    /// Relative joint angles q1…q6, rad, followed by the critically damped servo
    /// of natural frequency `SimConfig::servo_frequency`.
    JointAngles { angles: [f64; 6] },
    /// Ramp the tail-root deflection θ_TEroot (= θ_6) to `angle` over `ramp_time`
    /// with the fifth-order ramp, the spine shaped by Eq. 1 between s1 and s2.
    TailRoot { angle: f64, ramp_time: f64 },
    /// The C-start burst: +θmax, −θmax, +θmax/2, 0 over `duration` (ΔTa).
    CStart { theta_max: f64, duration: f64 },
    /// Continuous undulation: the tail-root deflection θ_TEroot = amplitude·sin(2π f t′)
    /// (t′ from the command), the spine shaped by Eq. 1 (navigation limit ±60°).
    Undulate { amplitude: f64, frequency: f64 },
}
