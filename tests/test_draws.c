/*
 * test_draws.c - the delay sampler (issue 29): AS 241's normal quantile (src/model/ppnd.h) against
 * an independent oracle, the erfc-based Halley inversion ds__norm_isf (libm's erfc, a different
 * algorithm), over the whole of (0, 1) from 1e-300 to 1 - 2^-53, and at subnormal p against
 * mpmath's values (where erfc loses its digits); the library's own logarithm and exp
 * against libm's; the rows of the own exp, of log(1 - u) and of the empirical law's per-row table
 * bit for bit their scalar functions on every path; the gamma law's interpolated draws
 * (law_qtab.c) against its exact quantile at 10^5 points per shape (0.5, 1, 4, 30), their rows
 * bit for bit the one-at-a-time draws; the set-up on 1, 2, 3 threads (Gaussian and gamma); and
 * 10^6 draws of every law along rows (ds__delay_row, what the set-up and the
 * regenerated stencils call) against the law's cdf (Kolmogorov-Smirnov at level 0.001) and its
 * exact moments (within 5 standard errors), with the rows bit for bit the one-at-a-time sampler on
 * every instruction-set path.
 *
 * Tolerances. ppnd: 48 u |x| (ppnd.h derives 40 u for the evaluation and the approximation) plus
 * the oracle's error: Halley stops on a step <= 1e-16 (1 + |x|), after which the error is the
 * residual's, |dQ| / phi(x) with |dQ| <= 2 u Q(x) (erfc's and p's roundings), and Q / phi <=
 * min(1.26, 1/|x|): 2.6 u absolute; so |ppnd - oracle| <= 48 u |x| + 1e-16 (1 + |x|) + 3 u. log:
 * 4 u (ppnd.h) + libm's 1 u: 5 u relative. exp: 3 u (ppnd.h) + libm's 1 ulp (2 u): 5 u. The
 * table: QT_TOL (laws.h, 1e-13 relative) plus one ulp, at check_table.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"
#include "ppnd.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define U 0x1p-53

/* The oracle's quantile of p from the nearer tail (1 - p exact for p >= 1/2). */
static double oracle(double p) {
    return p < 0.5 ? -ds__norm_isf(p) : ds__norm_isf(1.0 - p);
}

static void check_ppnd(uint64_t *rs) {
    double worst = 0.0, at = 0.0;
    size_t n = 0;
    for (int k = 0; k <= 60000; k++) { /* log-spaced over [1e-300, 1/2], then mirrored */
        double p = pow(10.0, -300.0 + 300.0 * k / 60000.0 - log10(2.0) * (k == 60000));
        double ps[3] = {p, 1.0 - p, tu_uniform(rs)};
        for (int s = 0; s < 3; s++) {
            double q = ps[s];
            if (!(q > 0.0 && q < 1.0))
                continue;
            double x = ds__ppnd(q), r = oracle(q);
            double tol = 48.0 * U * fabs(r) + 1e-16 * (1.0 + fabs(r)) + 3.0 * U;
            double e = fabs(x - r) / tol;
            n++;
            if (e > worst) {
                worst = e;
                at = q;
            }
        }
    }
    double ends[2] = {0x1p-1022, 1.0 - 0x1p-53};
    for (int s = 0; s < 2; s++) {
        double x = ds__ppnd(ends[s]), r = oracle(ends[s]);
        double e = fabs(x - r) / (48.0 * U * fabs(r) + 1e-16 * (1.0 + fabs(r)) + 3.0 * U);
        if (e > worst) {
            worst = e;
            at = ends[s];
        }
    }
    /* Subnormal p, where erfc (and so the oracle) loses digits: the quantiles of 2^-e to 25
     * digits from mpmath (50 digits, findroot on log(erfc(-x / sqrt 2) / 2) = log p). */
    const double sub_e[4] = {1074, 1060, 1040, 1023};
    const double sub_x[4] = {-38.46740561714434625078436, -38.21447827207490965541691,
                             -37.85022577227168299851528, -37.5378360955760527312435};
    for (int s = 0; s < 4; s++) {
        double p = ldexp(1.0, -(int)sub_e[s]), x = ds__ppnd(p);
        double e = fabs(x - sub_x[s]) / (48.0 * U * fabs(sub_x[s]));
        if (e > worst) {
            worst = e;
            at = p;
        }
    }
    tu_check(worst <= 1.0, "AS 241 quantile within its bound of the erfc oracle over (0, 1)",
             "worst %.3g of the bound at p = %.17g", worst, at);
    printf("# ppnd: %zu points, worst error %.3f of the bound (at p = %.3g)\n", n, worst, at);
    tu_check(isnan(ds__ppnd(0.0)) && isnan(ds__ppnd(1.0)) && isnan(ds__ppnd(NAN)),
             "AS 241 quantile: NaN outside (0, 1)", "not NaN");
}

