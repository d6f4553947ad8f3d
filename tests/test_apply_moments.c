/*
 * test_apply_moments.c - ds_delay_dist_apply_moments, the one rule of mu and sigma that runs,
 * sweeps and the Python package share: the Gaussian takes them as its parameters; every other
 * law it moves comes back with exactly the given mean and sd (its exact moments from
 * ds_delay_dist_mean and ds_delay_dist_variance, an independent code path), keeping its own
 * moment where one is not given; what it cannot move is refused with the parameter named and
 * the law left as it was; a matrix, nothing given or an invalid law pass unchanged.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "testutil.h"

#include "delayswarm.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The moments of a moved law pass through at most about ten correctly rounded operations (the
 * match's sqrt, log1p, squares and products, then the closed-form moments' exp, products and
 * sqrt), each within half an ulp, and the sd's relative error is amplified at most by
 * (mean / sd)^2 <= 1600 for the laws below (the gamma's shape M^2/sd^2, the log-normal's
 * log1p((sd/M)^2)): 10 * 1600 ulps bounds it. */
#define TOL (10.0 * 1600.0 * DBL_EPSILON)

static int close_rel(double a, double b) {
    return fabs(a - b) <= TOL * fmax(1.0, fabs(b));
}

/* Moves d to (mean, sd) with the given flags and compares the exact moments with the target:
 * the given value, or the law's own before the move. */
static void moved(const char *name, ds_delay_dist d, int mg, double mean, int sg, double sd) {
    const double want_m = mg ? mean : ds_delay_dist_mean(&d);
    const double want_s = sg ? sd : sqrt(ds_delay_dist_variance(&d));
    ds_param_id f = DS_PARAM_COUNT;
    char msg[200] = "x";
    ds_status st = ds_delay_dist_apply_moments(&d, mg, mean, sg, sd, &f, msg, sizeof msg);
    const double m = ds_delay_dist_mean(&d), s = sqrt(ds_delay_dist_variance(&d));
    char what[200];
    snprintf(what, sizeof what, "%s moved to mean %g%s, sd %g%s", name, want_m, mg ? "" : " (own)",
             want_s, sg ? "" : " (own)");
    tu_check(st == DS_OK && f == DS_PARAM_NONE && !msg[0] && ds_delay_dist_check(&d) == DS_OK &&
                 close_rel(m, want_m) && close_rel(s, want_s),
             what, "st %d (%s) mean %.17g sd %.17g", (int)st, msg, m, s);
}

static void refused(const char *name, ds_delay_dist d, int mg, double mean, int sg, double sd,
                    ds_param_id want) {
    const ds_delay_dist before = d;
    ds_param_id f = DS_PARAM_NONE;
    char msg[200] = "";
    ds_status st = ds_delay_dist_apply_moments(&d, mg, mean, sg, sd, &f, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && f == want && msg[0] && !memcmp(&before, &d, sizeof d), name,
             "st %d field %d (%s) msg '%s'", (int)st, (int)f, ds_param_name(f), msg);
}

/* Passed through: DS_OK, no field, the law bit for bit as it was. */
static void unchanged(const char *name, ds_delay_dist d, int mg, double mean, int sg, double sd) {
    const ds_delay_dist before = d;
    ds_param_id f = DS_PARAM_COUNT;
    ds_status st = ds_delay_dist_apply_moments(&d, mg, mean, sg, sd, &f, NULL, 0);
    tu_check(st == DS_OK && f == DS_PARAM_NONE && !memcmp(&before, &d, sizeof d), name,
             "st %d field %d", (int)st, (int)f);
}

