/*
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * sweep_basics.c - the leaves the sweep's other files share and that call none of them: the
 * spec's defaults, the clock, the FNV-1a hash of the signature, the shortest round-trip decimal
 * of a double, and a plan's point index over its axes (sigma fastest, then mu, a, N, then the
 * extra axes). Apart so that sweep_spec.c, sweep_model.c and sweep_signature.c use them without
 * a circle of calls.
 */
#include "sweep_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

ds_sweep_spec ds_sweep_spec_default(void) {
    ds_sweep_spec s;
    memset(&s, 0, sizeof s);
    s.realizations = 100;
    s.ics = 1;
    s.seed = 1;
    s.delay_seed = 1;
    s.box = 1.0;
    s.dt = 0.01;
    s.t_end = 300.0;
    s.window_t1 = s.window_t2 = -1.0;
    s.delay_min = 0.0;
    s.delay_max = INFINITY;
    s.classify = ds_classify_params_default();
    s.model = ds_params_default();
    return s;
}

double ds__sweep_clock(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

uint64_t ds__fnv(const void *data, size_t n, uint64_t h) {
    const unsigned char *p = data;
    for (size_t k = 0; k < n; k++) {
        h ^= p[k];
        h *= 0x100000001b3ull;
    }
    return h;
}

void ds__format_double(double v, char *buf, size_t len) {
    for (int digits = 15; digits < 17; digits++) {
        snprintf(buf, len, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            return;
    }
    snprintf(buf, len, "%.17g", v);
}

uint64_t ds__sweep_axis_len(const ds_sweep *sw, size_t q) {
    const size_t lens[DS__AXES] = {sw->spec.n_agents, sw->spec.n_coupling, sw->spec.n_mu,
                                   sw->spec.n_sigma};
    if (q >= DS__AXES)
        return sw->xaxes[q - DS__AXES].count;
    return lens[q] ? lens[q] : 1; /* an empty mu or sigma axis: one point */
}

void ds__sweep_point_index(const ds_sweep *sw, uint64_t point, uint64_t *idx) {
    /* sigma varies fastest, then mu, a, N, then the extra axes in order. */
    static const int order[DS__AXES] = {3, 2, 1, 0};
    for (int q = 0; q < DS__AXES; q++) {
        uint64_t len = ds__sweep_axis_len(sw, (size_t)order[q]);
        idx[order[q]] = point % len;
        point /= len;
    }
    for (size_t k = 0; k < sw->spec.n_axes; k++) {
        idx[DS__AXES + k] = point % sw->xaxes[k].count;
        point /= sw->xaxes[k].count;
    }
}
