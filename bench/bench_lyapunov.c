/*
 * bench_lyapunov.c - the cost of K Lyapunov exponents (ds_swarm_lyapunov_start; docs/analysis.md,
 * "Lyapunov exponents") against the plain run: thread CPU seconds per Heun step (ds_swarm_step,
 * 1 thread) of the paper's model (a = 2, truncated Gaussian 2 +- 0.5, dt = 0.01) without and with
 * K = 1, 4, 8 tangent copies (QR every 1.0 time unit, its cost included), and the ratio against
 * the target K + 1 (the copies' long pairs in float where that kernel serves,
 * pairs_float.c: the default, with a copy's history only in float where no pair is short); the
 * same with the float kernel but each copy's double ring kept (ds__lyap_allow_float(2): the
 * previous design) and with every copy in double (ds__lyap_allow_float(0): the double kernels,
 * the four-copy one where it serves); then the ratio without any QR (the copies'
 * steps alone) and the floor 1 + K x (a copy's long-pair kernel alone per step / the plain
 * step); last, the long-pair kernel alone on the swarm's ring, on a copy's, and the float kernel
 * on the copy's float ring: us per block, ns per pair-step, the ratios, and a copy's memory; and
 * the copy's two kernels again with the AVX2 path forced (what a CPU without AVX-512F runs). The
 * runs are timed as paired bursts (ratios, below): every case's swarm alive at once, 64 steps of
 * warm-up, then 7 rounds in which each case takes a burst (a multiple of 400 steps, about 10 ms of
 * the plain run or more); a ratio is the median over the rounds of the case's burst against the
 * plain run's burst of the same round, so the machine's drift over seconds (5 - 10% on this VM)
 * cancels. A benchmark, not a test: it asserts nothing. Usage: bench_lyapunov [N ...]   (default 50
 * 150 1000).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "swarm_internal.h"
#include "lyapunov.h"
#include "pairs_float.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A swarm with k tangent copies (0: none), the float kernel where it serves (flt 1, the
 * default; 2: with the double rings kept) or every copy in double (0: ds__lyap_allow_float), after
 * 64 steps of warm-up; NULL if it cannot start. */
static ds_swarm *make_case(size_t n, size_t k, double interval, int flt) {
    ds__lyap_allow_float(flt);
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_swarm *s = NULL;
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    lp.k = k;
    lp.interval = interval;
    if (ds_swarm_create(&p, &s) != DS_OK ||
        (k && ds_swarm_lyapunov_start(s, &lp, NULL, NULL, 0) != DS_OK)) {
        ds_swarm_free(s);
        s = NULL;
    }
    ds__lyap_allow_float(1);
    if (s)
        bench_time_steps(s, 64, bench_cpu_now);
    return s;
}

/* The long-pair kernel alone (50 blocks, best of 5) after 320 steps with one copy: ds__pairs_long
 * on the swarm's ring and on the copy's (through the copies' view of the pairs), and
 * ds__pairs_long_float on the copy's float ring: seconds per block of each (INFINITY where the
 * float kernel does not serve); out[3]: the values of a ring (N 4 L); out[4], out[5]: the copy's
 * double and float kernels with the AVX2 path forced (INFINITY without AVX2). */
static void kernel_alone(size_t n, double out[6]) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_swarm *s = NULL;
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    out[0] = out[1] = out[2] = out[4] = out[5] = INFINITY;
    out[3] = NAN;
    ds__lyap_allow_float(2); /* both of the copy's rings, for both kernels */
    const int bad =
        ds_swarm_create(&p, &s) != DS_OK || ds_swarm_lyapunov_start(s, &lp, NULL, NULL, 0);
    ds__lyap_allow_float(1);
    if (bad) {
        ds_swarm_free(s);
        return;
    }
    out[3] = (double)(n * 4 * s->pairs.L); /* a ring's values */
    bench_time_steps(s, 320, bench_cpu_now);
    ds__lyap_sync(s);
    struct ds__lyap *ly = s->lyap;
    ds__pairs view = s->pairs;
    view.block = ly->block;
    for (int r = 0; r < 5; r++)
        for (int w = 0; w < 5; w++) {
            if ((w == 2 || w == 4) && !ly->fring)
                continue;
            /* w = 3, 4: the copy's double and float kernels on the AVX2 path */
            if (w >= 3 && !ds__cpu_force_isa(DS__ISA_AVX2))
                continue;
            const double t0 = bench_cpu_now();
            for (size_t q = 0; q < 50; q++) {
                const size_t h = (q * DS__BLOCK + 1) % s->pairs.L;
                if (w == 2 || w == 4)
                    ds__pairs_long_float(&s->pairs, ly->fring, h, ly->block, ly->fscratch, ly->fbuf,
                                         1);
                else
                    ds__pairs_long(w ? &view : &s->pairs, w ? ly->hist : s->hist, h, 1);
            }
            out[w < 3 ? w : w + 1] = fmin(out[w < 3 ? w : w + 1], (bench_cpu_now() - t0) / 50.0);
            ds__cpu_force_isa(-1);
        }
    ds_swarm_free(s);
}

/* Every case alive at once, timed in turn in bursts of `burst` steps, ROUNDS rounds: each case's
 * ratio is the median over the rounds of its burst against the plain run's burst of the same
 * round, so a machine drifting over seconds moves both alike. A burst is a multiple of 400 steps
 * (from the warm-up's end: 25 blocks, 4 QR intervals, 8 catch-ups of the copies' pending steps,
 * the same work in every burst) and lasts about 10 ms of the plain run or more, so its first
 * block, whose data the other cases evicted, weighs little. Timing every block instead (as this
 * benchmark did before) adds two clock calls per 16 steps, 1.2 us each on this VM (a CPU-time
 * clock is a system call): 0.15 us a step, a quarter of the plain run at N = 50. */
