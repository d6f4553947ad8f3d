/*
 * fig1.c - Fig. 1 of the paper: the snapshots of one swarm oldest first with velocity arrows on
 * the last one and a legend of their times (ds_plot_snapshots), and several such panels side by
 * side (ds_plot_attractors), through the ds__fig layer of plot.h; the attractors' windows are
 * the movie frames' (movie.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* ---------------------------------------------------------------- ds_plot_snapshots */

#define SNAP_DEFAULT_SIZE 800
/* Velocity arrows: world length per unit speed, as a fraction of the span of the positions. */
#define SNAP_ARROW_FRACTION 0.15
/* Empty border around the data, as a fraction of its larger span. */
#define SNAP_MARGIN 0.08
/* Legend, in text line heights: gap above it and between rows, width of a column; rows per
 * column and most columns. It sits in a band of the box that the window keeps free of data. */
#define SNAP_LEGEND_PAD 0.9
#define SNAP_LEGEND_ROW 1.5
#define SNAP_LEGEND_COL 9.0
#define SNAP_LEGEND_ROWS 6
#define SNAP_LEGEND_MAX_COLS 5
/* The legend band never takes more than this fraction of the box. */
#define SNAP_LEGEND_MAX_BAND 0.5

static ds_status check_snapshot_plot(const char *path, const ds_snapshot_plot *p) {
    if (path == NULL || p == NULL || p->n == 0 || p->nsnap == 0 || p->pos == NULL ||
        p->vel == NULL || p->times == NULL || p->width < 0 || p->height < 0 || p->n > INT32_MAX ||
        p->nsnap > SIZE_MAX / 2 / p->n)
        return DS_ERR_INVALID;
    if (!ds__fig_all_finite(p->nsnap * p->n * 2, p->pos) || !ds__fig_all_finite(p->n * 2, p->vel) ||
        !ds__fig_all_finite(p->nsnap, p->times))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* What the window must hold: every position and arrow tip, padded. The arrow scale comes from the
 * positions alone so that the arrows cannot feed back on it. */
typedef struct {
    double x0, x1, y0, y1; /* padded bounding box */
    double arrow_scale;
} snap_extent;

static ds_status snapshot_extent(const ds_snapshot_plot *p, snap_extent *e) {
    const size_t last = (p->nsnap - 1) * p->n * 2;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL, span, pad;

    for (size_t k = 0; k < p->nsnap * p->n; k++) {
        x0 = fmin(x0, p->pos[2 * k]);
        x1 = fmax(x1, p->pos[2 * k]);
        y0 = fmin(y0, p->pos[2 * k + 1]);
        y1 = fmax(y1, p->pos[2 * k + 1]);
    }
    span = fmax(x1 - x0, y1 - y0);
    /* A single point (or agents all in one place): a unit square around it. */
    if (!(span > 1e-12 * (1.0 + fmax(fmax(fabs(x0), fabs(x1)), fmax(fabs(y0), fabs(y1)))))) {
        span = 1.0;
        x0 -= 0.5;
        x1 += 0.5;
        y0 -= 0.5;
        y1 += 0.5;
    }
    e->arrow_scale = SNAP_ARROW_FRACTION * span;
    for (size_t i = 0; i < p->n; i++) {
        double tx = p->pos[last + 2 * i] + e->arrow_scale * p->vel[2 * i];
        double ty = p->pos[last + 2 * i + 1] + e->arrow_scale * p->vel[2 * i + 1];
        x0 = fmin(x0, tx);
        x1 = fmax(x1, tx);
        y0 = fmin(y0, ty);
        y1 = fmax(y1, ty);
    }
    pad = SNAP_MARGIN * fmax(span, fmax(x1 - x0, y1 - y0));
    e->x0 = x0 - pad;
    e->x1 = x1 + pad;
    e->y0 = y0 - pad;
    e->y1 = y1 + pad;
    /* Finite inputs near DBL_MAX can still overflow. */
    if (!isfinite(e->x1 - e->x0) || !isfinite(e->y1 - e->y0) || !isfinite(e->arrow_scale))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* A window with the box's shape, so that equal aspect fills the box, holding the extent below a
 * free band of the given fraction at the top. */
static ds_status snapshot_window(const snap_extent *e, double box_w, double box_h, double band,
                                 double win[4]) {
    const double aspect = box_h / box_w;
    double ys = fmax((e->y1 - e->y0) / (1.0 - band), (e->x1 - e->x0) * aspect);
    double xs = ys / aspect, cx = 0.5 * (e->x0 + e->x1), cy = 0.5 * (e->y0 + e->y1);

    win[0] = cx - 0.5 * xs;
    win[1] = cx + 0.5 * xs;
    win[2] = cy - 0.5 * ys * (1.0 - band);
    win[3] = win[2] + ys;
    for (int k = 0; k < 4; k++)
        if (!isfinite(win[k]))
            return DS_ERR_INVALID;
    return win[0] < win[1] && win[2] < win[3] ? DS_OK : DS_ERR_INVALID;
}

/* Legend geometry in fractions of the box. */
typedef struct {
    size_t rows, cols;
    double top, row, col, band;
} snap_legend;

static void legend_layout(size_t nsnap, double box_w, double box_h, double line, snap_legend *lg) {
    size_t fit = (size_t)fmax(1.0, floor((box_w - 2.0 * line) / (SNAP_LEGEND_COL * line)));

    lg->rows = nsnap < SNAP_LEGEND_ROWS ? nsnap : SNAP_LEGEND_ROWS;
    lg->cols = (nsnap + SNAP_LEGEND_ROWS - 1) / SNAP_LEGEND_ROWS;
    if (lg->cols > SNAP_LEGEND_MAX_COLS)
        lg->cols = SNAP_LEGEND_MAX_COLS;
    if (lg->cols > fit)
        lg->cols = fit;
    lg->top = SNAP_LEGEND_PAD * line / box_h;
    lg->row = SNAP_LEGEND_ROW * line / box_h;
    lg->col = SNAP_LEGEND_COL * line / box_w;
    lg->band = fmin(SNAP_LEGEND_MAX_BAND, lg->top + lg->row * (double)lg->rows);
}

static ds_status snapshot_legend(ds__fig *fig, const ds_snapshot_plot *p, const snap_legend *lg) {
    const size_t slots = lg->rows * lg->cols;
    char label[64];
    ds_status st = DS_OK;

    for (size_t s = 0; s < p->nsnap && s < slots && st == DS_OK; s++) {
        int more = s == slots - 1 && p->nsnap > slots;
        double fx = 0.5 * lg->row + lg->col * (double)(s / lg->rows);
        double fy = 1.0 - lg->top - lg->row * (0.5 + (double)(s % lg->rows));
        if (more)
            snprintf(label, sizeof label, "(%zu more)", p->nsnap - s);
        else
            snprintf(label, sizeof label, "t = %.6g", p->times[s]);
        st = ds__fig_text(fig, DS__COORD_PANEL, fx, fy, 0.0, label,
                          more ? DS__BLACK : ds__colour_series(s));
    }
    return st;
}

ds_status ds_plot_snapshots(const char *path, const ds_snapshot_plot *plot) {
    ds__fig *fig = NULL;
    double *buf = NULL, *xs, *ys, *us, *vs, win[4], box_w, box_h, line, dot;
    snap_extent ext;
    snap_legend lg;
    size_t n;
    int width, height;
    ds_status st;

    st = check_snapshot_plot(path, plot);
    if (st == DS_OK)
        st = snapshot_extent(plot, &ext);
    if (st != DS_OK)
        goto cleanup;
    n = plot->n;
    width = plot->width ? plot->width : SNAP_DEFAULT_SIZE;
    height = plot->height ? plot->height : SNAP_DEFAULT_SIZE;
    buf = malloc(4 * n * sizeof *buf);
    if (buf == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    xs = buf;
    ys = buf + n;
    us = buf + 2 * n;
    vs = buf + 3 * n;
    st = ds__fig_open(&fig, path, width, height, 1, 1);
    ds__fig_spatial(fig);
    if (st == DS_OK)
        st = ds__fig_next_panel_size(fig, &box_w, &box_h, &line);
    if (st != DS_OK)
        goto cleanup;
    legend_layout(plot->nsnap, box_w, box_h, line, &lg);
    st = snapshot_window(&ext, box_w, box_h, lg.band, win);
    if (st == DS_OK)
        st = ds__fig_panel(fig, win[0], win[1], win[2], win[3], "x", "y", plot->title, 1);
    dot = fmax(4.0, 0.012 * (width < height ? width : height));
    for (size_t s = 0; s < plot->nsnap && st == DS_OK; s++) {
        for (size_t i = 0; i < n; i++) {
            xs[i] = plot->pos[(s * n + i) * 2];
            ys[i] = plot->pos[(s * n + i) * 2 + 1];
        }
        st = ds__fig_points(fig, n, xs, ys, ds__colour_series(s), dot);
    }
    /* xs, ys still hold the last snapshot. */
    for (size_t i = 0; i < n; i++) {
        us[i] = plot->vel[2 * i];
        vs[i] = plot->vel[2 * i + 1];
    }
    if (st == DS_OK)
        st = ds__fig_arrows(fig, n, xs, ys, us, vs, ext.arrow_scale, DS__BLACK);
    if (st == DS_OK)
        st = snapshot_legend(fig, plot, &lg);
    if (st != DS_OK)
        goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    free(buf);
    return st;
}

/* Fig. 1: arrows per unit speed as a fraction of the span of the positions (as in
 * ds_plot_snapshots but shorter, so that a ring of 150 arrows stays readable), legend row height in
 * text lines. */
#define ATTR_ARROW_FRACTION 0.08
#define ATTR_LEGEND_ROW 1.5
#define ATTR_DEFAULT_SIZE 800
/* ---------------------------------------------------------------- Fig. 1 */

static ds_status check_snapshot_panel(const ds_snapshot_plot *p) {
    if (p->n == 0 || p->nsnap == 0 || p->nsnap > 64 || p->n > INT32_MAX || p->pos == NULL ||
        p->vel == NULL || p->times == NULL || p->nsnap > SIZE_MAX / 2 / p->n)
        return DS_ERR_INVALID;
    if (!ds__fig_all_finite(p->nsnap * p->n * 2, p->pos) || !ds__fig_all_finite(p->n * 2, p->vel) ||
        !ds__fig_all_finite(p->nsnap, p->times))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* Snapshot s of nsnap: red, green, blue with the last one always blue when nsnap <= 3 (as in
 * Fig. 1, where t = 300 is blue), then the further series colours. */
static ds__colour colour_of(size_t nsnap, size_t s) {
    return ds__colour_series(nsnap <= 3 ? s + 3 - nsnap : s);
}

static ds_status attractor_panel(ds__fig *fig, const ds_snapshot_plot *p, double dot, double *buf) {
    const double *last = p->pos + (p->nsnap - 1) * p->n * 2;
    double ext[4], win[4], box_w, box_h, line, band, row, scale;
    double *xs = buf, *ys = buf + p->n, *us = buf + 2 * p->n, *vs = buf + 3 * p->n;
    char label[64];
    ds_status st;

    ds_frame_extent_init(ext);
    ds_frame_extent_add(ext, p->n * p->nsnap, p->pos, NULL, 0.0);
    scale = ATTR_ARROW_FRACTION * fmax(fmax(ext[1] - ext[0], ext[3] - ext[2]), 1e-3);
    ds_frame_extent_add(ext, p->n, last, p->vel, scale);
    st = ds__fig_next_panel_size(fig, &box_w, &box_h, &line);
    if (st != DS_OK)
        return st;
    row = ATTR_LEGEND_ROW * line / box_h;
    band = fmin(DS__FRAME_BAND_MAX + 0.2, 0.6 * row + row * (double)p->nsnap);
    st = ds__frame_fit_window(ext, box_w, box_h, band, win);
    if (st == DS_OK)
        st = ds__fig_panel(fig, win[0], win[1], win[2], win[3], "x", "y", p->title, 1);
    for (size_t s = 0; s < p->nsnap && st == DS_OK; s++) {
        ds__frame_split_xy(p->n, p->pos + s * p->n * 2, xs, ys);
        st = ds__fig_points(fig, p->n, xs, ys, colour_of(p->nsnap, s), dot);
    }
    /* xs, ys hold the last snapshot. */
    ds__frame_split_xy(p->n, p->vel, us, vs);
    if (st == DS_OK)
        st = ds__fig_arrows(fig, p->n, xs, ys, us, vs, scale, DS__BLACK);
    for (size_t s = 0; s < p->nsnap && st == DS_OK; s++) {
        snprintf(label, sizeof label, "t = %.6g", p->times[s]);
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.04, 1.0 - row * (0.8 + (double)s), 0.0, label,
                          colour_of(p->nsnap, s));
    }
    return st;
}

ds_status ds_plot_attractors(const char *path, const ds_snapshot_plot *panels, size_t npanels,
                             int width, int height) {
    ds__fig *fig = NULL;
    double *buf = NULL, dot;
    size_t nmax = 0;
    ds_status st = DS_OK;

    if (path == NULL || panels == NULL || npanels == 0 || npanels > DS_FRAME_MAX_PANELS ||
        width < 0 || height < 0) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    for (size_t k = 0; k < npanels && st == DS_OK; k++) {
        st = check_snapshot_panel(&panels[k]);
        if (panels[k].n > nmax)
            nmax = panels[k].n;
    }
    if (st != DS_OK)
        goto cleanup;
    if (width == 0)
        width = ATTR_DEFAULT_SIZE * (int)npanels;
    if (height == 0)
        height = ATTR_DEFAULT_SIZE;
    buf = malloc(4 * nmax * sizeof *buf);
    if (buf == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    st = ds__fig_open(&fig, path, width, height, (int)npanels, 1);
    ds__fig_spatial(fig);
    dot = fmax(4.0, 0.011 * fmin((double)width / (double)npanels, (double)height));
    for (size_t k = 0; k < npanels && st == DS_OK; k++)
        st = attractor_panel(fig, &panels[k], dot, buf);
    if (st != DS_OK)
        goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    free(buf);
    return st;
}
