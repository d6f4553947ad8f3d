/*
 * delay_law.c - the --delay-law SPEC of every command that takes a delay law (see delay_law.h):
 * one table of the laws, their names on the command line and their keys, which parses the
 * specification, names a law's keys in messages and prints the resolved law back.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delay_law.h"

#include "options.h"
#include "spec.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LAW(field) offsetof(ds_delay_dist, field)
/* A law's key: its field's registry row names it (CLI_PARAM). */
#define D(field)                                                                                   \
    { CLI_PARAM(field), LAW(field), CLI_KEY_DOUBLE }

static const cli_spec_row law_rows[] = {
    {"gauss", DS_DELAY_TRUNC_GAUSS, {D(mu), D(sigma)}, NULL},
    {"fixed", DS_DELAY_FIXED, {D(mu)}, NULL},
    {"uniform", DS_DELAY_UNIFORM, {D(lo), D(hi)}, NULL},
    {"gamma", DS_DELAY_GAMMA, {D(shape), D(scale), D(shift)}, NULL},
    {"lognormal", DS_DELAY_LOGNORMAL, {D(m), D(s), D(shift)}, NULL},
    {"exponential", DS_DELAY_EXPONENTIAL, {D(mean), D(shift)}, NULL},
    {"mixture", DS_DELAY_MIXTURE, {D(w), D(mu1), D(sigma1), D(mu2), D(sigma2)}, NULL},
    {"empirical", DS_DELAY_EMPIRICAL, {{NULL, 0, CLI_KEY_DOUBLE}}, "file="},
};
_Static_assert(sizeof(ds_delay_kind) == sizeof(int), "the kind is read as an int");
static const char *kind_name(int kind) {
    return ds_delay_kind_name((ds_delay_kind)kind);
}
const cli_spec_table cli_delay_law_spec = {"delay law",
                                           law_rows,
                                           CLI_COUNT(law_rows),
                                           sizeof(ds_delay_dist),
                                           offsetof(ds_delay_dist, kind),
                                           kind_name};

/* Ascending, for the empirical law's contract. */
static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int cli_delay_law_load(const char *opt, ds_delay_dist *d, const char *file, double **owned,
                       int quiet) {
    return cli_delay_law_load_max(opt, d, file, owned, quiet, 0);
}

int cli_delay_law_load_max(const char *opt, ds_delay_dist *d, const char *file, double **owned,
                           int quiet, size_t max_memory) {
    *owned = NULL;
    if (d->kind != DS_DELAY_EMPIRICAL)
        return 0;
    if (!file)
        return cli_usage_error(opt, "empirical needs file=PATH");
    char msg[512];
    size_t rows, cols;
    double *x = NULL;
    ds_status st =
        ds_csv_read_max(file, 1, ds_text_input_max(max_memory), &x, &rows, &cols, msg, sizeof msg);
    if (st != DS_OK) /* an unreadable input is bad input, like --delays' */
        return cli_input_error(opt, st, msg, max_memory);
    qsort(x, rows, sizeof *x, cmp_double);
    d->samples = x;
    d->nsamples = rows;
    *owned = x;
    ds_param_id id;
    if (ds_delay_dist_check_field(d, &id, msg, sizeof msg) != DS_OK) {
        free(x);
        *owned = NULL;
        d->samples = NULL;
        return cli_usage_error(opt, "%s: %s", file, msg);
    }
    double stats[5];
    if (!quiet && ds_delay_samples_stats(x, rows, stats) == DS_OK)
        fprintf(stderr, "delayswarm: %s: %zu delays, mean %.6g, sd %.6g, min %.6g, max %.6g\n",
                file, rows, stats[1], stats[2], stats[3], stats[4]);
    return 0;
}

void cli_delay_law_describe(const ds_delay_dist *d, char *buf, size_t cap) {
    if (d->kind == DS_DELAY_MATRIX) {
        snprintf(buf, cap, "matrix");
        return;
    }
    if (d->kind == DS_DELAY_EMPIRICAL) {
        snprintf(buf, cap, "empirical (%zu samples)", d->nsamples);
        return;
    }
    cli_spec_describe(&cli_delay_law_spec, d, buf, cap);
}

int cli_delay_law_moments(ds_delay_dist *d, int mu_given, double mean, int sigma_given, double sd) {
    ds_param_id id;
    char msg[300];
    if (ds_delay_dist_apply_moments(d, mu_given, mean, sigma_given, sd, &id, msg, sizeof msg) ==
        DS_OK)
        return 0;
    return cli_usage_error(id == DS_PARAM_MU || id == DS_PARAM_SIGMA ? cli_param_option(id)
                                                                     : "--delay-law",
                           "%s", msg);
}
