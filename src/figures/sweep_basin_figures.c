/*
 * sweep_basin_figures.c - the figures of a basin sweep that varies one parameter beside sigma
 * (ds_sweep_draw_figures), from the sweep's point summaries and P(ring) curves: over the coupling,
 * Fig. 2d, the basin stability of the ring in the (a, sigma) plane with the mean-field bifurcation
 * curves of the sweep's mu; over N, Fig. 2e, the basin-stability curves P(ring | sigma) of each
 * swarm size.
 *
 * The mean-field curves are drawn only for the model the mean field describes (the paper's:
 * truncated Gaussian delays, all-to-all, no repulsion, noise or signal speed, alpha = beta = 1);
 * each is the cut tau_0 = mu of the bifurcation curves of 41 sigma values across the sweep's
 * (ds_bifurcation_crossings), the smallest coupling at which the curve crosses, within the
 * plane's couplings.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MF_SIGMAS 41
#define MAX_CURVES 12

static int paper_model(const ds_sweep_spec *s) {
    const ds_params *m = &s->model;
    return m->delay.kind == DS_DELAY_TRUNC_GAUSS && m->graph == DS_GRAPH_ALL &&
           m->repulsion == 0.0 && m->noise == 0.0 && isinf(m->signal_speed) && m->alpha == 1.0 &&
           m->beta == 1.0 && m->switch_rate == 0.0 && m->modulation_eps == 0.0 && s->n_axes == 0;
}

/* Values v[0..n-1] in ascending order through the permutation ord; 0 when two are equal. */
static int ascending(const double *v, size_t n, size_t *ord, double *sorted) {
    for (size_t q = 0; q < n; q++)
        ord[q] = q;
    for (size_t q = 1; q < n; q++) /* insertion sort: n is an axis length */
        for (size_t r = q; r > 0 && v[ord[r]] < v[ord[r - 1]]; r--) {
            size_t t = ord[r];
            ord[r] = ord[r - 1];
            ord[r - 1] = t;
        }
    for (size_t q = 0; q < n; q++) {
        sorted[q] = v[ord[q]];
        if (q && !(sorted[q] > sorted[q - 1]))
            return 0;
    }
    return 1;
}

/* The mean-field curve of one kind (Hopf: any member) at sigma values sg[0..n-1] into x, y;
 * 0 on success. */
static const ds_curve_kind MF_KINDS[3] = {DS_CURVE_PITCHFORK, DS_CURVE_HOPF_EXACT, DS_CURVE_GLOBAL};
static const char *const MF_LABELS[3] = {"mean field: pitchfork", "Hopf", "global"};

static ds_status mean_field_at(const ds_sweep_spec *s, double sigma, double a_lo, double a_hi,
                               double *a_kind) {
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    bp.sigma = sigma;
    bp.lower = s->delay_min;
    bp.upper = s->delay_max;
    bp.a_max = a_hi;
    bp.mu_max = fmax(8.0, 1.5 * s->mu[0]);
    bp.exact = 0; /* the paper's Hopf curves: the exact family costs 20x more */
    ds_bifurcation *b = NULL;
    for (int k = 0; k < 3; k++)
        a_kind[k] = NAN;
    ds_status st = ds_bifurcation_create(&bp, &b);
    for (size_t i = 0; st == DS_OK && i < ds_bifurcation_curve_count(b); i++) {
        const ds_curve *c = ds_bifurcation_curve(b, i);
        ds_curve_point x[16];
        size_t n = 0;
        for (int k = 0; k < 3; k++) {
            if (c->kind != MF_KINDS[k] || ds_bifurcation_crossings(b, i, s->mu[0], x, 16, &n))
                continue;
            for (size_t q = 0; q < n && q < 16; q++)
                if (x[q].a >= a_lo && x[q].a <= a_hi && !(x[q].a >= a_kind[k]))
                    a_kind[k] = x[q].a;
        }
    }
    ds_bifurcation_free(b);
    return st == DS_ERR_INVALID ? DS_OK : st; /* a sigma the analysis refuses: no points */
}

