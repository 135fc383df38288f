/* CranePlant and CraneController in one C process, as an FMI importer loads
 * them: each shared library opened with dlopen(RTLD_LOCAL) on Linux or
 * LoadLibrary on Windows, its 34 functions looked up with dlsym or
 * GetProcAddress into a table of the standard's function types, the value
 * references named by the two generated headers.
 *
 * 1. A closed loop under proportional control (Jacobi order, h = 1 ms) must
 *    bring the piston to the reference: P control of the integrating plant
 *    Kx/s (23) leaves no steady error and, with the pole at KP Kx = 1.2 rad/s
 *    far below the resonance, no overshoot.
 * 2. The report's experiment in short: the nonlinear plant with seeded sensor
 *    noise under the adaptive controller, reference steps, 30 s.
 * The final figures of both are printed as "figure NAME HEXFLOAT DECIMAL
 * SCALE" lines, so that the runs of the Linux and the Windows binaries can be
 * compared (tests/c/compare_figures.py).
 *
 *   closed_loop_test PLANT_LIBRARY PLANT_GUID CONTROLLER_LIBRARY CONTROLLER_GUID
 *
 * Exits 0 when every check passed. */

#include "CraneController.h"
#include "CranePlant.h"
#include "fmi2Functions.h"
#include "closed_loop.h"
#include "fmi2_test.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
#define FIELD(name) name##TYPE *name;
    FMI2_FUNCTIONS(FIELD)
    Library library;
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
    api.library = open_library(path);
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

/* The loop of both FMUs (Jacobi order: all outputs at t, then all inputs,
 * then both steps) for n steps of h from t0, the reference xr(t). */

static void run_loop(const Api *pa, fmi2Component plant, const Api *ca, fmi2Component ctrl,
                     Reference xr, double h, int n, double *xp_max) {
    const fmi2ValueReference measured[3] = {CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL};
    const fmi2ValueReference inputs[4] = {CraneController_vr_xr, CraneController_vr_xp,
                                          CraneController_vr_pLe, CraneController_vr_aL};
    const fmi2ValueReference command = CraneController_vr_u, valve = CranePlant_vr_u;
    double t = 0.0, y[3], u, x[4];
    int k;
    for (k = 0; k < n; k++) {
        CHECK(pa->fmi2GetReal(plant, measured, 3, y) == fmi2OK);
        CHECK(ca->fmi2GetReal(ctrl, &command, 1, &u) == fmi2OK);
        x[0] = xr(t);
        x[1] = y[0];
        x[2] = y[1];
        x[3] = y[2];
        CHECK(ca->fmi2SetReal(ctrl, inputs, 4, x) == fmi2OK);
        CHECK(pa->fmi2SetReal(plant, &valve, 1, &u) == fmi2OK);
        CHECK(pa->fmi2DoStep(plant, t, h, fmi2True) == fmi2OK);
        CHECK(ca->fmi2DoStep(ctrl, t, h, fmi2True) == fmi2OK);
        t = (k + 1) * h;
        if (y[0] > *xp_max) *xp_max = y[0];
    }
}

static void finish(const Api *api, fmi2Component c) {
    CHECK(api->fmi2Terminate(c) == fmi2OK);
    api->fmi2FreeInstance(c);
}

/* 1: P control of the linear plant. */
static void proportional(const Api *pa, const char *plant_guid, const Api *ca, const char *ctrl_guid,
                         const fmi2CallbackFunctions *cb) {
    const fmi2ValueReference mode = CraneController_vr_mode, out = CranePlant_vr_xp;
    const fmi2Integer proportional_mode = 1;
    fmi2Component plant = start(pa, "plant", plant_guid, cb), ctrl = start(ca, "controller", ctrl_guid, cb);
    double xp_max = 0.0, xp;
    CHECK(ca->fmi2SetInteger(ctrl, &mode, 1, &proportional_mode) == fmi2OK);
    CHECK(pa->fmi2EnterInitializationMode(plant) == fmi2OK);
    CHECK(ca->fmi2EnterInitializationMode(ctrl) == fmi2OK);
    CHECK(pa->fmi2ExitInitializationMode(plant) == fmi2OK);
    CHECK(ca->fmi2ExitInitializationMode(ctrl) == fmi2OK);
    run_loop(pa, plant, ca, ctrl, constant_reference, 1e-3, 10000, &xp_max); /* 10 s */
    CHECK(pa->fmi2GetReal(plant, &out, 1, &xp) == fmi2OK);
    printf("  P control from 0.4 m to xr = 0.5 m: xp(10 s) = %.6f m, max %.6f m\n", xp, xp_max);
    CHECK(fabs(xp - 0.5) < 1e-4); /* no steady error (integrating plant) */
    CHECK(xp_max < 0.5 + 1e-4);   /* no overshoot */
    figure("proportional.xp", xp, 1.0);
    finish(pa, plant);
    finish(ca, ctrl);
}

