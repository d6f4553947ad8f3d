/*
 * figures_analysis.c - the figures of the mean-field analysis, drawn through the ds__fig layer
 * (plot.h): the paper's bifurcation figure (ds_plot_bifurcation), the coloured map of
 * unstable-root counts with the curves over it (ds_plot_stability_map), and a mean-field run
 * (ds_plot_meanfield).
 *
 * plot.h has no filled rectangle, so the cells of the map (and the swatches of its legend) are
 * filled by a zigzag polyline whose rows are one pixel apart, narrower than the line width; the
 * rows overlap into a solid area in PNG, SVG and PDF alike.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Line styles of the curves: the paper's approximation solid and dark, the exact transform
 * dashed and lighter, one hue per kind of bifurcation. */
/* Okabe and Ito's colour-blind-safe hues; the exact transform's curves are also dashed (line
 * style 1), so that the figure reads in grey too. */
#define C_HOPF ((ds__colour){0, 114, 178})
#define C_HOPF_EXACT ((ds__colour){86, 180, 233})
#define C_PITCH ((ds__colour){213, 94, 0})
#define C_PITCH_EXACT ((ds__colour){230, 159, 0})
#define C_GLOBAL ((ds__colour){0, 158, 115})
#define C_GLOBAL_EXACT ((ds__colour){204, 121, 167})
#define C_ZFH DS__BLACK
#define C_ZFH_EXACT ((ds__colour){86, 180, 233})
#define C_LIGHT ((ds__colour){170, 170, 170})

#define BIF_PANEL_W 680
#define BIF_PANEL_H 640
#define BIF_LEGEND_H 300
/* The narrowest panel (inches on paper) before the panels wrap to more rows. */
#define BIF_MIN_PANEL_IN 1.6
/* The narrowest panel, in character heights, that keeps the normal text size. */
#define BIF_TEXT_COLS 18.0
/* The lowest height over width of a figure given only its width. */
#define BIF_MIN_ASPECT 0.45
#define MAP_W 760
#define MAP_H 640
#define MF_W 1100
#define MF_H 520
/* Legend rows, in text line heights. */
#define LEG_ROW 1.45
/* Most of a panel's height kept free of data at the top for the legend. */
#define BIF_BAND 0.30
/* Most points of a polyline drawn for a mean-field run (longer runs are thinned). */
#define MF_MAX_POINTS 200000

static const char *const MU_LABEL = "#gm#d#gt#u  (= #gt#d0#u)";
/* The plane of a law other than the Gaussian: its shift family, located by its mean. */
static const char *const MEAN_LABEL = "#gm#d#gt#u  (= E[#gt])";

static int gauss_plane(const ds_bifurcation_params *bp) {
    return bp->delay.kind == DS_DELAY_TRUNC_GAUSS || bp->delay.kind == DS_DELAY_FIXED;
}

/* ---------------------------------------------------------------- helpers */

/* The current panel's window and its size in pixels, to place things in pixels. */
typedef struct {
    double x0, x1, y0, y1; /* window */
    double w, h, line;     /* box in pixels, text line height in pixels */
} panel_geom;

/* Fills the rectangle [x0, x1] x [y0, y1] (world) with c: a zigzag of horizontal rows half a
 * pixel apart (antialiased rows one pixel apart leave faint stripes). The stroke reaches half a
 * line width (under a pixel) beyond the rectangle; neighbouring cells drawn later cover it. */
