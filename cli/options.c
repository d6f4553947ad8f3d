/*
 * options.c - the one parser of the option tables (see options.h; the shared groups and the
 * command registry are declared in options_tables.c).
 *
 * The parser works on "entries": the options a command takes after its uses' `only` filters
 * and replacements (an option is dropped when a later use declares the same long name), each
 * with the base struct its offsets point into. getopt_long's table is built from the entries
 * (val = 256 + entry index), values go through cli_parse_value, and after the last option the
 * named files are checked together. --help is generated from the same entries.
 *
 * Longer than 500 lines because the value rules of every kind, the file checks, getopt and the
 * help generator all work on the private `entry` list and share its helpers (AT, in_list); the
 * tables themselves are in options_tables.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "spec.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "numbers.h"
#include "output_file.h"
#include "suggest.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define HELP_COLUMN 25

/* ---------------------------------------------------------------- entries */

typedef struct {
    const cli_option *o;
    void *base;
    const char *title;
} entry;

static int in_list(const char *list, const char *name) {
    if (!list)
        return 1;
    size_t len = strlen(name);
    for (const char *p = list; *p;) {
        const char *comma = strchr(p, ',');
        size_t l = comma ? (size_t)(comma - p) : strlen(p);
        if (l == len && !strncmp(p, name, len))
            return 1;
        p += l + (comma != NULL);
    }
    return 0;
}

/* The command's options in help order; returns the count (at most CLI_MAX_ENTRIES). */
static size_t entries_of(const cli_command *cmd, void *const bases[], entry *out) {
    size_t n = 0;
    for (size_t u = 0; u < cmd->nuses; u++) {
        const cli_group *g = cmd->uses[u].group;
        for (size_t q = 0; q < g->n; q++) {
            const cli_option *o = &g->opts[q];
            if (!in_list(cmd->uses[u].only, o->name))
                continue;
            int replaced = 0;
            for (size_t v = u + 1; v < cmd->nuses && !replaced; v++)
                for (size_t r = 0; r < cmd->uses[v].group->n && !replaced; r++)
                    replaced = !strcmp(cmd->uses[v].group->opts[r].name, o->name) &&
                               in_list(cmd->uses[v].only, o->name);
            if (replaced || n == CLI_MAX_ENTRIES)
                continue;
            out[n++] = (entry){o, bases ? bases[u] : NULL, g->title};
        }
    }
    return n;
}

int cli_command_foreach(const cli_command *cmd, cli_option_fn fn, void *ctx) {
    entry e[CLI_MAX_ENTRIES];
    size_t n = entries_of(cmd, NULL, e);
    for (size_t q = 0; q < n; q++) {
        int r = fn(cmd, e[q].title, e[q].o, ctx);
        if (r)
            return r;
    }
    return 0;
}

/* ---------------------------------------------------------------- values */

#define AT(base, off, type) ((type *)(void *)((char *)(base) + (off)))

static void fmt_bound(char *buf, size_t cap, double v) {
    if (v == floor(v) && fabs(v) < 1e15)
        snprintf(buf, cap, "%.0f", v);
    else
        snprintf(buf, cap, "%g", v);
}

static int in_range(const cli_range *r, double v) {
    if (isnan(v))
        return 0;
    if ((r->flags & CLI_LO) && ((r->flags & CLI_LO_OPEN) ? !(v > r->lo) : !(v >= r->lo)))
        return 0;
    if ((r->flags & CLI_HI) && ((r->flags & CLI_HI_OPEN) ? !(v < r->hi) : !(v <= r->hi)))
        return 0;
    return 1;
}

/* "must be >= 0, got -1" / "must be in (0, 1], got 2". */
static int range_error(const char *opt, const cli_range *r, const char *got) {
    char lo[32], hi[32];
    fmt_bound(lo, sizeof lo, r->lo);
    fmt_bound(hi, sizeof hi, r->hi);
    if ((r->flags & CLI_LO) && (r->flags & CLI_HI))
        return cli_usage_error(opt, "must be in %c%s, %s%c, got %s",
                               (r->flags & CLI_LO_OPEN) ? '(' : '[', lo, hi,
                               (r->flags & CLI_HI_OPEN) ? ')' : ']', got);
    if (r->flags & CLI_LO)
        return cli_usage_error(opt, "must be %s %s, got %s",
                               (r->flags & CLI_LO_OPEN) ? ">" : ">=", lo, got);
    return cli_usage_error(opt, "must be %s %s, got %s", (r->flags & CLI_HI_OPEN) ? "<" : "<=", hi,
                           got);
}

