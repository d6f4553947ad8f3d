/*
 * law_gamma.c - the shifted gamma law tau = shift + scale X, X ~ Gamma(shape, 1), and the
 * regularised incomplete gamma functions P(a, x), Q(a, x) it needs (written here: the power
 * series of P, the continued fraction of Q, and a prefactor x^a e^-x / Gamma(a + 1) that keeps
 * its relative precision for large a through the Stirling remainder).
 *
 * The quantile is Newton's method on log P(a, e^y) = log u (u <= 1/2) or on
 * log Q(a, e^y) = log(1 - u) (u > 1/2) in y = log x. The log-gamma variable has a log-concave
 * density, so log P is concave and -log Q convex in y: Newton's iterates approach the root
 * monotonically after at most one step from any start, and each side keeps the relative precision
 * of its own tail (u = 1e-300 or 1 - u = 1e-16 alike).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

#include <math.h>

#define SQRT_2PI 2.50662827463100050242

/* ln Gamma(a + 1) - [(a + 1/2) ln a - a + ln sqrt(2 pi)] for a >= 10, by the Stirling series
 * (the next term is below 3e-17 there). */
static double stirlerr(double a) {
    double r = 1.0 / a, r2 = r * r;
    return r *
           (1.0 / 12 -
            r2 * (1.0 / 360 - r2 * (1.0 / 1260 -
                                    r2 * (1.0 / 1680 -
                                          r2 * (1.0 / 1188 -
                                                r2 * (691.0 / 360360 -
                                                      r2 * (1.0 / 156 - r2 * 3617.0 / 122400)))))));
}

/* t - log(1 + t) for t = (x - a) / a > -1, given x / a as well: log(x / a) away from 0 (not
 * log1p(t), whose argument near -1 carries t's rounding times 1 / (1 + t)); the series in
 * r = t / (2 + t) for |t| < 1/2, where log(1 + t) = 2 atanh r and t - 2 r = r t, so nothing
 * cancels. */
static double log1pmx_neg(double t, double ratio) {
    if (fabs(t) >= 0.5)
        return t - log(ratio);
    double r = t / (2.0 + t), r2 = r * r, p = r * r2, s = 0.0;
    for (int k = 3; k < 80; k += 2) {
        double add = p / k;
        s += add;
        if (fabs(add) <= 1e-17 * fabs(s))
            break;
        p *= r2;
    }
    return r * t - 2.0 * s;
}

double ds__gamma_dfactor(double a, double x) {
    if (!(x > 0.0))
        return 0.0;
    if (a < 10.0)
        return exp(a * log(x) - x - lgamma(a + 1.0));
    double t = (x - a) / a;
    return exp(-a * log1pmx_neg(t, x / a) - stirlerr(a)) / (SQRT_2PI * sqrt(a));
}

/* P(a, x) = D sum_{n >= 0} x^n / ((a + 1) ... (a + n)), D the prefactor; for x < a + 1 the
 * ratio of terms is below 1 from the start. */
static double gamma_p_series(double a, double x) {
    double term = 1.0, sum = 1.0;
    for (int n = 1; n < 1000000; n++) {
        term *= x / (a + n);
        sum += term;
        if (term <= 1e-17 * sum)
            break;
    }
    return ds__gamma_dfactor(a, x) * sum;
}

/* Q(a, x) = (x^a e^-x / Gamma(a)) / (x + 1 - a - 1 (1 - a) / (x + 3 - a - 2 (2 - a) / ...)),
 * evaluated forwards by the modified Lentz method; converges fast for x >= a + 1. */
static double gamma_q_fraction(double a, double x) {
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, dd = 1.0 / b, h = dd;
    for (int i = 1; i < 100000; i++) {
        double an = -i * (i - a);
        b += 2.0;
        dd = an * dd + b;
        if (fabs(dd) < tiny)
            dd = tiny;
        c = b + an / c;
        if (fabs(c) < tiny)
            c = tiny;
        dd = 1.0 / dd;
        double del = dd * c;
        h *= del;
        if (fabs(del - 1.0) <= 1e-16)
            break;
    }
    return a * ds__gamma_dfactor(a, x) * h;
}

void ds__gamma_pq(double a, double x, double *p, double *q) {
    if (!(x > 0.0)) {
        *p = 0.0;
        *q = 1.0;
    } else if (isinf(x)) {
        *p = 1.0;
        *q = 0.0;
    } else if (x < a + 1.0) {
        *p = gamma_p_series(a, x);
        *q = 1.0 - *p;
    } else {
        *q = gamma_q_fraction(a, x);
        *p = 1.0 - *q;
    }
}

static double ga_pdf(const ds_delay_dist *d, double t) {
    double x = (t - d->shift) / d->scale, k = d->shape;
    if (x < 0.0)
        return 0.0;
    if (x == 0.0)
        return k < 1.0 ? INFINITY : k == 1.0 ? 1.0 / d->scale : 0.0;
    /* x^(k-1) e^-x / Gamma(k) = k D(k, x) / x */
    return k * ds__gamma_dfactor(k, x) / (x * d->scale);
}