static ds_status fill_rect(ds__fig *fig, const panel_geom *g, double x0, double x1, double y0,
                           double y1, ds__colour c) {
    const double px = (g->x1 - g->x0) / g->w, py = (g->y1 - g->y0) / g->h;
    double ix0 = x0 + 0.5 * px, ix1 = x1 - 0.5 * px, iy0 = y0 + 0.5 * py, iy1 = y1 - 0.5 * py;
    double *buf = NULL;
    ds_status st = DS_OK;
    if (ix1 < ix0)
        ix0 = ix1 = 0.5 * (x0 + x1);
    if (iy1 < iy0)
        iy0 = iy1 = 0.5 * (y0 + y1);
    size_t rows = (size_t)ceil((iy1 - iy0) / (0.5 * py)) + 1;
    buf = malloc(4 * rows * sizeof *buf);
    if (!buf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    double *xs = buf, *ys = buf + 2 * rows;
    for (size_t r = 0; r < rows; r++) {
        double y = rows > 1 ? iy0 + (iy1 - iy0) * (double)r / (double)(rows - 1) : iy0;
        int flip = r % 2;
        xs[2 * r] = flip ? ix1 : ix0;
        xs[2 * r + 1] = flip ? ix0 : ix1;
        ys[2 * r] = ys[2 * r + 1] = y;
    }
    st = ds__fig_line(fig, 2 * rows, xs, ys, c, 0);
cleanup:
    free(buf);
    return st;
}

static ds_status draw_curve(ds__fig *fig, const ds_curve *c, ds__colour col, int dashed, double *xs,
                            double *ys) {
    for (size_t q = 0; q < c->count; q++) {
        xs[q] = c->pts[q].a;
        ys[q] = c->pts[q].mu;
    }
    return ds__fig_line_clipped(fig, c->count, xs, ys, col, dashed);
}

/* Scratch for the largest curve of the given bifurcations. */
static ds_status curve_scratch(const ds_bifurcation *const *b, size_t count, double **buf,
                               size_t *cap) {
    size_t most = 2;
    for (size_t i = 0; i < count; i++)
        for (size_t k = 0; k < ds_bifurcation_curve_count(b[i]); k++)
            if (ds_bifurcation_curve(b[i], k)->count > most)
                most = ds_bifurcation_curve(b[i], k)->count;
    *buf = malloc(2 * most * sizeof **buf);
    *cap = most;
    return *buf ? DS_OK : DS_ERR_NOMEM;
}

static int size_ok(int w, int h) {
    return w >= 0 && h >= 0 && w <= DS__FIG_MAX_SIZE && h <= DS__FIG_MAX_SIZE;
}

/* ---------------------------------------------------------------- bifurcation figure */

/* Draws every curve of b of the kinds in kinds[] with the given styles. */
static ds_status draw_kinds(ds__fig *fig, const ds_bifurcation *b, ds_curve_kind kind,
                            ds__colour col, int dashed, double *xs, double *ys) {
    ds_status st = DS_OK;
    for (size_t k = 0; k < ds_bifurcation_curve_count(b) && st == DS_OK; k++) {
        const ds_curve *c = ds_bifurcation_curve(b, k);
        if (c->kind == kind)
            st = draw_curve(fig, c, col, dashed, xs, ys);
    }
    return st;
}

static ds_status zfh_marks(ds__fig *fig, const ds_bifurcation *b, const ds_bifurcation_params *bp,
                           double xmax, double ymax, double dot) {
    ds_zfh za, ze;
    ds_status st = DS_OK;
    /* The approximation's points large and black, the exact ones smaller on top of them: where
     * both coincide (sigma = 0, and within a dot at small sigma) each stays visible, a blue centre
     * in a black ring. */
    if (ds_zfh_approx(bp->sigma, &za) == DS_OK)
        for (int k = 0; k < za.count && st == DS_OK; k++)
            if (za.a[k] <= xmax && za.mu[k] <= ymax)
                st = ds__fig_points(fig, 1, &za.a[k], &za.mu[k], C_ZFH, dot * 1.5);
    if (st == DS_OK && ds_bifurcation_zfh(b, &ze) == DS_OK) /* the Gaussian's, or the law's */
        for (int k = 0; k < ze.count && st == DS_OK; k++)
            if (ze.a[k] <= xmax && ze.mu[k] <= ymax)
                st = ds__fig_points(fig, 1, &ze.a[k], &ze.mu[k], C_ZFH_EXACT, dot * 0.75);
    return st;
}

/* The figure's legend, in the band below the panels: the paper's approximation (solid) and the
 * exact transform (dashed) of each kind of bifurcation, and the ZFH points. */
static ds_status bif_legend(ds__fig *fig) {
    const ds__legend_entry e[] = {
        {DS__KEY_LINE, C_HOPF, "Hopf, Gaussian approx."},
        {DS__KEY_DASHED, C_HOPF_EXACT, "Hopf, exact"},
        {DS__KEY_LINE, C_PITCH, "pitchfork a#gm#d#gt#u = 1"},
        {DS__KEY_DASHED, C_PITCH_EXACT, "pitchfork aE[#gt] = 1"},
        {DS__KEY_LINE, C_GLOBAL, "global a(#gm#d#gt#u²+#gs#d#gt#u²) = 2"},
        {DS__KEY_DASHED, C_GLOBAL_EXACT, "global aE[#gt²] = 2"},
        {DS__KEY_DISC, C_ZFH, "ZFH (a#d±#u, 1/a#d±#u)"},
        {DS__KEY_DISC, C_ZFH_EXACT, "ZFH, exact"},
    };
    return ds__fig_legend(fig, sizeof e / sizeof e[0], e);
}

/* Where panel b's curves and ZFH points end along a (the paper's "change of scale in the
 * abscissae"), at most its box. */
static double bif_xmax(const ds_bifurcation *b) {
    ds_bifurcation_params bp;
    double amax, mumax, xmax = 0.0;
    ds_zfh z;
    ds_bifurcation_get_params(b, &bp);
    ds_bifurcation_box(b, &amax, &mumax);
    for (size_t k = 0; k < ds_bifurcation_curve_count(b); k++) {
        const ds_curve *c = ds_bifurcation_curve(b, k);
        for (size_t q = 0; q < c->count; q++)
            xmax = fmax(xmax, c->pts[q].a);
    }
    if (ds_zfh_approx(bp.sigma, &z) == DS_OK)
        for (int k = 0; k < z.count; k++)
            if (z.a[k] <= amax)
                xmax = fmax(xmax, z.a[k]);
    if (!(xmax > 0.0))
        xmax = amax;
    return fmin(amax, 1.02 * xmax);
}

/* Panel i of the bifurcation figure: its title, curves and ZFH points on [0, xmax] x [0, mu_max],
 * xmax the end of the abscissa shared by the panels of sigma > 0 (shared) or, for the
 * deterministic panel, its own; xs, ys scratch. */
static ds_status bif_panel(ds__fig *fig, const ds_bifurcation *b, size_t i, double shared,
                           double *xs, double *ys) {
    ds_bifurcation_params bp;
    double amax, mumax, xmax;
    panel_geom g;
    char title[96];
    ds_bifurcation_get_params(b, &bp);
    ds_bifurcation_box(b, &amax, &mumax);
    xmax = gauss_plane(&bp) && bp.sigma == 0.0 ? bif_xmax(b) : shared;
    if (!gauss_plane(&bp))
        snprintf(title, sizeof title, "(%c)  %s law, sd #gt = %.3g", (int)('a' + i % 26),
                 ds_delay_kind_name(bp.delay.kind), sqrt(ds_delay_dist_variance(&bp.delay)));
    else if (bp.sigma == 0.0)
        snprintf(title, sizeof title, "(%c)  #gs#d#gt#u = 0", (int)('a' + i % 26));
    else
        snprintf(title, sizeof title, "(%c)  #gs#d#gt#u = %g", (int)('a' + i % 26), bp.sigma);
    ds_status st = ds__fig_next_panel_size(fig, &g.w, &g.h, &g.line);
    g.x0 = 0.0;
    g.x1 = xmax;
    g.y0 = 0.0;
    g.y1 = mumax;
    if (st == DS_OK)
        st = ds__fig_panel(fig, g.x0, g.x1, g.y0, g.y1, "coupling a",
                           gauss_plane(&bp) ? MU_LABEL : MEAN_LABEL, title, 0);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_GLOBAL_APPROX, C_GLOBAL, 0, xs, ys);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_GLOBAL, C_GLOBAL_EXACT, 1, xs, ys);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_PITCHFORK_APPROX, C_PITCH, 0, xs, ys);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_PITCHFORK, C_PITCH_EXACT, 1, xs, ys);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_HOPF, C_HOPF, 0, xs, ys);
    if (st == DS_OK)
        st = draw_kinds(fig, b, DS_CURVE_HOPF_EXACT, C_HOPF_EXACT, 1, xs, ys);
    double dot = fmax(6.0, 0.018 * fmin(g.w, g.h));
    if (st == DS_OK)
        st = zfh_marks(fig, b, &bp, xmax, mumax, dot);
    if (st == DS_OK && bp.sigma >= 1.0)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5,
                          "no Hopf curves (Gaussian approx.) for #gs#d#gt#u ≥ 1", DS__BLACK);
    return st;
}

