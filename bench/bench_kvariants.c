/*
 * bench_kvariants.c - the AVX-512F long-pair kernel's variants (bench/kvariants/kvariants.h)
 * against the production kernel ds__rows_avx512, in the same run: first their bits (every
 * variant's, and the AVX2 kernels', block sums must equal the production kernel's, memcmp, at 5
 * ring positions), then their speed. A benchmark, not a test: it asserts nothing, but prints "BITS
 * DIFFER" for a variant whose sums differ.
 *
 * Timing: 9 rounds; in each round every kernel computes the same blocks (about 0.05 s each, one
 * thread's CPU time, CLOCK_THREAD_CPUTIME_ID), in an order rotated from round to round. Per
 * kernel: the fastest round's ns per pair-step (one unordered pair in one step: a block of
 * DS__BLOCK steps counts DS__BLOCK pair-steps) and the median over rounds of its time / the
 * production kernel's in the same round (robust while other processes load the machine).
 * Usage: bench_kvariants [N ...]   (default 50 150 1000); delays 2 +- 0.5, dt = 0.01.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "kvariants/kvariants.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { ROUNDS = 9, BW = 2 * DS__BLOCK };

#define DS__KVAR_ROW(id, nodes, row2, w512)                                                        \
    {kvar_rows_##id, (w512) ? "nodes " #nodes ", row2 " #row2 : "AVX2, row2 " #row2},
static const struct {
    ds__rows_fn *fn;
    const char *name;
} kernels[] = {{ds__rows_avx512, "production"},
               {ds__rows_avx2, "AVX2 production"},
               DS__KVAR_LIST(DS__KVAR_ROW)};
enum { NK = sizeof kernels / sizeof kernels[0] };

static void bench(size_t n) {
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = 0.5;
    ds__pairs pp;
    if (ds__pairs_init(&pp, n, 0.01, 1, bench_tau_pair, &d, NULL) != DS_OK) {
        printf("# N = %zu: set-up failed\n", n);
        return;
    }
    const size_t L = pp.L, na = pp.npad * BW;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist);
    double *ref = malloc(na * sizeof *ref), *acc = malloc(na * sizeof *acc);
    for (size_t q = 0; q < n * 4 * L; q++)
        hist[q] = sin((double)q);
    int same[NK];
    for (int k = 0; k < NK; k++) {
        same[k] = 1;
        for (size_t e = 0; e < 5; e++) {
            const size_t head0 = (e * 977) % L;
            kernels[0].fn(&pp, hist, head0, 0, n, ref);
            kernels[k].fn(&pp, hist, head0, 0, n, acc);
            same[k] &= !memcmp(ref, acc, na * sizeof *acc);
        }
    }
    const double pairs = (double)n * (double)(n - 1) / 2.0;
    const size_t reps = (size_t)(5e7 / pairs / DS__BLOCK / 0.5) + 1;
    double t[NK][ROUNDS], ratio[NK][ROUNDS], sink = 0.0;
    for (int r = 0; r < ROUNDS; r++) {
        for (int q = 0; q < NK; q++) {
            const int k = (q + r) % NK;
            const double t0 = bench_cpu_now();
            for (size_t e = 0; e < reps; e++) {
                kernels[k].fn(&pp, hist, (DS__BLOCK * e) % L, 0, n, acc);
                sink += acc[e % na];
            }
            t[k][r] = (bench_cpu_now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9;
        }
        for (int k = 0; k < NK; k++)
            ratio[k][r] = t[k][r] / t[0][r];
    }
    for (int k = 0; k < NK; k++) {
        qsort(t[k], ROUNDS, sizeof t[k][0], bench_cmp_double);
        qsort(ratio[k], ROUNDS, sizeof ratio[k][0], bench_cmp_double);
        printf("%6zu  %-18s  %8.3f  %8.3f  %6.3f  %s\n", n, kernels[k].name, t[k][0],
               t[k][ROUNDS / 2], ratio[k][ROUNDS / 2], same[k] ? "same bits" : "BITS DIFFER");
    }
    if (sink == 12345.678)
        printf("#\n");
    ds__pairs_release(&pp);
    free(hist);
    free(ref);
    free(acc);
}

int main(int argc, char **argv) {
    if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("fma")) {
        printf("# this CPU has no AVX-512F: nothing to compare\n");
        return 0;
    }
    printf("# N  kernel  min ns/ps  median ns/ps  median ratio to production  bits\n");
    static const size_t defaults[] = {50, 150, 1000};
    bench_each_n(argc, argv, bench, defaults, sizeof defaults / sizeof defaults[0]);
    return 0;
}
