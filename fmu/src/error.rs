//! Why an FMI call failed, as one typed error.
//!
//! The safe layer ([`Instance`](crate::instance::Instance), [`Parameters`],
//! [`mission`](crate::mission), [`uri`](crate::uri), [`Model`](crate::model::Model))
//! returns [`FmuError`]; the instance turns it into the importer's log
//! message (`"fmi2Xxx: {error}"`) and the status [`FmuError::status`] at the
//! boundary of each call.
//!
//! [`Parameters`]: crate::parameters::Parameters

use std::borrow::Cow;

use biofish::check::InvalidParameter;
use biofish::coupling::CouplingError;
use thiserror::Error;

use crate::variables::{CURRENT_LIMIT, JOINT_ANGLE_LIMIT};
use crate::Status;

/// An error of the FMU's safe layer, carrying what the importer's log needs:
/// the variable, its value reference or value, the state.
#[derive(Debug, Error)]
pub enum FmuError {
    /// `fmi2Instantiate` got no instance name.
    #[error("instanceName must be a non-empty string")]
    InstanceName,
    /// `fmi2Instantiate` asked for Model Exchange.
    #[error(
        "fmuType {fmu_type} is not supported: BioFish is a Co-Simulation FMU (fmi2CoSimulation = 1)"
    )]
    FmuType {
        /// The `fmi2Type` passed.
        fmu_type: i32,
    },
    /// `fmi2Instantiate` got the GUID of another model description.
    #[error(
        "wrong GUID {got:?}: this binary is {expected}; the modelDescription.xml does not belong to it"
    )]
    Guid {
        /// The GUID passed (`"(null)"` when none).
        got: String,
        /// This binary's GUID.
        expected: String,
    },
    /// The call is not allowed in the instance's current state.
    #[error("Illegal call sequence: not allowed in state {state}")]
    IllegalCall {
        /// The state's name (`"Instantiated"`, …).
        state: &'static str,
    },
    /// No variable has this value reference.
    #[error("unknown value reference {vr}")]
    UnknownValueReference {
        /// The value reference the importer passed.
        vr: u32,
    },
    /// The variable exists but is of another type than the call's.
    #[error("variable `{name}` is of type {ty}")]
    WrongType {
        /// The variable's name.
        name: Cow<'static, str>,
        /// Its FMI type (`"Real"`, …).
        ty: &'static str,
    },
    /// An output was set.
    #[error("`{name}` is an output")]
    Output {
        /// The output's name.
        name: Cow<'static, str>,
    },
    /// A parameter was set after initialization.
    #[error(
        "parameter `{name}` is fixed: it can be set only before fmi2ExitInitializationMode (state is {state})"
    )]
    ParameterFixed {
        /// The parameter's name.
        name: Cow<'static, str>,
        /// The instance's state.
        state: &'static str,
    },
    /// A joint-angle input outside the navigation limit; the previous input is kept.
    #[error(
        "`{name}` = {value} rejected: must be finite and within [-{JOINT_ANGLE_LIMIT}, {JOINT_ANGLE_LIMIT}] rad (±{limit_deg}°); the previous input {kept} is kept",
        limit_deg = JOINT_ANGLE_LIMIT.to_degrees()
    )]
    InputRejected {
        /// The input's name.
        name: Cow<'static, str>,
        /// The rejected value, rad.
        value: f64,
        /// The input that stays in force, rad.
        kept: f64,
    },
    /// An ambient-current input that is not finite or makes the current faster
    /// than the limit; the previous input is kept.
    #[error(
        "`{name}` = {value} m/s rejected: must be finite, the current's speed at most {CURRENT_LIMIT} m/s; the previous input {kept} m/s is kept"
    )]
    CurrentRejected {
        /// The input's name.
        name: Cow<'static, str>,
        /// The rejected value, m/s.
        value: f64,
        /// The input that stays in force, m/s.
        kept: f64,
    },
    /// A parameter value rejected by the FMU's own checks (enumerations, drag
    /// coefficients, non-finite Reals).
    #[error(transparent)]
    Parameter(#[from] InvalidParameter),
    /// The simulation rejected its configuration or could not be built.
    #[error(transparent)]
    Simulation(#[from] CouplingError),
    /// `fmi2DoStep` was called at another time than the instance's.
    #[error("currentCommunicationPoint = {t} but the instance is at t = {now}")]
    CommunicationPoint {
        /// The importer's `currentCommunicationPoint`.
        t: f64,
        /// The instance's time.
        now: f64,
    },
    /// The step would end after the experiment's stop time.
    #[error("t + h = {end} is beyond stopTime = {stop} of fmi2SetupExperiment")]
    BeyondStopTime {
        /// The end of the requested step.
        end: f64,
        /// The stop time of `fmi2SetupExperiment`.
        stop: f64,
    },
    /// The step would take more internal steps than one call may
    /// ([`crate::stepping::MAX_SUBSTEPS`]).
    #[error(
        "communicationStepSize = {h} s needs {steps:.3e} internal steps of dt = {dt} s, more than the {max:.0e} one call may take: split it into shorter communication steps"
    )]
    StepTooLong {
        /// The requested communication step.
        h: f64,
        /// The internal time step.
        dt: f64,
        /// The internal steps it would take.
        steps: f64,
        /// The most one call may take.
        max: f64,
    },
    /// The simulation was not built before a step.
    #[error("the simulation was not initialized")]
    NotInitialized,
    /// The solution blew up within a communication step; the step is discarded.
    #[error(
        "the simulation diverged in the step from t = {t} ({source}); last successful time {last_successful_time}"
    )]
    Diverged {
        /// The communication point the step started from.
        t: f64,
        /// The time of the last completed internal step.
        last_successful_time: f64,
        /// The fault.
        source: CouplingError,
    },
    /// The mission script could not be found, loaded or used.
    #[error("mission_script = \"{script}\": {message}")]
    Mission {
        /// The `mission_script` parameter as set.
        script: String,
        /// What went wrong.
        message: String,
    },
    /// The resource location is not a local file URI.
    #[error("resource location \"{uri}\": {message}")]
    ResourceLocation {
        /// The URI the importer passed.
        uri: String,
        /// What is wrong with it.
        message: String,
    },
    /// `fmi2SetDebugLogging` named a category the FMU does not have.
    #[error("unknown log category \"{name}\"; known: {known}")]
    LogCategory {
        /// The name the importer passed.
        name: String,
        /// The known categories, comma-separated.
        known: String,
    },
    /// A new parameter value was refused; every parameter keeps its previous value.
    #[error("{0}; the previous value is kept")]
    Kept(Box<FmuError>),
    /// An FMU state could not be written or read back.
    #[error("serialized FMU state: {0}")]
    FmuState(String),
    /// The snapshot file could not be written.
    #[error("snapshot_file = \"{file}\": {message}")]
    Snapshots {
        /// The parameter's value.
        file: String,
        /// What went wrong.
        message: String,
    },
}

impl FmuError {
    /// `error`, with the note that the previous parameter values stay.
    pub fn kept(error: FmuError) -> Self {
        FmuError::Kept(Box::new(error))
    }

    /// The status the FMI call returns with this error. Every error of the
    /// safe layer is `fmi2Error` except a diverging step, `fmi2Discard` (the
    /// importer may retry from a saved state).
    pub fn status(&self) -> Status {
        match self {
            FmuError::Diverged { .. } => Status::Discard,
            FmuError::Kept(e) => e.status(),
            _ => Status::Error,
        }
    }
}
