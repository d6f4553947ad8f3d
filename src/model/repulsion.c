/*
 * repulsion.c - the O(N^2) Morse repulsion kernel (conventions in repulsion.h, formulas in
 * docs/model.md "Repulsion").
 *
 * One body, written in plain C so that the compiler vectorises it over 8 receivers (the lanes),
 * is compiled three times: for the baseline (SSE2) and, through target attributes, for AVX2 and
 * AVX-512F; ds__cpu_isa picks the path as for the attraction. The build forbids contraction
 * (-ffp-contract=off) and the body uses only +, -, *, /, sqrt and integer bit operations, each
 * correctly rounded or exact lane by lane, so every path gives the same bits
 * (tests/test_repulsion.c forces each path and compares).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "repulsion.h"
#include "coupling.h"
#include "swarm_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { LANES = 8 };

static size_t pad8(size_t n) {
    return (n + 7) & ~(size_t)7;
}

/* Pairs per chunk: about 16k (some 20 us of work, far above a parallel region's cost), a
 * multiple of 4 chunks from 4 up so that 2 or 4 threads balance, at most 32. */
static size_t nchunks_for(size_t npairs) {
    size_t c = npairs / 16384;
    if (c >= 4)
        c &= ~(size_t)3;
    if (c > 32)
        c = 32;
    return c < 1 ? 1 : c;
}

double ds__repulsion_bytes(size_t n) {
    double np = (double)pad8(n), nc = (double)nchunks_for(n * (n - 1) / 2);
    return (2.0 * np + 2.0 * nc * np + nc + 1.0) * 8.0 + 256.0;
}

void ds__repulsion_release(ds__repulsion *rp) {
    if (!rp)
        return;
    free(rp->chunk_row);
    free(rp->x);
    free(rp->y);
    free(rp->partial);
    memset(rp, 0, sizeof *rp);
}

ds_status ds__repulsion_init(ds__repulsion *rp, size_t n, double c_r, double l_r) {
    memset(rp, 0, sizeof *rp);
    if (n < 2 || !(c_r > 0.0) || !(l_r > 0.0))
        return DS_ERR_INVALID;
    const size_t npairs = n * (n - 1) / 2;
    rp->n = n;
    rp->npad = pad8(n);
    rp->nchunks = nchunks_for(npairs);
    rp->c = c_r / l_r / (double)n;
    rp->il = 1.0 / l_r;
    rp->chunk_row = malloc((rp->nchunks + 1) * sizeof *rp->chunk_row);
    rp->x = calloc(rp->npad, sizeof *rp->x);
    rp->y = calloc(rp->npad, sizeof *rp->y);
    rp->partial = calloc(rp->nchunks * 2 * rp->npad, sizeof *rp->partial);
    if (!rp->chunk_row || !rp->x || !rp->y || !rp->partial) {
        ds__repulsion_release(rp);
        return DS_ERR_NOMEM;
    }
    /* Chunk boundaries at equal shares of the pairs (row j holds n - 1 - j of them). */
    rp->chunk_row[0] = 0;
    size_t row = 0, before = 0; /* pairs in rows < row */
    for (size_t c = 1; c < rp->nchunks; c++) {
        size_t target = npairs * c / rp->nchunks;
        while (row < n && before < target)
            before += n - 1 - row++;
        rp->chunk_row[c] = row;
    }
    rp->chunk_row[rp->nchunks] = n;
    return DS_OK;
}

/* ---------------------------------------------------------------- the exponential */

/* v where cond, else +0, by a bit mask: a conditional expression would be compiled into a
 * branch (the build keeps -ftrapping-math, so the compiler may not compute both sides of one),
 * which stops the vectoriser; the mask vectorises to a compare and an and. */
static inline __attribute__((always_inline)) double keep_if(int cond, double v) {
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    b &= (uint64_t)0 - (uint64_t)cond;
    memcpy(&v, &b, sizeof v);
    return v;
}

/* exp(-x), x >= 0: y = -x = k ln2 + r with k = round(y / ln2) (by the 1.5 * 2^52 shifter,
 * whose low mantissa bits then hold k), r = (y - k ln2_hi) - k ln2_lo (fdlibm's split: k ln2_hi
 * is exact for |k| < 2^11), |r| <= ln2 / 2 + tiny; exp(r) by the Taylor polynomial of degree 13,
 * whose truncation error r^14 / 14! < 6e-18 relative is far below the rounding of the Horner
 * steps; 2^k built in the exponent field (k in [-1021, 0] for x < 708, a normal number). */
