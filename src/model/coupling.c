/*
 * coupling.c - the table of the couplings beside the all-to-all pair sum (coupling.h) and the
 * loops over it that the checks (params.c), the delay bound and the memory estimate (budget.c)
 * and the swarm's creation and release (swarm.c) use. A new coupling is one entry in its module
 * and one line here.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "coupling.h"

/* The order of the checks (the first failure is the one named) and of the creation: the graph's
 * links replace the pair stencils before the time-varying delays and the signal speed, which
 * take over the pairs' lists, are built. */
const ds__coupling_ops *const ds__couplings[] = {
    &ds__coupling_repulsion,  &ds__coupling_graph,  &ds__coupling_switching,
    &ds__coupling_modulation, &ds__coupling_signal,
};
const size_t ds__ncouplings = sizeof ds__couplings / sizeof ds__couplings[0];

ds_status ds__couplings_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    for (size_t c = 0; c < ds__ncouplings; c++) {
        ds_status st = ds__couplings[c]->check(p, field, msg, len);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

double ds__couplings_tau_bound(const ds_params *p, double bound, double *travel) {
    double added = 0.0;
    for (size_t c = 0; c < ds__ncouplings; c++) {
        const double next = ds__couplings[c]->tau_bound(p, bound);
        if (ds__couplings[c]->travel)
            added += next - bound;
        bound = next;
    }
    if (travel)
        *travel = added;
    return bound;
}

double ds__couplings_bytes(const ds_params *p, double stencils, double shorts, double bytes) {
    for (size_t c = 0; c < ds__ncouplings; c++)
        bytes += ds__couplings[c]->bytes(p, stencils, shorts);
    return bytes;
}

ds_status ds__couplings_create(ds_swarm *s, const ds_params *p) {
    for (size_t c = 0; c < ds__ncouplings; c++) {
        ds_status st = ds__couplings[c]->create(s, p);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

void ds__couplings_free(ds_swarm *s) {
    for (size_t c = 0; c < ds__ncouplings; c++)
        ds__couplings[c]->free(s);
}
