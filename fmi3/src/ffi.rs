//! Every function of the FMI 3.0 API (`fmi3Functions.h`) as a plain
//! `extern "C"` item (so cbindgen sees them). The co-simulation functions
//! check their pointers, turn them into slices and call the instance core
//! of `fmu-core` through `fmu_core::boundary` (live-handle registry, state
//! table, logging, panics), with the FMI 3.0 state table of
//! `state_machine`. Model Exchange, Scheduled Execution, Event Mode, clock
//! and configuration functions exist and return fmi3Error with the reason
//! (`refuse!`), as do the get and set functions of the types no variable
//! has (`no_variable!`).
#![allow(non_snake_case, clippy::too_many_arguments)]

use std::ffi::c_char;
use std::panic::catch_unwind;
use std::ptr;

use fmu_core::boundary::{self, Api, not_supported};
use fmu_core::fmu_state;
use fmu_core::pointers::{self, out, slice, slice_mut, text};
use fmu_core::values::ScalarType;
use fmu_core::{CallResult, Component, Failure, Status};

use crate::logger::logger;
use crate::state_machine::Call;
use crate::types::*;

const FMI3: Api = Api {
    prefix: "fmi3",
    token: "instantiationToken",
};

/// The name of the enclosing function (`fmi3SetTime`), for its messages.
macro_rules! here {
    () => {{
        fn f() {}
        let path = std::any::type_name_of_val(&f);
        let path = path.strip_suffix("::f").unwrap_or(path);
        path.rsplit("::").next().unwrap_or(path)
    }};
}

/// The body of a function of an interface or capability this FMU does not
/// offer: an error naming why, in the states of `call`; the other
/// arguments are not used.
macro_rules! refuse {
    ($instance:ident, $call:expr, $why:expr $(; $($unused:ident),*)?) => {{
        $(let _ = ($($unused),*);)?
        // SAFETY: `boundary` checks the instance against the live ones.
        unsafe { boundary($instance, here!(), $call, |_| not_supported($why)) }
    }};
}

/// The body of a get or set function of a type no variable has: every
/// value reference is refused, so the values are never read nor written
/// (taken as bytes, whatever their type).
macro_rules! no_variable {
    ($get_or_set:ident, $instance:ident, $vrs:expr, ($values:ident, $n:ident)) => {{
        let ty = ScalarType::Other(&here!()["fmi3Get".len()..]);
        let values = ($values.cast::<u8>(), $n);
        // SAFETY: as for `get` and `set`; the values are never accessed.
        unsafe { $get_or_set($instance, here!(), ty, $vrs, values, |_| unreachable!()) }
    }};
}

/// Run `f` on the instance `c` as `function` under the FMI 3.0 state table.
///
/// # Safety
/// `c` NULL or any pointer (checked against the live instances); no other
/// thread may use or free it during the call.
unsafe fn boundary(
    c: fmi3Instance,
    function: &str,
    call: Call,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> fmi3Status {
    // SAFETY: per this function's contract.
    unsafe { boundary::boundary(FMI3, c, function, call, f) }
}

const CO_SIMULATION_ONLY: &str =
    "this FMU is co-simulation only (hasEventMode=false, no Model Exchange or Scheduled Execution)";
const NO_CLOCKS: &str = "clocks: this FMU has none";

// ----- Inquire version and set debug logging ------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// `c` an instance; `categories` NULL or `nCategories` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3SetDebugLogging",
            Call::SetDebugLogging,
            |i| {
                let names = pointers::categories(categories, nCategories)?;
                i.set_debug_logging(loggingOn, &names)
            },
        )
    }
}

// ----- Creation and destruction -------------------------------------------

