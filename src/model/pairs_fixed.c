/*
 * pairs_fixed.c - the delayed pair sum when every pair has the same delay (sigma = 0, the first
 * point of every sigma sweep, a fixed law): one stencil for all, so
 *
 *     sum_{j != i} r_j(t - tau) = S(t - tau) - r_i(t - tau),   S = sum over all agents,
 *
 * each interpolated with the common stencil. A step costs O(N) instead of O(N^2).
 *
 * Exact up to rounding, not bit-identical to the pair sum (the additions are grouped
 * differently). Per agent and component the term is T_j = (w0 h0 + w1 h1) + w2 h2 (plain products
 * and sums, no fused multiply-add: libm's fma() is a call on the generic x86-64 build, and plain
 * operations give the same bits on every instruction set); S = T_0 + T_1 + ... in agent order; the
 * output is S - T_i. With u = 2^-53, gamma_k = k u / (1 - k u) and A = sum over all j and nodes of
 * |w h| (agent i included), the standard bounds for sums and products give
 *
 *     |T^_j - T_j| <= gamma_3 a_j,   |S^ - S| <= gamma_{n+2} A,
 *     |fl(S^ - T^_i) - P_i| <= gamma_{n+6} A        (P_i: the exact pair sum),
 *
 * and the reference kernel ds__pairsum_ref (3 (n - 1) rounded products summed in order) is within
 * gamma_{3n} A of P_i, so the two differ by at most gamma_{4n+6} A: the bound tests/test_corners.c
 * checks (docs/model.md "Fixed delay").
 *
 * The block path (m = floor(tau/dt) >= B) computes the whole time block like the long-pair kernel
 * (its steps in lanes, read from committed history only); a short common delay (m < B) is summed
 * at every step, reading the index in slot head for m = 0 as the short list does (swarm.c's m = 0
 * correction then applies unchanged). Serial and in fixed order: the bits depend on neither the
 * thread count nor the instruction set.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <string.h>

enum { BW = 2 * DS__BLOCK };

/* The common stencil's weights and doubled ring offset. */
static int32_t fixed_stencil(const ds__pairs *pp, double w[3], int64_t *o2) {
    int32_t m = (int32_t)pp->fixed_s; /* s >= 0: truncation is floor */
    ds__lagrange3(pp->fixed_s - (double)m, w);
    *o2 = 2 * ((int64_t)pp->L - 2 - m);
    return m;
}

/* cnt doubles of one agent's terms from its window at h (steps in lanes, (x, y) interleaved). */
static inline void terms(const double *h, const double w[3], size_t cnt, double *t) {
    for (size_t v = 0; v < cnt; v++)
        t[v] = (w[0] * h[v] + w[1] * h[v + 2]) + w[2] * h[v + 4];
}

/* S - T_i for every agent, cnt doubles each (cnt = 2B for a block, 2 for one step), from the
 * windows at hh + o2 (hh = hist + 2 head); out[stride_out * i + v]. */
static void fixed_sum(const ds__pairs *pp, const double *hh, int64_t o2, const double w[3],
                      size_t cnt, double *out, size_t stride_out, int add) {
    const size_t n = pp->n, stride = 4 * pp->L;
    double S[BW], t[BW];
    for (size_t v = 0; v < cnt; v++)
        S[v] = 0.0;
    for (size_t j = 0; j < n; j++) {
        terms(hh + j * stride + o2, w, cnt, t);
        for (size_t v = 0; v < cnt; v++)
            S[v] += t[v];
    }
    for (size_t i = 0; i < n; i++) {
        terms(hh + i * stride + o2, w, cnt, t);
        double *o = out + stride_out * i;
        for (size_t v = 0; v < cnt; v++)
            o[v] = add ? o[v] + (S[v] - t[v]) : S[v] - t[v];
    }
}

void ds__fixed_long(ds__pairs *pp, const double *hist, size_t head0) {
    double w[3];
    int64_t o2;
    if (fixed_stencil(pp, w, &o2) < DS__BLOCK) {
        /* Every pair is short: the block holds zeros, as the long kernel leaves it. */
        memset(pp->block, 0, pp->npad * BW * sizeof *pp->block);
        return;
    }
    fixed_sum(pp, hist + 2 * head0, o2, w, BW, pp->block, BW, 0);
    memset(pp->block + BW * pp->n, 0, (pp->npad - pp->n) * BW * sizeof *pp->block);
}

void ds__fixed_short(const ds__pairs *pp, const double *hist, size_t head, double *out) {
    double w[3];
    int64_t o2;
    if (fixed_stencil(pp, w, &o2) >= DS__BLOCK)
        return;
    fixed_sum(pp, hist + 2 * head, o2, w, 2, out, 2, 1);
}
