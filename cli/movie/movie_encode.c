/*
 * movie_encode.c - `delayswarm movie`'s encoder (movie.h): the library renders each frame
 * (ds_frame_render) and the raw RGB goes into the stdin pipe of Debian's ffmpeg, started with an
 * argument vector (childproc.h: no shell, so any output name reaches it as it is; the name is
 * passed as "file:NAME" so that ffmpeg reads it neither as an option nor as a protocol). ffmpeg's
 * stderr goes to an anonymous temporary file whose last line ends up in the error message.
 *
 * ffmpeg writes OUTPUT.tmp, renamed to OUTPUT only after ffmpeg exited 0 AND the file was
 * checked: not empty, its container complete (GIF: the trailer byte 0x3B; MP4: top-level boxes
 * that tile the file exactly, moov among them) and, when ffprobe is on PATH, the expected number
 * of video packets (one per frame). ffmpeg can exit 0 after its writes failed (a GIF on a full
 * disk), so its exit status alone is not trusted.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "paper/childproc.h"
#include "delayswarm.h"
#include "movie.h"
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

/* ---------------------------------------------------------------- checking what ffmpeg wrote */

/* The last non-empty line of ffmpeg's log, for the error message. */
static void last_line(FILE *log, char *out, size_t cap) {
    char line[512];
    out[0] = '\0';
    if (!log)
        return;
    rewind(log);
    while (fgets(line, sizeof line, log)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0])
            snprintf(out, cap, "%s", line);
    }
}

static uint64_t be(const unsigned char *b, int bytes) {
    uint64_t v = 0;
    for (int k = 0; k < bytes; k++)
        v = v << 8 | b[k];
    return v;
}

/* NULL if the container of f (size bytes) is complete, else what is wrong. GIF: the signature
 * and the trailer byte 0x3B. MP4: top-level boxes (32-bit size, or 1 and a 64-bit size) that
 * tile the file exactly, with a moov box (the index without which nothing plays). */
static const char *container_problem(FILE *f, uint64_t size, int gif) {
    unsigned char b[16];
    if (gif) {
        if (size < 14 || fread(b, 1, 6, f) != 6 || memcmp(b, "GIF8", 4) != 0)
            return "no GIF header";
        if (fseeko(f, -1, SEEK_END) != 0 || fread(b, 1, 1, f) != 1 || b[0] != 0x3B)
            return "no GIF trailer: truncated";
        return NULL;
    }
    int moov = 0;
    for (uint64_t at = 0; at < size;) {
        if (size - at < 8 || fseeko(f, (off_t)at, SEEK_SET) != 0 || fread(b, 1, 16, f) < 8)
            return "an MP4 box is cut off: truncated";
        uint64_t len = be(b, 4);
        if (len == 1)
            len = size - at >= 16 ? be(b + 8, 8) : 0;
        else if (len == 0)
            len = size - at;
        if (len < 8 || len > size - at)
            return "an MP4 box is cut off: truncated";
        moov |= !memcmp(b + 4, "moov", 4);
        at += len;
    }
    return moov ? NULL : "no moov box in the MP4";
}

/* Video packets (= frames) in target according to ffprobe; -1 when ffprobe is not available or
 * says nothing (the container check still applies). */
static long probe_frames(const char *target) {
    FILE *out = tmpfile();
    char line[64] = "", msg[256];
    if (!out)
        return -1;
    char *argv[] = {"ffprobe",
                    "-v",
                    "error",
                    "-count_packets",
                    "-select_streams",
                    "v:0",
                    "-show_entries",
                    "stream=nb_read_packets",
                    "-of",
                    "default=nw=1:nk=1",
                    (char *)target,
                    NULL};
    cli_spawn_io io = cli_spawn_io_default();
    io.stdout_fd = fileno(out);
    io.stderr_path = "/dev/null";
    int rc = cli_run(argv, &io, 1, msg, sizeof msg);
    rewind(out);
    if (rc != 0 || !fgets(line, sizeof line, out))
        line[0] = '\0';
    fclose(out);
    char *end;
    long n = strtol(line, &end, 10);
    return end != line && n >= 0 ? n : -1;
}

