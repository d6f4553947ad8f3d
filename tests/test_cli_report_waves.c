/*
 * test_cli_report_waves.c - the report's section "What the stable solutions are"
 * (cli/paper/report_waves*.c):
 *   - the section's JSON against an independent recomputation: the page's own `wave --continue`
 *     command for realisation 1 (its argument vector from report_waves_words, at N = 12 instead
 *     of 50 to stay fast) is run through the built executable, read back with report_wave_read,
 *     and checked against fresh waves found by Newton from the collapsed start (not continued)
 *     and their spectra, through the library: <dr> and the certified count at a point of the
 *     branch, and, where the branch reports a loss of stability, a stable wave just below
 *     sigma_c and an unstable one just above (where it reports none: a stable wave at its last
 *     spectrum). Nothing depends on where this realisation's delays put sigma_c;
 *   - the page's `simulate --lyapunov` command read back (state, K exponents, window);
 *   - the verdict follows the numbers: fabricated result files (waves stable throughout, then
 *     all losing stability below Fig. 2's crossing, then half of them; a ring with a positive
 *     exponent) flip its wording, and its counts are those of the files.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "paper/childproc.h"
#include "delayswarm.h"
#include "options.h"
#include "paper/report.h"
#include "run_simulation.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_TEST "12"

/* Runs the page's step k (argument vector from report_waves_words at N = 12) into path. */
static int run_step(size_t k, const char *path) {
    const char *cli = getenv("DS_CLI");
    const char *words[48];
    char *argv[50], msg[256] = "";
    size_t n = report_waves_words(k, 0, N_TEST, words, 47);
    if (!cli || n >= 47)
        return -1;
    argv[0] = (char *)cli;
    for (size_t q = 0; q <= n; q++)
        argv[q + 1] = (char *)words[q];
    argv[n + 1] = NULL;
    cli_spawn_io io = cli_spawn_io_default();
    io.stdout_path = path;
    return cli_run(argv, &io, 0, msg, sizeof msg);
}

/* A fresh wave of realisation 1 at sigma (Newton from the collapsed start), its <dr> and the
 * certified count of unstable roots; 0 when found and certified. */
static int fresh(double sigma, double *dr, int *unstable) {
    cli_run_opts r;
    cli_run_opts_default(&r);
    r.p.n = (size_t)atoi(N_TEST);
    r.p.delay.sigma = sigma;
    r.p.delay_seed = 1;
    ds_wave_system sys;
    ds_wave w = {0};
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    int rc = -1;
    if (res && ds_wave_system_from_params(&r.p, &sys, NULL, NULL, 0) == DS_OK) {
        if (ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, NULL, 0) == DS_OK &&
            ds_wave_spectrum(&sys, w.rho, w.omega, &sp, res, NULL, NULL, NULL, NULL, NULL, 0) ==
                DS_OK) {
            *dr = w.mean_distance;
            *unstable = res->unstable;
            rc = 0;
        }
        ds_wave_release(&w);
        ds_wave_system_release(&sys);
    }
    free(res);
    return rc;
}

