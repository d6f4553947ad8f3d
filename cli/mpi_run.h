/*
 * mpi_run.h - MPI for the commands (kept out of the library, which links none): starting and
 * ending MPI under mpirun, quiet ranks, and the transport of one run split across the ranks
 * (`mpirun -n K delayswarm simulate`). Built without MPI (DS_HAVE_MPI undefined) every
 * function is the one-process case: rank 0 of 1, and no split.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_MPI_RUN_H
#define DS_CLI_MPI_RUN_H

#include "delayswarm.h"

/* MPI_Init when the process was started by mpirun (its environment says so); *rank and *size
 * are 0 and 1 otherwise. */
void cli_mpi_begin(int *argc, char ***argv, int *rank, int *size);
/* MPI_Finalize if cli_mpi_begin initialised MPI. */
void cli_mpi_end(void);
/* Ranks other than 0 keep quiet: their stdout (--help) and stderr go to /dev/null, so that a
 * message every rank would print (a usage error) is printed once. */
void cli_mpi_silence(int rank);

/* The split of one run (run_simulation.c's run_simulation, when size > 1): fold is the ds_split_fn
 * of ds_swarm_set_split; the others are collective, called by every rank at the same point. */
typedef struct {
    int rank, size;
    ds_split_fn fold;
    ds_split_gather_fn gather; /* the set-up's exchange (ds_swarm_create_split) */
    /* Nonzero on every rank when flag is nonzero on any: the decision to stop after a step. */
    int (*any)(int flag);
    /* The largest exit code of all ranks, and (in *from) the rank that has it. */
    int (*worst)(int rc, int *from);
    /* Ends every rank now with exit code `code` (MPI_Abort): for a failure of one rank alone
     * while the others may wait in a collective call. */
    void (*abort_all)(int code);
} cli_mpi_split;

/* The MPI transport, or NULL without MPI. */
const cli_mpi_split *cli_mpi_split_hooks(int rank, int size);

#endif /* DS_CLI_MPI_RUN_H */
