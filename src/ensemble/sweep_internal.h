/*
 * sweep_internal.h - the state of a ds_sweep shared by the files of the sweep engine:
 *   sweep_spec.c     spec defaults, checks, the plan
 *   sweep_signature.c  the table of the fixed parameters (the model's from their rows of the
 *                    registry, DS_PARAM_REGISTRY), the serialisation (signature, files,
 *                    comparison), the readers' collection of parameters, diff
 *   sweep_model.c    the model and the extra axes: which rows of the model's parameter table
 *                    (src/model/param_table.c) a sweep signs, varies or refuses, their values
 *   sweep_run.c      one run, the runs of a shard on OpenMP threads, recording
 *   sweep_journal.c  the journal: atomic creation, checksummed appends, loading with repair
 *   sweep_open.c     the shard, open (fresh / resume), loading a results file, finish
 *   sweep_results.c  records, point summaries, the results file, the CSVs
 *   sweep_merge.c    merging the results files of shards
 *   basins.c         the per-start fits and P(ring) curves (ds_sweep_ic_fits, _curve)
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_SWEEP_INTERNAL_H
#define DS_SWEEP_INTERNAL_H

#include "delayswarm_ensemble.h"
#include "internal.h" /* the model's parameter table (src/model) */
#include "records.h"

#include <stdint.h>
#include <stdio.h>

enum {
    DS__AXES = 4,     /* N, a, mu, sigma */
    DS__MAX_AXES = 64 /* extra axes (each names another row of the table, which is shorter) */
};

struct ds_sweep {
    ds_sweep_spec spec;     /* resolved; its pointers point into the copies below */
    double *axes[DS__AXES]; /* owned copies: N, a, mu, sigma */
    ds_sweep_axis *xaxes;   /* the extra axes (names: the table's), values in xvalues[k] */
    double **xvalues;
    const ds__param_field **xrows; /* the row of each extra axis */
    double *samples;               /* an empirical law's samples, copied */
    uint64_t total, points;        /* runs and parameter points of the whole sweep */
    char signature[17];            /* 16 hex digits */
    uint64_t shard_k, shard_K;
    ds_run_record *recs; /* total, indexed by run; valid where done[run] */
    unsigned char *done;
    uint64_t ndone;
    FILE *journal; /* open for appending once ds_sweep_open succeeded */
    double synced; /* ds__sweep_clock() of the journal's last fsync (group commit) */
    char *journal_path;
    int opened;
    char file_shard[64]; /* the shard attribute of the results file it was loaded from */
};

/* FNV-1a 64 over n bytes, continuing from h (start with DS__FNV_START). */
#define DS__FNV_START 0xcbf29ce484222325ull
/* Seconds between fsyncs of the journal at most (sweep_journal.c, group commit). */
#define DS__JOURNAL_SYNC_S 0.5
uint64_t ds__fnv(const void *data, size_t n, uint64_t h);

/* The fixed signed parameters of spec as named values (DS_SWEEP_P_COUNT entries); scalars point
 * into scratch (DS_SWEEP_P_COUNT uint64_t or doubles; any of them). */
void ds__sweep_pvalues(const ds_sweep_spec *spec, ds__pvalue pv[DS_SWEEP_P_COUNT],
                       uint64_t scratch[DS_SWEEP_P_COUNT]);
/* The table's names and kinds only (values NULL), for a reader to fill. */
void ds__sweep_pvalue_names(ds__pvalue pv[DS_SWEEP_P_COUNT]);
void ds__sweep_pvalues_free(ds__pvalue pv[DS_SWEEP_P_COUNT]);

/* ---------------------------------------------------------------- the whole serialisation */

typedef enum { DS__PR_SWEEP, DS__PR_AXIS, DS__PR_MODEL, DS__PR_SAMPLES } ds__prole;

/* One signed parameter: a fixed one (ds_sweep_param order), an extra axis, a row of the model's
 * table, or the samples of an empirical law. */