static inline __attribute__((always_inline)) double exp_neg(double x) {
    const double shifter = 6755399441055744.0; /* 1.5 * 2^52 */
    const double log2e = 1.4426950408889634074, ln2_hi = 6.93147180369123816490e-01,
                 ln2_lo = 1.90821492927058770002e-10;
    const double y = -x;
    const double t = y * log2e + shifter;
    const double kd = t - shifter;
    const double r = (y - kd * ln2_hi) - kd * ln2_lo;
    double p = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    uint64_t u;
    memcpy(&u, &t, sizeof u);
    /* bits(t) = bits(shifter) + k, whose low 12 bits are zero: (k + 1023) lands in the
     * exponent field, the sign bit stays 0 for k in [-1022, 0]. */
    u = (u + 1023u) << 52;
    double scale;
    memcpy(&scale, &u, sizeof scale);
    return keep_if(x < 708.0, p * scale);
}

double ds__exp_neg(double x) {
    return exp_neg(x);
}

/* g(d) = c exp(-d il) / d of the term g r_ij, 0 for d = 0 (or NaN). */
static inline __attribute__((always_inline)) double pair_g(double dx, double dy, double c,
                                                           double il) {
    const double d = sqrt(dx * dx + dy * dy);
    const double e = exp_neg(d * il);
    const double safe = d + keep_if(!(d > 0.0), 1.0); /* no division by 0 */
    return keep_if(d > 0.0, c * e / safe);
}

/* ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)) */
static inline double tree8(const double *l) {
    return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
}

/* ---------------------------------------------------------------- the row kernels */

typedef struct {
    const ds__repulsion *rp;
    const ds__pairs *pp; /* delayed form only */
    const double *hh;    /* hist + 2 head: the ring at the evaluation index */
} kctx;

/* A row is processed in segments of SEG receivers (a multiple of the lanes, so the lane of a
 * receiver stays (i - j - 1) mod 8): the terms of a segment are computed by a flat elementwise
 * loop (vectorised at any width), added to the receivers, then to the row's lanes in order. */
enum { SEG = 256 };

/* The row's lanes: l[q mod 8] += t[q] in q order (q from the row's first receiver). */
static inline __attribute__((always_inline)) void add_lanes(const double *restrict t, size_t cnt,
                                                            double *restrict l) {
    size_t q = 0;
    for (; q + LANES <= cnt; q += LANES)
        for (int v = 0; v < LANES; v++)
            l[v] += t[q + v];
    for (int v = 0; q + (size_t)v < cnt; v++)
        l[v] += t[q + v];
}

/* Rows [r0, r1) of the current form into acc (x sums, then y sums at acc + npad). The row's
 * term is the negated receiver's, bit for bit. */
static inline __attribute__((always_inline)) void
rows_current_body(const kctx *k, size_t r0, size_t r1, double *restrict acc) {
    const ds__repulsion *rp = k->rp;
    const size_t n = rp->n;
    const double c = rp->c, il = rp->il;
    const double *restrict x = rp->x, *restrict y = rp->y;
    double *restrict ax = acc, *restrict ay = acc + rp->npad;
    double tx[SEG], ty[SEG];
    memset(acc, 0, 2 * rp->npad * sizeof *acc);
    for (size_t j = r0; j < r1; j++) {
        const double xj = x[j], yj = y[j];
        double lx[LANES] = {0}, ly[LANES] = {0};
        for (size_t i0 = j + 1; i0 < n; i0 += SEG) {
            const size_t cnt = n - i0 < SEG ? n - i0 : SEG;
            for (size_t q = 0; q < cnt; q++) {
                const double dx = x[i0 + q] - xj, dy = y[i0 + q] - yj;
                const double g = pair_g(dx, dy, c, il);
                const double fx = g * dx, fy = g * dy;
                ax[i0 + q] += fx;
                ay[i0 + q] += fy;
                tx[q] = -fx;
                ty[q] = -fy;
            }
            add_lanes(tx, cnt, lx);
            add_lanes(ty, cnt, ly);
        }
        ax[j] += tree8(lx);
        ay[j] += tree8(ly);
    }
}

/* The delayed position of source `src` through stencil s at the ring hh: the quadratic Lagrange
 * interpolant (w0 h0 + w1 h1) + w2 h2 of its nodes k-m-2, k-m-1, k-m (internal.h). */