/* 2: adaptive control of the nonlinear plant with sensor noise. */
static void adaptive(const Api *pa, const char *plant_guid, const Api *ca, const char *ctrl_guid,
                     const fmi2CallbackFunctions *cb) {
    const fmi2ValueReference model = CranePlant_vr_model, seed = CranePlant_vr_seed;
    const fmi2ValueReference sigma[3] = {CranePlant_vr_sigma_xp, CranePlant_vr_sigma_pLe,
                                         CranePlant_vr_sigma_aL};
    const fmi2ValueReference dead_band[3] = {CraneController_vr_u_db, CraneController_vr_u_id,
                                             CraneController_vr_t_id_hold};
    const fmi2ValueReference plant_out[3] = {CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL};
    const fmi2ValueReference ctrl_out[4] = {CraneController_vr_u, CraneController_vr_Kx_hat,
                                            CraneController_vr_w0_hat, CraneController_vr_Kp1_hat};
    const fmi2Integer nonlinear = 2, seed_value = 7;
    const fmi2Real noise[3] = {1e-5, 1e4, 1e-2}, db[3] = {0.05, 0.3, 1.0};
    fmi2Component plant = start(pa, "plant", plant_guid, cb), ctrl = start(ca, "controller", ctrl_guid, cb);
    double xp_max = 0.0, y[3], c[4];
    CHECK(pa->fmi2SetInteger(plant, &model, 1, &nonlinear) == fmi2OK);
    CHECK(pa->fmi2SetInteger(plant, &seed, 1, &seed_value) == fmi2OK);
    CHECK(pa->fmi2SetReal(plant, sigma, 3, noise) == fmi2OK);
    CHECK(ca->fmi2SetReal(ctrl, dead_band, 3, db) == fmi2OK);
    CHECK(pa->fmi2EnterInitializationMode(plant) == fmi2OK);
    CHECK(ca->fmi2EnterInitializationMode(ctrl) == fmi2OK);
    CHECK(pa->fmi2ExitInitializationMode(plant) == fmi2OK);
    CHECK(ca->fmi2ExitInitializationMode(ctrl) == fmi2OK);
    run_loop(pa, plant, ca, ctrl, stepped_reference, 1e-3, 30000, &xp_max); /* 30 s */
    CHECK(pa->fmi2GetReal(plant, plant_out, 3, y) == fmi2OK);
    CHECK(ca->fmi2GetReal(ctrl, ctrl_out, 4, c) == fmi2OK);
    printf("  adaptive, nonlinear plant with noise, 30 s: xp = %.6f m (xr = %.1f m), w0_hat = %.3f rad/s\n",
           y[0], stepped_reference(29.0), c[2]);
    adaptive_result(y, c);
    finish(pa, plant);
    finish(ca, ctrl);
}

int main(int argc, char **argv) {
    const fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    Api plant_api, ctrl_api;

    if (argc != 5) {
        fprintf(stderr, "usage: %s PLANT_LIBRARY PLANT_GUID CONTROLLER_LIBRARY CONTROLLER_GUID\n", argv[0]);
        return 2;
    }
    plant_api = load(argv[1]);
    ctrl_api = load(argv[3]);
    /* Each library answers for its own model only: RTLD_LOCAL keeps them apart. */
    CHECK(plant_api.fmi2Instantiate("x", fmi2CoSimulation, argv[4], "", &cb, fmi2False, fmi2False) == NULL);

    proportional(&plant_api, argv[2], &ctrl_api, argv[4], &cb);
    adaptive(&plant_api, argv[2], &ctrl_api, argv[4], &cb);

    CLOSE_LIBRARY(plant_api.library);
    CLOSE_LIBRARY(ctrl_api.library);
    printf("  %d checks, %d failed\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
