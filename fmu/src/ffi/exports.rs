//! The exported FMI 2.0 Co-Simulation functions (`fmi2Functions.h`).
//!
//! Each converts its C arguments with the helpers of [`super::boundary`] and
//! calls one safe [`Instance`] method inside the panic boundary.

#![allow(clippy::missing_safety_doc)] // the contract is the FMI standard's, see `ffi`

use std::ffi::c_char;

use super::boundary::*;
use super::types::*;
use crate::instance::{Instance, InstantiateArgs};
use crate::state::Function;
use crate::Status;

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    guard(c"default".as_ptr(), || c"default".as_ptr())
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    guard(c"2.0".as_ptr(), || c"2.0".as_ptr())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let f = Function::SetDebugLogging;
    with_instance(c, f, |inst| {
        let Some(ptrs) = slice(categories, n_categories) else {
            return null_argument(inst, f, "categories");
        };
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            match string(p) {
                Some(Ok(s)) => names.push(s),
                Some(Err(_)) => {
                    return inst.fail(
                        Status::Error,
                        "fmi2SetDebugLogging: a category name is not UTF-8",
                    )
                }
                None => return null_argument(inst, f, "categories[i]"),
            }
        }
        inst.set_debug_logging(logging_on != FMI2_FALSE, &names)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    guard(std::ptr::null_mut(), || {
        // SAFETY: null or a valid struct, which is copied.
        let Some(functions) = (unsafe { functions.as_ref() }).copied() else {
            return std::ptr::null_mut();
        };
        let name = string(instance_name).and_then(Result::ok);
        let mut logger = logger(&functions, name, logging_on != FMI2_FALSE);
        let guid = string(fmu_guid).and_then(Result::ok);
        let resource_location = match string(fmu_resource_location) {
            None => None,
            Some(Ok(s)) => Some(s),
            Some(Err(_)) => {
                logger.status(
                    Status::Error,
                    "fmi2Instantiate: fmuResourceLocation is not UTF-8",
                );
                return std::ptr::null_mut();
            }
        };
        let args = InstantiateArgs {
            name,
            fmu_type,
            guid,
            resource_location,
        };
        match Instance::instantiate(args, logger) {
            Some(inst) => into_component(inst),
            None => std::ptr::null_mut(),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    guard((), || free_component(c))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance(c, Function::SetupExperiment, |inst| {
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        inst.setup_experiment(start_time, stop)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        Function::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        Function::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, Function::Terminate, Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, Function::Reset, Instance::reset)
}

/// The value references and the value buffer of a get/set call, or the
/// logged null-pointer error.
unsafe fn arrays<'a, T>(
    inst: &mut Instance,
    f: Function,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
) -> Result<(&'a [u32], &'a [T]), Status> {
    let vrs = slice(vr, nvr).ok_or_else(|| null_argument(inst, f, "vr"))?;
    let values = slice(value, nvr).ok_or_else(|| null_argument(inst, f, "value"))?;
    Ok((vrs, values))
}

unsafe fn arrays_mut<'a, T>(
    inst: &mut Instance,
    f: Function,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    let vrs = slice(vr, nvr).ok_or_else(|| null_argument(inst, f, "vr"))?;
    let values = slice_mut(value, nvr).ok_or_else(|| null_argument(inst, f, "value"))?;
    Ok((vrs, values))
}

/// An exported `fmi2Get*`/`fmi2Set*` whose values map one to one onto an
/// [`Instance`] method taking `(&[u32], &[T])` (with [`arrays`]) or
/// `(&[u32], &mut [T])` (with [`arrays_mut`]).
macro_rules! value_access {
    ($name:ident, $value:ty, $f:expr, $arrays:ident, $method:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: $value,
        ) -> Fmi2Status {
            let f = $f;
            with_instance(c, f, |inst| match $arrays(inst, f, vr, nvr, value) {
                Ok((vrs, values)) => inst.$method(vrs, values),
                Err(s) => s,
            })
        }
    };
}

value_access!(
    fmi2GetReal,
    *mut Fmi2Real,
    Function::GetReal,
    arrays_mut,
    get_real
);
value_access!(
    fmi2GetInteger,
    *mut Fmi2Integer,
    Function::GetInteger,
    arrays_mut,
    get_integer
);
value_access!(
    fmi2SetReal,
    *const Fmi2Real,
    Function::SetReal,
    arrays,
    set_real
);
value_access!(
    fmi2SetInteger,
    *const Fmi2Integer,
    Function::SetInteger,
    arrays,
    set_integer
);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let f = Function::GetBoolean;
    with_instance(c, f, |inst| match arrays_mut(inst, f, vr, nvr, value) {
        Ok((vrs, _)) => inst.get_boolean(vrs),
        Err(s) => s,
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let f = Function::GetString;
    with_instance(c, f, |inst| match arrays_mut(inst, f, vr, nvr, value) {
        Ok((vrs, values)) => match inst.get_string(vrs) {
            Ok(strings) => {
                for (slot, s) in values.iter_mut().zip(strings) {
                    *slot = s.as_ptr();
                }
                Status::Ok
            }
            Err(s) => s,
        },
        Err(s) => s,
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    let f = Function::SetBoolean;
    with_instance(c, f, |inst| match arrays(inst, f, vr, nvr, value) {
        Ok((vrs, _)) => inst.set_boolean(vrs),
        Err(s) => s,
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    let f = Function::SetString;
    with_instance(c, f, |inst| match arrays(inst, f, vr, nvr, value) {
        Ok((vrs, ptrs)) => {
            let mut values = Vec::with_capacity(ptrs.len());
            for &p in ptrs {
                match string(p) {
                    Some(Ok(s)) => values.push(s),
                    Some(Err(_)) => {
                        return inst.fail(Status::Error, "fmi2SetString: value is not UTF-8")
                    }
                    None => return null_argument(inst, f, "value[i]"),
                }
            }
            inst.set_string(vrs, &values)
        }
        Err(s) => s,
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let f = Function::GetFmuState;
    with_instance(c, f, |inst| {
        if state.is_null() {
            return null_argument(inst, f, "FMUstate");
        }
        let snap = inst.snapshot();
        // SAFETY: `state` is non-null and valid for reads and writes.
        let existing = unsafe { *state };
        match snapshot(existing) {
            Some(old) => *old = snap,
            None => {
                write(state, into_state(snap));
            }
        }
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let f = Function::SetFmuState;
    with_instance(c, f, |inst| match snapshot(state) {
        Some(snap) => inst.restore(snap),
        None => null_argument(inst, f, "FMUstate"),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let f = Function::FreeFmuState;
    with_instance(c, f, |inst| {
        if state.is_null() {
            return null_argument(inst, f, "FMUstate");
        }
        // SAFETY: `state` is non-null and valid for reads and writes.
        unsafe {
            free_state(*state);
            *state = std::ptr::null_mut();
        }
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    let f = Function::SerializedFmuStateSize;
    with_instance(c, f, |inst| {
        let Some(snap) = snapshot(state) else {
            return null_argument(inst, f, "FMUstate");
        };
        match inst.serialize(snap) {
            Ok(bytes) if write(size, bytes.len()) => Status::Ok,
            Ok(_) => null_argument(inst, f, "size"),
            Err(s) => s,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    serialized: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    let f = Function::SerializeFmuState;
    with_instance(c, f, |inst| {
        let Some(snap) = snapshot(state) else {
            return null_argument(inst, f, "FMUstate");
        };
        let bytes = match inst.serialize(snap) {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size < bytes.len() {
            return inst.fail(
                Status::Error,
                format!("fmi2SerializeFMUstate: buffer of {size} bytes is smaller than the state's {} bytes", bytes.len()),
            );
        }
        let Some(out) = slice_mut(serialized.cast::<u8>(), bytes.len()) else {
            return null_argument(inst, f, "serializedState");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    serialized: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let f = Function::DeSerializeFmuState;
    with_instance(c, f, |inst| {
        let Some(bytes) = slice(serialized.cast::<u8>(), size) else {
            return null_argument(inst, f, "serializedState");
        };
        if state.is_null() {
            return null_argument(inst, f, "FMUstate");
        }
        let snap = match inst.deserialize(bytes) {
            Ok(s) => s,
            Err(s) => return s,
        };
        // SAFETY: `state` is non-null and valid for reads and writes.
        let existing = unsafe { *state };
        match snapshot(existing) {
            Some(old) => *old = snap,
            None => {
                write(state, into_state(snap));
            }
        }
        Status::Ok
    })
}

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
    with_instance(c, Function::GetDirectionalDerivative, |inst| {
        inst.fail(
            Status::Error,
            "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance(c, Function::SetRealInputDerivatives, |inst| {
        inst.fail(
            Status::Error,
            "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false)",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance(c, Function::GetRealOutputDerivatives, |inst| {
        inst.fail(
            Status::Error,
            "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, Function::DoStep, |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    // fmi2DoStep never returns fmi2Pending, so there is never a step to cancel:
    // the state check refuses every call.
    with_instance(c, Function::CancelStep, |_| Status::Error)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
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

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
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

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    let f = Function::GetIntegerStatus;
    with_instance(c, f, |inst| unsupported_kind(inst, f, kind))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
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

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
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

fn unsupported_kind(inst: &mut Instance, f: Function, kind: Fmi2StatusKind) -> Status {
    inst.fail(
        Status::Discard,
        format!("{}: status kind {kind} is not provided", f.c_name()),
    )
}
