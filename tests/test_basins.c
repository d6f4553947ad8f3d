/*
 * test_basins.c - where a probability curve crosses 1/2 (ds_crossing_fit, src/ensemble/basins.c)
 * on synthetic data with a known crossing, and its standard error against the spread of the
 * estimate over independent replicates; the separated, the falling and the flat curves; bad input.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm_ensemble.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { M = 16 };

/* k[q] ~ Binomial(n, p(x_q)), p(x) = 1 / (1 + exp(-(x - x0) / w)), from a splitmix state. */
static void draw(uint64_t *st, const double *x, double x0, double w, uint64_t n, uint64_t *k) {
    for (int q = 0; q < M; q++) {
        double p = 1.0 / (1.0 + exp(-(x[q] - x0) / w));
        k[q] = 0;
        for (uint64_t t = 0; t < n; t++)
            k[q] += tu_uniform(st) < p;
    }
}

static void test_known_crossing(void) {
    double x[M];
    uint64_t k[M], n[M];
    for (int q = 0; q < M; q++) {
        x[q] = 0.02 * q; /* 0 .. 0.3 */
        n[q] = 40;
    }
    /* Replicates of a logistic curve crossing at x0 = 0.12 with width w = 0.03: the estimates'
     * mean is x0 within 4 standard errors of the mean (the MLE's bias at 640 trials is far
     * below it), and their standard deviation matches the mean stated se within 15% (a sample sd
     * of 400 replicates has a relative sd of 1/sqrt(800) = 3.5%; the delta method's error at
     * this size is a few %). */
    const double x0 = 0.12, w = 0.03;
    uint64_t st = 12345;
    double sum = 0, sum2 = 0, sesum = 0;
    int logistic = 0, reps = 400;
    for (int r = 0; r < reps; r++) {
        draw(&st, x, x0, w, 40, k);
        double xh, se;
        ds_crossing_method m;
        ds_crossing_fit(x, k, n, M, &xh, &se, &m);
        logistic += m == DS_CROSSING_LOGISTIC;
        sum += xh;
        sum2 += xh * xh;
        sesum += se;
    }
    double mean = sum / reps, sd = sqrt((sum2 - reps * mean * mean) / (reps - 1));
    double se_mean = sesum / reps;
    printf("# crossing: mean %.5f (true %.2f), sd %.5f, mean se %.5f, %d of %d logistic\n", mean,
           x0, sd, se_mean, logistic, reps);
    tu_check(logistic == reps, "a smooth curve: the logistic fit every time", "%d", logistic);
    tu_check(fabs(mean - x0) < 4.0 * sd / sqrt(reps), "the fitted crossing is unbiased",
             "mean %.6f, tolerance %.6f", mean, 4.0 * sd / sqrt(reps));
    tu_check(fabs(se_mean / sd - 1.0) < 0.15, "the stated standard error matches the spread",
             "se %.6f sd %.6f", se_mean, sd);
    /* unordered input gives the same answer */
    double xs[M], a, b, sa, sb;
    uint64_t ks[M], ns[M];
    ds_crossing_method ma, mb;
    draw(&st, x, x0, w, 40, k);
    for (int q = 0; q < M; q++) {
        xs[q] = x[M - 1 - q];
        ks[q] = k[M - 1 - q];
        ns[q] = 40;
    }
    ds_crossing_fit(x, k, n, M, &a, &sa, &ma);
    ds_crossing_fit(xs, ks, ns, M, &b, &sb, &mb);
    tu_check(a == b && sa == sb && ma == mb, "the points' order does not matter", "%g %g", a, b);
}

static void test_special_curves(void) {
    const double x[5] = {0.0, 0.1, 0.2, 0.3, 0.4};
    const uint64_t n[5] = {10, 10, 10, 10, 10};
    double xh, se;
    ds_crossing_method m;
    /* Separated: 0 of 10 up to 0.1, 10 of 10 from 0.2: no finite maximum of the likelihood; the
     * interpolated crossing 0.15 with se = 0.1 / sqrt(12). */
    const uint64_t sep[5] = {0, 0, 10, 10, 10};
    ds_crossing_fit(x, sep, n, 5, &xh, &se, &m);
    tu_check(m == DS_CROSSING_INTERPOLATED && fabs(xh - 0.15) < 1e-15 &&
                 fabs(se - 0.1 / sqrt(12.0)) < 1e-15,
             "separated data: the interpolated crossing", "%s %g %g", ds_crossing_method_name(m),
             xh, se);
    /* 0, 3, 7, 10 of 10 at 0, 0.1, 0.2, 0.3: symmetric about 0.15 (p(0.15 + d) = 1 - p(0.15 -
     * d)), so is the likelihood, and its maximum is at 0.15 to the fit's convergence */
    const uint64_t sym[4] = {0, 3, 7, 10};
    ds_crossing_fit(x, sym, n, 4, &xh, &se, &m);
    tu_check(m == DS_CROSSING_LOGISTIC && fabs(xh - 0.15) < 1e-9 && se > 0.0 && se < 0.1,
             "a symmetric curve: the logistic crossing at its centre", "%s %.12g %g",
             ds_crossing_method_name(m), xh, se);
    const uint64_t flat[5] = {0, 1, 2, 1, 0}, falling[5] = {10, 9, 5, 1, 0},
                   high[5] = {6, 8, 9, 10, 10};
    ds_crossing_fit(x, flat, n, 5, &xh, &se, &m);
    tu_check(m == DS_CROSSING_NONE && isnan(xh) && isnan(se), "never reaching 1/2: none", "%s",
             ds_crossing_method_name(m));
    ds_crossing_fit(x, falling, n, 5, &xh, &se, &m);
    tu_check(m == DS_CROSSING_NONE, "a falling curve has no upward crossing", "%s",
             ds_crossing_method_name(m));
    ds_crossing_fit(x, high, n, 5, &xh, &se, &m);
    tu_check(m == DS_CROSSING_NONE, "above 1/2 from the start: no crossing within the data", "%s",
             ds_crossing_method_name(m));
    /* points without trials are ignored */
    const uint64_t n0[5] = {10, 0, 10, 10, 10}, k0[5] = {0, 0, 10, 10, 10};
    ds_crossing_fit(x, k0, n0, 5, &xh, &se, &m);
    tu_check(m == DS_CROSSING_INTERPOLATED && fabs(xh - 0.1) < 1e-15,
             "a point without trials is skipped", "%s %g", ds_crossing_method_name(m), xh);
    const uint64_t bad[5] = {0, 11, 10, 10, 10};
    const double xn[5] = {0.0, NAN, 0.2, 0.3, 0.4};
    tu_check(ds_crossing_fit(x, bad, n, 5, &xh, &se, &m) == DS_ERR_INVALID &&
                 ds_crossing_fit(xn, sep, n, 5, &xh, &se, &m) == DS_ERR_INVALID &&
                 ds_crossing_fit(NULL, sep, n, 5, &xh, &se, &m) == DS_ERR_INVALID,
             "k > n, a NaN abscissa, NULL: refused", "-");
    tu_check(ds_crossing_fit(x, sep, n, 0, &xh, &se, &m) == DS_OK && m == DS_CROSSING_NONE,
             "no points: no crossing", "%s", ds_crossing_method_name(m));
}

int main(void) {
    test_known_crossing();
    test_special_curves();
    return tu_finish();
}
