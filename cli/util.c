/*
 * util.c - shared helpers of the command line (see util.h).
 */
#include "util.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

int cli_getopt_error(char *const argv[], int c, const char *command) {
    if (c == ':')
        return cli_usage_error(argv[optind - 1], "needs a value");
    return cli_usage_error(argv[optind - 1], "unknown option (see delayswarm %s --help)", command);
}

int cli_usage_error(const char *option, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    if (option)
        fprintf(stderr, "delayswarm: %s: ", option);
    else
        fprintf(stderr, "delayswarm: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return DS_EXIT_USAGE;
}

int cli_runtime_error(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "delayswarm: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return DS_EXIT_RUNTIME;
}

const char *cli_strerror(ds_status st) {
    if (st == DS_ERR_RANGE)
        return "a signal would travel farther than --signal-range, or an agent moves as fast as "
               "the signal (--signal-speed)";
    return ds_strerror(st);
}

int cli_exit_code(ds_status st) {
    switch (st) {
    case DS_OK:
        return DS_EXIT_OK;
    case DS_ERR_INVALID:
    case DS_ERR_FORMAT:
    case DS_ERR_TOO_BIG:
        return DS_EXIT_USAGE;
    default:
        return DS_EXIT_RUNTIME;
    }
}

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
    if (!copy)
        goto cleanup;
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
        if (!vals)
            goto cleanup;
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
        if (!vals)
            goto cleanup;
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

FILE *cli_atomic_open(const char *option, const char *path, char **tmp) {
    size_t len = strlen(path) + 8;
    *tmp = malloc(len);
    if (!*tmp) {
        cli_runtime_error("out of memory");
        return NULL;
    }
    snprintf(*tmp, len, "%s.tmp", path);
    FILE *f = fopen(*tmp, "w");
    if (!f) {
        cli_runtime_error("%s: cannot write '%s': %s", option, path, strerror(errno));
        free(*tmp);
        *tmp = NULL;
    }
    return f;
}

int cli_atomic_commit(const char *option, const char *path, const char *tmp, int ok) {
    int rc = 0;
    if (ok && rename(tmp, path) != 0) {
        rc = cli_runtime_error("%s: cannot rename to '%s': %s", option, path, strerror(errno));
        ok = 0;
    }
    if (!ok)
        unlink(tmp);
    return rc;
}

int cli_atomic_close(FILE *f, const char *option, const char *path, char *tmp, int ok) {
    int rc = 0;
    if (!f) {
        free(tmp);
        return 0;
    }
    if (fclose(f) != 0 && ok) {
        rc = cli_runtime_error("%s: writing '%s' failed", option, path);
        ok = 0;
    }
    int crc = cli_atomic_commit(option, path, tmp, ok);
    free(tmp);
    return rc ? rc : crc;
}

static void json_sep(cli_json *j, const char *key) {
    if (!j->first[j->depth])
        fputc(',', j->f);
    j->first[j->depth] = 0;
    if (key) {
        fputc('"', j->f);
        for (const char *c = key; *c; c++) {
            if (*c == '"' || *c == '\\')
                fputc('\\', j->f);
            fputc(*c, j->f);
        }
        fputs("\":", j->f);
    }
}

static void json_push(cli_json *j, char c) {
    fputc(c, j->f);
    if (j->depth < 15)
        j->depth++;
    j->first[j->depth] = 1;
}

void cli_json_begin(cli_json *j, FILE *f) {
    j->f = f;
    j->depth = 0;
    j->first[0] = 1;
    json_push(j, '{');
}

void cli_json_end(cli_json *j) {
    fputs("}\n", j->f);
    j->depth = 0;
    fflush(j->f);
}

void cli_json_object(cli_json *j, const char *key) {
    json_sep(j, key);
    json_push(j, '{');
}

void cli_json_object_end(cli_json *j) {
    fputc('}', j->f);
    if (j->depth > 0)
        j->depth--;
}

void cli_json_array(cli_json *j, const char *key) {
    json_sep(j, key);
    json_push(j, '[');
}

void cli_json_array_end(cli_json *j) {
    fputc(']', j->f);
    if (j->depth > 0)
        j->depth--;
}

void cli_json_num(cli_json *j, const char *key, double v) {
    json_sep(j, key);
    if (isfinite(v))
        fprintf(j->f, "%.17g", v);
    else
        fputs("null", j->f);
}

void cli_json_int(cli_json *j, const char *key, long long v) {
    json_sep(j, key);
    fprintf(j->f, "%lld", v);
}

void cli_json_str(cli_json *j, const char *key, const char *v) {
    json_sep(j, key);
    fputc('"', j->f);
    for (const unsigned char *c = (const unsigned char *)v; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(j->f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(j->f, "\\u%04x", *c);
        else
            fputc(*c, j->f);
    }
    fputc('"', j->f);
}

void cli_json_bool(cli_json *j, const char *key, int v) {
    json_sep(j, key);
    fputs(v ? "true" : "false", j->f);
}

int cli_check_figure_path(const char *option, const char *path) {
    if (cli_has_ext(path, ".png") || cli_has_ext(path, ".svg") || cli_has_ext(path, ".pdf"))
        return 0;
    return cli_usage_error(
        option, "'%s': the format is taken from the extension: .png, .svg or .pdf", path);
}

int cli_has_ext(const char *path, const char *ext) {
    size_t lp = strlen(path), le = strlen(ext);
    return lp > le && strcasecmp(path + lp - le, ext) == 0;
}
