/*
 * test_corners.c - the pair sum's former slow corners against the plain reference kernel
 * (ds__pairsum_ref), on odd and even N, every instruction-set path the CPU supports and 1 and 2
 * threads:
 *   - asymmetric delays (the SIMD time-block kernel with a second stencil per pair): bit for bit
 *     equal to the portable path on every path, and within the summation bound of the reference;
 *   - short delays (m = floor(tau/dt) < B, including below one step): the short kernel of every
 *     path bit for bit equal to the per-step list (ds__pairs_short_list, the earlier code), the
 *     tiles' and the window tiles' (delay steps that differ within a block: every ring head);
 *   - one fixed delay for every pair (the O(N) path of pairs_fixed.c): within the derived
 *     rounding bound gamma_{4n+6} A of the reference (A = sum over all agents and nodes of |w h|),
 *     and bit-identical across paths and thread counts.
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

static const size_t sizes[] = {2, 3, 7, 8, 9, 63, 129};
#define DT 0.01 /* the step of every case */
enum { NSIZES = sizeof sizes / sizeof sizes[0], B = DS__BLOCK, BW = 2 * DS__BLOCK };

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

static double gamma_k(double k) {
    const double u = DBL_EPSILON / 2.0;
    return k * u / (1.0 - k * u);
}

/* sum over agents j (all of them if self, else j != i) and nodes of |w h| at index e, component q
 * of receiver i: the magnitude the rounding bounds scale with. */
static double magnitude(size_t n, const double *tau, double dt, const double *hist, size_t L,
                        uint64_t e, size_t i, int q, int self) {
    double a = 0.0;
    for (size_t j = 0; j < n; j++) {
        if (j == i && !self)
            continue;
        /* Agent i's own term (in S of the fixed path) with the common delay, its neighbour's. */
        double s = tau[i * n + (j == i ? (i + 1) % n : j)] / dt, m = floor(s), w[3];
        ds__lagrange3(s - m, w);
        for (int node = 0; node < 3; node++) {
            int64_t idx = (int64_t)e - (int64_t)m - 2 + node;
            size_t slot = (size_t)(((idx % (int64_t)L) + (int64_t)L) % (int64_t)L);
            a += fabs(w[node] * hist[j * 4 * L + 2 * slot + (size_t)q]);
        }
    }
    return a;
}

typedef struct {
    double *tau; /* n x n */
    ds__pairs pp;
    double *hist;
    uint64_t k; /* the block's first evaluation index */
} setup;

static int make_from(setup *su, size_t n, int symmetric, uint64_t *rng);

/* Delays from gen(u, v) with u, v uniforms; a random history. Returns 0 if init failed. */
static int make(setup *su, size_t n, int symmetric, double (*gen)(double, double), uint64_t *rng) {
    su->tau = calloc(n * n, sizeof *su->tau);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            su->tau[i * n + j] = gen(tu_uniform(rng), tu_uniform(rng));
            su->tau[j * n + i] =
                symmetric ? su->tau[i * n + j] : gen(tu_uniform(rng), tu_uniform(rng));
        }
    return make_from(su, n, symmetric, rng);
}

/* The stencils of su->tau (n x n, set) and a random history. */
static int make_from(setup *su, size_t n, int symmetric, uint64_t *rng) {
    double nd = (double)n;
    const double *ctx[2] = {su->tau, &nd};
    if (ds__pairs_init(&su->pp, n, DT, symmetric, tau_matrix, ctx, NULL) != DS_OK)
        return 0;
    const size_t L = su->pp.L;
    su->hist = calloc(n * 4 * L + 8, sizeof *su->hist);
    for (size_t i = 0; i < n; i++)
        for (size_t s = 0; s < L; s++)
            for (int q = 0; q < 2; q++) {
                double v = 10.0 * (tu_uniform(rng) - 0.5);
                su->hist[i * 4 * L + 2 * s + (size_t)q] = su->hist[i * 4 * L + 2 * (s + L) + q] = v;
            }
    su->k = 1000003 + (uint64_t)(tu_uniform(rng) * 1e6);
    return 1;
}

static void unmake(setup *su) {
    ds__pairs_release(&su->pp);
    free(su->tau);
    free(su->hist);
}

/* Every step of one block on path isa with th threads: out[2n t + 2i + q], the sum at index k + t
 * (the block's long sums plus the short terms), as swarm.c forms it. */
static void block_sums(setup *su, int th, double *out) {
    const size_t n = su->pp.n, L = su->pp.L;
    ds__pairs_long(&su->pp, su->hist, (size_t)(su->k % L), th);
    for (size_t t = 0; t < B; t++) {
        double *o = out + 2 * n * t;
        for (size_t i = 0; i < n; i++)
            for (size_t q = 0; q < 2; q++)
                o[2 * i + q] = su->pp.block[BW * i + 2 * t + q];
        ds__pairs_short(&su->pp, su->hist, (size_t)((su->k + t) % L), o, th);
    }
}

/* The worst ratio |sum - reference| / bound over the block, bound = gamma(kfac n + k0) A with A
 * over all agents (self) or the others. */
static double worst_vs_ref(setup *su, const double *out, double kfac, double k0, int self) {
    const size_t n = su->pp.n, L = su->pp.L;
    double *ref = malloc(2 * n * sizeof *ref), worst = 0.0;
    for (size_t t = 0; t < B; t++) {
        ds__pairsum_ref(n, su->tau, DT, su->hist, L, su->k + t, ref);
        for (size_t i = 0; i < n; i++)
            for (int q = 0; q < 2; q++) {
                double a = magnitude(n, su->tau, DT, su->hist, L, su->k + t, i, q, self);
                double bound = gamma_k(kfac * (double)n + k0) * a;
                double err = fabs(out[2 * n * t + 2 * i + (size_t)q] - ref[2 * i + (size_t)q]);
                double r = bound > 0 ? err / bound : (err > 0 ? INFINITY : 0.0);
                worst = r > worst ? r : worst;
            }
    }
    free(ref);
    return worst;
}

/* Runs su on every supported path and 1 and 2 threads; each must give the bits of the first
 * (portable, 1 thread) and stay within gamma(kfac n + k0) A of the reference. */
static void all_paths(setup *su, const char *what, double kfac, double k0, int self) {
    const size_t n = su->pp.n, len = 2 * n * B;
    double *first = malloc(len * sizeof *first), *out = malloc(len * sizeof *out);
    char name[200];
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        for (int th = 1; th <= 2; th++) {
            block_sums(su, th, out);
            if (isa == 0 && th == 1)
                memcpy(first, out, len * sizeof *out);
            snprintf(name, sizeof name, "%s n=%zu [%s, %d threads]: within the bound", what, n,
                     ds__cpu_isa_name(isa), th);
            double w = worst_vs_ref(su, out, kfac, k0, self);
            tu_check(w <= 1.0, name, "differs from the reference by %.3g x the bound", w);
            snprintf(name, sizeof name, "%s n=%zu [%s, %d threads]: the portable path's bits", what,
                     n, ds__cpu_isa_name(isa), th);
            tu_check(memcmp(out, first, len * sizeof *out) == 0, name, "results differ");
        }
    }
    ds__cpu_force_isa(-1);
    free(first);
    free(out);
}

static double g_tau0;
static double gen_fixed(double u, double v) {
    (void)u;
    (void)v;
    return g_tau0;
}
/* Mostly long delays, a fifth of them short (a tenth of those below one step). */
static double gen_mixed(double u, double v) {
    return u < 0.2 ? B * DT * v : 4.0 * v;
}

/* One delay for every pair: long (m = 123), on the grid (tau = 0.5: s = 50 if 0.5 / 0.01 rounds
 * to it), short (m = 5) and below one step (m = 0). The derived bound is gamma_{4n+6} A
 * (pairs_fixed.c): n + 6 for the fixed path, 3n for the reference. */