static int parse_real(const char *opt, const cli_option *o, const char *text, double *v) {
    if (cli_parse_double(opt, text, (o->range.flags & CLI_INF) != 0, v))
        return DS_EXIT_USAGE;
    return in_range(&o->range, *v) ? 0 : range_error(opt, &o->range, text);
}

/* Whole numbers: the type's limit first ("too large"), then the range. */
static int parse_whole(const char *opt, const cli_option *o, const char *text, double type_max,
                       int is_signed, uint64_t *mag, int *neg) {
    if (cli_parse_whole(opt, text, neg, mag))
        return DS_EXIT_USAGE;
    if ((double)*mag > type_max + (*neg && is_signed ? 1.0 : 0.0))
        return cli_usage_error(opt, "'%s' is too large", text);
    if (*neg && !is_signed) {
        cli_range nonneg = CLI_GE(0);
        return range_error(opt, (o->range.flags & CLI_LO) ? &o->range : &nonneg, text);
    }
    double v = *neg ? -(double)*mag : (double)*mag;
    return in_range(&o->range, v) ? 0 : range_error(opt, &o->range, text);
}

static int parse_choice(const char *opt, const cli_option *o, const char *text, int *out) {
    size_t k = 0;
    for (; o->choices[k]; k++)
        if (!strcmp(text, o->choices[k])) {
            *out = o->choice_values ? o->choice_values[k] : (int)k;
            return 0;
        }
    char list[256] = "";
    for (size_t q = 0; q < k; q++) {
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s%s",
                 q == 0       ? ""
                 : q + 1 == k ? " or "
                              : ", ",
                 o->choices[q]);
    }
    return cli_usage_error(opt, "expected %s, got '%s'", list, text);
}

/* 0 if path ends in one of the space-separated extensions of o->ext. */
static int check_ext(const char *opt, const cli_option *o, const char *path) {
    if (!o->ext)
        return 0;
    char list[128] = "", one[16];
    size_t count = 0;
    for (const char *p = o->ext; *p;) {
        size_t l = strcspn(p, " ");
        if (l > 0 && l < sizeof one) {
            memcpy(one, p, l);
            one[l] = '\0';
            if (cli_has_ext(path, one))
                return 0;
            size_t len = strlen(list);
            snprintf(list + len, sizeof list - len, "%s%s", count ? ", " : "", one);
            count++;
        }
        p += l + (p[l] == ' ');
    }
    if (count > 1)
        return cli_usage_error(opt, "'%s': the format is taken from the extension: %s", path, list);
    return cli_usage_error(opt, "'%s': the file name must end in %s", path, list);
}

static int parse_memory(const char *opt, const cli_option *o, const char *text, size_t *out) {
    double gb;
    if (parse_real(opt, o, text, &gb))
        return DS_EXIT_USAGE;
    double bytes = gb * 1073741824.0;
    if (bytes < 1.0)
        return cli_usage_error(opt, "%s GB is less than one byte", text);
    if (!(bytes < 18446744073709551616.0) || bytes >= (double)SIZE_MAX)
        return cli_usage_error(opt, "'%s' GB is too large", text);
    *out = (size_t)bytes;
    return 0;
}

static int parse_values(const char *opt, const cli_option *o, const char *text, void *base) {
    double *vals = NULL;
    size_t n = 0;
    int rc = cli_parse_values(opt, text, &vals, &n);
    if (rc)
        return rc; /* 2 for a bad value, 1 when out of memory */
    for (size_t q = 0; q < n; q++)
        if (!in_range(&o->range, vals[q])) {
            char got[40];
            snprintf(got, sizeof got, "%g", vals[q]);
            free(vals);
            return range_error(opt, &o->range, got);
        }
    free(*AT(base, o->off, double *));
    *AT(base, o->off, double *) = vals;
    *AT(base, o->off2, size_t) = n;
    return 0;
}

/* One more occurrence of a repeatable option: appended, the array grown by one. */
static int append_string(const cli_option *o, const char *text, void *base) {
    const char ***list = AT(base, o->off, const char **);
    size_t *n = AT(base, o->off2, size_t);
    const char **grown = realloc((void *)*list, (*n + 1) * sizeof *grown);
    if (!grown)
        return cli_runtime_error("out of memory");
    grown[(*n)++] = text;
    *list = grown;
    return 0;
}

