/*
 * numbers.c - strict number parsing of the command line (see numbers.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "numbers.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* The number grammar of every option (options.h, "Number rules"). */
static int is_inf_or_nan_word(const char *t) {
    if (*t == '+' || *t == '-')
        t++;
    return !strcasecmp(t, "inf") || !strcasecmp(t, "infinity") || !strcasecmp(t, "nan");
}

/* [+-]digits[.digits][e[+-]digits], or [+-].digits...; sets *nonzero if a mantissa digit != 0. */
static int is_decimal(const char *t, int *nonzero) {
    int digits = 0;
    *nonzero = 0;
    if (*t == '+' || *t == '-')
        t++;
    for (; isdigit((unsigned char)*t); t++, digits++)
        *nonzero |= *t != '0';
    if (*t == '.')
        for (t++; isdigit((unsigned char)*t); t++, digits++)
            *nonzero |= *t != '0';
    if (!digits)
        return 0;
    if (*t == 'e' || *t == 'E') {
        t++;
        if (*t == '+' || *t == '-')
            t++;
        if (!isdigit((unsigned char)*t))
            return 0;
        while (isdigit((unsigned char)*t))
            t++;
    }
    return *t == '\0';
}

int cli_parse_double(const char *option, const char *text, int allow_inf, double *out) {
    if (!text || !*text)
        return cli_usage_error(option, "expected a number, got an empty value");
    if (is_inf_or_nan_word(text)) {
        const char *w = text + (*text == '+' || *text == '-');
        if (allow_inf && !strcmp(w, "inf")) {
            *out = *text == '-' ? -INFINITY : INFINITY;
            return 0;
        }
        return cli_usage_error(option, "'%s' is not a finite number", text);
    }
    int nonzero;
    if (!is_decimal(text, &nonzero))
        return cli_usage_error(option, "'%s' is not a decimal number", text);
    errno = 0;
    double v = strtod(text, NULL);
    if (isinf(v))
        return cli_usage_error(option, "'%s' is too large for a double", text);
    if (nonzero && (v == 0.0 || !isnormal(v)))
        return cli_usage_error(option, "'%s' is too small for a double (underflow)", text);
    *out = v;
    return 0;
}

int cli_parse_whole(const char *option, const char *text, int *negative, uint64_t *magnitude) {
    if (!text || !*text)
        return cli_usage_error(option, "expected a whole number, got an empty value");
    const char *t = text;
    *negative = *t == '-';
    if (*t == '+' || *t == '-')
        t++;
    if (!*t)
        return cli_usage_error(option, "'%s' is not a whole number", text);
    uint64_t v = 0;
    for (; *t; t++) {
        if (!isdigit((unsigned char)*t))
            return cli_usage_error(option, "'%s' is not a whole number", text);
        unsigned d = (unsigned)(*t - '0');
        if (v > (UINT64_MAX - d) / 10)
            return cli_usage_error(option, "'%s' does not fit in 64 bits", text);
        v = v * 10 + d;
    }
    if (v == 0)
        *negative = 0;
    *magnitude = v;
    return 0;
}

int cli_parse_size(const char *option, const char *text, size_t min, size_t *out) {
    int neg;
    uint64_t v;
    if (cli_parse_whole(option, text, &neg, &v))
        return DS_EXIT_USAGE;
    if (neg)
        return cli_usage_error(option, "must be at least %zu, got %s", min, text);
    if (v > (uint64_t)SIZE_MAX)
        return cli_usage_error(option, "'%s' is too large", text);
    if ((size_t)v < min)
        return cli_usage_error(option, "must be at least %zu, got %s", min, text);
    *out = (size_t)v;
    return 0;
}

int cli_parse_u64(const char *option, const char *text, uint64_t *out) {
    int neg;
    uint64_t v;
    if (cli_parse_whole(option, text, &neg, &v))
        return DS_EXIT_USAGE;
    if (neg)
        return cli_usage_error(option, "must be at least 0, got %s", text);
    *out = v;
    return 0;
}

int cli_parse_int(const char *option, const char *text, int min, int max, int *out) {
    int neg;
    uint64_t v;
    if (cli_parse_whole(option, text, &neg, &v))
        return DS_EXIT_USAGE;
    long long x = v > (uint64_t)INT_MAX + 1 ? (neg ? LLONG_MIN : LLONG_MAX)
                                            : (neg ? -(long long)v : (long long)v);
    if (x < min || x > max)
        return cli_usage_error(option, "must be between %d and %d, got %s", min, max, text);
    *out = (int)x;
    return 0;
}

