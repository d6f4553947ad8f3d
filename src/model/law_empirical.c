/*
 * law_empirical.c - the continuous empirical law of M >= 2 measured delays x_0 <= ... <= x_{M-1}
 * (sorted ascending): the cdf is linear between the sorted samples and passes through
 * (x_k, k / (M - 1)) at every sample that is not tied, so the density is piecewise constant and
 * sampling by inversion interpolates between neighbouring samples. Ties (laws.h, ds__emp_next):
 * a group of equal samples is one knot at the mean of its indices (0 for the smallest value,
 * M - 1 for the largest), so no zero-width piece carries mass and the law has no atoms.
 *
 * pdf, cdf and quantile cost O(log M) (binary searches for a tie group's ends); along a run of
 * draws (ds__delay_row) the quantile is O(1) a draw through a table built in O(M) per run, the
 * same bits; mean, variance and cells walk the knots.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* First index of the tie group of index k. */
static size_t group_first(const double *x, size_t k) {
    size_t lo = 0, hi = k; /* x[hi] == x[k]; find the smallest such index */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (x[mid] < x[k])
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Last index of the tie group of index k. */
static size_t group_last(const double *x, size_t n, size_t k) {
    size_t lo = k, hi = n - 1;
    while (lo < hi) {
        size_t mid = hi - (hi - lo) / 2;
        if (x[mid] > x[k])
            hi = mid - 1;
        else
            lo = mid;
    }
    return lo;
}

static double rank_of(size_t f, size_t l, size_t n) {
    return f == 0 ? 0.0 : l == n - 1 ? (double)(n - 1) : 0.5 * ((double)f + (double)l);
}

/* The number of samples <= t. */
static size_t count_le(const double *x, size_t n, double t) {
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (x[mid] <= t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

int ds__emp_next(const ds_delay_dist *d, size_t *k, double *v, double *rank) {
    const double *x = d->samples;
    size_t n = d->nsamples, f = *k;
    if (f >= n)
        return 0;
    size_t l = f;
    while (l + 1 < n && x[l + 1] == x[f])
        l++;
    *v = x[f];
    *rank = rank_of(f, l, n);
    *k = l + 1;
    return 1;
}

/* The piece [x[k], x[k + 1]] with x[k] < x[k + 1], as its ends' ranks. */
static void piece_ranks(const ds_delay_dist *d, size_t k, double *ra, double *rb) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    *ra = rank_of(group_first(x, k), k, n);
    *rb = rank_of(k + 1, group_last(x, n, k + 1), n);
}

static double emp_pdf(const ds_delay_dist *d, double t) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    if (!(t >= x[0] && t <= x[n - 1]))
        return 0.0;
    /* The piece holding t: its left end is the last sample <= t (the last piece at the max). */
    size_t k = t == x[n - 1] ? group_first(x, n - 1) - 1 : count_le(x, n, t) - 1;
    double ra, rb;
    piece_ranks(d, k, &ra, &rb);
    return (rb - ra) / ((double)(n - 1) * (x[k + 1] - x[k]));
}

static double emp_cdf(const ds_delay_dist *d, double t) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    if (!(t > x[0]))
        return 0.0;
    if (t >= x[n - 1])
        return 1.0;
    size_t k = count_le(x, n, t) - 1;
    double ra, rb;
    piece_ranks(d, k, &ra, &rb);
    return (ra + (t - x[k]) / (x[k + 1] - x[k]) * (rb - ra)) / (double)(n - 1);
}

/* With t = u (M - 1): the knot of index k0 = floor(t) has rank R; the piece holding rank t is the
 * one after that knot if t >= R, else the one before it. */
