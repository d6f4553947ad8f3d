/*
 * pairs.c - the delayed pair sum, the hot loop of everything: per-pair stencils computed once,
 * the list of short pairs, the portable path, and the plain reference kernel that tests and
 * benchmarks compare with.
 *
 * Production kernel (see internal.h for the time blocks): pairs are visited once each (j < i),
 * row j outermost, so agent j's history window stays in cache while the receivers' sums stream;
 * the stencil (s = tau/dt) of the pair is read once per block of DS__BLOCK steps and serves both
 * directions when delays are symmetric; the block's steps are the vector lanes, so no gather and
 * no horizontal sum is needed. Rows are grouped in chunks fixed by n alone, each with its own
 * partial sums reduced in chunk order, so the result is bit-identical for any number of threads.
 * Within a chunk the order of operations per output is fixed too (see internal.h): the SIMD
 * paths (pairs_avx2.c, pairs_avx512.c) and the portable path below produce the same bits. With
 * regenerated stencils (pairs_regen.c) a chunk's rows reach the kernels a few at a time from a
 * per-thread buffer (chunk_rows below), in the same order, so with the same bits.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

enum { BW = 2 * DS__BLOCK /* doubles per receiver in a block: B steps of (x, y) */ };

static size_t pad8(size_t n) {
    return (n + 7) & ~(size_t)7;
}

void ds__pairs_release(ds__pairs *pp) {
    if (!pp)
        return;
    ds__pairs_free_arrays(pp);
    ds__pairs_regen_free(pp->regen);
    ds__split_release(pp);
    memset(pp, 0, sizeof *pp);
}

/* The stencils of np pairs after r0 unused doubles (a split process's offset, hold_rows): 8
 * zeros before and 80 after (the kernels decode stencils in vectors of 8 from any receiver;
 * those zeros keep such reads inside the allocation), the np themselves left for the set-up's
 * pass to write, each first touched by the thread that draws it (in huge pages where the
 * system gives them, ds__alloc_huge). */
static double *alloc_stencils(size_t r0, size_t np) {
    double *b = ds__alloc_huge((np + r0 + 88) * sizeof(double));
    if (!b)
        return NULL;
    memset(b, 0, (8 + r0) * sizeof *b);
    memset(b + 8 + r0 + np, 0, 80 * sizeof *b);
    return b + 8;
}

static void *alloc64(size_t bytes) {
    return aligned_alloc(64, (bytes + 63) & ~(size_t)63);
}

/* Tiles of the short list (internal.h): pass 0 counts, pass 1 fills. For the block of receivers
 * 8q .. 8q + 7, a cursor per lane walks its list (sources ascending); the smallest source among
 * the cursors gets one tile per distinct ring offset among the lanes that hear it. Each receiver
 * meets its sources in the list's order, so the tiles give the list's bits. */
static size_t tile_pass(ds__pairs *pp, int fill) {
    const size_t n = pp->n, nq = pp->npad / 8;
    size_t g = 0;
    for (size_t q = 0; q < nq; q++) {
        size_t cur[8], end[8];
        for (size_t l = 0; l < 8; l++) {
            size_t r = 8 * q + l;
            cur[l] = r < n ? pp->short_start[r] : 0;
            end[l] = r < n ? pp->short_start[r + 1] : 0;
        }
        if (fill)
            pp->tile_start[q] = g;
        for (;;) {
            uint32_t src = UINT32_MAX;
            for (size_t l = 0; l < 8; l++)
                if (cur[l] < end[l] && pp->short_src[cur[l]] < src)
                    src = pp->short_src[cur[l]];
            if (src == UINT32_MAX)
                break;
            unsigned left = 0; /* lanes whose current entry has this source */
            for (size_t l = 0; l < 8; l++)
                if (cur[l] < end[l] && pp->short_src[cur[l]] == src)
                    left |= 1u << l;
            while (left) {
                size_t l0 = (size_t)__builtin_ctz(left);
                int64_t off = pp->short_off[cur[l0]];
                unsigned mask = 0;
                for (size_t l = l0; l < 8; l++)
                    if ((left >> l & 1) && pp->short_off[cur[l]] == off)
                        mask |= 1u << l;
                left &= ~mask;
                if (fill) {
                    pp->tile_src[g] = src;
                    pp->tile_off[g] = off;
                    pp->tile_mask[g] = (uint8_t)mask;
                    double *w = pp->tile_w + 24 * g;
                    for (size_t l = 0; l < 8; l++)
                        for (size_t c = 0; c < 3; c++)
                            w[8 * c + l] = mask >> l & 1 ? pp->short_w[3 * cur[l] + c] : 0.0;
                }
                g++;
            }
            for (size_t l = 0; l < 8; l++)
                if (cur[l] < end[l] && pp->short_src[cur[l]] == src)
                    cur[l]++;
        }
    }
    if (fill)
        pp->tile_start[nq] = g;
    return g;
}

