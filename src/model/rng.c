/*
 * rng.c - the counter-based random numbers behind every seed (Random123's Philox4x32-10).
 *
 * A draw is a pure function of (seed, tag, counter): agent i's start depends on (seed, i) only and
 * pair (i, j)'s delay on (delay seed, i, j) only, so results cannot depend on thread count, order
 * of evaluation or N.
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

/* The vector paths keep each 32-bit word of a counter in a 64-bit lane: vpmuludq multiplies the
 * lanes' low halves into whole 64-bit products, whose high half (>> 32) and low half are the
 * round's outputs. Only the low 32 bits of a lane matter until the end (the multiplies read only
 * them; add and xor never carry downward), so nothing is masked inside the rounds. The 53 bits
 * become a double exactly by the exponent trick, (v | the bits of 2^52) - 2^52 = v for v <
 * 2^52, in two parts. The rest of a run (n mod the width) goes through u0_body. */
__attribute__((target("avx512f"))) static void u0_avx512(uint64_t seed, uint32_t tag,
                                                         const uint32_t base[4],
                                                         const uint32_t step[4], size_t n,
                                                         double *u) {
    const __m512i m0 = _mm512_set1_epi64(PHILOX_M4x32_0), m1 = _mm512_set1_epi64(PHILOX_M4x32_1);
    const __m512i w0 = _mm512_set1_epi64(PHILOX_W32_0), w1 = _mm512_set1_epi64(PHILOX_W32_1);
    const __m512i k0i = _mm512_set1_epi64((uint32_t)seed);
    const __m512i k1i = _mm512_set1_epi64((uint32_t)(seed >> 32) ^ tag);
    const __m512i tg = _mm512_set1_epi64(tag), low = _mm512_set1_epi64(0xffffffffu);
    const __m512i magic = _mm512_set1_epi64(0x4330000000000000), p26 = _mm512_set1_epi64(0x3ffffff);
    const __m512d two52 = _mm512_castsi512_pd(magic), top = _mm512_set1_pd(0x1.fffffffffffffp-1);
    __m512i b[4], st[4], lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
    for (int w = 0; w < 4; w++) {
        b[w] = _mm512_set1_epi64(base[w]);
        st[w] = _mm512_set1_epi64(step[w]);
    }
    size_t q = 0;
    for (; q + 8 <= n; q += 8, lane = _mm512_add_epi64(lane, _mm512_set1_epi64(8))) {
        __m512i x0 = _mm512_add_epi64(b[0], _mm512_mul_epu32(lane, st[0]));
        __m512i x1 = _mm512_add_epi64(b[1], _mm512_mul_epu32(lane, st[1]));
        __m512i x2 = _mm512_add_epi64(b[2], _mm512_mul_epu32(lane, st[2]));
        __m512i x3 = _mm512_xor_si512(_mm512_add_epi64(b[3], _mm512_mul_epu32(lane, st[3])), tg);
        __m512i k0 = k0i, k1 = k1i;
        for (int r = 0; r < 10; r++) {
            const __m512i p0 = _mm512_mul_epu32(m0, x0), p1 = _mm512_mul_epu32(m1, x2);
            x0 = _mm512_xor_si512(_mm512_xor_si512(_mm512_srli_epi64(p1, 32), x1), k0);
            x2 = _mm512_xor_si512(_mm512_xor_si512(_mm512_srli_epi64(p0, 32), x3), k1);
            x1 = p1;
            x3 = p0;
            k0 = _mm512_add_epi64(k0, w0);
            k1 = _mm512_add_epi64(k1, w1);
        }
        const __m512i bits = _mm512_srli_epi64(
            _mm512_or_si512(_mm512_slli_epi64(x0, 32), _mm512_and_si512(x1, low)), 11);
        const __m512d hi = _mm512_sub_pd(
            _mm512_castsi512_pd(_mm512_or_si512(_mm512_srli_epi64(bits, 26), magic)), two52);
        const __m512d lo = _mm512_sub_pd(
            _mm512_castsi512_pd(_mm512_or_si512(_mm512_and_si512(bits, p26), magic)), two52);
        __m512d v = _mm512_add_pd(_mm512_mul_pd(hi, _mm512_set1_pd(0x1p26)), lo);
        v = _mm512_mul_pd(_mm512_add_pd(v, _mm512_set1_pd(0.5)), _mm512_set1_pd(0x1p-53));
        v = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, _mm512_set1_pd(1.0), _CMP_GE_OQ), v, top);
        _mm512_storeu_pd(u + q, v);
    }
    uint32_t rest[4];
    for (int w = 0; w < 4; w++)
        rest[w] = base[w] + step[w] * (uint32_t)q;
    u0_body(seed, tag, rest, step, n - q, u + q);
}

