/*
 * test_stability_map.c - ds_stability_map_compute (src/ensemble/stability_map.c): the grid equals
 * one ds_stability_compute per cell in grid order, does not depend on the thread count, refuses a
 * bad cell before any work (naming the cell and the field), reports a cell that cannot be
 * computed as an error (never a NaN row), and stops when the cancel callback says so.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int calls_left;
/* Allows calls_left cells, then asks to stop (one thread at a time in the test: threads 1). */
static int cancel_after(void *ctx) {
    (void)ctx;
    return calls_left-- <= 0;
}

/* A gamma law (shift 0.5 + Gamma(4, 0.25), mean 1.5, smallest mean 1) moved to each cell's mu:
 * the cells equal ds_stability_compute at shift = mu - 1.5, bit for bit with 1 and 2 threads;
 * a cell below the smallest mean is refused up front naming it and mu. */
static void other_law(void) {
    const double a[] = {0.3, 1.0, 2.0}, mu[] = {1.0, 1.5, 2.5, 3.0};
    const size_t na = 3, nmu = 4, n = na * nmu;
    ds_stability_map_params p = ds_stability_map_params_default();
    p.delay.kind = DS_DELAY_GAMMA;
    p.delay.shape = 4;
    p.delay.scale = 0.25;
    p.delay.shift = 0.5;
    p.na = na;
    p.nmu = nmu;
    p.a = a;
    p.mu = mu;
    ds_stability_cell c1[12], c2[12];
    p.threads = 1;
    ds_status s1 = ds_stability_map_compute(&p, c1, NULL, NULL);
    p.threads = 2;
    ds_status s2 = ds_stability_map_compute(&p, c2, NULL, NULL);
    int same = 1, direct = 1, counts = 0;
    for (size_t q = 0; q < n; q++) {
        ds_stability_params sp = ds_stability_params_default();
        sp.a = a[q % na];
        sp.delay = p.delay;
        sp.shift = mu[q / na] - 1.5;
        ds_stability_result r;
        ds_status st = ds_stability_compute(&sp, &r);
        direct &= st == DS_OK && c1[q].status == DS_OK && c1[q].unstable == r.unstable &&
                  c1[q].max_re == creal(r.root[0]);
        same &= c2[q].status == c1[q].status && c2[q].unstable == c1[q].unstable &&
                memcmp(&c2[q].max_re, &c1[q].max_re, sizeof(double)) == 0;
        counts += c1[q].unstable;
    }
    tu_check(
        s1 == DS_OK && s2 == DS_OK && direct && same && counts > 0,
        "gamma law moved to each cell's mean: the cells of ds_stability_compute, the same with "
        "1 and 2 threads",
        "status %d %d direct %d same %d", s1, s2, direct, same);
    const double mu_bad[] = {1.5, 0.9};
    p.mu = mu_bad;
    p.nmu = 2;
    size_t cell = 0;
    ds_param_id field = DS_PARAM_NONE;
    char msg[300] = "";
    ds_status sc = ds_stability_map_check(&p, &cell, &field, msg, sizeof msg);
    tu_check(sc == DS_ERR_INVALID && cell == na && field == DS_PARAM_MU &&
                 strstr(msg, "negative delays"),
             "gamma law: a cell at mean 0.9 (delays from -0.1) refused up front, field mu",
             "check %d cell %zu field %d '%s'", sc, cell, field, msg);
}

