/*
 * law_gauss.c - the fixed delay and the paper's Gaussian truncated to [lower, upper] (a point
 * mass at mu when sigma = 0) as entries of the law table (laws.h): exact moments, density,
 * distribution function, quantile, check and cells, bit for bit the paper's.
 *
 * Tail masses are formed from the upper tail function and the scaled complementary error function
 * (libcerf's erfcx), so a truncation interval far out in one tail keeps full relative precision.
 * The quantile is split into what depends on the law only (the tail masses at the bounds, formed
 * once per row of draws by quantile_run) and what depends on u: Wichura's AS 241 (ppnd.h, the
 * library's own, no libm) at the law's cdf value of u, measured from the nearer tail, so the
 * scalar quantile and the vectorised rows (ppnd_row.c) give the same bits on every path.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"
#include "ppnd.h"

#include <cerf.h>
#include <math.h>

#define DS_SQRT1_2 0.70710678118654752440
#define DS_SQRT_2_PI 0.79788456080286535588 /* sqrt(2/pi) */

/* ---------------------------------------------------------------- the fixed delay */

static double fx_pdf(const ds_delay_dist *d, double tau) {
    return tau == d->mu ? INFINITY : 0.0;
}

static double fx_cdf(const ds_delay_dist *d, double tau) {
    return tau >= d->mu ? 1.0 : 0.0;
}

static double fx_quantile(const ds_delay_dist *d, double u) {
    (void)u;
    return d->mu;
}

static double fx_mean(const ds_delay_dist *d) {
    return d->mu;
}

static double fx_variance(const ds_delay_dist *d) {
    (void)d;
    return 0.0;
}

static ds_status fx_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    return isfinite(d->mu) && d->mu >= 0.0
               ? DS_OK
               : ds__law_fail(field, msg, len, DS_PARAM_MU,
                              "the delay must be finite and >= 0, got %g", d->mu);
}

/* The point mass counted on [c, e). */
static void fx_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    *mass = c <= d->mu && d->mu < e ? 1.0 : 0.0;
    *m1 = *mass * d->mu;
}

static double fx_bound(const ds_delay_dist *d, double draws) {
    (void)draws;
    return d->mu;
}

static void fx_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    for (size_t k = 0; k < n; k++)
        x[k] = d->mu;
}

const ds__law ds__law_fixed = {fx_pdf,  fx_cdf,   fx_quantile,     fx_mean, fx_variance, fx_check,
                               fx_cell, fx_bound, fx_quantile_run, NULL,    NULL};

/* ---------------------------------------------------------------- the truncated Gaussian */

/* Upper-tail ratios for 0 <= x <= y: q(y)/q(x) with q = Q, formed without underflow. */
static double sf_ratio(double x, double y) {
    if (isinf(y))
        return 0.0;
    return erfcx(y * DS_SQRT1_2) / erfcx(x * DS_SQRT1_2) * exp(-0.5 * (y - x) * (y + x));
}

/*
 * For standardised bounds al < be: mass Z = Phi(be) - Phi(al) (returned) and the ratios
 * ra = phi(al)/Z, rb = phi(be)/Z, accurate when both bounds lie far in one tail.
 */
static double trunc_mass(double al, double be, double *ra, double *rb) {
    if (al >= 0.0 || be <= 0.0) {
        int mirror = be <= 0.0;
        double x = mirror ? -be : al, y = mirror ? -al : be; /* 0 <= x < y */
        double ex = erfcx(x * DS_SQRT1_2);
        double r = sf_ratio(x, y);
        double den = 1.0 - r; /* Z / Q(x) */
        double phix_over_z = DS_SQRT_2_PI / (ex * den);
        double phiy_over_z = isinf(y) ? 0.0 : phix_over_z * exp(-0.5 * (y - x) * (y + x));
        if (mirror) {
            *ra = phiy_over_z;
            *rb = phix_over_z;
        } else {
            *ra = phix_over_z;
            *rb = phiy_over_z;
        }
        return 0.5 * ex * exp(-0.5 * x * x) * den;
    }
    double z = 1.0 - ds__norm_sf(be) - ds__norm_sf(-al);
    *ra = ds__norm_pdf(al) / z;
    *rb = isinf(be) ? 0.0 : ds__norm_pdf(be) / z;
    return z;
}

