/*
 * sweep_signature.c - what identifies a sweep: the table of its fixed parameters, the one
 * serialisation of every signed parameter (fixed ones, extra axes, the model's rows, an
 * empirical law's samples) that the signature hashes, the journal and the results file store
 * and the comparison walks, the readers' collection of stored parameters back into a spec, and
 * the first difference between two specs.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- the fixed parameters */

typedef struct {
    const char *name; /* NULL: the model parameter's at off (its registry row, ds__param_key) */
    ds__pv_kind kind;
    int axis;
    size_t off; /* in ds_params, where name is NULL */
} pdesc;
/* The registry's rows with SIG S(P) (DS_PARAM_REGISTRY): a field row is the model parameter at
 * its offset, signed as a double (its seeds as u64), an axis for N, a, mu and sigma; an id row
 * (t_end, the classification's thresholds) a double of the spec named by the row's NAME. */
#define SIG_KIND_SIZE DS__PV_F64
#define SIG_KIND_F64 DS__PV_F64
#define SIG_KIND_U64 DS__PV_U64
#define SIG_AXIS(p) (DS_SWEEP_P_##p >= DS_SWEEP_P_AGENTS && DS_SWEEP_P_##p <= DS_SWEEP_P_SIGMA)
#define SIG_FIELD(name, field, type, p)                                                            \
    [DS_SWEEP_P_##p] = {NULL, SIG_KIND_##type, SIG_AXIS(p), offsetof(ds_params, field)},
#define SIG_ID_ID(name, field, type, p) [DS_SWEEP_P_##p] = {DS__PARAM_UNDER name, DS__PV_F64, 0, 0},
#define SIG_ID_IDF SIG_FIELD
#define SIG_ID_FLD SIG_FIELD
#define SIG_1(tag, ...) SIG_ID_##tag(__VA_ARGS__)
#define SIG_0(...)
#define SIG_(tag, name, field, type, on, p) SIG_##on(tag, name, field, type, p)
#define SIG_FWD(...) SIG_(__VA_ARGS__)
#define SIG_ROW(tag, id, name, option, field, type, json, kinds, ckpt, sig)                        \
    SIG_FWD(tag, name, field, type, DS__PARAM_SIG_##sig)

/* Indexed by ds_sweep_param: the order of the signature, the files and the comparison. */
static const pdesc params[DS_SWEEP_P_COUNT] = {
    [DS_SWEEP_P_VERSION] = {"format_version", DS__PV_U64, 0, 0},
    [DS_SWEEP_P_REALIZATIONS] = {"R", DS__PV_U64, 0, 0},
    [DS_SWEEP_P_INITIAL_MODE] = {"initial_mode", DS__PV_U64, 0, 0},
    [DS_SWEEP_P_ICS] = {"ics", DS__PV_U64, 0, 0},
    DS_PARAM_REGISTRY(SIG_ROW)};

/* The name of fixed parameter k: its own, or its model parameter's registry row. */
static const char *pname(size_t k) {
    return params[k].name ? params[k].name : ds__param_key(params[k].off);
}

const char *ds_sweep_param_name(ds_sweep_param p) {
    if ((int)p >= 0 && p < DS_SWEEP_P_COUNT)
        return pname((size_t)p);
    switch (p) {
    case DS_SWEEP_P_MAX_MEMORY:
        return "max_memory";
    case DS_SWEEP_P_AXIS:
        return "axes";
    case DS_SWEEP_P_MODEL:
        return "model";
    default:
        return "parameters";
    }
}

void ds__sweep_pvalue_names(ds__pvalue pv[DS_SWEEP_P_COUNT]) {
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        memset(&pv[k], 0, sizeof pv[k]);
        pv[k].name = pname(k);
        pv[k].kind = params[k].kind;
        pv[k].axis = params[k].axis;
    }
}

void ds__sweep_pvalues_free(ds__pvalue pv[DS_SWEEP_P_COUNT]) {
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        free(pv[k].values);
        pv[k].values = NULL;
        pv[k].count = 0;
    }
}

