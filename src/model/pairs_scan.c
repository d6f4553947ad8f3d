/*
 * pairs_scan.c - the set-up's pass over the pairs of the all-to-all sum (internal.h,
 * ds__pairs_scan), shared by the stored stencils (pairs.c) and the regenerated ones
 * (pairs_regen.c): one delay draw per pair and direction gives the largest stencil (the ring
 * length), the row sums (the delay mean), whether every pair has the same delay (the O(N) path),
 * the short directed pairs' lists and, with stored stencils, the stencils themselves.
 *
 * Rows are handed to the threads in groups of SCAN_ROWS; each group keeps its own short pairs,
 * and the groups are replayed in row order (row j, i ascending): so every receiver meets its
 * sources ascending and the lists are those of one serial pass, entry for entry, whatever the
 * thread count. Split across processes (sc), each process passes over its rows [r0, r1), packs
 * its findings (row sums and short pairs of its rows) and the gather concatenates them in rank
 * order, which is row order (the processes' rows are contiguous and increase with the rank):
 * the same lists, row sums and ring length in every process as one pass over every row.
 *
 * Conventions: stencils s = tau / dt, computed as t / dt from the drawn delay t (the same bits
 * as ds__pairs_init always gave); a NaN or negative one, or one past INT32_MAX - 4 - B steps, is
 * DS_ERR_INVALID (every stencil converts to int32); failures of any process (memory, an
 * interruption) are every process's, since they travel with the gathered findings.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

enum {
    SCAN = 512,    /* delays per piece of a row when the stencils are not kept */
    SCAN_ROWS = 16 /* rows per unit of work (and per list of short pairs) */
};

typedef struct {
    uint32_t recv, src;
    double s;
} short_rec;

typedef struct {
    short_rec *v;
    size_t n, cap;
} short_vec;

static int push(short_vec *sv, uint32_t recv, uint32_t src, double s) {
    if (sv->n == sv->cap) {
        size_t cap = sv->cap ? 2 * sv->cap : 256;
        short_rec *v = realloc(sv->v, cap * sizeof *v);
        if (!v)
            return 0;
        sv->v = v;
        sv->cap = cap;
    }
    sv->v[sv->n++] = (short_rec){recv, src, s};
    return 1;
}

/* The collected directed pairs in row order: every receiver's sources ascending. */
static void short_pass(const void *ctx, ds__short_sink *sink) {
    const short_vec *all = ctx;
    for (size_t e = 0; e < all->n; e++)
        ds__short_add(sink, all->v[e].recv, all->v[e].src, all->v[e].s, 1.0);
}

/* What the pass over the pairs finds, of rows [r0, r1) or of all. */
typedef struct {
    double smax;
    uint32_t bad, differ, nomem, interrupted;
} scan_res;

/* The pass over rows [r0, r1) in groups of SCAN_ROWS (ds__chunks_run's context): per thread
 * its findings, per group its short directed pairs. */
typedef struct {
    const ds__scan_src *src;
    size_t n, r0, r1;
    double first, *rowsum;
    scan_res *res;     /* per thread */
    short_vec *grp;    /* per group */
    ds__cancel cancel; /* the creation's (ds__setup_cancel), polled at every row */
    int *stop;
} scan_ctx;

/* Row j into the findings *out and the short pairs sv; with stored stencils the row's own
 * stencils are drawn in place (one piece), else in pieces of SCAN on the stack. The findings
 * gather in a local copy r, stored once per row: in *out itself (the row's doubles may alias
 * it) every pair loaded and stored them, a chain through memory from pair to pair, in a cache
 * line that the other threads' entries share (on 2 threads the set-up took 22 - 45% more CPU
 * time than on 1, N = 10^4 Gaussian; now the same, and the pass 12 - 15% less on 1 thread). */
