//! How one communication step of any length h > 0 is served by the fixed
//! internal time step Δt (`dt`).
//!
//! Rule: whole internal steps of Δt, the last one shortened to land exactly on
//! the communication point. A remainder shorter than [`ABSORB`]·Δt is not
//! stepped (it is absorbed: the simulation lags the communication point by less
//! than that, and the next step catches up, so the lag never accumulates); a
//! remainder up to (1 + [`ABSORB`])·Δt is taken as one step, so that round-off
//! in `t + n·Δt` never produces a sliver step.
//!
//! ## Reference
//! FMI 2.0 standard, section 4.2.2 (`fmi2DoStep`: the slave advances from
//! `currentCommunicationPoint` by `communicationStepSize` > 0, and with
//! canHandleVariableCommunicationStepSize any such size is allowed).

/// Relative size, against Δt, of a remainder that is absorbed rather than stepped.
pub const ABSORB: f64 = 1e-6;

/// The most internal steps one communication step may take. A longer step is
/// refused rather than run for days (10⁷ steps of the default Δt = 2.5 ms are
/// 7 hours of simulated time), or forever once t/Δt passes 2⁵² and t + Δt
/// rounds to t; the importer can split it into shorter communication steps.
pub const MAX_SUBSTEPS: f64 = 1e7;

/// The length of the next internal step when `remaining` seconds are left to
/// the communication point, or `None` when the step is done.
pub fn next_substep(remaining: f64, dt: f64) -> Option<f64> {
    if remaining <= ABSORB * dt {
        None
    } else if remaining <= dt * (1.0 + ABSORB) {
        Some(remaining)
    } else {
        Some(dt)
    }
}

/// The internal steps that serve a communication step `h` (used by tests and docs).
pub fn plan(h: f64, dt: f64) -> Vec<f64> {
    let mut t = 0.0;
    let mut steps = Vec::new();
    while let Some(s) = next_substep(h - t, dt) {
        steps.push(s);
        t += s;
    }
    steps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_multiple_of_dt_is_whole_steps() {
        let steps = plan(0.05, 0.0025);
        assert_eq!(steps.len(), 20);
        // The sum lands on h to round-off (20 additions: a few ulp of 0.05).
        assert!((steps.iter().sum::<f64>() - 0.05).abs() < 1e-15);
    }

    #[test]
    fn the_last_step_is_shortened() {
        let steps = plan(0.051, 0.0025);
        assert_eq!(steps.len(), 21);
        assert!((steps[20] - 0.001).abs() < 1e-12, "{}", steps[20]);
    }

    #[test]
    fn steps_shorter_than_dt_are_one_step() {
        assert_eq!(plan(0.001, 0.0025), vec![0.001]);
    }

    #[test]
    fn a_sliver_is_absorbed() {
        let dt = 0.0025;
        let steps = plan(2.0 * dt + 1e-3 * ABSORB * dt, dt);
        assert_eq!(steps.len(), 2);
    }
}
