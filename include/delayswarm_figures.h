/*
 * delayswarm_figures.h - the figures layer of delayswarm (src/figures): Fig. 1, the bifurcation
 * figure, Fig. 2 and the basin figures, the mean field, P(ring) curves, and movie frames.
 *
 * Same conventions as delayswarm_model.h. PNG, SVG or PDF after the extension of a path, written
 * under path.tmp and renamed when complete. The drawing functions use PLplot, which is not
 * thread-safe: no two figures may be drawn at once.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_FIGURES_H
#define DELAYSWARM_FIGURES_H

#include "delayswarm_model.h"
#include "delayswarm_analysis.h"
#include "delayswarm_io.h"
#include "delayswarm_ensemble.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- figures */

typedef struct {
    size_t n;            /* agents */
    size_t nsnap;        /* snapshots, oldest first, >= 1 */
    const double *pos;   /* nsnap*n*2 */
    const double *vel;   /* n*2: velocities at the last snapshot (arrows) */
    const double *times; /* nsnap */
    const char *title;   /* may be NULL */
    int width, height;   /* pixels; default 800 x 800 when 0 */
} ds_snapshot_plot;

/* Draws the snapshots (vermillion, bluish green, blue, ... oldest first: ds__colour_series'
 * Okabe-Ito colours) and velocity arrows on the last one,
 * like Fig. 1 of the paper. Format from the extension: .png, .svg or .pdf. Writes under a
 * temporary name and renames. */
DS_API ds_status ds_plot_snapshots(const char *path, const ds_snapshot_plot *plot);

/* One curve of ds_plot_probability_curves: P(ring) and its 95% interval at n abscissae. */
typedef struct {
    const char *label; /* legend text (PLplot escapes allowed: "#gs" is sigma) */
    size_t n;
    const double *x, *p, *lo, *hi; /* borrowed for the call */
} ds_probability_curve;

typedef struct {
    const ds_probability_curve *curves; /* 1 to 12 curves */
    size_t ncurves;
    const char *xlabel; /* NULL: sigma (tau_1) */
    const char *title;  /* may be NULL */
    int width, height;  /* pixels; 0: 900 x 650 */
} ds_probability_plot;

/* P(ring) against a swept parameter for several sweeps (delay laws of equal mean and variance,
 * graphs, repulsion strengths) in one panel: a colour and a line style (solid, dashed, dotted,
 * dash-dotted in turn) per curve, the intervals as bars, the legend in a band below the panel so
 * it covers no point. Format from the extension (.png, .svg, .pdf); written under a temporary
 * name and renamed. DS_ERR_INVALID for no curves, more than 12, an empty curve, a NULL array or
 * label, a non-finite abscissa. */
DS_API ds_status ds_plot_probability_curves(const char *path, const ds_probability_plot *pp);

/* Fig. 2c, the basins of a sweep with many initial conditions (docs/sweeps.md, "Basins"). Left:
 * the empirical distribution function of the initial conditions' own sigma_1/2 (NaN entries,
 * starts that never cross, are counted in the denominator: the curve ends below 1 by their share)
 * with vertical marks (the paper's ~0.2, the default start's value) labelled; right: P(ring) curves
 * (the lowest, median and highest start's, and the basin stability over all starts). */
typedef struct {
    size_t nics;
    const double *sigma_half; /* nics values (NaN allowed) */
    double xmax;              /* the sigma range [0, xmax] of the left panel, > 0 */
    size_t nmarks;            /* 0 to 4 */
    const double *marks;
    const char *const *mark_labels;
    const ds_probability_curve *curves; /* right panel, 1 to 12 */
    size_t ncurves;
    const char *title; /* may be NULL */
    int width, height; /* pixels (points for SVG, PDF); 0: 1500 x 650, see DS_PLOT_STACK_BELOW_IN */
} ds_basin_plot;

/* Fig. 2c and 2d (ds_plot_basins, ds_plot_basin_plane) narrower than this on paper (inches: the
 * width in pixels at 300 dpi for PNG, in points for SVG and PDF) put their right panel below the
 * left one, their default height then 1400 / 900 of the width; a width without a height keeps
 * the layout's aspect (650 / 1500 side by side). */
#define DS_PLOT_STACK_BELOW_IN 5.0

/* Format from the extension (.png, .svg, .pdf); written under a temporary name and renamed.
 * A sweep where no start crosses (every sigma_1/2 NaN) gets a flat ECDF saying so.
 * DS_ERR_INVALID for no starts, xmax not > 0, a non-finite mark, more than
 * 4 marks or a NULL label, or curves refused as by ds_plot_probability_curves. */
