/*
 * param_table.c - the one list of the resolved parameters of a run (ds_params) as named values:
 * what the H5MD "parameters" group, the mean field's and the JSON summaries store. A new model
 * parameter is one row here (and one in the checkpoint's table, src/io/checkpoint.c, which
 * stores everything needed to continue, not only what is reported).
 */
#include "internal.h"

#include <stddef.h>
#include <string.h>

#define ROW(name, json, type, field, kinds)                                                        \
    { name, json, type, offsetof(ds_params, field), kinds }
#define K(kind) (1u << (kind))
#define GAUSS K(DS_DELAY_TRUNC_GAUSS)

/* Rows in the order of the files; kinds 0: every law. */
const ds__param_field ds__param_fields[] = {
    ROW("n", "N", DS__PT_SIZE, n, 0),
    ROW("a", NULL, DS__PT_F64, a, 0),
    ROW("delay_kind", "delays", DS__PT_DELAY_KIND, delay.kind, 0),
    ROW("mu", NULL, DS__PT_F64, delay.mu, GAUSS | K(DS_DELAY_FIXED)),
    ROW("sigma", NULL, DS__PT_F64, delay.sigma, GAUSS),
    ROW("delay_min", NULL, DS__PT_F64, delay.lower, GAUSS | K(DS_DELAY_MIXTURE)),
    ROW("delay_max", NULL, DS__PT_F64, delay.upper, GAUSS | K(DS_DELAY_MIXTURE)),
    ROW("lo", NULL, DS__PT_F64, delay.lo, K(DS_DELAY_UNIFORM)),
    ROW("hi", NULL, DS__PT_F64, delay.hi, K(DS_DELAY_UNIFORM)),
    ROW("shape", NULL, DS__PT_F64, delay.shape, K(DS_DELAY_GAMMA)),
    ROW("scale", NULL, DS__PT_F64, delay.scale, K(DS_DELAY_GAMMA)),
    ROW("m", NULL, DS__PT_F64, delay.m, K(DS_DELAY_LOGNORMAL)),
    ROW("s", NULL, DS__PT_F64, delay.s, K(DS_DELAY_LOGNORMAL)),
    ROW("mean", NULL, DS__PT_F64, delay.mean, K(DS_DELAY_EXPONENTIAL)),
    ROW("shift", NULL, DS__PT_F64, delay.shift,
        K(DS_DELAY_GAMMA) | K(DS_DELAY_LOGNORMAL) | K(DS_DELAY_EXPONENTIAL)),
    ROW("w", NULL, DS__PT_F64, delay.w, K(DS_DELAY_MIXTURE)),
    ROW("mu1", NULL, DS__PT_F64, delay.mu1, K(DS_DELAY_MIXTURE)),
    ROW("sigma1", NULL, DS__PT_F64, delay.sigma1, K(DS_DELAY_MIXTURE)),
    ROW("mu2", NULL, DS__PT_F64, delay.mu2, K(DS_DELAY_MIXTURE)),
    ROW("sigma2", NULL, DS__PT_F64, delay.sigma2, K(DS_DELAY_MIXTURE)),
    ROW("nsamples", NULL, DS__PT_SIZE, delay.nsamples, K(DS_DELAY_EMPIRICAL)),
    ROW("allow_asymmetric", NULL, DS__PT_INT, allow_asymmetric, 0),
    ROW("asymmetric_draws", NULL, DS__PT_INT, asymmetric_draws, 0),
    ROW("alpha", NULL, DS__PT_F64, alpha, 0),
    ROW("beta", NULL, DS__PT_F64, beta, 0),
    ROW("repulsion", NULL, DS__PT_F64, repulsion, 0),
    ROW("repulsion_length", NULL, DS__PT_F64, repulsion_length, 0),
    ROW("repulsion_delayed", NULL, DS__PT_INT, repulsion_delayed, 0),
    ROW("graph", NULL, DS__PT_GRAPH, graph, 0),
    ROW("graph_p", NULL, DS__PT_F64, graph_p, 0),
    ROW("graph_k", NULL, DS__PT_SIZE, graph_k, 0),
    ROW("graph_beta", NULL, DS__PT_F64, graph_beta, 0),
    ROW("graph_seed", NULL, DS__PT_U64, graph_seed, 0),
    ROW("normalize", NULL, DS__PT_NORMALIZE, normalize, 0),
    ROW("switch_rate", NULL, DS__PT_F64, switch_rate, 0),
    ROW("modulation_eps", NULL, DS__PT_F64, modulation_eps, 0),
    ROW("modulation_omega", NULL, DS__PT_F64, modulation_omega, 0),
    ROW("noise", NULL, DS__PT_F64, noise, 0),
    ROW("noise_kind", NULL, DS__PT_NOISE_KIND, noise_kind, 0),
    ROW("noise_seed", NULL, DS__PT_U64, noise_seed, 0),
    ROW("signal_speed", NULL, DS__PT_F64, signal_speed, 0),
    ROW("signal_explicit", NULL, DS__PT_INT, signal_explicit, 0),
    ROW("signal_range", NULL, DS__PT_F64, signal_range, 0),
    ROW("dt", NULL, DS__PT_F64, dt, 0),
    ROW("seed", NULL, DS__PT_U64, seed, 0),
    ROW("delay_seed", NULL, DS__PT_U64, delay_seed, 0),
    ROW("box", NULL, DS__PT_F64, box, 0),
    ROW("initial_velocity", NULL, DS__PT_VELOCITY, initial_velocity, 0),
    ROW("history", NULL, DS__PT_HISTORY, history, 0),
    ROW("window_t1", NULL, DS__PT_F64, window_t1, 0),
    ROW("window_t2", NULL, DS__PT_F64, window_t2, 0),
    ROW("threads", NULL, DS__PT_INT, threads, 0),
    ROW("max_memory", NULL, DS__PT_SIZE, max_memory, 0),
    ROW("stencils", NULL, DS__PT_STENCILS, stencils, 0),
};
const size_t ds__nparam_fields = sizeof ds__param_fields / sizeof ds__param_fields[0];