void ds__sweep_pvalues(const ds_sweep_spec *s, ds__pvalue pv[DS_SWEEP_P_COUNT],
                       uint64_t scratch[DS_SWEEP_P_COUNT]) {
    ds__sweep_pvalue_names(pv);
    const double *axes[DS__AXES] = {s->agents, s->coupling, NULL, NULL};
    size_t lens[DS__AXES] = {s->n_agents, s->n_coupling, 0, 0};
    ds__sweep_mu_sigma(s, 0, &axes[2], &lens[2]);
    ds__sweep_mu_sigma(s, 1, &axes[3], &lens[3]);
    /* The default window resolved, as ds_sweep_create resolves it. */
    int dflt = s->window_t1 < 0.0 && s->window_t2 < 0.0;
    const double f64[DS_SWEEP_P_COUNT] = {
        [DS_SWEEP_P_DT] = s->dt,
        [DS_SWEEP_P_T_END] = s->t_end,
        [DS_SWEEP_P_WINDOW_T1] = dflt ? 0.8 * s->t_end : s->window_t1,
        [DS_SWEEP_P_WINDOW_T2] = dflt ? s->t_end : s->window_t2,
        [DS_SWEEP_P_BOX] = s->box,
        [DS_SWEEP_P_DELAY_MIN] = s->delay_min,
        [DS_SWEEP_P_DELAY_MAX] = s->delay_max,
        [DS_SWEEP_P_RING_FRACTION] = s->classify.ring_fraction,
        [DS_SWEEP_P_SPEED_TOL] = s->classify.speed_tol,
        [DS_SWEEP_P_ALIGNMENT] = s->classify.alignment,
    };
    const uint64_t u64[DS_SWEEP_P_COUNT] = {
        [DS_SWEEP_P_VERSION] = DS_SWEEP_FORMAT_VERSION,
        [DS_SWEEP_P_REALIZATIONS] = s->realizations,
        [DS_SWEEP_P_SEED] = s->seed,
        [DS_SWEEP_P_DELAY_SEED] = s->delay_seed,
        [DS_SWEEP_P_INITIAL_MODE] = s->per_run_initial ? 1u : 0u,
        [DS_SWEEP_P_ICS] = s->ics,
    };
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        if (params[k].axis) {
            pv[k].values = (void *)axes[k - DS_SWEEP_P_AGENTS];
            pv[k].count = lens[k - DS_SWEEP_P_AGENTS];
            continue;
        }
        if (params[k].kind == DS__PV_F64)
            memcpy(&scratch[k], &f64[k], sizeof(double));
        else
            scratch[k] = u64[k];
        pv[k].values = &scratch[k];
        pv[k].count = 1;
    }
}

/* ---------------------------------------------------------------- the serialisation */

static int is_axis_row(const ds_sweep_spec *s, const ds__param_field *f) {
    for (size_t k = 0; k < s->n_axes; k++)
        if (s->axes[k].param && !strcmp(s->axes[k].param, f->name))
            return 1;
    return 0;
}

