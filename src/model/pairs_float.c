/*
 * pairs_float.c - the tangent copies' long pairs from a float ring (pairs_float.h gives the
 * contract): the loops of pairs_float_body.h on three paths, the rings' conversions and the
 * chunks' fold.
 *
 * Why: a copy's long pairs through ds__pairs_long cost the swarm's own kernel (docs/benchmarks.md,
 * "The tangent copies in float"), so K copies cost at least K times the run's kernel. The copy is
 * a linear perturbation renormalised at every QR: its sums need the accuracy of the exponents'
 * statistics (standard errors of about 1e-4), not the trajectory's. In float, a zmm register
 * holds a whole half block (16 steps of (x, y) in 2 registers instead of 4), so a pair takes
 * half the fused multiply-adds, shifts and window loads of the double kernel; the loops are the
 * double kernel's (tiles of 128 receivers, two rows a pass, decode batches of 64 pairs).
 *
 * Paths: AVX-512F (pairs_float_avx512.h: node 0 by unaligned loads, nodes 1 and 2 shifted from it
 * by valignd), AVX2 + FMA (pairs_float_avx2.h: every node by unaligned loads), and portable C.
 * C's fmaf rounds once like the instructions, float-to-double conversions are exact and the double
 * additions come in one order, so the three agree bit for bit. Nothing here can fail.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "pairs_float.h"

#include <math.h>
#include <string.h>

enum { PF_BW = 2 * DS__BLOCK, PF_DEC = 64, PF_TILE = 128 };

int ds__pairs_float_ok(const ds__pairs *pp) {
    return pp->s && !pp->s_t && !pp->regen && !pp->fixed && !pp->split && pp->n >= 2;
}

/* A buffer's receivers' float sums, in doubles (npad 2B floats). */
static size_t facc_doubles(const ds__pairs *pp) {
    return pp->npad * PF_BW / 2;
}

size_t ds__pairs_float_buffers(const ds__pairs *pp, int threads) {
    return pp->nchunks == 1 ? 1 : pp->stream ? ds__chunks_team(pp->nchunks, threads) : pp->nchunks;
}

size_t ds__pairs_float_scratch(const ds__pairs *pp, size_t nbuf) {
    return pp->n * PF_BW + nbuf * facc_doubles(pp) +
           (pp->nchunks > 1 ? nbuf * pp->npad * PF_BW : 0);
}

double ds__pairs_float_bound(void) {
    const double k = 3.0 * DS__FLOAT_FLUSH + 2.0;
    return k / (1.0 - k * 0x1p-24) + 1.0;
}

void ds__float_ring_put(float *fring, const double *hist, size_t nf) {
    for (size_t e = 0; e < nf; e++)
        fring[e] = (float)hist[e];
}

/* The portable primitives: the decode (defined for the portable and the AVX2 paths) gives a long
 * stencil's weights as ds__lagrange3 in double, rounded to float, and its doubled ring offset, a
 * short one (m < B) zero weights at offset 0; the window and the flush as pairs_float_body.h
 * states them. */
#define PF_DECODE_OP(SUF, ATTR)                                                                    \
    ATTR static inline void pf_decode##SUF(const double *s, size_t ib, size_t cnt, int32_t lm2,    \
                                           float *w0, float *w1, float *w2, int64_t *o2) {         \
        for (size_t q = 0; q < cnt; q++) {                                                         \
            const double sv = s[ib + q];                                                           \
            const int32_t m = (int32_t)sv; /* s >= 0: truncation is floor */                       \
            if (m < DS__BLOCK) {                                                                   \
                w0[q] = w1[q] = w2[q] = 0.0f;                                                      \
                o2[q] = 0;                                                                         \
                continue;                                                                          \
            }                                                                                      \
            const double f = sv - (double)m, a = 1.0 - f, b = 2.0 - f;                             \
            w0[q] = (float)(-0.5 * f * a);                                                         \
            w1[q] = (float)(f * b);                                                                \
            w2[q] = (float)(0.5 * a * b);                                                          \
            o2[q] = 2 * (int64_t)(lm2 - m);                                                        \
        }                                                                                          \
    }
#define PF_PORTABLE_OPS(SUF, ATTR)                                                                 \
    PF_DECODE_OP(SUF, ATTR)                                                                        \
    ATTR static inline void pf_win##SUF(const float *restrict p, float w0, float w1, float w2,     \
                                        float *restrict a) {                                       \
        for (int l = 0; l < PF_BW; l++)                                                            \
            a[l] = fmaf(w2, p[l + 4], fmaf(w1, p[l + 2], fmaf(w0, p[l], a[l])));                   \
    }                                                                                              \
    ATTR static inline void pf_flush##SUF(float *restrict a, double *restrict d) {                 \
        for (int l = 0; l < PF_BW; l++) {                                                          \
            d[l] += (double)a[l];                                                                  \
            a[l] = 0.0f;                                                                           \
        }                                                                                          \
    }