ds_status ds_plot_bifurcation(const char *path, const ds_bifurcation *const *panels, size_t count,
                              int width, int height) {
    ds__fig *fig = NULL;
    double *buf = NULL;
    size_t cap = 0;
    ds_status st = DS_OK;
    if (!path || !panels || count == 0 || count > DS__FIG_MAX_PANELS || !size_ok(width, height)) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    for (size_t i = 0; i < count; i++)
        if (!panels[i]) {
            st = DS_ERR_INVALID;
            goto cleanup;
        }
    /* Side by side as in the paper, the legend below them; beyond four panels a second row
     * starts. A width given that leaves a panel narrower than BIF_MIN_PANEL_IN halves the
     * columns (four panels in a single column's width: 2 x 2) so that the text keeps its size. */
    int cols = count <= 4 ? (int)count : (int)ceil(sqrt((double)count));
    while (width > 0 && cols > 1 && ds__fig_width_in(path, width) / cols < BIF_MIN_PANEL_IN)
        cols = (cols + 1) / 2;
    int rows = ((int)count + cols - 1) / cols;
    /* One or two columns are too narrow for the legend's eight entries in two rows: room for
     * four rows below them. A width without a height keeps the default's aspect, but at least
     * BIF_MIN_ASPECT (a row of four panels at a journal's width: room for its legend). */
    const int def_w = BIF_PANEL_W * cols,
              def_h = BIF_PANEL_H * rows + (cols <= 2 ? BIF_LEGEND_H : 0);
    if (height == 0)
        height = width == 0
                     ? def_h
                     : (int)((double)width * fmax(BIF_MIN_ASPECT, (double)def_h / def_w) + 0.5);
    if (width == 0)
        width = def_w;
    st = curve_scratch(panels, count, &buf, &cap);
    if (st == DS_OK)
        st = ds__fig_open(&fig, path, width, height, cols, rows);
    /* Its panels keep the normal text down to 18 character heights across (two panels of 1.7 in
     * in a single column). */
    if (st == DS_OK)
        st = ds__fig_text_room(fig, BIF_TEXT_COLS);
    if (st == DS_OK)
        st = bif_legend(fig);
    /* Panels of sigma > 0 share their abscissa, so that the laws can be compared by eye; the
     * deterministic panel (sigma = 0) keeps its own. */
    double shared = 0.0;
    for (size_t i = 0; i < count; i++) {
        ds_bifurcation_params bp;
        ds_bifurcation_get_params(panels[i], &bp);
        if (!(gauss_plane(&bp) && bp.sigma == 0.0))
            shared = fmax(shared, bif_xmax(panels[i]));
    }
    double *xs = buf, *ys = buf + cap;
    for (size_t i = 0; i < count && st == DS_OK; i++)
        st = bif_panel(fig, panels[i], i, shared, xs, ys);
    if (st == DS_OK) {
        st = ds__fig_close(fig, 1);
        fig = NULL;
    }
cleanup:
    (void)ds__fig_close(fig, 0);
    free(buf);
    return st;
}

