/*
 * test_laws.c - the delay laws other than the fixed delay and the Gaussian (uniform, gamma,
 * log-normal, exponential, mixture, empirical) against independent oracles: an adaptive
 * Gauss-Kronrod quadrature of the density written here (moments, the Laplace transform and its
 * derivative at complex lambda, the cells of the mean field), Kolmogorov-Smirnov tests of the
 * per-pair samples at level 0.001 with the critical value of the sample size, sample moments
 * within 5 standard errors, pdf = dF/dx by central differences, the quantile against the cdf in
 * both tails, the regularised incomplete gamma against its closed forms at integer and half-integer
 * shapes, the directed sampler, the rows of draws of the regenerated stencils (ds__delay_row,
 * ds__uniform0_run) bit for bit against the samplers on every instruction-set path, and every
 * refused parameter with its message.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "laws.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EPS 2.220446049250313e-16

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

/* The integrand pdf(t) t^power exp(-lambda t). */
typedef struct {
    const ds_delay_dist *d;
    double _Complex lambda;
    int power;
} integrand;

static double _Complex f_eval(const integrand *g, double t) {
    double p = ds_delay_dist_pdf(g->d, t);
    if (!isfinite(p))
        p = 0.0; /* an atom or an integrable singularity at a node: the atom is added apart */
    return p * pow(t, g->power) * cexp(-g->lambda * t);
}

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

static double _Complex adapt(const integrand *g, double a, double b, double tol, int depth,
                             double *absint) {
    double err, ab;
    double _Complex v = gk15(g, a, b, &err, &ab);
    /* exp(-lambda t) carries a phase rounding of |lambda| t eps: below that the estimate is
     * noise. */
    double floor = fmax(1e-15, 8.0 * EPS * cabs(g->lambda) * fmax(fabs(a), fabs(b)));
    if (err <= tol || err <= floor * ab || depth >= 50) {
        *absint += ab;
        return v;
    }
    double m = 0.5 * (a + b);
    return adapt(g, a, m, 0.5 * tol, depth + 1, absint) +
           adapt(g, m, b, 0.5 * tol, depth + 1, absint);
}

/* int over [a, b] split at the sorted breakpoints bp (the density's kinks and jumps), 64 pieces
 * between neighbours, tolerance 1e-14 of int |f| (measured on a first pass). */
static double _Complex quad(const ds_delay_dist *d, double _Complex lambda, int power,
                            const double *bp, size_t nbp, double *absint) {
    integrand g = {d, lambda, power};
    double scale = 0.0;
    double _Complex s = 0.0;
    for (int pass = 0; pass < 2; pass++) {
        *absint = 0.0;
        for (size_t q = 0; q + 1 < nbp; q++) {
            double a = bp[q], b = bp[q + 1];
            if (!(b > a))
                continue;
            for (int k = 0; k < 64; k++) {
                double lo = a + (b - a) * k / 64.0, hi = a + (b - a) * (k + 1) / 64.0, e, ab;
                if (pass == 0) {
                    gk15(&g, lo, hi, &e, &ab);
                    scale += ab;
                } else {
                    s += adapt(&g, lo, hi, 1e-14 * scale / (64.0 * (double)nbp), 0, absint);
                }
            }
        }
    }
    return s;
}

/* ---------------------------------------------------------------- the cases */

/* 40 measured delays, sorted, with ties (three 1.0s at the bottom, a pair inside, two 4.5s at
 * the top). */
static const double emp_x[] = {1.0,  1.0, 1.0, 1.12, 1.3, 1.31, 1.45, 1.6, 1.7, 1.7,
                               1.82, 1.9, 2.0, 2.05, 2.1, 2.2,  2.25, 2.3, 2.4, 2.5,
                               2.55, 2.6, 2.7, 2.8,  2.9, 3.0,  3.05, 3.2, 3.3, 3.4,
                               3.5,  3.6, 3.7, 3.9,  4.0, 4.1,  4.2,  4.4, 4.5, 4.5};
#define NEMP (sizeof emp_x / sizeof emp_x[0])

typedef struct {
    const char *name;
    ds_delay_dist d;
    double bp[48]; /* breakpoints of the quadrature, ascending, first and last the range */
    size_t nbp;
    double atom, atom_w; /* a point mass (atom_w > 0) the quadrature adds apart */
    double relo;         /* the smallest Re lambda where the transform converges and is tested */
} law_case;

static ds_delay_dist law(ds_delay_kind kind) {
    ds_delay_dist d = ds_delay_dist_default();
    d.kind = kind;
    return d;
}

