/*
 * swarm.c - the swarm object: its creation from checked parameters (the delays, the pair
 * stencils or a coupling's structures, coupling.h, the state and the history ring, the first
 * delayed sum), its release, its getters and its thread count. The step is step.c's, the
 * observables and the window observe.c's, the parameters params.c's, the memory estimate
 * budget.c's.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "coupling.h"
#include "switching.h"
#include "signal_speed.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct ds__tau_ctx tau_ctx;

static double tau_of(const void *vctx, size_t i, size_t j) {
    const tau_ctx *c = vctx;
    if (c->matrix)
        return c->matrix[i * c->p->n + j];
    if (c->p->asymmetric_draws == 2) /* one delay per receiver */
        return i == j ? 0.0 : ds_delay_dist_sample_receiver(&c->p->delay, c->p->delay_seed, i);
    if (c->p->asymmetric_draws)
        return ds_delay_dist_sample_directed(&c->p->delay, c->p->delay_seed, i, j);
    return ds_delay_dist_sample_pair(&c->p->delay, c->p->delay_seed, i, j);
}

/* tau_of along a row of links (ds__tau_row_fn): the drawn laws through ds__delay_row, the matrix
 * and the per-receiver draws (nothing to share along a row) link by link. */
static void tau_row_of(const void *vctx, size_t j, size_t i0, size_t n, int transposed,
                       double *out) {
    const tau_ctx *c = vctx;
    if (c->matrix || c->p->asymmetric_draws == 2) {
        for (size_t k = 0; k < n; k++)
            out[k] = transposed ? tau_of(c, j, i0 + k) : tau_of(c, i0 + k, j);
        return;
    }
    ds__delay_row(&c->p->delay, c->p->delay_seed, c->p->asymmetric_draws != 0, transposed, j, i0, n,
                  out);
}

void ds_swarm_free(ds_swarm *s) {
    if (!s)
        return;
    ds__lyap_free(s->lyap);
    ds__couplings_free(s);
    ds__pairs_release(&s->pairs);
    free(s->c_self);
    free(s->c_d);
    free(s->delay_matrix);
    free(s->delay_samples);
    free(s->hist);
    free(s->r);
    free(s->v);
    free(s->D);
    free(s->acc);
    free(s->rp);
    free(s->vp);
    free(s->Dp);
    free(s->dw);
    free(s);
}

/* One agent's past (every slot of its ring). */
static void fill_agent(ds_swarm *s, const ds_params *p, size_t i) {
    const size_t L = s->pairs.L, stride = 4 * L;
    double *h = s->hist + i * stride;
    for (size_t back = 0; back < L; back++) {
        /* Index -back lives in slot (-back) mod L. */
        size_t slot = (L - back % L) % L;
        double t = -(double)back * p->dt, xy[2];
        if (back == 0 || p->history == DS_HISTORY_CONSTANT) {
            xy[0] = s->r[2 * i];
            xy[1] = s->r[2 * i + 1];
        } else if (p->history == DS_HISTORY_LINEAR) {
            xy[0] = s->r[2 * i] + t * s->v[2 * i];
            xy[1] = s->r[2 * i + 1] + t * s->v[2 * i + 1];
        } else if (p->history == DS_HISTORY_ZERO) {
            xy[0] = xy[1] = 0.0;
        } else {
            p->history_fn(p->history_ctx, i, t, xy);
        }
        h[2 * slot] = h[2 * (slot + L)] = xy[0];
        h[2 * slot + 1] = h[2 * (slot + L) + 1] = xy[1];
    }
}

/* Every agent's past, on the run's threads (a ring of N x 4L doubles: 100 MB at N = 10^4, a
 * share of the set-up); a user's history function is called from one thread, in agent order. */
static void fill_history(ds_swarm *s, const ds_params *p) {
    const size_t n = s->n;
    const int nt = p->history == DS_HISTORY_CALLBACK ? 1 : (int)ds__chunks_team(n, p->threads);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
    for (size_t i = 0; i < n; i++)
        fill_agent(s, p, i);
}

