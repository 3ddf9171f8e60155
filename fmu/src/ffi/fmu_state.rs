//! The exported FMU-state functions: get, set, free, serialize, deserialize.

#![allow(clippy::missing_safety_doc)] // the contract is the FMI standard's, see `ffi`

use super::boundary::*;
use super::types::*;
use crate::instance::Snapshot;
use crate::state::Function;
use crate::Status;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::GetFmuState;
        with_instance(c, f, |inst| {
            if state.is_null() {
                return null_argument(inst, f, "FMUstate");
            }
            let snap = match inst.snapshot() {
                Ok(snap) => snap,
                Err(status) => return status,
            };
            // SAFETY: `state` is non-null, and the importer passes a slot valid for
            // reads and writes.
            store(state, snap);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::SetFmuState;
        with_instance(c, f, |inst| match snapshot(state) {
            Some(snap) => inst.restore(snap),
            None => null_argument(inst, f, "FMUstate"),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
        let f = Function::FreeFmuState;
        with_instance(c, f, |inst| {
            if state.is_null() {
                return null_argument(inst, f, "FMUstate");
            }
            // SAFETY: `state` is non-null and valid for reads and writes.
            free_state(*state);
            *state = std::ptr::null_mut();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    serialized: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    serialized: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: the caller keeps the FMI contract (see `ffi`); every
    // pointer is checked by the `boundary` helpers before use.
    unsafe {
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
            // SAFETY: `state` is non-null, and the importer passes a slot valid for
            // reads and writes.
            store(state, snap);
            Status::Ok
        })
    }
}

/// Puts `snap` into the importer's `FMUstate` slot: over the state it already
/// holds, or as a new one when the slot is empty.
///
/// # Safety
/// `state` must be non-null and valid for reads and writes.
unsafe fn store(state: *mut Fmi2FmuState, snap: Snapshot) {
    unsafe {
        match snapshot(*state) {
            Some(old) => *old = snap,
            None => {
                write(state, into_state(snap));
            }
        }
    }
}
