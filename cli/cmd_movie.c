/*
 * cmd_movie.c - `delayswarm movie`: the paper's appendix movie. One panel per configuration side
 * by side (by default sigma = 0.1 left and 0.3 right, mu = 2, N = 50, t from 0 to 45, the same
 * initial condition in both), agents as dots with velocity arrows, fixed axes per panel taken from
 * the whole run. The runs are done first and their frames kept; the frames are then rendered by
 * the library (ds_frame_render) and piped as raw RGB into Debian's ffmpeg, which writes H.264 MP4
 * (yuv420p) or GIF under a temporary name that is renamed once ffmpeg succeeded. With --from the
 * frames come from H5MD files written by `delayswarm simulate --output`.
 */
#include "commands.h"
#include "delayswarm_movie.h"
#include "runio.h"
#include "util.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAX_PANELS 8
/* Arrows: world length per unit speed, as a fraction of the span of a panel's positions. */
#define ARROW_FRACTION 0.07
/* Frames kept in memory are refused beyond this (bytes). */
#define MAX_FRAME_BYTES (4.0 * 1073741824.0)

static void help(FILE *f) {
    fprintf(f,
            "usage: delayswarm movie [options]\n"
            "       delayswarm movie --from FILE.h5[,FILE2.h5...] [options]\n\n"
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
            "input instead of runs:\n"
            "      --from FILES       H5MD trajectories (simulate --output), one panel each\n"
            "movie:\n"
            "      --frame-every T    time between frames (default 0.15; with --from: every\n"
            "                         stored frame)\n"
            "      --fps F            frames per second (default 20)\n"
            "      --size WxH         pixels (default 640 per panel x 640; even for MP4)\n"
            "      --output FILE      .mp4 (H.264, yuv420p) or .gif (default movie.mp4)\n"
            "  -q, --quiet            no progress on stderr\n"
            "  -h, --help             this text\n\n"
            "exit codes: 0 success, 1 run-time failure (ffmpeg missing or failing, divergence),\n"
            "2 bad usage or input\n");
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
    OPT_OUTPUT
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
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

typedef struct {
    ds_params p;
    double *sigma;
    size_t npanels;
    double t_end;
    int t_end_given;
    const char *model_option; /* first model option given, to refuse it with --from */
    char *from;               /* malloc'ed copy of --from */
    double frame_every;
    int frame_every_given;
    int fps;
    int width, height; /* 0: default */
    const char *output;
    int gif;
    int quiet;
} movie_options;

/* The frames of every panel: pos/vel[panel][frame][n][2], times[frame]. */
typedef struct {
    size_t npanels, nframes, n[MAX_PANELS];
    double *pos[MAX_PANELS], *vel[MAX_PANELS];
    double *times;
    char title[MAX_PANELS][160];
    char state[MAX_PANELS][32];
    double sigma[MAX_PANELS];
} movie_frames;

static void frames_free(movie_frames *m) {
    for (size_t k = 0; k < MAX_PANELS; k++) {
        free(m->pos[k]);
        free(m->vel[k]);
    }
    free(m->times);
}

/* ---------------------------------------------------------------- options */

static int parse_options(int argc, char **argv, movie_options *o) {
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":N:a:qh", longopts, NULL)) != -1) {
        int e = 0;
        const char *model = NULL;
        switch (c) {
        case OPT_SIGMA:
            free(o->sigma);
            o->sigma = NULL;
            e = cli_parse_values("--sigma", optarg, &o->sigma, &o->npanels);
            if (!e && o->npanels > MAX_PANELS)
                e = cli_usage_error("--sigma", "at most %d panels, got %zu values", MAX_PANELS,
                                    o->npanels);
            for (size_t k = 0; !e && k < o->npanels; k++)
                if (!(o->sigma[k] >= 0.0))
                    e = cli_usage_error("--sigma", "must be >= 0, got %g", o->sigma[k]);
            model = "--sigma";
            break;
        case OPT_MU:
            e = cli_parse_double("--mu", optarg, 0, &o->p.delay.mu);
            model = "--mu";
            break;
        case 'a':
            e = cli_parse_double("--coupling", optarg, 0, &o->p.a);
            model = "--coupling";
            break;
        case 'N':
            e = cli_parse_size("--agents", optarg, 2, &o->p.n);
            model = "--agents";
            break;
        case OPT_SEED:
            e = cli_parse_u64("--seed", optarg, &o->p.seed);
            model = "--seed";
            break;
        case OPT_DSEED:
            e = cli_parse_u64("--delay-seed", optarg, &o->p.delay_seed);
            model = "--delay-seed";
            break;
        case OPT_DT:
            e = cli_parse_double("--dt", optarg, 0, &o->p.dt);
            if (!e && !(o->p.dt > 0.0))
                e = cli_usage_error("--dt", "must be > 0, got %s", optarg);
            model = "--dt";
            break;
        case OPT_TEND:
            e = cli_parse_double("--t-end", optarg, 0, &o->t_end);
            if (!e && !(o->t_end > 0.0))
                e = cli_usage_error("--t-end", "must be > 0, got %s", optarg);
            o->t_end_given = 1;
            break;
        case OPT_FROM:
            free(o->from);
            o->from = strdup(optarg);
            if (!o->from)
                return cli_runtime_error("out of memory");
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
        case 'q':
            o->quiet = 1;
            break;
        case 'h':
            help(stdout);
            return -1;
        case ':':
        default:
            return cli_getopt_error(argv, c, "movie");
        }
        if (e)
            return e;
        if (model && !o->model_option)
            o->model_option = model;
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    if (cli_has_ext(o->output, ".gif"))
        o->gif = 1;
    else if (!cli_has_ext(o->output, ".mp4"))
        return cli_usage_error("--output",
                               "'%s': the format is taken from the extension: .mp4 or "
                               ".gif",
                               o->output);
    if (o->from && o->model_option)
        return cli_usage_error(o->model_option, "cannot be combined with --from (the files "
                                                "hold their own parameters)");
    return 0;
}

