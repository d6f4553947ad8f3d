/*
 * figures_basins.c - Fig. 2c (ds_plot_basins): how the transition of Fig. 2 depends on the
 * start. Left, the empirical distribution function of the starts' own sigma_1/2 with labelled
 * marks; right, P(ring | sigma) of a few starts beside the basin stability over all of them.
 * Fig. 2d (ds_plot_basin_plane): the basin stability over the (a, sigma) plane with the
 * mean-field bifurcation curves of its mu, beside P(ring | sigma) of some couplings.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b) {
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

/* The ECDF of the finite values as a staircase from (0, 0) to (xmax, F(xmax)); F counts every
 * start (NaN ones never cross: they keep the curve below 1). */
/* The marks of Fig. 2c's left panel: black and grey, dotted and dash-dotted (mark q in style
 * 2 + q % 2), the four all different, apart from the curves' colours. The ECDF is black and
 * solid: a colour of the right panel's curves would give that colour a second meaning across the
 * panels (issue 27: "one blue means two different things"). */
static const ds__colour MARK_COLOURS[4] = {{0, 0, 0}, {110, 110, 110}, {110, 110, 110}, {0, 0, 0}};
#define ECDF_COLOUR DS__BLACK

/* Fig. 2c's legend: the ECDF, the marks, then the P(ring) curves of the right panel. */
static ds_status basins_legend(ds__fig *fig, const ds_basin_plot *bp) {
    ds__legend_entry e[1 + 4 + 12];
    size_t n = 0;
    if (!bp->curves || bp->ncurves == 0 || bp->ncurves > 12)
        return DS_ERR_INVALID;
    e[n++] = (ds__legend_entry){DS__KEY_LINE, ECDF_COLOUR, "fraction of starts"};
    for (size_t q = 0; q < bp->nmarks; q++)
        e[n++] = (ds__legend_entry){(ds__key_kind)(DS__KEY_DOTTED + q % 2), MARK_COLOURS[q],
                                    bp->mark_labels[q]};
    for (size_t c = 0; c < bp->ncurves; c++) {
        if (!bp->curves[c].label)
            return DS_ERR_INVALID;
        e[n++] = (ds__legend_entry){(ds__key_kind)(DS__KEY_LINE + c % 4), ds__colour_series(c),
                                    bp->curves[c].label};
    }
    return ds__fig_legend(fig, n, e);
}

/* The size of Fig. 2c or 2d asked for as width x height (0: the default's): side by side,
 * 1500 x 650, or one panel above the other (*stack) when narrower than DS_PLOT_STACK_BELOW_IN
 * on paper, 900 x 1400; a width without a height keeps the layout's aspect. */
static void two_panel_size(const char *path, int width, int height, int *w, int *h, int *stack) {
    *stack = width > 0 && ds__fig_width_in(path, width) < DS_PLOT_STACK_BELOW_IN;
    const int def_w = *stack ? 900 : 1500, def_h = *stack ? 1400 : 650;
    *w = width > 0 ? width : def_w;
    *h = height > 0 ? height : (int)((double)*w * def_h / def_w + 0.5);
}