static void std_bounds(const ds_delay_dist *d, double *al, double *be) {
    *al = (d->lower - d->mu) / d->sigma;
    *be = isinf(d->upper) ? INFINITY : (d->upper - d->mu) / d->sigma;
}

/* Whether the parameters make a law: ds_delay_dist_check's answer. */
static int tg_valid(const ds_delay_dist *d) {
    if (!isfinite(d->mu) || !isfinite(d->sigma) || d->sigma < 0.0 || !isfinite(d->lower) ||
        d->lower < 0.0 || isnan(d->upper) || d->upper < d->lower)
        return 0;
    if (d->sigma == 0.0)
        return d->mu >= d->lower && d->mu <= d->upper;
    if (!(d->upper > d->lower))
        return 0;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    double z = trunc_mass(al, be, &ra, &rb);
    return z > 0.0 && isfinite(ra) && isfinite(rb);
}

static double tg_mean(const ds_delay_dist *d) {
    if (d->sigma == 0.0)
        return d->mu;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    trunc_mass(al, be, &ra, &rb);
    return d->mu + d->sigma * (ra - rb);
}

static double tg_variance(const ds_delay_dist *d) {
    if (d->sigma == 0.0)
        return 0.0;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    trunc_mass(al, be, &ra, &rb);
    double bterm = isinf(be) ? 0.0 : be * rb;
    double v = 1.0 + al * ra - bterm - (ra - rb) * (ra - rb);
    return d->sigma * d->sigma * (v > 0.0 ? v : 0.0);
}

static double tg_pdf(const ds_delay_dist *d, double tau) {
    if (d->sigma == 0.0)
        return tau == d->mu ? INFINITY : 0.0;
    if (tau < d->lower || tau > d->upper)
        return 0.0;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    trunc_mass(al, be, &ra, &rb);
    double x = (tau - d->mu) / d->sigma;
    /* phi(x)/Z = ra * phi(x)/phi(al), formed in the exponent to survive far tails. */
    double f = ra * exp(-0.5 * (x - al) * (x + al)) / d->sigma;
    if (isfinite(f))
        return f;
    /* 0 * inf: al lies so far out (sigma = 1e-3 at mu = 2, lower = 0) that phi(al)/Z underflows
     * while phi(x)/phi(al) overflows, though the mass is in the middle; then Z is not small and
     * the direct form phi(x) / (sigma Z) is accurate. */
    double z = 0.5 * (erfc(-be * DS_SQRT1_2) - erfc(-al * DS_SQRT1_2));
    return z > 0.0 ? 0.5 * DS_SQRT_2_PI * exp(-0.5 * x * x) / (d->sigma * z) : f;
}

static double tg_cdf(const ds_delay_dist *d, double tau) {
    if (d->sigma == 0.0)
        return tau >= d->mu ? 1.0 : 0.0;
    if (tau <= d->lower)
        return 0.0;
    if (tau >= d->upper)
        return 1.0;
    double al, be, ra, rb, sa, sb;
    std_bounds(d, &al, &be);
    double x = (tau - d->mu) / d->sigma;
    double z = trunc_mass(al, be, &ra, &rb);
    double zx = trunc_mass(al, x, &sa, &sb);
    (void)sa;
    (void)sb;
    double c = zx / z;
    return c < 1.0 ? c : 1.0;
}

/* The quantile's part that depends on the law only: the standard normal quantile of u is
 * sgn Phi^-1(a + u b), a + u b the law's cdf value of u measured from the nearer tail. */
typedef struct {
    double a, b, sgn;
} gauss_prep;