static void check_log(uint64_t *rs) {
    double worst = 0.0, at = 0.0;
    for (int k = 0; k < 200000; k++) {
        /* every binade from the subnormals up, and [1/2, 2] densely (near 1: m close to 1) */
        double x = k % 2 ? ldexp(0.5 + tu_uniform(rs), (int)(tu_uniform(rs) * 2100.0) - 1075)
                         : 0.5 + 1.5 * tu_uniform(rs);
        if (!(x > 0.0))
            continue;
        double l = log(x), e = fabs(ds__log_pos(x) - l) / (5.0 * U * fabs(l));
        if (l != 0.0 && e > worst) {
            worst = e;
            at = x;
        }
    }
    tu_check(worst <= 1.0 && ds__log_pos(1.0) == 0.0, "own log within 5 ulp of libm's",
             "worst %.3g of the bound at x = %.17g", worst, at);
}

/* The own exp against libm's: ppnd.h derives 3 u relative for ds__exp, libm's is within 1 ulp
 * (2 u relative): 5 u; below 2^-1022 the result is rounded to a subnormal once, so within the
 * same relative bound plus 2^-1073 (our rounding's half ulp of 2^-1074, libm's one ulp). Exact:
 * exp(0) = 1, the ends (inf, 0, NaN). */
static void check_exp(uint64_t *rs) {
    double worst = 0.0, at = 0.0;
    for (int k = 0; k < 400000; k++) {
        /* [-746, 710] uniformly, and [-1, 1] densely */
        double y = k % 2 ? -746.0 + 1456.0 * tu_uniform(rs) : 2.0 * tu_uniform(rs) - 1.0;
        double e = exp(y), tol = 5.0 * U * e + 0x1p-1073;
        double err = isinf(e) ? (isinf(ds__exp(y)) ? 0.0 : 2.0) : fabs(ds__exp(y) - e) / tol;
        if (err > worst) {
            worst = err;
            at = y;
        }
    }
    tu_check(worst <= 1.0, "own exp within 5 u of libm's over [-746, 710]",
             "worst %.3g of the bound at y = %.17g", worst, at);
    printf("# exp: worst error %.3f of the bound (at y = %.17g)\n", worst, at);
    tu_check(ds__exp(0.0) == 1.0 && ds__exp(710.0) == INFINITY && ds__exp(-746.0) == 0.0 &&
                 isnan(ds__exp(NAN)) && ds__exp(-INFINITY) == 0.0,
             "own exp: 1 at 0, inf, 0 and NaN at the ends", "not so");
}

/* The rows of the own exp, of c - b log(1 - u) and of the empirical law's table against their
 * scalar functions, bit for bit, on every instruction-set path, including the rows' second
 * passes (|y| > 708: overflow, subnormal results; u below 2^-54, where 1 - u rounds to 1). */
