/*
 * short_pairs.c - the lists of short directed pairs (m < B, internal.h) that every pair sum
 * keeps for its step-by-step part: the all-to-all stencils (pairs.c), the regenerated ones
 * (pairs_regen.c), a graph's links (links.c) and the switching delays (switching.c, which
 * rebuilds its list in place at every block start: ds__short_rebuild). Entries by
 * receiver in the order the caller gives them (its sources ascending), each with its doubled
 * ring offset 2 (L - 2 - m) and three Lagrange weights, and the zero list of those with m = 0.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

struct ds__short_sink {
    ds__pairs *pp;
    size_t *fill; /* pass 1: the next entry of each receiver */
    int pass;
};

void ds__short_stencil(ds__pairs *pp, size_t e, double s, double a) {
    const int32_t m = (int32_t)s; /* s >= 0: truncation is floor */
    double w[3];
    ds__lagrange3(s - (double)m, w);
    pp->short_off[e] = 2 * (int64_t)((int32_t)pp->L - 2 - m);
    for (int c = 0; c < 3; c++)
        pp->short_w[3 * e + c] = w[c] * a;
}

void ds__short_zeros(ds__pairs *pp) {
    const int64_t o0 = 2 * (int64_t)((int32_t)pp->L - 2);
    size_t z = 0;
    for (size_t r = 0; r < pp->n; r++)
        for (size_t e = pp->short_start[r]; e < pp->short_start[r + 1]; e++)
            if (pp->short_off[e] == o0) {
                pp->zero_recv[z] = (uint32_t)r;
                pp->zero_src[z] = pp->short_src[e];
                pp->zero_w[z] = pp->short_w[3 * e + 2];
                z++;
            }
    pp->nzero = z;
}

void ds__short_add(ds__short_sink *sink, size_t recv, size_t src, double s, double a) {
    ds__pairs *pp = sink->pp;
    if (sink->pass == 0) {
        pp->short_start[recv + 1]++;
        pp->nzero += (int32_t)s == 0;
        return;
    }
    const size_t e = sink->fill[recv]++;
    pp->short_src[e] = (uint32_t)src;
    ds__short_stencil(pp, e, s, a);
}

/* After the counting pass: the starts, and each receiver's first entry in fill. */
static void starts(ds__pairs *pp, size_t *fill) {
    const size_t n = pp->n;
    for (size_t r = 0; r < n; r++)
        pp->short_start[r + 1] += pp->short_start[r];
    memcpy(fill, pp->short_start, n * sizeof *fill);
    pp->nshort = pp->short_start[n];
}

/* After the counting pass: the starts and the arrays. */
static ds_status allocate(ds__pairs *pp, size_t *fill) {
    starts(pp, fill);
    const size_t ns = pp->nshort ? pp->nshort : 1, nz = pp->nzero ? pp->nzero : 1;
    pp->short_src = malloc(ns * sizeof *pp->short_src);
    pp->short_off = malloc(ns * sizeof *pp->short_off);
    pp->short_w = malloc(3 * ns * sizeof *pp->short_w);
    pp->zero_recv = malloc(nz * sizeof *pp->zero_recv);
    pp->zero_src = malloc(nz * sizeof *pp->zero_src);
    pp->zero_w = malloc(nz * sizeof *pp->zero_w);
    return pp->short_src && pp->short_off && pp->short_w && pp->zero_recv && pp->zero_src &&
                   pp->zero_w
               ? DS_OK
               : DS_ERR_NOMEM;
}

ds_status ds__short_build(ds__pairs *pp, ds__short_pass_fn *pass, const void *ctx) {
    ds__short_sink sink = {pp, calloc(pp->n + 1, sizeof *sink.fill), 0};
    ds_status st = DS_ERR_NOMEM;
    pp->nshort = pp->nzero = 0;
    pp->short_start = calloc(pp->n + 1, sizeof *pp->short_start);
    if (pp->short_start && sink.fill) {
        pass(ctx, &sink);
        if ((st = allocate(pp, sink.fill)) == DS_OK) {
            sink.pass = 1;
            pass(ctx, &sink);
            ds__short_zeros(pp);
        }
    }
    free(sink.fill);
    return st;
}

void ds__short_rebuild(ds__pairs *pp, size_t *fill, ds__short_pass_fn *pass, const void *ctx) {
    ds__short_sink sink = {pp, fill, 0};
    pp->nshort = pp->nzero = 0;
    memset(pp->short_start, 0, (pp->n + 1) * sizeof *pp->short_start);
    pass(ctx, &sink);
    starts(pp, fill);
    sink.pass = 1;
    pass(ctx, &sink);
    ds__short_zeros(pp);
}
