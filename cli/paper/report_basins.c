/*
 * report_basins.c - the basins of the report page (report.h): the sweep of many starts at the
 * paper's parameters (`sweep --ics`, planned by cmd_paper.c), each start's own sigma_1/2 read back
 * from its --per-ic-csv by column name, the paragraph under Fig. 2c, and the verdict of the
 * table's transition row, which says for which starts the paper's ~0.2 is what the model gives.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A start is "paper-like" when its sigma_1/2 lies within 0.06 of the paper's 0.2. */
#define PAPER_SIGMA 0.2
#define PAPER_TOL 0.06

static int cmp_double(const void *a, const void *b) {
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

/* min, median and max of the finite values */
static void stats(report_basins *b) {
    double v[REPORT_BASINS_MAX];
    b->finite = 0;
    for (size_t q = 0; q < b->n; q++)
        if (isfinite(b->sigma_half[q]))
            v[b->finite++] = b->sigma_half[q];
    b->min = b->median = b->max = NAN;
    if (!b->finite)
        return;
    qsort(v, b->finite, sizeof *v, cmp_double);
    b->min = v[0];
    b->max = v[b->finite - 1];
    b->median = b->finite % 2 ? v[b->finite / 2] : 0.5 * (v[b->finite / 2 - 1] + v[b->finite / 2]);
}

void report_basins_read(const char *path, report_values *v) {
    static const char *const names[] = {"point", "ic_seed", "sigma_half"};
    report_basins *b = &v->basins;
    char line[4096], *field[REPORT_MAX_FIELDS];
    int col[3];
    memset(b, 0, sizeof *b);
    FILE *f = report_csv_open(path, names, 3, col);
    if (!f)
        return;
    while (col[0] >= 0 && col[1] >= 0 && col[2] >= 0 && b->n < REPORT_BASINS_MAX &&
           report_csv_line(f, line, sizeof line)) {
        size_t nf = report_csv_split(line, field, REPORT_MAX_FIELDS);
        if ((size_t)col[0] >= nf || (size_t)col[1] >= nf || (size_t)col[2] >= nf ||
            strcmp(field[col[0]], "0"))
            continue; /* the first point only (the report's sweep has one) */
        b->seed[b->n] = strtoull(field[col[1]], NULL, 10);
        b->sigma_half[b->n] = strtod(field[col[2]], NULL);
        b->n++;
    }
    fclose(f);
    stats(b);
}

/* The seeds of the paper-like starts, "9, 11, 12", into buf; their count. */
static size_t paper_like(const report_basins *b, char *buf, size_t len) {
    size_t k = 0, used = 0;
    buf[0] = '\0';
    for (size_t q = 0; q < b->n; q++)
        if (fabs(b->sigma_half[q] - PAPER_SIGMA) <= PAPER_TOL) {
            int w = snprintf(buf + used, len - used, "%s%llu", k ? ", " : "",
                             (unsigned long long)b->seed[q]);
            if (w > 0 && (size_t)w < len - used)
                used += (size_t)w;
            k++;
        }
    return k;
}

void report_basins_verdict(const report_values *v, double cross, double lo, double hi, char *meas,
                           size_t mlen, char *verdict, size_t vlen) {
    (void)v;
    if (!isfinite(cross)) {
        snprintf(meas, mlen, "seed 1: P(ring) stays below 1/2");
        snprintf(verdict, vlen, "differs: no crossing where the paper has one at about 0.2");
        return;
    }
    snprintf(meas, mlen,
             "seed 1 (the paper's conditions, our start): P(ring) crosses 1/2 at &sigma; "
             "&asymp; %.3f, within [%.3f, %.3f] (where the 95%% Wilson intervals of the points "
             "cross 1/2)",
             cross, lo, isfinite(hi) ? hi : cross);
    /* Agreement: the paper's 0.2 inside the bracket widened by the paper's own reading
     * accuracy (PAPER_TOL, a grid step of its Fig. 2b and the width of its rise). */
    double top = isfinite(hi) ? hi : cross, d = cross - PAPER_SIGMA;
    if (PAPER_SIGMA >= lo - PAPER_TOL && PAPER_SIGMA <= top + PAPER_TOL)
        snprintf(verdict, vlen,
                 "agrees: %+.3f from the paper's 0.2, within the bracket and the "
                 "paper's reading accuracy %.2f",
                 d, PAPER_TOL);
    else
        snprintf(verdict, vlen,
                 "differs by %+.3f (the paper's 0.2 lies outside [%.3f, %.3f] &plusmn; %.2f, "
                 "its reading accuracy): the transition depends on the start, which the paper "
                 "does not give (ours: uniform in the unit box, seed 1); see the basins row",
                 d, lo, top, PAPER_TOL);
}

void report_basins_finding(const report_values *v, char *meas, size_t mlen, char *finding,
                           size_t flen) {
    const report_basins *b = &v->basins;
    char seeds[512];
    size_t k = b->n ? paper_like(b, seeds, sizeof seeds) : 0;
    if (!b->finite) {
        snprintf(meas, mlen, "no start's crossing could be read");
        snprintf(finding, flen, "not measured");
        return;
    }
    snprintf(meas, mlen,
             "over %zu starts (seeds 1 - %zu) &sigma;<sub>1/2</sub> runs from %.3f to %.3f "
             "(median %.3f)%s; within %.2f of 0.2: %zu start%s%s%s%s",
             b->n, b->n, b->min, b->max, b->median, b->finite < b->n ? ", some never cross" : "",
             PAPER_TOL, k, k == 1 ? "" : "s", k ? (k == 1 ? " (seed " : " (seeds ") : "",
             k ? seeds : "", k ? ")" : "");
    if (k)
        snprintf(finding, flen,
                 "finding: the paper's &asymp; 0.2 is the crossing of %zu start%s in %zu; the "
                 "median start crosses at %.3f",
                 k, k == 1 ? "" : "s", b->n, b->median);
    else
        snprintf(finding, flen,
                 "finding: none of %zu starts crosses within %.2f of the paper's 0.2; the median "
                 "start crosses at %.3f",
                 b->n, PAPER_TOL, b->median);
}

void report_basins_html(FILE *f, const report_values *v) {
    const report_basins *b = &v->basins;
    if (!b->n) {
        fprintf(f, "<p class=\"bad\">No start's crossing could be read.</p>\n");
        return;
    }
    char seeds[512];
    size_t k = paper_like(b, seeds, sizeof seeds);
    fprintf(f,
            "<p>Over %zu starts (seeds 1 - %zu) the crossing &sigma;<sub>1/2</sub> of a "
            "single start's P(ring | &sigma;) runs from %.3f to %.3f, median %.3f (%zu cross "
            "within the range); seed 1, the start of Fig. 2, is one of them (its crossing is "
            "given once, from Fig. 2's finer sweep, in the table's transition row; the grey "
            "mark of the left panel is this coarser sweep's estimate of it). Within %.2f of the "
            "paper's "
            "0.2: %zu start%s%s%s%s. The model reproduces the paper's picture for those starts; "
            "which start the paper used is not stated.</p>\n",
            b->n, b->n, b->min, b->max, b->median, b->finite, PAPER_TOL, k, k == 1 ? "" : "s",
            k ? (k == 1 ? " (seed " : " (seeds ") : "", k ? seeds : "", k ? ")" : "");
    if (k)
        fprintf(f,
                "<p>One of them alone: <code>delayswarm sweep --sigma 0:0.3:16 -R 10 --seed "
                "%s --t-end 200 --window 150:200 --plot-dir one/</code></p>\n",
                strtok(seeds, ","));
}
