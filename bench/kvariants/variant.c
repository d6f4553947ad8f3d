/*
 * variant.c - one variant of the AVX-512F long-pair kernel for bench_kvariants: pairs_simd.h with
 * DS__KVAR (the variant's number), DS__SIMD_NODES, DS__SIMD_ROW2 and DS__KVAR_W512 given by CMake
 * (kvariants.h lists them). Compiled once per variant.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "kvariants.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define DS__KCAT2(a, b) a##b
#define DS__KCAT(a, b) DS__KCAT2(a, b)
#if DS__KVAR_W512
#define DS__SIMD_TARGET "avx512f,fma"
#else
#define DS__SIMD_TARGET "avx2,fma"
#endif
#define DS__SIMD_NAME DS__KCAT(kvar_rows_, DS__KVAR)
#define DS__TILES_NAME DS__KCAT(kvar_tiles_, DS__KVAR)
#define DS__SIMD_W512 DS__KVAR_W512
#include "pairs_simd.h"
#endif