static void scan_row(const scan_ctx *k, size_t j, scan_res *out, short_vec *sv) {
    const ds__scan_src *g = k->src;
    const size_t n = k->n, piece = g->s ? n : SCAN;
    const int symmetric = g->symmetric;
    const double dt = g->dt;
    scan_res mine = *out, *r = &mine;
    double sum = 0.0, buf[SCAN], buf2[SCAN];
    double *row = g->s ? g->s + g->at[j] : NULL, *row2 = g->s_t ? g->s_t + g->at[j] : NULL;
    for (size_t i0 = j + 1; i0 < n; i0 += piece) {
        const size_t m = n - i0 < piece ? n - i0 : piece;
        double *s1 = row ? row + (i0 - j - 1) : buf, *s2v = row2 ? row2 + (i0 - j - 1) : buf2;
        ds__delays_row(g->tau, g->tau_row, g->ctx, j, i0, m, 0, s1);
        if (!symmetric) {
            ds__delays_row(g->tau, g->tau_row, g->ctx, j, i0, m, 1, s2v);
            for (size_t q = 0; q < m; q++)
                s2v[q] /= dt;
        }
        for (size_t q = 0; q < m; q++) {
            const size_t i = i0 + q;
            const double t = s1[q], s = t / dt, s2 = symmetric ? s : s2v[q];
            sum += t;
            s1[q] = s;
            r->smax = s > r->smax ? s : r->smax;
            r->smax = s2 > r->smax ? s2 : r->smax;
            r->bad |= !(s >= 0.0) | !(s2 >= 0.0);
            r->differ |= s != k->first;
            if (s >= 0.0 && s < DS__BLOCK)
                r->nomem |= !push(sv, (uint32_t)i, (uint32_t)j, s);
            if (s2 >= 0.0 && s2 < DS__BLOCK)
                r->nomem |= !push(sv, (uint32_t)j, (uint32_t)i, s2);
        }
    }
    if (k->rowsum)
        k->rowsum[j] = sum;
    *out = mine;
}

static void scan_chunk(void *ctx, size_t c, int t) {
    const scan_ctx *k = ctx;
    const size_t a = k->r0 + c * SCAN_ROWS, e = k->r1 - a > SCAN_ROWS ? a + SCAN_ROWS : k->r1;
    for (size_t j = a; j < e && !ds__cancel_poll(&k->cancel, k->stop); j++)
        scan_row(k, j, &k->res[t], &k->grp[c]);
}

/* The groups' short pairs appended to all in group order (row order); frees them. */
static int gather_groups(short_vec *grp, size_t ng, short_vec *all) {
    size_t total = all->n;
    for (size_t c = 0; c < ng; c++)
        total += grp[c].n;
    int ok = 1;
    if (total > all->cap) {
        short_rec *v = realloc(all->v, total * sizeof *v);
        ok = v != NULL;
        if (ok) {
            all->v = v;
            all->cap = total;
        }
    }
    for (size_t c = 0; c < ng; c++) {
        if (ok && grp[c].n)
            memcpy(all->v + all->n, grp[c].v, grp[c].n * sizeof *grp[c].v);
        all->n += ok ? grp[c].n : 0;
        free(grp[c].v);
    }
    return ok;
}

/* Rows [r0, r1): the largest stencil, the row sums, the short directed pairs (row order). */
static void scan_rows(const ds__scan_src *src, size_t n, size_t r0, size_t r1, double first,
                      double *rowsum, scan_res *res, short_vec *all, int threads) {
    const size_t nc = (r1 - r0 + SCAN_ROWS - 1) / SCAN_ROWS;
    const size_t team = ds__chunks_team(nc ? nc : 1, threads);
    int stop = 0;
    scan_ctx k = {src,
                  n,
                  r0,
                  r1,
                  first,
                  rowsum,
                  calloc(team, sizeof *k.res),
                  calloc(nc ? nc : 1, sizeof *k.grp),
                  ds__setup_cancel(),
                  &stop};
    *res = (scan_res){0};
    if (!k.res || !k.grp) {
        res->nomem = 1;
    } else {
        ds__chunks_run(nc, (int)team, scan_chunk, &k);
        for (size_t t = 0; t < team; t++) {
            const scan_res *r = &k.res[t];
            res->smax = r->smax > res->smax ? r->smax : res->smax;
            res->bad |= r->bad;
            res->differ |= r->differ;
            res->nomem |= r->nomem;
        }
        res->nomem |= !gather_groups(k.grp, nc, all);
    }
    res->interrupted = (uint32_t)stop;
    free(k.res);
    free(k.grp);
}

/* One process's part of the pass, as bytes: its results, rows, row sums and short pairs. */
typedef struct {
    scan_res res;
    uint64_t r0, r1, nrowsum, nshort;
} scan_hdr;

