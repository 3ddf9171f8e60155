//! The C boundary: every `unsafe` and `extern "C"` of the crate lives here.
//!
//! - [`types`]: the C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`;
//! - [`boundary`]: the panic boundary (every exported body runs inside
//!   `catch_unwind`), the pointer helpers that turn null or invalid arguments
//!   into `fmi2Error`, and the bridge from the importer's logger callback to
//!   the safe [`Logger`](crate::logger::Logger);
//! - [`exports`] (life cycle and values), [`fmu_state`] and [`cosim`] (the step
//!   and its status): the exported `fmi2*` functions, each a few lines that
//!   convert arguments and call a safe [`Instance`](crate::instance::Instance) method.
//!
//! Safety contract (the FMI standard's): the importer passes pointers that are
//! null or valid for the sizes it gives, an `fmi2Component` that it got from
//! `fmi2Instantiate` and has not freed, and calls one instance from one thread
//! at a time.

mod boundary;
pub mod cosim;
pub mod exports;
pub mod fmu_state;
pub mod types;
