/*
 * pairs_float_avx2.h - pairs_float.c's AVX2 + FMA path: the primitives of pairs_float_body.h on
 * ymm registers (a block's 32 float sums in four; the window's nodes 1 and 2 by unaligned loads
 * two and four floats on, as AVX2 has no shift across its 256 bits), the decode of the portable
 * path compiled for AVX2, then the body. Included once, by pairs_float.c, after <immintrin.h>
 * and the AVX2 portable primitives (pf_decode_a2).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define AI_Y2 T_AVX2 static inline __attribute__((always_inline))

/* s[v] lanes l: fma(w2, p[8v + l + 4], fma(w1, p[8v + l + 2], fma(w0, p[8v + l], s))). */
AI_Y2 void pf_win_y2(const float *p, float w0, float w1, float w2, __m256 *s) {
    const __m256 W0 = _mm256_set1_ps(w0), W1 = _mm256_set1_ps(w1), W2 = _mm256_set1_ps(w2);
    for (int v = 0; v < 4; v++)
        s[v] =
            _mm256_fmadd_ps(W2, _mm256_loadu_ps(p + 8 * v + 4),
                            _mm256_fmadd_ps(W1, _mm256_loadu_ps(p + 8 * v + 2),
                                            _mm256_fmadd_ps(W0, _mm256_loadu_ps(p + 8 * v), s[v])));
}

/* d[0 .. 32) += the 32 floats of f (exact conversions, double additions); f zeroed. */
AI_Y2 void pf_flush_y2(__m256 *f, double *d) {
    for (int v = 0; v < 4; v++) {
        double *dv = d + 8 * v;
        const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(f[v]));
        const __m256d hi = _mm256_cvtps_pd(_mm256_extractf128_ps(f[v], 1));
        _mm256_storeu_pd(dv, _mm256_add_pd(_mm256_loadu_pd(dv), lo));
        _mm256_storeu_pd(dv + 4, _mm256_add_pd(_mm256_loadu_pd(dv + 4), hi));
        f[v] = _mm256_setzero_ps();
    }
}

AI_Y2 void pf_prefetch_y2(const float *p) {
    _mm_prefetch((const char *)p, _MM_HINT_T0);
    _mm_prefetch((const char *)(p + 16), _MM_HINT_T0);
    _mm_prefetch((const char *)(p + 35), _MM_HINT_T0);
}

#define PF_FN(name) pf_##name##_y2
#define PF_T T_AVX2
#define PF_TI AI_Y2
#define PF_DECL(a) __m256 a[4]
#define PF_P __m256 *
#define PF_ZERO(a) (a[0] = a[1] = a[2] = a[3] = _mm256_setzero_ps())
#define PF_LD(a, fp)                                                                               \
    (a[0] = _mm256_load_ps(fp), a[1] = _mm256_load_ps((fp) + 8), a[2] = _mm256_load_ps((fp) + 16), \
     a[3] = _mm256_load_ps((fp) + 24))
#define PF_ST(fp, a)                                                                               \
    (_mm256_store_ps(fp, a[0]), _mm256_store_ps((fp) + 8, a[1]), _mm256_store_ps((fp) + 16, a[2]), \
     _mm256_store_ps((fp) + 24, a[3]))
#define PF_WIN(p, w0, w1, w2, a) pf_win_y2(p, w0, w1, w2, a)
#define PF_FLUSH(a, d) pf_flush_y2(a, d)
#define PF_DECODE(s, ib, cnt, lm2, w0, w1, w2, o2) pf_decode_a2(s, ib, cnt, lm2, w0, w1, w2, o2)
#define PF_PREFETCH(p) pf_prefetch_y2(p)
#include "pairs_float_body.h"
#undef PF_FN
#undef PF_T
#undef PF_TI
#undef PF_DECL
#undef PF_P
#undef PF_ZERO
#undef PF_LD
#undef PF_ST
#undef PF_WIN
#undef PF_FLUSH
#undef PF_DECODE
#undef PF_PREFETCH
