/* CranePlant from C: the generated header and the official fmi2Functions.h in
 * one translation unit (so the compiler checks every declaration against the
 * standard's), a short co-simulation checked against values computed here
 * from docs/model.md, bad inputs, and FMU state round trips.
 *
 *   plant_test GUID
 *
 * GUID is the one in the FMU's modelDescription.xml (tests/c/run reads it).
 * Exits 0 when every check passed. */

#include "CranePlant.h"
#include "fmi2Functions.h"
#include "fmi2_test.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Every function of the standard (fmi2_test.h's list), through the
 * standard's function types: a missing or differently typed declaration in
 * CranePlant.h fails to compile. */
/* A struct of typed pointers: each initializer converts without a cast, so
 * -Werror turns any mismatch into a compile error. */
#define FIELD(name) name##TYPE *name;
static const struct {
    FMI2_FUNCTIONS(FIELD)
} api = {
#define INIT(name) name,
    FMI2_FUNCTIONS(INIT)
};
#define COUNT(name) +1
enum { N_FUNCTIONS = 0 FMI2_FUNCTIONS(COUNT) };

#define CHECK_STATUS(call, want)                                               \
    do {                                                                       \
        fmi2Status got_ = (call);                                              \
        checks++;                                                              \
        if (got_ != (want)) {                                                  \
            failures++;                                                        \
            fprintf(stderr, "FAILED %s:%d: %s returned %d, expected %d\n",    \
                    __FILE__, __LINE__, #call, (int)got_, (int)(want));        \
        }                                                                      \
    } while (0)

/* What the logger saw, through componentEnvironment. */
typedef struct {
    int messages;
    int errors;
    char last[1024];
} Log;

static void logger(fmi2ComponentEnvironment env, fmi2String instanceName,
                   fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    Log *log = (Log *)env;
    va_list args;
    va_start(args, message);
    vsnprintf(log->last, sizeof log->last, message, args);
    va_end(args);
    log->messages++;
    if (status >= fmi2Error) {
        log->errors++;
    }
    if (getenv("PLANT_TEST_VERBOSE")) {
        fprintf(stderr, "  [%s] %s (status %d): %s\n", instanceName, category,
                (int)status, log->last);
    }
}

/* The parameters this test sets, and the values docs/model.md derives from them. */
static const double A1 = 1.2272e-2, A2 = 8.4234e-3, Bp = 5.0e3;
static const double Kq = 2.0e-3, Kc = 3.0e-11, xp0 = 0.1;

static double real(fmi2Component c, fmi2ValueReference vr) {
    fmi2Real x = NAN;
    CHECK_STATUS(fmi2GetReal(c, &vr, 1, &x), fmi2OK);
    return x;
}

static int close_to(double got, double want, double rel) {
    return fabs(got - want) <= rel * fabs(want);
}

/* Instantiate, set the parameters, initialize with the start at 0. */
static fmi2Component start(const char *guid, const fmi2CallbackFunctions *cb) {
    fmi2Component c = fmi2Instantiate("plant", fmi2CoSimulation, guid, "",
                                      cb, fmi2False, fmi2False);
    CHECK(c != NULL);
    if (c == NULL) {
        return NULL;
    }
    CHECK_STATUS(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 20.0),
                 fmi2OK);
    {
        const fmi2ValueReference vr[] = {
            CranePlant_vr_A1, CranePlant_vr_A2, CranePlant_vr_Bp,
            CranePlant_vr_Kq, CranePlant_vr_Kc, CranePlant_vr_xp0};
        const fmi2Real value[] = {A1, A2, Bp, Kq, Kc, xp0};
        CHECK_STATUS(fmi2SetReal(c, vr, 6, value), fmi2OK);
    }
    CHECK_STATUS(fmi2EnterInitializationMode(c), fmi2OK);
    CHECK_STATUS(fmi2ExitInitializationMode(c), fmi2OK);
    return c;
}

