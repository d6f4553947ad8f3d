/*
 * bench_noise.c - the cost of the noise (docs/model.md, "Noise"): ns per pair-step of full Heun
 * steps (ds_swarm_step, 1 thread) with velocity and heading noise, each beside the deterministic
 * run of the same parameters in the same process (ratio = noisy / deterministic). A benchmark,
 * not a test: it asserts nothing.
 *
 * The noise adds O(N) work per step (one Philox draw, a logarithm, a square root, a cosine and a
 * sine per agent, the Box-Muller pair), against the O(N^2) pair sum: its share falls as 1/N.
 * Delays: the truncated Gaussian 2 +- 0.5, dt = 0.01; D = 0.01. Timed over whole blocks of 16
 * steps for at least 0.5 s of the thread's CPU time (CLOCK_THREAD_CPUTIME_ID).
 * Usage: bench_noise [N ...]   (default 50 150 1000).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ns per pair-step over whole blocks, at least secs of CPU time; -1 if the run cannot start. */
static double time_steps(const ds_params *p, double secs) {
    ds_swarm *s = NULL;
    if (ds_swarm_create(p, &s) != DS_OK)
        return -1.0;
    size_t steps = 0;
    const double t0 = now();
    double el = 0.0;
    while (el < secs) {
        for (int k = 0; k < DS__BLOCK; k++)
            ds_swarm_step(s);
        steps += DS__BLOCK;
        el = now() - t0;
    }
    ds_swarm_free(s);
    const double n = (double)p->n;
    return el / (double)steps / (n * (n - 1.0) / 2.0) * 1e9;
}

static void bench(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    for (int kind = 0; kind < 2; kind++) {
        ds_params q = p;
        q.noise = 0.01;
        q.noise_kind = kind ? DS_NOISE_HEADING : DS_NOISE_VELOCITY;
        const double base = time_steps(&p, 0.5), noisy = time_steps(&q, 0.5);
        printf("%6zu  %-9s  %9.3f  %9.3f  %7.2fx  %9.1f\n", n, ds_noise_kind_name(q.noise_kind),
               base, noisy, noisy / base,
               (noisy - base) * ((double)n - 1.0) / 2.0); /* extra ns per agent-step */
        fflush(stdout);
    }
}

int main(int argc, char **argv) {
    printf("# pair-sum path %s; 1 thread; ns per pair-step of full Heun steps (thread CPU "
           "time)\n",
           ds__cpu_isa_name(ds__cpu_isa()));
    printf("#     N  noise      D = 0 ns/ps  D > 0 ns/ps  ratio  extra ns/agent-step\n");
    if (argc > 1)
        for (int q = 1; q < argc; q++)
            bench((size_t)strtoul(argv[q], NULL, 10));
    else {
        bench(50);
        bench(150);
        bench(1000);
    }
    return 0;
}