DS_API ds_status ds_plot_basins(const char *path, const ds_basin_plot *bp);

/* A labelled polyline drawn over a figure (its arrays borrowed for the call). */
typedef struct {
    const char *label;
    size_t n;
    const double *x, *y;
} ds_plot_line;

/* Fig. 2d, the basin stability of the ring in the (a, sigma) plane (docs/sweeps.md, "Basins").
 * Left: the grid's cells shaded by P(ring) over every (start, realisation) pair, its level 1/2
 * in black (linear between grid points), and the mean-field bifurcation curves of the plane's mu
 * (ds_bifurcation_crossings) labelled at their upper ends; right: P(ring | sigma) curves of some
 * couplings with their Wilson intervals. */
typedef struct {
    size_t na, nsigma;              /* the grid, both >= 2 and at most 4096 */
    const double *a, *sigma;        /* strictly ascending */
    const double *p;                /* nsigma * na: P(ring) at (a[k], sigma[i]) in p[i * na + k], in
                                       [0, 1]; NaN: no finished runs (grey) */
    const ds_plot_line *mean_field; /* 0 to 4 curves (x = a, y = sigma), their labels */
    size_t nmean_field;
    const ds_probability_curve *curves; /* right panel, 1 to 12 */
    size_t ncurves;
    const char *title; /* of the right panel; may be NULL */
    int width, height; /* pixels (points for SVG, PDF); 0: 1500 x 650, see DS_PLOT_STACK_BELOW_IN */
} ds_basin_plane_plot;

/* Format from the extension (.png, .svg, .pdf); written under a temporary name and renamed.
 * DS_ERR_INVALID for a grid smaller than 2 x 2 or not ascending, a p outside [0, 1], more than
 * 4 mean-field curves, or curves refused as by ds_plot_probability_curves. */
DS_API ds_status ds_plot_basin_plane(const char *path, const ds_basin_plane_plot *bp);

/* ---------------------------------------------------------------- figures
 *
 * PNG, SVG or PDF after the extension of path, written under path.tmp and renamed when complete.
 * width, height 0 = the default size of the figure. PLplot is not thread-safe: no two figures may
 * be drawn at once. DS_ERR_INVALID for bad arguments, DS_ERR_EXTERNAL if PLplot fails, DS_ERR_IO
 * if the file cannot be written. */

/* The paper's bifurcation figure: one panel per ds_bifurcation (one sigma each) in the
 * (a, mu = tau_0) plane; the panels of sigma > 0 share one abscissa (to where their curves and ZFH
 * points end), a panel of sigma = 0 keeps its own; up to four panels side by side, more in a grid
 * of about as many columns as rows, filled row by row. In Okabe and Ito's colour-blind-safe
 * colours: Hopf curves of the paper's approximation solid blue and of the exact transform dashed
 * sky blue, pitchfork vermillion (a mu = 1 solid) and orange (a E[tau] = 1 dashed), global
 * bifurcation bluish green and reddish purple (likewise), the ZFH points of the approximation as
 * black discs and the exact ones as sky-blue discs; one legend in a band below the panels.
 * Default size 680 x 640 per panel, 300 more high for one or two columns (pixels of a PNG at
 * 300 dpi; points for SVG and PDF). A width that leaves a panel narrower than 1.6 in on paper
 * halves the columns until they fit (four panels in a single column of 3.4 in: 2 x 2), the text
 * at its normal size; a width with height 0 gets the height of that layout's default aspect,
 * at least 0.45 of the width. */
DS_API ds_status ds_plot_bifurcation(const char *path, const ds_bifurcation *const *panels,
                                     size_t count, int width, int height);

typedef struct {
    double sigma;              /* tau_1 of the map */
    size_t na, nmu;            /* grid: na values of a (ascending), nmu of mu (ascending) */
    const double *a, *mu;      /* na and nmu values */
    const int *unstable;       /* nmu * na counts, row i for mu[i]: unstable[i * na + k] */
    const ds_bifurcation *bif; /* curves drawn over the map (NULL: none); the same sigma */
    int width, height;         /* 0: 760 x 640 */
} ds_stability_map_plot;

/* The unstable-root counts as filled regions over the grid's range, their boundaries smooth
 * curves between the grid values (a grid of a single row or column: cells reaching halfway to
 * the neighbours), with the exact Hopf (solid blue) and pitchfork (dashed vermillion) curves of
 * bif over them, and a legend of the colours in a band below the map. */
DS_API ds_status ds_plot_stability_map(const char *path, const ds_stability_map_plot *plot);

