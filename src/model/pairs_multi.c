/*
 * pairs_multi.c - the long pairs' delayed sums of four tangent copies in one pass over the
 * stencils (pairs_multi.h gives the layouts and the contract).
 *
 * Why: a copy's long-pair sum through ds__pairs_long costs the run's own kernel, whose vector
 * lanes are the block's 16 time steps: its three stencil nodes are the window shifted by 0, 2 and
 * 4 doubles, which costs a shift per node and vector besides the fused multiply-adds. Here the
 * lanes are the four copies' (x, y) at one ring slot (8 doubles, one cache line), so the three
 * nodes of step t are the slots t, t + 1, t + 2 of the window: aligned loads, each loaded once,
 * no shift, and the stencil decoded once for four copies. The multiply-adds are the same in
 * number and order per copy: every lane computes fma(w2, z, fma(w1, y, fma(w0, x, s))) as
 * block_terms in pairs.c, the loops visit the pairs in ds__rows_scalar's order (column tiles of
 * 128 receivers, rows ascending, a row's own sum added after the chunk's rows), and the chunks
 * are folded in chunk order; so each lane holds the bits of ds__pairs_long for its copy.
 * Measured (docs/benchmarks.md, "The four-copy kernel"): 0.76 - 0.87 of four single-copy calls at
 * N = 50, 0.89 - 0.99 at N = 150; neither kernel is FMA-bound there: the receivers' windows and
 * sums come from L2, the same bytes in either layout, and a group's window is four copies' worth.
 *
 * Paths: AVX-512F (one zmm per slot, a row's 16 step sums in 16 registers), and the portable
 * loops compiled twice, plainly and for AVX2 + FMA (the compiler's vectors; C's fma rounds once
 * like the instructions, so all three agree bit for bit). Nothing here can fail.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "pairs_multi.h"

#include <math.h>
#include <string.h>

enum { B = DS__BLOCK, NL = DS__MULTI_LANES, BLEN = DS__MULTI_BLEN, TILE = 128 };

int ds__pairs_multi_ok(const ds__pairs *pp) {
    return pp->s && !pp->regen && !pp->fixed && !pp->split && !pp->stream && pp->n >= 2;
}

size_t ds__pairs_multi_scratch(const ds__pairs *pp) {
    return pp->n * BLEN + (pp->nchunks > 1 ? pp->nchunks * pp->npad * BLEN : 0);
}

void ds__multi_ring_put(double *ring, const double *hist, size_t n, size_t L, size_t c, size_t e0,
                        size_t e1) {
    const size_t ms = ds__multi_stride(L);
    for (size_t q = 0; q < n; q++) {
        const double *h = hist + q * 4 * L;
        double *g = ring + q * ms + 2 * c;
        for (size_t e = e0; e < e1; e++) {
            g[NL * e] = h[2 * e];
            g[NL * e + 1] = h[2 * e + 1];
        }
    }
}

/* A long stencil's weights and slot offset L - 2 - m; a short one (m < B) gets zero weights at
 * offset 0, as decode_long in pairs.c. */
static inline size_t decode(double s, int32_t lm2, double w[3]) {
    const int32_t m = (int32_t)s; /* s >= 0: truncation is floor */
    if (m < B) {
        w[0] = w[1] = w[2] = 0.0;
        return 0;
    }
    ds__lagrange3(s - (double)m, w);
    return (size_t)(lm2 - m);
}

/* The portable pass: out[t][l] gets the window's slots t, t + 1, t + 2 (lane l) weighted. */
#define MULTI_WINDOW_BODY                                                                          \
    for (int t = 0; t < B; t++)                                                                    \
        for (int l = 0; l < NL; l++)                                                               \
            out[NL * t + l] =                                                                      \
                fma(w[2], p[NL * (t + 2) + l],                                                     \
                    fma(w[1], p[NL * (t + 1) + l], fma(w[0], p[NL * t + l], out[NL * t + l])));

/* Rows [r0, r1) of one chunk into acc (npad BLEN, zeroed here), row sums in lanes + BLEN j, in
 * ds__rows_scalar's order. */
