/*
 * plot.h - the library's small figure layer on top of PLplot.
 *
 * Every figure the library draws (snapshots, bifurcation diagrams, scatter plots with error bars,
 * coloured maps, movie frames) goes through these calls, so that the rules PLplot does not keep by
 * itself are kept in one place:
 *   - PLplot calls exit() on some errors (plexit). Every call here runs PLplot under a guard that
 *     turns such an exit into DS_ERR_EXTERNAL; the figure is then unusable except for
 *     ds__fig_close. PLplot's non-fatal errors (plabort) are collected instead of printed and
 *     also give DS_ERR_EXTERNAL. Nothing here prints, exits or aborts.
 *   - Each figure has its own PLplot stream, and every call restores whatever stream was current
 *     before it, so figures may be interleaved with each other and with other PLplot users.
 *   - File figures are written under path + ".tmp" and renamed by ds__fig_close, so the final
 *     name only ever holds a complete figure.
 * PLplot is not thread-safe: these functions must not run in two threads at once.
 *
 * Coordinates are world coordinates of the current panel unless a function says otherwise.
 * Labels and text may use PLplot's escapes (#gm = mu, #gs = sigma, #gt = tau, #u/#d super- and
 * subscripts); a literal '#' is written "##".
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_PLOT_H
#define DS_PLOT_H

#include "delayswarm.h"

#include <stddef.h>

/* An 8-bit RGB colour. */
typedef struct {
    unsigned char r, g, b;
} ds__colour;

#define DS__BLACK ((ds__colour){0, 0, 0})
#define DS__GREY ((ds__colour){110, 110, 110})

/* Colour of data series i: the first 7 are the Okabe-Ito colour-blind-safe palette (vermillion,
 * bluish green, blue, reddish purple, orange, sky blue, black), then further colours; the first
 * 30 are clearly distinct, later ones only roughly (every i gives a colour). Series i should also
 * get line style i % 4 (ds__fig_line) so that no reader depends on the hue alone. */
ds__colour ds__colour_series(size_t i);

typedef struct ds__fig ds__fig; /* opaque */

/* Largest width or height accepted, in pixels (points for vector formats). */
#define DS__FIG_MAX_SIZE 16384
/* Largest number of panels in either direction. */
#define DS__FIG_MAX_PANELS 32

/* The height of text on paper (mm), where a panel leaves room for it (ds__fig_open). */
#define DS__FIG_TEXT_MM 2.3

/* The printed width (inches) of a figure width wide written to path: pixels at 300 dpi for .png
 * (and for a NULL path: a frame in memory), points for .svg and .pdf. */
double ds__fig_width_in(const char *path, int width);

/* Opens a figure of width x height pixels (points for SVG/PDF) with nx_panels x ny_panels panels,
 * filled row by row by ds__fig_panel. The device follows the extension of path, case-insensitive:
 * .png (pngcairo), .svg (svgcairo), .pdf (pdfcairo); any other -> DS_ERR_INVALID.
 * DS_ERR_IO if path + ".tmp" cannot be created; DS_ERR_EXTERNAL if PLplot fails. */
ds_status ds__fig_open(ds__fig **out, const char *path, int width, int height, int nx_panels,
                       int ny_panels);

/* Like ds__fig_open, but renders into rgb: width * height * 3 bytes, rows top to bottom, each
 * pixel R, G, B. The buffer is set to white here and holds the picture after ds__fig_close; it
 * must stay valid until then. For movie frames: one figure per frame. */
ds_status ds__fig_open_rgb(ds__fig **out, unsigned char *rgb, int width, int height, int nx_panels,
                           int ny_panels);

/* Starts the next panel with the window [xmin, xmax] x [ymin, ymax] (xmin < xmax, ymin < ymax),
 * draws its box with ticks and numbers, and the labels (each may be NULL). With equal_aspect the
 * panel is shrunk (centred) so that one unit has the same length along x and y. DS_ERR_STATE once
 * all panels are used. */
ds_status ds__fig_panel(ds__fig *fig, double xmin, double xmax, double ymin, double ymax,
                        const char *xlabel, const char *ylabel, const char *title,
                        int equal_aspect);

