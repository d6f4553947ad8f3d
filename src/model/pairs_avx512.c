/*
 * pairs_avx512.c - the pair-sum kernel for CPUs with AVX-512F (body in pairs_simd.h): stencils
 * are decoded eight at a time in zmm registers, and symmetric rows are taken two at a time
 * (DS__SIMD_ROW2, the default). Enabled per function with a target attribute, so
 * the library's baseline stays generic x86-64; chosen at run time by ds__cpu_isa (cpu.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define DS__SIMD_TARGET "avx512f,fma"
#define DS__SIMD_NAME ds__rows_avx512
#define DS__TILES_NAME ds__tiles_avx512
#define DS__SIMD_W512 1
#include "pairs_simd.h"
#endif