static double emp_quantile(const ds_delay_dist *d, double u) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    double t = u * (double)(n - 1);
    size_t k0 = (size_t)t;
    if (k0 > n - 2)
        k0 = n - 2;
    size_t f = group_first(x, k0), l = group_last(x, n, k0);
    double r = rank_of(f, l, n);
    size_t ia, ib; /* a sample index of each end */
    if ((t >= r && l < n - 1) || f == 0) {
        ia = k0;
        ib = l + 1;
    } else {
        ia = f - 1;
        ib = k0;
    }
    double ra = rank_of(group_first(x, ia), group_last(x, n, ia), n);
    double rb = rank_of(group_first(x, ib), group_last(x, n, ib), n);
    double s = (t - ra) / (rb - ra);
    s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    return x[ia] + s * (x[ib] - x[ia]);
}

/* emp_quantile along a run through a table built once per run in O(M) (first and last index of
 * every tie group by two linear passes, no binary search): for each k0 in [0, M - 2] the knot's
 * rank r and the two pieces emp_quantile may pick, the one before the knot (entry 2 k0) and the
 * one after it (2 k0 + 1), each as its ends' ranks ra, rb - ra and values x[ia], x[ib] - x[ia];
 * a side that emp_quantile never picks (f = 0: always after; l = M - 1: always before) repeats
 * the other, and r is then -inf or +inf. A draw is then one comparison t >= r and the same
 * operations as emp_quantile on the same operands (rb - ra and x[ib] - x[ia] are formed once
 * instead of per draw, the same correctly rounded differences), so the same bits. Runs shorter
 * than M / 4 (the table would cost more than the searches) and a failed allocation take the
 * per-draw path. */
typedef struct {
    double ra, dr, xa, dx;
} emp_piece;

static void emp_side(const double *x, const size_t *first, const size_t *last, size_t n, size_t ia,
                     size_t ib, emp_piece *e) {
    double ra = rank_of(first[ia], last[ia], n), rb = rank_of(first[ib], last[ib], n);
    *e = (emp_piece){ra, rb - ra, x[ia], x[ib] - x[ia]};
}

static void emp_table(const ds_delay_dist *d, size_t *first, double *thr, emp_piece *pc) {
    const double *x = d->samples;
    size_t n = d->nsamples, *last = first + n;
    for (size_t k = 0; k < n; k++)
        first[k] = k > 0 && x[k] == x[k - 1] ? first[k - 1] : k;
    for (size_t k = n; k-- > 0;)
        last[k] = k + 1 < n && x[k] == x[k + 1] ? last[k + 1] : k;
    for (size_t k0 = 0; k0 + 1 < n; k0++) {
        size_t f = first[k0], l = last[k0];
        emp_piece *before = &pc[2 * k0], *after = &pc[2 * k0 + 1];
        if (f == 0) { /* emp_quantile's test is true whatever t */
            thr[k0] = -INFINITY;
            emp_side(x, first, last, n, k0, l + 1, after);
            *before = *after;
        } else if (l == n - 1) { /* false whatever t */
            thr[k0] = INFINITY;
            emp_side(x, first, last, n, f - 1, k0, before);
            *after = *before;
        } else {
            thr[k0] = rank_of(f, l, n);
            emp_side(x, first, last, n, f - 1, k0, before);
            emp_side(x, first, last, n, k0, l + 1, after);
        }
    }
}

static void emp_quantile_run(const ds_delay_dist *d, double *x, size_t n) {
    size_t m = d->nsamples;
    void *mem =
        n >= m / 4 ? malloc(2 * m * sizeof(size_t) + m * sizeof(double) + 2 * m * sizeof(emp_piece))
                   : NULL;
    if (!mem) {
        for (size_t k = 0; k < n; k++)
            x[k] = emp_quantile(d, x[k]);
        return;
    }
    size_t *first = mem;
    double *thr = (double *)(first + 2 * m);
    emp_piece *pc = (emp_piece *)(thr + m);
    emp_table(d, first, thr, pc);
    const double top = (double)(m - 1);
    for (size_t k = 0; k < n; k++) {
        double t = x[k] * top;
        size_t k0 = (size_t)t;
        if (k0 > m - 2)
            k0 = m - 2;
        const emp_piece *e = &pc[2 * k0 + (t >= thr[k0])];
        double s = (t - e->ra) / e->dr;
        s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
        x[k] = e->xa + s * e->dx;
    }
    free(mem);
}

