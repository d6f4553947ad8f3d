/*
 * signal_speed_kernel.h - the body of the finite-signal-speed kernel for one tile of a receiver's
 * links, included by signal_speed.c once per instruction-set path with DS__SIG_NAME (the function)
 * and DS__SIG_ATTR (its target attribute, empty for the portable path).
 *
 * The lanes are the tile's links: per link the ring window is a gather (its source and its
 * stencil differ from lane to lane), the interpolation and the distance are lane-wise, and the
 * iteration runs until the largest change over the tile is below the tolerance, so the whole
 * tile iterates together. Every lane's operations are the same on every path, in the same order
 * (no fused multiply-add: the library is built with -ffp-contract=off; sqrt is correctly
 * rounded), so the results do not depend on the path.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */

DS__SIG_ATTR static int DS__SIG_NAME(const sig_ctx *c, double xi, double yi, const uint32_t *src,
                                     const double *s0, size_t cnt, double *px, double *py,
                                     const double *sin, double *sout, int cold) {
    const double *hh = c->hh, inv = c->inv, span = c->span;
    const size_t stride = c->stride;
    const int32_t lm2 = c->lm2;
    double sv[SIG_TILE], lo[SIG_TILE], hi[SIG_TILE];
    int over0 = 0;
    /* Each link's root lies in [s0, s0 + span] (span = R / (c dt), a travel of at most
     * signal_range); that bracket keeps every read inside the ring (its bound is max s0 + span)
     * and catches a Newton step that leaves it. The start: the explicit delay tau0 + |r_i(t) -
     * r_j(t)| / c (the answer of the explicit variant, and the first iterate of a cold start), or
     * the previous evaluation's delay. A travel beyond the range is flagged and clamped, so a NaN
     * from a diverged state clamps too (the state's NaN then stops the run as diverged). */
    const int expl = cold || c->explicit_;
#pragma omp simd reduction(| : over0)
    for (size_t t = 0; t < cnt; t++) {
        const double *h = hh + (size_t)src[t] * stride;
        const double dx = xi - h[0], dy = yi - h[1];
        const double travel = sqrt(dx * dx + dy * dy) * inv;
        over0 |= expl && travel > span;
        const double s = expl ? s0[t] + travel : sin[t];
        lo[t] = s0[t];
        hi[t] = s0[t] + span;
        sv[t] = s >= lo[t] ? (s <= hi[t] ? s : hi[t]) : lo[t];
    }
    for (int it = 0;; it++) {
        double maxd = 0.0;
        int over = 0, flat = 0; /* of this iterate: only the last one's counts */
        /* The ring windows first, by plain loads into lane arrays, then the arithmetic over the
         * lanes: with the one division below, about 10% less time than hardware gathers (AMD
         * EPYC Zen 4, N = 50: 14.6 against 16.4 ns per link and pass). */
        double f[SIG_TILE], h0[SIG_TILE], h1[SIG_TILE], h2[SIG_TILE], h3[SIG_TILE], h4[SIG_TILE],
            h5[SIG_TILE];
        for (size_t t = 0; t < cnt; t++) {
            const int32_t m = (int32_t)sv[t]; /* s in [0, sb]: truncation is floor */
            const double *h = hh + (size_t)src[t] * stride + 2 * (int64_t)(lm2 - m);
            f[t] = sv[t] - (double)m;
            h0[t] = h[0];
            h1[t] = h[1];
            h2[t] = h[2];
            h3[t] = h[3];
            h4[t] = h[4];
            h5[t] = h[5];
        }
#pragma omp simd reduction(max : maxd) reduction(| : over, flat)
        for (size_t t = 0; t < cnt; t++) {
            const double s = sv[t], ft = f[t];
            const double w0 = -0.5 * ft * (1.0 - ft), w1 = ft * (2.0 - ft);
            const double w2 = 0.5 * (1.0 - ft) * (2.0 - ft);
            const double x = (w0 * h0[t] + w1 * h2[t]) + w2 * h4[t];
            const double y = (w0 * h1[t] + w1 * h3[t]) + w2 * h5[t];
            px[t] = x;
            py[t] = y;
            /* Newton on F(s) = s - g(s), g(s) = s0 + |d| inv, d = r_i - P(s): g' = -inv (d .
             * dP/ds) / |d| = q / |d|, dP/ds from the weights' derivatives f - 1/2, 2 - 2f,
             * f - 3/2; the step F / (1 - g') = F |d| / (|d| - q), one division. F(s0) <= 0, so
             * the sign of F moves one end of the bracket to s; a step outside the bracket (or
             * with g' >= 1) bisects it instead. At the solution g' >= 1 means the source moves
             * towards the receiver as fast as the signal: not a contraction, the root not unique.
             * At |d| = 0, g' = 0. */
            const double dx = xi - x, dy = yi - y, dist = sqrt(dx * dx + dy * dy);
            const double u0 = ft - 0.5, u1 = 2.0 - 2.0 * ft, u2 = ft - 1.5;
            const double vx = (u0 * h0[t] + u1 * h2[t]) + u2 * h4[t];
            const double vy = (u0 * h1[t] + u1 * h3[t]) + u2 * h5[t];
            const double q = -inv * (dx * vx + dy * vy), den = dist - q;
            const double travel = dist * inv, F = s - (s0[t] + travel);
            const int moving = dist > 0.0, ok = den > 0.0;
            lo[t] = F < 0.0 ? s : lo[t];
            hi[t] = F > 0.0 ? s : hi[t];
            double sn = !moving ? s - F : ok ? s - F * dist / den : 0.5 * (lo[t] + hi[t]);
            sn = sn >= lo[t] && sn <= hi[t] ? sn : 0.5 * (lo[t] + hi[t]);
            flat |= moving && !ok;
            over |= travel > span;
            const double d = sn > s ? sn - s : s - sn;
            maxd = d > maxd ? d : maxd;
            sv[t] = sn;
        }
        /* Explicit: one pass (the interpolation at the explicit delay), its update unused. */
        if (c->explicit_ || maxd <= c->tol) {
            for (size_t t = 0; t < cnt; t++)
                sout[t] = sv[t];
            return c->explicit_ ? over0 : over | (flat << 1);
        }
        if (it == c->maxit)
            return 2;
    }
}
