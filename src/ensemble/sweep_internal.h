/*
 * sweep_internal.h - the state of a ds_sweep shared by the files of the sweep engine:
 *   sweep_spec.c     spec defaults, checks, the parameter table, signature, diff, the plan
 *   sweep_run.c      one run, the runs of a shard on OpenMP threads, recording
 *   sweep_journal.c  the journal: atomic creation, checksummed appends, loading with repair
 *   sweep_io.c       open (fresh / resume), results files, CSVs, figures, load, merge
 */
#ifndef DS_SWEEP_INTERNAL_H
#define DS_SWEEP_INTERNAL_H

#include "delayswarm.h"
#include "records.h"

#include <stdint.h>
#include <stdio.h>

enum { DS__AXES = 4 };

struct ds_sweep {
    ds_sweep_spec spec;     /* resolved; its axis pointers point into axes[] */
    double *axes[DS__AXES]; /* owned copies: N, a, mu, sigma */
    uint64_t total, points; /* runs and parameter points of the whole sweep */
    char signature[17];     /* 16 hex digits */
    uint64_t shard_k, shard_K;
    ds_run_record *recs; /* total, indexed by run; valid where done[run] */
    unsigned char *done;
    uint64_t ndone;
    FILE *journal; /* open for appending once ds_sweep_open succeeded */
    char *journal_path;
    int opened;
    char file_shard[64]; /* the shard attribute of the results file it was loaded from */
};

/* FNV-1a 64 over n bytes, continuing from h (start with DS__FNV_START). */
#define DS__FNV_START 0xcbf29ce484222325ull
uint64_t ds__fnv(const void *data, size_t n, uint64_t h);

/* The signed parameters of spec as named values (DS_SWEEP_P_COUNT entries); scalars point into
 * scratch (DS_SWEEP_P_COUNT uint64_t or doubles; any of them). */
void ds__sweep_pvalues(const ds_sweep_spec *spec, ds__pvalue pv[DS_SWEEP_P_COUNT],
                       uint64_t scratch[DS_SWEEP_P_COUNT]);
/* The table's names and kinds only (values NULL), for a reader to fill. */
void ds__sweep_pvalue_names(ds__pvalue pv[DS_SWEEP_P_COUNT]);
/* A spec from named values read from a file (axes borrowed from pv). DS_ERR_FORMAT with the
 * reason in msg if the format version is not this one or a value is of the wrong length. */
ds_status ds__sweep_spec_from_pvalues(const ds__pvalue pv[DS_SWEEP_P_COUNT], ds_sweep_spec *spec,
                                      char *msg, size_t len);
void ds__sweep_pvalues_free(ds__pvalue pv[DS_SWEEP_P_COUNT]);

/* "another sweep: dt is B there, A in WHERE" for the first difference of two specs. */
void ds__sweep_diff_message(const ds_sweep_difference *d, const char *where, char *msg, size_t len);

/* 1 if rec's plan fields (point, realization, n, a, mu, sigma, seeds) are those of its run. */
int ds__sweep_matches_plan(const ds_sweep *sw, const ds_run_record *rec);
/* Stores rec as done (no journal). */
void ds__sweep_store(ds_sweep *sw, const ds_run_record *rec);
/* A short human-readable line of the parameters (the results file's description). */
void ds__sweep_describe(const ds_sweep *sw, char *buf, size_t len);

/* The journal (sweep_journal.c). */
typedef enum {
    DS__JOURNAL_ABSENT = 0, /* no file, or no complete header and no runs: replaceable */
    DS__JOURNAL_VALID
} ds__journal_kind;
/* Looks at the journal at path without changing it: its kind, or DS_ERR_FORMAT (not a journal,
 * or one of an older version that holds runs) with the reason in msg. */
ds_status ds__journal_probe(const char *path, ds__journal_kind *kind, char *msg, size_t len);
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
