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
 * Written as one loop over q whose body is the whole generator, so that the compiler
 * vectorises it (vpmuludq gives the 32 x 32 -> 64-bit products of several counters at once);
 * integer arithmetic and the exact conversion below make every path give the scalar bits. */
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
#define DS__U0_PATH(name, attr)                                                                    \
    attr static void name(uint64_t seed, uint32_t tag, const uint32_t base[4],                     \
                          const uint32_t step[4], size_t n, double *u) {                           \
        u0_body(seed, tag, base, step, n, u);                                                      \
    }
DS__U0_PATH(u0_scalar, )
#if defined(__x86_64__) && defined(__GNUC__)
DS__U0_PATH(u0_avx2, __attribute__((target("avx2"))))
DS__U0_PATH(u0_avx512, __attribute__((target("avx512f,prefer-vector-width=512"))))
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