/* The page's continuation of realisation 1 against fresh waves. */
static void check_recomputation(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/waves_1.json", dir);
    int rc = run_step(0, path);
    report_wave w = {.seed = 1};
    report_wave_read(path, &w);
    tu_check(rc == 0 && w.read && w.n >= 2 && w.sigma[0] == 0.0 && isfinite(w.checked_to),
             "the page's wave command runs and its JSON is read", "rc %d, read %d, %zu points", rc,
             w.read, w.n);
    if (!w.read)
        return;
    /* A point with a spectrum inside the branch (not the first: sigma = 0 is a non-isolated
     * collapsed state whose Newton tolerance differs). Both waves satisfy max |g| <= 1e-10
     * (ds_wave_options_default); their <dr> may differ by the Jacobian's condition number times
     * that: 1e-6 allows a condition number up to 1e4, an isolated wave away from a fold. */
    size_t q = 0;
    for (size_t k = 1; k < w.n; k++)
        if (w.unstable[k] >= 0 && w.sigma[k] < 0.5 * w.checked_to + 0.25 && !q)
            q = k;
    double dr = NAN;
    int un = -1, found = q > 0 && fresh(w.sigma[q], &dr, &un) == 0;
    tu_check(found && fabs(dr - w.dr[q]) <= 1e-6 && un == w.unstable[q],
             "a point of the branch is the fresh wave at its sigma",
             "sigma %.4f: <dr> %.10g against %.10g, unstable %d against %d", q ? w.sigma[q] : NAN,
             dr, q ? w.dr[q] : NAN, un, q ? w.unstable[q] : -9);
    if (strcmp(w.loss, "none") != 0) {
        /* 0.01 in sigma: ten times the continuation's step refinement near the loss at N = 12
         * and still far from the next crossing (Hopf pairs of one branch lie > 0.02 apart). */
        double below = NAN, above = NAN;
        int ub = -1, ua = -1;
        int ok = isfinite(w.sigma_c) && fresh(w.sigma_c - 0.01, &below, &ub) == 0 &&
                 fresh(w.sigma_c + 0.01, &above, &ua) == 0;
        tu_check(ok && ub == 0 && ua > 0, "sigma_c: stable just below, unstable just above",
                 "loss %s at %.4f: %d unstable below, %d above", w.loss, w.sigma_c, ub, ua);
    } else {
        found = fresh(w.checked_to, &dr, &un) == 0;
        tu_check(found && un == 0,
                 "stable throughout: the fresh wave at the last spectrum is stable",
                 "sigma %.4f: %d unstable", w.checked_to, un);
    }
}

/* The page's first Lyapunov command read back. */
static void check_lyap(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/lyap.json", dir);
    int rc = run_step(report_waves_nwaves(0), path);
    report_lyap l;
    report_lyap_read(path, &l);
    tu_check(rc == 0 && l.read && l.k == 8 && l.t1 == 100 && l.t2 == 300 && l.seed == 1 &&
                 fabs(l.sigma - 0.1) < 1e-12 && l.state[0] != '\0',
             "the page's Lyapunov command runs and its JSON is read",
             "rc %d, read %d, k %zu, window (%g, %g), state '%s'", rc, l.read, l.k, l.t1, l.t2,
             l.state);
}

/* ---------------------------------------------------------------- fabricated results */

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* waves_S.json for the quick plan's 3 realisations, loss[k] at sigma_c[k]; lyap_1_SIGMA.json of
 * three ring runs with leading exponent l1 (l1 < 0: 0.001, and each run left the ring once). */
static void fabricate(const char *dir, const char *const loss[3], const double sc[3], double l1) {
    char path[512], text[2048];
    for (int k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s/waves_%d.json", dir, k + 1);
        if (!strcmp(loss[k], "none")) /* stable at both spectra, the last at 0.49 */
            snprintf(text, sizeof text,
                     "{\"N\":50,\"continuation\":{\"param\":\"sigma\",\"end\":\"range\","
                     "\"loss\":\"none\",\"param_c\":null,\"folds\":[],\"hopf\":[],\"points\":["
                     "{\"param\":0,\"mean_distance\":0,\"unstable\":0},"
                     "{\"param\":0.25,\"mean_distance\":0.05},"
                     "{\"param\":0.49,\"mean_distance\":0.1,\"unstable\":0}]}}");
        else /* lost at sc[k] */
            snprintf(text, sizeof text,
                     "{\"N\":50,\"continuation\":{\"param\":\"sigma\",\"end\":\"range\","
                     "\"loss\":\"%s\",\"param_c\":%.17g,\"folds\":[],\"hopf\":[%.17g],"
                     "\"points\":[{\"param\":0,\"mean_distance\":0,\"unstable\":0},"
                     "{\"param\":0.49,\"mean_distance\":0.1,\"unstable\":2}]}}",
                     loss[k], sc[k], sc[k]);
        write_file(path, text);
    }
    const char *sig[] = {"0.1", "0.3", "0.5"};
    for (int k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s/lyap_1_%s.json", dir, sig[k]);
        snprintf(text, sizeof text,
                 "{\"state\":\"ring\",\"ring_exits\":0,\"compact_exits\":0,\"lyapunov\":{"
                 "\"exponents\":[%.17g,-0.001,-0.3],"
                 "\"stderr\":[0.0005,0.0005,0.001],\"window\":[100,300]},\"parameters\":"
                 "{\"sigma\":%s,\"delay_seed\":1}}",
                 l1 < 0 ? 0.001 : l1, sig[k]);
        if (l1 < 0) { /* the run left the ring once */
            char *e = strstr(text, "\"ring_exits\":0");
            if (e)
                e[strlen("\"ring_exits\":")] = '1';
        }
        write_file(path, text);
    }
}

