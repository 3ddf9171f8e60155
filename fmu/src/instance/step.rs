//! `fmi2DoStep`: one communication step served by fixed internal steps.

use biofish::check;
use biofish::coupling::{CouplingError, Simulation, SpineCommand};
use biofish::mission;
use biofish::outputs::Sample;

use super::Instance;
use crate::state::State;
use crate::stepping::{next_substep, ABSORB, MAX_SUBSTEPS};
use crate::variables::{self, Type};
use crate::{FmuError, Status};

/// The C name of the call, the prefix of its log messages.
const F: &str = "fmi2DoStep";

impl Instance {
    /// `fmi2DoStep`: advances from `t` to `t + h` (see [`crate::stepping`]).
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if self.kind == crate::pilot::Kind::Pilot {
            return self.pilot_do_step(t, h);
        }
        if let Err(e) = check::positive("communicationStepSize", h) {
            return self.fail_with(F, e.into());
        }
        let dt = self.model.params.config.dt;
        if h / dt > MAX_SUBSTEPS {
            let (steps, max) = (h / dt, MAX_SUBSTEPS);
            return self.fail_with(F, FmuError::StepTooLong { h, dt, steps, max });
        }
        let now = self.model.time;
        let tolerance = (1e-12 * now.abs().max(1.0)).max(ABSORB * dt);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return self.fail_with(F, FmuError::CommunicationPoint { t, now });
        }
        if let Some(stop) = self.model.stop_time {
            if t + h > stop + tolerance {
                return self.fail_with(F, FmuError::BeyondStopTime { end: t + h, stop });
            }
        }
        let start = self.model.start_time;
        let inputs = self.model.inputs;
        let current = self.model.current;
        let mut faulted = false;
        let target = t + h - start;
        loop {
            let Some(sim) = self.model.sim.as_mut() else {
                return self.fail_with(F, FmuError::NotInitialized);
            };
            if let Err(e) = sim.set_current(current[0], current[1]) {
                return self.fail_with(F, e.into());
            }
            if self.pilot.is_none() && self.model.command_pending {
                if let Err(e) = sim.command(SpineCommand::JointAngles { angles: inputs }) {
                    return self.fail_with(F, e.into());
                }
                self.model.command_pending = false;
            }
            let Some(step) = next_substep(target - sim.time(), dt) else {
                break;
            };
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
                    let last_successful_time = start + reached;
                    return self.fail_with(
                        F,
                        FmuError::Diverged {
                            t,
                            last_successful_time,
                            source: e,
                        },
                    );
                }
                self.model.state = State::Error;
                return self.fail_with(F, e.into());
            }
            faulted |= self.fly();
            faulted |= self.record_snapshot();
        }
        self.model.time = t + h;
        self.model.last_successful_time = t + h;
        if faulted {
            Status::Warning
        } else {
            Status::Ok
        }
    }

    /// Runs the mission's guidance on the current outputs (it samples at its own
    /// rate) and applies its command ([`biofish::mission::fly`], the loop the
    /// command line runs too). Returns true when the script failed in this
    /// call: it is then disabled and the vehicle goes straight.
    pub(super) fn fly(&mut self) -> bool {
        let (Some(pilot), Some(sim)) = (self.pilot.as_mut(), self.model.sim.as_mut()) else {
            return false;
        };
        let exchange = match mission::fly(pilot, sim) {
            Ok(exchange) => exchange,
            Err(e) => {
                // The fallback is within every limit; say so if it is not.
                self.logger.status(
                    Status::Warning,
                    &format!("mission: the straight fallback command was refused: {e}"),
                );
                return true;
            }
        };
        for entry in exchange.log {
            self.logger
                .event(&format!("mission (t = {} s): {}", entry.t, entry.message));
        }
        match exchange.disabled {
            Some(message) => {
                self.logger.status(
                    Status::Warning,
                    &format!("mission script disabled: {message}; the vehicle continues on the straight, zero-deflection command"),
                );
                true
            }
            None => false,
        }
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
    let sample = Sample::new(sim.outputs(), None);
    variables::VARIABLES
        .iter()
        .filter(|v| v.ty() == Type::Real)
        .find_map(|v| match v.read(&sample) {
            Some(x) if !x.is_finite() => Some(CouplingError::NonFinite {
                t: sim.time(),
                what: format!("output `{}` = {x}", v.name),
            }),
            _ => None,
        })
}
