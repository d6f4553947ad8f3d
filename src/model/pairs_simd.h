/*
 * pairs_simd.h - the body of the SIMD long-pair kernels, included by pairs_avx2.c and
 * pairs_avx512.c with DS__SIMD_TARGET (the target attribute's string), DS__SIMD_NAME (the
 * long-pair function), DS__TILES_NAME (the short pairs' tile function) and DS__SIMD_W512 (1:
 * 512-bit vectors).
 *
 * The vector lanes are the block's time steps: for one pair and direction the B = DS__BLOCK = 16
 * steps of (x, y) are 32 consecutive doubles of the receiver's block sum, and the three stencil
 * nodes of those steps are 32 consecutive doubles of the source's ring at offsets 0, 2 and 4. So a
 * pair costs plain unaligned loads, three broadcast weights, and no gather, shuffle or horizontal
 * sum (gathers cost about 2 cycles per element on this class of CPU, measured). Asymmetric delays
 * run the same loop with a second decoded stencil per pair (s_t, the direction i -> j), exactly as
 * the portable path reads it, instead of falling back to that path. With DS__SIMD_ROW2 (default 1;
 * the AVX2 kernel sets 0) symmetric rows go two at a time over their common receivers: each
 * receiver's block sum is loaded and stored once for the two pairs, which add to it in row order,
 * and the two rows' sums are independent chains (11 - 14% less time on AVX-512F, measured). Every
 * output sees the operations of the portable path (pairs.c) in the same order, so the bits are the
 * same.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <immintrin.h>
#include <string.h>

/* Variants measured by bench_kvariants (docs/benchmarks.md); 0 is the production kernel. */
#ifndef DS__SIMD_NODES
#define DS__SIMD_NODES 0
#endif
#ifndef DS__SIMD_ROW2
#define DS__SIMD_ROW2 1
#endif

/* Stencils decoded at once; receivers per column tile (as in the portable path). */
enum { DS__SIMD_DEC = 64, DS__SIMD_TILE = 128 };

#define DS__T __attribute__((target(DS__SIMD_TARGET)))

/* Weights and doubled ring offsets of the receivers [ib, ib + cnt) of one row, cnt <= 64; a short
 * stencil (m < B) gets zero weights at offset 0, exactly as decode_long in pairs.c. Reads up to 7
 * stencils past the end, which the zero padding (or the next row) covers. */
DS__T static inline void simd_decode(const double *s, size_t ib, size_t cnt, int32_t lm2s,
                                     double *w0, double *w1, double *w2, int64_t *o2) {
#if DS__SIMD_W512
    const __m256i lm2 = _mm256_set1_epi32(lm2s), bm1 = _mm256_set1_epi32(DS__BLOCK - 1);
    for (size_t q = 0; q < cnt; q += 8) {
        __m512d sv = _mm512_loadu_pd(s + ib + q);
        __m256i m = _mm512_cvttpd_epi32(sv); /* s >= 0: truncation is floor */
        __mmask8 k = (__mmask8)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(m, bm1)));
        __m512d f = _mm512_sub_pd(sv, _mm512_cvtepi32_pd(m));
        __m512d a = _mm512_sub_pd(_mm512_set1_pd(1.0), f);
        __m512d b = _mm512_sub_pd(_mm512_set1_pd(2.0), f);
        _mm512_storeu_pd(w0 + q, _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(-0.5), f), a));
        _mm512_storeu_pd(w1 + q, _mm512_maskz_mul_pd(k, f, b));
        _mm512_storeu_pd(w2 + q, _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(0.5), a), b));
        __m512i o = _mm512_slli_epi64(_mm512_cvtepi32_epi64(_mm256_sub_epi32(lm2, m)), 1);
        _mm512_storeu_si512((void *)(o2 + q), _mm512_maskz_mov_epi64(k, o));
    }