/* Fig. 2's P(ring): 0 up to 0.025, 0.9 at 0.05, 1 after (a crossing of 1/2 near 0.036). */
static void fig2_points(report_values *v, report_point *pts) {
    for (size_t q = 0; q < 21; q++) {
        double s = 0.025 * (double)q;
        pts[q] = (report_point){s, s < 0.03 ? 0.0 : s < 0.06 ? 0.9 : 1.0, 0, 1};
    }
    v->points = pts;
    v->npoints = 21;
}

static void verdict_of(const char *dir, const char *const loss[3], const double sc[3], double l1,
                       char *buf, size_t len, report_waves_summary *s) {
    static report_values v; /* large: off the stack */
    report_point pts[21];
    report_values_init(&v);
    fabricate(dir, loss, sc, l1);
    report_waves_read(dir, &v);
    fig2_points(&v, pts);
    report_waves_summarise(&v, s);
    report_waves_verdict(s, buf, len);
    v.points = NULL;
    report_values_free(&v);
}

static void check_verdict(const char *dir) {
    static char text[8192];
    report_waves_summary s;
    const char *const none[3] = {"none", "none", "none"};
    const char *const hopf[3] = {"hopf", "hopf", "fold"};
    const char *const half[3] = {"hopf", "none", "none"};
    const double early[3] = {0.02, 0.03, 0.025}, late[3] = {0.3, 0, 0};
    verdict_of(dir, none, late, 0.001, text, sizeof text, &s);
    tu_check(s.waves == 3 && s.stable == 3 && s.ring_runs == 3 && s.ring_positive == 0 &&
                 strstr(text, "a change of basins between two stable states") &&
                 !strstr(text, "losing stability") && strstr(text, "3 of 3") &&
                 strstr(text, "attracting: a stable state"),
             "verdict: stable waves and an attracting ring are a change of basins", "%s", text);
    verdict_of(dir, hopf, early, 0.001, text, sizeof text, &s);
    tu_check(s.lost == 3 && s.hopf == 2 && s.fold == 1 && fabs(s.sc_median - 0.025) < 1e-15 &&
                 strstr(text, "<b>the rotating wave losing stability</b>") &&
                 !strstr(text, "change of basins") && strstr(text, "2 at a Hopf point") &&
                 strstr(text, "0.020 to 0.030"),
             "verdict: waves lost below the crossing are the wave losing stability", "%s", text);
    verdict_of(dir, half, early, 0.001, text, sizeof text, &s);
    tu_check(s.lost == 1 && s.stable == 2 && s.stable_at_half == 2 &&
                 strstr(text, "in part the rotating wave losing stability") &&
                 strstr(text, "1 of 3"),
             "verdict: one of three lost is in part", "%s", text);
    /* lambda_1 = 0.05 +- 0.0005: far above the neutral bound ln(3)/200 = 0.0055 of (100, 300) */
    verdict_of(dir, none, late, 0.05, text, sizeof text, &s);
    tu_check(s.ring_positive == 3 && fabs(s.neutral - log(3.0) / 200.0) < 1e-15 &&
                 strstr(text, "weakly chaotic") && !strstr(text, "a stable state") &&
                 !strstr(text, "between two stable states") &&
                 strstr(text, "a change of basins between two attractors"),
             "verdict: a positive exponent makes the ring a chaotic attractor", "%s", text);
    /* runs that left the ring: it is not shown to attract, whatever its exponents */
    verdict_of(dir, none, late, -1.0, text, sizeof text, &s);
    tu_check(s.ring_runs == 3 && s.ring_stayed == 0 && strstr(text, "not shown to be attracting") &&
                 strstr(text, "<b>a change of basins</b>") &&
                 strstr(text, "the ring's own stability is not established"),
             "verdict: a ring that is left is not called an attractor", "%s", text);
}

int main(void) {
    const char *dir = tu_tmpdir();
    check_verdict(dir);
    check_recomputation(dir);
    check_lyap(dir);
    return tu_finish();
}
