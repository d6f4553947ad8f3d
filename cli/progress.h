/*
 * progress.h - what every long command shares: interruption by SIGINT/SIGTERM (a flag that loops
 * poll) with test hooks that raise the signal at fixed points, wall time, progress on stderr,
 * and the probe that an output can be created.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_PROGRESS_H
#define DS_CLI_PROGRESS_H

#include <stddef.h>
#include <stdint.h>

/* Installs SIGINT/SIGTERM handlers that set a flag; cli_interrupted() reads it. main() installs
 * them before any command runs; long loops poll cli_interrupted() and stop with exit 1. */
void cli_catch_signals(void);
int cli_interrupted(void);
/* Test hook: when the environment variable DS_TEST_SIGNAL_AT names `point` ("setup"), raises
 * SIGINT here, so tests send signals at fixed points instead of by timing. */
void cli_test_point(const char *point);
/* The same for step points: DS_TEST_SIGNAL_AT=step:K raises SIGINT when step k == K. */
void cli_test_step(uint64_t k);

/* Progress on stderr: a bar on a terminal, a line every 10% otherwise, nothing when quiet. */
typedef struct {
    int quiet, tty;
    double start, last;
    int last_decile;
    const char *label;
    const char *unit; /* set by cli_progress_items: the bar then shows the count and rate */
    size_t done, total;
} cli_progress;
void cli_progress_begin(cli_progress *pr, const char *label, int quiet);
void cli_progress_update(cli_progress *pr, double fraction);
/* done of total items ("runs") finished: the fraction, and on a terminal also the count and
 * the items per second since the start. */
void cli_progress_items(cli_progress *pr, size_t done, size_t total, const char *unit);
void cli_progress_end(cli_progress *pr);
/* A sweep's runs, one reporter per command: on a terminal the bar of cli_progress_items;
 * otherwise one line "LABEL: D/T runs (B resumed), R runs/s, Ls left" every 100 runs, at each
 * tenth of the runs after the first 2 s, and at the end (before: runs done before this call,
 * added to done and total in the line). */
void cli_progress_runs(cli_progress *pr, uint64_t done, uint64_t total, uint64_t before);
double cli_wall_time(void);

/* 0 if a file can be created in path's directory (checked with a probe file, then removed). */
int cli_check_writable(const char *option, const char *path);

#endif /* DS_CLI_PROGRESS_H */
