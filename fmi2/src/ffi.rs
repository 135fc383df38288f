//! The 34 functions of the FMI 2.0 co-simulation API as plain `extern "C"`
//! items (so cbindgen sees them). Each one checks its pointers, turns them
//! into slices and calls the instance through `boundary`, which enforces the
//! state machine, logs failures and stops panics at the border.
#![allow(non_snake_case)]

use std::collections::BTreeSet;
use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;
use std::sync::Mutex;

use crate::instance::{CallResult, Component, Failure};
use crate::logger::Logger;
use crate::state_machine::{Call, State};
use crate::types::*;
use crate::values::ScalarType;
use crate::{ModelType, export_hook};

/// The addresses of the live objects of one kind this library handed out.
/// A pointer is dereferenced only after it was found here, so NULL, foreign
/// and freed pointers are refused without reading the memory they point to
/// (after a free the memory may belong to someone else).
struct Registry(Mutex<BTreeSet<usize>>);

impl Registry {
    const fn new() -> Self {
        Registry(Mutex::new(BTreeSet::new()))
    }

    fn set(&self) -> std::sync::MutexGuard<'_, BTreeSet<usize>> {
        // A panic while the lock is held cannot leave the set inconsistent.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn insert<T>(&self, p: *mut T) {
        self.set().insert(p as usize);
    }

    fn contains<T>(&self, p: *const T) -> bool {
        !p.is_null() && self.set().contains(&(p as usize))
    }

    /// Whether `p` was live; it is not any more.
    fn remove<T>(&self, p: *const T) -> bool {
        let mut set = self.set();
        let was = !p.is_null() && set.remove(&(p as usize));
        if set.is_empty() {
            // Free the set's node too: a static is never dropped, and a
            // library unloaded with dlclose would leak it.
            *set = BTreeSet::new();
        }
        was
    }
}

/// The live instances (from fmi2Instantiate, not yet freed).
static INSTANCES: Registry = Registry::new();
/// The live FMU state objects.
static STATES: Registry = Registry::new();

struct Handle {
    inner: Box<dyn Component>,
}

/// What `fmi2GetFMUstate` hands out.
struct FmuState {
    bytes: Vec<u8>,
}

/// A new FMU state object holding `bytes`, registered as live.
fn new_fmu_state(bytes: Vec<u8>) -> fmi2FMUstate {
    let p = Box::into_raw(Box::new(FmuState { bytes }));
    STATES.insert(p);
    p.cast()
}

fn model_type() -> &'static ModelType {
    export_hook()
}

/// The instance behind `c`, if `c` is a live one.
///
/// # Safety
/// No other thread may free `c` or use it during the call (FMI 2.0: one
/// thread at a time per instance). NULL, foreign and freed pointers are
/// refused without being read.
unsafe fn handle<'a>(c: fmi2Component) -> Option<&'a mut Handle> {
    let h = c.cast::<Handle>();
    // SAFETY: registered pointers come from Box::into_raw in fmi2Instantiate
    // and are unregistered before they are freed.
    INSTANCES.contains(h).then(|| unsafe { &mut *h })
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    (payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the instance `c` as the API function `function`: NULL and
/// foreign pointers are refused, the state machine is enforced, failures are
/// logged and panics become fmi2Fatal.
///
/// # Safety
/// As for `handle`.
unsafe fn boundary(
    c: fmi2Component,
    function: &str,
    call: Call,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> fmi2Status {
    // SAFETY: per this function's contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return Status::Error.code(); // No instance, so no logger to tell.
    };
    let inner = &mut *h.inner;
    let state = inner.state();
    if state == State::Fatal {
        inner.logger().log(
            Status::Fatal,
            &format!(
                "{function}: the instance had a fatal error; only fmi2FreeInstance is possible"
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

/// `n` elements at `p`; NULL is allowed only for `n == 0`.
///
/// # Safety
/// A non-NULL `p` must point to `n` readable elements.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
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
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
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
unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: per this function's contract.
    unsafe { p.as_mut() }.ok_or_else(|| Failure::usage(format!("{what} is NULL")))
}

/// # Safety
/// A non-NULL `s` must be a NUL-terminated string.
unsafe fn text<'a>(s: fmi2String, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: per this function's contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

fn not_supported(what: &str) -> CallResult {
    Err(Failure::usage(format!("not supported: {what}")))
}

/// The FMU state object behind `s`, if it is a live one.
///
/// # Safety
/// No other thread may free `s` during the call. NULL, foreign and freed
/// pointers are refused without being read.
unsafe fn fmu_state<'a>(s: fmi2FMUstate) -> Result<&'a mut FmuState, Failure> {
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

// ----- Inquire platform and version ---------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// ----- Creation and destruction -------------------------------------------

/// # Safety
/// The strings must be NULL or NUL-terminated; `functions` NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = (fmuResourceLocation, visible);
    let made = catch_unwind(|| {
        // SAFETY: per this function's contract.
        let functions = unsafe { functions.as_ref() }?;
        // SAFETY: per this function's contract.
        let name = unsafe { text(instanceName, "instanceName") };
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            name.as_deref().unwrap_or("?"),
            loggingOn != 0,
        );
        // SAFETY: per this function's contract.
        let guid = unsafe { text(fmuGUID, "fmuGUID") };
        let checked = name.and(guid).and_then(|guid| {
            if fmuType == FMI2_CO_SIMULATION {
                Ok(guid.to_owned())
            } else {
                Err(format!(
                    "fmuType = {fmuType}: this FMU supports co-simulation (fmi2CoSimulation) only"
                ))
            }
        });
        let guid = match checked {
            Ok(guid) => guid,
            Err(message) => {
                logger.log(Status::Error, &format!("fmi2Instantiate: {message}"));
                return None;
            }
        };
        let inner = (model_type().instantiate)(logger);
        if inner.guid() != guid {
            let message = format!("wrong GUID {guid}: this binary is {}", inner.guid());
            inner
                .logger()
                .log(Status::Error, &format!("fmi2Instantiate: {message}"));
            return None;
        }
        let h = Box::into_raw(Box::new(Handle { inner }));
        INSTANCES.insert(h);
        Some(h.cast())
    });
    made.ok().flatten().unwrap_or(ptr::null_mut())
}

/// # Safety
/// No other thread may use `c` during the call. NULL, foreign and already
/// freed pointers are ignored.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let h = c.cast::<Handle>();
    if INSTANCES.remove(h) {
        // SAFETY: the pointer was live: it came from Box::into_raw in
        // fmi2Instantiate, and it is no longer registered, so never freed twice.
        let owned = unsafe { Box::from_raw(h) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(owned)));
    }
}

/// # Safety
/// `c` an instance; `categories` NULL or `nCategories` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SetDebugLogging", Call::SetDebugLogging, |i| {
            let names = slice(categories, nCategories, "categories")?;
            let names = (names.iter().map(|&s| text(s, "a category")))
                .collect::<Result<Vec<_>, _>>()
                .map_err(Failure::usage)?;
            i.set_debug_logging(loggingOn != 0, &names)
        })
    }
}

