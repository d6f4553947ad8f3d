/*
 * spec.c - the parser and printer of NAME[:key=value,...] specifications (see spec.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "spec.h"

#include "errors.h"
#include "numbers.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static size_t nkeys(const cli_spec_row *r) {
    size_t k = 0;
    while (k < sizeof r->keys / sizeof r->keys[0] && r->keys[k].key)
        k++;
    return k;
}

static int named(const char *s, const char *name, size_t len) {
    return s && strlen(s) == len && !strncmp(s, name, len);
}

/* The row of a name: its own, else the one whose kind the library names so. */
static const cli_spec_row *row_named(const cli_spec_table *t, const char *name, size_t len) {
    for (size_t q = 0; q < t->nrows; q++)
        if (named(t->rows[q].name, name, len))
            return &t->rows[q];
    for (size_t q = 0; t->lib_name && q < t->nrows; q++)
        if (named(t->lib_name(t->rows[q].kind), name, len))
            return &t->rows[q];
    return NULL;
}

const cli_spec_row *cli_spec_row_of(const cli_spec_table *t, int kind) {
    for (size_t q = 0; q < t->nrows; q++)
        if (t->rows[q].kind == kind)
            return &t->rows[q];
    return NULL;
}

/* "a, b, c" of the names (names = 1) or of row r's keys. */
static const char *list(const cli_spec_table *t, const cli_spec_row *r, char *buf, size_t cap) {
    buf[0] = '\0';
    size_t n = r ? nkeys(r) : t->nrows;
    for (size_t k = 0; k < n; k++)
        snprintf(buf + strlen(buf), cap - strlen(buf), "%s%s", k ? ", " : "",
                 r ? r->keys[k].key : t->rows[k].name);
    return buf;
}

/* One key's value into target. */
static int put_value(const char *opt, const cli_spec_key *k, const char *text, void *target) {
    char what[300];
    snprintf(what, sizeof what, "%s %s", opt, k->key);
    unsigned char *at = (unsigned char *)target + k->off;
    if (k->type == CLI_KEY_SIZE) {
        size_t v;
        if (cli_parse_size(what, text, 0, &v))
            return DS_EXIT_USAGE;
        memcpy(at, &v, sizeof v);
        return 0;
    }
    double v;
    if (cli_parse_double(what, text, 0, &v))
        return DS_EXIT_USAGE;
    memcpy(at, &v, sizeof v);
    return 0;
}

/* One "key=value" of row r; *seen has bit k for each key already given (a key given twice is
 * refused, not the last one winning: issue 30). */
static int parse_item(const char *opt, const cli_spec_table *t, const cli_spec_row *r,
                      const char *item, size_t len, void *target, unsigned *seen) {
    char text[256], keys[128];
    if (len >= sizeof text)
        return cli_usage_error(opt, "'%.40s...' is too long", item);
    memcpy(text, item, len);
    text[len] = '\0';
    char *eq = strchr(text, '=');
    if (!eq)
        return cli_usage_error(opt, "expected key=value after '%s:', got '%s'", r->name, text);
    *eq = '\0';
    for (size_t k = 0; k < nkeys(r); k++) {
        if (strcmp(text, r->keys[k].key))
            continue;
        if (*seen & (1u << k))
            return cli_usage_error(opt, "%s: the key '%s' is given twice", r->name, text);
        *seen |= 1u << k;
        return put_value(opt, &r->keys[k], eq + 1, target);
    }
    if (!nkeys(r))
        return cli_usage_error(opt, "the %s %s takes no keys", t->what, r->name);
    return cli_usage_error(opt, "%s has no key '%s' (keys: %s)", r->name, text,
                           list(t, r, keys, sizeof keys));
}

/* The file form NAME:PREFIXPATH. */
static int parse_file(const char *opt, const cli_spec_table *t, const cli_spec_row *r,
                      const char *rest, void *target, const char **file) {
    size_t pl = strlen(r->file);
    if (!rest || strncmp(rest, r->file, pl) != 0 || !rest[pl])
        return cli_usage_error(opt, "%s needs %s:%sPATH", r->name, r->name, r->file);
    memcpy((unsigned char *)target + t->kind_off, &r->kind, sizeof r->kind);
    *file = rest + pl;
    return 0;
}

int cli_spec_parse(const char *opt, const cli_spec_table *t, const char *spec, void *target,
                   const char **file) {
    char names[256];
    if (!spec || !*spec)
        return cli_usage_error(opt, "expected a %s, got an empty value", t->what);
    size_t nlen = strcspn(spec, ":");
    const cli_spec_row *r = row_named(t, spec, nlen);
    if (!r)
        return cli_usage_error(opt, "unknown %s '%.*s' (%s)", t->what, (int)(nlen < 64 ? nlen : 64),
                               spec, list(t, NULL, names, sizeof names));
    const char *rest = spec[nlen] == ':' ? spec + nlen + 1 : NULL;
    if (r->file)
        return parse_file(opt, t, r, rest, target, file);
    if (rest && !*rest)
        return cli_usage_error(opt, "nothing after '%s:'", r->name);
    /* Into a copy, so that the target is unchanged unless the whole specification is valid. */
    unsigned char *copy = malloc(t->size);
    if (!copy)
        return cli_runtime_error("out of memory");
    memcpy(copy, target, t->size);
    unsigned seen = 0;
    for (const char *item = rest; item;) {
        size_t len = strcspn(item, ",");
        if (parse_item(opt, t, r, item, len, copy, &seen)) {
            free(copy);
            return DS_EXIT_USAGE;
        }
        item = item[len] == ',' ? item + len + 1 : NULL;
    }
    memcpy(copy + t->kind_off, &r->kind, sizeof r->kind);
    memcpy(target, copy, t->size);
    free(copy);
    *file = NULL;
    return 0;
}

void cli_spec_describe(const cli_spec_table *t, const void *target, char *buf, size_t cap) {
    int kind;
    memcpy(&kind, (const unsigned char *)target + t->kind_off, sizeof kind);
    const cli_spec_row *r = cli_spec_row_of(t, kind);
    buf[0] = '\0';
    if (!r) {
        snprintf(buf, cap, "unknown");
        return;
    }
    snprintf(buf, cap, "%s%s", r->name, r->file ? " (file)" : "");
    for (size_t k = 0; !r->file && k < nkeys(r); k++) {
        const unsigned char *at = (const unsigned char *)target + r->keys[k].off;
        char num[32];
        if (r->keys[k].type == CLI_KEY_SIZE) {
            size_t v;
            memcpy(&v, at, sizeof v);
            snprintf(num, sizeof num, "%zu", v);
        } else {
            double v;
            memcpy(&v, at, sizeof v);
            snprintf(num, sizeof num, "%.15g", v); /* the shortest of %.15g, %.17g */
            if (strtod(num, NULL) != v)
                snprintf(num, sizeof num, "%.17g", v);
        }
        snprintf(buf + strlen(buf), cap - strlen(buf), "%c%s=%s", k ? ',' : ':', r->keys[k].key,
                 num);
    }
}
