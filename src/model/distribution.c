/*
 * distribution.c - the delay distributions: fixed, and the paper's Gaussian truncated to
 * [lower, upper]; exact moments, density, distribution function, quantile and per-pair sampling.
 *
 * Sampling is by inversion (one uniform per pair), so tau_ij is a smooth, monotone function of a
 * single counter-based draw and is exact in the far tails. Tail masses are formed from the upper
 * tail function and the scaled complementary error function (libcerf's erfcx), so a truncation
 * interval far out in one tail keeps full relative precision.
 *
 * Every other law (uniform, gamma, log-normal, exponential, mixture, empirical) has its table of
 * functions in law_*.c (laws.h); the public functions below dispatch to it before touching the
 * Gaussian's code, which stays the paper's bit for bit.
 */
#include "internal.h"
#include "laws.h"

#include <cerf.h>
#include <math.h>
#include <stdio.h>

#define DS_SQRT1_2 0.70710678118654752440
#define DS_SQRT_2_PI 0.79788456080286535588 /* sqrt(2/pi) */

double ds__norm_pdf(double x) {
    return 0.39894228040143267794 * exp(-0.5 * x * x);
}

double ds__norm_sf(double x) {
    return 0.5 * erfc(x * DS_SQRT1_2);
}

double ds__norm_isf(double p) {
    if (!(p > 0.0 && p < 1.0))
        return NAN;
    if (p > 0.5)
        return -ds__norm_isf(1.0 - p);
    /* Starting value: the rational approximation of Abramowitz & Stegun 26.2.23 (|error| <
     * 4.5e-4), then Halley steps on Q(x) - p, which converge cubically to full precision. */
    double t = sqrt(-2.0 * log(p));
    double x = t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                       (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308)));
    for (int it = 0; it < 6; it++) {
        double phi = ds__norm_pdf(x);
        if (phi == 0.0)
            break;
        double e = (ds__norm_sf(x) - p) / phi;
        double step = e / (1.0 - 0.5 * x * e);
        x += step;
        if (fabs(step) <= 1e-16 * (1.0 + fabs(x)))
            break;
    }
    return x;
}

const char *ds_delay_kind_name(ds_delay_kind kind) {
    static const char *const names[DS_DELAY_KIND_COUNT] = {[DS_DELAY_FIXED] = "fixed",
                                                           [DS_DELAY_TRUNC_GAUSS] =
                                                               "truncated_gaussian",
                                                           [DS_DELAY_MATRIX] = "matrix",
                                                           [DS_DELAY_UNIFORM] = "uniform",
                                                           [DS_DELAY_GAMMA] = "gamma",
                                                           [DS_DELAY_LOGNORMAL] = "lognormal",
                                                           [DS_DELAY_EXPONENTIAL] = "exponential",
                                                           [DS_DELAY_MIXTURE] = "mixture",
                                                           [DS_DELAY_EMPIRICAL] = "empirical"};
    return kind >= 0 && kind < DS_DELAY_KIND_COUNT ? names[kind] : "unknown";
}

ds_delay_dist ds_delay_dist_default(void) {
    ds_delay_dist d = {.kind = DS_DELAY_TRUNC_GAUSS,
                       .mu = 2.0,
                       .sigma = 0.0,
                       .lower = 0.0,
                       .upper = INFINITY,
                       .lo = 1.0,
                       .hi = 3.0,
                       .shape = 4.0,
                       .scale = 0.5,
                       .m = 0.69314718055994530942, /* log 2 */
                       .s = 0.25,
                       .mean = 2.0,
                       .shift = 0.0,
                       .w = 0.5,
                       .mu1 = 1.0,
                       .sigma1 = 0.1,
                       .mu2 = 3.0,
                       .sigma2 = 0.1,
                       .samples = NULL,
                       .nsamples = 0};
    return d;
}

static int degenerate(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_FIXED || (d->kind == DS_DELAY_TRUNC_GAUSS && d->sigma == 0.0);
}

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

