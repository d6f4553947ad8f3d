/*
 * links.c - the delayed sum over the present links of a communication graph (graph.h).
 *
 * The all-to-all kernel (pairs.c) visits every pair {j < i} once per time block; here only the
 * pairs with a link are listed, per row j with their receivers ascending, and each direction's
 * three Lagrange weights are multiplied by its link weight A_ij once, at create time. The block's
 * 16 steps are the vector lanes as in pairs.c (one entry reads 2B + 4 consecutive doubles of
 * each end's ring, no gather), receivers are walked in column tiles of 128 (a per-row cursor
 * finds each tile's entries), rows are grouped in chunks fixed by the graph alone and reduced in
 * chunk order. Per output the operations are those of the all-to-all kernel without the absent
 * pairs' terms, in the same order and with the same explicit fused multiply-adds, so:
 * - the complete graph with unit weights gives the all-to-all bits (w * 1 = w, same chunks);
 * - an absent pair changes nothing (the all-to-all kernel's fma(0, h, s) = s for finite h);
 * - every instruction-set path gives the same bits: one C body, compiled for the baseline and
 *   with target attributes for AVX2+FMA and AVX-512F, where gcc vectorises C's fma() (correctly
 *   rounded everywhere) over the block's lanes; any thread count gives the same bits.
 * Links with short delays (m < B) go to the short and zero lists of the ds__pairs, which the
 * driver sums step by step exactly as for the all-to-all graph.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "graph.h"
#include "coupling.h"
#include "swarm_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { BW = 2 * DS__BLOCK, TILE = 128 };

static size_t pad8(size_t n) {
    return (n + 7) & ~(size_t)7;
}

static void *alloc64(size_t bytes) {
    return aligned_alloc(64, (bytes + 63) & ~(size_t)63);
}

void ds__links_release(ds__links *lk) {
    if (!lk)
        return;
    free(lk->row_start);
    free(lk->recv);
    free(lk->o2);
    free(lk->o2t);
    free(lk->w);
    free(lk->wt);
    free(lk->cursor);
    memset(lk, 0, sizeof *lk);
}

double ds__links_bytes(size_t n, double links, int symmetric) {
    double pairs = symmetric ? 0.5 * links : links;
    double entry = symmetric ? 36.0 : 68.0; /* recv, offsets, weights */
    /* While creating: the graph's in-lists (12 bytes per link), their transpose when directed,
     * and the pair records (40 bytes). */
    double init = 12.0 * links * (symmetric ? 1.0 : 2.0) + 40.0 * pairs;
    return pairs * entry + init + 3.0 * 8.0 * (double)n;
}

/* ---------------------------------------------------------------- the pairs with a link */

/* One pair {j < i} of row j: s = tau_ij / dt (i hears j) with weight a = A_ij, st = tau_ji / dt
 * with at = A_ji; a weight 0 marks an absent direction. */
typedef struct {
    uint32_t i;
    double s, st, a, at;
} pair_rec;

/* Out-lists (the transpose: j's receivers i with A_ij), for a directed graph. */
static ds_status transpose(const ds__graph *g, ds__graph *t) {
    const size_t n = g->n, m = g->start[n];
    t->n = n;
    t->start = calloc(n + 1, sizeof *t->start);
    t->src = malloc((m ? m : 1) * sizeof *t->src);
    t->w = malloc((m ? m : 1) * sizeof *t->w);
    size_t *fill = malloc(n * sizeof *fill);
    ds_status st = DS_ERR_NOMEM;
    if (t->start && t->src && t->w && fill) {
        for (size_t e = 0; e < m; e++)
            t->start[g->src[e] + 1]++;
        for (size_t j = 0; j < n; j++)
            t->start[j + 1] += t->start[j];
        memcpy(fill, t->start, n * sizeof *fill);
        for (size_t i = 0; i < n; i++) /* receivers ascending: each out-list sorted */
            for (size_t e = g->start[i]; e < g->start[i + 1]; e++) {
                t->src[fill[g->src[e]]] = (uint32_t)i;
                t->w[fill[g->src[e]]++] = g->w[e];
            }
        st = DS_OK;
    }
    free(fill);
    return st;
}

