/*
 * signal_speed_kernel.h - the body of the finite-signal-speed kernel for one tile of a receiver's
 * links, included by signal.c once per instruction-set path with DS__SIG_NAME (the function) and
 * DS__SIG_ATTR (its target attribute, empty for the portable path).
 *
 * The lanes are the tile's links: per link the ring window is a gather (its source and its
 * stencil differ from lane to lane), the interpolation and the distance are lane-wise, and the
 * iteration runs until the largest change over the tile is below the tolerance, so the whole
 * tile iterates together. Every lane's operations are the same on every path, in the same order
 * (no fused multiply-add: the library is built with -ffp-contract=off; sqrt is correctly
 * rounded), so the results do not depend on the path.
 */

DS__SIG_ATTR static int DS__SIG_NAME(const sig_ctx *c, double xi, double yi, const uint32_t *src,
                                     const double *s0, size_t cnt, double *px, double *py,
                                     double *sv, int cold) {
    const double *hh = c->hh, inv = c->inv, sb = c->sb;
    const size_t stride = c->stride;
    const int32_t lm2 = c->lm2;
    int over0 = 0;
    /* The explicit delay tau0 + |r_i(t) - r_j(t)| / c: the answer, or the first iterate of a
     * cold start (else sv holds the previous evaluation's delays). A delay beyond the ring's
     * bound is flagged and clamped to it, so no read leaves the ring (a NaN from a diverged state
     * clamps too, and the state's NaN then stops the run as diverged). */
    const size_t ne = cold || c->explicit_ ? cnt : 0;
#pragma omp simd reduction(| : over0)
    for (size_t t = 0; t < ne; t++) {
        const double *h = hh + (size_t)src[t] * stride;
        const double dx = xi - h[0], dy = yi - h[1];
        const double s = s0[t] + sqrt(dx * dx + dy * dy) * inv;
        over0 |= s > sb;
        sv[t] = s <= sb ? s : sb;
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
            /* Newton on s - g(s), g(s) = s0 + |d| inv, d = r_i - P(s): g' = -inv (d . dP/ds) / |d|
             * = q / |d|, dP/ds from the weights' derivatives f - 1/2, 2 - 2f, f - 3/2; the step
             * (s - g) / (1 - g') = (s - g) |d| / (|d| - q), one division. g' >= 1 (|d| - q <= 0):
             * not a contraction, the source as fast as the signal. At |d| = 0, g' = 0. */
            const double dx = xi - x, dy = yi - y, dist = sqrt(dx * dx + dy * dy);
            const double u0 = ft - 0.5, u1 = 2.0 - 2.0 * ft, u2 = ft - 1.5;
            const double vx = (u0 * h0[t] + u1 * h2[t]) + u2 * h4[t];
            const double vy = (u0 * h1[t] + u1 * h3[t]) + u2 * h5[t];
            const double q = -inv * (dx * vx + dy * vy), den = dist - q;
            const double g = s0[t] + dist * inv;
            const int moving = dist > 0.0, ok = den > 0.0;
            flat |= moving && !ok;
            double sn = moving && ok ? s - (s - g) * dist / den : g;
            sn = sn >= 0.0 ? sn : 0.0;
            over |= sn > sb;
            sn = sn <= sb ? sn : sb;
            const double d = sn > s ? sn - s : s - sn;
            maxd = d > maxd ? d : maxd;
            sv[t] = sn;
        }
        /* Explicit: one pass (the interpolation at the explicit delay), its update unused. */
        if (c->explicit_)
            return over0;
        if (maxd <= c->tol)
            return over;
        if (flat || it == c->maxit)
            return over | 2;
    }
}
