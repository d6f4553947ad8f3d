/*
 * hopf_points.c - the points of the mean field's bifurcations in the (a, mu) plane, mu = tau_0:
 * the curve kinds' names, the ZFH points (the approximate formula, the exact truncated Gaussian,
 * any law's shift family), the approximate Hopf family of the paper's Eq. (hopf) at one omega,
 * the exact Hopf equation D(i omega) = 0 (its residual and Newton's method at fixed omega) and
 * the distance of a point to the approximate curve (the deviation of an exact curve).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "hopf_impl.h"

#include <math.h>
#include <string.h>

const char *ds_curve_kind_name(ds_curve_kind kind) {
    switch (kind) {
    case DS_CURVE_PITCHFORK:
        return "pitchfork";
    case DS_CURVE_PITCHFORK_APPROX:
        return "pitchfork_approx";
    case DS_CURVE_HOPF:
        return "hopf";
    case DS_CURVE_HOPF_EXACT:
        return "hopf_exact";
    case DS_CURVE_GLOBAL:
        return "global";
    case DS_CURVE_GLOBAL_APPROX:
        return "global_approx";
    }
    return "unknown";
}

/* ---------------------------------------------------------------- ZFH points */

ds_status ds_zfh_approx(double sigma, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!isfinite(sigma) || sigma < 0.0)
        return DS_ERR_INVALID;
    if (sigma >= 1.0)
        return DS_ERR_NOT_FOUND;
    if (sigma == 0.0) {
        out->count = 1;
        out->a[0] = 0.5;
        out->mu[0] = 2.0;
        return DS_OK;
    }
    double r = sqrt(1.0 - sigma * sigma);
    out->count = 2;
    /* (1 - r)/sigma^2 rewritten as 1/(1 + r): no cancellation for small sigma. */
    out->a[0] = 1.0 / (1.0 + r);
    out->a[1] = (1.0 + r) / (sigma * sigma);
    out->mu[0] = 1.0 / out->a[0];
    out->mu[1] = 1.0 / out->a[1];
    return DS_OK;
}

/* E[tau^2] - 2 E[tau] at location t0: zero at a ZFH point (with a = 1/E[tau]). */
static double zfh_gap(double t0, double sigma, double lower, double upper) {
    ds_delay_dist d = ds__gauss(t0, sigma, lower, upper);
    if (ds_delay_dist_check(&d) != DS_OK)
        return NAN;
    return ds__moment2(&d) - 2.0 * ds_delay_dist_mean(&d);
}

ds_status ds_zfh_exact(double sigma, double lower, double upper, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!isfinite(sigma) || sigma < 0.0 || !isfinite(lower) || lower < 0.0 || isnan(upper) ||
        upper <= lower)
        return DS_ERR_INVALID;
    if (sigma == 0.0) {
        if (!(2.0 >= lower && 2.0 <= upper))
            return DS_ERR_NOT_FOUND;
        out->count = 1;
        out->a[0] = 0.5;
        out->mu[0] = 2.0;
        return DS_OK;
    }
    /* A scan fine enough that two sign changes never share a cell at the scales of the model
     * (the gap is smooth on the scale sigma), then bisection to full precision. */
    double t_lo = lower - 10.0 * sigma, t_hi = lower + 10.0;
    const int cells = 4000;
    double prev_t = t_lo, prev_g = zfh_gap(t_lo, sigma, lower, upper);
    for (int k = 1; k <= cells && out->count < 2; k++) {
        double t = t_lo + (t_hi - t_lo) * k / cells, g = zfh_gap(t, sigma, lower, upper);
        if (isfinite(prev_g) && isfinite(g) && (prev_g < 0.0) != (g < 0.0)) {
            double x0 = prev_t, x1 = t, g0 = prev_g;
            for (int it = 0; it < 200 && x1 - x0 > 1e-15 * (1.0 + fabs(x1)); it++) {
                double xm = 0.5 * (x0 + x1), gm = zfh_gap(xm, sigma, lower, upper);
                if ((gm < 0.0) == (g0 < 0.0)) {
                    x0 = xm;
                    g0 = gm;
                } else {
                    x1 = xm;
                }
            }
            double tz = 0.5 * (x0 + x1);
            ds_delay_dist d = ds__gauss(tz, sigma, lower, upper);
            out->a[out->count] = 1.0 / ds_delay_dist_mean(&d);
            out->mu[out->count] = tz;
            out->count++;
        }
        prev_t = t;
        prev_g = g;
    }
    if (out->count == 2 && out->a[0] > out->a[1]) {
        double ta = out->a[0], tm = out->mu[0];
        out->a[0] = out->a[1];
        out->mu[0] = out->mu[1];
        out->a[1] = ta;
        out->mu[1] = tm;
    }
    return out->count ? DS_OK : DS_ERR_NOT_FOUND;
}

