/*
 * test_laplace.c - the exact Laplace transform of the delay densities (laplace.c) against an
 * adaptive Gauss-Kronrod quadrature of the density written here, L(0) = 1, L'(0) = -E[tau], the
 * derivative against finite differences, and the paper's approximation against a derived bound.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>

/* ---------------------------------------------------------------- adaptive G7-K15 quadrature */

static const double xk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double wk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct {
    const ds_delay_dist *d;
    double _Complex lambda;
} integrand;

static double _Complex f_eval(const integrand *g, double t) {
    return ds_delay_dist_pdf(g->d, t) * cexp(-g->lambda * t);
}

/* Kronrod estimate over [a, b], the Gauss-Kronrod difference as its error, and int |f|. */
static double _Complex gk15(const integrand *g, double a, double b, double *err, double *absint) {
    double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double _Complex fc = f_eval(g, c), k = wk[7] * fc, gs = wg[3] * fc;
    double ab = wk[7] * cabs(fc);
    for (int j = 0; j < 7; j++) {
        double _Complex f1 = f_eval(g, c - h * xk[j]), f2 = f_eval(g, c + h * xk[j]);
        k += wk[j] * (f1 + f2);
        ab += wk[j] * (cabs(f1) + cabs(f2));
        if (j % 2 == 1)
            gs += wg[j / 2] * (f1 + f2);
    }
    *err = cabs((k - gs) * h);
    *absint = ab * h;
    return k * h;
}

/* Bisects until each piece's error estimate is below tol * (its share of the length). */
static double _Complex adapt(const integrand *g, double a, double b, double tol, int depth,
                             double *absint) {
    double err, ab;
    double _Complex v = gk15(g, a, b, &err, &ab);
    /* The error estimate cannot fall below the rounding of the sum itself (1e-16 and, with
     * cancellation in oscillating pieces, more), so a floor of 1e-13 of it (summing to 1e-13 of int
     * |f|, ten times below the test tolerance) also ends the bisection. */
    if (err <= tol || err <= 1e-13 * ab || depth >= 40) {
        *absint += ab;
        return v;
    }
    double m = 0.5 * (a + b);
    return adapt(g, a, m, 0.5 * tol, depth + 1, absint) +
           adapt(g, m, b, 0.5 * tol, depth + 1, absint);
}

static double _Complex quad_laplace(const ds_delay_dist *d, double _Complex lambda,
                                    double *absint) {
    integrand g = {d, lambda};
    /* Beyond 40 sigma the density is below exp(-800) relative to its peak: nothing to add. */
    double hi = fmin(d->upper, d->mu + 40.0 * d->sigma);
    double lo = fmax(d->lower, d->mu - 40.0 * d->sigma);
    /* Start from 64 pieces so that |Im lambda| = 100 (about 100 periods over the support) is
     * resolved before the first error estimate is trusted. */
    double _Complex s = 0.0;
    *absint = 0.0;
    double scale = 0.0;
    for (int k = 0; k < 64; k++) {
        double e, ab;
        gk15(&g, lo + (hi - lo) * k / 64.0, lo + (hi - lo) * (k + 1) / 64.0, &e, &ab);
        scale += ab;
    }
    for (int k = 0; k < 64; k++)
        s += adapt(&g, lo + (hi - lo) * k / 64.0, lo + (hi - lo) * (k + 1) / 64.0,
                   1e-14 * scale / 64.0, 0, absint);
    return s;
}

/* ---------------------------------------------------------------- cases */

typedef struct {
    const char *name;
    ds_delay_dist d;
} dist_case;

/* A list of cases, each a few lines against its oracle, in the order the header documents them:
 * long as a whole, not split because each case reads alone. */