static inline void delayed_pos(const double *hh, size_t stride, int32_t lm2, size_t src, double s,
                               double *px, double *py) {
    const int32_t m = (int32_t)s; /* s >= 0: truncation is floor */
    double w[3];
    ds__lagrange3(s - (double)m, w);
    const double *h = hh + src * stride + 2 * (int64_t)(lm2 - m);
    *px = (w[0] * h[0] + w[1] * h[2]) + w[2] * h[4];
    *py = (w[0] * h[1] + w[1] * h[3]) + w[2] * h[5];
}

/* Rows [r0, r1) of the delayed form: per segment, the delayed positions are gathered first
 * (j as each i hears it, each i as j hears it), then both directions' terms are computed
 * elementwise. */
static inline __attribute__((always_inline)) void
rows_delayed_body(const kctx *k, size_t r0, size_t r1, double *restrict acc) {
    const ds__repulsion *rp = k->rp;
    const ds__pairs *pp = k->pp;
    const size_t n = rp->n, stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    const double c = rp->c, il = rp->il;
    const double *restrict x = rp->x, *restrict y = rp->y;
    double *restrict ax = acc, *restrict ay = acc + rp->npad;
    double pjx[SEG], pjy[SEG], pix[SEG], piy[SEG], tx[SEG], ty[SEG];
    memset(acc, 0, 2 * rp->npad * sizeof *acc);
    for (size_t j = r0; j < r1; j++) {
        const double xj = x[j], yj = y[j];
        const double *s = pp->s + pp->row_start[j] - j - 1; /* s[i]: pair (j, i) */
        const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : s;
        double lx[LANES] = {0}, ly[LANES] = {0};
        for (size_t i0 = j + 1; i0 < n; i0 += SEG) {
            const size_t cnt = n - i0 < SEG ? n - i0 : SEG;
            for (size_t q = 0; q < cnt; q++) {
                delayed_pos(k->hh, stride, lm2, j, s[i0 + q], &pjx[q], &pjy[q]);
                delayed_pos(k->hh, stride, lm2, i0 + q, st[i0 + q], &pix[q], &piy[q]);
            }
            for (size_t q = 0; q < cnt; q++) {
                const double dx = x[i0 + q] - pjx[q], dy = y[i0 + q] - pjy[q];
                const double ex = xj - pix[q], ey = yj - piy[q];
                const double g = pair_g(dx, dy, c, il), h = pair_g(ex, ey, c, il);
                ax[i0 + q] += g * dx;
                ay[i0 + q] += g * dy;
                tx[q] = h * ex;
                ty[q] = h * ey;
            }
            add_lanes(tx, cnt, lx);
            add_lanes(ty, cnt, ly);
        }
        ax[j] += tree8(lx);
        ay[j] += tree8(ly);
    }
}

typedef void rows_fn(const kctx *, size_t, size_t, double *);

#define DS__REP_PATH(name, attr, body)                                                             \
    attr static void name(const kctx *k, size_t r0, size_t r1, double *acc) {                      \
        body(k, r0, r1, acc);                                                                      \
    }
#define DS__NOATTR
DS__REP_PATH(cur_scalar, DS__NOATTR, rows_current_body)
DS__REP_PATH(del_scalar, DS__NOATTR, rows_delayed_body)
#if defined(__x86_64__) && defined(__GNUC__)
DS__REP_PATH(cur_avx2, __attribute__((target("avx2"))), rows_current_body)
DS__REP_PATH(del_avx2, __attribute__((target("avx2"))), rows_delayed_body)
DS__REP_PATH(cur_avx512, __attribute__((target("avx512f"))), rows_current_body)
DS__REP_PATH(del_avx512, __attribute__((target("avx512f"))), rows_delayed_body)
#endif

static rows_fn *kernel_for(int delayed) {
    switch (ds__cpu_isa()) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return delayed ? del_avx512 : cur_avx512;
    case DS__ISA_AVX2:
        return delayed ? del_avx2 : cur_avx2;
#endif
    default:
        return delayed ? del_scalar : cur_scalar;
    }
}

/* One evaluation's chunks (ds__chunks_run's context). */
typedef struct {
    ds__repulsion *rp;
    const kctx *k;
    rows_fn *rows;
    double *out;
} run_ctx;

static void rep_chunk(void *ctx, size_t c, int t) {
    const run_ctx *x = ctx;
    const ds__repulsion *rp = x->rp;
    (void)t;
    x->rows(x->k, rp->chunk_row[c], rp->chunk_row[c + 1], rp->partial + c * 2 * rp->npad);
}