/* The ring of n * 4L doubles (8 of slack: the AVX-512 kernel's masked loads span past the last
 * agent's ring; the masked lanes are never read, but a checker may count the whole vector) and
 * the per-agent state and scratch arrays. The ring's size is checked here too, so that no limit
 * (max_memory = SIZE_MAX) lets it wrap. */
static ds_status alloc_state(ds_swarm *s) {
    const size_t n = s->n, L = s->pairs.L;
    size_t ring;
    if (__builtin_mul_overflow(n, 4 * L, &ring) || ring > (SIZE_MAX - 64) / sizeof(double))
        return DS_ERR_TOO_BIG;
    /* Every slot is written (first touched) by fill_history on the run's threads, in huge pages
     * where the system gives them; the slack is zeroed here. */
    s->hist = ds__alloc_huge((n * 4 * L + 8) * sizeof *s->hist);
    if (s->hist)
        memset(s->hist + n * 4 * L, 0, 8 * sizeof *s->hist);
    s->r = malloc(n * 2 * sizeof *s->r);
    s->v = malloc(n * 2 * sizeof *s->v);
    s->D = malloc(n * 2 * sizeof *s->D);
    s->acc = malloc(n * 2 * sizeof *s->acc);
    s->rp = malloc(n * 2 * sizeof *s->rp);
    s->vp = malloc(n * 2 * sizeof *s->vp);
    s->Dp = malloc(n * 2 * sizeof *s->Dp);
    if (!s->hist || !s->r || !s->v || !s->D || !s->acc || !s->rp || !s->vp || !s->Dp)
        return DS_ERR_NOMEM;
    if (s->p.noise > 0.0 && !(s->dw = malloc(n * 2 * sizeof *s->dw)))
        return DS_ERR_NOMEM;
    return DS_OK;
}

/* Sample mean of the delays: one partial sum per row, then the rows added in order, so the bits
 * do not depend on threads. Symmetric delays need each unordered pair once, and ds__pairs_init
 * summed those rows while sampling; asymmetric ones come from the matrix. */
/* The mean delay over the links. Directed links: every row's sum from its row of delays
 * (tau_row_of, the same values as tau_of; the link from j to itself is 0, and r + 0 = r), on the
 * run's threads, each row summed in agent order as before (the diagonal adds +0, which changes no
 * sum of delays >= 0); the rows in order after. */
static double delay_mean(const tau_ctx *tc, size_t n, int symmetric, double *rowsum, int threads) {
    if (!symmetric) {
        const int nt = (int)ds__chunks_team(n, threads);
#pragma omp parallel num_threads(nt) if (nt > 1)
        {
            double *row = malloc(n * sizeof *row); /* NULL: the links one at a time */
#pragma omp for schedule(dynamic, 16)
            for (size_t j = 0; j < n; j++) {
                double r = 0.0;
                if (row) {
                    tau_row_of(tc, j, 0, n, 0, row);
                    for (size_t i = 0; i < n; i++)
                        r += i != j ? row[i] : 0.0;
                } else {
                    for (size_t i = 0; i < n; i++)
                        if (i != j)
                            r += tau_of(tc, i, j);
                }
                rowsum[j] = r;
            }
            free(row);
        }
    }
    double sum = 0.0;
    for (size_t j = 0; j < n; j++)
        sum += rowsum[j];
    return sum / (symmetric ? 0.5 * (double)n * (double)(n - 1) : (double)n * (double)(n - 1));
}

/* v_i(0) of a start drawn from the seed: a second draw of agent i's counter (component 1), so the
 * positions (component 0) do not depend on the choice. */
static void initial_velocity(const ds_params *p, size_t i, double v[2]) {
    v[0] = v[1] = 0.0;
    if (p->initial_velocity == DS_VELOCITY_REST)
        return;
    uint32_t ctr[4] = {(uint32_t)i, (uint32_t)((uint64_t)i >> 32), 1, 0};
    double u[2];
    ds__uniform2(p->seed, DS__TAG_INITIAL, ctr, u);
    if (p->initial_velocity == DS_VELOCITY_UNIT) {
        v[0] = cos(6.283185307179586 * u[0]);
        v[1] = sin(6.283185307179586 * u[0]);
    } else {
        v[0] = 2.0 * u[0] - 1.0;
        v[1] = 2.0 * u[1] - 1.0;
    }
}

