//! The C boundary shared by the FMI 2.0 (`ffi`) and FMI 3.0 (`fmi3` crate)
//! functions: the registries of live instances and FMU states (a pointer is
//! dereferenced only after it was found there), the call wrapper that
//! enforces a version's state table, logs failures and stops panics, the
//! pointer-to-slice checks, instantiation and the FMU-state objects. Only
//! the function names and the state tables differ between the versions.

use std::collections::BTreeMap;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;
use std::sync::Mutex;

use crate::export_hook;
use crate::instance::{CallResult, Component, Failure};
use crate::logger::{Logger, echo};
use crate::state_machine::State;
use crate::types::Status;

/// The FMI version whose functions made (and may use) an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Api {
    Fmi2,
    Fmi3,
}

impl Api {
    /// The prefix of the version's function names.
    pub fn prefix(self) -> &'static str {
        match self {
            Api::Fmi2 => "fmi2",
            Api::Fmi3 => "fmi3",
        }
    }
}

/// A version's state table: whether a call is allowed in a state.
pub trait Rule: Copy {
    fn allowed_in(self, state: State) -> bool;
}

/// The addresses of the live objects of one kind this library handed out,
/// each with its owner (an FMU state: the instance that wrote it; an
/// instance: none). A pointer is dereferenced only after it was found here,
/// so NULL, foreign and freed pointers are refused without reading the
/// memory they point to (after a free the memory may belong to someone else).
struct Registry(Mutex<BTreeMap<usize, usize>>);

impl Registry {
    const fn new() -> Self {
        Registry(Mutex::new(BTreeMap::new()))
    }

    fn map(&self) -> std::sync::MutexGuard<'_, BTreeMap<usize, usize>> {
        // A panic while the lock is held cannot leave the map inconsistent.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn insert<T>(&self, p: *mut T, owner: usize) {
        self.map().insert(p as usize, owner);
    }

    fn contains<T>(&self, p: *const T) -> bool {
        !p.is_null() && self.map().contains_key(&(p as usize))
    }

    /// Whether `p` was live; it is not any more.
    fn remove<T>(&self, p: *const T) -> bool {
        let mut map = self.map();
        let was = !p.is_null() && map.remove(&(p as usize)).is_some();
        Self::release_if_empty(&mut map);
        was
    }

    /// The live objects `owner` owns, unregistered.
    fn remove_owned_by(&self, owner: usize) -> Vec<usize> {
        let mut map = self.map();
        let owned: Vec<usize> = (map.iter())
            .filter(|&(_, &o)| o == owner)
            .map(|(&p, _)| p)
            .collect();
        owned.iter().for_each(|p| {
            map.remove(p);
        });
        Self::release_if_empty(&mut map);
        owned
    }

    fn release_if_empty(map: &mut BTreeMap<usize, usize>) {
        if map.is_empty() {
            // Free the map's node too: a static is never dropped, and a
            // library unloaded with dlclose would leak it.
            *map = BTreeMap::new();
        }
    }
}

/// The live instances (from fmi2Instantiate or fmi3InstantiateCoSimulation, not yet freed).
static INSTANCES: Registry = Registry::new();
/// The live FMU state objects, by the instance that wrote them: freeing an
/// instance frees its FMU states (FMI 2.0 §2.1.5, FMI 3.0 §2.3.1: all
/// memory the FMU allocated), and a state used after that is refused.
static STATES: Registry = Registry::new();

struct Handle {
    api: Api,
    inner: Box<dyn Component>,
}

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

