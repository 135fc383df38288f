//! The FMU-state objects `fmi2GetFMUstate` and `fmi3GetFMUState` hand
//! out: registered as live, owned by the instance that wrote them (freeing
//! an instance frees its FMU states, FMI 2.0 §2.1.5, FMI 3.0 §2.3.1: all
//! memory the FMU allocated), and the Get/Set/Free/Serialize functions of
//! both versions over them.

use std::ffi::c_void;
use std::ptr;

use crate::component::{CallResult, Component, Failure};
use crate::pointers::{out, slice, slice_mut};
use crate::registry::Registry;
use crate::status::Status;

/// The live FMU state objects, by the instance that wrote them; a state
/// used after its instance was freed is refused.
static STATES: Registry = Registry::new();

/// What `fmi2GetFMUstate` and `fmi3GetFMUState` hand out.
struct FmuState {
    bytes: Vec<u8>,
}

/// A new FMU state object holding `bytes`, registered as live and owned by
/// the instance `owner`.
fn new_fmu_state(bytes: Vec<u8>, owner: *mut c_void) -> *mut c_void {
    let p = Box::into_raw(Box::new(FmuState { bytes }));
    STATES.insert(p, owner as usize);
    p.cast()
}

/// Free the FMU states the instance at `owner` wrote.
///
/// # Safety
/// No other thread may use them during the call.
pub unsafe fn free_owned_by(owner: *mut c_void) {
    for s in STATES.remove_owned_by(owner as usize) {
        // SAFETY: `s` was live (from `new_fmu_state`) and is no longer
        // registered, so it is freed exactly once.
        drop(unsafe { Box::from_raw(s as *mut FmuState) });
    }
}

/// The FMU state object behind `s`, if it is a live one.
///
/// # Safety
/// No other thread may free `s` during the call. NULL, foreign and freed
/// pointers are refused without being read.
unsafe fn fmu_state<'a>(s: *mut c_void) -> Result<&'a mut FmuState, Failure> {
    let p = s.cast::<FmuState>();
    // SAFETY: registered pointers come from Box::into_raw in `new_fmu_state`
    // and are unregistered before they are freed.
    STATES
        .contains(p)
        .then(|| unsafe { &mut *p })
        .ok_or_else(not_a_state)
}

fn not_a_state() -> Failure {
    Failure::usage("FMUstate is NULL or not an FMU state of this library (or already freed)")
}

/// GetFMUState: the state of the instance `i` (at `c`) into `*slot` (NULL:
/// a new object); the object then belongs to `c`.
///
/// # Safety
/// `slot` NULL or writable; `*slot` NULL or any pointer (checked).
pub unsafe fn get_fmu_state(
    c: *mut c_void,
    i: &mut dyn Component,
    slot: *mut *mut c_void,
) -> CallResult {
    // SAFETY: per this function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    let bytes = i.save_state()?;
    // SAFETY: per this function's contract.
    unsafe { store_fmu_state(c, slot, bytes) }
}

/// `bytes` into the FMU state `*slot` (NULL: a new object), owned by `c`.
///
/// # Safety
/// `*slot` NULL or any pointer (checked).
unsafe fn store_fmu_state(c: *mut c_void, slot: &mut *mut c_void, bytes: Vec<u8>) -> CallResult {
    if slot.is_null() {
        *slot = new_fmu_state(bytes, c);
    } else {
        // SAFETY: checked against the registry.
        unsafe { fmu_state(*slot) }?.bytes = bytes;
        STATES.insert(*slot, c as usize);
    }
    Ok(Status::Ok)
}

/// SetFMUState.
///
/// # Safety
/// `s` any pointer (checked).
pub unsafe fn set_fmu_state(i: &mut dyn Component, s: *mut c_void) -> CallResult {
    // SAFETY: checked against the registry.
    i.restore_state(&unsafe { fmu_state(s) }?.bytes)
}

/// FreeFMUState: frees `*slot` and sets it to NULL (NULL: nothing to do).
///
/// # Safety
/// `slot` NULL or writable; `*slot` NULL or any pointer (checked).
pub unsafe fn free_fmu_state(slot: *mut *mut c_void) -> CallResult {
    // SAFETY: per this function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    if !slot.is_null() {
        let p = (*slot).cast::<FmuState>();
        if !STATES.remove(p) {
            return Err(not_a_state());
        }
        // SAFETY: `p` was live (from `new_fmu_state`) and is no longer
        // registered, so it is freed exactly once.
        drop(unsafe { Box::from_raw(p) });
        *slot = ptr::null_mut();
    }
    Ok(Status::Ok)
}

/// SerializedFMUStateSize.
///
/// # Safety
/// `size` NULL or writable; `s` any pointer (checked).
pub unsafe fn fmu_state_size(s: *mut c_void, size: *mut usize) -> CallResult {
    // SAFETY: per this function's contract.
    unsafe { *out(size, "size")? = fmu_state(s)?.bytes.len() };
    Ok(Status::Ok)
}

/// SerializeFMUState into `size` bytes at `buffer`.
///
/// # Safety
/// `buffer` NULL or `size` writable bytes; `s` any pointer (checked).
pub unsafe fn serialize_fmu_state(s: *mut c_void, buffer: *mut u8, size: usize) -> CallResult {
    // SAFETY: checked against the registry.
    let bytes = &unsafe { fmu_state(s) }?.bytes;
    if size < bytes.len() {
        return Err(Failure::usage(format!(
            "size = {size} is less than the {} bytes needed",
            bytes.len()
        )));
    }
    // SAFETY: per this function's contract (bytes.len() <= size).
    let buffer = unsafe { slice_mut(buffer, bytes.len(), "serializedState") }?;
    buffer.copy_from_slice(bytes);
    Ok(Status::Ok)
}

/// DeserializeFMUState: checks the bytes as a restore would, then stores
/// them in `*slot` (NULL: a new object).
///
/// # Safety
/// `bytes` NULL or `size` readable bytes; `slot` NULL or writable; `*slot`
/// NULL or any pointer (checked).
pub unsafe fn deserialize_fmu_state(
    c: *mut c_void,
    i: &mut dyn Component,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> CallResult {
    // SAFETY: per this function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    // SAFETY: per this function's contract.
    let bytes = unsafe { slice(bytes, size, "serializedState") }?;
    i.check_state(bytes)?;
    // SAFETY: per this function's contract.
    unsafe { store_fmu_state(c, slot, bytes.to_vec()) }
}
