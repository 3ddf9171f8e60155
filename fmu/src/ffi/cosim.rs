//! The exported Co-Simulation functions: the step, its status, and the
//! derivative functions this FMU does not provide.

#![allow(clippy::missing_safety_doc)] // the contract is the FMI standard's, see `ffi`

use super::boundary::*;
use super::types::*;
use crate::instance::Instance;
use crate::state::Function;
use crate::Status;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _v_unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(c, Function::GetDirectionalDerivative, |inst| {
            inst.fail(
                Status::Error,
                "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(c, Function::SetRealInputDerivatives, |inst| {
            inst.fail(
                Status::Error,
                "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false)",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(c, Function::GetRealOutputDerivatives, |inst| {
            inst.fail(
                Status::Error,
                "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(c, Function::DoStep, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        // fmi2DoStep never returns fmi2Pending, so there is never a step to cancel:
        // the state check refuses every call.
        with_instance(c, Function::CancelStep, |_| Status::Error)
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetStatus;
        with_instance(c, f, |inst| {
            if kind != FMI2_DO_STEP_STATUS {
                return unsupported_kind(inst, f, kind);
            }
            // Steps run synchronously: there is never a pending step.
            let status = if inst.terminate_requested() {
                Status::Discard
            } else {
                Status::Ok
            };
            if write(value, status as Fmi2Status) {
                Status::Ok
            } else {
                null_argument(inst, f, "value")
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetRealStatus;
        with_instance(c, f, |inst| {
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return unsupported_kind(inst, f, kind);
            }
            if write(value, inst.last_successful_time()) {
                Status::Ok
            } else {
                null_argument(inst, f, "value")
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetIntegerStatus;
        with_instance(c, f, |inst| unsupported_kind(inst, f, kind))
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetBooleanStatus;
        with_instance(c, f, |inst| {
            if kind != FMI2_TERMINATED {
                return unsupported_kind(inst, f, kind);
            }
            let terminated = if inst.terminate_requested() {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            };
            if write(value, terminated) {
                Status::Ok
            } else {
                null_argument(inst, f, "value")
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetStringStatus;
        with_instance(c, f, |inst| {
            if kind != FMI2_PENDING_STATUS {
                return unsupported_kind(inst, f, kind);
            }
            // No step is ever pending.
            if write(value, c"no pending step".as_ptr()) {
                Status::Ok
            } else {
                null_argument(inst, f, "value")
            }
        })
    }
}

fn unsupported_kind(inst: &mut Instance, f: Function, kind: Fmi2StatusKind) -> Status {
    inst.fail(
        Status::Discard,
        format!("{}: status kind {kind} is not provided", f.c_name()),
    )
}