/* ---------------------------------------------------------------- stability map */

/* Colours of 0, 1, ..., 7+ unstable roots: a light sequential scale without blue or red, so
 * that the curves drawn over it stand out. */
static const ds__colour MAP_COLOURS[] = {{255, 255, 255}, {222, 222, 222}, {254, 227, 130},
                                         {250, 190, 90},  {235, 150, 95},  {205, 160, 200},
                                         {165, 125, 190}, {125, 95, 160}};
#define MAP_NCOL ((int)(sizeof MAP_COLOURS / sizeof MAP_COLOURS[0]))

/* Blurs v (nx * ny, row iy at iy * nx) in place with the binomial kernel [1 2 1] / 4 along both
 * axes, ends clamped; tmp holds nx * ny values. */
static void blur121(double *v, double *tmp, size_t nx, size_t ny) {
    for (size_t iy = 0; iy < ny; iy++)
        for (size_t ix = 0; ix < nx; ix++) {
            const double *r = v + iy * nx;
            tmp[iy * nx + ix] = 0.25 * r[ix > 0 ? ix - 1 : 0] + 0.5 * r[ix] +
                                0.25 * r[ix + 1 < nx ? ix + 1 : nx - 1];
        }
    for (size_t iy = 0; iy < ny; iy++)
        for (size_t ix = 0; ix < nx; ix++)
            v[iy * nx + ix] = 0.25 * tmp[(iy > 0 ? iy - 1 : 0) * nx + ix] +
                              0.5 * tmp[iy * nx + ix] +
                              0.25 * tmp[(iy + 1 < ny ? iy + 1 : ny - 1) * nx + ix];
}