/* ---------------------------------------------------------------- ffmpeg */

/* 1 if an executable `name` lies on $PATH. */
static int on_path(const char *name) {
    const char *path = getenv("PATH");
    char buf[4096];
    if (!path || !*path)
        return 0;
    while (*path) {
        const char *colon = strchr(path, ':');
        size_t len = colon ? (size_t)(colon - path) : strlen(path);
        if (len == 0)
            snprintf(buf, sizeof buf, "./%s", name);
        else
            snprintf(buf, sizeof buf, "%.*s/%s", (int)len, path, name);
        if (access(buf, X_OK) == 0)
            return 1;
        path += len;
        if (*path == ':')
            path++;
    }
    return 0;
}

/* Appends s to the command in single quotes. */
static void append_quoted(char *cmd, size_t cap, const char *s) {
    size_t len = strlen(cmd);
    if (len + 1 < cap)
        cmd[len++] = '\'';
    for (; *s && len + 5 < cap; s++) {
        if (*s == '\'') {
            memcpy(cmd + len, "'\\''", 4);
            len += 4;
        } else {
            cmd[len++] = *s;
        }
    }
    if (len + 1 < cap)
        cmd[len++] = '\'';
    cmd[len] = '\0';
}

/* The last non-empty line of the ffmpeg log, for the error message. */
static void last_line(const char *log, char *out, size_t cap) {
    FILE *f = fopen(log, "r");
    char line[512];
    out[0] = '\0';
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0])
            snprintf(out, cap, "%s", line);
    }
    fclose(f);
}

/* ---------------------------------------------------------------- frames */

static int make_titles(movie_frames *m, size_t k, double sigma, double mu, double a, size_t n) {
    m->sigma[k] = sigma;
    snprintf(m->title[k], sizeof m->title[k], "#gs = %g,  #gm = %g,  a = %g,  N = %zu", sigma, mu,
             a, n);
    return 0;
}