ds_status ds__sweep_serialise(const ds_sweep_spec *s, ds__sparam **out, size_t *n) {
    size_t cap = DS_SWEEP_P_COUNT + s->n_axes + ds__nparam_fields + 1, m = 0;
    ds__sparam *e = calloc(cap, sizeof *e);
    *out = e;
    *n = 0;
    if (!e)
        return DS_ERR_NOMEM;
    ds__pvalue pv[DS_SWEEP_P_COUNT];
    uint64_t scratch[DS_SWEEP_P_COUNT];
    ds__sweep_pvalues(s, pv, scratch);
    for (; m < DS_SWEEP_P_COUNT; m++) {
        e[m].pv = pv[m];
        e[m].role = DS__PR_SWEEP;
        e[m].scalar = scratch[m];
        if (!pv[m].axis)
            e[m].pv.values = &e[m].scalar;
    }
    for (size_t k = 0; k < s->n_axes; k++, m++) {
        e[m].pv = (ds__pvalue){.name = s->axes[k].param ? s->axes[k].param : "",
                               .kind = DS__PV_F64,
                               .axis = 1,
                               .count = s->axes[k].count,
                               .values = (void *)s->axes[k].values};
        e[m].role = DS__PR_AXIS;
        e[m].row = ds__sweep_row(s->axes[k].param);
    }
    for (size_t q = 0; q < ds__nparam_fields; q++) {
        const ds__param_field *f = &ds__param_fields[q];
        if (ds__sweep_spec_sets(f) || !ds__param_applies(f, &s->model) || is_axis_row(s, f))
            continue;
        e[m].scalar = ds__sweep_row_bits(f, &s->model);
        e[m].pv = (ds__pvalue){.name = f->name,
                               .kind = f->type == DS__PT_F64 ? DS__PV_F64 : DS__PV_U64,
                               .count = 1,
                               .values = &e[m].scalar};
        e[m].role = DS__PR_MODEL;
        e[m].row = f;
        m++;
    }
    if (s->model.delay.kind == DS_DELAY_EMPIRICAL && s->model.delay.samples) {
        e[m].pv = (ds__pvalue){.name = "samples",
                               .kind = DS__PV_F64,
                               .axis = 1,
                               .count = s->model.delay.nsamples,
                               .values = (void *)s->model.delay.samples};
        e[m].role = DS__PR_SAMPLES;
        m++;
    }
    *n = m;
    return DS_OK;
}

/* ---------------------------------------------------------------- reading back */

ds_status ds__sread_init(ds__sread *r) {
    memset(r, 0, sizeof *r);
    ds__sweep_pvalue_names(r->fixed);
    r->samples = (ds__pvalue){.name = "samples", .kind = DS__PV_F64, .axis = 1, .optional = 1};
    if (!(r->model = calloc(ds__nparam_fields, sizeof *r->model)))
        return DS_ERR_NOMEM;
    for (size_t q = 0; q < ds__nparam_fields; q++) {
        const ds__param_field *f = &ds__param_fields[q];
        r->model[q] = (ds__pvalue){.name = f->name,
                                   .kind = f->type == DS__PT_F64 ? DS__PV_F64 : DS__PV_U64,
                                   .optional = 1};
    }
    return DS_OK;
}

void ds__sread_free(ds__sread *r) {
    ds__sweep_pvalues_free(r->fixed);
    for (size_t q = 0; r->model && q < ds__nparam_fields; q++)
        free(r->model[q].values);
    free(r->model);
    free(r->samples.values);
    for (size_t k = 0; k < r->n_axes; k++) {
        free(r->axis_names[k]);
        free(r->axes[k].values);
    }
    free(r->axis_names);
    free(r->axes);
    free(r->spec_axes);
    memset(r, 0, sizeof *r);
}

ds__pvalue *ds__sread_slot(ds__sread *r, const char *name, int axis) {
    if (axis) {
        size_t n = r->n_axes;
        char **names = realloc(r->axis_names, (n + 1) * sizeof *names);
        if (names)
            r->axis_names = names;
        ds__pvalue *axes = names ? realloc(r->axes, (n + 1) * sizeof *axes) : NULL;
        if (axes)
            r->axes = axes;
        char *copy = axes && n < DS__MAX_AXES ? strdup(name) : NULL;
        if (!copy)
            return NULL;
        names[n] = copy;
        axes[n] = (ds__pvalue){.name = copy, .kind = DS__PV_F64, .axis = 1};
        r->n_axes = n + 1;
        return &axes[n];
    }
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++)
        if (!strcmp(pname(k), name))
            return &r->fixed[k];
    if (!strcmp(name, "samples"))
        return &r->samples;
    const ds__param_field *f = ds__sweep_row(name);
    if (f && !ds__sweep_spec_sets(f))
        return &r->model[f - ds__param_fields];
    return NULL;
}