// ----- Initialization, termination, reset ---------------------------------

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SetupExperiment", Call::SetupExperiment, |i| {
            i.setup_experiment(
                (toleranceDefined != 0).then_some(tolerance),
                startTime,
                (stopTimeDefined != 0).then_some(stopTime),
            )
        })
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        boundary(
            c,
            "fmi2EnterInitializationMode",
            Call::EnterInitializationMode,
            |i| i.enter_initialization_mode(),
        )
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        boundary(
            c,
            "fmi2ExitInitializationMode",
            Call::ExitInitializationMode,
            |i| i.exit_initialization_mode(),
        )
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe { boundary(c, "fmi2Terminate", Call::Terminate, |i| i.terminate()) }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe { boundary(c, "fmi2Reset", Call::Reset, |i| i.reset()) }
}

// ----- Getting and setting variable values --------------------------------

/// Get `nvr` values of type `ty` into `value`, converted by `to`.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
unsafe fn get<T>(
    c: fmi2Component,
    function: &str,
    ty: ScalarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    to: impl Fn(f64) -> T,
) -> fmi2Status {
    unsafe {
        boundary(c, function, Call::Get, |i| {
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            i.get(ty, vrs, &mut |k, x| out[k] = to(x))
        })
    }
}

/// Set `nvr` values of type `ty` from `value`, converted by `from`.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
unsafe fn set<T: Copy>(
    c: fmi2Component,
    function: &str,
    ty: ScalarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    from: impl Fn(T) -> f64,
) -> fmi2Status {
    unsafe {
        boundary(c, function, Call::Set, |i| {
            let vrs = slice(vr, nvr, "vr")?;
            let values = slice(value, nvr, "value")?;
            i.set(ty, vrs, &|k| from(values[k]))
        })
    }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { get(c, "fmi2GetReal", ScalarType::Real, vr, nvr, value, |x| x) }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get(
            c,
            "fmi2GetInteger",
            ScalarType::Integer,
            vr,
            nvr,
            value,
            |x| x as fmi2Integer,
        )
    }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get(
            c,
            "fmi2GetBoolean",
            ScalarType::Boolean,
            vr,
            nvr,
            value,
            |x| (x != 0.0) as fmi2Boolean,
        )
    }
}

/// There are no String variables: any value reference is refused.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        get(
            c,
            "fmi2GetString",
            ScalarType::String,
            vr,
            nvr,
            value,
            |_| ptr::null(),
        )
    }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set(c, "fmi2SetReal", ScalarType::Real, vr, nvr, value, |x| x) }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set(
            c,
            "fmi2SetInteger",
            ScalarType::Integer,
            vr,
            nvr,
            value,
            f64::from,
        )
    }
}

/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set(
            c,
            "fmi2SetBoolean",
            ScalarType::Boolean,
            vr,
            nvr,
            value,
            |b: c_int| (b != 0) as u8 as f64,
        )
    }
}