/* The map as nested regions: for each count c, the set where at least c roots are unstable is
 * the half-level of its indicator, smoothed by two binomial passes so that its boundary is a
 * smooth curve through the cell midpoints instead of the grid's staircase; the regions are
 * painted in ascending c over the white of 0. A jump of two roots at once (a Hopf pair) moves two
 * indicators together, so no sliver of the count in between appears. */
static ds_status map_regions(ds__fig *fig, const ds_stability_map_plot *p) {
    const size_t na = p->na, nm = p->nmu, n = na * nm;
    double *z = malloc(2 * n * sizeof *z);
    /* Two regions, the second never reached: with one, PLplot's colour index is 0 / 0. */
    const double levels[3] = {0.5, 1.5, 2.5};
    ds_status st = DS_OK;
    if (!z)
        return DS_ERR_NOMEM;
    for (int c = 1; c < MAP_NCOL && st == DS_OK; c++) {
        size_t any = 0;
        for (size_t q = 0; q < n; q++) {
            z[q] = p->unstable[q] >= c ? 1.0 : 0.0;
            any += p->unstable[q] >= c;
        }
        if (any == 0)
            break;
        blur121(z, z + n, na, nm);
        blur121(z, z + n, na, nm);
        const ds__colour two[2] = {MAP_COLOURS[c], MAP_COLOURS[c]};
        st = ds__fig_shades(fig, na, nm, p->a, p->mu, z, 2, levels, two);
    }
    free(z);
    return st;
}

static ds_status check_map(const char *path, const ds_stability_map_plot *p) {
    if (!path || !p || p->na == 0 || p->nmu == 0 || !p->a || !p->mu || !p->unstable ||
        p->na > 100000 || p->nmu > 100000 || !size_ok(p->width, p->height) || !isfinite(p->sigma))
        return DS_ERR_INVALID;
    for (size_t k = 0; k < p->na; k++)
        if (!isfinite(p->a[k]) || (k > 0 && !(p->a[k] > p->a[k - 1])))
            return DS_ERR_INVALID;
    for (size_t i = 0; i < p->nmu; i++)
        if (!isfinite(p->mu[i]) || (i > 0 && !(p->mu[i] > p->mu[i - 1])))
            return DS_ERR_INVALID;
    for (size_t q = 0; q < p->na * p->nmu; q++)
        if (p->unstable[q] < 0)
            return DS_ERR_INVALID;
    return DS_OK;
}

/* The map's legend, in the band below it: the colours of the counts that occur, the curves. */
static ds_status map_legend(ds__fig *fig, const int *present, int curves) {
    static const char *const labels[MAP_NCOL] = {
        "0 unstable roots", "1", "2", "3", "4", "5", "6", "≥7"};
    ds__legend_entry e[MAP_NCOL + 2];
    size_t n = 0;
    for (int c = 0; c < MAP_NCOL; c++)
        if (present[c])
            e[n++] = (ds__legend_entry){DS__KEY_SWATCH, MAP_COLOURS[c], labels[c]};
    if (n > 0 && !present[0]) /* the first swatch says what the numbers count */
        for (int c = 0; c < MAP_NCOL; c++)
            if (present[c]) {
                static const char *const first[MAP_NCOL] = {
                    "0 unstable roots", "1 unstable root",  "2 unstable roots",
                    "3 unstable roots", "4 unstable roots", "5 unstable roots",
                    "6 unstable roots", "≥7 unstable roots"};
                e[0].label = first[c];
                break;
            }
    if (curves) {
        e[n++] = (ds__legend_entry){DS__KEY_LINE, C_HOPF, "Hopf, exact transform"};
        e[n++] = (ds__legend_entry){DS__KEY_DASHED, C_PITCH, "pitchfork aE[#gt] = 1"};
    }
    return ds__fig_legend(fig, n, e);
}