/* The fixed parameters into s (axes borrowed from r). */
static ds_status fixed_spec(const ds__pvalue *pv, ds_sweep_spec *s, char *msg, size_t len) {
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++)
        if ((pv[k].count && !pv[k].values) || (!params[k].axis && pv[k].count != 1)) {
            snprintf(msg, len, "the sweep parameter '%s' has %zu values", pname(k), pv[k].count);
            return DS_ERR_FORMAT;
        }
    const uint64_t *u[DS_SWEEP_P_COUNT];
    const double *d[DS_SWEEP_P_COUNT];
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        u[k] = pv[k].values;
        d[k] = pv[k].values;
    }
    if (*u[DS_SWEEP_P_VERSION] != DS_SWEEP_FORMAT_VERSION) {
        snprintf(msg, len, "format_version is %" PRIu64 " there, %d in this version",
                 *u[DS_SWEEP_P_VERSION], DS_SWEEP_FORMAT_VERSION);
        return DS_ERR_FORMAT;
    }
    s->agents = d[DS_SWEEP_P_AGENTS];
    s->n_agents = pv[DS_SWEEP_P_AGENTS].count;
    s->coupling = d[DS_SWEEP_P_COUPLING];
    s->n_coupling = pv[DS_SWEEP_P_COUPLING].count;
    s->mu = d[DS_SWEEP_P_MU];
    s->n_mu = pv[DS_SWEEP_P_MU].count;
    s->sigma = d[DS_SWEEP_P_SIGMA];
    s->n_sigma = pv[DS_SWEEP_P_SIGMA].count;
    s->realizations = *u[DS_SWEEP_P_REALIZATIONS];
    s->dt = *d[DS_SWEEP_P_DT];
    s->t_end = *d[DS_SWEEP_P_T_END];
    s->window_t1 = *d[DS_SWEEP_P_WINDOW_T1];
    s->window_t2 = *d[DS_SWEEP_P_WINDOW_T2];
    s->box = *d[DS_SWEEP_P_BOX];
    s->delay_min = *d[DS_SWEEP_P_DELAY_MIN];
    s->delay_max = *d[DS_SWEEP_P_DELAY_MAX];
    s->seed = *u[DS_SWEEP_P_SEED];
    s->delay_seed = *u[DS_SWEEP_P_DELAY_SEED];
    s->per_run_initial = *u[DS_SWEEP_P_INITIAL_MODE] != 0;
    s->ics = *u[DS_SWEEP_P_ICS];
    s->classify.ring_fraction = *d[DS_SWEEP_P_RING_FRACTION];
    s->classify.speed_tol = *d[DS_SWEEP_P_SPEED_TOL];
    s->classify.alignment = *d[DS_SWEEP_P_ALIGNMENT];
    return DS_OK;
}

/* The model: the default, with every stored row (a row absent from the file is at its default:
 * the file was written before the row existed, by a build whose runs had that value). */
static ds_status model_spec(ds__sread *r, ds_params *m, char *msg, size_t len) {
    *m = ds_params_default();
    for (size_t q = 0; q < ds__nparam_fields; q++) {
        const ds__pvalue *pv = &r->model[q];
        if (pv->count > 1) {
            snprintf(msg, len, "the model parameter '%s' has %zu values", pv->name, pv->count);
            return DS_ERR_FORMAT;
        }
        if (pv->count == 1)
            ds__sweep_row_set_bits(&ds__param_fields[q], m, *(const uint64_t *)pv->values);
    }
    if (r->samples.count > 0) {
        if (m->delay.nsamples != r->samples.count) {
            snprintf(msg, len, "nsamples is %zu, but %zu samples are stored", m->delay.nsamples,
                     r->samples.count);
            return DS_ERR_FORMAT;
        }
        m->delay.samples = r->samples.values;
    }
    return DS_OK;
}

