/*
 * bench_signal.c - the cost of distance-dependent delays (docs/model.md, "Finite signal speed"):
 * ns per pair-step of full Heun steps (ds_swarm_step, 1 thread) at a finite signal speed c, each
 * beside the constant-delay run of the same parameters in the same process (ratio = finite c /
 * constant delay). A benchmark, not a test: it asserts nothing.
 *
 * A pair-step is one unordered pair {i, j} in one step, as in the other benchmarks; a finite c
 * solves both directions of a pair, so the cost per directed link and step is half the pair's
 * ("ns/link"). Runs: c = inf (the constant-delay kernel), c = 1e12 (the finite-speed kernel with
 * one Newton pass: the distance term is ~1e-12 steps), c = 10, 5, 2 (more passes as the sources
 * get faster relative to c) and the explicit variant at c = 2 (one interpolation, no iteration).
 * Delays: the truncated Gaussian 2 +- 0.5, dt = 0.01, signal_range 10 (the defaults otherwise).
 * Each run is first stepped to t = 3 untimed, so that the delays read the moving past (before
 * t ~ tau0 + d / c every source's delayed position is its constant history, where Newton
 * converges at once), then timed over whole blocks of 16 steps for at least 0.5 s of the
 * thread's CPU time (CLOCK_THREAD_CPUTIME_ID: another process's load does not count, its cache
 * pressure does). A run that stops with an error (DS_ERR_RANGE) is timed over the steps it made
 * and says so. "MB" is ds_params_memory_estimate (the history ring grows by R / c).
 * Usage: bench_signal [N ...]   (default 50 150 500).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "signal_speed.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
    double ns;     /* per pair-step */
    double t_stop; /* the time where a step failed, or -1 */
    ds_status st;
} timing;

static timing time_steps(const ds_params *p, double secs) {
    timing r = {.ns = -1.0, .t_stop = -1.0, .st = DS_OK};
    ds_swarm *s = NULL;
    if ((r.st = ds_swarm_create(p, &s)) != DS_OK)
        return r;
    const uint64_t warm = (uint64_t)llround(3.0 / p->dt);
    for (uint64_t k = 0; k < warm && r.st == DS_OK; k++)
        r.st = ds_swarm_step(s);
    size_t steps = 0;
    const double t0 = bench_cpu_now();
    double el = 0.0;
    while (el < secs && r.st == DS_OK) {
        for (int k = 0; k < 16 && r.st == DS_OK; k++)
            if ((r.st = ds_swarm_step(s)) == DS_OK)
                steps++;
        el = bench_cpu_now() - t0;
    }
    if (r.st != DS_OK)
        r.t_stop = ds_swarm_time(s);
    ds_swarm_free(s);
    const double n = (double)p->n;
    if (steps)
        r.ns = el / (double)steps / (n * (n - 1.0) / 2.0) * 1e9;
    return r;
}

static void bench(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    const double speeds[] = {1e12, 10.0, 5.0, 2.0, 2.0};
    const double mb0 = (double)ds_params_memory_estimate(&p) / 1048576.0;
    for (int r = 0; r < 5; r++) {
        ds_params q = p;
        q.signal_speed = speeds[r];
        q.signal_explicit = r == 4;
        char label[64];
        snprintf(label, sizeof label, "%s c=%g", r == 4 ? "explicit" : "implicit", speeds[r]);
        const timing base = time_steps(&p, 0.5); /* the constant-delay run, just before */
        const timing fin = time_steps(&q, 0.5);
        const double mb = (double)ds_params_memory_estimate(&q) / 1048576.0;
        printf("%6zu  %-18s  %9.3f  %9.3f  %9.3f  %7.2fx  %8.2f  %5.2fx", n, label, base.ns, fin.ns,
               0.5 * fin.ns, fin.ns / base.ns, mb, mb / mb0);
        if (fin.st != DS_OK)
            printf("  stopped: %s at t = %.2f", ds_strerror(fin.st), fin.t_stop);
        printf("\n");
        fflush(stdout);
    }
}

int main(int argc, char **argv) {
    printf("# kernel paths: constant delay %s, finite speed %s; 1 thread; ns/ps = ns per "
           "pair-step of full Heun steps (thread CPU time), ns/link = per directed link\n",
           ds__cpu_isa_name(ds__cpu_isa()), ds__cpu_isa_name(ds__signal_isa()));
    printf("#     N  run                 const ns/ps  c ns/ps   ns/link    ratio       MB  "
           "MB ratio\n");
    static const size_t defaults[] = {50, 150, 500};
    bench_each_n(argc, argv, bench, defaults, sizeof defaults / sizeof defaults[0]);
    return 0;
}
