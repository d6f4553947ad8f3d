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
 * mode's, whatever the thread count. The short pairs (m < B) are kept in their lists, built by
 * the stored mode's pass over the pairs (pairs_scan.c) without keeping the stencils: the same
 * arrays.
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
    PAD = 80 /* zero doubles after the last row: the kernels decode up to 7 past a row's end */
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

/* ds__pairs_release without its call back into pairs.c: the arrays and the regeneration (no
 * split at set-up). */
static void release(ds__pairs *pp) {
    ds__pairs_free_arrays(pp);
    ds__pairs_regen_free(pp->regen);
    memset(pp, 0, sizeof *pp);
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
    /* One pass over the pairs, as ds__pairs_init's (pairs_scan.c; split by rows across
     * processes, in equal shares of the pairs, when sc says so, none of them kept): the largest
     * stencil, the row sums, the short directed pairs and one delay for every pair, so that both
     * modes give the same bits at sigma = 0 as well. */
    const ds__scan_src src = {tau, tau_row, ctx, dt, symmetric, NULL, NULL, NULL};
    const int split = sc && sc->size > 1;
    ds_status st =
        ds__pairs_scan(pp, &src, split ? split_row(pp, sc->rank, sc->size) : 0,
                       split ? split_row(pp, sc->rank + 1, sc->size) : n, sc, rowsum, threads);
    if (st != DS_OK || (st = ds__pairs_sums_init(pp)) != DS_OK ||
        (st = ds__pairs_regen_reserve(pp, threads)) != DS_OK)
        goto cleanup;
    return DS_OK;
cleanup:
    release(pp);
    return st;
}