#else
    const __m128i lm2 = _mm_set1_epi32(lm2s), bm1 = _mm_set1_epi32(DS__BLOCK - 1);
    for (size_t q = 0; q < cnt; q += 4) {
        __m256d sv = _mm256_loadu_pd(s + ib + q);
        __m128i m = _mm256_cvttpd_epi32(sv);
        __m256i k = _mm256_cvtepi32_epi64(_mm_cmpgt_epi32(m, bm1)); /* all ones where long */
        __m256d kd = _mm256_castsi256_pd(k);
        __m256d f = _mm256_sub_pd(sv, _mm256_cvtepi32_pd(m));
        __m256d a = _mm256_sub_pd(_mm256_set1_pd(1.0), f);
        __m256d b = _mm256_sub_pd(_mm256_set1_pd(2.0), f);
        __m256d v0 = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(-0.5), f), a);
        __m256d v1 = _mm256_mul_pd(f, b);
        __m256d v2 = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(0.5), a), b);
        _mm256_storeu_pd(w0 + q, _mm256_and_pd(v0, kd));
        _mm256_storeu_pd(w1 + q, _mm256_and_pd(v1, kd));
        _mm256_storeu_pd(w2 + q, _mm256_and_pd(v2, kd));
        __m256i o = _mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_sub_epi32(lm2, m)), 1);
        _mm256_storeu_si256((void *)(o2 + q), _mm256_and_si256(o, k));
    }
#endif
}

#if DS__SIMD_W512
typedef __m512d ds__vec;
#define DS__NV (DS__BLOCK / 4) /* vectors per receiver's block of 2B doubles */
#define DS__VW 8
#define DS__LD _mm512_loadu_pd
#define DS__ST _mm512_storeu_pd
#define DS__ADD _mm512_add_pd
#define DS__SET1 _mm512_set1_pd
#define DS__FMA _mm512_fmadd_pd
#else
typedef __m256d ds__vec;
#define DS__NV (DS__BLOCK / 2)
#define DS__VW 4
#define DS__LD _mm256_loadu_pd
#define DS__ST _mm256_storeu_pd
#define DS__ADD _mm256_add_pd
#define DS__SET1 _mm256_set1_pd
#define DS__FMA _mm256_fmadd_pd
#endif

/* s + w0 x + w1 y + w2 z for one vector of steps, as three fused multiply-adds in the portable
 * path's order (each rounds once, so every path gets the same bits); and the concatenation hi:lo
 * shifted down by k doubles. */
#define DS__ACC3(s, x, y, z) DS__FMA(W2, z, DS__FMA(W1, y, DS__FMA(W0, x, s)))
#if DS__SIMD_W512
#define DS__SHIFT(hi, lo, k)                                                                       \
    _mm512_castsi512_pd(_mm512_alignr_epi64(_mm512_castpd_si512(hi), _mm512_castpd_si512(lo), k))
#endif

/* One direction of one pair: s[v] += the block's steps of the window at p (2B + 4 doubles). */
DS__T static inline __attribute__((always_inline)) void
simd_window(const double *p, const ds__vec W0, const ds__vec W1, const ds__vec W2, ds__vec *s) {
#if DS__SIMD_W512 && DS__SIMD_NODES == 1
    /* Every node loaded at its own unaligned address: 3 B/4 loads, no shift. */
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], _mm512_loadu_pd(p + 8 * v), _mm512_loadu_pd(p + 8 * v + 2),
                        _mm512_loadu_pd(p + 8 * v + 4));
