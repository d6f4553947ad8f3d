/*
 * sweep_curves.c - continuation curves for Fig. 2a read from a CSV (ds_sweep_curves_read): the
 * columns sigma, branch and mean_distance found by name in the header, one curve per branch in
 * order of appearance; rows whose sigma or <dr> is not a finite number are skipped. Bounded as
 * every text input (textin.h: lines of DS_CSV_MAX_LINE, files of DS_CSV_MAX_BYTES) and to
 * DS_SWEEP_MAX_CURVES branches, so that its memory stays below 2 MiB whatever the input.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm_io.h"
#include "textin.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int column_of(char *header, const char *name) {
    int col = 0;
    char *save = NULL;
    for (char *tok = strtok_r(header, ",\r\n", &save); tok;
         tok = strtok_r(NULL, ",\r\n", &save), col++)
        if (!strcmp(tok, name))
            return col;
    return -1;
}

/* One row: the curve of its branch gets the point (sigma, <dr>) if both are finite. */
static ds_status add_point(char *line, const int cols[3], ds_sweep_curve **curves, size_t *n) {
    double sg = NAN, md = NAN;
    char br[64] = "", *save = NULL;
    int col = 0;
    for (char *tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save)) {
        if (col == cols[0])
            sg = strtod(tok, NULL);
        if (col == cols[2])
            md = strtod(tok, NULL);
        if (col == cols[1])
            snprintf(br, sizeof br, "%s", tok);
        col++;
    }
    if (!isfinite(sg) || !isfinite(md))
        return DS_OK;
    size_t c = 0;
    while (c < *n && strcmp((*curves)[c].label, br) != 0)
        c++;
    if (c == *n && *n == DS_SWEEP_MAX_CURVES)
        return DS_ERR_TOO_BIG;
    if (c == *n) {
        ds_sweep_curve *nc = realloc(*curves, (*n + 1) * sizeof *nc);
        if (!nc)
            return DS_ERR_NOMEM;
        *curves = nc;
        memset(&nc[c], 0, sizeof nc[c]);
        snprintf(nc[c].label, sizeof nc[c].label, "%s", br);
        (*n)++;
    }
    ds_sweep_curve *cv = &(*curves)[c];
    if (cv->n < sizeof cv->x / sizeof cv->x[0]) {
        cv->x[cv->n] = sg;
        cv->y[cv->n] = md;
        cv->n++;
    }
    return DS_OK;
}

ds_status ds_sweep_curves_read(const char *path, ds_sweep_curve **curves, size_t *n, char *msg,
                               size_t msg_len) {
    *curves = NULL;
    *n = 0;
    ds__textin r;
    ds_status st = ds__textin_open(&r, path, DS_CSV_MAX_BYTES, DS_CSV_MAX_LINE, msg, msg_len);
    int cols[3] = {-1, -1, -1}, e = DS__TEXT_EOF;
    const char *names[3] = {"sigma", "branch", "mean_distance"};
    size_t got = 0, lineno = 1;
    if (st == DS_OK && (e = ds__textin_next(&r, &got)) != DS__TEXT_OK) {
        st = e == DS__TEXT_EOF ? DS_ERR_FORMAT : ds__textin_failure(e, &r, path, 1, msg, msg_len);
        if (e == DS__TEXT_EOF)
            snprintf(msg, msg_len, "'%s' is empty", path);
    }
    for (int k = 0; st == DS_OK && k < 3; k++) {
        char *copy = strdup(r.line);
        cols[k] = copy ? column_of(copy, names[k]) : -1;
        free(copy);
        if (!copy)
            st = DS_ERR_NOMEM;
        else if (cols[k] < 0) {
            snprintf(msg, msg_len, "'%s' needs columns sigma, branch and mean_distance", path);
            st = DS_ERR_FORMAT;
        }
    }
    while (st == DS_OK && (e = ds__textin_next(&r, &got)) == DS__TEXT_OK) {
        lineno++;
        st = add_point(r.line, cols, curves, n);
    }
    if (st == DS_OK && e != DS__TEXT_EOF)
        st = ds__textin_failure(e, &r, path, lineno + 1, msg, msg_len);
    if (st == DS_ERR_NOMEM)
        snprintf(msg, msg_len, "out of memory");
    if (st == DS_ERR_TOO_BIG && *n == DS_SWEEP_MAX_CURVES)
        snprintf(msg, msg_len, "'%s':%zu: more than %d branches", path, lineno,
                 DS_SWEEP_MAX_CURVES);
    if (st != DS_OK) {
        free(*curves);
        *curves = NULL;
        *n = 0;
    }
    ds__textin_close(&r);
    return st;
}
