/*
 * wave_start.c - the starts of Newton on the rotating wave (docs/analysis.md, "Rotating waves"):
 * a run's state, the mean field's collapsed rotating solution and the splay ring. The mean
 * quantities of a realisation: S the mean row sum of W, w the mean off-diagonal W (a/N for the
 * paper) and T the W-weighted mean delay; for the all-to-all graph at sigma = 0 the collapsed
 * and splay starts are the exact states of docs/model.md (S = A = a (N - 1) / N).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_find.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DS_PI 3.14159265358979323846
enum { SCAN = 2000, BISECT = 200 };

typedef struct {
    double S, w, T;
} means;

static means mean_coupling(const ds_wave_system *sys) {
    const size_t n = sys->n;
    double sw = 0.0, swt = 0.0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            if (i != j) {
                sw += sys->weight[i * n + j];
                swt += sys->weight[i * n + j] * sys->tau[i * n + j];
            }
    return (means){sw / (double)n, sw / ((double)n * (double)(n - 1)), sw > 0.0 ? swt / sw : 0.0};
}

/* Bisection of f's sign change in [lo, hi] (f(lo) < 0 <= f(hi)). */
static double bisect(double (*f)(const means *, double), const means *m, double lo, double hi) {
    for (int k = 0; k < BISECT && hi - lo > 1e-15 * hi; k++) {
        const double mid = 0.5 * (lo + hi);
        if (f(m, mid) < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static double f_collapsed(const means *m, double w) {
    return w * w - m->S * (1.0 - cos(w * m->T));
}

static double f_splay(const means *m, double w) {
    return w * w - m->S - m->w * cos(w * m->T);
}

/* The collapsed state's omega > 0 (the smallest root) and radius: DS_ERR_NOT_FOUND if none. */
static ds_status collapsed(const ds_wave_system *sys, const means *m, double *om, double *r,
                           char *msg, size_t len) {
    if (!(m->S * m->T * m->T > 2.0))
        return ds__say(msg, len, DS_ERR_NOT_FOUND,
                       "no collapsed rotating state: S T^2 = %.3g <= 2 (S the mean coupling, T "
                       "the mean delay)",
                       m->S * m->T * m->T);
    const double hi = sqrt(2.0 * m->S);
    double prev = hi / SCAN, w = prev;
    for (int k = 2; k <= SCAN; k++) {
        w = hi * k / SCAN;
        if (f_collapsed(m, prev) < 0.0 && f_collapsed(m, w) >= 0.0)
            break;
        prev = w;
    }
    w = bisect(f_collapsed, m, prev, w);
    const double r2 = (sys->alpha - m->S * sin(w * m->T) / w) / (sys->beta * w * w);
    if (!(r2 > 0.0))
        return ds__say(msg, len, DS_ERR_NOT_FOUND,
                       "no collapsed rotating state: its radius^2 = %.3g is not positive", r2);
    *om = w;
    *r = sqrt(r2);
    return DS_OK;
}

static ds_status splay(const ds_wave_system *sys, const means *m, double *om, double *r, char *msg,
                       size_t len) {
    const double w = bisect(f_splay, m, sqrt(fmax(m->S - m->w, 0.0)), sqrt(m->S + m->w));
    const double r2 = (sys->alpha + m->w * sin(w * m->T) / w) / (sys->beta * w * w);
    if (!(w > 0.0) || !(r2 > 0.0))
        return ds__say(msg, len, DS_ERR_NOT_FOUND, "no splay ring: omega = %.3g, radius^2 = %.3g",
                       w, r2);
    *om = w;
    *r = sqrt(r2);
    return DS_OK;
}

/* The candidate omega: c = <r_i + J v_i / omega>, rho_i = r_i - c; kept in w when its residual
 * is below *best. */
static void candidate(const ds_wave_system *sys, const double *state, double om, double *rho,
                      double *g, double *best, ds_wave *w) {
    const size_t n = sys->n;
    double c[2] = {0.0, 0.0};
    for (size_t i = 0; i < n; i++) { /* J v / omega = (-vy, vx) / omega */
        c[0] += (state[4 * i] - state[4 * i + 3] / om) / (double)n;
        c[1] += (state[4 * i + 1] + state[4 * i + 2] / om) / (double)n;
    }
    for (size_t i = 0; i < n; i++) {
        rho[2 * i] = state[4 * i] - c[0];
        rho[2 * i + 1] = state[4 * i + 1] - c[1];
    }
    const double res = ds__wave_norm(sys, rho, om, g);
    if (res < *best) {
        *best = res;
        memcpy(w->rho, rho, 2 * n * sizeof *rho);
        w->omega = om;
        w->center[0] = c[0];
        w->center[1] = c[1];
    }
}

/* omega from the least-squares fit of r_i = c - k J v_i (k = 1 / omega; 0 when the velocities
 * are alike to rounding), or 0. */
static double fit_omega(size_t n, const double *state, double *uu_out) {
    double rb[2] = {0, 0}, ub[2] = {0, 0}, uu = 0.0, num = 0.0, den = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double u[2] = {-state[4 * i + 3], state[4 * i + 2]}; /* J v_i */
        rb[0] += state[4 * i] / (double)n;
        rb[1] += state[4 * i + 1] / (double)n;
        ub[0] += u[0] / (double)n;
        ub[1] += u[1] / (double)n;
        uu += u[0] * u[0] + u[1] * u[1];
    }
    for (size_t i = 0; i < n; i++) {
        const double u[2] = {-state[4 * i + 3] - ub[0], state[4 * i + 2] - ub[1]};
        num += (state[4 * i] - rb[0]) * u[0] + (state[4 * i + 1] - rb[1]) * u[1];
        den += u[0] * u[0] + u[1] * u[1];
    }
    *uu_out = uu;
    return den <= 1e-20 * uu || num == 0.0 ? 0.0 : -den / num;
}

/* A run's state: the candidates +-omega of the fit and +-omega of the collapsed start (a
 * snapshot of agents that move nearly alike cannot tell a wave from its mirror image, nor its
 * frequency, by itself), each with c and rho from the positions; the smallest residual wins. */
static ds_status from_state(const ds_wave_system *sys, const double *state, ds_wave *w, char *msg,
                            size_t len) {
    const size_t n = sys->n;
    for (size_t k = 0; k < 4 * n; k++)
        if (!isfinite(state[k]))
            return ds__say(msg, len, DS_ERR_INVALID, "the state of agent %zu is not finite", k / 4);
    double uu = 0.0, om_mf = 0.0, r = 0.0, best = INFINITY;
    const double om_fit = fit_omega(n, state, &uu);
    if (!(uu > 0.0))
        return ds__say(msg, len, DS_ERR_INVALID, "the state is at rest: no frequency to fit");
    const means m = mean_coupling(sys);
    if (collapsed(sys, &m, &om_mf, &r, NULL, 0) != DS_OK)
        om_mf = 0.0;
    double *rho = malloc(2 * n * sizeof *rho), *g = malloc(2 * n * sizeof *g);
    if (!rho || !g) {
        free(rho);
        free(g);
        return ds__say(msg, len, DS_ERR_NOMEM, "no memory for a wave of %zu agents", n);
    }
    const double oms[4] = {om_fit, -om_fit, om_mf, -om_mf};
    for (int k = 0; k < 4; k++)
        if (oms[k] != 0.0 && isfinite(oms[k]))
            candidate(sys, state, oms[k], rho, g, &best, w);
    free(rho);
    free(g);
    if (!isfinite(best))
        return ds__say(msg, len, DS_ERR_NOT_FOUND,
                       "no frequency fits the state (no fit and no collapsed state)");
    return DS_OK;
}

ds_status ds_wave_start_make(const ds_wave_system *sys, ds_wave_start start, const double *state,
                             ds_wave *out, char *msg, size_t msg_len) {
    if (!out)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no output");
    memset(out, 0, sizeof *out);
    if (!sys || sys->n < 2 || !sys->weight || !sys->tau)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no system");
    if (start == DS_WAVE_START_STATE && !state)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "a start from a state needs the state");
    if (start != DS_WAVE_START_STATE && start != DS_WAVE_START_COLLAPSED &&
        start != DS_WAVE_START_SPLAY)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "unknown start %d", (int)start);
    const size_t n = sys->n;
    if (ds__wave_alloc(out, n) != DS_OK)
        return ds__say(msg, msg_len, DS_ERR_NOMEM, "no memory for a wave of %zu agents", n);
    ds_status st;
    double om = 0.0, r = 0.0;
    const means m = mean_coupling(sys);
    if (start == DS_WAVE_START_STATE) {
        st = from_state(sys, state, out, msg, msg_len);
    } else if (start == DS_WAVE_START_COLLAPSED) {
        if ((st = collapsed(sys, &m, &om, &r, msg, msg_len)) == DS_OK)
            for (size_t i = 0; i < n; i++)
                out->rho[2 * i] = r;
    } else if ((st = splay(sys, &m, &om, &r, msg, msg_len)) == DS_OK) {
        for (size_t i = 0; i < n; i++) {
            out->rho[2 * i] = r * cos(2.0 * DS_PI * (double)i / (double)n);
            out->rho[2 * i + 1] = r * sin(2.0 * DS_PI * (double)i / (double)n);
        }
    }
    if (start != DS_WAVE_START_STATE)
        out->omega = om;
    if (st != DS_OK) {
        ds_wave_release(out);
        return st;
    }
    double *g = malloc(2 * n * sizeof *g);
    if (!g) {
        ds_wave_release(out);
        return ds__say(msg, msg_len, DS_ERR_NOMEM, "no memory for a wave of %zu agents", n);
    }
    out->residual = out->history[0] = ds__wave_norm(sys, out->rho, out->omega, g);
    free(g);
    ds__wave_stats(out);
    return DS_OK;
}

/* A start, then Newton from it (the start is in this file so that wave_newton.c, which the
 * starts use, never calls back here). */
ds_status ds_wave_find(const ds_wave_system *sys, ds_wave_start start, const double *state,
                       const ds_wave_options *opt, ds_wave *out, char *msg, size_t msg_len) {
    ds_status st = ds_wave_start_make(sys, start, state, out, msg, msg_len);
    if (st != DS_OK)
        return st;
    return ds_wave_newton(sys, opt, out, msg, msg_len);
}
