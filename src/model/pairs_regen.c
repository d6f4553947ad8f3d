/*
 * pairs_regen.c - the pair sum without the N^2 stencil array (ds_params.stencils = regenerate):
 * memory O(N x history) instead of 8 bytes per pair and direction.
 *
 * The stored mode (pairs.c) keeps s = tau/dt of every pair; here every block recomputes them
 * from the delay function (a pure function of the seeds and the pair), a few rows at a time, into
 * a buffer per thread, and hands each sub-range of rows to the same kernels (ds__rows_fn) through
 * a view of the ds__pairs whose stencils and row starts are that buffer's. The chunks are the
 * stored mode's (fixed by n), and a chunk's rows in several calls add to its sums in the order of
 * one call (internal.h, ds__rows_fn: the later calls keep acc), so the bits are the stored
 * mode's, whatever the thread count. The short pairs (m < B) are kept in their lists, built here
 * in one pass over the pairs, sorted as the stored mode sorts them: the same arrays.
 *
 * Cost: one call of the delay function per pair and direction per block of B = 16 steps on top of
 * the kernel; for a law whose quantile needs special functions (the truncated Gaussian: erfc,
 * exp, log) that is far more than the kernel itself (docs/benchmarks.md, "100,000 agents").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

enum {
    BW = 2 * DS__BLOCK,
    /* Stencils per buffer and direction: at least 1 << 20 (8 MB, a whole chunk at small N), and
     * at least MIN_ROWS rows while that stays within BUDGET (128 MB). The kernel reuses each
     * receiver's ring window and block sum across a sub-range's rows (pairs_simd.h walks the
     * receivers in tiles, the rows inside a tile), so the rows per sub-range divide its memory
     * traffic: at N = 40,000 with uniform delays 26 rows ran at 0.88 ns per pair-step, 64 at
     * 0.65, 128 at 0.48, 256 at 0.45 (docs/benchmarks.md). */
    CAP = 1 << 20,
    BUDGET = 1 << 24,
    MIN_ROWS = 128,
    PAD = 80,  /* zero doubles after the last row: the kernels decode up to 7 past a row's end */
    SCAN = 512 /* delays per piece of a row in the set-up's pass */
};

struct ds__regen {
    double (*tau)(const void *ctx, size_t i, size_t j);
    ds__tau_row_fn *tau_row; /* NULL: tau pair by pair */
    const void *ctx;
    double dt;
    int symmetric;
    size_t rows; /* rows per sub-range */
    size_t len;  /* doubles per buffer */
    int nbuf;
    double **s, **s_t;  /* per buffer; s_t only with asymmetric delays */
    size_t **row_start; /* per buffer: n + 1, the rows of the current sub-range set */
};

static size_t forced_rows; /* tests: rows per sub-range (0: from CAP) */

void ds__pairs_regen_force_rows(size_t rows) {
    forced_rows = rows;
}

/* Rows per sub-range and the buffer's length for n agents. Row j's first stencil sits at j + 1
 * + (the sub-range's stencils before it), so that the kernels' row pointer s + row_start[j] - j
 * - 1 stays inside the buffer (n doubles of slack) and rows never overlap. */
static void sizes(size_t n, size_t *rows, size_t *len) {
    size_t r = forced_rows ? forced_rows : CAP / (n - 1);
    if (!forced_rows && r < MIN_ROWS)
        r = BUDGET / (n - 1) < MIN_ROWS ? BUDGET / (n - 1) : MIN_ROWS;
    *rows = r ? r : 1;
    size_t most = n * (n - 1) / 2, want = *rows < n ? *rows * (n - 1) : most;
    *len = n + (want < most ? want : most) + PAD; /* no sub-range holds more than every pair */
}

void ds__pairs_regen_free(struct ds__regen *g) {
    if (!g)
        return;
    for (int b = 0; b < g->nbuf; b++) {
        free(g->s ? g->s[b] : NULL);
        free(g->s_t ? g->s_t[b] : NULL);
        free(g->row_start ? g->row_start[b] : NULL);
    }
    free(g->s);
    free(g->s_t);
    free(g->row_start);
    free(g);
}

int ds__pairs_regen_buffers(const ds__pairs *pp) {
    return pp->regen ? pp->regen->nbuf : 0;
}