/* Size in pixels of the box the next panel gets without equal_aspect (with it, the largest box of
 * the window's shape inside this one), and the height of a line of text, so that a caller can fit
 * its window, or room for a legend, to the box before drawing it. DS_ERR_STATE once all panels
 * are used. */
ds_status ds__fig_next_panel_size(ds__fig *fig, double *box_w, double *box_h, double *line_h);

/* A polyline through n >= 1 points in line style `style`: 0 solid, 1 dashed, 2 dotted,
 * 3 dash-dotted (other values: solid). */
ds_status ds__fig_line(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                       int style);

/* Like ds__fig_line, but only the parts inside the panel's window are drawn (and recorded):
 * for curves computed over a larger range than the panel shows. */
ds_status ds__fig_line_clipped(ds__fig *fig, size_t n, const double *x, const double *y,
                               ds__colour c, int style);

/* Most regions of ds__fig_shades. */
#define DS__SHADES_MAX 16

/* Filled regions of a function on the grid x[0..nx-1] x y[0..ny-1] (both strictly ascending, at
 * least 2 values each; z[iy * nx + ix] finite), 2 <= nregion <= DS__SHADES_MAX: region k, where
 * levels[k] <= z < levels[k + 1] (nregion + 1 ascending levels), is filled with colours[k]. The
 * boundaries are PLplot's contours of z, linear between grid points, so that they are smooth lines
 * rather than the grid's staircase; the fill covers [x[0], x[nx-1]] x [y[0], y[ny-1]]. */
ds_status ds__fig_shades(ds__fig *fig, size_t nx, size_t ny, const double *x, const double *y,
                         const double *z, size_t nregion, const double *levels,
                         const ds__colour *colours);

/* For the layout record (plot.h): the current panel shows a map over [x0, x1] x [y0, y1] (world
 * coordinates) drawn with ds__fig_fill, whose colours the figure must explain by a key of
 * swatches (DS__KEY_SWATCH); ds__fig_shades notes its own. Draws nothing. DS_ERR_INVALID for a
 * box not finite, DS_ERR_STATE before a panel. */
ds_status ds__fig_note_map(ds__fig *fig, double x0, double x1, double y0, double y1);

/* The polygon through n >= 3 points, filled (PLplot's even-odd rule), without an outline. Two
 * polygons sharing an edge show a faint antialiased seam there: callers tiling an area let each
 * tile overlap its neighbours by a pixel. */
ds_status ds__fig_fill(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c);

/* Filled discs of diameter symbol_size pixels of a PNG at 300 dpi (the same size on paper in SVG
 * and PDF), round whatever the panel's aspect. */
ds_status ds__fig_points(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                         double symbol_size);

/* Vertical error bars from (x[i], ylo[i]) to (x[i], yhi[i]) with end caps. */
ds_status ds__fig_errorbars_y(ds__fig *fig, size_t n, const double *x, const double *ylo,
                              const double *yhi, ds__colour c);

/* Arrows from (x[i], y[i]) to (x[i] + scale u[i], y[i] + scale v[i]) with a head proportional to
 * their drawn length; zero-length arrows are skipped. scale >= 0 is in world units per unit of
 * (u, v). */
ds_status ds__fig_arrows(ds__fig *fig, size_t n, const double *x, const double *y, const double *u,
                         const double *v, double scale, ds__colour c);

typedef enum {
    DS__COORD_WORLD = 0, /* world coordinates of the current panel */
    DS__COORD_PANEL      /* fractions of the current panel's box: (0, 0) lower left, (1, 1) upper
                            right */
} ds__coord;

/* Scales all later text of the figure (labels, numbers, titles, ds__fig_text) by factor (> 0;
 * 1 = PLplot's default). PLplot sizes text by the page, not the panel, so a row of many panels
 * needs a factor below 1 to leave each panel its plot box. */
ds_status ds__fig_text_scale(ds__fig *fig, double factor);

/* Before the first panel: text at its normal height (DS__FIG_TEXT_MM) down to panels min_cols
 * (>= 8) character heights wide, instead of ds__fig_open's 22, for a figure whose panels need
 * less room across (the bifurcation figure in a single column). DS_ERR_STATE after a panel. */
ds_status ds__fig_text_room(ds__fig *fig, double min_cols);

