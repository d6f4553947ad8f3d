/*
 * cmd_view.c - `delayswarm view RUN.h5 [RUN2.h5] --output view.html`: one self-contained HTML
 * page (cli/view/template.html, embedded at build time) that plays stored trajectories in the
 * browser: play and pause, a time slider, speed, velocity arrows, colour by agent, speed or mean
 * delay, trails, zoom and pan, the parameters, and <dr>, |V| and the polarization under each
 * run with a cursor at the current time. Two runs play side by side at the same model time.
 *
 * How a trajectory is stored in the page (each run's arrays base64 in one JSON object):
 *   - positions: each coordinate quantised to 16 bits over the run's extent (its error at most
 *     1/131070 of the extent), frame 0 as is and every later frame as its difference to the one
 *     before (mod 2^16), the low bytes of all values first and the high bytes after, then
 *     deflated (gzip; the browser's DecompressionStream inflates it). Differences of a smooth
 *     trajectory are small, so their high bytes are nearly constant and compress away;
 *   - velocities: 8 bits per component over the largest speed, differenced and deflated the same;
 *   - times, each agent's mean delay and the three observables: float32.
 * At most --max-frames frames (default 4000) are kept, evenly thinned; a diverged run stops at
 * its last finite frame. N = 150 and 3000 frames take about 2 MB (docs in README "Viewer").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delayswarm.h"
#include "options.h"
#include "progress.h"
#include "errors.h"
#include "output_file.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

extern const unsigned char cli_view_template[];
extern const size_t cli_view_template_len;

typedef struct {
    const char *output;
    size_t max_frames;
    int force;
} view_opts;

static const cli_option view_opt_table[] = {
    {.name = "output",
     .letter = 'o',
     .kind = CLI_OUTPUT,
     .off = offsetof(view_opts, output),
     .metavar = "FILE.html",
     .ext = ".html .htm",
     .def = "",
     .help = "the page, required (one file, no network needed)"},
    {.name = "max-frames",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(2, 100000),
     .off = offsetof(view_opts, max_frames),
     .metavar = "K",
     .help = "keep at most K frames of each run, evenly thinned"},
    {.name = "force",
     .kind = CLI_FLAG,
     .off = offsetof(view_opts, force),
     .help = "replace output files that exist (without it an existing output is refused)"},
};
static const cli_group view_group = {"output", view_opt_table, CLI_COUNT(view_opt_table)};
static const cli_use view_uses[] = {{&view_group, NULL}};

const cli_command cli_cmd_view = {
    .name = "view",
    .summary = "an interactive HTML player of stored trajectories",
    .usage = "RUN.h5 [RUN2.h5] --output FILE.html [--max-frames K]",
    .description =
        "Writes one self-contained HTML page that plays the H5MD trajectories written by\n"
        "simulate --output (two side by side at the same model time): play, pause, a time\n"
        "slider, speed, velocity arrows, colour by agent, speed or mean delay, trails, zoom\n"
        "and pan, the parameters, and <dr>, |V| and the polarization against time.",
    .uses = view_uses,
    .nuses = CLI_COUNT(view_uses),
    .epilog = "exit codes: 0 success, 1 run-time failure (I/O), 2 bad usage or input (not a "
              "trajectory)",
    .args_role = "input file",
    .run = cmd_view,
};

/* ---------------------------------------------------------------- encoding */

static const char B64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void put_b64(FILE *f, const unsigned char *p, size_t n) {
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16 | (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        char c[4] = {B64[v >> 18 & 63], B64[v >> 12 & 63], i + 1 < n ? B64[v >> 6 & 63] : '=',
                     i + 2 < n ? B64[v & 63] : '='};
        fwrite(c, 1, 4, f);
    }
}

/* n bytes deflated in gzip format and written as a base64 string; 0, or -1 (zlib failed or out
 * of memory). */
