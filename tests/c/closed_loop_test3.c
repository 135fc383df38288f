/* The closed loops of closed_loop_test.c through FMI 3.0: the same two
 * libraries (one binary serves both versions) loaded with dlopen or
 * LoadLibrary, every one of the 75 fmi3* functions resolved into a table of
 * the standard's function types (fmi3Functions.h), the value references
 * named by the generated include/fmi3/ headers. The same experiments with the
 * same parameters print the same "figure" lines, which tests/c/run requires
 * to equal the FMI 2.0 run's bit for bit (the same model code on the same
 * inputs), plus the FMI 3.0 specifics: fmi3DoStep's out-arguments, Int64
 * enumerations, the independent variable time, and an FMU state restored
 * from its serialized bytes in a second instance continuing bit for bit.
 *
 *   closed_loop_test3 PLANT_LIBRARY PLANT_TOKEN CONTROLLER_LIBRARY CONTROLLER_TOKEN
 *
 * Exits 0 when every check passed. */

#include "fmi3/CraneController.h"
#include "fmi3/CranePlant.h"
#include "fmi3Functions.h"
#include "closed_loop.h"
#include "fmi3_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define TIME_VR 999999u /* the independent variable time (modeldesc/src/xml3.rs) */

typedef struct {
#define FIELD(name) name##TYPE *name;
    FMI3_FUNCTIONS(FIELD)
    Library library;
} Api;

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    fprintf(stderr, "[%s %s %d] %s\n", (const char *)env, category, (int)status, message);
}

/* Open one FMU library and resolve every function; exits on failure. */
static Api load(const char *path) {
    Api api;
    api.library = open_library(path);
    FMI3_FUNCTIONS(RESOLVE)
    return api;
}

static fmi3Instance start(const Api *api, const char *name, const char *token) {
    fmi3Instance c = api->fmi3InstantiateCoSimulation(name, token, NULL, fmi3False, fmi3False,
                                                      fmi3False, fmi3False, NULL, 0, (void *)name,
                                                      log_message, NULL);
    CHECK(c != NULL);
    if (!c) exit(1);
    return c;
}

static void initialize(const Api *api, fmi3Instance c) {
    CHECK(api->fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK);
}

static void step(const Api *api, fmi3Instance c, double t, double h) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    fmi3Float64 last = -1.0;
    CHECK(api->fmi3DoStep(c, t, h, fmi3True, &event, &terminate, &early, &last) == fmi3OK);
    CHECK(!event && !terminate && !early && last == t + h);
}

/* As closed_loop_test.c's run_loop (Jacobi order), from step k0 to k1. */
static void run_loop(const Api *pa, fmi3Instance plant, const Api *ca, fmi3Instance ctrl,
                     Reference xr, double h, int k0, int k1, double *xp_max) {
    const fmi3ValueReference measured[3] = {CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL};
    const fmi3ValueReference inputs[4] = {CraneController_vr_xr, CraneController_vr_xp,
                                          CraneController_vr_pLe, CraneController_vr_aL};
    const fmi3ValueReference command = CraneController_vr_u, valve = CranePlant_vr_u;
    double t, y[3], u, x[4];
    int k;
    for (k = k0; k < k1; k++) {
        t = k * h;
        CHECK(pa->fmi3GetFloat64(plant, measured, 3, y, 3) == fmi3OK);
        CHECK(ca->fmi3GetFloat64(ctrl, &command, 1, &u, 1) == fmi3OK);
        x[0] = xr(t);
        x[1] = y[0];
        x[2] = y[1];
        x[3] = y[2];
        CHECK(ca->fmi3SetFloat64(ctrl, inputs, 4, x, 4) == fmi3OK);
        CHECK(pa->fmi3SetFloat64(plant, &valve, 1, &u, 1) == fmi3OK);
        step(pa, plant, t, h);
        step(ca, ctrl, t, h);
        if (y[0] > *xp_max) *xp_max = y[0];
    }
}

