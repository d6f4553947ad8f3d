/*
 * delay_law.c - the --delay-law SPEC of every command that takes a delay law (see delay_law.h):
 * one table of the laws, their names on the command line and their keys, which parses the
 * specification, names a law's keys in messages and prints the resolved law back.
 */
#include "delay_law.h"

#include "options.h"
#include "util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LAW(field) offsetof(ds_delay_dist, field)

typedef struct {
    const char *key;
    size_t off; /* of the double in ds_delay_dist */
} law_key;

typedef struct {
    const char *name; /* on the command line */
    ds_delay_kind kind;
    law_key keys[5];  /* terminated by a NULL key */
    const char *help; /* how the keys are read */
} law_row;

static const law_row laws[] = {
    {"gauss",
     DS_DELAY_TRUNC_GAUSS,
     {{"mu", LAW(mu)}, {"sigma", LAW(sigma)}, {NULL, 0}},
     "the paper's truncated Gaussian (--mu, --sigma, --delay-min, --delay-max)"},
    {"fixed", DS_DELAY_FIXED, {{"mu", LAW(mu)}, {NULL, 0}}, "tau = mu for every pair"},
    {"uniform", DS_DELAY_UNIFORM, {{"lo", LAW(lo)}, {"hi", LAW(hi)}, {NULL, 0}}, "on [lo, hi]"},
    {"gamma",
     DS_DELAY_GAMMA,
     {{"shape", LAW(shape)}, {"scale", LAW(scale)}, {"shift", LAW(shift)}, {NULL, 0}},
     "shift + Gamma(shape, scale)"},
    {"lognormal",
     DS_DELAY_LOGNORMAL,
     {{"m", LAW(m)}, {"s", LAW(s)}, {"shift", LAW(shift)}, {NULL, 0}},
     "shift + exp(N(m, s^2))"},
    {"exponential",
     DS_DELAY_EXPONENTIAL,
     {{"mean", LAW(mean)}, {"shift", LAW(shift)}, {NULL, 0}},
     "shift + Exp(mean)"},
    {"mixture",
     DS_DELAY_MIXTURE,
     {{"w", LAW(w)},
      {"mu1", LAW(mu1)},
      {"sigma1", LAW(sigma1)},
      {"mu2", LAW(mu2)},
      {"sigma2", LAW(sigma2)}},
     "w N(mu1, sigma1^2) + (1 - w) N(mu2, sigma2^2), each truncated to [delay-min, delay-max]"},
    {"empirical", DS_DELAY_EMPIRICAL, {{NULL, 0}}, "file=PATH: measured delays, one per line"},
};
enum { NLAWS = sizeof laws / sizeof laws[0] };

static const law_row *law_named(const char *name, size_t len) {
    for (size_t q = 0; q < NLAWS; q++)
        if (strlen(laws[q].name) == len && !strncmp(laws[q].name, name, len))
            return &laws[q];
    return NULL;
}

static const law_row *law_of(ds_delay_kind kind) {
    for (size_t q = 0; q < NLAWS; q++)
        if (laws[q].kind == kind)
            return &laws[q];
    return NULL;
}

static size_t nkeys(const law_row *l) {
    size_t k = 0;
    while (k < CLI_COUNT(l->keys) && l->keys[k].key)
        k++;
    return k;
}

/* "lo, hi" into buf. */
static const char *key_list(const law_row *l, char *buf, size_t cap) {
    buf[0] = '\0';
    for (size_t k = 0; k < nkeys(l); k++)
        snprintf(buf + strlen(buf), cap - strlen(buf), "%s%s", k ? ", " : "", l->keys[k].key);
    if (l->kind == DS_DELAY_EMPIRICAL)
        snprintf(buf, cap, "file");
    return buf;
}

/* One "key=value" of law l into d. */
static int parse_key(const char *opt, const law_row *l, const char *item, size_t len,
                     ds_delay_dist *d) {
    char text[256], keys[96];
    if (len >= sizeof text)
        return cli_usage_error(opt, "'%.40s...' is too long", item);
    memcpy(text, item, len);
    text[len] = '\0';
    char *eq = strchr(text, '=');
    if (!eq)
        return cli_usage_error(opt, "expected key=value after '%s:', got '%s'", l->name, text);
    *eq = '\0';
    for (size_t k = 0; k < nkeys(l); k++)
        if (!strcmp(text, l->keys[k].key)) {
            char what[300];
            snprintf(what, sizeof what, "%s %s", opt, text);
            double v;
            if (cli_parse_double(what, eq + 1, 0, &v))
                return DS_EXIT_USAGE;
            memcpy((unsigned char *)d + l->keys[k].off, &v, sizeof v);
            return 0;
        }
    return cli_usage_error(opt, "%s has no key '%s' (keys: %s)", l->name, text,
                           key_list(l, keys, sizeof keys));
}