static void steps(fmi2Component c, double *t, int n, double h) {
    int i;
    for (i = 0; i < n; i++) {
        fmi2Status s = fmi2DoStep(c, *t, h, fmi2True);
        if (s != fmi2OK) {
            CHECK_STATUS(s, fmi2OK);
            return;
        }
        *t += h;
    }
}

/* After 10 s of u = 1 the transients are gone (with these parameters the
 * resonance near 20 rad/s decays as exp(-2.0 t), the real pole is at -7.8
 * rad/s; the pressures ring at MPa around a steady pLe of 76 kPa, so 10 s
 * rather than 5 for 1e-6 on pLe too): the piston moves at Kx = Kq (A1 + A2) / (A1^2 + A2^2 + Kc Bp) (docs/model.md 1.5),
 * the spring force is zero, so (1) gives A1 p1 - A2 p2 = Bp vp, that is
 * pLe = Bp Kx / A1 (17). */
static void test_steady_velocity(const char *guid, const fmi2CallbackFunctions *cb) {
    const double Kx = Kq * (A1 + A2) / (A1 * A1 + A2 * A2 + Kc * Bp);
    const fmi2ValueReference u = CranePlant_vr_u;
    const fmi2Real one = 1.0;
    double t = 0.0;
    fmi2Component c = start(guid, cb);
    if (c == NULL) {
        return;
    }
    CHECK(close_to(real(c, CranePlant_vr_xp), xp0, 1e-12));
    CHECK(real(c, CranePlant_vr_vp) == 0.0);
    CHECK_STATUS(fmi2SetReal(c, &u, 1, &one), fmi2OK);
    steps(c, &t, 10000, 1e-3);
    {
        fmi2Real now = NAN;
        CHECK_STATUS(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &now), fmi2OK);
        CHECK(close_to(now, 10.0, 1e-12));
    }
    CHECK(close_to(real(c, CranePlant_vr_vp), Kx, 1e-6));
    CHECK(close_to(real(c, CranePlant_vr_vL), Kx, 1e-6));
    CHECK(close_to(real(c, CranePlant_vr_pLe), Bp * Kx / A1, 1e-6));
    CHECK(fabs(real(c, CranePlant_vr_aL)) < 1e-6);
    CHECK(close_to(real(c, CranePlant_vr_xv), 1.0, 1e-9));
    printf("  steady state after 10 s of u = 1: vp = %.9g m/s (Kx = %.9g), pLe = %.6g Pa\n",
           real(c, CranePlant_vr_vp), Kx, real(c, CranePlant_vr_pLe));
    printf("  relative to the bounds: vp/Kx - 1 = %.1e, vL/Kx - 1 = %.1e, pLe/(Bp Kx/A1) - 1 = %.1e, "
           "aL = %.1e, xv - 1 = %.1e\n",
           real(c, CranePlant_vr_vp) / Kx - 1.0, real(c, CranePlant_vr_vL) / Kx - 1.0,
           real(c, CranePlant_vr_pLe) / (Bp * Kx / A1) - 1.0, real(c, CranePlant_vr_aL),
           real(c, CranePlant_vr_xv) - 1.0);
    CHECK_STATUS(fmi2Terminate(c), fmi2OK);
    fmi2FreeInstance(c);
}

