/*
 * report_beyond.c - the section "Beyond the paper" of the report page (report.h): the model's
 * extensions measured the way Fig. 2b measures the paper's, P(ring) with 95% Wilson intervals
 * over delay realisations at N = 50, a = 2, mu = 2 from the paper's initial condition:
 *   - three delay laws of equal mean and standard deviation against sigma,
 *   - three communication graphs (each agent's coupling a / k_i) against sigma,
 *   - the three laws on the sparse graph,
 *   - three stiffnesses of the self-propulsion at the free speed 1,
 *   - Morse repulsion of growing strength from 0 at the two sigmas where the start rotates,
 *   - delays redrawn at Poisson events of three rates against sigma,
 *   - noise of growing strength at fixed sigma, with the mean residence times of the regimes,
 *   - a finite signal speed (distance-dependent delays) against sigma.
 * One table below lists the experiments and their curves; each curve is one `sweep` child run by
 * cmd_paper.c, whose points CSV this file reads back by column name, draws (one figure per
 * experiment, ds_plot_probability_curves) and tabulates.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include "delayswarm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *label;   /* legend and table heading */
    const char *args[6]; /* the curve's own sweep options, NULL-terminated */
} curve_def;

typedef struct {
    const char *id;      /* file stem: beyond_ID.png, beyond_ID_K_points.csv */
    const char *title;   /* heading */
    const char *what;    /* one paragraph (HTML) */
    const char *xcol;    /* the points CSV's column of the abscissa */
    const char *xlabel;  /* PLplot text */
    const char *xhtml;   /* the table's heading of the abscissa */
    int logx;            /* plot log10 of the column */
    int sigma_axis;      /* the curves sweep --sigma (the quick or full list) */
    const char *args[8]; /* options every curve shares, NULL-terminated */
    curve_def curves[REPORT_BEYOND_CURVES];
    size_t ncurves;
    int residence; /* the table also gives the mean residence times */
    /* Where the costs call for it: the sigma list, the realisations and more options of
     * --quick [0] and --full [1] in place of the section's defaults (NULL: the defaults). */
    const char *sigma_list[2], *reps[2], *mode_args[2][4];
} exp_def;

