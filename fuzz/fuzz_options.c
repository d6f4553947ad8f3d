/*
 * fuzz_options.c - libFuzzer harness of the command line's option parser (cli/options.h).
 *
 * Input: words separated by '\n'. The first word names the command (one of cli_commands; an
 * unknown name is skipped); the words after it are its arguments, as argv[1..]. The parser runs
 * as the command runs it: the shared groups write into a cli_run_opts with its defaults, the
 * command's own group into a zeroed buffer large enough for its offsets.
 *
 * The contract checked (options.h): cli_parse returns 0, CLI_HELP_SHOWN or DS_EXIT_USAGE; a
 * usage error is exactly one line "delayswarm: ..." on stderr, success and help print nothing
 * there; after a success every numeric option whose stored value differs from its default
 * lies in its range (every element of a VALUES list, both ends of a PAIR); cli_release frees
 * the lists (LeakSanitizer checks).
 *
 * Files: the parser probes that outputs can be created (PATH.probePID, removed at once), so
 * the harness works in a scratch directory of its own and skips inputs with an absolute path
 * or "..", which would reach outside it. stderr is captured by pointing the stdio stream at a
 * memory stream for the call (sanitizer reports write to fd 2 directly and still show).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "fuzz_input.h"

#include "commands.h"
#include "options.h"
#include "errors.h"

#include <math.h>

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
    (void)argc;
    (void)argv;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/ds-fuzz-options-XXXXXX", fuzz_dir());
    if (!mkdtemp(dir) || chdir(dir) != 0) {
        perror("fuzz_options: scratch directory");
        abort();
    }
    return 0;
}

#define MAX_WORDS 64

typedef struct {
    const cli_command *cmd;
    void *bases[16];
    unsigned char *initial[16]; /* the bases' bytes before parsing */
    size_t size[16];
} parse_ctx;

/* Bytes needed behind a group's base: its largest offset plus the widest field (8 bytes). */
static size_t group_size(const cli_group *g) {
    size_t m = 0;
    for (size_t q = 0; q < g->n; q++) {
        const cli_option *o = &g->opts[q];
        size_t e = o->off > o->off2 ? o->off : o->off2;
        if (o->given > e)
            e = o->given;
        if (e > m)
            m = e;
    }
    return m + 16;
}

static int shared(const cli_group *g) {
    return g == &cli_group_model || g == &cli_group_integrator || g == &cli_group_window ||
           g == &cli_group_output || g == &cli_group_parallel;
}

/* The use (index) whose group holds opt. */
static size_t use_of(const parse_ctx *c, const cli_option *opt) {
    for (size_t i = 0; i < c->cmd->nuses; i++) {
        const cli_group *g = c->cmd->uses[i].group;
        if (opt >= g->opts && opt < g->opts + g->n)
            return i;
    }
    fuzz_fail("cli_command_foreach visited an option of no use");
    return 0;
}

static int in_range(const cli_range *r, double v) {
    if (isnan(v))
        return 0;
    if ((r->flags & CLI_LO) && ((r->flags & CLI_LO_OPEN) ? !(v > r->lo) : !(v >= r->lo)))
        return 0;
    if ((r->flags & CLI_HI) && ((r->flags & CLI_HI_OPEN) ? !(v < r->hi) : !(v <= r->hi)))
        return 0;
    return isfinite(v) || (r->flags & CLI_INF);
}

/* cli_option_fn: a changed numeric value must lie in the option's range. */
static int check_option(const cli_command *cmd, const char *title, const cli_option *o, void *vc) {
    (void)cmd;
    (void)title;
    parse_ctx *c = vc;
    size_t i = use_of(c, o);
    unsigned char *now = c->bases[i], *before = c->initial[i];
    double v = 0;
    int changed = 0;
#define FIELD(T, OFF)                                                                              \
    (changed = memcmp(now + (OFF), before + (OFF), sizeof(T)) != 0, *(T *)(void *)(now + (OFF)))
    switch (o->kind) {
    case CLI_DOUBLE:
        v = FIELD(double, o->off);
        break;
    case CLI_SIZE:
        v = (double)FIELD(size_t, o->off);
        break;
    case CLI_U64:
        v = (double)FIELD(uint64_t, o->off);
        break;
    case CLI_INT:
        v = FIELD(int, o->off);
        break;
    case CLI_PAIR: {
        double a = FIELD(double, o->off);
        int ca = changed;
        double b = FIELD(double, o->off2);
        if ((ca || changed) && (!in_range(&o->range, a) || !in_range(&o->range, b) || a > b))
            fuzz_fail("a PAIR option was stored out of its range or inverted");
        return 0;
    }
    case CLI_VALUES: {
        const double *vals = FIELD(double *, o->off);
        size_t n = FIELD(size_t, o->off2);
        for (size_t q = 0; vals && q < n; q++)
            if (!in_range(&o->range, vals[q]))
                fuzz_fail("a VALUES element was stored out of its range");
        return 0;
    }
    default:
        return 0; /* flags, strings, files, choices, memory (bytes, ranged in GB) */
    }
#undef FIELD
    if (changed && !in_range(&o->range, v))
        fuzz_fail("a numeric option was stored out of its range");
    return 0;
}

