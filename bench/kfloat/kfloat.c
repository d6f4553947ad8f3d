/*
 * kfloat.c - the float long-pair kernel of kfloat.h and the float ring's writes, for
 * bench_kfloat. AVX-512F and FMA through target attributes (the build's baseline stays generic
 * x86-64); the caller checks the CPU. The loops follow pairs_simd.h (production): the same tiles,
 * decode batches, two-row passes and prefetch rule, on floats, with the flushes of kfloat.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "kfloat.h"

#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#define KF_T __attribute__((target("avx512f,fma")))
#define KF_AI __attribute__((always_inline))

enum { BW = 2 * DS__BLOCK, DEC = 64, TILE = 128, FLUSH = 16 };

int kfloat_buf_init(kfloat_buf *b, const ds__pairs *pp) {
    memset(b, 0, sizeof *b);
    const size_t np = pp->npairs + 8; /* a decode batch's tail reads past the last pair */
    b->facc = aligned_alloc(64, pp->npad * BW * sizeof *b->facc); /* npad * 128 bytes */
    b->rows = aligned_alloc(64, pp->n * BW * sizeof *b->rows);    /* n * 256 bytes */
    b->pw0 = calloc(np, sizeof *b->pw0);
    b->pw1 = calloc(np, sizeof *b->pw1);
    b->pw2 = calloc(np, sizeof *b->pw2);
    b->po2 = calloc(np, sizeof *b->po2);
    if (!b->facc || !b->rows || !b->pw0 || !b->pw1 || !b->pw2 || !b->po2) {
        kfloat_buf_release(b);
        return -1;
    }
    memset(b->facc, 0, pp->npad * BW * sizeof *b->facc);
    /* every pair's float weights and offset, as kf_decode gives them */
    const int32_t lm2 = (int32_t)pp->L - 2;
    for (size_t q = 0; q < pp->npairs; q++) {
        const int32_t m = (int32_t)pp->s[q];
        if (m < DS__BLOCK)
            continue; /* a short pair: zero weights at offset 0 */
        double w[3];
        ds__lagrange3(pp->s[q] - (double)m, w);
        b->pw0[q] = (float)w[0];
        b->pw1[q] = (float)w[1];
        b->pw2[q] = (float)w[2];
        b->po2[q] = 2 * (int64_t)(lm2 - m);
    }
    return 0;
}

void kfloat_buf_release(kfloat_buf *b) {
    free(b->facc);
    free(b->rows);
    free(b->pw0);
    free(b->pw1);
    free(b->pw2);
    free(b->po2);
    memset(b, 0, sizeof *b);
}

double kfloat_bound(size_t n, int group) {
    const double u = 0x1p-24, g = group ? (double)FLUSH : (double)n - 1.0;
    const double k = 3.0 * g + 2.0;
    return k / (1.0 - k * u) + 1.0;
}

/* Float weights and doubled ring offsets of receivers [ib, ib + cnt), cnt <= 64: the weights in
 * double as production's simd_decode (zero for a short stencil, m < B), then rounded to float. */
KF_T static inline void kf_decode(const double *s, size_t ib, size_t cnt, int32_t lm2s, float *w0,
                                  float *w1, float *w2, int64_t *o2) {
    const __m256i lm2 = _mm256_set1_epi32(lm2s), bm1 = _mm256_set1_epi32(DS__BLOCK - 1);
    for (size_t q = 0; q < cnt; q += 8) {
        __m512d sv = _mm512_loadu_pd(s + ib + q);
        __m256i m = _mm512_cvttpd_epi32(sv); /* s >= 0: truncation is floor */
        __mmask8 k = (__mmask8)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(m, bm1)));
        __m512d f = _mm512_sub_pd(sv, _mm512_cvtepi32_pd(m));
        __m512d a = _mm512_sub_pd(_mm512_set1_pd(1.0), f);
        __m512d b = _mm512_sub_pd(_mm512_set1_pd(2.0), f);
        __m512d v0 = _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(-0.5), f), a);
        __m512d v1 = _mm512_maskz_mul_pd(k, f, b);
        __m512d v2 = _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(0.5), a), b);
        _mm256_storeu_ps(w0 + q, _mm512_cvtpd_ps(v0));
        _mm256_storeu_ps(w1 + q, _mm512_cvtpd_ps(v1));
        _mm256_storeu_ps(w2 + q, _mm512_cvtpd_ps(v2));
        __m512i o = _mm512_slli_epi64(_mm512_cvtepi32_epi64(_mm256_sub_epi32(lm2, m)), 1);
        _mm512_storeu_si512((void *)(o2 + q), _mm512_maskz_mov_epi64(k, o));
    }
}

