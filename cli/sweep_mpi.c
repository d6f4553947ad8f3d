/*
 * sweep_mpi.c - the MPI transport of `delayswarm sweep` (see sweep_mpi.h).
 *
 * Protocol: a worker sends a ds_run_record (as bytes; ranks run the same binary) with run >= 0
 * for a finished run, run == -1 for "ready" (first message, or a run interrupted by a signal),
 * run == -2 for a run that could not be set up (its status in `state`); rank 0 answers each with
 * the next run index, or -1 for "stop".
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_mpi.h"

#include "run_simulation.h"

#include <stdlib.h>
#include <string.h>

#ifdef DS_HAVE_MPI
#include <mpi.h>

enum { TAG_REQ = 1, TAG_WORK = 2 };

ds_status sweep_mpi_master(ds_sweep *sw, int size, int (*interrupted)(void *ctx),
                           void (*progress)(void *ctx, uint64_t done, uint64_t total), void *ctx) {
    uint64_t *todo = NULL;
    size_t ntodo = 0, next = 0, finished = 0;
    ds_status st = ds_sweep_todo(sw, &todo, &ntodo);
    int active = size - 1;
    while (active > 0) {
        ds_run_record rec;
        MPI_Status ms;
        MPI_Recv(&rec, (int)sizeof rec, MPI_BYTE, MPI_ANY_SOURCE, TAG_REQ, MPI_COMM_WORLD, &ms);
        if (rec.run >= 0) {
            ds_status rs = ds_sweep_record(sw, &rec);
            if (rs == DS_OK && progress)
                progress(ctx, ++finished, ntodo);
            else if (rs != DS_OK && st == DS_OK)
                st = rs;
        } else if (rec.run == -2 && st == DS_OK) {
            st = rec.state != DS_OK ? (ds_status)rec.state : DS_ERR_EXTERNAL;
        }
        int64_t work = -1;
        if (st == DS_OK && next < ntodo && !(interrupted && interrupted(ctx)))
            work = (int64_t)todo[next++];
        else
            active--;
        MPI_Send(&work, 1, MPI_INT64_T, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
    }
    free(todo);
    if (st == DS_OK && finished < ntodo)
        st = DS_ERR_STATE;
    return st;
}

static int stop_fn(void *ctx, const ds_swarm *s) {
    (void)ctx;
    (void)s;
    return cli_interrupted();
}

void sweep_mpi_worker(const ds_sweep *sw) {
    ds_run_record rec;
    memset(&rec, 0, sizeof rec);
    rec.run = -1;
    for (;;) {
        MPI_Send(&rec, (int)sizeof rec, MPI_BYTE, 0, TAG_REQ, MPI_COMM_WORLD);
        int64_t work;
        MPI_Recv(&work, 1, MPI_INT64_T, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (work < 0)
            return;
        ds_status st = ds_sweep_run_one(sw, (uint64_t)work, 1, stop_fn, NULL, &rec);
        if (st != DS_OK || rec.stop_reason == DS_STOP_INTERRUPTED) {
            memset(&rec, 0, sizeof rec);
            rec.run = st != DS_OK ? -2 : -1;
            rec.state = (int32_t)st;
        }
    }
}

void sweep_mpi_release(int size) {
    for (int w = 1; w < size; w++) {
        ds_run_record rec;
        MPI_Status ms;
        MPI_Recv(&rec, (int)sizeof rec, MPI_BYTE, MPI_ANY_SOURCE, TAG_REQ, MPI_COMM_WORLD, &ms);
        int64_t stop = -1;
        MPI_Send(&stop, 1, MPI_INT64_T, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
    }
}

#else /* one process */

ds_status sweep_mpi_master(ds_sweep *sw, int size, int (*interrupted)(void *ctx),
                           void (*progress)(void *ctx, uint64_t done, uint64_t total), void *ctx) {
    ds_sweep_exec ex = {0, interrupted, progress, ctx};
    (void)size;
    return ds_sweep_run(sw, &ex);
}

void sweep_mpi_worker(const ds_sweep *sw) {
    (void)sw;
}

void sweep_mpi_release(int size) {
    (void)size;
}

#endif
