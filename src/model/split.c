/*
 * split.c - one run split across processes (delayswarm.h, "one run split across processes"):
 * which chunks of pair rows a process computes, the chunk-order fold of their partial sums, and
 * the swarm's setter. The kernel side is pairs.c's split_long; the transport is the caller's
 * (cli/mpi_run.c for MPI), since the library links no MPI.
 *
 * Why bit-identical: in one process ds__pairs_long computes every chunk's partial sums and adds
 * them per output in chunk order, p_0 + p_1 + ... (pairs.c). A split process computes the same
 * chunks with the same kernel into the same values, and the transport folds them in the same
 * order, so every output is the same sum of the same numbers in the same order. The rest of the
 * step is computed whole by every process from identical state, so the state stays identical.
 *
 * Memory: a split process holds only its own chunks' partial sums (the unsplit buffer of all
 * nchunks is freed while split), (hi - lo) npad 2B doubles, and when it was created split
 * (ds_swarm_create_split) with stored stencils only its chunks' rows of stencils (pairs.c,
 * ds__pairs_init_split): its share of the pairs; ds_params_memory_estimate_split (budget.c)
 * counts both. Such a swarm keeps the split it was created with: another split whose chunks'
 * rows it does not hold, or one process again, is DS_ERR_STATE.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"

#include <math.h>
#include <stdlib.h>

enum { BW = 2 * DS__BLOCK };

size_t ds_split_first_chunk(size_t nchunks, int rank, int size) {
    if (size < 1 || rank <= 0)
        return 0;
    if (rank >= size)
        return nchunks;
    /* nchunks <= 2^32 and size < 2^31 in practice; the product then fits 64 bits. */
    return (size_t)((uint64_t)nchunks * (uint64_t)rank / (uint64_t)size);
}

void ds_split_fold(double *sum, const double *partial, size_t nlocal, size_t stride, size_t len,
                   int add) {
    if (!nlocal)
        return;
    for (size_t e = 0; e < len; e++) {
        double acc = add ? sum[e] + partial[e] : partial[e];
        for (size_t c = 1; c < nlocal; c++)
            acc += partial[c * stride + e];
        sum[e] = acc;
    }
}

void ds__split_release(ds__pairs *pp) {
    if (!pp->split)
        return;
    free(pp->split->partial);
    free(pp->split);
    pp->split = NULL;
}

/* Back to one process: the buffer of every chunk's partial sums again. */
static ds_status unsplit(ds__pairs *pp) {
    if (!pp->split)
        return DS_OK;
    if (pp->npartial && !pp->partial) {
        pp->partial = ds__alloc_huge(pp->npartial * pp->npad * BW * sizeof *pp->partial);
        if (!pp->partial)
            return DS_ERR_NOMEM;
    }
    ds__split_release(pp);
    return DS_OK;
}

/* The models whose sums are other kernels than ds__pairs_long's chunks: each runs whole. */
ds_param_id ds_params_split_field(const ds_params *p) {
    if (!p)
        return DS_PARAM_NONE;
    return p->graph != DS_GRAPH_ALL   ? DS_PARAM_GRAPH
           : !isinf(p->signal_speed)  ? DS_PARAM_SIGNAL_SPEED
           : p->repulsion > 0.0       ? DS_PARAM_REPULSION
           : p->switch_rate > 0.0     ? DS_PARAM_SWITCH_RATE
           : p->modulation_eps != 0.0 ? DS_PARAM_MODULATION
                                      : DS_PARAM_NONE;
}

ds_status ds_swarm_set_split(ds_swarm *s, int rank, int size, ds_split_fn fn, void *ctx) {
    if (!s || size < 1 || rank < 0 || rank >= size || (size > 1 && !fn) ||
        ds_params_split_field(&s->p) != DS_PARAM_NONE)
        return DS_ERR_INVALID;
    if (s->lyap) /* the tangent copies' sums are not split (lyapunov.c) */
        return DS_ERR_STATE;
    ds__pairs *pp = &s->pairs;
    /* A split creation stored only its chunks' stencils: the chunks of the new split must be
     * among them (one process again needs them all). */
    const size_t lo = ds_split_first_chunk(pp->nchunks, rank, size),
                 hi = ds_split_first_chunk(pp->nchunks, rank + 1, size);
    if (pp->s && (pp->rows_lo > 0 || pp->rows_hi < pp->n) &&
        ((size == 1 && !fn) ||
         (lo < hi && (pp->chunk_row[lo] < pp->rows_lo || pp->chunk_row[hi] > pp->rows_hi))))
        return DS_ERR_STATE;
    if (size == 1 && !fn)
        return unsplit(pp);
    struct ds__split *sp = calloc(1, sizeof *sp);
    if (!sp)
        return DS_ERR_NOMEM;
    sp->fn = fn;
    sp->ctx = ctx;
    sp->info.rank = rank;
    sp->info.size = size;
    sp->info.nchunks = pp->nchunks;
    sp->info.lo = lo;
    sp->info.hi = hi;
    sp->info.count = pp->npad * BW;
    size_t nloc = sp->info.hi - sp->info.lo;
    /* In huge pages where the system gives them, as the unsplit buffer (pairs_layout.c). */
    sp->partial = ds__alloc_huge(nloc * sp->info.count * sizeof *sp->partial);
    if (nloc && !sp->partial) {
        free(sp);
        return DS_ERR_NOMEM;
    }
    ds__split_release(pp); /* a split replaces an earlier one */
    free(pp->partial);
    pp->partial = NULL;
    pp->split = sp;
    /* The block in hand was computed before the split: the next step recomputes it through the
     * transport, as every process does at the same step (the same bits either way). */
    s->block_k = UINT64_MAX;
    return DS_OK;
}