static ds_status ecdf_panel(ds__fig *fig, const ds_basin_plot *bp) {
    size_t m = 0;
    double *v = malloc(bp->nics * sizeof *v), *x = malloc((2 * bp->nics + 2) * sizeof *x),
           *y = malloc((2 * bp->nics + 2) * sizeof *y);
    ds_status st = v && x && y ? DS_OK : DS_ERR_NOMEM;
    for (size_t q = 0; st == DS_OK && q < bp->nics; q++)
        if (isfinite(bp->sigma_half[q]))
            v[m++] = bp->sigma_half[q];
    if (st == DS_OK) {
        if (m)
            qsort(v, m, sizeof *v, cmp_double);
        size_t k = 0;
        x[k] = 0.0;
        y[k++] = 0.0;
        for (size_t q = 0; q < m; q++) {
            x[k] = v[q];
            y[k++] = (double)q / (double)bp->nics;
            x[k] = v[q];
            y[k++] = (double)(q + 1) / (double)bp->nics;
        }
        x[k] = m ? fmax(bp->xmax, v[m - 1]) : bp->xmax;
        y[k] = y[k - 1];
        k++;
        st = ds__fig_panel(fig, 0.0, x[k - 1], -0.02, 1.02, "#gs#d1/2#u of one initial condition",
                           "fraction of starts", "where each start's P(ring) crosses 1/2", 0);
        if (st == DS_OK)
            st = ds__fig_line(fig, k, x, y, ECDF_COLOUR, 0);
        if (st == DS_OK && !m)
            st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5, "no start crosses 1/2",
                              DS__BLACK);
        /* The marks are named in the figure's legend (basins_legend), not over the data. */
        for (size_t q = 0; q < bp->nmarks && st == DS_OK; q++) {
            double mx[2] = {bp->marks[q], bp->marks[q]}, my[2] = {0.0, 1.0};
            st = ds__fig_line_clipped(fig, 2, mx, my, MARK_COLOURS[q], (int)(2 + q % 2));
        }
    }
    free(v);
    free(x);
    free(y);
    return st;
}

ds_status ds_plot_basins(const char *path, const ds_basin_plot *bp) {
    if (!path || !bp || !bp->sigma_half || bp->nics == 0 || !(bp->xmax > 0.0) ||
        !isfinite(bp->xmax) || bp->nmarks > 4 || (bp->nmarks && (!bp->marks || !bp->mark_labels)))
        return DS_ERR_INVALID;
    for (size_t q = 0; q < bp->nmarks; q++)
        if (!isfinite(bp->marks[q]) || !bp->mark_labels[q])
            return DS_ERR_INVALID;
    ds__fig *fig = NULL;
    int w, h, stack;
    two_panel_size(path, bp->width, bp->height, &w, &h, &stack);
    ds_status st = ds__fig_open(&fig, path, w, h, stack ? 1 : 2, stack ? 2 : 1);
    if (st != DS_OK)
        return st;
    st = basins_legend(fig, bp);
    if (st == DS_OK)
        st = ecdf_panel(fig, bp);
    if (st == DS_OK)
        st = ds__fig_probability_panel(fig, bp->curves, bp->ncurves, NULL, bp->title);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return st;
    }
    return ds__fig_close(fig, 1);
}

/* ---------------------------------------------------------------- Fig. 2d: the (a, sigma) plane */

/* Basin stability p in [0, 1] as a light sequential blue (white to the mid blue of ColorBrewer's
 * "Blues"), readable under black text and lines and the same for every kind of colour vision. */
static ds__colour shade(double p) {
    const double lo[3] = {247, 251, 255}, hi[3] = {90, 160, 210};
    double t = isfinite(p) ? fmin(1.0, fmax(0.0, p)) : 0.0;
    if (!isfinite(p))
        return (ds__colour){230, 230, 230}; /* no runs: grey */
    return (ds__colour){(unsigned char)(lo[0] + t * (hi[0] - lo[0]) + 0.5),
                        (unsigned char)(lo[1] + t * (hi[1] - lo[1]) + 0.5),
                        (unsigned char)(lo[2] + t * (hi[2] - lo[2]) + 0.5)};
}

/* The cells, each grown by a pixel (px, py in world units) so that neighbours hide the seams. */
static ds_status plane_cells(ds__fig *fig, const ds_basin_plane_plot *bp, const double *ea,
                             const double *es, double px, double py) {
    ds_status st = DS_OK;
    for (size_t i = 0; i < bp->nsigma && st == DS_OK; i++)
        for (size_t k = 0; k < bp->na && st == DS_OK; k++) {
            double x0 = ea[k] - (k ? px : 0), x1 = ea[k + 1], y0 = es[i] - (i ? py : 0),
                   y1 = es[i + 1];
            double x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
            st = ds__fig_fill(fig, 4, x, y, shade(bp->p[i * bp->na + k]));
        }
    return st;
}