#elif DS__SIMD_W512 && DS__SIMD_NODES == 2
    /* Nodes 0 and 2 loaded, node 1 shifted from node 0's neighbours. */
    __m512d a[DS__NV + 1];
    for (int v = 0; v < DS__NV; v++)
        a[v] = _mm512_loadu_pd(p + 8 * v);
    a[DS__NV] = _mm512_maskz_loadu_pd(0x0F, p + 8 * DS__NV);
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], a[v], DS__SHIFT(a[v + 1], a[v], 2), _mm512_loadu_pd(p + 8 * v + 4));
#elif DS__SIMD_W512 && DS__SIMD_NODES == 3
    /* Nodes 0 and 1 loaded, node 2 shifted. */
    __m512d a[DS__NV + 1];
    for (int v = 0; v < DS__NV; v++)
        a[v] = _mm512_loadu_pd(p + 8 * v);
    a[DS__NV] = _mm512_maskz_loadu_pd(0x0F, p + 8 * DS__NV);
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], a[v], _mm512_loadu_pd(p + 8 * v + 2), DS__SHIFT(a[v + 1], a[v], 4));
#elif DS__SIMD_W512 && DS__SIMD_NODES == 4
    /* Aligned loads (no line split; the ends masked to the window), node 0 put together by a
     * two-source permute at the window's misalignment r, nodes 1 and 2 shifted. */
    const unsigned r = (unsigned)((uintptr_t)p >> 3) & 7u;
    const double *pa = p - r;
    const __m512i idx = _mm512_add_epi64(_mm512_set1_epi64((long long)r),
                                         _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7));
    __m512d A[DS__NV + 2], a[DS__NV + 1];
    for (int v = 0; v < DS__NV; v++)
        A[v] = _mm512_load_pd(pa + 8 * v);
    const unsigned tail = (1u << (r + 4)) - 1u; /* the last two lines' doubles of the window */
    A[DS__NV] = _mm512_maskz_load_pd((__mmask8)tail, pa + 8 * DS__NV);
    A[DS__NV + 1] = _mm512_maskz_load_pd((__mmask8)(tail >> 8), pa + 8 * DS__NV + 8);
    for (int v = 0; v <= DS__NV; v++)
        a[v] = _mm512_permutex2var_pd(A[v], idx, A[v + 1]);
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], a[v], DS__SHIFT(a[v + 1], a[v], 2), DS__SHIFT(a[v + 1], a[v], 4));
#elif DS__SIMD_W512
    /* B/4 + 1 loads (the last masked to the 4 doubles needed) and shifts between neighbours. */
    __m512d a[DS__NV + 1];
    for (int v = 0; v < DS__NV; v++)
        a[v] = _mm512_loadu_pd(p + 8 * v);
    a[DS__NV] = _mm512_maskz_loadu_pd(0x0F, p + 8 * DS__NV);
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], a[v], DS__SHIFT(a[v + 1], a[v], 2), DS__SHIFT(a[v + 1], a[v], 4));
#else
    /* 4 doubles per vector: node 0 of vector v is vector v + 1 itself, node 1 the middle of the
     * two. */
    __m256d a[DS__NV + 1];
    for (int v = 0; v <= DS__NV; v++)
        a[v] = _mm256_loadu_pd(p + 4 * v);
    for (int v = 0; v < DS__NV; v++)
        s[v] = DS__ACC3(s[v], a[v], _mm256_permute2f128_pd(a[v], a[v + 1], 0x21), a[v + 1]);
#endif
}

/* Row j's pairs with the receivers [i0, c1): the receivers' block sums in acc, row j's own in rs.
 * st: the stencils of the direction i -> j when delays are asymmetric (NULL: s serves both
 * directions). Specialised at compile time on prefetch and on asymmetry (asym = st != NULL). */
DS__T static inline __attribute__((always_inline)) void
simd_row(const double *hj, const double *hh, size_t stride, const double *s, const double *st,
         size_t i0, size_t c1, int32_t lm2, double *acc, ds__vec *rs, const int prefetch,
         const int asym) {
    enum { BW = 2 * DS__BLOCK };
    double w0[DS__SIMD_DEC], w1[DS__SIMD_DEC], w2[DS__SIMD_DEC];
    int64_t o2[DS__SIMD_DEC];
    /* The second direction's weights and offsets (asymmetric delays only; unused otherwise). */
    double v0[DS__SIMD_DEC], v1[DS__SIMD_DEC], v2[DS__SIMD_DEC];
    int64_t p2[DS__SIMD_DEC];
    for (size_t bb = i0; bb < c1; bb += DS__SIMD_DEC) {
        const size_t cnt = c1 - bb < DS__SIMD_DEC ? c1 - bb : DS__SIMD_DEC;
        simd_decode(s, bb, cnt, lm2, w0, w1, w2, o2);
        if (asym)
            simd_decode(st, bb, cnt, lm2, v0, v1, v2, p2);
        const double *hi = hh + bb * stride;
        double *ai = acc + BW * bb;
        for (size_t q = 0; q < cnt; q++, hi += stride, ai += BW) {
            const ds__vec W0 = DS__SET1(w0[q]), W1 = DS__SET1(w1[q]), W2 = DS__SET1(w2[q]);
            const double *pj = hj + o2[q], *pi = hi + (asym ? p2[q] : o2[q]);
            if (prefetch && q + 4 < cnt) {
                /* The window of the receiver 4 ahead (2B + 4 doubles, up to 6 lines)
                 * comes from L2 at best: ask for it early. Prefetches never fault. */
                const double *pf = hi + 4 * stride + (asym ? p2[q + 4] : o2[q + 4]);
                for (int l = 0; l < BW + 4; l += 8)
                    _mm_prefetch((const char *)(pf + l), _MM_HINT_T0);
                _mm_prefetch((const char *)(pf + BW + 3), _MM_HINT_T0);
            }
            /* j -> i into the receiver's block sum, i -> j into the row's. */
            ds__vec blk[DS__NV];
            for (int v = 0; v < DS__NV; v++)
                blk[v] = DS__LD(ai + DS__VW * v);
            simd_window(pj, W0, W1, W2, blk);
            for (int v = 0; v < DS__NV; v++)
                DS__ST(ai + DS__VW * v, blk[v]);
            if (asym)
                simd_window(pi, DS__SET1(v0[q]), DS__SET1(v1[q]), DS__SET1(v2[q]), rs);
            else
                simd_window(pi, W0, W1, W2, rs);
        }
    }
}

