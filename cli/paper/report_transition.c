/*
 * report_transition.c - the transition of Fig. 2 beyond one start, on the report page
 * (report.h): Fig. 2d (the ring's basin stability over the (a, sigma) plane) and Fig. 2e (over
 * N), each with the sigma at which its basin stability crosses 1/2 per coupling or per N;
 * Fig. 2a/2b of a paper-like start; and the table "Conventions that move the transition": one
 * sweep of a few starts per convention, each row's sigma_1/2 of seed 1 (with its standard error)
 * and the median over the starts against the paper's conventions in the first row.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include "delayswarm_analysis.h"
#include "delayswarm_ensemble.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- the conventions */

typedef struct {
    const char *id;      /* file stem: conv_ID_ics.csv, conv_ID.h5 */
    const char *what;    /* the table's first column (HTML) */
    const char *args[5]; /* the row's own options, NULL-terminated */
    int slow; /* asymmetric delays take the scalar kernel (docs/benchmarks.md), ~20x the cost:
                 --full only, at 4 starts x 2 realisations */
} conv_def;

static const conv_def convs[REPORT_CONVENTIONS] = {
    {"paper",
     "the paper's conventions: coupling a/N, r(t) = r(0) for t &lt; 0, at rest in the "
     "unit box, one delay per pair, dt = 0.01",
     {NULL},
     0},
    {"normalize",
     "coupling a/(N - 1) (each agent's in-degree)",
     {"--normalize", "degree", NULL},
     0},
    {"history",
     "history r = 0 for t &lt; 0 (a zeroed history array)",
     {"--history", "zero", NULL},
     0},
    {"dt", "dt = 0.02", {"--dt", "0.02", NULL}, 0},
    {"window", "a run 1.5 times as long, window over its last fifth", {NULL}, 0},
    {"box", "initial box 2 x 2", {"--box", "2", NULL}, 0},
    {"velocity",
     "initial velocities of unit speed, random heading",
     {"--initial-velocity", "unit", NULL},
     0},
    {"asymmetric",
     "&tau;<sub>ij</sub> and &tau;<sub>ji</sub> drawn independently",
     {"--delay-draws", "ordered", NULL},
     1},
    {"receiver",
     "one delay per receiver, &tau;<sub>ij</sub> = &tau;<sub>i</sub>",
     {"--delay-draws", "receiver", NULL},
     1},
};

size_t report_conventions_count(void) {
    return REPORT_CONVENTIONS;
}

void report_conventions_file(size_t k, const char *what, char *buf, size_t len) {
    snprintf(buf, len, "conv_%s_%s", convs[k].id, what);
}

/* Fine where the paper's conventions cross (0.01 - 0.25 over the starts), coarse up to 0.7, where
 * the zeroed history crosses (~0.64). */
#define SIGMA_QUICK "0,0.025,0.05,0.1,0.2,0.4,0.6,0.7"
#define SIGMA_FULL "0,0.02,0.04,0.06,0.08,0.1,0.15,0.2,0.3,0.4,0.5,0.6,0.65,0.7"

int report_conventions_planned(size_t k, int full) {
    return full || !convs[k].slow;
}

/* --quick: 4 starts x 8 sigma x 2 realisations at t = 100; --full: 8 x 14 x 4 at t = 200. The
 * "window" row runs 1.5 times as long (t = 150, window (120, 150); t = 300, window (240, 300)). */
size_t report_conventions_words(size_t k, int full, const char *ics, const char *output,
                                const char **words, size_t max) {
    const int longer = !strcmp(convs[k].id, "window"), slow = convs[k].slow;
    const char *t = longer ? (full ? "300" : "150") : (full ? "200" : "100");
    const char *w = longer ? (full ? "240:300" : "120:150") : (full ? "160:200" : "80:100");
    const char *head[] = {"sweep",
                          "--sigma",
                          full ? SIGMA_FULL : SIGMA_QUICK,
                          "-R",
                          full && !slow ? "4" : "2",
                          "--ics",
                          full && !slow ? "8" : "4",
                          "--t-end",
                          t,
                          "--window",
                          w};
    const char *tail[] = {"--output", output, "--per-ic-csv", ics, "--force", "--quiet"};
    size_t n = 0;
    for (size_t q = 0; q < sizeof head / sizeof head[0] && n < max; q++)
        words[n++] = head[q];
    for (size_t q = 0; convs[k].args[q] && n < max; q++)
        words[n++] = convs[k].args[q];
    for (size_t q = 0; q < sizeof tail / sizeof tail[0] && n < max; q++)
        words[n++] = tail[q];
    if (n < max)
        words[n] = NULL;
    return n;
}

