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

/* ---------------------------------------------------------------- Fig. 2c */

typedef struct {
    double v;
    size_t q;
} ranked;

static int cmp_ranked(const void *a, const void *b) {
    double d = ((const ranked *)a)->v - ((const ranked *)b)->v;
    return (d > 0) - (d < 0);
}

/* The curves of Fig. 2c's right panel: the lowest, median and highest finite sigma_1/2 of the
 * first point's starts, then the basin stability over all; their arrays in buf (4 curves of 4
 * arrays of ls). Returns the number of curves. */
static size_t basin_curves(const ds_sweep *sw, const ds_ic_fit *f, size_t nf, double *buf,
                           size_t ls, char labels[4][80], ds_probability_curve *cv) {
    ranked *r = malloc((nf ? nf : 1) * sizeof *r);
    size_t m = 0, nc = 0;
    for (size_t q = 0; r && q < nf; q++)
        if (f[q].point == 0 && isfinite(f[q].sigma_half))
            r[m++] = (ranked){f[q].sigma_half, q};
    if (r && m)
        qsort(r, m, sizeof *r, cmp_ranked);
    const size_t pick[3] = {0, m / 2, m ? m - 1 : 0};
    const char *what[3] = {"lowest", "median", "highest"};
    for (int k = 0; k < 4; k++) {
        if (k < 3 && (!m || (k > 0 && pick[k] == pick[k - 1])))
            continue;
        const ds_ic_fit *g = k < 3 ? &f[r[pick[k]].q] : NULL;
        double *x = buf + 4 * ls * nc, *p = x + ls, *lo = p + ls, *hi = lo + ls;
        size_t n = 0;
        if (ds_sweep_ic_curve(sw, 0, g ? g->ic : -1, x, p, lo, hi, &n) != DS_OK || !n)
            continue;
        if (g)
            snprintf(labels[nc], 80, "%s: seed %llu", what[k], (unsigned long long)g->ic_seed);
        else
            snprintf(labels[nc], 80, "all %llu starts", (unsigned long long)sw->spec.ics);
        cv[nc] = (ds_probability_curve){labels[nc], n, x, p, lo, hi};
        nc++;
    }
    free(r);
    return nc;
}

ds_status ds__sweep_draw_basins(const ds_sweep *sw, const char *dir, const ds_figure_size *size) {
    const uint64_t ls = ds__sweep_axis_len(sw, 3);
    ds_ic_fit *f = NULL;
    size_t nf = 0;
    ds_status st = ds_sweep_ic_fits(sw, &f, &nf);
    double *buf = st == DS_OK ? malloc(16 * ls * sizeof *buf) : NULL;
    double *sh = st == DS_OK ? malloc((nf ? nf : 1) * sizeof *sh) : NULL;
    size_t plen = strlen(dir) + 16, nics = 0;
    char *path = malloc(plen), labels[4][80];
    if (st == DS_OK && (!buf || !sh || !path))
        st = DS_ERR_NOMEM;
    double marks[2] = {0.2, 0.0}, xmax = 0.0;
    const char *mlabels[2] = {"paper ~0.2", "seed 1"};
    size_t nmarks = 1;
    for (size_t q = 0; st == DS_OK && q < nf; q++)
        if (f[q].point == 0) {
            sh[nics++] = f[q].sigma_half;
            if (f[q].ic_seed == 1 && isfinite(f[q].sigma_half))
                marks[nmarks++] = f[q].sigma_half;
        }
    for (uint64_t j = 0; j < ls && st == DS_OK; j++)
        xmax = fmax(xmax, sw->recs[j * ds__sweep_runs_per_point(sw)].sigma);
    ds_probability_curve cv[4];
    size_t nc = st == DS_OK ? basin_curves(sw, f, nf, buf, (size_t)ls, labels, cv) : 0;
    const char *ext[2] = {"png", "pdf"};
    for (int e = 0; st == DS_OK && e < 2; e++) {
        snprintf(path, plen, "%s/fig2c.%s", dir, ext[e]);
        ds_basin_plot bp = {.nics = nics,
                            .sigma_half = sh,
                            .xmax = xmax > 0.0 ? xmax : 1.0,
                            .nmarks = nmarks,
                            .marks = marks,
                            .mark_labels = mlabels,
                            .curves = cv,
                            .ncurves = nc,
                            .title = "P(ring | #gs) of single starts and over all of them"};
        if ((st = ds__figure_dims(size, ext[e], DS__TWO_PANEL_W(size), DS__TWO_PANEL_H(size),
                                  &bp.width, &bp.height)) == DS_OK)
            st = ds_plot_basins(path, &bp);
    }
    free(f);
    free(buf);
    free(sh);
    free(path);
    return st;
}