static int alloc_panel(movie_frames *m, size_t k, size_t n) {
    m->n[k] = n;
    m->pos[k] = malloc(m->nframes * n * 2 * sizeof(double));
    m->vel[k] = malloc(m->nframes * n * 2 * sizeof(double));
    if (!m->pos[k] || !m->vel[k])
        return cli_runtime_error("out of memory for %zu frames of %zu agents", m->nframes, n);
    return 0;
}

/* Runs one swarm per sigma and keeps its frames. */
static int frames_from_runs(const movie_options *o, movie_frames *m) {
    char msg[512];
    double ratio = o->frame_every / o->p.dt;
    uint64_t fsteps = (uint64_t)floor(ratio + 0.5);
    size_t nframes;
    ds_swarm *s = NULL;
    int rc = DS_EXIT_USAGE;
    cli_progress pr;

    if (fsteps < 1 || fabs(ratio - (double)fsteps) > 1e-6 * ratio)
        return cli_usage_error("--frame-every", "%g is not a whole number of steps of --dt %g",
                               o->frame_every, o->p.dt);
    nframes = (size_t)floor(o->t_end / o->frame_every + 1e-9) + 1;
    if ((double)nframes * (double)o->npanels * (double)o->p.n * 32.0 > MAX_FRAME_BYTES)
        return cli_usage_error("--frame-every",
                               "%zu frames of %zu agents in %zu panels would need "
                               "more than 4 GB; use fewer frames",
                               nframes, o->p.n, o->npanels);
    for (size_t k = 0; k < o->npanels; k++) {
        ds_params p = o->p;
        p.delay.sigma = o->sigma[k];
        p.window_t1 = 0.8 * o->t_end;
        p.window_t2 = o->t_end;
        if (ds_params_check(&p, msg, sizeof msg) != DS_OK) {
            const char *colon = strchr(msg, ':');
            char opt[32];
            snprintf(opt, sizeof opt, "--%.*s", colon ? (int)(colon - msg) : 0, msg);
            if (!strcmp(opt, "--n"))
                snprintf(opt, sizeof opt, "--agents");
            else if (!strcmp(opt, "--a"))
                snprintf(opt, sizeof opt, "--coupling");
            return cli_usage_error(opt, "%s", colon ? colon + 2 : msg);
        }
    }
    m->npanels = o->npanels;
    m->nframes = nframes;
    m->times = malloc(nframes * sizeof *m->times);
    if (!m->times)
        return cli_runtime_error("out of memory");
    for (size_t f = 0; f < nframes; f++)
        m->times[f] = (double)f * (double)fsteps * o->p.dt;
    cli_progress_begin(&pr, "movie: runs", o->quiet);
    rc = DS_EXIT_RUNTIME;
    for (size_t k = 0; k < o->npanels; k++) {
        ds_params p = o->p;
        ds_summary sm;
        ds_status st;
        p.delay.sigma = o->sigma[k];
        p.window_t1 = 0.8 * o->t_end;
        p.window_t2 = o->t_end;
        if (alloc_panel(m, k, p.n))
            goto cleanup;
        st = ds_swarm_create(&p, &s);
        if (st != DS_OK) {
            rc = cli_exit_code(st);
            cli_runtime_error("cannot create the swarm: %s", ds_strerror(st));
            goto cleanup;
        }
        for (size_t f = 0; f < nframes; f++) {
            while (ds_swarm_step_count(s) < (uint64_t)f * fsteps) {
                st = ds_swarm_step(s);
                if (st != DS_OK || ds_swarm_stop_reason(s) == DS_STOP_DIVERGED) {
                    cli_runtime_error("the run with sigma = %g diverged at t = %g", p.delay.sigma,
                                      ds_swarm_time(s));
                    goto cleanup;
                }
            }
            if (cli_interrupted()) {
                cli_runtime_error("interrupted; no movie was written");
                goto cleanup;
            }
            ds_swarm_positions(s, m->pos[k] + f * p.n * 2);
            ds_swarm_velocities(s, m->vel[k] + f * p.n * 2);
            cli_progress_update(&pr, ((double)k + (double)(f + 1) / (double)nframes) /
                                         (double)o->npanels);
        }
        make_titles(m, k, p.delay.sigma, p.delay.mu, p.a, p.n);
        if (ds_swarm_summary(s, NULL, &sm) == DS_OK)
            snprintf(m->state[k], sizeof m->state[k], "%s", ds_state_name(sm.state));
        ds_swarm_free(s);
        s = NULL;
    }
    cli_progress_end(&pr);
    rc = 0;
cleanup:
    ds_swarm_free(s);
    return rc;
}

