/*
 * bench_graph.c - prints ns per present pair-step of the link kernel (src/model/links.c) on
 * Erdos-Renyi graphs of several densities beside the all-to-all kernel (pairs.c) in the same
 * run, full Heun steps through the public API, the link structure's bytes per present pair, and
 * peak memory. A benchmark, not a test: it asserts nothing.
 *
 * A present pair-step is one unordered pair {i, j} with a link in one evaluation of the delayed
 * sum (serving both directions), timed as a run uses the kernel: one block per 16 steps plus the
 * short links at every step. Usage: bench_graph [N ...] (default 150 1000); delays 2 +- 0.5,
 * dt = 0.01, p = 0.05 0.2 0.5 1, graph seed 1, 1 thread, the automatically chosen path.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "graph.h"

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
    return ds_delay_dist_sample_pair(ctx, 1, i, j);
}

/* ns per pair-step over `pairs` pairs: blocks of the given kernel for about 0.3 s. */
static double time_kernel(ds__pairs *pp, ds__links *lk, const double *hist, double pairs) {
    size_t reps = (size_t)(2e8 / pairs / DS__BLOCK) + 2;
    double *out = malloc(2 * pp->n * sizeof *out), sink = 0.0, t0 = now();
    for (size_t r = 0; r < reps; r++) {
        if (lk)
            ds__links_long(pp, lk, hist, (DS__BLOCK * r) % pp->L, 1);
        else
            ds__pairs_long(pp, hist, (DS__BLOCK * r) % pp->L, 1);
        for (size_t t = 0; t < DS__BLOCK; t++)
            ds__pairs_short(pp, hist, (DS__BLOCK * r + t) % pp->L, out, 1);
        sink += pp->block[r % (2 * pp->n)];
    }
    double ns = (now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9;
    if (sink == 12345.678)
        printf("#\n");
    free(out);
    return ns;
}

/* Full Heun steps through the public API, ns per present pair-step. */
static double time_steps(size_t n, ds_graph_kind kind, double prob, double pairs) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.graph = kind;
    p.graph_p = prob;
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return NAN;
    size_t steps = ((size_t)(3e8 / pairs) / DS__BLOCK + 2) * DS__BLOCK;
    double t0 = now();
    for (size_t q = 0; q < steps; q++)
        ds_swarm_step(s);
    double ns = (now() - t0) / (double)steps / pairs * 1e9;
    ds_swarm_free(s);
    return ns;
}

static void bench(size_t n) {
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.5;
    ds__pairs all;
    ds__pairs_init(&all, n, 0.01, 1, tau_fn, &d, NULL);
    const size_t L = all.L;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist);
    for (size_t q = 0; q < n * 4 * L; q++)
        hist[q] = sin((double)q);
    double npairs = (double)n * (double)(n - 1) / 2.0;
    double ref = time_kernel(&all, NULL, hist, npairs);
    double ref_step = time_steps(n, DS_GRAPH_ALL, 1.0, npairs);
    printf("%6zu  %5s  %9.0f  %10.3f  %10.3f  %8s  %10.3f  %10s\n", n, "all", npairs, ref, ref,
           "1.00x", ref_step, "8 (s)");
    const double ps[] = {0.05, 0.2, 0.5, 1.0};
    for (int q = 0; q < 4; q++) {
        ds_params p = ds_params_default();
        p.n = n;
        p.graph = DS_GRAPH_ER;
        p.graph_p = ps[q];
        ds__graph g;
        ds__pairs pp;
        ds__links lk;
        double mean;
        if (ds__graph_build(&p, &g, NULL, 0) != DS_OK ||
            ds__links_init(&pp, &lk, &g, 0.01, 1, tau_fn, &d, &mean) != DS_OK ||
            pp.L > L) /* the same ring serves: its delays are a subset */
            continue;
        double present = (double)pp.npairs;
        /* The kernel reads the ring with the run's L; this graph's L may be smaller. */
        double *h2 = calloc(n * 4 * pp.L + 8, sizeof *h2);
        for (size_t i = 0; i < n; i++)
            memcpy(h2 + i * 4 * pp.L, hist + i * 4 * L, 4 * pp.L * sizeof *h2);
        double ns = time_kernel(&pp, &lk, h2, present);
        double step = time_steps(n, DS_GRAPH_ER, ps[q], present);
        double bytes = (double)lk.nent * (sizeof *lk.recv + sizeof *lk.o2 + 3 * sizeof *lk.w) +
                       (double)(n + 1) * sizeof *lk.row_start + (double)n * sizeof *lk.cursor;
        char ratio[32];
        snprintf(ratio, sizeof ratio, "%.2fx", ns / ref);
        printf("%6zu  %5.2f  %9.0f  %10.3f  %10.3f  %8s  %10.3f  %10.1f\n", n, ps[q], present, ns,
               ns * present / npairs, ratio, step, bytes / present);
        free(h2);
        ds__links_release(&lk);
        ds__pairs_release(&pp);
        ds__graph_release(&g);
    }
    ds__pairs_release(&all);
    free(hist);
}

int main(int argc, char **argv) {
    printf("# kernel path: %s, 1 thread; ns/ps = ns per present pair-step; per all-pair = the "
           "same time spread over all n(n-1)/2 pairs; bytes/pair: the link lists per present "
           "pair (the all-to-all kernel: 8, its stencil)\n",
           ds__cpu_isa_name(ds__cpu_isa()));
    printf("#     N      p    present  link ns/ps  per all-pair  vs all  step ns/ps  bytes/pair\n");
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
