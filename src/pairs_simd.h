/*
 * pairs_simd.h - the body of the SIMD pair-sum kernels, included by pairs_avx2.c and
 * pairs_avx512.c with DS__SIMD_TARGET (the target attribute's string), DS__SIMD_NAME (the
 * function) and DS__SIMD_W512 (1: decode stencils eight at a time in zmm registers).
 *
 * Gathers are slow on this class of CPU (about 2 cycles per element, measured), so the history
 * is read with plain 16-byte loads: per pair and node, the (x, y) of source j and of receiver i
 * at the same ring offset are loaded into one 256-bit vector [x_j y_j x_i y_i], and one multiply
 * by the broadcast weight serves both directions of the (symmetric) pair. The stencils of a block
 * of receivers are decoded vectorised into small buffers first. Row sums keep eight lanes
 * (receiver i mod 8) reduced by the fixed tree of ds__rows_scalar; every output sees the
 * operations of the portable path in the same order, so the bits are the same.
 */
#include <immintrin.h>
#include <string.h>

/* Receivers decoded at once; receivers per column tile (128 ring windows of ~6 KB: L2). */
enum { DS__SIMD_BLOCK = 64, DS__SIMD_TILE = 128 };

#define DS__T __attribute__((target(DS__SIMD_TARGET)))

/* Weights and doubled ring offsets of the receivers [ib, ib + cnt) of one row, cnt <= 64. */
DS__T static inline void simd_decode(const double *s, size_t ib, size_t cnt, __m128i lm2v,
                                     double *w0, double *w1, double *w2, int64_t *o2) {
#if DS__SIMD_W512
    const __m256i lm2 = _mm256_set_m128i(lm2v, lm2v);
    for (size_t q = 0; q < cnt; q += 8) {
        __m512d sv = _mm512_loadu_pd(s + ib + q);
        __m256i m = _mm512_cvttpd_epi32(sv); /* s >= 0: truncation is floor */
        __m512d f = _mm512_sub_pd(sv, _mm512_cvtepi32_pd(m));
        __m512d a = _mm512_sub_pd(_mm512_set1_pd(1.0), f);
        __m512d b = _mm512_sub_pd(_mm512_set1_pd(2.0), f);
        _mm512_storeu_pd(w0 + q, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(-0.5), f), a));
        _mm512_storeu_pd(w1 + q, _mm512_mul_pd(f, b));
        _mm512_storeu_pd(w2 + q, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), a), b));
        __m512i o = _mm512_slli_epi64(_mm512_cvtepi32_epi64(_mm256_sub_epi32(lm2, m)), 1);
        _mm512_storeu_si512((void *)(o2 + q), o);
    }
#else
    for (size_t q = 0; q < cnt; q += 4) {
        __m256d sv = _mm256_loadu_pd(s + ib + q);
        __m128i m = _mm256_cvttpd_epi32(sv);
        __m256d f = _mm256_sub_pd(sv, _mm256_cvtepi32_pd(m));
        __m256d a = _mm256_sub_pd(_mm256_set1_pd(1.0), f);
        __m256d b = _mm256_sub_pd(_mm256_set1_pd(2.0), f);
        _mm256_storeu_pd(w0 + q, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(-0.5), f), a));
        _mm256_storeu_pd(w1 + q, _mm256_mul_pd(f, b));
        _mm256_storeu_pd(w2 + q, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(0.5), a), b));
        __m256i o = _mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_sub_epi32(lm2v, m)), 1);
        _mm256_storeu_si256((void *)(o2 + q), o);
    }
#endif
}

/* Receiver i = ib + l of row j: both directions in one vector, then the two sums. */
#define DS__PAIR(l)                                                                                \
    do {                                                                                           \
        const size_t q_ = qb + (l);                                                                \
        const double *pj_ = hj + o2[q_], *pi_ = pib + (l)*stride + o2[q_];                         \
        __m256d n0_ =                                                                              \
            _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pj_)), _mm_loadu_pd(pi_), 1); \
        __m256d n1_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pj_ + 2)),          \
                                           _mm_loadu_pd(pi_ + 2), 1);                              \
        __m256d n2_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pj_ + 4)),          \
                                           _mm_loadu_pd(pi_ + 4), 1);                              \
        __m256d t_ =                                                                               \
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_broadcast_sd(w0 + q_), n0_),          \
                                        _mm256_mul_pd(_mm256_broadcast_sd(w1 + q_), n1_)),         \
                          _mm256_mul_pd(_mm256_broadcast_sd(w2 + q_), n2_));                       \
        double *a_ = acc + 2 * (ib + (l));                                                         \
        _mm_storeu_pd(a_, _mm_add_pd(_mm_loadu_pd(a_), _mm256_castpd256_pd128(t_)));               \
        lane##l = _mm256_add_pd(lane##l, t_);                                                      \
    } while (0)

#define DS__PAIR_IF(l)                                                                             \
    do {                                                                                           \
        if (k & (1u << (l)))                                                                       \
            DS__PAIR(l);                                                                           \
    } while (0)

