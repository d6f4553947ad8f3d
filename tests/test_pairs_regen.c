/*
 * test_pairs_regen.c - regenerated stencils (pairs_regen.c, ds_params.stencils) against stored
 * ones, bit for bit: the short-pair lists and the block sums of ds__pairs on random delays of
 * every size class (symmetric and asymmetric, tau < dt included), with a chunk's rows split in
 * sub-ranges of 1, 2, 3 and 7 rows, 1 and 2 threads and every instruction-set path; then whole
 * runs through the public API (final state compared with memcmp) for symmetric, asymmetric and
 * per-receiver draws at small odd N and several chunks, a checkpoint written and continued in
 * regenerate mode, the automatic choice under --max-memory and the refusals.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    size_t n;
    int symmetric;
    double dt, short_fraction;
} pcase;

static const pcase cases[] = {
    {2, 1, 0.01, 0.0},    {3, 1, 0.01, 0.5},    {5, 0, 0.01, 0.3},
    {17, 1, 0.05, 0.1},   {64, 0, 0.02, 0.05},  {129, 1, 0.01, 0.02},
    {401, 1, 0.01, 0.01}, {523, 0, 0.03, 0.01}, {40, 1, 0.01, 1.0},
};

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const double *m = ((const double *const *)ctx)[0];
    size_t n = (size_t)((const double *const *)ctx)[1][0];
    return m[i * n + j];
}

/* tau_matrix along a row (ds__tau_row_fn), the other way the regeneration reads delays. */
static void tau_matrix_row(const void *ctx, size_t j, size_t i0, size_t n, int transposed,
                           double *out) {
    for (size_t k = 0; k < n; k++)
        out[k] = transposed ? tau_matrix(ctx, j, i0 + k) : tau_matrix(ctx, i0 + k, j);
}

static int same_shorts(const ds__pairs *a, const ds__pairs *b) {
    const size_t ns = a->nshort, nz = a->nzero;
    return a->nshort == b->nshort && a->nzero == b->nzero && a->L == b->L &&
           a->nchunks == b->nchunks &&
           !memcmp(a->short_start, b->short_start, (a->n + 1) * sizeof *a->short_start) &&
           (!ns || (!memcmp(a->short_src, b->short_src, ns * sizeof *a->short_src) &&
                    !memcmp(a->short_off, b->short_off, ns * sizeof *a->short_off) &&
                    !memcmp(a->short_w, b->short_w, 3 * ns * sizeof *a->short_w))) &&
           (!nz || (!memcmp(a->zero_recv, b->zero_recv, nz * sizeof *a->zero_recv) &&
                    !memcmp(a->zero_src, b->zero_src, nz * sizeof *a->zero_src) &&
                    !memcmp(a->zero_w, b->zero_w, nz * sizeof *a->zero_w)));
}