static const exp_def exps[REPORT_BEYOND_EXPS] = {
    {"laws",
     "Delay laws of equal mean and variance",
     "The truncated Gaussian of the paper, the uniform law and the gamma law, each with mean 2 "
     "and standard deviation &sigma; (<code>--delay-law</code>; the uniform law on [2 - "
     "&radic;3&sigma;, 2 + &radic;3&sigma;], the gamma law of shape (2/&sigma;)<sup>2</sup>). "
     "At &sigma; = 0 the three are the same fixed delay.",
     "sigma",
     "#gs#d#gt#u (standard deviation of the delays)",
     "&sigma;",
     0,
     1,
     {"--mu", "2", NULL},
     {{"Gaussian", {"--delay-law", "gauss", NULL}},
      {"uniform", {"--delay-law", "uniform", NULL}},
      {"gamma", {"--delay-law", "gamma", NULL}}},
     3,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"graphs",
     "Communication graphs",
     "Who hears whom: every agent hears every other (the paper's graph), a sparse Erd&#337;s-"
     "R&eacute;nyi graph (p = 0.2, mean degree 9.8) and a small-world Watts-Strogatz graph (ring "
     "lattice of 10 neighbours, 10% rewired). Each agent's coupling is normalised by its own "
     "degree (<code>--normalize degree</code>), so every agent is coupled with strength a; the "
     "delays are the paper's Gaussian.",
     "sigma",
     "#gs#d#gt#u",
     "&sigma;",
     0,
     1,
     {"--normalize", "degree", NULL},
     {{"all to all", {"--graph", "all", NULL}},
      {"Erdos-Renyi p = 0.2", {"--graph", "er:p=0.2", NULL}},
      {"Watts-Strogatz k = 10, beta = 0.1", {"--graph", "ws:k=10,beta=0.1", NULL}}},
     3,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"laws_sparse",
     "The same three laws on a sparse graph",
     "The three laws of equal mean and standard deviation of the first experiment, on the "
     "Erd&#337;s-R&eacute;nyi graph p = 0.2 of the second (each agent's coupling a / k<sub>i</sub>"
     ").",
     "sigma",
     "#gs#d#gt#u (standard deviation of the delays)",
     "&sigma;",
     0,
     1,
     {"--mu", "2", "--graph", "er:p=0.2", "--normalize", "degree", NULL},
     {{"Gaussian", {"--delay-law", "gauss", NULL}},
      {"uniform", {"--delay-law", "uniform", NULL}},
      {"gamma", {"--delay-law", "gamma", NULL}}},
     3,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"propulsion",
     "Self-propulsion of another stiffness",
     "The general self-propulsion (&alpha; - &beta;|v|<sup>2</sup>) v at the paper's free speed "
     "&radic;(&alpha;/&beta;) = 1 (<code>--alpha</code>, <code>--beta</code>): &alpha; = &beta; "
     "sets how fast an agent's speed relaxes to 1 (the paper: 1).",
     "sigma",
     "#gs#d#gt#u",
     "&sigma;",
     0,
     1,
     {NULL},
     {{"alpha = beta = 0.5", {"--alpha", "0.5", "--beta", "0.5", NULL}},
      {"alpha = beta = 1 (paper)", {"--alpha", "1", "--beta", "1", NULL}},
      {"alpha = beta = 2", {"--alpha", "2", "--beta", "2", NULL}}},
     3,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"repulsion",
     "Short-range repulsion",
     "Morse repulsion (C<sub>r</sub>/l<sub>r</sub>) exp(-|r<sub>ij</sub>|/l<sub>r</sub>) "
     "between every pair, l<sub>r</sub> = 0.5, scaled by 1/N like the attraction, added to the "
     "paper's model (<code>--axis repulsion=...</code>) where the paper's start ends rotating "
     "without it: &sigma; = 0 and 0.02, so that the test can show whether the rotating state "
     "persists (the ring persists anyway at larger &sigma;). C<sub>r</sub> = 0, the paper's "
     "model, is the table's first row (a log axis has no place for it). The paper conjectures "
     "that its patterns persist while the repulsion is weak against the attraction.",
     "repulsion",
     "log#d10#u C#dr#u (repulsion strength)",
     "C<sub>r</sub>",
     1,
     0,
     {"--axis", "repulsion=0,0.001,0.003,0.01,0.03,0.1,0.3,1", NULL},
     {{"delay sd 0", {"--sigma", "0", NULL}}, {"delay sd 0.02", {"--sigma", "0.02", NULL}}},
     2,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"switching",
     "Delays that switch in time",
     "Every link redraws its delay from the paper's Gaussian at the events of its own Poisson "
     "process of rate &lambda; (<code>--switch-rate</code>): on average every 100 or every 10 "
     "time units; &lambda; = 0 is the paper's static delays (faster switching costs a redraw "
     "per event: docs/benchmarks.md).",
     "sigma",
     "#gs#d#gt#u",
     "&sigma;",
     0,
     1,
     {NULL},
     {{"static", {"--switch-rate", "0", NULL}},
      {"lambda = 0.01", {"--switch-rate", "0.01", NULL}},
      {"lambda = 0.1", {"--switch-rate", "0.1", NULL}}},
     3,
     0,
     {NULL, NULL},
     {NULL, NULL},
     {{NULL}, {NULL}}},
    {"noise",
     "Noise: P(ring) and the residence times against D",
     "White noise of strength D on each velocity component, dv = F dt + &radic;(2D) dW "
     "(<code>--noise</code>), or on the heading only (<code>--noise-kind heading</code>: the "
     "velocity turns at angular diffusion D, its length kept), at two delay spreads on the ring "
     "side of the deterministic transition (<code>--axis noise=...</code>). The window starts "
     "at t = 20 (--quick) or 30 (--full), once the state has formed, so that a ring's decay "
     "counts. A switch between the ring and the compact (rotating) regime is "
     "detected by hysteresis on the mean distance to the centre of mass &lt;&delta;r&gt;(t), in "
     "units of the ring radius R = 1/&radic;a: ring from &lt;&delta;r&gt; &ge; 2R/3 until "
     "&lt;&delta;r&gt; &le; R/3, compact from then until &lt;&delta;r&gt; &ge; 2R/3 again. The "
     "mean residence time in a regime is the time all runs of the point spent in it over their "
     "exits from it (the estimate for exponential stays with the last one censored; "
     "&infin;: no exit seen).",
     "noise",
     "log#d10#u D (noise strength)",
     "D",
     1,
     0,
     {"--axis", "noise=0.001,0.003,0.01,0.02,0.03,0.05,0.1", NULL},
     {{"velocity noise, sd 0.05", {"--sigma", "0.05", NULL}},
      {"velocity noise, sd 0.1", {"--sigma", "0.1", NULL}},
      {"heading noise, sd 0.05", {"--sigma", "0.05", "--noise-kind", "heading", NULL}}},
     3,
     1,
     {NULL, NULL},
     {NULL, NULL},
     {{"--window", "20:100", NULL}, {"--window", "30:300", NULL}}},
    {"signal",
     "A finite signal speed",
     "Delays that grow with the distance the signal travels, &tau;<sub>ij</sub>(t) = "
     "&tau;0<sub>ij</sub> + |r<sub>i</sub>(t) - r<sub>j</sub>(t - &tau;<sub>ij</sub>)|/c "
     "(<code>--signal-speed</code>), &tau;0 the paper's Gaussian, each delay solved at every "
     "step; c = &infin; is the paper's model. The agents move at speed about 1, so c = 3 makes a "
     "signal across the ring (diameter 1.4) about 0.5 time units late. Fewer points and "
     "realisations than the other sections: every step solves N(N-1) delays (docs/benchmarks.md).",
     "sigma",
     "#gs#d#gt#u (standard deviation of tau0)",
     "&sigma;",
     0,
     1,
     {NULL},
     {{"c = inf (paper)", {"--signal-speed", "inf", NULL}},
      {"c = 10", {"--signal-speed", "10", NULL}},
      {"c = 3", {"--signal-speed", "3", NULL}}},
     3,
     0,
     {"0:0.2:3", "0:0.2:11"},
     {"2", "6"},
     {{NULL}, {NULL}}},
};

