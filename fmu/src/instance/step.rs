//! `fmi2DoStep`: one communication step served by fixed internal steps.

use biofish::coupling::{CouplingError, Simulation, SpineCommand};

use super::Instance;
use crate::state::State;
use crate::stepping::{next_substep, ABSORB};
use crate::variables::{self, Access};
use crate::Status;

impl Instance {
    /// `fmi2DoStep`: advances from `t` to `t + h` (see [`crate::stepping`]).
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                format!("fmi2DoStep: communicationStepSize h = {h} must be finite and > 0"),
            );
        }
        let dt = self.model.params.config.dt;
        let now = self.model.time;
        let tolerance = (1e-12 * now.abs().max(1.0)).max(ABSORB * dt);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return self.fail(
                Status::Error,
                format!(
                    "fmi2DoStep: currentCommunicationPoint = {t} but the instance is at t = {now}"
                ),
            );
        }
        if let Some(stop) = self.model.stop_time {
            if t + h > stop + tolerance {
                return self.fail(
                    Status::Error,
                    format!(
                        "fmi2DoStep: t + h = {} is beyond stopTime = {stop} of fmi2SetupExperiment",
                        t + h
                    ),
                );
            }
        }
        let start = self.model.start_time;
        let inputs = self.model.inputs;
        let Some(sim) = self.model.sim.as_mut() else {
            return self.fail(
                Status::Error,
                "fmi2DoStep: the simulation was not initialized",
            );
        };
        if self.model.command_pending {
            if let Err(e) = sim.command(SpineCommand::JointAngles { angles: inputs }) {
                return self.fail(Status::Error, format!("fmi2DoStep: {e}"));
            }
            self.model.command_pending = false;
        }
        let target = t + h - start;
        while let Some(step) = next_substep(target - sim.time(), dt) {
            let reached = sim.time();
            let failure = match sim.step_by(step) {
                Ok(()) => non_finite_output(sim),
                Err(e) => Some(e),
            };
            if let Some(e) = failure {
                let discard = is_divergence(&e);
                self.model.last_successful_time = start + reached;
                if discard {
                    self.model.state = State::StepFailed;
                    self.model.terminate_requested = true;
                    return self.fail(
                        Status::Discard,
                        format!(
                            "fmi2DoStep: the simulation diverged in the step from t = {t} ({e}); last successful time {}",
                            start + reached
                        ),
                    );
                }
                self.model.state = State::Error;
                return self.fail(Status::Error, format!("fmi2DoStep: {e}"));
            }
        }
        self.model.time = t + h;
        self.model.last_successful_time = t + h;
        Status::Ok
    }
}

/// A step error that means the solution blew up (the step is discarded) rather
/// than a misuse (an error).
fn is_divergence(e: &CouplingError) -> bool {
    matches!(
        e,
        CouplingError::NonFinite { .. }
            | CouplingError::SelfIntersection { .. }
            | CouplingError::VortexInsideBody { .. }
            | CouplingError::Solver { .. }
    )
}

/// The FMU's own guard: every Real output must be finite after a sub-step.
fn non_finite_output(sim: &Simulation) -> Option<CouplingError> {
    let out = sim.outputs();
    variables::VARIABLES.iter().find_map(|v| match v.access {
        Access::RealOutput(get) if !get(out).is_finite() => Some(CouplingError::NonFinite {
            t: sim.time(),
            what: format!("output `{}` = {}", v.name, get(out)),
        }),
        _ => None,
    })
}
