/*
 * sweep_spec.c - what a sweep is: the spec and its defaults, the table of its resolved
 * parameters (which the signature hashes, files store and merge compares, in one order), the
 * checks made before anything runs, and the plan (run index -> parameters).
 */
#include "sweep_internal.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

ds_sweep_spec ds_sweep_spec_default(void) {
    ds_sweep_spec s;
    memset(&s, 0, sizeof s);
    s.realizations = 100;
    s.seed = 1;
    s.delay_seed = 1;
    s.box = 1.0;
    s.dt = 0.01;
    s.t_end = 300.0;
    s.window_t1 = s.window_t2 = -1.0;
    s.delay_min = 0.0;
    s.delay_max = INFINITY;
    s.classify = ds_classify_params_default();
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

/* ---------------------------------------------------------------- the parameter table */

typedef struct {
    const char *name;
    ds__pv_kind kind;
    int axis;
} pdesc;

/* Indexed by ds_sweep_param: the order of the signature, the files and the comparison. */
static const pdesc params[DS_SWEEP_P_COUNT] = {
    [DS_SWEEP_P_VERSION] = {"format_version", DS__PV_U64, 0},
    [DS_SWEEP_P_AGENTS] = {"N", DS__PV_F64, 1},
    [DS_SWEEP_P_COUPLING] = {"a", DS__PV_F64, 1},
    [DS_SWEEP_P_MU] = {"mu", DS__PV_F64, 1},
    [DS_SWEEP_P_SIGMA] = {"sigma", DS__PV_F64, 1},
    [DS_SWEEP_P_REALIZATIONS] = {"R", DS__PV_U64, 0},
    [DS_SWEEP_P_DT] = {"dt", DS__PV_F64, 0},
    [DS_SWEEP_P_T_END] = {"t_end", DS__PV_F64, 0},
    [DS_SWEEP_P_WINDOW_T1] = {"window_t1", DS__PV_F64, 0},
    [DS_SWEEP_P_WINDOW_T2] = {"window_t2", DS__PV_F64, 0},
    [DS_SWEEP_P_BOX] = {"box", DS__PV_F64, 0},
    [DS_SWEEP_P_DELAY_MIN] = {"delay_min", DS__PV_F64, 0},
    [DS_SWEEP_P_DELAY_MAX] = {"delay_max", DS__PV_F64, 0},
    [DS_SWEEP_P_SEED] = {"seed", DS__PV_U64, 0},
    [DS_SWEEP_P_DELAY_SEED] = {"delay_seed", DS__PV_U64, 0},
    [DS_SWEEP_P_INITIAL_MODE] = {"initial_mode", DS__PV_U64, 0},
    [DS_SWEEP_P_RING_FRACTION] = {"ring_fraction", DS__PV_F64, 0},
    [DS_SWEEP_P_SPEED_TOL] = {"speed_tol", DS__PV_F64, 0},
    [DS_SWEEP_P_ALIGNMENT] = {"alignment", DS__PV_F64, 0},
};

const char *ds_sweep_param_name(ds_sweep_param p) {
    if ((int)p >= 0 && p < DS_SWEEP_P_COUNT)
        return params[p].name;
    return p == DS_SWEEP_P_MAX_MEMORY ? "max_memory" : "parameters";
}

void ds__sweep_pvalue_names(ds__pvalue pv[DS_SWEEP_P_COUNT]) {
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        pv[k].name = params[k].name;
        pv[k].kind = params[k].kind;
        pv[k].axis = params[k].axis;
        pv[k].count = 0;
        pv[k].values = NULL;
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
    const double *axes[DS__AXES] = {s->agents, s->coupling, s->mu, s->sigma};
    const size_t lens[DS__AXES] = {s->n_agents, s->n_coupling, s->n_mu, s->n_sigma};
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

ds_status ds__sweep_spec_from_pvalues(const ds__pvalue pv[DS_SWEEP_P_COUNT], ds_sweep_spec *s,
                                      char *msg, size_t len) {
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++)
        if (!pv[k].values || pv[k].count < 1 || (!params[k].axis && pv[k].count != 1)) {
            snprintf(msg, len, "the sweep parameter '%s' has %zu values", params[k].name,
                     pv[k].count);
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
    *s = ds_sweep_spec_default();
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
    s->classify.ring_fraction = *d[DS_SWEEP_P_RING_FRACTION];
    s->classify.speed_tol = *d[DS_SWEEP_P_SPEED_TOL];
    s->classify.alignment = *d[DS_SWEEP_P_ALIGNMENT];
    return DS_OK;
}

/* ---------------------------------------------------------------- signature and diff */

/* The canonical serialisation: per parameter its name with its terminating zero, its kind and
 * count as 8 little-endian bytes, then each value's 8 bytes little-endian (a double's IEEE bits,
 * -0 as +0 so that values equal as numbers hash alike). */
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

static void make_signature(const ds_sweep_spec *s, char out[17]) {
    ds__pvalue pv[DS_SWEEP_P_COUNT];
    uint64_t scratch[DS_SWEEP_P_COUNT];
    ds__sweep_pvalues(s, pv, scratch);
    uint64_t h = DS__FNV_START;
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        h = ds__fnv(pv[k].name, strlen(pv[k].name) + 1, h);
        h = hash_u64((uint64_t)pv[k].kind, h);
        h = hash_u64((uint64_t)pv[k].count, h);
        for (size_t i = 0; i < pv[k].count; i++)
            h = hash_u64(value_bits(&pv[k], i), h);
    }
    snprintf(out, 17, "%016" PRIx64, h);
}

void ds__format_double(double v, char *buf, size_t len) {
    for (int digits = 15; digits < 17; digits++) {
        snprintf(buf, len, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            return;
    }
    snprintf(buf, len, "%.17g", v);
}

static void format_value(const ds__pvalue *p, size_t i, char *buf, size_t len) {
    if (p->kind == DS__PV_U64)
        snprintf(buf, len, "%" PRIu64, ((const uint64_t *)p->values)[i]);
    else
        ds__format_double(((const double *)p->values)[i], buf, len);
}

int ds_sweep_spec_diff(const ds_sweep_spec *a, const ds_sweep_spec *b, ds_sweep_difference *d) {
    ds__pvalue pa[DS_SWEEP_P_COUNT], pb[DS_SWEEP_P_COUNT];
    uint64_t sa[DS_SWEEP_P_COUNT], sb[DS_SWEEP_P_COUNT];
    ds__sweep_pvalues(a, pa, sa);
    ds__sweep_pvalues(b, pb, sb);
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++) {
        size_t n = pa[k].count < pb[k].count ? pa[k].count : pb[k].count, i = 0;
        while (i < n && value_bits(&pa[k], i) == value_bits(&pb[k], i))
            i++;
        if (i == n && pa[k].count == pb[k].count)
            continue;
        if (d) {
            d->param = (ds_sweep_param)k;
            if (i == n) { /* one list is a prefix of the other */
                snprintf(d->name, sizeof d->name, "the length of %s", pa[k].name);
                snprintf(d->a, sizeof d->a, "%zu", pa[k].count);
                snprintf(d->b, sizeof d->b, "%zu", pb[k].count);
            } else {
                if (params[k].axis && (pa[k].count > 1 || pb[k].count > 1))
                    snprintf(d->name, sizeof d->name, "%s[%zu]", pa[k].name, i);
                else
                    snprintf(d->name, sizeof d->name, "%s", pa[k].name);
                format_value(&pa[k], i, d->a, sizeof d->a);
                format_value(&pb[k], i, d->b, sizeof d->b);
            }
        }
        return 1;
    }
    return 0;
}

void ds__sweep_diff_message(const ds_sweep_difference *d, const char *where, char *msg,
                            size_t len) {
    snprintf(msg, len, "belongs to another sweep: %s is %s there, %s in %s", d->name, d->b, d->a,
             where);
}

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
        return DS_SWEEP_P_NONE;
    }
}