static size_t make_cases(law_case *c) {
    size_t n = 0;
    memset(c, 0, 11 * sizeof *c);
    c[n] = (law_case){"uniform [1, 3]", law(DS_DELAY_UNIFORM), {1.0, 3.0}, 2, 0, 0, -2.0};
    n++;
    c[n] = (law_case){"uniform [0, 0.05]", law(DS_DELAY_UNIFORM), {0.0, 0.05}, 2, 0, 0, -2.0};
    c[n].d.lo = 0.0;
    c[n].d.hi = 0.05;
    n++;
    c[n] =
        (law_case){"gamma 4, 0.5, shift 0.3", law(DS_DELAY_GAMMA), {0.3, 3.0, 60.0}, 3, 0, 0, -1.0};
    c[n].d.shift = 0.3;
    n++;
    c[n] = (law_case){"gamma 0.5, 1 (singular at 0)",
                      law(DS_DELAY_GAMMA),
                      {0.0, 1e-8, 1e-4, 0.01, 1.0, 80.0},
                      6,
                      0,
                      0,
                      -0.5};
    c[n].d.shape = 0.5;
    c[n].d.scale = 1.0;
    n++;
    c[n] = (law_case){"lognormal log 2, 0.25, shift 0.1",
                      law(DS_DELAY_LOGNORMAL),
                      {0.1, 0.4, 2.1, 30.0},
                      4,
                      0,
                      0,
                      0.0};
    c[n].d.shift = 0.1;
    n++;
    c[n] = (law_case){"lognormal 0, 1 (heavy tail)",
                      law(DS_DELAY_LOGNORMAL),
                      {0.0, 1e-4, 0.05, 1.0, 20.0, 1e5},
                      6,
                      0,
                      0,
                      0.0};
    c[n].d.m = 0.0;
    c[n].d.s = 1.0;
    n++;
    c[n] = (law_case){"exponential 2, shift 0.5",
                      law(DS_DELAY_EXPONENTIAL),
                      {0.5, 5.0, 50.0, 400.0},
                      4,
                      0,
                      0,
                      -0.3};
    c[n].d.shift = 0.5;
    n++;
    c[n] = (law_case){"mixture 0.3 N(1, 0.2) + 0.7 N(3, 0.5)",
                      law(DS_DELAY_MIXTURE),
                      {0.0, 1.0, 3.0, 12.0},
                      4,
                      0,
                      0,
                      -1.0};
    c[n].d.w = 0.3;
    c[n].d.sigma1 = 0.2;
    c[n].d.sigma2 = 0.5;
    n++;
    c[n] = (law_case){"mixture on [0.9, 3.2]", law(DS_DELAY_MIXTURE), {0.9, 3.2}, 2, 0, 0, -1.0};
    c[n].d.lower = 0.9;
    c[n].d.upper = 3.2;
    c[n].d.sigma2 = 0.4;
    n++;
    c[n] = (law_case){"mixture 0.25 point 1.5 + 0.75 N(3, 0.5)",
                      law(DS_DELAY_MIXTURE),
                      {0.0, 1.3, 1.6, 3.0, 12.0},
                      5,
                      1.5,
                      0.25,
                      -1.0};
    c[n].d.w = 0.25;
    c[n].d.mu1 = 1.5;
    c[n].d.sigma1 = 0.0;
    c[n].d.sigma2 = 0.5;
    n++;
    c[n] =
        (law_case){"empirical, 40 delays with ties", law(DS_DELAY_EMPIRICAL), {0}, 0, 0, 0, -2.0};
    c[n].d.samples = emp_x;
    c[n].d.nsamples = NEMP;
    for (size_t k = 0; k < NEMP; k++)
        if (k == 0 || emp_x[k] != emp_x[k - 1])
            c[n].bp[c[n].nbp++] = emp_x[k];
    n++;
    return n;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---------------------------------------------------------------- per-law checks */

/* Total mass, mean and variance against the quadrature (plus the atom). */
static void check_moments(const law_case *c) {
    double ab;
    double m0 = creal(quad(&c->d, 0.0, 0, c->bp, c->nbp, &ab)) + c->atom_w;
    double m1 = creal(quad(&c->d, 0.0, 1, c->bp, c->nbp, &ab)) + c->atom_w * c->atom;
    double m2 = creal(quad(&c->d, 0.0, 2, c->bp, c->nbp, &ab)) + c->atom_w * c->atom * c->atom;
    double mean = ds_delay_dist_mean(&c->d), var = ds_delay_dist_variance(&c->d);
    /* The quadrature's 1e-14 of int |f| per moment, E[tau^2] ~ mean^2 + var: 1e-12 relative. */
    int ok = fabs(m0 - 1.0) <= 1e-12 && fabs(m1 - mean) <= 1e-12 * mean &&
             fabs(m2 - m1 * m1 - var) <= 1e-12 * (var + mean * mean);
    tu_check(ok, c->name, "moments: mass %.15g, mean %.15g vs %.15g, var %.15g vs %.15g", m0, mean,
             m1, var, m2 - m1 * m1);
}

/* Kolmogorov-Smirnov statistic sup |F_n - F| of sorted x: at each distinct value x against F(x)
 * and just below it against F(x^-) = F(x) - (the atom's weight if x is the atom). */
static double ks_stat(const law_case *c, const double *x, size_t n) {
    double dmax = 0.0;
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j + 1 < n && x[j + 1] == x[i])
            j++;
        double F = ds_delay_dist_cdf(&c->d, x[i]);
        double Fm = F - (c->atom_w > 0.0 && x[i] == c->atom ? c->atom_w : 0.0);
        dmax = fmax(dmax,
                    fmax(fabs((double)(j + 1) / (double)n - F), fabs(Fm - (double)i / (double)n)));
        i = j + 1;
    }
    return dmax;
}

/* The asymptotic critical value at level 0.001 with Stephens' finite-n correction:
 * sqrt(-ln(0.0005) / 2) / (sqrt n + 0.12 + 0.11 / sqrt n). */
static double ks_critical(size_t n) {
    double r = sqrt((double)n);
    return sqrt(-0.5 * log(0.0005)) / (r + 0.12 + 0.11 / r);
}

#define NS 20000

/* Samples over NS unordered pairs: KS (continuous laws), moments within 5 standard errors (the
 * variance's from the sample's fourth central moment), the atom's share within 5 standard
 * errors, and the support. */
