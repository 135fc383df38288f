//! The 34 functions of the FMI 2.0 co-simulation API as plain `extern "C"`
//! items (so cbindgen sees them). Each one checks its pointers, turns them
//! into slices and calls the instance through `fmu_core::boundary` (shared
//! with the FMI 3.0 functions), which enforces the FMI 2.0 state table,
//! logs failures and stops panics at the border.
#![allow(non_snake_case)]

use std::ffi::{c_char, c_int};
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

const FMI2: Api = Api {
    prefix: "fmi2",
    token: "GUID",
};

/// Run `f` on the instance `c` as `function` under the FMI 2.0 state table.
///
/// # Safety
/// `c` NULL or any pointer (checked against the live instances); no other
/// thread may use or free it during the call.
unsafe fn boundary(
    c: fmi2Component,
    function: &str,
    call: Call,
    f: impl FnOnce(&mut dyn Component) -> CallResult,
) -> fmi2Status {
    // SAFETY: per this function's contract.
    unsafe { boundary::boundary(FMI2, c, function, call, f) }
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
        let logger = logger(
            functions.logger,
            functions.componentEnvironment,
            name.as_deref().unwrap_or("?"),
            loggingOn != 0,
        );
        // SAFETY: per this function's contract.
        let guid = unsafe { text(fmuGUID, "fmuGUID") };
        let checked = name.and(guid).and_then(|guid| {
            if fmuType == FMI2_CO_SIMULATION {
                Ok(guid)
            } else {
                Err(format!(
                    "fmuType = {fmuType}: this FMU supports co-simulation (fmi2CoSimulation) only"
                ))
            }
        });
        Some(boundary::instantiate(
            FMI2,
            fmu_core::export::model_type(),
            "fmi2Instantiate",
            logger,
            checked,
        ))
    });
    made.ok().flatten().unwrap_or(ptr::null_mut())
}

/// # Safety
/// No other thread may use `c` during the call. NULL, foreign and already
/// freed pointers are ignored.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: per this function's contract.
    unsafe { boundary::free_instance(c) }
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
            let names = pointers::categories(categories, nCategories)?;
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
            fmu_state::get_fmu_state(c, i, FMUstate)
        })
    }
}

/// # Safety
/// `FMUstate` a live FMU state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        boundary(c, "fmi2SetFMUstate", Call::FmuState, |i| {
            fmu_state::set_fmu_state(i, FMUstate)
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
            fmu_state::free_fmu_state(FMUstate)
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
            fmu_state::fmu_state_size(FMUstate, size)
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
            fmu_state::serialize_fmu_state(FMUstate, serializedState.cast(), size)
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
            fmu_state::deserialize_fmu_state(c, i, serializedState.cast(), size, FMUstate)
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