int ds__param_applies(const ds__param_field *f, const ds_params *p) {
    return f->kinds == 0 ||
           ((unsigned)p->delay.kind < 32u && (f->kinds & (1u << (unsigned)p->delay.kind)));
}

double ds__param_number(const ds__param_field *f, const ds_params *p) {
    const unsigned char *at = (const unsigned char *)p + f->off;
    switch (f->type) {
    case DS__PT_F64:
        return *(const double *)at;
    case DS__PT_U64:
        return (double)*(const uint64_t *)at;
    case DS__PT_SIZE:
        return (double)*(const size_t *)at;
    default:
        return (double)*(const int *)at;
    }
}

const char *ds_history_kind_name(ds_history_kind kind) {
    switch (kind) {
    case DS_HISTORY_CONSTANT:
        return "constant";
    case DS_HISTORY_LINEAR:
        return "linear";
    case DS_HISTORY_CALLBACK:
        return "callback";
    case DS_HISTORY_ZERO:
        return "zero";
    }
    return "unknown";
}

const char *ds_noise_kind_name(ds_noise_kind kind) {
    switch (kind) {
    case DS_NOISE_VELOCITY:
        return "velocity";
    case DS_NOISE_HEADING:
        return "heading";
    }
    return "unknown";
}

const char *ds_initial_velocity_name(ds_initial_velocity v) {
    switch (v) {
    case DS_VELOCITY_REST:
        return "rest";
    case DS_VELOCITY_UNIT:
        return "unit";
    case DS_VELOCITY_UNIFORM:
        return "uniform";
    }
    return "unknown";
}

const char *ds_stencils_name(ds_stencils mode) {
    switch (mode) {
    case DS_STENCILS_AUTO:
        return "auto";
    case DS_STENCILS_STORED:
        return "stored";
    case DS_STENCILS_REGENERATE:
        return "regenerate";
    }
    return "unknown";
}

const char *ds__param_text(const ds__param_field *f, const ds_params *p) {
    const void *at = (const unsigned char *)p + f->off;
    switch (f->type) {
    case DS__PT_DELAY_KIND:
        return ds_delay_kind_name(*(const ds_delay_kind *)at);
    case DS__PT_HISTORY:
        return ds_history_kind_name(*(const ds_history_kind *)at);
    case DS__PT_GRAPH:
        return ds_graph_kind_name(*(const ds_graph_kind *)at);
    case DS__PT_NORMALIZE:
        return ds_normalize_name(*(const ds_normalize *)at);
    case DS__PT_NOISE_KIND:
        return ds_noise_kind_name(*(const ds_noise_kind *)at);
    case DS__PT_VELOCITY:
        return ds_initial_velocity_name(*(const ds_initial_velocity *)at);
    case DS__PT_STENCILS:
        return ds_stencils_name(*(const ds_stencils *)at);
    default:
        return NULL;
    }
}

int ds_param_info_get(size_t k, ds_param_info *out) {
    if (k >= ds__nparam_fields || !out)
        return 0;
    const ds__param_field *f = &ds__param_fields[k];
    out->name = f->name;
    out->offset = f->off;
    out->kinds = f->kinds;
    switch (f->type) {
    case DS__PT_F64:
        out->type = DS_PTYPE_DOUBLE;
        break;
    case DS__PT_U64:
        out->type = DS_PTYPE_UINT64;
        break;
    case DS__PT_SIZE:
        out->type = DS_PTYPE_SIZE;
        break;
    case DS__PT_INT:
        out->type = DS_PTYPE_INT;
        break;
    default:
        out->type = DS_PTYPE_ENUM;
        break;
    }
    return 1;
}

/* The enum rows are written as ints (ds_param_info's DS_PTYPE_ENUM). */
_Static_assert(sizeof(ds_delay_kind) == sizeof(int) && sizeof(ds_history_kind) == sizeof(int) &&
                   sizeof(ds_graph_kind) == sizeof(int) && sizeof(ds_normalize) == sizeof(int) &&
                   sizeof(ds_noise_kind) == sizeof(int) &&
                   sizeof(ds_initial_velocity) == sizeof(int) && sizeof(ds_stencils) == sizeof(int),
               "enums of ds_params are int-sized");

const char *ds_param_enum_name(size_t k, int v) {
    if (k >= ds__nparam_fields)
        return NULL;
    const ds__param_field *f = &ds__param_fields[k];
    if (!ds__param_text(f, &(ds_params){0}))
        return NULL;
    if (v < 0)
        return "unknown";
    ds_params p = ds_params_default();
    unsigned char *at = (unsigned char *)&p + f->off;
    memcpy(at, &v, sizeof v);
    return ds__param_text(f, &p);
}
