/*
 * test_stability.c - rightmost roots of D (stability.c) against an argument-principle count of
 * the zeros of D in a rectangle, and the unstable-root count across exact Hopf curves.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "testutil.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Winding number of D along the rectangle [x0, x1] x [-y1, y1]; the step is halved until the
 * argument changes by less than 0.3 rad between samples, so no turn is missed. */
static int winding(const ds_delay_dist *d, double a, double x0, double x1, double y1) {
    double _Complex c[5] = {x0 - I * y1, x1 - I * y1, x1 + I * y1, x0 + I * y1, x0 - I * y1};
    double total = 0;
    for (int s = 0; s < 4; s++) {
        double t = 0, h = 1e-3;
        double _Complex Dp;
        ds_char_eq_eval(d, DS_LAPLACE_EXACT, a, c[s], &Dp, NULL);
        while (t < 1) {
            double tn = fmin(1, t + h);
            double _Complex Dn;
            ds_char_eq_eval(d, DS_LAPLACE_EXACT, a, c[s] + tn * (c[s + 1] - c[s]), &Dn, NULL);
            double da = carg(Dn / Dp);
            if (fabs(da) > 0.3 && h > 1e-9) {
                h /= 2;
                continue;
            }
            total += da;
            Dp = Dn;
            t = tn;
            h *= 1.5;
        }
    }
    return (int)lround(total / (2 * PI));
}

/* ---------------------------------------------------------------- laws other than the Gaussian
 *
 * The test's own D for the uniform law on [lo, hi] and for shift + Gamma(k, c), in closed form
 * (not the library's transform): an independent argument-principle count and an independent
 * Newton refinement of each computed root. */
typedef struct {
    int gamma;         /* 0: uniform on [p0, p1]; 1: p2 + Gamma(p0, p1) */
    double p0, p1, p2; /* the law */
} test_law;

static double _Complex test_D(const test_law *t, double a, double _Complex z, double _Complex *dD) {
    double _Complex L, dL;
    if (t->gamma) {
        double _Complex u = 1 + t->p1 * z;
        L = cpow(u, -t->p0) * cexp(-z * t->p2);
        dL = (-t->p0 * t->p1 / u - t->p2) * L;
    } else if (cabs(z) < 1e-6) {
        double m = 0.5 * (t->p0 + t->p1), m2 = (t->p0 * t->p0 + t->p0 * t->p1 + t->p1 * t->p1) / 3;
        L = 1 - m * z + 0.5 * m2 * z * z;
        dL = -m + m2 * z;
    } else {
        double w = t->p1 - t->p0;
        double _Complex e0 = cexp(-z * t->p0), e1 = cexp(-z * t->p1);
        L = (e0 - e1) / (z * w);
        dL = (-t->p0 * e0 + t->p1 * e1) / (z * w) - L / z;
    }
    if (dD)
        *dD = -a * dL - 1 + 2 * z;
    return a * (1 - L) - z + z * z;
}

static int test_winding(const test_law *t, double a, double x0, double x1, double y1) {
    double _Complex c[5] = {x0 - I * y1, x1 - I * y1, x1 + I * y1, x0 + I * y1, x0 - I * y1};
    double total = 0;
    for (int s = 0; s < 4; s++) {
        double u = 0, h = 1e-3;
        double _Complex Dp = test_D(t, a, c[s], NULL);
        while (u < 1) {
            double un = fmin(1, u + h);
            double _Complex Dn = test_D(t, a, c[s] + un * (c[s + 1] - c[s]), NULL);
            double da = carg(Dn / Dp);
            if (fabs(da) > 0.3 && h > 1e-9) {
                h /= 2;
                continue;
            }
            total += da;
            Dp = Dn;
            u = un;
            h *= 1.5;
        }
    }
    return (int)lround(total / (2 * PI));
}

/* Newton on the test's D from z; the distance moved (inf without convergence). */
static double test_newton(const test_law *t, double a, double _Complex z) {
    double _Complex z0 = z;
    for (int it = 0; it < 50; it++) {
        double _Complex dD, D = test_D(t, a, z, &dD), step = D / dD;
        z -= step;
        if (cabs(step) < 1e-15 * (1 + cabs(z)))
            return cabs(z - z0);
    }
    return INFINITY;
}

