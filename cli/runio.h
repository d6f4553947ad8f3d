/*
 * runio.h - one simulation run as the command line performs it: load inputs, validate with
 * messages that name the option, integrate with progress and interruption, and write the
 * requested outputs (HDF5, final CSV, JSON, figure). Shared by the subcommands that run swarms.
 */
#ifndef DS_CLI_RUNIO_H
#define DS_CLI_RUNIO_H

#include "delayswarm.h"

#include <stdio.h>

typedef struct {
    ds_params p;
    ds_classify_params cp;
    double t_end; /* default 300 */
    int window_given;
    int n_given;              /* -N was on the command line */
    const char *delays_path;  /* --delays */
    const char *initial_path; /* --initial */
    const char *output;       /* --output FILE.h5 */
    size_t every;             /* frames every K steps; default 10 */
    const char *final_path;   /* --final */
    const char *plot;         /* --plot */
    size_t nsnap;             /* default 3 */
    double snap_spacing;      /* default 1.2 */
    int json;
    int quiet;
    const char *checkpoint; /* --checkpoint: save the run's full state at the end */
    const char *restart;    /* --restart: continue a saved run (its parameters) to t_end */
} run_options;

void run_options_default(run_options *o);
/* Performs the run; returns the exit code. */
int run_simulation(const run_options *o);

/* Installs SIGINT/SIGTERM handlers that set a flag; cli_interrupted() reads it. */
void cli_catch_signals(void);
int cli_interrupted(void);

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

/* Writes a file through path.tmp + rename; returns 0 or a runtime exit code with a message. */
int cli_write_final_csv(const char *path, size_t n, const double *r, const double *v);
/* 0 if a file can be created in path's directory (checked with a probe file, then removed). */
int cli_check_writable(const char *option, const char *path);

#endif /* DS_CLI_RUNIO_H */