int cli_parse_pair(const char *option, const char *text, double *a, double *b) {
    const char *colon = text ? strchr(text, ':') : NULL;
    if (!colon)
        return cli_usage_error(option, "expected T1:T2, got '%s'", text ? text : "");
    char left[128];
    size_t len = (size_t)(colon - text);
    if (len >= sizeof left)
        return cli_usage_error(option, "value too long");
    memcpy(left, text, len);
    left[len] = '\0';
    if (cli_parse_double(option, left, 0, a) || cli_parse_double(option, colon + 1, 0, b))
        return DS_EXIT_USAGE;
    if (*a > *b)
        return cli_usage_error(option, "the first value (%g) exceeds the second (%g)", *a, *b);
    return 0;
}

int cli_parse_values(const char *option, const char *text, double **out, size_t *count) {
    *out = NULL;
    *count = 0;
    if (!text || !*text)
        return cli_usage_error(option, "expected a value, a list x,y,... or a range A:B:n");
    char *copy = strdup(text);
    double *vals = NULL;
    int rc = DS_EXIT_USAGE;
    if (!copy) {
        rc = cli_runtime_error("out of memory");
        goto cleanup;
    }
    if (strchr(copy, ':')) {
        char *p1 = strchr(copy, ':');
        *p1 = '\0';
        char *p2 = strchr(p1 + 1, ':');
        if (!p2) {
            cli_usage_error(option, "a range is A:B:n, got '%s'", text);
            goto cleanup;
        }
        *p2 = '\0';
        double a = 0.0, b = 0.0;
        size_t n = 0;
        if (cli_parse_double(option, copy, 0, &a) || cli_parse_double(option, p1 + 1, 0, &b) ||
            cli_parse_size(option, p2 + 1, 1, &n))
            goto cleanup;
        if (a > b) {
            cli_usage_error(option, "empty range: %g > %g", a, b);
            goto cleanup;
        }
        if (n == 1 && a != b) {
            cli_usage_error(option, "a range of 1 value needs A == B");
            goto cleanup;
        }
        if (n > 100000000) {
            cli_usage_error(option, "%zu values is too many", n);
            goto cleanup;
        }
        vals = malloc(n * sizeof *vals);
        if (!vals) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        for (size_t q = 0; q < n; q++)
            vals[q] = n == 1 ? a : a + (b - a) * (double)q / (double)(n - 1);
        if (n > 1)
            vals[n - 1] = b;
        *count = n;
    } else {
        size_t n = 1;
        for (const char *c = copy; *c; c++)
            n += *c == ',';
        vals = malloc(n * sizeof *vals);
        if (!vals) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        char *save = NULL, *tok = copy;
        size_t q = 0;
        for (char *c = copy;; c++) {
            if (*c == ',' || *c == '\0') {
                int last = *c == '\0';
                *c = '\0';
                if (cli_parse_double(option, tok, 0, &vals[q++]))
                    goto cleanup;
                if (last)
                    break;
                tok = c + 1;
            }
        }
        (void)save;
        *count = n;
    }
    *out = vals;
    vals = NULL;
    rc = 0;
cleanup:
    free(vals);
    free(copy);
    return rc;
}

int cli_parse_geometry(const char *option, const char *text, int lo, int hi, int *w, int *h) {
    const char *x = text ? strpbrk(text, "xX") : NULL;
    char left[32];
    size_t len = x ? (size_t)(x - text) : 0;
    if (!x || len == 0 || len >= sizeof left)
        return cli_usage_error(option, "expected WxH in pixels, got '%s'", text ? text : "");
    memcpy(left, text, len);
    left[len] = '\0';
    int a = 0, b = 0;
    for (const char *c = text; *c; c++)
        if (!isdigit((unsigned char)*c) && c != x)
            return cli_usage_error(option, "expected WxH in pixels, got '%s'", text);
    if (cli_parse_int(option, left, lo, hi, &a) || cli_parse_int(option, x + 1, lo, hi, &b))
        return DS_EXIT_USAGE;
    *w = a;
    *h = b;
    return 0;
}