/* The library's roots of law d (shifted by shift) at a against the test's law t. */
static void other_law_case(const char *what, const ds_delay_dist *d, double shift,
                           const test_law *t, double a) {
    char name[240];
    ds_stability_params p = ds_stability_params_default();
    p.a = a;
    p.delay = *d;
    p.shift = shift;
    ds_stability_result r;
    ds_status st = ds_stability_compute(&p, &r);
    double moved = 0;
    int inside = 1; /* the trivial root */
    double x0 = -0.37, y1 = r.bound + 1;
    for (size_t k = 0; st == DS_OK && k < r.count; k++) {
        moved = fmax(moved, test_newton(t, a, r.root[k]) / (1 + cabs(r.root[k])));
        if (creal(r.root[k]) > x0 && fabs(cimag(r.root[k])) < y1)
            inside++;
    }
    int wu = st == DS_OK ? test_winding(t, a, 1e-7, r.bound + 1, y1) : -1;
    int wa = st == DS_OK ? test_winding(t, a, x0, r.bound + 1, y1) : -1;
    snprintf(name, sizeof name,
             "%s, a = %g: %d unstable, the test's own D winds %d; %d roots in Re > -0.37, winds "
             "%d; each a root of the test's D",
             what, a, r.unstable, wu, inside, wa);
    tu_check(st == DS_OK && r.count >= 4 && wu == r.unstable && wa == inside && moved < 1e-12, name,
             "status %d count %zu moved %.3g", st, r.count, moved);
}

/* Crossing the exact Hopf curves of the uniform law's plane at fixed a changes the count by two,
 * the law shifted to mu (1 -+ 2e-3). */
static void hopf_crossings(const ds_delay_dist *u) {
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    bp.delay = *u;
    bp.n_max = 1;
    ds_bifurcation *b = NULL;
    ds_bifurcation_create(&bp, &b);
    int ok = b != NULL, tried = 0;
    double mean = ds_delay_dist_mean(u);
    for (size_t k = 0; b && k < ds_bifurcation_curve_count(b); k++) {
        const ds_curve *c = ds_bifurcation_curve(b, k);
        if (c->kind != DS_CURVE_HOPF_EXACT)
            continue;
        for (size_t q = c->count / 10; q < c->count; q += c->count / 5 + 1) {
            const ds_curve_point *pt = &c->pts[q];
            int n[2];
            for (int side = 0; side < 2; side++) {
                ds_stability_params p = ds_stability_params_default();
                p.a = pt->a;
                p.delay = *u;
                p.shift = pt->mu * (side ? 1.002 : 0.998) - mean;
                ds_stability_result r;
                n[side] = ds_stability_compute(&p, &r) == DS_OK ? r.unstable : -99;
            }
            tried++;
            if (abs(n[1] - n[0]) != 2) {
                ok = 0;
                printf("  at a %g mu %g: %d vs %d\n", pt->a, pt->mu, n[0], n[1]);
            }
        }
    }
    char name[160];
    snprintf(name, sizeof name,
             "uniform [1.5, 2.5] moved: the count changes by 2 across %d exact Hopf points", tried);
    tu_check(ok && tried > 5, name, "mismatch");
    ds_bifurcation_free(b);
}

/* The uniform and the gamma law (as given and moved along their shift family), the moved
 * law's roots against the same law written with moved parameters, the refusal of a shift to
 * negative delays, and the count across the uniform's exact Hopf curves. */