static void check_samples(const law_case *c, uint64_t seed, int directed, double *draws) {
    const ds_delay_dist *d = &c->d;
    char name[200];
    double s = 0.0, lo, hi;
    size_t at_atom = 0;
    ds__support(d, 1e-300, &lo, &hi); /* lo: the support's left end */
    int inside = 1;
    for (size_t q = 0; q < NS; q++) {
        draws[q] = directed ? ds_delay_dist_sample_directed(d, seed, q + 7, q)
                            : ds_delay_dist_sample_pair(d, seed, q, q + 1);
        s += draws[q];
        at_atom += c->atom_w > 0.0 && draws[q] == c->atom;
        inside &= isfinite(draws[q]) && draws[q] >= lo &&
                  (ds_delay_dist_pdf(d, draws[q]) > 0.0 || draws[q] == c->atom);
    }
    double mean = s / NS, m2 = 0.0, m4 = 0.0;
    for (size_t q = 0; q < NS; q++) {
        double e = draws[q] - mean;
        m2 += e * e;
        m4 += e * e * e * e;
    }
    m2 /= NS - 1;
    m4 /= NS;
    double em = ds_delay_dist_mean(d), ev = ds_delay_dist_variance(d);
    const char *how = directed ? "directed" : "pairs";
    snprintf(name, sizeof name, "%s: %s, sample moments and support", c->name, how);
    tu_check(fabs(mean - em) <= 5.0 * sqrt(ev / NS) &&
                 fabs(m2 - ev) <= 5.0 * sqrt((m4 - m2 * m2) / NS) && inside,
             name, "mean %.6g vs %.6g, variance %.6g vs %.6g, inside %d", mean, em, m2, ev, inside);
    qsort(draws, NS, sizeof *draws, cmp_double);
    if (c->atom_w > 0.0) {
        double share = (double)at_atom / NS, se = sqrt(c->atom_w * (1.0 - c->atom_w) / NS);
        snprintf(name, sizeof name, "%s: %s, the point mass's share", c->name, how);
        tu_check(fabs(share - c->atom_w) <= 5.0 * se, name, "%.4f vs %.4f", share, c->atom_w);
    }
    /* With an atom the continuous critical value is conservative. */
    double D = ks_stat(c, draws, NS), crit = ks_critical(NS);
    snprintf(name, sizeof name, "%s: %s, Kolmogorov-Smirnov at level 0.001", c->name, how);
    tu_check(D <= crit, name, "D = %.5f > %.5f", D, crit);
}

/* pdf against the central difference of the cdf at 200 points of the support, away from the
 * breakpoints: h = 1e-5 r, r = min(sd, distance to the support's left end), leaves truncation
 * h^2 |f''| / 6 ~ 2e-11 f (f'' ~ f / r^2) and rounding eps max(1, F / h) ~ 2e-11 (f + 1 / sd)
 * (F ~ f r near the end, where the cdf is relative-exact), so 1e-8 (f + 1 / sd) has a margin of
 * 100. */
static void check_pdf(const law_case *c) {
    const ds_delay_dist *d = &c->d;
    double sd = sqrt(ds_delay_dist_variance(d)), worst = 0.0;
    for (int k = 1; k < 200; k++) {
        double x = ds_delay_dist_quantile(d, k / 200.0), near = INFINITY;
        double h = 1e-5 * fmin(sd, x - c->bp[0]);
        for (size_t b = 1; b < c->nbp; b++)
            near = fmin(near, fabs(x - c->bp[b]));
        if (near < 4.0 * h || (c->atom_w > 0.0 && fabs(x - c->atom) < 4.0 * h))
            continue;
        double fd = (ds_delay_dist_cdf(d, x + h) - ds_delay_dist_cdf(d, x - h)) / (2.0 * h);
        double f = ds_delay_dist_pdf(d, x);
        worst = fmax(worst, fabs(fd - f) / (1e-8 * (f + 1.0 / sd)));
    }
    tu_check(worst <= 1.0, c->name, "pdf vs dF/dx: worst %.3g x the tolerance", worst);
}

/* quantile(cdf(x)) = x at the 1/400 .. 399/400 quantiles and far in the tails that the law has;
 * the cdf's error (a few eps relative below 1/2, eps absolute above) moves the quantile by that
 * over the density: 64 eps (|x| + F / f) below 1/2, 64 eps (|x| + 1 / f) above (and for the
 * mixtures, whose truncated components' cdf is absolute only near a cut). */
static void check_quantile(const law_case *c) {
    const ds_delay_dist *d = &c->d;
    double worst = 0.0, wx = 0.0;
    const double tails[] = {1e-300, 1e-100, 1e-30, 1e-10, 1e-4};
    for (int k = -5; k < 405; k++) {
        double u = k < 0 ? tails[k + 5] : k == 0 || k == 400 ? 0.5 : k / 400.0;
        double x = ds_delay_dist_quantile(d, u), F = ds_delay_dist_cdf(d, x);
        double f = ds_delay_dist_pdf(d, x);
        if (!(F > 0.0 && F < 1.0) || !(f > 0.0) || !isfinite(f))
            continue; /* an atom, the support's end, or below the law's smallest tail */
        double back = ds_delay_dist_quantile(d, F);
        /* A Gaussian cut at a bound of positive density has a cdf of absolute precision only. */
        double rel = F <= 0.5 && d->kind != DS_DELAY_MIXTURE ? F : 1.0;
        double tol = 64.0 * EPS * (fabs(x) + rel / f);
        double e = fabs(back - x) / tol;
        if (e > worst) {
            worst = e;
            wx = x;
        }
    }
    tu_check(worst <= 1.0, c->name, "quantile(cdf(x)) = x: worst %.3g x the tolerance at %.17g",
             worst, wx);
}