ds_status ds_plot_stability_map(const char *path, const ds_stability_map_plot *plot) {
    ds__fig *fig = NULL;
    double *ea = NULL, *em = NULL, *buf = NULL;
    size_t cap = 0;
    int present[MAP_NCOL] = {0};
    panel_geom g;
    char title[96];
    ds_status st = check_map(path, plot);
    if (st != DS_OK)
        goto cleanup;
    const size_t na = plot->na, nm = plot->nmu;
    ea = malloc((na + 1) * sizeof *ea);
    em = malloc((nm + 1) * sizeof *em);
    if (!ea || !em) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    ds__fig_cell_edges(na, plot->a, ea);
    ds__fig_cell_edges(nm, plot->mu, em);
    for (size_t q = 0; q < na * nm; q++)
        present[plot->unstable[q] < MAP_NCOL ? plot->unstable[q] : MAP_NCOL - 1] = 1;
    if (plot->bif)
        st = curve_scratch(&plot->bif, 1, &buf, &cap);
    if (st == DS_OK)
        st = ds__fig_open(&fig, path, plot->width ? plot->width : MAP_W,
                          plot->height ? plot->height : MAP_H, 1, 1);
    if (st == DS_OK)
        st = map_legend(fig, present, plot->bif != NULL);
    if (st == DS_OK)
        st = ds__fig_next_panel_size(fig, &g.w, &g.h, &g.line);
    if (st != DS_OK)
        goto cleanup;
    /* A grid of at least 2 x 2 values: regions of equal counts bounded by the contours at the
     * half-integers between them (the grid's resolution shows only in how finely the
     * boundaries bend), over the grid's own range. A single row or column: cells. */
    const int smooth = na >= 2 && nm >= 2;
    g.x0 = smooth ? plot->a[0] : ea[0];
    g.x1 = smooth ? plot->a[na - 1] : ea[na];
    g.y0 = smooth ? plot->mu[0] : em[0];
    g.y1 = smooth ? plot->mu[nm - 1] : em[nm];
    snprintf(title, sizeof title, "Unstable roots of D(#gl),  #gs#d#gt#u = %g", plot->sigma);
    st = ds__fig_panel(fig, g.x0, g.x1, g.y0, g.y1, "coupling a", MU_LABEL, title, 0);
    if (smooth && st == DS_OK)
        st = map_regions(fig, plot);
    /* Runs of equal counts along each row of cells, each filled at once. */
    for (size_t i = 0; !smooth && i < nm && st == DS_OK; i++) {
        size_t k = 0;
        while (k < na && st == DS_OK) {
            int c = plot->unstable[i * na + k];
            size_t e = k + 1;
            while (e < na && plot->unstable[i * na + e] == c)
                e++;
            st = fill_rect(fig, &g, ea[k], ea[e], em[i], em[i + 1],
                           MAP_COLOURS[c < MAP_NCOL ? c : MAP_NCOL - 1]);
            k = e;
        }
    }
    if (plot->bif) {
        double *xs = buf, *ys = buf + cap;
        if (st == DS_OK)
            st = draw_kinds(fig, plot->bif, DS_CURVE_HOPF_EXACT, C_HOPF, 0, xs, ys);
        if (st == DS_OK)
            st = draw_kinds(fig, plot->bif, DS_CURVE_PITCHFORK, C_PITCH, 1, xs, ys);
    }
    if (st == DS_OK) {
        st = ds__fig_close(fig, 1);
        fig = NULL;
    }
cleanup:
    (void)ds__fig_close(fig, 0);
    free(ea);
    free(em);
    free(buf);
    return st;
}

/* ---------------------------------------------------------------- mean-field run */

/* The closed-form speed of the state the run ended in (translating: sqrt(1 - a E[tau]);
 * rotating: r W of the closed-form state nearest the measured frequency), NaN if none. */
static double closed_speed(const ds_meanfield_params *p, const ds_meanfield_summary *sm) {
    if (sm->state == DS_STATE_TRANSLATING)
        return ds_meanfield_translating_speed(p->a, &p->delay);
    if (sm->state != DS_STATE_ROTATING)
        return NAN;
    double W[8], r[8], best = NAN, gap = HUGE_VAL;
    size_t n = 0;
    if (ds_meanfield_rotating_states(p->a, &p->delay, 8, W, r, &n) != DS_OK)
        return NAN;
    for (size_t k = 0; k < n; k++)
        if (fabs(W[k] - fabs(sm->frequency)) < gap) {
            gap = fabs(W[k] - fabs(sm->frequency));
            best = W[k] * r[k];
        }
    return best;
}

static const char *state_word(ds_state s) {
    return s == DS_STATE_UNCLASSIFIED ? "unclassified" : ds_state_name(s);
}

/* The mean-field run thinned to at most MF_MAX_POINTS samples (always ending on the last one),
 * cut at the first non-finite sample (a diverged run: draw what is finite), with its extent. */
typedef struct {
    double *xs, *ys, *ts, *vs; /* position, time, speed; one malloc'ed block at xs */
    size_t cnt, cw;            /* samples kept; index of the first one in the window */
    double x0, x1, y0, y1, vmax;
} mf_series;