int main(void) {
    const dist_case dists[] = {
        {"mu2_s0.2", TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.2, 0.0, INFINITY)},
        {"mu2_s0.6", TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.6, 0.0, INFINITY)},
        {"mu0.3_s0.6 (cut near the peak)", TU_DIST(DS_DELAY_TRUNC_GAUSS, 0.3, 0.6, 0.0, INFINITY)},
        {"mu1_s1.5", TU_DIST(DS_DELAY_TRUNC_GAUSS, 1.0, 1.5, 0.0, INFINITY)},
        {"two-sided [4.9, 5.05]", TU_DIST(DS_DELAY_TRUNC_GAUSS, 5.0, 0.1, 4.9, 5.05)},
        {"far upper tail [1, inf) of N(0, 0.1)",
         TU_DIST(DS_DELAY_TRUNC_GAUSS, 0.0, 0.1, 1.0, INFINITY)},
        {"far lower tail [0, 0.5] of N(3, 0.1)", TU_DIST(DS_DELAY_TRUNC_GAUSS, 3.0, 0.1, 0.0, 0.5)},
    };
    const double res[] = {-1.0, 0.0, 0.7, 3.0};
    const double ims[] = {0.0, 1.0, -7.5, 30.0, 100.0, -100.0};
    char name[160];

    for (size_t c = 0; c < sizeof dists / sizeof dists[0]; c++) {
        const ds_delay_dist *d = &dists[c].d;
        /* The exact transform and the quadrature agree to the quadrature's tolerance (1e-14 of
         * int |f|) plus libcerf's relative accuracy (a few 1e-14, Faddeeva package) times the
         * size of the pieces, each bounded by int |f| (see laplace.c): 1e-12 * int |f| leaves
         * a factor of 10 for rounding in the sums. */
        double worst = 0.0;
        int ok = 1;
        for (size_t i = 0; i < sizeof res / sizeof res[0]; i++)
            for (size_t j = 0; j < sizeof ims / sizeof ims[0]; j++) {
                double _Complex lam = res[i] + I * ims[j];
                double absint;
                double _Complex q = quad_laplace(d, lam, &absint);
                double _Complex l = ds_delay_dist_laplace(d, lam);
                double e = cabs(l - q) / absint;
                if (!(e <= 1e-12)) {
                    ok = 0;
                    printf("  %s at %g%+gi: exact %.16g%+.16gi quad %.16g%+.16gi rel %.3g\n",
                           dists[c].name, res[i], ims[j], creal(l), cimag(l), creal(q), cimag(q),
                           e);
                }
                if (e > worst || isnan(e))
                    worst = isnan(e) ? INFINITY : e;
            }
        snprintf(name, sizeof name, "transform vs quadrature, %s", dists[c].name);
        tu_check(ok, name, "worst relative error %.3g > 1e-12", worst);

        double _Complex l0, dl0;
        ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, 0.0, &l0, &dl0);
        double mean = ds_delay_dist_mean(d);
        snprintf(name, sizeof name, "L(0) = 1, %s", dists[c].name);
        tu_check(cabs(l0 - 1.0) <= 4e-16, name, "L(0) - 1 = %.3g", cabs(l0 - 1.0));
        /* Both sides are sums of a few O(mean) terms: 1e-13 relative. */
        snprintf(name, sizeof name, "L'(0) = -E[tau], %s", dists[c].name);
        tu_check(cabs(dl0 + mean) <= 1e-13 * (mean + d->sigma), name, "L'(0) = %.17g, mean %.17g",
                 creal(dl0), mean);

        /* Central differences: truncation error h^2 |L'''| / 6 with |L'''| <= E[tau^3] e^{..},
         * rounding 1e-16 / h; h = 1e-4 gives about 1e-8 relative, so 1e-6 is safe. */
        double m3 = 0.0;
        {
            double s = d->sigma, t = d->upper < INFINITY ? d->upper : d->mu + 8.0 * s;
            m3 = t * t * t;
        }
        double worst_d = 0.0;
        for (size_t i = 0; i < 3; i++) {
            double _Complex lam = res[i] + I * ims[i + 1], dl, lp, lm;
            double h = 1e-4;
            ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lam, NULL, &dl);
            lp = ds_delay_dist_laplace(d, lam + h);
            lm = ds_delay_dist_laplace(d, lam - h);
            double absint;
            quad_laplace(d, lam, &absint);
            double e = cabs((lp - lm) / (2 * h) - dl) / ((1.0 + m3) * absint);
            if (e > worst_d || isnan(e))
                worst_d = isnan(e) ? INFINITY : e;
        }
        snprintf(name, sizeof name, "L' vs central difference, %s", dists[c].name);
        tu_check(worst_d <= 1e-6, name, "worst scaled error %.3g", worst_d);
    }

    /* Far from the origin nothing overflows or turns NaN. */
    {
        ds_delay_dist d = TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 1.0, 0.0, INFINITY);
        int ok = 1;
        for (double y = 50.0; y <= 1e4; y *= 2.0) {
            double _Complex l = ds_delay_dist_laplace(&d, 0.5 + I * y);
            /* The cut at 0 dominates: |L| ~ rho(0) / |lambda|, far above exp(-y^2/2). */
            double expect = ds_delay_dist_pdf(&d, 0.0) / y;
            ok &= isfinite(creal(l)) && isfinite(cimag(l)) && cabs(l) > 0.5 * expect &&
                  cabs(l) < 2.0 * expect;
        }
        tu_check(ok, "large |Im lambda|: finite, |L| ~ rho(0)/|lambda|", "overflow or loss");
    }

    /* Fixed delay: exp(-lambda mu) for both kinds. */
    {
        ds_delay_dist d = TU_DIST(DS_DELAY_FIXED, 2.0, 0.0, 0.0, INFINITY);
        double _Complex lam = 0.3 + 4.0 * I;
        double _Complex e = cexp(-lam * 2.0);
        tu_check(cabs(ds_delay_dist_laplace(&d, lam) - e) <= 1e-16 &&
                     cabs(ds_delay_dist_laplace_approx(&d, lam) - e) <= 1e-16,
                 "fixed delay: exp(-lambda mu)", "mismatch");
    }

    /* The approximation extends the Gaussian to the whole line; with p = Phi(-mu/sigma) the
     * missing mass, |L_trunc - L_full| = |L_full (1 - Z) - T| / Z <= 2 p / (1 - p) on the
     * imaginary axis (|T| <= p there). The bound must hold and fall as mu/sigma grows. */
    {
        const double ratios[] = {0.5, 1.0, 2.0, 3.0, 5.0, 8.0};
        double prev = INFINITY;
        for (size_t r = 0; r < sizeof ratios / sizeof ratios[0]; r++) {
            ds_delay_dist d = TU_DIST(DS_DELAY_TRUNC_GAUSS, ratios[r], 1.0, 0.0, INFINITY);
            double p = 0.5 * erfc(ratios[r] / sqrt(2.0)), bound = 2.0 * p / (1.0 - p);
            double worst = 0.0;
            for (double w = 0.0; w <= 6.0; w += 0.05) {
                double _Complex e = ds_delay_dist_laplace(&d, I * w);
                double _Complex ap = ds_delay_dist_laplace_approx(&d, I * w);
                worst = fmax(worst, cabs(e - ap));
            }
            snprintf(name, sizeof name, "approximation error at tau0/tau1 = %g within 2p/(1-p)",
                     ratios[r]);
            tu_check(worst <= bound * (1.0 + 1e-9) + 1e-15 && worst < prev, name,
                     "max |L - L_approx| = %.3g, bound %.3g, previous %.3g", worst, bound, prev);
            prev = worst;
        }
    }

    /* Invalid input: a delay matrix has no density, sigma < 0 is rejected. */
    {
        ds_delay_dist m = TU_DIST(DS_DELAY_MATRIX, 2.0, 0.0, 0.0, INFINITY);
        ds_delay_dist neg = TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, -0.1, 0.0, INFINITY);
        double _Complex l;
        tu_check(ds_delay_dist_laplace_eval(&m, DS_LAPLACE_EXACT, 1.0, &l, NULL) ==
                         DS_ERR_INVALID &&
                     ds_delay_dist_laplace_eval(&neg, DS_LAPLACE_EXACT, 1.0, &l, NULL) ==
                         DS_ERR_INVALID &&
                     isnan(creal(ds_delay_dist_laplace(&m, 1.0))),
                 "invalid distributions rejected", "accepted");
        ds_delay_dist ok = ds_delay_dist_default();
        tu_check(ds_char_eq_eval(&ok, DS_LAPLACE_EXACT, NAN, 1.0, &l, NULL) == DS_ERR_INVALID,
                 "non-finite coupling rejected", "accepted");
    }

    /* D(0) = 0 (translation invariance) and D'(0) = a E[tau] - 1. */
    {
        ds_delay_dist d = TU_DIST(DS_DELAY_TRUNC_GAUSS, 1.2, 0.5, 0.0, INFINITY);
        double _Complex D, dD;
        ds_char_eq_eval(&d, DS_LAPLACE_EXACT, 1.7, 0.0, &D, &dD);
        double m = ds_delay_dist_mean(&d);
        tu_check(cabs(D) <= 1e-15 && cabs(dD - (1.7 * m - 1.0)) <= 1e-13, "D(0) = 0, D'(0) = aE-1",
                 "D(0) = %.3g, D'(0) = %.17g vs %.17g", cabs(D), creal(dD), 1.7 * m - 1.0);
    }
    return tu_finish();
}
