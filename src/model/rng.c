/*
 * rng.c - the counter-based random numbers behind every seed (Random123's Philox4x32-10).
 *
 * A draw is a pure function of (seed, tag, counter): agent i's start depends on (seed, i) only and
 * pair (i, j)'s delay on (delay seed, i, j) only, so results cannot depend on thread count, order
 * of evaluation or N.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <Random123/philox.h>

void ds__philox(uint64_t seed, uint32_t tag, const uint32_t ctr[4], uint32_t out[4]) {
    philox4x32_key_t key = {{(uint32_t)seed, (uint32_t)(seed >> 32) ^ tag}};
    philox4x32_ctr_t c = {{ctr[0], ctr[1], ctr[2], ctr[3] ^ tag}};
    philox4x32_ctr_t r = philox4x32(c, key);
    for (int q = 0; q < 4; q++)
        out[q] = r.v[q];
}

void ds__uniform2(uint64_t seed, uint32_t tag, const uint32_t ctr[4], double u[2]) {
    uint32_t w[4];
    ds__philox(seed, tag, ctr, w);
    for (int q = 0; q < 2; q++) {
        uint64_t bits = ((uint64_t)w[2 * q] << 32 | w[2 * q + 1]) >> 11;
        /* Midpoint of one of 2^53 equal cells. In the upper half (bits >= 2^52) the midpoint is
         * not a double and rounds to an end of its cell; for the last cell that end is 1, which
         * would make an unbounded law's quantile infinite: it becomes the largest double below
         * 1 (every other draw keeps its bits). So u is never 0 or 1. */
        u[q] = ((double)bits + 0.5) * 0x1p-53;
        if (u[q] >= 1.0)
            u[q] = 0x1.fffffffffffffp-1;
    }
}

/* ---------------------------------------------------------------- runs of counters */

/* ds__uniform2's first uniform for counters base + q step (q < n), in the order of Random123's
 * philox4x32_R(10, ...): round 1 under the key, then the key bumped before each later round.
 * The portable path (and the vector paths' last few counters); integer arithmetic and exact
 * conversions make every path give ds__uniform2's bits. */
static inline __attribute__((always_inline)) void u0_body(uint64_t seed, uint32_t tag,
                                                          const uint32_t base[4],
                                                          const uint32_t step[4], size_t n,
                                                          double *restrict u) {
    const uint32_t k0 = (uint32_t)seed, k1 = (uint32_t)(seed >> 32) ^ tag;
    const uint32_t b0 = base[0], b1 = base[1], b2 = base[2], b3 = base[3];
    const uint32_t s0 = step[0], s1 = step[1], s2 = step[2], s3 = step[3];
    for (size_t q = 0; q < n; q++) {
        const uint32_t qq = (uint32_t)q;
        uint32_t x0 = b0 + s0 * qq, x1 = b1 + s1 * qq, x2 = b2 + s2 * qq, x3 = (b3 + s3 * qq) ^ tag;
        uint32_t key0 = k0, key1 = k1;
        for (int r = 0; r < 10; r++) {
            const uint64_t p0 = (uint64_t)PHILOX_M4x32_0 * x0, p1 = (uint64_t)PHILOX_M4x32_1 * x2;
            const uint32_t y0 = (uint32_t)(p1 >> 32) ^ x1 ^ key0,
                           y2 = (uint32_t)(p0 >> 32) ^ x3 ^ key1;
            x1 = (uint32_t)p1;
            x3 = (uint32_t)p0;
            x0 = y0;
            x2 = y2;
            key0 += PHILOX_W32_0;
            key1 += PHILOX_W32_1;
        }
        /* ds__uniform2's ((double)bits + 0.5) 2^-53 with bits < 2^53 converted exactly in two
         * parts that fit int32 (the conversion every instruction set vectorises). */
        const uint64_t bits = ((uint64_t)x0 << 32 | x1) >> 11;
        const double x =
            (double)(int32_t)(bits >> 26) * 0x1p26 + (double)(int32_t)(bits & 0x3ffffffu);
        const double v = (x + 0.5) * 0x1p-53;
        u[q] = v >= 1.0 ? 0x1.fffffffffffffp-1 : v;
    }
}