/* The transform and its derivative against the quadrature at 16 lambda, L(0) = 1 and
 * L'(0) = -E[tau]; the approximation's closed form. */
static void check_laplace(const law_case *c) {
    const ds_delay_dist *d = &c->d;
    const double res[] = {c->relo, 0.0, 0.7, 3.0};
    const double ims[] = {0.0, 1.0, -7.5, 40.0};
    double worst = 0.0, worst_d = 0.0;
    char name[200];
    for (size_t i = 0; i < 4; i++)
        for (size_t j = 0; j < 4; j++) {
            double _Complex lam = res[i] + I * ims[j], l, dl;
            double ab, ab1;
            double _Complex q =
                quad(d, lam, 0, c->bp, c->nbp, &ab) + c->atom_w * cexp(-lam * c->atom);
            double _Complex q1 =
                -quad(d, lam, 1, c->bp, c->nbp, &ab1) - c->atom_w * c->atom * cexp(-lam * c->atom);
            ab += c->atom_w * cabs(cexp(-lam * c->atom));
            ab1 += c->atom_w * c->atom * cabs(cexp(-lam * c->atom));
            if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lam, &l, &dl) != DS_OK) {
                worst = INFINITY;
                continue;
            }
            worst = fmax(worst, cabs(l - q) / ab);
            worst_d = fmax(worst_d, cabs(dl - q1) / ab1);
        }
    /* The quadrature's 1e-14 of int |f| and the closed forms' rounding over pieces each bounded
     * by int |f|: 1e-12 of int |f| (the log-normal's own quadrature is held to the same). */
    printf("  measured, %s: |L - quad| <= %.2g, |dL - quad| <= %.2g of int |f|\n", c->name, worst,
           worst_d);
    snprintf(name, sizeof name, "%s: L and dL/dlambda vs quadrature", c->name);
    tu_check(worst <= 1e-12 && worst_d <= 1e-12, name,
             "worst |L - quad| %.3g, |dL - quad| %.3g of int |f|", worst, worst_d);
    double _Complex l0, dl0;
    ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, 0.0, &l0, &dl0);
    double mean = ds_delay_dist_mean(d);
    snprintf(name, sizeof name, "%s: L(0) = 1, L'(0) = -E[tau]", c->name);
    tu_check(cabs(l0 - 1.0) <= 1e-14 && cabs(dl0 + mean) <= 1e-13 * mean, name,
             "L(0) - 1 = %.3g, L'(0) + E = %.3g", cabs(l0 - 1.0), cabs(dl0 + mean));
    double _Complex lam = 0.4 + 2.0 * I, la, dla;
    double v = ds_delay_dist_variance(d);
    double _Complex want = cexp(-lam * mean + 0.5 * lam * lam * v);
    ds_delay_dist_laplace_eval(d, DS_LAPLACE_APPROX, lam, &la, &dla);
    snprintf(name, sizeof name, "%s: approximation exp(-lambda E + lambda^2 Var / 2)", c->name);
    tu_check(cabs(la - want) <= 1e-15 && cabs(dla - (-mean + lam * v) * want) <= 1e-14, name,
             "%.3g", cabs(la - want));
}

/* ds__delay_cell over cells that cross the breakpoints, against the quadrature (split there). */
static void check_cells(const law_case *c) {
    const ds_delay_dist *d = &c->d;
    double lo = c->bp[0], hi = c->bp[c->nbp - 1], worst = 0.0, tm = 0.0;
    hi = fmin(hi, ds_delay_dist_quantile(d, 1.0 - 1e-15));
    const int ncell = 37;
    for (int k = 0; k < ncell; k++) {
        double a = lo + (hi - lo) * k / ncell, b = lo + (hi - lo) * (k + 1) / ncell, ab;
        if (k == ncell - 1)
            b = hi * 1.01 + 1e-3;
        double bp[50] = {a};
        size_t nb = 1;
        for (size_t q = 0; q < c->nbp; q++)
            if (c->bp[q] > a && c->bp[q] < b)
                bp[nb++] = c->bp[q];
        bp[nb++] = b;
        double qm = creal(quad(d, 0.0, 0, bp, nb, &ab)), q1 = creal(quad(d, 0.0, 1, bp, nb, &ab));
        if (c->atom_w > 0.0 && a <= c->atom && c->atom < b) {
            qm += c->atom_w;
            q1 += c->atom_w * c->atom;
        }
        double m, m1;
        ds__delay_cell(d, a, b, &m, &m1);
        tm += m;
        worst = fmax(worst, fmax(fabs(m - qm), fabs(m1 - q1) / fmax(1.0, b)));
    }
    /* Each cell's quadrature holds 1e-14 of its int |f| and the closed forms difference cdfs of
     * absolute error eps: 1e-13. */
    tu_check(worst <= 1e-13 && fabs(tm - 1.0) <= 1e-12, c->name,
             "cells vs quadrature: worst %.3g, total mass %.17g", worst, tm);
}

/* ---------------------------------------------------------------- the rest */

