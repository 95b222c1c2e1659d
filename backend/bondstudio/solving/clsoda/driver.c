/* LSODA stepped from compiled code: scipy's own LSODA (lsoda.c, scipy 1.17.1's C translation of
 * ODEPACK, unchanged) called one step at a time (itask 5, never past t_bound) by a loop in C that
 * tests each step and notes its output times, as bondstudio.solving.lsoda.DirectLSODA's
 * steps_noting does through scipy's Python binding, but with no Python between the steps nor
 * between the routine and the model's laws.
 *
 * The right-hand side and the flip test are the model's native code (numba cfuncs printed by
 * bondstudio.pipeline.native), called through pointers with the parameter and mode arrays. The
 * loop keeps the routine's state in the same arrays as scipy's binding (rwork, iwork and the
 * packed common block), so a run can go on either way from any step: the two take the very same
 * steps.
 *
 * A law that fails (a division by zero, a domain error) cannot raise through C: its cfunc says
 * so, the loop leaves the routine at once (longjmp: lsoda.c holds no resource) and records the
 * time and state of the failed call, and the Python side evaluates the law there once more to
 * raise the very exception the Python code would. */

#include <math.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include "lsoda.h"

/* --- LAPACK, through scipy.linalg.cython_lapack's pointers (set once, by bs_set_lapack) ------- */

typedef void (*getrf_t)(int*, int*, double*, int*, int*, int*);
typedef void (*getrs_t)(char*, int*, int*, double*, int*, int*, double*, int*, int*);
typedef void (*gbtrf_t)(int*, int*, int*, int*, double*, int*, int*, int*);
typedef void (*gbtrs_t)(char*, int*, int*, int*, int*, double*, int*, int*, double*, int*, int*);

static getrf_t lapack_getrf;
static getrs_t lapack_getrs;
static gbtrf_t lapack_gbtrf;
static gbtrs_t lapack_gbtrs;

int32_t bs_set_lapack(void* getrf, void* getrs, void* gbtrf, void* gbtrs) {
    if (!getrf || !getrs || !gbtrf || !gbtrs) return 1;
    lapack_getrf = (getrf_t)getrf;
    lapack_getrs = (getrs_t)getrs;
    lapack_gbtrf = (gbtrf_t)gbtrf;
    lapack_gbtrs = (gbtrs_t)gbtrs;
    return 0;
}

void dgetrf_(int* m, int* n, double* a, int* lda, int* ipiv, int* info) { lapack_getrf(m, n, a, lda, ipiv, info); }

void dgetrs_(char* trans, int* n, int* nrhs, double* a, int* lda, int* ipiv, double* b, int* ldb, int* info) {
    lapack_getrs(trans, n, nrhs, a, lda, ipiv, b, ldb, info);
}

void dgbtrf_(int* m, int* n, int* kl, int* ku, double* ab, int* ldab, int* ipiv, int* info) {
    lapack_gbtrf(m, n, kl, ku, ab, ldab, ipiv, info);
}

void dgbtrs_(char* trans, int* n, int* kl, int* ku, int* nrhs, double* ab, int* ldab, int* ipiv, double* b,
             int* ldb, int* info) {
    lapack_gbtrs(trans, n, kl, ku, nrhs, ab, ldab, ipiv, b, ldb, info);
}

/* --- the model's code and the routine's callbacks -------------------------------------------- */

/* rates(t, x, dx/dt, p, m, calls, failed): the rates at (t, x); *failed set to 1 when a law failed */
typedef void (*bs_rates_t)(double, double*, double*, double*, double*, int64_t*, int32_t*);
/* flipped(t, x, p, m): 1 when a held relation's truth is not its mode, 0 when none is, -1: failed */
typedef int32_t (*bs_flipped_t)(double, double*, double*, double*);
/* jacobian(t, x, pd, nrowpd): the full Jacobian into pd (column-major, rows nrowpd); 0, or failed */
typedef int32_t (*bs_jacobian_t)(double, double*, double*, int32_t);