static void other_laws(void) {
    ds_delay_dist u = ds_delay_dist_default(), g = ds_delay_dist_default();
    u.kind = DS_DELAY_UNIFORM;
    u.lo = 1.5;
    u.hi = 2.5;
    g.kind = DS_DELAY_GAMMA;
    g.shape = 4;
    g.scale = 0.25;
    g.shift = 0.5;
    const test_law tu = {0, 1.5, 2.5, 0}, tu3 = {0, 2.5, 3.5, 0}, tg = {1, 4, 0.25, 0.5},
                   tg2 = {1, 4, 0.25, 1.3};
    other_law_case("uniform [1.5, 2.5]", &u, 0, &tu, 2);
    other_law_case("uniform [1.5, 2.5]", &u, 0, &tu, 0.3);
    other_law_case("uniform [1.5, 2.5] moved by 1", &u, 1, &tu3, 3);
    other_law_case("gamma(4, 0.25) + 0.5", &g, 0, &tg, 2);
    other_law_case("gamma(4, 0.25) + 0.5 moved by 0.8", &g, 0.8, &tg2, 1.5);
    const test_law tg5 = {1, 4, 0.25, 5.5};
    other_law_case("gamma(4, 0.25) + 0.5 moved by 5", &g, 5, &tg5, 6);
    hopf_crossings(&u);
    /* Moved by 1 equals the law on [2.5, 3.5] given directly (the rules differ only in
     * rounding; the roots are refined on D). */
    ds_delay_dist u3 = u;
    u3.lo = 2.5;
    u3.hi = 3.5;
    ds_stability_params p1 = ds_stability_params_default(), p2 = p1;
    p1.a = p2.a = 3;
    p1.delay = u;
    p1.shift = 1;
    p2.delay = u3;
    ds_stability_result r1, r2;
    ds_status s1 = ds_stability_compute(&p1, &r1), s2 = ds_stability_compute(&p2, &r2);
    double diff = 0;
    for (size_t k = 0; s1 == DS_OK && s2 == DS_OK && k < r1.count && k < r2.count; k++)
        diff = fmax(diff, cabs(r1.root[k] - r2.root[k]));
    tu_check(s1 == DS_OK && s2 == DS_OK && r1.unstable == r2.unstable && diff < 1e-10,
             "uniform moved by shift 1 = uniform on [2.5, 3.5]", "diff %.3g unstable %d %d", diff,
             r1.unstable, r2.unstable);
    /* A shift below the support's start is refused, blamed on mu, before any work. */
    ds_param_id field = DS_PARAM_NONE;
    char msg[300] = "";
    p1.shift = -1.6;
    ds_status sc = ds_stability_check(&p1, &field, msg, sizeof msg);
    tu_check(sc == DS_ERR_INVALID && field == DS_PARAM_MU && strstr(msg, "negative delays") &&
                 ds_stability_compute(&p1, &r1) == DS_ERR_INVALID,
             "uniform moved to mean 0.4 (delays from -0.1) refused, field mu",
             "status %d field %d '%s'", sc, field, msg);
    p1.shift = NAN;
    tu_check(ds_stability_check(&p1, NULL, NULL, 0) == DS_ERR_INVALID, "a NaN shift is refused",
             "accepted");
    /* An invalid law is refused with the law's own field and reason. */
    ds_stability_params pb = ds_stability_params_default();
    pb.delay = g;
    pb.delay.shape = -1;
    sc = ds_stability_check(&pb, &field, msg, sizeof msg);
    tu_check(sc == DS_ERR_INVALID && field == DS_PARAM_DELAY_LAW && strstr(msg, "shape"),
             "gamma with shape -1 refused, field delay-law, the key named",
             "status %d field %d '%s'", sc, field, msg);
}

/* A list of cases, each a few lines against its oracle, in the order the header documents them:
 * long as a whole, not split because each case reads alone. */
/* ---------------------------------------------------------------- the empirical law's bins */

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* n sorted delays 0.5 + u^2, u the golden-ratio sequence (a skewed law on [0.5, 1.5]). */
static double *skewed_samples(size_t n) {
    double *x = malloc(n * sizeof *x);
    for (size_t k = 0; x && k < n; k++) {
        double u = fmod(0.5 + (double)k * 0.6180339887498949, 1.0);
        x[k] = 0.5 + u * u;
    }
    if (x)
        qsort(x, n, sizeof *x, cmp_double);
    return x;
}

/* The binned transform against the exact sum over the pieces: within the stated bound
 * DS__LT_TOL E (hi E for L') plus the exact sum's own rounding, at most M eps E (M pieces, each
 * term rounded to a few eps of its size, which is at most its mass times E). */
