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
 */
#include "commands.h"
#include "movie.h"
#include "runio.h"
#include "util.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void help(FILE *f) {
    fprintf(f,
            "usage: delayswarm movie [options]\n"
            "       delayswarm movie --from FILE.h5 [--from FILE2.h5 ...] [options]\n"
            "       delayswarm movie [options] FILE.h5 [FILE2.h5 ...]\n\n"
            "The paper's appendix movie: one panel per sigma, side by side, agents as dots with\n"
            "velocity arrows, fixed axes per panel, encoded by ffmpeg (H.264 MP4 or GIF).\n\n"
            "model (one run per panel, the same initial condition in each):\n"
            "      --sigma LIST       tau_1 of each panel, comma-separated (default 0.1,0.3)\n"
            "      --mu M             tau_0 (default 2)\n"
            "  -a, --coupling A       coupling a (default 2)\n"
            "  -N, --agents N         agents (default 50)\n"
            "      --seed K           initial-condition seed (default 1)\n"
            "      --delay-seed K     delay seed (default 1)\n"
            "      --dt H             step (default 0.01)\n"
            "      --t-end T          final time (default 45; with --from: the files' end)\n"
            "input instead of runs (at most 8 files, one panel each, in the order given):\n"
            "      --from FILE        an H5MD trajectory (simulate --output); repeat it, or\n"
            "                         give the files as arguments. --from A,B means the files\n"
            "                         A and B only when no file 'A,B' exists and both A and B\n"
            "                         do; arguments and other names are never split\n"
            "movie:\n"
            "      --frame-every T    time between frames (default 0.15; with --from: every\n"
            "                         stored frame)\n"
            "      --fps F            frames per second (default 20)\n"
            "      --size WxH         pixels (default 640 per panel x 640; even for MP4)\n"
            "      --output FILE      .mp4 (H.264, yuv420p) or .gif (default movie.mp4)\n"
            "      --csv FILE         one row per panel: panel,sigma,mu,a,n,state,\n"
            "                         mean_distance,com_speed (over the last 20%% of the run;\n"
            "                         runs only, not with --from)\n"
            "  -q, --quiet            no progress on stderr\n"
            "  -h, --help             this text\n\n"
            "exit codes: 0 success, 1 run-time failure (ffmpeg missing or failing, an incomplete\n"
            "file; a divergence: the movie up to it is written), 2 bad usage or input\n");
}

enum {
    OPT_SIGMA = 256,
    OPT_MU,
    OPT_SEED,
    OPT_DSEED,
    OPT_DT,
    OPT_TEND,
    OPT_FROM,
    OPT_FEVERY,
    OPT_FPS,
    OPT_SIZE,
    OPT_OUTPUT,
    OPT_CSV
};

