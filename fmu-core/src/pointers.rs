//! The checks that turn the importer's pointers into slices, references
//! and strings: NULL only where allowed, lengths within reason.

use std::ffi::{CStr, c_char};

use crate::component::Failure;

/// The longest array a call may pass (2^24 elements): far beyond any
/// master's call (the models have a few hundred variables and FMU states of
/// a few kilobytes), and a count beyond it can only be a caller's lie about
/// its array, refused before anything is read.
pub const MAX_ARRAY_LENGTH: usize = 1 << 24;

fn plausible(n: usize, what: &str) -> Result<(), Failure> {
    if n > MAX_ARRAY_LENGTH {
        return Err(Failure::usage(format!(
            "the length of {what}, {n}, is beyond any array this library reads \
             (at most {MAX_ARRAY_LENGTH}); nothing was read"
        )));
    }
    Ok(())
}

/// `n` elements at `p`; NULL is allowed only for `n == 0`.
///
/// # Safety
/// A non-NULL `p` must point to `n` readable elements.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    plausible(n, what)?;
    match (n, p.is_null()) {
        (0, _) => Ok(&[]),
        (_, true) => Err(Failure::usage(format!(
            "{what} is NULL but its length is {n}"
        ))),
        // SAFETY: per this function's contract.
        _ => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

/// # Safety
/// A non-NULL `p` must point to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    plausible(n, what)?;
    match (n, p.is_null()) {
        (0, _) => Ok(&mut []),
        (_, true) => Err(Failure::usage(format!(
            "{what} is NULL but its length is {n}"
        ))),
        // SAFETY: per this function's contract.
        _ => Ok(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

/// A writable out-parameter.
///
/// # Safety
/// A non-NULL `p` must be valid for writes.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: per this function's contract.
    unsafe { p.as_mut() }.ok_or_else(|| Failure::usage(format!("{what} is NULL")))
}

/// # Safety
/// A non-NULL `s` must be a NUL-terminated string.
pub unsafe fn text<'a>(s: *const c_char, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: per this function's contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// The names in `categories` (`n` strings) for SetDebugLogging.
///
/// # Safety
/// `categories` NULL or `n` NULL or NUL-terminated strings.
pub unsafe fn categories<'a>(
    categories: *const *const c_char,
    n: usize,
) -> Result<Vec<&'a str>, Failure> {
    // SAFETY: per this function's contract.
    let names = unsafe { slice(categories, n, "categories") }?;
    (names.iter())
        // SAFETY: per this function's contract.
        .map(|&s| unsafe { text(s, "a category") })
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::usage)
}