#define PF_DECL(a) float a[PF_BW]
#define PF_P float *
#define PF_ZERO(a) memset(a, 0, PF_BW * sizeof(float))
#define PF_LD(a, fp) memcpy(a, fp, PF_BW * sizeof(float))
#define PF_ST(fp, a) memcpy(fp, a, PF_BW * sizeof(float))
#define PF_PREFETCH(p) ((void)(p))

/* The portable path. */
PF_PORTABLE_OPS(_c, )
#define PF_FN(name) pf_##name##_c
#define PF_T
#define PF_TI static inline
#define PF_WIN(p, w0, w1, w2, a) pf_win_c(p, w0, w1, w2, a)
#define PF_FLUSH(a, d) pf_flush_c(a, d)
#define PF_DECODE(s, ib, cnt, lm2, w0, w1, w2, o2) pf_decode_c(s, ib, cnt, lm2, w0, w1, w2, o2)
#include "pairs_float_body.h"
#undef PF_FN
#undef PF_T
#undef PF_TI
#undef PF_WIN
#undef PF_FLUSH
#undef PF_DECODE

typedef void rows_fn(const ds__pairs *, const float *, size_t, size_t, size_t, double *, float *,
                     double *);

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

/* The AVX2 + FMA path: the portable decode compiled for it, the rest on ymm registers
 * (pairs_float_avx2.h; the portable loops compiled for AVX2 kept their sums in memory and ran at
 * 1.7 times the double AVX2 kernel's time). */
#define T_AVX2 __attribute__((target("avx2,fma")))
PF_DECODE_OP(_a2, T_AVX2)
#undef PF_DECL
#undef PF_P
#undef PF_ZERO
#undef PF_LD
#undef PF_ST
#undef PF_PREFETCH

#include "pairs_float_avx2.h"
#include "pairs_float_avx512.h"
#endif

static rows_fn *rows_for(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return pf_rows_512;
    case DS__ISA_AVX2:
        return pf_rows_y2;
#endif
    default:
        return pf_rows_c;
    }
}

/* Chunk c into its partial sums (buffer c, or thread t's when streamed); the fold of receivers
 * [i0, i1) in chunk order, or (streamed) chunk c's buffer into out once chunks 0 .. c - 1 are in:
 * the same additions in the same order. */
typedef struct {
    const ds__pairs *pp;
    rows_fn *rows;
    const float *fring;
    size_t head0;
    double *out, *rowsum, *facc, *part;
} float_ctx;

static void float_chunk(void *ctx, size_t c, int t) {
    const float_ctx *k = ctx;
    const size_t b = k->pp->stream ? (size_t)t : c;
    k->rows(k->pp, k->fring, k->head0, k->pp->chunk_row[c], k->pp->chunk_row[c + 1],
            k->part + b * k->pp->npad * PF_BW, (float *)(k->facc + b * facc_doubles(k->pp)),
            k->rowsum);
}

static void float_fold(void *ctx, size_t i0, size_t i1) {
    const float_ctx *k = ctx;
    const size_t cnt = k->pp->npad * PF_BW;
    for (size_t i = i0; i < i1; i++)
        ds_split_fold(k->out + PF_BW * i, k->part + PF_BW * i, k->pp->nchunks, cnt, PF_BW, 0);
}

static void float_stream_fold(void *ctx, size_t c, int t) {
    const float_ctx *k = ctx;
    const size_t cnt = k->pp->npad * PF_BW;
    ds_split_fold(k->out, k->part + (size_t)t * cnt, 1, cnt, cnt, c > 0);
}

void ds__pairs_long_float(const ds__pairs *pp, const float *fring, size_t head0, double *out,
                          double *scratch, size_t nbuf, int threads) {
    const size_t nc = pp->nchunks;
    double *facc = scratch + pp->n * PF_BW;
    float_ctx k = {pp,   rows_for(ds__cpu_isa()),       fring, head0, out, scratch,
                   facc, facc + nbuf * facc_doubles(pp)};
    if (nc == 1) {
        k.rows(pp, fring, head0, 0, pp->n, out, (float *)facc, scratch);
        return;
    }
    int nt = (int)ds__chunks_team(nc, threads);
    if (!pp->stream) {
        ds__chunks_run_fold(nc, nt, float_chunk, float_fold, pp->n, &k);
        return;
    }
    if ((size_t)nt > nbuf) /* a buffer per thread: no more threads than the scratch holds */
        nt = (int)nbuf;
    ds__chunks_run_ordered(nc, nt, float_chunk, float_stream_fold, &k);
}
