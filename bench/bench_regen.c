/*
 * bench_regen.c - regenerated against stored stencils (ds_params.stencils) in the same process:
 * the swarm's set-up time, ns per pair-step of whole Heun steps, the resident memory each mode
 * adds and the library's estimate, and whether the two final states are bit-identical. A
 * benchmark, not a test: it asserts nothing.
 *
 * Usage: bench_regen N STEPS THREADS LAW [stored|regenerate|both]
 *   LAW: fixed (tau = 2, the default model), uniform (tau uniform on [1.5, 2.5]) or gauss
 *   (truncated Gaussian mu = 2, sigma = 0.5, the paper's sweep range); dt = 0.01.
 * The first line times one delay draw of the law (what a regenerated stencil costs on top of
 * the kernel, once per block), one at a time and along a row (what the regeneration does). A
 * pair-step is one unordered pair in one step. The steps start at t = 0 and cover whole blocks of
 * 16 where STEPS is a multiple of 16 (the set-up computes the t = 0 block as well).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Resident set size now, in MB (VmRSS of /proc/self/status). */
static double rss_mb(void) {
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    double kb = 0.0;
    while (f && fgets(line, sizeof line, f))
        if (!strncmp(line, "VmRSS:", 6))
            kb = atof(line + 6);
    if (f)
        fclose(f);
    return kb / 1024.0;
}

typedef struct {
    double setup, step_ns, rss, estimate;
    double *state;
} result;

static int run(ds_params p, size_t steps, result *r) {
    double m0 = rss_mb(), t0 = now();
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK) {
        fprintf(stderr, "bench_regen: create failed: %s\n", ds_strerror(st));
        return 1;
    }
    r->setup = now() - t0;
    r->estimate = (double)ds_params_memory_estimate(&p) / 1048576.0;
    t0 = now();
    ds_stop_reason why;
    st = ds_swarm_integrate(s, (double)steps * p.dt, NULL, NULL, &why);
    double el = now() - t0;
    r->rss = rss_mb() - m0;
    double pairs = (double)p.n * (double)(p.n - 1) / 2.0;
    r->step_ns = el / (double)steps / pairs * 1e9;
    r->state = malloc(4 * p.n * sizeof *r->state);
    ds_swarm_positions(s, r->state);
    ds_swarm_velocities(s, r->state + 2 * p.n);
    ds_swarm_free(s);
    return st != DS_OK;
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: bench_regen N STEPS THREADS fixed|uniform|gauss "
                        "[stored|regenerate|both]\n");
        return 2;
    }
    ds_params p = ds_params_default();
    p.n = (size_t)atol(argv[1]);
    size_t steps = (size_t)atol(argv[2]);
    p.threads = atoi(argv[3]);
    const char *law = argv[4], *which = argc > 5 ? argv[5] : "both";
    if (!strcmp(law, "uniform")) {
        p.delay.kind = DS_DELAY_UNIFORM;
        p.delay.lo = 1.5;
        p.delay.hi = 2.5;
    } else if (!strcmp(law, "gauss")) {
        p.delay.sigma = 0.5;
    } else if (strcmp(law, "fixed")) {
        fprintf(stderr, "bench_regen: unknown law '%s'\n", law);
        return 2;
    }
    p.max_memory = SIZE_MAX; /* the benchmark's caller decides */
    /* What one regenerated stencil costs beyond the kernel: a draw of the law, one thread, one
     * at a time (ds_delay_dist_sample_pair) and along rows of 1000 (ds__delay_row, what the
     * regeneration calls; the same bits). */
    double t0 = now(), sink = 0.0, row[1000];
    const size_t draws = 1000000;
    for (size_t q = 0; q < draws; q++)
        sink += ds_delay_dist_sample_pair(&p.delay, p.delay_seed, q % 1000 + 1000, q / 1000);
    double draw_ns = (now() - t0) / (double)draws * 1e9;
    t0 = now();
    double sink_row = 0.0; /* the same pairs in the same order: the same sum */
    for (size_t j = 0; j < draws / 1000; j++) {
        ds__delay_row(&p.delay, p.delay_seed, 0, 0, j, 1000, 1000, row);
        for (size_t k = 0; k < 1000; k++)
            sink_row += row[k];
    }
    double row_ns = (now() - t0) / (double)draws * 1e9;
    int do_regen = strcmp(which, "stored") != 0, do_stored = strcmp(which, "regenerate") != 0;
    result rg = {0}, sd = {0};
    printf("# N = %zu, %zu steps, %d threads, law %s, dt = %g, kernel %s\n", p.n, steps, p.threads,
           law, p.dt, ds__cpu_isa_name(ds__cpu_isa()));
    printf("# delay draw (one thread): %.1f ns one at a time, %.1f ns along a row (%.2f ns per "
           "pair-step at one draw per block of %d steps); sums %s\n",
           draw_ns, row_ns, row_ns / DS__BLOCK, DS__BLOCK,
           sink == sink_row ? "identical" : "DIFFER");
    printf("# mode        setup_s  ns/pair-step  rss_MB  estimate_MB\n");
    if (do_regen) {
        p.stencils = DS_STENCILS_REGENERATE;
        if (run(p, steps, &rg))
            return 1;
        printf("regenerate  %8.2f  %12.3f  %6.0f  %11.0f\n", rg.setup, rg.step_ns, rg.rss,
               rg.estimate);
        fflush(stdout);
    }
    if (do_stored) {
        p.stencils = DS_STENCILS_STORED;
        if (run(p, steps, &sd))
            return 1;
        printf("stored      %8.2f  %12.3f  %6.0f  %11.0f\n", sd.setup, sd.step_ns, sd.rss,
               sd.estimate);
    }
    if (do_regen && do_stored)
        printf("# regenerate / stored per pair-step: %.2f; final states %s\n",
               rg.step_ns / sd.step_ns,
               memcmp(rg.state, sd.state, 4 * p.n * sizeof *rg.state) ? "DIFFER" : "identical");
    free(rg.state);
    free(sd.state);
    return 0;
}
