/*
 * hopf.c - bifurcations of the mean field's stationary state in the (a, mu) plane, mu = tau_0:
 * pitchfork a E[tau] = 1, the Hopf family of the paper's Eq. (hopf), the same family for the
 * exact transform by pseudo-arclength continuation of D(i omega) = 0, the ZFH points, and the
 * global-bifurcation curve a E[tau^2] = 2 where the rotating state's radius diverges.
 *
 * A law other than the truncated Gaussian (and the fixed delay) moves along its shift family,
 * mu = E[tau] (analysis.h). There the shift changes only the phase of L(i omega), so the Hopf
 * equation is solved in closed form at every omega (hopf_law.c): Eq. (hopf) with
 * q = |L(i omega)|^2 and the phase of the centred transform added; the ZFH points are the
 * approximate formula with sigma^2 = Var[tau], exactly; the approximate curves are the paper's
 * formulas with sigma the law's standard deviation (its first two cumulants).
 *
 * This file holds the object (ds_bifurcation_create and its accessors) and the curves sampled
 * from formulas: the pitchfork and global curves and the approximate Hopf family. The points
 * are in hopf_points.c, the curve buffer in hopf_buffer.c, the Gaussian's exact Hopf curves in
 * hopf_exact.c, a shift family's in hopf_law.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "hopf_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- pitchfork and global curves */

static ds_status moment_curves(ds_bifurcation *bf) {
    ds__ptbuf b = {0};
    ds_status st = DS_OK;
    size_t P = bf->p.points;
    for (int kind = 0; kind < 4 && st == DS_OK; kind++) {
        for (size_t k = 1; k <= P && st == DS_OK; k++) {
            /* Quadratic spacing: the pitchfork's a = 1/mu needs resolution at small mu. */
            double u = (double)k / (double)P, mu = bf->p.mu_max * u * u;
            ds_delay_dist d = ds__gauss(mu, bf->p.sigma, bf->p.lower, bf->p.upper);
            double m1 = mu, m2 = mu * mu + bf->p.sigma * bf->p.sigma, a = NAN;
            if (bf->shifted && (kind == 0 || kind == 2)) {
                m2 = mu * mu + bf->var; /* the shift keeps the variance */
            } else if (kind == 0 || kind == 2) {
                if (bf->p.sigma == 0.0)
                    d.kind = DS_DELAY_FIXED;
                if (ds_delay_dist_check(&d) != DS_OK)
                    continue;
                m1 = ds_delay_dist_mean(&d);
                m2 = ds__moment2(&d);
            }
            if (kind < 2)
                a = 1.0 / m1;
            else if (2.0 * m1 < m2) /* a E[tau] < 1 on the curve a E[tau^2] = 2 */
                a = 2.0 / m2;
            ds_curve_kind ck = kind == 0   ? DS_CURVE_PITCHFORK
                               : kind == 1 ? DS_CURVE_PITCHFORK_APPROX
                               : kind == 2 ? DS_CURVE_GLOBAL
                                           : DS_CURVE_GLOBAL_APPROX;
            st = ds__hopf_sample(bf, ck, 0, &b, 0.0, a, mu);
        }
        if (st == DS_OK) {
            ds_curve_kind ck = kind == 0   ? DS_CURVE_PITCHFORK
                               : kind == 1 ? DS_CURVE_PITCHFORK_APPROX
                               : kind == 2 ? DS_CURVE_GLOBAL
                                           : DS_CURVE_GLOBAL_APPROX;
            st = ds__hopf_add_curve(bf, ck, 0, &b);
        }
    }
    free(b.pts);
    return st;
}

static ds_status approx_hopf(ds_bifurcation *bf, int n) {
    double s = bf->p.sigma, wmax = ds_hopf_omega_max(s);
    if (isnan(wmax))
        return DS_OK;
    ds__ptbuf b = {0};
    ds_status st = DS_OK;
    size_t P = bf->p.points;
    if (isinf(wmax)) {
        /* sigma = 0: a = (1 + omega^2)/2 reaches a_max at omega = sqrt(2 a_max - 1). */
        double wt = sqrt(fmax(2.0 * bf->p.a_max - 1.0, 1e-6)) * 1.0001;
        for (size_t k = 1; k <= P && st == DS_OK; k++) {
            double om = wt * (double)k / (double)P, a, mu;
            if (ds_hopf_approx_point(s, om, -1, n, &a, &mu) == DS_OK)
                st = ds__hopf_sample(bf, DS_CURVE_HOPF, n, &b, om, a, mu);
        }
    } else {
        /* Sine spacing concentrates samples at the fold omega_max where the branches meet. */
        for (int br = -1; br <= 1 && st == DS_OK; br += 2) {
            for (size_t k = 1; k <= P && st == DS_OK; k++) {
                size_t kk = br < 0 ? k : P + 1 - k;
                double om = wmax * sin(0.5 * DS_PI * (double)kk / (double)P), a, mu;
                if (kk == P)
                    om = wmax;
                if (ds_hopf_approx_point(s, om, br, n, &a, &mu) == DS_OK)
                    st = ds__hopf_sample(bf, DS_CURVE_HOPF, n, &b, om, a, mu);
            }
        }
    }
    if (st == DS_OK)
        st = ds__hopf_add_curve(bf, DS_CURVE_HOPF, n, &b);
    free(b.pts);
    return st;
}

/* ---------------------------------------------------------------- the object */

ds_bifurcation_params ds_bifurcation_params_default(void) {
    ds_bifurcation_params p = {.sigma = 0.0,
                               .lower = 0.0,
                               .upper = INFINITY,
                               .delay = ds_delay_dist_default(),
                               .n_max = 3,
                               .a_max = 0.0,
                               .mu_max = 8.0,
                               .points = 600,
                               .part_tol = 1e-3,
                               .exact = 1};
    return p;
}