/* Row j's pairs: the merge of in(j) (sources i > j: A_ji) and out(j) (receivers i > j: A_ij).
 * With rec NULL only counts. Returns the number of pairs. */
static size_t merge_row(const ds__graph *in, const ds__graph *out, size_t j, pair_rec *rec) {
    size_t a = in->start[j], ae = in->start[j + 1], b = out->start[j], be = out->start[j + 1];
    while (a < ae && in->src[a] <= j)
        a++;
    while (b < be && out->src[b] <= j)
        b++;
    size_t c = 0;
    while (a < ae || b < be) {
        uint32_t ia = a < ae ? in->src[a] : UINT32_MAX, ib = b < be ? out->src[b] : UINT32_MAX;
        uint32_t i = ia < ib ? ia : ib;
        if (rec) {
            rec[c].i = i;
            rec[c].at = i == ia ? in->w[a] : 0.0;
            rec[c].a = i == ib ? out->w[b] : 0.0;
        }
        a += i == ia;
        b += i == ib;
        c++;
    }
    return c;
}

typedef struct {
    size_t npairs, n;
    size_t *row_start; /* n + 1 */
    pair_rec *rec;
} pair_list;

/* Every pair with a link, its delays sampled (rows in parallel: a sample costs far more than a
 * pair-step), their largest stencil in *smax; the delay sum over present directed links in
 * *mean (then divided). Returns DS_ERR_INVALID for a NaN or negative delay. */
static ds_status list_pairs(const ds__graph *g, double dt, int symmetric,
                            double (*tau)(const void *, size_t, size_t), const void *ctx,
                            pair_list *pl, double *smax_out, double *mean) {
    const size_t n = g->n;
    ds__graph tr = {0};
    const ds__graph *out = g;
    double *rowsum = NULL, smax = 0.0;
    ds_status st = DS_ERR_NOMEM;
    if (!g->symmetric) {
        if ((st = transpose(g, &tr)) != DS_OK)
            goto cleanup;
        out = &tr;
        st = DS_ERR_NOMEM;
    }
    pl->n = n;
    pl->row_start = malloc((n + 1) * sizeof *pl->row_start);
    rowsum = malloc(n * sizeof *rowsum);
    if (!pl->row_start || !rowsum)
        goto cleanup;
    pl->row_start[0] = 0;
    for (size_t j = 0; j < n; j++)
        pl->row_start[j + 1] = pl->row_start[j] + merge_row(g, out, j, NULL);
    pl->npairs = pl->row_start[n];
    if (!(pl->rec = malloc((pl->npairs ? pl->npairs : 1) * sizeof *pl->rec)))
        goto cleanup;
    int bad = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(max : smax) reduction(| : bad)
    for (size_t j = 0; j < n; j++) {
        pair_rec *r = pl->rec + pl->row_start[j];
        size_t c = merge_row(g, out, j, r);
        double sum = 0.0;
        for (size_t q = 0; q < c; q++) {
            double t = r[q].a > 0.0 || symmetric ? tau(ctx, r[q].i, j) : 0.0;
            double tt = symmetric ? t : r[q].at > 0.0 ? tau(ctx, j, r[q].i) : 0.0;
            r[q].s = t / dt;
            r[q].st = tt / dt;
            sum += (r[q].a > 0.0 ? t : 0.0) + (r[q].at > 0.0 ? tt : 0.0);
            smax = r[q].s > smax ? r[q].s : smax;
            smax = r[q].st > smax ? r[q].st : smax;
            bad |= !(r[q].s >= 0.0) || !(r[q].st >= 0.0);
        }
        rowsum[j] = sum;
    }
    double total = 0.0;
    for (size_t j = 0; j < n; j++)
        total += rowsum[j];
    *mean = total / (double)g->start[n]; /* NaN without links */
    *smax_out = smax;
    st = bad ? DS_ERR_INVALID : DS_OK;
cleanup:
    free(rowsum);
    ds__graph_release(&tr);
    return st;
}

/* ---------------------------------------------------------------- the kernel's lists */

