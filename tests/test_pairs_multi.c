/*
 * test_pairs_multi.c - the four-copy long-pair kernel (pairs_multi.c) against its oracle, four
 * ds__pairs_long calls on the copies' own rings: bit for bit (memcmp) for every copy, receiver,
 * step and coordinate, on every instruction-set path the CPU supports (ds__cpu_force_isa), with 1
 * and 2 threads, for symmetric and asymmetric delays, delays all long (m >= B) and mixed with
 * short ones (which the long kernels read with zero weights), one chunk and several. And a
 * negative control: the group's ring built with copy 2 read one slot off gives copy 2 other sums
 * (so the comparison can fail) and leaves the other three copies' bits.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "lyapunov.h"
#include "pairs_multi.h"
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DT 0.01
enum { C = DS__MULTI_COPIES, BW = 2 * DS__BLOCK };

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

typedef struct {
    size_t n;
    int symmetric;
    double lo, hi; /* delays uniform in [lo, hi) */
    size_t min_chunks;
} cfg;

typedef struct {
    ds__pairs pp;
    double *hist[C]; /* the copies' rings, internal.h's layout (slots e and e + L equal) */
    double *ring;    /* the group's (pairs_multi.h) */
    size_t head0;
} setup;

static int make(setup *su, const cfg *cf, uint64_t *rng) {
    const size_t n = cf->n;
    double *tau = calloc(n * n, sizeof *tau), nd = (double)n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            tau[i * n + j] = cf->lo + (cf->hi - cf->lo) * tu_uniform(rng);
            tau[j * n + i] =
                cf->symmetric ? tau[i * n + j] : cf->lo + (cf->hi - cf->lo) * tu_uniform(rng);
        }
    const double *ctx[2] = {tau, &nd};
    ds_status st = ds__pairs_init(&su->pp, n, DT, cf->symmetric, tau_matrix, ctx, NULL);
    free(tau);
    if (st != DS_OK)
        return 0;
    const size_t L = su->pp.L;
    for (size_t c = 0; c < C; c++) {
        su->hist[c] = calloc(n * 4 * L + 8, sizeof *su->hist[c]);
        for (size_t q = 0; q < n; q++)
            for (size_t e = 0; e < L; e++)
                for (size_t d = 0; d < 2; d++)
                    su->hist[c][q * 4 * L + 2 * e + d] = su->hist[c][q * 4 * L + 2 * (e + L) + d] =
                        10.0 * (tu_uniform(rng) - 0.5);
    }
    const size_t rl = n * ds__multi_stride(L);
    su->ring = aligned_alloc(64, rl * sizeof *su->ring);
    for (size_t c = 0; c < C; c++)
        ds__multi_ring_put(su->ring, su->hist[c], n, L, c, 0, 2 * L);
    su->head0 = (size_t)(tu_uniform(rng) * (double)L) % L;
    return 1;
}

static void unmake(setup *su) {
    for (size_t c = 0; c < C; c++)
        free(su->hist[c]);
    free(su->ring);
    ds__pairs_release(&su->pp);
}

/* Copies whose lanes of out equal the oracle's blocks bit for bit, as a bit mask. */
static unsigned equal_copies(const setup *su, const double *out, double *const *blk) {
    unsigned ok = 0;
    for (size_t c = 0; c < C; c++) {
        int same = 1;
        for (size_t i = 0; i < su->pp.n && same; i++)
            for (size_t t = 0; t < DS__BLOCK; t++)
                for (size_t d = 0; d < 2; d++) {
                    const double a = out[i * DS__MULTI_BLEN + DS__MULTI_LANES * t + 2 * c + d];
                    same &= memcmp(&a, &blk[c][BW * i + 2 * t + d], sizeof a) == 0;
                }
        ok |= (unsigned)same << c;
    }
    return ok;
}

static void run_case(const cfg *cf, uint64_t *rng) {
    setup su;
    char name[200];
    snprintf(name, sizeof name, "n=%zu %s delays [%g, %g)", cf->n,
             cf->symmetric ? "symmetric" : "asymmetric", cf->lo, cf->hi);
    if (!tu_check(make(&su, cf, rng), name, "set-up failed"))
        return;
    ds__pairs *pp = &su.pp;
    char what0[260];
    snprintf(what0, sizeof what0, "%s: %zu chunks, the kernel serves", name, pp->nchunks);
    tu_check(pp->nchunks >= cf->min_chunks && ds__pairs_multi_ok(pp), what0,
             "%zu chunks, expected at least %zu", pp->nchunks, cf->min_chunks);
    const size_t blen = pp->npad * BW, olen = pp->npad * DS__MULTI_BLEN;
    double *blk[C], *out = aligned_alloc(64, olen * sizeof *out);
    double *scratch = aligned_alloc(64, ds__pairs_multi_scratch(pp) * sizeof *scratch);
    for (size_t c = 0; c < C; c++)
        blk[c] = aligned_alloc(64, blen * sizeof *blk[c]);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        for (int th = 1; th <= 2; th++) {
            for (size_t c = 0; c < C; c++) { /* the oracle: the copy's own kernel */
                ds__pairs view = *pp;
                view.block = blk[c];
                ds__pairs_long(&view, su.hist[c], su.head0, th);
            }
            ds__pairs_long_multi(pp, su.ring, su.head0, out, scratch, th);
            char what[300];
            snprintf(what, sizeof what, "%s [%s, %d threads]: four copies' bits", name,
                     ds__cpu_isa_name(isa), th);
            unsigned eq = equal_copies(&su, out, blk);
            tu_check(eq == 0xFu, what, "copies equal: mask %#x", eq);
        }
    }
    ds__cpu_force_isa(-1);
    /* Copy 2 read one slot later (hist + 2: the ring's 8 doubles of padding cover the last
     * agent's read): its sums differ, the others' keep their bits. */
    ds__multi_ring_put(su.ring, su.hist[2] + 2, pp->n, pp->L, 2, 0, 2 * pp->L);
    ds__pairs_long_multi(pp, su.ring, su.head0, out, scratch, 1);
    unsigned eq = equal_copies(&su, out, blk);
    snprintf(name + strlen(name), sizeof name - strlen(name), ": a shifted copy is seen");
    tu_check(eq == 0xBu, name, "copies equal: mask %#x (expected 0xb)", eq);
    for (size_t c = 0; c < C; c++)
        free(blk[c]);
    free(out);
    free(scratch);
    unmake(&su);
}

