/*
 * sweep_spec.c - what a sweep is: the spec and its defaults, the checks made before anything
 * runs, the copy a ds_sweep keeps, the plan (run index -> parameters) and the finished runs it
 * holds (ds__sweep_store: the runs read back, merged or recorded). The signed
 * parameters and their comparison are in sweep_signature.c, the model's rows and the extra axes in
 * sweep_model.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---------------------------------------------------------------- create and check */

static ds_sweep_param of_param_id(ds_param_id id) {
    switch (id) {
    case DS_PARAM_N:
        return DS_SWEEP_P_AGENTS;
    case DS_PARAM_A:
        return DS_SWEEP_P_COUPLING;
    case DS_PARAM_DT:
        return DS_SWEEP_P_DT;
    case DS_PARAM_BOX:
        return DS_SWEEP_P_BOX;
    case DS_PARAM_MU:
        return DS_SWEEP_P_MU;
    case DS_PARAM_SIGMA:
        return DS_SWEEP_P_SIGMA;
    case DS_PARAM_DELAY_MIN:
        return DS_SWEEP_P_DELAY_MIN;
    case DS_PARAM_DELAY_MAX:
        return DS_SWEEP_P_DELAY_MAX;
    case DS_PARAM_WINDOW:
        return DS_SWEEP_P_WINDOW_T2;
    case DS_PARAM_T_END:
        return DS_SWEEP_P_T_END;
    default:
        return DS_SWEEP_P_MODEL;
    }
}