#define MULTI_ROWS_BODY(window)                                                                    \
    const size_t n = pp->n, ms = ds__multi_stride(pp->L);                                          \
    const int32_t lm2 = (int32_t)pp->L - 2;                                                        \
    const double *hh = ring + NL * head0;                                                          \
    memset(acc, 0, pp->npad *BLEN * sizeof *acc);                                                  \
    memset(lanes + BLEN * r0, 0, (r1 - r0) * BLEN * sizeof *lanes);                                \
    for (size_t c0 = r0 + 1; c0 < n; c0 += TILE) {                                                 \
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;                                           \
        for (size_t j = r0; j < r1 && j + 1 < c1; j++) {                                           \
            const double *hj = hh + j * ms;                                                        \
            const double *s = pp->s + pp->row_start[j] - j - 1;                                    \
            const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : NULL;                \
            double *row = lanes + BLEN * j;                                                        \
            for (size_t i = j + 1 > c0 ? j + 1 : c0; i < c1; i++) {                                \
                double w[3], wt[3];                                                                \
                const size_t o = decode(s[i], lm2, w);                                             \
                window(hj + NL * o, w, acc + BLEN * i);                                            \
                if (st) {                                                                          \
                    const size_t ot = decode(st[i], lm2, wt);                                      \
                    window(hh + i * ms + NL * ot, wt, row);                                        \
                } else {                                                                           \
                    window(hh + i * ms + NL * o, w, row);                                          \
                }                                                                                  \
            }                                                                                      \
        }                                                                                          \
    }                                                                                              \
    for (size_t j = r0; j < r1; j++)                                                               \
        for (int v = 0; v < BLEN; v++)                                                             \
            acc[BLEN * j + v] += lanes[BLEN * j + v];

static inline void window_scalar(const double *restrict p, const double w[3],
                                 double *restrict out) {
    MULTI_WINDOW_BODY
}

static void rows_scalar(const ds__pairs *pp, const double *ring, size_t head0, size_t r0, size_t r1,
                        double *acc, double *lanes) {
    MULTI_ROWS_BODY(window_scalar)
}

typedef void rows_fn(const ds__pairs *, const double *, size_t, size_t, size_t, double *, double *);

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#define T_AVX2 __attribute__((target("avx2,fma")))

T_AVX2 static inline void window_avx2(const double *restrict p, const double w[3],
                                      double *restrict out){MULTI_WINDOW_BODY}

T_AVX2 static void rows_avx2(const ds__pairs *pp, const double *ring, size_t head0, size_t r0,
                             size_t r1, double *acc, double *lanes) {
    MULTI_ROWS_BODY(window_avx2)
}

#define T_512 __attribute__((target("avx512f,fma")))

/* s[t] = fma(W2, slot t + 2, fma(W1, slot t + 1, fma(W0, slot t, s[t]))), each slot loaded once. */
#define WIN512(p, s, LOADS, STORES)                                                                \
    do {                                                                                           \
        __m512d x0 = _mm512_load_pd(p), x1 = _mm512_load_pd((p) + NL);                             \
        for (int t = 0; t < B; t++) {                                                              \
            const __m512d x2 = _mm512_load_pd((p) + NL * (t + 2));                                 \
            LOADS;                                                                                 \
            s[t] =                                                                                 \
                _mm512_fmadd_pd(W2, x2, _mm512_fmadd_pd(W1, x1, _mm512_fmadd_pd(W0, x0, s[t])));   \
            STORES;                                                                                \
            x0 = x1;                                                                               \
            x1 = x2;                                                                               \
        }                                                                                          \
    } while (0)

/* One pair's direction into a receiver's sums in memory (a), or a row's in registers (rs). */
T_512 static inline __attribute__((always_inline)) void win512_mem(const double *p,
                                                                   const double w[3], double *a) {
    const __m512d W0 = _mm512_set1_pd(w[0]), W1 = _mm512_set1_pd(w[1]), W2 = _mm512_set1_pd(w[2]);
    __m512d s[B];
    WIN512(p, s, s[t] = _mm512_load_pd(a + NL * t), _mm512_store_pd(a + NL * t, s[t]));
}

T_512 static inline __attribute__((always_inline)) void win512_reg(const double *p,
                                                                   const double w[3], __m512d *s) {
    const __m512d W0 = _mm512_set1_pd(w[0]), W1 = _mm512_set1_pd(w[1]), W2 = _mm512_set1_pd(w[2]);
    WIN512(p, s, (void)0, (void)0);
}