/* Integer a = n: Q = e^-x sum_{k < n} x^k / k!, P = e^-x sum_{k >= n} x^k / k! (sums of
 * positive terms); a = 1/2: Q = erfc(sqrt x), P = erf(sqrt x). The smaller side (the one formed
 * directly, or the complement of one above about 0.2) within 64 eps (1 + a + x) relative (the
 * prefactor's exponent a log x - x carries eps (a |log x| + x)), at 1800 points. */
static void check_incomplete_gamma(void) {
    double worst = 0.0;
    const double shapes[] = {0.5, 1.0, 2.0, 5.0, 12.0, 30.0};
    for (size_t s = 0; s < 6; s++) {
        double a = shapes[s];
        for (int k = 0; k < 300; k++) {
            double x = a * pow(10.0, -3.0 + 5.0 * k / 300.0), wq, wp;
            if (x > 700.0)
                continue;
            if (a == 0.5) {
                wq = erfc(sqrt(x));
                wp = erf(sqrt(x));
            } else {
                double term = 1.0, sum = 1.0;
                for (int j = 1; j < (int)a; j++)
                    sum += (term *= x / j);
                wq = exp(-x) * sum;
                term *= x / a; /* x^n / n! */
                double tail = 0.0;
                for (int j = (int)a; j < 5000 && term > 1e-30 * tail; j++) {
                    tail += term;
                    term *= x / (j + 1);
                }
                wp = exp(-x) * tail;
            }
            double p, q;
            ds__gamma_pq(a, x, &p, &q);
            double e = wp <= wq ? fabs(p - wp) / wp : fabs(q - wq) / wq;
            worst = fmax(worst, e / (64.0 * EPS * (1.0 + a + x)));
        }
    }
    tu_check(worst <= 1.0, "incomplete gamma vs closed forms (a = 1/2, 1, 2, 5, 12, 30)",
             "worst %.3g x the tolerance", worst);
    /* The gamma quantile's upper tail: Q(k, x(u)) = 1 - u (exact in double) to 1e-12. */
    ds_delay_dist d = law(DS_DELAY_GAMMA);
    double wu = 0.0;
    for (int e = 2; e <= 15; e++) {
        double u = 1.0 - pow(10.0, -e), x = ds_delay_dist_quantile(&d, u), p, q;
        ds__gamma_pq(d.shape, x / d.scale, &p, &q);
        wu = fmax(wu, fabs(q - (1.0 - u)) / (1.0 - u));
    }
    tu_check(wu <= 1e-12, "gamma quantile: upper tail to 1 - u = 1e-15", "worst %.3g", wu);
}

/* tau_ij != tau_ji, both uncorrelated with the unordered draw and with each other, and pure. */
static void check_directed(const law_case *c, uint64_t seed) {
    const ds_delay_dist *d = &c->d;
    double sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0;
    int distinct = 1, pure = 1;
    for (size_t q = 0; q < NS; q++) {
        size_t i = q % 997, j = 997 + q;
        double x = ds_delay_dist_sample_directed(d, seed, i, j);
        double y = ds_delay_dist_sample_directed(d, seed, j, i);
        double z = ds_delay_dist_sample_pair(d, seed, i, j);
        distinct &= x != y && x != z;
        pure &= x == ds_delay_dist_sample_directed(d, seed, i, j) &&
                x != ds_delay_dist_sample_directed(d, seed + 1, i, j);
        sx += x, sy += y, sz += z, sxx += x * x, syy += y * y, szz += z * z;
        sxy += x * y, sxz += x * z;
    }
    double n = NS, vx = sxx - sx * sx / n, vy = syy - sy * sy / n, vz = szz - sz * sz / n;
    double rxy = (sxy - sx * sy / n) / sqrt(vx * vy), rxz = (sxz - sx * sz / n) / sqrt(vx * vz);
    /* Independent draws: r ~ N(0, 1/n); 5 standard errors. */
    tu_check(distinct && pure && fabs(rxy) <= 5.0 / sqrt(n) && fabs(rxz) <= 5.0 / sqrt(n), c->name,
             "directed: distinct %d, pure %d, r(ij, ji) %.4f, r(ij, pair) %.4f", distinct, pure,
             rxy, rxz);
}

typedef struct {
    ds_delay_kind kind;
    const char *key; /* the field to set */
    double value;
    ds_param_id field;
    const char *msg;
} bad_case;

static void set_field(ds_delay_dist *d, const char *key, double v) {
    struct {
        const char *k;
        double *p;
    } map[] = {{"lo", &d->lo},         {"hi", &d->hi},         {"shape", &d->shape},
               {"scale", &d->scale},   {"shift", &d->shift},   {"m", &d->m},
               {"s", &d->s},           {"mean", &d->mean},     {"w", &d->w},
               {"mu1", &d->mu1},       {"sigma1", &d->sigma1}, {"mu2", &d->mu2},
               {"sigma2", &d->sigma2}, {"lower", &d->lower},   {"upper", &d->upper}};
    for (size_t q = 0; q < sizeof map / sizeof map[0]; q++)
        if (!strcmp(map[q].k, key))
            *map[q].p = v;
}