static void pairs_case(const pcase *c, uint64_t *rng) {
    const size_t n = c->n;
    double *tau = calloc(n * n, sizeof *tau), nd = (double)n;
    const double *ctx[2] = {tau, &nd};
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            for (int dir = 0; dir < (c->symmetric ? 1 : 2); dir++) {
                double u = tu_uniform(rng);
                double t = u < c->short_fraction ? DS__BLOCK * c->dt * tu_uniform(rng)
                                                 : 3.0 * tu_uniform(rng);
                if (dir == 0)
                    tau[i * n + j] = tau[j * n + i] = t;
                else
                    tau[j * n + i] = t;
            }
    ds__pairs st, rg;
    double *rs_a = malloc(n * sizeof *rs_a), *rs_b = malloc(n * sizeof *rs_b);
    ds_status e1 = ds__pairs_init(&st, n, c->dt, c->symmetric, tau_matrix, ctx, rs_a);
    char name[160];
    snprintf(name, sizeof name, "n=%zu %s", n, c->symmetric ? "symmetric" : "asymmetric");
    if (!tu_check(e1 == DS_OK, name, "stored init failed"))
        return;
    const size_t L = st.L;
    double *hist = malloc((n * 4 * L + 8) * sizeof *hist);
    for (size_t q = 0; q < n * 4 * L + 8; q++)
        hist[q] = 2.0 * tu_uniform(rng) - 1.0;
    double *want = malloc(st.npad * 2 * DS__BLOCK * sizeof *want);
    const size_t rows_list[] = {0, 1, 2, 3, 7};
    for (size_t r = 0; r < sizeof rows_list / sizeof rows_list[0]; r++) {
        ds__pairs_regen_force_rows(rows_list[r]);
        /* One thread's buffer at first, the second one reserved as ds_swarm_set_threads does. */
        /* The delays pair by pair, and (every other case) along rows. */
        ds__tau_row_fn *row = r % 2 ? tau_matrix_row : NULL;
        ds_status e2 =
            ds__pairs_init_regen(&rg, n, c->dt, c->symmetric, tau_matrix, row, ctx, rs_b, 1, NULL);
        char sub[200];
        snprintf(sub, sizeof sub, "%s, %zu rows per sub-range, %s", name, rows_list[r],
                 row ? "rows of delays" : "delay by delay");
        if (!tu_check(e2 == DS_OK, sub, "regenerate init failed"))
            continue;
        int b1 = ds__pairs_regen_buffers(&rg);
        ds_status e3 = ds__pairs_regen_reserve(&rg, 2);
        int nbuf = rg.nchunks > 1 ? 2 : 1;
        tu_check(b1 == 1 && e3 == DS_OK && ds__pairs_regen_buffers(&rg) == nbuf, sub,
                 "buffers %d, then %d (want %d)", b1, ds__pairs_regen_buffers(&rg), nbuf);
        tu_check(!rg.s && !rg.s_t && same_shorts(&st, &rg) && !memcmp(rs_a, rs_b, n * 8), sub,
                 "short lists, ring or row sums differ");
        int ok = 1;
        for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
            if (!ds__cpu_force_isa(isa))
                continue;
            for (size_t k = 0; k < 3; k++) {
                const size_t head = (size_t)(7 * k + 1) % L;
                ds__pairs_long(&st, hist, head, 1);
                memcpy(want, st.block, n * 2 * DS__BLOCK * sizeof *want);
                for (int th = 1; th <= 2; th++) {
                    ds__pairs_long(&rg, hist, head, th);
                    ok &= !memcmp(want, rg.block, n * 2 * DS__BLOCK * sizeof *want);
                }
            }
        }
        ds__cpu_force_isa(-1);
        tu_check(ok, sub,
                 "block sums differ from the stored stencils' (some path or thread count)");
        ds__pairs_release(&rg);
    }
    ds__pairs_regen_force_rows(0);
    ds__pairs_release(&st);
    free(want);
    free(hist);
    free(rs_a);
    free(rs_b);
    free(tau);
}

/* ---------------------------------------------------------------- whole runs */

static ds_params run_params(size_t n, int draws, double sigma, double mu) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.mu = mu;
    p.delay.sigma = sigma;
    p.asymmetric_draws = draws;
    p.delay_seed = 7;
    p.initial_velocity = DS_VELOCITY_UNIT;
    return p;
}

/* Final positions and velocities after t_end (NULL on failure), 4n doubles. */
static double *final_state(ds_params p, double t_end) {
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return NULL;
    double *out = malloc(4 * p.n * sizeof *out);
    ds_stop_reason why;
    if (ds_swarm_integrate(s, t_end, NULL, NULL, &why) != DS_OK) {
        free(out);
        out = NULL;
    } else {
        ds_swarm_positions(s, out);
        ds_swarm_velocities(s, out + 2 * p.n);
    }
    ds_swarm_free(s);
    return out;
}

