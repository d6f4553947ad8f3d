/*
 * bench_wave_spectrum.c - ds_wave_spectrum on a rotating wave with distinct delays: the collapsed
 * state of a circulant delay matrix tau_ij = t_{(j - i) mod N}, t_k = 2 (1 + 0.2 u_k), u_k
 * uniform in [-1, 1] from a fixed hash (a = 2, alpha = beta = 1, W = a/N), 20 roots, certified.
 * Per N: the calling thread's CPU seconds and the wall seconds of the whole call, the seconds of
 * one LU factorisation of Delta (the unit of work: the count's evaluations, the refinements'
 * iterations and the expansions' factorisations are LUs), the expansions, the contour's
 * evaluations, the unstable count, and the peak resident memory of the process. A benchmark, not
 * a test: it asserts nothing. Usage: bench_wave_spectrum [N ...] (default 50 100 150).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "delayswarm.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>

static double unit(size_t k) {
    uint64_t x = (uint64_t)k * 0x9E3779B97F4A7C15u + 0x632BE59BD9B4E019u;
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9u;
    x ^= x >> 29;
    return 2.0 * ((double)(x >> 11) * 0x1p-53) - 1.0;
}

static double omega_eq(const double *t, size_t n, double a, double w) {
    double f = w * w;
    for (size_t k = 1; k < n; k++)
        f -= a / (double)n * (1.0 - cos(w * t[k]));
    return f;
}

static void one(size_t n) {
    const double a = 2.0;
    double *t = malloc(n * sizeof *t), *W = calloc(n * n, sizeof *W), *T = calloc(n * n, sizeof *T),
           *rho = calloc(2 * n, sizeof *rho);
    for (size_t k = 1; k < n; k++)
        t[k] = 2.0 * (1.0 + 0.2 * unit(k));
    double lo = 0.2, hi = 0.0;
    for (double x = 0.2; x < 5.0 && hi == 0.0; x += 1e-3)
        if (omega_eq(t, n, a, x) <= 0.0 && omega_eq(t, n, a, x + 1e-3) > 0.0) {
            lo = x;
            hi = x + 1e-3;
        }
    for (int it = 0; it < 200; it++) {
        double m = 0.5 * (lo + hi);
        *(omega_eq(t, n, a, m) > 0.0 ? &hi : &lo) = m;
    }
    double om = 0.5 * (lo + hi), s = 0.0;
    for (size_t k = 1; k < n; k++)
        s += a / (double)n * sin(om * t[k]);
    double r = sqrt((1.0 - s / om) / (om * om));
    for (size_t i = 0; i < n; i++) {
        rho[2 * i] = r;
        for (size_t j = 0; j < n; j++)
            if (j != i) {
                W[i * n + j] = a / (double)n;
                T[i * n + j] = t[(j + n - i) % n];
            }
    }
    ds_wave_system sys = {.n = n, .alpha = 1.0, .beta = 1.0, .weight = W, .tau = T};
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    char msg[256];
    double c0 = bench_cpu_now(), w0 = bench_wall_now();
    ds_status st =
        ds_wave_spectrum(&sys, rho, om, NULL, res, NULL, NULL, NULL, NULL, msg, sizeof msg);
    double cpu = bench_cpu_now() - c0, wall = bench_wall_now() - w0;
    /* one LU of Delta at a typical point */
    size_t m = 2 * n;
    double _Complex *D = malloc(m * m * sizeof *D);
    lapack_int *piv = malloc(m * sizeof *piv);
    double l0 = bench_cpu_now();
    int reps = 0;
    do {
        ds_wave_char_matrix(&sys, rho, om, -0.3 + 1.7 * I, D, NULL);
        LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, (lapack_int)m, (lapack_int)m, D, (lapack_int)m, piv);
        reps++;
    } while (bench_cpu_now() - l0 < 0.2);
    double lu = (bench_cpu_now() - l0) / reps;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("| %5zu | %8.3f | %8.3f | %9.5f | %10d | %11ld | %8d | %11.1f | %s\n", n, cpu, wall, lu,
           res->expansions, res->evaluations, res->unstable, (double)ru.ru_maxrss / 1024.0,
           st == DS_OK ? "ok" : msg);
    free(D);
    free(piv);
    free(res);
    free(t);
    free(W);
    free(T);
    free(rho);
}

int main(int argc, char **argv) {
    printf("|     N |  CPU s   |  wall s  |  s per LU | expansions | evaluations | unstable | peak "
           "RSS MB |\n");
    if (argc > 1)
        for (int k = 1; k < argc; k++)
            one((size_t)strtoul(argv[k], NULL, 10));
    else {
        const size_t ns[3] = {50, 100, 150};
        for (int k = 0; k < 3; k++)
            one(ns[k]);
    }
    return 0;
}
