/* Shared by the FMI 3.0 C tests: the 75 functions of fmi3FunctionTypes.h as
 * an X-macro list (each X(name) can be used with the standard's name##TYPE
 * function types) and (check.h) the CHECK macro. */
#ifndef CRANE_TEST_FMI3_H
#define CRANE_TEST_FMI3_H

#include "check.h"

#define FMI3_FUNCTIONS(X) \
    X(fmi3ActivateModelPartition) \
    X(fmi3CompletedIntegratorStep) \
    X(fmi3DeserializeFMUState) \
    X(fmi3DoStep) \
    X(fmi3EnterConfigurationMode) \
    X(fmi3EnterContinuousTimeMode) \
    X(fmi3EnterEventMode) \
    X(fmi3EnterInitializationMode) \
    X(fmi3EnterStepMode) \
    X(fmi3EvaluateDiscreteStates) \
    X(fmi3ExitConfigurationMode) \
    X(fmi3ExitInitializationMode) \
    X(fmi3FreeFMUState) \
    X(fmi3FreeInstance) \
    X(fmi3GetAdjointDerivative) \
    X(fmi3GetBinary) \
    X(fmi3GetBoolean) \
    X(fmi3GetClock) \
    X(fmi3GetContinuousStateDerivatives) \
    X(fmi3GetContinuousStates) \
    X(fmi3GetDirectionalDerivative) \
    X(fmi3GetEventIndicators) \
    X(fmi3GetFMUState) \
    X(fmi3GetFloat32) \
    X(fmi3GetFloat64) \
    X(fmi3GetInt16) \
    X(fmi3GetInt32) \
    X(fmi3GetInt64) \
    X(fmi3GetInt8) \
    X(fmi3GetIntervalDecimal) \
    X(fmi3GetIntervalFraction) \
    X(fmi3GetNominalsOfContinuousStates) \
    X(fmi3GetNumberOfContinuousStates) \
    X(fmi3GetNumberOfEventIndicators) \
    X(fmi3GetNumberOfVariableDependencies) \
    X(fmi3GetOutputDerivatives) \
    X(fmi3GetShiftDecimal) \
    X(fmi3GetShiftFraction) \
    X(fmi3GetString) \
    X(fmi3GetUInt16) \
    X(fmi3GetUInt32) \
    X(fmi3GetUInt64) \
    X(fmi3GetUInt8) \
    X(fmi3GetVariableDependencies) \
    X(fmi3GetVersion) \
    X(fmi3InstantiateCoSimulation) \
    X(fmi3InstantiateModelExchange) \
    X(fmi3InstantiateScheduledExecution) \
    X(fmi3Reset) \
    X(fmi3SerializeFMUState) \
    X(fmi3SerializedFMUStateSize) \
    X(fmi3SetBinary) \
    X(fmi3SetBoolean) \
    X(fmi3SetClock) \
    X(fmi3SetContinuousStates) \
    X(fmi3SetDebugLogging) \
    X(fmi3SetFMUState) \
    X(fmi3SetFloat32) \
    X(fmi3SetFloat64) \
    X(fmi3SetInt16) \
    X(fmi3SetInt32) \
    X(fmi3SetInt64) \
    X(fmi3SetInt8) \
    X(fmi3SetIntervalDecimal) \
    X(fmi3SetIntervalFraction) \
    X(fmi3SetShiftDecimal) \
    X(fmi3SetShiftFraction) \
    X(fmi3SetString) \
    X(fmi3SetTime) \
    X(fmi3SetUInt16) \
    X(fmi3SetUInt32) \
    X(fmi3SetUInt64) \
    X(fmi3SetUInt8) \
    X(fmi3Terminate) \
    X(fmi3UpdateDiscreteStates)

#endif