static int cmp_double(const void *a, const void *b) {
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

/* A start's crossing for ordering: sigma_1/2, or -inf when every run ended in the ring (it is
 * "below" every crossing), +inf when it never crossed upwards otherwise. */
static double ordered_crossing(double sh, uint64_t runs, uint64_t ring) {
    if (isfinite(sh))
        return sh;
    return runs > 0 && ring == runs ? -INFINITY : INFINITY;
}

/* One row's per-IC CSV: seed 1's sigma_1/2 and se, the median over the starts. */
static void read_convention(const char *path, report_convention *c) {
    static const char *const names[] = {"ic_seed", "sigma_half", "sigma_half_se", "runs", "ring"};
    char line[4096], *field[REPORT_MAX_FIELDS];
    int col[5];
    double v[REPORT_BASINS_MAX];
    memset(c, 0, sizeof *c);
    c->seed1 = c->seed1_se = c->median = NAN;
    FILE *f = report_csv_open(path, names, 5, col);
    if (!f)
        return;
    int cols = 1;
    for (int q = 0; q < 5; q++)
        cols &= col[q] >= 0;
    while (cols && c->starts < REPORT_BASINS_MAX && report_csv_line(f, line, sizeof line)) {
        size_t nf = report_csv_split(line, field, REPORT_MAX_FIELDS);
        int fits = 1;
        for (int q = 0; q < 5; q++)
            fits &= (size_t)col[q] < nf;
        if (!fits)
            continue;
        double sh = ordered_crossing(strtod(field[col[1]], NULL), strtoull(field[col[3]], NULL, 10),
                                     strtoull(field[col[4]], NULL, 10));
        v[c->starts++] = sh;
        if (!strcmp(field[col[0]], "1")) {
            c->seed1 = sh;
            c->seed1_se = strtod(field[col[2]], NULL);
        }
    }
    fclose(f);
    c->read = c->starts > 0;
    if (!c->starts)
        return;
    qsort(v, c->starts, sizeof *v, cmp_double);
    size_t h = c->starts / 2;
    c->median = c->starts % 2 || v[h - 1] == v[h] ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

void report_conventions_read(const char *dir, report_values *v) {
    for (size_t k = 0; k < REPORT_CONVENTIONS; k++) {
        char name[128], *path;
        report_conventions_file(k, "ics.csv", name, sizeof name);
        size_t len = strlen(dir) + strlen(name) + 2;
        if (!(path = malloc(len)))
            continue;
        snprintf(path, len, "%s/%s", dir, name);
        read_convention(path, &v->conv[k]);
        free(path);
    }
}

/* "0.036 &plusmn; 0.004", "the ring at every sigma" (-inf) or "none up to 0.7" (+inf, NaN) */
static void crossing_text(double x, double se, char *buf, size_t len) {
    if (x == -INFINITY)
        snprintf(buf, len, "the ring at every &sigma;");
    else if (!isfinite(x))
        snprintf(buf, len, "none up to 0.7");
    else if (isfinite(se))
        snprintf(buf, len, "%.3f &plusmn; %.3f", x, se);
    else
        snprintf(buf, len, "%.3f", x);
}

/* Moves when seed 1's crossing differs from the paper row's by more than twice the standard
 * error of the difference (the two fits' se combined), or crosses where the other does not. */
static const char *verdict(size_t k, int full, const report_convention *c,
                           const report_convention *base) {
    if (k == 0)
        return "the reference";
    if (!report_conventions_planned(k, full))
        return "&mdash;";
    if (!c->read || !base->read)
        return "not measured";
    if (isfinite(c->seed1) != isfinite(base->seed1))
        return "<b>moves</b> (one of them does not cross)";
    if (!isfinite(c->seed1))
        return c->seed1 == base->seed1 ? "neither crosses" : "<b>moves</b>";
    double se = sqrt(c->seed1_se * c->seed1_se + base->seed1_se * base->seed1_se);
    return fabs(c->seed1 - base->seed1) > 2.0 * se ? "<b>moves</b>" : "within the error";
}

void report_conventions_html(FILE *f, const report_values *v) {
    const report_convention *base = &v->conv[0];
    fprintf(f, "<h2>Conventions that move the transition</h2>\n<p>Each row is one sweep of Fig. "
               "2's parameters over a few starts with one convention changed (its options in the "
               "second column, the full commands below): where seed 1's P(ring | &sigma;) "
               "crosses 1/2 (logistic fit, &plusmn; its standard error) and the median crossing "
               "over the starts. A row <b>moves</b> the transition when seed 1's crossing differs "
               "from the first row's by more than twice the standard error of the "
               "difference. These sweeps are shorter and coarser than Fig. 2b's (their commands "
               "below), so the first row is this table's own baseline: its seed-1 crossing is "
               "not Fig. 2b's, which is given once, in the verdict table's transition row, and "
               "no row is compared with that one.</p>\n<div class=\"scroll\"><table><tr><th>"
               "convention</th><th>options</th><th>seed 1: &sigma;<sub>1/2</sub> in this sweep"
               "</th><th>median over starts</th><th>against the first row</th></tr>\n");
    for (size_t k = 0; k < REPORT_CONVENTIONS; k++) {
        const report_convention *c = &v->conv[k];
        char s1[64], med[96] = "&mdash;", opts[128] = "";
        crossing_text(c->seed1, c->seed1_se, s1, sizeof s1);
        if (c->read) {
            crossing_text(c->median, NAN, med, sizeof med);
            snprintf(med + strlen(med), sizeof med - strlen(med), " (%zu starts)", c->starts);
        }
        for (size_t q = 0; convs[k].args[q]; q++)
            snprintf(opts + strlen(opts), sizeof opts - strlen(opts), "%s%s", q ? " " : "",
                     convs[k].args[q]);
        if (!strcmp(convs[k].id, "window"))
            snprintf(opts, sizeof opts, "--t-end, --window (below)");
        /* The first row's options are the defaults (an empty <code> box before). */
        fprintf(f,
                "<tr><td>%s</td><td>%s%s%s</td><td>%s</td><td>%s</td>"
                "<td>%s</td></tr>\n",
                convs[k].what, opts[0] ? "<code>" : "", opts[0] ? opts : "none (the defaults)",
                opts[0] ? "</code>" : "",
                c->read                                  ? s1
                : report_conventions_planned(k, v->full) ? "not run"
                                                         : "in --full only",
                med, verdict(k, v->full, c, base));
    }
    fprintf(f, "</table></div>\n<p>The commands of this table:</p>\n<pre>");
    for (size_t q = 0; q < v->nsteps; q++)
        if (!strcmp(v->steps[q].id, "conventions") && v->steps[q].cmdline) {
            report_html_escape(f, v->steps[q].cmdline);
            fprintf(f, "%s\n", v->steps[q].rc ? "   (failed)" : "");
        }
    fprintf(f, "</pre>\n");
}

/* ---------------------------------------------------------------- Fig. 2d, Fig. 2e */

/* Per value of column `group` (in order of appearance) of a points CSV, the crossing of 1/2 of
 * its P(ring | sigma) (ds_crossing_fit over the points' ring and run counts). */
void report_crossings_read(const char *path, const char *group, report_crossings *c) {
    const char *names[] = {group, "sigma", "runs", "ring"};
    char line[4096], *field[REPORT_MAX_FIELDS];
    int col[4];
    static double x[REPORT_CROSS_MAX][REPORT_BEYOND_POINTS];
    static uint64_t k[REPORT_CROSS_MAX][REPORT_BEYOND_POINTS],
        n[REPORT_CROSS_MAX][REPORT_BEYOND_POINTS];
    size_t m[REPORT_CROSS_MAX] = {0};
    memset(c, 0, sizeof *c);
    FILE *f = report_csv_open(path, names, 4, col);
    if (!f)
        return;
    while (col[0] >= 0 && col[1] >= 0 && col[2] >= 0 && col[3] >= 0 &&
           report_csv_line(f, line, sizeof line)) {
        size_t nf = report_csv_split(line, field, REPORT_MAX_FIELDS), g = 0;
        if ((size_t)col[0] >= nf || (size_t)col[1] >= nf || (size_t)col[2] >= nf ||
            (size_t)col[3] >= nf)
            continue;
        double gv = strtod(field[col[0]], NULL);
        while (g < c->n && c->x[g] != gv)
            g++;
        if (g == c->n && c->n < REPORT_CROSS_MAX)
            c->x[c->n++] = gv;
        if (g == REPORT_CROSS_MAX || m[g] == REPORT_BEYOND_POINTS)
            continue;
        x[g][m[g]] = strtod(field[col[1]], NULL);
        n[g][m[g]] = strtoull(field[col[2]], NULL, 10);
        k[g][m[g]++] = strtoull(field[col[3]], NULL, 10);
    }
    fclose(f);
    for (size_t g = 0; g < c->n; g++) {
        ds_crossing_method method;
        c->p_min[g] = INFINITY;
        c->p_max[g] = -INFINITY;
        c->sigma_max[g] = -INFINITY;
        for (size_t q = 0; q < m[g]; q++)
            if (n[g][q]) {
                double p = (double)k[g][q] / (double)n[g][q];
                c->p_min[g] = fmin(c->p_min[g], p);
                c->p_max[g] = fmax(c->p_max[g], p);
                c->sigma_max[g] = fmax(c->sigma_max[g], x[g][q]);
            }
        if (ds_crossing_fit(x[g], k[g], n[g], m[g], &c->sigma_half[g], &c->se[g], &method) != DS_OK)
            c->sigma_half[g] = c->se[g] = NAN;
    }
}

/* "a = 1.6: 0.012; a = 2: 0.05; ..." */
static void crossings_list(FILE *f, const report_crossings *c, const char *name) {
    for (size_t g = 0; g < c->n; g++) {
        fprintf(f, "%s%s = %g: ", g ? "; " : "", name, c->x[g]);
        if (isfinite(c->sigma_half[g]))
            fprintf(f, "%.3f", c->sigma_half[g]);
        else if (c->p_min[g] == 1.0)
            fprintf(f, "the ring at every &sigma;");
        else if (c->p_min[g] >= 0.5)
            fprintf(f, "at least 1/2 at every &sigma;");
        else if (c->p_max[g] == 0.0)
            fprintf(f, "no ring up to &sigma; = %g", c->sigma_max[g]);
        else if (c->p_max[g] < 0.5)
            fprintf(f, "below 1/2 up to &sigma; = %g", c->sigma_max[g]);
        else
            fprintf(f, "no upward crossing");
    }
}

/* The pitchfork's coupling at tau_0 = 2 (the plane's mu) and sigma: where the mean field's
 * bifurcations lie in Fig. 2d. */
static double pitchfork_at(double sigma) {
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    bp.sigma = sigma;
    bp.exact = 0;
    ds_bifurcation *b = NULL;
    double a = NAN;
    if (ds_bifurcation_create(&bp, &b) != DS_OK)
        return NAN;
    for (size_t i = 0; i < ds_bifurcation_curve_count(b); i++) {
        ds_curve_point x;
        size_t n = 0;
        if (ds_bifurcation_curve(b, i)->kind == DS_CURVE_PITCHFORK &&
            ds_bifurcation_crossings(b, i, 2.0, &x, 1, &n) == DS_OK && n)
            a = x.a;
    }
    ds_bifurcation_free(b);
    return a;
}

/* The smallest coupling at which a Hopf curve (the Gaussian approximation, branches n = 0..
 * the default) crosses tau_0 = 2 at sigma, the box widened to a <= 30 so that the sigma = 0
 * panel's crossings are inside it; NaN if none. */
static double hopf_first_at(double sigma) {
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    bp.sigma = sigma;
    bp.exact = 0;
    bp.a_max = 30.0;
    bp.mu_max = 4.0;
    ds_bifurcation *b = NULL;
    double a = NAN;
    if (ds_bifurcation_create(&bp, &b) != DS_OK)
        return NAN;
    for (size_t i = 0; i < ds_bifurcation_curve_count(b); i++) {
        ds_curve_point x[8];
        size_t n = 0;
        if (ds_bifurcation_curve(b, i)->kind == DS_CURVE_HOPF &&
            ds_bifurcation_crossings(b, i, 2.0, x, 8, &n) == DS_OK)
            for (size_t q = 0; q < n && q < 8; q++)
                a = isnan(a) || x[q].a < a ? x[q].a : a;
    }
    ds_bifurcation_free(b);
    return a;
}

void report_plane_html(FILE *f, const report_values *v) {
    report_figure(f, "plane/fig2d", "Extension B: the basins over the coupling", REPORT_DOUBLE_IN);
    if (!v->plane.n) {
        fprintf(f, "<p class=\"bad\">The plane's points could not be read.</p>\n");
        return;
    }
    fprintf(f, "<p>Where the basin stability crosses 1/2 (logistic fit over every start and "
               "realisation): ");
    crossings_list(f, &v->plane, "a");
    fprintf(f,
            ". The mean field's bifurcations at &mu; = 2 (computed here from the curves of the "
            "bifurcation figure): the pitchfork a E[&tau;] = 1 at a = %.3f for &sigma; = 0 and "
            "%.3f for &sigma; = 0.6, the global bifurcation beside it and, at &sigma; = 0, the "
            "ZFH point (1/2, 2) on &mu; = 2; the first Hopf curve (the paper's Gaussian "
            "approximation) crosses &mu; = 2 only at a = %.1f, %.1f and %.1f for &sigma; = 0, "
            "0.15 and 0.3. Between a &asymp; 0.5 and the first Hopf crossing no root of the "
            "characteristic equation crosses the imaginary axis, so the count of unstable roots "
            "is the same all along the swarm's transition (a = 0.4 - 3.2 here): that transition "
            "between the rotating and the ring state is not a bifurcation of the mean "
            "field.</p>\n",
            pitchfork_at(0.0), pitchfork_at(0.6), hopf_first_at(0.0), hopf_first_at(0.15),
            hopf_first_at(0.3));
}

void report_sizes_html(FILE *f, const report_values *v) {
    report_figure(f, "sizes/fig2e", "Extension C: the basins by swarm size", REPORT_SINGLE_IN);
    if (!v->sizes.n) {
        fprintf(f, "<p class=\"bad\">The sizes' points could not be read.</p>\n");
        return;
    }
    fprintf(f, "<p>Where the basin stability crosses 1/2: ");
    crossings_list(f, &v->sizes, "N");
    fprintf(f, ".</p>\n");
}

void report_paperlike_html(FILE *f, const report_values *v) {
    const report_basins *b = &v->basins;
    double sh = NAN;
    for (size_t q = 0; q < b->n; q++)
        if (b->seed[q] == v->paperlike_seed)
            sh = b->sigma_half[q];
    fprintf(f, "<div class=\"fig2\">\n");
    report_figure(f, "paperlike/fig2a", "Fig. 2a, a paper-like start", REPORT_SINGLE_IN);
    report_figure(f, "paperlike/fig2b", "Fig. 2b, a paper-like start", REPORT_SINGLE_IN);
    fprintf(f,
            "</div>\n<p>Seed %llu, the start of extension A whose own crossing (%.3f there) lies "
            "closest to the paper's 0.2; beside it, seed 1 as in Fig. 2b:</p>\n",
            (unsigned long long)v->paperlike_seed, sh);
    report_figure(f, "fig2b", "Fig. 2b, seed 1", REPORT_SINGLE_IN);
}

uint64_t report_paperlike_choose(const report_values *v) {
    const report_basins *b = &v->basins;
    uint64_t best = 1;
    double d = INFINITY;
    for (size_t q = 0; q < b->n; q++)
        if (isfinite(b->sigma_half[q]) && fabs(b->sigma_half[q] - 0.2) < d) {
            d = fabs(b->sigma_half[q] - 0.2);
            best = b->seed[q];
        }
    return best;
}