int main(void) {
    const double a[] = {0.5, 1.0, 2.0, 3.0}, mu[] = {0.5, 1.25, 2.0};
    const size_t na = 4, nmu = 3, n = na * nmu;
    ds_stability_map_params p = ds_stability_map_params_default();
    p.delay.sigma = 0.2;
    p.na = na;
    p.nmu = nmu;
    p.a = a;
    p.mu = mu;
    ds_stability_cell c1[12], c2[12];
    size_t failed = 99;
    ds_stop_reason why;
    p.threads = 1;
    ds_status s1 = ds_stability_map_compute(&p, c1, &failed, &why);
    p.threads = 2;
    ds_status s2 = ds_stability_map_compute(&p, c2, NULL, NULL);
    int same = 1, direct = 1, counts = 0;
    for (size_t q = 0; q < n; q++) {
        ds_stability_params sp = ds_stability_params_default();
        sp.a = a[q % na];
        sp.delay = p.delay;
        sp.delay.mu = mu[q / na];
        ds_stability_result r;
        ds_status st = ds_stability_compute(&sp, &r);
        direct &= st == DS_OK && c1[q].status == DS_OK && c1[q].unstable == r.unstable &&
                  c1[q].max_re == creal(r.root[0]) && c1[q].nodes == r.nodes;
        same &= c2[q].status == c1[q].status && c2[q].unstable == c1[q].unstable &&
                memcmp(&c2[q].max_re, &c1[q].max_re, sizeof(double)) == 0;
        counts += c1[q].unstable;
    }
    tu_check(s1 == DS_OK && why == DS_STOP_FINISHED && direct && counts > 0,
             "grid equals ds_stability_compute cell by cell, in grid order", "status %d, reason %d",
             s1, why);
    tu_check(s2 == DS_OK && same, "the same cells, bit for bit, with 1 and 2 threads", "differ");

    /* A cell outside the domain is refused before any work, with its index and field. */
    const double mu_bad[] = {0.5, 1e308, 2.0};
    ds_stability_map_params pb = p;
    pb.mu = mu_bad;
    size_t cell = 0;
    ds_param_id field = DS_PARAM_NONE;
    char msg[300] = "";
    ds_status sc = ds_stability_map_check(&pb, &cell, &field, msg, sizeof msg);
    ds_status sb = ds_stability_map_compute(&pb, c1, &failed, &why);
    tu_check(sc == DS_ERR_INVALID && cell == na && field == DS_PARAM_MU && strstr(msg, "nodes") &&
                 sb == DS_ERR_INVALID && failed == na,
             "a cell with mu = 1e308 is refused up front (cell 4, field mu)",
             "check %d cell %zu field %d msg '%s'", sc, cell, field, msg);

    /* A computable-looking cell whose roots do not agree within DS_STABILITY_MAX_NODES is an
     * error naming the cell, its max_re NaN and its work bounded: a = 2, sigma = 12 (mu = 2), whose
     * rounds disagree with the reference LAPACK and with OpenBLAS (tests/test_stability.c says
     * why: eigenfunctions beyond what doubles resolve). On a LAPACK build where it converges,
     * the cell is ds_stability_compute's result (said as a note), never a NaN row. */
    const double a1[] = {2.0}, mu1[] = {2.0};
    ds_stability_map_params pf = ds_stability_map_params_default();
    pf.delay.sigma = 12.0;
    pf.na = 1;
    pf.nmu = 1;
    pf.a = a1;
    pf.mu = mu1;
    pf.threads = 2;
    ds_stability_cell cf[1];
    ds_status sf = ds_stability_map_compute(&pf, cf, &failed, &why);
    ds_stability_params spa;
    ds_stability_result ra;
    ds_stability_map_cell_params(&pf, 0, &spa);
    ds_status sa = ds_stability_compute(&spa, &ra);
    if (sa == DS_OK)
        printf("note a=2 sigma=12 converges with this LAPACK: the failed-cell case is not met\n");
    tu_check(sa == DS_OK
                 ? sf == DS_OK && cf[0].status == DS_OK && cf[0].max_re == creal(ra.root[0]) &&
                       cf[0].nodes == ra.nodes
                 : sf == DS_ERR_NOT_FOUND && failed == 0 && cf[0].status == DS_ERR_NOT_FOUND &&
                       isnan(cf[0].max_re) && cf[0].nodes == 0 && why == DS_STOP_FINISHED,
             "a cell that cannot be computed (a = 2, sigma = 12) is an error, not a NaN row",
             "status %d failed %zu cell status %d (alone: %d)", sf, failed, cf[0].status, sa);

    /* Cancel after 5 cells: DS_OK, interrupted, cells 0..4 computed, the rest not. */
    p.threads = 1;
    p.cancel = cancel_after;
    calls_left = 5;
    ds_status si = ds_stability_map_compute(&p, c1, &failed, &why);
    int done = 0, undone = 0;
    for (size_t q = 0; q < n; q++) {
        done += c1[q].status == DS_OK;
        undone += c1[q].status == DS_ERR_STATE && isnan(c1[q].max_re);
    }
    tu_check(si == DS_OK && why == DS_STOP_INTERRUPTED && done == 5 && undone == 7 &&
                 c1[4].status == DS_OK && c1[5].status == DS_ERR_STATE,
             "cancel after 5 cells: interrupted, 5 computed, 7 marked not computed",
             "status %d reason %d done %d undone %d", si, why, done, undone);
    p.cancel = NULL;
    p.na = 0;
    tu_check(ds_stability_map_compute(&p, c1, NULL, NULL) == DS_ERR_INVALID, "empty grid refused",
             "accepted");
    other_law();
    return tu_finish();
}