static void fixed_cases(uint64_t *rng) {
    static const double taus[] = {1.2345, 0.5, 0.0537, 0.0042};
    for (size_t c = 0; c < sizeof taus / sizeof taus[0]; c++)
        for (size_t z = 0; z < NSIZES; z++) {
            setup su;
            g_tau0 = taus[c];
            if (!tu_check(make(&su, sizes[z], 1, gen_fixed, rng), "fixed delay", "init failed"))
                return;
            char what[64];
            snprintf(what, sizeof what, "fixed delay tau=%g", taus[c]);
            tu_check(su.pp.fixed, what, "n=%zu not detected as fixed", sizes[z]);
            all_paths(&su, what, 4.0, 6.0, 1);
            unmake(&su);
        }
    /* Not fixed: equal delays declared asymmetric, and one pair apart from the rest. */
    setup a, b;
    g_tau0 = 1.0;
    int ok = make(&a, 9, 0, gen_fixed, rng) && make(&b, 9, 1, gen_fixed, rng);
    if (ok) {
        double nd = 9.0;
        const double *ctx[2] = {b.tau, &nd};
        b.tau[3 * 9 + 1] = b.tau[1 * 9 + 3] = 1.005; /* same m: the same ring length */
        size_t L = b.pp.L;
        ds__pairs_release(&b.pp);
        ok = ds__pairs_init(&b.pp, 9, DT, 1, tau_matrix, ctx, NULL) == DS_OK && b.pp.L == L;
    }
    tu_check(ok && !a.pp.fixed && !b.pp.fixed, "fixed delay: only when every pair is the same",
             "asymmetric %d, one pair apart %d", a.pp.fixed, b.pp.fixed);
    if (ok) {
        all_paths(&a, "equal delays declared asymmetric", 6.0, 0.0, 0);
        all_paths(&b, "all but one pair equal", 6.0, 0.0, 0);
    }
    unmake(&a);
    unmake(&b);
}

/* Asymmetric delays through the SIMD time-block kernel: both recursive sums of 3(n - 1) terms are
 * within gamma_{3n} A of the exact sum, so within gamma_{6n} A of each other. */
static void asymmetric_cases(uint64_t *rng) {
    for (size_t z = 0; z < NSIZES; z++) {
        setup su;
        if (!tu_check(make(&su, sizes[z], 0, gen_mixed, rng), "asymmetric", "init failed"))
            return;
        tu_check(su.pp.s_t != NULL, "asymmetric delays", "n=%zu stored symmetric", sizes[z]);
        all_paths(&su, "asymmetric", 6.0, 0.0, 0);
        unmake(&su);
    }
}

/* Short delays: 5 steps, 4 to 6 steps, below one step (m = 0), anywhere below B steps. */
static double gen_five(double u, double v) {
    (void)v;
    return DT * (5.0 + u);
}
static double gen_near_five(double u, double v) {
    (void)v;
    return DT * (4.0 + 3.0 * u);
}
static double gen_substep(double u, double v) {
    (void)v;
    return DT * u;
}
static double gen_short(double u, double v) {
    (void)v;
    return B * DT * u;
}

/* The short kernel of every path (tiles where they were built) against the list, bit for bit,
 * from a starting sum with signed zeros and mixed values (the long sums a step adds to). */
