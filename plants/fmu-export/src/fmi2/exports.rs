//! [`export_fmi2!`](crate::export_fmi2): the FMI 2.0 functions of a model's `cdylib`,
//! under the standard's names, each calling the function of [`crate::fmi2`] it names.

/// Exports the FMI 2.0 co-simulation API for `$model` under the standard's names.
///
/// Functions the FMU does not offer (model exchange, FMU state, derivatives) are exported
/// too, because some importers bind every name at load time; they take the instance
/// first and return `fmi2Error` with a log message. Their further arguments are not
/// declared: under the C calling conventions of the supported platforms the caller
/// removes them.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::{c_char, c_int, c_void};
            use $crate::fmi2 as f;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                f::TYPES_PLATFORM.as_ptr().cast()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                f::VERSION.as_ptr().cast()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: *mut c_void,
                _on: c_int,
                _n: usize,
                _categories: *const *const c_char,
            ) -> c_int {
                f::with::<M>(c, |_| $crate::Status::Ok)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: *const c_char,
                fmu_type: c_int,
                guid: *const c_char,
                resources: *const c_char,
                functions: *const f::CallbackFunctions,
                visible: c_int,
                logging_on: c_int,
            ) -> *mut c_void {
                f::instantiate::<M>(
                    name, fmu_type, guid, resources, functions, visible, logging_on,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
                f::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: *mut c_void,
                tolerance_defined: c_int,
                tolerance: f64,
                start: f64,
                stop_defined: c_int,
                stop: f64,
            ) -> c_int {
                f::setup_experiment::<M>(c, tolerance_defined, tolerance, start, stop_defined, stop)
            }
            $crate::slave_exports!(
                fmi2EnterInitializationMode => enter_initialization,
                fmi2ExitInitializationMode => exit_initialization,
                fmi2Terminate => terminate,
                fmi2Reset => reset,
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: *mut c_void,
                vr: *const u32,
                n: usize,
                value: *mut f64,
            ) -> c_int {
                f::get_real::<M>(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: *mut c_void,
                vr: *const u32,
                n: usize,
                value: *const f64,
            ) -> c_int {
                f::set_real::<M>(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: *mut c_void,
                vr: *const u32,
                n: usize,
                value: *mut c_int,
            ) -> c_int {
                f::get_integer::<M>(c, vr, n, value)
            }
            $crate::no_variables_exports!(
                fmi2GetBoolean,
                fmi2GetString,
                fmi2SetInteger,
                fmi2SetBoolean,
                fmi2SetString
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: *mut c_void,
                t: f64,
                h: f64,
                _no_set_state_prior: c_int,
            ) -> c_int {
                f::with::<M>(c, |s| s.do_step(t, h))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> c_int {
                f::unsupported::<M>(c, "fmi2CancelStep (steps are synchronous)")
            }
            $crate::fmi2_discarded_status!(
                fmi2GetStatus: c_int,
                fmi2GetIntegerStatus: c_int,
                fmi2GetStringStatus: *const c_char,
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: *mut c_void,
                kind: c_int,
                value: *mut f64,
            ) -> c_int {
                f::get_real_status::<M>(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: *mut c_void,
                kind: c_int,
                value: *mut c_int,
            ) -> c_int {
                f::get_boolean_status::<M>(c, kind, value)
            }
            $crate::unsupported_exports!(
                fmi2GetFMUstate,
                fmi2SetFMUstate,
                fmi2FreeFMUstate,
                fmi2SerializedFMUstateSize,
                fmi2SerializeFMUstate,
                fmi2DeSerializeFMUstate,
                fmi2GetDirectionalDerivative,
                fmi2SetRealInputDerivatives,
                fmi2GetRealOutputDerivatives,
                fmi2EnterEventMode,
                fmi2NewDiscreteStates,
                fmi2EnterContinuousTimeMode,
                fmi2CompletedIntegratorStep,
                fmi2SetTime,
                fmi2SetContinuousStates,
                fmi2GetDerivatives,
                fmi2GetEventIndicators,
                fmi2GetContinuousStates,
                fmi2GetNominalsOfContinuousStates
            );
        }
    };
}

/// The status getters of kinds (`fmi2GetStatus` and those of a type, `$name: type`) the
/// slave has no status of: `fmi2Discard`, the value left as it was.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_discarded_status {
    ($($name:ident: $t:ty),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: *mut c_void, _kind: c_int, _value: *mut $t) -> c_int {
                f::with::<M>(c, |_| $crate::Status::Discard)
            }
        )*
    };
}