/* Two panels: the trajectory R(t) in the plane (equal aspect; start and end marked) and the
 * speed |R'(t)| against t, with the closed-form translating or rotating speed of the final
 * state as a dashed line where one exists. Default size 1100 x 520. */
DS_API ds_status ds_plot_meanfield(const char *path, const ds_meanfield *m, int width, int height);

typedef struct {
    const ds_run_record *runs; /* every run: one point each in Fig. 2a */
    size_t nruns;
    const ds_point_summary *points; /* per sigma: P(ring) with its interval in Fig. 2b */
    size_t npoints;
    const ds_sweep_curve *curves; /* may be NULL */
    size_t ncurves;
    double a; /* for the 1/sqrt(a) line */
    size_t n; /* N, mu: written in the titles */
    double mu;
    int width, height; /* pixels (points for SVG and PDF); 0: 900 x 650 */
} ds_sweep_plot;

/* Fig. 2a: <dr> of every run against sigma, 1/sqrt(a) marked, continuation curves dashed. */
DS_API ds_status ds_plot_sweep_distance(const char *path, const ds_sweep_plot *sp);
/* Fig. 2b: P(ring | sigma) with 95% Wilson intervals. */
DS_API ds_status ds_plot_sweep_probability(const char *path, const ds_sweep_plot *sp);

/* The figures of a sweep's finished runs (src/figures/sweep_figures.c), those its axes call for
 * (ds_sweep_figures_of), each as NAME.png, NAME.svg and NAME.pdf in dir: Fig. 2a and 2b (fig2a,
 * fig2b) with the curves, and with several initial conditions (ics > 1) Fig. 2c (fig2c:
 * ds_plot_basins of the first point's starts, marked at the paper's 0.2 and at seed 1's
 * sigma_1/2 where seed 1 is one of them); over a, Fig. 2d (fig2d: ds_plot_basin_plane, with the
 * mean-field curves where the model is the paper's); over N, Fig. 2e (fig2e: the basin
 * stability P(ring | sigma) per N, at most 12). DS_ERR_INVALID for DS_FIGURES_NONE, or for an
 * axis with repeated values. ds_sweep_draw_figures_sized at each figure's default size: */
DS_API ds_status ds_sweep_draw_figures(const ds_sweep *sw, const char *dir,
                                       const ds_sweep_curve *curves, size_t ncurves);

/* A printed figure's size, for the figures written as PNG, SVG and PDF: the PNG gets
 * DS_FIGURE_DPI pixels per inch, the SVG and PDF 72 points per inch (all rounded to the nearest
 * whole unit), so that all three print at the same physical size. */
#define DS_FIGURE_DPI 300
typedef struct {
    double width_in;  /* inches, > 0 */
    double height_in; /* inches; 0: width_in times the figure's default height over its width */
} ds_figure_size;

/* ds_sweep_draw_figures with every figure (PNG, SVG, PDF) at size (NULL: each at the journal
 * column a page prints it at, Fig. 2a, 2b, 2e a single column of 3.4 in (1020 x 737 pixels,
 * 245 x 177 points), Fig. 2c, 2d a double one of 7 in (2100 x 910, 504 x 218)). The aspect of a
 * height_in 0 is the figure's default's: 900 x 650 for Fig. 2a, 2b, 2e, 1500 x 650 for Fig. 2c,
 * 2d, or for Fig. 2c, 2d narrower than DS_PLOT_STACK_BELOW_IN, panels stacked, 900 x 1400.
 * DS_ERR_INVALID besides the above for a size not finite, a width not > 0, a height below 0, or a
 * figure smaller than 32 or larger than 16384 pixels or points on a side. */
DS_API ds_status ds_sweep_draw_figures_sized(const ds_sweep *sw, const char *dir,
                                             const ds_sweep_curve *curves, size_t ncurves,
                                             const ds_figure_size *size);

/* ---------------------------------------------------------------- movie frames */

/* Largest number of panels in one frame or figure. */
#define DS_FRAME_MAX_PANELS 16

typedef struct {
    size_t n;           /* agents, >= 1 */
    const double *pos;  /* n*2 (x, y) */
    const double *vel;  /* n*2, or NULL: no arrows */
    double extent[4];   /* xmin, xmax, ymin, ymax the panel must show (padded when drawn); the
                           same for every frame of a movie so that the axes stay fixed */
    double arrow_scale; /* world length of an arrow per unit speed, >= 0 */
    const char *title;  /* the panel's parameters, PLplot escapes (#gs = sigma); may be NULL */
} ds_frame_panel;

/* An empty extent {+inf, -inf, +inf, -inf}, for ds_frame_extent_add. */
DS_API void ds_frame_extent_init(double extent[4]);
/* Grows extent to hold the n positions and, with vel != NULL, the arrow tips pos + scale vel.
 * Non-finite points are skipped. */