/* One row j's pairs with the receivers [i0, c1): its own sums rs in registers. */
T_512 static inline __attribute__((always_inline)) void
row512(const ds__pairs *pp, const double *hh, size_t ms, int32_t lm2, size_t j, size_t i0,
       size_t c1, double *acc, __m512d *rs, int pf) {
    const double *hj = hh + j * ms;
    const double *s = pp->s + pp->row_start[j] - j - 1;
    const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : NULL;
    for (size_t i = i0; i < c1; i++) {
        double w[3], wt[3];
        const size_t o = decode(s[i], lm2, w);
        if (pf && i + 4 < c1) {
            /* The window of the receiver 4 ahead (B + 2 lines) from L2 at best: asked for early,
             * as in pairs_simd.h (from 128 agents on; prefetches never fault). */
            const double sp = st ? st[i + 4] : s[i + 4];
            if ((int32_t)sp >= B) {
                const double *p = hh + (i + 4) * ms + NL * (size_t)(lm2 - (int32_t)sp);
                for (int l = 0; l < B + 2; l++)
                    _mm_prefetch((const char *)(p + NL * l), _MM_HINT_T0);
            }
        }
        win512_mem(hj + NL * o, w, acc + BLEN * i);
        if (st) {
            const size_t ot = decode(st[i], lm2, wt);
            win512_reg(hh + i * ms + NL * ot, wt, rs);
        } else {
            win512_reg(hh + i * ms + NL * o, w, rs);
        }
    }
}

T_512 static void rows_avx512(const ds__pairs *pp, const double *ring, size_t head0, size_t r0,
                              size_t r1, double *acc, double *lanes) {
    const size_t n = pp->n, ms = ds__multi_stride(pp->L);
    const int32_t lm2 = (int32_t)pp->L - 2;
    const double *hh = ring + NL * head0;
    memset(acc, 0, pp->npad * BLEN * sizeof *acc);
    memset(lanes + BLEN * r0, 0, (r1 - r0) * BLEN * sizeof *lanes);
    for (size_t c0 = r0 + 1; c0 < n; c0 += TILE) {
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;
        for (size_t j = r0; j < r1 && j + 1 < c1; j++) {
            double *row = lanes + BLEN * j;
            __m512d rs[B];
            for (int t = 0; t < B; t++)
                rs[t] = _mm512_load_pd(row + NL * t);
            row512(pp, hh, ms, lm2, j, j + 1 > c0 ? j + 1 : c0, c1, acc, rs, n >= 128);
            for (int t = 0; t < B; t++)
                _mm512_store_pd(row + NL * t, rs[t]);
        }
    }
    for (size_t j = r0; j < r1; j++)
        for (int t = 0; t < B; t++)
            _mm512_store_pd(acc + BLEN * j + NL * t,
                            _mm512_add_pd(_mm512_load_pd(acc + BLEN * j + NL * t),
                                          _mm512_load_pd(lanes + BLEN * j + NL * t)));
}
#endif

static rows_fn *rows_for(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return rows_avx512;
    case DS__ISA_AVX2:
        return rows_avx2;
#endif
    default:
        return rows_scalar;
    }
}

/* Chunk c into its partial sums; the fold of receivers [i0, i1) in chunk order. */
typedef struct {
    const ds__pairs *pp;
    rows_fn *rows;
    const double *ring;
    size_t head0;
    double *out, *lanes, *part;
} multi_ctx;

static void multi_chunk(void *ctx, size_t c, int t) {
    const multi_ctx *k = ctx;
    (void)t;
    k->rows(k->pp, k->ring, k->head0, k->pp->chunk_row[c], k->pp->chunk_row[c + 1],
            k->part + c * k->pp->npad * BLEN, k->lanes);
}

static void multi_fold(void *ctx, size_t i0, size_t i1) {
    const multi_ctx *k = ctx;
    const size_t cnt = k->pp->npad * BLEN;
    for (size_t i = i0; i < i1; i++)
        ds_split_fold(k->out + BLEN * i, k->part + BLEN * i, k->pp->nchunks, cnt, BLEN, 0);
}

void ds__pairs_long_multi(const ds__pairs *pp, const double *ring, size_t head0, double *out,
                          double *scratch, int threads) {
    multi_ctx k = {pp, rows_for(ds__cpu_isa()), ring, head0, out, scratch, scratch + pp->n * BLEN};
    if (pp->nchunks == 1) {
        k.rows(pp, ring, head0, 0, pp->n, out, k.lanes);
        return;
    }
    ds__chunks_run_fold(pp->nchunks, (int)ds__chunks_team(pp->nchunks, threads), multi_chunk,
                        multi_fold, pp->n, &k);
}
