//! The functions of the FMI 3.0 API (`fmi3Functions.h`) that this FMU
//! offers, as plain `extern "C"` items (so cbindgen sees them); the others
//! are in `refused`. They check their pointers, turn them into slices and
//! call the instance core of `fmu-core` through `fmu_core::boundary`
//! (live-handle registry, state table, logging, panics), with the FMI 3.0
//! state table of `state_machine`. The get and set functions of the types
//! no variable has refuse every value reference (`no_variable!`).
#![allow(non_snake_case, clippy::too_many_arguments)]

use std::ffi::c_char;
use std::panic::catch_unwind;
use std::ptr;

use fmu_core::Status;
use fmu_core::boundary;
use fmu_core::fmu_state;
use fmu_core::pointers::{self, out, text};
use fmu_core::values::ScalarType;

use crate::access::{get, none, set};
use crate::call::boundary;
use crate::logger::logger;
use crate::state_machine::Call;
use crate::types::*;

pub use crate::refused::*;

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
        boundary(instance, here!(), Call::SetDebugLogging, |i| {
            let names = pointers::categories(categories, nCategories)?;
            i.set_debug_logging(loggingOn, &names)
        })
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
        boundary::instantiate(
            crate::call::FMI3,
            fmu_core::export::model_type(),
            here!(),
            logger,
            checked,
        )
    });
    made.unwrap_or(ptr::null_mut())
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
        boundary(instance, here!(), Call::EnterInitializationMode, |i| {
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
        })
    }
}

/// Enters Step Mode (eventModeUsed=false).
///
/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        boundary(instance, here!(), Call::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe { boundary(instance, here!(), Call::Terminate, |i| i.terminate()) }
}

/// # Safety
/// `instance` NULL or any pointer (checked).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe { boundary(instance, here!(), Call::Reset, |i| i.reset()) }
}

// ----- Getting and setting variable values --------------------------------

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
    unsafe { get(instance, here!(), ScalarType::Float64, vrs, out, |x| x) }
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
    unsafe { get(instance, here!(), ScalarType::Int32, vrs, out, |x| x as i32) }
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
    unsafe { get(instance, here!(), ScalarType::Int64, vrs, out, |x| x as i64) }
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
        get(instance, here!(), ScalarType::Boolean, vrs, out, |x| {
            x != 0.0
        })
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
    unsafe { get(instance, here!(), ScalarType::String, vrs, out, none) }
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(get instance; (valueReferences, nValueReferences), (values, nValueReferences))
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
    unsafe { set(instance, here!(), ScalarType::Float64, vrs, input, |x| x) }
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
    unsafe { set(instance, here!(), ScalarType::Int32, vrs, input, f64::from) }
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
        set(instance, here!(), ScalarType::Int64, vrs, input, |x| {
            x as f64
        })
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
    let ty = ScalarType::Boolean;
    unsafe {
        set(instance, here!(), ty, vrs, input, |b: u8| {
            (b != 0) as u8 as f64
        })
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
    unsafe {
        set(instance, here!(), ScalarType::String, vrs, input, |_| {
            f64::NAN
        })
    }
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValues))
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
    no_variable!(set instance; (valueReferences, nValueReferences), (values, nValueReferences))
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
        boundary(instance, here!(), Call::FmuState, |i| {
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
        boundary(instance, here!(), Call::FmuState, |i| {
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
        boundary(instance, here!(), Call::FmuState, |_| {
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
        boundary(instance, here!(), Call::FmuState, |_| {
            fmu_state::fmu_state_size(FMUState, size)
        })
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
        boundary(instance, here!(), Call::FmuState, |_| {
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
        boundary(instance, here!(), Call::FmuState, |i| {
            fmu_state::deserialize_fmu_state(instance, i, serializedState, size, FMUState)
        })
    }
}

// ----- Co-Simulation ------------------------------------------------------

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
        boundary(instance, here!(), Call::DoStep, |i| {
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
