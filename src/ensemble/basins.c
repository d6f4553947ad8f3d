/*
 * basins.c - basins of attraction over initial conditions (docs/sweeps.md, "Basins"): where a
 * probability curve crosses 1/2 (ds_crossing_fit), and per initial condition of a sweep with
 * --ics its own crossing sigma_1/2 of P(ring | sigma) over the realisations (ds_sweep_ic_fits).
 *
 * The fit. With k_q successes of n_q trials at x_q, the logistic model p(x) = 1 / (1 + exp(-(b0 +
 * b1 x))) is fitted by maximum likelihood (Newton's method on the log-likelihood, whose Hessian
 * -X^T W X is negative definite, so each step is well defined while W = n p (1 - p) > 0); the
 * crossing is x_half = -b0 / b1 with the standard error from the inverse Fisher information by
 * the delta method, var = g^T (X^T W X)^-1 g, g = (-1 / b1, b0 / b1^2). When the data are
 * separated (every trial below some x fails and every one above succeeds), the likelihood has no
 * finite maximum and |b1| grows without bound: that, a fit that does not converge in 100 steps,
 * a falling curve (b1 <= 0) or a crossing outside the data's range falls back to the empirical
 * curve's first upward crossing of 1/2, linearly interpolated, with the standard error of a
 * crossing uniform in its bracketing interval, width / sqrt(12). A curve that never crosses
 * upwards within the range: NaN, DS_CROSSING_NONE.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double x, k, n;
} cpoint;

static int cmp_x(const void *a, const void *b) {
    double d = ((const cpoint *)a)->x - ((const cpoint *)b)->x;
    return (d > 0) - (d < 0);
}

/* The empirical curve's first upward crossing of 1/2 (NaN if none) and its bracket's width. */
static double interpolated(const cpoint *c, size_t m, double *width) {
    for (size_t q = 1; q < m; q++) {
        double p0 = c[q - 1].k / c[q - 1].n, p1 = c[q].k / c[q].n;
        if (p0 < 0.5 && p1 >= 0.5) {
            *width = c[q].x - c[q - 1].x;
            return c[q - 1].x + (0.5 - p0) / (p1 - p0) * *width;
        }
    }
    return NAN;
}

/* Newton's method for the logistic maximum likelihood; 0 and (b0, b1), the inverse information
 * in cov (c00, c01, c11), or -1 when it does not converge (separated data included). */
static int logistic(const cpoint *c, size_t m, double b[2], double cov[3]) {
    double xr = c[m - 1].x - c[0].x;
    for (int it = 0; it < 100; it++) {
        double g0 = 0, g1 = 0, h00 = 0, h01 = 0, h11 = 0;
        for (size_t q = 0; q < m; q++) {
            double p = 1.0 / (1.0 + exp(-(b[0] + b[1] * c[q].x))), w = c[q].n * p * (1.0 - p);
            g0 += c[q].k - c[q].n * p;
            g1 += (c[q].k - c[q].n * p) * c[q].x;
            h00 += w;
            h01 += w * c[q].x;
            h11 += w * c[q].x * c[q].x;
        }
        double det = h00 * h11 - h01 * h01;
        if (!(det > 0.0))
            return -1;
        cov[0] = h11 / det;
        cov[1] = -h01 / det;
        cov[2] = h00 / det;
        double d0 = cov[0] * g0 + cov[1] * g1, d1 = cov[1] * g0 + cov[2] * g1;
        b[0] += d0;
        b[1] += d1;
        if (!(fabs(b[1]) * xr < 1e4)) /* steeper than any grid resolves: separated */
            return -1;
        if (fabs(d0) + fabs(d1) * xr < 1e-10 * (1.0 + fabs(b[0]) + fabs(b[1]) * xr))
            return 0;
    }
    return -1;
}

ds_status ds_crossing_fit(const double *x, const uint64_t *k, const uint64_t *n, size_t m,
                          double *x_half, double *se, ds_crossing_method *method) {
    if (!x || !k || !n || !x_half || !se || !method)
        return DS_ERR_INVALID;
    *x_half = *se = NAN;
    *method = DS_CROSSING_NONE;
    cpoint *c = malloc((m ? m : 1) * sizeof *c);
    if (!c)
        return DS_ERR_NOMEM;
    size_t mm = 0;
    for (size_t q = 0; q < m; q++) {
        if (!isfinite(x[q]) || k[q] > n[q]) {
            free(c);
            return DS_ERR_INVALID;
        }
        if (n[q]) /* a point without trials says nothing */
            c[mm++] = (cpoint){x[q], (double)k[q], (double)n[q]};
    }
    qsort(c, mm, sizeof *c, cmp_x);
    double width = 0.0, xi = mm >= 2 ? interpolated(c, mm, &width) : NAN;
    double b[2], cov[3];
    if (!isnan(xi)) {
        b[1] = 4.0 / (c[mm - 1].x - c[0].x); /* a crossing over a quarter of the range */
        b[0] = -b[1] * xi;
        if (logistic(c, mm, b, cov) == 0 && b[1] > 0.0 && -b[0] / b[1] >= c[0].x &&
            -b[0] / b[1] <= c[mm - 1].x) {
            const double g0 = -1.0 / b[1], g1 = b[0] / (b[1] * b[1]);
            *x_half = -b[0] / b[1];
            *se = sqrt(g0 * g0 * cov[0] + 2.0 * g0 * g1 * cov[1] + g1 * g1 * cov[2]);
            *method = DS_CROSSING_LOGISTIC;
        } else {
            *x_half = xi;
            *se = width / sqrt(12.0);
            *method = DS_CROSSING_INTERPOLATED;
        }
    }
    free(c);
    return DS_OK;
}