/// There are no String variables: any value reference is refused.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // No variable is a String, so `set` refuses every value reference before reading a value.
    unsafe {
        set(
            c,
            "fmi2SetString",
            ScalarType::String,
            vr,
            nvr,
            value,
            |_| f64::NAN,
        )
    }
}

// ----- FMU state ----------------------------------------------------------

/// # Safety
/// `FMUstate` NULL or writable; `*FMUstate` NULL or a live FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetFMUstate", Call::FmuState, |i| {
            let slot = out(FMUstate, "FMUstate")?;
            let bytes = i.save_state()?;
            if slot.is_null() {
                *slot = new_fmu_state(bytes);
            } else {
                fmu_state(*slot)?.bytes = bytes;
            }
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `FMUstate` a live FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SetFMUstate", Call::FmuState, |i| {
            i.restore_state(&fmu_state(FMUstate)?.bytes)
        })
    }
}

/// # Safety
/// `FMUstate` NULL or writable; `*FMUstate` NULL or a live FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2FreeFMUstate", Call::FmuState, |_| {
            let slot = out(FMUstate, "FMUstate")?;
            if !slot.is_null() {
                let p = (*slot).cast::<FmuState>();
                if !STATES.remove(p) {
                    return Err(not_a_state());
                }
                // SAFETY: `p` was live (from `new_fmu_state`) and is no longer
                // registered, so it is freed exactly once.
                drop(Box::from_raw(p));
                *slot = ptr::null_mut();
            }
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `FMUstate` a live FMU state; `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SerializedFMUstateSize", Call::FmuState, |_| {
            *out(size, "size")? = fmu_state(FMUstate)?.bytes.len();
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `FMUstate` a live FMU state; `serializedState` NULL or `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SerializeFMUstate", Call::FmuState, |_| {
            let bytes = &fmu_state(FMUstate)?.bytes;
            if size < bytes.len() {
                return Err(Failure::usage(format!(
                    "size = {size} is less than the {} bytes needed",
                    bytes.len()
                )));
            }
            let buffer = slice_mut(serializedState.cast::<u8>(), bytes.len(), "serializedState")?;
            buffer.copy_from_slice(bytes);
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `serializedState` NULL or `size` readable bytes; `FMUstate` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2DeSerializeFMUstate", Call::FmuState, |i| {
            let slot = out(FMUstate, "FMUstate")?;
            let bytes = slice(serializedState.cast::<u8>(), size, "serializedState")?;
            i.check_state(bytes)?;
            if slot.is_null() {
                *slot = new_fmu_state(bytes.to_vec());
            } else {
                fmu_state(*slot)?.bytes = bytes.to_vec();
            }
            Ok(Status::Ok)
        })
    }
}

// ----- Functions this FMU does not offer (capability flags false) ---------

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let _ = (
        vUnknown_ref,
        nUnknown,
        vKnown_ref,
        nKnown,
        dvKnown,
        dvUnknown,
    );
    unsafe {
        boundary(
            c,
            "fmi2GetDirectionalDerivative",
            Call::GetDirectionalDerivative,
            |_| not_supported("directional derivatives (providesDirectionalDerivative=false)"),
        )
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    unsafe {
        boundary(
            c,
            "fmi2SetRealInputDerivatives",
            Call::SetRealInputDerivatives,
            |_| not_supported("input derivatives (canInterpolateInputs=false)"),
        )
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    unsafe {
        boundary(
            c,
            "fmi2GetRealOutputDerivatives",
            Call::GetRealOutputDerivatives,
            |_| not_supported("output derivatives (maxOutputDerivativeOrder=0)"),
        )
    }
}

// ----- Stepping -----------------------------------------------------------

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    unsafe {
        boundary(c, "fmi2DoStep", Call::DoStep, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// # Safety
/// `c` must be NULL or an instance not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Call::CancelStep is allowed in no state: steps are never asynchronous here.
    unsafe {
        boundary(
            c,
            "fmi2CancelStep (no asynchronous step is ever in progress)",
            Call::CancelStep,
            |_| Ok(Status::Ok),
        )
    }
}

fn no_status(kind: fmi2StatusKind) -> CallResult {
    Err(Failure {
        status: Status::Discard,
        message: format!("status kind {kind} is not available (steps are synchronous)"),
    })
}

/// # Safety
/// `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetStatus", Call::GetStatus, |_| {
            out(value, "value")?;
            no_status(s)
        })
    }
}

/// # Safety
/// `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetRealStatus", Call::GetStatus, |i| {
            let value = out(value, "value")?;
            if s != FMI2_LAST_SUCCESSFUL_TIME {
                return no_status(s);
            }
            *value = i.time();
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetIntegerStatus", Call::GetStatus, |_| {
            out(value, "value")?;
            no_status(s)
        })
    }
}

/// # Safety
/// `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetBooleanStatus", Call::GetStatus, |_| {
            let value = out(value, "value")?;
            if s != FMI2_TERMINATED {
                return no_status(s);
            }
            *value = 0; // The model never asks to end the simulation.
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2GetStringStatus", Call::GetStatus, |_| {
            out(value, "value")?;
            no_status(s)
        })
    }
}
