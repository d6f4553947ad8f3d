/*
 * law_mixture.c - the two-component mixture w N(mu1, sigma1^2) + (1 - w) N(mu2, sigma2^2), each
 * component a Gaussian truncated to [lower, upper] on its own (the truncated-Gaussian functions of
 * law_gauss.c), a component of scale 0 being the point mass at its location.
 *
 * The quantile: with q_k the components' quantiles of u, F(min q_k^-) <= u <= F(max q_k), so the
 * answer lies between them; a point mass whose jump contains u is the answer itself, and otherwise
 * a Newton iteration safeguarded by bisection inside that bracket finds it (F is evaluated from
 * the components' accurate tails, so both tails keep their relative precision). That is
 * ds_delay_dist_quantile's answer (the analysis' quadrature ranges, the switching redraws).
 *
 * The draws (.draw, .quantile_run: the set-up, the regenerated stencils, ds_delay_dist_sample_*)
 * are by composition with the pair's one uniform (laws.h, ds__mix_u): u < w is component 1 at
 * u / w, else component 2 at (u - w) / (1 - w), each the truncated Gaussian's own quantile,
 * vectorised along a row by ds__mix_row (ppnd_row.c) with the same bits as the one-at-a-time draw.
 * The same law, at the cost of a Gaussian draw (the exact quantile's Newton iteration cost 7 us),
 * continuous in each component's parameters for a fixed u, but not monotone in u.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

#include <math.h>

/* The components' functions. */
#define GAUSS (&ds__law_trunc_gauss)

ds_delay_dist ds__mix_component(const ds_delay_dist *d, int k) {
    ds_delay_dist c = {.kind = DS_DELAY_TRUNC_GAUSS,
                       .mu = k == 1 ? d->mu1 : d->mu2,
                       .sigma = k == 1 ? d->sigma1 : d->sigma2,
                       .lower = d->lower,
                       .upper = d->upper};
    return c;
}

/* The components and their weights; a weight-0 component is never evaluated. */
static void parts(const ds_delay_dist *d, ds_delay_dist c[2], double wt[2]) {
    c[0] = ds__mix_component(d, 1);
    c[1] = ds__mix_component(d, 2);
    wt[0] = d->w;
    wt[1] = 1.0 - d->w;
}

static double mix_pdf(const ds_delay_dist *d, double t) {
    ds_delay_dist c[2];
    double wt[2], f = 0.0;
    parts(d, c, wt);
    for (int k = 0; k < 2; k++)
        if (wt[k] > 0.0)
            f += wt[k] * GAUSS->pdf(&c[k], t);
    return f;
}

static double mix_cdf(const ds_delay_dist *d, double t) {
    ds_delay_dist c[2];
    double wt[2], f = 0.0;
    parts(d, c, wt);
    for (int k = 0; k < 2; k++)
        if (wt[k] > 0.0)
            f += wt[k] * GAUSS->cdf(&c[k], t);
    return f < 1.0 ? f : 1.0;
}

/* The smallest x in [a, b] with F(x) >= u, given F(a^-) <= u <= F(b) and no point mass whose
 * jump holds u: Newton from the middle, bisection whenever Newton leaves the bracket. */
static double mix_solve(const ds_delay_dist *d, double u, double a, double b) {
    double x = 0.5 * (a + b);
    for (int it = 0; it < 300; it++) {
        double F = mix_cdf(d, x);
        if (F == u)
            return x;
        if (F > u)
            b = x;
        else
            a = x;
        double f = mix_pdf(d, x), xn = x - (F - u) / f;
        if (!(xn > a && xn < b))
            xn = 0.5 * (a + b);
        double moved = fabs(xn - x);
        x = xn;
        if (moved <= 2e-16 * fabs(x) || b - a <= 2e-16 * fabs(b))
            break;
    }
    return x;
}

static double mix_quantile(const ds_delay_dist *d, double u) {
    ds_delay_dist c[2];
    double wt[2];
    parts(d, c, wt);
    if (wt[1] == 0.0)
        return GAUSS->quantile(&c[0], u);
    if (wt[0] == 0.0)
        return GAUSS->quantile(&c[1], u);
    /* A point mass p is the answer when F(p^-) < u <= F(p). */
    for (int k = 0; k < 2; k++)
        if (c[k].sigma == 0.0) {
            double Fp = mix_cdf(d, c[k].mu);
            if (u <= Fp && u > Fp - wt[k])
                return c[k].mu;
        }
    double q0 = GAUSS->quantile(&c[0], u), q1 = GAUSS->quantile(&c[1], u);
    double a = fmin(q0, q1), b = fmax(q0, q1);
    return a == b ? a : mix_solve(d, u, a, b);
}

/* ds__mix_u's reciprocals 1 / w and 1 / (1 - w); 0 for a weight 0 (never used, no division by
 * zero). */
static void mix_recips(double w, double *rw, double *rom) {
    *rw = w > 0.0 ? 1.0 / w : 0.0;
    *rom = w < 1.0 ? 1.0 / (1.0 - w) : 0.0;
}

/* The draws (laws.h, ds__mix_rows): by composition, each component's own quantile. */
static double mix_draw(const ds_delay_dist *d, double u) {
    int k;
    double rw, rom;
    mix_recips(d->w, &rw, &rom);
    double v = ds__mix_u(u, d->w, rw, rom, &k);
    ds_delay_dist c = ds__mix_component(d, k + 1);
    return GAUSS->quantile(&c, v);
}