ds_status ds_bifurcation_create(const ds_bifurcation_params *p, ds_bifurcation **out) {
    ds_status st = DS_OK;
    ds_bifurcation *bf = NULL;
    if (!p || !out || !isfinite(p->sigma) || p->sigma < 0.0 || !isfinite(p->lower) ||
        p->lower < 0.0 || isnan(p->upper) || p->upper <= p->lower || p->n_max < 0 ||
        p->n_max > 1000 || !(p->a_max >= 0.0) || !isfinite(p->a_max) || !(p->mu_max > 0.0) ||
        !isfinite(p->mu_max) || p->points < 2 || p->points > 1000000 || !(p->part_tol > 0.0)) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    bf = calloc(1, sizeof *bf);
    if (!bf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    bf->p = *p;
    /* The fixed delay's plane is the Gaussian's at sigma = 0 on [0, inf) (mu the delay). */
    if (p->delay.kind == DS_DELAY_FIXED) {
        bf->p.sigma = 0.0;
        bf->p.lower = 0.0;
        bf->p.upper = INFINITY;
    } else if (p->delay.kind != DS_DELAY_TRUNC_GAUSS) {
        if (p->delay.kind == DS_DELAY_MATRIX || ds_delay_dist_check(&p->delay) != DS_OK) {
            st = DS_ERR_INVALID;
            goto cleanup;
        }
        if (p->delay.kind == DS_DELAY_EMPIRICAL) {
            /* nsamples >= 2: ds_delay_dist_check; the curves outlive the caller's array. */
            if (!(bf->samples = malloc(p->delay.nsamples * sizeof *bf->samples))) {
                st = DS_ERR_NOMEM;
                goto cleanup;
            }
            memcpy(bf->samples, p->delay.samples, p->delay.nsamples * sizeof *bf->samples);
            bf->p.delay.samples = bf->samples;
        }
        bf->shifted = 1;
        bf->var = ds_delay_dist_variance(&p->delay);
        bf->mu_lo = fmax(ds__plane_min_mean(&p->delay), 0.0);
        bf->p.sigma = sqrt(bf->var);
    }
    if (bf->p.a_max == 0.0) {
        ds_zfh z;
        if (bf->p.sigma == 0.0)
            bf->p.a_max = 5.0;
        else if (ds_zfh_approx(bf->p.sigma, &z) == DS_OK)
            bf->p.a_max = 1.15 * z.a[1];
        else
            bf->p.a_max = 10.0;
    }
    st = moment_curves(bf);
    for (int n = 0; n <= p->n_max && st == DS_OK; n++)
        st = approx_hopf(bf, n);
    if (bf->shifted && p->exact && st == DS_OK) {
        st = ds__hopf_law_curves(bf);
        if (st == DS_OK)
            ds__hopf_law_deviation(bf);
    }
    for (int n = 0; n <= p->n_max && st == DS_OK && p->exact && !bf->shifted; n++)
        st = ds__hopf_exact_curves(bf, n);
cleanup:
    if (st != DS_OK) {
        ds_bifurcation_free(bf);
        bf = NULL;
    }
    if (out)
        *out = bf;
    return st;
}

void ds_bifurcation_free(ds_bifurcation *b) {
    if (!b)
        return;
    for (size_t i = 0; i < b->ncurves; i++)
        free(b->curves[i].pts);
    free(b->curves);
    free(b->samples);
    free(b);
}

size_t ds_bifurcation_curve_count(const ds_bifurcation *b) {
    return b ? b->ncurves : 0;
}

const ds_curve *ds_bifurcation_curve(const ds_bifurcation *b, size_t i) {
    return b && i < b->ncurves ? &b->curves[i] : NULL;
}

void ds_bifurcation_box(const ds_bifurcation *b, double *a_max, double *mu_max) {
    *a_max = b->p.a_max;
    *mu_max = b->p.mu_max;
}

void ds_bifurcation_get_params(const ds_bifurcation *b, ds_bifurcation_params *out) {
    *out = b->p;
}

ds_status ds_bifurcation_zfh(const ds_bifurcation *b, ds_zfh *out) {
    if (!b || !out)
        return DS_ERR_INVALID;
    if (b->shifted)
        return ds_zfh_law(&b->p.delay, out);
    return ds_zfh_exact(b->p.sigma, b->p.lower, b->p.upper, out);
}

/* Linear interpolation between neighbouring samples: the error is that of the curve's sampling
 * (ds_bifurcation_params.points), an eighth of the squared spacing times the curvature. */
ds_status ds_bifurcation_crossings(const ds_bifurcation *b, size_t curve, double mu,
                                   ds_curve_point *out, size_t max, size_t *count) {
    const ds_curve *c = ds_bifurcation_curve(b, curve);
    if (!c || !count || !isfinite(mu) || (max && !out))
        return DS_ERR_INVALID;
    *count = 0;
    for (size_t q = 1; q < c->count; q++) {
        const ds_curve_point *p0 = &c->pts[q - 1], *p1 = &c->pts[q];
        double d0 = p0->mu - mu, d1 = p1->mu - mu;
        if (!(d0 <= 0.0 ? d1 > 0.0 : d1 <= 0.0))
            continue; /* no sign change (or a NaN) */
        double t = d0 / (d0 - d1);
        if (*count < max)
            out[*count] = (ds_curve_point){.omega = p0->omega + t * (p1->omega - p0->omega),
                                           .a = p0->a + t * (p1->a - p0->a),
                                           .mu = mu};
        (*count)++;
    }
    return DS_OK;
}