/* What bs_lsoda_steps returns. */
enum {
    BS_BUDGET = 0,   /* max_steps taken or max_seconds spent (the last step neither tested nor noted) */
    BS_FINISHED = 1, /* the last step reached t_bound (neither tested nor noted) */
    BS_FLIPPED = 2,  /* a held relation flipped at the last step's end (not noted) */
    BS_FULL = 3,     /* the last step quiet, not noted: the store has no row left */
    BS_FAILED = -1,  /* the routine failed (istate < 0); t is as before the step */
    BS_RATES_FAILED = -2,
    BS_FLIP_FAILED = -3,
    BS_JACOBIAN_FAILED = -4, /* a call failed: failed_at holds its t, then its x */
};

typedef struct {
    bs_rates_t rates;
    bs_jacobian_t jacobian;
    double* p;
    double* m;
    int64_t* calls;
    double* failed_at;
    int n;
    int32_t code;
    jmp_buf escape;
} context_t;

static _Thread_local context_t* current; /* (the routine's callbacks take no argument of ours) */

static void failed(context_t* c, int32_t code, double t, const double* y) {
    c->failed_at[0] = t;
    memcpy(c->failed_at + 1, y, (size_t)c->n * sizeof(double));
    c->code = code;
    longjmp(c->escape, 1);
}

static void routine_rates(int* neq, double* t, double* y, double* ydot) {
    context_t* c = current;
    int32_t bad = 0;
    (void)neq;
    c->rates(*t, y, ydot, c->p, c->m, c->calls, &bad);
    if (bad) failed(c, BS_RATES_FAILED, *t, y);
}

static void routine_jacobian(int* neq, double* t, double* y, int* ml, int* mu, double* pd, int* nrowpd) {
    context_t* c = current;
    (void)neq, (void)ml, (void)mu;
    if (c->jacobian(*t, y, pd, *nrowpd)) failed(c, BS_JACOBIAN_FAILED, *t, y);
}

/* A quiet step's output bookkeeping, as native.py's _note: book holds [output times reached, rows
 * of store used, time reached]; a step that passed output times keeps its Nordsieck history
 * (rwork's head) in the next row of store, after its time, the span of output times it passed
 * and the orders used and to be used (iwork[13], iwork[14]). 0: noted; 1: the store is full. */
static int note(double t, const double* rwork, const int32_t* iwork, const double* times, int32_t ntimes,
                double* store, int32_t rows, int32_t cols, double* book) {
    book[2] = t;
    int reached = (int)book[0];
    if (reached >= ntimes || times[reached] > t) return 0;
    int row = (int)book[1];
    if (row >= rows) return 1;
    int stop = reached + 1; /* (bisect_right: the times before reached are passed already) */
    while (stop < ntimes && times[stop] <= t) stop++;
    double* kept = store + (size_t)row * (size_t)cols;
    kept[0] = t;
    kept[1] = reached;
    kept[2] = stop;
    kept[3] = iwork[13];
    kept[4] = iwork[14];
    memcpy(kept + 5, rwork, (size_t)(cols - 5) * sizeof(double));
    book[0] = stop;
    book[1] = row + 1;
    return 0;
}

/* A step's test and notes, as native.py's quiet: 1 quiet (its output times noted), 0 a held
 * relation flipped (not noted), 2 the store is full (not noted), -1 the flip test failed. */
int32_t bs_quiet(bs_flipped_t flipped, double t, double* y, double* p, double* m, const double* rwork,
                 const int32_t* iwork, const double* times, int32_t ntimes, double* store, int32_t rows, int32_t cols,
                 double* book) {
    if (flipped) {
        int32_t kind = flipped(t, y, p, m);
        if (kind) return kind < 0 ? -1 : 0;
    }
    return note(t, rwork, iwork, times, ntimes, store, rows, cols, book) ? 2 : 1;
}

static double seconds(void) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}

/* Steps from t towards t_bound, each tested (flipped, when given) and noted, until one is to be
 * looked at, the run ends or fails, or the budget of this call (max_steps, max_seconds) is spent;
 * returns one of BS_*. t_old and t are the last step's start and end, steps the steps taken. */
