/*
 * figure_size.c - a sweep's figures at a printed size (ds_figure_size; without one, the journal
 * column the page prints each at): the pixels of the PNG at DS_FIGURE_DPI and the points of the
 * SVG and PDF for a figure's default aspect, and the writing of one figure as its three files
 * (PNG, SVG, PDF).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

ds_status ds__figure_dims(const ds_figure_size *size, const char *ext, int def_w, int def_h, int *w,
                          int *h) {
    *w = *h = 0;
    /* No size: the journal's column the page prints the figure at, a double column for the
     * figures of two panels side by side (Fig. 2c, 2d), a single one for the others, at the
     * figure's default aspect. */
    const ds_figure_size own = {
        def_w >= DS__TWO_PANEL_SIDE_W ? DS__DOUBLE_COLUMN_IN : DS__SINGLE_COLUMN_IN, 0.0};
    if (size == NULL)
        size = &own;
    double w_in = size->width_in, h_in = size->height_in;
    if (!isfinite(w_in) || !isfinite(h_in) || !(w_in > 0.0) || h_in < 0.0 || def_w <= 0 ||
        def_h <= 0)
        return DS_ERR_INVALID;
    if (h_in == 0.0)
        h_in = w_in * (double)def_h / (double)def_w;
    double per_in = strcmp(ext, "png") == 0 ? DS_FIGURE_DPI : 72.0;
    double wd = w_in * per_in + 0.5, hd = h_in * per_in + 0.5;
    if (wd < 32.0 || hd < 32.0 || wd >= 16385.0 || hd >= 16385.0)
        return DS_ERR_INVALID;
    *w = (int)wd;
    *h = (int)hd;
    return DS_OK;
}

ds_status ds__sweep_both_formats(const char *dir, const char *name, const ds_figure_size *size,
                                 int def_w, int def_h,
                                 ds_status (*draw)(const char *, int, int, const void *),
                                 const void *ctx) {
    size_t len = strlen(dir) + strlen(name) + 8;
    char *path = malloc(len);
    ds_status st = path ? DS_OK : DS_ERR_NOMEM;
    const char *ext[3] = {"png", "svg", "pdf"};
    for (int e = 0; st == DS_OK && e < 3; e++) {
        int w, h;
        snprintf(path, len, "%s/%s.%s", dir, name, ext[e]);
        if ((st = ds__figure_dims(size, ext[e], def_w, def_h, &w, &h)) == DS_OK)
            st = draw(path, w, h, ctx);
    }
    free(path);
    return st;
}