typedef void u0_fn(uint64_t, uint32_t, const uint32_t[4], const uint32_t[4], size_t, double *);

static void u0_scalar(uint64_t seed, uint32_t tag, const uint32_t base[4], const uint32_t step[4],
                      size_t n, double *u) {
    u0_body(seed, tag, base, step, n, u);
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

/* The vector paths: rng_simd.h's body at 512 and 256 bits. */
#define DS__R_NAME u0_avx512
#define DS__R_ROUNDS rounds_avx512
#define DS__R_UNIFORM uniform_avx512
#define DS__R_TARGET "avx512f"
#define DS__R_W 8
#define DS__R_VI __m512i
#define DS__R_VD __m512d
#define DS__R_SET1(x) _mm512_set1_epi64((long long)(x))
#define DS__R_SET1PD _mm512_set1_pd
#define DS__R_LANES _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0)
#define DS__R_ADD _mm512_add_epi64
#define DS__R_MULU _mm512_mul_epu32
#define DS__R_XOR _mm512_xor_si512
#define DS__R_OR _mm512_or_si512
#define DS__R_AND _mm512_and_si512
#define DS__R_SRLI _mm512_srli_epi64
#define DS__R_SLLI _mm512_slli_epi64
#define DS__R_CASTPD _mm512_castsi512_pd
#define DS__R_ADDPD _mm512_add_pd
#define DS__R_SUBPD _mm512_sub_pd
#define DS__R_MULPD _mm512_mul_pd
#define DS__R_STOREPD _mm512_storeu_pd
#define DS__R_CLAMP(v, one, top)                                                                   \
    _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, one, _CMP_GE_OQ), v, top)
#include "rng_simd.h"

#define DS__R_NAME u0_avx2
#define DS__R_ROUNDS rounds_avx2
#define DS__R_UNIFORM uniform_avx2
#define DS__R_TARGET "avx2"
#define DS__R_W 4
#define DS__R_VI __m256i
#define DS__R_VD __m256d
#define DS__R_SET1(x) _mm256_set1_epi64x((long long)(x))
#define DS__R_SET1PD _mm256_set1_pd
#define DS__R_LANES _mm256_setr_epi64x(0, 1, 2, 3)
#define DS__R_ADD _mm256_add_epi64
#define DS__R_MULU _mm256_mul_epu32
#define DS__R_XOR _mm256_xor_si256
#define DS__R_OR _mm256_or_si256
#define DS__R_AND _mm256_and_si256
#define DS__R_SRLI _mm256_srli_epi64
#define DS__R_SLLI _mm256_slli_epi64
#define DS__R_CASTPD _mm256_castsi256_pd
#define DS__R_ADDPD _mm256_add_pd
#define DS__R_SUBPD _mm256_sub_pd
#define DS__R_MULPD _mm256_mul_pd
#define DS__R_STOREPD _mm256_storeu_pd
#define DS__R_CLAMP(v, one, top) _mm256_blendv_pd(v, top, _mm256_cmp_pd(v, one, _CMP_GE_OQ))
#include "rng_simd.h"
#endif

void ds__uniform0_run(uint64_t seed, uint32_t tag, const uint32_t base[4], const uint32_t step[4],
                      size_t n, double *u) {
    u0_fn *f = u0_scalar;
#if defined(__x86_64__) && defined(__GNUC__)
    int isa = ds__cpu_isa();
    f = isa == DS__ISA_AVX512 ? u0_avx512 : isa == DS__ISA_AVX2 ? u0_avx2 : u0_scalar;
#endif
    f(seed, tag, base, step, n, u);
}
