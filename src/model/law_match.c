/*
 * law_match.c - a delay law of a given kind moved to a given mean and standard deviation, so
 * that laws can be compared at equal first two moments (P(ring) against sigma for several laws,
 * a sweep's mu and sigma axes for any law). Closed forms only; see ds_delay_dist_with_moments in
 * delayswarm.h for what each kind keeps and what it changes.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <math.h>
#include <stdio.h>

#define SQRT3 1.73205080756887729353

static ds_status refuse(ds_param_id *field, char *msg, size_t len, ds_param_id id,
                        const char *why) {
    *field = id;
    if (msg && len)
        snprintf(msg, len, "%s", why);
    return DS_ERR_INVALID;
}

/* The mixture moved and scaled about its untruncated mean m0 and sd s0, weights kept. */
static ds_status match_mixture(ds_delay_dist *d, double mean, double sd, ds_param_id *field,
                               char *msg, size_t len) {
    const double w = d->w, m0 = w * d->mu1 + (1.0 - w) * d->mu2;
    const double v0 = w * (d->sigma1 * d->sigma1 + (d->mu1 - m0) * (d->mu1 - m0)) +
                      (1.0 - w) * (d->sigma2 * d->sigma2 + (d->mu2 - m0) * (d->mu2 - m0));
    if (!(v0 > 0.0))
        return refuse(field, msg, len, DS_PARAM_DELAY_LAW,
                      "a mixture of two equal point masses has no spread to scale");
    const double k = sd / sqrt(v0);
    d->mu1 = mean + (d->mu1 - m0) * k;
    d->mu2 = mean + (d->mu2 - m0) * k;
    d->sigma1 *= k;
    d->sigma2 *= k;
    return DS_OK;
}

/* The laws with a shift: the part above the shift gets mean M = mean - shift and sd. */
static ds_status match_shifted(ds_delay_dist *d, double mean, double sd, ds_param_id *field,
                               char *msg, size_t len) {
    if (d->kind == DS_DELAY_EXPONENTIAL) { /* its sd is its mean: the shift moves instead */
        if (mean - sd < 0.0)
            return refuse(field, msg, len, DS_PARAM_SIGMA,
                          "an exponential law has sd <= mean (its shift would be negative)");
        d->mean = sd;
        d->shift = mean - sd;
        return DS_OK;
    }
    const double M = mean - d->shift;
    if (!(M > 0.0))
        return refuse(field, msg, len, DS_PARAM_MU, "the mean must exceed the law's shift");
    if (d->kind == DS_DELAY_GAMMA) {
        d->shape = (M / sd) * (M / sd);
        d->scale = sd * (sd / M);
    } else { /* log-normal: E = exp(m + s^2/2), Var = E^2 (exp(s^2) - 1) */
        const double s2 = log1p((sd / M) * (sd / M));
        d->s = sqrt(s2);
        d->m = log(M) - 0.5 * s2;
    }
    return DS_OK;
}

ds_status ds_delay_dist_with_moments(const ds_delay_dist *d, double mean, double sd,
                                     ds_delay_dist *out, ds_param_id *field, char *msg,
                                     size_t len) {
    ds_param_id dummy;
    if (!field)
        field = &dummy;
    *field = DS_PARAM_NONE;
    if (msg && len)
        msg[0] = '\0';
    if (!d || !out)
        return refuse(field, msg, len, DS_PARAM_NONE, "no delay law given");
    if (!isfinite(mean) || mean < 0.0)
        return refuse(field, msg, len, DS_PARAM_MU, "the mean delay must be finite and >= 0");
    if (!isfinite(sd) || sd < 0.0)
        return refuse(field, msg, len, DS_PARAM_SIGMA,
                      "the standard deviation must be finite "
                      "and >= 0");
    ds_delay_dist r = *d;
    ds_status st = DS_OK;
    if (d->kind == DS_DELAY_MATRIX || d->kind == DS_DELAY_EMPIRICAL)
        return refuse(field, msg, len, DS_PARAM_DELAY_KIND,
                      "a delay matrix or a measured law has its own mean and spread");
    if (d->kind == DS_DELAY_TRUNC_GAUSS) {
        r.mu = mean; /* its parameters tau_0, tau_1, as the paper's sweeps use them */
        r.sigma = sd;
    } else if (sd == 0.0) {
        r.kind = DS_DELAY_FIXED; /* the common limit of every law */
        r.mu = mean;
    } else if (d->kind == DS_DELAY_FIXED) {
        return refuse(field, msg, len, DS_PARAM_SIGMA, "a fixed delay has no spread");
    } else if (d->kind == DS_DELAY_UNIFORM) {
        if (mean - SQRT3 * sd < 0.0)
            return refuse(field, msg, len, DS_PARAM_SIGMA,
                          "a uniform law with this mean and sd reaches below 0 "
                          "(needs sd <= mean / sqrt 3)");
        r.lo = mean - SQRT3 * sd;
        r.hi = mean + SQRT3 * sd;
    } else if (d->kind == DS_DELAY_MIXTURE) {
        st = match_mixture(&r, mean, sd, field, msg, len);
    } else {
        st = match_shifted(&r, mean, sd, field, msg, len);
    }
    if (st == DS_OK)
        *out = r;
    return st;
}
