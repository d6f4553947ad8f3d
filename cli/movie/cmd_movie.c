/*
 * cmd_movie.c - `delayswarm movie`: the paper's appendix movie. One panel per configuration side
 * by side (by default sigma = 0.1 left and 0.3 right, mu = 2, N = 50, t from 0 to 45, the same
 * initial condition in both), agents as dots with velocity arrows, fixed axes per panel taken from
 * the whole run, encoded by ffmpeg as H.264 MP4 (yuv420p) or GIF. This file: the options and the
 * command; the frames are made in movie_frames.c and encoded (and the result checked) in
 * movie_encode.c (movie.h).
 *
 * Input files: --from FILE (repeatable) and file arguments, one panel each, in the order given
 * (--from values first). A --from value with commas is split only when no file of that whole name
 * exists and every part does; arguments are never split.
 *
 * A run (or a file) that diverged gives the frames up to the last finite one: the movie is
 * written, one line on stderr says where it stops, and the exit code is 1, as for simulate's
 * divergence (whose output file is kept too).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "graph_spec.h"
#include "movie.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "output_file.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---------------------------------------------------------------- the tables */

/* What the movie's own groups fill; the shared groups fill a cli_run_opts. */
typedef struct {
    double *sigma; /* NULL: 0.1,0.3 */
    size_t nsigma;
    const char **from; /* --from values, before the comma rule */
    size_t nfrom;
    double frame_every;
    int frame_every_given, fps, width, height;
    const char *output, *csv;
} movie_own;

#define OWN(field) offsetof(movie_own, field)

static const cli_option panel_opts[] = {
    {.name = CLI_PARAM(sigma),
     .kind = CLI_VALUES,
     .range = CLI_R_SIGMA,
     .off = OWN(sigma),
     .off2 = OWN(nsigma),
     .metavar = "LIST",
     .def = "0.1,0.3",
     .help = "tau_1 of each panel, comma-separated (at most 8)"},
};
/* Titled "model" and used right after the model group: one section in --help. */
static const cli_group panel_group = {"model", panel_opts, CLI_COUNT(panel_opts)};

static const cli_option input_opts[] = {
    {.name = "from",
     .kind = CLI_STRINGS,
     .off = OWN(from),
     .off2 = OWN(nfrom),
     .metavar = "FILE",
     .help = "an H5MD trajectory (simulate --output), one panel each; or\n"
             "give the files as arguments (--from values come first).\n"
             "--from A,B means the files A and B only when no file 'A,B'\n"
             "exists and both A and B do; arguments are never split"},
};
static const cli_group input_group = {"input instead of runs (at most 8 files, in the order given)",
                                      input_opts, CLI_COUNT(input_opts)};

static const cli_option movie_opts[] = {
    {.name = "frame-every",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = OWN(frame_every),
     .given = CLI_GIVEN(movie_own, frame_every_given),
     .metavar = "T",
     .def = "0.15; with --from: every stored frame",
     .help = "time between frames"},
    {.name = "fps",
     .kind = CLI_INT,
     .range = CLI_BETWEEN(1, 120),
     .off = OWN(fps),
     .metavar = "F",
     .help = "frames per second"},
    {.name = "size",
     .kind = CLI_GEOMETRY,
     .range = CLI_BETWEEN(64, 8192),
     .off = OWN(width),
     .off2 = OWN(height),
     .metavar = "WxH",
     .def = "640 per panel x 640",
     .help = "pixels (even for MP4)"},
    {.name = "output",
     .kind = CLI_OUTPUT,
     .off = OWN(output),
     .metavar = "FILE",
     .ext = ".mp4 .gif",
     .help = "H.264 (yuv420p) MP4 or GIF, by the extension"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = OWN(csv),
     .metavar = "FILE",
     .help = "one row per panel: panel,sigma,mu,a,n,state,\n"
             "mean_distance,com_speed (over the last 20% of the run;\n"
             "runs only, not with --from)"},
};
static const cli_group movie_group = {"movie", movie_opts, CLI_COUNT(movie_opts)};

/* The model group's options a movie takes (--sigma is the panels' own). */
#define MOVIE_MODEL_GROUP                                                                          \
    "agents,coupling,mu,delay-law,delay-min,delay-max,asymmetric-draws,delay-draws,alpha,beta,"    \
    "repulsion,"                                                                                   \
    "repulsion-length,repulsion-delayed,graph,graph-seed,normalize,noise,noise-kind,noise-seed,"   \
    "signal-speed,signal-explicit,signal-range,seed,delay-seed"

static const cli_use movie_uses[] = {
    {&cli_group_model, MOVIE_MODEL_GROUP},
    {&panel_group, NULL},
    {&cli_group_integrator, NULL},
    {&input_group, NULL},
    {&movie_group, NULL},
    {&cli_group_output, "quiet,force"},
    {&cli_group_parallel, "stencils"},
};

