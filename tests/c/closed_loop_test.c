/* CranePlant and CraneController in one C process, as an FMI importer loads
 * them: each shared library opened with dlopen(RTLD_LOCAL), its 34 functions
 * looked up with dlsym into a table of the standard's function types, the
 * value references named by the two generated headers. A closed loop under
 * proportional control (Jacobi order, h = 1 ms) must bring the piston to the
 * reference: P control of the integrating plant Kx/s (23) leaves no steady
 * error and, with the pole at KP Kx = 1.2 rad/s far below the resonance,
 * no overshoot.
 *
 *   closed_loop_test PLANT.so PLANT_GUID CONTROLLER.so CONTROLLER_GUID
 *
 * Exits 0 when every check passed. */

#include "CraneController.h"
#include "CranePlant.h"
#include "fmi2Functions.h"
#include "fmi2_test.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
#define FIELD(name) name##TYPE *name;
    FMI2_FUNCTIONS(FIELD)
    void *library;
} Api;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %s %d] ", name, category, (int)status);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

/* Open one FMU library and resolve every function; exits on failure. */
static Api load(const char *path) {
    Api api;
    api.library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!api.library) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        exit(1);
    }
    /* POSIX's way to store a dlsym result in a function pointer. */
#define RESOLVE(name)                                                   \
    *(void **)(&api.name) = dlsym(api.library, #name);                  \
    if (!api.name) {                                                    \
        fprintf(stderr, "%s has no %s\n", path, #name);                \
        exit(1);                                                        \
    }
    FMI2_FUNCTIONS(RESOLVE)
    return api;
}

static fmi2Component start(const Api *api, const char *name, const char *guid,
                           const fmi2CallbackFunctions *cb) {
    fmi2Component c = api->fmi2Instantiate(name, fmi2CoSimulation, guid, "", cb, fmi2False, fmi2False);
    CHECK(c != NULL);
    if (!c) exit(1);
    CHECK(api->fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    return c;
}

int main(int argc, char **argv) {
    const fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    const double h = 1e-3, xr = 0.5;
    Api plant_api, ctrl_api;
    fmi2Component plant, ctrl;
    double t = 0.0, xp_max = 0.0, y[3] = {0}, u = 0.0;
    int k, one_wrong_guid;

    if (argc != 5) {
        fprintf(stderr, "usage: %s PLANT.so PLANT_GUID CONTROLLER.so CONTROLLER_GUID\n", argv[0]);
        return 2;
    }
    plant_api = load(argv[1]);
    ctrl_api = load(argv[3]);
    /* Each library answers for its own model only: RTLD_LOCAL keeps them apart. */
    one_wrong_guid = plant_api.fmi2Instantiate("x", fmi2CoSimulation, argv[4], "", &cb, fmi2False, fmi2False) == NULL;
    CHECK(one_wrong_guid);

    plant = start(&plant_api, "plant", argv[2], &cb);
    ctrl = start(&ctrl_api, "controller", argv[4], &cb);
    {
        const fmi2ValueReference mode = CraneController_vr_mode;
        const fmi2Integer proportional = 1;
        CHECK(ctrl_api.fmi2SetInteger(ctrl, &mode, 1, &proportional) == fmi2OK);
    }
    CHECK(plant_api.fmi2EnterInitializationMode(plant) == fmi2OK);
    CHECK(ctrl_api.fmi2EnterInitializationMode(ctrl) == fmi2OK);
    CHECK(plant_api.fmi2ExitInitializationMode(plant) == fmi2OK);
    CHECK(ctrl_api.fmi2ExitInitializationMode(ctrl) == fmi2OK);

    {
        const fmi2ValueReference measured[3] = {CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL};
        const fmi2ValueReference inputs[4] = {CraneController_vr_xr, CraneController_vr_xp,
                                              CraneController_vr_pLe, CraneController_vr_aL};
        const fmi2ValueReference command = CraneController_vr_u, valve = CranePlant_vr_u;
        for (k = 0; k < 10000; k++) { /* 10 s, Jacobi order */
            double x[4];
            CHECK(plant_api.fmi2GetReal(plant, measured, 3, y) == fmi2OK);
            CHECK(ctrl_api.fmi2GetReal(ctrl, &command, 1, &u) == fmi2OK);
            x[0] = xr;
            x[1] = y[0];
            x[2] = y[1];
            x[3] = y[2];
            CHECK(ctrl_api.fmi2SetReal(ctrl, inputs, 4, x) == fmi2OK);
            CHECK(plant_api.fmi2SetReal(plant, &valve, 1, &u) == fmi2OK);
            CHECK(plant_api.fmi2DoStep(plant, t, h, fmi2True) == fmi2OK);
            CHECK(ctrl_api.fmi2DoStep(ctrl, t, h, fmi2True) == fmi2OK);
            t += h;
            if (y[0] > xp_max) xp_max = y[0];
        }
        CHECK(plant_api.fmi2GetReal(plant, measured, 1, y) == fmi2OK);
    }
    printf("  P control from 0.4 m to xr = %.1f m: xp(10 s) = %.6f m, max %.6f m\n", xr, y[0], xp_max);
    CHECK(fabs(y[0] - xr) < 1e-4);   /* no steady error (integrating plant) */
    CHECK(xp_max < xr + 1e-4);       /* no overshoot */

    CHECK(plant_api.fmi2Terminate(plant) == fmi2OK);
    CHECK(ctrl_api.fmi2Terminate(ctrl) == fmi2OK);
    plant_api.fmi2FreeInstance(plant);
    ctrl_api.fmi2FreeInstance(ctrl);
    dlclose(plant_api.library);
    dlclose(ctrl_api.library);
    printf("  %d checks, %d failed\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