/* The checks that need no plan: axes, counts (without overflow), thresholds. */
static ds_status check_shape(const ds_sweep_spec *s, uint64_t *total, ds_sweep_param *field,
                             char *msg, size_t len) {
    const size_t lens[DS__AXES] = {s->n_agents, s->n_coupling, s->n_mu, s->n_sigma};
    const double *axes[DS__AXES] = {s->agents, s->coupling, s->mu, s->sigma};
    uint64_t t = s->realizations;
    if (t < 1) {
        *field = DS_SWEEP_P_REALIZATIONS;
        snprintf(msg, len, "at least 1 realisation is needed");
        return DS_ERR_INVALID;
    }
    for (int k = 0; k < DS__AXES; k++) {
        *field = (ds_sweep_param)(DS_SWEEP_P_AGENTS + k);
        if (lens[k] < 1 || !axes[k]) {
            snprintf(msg, len, "no values");
            return DS_ERR_INVALID;
        }
        for (size_t i = 0; i < lens[k]; i++)
            if (!isfinite(axes[k][i]) || (k == 0 && (axes[k][i] < 2 || axes[k][i] > 1e9 ||
                                                     axes[k][i] != floor(axes[k][i])))) {
                snprintf(msg, len, "value %g is not %s", axes[k][i],
                         k ? "finite" : "a whole number of agents in [2, 1e9]");
                return DS_ERR_INVALID;
            }
        /* t * lens[k] <= DS_SWEEP_MAX_RUNS, tested by division so that nothing overflows. */
        if (lens[k] > DS_SWEEP_MAX_RUNS / t || t * lens[k] > DS_SWEEP_MAX_RUNS) {
            *field = DS_SWEEP_P_REALIZATIONS;
            snprintf(msg, len, "more than %llu runs (the product of the list lengths times R)",
                     (unsigned long long)DS_SWEEP_MAX_RUNS);
            return DS_ERR_INVALID;
        }
        t *= lens[k];
    }
    const double th[3] = {s->classify.ring_fraction, s->classify.speed_tol, s->classify.alignment};
    for (int k = 0; k < 3; k++)
        if (!isfinite(th[k]) || th[k] < 0.0) {
            *field = (ds_sweep_param)(DS_SWEEP_P_RING_FRACTION + k);
            snprintf(msg, len, "must be finite and >= 0, got %g", th[k]);
            return DS_ERR_INVALID;
        }
    *total = t;
    return DS_OK;
}

