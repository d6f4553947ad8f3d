/*
 * plot_impl.h - the inside of the ds__fig layer (plot.h) shared by its files: the figure's state
 * and the guarded PLplot calls, the layout record and the text extents (plot_core.c), opening,
 * closing, axes and panels (plot.c), the drawing primitives (plot_draw.c) and the legend
 * (plot_legend.c). Only these files include PLplot's header.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_PLOT_IMPL_H
#define DS_PLOT_IMPL_H

#include "plot.h"

#include <plplot.h>

/* cmap0 slots: 0 is PLplot's background, 1 the colour PLplot draws boxes and labels in, and
 * DRAW is rewritten before every coloured primitive. */
enum { IDX_BG = 0, IDX_AXES = 1, IDX_DRAW = 15, NCOL0 = 16 };

/* Smaller pages leave PLplot no room for ticks and labels. */
#define FIG_MIN_SIZE 32
/* Polygon corners of a disc: round at the symbol sizes used, cheap for thousands of agents. */
#define DISC_SEGMENTS 16
/* Entries plgDevs may return; Debian's build has about 30. */
#define MAX_DEVICES 256
/* Resolution of PNG files and frames (pixels per inch), and the height of text on paper. */
#define PNG_DPI 300.0
#define TEXT_MM DS__FIG_TEXT_MM
/* Text is smaller where a panel is narrower than this many character heights (unless
 * ds__fig_text_room says otherwise), or lower. */
#define TEXT_MIN_COLS 22.0
#define TEXT_MIN_ROWS 16.0
/* Line widths in points (1/72 in) on paper, in every format. */
#define LINE_WIDTH 0.9
#define ARROW_WIDTH 0.6
#define AXES_WIDTH 0.5
/* Arrow head: length as a fraction of the drawn arrow, capped at a fraction of the figure size so
 * that long arrows keep a small head; half-angle of the head. */
#define ARROW_HEAD_FRACTION 0.3
#define ARROW_HEAD_MAX 0.015
#define ARROW_HEAD_ANGLE 0.45

/* Estimated width of a glyph and height of a line, in character heights (PLplot's plgchr
 * height), for the cairo drivers' sans-serif font; superscripts and subscripts are smaller and
 * raise the box. Measured once on rendered PNGs (tests/test_figures_layout.c checks the estimate
 * against the pixels of a rendered string). */
#define GLYPH_W 0.72
#define TEXT_ASCENT 0.62
#define TEXT_DESCENT 0.7
#define SCRIPT_EXTRA 0.45
#define SCRIPT_SCALE 0.75

struct ds__fig {
    PLINT strm; /* PLplot stream; -1 until made */
    int ended;  /* stream released by plend1 */
    int width, height;
    int nx, ny;       /* panels */
    int used;         /* panels started */
    ds_status failed; /* first PLplot failure (DS_ERR_EXTERNAL), DS_OK if none */
    char *path;       /* final name; NULL for RGB figures */
    char *tmp;        /* path + ".tmp" */
    int tmp_made;     /* tmp was created by us and may be removed */
    int vector;       /* SVG or PDF: width and height are points */
    double lw;        /* device line width units per point: 1 (vector), PNG_DPI / 72 (PNG) */
    double mm;        /* PLplot's millimetres per millimetre on paper */
    double text_mm;   /* the text's character height on paper, mm */
    unsigned char *rgb;
    /* Current panel: its window and pixels per world unit, for shapes that must look the same
     * whatever the panel's aspect (discs, arrow heads). */
    double wx0, wx1, wy0, wy1;
    double kx, ky;
    /* Page size in PLplot's millimetres, the frame of the current panel in page NDC, and the
     * fraction of the page's height below the panels kept for the legend. */
    double pw_mm, ph_mm;
    double vx0, vx1, vy0, vy1;
    double band;
    double text_scale; /* of ds__fig_text_scale, 1 by default */
    size_t nlegend;    /* entries of the legend, drawn by ds__fig_close */
    ds__legend_entry legend[DS__LEGEND_MAX];
    char *legend_text; /* the labels' copies, one block */
    int rec_figure;    /* index in the record, -1 when not recording */
    int check;         /* recorded for ds_figure_check_set's callback, checked when closed */
};

/* ---------------------------------------------------------------- plot_core.c */

/* A PLplot call of ours: body(fig, args) runs on fig's stream under the guard that turns
 * PLplot's exit into DS_ERR_EXTERNAL (and fig->failed), the caller's stream restored after. */
typedef ds_status (*ds__pl_body)(ds__fig *fig, const void *args);
ds_status ds__pl_guarded(ds__fig *fig, ds__pl_body body, const void *args);
/* The current stream collects PLplot's non-fatal errors instead of printing them. */
void ds__pl_error_buffers(void);
/* Colour c for the next primitive (cmap0 slot IDX_DRAW). */
void ds__pl_set_colour(ds__colour c);
/* Line style 0 solid, 1 dashed, 2 dotted, 3 dash-dotted at fig's scale. */
void ds__pl_set_style(const ds__fig *fig, int style);

/* The layout record (plot.h, ds__fig_record_set): a new item (NULL when not recording), a
 * text's or a box's, the figure opened, the vertices of a primitive, the text height set. */
ds__rec_item *ds__pl_rec_add(const ds__fig *fig, ds__rec_kind kind, int panel);
void ds__pl_rec_text(const ds__fig *fig, int panel, ds__box box, const char *text);
void ds__pl_rec_box(const ds__fig *fig, ds__rec_kind kind, int panel, ds__box box);
void ds__pl_rec_figure_open(ds__fig *fig, int width, int height, const char *name);
void ds__pl_rec_vertices(const ds__fig *fig, ds__rec_kind kind, size_t n, const double *x,
                         const double *y);
void ds__pl_rec_text_mm(const ds__fig *fig);
/* The figure closing with status st (kept or not): checked and its callback called, for a
 * figure recorded for ds_figure_check_set. */
void ds__pl_rec_figure_close(const ds__fig *fig, ds_status st, int keep);
/* The line style, disc size and colour of the primitive ds__pl_rec_vertices recorded last, if
 * any, and whether it is an error bar or an arrow (decor) rather than a curve. */
void ds__pl_rec_look(int style, double size, ds__colour c, int decor);
/* World x, y of the current panel in page NDC. */
double ds__pl_ndc_x(const ds__fig *fig, double x);
double ds__pl_ndc_y(const ds__fig *fig, double y);

/* Text extents: a string's width in character heights (its super- and subscripts in *sup,
 * *sub), the character height in mm, the NDC box of a text at (x, y) justified by just, and the
 * text drawn (and recorded) horizontally or vertically. */
double ds__pl_text_width(const char *s, int *sup, int *sub);
double ds__pl_char_mm(void);
ds__box ds__pl_text_box(const ds__fig *fig, double x, double y, double just, const char *text);
void ds__pl_put_text(const ds__fig *fig, int panel, double x, double y, double just,
                     const char *text);
void ds__pl_put_text_vertical(const ds__fig *fig, int panel, double x, double y, const char *text);

/* The common precondition of the drawing calls (a figure with a panel started, not failed), and
 * of their points (1 to INT32_MAX finite pairs). */
ds_status ds__pl_check_drawable(const ds__fig *fig);
ds_status ds__pl_check_points(size_t n, const double *x, const double *y);

/* ---------------------------------------------------------------- plot_legend.c */

/* Draws the figure's legend entries in the band below the panels (ds__fig_close). */
void ds__pl_draw_legend(ds__fig *fig);

#endif /* DS_PLOT_IMPL_H */
