/*
 * continuation.c - the prepared states and the steps of a continuation in sigma (see
 * continuation.h). The numbers are those of the earlier cli/cmd_continue.c, operation for
 * operation (tests/golden/continue.csv).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "continuation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double rot_g(double A, double tau, double x) {
    return x * x - A * (1.0 - cos(x * tau));
}

ds_status ds__rotating_state(double A, double tau, double alpha, double beta, double *w,
                             double *rho) {
    double prev = 0.02, gp = rot_g(A, tau, prev);
    for (double x = 0.03; x < 2.0 * sqrt(2.0 * A) + 1.0; x += 0.01) {
        double g = rot_g(A, tau, x);
        if ((g < 0) != (gp < 0)) {
            double lo = prev, hi = x, glo = gp;
            for (int it = 0; it < 100; it++) {
                double mid = 0.5 * (lo + hi), gm = rot_g(A, tau, mid);
                if ((gm < 0) == (glo < 0)) {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
            }
            double r2 = (alpha - A * sin(lo * tau) / lo) / (beta * (lo * lo));
            if (r2 > 0.0) {
                *w = lo;
                *rho = sqrt(r2);
                return DS_OK;
            }
        }
        prev = x;
        gp = g;
    }
    return DS_ERR_NOT_FOUND;
}

ds_status ds__ring_state(size_t n, double a, double tau, double alpha, double beta, double *w,
                         double *rho) {
    double x = sqrt(a);
    for (int it = 0; it < 500; it++)
        x = sqrt(a / (double)n * ((double)n - 1.0 + cos(x * tau)));
    double r2 = (alpha + a / (double)n * sin(x * tau) / x) / (beta * (x * x));
    if (!(r2 > 0.0) || !isfinite(x))
        return DS_ERR_NOT_FOUND;
    *w = x;
    *rho = sqrt(r2);
    return DS_OK;
}

/* The perturbation noise: splitmix64 mapped to [-0.5, 0.5). */
static double noise(uint64_t *s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53 - 0.5;
}

void ds_continuation_prep_free(ds_continuation_prep *p) {
    if (!p)
        return;
    free(p->phase);
    free(p->offset);
    free(p->sense);
    free(p->init);
    memset(p, 0, sizeof *p);
}

ds_status ds_continuation_prepare(ds_continuation_branch branch, const ds_params *p, double tau,
                                  uint64_t seed, ds_continuation_prep *c) {
    memset(c, 0, sizeof *c);
    const size_t n = p->n;
    const double a = p->a;
    if (n < 2 || n > UINT32_MAX)
        return DS_ERR_INVALID;
    const int ring = branch == DS_CONTINUATION_RING;
    const double A = a * (double)(n - 1) / (double)n;
    ds_status st = ring ? ds__ring_state(n, a, tau, p->alpha, p->beta, &c->w, &c->rho)
                        : ds__rotating_state(A, tau, p->alpha, p->beta, &c->w, &c->rho);
    if (st != DS_OK)
        return st;
    c->n = n;
    c->phase = malloc(n * sizeof *c->phase);
    c->offset = malloc(2 * n * sizeof *c->offset);
    c->sense = malloc(n * sizeof *c->sense);
    c->init = malloc(4 * n * sizeof *c->init);
    if (!c->phase || !c->offset || !c->sense || !c->init) {
        ds_continuation_prep_free(c);
        return DS_ERR_NOMEM;
    }
    uint64_t s = seed * 0x2545f4914f6cdd1dull + (ring ? 77 : 13);
    size_t half = n / 2;
    for (size_t i = 0; i < n; i++) {
        if (ring) {
            int second = i >= half;
            size_t m = second ? n - half : half, k = second ? i - half : i;
            c->sense[i] = second ? -1 : 1;
            c->phase[i] = 6.283185307179586 * ((double)k + (second ? 0.5 : 0.0)) / (double)m +
                          0.01 * noise(&s);
            c->offset[2 * i] = c->offset[2 * i + 1] = 0.0;
        } else {
            c->sense[i] = 1;
            c->phase[i] = 0.0;
            c->offset[2 * i] = 0.01 * noise(&s);
            c->offset[2 * i + 1] = 0.01 * noise(&s);
        }
        double ph = c->phase[i];
        c->init[4 * i] = c->rho * cos(ph) + c->offset[2 * i];
        c->init[4 * i + 1] = c->rho * sin(ph) + c->offset[2 * i + 1];
        c->init[4 * i + 2] =
            -c->sense[i] * c->rho * c->w * sin(ph) + (ring ? 0.0 : 0.01 * noise(&s));
        c->init[4 * i + 3] =
            c->sense[i] * c->rho * c->w * cos(ph) + (ring ? 0.0 : 0.01 * noise(&s));
    }
    return DS_OK;
}

void ds_continuation_history(void *vctx, size_t i, double t, double out[2]) {
    const ds_continuation_prep *c = vctx;
    double ph = c->phase[i] + c->sense[i] * c->w * t;
    out[0] = c->rho * cos(ph) + c->offset[2 * i];
    out[1] = c->rho * sin(ph) + c->offset[2 * i + 1];
}

ds_status ds_continuation_step(const ds_params *base, const ds_continuation_prep *prep,
                               ds_history **h, double t_step, ds_step_fn on_step, void *ctx,
                               ds_summary *sm, ds_stop_reason *why) {
    ds_params p = *base;
    p.history = DS_HISTORY_CALLBACK;
    if (*h) {
        p.initial = ds_history_state(*h);
        p.history_fn = ds_history_eval;
        p.history_ctx = *h;
    } else {
        p.initial = prep->init;
        p.history_fn = ds_continuation_history;
        p.history_ctx = (void *)prep;
    }
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st == DS_OK)
        st = ds_swarm_integrate(s, t_step, on_step, ctx, why);
    memset(sm, 0, sizeof *sm);
    if (st == DS_OK) /* a run stopped early still reports what its window accumulated */
        (void)ds_swarm_summary(s, NULL, sm);
    ds_history_free(*h);
    *h = NULL;
    if (st == DS_OK)
        st = ds_history_create(s, h);
    ds_swarm_free(s);
    return st;
}
