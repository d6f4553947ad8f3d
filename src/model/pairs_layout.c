/*
 * pairs_layout.c - what the set-up of every all-to-all pair sum shares (stored stencils,
 * pairs.c; regenerated ones, pairs_regen.c): the chunks of rows fixed by n alone, the block and
 * partial-sum buffers, a row of delays, freeing the arrays, and the set-up's large allocations
 * (ds__alloc_huge).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define _DEFAULT_SOURCE /* madvise's MADV_HUGEPAGE (glibc; the build is _POSIX_C_SOURCE) */
#include "internal.h"

#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

enum { BW = 2 * DS__BLOCK /* doubles per receiver in a block: B steps of (x, y) */ };

static size_t pad8(size_t n) {
    return (n + 7) & ~(size_t)7;
}

static void *alloc64(size_t bytes) {
    return aligned_alloc(64, (bytes + 63) & ~(size_t)63);
}

void *ds__alloc_huge(size_t bytes) {
    enum { HUGE = 1 << 21 };
    const int big = bytes >= 4 * (size_t)HUGE;
    const size_t align = big ? HUGE : 64, len = (bytes + align - 1) / align * align;
    void *b = len >= bytes ? aligned_alloc(align, len) : NULL;
#ifdef MADV_HUGEPAGE
    if (b && big)
        (void)madvise(b, len, MADV_HUGEPAGE); /* advice: without it, 4 KB pages */
#endif
    return b;
}

size_t ds__pairs_chunks_for(size_t npairs, size_t npad) {
    /* Enough pairs per chunk that the reduction (nchunks * npad * 2B per block) stays a few
     * percent of the block's work, and a multiple of 4 from 4 up, so two or four threads
     * balance. The partial sums are capped at 8 MB (more chunks than that measured slower at
     * N = 2000, docs/benchmarks.md), but at least 8 chunks are kept (fewer balanced worse at
     * N = 5000 and 10,000). */
    size_t c = npairs / 32768;
    if (c >= 4)
        c &= ~(size_t)3;
    if (c > 32)
        c = 32;
    size_t cap = (((size_t)1 << 20) / (npad * BW)) & ~(size_t)3;
    if (cap < 8)
        cap = 8;
    if (c > cap)
        c = cap;
    return c < 1 ? 1 : c;
}

static size_t nchunks_for(size_t npairs, size_t npad) {
    size_t c = ds__pairs_chunks_for(npairs, npad);
    /* Large N (from about 57,000 agents): a chunk per 2^27 pairs, up to 256, so that a run split
     * across processes (split.c) has work for up to 256 of them, ranks times threads (8 chunks
     * would cap it at 8). Their fold is then streamed (ds__pairs_long), so one process holds a
     * buffer per thread, not per chunk. */
    size_t big = (npairs >> 27) & ~(size_t)3;
    if (big > 256)
        big = 256;
    return big > c ? big : c;
}

static int force_stream;

void ds__pairs_force_stream(int on) {
    force_stream = on;
}

/* Partial-sum buffers: none for one chunk, one per thread when streamed, else one per chunk. */
static size_t partial_count(size_t nc, int stream, int threads) {
    return nc < 2 ? 0 : stream ? ds__chunks_team(nc, threads) : nc;
}

double ds__pairs_partial_bytes(size_t n, int threads) {
    size_t nc = ds__pairs_nchunks(n);
    return (double)partial_count(nc, nc > DS__STREAM_FROM, threads) * (double)pad8(n) * BW *
           sizeof(double);
}

size_t ds__pairs_nchunks(size_t n) {
    return n < 2 ? 1 : nchunks_for(n * (n - 1) / 2, pad8(n));
}

/* First pair of row j of n agents (row j holds n - 1 - j pairs). */
static size_t row_first(size_t n, size_t j) {
    return j * (n - 1) - j * (j - 1) / 2;
}

/* The first row of chunk c as ds__pairs_sums_init finds it: the first row whose first pair is
 * at or past the chunk's equal share of the pairs, c npairs / nchunks. */
static size_t chunk_first_row(size_t n, size_t npairs, size_t nchunks, size_t c) {
    if (c >= nchunks)
        return n;
    size_t target = npairs * c / nchunks, row = 0;
    while (row < n && row_first(n, row) < target)
        row++;
    return row;
}

