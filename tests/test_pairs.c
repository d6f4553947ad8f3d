/*
 * test_pairs.c - the production pair sum against the plain reference kernel, on random stencils
 * of every size class, symmetric and asymmetric delays, short delays (tau < B dt, including
 * tau < dt) and delays on the grid, at every step of a time block, and bit-identity across thread
 * counts; every instruction-set path the CPU supports is forced in turn and must give the
 * portable path's bits.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *name;
    size_t n;
    int symmetric;
    double dt;
    double short_fraction; /* share of delays below B dt (an eighth of them below dt) */
    double grid_fraction;  /* share of delays exactly on the step grid */
} pcase;

static const pcase cases[] = {
    {"n=2 symmetric", 2, 1, 0.01, 0.0, 0.0},
    {"n=3 symmetric short", 3, 1, 0.01, 0.5, 0.0},
    {"n=5 asymmetric", 5, 0, 0.01, 0.2, 0.2},
    {"n=17 symmetric grid", 17, 1, 0.05, 0.1, 0.5},
    {"n=50 symmetric", 50, 1, 0.01, 0.02, 0.0},
    {"n=64 asymmetric", 64, 0, 0.02, 0.05, 0.1},
    {"n=150 symmetric", 150, 1, 0.01, 0.01, 0.01},
    {"n=400 symmetric (several chunks)", 400, 1, 0.01, 0.0, 0.0},
    {"n=500 asymmetric (several chunks)", 500, 0, 0.03, 0.01, 0.0},
    {"n=1203 symmetric (many chunks, ragged tiles)", 1203, 1, 0.01, 0.001, 0.01},
    {"n=40 all short", 40, 1, 0.01, 1.0, 0.0},
};

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

/* One case through every kernel path (reference, portable, AVX2, AVX-512, each thread count),
 * each compared with the reference: one comparison after another, kept in one function so that a
 * failure names the case and the path together. */