static void check_refusals(void) {
    const bad_case bad[] = {
        {DS_DELAY_UNIFORM, "lo", -1.0, DS_PARAM_DELAY_LAW, "lo: must be finite and >= 0, got -1"},
        {DS_DELAY_UNIFORM, "lo", NAN, DS_PARAM_DELAY_LAW, "lo: must be finite and >= 0, got nan"},
        {DS_DELAY_UNIFORM, "hi", 1.0, DS_PARAM_DELAY_LAW, "hi: must be finite and > lo = 1, got 1"},
        {DS_DELAY_UNIFORM, "hi", INFINITY, DS_PARAM_DELAY_LAW,
         "hi: must be finite and > lo = 1, got inf"},
        {DS_DELAY_UNIFORM, "hi", 1e300, DS_PARAM_DELAY_LAW,
         "hi: the law's mean (5e+299) or variance (inf) is not finite"},
        {DS_DELAY_GAMMA, "shape", -1.0, DS_PARAM_DELAY_LAW,
         "shape: must be finite and > 0, got -1"},
        {DS_DELAY_GAMMA, "shape", 0.0, DS_PARAM_DELAY_LAW, "shape: must be finite and > 0, got 0"},
        {DS_DELAY_GAMMA, "shape", 2e6, DS_PARAM_DELAY_LAW,
         "shape: at most 1e6 (a gamma law that narrow is a Gaussian), got 2e+06"},
        {DS_DELAY_GAMMA, "scale", 0.0, DS_PARAM_DELAY_LAW, "scale: must be finite and > 0, got 0"},
        {DS_DELAY_GAMMA, "shift", -0.5, DS_PARAM_DELAY_LAW,
         "shift: must be finite and >= 0, got -0.5"},
        {DS_DELAY_LOGNORMAL, "m", INFINITY, DS_PARAM_DELAY_LAW, "m: must be finite, got inf"},
        {DS_DELAY_LOGNORMAL, "s", 0.0, DS_PARAM_DELAY_LAW, "s: must be finite and > 0, got 0"},
        {DS_DELAY_LOGNORMAL, "s", 40.0, DS_PARAM_DELAY_LAW,
         "s: the law's mean (inf) or variance (inf) is not finite"},
        {DS_DELAY_LOGNORMAL, "shift", NAN, DS_PARAM_DELAY_LAW,
         "shift: must be finite and >= 0, got nan"},
        {DS_DELAY_EXPONENTIAL, "mean", -2.0, DS_PARAM_DELAY_LAW,
         "mean: must be finite and > 0, got -2"},
        {DS_DELAY_EXPONENTIAL, "shift", -1.0, DS_PARAM_DELAY_LAW,
         "shift: must be finite and >= 0, got -1"},
        {DS_DELAY_MIXTURE, "w", 1.5, DS_PARAM_DELAY_LAW,
         "w: must be finite and in [0, 1], got 1.5"},
        {DS_DELAY_MIXTURE, "mu1", NAN, DS_PARAM_DELAY_LAW, "mu1: must be finite, got nan"},
        {DS_DELAY_MIXTURE, "sigma1", -0.1, DS_PARAM_DELAY_LAW,
         "sigma1: must be finite and >= 0, got -0.1"},
        {DS_DELAY_MIXTURE, "mu2", INFINITY, DS_PARAM_DELAY_LAW, "mu2: must be finite, got inf"},
        {DS_DELAY_MIXTURE, "sigma2", INFINITY, DS_PARAM_DELAY_LAW,
         "sigma2: must be finite and >= 0, got inf"},
        {DS_DELAY_MIXTURE, "mu2", 40.0, DS_PARAM_DELAY_LAW,
         "mu2: the truncation interval [0, 10] holds no probability for component 2 (mu2 = 40, "
         "sigma2 = 0.1)"},
        {DS_DELAY_MIXTURE, "lower", -1.0, DS_PARAM_DELAY_MIN, "must be finite and >= 0, got -1"},
        {DS_DELAY_MIXTURE, "upper", 0.0, DS_PARAM_DELAY_MAX,
         "the truncation interval is empty (delay-max 0)"},
    };
    int ok = 1;
    for (size_t q = 0; q < sizeof bad / sizeof bad[0]; q++) {
        ds_delay_dist d = law(bad[q].kind);
        if (bad[q].kind == DS_DELAY_MIXTURE)
            d.upper = 10.0;
        set_field(&d, bad[q].key, bad[q].value);
        char msg[256];
        ds_param_id f;
        ds_status st = ds_delay_dist_check_field(&d, &f, msg, sizeof msg);
        int good = st == DS_ERR_INVALID && f == bad[q].field && !strcmp(msg, bad[q].msg) &&
                   ds_delay_dist_check(&d) == DS_ERR_INVALID;
        if (!good)
            printf("  %s = %g: status %d field %d \"%s\"\n", bad[q].key, bad[q].value, (int)st,
                   (int)f, msg);
        ok &= good;
    }
    /* A point component outside the interval. */
    ds_delay_dist d = law(DS_DELAY_MIXTURE);
    d.sigma1 = 0.0;
    d.mu1 = 0.5;
    d.lower = 0.6;
    char msg[256];
    ds_param_id f;
    ok &= ds_delay_dist_check_field(&d, &f, msg, sizeof msg) == DS_ERR_INVALID &&
          f == DS_PARAM_DELAY_LAW &&
          !strcmp(msg, "mu1: with sigma1 = 0 it must lie inside [delay-min, delay-max] = "
                       "[0.6, inf], got 0.5");
    tu_check(ok, "every bad parameter refused with its key and reason", "see above");
}

