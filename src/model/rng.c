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