ds_status ds__sread_spec(ds__sread *r, ds_sweep_spec *s, char *msg, size_t len) {
    *s = ds_sweep_spec_default();
    ds_status st = fixed_spec(r->fixed, s, msg, len);
    if (st == DS_OK)
        st = model_spec(r, &s->model, msg, len);
    if (st != DS_OK || r->n_axes == 0)
        return st;
    free(r->spec_axes);
    if (!(r->spec_axes = calloc(r->n_axes, sizeof *r->spec_axes)))
        return DS_ERR_NOMEM;
    for (size_t k = 0; k < r->n_axes; k++)
        r->spec_axes[k] = (ds_sweep_axis){r->axis_names[k], r->axes[k].values, r->axes[k].count};
    s->axes = r->spec_axes;
    s->n_axes = r->n_axes;
    return DS_OK;
}

/* ---------------------------------------------------------------- signature */

/* The canonical serialisation: per parameter its role (1 byte), its name with its terminating
 * zero, its kind and count as 8 little-endian bytes, then each value's 8 bytes little-endian (a
 * double's IEEE bits, -0 as +0 so that values equal as numbers hash alike). */
static uint64_t hash_u64(uint64_t v, uint64_t h) {
    unsigned char b[8];
    for (int k = 0; k < 8; k++)
        b[k] = (unsigned char)(v >> (8 * k));
    return ds__fnv(b, 8, h);
}

static uint64_t value_bits(const ds__pvalue *p, size_t i) {
    uint64_t u;
    if (p->kind == DS__PV_U64)
        return ((const uint64_t *)p->values)[i];
    double d = ((const double *)p->values)[i];
    if (d == 0.0)
        d = 0.0;
    memcpy(&u, &d, sizeof u);
    return u;
}

ds_status ds__sweep_signature(const ds_sweep_spec *s, char out[17]) {
    ds__sparam *e = NULL;
    size_t n = 0;
    if (ds__sweep_serialise(s, &e, &n) != DS_OK)
        return DS_ERR_NOMEM;
    uint64_t h = DS__FNV_START;
    for (size_t k = 0; k < n; k++) {
        unsigned char role = (unsigned char)e[k].role;
        h = ds__fnv(&role, 1, h);
        h = ds__fnv(e[k].pv.name, strlen(e[k].pv.name) + 1, h);
        h = hash_u64((uint64_t)e[k].pv.kind, h);
        h = hash_u64((uint64_t)e[k].pv.count, h);
        for (size_t i = 0; i < e[k].pv.count; i++)
            h = hash_u64(value_bits(&e[k].pv, i), h);
    }
    free(e);
    snprintf(out, 17, "%016" PRIx64, h);
    return DS_OK;
}

/* ---------------------------------------------------------------- diff */

static void format_value(const ds__sparam *p, size_t i, char *buf, size_t len) {
    if (p->role == DS__PR_MODEL)
        ds__sweep_row_format(p->row, value_bits(&p->pv, i), buf, len);
    else if (p->pv.kind == DS__PV_U64)
        snprintf(buf, len, "%" PRIu64, ((const uint64_t *)p->pv.values)[i]);
    else
        ds__format_double(((const double *)p->pv.values)[i], buf, len);
}

static ds_sweep_param param_of(const ds__sparam *p, size_t k) {
    return p->role == DS__PR_SWEEP  ? (ds_sweep_param)k
           : p->role == DS__PR_AXIS ? DS_SWEEP_P_AXIS
                                    : DS_SWEEP_P_MODEL;
}

/* The first difference of two entries of one name: 1 and *d filled, or 0. */
static int diff_values(const ds__sparam *pa, const ds__sparam *pb, size_t k,
                       ds_sweep_difference *d) {
    size_t n = pa->pv.count < pb->pv.count ? pa->pv.count : pb->pv.count, i = 0;
    while (i < n && value_bits(&pa->pv, i) == value_bits(&pb->pv, i))
        i++;
    if (i == n && pa->pv.count == pb->pv.count)
        return 0;
    if (!d)
        return 1;
    d->param = param_of(pa, k);
    if (i == n) { /* one list is a prefix of the other */
        snprintf(d->name, sizeof d->name, "the length of %s", pa->pv.name);
        snprintf(d->a, sizeof d->a, "%zu", pa->pv.count);
        snprintf(d->b, sizeof d->b, "%zu", pb->pv.count);
        return 1;
    }
    if (pa->pv.axis && (pa->pv.count > 1 || pb->pv.count > 1))
        snprintf(d->name, sizeof d->name, "%s[%zu]", pa->pv.name, i);
    else
        snprintf(d->name, sizeof d->name, "%s", pa->pv.name);
    format_value(pa, i, d->a, sizeof d->a);
    format_value(pb, i, d->b, sizeof d->b);
    return 1;
}