double ds__pairs_regen_bytes(size_t n, int symmetric, int threads) {
    if (n < 2)
        return 0.0;
    size_t rows, len;
    sizes(n, &rows, &len);
    double per =
        (double)len * sizeof(double) * (symmetric ? 1.0 : 2.0) + (double)(n + 1) * sizeof(size_t);
    return per * (double)ds__chunks_team(ds__pairs_nchunks(n), threads);
}

ds_status ds__pairs_regen_reserve(ds__pairs *pp, int threads) {
    struct ds__regen *g = pp->regen;
    if (!g)
        return DS_OK;
    const int nb = (int)ds__chunks_team(pp->nchunks, threads);
    if (nb <= g->nbuf)
        return DS_OK;
    double **s = realloc(g->s, (size_t)nb * sizeof *s);
    if (!s)
        return DS_ERR_NOMEM;
    g->s = s;
    if (!g->symmetric) {
        double **st = realloc(g->s_t, (size_t)nb * sizeof *st);
        if (!st)
            return DS_ERR_NOMEM;
        g->s_t = st;
    }
    size_t **rs = realloc(g->row_start, (size_t)nb * sizeof *rs);
    if (!rs)
        return DS_ERR_NOMEM;
    g->row_start = rs;
    /* Buffer b exists once all three of it do (nbuf counts them; ds__pairs_regen_free frees
     * those below nbuf and the partial one here). */
    for (int b = g->nbuf; b < nb; b++) {
        g->s[b] = calloc(g->len, sizeof **g->s);
        g->row_start[b] = calloc(pp->n + 1, sizeof **g->row_start);
        if (!g->symmetric)
            g->s_t[b] = calloc(g->len, sizeof **g->s_t);
        if (!g->s[b] || !g->row_start[b] || (!g->symmetric && !g->s_t[b])) {
            free(g->s[b]);
            free(g->row_start[b]);
            if (!g->symmetric)
                free(g->s_t[b]);
            return DS_ERR_NOMEM;
        }
        g->nbuf = b + 1;
    }
    return DS_OK;
}

/* Stencils s = tau / dt of links (i, j), i in [i0, i0 + n) (transposed: (j, i)), as
 * ds__pairs_init computes them. */
static void stencil_row(const struct ds__regen *g, size_t j, size_t i0, size_t n, int transposed,
                        double *s) {
    ds__delays_row(g->tau, g->tau_row, g->ctx, j, i0, n, transposed, s);
    const double dt = g->dt;
    for (size_t k = 0; k < n; k++)
        s[k] /= dt;
}

/* Rows [a, e) of the stencils into buffer b. */
static void fill_rows(const ds__pairs *pp, const struct ds__regen *g, int b, size_t a, size_t e) {
    const size_t n = pp->n;
    double *s = g->s[b], *st = g->s_t ? g->s_t[b] : NULL;
    size_t *rs = g->row_start[b], end = 0;
    for (size_t j = a, q = 0; j < e; j++) {
        const size_t base = j + 1 + q; /* q: the stencils of rows a .. j - 1 */
        rs[j] = base;
        stencil_row(g, j, j + 1, n - 1 - j, 0, s + base);
        if (st)
            stencil_row(g, j, j + 1, n - 1 - j, 1, st + base);
        q += n - 1 - j;
        end = base + (n - 1 - j);
    }
    /* Whatever the kernels decode past the last row is a zero (a short stencil) again. */
    memset(s + end, 0, 8 * sizeof *s);
    if (st)
        memset(st + end, 0, 8 * sizeof *st);
}

void ds__pairs_regen_rows(const ds__pairs *pp, ds__rows_fn *rows, int b, const double *hist,
                          size_t head0, size_t r0, size_t r1, double *acc) {
    const struct ds__regen *g = pp->regen;
    ds__pairs view = *pp;
    view.regen = NULL;
    view.s = g->s[b];
    view.s_t = g->s_t ? g->s_t[b] : NULL;
    view.row_start = g->row_start[b];
    for (size_t a = r0; a < r1; a += g->rows) {
        const size_t e = r1 - a > g->rows ? a + g->rows : r1;
        fill_rows(pp, g, b, a, e);
        view.keep_acc = a > r0;
        rows(&view, hist, head0, a, e, acc);
    }
}

/* ---------------------------------------------------------------- set-up */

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

static int by_recv_src(const void *pa, const void *pb) {
    const short_rec *a = pa, *b = pb;
    if (a->recv != b->recv)
        return a->recv < b->recv ? -1 : 1;
    return a->src < b->src ? -1 : a->src > b->src;
}

