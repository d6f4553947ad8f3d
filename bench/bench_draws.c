/*
 * bench_draws.c - ns per delay draw for every law, one thread: along rows (ds__delay_row, what the
 * set-up and the regenerated stencils call: the counter-based uniforms of the row, then the law's
 * quantile_run), and one at a time (ds_delay_dist_sample_pair, which also forms the law's
 * constants per call). The uniforms alone (ds__uniform0_run) are timed too, as the floor. A
 * benchmark, not a test: it asserts nothing (test_draws.c checks the draws).
 *
 * Usage: bench_draws [DRAWS] [REPEATS] [PATH]   (default 10^6 draws per law in rows of 1000, best
 * of 3, on the best instruction-set path; PATH scalar, avx2 or avx512 forces one, which the rows
 * give the same bits on)
 * Target (issue 29): <= 5 ns per draw along a row for every law.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: the machine may be shared */
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const double emp_x[] = {1.0, 1.12, 1.3,  1.31, 1.45, 1.6, 1.7,  1.7, 1.82, 1.9, 2.0, 2.05,
                               2.1, 2.2,  2.25, 2.3,  2.4,  2.5, 2.55, 2.6, 2.7,  2.8, 3.0, 3.4};

#define ROW 1000

/* Best of `rep` passes of `draws` draws along rows: ns per draw; *sink keeps the work. */
static double time_rows(const ds_delay_dist *d, size_t draws, int rep, int uniforms_only,
                        double *sink) {
    static double row[ROW];
    double best = INFINITY;
    for (int r = 0; r < rep; r++) {
        double t0 = now();
        for (size_t j = 0; j < draws / ROW; j++) {
            if (uniforms_only) {
                uint32_t base[4] = {(uint32_t)j, 0, ROW + 1, 0}, step[4] = {0, 0, 1, 0};
                ds__uniform0_run(1, DS__TAG_DELAY, base, step, ROW, row);
            } else {
                ds__delay_row(d, 1, 0, 0, j, ROW + 1, ROW, row);
            }
            *sink += row[j % ROW];
        }
        double el = (now() - t0) / (double)(draws / ROW * ROW) * 1e9;
        best = el < best ? el : best;
    }
    return best;
}

static double time_single(const ds_delay_dist *d, size_t draws, double *sink) {
    double t0 = now();
    for (size_t q = 0; q < draws; q++)
        *sink += ds_delay_dist_sample_pair(d, 1, q % ROW + ROW + 1, q / ROW);
    return (now() - t0) / (double)draws * 1e9;
}

typedef struct {
    const char *name;
    ds_delay_dist d;
} law_row;

int main(int argc, char **argv) {
    size_t draws = argc > 1 ? (size_t)atol(argv[1]) : 1000000;
    int rep = argc > 2 ? atoi(argv[2]) : 3;
    int isa = -1;
    if (argc > 3)
        for (int k = 0; k < DS__ISA_COUNT; k++)
            if (!strcmp(argv[3], (const char *[]){"scalar", "avx2", "avx512"}[k]))
                isa = k;
    if (draws < ROW || rep < 1 || (argc > 3 && (isa < 0 || !ds__cpu_force_isa(isa)))) {
        fprintf(stderr,
                "usage: bench_draws [DRAWS >= %d] [REPEATS >= 1] [scalar|avx2|avx512 (this CPU "
                "has)]\n",
                ROW);
        return 2;
    }
    law_row law[12];
    int n = 0;
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.15;
    law[n++] = (law_row){"gauss mu 2 sigma 0.15 [0,inf)", d};
    d.sigma = 0.5;
    law[n++] = (law_row){"gauss mu 2 sigma 0.5 [0,inf)", d};
    d.lower = 3.0;
    law[n++] = (law_row){"gauss mu 2 sigma 0.5 [3,inf)", d};
    d.sigma = 0.15; /* 6.7 sigma out: AS 241's far branch (r > 5) for every draw */
    law[n++] = (law_row){"gauss mu 2 sigma 0.15 [3,inf)", d};
    const ds_delay_kind kinds[] = {DS_DELAY_UNIFORM,     DS_DELAY_GAMMA,   DS_DELAY_LOGNORMAL,
                                   DS_DELAY_EXPONENTIAL, DS_DELAY_MIXTURE, DS_DELAY_EMPIRICAL};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        d = ds_delay_dist_default();
        d.kind = kinds[k];
        if (d.kind == DS_DELAY_EMPIRICAL) {
            d.samples = emp_x;
            d.nsamples = sizeof emp_x / sizeof emp_x[0];
        }
        law[n++] = (law_row){ds_delay_kind_name(d.kind), d};
    }
    double sink = 0.0;
    printf("# %zu draws per law, rows of %d, best of %d, one thread, uniforms on the %s path\n",
           draws, ROW, rep, ds__cpu_isa_name(ds__cpu_isa()));
    printf("# %-30s %10s %12s %8s\n", "law", "row_ns", "single_ns", "<=5ns");
    printf("  %-30s %10.2f %12s %8s\n", "(the uniforms alone)", time_rows(&d, draws, rep, 1, &sink),
           "-", "-");
    for (int k = 0; k < n; k++) {
        double rn = time_rows(&law[k].d, draws, rep, 0, &sink);
        double sn = time_single(&law[k].d, draws / 10 > ROW ? draws / 10 : ROW, &sink);
        printf("  %-30s %10.2f %12.2f %8s\n", law[k].name, rn, sn, rn <= 5.0 ? "met" : "NOT met");
        fflush(stdout);
    }
    printf("# (sum %g)\n", sink);
    return 0;
}