int main(void) {
    const ds_delay_dist base = ds_delay_dist_default();
    ds_delay_dist u = base, g = base, ln = base, ex = base, mx = base, fx = base, emp = base;
    u.kind = DS_DELAY_UNIFORM;
    g.kind = DS_DELAY_GAMMA;
    g.shift = 0.5;
    ln.kind = DS_DELAY_LOGNORMAL;
    ln.shift = 0.25;
    ex.kind = DS_DELAY_EXPONENTIAL;
    mx.kind = DS_DELAY_MIXTURE;
    mx.upper = INFINITY;
    mx.mu1 = 4.0; /* far above 0: the truncation at 0 is below 1e-40 of the mass */
    mx.mu2 = 6.0;
    fx.kind = DS_DELAY_FIXED;
    emp.kind = DS_DELAY_EMPIRICAL;
    static const double measured[] = {1.0, 1.5, 2.0, 3.0};
    emp.samples = measured;
    emp.nsamples = 4;
    const double sds[] = {0.05, 0.2, 0.5};
    for (int k = 0; k < 3; k++) {
        moved("uniform", u, 1, 2.0, 1, sds[k]);
        moved("gamma", g, 1, 2.0, 1, sds[k]);
        moved("lognormal", ln, 1, 2.0, 1, sds[k]);
        moved("exponential", ex, 1, 2.0, 1, sds[k]);
    }
    moved("mixture", mx, 1, 5.0, 1, 0.8);
    moved("gamma, mean only", g, 1, 3.0, 0, 0.0);
    moved("uniform, sd only", u, 0, 0.0, 1, 0.1);
    moved("lognormal, sd only", ln, 0, 0.0, 1, 0.3);
    moved("mixture, mean only", mx, 1, 7.0, 0, 0.0);
    moved("fixed, mean only", fx, 1, 3.5, 0, 0.0);
    moved("fixed, sd 0", fx, 1, 1.5, 1, 0.0);
    {
        ds_delay_dist gs = base;
        ds_status st = ds_delay_dist_apply_moments(&gs, 1, 2.5, 1, 0.3, NULL, NULL, 0);
        tu_check(st == DS_OK && gs.kind == DS_DELAY_TRUNC_GAUSS && gs.mu == 2.5 && gs.sigma == 0.3,
                 "Gaussian: mu and sigma are its parameters", "mu %g sigma %g", gs.mu, gs.sigma);
        gs = base;
        ds_delay_dist_apply_moments(&gs, 0, 9.0, 1, 0.4, NULL, NULL, 0);
        tu_check(gs.mu == base.mu && gs.sigma == 0.4, "Gaussian: only what is given",
                 "mu %g sigma %g", gs.mu, gs.sigma);
        ds_delay_dist uz = u;
        ds_delay_dist_apply_moments(&uz, 1, 2.0, 1, 0.0, NULL, NULL, 0);
        tu_check(uz.kind == DS_DELAY_FIXED && uz.mu == 2.0, "sd 0: a fixed delay at the mean",
                 "kind %d mu %g", (int)uz.kind, uz.mu);
    }
    refused("uniform below 0", u, 1, 0.5, 1, 0.5, DS_PARAM_SIGMA);
    refused("exponential sd > mean", ex, 1, 1.0, 1, 1.5, DS_PARAM_SIGMA);
    refused("gamma mean at its shift", g, 1, 0.5, 1, 0.1, DS_PARAM_MU);
    refused("fixed with a spread", fx, 1, 2.0, 1, 0.1, DS_PARAM_SIGMA);
    refused("empirical", emp, 1, 2.0, 1, 0.1, DS_PARAM_DELAY_KIND);
    refused("negative mean", u, 1, -1.0, 1, 0.1, DS_PARAM_MU);
    refused("non-finite sd", u, 1, 2.0, 1, NAN, DS_PARAM_SIGMA);
    {
        ds_param_id f = DS_PARAM_COUNT;
        char msg[100] = "";
        ds_status st = ds_delay_dist_apply_moments(NULL, 1, 2.0, 1, 0.1, &f, msg, sizeof msg);
        tu_check(st == DS_ERR_INVALID && f == DS_PARAM_NONE && msg[0], "NULL law refused",
                 "st %d field %d", (int)st, (int)f);
    }
    ds_delay_dist mat = base, bad = g;
    mat.kind = DS_DELAY_MATRIX;
    bad.shape = -1.0;
    unchanged("nothing given", g, 0, 9.0, 0, 9.0);
    unchanged("a delay matrix", mat, 1, 2.0, 1, 0.1);
    unchanged("an invalid law (its own check names it)", bad, 1, 2.0, 1, 0.1);
    return tu_finish();
}
