/*
 * bench_corners.c - the pair sum's former slow corners against its main path, in the same run:
 *   asym:  ns per pair-step of the long-pair kernel with asymmetric delays (two stencils per
 *          pair) on every instruction-set path, against symmetric delays; the portable path is
 *          what asymmetric delays ran on before;
 *   short: ns per pair-step of the short pairs' per-step sum (tiles on each path: pairs.c's, or
 *          the window tiles of short_tiles.c where delay steps differ within a block of receivers;
 *          and the list they replaced) for delays of 5 steps, 4 to 7 steps and below one step,
 *          against the long kernel (delays 2 +- 0.5); a path without window tiles (the portable
 *          one) runs the list;
 *   fixed: ns per step of the fixed-delay O(N) sum against the pair sum of the same delays;
 *   and the bytes of the stencils, the short list and the tiles.
 * A pair-step is one unordered pair in one evaluation of the delayed sum (both directions).
 * Each figure is the best of 3 timings (the kernels': of 24 or 96 shorter ones). A benchmark, not a
 * test: it asserts nothing. Usage: bench_corners [--short] [N ...] (default 50 150 1000; --short:
 * the short rows alone).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#define DT 0.01

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
    int kind; /* 0: 2 +- 0.5 (normal), 1: 5 steps, 2: 4 to 7 steps, 3: below one step, 4: fixed 2 */
    size_t n;
} law;

/* A pure function of the pair (counter hash), so both directions can differ. */
static double unif(size_t i, size_t j) {
    uint64_t x = (uint64_t)i * 0x9E3779B97F4A7C15u ^ ((uint64_t)j + 0x632BE59BD9B4E019u);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9u;
    x ^= x >> 29;
    return (double)(x >> 11) * 0x1p-53;
}

static double tau_fn(const void *ctx, size_t i, size_t j) {
    const law *l = ctx;
    double u = unif(i, j);
    switch (l->kind) {
    case 1:
        return DT * (5.0 + u);
    case 2:
        return DT * (4.0 + 3.0 * u);
    case 3:
        return DT * u;
    case 4:
        return 2.0;
    default:
        return 1.5 + u; /* 2 +- 0.5 */
    }
}

static double *make_hist(const ds__pairs *pp) {
    size_t len = pp->n * 4 * pp->L + 8;
    double *h = malloc(len * sizeof *h);
    for (size_t q = 0; q < len; q++)
        h[q] = sin((double)q);
    return h;
}

static double sink;

/* Each figure is the best of this many timings: the shared machine's other load only slows.
 * The short kernel's are the best of TRIES * SLICES timings of 1 / SLICES the work each, the long
 * kernel's of 4 TRIES SLICES timings of a quarter of that (each about 2 ms at N = 50: more of them
 * run between two preemptions on a loaded machine, and both kernels' slices last about as long). */
enum { TRIES = 3, SLICES = 8 };

/* ns per pair-step of the long kernel (one block per B steps) on path isa. */
static double time_long(ds__pairs *pp, const double *hist, int isa) {
    if (!ds__cpu_force_isa(isa))
        return 0.0;
    double pairs = (double)pp->npairs, best = INFINITY;
    size_t reps =
        (size_t)(1e8 / (4 * SLICES) / pairs / DS__BLOCK) + 1; /* as short as the short's */
    for (int k = 0; k < 4 * TRIES * SLICES; k++) {
        double t0 = now();
        for (size_t r = 0; r < reps; r++) {
            ds__pairs_long(pp, hist, (DS__BLOCK * r) % pp->L, 1);
            sink += pp->block[r % (2 * pp->n)];
        }
        best = fmin(best, (now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9);
    }
    ds__cpu_force_isa(-1);
    return best;
}

/* ns per pair-step of the short sum: path isa, or the list (isa < 0). */
static double time_short(ds__pairs *pp, const double *hist, int isa, double *out) {
    if (isa >= 0 && !ds__cpu_force_isa(isa))
        return 0.0;
    double pairs = (double)pp->npairs, best = INFINITY;
    size_t reps = (size_t)(2e7 / SLICES / pairs) + 1;
    memset(out, 0, 2 * pp->n * sizeof *out);
    for (int k = 0; k < TRIES * SLICES; k++) {
        double t0 = now();
        for (size_t r = 0; r < reps; r++) {
            if (isa < 0)
                ds__pairs_short_list(pp, hist, r % pp->L, out, 1);
            else
                ds__pairs_short(pp, hist, r % pp->L, out, 1);
        }
        best = fmin(best, (now() - t0) / (double)reps / pairs * 1e9);
    }
    sink += out[0];
    ds__cpu_force_isa(-1);
    return best;
}

static void asym_row(size_t n) {
    law ls = {0, n};
    ds__pairs sym, asym;
    ds__pairs_init(&sym, n, DT, 1, tau_fn, &ls, NULL);
    ds__pairs_init(&asym, n, DT, 0, tau_fn, &ls, NULL);
    double *h = make_hist(&asym); /* the asymmetric ring is at least as long */
    printf("asym  %6zu  %8.3f", n, time_long(&sym, h, ds__cpu_isa()));
    double best = time_long(&asym, h, ds__cpu_isa()), old = time_long(&asym, h, DS__ISA_SCALAR);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++)
        printf("  %8.3f", time_long(&asym, h, isa));
    printf("  %7.2fx\n", best > 0 ? old / best : 0.0);
    free(h);
    ds__pairs_release(&sym);
    ds__pairs_release(&asym);
}

static const char *kind_of(const ds__pairs *pp) {
    return pp->tile_start ? "tiles" : ds__wtiles_count(pp) ? "window" : "list";
}

/* The short sum on every path (tiles, window tiles where the delay steps differ within blocks,
 * or the list: as built for the dispatched path) against the list and the long kernel. */