static int parse_pair(const char *opt, const cli_option *o, const char *text, void *base) {
    double a, b;
    if (cli_parse_pair(opt, text, &a, &b))
        return DS_EXIT_USAGE;
    char got[64];
    snprintf(got, sizeof got, "%g", a);
    if (!in_range(&o->range, a) || !in_range(&o->range, b))
        return range_error(opt, &o->range, in_range(&o->range, a) ? strchr(text, ':') + 1 : got);
    *AT(base, o->off, double) = a;
    *AT(base, o->off2, double) = b;
    return 0;
}

static int parse_two(const char *opt, const cli_option *o, const char *text, void *base) {
    const char *colon = text ? strchr(text, ':') : NULL;
    char left[128];
    double a, b;
    if (!colon || (size_t)(colon - text) >= sizeof left)
        return cli_usage_error(opt, "expected %s, got '%s'", o->metavar ? o->metavar : "X:Y",
                               text ? text : "");
    memcpy(left, text, (size_t)(colon - text));
    left[colon - text] = '\0';
    if (cli_parse_double(opt, left, 0, &a) || cli_parse_double(opt, colon + 1, 0, &b))
        return DS_EXIT_USAGE;
    if (!in_range(&o->range, a) || !in_range(&o->range, b))
        return range_error(opt, &o->range, in_range(&o->range, a) ? colon + 1 : left);
    *AT(base, o->off, double) = a;
    *AT(base, o->off2, double) = b;
    return 0;
}

int cli_parse_value(const cli_option *o, const char *text, void *base) {
    char opt[80];
    snprintf(opt, sizeof opt, "--%s", o->name);
    uint64_t mag;
    int neg, e = 0;
    double v;
    switch (o->kind) {
    case CLI_FLAG:
        *AT(base, o->off, int) = 1;
        break;
    case CLI_DOUBLE:
        if (!(e = parse_real(opt, o, text, &v)))
            *AT(base, o->off, double) = v;
        break;
    case CLI_SIZE:
        if (!(e = parse_whole(opt, o, text, (double)SIZE_MAX, 0, &mag, &neg)))
            *AT(base, o->off, size_t) = (size_t)mag;
        break;
    case CLI_U64:
        if (!(e = parse_whole(opt, o, text, 18446744073709551615.0, 0, &mag, &neg)))
            *AT(base, o->off, uint64_t) = mag;
        break;
    case CLI_INT:
        if (!(e = parse_whole(opt, o, text, 2147483647.0, 1, &mag, &neg)))
            *AT(base, o->off, int) = neg ? (int)-(long long)mag : (int)mag;
        break;
    case CLI_MEMORY:
        e = parse_memory(opt, o, text, AT(base, o->off, size_t));
        break;
    case CLI_CHOICE:
        e = parse_choice(opt, o, text, AT(base, o->off, int));
        break;
    case CLI_VALUES:
        e = parse_values(opt, o, text, base);
        break;
    case CLI_PAIR:
        e = parse_pair(opt, o, text, base);
        break;
    case CLI_TWO:
        e = parse_two(opt, o, text, base);
        break;
    case CLI_GEOMETRY:
        e = cli_parse_geometry(opt, text, (int)o->range.lo, (int)o->range.hi, AT(base, o->off, int),
                               AT(base, o->off2, int));
        break;
    case CLI_INPUT:
    case CLI_OUTPUT:
        if (!text || !*text)
            return cli_usage_error(opt, "expected a file name, got an empty value");
        if ((e = check_ext(opt, o, text)) == 0)
            *AT(base, o->off, const char *) = text;
        break;
    case CLI_STRING:
        *AT(base, o->off, const char *) = text;
        break;
    case CLI_SPEC:
        e = cli_spec_parse(opt, o->spec, text, AT(base, o->off, void),
                           AT(base, o->off2, const char *));
        break;
    case CLI_STRINGS:
        e = append_string(o, text, base);
        break;
    }
    if (!e && o->given)
        *AT(base, o->given - 1, int) = 1;
    return e;
}

/* ---------------------------------------------------------------- files */

static const char *path_of(const entry *e) {
    if (e->o->kind == CLI_SPEC) {
        const char *p = *AT(e->base, e->o->off2, const char *);
        return p && *p ? p : NULL;
    }
    if (e->o->kind != CLI_INPUT && e->o->kind != CLI_OUTPUT)
        return NULL;
    const char *p = *AT(e->base, e->o->off, const char *);
    return p && *p ? p : NULL;
}

