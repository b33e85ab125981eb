//! The FMI 3.0 co-simulation C API over a [`Slave`], and [`export_fmi3!`](crate::export_fmi3)
//! that exports it from a model's `cdylib` under the standard's names.

use crate::ffi::{c_string, into_raw, text};
pub use crate::ffi::{
    free_instance, instance, no_variables, slice, slice_mut, unsupported, with, Instance,
};
use crate::{Model, Slave, Status};
use std::ffi::{c_char, c_int, c_void};

/// `fmi3LogMessageCallback`.
pub type LogMessage =
    Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>;

pub const VERSION: &[u8] = b"3.0\0";

/// `fmi3InstantiateCoSimulation`. The resource path is handed to the model as given:
/// the standard says it ends with a separator.
///
/// # Safety
/// Strings NUL-terminated or null; `log_message` callable with `environment`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    environment: *mut c_void,
    log_message: LogMessage,
) -> *mut c_void {
    let env = environment as usize;
    let log = move |status: Status, message: &str| {
        if let (true, Some(callback)) = (logging_on, log_message) {
            let category = if matches!(status, Status::Error | Status::Fatal) {
                c"logStatusError"
            } else {
                c"logStatusWarning"
            };
            let message = c_string(message);
            callback(
                env as *mut c_void,
                status as c_int,
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let _ = text(name);
        let expected = M::info().token();
        let given = text(token).unwrap_or_default();
        if given != expected {
            log(
                Status::Error,
                &format!("instantiation token `{given}` does not match the model's `{expected}`"),
            );
            return std::ptr::null_mut();
        }
        if event_mode_used {
            log(Status::Error, "this FMU has no event mode");
            return std::ptr::null_mut();
        }
        match Slave::<M>::new(text(resource_path), Box::new(log)) {
            Ok(slave) => into_raw(slave),
            Err(e) => {
                log(Status::Error, &e.to_string());
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3EnterInitializationMode`: the experiment comes with it.
///
/// # Safety
/// As [`instance`].
pub unsafe fn enter_initialization_mode<M: Model>(
    c: *mut c_void,
    start: f64,
    stop: Option<f64>,
) -> c_int {
    with::<M>(c, |s| match s.setup(start, stop) {
        Status::Ok => s.enter_initialization(),
        other => other,
    })
}

/// `fmi3DoStep`: no events, no early return.
///
/// # Safety
/// As [`instance`]; the out-pointers are valid or null.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: *mut c_void,
    t: f64,
    h: f64,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> c_int {
    with::<M>(c, |s| {
        let status = s.do_step(t, h);
        for flag in [event_handling_needed, terminate_simulation, early_return] {
            if let Some(f) = flag.as_mut() {
                *f = false;
            }
        }
        if let Some(last) = last_successful_time.as_mut() {
            *last = s.time();
        }
        status
    })
}

/// Exports the FMI 3.0 co-simulation API for `$model` under the standard's names.
///
/// Functions the FMU does not offer are exported too, because some importers bind every
/// name at load time; they take the instance first (and, for the typed getters and
/// setters, the value references and their count) and return `fmi3Error` with a log
/// message. Their further arguments are not declared: under the C calling conventions
/// of the supported platforms the caller removes them.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::{c_char, c_int, c_void};
            use $crate::fmi3 as f;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                f::VERSION.as_ptr().cast()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: *mut c_void,
                _on: bool,
                _n: usize,
                _categories: *const *const c_char,
            ) -> c_int {
                f::with::<M>(c, |_| $crate::Status::Ok)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: *const c_char,
                token: *const c_char,
                resource_path: *const c_char,
                visible: bool,
                logging_on: bool,
                event_mode_used: bool,
                early_return_allowed: bool,
                _required_intermediate: *const u32,
                _n_required_intermediate: usize,
                environment: *mut c_void,
                log_message: f::LogMessage,
                _intermediate_update: *mut c_void,
            ) -> *mut c_void {
                f::instantiate_co_simulation::<M>(
                    name,
                    token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    environment,
                    log_message,
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi3InstantiateModelExchange() -> *mut c_void {
                std::ptr::null_mut()
            }
            #[no_mangle]
            pub extern "C" fn fmi3InstantiateScheduledExecution() -> *mut c_void {
                std::ptr::null_mut()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: *mut c_void) {
                f::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: *mut c_void,
                _tolerance_defined: bool,
                _tolerance: f64,
                start: f64,
                stop_defined: bool,
                stop: f64,
            ) -> c_int {
                f::enter_initialization_mode::<M>(c, start, stop_defined.then_some(stop))
            }
            $crate::slave_exports!(
                fmi3ExitInitializationMode => exit_initialization,
                fmi3Terminate => terminate,
                fmi3Reset => reset,
            );
            $crate::fmi3_float64_exports!(
                fmi3GetFloat64: *mut f64 => slice_mut, get;
                fmi3SetFloat64: *const f64 => slice, set;
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: *mut c_void,
                t: f64,
                h: f64,
                _no_set_state_prior: bool,
                event_handling_needed: *mut bool,
                terminate_simulation: *mut bool,
                early_return: *mut bool,
                last_successful_time: *mut f64,
            ) -> c_int {
                f::do_step::<M>(
                    c,
                    t,
                    h,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
            }
            $crate::no_variables_exports!(
                fmi3GetFloat32,
                fmi3GetInt8,
                fmi3GetUInt8,
                fmi3GetInt16,
                fmi3GetUInt16,
                fmi3GetInt32,
                fmi3GetUInt32,
                fmi3GetInt64,
                fmi3GetUInt64,
                fmi3GetBoolean,
                fmi3GetString,
                fmi3GetBinary,
                fmi3GetClock,
                fmi3SetFloat32,
                fmi3SetInt8,
                fmi3SetUInt8,
                fmi3SetInt16,
                fmi3SetUInt16,
                fmi3SetInt32,
                fmi3SetUInt32,
                fmi3SetInt64,
                fmi3SetUInt64,
                fmi3SetBoolean,
                fmi3SetString,
                fmi3SetBinary,
                fmi3SetClock
            );
            $crate::unsupported_exports!(
                fmi3EnterEventMode,
                fmi3GetNumberOfVariableDependencies,
                fmi3GetVariableDependencies,
                fmi3GetFMUState,
                fmi3SetFMUState,
                fmi3FreeFMUState,
                fmi3SerializedFMUStateSize,
                fmi3SerializeFMUState,
                fmi3DeserializeFMUState,
                fmi3GetDirectionalDerivative,
                fmi3GetAdjointDerivative,
                fmi3EnterConfigurationMode,
                fmi3ExitConfigurationMode,
                fmi3GetIntervalDecimal,
                fmi3GetIntervalFraction,
                fmi3GetShiftDecimal,
                fmi3GetShiftFraction,
                fmi3SetIntervalDecimal,
                fmi3SetIntervalFraction,
                fmi3SetShiftDecimal,
                fmi3SetShiftFraction,
                fmi3EvaluateDiscreteStates,
                fmi3UpdateDiscreteStates,
                fmi3EnterContinuousTimeMode,
                fmi3CompletedIntegratorStep,
                fmi3SetTime,
                fmi3SetContinuousStates,
                fmi3GetContinuousStateDerivatives,
                fmi3GetEventIndicators,
                fmi3GetContinuousStates,
                fmi3GetNominalsOfContinuousStates,
                fmi3GetNumberOfEventIndicators,
                fmi3GetNumberOfContinuousStates,
                fmi3EnterStepMode,
                fmi3GetOutputDerivatives,
                fmi3ActivateModelPartition
            );
        }
    };
}

/// Exports `fmi3GetFloat64` and `fmi3SetFloat64`: `$name: pointer => view, method` reads
/// the `n_values` values at `value` with `view` ([`slice`] or [`slice_mut`]) and hands them
/// to the slave's `method` with the `nvr` value references at `vr`; null arrays or
/// `nValues != nValueReferences` are an error. Safety: as [`instance`], the arrays valid
/// for their counts.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_float64_exports {
    ($($name:ident: $p:ty => $view:ident, $method:ident);* $(;)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(
                c: *mut c_void,
                vr: *const u32,
                nvr: usize,
                value: $p,
                n_values: usize,
            ) -> c_int {
                f::with::<M>(c, |s| {
                    match (nvr == n_values, f::slice(vr, nvr), f::$view(value, n_values)) {
                        (true, Some(vr), Some(value)) => s.$method(vr, value),
                        _ => s.fail(
                            $crate::Status::Error,
                            concat!(
                                stringify!($name),
                                ": null arrays or nValues != nValueReferences"
                            ),
                        ),
                    }
                })
            }
        )*
    };
}