/* hi:lo shifted down by k floats. */
#define KF_SHIFT(hi, lo, k)                                                                        \
    _mm512_castsi512_ps(_mm512_alignr_epi32(_mm512_castps_si512(hi), _mm512_castps_si512(lo), k))

/* One direction of one pair: s[0..1] += the block's 16 steps of the window at p (36 floats),
 * 6 float FMAs in the portable path's order (w0 x, then w1 y, then w2 z), nodes 1 and 2 shifted
 * (valignd) from node 0's vectors. al = 0: node 0 from 3 unaligned loads (the last masked to the
 * 4 floats needed; most split a cache line); al = 1: from the window's 64-byte aligned lines (3
 * loads and a fourth masked to what the window needs of it) put together by two-source permutes
 * (vpermt2ps) at the window's misalignment r: bench_kvariants' "nodes 4" in float. */
KF_T static inline KF_AI void kf_window(const float *p, const __m512 W0, const __m512 W1,
                                        const __m512 W2, __m512 *s, const int al) {
    __m512 a0, a1, a2;
    if (al) {
        const unsigned r = (unsigned)((uintptr_t)p >> 2) & 15u; /* even: windows start at (x, y) */
        const float *pa = p - r;
        const __m512i idx = _mm512_add_epi32(
            _mm512_set1_epi32((int)r),
            _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
        const __m512 A0 = _mm512_load_ps(pa), A1 = _mm512_load_ps(pa + 16);
        const __m512 A2 = _mm512_load_ps(pa + 32);
        /* the window's floats past pa + 47: r - 12 of them when r > 12 */
        const __mmask16 k3 = (__mmask16)(r > 12 ? (1u << (r - 12)) - 1u : 0u);
        const __m512 A3 = _mm512_maskz_load_ps(k3, pa + 48);
        a0 = _mm512_permutex2var_ps(A0, idx, A1);
        a1 = _mm512_permutex2var_ps(A1, idx, A2);
        a2 = _mm512_permutex2var_ps(A2, idx, A3); /* lanes 0 - 3 used */
    } else {
        a0 = _mm512_loadu_ps(p);
        a1 = _mm512_loadu_ps(p + 16);
        a2 = _mm512_maskz_loadu_ps(0x000F, p + 32);
    }
    s[0] = _mm512_fmadd_ps(W2, KF_SHIFT(a1, a0, 4),
                           _mm512_fmadd_ps(W1, KF_SHIFT(a1, a0, 2), _mm512_fmadd_ps(W0, a0, s[0])));
    s[1] = _mm512_fmadd_ps(W2, KF_SHIFT(a2, a1, 4),
                           _mm512_fmadd_ps(W1, KF_SHIFT(a2, a1, 2), _mm512_fmadd_ps(W0, a1, s[1])));
}

/* d[0 .. 32) += the 32 floats of f (exact conversion to double, double additions); f = 0. */
KF_T static inline KF_AI void kf_flush(__m512 *f, double *d) {
    for (int v = 0; v < 2; v++) {
        const __m256 lo = _mm512_castps512_ps256(f[v]);
        const __m256 hi = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(f[v]), 1));
        double *dv = d + 16 * v;
        _mm512_storeu_pd(dv, _mm512_add_pd(_mm512_loadu_pd(dv), _mm512_cvtps_pd(lo)));
        _mm512_storeu_pd(dv + 8, _mm512_add_pd(_mm512_loadu_pd(dv + 8), _mm512_cvtps_pd(hi)));
        f[v] = _mm512_setzero_ps();
    }
}