static void run_case(size_t n, int draws, double sigma, double mu, int threads, size_t rows) {
    char name[200];
    snprintf(name, sizeof name, "run n=%zu draws=%d sigma=%g mu=%g threads=%d rows=%zu", n, draws,
             sigma, mu, threads, rows);
    ds_params p = run_params(n, draws, sigma, mu);
    p.threads = threads;
    p.stencils = DS_STENCILS_STORED;
    double *a = final_state(p, 1.0);
    ds__pairs_regen_force_rows(rows);
    p.stencils = DS_STENCILS_REGENERATE;
    double *b = final_state(p, 1.0);
    ds__pairs_regen_force_rows(0);
    tu_check(a && b && !memcmp(a, b, 4 * n * sizeof *a), name, "final states differ");
    free(a);
    free(b);
}

/* Stored run to 2.0 against a regenerated one saved at 0.73 (mid-block) and continued. */
static void checkpoint_case(size_t n, int draws) {
    char name[120], path[600];
    snprintf(name, sizeof name, "checkpoint in regenerate mode n=%zu draws=%d", n, draws);
    snprintf(path, sizeof path, "%s/regen_%zu_%d.ckpt", tu_tmpdir(), n, draws);
    ds_params p = run_params(n, draws, 0.4, 0.5);
    p.window_t1 = 1.0;
    p.window_t2 = 2.0;
    p.stencils = DS_STENCILS_STORED;
    double *want = final_state(p, 2.0);
    p.stencils = DS_STENCILS_REGENERATE;
    ds__pairs_regen_force_rows(2);
    ds_swarm *s = NULL, *t = NULL;
    ds_stop_reason why;
    int ok = ds_swarm_create(&p, &s) == DS_OK &&
             ds_swarm_integrate(s, 0.73, NULL, NULL, &why) == DS_OK &&
             ds_swarm_checkpoint_save(s, path) == DS_OK;
    char msg[200] = "";
    ok = ok && ds_swarm_checkpoint_read_stencils(path, 0, DS_STENCILS_REGENERATE, &t, msg,
                                                 sizeof msg) == DS_OK;
    ok = ok && ds_swarm_params(t)->stencils == DS_STENCILS_REGENERATE &&
         ds_swarm_integrate(t, 2.0, NULL, NULL, &why) == DS_OK;
    double *got = malloc(4 * n * sizeof *got);
    if (ok) {
        ds_swarm_positions(t, got);
        ds_swarm_velocities(t, got + 2 * n);
    }
    ds__pairs_regen_force_rows(0);
    tu_check(ok && want && !memcmp(want, got, 4 * n * sizeof *got), name,
             "the continued run differs from the uninterrupted stored one (%s)", msg);
    ds_swarm_free(s);
    ds_swarm_free(t);
    free(want);
    free(got);
}

static void auto_case(void) {
    /* A fixed delay: every stencil the same, cheap to regenerate. */
    ds_params p = run_params(3000, 0, 0.0, 2.0);
    p.stencils = DS_STENCILS_STORED;
    size_t stored = ds_params_memory_estimate(&p);
    p.stencils = DS_STENCILS_REGENERATE;
    size_t regen = ds_params_memory_estimate(&p);
    tu_check(regen < stored && stored - regen > 3000 * 2999 / 2 * 8 / 2, "estimate",
             "regenerate %zu bytes, stored %zu", regen, stored);
    p.stencils = DS_STENCILS_AUTO;
    p.max_memory = stored - 1;
    tu_check(ds_params_memory_estimate(&p) == regen, "auto below the stored estimate",
             "estimate %zu", ds_params_memory_estimate(&p));
    ds_swarm *s = NULL;
    tu_check(ds_swarm_create(&p, &s) == DS_OK &&
                 ds_swarm_params(s)->stencils == DS_STENCILS_REGENERATE,
             "auto regenerates when stored stencils exceed max_memory", "mode %d",
             s ? (int)ds_swarm_params(s)->stencils : -1);
    ds_swarm_free(s);
    s = NULL;
    p.max_memory = 0;
    tu_check(ds_swarm_create(&p, &s) == DS_OK && ds_swarm_params(s)->stencils == DS_STENCILS_STORED,
             "auto stores when they fit", "mode %d", s ? (int)ds_swarm_params(s)->stencils : -1);
    ds_swarm_free(s);
    p.stencils = DS_STENCILS_STORED;
    p.max_memory = stored - 1;
    s = NULL;
    tu_check(ds_swarm_create(&p, &s) == DS_ERR_TOO_BIG, "stored beyond max_memory is refused",
             "created");
    ds_swarm_free(s);
}