size_t report_beyond_nsweeps(void) {
    size_t n = 0;
    for (size_t e = 0; e < REPORT_BEYOND_EXPS; e++)
        n += exps[e].ncurves;
    return n;
}

/* Sweep k as (experiment, curve). */
static void locate(size_t k, size_t *e, size_t *c) {
    for (*e = 0; *e < REPORT_BEYOND_EXPS && k >= exps[*e].ncurves; (*e)++)
        k -= exps[*e].ncurves;
    *c = k;
}

void report_beyond_file(size_t k, const char *what, char *buf, size_t len) {
    size_t e, c;
    locate(k, &e, &c);
    snprintf(buf, len, "beyond_%s_%zu_%s", exps[e].id, c + 1, what);
}

size_t report_beyond_words(size_t k, int full, const char *points, const char *output,
                           const char **words, size_t max) {
    size_t e, c, n = 0;
    locate(k, &e, &c);
    const exp_def *x = &exps[e];
    const char *reps = x->reps[full] ? x->reps[full] : full ? "40" : "4";
    const char *fixed[] = {
        "sweep", "-N", "50", "-a", "2", "-R", reps, "--t-end", full ? "300" : "100"};
    for (size_t q = 0; q < sizeof fixed / sizeof fixed[0] && n < max; q++)
        words[n++] = fixed[q];
    if (x->sigma_axis && n + 2 <= max) {
        words[n++] = "--sigma";
        words[n++] = x->sigma_list[full] ? x->sigma_list[full]
                     : full              ? "0:0.3:31"
                                         : "0:0.2:11"; /* the transition lies below 0.1 */
    }
    for (size_t q = 0; x->args[q] && n < max; q++)
        words[n++] = x->args[q];
    for (size_t q = 0; x->mode_args[full][q] && n < max; q++)
        words[n++] = x->mode_args[full][q];
    for (size_t q = 0; x->curves[c].args[q] && n < max; q++)
        words[n++] = x->curves[c].args[q];
    const char *tail[] = {"--output", output, "--points-csv", points, "--force", "--quiet"};
    for (size_t q = 0; q < sizeof tail / sizeof tail[0] && n < max; q++)
        words[n++] = tail[q];
    if (n < max)
        words[n] = NULL;
    return n;
}

/* ---------------------------------------------------------------- reading */

