/*
 * repulsion.h - the Morse repulsion of docs/model.md ("Repulsion"): on agent i
 *
 *     F_i = (1/N) sum_{j != i} (C_r / l_r) exp(-|r_ij| / l_r) r_ij / |r_ij|,
 *
 * with r_ij = r_i(t) - r_j(t) (current positions) or r_i(t) - r_j(t - tau_ij) (the delayed
 * position, interpolated from the history ring with the pair's own stencil, internal.h). A pair
 * at distance 0 exerts no force (the direction is undefined; the limit of the magnitude is
 * finite, and the collapsed states of docs/model.md stay exact solutions).
 *
 * Evaluation: each term is g(d) * r_ij with d = sqrt(x^2 + y^2) and
 * g(d) = (C_r / (l_r N)) * e(d * (1 / l_r)) / d, where e(x) is ds__exp_neg below (an accurate
 * polynomial exponential written with plain * and +, so that the compiler vectorises it and every
 * instruction-set path computes the same bits); g = 0 for d = 0 (and for a NaN d; the positions'
 * NaN still spreads through the attraction, and the step's divergence check sees it).
 *
 * Order of operations (fixed by n alone, so the result is bit-identical for any thread count and
 * on every path): rows j of the pairs (j < i) are grouped in chunks fixed by n; in a chunk, row j
 * adds its term to receiver i (i ascending) and accumulates its own row sum in 8 lanes (lane =
 * (i - j - 1) mod 8), which are added in the fixed tree ((l0 + l1) + (l2 + l3)) + ((l4 + l5) +
 * (l6 + l7)) and then to receiver j; the chunks' sums are added in chunk order. In the current
 * form the row's term is exactly the negated receiver's (F_ji = -F_ij bit for bit), so each pair
 * costs one exponential; the delayed form computes both directions.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_REPULSION_H
#define DS_REPULSION_H

#include "internal.h"

typedef struct {
    size_t n, npad;
    size_t nchunks;    /* fixed by n alone */
    size_t *chunk_row; /* nchunks + 1: rows [chunk_row[c], chunk_row[c + 1]) */
    double *x, *y;     /* npad: SoA copy of the receivers' positions r_i(t) */
    double *partial;   /* nchunks * 2 * npad: per chunk, x sums then y sums */
    double c;          /* C_r / (l_r N) */
    double il;         /* 1 / l_r */
} ds__repulsion;

/* Buffers for n agents; DS_ERR_NOMEM, or DS_ERR_INVALID for n < 2 or non-positive C_r, l_r. */
ds_status ds__repulsion_init(ds__repulsion *rp, size_t n, double c_r, double l_r);
void ds__repulsion_release(ds__repulsion *rp);
/* The bytes ds__repulsion_init allocates for n agents (for memory estimates). */
double ds__repulsion_bytes(size_t n);

/* out[2i..2i+1] = F_i from the current positions r (n x 2, interleaved). */
void ds__repulsion_current(ds__repulsion *rp, const double *r, double *out, int threads);
/* out[2i..2i+1] = F_i with r_ij = r_i - r_j(t_k - tau_ij): r the receivers' positions at the
 * evaluation index k (the predicted ones at the corrector), the sources' delayed positions from
 * the ring at the index in slot head, through the stencils of pp (the quadratic Lagrange
 * interpolant (w0 h0 + w1 h1) + w2 h2 of nodes k-m-2, k-m-1, k-m). */
void ds__repulsion_delayed(ds__repulsion *rp, const ds__pairs *pp, const double *hist, size_t head,
                           const double *r, double *out, int threads);

/* exp(-x) for x >= 0 (0 for x >= 708 or NaN): Cody-Waite reduction x = k ln2 - r', |r'| <=
 * ln2 / 2, and the degree-13 Taylor polynomial of exp(r') by Horner; maximum error measured at
 * 1.14 ulp against expl over 2e6 points of [0, 708), tested bound 4 ulp (tests/test_repulsion.c).
 * The
 * same function the kernels inline, exposed for that test. */
double ds__exp_neg(double x);

#endif /* DS_REPULSION_H */