enum { NCASE = 13, ROUNDS = 7, PERIOD = 400 };

static void ratios(size_t n, double *best, double *ratio) {
    /* K, QR (1) or not, the float kernel where it serves (1; 2: the double rings kept) or every
     * copy in double (0, the four-copy kernel where it serves); case 0 the plain run. */
    static const size_t ks[NCASE] = {0, 1, 4, 8, 1, 4, 8, 1, 4, 8, 1, 4, 8};
    static const int qr[NCASE] = {1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 1, 1, 1};
    static const int flt[NCASE] = {1, 1, 1, 1, 0, 0, 0, 1, 1, 1, 2, 2, 2};
    ds_swarm *sw[NCASE];
    for (int c = 0; c < NCASE; c++) /* no QR: its interval beyond the run */
        sw[c] = make_case(n, ks[c], qr[c] ? 1.0 : 1e9, flt[c]);
    const double t1 = sw[0] ? bench_time_steps(sw[0], PERIOD, bench_cpu_now) : 1.0;
    const size_t burst = PERIOD * (size_t)ceil(0.01 / t1 / PERIOD);
    double r[NCASE][ROUNDS], t[NCASE][ROUNDS];
    for (int round = 0; round < ROUNDS; round++)
        for (int c = 0; c < NCASE; c++)
            t[c][round] = sw[c] ? bench_time_steps(sw[c], burst, bench_cpu_now) : NAN;
    for (int c = 0; c < NCASE; c++)
        for (int round = 0; round < ROUNDS; round++)
            r[c][round] = t[c][round] / t[0][round];
    for (int c = 0; c < NCASE; c++) {
        qsort(r[c], ROUNDS, sizeof r[c][0], bench_cmp_double);
        qsort(t[c], ROUNDS, sizeof t[c][0], bench_cmp_double);
        ratio[c] = r[c][ROUNDS / 2];
        best[c] = t[c][0];
        ds_swarm_free(sw[c]);
    }
}

static void bench(size_t n) {
    static const size_t ks[4] = {0, 1, 4, 8};
    double best[NCASE], ratio[NCASE];
    ratios(n, best, ratio);
    double kern[6];
    kernel_alone(n, kern);
    /* The floor: the plain run plus K times a copy's long-pair kernel alone (per step: a block's
     * over B), the float one's where it serves; each copy applies the stencils to its own ring. */
    const double kc = isfinite(kern[2]) ? kern[2] : kern[1];
    const double share = kc / (double)DS__BLOCK / best[0];
    for (int c = 1; c < 4; c++)
        printf("%6zu  %2zu  %10.1f  %10.1f  %7.2f  %7.2f  %s  %10.2f  %9.2f  %11.2f  %6.2f\n", n,
               ks[c], best[0] * 1e6, best[c] * 1e6, ratio[c], (double)(ks[c] + 1),
               ratio[c] <= (double)(ks[c] + 1) ? "within" : "ABOVE ", ratio[c + 9], ratio[c + 3],
               ratio[c + 6], 1.0 + (double)ks[c] * share);
    const double pairs = (double)n * (double)(n - 1) / 2.0 * DS__BLOCK;
    printf("%6zu  the long-pair kernel alone: %.1f us per block on the swarm's ring, %.1f on a "
           "copy's (%.3f), %.3f ns per pair-step; the float kernel on the copy's float ring %.1f "
           "us, %.3f ns per pair-step (%.3f of the double one); memory per copy: a double ring "
           "%.2f MB, the float ring %.2f MB, the slot log (QR every 100 steps) %.2f MB\n",
           n, kern[0] * 1e6, kern[1] * 1e6, kern[1] / kern[0], kern[1] / pairs * 1e9, kern[2] * 1e6,
           kern[2] / pairs * 1e9, kern[2] / kern[1], kern[3] * 8e-6, kern[3] * 4e-6,
           (double)n * 2.0 * 100.0 * 8e-6);
    printf("%6zu  the AVX2 path forced: the double kernel on a copy's ring %.1f us per block, the "
           "float kernel %.1f us (%.3f)\n",
           n, kern[4] * 1e6, kern[5] * 1e6, kern[5] / kern[4]);
    fflush(stdout);
}

int main(int argc, char **argv) {
    int a = 1;
    if (argc > 2 && !strcmp(argv[1], "--lag")) {
        ds__lyap_set_lag((size_t)strtoul(argv[2], NULL, 10));
        a = 3;
    }
    printf("# pair-sum path %s; 1 thread; us per step (thread CPU time, the fastest of %d bursts); "
           "ratios: medians over the rounds of each burst against the plain run's%s%s\n",
           ds__cpu_isa_name(ds__cpu_isa()), ROUNDS, a > 1 ? "; the lag forced to " : "",
           a > 1 ? argv[2] : "");
    printf(
        "#     N   K    plain us   tangent us    ratio   target  verdict  both rings  in double  "
        "no-QR ratio  floor\n");
    if (argc > a)
        for (int q = a; q < argc; q++)
            bench((size_t)strtoul(argv[q], NULL, 10));
    else {
        bench(50);
        bench(150);
        bench(1000);
    }
    return 0;
}
