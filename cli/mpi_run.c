/*
 * mpi_run.c - MPI for the commands (see mpi_run.h).
 *
 * The fold of a split run is a chain: the ranks with chunks, in rank order, each receive the
 * fold of every chunk before their own from the previous one, add their own chunks in order
 * (ds_split_fold), and pass the result on; the last broadcasts the whole. The order of the
 * additions is thus the one-process order exactly (split.c says why that gives the same bits).
 * The block travels in segments of SEG doubles, so that the ranks of the chain work at once on
 * consecutive segments (a pipeline) rather than one after the other on the whole; its volume per
 * time block is 2B doubles per agent, the same as exchanging every position at every step.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "mpi_run.h"

#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

void cli_mpi_silence(int rank) {
    int nul = rank != 0 ? open("/dev/null", O_WRONLY) : -1;
    if (nul < 0)
        return;
    fflush(stdout);
    dup2(nul, STDOUT_FILENO);
    dup2(nul, STDERR_FILENO);
    close(nul);
}

#ifdef DS_HAVE_MPI
#include <mpi.h>

enum { TAG_FOLD = 3, SEG = 1 << 17 /* 1 MB of doubles */ };
static int mpi_started;

void cli_mpi_begin(int *argc, char ***argv, int *rank, int *size) {
    *rank = 0;
    *size = 1;
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK"))
        return;
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    mpi_started = 1;
}

void cli_mpi_end(void) {
    if (mpi_started)
        MPI_Finalize();
    mpi_started = 0;
}

static int has_chunks(const ds_split_info *in, int q) {
    return ds_split_first_chunk(in->nchunks, q, in->size) <
           ds_split_first_chunk(in->nchunks, q + 1, in->size);
}

/* The ranks with chunks next to this one in the chain (-1: none), and the last of them. */
static void chain(const ds_split_info *in, int *prev, int *next, int *last) {
    *prev = *next = *last = -1;
    for (int q = 0; q < in->size; q++) {
        if (!has_chunks(in, q))
            continue;
        if (q < in->rank)
            *prev = q;
        if (q > in->rank && *next < 0)
            *next = q;
        *last = q;
    }
}

/* MPI's errors are fatal (the default handler aborts the job), so this returns only DS_OK. */
static ds_status fold(void *ctx, const ds_split_info *in, const double *partial, double *sum) {
    (void)ctx;
    int prev, next, last;
    chain(in, &prev, &next, &last);
    const size_t nloc = in->hi - in->lo, count = in->count;
    for (size_t e0 = 0; nloc && e0 < count; e0 += SEG) {
        int len = (int)(count - e0 < SEG ? count - e0 : SEG);
        if (prev >= 0)
            MPI_Recv(sum + e0, len, MPI_DOUBLE, prev, TAG_FOLD, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        ds_split_fold(sum + e0, partial + e0, nloc, count, (size_t)len, prev >= 0);
        if (next >= 0)
            MPI_Send(sum + e0, len, MPI_DOUBLE, next, TAG_FOLD, MPI_COMM_WORLD);
    }
    for (size_t e0 = 0; e0 < count; e0 += SEG) {
        int len = (int)(count - e0 < SEG ? count - e0 : SEG);
        MPI_Bcast(sum + e0, len, MPI_DOUBLE, last, MPI_COMM_WORLD);
    }
    return DS_OK;
}

/* MPI_Allgatherv of the bytes (counts are ints: a total above INT_MAX is refused, alike in
 * every rank since every rank has every count); a failed allocation in any rank fails all. */
static ds_status gather(void *ctx, const void *mine, size_t bytes, void **all, size_t *total) {
    (void)ctx;
    int size, one = bytes <= INT_MAX, ok = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int *counts = malloc((size_t)size * 2 * sizeof *counts), cnt = one ? (int)bytes : 0;
    MPI_Allreduce(&one, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!ok || !counts) {
        free(counts);
        return !ok ? DS_ERR_TOO_BIG : DS_ERR_NOMEM; /* (a failed malloc of a few ints: abort) */
    }
    MPI_Allgather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, MPI_COMM_WORLD);
    size_t sum = 0;
    for (int q = 0; q < size; q++) {
        counts[size + q] = (int)(sum <= INT_MAX ? sum : 0);
        sum += (size_t)counts[q];
    }
    void *buf = sum <= INT_MAX ? malloc(sum ? sum : 1) : NULL;
    int have = buf != NULL, everyone = 0;
    MPI_Allreduce(&have, &everyone, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (everyone)
        MPI_Allgatherv(mine, cnt, MPI_BYTE, buf, counts, counts + size, MPI_BYTE, MPI_COMM_WORLD);
    free(counts);
    if (!everyone) {
        free(buf);
        return sum > INT_MAX ? DS_ERR_TOO_BIG : DS_ERR_NOMEM;
    }
    *all = buf;
    *total = sum;
    return DS_OK;
}

static int any(int flag) {
    int all = 0;
    flag = flag != 0;
    MPI_Allreduce(&flag, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
}

static int worst(int rc, int *from) {
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    struct {
        int rc, rank;
    } in = {rc, rank}, out = {rc, rank};
    MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MAXLOC, MPI_COMM_WORLD);
    *from = out.rank;
    return out.rc;
}

static void abort_all(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
}

const cli_mpi_split *cli_mpi_split_hooks(int rank, int size) {
    static cli_mpi_split h;
    h = (cli_mpi_split){rank, size, fold, gather, any, worst, abort_all};
    return size > 1 ? &h : NULL;
}

#else /* one process */

void cli_mpi_begin(int *argc, char ***argv, int *rank, int *size) {
    (void)argc;
    (void)argv;
    *rank = 0;
    *size = 1;
}

void cli_mpi_end(void) {}

const cli_mpi_split *cli_mpi_split_hooks(int rank, int size) {
    (void)rank;
    (void)size;
    return NULL;
}

#endif