/* The stored frame whose time is nearest t (times ascending). */
static size_t nearest_frame(const ds_trajectory *t, double time) {
    size_t lo = 0, hi = ds_trajectory_frames(t) - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (ds_trajectory_time(t, mid) <= time)
            lo = mid;
        else
            hi = mid;
    }
    return fabs(ds_trajectory_time(t, hi) - time) < fabs(ds_trajectory_time(t, lo) - time) ? hi
                                                                                           : lo;
}

/* Reads the frames from H5MD files, one panel each, on a common clock. */
static int frames_from_files(const movie_options *o, movie_frames *m) {
    ds_trajectory *tr[MAX_PANELS] = {NULL};
    char *files[MAX_PANELS];
    size_t nfiles = 0;
    double t_last = HUGE_VAL, t_first = -HUGE_VAL;
    int rc = DS_EXIT_USAGE;
    char *save = NULL;

    for (char *tok = strtok_r(o->from, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (nfiles == MAX_PANELS) {
            cli_usage_error("--from", "at most %d files", MAX_PANELS);
            goto cleanup;
        }
        files[nfiles++] = tok;
    }
    if (nfiles == 0) {
        cli_usage_error("--from", "no file given");
        goto cleanup;
    }
    for (size_t k = 0; k < nfiles; k++) {
        ds_status st = ds_trajectory_open(files[k], &tr[k]);
        if (st != DS_OK) {
            cli_usage_error("--from", "'%s': %s", files[k],
                            st == DS_ERR_FORMAT ? "not an H5MD trajectory of delayswarm"
                                                : "cannot be opened as an HDF5 file");
            goto cleanup;
        }
        t_first = fmax(t_first, ds_trajectory_time(tr[k], 0));
        t_last = fmin(t_last, ds_trajectory_time(tr[k], ds_trajectory_frames(tr[k]) - 1));
    }
    if (o->t_end_given)
        t_last = fmin(t_last, o->t_end);
    if (!(t_last >= t_first)) {
        cli_usage_error("--from", "the files share no time span");
        goto cleanup;
    }
    m->npanels = nfiles;
    if (o->frame_every_given) {
        m->nframes = (size_t)floor((t_last - t_first) / o->frame_every + 1e-9) + 1;
        m->times = malloc(m->nframes * sizeof *m->times);
        if (!m->times)
            goto oom;
        for (size_t f = 0; f < m->nframes; f++)
            m->times[f] = t_first + (double)f * o->frame_every;
    } else {
        /* Every stored frame of the first file inside the common span. */
        size_t nf = ds_trajectory_frames(tr[0]), c = 0;
        m->times = malloc(nf * sizeof *m->times);
        if (!m->times)
            goto oom;
        for (size_t f = 0; f < nf; f++) {
            double t = ds_trajectory_time(tr[0], f);
            if (t >= t_first - 1e-9 && t <= t_last + 1e-9)
                m->times[c++] = t;
        }
        m->nframes = c;
    }
    if (m->nframes == 0) {
        cli_usage_error("--from", "no frames in the common time span");
        goto cleanup;
    }
    rc = DS_EXIT_RUNTIME;
    for (size_t k = 0; k < nfiles; k++) {
        double a = NAN, mu = NAN, sigma = NAN;
        size_t n = ds_trajectory_n(tr[k]);
        if ((double)m->nframes * (double)n * 32.0 * (double)nfiles > MAX_FRAME_BYTES) {
            rc = cli_usage_error("--frame-every", "the frames would need more than 4 GB");
            goto cleanup;
        }
        if (alloc_panel(m, k, n))
            goto cleanup;
        for (size_t f = 0; f < m->nframes; f++) {
            size_t src = nearest_frame(tr[k], m->times[f]);
            if (ds_trajectory_read(tr[k], src, m->pos[k] + f * n * 2, m->vel[k] + f * n * 2) !=
                DS_OK) {
                cli_runtime_error("--from: cannot read frame %zu of '%s'", src, files[k]);
                goto cleanup;
            }
        }
        (void)ds_trajectory_param(tr[k], "a", &a);
        (void)ds_trajectory_param(tr[k], "mu", &mu);
        (void)ds_trajectory_param(tr[k], "sigma", &sigma);
        make_titles(m, k, sigma, mu, a, n);
    }
    rc = 0;
    goto cleanup;
oom:
    rc = cli_runtime_error("out of memory");
cleanup:
    for (size_t k = 0; k < MAX_PANELS; k++)
        ds_trajectory_free(tr[k]);
    return rc;
}

/* ---------------------------------------------------------------- encoding */

static int encode(const movie_options *o, const movie_frames *m, int width, int height) {
    ds_frame_panel panels[MAX_PANELS];
    double ext[MAX_PANELS][4];
    size_t len = strlen(o->output) + 16;
    char *tmp = malloc(len), *log = malloc(len + 8), cmd[8192], why[512];
    unsigned char *rgb = malloc((size_t)width * (size_t)height * 3);
    FILE *pipe = NULL;
    int rc = DS_EXIT_RUNTIME, status;
    cli_progress pr;

    if (!tmp || !log || !rgb) {
        cli_runtime_error("out of memory");
        goto cleanup;
    }
    snprintf(tmp, len, "%s.tmp", o->output);
    snprintf(log, len + 8, "%s.ffmpeg.log", o->output);
    /* Fixed axes: the extent of each panel over the whole run, arrows included. */
    for (size_t k = 0; k < m->npanels; k++) {
        size_t n = m->n[k];
        double span;
        ds_frame_extent_init(ext[k]);
        ds_frame_extent_add(ext[k], n * m->nframes, m->pos[k], NULL, 0.0);
        span = fmax(ext[k][1] - ext[k][0], ext[k][3] - ext[k][2]);
        panels[k].n = n;
        panels[k].arrow_scale = isfinite(span) && span > 0.0 ? ARROW_FRACTION * span : 0.1;
        for (size_t f = 0; f < m->nframes; f++)
            ds_frame_extent_add(ext[k], n, m->pos[k] + f * n * 2, m->vel[k] + f * n * 2,
                                panels[k].arrow_scale);
        memcpy(panels[k].extent, ext[k], sizeof ext[k]);
        panels[k].title = m->title[k];
    }
    snprintf(cmd, sizeof cmd,
             "ffmpeg -hide_banner -nostats -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d "
             "-r %d -i - -an ",
             width, height, o->fps);
    if (o->gif)
        strcat(cmd, "-vf 'split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse="
                    "dither=sierra2_4a' -loop 0 -f gif ");
    else
        strcat(cmd, "-c:v libx264 -preset medium -crf 20 -pix_fmt yuv420p -movflags +faststart "
                    "-f mp4 ");
    append_quoted(cmd, sizeof cmd, tmp);
    strcat(cmd, " 2>");
    append_quoted(cmd, sizeof cmd, log);
    signal(SIGPIPE, SIG_IGN);
    pipe = popen(cmd, "w");
    if (!pipe) {
        cli_runtime_error("cannot start ffmpeg: %s", strerror(errno));
        goto cleanup;
    }
    cli_progress_begin(&pr, "movie: frames", o->quiet);
    for (size_t f = 0; f < m->nframes; f++) {
        ds_status st;
        for (size_t k = 0; k < m->npanels; k++) {
            panels[k].pos = m->pos[k] + f * m->n[k] * 2;
            panels[k].vel = m->vel[k] + f * m->n[k] * 2;
        }
        st = ds_frame_render(rgb, width, height, panels, m->npanels, m->times[f]);
        if (st != DS_OK) {
            cli_runtime_error("cannot render frame %zu: %s", f, ds_strerror(st));
            goto cleanup;
        }
        if (fwrite(rgb, 1, (size_t)width * (size_t)height * 3, pipe) !=
            (size_t)width * (size_t)height * 3) {
            last_line(log, why, sizeof why);
            cli_runtime_error("ffmpeg stopped reading frames: %s", why[0] ? why : "no message");
            goto cleanup;
        }
        if (cli_interrupted()) {
            cli_runtime_error("interrupted; no movie was written");
            goto cleanup;
        }
        cli_progress_update(&pr, (double)(f + 1) / (double)m->nframes);
    }
    cli_progress_end(&pr);
    status = pclose(pipe);
    pipe = NULL;
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        last_line(log, why, sizeof why);
        cli_runtime_error("ffmpeg failed (exit status %d): %s",
                          status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                          why[0] ? why : "no message");
        goto cleanup;
    }
    if (rename(tmp, o->output) != 0) {
        cli_runtime_error("--output: cannot rename to '%s': %s", o->output, strerror(errno));
        goto cleanup;
    }
    rc = 0;
cleanup:
    if (pipe)
        pclose(pipe);
    if (tmp)
        remove(tmp);
    if (log)
        remove(log);
    free(tmp);
    free(log);
    free(rgb);
    return rc;
}