static void bins_accuracy(void) {
    const size_t n = 200000;
    double *x = skewed_samples(n);
    ds_delay_dist d = {.kind = DS_DELAY_EMPIRICAL, .samples = x, .nsamples = n};
    ds__lt_bins *b = NULL;
    tu_check(x && ds__lt_bins_create(&d, &b) == DS_OK && b, "empirical bins created", "%zu samples",
             n);
    const double _Complex lams[] = {
        0.0,        1.0,          3.0 * I, -0.5 + 2.0 * I, 0.2 + 40.0 * I, -2.0 + 900.0 * I,
        5000.0 * I, 3e4 + 1e4 * I};
    double worst = 0.0;
    for (size_t i = 0; b && i < sizeof lams / sizeof lams[0]; i++) {
        double _Complex l, dl, le, dle;
        ds__laplace_binned(&d, b, lams[i], &l, &dl);
        ds__laplace_unchecked(&d, lams[i], &le, &dle);
        double E = fmax(exp(-creal(lams[i]) * x[0]), exp(-creal(lams[i]) * x[n - 1]));
        double tol = (DS__LT_TOL + (double)n * DBL_EPSILON) * E;
        worst = fmax(worst, fmax(cabs(l - le), cabs(dl - dle) / x[n - 1]) / tol);
    }
    tu_check(worst <= 1.0, "binned transform within its bound of the exact sum (8 lambdas)",
             "worst error / bound %.3g", worst);
    ds__lt_bins_free(b);
    free(x);
}

static int cancel_after(void *ctx) {
    int *left = ctx;
    return --*left < 0;
}

/* 10^6 samples: the work is counted, not timed. Every evaluation of the binned transform sums
 * DS__LT_BINS bins times at most DS__LT_PMAX + 1 orders, an exact one every piece: the total
 * must stay below evals DS__LT_BINS (DS__LT_PMAX + 1) plus 16 exact sums (the unchecked
 * sum costs n terms; before the bins every evaluation was one, a million terms). The roots are
 * roots of the exact D to its rounding: |D_exact| <= residual + a (DS__LT_TOL + n eps) E, E <= 1
 * for Re >= 0 and e^{|Re| 1.5} below. */
static void empirical_million(void) {
    const size_t n = 1000000;
    double *x = skewed_samples(n);
    ds_stability_params p = ds_stability_params_default();
    p.a = 3.0;
    p.delay = (ds_delay_dist){.kind = DS_DELAY_EMPIRICAL, .samples = x, .nsamples = n};
    unsigned long long e0, t0, e1, t1;
    ds__lt_work(&e0, &t0);
    ds_stability_result r;
    ds_status st = x ? ds_stability_compute(&p, &r) : DS_ERR_NOMEM;
    ds__lt_work(&e1, &t1);
    unsigned long long evals = e1 - e0, terms = t1 - t0;
    double cap = (double)evals * DS__LT_BINS * (DS__LT_PMAX + 1) + 16.0 * (double)n;
    char name[160];
    snprintf(name, sizeof name,
             "10^6 samples: stability in %llu evaluations, %llu terms, within the bound %.3g",
             evals, terms, cap);
    tu_check(st == DS_OK && r.count > 0 && (double)terms <= cap, name,
             "st %d: %llu evaluations, %llu terms, bound %.3g", st, evals, terms, cap);
    double worst = 0.0;
    for (size_t k = 0; st == DS_OK && k < r.count && k < 6; k++) {
        double _Complex D;
        ds_char_eq_eval(&p.delay, DS_LAPLACE_EXACT, p.a, r.root[k], &D, NULL);
        double E = fmax(1.0, exp(-creal(r.root[k]) * x[n - 1]));
        double tol = r.residual[k] + p.a * (DS__LT_TOL + (double)n * DBL_EPSILON) * E;
        worst = fmax(worst, cabs(D) / tol);
    }
    tu_check(worst <= 1.0, "10^6 samples: the roots solve the exact D to its rounding",
             "worst |D| / bound %.3g", worst);
    /* Interrupted: DS_OK, DS_STOP_INTERRUPTED, nothing in the result. */
    int left = 3;
    ds_stop_reason why = DS_STOP_FINISHED;
    st = ds_stability_compute_cb(&p, cancel_after, &left, &r, &why);
    tu_check(st == DS_OK && why == DS_STOP_INTERRUPTED && r.count == 0 && r.nodes == 0,
             "stability cancelled: interrupted, nothing partial", "st %d why %d count %zu", st, why,
             r.count);
    st = ds_stability_compute_cb(&p, cancel_after, &left, &r, NULL);
    tu_check(st == DS_ERR_INVALID, "a cancel callback without a reason refused", "st %d", st);
    free(x);
}