/* ---------------------------------------------------------------- per initial condition */

ds_status ds_sweep_ic_fits(const ds_sweep *sw, ds_ic_fit **out, size_t *n) {
    if (!sw || !out || !n)
        return DS_ERR_INVALID;
    const ds_sweep_spec *o = &sw->spec;
    const uint64_t ls = ds__sweep_axis_len(sw, 3), groups = sw->points / ls, R = o->realizations;
    const uint64_t rpp = ds__sweep_runs_per_point(sw);
    const uint64_t nfits = groups * o->ics;
    *out = calloc(nfits > 0 ? (size_t)nfits : 1, sizeof **out);
    double *x = malloc(ls * sizeof *x);
    uint64_t *k = calloc(ls, sizeof *k), *t = calloc(ls, sizeof *t);
    ds_status st = *out && x && k && t ? DS_OK : DS_ERR_NOMEM;
    *n = 0;
    for (uint64_t g = 0; st == DS_OK && g < groups; g++)
        for (uint64_t c = 0; st == DS_OK && c < o->ics; c++) {
            ds_ic_fit *f = &(*out)[(*n)++];
            memset(k, 0, ls * sizeof *k);
            memset(t, 0, ls * sizeof *t);
            for (uint64_t j = 0; j < ls; j++)
                for (uint64_t r = 0; r < R; r++) {
                    const uint64_t run = (g * ls + j) * rpp + c * R + r;
                    const ds_run_record *rec = &sw->recs[run];
                    if (!sw->done[run])
                        continue;
                    x[j] = rec->sigma;
                    t[j]++;
                    k[j] += rec->state == DS_STATE_RING;
                    f->n = rec->n;
                    f->a = rec->a;
                    f->mu = rec->mu;
                    f->ic_seed = rec->seed;
                }
            f->point = (int64_t)(g * ls);
            f->ic = (int64_t)c;
            for (uint64_t j = 0; j < ls; j++) {
                f->runs += t[j];
                f->ring += k[j];
                if (!t[j])
                    x[j] = 0.0; /* no runs: ignored by the fit */
            }
            ds_crossing_method m;
            st = ds_crossing_fit(x, k, t, (size_t)ls, &f->sigma_half, &f->sigma_half_se, &m);
            f->method = (int32_t)m;
        }
    free(x);
    free(k);
    free(t);
    if (st != DS_OK) {
        free(*out);
        *out = NULL;
        *n = 0;
    }
    return st;
}

ds_status ds_sweep_ic_curve(const ds_sweep *sw, int64_t point, int64_t ic, double *x, double *p,
                            double *lo, double *hi, size_t *n) {
    if (!sw || !x || !p || !lo || !hi || !n)
        return DS_ERR_INVALID;
    const ds_sweep_spec *o = &sw->spec;
    const uint64_t ls = ds__sweep_axis_len(sw, 3), R = o->realizations;
    const uint64_t rpp = ds__sweep_runs_per_point(sw);
    if (point < 0 || (uint64_t)point >= sw->points || (uint64_t)point % ls != 0 || ic < -1 ||
        (ic >= 0 && (uint64_t)ic >= o->ics))
        return DS_ERR_INVALID;
    *n = 0;
    for (uint64_t j = 0; j < ls; j++) {
        uint64_t k = 0, t = 0;
        const uint64_t c0 = ic < 0 ? 0 : (uint64_t)ic, c1 = ic < 0 ? o->ics : (uint64_t)ic + 1;
        for (uint64_t c = c0; c < c1; c++)
            for (uint64_t r = 0; r < R; r++) {
                const uint64_t run = ((uint64_t)point + j) * rpp + c * R + r;
                if (!sw->done[run])
                    continue;
                x[*n] = sw->recs[run].sigma;
                t++;
                k += sw->recs[run].state == DS_STATE_RING;
            }
        if (!t)
            continue;
        p[*n] = (double)k / (double)t;
        ds_wilson_interval(k, t, 1.959963984540054, &lo[*n], &hi[*n]);
        (*n)++;
    }
    return DS_OK;
}
