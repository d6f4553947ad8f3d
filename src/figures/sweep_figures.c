/*
 * sweep_figures.c - the figures of a finished sweep (ds_sweep_draw_figures_sized): which ones
 * its axes call for (ds_sweep_figures_of, src/ensemble), each figure's size in both formats, Fig.
 * 2a and 2b of a sweep over sigma, and with several initial conditions Fig. 2c, from the data the
 * ensemble layer gives (its records, point summaries, per-start fits and P(ring) curves). Fig. 2d
 * and 2e, a plane of a and sigma or sizes N beside sigma: sweep_basin_figures.c; the sizes in
 * inches: figure_size.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_figures.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
            snprintf(labels[nc], 80, "all %llu starts",
                     (unsigned long long)ds_sweep_get_spec(sw)->ics);
        cv[nc] = (ds_probability_curve){labels[nc], n, x, p, lo, hi};
        nc++;
    }
    free(r);
    return nc;
}

/* The largest sigma of the first run of each of the first point's sigma values that finished
 * (0 if none): the left panel's range. */
static ds_status first_sigma_max(const ds_sweep *sw, uint64_t ls, double *xmax) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    const uint64_t rpp = s->ics * s->realizations;
    ds_run_record *runs = NULL;
    size_t nr = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    *xmax = 0.0;
    for (size_t q = 0; st == DS_OK && q < nr; q++)
        if ((uint64_t)runs[q].run % rpp == 0 && (uint64_t)runs[q].run / rpp < ls)
            *xmax = fmax(*xmax, runs[q].sigma);
    free(runs);
    return st;
}

static ds_status draw_basins(const char *path, int w, int h, const void *ctx) {
    ds_basin_plot bp = *(const ds_basin_plot *)ctx;
    bp.width = w;
    bp.height = h;
    return ds_plot_basins(path, &bp);
}

/* Fig. 2c of a sweep with several initial conditions into dir/fig2c.png, .svg and .pdf at size. */
static ds_status sweep_basins(const ds_sweep *sw, const char *dir, const ds_figure_size *size) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    const uint64_t ls = s->n_sigma ? s->n_sigma : 1;
    ds_ic_fit *f = NULL;
    size_t nf = 0, nics = 0;
    ds_status st = ds_sweep_ic_fits(sw, &f, &nf);
    double *buf = st == DS_OK ? malloc(16 * ls * sizeof *buf) : NULL;
    double *sh = st == DS_OK ? malloc((nf ? nf : 1) * sizeof *sh) : NULL;
    char labels[4][80];
    if (st == DS_OK && (!buf || !sh))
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
    if (st == DS_OK)
        st = first_sigma_max(sw, ls, &xmax);
    ds_probability_curve cv[4];
    size_t nc = st == DS_OK ? basin_curves(sw, f, nf, buf, (size_t)ls, labels, cv) : 0;
    ds_basin_plot bp = {.nics = nics,
                        .sigma_half = sh,
                        .xmax = xmax > 0.0 ? xmax : 1.0,
                        .nmarks = nmarks,
                        .marks = marks,
                        .mark_labels = mlabels,
                        .curves = cv,
                        .ncurves = nc,
                        .title = "P(ring | #gs) of single starts and over all of them"};
    if (st == DS_OK)
        st = ds__sweep_both_formats(dir, "fig2c", size, DS__TWO_PANEL_W(size),
                                    DS__TWO_PANEL_H(size), draw_basins, &bp);
    free(f);
    free(buf);
    free(sh);
    return st;
}

/* ---------------------------------------------------------------- Fig. 2a, 2b */

typedef struct {
    ds_sweep_plot sp;
    int which; /* 0: Fig. 2a, 1: Fig. 2b */
} sweep_ctx;

static ds_status draw_sweep(const char *path, int w, int h, const void *ctx) {
    const sweep_ctx *c = ctx;
    ds_sweep_plot sp = c->sp;
    sp.width = w;
    sp.height = h;
    return c->which ? ds_plot_sweep_probability(path, &sp) : ds_plot_sweep_distance(path, &sp);
}

/* Fig. 2a and 2b into dir/fig2a.png, .svg, .pdf, fig2b.png, .svg, .pdf at size, in the order
 * png a, png b, svg a, svg b, pdf a, pdf b. */
static ds_status sweep_sigma(const ds_sweep *sw, const char *dir, const ds_sweep_curve *curves,
                             size_t ncurves, const ds_figure_size *size) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    ds_run_record *runs = NULL;
    ds_point_summary *ps = NULL;
    size_t nr = 0, np = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds_point_summaries(runs, nr, &ps, &np);
    if (st == DS_OK && mkdir(dir, 0777) != 0 && errno != EEXIST)
        st = DS_ERR_IO;
    sweep_ctx c = {.sp = {.runs = runs,
                          .nruns = nr,
                          .points = ps,
                          .npoints = np,
                          .curves = curves,
                          .ncurves = ncurves,
                          .a = s->coupling[0],
                          .n = (size_t)s->agents[0],
                          .mu = s->mu[0]}};
    const char *ext[3] = {"png", "svg", "pdf"};
    size_t plen = strlen(dir) + 16;
    char *path = malloc(plen);
    if (st == DS_OK && !path)
        st = DS_ERR_NOMEM;
    for (int e = 0; st == DS_OK && e < 6; e++) {
        int w, h;
        c.which = e % 2;
        snprintf(path, plen, "%s/fig2%c.%s", dir, c.which ? 'b' : 'a', ext[e / 2]);
        if ((st = ds__figure_dims(size, ext[e / 2], 900, 650, &w, &h)) == DS_OK)
            st = draw_sweep(path, w, h, &c);
    }
    free(path);
    free(runs);
    free(ps);
    return st;
}

/* ---------------------------------------------------------------- the figures of a sweep */

ds_status ds_sweep_draw_figures(const ds_sweep *sw, const char *dir, const ds_sweep_curve *curves,
                                size_t ncurves) {
    return ds_sweep_draw_figures_sized(sw, dir, curves, ncurves, NULL);
}

ds_status ds_sweep_draw_figures_sized(const ds_sweep *sw, const char *dir,
                                      const ds_sweep_curve *curves, size_t ncurves,
                                      const ds_figure_size *size) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    ds_sweep_figures which = ds_sweep_figures_of(s);
    const char *ext[2] = {"png", "pdf"};
    int w[2], h[2];
    if (which == DS_FIGURES_NONE)
        return DS_ERR_INVALID;
    for (int e = 0; e < 2; e++) /* refused before anything is drawn: each figure's aspect */
        if (ds__figure_dims(size, ext[e], 900, 650, &w[e], &h[e]) != DS_OK ||
            ds__figure_dims(size, ext[e], DS__TWO_PANEL_W(size), DS__TWO_PANEL_H(size), &w[e],
                            &h[e]) != DS_OK)
            return DS_ERR_INVALID;
    if (which != DS_FIGURES_SIGMA && mkdir(dir, 0777) != 0 && errno != EEXIST)
        return DS_ERR_IO;
    if (which == DS_FIGURES_PLANE)
        return ds__sweep_draw_plane(sw, dir, size);
    if (which == DS_FIGURES_SIZES)
        return ds__sweep_draw_sizes(sw, dir, size);
    ds_status st = sweep_sigma(sw, dir, curves, ncurves, size);
    if (st == DS_OK && s->ics > 1) /* the basins: Fig. 2c */
        st = sweep_basins(sw, dir, size);
    return st;
}