/* Every point: a valid run, within the memory limit. */
static ds_status check_points(const ds_sweep *sw, ds_sweep_param *field, char *msg, size_t len) {
    size_t limit = ds_memory_limit(sw->spec.max_memory);
    for (uint64_t run = 0; run < sw->total; run += sw->spec.realizations) {
        ds_params p;
        ds_run_record rec;
        ds_param_id id = DS_PARAM_NONE;
        ds_sweep_run_params(sw, run, &p, &rec);
        if (ds_params_check_run(&p, sw->spec.t_end, &id, msg, len) != DS_OK) {
            *field = of_param_id(id);
            return DS_ERR_INVALID;
        }
        size_t need = ds_params_memory_estimate(&p);
        if (need > limit) {
            *field = DS_SWEEP_P_MAX_MEMORY;
            snprintf(msg, len,
                     "a run (N = %zu) needs an estimated %.3g GB, more than the %.3g GB allowed "
                     "(physical memory, or --max-memory)",
                     p.n, (double)need / 1073741824.0, (double)limit / 1073741824.0);
            return DS_ERR_TOO_BIG;
        }
    }
    return DS_OK;
}

static ds_status copy_spec(ds_sweep *sw, const ds_sweep_spec *spec) {
    const double *src[DS__AXES] = {spec->agents, spec->coupling, spec->mu, spec->sigma};
    const size_t lens[DS__AXES] = {spec->n_agents, spec->n_coupling, spec->n_mu, spec->n_sigma};
    sw->spec = *spec;
    for (int k = 0; k < DS__AXES; k++) {
        if (!(sw->axes[k] = malloc(lens[k] * sizeof(double))))
            return DS_ERR_NOMEM;
        memcpy(sw->axes[k], src[k], lens[k] * sizeof(double));
    }
    sw->spec.agents = sw->axes[0];
    sw->spec.coupling = sw->axes[1];
    sw->spec.mu = sw->axes[2];
    sw->spec.sigma = sw->axes[3];
    /* The default window made explicit, so that both forms give one signature. */
    if (sw->spec.window_t1 < 0.0 && sw->spec.window_t2 < 0.0) {
        sw->spec.window_t1 = 0.8 * sw->spec.t_end;
        sw->spec.window_t2 = sw->spec.t_end;
    }
    return DS_OK;
}

ds_status ds_sweep_create(const ds_sweep_spec *spec, ds_sweep **out, ds_sweep_param *field,
                          char *msg, size_t msg_len) {
    ds_sweep_param fscratch;
    char mscratch[8];
    if (!field)
        field = &fscratch;
    if (!msg) {
        msg = mscratch;
        msg_len = sizeof mscratch;
    }
    *field = DS_SWEEP_P_NONE;
    msg[0] = '\0';
    if (!spec || !out)
        return DS_ERR_INVALID;
    *out = NULL;
    uint64_t total = 0;
    ds_status st = check_shape(spec, &total, field, msg, msg_len);
    if (st != DS_OK)
        return st;
    ds_sweep *sw = calloc(1, sizeof *sw);
    if (!sw)
        return DS_ERR_NOMEM;
    sw->total = total;
    sw->points = total / spec->realizations;
    sw->shard_K = 1;
    if ((st = copy_spec(sw, spec)) != DS_OK ||
        (st = check_points(sw, field, msg, msg_len)) != DS_OK)
        goto fail;
    st = DS_ERR_NOMEM;
    sw->recs = calloc((size_t)total, sizeof *sw->recs);
    sw->done = calloc((size_t)total, 1);
    if (!sw->recs || !sw->done)
        goto fail;
    make_signature(&sw->spec, sw->signature);
    *out = sw;
    return DS_OK;
fail:
    ds_sweep_free(sw);
    return st;
}