/* Tiles only where they pay: at least 4 entries per tile on average. A tile costs about as much
 * as 8 entries' work whatever its occupancy, and the list's cost per entry is near 4 of a full
 * tile's (bench_corners: 2.6 entries per tile, delays of 4 to 7 steps, ran 0.8 - 1.2x the list's
 * speed; 7 - 8 per tile, 3 - 4.6x). Sparse short pairs stay on the list; receivers of one block
 * with different delay steps go to the window tiles where those pay. */
static ds_status build_tiles(ds__pairs *pp) {
    if (pp->fixed || !pp->nshort)
        return DS_OK;
    size_t nt = tile_pass(pp, 0);
    /* Window tiles (short_tiles.c) where these do not pay (delay steps that differ within
     * blocks), and on AVX-512F also where these would not fit a cache of 1 MiB: at 85 bytes per
     * tile against 205 they ran faster out of cache (bench_corners, N = 1000: 0.70 - 0.75 against
     * 1.0 - 1.9 ns per pair-step), a little slower in it (N = 50, 150: 0.68 - 0.76 against 0.61 -
     * 0.70; docs/benchmarks.md "Slow corners"). */
    const int isa = ds__cpu_isa();
    if (isa != DS__ISA_SCALAR &&
        (4 * nt > pp->nshort || (isa == DS__ISA_AVX512 && 205 * nt > ((size_t)1 << 20)))) {
        ds_status st = ds__wtiles_build(pp);
        if (st != DS_OK || pp->wtiles)
            return st;
    }
    if (4 * nt > pp->nshort)
        return DS_OK;
    pp->tile_start = malloc((pp->npad / 8 + 1) * sizeof *pp->tile_start);
    pp->tile_src = malloc(nt * sizeof *pp->tile_src);
    pp->tile_off = malloc(nt * sizeof *pp->tile_off);
    pp->tile_mask = malloc(nt * sizeof *pp->tile_mask);
    pp->tile_w = alloc64(24 * nt * sizeof *pp->tile_w);
    if (!pp->tile_start || !pp->tile_src || !pp->tile_off || !pp->tile_mask || !pp->tile_w)
        return DS_ERR_NOMEM;
    pp->ntiles = tile_pass(pp, 1);
    return DS_OK;
}

ds_status ds__pairs_init(ds__pairs *pp, size_t n, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                         double *rowsum) {
    return ds__pairs_init_rows(pp, n, dt, symmetric, tau, NULL, ctx, rowsum, 0);
}

ds_status ds__pairs_init_rows(ds__pairs *pp, size_t n, double dt, int symmetric,
                              double (*tau)(const void *ctx, size_t i, size_t j),
                              ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                              int threads) {
    return ds__pairs_init_split(pp, n, dt, symmetric, tau, tau_row, ctx, rowsum, threads, NULL);
}

/* The rows this process holds (all in one process) and their places: row j's stencils from
 * s + row_start[j], the held rows packed from R0 = rows_lo, shifted by R0 so that the kernels'
 * row pointer s + row_start[j] - j - 1 stays inside the allocation (row_start[j] - j - 1 >= -1
 * for every held row; 8 zeros precede s). */