/* Weights (A times Lagrange) and doubled offset of one direction in the block list; zeros at
 * offset 0 (inside the ring) for an absent or short one, as pairs.c's decode_long. */
static void long_weights(double s, double a, int32_t lm2, double w[3], int64_t *o2) {
    int32_t m = (int32_t)s;
    w[0] = w[1] = w[2] = 0.0;
    *o2 = 0;
    if (!(a > 0.0) || m < DS__BLOCK)
        return;
    ds__lagrange3(s - (double)m, w);
    for (int q = 0; q < 3; q++)
        w[q] *= a;
    *o2 = 2 * (int64_t)(lm2 - m);
}

static int is_long(double s, double a) {
    return a > 0.0 && (int32_t)s >= DS__BLOCK;
}

static ds_status build_entries(ds__links *lk, const pair_list *pl, size_t n, int32_t lm2,
                               int shared) {
    size_t ne = 0;
    for (size_t q = 0; q < pl->npairs; q++)
        ne += is_long(pl->rec[q].s, pl->rec[q].a) || is_long(pl->rec[q].st, pl->rec[q].at);
    size_t ns = ne ? ne : 1;
    lk->nent = ne;
    lk->row_start = malloc((n + 1) * sizeof *lk->row_start);
    lk->cursor = malloc(n * sizeof *lk->cursor);
    lk->recv = malloc(ns * sizeof *lk->recv);
    lk->o2 = malloc(ns * sizeof *lk->o2);
    lk->w = malloc(3 * ns * sizeof *lk->w);
    if (!shared) {
        lk->o2t = malloc(ns * sizeof *lk->o2t);
        lk->wt = malloc(3 * ns * sizeof *lk->wt);
    }
    if (!lk->row_start || !lk->cursor || !lk->recv || !lk->o2 || !lk->w ||
        (!shared && (!lk->o2t || !lk->wt)))
        return DS_ERR_NOMEM;
    size_t e = 0;
    for (size_t j = 0; j < n; j++) {
        lk->row_start[j] = e;
        for (size_t q = pl->row_start[j]; q < pl->row_start[j + 1]; q++) {
            const pair_rec *r = pl->rec + q;
            if (!is_long(r->s, r->a) && !is_long(r->st, r->at))
                continue;
            lk->recv[e] = r->i;
            long_weights(r->s, r->a, lm2, lk->w + 3 * e, lk->o2 + e);
            if (!shared)
                long_weights(r->st, r->at, lm2, lk->wt + 3 * e, lk->o2t + e);
            e++;
        }
    }
    lk->row_start[n] = e;
    return DS_OK;
}

/* The short directed links (m < B) by receiver, sources ascending (pairs.c's pass over the
 * pairs with a link, weights times A). */
static void short_pass(const void *ctx, ds__short_sink *sink) {
    const pair_list *pl = ctx;
    for (size_t j = 0; j < pl->n; j++)
        for (size_t q = pl->row_start[j]; q < pl->row_start[j + 1]; q++) {
            const pair_rec *r = pl->rec + q;
            if (r->a > 0.0 && (int32_t)r->s < DS__BLOCK)
                ds__short_add(sink, r->i, j, r->s, r->a);
            if (r->at > 0.0 && (int32_t)r->st < DS__BLOCK)
                ds__short_add(sink, j, r->i, r->st, r->at);
        }
}

/* The block buffers and the chunks of rows, at equal shares of the pairs with a link. */
static ds_status build_chunks(ds__pairs *pp, const pair_list *pl) {
    const size_t n = pp->n;
    /* The all-to-all rule applied to the pairs with a link: the complete graph gets the
     * all-to-all chunks, hence its bits (tests/test_graph.c checks that with several chunks). */
    pp->nchunks = ds__pairs_chunks_for(pl->npairs, pp->npad);
    pp->chunk_row = malloc((pp->nchunks + 1) * sizeof *pp->chunk_row);
    pp->block = alloc64(pp->npad * BW * sizeof *pp->block);
    pp->lanes = alloc64(n * BW * sizeof *pp->lanes);
    if (pp->nchunks > 1)
        pp->partial = alloc64(pp->nchunks * pp->npad * BW * sizeof *pp->partial);
    if (!pp->chunk_row || !pp->block || !pp->lanes || (pp->nchunks > 1 && !pp->partial))
        return DS_ERR_NOMEM;
    pp->chunk_row[0] = 0;
    size_t row = 0;
    for (size_t c = 1; c < pp->nchunks; c++) {
        size_t target = pl->npairs * c / pp->nchunks;
        while (row < n && pl->row_start[row] < target)
            row++;
        pp->chunk_row[c] = row;
    }
    pp->chunk_row[pp->nchunks] = n;
    return DS_OK;
}

