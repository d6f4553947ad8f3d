/*
 * bench_wave.c - the rotating wave of one realisation (src/analysis/wave*.c): per N, the seconds
 * of the wave from the collapsed start (Newton, exact Jacobian, dense LU) at sigma = 0.2, and of
 * the continuation in sigma over [0, 0.5] with 100 points (the paper's a = 2, mu = 2, delay seed
 * 1), without the spectrum (ds_wave_cont_options.stability NULL; the spectrum's own cost is
 * h-spec's bench). Wall and CPU seconds of the calling thread, best of 3. A benchmark, not a test:
 * it asserts nothing. Usage: bench_wave [N ...] (default 50 150).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "delayswarm_analysis.h"

#include <math.h>
#include <stdio.h>

static double wave_once(size_t n, double *cpu) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.2;
    const double w0 = bench_wall_now(), c0 = bench_cpu_now();
    ds_wave_system sys;
    ds_wave w;
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, NULL, 0);
    *cpu = bench_cpu_now() - c0;
    const double wall = bench_wall_now() - w0;
    if (st != DS_OK)
        fprintf(stderr, "bench_wave: no wave at N = %zu (status %d)\n", n, st);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
    return wall;
}

static double cont_once(size_t n, double *cpu, size_t *points, double *reached) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0;
    const double w0 = bench_wall_now(), c0 = bench_cpu_now();
    ds_wave_system sys;
    ds_wave w;
    ds_wave_cont_result r = {0};
    ds_wave_cont_options o = ds_wave_cont_options_default();
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_continue(&p, &w, &o, &r, NULL, 0);
    *cpu = bench_cpu_now() - c0;
    const double wall = bench_wall_now() - w0;
    *points = st == DS_OK ? r.npoints : 0;
    *reached = st == DS_OK && r.npoints ? r.points[r.npoints - 1].param : NAN;
    ds_wave_cont_result_release(&r);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
    return wall;
}

int main(int argc, char **argv) {
    size_t def[] = {50, 150};
    const int nn = argc > 1 ? argc - 1 : 2;
    printf("%6s %12s %12s %14s %14s %8s %8s\n", "N", "wave_wall_s", "wave_cpu_s", "cont_wall_s",
           "cont_cpu_s", "points", "sigma");
    for (int k = 0; k < nn; k++) {
        const size_t n = argc > 1 ? (size_t)strtoul(argv[k + 1], NULL, 10) : def[k];
        double bw = INFINITY, bc = INFINITY, cw = INFINITY, cc = INFINITY, cpu, reached = NAN;
        size_t pts = 0;
        for (int rep = 0; rep < 3; rep++) {
            bw = fmin(bw, wave_once(n, &cpu));
            bc = fmin(bc, cpu);
            cw = fmin(cw, cont_once(n, &cpu, &pts, &reached));
            cc = fmin(cc, cpu);
        }
        printf("%6zu %12.4f %12.4f %14.3f %14.3f %8zu %8.4f\n", n, bw, bc, cw, cc, pts, reached);
    }
    return 0;
}
