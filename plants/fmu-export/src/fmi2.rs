//! The FMI 2.0 co-simulation C API over a [`Slave`], and [`export_fmi2!`](crate::export_fmi2)
//! that exports it from a model's `cdylib` under the standard's names.

use crate::ffi::{c_string, into_raw, slice, slice_mut, text};
pub use crate::ffi::{free_instance, instance, no_variables, unsupported, with, Instance};
use crate::{Model, Slave, Status};
use std::ffi::{c_char, c_int, c_void};

mod exports;

/// `fmi2CallbackLogger`: variadic in C (a printf format and its arguments).
pub type Logger = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
>;

/// `fmi2CallbackFunctions`, field for field.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Logger,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

/// `fmi2Type`: only co-simulation is offered.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// Types platform and version strings of the standard.
pub const TYPES_PLATFORM: &[u8] = b"default\0";
pub const VERSION: &[u8] = b"2.0\0";

/// `file:///path/to/resources` → `/path/to/resources/`.
fn resource_folder(uri: &str) -> Option<String> {
    let path = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    let path = path.strip_prefix("localhost").unwrap_or(path);
    let mut path = path.replace("%20", " ");
    if !path.ends_with('/') {
        path.push('/');
    }
    Some(path)
}

/// `fmi2Instantiate`.
///
/// # Safety
/// The pointers must be as the standard says: strings NUL-terminated, `functions` a
/// valid callback structure that outlives the instance.
pub unsafe fn instantiate<M: Model>(
    name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    _logging_on: c_int,
) -> *mut c_void {
    let Some(functions) = functions.as_ref() else {
        return std::ptr::null_mut();
    };
    let logger = functions.logger;
    let env = functions.component_environment as usize;
    let name = text(name).unwrap_or_default();
    let c_name = c_string(&name);
    let log = move |status: Status, message: &str| {
        if let Some(logger) = logger {
            let category = if matches!(status, Status::Error | Status::Fatal) {
                c"logStatusError"
            } else {
                c"logStatusWarning"
            };
            let message = c_string(message);
            logger(
                env as *mut c_void,
                c_name.as_ptr(),
                status as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let info = M::info();
        if fmu_type != CO_SIMULATION {
            log(Status::Error, "this FMU offers co-simulation only");
            return std::ptr::null_mut();
        }
        let token = info.token();
        let given = text(guid).unwrap_or_default();
        if given != token {
            log(
                Status::Error,
                &format!("GUID `{given}` does not match the model's `{token}`"),
            );
            return std::ptr::null_mut();
        }
        let resources = text(resource_location).and_then(|u| resource_folder(&u));
        match Slave::<M>::new(resources, Box::new(log.clone())) {
            Ok(slave) => into_raw(slave),
            Err(e) => {
                log(Status::Error, &e.to_string());
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// As [`instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> c_int {
    with::<M>(c, |s| s.setup(start, (stop_defined != 0).then_some(stop)))
}

/// `fmi2GetReal`.
///
/// # Safety
/// As [`instance`]; `vr` and `value` point at `n` elements.
pub unsafe fn get_real<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut f64,
) -> c_int {
    with::<M>(c, |s| match (slice(vr, n), slice_mut(value, n)) {
        (Some(vr), Some(value)) => s.get(vr, value),
        _ => s.fail(Status::Error, "fmi2GetReal: null array"),
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// As [`instance`]; `vr` and `value` point at `n` elements.
pub unsafe fn set_real<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *const f64,
) -> c_int {
    with::<M>(c, |s| match (slice(vr, n), slice(value, n)) {
        (Some(vr), Some(value)) => s.set(vr, value),
        _ => s.fail(Status::Error, "fmi2SetReal: null array"),
    })
}

/// `fmi2GetInteger`: the integer variables the model answers for ([`Model::integer`]).
///
/// # Safety
/// As [`instance`]; `vr` and `value` point at `n` elements.
pub unsafe fn get_integer<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut c_int,
) -> c_int {
    with::<M>(c, |s| match (slice(vr, n), slice_mut(value, n)) {
        (Some(vr), Some(value)) => s.get_integer("fmi2GetInteger", vr, value),
        _ => s.fail(Status::Error, "fmi2GetInteger: null array"),
    })
}

/// `fmi2GetRealStatus`: the last successful time is the present time.
///
/// # Safety
/// As [`instance`]; `value` is valid.
pub unsafe fn get_real_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut f64) -> c_int {
    with::<M>(c, |s| match (kind, value.as_mut()) {
        (LAST_SUCCESSFUL_TIME, Some(v)) => {
            *v = s.time();
            Status::Ok
        }
        _ => Status::Discard,
    })
}

/// `fmi2GetBooleanStatus`: the model never asks to terminate.
///
/// # Safety
/// As [`instance`]; `value` is valid.
pub unsafe fn get_boolean_status<M: Model>(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> c_int {
    with::<M>(c, |_| match (kind, value.as_mut()) {
        (TERMINATED, Some(v)) => {
            *v = 0;
            Status::Ok
        }
        _ => Status::Discard,
    })
}

#[cfg(test)]
mod tests {
    use super::resource_folder;

    #[test]
    fn resource_uris_become_folders_with_a_trailing_slash() {
        assert_eq!(
            resource_folder("file:///tmp/x/resources").as_deref(),
            Some("/tmp/x/resources/")
        );
        assert_eq!(
            resource_folder("file:/tmp/a%20b/").as_deref(),
            Some("/tmp/a b/")
        );
        assert_eq!(
            resource_folder("file://localhost/r").as_deref(),
            Some("/r/")
        );
        assert_eq!(resource_folder("http://x"), None);
    }
}
