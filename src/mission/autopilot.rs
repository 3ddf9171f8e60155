//! One guidance exchange between a [`Pilot`] and a [`Simulation`]: the closed
//! loop's only copy, used by the command line's missions ([`super::run_mission`])
//! and by BioFish.fmu's `mission_script`.
//!
//! 1. the pilot sees the current outputs and may return a command;
//! 2. the simulation checks and applies it;
//! 3. a command the simulation rejects disables the script with its
//!    `file:line` (the guidance `update` that returned it), as a script error
//!    does;
//! 4. a disabled script gets the straight, zero-deflection fallback command
//!    once; the vehicle keeps running.

use crate::coupling::{CouplingError, Simulation};
use crate::scripting::{LogEntry, Pilot};

/// What one exchange did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Exchange {
    /// Messages the script logged (and the note that it was disabled).
    pub log: Vec<LogEntry>,
    /// The script's `file:line: message` when it was disabled in this exchange.
    pub disabled: Option<String>,
}

/// Runs guidance on the simulation's current outputs and applies its command.
/// Call it at t = 0 and after every internal step. The error is the
/// simulation refusing the fallback command, which is within every limit.
pub fn fly(pilot: &mut Pilot, sim: &mut Simulation) -> Result<Exchange, CouplingError> {
    let was_running = pilot.fault().is_none();
    if let Some(cmd) = pilot.update(sim.outputs()) {
        // A command from a running script, or the fallback of a disabled one.
        let scripted = pilot.fault().is_none();
        match sim.command(cmd) {
            Ok(()) => {}
            Err(e) if scripted => {
                pilot.reject(sim.time(), &e);
                if let Some(fallback) = pilot.update(sim.outputs()) {
                    sim.command(fallback)?;
                }
            }
            Err(e) => return Err(e),
        }
    }
    Ok(Exchange {
        log: pilot.take_log(),
        disabled: pilot.fault().filter(|_| was_running).map(str::to_owned),
    })
}