/* The options that describe the runs: refused with input files (they hold their own). */
#define MOVIE_MODEL_OPTIONS MOVIE_MODEL_GROUP ",sigma,dt"

const cli_command cli_cmd_movie = {
    .name = "movie",
    .summary = "the appendix movie: panels side by side, MP4 or GIF via ffmpeg",
    .usage = "[options]\n"
             "       delayswarm movie --from FILE.h5 [--from FILE2.h5 ...] [options]\n"
             "       delayswarm movie [options] FILE.h5 [FILE2.h5 ...]",
    .description =
        "The paper's appendix movie: one panel per sigma, side by side, agents as dots with\n"
        "velocity arrows, fixed axes per panel, encoded by ffmpeg (H.264 MP4 or GIF). One run\n"
        "per panel, the same initial condition in each; or one panel per H5MD file (--from,\n"
        "file arguments): the model options are then refused, and --t-end, if given, cuts the\n"
        "span the files share.",
    .epilog =
        "exit codes: 0 success, 1 run-time failure (ffmpeg missing or failing, an incomplete\n"
        "file; a divergence: the movie up to it is written), 2 bad usage or input",
    .uses = movie_uses,
    .nuses = CLI_COUNT(movie_uses),
    .args_role = "trajectory file",
    .run = cmd_movie,
};

/* ---------------------------------------------------------------- options */

static int add_file(movie_options *o, const char *name, size_t len) {
    if (o->nfiles == MOVIE_MAX_PANELS)
        return cli_usage_error("--from", "at most %d files", MOVIE_MAX_PANELS);
    o->files[o->nfiles] = strndup(name, len);
    if (!o->files[o->nfiles])
        return cli_runtime_error("out of memory");
    o->nfiles++;
    return 0;
}

/* One --from value: a file name, or "A,B,..." split into files when no file of the whole name
 * exists and every part does (the documented rule; anything else would guess). */
static int add_from(movie_options *o, const char *v) {
    struct stat sb;
    if (!*v)
        return cli_usage_error("--from", "empty file name");
    if (!strchr(v, ',') || stat(v, &sb) == 0)
        return add_file(o, v, strlen(v));
    for (const char *p = v;; p++) {
        size_t len = strcspn(p, ",");
        char *part = strndup(p, len);
        int e = !part  ? cli_runtime_error("out of memory")
                : !len ? cli_usage_error("--from", "'%s': an empty name between commas", v)
                : stat(part, &sb) != 0
                    ? cli_usage_error("--from", "neither '%s' nor its part '%s' exists", v, part)
                    : add_file(o, p, len);
        free(part);
        if (e)
            return e;
        p += len;
        if (!*p)
            return 0;
    }
}

/* The tables into o: the values, then the files (--from values by the comma rule, then the
 * arguments, never split) and the rules between options. 0, CLI_HELP_SHOWN or an exit code. */
static int parse_options(int argc, char **argv, movie_options *o) {
    cli_run_opts r;
    cli_run_opts_default(&r);
    r.p.n = 50;
    r.p.delay.mu = 2.0;
    r.t_end = 45.0;
    movie_own own = {.frame_every = 0.15, .fps = 20, .output = "movie.mp4"};
    void *bases[] = {&r, &own, &r, &own, &own, &r, &r};
    cli_args rest = {0, NULL};
    cli_given given;
    int rc = cli_parse_given(&cli_cmd_movie, bases, argc, argv, &rest, &given);
    o->p = r.p;
    if (!rc)
        rc = cli_graph_load(&o->p, r.graph_file, r.n_given, &o->graph);
    o->sigma = own.sigma; /* o owns it now (cmd_movie frees it) */
    own.sigma = NULL;
    o->npanels = own.nsigma;
    o->t_end = r.t_end;
    o->t_end_given = cli_first_given(&given, "t-end") != NULL;
    o->frame_every = own.frame_every;
    o->frame_every_given = own.frame_every_given;
    o->fps = own.fps;
    o->width = own.width;
    o->height = own.height;
    o->output = own.output;
    o->csv = own.csv;
    o->quiet = r.quiet;
    o->gif = cli_has_ext(own.output, ".gif");
    for (size_t k = 0; !rc && k < own.nfrom; k++)
        rc = add_from(o, own.from[k]);
    for (int k = 0; !rc && k < rest.nargs; k++)
        rc = add_file(o, rest.args[k], strlen(rest.args[k]));
    cli_release(&cli_cmd_movie, bases);
    if (rc)
        return rc;
    if (o->npanels > MOVIE_MAX_PANELS)
        return cli_usage_error("--sigma", "at most %d panels, got %zu values", MOVIE_MAX_PANELS,
                               o->npanels);
    if (!(o->t_end > 0.0))
        return cli_usage_error("--t-end", "must be > 0 for a movie, got %g", o->t_end);
    const cli_option *model = cli_first_given(&given, MOVIE_MODEL_OPTIONS);
    if (o->nfiles && model)
        return cli_usage_error(NULL,
                               "--%s: cannot be combined with --from (the files hold their "
                               "own parameters)",
                               model->name);
    if (o->nfiles && o->csv)
        return cli_usage_error("--csv", "the panel summary is written for runs, not with --from");
    return 0;
}

