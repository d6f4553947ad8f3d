/*
 * test_law_match.c - ds_delay_dist_with_moments: every law it accepts comes back with exactly
 * the requested mean and standard deviation (its exact moments from ds_delay_dist_mean and
 * ds_delay_dist_variance, an independent code path), keeps what the header says it keeps, and
 * refuses what it cannot match with the parameter named.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "testutil.h"

#include "delayswarm.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Relative agreement of two moments; the closed forms lose a few ulps in sqrt, log1p and the
 * square: 1e-13 is hundreds of ulps. */
static int close_rel(double a, double b) {
    return fabs(a - b) <= 1e-13 * fmax(1.0, fabs(b));
}

static void check_law(const char *name, ds_delay_dist d, double mean, double sd) {
    ds_delay_dist out;
    ds_param_id f;
    char msg[200];
    ds_status st = ds_delay_dist_with_moments(&d, mean, sd, &out, &f, msg, sizeof msg);
    double m = st == DS_OK ? ds_delay_dist_mean(&out) : NAN;
    double s = st == DS_OK ? sqrt(ds_delay_dist_variance(&out)) : NAN;
    char what[160];
    snprintf(what, sizeof what, "%s at mean %g, sd %g: exact moments match", name, mean, sd);
    tu_check(st == DS_OK && ds_delay_dist_check(&out) == DS_OK && close_rel(m, mean) &&
                 close_rel(s, sd),
             what, "st %d (%s) mean %.17g sd %.17g", (int)st, msg, m, s);
}

static void refused(const char *name, ds_delay_dist d, double mean, double sd, ds_param_id want) {
    ds_delay_dist out;
    memset(&out, 0x5a, sizeof out);
    unsigned char before[sizeof out];
    memcpy(before, &out, sizeof out);
    ds_param_id f = DS_PARAM_NONE;
    char msg[200] = "";
    ds_status st = ds_delay_dist_with_moments(&d, mean, sd, &out, &f, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && f == want && msg[0] && !memcmp(before, &out, sizeof out), name,
             "st %d field %d msg '%s'", (int)st, (int)f, msg);
}

int main(void) {
    ds_delay_dist base = ds_delay_dist_default();
    ds_delay_dist u = base, g = base, ln = base, ex = base, mx = base, fx = base, emp = base;
    u.kind = DS_DELAY_UNIFORM;
    g.kind = DS_DELAY_GAMMA;
    g.shift = 0.5;
    ln.kind = DS_DELAY_LOGNORMAL;
    ln.shift = 0.25;
    ex.kind = DS_DELAY_EXPONENTIAL;
    mx.kind = DS_DELAY_MIXTURE;
    mx.upper = INFINITY;
    fx.kind = DS_DELAY_FIXED;
    emp.kind = DS_DELAY_EMPIRICAL;
    const double sds[] = {0.05, 0.2, 0.5};
    for (int k = 0; k < 3; k++) {
        check_law("uniform", u, 2.0, sds[k]);
        check_law("gamma", g, 2.0, sds[k]);
        check_law("lognormal", ln, 2.0, sds[k]);
        check_law("exponential", ex, 2.0, sds[k]);
    }
    /* The mixture's components far above 0 (mu 5 +- 1, sd 0.1..0.2): truncation at 0 is below
     * 1e-40 of the mass, so the untruncated match is the exact one. */
    mx.mu1 = 4.0;
    mx.mu2 = 6.0;
    check_law("mixture", mx, 5.0, 0.8);
    {
        ds_delay_dist out;
        ds_delay_dist_with_moments(&mx, 5.0, 0.8, &out, NULL, NULL, 0);
        double ratio0 = mx.sigma1 / (mx.mu2 - mx.mu1), ratio1 = out.sigma1 / (out.mu2 - out.mu1);
        tu_check(out.w == mx.w && close_rel(ratio1, ratio0), "mixture keeps w and its shape",
                 "w %g ratio %g vs %g", out.w, ratio1, ratio0);
    }
    {
        ds_delay_dist out;
        ds_delay_dist_with_moments(&g, 2.0, 0.3, &out, NULL, NULL, 0);
        tu_check(out.shift == 0.5 && out.kind == DS_DELAY_GAMMA, "gamma keeps its shift",
                 "shift %g", out.shift);
        ds_delay_dist gs = base;
        ds_delay_dist_with_moments(&gs, 2.5, 0.3, &out, NULL, NULL, 0);
        tu_check(out.kind == DS_DELAY_TRUNC_GAUSS && out.mu == 2.5 && out.sigma == 0.3,
                 "Gaussian: mu and sigma are its parameters", "mu %g sigma %g", out.mu, out.sigma);
        ds_delay_dist_with_moments(&u, 2.0, 0.0, &out, NULL, NULL, 0);
        tu_check(out.kind == DS_DELAY_FIXED && out.mu == 2.0, "sd 0: a fixed delay at the mean",
                 "kind %d mu %g", (int)out.kind, out.mu);
    }
    refused("uniform below 0", u, 0.5, 0.5, DS_PARAM_SIGMA);
    refused("exponential sd > mean", ex, 1.0, 1.5, DS_PARAM_SIGMA);
    refused("gamma mean at its shift", g, 0.5, 0.1, DS_PARAM_MU);
    refused("fixed with a spread", fx, 2.0, 0.1, DS_PARAM_SIGMA);
    refused("empirical", emp, 2.0, 0.1, DS_PARAM_DELAY_KIND);
    refused("negative mean", u, -1.0, 0.1, DS_PARAM_MU);
    refused("non-finite sd", u, 2.0, NAN, DS_PARAM_SIGMA);
    return tu_finish();
}