static ds_status hold_rows(ds__pairs *pp, int symmetric, const ds__scan_split *sc) {
    const size_t n = pp->n;
    pp->rows_lo = 0;
    pp->rows_hi = n;
    if (sc && sc->size > 1) {
        pp->rows_lo = pp->chunk_row[ds_split_first_chunk(pp->nchunks, sc->rank, sc->size)];
        pp->rows_hi = pp->chunk_row[ds_split_first_chunk(pp->nchunks, sc->rank + 1, sc->size)];
    }
    const size_t r0 = pp->rows_lo, shift = pp->row_start[r0] - r0;
    const size_t held = pp->row_start[pp->rows_hi] - pp->row_start[r0];
    for (size_t j = 0; j <= n; j++) /* rows outside [r0, rows_hi): not used */
        pp->row_start[j] = j >= r0 && j <= pp->rows_hi ? pp->row_start[j] - shift : r0;
    pp->s = alloc_stencils(r0, held);
    if (!symmetric)
        pp->s_t = alloc_stencils(r0, held);
    return pp->s && (symmetric || pp->s_t) ? DS_OK : DS_ERR_NOMEM;
}

ds_status ds__pairs_init_split(ds__pairs *pp, size_t n, double dt, int symmetric,
                               double (*tau)(const void *ctx, size_t i, size_t j),
                               ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                               int threads, const ds__scan_split *sc) {
    ds_status st = DS_ERR_NOMEM;
    memset(pp, 0, sizeof *pp);
    if (n < 2 || n > UINT32_MAX || !(dt > 0.0)) /* agents are uint32 in the short-pair lists */
        return DS_ERR_INVALID;
    pp->n = n;
    pp->npad = pad8(n);
    pp->npairs = n * (n - 1) / 2;
    pp->row_start = malloc((n + 1) * sizeof *pp->row_start);
    if (!pp->row_start)
        goto cleanup;
    size_t p = 0;
    for (size_t j = 0; j < n; j++) {
        pp->row_start[j] = p;
        p += n - 1 - j;
    }
    pp->row_start[n] = p;
    /* The chunks first (from the pairs' row starts): a split process stores its chunks' rows. */
    if ((st = ds__pairs_sums_init(pp)) != DS_OK || (st = hold_rows(pp, symmetric, sc)) != DS_OK)
        goto cleanup;
    /* Sampling a delay costs more than a pair-step (2 ns along a row for the uniform law, about
     * 5 ns for the Gaussian, bench_draws), so rows are drawn on the run's threads, each stencil
     * first touched by the thread that draws it; the short lists, the row sums and the ring
     * length come out of the same pass (pairs_scan.c). Every stencil converts its s = tau/dt to
     * int32 (here, in the short lists and in the kernels), defined only below 2^31: the pass
     * refuses a delay function that breaks the callers' promise of delays under 1e9 steps. */
    const ds__scan_src src = {tau, tau_row, ctx, dt, symmetric, pp->s, pp->s_t, pp->row_start};
    if ((st = ds__pairs_scan(pp, &src, pp->rows_lo, pp->rows_hi, sc, rowsum, threads)) != DS_OK ||
        (st = build_tiles(pp)) != DS_OK)
        goto cleanup;
    return DS_OK;
cleanup:
    ds__pairs_release(pp);
    return st;
}

/* ---------------------------------------------------------------- portable path */

/* Weights and doubled ring offset of a long stencil; a short one (m < B) gets zero weights at
 * offset 0, which is inside the ring, so the kernels need no branch. */
static inline void decode_long(double s, int32_t lm2, double w[3], int64_t *o2) {
    int32_t m = (int32_t)s; /* s >= 0: truncation is floor */
    if (m < DS__BLOCK) {
        w[0] = w[1] = w[2] = 0.0;
        *o2 = 0;
        return;
    }
    ds__lagrange3(s - (double)m, w);
    *o2 = 2 * (int64_t)(lm2 - m);
}

/* The B steps of one direction: out[v] = fma(w2, h[v + 4], fma(w1, h[v + 2], fma(w0, h[v],
 * out[v]))). C's fma rounds once, like the SIMD paths' fused multiply-adds, so the bits agree on
 * every machine (on a CPU without FMA, libm computes it exactly in software: slow, but that path is
 * a fallback). */
static inline void block_terms(const double *h, const double w[3], double *out) {
    for (int v = 0; v < BW; v++)
        out[v] = fma(w[2], h[v + 4], fma(w[1], h[v + 2], fma(w[0], h[v], out[v])));
}

