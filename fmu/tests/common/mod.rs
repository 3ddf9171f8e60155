//! The importer side of the FMI 2.0 C ABI, shared by the tests that call the
//! exported functions directly (`fmi_fuzz.rs`, `soak.rs`): the only `unsafe`
//! outside `fmu/src/ffi/`, because these tests play the C importer.

#![allow(dead_code)]

use std::cell::RefCell;

/// What the logger callback received for one instance.
#[derive(Default)]
pub struct Log {
    pub entries: RefCell<Vec<(i32, String)>>,
}

impl Log {
    /// Callbacks that log into this `Log`, which must outlive the instance.
    pub fn callbacks(&self) -> c::Callbacks {
        c::Callbacks {
            logger: Some(c::record),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: self as *const Log as *mut std::ffi::c_void,
        }
    }
}

pub mod c {
    //! The importer side of the C ABI (fmi2Functions.h), linked from this crate's
    //! rlib. The logger is declared without the trailing `...`: the FMU passes no
    //! variadic arguments, and a non-variadic callee is ABI-compatible then.
    #![allow(unsafe_code)]

    use super::Log;
    use std::ffi::{c_char, c_int, c_void, CStr};

    pub type Component = *mut c_void;
    pub type State = *mut c_void;
    pub type Logger =
        unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

    #[repr(C)]
    pub struct Callbacks {
        pub logger: Option<Logger>,
        pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
        pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
        pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
        pub component_environment: *mut c_void,
    }

    /// Records (status, message) into the `Log` behind the environment pointer.
    pub unsafe extern "C" fn record(
        env: *mut c_void,
        _name: *const c_char,
        status: c_int,
        _category: *const c_char,
        message: *const c_char,
    ) {
        // SAFETY: env is the `Log` this test registered and keeps alive until
        // after fmi2FreeInstance; message is null or a C string from the FMU.
        unsafe {
            let Some(log) = (env as *const Log).as_ref() else {
                return;
            };
            let text = if message.is_null() {
                String::new()
            } else {
                CStr::from_ptr(message).to_string_lossy().into_owned()
            };
            log.entries.borrow_mut().push((status, text));
        }
    }

    extern "C" {
        pub fn fmi2GetTypesPlatform() -> *const c_char;
        pub fn fmi2GetVersion() -> *const c_char;
        pub fn fmi2SetDebugLogging(
            c: Component,
            on: c_int,
            n: usize,
            cats: *const *const c_char,
        ) -> c_int;
        pub fn fmi2Instantiate(
            name: *const c_char,
            ty: c_int,
            guid: *const c_char,
            resources: *const c_char,
            functions: *const Callbacks,
            visible: c_int,
            logging_on: c_int,
        ) -> Component;
        pub fn fmi2FreeInstance(c: Component);
        pub fn fmi2SetupExperiment(
            c: Component,
            tol_defined: c_int,
            tol: f64,
            start: f64,
            stop_defined: c_int,
            stop: f64,
        ) -> c_int;
        pub fn fmi2EnterInitializationMode(c: Component) -> c_int;
        pub fn fmi2ExitInitializationMode(c: Component) -> c_int;
        pub fn fmi2Terminate(c: Component) -> c_int;
        pub fn fmi2Reset(c: Component) -> c_int;
        pub fn fmi2GetReal(c: Component, vr: *const u32, n: usize, v: *mut f64) -> c_int;
        pub fn fmi2GetInteger(c: Component, vr: *const u32, n: usize, v: *mut c_int) -> c_int;
        pub fn fmi2GetBoolean(c: Component, vr: *const u32, n: usize, v: *mut c_int) -> c_int;
        pub fn fmi2GetString(
            c: Component,
            vr: *const u32,
            n: usize,
            v: *mut *const c_char,
        ) -> c_int;
        pub fn fmi2SetReal(c: Component, vr: *const u32, n: usize, v: *const f64) -> c_int;
        pub fn fmi2SetInteger(c: Component, vr: *const u32, n: usize, v: *const c_int) -> c_int;
        pub fn fmi2SetBoolean(c: Component, vr: *const u32, n: usize, v: *const c_int) -> c_int;
        pub fn fmi2SetString(
            c: Component,
            vr: *const u32,
            n: usize,
            v: *const *const c_char,
        ) -> c_int;
        pub fn fmi2GetFMUstate(c: Component, s: *mut State) -> c_int;
        pub fn fmi2SetFMUstate(c: Component, s: State) -> c_int;
        pub fn fmi2FreeFMUstate(c: Component, s: *mut State) -> c_int;
        pub fn fmi2SerializedFMUstateSize(c: Component, s: State, size: *mut usize) -> c_int;
        pub fn fmi2SerializeFMUstate(
            c: Component,
            s: State,
            bytes: *mut c_char,
            size: usize,
        ) -> c_int;
        pub fn fmi2DeSerializeFMUstate(
            c: Component,
            bytes: *const c_char,
            size: usize,
            s: *mut State,
        ) -> c_int;
        pub fn fmi2GetDirectionalDerivative(
            c: Component,
            vu: *const u32,
            nu: usize,
            vk: *const u32,
            nk: usize,
            dvk: *const f64,
            dvu: *mut f64,
        ) -> c_int;
        pub fn fmi2SetRealInputDerivatives(
            c: Component,
            vr: *const u32,
            n: usize,
            order: *const c_int,
            v: *const f64,
        ) -> c_int;
        pub fn fmi2GetRealOutputDerivatives(
            c: Component,
            vr: *const u32,
            n: usize,
            order: *const c_int,
            v: *mut f64,
        ) -> c_int;
        pub fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: c_int) -> c_int;
        pub fn fmi2CancelStep(c: Component) -> c_int;
        pub fn fmi2GetStatus(c: Component, kind: c_int, v: *mut c_int) -> c_int;
        pub fn fmi2GetRealStatus(c: Component, kind: c_int, v: *mut f64) -> c_int;
        pub fn fmi2GetIntegerStatus(c: Component, kind: c_int, v: *mut c_int) -> c_int;
        pub fn fmi2GetBooleanStatus(c: Component, kind: c_int, v: *mut c_int) -> c_int;
        pub fn fmi2GetStringStatus(c: Component, kind: c_int, v: *mut *const c_char) -> c_int;
    }

    /// The pointer of a slice, or null when asked for (the length stays).
    pub fn ptr<T>(v: &[T], null: bool) -> *const T {
        if null {
            std::ptr::null()
        } else {
            v.as_ptr()
        }
    }

    pub fn ptr_mut<T>(v: &mut [T], null: bool) -> *mut T {
        if null {
            std::ptr::null_mut()
        } else {
            v.as_mut_ptr()
        }
    }

    /// Copies a returned C string (null stays None).
    pub fn text(p: *const c_char) -> Option<String> {
        // SAFETY: null or a C string the FMU keeps valid until its next call.
        unsafe {
            p.as_ref()
                .map(|_| CStr::from_ptr(p).to_string_lossy().into_owned())
        }
    }
}

// Every call goes through this macro: SAFETY for all of them is the caller's
// contract stated in the module documentation (pointers null or valid for the
// given length; components and states live ones from this FMU).
macro_rules! call {
    ($f:ident($($a:expr),* $(,)?)) => {{
        #[allow(unsafe_code)]
        // SAFETY: see above.
        let r = unsafe { $crate::common::c::$f($($a),*) };
        r
    }};
}