/* r(0), v(0): the given initial state, or uniform in the box from the seed with the velocities
 * of p->initial_velocity (at rest by default). */
static void initial_state(ds_swarm *s, const ds_params *p) {
    for (size_t i = 0; i < s->n; i++) {
        if (p->initial) {
            s->r[2 * i] = p->initial[4 * i];
            s->r[2 * i + 1] = p->initial[4 * i + 1];
            s->v[2 * i] = p->initial[4 * i + 2];
            s->v[2 * i + 1] = p->initial[4 * i + 3];
        } else {
            uint32_t ctr[4] = {(uint32_t)i, (uint32_t)((uint64_t)i >> 32), 0, 0};
            double u[2];
            ds__uniform2(p->seed, DS__TAG_INITIAL, ctr, u);
            s->r[2 * i] = p->box * u[0];
            s->r[2 * i + 1] = p->box * u[1];
            initial_velocity(p, i, s->v + 2 * i);
        }
    }
}

/* The resolved copy of the parameters (no borrowed pointers kept) and the explicit matrix. */
static ds_status copy_params(ds_swarm *s, const ds_params *p) {
    const size_t n = p->n;
    s->p = *p;
    s->p.delay_matrix = NULL;
    s->p.graph_matrix = NULL;
    s->p.initial = NULL;
    s->p.history_fn = NULL;
    s->p.history_ctx = NULL;
    s->n = n;
    s->a_n = p->a / (double)n;
    s->a_self = p->a * (double)(n - 1) / (double)n;
    s->block_k = UINT64_MAX;
    s->p.delay.samples = NULL;
    if (p->delay.kind == DS_DELAY_EMPIRICAL) {
        /* The swarm's own copy of the measured delays; the resolved law points at it. */
        const size_t ns = p->delay.nsamples;
        if (!(s->delay_samples = malloc(ns * sizeof *s->delay_samples)))
            return DS_ERR_NOMEM;
        memcpy(s->delay_samples, p->delay.samples, ns * sizeof *s->delay_samples);
        s->p.delay.samples = s->delay_samples;
    }
    if (p->delay.kind != DS_DELAY_MATRIX)
        return DS_OK;
    s->delay_matrix = malloc(n * n * sizeof *s->delay_matrix);
    if (!s->delay_matrix)
        return DS_ERR_NOMEM;
    memcpy(s->delay_matrix, p->delay_matrix, n * n * sizeof *s->delay_matrix);
    for (size_t i = 0; i < n; i++)
        s->delay_matrix[i * n + i] = 0.0;
    s->p.delay_matrix = s->delay_matrix; /* resolved: the swarm's own copy */
    return DS_OK;
}

/* Every agent's coupling coefficients (struct ds_swarm): with a/N, a k_i / N and a / N, which
 * for the all-to-all graph (k_i = N - 1) are exactly a_self and a_n; with a/k_i, a and a / k_i,
 * or none at all for an agent without links. */
static ds_status coupling_init(ds_swarm *s) {
    const size_t n = s->n;
    const double a = s->p.a;
    s->c_self = malloc(n * sizeof *s->c_self);
    s->c_d = malloc(n * sizeof *s->c_d);
    if (!s->c_self || !s->c_d)
        return DS_ERR_NOMEM;
    for (size_t i = 0; i < n; i++) {
        double k = s->degree ? s->degree[i] : (double)(n - 1);
        if (s->p.normalize == DS_NORMALIZE_DEGREE) {
            s->c_self[i] = k > 0.0 ? a : 0.0;
            s->c_d[i] = k > 0.0 ? a / k : 0.0;
        } else {
            s->c_self[i] = a * k / (double)n;
            s->c_d[i] = s->a_n;
        }
    }
    s->uniform = 1; /* every agent the same coupling (the all-to-all graph, a regular one) */
    for (size_t i = 1; i < n; i++)
        s->uniform &= s->c_self[i] == s->c_self[0] && s->c_d[i] == s->c_d[0];
    return DS_OK;
}