static void short_row(size_t n, int kind) {
    static const char *names[] = {"", "5 steps", "4-7 steps", "< 1 step"};
    law ll = {0, n}, lsh = {kind, n};
    ds__pairs lp, sp;
    ds__pairs_init(&lp, n, DT, 1, tau_fn, &ll, NULL);
    ds__pairs_init(&sp, n, DT, 1, tau_fn, &lsh, NULL);
    double *hl = make_hist(&lp), *hs = make_hist(&sp), *out = malloc(2 * n * sizeof *out);
    double lng = time_long(&lp, hl, ds__cpu_isa());
    double list = time_short(&sp, hs, -1, out), best = time_short(&sp, hs, ds__cpu_isa(), out);
    printf("short %6zu  %-9s  %8.3f  %8.3f", n, names[kind], lng, list);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++)
        printf("  %8.3f", time_short(&sp, hs, isa, out));
    const size_t nt = sp.ntiles ? sp.ntiles : ds__wtiles_count(&sp);
    printf("  %7.2fx  %6.2fx  %5.2f  %s\n", best > 0 ? list / best : 0.0,
           lng > 0 ? best / lng : 0.0, nt ? (double)sp.nshort / (double)nt : 0.0, kind_of(&sp));
    free(hl);
    free(hs);
    free(out);
    ds__pairs_release(&lp);
    ds__pairs_release(&sp);
}

/* One delay of 2 for every pair: the O(N) path against the same stencils through the pair sum
 * (the flag cleared), ns per step (long block / B + nothing short). */
static void fixed_row(size_t n) {
    law lf = {4, n};
    ds__pairs pp;
    ds__pairs_init(&pp, n, DT, 1, tau_fn, &lf, NULL);
    double *h = make_hist(&pp);
    double pairs = (double)pp.npairs, t[2];
    for (int path = 0; path < 2; path++) {
        pp.fixed = path == 0;
        size_t reps = path == 0 ? (size_t)(1e7 / (double)n) + 1 : (size_t)(5e7 / pairs) + 1;
        t[path] = INFINITY;
        for (int k = 0; k < TRIES; k++) {
            double t0 = now();
            for (size_t r = 0; r < reps; r++) {
                ds__pairs_long(&pp, h, (DS__BLOCK * r) % pp.L, 1);
                sink += pp.block[r % (2 * n)];
            }
            t[path] = fmin(t[path], (now() - t0) / (double)(reps * DS__BLOCK) * 1e9);
        }
    }
    printf("fixed %6zu  %10.1f  %10.1f  %8.4f  %8.3f  %8.0fx\n", n, t[0], t[1], t[0] / pairs,
           t[1] / pairs, t[1] / t[0]);
    pp.fixed = 1;
    free(h);
    ds__pairs_release(&pp);
}

/* The tiles' bytes: 205 per tile of pairs.c, 85 per window tile (short_tiles.c). */
static double tile_bytes(const ds__pairs *pp) {
    return (double)pp->ntiles * 205.0 + (double)ds__wtiles_count(pp) * 85.0;
}

static void memory_row(size_t n) {
    law ll = {0, n}, ls = {1, n}, lz = {3, n};
    ds__pairs a, b, c;
    ds__pairs_init(&a, n, DT, 0, tau_fn, &ll, NULL);
    ds__pairs_init(&b, n, DT, 1, tau_fn, &ls, NULL);
    ds__pairs_init(&c, n, DT, 1, tau_fn, &lz, NULL);
    double mb = 1.0 / (1024.0 * 1024.0);
    printf("mem   %6zu  %10.2f  %10.2f  %10.2f  %10.2f  %10.2f\n", n, (double)a.npairs * 16.0 * mb,
           (double)b.nshort * 36.0 * mb, tile_bytes(&b) * mb, (double)c.nshort * 36.0 * mb,
           tile_bytes(&c) * mb);
    ds__pairs_release(&a);
    ds__pairs_release(&b);
    ds__pairs_release(&c);
}

int main(int argc, char **argv) {
    size_t ns[16] = {50, 150, 1000}, nn = 3;
    const int only_short = argc > 1 && strcmp(argv[1], "--short") == 0, a0 = 1 + only_short;
    if (argc > a0)
        for (nn = 0; nn < 16 && (int)nn + a0 < argc; nn++)
            ns[nn] = (size_t)strtoul(argv[nn + a0], NULL, 10);
    printf("# dispatched path: %s, 1 thread, dt = %g; ns/ps = ns per pair-step\n",
           ds__cpu_isa_name(ds__cpu_isa()), DT);
    printf("#     N  sym ns/ps  asym: portable      AVX2   AVX-512  portable/best\n");
    for (size_t q = 0; q < nn && !only_short; q++)
        asym_row(ns[q]);
    printf("#     N  delays     long ns/ps  list ns/ps  tiles: portable      AVX2   AVX-512"
           "  list/best  best/long  entries/tile  kind\n");
    for (size_t q = 0; q < nn; q++)
        for (int kind = 1; kind <= 3; kind++)
            short_row(ns[q], kind);
    if (only_short)
        return 0;
    printf("#     N  fixed ns/step  pairsum ns/step  fixed ns/ps  pairsum ns/ps  pairsum/fixed\n");
    for (size_t q = 0; q < nn; q++)
        fixed_row(ns[q]);
    fixed_row(10000);
    printf("#     N  stencils asym MB  5-step: list MB  tiles MB  < 1 step: list MB  tiles MB\n");
    for (size_t q = 0; q < nn; q++)
        memory_row(ns[q]);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("# peak memory (max RSS): %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
    if (sink == 12345.678)
        printf("#\n");
    return 0;
}
