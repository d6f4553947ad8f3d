/*
 * pairs_multi.h - the long-pair kernel of four tangent copies at once (pairs_multi.c): one pass
 * over the pairs' stencils applied to a copy-interleaved ring of the four, with the bits of four
 * ds__pairs_long calls on the copies' own rings.
 *
 * Layout (a "group" of DS__MULTI_COPIES = 4 copies, DS__MULTI_LANES = 8 doubles per slot):
 *   ring:  agent q's 2 L slots at ring + q ds__multi_stride(L), slot e at + 8 e, lane 2 c + d
 *          holding copy c's coordinate d (0: x, 1: y); slots e and e + L equal, as in a copy's
 *          ring (internal.h). 64-byte aligned.
 *   out:   receiver i's B = DS__BLOCK steps at out + i DS__MULTI_BLEN, step t at + 8 t, lane
 *          2 c + d: what ds__pairs_long leaves for copy c in block[2 B i + 2 t + d]. npad
 *          DS__MULTI_BLEN doubles, 64-byte aligned.
 * Every lane sees the operations of the portable path (pairs.c, ds__rows_scalar) in its order,
 * chunks folded in chunk order (ds_split_fold's additions), so each copy's sums are
 * ds__pairs_long's bits on every path and for any thread count (tests/test_pairs_multi.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_PAIRS_MULTI_H
#define DS_PAIRS_MULTI_H

#include "internal.h"

enum {
    DS__MULTI_COPIES = 4,
    DS__MULTI_LANES = 2 * DS__MULTI_COPIES,
    DS__MULTI_BLEN = DS__BLOCK * DS__MULTI_LANES /* doubles per receiver in out */
};

/* Doubles per agent in a group's ring: 2 L slots of 8. */
static inline size_t ds__multi_stride(size_t L) {
    return 2 * L * DS__MULTI_LANES;
}

/* Slots [e0, e1) (positions of the doubled ring, e1 <= 2 L) of every one of n agents of copy c
 * (0 .. 3) of the group: from the copy's own ring hist (internal.h's layout, 4 L doubles per
 * agent) into the group's ring. */
void ds__multi_ring_put(double *ring, const double *hist, size_t n, size_t L, size_t c, size_t e0,
                        size_t e1);

/* Whether ds__pairs_long_multi serves pp: stored stencils of every pair (no graph's links, no
 * regenerated or fixed stencils), one process, the chunks' fold not streamed. */
int ds__pairs_multi_ok(const ds__pairs *pp);

/* Doubles of the scratch ds__pairs_long_multi needs for pp: the row sums (n DS__MULTI_BLEN) and,
 * with more than one chunk, every chunk's partial sums (nchunks npad DS__MULTI_BLEN). */
size_t ds__pairs_multi_scratch(const ds__pairs *pp);

/* The long pairs' block sums of the group for evaluation indices from the ring's slot head0 on
 * (as ds__pairs_long(pp, hist, head0, threads) per copy) into out; scratch: 64-byte aligned,
 * ds__pairs_multi_scratch(pp) doubles. pp must pass ds__pairs_multi_ok. Path: ds__cpu_isa(). */
void ds__pairs_long_multi(const ds__pairs *pp, const double *ring, size_t head0, double *out,
                          double *scratch, int threads);

#endif /* DS_PAIRS_MULTI_H */
