/*
 * wave_newton.c - Newton on the rotating wave's 2n + 1 unknowns (rho, omega): the 2n co-rotating
 * residuals of wave.c and the phase condition sum_i (J rho0_i) . rho_i = 0, which fixes the
 * rotation angle (the residuals are invariant under rho -> R(phi) rho, so their Jacobian has the
 * kernel J rho; the phase row, J rho0 against it, is nonzero near rho0). The exact Jacobian,
 * solved by LU (LAPACK dgesv), with a backtracking step: halved up to 10 times until max |g|
 * decreases. A start that does not converge is DS_ERR_NOT_FOUND with its last residual, never a
 * wave.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_find.h"
#include "wave_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { HALVINGS = 10 };
#define OMEGA_MIN 1e-8 /* |omega| below: a stationary state */
#define RHO_MIN 1e-6   /* every |rho_i| below: all agents at the centre, stationary */

ds_wave_options ds_wave_options_default(void) {
    return (ds_wave_options){.tol = 1e-10, .max_iter = 40};
}

const char *ds_wave_start_name(ds_wave_start start) {
    switch (start) {
    case DS_WAVE_START_STATE:
        return "state";
    case DS_WAVE_START_COLLAPSED:
        return "collapsed";
    case DS_WAVE_START_SPLAY:
        return "splay";
    }
    return "unknown";
}

ds_status ds__wave_alloc(ds_wave *w, size_t n) {
    memset(w, 0, sizeof *w);
    w->rho = calloc(2 * n, sizeof *w->rho);
    if (!w->rho)
        return DS_ERR_NOMEM;
    w->n = n;
    return DS_OK;
}

void ds_wave_release(ds_wave *w) {
    if (!w)
        return;
    free(w->rho);
    memset(w, 0, sizeof *w);
}

void ds__wave_stats(ds_wave *w) {
    const size_t n = w->n;
    double cx = 0.0, cy = 0.0, md = 0.0, r = 0.0;
    for (size_t i = 0; i < n; i++) {
        cx += w->rho[2 * i];
        cy += w->rho[2 * i + 1];
        r += hypot(w->rho[2 * i], w->rho[2 * i + 1]);
    }
    cx /= (double)n;
    cy /= (double)n;
    for (size_t i = 0; i < n; i++)
        md += hypot(w->rho[2 * i] - cx, w->rho[2 * i + 1] - cy);
    w->com_radius = hypot(cx, cy);
    w->mean_distance = md / (double)n;
    w->radius = r / (double)n;
}

double ds__wave_norm(const ds_wave_system *sys, const double *rho, double omega, double *g) {
    if (ds_wave_equations(sys, rho, omega, g) != DS_OK)
        return INFINITY;
    double m = 0.0;
    for (size_t k = 0; k < 2 * sys->n; k++) {
        if (!isfinite(g[k]))
            return INFINITY;
        m = fmax(m, fabs(g[k]));
    }
    return m;
}

/* The (2n + 1)^2 Newton matrix (row-major) and the right-hand side -(g, phase). */
static void newton_system(const ds_wave_system *sys, const double *rho0, const ds_wave *w,
                          const double *g, double *A, double *b) {
    const size_t n = sys->n, m = 2 * n + 1;
    ds_wave_jacobian(sys, w->rho, w->omega, A);
    double *last = A + 2 * n * m, phase = 0.0;
    for (size_t i = 0; i < n; i++) {
        last[2 * i] = -rho0[2 * i + 1];
        last[2 * i + 1] = rho0[2 * i];
        phase += last[2 * i] * w->rho[2 * i] + last[2 * i + 1] * w->rho[2 * i + 1];
    }
    last[2 * n] = 0.0;
    for (size_t k = 0; k < 2 * n; k++)
        b[k] = -g[k];
    b[2 * n] = -phase;
}

/* One damped step from w along dx (its residual res): the accepted residual, or -1. */
static double damped_step(const ds_wave_system *sys, ds_wave *w, const double *dx, double res,
                          double *trial, double *g) {
    const size_t n = sys->n;
    double lambda = 1.0;
    for (int h = 0; h <= HALVINGS; h++, lambda *= 0.5) {
        for (size_t k = 0; k < 2 * n; k++)
            trial[k] = w->rho[k] + lambda * dx[k];
        const double om = w->omega + lambda * dx[2 * n];
        const double r = ds__wave_norm(sys, trial, om, g);
        if (r < res) {
            memcpy(w->rho, trial, 2 * n * sizeof *trial);
            w->omega = om;
            return r;
        }
    }
    return -1.0;
}

static ds_status check_args(const ds_wave_system *sys, const ds_wave_options *o, const ds_wave *w,
                            char *msg, size_t len) {
    if (!sys || !w || !w->rho || sys->n < 2 || w->n != sys->n || !sys->weight || !sys->tau)
        return ds__say(msg, len, DS_ERR_INVALID, "no system, or a start of another size");
    if (!(o->tol > 0.0) || !isfinite(o->tol))
        return ds__say(msg, len, DS_ERR_INVALID, "tol: must be finite and > 0, got %g", o->tol);
    if (o->max_iter < 1 || o->max_iter > DS_WAVE_MAX_ITER)
        return ds__say(msg, len, DS_ERR_INVALID, "max-iter: must be in 1 .. %d, got %zu",
                       DS_WAVE_MAX_ITER, o->max_iter);
    return DS_OK;
}

