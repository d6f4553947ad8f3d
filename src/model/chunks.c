/*
 * chunks.c - a team of OpenMP threads over the chunks of a sum: every kernel whose work is split
 * in chunks fixed by the problem alone (rows of pairs, pairs.c, links.c, repulsion.c,
 * modulation.c; rows of the regenerated set-up's pass, pairs_regen.c) hands its chunks out here
 * one at a time, and folds their partial sums in the same team afterwards, or in chunk order as
 * they finish. Which thread runs a chunk never changes what the chunk computes, and each output's
 * fold is the caller's (in chunk order), so the bits are the same for any number of threads.
 *
 * One thread, or one chunk, runs everything in order on the caller's thread without entering an
 * OpenMP region (entering one, even with a false if clause, costs about a microsecond).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#ifdef _OPENMP
#include <omp.h>
#endif

size_t ds__chunks_team(size_t nc, int threads) {
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
#else
    int nt = 1;
    (void)threads;
#endif
    return nt < 1 ? 1 : (size_t)nt > nc ? nc : (size_t)nt;
}

/* Everything on the caller's thread, chunks in order, then the whole fold. */
static void serial(size_t nc, ds__chunk_fn *fn, ds__chunk_fn *after, ds__fold_fn *fold,
                   size_t nfold, void *ctx) {
    for (size_t c = 0; c < nc; c++) {
        fn(ctx, c, 0);
        if (after)
            after(ctx, c, 0);
    }
    if (fold)
        fold(ctx, 0, nfold);
}

void ds__chunks_run_fold(size_t nc, int threads, ds__chunk_fn *fn, ds__fold_fn *fold, size_t nfold,
                         void *ctx) {
    const size_t nt = ds__chunks_team(nc ? nc : 1, threads);
    if (nt < 2) {
        serial(nc, fn, NULL, fold, nfold, ctx);
        return;
    }
#pragma omp parallel num_threads((int)nt)
    {
#ifdef _OPENMP
        const int t = omp_get_thread_num();
        const size_t team = (size_t)omp_get_num_threads();
#else
        const int t = 0;
        const size_t team = 1;
#endif
#pragma omp for schedule(dynamic, 1)
        for (size_t c = 0; c < nc; c++)
            fn(ctx, c, t);
        /* After the loop's barrier: every chunk is done. Contiguous shares of the outputs. */
        if (fold) {
            const size_t i0 = nfold * (size_t)t / team, i1 = nfold * ((size_t)t + 1) / team;
            if (i1 > i0)
                fold(ctx, i0, i1);
        }
    }
}

void ds__chunks_run(size_t nc, int threads, ds__chunk_fn *fn, void *ctx) {
    ds__chunks_run_fold(nc, threads, fn, NULL, 0, ctx);
}

void ds__chunks_run_ordered(size_t nc, int threads, ds__chunk_fn *fn, ds__chunk_fn *after,
                            void *ctx) {
    const size_t nt = ds__chunks_team(nc ? nc : 1, threads);
    if (nt < 2) {
        serial(nc, fn, after, NULL, 0, ctx);
        return;
    }
#pragma omp parallel num_threads((int)nt)
    {
#ifdef _OPENMP
        const int t = omp_get_thread_num();
#else
        const int t = 0;
#endif
#pragma omp for ordered schedule(dynamic, 1)
        for (size_t c = 0; c < nc; c++) {
            fn(ctx, c, t);
#pragma omp ordered
            after(ctx, c, t);
        }
    }
}