static void run_case(const pcase *c, uint64_t *rng) {
    const size_t n = c->n;
    double *tau = calloc(n * n, sizeof *tau);
    double nd = (double)n;
    const double *ctx[2] = {tau, &nd};
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            for (int dir = 0; dir < (c->symmetric ? 1 : 2); dir++) {
                double u = tu_uniform(rng), t;
                if (u < c->short_fraction)
                    t = DS__BLOCK * c->dt * tu_uniform(rng);
                else if (u < c->short_fraction + c->grid_fraction)
                    t = c->dt * floor(1.0 + 300.0 * tu_uniform(rng));
                else
                    t = 4.0 * tu_uniform(rng);
                if (dir == 0) {
                    tau[i * n + j] = t;
                    if (c->symmetric)
                        tau[j * n + i] = t;
                } else {
                    tau[j * n + i] = t;
                }
            }
        }
    ds__pairs pp;
    ds_status st = ds__pairs_init(&pp, n, c->dt, c->symmetric, tau_matrix, ctx, NULL);
    if (!tu_check(st == DS_OK, c->name, "init failed: %s", ds_strerror(st))) {
        free(tau);
        return;
    }
    const size_t L = pp.L;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist); /* + 8: as in swarm.c */
    for (size_t i = 0; i < n; i++)
        for (size_t s = 0; s < L; s++)
            for (int q = 0; q < 2; q++) {
                double v = 10.0 * (tu_uniform(rng) - 0.5);
                hist[i * 4 * L + 2 * s + q] = hist[i * 4 * L + 2 * (s + L) + q] = v;
            }
    uint64_t k = 1000003 + (uint64_t)(tu_uniform(rng) * 1e6);
    /* The block holds npad receivers; only the first n are outputs. */
    const size_t B = DS__BLOCK, bw = 2 * B, nb = pp.npad * bw;
    double *fast = malloc(n * 2 * sizeof *fast), *ref = malloc(n * 2 * sizeof *ref);
    double *fast2 = malloc(n * 2 * sizeof *fast2), *portable = malloc(n * 2 * sizeof *portable);
    double *blk = malloc(nb * sizeof *blk), *blk_portable = malloc(nb * sizeof *blk);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        char name[160];
        if (!ds__cpu_force_isa(isa)) {
            printf("skip %s: %s not supported by this CPU\n", c->name, ds__cpu_isa_name(isa));
            continue;
        }
        /* One block starting at index k, then every step t of it: the block's long sums plus the
         * short terms at k + t against the reference at k + t. */
        ds__pairs_long(&pp, hist, (size_t)(k % L), 1);
        memcpy(blk, pp.block, nb * sizeof *blk);
        if (isa == DS__ISA_SCALAR)
            memcpy(blk_portable, blk, nb * sizeof *blk);
        double worst = 0.0;
        for (size_t t = 0; t < B; t++) {
            uint64_t e = k + t;
            for (size_t i = 0; i < n; i++)
                for (int q = 0; q < 2; q++)
                    fast[2 * i + (size_t)q] = blk[bw * i + 2 * t + (size_t)q];
            ds__pairs_short(&pp, hist, (size_t)(e % L), fast, 1);
            ds__pairsum_ref(n, tau, c->dt, hist, L, e, ref);
            /* The bound on |fast - reference|, per receiver i and component q.
             *
             * The weights: both kernels take s = tau/dt (one IEEE division of the same doubles,
             * pairs.c's stencils and ds__pairsum_ref), m = floor(s) (for s >= 0 the kernels'
             * truncation to int32 is the same), f = s - m (exact: no rounding) and the inline
             * ds__lagrange3(f) (the build's -ffp-contract=off: no fused operation), so both
             * kernels use the very same rounded weights w^ (the SIMD paths must give the portable
             * path's bits, checked below). Their error w^ - w is therefore common to the two sums
             * and cancels from the difference: the bound is on the sums of the products w^ h, and
             * A below is taken with w^ (the same ds__lagrange3 call).
             *
             * With u = 2^-53 and gamma_k = k u / (1 - k u): the reference rounds each of the
             * N = 3(n - 1) products w^ h and adds them in order, within gamma_N A of the exact
             * sum of those products (A = sum of |w^ h| over j != i and the three nodes); the
             * pair kernels add the same N products, fused (fma: one rounding) or rounded and then
             * added (the short list), in another grouping (rows, lanes, short terms), so each
             * product passes at most N + 1 roundings: within gamma_{N+1} A. The two differ by at
             * most (gamma_N + gamma_{N+1}) A <= gamma_{6n} A.
             *
             * With a single pair (n = 2: every pair has the same delay) the sum takes the O(N)
             * path of pairs_fixed.c, S - T_i with S the sum over all agents: within
             * gamma_{n+6} A' of the exact pair sum, A' = sum of |w^ h| over every agent, i
             * included (the derivation in pairs_fixed.c), so the two differ by at most
             * gamma_{4n+6} A' (as tests/test_corners.c checks); there every pair's stencil,
             * agent i's own included, is pp.fixed_s. */
            for (size_t i = 0; i < n; i++) {
                double mag[2] = {0, 0};
                for (size_t j = 0; j < n; j++) {
                    if (j == i && !pp.fixed)
                        continue;
                    double s = pp.fixed ? pp.fixed_s : tau[i * n + j] / c->dt;
                    double m = floor(s), w[3];
                    ds__lagrange3(s - m, w);
                    for (int node = 0; node < 3; node++) {
                        int64_t idx = (int64_t)e - (int64_t)m - 2 + node;
                        size_t slot = (size_t)(((idx % (int64_t)L) + (int64_t)L) % (int64_t)L);
                        for (int q = 0; q < 2; q++)
                            mag[q] += fabs(w[node] * hist[j * 4 * L + 2 * slot + q]);
                    }
                }
                const double kg = pp.fixed ? 4.0 * (double)n + 6.0 : 6.0 * (double)n;
                const double gam = kg * (DBL_EPSILON / 2.0) / (1.0 - kg * (DBL_EPSILON / 2.0));
                for (int q = 0; q < 2; q++) {
                    double bound = gam * mag[q];
                    double err = fabs(fast[2 * i + q] - ref[2 * i + q]);
                    double ratio = bound > 0 ? err / bound : (err > 0 ? INFINITY : 0.0);
                    if (ratio > worst)
                        worst = ratio;
                }
            }
            if (t == 0)
                memcpy(portable, fast, n * 2 * sizeof *fast);
        }
        snprintf(name, sizeof name, "%s [%s]: all %zu steps of a block", c->name,
                 ds__cpu_isa_name(isa), B);
        tu_check(worst <= 1.0, name, "fast and reference kernels differ by %.3g x the bound",
                 worst);
        snprintf(name, sizeof name, "%s [%s]: block bit-identical to the portable path", c->name,
                 ds__cpu_isa_name(isa));
        tu_check(memcmp(blk, blk_portable, n * bw * sizeof *blk) == 0, name, "results differ");
        /* The single-index sum is the block's first step plus the short terms, bit for bit. */
        ds__pairsum(&pp, hist, (size_t)(k % L), fast2, 1);
        snprintf(name, sizeof name, "%s [%s]: pairsum equals the block's first step", c->name,
                 ds__cpu_isa_name(isa));
        tu_check(memcmp(fast2, portable, n * 2 * sizeof *fast) == 0, name, "results differ");
        for (int th = 2; th <= 3; th++) {
            ds__pairs_long(&pp, hist, (size_t)(k % L), th);
            snprintf(name, sizeof name, "%s [%s]: %d threads bit-identical", c->name,
                     ds__cpu_isa_name(isa), th);
            tu_check(memcmp(pp.block, blk, n * bw * sizeof *blk) == 0, name, "results differ");
        }
    }
    ds__cpu_force_isa(-1);
    free(blk);
    free(blk_portable);
    free(fast);
    free(fast2);
    free(portable);
    free(ref);
    free(hist);
    free(tau);
    ds__pairs_release(&pp);
}

