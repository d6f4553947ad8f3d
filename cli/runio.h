/*
 * runio.h - one simulation run as the command line performs it: load inputs, validate with
 * messages that name the option, integrate with progress and interruption, and write the
 * requested outputs (HDF5, final CSV, JSON, figure). Shared by the subcommands that run swarms.
 */
#ifndef DS_CLI_RUNIO_H
#define DS_CLI_RUNIO_H

#include "delayswarm.h"
#include "options.h"

#include <stdio.h>

/* simulate's options: the shared groups (options.h) plus its own. */
typedef struct {
    cli_run_opts r;
    size_t nsnap;           /* --snapshots; default 3 */
    double snap_spacing;    /* --snapshot-spacing; default 1.2 */
    const char *checkpoint; /* --checkpoint: save the run's full state at the end */
    const char *restart;    /* --restart: continue a saved run (its parameters) to t_end */
} run_options;

void run_options_default(run_options *o);
/* Performs the run; returns the exit code. --t-end 0 is the one run without steps (it writes
 * the initial state); any other end time must give at least one step of dt. */
int run_simulation(const run_options *o);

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
double cli_wall_time(void);

/* Writes x,y,vx,vy per agent (%.17g) through cli_atomic_open/close; 0 or a runtime exit code. */
int cli_write_final_csv(const char *path, size_t n, const double *r, const double *v);
/* 0 if a file can be created in path's directory (checked with a probe file, then removed). */
int cli_check_writable(const char *option, const char *path);

#endif /* DS_CLI_RUNIO_H */