/* ---------------------------------------------------------------- the log-normal */

/* The test's own transform of shift + exp(m + s Z): the trapezoid rule in z over [-12, 12] at
 * step 1e-3 (the integrand is analytic and below 1e-31 beyond: the rule's error is far below
 * rounding, which is at most NZ eps of the integral of |f| <= 1 for Re lambda >= 0). */
enum { NZ = 24001 };
static void ln_transform(double m, double s, double shift, double _Complex lam, double _Complex *L,
                         double _Complex *dL) {
    double _Complex l = 0.0, t = 0.0;
    for (int k = 0; k < NZ; k++) {
        double z = -12.0 + 1e-3 * k, w = (k == 0 || k == NZ - 1) ? 0.5e-3 : 1e-3;
        double tau = shift + exp(m + s * z), phi = exp(-0.5 * z * z) / sqrt(2.0 * PI);
        double _Complex f = w * phi * cexp(-lam * tau);
        l += f;
        t += tau * f;
    }
    *L = l;
    *dL = -t;
}

/* Issue 30, item 13: a = 3 and the log-normal m = -0.5, s = 0.2, shift 0.5 failed ("did not
 * converge within 600 nodes": lambda = 0 was lost to Newton stepping into Re < 0, where the
 * transform diverges, and the unstable pair was then removed as the "trivial" root). Its roots
 * against Newton on the test's own D: they differ by at most a dL / |D'| with dL the two
 * transforms' errors (1e-14 of int |f| for the library's quadrature, NZ eps for the test's), plus
 * both Newton stops (1e-14 (1 + |lambda|) each). */
static void lognormal_roots(void) {
    const double m = -0.5, s = 0.2, shift = 0.5;
    ds_stability_params p = ds_stability_params_default();
    p.delay = (ds_delay_dist){.kind = DS_DELAY_LOGNORMAL, .m = m, .s = s, .shift = shift};
    for (int c = 0; c < 3; c++) {
        p.a = c == 0 ? 3.0 : c == 1 ? 4.0 : 1.0;
        ds_stability_result r;
        ds_status st = ds_stability_compute(&p, &r);
        int w = -1;
        ds_char_eq_count_zeros(&p.delay, p.a, 1e-7, r.bound + 1.0, r.bound + 1.0, &w);
        char name[200];
        if (c == 2) { /* every nontrivial root lies left of Re = 0: none to report */
            /* The trivial root lambda = 0 within the transform's error: D(0) = a (1 - L(0)) with
             * |1 - L(0)| <= 1e-14 of int |f| = 1, so |lambda| <= a 1e-14 / |D'(0)| (D'(0) = a
             * E[tau] - 1 = 0.119 here) plus Newton's stop 1e-14: 1e-13 (it was 0 exactly with
             * libm's log-normal quantile, 5.6e-16 with AS 241's: rounding). */
            tu_check(st == DS_OK && r.count == 0 && r.unstable == 0 && w == 0 && r.re_min == 0.0 &&
                         cabs(r.trivial) <= 1e-13,
                     "log-normal, a = 1: stable, no root with Re >= 0 but lambda = 0, counted 0",
                     "st %d count %zu unstable %d winding %d trivial %g", st, r.count, r.unstable,
                     w, cabs(r.trivial));
            continue;
        }
        double _Complex z = c == 0 ? 0.1336 + 2.1885 * I : 0.3175 + 2.5094 * I, L, dL, D = 1.0;
        for (int it = 0; it < 50 && cabs(D) > 0.0; it++) {
            ln_transform(m, s, shift, z, &L, &dL);
            D = p.a * (1.0 - L) - z + z * z;
            double _Complex step = D / (-p.a * dL - 1.0 + 2.0 * z);
            z -= step;
            if (cabs(step) <= 1e-15 * (1.0 + cabs(z)))
                break;
        }
        ln_transform(m, s, shift, z, &L, &dL);
        double dD = cabs(-p.a * dL - 1.0 + 2.0 * z);
        double tol = p.a * (1e-14 + NZ * DBL_EPSILON) / dD + 2e-14 * (1.0 + cabs(z));
        double err = st == DS_OK && r.count ? cabs(r.root[0] - z) : INFINITY;
        snprintf(name, sizeof name,
                 "log-normal, a = %g: the unstable pair %.10f +- %.10fi, the test's Newton "
                 "within %.2g",
                 p.a, creal(z), cimag(z), tol);
        tu_check(st == DS_OK && r.unstable == 2 && w == 2 && err <= tol && r.re_min == 0.0, name,
                 "st %d unstable %d winding %d error %.3g", st, r.unstable, w, err);
        if (c == 0)
            tu_check(cabs(z - (0.1336 + 2.1885 * I)) <= 0.5e-4 * sqrt(2.0),
                     "log-normal, a = 3: the issue's independent root +0.1336 +- 2.1885i",
                     "%.6f %+.6fi", creal(z), cimag(z));
    }
}