void ds__pairs_chunk_rows(size_t n, size_t lo, size_t hi, size_t *r0, size_t *r1) {
    const size_t nc = ds__pairs_nchunks(n), np = n < 2 ? 0 : n * (n - 1) / 2;
    *r0 = chunk_first_row(n, np, nc, lo);
    *r1 = chunk_first_row(n, np, nc, hi);
}

void ds__pairs_stencils_change(ds__pairs *pp) {
    pp->fixed = 0;
    free(pp->tile_start);
    free(pp->tile_src);
    free(pp->tile_off);
    free(pp->tile_mask);
    free(pp->tile_w);
    pp->tile_start = NULL;
    pp->tile_src = NULL;
    pp->tile_off = NULL;
    pp->tile_mask = NULL;
    pp->tile_w = NULL;
    pp->ntiles = 0;
    ds__wtiles_free(pp);
}

void ds__pairs_free_arrays(ds__pairs *pp) {
    free(pp->s ? pp->s - 8 : NULL);
    free(pp->s_t ? pp->s_t - 8 : NULL);
    free(pp->row_start);
    free(pp->chunk_row);
    free(pp->partial);
    free(pp->block);
    free(pp->lanes);
    free(pp->short_start);
    free(pp->short_src);
    free(pp->short_off);
    free(pp->short_w);
    free(pp->zero_recv);
    free(pp->zero_src);
    free(pp->zero_w);
    ds__pairs_stencils_change(pp);
    pp->s = pp->s_t = NULL;
    pp->row_start = pp->chunk_row = pp->short_start = NULL;
    pp->partial = pp->block = pp->lanes = pp->short_w = pp->zero_w = NULL;
    pp->short_src = pp->zero_recv = pp->zero_src = NULL;
    pp->short_off = NULL;
}

void ds__delays_row(double (*tau)(const void *ctx, size_t i, size_t j), ds__tau_row_fn *tau_row,
                    const void *ctx, size_t j, size_t i0, size_t n, int transposed, double *out) {
    if (tau_row) {
        tau_row(ctx, j, i0, n, transposed, out);
        return;
    }
    for (size_t k = 0; k < n; k++)
        out[k] = transposed ? tau(ctx, j, i0 + k) : tau(ctx, i0 + k, j);
}

ds_status ds__pairs_sums_init(ds__pairs *pp) {
    const size_t n = pp->n;
    pp->nchunks = nchunks_for(pp->npairs, pp->npad);
    pp->stream = pp->nchunks > 1 && (pp->nchunks > DS__STREAM_FROM || force_stream);
    pp->npartial = partial_count(pp->nchunks, pp->stream, 0);
    pp->chunk_row = malloc((pp->nchunks + 1) * sizeof *pp->chunk_row);
    pp->block = alloc64(pp->npad * BW * sizeof *pp->block);
    pp->lanes = alloc64(n * BW * sizeof *pp->lanes);
    /* The partial sums (20 MB at N = 10^4) in huge pages where the system gives them: their first
     * touch, by the thread that computes each chunk, then costs some ten faults, not 5,000
     * (each a few microseconds in a virtual machine). */
    if (pp->npartial)
        pp->partial = ds__alloc_huge(pp->npartial * pp->npad * BW * sizeof *pp->partial);
    if (!pp->chunk_row || !pp->block || !pp->lanes || (pp->npartial && !pp->partial))
        return DS_ERR_NOMEM;
    /* Chunk boundaries at equal shares of the pairs (row j holds n - 1 - j of them). */
    pp->chunk_row[0] = 0;
    size_t row = 0;
    for (size_t c = 1; c < pp->nchunks; c++) {
        size_t target = pp->npairs * c / pp->nchunks;
        while (row < n && pp->row_start[row] < target)
            row++;
        pp->chunk_row[c] = row;
    }
    pp->chunk_row[pp->nchunks] = n;
    return DS_OK;
}

ds_status ds__pairs_partial_reserve(ds__pairs *pp, int threads) {
    size_t want = partial_count(pp->nchunks, pp->stream, threads);
    if (!pp->stream || pp->split || want <= pp->npartial)
        return DS_OK;
    double *b = ds__alloc_huge(want * pp->npad * BW * sizeof *b);
    if (!b)
        return DS_ERR_NOMEM;
    free(pp->partial);
    pp->partial = b;
    pp->npartial = want;
    return DS_OK;
}