static int set_diff(ds_sweep_difference *d, ds_sweep_param param, const char *name, const char *a,
                    const char *b) {
    if (d) {
        d->param = param;
        snprintf(d->name, sizeof d->name, "%s", name);
        snprintf(d->a, sizeof d->a, "%s", a);
        snprintf(d->b, sizeof d->b, "%s", b);
    }
    return 1;
}

/* The entries of role `role` after position from, by name: the first difference. */
static int diff_lists(const ds__sparam *ea, size_t na, const ds__sparam *eb, size_t nb,
                      ds_sweep_difference *d) {
    size_t ia = 0, ib = 0;
    while (ia < na || ib < nb) {
        const ds__sparam *pa = ia < na ? &ea[ia] : NULL, *pb = ib < nb ? &eb[ib] : NULL;
        if (pa && pb && pa->role == pb->role && !strcmp(pa->pv.name, pb->pv.name)) {
            if (diff_values(pa, pb, 0, d))
                return 1;
            ia++;
            ib++;
            continue;
        }
        /* A row one side has and the other not (another law: its kind differed first). */
        const ds__sparam *one = pa ? pa : pb;
        return set_diff(d, DS_SWEEP_P_MODEL, one->pv.name, pa == one ? "set" : "absent",
                        pa == one ? "absent" : "set");
    }
    return 0;
}

/* The extra axes: their number, each one's name, then the values (diff_lists). */
static int diff_axes(const ds_sweep_spec *a, const ds_sweep_spec *b, ds_sweep_difference *d) {
    char x[32], y[32];
    if (a->n_axes != b->n_axes) {
        snprintf(x, sizeof x, "%zu", a->n_axes);
        snprintf(y, sizeof y, "%zu", b->n_axes);
        return set_diff(d, DS_SWEEP_P_AXIS, "the number of axes", x, y);
    }
    for (size_t k = 0; k < a->n_axes; k++) {
        const char *na = a->axes[k].param ? a->axes[k].param : "",
                   *nb = b->axes[k].param ? b->axes[k].param : "";
        if (strcmp(na, nb) != 0) {
            snprintf(x, sizeof x, "axis %zu", k);
            return set_diff(d, DS_SWEEP_P_AXIS, x, na, nb);
        }
    }
    return 0;
}

int ds_sweep_spec_diff(const ds_sweep_spec *a, const ds_sweep_spec *b, ds_sweep_difference *d) {
    ds__sparam *ea = NULL, *eb = NULL;
    size_t na = 0, nb = 0;
    int differ = 1;
    if (ds__sweep_serialise(a, &ea, &na) != DS_OK || ds__sweep_serialise(b, &eb, &nb) != DS_OK) {
        set_diff(d, DS_SWEEP_P_NONE, "parameters", "(out of memory)", "(out of memory)");
        goto done;
    }
    for (size_t k = 0; k < DS_SWEEP_P_COUNT; k++)
        if (diff_values(&ea[k], &eb[k], k, d))
            goto done;
    if (diff_axes(a, b, d))
        goto done;
    differ = diff_lists(ea + DS_SWEEP_P_COUNT, na - DS_SWEEP_P_COUNT, eb + DS_SWEEP_P_COUNT,
                        nb - DS_SWEEP_P_COUNT, d);
done:
    free(ea);
    free(eb);
    return differ;
}

void ds__sweep_diff_message(const ds_sweep_difference *d, const char *where, char *msg,
                            size_t len) {
    snprintf(msg, len, "belongs to another sweep: %s is %s there, %s in %s", d->name, d->b, d->a,
             where);
}