static void finish(const Api *api, fmi3Instance c) {
    CHECK(api->fmi3Terminate(c) == fmi3OK);
    api->fmi3FreeInstance(c);
}

/* 1: P control of the linear plant (mode 1, an Enumeration: Int64 in FMI 3.0). */
static void proportional(const Api *pa, const char *plant_token, const Api *ca, const char *ctrl_token) {
    const fmi3ValueReference mode = CraneController_vr_mode, out[2] = {CranePlant_vr_xp, TIME_VR};
    const fmi3Int64 proportional_mode = 1;
    fmi3Int64 mode_read = 0;
    fmi3Instance plant = start(pa, "plant", plant_token), ctrl = start(ca, "controller", ctrl_token);
    double xp_max = 0.0, y[2];
    CHECK(ca->fmi3SetInt64(ctrl, &mode, 1, &proportional_mode, 1) == fmi3OK);
    initialize(pa, plant);
    initialize(ca, ctrl);
    CHECK(pa->fmi3ExitInitializationMode(plant) == fmi3OK);
    CHECK(ca->fmi3ExitInitializationMode(ctrl) == fmi3OK);
    CHECK(ca->fmi3GetInt64(ctrl, &mode, 1, &mode_read, 1) == fmi3OK && mode_read == 1);
    run_loop(pa, plant, ca, ctrl, constant_reference, 1e-3, 0, 10000, &xp_max); /* 10 s */
    CHECK(pa->fmi3GetFloat64(plant, out, 2, y, 2) == fmi3OK);
    printf("  P control from 0.4 m to xr = 0.5 m: xp(10 s) = %.6f m, max %.6f m\n", y[0], xp_max);
    CHECK(fabs(y[0] - 0.5) < 1e-4);       /* no steady error (integrating plant) */
    CHECK(xp_max < 0.5 + 1e-4);           /* no overshoot */
    CHECK(fabs(y[1] - 10.0) < 1e-9);      /* time: 10 000 steps of 1 ms */
    figure("proportional.xp", y[0], 1.0);
    finish(pa, plant);
    finish(ca, ctrl);
}

/* The serialized FMU state of `c`, in a new buffer of *size bytes. */
static fmi3Byte *serialize(const Api *api, fmi3Instance c, size_t *size) {
    fmi3FMUState s = NULL;
    fmi3Byte *bytes;
    CHECK(api->fmi3GetFMUState(c, &s) == fmi3OK);
    CHECK(api->fmi3SerializedFMUStateSize(c, s, size) == fmi3OK);
    bytes = malloc(*size);
    CHECK(bytes != NULL && api->fmi3SerializeFMUState(c, s, bytes, *size) == fmi3OK);
    CHECK(api->fmi3FreeFMUState(c, &s) == fmi3OK && s == NULL);
    return bytes;
}

/* A new instance restored from serialized bytes. */
static fmi3Instance restored(const Api *api, const char *name, const char *token,
                             const fmi3Byte *bytes, size_t size) {
    fmi3Instance c = start(api, name, token);
    fmi3FMUState s = NULL;
    CHECK(api->fmi3DeserializeFMUState(c, bytes, size, &s) == fmi3OK);
    CHECK(api->fmi3SetFMUState(c, s) == fmi3OK);
    CHECK(api->fmi3FreeFMUState(c, &s) == fmi3OK);
    return c;
}

/* 2: adaptive control of the nonlinear plant with sensor noise; at 15 s both
 * FMUs' states are serialized and the run goes on in two fresh instances. */
