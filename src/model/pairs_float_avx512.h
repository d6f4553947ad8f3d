/*
 * pairs_float_avx512.h - pairs_float.c's AVX-512F path: the primitives of pairs_float_body.h on
 * zmm registers (a block's 32 float sums in two), then the body. Included once, by pairs_float.c,
 * after <immintrin.h>.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define T_512 __attribute__((target("avx512f,fma")))
#define AI_512 T_512 static inline __attribute__((always_inline))

/* pf_decode_c's floats and offsets, 8 pairs at a time (the tail's loads masked). */
AI_512 void pf_decode_512(const double *s, size_t ib, size_t cnt, int32_t lm2s, float *w0,
                          float *w1, float *w2, int64_t *o2) {
    const __m256i lm2 = _mm256_set1_epi32(lm2s), bm1 = _mm256_set1_epi32(DS__BLOCK - 1);
    for (size_t q = 0; q < cnt; q += 8) {
        const __mmask8 ld = (__mmask8)(cnt - q >= 8 ? 0xFFu : (1u << (cnt - q)) - 1u);
        const __m512d sv = _mm512_maskz_loadu_pd(ld, s + ib + q);
        const __m256i m = _mm512_cvttpd_epi32(sv); /* s >= 0: truncation is floor */
        const __mmask8 k =
            (__mmask8)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(m, bm1)));
        const __m512d f = _mm512_sub_pd(sv, _mm512_cvtepi32_pd(m));
        const __m512d a = _mm512_sub_pd(_mm512_set1_pd(1.0), f);
        const __m512d b = _mm512_sub_pd(_mm512_set1_pd(2.0), f);
        const __m512d v0 = _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(-0.5), f), a);
        const __m512d v1 = _mm512_maskz_mul_pd(k, f, b);
        const __m512d v2 = _mm512_maskz_mul_pd(k, _mm512_mul_pd(_mm512_set1_pd(0.5), a), b);
        _mm256_storeu_ps(w0 + q, _mm512_cvtpd_ps(v0));
        _mm256_storeu_ps(w1 + q, _mm512_cvtpd_ps(v1));
        _mm256_storeu_ps(w2 + q, _mm512_cvtpd_ps(v2));
        const __m512i o = _mm512_slli_epi64(_mm512_cvtepi32_epi64(_mm256_sub_epi32(lm2, m)), 1);
        _mm512_storeu_si512((void *)(o2 + q), _mm512_maskz_mov_epi64(k, o));
    }
}

/* hi:lo shifted down by k floats. */
#define PF_SHIFT(hi, lo, k)                                                                        \
    _mm512_castsi512_ps(_mm512_alignr_epi32(_mm512_castps_si512(hi), _mm512_castps_si512(lo), k))

/* The window of 36 floats at p: node 0 from three unaligned loads (the last masked to the 4
 * floats needed), nodes 1 and 2 shifted from them. */
AI_512 void pf_win_512(const float *p, float w0, float w1, float w2, __m512 *s) {
    const __m512 W0 = _mm512_set1_ps(w0), W1 = _mm512_set1_ps(w1), W2 = _mm512_set1_ps(w2);
    const __m512 a0 = _mm512_loadu_ps(p), a1 = _mm512_loadu_ps(p + 16);
    const __m512 a2 = _mm512_maskz_loadu_ps(0x000F, p + 32);
    s[0] = _mm512_fmadd_ps(W2, PF_SHIFT(a1, a0, 4),
                           _mm512_fmadd_ps(W1, PF_SHIFT(a1, a0, 2), _mm512_fmadd_ps(W0, a0, s[0])));
    s[1] = _mm512_fmadd_ps(W2, PF_SHIFT(a2, a1, 4),
                           _mm512_fmadd_ps(W1, PF_SHIFT(a2, a1, 2), _mm512_fmadd_ps(W0, a1, s[1])));
}

/* d[0 .. 32) += the 32 floats of f (exact conversions, double additions); f zeroed. */
AI_512 void pf_flush_512(__m512 *f, double *d) {
    for (int v = 0; v < 2; v++) {
        const __m256 lo = _mm512_castps512_ps256(f[v]);
        const __m256 hi = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(f[v]), 1));
        double *dv = d + 16 * v;
        _mm512_storeu_pd(dv, _mm512_add_pd(_mm512_loadu_pd(dv), _mm512_cvtps_pd(lo)));
        _mm512_storeu_pd(dv + 8, _mm512_add_pd(_mm512_loadu_pd(dv + 8), _mm512_cvtps_pd(hi)));
        f[v] = _mm512_setzero_ps();
    }
}

/* The window's three or four lines, asked for early (prefetches never fault). */
AI_512 void pf_prefetch_512(const float *p) {
    _mm_prefetch((const char *)p, _MM_HINT_T0);
    _mm_prefetch((const char *)(p + 16), _MM_HINT_T0);
    _mm_prefetch((const char *)(p + 35), _MM_HINT_T0);
}

#define PF_FN(name) pf_##name##_512
#define PF_T T_512
#define PF_TI AI_512
#define PF_DECL(a) __m512 a[2]
#define PF_P __m512 *
#define PF_ZERO(a) (a[0] = a[1] = _mm512_setzero_ps())
#define PF_LD(a, fp) (a[0] = _mm512_load_ps(fp), a[1] = _mm512_load_ps((fp) + 16))
#define PF_ST(fp, a) (_mm512_store_ps(fp, a[0]), _mm512_store_ps((fp) + 16, a[1]))
#define PF_WIN(p, w0, w1, w2, a) pf_win_512(p, w0, w1, w2, a)
#define PF_FLUSH(a, d) pf_flush_512(a, d)
#define PF_DECODE(s, ib, cnt, lm2, w0, w1, w2, o2) pf_decode_512(s, ib, cnt, lm2, w0, w1, w2, o2)
#define PF_PREFETCH(p) pf_prefetch_512(p)
#include "pairs_float_body.h"
