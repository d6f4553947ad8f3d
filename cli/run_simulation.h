/*
 * run_simulation.h - one simulation run as the command line performs it: load inputs, validate
 * with messages that name the option, integrate with progress and interruption, and write the
 * requested outputs (HDF5, final CSV, JSON, figure). Shared by the subcommands that run swarms.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_RUN_SIMULATION_H
#define DS_CLI_RUN_SIMULATION_H

#include "delayswarm.h"
#include "mpi_run.h"
#include "options.h"
#include "progress.h"

#include <stdio.h>

/* simulate's options: the shared groups (options.h) plus its own. */
typedef struct {
    cli_run_opts r;
    size_t nsnap;            /* --snapshots; default 3 */
    double snap_spacing;     /* --snapshot-spacing; default 1.2 */
    const char *checkpoint;  /* --checkpoint: save the run's full state at the end */
    double checkpoint_every; /* --checkpoint-every: also every this much model time (0: only at
                                the end), so that an interrupted long run can be continued */
    const char *restart;     /* --restart: continue a saved run (its parameters) to t_end */
    cli_figure_opts fig;     /* --size of --plot */
    size_t lyap_k;           /* --lyapunov: exponents (0: none) */
    double lyap_interval;    /* --lyapunov-interval: time between QRs; default 1 */
    /* Under mpirun: the run split across the ranks (every rank calls run_simulation; only rank
     * 0's options name outputs). NULL: one process. */
    const cli_mpi_split *split;
} run_options;

void run_options_default(run_options *o);
/* Performs the run; returns the exit code. --t-end 0 is the one run without steps (it writes
 * the initial state); any other end time must give at least one step of dt. */
int run_simulation(const run_options *o);

/* Writes x,y,vx,vy per agent (%.17g) through cli_atomic_open/close; 0 or a runtime exit code. */
int cli_write_final_csv(const char *path, size_t n, const double *r, const double *v);

#endif /* DS_CLI_RUN_SIMULATION_H */