/* Receivers [i0, i1): their float block sums flushed into acc and zeroed. */
KF_T static void kf_flush_recv(float *facc, double *acc, size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; i++) {
        __m512 f[2] = {_mm512_load_ps(facc + BW * i), _mm512_load_ps(facc + BW * i + 16)};
        kf_flush(f, acc + BW * i);
        _mm512_store_ps(facc + BW * i, f[0]);
        _mm512_store_ps(facc + BW * i + 16, f[1]);
    }
}

/* The windows of the receiver 4 ahead (36 floats, 3 or 4 lines), as production's prefetch. */
KF_T static inline KF_AI void kf_prefetch(const float *pf) {
    _mm_prefetch((const char *)pf, _MM_HINT_T0);
    _mm_prefetch((const char *)(pf + 16), _MM_HINT_T0);
    _mm_prefetch((const char *)(pf + 35), _MM_HINT_T0);
}

/* Row j's pairs with receivers [i0, c1): the receivers' float sums in facc, row j's in rs
 * (flushed into rowd after every `group` receivers when group > 0). */
KF_T static inline KF_AI void kf_row(const float *hj, const float *hh, size_t stride,
                                     const double *s, size_t i0, size_t c1, int32_t lm2,
                                     float *facc, __m512 *rs, double *rowd, const int prefetch,
                                     const int group, const int al) {
    float w0[DEC], w1[DEC], w2[DEC];
    int64_t o2[DEC];
    for (size_t bb = i0; bb < c1; bb += DEC) {
        const size_t cnt = c1 - bb < DEC ? c1 - bb : DEC;
        kf_decode(s, bb, cnt, lm2, w0, w1, w2, o2);
        const size_t step = group ? (size_t)group : cnt;
        for (size_t g0 = 0; g0 < cnt; g0 += step) {
            const size_t g1 = g0 + step < cnt ? g0 + step : cnt;
            for (size_t q = g0; q < g1; q++) {
                const float *hi = hh + (bb + q) * stride;
                float *ai = facc + BW * (bb + q);
                const __m512 W0 = _mm512_set1_ps(w0[q]), W1 = _mm512_set1_ps(w1[q]);
                const __m512 W2 = _mm512_set1_ps(w2[q]);
                if (prefetch && q + 4 < cnt)
                    kf_prefetch(hi + 4 * stride + o2[q + 4]);
                __m512 blk[2] = {_mm512_load_ps(ai), _mm512_load_ps(ai + 16)};
                kf_window(hj + o2[q], W0, W1, W2, blk, al);
                _mm512_store_ps(ai, blk[0]);
                _mm512_store_ps(ai + 16, blk[1]);
                kf_window(hi + o2[q], W0, W1, W2, rs, al);
            }
            if (group)
                kf_flush(rs, rowd);
        }
    }
}

/* Rows j and k = j + 1 with receivers [i0, c1), i0 > k: each receiver's float block sum loaded
 * and stored once for both pairs; the rows' float sums rj, rk flushed into rowj, rowk after
 * every `group` receivers when group > 0. */
/* Receiver i = bb + q of rows j and k: its float block sum gets row j's term, then row k's; the
 * rows' float sums rj, rk the terms of the other direction. */
KF_T static inline KF_AI void kf_recv2(const float *hj, const float *hk, const float *hi, float *ai,
                                       size_t q, const float *w0, const float *w1, const float *w2,
                                       const float *v0, const float *v1, const float *v2,
                                       const int64_t *o2, const int64_t *p2, __m512 *rj, __m512 *rk,
                                       const int al) {
    const __m512 W0 = _mm512_set1_ps(w0[q]), W1 = _mm512_set1_ps(w1[q]);
    const __m512 W2 = _mm512_set1_ps(w2[q]), V0 = _mm512_set1_ps(v0[q]);
    const __m512 V1 = _mm512_set1_ps(v1[q]), V2 = _mm512_set1_ps(v2[q]);
    __m512 blk[2] = {_mm512_load_ps(ai), _mm512_load_ps(ai + 16)};
    kf_window(hj + o2[q], W0, W1, W2, blk, al);
    kf_window(hk + p2[q], V0, V1, V2, blk, al);
    _mm512_store_ps(ai, blk[0]);
    _mm512_store_ps(ai + 16, blk[1]);
    kf_window(hi + o2[q], W0, W1, W2, rj, al);
    kf_window(hi + p2[q], V0, V1, V2, rk, al);
}