static void adaptive(const Api *pa, const char *plant_token, const Api *ca, const char *ctrl_token) {
    const fmi3ValueReference model = CranePlant_vr_model, seed = CranePlant_vr_seed;
    const fmi3ValueReference sigma[3] = {CranePlant_vr_sigma_xp, CranePlant_vr_sigma_pLe,
                                         CranePlant_vr_sigma_aL};
    const fmi3ValueReference dead_band[3] = {CraneController_vr_u_db, CraneController_vr_u_id,
                                             CraneController_vr_t_id_hold};
    const fmi3ValueReference plant_out[3] = {CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL};
    const fmi3ValueReference ctrl_out[4] = {CraneController_vr_u, CraneController_vr_Kx_hat,
                                            CraneController_vr_w0_hat, CraneController_vr_Kp1_hat};
    const fmi3Int64 nonlinear = 2;
    const fmi3Int32 seed_value = 7;
    const fmi3Float64 noise[3] = {1e-5, 1e4, 1e-2}, db[3] = {0.05, 0.3, 1.0};
    fmi3Instance plant = start(pa, "plant", plant_token), ctrl = start(ca, "controller", ctrl_token);
    fmi3Instance plant2, ctrl2;
    fmi3Byte *plant_bytes, *ctrl_bytes;
    size_t plant_size, ctrl_size;
    double xp_max = 0.0, y[3], c[4];
    CHECK(pa->fmi3SetInt64(plant, &model, 1, &nonlinear, 1) == fmi3OK);
    CHECK(pa->fmi3SetInt32(plant, &seed, 1, &seed_value, 1) == fmi3OK);
    CHECK(pa->fmi3SetFloat64(plant, sigma, 3, noise, 3) == fmi3OK);
    CHECK(ca->fmi3SetFloat64(ctrl, dead_band, 3, db, 3) == fmi3OK);
    initialize(pa, plant);
    initialize(ca, ctrl);
    CHECK(pa->fmi3ExitInitializationMode(plant) == fmi3OK);
    CHECK(ca->fmi3ExitInitializationMode(ctrl) == fmi3OK);
    run_loop(pa, plant, ca, ctrl, stepped_reference, 1e-3, 0, 15000, &xp_max); /* 15 s */
    plant_bytes = serialize(pa, plant, &plant_size);
    ctrl_bytes = serialize(ca, ctrl, &ctrl_size);
    finish(pa, plant);
    finish(ca, ctrl);
    plant2 = restored(pa, "plant2", plant_token, plant_bytes, plant_size);
    ctrl2 = restored(ca, "controller2", ctrl_token, ctrl_bytes, ctrl_size);
    free(plant_bytes);
    free(ctrl_bytes);
    run_loop(pa, plant2, ca, ctrl2, stepped_reference, 1e-3, 15000, 30000, &xp_max); /* to 30 s */
    CHECK(pa->fmi3GetFloat64(plant2, plant_out, 3, y, 3) == fmi3OK);
    CHECK(ca->fmi3GetFloat64(ctrl2, ctrl_out, 4, c, 4) == fmi3OK);
    printf("  adaptive, nonlinear plant with noise, 30 s (restored at 15 s): xp = %.6f m, w0_hat = %.3f rad/s\n",
           y[0], c[2]);
    adaptive_result(y, c);
    finish(pa, plant2);
    finish(ca, ctrl2);
}

int main(int argc, char **argv) {
    Api plant_api, ctrl_api;
    if (argc != 5) {
        fprintf(stderr, "usage: %s PLANT_LIBRARY PLANT_TOKEN CONTROLLER_LIBRARY CONTROLLER_TOKEN\n", argv[0]);
        return 2;
    }
    plant_api = load(argv[1]);
    ctrl_api = load(argv[3]);
    /* Each library answers for its own model only, and for co-simulation only. */
    CHECK(plant_api.fmi3InstantiateCoSimulation("x", argv[4], NULL, fmi3False, fmi3False, fmi3False,
                                                fmi3False, NULL, 0, "x", log_message, NULL) == NULL);
    CHECK(plant_api.fmi3InstantiateModelExchange("x", argv[2], NULL, fmi3False, fmi3False, "x",
                                                 log_message) == NULL);
    CHECK(strcmp(plant_api.fmi3GetVersion(), "3.0") == 0);

    proportional(&plant_api, argv[2], &ctrl_api, argv[4]);
    adaptive(&plant_api, argv[2], &ctrl_api, argv[4]);

    CLOSE_LIBRARY(plant_api.library);
    CLOSE_LIBRARY(ctrl_api.library);
    printf("  %d checks, %d failed\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