ds_status ds__links_init(ds__pairs *pp, ds__links *lk, const ds__graph *g, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                         double *delay_mean) {
    const size_t n = g->n;
    memset(pp, 0, sizeof *pp);
    memset(lk, 0, sizeof *lk);
    if (n < 2 || n > UINT32_MAX || !(dt > 0.0))
        return DS_ERR_INVALID;
    pp->n = n;
    pp->npad = pad8(n);
    lk->nlinks = g->start[n];
    pair_list pl = {0};
    double smax = 0.0;
    ds_status st = list_pairs(g, dt, symmetric, tau, ctx, &pl, &smax, delay_mean);
    /* As in ds__pairs_init: every stencil converts to int32. */
    if (st == DS_OK && !(smax <= (double)(INT32_MAX - 4 - DS__BLOCK)))
        st = DS_ERR_INVALID;
    if (st == DS_OK) {
        pp->L = (size_t)(int32_t)smax + 3 + DS__BLOCK;
        pp->npairs = pl.npairs;
        const int32_t lm2 = (int32_t)pp->L - 2;
        if ((st = build_entries(lk, &pl, n, lm2, symmetric && g->symmetric)) == DS_OK &&
            (st = ds__short_build(pp, short_pass, &pl)) == DS_OK)
            st = build_chunks(pp, &pl);
    }
    free(pl.row_start);
    free(pl.rec);
    if (st != DS_OK) {
        ds__pairs_release(pp);
        ds__links_release(lk);
    }
    return st;
}

/* ---------------------------------------------------------------- the kernel */

/* The B steps of one direction: out[v] = fma(w2, h[v + 4], fma(w1, h[v + 2], fma(w0, h[v],
 * out[v]))), pairs.c's block_terms. */
static inline __attribute__((always_inline)) void
terms(const double *restrict h, const double *restrict w, double *restrict out) {
    const double w0 = w[0], w1 = w[1], w2 = w[2];
    for (int v = 0; v < BW; v++)
        out[v] = fma(w2, h[v + 4], fma(w1, h[v + 2], fma(w0, h[v], out[v])));
}

/* Row j's entries with receivers below c1, from its cursor on: j -> i into the receivers' sums,
 * i -> j into rs. shared: both directions use o2 and w. */
static inline __attribute__((always_inline)) size_t row_tile(const ds__links *lk, const double *hh,
                                                             size_t stride, size_t j, size_t e,
                                                             size_t end, size_t c1, double *acc,
                                                             double *rs, const int shared) {
    const double *hj = hh + j * stride;
    for (; e < end && lk->recv[e] < c1; e++) {
        const size_t i = lk->recv[e];
        if (e + 4 < end) {
            /* The window (2B + 4 doubles) and block sum of the receiver 4 entries ahead come
             * from L2 at best: ask for them early, as pairs_simd.h does. Never changes bits. */
            const size_t ia = lk->recv[e + 4];
            const double *pf = hh + ia * stride + (shared ? lk->o2[e + 4] : lk->o2t[e + 4]);
            for (int l = 0; l < BW + 4; l += 8)
                __builtin_prefetch(pf + l);
            __builtin_prefetch(pf + BW + 3);
            for (int l = 0; l < BW; l += 8)
                __builtin_prefetch(acc + BW * ia + l, 1);
        }
        terms(hj + lk->o2[e], lk->w + 3 * e, acc + BW * i);
        if (shared)
            terms(hh + i * stride + lk->o2[e], lk->w + 3 * e, rs);
        else
            terms(hh + i * stride + lk->o2t[e], lk->wt + 3 * e, rs);
    }
    return e;
}

