/* Shared by the C tests: the 34 functions of FMI 2.0 as an X-macro list
 * (each X(name) can be used with the standard's name##TYPE function types)
 * and (check.h) a CHECK macro that counts checks and failures. */
#ifndef CRANE_TEST_FMI2_H
#define CRANE_TEST_FMI2_H

#include "check.h"

#define FMI2_FUNCTIONS(X) \
    X(fmi2GetTypesPlatform) \
    X(fmi2GetVersion) \
    X(fmi2SetDebugLogging) \
    X(fmi2Instantiate) \
    X(fmi2FreeInstance) \
    X(fmi2SetupExperiment) \
    X(fmi2EnterInitializationMode) \
    X(fmi2ExitInitializationMode) \
    X(fmi2Terminate) \
    X(fmi2Reset) \
    X(fmi2GetReal) \
    X(fmi2GetInteger) \
    X(fmi2GetBoolean) \
    X(fmi2GetString) \
    X(fmi2SetReal) \
    X(fmi2SetInteger) \
    X(fmi2SetBoolean) \
    X(fmi2SetString) \
    X(fmi2GetFMUstate) \
    X(fmi2SetFMUstate) \
    X(fmi2FreeFMUstate) \
    X(fmi2SerializedFMUstateSize) \
    X(fmi2SerializeFMUstate) \
    X(fmi2DeSerializeFMUstate) \
    X(fmi2GetDirectionalDerivative) \
    X(fmi2SetRealInputDerivatives) \
    X(fmi2GetRealOutputDerivatives) \
    X(fmi2DoStep) \
    X(fmi2CancelStep) \
    X(fmi2GetStatus) \
    X(fmi2GetRealStatus) \
    X(fmi2GetIntegerStatus) \
    X(fmi2GetBooleanStatus) \
    X(fmi2GetStringStatus)

#endif