/* Walks the pieces from the tie group of index start: fn(ctx, a, b, mass) for each [a, b] with
 * its mass, until fn returns nonzero. */
static void each_piece(const ds_delay_dist *d, size_t start,
                       int (*fn)(void *ctx, double a, double b, double mass), void *ctx) {
    size_t k = group_first(d->samples, start);
    double va, ra, vb, rb, scale = 1.0 / (double)(d->nsamples - 1);
    if (!ds__emp_next(d, &k, &va, &ra))
        return;
    while (ds__emp_next(d, &k, &vb, &rb)) {
        if (fn(ctx, va, vb, (rb - ra) * scale))
            return;
        va = vb;
        ra = rb;
    }
}

typedef struct {
    double mean, acc;
} moment_acc;

static int add_mean(void *ctx, double a, double b, double mass) {
    ((moment_acc *)ctx)->acc += mass * 0.5 * (a + b);
    return 0;
}

/* The centred second moment of a uniform piece: (mid - mean)^2 + width^2 / 12. */
static int add_var(void *ctx, double a, double b, double mass) {
    moment_acc *m = ctx;
    double c = 0.5 * (a + b) - m->mean, w = b - a;
    m->acc += mass * (c * c + w * w / 12.0);
    return 0;
}

static double emp_mean(const ds_delay_dist *d) {
    moment_acc m = {0.0, 0.0};
    each_piece(d, 0, add_mean, &m);
    return m.acc;
}

static double emp_variance(const ds_delay_dist *d) {
    moment_acc m = {emp_mean(d), 0.0};
    each_piece(d, 0, add_var, &m);
    return m.acc;
}

static ds_status emp_check(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    if (!x || n < 2)
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "samples: at least 2 measured delays are needed, got %zu",
                            x ? n : (size_t)0);
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(x[k]) || x[k] < 0.0)
            return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                                "samples: delay %zu is %g; every delay must be finite and >= 0", k,
                                x[k]);
        if (k > 0 && x[k] < x[k - 1])
            return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                                "samples: must be sorted ascending, but delay %zu (%g) is below "
                                "the one before it (%g)",
                                k, x[k], x[k - 1]);
    }
    if (x[0] == x[n - 1])
        return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                            "samples: all %zu delays are equal (%g): that is the fixed law", n,
                            x[0]);
    return ds__law_check_moments(&ds__law_empirical, d, field, msg, len, "samples");
}

typedef struct {
    double c, e, mass, m1;
} cell_acc;

static int add_cell(void *ctx, double a, double b, double mass) {
    cell_acc *q = ctx;
    if (a >= q->e)
        return 1;
    double lo = fmax(a, q->c), hi = fmin(b, q->e);
    if (!(hi > lo))
        return 0;
    double part = mass * ((hi - lo) / (b - a));
    q->mass += part;
    q->m1 += part * 0.5 * (lo + hi);
    return 0;
}

static void emp_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    const double *x = d->samples;
    size_t n = d->nsamples;
    cell_acc q = {c, e, 0.0, 0.0};
    if (e > c && e > x[0] && c < x[n - 1]) {
        size_t k = count_le(x, n, c);
        each_piece(d, k > 0 ? k - 1 : 0, add_cell, &q);
    }
    *mass = q.mass;
    *m1 = q.m1;
}

static double emp_bound(const ds_delay_dist *d, double draws) {
    (void)draws;
    return d->samples[d->nsamples - 1];
}

const ds__law ds__law_empirical = {emp_pdf,          emp_cdf,   emp_quantile, emp_mean,
                                   emp_variance,     emp_check, emp_cell,     emp_bound,
                                   emp_quantile_run, NULL,      NULL};
