//! The FMI 2.0 Co-Simulation call-sequence state machine.
//!
//! Each instance is in exactly one [`State`]; every exported function has one
//! allowed-state mask ([`Function::allowed`]), read off the Co-Simulation state
//! diagram and the table of allowed calls (FMI 2.0 standard, section 4.2.4).
//! A call outside its mask is refused with `fmi2Error` and the log message
//! "Illegal call sequence"; the instance keeps its state, so the importer can
//! go on with a legal call.
//!
//! ## Reference
//! Modelica Association, *Functional Mock-up Interface for Model Exchange and
//! Co-Simulation 2.0*, section 4.2.4 (state machine of the calling sequence
//! from master to slave); the masks follow the layout of the Reference FMUs'
//! `fmi2Functions.c`.

use serde::{Deserialize, Serialize};

/// The states of a Co-Simulation slave (FMI 2.0, figure 10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    StartAndEnd,
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// This state's bit in a [`Mask`].
    pub const fn bit(self) -> Mask {
        Mask(1 << self as u16)
    }

    /// The name used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "startAndEnd",
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    pub const fn or(self, other: Mask) -> Mask {
        Mask(self.0 | other.0)
    }

    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit().0 != 0
    }
}

const fn any(states: &[State]) -> Mask {
    let mut mask = Mask(0);
    let mut i = 0;
    while i < states.len() {
        mask = mask.or(states[i].bit());
        i += 1;
    }
    mask
}

use State::*;

/// Every state in which an instance exists and is not broken beyond reset.
const ALIVE: Mask = any(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// States in which variable values can be read.
const READABLE: Mask = any(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// States in which variables (inputs, and parameters before initialization ends) can be set.
const WRITABLE: Mask = any(&[Instantiated, InitializationMode, StepComplete]);

/// The exported functions of the Co-Simulation API that take an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// The states in which this function may be called.
    pub const fn allowed(self) -> Mask {
        match self {
            Function::SetDebugLogging => ALIVE.or(StepInProgress.bit()),
            Function::FreeInstance => ALIVE.or(Fatal.bit()),
            Function::SetupExperiment | Function::EnterInitializationMode => Instantiated.bit(),
            Function::ExitInitializationMode => InitializationMode.bit(),
            Function::Terminate => StepComplete.bit().or(StepFailed.bit()),
            Function::Reset => ALIVE,
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => READABLE,
            Function::SetReal
            | Function::SetInteger
            | Function::SetBoolean
            | Function::SetString
            | Function::SetRealInputDerivatives => WRITABLE,
            Function::GetFmuState
            | Function::SetFmuState
            | Function::FreeFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => ALIVE,
            Function::GetRealOutputDerivatives => {
                any(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Function::DoStep => StepComplete.bit(),
            Function::CancelStep => StepInProgress.bit(),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => {
                any(&[StepComplete, StepInProgress, StepFailed, Terminated])
            }
        }
    }

    /// The C name, for log messages.
    pub fn c_name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFmuState => "fmi2GetFMUstate",
            Function::SetFmuState => "fmi2SetFMUstate",
            Function::FreeFmuState => "fmi2FreeFMUstate",
            Function::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFmuState => "fmi2SerializeFMUstate",
            Function::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        let m = Function::DoStep.allowed();
        assert!(m.contains(StepComplete));
        for s in [
            Instantiated,
            InitializationMode,
            StepFailed,
            Terminated,
            Error,
        ] {
            assert!(!m.contains(s), "{s:?}");
        }
    }

    #[test]
    fn free_is_allowed_after_fatal_but_reset_is_not() {
        assert!(Function::FreeInstance.allowed().contains(Fatal));
        assert!(!Function::Reset.allowed().contains(Fatal));
        assert!(Function::Reset.allowed().contains(Error));
    }

    #[test]
    fn values_are_not_readable_before_initialization_mode() {
        assert!(!Function::GetReal.allowed().contains(Instantiated));
        assert!(Function::GetReal.allowed().contains(InitializationMode));
        assert!(Function::SetReal.allowed().contains(Instantiated));
        assert!(!Function::SetReal.allowed().contains(Terminated));
    }
}