void ds_sweep_free(ds_sweep *sw) {
    if (!sw)
        return;
    if (sw->journal)
        fclose(sw->journal);
    for (int k = 0; k < DS__AXES; k++)
        free(sw->axes[k]);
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

ds_status ds_sweep_run_params(const ds_sweep *sw, uint64_t run, ds_params *p, ds_run_record *rec) {
    const ds_sweep_spec *o = &sw->spec;
    if (run >= sw->total)
        return DS_ERR_INVALID;
    /* sigma varies fastest, then mu, a, N. */
    uint64_t point = run / o->realizations, r = run % o->realizations;
    uint64_t is = point % o->n_sigma, im = (point / o->n_sigma) % o->n_mu,
             ia = (point / o->n_sigma / o->n_mu) % o->n_coupling,
             iN = point / o->n_sigma / o->n_mu / o->n_coupling;
    *p = ds_params_default();
    p->n = (size_t)o->agents[iN];
    p->a = o->coupling[ia];
    p->delay.mu = o->mu[im];
    p->delay.sigma = o->sigma[is];
    p->delay.lower = o->delay_min;
    p->delay.upper = o->delay_max;
    p->dt = o->dt;
    p->box = o->box;
    p->seed = o->per_run_initial ? o->seed + run : o->seed;
    p->delay_seed = o->delay_seed + r;
    p->window_t1 = o->window_t1;
    p->window_t2 = o->window_t2;
    p->threads = 1;
    p->max_memory = o->max_memory;
    memset(rec, 0, sizeof *rec);
    rec->run = (int64_t)run;
    rec->point = (int64_t)point;
    rec->realization = (int64_t)r;
    rec->n = p->n;
    rec->a = p->a;
    rec->mu = p->delay.mu;
    rec->sigma = p->delay.sigma;
    rec->seed = p->seed;
    rec->delay_seed = p->delay_seed;
    return DS_OK;
}

int ds__sweep_matches_plan(const ds_sweep *sw, const ds_run_record *rec) {
    ds_params p;
    ds_run_record want;
    if (rec->run < 0 || ds_sweep_run_params(sw, (uint64_t)rec->run, &p, &want) != DS_OK)
        return 0;
    return rec->point == want.point && rec->realization == want.realization && rec->n == want.n &&
           rec->a == want.a && rec->mu == want.mu && rec->sigma == want.sigma &&
           rec->seed == want.seed && rec->delay_seed == want.delay_seed;
}

void ds__sweep_describe(const ds_sweep *sw, char *buf, size_t len) {
    const ds_sweep_spec *s = &sw->spec;
    snprintf(buf, len,
             "N=%zu values in [%.17g,%.17g];a=%zu values in [%.17g,%.17g];mu=%zu values in "
             "[%.17g,%.17g];sigma=%zu values in [%.17g,%.17g];R=%" PRIu64 ";seed=%" PRIu64
             ";delay_seed=%" PRIu64 ";ic=%s;box=%.17g;dt=%.17g;t_end=%.17g;window=%.17g:%.17g;"
             "delay_min=%.17g;delay_max=%.17g;ring_fraction=%.17g;speed_tol=%.17g;"
             "alignment=%.17g",
             s->n_agents, s->agents[0], s->agents[s->n_agents - 1], s->n_coupling, s->coupling[0],
             s->coupling[s->n_coupling - 1], s->n_mu, s->mu[0], s->mu[s->n_mu - 1], s->n_sigma,
             s->sigma[0], s->sigma[s->n_sigma - 1], s->realizations, s->seed, s->delay_seed,
             s->per_run_initial ? "per-run" : "fixed", s->box, s->dt, s->t_end, s->window_t1,
             s->window_t2, s->delay_min, s->delay_max, s->classify.ring_fraction,
             s->classify.speed_tol, s->classify.alignment);
}