/// # Safety
/// The strings NULL or NUL-terminated; `requiredIntermediateVariables` NULL
/// or `nRequiredIntermediateVariables` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // The FMU never returns early (mightReturnEarlyFromDoStep=false) and
    // never calls back during a step (providesIntermediateUpdate=false).
    let _ = (
        resourcePath,
        visible,
        earlyReturnAllowed,
        requiredIntermediateVariables,
        intermediateUpdate,
    );
    let made = catch_unwind(|| {
        // SAFETY: per this function's contract.
        let name = unsafe { text(instanceName, "instanceName") };
        let logger = logger(&name, instanceEnvironment, logMessage, loggingOn);
        // SAFETY: per this function's contract.
        let token = unsafe { text(instantiationToken, "instantiationToken") };
        let checked = name.and(token).and_then(|token| {
            if eventModeUsed {
                Err(
                    "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode=false)"
                        .into(),
                )
            } else if nRequiredIntermediateVariables > 0 {
                Err(format!(
                    "nRequiredIntermediateVariables = {nRequiredIntermediateVariables}, but this \
                     FMU provides no intermediate update (providesIntermediateUpdate=false)"
                ))
            } else {
                Ok(token)
            }
        });
        boundary::instantiate(FMI3, "fmi3InstantiateCoSimulation", logger, checked)
    });
    made.unwrap_or(ptr::null_mut())
}

/// Log why an interface this FMU lacks cannot be instantiated; NULL.
fn no_instance(
    function: &str,
    instanceName: fmi3String,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        // SAFETY: the caller passes a NULL or NUL-terminated name.
        let name = unsafe { text(instanceName, "instanceName") };
        let logger = logger(&name, instanceEnvironment, logMessage, false);
        logger.log(Status::Error, &format!("{function}: {CO_SIMULATION_ONLY}"));
    });
    ptr::null_mut()
}

/// Model Exchange is not offered: logs why and returns NULL.
///
/// # Safety
/// `instanceName` NULL or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = (instantiationToken, resourcePath, visible, loggingOn);
    no_instance(
        "fmi3InstantiateModelExchange",
        instanceName,
        instanceEnvironment,
        logMessage,
    )
}

/// Scheduled Execution is not offered: logs why and returns NULL.
///
/// # Safety
/// `instanceName` NULL or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3LockPreemptionCallback,
    unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (instantiationToken, resourcePath, visible, loggingOn);
    let _ = (clockUpdate, lockPreemption, unlockPreemption);
    no_instance(
        "fmi3InstantiateScheduledExecution",
        instanceName,
        instanceEnvironment,
        logMessage,
    )
}

/// # Safety
/// No other thread may use `instance` during the call. NULL, foreign and
/// already freed pointers are ignored.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: per this function's contract.
    unsafe { boundary::free_instance(instance) }
}

// ----- Initialization, termination, reset ---------------------------------

/// FMI 2.0's setup of the experiment and the entry into initialization in one call.
///
/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3EnterInitializationMode",
            Call::EnterInitializationMode,
            |i| {
                let setup = i.setup_experiment(
                    toleranceDefined.then_some(tolerance),
                    startTime,
                    stopTimeDefined.then_some(stopTime),
                );
                if let Err(f) = &setup
                    && f.status > Status::Warning
                {
                    return setup;
                }
                i.enter_initialization_mode()?;
                setup // Ok, or the warning of a clamped tolerance
            },
        )
    }
}

/// Enters Step Mode (eventModeUsed=false).
///
/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3ExitInitializationMode",
            Call::ExitInitializationMode,
            |i| i.exit_initialization_mode(),
        )
    }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3EnterEventMode (hasEventMode=false: this FMU has no Event Mode)",
            Call::EnterEventMode,
            |_| Ok(Status::Ok),
        )
    }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3Terminate", Call::Terminate, |i| {
            i.terminate()
        })
    }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe { boundary(instance, "fmi3Reset", Call::Reset, |i| i.reset()) }
}

