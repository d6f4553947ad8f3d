/*
 * figures_sweep.c - the figures of the Monte Carlo experiment: Fig. 2a (<dr> of every run against
 * sigma as a strip per sigma with its mean, with 1/sqrt(a) and the continuation curves) and Fig. 2b
 * (P(ring | sigma) with Wilson intervals), drawn with the figure layer of plot.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Fig. 2a as a strip plot: the runs of one sigma spread evenly across STRIP_WIDTH of the
 * smallest spacing of the runs' sigmas (in the order of the runs, so the same for any thread
 * count), each sigma's mean a short black bar across them. */
#define STRIP_WIDTH 0.6

/* The smallest gap between distinct sigmas of the runs; 0 for a single sigma. */
static double strip_spacing(const ds_sweep_plot *sp) {
    double gap = INFINITY;
    for (size_t q = 0; q < sp->nruns; q++)
        for (size_t r = 0; r < sp->nruns; r++) {
            double d = sp->runs[r].sigma - sp->runs[q].sigma;
            if (d > 0.0 && d < gap)
                gap = d;
        }
    return isfinite(gap) ? gap : 0.0;
}

static void sigma_range(const ds_sweep_plot *sp, double *lo, double *hi) {
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t q = 0; q < sp->nruns; q++) {
        *lo = fmin(*lo, sp->runs[q].sigma);
        *hi = fmax(*hi, sp->runs[q].sigma);
    }
    for (size_t c = 0; c < sp->ncurves; c++)
        for (size_t q = 0; q < sp->curves[c].n; q++) {
            *lo = fmin(*lo, sp->curves[c].x[q]);
            *hi = fmax(*hi, sp->curves[c].x[q]);
        }
    double pad = *hi > *lo ? 0.03 * (*hi - *lo) : 0.05;
    pad = fmax(pad, 0.6 * STRIP_WIDTH * strip_spacing(sp)); /* room for the strips */
    *lo -= pad;
    *hi += pad;
}

/* The runs' finite <dr> at their strip positions (x, y: m of them) and each sigma's mean bar
 * (bx, by: two points per sigma, nb sigmas). */
static void strip_points(const ds_sweep_plot *sp, double *x, double *y, size_t *m, double *bx,
                         double *by, size_t *nb) {
    const double half = 0.5 * STRIP_WIDTH * strip_spacing(sp);
    *m = *nb = 0;
    for (size_t q = 0; q < sp->nruns; q++) {
        double s = sp->runs[q].sigma;
        size_t first = q, count = 0, rank = 0;
        double sum = 0.0;
        for (size_t r = 0; r < sp->nruns; r++) {
            if (sp->runs[r].sigma != s || !isfinite(sp->runs[r].mean_distance))
                continue;
            first = r < first ? r : first;
            rank += r < q;
            sum += sp->runs[r].mean_distance;
            count++;
        }
        if (!isfinite(sp->runs[q].mean_distance))
            continue;
        x[*m] = count > 1 ? s - half + 2.0 * half * (double)rank / (double)(count - 1) : s;
        y[(*m)++] = sp->runs[q].mean_distance;
        if (first == q) { /* the first run of its sigma: the mean bar */
            bx[2 * *nb] = s - half;
            bx[2 * *nb + 1] = s + half;
            by[2 * *nb] = by[2 * *nb + 1] = sum / (double)count;
            (*nb)++;
        }
    }
}

