/*
 * progress.c - what every long command shares (see progress.h): the SIGINT/SIGTERM flag and its
 * test hooks, wall time, the progress bar, the writability probe of an output.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "progress.h"
#include "errors.h"

#include <errno.h>
#include <signal.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t interrupted_flag;

static void on_signal(int sig) {
    (void)sig;
    interrupted_flag = 1;
}

void cli_catch_signals(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cli_interrupted(void) {
    return interrupted_flag != 0;
}

void cli_test_point(const char *point) {
    const char *at = getenv("DS_TEST_SIGNAL_AT");
    if (at && !strcmp(at, point))
        raise(SIGINT);
}

void cli_test_step(uint64_t k) {
    static int parsed;
    static uint64_t target;
    if (!parsed) {
        const char *at = getenv("DS_TEST_SIGNAL_AT");
        char *end = NULL;
        parsed = 1;
        if (at && !strncmp(at, "step:", 5)) {
            target = strtoull(at + 5, &end, 10);
            if (end == at + 5 || *end)
                target = 0;
        }
    }
    if (target && k == target)
        raise(SIGINT);
}

double cli_wall_time(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *pr, const char *label, int quiet) {
    pr->quiet = quiet;
    pr->tty = isatty(STDERR_FILENO);
    pr->start = pr->last = cli_wall_time();
    pr->last_decile = 0;
    pr->label = label;
    pr->unit = NULL;
    pr->done = pr->total = 0;
}

void cli_progress_items(cli_progress *pr, size_t done, size_t total, const char *unit) {
    pr->unit = unit;
    pr->done = done;
    pr->total = total;
    cli_progress_update(pr, total ? (double)done / (double)total : 1.0);
}

void cli_progress_update(cli_progress *pr, double fraction) {
    if (pr->quiet)
        return;
    double now = cli_wall_time();
    double el = now - pr->start;
    double left = fraction > 0.0 ? el * (1.0 - fraction) / fraction : 0.0;
    if (pr->tty) {
        if (now - pr->last < 0.2 && fraction < 1.0)
            return;
        pr->last = now;
        int w = 30, filled = (int)(fraction * w);
        fprintf(stderr, "\r%s [", pr->label);
        for (int q = 0; q < w; q++)
            fputc(q < filled ? '#' : '.', stderr);
        fprintf(stderr, "] %5.1f%%", 100.0 * fraction);
        if (pr->unit && el > 0.0)
            fprintf(stderr, "  %zu/%zu %s, %.1f %s/s", pr->done, pr->total, pr->unit,
                    (double)pr->done / el, pr->unit);
        fprintf(stderr, "  %.0fs left ", left);
        fflush(stderr);
    } else {
        int dec = (int)(fraction * 10.0);
        if (dec > pr->last_decile && now - pr->start > 2.0) {
            pr->last_decile = dec;
            fprintf(stderr, "%s: %3d%% after %.1fs, %.0fs left\n", pr->label, dec * 10, el, left);
        }
    }
}

void cli_progress_runs(cli_progress *pr, uint64_t done, uint64_t total, uint64_t before) {
    if (pr->tty) {
        cli_progress_items(pr, (size_t)done, (size_t)total, "runs");
        return;
    }
    double el = cli_wall_time() - pr->start;
    int tenth = total ? (int)(10 * done / total) : 10;
    if (pr->quiet || !(done % 100 == 0 || done == total || (tenth > pr->last_decile && el > 2.0)))
        return;
    pr->last_decile = tenth;
    fprintf(stderr,
            "%s: %" PRIu64 "/%" PRIu64 " runs (%" PRIu64 " resumed), %.1f runs/s, %.0fs left\n",
            pr->label, done + before, total + before, before, el > 0.0 ? (double)done / el : 0.0,
            done ? (double)(total - done) * el / (double)done : 0.0);
}

void cli_progress_end(cli_progress *pr) {
    if (!pr->quiet && pr->tty)
        fputc('\n', stderr);
}

int cli_check_writable(const char *option, const char *path) {
    /* A dangling symbolic link would be replaced by a regular file (the rename of the temporary):
     * refused, since the link's target was most likely meant (issue 30). */
    struct stat sb;
    if (lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode) && stat(path, &sb) != 0)
        return cli_usage_error(option, "'%s' is a symbolic link to nothing", path);
    size_t len = strlen(path) + 32;
    char *probe = malloc(len);
    if (!probe)
        return cli_runtime_error("out of memory");
    snprintf(probe, len, "%s.probe%ld", path, (long)getpid());
    FILE *f = fopen(probe, "w");
    int rc = 0;
    /* The machine failing (memory, descriptors, the disk) is a run-time error, not the user's. */
    int machine = errno == ENOMEM || errno == EIO || errno == ENOSPC || errno == EMFILE ||
                  errno == ENFILE || errno == EDQUOT;
    if (!f && machine)
        rc = cli_runtime_error("%s: cannot write '%s': %s", option, path, strerror(errno));
    else if (!f)
        rc = cli_usage_error(option, "cannot write '%s': %s", path, strerror(errno));
    else {
        fclose(f);
        unlink(probe);
    }
    free(probe);
    return rc;
}
