/*
 * bench_util.h - what the benchmarks share, header only (static inline: each source in bench/ is
 * its own executable): the two clocks, wall time (CLOCK_MONOTONIC) and the calling thread's CPU
 * time (CLOCK_THREAD_CPUTIME_ID: another process's load does not count, its cache pressure does);
 * whole Heun steps timed on either; one time block of the pair kernel as a run calls it; and the
 * loop of main over the agent counts N of the command line, or the benchmark's defaults.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_BENCH_UTIL_H
#define DS_BENCH_UTIL_H

#include "internal.h"

#include <stdlib.h>
#include <time.h>

static inline double bench_clock(clockid_t id) {
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Wall seconds. */
static inline double bench_wall_now(void) {
    return bench_clock(CLOCK_MONOTONIC);
}

/* The calling thread's CPU seconds. */
static inline double bench_cpu_now(void) {
    return bench_clock(CLOCK_THREAD_CPUTIME_ID);
}

/* Seconds per step of `steps` whole steps of s from its current state, on the clock now
 * (bench_wall_now or bench_cpu_now). */
static inline double bench_time_steps(ds_swarm *s, size_t steps, double (*now)(void)) {
    double t0 = now();
    for (size_t q = 0; q < steps; q++)
        ds_swarm_step(s);
    return (now() - t0) / (double)steps;
}

/* One time block of the pair kernel as a run calls it, 1 thread: the long pairs once, then the
 * short pairs at each of the DS__BLOCK steps, the ring's slots from index e on (modulo pp->L);
 * the sums go to pp->block and out. */
static inline void bench_pairs_block(ds__pairs *pp, const double *hist, size_t e, double *out) {
    ds__pairs_long(pp, hist, e % pp->L, 1);
    for (size_t t = 0; t < DS__BLOCK; t++)
        ds__pairs_short(pp, hist, (e + t) % pp->L, out, 1);
}

/* bench(N) for each N of the command line (argv[1] on), else for each of the n defaults. */
static inline void bench_each_n(int argc, char **argv, void (*bench)(size_t),
                                const size_t *defaults, size_t n) {
    if (argc > 1)
        for (int q = 1; q < argc; q++)
            bench((size_t)strtoul(argv[q], NULL, 10));
    else
        for (size_t q = 0; q < n; q++)
            bench(defaults[q]);
}

/* The delay of pair (i, j) for ds__pairs_init: law ctx (a ds_delay_dist), delay seed 1, one draw
 * per unordered pair. */
static inline double bench_tau_pair(const void *ctx, size_t i, size_t j) {
    const ds_delay_dist *d = ctx;
    return ds_delay_dist_sample_pair(d, 1, i < j ? i : j, i < j ? j : i);
}

/* qsort's comparison of doubles, ascending. */
static inline int bench_cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif
