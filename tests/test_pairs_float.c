/*
 * test_pairs_float.c - the tangent copies' float long-pair kernel (pairs_float.c):
 *  1. the same bits (memcmp) on every instruction-set path the CPU supports
 *     (ds__cpu_force_isa) and with 1 and 2 threads, for delays all long (m >= B) and mixed with
 *     short ones (which it reads with zero weights), one chunk and several, one column tile and
 *     several, the chunks' fold streamed (ds__pairs_force_stream) and not;
 *  2. every output within its error contract of an independent oracle: the pair loop written out
 *     here from the ring layout of internal.h in double (the Lagrange weights of ds__lagrange3 at
 *     nodes 0, 1, 2 of the window), |out - S| <= c u A + 4.25 n 2^-150, c = ds__pairs_float_bound,
 *     u = 2^-24, A = the sum of |w| |x| over the output's terms (pairs_float.h derives c);
 *  3. a negative control: one float value of the ring changed by 1 makes the outputs that read it
 *     leave the bound (so 2 can fail).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "pairs_float.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DT 0.01
enum { BW = 2 * DS__BLOCK };

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

typedef struct {
    size_t n;
    double lo, hi; /* symmetric delays uniform in [lo, hi) */
    size_t min_chunks;
    int stream; /* the chunks' fold streamed (ds__pairs_force_stream) */
} cfg;

typedef struct {
    ds__pairs pp;
    double *hist; /* internal.h's layout, slots e and e + L equal */
    float *fring;
    size_t head0;
} setup;

static int make(setup *su, const cfg *cf, uint64_t *rng) {
    const size_t n = cf->n;
    double *tau = calloc(n * n, sizeof *tau), nd = (double)n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            tau[i * n + j] = tau[j * n + i] = cf->lo + (cf->hi - cf->lo) * tu_uniform(rng);
    const double *ctx[2] = {tau, &nd};
    ds_status st = ds__pairs_init(&su->pp, n, DT, 1, tau_matrix, ctx, NULL);
    free(tau);
    if (st != DS_OK)
        return 0;
    const size_t L = su->pp.L, nf = n * 4 * L;
    su->hist = calloc(nf + 8, sizeof *su->hist);
    su->fring = calloc(nf + 16, sizeof *su->fring); /* as lyapunov.c pads it */
    for (size_t q = 0; q < n; q++)
        for (size_t e = 0; e < L; e++)
            for (size_t d = 0; d < 2; d++)
                su->hist[q * 4 * L + 2 * e + d] = su->hist[q * 4 * L + 2 * (e + L) + d] =
                    10.0 * (tu_uniform(rng) - 0.5);
    ds__float_ring_put(su->fring, su->hist, nf);
    su->head0 = (size_t)(tu_uniform(rng) * (double)L) % L;
    return 1;
}

/* The oracle's sum S and its A for receiver i, step t, coordinate d from the double ring. */
static void oracle(const setup *su, size_t i, size_t t, size_t d, double *S, double *A) {
    const ds__pairs *pp = &su->pp;
    const size_t n = pp->n, L = pp->L;
    double s = 0.0, a = 0.0;
    for (size_t j = 0; j < n; j++) {
        if (j == i)
            continue;
        const size_t lo = j < i ? j : i, hi = j < i ? i : j;
        const double st = pp->s[pp->row_start[lo] + (hi - lo - 1)];
        const int32_t m = (int32_t)st;
        if (m < DS__BLOCK)
            continue;
        double w[3];
        ds__lagrange3(st - (double)m, w);
        for (size_t node = 0; node < 3; node++) {
            const size_t e = (su->head0 + L - 2 - (size_t)m + t + node) % L;
            const double x = su->hist[j * 4 * L + 2 * e + d];
            s += w[node] * x;
            a += fabs(w[node]) * fabs(x);
        }
    }
    *S = s;
    *A = a;
}

/* Outputs outside the contract (at most, the worst ratio |out - S| / bound in *worst). */
static size_t outside(const setup *su, const double *out, double *worst) {
    const size_t n = su->pp.n;
    const double c = ds__pairs_float_bound() * 0x1p-24, tiny = 4.25 * (double)n * 0x1p-150;
    size_t bad = 0;
    *worst = 0.0;
    for (size_t i = 0; i < n; i++)
        for (size_t t = 0; t < DS__BLOCK; t++)
            for (size_t d = 0; d < 2; d++) {
                double S, A;
                oracle(su, i, t, d, &S, &A);
                const double err = fabs(out[BW * i + 2 * t + d] - S), bound = c * A + tiny;
                *worst = fmax(*worst, err / bound);
                bad += !(err <= bound);
            }
    return bad;
}