typedef struct {
    ds__pvalue pv;
    ds__prole role;
    const ds__param_field *row; /* DS__PR_AXIS, DS__PR_MODEL */
    uint64_t scalar;            /* the storage of a DS__PR_MODEL value */
} ds__sparam;

/* Every signed parameter of spec in signature order (fixed, extra axes, model rows, samples):
 * *out malloc'ed (values borrowed from spec or in the entries), NULL on DS_ERR_NOMEM. */
ds_status ds__sweep_serialise(const ds_sweep_spec *spec, ds__sparam **out, size_t *n);

/* What a reader (journal header, results file) collects before it becomes a spec. */
typedef struct {
    ds__pvalue fixed[DS_SWEEP_P_COUNT];
    ds__pvalue *model; /* ds__nparam_fields entries, by table row; count 0 = absent */
    ds__pvalue samples;
    size_t n_axes;
    char **axis_names;        /* n_axes malloc'ed names */
    ds__pvalue *axes;         /* n_axes lists (F64) */
    ds_sweep_axis *spec_axes; /* filled by ds__sread_spec */
} ds__sread;
/* Names and kinds set, nothing read; DS_ERR_NOMEM. */
ds_status ds__sread_init(ds__sread *r);
void ds__sread_free(ds__sread *r);
/* Stores one "param NAME" list (fixed, model row or samples) or, with axis, an extra axis:
 * the pvalue to fill, or NULL for a name this version does not know. */
ds__pvalue *ds__sread_slot(ds__sread *r, const char *name, int axis);
/* A spec from what was read (pointers into r). DS_ERR_FORMAT with the reason in msg if the
 * format version is not this one or a value is of the wrong length. */
ds_status ds__sread_spec(ds__sread *r, ds_sweep_spec *spec, char *msg, size_t len);

/* ---------------------------------------------------------------- the model (sweep_model.c) */

/* Whether row f is set by the spec itself (n, a, mu, sigma, delay bounds, dt, box, seeds,
 * window, threads, max_memory): not a model parameter of a sweep. */
int ds__sweep_spec_sets(const ds__param_field *f);
/* The row named `name`, or NULL. */
const ds__param_field *ds__sweep_row(const char *name);
/* A value of row f as the u64 the serialisation stores (integers exact, a double's bits). */
uint64_t ds__sweep_row_bits(const ds__param_field *f, const ds_params *p);
/* Sets row f of p from a stored u64 (as ds__sweep_row_bits gives it). */
void ds__sweep_row_set_bits(const ds__param_field *f, ds_params *p, uint64_t bits);
/* Sets row f of p to the number v (a whole number for integer rows, checked before). */
void ds__sweep_row_set(const ds__param_field *f, ds_params *p, double v);
/* A row's stored value for messages: %.17g shortest, an integer, a law's or history's name. */
void ds__sweep_row_format(const ds__param_field *f, uint64_t bits, char *buf, size_t len);
/* The extra axes checked (names, values) and their rows in rows[] (spec->n_axes). */
ds_status ds__sweep_check_axes(const ds_sweep_spec *spec, const ds__param_field **rows,
                               ds_sweep_error *err);
/* The model's own checks: no pointer besides the samples, no matrix law. */
ds_status ds__sweep_check_model(const ds_sweep_spec *spec, ds_sweep_error *err);
/* Steps 3 and 4 of the plan (delayswarm_ensemble.h) for point indices idx (N, a, mu, sigma
 * first, then the extra axes): the extra axes, then mu and sigma; rec->mu, rec->sigma too. */
ds_status ds__sweep_apply(const ds_sweep *sw, const uint64_t *idx, ds_params *p,
                          ds_run_record *rec);
/* ds__sweep_apply for a check: the axis `skip` left at the model's value (SIZE_MAX: none), and
 * the reason of a refused moment match (its field in *id). */
