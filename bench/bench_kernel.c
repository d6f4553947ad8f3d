/*
 * bench_kernel.c - prints ns per pair-step of the production pair sum and the plain reference
 * kernel in the same run, full Heun steps, simulations per second for the paper's N = 50 case,
 * and peak memory. A benchmark, not a test: it asserts nothing.
 *
 * A pair-step is one unordered pair {i, j} (one delay tau_ij) in one evaluation of the delayed
 * sum; each pair-step serves both directions i <- j and j <- i.
 * Usage: bench_kernel [N ...]   (default 50 150 1000); delays 2 +- 0.5, dt = 0.01. The last
 * columns time every instruction-set path this CPU supports (0: not supported).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

static double tau_fn(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

static void cpu_model(char *buf, size_t len) {
    FILE *f = fopen("/proc/cpuinfo", "r");
    snprintf(buf, len, "unknown");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "model name", 10)) {
            char *c = strchr(line, ':');
            if (c) {
                snprintf(buf, len, "%s", c + 2);
                buf[strcspn(buf, "\n")] = '\0';
            }
            break;
        }
    fclose(f);
}

static void bench(size_t n) {
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.5;
    double *tau = malloc(n * n * sizeof *tau);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            tau[i * n + j] = ds_delay_dist_sample_pair(&d, 1, i, j);
    double nd = (double)n;
    const double *ctx[2] = {tau, &nd};
    ds__pairs pp;
    ds__pairs_init(&pp, n, 0.01, 1, tau_fn, ctx, NULL);
    size_t L = pp.L;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist), *out = malloc(2 * n * sizeof *out);
    for (size_t q = 0; q < n * 4 * L; q++)
        hist[q] = sin((double)q);
    double pairs = (double)n * (double)(n - 1) / 2.0;
    /* Enough blocks for ~0.3 s per kernel. As in a run: one long-pair block per DS__BLOCK steps
     * plus the short pairs at every step. */
    size_t reps = (size_t)(3e8 / pairs / DS__BLOCK / 2.0) + 1;
    double t0, sink = 0.0, fast = 0.0, path_ns[DS__ISA_COUNT] = {0};
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        t0 = bench_wall_now();
        for (size_t r = 0; r < reps; r++) {
            bench_pairs_block(&pp, hist, DS__BLOCK * r, out);
            sink += pp.block[r % (2 * n)];
        }
        path_ns[isa] = (bench_wall_now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9;
    }
    ds__cpu_force_isa(-1);
    fast = path_ns[ds__cpu_isa()];
    size_t rreps = reps + 1;
    t0 = bench_wall_now();
    for (size_t r = 0; r < rreps; r++) {
        ds__pairsum_ref(n, tau, 0.01, hist, L, 1000 + r, out);
        sink += out[r % (2 * n)];
    }
    double ref = (bench_wall_now() - t0) / (double)rreps / pairs * 1e9;
    /* Full Heun steps through the public API, 1 thread and 2 threads. */
    double step_ns[2];
    for (int th = 1; th <= 2; th++) {
        ds_params p = ds_params_default();
        p.n = n;
        p.delay.sigma = 0.5;
        p.threads = th;
        ds_swarm *s = NULL;
        ds_swarm_create(&p, &s);
        /* About a second per thread count, whole time blocks: short runs are too noisy here. */
        size_t steps = ((size_t)(1e9 / pairs) / DS__BLOCK + 2) * DS__BLOCK;
        step_ns[th - 1] = bench_time_steps(s, steps, bench_wall_now) / pairs * 1e9;
        ds_swarm_free(s);
    }
    printf("%6zu  %10.3f  %10.3f  %7.1fx  %10.3f  %10.3f  %6.2fx", n, fast, ref, ref / fast,
           step_ns[0], step_ns[1], step_ns[0] / step_ns[1]);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++)
        printf("  %8.3f", path_ns[isa]);
    printf("\n");
    if (sink == 12345.678)
        printf("#\n");
    ds__pairs_release(&pp);
    free(hist);
    free(out);
    free(tau);
}

int main(int argc, char **argv) {
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    printf("# cpu: %s\n# kernel path: %s (CMake Release -O3, -ffp-contract=off), 1 thread unless "
           "stated; ns/ps = ns per pair-step\n",
           cpu, ds__cpu_isa_name(ds__cpu_isa()));
    printf("#     N  fast ns/ps   ref ns/ps    ratio  step 1T ns  step 2T ns  2T/1T  portable"
           "      AVX2   AVX-512\n");
    static const size_t defaults[] = {50, 150, 1000};
    bench_each_n(argc, argv, bench, defaults, sizeof defaults / sizeof defaults[0]);
    /* The paper's Monte Carlo case: N = 50, T = 300, dt = 0.01. */
    ds_params p = ds_params_default();
    p.delay.sigma = 0.3;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    double t0 = bench_wall_now();
    ds_swarm_integrate(s, 300.0, NULL, NULL, NULL);
    double wall = bench_wall_now() - t0;
    ds_swarm_free(s);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("# paper case N=50 T=300 dt=0.01: %.3f s per simulation, %.2f simulations/s per core\n",
           wall, 1.0 / wall);
    printf("# peak memory (max RSS): %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
    return 0;
}