int cmd_movie(int argc, char **argv) {
    movie_options o;
    movie_frames m;
    int rc, width, height;
    size_t npanels;

    memset(&o, 0, sizeof o);
    memset(&m, 0, sizeof m);
    o.p = ds_params_default();
    o.p.n = 50;
    o.p.delay.mu = 2.0;
    o.t_end = 45.0;
    o.frame_every = 0.15;
    o.fps = 20;
    o.output = "movie.mp4";
    rc = parse_options(argc, argv, &o);
    if (rc == -1) {
        rc = DS_EXIT_OK;
        goto cleanup;
    }
    if (rc)
        goto cleanup;
    if (!o.sigma) {
        o.sigma = malloc(2 * sizeof *o.sigma);
        if (!o.sigma) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        o.sigma[0] = 0.1;
        o.sigma[1] = 0.3;
        o.npanels = 2;
    }
    npanels = o.npanels;
    if (o.from) {
        npanels = 1;
        for (const char *q = o.from; *q; q++)
            npanels += *q == ',';
    }
    width = o.width ? o.width : 640 * (int)(npanels < MAX_PANELS ? npanels : MAX_PANELS);
    height = o.height ? o.height : 640;
    if (!o.gif && (width % 2 || height % 2)) {
        rc = cli_usage_error("--size", "H.264 (yuv420p) needs an even width and height, got %dx%d",
                             width, height);
        goto cleanup;
    }
    if ((size_t)width / npanels < 120) {
        rc = cli_usage_error("--size", "%d pixels are too narrow for %zu panels", width, npanels);
        goto cleanup;
    }
    if ((rc = cli_check_writable("--output", o.output)) != 0)
        goto cleanup;
    if (!on_path("ffmpeg")) {
        rc = cli_runtime_error("ffmpeg not found on PATH; the movie needs it (Debian: apt-get "
                               "install ffmpeg)");
        goto cleanup;
    }
    cli_catch_signals();
    rc = o.from ? frames_from_files(&o, &m) : frames_from_runs(&o, &m);
    if (rc)
        goto cleanup;
    rc = encode(&o, &m, width, height);
    if (rc)
        goto cleanup;
    if (!o.quiet) {
        fprintf(stderr, "wrote %s: %zu frames at %d fps (%.2f s), %dx%d, t = %g to %g\n", o.output,
                m.nframes, o.fps, (double)m.nframes / o.fps, width, height, m.times[0],
                m.times[m.nframes - 1]);
        for (size_t k = 0; k < m.npanels; k++)
            if (m.state[k][0])
                fprintf(stderr, "  panel %zu (sigma = %g): final state %s\n", k + 1, m.sigma[k],
                        m.state[k]);
    }
cleanup:
    frames_free(&m);
    free(o.sigma);
    free(o.from);
    return rc;
}