static void check_rows(uint64_t *rs) {
    enum { N = 4099 };
    static double y[N], x[N], u[N];
    for (size_t k = 0; k < N; k++) {
        y[k] = k % 7 == 0 ? -760.0 + 1480.0 * tu_uniform(rs) : 6.0 * tu_uniform(rs) - 3.0;
        u[k] = k % 5 == 0 ? ldexp(tu_uniform(rs), -(int)(k % 70)) : tu_uniform(rs);
        u[k] = u[k] > 0.0 ? u[k] : 0x1p-60;
    }
    int same_exp = 1, same_log = 1;
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        memcpy(x, y, sizeof x);
        ds__exp_row(x, N, 0.25, 1.5, 0.5);
        for (size_t k = 0; k < N; k++)
            same_exp &= !memcmp(&x[k], &(double){0.5 + ds__exp(0.25 + 1.5 * y[k])}, sizeof *x);
        memcpy(x, u, sizeof x);
        ds__log1m_row(x, N, 2.0, 0.5);
        for (size_t k = 0; k < N; k++)
            same_log &= x[k] == 0.5 - 2.0 * ds__log1m(u[k]);
    }
    ds__cpu_force_isa(-1);
    tu_check(same_exp, "own exp's rows bit for bit the scalar exp on every path", "differ");
    tu_check(same_log, "log(1 - u)'s rows bit for bit the scalar function on every path", "differ");
    /* The empirical law's table: ties at the smallest and the largest value, inside, and none. */
    static const double s1[] = {1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.5, 3.0, 3.0};
    static const double s2[] = {0.5, 0.7, 0.7, 0.7, 0.9, 1.3, 1.3, 2.0};
    static const double s3[] = {0.0, 4.0};
    static const double s4[] = {0.2, 0.3, 0.3, 0.3, 0.3};
    const double *sets[4] = {s1, s2, s3, s4};
    const size_t lens[4] = {9, 8, 2, 5};
    int same_emp = 1;
    ds_delay_dist d = ds_delay_dist_default();
    d.kind = DS_DELAY_EMPIRICAL;
    for (int q = 0; q < 4; q++) {
        d.samples = sets[q];
        d.nsamples = lens[q];
        for (size_t k = 0; k < N; k++) /* also exactly at the knots' ranks t = j / 2 */
            u[k] = k % 3 == 0 ? (double)(k % (2 * lens[q] - 1)) / (2.0 * (double)(lens[q] - 1))
                              : tu_uniform(rs);
        for (size_t k = 0; k < N; k++)
            u[k] = u[k] > 0.0 && u[k] < 1.0 ? u[k] : 0.5;
        memcpy(x, u, sizeof x);
        ds__law_empirical.quantile_run(&d, x, N);
        for (size_t k = 0; k < N; k++)
            same_emp &= x[k] == ds__law_empirical.quantile(&d, u[k]);
    }
    tu_check(same_emp, "empirical law: the run's table bit for bit the per-draw quantile",
             "differ");
}

/* A law's interpolated draws (law_qtab.c) against its exact quantile at 10^5 points: a third
 * log-spaced in u over [2^-54, 1/2], a third the same in 1 - u (the draws' range: u in [2^-54,
 * 1 - 2^-53]), a third uniform; within QT_TOL (laws.h: the build checks QT_TOL / 4 at the
 * extrema of every piece, where a Chebyshev interpolant's error peaks) relative to the quantile
 * less the law's shift, plus one ulp of the quantile (the rounding of shift + scale Q in the draw
 * and in the exact quantile). Also: the law has a table (it was built and met the bound). */