/* One curve from a points CSV, by column name; an absent or malformed file leaves it empty. */
static void read_curve(const char *path, const exp_def *x, report_curve *cv) {
    const char *names[] = {
        x->xcol,          "p_ring",           "p_ring_lo", "p_ring_hi", "mean_distance_mean",
        "residence_ring", "residence_compact"};
    enum { NCOL = sizeof names / sizeof names[0] };
    int col[NCOL], all = 1;
    char line[4096], *field[REPORT_MAX_FIELDS];
    memset(cv, 0, sizeof *cv);
    FILE *f = report_csv_open(path, names, NCOL, col);
    if (!f)
        return;
    for (int k = 0; k < NCOL; k++)
        all &= col[k] >= 0;
    while (all && cv->n < REPORT_BEYOND_POINTS && report_csv_line(f, line, sizeof line)) {
        double v[NCOL];
        size_t nf = report_csv_split(line, field, REPORT_MAX_FIELDS);
        int okrow = 1;
        for (int k = 0; k < NCOL && okrow; k++) {
            char *end;
            okrow =
                (size_t)col[k] < nf && (v[k] = strtod(field[col[k]], &end), end != field[col[k]]);
        }
        if (!okrow || (x->logx && !(v[0] >= 0.0)))
            continue;
        cv->x[cv->n] = x->logx ? log10(v[0]) : v[0]; /* 0 on a log axis: -inf, table only */
        cv->p[cv->n] = v[1];
        cv->lo[cv->n] = v[2];
        cv->hi[cv->n] = v[3];
        cv->dr[cv->n] = v[4];
        cv->res_ring[cv->n] = v[5];
        cv->res_compact[cv->n] = v[6];
        cv->n++;
    }
    fclose(f);
}

void report_beyond_read(const char *dir, report_values *v) {
    char name[128], path[4096];
    for (size_t k = 0; k < report_beyond_nsweeps(); k++) {
        size_t e, c;
        locate(k, &e, &c);
        report_beyond_file(k, "points.csv", name, sizeof name);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        read_curve(path, &exps[e], &v->beyond[e][c]);
    }
}

/* ---------------------------------------------------------------- figures */

int report_beyond_figures(const char *dir, const report_values *v) {
    int failed = 0;
    for (size_t e = 0; e < REPORT_BEYOND_EXPS; e++) {
        ds_probability_curve cv[REPORT_BEYOND_CURVES];
        size_t m = 0;
        for (size_t c = 0; c < exps[e].ncurves; c++) {
            const report_curve *r = &v->beyond[e][c];
            size_t z = 0; /* leading points at x = 0 of a log axis: in the table only */
            while (z < r->n && !isfinite(r->x[z]))
                z++;
            if (r->n > z)
                cv[m++] = (ds_probability_curve){
                    exps[e].curves[c].label, r->n - z, r->x + z, r->p + z, r->lo + z, r->hi + z};
        }
        ds_probability_plot pp = {.curves = cv, .ncurves = m, .xlabel = exps[e].xlabel};
        /* The figure's title: the section's up to a colon (its parameters are in the section's
         * text), short enough for a single column at the page's text size (the longest, 37
         * glyphs, is the one test_figures_layout checks). */
        char title[200];
        snprintf(title, sizeof title, "%.*s", (int)strcspn(exps[e].title, ":"), exps[e].title);
        pp.title = title;
        /* A journal's single column, as the page's other single-panel figures: 3.4 in at the
         * library's default aspect 650 / 900; PNG pixels at 300 dpi, SVG and PDF points. */
        const char *ext[] = {"png", "svg", "pdf"};
        for (int q = 0; q < 3 && m; q++) {
            char path[4096];
            double per_in = q == 0 ? DS_FIGURE_DPI : 72.0;
            pp.width = (int)(REPORT_SINGLE_IN * per_in + 0.5);
            pp.height = (int)(REPORT_SINGLE_IN * 650.0 / 900.0 * per_in + 0.5);
            snprintf(path, sizeof path, "%s/beyond_%s.%s", dir, exps[e].id, ext[q]);
            failed |= ds_plot_probability_curves(path, &pp) != DS_OK;
        }
        failed |= m == 0;
    }
    return failed ? -1 : 0;
}

/* ---------------------------------------------------------------- the page */

/* Where P(ring) first crosses 1/2, linearly interpolated: upwards from a curve that starts below
 * 1/2 (*up = 1), downwards from one that starts at or above it (*up = 0); NaN if it never does. */
static double crossing(const report_curve *c, int *up) {
    *up = c->n && c->p[0] < 0.5;
    for (size_t q = 1; q < c->n; q++)
        if (*up ? c->p[q] >= 0.5 : c->p[q] < 0.5) {
            if (!isfinite(c->x[q - 1])) /* from x = 0 of a log axis: by the first point */
                return c->x[q];
            double t = (0.5 - c->p[q - 1]) / (c->p[q] - c->p[q - 1]);
            return c->x[q - 1] + t * (c->x[q] - c->x[q - 1]);
        }
    return NAN;
}