ds_status ds_plot_sweep_distance(const char *path, const ds_sweep_plot *sp) {
    ds_status st = DS_ERR_INVALID;
    ds__fig *fig = NULL;
    double *x = NULL, *y = NULL;
    if (!path || !sp || !sp->runs || sp->nruns == 0 || !(sp->a > 0.0))
        return DS_ERR_INVALID;
    double x0, x1, ymax = 1.0 / sqrt(sp->a);
    sigma_range(sp, &x0, &x1);
    st = DS_ERR_NOMEM;
    x = malloc(3 * sp->nruns * sizeof *x); /* the runs, then the bars' two ends */
    y = malloc(3 * sp->nruns * sizeof *y);
    if (!x || !y)
        goto cleanup;
    size_t m = 0, nb = 0;
    double *bx = x + sp->nruns, *by = y + sp->nruns;
    strip_points(sp, x, y, &m, bx, by, &nb);
    for (size_t q = 0; q < m; q++)
        ymax = fmax(ymax, y[q]);
    for (size_t c = 0; c < sp->ncurves; c++)
        for (size_t q = 0; q < sp->curves[c].n; q++)
            ymax = fmax(ymax, sp->curves[c].y[q]);
    if ((st = ds__fig_open(&fig, path, sp->width > 0 ? sp->width : 900,
                           sp->height > 0 ? sp->height : 650, 1, 1)) != DS_OK)
        goto cleanup;
    /* The radius 1/sqrt(a) of the ring is a reference line in its own colour and style, named in
     * the legend, so that it cannot be read as a break of the axis. */
    const ds__colour blue = ds__colour_series(2), ref = ds__colour_series(0), black = DS__BLACK;
    const ds__legend_entry e[] = {{DS__KEY_DISC, blue, "one run"},
                                  {DS__KEY_LINE, black, "mean of a #gs#d#gt#u"},
                                  {DS__KEY_DASHDOT, ref, "ring radius 1/#[0x221A]a"},
                                  {DS__KEY_DASHED, black, "continuation"}};
    if ((st = ds__fig_legend(fig, sp->ncurves > 0 ? 4 : 3, e)) != DS_OK)
        goto cleanup;
    char title[160];
    snprintf(title, sizeof title, "(a) N = %zu, a = %g, #gm#d#gt#u = %g: %zu runs", sp->n, sp->a,
             sp->mu, sp->nruns);
    if ((st = ds__fig_panel(fig, x0, x1, -0.03 * ymax, 1.1 * ymax, "#gs#d#gt#u",
                            "<#gdr>, mean over [t#d1#u, t#d2#u]", title, 0)) != DS_OK)
        goto cleanup;
    double lx[2] = {x0, x1}, ly[2] = {1.0 / sqrt(sp->a), 1.0 / sqrt(sp->a)};
    if ((st = ds__fig_line(fig, 2, lx, ly, ref, 3)) != DS_OK ||
        (m && (st = ds__fig_points(fig, m, x, y, blue, 7.0)) != DS_OK))
        goto cleanup;
    for (size_t b = 0; b < nb; b++)
        if ((st = ds__fig_line(fig, 2, bx + 2 * b, by + 2 * b, black, 0)) != DS_OK)
            goto cleanup;
    for (size_t c = 0; c < sp->ncurves; c++)
        if (sp->curves[c].n > 0 && (st = ds__fig_line(fig, sp->curves[c].n, sp->curves[c].x,
                                                      sp->curves[c].y, black, 1)) != DS_OK)
            goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    ds__fig_close(fig, 0);
    free(x);
    free(y);
    return st;
}

ds_status ds_plot_sweep_probability(const char *path, const ds_sweep_plot *sp) {
    ds_status st = DS_ERR_INVALID;
    ds__fig *fig = NULL;
    double *x = NULL, *p = NULL, *lo = NULL, *hi = NULL;
    if (!path || !sp || !sp->points || sp->npoints == 0 || !sp->runs)
        return DS_ERR_INVALID;
    double x0, x1;
    sigma_range(sp, &x0, &x1);
    st = DS_ERR_NOMEM;
    size_t m = sp->npoints;
    x = malloc(m * sizeof *x);
    p = malloc(m * sizeof *p);
    lo = malloc(m * sizeof *lo);
    hi = malloc(m * sizeof *hi);
    if (!x || !p || !lo || !hi)
        goto cleanup;
    for (size_t q = 0; q < m; q++) {
        x[q] = sp->points[q].sigma;
        p[q] = sp->points[q].p_ring;
        lo[q] = sp->points[q].p_ring_lo;
        hi[q] = sp->points[q].p_ring_hi;
    }
    if ((st = ds__fig_open(&fig, path, sp->width > 0 ? sp->width : 900,
                           sp->height > 0 ? sp->height : 650, 1, 1)) != DS_OK)
        goto cleanup;
    char title[160];
    snprintf(title, sizeof title, "(b) P(ring), 95%% Wilson, %llu runs/point",
             (unsigned long long)sp->points[0].runs);
    ds__colour red = ds__colour_series(0);
    if ((st = ds__fig_panel(fig, x0, x1, -0.04, 1.04, "#gs#d#gt#u", "P(ring)", title, 0)) !=
            DS_OK ||
        (st = ds__fig_errorbars_y(fig, m, x, lo, hi, DS__GREY)) != DS_OK ||
        (m > 1 && (st = ds__fig_line(fig, m, x, p, red, 0)) != DS_OK) ||
        (st = ds__fig_points(fig, m, x, p, red, 9.0)) != DS_OK)
        goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    ds__fig_close(fig, 0);
    free(x);
    free(p);
    free(lo);
    free(hi);
    return st;
}