ds_status ds__sweep_apply_checked(const ds_sweep *sw, const uint64_t *idx, size_t skip,
                                  ds_params *p, ds_run_record *rec, ds_param_id *id, char *msg,
                                  size_t len);
/* The mu (k = 0) or sigma (k = 1) axis as signed: an empty one of the Gaussian (either) or
 * the fixed law (mu) is the model's own value, a list of one. */
void ds__sweep_mu_sigma(const ds_sweep_spec *s, int k, const double **v, size_t *n);

/* The signature of spec (16 hex digits and a zero); DS_ERR_NOMEM. */
ds_status ds__sweep_signature(const ds_sweep_spec *spec, char out[17]);

/* "another sweep: dt is B there, A in WHERE" for the first difference of two specs. */
void ds__sweep_diff_message(const ds_sweep_difference *d, const char *where, char *msg, size_t len);

/* The per-point axis indices of a point (N, a, mu, sigma, then the extra axes). */
void ds__sweep_point_index(const ds_sweep *sw, uint64_t point, uint64_t *idx);
/* Runs per point: K initial conditions times R realisations. */
static inline uint64_t ds__sweep_runs_per_point(const ds_sweep *sw) {
    return sw->spec.ics * sw->spec.realizations;
}
/* The number of points along axis q (0..3: N, a, mu, sigma, 1 for an empty one; then the
 * extra axes). */
uint64_t ds__sweep_axis_len(const ds_sweep *sw, size_t q);
/* Steps 1 and 2 of the plan for run `run`: the model, then the spec's own fields. */
void ds__sweep_base_params(const ds_sweep *sw, uint64_t run, ds_params *p);

/* 1 if rec's plan fields (point, realization, n, a, mu, sigma, seeds) are those of its run. */
int ds__sweep_matches_plan(const ds_sweep *sw, const ds_run_record *rec);
/* Stores rec as done (no journal; sweep_spec.c). */
void ds__sweep_store(ds_sweep *sw, const ds_run_record *rec);
/* A short human-readable line of the parameters (the results file's description). */
void ds__sweep_describe(const ds_sweep *sw, char *buf, size_t len);
/* Reads the results file at path into a new ds_sweep (ds_sweep_load without its argument
 * checks; sweep_open.c). */
ds_status ds__sweep_load_file(const char *path, ds_sweep **out, char *msg, size_t len);
/* The results file of sw at path with the shard attribute `shard` ("k/K", "merged";
 * sweep_results.c). */
ds_status ds__sweep_write_results_as(const ds_sweep *sw, const char *path, const char *shard);

/* The journal (sweep_journal.c). */
typedef enum {
    DS__JOURNAL_ABSENT = 0, /* no file, or no complete header and no runs: replaceable */
    DS__JOURNAL_VALID
} ds__journal_kind;
/* Looks at the journal at path without changing it: its kind, or DS_ERR_FORMAT (not a journal,
 * or one of an older version that holds runs) or DS_ERR_TOO_BIG (a line beyond
 * ds_text_input_max(max_memory), the sweep's memory limit) with the reason in msg. */
ds_status ds__journal_probe(const char *path, size_t max_memory, ds__journal_kind *kind, char *msg,
                            size_t len);
/* Creates the journal of sw at sw->journal_path atomically and leaves it open for appending. */
ds_status ds__journal_create(ds_sweep *sw, char *msg, size_t len);
/* Loads a valid journal into sw (refusing another sweep or shard, a failed checksum, a run off
 * the plan), truncates a torn last line and leaves it open for appending. */
ds_status ds__journal_resume(ds_sweep *sw, char *msg, size_t len);
/* One checksummed line, flushed and fsync'ed. */
ds_status ds__journal_append(ds_sweep *sw, const ds_run_record *rec);

/* The shortest %.Ng (N = 15..17) that reads back as v. */
void ds__format_double(double v, char *buf, size_t len);

/* Monotonic seconds. */
double ds__sweep_clock(void);

#endif /* DS_SWEEP_INTERNAL_H */
