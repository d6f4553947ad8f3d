/*
 * movie.c - movie frames (ds_frame_render), their extents and windows (also Fig. 1's, fig1.c;
 * the H5MD trajectory reader is io/h5md_read.c), see delayswarm_figures.h. Drawing goes through
 * the ds__fig layer of plot.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "plot.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Empty border around the data, as a fraction of its larger span. */
#define FRAME_MARGIN 0.06
/* Band at the top of each box kept free of data for the time / legend, in text lines. */
#define FRAME_BAND_LINES 2.0
/* Agent dots: diameter as a fraction of the smaller box side, and its floor in pixels. */
#define FRAME_DOT_FRACTION 0.011
#define FRAME_DOT_MIN 3.0

static const ds__colour DOT_COLOUR = {0, 114, 178}; /* Okabe-Ito blue */
static const ds__colour ARROW_COLOUR = {0, 0, 0};

/* ---------------------------------------------------------------- extents and windows */

void ds_frame_extent_init(double extent[4]) {
    if (extent == NULL)
        return;
    extent[0] = HUGE_VAL;
    extent[1] = -HUGE_VAL;
    extent[2] = HUGE_VAL;
    extent[3] = -HUGE_VAL;
}

static void extent_point(double e[4], double x, double y) {
    if (!isfinite(x) || !isfinite(y))
        return;
    e[0] = fmin(e[0], x);
    e[1] = fmax(e[1], x);
    e[2] = fmin(e[2], y);
    e[3] = fmax(e[3], y);
}

void ds_frame_extent_add(double extent[4], size_t n, const double *pos, const double *vel,
                         double arrow_scale) {
    if (extent == NULL || pos == NULL)
        return;
    for (size_t i = 0; i < n; i++) {
        extent_point(extent, pos[2 * i], pos[2 * i + 1]);
        if (vel != NULL && isfinite(arrow_scale))
            extent_point(extent, pos[2 * i] + arrow_scale * vel[2 * i],
                         pos[2 * i + 1] + arrow_scale * vel[2 * i + 1]);
    }
}

/* Pads the extent and gives it the box's shape, leaving a free band of the given fraction of the
 * height at the top: win = xmin, xmax, ymin, ymax for an equal-aspect panel that fills the box. */
ds_status ds__frame_fit_window(const double ext[4], double box_w, double box_h, double band,
                               double win[4]) {
    double x0 = ext[0], x1 = ext[1], y0 = ext[2], y1 = ext[3], span, pad, aspect, xs, ys, cx, cy;

    if (!(x0 <= x1) || !(y0 <= y1) || !isfinite(x0) || !isfinite(x1) || !isfinite(y0) ||
        !isfinite(y1))
        return DS_ERR_INVALID;
    span = fmax(x1 - x0, y1 - y0);
    if (!(span > 1e-12 * (1.0 + fmax(fmax(fabs(x0), fabs(x1)), fmax(fabs(y0), fabs(y1)))))) {
        cx = 0.5 * (x0 + x1);
        cy = 0.5 * (y0 + y1);
        x0 = cx - 0.5;
        x1 = cx + 0.5;
        y0 = cy - 0.5;
        y1 = cy + 0.5;
        span = 1.0;
    }
    pad = FRAME_MARGIN * span;
    x0 -= pad;
    x1 += pad;
    y0 -= pad;
    y1 += pad;
    if (!(box_w > 0.0) || !(box_h > 0.0) || !(band >= 0.0 && band < 1.0))
        return DS_ERR_INVALID;
    aspect = box_h / box_w;
    ys = fmax((y1 - y0) / (1.0 - band), (x1 - x0) * aspect);
    xs = ys / aspect;
    cx = 0.5 * (x0 + x1);
    win[0] = cx - 0.5 * xs;
    win[1] = cx + 0.5 * xs;
    /* The data sits centred in the part of the box below the band. */
    cy = 0.5 * (y0 + y1);
    win[2] = cy - 0.5 * ys * (1.0 - band);
    win[3] = win[2] + ys;
    for (int k = 0; k < 4; k++)
        if (!isfinite(win[k]))
            return DS_ERR_INVALID;
    return win[0] < win[1] && win[2] < win[3] ? DS_OK : DS_ERR_INVALID;
}