DS__T void DS__SIMD_NAME(const ds__pairs *pp, const double *hist, size_t head, size_t row0,
                         size_t row1, double *acc) {
    if (pp->s_t) {
        /* Asymmetric delays need two weight sets per pair; rare, left to the portable path. */
        ds__rows_scalar(pp, hist, head, row0, row1, acc);
        return;
    }
    const size_t n = pp->n, npad = pp->npad, stride = 4 * pp->L;
    const __m128i lm2 = _mm_set1_epi32((int32_t)pp->L - 2);
    double w0[DS__SIMD_BLOCK], w1[DS__SIMD_BLOCK], w2[DS__SIMD_BLOCK];
    int64_t o2[DS__SIMD_BLOCK];
    memset(acc, 0, 2 * npad * sizeof *acc);
    const double *hh = hist + 2 * head;
    /* Column tiles: the receivers' ring windows of one tile stay in L2 while all rows of the
     * chunk pass over them; each row's eight lane sums wait in pp->lanes between tiles. Tiling
     * changes no output's order of operations. */
    __m256d *lanes = (__m256d *)(void *)(pp->lanes + 32 * row0);
    memset(lanes, 0, (row1 - row0) * 8 * sizeof *lanes);
    for (size_t c0 = (row0 + 1) & ~(size_t)7; c0 < n; c0 += DS__SIMD_TILE) {
        const size_t c1 = c0 + DS__SIMD_TILE < n ? c0 + DS__SIMD_TILE : n;
        for (size_t j = row0; j < row1 && j + 1 < c1; j++) {
            const double *hj = hh + j * stride;
            /* s[i] is the stencil of pair (j, i); zero padding covers i <= j of the first
             * block. */
            const double *s = pp->s + pp->row_start[j] - j - 1;
            __m256d *lj = lanes + 8 * (j - row0);
            __m256d lane0 = lj[0], lane1 = lj[1], lane2 = lj[2], lane3 = lj[3], lane4 = lj[4],
                    lane5 = lj[5], lane6 = lj[6], lane7 = lj[7];
            size_t start = (j + 1) & ~(size_t)7;
            if (start < c0)
                start = c0;
            for (size_t bb = start; bb < c1; bb += DS__SIMD_BLOCK) {
                const size_t be = bb + DS__SIMD_BLOCK < c1 ? bb + DS__SIMD_BLOCK : c1;
                simd_decode(s, bb, be - bb, lm2, w0, w1, w2, o2);
                for (size_t ib = bb; ib < be; ib += 8) {
                    const size_t qb = ib - bb;
                    const double *pib = hh + ib * stride;
                    if (ib > j && ib + 8 <= n) {
                        DS__PAIR(0);
                        DS__PAIR(1);
                        DS__PAIR(2);
                        DS__PAIR(3);
                        DS__PAIR(4);
                        DS__PAIR(5);
                        DS__PAIR(6);
                        DS__PAIR(7);
                    } else {
                        unsigned k = 0xFFu;
                        if (ib <= j)
                            k &= 0xFFu << (j + 1 - ib);
                        if (ib + 8 > n)
                            k &= 0xFFu >> (ib + 8 - n);
                        DS__PAIR_IF(0);
                        DS__PAIR_IF(1);
                        DS__PAIR_IF(2);
                        DS__PAIR_IF(3);
                        DS__PAIR_IF(4);
                        DS__PAIR_IF(5);
                        DS__PAIR_IF(6);
                        DS__PAIR_IF(7);
                    }
                }
            }
            lj[0] = lane0;
            lj[1] = lane1;
            lj[2] = lane2;
            lj[3] = lane3;
            lj[4] = lane4;
            lj[5] = lane5;
            lj[6] = lane6;
            lj[7] = lane7;
        }
    }
    /* The fixed tree on the receiver halves [u_x u_y]: l + (l + 4), then (0 + 2) + (1 + 3). Row
     * j's sum goes in after every row j' < j of the chunk has added to receiver j, as in the
     * portable path. */
    for (size_t j = row0; j < row1; j++) {
        const __m256d *lj = lanes + 8 * (j - row0);
        __m128d h0 = _mm_add_pd(_mm256_extractf128_pd(lj[0], 1), _mm256_extractf128_pd(lj[4], 1));
        __m128d h1 = _mm_add_pd(_mm256_extractf128_pd(lj[1], 1), _mm256_extractf128_pd(lj[5], 1));
        __m128d h2 = _mm_add_pd(_mm256_extractf128_pd(lj[2], 1), _mm256_extractf128_pd(lj[6], 1));
        __m128d h3 = _mm_add_pd(_mm256_extractf128_pd(lj[3], 1), _mm256_extractf128_pd(lj[7], 1));
        __m128d rs = _mm_add_pd(_mm_add_pd(h0, h2), _mm_add_pd(h1, h3));
        _mm_storeu_pd(acc + 2 * j, _mm_add_pd(_mm_loadu_pd(acc + 2 * j), rs));
    }
}

#undef DS__PAIR
#undef DS__PAIR_IF
#undef DS__T