/* One chunk of rows [r0, r1) into acc (npad * 2B, zeroed here), as pairs.c's rows kernels. */
static inline __attribute__((always_inline)) void rows_body(const ds__pairs *pp,
                                                            const ds__links *lk, const double *hist,
                                                            size_t head0, size_t r0, size_t r1,
                                                            double *acc) {
    const size_t n = pp->n, stride = 4 * pp->L;
    const double *hh = hist + 2 * head0;
    memset(acc, 0, pp->npad * BW * sizeof *acc);
    double *lanes = pp->lanes + BW * r0;
    memset(lanes, 0, (r1 - r0) * BW * sizeof *lanes);
    size_t *cur = lk->cursor;
    for (size_t j = r0; j < r1; j++)
        cur[j] = lk->row_start[j];
    for (size_t c0 = r0 + 1; c0 < n; c0 += TILE) {
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;
        for (size_t j = r0; j < r1 && j + 1 < c1; j++) {
            const size_t e = cur[j], end = lk->row_start[j + 1];
            if (e == end || lk->recv[e] >= c1)
                continue;
            double rs[BW];
            memcpy(rs, lanes + BW * (j - r0), sizeof rs);
            if (lk->wt)
                cur[j] = row_tile(lk, hh, stride, j, e, end, c1, acc, rs, 0);
            else
                cur[j] = row_tile(lk, hh, stride, j, e, end, c1, acc, rs, 1);
            memcpy(lanes + BW * (j - r0), rs, sizeof rs);
        }
    }
    /* Row j's own sum goes in after every row j' < j of the chunk has added to receiver j. */
    for (size_t j = r0; j < r1; j++)
        for (int v = 0; v < BW; v++)
            acc[BW * j + v] += lanes[BW * (j - r0) + v];
}

typedef void links_fn(const ds__pairs *, const ds__links *, const double *, size_t, size_t, size_t,
                      double *);

static void rows_portable(const ds__pairs *pp, const ds__links *lk, const double *hist,
                          size_t head0, size_t r0, size_t r1, double *acc) {
    rows_body(pp, lk, hist, head0, r0, r1, acc);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2,fma"))) static void rows_avx2(const ds__pairs *pp, const ds__links *lk,
                                                          const double *hist, size_t head0,
                                                          size_t r0, size_t r1, double *acc) {
    rows_body(pp, lk, hist, head0, r0, r1, acc);
}

__attribute__((target("avx512f,fma"))) static void rows_avx512(const ds__pairs *pp,
                                                               const ds__links *lk,
                                                               const double *hist, size_t head0,
                                                               size_t r0, size_t r1, double *acc) {
    rows_body(pp, lk, hist, head0, r0, r1, acc);
}
#endif

static links_fn *links_kernel(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return rows_avx512;
    case DS__ISA_AVX2:
        return rows_avx2;
#endif
    default:
        return rows_portable;
    }
}

/* One block's chunks (ds__chunks_run's context). */
typedef struct {
    ds__pairs *pp;
    const ds__links *lk;
    links_fn *rows;
    const double *hist;
    size_t head0;
} links_ctx;

static void links_chunk(void *ctx, size_t c, int t) {
    const links_ctx *k = ctx;
    ds__pairs *pp = k->pp;
    (void)t;
    k->rows(pp, k->lk, k->hist, k->head0, pp->chunk_row[c], pp->chunk_row[c + 1],
            pp->partial + c * pp->npad * BW);
}

/* Receivers [i0, i1): chunk order per output, whichever thread reduces it. */
static void links_fold(void *ctx, size_t i0, size_t i1) {
    ds__pairs *pp = ((const links_ctx *)ctx)->pp;
    const size_t nc = pp->nchunks, cnt = pp->npad * BW;
    for (size_t i = i0; i < i1; i++)
        for (int v = 0; v < BW; v++) {
            double sum = pp->partial[BW * i + (size_t)v];
            for (size_t c = 1; c < nc; c++)
                sum += pp->partial[c * cnt + BW * i + (size_t)v];
            pp->block[BW * i + (size_t)v] = sum;
        }
}