static const char *output_named(const entry *e, size_t n, const char *name) {
    for (size_t q = 0; q < n; q++)
        if (e[q].o->kind == CLI_OUTPUT && !strcmp(e[q].o->name, name))
            return path_of(&e[q]);
    return NULL;
}

/* Each output's temporary sibling NAME.tmp (cli_atomic_open, the library's writers), as an output
 * of its own under "--OPTION's temporary", after the named files (so that a collision names the
 * option the user gave first). Returns the new count, or (size_t)-1 when memory runs out. */
static size_t add_temporaries(cli_path *paths, size_t np, char (*labels)[96], char **tmps) {
    size_t nt = 0, total = np;
    for (size_t q = 0; q < np; q++) {
        if (paths[q].is_input)
            continue;
        size_t len = strlen(paths[q].path) + 5;
        if (!(tmps[nt] = malloc(len)))
            return (size_t)-1;
        snprintf(tmps[nt], len, "%s.tmp", paths[q].path);
        snprintf(labels[nt], sizeof labels[nt], "%s's temporary", paths[q].option);
        paths[total++] = (cli_path){labels[nt], tmps[nt], 0};
        nt++;
    }
    return total;
}

/* The value of the command's --force flag (0 when it has none). */
static int flag_given(const entry *e, size_t n, const char *name) {
    for (size_t q = 0; name && q < n; q++)
        if (e[q].o->kind == CLI_FLAG && !strcmp(e[q].o->name, name))
            return *AT(e[q].base, e[q].o->off, int);
    return 0;
}

/* One overwrite policy for every command (issue 26): an output that exists as a regular file is
 * refused unless --force, except the output an input may rewrite when both are the same file and
 * one whose kept_by flag was given. */
static int refuse_existing(const entry *e, size_t n) {
    if (flag_given(e, n, "force"))
        return 0;
    for (size_t q = 0; q < n; q++) {
        const char *p = e[q].o->kind == CLI_OUTPUT ? path_of(&e[q]) : NULL;
        struct stat sb;
        if (!p || stat(p, &sb) != 0 || !S_ISREG(sb.st_mode) || flag_given(e, n, e[q].o->kept_by))
            continue;
        int rewritten = 0;
        for (size_t k = 0; k < n; k++)
            if (e[k].o->kind == CLI_INPUT && e[k].o->may_rewrite &&
                !strcmp(e[k].o->may_rewrite, e[q].o->name) && path_of(&e[k]) &&
                cli_same_file(path_of(&e[k]), p))
                rewritten = 1;
        char name[80];
        snprintf(name, sizeof name, "--%s", e[q].o->name);
        if (!rewritten)
            return cli_usage_error(name, "'%s' exists; pass --force to overwrite it", p);
    }
    return 0;
}

/* Collisions between every named file and the outputs' temporaries, then whether each output
 * can be created and may be replaced. */
static int check_files(const entry *e, size_t n, const cli_args *rest, const char *role) {
    char names[CLI_MAX_ENTRIES][80], labels[CLI_MAX_ENTRIES][96];
    char *tmps[CLI_MAX_ENTRIES] = {NULL};
    size_t nargs = rest ? (size_t)rest->nargs : 0, np = 0;
    cli_path *paths = calloc(2 * n + nargs + 1, sizeof *paths);
    if (!paths)
        return cli_runtime_error("out of memory");
    for (size_t q = 0; q < n; q++) {
        const char *p = path_of(&e[q]);
        if (!p)
            continue;
        if (e[q].o->kind == CLI_INPUT && e[q].o->may_rewrite) {
            const char *out = output_named(e, n, e[q].o->may_rewrite);
            if (out && cli_same_file(p, out))
                continue; /* read completely before the output replaces it atomically */
        }
        snprintf(names[q], sizeof names[q], "--%s", e[q].o->name);
        paths[np++] = (cli_path){names[q], p, e[q].o->kind != CLI_OUTPUT};
    }
    for (size_t q = 0; q < nargs; q++)
        paths[np++] = (cli_path){role, rest->args[q], 1};
    size_t all = add_temporaries(paths, np, labels, tmps);
    int rc = all == (size_t)-1 ? cli_runtime_error("out of memory") : cli_check_paths(paths, all);
    for (size_t q = 0; !rc && q < np; q++) /* the named files only: not their temporaries */
        if (!paths[q].is_input)
            rc = cli_check_writable(paths[q].option, paths[q].path);
    if (!rc)
        rc = refuse_existing(e, n);
    for (size_t q = 0; q < CLI_MAX_ENTRIES && tmps[q]; q++)
        free(tmps[q]);
    free(paths);
    return rc;
}