static unsigned char *pack(const scan_res *res, size_t r0, size_t r1, const double *rowsum,
                           const short_vec *all, size_t *bytes) {
    scan_hdr h = {*res, r0, r1, rowsum ? r1 - r0 : 0, all->n};
    size_t rs = (size_t)h.nrowsum * sizeof(double);
    *bytes = sizeof h + rs + all->n * sizeof *all->v;
    unsigned char *b = malloc(*bytes);
    if (!b)
        return NULL;
    memcpy(b, &h, sizeof h);
    if (rs)
        memcpy(b + sizeof h, rowsum + r0, rs);
    if (all->n)
        memcpy(b + sizeof h + rs, all->v, all->n * sizeof *all->v);
    return b;
}

/* Every process's part merged, in rank order: the same results as one pass over every row. */
static ds_status unpack(const unsigned char *b, size_t total, double *rowsum, scan_res *res,
                        short_vec *all) {
    *res = (scan_res){0};
    all->n = 0;
    for (size_t at = 0; at < total;) {
        scan_hdr h;
        if (total - at < sizeof h)
            return DS_ERR_FORMAT;
        memcpy(&h, b + at, sizeof h);
        at += sizeof h;
        size_t rs = (size_t)h.nrowsum * sizeof(double), sh = (size_t)h.nshort * sizeof *all->v;
        if (h.r1 < h.r0 || h.nrowsum > h.r1 - h.r0 || total - at < rs + sh)
            return DS_ERR_FORMAT;
        res->smax = h.res.smax > res->smax ? h.res.smax : res->smax;
        res->bad |= h.res.bad;
        res->differ |= h.res.differ;
        res->nomem |= h.res.nomem;
        res->interrupted |= h.res.interrupted;
        if (rowsum && rs)
            memcpy(rowsum + h.r0, b + at, rs);
        at += rs;
        for (size_t e = 0; e < h.nshort && !res->nomem; e++) {
            short_rec r;
            memcpy(&r, b + at + e * sizeof r, sizeof r);
            res->nomem |= !push(all, r.recv, r.src, r.s);
        }
        at += sh;
    }
    return DS_OK;
}

/* This process's rows, merged with every other's through sc's gather. */
static ds_status split_scan(const ds__scan_src *src, size_t n, size_t r0, size_t r1,
                            const ds__scan_split *sc, double first, double *rowsum, scan_res *res,
                            short_vec *all, int threads) {
    scan_rows(src, n, r0, r1, first, rowsum, res, all, threads);
    size_t bytes = 0, total = 0;
    unsigned char *mine = pack(res, r0, r1, rowsum, all, &bytes);
    scan_hdr failed = {.res = {.nomem = 1}}; /* every process must take part: say it instead */
    void *every = NULL;
    ds_status st = mine ? sc->gather(sc->ctx, mine, bytes, &every, &total)
                        : sc->gather(sc->ctx, &failed, sizeof failed, &every, &total);
    free(mine);
    if (st == DS_OK)
        st = unpack(every, total, rowsum, res, all);
    free(every);
    return st;
}

ds_status ds__pairs_scan(ds__pairs *pp, const ds__scan_src *src, size_t r0, size_t r1,
                         const ds__scan_split *sc, double *rowsum, int threads) {
    const size_t n = pp->n;
    /* One delay for every pair (compared as doubles) takes the O(N) path of pairs_fixed.c. */
    const double first = src->tau(src->ctx, 1, 0) / src->dt;
    short_vec all = {0};
    scan_res res;
    ds_status st = DS_OK;
    if (sc && sc->size > 1)
        st = split_scan(src, n, r0, r1, sc, first, rowsum, &res, &all, threads);
    else
        scan_rows(src, n, 0, n, first, rowsum, &res, &all, threads);
    if (st == DS_OK && res.nomem)
        st = DS_ERR_NOMEM;
    if (st == DS_OK && res.interrupted)
        st = DS_ERR_INTERRUPTED;
    if (st == DS_OK && (res.bad || !(res.smax <= (double)(INT32_MAX - 4 - DS__BLOCK))))
        st = DS_ERR_INVALID;
    if (st == DS_OK) {
        pp->L = (size_t)(int32_t)res.smax + 3 + DS__BLOCK;
        pp->fixed = src->symmetric && !res.differ;
        pp->fixed_s = first;
        st = ds__short_build(pp, short_pass, &all);
    }
    free(all.v);
    return st;
}