static double tau_nan(const void *ctx, size_t i, size_t j) {
    (void)ctx;
    return i == 3 && j == 1 ? NAN : 1.0;
}

static double tau_huge(const void *ctx, size_t i, size_t j) {
    (void)ctx;
    return i == 2 && j == 0 ? 1e300 : 1.0;
}

/* A delay function that breaks its promise (finite, under 2^31 steps) is refused before any
 * stencil is converted to an integer (undefined for NaN or 1e300 / dt). */
static void bad_delays(void) {
    ds__pairs pp;
    ds_status a = ds__pairs_init(&pp, 8, 0.01, 1, tau_nan, NULL, NULL);
    ds__pairs_release(&pp);
    ds_status b = ds__pairs_init(&pp, 8, 0.01, 0, tau_huge, NULL, NULL);
    ds__pairs_release(&pp);
    ds_status c = ds__pairs_init(&pp, 1, 0.01, 1, tau_huge, NULL, NULL);
    ds__pairs_release(&pp);
    tu_check(a == DS_ERR_INVALID && b == DS_ERR_INVALID && c == DS_ERR_INVALID,
             "pair stencils: NaN delay, 1e302 steps, one agent refused", "%s %s %s", ds_strerror(a),
             ds_strerror(b), ds_strerror(c));
}

int main(void) {
    uint64_t rng = tu_seed();
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        run_case(&cases[c], &rng);
    /* Lagrange weights reproduce quadratics exactly: nodes -2, -1, 0 at position -f. */
    double worst = 0.0;
    for (int q = 0; q <= 100; q++) {
        double f = q / 100.0, w[3];
        ds__lagrange3(f, w);
        double x = -f, p = 0.3 - 1.7 * x + 0.9 * x * x;
        double interp = w[0] * (0.3 + 3.4 + 3.6) + w[1] * (0.3 + 1.7 + 0.9) + w[2] * 0.3;
        worst = fmax(worst, fabs(interp - p));
    }
    tu_check(worst < 1e-14, "lagrange weights exact on quadratics", "error %g", worst);
    bad_delays();
    return tu_finish();
}