/* ---------------------------------------------------------------- parsing */

static int wants_help(int argc, char **argv) {
    for (int q = 1; q < argc && strcmp(argv[q], "--"); q++)
        if (!strcmp(argv[q], "--help") || !strcmp(argv[q], "-h"))
            return 1;
    return 0;
}

static void note_given(cli_given *g, const cli_option *o) {
    for (size_t q = 0; q < g->n; q++)
        if (g->opt[q] == o)
            return;
    if (g->n < CLI_MAX_ENTRIES)
        g->opt[g->n++] = o;
}

const cli_option *cli_first_given(const cli_given *g, const char *names) {
    for (size_t q = 0; g && q < g->n; q++)
        if (in_list(names, g->opt[q]->name))
            return g->opt[q];
    return NULL;
}

int cli_parse(const cli_command *cmd, void *const bases[], int argc, char **argv, cli_args *rest) {
    return cli_parse_given(cmd, bases, argc, argv, rest, NULL);
}

int cli_parse_given(const cli_command *cmd, void *const bases[], int argc, char **argv,
                    cli_args *rest, cli_given *given) {
    entry e[CLI_MAX_ENTRIES];
    size_t n = entries_of(cmd, bases, e);
    if (given)
        given->n = 0;
    if (wants_help(argc, argv)) {
        cli_print_help(cmd, bases, stdout);
        return CLI_HELP_SHOWN;
    }
    struct option lo[CLI_MAX_ENTRIES + 2];
    char shorts[2 * CLI_MAX_ENTRIES + 4] = ":";
    size_t ns = 1;
    for (size_t q = 0; q < n; q++) {
        int arg = e[q].o->kind != CLI_FLAG;
        lo[q] = (struct option){e[q].o->name, arg ? required_argument : no_argument, NULL,
                                256 + (int)q};
        if (e[q].o->letter) {
            shorts[ns++] = e[q].o->letter;
            if (arg)
                shorts[ns++] = ':';
        }
    }
    shorts[ns] = '\0';
    lo[n] = (struct option){"help", no_argument, NULL, 'h'};
    lo[n + 1] = (struct option){NULL, 0, NULL, 0};
    int bad = cli_check_long_names(argc, argv, lo, shorts, cmd->name);
    if (bad)
        return bad;
    optind = 0; /* glibc: a full re-initialisation (cli_parse may run more than once) */
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, shorts, lo, NULL)) != -1) {
        size_t q = n;
        if (c >= 256 && (size_t)(c - 256) < n)
            q = (size_t)(c - 256);
        else
            for (size_t k = 0; k < n && c > 0 && c < 256; k++)
                if (e[k].o->letter == c)
                    q = k;
        if (q == n && c == 'h') { /* in a cluster such as -qh */
            cli_print_help(cmd, bases, stdout);
            return CLI_HELP_SHOWN;
        }
        if (q == n)
            return cli_getopt_error(argv, c, cmd->name);
        int rc = cli_parse_value(e[q].o, optarg, e[q].base);
        if (rc)
            return rc;
        if (given)
            note_given(given, e[q].o);
    }
    cli_args none = {0, NULL};
    if (!cmd->args_role && optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    if (rest)
        *rest = (cli_args){argc - optind, argv + optind};
    return check_files(e, n, cmd->args_role ? rest : &none, cmd->args_role);
}

void cli_release(const cli_command *cmd, void *const bases[]) {
    entry e[CLI_MAX_ENTRIES];
    size_t n = entries_of(cmd, bases, e);
    for (size_t q = 0; q < n; q++)
        if (e[q].o->kind == CLI_VALUES) {
            free(*AT(e[q].base, e[q].o->off, double *));
            *AT(e[q].base, e[q].o->off, double *) = NULL;
        } else if (e[q].o->kind == CLI_STRINGS) {
            free((void *)*AT(e[q].base, e[q].o->off, const char **));
            *AT(e[q].base, e[q].o->off, const char **) = NULL;
            *AT(e[q].base, e[q].o->off2, size_t) = 0;
        }
}

/* ---------------------------------------------------------------- help */

