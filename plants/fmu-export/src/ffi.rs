//! Helpers both C APIs use: slices from C pointers, C strings, panics kept out of C.

use crate::Status;
use std::ffi::{c_char, CStr};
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
