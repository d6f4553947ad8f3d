/*
 * figures_basins.c - Fig. 2c (ds_plot_basins): how the transition of Fig. 2 depends on the
 * start. Left, the empirical distribution function of the starts' own sigma_1/2 with labelled
 * marks; right, P(ring | sigma) of a few starts beside the basin stability over all of them.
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
        st = ds__fig_panel(fig, 0.0, x[k - 1], -0.02, 1.12, "#gs#d1/2#u of one initial condition",
                           "fraction of initial conditions",
                           "where each start's P(ring) crosses 1/2", 0);
        if (st == DS_OK)
            st = ds__fig_line(fig, k, x, y, ds__colour_series(2), 0);
        if (st == DS_OK && !m)
            st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5, "no start crosses 1/2",
                              DS__BLACK);
        for (size_t q = 0; q < bp->nmarks && st == DS_OK; q++) {
            double mx[2] = {bp->marks[q], bp->marks[q]}, my[2] = {0.0, 1.0};
            ds__colour c = ds__colour_series(q == 0 ? 0 : 1);
            st = ds__fig_line(fig, 2, mx, my, c, 1);
            if (st == DS_OK)
                st = ds__fig_text(fig, DS__COORD_WORLD, bp->marks[q], 1.02 + 0.05 * (double)(q % 2),
                                  0.5, bp->mark_labels[q], c);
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
    int w = bp->width > 0 ? bp->width : 1500, h = bp->height > 0 ? bp->height : 650;
    ds_status st = ds__fig_open(&fig, path, w, h, 2, 1);
    if (st != DS_OK)
        return st;
    st = ecdf_panel(fig, bp);
    if (st == DS_OK)
        st = ds__fig_probability_panel(fig, bp->curves, bp->ncurves, NULL, bp->title);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return st;
    }
    return ds__fig_close(fig, 1);
}