/* A mean residence time: a number, "&infin;" (no exit seen) or "-" (no time in the regime). */
static void residence_cell(FILE *f, double t) {
    if (isnan(t))
        fprintf(f, "-");
    else if (isinf(t))
        fprintf(f, "&infin;");
    else
        fprintf(f, "%.3g", t);
}

static void exp_table(FILE *f, const exp_def *x, const report_curve *cv) {
    fprintf(f, "<div class=\"tw\"><table>\n<tr><th>%s</th>", x->xhtml);
    for (size_t c = 0; c < x->ncurves; c++)
        fprintf(f, "<th>%s: P(ring) [95%%]%s%s</th>", x->curves[c].label,
                x->logx ? ", mean &lt;&delta;r&gt;" : "",
                x->residence ? "; mean residence ring / compact" : "");
    fprintf(f, "</tr>\n");
    for (size_t q = 0; q < cv[0].n; q++) {
        fprintf(f, "<tr><td>%.4g</td>", x->logx ? pow(10.0, cv[0].x[q]) : cv[0].x[q]);
        for (size_t c = 0; c < x->ncurves; c++) {
            if (q >= cv[c].n) {
                fprintf(f, "<td class=\"na\">not run</td>");
                continue;
            }
            /* A value and its interval on one line (non-breaking spaces): a phone's card
             * breaks the line between the cell's parts, not inside "0.75 [0.30, 0.95]". */
            fprintf(f, "<td>%.2f&nbsp;[%.2f,&nbsp;%.2f]", cv[c].p[q], cv[c].lo[q], cv[c].hi[q]);
            if (x->logx)
                fprintf(f, ", %.4f", cv[c].dr[q]);
            if (x->residence) {
                fprintf(f, "; ");
                residence_cell(f, cv[c].res_ring[q]);
                fprintf(f, " / ");
                residence_cell(f, cv[c].res_compact[q]);
            }
            fprintf(f, "</td>");
        }
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table></div>\n");
}

/* The 95% Wilson interval of k successes in n (z = 1.96), as the sweeps give it. */
static void wilson(int k, int n, double *lo, double *hi) {
    const double z2 = 1.96 * 1.96, p = (double)k / n, d = 1.0 + z2 / n;
    double c = (p + z2 / (2.0 * n)) / d,
           h = 1.96 * sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / d;
    *lo = fmax(0.0, c - h);
    *hi = fmin(1.0, c + h);
}

/* The power of a comparison of two points of n runs each: the smallest difference of P(ring)
 * that always shows as disjoint 95% Wilson intervals, whatever the level (the worst over the
 * first point's k of n); above 1 (returned as 2) where some level admits no such difference. */
static double resolvable(int n) {
    double worst = 0.0;
    for (int k1 = 0; k1 <= n; k1++) {
        double lo1, hi1, best = 2.0;
        wilson(k1, n, &lo1, &hi1);
        for (int k2 = 0; k2 <= n; k2++) {
            double lo2, hi2;
            wilson(k2, n, &lo2, &hi2);
            if (hi2 < lo1 || lo2 > hi1)
                best = fmin(best, fabs((double)(k2 - k1)) / n);
        }
        worst = fmax(worst, best);
    }
    return worst;
}

/* What the section's conclusions can show: the power at its realisations per point, and in
 * --quick what --full's would resolve. */
static void exp_power(FILE *f, const exp_def *x, int full) {
    int n = atoi(x->reps[full] ? x->reps[full] : full ? "40" : "4");
    int nf = atoi(x->reps[1] ? x->reps[1] : "40");
    double d = resolvable(n), df = resolvable(nf);
    double lo0, hi0, lon, hin;
    wilson(0, n, &lo0, &hi0);
    wilson(n, n, &lon, &hin);
    fprintf(f, "<p><b>Power:</b> %d realisations per point. ", n);
    /* The example is this section's own n (it said "4 of 4" for the 2 of the signal speed). */
    if (d > 1.0)
        fprintf(f,
                "At some levels of P(ring) no difference at all between two points shows as "
                "disjoint 95%% Wilson intervals (%d of %d runs gives [%.2f, %.2f]): a curve "
                "\"staying\" on one side of 1/2, or two curves that look alike, is no evidence "
                "here. ",
                n, n, lon, hin);
    else
        fprintf(f,
                "Two points are told apart (disjoint 95%% intervals) when their P(ring) differ "
                "by %.2f or more at any level; smaller differences can go unseen. ",
                d);
    if (!full)
        fprintf(f,
                "Every conclusion of this section%s needs <code>--full</code> (%d "
                "realisations: differences of %.2f resolved).",
                d <= 1.0    ? " about a difference below that"
                : hi0 < lon ? " except a jump of "
                              "P(ring) from 0 to 1"
                            : "",
                nf, df);
    fprintf(f, "</p>\n");
}

/* The repulsion's conclusion, from its curves (issue 27: the page said only where P(ring)
 * crosses): when every curve starts rotating at C_r = 0 and crosses into the ring, the rotating
 * state does not persist under repulsion from the largest crossing on; whether the ring then
 * holds at every larger C_r measured is said as measured. Nothing is said otherwise. */
static void repulsion_note(FILE *f, const exp_def *x, const report_curve *cv) {
    double last = -INFINITY, p0 = 0.0;
    int holds = 1;
    for (size_t c = 0; c < x->ncurves; c++) {
        int up;
        double s = crossing(&cv[c], &up);
        if (!cv[c].n || !up || isnan(s))
            return;
        last = fmax(last, s);
        p0 = fmax(p0, cv[c].p[0]);
    }
    for (size_t c = 0; c < x->ncurves; c++)
        for (size_t q = 0; q < cv[c].n; q++)
            holds &= cv[c].x[q] <= last || cv[c].p[q] >= 0.5;
    fprintf(f,
            " So the rotating state does not persist under repulsion: without it (C<sub>r</sub> "
            "= 0) the runs end rotating (P(ring) at most %.2f), and from C<sub>r</sub> &asymp; "
            "%.2g on they end in the ring%s.",
            p0, pow(10.0, last),
            holds ? ", which then holds at every larger C<sub>r</sub> measured"
                  : " (not at every larger C<sub>r</sub> measured)");
}

static void exp_summary(FILE *f, const exp_def *x, const report_curve *cv) {
    fprintf(f, "<p>");
    for (size_t c = 0; c < x->ncurves; c++) {
        int up;
        double s = crossing(&cv[c], &up);
        fprintf(f, "%s%s: ", c ? "; " : "", x->curves[c].label);
        if (!cv[c].n)
            fprintf(f, "not run");
        else if (isnan(s))
            fprintf(f, "P(ring) stays %s 1/2", up ? "below" : "at or above");
        else
            fprintf(f, "P(ring) %s 1/2 at %s = %.3g", up ? "reaches" : "falls below", x->xhtml,
                    x->logx ? pow(10.0, s) : s);
    }
    fprintf(f, ".");
    if (!strcmp(x->id, "repulsion") && x->logx)
        repulsion_note(f, x, cv);
    fprintf(f, "</p>\n");
}

void report_beyond_html(FILE *f, const report_values *v) {
    fprintf(f,
            "<h2>Beyond the paper</h2>\n<p>The paper's next steps (its Sec. VI), measured the "
            "way Fig. 2b is: P(ring) over delay realisations (%s per point unless a section says "
            "otherwise, t = %s, the last 20%% averaged unless a section says otherwise), N = 50, "
            "a = 2, mean delay 2, the paper's initial condition.</p>\n",
            v->full ? "40" : "4", v->full ? "300" : "100");
    for (size_t e = 0; e < REPORT_BEYOND_EXPS; e++) {
        const exp_def *x = &exps[e];
        fprintf(f, "<h3>%s</h3>\n<p>%s</p>\n", x->title, x->what);
        if (x->reps[v->full] || x->mode_args[v->full][0]) {
            const char *const *m = x->mode_args[v->full];
            fprintf(f, "<p>This section: %s realisations per point",
                    x->reps[v->full] ? x->reps[v->full]
                    : v->full        ? "40"
                                     : "4");
            if (m[0])
                fprintf(f, ", <code>%s %s</code>", m[0], m[1] ? m[1] : "");
            fprintf(f, ".</p>\n");
        }
        if (v->beyond[e][0].n) {
            char stem[64];
            snprintf(stem, sizeof stem, "beyond_%s", x->id);
            report_figure(f, stem, x->title, REPORT_SINGLE_IN);
        } else
            fprintf(f, "<p class=\"bad\">Not run (a sweep of this section failed).</p>\n");
        exp_summary(f, x, v->beyond[e]);
        exp_power(f, x, v->full);
        exp_table(f, x, v->beyond[e]);
    }
}