static void gauss_prepare(const ds_delay_dist *d, gauss_prep *g) {
    double al, be;
    std_bounds(d, &al, &be);
    if (al >= 0.0) { /* the interval in the upper tail: masses above the bounds */
        double qa = ds__norm_sf(al), qb = isinf(be) ? 0.0 : ds__norm_sf(be);
        *g = (gauss_prep){qa, qb - qa, -1.0};
    } else if (be <= 0.0) { /* in the lower tail: masses below them */
        double qa = ds__norm_sf(-al), qb = ds__norm_sf(-be);
        *g = (gauss_prep){qa, qb - qa, 1.0};
    } else { /* around the mean */
        double pa = ds__norm_sf(-al);
        *g = (gauss_prep){pa, 1.0 - ds__norm_sf(be) - pa, 1.0};
    }
}

void ds__gauss_prep(const ds_delay_dist *d, double g[3]) {
    gauss_prep q;
    gauss_prepare(d, &q);
    g[0] = q.a;
    g[1] = q.b;
    g[2] = q.sgn;
}

static double gauss_clamp(const ds_delay_dist *d, double x) {
    double tau = d->mu + d->sigma * x;
    tau = tau < d->lower ? d->lower : tau;
    return tau > d->upper ? d->upper : tau;
}

static double tg_quantile(const ds_delay_dist *d, double u) {
    if (d->sigma == 0.0)
        return d->mu;
    gauss_prep g;
    gauss_prepare(d, &g);
    return gauss_clamp(d, g.sgn * ds__ppnd(g.a + u * g.b));
}

/* tg_quantile along a run: the same operations per element (ppnd_row.c), so the same bits. */
static void tg_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    if (d->sigma == 0.0) {
        fx_quantile_run(d, x, n);
        return;
    }
    gauss_prep g;
    gauss_prepare(d, &g);
    ds__ppnd_row(x, n, g.a, g.b, g.sgn);
    for (size_t k = 0; k < n; k++)
        x[k] = gauss_clamp(d, x[k]);
}

/* The parameters, with the field to blame. */
static ds_status tg_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->mu))
        return ds__law_fail(field, msg, len, DS_PARAM_MU, "must be finite, got %g", d->mu);
    if (!isfinite(d->sigma) || d->sigma < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_SIGMA, "must be finite and >= 0, got %g",
                            d->sigma);
    if (!isfinite(d->lower) || d->lower < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_MIN, "must be finite and >= 0, got %g",
                            d->lower);
    if (isnan(d->upper) || d->upper < d->lower || (d->sigma > 0.0 && d->upper == d->lower))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_MAX,
                            "the truncation interval is empty (delay-max %g)", d->upper);
    if (!tg_valid(d))
        return ds__law_fail(field, msg, len, DS_PARAM_MU,
                            "the truncation interval holds no probability for mu = %g (with "
                            "sigma = 0, mu must lie inside [delay-min, delay-max])",
                            d->mu);
    return DS_OK;
}

/* The point mass counted on [c, e) (sigma = 0); else the mass and first moment int (tau - mu)
 * rho = sigma^2 (rho(c) - rho(e)) on [c, e] clipped to the truncation. */
static void tg_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    if (d->sigma == 0.0) {
        fx_cell(d, c, e, mass, m1);
        return;
    }
    c = fmax(c, d->lower);
    e = fmin(e, d->upper);
    if (!(e > c)) {
        *mass = *m1 = 0.0;
        return;
    }
    *mass = tg_cdf(d, e) - tg_cdf(d, c);
    *m1 = d->mu * *mass + d->sigma * d->sigma * (tg_pdf(d, c) - tg_pdf(d, e));
}

static double tg_bound(const ds_delay_dist *d, double draws) {
    return d->sigma == 0.0 ? d->mu : ds__law_tail_bound(&ds__law_trunc_gauss, d, draws);
}

const ds__law ds__law_trunc_gauss = {tg_pdf,          tg_cdf,   tg_quantile, tg_mean,
                                     tg_variance,     tg_check, tg_cell,     tg_bound,
                                     tg_quantile_run, NULL,     NULL};