/* Work arrays of one solve: rho0 2n, A m*m, b m, g 2n, trial 2n, ipiv m. */
typedef struct {
    double *rho0, *A, *b, *g, *trial;
    lapack_int *ipiv;
} work;

static ds_status iterate(const ds_wave_system *sys, const ds_wave_options *o, ds_wave *w,
                         const work *k, char *msg, size_t len) {
    const size_t n = sys->n, m = 2 * n + 1;
    double *rho0 = k->rho0, *A = k->A, *b = k->b, *g = k->g;
    memcpy(rho0, w->rho, 2 * n * sizeof *rho0);
    double res = ds__wave_norm(sys, w->rho, w->omega, g);
    w->iterations = 0;
    for (;;) {
        w->history[w->iterations] = res;
        w->residual = res;
        if (!isfinite(res))
            return ds__say(msg, len, DS_ERR_NOT_FOUND, "the residual is not finite");
        if (res <= o->tol)
            break;
        if (o->cancel && o->cancel(o->cancel_ctx))
            return ds__say(msg, len, DS_ERR_INTERRUPTED, "interrupted after %zu Newton iterations",
                           w->iterations);
        if (w->iterations == o->max_iter)
            return ds__say(msg, len, DS_ERR_NOT_FOUND,
                           "no convergence in %zu Newton iterations (residual %.3g)", o->max_iter,
                           res);
        newton_system(sys, rho0, w, g, A, b);
        lapack_int info =
            LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)m, 1, A, (lapack_int)m, k->ipiv, b, 1);
        if (info != 0)
            return ds__say(msg, len, DS_ERR_NOT_FOUND,
                           "singular Newton matrix at iteration %zu (residual %.3g)", w->iterations,
                           res);
        const double r = damped_step(sys, w, b, res, k->trial, g);
        if (r < 0.0)
            return ds__say(msg, len, DS_ERR_NOT_FOUND,
                           "the Newton step does not decrease the residual %.3g (iteration %zu)",
                           res, w->iterations);
        res = r;
        w->iterations++;
        double rmax = 0.0;
        for (size_t i = 0; i < n; i++)
            rmax = fmax(rmax, hypot(w->rho[2 * i], w->rho[2 * i + 1]));
        if (rmax < RHO_MIN) {
            w->history[w->iterations] = w->residual = res;
            return ds__say(msg, len, DS_ERR_NOT_FOUND,
                           "Newton reached every agent at the centre (|rho| < %g): a stationary "
                           "state, not a rotating wave",
                           RHO_MIN);
        }
        if (fabs(w->omega) < OMEGA_MIN) {
            w->history[w->iterations] = w->residual = res;
            return ds__say(msg, len, DS_ERR_NOT_FOUND,
                           "Newton reached omega = %.3g: a stationary state, not a rotating wave",
                           w->omega);
        }
    }
    return DS_OK;
}

/* A converged wave whose signals travel farther than signal_range (> 0): DS_ERR_RANGE, as the
 * simulator would stop on it. */
static ds_status signal_range(const ds_wave_system *sys, const ds_wave *w, char *msg, size_t len) {
    if (!ds__wave_signal_on(sys) || !(sys->signal_range > 0.0))
        return DS_OK;
    const size_t n = sys->n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            if (j == i || !(sys->weight[i * n + j] > 0.0))
                continue;
            ds__wave_link l;
            const double t = ds__wave_signal_solve(sys, w->rho, w->omega, i, j);
            ds__wave_link_at(sys, w->rho, w->omega, i, j, t, &l);
            if (l.dist > sys->signal_range)
                return ds__say(msg, len, DS_ERR_RANGE,
                               "signal range: the wave's signal %zu <- %zu travels %.6g, farther "
                               "than the signal range %.6g (raise --signal-range)",
                               i, j, l.dist, sys->signal_range);
        }
    return DS_OK;
}

ds_status ds_wave_newton(const ds_wave_system *sys, const ds_wave_options *opt, ds_wave *w,
                         char *msg, size_t msg_len) {
    const ds_wave_options o = opt ? *opt : ds_wave_options_default();
    ds_status st = check_args(sys, &o, w, msg, msg_len);
    if (st == DS_OK)
        st = ds__wave_signal_check(sys, w->rho, w->omega, msg, msg_len);
    if (st != DS_OK)
        return st;
    const size_t n = sys->n, m = 2 * n + 1;
    work k = {malloc(2 * n * sizeof(double)), malloc(m * m * sizeof(double)),
              malloc(m * sizeof(double)),     malloc(2 * n * sizeof(double)),
              malloc(2 * n * sizeof(double)), malloc(m * sizeof(lapack_int))};
    if (!k.rho0 || !k.A || !k.b || !k.g || !k.trial || !k.ipiv)
        st = ds__say(msg, msg_len, DS_ERR_NOMEM, "no memory for Newton at n = %zu", n);
    else
        st = iterate(sys, &o, w, &k, msg, msg_len);
    if (st == DS_OK)
        st = signal_range(sys, w, msg, msg_len);
    ds__wave_stats(w);
    free(k.rho0);
    free(k.A);
    free(k.b);
    free(k.g);
    free(k.trial);
    free(k.ipiv);
    return st;
}