/* 0 if tmp (written by ffmpeg as target) is a complete movie of nframes frames. */
static int check_written(const movie_options *o, const char *tmp, const char *target,
                         size_t nframes) {
    struct stat sb;
    FILE *f = fopen(tmp, "rb");
    const char *why = NULL;
    if (!f || fstat(fileno(f), &sb) != 0)
        why = "ffmpeg left no file";
    else if (sb.st_size == 0)
        why = "the file is empty";
    else
        why = container_problem(f, (uint64_t)sb.st_size, o->gif);
    if (f)
        fclose(f);
    if (why)
        return cli_runtime_error("--output: ffmpeg exited 0 but '%s' is incomplete (%s); is the "
                                 "disk full? Nothing was written",
                                 o->output, why);
    long got = probe_frames(target);
    if (got >= 0 && (size_t)got != nframes)
        return cli_runtime_error("--output: ffmpeg exited 0 but '%s' has %ld of %zu frames; is "
                                 "the disk full? Nothing was written",
                                 o->output, got, nframes);
    return 0;
}

/* ---------------------------------------------------------------- encoding */

/* Fixed axes: the extent of each panel over the whole movie, arrows included. */
static void setup_panels(const movie_frames *m, ds_frame_panel *panels) {
    for (size_t k = 0; k < m->npanels; k++) {
        size_t n = m->n[k];
        double ext[4], span;
        ds_frame_extent_init(ext);
        ds_frame_extent_add(ext, n * m->nframes, m->pos[k], NULL, 0.0);
        span = fmax(ext[1] - ext[0], ext[3] - ext[2]);
        panels[k].n = n;
        panels[k].arrow_scale = isfinite(span) && span > 0.0 ? MOVIE_ARROW_FRACTION * span : 0.1;
        for (size_t f = 0; f < m->nframes; f++)
            ds_frame_extent_add(ext, n, m->pos[k] + f * n * 2, m->vel[k] + f * n * 2,
                                panels[k].arrow_scale);
        memcpy(panels[k].extent, ext, sizeof ext);
        panels[k].title = m->title[k];
    }
}

/* ffmpeg's argument vector: raw RGB frames on stdin, the movie to target. */
typedef struct {
    char size[32], fps[16];
    char *argv[40];
} ffmpeg_cmd;

static void ffmpeg_command(ffmpeg_cmd *c, const movie_options *o, int w, int h, char *target) {
    static char *const head[] = {"ffmpeg", "-hide_banner", "-nostats", "-loglevel", "error", "-y",
                                 "-f",     "rawvideo",     "-pix_fmt", "rgb24",     "-s"};
    static char *const gif[] = {"-vf",
                                ("split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse="
                                 "dither=sierra2_4a"),
                                "-loop",
                                "0",
                                "-f",
                                "gif"};
    static char *const mp4[] = {"-c:v",     "libx264", "-preset",   "medium",     "-crf", "20",
                                "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f",   "mp4"};
    size_t n = 0;
    snprintf(c->size, sizeof c->size, "%dx%d", w, h);
    snprintf(c->fps, sizeof c->fps, "%d", o->fps);
    for (size_t k = 0; k < sizeof head / sizeof head[0]; k++)
        c->argv[n++] = head[k];
    c->argv[n++] = c->size;
    c->argv[n++] = "-r";
    c->argv[n++] = c->fps;
    c->argv[n++] = "-i";
    c->argv[n++] = "-";
    c->argv[n++] = "-an";
    for (size_t k = 0; o->gif && k < sizeof gif / sizeof gif[0]; k++)
        c->argv[n++] = gif[k];
    for (size_t k = 0; !o->gif && k < sizeof mp4 / sizeof mp4[0]; k++)
        c->argv[n++] = mp4[k];
    c->argv[n++] = target;
    c->argv[n] = NULL;
}

/* Renders and writes every frame: 0, 1 after a message, or EPIPE when ffmpeg stopped reading
 * (reported by the caller once ffmpeg's exit status and last line are known). */
