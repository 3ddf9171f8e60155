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
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        guard(std::ptr::null_mut(), || {
            // SAFETY: null or a valid struct, which is copied.
            let Some(functions) = functions.as_ref().copied() else {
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
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe { guard((), || free_component(c)) }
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
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(c, Function::SetupExperiment, |inst| {
            let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
            inst.setup_experiment(start_time, stop)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(
            c,
            Function::EnterInitializationMode,
            Instance::enter_initialization_mode,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        with_instance(
            c,
            Function::ExitInitializationMode,
            Instance::exit_initialization_mode,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe { with_instance(c, Function::Terminate, Instance::terminate) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe { with_instance(c, Function::Reset, Instance::reset) }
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
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let vrs = slice(vr, nvr).ok_or_else(|| null_argument(inst, f, "vr"))?;
        let values = slice(value, nvr).ok_or_else(|| null_argument(inst, f, "value"))?;
        Ok((vrs, values))
    }
}

unsafe fn arrays_mut<'a, T>(
    inst: &mut Instance,
    f: Function,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let vrs = slice(vr, nvr).ok_or_else(|| null_argument(inst, f, "vr"))?;
        let values = slice_mut(value, nvr).ok_or_else(|| null_argument(inst, f, "value"))?;
        Ok((vrs, values))
    }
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
            // SAFETY: as for the other exports; `$arrays` checks the pointers.
            unsafe {
                with_instance(c, f, |inst| match $arrays(inst, f, vr, nvr, value) {
                    Ok((vrs, values)) => inst.$method(vrs, values),
                    Err(s) => s,
                })
            }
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
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetBoolean;
        with_instance(c, f, |inst| match arrays_mut(inst, f, vr, nvr, value) {
            Ok((vrs, _)) => inst.get_boolean(vrs),
            Err(s) => s,
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::SetBoolean;
        with_instance(c, f, |inst| match arrays(inst, f, vr, nvr, value) {
            Ok((vrs, _)) => inst.set_boolean(vrs),
            Err(s) => s,
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
}