/* Receivers per column tile: their ring windows (about 6 KB each for delays 2 +- 0.5 at
 * dt = 0.01) stay in L2 while the rows of a chunk pass over them. Tiling changes no output's
 * order of operations. */
enum { TILE = 128 };

void ds__rows_scalar(const ds__pairs *pp, const double *hist, size_t head0, size_t r0, size_t r1,
                     double *acc) {
    const size_t n = pp->n, stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    const double *hh = hist + 2 * head0;
    if (!pp->keep_acc)
        memset(acc, 0, pp->npad * BW * sizeof *acc);
    double *lanes = pp->lanes + BW * r0;
    memset(lanes, 0, (r1 - r0) * BW * sizeof *lanes);
    for (size_t c0 = r0 + 1; c0 < n; c0 += TILE) {
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;
        for (size_t j = r0; j < r1 && j + 1 < c1; j++) {
            const double *hj = hh + j * stride;
            /* s[i] is the stencil of pair (j, i), i > j. */
            const double *s = pp->s + pp->row_start[j] - j - 1;
            const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : NULL;
            double *row = lanes + BW * (j - r0);
            for (size_t i = j + 1 > c0 ? j + 1 : c0; i < c1; i++) {
                double w[3], wt[3];
                int64_t o2, o2t;
                decode_long(s[i], lm2, w, &o2);
                block_terms(hj + o2, w, acc + BW * i);
                if (st) {
                    decode_long(st[i], lm2, wt, &o2t);
                    block_terms(hh + i * stride + o2t, wt, row);
                } else {
                    block_terms(hh + i * stride + o2, w, row);
                }
            }
        }
    }
    /* Row j's own sum goes in after every row j' < j of the chunk has added to receiver j. */
    for (size_t j = r0; j < r1; j++)
        for (int v = 0; v < BW; v++)
            acc[BW * j + v] += lanes[BW * (j - r0) + v];
}

typedef ds__rows_fn rows_fn;

/* Rows [r0, r1) of a chunk: from the stored stencils, or regenerated into buffer b. */
static inline void chunk_rows(const ds__pairs *pp, rows_fn *rows, int b, const double *hist,
                              size_t head0, size_t r0, size_t r1, double *acc) {
    if (pp->regen)
        ds__pairs_regen_rows(pp, rows, b, hist, head0, r0, r1, acc);
    else
        rows(pp, hist, head0, r0, r1, acc);
}

static rows_fn *kernel_for(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return ds__rows_avx512;
    case DS__ISA_AVX2:
        return ds__rows_avx2;
#endif
    default:
        return ds__rows_scalar;
    }
}

/* Threads for nc chunks: no more than there are chunks, or regenerated stencils' buffers. */
static int team_size(const ds__pairs *pp, size_t nc, int threads) {
    int nt = (int)ds__chunks_team(nc ? nc : 1, threads);
    if (pp->regen && nt > ds__pairs_regen_buffers(pp))
        nt = ds__pairs_regen_buffers(pp);
    return nt < 1 ? 1 : nt;
}

/* One block's long pairs, chunk by chunk (ds__chunks_run's context): chunk lo + c into out + c
 * cnt, or (out NULL) into its thread's buffer of pp->partial. */
typedef struct {
    ds__pairs *pp;
    rows_fn *rows;
    const double *hist;
    size_t head0, lo, cnt;
    double *out;
} long_ctx;

static void long_chunk(void *ctx, size_t c, int t) {
    const long_ctx *k = ctx;
    const ds__pairs *pp = k->pp;
    double *acc = k->out ? k->out + c * k->cnt : pp->partial + (size_t)t * k->cnt;
    chunk_rows(pp, k->rows, t, k->hist, k->head0, pp->chunk_row[k->lo + c],
               pp->chunk_row[k->lo + c + 1], acc);
}

/* The streamed fold: block = p_0, then block += p_c, in chunk order. */
static void long_stream_fold(void *ctx, size_t c, int t) {
    const long_ctx *k = ctx;
    ds_split_fold(k->pp->block, k->pp->partial + (size_t)t * k->cnt, 1, k->cnt, k->cnt, c > 0);
}

/* Receivers [i0, i1): chunk order per output, whichever thread reduces it (the one fold of every
 * path: the streamed one's, a split run's transport). */