static void mf_put(mf_series *ms, const double *R, const double *V, size_t k, double dt) {
    ms->xs[ms->cnt] = R[2 * k];
    ms->ys[ms->cnt] = R[2 * k + 1];
    ms->ts[ms->cnt] = (double)k * dt;
    ms->vs[ms->cnt] = hypot(V[2 * k], V[2 * k + 1]);
    ms->cnt++;
}

static ds_status mf_series_make(const ds_meanfield *m, const ds_meanfield_summary *sm,
                                mf_series *ms) {
    const double *R, *V;
    size_t n = ds_meanfield_samples(m, &R, &V);
    double dt = ds_meanfield_dt(m);
    size_t stride = (n + MF_MAX_POINTS - 1) / MF_MAX_POINTS, np = (n - 1) / stride + 2;
    double *buf = malloc(4 * np * sizeof *buf);
    if (!buf)
        return DS_ERR_NOMEM;
    *ms = (mf_series){.xs = buf, .ys = buf + np, .ts = buf + 2 * np, .vs = buf + 3 * np};
    size_t kw = (size_t)ceil(sm->t1 / dt - 1e-9);
    for (size_t k = 0; k < n; k += stride) {
        if (ms->cw == 0 && k >= kw)
            ms->cw = ms->cnt;
        mf_put(ms, R, V, k, dt);
    }
    if ((n - 1) % stride != 0) /* always end on the last sample */
        mf_put(ms, R, V, n - 1, dt);
    ms->x0 = ms->y0 = HUGE_VAL;
    ms->x1 = ms->y1 = -HUGE_VAL;
    for (size_t q = 0; q < ms->cnt; q++) {
        if (!isfinite(ms->xs[q]) || !isfinite(ms->ys[q]) || !isfinite(ms->vs[q])) {
            ms->cnt = q;
            break;
        }
        ms->x0 = fmin(ms->x0, ms->xs[q]);
        ms->x1 = fmax(ms->x1, ms->xs[q]);
        ms->y0 = fmin(ms->y0, ms->ys[q]);
        ms->y1 = fmax(ms->y1, ms->ys[q]);
        ms->vmax = fmax(ms->vmax, ms->vs[q]);
    }
    if (ms->cnt < 2)
        return DS_ERR_STATE;
    if (ms->cw == 0 || ms->cw >= ms->cnt)
        ms->cw = ms->cnt - 1;
    return DS_OK;
}

/* Left panel: the path in the plane. The window has the box's shape, so that equal aspect fills
 * the box, and holds the square around the path below a band for the legend. */
static ds_status mf_path_panel(ds__fig *fig, const mf_series *ms, const ds_meanfield_params *p,
                               const ds_meanfield_summary *sm) {
    panel_geom g;
    char title[160], label[96];
    double span = fmax(fmax(ms->x1 - ms->x0, ms->y1 - ms->y0),
                       1e-6 * (1.0 + fmax(fabs(ms->x0), fabs(ms->y0))));
    double pad = 0.08 * span, cx = 0.5 * (ms->x0 + ms->x1), cy = 0.5 * (ms->y0 + ms->y1);
    double half = 0.5 * span + pad;
    ds_status st = ds__fig_next_panel_size(fig, &g.w, &g.h, &g.line);
    if (st != DS_OK)
        return st;
    double aspect = g.h / g.w;
    double ht = fmax(2.0 * half, 2.0 * half * aspect), wt = ht / aspect;
    g.x0 = cx - 0.5 * wt;
    g.x1 = cx + 0.5 * wt;
    g.y0 = cy - 0.5 * ht;
    g.y1 = g.y0 + ht;
    /* The law's mean and standard deviation (the Gaussian's own tau_0 and tau_1). */
    int gauss = p->delay.kind == DS_DELAY_TRUNC_GAUSS || p->delay.kind == DS_DELAY_FIXED;
    double m = gauss ? p->delay.mu : ds_delay_dist_mean(&p->delay);
    double sd = gauss ? p->delay.sigma : sqrt(ds_delay_dist_variance(&p->delay));
    snprintf(title, sizeof title, "R(t), a = %g, %s = %g, %s = %g: %s", p->a,
             gauss ? "#gm#d#gt#u" : "E[#gt]", m, gauss ? "#gs#d#gt#u" : "sd #gt", sd,
             state_word(sm->state));
    size_t cnt = ms->cnt, cw = ms->cw;
    st = ds__fig_panel(fig, g.x0, g.x1, g.y0, g.y1, "x", "y", title, 1);
    if (st == DS_OK)
        st = ds__fig_line(fig, cw + 1, ms->xs, ms->ys, C_LIGHT, 0);
    if (st == DS_OK)
        st = ds__fig_line(fig, cnt - cw, ms->xs + cw, ms->ys + cw, C_HOPF, 0);
    double dot = fmax(6.0, 0.016 * fmin(g.w, g.h));
    if (st == DS_OK)
        st = ds__fig_points(fig, 1, ms->xs, ms->ys, C_GLOBAL, dot);
    if (st == DS_OK)
        st = ds__fig_points(fig, 1, ms->xs + cnt - 1, ms->ys + cnt - 1, C_PITCH, dot);
    (void)label;
    return st;
}

