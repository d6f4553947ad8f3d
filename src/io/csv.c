/*
 * csv.c - strict reading of numeric CSV files (delay matrices, initial conditions).
 *
 * Strict because a silently misread input is a wrong answer: every field must parse completely
 * as a finite number, every row must have the same number of fields, and the first offending
 * line is named in the message.
 */
#include "delayswarm.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ds_status say(char *msg, size_t len, ds_status st, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static ds_status say(char *msg, size_t len, ds_status st, const char *fmt, ...) {
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, len, fmt, ap);
        va_end(ap);
    }
    return st;
}

static int blank(const char *s) {
    for (; *s; s++)
        if (!isspace((unsigned char)*s))
            return 0;
    return 1;
}

ds_status ds_csv_read(const char *path, size_t cols, double **out, size_t *rows, size_t *ncols,
                      char *msg, size_t msg_len) {
    ds_status st = DS_ERR_NOMEM;
    FILE *f = NULL;
    char *line = NULL;
    size_t cap = 0, nrow = 0, want = cols, vcap = 0, nval = 0;
    double *vals = NULL;
    if (msg && msg_len)
        msg[0] = '\0';
    if (!path || !out || !rows)
        return say(msg, msg_len, DS_ERR_INVALID, "no file given");
    *out = NULL;
    *rows = 0;
    f = fopen(path, "r");
    if (!f) {
        st = say(msg, msg_len, DS_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
        goto cleanup;
    }
    ssize_t got;
    size_t lineno = 0;
    while ((got = getline(&line, &cap, f)) != -1) {
        lineno++;
        if (blank(line))
            continue;
        char *c = line;
        while (isspace((unsigned char)*c))
            c++;
        if (lineno == 1 && (isalpha((unsigned char)*c) || *c == '#') && strncmp(c, "nan", 3) != 0 &&
            strncmp(c, "inf", 3) != 0)
            continue; /* a header line */
        size_t fields = 0;
        for (;;) {
            char *end = NULL;
            errno = 0;
            double v = strtod(c, &end);
            if (end == c) {
                st = say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: field %zu is not a number", path,
                         lineno, fields + 1);
                goto cleanup;
            }
            if (!isfinite(v)) {
                st = say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: field %zu is not finite", path,
                         lineno, fields + 1);
                goto cleanup;
            }
            if (nval == vcap) {
                size_t nc = vcap ? 2 * vcap : 256;
                double *nv = realloc(vals, nc * sizeof *nv);
                if (!nv) {
                    st = DS_ERR_NOMEM;
                    goto cleanup;
                }
                vals = nv;
                vcap = nc;
            }
            vals[nval++] = v;
            fields++;
            c = end;
            while (*c == ' ' || *c == '\t')
                c++;
            if (*c == ',') {
                c++;
                continue;
            }
            if (*c == '\n' || *c == '\r' || *c == '\0')
                break;
            st = say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: unexpected character '%c'", path, lineno,
                     *c);
            goto cleanup;
        }
        if (want == 0)
            want = fields;
        if (fields != want) {
            st = say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: %zu values, expected %zu", path, lineno,
                     fields, want);
            goto cleanup;
        }
        nrow++;
    }
    if (ferror(f)) {
        st = say(msg, msg_len, DS_ERR_IO, "error reading '%s'", path);
        goto cleanup;
    }
    if (nrow == 0) {
        st = say(msg, msg_len, DS_ERR_FORMAT, "%s: no data rows", path);
        goto cleanup;
    }
    *out = vals;
    vals = NULL;
    *rows = nrow;
    if (ncols)
        *ncols = want;
    st = DS_OK;
cleanup:
    if (f)
        fclose(f);
    free(line);
    free(vals);
    return st;
}