void ds__links_long(ds__pairs *pp, ds__links *lk, const double *hist, size_t head0, int threads) {
    links_ctx k = {pp, lk, links_kernel(ds__cpu_isa()), hist, head0};
    if (pp->nchunks == 1) {
        k.rows(pp, lk, hist, head0, 0, pp->n, pp->block);
        return;
    }
    ds__chunks_run_fold(pp->nchunks, threads, links_chunk, links_fold, pp->n, &k);
}

/* ---------------------------------------------------------------- the coupling entry */

/* ds__graph_check, and the delayed repulsion, which reads every pair's stencil that a graph run
 * does not keep. */
static ds_status graph_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    ds_status st = ds__graph_check(p, field, msg, len);
    if (st == DS_OK && p->graph != DS_GRAPH_ALL && p->repulsion > 0.0 && p->repulsion_delayed) {
        *field = DS_PARAM_GRAPH;
        return ds__say(msg, len, DS_ERR_INVALID,
                       "the delayed repulsion needs the all-to-all graph");
    }
    return st;
}

static double graph_tau_bound(const ds_params *p, double bound) {
    (void)p;
    return bound;
}

/* The per-agent coupling and, with a graph, its links instead of every pair's stencil (`pairs`
 * bytes) and its share of the short list (`shorts` bytes for all pairs). */
static double graph_bytes(const ds_params *p, double pairs, double shorts) {
    double n = (double)p->n, bytes = 3.0 * n * sizeof(double);
    if (p->graph == DS_GRAPH_ALL)
        return bytes;
    double links = ds__graph_expected_links(p), frac = links / (n * (n - 1.0));
    int sym = !ds__delays_asymmetric(p) && !(p->graph == DS_GRAPH_MATRIX && p->allow_asymmetric);
    bytes += ds__links_bytes(p->n, links, sym) - pairs - (1.0 - frac) * shorts;
    if (p->graph == DS_GRAPH_MATRIX)
        bytes += n * n * sizeof(double);
    return bytes;
}

/* A graph run's links in place of every pair's stencil: the owned adjacency, the graph, the
 * agents' in-degrees and the link kernel, and the delay mean over the links. */
static ds_status graph_create(ds_swarm *s, const ds_params *p) {
    const size_t n = p->n;
    if (p->graph == DS_GRAPH_ALL)
        return DS_OK;
    if (p->graph == DS_GRAPH_MATRIX) {
        if (!(s->graph_matrix = malloc(n * n * sizeof *s->graph_matrix)))
            return DS_ERR_NOMEM;
        memcpy(s->graph_matrix, p->graph_matrix, n * n * sizeof *s->graph_matrix);
        for (size_t i = 0; i < n; i++)
            s->graph_matrix[i * n + i] = 0.0;
        s->p.graph_matrix = s->graph_matrix; /* resolved: the swarm's own copy */
    }
    ds__graph g;
    ds_status st = ds__graph_build(p, &g, NULL, 0);
    if (st != DS_OK)
        return st;
    if ((s->degree = malloc(n * sizeof *s->degree))) {
        for (size_t i = 0; i < n; i++) {
            double k = 0.0;
            for (size_t e = g.start[i]; e < g.start[i + 1]; e++)
                k += g.w[e];
            s->degree[i] = k;
        }
        s->nlinks = g.start[n];
        st = ds__links_init(&s->pairs, &s->links, &g, p->dt, !ds__delays_asymmetric(p), s->tc.of,
                            &s->tc, &s->delay_mean);
    } else {
        st = DS_ERR_NOMEM;
    }
    ds__graph_release(&g);
    return st;
}

static void graph_free(ds_swarm *s) {
    ds__links_release(&s->links);
    free(s->graph_matrix);
    free(s->degree);
    s->graph_matrix = s->degree = NULL;
}

const ds__coupling_ops ds__coupling_graph = {
    .name = "graph",
    .check = graph_check,
    .tau_bound = graph_tau_bound,
    .bytes = graph_bytes,
    .create = graph_create,
    .free = graph_free,
};
