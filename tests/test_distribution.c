/*
 * test_distribution.c - the delay distributions against independent oracles: moments against
 * composite Simpson quadrature of the density, cdf(quantile(u)) = u, the normal quantile against
 * its defining equation, sampling statistics, symmetry and the pure-function property of seeds.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>

typedef struct {
    const char *name;
    double mu, sigma, lower, upper;
} dcase;

static const dcase cases[] = {
    {"paper mu=2 sigma=0.15", 2.0, 0.15, 0.0, INFINITY},
    {"paper mu=2 sigma=0.5", 2.0, 0.5, 0.0, INFINITY},
    {"heavy truncation mu=0.5 sigma=1", 0.5, 1.0, 0.0, INFINITY},
    {"two-sided [1,3] mu=2 sigma=2", 2.0, 2.0, 1.0, 3.0},
    {"far upper tail mu=0 sigma=0.1 on [1,2]", 0.0, 0.1, 1.0, 2.0},
    {"lower tail mu=5 sigma=0.2 on [0,4]", 5.0, 0.2, 0.0, 4.0},
};

/* Simpson's rule of g(tau) * pdf over [lo, hi] with m (even) panels. */
static double simpson(const ds_delay_dist *d, double lo, double hi, int power, int m) {
    double h = (hi - lo) / m, s = 0.0;
    for (int q = 0; q <= m; q++) {
        double t = lo + h * q, w = (q == 0 || q == m) ? 1.0 : (q % 2 ? 4.0 : 2.0);
        s += w * pow(t, power) * ds_delay_dist_pdf(d, t);
    }
    return s * h / 3.0;
}

/* A narrow Gaussian far from its truncation bound (sigma = 1e-3 at mu = 2, lower = 0: the bound
 * 2000 standard units out) once gave 0 * inf = NaN; the mass is untruncated there, so the density
 * is the plain normal density phi(x) / sigma, exact to a few ulps. */
static void test_narrow_pdf(void) {
    const double sigmas[] = {1e-3, 1e-6, 1e-12};
    for (size_t q = 0; q < 3; q++) {
        double s = sigmas[q];
        ds_delay_dist d = TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, s, 0.0, INFINITY);
        double worst = 0.0;
        for (double x = -5.0; x <= 5.0; x += 0.5) {
            double want = exp(-0.5 * x * x) / (2.5066282746310002 * s) /* sqrt(2 pi) */;
            double got = ds_delay_dist_pdf(&d, 2.0 + x * s);
            double rel = fabs(got - want) / want;
            worst = isfinite(rel) ? fmax(worst, rel) : INFINITY;
        }
        /* x * s + 2 rounds the argument by 2^-52 * 2 / s standard units, which moves phi by that
         * times |x| relatively: 1e-12 at sigma = 1e-3, 0.0004 at 1e-12 (x <= 5). */
        double tol = 4.0 * 5.0 * 4.5e-16 / s + 1e-13;
        tu_check(worst <= tol, "narrow Gaussian: density finite and exact", "sigma %g: %.3g > %.3g",
                 s, worst, tol);
    }
}