static void mix_rows_prep(const ds_delay_dist *d, ds__mix_rows *m) {
    m->w = d->w;
    mix_recips(d->w, &m->rw, &m->rom);
    m->lower = d->lower;
    m->upper = d->upper;
    for (int k = 0; k < 2; k++) {
        ds_delay_dist c = ds__mix_component(d, k + 1);
        double g[3] = {0.5, 0.0, 1.0}; /* a point mass: Phi^-1(1/2) = 0 */
        if (c.sigma > 0.0)
            ds__gauss_prep(&c, g);
        m->a[k] = g[0];
        m->b[k] = g[1];
        m->sgn[k] = g[2];
        m->mu[k] = c.mu;
        m->sigma[k] = c.sigma;
    }
}

static void mix_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    ds__mix_rows m;
    mix_rows_prep(d, &m);
    ds__mix_row(x, n, &m);
}

static double mix_mean(const ds_delay_dist *d) {
    ds_delay_dist c[2];
    double wt[2];
    parts(d, c, wt);
    double m = 0.0;
    for (int k = 0; k < 2; k++)
        if (wt[k] > 0.0)
            m += wt[k] * GAUSS->mean(&c[k]);
    return m;
}

/* w v1 + (1 - w) v2 + w (1 - w) (m1 - m2)^2: no difference of large second moments. */
static double mix_variance(const ds_delay_dist *d) {
    ds_delay_dist c[2];
    double wt[2];
    parts(d, c, wt);
    if (wt[1] == 0.0)
        return GAUSS->variance(&c[0]);
    if (wt[0] == 0.0)
        return GAUSS->variance(&c[1]);
    double dm = GAUSS->mean(&c[0]) - GAUSS->mean(&c[1]);
    return wt[0] * GAUSS->variance(&c[0]) + wt[1] * GAUSS->variance(&c[1]) +
           wt[0] * wt[1] * dm * dm;
}

/* One component's location and scale (keys mu1/sigma1 or mu2/sigma2) and its mass on the
 * truncation interval. */
static ds_status check_component(const ds_delay_dist *d, int k, ds_param_id *field, char *msg,
                                 size_t len) {
    ds_delay_dist c = ds__mix_component(d, k);
    if (!isfinite(c.mu))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW, "mu%d: must be finite, got %g", k,
                            c.mu);
    if (!isfinite(c.sigma) || c.sigma < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "sigma%d: must be finite and >= 0, got %g", k, c.sigma);
    if (c.sigma == 0.0 && !(c.mu >= c.lower && c.mu <= c.upper))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "mu%d: with sigma%d = 0 it must lie inside [delay-min, delay-max] = "
                            "[%g, %g], got %g",
                            k, k, c.lower, c.upper, c.mu);
    if (GAUSS->check(&c, &(ds_param_id){0}, NULL, 0) != DS_OK)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "mu%d: the truncation interval [%g, %g] holds no probability for "
                            "component %d (mu%d = %g, sigma%d = %g)",
                            k, c.lower, c.upper, k, k, c.mu, k, c.sigma);
    return DS_OK;
}

static ds_status mix_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(d->w) || d->w < 0.0 || d->w > 1.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "w: must be finite and in [0, 1], got %g", d->w);
    if (!isfinite(d->lower) || d->lower < 0.0)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_MIN, "must be finite and >= 0, got %g",
                            d->lower);
    int spread = d->sigma1 > 0.0 || d->sigma2 > 0.0;
    if (isnan(d->upper) || d->upper < d->lower || (spread && d->upper == d->lower))
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_MAX,
                            "the truncation interval is empty (delay-max %g)", d->upper);
    for (int k = 1; k <= 2; k++) {
        ds_status st = check_component(d, k, field, msg, len);
        if (st != DS_OK)
            return st;
    }
    return ds__law_check_moments(&ds__law_mixture, d, field, msg, len,
                                 d->sigma1 >= d->sigma2 ? "sigma1" : "sigma2");
}

static void mix_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    ds_delay_dist g[2];
    double wt[2];
    parts(d, g, wt);
    *mass = *m1 = 0.0;
    for (int k = 0; k < 2; k++) {
        if (!(wt[k] > 0.0))
            continue;
        double ms, mo;
        GAUSS->cell(&g[k], c, e, &ms, &mo);
        *mass += wt[k] * ms;
        *m1 += wt[k] * mo;
    }
}

/* Per component: the point itself, or the Gaussian's quantile that the component's share of the
 * draws stays below with probability about 0.999. */
static double mix_bound(const ds_delay_dist *d, double draws) {
    ds_delay_dist g[2];
    double wt[2], hi = 0.0;
    parts(d, g, wt);
    for (int k = 0; k < 2; k++) {
        if (!(wt[k] > 0.0))
            continue;
        double b = g[k].sigma == 0.0 ? g[k].mu
                                     : ds__law_tail_bound(GAUSS, &g[k], fmax(1.0, wt[k] * draws));
        hi = fmax(hi, b);
    }
    return hi;
}

/* The composition's largest draw: each component's quantile at ds__mix_u's largest u' (1 - 2^-53),
 * the one of weight 0 left out. */
static double mix_draw_max(const ds_delay_dist *d) {
    double hi = -INFINITY;
    for (int k = 0; k < 2; k++)
        if (k ? d->w < 1.0 : d->w > 0.0) {
            ds_delay_dist c = ds__mix_component(d, k + 1);
            hi = fmax(hi, GAUSS->quantile(&c, 1.0 - 0x1p-53));
        }
    return hi;
}

const ds__law ds__law_mixture = {mix_pdf,          mix_cdf,   mix_quantile, mix_mean,
                                 mix_variance,     mix_check, mix_cell,     mix_bound,
                                 mix_quantile_run, mix_draw,  mix_draw_max};