static void test_bad_input(const char *guid, const fmi2CallbackFunctions *cb, Log *log) {
    const fmi2ValueReference xp = CranePlant_vr_xp, u = CranePlant_vr_u;
    const fmi2ValueReference unknown = 9999;
    fmi2Real x = 0.0;
    const fmi2Real nan = NAN;
    fmi2Component c;
    int errors;

    /* Refused at instantiation: wrong GUID, no callbacks, model exchange. */
    errors = log->errors;
    CHECK(fmi2Instantiate("bad", fmi2CoSimulation, "{not-the-guid}", "", cb,
                          fmi2False, fmi2False) == NULL);
    CHECK(log->errors == errors + 1 && strstr(log->last, "GUID") != NULL);
    CHECK(fmi2Instantiate("bad", fmi2CoSimulation, guid, "", NULL, fmi2False,
                          fmi2False) == NULL);
    CHECK(fmi2Instantiate("bad", fmi2ModelExchange, guid, "", cb, fmi2False,
                          fmi2False) == NULL);
    CHECK(fmi2Instantiate("bad", fmi2CoSimulation, NULL, "", cb, fmi2False,
                          fmi2False) == NULL);

    /* No instance. */
    CHECK_STATUS(fmi2GetReal(NULL, &xp, 1, &x), fmi2Error);
    CHECK_STATUS(fmi2DoStep(NULL, 0.0, 1e-3, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2SetupExperiment(NULL, fmi2False, 0, 0, fmi2False, 0), fmi2Error);
    fmi2FreeInstance(NULL);

    c = fmi2Instantiate("bad", fmi2CoSimulation, guid, "", cb, fmi2False, fmi2False);
    CHECK(c != NULL);
    if (c == NULL) {
        return;
    }
    /* Illegal call sequence: stepping before initialization. */
    errors = log->errors;
    CHECK_STATUS(fmi2DoStep(c, 0.0, 1e-3, fmi2True), fmi2Error);
    CHECK(log->errors == errors + 1 && strstr(log->last, "illegal call sequence") != NULL);
    CHECK_STATUS(fmi2EnterInitializationMode(c), fmi2OK);
    CHECK_STATUS(fmi2ExitInitializationMode(c), fmi2OK);

    /* NULL arrays with n > 0, unknown and wrong-type value references, NaN. */
    CHECK_STATUS(fmi2GetReal(c, NULL, 1, &x), fmi2Error);
    CHECK_STATUS(fmi2GetReal(c, &xp, 1, NULL), fmi2Error);
    CHECK_STATUS(fmi2SetReal(c, NULL, 1, &x), fmi2Error);
    CHECK_STATUS(fmi2GetReal(c, NULL, 0, NULL), fmi2OK);
    CHECK_STATUS(fmi2GetReal(c, &unknown, 1, &x), fmi2Error);
    CHECK_STATUS(fmi2SetReal(c, &unknown, 1, &x), fmi2Error);
    {
        fmi2Integer i = 0;
        fmi2Boolean b = 0;
        fmi2String s = NULL;
        CHECK_STATUS(fmi2GetInteger(c, &xp, 1, &i), fmi2Error);
        CHECK_STATUS(fmi2GetBoolean(c, &xp, 1, &b), fmi2Error);
        CHECK_STATUS(fmi2GetString(c, &xp, 1, &s), fmi2Error);
    }
    CHECK_STATUS(fmi2SetReal(c, &u, 1, &nan), fmi2Error);
    CHECK_STATUS(fmi2SetReal(c, &xp, 1, &x), fmi2Error); /* an output */

    /* Steps: h <= 0, wrong communication point, NaN, past stopTime (none set). */
    CHECK_STATUS(fmi2DoStep(c, 0.0, 0.0, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2DoStep(c, 0.0, -1e-3, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2DoStep(c, 1.0, 1e-3, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2DoStep(c, NAN, 1e-3, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2GetStatus(c, fmi2DoStepStatus, NULL), fmi2Error);
    CHECK_STATUS(fmi2CancelStep(c), fmi2Error);
    {
        fmi2Real dv = 0.0;
        CHECK_STATUS(fmi2GetDirectionalDerivative(c, &xp, 1, &u, 1, &dv, &dv), fmi2Error);
    }

    /* Still usable after all that. */
    CHECK_STATUS(fmi2DoStep(c, 0.0, 1e-3, fmi2True), fmi2OK);
    CHECK_STATUS(fmi2GetReal(c, &xp, 1, &x), fmi2OK);
    CHECK_STATUS(fmi2Terminate(c), fmi2OK);
    CHECK_STATUS(fmi2DoStep(c, 1e-3, 1e-3, fmi2True), fmi2Error);
    fmi2FreeInstance(c);
}

static void outputs(fmi2Component c, fmi2Real y[9]) {
    static const fmi2ValueReference vr[9] = {
        CranePlant_vr_xp, CranePlant_vr_pLe, CranePlant_vr_aL,
        CranePlant_vr_xL, CranePlant_vr_vp,  CranePlant_vr_vL,
        CranePlant_vr_p1, CranePlant_vr_p2,  CranePlant_vr_xv};
    CHECK_STATUS(fmi2GetReal(c, vr, 9, y), fmi2OK);
}

/* Save at t = 0.5 s, run on, restore (from the object and from serialized
 * bytes) and run the same steps again: bit-identical results. */
static void test_fmu_state(const char *guid, const fmi2CallbackFunctions *cb) {
    const fmi2ValueReference u = CranePlant_vr_u;
    const fmi2Real half = 0.5;
    fmi2Real at_save[9], after[9], again[9];
    fmi2FMUstate saved = NULL, copy = NULL, bad = NULL;
    size_t size = 0;
    fmi2Byte *bytes;
    double t = 0.0, t_saved;
    fmi2Component c = start(guid, cb);
    if (c == NULL) {
        return;
    }
    CHECK_STATUS(fmi2SetReal(c, &u, 1, &half), fmi2OK);
    steps(c, &t, 500, 1e-3);
    t_saved = t;
    outputs(c, at_save);
    CHECK_STATUS(fmi2GetFMUstate(c, &saved), fmi2OK);
    CHECK(saved != NULL);
    CHECK_STATUS(fmi2SerializedFMUstateSize(c, saved, &size), fmi2OK);
    CHECK(size > 0);
    bytes = malloc(size);
    CHECK(bytes != NULL);
    if (bytes == NULL) {
        return;
    }
    CHECK_STATUS(fmi2SerializeFMUstate(c, saved, bytes, size), fmi2OK);
    CHECK_STATUS(fmi2SerializeFMUstate(c, saved, bytes, size - 1), fmi2Error);

    steps(c, &t, 300, 1e-3);
    outputs(c, after);

    /* Back from the state object. */
    CHECK_STATUS(fmi2SetFMUstate(c, saved), fmi2OK);
    t = t_saved;
    outputs(c, again);
    CHECK(memcmp(again, at_save, sizeof again) == 0);
    steps(c, &t, 300, 1e-3);
    outputs(c, again);
    CHECK(memcmp(again, after, sizeof again) == 0);

    /* Back from the serialized bytes. */
    CHECK_STATUS(fmi2DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK);
    CHECK(copy != NULL);
    CHECK_STATUS(fmi2SetFMUstate(c, copy), fmi2OK);
    t = t_saved;
    outputs(c, again);
    CHECK(memcmp(again, at_save, sizeof again) == 0);
    steps(c, &t, 300, 1e-3);
    outputs(c, again);
    CHECK(memcmp(again, after, sizeof again) == 0);

    /* Corrupted and truncated bytes are refused, and nothing is allocated. */
    bytes[size / 2] ^= 0x10;
    CHECK_STATUS(fmi2DeSerializeFMUstate(c, bytes, size, &bad), fmi2Error);
    CHECK(bad == NULL);
    bytes[size / 2] ^= 0x10;
    CHECK_STATUS(fmi2DeSerializeFMUstate(c, bytes, size - 1, &bad), fmi2Error);
    CHECK_STATUS(fmi2DeSerializeFMUstate(c, NULL, size, &bad), fmi2Error);
    CHECK(bad == NULL);
    CHECK_STATUS(fmi2SetFMUstate(c, NULL), fmi2Error);

    /* Get into an existing state object overwrites it. */
    CHECK_STATUS(fmi2GetFMUstate(c, &copy), fmi2OK);

    {
        /* A freed state object is refused without reading the freed memory
           (valgrind would report an invalid read). */
        fmi2FMUstate dangling = copy, again = copy;
        CHECK_STATUS(fmi2FreeFMUstate(c, &copy), fmi2OK);
        CHECK_STATUS(fmi2SetFMUstate(c, dangling), fmi2Error);
        CHECK_STATUS(fmi2FreeFMUstate(c, &again), fmi2Error);
    }
    CHECK_STATUS(fmi2FreeFMUstate(c, &saved), fmi2OK);
    CHECK(saved == NULL);
    CHECK_STATUS(fmi2FreeFMUstate(c, &copy), fmi2OK); /* NULL: nothing to do */
    free(bytes);
    CHECK_STATUS(fmi2Terminate(c), fmi2OK);
    fmi2FreeInstance(c);
    /* Calls after free are undefined by the standard; this library refuses
       them without reading the freed instance (valgrind checks that). */
    CHECK_STATUS(fmi2DoStep(c, 0.0, 1e-3, fmi2True), fmi2Error);
    CHECK_STATUS(fmi2Reset(c), fmi2Error);
    fmi2FreeInstance(c);
}

/* fmi2Reset restores the start values and time; two instances are independent. */
static void test_reset_and_two_instances(const char *guid, const fmi2CallbackFunctions *cb) {
    const fmi2ValueReference u = CranePlant_vr_u;
    const fmi2Real one = 1.0;
    fmi2Real ya[9], yb[9];
    double ta = 0.0, tb = 0.0;
    fmi2Component a = start(guid, cb), b = start(guid, cb);
    if (a == NULL || b == NULL) {
        return;
    }
    CHECK_STATUS(fmi2SetReal(a, &u, 1, &one), fmi2OK);
    steps(a, &ta, 100, 1e-3);
    steps(b, &tb, 100, 1e-3);
    outputs(a, ya);
    outputs(b, yb);
    CHECK(ya[0] > xp0 + 1e-3);
    CHECK(close_to(yb[0], xp0, 1e-12) && fabs(yb[4]) < 1e-12);
    CHECK_STATUS(fmi2Reset(a), fmi2OK);
    CHECK_STATUS(fmi2EnterInitializationMode(a), fmi2OK);
    CHECK_STATUS(fmi2ExitInitializationMode(a), fmi2OK);
    CHECK(real(a, CranePlant_vr_u) == 0.0);
    CHECK(real(a, CranePlant_vr_xp0) == 0.4); /* the start value again */
    CHECK_STATUS(fmi2DoStep(a, 0.0, 1e-3, fmi2True), fmi2OK);
    fmi2FreeInstance(a);
    fmi2FreeInstance(b);
}

int main(int argc, char **argv) {
    Log log;
    fmi2CallbackFunctions cb;
    if (argc != 2) {
        fprintf(stderr, "usage: %s GUID\n", argv[0]);
        return 2;
    }
    setvbuf(stdout, NULL, _IONBF, 0); /* keep the order with stderr */
    memset(&log, 0, sizeof log);
    cb.logger = logger;
    cb.allocateMemory = calloc;
    cb.freeMemory = free;
    cb.stepFinished = NULL;
    cb.componentEnvironment = &log;

#define NOT_NULL(name) CHECK(api.name != NULL);
    FMI2_FUNCTIONS(NOT_NULL)
    CHECK(N_FUNCTIONS == 34);
    CHECK(strcmp(fmi2GetVersion(), fmi2Version) == 0);
    CHECK(strcmp(fmi2GetTypesPlatform(), fmi2TypesPlatform) == 0);

    test_steady_velocity(argv[1], &cb);
    test_bad_input(argv[1], &cb, &log);
    test_fmu_state(argv[1], &cb);
    test_reset_and_two_instances(argv[1], &cb);

    printf("  %d checks, %d failed; the FMU logged %d messages (%d errors, all expected)\n",
           checks, failures, log.messages, log.errors);
    return failures == 0 ? 0 : 1;
}
