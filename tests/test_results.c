/*
 * test_results.c - sweep results: Wilson intervals against published values, per-point
 * aggregates against hand-computed ones, and the HDF5 results file round trip.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    uint64_t k, n;
    double lo, hi; /* 95% Wilson interval, computed independently to 4 decimals */
} wcase;

/* Values of the closed form (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n),
 * z = 1.96, evaluated separately (python3, rounded to 4 decimals; tolerance half a unit of the
 * last decimal plus the z rounding). */
static const wcase wcases[] = {
    {0, 10, 0.0, 0.2775},    {10, 10, 0.7225, 1.0},     {5, 10, 0.2366, 0.7634},
    {1, 29, 0.0061, 0.1718}, {50, 100, 0.4038, 0.5962}, {0, 100, 0.0, 0.0370},
};

/* Files the fuzzer found (fuzz/corpus/results, tests/attack/data): a compound member whose
 * offset lies past the end of the record made HDF5 1.10's conversion read out of bounds; a
 * symbol table whose B-tree node lies past the end of the file, which HDF5 reports as a failed
 * read caused by "Address overflowed" and which was taken for the machine's I/O error
 * (DS_ERR_EXTERNAL) instead of the file's fault (h5util.c, note_overflow). */
static void test_malformed(void) {
    const char *src = getenv("DS_SOURCE_DIR"); /* ctest sets it; else the configured tree */
    if (!src)
        src = DS_TEST_SOURCE_DIR;
    static const char *const files[][2] = {
        {"member_offset_past_end.h5res", "member offset past the record refused"},
        {"address_past_end.h5res", "a B-tree node past the file's end refused as malformed"}};
    for (size_t f = 0; f < 2; f++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/tests/attack/data/%s", src, files[f][0]);
        ds_run_record *runs = NULL;
        size_t n = 0;
        char sig[64];
        ds_status st = ds_results_read(path, &runs, &n, sig, sizeof sig, NULL, 0, NULL);
        tu_check(st == DS_ERR_FORMAT && runs == NULL, files[f][1], "status %d (%s)", (int)st, path);
        free(runs);
    }
}

int main(void) {
    for (size_t c = 0; c < sizeof wcases / sizeof wcases[0]; c++) {
        double lo, hi;
        ds_wilson_interval(wcases[c].k, wcases[c].n, 1.959963984540054, &lo, &hi);
        char name[64];
        snprintf(name, sizeof name, "Wilson %llu/%llu", (unsigned long long)wcases[c].k,
                 (unsigned long long)wcases[c].n);
        tu_check(fabs(lo - wcases[c].lo) < 6e-5 && fabs(hi - wcases[c].hi) < 6e-5, name,
                 "[%.5f, %.5f] vs [%.4f, %.4f]", lo, hi, wcases[c].lo, wcases[c].hi);
    }
    test_malformed();
    /* Two points, 4 runs each, out of order. */
    ds_run_record runs[8];
    memset(runs, 0, sizeof runs);
    const int states[8] = {DS_STATE_RING,     DS_STATE_ROTATING,    DS_STATE_RING,
                           DS_STATE_RING,     DS_STATE_ROTATING,    DS_STATE_ROTATING,
                           DS_STATE_ROTATING, DS_STATE_UNCLASSIFIED};
    const double md[8] = {0.7, 0.01, 0.72, 0.71, 0.02, 0.03, 0.01, 0.4};
    for (int q = 0; q < 8; q++) {
        int r = (q * 5) % 8; /* shuffled storage order */
        runs[r].run = q;
        runs[r].point = q / 4;
        runs[r].realization = q % 4;
        runs[r].n = 50;
        runs[r].a = 2;
        runs[r].mu = 2;
        runs[r].sigma = 0.1 * (q / 4);
        runs[r].state = states[q];
        runs[r].mean_distance = md[q];
        runs[r].wall_time = 0.1 * q;
        /* residence: point 0 spends 10 + q in the ring with q exits (0 + 1 + 2 + 3 = 6 exits
         * over 46) and no compact time; point 1 time in both, no exit from compact */
        runs[r].ring_time = q < 4 ? 10.0 + q : 1.0;
        runs[r].ring_exits = q < 4 ? (uint64_t)q : 1;
        runs[r].compact_time = q < 4 ? 0.0 : 5.0;
    }
    ds_point_summary *ps = NULL;
    size_t np = 0;
    ds_point_summaries(runs, 8, &ps, &np);
    double m0 = (0.7 + 0.01 + 0.72 + 0.71) / 4.0;
    double sd0 = sqrt(((0.7 - m0) * (0.7 - m0) + (0.01 - m0) * (0.01 - m0) +
                       (0.72 - m0) * (0.72 - m0) + (0.71 - m0) * (0.71 - m0)) /
                      3.0);
    tu_check(np == 2 && ps[0].runs == 4 && ps[0].count[DS_STATE_RING] == 3 &&
                 ps[1].count[DS_STATE_ROTATING] == 3 && ps[1].count[DS_STATE_UNCLASSIFIED] == 1 &&
                 fabs(ps[0].p_ring - 0.75) < 1e-15 && fabs(ps[0].md_mean - m0) < 1e-15 &&
                 fabs(ps[0].md_sd - sd0) < 1e-14,
             "point aggregates by hand", "np %zu ring %llu mean %.17g vs %.17g", np,
             (unsigned long long)(np ? ps[0].count[DS_STATE_RING] : 0), np ? ps[0].md_mean : 0, m0);
    /* residence = the point's time over its exits: 46 / 6; 4 / 4; no exit: inf; no time: nan */
    tu_check(np == 2 && fabs(ps[0].residence_ring - 46.0 / 6.0) < 1e-15 &&
                 isnan(ps[0].residence_compact) && ps[1].residence_ring == 1.0 &&
                 isinf(ps[1].residence_compact),
             "mean residence times by hand", "%g %g %g %g", ps[0].residence_ring,
             ps[0].residence_compact, ps[1].residence_ring, ps[1].residence_compact);
    free(ps);
    char path[600];
    snprintf(path, sizeof path, "%s/r.h5", tu_tmpdir());
    ds_status st = ds_results_write(path, runs, 8, "abc123", "test sweep", 16, "0/2");
    ds_run_record *back = NULL;
    size_t nb = 0;
    char sig[32], desc[64];
    uint64_t total = 0;
    ds_status rt = ds_results_read(path, &back, &nb, sig, sizeof sig, desc, sizeof desc, &total);
    int sorted = nb == 8;
    for (size_t q = 0; sorted && q < nb; q++)
        sorted = back[q].run == (int64_t)q && back[q].mean_distance == md[q] &&
                 back[q].state == states[q];
    tu_check(st == DS_OK && rt == DS_OK && sorted && !strcmp(sig, "abc123") &&
                 !strcmp(desc, "test sweep") && total == 16,
             "results file round trip (sorted by run)", "write %s read %s n %zu sig '%s'",
             ds_strerror(st), ds_strerror(rt), nb, sig);
    free(back);
    tu_check(ds_results_read("/nonexistent/r.h5", &back, &nb, NULL, 0, NULL, 0, NULL) == DS_ERR_IO,
             "missing results file", "wrong status");
    tu_check(ds_results_write("/nonexistent/dir/r.h5", runs, 8, "x", "", 8, NULL) == DS_ERR_IO,
             "unwritable results file", "wrong status");
    remove(path);
    remove(tu_tmpdir());
    return tu_finish();
}
