/*
 * bench_switching.c - the cost of time-varying delays (docs/model.md, "Time-varying delays"): ns
 * per pair-step of full Heun steps (ds_swarm_step, 1 thread) with random switching at rates
 * lambda = 0, 0.01, 0.1, 1 per time unit and with the modulation, each beside the static run of
 * the same parameters in the same process (ratio = time-varying / static). A benchmark, not a
 * test: it asserts nothing.
 *
 * A pair-step is one unordered pair {i, j} in one step. Delays: the truncated Gaussian 2 +- 0.5,
 * dt = 0.01 (bench_kernel.c's); then, switching at lambda = 1, a mixture 0.5 N(1.5, 0.2^2) +
 * 0.5 N(2.5, 0.2^2) and the gamma law (shape 4, scale 0.5), each beside its own static run. The
 * first block of a run (where switching builds its state for the step from the seed) is timed apart
 * as "sync ms", the cost of a create or a restart. Times are the thread's CPU time
 * (CLOCK_THREAD_CPUTIME_ID), not wall time, so that a shared machine's other load does not count
 * (its cache pressure still does). Usage: bench_switching [N ...]   (default 150 1000).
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

/* ns per pair-step over whole blocks, at least `secs` seconds; *sync: the first block's ms. */
static double time_steps(const ds_params *p, double secs, double *sync) {
    ds_swarm *s = NULL;
    if (ds_swarm_create(p, &s) != DS_OK)
        return -1.0;
    double t0 = now();
    for (int k = 0; k < DS__BLOCK; k++)
        ds_swarm_step(s);
    *sync = (now() - t0) * 1e3;
    size_t steps = 0;
    t0 = now();
    double el = 0.0;
    while (el < secs) {
        for (int k = 0; k < DS__BLOCK; k++)
            ds_swarm_step(s);
        steps += DS__BLOCK;
        el = now() - t0;
    }
    ds_swarm_free(s);
    double n = (double)p->n;
    return el / (double)steps / (n * (n - 1.0) / 2.0) * 1e9;
}

static void bench(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    const double rates[] = {0.0, 0.01, 0.1, 1.0};
    for (int r = 0; r < 5; r++) {
        ds_params q = p;
        const char *what = "modulation eps=0.3 omega=1";
        char label[64];
        if (r < 4) {
            q.switch_rate = rates[r];
            snprintf(label, sizeof label, "switching lambda=%g", rates[r]);
            what = label;
        } else {
            q.modulation_eps = 0.3;
            q.modulation_omega = 1.0;
        }
        double sync0, sync1;
        double base = time_steps(&p, 0.6, &sync0); /* the static run, just before */
        double tv = time_steps(&q, 0.6, &sync1);
        printf("%6zu  %-28s  %9.3f  %9.3f  %6.2fx  %8.2f\n", n, what, base, tv, tv / base, sync1);
        fflush(stdout);
    }
    /* The laws whose draw is not their exact quantile, switching at lambda = 1: the mixture by
     * composition, the gamma by its table (a redraw takes the static draws' mapping). */
    for (int law = 0; law < 2; law++) {
        ds_params q = p;
        q.delay = ds_delay_dist_default();
        if (law == 0) {
            q.delay.kind = DS_DELAY_MIXTURE;
            q.delay.w = 0.5;
            q.delay.mu1 = 1.5;
            q.delay.sigma1 = 0.2;
            q.delay.mu2 = 2.5;
            q.delay.sigma2 = 0.2;
        } else {
            q.delay.kind = DS_DELAY_GAMMA;
        }
        ds_params st = q;
        q.switch_rate = 1.0;
        double sync0, sync1;
        double base = time_steps(&st, 0.6, &sync0);
        double tv = time_steps(&q, 0.6, &sync1);
        printf("%6zu  %-28s  %9.3f  %9.3f  %6.2fx  %8.2f\n", n,
               law ? "gamma 4 x 0.5, lambda=1" : "mixture 1.5/2.5, lambda=1", base, tv, tv / base,
               sync1);
        fflush(stdout);
    }
}

int main(int argc, char **argv) {
    printf("# kernel path: %s, 1 thread; ns/ps = ns per pair-step of full Heun steps (thread CPU "
           "time)\n",
           ds__cpu_isa_name(ds__cpu_isa()));
    printf("#     N  run                            static ns  tv ns/ps   ratio   sync ms\n");
    if (argc > 1)
        for (int q = 1; q < argc; q++)
            bench((size_t)strtoul(argv[q], NULL, 10));
    else {
        bench(150);
        bench(1000);
    }
    return 0;
}
