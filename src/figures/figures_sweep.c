/*
 * figures_sweep.c - the figures of the Monte Carlo experiment: Fig. 2a (<dr> of every run against
 * sigma, with 1/sqrt(a) and the continuation curves) and Fig. 2b (P(ring | sigma) with Wilson
 * intervals), drawn with the figure layer of plot.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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
    *lo -= pad;
    *hi += pad;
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
    x = malloc(sp->nruns * sizeof *x);
    y = malloc(sp->nruns * sizeof *y);
    if (!x || !y)
        goto cleanup;
    size_t m = 0;
    for (size_t q = 0; q < sp->nruns; q++)
        if (isfinite(sp->runs[q].mean_distance)) {
            x[m] = sp->runs[q].sigma;
            y[m] = sp->runs[q].mean_distance;
            ymax = fmax(ymax, y[m]);
            m++;
        }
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
                                  {DS__KEY_DASHED, black, "continuation"},
                                  {DS__KEY_DASHDOT, ref, "ring radius 1/#[0x221A]a"}};
    if ((st = ds__fig_legend(fig, sp->ncurves > 0 ? 3 : 2,
                             sp->ncurves > 0 ? e : (const ds__legend_entry[]){e[0], e[2]})) !=
        DS_OK)
        goto cleanup;
    char title[160];
    snprintf(title, sizeof title, "(a) N = %zu, a = %g, #gm#d#gt#u = %g: %zu runs", sp->n, sp->a,
             sp->mu, sp->nruns);
    if ((st = ds__fig_panel(fig, x0, x1, -0.03 * ymax, 1.1 * ymax, "#gs#d#gt#u",
                            "<#gdr>, mean over [t#d1#u, t#d2#u]", title, 0)) != DS_OK)
        goto cleanup;
    double lx[2] = {x0, x1}, ly[2] = {1.0 / sqrt(sp->a), 1.0 / sqrt(sp->a)};
    if ((st = ds__fig_line(fig, 2, lx, ly, ref, 3)) != DS_OK ||
        (st = ds__fig_points(fig, m, x, y, blue, 9.0)) != DS_OK)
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
