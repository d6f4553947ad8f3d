/*
 * law_plane.c - the (a, mu) plane of a delay law other than the truncated Gaussian: the law's
 * shift family tau -> tau + shift, mu its mean (analysis.h). Used by the stability map, the
 * bifurcation curves and the stability of a shifted law.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"

#include <math.h>

int ds__plane_location(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_TRUNC_GAUSS || d->kind == DS_DELAY_FIXED;
}

double ds__plane_lower_end(const ds_delay_dist *d) {
    switch (d->kind) {
    case DS_DELAY_FIXED:
        return d->mu;
    case DS_DELAY_TRUNC_GAUSS:
        return d->sigma == 0.0 ? d->mu : d->lower;
    case DS_DELAY_UNIFORM:
        return d->lo;
    case DS_DELAY_GAMMA:
    case DS_DELAY_LOGNORMAL:
    case DS_DELAY_EXPONENTIAL:
        return d->shift;
    case DS_DELAY_MIXTURE: {
        /* A component of zero scale is a point mass at its location (inside [lower, upper]). */
        double e1 = d->sigma1 == 0.0 ? d->mu1 : d->lower, e2 = d->sigma2 == 0.0 ? d->mu2 : d->lower;
        return d->w == 1.0 ? e1 : d->w == 0.0 ? e2 : fmin(e1, e2);
    }
    case DS_DELAY_EMPIRICAL: {
        double m = INFINITY;
        for (size_t k = 0; d->samples && k < d->nsamples; k++)
            m = fmin(m, d->samples[k]);
        return m;
    }
    default:
        return NAN;
    }
}

double ds__plane_min_mean(const ds_delay_dist *d) {
    return ds_delay_dist_mean(d) - ds__plane_lower_end(d);
}

ds_status ds__plane_laplace(const ds_delay_dist *d, double shift, double _Complex lambda,
                            double _Complex *L, double _Complex *dL) {
    if (shift == 0.0)
        return ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lambda, L, dL);
    if (!isfinite(shift))
        return DS_ERR_INVALID;
    double _Complex l, dl;
    ds_status st = ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lambda, &l, &dl);
    if (st != DS_OK)
        return st;
    double _Complex e = cexp(-lambda * shift);
    if (L)
        *L = e * l;
    if (dL)
        *dL = e * (dl - shift * l);
    return DS_OK;
}