ds_status ds_zfh_law(const ds_delay_dist *d, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!d || d->kind == DS_DELAY_MATRIX || ds_delay_dist_check(d) != DS_OK)
        return DS_ERR_INVALID;
    if (d->kind == DS_DELAY_FIXED)
        return ds_zfh_exact(0.0, 0.0, INFINITY, out);
    if (d->kind == DS_DELAY_TRUNC_GAUSS)
        return ds_zfh_exact(d->sigma, d->lower, d->upper, out);
    /* a E = 1 and a (E^2 + V) = 2 in the shift family: E = 1 -+ sqrt(1 - V), a = 1 / E; only
     * means the family reaches with delays >= 0 count. */
    double v = ds_delay_dist_variance(d), lo = fmax(ds__plane_min_mean(d), 0.0);
    if (!(v < 1.0))
        return DS_ERR_NOT_FOUND;
    double r = sqrt(1.0 - v), mean[2] = {1.0 + r, v / (1.0 + r)}; /* 1 - r without cancellation */
    for (int k = 0; k < (r > 0.0 ? 2 : 1); k++)
        if (mean[k] >= lo && mean[k] > 0.0) {
            out->mu[out->count] = mean[k];
            out->a[out->count++] = 1.0 / mean[k];
        }
    return out->count ? DS_OK : DS_ERR_NOT_FOUND;
}

/* ---------------------------------------------------------------- the approximate Hopf family */

double ds_hopf_omega_max(double sigma) {
    if (!(sigma >= 0.0) || sigma >= 1.0)
        return NAN;
    if (sigma == 0.0)
        return INFINITY;
    /* f(u) = log(1+u) - s^2 u is concave with f(0) = 0 < f'(0): one positive root. */
    double s2 = sigma * sigma, lo = 0.0, hi = 1.0;
    while (log1p(hi) - s2 * hi > 0.0)
        hi *= 2.0;
    lo = hi / 2.0;
    if (hi == 1.0)
        lo = 0.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
        double m = 0.5 * (lo + hi);
        if (log1p(m) - s2 * m > 0.0)
            lo = m;
        else
            hi = m;
    }
    return sqrt(0.5 * (lo + hi));
}

ds_status ds_hopf_approx_point(double sigma, double omega, int branch, int n, double *a,
                               double *mu) {
    if (!isfinite(sigma) || sigma < 0.0 || !(omega > 0.0) || !isfinite(omega) || n < 0 ||
        (branch != -1 && branch != 1))
        return DS_ERR_INVALID;
    double w2 = omega * omega;
    double em1 = expm1(-sigma * sigma * w2); /* q - 1, q = exp(-sigma^2 omega^2) */
    double disc = w2 + (1.0 + w2) * em1;     /* q (1 + omega^2) - 1 */
    if (disc < 0.0)
        return DS_ERR_NOT_FOUND;
    double r = sqrt(disc), av;
    if (branch < 0) {
        /* omega (omega - r) / (1 - q), rationalised: exact at sigma = 0, no cancellation. */
        av = omega * (1.0 + w2) / (omega + r);
    } else {
        if (em1 == 0.0)
            return DS_ERR_NOT_FOUND;
        av = omega * (omega + r) / (-em1);
    }
    *a = av;
    *mu = (atan2(omega, av - w2) + 2.0 * DS_PI * n) / omega;
    return DS_OK;
}

/* ---------------------------------------------------------------- the exact Hopf equation */

/* F = D(i omega) at (a, mu) and its partials in a, mu, omega. */
int ds__hopf_residual(const ds__hopf_shape *sh, const double x[3], double _Complex *F,
                      double _Complex J[3]) {
    double a = x[0], mu = x[1], om = x[2];
    ds_delay_dist d = ds__gauss(mu, sh->sigma, sh->lower, sh->upper);
    if (sh->sigma == 0.0)
        d.kind = DS_DELAY_FIXED;
    double _Complex lam = I * om, L, dL;
    if (ds_delay_dist_laplace_eval(&d, DS_LAPLACE_EXACT, lam, &L, &dL) != DS_OK)
        return -1;
    *F = a * (1.0 - L) - lam + lam * lam;
    if (J) {
        J[0] = 1.0 - L;
        J[1] = -a * ds__laplace_dmu(&d, lam);
        J[2] = I * (-a * dL - 1.0 + 2.0 * lam);
    }
    if (!isfinite(creal(*F)) || !isfinite(cimag(*F)))
        return -1;
    return 0;
}