int main(void) {
    char name[160];
    const double cases[][3] = {{2, 2, 0},     {1, 0.5, 0},   {0.8, 1, 0}, {2, 2, 0.2},
                               {1, 1.5, 0.6}, {0.4, 2, 0.4}, {5, 1, 0.3}, {1, 1.2, 0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ds_stability_params p = ds_stability_params_default();
        p.a = cases[i][0];
        p.delay.mu = cases[i][1];
        p.delay.sigma = cases[i][2];
        ds_stability_result r;
        ds_status st = ds_stability_compute(&p, &r);
        /* The rectangle Re in [-0.37, R + 1], |Im| <= R + 1 holds every root with Re >= -0.37 and
         * |Im| <= R + 1; -0.37 is an arbitrary abscissa that no root of these cases lies on. */
        double x0 = -0.37, y1 = r.bound + 1;
        int inside = 1; /* the trivial root */
        double worst = 0;
        for (size_t k = 0; k < r.count; k++) {
            if (creal(r.root[k]) > x0 && fabs(cimag(r.root[k])) < y1)
                inside++;
            /* D has terms of size |lambda|^2: relative residual. */
            worst = fmax(worst, r.residual[k] / (1 + cabs(r.root[k]) * cabs(r.root[k])));
        }
        int w = winding(&p.delay, p.a, x0, r.bound + 1, y1);
        /* The unstable count itself, by the library's argument-principle count on the rectangle
         * Re in (1e-7, R + 1), |Im| < R + 1 (every unstable root lies in |lambda| <= R). */
        int wu = -1;
        ds_status sw = ds_char_eq_count_zeros(&p.delay, p.a, 1e-7, r.bound + 1, y1, &wu);
        snprintf(name, sizeof name,
                 "a=%g mu=%g sigma=%g: %d roots inside, winding %d; %d unstable, winding %d", p.a,
                 p.delay.mu, p.delay.sigma, inside, w, r.unstable, wu);
        tu_check(st == DS_OK && w == inside && sw == DS_OK && wu == r.unstable &&
                     cabs(r.trivial) < 1e-10 && worst < 1e-13,
                 name, "st %d residual %.3g trivial %.3g", st, worst, cabs(r.trivial));
    }
    /* Crossing an exact Hopf curve at fixed a changes the count by two (a conjugate pair); the
     * step 2e-3 mu is far below the distance to other curves at the sampled points. */
    const double sig[] = {0.0, 0.4};
    for (size_t i = 0; i < 2; i++) {
        ds_bifurcation_params bp = ds_bifurcation_params_default();
        bp.sigma = sig[i];
        bp.n_max = 1;
        ds_bifurcation *b;
        ds_bifurcation_create(&bp, &b);
        int ok = 1, tried = 0;
        for (size_t k = 0; k < ds_bifurcation_curve_count(b); k++) {
            const ds_curve *c = ds_bifurcation_curve(b, k);
            if (c->kind != DS_CURVE_HOPF_EXACT)
                continue;
            for (size_t q = c->count / 10; q < c->count; q += c->count / 5 + 1) {
                const ds_curve_point *pt = &c->pts[q];
                int n[2];
                for (int side = 0; side < 2; side++) {
                    ds_stability_params p = ds_stability_params_default();
                    p.a = pt->a;
                    p.delay = ds__gauss(pt->mu * (side ? 1.002 : 0.998), sig[i], 0, INFINITY);
                    ds_stability_result r;
                    ds_stability_compute(&p, &r);
                    n[side] = r.unstable;
                }
                tried++;
                if (abs(n[1] - n[0]) != 2) {
                    ok = 0;
                    printf("  at a %g mu %g: %d vs %d\n", pt->a, pt->mu, n[0], n[1]);
                }
            }
        }
        snprintf(name, sizeof name, "unstable count changes by 2 across %d Hopf points, sigma = %g",
                 tried, sig[i]);
        tu_check(ok && tried > 5, name, "mismatch");
        ds_bifurcation_free(b);
    }
    /* The count can tell: a = 0.8, tau = 1 fixed has one real unstable root (a E[tau] < 1, so
     * D'(0) < 0 and D -> +inf); a rectangle around it counts 1, one beside it 0, one through the
     * trivial root lambda = 0 is refused as ambiguous, and bad arguments are refused. */
    {
        ds_delay_dist d = ds__gauss(1, 0, 0, INFINITY);
        ds_stability_params p = ds_stability_params_default();
        p.a = 0.8;
        p.delay = d;
        ds_stability_result r;
        ds_stability_compute(&p, &r);
        double x = creal(r.root[0]);
        int in = -1, out = -1, on = -1, bad = -1;
        ds_status s1 = ds_char_eq_count_zeros(&d, 0.8, x - 0.05, x + 0.05, 0.05, &in);
        ds_status s2 = ds_char_eq_count_zeros(&d, 0.8, x + 0.05, x + 0.5, 0.5, &out);
        ds_status s3 = ds_char_eq_count_zeros(&d, 0.8, 0.0, 1.0, 1.0, &on);
        ds_status s4 = ds_char_eq_count_zeros(&d, 0.8, 1.0, 0.5, 1.0, &bad);
        snprintf(name, sizeof name,
                 "argument principle: root %.4f counted 1 (%d), 0 beside it (%d), contour through "
                 "0 refused",
                 x, in, out);
        tu_check(r.unstable == 1 && fabs(cimag(r.root[0])) < 1e-12 && s1 == DS_OK && in == 1 &&
                     s2 == DS_OK && out == 0 && s3 == DS_ERR_NOT_FOUND && s4 == DS_ERR_INVALID,
                 name, "statuses %d %d %d %d", s1, s2, s3, s4);
    }
    /* Bounded work for any input (docs/analysis.md): sigma = 20 (once 287 s and a heap overflow)
     * is refused before any work and blamed on sigma, mu = 1e308 on mu, a = 1e308 on a; a case
     * that is computable but does not converge (a = 2, sigma = 12) stops within
     * DS_STABILITY_MAX_NODES; tiny delays (history 1e-3) and spreads (NaN density) are exact. */
    {
        const double in[][3] = {{2, 2, 20}, {2, 1e308, 0}, {1e308, 2, 0}, {-1, 2, 0}};
        const ds_param_id want[] = {DS_PARAM_SIGMA, DS_PARAM_MU, DS_PARAM_A, DS_PARAM_A};
        for (int i = 0; i < 4; i++) {
            ds_stability_params p = ds_stability_params_default();
            p.a = in[i][0];
            p.delay.mu = in[i][1];
            p.delay.sigma = in[i][2];
            ds_param_id field = DS_PARAM_NONE;
            char msg[300] = "";
            ds_stability_result r;
            ds_status sc = ds_stability_check(&p, &field, msg, sizeof msg);
            ds_status st = ds_stability_compute(&p, &r);
            snprintf(name, sizeof name, "a=%g mu=%g sigma=%g refused up front, field %s", p.a,
                     p.delay.mu, p.delay.sigma, ds_param_name(want[i]));
            tu_check(sc == DS_ERR_INVALID && st == DS_ERR_INVALID && field == want[i] && msg[0],
                     name, "check %d compute %d field %d '%s'", sc, st, field, msg);
        }
        /* a = 2, sigma = 12 (mu = 2), near the domain's edge (sigma <= ~12.7 at a = 2): the
         * history is 91 long (the 1 - 1e-13 quantile), so a root's eigenfunction exp(lambda
         * theta) at Re lambda = -1, the edge of the region where the rounds must agree, spans
         * e^91 over it, far beyond the 1e16 that doubles resolve, and only one round fits (374
         * against 569 nodes). Its rounds disagree with the reference LAPACK 3.11 and with
         * OpenBLAS 0.3.21 (a = 1, sigma = 13, the case before, converges with OpenBLAS). Whether
         * eigenvalues that doubles cannot resolve agree is up to the LAPACK build, so another
         * build may converge: then the result must be right (its unstable count that of the
         * argument principle) and its work bounded all the same. */
        ds_stability_params p = ds_stability_params_default();
        p.a = 2;
        p.delay.sigma = 12;
        ds_stability_result r;
        ds_status st = ds_stability_compute(&p, &r);
        int n_ap = -1;
        if (st == DS_OK)
            ds_char_eq_count_zeros(&p.delay, p.a, 1e-7, r.bound + 1, r.bound + 1, &n_ap);
        else
            printf("note a=2 sigma=12: the rounds did not agree (status %d, %d nodes)\n", st,
                   r.nodes);
        tu_check(ds_stability_check(&p, NULL, NULL, 0) == DS_OK &&
                     ((st == DS_ERR_NOT_FOUND && r.nodes > 300) ||
                      (st == DS_OK && r.unstable == n_ap)) &&
                     r.nodes <= DS_STABILITY_MAX_NODES,
                 "a=2 sigma=12: no agreement (or a verified result) within "
                 "DS_STABILITY_MAX_NODES, work bounded",
                 "status %d nodes %d unstable %d argument principle %d", st, r.nodes, r.unstable,
                 n_ap);
        /* mu -> 0: D ~ lambda^2 - (1 - a mu) lambda, one real unstable root 1 - a mu + O(mu^2). */
        const double tiny[] = {1e-50, 1e-15, 1e-7};
        for (int i = 0; i < 3; i++) {
            p = ds_stability_params_default();
            p.a = 2;
            p.delay.mu = tiny[i];
            st = ds_stability_compute(&p, &r);
            snprintf(name, sizeof name, "mu = %g: one unstable root 1 - a mu", tiny[i]);
            tu_check(st == DS_OK && r.unstable == 1 &&
                         fabs(creal(r.root[0]) - (1 - 2 * tiny[i])) < 1e-12,
                     name, "status %d unstable %d root %.17g", st, r.unstable, creal(r.root[0]));
        }
        /* sigma -> 0 at mu = 2: the fixed-delay roots (the density's NaN is worked around). */
        ds_stability_result r0;
        p = ds_stability_params_default();
        p.a = 2;
        ds_stability_compute(&p, &r0);
        p.delay.sigma = 1e-3;
        st = ds_stability_compute(&p, &r);
        tu_check(st == DS_OK && r.unstable == r0.unstable && cabs(r.root[0] - r0.root[0]) < 1e-5,
                 "sigma = 1e-3: the roots of the fixed delay to O(sigma^2)",
                 "status %d unstable %d vs %d", st, r.unstable, r0.unstable);
    }
    ds_stability_params bad = ds_stability_params_default();
    bad.a = NAN;
    ds_stability_result r;
    tu_check(ds_stability_compute(&bad, &r) == DS_ERR_INVALID, "non-finite a rejected", "accepted");
    other_laws();
    lognormal_roots();
    bins_accuracy();
    empirical_million();
    return tu_finish();
}
