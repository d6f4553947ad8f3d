/*
 * delayswarm_movie.h - movie frames, the paper's figures of the swarm, and reading trajectories
 * back.
 *
 *   - ds_frame_render: one movie frame, several panels side by side (one per configuration),
 *     agents as dots with velocity arrows, each panel's parameters above it and the time inside,
 *     rendered into an RGB buffer (rows top to bottom, R, G, B per pixel) ready to be piped into
 *     an encoder. The caller fixes each panel's axes for the whole movie by passing the extent of
 *     the whole run (ds_frame_extent_add over every frame), so that the axes do not jump.
 *   - ds_plot_attractors: Fig. 1 of the paper, a figure of several snapshot panels.
 *   - ds_trajectory_*: reads the H5MD files written by ds_h5md_* (positions, velocities, times
 *     and the numeric run parameters).
 *
 * Same conventions as delayswarm.h: status codes, nothing printed; the drawing functions use
 * PLplot and must not run in two threads at once.
 */
#ifndef DELAYSWARM_MOVIE_H
#define DELAYSWARM_MOVIE_H

#include "delayswarm.h"

#ifdef __cplusplus
extern "C" {
#endif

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

/* ---------------------------------------------------------------- reading trajectories */

typedef struct ds_trajectory ds_trajectory; /* opaque reader of an H5MD file */

/* Opens a file written by ds_h5md_* and reads its clock. DS_ERR_IO if it cannot be opened as
 * HDF5, DS_ERR_FORMAT if /particles/swarm/{position,velocity}/value and position/time are missing
 * or disagree in shape, or hold more than 2^32 - 1 agents or more frames * agents * 2 doubles
 * than memory can address. Frames are returned as stored: those of a diverged run (summary
 * stop_reason "diverged") end with NaN or infinite positions and velocities, which the caller
 * must skip or stop at (ds_frame_render refuses them). HDF5's error printing is off during
 * every ds_trajectory_* call. */
DS_API ds_status ds_trajectory_open(const char *path, ds_trajectory **out);
DS_API void ds_trajectory_free(ds_trajectory *t);
DS_API size_t ds_trajectory_n(const ds_trajectory *t);      /* agents */
DS_API size_t ds_trajectory_frames(const ds_trajectory *t); /* stored frames */
/* Time of a frame; NaN when frame is out of range. */
DS_API double ds_trajectory_time(const ds_trajectory *t, size_t frame);
/* Positions and velocities (n*2 each; either may be NULL) of one frame. */
DS_API ds_status ds_trajectory_read(const ds_trajectory *t, size_t frame, double *pos, double *vel);
/* A numeric attribute of /parameters ("a", "mu", "sigma", "n", "seed", ...), converted to double.
 * DS_ERR_NOT_FOUND if there is no such scalar numeric attribute. */
DS_API ds_status ds_trajectory_param(const ds_trajectory *t, const char *name, double *out);
/* The observable series `name` of the file (/observables/NAME/value: "mean_distance",
 * "polarization", "center_of_mass_velocity", ..., one row per frame): its width per frame in *dim
 * (1 or 2), and with out not NULL the frames * dim values in out (max doubles of room).
 * DS_ERR_NOT_FOUND if the file has no such series, DS_ERR_FORMAT if its rows are not the frames,
 * DS_ERR_INVALID for a name with '/' or out too small. */
DS_API ds_status ds_trajectory_series(const ds_trajectory *t, const char *name, double *out,
                                      size_t max, size_t *dim);
/* Each agent's mean delay over the others, (1 / (n - 1)) sum_{j != i} tau_ij, from the delay
 * matrix /parameters/delays (read a row at a time); out has n doubles. DS_ERR_NOT_FOUND when the
 * file has none, DS_ERR_FORMAT when it is not n x n. */
DS_API ds_status ds_trajectory_delay_means(const ds_trajectory *t, double *out);

#ifdef __cplusplus
}
#endif

#endif /* DELAYSWARM_MOVIE_H */
