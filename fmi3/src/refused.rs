//! The functions of the FMI 3.0 API this FMU does not offer, as plain
//! `extern "C"` items beside those of `ffi`: Model Exchange and Scheduled
//! Execution, Event and Configuration Mode, clocks, derivatives and
//! run-time dependencies. Each returns fmi3Error (or NULL) with the reason
//! in the log, in the states the FMI 3.0 state table allows it (`refuse!`).
#![allow(non_snake_case, clippy::too_many_arguments)]

use fmu_core::Status;

use crate::call::{CO_SIMULATION_ONLY, NO_CLOCKS, boundary, no_instance};
use crate::state_machine::Call;
use crate::types::*;

const NO_DEPENDENCIES: &str =
    "variable dependencies at run time (the model description's ModelStructure lists them)";

// ----- Other interfaces: Model Exchange, Scheduled Execution ---------------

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
    no_instance(here!(), instanceName, instanceEnvironment, logMessage)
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
    no_instance(here!(), instanceName, instanceEnvironment, logMessage)
}

// ----- Modes this FMU never enters ----------------------------------------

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

// ----- Derivatives and dependencies (capability flags false) --------------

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