/* Horizontal text whose reference point (x, y) is at fraction just of its length (0 = left end,
 * 0.5 = centre, 1 = right end), vertically centred. */
ds_status ds__fig_text(ds__fig *fig, ds__coord coord, double x, double y, double just,
                       const char *text, ds__colour c);

/* ---------------------------------------------------------------- legends */

/* How a legend entry's key is drawn: a short line in one of the line styles, a disc, or a filled
 * square with a grey outline. */
typedef enum {
    DS__KEY_LINE = 0, /* line style 0 (solid) */
    DS__KEY_DASHED,   /* style 1 */
    DS__KEY_DOTTED,   /* style 2 */
    DS__KEY_DASHDOT,  /* style 3 */
    DS__KEY_DISC,
    DS__KEY_SWATCH
} ds__key_kind;

typedef struct {
    ds__key_kind kind;
    ds__colour c;
    const char *label; /* copied */
} ds__legend_entry;

/* Most entries of one figure's legend. */
#define DS__LEGEND_MAX 24

/* The figure's legend, outside every panel: a band across the bottom of the page, below the
 * panels' axis labels, holding the n entries in rows (as many per row as fit the page width).
 * Must be called before the first panel, at most once; the band is drawn by ds__fig_close.
 * DS_ERR_STATE after a panel or a second legend; DS_ERR_INVALID for n = 0, n > DS__LEGEND_MAX or
 * a NULL label. */
ds_status ds__fig_legend(ds__fig *fig, size_t n, const ds__legend_entry *entries);

/* ---------------------------------------------------------------- layout record */

/* What a figure gave PLplot, for tests of its layout. Everything is in normalised device
 * coordinates (NDC) of the page: (0, 0) lower left, (1, 1) upper right. Text boxes are estimates
 * from PLplot's character height and the string's length in glyphs (escapes counted as the
 * glyphs they make), not measured from the rendered font. */
typedef enum {
    DS__REC_FIGURE = 0, /* a figure opened: box is the page, text its file name or "rgb" */
    DS__REC_FRAME,      /* a panel's plot box (the frame of its axes) */
    DS__REC_TEXT,       /* a text box: tick label, axis label, title, legend label, free text */
    DS__REC_LEGEND,     /* the box holding a legend */
    DS__REC_LINE,       /* a polyline's vertices (xy[2 first ..]) */
    DS__REC_POINTS,     /* centres of discs */
    DS__REC_KEY,        /* a legend entry: its key (key, colour) and label (text) */
    DS__REC_MAP         /* a panel's filled map (ds__fig_shades): box is its extent */
} ds__rec_kind;

typedef struct {
    double x0, x1, y0, y1;
} ds__box;

typedef struct {
    ds__rec_kind kind;
    int figure;      /* index of the figure within the record */
    int panel;       /* panel within the figure, -1 for page-level items */
    ds__box box;     /* FIGURE, FRAME, TEXT, LEGEND; the vertices' bounding box for LINE, POINTS */
    size_t first, n; /* LINE, POINTS: vertices xy[2 first], xy[2 first + 1], ... */
    int width, height; /* FIGURE: its size */
    double text_mm;    /* FIGURE: its text's character height on paper, mm; TEXT: this text's */
    char text[80];     /* TEXT, KEY: the string (cut); FIGURE: the path */
    ds__box win;       /* FRAME: the panel's window in world coordinates */
    int equal_aspect;  /* FRAME: drawn with one unit the same length along x and y; FIGURE:
                          spatial (ds__fig_spatial), every panel must be */
    ds__key_kind key;  /* KEY: how its key is drawn */
    ds__colour colour; /* KEY, LINE, POINTS: its colour */
    int style;         /* LINE: its line style (ds__fig_line), 0 for bars and arrows */
    int decor;         /* LINE: an error bar or an arrow (not a curve a key names) */
    double size;       /* POINTS: the discs' diameter (ds__fig_points) */
} ds__rec_item;

typedef struct {
    ds__rec_item *item;
    size_t nitem, item_cap;
    double *xy;
    size_t nxy, xy_cap;
    int figures;
    int nomem; /* an allocation failed: the record is incomplete (drawing is not affected) */
} ds__fig_record;

