/*
 * hopf_law.c - the exact Hopf family of a law other than the truncated Gaussian (and the fixed
 * delay), along its shift family mu = E[tau] (analysis.h). There the shift changes only the
 * phase of L(i omega), so the Hopf equation is solved in closed form at every omega: Eq. (hopf)
 * with q = |L(i omega)|^2 and the phase of the centred transform added (the derivation below);
 * each curve's deviation from the approximate one, the paper's formula with sigma the law's
 * standard deviation (its first two cumulants).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "hopf_impl.h"

#include <math.h>
#include <stdlib.h>

/* ---------------------------------------------------------------- exact Hopf of a shift family
 *
 * With L(i w) = exp(-i w mu) C(w), C the transform of the law centred on its mean, D(i w) = 0
 * reads a L = a - w^2 - i w. Its modulus gives a^2 (1 - q) - 2 a w^2 + w^2 (1 + w^2) = 0 with
 * q = |C|^2, i.e. Eq. (hopf)'s a = w (w -+ sqrt(q (1 + w^2) - 1)) / (1 - q) (the minus branch
 * rationalised as there); its phase gives mu = (atan2(w, a - w^2) + Phi(w) + 2 pi n) / w, Phi the
 * phase of C unwrapped along w from Phi(0) = 0. Both hold exactly; every a >= (1 + w^2) / 2, so
 * w <= sqrt(2 a_max - 1) bounds the box. */

typedef struct {
    double w, q, phi;
} law_sample;

/* a on branch br at w with q; NaN where the square root is imaginary. */
static double law_hopf_a(double w, double q, int br) {
    double w2 = w * w, disc = q * (1.0 + w2) - 1.0;
    if (disc < 0.0)
        return NAN;
    double r = sqrt(disc);
    if (br < 0)
        return w * (1.0 + w2) / (w + r);
    return q < 1.0 ? w * (w + r) / (1.0 - q) : NAN;
}

/* |C(w)|^2 and arg C(w) in (-pi, pi]. */
static int law_centred(const ds_delay_dist *d, double mean, double w, double *q, double *arg) {
    double _Complex l;
    if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, I * w, &l, NULL) != DS_OK)
        return -1;
    double _Complex c = cexp(I * w * mean) * l;
    *q = fmin(creal(c) * creal(c) + cimag(c) * cimag(c), 1.0);
    *arg = carg(c);
    return isfinite(*q) ? 0 : -1;
}

/* The sample at w continued from prev (its phase unwrapped from prev's). */
static int law_at(const ds_delay_dist *d, double mean, double w, const law_sample *prev,
                  law_sample *out) {
    double arg;
    if (law_centred(d, mean, w, &out->q, &arg))
        return -1;
    out->w = w;
    double step = remainder(arg - prev->phi, 2.0 * DS_PI);
    out->phi = prev->phi + step;
    return 0;
}

/* The point of member n on branch br at sample x into the curve buffer (split at the box). */
static ds_status law_point(ds_bifurcation *bf, int n, int br, const law_sample *x, ds__ptbuf *b) {
    double a = law_hopf_a(x->w, x->q, br);
    if (isnan(a))
        return DS_OK;
    double mu = (atan2(x->w, a - x->w * x->w) + x->phi + 2.0 * DS_PI * n) / x->w;
    return ds__hopf_sample(bf, DS_CURVE_HOPF_EXACT, n, b, x->w, a, mu);
}

/* The fold between a sample inside (disc >= 0) and one outside, by bisection. */
static law_sample law_fold(const ds_delay_dist *d, double mean, law_sample in, law_sample out) {
    for (int it = 0; it < 60; it++) {
        law_sample m;
        if (law_at(d, mean, 0.5 * (in.w + out.w), &in, &m))
            break;
        if (m.q * (1.0 + m.w * m.w) - 1.0 >= 0.0)
            in = m;
        else
            out = m;
    }
    return in;
}

/* One run xs[0..m-1] of samples with real branches: member n's minus branch up, plus branch
 * back down (the two meet at a fold), one curve. */