ds_status ds_delay_dist_check(const ds_delay_dist *d) {
    if (!d)
        return DS_ERR_INVALID;
    switch (d->kind) {
    case DS_DELAY_FIXED:
        return (isfinite(d->mu) && d->mu >= 0.0) ? DS_OK : DS_ERR_INVALID;
    case DS_DELAY_MATRIX:
        return DS_OK;
    case DS_DELAY_TRUNC_GAUSS:
        break;
    default: {
        const ds__law *L = ds__law_table(d->kind);
        ds_param_id field;
        return L ? L->check(d, &field, NULL, 0) : DS_ERR_INVALID;
    }
    }
    if (!isfinite(d->mu) || !isfinite(d->sigma) || d->sigma < 0.0 || !isfinite(d->lower) ||
        d->lower < 0.0 || isnan(d->upper) || d->upper < d->lower)
        return DS_ERR_INVALID;
    if (d->sigma == 0.0)
        return (d->mu >= d->lower && d->mu <= d->upper) ? DS_OK : DS_ERR_INVALID;
    if (!(d->upper > d->lower))
        return DS_ERR_INVALID;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    double z = trunc_mass(al, be, &ra, &rb);
    return (z > 0.0 && isfinite(ra) && isfinite(rb)) ? DS_OK : DS_ERR_INVALID;
}

/* The table of a law other than the fixed delay, the Gaussian and the matrix, else NULL. */
#define OTHER_LAW(d) ds__law_table((d)->kind)

double ds_delay_dist_mean(const ds_delay_dist *d) {
    if (d->kind == DS_DELAY_MATRIX)
        return NAN;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->mean(d);
    if (degenerate(d))
        return d->mu;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    trunc_mass(al, be, &ra, &rb);
    return d->mu + d->sigma * (ra - rb);
}

double ds_delay_dist_variance(const ds_delay_dist *d) {
    if (d->kind == DS_DELAY_MATRIX)
        return NAN;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->variance(d);
    if (degenerate(d))
        return 0.0;
    double al, be, ra, rb;
    std_bounds(d, &al, &be);
    trunc_mass(al, be, &ra, &rb);
    double bterm = isinf(be) ? 0.0 : be * rb;
    double v = 1.0 + al * ra - bterm - (ra - rb) * (ra - rb);
    return d->sigma * d->sigma * (v > 0.0 ? v : 0.0);
}