static void check_table(const char *name, const ds_delay_dist *d, const double *key, int nkey,
                        uint64_t *rs) {
    const ds__law *law = ds__law_of(d->kind);
    law->draw(d, 0.3); /* builds the table */
    size_t pieces = ds__qtab_cached_pieces(d->kind, key, nkey);
    double worst = 0.0, at = 0.0, shift = d->kind == DS_DELAY_GAMMA ? d->shift : 0.0;
    for (int k = 0; k < 100000; k++) {
        double v = -54.0 * tu_uniform(rs),
               u = k % 3 == 0   ? ldexp(1.0, (int)floor(v)) * (1.0 + tu_uniform(rs)) / 2.0
                   : k % 3 == 1 ? 1.0 - ldexp(1.0, (int)floor(v) - 1) * (1.0 + tu_uniform(rs))
                                : tu_uniform(rs);
        if (!(u >= 0x1p-54 && u < 1.0))
            continue;
        /* plus one ulp of q: the two roundings of shift + scale Q, the draw's and the exact's */
        double q = law->quantile(d, u), ulp = nextafter(fabs(q), INFINITY) - fabs(q);
        double e = fabs(law->draw(d, u) - q) / (QT_TOL * fabs(q - shift) + ulp);
        if (e > worst) {
            worst = e;
            at = u;
        }
    }
    /* The rows on every path against the one-at-a-time draw, bit for bit, at u of every binade
     * and below the table (u < 2^-54, the exact quantile's). */
    enum { NR = 2000 };
    double ur[NR], xr[NR];
    int same = 1;
    for (int k = 0; k < NR; k++)
        ur[k] = k % 4 == 0   ? ldexp(0.5 + 0.5 * tu_uniform(rs), -(k % 80) - 1)
                : k % 4 == 1 ? 1.0 - ldexp(0.5 + 0.5 * tu_uniform(rs), -(k % 52) - 1)
                             : tu_uniform(rs);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        memcpy(xr, ur, sizeof xr);
        law->quantile_run(d, xr, NR);
        for (int k = 0; k < NR; k++)
            same &= !memcmp(&xr[k], &(double){law->draw(d, ur[k])}, sizeof *xr);
    }
    ds__cpu_force_isa(-1);
    char what[200];
    snprintf(what, sizeof what, "%s: table rows bit for bit the draws on every path", name);
    tu_check(same, what, "differ");
    snprintf(what, sizeof what, "%s: interpolated draws within 1e-13 of the exact quantile", name);
    tu_check(worst <= 1.0 && pieces > 0, what, "worst %.3g of the bound at u = %.17g, %zu pieces",
             worst, at, pieces);
    printf("# %s: table of %zu pieces, worst error %.3f of the bound (at u = %.3g)\n", name, pieces,
           worst, at);
}

/* The truncated Gaussian (mu, sigma) on [lo, hi] at v by libm (erfc and the erfc-based Halley
 * inversion ds__norm_isf: not AS 241), in *tol the bound of its distance to the library's draw:
 * the two probabilities p whose normal quantile is taken (each from erfc within 1 ulp, combined
 * with v in 2 - 3 roundings: 4 u each; and the draw's v, a product with the rounded 1 / w, within
 * 3 u of the v = u / w here) differ by at most 12 u relative to the side's mass (p itself, from
 * the upper tail when the interval lies above mu, else p below 1/2 and 1 above), which moves the
 * quantile by |dp| / phi(z); then check_ppnd's bound between AS 241 and the oracle at one p, and
 * the roundings of mu + sigma z (2 u |tau|); the clamp to [lo, hi] shrinks distances. */
static double tg_oracle(double mu, double sigma, double lo, double hi, double v, double *tol) {
    *tol = 0.0;
    if (sigma == 0.0)
        return mu;
    const double r2 = 0.70710678118654752440;
    double al = (lo - mu) / sigma, be = isinf(hi) ? INFINITY : (hi - mu) / sigma, z, dp;
    if (al >= 0.0) { /* the interval in the upper tail: masses above the bounds */
        double qa = 0.5 * erfc(al * r2), qb = isinf(be) ? 0.0 : 0.5 * erfc(be * r2);
        double p = qa - v * (qa - qb);
        z = ds__norm_isf(p);
        dp = 12.0 * U * p;
    } else {
        double pa = 0.5 * erfc(-al * r2), pb = isinf(be) ? 1.0 : 0.5 * erfc(-be * r2);
        double p = pa + v * (pb - pa);
        z = oracle(p);
        dp = 12.0 * U * (p < 0.5 ? p : 1.0);
    }
    double tau = mu + sigma * z, phi = 0.39894228040143267794 * exp(-0.5 * z * z);
    *tol = sigma * (48.0 * U * fabs(z) + 1e-16 * (1.0 + fabs(z)) + 3.0 * U + dp / phi) +
           2.0 * U * fabs(tau);
    tau = tau < lo ? lo : tau;
    return tau > hi ? hi : tau;
}

