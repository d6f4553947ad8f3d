/*
 * distribution.c - the delay laws' public functions (moments, density, distribution function,
 * quantile, checks) and the per-pair sampling, through the table of every law's functions
 * (laws.h: law_registry.c, the fixed delay and the paper's truncated Gaussian in law_gauss.c,
 * the others in law_*.c).
 *
 * Sampling is by inversion (one uniform per pair), so tau_ij is a smooth, monotone function of a
 * single counter-based draw and is exact in the far tails; the mixture's is by composition with
 * that one uniform (law_mixture.c: a component's inversion at a rescaled u, not monotone in u).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "laws.h"

#include <math.h>
#include <stdio.h>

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

/* A point mass: its samples need no draw. */
static int degenerate(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_FIXED || (d->kind == DS_DELAY_TRUNC_GAUSS && d->sigma == 0.0);
}

ds_status ds_delay_dist_check(const ds_delay_dist *d) {
    if (!d)
        return DS_ERR_INVALID;
    if (d->kind == DS_DELAY_MATRIX)
        return DS_OK;
    const ds__law *L = ds__law_of(d->kind);
    ds_param_id field;
    return L ? L->check(d, &field, NULL, 0) : DS_ERR_INVALID;
}

/* The table of d's law; NULL for the matrix (whose functions are NaN) and unknown kinds. */
#define LAW(d) ds__law_of((d)->kind)

/* A delay draw at the pair's uniform u: the law's draw (its interpolated quantile) where it has
 * one, else its quantile; the rows (quantile_run) give the same bits. */
static double draw_at(const ds_delay_dist *d, double u) {
    const ds__law *law = LAW(d);
    if (!law || !(u > 0.0 && u < 1.0))
        return NAN;
    return law->draw ? law->draw(d, u) : law->quantile(d, u);
}

double ds__delay_draw(const ds_delay_dist *d, double u) {
    return draw_at(d, u);
}

double ds__delay_draw_max(const ds_delay_dist *d) {
    const ds__law *law = LAW(d);
    if (!law)
        return NAN;
    const double u = 1.0 - 0x1p-53, q = law->quantile(d, u);
    return law->draw_max ? fmax(q, law->draw_max(d)) : law->draw ? fmax(q, law->draw(d, u)) : q;
}

double ds_delay_dist_mean(const ds_delay_dist *d) {
    return LAW(d) ? LAW(d)->mean(d) : NAN;
}

double ds_delay_dist_variance(const ds_delay_dist *d) {
    return LAW(d) ? LAW(d)->variance(d) : NAN;
}

double ds_delay_dist_pdf(const ds_delay_dist *d, double tau) {
    return LAW(d) ? LAW(d)->pdf(d, tau) : NAN;
}

double ds_delay_dist_cdf(const ds_delay_dist *d, double tau) {
    return LAW(d) ? LAW(d)->cdf(d, tau) : NAN;
}

double ds_delay_dist_quantile(const ds_delay_dist *d, double u) {
    if (!LAW(d) || !(u > 0.0 && u < 1.0))
        return NAN;
    return LAW(d)->quantile(d, u);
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
    return draw_at(d, u[0]);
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
    if (d->kind == DS_DELAY_MATRIX)
        return DS_OK;
    if (LAW(d))
        return LAW(d)->check(d, field, msg, len);
    return ds__law_fail(field, msg, len, DS_PARAM_DELAY_KIND, "unknown delay law kind %g",
                        (double)d->kind);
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
    return draw_at(d, u[0]);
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
    return draw_at(d, u[0]);
}

/* x[k] = the quantile at u = x[k] for k < n, in place (every u in (0, 1), as the draws give). */
static void quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    const ds__law *law = LAW(d);
    if (law->quantile_run) {
        law->quantile_run(d, x, n);
    } else {
        for (size_t k = 0; k < n; k++)
            x[k] = law->quantile(d, x[k]);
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
    if (!LAW(d) || degenerate(d) || j > UINT32_MAX || i0 + n > UINT32_MAX) {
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
    return LAW(d) ? LAW(d)->upper_bound(d, draws) : NAN;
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
