/*
 * bench_step.c - where the time of a Heun step goes: the whole step (ds_swarm_step) against the
 * pair kernel alone (one long-pair block per DS__BLOCK steps plus the short pairs at every step,
 * on the swarm's own stencils and ring), the difference being the O(N) part (predictor,
 * corrector, ring writes, block bookkeeping and, inside the averaging window, the observables).
 * Each on two step paths in the same run: the two passes (predictor, corrector) the step had
 * before the fused one, forced with ds__swarm_force_step, and the default (fused, heun.c). Then
 * the paper's Monte Carlo run (N = 50, T = 300, sigma = 0.3, window 240 to 300) end to end on
 * both, and its set-up (ds_swarm_create and ds_swarm_free) alone. A benchmark, not a test: it
 * asserts nothing.
 *
 * Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), one thread, so that other processes
 * on a shared machine inflate them less than wall time; each figure is the median of REPS
 * repeats. A pair-step is one unordered pair in one evaluation of the delayed sum (bench_kernel.c).
 * The "MC" column weights the steps as a T = 300 run with the window [240, 300] does: 80% outside
 * the window, 20% inside.
 * Usage: bench_step [N ...]   (default 50 150 500); delays 2 +- 0.3, dt = 0.01.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "internal.h"
#include "swarm_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { REPS = 7 };

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return v[n / 2];
}

static ds_params paper_params(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.3;
    p.threads = 1;
    return p;
}

/* CPU seconds per step of `steps` whole steps (a multiple of DS__BLOCK) from the current state. */
static double time_steps(ds_swarm *s, size_t steps) {
    return bench_time_steps(s, steps, bench_cpu_now);
}

/* CPU seconds per step of the pair kernel as a run calls it, on the swarm's stencils and ring. */
static double time_kernel(ds_swarm *s, size_t steps) {
    double *out = malloc(2 * s->n * sizeof *out), sink = 0.0;
    memset(out, 0, 2 * s->n * sizeof *out);
    double t0 = bench_cpu_now();
    for (size_t k = 0; k < steps; k += DS__BLOCK) {
        bench_pairs_block(&s->pairs, s->hist, k + 1, out);
        sink += s->pairs.block[k % (2 * s->n)];
    }
    double dt = (bench_cpu_now() - t0) / (double)steps;
    if (sink == 12345.678)
        printf("#\n");
    free(out);
    return dt;
}

/* Median CPU seconds per step outside and inside the window on the forced step path (DS__STEP_*
 * or -1: automatic), and of the kernel alone; the paths alternate inside each repeat, so a
 * busy neighbour slows both alike. */
static void bench(size_t n) {
    ds_params p = paper_params(n);
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK) {
        fprintf(stderr, "bench_step: cannot create a swarm of %zu\n", n);
        return;
    }
    const double pairs = (double)n * (double)(n - 1) / 2.0;
    /* About 0.05 s per measurement, whole blocks. */
    size_t steps = ((size_t)(5e7 / pairs / 0.6) / DS__BLOCK + 1) * DS__BLOCK;
    ds_swarm_set_window(s, 1e6, 1e6 + 1.0); /* the window far ahead: no observables */
    time_steps(s, steps);                   /* warm-up (and off the start's transient) */
    const int paths[2] = {DS__STEP_TWO_PASS, -1};
    double out_w[2][REPS], in_w[2][REPS], kern[REPS];
    for (int r = 0; r < REPS; r++) {
        for (int q = 0; q < 2; q++) {
            ds__swarm_force_step(paths[q]);
            ds_swarm_set_window(s, 1e6, 1e6 + 1.0);
            out_w[q][r] = time_steps(s, steps);
            double now = ds_swarm_time(s);
            ds_swarm_set_window(s, now, now + 1e6);
            in_w[q][r] = time_steps(s, steps);
        }
        kern[r] = time_kernel(s, steps);
    }
    ds__swarm_force_step(-1);
    const double k = median(kern, REPS);
    double mcs[2];
    for (int q = 0; q < 2; q++) {
        double o = median(out_w[q], REPS), i = median(in_w[q], REPS), mc = 0.8 * o + 0.2 * i;
        mcs[q] = mc;
        printf("%6zu  %-9s  %9.1f  %9.1f  %9.1f  %9.1f  %8.3f  %8.3f  %9.3f  %5.0f%%", n,
               q ? "fused" : "two-pass", o * 1e9, i * 1e9, k * 1e9, (mc - k) * 1e9,
               mc / pairs * 1e9, k / pairs * 1e9, (mc - k) / pairs * 1e9, 100.0 * (mc - k) / mc);
        if (q)
            printf("  %5.2fx %5.2fx", (mcs[0] - k) / (mc - k), mcs[0] / mc);
        printf("\n");
    }
    ds_swarm_free(s);
}

/* The paper's Monte Carlo run end to end (create, T = 300, summary, free) on each path, and the
 * set-up alone. */
static void paper_run(void) {
    ds_params p = paper_params(50);
    const int paths[2] = {DS__STEP_TWO_PASS, -1};
    double run[2][REPS], setup[REPS];
    for (int r = 0; r < REPS; r++) {
        for (int q = 0; q < 2; q++) {
            ds__swarm_force_step(paths[q]);
            ds_swarm *s = NULL;
            ds_summary sm;
            double t0 = bench_cpu_now();
            ds_swarm_create(&p, &s);
            ds_swarm_integrate(s, 300.0, NULL, NULL, NULL);
            ds_swarm_summary(s, NULL, &sm);
            ds_swarm_free(s);
            run[q][r] = bench_cpu_now() - t0;
        }
        ds__swarm_force_step(-1);
        double t0 = bench_cpu_now();
        for (int q = 0; q < 20; q++) {
            ds_swarm *s = NULL;
            p.delay_seed = (uint64_t)(q + 2);
            ds_swarm_create(&p, &s);
            ds_swarm_free(s);
        }
        p.delay_seed = 1;
        setup[r] = (bench_cpu_now() - t0) / 20.0;
    }
    double t0 = median(run[0], REPS), t1 = median(run[1], REPS), su = median(setup, REPS);
    printf("# paper run N=50 T=300 sigma=0.3, s CPU per run: two-pass %.4f, fused %.4f (%.2fx); "
           "set-up %.5f\n",
           t0, t1, t0 / t1, su);
    printf("# 10,000 such runs on 2 unshared cores: two-pass %.0f s, fused %.0f s\n",
           t0 * 10000.0 / 2.0, t1 * 10000.0 / 2.0);
}

int main(int argc, char **argv) {
    printf("# kernel path: %s, 1 thread, CPU time per step (median of %d), ns/ps = ns per "
           "pair-step\n",
           ds__cpu_isa_name(ds__cpu_isa()), REPS);
    printf("# MC = 0.8 out + 0.2 in (a T = 300 run, window [240, 300]); O(N) = step - kernel;\n"
           "# two-pass: the step before the fusion (ds__swarm_force_step), fused: the default\n");
    printf("#     N  path        out ns/st   in ns/st  kern ns/st  O(N) MC ns  MC ns/ps  "
           "kern/ps  O(N) MC/ps  share  O(N) and step speed-up\n");
    static const size_t defaults[] = {50, 150, 500};
    bench_each_n(argc, argv, bench, defaults, sizeof defaults / sizeof defaults[0]);
    paper_run();
    return 0;
}
