/*
 * timevarying.c - the coupling entries (coupling.h) of the time-varying delays
 * (docs/model.md, "Time-varying delays"): switching (ds__coupling_switching) and modulation
 * (ds__coupling_modulation), their checks, delay bounds, bytes, creation and release. Both are
 * run by one ds__tv object (switching.c, which calls modulation.c's kernel), so their entries sit
 * here, above both, rather than at the end of either.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "switching.h"
#include "coupling.h"
#include "swarm_internal.h"

#include <math.h>

/* What both need of the rest of the model, blamed on `id`, the one that is on. */
static ds_status tv_conflicts(const ds_params *p, ds_param_id id, ds_param_id *field, char *msg,
                              size_t len) {
    *field = id;
    if (p->switch_rate > 0.0 && p->modulation_eps != 0.0)
        return ds__say(msg, len, DS_ERR_INVALID, "switching and modulation cannot be combined");
    if (p->delay.kind == DS_DELAY_MATRIX)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "an explicit delay matrix is static: time-varying delays need a delay law");
    if (p->asymmetric_draws == 2)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "one delay per receiver (asymmetric_draws = 2, delay draws 'receiver') is "
                       "static: time-varying delays redraw or modulate every link on its own");
    if (p->graph != DS_GRAPH_ALL)
        return ds__say(msg, len, DS_ERR_INVALID, "time-varying delays need the all-to-all graph");
    if (p->repulsion > 0.0 && p->repulsion_delayed)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "the delayed repulsion reads the static stencils: not with time-varying "
                       "delays");
    *field = DS_PARAM_NONE;
    return DS_OK;
}

/* switch_rate: finite, >= 0, at most one switch per link and step on average. */
static ds_status switching_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(p->switch_rate) || p->switch_rate < 0.0) {
        *field = DS_PARAM_SWITCH_RATE;
        return ds__say(msg, len, DS_ERR_INVALID, "must be finite and >= 0, got %g", p->switch_rate);
    }
    if (p->switch_rate * p->dt > 1.0) {
        *field = DS_PARAM_SWITCH_RATE;
        return ds__say(msg, len, DS_ERR_INVALID,
                       "more than one switch per link and step on average (rate x dt = %g > 1): "
                       "use a smaller dt",
                       p->switch_rate * p->dt);
    }
    return p->switch_rate > 0.0 ? tv_conflicts(p, DS_PARAM_SWITCH_RATE, field, msg, len) : DS_OK;
}

/* modulation_eps with |eps| < 1, and a finite omega where eps != 0. */
static ds_status modulation_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(p->modulation_eps) || !(fabs(p->modulation_eps) < 1.0)) {
        *field = DS_PARAM_MODULATION;
        return ds__say(msg, len, DS_ERR_INVALID, "eps must be finite with |eps| < 1, got %g",
                       p->modulation_eps);
    }
    if (p->modulation_eps != 0.0 && !isfinite(p->modulation_omega)) {
        *field = DS_PARAM_MODULATION;
        return ds__say(msg, len, DS_ERR_INVALID, "omega must be finite, got %g",
                       p->modulation_omega);
    }
    return p->modulation_eps != 0.0 ? tv_conflicts(p, DS_PARAM_MODULATION, field, msg, len) : DS_OK;
}

/* For switching the largest value the law's inversion can return (every redraw is clamped to
 * it); a matrix is static. */
static double switching_tau_bound(const ds_params *p, double bound) {
    if (p->delay.kind == DS_DELAY_MATRIX || !(p->switch_rate > 0.0 && isfinite(p->switch_rate)))
        return bound;
    double t = ds__switch_tau_max(&p->delay);
    return t > bound ? t : bound;
}

/* For modulation the static bound times (1 + |eps|). */
static double modulation_tau_bound(const ds_params *p, double bound) {
    if (p->delay.kind == DS_DELAY_MATRIX || p->switch_rate > 0.0 || p->modulation_eps == 0.0 ||
        !(fabs(p->modulation_eps) < 1.0))
        return bound;
    return bound * (1.0 + fabs(p->modulation_eps));
}

/* Per link: cur, next, nexts, bnext, flag (33 bytes); the lists grow with use. */
static double switching_bytes(const ds_params *p, double stencils, double shorts) {
    (void)stencils;
    (void)shorts;
    if (p->delay.kind == DS_DELAY_MATRIX || !(p->switch_rate > 0.0))
        return 0.0;
    return ds__switch_bytes(p);
}

/* 16 bytes per directed pair and the per-chunk sums (ds__mod_bytes). */
static double modulation_bytes(const ds_params *p, double stencils, double shorts) {
    (void)stencils;
    (void)shorts;
    if (p->delay.kind == DS_DELAY_MATRIX || p->switch_rate > 0.0 || p->modulation_eps == 0.0)
        return 0.0;
    return ds__mod_bytes(p);
}

/* ---------------------------------------------------------------- the coupling entries */

/* The one ds__tv object of a run (switching.c) holds either: the two exclude each other
 * (tv_conflicts). */
static ds_status switching_create(ds_swarm *s, const ds_params *p) {
    return p->switch_rate > 0.0 ? ds__tv_create(&s->p, &s->pairs, &s->tv) : DS_OK;
}

static ds_status modulation_create(ds_swarm *s, const ds_params *p) {
    return p->modulation_eps != 0.0 ? ds__tv_create(&s->p, &s->pairs, &s->tv) : DS_OK;
}

static void tv_free(ds_swarm *s) {
    ds__tv_free(s->tv);
    s->tv = NULL;
}

const ds__coupling_ops ds__coupling_switching = {
    .name = "switching delays",
    .check = switching_check,
    .tau_bound = switching_tau_bound,
    .bytes = switching_bytes,
    .create = switching_create,
    .free = tv_free,
};

const ds__coupling_ops ds__coupling_modulation = {
    .name = "delay modulation",
    .check = modulation_check,
    .tau_bound = modulation_tau_bound,
    .bytes = modulation_bytes,
    .create = modulation_create,
    .free = tv_free,
};