/* The mixture's draws by composition (law_mixture.c): at u < w component 1's quantile at u / w,
 * else component 2's at (u - w) / (1 - w), u' clamped to the uniforms' range [2^-54, 1 - 2^-53],
 * against tg_oracle at the u' computed here; u at every scale, both tails, and at and next to w
 * (u = w itself: component 2 at u' = 0, clamped); w = 0 and 1, a point mass (drawn exactly), a
 * component whose interval lies in its upper tail. The rows on every path bit for bit the
 * one-at-a-time draws at the same u. */
static void check_mixture(uint64_t *rs) {
    struct {
        double w, mu1, s1, mu2, s2, lo, hi;
    } cs[5] = {{0.3, 1.0, 0.1, 3.0, 0.1, 0.0, INFINITY},
               {0.3, 1.0, 0.1, 2.5, 0.0, 0.0, INFINITY},
               {0.6, 0.5, 0.1, 3.0, 0.4, 1.0, 3.2},
               {0.0, 1.0, 0.1, 3.0, 0.1, 0.0, INFINITY},
               {1.0, 1.0, 0.1, 3.0, 0.1, 0.0, INFINITY}};
    enum { NU = 6000 };
    static double us[NU], xr[NU];
    double worst = 0.0, at = 0.0;
    int same = 1, point = 1;
    for (int c = 0; c < 5; c++) {
        ds_delay_dist d = ds_delay_dist_default();
        d.kind = DS_DELAY_MIXTURE;
        d.w = cs[c].w;
        d.mu1 = cs[c].mu1;
        d.sigma1 = cs[c].s1;
        d.mu2 = cs[c].mu2;
        d.sigma2 = cs[c].s2;
        d.lower = cs[c].lo;
        d.upper = cs[c].hi;
        tu_check(ds_delay_dist_check(&d) == DS_OK, "mixture case valid", "case %d", c);
        for (int k = 0; k < NU; k++) {
            double g = tu_uniform(rs), u;
            switch (k % 4) {
            case 0:
                u = g;
                break;
            case 1:
                u = ldexp(0.5 + 0.5 * g, -(k % 54) - 1);
                break;
            case 2:
                u = 1.0 - ldexp(0.5 + 0.5 * g, -(k % 52) - 1);
                break;
            default: /* w and its neighbours, up to 40 ulps away */
                u = d.w;
                for (int q = 0; q < k % 41; q++)
                    u = nextafter(u, k % 2 ? 0.0 : 1.0);
            }
            us[k] = fmin(fmax(u, 0x1p-54), 0x1.fffffffffffffp-1);
        }
        for (int k = 0; k < NU; k++) {
            double u = us[k], v;
            int second = !(u < d.w);
            v = second ? (u - d.w) / (1.0 - d.w) : u / d.w;
            v = fmin(fmax(v, 0x1p-54), 0x1.fffffffffffffp-1);
            double tol, o = second ? tg_oracle(d.mu2, d.sigma2, d.lower, d.upper, v, &tol)
                                   : tg_oracle(d.mu1, d.sigma1, d.lower, d.upper, v, &tol);
            double x = ds__law_mixture.draw(&d, u);
            double e = fabs(x - o) / (tol > 0.0 ? tol : 0x1p-1074);
            if (!(e <= worst)) {
                worst = e;
                at = u;
            }
            if (c == 1 && second)
                point &= x == d.mu2;
        }
        for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
            if (!ds__cpu_force_isa(isa))
                continue;
            memcpy(xr, us, sizeof xr);
            ds__law_mixture.quantile_run(&d, xr, NU);
            for (int k = 0; k < NU; k++)
                same &= !memcmp(&xr[k], &(double){ds__law_mixture.draw(&d, us[k])}, sizeof *xr);
        }
        ds__cpu_force_isa(-1);
    }
    tu_check(worst <= 1.0, "mixture: draws the component quantiles at u / w and (u - w) / (1 - w)",
             "worst %.3g of the bound at u = %.17g", worst, at);
    printf("# mixture composition: worst error %.3f of the bound (at u = %.17g)\n", worst, at);
    tu_check(point, "mixture: a point-mass component drawn exactly", "not its location");
    tu_check(same, "mixture: rows bit for bit the draws on every path", "differ");
}