static void long_fold(void *ctx, size_t i0, size_t i1) {
    const long_ctx *k = ctx;
    ds__pairs *pp = k->pp;
    for (size_t i = i0; i < i1; i++)
        ds_split_fold(pp->block + BW * i, pp->partial + BW * i, pp->nchunks, k->cnt, BW, 0);
}

/* Many chunks (pp->stream): each thread computes a chunk into its own buffer and folds it into
 * block in chunk order (an ordered region): the same additions as long_fold, with a buffer per
 * thread instead of per chunk. The fold is serial, but at the N that has many chunks it is some
 * 0.1% of a chunk's work (N x 256 B read per chunk). */
static void stream_long(long_ctx *k, int threads) {
    const ds__pairs *pp = k->pp;
    int nt = team_size(pp, pp->nchunks, threads);
    if ((size_t)nt > pp->npartial)
        nt = (int)pp->npartial;
    k->out = NULL;
    ds__chunks_run_ordered(pp->nchunks, nt, long_chunk, long_stream_fold, k);
}

/* A split run (ds_swarm_set_split): this process's chunks [lo, hi) into its partial sums, the
 * transport's fold of every process's into block. */
static void split_long(long_ctx *k, int threads) {
    ds__pairs *pp = k->pp;
    struct ds__split *sp = pp->split;
    const size_t nloc = sp->info.hi - sp->info.lo;
    k->lo = sp->info.lo;
    k->cnt = sp->info.count;
    k->out = sp->partial;
    ds__chunks_run(nloc, team_size(pp, nloc, threads), long_chunk, k);
    ds_status st = sp->fn(sp->ctx, &sp->info, sp->partial, pp->block);
    if (sp->status == DS_OK)
        sp->status = st;
}

void ds__pairs_long(ds__pairs *pp, const double *hist, size_t head0, int threads) {
    const size_t nc = pp->nchunks;
    if (pp->fixed) {
        ds__fixed_long(pp, hist, head0);
        return;
    }
    long_ctx k = {pp, kernel_for(ds__cpu_isa()), hist, head0, 0, pp->npad * BW, pp->partial};
    if (pp->split) {
        split_long(&k, threads);
        return;
    }
    if (pp->stream) {
        stream_long(&k, threads);
        return;
    }
    if (nc == 1) {
        chunk_rows(pp, k.rows, 0, hist, head0, 0, pp->n, pp->block);
        return;
    }
    ds__chunks_run_fold(nc, team_size(pp, nc, threads), long_chunk, long_fold, pp->n, &k);
}

/* Receivers [r0, r1) of the short list, each receiver's list in order. */
static void short_rows(const ds__pairs *pp, const double *hh, size_t r0, size_t r1, double *out) {
    const size_t stride = 4 * pp->L;
    for (size_t r = r0; r < r1; r++) {
        double sx = out[2 * r], sy = out[2 * r + 1];
        for (size_t e = pp->short_start[r]; e < pp->short_start[r + 1]; e++) {
            const double *h = hh + pp->short_src[e] * stride + pp->short_off[e];
            const double *w = pp->short_w + 3 * e;
            sx += (w[0] * h[0] + w[1] * h[2]) + w[2] * h[4];
            sy += (w[0] * h[1] + w[1] * h[3]) + w[2] * h[5];
        }
        out[2 * r] = sx;
        out[2 * r + 1] = sy;
    }
}

/* The tiles of receiver blocks [q0, q1): per block, the 8 receivers' sums in lanes, one tile
 * after another (sources ascending); each lane's term (w0 h0 + w1 h1) + w2 h2 as the list's, with
 * the source's three slots shared by the lanes. Lanes outside the mask keep their sum. */