/* Right panel: the speed against t, with the closed form of the final state. */
static ds_status mf_speed_panel(ds__fig *fig, const mf_series *ms, const ds_meanfield_params *p,
                                const ds_meanfield_summary *sm) {
    panel_geom g2;
    char label[96];
    double vc = closed_speed(p, sm), top = fmax(ms->vmax, isfinite(vc) ? vc : 0.0);
    if (!(top > 0.0))
        top = 1.0;
    ds_status st = ds__fig_next_panel_size(fig, &g2.w, &g2.h, &g2.line);
    g2.x0 = 0.0;
    g2.x1 = ms->ts[ms->cnt - 1] > 0.0 ? ms->ts[ms->cnt - 1] : 1.0;
    g2.y0 = 0.0;
    g2.y1 = 1.08 * top;
    if (st == DS_OK)
        st = ds__fig_panel(fig, g2.x0, g2.x1, g2.y0, g2.y1, "t", "|R'(t)|",
                           "speed of the mean field", 0);
    if (st == DS_OK)
        st = ds__fig_line(fig, ms->cnt, ms->ts, ms->vs, C_HOPF, 0);
    if (st == DS_OK && isfinite(vc)) {
        double lx[2] = {g2.x0, g2.x1}, ly[2] = {vc, vc};
        /* Black: vermillion is R(t_end)'s on the left (no colour with two meanings). */
        st = ds__fig_line(fig, 2, lx, ly, DS__BLACK, 1);
    }
    (void)label;
    return st;
}

ds_status ds_plot_meanfield(const char *path, const ds_meanfield *m, int width, int height) {
    ds__fig *fig = NULL;
    ds_meanfield_params p;
    ds_meanfield_summary sm;
    mf_series ms = {.xs = NULL};
    if (!path || !m || !size_ok(width, height))
        return DS_ERR_INVALID;
    ds_meanfield_get_params(m, &p);
    ds_status st = ds_meanfield_summarize(m, &sm);
    if (st == DS_OK) /* else too short to draw */
        st = mf_series_make(m, &sm, &ms);
    if (st == DS_OK)
        st = ds__fig_open(&fig, path, width ? width : MF_W, height ? height : MF_H, 2, 1);
    char window[96], closed[96];
    if (st == DS_OK) {
        double vc = closed_speed(&p, &sm);
        snprintf(window, sizeof window, "R(t), t ∈ [%g, %g]; |R'(t)|", sm.t1, sm.t2);
        snprintf(closed, sizeof closed, "closed form %s = %.5g",
                 sm.state == DS_STATE_ROTATING ? "r#gW" : "(1 - aE[#gt])#u1/2#d", vc);
        const ds__legend_entry e[] = {{DS__KEY_LINE, C_LIGHT, "transient"},
                                      {DS__KEY_LINE, C_HOPF, window},
                                      {DS__KEY_DISC, C_GLOBAL, "R(0)"},
                                      {DS__KEY_DISC, C_PITCH, "R(t#dend#u)"},
                                      {DS__KEY_DASHED, DS__BLACK, closed}};
        st = ds__fig_legend(fig, isfinite(vc) ? 5 : 4, e);
    }
    if (st == DS_OK)
        st = mf_path_panel(fig, &ms, &p, &sm);
    if (st == DS_OK)
        st = mf_speed_panel(fig, &ms, &p, &sm);
    if (st == DS_OK) {
        st = ds__fig_close(fig, 1);
        fig = NULL;
    }
    (void)ds__fig_close(fig, 0);
    free(ms.xs);
    return st;
}