DS_API void ds_frame_extent_add(double extent[4], size_t n, const double *pos, const double *vel,
                                double arrow_scale);

/* Renders one frame of npanels (1..DS_FRAME_MAX_PANELS) panels side by side into rgb
 * (width * height * 3 bytes) with "t = time" in each panel. An empty or degenerate extent gets a
 * unit square around its points. DS_ERR_INVALID for bad sizes (32..16384 pixels), NULL or
 * non-finite input; DS_ERR_EXTERNAL if PLplot fails. */
DS_API ds_status ds_frame_render(unsigned char *rgb, int width, int height,
                                 const ds_frame_panel *panels, size_t npanels, double time);

/* ---------------------------------------------------------------- Fig. 1 */

/* Draws npanels (1..DS_FRAME_MAX_PANELS) snapshot panels side by side in one figure of
 * width x height (0: 800 per panel x 800): in each, the snapshots oldest first in red, green,
 * blue (the last one always blue when there are at most 3; more get further colours) with a
 * legend of their times, velocity arrows on the last one, and the panel's title.
 * The width and height fields of the panels are ignored. Format from the extension (.png, .svg,
 * .pdf); written under a temporary name and renamed. */
DS_API ds_status ds_plot_attractors(const char *path, const ds_snapshot_plot *panels,
                                    size_t npanels, int width, int height);

/* ---------------------------------------------------------------- the stable solutions
 * The figure of the report's "What the stable solutions are" (src/figures/figures_waves.c),
 * three panels over sigma in [0, xmax], one above the other:
 *   - top: P(ring | sigma) of Fig. 2 with its intervals (p_ring, may be NULL), and a strip of
 *     the rotating wave's realisations: row k (evenly spaced in (0, 1)) is a line from 0 to
 *     stable_to[k], where realisation k is certified stable, and a disc at sigma_c[k] where it
 *     stops being stable (NaN: not lost, no disc);
 *   - middle: the ring's leading Lyapunov exponent against sigma with its error bars (2 se), the
 *     zero line and the neutral bound +-neutral dotted (neutral <= 0: none);
 *   - bottom: <dr> of Fig. 2a's continuation curves (cont, dashed) and of each realisation's wave
 *     (waves), discs where its spectrum was computed: filled green where certified stable,
 *     vermillion where unstable.
 * Format from the extension (.png, .svg, .pdf), written under a temporary name and renamed.
 * DS_ERR_INVALID for xmax <= 0, NULL arrays with a non-zero count, more than 64 realisations,
 * 4 continuation curves or 256 exponents. */
typedef struct {
    size_t n;
    const double *x, *y; /* sigma, <dr> */
    const int *unstable; /* per point: the certified count of unstable roots, -1: no spectrum */
} ds_wave_branch_curve;

typedef struct {
    double xmax;
    const ds_probability_curve *p_ring; /* NULL: none */
    size_t nwaves;                      /* rows of the strip and curves of the bottom panel */
    const double *stable_to, *sigma_c;  /* nwaves each */
    const ds_wave_branch_curve *waves;  /* nwaves */
    size_t nexp;
    const double *exp_x, *exp_y, *exp_se; /* nexp each: sigma, lambda_1, its standard error */
    double neutral;
    const ds_plot_line *cont; /* 0 to 4 */
    size_t ncont;
    int width, height; /* pixels (points for SVG, PDF); 0: 1800 x 2000 */
} ds_wave_plot;

DS_API ds_status ds_plot_waves(const char *path, const ds_wave_plot *wp);

/* ---------------------------------------------------------------- layout checks
 * While fn is set (non-NULL), every figure file the library writes (not a movie's frames) has
 * the layout checks of issue 27 when it is closed (src/figures/plot_check.c: data inside its
 * frame, no text over text or across a frame or off the page, no curve through the legend, text
 * at the page's one size of 7 to 9 pt, equal aspect of the spatial panels, distinct legend
 * entries never sharing key and colour, a colour key for every map, coinciding curves noted
 * "identical"), and fn(ctx, path, passed, why) is called once it is written: passed 1 with why
 * "", or 0 with the first problem in why. Checking changes nothing drawn. A figure not written
 * (an error) is not reported. NULL stops it. Not thread-safe, like the figures themselves. */
typedef void (*ds_figure_check_fn)(void *ctx, const char *path, int passed, const char *why);
DS_API void ds_figure_check_set(ds_figure_check_fn fn, void *ctx);

#ifdef __cplusplus
}
#endif

#endif /* DELAYSWARM_FIGURES_H */