static int put_gzip_b64(FILE *f, const unsigned char *p, size_t n) {
    z_stream z;
    memset(&z, 0, sizeof z);
    if (deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
        return -1;
    uLong cap = deflateBound(&z, (uLong)n);
    unsigned char *out = malloc(cap);
    int ok = out != NULL && n <= UINT32_MAX;
    if (ok) {
        z.next_in = (Bytef *)p;
        z.avail_in = (uInt)n;
        z.next_out = out;
        z.avail_out = (uInt)cap;
        ok = deflate(&z, Z_FINISH) == Z_STREAM_END;
    }
    if (ok) {
        fputc('"', f);
        put_b64(f, out, z.total_out);
        fputc('"', f);
    }
    deflateEnd(&z);
    free(out);
    return ok ? 0 : -1;
}

static void put_f32(FILE *f, const double *v, size_t n, size_t stride) {
    unsigned char *b = malloc(4 * (n ? n : 1));
    for (size_t i = 0; b && i < n; i++) {
        float x = (float)v[i * stride];
        memcpy(b + 4 * i, &x, 4);
    }
    fputc('"', f);
    if (b)
        put_b64(f, b, 4 * n);
    fputc('"', f);
    free(b);
}

/* ---------------------------------------------------------------- one run */

#define MAX_VALUES 50000000.0 /* agents x kept frames: 0.8 GB of doubles at most */

typedef struct {
    const char *path;
    size_t n, frames, stride; /* kept frames: every stride-th stored one */
    double *pos, *vel, *time, *dmean, *md, *pol, *speed;
    double extent[4], vmax;
    char params[320]; /* the JSON object of the file's model parameters, read with the frames */
} view_run;

static void run_free(view_run *r) {
    free(r->pos);
    free(r->vel);
    free(r->time);
    free(r->dmean);
    free(r->md);
    free(r->pol);
    free(r->speed);
}

/* The kept frames up to the first one that is not finite, with their extent and largest speed;
 * -1 when the first is not finite, an exit code (said) when a frame cannot be read. */
static int read_frames(view_run *r, const ds_trajectory *t, size_t stored) {
    const size_t m = 2 * r->n;
    r->extent[0] = r->extent[2] = INFINITY;
    r->extent[1] = r->extent[3] = -INFINITY;
    r->vmax = 0.0;
    size_t k = 0;
    for (; k < r->frames; k++) {
        size_t s = k * r->stride < stored ? k * r->stride : stored - 1;
        double *p = r->pos + k * m, *v = r->vel + k * m;
        ds_status st = ds_trajectory_read(t, s, p, v);
        if (st == DS_ERR_NOMEM)
            return cli_runtime_error("%s: out of memory", r->path);
        if (st != DS_OK) /* not a frame to stop at: the read failed (issue 30, the h5 class) */
            return cli_exit_code(st) == DS_EXIT_USAGE
                       ? cli_usage_error(r->path, "frame %zu cannot be read", s)
                       : cli_runtime_error("%s: frame %zu cannot be read", r->path, s);
        int finite = 1;
        for (size_t i = 0; finite && i < m; i++)
            finite = isfinite(p[i]) && isfinite(v[i]);
        if (!finite)
            break;
        r->time[k] = ds_trajectory_time(t, s);
        for (size_t i = 0; i < r->n; i++) {
            r->extent[0] = fmin(r->extent[0], p[2 * i]);
            r->extent[1] = fmax(r->extent[1], p[2 * i]);
            r->extent[2] = fmin(r->extent[2], p[2 * i + 1]);
            r->extent[3] = fmax(r->extent[3], p[2 * i + 1]);
            r->vmax = fmax(r->vmax, fmax(fabs(v[2 * i]), fabs(v[2 * i + 1])));
        }
    }
    r->frames = k;
    for (int a = 0; a < 4; a += 2) /* a degenerate extent (one agent at rest) gets width 1 */
        if (!(r->extent[a + 1] > r->extent[a])) {
            r->extent[a] -= 0.5;
            r->extent[a + 1] += 0.5;
        }
    return k >= 1 ? 0 : -1;
}

/* An observable series at the kept frames (NaN where the file has none). */
/* One observable series at the kept frames (NaN where the file has none); an exit code (said)
 * when it cannot be read: out of memory, or a series that is there but cannot be read (before:
 * NaN with exit 0, a page quietly without it when an HDF5 call failed). */
static int read_series(view_run *r, const ds_trajectory *t, const char *name, double *out) {
    size_t stored = ds_trajectory_frames(t), dim = 0;
    double *all = NULL;
    for (size_t k = 0; k < r->frames; k++)
        out[k] = NAN;
    ds_status st = ds_trajectory_series(t, name, NULL, 0, &dim);
    if (st == DS_OK && !(all = malloc(stored * dim * sizeof *all)))
        st = DS_ERR_NOMEM;
    if (st == DS_OK)
        st = ds_trajectory_series(t, name, all, stored * dim, &dim);
    if (st == DS_OK)
        for (size_t k = 0; k < r->frames; k++) {
            const double *x = all + k * r->stride * dim;
            out[k] = dim == 2 ? hypot(x[0], x[1]) : x[0];
        }
    free(all);
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("%s: out of memory", r->path);
    if (st != DS_OK && st != DS_ERR_NOT_FOUND)
        return cli_exit_code(st) == DS_EXIT_USAGE
                   ? cli_usage_error(r->path, "its series '%s' cannot be read: %s", name,
                                     ds_strerror(st))
                   : cli_runtime_error("%s: its series '%s' cannot be read", r->path, name);
    return 0;
}

/* The model parameters the file has (absent or not finite ones left out) into r->params, while
 * the file is open once: a second open could fail where the first did not. DS_ERR_NOMEM when a
 * read failed for memory. */
static ds_status read_params(view_run *r, const ds_trajectory *t) {
    static const char *const names[] = {"n", "a", "mu", "sigma", "dt", "seed", "delay_seed"};
    size_t at = 0;
    r->params[at++] = '{';
    for (size_t q = 0; q < sizeof names / sizeof names[0]; q++) {
        double x;
        ds_status st = ds_trajectory_param(t, names[q], &x);
        if (st == DS_ERR_NOMEM)
            return st;
        if (st == DS_OK && isfinite(x))
            at += (size_t)snprintf(r->params + at, sizeof r->params - at, "%s\"%s\":%.6g",
                                   at > 1 ? "," : "", names[q], x);
    }
    snprintf(r->params + at, sizeof r->params - at, "}"); /* 7 x at most 36 bytes: it fits */
    return DS_OK;
}

static int run_load(view_run *r, const char *path, size_t max_frames) {
    ds_trajectory *t = NULL;
    ds_status st = ds_trajectory_open(path, &t);
    if (st == DS_ERR_EXTERNAL) /* an HDF5 call failed for an I/O error: the machine's failure */
        return cli_runtime_error("%s: cannot be read (an HDF5 call failed for an I/O error)", path);
    if (st != DS_OK)
        return st == DS_ERR_NOMEM ? cli_runtime_error("%s: out of memory", path)
                                  : cli_usage_error(path, "%s",
                                                    st == DS_ERR_IO ? "cannot be opened as HDF5"
                                                                    : "not an H5MD trajectory "
                                                                      "of delayswarm");
    size_t stored = ds_trajectory_frames(t);
    r->path = path;
    r->n = ds_trajectory_n(t);
    r->stride = (stored + max_frames - 1) / max_frames;
    r->frames = (stored + r->stride - 1) / r->stride;
    if ((double)r->n * (double)r->frames > MAX_VALUES) {
        ds_trajectory_free(t);
        return cli_usage_error("--max-frames",
                               "%s: %zu agents x %zu frames is too much for a "
                               "page; keep fewer frames",
                               path, r->n, r->frames);
    }
    const size_t m = 2 * r->n * r->frames;
    r->pos = malloc(m * sizeof *r->pos);
    r->vel = malloc(m * sizeof *r->vel);
    r->time = malloc(r->frames * sizeof *r->time);
    r->md = malloc(r->frames * sizeof *r->md);
    r->pol = malloc(r->frames * sizeof *r->pol);
    r->speed = malloc(r->frames * sizeof *r->speed);
    r->dmean = calloc(r->n, sizeof *r->dmean);
    int rc = 0;
    if (!r->pos || !r->vel || !r->time || !r->md || !r->pol || !r->speed || !r->dmean)
        rc = cli_runtime_error("%s: out of memory", path);
    else if ((rc = read_frames(r, t, stored)) == -1)
        rc = cli_usage_error(path, "its first frame is not finite (a diverged run)");
    if (!rc && !(rc = read_series(r, t, "mean_distance", r->md)) &&
        !(rc = read_series(r, t, "polarization", r->pol)))
        rc = read_series(r, t, "center_of_mass_velocity", r->speed);
    if (!rc) {
        ds_status dst = ds_trajectory_delay_means(t, r->dmean);
        if (dst == DS_ERR_NOT_FOUND)
            memset(r->dmean, 0, r->n * sizeof *r->dmean); /* no matrix: one colour */
        if (dst != DS_OK && dst != DS_ERR_NOT_FOUND && dst != DS_ERR_NOMEM)
            rc =
                cli_exit_code(dst) == DS_EXIT_USAGE
                    ? cli_usage_error(path, "its delay matrix cannot be read: %s", ds_strerror(dst))
                    : cli_runtime_error("%s: its delay matrix cannot be read", path);
        else if (dst == DS_ERR_NOMEM || read_params(r, t) != DS_OK)
            rc = cli_runtime_error("%s: out of memory", path);
    }
    ds_trajectory_free(t);
    return rc;
}

/* ---------------------------------------------------------------- the page */

/* Positions as 16-bit differences, split in low and high bytes (the header says why). */
static int put_positions(FILE *f, const view_run *r) {
    const size_t m = 2 * r->n, count = m * r->frames;
    unsigned char *b = malloc(2 * count);
    uint16_t *prev = calloc(m, sizeof *prev);
    int rc = b && prev ? 0 : -1;
    for (size_t k = 0; !rc && k < r->frames; k++)
        for (size_t i = 0; i < m; i++) {
            const double *e = r->extent + (i % 2 ? 2 : 0);
            double u = (r->pos[k * m + i] - e[0]) / (e[1] - e[0]);
            uint16_t q = (uint16_t)lround(fmin(1.0, fmax(0.0, u)) * 65535.0),
                     d = (uint16_t)(q - prev[i]);
            prev[i] = q;
            b[k * m + i] = (unsigned char)(d & 0xff);
            b[count + k * m + i] = (unsigned char)(d >> 8);
        }
    if (!rc)
        rc = put_gzip_b64(f, b, 2 * count);
    free(b);
    free(prev);
    return rc;
}

/* Velocities as 8-bit differences over the largest component. */
static int put_velocities(FILE *f, const view_run *r) {
    const size_t m = 2 * r->n, count = m * r->frames;
    unsigned char *b = malloc(count ? count : 1);
    signed char *prev = calloc(m, 1);
    int rc = b && prev ? 0 : -1;
    double scale = r->vmax > 0.0 ? 127.0 / r->vmax : 0.0;
    for (size_t k = 0; !rc && k < r->frames; k++)
        for (size_t i = 0; i < m; i++) {
            signed char q = (signed char)lround(r->vel[k * m + i] * scale);
            b[k * m + i] = (unsigned char)(q - prev[i]);
            prev[i] = q;
        }
    if (!rc)
        rc = put_gzip_b64(f, b, count);
    free(b);
    free(prev);
    return rc;
}

/* The file's name without its directories, JSON-escaped. */
static void put_name(FILE *f, const char *path) {
    const char *s = strrchr(path, '/');
    fputc('"', f);
    for (s = s ? s + 1 : path; *s; s++)
        if (*s == '"' || *s == '\\' || *s == '<')
            fprintf(f, "\\u%04x", (unsigned char)*s);
        else if ((unsigned char)*s >= 0x20)
            fputc(*s, f);
    fputc('"', f);
}

static int put_run(FILE *f, const view_run *r) {
    fputs("{\"name\":", f);
    put_name(f, r->path);
    fprintf(f, ",\"n\":%zu,\"frames\":%zu,\"extent\":[%.17g,%.17g,%.17g,%.17g],\"vmax\":%.17g",
            r->n, r->frames, r->extent[0], r->extent[1], r->extent[2], r->extent[3],
            r->vmax > 0.0 ? r->vmax : 1.0);
    fputs(",\"params\":", f);
    fputs(r->params, f);
    fputs(",\"times\":", f);
    put_f32(f, r->time, r->frames, 1);
    fputs(",\"delay_means\":", f);
    put_f32(f, r->dmean, r->n, 1);
    fputs(",\"obs\":{\"mean_distance\":", f);
    put_f32(f, r->md, r->frames, 1);
    fputs(",\"com_speed\":", f);
    put_f32(f, r->speed, r->frames, 1);
    fputs(",\"polarization\":", f);
    put_f32(f, r->pol, r->frames, 1);
    fputs("},\"pos\":", f);
    if (put_positions(f, r) != 0)
        return -1;
    fputs(",\"vel\":", f);
    if (put_velocities(f, r) != 0)
        return -1;
    fputs("}", f);
    return 0;
}

/* The template with the runs' JSON array in place of its marker. */
static int write_page(FILE *f, const view_run *runs, size_t nruns) {
    static const char marker[] = "/*DELAYSWARM-DATA*/";
    const char *tpl = (const char *)cli_view_template;
    const char *at = NULL;
    for (size_t i = 0; i + sizeof marker - 1 <= cli_view_template_len && !at; i++)
        if (!memcmp(tpl + i, marker, sizeof marker - 1))
            at = tpl + i;
    if (!at)
        return -1;
    fwrite(tpl, 1, (size_t)(at - tpl), f);
    fputc('[', f);
    for (size_t k = 0; k < nruns; k++) {
        if (k)
            fputc(',', f);
        if (put_run(f, &runs[k]) != 0)
            return -1;
    }
    fputc(']', f);
    const char *rest = at + sizeof marker - 1;
    fwrite(rest, 1, cli_view_template_len - (size_t)(rest - tpl), f);
    return ferror(f) ? -1 : 0;
}

int cmd_view(int argc, char **argv) {
    view_opts o = {.output = NULL, .max_frames = 4000};
    void *bases[] = {&o};
    cli_args in = {0, NULL};
    int rc = cli_parse(&cli_cmd_view, bases, argc, argv, &in);
    if (rc)
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    if (!o.output)
        return cli_usage_error("--output", "the page to write is required");
    if (in.nargs < 1 || in.nargs > 2)
        return cli_usage_error(NULL, "view: give one or two trajectory files (H5MD)");
    view_run runs[2];
    memset(runs, 0, sizeof runs);
    for (int k = 0; k < in.nargs && !rc; k++)
        rc = run_load(&runs[k], in.args[k], o.max_frames);
    char *tmp = NULL;
    FILE *f = rc ? NULL : cli_atomic_open("--output", o.output, &tmp);
    if (!rc && !f)
        rc = DS_EXIT_RUNTIME;
    if (f) {
        int ok = write_page(f, runs, (size_t)in.nargs) == 0 && !cli_interrupted();
        rc = cli_atomic_close(f, "--output", o.output, tmp, ok);
        if (!rc && !ok)
            rc = cli_runtime_error("--output: cannot write '%s'", o.output);
    }
    for (int k = 0; k < 2; k++)
        run_free(&runs[k]);
    return rc;
}