int cli_parse_delay_law(const char *opt, const char *spec, ds_delay_dist *d, const char **file) {
    if (!spec || !*spec)
        return cli_usage_error(opt, "expected a delay law, got an empty value");
    size_t nlen = strcspn(spec, ":");
    const law_row *l = law_named(spec, nlen);
    if (!l)
        return cli_usage_error(opt,
                               "unknown delay law '%.*s' (gauss, fixed, uniform, gamma, lognormal, "
                               "exponential, mixture, empirical)",
                               (int)(nlen < 64 ? nlen : 64), spec);
    const char *rest = spec[nlen] == ':' ? spec + nlen + 1 : NULL;
    if (l->kind == DS_DELAY_EMPIRICAL) {
        /* The path is everything after "file=", commas and colons included. */
        if (!rest || strncmp(rest, "file=", 5) != 0 || !rest[5])
            return cli_usage_error(opt, "empirical needs file=PATH (a file of measured delays)");
        d->kind = l->kind;
        *file = rest + 5;
        return 0;
    }
    if (rest && !*rest)
        return cli_usage_error(opt, "nothing after '%s:'", l->name);
    ds_delay_dist t = *d; /* unchanged unless the whole specification is valid */
    for (const char *item = rest; item;) {
        size_t len = strcspn(item, ",");
        if (parse_key(opt, l, item, len, &t))
            return DS_EXIT_USAGE;
        item = item[len] == ',' ? item + len + 1 : NULL;
    }
    t.kind = l->kind;
    *d = t;
    *file = NULL;
    return 0;
}

/* Ascending, for the empirical law's contract. */
static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int cli_delay_law_load(const char *opt, ds_delay_dist *d, const char *file, double **owned,
                       int quiet) {
    *owned = NULL;
    if (d->kind != DS_DELAY_EMPIRICAL)
        return 0;
    if (!file)
        return cli_usage_error(opt, "empirical needs file=PATH");
    char msg[512];
    size_t rows, cols;
    double *x = NULL;
    ds_status st = ds_csv_read(file, 1, &x, &rows, &cols, msg, sizeof msg);
    if (st != DS_OK) /* an unreadable input is bad input, like --delays' */
        return st == DS_ERR_NOMEM ? cli_runtime_error("%s: out of memory", file)
                                  : cli_usage_error(opt, "%s", msg);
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
        fprintf(stderr,
                "delayswarm: %s: %zu delays, mean %.6g, sd %.6g, min %.6g, max %.6g\n", file,
                rows, stats[1], stats[2], stats[3], stats[4]);
    return 0;
}

void cli_delay_law_describe(const ds_delay_dist *d, char *buf, size_t cap) {
    const law_row *l = law_of(d->kind);
    if (!l || d->kind == DS_DELAY_MATRIX) {
        snprintf(buf, cap, "%s", ds_delay_kind_name(d->kind));
        return;
    }
    snprintf(buf, cap, "%s", l->name);
    if (d->kind == DS_DELAY_EMPIRICAL) {
        snprintf(buf + strlen(buf), cap - strlen(buf), " (%zu samples)", d->nsamples);
        return;
    }
    for (size_t k = 0; k < nkeys(l); k++) {
        double v;
        memcpy(&v, (const unsigned char *)d + l->keys[k].off, sizeof v);
        char num[32];
        snprintf(num, sizeof num, "%.15g", v); /* the shortest of %.15g, %.17g that reads back */
        if (strtod(num, NULL) != v)
            snprintf(num, sizeof num, "%.17g", v);
        snprintf(buf + strlen(buf), cap - strlen(buf), "%c%s=%s", k ? ',' : ':', l->keys[k].key,
                 num);
    }
}

int cli_delay_law_moments(ds_delay_dist *d, int mu_given, double mean, int sigma_given,
                          double sd) {
    if (d->kind == DS_DELAY_TRUNC_GAUSS || d->kind == DS_DELAY_MATRIX || (!mu_given && !sigma_given))
        return 0;
    if (d->kind == DS_DELAY_FIXED && !sigma_given) {
        d->mu = mean; /* --mu of a fixed delay is the delay */
        return 0;
    }
    ds_param_id id;
    char msg[300];
    if (ds_delay_dist_check_field(d, &id, msg, sizeof msg) != DS_OK)
        return 0; /* the run's own check names the law's parameter */
    double m = mu_given ? mean : ds_delay_dist_mean(d);
    double s = sigma_given ? sd : sqrt(ds_delay_dist_variance(d));
    ds_delay_dist out;
    if (ds_delay_dist_with_moments(d, m, s, &out, &id, msg, sizeof msg) == DS_OK) {
        *d = out;
        return 0;
    }
    return cli_usage_error(id == DS_PARAM_MU ? "--mu" : id == DS_PARAM_SIGMA ? "--sigma"
                                                                             : "--delay-law",
                           "%s", msg);
}