int32_t bs_lsoda_steps(bs_rates_t rates, double* p, double* m, int64_t* calls, bs_flipped_t flipped,
                       bs_jacobian_t jacobian, int32_t n, double* y, double* t, double* t_old, double t_bound,
                       double rtol, double* atol, int32_t itol, int32_t* istate, double* rwork, int32_t lrw,
                       int32_t* iwork, int32_t liw, int32_t jt, double* state_doubles, int32_t* state_ints,
                       const double* times, int32_t ntimes, double* store, int32_t rows, int32_t cols,
                       double* book, int32_t max_steps, double max_seconds, double* failed_at, int32_t* steps) {
    context_t c;
    context_t* outer = current;
    lsoda_common_struct_t S;
    volatile int32_t taken = 0;
    int32_t code = BS_BUDGET;
    double start = seconds();

    c.rates = rates;
    c.jacobian = jacobian;
    c.p = p;
    c.m = m;
    c.calls = calls;
    c.failed_at = failed_at;
    c.n = n;
    c.code = 0;
    unpack_lsoda_state(state_doubles, state_ints, &S);
    current = &c;
    if (setjmp(c.escape)) {
        code = c.code; /* (a law, the flip test or the Jacobian failed inside the routine) */
    } else {
        for (;;) {
            double t_now = *t, tout = t_bound;
            int itask = 5, iopt = 1;
            lsoda(routine_rates, n, y, &t_now, &tout, itol, &rtol, atol, &itask, istate, &iopt, rwork, lrw, iwork,
                  liw, jacobian ? routine_jacobian : NULL, jt, &S);
            taken++;
            if (*istate < 0) {
                code = BS_FAILED;
                break;
            }
            *istate = 2;
            *t_old = *t;
            *t = t_now;
            if (t_now >= t_bound) {
                code = BS_FINISHED;
                break;
            }
            if (taken >= max_steps || ((taken & 15) == 0 && seconds() - start > max_seconds)) {
                code = BS_BUDGET; /* (tested and noted by the caller, after its deadline check) */
                break;
            }
            if (flipped) {
                int32_t kind = flipped(t_now, y, p, m);
                if (kind < 0) {
                    failed_at[0] = t_now;
                    memcpy(failed_at + 1, y, (size_t)n * sizeof(double));
                    code = BS_FLIP_FAILED;
                    break;
                }
                if (kind) {
                    code = BS_FLIPPED;
                    break;
                }
            }
            if (note(t_now, rwork, iwork, times, ntimes, store, rows, cols, book)) {
                code = BS_FULL;
                break;
            }
        }
    }
    current = outer;
    pack_lsoda_state(&S, state_doubles, state_ints);
    *steps = taken;
    return code;
}

/* The output times of a run's noted steps, each evaluated from its step's Nordsieck history, as
 * bondstudio.solving.lsoda.Outputs.write does with numpy: x(s) = sum over j <= order of
 * yh[j] ((s - t) / h)^j, the last column rescaled to the step size of the others where the
 * order is to drop. y holds n rows of m columns (C order); each row of store fills the columns of
 * its span of output times. */
void bs_write_outputs(const double* store, int32_t rows, int32_t cols, int32_t n, const double* t_eval, double* y,
                      int32_t m) {
    for (int k = 0; k < rows; k++) {
        const double* kept = store + (size_t)k * (size_t)cols;
        const double* reals = kept + 5; /* (rwork's head: h used last at 10, h next at 11, the history at 20) */
        const double* yh = reals + 20;  /* (yh[j n + i]: the j-th scaled derivative of state i) */
        int start = (int)kept[1], stop = (int)kept[2], order = (int)kept[3], order_next = (int)kept[4];
        double t = kept[0], h = reals[11];
        double last = order_next < order ? pow(h / reals[10], (double)order) : 1.0;
        double powers[13]; /* (u^j, j <= order <= 12: LSODA's Adams orders at most) */
        if (order < 0 || order > 12) continue;
        for (int c = start; c < stop && c < m; c++) {
            double u = (t_eval[c] - t) / h;
            for (int j = 0; j <= order; j++) powers[j] = pow(u, (double)j);
            for (int i = 0; i < n; i++) {
                double sum = 0.0;
                for (int j = 0; j <= order; j++) {
                    double coefficient = yh[(size_t)j * (size_t)n + (size_t)i];
                    sum += (j == order ? coefficient * last : coefficient) * powers[j];
                }
                y[(size_t)i * (size_t)m + (size_t)c] = sum;
            }
        }
    }
}