void ds__tiles_scalar(const ds__pairs *pp, const double *hh, size_t q0, size_t q1, double *out) {
    const size_t n = pp->n, stride = 4 * pp->L;
    for (size_t q = q0; q < q1; q++) {
        double ax[8], ay[8];
        size_t r0 = 8 * q, nl = n - r0 < 8 ? n - r0 : 8;
        for (size_t l = 0; l < nl; l++) {
            ax[l] = out[2 * (r0 + l)];
            ay[l] = out[2 * (r0 + l) + 1];
        }
        for (size_t g = pp->tile_start[q]; g < pp->tile_start[q + 1]; g++) {
            const double *h = hh + pp->tile_src[g] * stride + pp->tile_off[g];
            const double *w = pp->tile_w + 24 * g;
            const unsigned mask = pp->tile_mask[g];
            for (size_t l = 0; l < nl; l++)
                if (mask >> l & 1) {
                    ax[l] += (w[l] * h[0] + w[8 + l] * h[2]) + w[16 + l] * h[4];
                    ay[l] += (w[l] * h[1] + w[8 + l] * h[3]) + w[16 + l] * h[5];
                }
        }
        for (size_t l = 0; l < nl; l++) {
            out[2 * (r0 + l)] = ax[l];
            out[2 * (r0 + l) + 1] = ay[l];
        }
    }
}

typedef void tiles_fn(const ds__pairs *, const double *, size_t, size_t, double *);

static tiles_fn *tiles_for(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return ds__tiles_avx512;
    case DS__ISA_AVX2:
        return ds__tiles_avx2;
#endif
    default:
        return ds__tiles_scalar;
    }
}

void ds__pairs_short(const ds__pairs *pp, const double *hist, size_t head, double *out,
                     int threads) {
    if (pp->fixed) {
        ds__fixed_short(pp, hist, head, out);
        return;
    }
    if (!pp->tile_start) {
        if (!ds__wtiles_short(pp, hist + 2 * head, out, threads))
            ds__pairs_short_list(pp, hist, head, out, threads);
        return;
    }
    tiles_fn *tiles = tiles_for(ds__cpu_isa());
    const double *hh = hist + 2 * head;
    const size_t nq = pp->npad / 8;
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > 1 && pp->nshort > 65536) { /* as the list: blocks are independent, bits fixed */
#pragma omp parallel for schedule(static) num_threads(nt)
        for (size_t q = 0; q < nq; q++)
            tiles(pp, hh, q, q + 1, out);
        return;
    }
#else
    (void)threads;
#endif
    tiles(pp, hh, 0, nq, out);
}

void ds__pairs_short_list(const ds__pairs *pp, const double *hist, size_t head, double *out,
                          int threads) {
    if (!pp->nshort)
        return;
    const size_t n = pp->n;
    const double *hh = hist + 2 * head;
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    /* Each receiver's list in order, so the bits do not depend on how receivers are shared. A
     * short list too small for threads skips the OpenMP region altogether (entering one, even
     * with a false if clause, costs about a microsecond: the switching runs' per-step lists). */
    if (nt > 1 && pp->nshort > 65536) {
#pragma omp parallel for schedule(static) num_threads(nt)
        for (size_t r = 0; r < n; r++)
            short_rows(pp, hh, r, r + 1, out);
        return;
    }
#else
    (void)threads;
#endif
    short_rows(pp, hh, 0, n, out);
}

void ds__pairsum(ds__pairs *pp, const double *hist, size_t head, double *out, int threads) {
    ds__pairs_long(pp, hist, head, threads);
    for (size_t i = 0; i < pp->n; i++) {
        out[2 * i] = pp->block[BW * i];
        out[2 * i + 1] = pp->block[BW * i + 1];
    }
    ds__pairs_short(pp, hist, head, out, threads);
}

void ds__pairsum_ref(size_t n, const double *tau, double dt, const double *hist, size_t L,
                     uint64_t k, double *out) {
    const size_t stride = 4 * L;
    for (size_t i = 0; i < n; i++) {
        double sx = 0.0, sy = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double s = tau[i * n + j] / dt;
            double m = floor(s), f = s - m;
            double w[3];
            ds__lagrange3(f, w);
            for (int node = 0; node < 3; node++) {
                /* Absolute index k - m - 2 + node, taken modulo L in the first copy. */
                int64_t idx = (int64_t)k - (int64_t)m - 2 + node;
                int64_t slot = ((idx % (int64_t)L) + (int64_t)L) % (int64_t)L;
                const double *h = hist + j * stride + 2 * (size_t)slot;
                sx += w[node] * h[0];
                sy += w[node] * h[1];
            }
        }
        out[2 * i] = sx;
        out[2 * i + 1] = sy;
    }
}
