/*
 * kvariants.h - the AVX-512F long-pair kernel's variants that bench_kvariants times against the
 * production kernel (ds__rows_avx512): each is pairs_simd.h compiled by variant.c with its own
 * DS__SIMD_NODES (how the stencil's nodes 1 and 2 are formed: 0 shifted from neighbouring
 * loads, 1 all loaded, 2 node 2 loaded, 3 node 1 loaded, 4 aligned loads and a
 * permute to node 0, shifts to nodes 1 and 2) and DS__SIMD_ROW2 (1: two rows per pass
 * over the receivers, as production; 0: one, the kernel before; variant 0 is that kernel); the last
 * field 1 for AVX-512F, 0 for AVX2+FMA (variant 9: the AVX2 kernel with two rows, dropped, against
 * ds__rows_avx2; nodes variants are AVX-512 only). Same signature and contract as ds__rows_fn
 * (internal.h); every variant is meant to give the production kernel's bits, which bench_kvariants
 * checks. A benchmark's header, not the library's.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_BENCH_KVARIANTS_H
#define DS_BENCH_KVARIANTS_H

#include "internal.h"

#define DS__KVAR_LIST(X)                                                                           \
    X(0, 0, 0, 1)                                                                                  \
    X(1, 1, 0, 1)                                                                                  \
    X(2, 2, 0, 1)                                                                                  \
    X(3, 3, 0, 1)                                                                                  \
    X(4, 4, 0, 1) X(5, 1, 1, 1) X(6, 2, 1, 1) X(7, 3, 1, 1) X(8, 4, 1, 1) X(9, 0, 1, 0)

#define DS__KVAR_DECL(id, nodes, row2, w512)                                                       \
    void kvar_rows_##id(const ds__pairs *pp, const double *hist, size_t head0, size_t r0,          \
                        size_t r1, double *acc);                                                   \
    void kvar_tiles_##id(const ds__pairs *pp, const double *hh, size_t q0, size_t q1, double *out);
DS__KVAR_LIST(DS__KVAR_DECL)

#endif
