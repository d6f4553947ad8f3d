/*
 * cpu.c - the one place that decides which instruction-set path the kernels take: what this CPU
 * supports (asked once, through the compiler's CPU detection), the path every kernel uses (the
 * best supported one, or the one tests and benchmarks force) and the fused Heun step's own path,
 * which needs no FMA. Every kernel asks here: the pair sums (pairs.c, links.c), the repulsion,
 * the signal-speed sum, the draws of a row of pairs (rng.c) and the fused step (heun.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdatomic.h>

enum { F_AVX2 = 1, F_AVX512F = 2, F_FMA = 4, F_KNOWN = 8 };

/* The CPU's features, detected on the first call (threads may race to store the same value). */
static unsigned features(void) {
    static _Atomic unsigned known;
    unsigned f = atomic_load_explicit(&known, memory_order_relaxed);
    if (f)
        return f;
    f = F_KNOWN;
#if defined(__x86_64__) && defined(__GNUC__)
    f |= __builtin_cpu_supports("avx2") ? F_AVX2 : 0;
    f |= __builtin_cpu_supports("avx512f") ? F_AVX512F : 0;
    f |= __builtin_cpu_supports("fma") ? F_FMA : 0;
#endif
    atomic_store_explicit(&known, f, memory_order_relaxed);
    return f;
}

/* Whether the CPU has path isa's vector extension, and FMA too when fma is set. */
static int has(int isa, int fma) {
    const unsigned f = features();
    if (fma && isa != DS__ISA_SCALAR && !(f & F_FMA))
        return 0;
    switch (isa) {
    case DS__ISA_SCALAR:
        return 1;
    case DS__ISA_AVX2:
        return (f & F_AVX2) != 0;
    case DS__ISA_AVX512:
        return (f & F_AVX512F) != 0;
    default:
        return 0;
    }
}

static int forced_isa = -1;

int ds__cpu_isa_supported(int isa) {
    return has(isa, 1);
}

int ds__cpu_force_isa(int isa) {
    if (isa >= 0 && !ds__cpu_isa_supported(isa))
        return 0;
    forced_isa = isa;
    return 1;
}

int ds__cpu_isa(void) {
    if (forced_isa >= 0)
        return forced_isa;
    for (int isa = DS__ISA_COUNT - 1; isa > 0; isa--)
        if (ds__cpu_isa_supported(isa))
            return isa;
    return DS__ISA_SCALAR;
}

int ds__cpu_step_isa_supported(int isa) {
    return has(isa, 0);
}

int ds__cpu_step_isa(void) {
    return has(DS__ISA_AVX512, 0) ? DS__ISA_AVX512
           : has(DS__ISA_AVX2, 0) ? DS__ISA_AVX2
                                  : DS__ISA_SCALAR;
}

const char *ds__cpu_isa_name(int isa) {
    static const char *const names[] = {"portable C", "AVX2+FMA", "AVX-512F"};
    return isa >= 0 && isa < DS__ISA_COUNT ? names[isa] : "unknown";
}