/* Rows j and k = j + 1 with the receivers [i0, c1), i0 > k, symmetric delays: each receiver's block
 * sum is loaded and stored once for both pairs and gets row j's terms, then row k's (the order of
 * the one-row loop); the two rows' sums are two independent chains. */
DS__T static inline __attribute__((always_inline)) void
simd_row2(const double *hj, const double *hk, const double *hh, size_t stride, const double *sj,
          const double *sk, size_t i0, size_t c1, int32_t lm2, double *acc, ds__vec *rj,
          ds__vec *rk, const int prefetch) {
    enum { BW = 2 * DS__BLOCK };
    double w0[DS__SIMD_DEC], w1[DS__SIMD_DEC], w2[DS__SIMD_DEC];
    double v0[DS__SIMD_DEC], v1[DS__SIMD_DEC], v2[DS__SIMD_DEC];
    int64_t o2[DS__SIMD_DEC], p2[DS__SIMD_DEC];
    for (size_t bb = i0; bb < c1; bb += DS__SIMD_DEC) {
        const size_t cnt = c1 - bb < DS__SIMD_DEC ? c1 - bb : DS__SIMD_DEC;
        simd_decode(sj, bb, cnt, lm2, w0, w1, w2, o2);
        simd_decode(sk, bb, cnt, lm2, v0, v1, v2, p2);
        const double *hi = hh + bb * stride;
        double *ai = acc + BW * bb;
        for (size_t q = 0; q < cnt; q++, hi += stride, ai += BW) {
            const ds__vec W0 = DS__SET1(w0[q]), W1 = DS__SET1(w1[q]), W2 = DS__SET1(w2[q]);
            const ds__vec V0 = DS__SET1(v0[q]), V1 = DS__SET1(v1[q]), V2 = DS__SET1(v2[q]);
            if (prefetch && q + 4 < cnt) {
                /* Both rows' windows of the receiver 4 ahead, as in simd_row. */
                for (int r = 0; r < 2; r++) {
                    const double *pf = hi + 4 * stride + (r ? p2[q + 4] : o2[q + 4]);
                    for (int l = 0; l < BW + 4; l += 8)
                        _mm_prefetch((const char *)(pf + l), _MM_HINT_T0);
                    _mm_prefetch((const char *)(pf + BW + 3), _MM_HINT_T0);
                }
            }
            ds__vec blk[DS__NV];
            for (int v = 0; v < DS__NV; v++)
                blk[v] = DS__LD(ai + DS__VW * v);
            simd_window(hj + o2[q], W0, W1, W2, blk);
            simd_window(hk + p2[q], V0, V1, V2, blk);
            for (int v = 0; v < DS__NV; v++)
                DS__ST(ai + DS__VW * v, blk[v]);
            simd_window(hi + o2[q], W0, W1, W2, rj);
            simd_window(hi + p2[q], V0, V1, V2, rk);
        }
    }
}

