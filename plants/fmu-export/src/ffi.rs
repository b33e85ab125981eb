//! Helpers both C APIs use: slices from C pointers, C strings, panics kept out of C.

use crate::{Model, Slave, Status};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `f`, turning a panic into a fatal status: a panic must never cross into C.
pub fn guard(f: impl FnOnce() -> Status) -> i32 {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(Status::Fatal) as i32
}

/// `n` elements at `p`; `None` when `p` is null but `n` is not zero.
///
/// # Safety
/// `p` must point at `n` valid elements when it is not null.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

/// Mutable version of [`slice`].
///
/// # Safety
/// `p` must point at `n` valid elements when it is not null.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

/// A C string as Rust text (lossy); `None` for a null pointer.
///
/// # Safety
/// `p` must be null or point at a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

/// A message as a C string (interior NULs dropped).
pub fn c_string(s: &str) -> std::ffi::CString {
    std::ffi::CString::new(s.replace('\0', "")).unwrap_or_default()
}

/// An instance as the importer holds it (`fmi2Component`, `fmi3Instance`).
pub struct Instance<M: Model> {
    pub slave: Slave<M>,
}

/// A new instance, boxed and handed out as the importer's pointer.
pub fn into_raw<M: Model>(slave: Slave<M>) -> *mut c_void {
    Box::into_raw(Box::new(Instance { slave })).cast::<c_void>()
}

/// The instance behind an importer's pointer.
///
/// # Safety
/// `c` must be null or a pointer from [`into_raw`] for the same `M`, not freed.
pub unsafe fn instance<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Instance<M>> {
    c.cast::<Instance<M>>().as_mut()
}

/// Frees an instance (`fmi2FreeInstance`, `fmi3FreeInstance`).
///
/// # Safety
/// As [`instance`]; `c` is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: *mut c_void) {
    if !c.is_null() {
        drop(Box::from_raw(c.cast::<Instance<M>>()));
    }
}

/// Runs `f` on the instance, or returns an error status for a null pointer.
///
/// # Safety
/// As [`instance`].
pub unsafe fn with<M: Model>(c: *mut c_void, f: impl FnOnce(&mut Slave<M>) -> Status) -> c_int {
    guard(|| match instance::<M>(c) {
        Some(i) => f(&mut i.slave),
        None => Status::Error,
    })
}

/// The getters and setters of the types a model has none of: fine for no variables.
///
/// # Safety
/// As [`instance`].
pub unsafe fn no_variables<M: Model>(c: *mut c_void, n: usize, call: &str) -> c_int {
    with::<M>(c, |s| {
        if n == 0 {
            Status::Ok
        } else {
            s.fail(
                Status::Error,
                &format!("{call}: the model has only 64-bit real variables"),
            )
        }
    })
}

/// A function of the standard the FMU does not offer: an error, logged.
///
/// # Safety
/// As [`instance`].
pub unsafe fn unsupported<M: Model>(c: *mut c_void, call: &str) -> c_int {
    with::<M>(c, |s| {
        s.fail(
            Status::Error,
            &format!("{call} is not supported by this FMU"),
        )
    })
}

/// The typed getters and setters of the types a model has no variables of, for both C
/// APIs: they take the instance, the value references and their count (the values that
/// follow are not declared: under the C calling conventions of the supported platforms
/// the caller removes them), and succeed for no variables.
#[doc(hidden)]
#[macro_export]
macro_rules! no_variables_exports {
    ($($name:ident),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: *mut c_void, _vr: *const u32, n: usize) -> c_int {
                f::no_variables::<M>(c, n, stringify!($name))
            }
        )*
    };
}

/// Exports the functions of the standard that take only the instance and ask its slave
/// one thing: `$name => method` calls `Slave::method` (`fmi2Terminate => terminate`).
#[doc(hidden)]
#[macro_export]
macro_rules! slave_exports {
    ($($name:ident => $method:ident),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: *mut c_void) -> c_int {
                f::with::<M>(c, |s| s.$method())
            }
        )*
    };
}

/// Exports the functions of the standard an FMU built with
/// [`export_fmi2!`](crate::export_fmi2) or [`export_fmi3!`](crate::export_fmi3) does not
/// offer.
#[doc(hidden)]
#[macro_export]
macro_rules! unsupported_exports {
    ($($name:ident),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: *mut c_void) -> c_int {
                f::unsupported::<M>(c, stringify!($name))
            }
        )*
    };
}