/* Rows j and k = j + 1 with receivers [i0, c1), i0 > k: each receiver's float block sum loaded
 * and stored once for both pairs; the rows' float sums rj, rk flushed into rowj, rowk after
 * every `group` receivers when group > 0. mode 1 (split): the rows' sums in two chains each
 * (even and odd receivers, added together before a flush or the end), so that the 3 dependent
 * FMAs a receiver adds to a row's chain overlap with the next receiver's; mode 2: the weights and
 * offsets read from pb's stored ones (rows j and k start at bj and bk, indexed by receiver), not
 * decoded; mode 0: neither. */
KF_T static inline KF_AI void kf_row2(const float *hj, const float *hk, const float *hh,
                                      size_t stride, const double *sj, const double *sk, size_t i0,
                                      size_t c1, int32_t lm2, float *facc, __m512 *rj, __m512 *rk,
                                      double *rowj, double *rowk, const int prefetch,
                                      const int group, const int al, const int mode,
                                      const kfloat_buf *pb, size_t bj, size_t bk) {
    const int split = mode == 1, pre = mode == 2;
    float w0s[DEC], w1s[DEC], w2s[DEC], v0s[DEC], v1s[DEC], v2s[DEC];
    int64_t o2s[DEC], p2s[DEC];
    __m512 rj2[2] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
    __m512 rk2[2] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
    for (size_t bb = i0; bb < c1; bb += DEC) {
        const size_t cnt = c1 - bb < DEC ? c1 - bb : DEC;
        const float *w0 = w0s, *w1 = w1s, *w2 = w2s, *v0 = v0s, *v1 = v1s, *v2 = v2s;
        const int64_t *o2 = o2s, *p2 = p2s;
        if (pre) { /* the stored weights and offsets of pairs (j, bb ..) and (k, bb ..) */
            w0 = pb->pw0 + (bj + bb);
            w1 = pb->pw1 + (bj + bb);
            w2 = pb->pw2 + (bj + bb);
            v0 = pb->pw0 + (bk + bb);
            v1 = pb->pw1 + (bk + bb);
            v2 = pb->pw2 + (bk + bb);
            o2 = pb->po2 + (bj + bb);
            p2 = pb->po2 + (bk + bb);
        } else {
            kf_decode(sj, bb, cnt, lm2, w0s, w1s, w2s, o2s);
            kf_decode(sk, bb, cnt, lm2, v0s, v1s, v2s, p2s);
        }
        const size_t step = group ? (size_t)group : cnt;
        for (size_t g0 = 0; g0 < cnt; g0 += step) {
            const size_t g1 = g0 + step < cnt ? g0 + step : cnt;
            for (size_t q = g0; q < g1; q += 1 + (size_t)split) {
                const float *hi = hh + (bb + q) * stride;
                float *ai = facc + BW * (bb + q);
                if (prefetch && q + 4 < cnt) {
                    kf_prefetch(hi + 4 * stride + o2[q + 4]);
                    kf_prefetch(hi + 4 * stride + p2[q + 4]);
                }
                kf_recv2(hj, hk, hi, ai, q, w0, w1, w2, v0, v1, v2, o2, p2, rj, rk, al);
                if (split && q + 1 < g1) {
                    if (prefetch && q + 5 < cnt) {
                        kf_prefetch(hi + 5 * stride + o2[q + 5]);
                        kf_prefetch(hi + 5 * stride + p2[q + 5]);
                    }
                    kf_recv2(hj, hk, hi + stride, ai + BW, q + 1, w0, w1, w2, v0, v1, v2, o2, p2,
                             rj2, rk2, al);
                }
            }
            if (group) {
                for (int v = 0; split && v < 2; v++) {
                    rj[v] = _mm512_add_ps(rj[v], rj2[v]);
                    rk[v] = _mm512_add_ps(rk[v], rk2[v]);
                    rj2[v] = rk2[v] = _mm512_setzero_ps();
                }
                kf_flush(rj, rowj);
                kf_flush(rk, rowk);
            }
        }
    }
    for (int v = 0; split && v < 2; v++) {
        rj[v] = _mm512_add_ps(rj[v], rj2[v]);
        rk[v] = _mm512_add_ps(rk[v], rk2[v]);
    }
}

