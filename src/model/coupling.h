/*
 * coupling.h - the couplings beside the all-to-all pair sum (a communication graph's links,
 * repulsion, a finite signal speed, switching delays, delay modulation), each one
 * ds__coupling_ops entry exported by its own module and listed once in ds__couplings
 * (coupling.c). The parameter checks, the delay bound of the history ring, the memory estimate,
 * the creation and the release of a swarm loop over that table (GSL odeiv2 style) instead of
 * asking each module by name. Internal to the model layer.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_COUPLING_H
#define DS_COUPLING_H

#include "internal.h"

typedef struct ds__coupling_ops {
    const char *name; /* for messages and tests */
    /* Its parameters of p: DS_OK, or the field and a reason (ds_params_check_field's style). */
    ds_status (*check)(const ds_params *p, ds_param_id *field, char *msg, size_t len);
    /* The largest delay of a run with it, from the bound without it (unchanged when off). */
    double (*tau_bound)(const ds_params *p, double bound);
    /* Its bytes in the memory estimate (negative for what it saves, the graph's absent pairs):
     * stencils, the all-to-all pairs' stencil bytes, shorts, their short lists' bytes. */
    double (*bytes)(const ds_params *p, double stencils, double shorts);
    /* Its part of swarm s (nothing when off), from the caller's parameters p (s->p is the
     * resolved copy, its pointers NULL); after the pair stencils of the all-to-all graph. */
    ds_status (*create)(ds_swarm *s, const ds_params *p);
    /* Releases what create made (safe on a zeroed or half-created swarm, and twice). */
    void (*free)(ds_swarm *s);
    /* Its delay bound is a travel time (a signal crossing the signal range): the ring check
     * blames its parameter rather than the delay law when that part dominates. */
    int travel;
} ds__coupling_ops;

extern const ds__coupling_ops ds__coupling_graph;      /* links.c */
extern const ds__coupling_ops ds__coupling_repulsion;  /* repulsion.c */
extern const ds__coupling_ops ds__coupling_signal;     /* signal_speed.c */
extern const ds__coupling_ops ds__coupling_switching;  /* timevarying.c */
extern const ds__coupling_ops ds__coupling_modulation; /* timevarying.c */

/* The table in the order of the checks and of the creation (coupling.c). */
extern const ds__coupling_ops *const ds__couplings[];
extern const size_t ds__ncouplings;

/* Every entry's check in table order; the first failure. */
ds_status ds__couplings_check(const ds_params *p, ds_param_id *field, char *msg, size_t len);
/* The bound through every entry's tau_bound, from the static one; *travel (if not NULL): the
 * part added by the travel-time entries. */
double ds__couplings_tau_bound(const ds_params *p, double bound, double *travel);
/* bytes plus every entry's bytes, added one by one in table order (the estimate's rounding). */
double ds__couplings_bytes(const ds_params *p, double stencils, double shorts, double bytes);
/* Every entry's create in table order; the first failure (the caller frees the swarm). */
ds_status ds__couplings_create(ds_swarm *s, const ds_params *p);
void ds__couplings_free(ds_swarm *s);

#endif /* DS_COUPLING_H */