double ds__hopf_scale(const double x[3]) {
    return 1.0 + fabs(x[0]) + fabs(x[2]) + x[2] * x[2];
}

ds_status ds_hopf_exact_point(double sigma, double lower, double upper, double omega, double *a,
                              double *mu) {
    if (!isfinite(sigma) || sigma < 0.0 || !(omega > 0.0) || !isfinite(*a) || !isfinite(*mu))
        return DS_ERR_INVALID;
    ds__hopf_shape sh = {sigma, lower, upper};
    double x[3] = {*a, *mu, omega};
    for (int it = 0; it < 60; it++) {
        double _Complex F, J[3];
        if (ds__hopf_residual(&sh, x, &F, J))
            return DS_ERR_NOT_FOUND;
        double m00 = creal(J[0]), m01 = creal(J[1]), m10 = cimag(J[0]), m11 = cimag(J[1]);
        double det = m00 * m11 - m01 * m10;
        if (det == 0.0 || !isfinite(det))
            return DS_ERR_NOT_FOUND;
        double da = -(m11 * creal(F) - m01 * cimag(F)) / det;
        double dm = -(-m10 * creal(F) + m00 * cimag(F)) / det;
        /* Damp steps that would move mu by more than a unit: outside the basin the Gaussian
         * tail terms change by orders of magnitude. */
        double lim = fabs(dm) > 1.0 ? 1.0 / fabs(dm) : 1.0;
        x[0] += lim * da;
        x[1] += lim * dm;
        if (fabs(da) + fabs(dm) < 1e-14 * (1.0 + fabs(x[0]) + fabs(x[1]))) {
            ds__hopf_residual(&sh, x, &F, NULL);
            if (cabs(F) > 1e-10 * ds__hopf_scale(x))
                return DS_ERR_NOT_FOUND;
            *a = x[0];
            *mu = x[1];
            return DS_OK;
        }
    }
    return DS_ERR_NOT_FOUND;
}

/* Relative distance of (a, mu) to the approximate curve n: the analytic curve is minimised over
 * omega near the exact point's omega on both branches (a scan, then golden section), so that
 * neither the sampling of a polyline nor the box clipping enters the deviation. */
static double approx_rel(double sigma, int n, int br, double om, double a, double mu) {
    double aa, mm;
    if (ds_hopf_approx_point(sigma, om, br, n, &aa, &mm) != DS_OK)
        return INFINITY;
    double x = aa / a - 1.0, y = mm / mu - 1.0;
    return sqrt(x * x + y * y);
}

double ds__hopf_approx_distance(double sigma, int n, double om, double a, double mu) {
    double wmax = ds_hopf_omega_max(sigma), best = INFINITY;
    if (isnan(wmax))
        return best;
    double lo = 0.25 * om, hi = fmin(4.0 * om, wmax);
    if (!(hi > lo))
        return best;
    for (int br = -1; br <= 1; br += 2) {
        const int K = 200;
        int kb = -1;
        double db = INFINITY;
        for (int k = 0; k <= K; k++) {
            double w = lo + (hi - lo) * k / K, dv = approx_rel(sigma, n, br, w, a, mu);
            if (dv < db) {
                db = dv;
                kb = k;
            }
        }
        if (kb < 0)
            continue;
        double x0 = lo + (hi - lo) * (kb > 0 ? kb - 1 : 0) / K;
        double x1 = lo + (hi - lo) * (kb < K ? kb + 1 : K) / K;
        const double g = 0.61803398874989484820;
        for (int it = 0; it < 80; it++) {
            double c = x1 - g * (x1 - x0), d = x0 + g * (x1 - x0);
            if (approx_rel(sigma, n, br, c, a, mu) < approx_rel(sigma, n, br, d, a, mu))
                x1 = d;
            else
                x0 = c;
        }
        db = fmin(db, approx_rel(sigma, n, br, 0.5 * (x0 + x1), a, mu));
        best = fmin(best, db);
    }
    return best;
}