static void check_empirical_refusals(void) {
    const double unsorted[] = {1.0, 3.0, 2.0}, neg[] = {-1.0, 2.0}, inf[] = {1.0, INFINITY},
                 same[] = {2.0, 2.0, 2.0};
    struct {
        const double *x;
        size_t n;
        const char *msg;
    } bad[] = {
        {NULL, 0, "samples: at least 2 measured delays are needed, got 0"},
        {unsorted, 1, "samples: at least 2 measured delays are needed, got 1"},
        {unsorted, 3,
         "samples: must be sorted ascending, but delay 2 (2) is below the one "
         "before it (3)"},
        {neg, 2, "samples: delay 0 is -1; every delay must be finite and >= 0"},
        {inf, 2, "samples: delay 1 is inf; every delay must be finite and >= 0"},
        {same, 3, "samples: all 3 delays are equal (2): that is the fixed law"},
    };
    int ok = 1;
    for (size_t q = 0; q < sizeof bad / sizeof bad[0]; q++) {
        ds_delay_dist d = law(DS_DELAY_EMPIRICAL);
        d.samples = bad[q].x;
        d.nsamples = bad[q].n;
        char msg[256];
        ds_param_id f;
        int good = ds_delay_dist_check_field(&d, &f, msg, sizeof msg) == DS_ERR_INVALID &&
                   f == DS_PARAM_DELAY_LAW && !strcmp(msg, bad[q].msg);
        if (!good)
            printf("  empirical case %zu: \"%s\"\n", q, msg);
        ok &= good;
    }
    tu_check(ok, "empirical: unsorted, short, negative, non-finite, all-equal samples refused",
             "see above");
}

/* The laws' exact ends and the statistics helper. */
static void check_bounds_and_stats(const law_case *cases, size_t n) {
    double lo, hi;
    ds_delay_dist u = law(DS_DELAY_UNIFORM), e = cases[n - 1].d;
    int ok = ds__delay_upper_bound(&u, 1e6) == 3.0 && ds__delay_upper_bound(&e, 1e6) == 4.5;
    ds__support(&u, 1e-13, &lo, &hi);
    ok &= lo == 1.0 && hi == 3.0;
    ds__support(&e, 1e-13, &lo, &hi);
    ok &= lo == 1.0 && hi == 4.5;
    ds_delay_dist g = law(DS_DELAY_GAMMA);
    ok &= ds__delay_upper_bound(&g, 1e4) == ds_delay_dist_quantile(&g, 1.0 - 1e-7);
    ds_delay_dist pm = cases[9].d; /* point 1.5 and N(3, 0.5) on [0, inf) */
    ds_delay_dist c2 = ds__mix_component(&pm, 2);
    ds__support(&pm, 1e-13, &lo, &hi);
    ok &= lo == ds_delay_dist_quantile(&c2, 1e-13) && hi == ds_delay_dist_quantile(&c2, 1 - 1e-13);
    ds_delay_dist two = law(DS_DELAY_MIXTURE);
    two.sigma1 = two.sigma2 = 0.0;
    ds__support(&two, 1e-13, &lo, &hi);
    ok &= lo == 1.0 && hi > 3.0 && hi < 3.0 + 1e-15 && ds__delay_upper_bound(&two, 10) == 3.0;
    double m, m1;
    ds__delay_cell(&two, 3.0, hi, &m, &m1);
    ok &= m == 0.5 && m1 == 1.5;
    tu_check(ok, "support ends and upper bounds: exact for bounded laws and point masses",
             "mismatch");
    const double x[] = {4.0, 1.0, 3.0, 2.0};
    double st[5];
    int sok = ds_delay_samples_stats(x, 4, st) == DS_OK && st[0] == 4.0 && st[1] == 2.5 &&
              fabs(st[2] - sqrt(5.0 / 3.0)) <= 1e-15 && st[3] == 1.0 && st[4] == 4.0 &&
              ds_delay_samples_stats(x, 0, st) == DS_ERR_INVALID;
    tu_check(sok, "ds_delay_samples_stats: count, mean, sd, min, max", "wrong");
}

/* The Gaussian's cell is the mean field's formula of old, bit for bit. */
static void check_gauss_cell(void) {
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.3;
    int ok = 1;
    for (double c = 0.0; c < 4.0; c += 0.01) {
        double e = c + 0.01, m, m1;
        ds__delay_cell(&d, c, e, &m, &m1);
        double mass = ds_delay_dist_cdf(&d, e) - ds_delay_dist_cdf(&d, c);
        double mo =
            d.mu * mass + d.sigma * d.sigma * (ds_delay_dist_pdf(&d, c) - ds_delay_dist_pdf(&d, e));
        ok &= m == mass && m1 == mo;
    }
    tu_check(ok, "Gaussian cell = cdf difference and mu mass + s^2 (pdf(c) - pdf(e)), bitwise",
             "differs");
}

/* The log-normal's transform does not exist for Re lambda < 0. */
static void check_lognormal_domain(void) {
    ds_delay_dist d = law(DS_DELAY_LOGNORMAL);
    double _Complex l;
    tu_check(ds_delay_dist_laplace_eval(&d, DS_LAPLACE_EXACT, -0.1 + 1.0 * I, &l, NULL) ==
                     DS_ERR_INVALID &&
                 isnan(creal(ds_delay_dist_laplace(&d, -0.1))),
             "log-normal: Re lambda < 0 refused (the integral diverges)", "accepted");
    /* Large |Im lambda|: finite and |L| <= 1. */
    int ok = 1;
    for (double y = 100.0; y <= 3000.0; y *= 3.0) {
        double _Complex v = ds_delay_dist_laplace(&d, 0.1 + I * y);
        ok &= isfinite(creal(v)) && isfinite(cimag(v)) && cabs(v) <= 1.0;
    }
    tu_check(ok, "log-normal: finite at |Im lambda| up to 2700", "not finite");
}