/* Splits data into words (copied, NUL-terminated) in buf; returns the count, 0 to skip. */
static int split(const uint8_t *data, size_t size, char *buf, char **argv) {
    memcpy(buf, data, size);
    buf[size] = '\0';
    if (memchr(buf, '\0', size))
        return 0; /* a C string cannot hold it: no such command line */
    int argc = 0;
    for (char *p = buf; argc < MAX_WORDS;) {
        argv[argc++] = p;
        char *nl = strchr(p, '\n');
        if (!nl)
            break;
        *nl = '\0';
        p = nl + 1;
    }
    for (int q = 1; q < argc; q++) {
        const char *eq = strchr(argv[q], '=');
        const char *path = eq ? eq + 1 : argv[q];
        if (path[0] == '/' || strstr(argv[q], "..") || strchr(argv[q], '/') == argv[q])
            return 0;
    }
    argv[argc] = NULL;
    return argc;
}

static const cli_command *find_command(const char *name) {
    for (size_t q = 0; cli_commands[q]; q++)
        if (!strcmp(cli_commands[q]->name, name))
            return cli_commands[q];
    return NULL;
}

/* cli_parse with stderr captured: returns its result, *err the text (malloc'ed). */
static int parse_captured(parse_ctx *c, int argc, char **argv, char **err) {
    size_t len = 0;
    FILE *saved = stderr, *mem = open_memstream(err, &len);
    if (!mem)
        abort();
    stderr = mem;
    cli_args rest = {0, NULL};
    int rc = cli_parse(c->cmd, c->bases, argc, argv, &rest);
    fclose(mem);
    stderr = saved;
    return rc;
}

static void check_result(int rc, const char *err) {
    const char *nl = strchr(err, '\n');
    if (rc == DS_EXIT_USAGE) {
        if (strncmp(err, "delayswarm: ", 12) != 0 || !nl || nl[1] != '\0')
            fuzz_fail("a usage error is not one line \"delayswarm: ...\" on stderr");
    } else if (rc == 0 || rc == CLI_HELP_SHOWN) {
        if (err[0])
            fuzz_fail("a successful parse (or --help) printed on stderr");
    } else {
        fuzz_fail("cli_parse returned something other than 0, CLI_HELP_SHOWN, DS_EXIT_USAGE");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (size > 4096)
        return -1;
    char buf[4097], *argv[MAX_WORDS + 1];
    int argc = split(data, size, buf, argv);
    const cli_command *cmd = argc ? find_command(argv[0]) : NULL;
    if (!cmd || cmd->nuses > 16)
        return -1;
    parse_ctx c = {.cmd = cmd};
    cli_run_opts run;
    cli_run_opts_default(&run);
    for (size_t i = 0; i < cmd->nuses; i++) {
        const cli_group *g = cmd->uses[i].group;
        c.size[i] = shared(g) ? sizeof run : group_size(g);
        c.bases[i] = shared(g) ? (void *)&run : calloc(1, c.size[i]);
        c.initial[i] = malloc(c.size[i]);
        if (!c.bases[i] || !c.initial[i])
            abort();
        memcpy(c.initial[i], c.bases[i], c.size[i]);
    }
    char *err = NULL;
    int rc = parse_captured(&c, argc, argv, &err);
    check_result(rc, err);
    if (rc == 0)
        cli_command_foreach(cmd, check_option, &c);
    free(err);
    cli_release(cmd, c.bases);
    for (size_t i = 0; i < cmd->nuses; i++) {
        if (c.bases[i] != (void *)&run)
            free(c.bases[i]);
        free(c.initial[i]);
    }
    return 0;
}