static void short_bits_at(setup *su, const char *what, uint64_t k0, size_t steps) {
    const size_t n = su->pp.n, L = su->pp.L;
    double *base = malloc(2 * n * sizeof *base), *list = malloc(2 * n * sizeof *list);
    double *fast = malloc(2 * n * sizeof *fast);
    for (size_t q = 0; q < 2 * n; q++)
        base[q] = q % 3 == 0 ? -0.0 : q % 3 == 1 ? 0.0 : sin((double)q);
    char name[200];
    int same = 1;
    for (size_t t = 0; t < steps; t++) {
        size_t head = (size_t)((k0 + t) % L);
        memcpy(list, base, 2 * n * sizeof *base);
        ds__pairs_short_list(&su->pp, su->hist, head, list, 1);
        for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
            if (!ds__cpu_force_isa(isa))
                continue;
            for (int th = 1; th <= 2; th++) {
                memcpy(fast, base, 2 * n * sizeof *base);
                ds__pairs_short(&su->pp, su->hist, head, fast, th);
                if (memcmp(fast, list, 2 * n * sizeof *fast) != 0) {
                    snprintf(name, sizeof name, "%s n=%zu [%s, %d threads] step %zu", what, n,
                             ds__cpu_isa_name(isa), th, t);
                    same = tu_check(0, name, "short kernel differs from the list");
                }
            }
        }
        ds__cpu_force_isa(-1);
    }
    snprintf(name, sizeof name, "%s n=%zu: short kernel (%s) = the list, bit for bit", what, n,
             su->pp.tile_start           ? "tiles"
             : ds__wtiles_count(&su->pp) ? "window tiles"
                                         : "list");
    tu_check(same, name, "see above");
    free(base);
    free(list);
    free(fast);
}

/* Every step of su's block (B steps from su->k). */
static void short_bits(setup *su, const char *what) {
    short_bits_at(su, what, su->k, B);
}

static void short_cases(uint64_t *rng) {
    static const struct {
        const char *what;
        double (*gen)(double, double);
        int tiled; /* from n = 8 on: 1 tiles of either kind expected, 2 window tiles (SIMD) */
    } kinds[] = {{"5-step delays", gen_five, 1},
                 {"4 to 7-step delays", gen_near_five, 2},
                 {"delays below one step", gen_substep, 1},
                 {"delays below B steps", gen_short, 0}};
    static const size_t more[] = {300}; /* 89,700 short entries: the threaded branch */
    for (size_t c = 0; c < sizeof kinds / sizeof kinds[0]; c++)
        for (size_t z = 0; z <= NSIZES; z++) {
            const size_t n = z < NSIZES ? sizes[z] : more[0];
            for (int sym = 0; sym < 2; sym++) {
                setup su;
                if (!tu_check(make(&su, n, sym, kinds[c].gen, rng), kinds[c].what, "init failed"))
                    return;
                char what[96];
                snprintf(what, sizeof what, "%s, %s", kinds[c].what,
                         sym ? "symmetric" : "asymmetric");
                if (kinds[c].tiled == 1 && n >= 8) /* window tiles on AVX-512F from 1 MiB */
                    tu_check(su.pp.tile_start != NULL || ds__wtiles_count(&su.pp) > 0, what,
                             "n=%zu: no tiles", n);
                if (kinds[c].tiled == 2 && n >= 8 && ds__cpu_isa() != DS__ISA_SCALAR)
                    tu_check(ds__wtiles_count(&su.pp) > 0, what, "n=%zu: no window tiles", n);
                if (!su.pp.fixed) /* n = 2, symmetric: one pair, one delay (fixed_cases) */
                    short_bits(&su, what);
                if (n < 200 && su.pp.fixed)
                    all_paths(&su, what, 4.0, 6.0, 1);
                else if (n < 200)
                    all_paths(&su, what, 6.0, 0.0, 0);
                unmake(&su);
            }
        }
}

/* Short pairs among agents 0 .. 13 only, the rest long: receivers 14 and 15 share a tiled block
 * without a term of their own and must keep their sums (-0.0 included) bit for bit; the pairs
 * with i + j a multiple of 10 a step longer, so some (source, block) groups split into two tiles
 * by offset. Which pairs those are is fixed, not drawn: the tiles are built only at 4 or more
 * entries per tile (pairs.c), and a random tenth came close enough to that line that some seeds
 * got no tiles at all (DS_TEST_SEED=28224027449129). */
