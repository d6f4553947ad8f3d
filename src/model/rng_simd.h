/*
 * rng_simd.h - the body of ds__uniform0_run's vector paths (rng.c), included once per
 * instruction set with DS__R_NAME (the function), DS__R_TARGET (the target attribute's string),
 * DS__R_W (64-bit lanes per vector), the vector types DS__R_VI and DS__R_VD and the operations
 * below (DS__R_ADD ... DS__R_CLAMP: the intrinsics of that width). Every width performs the same
 * operations in the same order, lane by lane, so every path gives ds__uniform2's bits.
 *
 * The vector paths keep each 32-bit word of a counter in a 64-bit lane: vpmuludq multiplies the
 * lanes' low halves into whole 64-bit products, whose high half (>> 32) and low half are the
 * round's outputs. Only the low 32 bits of a lane matter until the end (the multiplies read only
 * them; add and xor never carry downward), so nothing is masked inside the rounds. The 53 bits
 * become a double exactly by the exponent trick, (v | the bits of 2^52) - 2^52 = v for v <
 * 2^52, in two parts. The rest of a run (n mod the width) goes through u0_body.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */

/* Ten Philox rounds on the counters x[0..3] of DS__R_W lanes under the key (k0, k1). */
__attribute__((target(DS__R_TARGET), always_inline)) static inline void
DS__R_ROUNDS(DS__R_VI x[4], DS__R_VI k0, DS__R_VI k1) {
    const DS__R_VI m0 = DS__R_SET1(PHILOX_M4x32_0), m1 = DS__R_SET1(PHILOX_M4x32_1);
    const DS__R_VI w0 = DS__R_SET1(PHILOX_W32_0), w1 = DS__R_SET1(PHILOX_W32_1);
    for (int r = 0; r < 10; r++) {
        const DS__R_VI p0 = DS__R_MULU(m0, x[0]), p1 = DS__R_MULU(m1, x[2]);
        x[0] = DS__R_XOR(DS__R_XOR(DS__R_SRLI(p1, 32), x[1]), k0);
        x[2] = DS__R_XOR(DS__R_XOR(DS__R_SRLI(p0, 32), x[3]), k1);
        x[1] = p1;
        x[3] = p0;
        k0 = DS__R_ADD(k0, w0);
        k1 = DS__R_ADD(k1, w1);
    }
}

/* The first uniform of each lane's counters: u0_body's value, bit for bit. */
__attribute__((target(DS__R_TARGET), always_inline)) static inline DS__R_VD
DS__R_UNIFORM(const DS__R_VI x[4]) {
    const DS__R_VI low = DS__R_SET1(0xffffffffu), magic = DS__R_SET1(0x4330000000000000);
    const DS__R_VI p26 = DS__R_SET1(0x3ffffff);
    const DS__R_VD two52 = DS__R_CASTPD(magic);
    const DS__R_VI bits = DS__R_SRLI(DS__R_OR(DS__R_SLLI(x[0], 32), DS__R_AND(x[1], low)), 11);
    const DS__R_VD hi = DS__R_SUBPD(DS__R_CASTPD(DS__R_OR(DS__R_SRLI(bits, 26), magic)), two52);
    const DS__R_VD lo = DS__R_SUBPD(DS__R_CASTPD(DS__R_OR(DS__R_AND(bits, p26), magic)), two52);
    DS__R_VD v = DS__R_ADDPD(DS__R_MULPD(hi, DS__R_SET1PD(0x1p26)), lo);
    v = DS__R_MULPD(DS__R_ADDPD(v, DS__R_SET1PD(0.5)), DS__R_SET1PD(0x1p-53));
    return DS__R_CLAMP(v, DS__R_SET1PD(1.0), DS__R_SET1PD(0x1.fffffffffffffp-1));
}

__attribute__((target(DS__R_TARGET))) static void DS__R_NAME(uint64_t seed, uint32_t tag,
                                                             const uint32_t base[4],
                                                             const uint32_t step[4], size_t n,
                                                             double *u) {
    const DS__R_VI k0 = DS__R_SET1((uint32_t)seed), k1 = DS__R_SET1((uint32_t)(seed >> 32) ^ tag);
    const DS__R_VI tg = DS__R_SET1(tag);
    DS__R_VI b[4], st[4], lane = DS__R_LANES;
    for (int w = 0; w < 4; w++) {
        b[w] = DS__R_SET1(base[w]);
        st[w] = DS__R_SET1(step[w]);
    }
    size_t q = 0;
    for (; q + DS__R_W <= n; q += DS__R_W, lane = DS__R_ADD(lane, DS__R_SET1(DS__R_W))) {
        DS__R_VI x[4];
        for (int w = 0; w < 4; w++)
            x[w] = DS__R_ADD(b[w], DS__R_MULU(lane, st[w]));
        x[3] = DS__R_XOR(x[3], tg);
        DS__R_ROUNDS(x, k0, k1);
        DS__R_STOREPD(u + q, DS__R_UNIFORM(x));
    }
    uint32_t rest[4];
    for (int w = 0; w < 4; w++)
        rest[w] = base[w] + step[w] * (uint32_t)q;
    u0_body(seed, tag, rest, step, n - q, u + q);
}

#undef DS__R_NAME
#undef DS__R_ROUNDS
#undef DS__R_UNIFORM
#undef DS__R_TARGET
#undef DS__R_W
#undef DS__R_VI
#undef DS__R_VD
#undef DS__R_SET1
#undef DS__R_SET1PD
#undef DS__R_LANES
#undef DS__R_ADD
#undef DS__R_MULU
#undef DS__R_XOR
#undef DS__R_OR
#undef DS__R_AND
#undef DS__R_SRLI
#undef DS__R_SLLI
#undef DS__R_CASTPD
#undef DS__R_ADDPD
#undef DS__R_SUBPD
#undef DS__R_MULPD
#undef DS__R_STOREPD
#undef DS__R_CLAMP