/* The three curves as lines over xs, ys. */
static ds_status mean_field_lines(const ds_sweep_spec *s, double a_lo, double a_hi, double s_lo,
                                  double s_hi, double xs[3][MF_SIGMAS], double ys[3][MF_SIGMAS],
                                  ds_plot_line *lines) {
    size_t n[3] = {0, 0, 0};
    for (size_t j = 0; j < MF_SIGMAS; j++) {
        double sigma = s_lo + (s_hi - s_lo) * (double)j / (MF_SIGMAS - 1), a[3];
        ds_status st = mean_field_at(s, sigma, a_lo, a_hi, a);
        if (st != DS_OK)
            return st;
        for (int k = 0; k < 3; k++)
            if (isfinite(a[k])) {
                xs[k][n[k]] = a[k];
                ys[k][n[k]++] = sigma;
            }
    }
    for (int k = 0; k < 3; k++)
        lines[k] = (ds_plot_line){MF_LABELS[k], n[k], xs[k], ys[k]};
    return DS_OK;
}

/* The basin stability P(ring | sigma) over all starts from `point` (sigma's first) into the
 * k-th slot of buf (4 arrays of ls), sorted by sigma through ord; the curve's length. */
static size_t basin_curve(const ds_sweep *sw, int64_t point, size_t ls, double *buf, size_t k,
                          ds_probability_curve *cv, const char *label) {
    double *x = buf + 4 * ls * k, *p = x + ls, *lo = p + ls, *hi = lo + ls;
    size_t n = 0;
    if (ds_sweep_ic_curve(sw, point, -1, x, p, lo, hi, &n) != DS_OK)
        n = 0;
    *cv = (ds_probability_curve){label, n, x, p, lo, hi};
    return n;
}

/* The grid of P(ring) over (a, sigma), both ascending, NaN where no run finished: the points'
 * summaries (one per point with finished runs, in point order). */
static ds_status plane_grid(const ds_sweep *sw, const size_t *oa, const size_t *os, double *grid) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    const size_t na = s->n_coupling, ns = s->n_sigma;
    ds_point_summary *ps = NULL;
    size_t np = 0;
    ds_status st = ds_sweep_summaries(sw, &ps, &np);
    for (size_t q = 0; st == DS_OK && q < na * ns; q++)
        grid[q] = NAN;
    for (size_t q = 0; st == DS_OK && q < np; q++) {
        size_t point = (size_t)ps[q].point, k = 0, i = 0;
        while (k < na && oa[k] != point / ns)
            k++;
        while (i < ns && os[i] != point % ns)
            i++;
        if (k < na && i < ns)
            grid[i * na + k] = ps[q].p_ring;
    }
    free(ps);
    return st;
}

/* Up to 6 of the na couplings (all of them, or evenly spread) for the right panel. */
static size_t pick_couplings(size_t na, size_t *pick) {
    size_t m = na <= 6 ? na : 6;
    for (size_t j = 0; j < m; j++)
        pick[j] = m == na ? j : (size_t)llround((double)j * (double)(na - 1) / 5.0);
    return m;
}

typedef struct {
    size_t *oa, *os;
    double *a, *sigma, *grid, *buf;
} plane_mem;

static void plane_free(plane_mem *m) {
    free(m->oa);
    free(m->os);
    free(m->a);
    free(m->sigma);
    free(m->grid);
    free(m->buf);
}

static ds_status plane_alloc(plane_mem *m, size_t na, size_t ns) {
    m->oa = malloc(na * sizeof *m->oa);
    m->os = malloc(ns * sizeof *m->os);
    m->a = malloc(na * sizeof *m->a);
    m->sigma = malloc(ns * sizeof *m->sigma);
    m->grid = malloc(na * ns * sizeof *m->grid);
    m->buf = malloc(4 * ns * 6 * sizeof *m->buf);
    return m->oa && m->os && m->a && m->sigma && m->grid && m->buf ? DS_OK : DS_ERR_NOMEM;
}