static ds_status refuse(ds_sweep_error *err, ds_sweep_param field, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Names the field and formats its message; the format is checked at every call. */
static ds_status refuse(ds_sweep_error *err, ds_sweep_param field, const char *fmt, ...) {
    va_list ap;
    err->field = field;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    return DS_ERR_INVALID;
}

/* t * n <= DS_SWEEP_MAX_RUNS, tested by division so that nothing overflows. */
static int grow(uint64_t *t, size_t n) {
    if (n > DS_SWEEP_MAX_RUNS / *t || *t * n > DS_SWEEP_MAX_RUNS)
        return -1;
    *t *= n;
    return 0;
}

/* The checks that need no plan: axes, counts (without overflow), thresholds. */
static ds_status check_shape(const ds_sweep_spec *s, uint64_t *total, ds_sweep_error *err) {
    const size_t lens[DS__AXES] = {s->n_agents, s->n_coupling, s->n_mu, s->n_sigma};
    const double *axes[DS__AXES] = {s->agents, s->coupling, s->mu, s->sigma};
    uint64_t t = s->realizations;
    if (t < 1)
        return refuse(err, DS_SWEEP_P_REALIZATIONS, "at least 1 realisation is needed");
    if (s->ics < 1)
        return refuse(err, DS_SWEEP_P_ICS, "at least 1 initial condition is needed");
    if (s->ics > 1 && s->per_run_initial)
        return refuse(err, DS_SWEEP_P_ICS,
                      "several initial conditions per point and a per-run initial condition "
                      "exclude each other");
    if (grow(&t, s->ics))
        return refuse(
            err, s->realizations > DS_SWEEP_MAX_RUNS ? DS_SWEEP_P_REALIZATIONS : DS_SWEEP_P_ICS,
            "more than %.0f runs (the product of the list lengths, K and R)",
            (double)DS_SWEEP_MAX_RUNS);
    for (int k = 0; k < DS__AXES; k++) {
        ds_sweep_param field = (ds_sweep_param)(DS_SWEEP_P_AGENTS + k);
        /* mu and sigma may be empty: the model's own (delayswarm_ensemble.h) */
        if ((lens[k] < 1 && k < 2) || (lens[k] && !axes[k]))
            return refuse(err, field, "no values");
        for (size_t i = 0; i < lens[k]; i++)
            if (!isfinite(axes[k][i]) ||
                (k == 0 && (axes[k][i] < 2 || axes[k][i] > 1e9 || axes[k][i] != floor(axes[k][i]))))
                return refuse(err, field,
                              k ? "value %g is not finite"
                                : "value %g is not a whole number of agents in [2, 1e9]",
                              axes[k][i]);
        if (grow(&t, lens[k] ? lens[k] : 1))
            return refuse(err, DS_SWEEP_P_REALIZATIONS,
                          "more than %.0f runs (the product of the list lengths, K and R)",
                          (double)DS_SWEEP_MAX_RUNS);
    }
    if (s->n_axes > DS__MAX_AXES)
        return refuse(err, DS_SWEEP_P_AXIS, "more than %d extra axes", (int)DS__MAX_AXES);
    for (size_t k = 0; k < s->n_axes && s->axes; k++)
        if (grow(&t, s->axes[k].count ? s->axes[k].count : 1))
            return refuse(err, DS_SWEEP_P_REALIZATIONS,
                          "more than %.0f runs (the product of the list lengths, K and R)",
                          (double)DS_SWEEP_MAX_RUNS);
    /* The classification's thresholds: the library's one check (the CLI's and Python's). */
    ds_param_id bad = DS_PARAM_NONE;
    char why[200];
    if (ds_classify_params_check(&s->classify, &bad, why, sizeof why) != DS_OK)
        return refuse(err,
                      bad == DS_PARAM_SPEED_TOL   ? DS_SWEEP_P_SPEED_TOL
                      : bad == DS_PARAM_ALIGNMENT ? DS_SWEEP_P_ALIGNMENT
                                                  : DS_SWEEP_P_RING_FRACTION,
                      "%s", why);
    *total = t;
    return DS_OK;
}

/* The parameters of a point's first run for a check, axis `skip` at the model's value. */
static ds_status point_params(const ds_sweep *sw, uint64_t point, size_t skip, ds_params *p,
                              ds_param_id *id, char *msg, size_t len) {
    ds_run_record rec;
    uint64_t idx[DS__AXES + DS__MAX_AXES];
    ds__sweep_point_index(sw, point, idx);
    ds__sweep_base_params(sw, point * ds__sweep_runs_per_point(sw), p);
    return ds__sweep_apply_checked(sw, idx, skip, p, &rec, id, msg, len);
}

/* A point that fails its check: the axis whose value makes it fail (the point passes with that
 * axis at the model's value), else the parameter the check names. */
static ds_status blame(const ds_sweep *sw, uint64_t point, ds_param_id id, const char *why,
                       ds_sweep_error *err) {
    uint64_t idx[DS__AXES + DS__MAX_AXES];
    ds__sweep_point_index(sw, point, idx);
    for (size_t k = 0; k < sw->spec.n_axes; k++) {
        ds_params p;
        ds_param_id id2 = DS_PARAM_NONE;
        char m2[8];
        if (point_params(sw, point, k, &p, &id2, m2, sizeof m2) == DS_OK &&
            ds_params_check_run(&p, sw->spec.t_end, &id2, m2, sizeof m2) == DS_OK) {
            char v[32];
            ds__format_double(sw->xvalues[k][idx[DS__AXES + k]], v, sizeof v);
            err->field = DS_SWEEP_P_AXIS;
            err->axis = k;
            /* The reason cut to what fits after the name and value. */
            snprintf(err->msg, sizeof err->msg, "%s = %s: %.400s", sw->xaxes[k].param, v, why);
            return DS_ERR_INVALID;
        }
    }
    err->field = of_param_id(id);
    err->model = err->field == DS_SWEEP_P_MODEL ? id : DS_PARAM_NONE;
    snprintf(err->msg, sizeof err->msg, "%s", why);
    return DS_ERR_INVALID;
}

/* An extra axis whose values all give the same run (the mu and sigma axes set what it
 * varies): refused, it would only repeat runs. */
static ds_status check_effect(const ds_sweep *sw, ds_sweep_error *err) {
    for (size_t k = 0; k < sw->spec.n_axes; k++) {
        const ds_sweep_axis *x = &sw->xaxes[k];
        if (x->count < 2 || x->values[0] == x->values[1])
            continue;
        ds_params p0, p1;
        ds_param_id id;
        char m[8];
        uint64_t stride = 1, idx[DS__AXES + DS__MAX_AXES];
        ds__sweep_point_index(sw, 0, idx);
        for (size_t q = 0; q < DS__AXES + k; q++) /* the point with axis k at index 1 */
            stride *= q < DS__AXES ? ds__sweep_axis_len(sw, q) : sw->xaxes[q - DS__AXES].count;
        if (point_params(sw, 0, SIZE_MAX, &p0, &id, m, sizeof m) != DS_OK ||
            point_params(sw, stride, SIZE_MAX, &p1, &id, m, sizeof m) != DS_OK)
            continue;
        int same = 1;
        for (size_t q = 0; same && q < ds__nparam_fields; q++)
            same = ds__sweep_row_bits(&ds__param_fields[q], &p0) ==
                   ds__sweep_row_bits(&ds__param_fields[q], &p1);
        if (same) {
            err->field = DS_SWEEP_P_AXIS;
            err->axis = k;
            snprintf(err->msg, sizeof err->msg,
                     "%s: has no effect: the mu and sigma axes set the %s law's parameters",
                     x->param, ds_delay_kind_name(sw->spec.model.delay.kind));
            return DS_ERR_INVALID;
        }
    }
    return DS_OK;
}

/* Every point: a valid run, within the memory limit. */
static ds_status check_points(const ds_sweep *sw, ds_sweep_error *err) {
    size_t limit = ds_memory_limit(sw->spec.max_memory);
    for (uint64_t point = 0; point < sw->points; point++) {
        ds_params p;
        ds_param_id id = DS_PARAM_NONE;
        char why[sizeof err->msg];
        if (point_params(sw, point, SIZE_MAX, &p, &id, why, sizeof why) != DS_OK ||
            ds_params_check_run(&p, sw->spec.t_end, &id, why, sizeof why) != DS_OK)
            return blame(sw, point, id, why, err);
        size_t need = ds_params_memory_estimate(&p);
        if (need > limit) {
            err->field = DS_SWEEP_P_MAX_MEMORY;
            snprintf(err->msg, sizeof err->msg,
                     "a run (N = %zu) needs an estimated %.3g GB, more than the %.3g GB allowed "
                     "(physical memory, or --max-memory)",
                     p.n, (double)need / 1073741824.0, (double)limit / 1073741824.0);
            return DS_ERR_TOO_BIG;
        }
    }
    return check_effect(sw, err);
}

/* The run records and done flags of every run, checked against the memory limit before they
 * are allocated (and before any journal is written): the input's fault, not a failure. */
static ds_status check_records(const ds_sweep *sw, ds_sweep_error *err) {
    const double limit = (double)ds_memory_limit(sw->spec.max_memory);
    const double need = (double)sw->total * (double)(sizeof *sw->recs + 1);
    if (need <= limit && need < (double)SIZE_MAX)
        return DS_OK;
    /* The larger of the counts that multiply the lists' product. */
    err->field = sw->spec.ics > sw->spec.realizations ? DS_SWEEP_P_ICS : DS_SWEEP_P_REALIZATIONS;
    snprintf(err->msg, sizeof err->msg,
             "the records of %.0f runs need an estimated %.3g GB, more than the %.3g GB allowed "
             "(physical memory, or --max-memory)",
             (double)sw->total, need / 1073741824.0, limit / 1073741824.0);
    return DS_ERR_TOO_BIG;
}

static double *copy_doubles(const double *v, size_t n) {
    double *c = malloc((n ? n : 1) * sizeof *c);
    if (c && n)
        memcpy(c, v, n * sizeof *c);
    return c;
}

/* The extra axes (names: the table's own strings) and an empirical law's samples. */
static ds_status copy_model(ds_sweep *sw, const ds_sweep_spec *spec) {
    size_t na = spec->n_axes;
    sw->xaxes = calloc(na ? na : 1, sizeof *sw->xaxes);
    sw->xvalues = calloc(na ? na : 1, sizeof *sw->xvalues);
    sw->xrows = calloc(na ? na : 1, sizeof *sw->xrows);
    if (!sw->xaxes || !sw->xvalues || !sw->xrows)
        return DS_ERR_NOMEM;
    for (size_t k = 0; k < na; k++) {
        if (!(sw->xvalues[k] = copy_doubles(spec->axes[k].values, spec->axes[k].count)))
            return DS_ERR_NOMEM;
        sw->xrows[k] = ds__sweep_row(spec->axes[k].param);
        sw->xaxes[k] = (ds_sweep_axis){sw->xrows[k]->name, sw->xvalues[k], spec->axes[k].count};
    }
    sw->spec.axes = sw->xaxes;
    ds_delay_dist *d = &sw->spec.model.delay;
    if (d->kind != DS_DELAY_EMPIRICAL) {
        d->samples = NULL;
        d->nsamples = 0;
    } else if (!(sw->samples = copy_doubles(d->samples, d->nsamples))) {
        return DS_ERR_NOMEM;
    }
    d->samples = sw->samples;
    return DS_OK;
}

static ds_status copy_spec(ds_sweep *sw, const ds_sweep_spec *spec) {
    const double *src[DS__AXES] = {spec->agents, spec->coupling, spec->mu, spec->sigma};
    const size_t lens[DS__AXES] = {spec->n_agents, spec->n_coupling, spec->n_mu, spec->n_sigma};
    sw->spec = *spec;
    for (int k = 0; k < DS__AXES; k++)
        if (!(sw->axes[k] = copy_doubles(src[k], lens[k])))
            return DS_ERR_NOMEM;
    sw->spec.agents = sw->axes[0];
    sw->spec.coupling = sw->axes[1];
    sw->spec.mu = sw->axes[2];
    sw->spec.sigma = sw->axes[3];
    /* The default window made explicit, so that both forms give one signature. */
    if (sw->spec.window_t1 < 0.0 && sw->spec.window_t2 < 0.0) {
        sw->spec.window_t1 = 0.8 * sw->spec.t_end;
        sw->spec.window_t2 = sw->spec.t_end;
    }
    return copy_model(sw, spec);
}

/* The checks before a copy is made: shape, model, extra axes. */
static ds_status check_spec(const ds_sweep_spec *spec, uint64_t *total, ds_sweep_error *err) {
    const ds__param_field *rows[DS__MAX_AXES];
    ds_status st = check_shape(spec, total, err);
    if (st == DS_OK)
        st = ds__sweep_check_model(spec, err);
    if (st == DS_OK)
        st = ds__sweep_check_axes(spec, rows, err);
    return st;
}

ds_status ds_sweep_create_ex(const ds_sweep_spec *spec, ds_sweep **out, ds_sweep_error *err) {
    ds_sweep_error scratch;
    if (!err)
        err = &scratch;
    memset(err, 0, sizeof *err);
    err->field = DS_SWEEP_P_NONE;
    if (!spec || !out)
        return DS_ERR_INVALID;
    *out = NULL;
    uint64_t total = 0;
    ds_status st = check_spec(spec, &total, err);
    if (st != DS_OK)
        return st;
    ds_sweep *sw = calloc(1, sizeof *sw);
    if (!sw)
        return DS_ERR_NOMEM;
    sw->total = total;
    sw->points = total / (spec->realizations * spec->ics);
    sw->shard_K = 1;
    if ((st = copy_spec(sw, spec)) != DS_OK || (st = check_points(sw, err)) != DS_OK ||
        (st = check_records(sw, err)) != DS_OK)
        goto fail;
    st = DS_ERR_NOMEM;
    sw->recs = calloc((size_t)total, sizeof *sw->recs);
    sw->done = calloc((size_t)total, 1);
    if (!sw->recs || !sw->done || ds__sweep_signature(&sw->spec, sw->signature) != DS_OK)
        goto fail;
    *out = sw;
    return DS_OK;
fail:
    ds_sweep_free(sw);
    return st;
}

ds_status ds_sweep_create(const ds_sweep_spec *spec, ds_sweep **out, ds_sweep_param *field,
                          char *msg, size_t msg_len) {
    ds_sweep_error err;
    ds_status st = ds_sweep_create_ex(spec, out, &err);
    if (field)
        *field = err.field;
    if (msg && msg_len)
        snprintf(msg, msg_len, "%s", err.msg);
    return st;
}

void ds_sweep_free(ds_sweep *sw) {
    if (!sw)
        return;
    if (sw->journal) { /* an unfinished sweep: its last lines on disk too (group commit) */
        fsync(fileno(sw->journal));
        fclose(sw->journal);
    }
    for (int k = 0; k < DS__AXES; k++)
        free(sw->axes[k]);
    for (size_t k = 0; sw->xvalues && k < sw->spec.n_axes; k++)
        free(sw->xvalues[k]);
    free(sw->xvalues);
    free(sw->xaxes);
    free(sw->xrows);
    free(sw->samples);
    free(sw->recs);
    free(sw->done);
    free(sw->journal_path);
    free(sw);
}

const ds_sweep_spec *ds_sweep_get_spec(const ds_sweep *sw) {
    return &sw->spec;
}
uint64_t ds_sweep_total_runs(const ds_sweep *sw) {
    return sw->total;
}
uint64_t ds_sweep_points(const ds_sweep *sw) {
    return sw->points;
}
const char *ds_sweep_signature(const ds_sweep *sw) {
    return sw->signature;
}

/* ---------------------------------------------------------------- the plan */

/* Steps 1 and 2 of the plan: the model, then the spec's own fields. */
void ds__sweep_base_params(const ds_sweep *sw, uint64_t run, ds_params *p) {
    const ds_sweep_spec *o = &sw->spec;
    const uint64_t rpp = ds__sweep_runs_per_point(sw);
    uint64_t r = run % o->realizations, c = run % rpp / o->realizations;
    uint64_t idx[DS__AXES + DS__MAX_AXES];
    ds__sweep_point_index(sw, run / rpp, idx);
    *p = o->model;
    p->n = (size_t)o->agents[idx[0]];
    p->a = o->coupling[idx[1]];
    p->delay.lower = o->delay_min;
    p->delay.upper = o->delay_max;
    p->dt = o->dt;
    p->box = o->box;
    p->seed = o->per_run_initial ? o->seed + run : o->seed + c;
    p->delay_seed = o->delay_seed + r;
    p->window_t1 = o->window_t1;
    p->window_t2 = o->window_t2;
    p->threads = 1;
    p->max_memory = o->max_memory;
}

ds_status ds_sweep_run_params(const ds_sweep *sw, uint64_t run, ds_params *p, ds_run_record *rec) {
    const ds_sweep_spec *o = &sw->spec;
    if (run >= sw->total)
        return DS_ERR_INVALID;
    const uint64_t rpp = ds__sweep_runs_per_point(sw);
    uint64_t point = run / rpp, idx[DS__AXES + DS__MAX_AXES];
    ds__sweep_point_index(sw, point, idx);
    ds__sweep_base_params(sw, run, p);
    memset(rec, 0, sizeof *rec);
    rec->run = (int64_t)run;
    rec->point = (int64_t)point;
    rec->realization = (int64_t)(run % o->realizations);
    rec->ic = (int64_t)(run % rpp / o->realizations);
    rec->n = p->n;
    rec->a = p->a;
    rec->seed = p->seed;
    rec->delay_seed = p->delay_seed;
    return ds__sweep_apply(sw, idx, p, rec); /* steps 3 and 4; sets rec->mu, rec->sigma */
}

/* Two doubles equal as stored (NaN, the mean of an invalid law, equals itself). */
static int same(double x, double y) {
    return x == y || (isnan(x) && isnan(y));
}

int ds__sweep_matches_plan(const ds_sweep *sw, const ds_run_record *rec) {
    ds_params p;
    ds_run_record want;
    if (rec->run < 0 || ds_sweep_run_params(sw, (uint64_t)rec->run, &p, &want) != DS_OK)
        return 0;
    return rec->point == want.point && rec->realization == want.realization && rec->n == want.n &&
           rec->a == want.a && same(rec->mu, want.mu) && same(rec->sigma, want.sigma) &&
           rec->seed == want.seed && rec->delay_seed == want.delay_seed;
}

void ds__sweep_store(ds_sweep *sw, const ds_run_record *rec) {
    uint64_t run = (uint64_t)rec->run;
    sw->recs[run] = *rec;
    if (!sw->done[run]) {
        sw->done[run] = 1;
        sw->ndone++;
    }
}

/* "N=2 values in [8,10]" for a list. */
static void describe_list(char *buf, size_t len, const char *name, const double *v, size_t n) {
    size_t used = strlen(buf);
    if (used + 1 >= len)
        return;
    if (n == 0)
        snprintf(buf + used, len - used, "%s%s=the law's own", used ? ";" : "", name);
    else
        snprintf(buf + used, len - used, "%s%s=%zu values in [%.17g,%.17g]", used ? ";" : "", name,
                 n, v[0], v[n - 1]);
}

void ds__sweep_describe(const ds_sweep *sw, char *buf, size_t len) {
    const ds_sweep_spec *s = &sw->spec;
    buf[0] = '\0';
    describe_list(buf, len, "N", s->agents, s->n_agents);
    describe_list(buf, len, "a", s->coupling, s->n_coupling);
    describe_list(buf, len, "mu", s->mu, s->n_mu);
    describe_list(buf, len, "sigma", s->sigma, s->n_sigma);
    size_t used = strlen(buf);
    snprintf(buf + used, len - used,
             ";R=%" PRIu64 ";seed=%" PRIu64 ";delay_seed=%" PRIu64
             ";ic=%s;box=%.17g;dt=%.17g;t_end=%.17g;window=%.17g:%.17g;"
             "delay_min=%.17g;delay_max=%.17g;ring_fraction=%.17g;speed_tol=%.17g;"
             "alignment=%.17g;law=%s",
             s->realizations, s->seed, s->delay_seed, s->per_run_initial ? "per-run" : "fixed",
             s->box, s->dt, s->t_end, s->window_t1, s->window_t2, s->delay_min, s->delay_max,
             s->classify.ring_fraction, s->classify.speed_tol, s->classify.alignment,
             ds_delay_kind_name(s->model.delay.kind));
    for (size_t k = 0; k < s->n_axes; k++)
        describe_list(buf, len, s->axes[k].param, s->axes[k].values, s->axes[k].count);
}

/* The figures a sweep of spec s calls for (delayswarm_ensemble.h, ds_sweep_figures). */
ds_sweep_figures ds_sweep_figures_of(const ds_sweep_spec *s) {
    if (s->n_agents * s->n_coupling * s->n_mu <= 1)
        return DS_FIGURES_SIGMA;
    if (s->n_mu > 1 || s->n_axes > 0 || s->n_sigma < 2 ||
        (s->n_agents > 1) + (s->n_coupling > 1) != 1)
        return DS_FIGURES_NONE;
    return s->n_coupling > 1 ? DS_FIGURES_PLANE : DS_FIGURES_SIZES;
}
