/*
 * law_simple.c - the uniform, log-normal and shifted exponential delay laws (closed forms
 * throughout), entries of the law table (law_registry.c).
 *
 * Quantiles are formed from the nearer tail: the log-normal's through the normal quantile of u or
 * of 1 - u (exact for u > 1/2) and the library's own exp (ppnd.h), the exponential's through log(1
 * - u) formed as Kahan's log1p with the library's own logarithm (ppnd.h: no libm, so the rows
 * vectorise), the uniform's from the nearer end, so inversion sampling stays exact in both tails.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"
#include "ppnd.h"

#include <math.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* A shift: finite and >= 0. */
static ds_status check_shift(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (isfinite(d->shift) && d->shift >= 0.0)
        return DS_OK;
    return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                        "shift: must be finite and >= 0, got %g", d->shift);
}

/* ---------------------------------------------------------------- uniform on [lo, hi] */

static double uni_pdf(const ds_delay_dist *d, double t) {
    return t >= d->lo && t <= d->hi ? 1.0 / (d->hi - d->lo) : 0.0;
}

static double uni_cdf(const ds_delay_dist *d, double t) {
    if (t <= d->lo)
        return 0.0;
    if (t >= d->hi)
        return 1.0;
    return (t - d->lo) / (d->hi - d->lo);
}

static double uni_quantile(const ds_delay_dist *d, double u) {
    double w = d->hi - d->lo;
    return u <= 0.5 ? d->lo + u * w : d->hi - (1.0 - u) * w;
}

/* uni_quantile on a run: the same operations (no multiply-add is fused, CMake's DS_FP), both
 * ends formed and one selected by a mask, two at a time with SSE2 (the compiler will not
 * if-convert floating-point code under -ftrapping-math, and a branch on a uniform draw is
 * mispredicted half of the time). */
static void uni_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    const double lo = d->lo, hi = d->hi, w = hi - lo;
    size_t k = 0;
#ifdef __SSE2__
    const __m128d vlo = _mm_set1_pd(lo), vhi = _mm_set1_pd(hi), vw = _mm_set1_pd(w);
    const __m128d one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
    for (; k + 2 <= n; k += 2) {
        const __m128d u = _mm_loadu_pd(x + k), below = _mm_cmple_pd(u, half);
        const __m128d from_lo = _mm_add_pd(vlo, _mm_mul_pd(u, vw));
        const __m128d from_hi = _mm_sub_pd(vhi, _mm_mul_pd(_mm_sub_pd(one, u), vw));
        _mm_storeu_pd(x + k, _mm_or_pd(_mm_and_pd(below, from_lo), _mm_andnot_pd(below, from_hi)));
    }
#endif
    for (; k < n; k++)
        x[k] = uni_quantile(d, x[k]);
}

static double uni_mean(const ds_delay_dist *d) {
    return 0.5 * (d->lo + d->hi);
}

static double uni_variance(const ds_delay_dist *d) {
    double w = d->hi - d->lo;
    return w * w / 12.0;
}

static ds_status uni_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->lo) || d->lo < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "lo: must be finite and >= 0, got %g", d->lo);
    if (!isfinite(d->hi) || !(d->hi > d->lo))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "hi: must be finite and > lo = %g, got %g", d->lo, d->hi);
    return ds__law_check_moments(&ds__law_uniform, d, field, msg, len, "hi");
}

static void uni_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    double a = fmax(c, d->lo), b = fmin(e, d->hi);
    if (!(b > a)) {
        *mass = *m1 = 0.0;
        return;
    }
    *mass = (b - a) / (d->hi - d->lo);
    *m1 = *mass * 0.5 * (a + b);
}

static double uni_bound(const ds_delay_dist *d, double draws) {
    (void)draws;
    return d->hi;
}

const ds__law ds__law_uniform = {uni_pdf,          uni_cdf,   uni_quantile, uni_mean,
                                 uni_variance,     uni_check, uni_cell,     uni_bound,
                                 uni_quantile_run, NULL,      NULL};

/* ---------------------------------------------------------------- log-normal */

static double ln_pdf(const ds_delay_dist *d, double t) {
    double x = t - d->shift;
    if (!(x > 0.0))
        return 0.0;
    double z = (log(x) - d->m) / d->s;
    return ds__norm_pdf(z) / (d->s * x);
}

static double ln_cdf(const ds_delay_dist *d, double t) {
    double x = t - d->shift;
    if (!(x > 0.0))
        return 0.0;
    double z = (log(x) - d->m) / d->s;
    return z <= 0.0 ? ds__norm_sf(-z) : 1.0 - ds__norm_sf(z);
}

static double ln_quantile(const ds_delay_dist *d, double u) {
    return d->shift + ds__exp(d->m + d->s * ds__ppnd(u));
}

/* ln_quantile along a run: the same operations per element (ppnd_row.c: a + u b = 0 + u 1 = u,
 * then the own exp's row). */
static void ln_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    ds__ppnd_row(x, n, 0.0, 1.0, 1.0);
    ds__exp_row(x, n, d->m, d->s, d->shift);
}

static double ln_mean(const ds_delay_dist *d) {
    return d->shift + exp(d->m + 0.5 * d->s * d->s);
}