/* The draws are by inversion, so the KS statistic against an exact cdf is the uniforms' own (the
 * same for every law, up to the quantile's and the cdf's rounding): the test checks that the
 * uniforms are uniform and that cdf(quantile(u)) = u over the whole sample, law by law. */
static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* 10^6 draws per law. */
#define ND 1000000

/* KS statistic of sorted x against d's cdf (continuous laws). */
static double ks_stat(const ds_delay_dist *d, const double *x, size_t n) {
    double dmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        double F = ds_delay_dist_cdf(d, x[i]);
        dmax = fmax(dmax, fmax(fabs((double)(i + 1) / (double)n - F), fabs(F - (double)i / n)));
    }
    return dmax;
}

/* 10^6 draws of d along one row (links (i, 0), i = 1 ... 10^6): moments within 5 standard errors,
 * KS at level 0.001 (Stephens' critical value, as test_laws.c), the row against the one-at-a-time
 * sampler (the first 3000 links) on every instruction-set path. */
static void check_law(const char *name, const ds_delay_dist *d, double *x, size_t nd) {
    char what[200];
    int same = 1;
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        ds__delay_row(d, 77, 0, 0, 0, 1, 3000, x);
        for (size_t k = 0; k < 3000; k++)
            same &= x[k] == ds_delay_dist_sample_pair(d, 77, k + 1, 0);
    }
    ds__cpu_force_isa(-1);
    snprintf(what, sizeof what, "%s: rows bit for bit the sampler on every path", name);
    tu_check(same, what, "differ");
    ds__delay_row(d, 77, 0, 0, 0, 1, nd, x);
    double s = 0.0;
    for (size_t k = 0; k < nd; k++)
        s += x[k];
    double mean = s / nd, m2 = 0.0, m4 = 0.0;
    for (size_t k = 0; k < nd; k++) {
        double e = x[k] - mean;
        m2 += e * e;
        m4 += e * e * e * e;
    }
    m2 /= nd - 1;
    m4 /= nd;
    double em = ds_delay_dist_mean(d), ev = ds_delay_dist_variance(d);
    snprintf(what, sizeof what, "%s: %zu draws, mean and variance within 5 standard errors", name,
             nd);
    tu_check(fabs(mean - em) <= 5.0 * sqrt(ev / nd) &&
                 fabs(m2 - ev) <= 5.0 * sqrt((m4 - m2 * m2) / nd),
             what, "mean %.8g vs %.8g, variance %.8g vs %.8g", mean, em, m2, ev);
    qsort(x, nd, sizeof *x, cmp_double);
    double D = ks_stat(d, x, nd), r = sqrt((double)nd);
    double crit = sqrt(-0.5 * log(0.0005)) / (r + 0.12 + 0.11 / r);
    snprintf(what, sizeof what, "%s: %zu draws, Kolmogorov-Smirnov at level 0.001", name, nd);
    tu_check(D <= crit, what, "D = %.6f > %.6f", D, crit);
    printf("# %s: mean %.8f (exact %.8f), variance %.8f (exact %.8f), KS D = %.6f (critical "
           "%.6f)\n",
           name, mean, em, m2, ev, D, crit);
}