static void refusals(void) {
    ds_params p = run_params(20, 0, 0.5, 2.0);
    p.stencils = DS_STENCILS_REGENERATE;
    ds_param_id id = DS_PARAM_NONE;
    p.graph = DS_GRAPH_ER;
    tu_check(ds_params_check_field(&p, &id, NULL, 0) == DS_ERR_INVALID && id == DS_PARAM_STENCILS,
             "regenerate with a graph refused", "id %d", (int)id);
    p.graph = DS_GRAPH_ALL;
    p.switch_rate = 0.5;
    tu_check(ds_params_check_field(&p, &id, NULL, 0) == DS_ERR_INVALID && id == DS_PARAM_STENCILS,
             "regenerate with switching refused", "id %d", (int)id);
    p.switch_rate = 0.0;
    p.stencils = (ds_stencils)3;
    tu_check(ds_params_check_field(&p, &id, NULL, 0) == DS_ERR_INVALID && id == DS_PARAM_STENCILS,
             "unknown mode refused", "id %d", (int)id);
    p.stencils = DS_STENCILS_AUTO;
    p.graph = DS_GRAPH_ER;
    tu_check(ds_params_check_field(&p, &id, NULL, 0) == DS_OK, "auto with a graph accepted",
             "refused");
    tu_check(!strcmp(ds_stencils_name(DS_STENCILS_REGENERATE), "regenerate") &&
                 !strcmp(ds_param_name(DS_PARAM_STENCILS), "stencils"),
             "names", "wrong names");
}

/* The buffers per thread (ds__pairs_regen_bytes, which the memory estimate adds): one direction
 * of n + (rows) (n - 1) + 80 stencils and n + 1 row starts, with 8 MB of stencils where that holds
 * 128 rows or more, else 128 rows within 2^24 stencils (128 MB). */
static void sizing_case(void) {
    const struct {
        size_t n, rows;
    } want[] = {{1000, 1049}, {8193, 128}, {100000, 128}, {1000000, 16}};
    int ok = 1;
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        const size_t n = want[k].n, all = n * (n - 1) / 2;
        size_t st = want[k].rows * (n - 1) < all ? want[k].rows * (n - 1) : all;
        double per = (double)(n + st + 80) * 8.0 + (double)(n + 1) * 8.0;
        double got = ds__pairs_regen_bytes(n, 1, 1);
        if (got != per) {
            ok = 0;
            printf("  N = %zu: %.0f bytes per thread, want %.0f\n", n, got, per);
        }
    }
    tu_check(ok, "sub-range sizing: 8 MB, or 128 rows within 128 MB per thread", "see above");
}

int main(void) {
    uint64_t rng = tu_seed();
    sizing_case();
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        pairs_case(&cases[c], &rng);
    /* Small odd N, several chunks (N = 401: 4), short delays (mu 0.5: tau < 16 dt and < dt
     * among them), asymmetric and per-receiver draws, 1 and 2 threads, sub-ranges of 3 rows. */
    const size_t ns[] = {2, 3, 7, 64, 401};
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++)
        for (int draws = 0; draws <= 2; draws++)
            for (int th = 1; th <= 2; th++) {
                run_case(ns[k], draws, 0.5, 2.0, th, ns[k] > 100 ? 3 : 0);
                if (ns[k] <= 64)
                    run_case(ns[k], draws, 0.4, 0.3, th, 1);
            }
    checkpoint_case(9, 0);
    checkpoint_case(401, 1);
    auto_case();
    refusals();
    return tu_finish();
}