/* Receivers [i0, i1): the chunks' sums in chunk order. */
static void rep_fold(void *ctx, size_t i0, size_t i1) {
    const run_ctx *x = ctx;
    const ds__repulsion *rp = x->rp;
    const size_t nc = rp->nchunks, np = rp->npad;
    for (size_t i = i0; i < i1; i++) {
        double sx = rp->partial[i], sy = rp->partial[np + i];
        for (size_t c = 1; c < nc; c++) {
            sx += rp->partial[c * 2 * np + i];
            sy += rp->partial[c * 2 * np + np + i];
        }
        x->out[2 * i] = sx;
        x->out[2 * i + 1] = sy;
    }
}

/* The chunks (in parallel, each into its partial sums) and their sum in chunk order. */
static void run_chunks(ds__repulsion *rp, const kctx *k, rows_fn *rows, double *out, int threads) {
    const size_t n = rp->n, np = rp->npad;
    if (rp->nchunks == 1) {
        rows(k, 0, n, rp->partial);
        for (size_t i = 0; i < n; i++) {
            out[2 * i] = rp->partial[i];
            out[2 * i + 1] = rp->partial[np + i];
        }
        return;
    }
    run_ctx x = {rp, k, rows, out};
    ds__chunks_run_fold(rp->nchunks, threads, rep_chunk, rep_fold, n, &x);
}

static void load_positions(ds__repulsion *rp, const double *r) {
    for (size_t i = 0; i < rp->n; i++) {
        rp->x[i] = r[2 * i];
        rp->y[i] = r[2 * i + 1];
    }
}

void ds__repulsion_current(ds__repulsion *rp, const double *r, double *out, int threads) {
    load_positions(rp, r);
    kctx k = {.rp = rp, .pp = NULL, .hh = NULL};
    run_chunks(rp, &k, kernel_for(0), out, threads);
}

void ds__repulsion_delayed(ds__repulsion *rp, const ds__pairs *pp, const double *hist, size_t head,
                           const double *r, double *out, int threads) {
    load_positions(rp, r);
    kctx k = {.rp = rp, .pp = pp, .hh = hist + 2 * head};
    run_chunks(rp, &k, kernel_for(1), out, threads);
}

/* ---------------------------------------------------------------- the coupling entry */

/* C_r >= 0 and l_r > 0, both finite, and the delayed form 0 or 1. */
static ds_status repulsion_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    *field = DS_PARAM_REPULSION;
    if (!isfinite(p->repulsion) || p->repulsion < 0.0)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "the repulsion strength must be finite and >= 0, got %g", p->repulsion);
    if (!isfinite(p->repulsion_length) || p->repulsion_length <= 0.0) {
        *field = DS_PARAM_REPULSION_LENGTH;
        return ds__say(msg, len, DS_ERR_INVALID,
                       "the repulsion length must be finite and > 0, got %g", p->repulsion_length);
    }
    if (p->repulsion_delayed != 0 && p->repulsion_delayed != 1)
        return ds__say(msg, len, DS_ERR_INVALID, "repulsion_delayed must be 0 or 1, got %g",
                       (double)p->repulsion_delayed);
    *field = DS_PARAM_NONE;
    return DS_OK;
}

static double repulsion_tau_bound(const ds_params *p, double bound) {
    (void)p;
    return bound;
}

/* The kernel's buffers and the force F_i, n * 2. */
static double repulsion_bytes(const ds_params *p, double stencils, double shorts) {
    (void)stencils;
    (void)shorts;
    return p->repulsion > 0.0 ? ds__repulsion_bytes(p->n) + (double)p->n * 2.0 * sizeof(double)
                              : 0.0;
}

static ds_status repulsion_create(ds_swarm *s, const ds_params *p) {
    if (!(p->repulsion > 0.0))
        return DS_OK;
    ds_status st = ds__repulsion_init(&s->rep, s->n, p->repulsion, p->repulsion_length);
    if (st != DS_OK)
        return st;
    return (s->frep = malloc(s->n * 2 * sizeof *s->frep)) ? DS_OK : DS_ERR_NOMEM;
}

static void repulsion_free(ds_swarm *s) {
    ds__repulsion_release(&s->rep);
    free(s->frep);
    s->frep = NULL;
}

const ds__coupling_ops ds__coupling_repulsion = {
    .name = "repulsion",
    .check = repulsion_check,
    .tau_bound = repulsion_tau_bound,
    .bytes = repulsion_bytes,
    .create = repulsion_create,
    .free = repulsion_free,
};