// ----- Getting and setting variable values --------------------------------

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
unsafe fn get<T>(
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
unsafe fn set<T: Copy>(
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
fn none<T>(_: f64) -> T {
    unreachable!("no variable has this type, so no value is read")
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let (vrs, out) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        get(
            instance,
            "fmi3GetFloat64",
            ScalarType::Float64,
            vrs,
            out,
            |x| x,
        )
    }
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    let (vrs, out) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        get(instance, "fmi3GetInt32", ScalarType::Int32, vrs, out, |x| {
            x as i32
        })
    }
}

/// Enumerations are read as Int64.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    let (vrs, out) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        get(instance, "fmi3GetInt64", ScalarType::Int64, vrs, out, |x| {
            x as i64
        })
    }
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    let (vrs, out) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        get(
            instance,
            "fmi3GetBoolean",
            ScalarType::Boolean,
            vrs,
            out,
            |x| x != 0.0,
        )
    }
}

/// There are no String variables: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    let (vrs, out) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        get(
            instance,
            "fmi3GetString",
            ScalarType::String,
            vrs,
            out,
            none,
        )
    }
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float32,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int8,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt8,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int16,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt16,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt32,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences`, `valueSizes` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No clocks: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status {
    no_variable!(
        get,
        instance,
        (valueReferences, nValueReferences),
        (values, nValueReferences)
    )
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let (vrs, input) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        set(
            instance,
            "fmi3SetFloat64",
            ScalarType::Float64,
            vrs,
            input,
            |x| x,
        )
    }
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    let (vrs, input) = ((valueReferences, nValueReferences), (values, nValues));
    unsafe {
        set(
            instance,
            "fmi3SetInt32",
            ScalarType::Int32,
            vrs,
            input,
            f64::from,
        )
    }
}

/// Enumerations are written as Int64 (checked against their items' range).
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    let (vrs, input) = ((valueReferences, nValueReferences), (values, nValues));
    // Beyond 2^53 the f64 is rounded, but every such value is out of range.
    unsafe {
        set(
            instance,
            "fmi3SetInt64",
            ScalarType::Int64,
            vrs,
            input,
            |x| x as f64,
        )
    }
}

/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // Read as bytes: any non-zero byte is true.
    let (vrs, input) = (
        (valueReferences, nValueReferences),
        (values.cast::<u8>(), nValues),
    );
    let from = |b: u8| (b != 0) as u8 as f64;
    unsafe {
        set(
            instance,
            "fmi3SetBoolean",
            ScalarType::Boolean,
            vrs,
            input,
            from,
        )
    }
}

/// There are no String variables: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    let (vrs, input) = ((valueReferences, nValueReferences), (values, nValues));
    let ty = ScalarType::String;
    unsafe { set(instance, "fmi3SetString", ty, vrs, input, |_| f64::NAN) }
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float32,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int8,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt8,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int16,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt16,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt32,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No variable has this type: any value reference is refused.
///
/// # Safety
/// `valueReferences`, `valueSizes` and `values` NULL or of their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValues)
    )
}

/// No clocks: any value reference is refused.
///
/// # Safety
/// `valueReferences` and `values` NULL or `nValueReferences` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Clock,
) -> fmi3Status {
    no_variable!(
        set,
        instance,
        (valueReferences, nValueReferences),
        (values, nValueReferences)
    )
}

// ----- Variable dependencies ----------------------------------------------

const NO_DEPENDENCIES: &str =
    "variable dependencies at run time (the model description's ModelStructure lists them)";

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    refuse!(instance, Call::Dependencies, NO_DEPENDENCIES; valueReference, nDependencies)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status {
    refuse!(instance, Call::Dependencies, NO_DEPENDENCIES; dependent, elementIndicesOfDependent, independents, elementIndicesOfIndependents, dependencyKinds, nDependencies)
}

// ----- FMU state ----------------------------------------------------------

/// # Safety
/// `FMUState` NULL or writable; `*FMUState` NULL or a live FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3GetFMUState", Call::FmuState, |i| {
            fmu_state::get_fmu_state(instance, i, FMUState)
        })
    }
}

/// # Safety
/// `FMUState` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3SetFMUState", Call::FmuState, |i| {
            fmu_state::set_fmu_state(i, FMUState)
        })
    }
}

/// # Safety
/// `FMUState` NULL or writable; `*FMUState` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3FreeFMUState", Call::FmuState, |_| {
            fmu_state::free_fmu_state(FMUState)
        })
    }
}

/// # Safety
/// `size` NULL or writable; `FMUState` any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3SerializedFMUStateSize",
            Call::FmuState,
            |_| fmu_state::fmu_state_size(FMUState, size),
        )
    }
}

/// # Safety
/// `serializedState` NULL or `size` writable bytes; `FMUState` any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3SerializeFMUState", Call::FmuState, |_| {
            fmu_state::serialize_fmu_state(FMUState, serializedState, size)
        })
    }
}

/// # Safety
/// `serializedState` NULL or `size` readable bytes; `FMUState` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        boundary(instance, "fmi3DeserializeFMUState", Call::FmuState, |i| {
            fmu_state::deserialize_fmu_state(instance, i, serializedState, size, FMUState)
        })
    }
}

// ----- Derivatives and configuration (capability flags false) -------------

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    refuse!(instance, Call::Derivatives, "directional derivatives (providesDirectionalDerivatives=false)"; unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    refuse!(instance, Call::Derivatives, "adjoint derivatives (providesAdjointDerivatives=false)"; unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    refuse!(
        instance,
        Call::EnterConfigurationMode,
        "Configuration Mode: this FMU has no structural parameters"
    )
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3ExitConfigurationMode (this FMU never is in Configuration Mode)",
            Call::ExitConfigurationMode,
            |_| Ok(Status::Ok),
        )
    }
}

// ----- Clocks (this FMU has none) -----------------------------------------

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, intervals, qualifiers)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, counters, resolutions, qualifiers)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    shifts: *mut fmi3Float64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, shifts)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, counters, resolutions)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    intervals: *const fmi3Float64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, intervals)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, counters, resolutions)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    shifts: *const fmi3Float64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, shifts)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    refuse!(instance, Call::Clocks, NO_CLOCKS; valueReferences, nValueReferences, counters, resolutions)
}

// ----- Event Mode and Model Exchange (not offered) ------------------------

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; time)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; continuousStates, nContinuousStates)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; derivatives, nContinuousStates)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; eventIndicators, nEventIndicators)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; continuousStates, nContinuousStates)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; nominals, nContinuousStates)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; nEventIndicators)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; nContinuousStates)
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    clockReference: fmi3ValueReference,
    activationTime: fmi3Float64,
) -> fmi3Status {
    refuse!(instance, Call::OtherInterface, CO_SIMULATION_ONLY; clockReference, activationTime)
}

// ----- Co-Simulation ------------------------------------------------------

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(
            instance,
            "fmi3EnterStepMode (eventModeUsed=false: fmi3ExitInitializationMode enters Step Mode)",
            Call::EnterStepMode,
            |_| Ok(Status::Ok),
        )
    }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    refuse!(instance, Call::GetOutputDerivatives, "output derivatives (maxOutputDerivativeOrder=0)"; valueReferences, nValueReferences, orders, values, nValues)
}

/// One communication step. The FMU never needs event handling, never asks
/// to terminate and never returns early; `lastSuccessfulTime` is the time
/// reached (on fmi3Discard: where the step started).
///
/// # Safety
/// The out-pointers NULL (refused) or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    unsafe {
        boundary(instance, "fmi3DoStep", Call::DoStep, |i| {
            let event = out(eventHandlingNeeded, "eventHandlingNeeded")?;
            let terminate = out(terminateSimulation, "terminateSimulation")?;
            let early = out(earlyReturn, "earlyReturn")?;
            let last = out(lastSuccessfulTime, "lastSuccessfulTime")?;
            let stepped = i.do_step(currentCommunicationPoint, communicationStepSize);
            (*event, *terminate, *early, *last) = (false, false, false, i.time());
            stepped
        })
    }
}
