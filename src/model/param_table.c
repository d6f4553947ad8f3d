/*
 * param_table.c - the resolved parameters of a run (ds_params) as named values, from the field
 * rows of the registry (DS_PARAM_REGISTRY, delayswarm_params.h): what the H5MD "parameters"
 * group, the mean field's and the JSON summaries store, and the public view of that table
 * (ds_param_info_get, ds_param_enum_name). A new model parameter is one registry row (which
 * gives the checkpoint's and the sweep signature's rows too) plus its check.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stddef.h>
#include <string.h>

#define ROW(tag, id, name, option, field, type, json, kinds, ckpt, sig)                            \
    DS__PARAM_FIELD_##tag(                                                                         \
        {DS__PARAM_UNDER name, json, DS__PT_##type, offsetof(ds_params, field), kinds}, )

/* The field rows of the registry, in the order of the files. */
const ds__param_field ds__param_fields[] = {DS_PARAM_REGISTRY(ROW)};
#undef ROW
const size_t ds__nparam_fields = sizeof ds__param_fields / sizeof ds__param_fields[0];

const char *ds__param_key(size_t off) {
    for (size_t k = 0; k < ds__nparam_fields; k++)
        if (ds__param_fields[k].off == off)
            return ds__param_fields[k].json ? ds__param_fields[k].json : ds__param_fields[k].name;
    return NULL;
}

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
    out->key = f->json ? f->json : f->name;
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
