/* Shared by the closed-loop tests of both FMI versions (closed_loop_test.c,
 * closed_loop_test3.c): loading a library as an importer does, the
 * reference signals of the two experiments, and the figure lines that
 * tests/c/run and compare_figures.py compare between runs. */
#ifndef CRANE_TEST_CLOSED_LOOP_H
#define CRANE_TEST_CLOSED_LOOP_H

#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Stores the function NAME of LIB in *SLOT (a function pointer); 0 if absent.
 * The pointer is copied bytewise: ISO C has no cast between object and
 * function pointers. */
#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
#define OPEN_LIBRARY(path) LoadLibraryA(path)
#define CLOSE_LIBRARY(lib) FreeLibrary(lib)
static int symbol(Library lib, const char *name, void *slot) {
    FARPROC f = GetProcAddress(lib, name);
    memcpy(slot, &f, sizeof f);
    return f != NULL;
}
#else
#include <dlfcn.h>
typedef void *Library;
#define OPEN_LIBRARY(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define CLOSE_LIBRARY(lib) dlclose(lib)
static int symbol(Library lib, const char *name, void *slot) {
    void *f = dlsym(lib, name);
    memcpy(slot, &f, sizeof f);
    return f != NULL;
}
#endif

/* The library at `path`, opened as an importer opens it; exits on failure. */
static Library open_library(const char *path) {
    Library lib = OPEN_LIBRARY(path);
    if (!lib) {
        fprintf(stderr, "cannot load %s\n", path);
        exit(1);
    }
    return lib;
}

/* For an X-macro list of functions inside a loader with the variables
 * `api` (a struct with one field per function) and `path`: resolves NAME
 * into api.NAME, or exits naming the missing function. */
#define RESOLVE(name)                                                   \
    if (!symbol(api.library, #name, &api.name)) {                       \
        fprintf(stderr, "%s has no %s\n", path, #name);                \
        exit(1);                                                        \
    }

/* A figure for the cross-platform comparison: exact (hex float), readable,
 * and the scale of the variable, against which a difference is judged. */
static void figure(const char *name, double v, double scale) {
    printf("figure %s %a %.17g %g\n", name, v, v, scale);
}

/* A reference signal xr(t). */
typedef double (*Reference)(double t);

static double constant_reference(double t) {
    (void)t;
    return 0.5;
}

/* The report's reference steps between 0.3 and 0.5 m, every 10 s from 0.4 m. */
static double stepped_reference(double t) {
    static const double level[] = {0.4, 0.5, 0.3, 0.5, 0.3, 0.5, 0.3};
    return level[(int)(t / 10.0) % 7];
}

/* The checks and figures of the adaptive experiment at 30 s: the plant's
 * xp, pLe, aL in `y`, the controller's u, Kx_hat, w0_hat, Kp1_hat in `c`. */
static void adaptive_result(const double y[3], const double c[4]) {
    CHECK(fabs(y[0] - stepped_reference(29.0)) < 2e-3); /* settled on the last step (at 20 s) */
    CHECK(c[2] > 15.0 && c[2] < 25.0);
    /* Scales: the stroke, the supply pressure, 1 m/s², the valve's range,
     * and the identified parameters' true values (Kx, w0, Kp1). */
    figure("adaptive.xp", y[0], 1.0);
    figure("adaptive.pLe", y[1], 25e6);
    figure("adaptive.aL", y[2], 1.0);
    figure("adaptive.u", c[0], 1.0);
    figure("adaptive.Kx_hat", c[1], 0.16);
    figure("adaptive.w0_hat", c[2], 20.0);
    figure("adaptive.Kp1_hat", c[3], 7e5);
}

#endif