/* ---------------------------------------------------------------- summary */

static int write_csv(const movie_options *o, const movie_frames *m) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--csv", o->csv, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "panel,sigma,mu,a,n,state,mean_distance,com_speed\n");
    for (size_t k = 0; k < m->npanels; k++)
        fprintf(f, "%zu,%.17g,%.17g,%.17g,%zu,%s,%.17g,%.17g\n", k + 1, m->sigma[k], m->mu[k],
                m->a[k], m->n[k], m->state[k], m->mean_distance[k], m->com_speed[k]);
    return cli_atomic_close(f, "--csv", o->csv, tmp, 1);
}

static void report(const movie_options *o, const movie_frames *m, int w, int h) {
    if (!o->quiet) {
        fprintf(stderr, "wrote %s: %zu frames at %d fps (%.2f s), %dx%d, t = %g to %g\n", o->output,
                m->nframes, o->fps, (double)m->nframes / o->fps, w, h, m->times[0],
                m->times[m->nframes - 1]);
        for (size_t k = 0; k < m->npanels; k++)
            if (m->state[k][0])
                fprintf(stderr, "  panel %zu (sigma = %g): final state %s\n", k + 1, m->sigma[k],
                        m->state[k]);
    }
}

/* ---------------------------------------------------------------- the command */

/* Size checks and ffmpeg before any work; the default width is 640 per panel. */
static int check_setup(movie_options *o, int *w, int *h) {
    static const double default_sigma[2] = {0.1, 0.3};
    if (!o->sigma) {
        o->sigma = malloc(sizeof default_sigma);
        if (!o->sigma)
            return cli_runtime_error("out of memory");
        memcpy(o->sigma, default_sigma, sizeof default_sigma);
        o->npanels = 2;
    }
    size_t npanels = o->nfiles ? o->nfiles : o->npanels;
    *w = o->width ? o->width : 640 * (int)npanels;
    *h = o->height ? o->height : 640;
    if (!o->gif && (*w % 2 || *h % 2))
        return cli_usage_error("--size",
                               "H.264 (yuv420p) needs an even width and height, got %dx%d", *w, *h);
    if ((size_t)*w / npanels < 120)
        return cli_usage_error("--size", "%d pixels are too narrow for %zu panels", *w, npanels);
    /* --output and --csv were checked by cli_parse (writable, no collision). */
    if (!movie_ffmpeg_available())
        return cli_runtime_error("ffmpeg not found on PATH; the movie needs it (Debian: apt-get "
                                 "install ffmpeg)");
    return 0;
}

int cmd_movie(int argc, char **argv) {
    movie_options o;
    movie_frames m;
    int rc, w = 0, h = 0;

    memset(&o, 0, sizeof o); /* the defaults are parse_options' */
    memset(&m, 0, sizeof m);
    rc = parse_options(argc, argv, &o);
    if (rc == CLI_HELP_SHOWN)
        rc = DS_EXIT_OK;
    else if (!rc && !(rc = check_setup(&o, &w, &h))) {
        cli_catch_signals();
        rc = o.nfiles ? movie_frames_from_files(&o, &m) : movie_frames_from_runs(&o, &m);
        if (!rc)
            rc = movie_encode(&o, &m, w, h);
        if (!rc && o.csv && (rc = write_csv(&o, &m)) != 0)
            (void)unlink(o.output); /* all or none: the movie goes with its summary (issue 30) */
        if (!rc)
            report(&o, &m, w, h);
        if (!rc && m.diverged)
            rc = m.div_file ? cli_runtime_error("movie: '%s' diverged at t = %g; the movie stops "
                                                "at t = %g, its last frame before",
                                                m.div_file, m.div_time, m.times[m.nframes - 1])
                            : cli_runtime_error("movie: the run with sigma = %g diverged at t = "
                                                "%g; the movie stops at t = %g, its last frame "
                                                "before",
                                                m.div_sigma, m.div_time, m.times[m.nframes - 1]);
    }
    movie_frames_free(&m);
    free(o.sigma);
    free(o.graph);
    for (size_t k = 0; k < o.nfiles; k++)
        free(o.files[k]);
    return rc;
}
