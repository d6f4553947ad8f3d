/*
 * bench_repulsion.c - ns per pair-step of the Morse repulsion kernel (src/model/repulsion.c),
 * current and delayed forms, on every instruction-set path this CPU supports, beside the
 * attraction's pair sum timed in the same run as a run uses it (bench_kernel.c); then full Heun
 * steps through the public API with and without repulsion, and the memory. A benchmark, not a
 * test: it asserts nothing.
 *
 * A pair-step is one unordered pair {i, j} in one evaluation; the current form computes one
 * term per pair (F_ji = -F_ij), the delayed form two (one per direction). A Heun step with
 * repulsion evaluates it twice (at t_n and at the predicted positions), the attraction once.
 * Usage: bench_repulsion [N ...]   (default 150 1000); delays 2 +- 0.5, dt = 0.01, C_r = 0.5,
 * l_r = 0.5, positions spread over a box of side 3.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "repulsion.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double tau_fn(const void *ctx, size_t i, size_t j) {
    (void)ctx;
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.5;
    return ds_delay_dist_sample_pair(&d, 1, i, j);
}

/* ns per pair-step of the attraction (one long block per 16 steps plus the short pairs). */
static double attraction_ns(ds__pairs *pp, const double *hist, double *out, double pairs) {
    size_t reps = (size_t)(2e8 / pairs / DS__BLOCK) + 1;
    double t0 = now();
    for (size_t r = 0; r < reps; r++) {
        ds__pairs_long(pp, hist, (DS__BLOCK * r) % pp->L, 1);
        for (size_t t = 0; t < DS__BLOCK; t++)
            ds__pairs_short(pp, hist, (DS__BLOCK * r + t) % pp->L, out, 1);
    }
    return (now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9;
}

/* ns per pair-step of one repulsion form. */
static double repulsion_ns(ds__repulsion *rp, const ds__pairs *pp, const double *hist,
                           const double *r, double *out, double pairs, int delayed) {
    size_t reps = (size_t)(1e8 / pairs / (delayed ? 4.0 : 1.0)) + 1;
    double t0 = now();
    for (size_t q = 0; q < reps; q++) {
        if (delayed)
            ds__repulsion_delayed(rp, pp, hist, q % pp->L, r, out, 1);
        else
            ds__repulsion_current(rp, r, out, 1);
    }
    return (now() - t0) / (double)reps / pairs * 1e9;
}

/* ns per pair-step of full Heun steps through the public API, 1 thread. */
static double step_ns(size_t n, double cr, int delayed) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.box = 3.0;
    p.repulsion = cr;
    p.repulsion_delayed = delayed;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    double pairs = (double)n * (double)(n - 1) / 2.0;
    size_t steps = ((size_t)(3e8 / pairs / (cr > 0.0 ? 8.0 : 1.0)) / DS__BLOCK + 2) * DS__BLOCK;
    double t0 = now();
    for (size_t q = 0; q < steps; q++)
        ds_swarm_step(s);
    double ns = (now() - t0) / (double)steps / pairs * 1e9;
    ds_swarm_free(s);
    return ns;
}

static void bench(size_t n) {
    ds__pairs pp;
    ds__pairs_init(&pp, n, 0.01, 1, tau_fn, NULL, NULL);
    const size_t L = pp.L;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist), *out = malloc(2 * n * sizeof *out);
    double *r = malloc(2 * n * sizeof *r);
    for (size_t q = 0; q < n * 4 * L; q++)
        hist[q] = 1.5 + 1.5 * sin((double)q);
    for (size_t q = 0; q < 2 * n; q++)
        r[q] = 1.5 + 1.5 * sin(0.7 * (double)q + 0.3);
    ds__repulsion rp;
    ds__repulsion_init(&rp, n, 0.5, 0.5);
    const double pairs = (double)n * (double)(n - 1) / 2.0;
    const double att = attraction_ns(&pp, hist, out, pairs);
    double cur[DS__ISA_COUNT] = {0}, del[DS__ISA_COUNT] = {0};
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        cur[isa] = repulsion_ns(&rp, &pp, hist, r, out, pairs, 0);
        del[isa] = repulsion_ns(&rp, &pp, hist, r, out, pairs, 1);
    }
    ds__cpu_force_isa(-1);
    const int best = ds__cpu_isa();
    const double s0 = step_ns(n, 0.0, 0), s1 = step_ns(n, 0.5, 0), s2 = step_ns(n, 0.5, 1);
    printf("%6zu  %8.3f  %8.3f %6.1fx  %8.3f %6.1fx", n, att, cur[best], cur[best] / att, del[best],
           del[best] / att);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++)
        printf("  %6.3f/%6.3f", cur[isa], del[isa]);
    printf("  %8.3f  %8.3f  %8.3f  %8.1f\n", s0, s1, s2, ds__repulsion_bytes(n) / 1024.0);
    ds__repulsion_release(&rp);
    ds__pairs_release(&pp);
    free(hist), free(out), free(r);
}

int main(int argc, char **argv) {
    printf("# kernel path: %s (CMake Release, -ffp-contract=off), 1 thread; ns/ps = ns per "
           "pair-step\n# attraction: the pair sum as a run uses it; cur / del: repulsion current "
           "/ delayed form, ratio to the attraction; per path cur/del (0: not supported); Heun "
           "step ns per pair-step without repulsion, with current, with delayed; kernel buffers\n",
           ds__cpu_isa_name(ds__cpu_isa()));
    printf("#     N  attr ns   cur ns  ratio    del ns  ratio  portable C     AVX2+FMA"
           "       AVX-512F     step 0   step cur  step del  buf KiB\n");
    if (argc > 1)
        for (int q = 1; q < argc; q++)
            bench((size_t)strtoul(argv[q], NULL, 10));
    else {
        bench(150);
        bench(1000);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("# peak memory (max RSS): %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
    return 0;
}