static double ln_variance(const ds_delay_dist *d) {
    double s2 = d->s * d->s;
    return expm1(s2) * exp(2.0 * d->m + s2);
}

static ds_status ln_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->m))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW, "m: must be finite, got %g", d->m);
    if (!isfinite(d->s) || !(d->s > 0.0))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "s: must be finite and > 0, got %g", d->s);
    ds_status st = check_shift(d, field, msg, len);
    return st != DS_OK ? st : ds__law_check_moments(&ds__law_lognormal, d, field, msg, len, "s");
}

/* Phi(zb) - Phi(za) for za <= zb, from the tail where the difference is formed without loss. */
static double norm_mass(double za, double zb) {
    if (za >= 0.0)
        return ds__norm_sf(za) - ds__norm_sf(zb);
    if (zb <= 0.0)
        return ds__norm_sf(-zb) - ds__norm_sf(-za);
    return 1.0 - ds__norm_sf(zb) - ds__norm_sf(-za);
}

/* With z = (log x - m)/s: mass Phi(zb) - Phi(za), and int x rho = e^(m + s^2/2) times the same
 * difference at z - s (x rho(x) is the log-normal density of m + s^2, rescaled). */
static void ln_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    double a = c - d->shift, b = e - d->shift;
    if (!(b > a) || !(b > 0.0)) {
        *mass = *m1 = 0.0;
        return;
    }
    double za = a > 0.0 ? (log(a) - d->m) / d->s : -INFINITY;
    double zb = isinf(b) ? INFINITY : (log(b) - d->m) / d->s;
    *mass = norm_mass(za, zb);
    *m1 = d->shift * *mass + exp(d->m + 0.5 * d->s * d->s) * norm_mass(za - d->s, zb - d->s);
}

static double ln_bound(const ds_delay_dist *d, double draws) {
    return ds__law_tail_bound(&ds__law_lognormal, d, draws);
}

const ds__law ds__law_lognormal = {ln_pdf,          ln_cdf,   ln_quantile, ln_mean,
                                   ln_variance,     ln_check, ln_cell,     ln_bound,
                                   ln_quantile_run, NULL,     NULL};

/* ---------------------------------------------------------------- shifted exponential */

static double ex_pdf(const ds_delay_dist *d, double t) {
    double x = t - d->shift;
    return x >= 0.0 ? exp(-x / d->mean) / d->mean : 0.0;
}

static double ex_cdf(const ds_delay_dist *d, double t) {
    double x = t - d->shift;
    return x > 0.0 ? -expm1(-x / d->mean) : 0.0;
}

/* log(1 - u) from the library's own logarithm (ppnd.h), the same bits on every path. */
static double ex_quantile(const ds_delay_dist *d, double u) {
    return d->shift - d->mean * ds__log1m(u);
}

/* ex_quantile along a run: the same operations per element (ppnd_row.c, vectorised on every
 * instruction-set path). */
static void ex_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    ds__log1m_row(x, n, d->mean, d->shift);
}

static double ex_mean(const ds_delay_dist *d) {
    return d->shift + d->mean;
}

static double ex_variance(const ds_delay_dist *d) {
    return d->mean * d->mean;
}

static ds_status ex_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->mean) || !(d->mean > 0.0))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "mean: must be finite and > 0, got %g", d->mean);
    ds_status st = check_shift(d, field, msg, len);
    return st != DS_OK ? st
                       : ds__law_check_moments(&ds__law_exponential, d, field, msg, len, "mean");
}

/* 1 - (1 + y) e^-y for y >= 0, by its series sum_{n >= 2} (-1)^n (n - 1) y^n / n! below 1/2
 * (the closed form cancels there). */
static double one_minus_1py_emy(double y) {
    if (y >= 0.5)
        return -expm1(-y) - y * exp(-y);
    double term = y, s = 0.0;
    for (int n = 2; n < 30; n++) {
        term *= -y / n; /* (-1)^(n-1) y^n / n! */
        double add = -(n - 1) * term;
        s += add;
        if (fabs(add) <= 1e-17 * s)
            break;
    }
    return s;
}

/* On x = tau - shift in [a, b): mass e^(-a/m) (1 - e^(-(b-a)/m)); int x rho = a mass +
 * m e^(-a/m) (1 - (1 + y) e^-y) with y = (b - a)/m, formed without cancellation. */
static void ex_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    double a = fmax(c - d->shift, 0.0), b = e - d->shift, mu = d->mean;
    if (!(b > a)) {
        *mass = *m1 = 0.0;
        return;
    }
    double ea = exp(-a / mu), y = (b - a) / mu;
    *mass = isinf(y) ? ea : -ea * expm1(-y);
    double mx = a * *mass + mu * ea * (isinf(y) ? 1.0 : one_minus_1py_emy(y));
    *m1 = d->shift * *mass + mx;
}

static double ex_bound(const ds_delay_dist *d, double draws) {
    return ds__law_tail_bound(&ds__law_exponential, d, draws);
}

const ds__law ds__law_exponential = {ex_pdf,          ex_cdf,   ex_quantile, ex_mean,
                                     ex_variance,     ex_check, ex_cell,     ex_bound,
                                     ex_quantile_run, NULL,     NULL};
