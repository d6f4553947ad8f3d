/*
 * graph.h - communication graphs (graph.c: checks and generators) and the link kernel (links.c:
 * the delayed sum over the present links only). Internal to the model layer.
 *
 * A graph is held as in-lists: receiver i hears the sources src[start[i] .. start[i+1]), in
 * ascending order, never i itself, with weights w > 0 (absent links are not listed). The link
 * kernel turns it into the same time-block structure as the all-to-all kernel (internal.h): one
 * entry per unordered pair {j < i} with a link in at least one direction, in row j, receivers
 * ascending, each direction's Lagrange weights multiplied by its link weight A_ij once at create
 * time, so an absent pair costs nothing and a present one exactly what an all-to-all pair costs.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_GRAPH_H
#define DS_GRAPH_H

#include "internal.h"

typedef struct {
    size_t n;
    size_t *start; /* n + 1 */
    uint32_t *src; /* start[n] sources */
    double *w;     /* their weights A_ij > 0 */
    int symmetric; /* A_ij == A_ji for every pair (every random graph; a matrix when checked so) */
} ds__graph;

/* The graph fields of p (those of p->graph's kind only) and p->normalize: DS_PARAM_GRAPH with a
 * reason naming the key ("p: must be in [0, 1], got 2"), or DS_PARAM_NORMALIZE. A random
 * regular graph is drawn here, to know that the pairing algorithm succeeds (O(n k)). */
ds_status ds__graph_check(const ds_params *p, ds_param_id *field, char *msg, size_t len);

/* p's graph for p->graph != DS_GRAPH_ALL (p passed ds__graph_check): DS_OK, DS_ERR_NOMEM, or
 * DS_ERR_INVALID (a random regular graph not found, with the reason in msg). */
ds_status ds__graph_build(const ds_params *p, ds__graph *g, char *msg, size_t len);
void ds__graph_release(ds__graph *g);

/* Expected number of directed links of p's graph (n (n - 1) for all), for memory estimates. */
double ds__graph_expected_links(const ds_params *p);

/* ---------------------------------------------------------------- the link kernel */

typedef struct {
    size_t nent;       /* entries: pairs {j < i} with a present direction whose delay is long
                          (m >= B); the others are only in the short list of the ds__pairs */
    size_t *row_start; /* n + 1: the entries of row j */
    uint32_t *recv;    /* i of each entry */
    int64_t *o2;       /* doubled ring offset 2 (L - 2 - m_ij) of direction j -> i */
    int64_t *o2t;      /* of direction i -> j; NULL when both directions share stencil and weight */
    double *w;         /* 3 per entry: A_ij times the Lagrange weights of nodes -2, -1, 0; zeros
                          (at offset 0) for an absent or short direction */
    double *wt;        /* the same for i -> j (A_ji); NULL as o2t */
    size_t *cursor;    /* n: the kernel's per-row position while it walks the column tiles */
    size_t nlinks;     /* present directed links */
} ds__links;

/* Fills pp's block buffers, chunks, short and zero lists (pp->s stays NULL: ds__pairs_long must
 * not be called on it) and lk's entries for graph g: tau(ctx, i, j) is called for the present
 * links only. symmetric: tau_ij = tau_ji. *delay_mean gets the mean delay over the present
 * directed links (NaN without links). Chunks follow the same rule as ds__pairs_init applied to
 * the pairs with a link, so the complete graph with unit weights gives the all-to-all kernel's
 * bits. DS_ERR_INVALID for a NaN, negative or too long delay, DS_ERR_NOMEM. */
ds_status ds__links_init(ds__pairs *pp, ds__links *lk, const ds__graph *g, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                         double *delay_mean);
void ds__links_release(ds__links *lk);

/* The long links' sums for the indices e0 .. e0 + B - 1 into pp->block, as ds__pairs_long: the
 * same order of operations per output as the all-to-all kernel restricted to the present links,
 * explicit fused multiply-adds, identical bits on every instruction-set path and thread count. */
void ds__links_long(ds__pairs *pp, ds__links *lk, const double *hist, size_t head0, int threads);

/* Bytes ds__links_init allocates for `links` directed links on n agents (estimate). */
double ds__links_bytes(size_t n, double links, int symmetric);

#endif /* DS_GRAPH_H */