DS__T void DS__SIMD_NAME(const ds__pairs *pp, const double *hist, size_t head0, size_t row0,
                         size_t row1, double *acc) {
    enum { BW = 2 * DS__BLOCK };
    const size_t n = pp->n, stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    if (!pp->keep_acc)
        memset(acc, 0, pp->npad * BW * sizeof *acc);
    const double *hh = hist + 2 * head0;
    double *lanes = pp->lanes + BW * row0;
    memset(lanes, 0, (row1 - row0) * BW * sizeof *lanes);
    /* Below about 128 agents all receivers' windows sit in L2 and prefetching only costs
     * (measured in docs/benchmarks.md); it never changes the bits. */
    const int prefetch = n >= 128;
    for (size_t c0 = row0 + 1; c0 < n; c0 += DS__SIMD_TILE) {
        const size_t c1 = c0 + DS__SIMD_TILE < n ? c0 + DS__SIMD_TILE : n;
        for (size_t j = row0; j < row1 && j + 1 < c1; j++) {
            const double *hj = hh + j * stride;
            /* s[i] is the stencil of pair (j, i), i > j. */
            const double *s = pp->s + pp->row_start[j] - j - 1;
            const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : NULL;
            const size_t i0 = j + 1 > c0 ? j + 1 : c0;
            double *rowp = lanes + BW * (j - row0);
            ds__vec rs[DS__NV];
            for (int v = 0; v < DS__NV; v++)
                rs[v] = DS__LD(rowp + DS__VW * v);
            if (DS__SIMD_ROW2 && !st && j + 1 < row1 && j + 2 < c1) {
                /* Rows j and j + 1 together (symmetric delays): pair (j, j + 1) first, row j's
                 * alone, then simd_row2 from receiver j + 2 (or the tile's first) on. */
                const size_t k = j + 1, ik = k + 1 > c0 ? k + 1 : c0;
                if (i0 < ik)
                    simd_row(hj, hh, stride, s, NULL, i0, ik, lm2, acc, rs, 0, 0);
                const double *sk = pp->s + pp->row_start[k] - k - 1;
                double *rowk = lanes + BW * (k - row0);
                ds__vec rk[DS__NV];
                for (int v = 0; v < DS__NV; v++)
                    rk[v] = DS__LD(rowk + DS__VW * v);
                if (prefetch)
                    simd_row2(hj, hj + stride, hh, stride, s, sk, ik, c1, lm2, acc, rs, rk, 1);
                else
                    simd_row2(hj, hj + stride, hh, stride, s, sk, ik, c1, lm2, acc, rs, rk, 0);
                for (int v = 0; v < DS__NV; v++) {
                    DS__ST(rowp + DS__VW * v, rs[v]);
                    DS__ST(rowk + DS__VW * v, rk[v]);
                }
                j++;
                continue;
            }
            /* Four specialisations; asymmetric delays decode a second stencil per pair (the
             * direction i -> j from s_t), which the symmetric loop does not pay for. */
            if (st && prefetch)
                simd_row(hj, hh, stride, s, st, i0, c1, lm2, acc, rs, 1, 1);
            else if (st)
                simd_row(hj, hh, stride, s, st, i0, c1, lm2, acc, rs, 0, 1);
            else if (prefetch)
                simd_row(hj, hh, stride, s, NULL, i0, c1, lm2, acc, rs, 1, 0);
            else
                simd_row(hj, hh, stride, s, NULL, i0, c1, lm2, acc, rs, 0, 0);
            for (int v = 0; v < DS__NV; v++)
                DS__ST(rowp + DS__VW * v, rs[v]);
        }
    }
    /* Row j's own sum goes in after every row j' < j of the chunk has added to receiver j. */
    for (size_t j = row0; j < row1; j++)
        for (int v = 0; v < DS__NV; v++)
            DS__ST(acc + BW * j + DS__VW * v,
                   DS__ADD(DS__LD(acc + BW * j + DS__VW * v),
                           DS__LD(lanes + BW * (j - row0) + DS__VW * v)));
}

/*
 * The short pairs' tiles (pairs.c, ds__tiles_scalar): one block of 8 receivers at a time, their x
 * and y sums in lanes (one 8-lane vector each, or two of 4), the tile's source slots broadcast and
 * its 8 weights loaded as they are. Each lane computes (w0 h0 + w1 h1) + w2 h2 with separate
 * multiplies and adds (no fusion: the list path's operations) and adds it to its sum only where
 * the tile's mask is set, so every lane gets the portable path's bits, -0.0 included.
 */
