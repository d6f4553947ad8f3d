/*
 * sweep_model.c - a sweep's model (ds_sweep_spec.model) and its extra axes, through the one
 * table of the resolved parameters of a run (ds__param_fields, src/model/param_table.c): which
 * rows the spec sets itself, which rows may be an axis, their values as the serialisation
 * stores them (exact u64: integers as integers, doubles by their bits), and steps 3 and 4 of
 * the plan (the extra axes, then mu and sigma; delayswarm_ensemble.h). A row added to the table
 * is signed, stored, compared and (if numeric) accepted as an axis without a change here.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define OFF(field) offsetof(ds_params, field)

/* Rows the spec sets itself (the plan's step 2, and the axes N, a, mu, sigma). */
static const size_t spec_set[] = {
    OFF(n),           OFF(a),         OFF(delay.mu), OFF(delay.sigma), OFF(delay.lower),
    OFF(delay.upper), OFF(dt),        OFF(seed),     OFF(delay_seed),  OFF(box),
    OFF(window_t1),   OFF(window_t2), OFF(threads),  OFF(max_memory),  OFF(stencils),
};
/* Of those, the ones an extra axis may still vary (replacing the spec's scalar). */
static const size_t axis_ok[] = {OFF(delay.lower), OFF(delay.upper), OFF(dt), OFF(box)};

static int in(const size_t *list, size_t n, size_t off) {
    for (size_t k = 0; k < n; k++)
        if (list[k] == off)
            return 1;
    return 0;
}

int ds__sweep_spec_sets(const ds__param_field *f) {
    return in(spec_set, sizeof spec_set / sizeof spec_set[0], f->off);
}

const ds__param_field *ds__sweep_row(const char *name) {
    for (size_t k = 0; name && k < ds__nparam_fields; k++)
        if (!strcmp(ds__param_fields[k].name, name))
            return &ds__param_fields[k];
    return NULL;
}

static int is_integer_row(const ds__param_field *f) {
    return f->type == DS__PT_U64 || f->type == DS__PT_SIZE || f->type == DS__PT_INT;
}

/* Why row f cannot be an extra axis, or NULL if it can. */
static const char *axis_refusal(const ds__param_field *f) {
    const size_t own[] = {OFF(n), OFF(a), OFF(delay.mu), OFF(delay.sigma)};
    if (in(own, 4, f->off))
        return "has an axis of its own (N, a, mu, sigma)";
    if (ds__sweep_spec_sets(f) && !in(axis_ok, sizeof axis_ok / sizeof axis_ok[0], f->off))
        return "is set by the sweep's plan (seeds, window, threads, memory, stencils), not an axis";
    if (f->off == OFF(delay.nsamples))
        return "is the number of the empirical law's samples, not a parameter";
    if (f->type != DS__PT_F64 && !is_integer_row(f))
        return "is not a number (only numeric parameters can be axes)";
    return NULL;
}

const char *ds_sweep_axis_param(size_t k, unsigned *kinds) {
    for (size_t q = 0; q < ds__nparam_fields; q++)
        if (!axis_refusal(&ds__param_fields[q]) && k-- == 0) {
            if (kinds)
                *kinds = ds__param_fields[q].kinds;
            return ds__param_fields[q].name;
        }
    return NULL;
}

/* ---------------------------------------------------------------- values of rows */

uint64_t ds__sweep_row_bits(const ds__param_field *f, const ds_params *p) {
    const unsigned char *at = (const unsigned char *)p + f->off;
    uint64_t u;
    double d;
    size_t z;
    int i;
    switch (f->type) {
    case DS__PT_F64:
        memcpy(&d, at, sizeof d);
        if (d == 0.0)
            d = 0.0; /* -0 as +0: values equal as numbers sign alike */
        memcpy(&u, &d, sizeof u);
        return u;
    case DS__PT_U64:
        memcpy(&u, at, sizeof u);
        return u;
    case DS__PT_SIZE:
        memcpy(&z, at, sizeof z);
        return (uint64_t)z;
    default: /* int, and enumerations (stored as int, as ds__param_number reads them) */
        memcpy(&i, at, sizeof i);
        return (uint64_t)(int64_t)i;
    }
}

void ds__sweep_row_set_bits(const ds__param_field *f, ds_params *p, uint64_t bits) {
    unsigned char *at = (unsigned char *)p + f->off;
    size_t z = (size_t)bits;
    int i = (int)(int64_t)bits;
    switch (f->type) {
    case DS__PT_F64:
    case DS__PT_U64:
        memcpy(at, &bits, sizeof bits);
        break;
    case DS__PT_SIZE:
        memcpy(at, &z, sizeof z);
        break;
    default:
        memcpy(at, &i, sizeof i);
        break;
    }
}