static ds_status draw_plane(const char *path, int w, int h, const void *ctx) {
    ds_basin_plane_plot bp = *(const ds_basin_plane_plot *)ctx;
    bp.width = w;
    bp.height = h;
    return ds_plot_basin_plane(path, &bp);
}

static ds_status draw_curves(const char *path, int w, int h, const void *ctx) {
    ds_probability_plot pp = *(const ds_probability_plot *)ctx;
    pp.width = w;
    pp.height = h;
    return ds_plot_probability_curves(path, &pp);
}

ds_status ds__sweep_draw_plane(const ds_sweep *sw, const char *dir, const ds_figure_size *size) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    const size_t na = s->n_coupling, ns = s->n_sigma;
    plane_mem m = {0};
    ds_status st = plane_alloc(&m, na, ns);
    if (st == DS_OK && (!ascending(s->coupling, na, m.oa, m.a) ||
                        !ascending(s->sigma, ns, m.os, m.sigma) || na < 2 || ns < 2))
        st = DS_ERR_INVALID;
    size_t pick[6], np = st == DS_OK ? pick_couplings(na, pick) : 0, nc = 0;
    char labels[6][40];
    ds_probability_curve cv[6];
    for (size_t j = 0; j < np; j++) {
        snprintf(labels[nc], sizeof labels[nc], "a = %g", m.a[pick[j]]);
        nc +=
            basin_curve(sw, (int64_t)(m.oa[pick[j]] * ns), ns, m.buf, nc, &cv[nc], labels[nc]) > 0;
    }
    double xs[3][MF_SIGMAS], ys[3][MF_SIGMAS];
    ds_plot_line mf[3];
    int with_mf = st == DS_OK && paper_model(s);
    if (with_mf)
        st = mean_field_lines(s, m.a[0], m.a[na - 1], m.sigma[0], m.sigma[ns - 1], xs, ys, mf);
    if (st == DS_OK)
        st = plane_grid(sw, m.oa, m.os, m.grid);
    if (st == DS_OK) {
        ds_basin_plane_plot bp = {.na = na,
                                  .nsigma = ns,
                                  .a = m.a,
                                  .sigma = m.sigma,
                                  .p = m.grid,
                                  .mean_field = mf,
                                  .nmean_field = with_mf ? 3 : 0,
                                  .curves = cv,
                                  .ncurves = nc,
                                  .title = "P(ring | #gs) over all starts, by coupling"};
        st = ds__sweep_both_formats(dir, "fig2d", size, DS__TWO_PANEL_W(size),
                                    DS__TWO_PANEL_H(size), draw_plane, &bp);
    }
    plane_free(&m);
    return st;
}

ds_status ds__sweep_draw_sizes(const ds_sweep *sw, const char *dir, const ds_figure_size *size) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    const size_t nn = s->n_agents < MAX_CURVES ? s->n_agents : MAX_CURVES;
    const size_t ns = s->n_sigma ? s->n_sigma : 1;
    double *buf = malloc(4 * ns * nn * sizeof *buf);
    char labels[MAX_CURVES][40];
    ds_probability_curve cv[MAX_CURVES];
    size_t nc = 0;
    if (!buf)
        return DS_ERR_NOMEM;
    for (size_t j = 0; j < nn; j++) {
        snprintf(labels[nc], sizeof labels[nc], "N = %g", s->agents[j]);
        nc += basin_curve(sw, (int64_t)(j * ns), ns, buf, nc, &cv[nc], labels[nc]) > 0;
    }
    ds_probability_plot pp = {
        .curves = cv, .ncurves = nc, .title = "basin stability of the ring by swarm size N"};
    ds_status st = nc ? ds__sweep_both_formats(dir, "fig2e", size, 900, 650, draw_curves, &pp)
                      : DS_ERR_INVALID;
    free(buf);
    return st;
}