/* While rec is set (non-NULL), every figure opened appends what it draws to rec (zeroed by the
 * caller before its first use). NULL stops recording. Not thread-safe, like PLplot. */
void ds__fig_record_set(ds__fig_record *rec);
/* Frees rec's arrays and zeroes it. */
void ds__fig_record_free(ds__fig_record *rec);

/* The layout checks (plot_check.c) of figure `figure` of r (-1: every figure of r): 1 if all
 * pass, else 0 with the first problem in why (why_len may be 0). flags: DS__CHECK_PRINT for a
 * figure drawn at the column it is printed at (its text at DS__FIG_TEXT_MM, between the
 * journal's 7 and 9 pt), DS__CHECK_SPATIAL for one whose every panel must be drawn with equal
 * aspect (a figure marked by ds__fig_spatial is checked so without the flag). */
#define DS__CHECK_PRINT 1u
#define DS__CHECK_SPATIAL 2u
#define DS__FIG_FONT_PT_MIN 7.0
#define DS__FIG_FONT_PT_MAX 9.0
int ds__fig_check(const ds__fig_record *r, int figure, unsigned flags, char *why, size_t why_len);
/* The font size in points of text whose character height on paper is text_mm. */
double ds__fig_text_points(double text_mm);

/* Marks fig as spatial: every panel a plane of positions, to be drawn with equal aspect (the
 * layout record's FIGURE item gets equal_aspect = 1, which ds__fig_check holds it to). */
void ds__fig_spatial(ds__fig *fig);

/* Finishes and frees the figure (fig NULL: DS_OK). For a file figure with keep != 0 renames
 * path.tmp to path; otherwise removes path.tmp and leaves path as it was. A figure on which PLplot
 * failed earlier (any call that returned DS_ERR_EXTERNAL) is never kept: its tmp file is removed
 * and that error returned. Calls rejected for their arguments (DS_ERR_INVALID, DS_ERR_STATE) drew
 * nothing and do not spoil the figure. */
ds_status ds__fig_close(ds__fig *fig, int keep);

/* The n + 1 cell edges of ascending grid values v[0..n-1]: halfway to each neighbour, half a
 * spacing beyond the ends (a unit cell around a single value), for maps drawn as cells. */
void ds__fig_cell_edges(size_t n, const double *v, double *e);
/* 1 if the n values are all finite (plot.c). */
int ds__fig_all_finite(size_t n, const double *v);

/* The windows of movie frames and of Fig. 1's panels (movie.c, used by fig1.c). The band at the
 * top of a frame's box kept free of data for its time, at most this fraction of its height. */
#define DS__FRAME_BAND_MAX 0.3
/* Pads the extent ext (xmin, xmax, ymin, ymax) and gives it the box's shape, leaving a free band
 * of the given fraction of the height at the top: win for an equal-aspect panel that fills the
 * box. DS_ERR_INVALID for an empty or non-finite extent, a box not > 0 or a band not in [0, 1). */
ds_status ds__frame_fit_window(const double ext[4], double box_w, double box_h, double band,
                               double win[4]);
/* Splits n interleaved (x, y) pairs into xs, ys. */
void ds__frame_split_xy(size_t n, const double *xy, double *xs, double *ys);

/* ---------------------------------------------------------------- shared panels of figures */

/* The legend labels of n <= 12 P(ring) curves: each curve's own, or, for a curve identical to
 * an earlier one (the same points, so drawn over it), "LABEL (identical to EARLIER)". */
#define DS__PROB_LABEL 96
void ds__fig_probability_labels(const ds_probability_curve *curves, size_t n,
                                char labels[][DS__PROB_LABEL]);

/* The legend of the P(ring) curves of ds__fig_probability_panel (ds__fig_legend: before the
 * first panel). */
ds_status ds__fig_probability_legend(ds__fig *fig, const ds_probability_curve *curves, size_t n);

/* The next panel: P(ring) curves (1 to 12) with their bars, in colours and line styles matching
 * ds__fig_probability_legend (figures_curves.c). DS_ERR_INVALID as ds_plot_probability_curves. */
ds_status ds__fig_probability_panel(ds__fig *fig, const ds_probability_curve *curves, size_t n,
                                    const char *xlabel, const char *title);

#endif /* DS_PLOT_H */