int main(void) {
    uint64_t rng = tu_seed();
    test_narrow_pdf();
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const dcase *k = &cases[c];
        ds_delay_dist d = TU_DIST(DS_DELAY_TRUNC_GAUSS, k->mu, k->sigma, k->lower, k->upper);
        char name[160];
        snprintf(name, sizeof name, "%s: valid", k->name);
        tu_check(ds_delay_dist_check(&d) == DS_OK, name, "rejected");
        double lo = k->lower, hi = isinf(k->upper) ? k->mu + 12.0 * k->sigma : k->upper;
        if (lo < k->mu - 12.0 * k->sigma)
            lo = k->mu - 12.0 * k->sigma;
        if (lo < k->lower)
            lo = k->lower;
        /* Simpson error ~ h^4 f''''/180: 20000 panels over <= 24 sigma keep it below 1e-12. */
        double m0 = simpson(&d, lo, hi, 0, 20000), m1 = simpson(&d, lo, hi, 1, 20000),
               m2 = simpson(&d, lo, hi, 2, 20000);
        double mean = ds_delay_dist_mean(&d), var = ds_delay_dist_variance(&d);
        snprintf(name, sizeof name, "%s: moments vs quadrature", k->name);
        tu_check(fabs(m0 - 1.0) < 1e-9 && fabs(m1 - mean) < 1e-9 * (1 + mean) &&
                     fabs(m2 - m1 * m1 - var) < 1e-8 * (1 + var),
                 name, "mass %.12g mean %.12g vs %.12g var %.12g vs %.12g", m0, mean, m1, var,
                 m2 - m1 * m1);
        double worst = 0.0;
        for (int q = 0; q < 200; q++) {
            double u = tu_uniform(&rng);
            if (u <= 0.0)
                continue;
            double t = ds_delay_dist_quantile(&d, u);
            worst = fmax(worst, fabs(ds_delay_dist_cdf(&d, t) - u));
        }
        snprintf(name, sizeof name, "%s: cdf(quantile(u)) = u", k->name);
        tu_check(worst < 1e-12, name, "worst %.3g", worst);
        /* Sample mean of many pairs within 5 standard errors. */
        const int ns = 20000;
        double s = 0.0, mn = INFINITY, mx = -INFINITY;
        uint64_t seed = (uint64_t)(tu_uniform(&rng) * 1e15);
        for (int q = 0; q < ns; q++) {
            double t = ds_delay_dist_sample_pair(&d, seed, (size_t)q, (size_t)q + 1);
            s += t;
            mn = fmin(mn, t);
            mx = fmax(mx, t);
        }
        double se = sqrt(var / ns);
        snprintf(name, sizeof name, "%s: sample mean and support", k->name);
        tu_check(fabs(s / ns - mean) < 5.0 * se && mn >= k->lower && mx <= k->upper, name,
                 "sample mean %.6f vs %.6f (se %.3g), range [%g, %g]", s / ns, mean, se, mn, mx);
    }
    /* Normal quantile: Q(isf(p)) = p across 300 decades. Rounding x to eps|x| moves Q by
     * x phi(x) eps |x| ~ x^2 eps Q (relative), so the bound is 4 (1 + x^2) eps. */
    double worst = 0.0;
    for (int e = 1; e <= 300; e++) {
        double p = pow(10.0, -e * 1.0) * 3.7;
        if (p >= 1.0)
            continue;
        double x = ds__norm_isf(p);
        worst = fmax(worst, fabs(ds__norm_sf(x) - p) / p / (4.0 * (1.0 + x * x) * 2.22e-16));
    }
    tu_check(worst < 1.0, "normal isf precise down to 1e-300", "worst %.3g x the bound", worst);
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.4;
    int sym = 1, pure = 1;
    for (size_t i = 0; i < 30; i++)
        for (size_t j = 0; j < 30; j++) {
            if (i == j)
                continue;
            sym &=
                ds_delay_dist_sample_pair(&d, 42, i, j) == ds_delay_dist_sample_pair(&d, 42, j, i);
            pure &=
                ds_delay_dist_sample_pair(&d, 42, i, j) != ds_delay_dist_sample_pair(&d, 43, i, j);
        }
    tu_check(sym, "tau_ij = tau_ji", "asymmetric sample");
    tu_check(pure, "delay seed changes every pair", "some pair did not change");
    ds_delay_dist bad[] = {
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, -0.1, 0.0, INFINITY),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, NAN, 0.1, 0.0, INFINITY),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.1, 3.0, 1.0),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.1, 1.0, 1.0),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.0, 3.0, 4.0),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 2.0, 0.1, -1.0, 4.0),
        TU_DIST(DS_DELAY_TRUNC_GAUSS, 0.0, 0.01, 50.0, INFINITY),
        TU_DIST(DS_DELAY_FIXED, -1.0, 0.0, 0.0, INFINITY),
    };
    int rejected = 1;
    for (size_t q = 0; q < sizeof bad / sizeof bad[0]; q++)
        rejected &= ds_delay_dist_check(&bad[q]) == DS_ERR_INVALID;
    tu_check(rejected, "invalid distributions rejected", "one was accepted");
    return tu_finish();
}