/* The collected directed pairs by receiver with sources ascending: the lists of ds__pairs_init
 * (pairs.c), entry for entry. */
static void short_pass(const void *ctx, ds__short_sink *sink) {
    const short_vec *all = ctx;
    for (size_t e = 0; e < all->n; e++)
        ds__short_add(sink, all->v[e].recv, all->v[e].src, all->v[e].s, 1.0);
}

static ds_status short_lists(ds__pairs *pp, short_vec *all) {
    if (all->n) /* (qsort of NULL, even of none, is undefined) */
        qsort(all->v, all->n, sizeof *all->v, by_recv_src);
    return ds__short_build(pp, short_pass, all);
}

/* ds__pairs_release without its call back into pairs.c: the arrays and the regeneration (no
 * split at set-up). */
static void release(ds__pairs *pp) {
    ds__pairs_free_arrays(pp);
    ds__pairs_regen_free(pp->regen);
    memset(pp, 0, sizeof *pp);
}

/* What the pass over the pairs finds, of rows [r0, r1) or of all. */
typedef struct {
    double smax;
    uint32_t bad, differ, nomem, interrupted;
} scan_res;

/* The pass over rows [r0, r1) in groups of SCAN_ROWS (ds__chunks_run's context): per thread
 * its findings and short directed pairs. */
enum { SCAN_ROWS = 16 };
typedef struct {
    const ds__pairs *pp;
    size_t r0, r1;
    double first, *rowsum;
    scan_res *res;     /* per thread */
    short_vec *mine;   /* per thread */
    ds__cancel cancel; /* the creation's (ds__setup_cancel), polled at every row */
    int *stop;
} scan_ctx;

