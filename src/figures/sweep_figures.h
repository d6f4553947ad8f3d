/*
 * sweep_figures.h - what the files that draw a sweep's figures share (sweep_figures.c: which
 * figures, Fig. 2a, 2b, 2c; sweep_basin_figures.c: Fig. 2d and 2e; figure_size.c: the sizes).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_SWEEP_FIGURES_H
#define DS_SWEEP_FIGURES_H

#include "delayswarm_ensemble.h"
#include "delayswarm_figures.h"

/* A journal's single and double column (inches), the widths of a sweep's figures drawn without
 * a size. */
#define DS__SINGLE_COLUMN_IN 3.4
#define DS__DOUBLE_COLUMN_IN 7.0
/* The width and height of a figure of default size def_w x def_h written as a file of extension
 * ext ("png": pixels at DS_FIGURE_DPI; otherwise points) at size (ds_figure_size's rules; NULL:
 * at the journal's column, DS__DOUBLE_COLUMN_IN for a default as wide as DS__TWO_PANEL_SIDE_W,
 * else DS__SINGLE_COLUMN_IN, with the default's aspect).
 * DS_ERR_INVALID as ds_sweep_draw_figures_sized says (figure_size.c).
 */
ds_status ds__figure_dims(const ds_figure_size *size, const char *ext, int def_w, int def_h, int *w,
                          int *h);
/* The default size of Fig. 2c and 2d at size, for its aspect: 1500 x 650 side by side, 900 x
 * 1400 stacked (narrower than DS_PLOT_STACK_BELOW_IN). */
#define DS__TWO_PANEL_STACKED(size) ((size) != NULL && (size)->width_in < DS_PLOT_STACK_BELOW_IN)
#define DS__TWO_PANEL_SIDE_W 1500
#define DS__TWO_PANEL_W(size) (DS__TWO_PANEL_STACKED(size) ? 900 : DS__TWO_PANEL_SIDE_W)
#define DS__TWO_PANEL_H(size) (DS__TWO_PANEL_STACKED(size) ? 1400 : 650)
/* A figure's three files, dir/NAME.png, dir/NAME.svg then dir/NAME.pdf, through draw(path, width,
 * height, ctx) at size (NULL: its journal column, ds__figure_dims). */
ds_status ds__sweep_both_formats(const char *dir, const char *name, const ds_figure_size *size,
                                 int def_w, int def_h,
                                 ds_status (*draw)(const char *, int, int, const void *),
                                 const void *ctx);
/* Fig. 2d (a and sigma varied) and Fig. 2e (N and sigma varied) into dir/fig2d.png, .svg, .pdf
 * and dir/fig2e.png, .svg, .pdf at size (NULL: the default) (sweep_basin_figures.c); DS_ERR_INVALID
 * for an axis with repeated values. */
ds_status ds__sweep_draw_plane(const ds_sweep *sw, const char *dir, const ds_figure_size *size);
ds_status ds__sweep_draw_sizes(const ds_sweep *sw, const char *dir, const ds_figure_size *size);

#endif /* DS_SWEEP_FIGURES_H */