/* ---------------------------------------------------------------- rows of draws */

/* ds__uniform0_run against ds__uniform2 one counter at a time, every instruction-set path and
 * step pattern (the varying word in each position, two at once, none), runs of 0 to 37 (the
 * vector loops' tails), seeds with both key words set. */
static uint64_t next64(uint64_t *x) { /* splitmix64: test inputs only */
    uint64_t z = (*x += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

static void check_uniform_runs(void) {
    int ok = 1;
    uint64_t rng = tu_seed();
    double got[40];
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        for (int pat = 0; pat < 16 && ok; pat++)
            for (size_t n = 0; n <= 37 && ok; n += (n < 9 ? 1 : 7)) {
                uint64_t seed = next64(&rng);
                uint32_t base[4], step[4];
                for (int w = 0; w < 4; w++) {
                    base[w] = (uint32_t)next64(&rng);
                    step[w] = (uint32_t)(pat >> w & 1);
                }
                base[1] = 0xfffffffeu; /* the varying word wraps at 2^32 too */
                ds__uniform0_run(seed, DS__TAG_DELAY, base, step, n, got);
                for (size_t q = 0; q < n; q++) {
                    uint32_t c[4];
                    for (int w = 0; w < 4; w++)
                        c[w] = base[w] + step[w] * (uint32_t)q;
                    double u[2];
                    ds__uniform2(seed, DS__TAG_DELAY, c, u);
                    ok &= !memcmp(&u[0], &got[q], sizeof u[0]);
                }
            }
    }
    ds__cpu_force_isa(-1);
    tu_check(ok, "ds__uniform0_run", "differs from ds__uniform2 (some path, pattern or length)");
}

/* ds__delay_row against the samplers, bit for bit, for law d: pair and directed draws (both
 * directions), rows wholly above, wholly below and across the receiver j, every path. */
static void check_rows(const char *name, const ds_delay_dist *d, uint64_t seed) {
    enum { M = 300 };
    double got[M];
    int ok = 1;
    const size_t js[] = {0, 1, 150, 299, 4000};
    const size_t ranges[][2] = {{0, 0}, {0, 1}, {1, 37}, {0, 300}, {151, 149}, {3, 17}};
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        for (size_t a = 0; a < sizeof js / sizeof js[0]; a++)
            for (size_t b = 0; b < sizeof ranges / sizeof ranges[0]; b++)
                for (int mode = 0; mode < 3; mode++) {
                    const size_t j = js[a], i0 = ranges[b][0], n = ranges[b][1];
                    ds__delay_row(d, seed, mode > 0, mode == 2, j, i0, n, got);
                    for (size_t k = 0; k < n; k++) {
                        const size_t i = i0 + k;
                        double want = mode == 0   ? ds_delay_dist_sample_pair(d, seed, i, j)
                                      : mode == 1 ? ds_delay_dist_sample_directed(d, seed, i, j)
                                                  : ds_delay_dist_sample_directed(d, seed, j, i);
                        ok &= !memcmp(&want, &got[k], sizeof want);
                    }
                }
    }
    ds__cpu_force_isa(-1);
    tu_check(ok, name, "ds__delay_row differs from the samplers (some path, row or direction)");
}

static void check_gauss_rows(void) {
    ds_delay_dist d = ds_delay_dist_default();
    d.kind = DS_DELAY_TRUNC_GAUSS;
    d.mu = 2.0;
    d.sigma = 0.5;
    check_rows("rows: truncated Gaussian 2, 0.5 on [0, inf)", &d, 11);
    d.lower = 2.5; /* wholly in the upper tail */
    d.upper = 4.0;
    check_rows("rows: truncated Gaussian on [2.5, 4] (upper tail)", &d, 12);
    d.lower = 0.2; /* wholly in the lower tail */
    d.upper = 1.0;
    check_rows("rows: truncated Gaussian on [0.2, 1] (lower tail)", &d, 13);
    d.sigma = 0.0;
    d.mu = 0.5;
    check_rows("rows: Gaussian with sigma = 0", &d, 14);
    d = ds_delay_dist_default();
    d.kind = DS_DELAY_FIXED;
    check_rows("rows: fixed delay", &d, 15);
}

int main(void) {
    law_case cases[11];
    size_t n = make_cases(cases);
    double *draws = malloc(NS * sizeof *draws);
    if (!draws)
        return 2;
    for (size_t k = 0; k < n; k++) {
        law_case *c = &cases[k];
        char msg[256];
        ds_param_id f;
        tu_check(ds_delay_dist_check_field(&c->d, &f, msg, sizeof msg) == DS_OK &&
                     ds_delay_dist_check(&c->d) == DS_OK,
                 c->name, "refused: %s", msg);
        check_moments(c);
        check_samples(c, 1000 + k, 0, draws);
        check_samples(c, 2000 + k, 1, draws);
        check_pdf(c);
        check_quantile(c);
        check_laplace(c);
        check_cells(c);
        if (c->atom_w == 0.0)
            check_directed(c, 3000 + k);
        char row[300];
        snprintf(row, sizeof row, "rows: %s", c->name);
        check_rows(row, &c->d, 4000 + k);
    }
    check_uniform_runs();
    check_gauss_rows();
    free(draws);
    check_incomplete_gamma();
    check_refusals();
    check_empirical_refusals();
    check_bounds_and_stats(cases, n);
    check_gauss_cell();
    check_lognormal_domain();
    return tu_finish();
}