/* Row j into the findings r and the short pairs sv. */
static void scan_row(const scan_ctx *k, size_t j, scan_res *r, short_vec *sv) {
    const struct ds__regen *g = k->pp->regen;
    const size_t n = k->pp->n;
    const int symmetric = g->symmetric;
    const double dt = g->dt;
    double sum = 0.0, tau[SCAN], s2v[SCAN];
    for (size_t i0 = j + 1; i0 < n; i0 += SCAN) {
        const size_t m = n - i0 < SCAN ? n - i0 : SCAN;
        ds__delays_row(g->tau, g->tau_row, g->ctx, j, i0, m, 0, tau);
        if (!symmetric)
            stencil_row(g, j, i0, m, 1, s2v);
        for (size_t q = 0; q < m; q++) {
            const size_t i = i0 + q;
            double t = tau[q];
            sum += t;
            double s = t / dt, s2 = symmetric ? s : s2v[q];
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
}

static void scan_chunk(void *ctx, size_t c, int t) {
    const scan_ctx *k = ctx;
    const size_t a = k->r0 + c * SCAN_ROWS, e = k->r1 - a > SCAN_ROWS ? a + SCAN_ROWS : k->r1;
    for (size_t j = a; j < e && !ds__cancel_poll(&k->cancel, k->stop); j++)
        scan_row(k, j, &k->res[t], &k->mine[t]);
}

/* Rows [r0, r1): the largest stencil, the row sums and the short directed pairs (collected per
 * thread, appended to all in thread order; their order is fixed by the sort of short_lists). */
static void scan_rows(const ds__pairs *pp, size_t r0, size_t r1, double first, double *rowsum,
                      scan_res *res, short_vec *all, int threads) {
    const size_t nc = (r1 - r0 + SCAN_ROWS - 1) / SCAN_ROWS;
    const size_t team = ds__chunks_team(nc ? nc : 1, threads);
    int stop = 0;
    scan_ctx k = {pp,
                  r0,
                  r1,
                  first,
                  rowsum,
                  calloc(team, sizeof *k.res),
                  calloc(team, sizeof *k.mine),
                  ds__setup_cancel(),
                  &stop};
    *res = (scan_res){0};
    if (!k.res || !k.mine) {
        res->nomem = 1;
    } else {
        ds__chunks_run(nc, (int)team, scan_chunk, &k);
        for (size_t t = 0; t < team; t++) {
            const scan_res *r = &k.res[t];
            res->smax = r->smax > res->smax ? r->smax : res->smax;
            res->bad |= r->bad;
            res->differ |= r->differ;
            res->nomem |= r->nomem;
            for (size_t e = 0; e < k.mine[t].n && !res->nomem; e++)
                res->nomem |= !push(all, k.mine[t].v[e].recv, k.mine[t].v[e].src, k.mine[t].v[e].s);
        }
    }
    res->interrupted = (uint32_t)stop;
    for (size_t t = 0; k.mine && t < team; t++)
        free(k.mine[t].v);
    free(k.res);
    free(k.mine);
}

/* The first row of process q of size in the split pass: equal shares of the pairs. */
static size_t split_row(const ds__pairs *pp, int q, int size) {
    if (q >= size)
        return pp->n;
    size_t target = (size_t)((uint64_t)pp->npairs * (uint64_t)q / (uint64_t)size), row = 0;
    while (row < pp->n && pp->row_start[row] < target)
        row++;
    return row;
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

/* Every process's part merged, in rank order: the same results as one pass over every row (the
 * short pairs are sorted afterwards, so their arrival order does not matter). */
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

/* The pass split by rows across the processes of sc, merged through its gather. */
static ds_status split_scan(const ds__pairs *pp, const ds__scan_split *sc, double first,
                            double *rowsum, scan_res *res, short_vec *all, int threads) {
    size_t r0 = split_row(pp, sc->rank, sc->size), r1 = split_row(pp, sc->rank + 1, sc->size);
    scan_rows(pp, r0, r1, first, rowsum, res, all, threads);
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

ds_status ds__pairs_init_regen(ds__pairs *pp, size_t n, double dt, int symmetric,
                               double (*tau)(const void *ctx, size_t i, size_t j),
                               ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                               int threads, const ds__scan_split *sc) {
    memset(pp, 0, sizeof *pp);
    if (n < 2 || n > UINT32_MAX || !(dt > 0.0))
        return DS_ERR_INVALID;
    pp->n = n;
    pp->npad = (n + 7) & ~(size_t)7;
    pp->npairs = n * (n - 1) / 2;
    pp->row_start = malloc((n + 1) * sizeof *pp->row_start);
    pp->regen = calloc(1, sizeof *pp->regen);
    if (!pp->row_start || !pp->regen) {
        release(pp);
        return DS_ERR_NOMEM;
    }
    *pp->regen = (struct ds__regen){
        .tau = tau, .tau_row = tau_row, .ctx = ctx, .dt = dt, .symmetric = symmetric};
    sizes(n, &pp->regen->rows, &pp->regen->len);
    for (size_t j = 0, p = 0; j < n; j++) {
        pp->row_start[j] = p;
        p += n - 1 - j;
    }
    pp->row_start[n] = pp->npairs;
    /* One pass over the pairs, as ds__pairs_init's (split by rows across processes when sc says
     * so): the largest stencil, the row sums and the short directed pairs. As ds__pairs_init,
     * one delay for every pair (compared as doubles) takes the O(N) path of pairs_fixed.c, so
     * that both modes give the same bits at sigma = 0 as well. */
    const double first = tau(ctx, 1, 0) / dt;
    short_vec all = {0};
    scan_res res;
    ds_status st = DS_OK;
    if (sc && sc->size > 1)
        st = split_scan(pp, sc, first, rowsum, &res, &all, threads);
    else
        scan_rows(pp, 0, n, first, rowsum, &res, &all, threads);
    if (st == DS_OK && res.nomem)
        st = DS_ERR_NOMEM;
    if (st == DS_OK && res.interrupted)
        st = DS_ERR_INTERRUPTED;
    if (st != DS_OK)
        goto cleanup;
    /* As ds__pairs_init: every stencil converts to int32 (NaN and negative ones refused). */
    st = DS_ERR_INVALID;
    if (res.bad || !(res.smax <= (double)(INT32_MAX - 4 - DS__BLOCK)))
        goto cleanup;
    pp->L = (size_t)(int32_t)res.smax + 3 + DS__BLOCK;
    pp->fixed = symmetric && !res.differ;
    pp->fixed_s = first;
    if ((st = short_lists(pp, &all)) != DS_OK || (st = ds__pairs_sums_init(pp)) != DS_OK ||
        (st = ds__pairs_regen_reserve(pp, threads)) != DS_OK)
        goto cleanup;
    free(all.v);
    return DS_OK;
cleanup:
    free(all.v);
    release(pp);
    return st;
}