/* A run with k tangent copies over [0, 3] (QR every `every`; always: orthonormalised at every QR,
 * so that the groups' rings are rebuilt then), the four-copy kernel everywhere it serves (multi 2)
 * or nowhere (0): the exponents, and each copy's state and ring at the end. */
static int lyap_run(const ds_params *p, size_t k, double every, int always, int multi, double *e,
                    double **state, size_t *len, size_t *groups) {
    ds__lyap_allow_multi(multi);
    ds__lyap_allow_float(0); /* the four-copy kernel serves only copies in double */
    ds_swarm *s = NULL;
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    lp.k = k;
    lp.interval = every;
    ds_stop_reason why;
    int ok = ds_swarm_create(p, &s) == DS_OK && ds_swarm_lyapunov_start(s, &lp, NULL, NULL, 0) == 0;
    ds__lyap_allow_multi(1);
    ds__lyap_allow_float(1);
    if (ok)
        s->lyap->always = always;
    ok = ok && ds_swarm_set_window(s, 0.0, 3.0) == DS_OK &&
         ds_swarm_integrate(s, 3.0, NULL, NULL, &why) == DS_OK &&
         ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    *groups = ok ? s->lyap->groups : 0;
    if (ok) {
        ds__lyap_sync(s); /* the copies' pending steps (lyapunov.h) */
        const struct ds__lyap *ly = s->lyap;
        const size_t n2 = 2 * ly->n;
        *len = k * (2 * n2 + ly->hlen);
        *state = malloc(*len * sizeof **state);
        memcpy(*state, ly->r, k * n2 * sizeof **state);
        memcpy(*state + k * n2, ly->v, k * n2 * sizeof **state);
        memcpy(*state + 2 * k * n2, ly->hist, k * ly->hlen * sizeof **state);
    }
    ds_swarm_free(s);
    return ok;
}

/* The exponents and copies of runs with the four-copy kernel are those without, bit for bit, on
 * every path: K = 8 (two groups), the paper's delays (150 - 250 steps: a slot committed in the
 * first 150 steps is read by the kernel before the run ends), QR every 1.0 where needed (so the
 * group rings live on their per-step slots); and K = 6 (a group and two single copies),
 * asymmetric delays of 0.15 +- 0.1 (short pairs too), orthonormalised at every QR (every 0.1: the
 * group rings rebuilt 30 times). */
static void lyapunov_cases(void) {
    const struct {
        size_t n, k;
        double mu, sigma;
        int asym, always;
        double every;
    } cases[] = {{12, 8, 2.0, 0.5, 0, 0, 1.0}, {11, 6, 0.15, 0.1, 1, 1, 0.1}};
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++) {
        ds_params p = ds_params_default();
        p.n = cases[q].n;
        p.delay.mu = cases[q].mu;
        p.delay.sigma = cases[q].sigma;
        p.asymmetric_draws = cases[q].asym;
        p.initial_velocity = DS_VELOCITY_UNIT;
        const size_t k = cases[q].k;
        for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
            if (!ds__cpu_force_isa(isa))
                continue;
            double e0[8], e1[8], *s0 = NULL, *s1 = NULL;
            size_t g0 = 9, g1 = 0, l0 = 0, l1 = 1;
            char name[200];
            snprintf(name, sizeof name, "lyapunov n=%zu K=%zu delays %g +- %g%s [%s]", p.n, k,
                     p.delay.mu, p.delay.sigma, cases[q].asym ? " asymmetric" : "",
                     ds__cpu_isa_name(isa));
            const double ev = cases[q].every;
            const int al = cases[q].always;
            int ok = lyap_run(&p, k, ev, al, 0, e0, &s0, &l0, &g0) &&
                     lyap_run(&p, k, ev, al, 2, e1, &s1, &l1, &g1);
            ok = ok && g0 == 0 && g1 == k / DS__MULTI_COPIES && l0 == l1;
            ok = ok && memcmp(e0, e1, k * sizeof *e0) == 0 && memcmp(s0, s1, l0 * sizeof *s0) == 0;
            tu_check(ok, name, "groups %zu and %zu; exponents or copies differ", g0, g1);
            free(s0);
            free(s1);
        }
        ds__cpu_force_isa(-1);
    }
}

int main(void) {
    uint64_t rng = tu_seed();
    /* The paper's delays (2 +- 0.5 at dt = 0.01: all long); short and long mixed (m from 5 to
     * 60, the short ones zero-weighted at offset 0); 400 and 370 agents: 79,800 and 68,265
     * pairs, 2 chunks (ds__pairs_chunks_for: one per 32,768 pairs). */
    const cfg cases[] = {{50, 1, 1.5, 2.5, 1},
                         {61, 0, 0.05, 0.6, 1},
                         {9, 1, 0.1, 0.3, 1},
                         {400, 1, 0.2, 0.5, 2},
                         {370, 0, 0.1, 0.4, 2}};
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++)
        run_case(&cases[q], &rng);
    lyapunov_cases();
    return tu_finish();
}
