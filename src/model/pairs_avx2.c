/*
 * pairs_avx2.c - the pair-sum kernel for CPUs with AVX2 (body in pairs_simd.h). Enabled per
 * function with a target attribute, so the library's baseline stays generic x86-64; chosen at
 * run time by ds__cpu_isa (cpu.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define DS__SIMD_TARGET "avx2,fma"
#define DS__SIMD_NAME ds__rows_avx2
#define DS__TILES_NAME ds__tiles_avx2
#define DS__SIMD_W512 0
/* One row per pass: two rows' sums are 16 of the 16 ymm registers (measured 4% slower,
 * bench_kvariants, docs/benchmarks.md). */
#define DS__SIMD_ROW2 0
#include "pairs_simd.h"
#endif
