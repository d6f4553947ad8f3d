/*
 * figures_waves.c - the figure of the report's "What the stable solutions are"
 * (ds_plot_waves, delayswarm_figures.h): P(ring | sigma) with the strip of each realisation's
 * certified-stable range of the rotating wave and its sigma_c; the ring's leading Lyapunov
 * exponent with its neutral bound; <dr> of Fig. 2a's continuation curves and of the waves.
 * Conventions: sigma on every x axis over [0, xmax] (padded by 3%); colours from
 * ds__colour_series (0 vermillion: an unstable point, 1 bluish green: a certified-stable range
 * or point, 2 blue: P(ring), 3 reddish purple: the exponents), black discs where a wave stops
 * being stable; no colour with two meanings (issue 27); the legend in a band below.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdlib.h>

#define MAX_WAVES 64
#define MAX_CONT 4
#define MAX_EXP 256

static int valid(const ds_wave_plot *wp) {
    if (!wp || !(wp->xmax > 0) || wp->nwaves > MAX_WAVES || wp->ncont > MAX_CONT ||
        wp->nexp > MAX_EXP)
        return 0;
    if (wp->nwaves && (!wp->stable_to || !wp->sigma_c || !wp->waves))
        return 0;
    if (wp->nexp && (!wp->exp_x || !wp->exp_y || !wp->exp_se))
        return 0;
    if (wp->ncont && !wp->cont)
        return 0;
    for (size_t k = 0; k < wp->nwaves; k++)
        if (wp->waves[k].n && (!wp->waves[k].x || !wp->waves[k].y || !wp->waves[k].unstable))
            return 0;
    for (size_t k = 0; k < wp->ncont; k++)
        if (wp->cont[k].n && (!wp->cont[k].x || !wp->cont[k].y))
            return 0;
    if (wp->p_ring && wp->p_ring->n &&
        (!wp->p_ring->x || !wp->p_ring->p || !wp->p_ring->lo || !wp->p_ring->hi))
        return 0;
    return 1;
}

static ds_status legend(ds__fig *fig) {
    const ds__legend_entry e[] = {
        {DS__KEY_LINE, ds__colour_series(2), "P(ring | #gs) of Fig. 2b"},
        {DS__KEY_LINE, ds__colour_series(1), "wave certified stable"},
        {DS__KEY_DISC, DS__BLACK, "#gs#dc#u: the wave stops being stable"},
        {DS__KEY_DISC, ds__colour_series(3), "ring: leading Lyapunov exponent"},
        {DS__KEY_DOTTED, DS__GREY, "neutral bound"},
        {DS__KEY_DASHED, DS__BLACK, "continuation runs of Fig. 2a"},
        {DS__KEY_DISC, ds__colour_series(1), "wave: stable point"},
        {DS__KEY_DISC, ds__colour_series(0), "wave: unstable point"},
    };
    return ds__fig_legend(fig, sizeof e / sizeof e[0], e);
}

/* Top: P(ring) and the strip. */
static ds_status panel_top(ds__fig *fig, const ds_wave_plot *wp, double x0, double x1) {
    ds_status st = ds__fig_panel(fig, x0, x1, -0.04, 1.04, NULL, "P(ring)",
                                 "The rotating wave's stable range and P(ring)", 0);
    for (size_t k = 0; k < wp->nwaves && st == DS_OK; k++) {
        double y = (k + 0.5) / (double)wp->nwaves, to = wp->stable_to[k];
        double xs[2] = {0.0, isfinite(to) ? to : 0.0}, ys[2] = {y, y};
        if (isfinite(to) && to > 0)
            st = ds__fig_line(fig, 2, xs, ys, ds__colour_series(1), 0);
        if (st == DS_OK && isfinite(wp->sigma_c[k]))
            st = ds__fig_points(fig, 1, &wp->sigma_c[k], &y, DS__BLACK, 7.0);
    }
    const ds_probability_curve *c = wp->p_ring;
    if (c && c->n && st == DS_OK) {
        ds__colour col = ds__colour_series(2);
        st = ds__fig_errorbars_y(fig, c->n, c->x, c->lo, c->hi, col);
        if (st == DS_OK && c->n > 1)
            st = ds__fig_line(fig, c->n, c->x, c->p, col, 0);
        if (st == DS_OK)
            st = ds__fig_points(fig, c->n, c->x, c->p, col, 5.0);
    }
    return st;
}

