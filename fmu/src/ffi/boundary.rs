//! The panic boundary and the pointer helpers.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::types::*;
use crate::instance::{Instance, Snapshot};
use crate::logger::{Logger, Sink};
use crate::state::Function;
use crate::Status;

/// Runs `body`, turning a panic into `fallback`.
pub fn guard<R>(fallback: R, body: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// The instance behind `c`, or `None` for null.
///
/// # Safety
/// `c` is null or a live pointer from `fmi2Instantiate`.
unsafe fn instance<'a>(c: Fmi2Component) -> Option<&'a mut Instance> {
    // SAFETY: by the contract above.
    unsafe { c.cast::<Instance>().as_mut() }
}

/// Runs the body of an exported function that takes an instance: null check,
/// call-sequence check, panic boundary.
///
/// # Safety
/// `c` is null or a live pointer from `fmi2Instantiate`.
pub unsafe fn with_instance(
    c: Fmi2Component,
    f: Function,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    let Some(inst) = (unsafe { instance(c) }) else {
        return Status::Error as Fmi2Status;
    };
    let result = catch_unwind(AssertUnwindSafe(|| match inst.check(f) {
        Ok(()) => body(inst),
        Err(status) => status,
    }));
    let status = match result {
        Ok(status) => status,
        Err(_) => guard(Status::Error, || inst.on_panic(f.c_name())),
    };
    status as Fmi2Status
}

/// Logs a null-pointer argument and returns fmi2Error.
pub fn null_argument(inst: &mut Instance, f: Function, what: &str) -> Status {
    inst.fail(
        Status::Error,
        format!("{}: argument `{what}` is a null pointer", f.c_name()),
    )
}

/// `n` elements at `p`; `None` when `p` is null and `n > 0`.
///
/// # Safety
/// `p` is null or valid for `n` reads.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null and valid for n elements by the contract above.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// `n` writable elements at `p`; `None` when `p` is null and `n > 0`.
///
/// # Safety
/// `p` is null or valid for `n` writes, and not aliased.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null and valid for n elements by the contract above.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A C string as UTF-8; `None` for null, `Some(Err)` for invalid UTF-8.
///
/// # Safety
/// `p` is null or a NUL-terminated string.
pub unsafe fn string<'a>(p: *const c_char) -> Option<Result<&'a str, std::str::Utf8Error>> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated by the contract above.
        Some(unsafe { CStr::from_ptr(p) }.to_str())
    }
}

/// A pointer written into `*out`.
///
/// # Safety
/// `out` is null or valid for one write.
pub unsafe fn write<T>(out: *mut T, value: T) -> bool {
    if out.is_null() {
        false
    } else {
        // SAFETY: non-null and valid by the contract above.
        unsafe { out.write(value) };
        true
    }
}

/// The snapshot behind an `fmi2FMUstate`.
///
/// # Safety
/// `s` is null or a live pointer from `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate`.
pub unsafe fn snapshot<'a>(s: Fmi2FmuState) -> Option<&'a mut Snapshot> {
    // SAFETY: by the contract above.
    unsafe { s.cast::<Snapshot>().as_mut() }
}

/// A new FMU-state pointer owning `snapshot`.
pub fn into_state(snapshot: Snapshot) -> Fmi2FmuState {
    Box::into_raw(Box::new(snapshot)).cast()
}

/// Frees an FMU-state pointer.
///
/// # Safety
/// `s` is null or a live pointer from [`into_state`], not used afterwards.
pub unsafe fn free_state(s: Fmi2FmuState) {
    if !s.is_null() {
        // SAFETY: by the contract above, `s` came from Box::into_raw.
        drop(unsafe { Box::from_raw(s.cast::<Snapshot>()) });
    }
}

/// A new component pointer owning `instance`.
pub fn into_component(instance: Instance) -> Fmi2Component {
    Box::into_raw(Box::new(instance)).cast()
}

/// Frees a component pointer.
///
/// # Safety
/// `c` is null or a live pointer from [`into_component`], not used afterwards.
pub unsafe fn free_component(c: Fmi2Component) {
    if !c.is_null() {
        // SAFETY: by the contract above, `c` came from Box::into_raw.
        drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
    }
}

/// The safe logger for the importer's callbacks: messages go to
/// `functions.logger` with the instance name and the component environment.
pub fn logger(functions: &Fmi2CallbackFunctions, name: Option<&str>, logging_on: bool) -> Logger {
    let Some(callback) = functions.logger else {
        return Logger::new(None, logging_on);
    };
    let env = functions.component_environment;
    let name = to_c(name.unwrap_or(""));
    let sink: Sink = Box::new(move |status, category, message| {
        let category = to_c(category);
        let message = to_c(message);
        // SAFETY: the importer's logger accepts these NUL-terminated strings,
        // which live until it returns; the message has its `%` escaped and
        // no format arguments are passed.
        unsafe {
            callback(
                env,
                name.as_ptr(),
                status as Fmi2Status,
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    });
    Logger::new(Some(sink), logging_on)
}

fn to_c(s: &str) -> CString {
    CString::new(s.replace('\0', "")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::InstantiateArgs;
    use crate::model_description::guid;
    use crate::state::State;

    fn component() -> Fmi2Component {
        let guid = guid();
        let args = InstantiateArgs {
            name: Some("test"),
            fmu_type: 1,
            guid: Some(&guid),
            resource_location: None,
        };
        match Instance::instantiate(args, Logger::silent()) {
            Some(inst) => into_component(inst),
            None => panic!("instantiation failed"),
        }
    }

    #[test]
    fn a_panic_inside_a_call_becomes_fmi2error_and_the_error_state() {
        let c = component();
        // SAFETY: `c` is live until freed below.
        let status = unsafe {
            with_instance(c, Function::SetupExperiment, |_| {
                panic!("deliberate test panic")
            })
        };
        assert_eq!(status, Status::Error as Fmi2Status);
        // SAFETY: as above.
        let state = unsafe { instance(c) }.map(|i| i.state());
        assert_eq!(state, Some(State::Error));
        // The instance can still be reset and freed.
        // SAFETY: as above.
        let status = unsafe { with_instance(c, Function::Reset, Instance::reset) };
        assert_eq!(status, Status::Ok as Fmi2Status);
        // SAFETY: `c` came from into_component and is not used afterwards.
        unsafe { free_component(c) };
    }

    #[test]
    fn null_instance_and_illegal_calls_are_errors() {
        // SAFETY: null is allowed.
        let status =
            unsafe { with_instance(std::ptr::null_mut(), Function::DoStep, |_| Status::Ok) };
        assert_eq!(status, Status::Error as Fmi2Status);
        let c = component();
        // SAFETY: `c` is live until freed below.
        let status = unsafe { with_instance(c, Function::DoStep, |_| Status::Ok) };
        assert_eq!(status, Status::Error as Fmi2Status);
        // SAFETY: `c` came from into_component and is not used afterwards.
        unsafe { free_component(c) };
    }
}
