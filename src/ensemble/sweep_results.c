/*
 * sweep_results.c - a sweep's outputs: its finished runs and point summaries, the results file
 * with the resolved parameters (the extra axes as lists and a table of every point's values),
 * and the CSVs of runs, points and per-start fits, each written under a temporary name and
 * renamed when complete.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"
#include "atomic.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

ds_status ds_sweep_records(const ds_sweep *sw, ds_run_record **runs, size_t *n) {
    *runs = malloc((sw->ndone ? sw->ndone : 1) * sizeof **runs);
    *n = 0;
    if (!*runs)
        return DS_ERR_NOMEM;
    for (uint64_t q = 0; q < sw->total; q++)
        if (sw->done[q])
            (*runs)[(*n)++] = sw->recs[q];
    return DS_OK;
}

ds_status ds_sweep_summaries(const ds_sweep *sw, ds_point_summary **points, size_t *n) {
    ds_run_record *runs = NULL;
    size_t nr = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds_point_summaries(runs, nr, points, n);
    free(runs);
    return st;
}

/* The names of the extra axes joined by commas (the /sweep@axes attribute and the "columns"
 * of /sweep/axis_values); malloc'ed. */
static char *axis_names(const ds_sweep_spec *s) {
    size_t len = 1;
    for (size_t k = 0; k < s->n_axes; k++)
        len += strlen(s->axes[k].param) + 1;
    char *t = malloc(len);
    if (!t)
        return NULL;
    t[0] = '\0';
    for (size_t k = 0; k < s->n_axes; k++) {
        if (k)
            strcat(t, ",");
        strcat(t, s->axes[k].param);
    }
    return t;
}

/* The extra axes as the results file stores them (read_axes reads them back), and the table
 * /sweep/axis_values (points x n_axes) of every point's values: pv[0..3], storage malloc'ed in
 * *store (lengths, lists, table one after the other) and *names. */
static ds_status axes_pvalues(const ds_sweep *sw, ds__pvalue pv[4], void **store, char **names) {
    const ds_sweep_spec *s = &sw->spec;
    size_t total = 0, na = s->n_axes;
    for (size_t k = 0; k < na; k++)
        total += s->axes[k].count;
    *names = axis_names(s);
    uint64_t *lengths = malloc((na + total + (size_t)sw->points * na + 1) * sizeof(uint64_t));
    *store = lengths;
    if (!*names || !lengths)
        return DS_ERR_NOMEM;
    double *lists = (double *)(lengths + na), *table = lists + total, *at = lists;
    for (size_t k = 0; k < na; k++) {
        lengths[k] = s->axes[k].count;
        memcpy(at, s->axes[k].values, s->axes[k].count * sizeof(double));
        at += s->axes[k].count;
    }
    for (uint64_t q = 0; q < sw->points; q++)
        ds_sweep_axis_values(sw, q, table + q * na);
    pv[0] =
        (ds__pvalue){.name = "axes", .kind = DS__PV_STR, .count = strlen(*names), .values = *names};
    pv[1] = (ds__pvalue){
        .name = "axis_lengths", .kind = DS__PV_U64, .axis = 1, .count = na, .values = lengths};
    pv[2] = (ds__pvalue){
        .name = "axis_lists", .kind = DS__PV_F64, .axis = 1, .count = total, .values = lists};
    pv[3] = (ds__pvalue){.name = "axis_values",
                         .kind = DS__PV_F64,
                         .axis = 1,
                         .count = (size_t)sw->points * na,
                         .values = table,
                         .cols = na,
                         .columns = *names};
    return DS_OK;
}

ds_status ds__sweep_write_results_as(const ds_sweep *sw, const char *path, const char *shard) {
    ds__sparam *e = NULL;
    ds__pvalue *pv = NULL;
    ds__results_meta meta;
    ds_run_record *runs = NULL;
    size_t nr = 0, ne = 0, np = 0;
    void *store = NULL;
    char *names = NULL;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds__sweep_serialise(&sw->spec, &e, &ne);
    if (st == DS_OK && !(pv = calloc(ne + 4, sizeof *pv)))
        st = DS_ERR_NOMEM;
    /* The fixed parameters, the model's rows and the samples by name; the extra axes as lists. */
    for (size_t k = 0; st == DS_OK && k < ne; k++)
        if (e[k].role != DS__PR_AXIS)
            pv[np++] = e[k].pv;
    if (st == DS_OK && sw->spec.n_axes > 0 &&
        (st = axes_pvalues(sw, pv + np, &store, &names)) == DS_OK)
        np += 4;
    if (st == DS_OK) {
        memset(&meta, 0, sizeof meta);
        snprintf(meta.signature, sizeof meta.signature, "%s", sw->signature);
        ds__sweep_describe(sw, meta.description, sizeof meta.description);
        snprintf(meta.shard, sizeof meta.shard, "%s", shard);
        meta.total_runs = sw->total;
        st = ds__results_write_params(path, runs, nr, &meta, pv, np);
    }
    free(store);
    free(names);
    free(pv);
    free(e);
    free(runs);
    return st;
}