void ds__sweep_row_set(const ds__param_field *f, ds_params *p, double v) {
    uint64_t bits;
    if (f->type == DS__PT_F64)
        memcpy(&bits, &v, sizeof bits);
    else if (f->type == DS__PT_INT)
        bits = (uint64_t)(int64_t)v;
    else
        bits = (uint64_t)v;
    ds__sweep_row_set_bits(f, p, bits);
}

void ds__sweep_row_format(const ds__param_field *f, uint64_t bits, char *buf, size_t len) {
    double d;
    switch (f->type) {
    case DS__PT_F64:
        memcpy(&d, &bits, sizeof d);
        ds__format_double(d, buf, len);
        return;
    case DS__PT_U64:
    case DS__PT_SIZE:
        snprintf(buf, len, "%" PRIu64, bits);
        return;
    case DS__PT_DELAY_KIND:
        snprintf(buf, len, "%s", ds_delay_kind_name((ds_delay_kind)(int64_t)bits));
        return;
    case DS__PT_HISTORY:
        snprintf(buf, len, "%s", ds_history_kind_name((ds_history_kind)(int64_t)bits));
        return;
    default:
        snprintf(buf, len, "%" PRId64, (int64_t)bits);
        return;
    }
}

/* ---------------------------------------------------------------- checks */

static ds_status refuse(ds_sweep_error *err, ds_sweep_param field, ds_param_id model, size_t axis,
                        const char *fmt, const char *name, const char *what) {
    err->field = field;
    err->model = model;
    err->axis = axis;
    snprintf(err->msg, sizeof err->msg, fmt, name, what);
    return DS_ERR_INVALID;
}

/* A value of an extra axis of row f: finite, and a whole number in the field's range for an
 * integer row. NULL if it is one, else why not. */
static const char *bad_value(const ds__param_field *f, double v) {
    if (!isfinite(v))
        return "is not finite";
    if (!is_integer_row(f))
        return NULL;
    if (v != floor(v))
        return "is not a whole number";
    if (f->type == DS__PT_INT && (v < (double)INT_MIN || v > (double)INT_MAX))
        return "is outside the range of an int";
    if (f->type != DS__PT_INT && (v < 0.0 || v > 9007199254740992.0))
        return "is outside [0, 2^53]";
    return NULL;
}

/* One extra axis: its row known, allowed, of this law, not a repeat, with good values. */
static ds_status check_axis(const ds_sweep_spec *s, size_t k, const ds__param_field **rows,
                            ds_sweep_error *err) {
    const ds_sweep_axis *x = &s->axes[k];
    const char *name = x->param ? x->param : "(null)";
    const ds__param_field *f = ds__sweep_row(x->param);
    if (!f)
        return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: not a parameter of the model%s",
                      name, "");
    const char *why = axis_refusal(f);
    if (why)
        return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: %s", name, why);
    if (!ds__param_applies(f, &s->model))
        return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: not a parameter of the %s law",
                      name, ds_delay_kind_name(s->model.delay.kind));
    for (size_t j = 0; j < k; j++)
        if (rows[j] == f)
            return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: given twice%s", name, "");
    if (x->count < 1 || !x->values)
        return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: no values%s", name, "");
    for (size_t i = 0; i < x->count; i++)
        if ((why = bad_value(f, x->values[i])) != NULL) {
            char what[96];
            snprintf(what, sizeof what, "value %.17g %s", x->values[i], why);
            return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, k, "%s: %s", name, what);
        }
    rows[k] = f;
    return DS_OK;
}