static ds_status law_run(ds_bifurcation *bf, const law_sample *xs, size_t m, int n) {
    ds__ptbuf b = {0};
    ds_status st = DS_OK;
    for (size_t k = 0; k < m && st == DS_OK; k++)
        st = law_point(bf, n, -1, &xs[k], &b);
    for (size_t k = m; k-- > 0 && st == DS_OK;)
        st = law_point(bf, n, 1, &xs[k], &b);
    if (st == DS_OK)
        st = ds__hopf_add_curve(bf, DS_CURVE_HOPF_EXACT, n, &b);
    free(b.pts);
    return st;
}

/* The lowest member that reaches mu >= mu_lo at any sample. */
static int law_lowest_member(const ds_bifurcation *bf, const law_sample *xs, size_t m) {
    double lowest = 0.0;
    for (size_t k = 0; k < m; k++)
        for (int br = -1; br <= 1; br += 2) {
            double a = law_hopf_a(xs[k].w, xs[k].q, br);
            if (isnan(a))
                continue;
            double th = atan2(xs[k].w, a - xs[k].w * xs[k].w) + xs[k].phi;
            lowest = fmin(lowest, ceil((xs[k].w * bf->mu_lo - th) / (2.0 * DS_PI)));
        }
    return (int)fmax(lowest, -1000.0);
}

/* Samples of w on (0, sqrt(2 a_max - 1)] (each a run's ends refined to its folds), and every
 * member n <= n_max of every run. */
ds_status ds__hopf_law_curves(ds_bifurcation *bf) {
    const ds_delay_dist *d = &bf->p.delay;
    double mean = ds_delay_dist_mean(d), wcap = sqrt(fmax(2.0 * bf->p.a_max - 1.0, 0.0)) * 1.0001;
    size_t K = 4 * bf->p.points;
    law_sample *xs = malloc((K + 2) * sizeof *xs), prev = {0.0, 1.0, 0.0};
    ds_status st = xs ? DS_OK : DS_ERR_NOMEM;
    size_t m = 0;
    for (size_t k = 1; k <= K && st == DS_OK && wcap > 0.0; k++) {
        law_sample x;
        if (law_at(d, mean, wcap * (double)k / (double)K, &prev, &x))
            break; /* the transform failed: the curves end here */
        int inside = x.q * (1.0 + x.w * x.w) - 1.0 >= 0.0;
        if (inside && m == 0 && k > 1 && !(prev.q * (1.0 + prev.w * prev.w) - 1.0 >= 0.0))
            xs[m++] = law_fold(d, mean, x, prev);
        if (inside)
            xs[m++] = x;
        if ((!inside || k == K) && m > 0) {
            if (!inside) {
                law_sample f = law_fold(d, mean, xs[m - 1], x);
                xs[m++] = f;
            }
            for (int n = law_lowest_member(bf, xs, m); n <= bf->p.n_max && st == DS_OK; n++)
                st = law_run(bf, xs, m, n);
            m = 0;
        }
        prev = x;
    }
    free(xs);
    return st;
}

/* The deviation of every exact curve from the approximate one of the same n (the two-cumulant
 * formula with sigma the law's standard deviation), and its parting point, as exact_piece. */
void ds__hopf_law_deviation(ds_bifurcation *bf) {
    for (size_t i = 0; i < bf->ncurves; i++) {
        ds_curve *ex = &bf->curves[i];
        if (ex->kind != DS_CURVE_HOPF_EXACT)
            continue;
        ex->max_deviation = 0.0;
        for (size_t k = 0; k < ex->count; k++) {
            double dmin = ds__hopf_approx_distance(bf->p.sigma, ex->n, ex->pts[k].omega,
                                                   ex->pts[k].a, ex->pts[k].mu);
            if (dmin > ex->max_deviation)
                ex->max_deviation = dmin;
            if (dmin > bf->p.part_tol && !(ex->pts[k].mu <= ex->part.mu))
                ex->part = ex->pts[k];
        }
    }
}