/* The level-1/2 line of p between the grid points (marching squares, linear along each edge of
 * a square of four points; a square with a NaN corner is skipped). */
static ds_status plane_contour(ds__fig *fig, const ds_basin_plane_plot *bp) {
    ds_status st = DS_OK;
    const size_t na = bp->na;
    for (size_t i = 0; i + 1 < bp->nsigma && st == DS_OK; i++)
        for (size_t k = 0; k + 1 < na && st == DS_OK; k++) {
            /* corners counter-clockwise from (k, i) */
            const size_t ck[4] = {k, k + 1, k + 1, k}, ci[4] = {i, i, i + 1, i + 1};
            double v[4], x[4], y[4];
            size_t m = 0;
            for (int c = 0; c < 4; c++)
                v[c] = bp->p[ci[c] * na + ck[c]] - 0.5;
            if (!isfinite(v[0] + v[1] + v[2] + v[3]))
                continue;
            for (int e = 0; e < 4; e++) {
                int f = (e + 1) % 4;
                if ((v[e] < 0.0) == (v[f] < 0.0))
                    continue;
                double t = v[e] / (v[e] - v[f]);
                x[m] = bp->a[ck[e]] + t * (bp->a[ck[f]] - bp->a[ck[e]]);
                y[m++] = bp->sigma[ci[e]] + t * (bp->sigma[ci[f]] - bp->sigma[ci[e]]);
            }
            for (size_t s = 0; s + 1 < m && st == DS_OK; s += 2)
                st = ds__fig_line(fig, 2, x + s, y + s, DS__BLACK, 0);
        }
    return st;
}

/* The mean-field curves (at most 4), named in the figure's legend (plane_legend). */
/* Black in the dashed, dotted and dash-dotted styles (the level 1/2 is solid black), then grey
 * dashed: apart from the colours of the P(ring) curves. */
static const ds__colour MF_COLOURS[4] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {110, 110, 110}};
static const int MF_STYLES[4] = {1, 2, 3, 1};

static ds_status plane_mean_field(ds__fig *fig, const ds_basin_plane_plot *bp) {
    ds_status st = DS_OK;
    for (size_t c = 0; c < bp->nmean_field && st == DS_OK; c++) {
        const ds_plot_line *cv = &bp->mean_field[c];
        if (cv->n > 0) /* else a curve outside the plane */
            st = ds__fig_line_clipped(fig, cv->n, cv->x, cv->y, MF_COLOURS[c], MF_STYLES[c]);
    }
    return st;
}

/* Fig. 2d's legend: the map's colour key (swatches of P(ring) = 0, 1/2, 1 and of a cell without
 * runs), the mean-field curves of the left panel, then the P(ring) curves. */
static ds_status plane_legend(ds__fig *fig, const ds_basin_plane_plot *bp) {
    ds__legend_entry e[4 + 4 + 12];
    size_t n = 0;
    if (!bp->curves || bp->ncurves == 0 || bp->ncurves > 12)
        return DS_ERR_INVALID;
    e[n++] = (ds__legend_entry){DS__KEY_SWATCH, shade(0.0), "P(ring) = 0"};
    e[n++] = (ds__legend_entry){DS__KEY_SWATCH, shade(0.5), "1/2"};
    e[n++] = (ds__legend_entry){DS__KEY_SWATCH, shade(1.0), "1"};
    for (size_t q = 0; q < bp->na * bp->nsigma; q++)
        if (isnan(bp->p[q])) {
            e[n++] = (ds__legend_entry){DS__KEY_SWATCH, shade(NAN), "no runs"};
            break;
        }
    for (size_t c = 0; c < bp->nmean_field; c++)
        if (bp->mean_field[c].n > 0)
            e[n++] = (ds__legend_entry){(ds__key_kind)(DS__KEY_LINE + MF_STYLES[c]), MF_COLOURS[c],
                                        bp->mean_field[c].label};
    char labels[12][DS__PROB_LABEL]; /* copied by ds__fig_legend */
    for (size_t c = 0; c < bp->ncurves; c++)
        if (!bp->curves[c].label)
            return DS_ERR_INVALID;
    ds__fig_probability_labels(bp->curves, bp->ncurves, labels);
    for (size_t c = 0; c < bp->ncurves; c++)
        e[n++] = (ds__legend_entry){(ds__key_kind)(DS__KEY_LINE + c % 4), ds__colour_series(c),
                                    labels[c]};
    return ds__fig_legend(fig, n, e);
}