static void partial_block(uint64_t *rng) {
    const size_t n = 21;
    setup su;
    su.tau = calloc(n * n, sizeof *su.tau);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            double u = tu_uniform(rng);
            su.tau[i * n + j] = su.tau[j * n + i] =
                i >= 14 ? 0.5 + 0.3 * u : DT * ((i + j) % 10 ? 5.0 + 0.9 * u : 6.5);
        }
    if (!tu_check(make_from(&su, n, 1, rng), "partial block", "init failed"))
        return;
    tu_check(su.pp.tile_start != NULL, "partial block", "no tiles");
    short_bits(&su, "short pairs among agents 0-13");
    all_paths(&su, "short pairs among agents 0-13", 6.0, 0.0, 0);
    unmake(&su);
}

/* Window tiles (short_tiles.c) whose lanes read the source's ring at different offsets: the
 * pair (i, j) has m = m0 + (i + j) % 6 (every lane of a block a different step but for repeats),
 * and where (i + j) % 27 == 4 a lane far from the window of the others (m = 12 for m0 = 0, 0 for
 * m0 = 10), so that some (block, source) groups split into two tiles (their count exceeds the
 * groups'). m0 = 0 puts the window at the end of the ring (m = 0 reads the last slot at head
 * L - 1), m0 = 10 reaches m = 15 (the window's first double at 2 (L - 17)).
 * Every head of the ring, every path, bit for bit against the list; then against the reference
 * within the bound. A lane given another lane's offset, or a window one slot off, changes bits. */
static double g_m0;
static double tau_window(const void *ctx, size_t i, size_t j) {
    (void)ctx;
    double m = (i + j) % 27 == 4 ? (g_m0 == 0 ? 12.0 : 0.0) : g_m0 + (double)((i + j) % 6);
    return DT * (m + 0.05 + 0.9 * (double)(((i + j) * 7 + i * j * 13) % 17) / 17.0);
}

/* (block of 8 receivers, source) groups with at least one short entry, from the list. */
static size_t groups(const ds__pairs *pp) {
    size_t g = 0;
    unsigned char *seen = calloc(pp->n, 1);
    for (size_t q = 0; q < pp->npad / 8; q++) {
        memset(seen, 0, pp->n);
        for (size_t r = 8 * q; r < 8 * q + 8 && r < pp->n; r++)
            for (size_t e = pp->short_start[r]; e < pp->short_start[r + 1]; e++)
                g += !seen[pp->short_src[e]]++;
    }
    free(seen);
    return g;
}

static void window_cases(uint64_t *rng) {
    static const size_t ns[] = {8, 29, 300};
    for (int m0 = 0; m0 <= 10; m0 += 10)
        for (size_t z = 0; z < sizeof ns / sizeof ns[0]; z++)
            for (int sym = 0; sym < 2; sym++) {
                const size_t n = ns[z];
                setup su;
                g_m0 = m0;
                su.tau = calloc(n * n, sizeof *su.tau);
                for (size_t i = 0; i < n; i++)
                    for (size_t j = 0; j < n; j++)
                        if (i != j)
                            su.tau[i * n + j] =
                                sym ? tau_window(NULL, i, j)
                                    : DT * 0.5 * (double)(i < j) + tau_window(NULL, i, j);
                char what[96];
                snprintf(what, sizeof what, "window tiles, m0 = %d, %s", m0,
                         sym ? "symmetric" : "asymmetric");
                if (!tu_check(make_from(&su, n, sym, rng), what, "init failed"))
                    return;
                if (ds__cpu_isa() != DS__ISA_SCALAR) {
                    tu_check(su.pp.tile_start == NULL && ds__wtiles_count(&su.pp) > 0, what,
                             "n=%zu: not window tiles", n);
                    tu_check(ds__wtiles_count(&su.pp) > groups(&su.pp), what,
                             "n=%zu: no group split into two tiles", n);
                }
                short_bits_at(&su, what, 0, su.pp.L);
                if (n < 200)
                    all_paths(&su, what, 6.0, 0.0, 0);
                unmake(&su);
            }
}

int main(void) {
    uint64_t rng = tu_seed();
    fixed_cases(&rng);
    asymmetric_cases(&rng);
    short_cases(&rng);
    partial_block(&rng);
    window_cases(&rng);
    return tu_finish();
}