static double ga_cdf(const ds_delay_dist *d, double t) {
    double p, q;
    ds__gamma_pq(d->shape, (t - d->shift) / d->scale, &p, &q);
    return p;
}

/* Newton in y = log x on the concave log P(e^y) - log u (lower) or on the convex
 * log(1 - u) - log Q(e^y) (upper); both derivatives are k D(k, x) / P or / Q. */
static double gamma_std_side(double k, double s, int upper) {
    double target = log(s); /* log u or log(1 - u) */
    /* Start: Wilson-Hilferty where its cube is positive, else the leading terms of the tails. */
    double z = upper ? ds__norm_isf(s) : -ds__norm_isf(s);
    double c = 1.0 - 1.0 / (9.0 * k) + z / (3.0 * sqrt(k)), x;
    if (c > 0.05)
        x = k * c * c * c;
    else if (!upper)
        x = exp((target + lgamma(k + 1.0)) / k);
    else
        x = fmax(1.0, k - target);
    double y = log(x);
    for (int it = 0; it < 200; it++) {
        x = exp(y);
        double p, q;
        ds__gamma_pq(k, x, &p, &q);
        double side = upper ? q : p, dens = k * ds__gamma_dfactor(k, x);
        /* g increases with y; its root is the quantile (log(0) = -inf points the right way). */
        double g = upper ? target - log(q) : log(p) - target;
        if (!(side > 0.0) || !(dens > 0.0) || !isfinite(g)) {
            /* Underflow far outside the bulk: walk back towards it. */
            y += g > 0.0 ? -1.0 : 1.0;
            continue;
        }
        double step = g / (dens / side);
        if (!isfinite(step))
            break;
        y -= step;
        if (fabs(step) <= 4e-16 * fmax(1.0, fabs(y)))
            break;
    }
    return exp(y);
}

/* The standard quantile of u from the nearer tail (1 - u exact for u > 1/2). */
static double gamma_std_quantile(double k, double u) {
    int upper = u > 0.5;
    return gamma_std_side(k, upper ? 1.0 - u : u, upper);
}

static double ga_quantile(const ds_delay_dist *d, double u) {
    return d->shift + d->scale * gamma_std_quantile(d->shape, u);
}

/* The draws: the interpolated standard quantile (law_qtab.c), keyed by the shape alone. */
static double ga_table_fn(const ds_delay_dist *d, double s, int upper) {
    return gamma_std_side(d->shape, s, upper);
}

static double ga_draw(const ds_delay_dist *d, double u) {
    const ds__qtab *t = ds__qtab_acquire(ga_table_fn, d, &d->shape, 1);
    double v = t ? ds__qtab_draw(t, u, d->shift, d->scale, ga_quantile, d) : ga_quantile(d, u);
    ds__qtab_release(t);
    return v;
}

static void ga_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    const ds__qtab *t = ds__qtab_acquire(ga_table_fn, d, &d->shape, 1);
    if (t) {
        ds__qtab_row(t, x, n, d->shift, d->scale, ga_quantile, d);
    } else {
        for (size_t k = 0; k < n; k++)
            x[k] = ga_quantile(d, x[k]);
    }
    ds__qtab_release(t);
}

static double ga_mean(const ds_delay_dist *d) {
    return d->shift + d->shape * d->scale;
}

static double ga_variance(const ds_delay_dist *d) {
    return d->shape * d->scale * d->scale;
}

static ds_status ga_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->shape) || !(d->shape > 0.0))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "shape: must be finite and > 0, got %g", d->shape);
    if (d->shape > 1e6)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "shape: at most 1e6 (a gamma law that narrow is a Gaussian), got %g",
                            d->shape);
    if (!isfinite(d->scale) || !(d->scale > 0.0))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "scale: must be finite and > 0, got %g", d->scale);
    if (!isfinite(d->shift) || d->shift < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "shift: must be finite and >= 0, got %g", d->shift);
    return ds__law_check_moments(&ds__law_gamma, d, field, msg, len, "scale");
}

/* P(k, b) - P(k, a) for a <= b, differenced in the tail where it keeps its digits. */
static double gamma_mass(double k, double a, double b) {
    double pa, qa, pb, qb;
    ds__gamma_pq(k, a, &pa, &qa);
    ds__gamma_pq(k, b, &pb, &qb);
    return a >= k ? qa - qb : pb - pa;
}

/* x rho_k(x) = k scale rho_{k+1}(x): the first moment is the next shape's mass. */
static void ga_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    double a = fmax((c - d->shift) / d->scale, 0.0), b = (e - d->shift) / d->scale;
    if (!(b > a)) {
        *mass = *m1 = 0.0;
        return;
    }
    *mass = gamma_mass(d->shape, a, b);
    *m1 = d->shift * *mass + d->shape * d->scale * gamma_mass(d->shape + 1.0, a, b);
}

static double ga_bound(const ds_delay_dist *d, double draws) {
    return ds__law_tail_bound(&ds__law_gamma, d, draws);
}

const ds__law ds__law_gamma = {ga_pdf,  ga_cdf,   ga_quantile,     ga_mean, ga_variance, ga_check,
                               ga_cell, ga_bound, ga_quantile_run, ga_draw, NULL};
