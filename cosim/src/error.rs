//! The master's errors: each names what failed (the system file's key, the
//! FMU instance) and carries the FMU's own log message.

use thiserror::Error;

/// Errors of loading and running a system.
#[derive(Debug, Error)]
pub enum CosimError {
    /// The system file is malformed, or names something the FMUs do not have:
    /// `system.lua: connections[3].to: no variable "joint_angle[7]" in fish (BioFish.fmu)`.
    #[error("{file}: {key}: {message}")]
    System {
        /// The system file.
        file: String,
        /// The key in it (`connections[3].to`).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// An FMU could not be loaded or instantiated.
    #[error("{instance} ({path}): cannot load the FMU: {message}")]
    Load {
        /// The instance name.
        instance: String,
        /// The FMU file.
        path: String,
        /// What went wrong (the importer's and the FMU's messages).
        message: String,
    },
    /// An FMU call failed: the instance, the call, the status and the FMU's log.
    #[error("{instance}: {call} returned {status} at t = {time}{}", log_suffix(.log))]
    Fmu {
        /// The instance name.
        instance: String,
        /// The FMI call (`fmi2DoStep`).
        call: String,
        /// The status (`fmi2Error`, `fmi2Discard`, ...).
        status: String,
        /// The communication point.
        time: f64,
        /// The FMU's log messages of the call.
        log: Vec<String>,
    },
    /// A step was still discarded at the smallest step allowed.
    #[error("{instance}: fmi2DoStep returned fmi2Discard at t = {time} with the smallest step {min_step} s (rollback.min_step){}", log_suffix(.log))]
    StepFloor {
        /// The instance that discarded.
        instance: String,
        /// The communication point.
        time: f64,
        /// The floor.
        min_step: f64,
        /// The FMU's log messages.
        log: Vec<String>,
    },
    /// The `on_step` callback failed (`file:line: message`).
    #[error("on_step at t = {time}: {message}")]
    Callback {
        /// The communication point.
        time: f64,
        /// The script's message.
        message: String,
    },
    /// Writing results (CSV, plots, JSON, SSP) failed.
    #[error("{path}: {message}")]
    Output {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

fn log_suffix(log: &[String]) -> String {
    if log.is_empty() {
        String::new()
    } else {
        format!(": {}", log.join("; "))
    }
}

impl CosimError {
    /// An output error for `path`.
    pub fn output(path: &std::path::Path, e: impl std::fmt::Display) -> CosimError {
        CosimError::Output {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