/* One column tile [c0, c1) of rows [row0, row1): rows two at a time where two remain, as
 * production; the receivers' float sums flushed after every `group` rows (group > 0) and at the
 * tile's end. */
KF_T static inline KF_AI void kf_tile(const ds__pairs *pp, const float *hh, size_t row0,
                                      size_t row1, size_t c0, size_t c1, double *acc, kfloat_buf *b,
                                      const int prefetch, const int group, const int al,
                                      const int mode) {
    const size_t stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    size_t nrows = 0, jg = row0; /* rows since the last flush, the first of them */
    for (size_t j = row0; j < row1 && j + 1 < c1;) {
        const float *hj = hh + j * stride;
        const double *s = pp->s + pp->row_start[j] - j - 1; /* s[i]: pair (j, i), i > j */
        const size_t i0 = j + 1 > c0 ? j + 1 : c0;
        double *rowj = b->rows + BW * j;
        __m512 rs[2] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
        if (j + 1 < row1 && j + 2 < c1) {
            const size_t k = j + 1, ik = k + 1 > c0 ? k + 1 : c0;
            if (i0 < ik)
                kf_row(hj, hh, stride, s, i0, ik, lm2, b->facc, rs, rowj, 0, group, al);
            const double *sk = pp->s + pp->row_start[k] - k - 1;
            __m512 rk[2] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
            double *rowk = b->rows + BW * k;
            kf_row2(hj, hj + stride, hh, stride, s, sk, ik, c1, lm2, b->facc, rs, rk, rowj, rowk,
                    prefetch, group, al, mode, b, pp->row_start[j] - j - 1,
                    pp->row_start[k] - k - 1);
            kf_flush(rk, rowk);
            nrows += 2;
            j += 2;
        } else {
            kf_row(hj, hh, stride, s, i0, c1, lm2, b->facc, rs, rowj, prefetch, group, al);
            nrows++;
            j++;
        }
        kf_flush(rs, rowj);
        if (group && nrows + 1 >= (size_t)group) {
            kf_flush_recv(b->facc, acc, jg + 1 > c0 ? jg + 1 : c0, c1);
            nrows = 0;
            jg = j;
        }
    }
    kf_flush_recv(b->facc, acc, jg + 1 > c0 ? jg + 1 : c0, c1);
}

KF_T static inline KF_AI void kf_rows(const ds__pairs *pp, const float *histf, size_t head0,
                                      size_t row0, size_t row1, double *acc, kfloat_buf *b,
                                      const int group, const int al, const int mode) {
    const size_t n = pp->n;
    memset(acc, 0, pp->npad * BW * sizeof *acc);
    memset(b->rows + BW * row0, 0, (row1 - row0) * BW * sizeof *b->rows);
    const float *hh = histf + 2 * head0;
    /* production's rule: prefetch the receivers' windows from 128 agents on */
    const int prefetch = n >= 128;
    for (size_t c0 = row0 + 1; c0 < n; c0 += TILE) {
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;
        if (prefetch)
            kf_tile(pp, hh, row0, row1, c0, c1, acc, b, 1, group, al, mode);
        else
            kf_tile(pp, hh, row0, row1, c0, c1, acc, b, 0, group, al, mode);
    }
    /* Row j's own double sum goes in after the receivers' part, as production. */
    for (size_t j = row0; j < row1; j++)
        for (int v = 0; v < BW; v += 8)
            _mm512_storeu_pd(acc + BW * j + v,
                             _mm512_add_pd(_mm512_loadu_pd(acc + BW * j + v),
                                           _mm512_loadu_pd(b->rows + BW * j + v)));
}