static const struct option longopts[] = {
    {"sigma", required_argument, NULL, OPT_SIGMA},
    {"mu", required_argument, NULL, OPT_MU},
    {"coupling", required_argument, NULL, 'a'},
    {"agents", required_argument, NULL, 'N'},
    {"seed", required_argument, NULL, OPT_SEED},
    {"delay-seed", required_argument, NULL, OPT_DSEED},
    {"dt", required_argument, NULL, OPT_DT},
    {"t-end", required_argument, NULL, OPT_TEND},
    {"from", required_argument, NULL, OPT_FROM},
    {"frame-every", required_argument, NULL, OPT_FEVERY},
    {"fps", required_argument, NULL, OPT_FPS},
    {"size", required_argument, NULL, OPT_SIZE},
    {"output", required_argument, NULL, OPT_OUTPUT},
    {"csv", required_argument, NULL, OPT_CSV},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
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

/* The model options, each remembered as the first one given (refused with --from). */
static int parse_model(int c, movie_options *o, const char **model) {
    int e = 0;
    switch (c) {
    case OPT_SIGMA:
        free(o->sigma);
        o->sigma = NULL;
        e = cli_parse_values("--sigma", optarg, &o->sigma, &o->npanels);
        if (!e && o->npanels > MOVIE_MAX_PANELS)
            e = cli_usage_error("--sigma", "at most %d panels, got %zu values", MOVIE_MAX_PANELS,
                                o->npanels);
        for (size_t k = 0; !e && k < o->npanels; k++)
            if (!(o->sigma[k] >= 0.0))
                e = cli_usage_error("--sigma", "must be >= 0, got %g", o->sigma[k]);
        *model = "--sigma";
        break;
    case OPT_MU:
        e = cli_parse_double("--mu", optarg, 0, &o->p.delay.mu);
        *model = "--mu";
        break;
    case 'a':
        e = cli_parse_double("--coupling", optarg, 0, &o->p.a);
        *model = "--coupling";
        break;
    case 'N':
        e = cli_parse_size("--agents", optarg, 2, &o->p.n);
        *model = "--agents";
        break;
    case OPT_SEED:
        e = cli_parse_u64("--seed", optarg, &o->p.seed);
        *model = "--seed";
        break;
    case OPT_DSEED:
        e = cli_parse_u64("--delay-seed", optarg, &o->p.delay_seed);
        *model = "--delay-seed";
        break;
    case OPT_DT:
        e = cli_parse_double("--dt", optarg, 0, &o->p.dt);
        if (!e && !(o->p.dt > 0.0))
            e = cli_usage_error("--dt", "must be > 0, got %s", optarg);
        *model = "--dt";
        break;
    default:
        return -1;
    }
    return e;
}

/* The movie and input options; -1 for an option that is not one of them. */
static int parse_movie(int c, movie_options *o) {
    int e = 0;
    switch (c) {
    case OPT_TEND:
        e = cli_parse_double("--t-end", optarg, 0, &o->t_end);
        if (!e && !(o->t_end > 0.0))
            e = cli_usage_error("--t-end", "must be > 0, got %s", optarg);
        o->t_end_given = 1;
        break;
    case OPT_FROM:
        e = add_from(o, optarg);
        break;
    case OPT_FEVERY:
        e = cli_parse_double("--frame-every", optarg, 0, &o->frame_every);
        if (!e && !(o->frame_every > 0.0))
            e = cli_usage_error("--frame-every", "must be > 0, got %s", optarg);
        o->frame_every_given = 1;
        break;
    case OPT_FPS:
        e = cli_parse_int("--fps", optarg, 1, 120, &o->fps);
        break;
    case OPT_SIZE:
        e = cli_parse_geometry("--size", optarg, 64, 8192, &o->width, &o->height);
        break;
    case OPT_OUTPUT:
        o->output = optarg;
        break;
    case OPT_CSV:
        o->csv = optarg;
        break;
    case 'q':
        o->quiet = 1;
        break;
    default:
        return -1;
    }
    return e;
}

static int parse_options(int argc, char **argv, movie_options *o) {
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":N:a:qh", longopts, NULL)) != -1) {
        const char *model = NULL;
        if (c == 'h') {
            help(stdout);
            return -1;
        }
        int e = parse_model(c, o, &model);
        if (e == -1)
            e = parse_movie(c, o);
        if (e == -1)
            return cli_getopt_error(argv, c, "movie");
        if (e)
            return e;
        if (model && !o->model_option)
            o->model_option = model;
    }
    for (; optind < argc; optind++) /* trajectory files as arguments: never split */
        if (add_file(o, argv[optind], strlen(argv[optind])))
            return DS_EXIT_USAGE;
    if (cli_has_ext(o->output, ".gif"))
        o->gif = 1;
    else if (!cli_has_ext(o->output, ".mp4"))
        return cli_usage_error(
            "--output", "'%s': the format is taken from the extension: .mp4 or .gif", o->output);
    if (o->nfiles && o->model_option)
        return cli_usage_error(o->model_option, "cannot be combined with --from (the files "
                                                "hold their own parameters)");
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
    return cli_atomic_close(f, "--csv", o->csv, tmp, !ferror(f));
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

static void defaults(movie_options *o) {
    memset(o, 0, sizeof *o);
    o->p = ds_params_default();
    o->p.n = 50;
    o->p.delay.mu = 2.0;
    o->t_end = 45.0;
    o->frame_every = 0.15;
    o->fps = 20;
    o->output = "movie.mp4";
}

/* Size and output checks before any work; the default width is 640 per panel. */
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
    int rc = cli_check_writable("--output", o->output);
    if (!rc && o->csv)
        rc = cli_check_writable("--csv", o->csv);
    if (rc)
        return rc;
    if (!movie_ffmpeg_available())
        return cli_runtime_error("ffmpeg not found on PATH; the movie needs it (Debian: apt-get "
                                 "install ffmpeg)");
    return 0;
}

int cmd_movie(int argc, char **argv) {
    movie_options o;
    movie_frames m;
    int rc, w = 0, h = 0;

    defaults(&o);
    memset(&m, 0, sizeof m);
    rc = parse_options(argc, argv, &o);
    if (rc == -1)
        rc = DS_EXIT_OK;
    else if (!rc && !(rc = check_setup(&o, &w, &h))) {
        cli_catch_signals();
        rc = o.nfiles ? movie_frames_from_files(&o, &m) : movie_frames_from_runs(&o, &m);
        if (!rc)
            rc = movie_encode(&o, &m, w, h);
        if (!rc && o.csv)
            rc = write_csv(&o, &m);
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
    for (size_t k = 0; k < o.nfiles; k++)
        free(o.files[k]);
    return rc;
}