/* Splits interleaved (x, y) pairs into xs, ys. */
void ds__frame_split_xy(size_t n, const double *xy, double *xs, double *ys) {
    for (size_t i = 0; i < n; i++) {
        xs[i] = xy[2 * i];
        ys[i] = xy[2 * i + 1];
    }
}

/* ---------------------------------------------------------------- movie frames */

static ds_status check_frame_panel(const ds_frame_panel *p) {
    if (p->n == 0 || p->n > INT32_MAX || p->pos == NULL || !(p->arrow_scale >= 0.0) ||
        !isfinite(p->arrow_scale) || !ds__fig_all_finite(2 * p->n, p->pos) ||
        (p->vel != NULL && !ds__fig_all_finite(2 * p->n, p->vel)))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* One panel of a frame; buf holds 4 n doubles. */
static ds_status frame_panel(ds__fig *fig, const ds_frame_panel *p, double time, double dot,
                             double *buf) {
    double ext[4], win[4], box_w, box_h, line, band;
    double *xs = buf, *ys = buf + p->n, *us = buf + 2 * p->n, *vs = buf + 3 * p->n;
    char label[64];
    ds_status st;

    memcpy(ext, p->extent, sizeof ext);
    /* An extent the caller left empty or too small still shows every agent. */
    ds_frame_extent_add(ext, p->n, p->pos, p->vel, p->arrow_scale);
    st = ds__fig_next_panel_size(fig, &box_w, &box_h, &line);
    if (st != DS_OK)
        return st;
    band = fmin(DS__FRAME_BAND_MAX, FRAME_BAND_LINES * line / box_h);
    st = ds__frame_fit_window(ext, box_w, box_h, band, win);
    if (st == DS_OK)
        st = ds__fig_panel(fig, win[0], win[1], win[2], win[3], "x", "y", p->title, 1);
    ds__frame_split_xy(p->n, p->pos, xs, ys);
    if (st == DS_OK && p->vel != NULL) {
        ds__frame_split_xy(p->n, p->vel, us, vs);
        st = ds__fig_arrows(fig, p->n, xs, ys, us, vs, p->arrow_scale, ARROW_COLOUR);
    }
    if (st == DS_OK)
        st = ds__fig_points(fig, p->n, xs, ys, DOT_COLOUR, dot);
    snprintf(label, sizeof label, "t = %.2f", time);
    if (st == DS_OK)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.03, 1.0 - 0.5 * band, 0.0, label, DS__BLACK);
    return st;
}

ds_status ds_frame_render(unsigned char *rgb, int width, int height, const ds_frame_panel *panels,
                          size_t npanels, double time) {
    ds__fig *fig = NULL;
    double *buf = NULL, dot;
    size_t nmax = 0;
    ds_status st = DS_OK;

    if (rgb == NULL || panels == NULL || npanels == 0 || npanels > DS_FRAME_MAX_PANELS ||
        !isfinite(time) || width < 32 || height < 32 || width > DS__FIG_MAX_SIZE ||
        height > DS__FIG_MAX_SIZE) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    for (size_t k = 0; k < npanels && st == DS_OK; k++) {
        st = check_frame_panel(&panels[k]);
        if (panels[k].n > nmax)
            nmax = panels[k].n;
    }
    if (st != DS_OK)
        goto cleanup;
    buf = malloc(4 * nmax * sizeof *buf);
    if (buf == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    st = ds__fig_open_rgb(&fig, rgb, width, height, (int)npanels, 1);
    ds__fig_spatial(fig);
    dot = fmax(FRAME_DOT_MIN,
               FRAME_DOT_FRACTION * fmin((double)width / (double)npanels, (double)height));
    for (size_t k = 0; k < npanels && st == DS_OK; k++)
        st = frame_panel(fig, &panels[k], time, dot, buf);
    if (st != DS_OK)
        goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    free(buf);
    return st;
}