static int send_frames(const movie_options *o, const movie_frames *m, int w, int h, cli_child *ff) {
    ds_frame_panel panels[MOVIE_MAX_PANELS];
    size_t bytes = (size_t)w * (size_t)h * 3;
    unsigned char *rgb = malloc(bytes);
    int rc = 0, e;
    cli_progress pr;

    if (!rgb)
        return cli_runtime_error("out of memory");
    setup_panels(m, panels);
    cli_progress_begin(&pr, "movie: frames", o->quiet);
    for (size_t f = 0; f < m->nframes && !rc; f++) {
        for (size_t k = 0; k < m->npanels; k++) {
            panels[k].pos = m->pos[k] + f * m->n[k] * 2;
            panels[k].vel = m->vel[k] + f * m->n[k] * 2;
        }
        ds_status st = ds_frame_render(rgb, w, h, panels, m->npanels, m->times[f]);
        if (st != DS_OK)
            rc = cli_runtime_error("--output '%s': cannot render frame %zu: %s", o->output, f,
                                   ds_strerror(st));
        else if ((e = cli_child_write(ff, rgb, bytes)) == EPIPE)
            rc = EPIPE;
        else if (e != 0) /* the pipe's write failed otherwise (ENOSPC, EIO, ...) */
            rc = cli_runtime_error("--output '%s': cannot send frame %zu to ffmpeg: %s", o->output,
                                   f, strerror(e));
        else if (cli_interrupted())
            rc = cli_runtime_error("interrupted; no movie was written");
        cli_progress_update(&pr, (double)(f + 1) / (double)m->nframes);
    }
    cli_progress_end(&pr);
    free(rgb);
    return rc;
}

int movie_encode(const movie_options *o, const movie_frames *m, int w, int h) {
    size_t len = strlen(o->output) + 8;
    char *tmp = malloc(len), *target = malloc(len + 8), why[512], msg[512];
    FILE *log = tmpfile(); /* ffmpeg's stderr: anonymous, so nothing is left beside the output */
    cli_child ff = {.pid = 0, .in = -1};
    ffmpeg_cmd cmd;
    int rc = DS_EXIT_RUNTIME;

    if (!tmp || !target || !log) {
        cli_runtime_error(!log ? "cannot create a temporary file for ffmpeg's log: %s"
                               : "out of memory%s",
                          !log ? strerror(errno) : "");
        goto cleanup;
    }
    snprintf(tmp, len, "%s.tmp", o->output);
    snprintf(target, len + 8, "file:%s", tmp); /* never read as an option or a protocol */
    ffmpeg_command(&cmd, o, w, h, target);
    cli_spawn_io io = cli_spawn_io_default();
    io.stdin_pipe = 1;
    io.stdout_fd = fileno(log);
    io.stderr_fd = fileno(log);
    if (cli_spawn(cmd.argv, &io, &ff, msg, sizeof msg) != 0) {
        cli_runtime_error("%s", msg);
        goto cleanup;
    }
    int sent = send_frames(o, m, w, h, &ff);
    int status = cli_child_wait(&ff, 1);
    last_line(log, why, sizeof why);
    if (sent == EPIPE)
        cli_runtime_error("--output '%s': ffmpeg stopped reading frames (exit status %d): %s",
                          o->output, status, why[0] ? why : "no message");
    else if (!sent && status != 0)
        cli_runtime_error("--output '%s': ffmpeg failed (exit status %d): %s", o->output, status,
                          why[0] ? why : "no message");
    else if (!sent && check_written(o, tmp, target, m->nframes) == 0)
        rc = cli_atomic_commit("--output", o->output, tmp, 1);
cleanup:
    if (ff.pid > 0)
        cli_child_wait(&ff, 1);
    if (tmp && rc)
        unlink(tmp);
    if (log)
        fclose(log);
    free(tmp);
    free(target);
    return rc;
}

int movie_ffmpeg_available(void) {
    char *probe[] = {"ffmpeg", "-loglevel", "quiet", "-version", NULL}, msg[256];
    cli_spawn_io io = cli_spawn_io_default();
    io.stdout_path = io.stderr_path = "/dev/null";
    return cli_run(probe, &io, 0, msg, sizeof msg) == 0;
}