/* Gaussian rows whose interval lies in one tail (ppnd_row.c's tail-only loop): bit for bit the
 * one-at-a-time sampler on every path, with every r = sqrt(-log p) below AS 241's switch at 5,
 * every r above (6.7 sigma out), both in one chunk (6.5 sigma), and p subnormal (37.5 sigma out);
 * intervals in the upper and in the lower tail. */
static void check_tail_rows(void) {
    const double out[5] = {2.0, 6.5, 6.7, 20.0, 37.5};
    enum { NL = 4000 };
    static double xr[NL];
    int same = 1;
    for (int q = 0; q < 10; q++) {
        ds_delay_dist d = ds_delay_dist_default();
        d.mu = 40.0;
        d.sigma = 1.0;
        if (q < 5) {
            d.lower = d.mu + out[q];
        } else {
            d.upper = d.mu - out[q - 5];
        }
        same &= ds_delay_dist_check(&d) == DS_OK;
        for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
            if (!ds__cpu_force_isa(isa))
                continue;
            ds__delay_row(&d, 5, 0, 0, 0, 1, NL, xr);
            for (size_t k = 0; k < NL; k++)
                same &= !memcmp(&xr[k], &(double){ds_delay_dist_sample_pair(&d, 5, k + 1, 0)},
                                sizeof *xr) &&
                        xr[k] >= d.lower && xr[k] <= d.upper;
        }
        ds__cpu_force_isa(-1);
    }
    tu_check(same, "Gaussian rows with the interval in one tail: bit for bit the sampler",
             "differ");
}

/* The set-up (issue 29 item 2) on 1, 2 and 3 threads, stored and regenerated stencils, symmetric
 * and directed Gaussian draws, a linear history: the same mean delay (against the sum of the
 * one-at-a-time sampler in the set-up's order: rows j, links i != j in increasing i) and the same
 * state after 32 steps, bit for bit. */
static void check_setup_threads(void) {
    for (int c = 0; c < 3; c++) /* 2: symmetric gamma draws (a table the threads share) */
        for (int regen = 0; regen < 2; regen++) {
            int asym = c == 1;
            ds_params p = ds_params_default();
            p.n = 300;
            p.delay.sigma = 0.3;
            if (c == 2) {
                p.delay.kind = DS_DELAY_GAMMA;
                p.delay.shape = 4.5 + regen; /* a table the first thread to draw builds */
            }
            p.asymmetric_draws = asym;
            p.history = DS_HISTORY_LINEAR;
            p.stencils = regen ? DS_STENCILS_REGENERATE : DS_STENCILS_STORED;
            double ref[1200], got[1200], mean0 = 0.0;
            int same = 1;
            for (int th = 1; th <= 3; th++) {
                p.threads = th;
                ds_swarm *s = NULL;
                ds_stop_reason why;
                if (ds_swarm_create(&p, &s) != DS_OK ||
                    ds_swarm_integrate(s, 32 * p.dt, NULL, NULL, &why) != DS_OK) {
                    same = 0;
                    ds_swarm_free(s);
                    break;
                }
                ds_swarm_positions(s, th == 1 ? ref : got);
                ds_swarm_velocities(s, (th == 1 ? ref : got) + 600);
                double m = ds_swarm_delay_mean(s);
                if (th == 1)
                    mean0 = m;
                else
                    same &= !memcmp(ref, got, sizeof ref) && m == mean0;
                ds_swarm_free(s);
            }
            double sum = 0.0;
            for (size_t j = 0; j < p.n; j++) {
                double r = 0.0;
                for (size_t i = asym ? 0 : j + 1; i < p.n; i++)
                    if (i != j)
                        r += asym ? ds_delay_dist_sample_directed(&p.delay, p.delay_seed, i, j)
                                  : ds_delay_dist_sample_pair(&p.delay, p.delay_seed, i, j);
                sum += r;
            }
            double links = asym ? 300.0 * 299.0 : 0.5 * 300.0 * 299.0;
            char what[160];
            snprintf(what, sizeof what,
                     "set-up on 1, 2, 3 threads (%s %s draws, %s stencils): same bits, mean delay",
                     asym ? "directed" : "symmetric", c == 2 ? "gamma" : "Gaussian",
                     regen ? "regenerated" : "stored");
            tu_check(same && mean0 == sum / links, what, "same %d, mean %.17g vs %.17g", same,
                     mean0, sum / links);
        }
}

