/*
 * csv.c - strict reading of numeric CSV files (delay matrices, initial conditions).
 *
 * Strict because a silently misread input is a wrong answer: every field must parse completely
 * as a finite number, every row must have the same number of fields, and the first offending
 * line is named in the message. The rules (delayswarm.h, ds_csv_read):
 *   - a line ends at "\n" or "\r\n" (or at the end of the file); a carriage return anywhere else
 *     and a NUL byte are refused, never taken for the end of a row;
 *   - blank lines are skipped;
 *   - the first non-blank line is a header, and skipped, when none of its fields is a number
 *     (strtod's spellings, so "nan" and "inf" count as numbers: a first row "NaN,1" is data,
 *     and then refused as non-finite, not dropped as a header);
 *   - a value that is NaN, infinite or overflows to infinity is refused ("non-finite value");
 *     one that underflows reads as the nearest double (0 or subnormal), as strtod rounds it.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "textin.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int blank(const char *s) {
    for (; *s; s++)
        if (!isspace((unsigned char)*s))
            return 0;
    return 1;
}

/* Strips the line end ("\n", "\r\n") in place; 0 if a NUL byte or a carriage return remains
 * inside the line (*why says which). */
static int strip_line_end(char *line, size_t got, const char **why) {
    if (strlen(line) != got) {
        *why = "a NUL byte inside the line";
        return 0;
    }
    if (got > 0 && line[got - 1] == '\n') {
        line[--got] = '\0';
        if (got > 0 && line[got - 1] == '\r')
            line[--got] = '\0';
    }
    if (strchr(line, '\r')) {
        *why = "a carriage return inside the line (only \"\\n\" and \"\\r\\n\" end a line)";
        return 0;
    }
    return 1;
}

/* A field is a number when strtod consumes all of it but surrounding blanks. */
static int field_is_number(const char *c, const char *stop) {
    char *end = NULL;
    (void)strtod(c, &end);
    if (end == c || end > stop)
        return 0;
    while (end < stop && (*end == ' ' || *end == '\t'))
        end++;
    return end == stop;
}

/* A header: no field of the line is a number. */
static int is_header(const char *c) {
    for (;;) {
        const char *stop = strchr(c, ',');
        if (!stop)
            stop = c + strlen(c);
        if (field_is_number(c, stop))
            return 0;
        if (*stop != ',')
            return 1;
        c = stop + 1;
    }
}

typedef struct {
    double *vals;
    size_t nval, vcap;
} values;

static ds_status push(values *v, double x) {
    if (v->nval == v->vcap) {
        if (v->vcap > SIZE_MAX / 2 / sizeof *v->vals)
            return DS_ERR_NOMEM;
        size_t nc = v->vcap ? 2 * v->vcap : 256;
        double *nv = realloc(v->vals, nc * sizeof *nv);
        if (!nv)
            return DS_ERR_NOMEM;
        v->vals = nv;
        v->vcap = nc;
    }
    v->vals[v->nval++] = x;
    return DS_OK;
}

/* Parses one data line (line end already removed) into v; *fields counts its values. */
static ds_status parse_row(const char *path, size_t lineno, const char *c, values *v,
                           size_t *fields, char *msg, size_t msg_len) {
    *fields = 0;
    for (;;) {
        char *end = NULL;
        errno = 0;
        double x = strtod(c, &end);
        if (end == c)
            return ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: field %zu is not a number", path,
                           lineno, *fields + 1);
        if (!isfinite(x))
            return ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: field %zu: non-finite value%s",
                           path, lineno, *fields + 1,
                           errno == ERANGE ? " (overflows a double)" : " (NaN or infinity)");
        if (push(v, x) != DS_OK)
            return ds__say(msg, msg_len, DS_ERR_NOMEM, "%s:%zu: out of memory", path, lineno);
        ++*fields;
        c = end;
        while (*c == ' ' || *c == '\t')
            c++;
        if (*c == ',') {
            c++;
            continue;
        }
        if (*c == '\0')
            return DS_OK;
        return ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: unexpected character '%c'", path,
                       lineno, *c);
    }
}

size_t ds_text_input_max(size_t max_memory) {
    size_t m = ds_memory_limit(max_memory) / 4;
    return m ? m : 1;
}

ds_status ds_csv_read(const char *path, size_t cols, double **out, size_t *rows, size_t *ncols,
                      char *msg, size_t msg_len) {
    return ds_csv_read_max(path, cols, 0, out, rows, ncols, msg, msg_len);
}

ds_status ds_csv_read_max(const char *path, size_t cols, size_t max_bytes, double **out,
                          size_t *rows, size_t *ncols, char *msg, size_t msg_len) {
    ds_status st = DS_ERR_NOMEM;
    ds__textin r;
    size_t nrow = 0, want = cols, lineno = 0, got = 0;
    values v = {NULL, 0, 0};
    int seen = 0, e; /* seen: a non-blank line was read */
    if (msg && msg_len)
        msg[0] = '\0';
    if (!path || !out || !rows)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no file given");
    *out = NULL;
    *rows = 0;
    if ((st = ds__textin_open(&r, path, max_bytes ? max_bytes : DS_CSV_MAX_BYTES, DS_CSV_MAX_LINE,
                              msg, msg_len)) != DS_OK)
        goto cleanup;
    char *line = NULL;
    while ((e = ds__textin_next(&r, &got)) == DS__TEXT_OK) {
        const char *why = NULL;
        line = r.line;
        lineno++;
        if (!strip_line_end(line, got, &why)) {
            st = ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: %s", path, lineno, why);
            goto cleanup;
        }
        if (blank(line))
            continue;
        if (!seen++ && is_header(line))
            continue;
        size_t fields;
        if ((st = parse_row(path, lineno, line, &v, &fields, msg, msg_len)) != DS_OK)
            goto cleanup;
        if (want == 0)
            want = fields;
        if (fields != want) {
            st = ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: %zu values, expected %zu", path,
                         lineno, fields, want);
            goto cleanup;
        }
        nrow++;
    }
    if (e != DS__TEXT_EOF) {
        st = ds__textin_failure(e, &r, path, lineno + 1, msg, msg_len);
        goto cleanup;
    }
    if (ferror(r.f)) {
        st = ds__say(msg, msg_len, DS_ERR_IO, "error reading '%s'", path);
        goto cleanup;
    }
    if (nrow == 0) {
        st = ds__say(msg, msg_len, DS_ERR_FORMAT, "%s: no data rows", path);
        goto cleanup;
    }
    *out = v.vals;
    v.vals = NULL;
    *rows = nrow;
    if (ncols)
        *ncols = want;
    st = DS_OK;
cleanup:
    ds__textin_close(&r);
    free(v.vals);
    return st;
}