/* Middle: the ring's lambda_1 with 2 se bars, zero and the neutral bound. */
static ds_status panel_exponents(ds__fig *fig, const ds_wave_plot *wp, double x0, double x1) {
    double lo = wp->neutral > 0 ? -wp->neutral : 0, hi = wp->neutral > 0 ? wp->neutral : 0;
    double ylo[MAX_EXP], yhi[MAX_EXP];
    for (size_t k = 0; k < wp->nexp; k++) {
        double se = isfinite(wp->exp_se[k]) ? wp->exp_se[k] : 0;
        ylo[k] = wp->exp_y[k] - 2 * se;
        yhi[k] = wp->exp_y[k] + 2 * se;
        if (isfinite(ylo[k]) && isfinite(yhi[k])) {
            lo = fmin(lo, ylo[k]);
            hi = fmax(hi, yhi[k]);
        }
    }
    double pad = hi > lo ? 0.1 * (hi - lo) : 0.01;
    ds_status st = ds__fig_panel(fig, x0, x1, lo - pad, hi + pad, NULL, "#gl#d1#u (ring)",
                                 "The ring's leading Lyapunov exponent", 0);
    double xs[2] = {x0, x1}, zero[2] = {0, 0};
    if (st == DS_OK)
        st = ds__fig_line(fig, 2, xs, zero, DS__GREY, 0);
    for (int s = -1; s <= 1 && st == DS_OK && wp->neutral > 0; s += 2) {
        double b[2] = {s * wp->neutral, s * wp->neutral};
        st = ds__fig_line(fig, 2, xs, b, DS__GREY, 2);
    }
    if (st == DS_OK && wp->nexp)
        st = ds__fig_errorbars_y(fig, wp->nexp, wp->exp_x, ylo, yhi, ds__colour_series(3));
    if (st == DS_OK && wp->nexp)
        st = ds__fig_points(fig, wp->nexp, wp->exp_x, wp->exp_y, ds__colour_series(3), 6.0);
    return st;
}

/* The checked points of one wave, stable (want 0) or unstable (want 1), drawn as discs. */
static ds_status wave_points(ds__fig *fig, const ds_wave_branch_curve *w, int want) {
    double *x = malloc((w->n + 1) * sizeof *x), *y = malloc((w->n + 1) * sizeof *y);
    size_t m = 0;
    if (!x || !y) {
        free(x);
        free(y);
        return DS_ERR_NOMEM;
    }
    for (size_t q = 0; q < w->n; q++)
        if (w->unstable[q] >= 0 && (w->unstable[q] > 0) == want && isfinite(w->y[q])) {
            x[m] = w->x[q];
            y[m++] = w->y[q];
        }
    ds_status st = m ? ds__fig_points(fig, m, x, y, ds__colour_series(want ? 0 : 1), 6.0) : DS_OK;
    free(x);
    free(y);
    return st;
}

/* Bottom: <dr> of the continuation runs and of the waves. */
static ds_status panel_dr(ds__fig *fig, const ds_wave_plot *wp, double x0, double x1) {
    double hi = 0.1;
    for (size_t k = 0; k < wp->ncont; k++)
        for (size_t q = 0; q < wp->cont[k].n; q++)
            if (isfinite(wp->cont[k].y[q]))
                hi = fmax(hi, wp->cont[k].y[q]);
    for (size_t k = 0; k < wp->nwaves; k++)
        for (size_t q = 0; q < wp->waves[k].n; q++)
            if (isfinite(wp->waves[k].y[q]))
                hi = fmax(hi, wp->waves[k].y[q]);
    ds_status st = ds__fig_panel(fig, x0, x1, -0.02 * hi, 1.05 * hi, "#gs#d#gt#u", "<#gdr>",
                                 "Fig. 2a's continuation runs and the rotating waves", 0);
    for (size_t k = 0; k < wp->ncont && st == DS_OK; k++)
        if (wp->cont[k].n > 1)
            st = ds__fig_line_clipped(fig, wp->cont[k].n, wp->cont[k].x, wp->cont[k].y, DS__BLACK,
                                      1);
    for (size_t k = 0; k < wp->nwaves && st == DS_OK; k++) {
        const ds_wave_branch_curve *w = &wp->waves[k];
        if (w->n > 1)
            st = ds__fig_line_clipped(fig, w->n, w->x, w->y, DS__GREY, 0);
        if (st == DS_OK)
            st = wave_points(fig, w, 0);
        if (st == DS_OK)
            st = wave_points(fig, w, 1);
    }
    return st;
}

ds_status ds_plot_waves(const char *path, const ds_wave_plot *wp) {
    if (!path || !valid(wp))
        return DS_ERR_INVALID;
    int w = wp->width > 0 ? wp->width : 1800, h = wp->height > 0 ? wp->height : 2000;
    double pad = 0.03 * wp->xmax, x0 = -pad, x1 = wp->xmax + pad;
    ds__fig *fig = NULL;
    ds_status st = ds__fig_open(&fig, path, w, h, 1, 3);
    if (st != DS_OK)
        return st;
    if ((st = legend(fig)) == DS_OK && (st = panel_top(fig, wp, x0, x1)) == DS_OK &&
        (st = panel_exponents(fig, wp, x0, x1)) == DS_OK)
        st = panel_dr(fig, wp, x0, x1);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return st;
    }
    return ds__fig_close(fig, 1);
}
