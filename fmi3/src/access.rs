//! The get and set functions' checks of FMI 3.0's `nValues` before the
//! core reads or writes a value.

use fmu_core::pointers::{slice, slice_mut};
use fmu_core::values::ScalarType;
use fmu_core::{Component, Failure};

use crate::call::boundary;
use crate::state_machine::Call;
use crate::types::*;

/// Every value reference holds at least one value, so `nValueReferences >
/// nValues` is wrong whatever the references are: refused before either
/// array is read (a caller whose arrays are shorter than it says would
/// otherwise have them read past their end).
fn more_references_than_values(nvr: usize, n_values: usize) -> Result<(), Failure> {
    if nvr > n_values {
        return Err(Failure::usage(format!(
            "nValueReferences = {nvr} > nValues = {n_values}: every value reference holds at \
             least one value; nothing was read"
        )));
    }
    Ok(())
}

/// `nValues` must be what the value references hold together.
fn check_count(
    i: &dyn Component,
    ty: ScalarType,
    vrs: &[u32],
    n_values: usize,
) -> Result<(), Failure> {
    let held = i.value_count(ty, vrs);
    if held == n_values {
        Ok(())
    } else {
        Err(Failure::usage(format!(
            "nValues = {n_values}, but the {} value references hold {held} values",
            vrs.len()
        )))
    }
}

/// Get the values of `nvr` variables of type `ty` into `values`, converted by `to`.
///
/// # Safety
/// `vr` NULL or `nvr` elements; `values` NULL or `nValues` elements.
pub unsafe fn get<T>(
    c: fmi3Instance,
    function: &str,
    ty: ScalarType,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*mut T, usize),
    to: impl Fn(f64) -> T,
) -> fmi3Status {
    unsafe {
        boundary(c, function, Call::Get, |i| {
            more_references_than_values(nvr, n_values)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, n_values, "values")?;
            check_count(i, ty, vrs, n_values)?;
            i.get(ty, vrs, &mut |k, x| out[k] = to(x))
        })
    }
}

/// Set `nvr` variables of type `ty` from `values`, converted by `from`.
///
/// # Safety
/// `vr` NULL or `nvr` elements; `values` NULL or `nValues` elements.
pub unsafe fn set<T: Copy>(
    c: fmi3Instance,
    function: &str,
    ty: ScalarType,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    from: impl Fn(T) -> f64,
) -> fmi3Status {
    unsafe {
        boundary(c, function, Call::Set, |i| {
            more_references_than_values(nvr, n_values)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, n_values, "values")?;
            check_count(i, ty, vrs, n_values)?;
            i.set(ty, vrs, &|k| from(values[k]))
        })
    }
}

/// A value of a type no variable has: never produced (every value reference is refused).
pub fn none<T>(_: f64) -> T {
    unreachable!("no variable has this type, so no value is read")
}
