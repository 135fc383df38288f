/* The rows of a fixed-step Jacobi co-simulation loop (crane.cosim.jacobi): per
 * communication point k, every get (outputs into columns of row k), every
 * set (inputs from columns of row k), then, except at the last point, every
 * FMU's doStep from t0 + k h by h. Rows lie `stride` doubles apart (0: one
 * row reused). FMI 2.0 and 3.0 instances; a Boolean get stores 0 or 1. */
#include <stdbool.h>
#include <stddef.h>

typedef unsigned int vr_t;

struct fmu {
    void *instance;
    int fmi3;
    void *get_real, *set_real, *get_boolean, *do_step;
};

struct call {
    int fmu;
    int boolean; /* gets only */
    const vr_t *vr;
    size_t n;
    size_t column;
};

typedef int (*get2)(void *, const vr_t *, size_t, void *);
typedef int (*get3)(void *, const vr_t *, size_t, void *, size_t);
typedef int (*step2)(void *, double, double, int);
typedef int (*step3)(void *, double, double, bool, bool *, bool *, bool *, double *);

enum { MAX_BOOLEANS = 64 };

static int get(const struct fmu *f, const struct call *c, double *row) {
    int status;
    void *fn = c->boolean ? f->get_boolean : f->get_real;
    if (!c->boolean) {
        double *out = row + c->column;
        return f->fmi3 ? ((get3)fn)(f->instance, c->vr, c->n, out, c->n)
                       : ((get2)fn)(f->instance, c->vr, c->n, out);
    }
    if (c->n > MAX_BOOLEANS) return 3;
    if (f->fmi3) {
        bool b[MAX_BOOLEANS];
        status = ((get3)fn)(f->instance, c->vr, c->n, b, c->n);
        for (size_t i = 0; i < c->n; i++) row[c->column + i] = b[i];
    } else {
        int b[MAX_BOOLEANS];
        status = ((get2)fn)(f->instance, c->vr, c->n, b);
        for (size_t i = 0; i < c->n; i++) row[c->column + i] = b[i] != 0;
    }
    return status;
}

static int step(const struct fmu *f, double t, double h) {
    if (!f->fmi3) return ((step2)f->do_step)(f->instance, t, h, 1);
    bool event = false, terminate = false, early = false;
    double last;
    int status = ((step3)f->do_step)(f->instance, t, h, true, &event, &terminate, &early, &last);
    return (event || terminate || early) ? 3 : status;
}

/* Rows k0 .. k1 - 1; returns the first row whose calls gave a status > 1
 * (warning: 1 is fine), or k1; the OR of that row's statuses in *status. */
long jacobi_rows(const struct fmu *fmus, int n_fmus, const struct call *gets, int n_gets,
                 const struct call *sets, int n_sets, double *rec, size_t stride,
                 long k0, long k1, long n_steps, double t0, double h, int *status) {
    for (long k = k0; k < k1; k++) {
        double *row = rec + (size_t)k * stride;
        int s = 0;
        for (int i = 0; i < n_gets; i++) s |= get(&fmus[gets[i].fmu], &gets[i], row);
        for (int i = 0; i < n_sets; i++) {
            const struct fmu *f = &fmus[sets[i].fmu];
            double *in = row + sets[i].column;
            s |= f->fmi3 ? ((get3)f->set_real)(f->instance, sets[i].vr, sets[i].n, in, sets[i].n)
                         : ((get2)f->set_real)(f->instance, sets[i].vr, sets[i].n, in);
        }
        if (k < n_steps)
            for (int i = 0; i < n_fmus; i++) s |= step(&fmus[i], t0 + (double)k * h, h);
        if (s > 1) {
            *status = s;
            return k;
        }
    }
    *status = 0;
    return k1;
}