/* The arguments of ds_swarm_create_split; NULL: one process. */
typedef struct {
    int rank, size;
    ds_split_fn fn;
    ds_split_gather_fn gather;
    void *ctx;
} split_req;

static ds_status create(const ds_params *p, const split_req *sr, ds_swarm **out) {
    ds_swarm *s = NULL;
    double *rowsum = NULL;
    if (!out)
        return DS_ERR_INVALID;
    *out = NULL;
    if (ds_params_check(p, NULL, 0) != DS_OK)
        return DS_ERR_INVALID;
    /* A model that is not split is refused before its set-up, which would hold only a share of
     * the stencils that its other sums read whole. */
    if (sr && sr->size > 1 && ds_params_split_field(p) != DS_PARAM_NONE)
        return DS_ERR_INVALID;
    size_t limit = ds_memory_limit(p->max_memory);
    size_t need = sr && sr->size > 1 ? ds_params_memory_estimate_split(p, sr->rank, sr->size)
                                     : ds_params_memory_estimate(p);
    if (need > limit || need == SIZE_MAX) /* SIZE_MAX: saturated, not a real size */
        return DS_ERR_TOO_BIG;
    ds_status st = DS_ERR_NOMEM;
    s = calloc(1, sizeof *s);
    rowsum = malloc(p->n * sizeof *rowsum);
    if (!s || !rowsum || (st = copy_params(s, p)) != DS_OK)
        goto cleanup;
    int symmetric = !ds__delays_asymmetric(p);
    s->tc = (tau_ctx){.p = &s->p, .matrix = s->delay_matrix, .of = tau_of};
    const tau_ctx *tc = &s->tc;
    const int regen = ds__regen_use(p); /* the resolved mode is the swarm's (pairs_regen.c) */
    /* A split creation's pass over the pairs (ds_swarm_create_split). */
    const ds__scan_split sc = {sr ? sr->rank : 0, sr ? sr->size : 1, sr ? sr->gather : NULL,
                               sr ? sr->ctx : NULL};
    s->p.stencils = regen ? DS_STENCILS_REGENERATE : DS_STENCILS_STORED;
    /* The all-to-all graph's stencils here; a graph's links, and every other coupling, from the
     * table (coupling.h). */
    if ((p->graph == DS_GRAPH_ALL &&
         ((st = regen ? ds__pairs_init_regen(&s->pairs, p->n, p->dt, symmetric, tau_of, tau_row_of,
                                             tc, rowsum, p->threads,
                                             sc.size > 1 && sc.gather ? &sc : NULL)
                      : ds__pairs_init_split(&s->pairs, p->n, p->dt, symmetric, tau_of, tau_row_of,
                                             tc, rowsum, p->threads,
                                             sc.size > 1 && sc.gather ? &sc : NULL)) != DS_OK ||
          (st = ds__pairs_partial_reserve(&s->pairs, p->threads)) != DS_OK)) ||
        (st = ds__couplings_create(s, p)) != DS_OK || (st = coupling_init(s)) != DS_OK ||
        (st = alloc_state(s)) != DS_OK)
        goto cleanup;
    if (p->graph == DS_GRAPH_ALL)
        s->delay_mean = delay_mean(tc, p->n, symmetric, rowsum, p->threads);
    initial_state(s, p);
    fill_history(s, p);
    /* A split swarm's first sum is split too (ds_swarm_create_split). */
    if (sr && (st = ds_swarm_set_split(s, sr->rank, sr->size, sr->fn, sr->ctx)) != DS_OK)
        goto cleanup;
    if (s->sig) { /* DS_ERR_RANGE: the start is already wider than the signal range */
        s->sig_links = ds__signal_links(s->sig);
        const size_t nl = s->sig_links ? s->sig_links : 1;
        if (!(s->sig_s = calloc(nl, sizeof *s->sig_s)) || /* zeros: the cold start reads none */
            !(s->sig_s2 = malloc(nl * sizeof *s->sig_s2))) {
            st = DS_ERR_NOMEM;
            goto cleanup;
        }
        if ((st = ds__signal_sum(s->sig, s->r, s->hist, 0, s->D, s->sig_s, s->sig_s, 1,
                                 p->threads)) != DS_OK)
            goto cleanup;
    } else if (!s->tv || !ds__tv_initial_sum(s->tv, &s->pairs, s->hist, s->D, p->threads)) {
        ds__swarm_initial_sum(s);
        if (s->pairs.split && (st = s->pairs.split->status) != DS_OK)
            goto cleanup;
    }
    if (p->window_t1 >= 0.0)
        ds__window_resolve(s, p->window_t1, p->window_t2);
    ds__window_update(s);
    *out = s;
    s = NULL;
cleanup:
    free(rowsum);
    ds_swarm_free(s);
    return st;
}