ds_status ds_sweep_write_results(const ds_sweep *sw, const char *path) {
    char shard[64];
    snprintf(shard, sizeof shard, "%" PRIu64 "/%" PRIu64, sw->shard_k, sw->shard_K);
    return ds__sweep_write_results_as(sw, path, shard);
}

/* path.tmp, written by fn, renamed when complete. */
static ds_status write_atomic(const char *path, int (*fn)(FILE *, const void *), const void *arg) {
    char *tmp = ds__tmp_name(path);
    if (!tmp)
        return DS_ERR_NOMEM;
    FILE *f = fopen(tmp, "w");
    int ok = f && fn(f, arg) == 0;
    if (f && fclose(f) != 0)
        ok = 0;
    ds_status st = ds__commit(tmp, path, ok ? DS_OK : DS_ERR_IO);
    free(tmp);
    return st;
}

/* The CSV header: the record's columns, then one per extra axis named after its parameter. */
static int csv_header(FILE *f, const ds__record_type *t, const ds_sweep *sw) {
    const char *names[DS__MAX_AXES];
    for (size_t k = 0; k < sw->spec.n_axes; k++)
        names[k] = sw->spec.axes[k].param;
    return ds__record_csv_header_extra(f, t, names, sw->spec.n_axes);
}

static int csv_row(FILE *f, const ds__record_type *t, const ds_sweep *sw, const void *rec,
                   int64_t point) {
    double v[DS__MAX_AXES];
    if (ds_sweep_axis_values(sw, (uint64_t)point, v) != DS_OK)
        return -1;
    return ds__record_csv_row_extra(f, t, rec, v, sw->spec.n_axes);
}

static int runs_csv(FILE *f, const void *arg) {
    const ds_sweep *sw = arg;
    if (csv_header(f, &ds__run_record_type, sw) != 0)
        return -1;
    for (uint64_t q = 0; q < sw->total; q++)
        if (sw->done[q] &&
            csv_row(f, &ds__run_record_type, sw, &sw->recs[q], sw->recs[q].point) != 0)
            return -1;
    return 0;
}

typedef struct {
    const ds_sweep *sw;
    const ds_point_summary *ps;
    size_t n;
} points_arg;

static int points_csv(FILE *f, const void *arg) {
    const points_arg *pa = arg;
    if (csv_header(f, &ds__point_record_type, pa->sw) != 0)
        return -1;
    for (size_t q = 0; q < pa->n; q++)
        if (csv_row(f, &ds__point_record_type, pa->sw, &pa->ps[q], pa->ps[q].point) != 0)
            return -1;
    return 0;
}

typedef struct {
    const ds_sweep *sw;
    const ds_ic_fit *fits;
    size_t n;
} fits_arg;

static int fits_csv(FILE *f, const void *arg) {
    const fits_arg *fa = arg;
    if (csv_header(f, &ds__ic_fit_type, fa->sw) != 0)
        return -1;
    for (size_t q = 0; q < fa->n; q++)
        if (csv_row(f, &ds__ic_fit_type, fa->sw, &fa->fits[q], fa->fits[q].point) != 0)
            return -1;
    return 0;
}

ds_status ds_sweep_write_ic_csv(const ds_sweep *sw, const char *path) {
    fits_arg fa = {sw, NULL, 0};
    ds_ic_fit *fits = NULL;
    ds_status st = ds_sweep_ic_fits(sw, &fits, &fa.n);
    fa.fits = fits;
    if (st == DS_OK)
        st = write_atomic(path, fits_csv, &fa);
    free(fits);
    return st;
}

ds_status ds_sweep_write_runs_csv(const ds_sweep *sw, const char *path) {
    return write_atomic(path, runs_csv, sw);
}

ds_status ds_sweep_write_points_csv(const ds_sweep *sw, const char *path) {
    points_arg pa = {sw, NULL, 0};
    ds_point_summary *ps = NULL;
    ds_status st = ds_sweep_summaries(sw, &ps, &pa.n);
    pa.ps = ps;
    if (st == DS_OK)
        st = write_atomic(path, points_csv, &pa);
    free(ps);
    return st;
}