static ds_status check_plane(const char *path, const ds_basin_plane_plot *bp) {
    if (!path || !bp || bp->na < 2 || bp->nsigma < 2 || !bp->a || !bp->sigma || !bp->p ||
        bp->nmean_field > 4 || (bp->nmean_field && !bp->mean_field) || bp->na > 4096 ||
        bp->nsigma > 4096)
        return DS_ERR_INVALID;
    for (size_t k = 0; k < bp->na; k++)
        if (!isfinite(bp->a[k]) || (k && !(bp->a[k] > bp->a[k - 1])))
            return DS_ERR_INVALID;
    for (size_t i = 0; i < bp->nsigma; i++)
        if (!isfinite(bp->sigma[i]) || (i && !(bp->sigma[i] > bp->sigma[i - 1])))
            return DS_ERR_INVALID;
    for (size_t q = 0; q < bp->na * bp->nsigma; q++)
        if (!(isnan(bp->p[q]) || (bp->p[q] >= 0.0 && bp->p[q] <= 1.0)))
            return DS_ERR_INVALID;
    for (size_t c = 0; c < bp->nmean_field; c++) {
        const ds_plot_line *l = &bp->mean_field[c];
        if (!l->label || (l->n && (!l->x || !l->y)))
            return DS_ERR_INVALID;
        for (size_t q = 0; q < l->n; q++)
            if (!isfinite(l->x[q]) || !isfinite(l->y[q]))
                return DS_ERR_INVALID;
    }
    return DS_OK;
}

ds_status ds_plot_basin_plane(const char *path, const ds_basin_plane_plot *bp) {
    ds_status st = check_plane(path, bp);
    if (st != DS_OK)
        return st;
    double *ea = malloc((bp->na + 1) * sizeof *ea), *es = malloc((bp->nsigma + 1) * sizeof *es);
    ds__fig *fig = NULL;
    int w, h, stack;
    two_panel_size(path, bp->width, bp->height, &w, &h, &stack);
    double bw, bh, line;
    st = ea && es ? ds__fig_open(&fig, path, w, h, stack ? 1 : 2, stack ? 2 : 1) : DS_ERR_NOMEM;
    if (st == DS_OK)
        st = plane_legend(fig, bp);
    if (st == DS_OK)
        st = ds__fig_next_panel_size(fig, &bw, &bh, &line);
    if (st == DS_OK) {
        ds__fig_cell_edges(bp->na, bp->a, ea);
        ds__fig_cell_edges(bp->nsigma, bp->sigma, es);
        double sx = ea[bp->na] - ea[0], sy = es[bp->nsigma] - es[0];
        st = ds__fig_panel(fig, ea[0], ea[bp->na], es[0], es[bp->nsigma], "coupling a",
                           "#gs#d#gt#u", "P(ring) of all starts, 1/2 black", 0);
        if (st == DS_OK)
            st = plane_cells(fig, bp, ea, es, sx / bw, sy / bh);
        if (st == DS_OK)
            st = ds__fig_note_map(fig, ea[0], ea[bp->na], es[0], es[bp->nsigma]);
        if (st == DS_OK)
            st = plane_contour(fig, bp);
        if (st == DS_OK)
            st = plane_mean_field(fig, bp);
    }
    if (st == DS_OK)
        st = ds__fig_probability_panel(fig, bp->curves, bp->ncurves, NULL, bp->title);
    free(ea);
    free(es);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return st;
    }
    return ds__fig_close(fig, 1);
}
