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
                                     const double *s0, size_t cnt, double *px, double *py) {
    const double *hh = c->hh, inv = c->inv, sb = c->sb;
    const size_t stride = c->stride;
    const int32_t lm2 = c->lm2;
    double sv[SIG_TILE];
    int over0 = 0;
    /* The explicit delay tau0 + |r_i(t) - r_j(t)| / c: the answer, or the first iterate. A delay
     * beyond the ring's bound is flagged and clamped to it, so no read leaves the ring (a NaN
     * from a diverged state clamps too, and the state's NaN then stops the run as diverged). */
#pragma omp simd reduction(| : over0)
    for (size_t t = 0; t < cnt; t++) {
        const double *h = hh + (size_t)src[t] * stride;
        const double dx = xi - h[0], dy = yi - h[1];
        const double s = s0[t] + sqrt(dx * dx + dy * dy) * inv;
        over0 |= s > sb;
        sv[t] = s <= sb ? s : sb;
    }
    for (int it = 0;; it++) {
        double maxd = 0.0;
        int over = 0, flat = 0; /* of this iterate: only the last one's counts */
#pragma omp simd reduction(max : maxd) reduction(| : over, flat)
        for (size_t t = 0; t < cnt; t++) {
            const double s = sv[t];
            const int32_t m = (int32_t)s; /* s in [0, sb]: truncation is floor */
            const double f = s - (double)m;
            const double w0 = -0.5 * f * (1.0 - f), w1 = f * (2.0 - f);
            const double w2 = 0.5 * (1.0 - f) * (2.0 - f);
            const double *h = hh + (size_t)src[t] * stride + 2 * (int64_t)(lm2 - m);
            const double x = (w0 * h[0] + w1 * h[2]) + w2 * h[4];
            const double y = (w0 * h[1] + w1 * h[3]) + w2 * h[5];
            px[t] = x;
            py[t] = y;
            /* Newton on s - g(s): g' = -inv (d . dP/ds) / |d|, d = r_i - P(s), with dP/ds from
             * the weights' derivatives f - 1/2, 2 - 2f, f - 3/2. */
            const double dx = xi - x, dy = yi - y, dist = sqrt(dx * dx + dy * dy);
            const double u0 = f - 0.5, u1 = 2.0 - 2.0 * f, u2 = f - 1.5;
            const double vx = (u0 * h[0] + u1 * h[2]) + u2 * h[4];
            const double vy = (u0 * h[1] + u1 * h[3]) + u2 * h[5];
            const double gp = dist > 0.0 ? -inv * (dx * vx + dy * vy) / dist : 0.0;
            const double g = s0[t] + dist * inv;
            flat |= !(gp < 1.0); /* not a contraction: the source as fast as the signal */
            double sn = gp < 1.0 ? s - (s - g) / (1.0 - gp) : g;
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