size_t ds_swarm_n(const ds_swarm *s) {
    return s->n;
}

double ds_swarm_time(const ds_swarm *s) {
    return (double)s->k * s->p.dt;
}

uint64_t ds_swarm_step_count(const ds_swarm *s) {
    return s->k;
}

const ds_params *ds_swarm_params(const ds_swarm *s) {
    return &s->p;
}

ds_stop_reason ds_swarm_stop_reason(const ds_swarm *s) {
    return s->stop;
}

void ds_swarm_positions(const ds_swarm *s, double *out) {
    memcpy(out, s->r, s->n * 2 * sizeof *out);
}

void ds_swarm_velocities(const ds_swarm *s, double *out) {
    memcpy(out, s->v, s->n * 2 * sizeof *out);
}

double ds_swarm_delay(const ds_swarm *s, size_t i, size_t j) {
    if (i == j || i >= s->n || j >= s->n)
        return 0.0;
    tau_ctx tc = {.p = &s->p, .matrix = s->delay_matrix, .of = tau_of};
    return tau_of(&tc, i, j);
}

double ds_swarm_delay_mean(const ds_swarm *s) {
    return s->delay_mean;
}

double ds_swarm_in_degree(const ds_swarm *s, size_t i) {
    if (!s || i >= s->n)
        return 0.0;
    return s->degree ? s->degree[i] : (double)(s->n - 1);
}

size_t ds_swarm_links(const ds_swarm *s) {
    if (!s)
        return 0;
    return s->degree ? s->nlinks : s->n * (s->n - 1);
}

ds_status ds_swarm_create(const ds_params *p, ds_swarm **out) {
    return create(p, NULL, out);
}

ds_status ds_swarm_create_cb(const ds_params *p, ds_cancel_fn cancel, void *ctx, ds_swarm **out) {
    /* The previous one restored: a creation inside a callback. */
    const ds__cancel before = ds__setup_cancel_set((ds__cancel){cancel, ctx});
    ds_status st = create(p, NULL, out);
    ds__setup_cancel_set(before);
    return st;
}

ds_status ds_swarm_create_split(const ds_params *p, int rank, int size, ds_split_fn fn,
                                ds_split_gather_fn gather, void *ctx, ds_swarm **out) {
    const split_req sr = {rank, size, fn, gather, ctx};
    if (!out)
        return DS_ERR_INVALID;
    *out = NULL;
    if (size < 1 || rank < 0 || rank >= size || (size > 1 && !fn))
        return DS_ERR_INVALID;
    return create(p, &sr, out);
}

ds_status ds_swarm_set_threads(ds_swarm *s, int threads) {
    if (!s || threads < 0 || threads > DS_MAX_THREADS)
        return DS_ERR_INVALID;
    /* Regenerated stencils' buffers, a streamed fold's. */
    ds_status st = ds__pairs_regen_reserve(&s->pairs, threads);
    if (st == DS_OK)
        st = ds__pairs_partial_reserve(&s->pairs, threads);
    if (st == DS_OK)
        s->p.threads = threads;
    return st;
}