/* Every path with 1 and 2 threads against the portable path on one thread: the scratch holds
 * nbuf buffers (2 when the fold is streamed, so two threads run whatever OpenMP's default); and,
 * streamed, 2 threads on a scratch of one buffer (the threads capped to it). */
static void paths_and_threads(const setup *su, const char *name, double *ref, double *out,
                              double *scratch, size_t nbuf) {
    const ds__pairs *pp = &su->pp;
    const size_t blen = pp->npad * BW;
    ds__cpu_force_isa(DS__ISA_SCALAR);
    ds__pairs_long_float(pp, su->fring, su->head0, ref, scratch, nbuf, 1);
    char what[300];
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        for (int th = 1; th <= 2; th++) {
            memset(out, 0x5A, blen * sizeof *out);
            ds__pairs_long_float(pp, su->fring, su->head0, out, scratch, nbuf, th);
            snprintf(what, sizeof what, "%s [%s, %d threads]: the portable path's bits", name,
                     ds__cpu_isa_name(isa), th);
            tu_check(memcmp(out, ref, pp->n * BW * sizeof *out) == 0, what, "sums differ");
        }
    }
    ds__cpu_force_isa(-1);
    if (pp->stream) {
        memset(out, 0x5A, blen * sizeof *out);
        ds__pairs_long_float(pp, su->fring, su->head0, out, scratch, 1, 2);
        snprintf(what, sizeof what, "%s: 2 threads on one buffer, the bits", name);
        tu_check(memcmp(out, ref, pp->n * BW * sizeof *out) == 0, what, "sums differ");
    }
}

static void run_case(const cfg *cf, uint64_t *rng) {
    setup su;
    char name[200];
    snprintf(name, sizeof name, "n=%zu delays [%g, %g)%s", cf->n, cf->lo, cf->hi,
             cf->stream ? ", streamed fold" : "");
    if (!tu_check(make(&su, cf, rng), name, "set-up failed"))
        return;
    const ds__pairs *pp = &su.pp;
    char what[300];
    snprintf(what, sizeof what, "%s: %zu chunks, the kernel serves", name, pp->nchunks);
    tu_check(pp->nchunks >= cf->min_chunks && ds__pairs_float_ok(pp) && !pp->stream == !cf->stream,
             what, "%zu chunks, expected at least %zu, streamed %d", pp->nchunks, cf->min_chunks,
             (int)pp->stream);
    const size_t blen = pp->npad * BW;
    double *ref = aligned_alloc(64, blen * sizeof *ref), *out = aligned_alloc(64, blen * 8);
    const size_t nbuf = pp->stream ? 2 : ds__pairs_float_buffers(pp, 1);
    double *scratch = aligned_alloc(64, ds__pairs_float_scratch(pp, nbuf) * sizeof *scratch);
    paths_and_threads(&su, name, ref, out, scratch, nbuf);
    double worst;
    size_t bad = outside(&su, ref, &worst);
    snprintf(what, sizeof what, "%s: within c u A of the double oracle", name);
    tu_check(bad == 0, what, "%zu outputs outside, worst %.3g of the bound", bad, worst);
    /* One value of agent 1's float ring (each slot of its window region) off by 1. */
    for (size_t e = 0; e < 2 * pp->L; e++)
        su.fring[1 * 4 * pp->L + 2 * e] += 1.0f;
    ds__pairs_long_float(pp, su.fring, su.head0, out, scratch, nbuf, 1);
    bad = outside(&su, out, &worst);
    snprintf(what, sizeof what, "%s: a changed ring value is seen", name);
    tu_check(bad > 0, what, "every output within the bound (worst %.3g)", worst);
    free(ref);
    free(out);
    free(scratch);
    free(su.hist);
    free(su.fring);
    ds__pairs_release(&su.pp);
}

int main(void) {
    uint64_t rng = tu_seed();
    const cfg cases[] = {{4, 0.3, 0.9, 1, 0},   {3, 0.3, 0.9, 1, 0},  {17, 0.3, 0.9, 1, 0},
                         {50, 0.05, 0.5, 1, 0}, {50, 1.5, 2.5, 1, 0}, {129, 0.3, 0.9, 1, 0},
                         {150, 0.1, 0.4, 1, 0}, {400, 0.2, 0.6, 2, 0}};
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++)
        run_case(&cases[q], &rng);
    ds__pairs_force_stream(1); /* the streamed fold: a buffer per thread */
    const cfg streamed = {400, 0.2, 0.6, 2, 1};
    run_case(&streamed, &rng);
    ds__pairs_force_stream(0);
    return tu_finish();
}
