/*
 * sweep_mpi.h - the MPI transport of `delayswarm sweep` (kept out of the library, which does not
 * link MPI): rank 0 hands out the indices of the runs still to do one at a time (dynamic load
 * balancing), the other ranks perform them with ds_sweep_run_one and send the records back, and
 * rank 0 records them (journal included) with ds_sweep_record. MPI starts and ends through
 * mpi_run.h. Built without MPI (DS_HAVE_MPI
 * undefined) every function is the one-process case: rank 0 of 1.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_SWEEP_MPI_H
#define DS_CLI_SWEEP_MPI_H

#include "delayswarm.h"

#include <stdint.h>

/* Rank 0: distributes the shard's remaining runs of sw to ranks 1 .. size-1 and records what
 * they return; progress(ctx, done, total) after each recorded run; interrupted(ctx) polled
 * between hand-outs. The ds_sweep_run contract: DS_OK, DS_ERR_STATE (interrupted), DS_ERR_IO,
 * or the status of a run that could not be set up. */
ds_status sweep_mpi_master(ds_sweep *sw, int size, int (*interrupted)(void *ctx),
                           void (*progress)(void *ctx, uint64_t done, uint64_t total), void *ctx);
/* Ranks 1 .. size-1: perform the runs rank 0 sends until it says stop. */
void sweep_mpi_worker(const ds_sweep *sw);
/* Rank 0 when it cannot run the sweep: tells every worker to stop. */
void sweep_mpi_release(int size);

#endif /* DS_CLI_SWEEP_MPI_H */