KF_T void kfloat_rows(const ds__pairs *pp, const float *histf, size_t head0, size_t row0,
                      size_t row1, double *acc, kfloat_buf *b, int group, int variant) {
    const int g = group ? FLUSH : 0;
    if (variant == 1 && g)
        kf_rows(pp, histf, head0, row0, row1, acc, b, FLUSH, 1, 0);
    else if (variant == 1)
        kf_rows(pp, histf, head0, row0, row1, acc, b, 0, 1, 0);
    else if (variant == 2 && g)
        kf_rows(pp, histf, head0, row0, row1, acc, b, FLUSH, 0, 1);
    else if (variant == 2)
        kf_rows(pp, histf, head0, row0, row1, acc, b, 0, 0, 1);
    else if (variant == 3 && g)
        kf_rows(pp, histf, head0, row0, row1, acc, b, FLUSH, 0, 2);
    else if (variant == 3)
        kf_rows(pp, histf, head0, row0, row1, acc, b, 0, 0, 2);
    else if (g)
        kf_rows(pp, histf, head0, row0, row1, acc, b, FLUSH, 0, 0);
    else
        kf_rows(pp, histf, head0, row0, row1, acc, b, 0, 0, 0);
}

KF_T void kfloat_ring_write(const double *r, size_t n, size_t L, size_t head, float *histf) {
    const size_t stride = 4 * L, n4 = n & ~(size_t)3;
    for (size_t q = 0; q < n4; q += 4) {
        const __m256 f = _mm512_cvtpd_ps(_mm512_loadu_pd(r + 2 * q)); /* 4 agents' (x, y) */
        const __m128 lo = _mm256_castps256_ps128(f), hi = _mm256_extractf128_ps(f, 1);
        float *h = histf + q * stride + 2 * head;
        _mm_storel_pi((__m64 *)h, lo);
        _mm_storel_pi((__m64 *)(h + 2 * L), lo);
        _mm_storeh_pi((__m64 *)(h + stride), lo);
        _mm_storeh_pi((__m64 *)(h + stride + 2 * L), lo);
        _mm_storel_pi((__m64 *)(h + 2 * stride), hi);
        _mm_storel_pi((__m64 *)(h + 2 * stride + 2 * L), hi);
        _mm_storeh_pi((__m64 *)(h + 3 * stride), hi);
        _mm_storeh_pi((__m64 *)(h + 3 * stride + 2 * L), hi);
    }
    for (size_t q = n4; q < n; q++)
        for (int c = 0; c < 2; c++) {
            const float x = (float)r[2 * q + c];
            histf[q * stride + 2 * head + (size_t)c] = x;
            histf[q * stride + 2 * (head + L) + (size_t)c] = x;
        }
}

KF_T void kfloat_ring_write_double(const double *r, size_t n, size_t L, size_t head, double *hist) {
    const size_t stride = 4 * L, n4 = n & ~(size_t)3;
    for (size_t q = 0; q < n4; q += 4) {
        const __m512d nr = _mm512_loadu_pd(r + 2 * q);
        const __m256d nlo = _mm512_castpd512_pd256(nr), nhi = _mm512_extractf64x4_pd(nr, 1);
        const __m128d v[4] = {_mm256_castpd256_pd128(nlo), _mm256_extractf128_pd(nlo, 1),
                              _mm256_castpd256_pd128(nhi), _mm256_extractf128_pd(nhi, 1)};
        double *h = hist + q * stride + 2 * head;
        for (int a = 0; a < 4; a++) {
            _mm_storeu_pd(h + (size_t)a * stride, v[a]);
            _mm_storeu_pd(h + (size_t)a * stride + 2 * L, v[a]);
        }
    }
    for (size_t q = n4; q < n; q++)
        for (int c = 0; c < 2; c++) {
            hist[q * stride + 2 * head + (size_t)c] = r[2 * q + c];
            hist[q * stride + 2 * (head + L) + (size_t)c] = r[2 * q + c];
        }
}

#endif