/// The instance behind `c`, if `c` is a live one.
///
/// # Safety
/// No other thread may free `c` or use it during the call (one thread at a
/// time per instance). NULL, foreign and freed pointers are refused without
/// being read.
unsafe fn handle<'a>(c: *mut c_void) -> Option<&'a mut Handle> {
    let h = c.cast::<Handle>();
    // SAFETY: registered pointers come from Box::into_raw in `instantiate`
    // and are unregistered before they are freed.
    INSTANCES.contains(h).then(|| unsafe { &mut *h })
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    (payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the instance `c` as the API function `function` of `api`:
/// NULL and foreign pointers are refused, the state table is enforced,
/// failures are logged and panics become Fatal. Returns the status code.
///
/// # Safety
/// As for `handle`.
pub unsafe fn boundary(
    api: Api,
    c: *mut c_void,
    function: &str,
    call: impl Rule,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> c_int {
    // SAFETY: per this function's contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return Status::Error.code(); // No instance, so no logger to tell.
    };
    let inner = &mut *h.inner;
    if h.api != api {
        inner.logger().log(
            Status::Error,
            &format!(
                "{function}: this instance was made by the {} functions; only they can use it",
                h.api.prefix()
            ),
        );
        return Status::Error.code();
    }
    let state = inner.state();
    if state == State::Fatal {
        inner.logger().log(
            Status::Fatal,
            &format!(
                "{function}: the instance had a fatal error; only {}FreeInstance is possible",
                api.prefix()
            ),
        );
        return Status::Fatal.code();
    }
    if !call.allowed_in(state) {
        inner.logger().log(
            Status::Error,
            &format!("{function}: illegal call sequence: not allowed in state {state:?}"),
        );
        return Status::Error.code();
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inner))) {
        Ok(Ok(status)) => {
            if inner.logger().wants(Status::Ok) {
                inner
                    .logger()
                    .log(Status::Ok, &format!("{function}: {status:?}"));
            }
            status.code()
        }
        Ok(Err(Failure { status, message })) => {
            inner
                .logger()
                .log(status, &format!("{function}: {message}"));
            status.code()
        }
        Err(payload) => {
            inner.set_fatal();
            inner.logger().log(
                Status::Fatal,
                &format!("{function}: internal error: {}", panic_text(&*payload)),
            );
            Status::Fatal.code()
        }
    }
}

/// A new instance of the library's model for `api`, or NULL after logging
/// why not: `checked` holds the instantiation token (GUID) the importer
/// passed, or what is wrong with the arguments.
pub fn instantiate(
    api: Api,
    function: &str,
    logger: Logger,
    checked: Result<&str, String>,
) -> *mut c_void {
    let token = match checked {
        Ok(token) => token,
        Err(message) => {
            logger.log(Status::Error, &format!("{function}: {message}"));
            return ptr::null_mut();
        }
    };
    let inner = (export_hook().instantiate)(logger);
    if inner.guid() != token {
        let message = match api {
            Api::Fmi2 => format!(
                "wrong GUID {}: this binary is {}",
                echo(token),
                inner.guid()
            ),
            Api::Fmi3 => format!(
                "wrong instantiationToken {}: this binary is {}",
                echo(token),
                inner.guid()
            ),
        };
        inner
            .logger()
            .log(Status::Error, &format!("{function}: {message}"));
        return ptr::null_mut();
    }
    let h = Box::into_raw(Box::new(Handle { api, inner }));
    INSTANCES.insert(h, 0);
    h.cast()
}

/// Free the instance `c` and the FMU states it wrote, if it is a live one;
/// anything else is ignored.
///
/// # Safety
/// No other thread may use `c` or its FMU states during the call.
pub unsafe fn free_instance(c: *mut c_void) {
    let h = c.cast::<Handle>();
    if INSTANCES.remove(h) {
        for s in STATES.remove_owned_by(h as usize) {
            // SAFETY: `s` was live (from `new_fmu_state`) and is no longer
            // registered, so it is freed exactly once.
            drop(unsafe { Box::from_raw(s as *mut FmuState) });
        }
        // SAFETY: the pointer was live: it came from Box::into_raw in
        // `instantiate`, and it is no longer registered, so never freed twice.
        let owned = unsafe { Box::from_raw(h) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(owned)));
    }
}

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

pub fn not_supported(what: &str) -> CallResult {
    Err(Failure::usage(format!("not supported: {what}")))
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