static const double emp_x[] = {1.0, 1.12, 1.3,  1.31, 1.45, 1.6, 1.7,  1.7, 1.82, 1.9, 2.0, 2.05,
                               2.1, 2.2,  2.25, 2.3,  2.4,  2.5, 2.55, 2.6, 2.7,  2.8, 3.0, 3.4};

int main(void) {
    uint64_t rs = tu_seed();
    check_ppnd(&rs);
    check_log(&rs);
    check_exp(&rs);
    check_rows(&rs);
    check_mixture(&rs);
    check_tail_rows();
    const double shapes[4] = {0.5, 1.0, 4.0, 30.0};
    for (int q = 0; q < 4; q++) {
        ds_delay_dist g = ds_delay_dist_default();
        g.kind = DS_DELAY_GAMMA;
        g.shape = shapes[q];
        g.shift = q == 2 ? 0.0 : 0.25;
        char name[64];
        snprintf(name, sizeof name, "gamma shape %g", shapes[q]);
        check_table(name, &g, &g.shape, 1, &rs);
    }
    check_setup_threads();
    double *x = malloc(ND * sizeof *x);
    if (!tu_check(x != NULL, "allocation", "no memory"))
        return tu_finish();
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.15; /* the paper's: mu 2, truncated to [0, inf) */
    check_law("Gaussian mu 2, sigma 0.15 on [0, inf)", &d, x, ND);
    d.sigma = 0.5;
    d.lower = 1.0;
    d.upper = 2.2;
    check_law("Gaussian mu 2, sigma 0.5 on [1, 2.2]", &d, x, ND);
    d.lower = 3.0; /* the interval in the upper tail */
    d.upper = INFINITY;
    check_law("Gaussian mu 2, sigma 0.5 on [3, inf)", &d, x, ND);
    d.lower = 0.0; /* in the lower tail */
    d.upper = 0.8;
    check_law("Gaussian mu 2, sigma 0.5 on [0, 0.8]", &d, x, ND);
    d = ds_delay_dist_default();
    d.kind = DS_DELAY_UNIFORM;
    check_law("uniform [1, 3]", &d, x, ND);
    d.kind = DS_DELAY_GAMMA;
    check_law("gamma shape 4, scale 0.5", &d, x, ND);
    d.kind = DS_DELAY_LOGNORMAL;
    check_law("lognormal log 2, 0.25", &d, x, ND);
    d.kind = DS_DELAY_EXPONENTIAL;
    check_law("exponential mean 2", &d, x, ND);
    d.kind = DS_DELAY_MIXTURE;
    check_law("mixture 0.5 N(1, 0.1) + 0.5 N(3, 0.1)", &d, x, ND);
    d.w = 0.4; /* overlapping components (the draw not monotone in u), both cut */
    d.mu1 = 2.0;
    d.sigma1 = 0.5;
    d.mu2 = 2.5;
    d.sigma2 = 0.2;
    d.lower = 1.0;
    d.upper = 2.8;
    check_law("mixture 0.4 N(2, 0.5) + 0.6 N(2.5, 0.2) on [1, 2.8]", &d, x, ND);
    d.kind = DS_DELAY_EMPIRICAL;
    d.samples = emp_x;
    d.nsamples = sizeof emp_x / sizeof emp_x[0];
    check_law("empirical (24 samples, a tie)", &d, x, ND);
    free(x);
    return tu_finish();
}