DS__T void DS__TILES_NAME(const ds__pairs *pp, const double *hh, size_t q0, size_t q1,
                          double *out) {
    const size_t n = pp->n, stride = 4 * pp->L;
    for (size_t q = q0; q < q1; q++) {
        size_t g = pp->tile_start[q];
        const size_t g1 = pp->tile_start[q + 1];
        if (g == g1)
            continue;
        double bx[8] = {0}, by[8] = {0};
        const size_t r0 = 8 * q, nl = n - r0 < 8 ? n - r0 : 8;
        for (size_t l = 0; l < nl; l++) {
            bx[l] = out[2 * (r0 + l)];
            by[l] = out[2 * (r0 + l) + 1];
        }
#if DS__SIMD_W512
        __m512d ax = _mm512_loadu_pd(bx), ay = _mm512_loadu_pd(by);
        for (; g < g1; g++) {
            const double *h = hh + pp->tile_src[g] * stride + pp->tile_off[g];
            const double *w = pp->tile_w + 24 * g;
            const __mmask8 k = (__mmask8)pp->tile_mask[g];
            const __m512d w0 = _mm512_loadu_pd(w), w1 = _mm512_loadu_pd(w + 8);
            const __m512d w2 = _mm512_loadu_pd(w + 16);
            __m512d tx = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(w0, _mm512_set1_pd(h[0])),
                                                     _mm512_mul_pd(w1, _mm512_set1_pd(h[2]))),
                                       _mm512_mul_pd(w2, _mm512_set1_pd(h[4])));
            __m512d ty = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(w0, _mm512_set1_pd(h[1])),
                                                     _mm512_mul_pd(w1, _mm512_set1_pd(h[3]))),
                                       _mm512_mul_pd(w2, _mm512_set1_pd(h[5])));
            ax = _mm512_mask_add_pd(ax, k, ax, tx);
            ay = _mm512_mask_add_pd(ay, k, ay, ty);
        }
        _mm512_storeu_pd(bx, ax);
        _mm512_storeu_pd(by, ay);
#else
        /* Lane l's mask bit, as all ones, for the blends. */
        const __m256i bits = _mm256_setr_epi64x(1, 2, 4, 8);
        __m256d ax0 = _mm256_loadu_pd(bx), ax1 = _mm256_loadu_pd(bx + 4);
        __m256d ay0 = _mm256_loadu_pd(by), ay1 = _mm256_loadu_pd(by + 4);
        for (; g < g1; g++) {
            const double *h = hh + pp->tile_src[g] * stride + pp->tile_off[g];
            const double *w = pp->tile_w + 24 * g;
            const long long mk = pp->tile_mask[g];
            const __m256d k0 = _mm256_castsi256_pd(
                _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(mk), bits), bits));
            const __m256d k1 = _mm256_castsi256_pd(
                _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(mk >> 4), bits), bits));
            const __m256d h0 = _mm256_set1_pd(h[0]), h1 = _mm256_set1_pd(h[2]);
            const __m256d h2 = _mm256_set1_pd(h[4]), g0 = _mm256_set1_pd(h[1]);
            const __m256d g1v = _mm256_set1_pd(h[3]), g2 = _mm256_set1_pd(h[5]);
            for (int half = 0; half < 2; half++) {
                const __m256d w0 = _mm256_loadu_pd(w + 4 * half);
                const __m256d w1 = _mm256_loadu_pd(w + 8 + 4 * half);
                const __m256d w2 = _mm256_loadu_pd(w + 16 + 4 * half);
                __m256d tx =
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(w0, h0), _mm256_mul_pd(w1, h1)),
                                  _mm256_mul_pd(w2, h2));
                __m256d ty =
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(w0, g0), _mm256_mul_pd(w1, g1v)),
                                  _mm256_mul_pd(w2, g2));
                if (half == 0) {
                    ax0 = _mm256_blendv_pd(ax0, _mm256_add_pd(ax0, tx), k0);
                    ay0 = _mm256_blendv_pd(ay0, _mm256_add_pd(ay0, ty), k0);
                } else {
                    ax1 = _mm256_blendv_pd(ax1, _mm256_add_pd(ax1, tx), k1);
                    ay1 = _mm256_blendv_pd(ay1, _mm256_add_pd(ay1, ty), k1);
                }
            }
        }
        _mm256_storeu_pd(bx, ax0);
        _mm256_storeu_pd(bx + 4, ax1);
        _mm256_storeu_pd(by, ay0);
        _mm256_storeu_pd(by + 4, ay1);
#endif
        for (size_t l = 0; l < nl; l++) {
            out[2 * (r0 + l)] = bx[l];
            out[2 * (r0 + l) + 1] = by[l];
        }
    }
}

#undef DS__ACC3
#undef DS__FMA
#undef DS__SHIFT
#undef DS__NV
#undef DS__VW
#undef DS__LD
#undef DS__ST
#undef DS__ADD
#undef DS__SET1
#undef DS__T
