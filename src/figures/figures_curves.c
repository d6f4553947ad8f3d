/*
 * figures_curves.c - P(ring) against a swept parameter for several sweeps in one panel (delay
 * laws of equal mean and variance, graphs, repulsion strengths): one colour and one line style
 * per curve, 95% intervals as bars, the legend in a band below the panel.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The abscissa range of every curve, padded by 3%. */
static int curves_range(const ds_probability_plot *pp, double *lo, double *hi) {
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t c = 0; c < pp->ncurves; c++) {
        const ds_probability_curve *cv = &pp->curves[c];
        if (!cv->x || !cv->p || !cv->lo || !cv->hi || cv->n == 0 || !cv->label)
            return 0;
        for (size_t q = 0; q < cv->n; q++) {
            if (!isfinite(cv->x[q]))
                return 0;
            *lo = fmin(*lo, cv->x[q]);
            *hi = fmax(*hi, cv->x[q]);
        }
    }
    double pad = *hi > *lo ? 0.03 * (*hi - *lo) : 0.05;
    *lo -= pad;
    *hi += pad;
    return 1;
}

/* Curve c: its bars, its line (colour and line style by index) and points. */
static ds_status draw_curve(ds__fig *fig, const ds_probability_curve *curves, size_t c) {
    const ds_probability_curve *cv = &curves[c];
    ds__colour col = ds__colour_series(c);
    ds_status st;
    if ((st = ds__fig_errorbars_y(fig, cv->n, cv->x, cv->lo, cv->hi, col)) != DS_OK ||
        (cv->n > 1 && (st = ds__fig_line(fig, cv->n, cv->x, cv->p, col, (int)(c % 4))) != DS_OK))
        return st;
    return ds__fig_points(fig, cv->n, cv->x, cv->p, col, 6.0);
}

/* Whether curves a and b are the same points (then one hides the other in the panel). */
static int same_curve(const ds_probability_curve *a, const ds_probability_curve *b) {
    if (a->n != b->n || !a->x || !b->x || !a->p || !b->p)
        return 0;
    for (size_t q = 0; q < a->n; q++)
        if (a->x[q] != b->x[q] || a->p[q] != b->p[q])
            return 0;
    return 1;
}

void ds__fig_probability_labels(const ds_probability_curve *curves, size_t n,
                                char labels[][DS__PROB_LABEL]) {
    for (size_t c = 0; c < n; c++) {
        size_t same = c;
        for (size_t d = 0; d < c && same == c; d++)
            if (same_curve(&curves[c], &curves[d]))
                same = d;
        if (same < c && curves[same].label)
            snprintf(labels[c], DS__PROB_LABEL, "%s (identical to %s)", curves[c].label,
                     curves[same].label);
        else
            snprintf(labels[c], DS__PROB_LABEL, "%s", curves[c].label ? curves[c].label : "");
    }
}

/* The legend, its labels from ds__fig_probability_labels. */
ds_status ds__fig_probability_legend(ds__fig *fig, const ds_probability_curve *curves, size_t n) {
    ds__legend_entry e[12];
    char labels[12][DS__PROB_LABEL];
    if (!curves || n == 0 || n > 12)
        return DS_ERR_INVALID;
    for (size_t c = 0; c < n; c++)
        if (!curves[c].label)
            return DS_ERR_INVALID;
    ds__fig_probability_labels(curves, n, labels);
    for (size_t c = 0; c < n; c++)
        e[c] = (ds__legend_entry){(ds__key_kind)(DS__KEY_LINE + c % 4), ds__colour_series(c),
                                  labels[c]};
    return ds__fig_legend(fig, n, e);
}

ds_status ds__fig_probability_panel(ds__fig *fig, const ds_probability_curve *curves, size_t n,
                                    const char *xlabel, const char *title) {
    double x0, x1;
    ds_probability_plot pp = {.curves = curves, .ncurves = n};
    if (!curves || n == 0 || n > 12 || !curves_range(&pp, &x0, &x1))
        return DS_ERR_INVALID;
    ds_status st = ds__fig_panel(fig, x0, x1, -0.04, 1.04, xlabel ? xlabel : "#gs#d#gt#u",
                                 "P(ring)", title, 0);
    for (size_t c = 0; c < n && st == DS_OK; c++)
        st = draw_curve(fig, curves, c);
    return st;
}

ds_status ds_plot_probability_curves(const char *path, const ds_probability_plot *pp) {
    double x0, x1;
    if (!path || !pp || !pp->curves || pp->ncurves == 0 || pp->ncurves > 12 ||
        !curves_range(pp, &x0, &x1))
        return DS_ERR_INVALID;
    ds__fig *fig = NULL;
    int w = pp->width > 0 ? pp->width : 900, h = pp->height > 0 ? pp->height : 650;
    ds_status st = ds__fig_open(&fig, path, w, h, 1, 1);
    if (st != DS_OK)
        return st;
    st = ds__fig_probability_legend(fig, pp->curves, pp->ncurves);
    if (st == DS_OK)
        st = ds__fig_probability_panel(fig, pp->curves, pp->ncurves, pp->xlabel, pp->title);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return st;
    }
    return ds__fig_close(fig, 1);
}
