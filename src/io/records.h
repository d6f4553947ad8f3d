/*
 * records.h - one field table per record type (a sweep's run, a parameter point), so that each
 * field is listed once and drives every format that stores it:
 *
 *   - the HDF5 compound type (members inserted in the struct's order, by offset; an array member
 *     such as ds_point_summary.count is several table rows with the same member name),
 *   - the journal line of a sweep (every field in the struct's order, integers as integers and
 *     doubles as %.17g, which round-trips exactly),
 *   - the CSV writer and reader (the table's row order is the CSV column order; a row's format
 *     says how its value is written: integer, %.17g, a state or stop-reason name, %.6f).
 *
 * Adding a field: add it to the struct in delayswarm_io.h and one row to its table in
 * records.c; the HDF5 type, the journal and the CSV follow. The CSV column names and order and
 * the HDF5 member names are part of the file formats (tests/golden_outputs.sh checks the CSVs).
 *
 * Also here: the resolved parameters of a sweep as a list of named values (ds__pvalue), which the
 * results file stores (group /sweep) without the I/O layer knowing what a sweep is.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_IO_RECORDS_H
#define DS_IO_RECORDS_H

#include "delayswarm.h"

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef enum { DS__FT_I64, DS__FT_U64, DS__FT_I32, DS__FT_F64 } ds__ftype;

typedef enum {
    DS__CSV_INT,   /* the integer */
    DS__CSV_G17,   /* %.17g */
    DS__CSV_STATE, /* ds_state_name of an int32 */
    DS__CSV_STOP,  /* ds_stop_reason_name of an int32 */
    DS__CSV_F6,    /* %.6f (wall times) */
    DS__CSV_METHOD /* ds_crossing_method_name of an int32 */
} ds__csvfmt;

typedef struct {
    const char *csv;    /* CSV column name */
    const char *member; /* HDF5 compound member and journal field */
    int elem;           /* element of an array member (count[5]); -1 for a scalar member */
    ds__ftype type;
    size_t offset; /* of this value in the struct */
    ds__csvfmt fmt;
} ds__field;

typedef struct {
    const char *name; /* "run record", "point summary": for messages */
    size_t size;      /* sizeof the struct */
    const ds__field *fields;
    size_t nfields;
} ds__record_type;

extern const ds__record_type ds__run_record_type;   /* ds_run_record */
extern const ds__record_type ds__point_record_type; /* ds_point_summary */
extern const ds__record_type ds__ic_fit_type;       /* ds_ic_fit */

/* The HDF5 memory type of the struct (the caller closes it); negative on failure. */
hid_t ds__record_h5_type(const ds__record_type *t);
/* DS_OK if the file type ftype is a compound that has every member of t with a compatible class
 * (integer, float, or an array of the right length); otherwise DS_ERR_FORMAT with the first
 * missing or mistyped member named in msg ("has no field 'mean_distance'"). */
ds_status ds__record_h5_check(const ds__record_type *t, hid_t ftype, char *msg, size_t len);

/* The CSV header line (with '\n') and one row (with '\n'); 0 or -1 on a write error. */
int ds__record_csv_header(FILE *f, const ds__record_type *t);
int ds__record_csv_row(FILE *f, const ds__record_type *t, const void *rec);
/* The same with extra columns after the table's: names in the header, values (%.17g) in the
 * row (a sweep's extra axes). */
int ds__record_csv_header_extra(FILE *f, const ds__record_type *t, const char *const *extra,
                                size_t nextra);
int ds__record_csv_row_extra(FILE *f, const ds__record_type *t, const void *rec,
                             const double *extra, size_t nextra);
/* Parses one CSV row (as written by ds__record_csv_row, line end optional) into rec: DS_OK, or
 * DS_ERR_FORMAT with the column named in msg. */
ds_status ds__record_csv_parse(const ds__record_type *t, const char *line, void *rec, char *msg,
                               size_t len);

/* The journal form of rec: every field in struct order separated by commas, no line end.
 * Returns the length, or -1 if it does not fit in len. */
int ds__record_journal_format(const ds__record_type *t, const void *rec, char *buf, size_t len);
/* Parses the journal form at the start of line into rec; returns the number of characters used,
 * or -1 if a field is missing or malformed. */
int ds__record_journal_parse(const ds__record_type *t, const char *line, void *rec);

/* ---------------------------------------------------------------- named parameter values */

typedef enum {
    DS__PV_F64,
    DS__PV_U64,
    DS__PV_STR /* a string attribute: count characters at values (no terminator needed when
                  writing; terminated when read) */
} ds__pv_kind;

/* One resolved parameter: count values of one kind. In the results file an axis is the dataset
 * /sweep/NAME (any length, 0 included; with cols > 0 a two-dimensional count/cols x cols table
 * whose string attribute "columns" is `columns`), any other parameter a one-dimensional
 * attribute of /sweep. */
typedef struct {
    const char *name;
    ds__pv_kind kind;
    int axis;
    size_t count;
    void *values;        /* count doubles or uint64_t or chars; borrowed when writing, malloc'ed
                            when read */
    int optional;        /* reading: absent is not an error (count 0, values NULL) */
    size_t cols;         /* writing an axis: 0 one-dimensional, else the table's columns */
    const char *columns; /* writing a table: its "columns" attribute (may be NULL) */
} ds__pvalue;

/* What a results file says about itself besides its runs. */
typedef struct {
    char signature[64];
    char description[1024];
    char shard[64];
    uint64_t total_runs;
} ds__results_meta;

/* ds_results_write plus the parameters (group /sweep); params may be NULL with nparams 0. */
ds_status ds__results_write_params(const char *path, const ds_run_record *runs, size_t nruns,
                                   const ds__results_meta *meta, const ds__pvalue *params,
                                   size_t nparams);
/* Reads the runs, checking that /runs is one-dimensional and has every field of a run record
 * (DS_ERR_FORMAT, the reason in msg: "/runs has no field 'state'"), the meta attributes, and,
 * when nparams > 0, each named parameter of params[] (name, kind and optional set by the
 * caller; count and malloc'ed values filled, a string terminated; DS_ERR_FORMAT naming the first
 * one missing and not optional, or of the wrong class). On error nothing is left allocated. */
ds_status ds__results_read_params(const char *path, ds_run_record **runs, size_t *nruns,
                                  ds__results_meta *meta, ds__pvalue *params, size_t nparams,
                                  char *msg, size_t len);

#endif /* DS_IO_RECORDS_H */