double ds_delay_dist_pdf(const ds_delay_dist *d, double tau) {
    if (d->kind == DS_DELAY_MATRIX)
        return NAN;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->pdf(d, tau);
    if (degenerate(d))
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

double ds_delay_dist_cdf(const ds_delay_dist *d, double tau) {
    if (d->kind == DS_DELAY_MATRIX)
        return NAN;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->cdf(d, tau);
    if (degenerate(d))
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

/* The truncated Gaussian's quantile split into what depends on the law only (the tail masses at
 * the bounds, formed once per row of draws by ds__delay_row) and what depends on u. */
typedef struct {
    int side; /* 1: the interval in the upper tail, -1: in the lower, 0: around the mean */
    double qa, qb, pa, z;
} gauss_prep;

static void gauss_prepare(const ds_delay_dist *d, gauss_prep *g) {
    double al, be;
    std_bounds(d, &al, &be);
    *g = (gauss_prep){0};
    if (al >= 0.0) {
        g->side = 1;
        g->qa = ds__norm_sf(al);
        g->qb = isinf(be) ? 0.0 : ds__norm_sf(be);
    } else if (be <= 0.0) {
        g->side = -1;
        g->qa = ds__norm_sf(-al);
        g->qb = ds__norm_sf(-be);
    } else {
        g->pa = ds__norm_sf(-al);
        g->z = 1.0 - ds__norm_sf(be) - g->pa;
    }
}

static double gauss_at(const ds_delay_dist *d, const gauss_prep *g, double u) {
    double x;
    if (g->side > 0) {
        x = ds__norm_isf(g->qa - u * (g->qa - g->qb));
    } else if (g->side < 0) {
        x = -ds__norm_isf(g->qa + u * (g->qb - g->qa));
    } else {
        double c = g->pa + u * g->z;
        x = c < 0.5 ? -ds__norm_isf(c) : ds__norm_isf(1.0 - c);
    }
    double tau = d->mu + d->sigma * x;
    if (tau < d->lower)
        tau = d->lower;
    if (tau > d->upper)
        tau = d->upper;
    return tau;
}

double ds_delay_dist_quantile(const ds_delay_dist *d, double u) {
    if (d->kind == DS_DELAY_MATRIX || !(u > 0.0 && u < 1.0))
        return NAN;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->quantile(d, u);
    if (degenerate(d))
        return d->mu;
    gauss_prep g;
    gauss_prepare(d, &g);
    return gauss_at(d, &g, u);
}

double ds_delay_dist_sample_pair(const ds_delay_dist *d, uint64_t seed, size_t i, size_t j) {
    if (d->kind == DS_DELAY_MATRIX || i == j)
        return i == j ? 0.0 : NAN;
    if (degenerate(d))
        return d->mu;
    uint64_t lo = i < j ? i : j, hi = i < j ? j : i;
    uint32_t ctr[4] = {(uint32_t)lo, (uint32_t)(lo >> 32), (uint32_t)hi, (uint32_t)(hi >> 32)};
    double u[2];
    ds__uniform2(seed, DS__TAG_DELAY, ctr, u);
    return ds_delay_dist_quantile(d, u[0]);
}

/* The Gaussian's (and the fixed delay's) parameters, with the field to blame. */
static ds_status check_gauss(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (d->kind == DS_DELAY_FIXED)
        return isfinite(d->mu) && d->mu >= 0.0
                   ? DS_OK
                   : ds__law_fail(field, msg, len, DS_PARAM_MU,
                                  "the delay must be finite and >= 0, got %g", d->mu);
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
    if (ds_delay_dist_check(d) != DS_OK)
        return ds__law_fail(field, msg, len, DS_PARAM_MU,
                            "the truncation interval holds no probability for mu = %g (with "
                            "sigma = 0, mu must lie inside [delay-min, delay-max])",
                            d->mu);
    return DS_OK;
}

ds_status ds_delay_dist_check_field(const ds_delay_dist *d, ds_param_id *field, char *msg,
                                    size_t len) {
    ds_param_id dummy;
    if (!field)
        field = &dummy;
    *field = DS_PARAM_NONE;
    if (msg && len)
        msg[0] = '\0';
    if (!d)
        return ds__law_fail(field, msg, len, DS_PARAM_NONE, "no delay law given%.0f", 0.0);
    switch (d->kind) {
    case DS_DELAY_FIXED:
    case DS_DELAY_TRUNC_GAUSS:
        return check_gauss(d, field, msg, len);
    case DS_DELAY_MATRIX:
        return DS_OK;
    default:
        if (OTHER_LAW(d))
            return OTHER_LAW(d)->check(d, field, msg, len);
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_KIND, "unknown delay law kind %g",
                            (double)d->kind);
    }
}

double ds_delay_dist_sample_directed(const ds_delay_dist *d, uint64_t seed, size_t i, size_t j) {
    if (d->kind == DS_DELAY_MATRIX || i == j)
        return i == j ? 0.0 : NAN;
    if (degenerate(d))
        return d->mu;
    /* Receiver and source in the first two counter words, and the top bit of the last word set:
     * the unordered sampler's last word is max(i, j) >> 32 = 0 (at most 2^32 - 1 agents), so
     * the two never share a counter. */
    uint64_t a = i, b = j;
    uint32_t ctr[4] = {(uint32_t)a, (uint32_t)b, (uint32_t)(a >> 32),
                       (uint32_t)(b >> 32) | 0x80000000u};
    double u[2];
    ds__uniform2(seed, DS__TAG_DELAY, ctr, u);
    return ds_delay_dist_quantile(d, u[0]);
}

double ds_delay_dist_sample_receiver(const ds_delay_dist *d, uint64_t seed, size_t i) {
    if (d->kind == DS_DELAY_MATRIX)
        return NAN;
    if (degenerate(d))
        return d->mu;
    /* The directed sampler's counter of (i, i): it never draws a link from an agent to itself,
     * and the unordered sampler's last word is 0, so no link shares it. */
    uint64_t a = i;
    uint32_t ctr[4] = {(uint32_t)a, (uint32_t)a, (uint32_t)(a >> 32),
                       (uint32_t)(a >> 32) | 0x80000000u};
    double u[2];
    ds__uniform2(seed, DS__TAG_DELAY, ctr, u);
    return ds_delay_dist_quantile(d, u[0]);
}

/* x[k] = the quantile at u = x[k] for k < n, in place (every u in (0, 1), as the draws give). */
static void quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    const ds__law *law = OTHER_LAW(d);
    if (law && law->quantile_run) {
        law->quantile_run(d, x, n);
    } else if (law) {
        for (size_t k = 0; k < n; k++)
            x[k] = law->quantile(d, x[k]);
    } else {
        gauss_prep g;
        gauss_prepare(d, &g);
        for (size_t k = 0; k < n; k++)
            x[k] = gauss_at(d, &g, x[k]);
    }
}