ds_status ds__sweep_check_axes(const ds_sweep_spec *s, const ds__param_field **rows,
                               ds_sweep_error *err) {
    if (s->n_axes && !s->axes)
        return refuse(err, DS_SWEEP_P_AXIS, DS_PARAM_NONE, 0, "%s%s", "no axes given", "");
    for (size_t k = 0; k < s->n_axes; k++) {
        ds_status st = check_axis(s, k, rows, err);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

ds_status ds__sweep_check_model(const ds_sweep_spec *s, ds_sweep_error *err) {
    const ds_params *m = &s->model;
    if (m->delay.kind == DS_DELAY_MATRIX || m->delay_matrix)
        return refuse(err, DS_SWEEP_P_MODEL, DS_PARAM_DELAY_MATRIX, 0, "%s%s",
                      "a sweep draws its delays from a law; a delay matrix belongs to one N", "");
    if (m->graph == DS_GRAPH_MATRIX || m->graph_matrix)
        return refuse(err, DS_SWEEP_P_MODEL, DS_PARAM_GRAPH, 0, "%s%s",
                      "an adjacency matrix belongs to one N; a sweep takes a random graph", "");
    if (m->initial)
        return refuse(err, DS_SWEEP_P_MODEL, DS_PARAM_INITIAL, 0, "%s%s",
                      "an initial state belongs to one N; a sweep starts every run in the box", "");
    if (m->history == DS_HISTORY_CALLBACK || m->history_fn)
        return refuse(err, DS_SWEEP_P_MODEL, DS_PARAM_HISTORY, 0, "%s%s",
                      "a history callback cannot be stored with a sweep (constant, linear or zero)",
                      "");
    if (m->delay.kind == DS_DELAY_EMPIRICAL && !m->delay.samples)
        return refuse(err, DS_SWEEP_P_MODEL, DS_PARAM_DELAY_LAW, 0, "%s%s",
                      "samples: the empirical law has no samples", "");
    return DS_OK;
}

/* ---------------------------------------------------------------- the plan's steps 3 and 4 */

void ds__sweep_mu_sigma(const ds_sweep_spec *s, int k, const double **v, size_t *n) {
    *v = k ? s->sigma : s->mu;
    *n = k ? s->n_sigma : s->n_mu;
    ds_delay_kind kind = s->model.delay.kind;
    if (*n == 0 && (kind == DS_DELAY_TRUNC_GAUSS || (k == 0 && kind == DS_DELAY_FIXED))) {
        *v = k ? &s->model.delay.sigma : &s->model.delay.mu;
        *n = 1;
    }
}

/* mu and sigma: the Gaussian's parameters, or any other law moved to that mean and sd. */
static ds_status apply_moments(const ds_sweep *sw, const uint64_t *idx, ds_params *p,
                               ds_run_record *rec, ds_param_id *id, char *msg, size_t len) {
    const double *mv, *sv;
    size_t nm, ns;
    ds__sweep_mu_sigma(&sw->spec, 0, &mv, &nm);
    ds__sweep_mu_sigma(&sw->spec, 1, &sv, &ns);
    /* The record: the Gaussian's parameters, or another law's moments (its own where an axis is
     * empty; NaN for an invalid law, which the run's check names). */
    const int gauss = p->delay.kind == DS_DELAY_TRUNC_GAUSS;
    const int valid = gauss || ds_delay_dist_check(&p->delay) == DS_OK;
    rec->mu = nm ? mv[idx[2]] : valid ? ds_delay_dist_mean(&p->delay) : NAN;
    rec->sigma = ns ? sv[idx[3]] : valid ? sqrt(ds_delay_dist_variance(&p->delay)) : NAN;
    return ds_delay_dist_apply_moments(&p->delay, nm > 0, rec->mu, ns > 0, rec->sigma, id, msg,
                                       len);
}

ds_status ds__sweep_apply(const ds_sweep *sw, const uint64_t *idx, ds_params *p,
                          ds_run_record *rec) {
    char scratch[8];
    ds_param_id id;
    for (size_t k = 0; k < sw->spec.n_axes; k++)
        ds__sweep_row_set(sw->xrows[k], p, sw->xvalues[k][idx[DS__AXES + k]]);
    return apply_moments(sw, idx, p, rec, &id, scratch, sizeof scratch);
}

/* The same steps for a check: the reason of a refused moment match, and the axis `skip` left at
 * the model's value (SIZE_MAX: none). */
ds_status ds__sweep_apply_checked(const ds_sweep *sw, const uint64_t *idx, size_t skip,
                                  ds_params *p, ds_run_record *rec, ds_param_id *id, char *msg,
                                  size_t len) {
    for (size_t k = 0; k < sw->spec.n_axes; k++)
        if (k != skip)
            ds__sweep_row_set(sw->xrows[k], p, sw->xvalues[k][idx[DS__AXES + k]]);
    return apply_moments(sw, idx, p, rec, id, msg, len);
}

ds_status ds_sweep_axis_values(const ds_sweep *sw, uint64_t point, double *values) {
    uint64_t idx[DS__AXES + 64];
    if (!sw || point >= sw->points || (sw->spec.n_axes && !values))
        return DS_ERR_INVALID;
    ds__sweep_point_index(sw, point, idx);
    for (size_t k = 0; k < sw->spec.n_axes; k++)
        values[k] = sw->xvalues[k][idx[DS__AXES + k]];
    return DS_OK;
}
