/*
 * kfloat.h - a float variant of the production long-pair kernel (ds__rows_avx512,
 * src/model/pairs_simd.h) for bench_kfloat, issue 29 item 2: what `--precision mixed` would cost.
 * A benchmark's header, not the library's; nothing here is called by the library.
 *
 * The kernel does the production kernel's work on a float copy of the history ring (the same
 * layout: agent j's 4 L floats at stride 4 L, every slot stored twice): the same stencils (the
 * quadratic Lagrange weights of ds__lagrange3 at nodes -2, -1, 0, computed in double from the
 * stored s = tau / dt and rounded to float once), the same 16-step blocks, symmetric delays, two
 * rows per pass over their common receivers, column tiles of 128 receivers, the lanes being the
 * block's time steps: a receiver's block of 16 steps of (x, y) is 32 floats, 2 zmm registers
 * (4 in double), its window of 2B + 4 = 36 floats 3 loads (the last masked to 4 floats) and the
 * stencil's nodes 1 and 2 are shifted from them (valignd by 2 and 4 floats). Every pair's terms
 * are float fused multiply-adds in 16-lane zmm registers.
 *
 * Accumulation: the float partial sums are flushed into double sums (exact conversion, double
 * additions) after at most `group` pairs: a receiver's float block sum after every `group` rows
 * (rows go two at a time; the flush comes once group - 1 or group rows have added to it), a row's
 * float sum after every `group` receivers and at the end of each tile. group = 0: no flush inside
 * a tile, every float chain runs over the whole tile (up to N - 1 pairs), the cheapest and least
 * accurate choice. Either way the output is the double block sum
 * acc (npad * 2B, zeroed first), as ds__rows_fn writes it.
 *
 * Error contract (the bench checks it against the double kernel): with u = 2^-24, a float chain
 * of g pairs (3 g fused multiply-adds on float weights and positions, each rounded once from its
 * double value) is within ((3 g + 2) u / (1 - (3 g + 2) u)) A of the exact sum of its terms,
 * where A is the sum of |w| |x| over its terms (Higham, "Accuracy and Stability of Numerical
 * Algorithms", 2nd ed., eq. 3.4 for the chain, plus 2 u for the rounded inputs); KFLOAT_BOUND
 * gives the coefficient, with one u more for the double sums of the chains and the double
 * kernel's own rounding (both below 1e-13 A at N <= 1000).
 *
 * Requires AVX-512F and FMA (the caller checks __builtin_cpu_supports); symmetric delays only
 * (pp->s_t NULL), stored stencils (pp->regen NULL).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_BENCH_KFLOAT_H
#define DS_BENCH_KFLOAT_H

#include "internal.h"

/* The buffers of the float kernel for pp: facc, npad * 2B floats (receivers' float block sums,
 * kept zero between flushes), rows, n * 2B doubles (the rows' double sums), both 64-byte aligned;
 * pw0, pw1, pw2, po2: every pair's float weights and doubled ring offset (zero for a short pair),
 * indexed as pp->s, for variant 3 (20 bytes a pair, built once by kfloat_buf_init). */
typedef struct {
    float *facc;
    double *rows;
    float *pw0, *pw1, *pw2;
    int64_t *po2;
} kfloat_buf;

/* 0 on success, -1 when out of memory (nothing then held). */
int kfloat_buf_init(kfloat_buf *b, const ds__pairs *pp);
void kfloat_buf_release(kfloat_buf *b);

/* The float kernel, rows [row0, row1) of pp (all receivers i > j), on the float ring histf, into
 * acc (npad * 2B doubles, overwritten), head0 as ds__rows_fn; group: 16 or 0 (see above; any
 * other nonzero value is taken as 16). variant: 0, the windows' nodes from unaligned loads, as
 * production; 1, from aligned loads and two-source permutes, which read whole 64-byte lines
 * around each window (histf must then be 64-byte aligned with 16 floats after its end inside the
 * buffer); 2, as 0 with each row's float sum in two chains (even and odd receivers, added
 * together before each flush: each half chain is shorter, so the bound below holds); 3, as 0
 * with the two-row passes reading the pairs' weights and offsets stored in b (pw0 ..) instead of
 * decoding them from pp->s each block (the same floats). */
void kfloat_rows(const ds__pairs *pp, const float *histf, size_t head0, size_t row0, size_t row1,
                 double *acc, kfloat_buf *b, int group, int variant);

/* The coefficient c of the bound |acc - exact| <= c u A of a float kernel with this group for n
 * agents (see "Error contract"): chains of g = group pairs at most, or n - 1 for group 0. */
double kfloat_bound(size_t n, int group);

/* The float ring's extra writes of one step: agent q's (x, y) = r[2q], r[2q + 1] rounded to
 * float into slots head and head + L of its ring in histf (stride 4 L floats), four agents per
 * zmm conversion, as the fused Heun pass (src/model/heun.c) writes the double ring. */
void kfloat_ring_write(const double *r, size_t n, size_t L, size_t head, float *histf);

/* The double ring's writes of one step in the same loop shape (two 16-byte stores per agent, as
 * heun.c), for comparison. */
void kfloat_ring_write_double(const double *r, size_t n, size_t L, size_t head, double *hist);

#endif