/* Links (i, j) for i in [i0, i0 + n) on one side of j, as runs of counters (the samplers'
 * counters above with the varying index in one word; indices below 2^32, so the high words are
 * 0 or the directed sampler's top bit). */
static void draw_side(const ds_delay_dist *d, uint64_t seed, int directed, int transposed,
                      uint32_t j, uint32_t i0, size_t n, double *tau) {
    uint32_t base[4] = {0}, step[4] = {0};
    if (!directed) { /* (min, 0, max, 0) */
        int above = i0 > j;
        base[0] = above ? j : i0;
        base[2] = above ? i0 : j;
        step[above ? 2 : 0] = 1;
    } else { /* (receiver, source, 0, top bit) */
        base[0] = transposed ? j : i0;
        base[1] = transposed ? i0 : j;
        base[3] = 0x80000000u;
        step[transposed ? 1 : 0] = 1;
    }
    ds__uniform0_run(seed, DS__TAG_DELAY, base, step, n, tau);
    quantile_run(d, tau, n);
}

void ds__delay_row(const ds_delay_dist *d, uint64_t seed, int directed, int transposed, size_t j,
                   size_t i0, size_t n, double *tau) {
    if (d->kind == DS_DELAY_MATRIX || degenerate(d) || j > UINT32_MAX || i0 + n > UINT32_MAX) {
        for (size_t k = 0; k < n; k++) {
            size_t i = i0 + k;
            tau[k] = !directed    ? ds_delay_dist_sample_pair(d, seed, i, j)
                     : transposed ? ds_delay_dist_sample_directed(d, seed, j, i)
                                  : ds_delay_dist_sample_directed(d, seed, i, j);
        }
        return;
    }
    size_t below = j > i0 ? (j - i0 < n ? j - i0 : n) : 0; /* the i < j */
    if (below)
        draw_side(d, seed, directed, transposed, (uint32_t)j, (uint32_t)i0, below, tau);
    if (below < n) {
        size_t at = below;
        if (i0 + at == j)
            tau[at++] = 0.0; /* no link from an agent to itself */
        if (at < n)
            draw_side(d, seed, directed, transposed, (uint32_t)j, (uint32_t)(i0 + at), n - at,
                      tau + at);
    }
}

double ds__delay_upper_bound(const ds_delay_dist *d, double draws) {
    if (degenerate(d))
        return d->mu;
    if (OTHER_LAW(d))
        return OTHER_LAW(d)->upper_bound(d, draws);
    /* The quantile that all draws stay below with probability about 0.999. */
    double u = 1.0 - 1e-3 / (draws > 1.0 ? draws : 1.0);
    return ds_delay_dist_quantile(d, u);
}

/* (Written by the lead for the CLI's print-back; the laws' own code is above.) Two passes: the
 * mean first, then the centred sum of squares, so a large common offset loses no digits. */
ds_status ds_delay_samples_stats(const double *x, size_t n, double out[5]) {
    if (!x || !out || n == 0)
        return DS_ERR_INVALID;
    double sum = 0.0, lo = x[0], hi = x[0];
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(x[k]))
            return DS_ERR_INVALID;
        sum += x[k];
        lo = x[k] < lo ? x[k] : lo;
        hi = x[k] > hi ? x[k] : hi;
    }
    double mean = sum / (double)n, ss = 0.0;
    for (size_t k = 0; k < n; k++)
        ss += (x[k] - mean) * (x[k] - mean);
    out[0] = (double)n;
    out[1] = mean;
    out[2] = n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
    out[3] = lo;
    out[4] = hi;
    return DS_OK;
}
