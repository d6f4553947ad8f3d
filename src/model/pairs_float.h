/*
 * pairs_float.h - the long pairs' block sums of one tangent copy from a float copy of its ring
 * (pairs_float.c): the tangent copies' kernel where it serves (lyapunov.c), the swarm's own sums
 * staying in double.
 *
 * Layouts: the float ring is a copy's double ring (internal.h: agent q's 2 L slots of (x, y) at
 * q 4 L, slots e and e + L equal) rounded to float, element for element; out is a block buffer as
 * ds__pairs_long writes it (npad 2B doubles, out[2B i + 2t + d]); scratch is 64-byte aligned,
 * ds__pairs_float_scratch doubles.
 *
 * What is computed: for each receiver i, step t of the block and coordinate d, the sum over the
 * long pairs (m >= B) of the quadratic Lagrange stencil's three nodes, each weight computed in
 * double as ds__lagrange3 and rounded to float once, times the float ring's values, by float
 * fused multiply-adds in chains of at most DS__FLOAT_FLUSH pairs (48 fused multiply-adds), each
 * chain's float sum then added in double: a receiver's chain runs over at most 16 rows, a row's
 * over at most 16 receivers. The order of every chain and of the double additions is fixed by
 * the pairs alone (column tiles of 128 receivers, rows ascending two at a time, chunks folded in
 * chunk order), and the paths (portable C, AVX2 + FMA, AVX-512F) do the
 * same roundings in it: the same bits on every path and for any thread count
 * (tests/test_pairs_float.c).
 *
 * Error contract: with u = 2^-24 and A the sum of |w| |x| over an output's terms (the double
 * weights and ring values), |out - exact sum| <= ds__pairs_float_bound() u A + 4.25 n 2^-150:
 * Higham's bound for a chain of 3 g fused multiply-adds (eq. 3.4 of "Accuracy and Stability of
 * Numerical Algorithms", 2nd ed.), 2 u for the inputs rounded to float, and u more for the
 * chains' double additions; the last term for float underflow (2^-150 for each of a pair's 3
 * fused multiply-adds, and 1.25 2^-150 for its ring values rounded below float's normal range;
 * the weights cannot underflow).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_PAIRS_FLOAT_H
#define DS_PAIRS_FLOAT_H

#include "internal.h"

enum { DS__FLOAT_FLUSH = 16 };

/* Whether ds__pairs_long_float serves pp: stored symmetric stencils of every pair (no graph's
 * links, no regenerated, fixed or directed stencils), one process, n >= 2. */
int ds__pairs_float_ok(const ds__pairs *pp);

/* Buffers of float and partial sums for pp on `threads` threads (0: OpenMP's default): one per
 * chunk, or, where the chunks' fold is streamed (pp->stream, as ds__pairs_long streams it), one
 * per thread of the pair sum. */
size_t ds__pairs_float_buffers(const ds__pairs *pp, int threads);

/* Doubles of the scratch for pp with nbuf buffers: the rows' double sums (n 2B), and per buffer
 * the receivers' float sums (npad 2B floats) and, with more than one chunk, the partial sums
 * (npad 2B). */
size_t ds__pairs_float_scratch(const ds__pairs *pp, size_t nbuf);

/* The coefficient c of the error contract: (3 g + 2) / (1 - (3 g + 2) u) + 1, g = 16. */
double ds__pairs_float_bound(void);

/* The float ring of n agents (nf = n 4 L values) from the double ring hist: every value rounded. */
void ds__float_ring_put(float *fring, const double *hist, size_t nf);

/* The long pairs' block sums for evaluation indices from the ring's slot head0 on into out, with
 * the scratch of nbuf buffers (ds__pairs_float_buffers at most when the fold is not streamed,
 * any nbuf >= 1 when it is: the threads are then at most nbuf, whatever `threads` says, and
 * the bits are the same). pp must pass ds__pairs_float_ok. Path: ds__cpu_isa(). Nothing here
 * can fail. */
void ds__pairs_long_float(const ds__pairs *pp, const float *fring, size_t head0, double *out,
                          double *scratch, size_t nbuf, int threads);

#endif /* DS_PAIRS_FLOAT_H */
