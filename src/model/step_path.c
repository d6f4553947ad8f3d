/*
 * step_path.c - which path the Heun step takes (tests force one, ds__swarm_force_step) and the
 * instruction set of the fused step and of the window's sums: read by the step (step.c) and the
 * observables (observe.c) alike.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"

static int step_path = -1; /* ds__swarm_force_step (DS__STEP_*): -1 automatic */

int ds__swarm_force_step(int path) {
    if (path < -1 || path > DS__STEP_FUSED_AVX512 ||
        (path > DS__STEP_TWO_PASS && !ds__heun_available()) ||
        (path == DS__STEP_FUSED_AVX2 && !ds__heun_isa_supported(DS__ISA_AVX2)) ||
        (path == DS__STEP_FUSED_AVX512 && !ds__heun_isa_supported(DS__ISA_AVX512)))
        return 0;
    step_path = path;
    return 1;
}

/* The instruction set of the fused step and the window's sums: the forced path's, or the best. */
int ds__step_isa(void) {
    return step_path == DS__STEP_FUSED_SSE2     ? DS__ISA_SCALAR
           : step_path == DS__STEP_FUSED_AVX2   ? DS__ISA_AVX2
           : step_path == DS__STEP_FUSED_AVX512 ? DS__ISA_AVX512
                                                : ds__heun_isa();
}

int ds__step_path(void) {
    return step_path;
}