/* The default of an option as the text after "default ": from .def or the initial value. */
static void default_text(const entry *e, char *buf, size_t cap) {
    const cli_option *o = e->o;
    buf[0] = '\0';
    if (o->def) {
        snprintf(buf, cap, "%s", o->def);
        return;
    }
    if (!e->base)
        return;
    switch (o->kind) {
    case CLI_DOUBLE:
        snprintf(buf, cap, "%g", *AT(e->base, o->off, double));
        break;
    case CLI_SIZE:
        snprintf(buf, cap, "%zu", *AT(e->base, o->off, size_t));
        break;
    case CLI_U64:
        snprintf(buf, cap, "%llu", (unsigned long long)*AT(e->base, o->off, uint64_t));
        break;
    case CLI_INT:
        snprintf(buf, cap, "%d", *AT(e->base, o->off, int));
        break;
    case CLI_CHOICE:
        for (size_t k = 0; o->choices[k]; k++)
            if ((o->choice_values ? o->choice_values[k] : (int)k) == *AT(e->base, o->off, int))
                snprintf(buf, cap, "%s", o->choices[k]);
        break;
    case CLI_STRING:
    case CLI_INPUT:
    case CLI_OUTPUT: {
        const char *s = *AT(e->base, o->off, const char *);
        if (s)
            snprintf(buf, cap, "%s", s);
        break;
    }
    default:
        break;
    }
}

/* What --help writes after an option's help text, before its default: " (.png .svg .pdf)" when
 * the metavar does not name the extensions, " (repeatable)". */
static void suffix_text(const cli_option *o, char *buf, size_t cap) {
    buf[0] = '\0';
    if (o->ext && !(o->metavar && strstr(o->metavar, o->ext)))
        snprintf(buf, cap, " (%s)", o->ext);
    if (o->kind == CLI_STRINGS) {
        size_t len = strlen(buf);
        snprintf(buf + len, cap - len, " (repeatable)");
    }
}

static void print_option(FILE *f, const entry *e) {
    const cli_option *o = e->o;
    char left[128], def[128];
    int len = snprintf(left, sizeof left, "  %c%c%c --%s%s%s", o->letter ? '-' : ' ',
                       o->letter ? o->letter : ' ', o->letter ? ',' : ' ', o->name,
                       o->metavar ? " " : "", o->metavar ? o->metavar : "");
    fputs(left, f);
    if (len < HELP_COLUMN)
        fprintf(f, "%*s", HELP_COLUMN - len, "");
    else
        fprintf(f, "\n%*s", HELP_COLUMN, "");
    for (const char *h = o->help ? o->help : ""; *h; h++) {
        fputc(*h, f);
        if (*h == '\n')
            fprintf(f, "%*s", HELP_COLUMN, "");
    }
    char suffix[160];
    suffix_text(o, suffix, sizeof suffix);
    fputs(suffix, f);
    default_text(e, def, sizeof def);
    if (def[0])
        fprintf(f, " (default %s)", def);
    fputc('\n', f);
}

static cli_help_renderer help_renderer; /* NULL: the text below */

void cli_set_help_renderer(cli_help_renderer fn) {
    help_renderer = fn;
}

int cli_help_foreach(const cli_command *cmd, void *const bases[], cli_help_item_fn fn, void *ctx) {
    entry e[CLI_MAX_ENTRIES];
    size_t n = entries_of(cmd, bases, e);
    for (size_t q = 0; q < n; q++) {
        cli_help_item it = {e[q].title, e[q].o, "", ""};
        char def[128], suffix[160];
        default_text(&e[q], def, sizeof def);
        suffix_text(e[q].o, suffix, sizeof suffix);
        it.def = def;
        it.suffix = suffix;
        int r = fn(cmd, &it, ctx);
        if (r)
            return r;
    }
    return 0;
}

void cli_print_help(const cli_command *cmd, void *const bases[], FILE *f) {
    if (help_renderer) {
        help_renderer(cmd, bases, f);
        return;
    }
    entry e[CLI_MAX_ENTRIES];
    size_t n = entries_of(cmd, bases, e);
    fprintf(f, "usage: delayswarm %s %s\n\n", cmd->name, cmd->usage ? cmd->usage : "[options]");
    if (cmd->description)
        fprintf(f, "%s\n\n", cmd->description);
    const char *title = NULL;
    for (size_t q = 0; q < n; q++) {
        if (!title || strcmp(title, e[q].title))
            fprintf(f, "%s:\n", e[q].title);
        title = e[q].title;
        print_option(f, &e[q]);
    }
    fprintf(f, "  -h, --help%*sthis text\n\n", HELP_COLUMN - 12, "");
    fprintf(f, "%s\n",
            cmd->epilog ? cmd->epilog
                        : "exit codes: 0 success, 1 run-time failure (divergence, "
                          "I/O), 2 bad usage or input");
}