/* u0_avx512 four lanes at a time. */
__attribute__((target("avx2"))) static void u0_avx2(uint64_t seed, uint32_t tag,
                                                    const uint32_t base[4], const uint32_t step[4],
                                                    size_t n, double *u) {
    const __m256i m0 = _mm256_set1_epi64x(PHILOX_M4x32_0);
    const __m256i m1 = _mm256_set1_epi64x(PHILOX_M4x32_1);
    const __m256i w0 = _mm256_set1_epi64x(PHILOX_W32_0), w1 = _mm256_set1_epi64x(PHILOX_W32_1);
    const __m256i k0i = _mm256_set1_epi64x((uint32_t)seed);
    const __m256i k1i = _mm256_set1_epi64x((uint32_t)(seed >> 32) ^ tag);
    const __m256i tg = _mm256_set1_epi64x(tag), low = _mm256_set1_epi64x(0xffffffffu);
    const __m256i magic = _mm256_set1_epi64x(0x4330000000000000);
    const __m256i p26 = _mm256_set1_epi64x(0x3ffffff);
    const __m256d two52 = _mm256_castsi256_pd(magic), top = _mm256_set1_pd(0x1.fffffffffffffp-1);
    __m256i b[4], st[4], lane = _mm256_setr_epi64x(0, 1, 2, 3);
    for (int w = 0; w < 4; w++) {
        b[w] = _mm256_set1_epi64x(base[w]);
        st[w] = _mm256_set1_epi64x(step[w]);
    }
    size_t q = 0;
    for (; q + 4 <= n; q += 4, lane = _mm256_add_epi64(lane, _mm256_set1_epi64x(4))) {
        __m256i x0 = _mm256_add_epi64(b[0], _mm256_mul_epu32(lane, st[0]));
        __m256i x1 = _mm256_add_epi64(b[1], _mm256_mul_epu32(lane, st[1]));
        __m256i x2 = _mm256_add_epi64(b[2], _mm256_mul_epu32(lane, st[2]));
        __m256i x3 = _mm256_xor_si256(_mm256_add_epi64(b[3], _mm256_mul_epu32(lane, st[3])), tg);
        __m256i k0 = k0i, k1 = k1i;
        for (int r = 0; r < 10; r++) {
            const __m256i p0 = _mm256_mul_epu32(m0, x0), p1 = _mm256_mul_epu32(m1, x2);
            x0 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), x1), k0);
            x2 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), x3), k1);
            x1 = p1;
            x3 = p0;
            k0 = _mm256_add_epi64(k0, w0);
            k1 = _mm256_add_epi64(k1, w1);
        }
        const __m256i bits = _mm256_srli_epi64(
            _mm256_or_si256(_mm256_slli_epi64(x0, 32), _mm256_and_si256(x1, low)), 11);
        const __m256d hi = _mm256_sub_pd(
            _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(bits, 26), magic)), two52);
        const __m256d lo = _mm256_sub_pd(
            _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(bits, p26), magic)), two52);
        __m256d v = _mm256_add_pd(_mm256_mul_pd(hi, _mm256_set1_pd(0x1p26)), lo);
        v = _mm256_mul_pd(_mm256_add_pd(v, _mm256_set1_pd(0.5)), _mm256_set1_pd(0x1p-53));
        v = _mm256_blendv_pd(v, top, _mm256_cmp_pd(v, _mm256_set1_pd(1.0), _CMP_GE_OQ));
        _mm256_storeu_pd(u + q, v);
    }
    uint32_t rest[4];
    for (int w = 0; w < 4; w++)
        rest[w] = base[w] + step[w] * (uint32_t)q;
    u0_body(seed, tag, rest, step, n - q, u + q);
}
#endif

void ds__uniform0_run(uint64_t seed, uint32_t tag, const uint32_t base[4], const uint32_t step[4],
                      size_t n, double *u) {
    u0_fn *f = u0_scalar;
#if defined(__x86_64__) && defined(__GNUC__)
    int isa = ds__pairs_isa();
    f = isa == DS__ISA_AVX512 ? u0_avx512 : isa == DS__ISA_AVX2 ? u0_avx2 : u0_scalar;
#endif
    f(seed, tag, base, step, n, u);
}
