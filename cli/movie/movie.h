/*
 * movie.h - the parts of `delayswarm movie`: cmd_movie.c parses the options and runs the command,
 * movie_frames.c computes the frames (one run per panel, or read from H5MD files),
 * movie_encode.c renders them into ffmpeg and checks what it wrote. Each function returns an exit
 * code (errors.h) after printing its one-line message.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_MOVIE_H
#define DS_CLI_MOVIE_H

#include "delayswarm.h"

#include <stddef.h>

#define MOVIE_MAX_PANELS 8
/* Arrows: world length per unit speed, as a fraction of the span of a panel's positions. */
#define MOVIE_ARROW_FRACTION 0.07
/* Frames kept in memory are refused beyond this (bytes). */
#define MOVIE_MAX_FRAME_BYTES (4.0 * 1073741824.0)

typedef struct movie_options {
    ds_params p;
    double *graph; /* --graph file:PATH's adjacency (p.graph_matrix), owned */
    double *sigma;
    size_t npanels;
    double t_end;
    int t_end_given;
    char
        *files[MOVIE_MAX_PANELS]; /* --from and argument files, malloc'ed; nfiles > 0: from files */
    size_t nfiles;
    double frame_every;
    int frame_every_given;
    int fps;
    int width, height; /* 0: default */
    const char *output;
    const char *csv;
    int gif;
    int quiet;
} movie_options;

/* The frames of every panel: pos/vel[panel][frame][n][2], times[frame]. */
typedef struct movie_frames {
    size_t npanels, nframes, n[MOVIE_MAX_PANELS];
    double *pos[MOVIE_MAX_PANELS], *vel[MOVIE_MAX_PANELS];
    double *times;
    char title[MOVIE_MAX_PANELS][160];
    char state[MOVIE_MAX_PANELS][32];
    double sigma[MOVIE_MAX_PANELS], mu[MOVIE_MAX_PANELS], a[MOVIE_MAX_PANELS];
    double mean_distance[MOVIE_MAX_PANELS], com_speed[MOVIE_MAX_PANELS];
    /* A divergence cut the movie: at div_time, in the panel of div_sigma or the file div_file. */
    int diverged;
    double div_time, div_sigma;
    const char *div_file;
} movie_frames;

/* Frees the frames' arrays (m itself is the caller's). */
void movie_frames_free(movie_frames *m);
/* One run per o->sigma, frames every o->frame_every up to o->t_end; a divergence shortens
 * m->nframes to the frames before it and sets m->diverged (the return value stays 0). */
int movie_frames_from_runs(const movie_options *o, movie_frames *m);
/* The frames of o->files on their common clock; a file that diverged is used up to its last
 * finite frame (m->diverged, m->div_file). */
int movie_frames_from_files(const movie_options *o, movie_frames *m);

/* 1 if `ffmpeg -version` runs. */
int movie_ffmpeg_available(void);
/* Encodes the frames into o->output (w x h pixels) through OUTPUT.tmp, which is renamed only
 * after ffmpeg exited 0 and the file passed the checks (movie_encode.c). */
int movie_encode(const movie_options *o, const movie_frames *m, int w, int h);

#endif /* DS_CLI_MOVIE_H */
