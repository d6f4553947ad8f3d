/*
 * bench_wave.c - the rotating wave of one realisation (src/analysis/wave*.c): per N, the seconds
 * of the wave from the collapsed start (Newton, exact Jacobian, dense LU) at sigma = 0.2, and of
 * the continuation in sigma over [0, 0.5] with 100 points (the paper's a = 2, mu = 2, delay seed
 * 1), without the spectrum (ds_wave_cont_options.stability NULL; the spectrum's own cost is
 * h-spec's bench). Wall and CPU seconds of the calling thread, best of 3. With --spectrum first:
 * instead, the same continuation with ds_wave_spectrum (20 roots, certified) at every point (the
 * CLI's `wave --continue sigma --roots 20`), run once: CPU and wall seconds, points, spectra, the
 * contour's evaluations and the expansion points over all spectra. A benchmark, not a test: it
 * asserts nothing. Usage: bench_wave [--spectrum] [N ...] (default 50 150; --spectrum: 50).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "delayswarm_analysis.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

typedef struct {
    ds_wave_spectrum_result *res;
    long spectra, evaluations, expansions;
} spec_ctx;

static ds_status spec_cb(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                         ds_wave_stability *out) {
    spec_ctx *c = ctx;
    ds_status st =
        ds_wave_spectrum(sys, w->rho, w->omega, NULL, c->res, NULL, NULL, NULL, NULL, NULL, 0);
    c->spectra++;
    c->evaluations += c->res->evaluations;
    c->expansions += c->res->expansions;
    if (st != DS_OK)
        return st;
    out->unstable = c->res->unstable;
    out->re = out->im = NAN;
    for (size_t k = 0; k < c->res->count; k++)
        if (c->res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL) {
            out->re = creal(c->res->root[k].lambda);
            out->im = fabs(cimag(c->res->root[k].lambda));
            break;
        }
    return DS_OK;
}

static void cont_spectrum(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0;
    spec_ctx sc = {malloc(sizeof *sc.res), 0, 0, 0};
    const double w0 = bench_wall_now(), c0 = bench_cpu_now();
    ds_wave_system sys;
    ds_wave w;
    ds_wave_cont_result r = {0};
    ds_wave_cont_options o = ds_wave_cont_options_default();
    o.stability = spec_cb;
    o.stability_ctx = &sc;
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_continue(&p, &w, &o, &r, NULL, 0);
    const double cpu = bench_cpu_now() - c0, wall = bench_wall_now() - w0;
    printf("%6zu %10.2f %10.2f %8zu %8ld %12ld %11ld %s\n", n, cpu, wall,
           st == DS_OK ? r.npoints : 0, sc.spectra, sc.evaluations, sc.expansions,
           st == DS_OK ? ds_wave_loss_name(r.loss) : "failed");
    ds_wave_cont_result_release(&r);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
    free(sc.res);
}

int main(int argc, char **argv) {
    if (argc > 1 && strcmp(argv[1], "--spectrum") == 0) {
        printf("%6s %10s %10s %8s %8s %12s %11s %s\n", "N", "cpu_s", "wall_s", "points", "spectra",
               "evaluations", "expansions", "loss");
        if (argc == 2)
            cont_spectrum(50);
        for (int k = 2; k < argc; k++)
            cont_spectrum((size_t)strtoul(argv[k], NULL, 10));
        return 0;
    }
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
