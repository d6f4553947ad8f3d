/*
 * test_cli_options.c - the option tables and their parser (cli/options.c): every kind, every
 * range edge, the number rules (table-driven good and bad inputs with the exact message), help
 * generated with every option, unknown options, missing values, file collisions (outputs'
 * temporaries NAME.tmp included), repeatable options, and the registry: every command once, with
 * an entry point whose --help exits 0 and lists every option of its tables.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "options.h"
#include "testutil.h"
#include "errors.h"
#include "suggest.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Runs cli_parse_value with stderr captured into msg (the one line, without its newline). */
static int value_msg(const cli_option *o, const char *text, void *base, char *msg, size_t cap) {
    char path[600];
    snprintf(path, sizeof path, "%s/stderr", tu_tmpdir());
    fflush(stderr);
    FILE *saved = fopen("/dev/null", "r");
    int fd = dup(2);
    FILE *f = freopen(path, "w", stderr);
    int rc = cli_parse_value(o, text, base);
    fflush(stderr);
    dup2(fd, 2);
    close(fd);
    (void)f;
    if (saved)
        fclose(saved);
    msg[0] = '\0';
    FILE *r = fopen(path, "r");
    if (r) {
        if (!fgets(msg, (int)cap, r))
            msg[0] = '\0';
        fclose(r);
    }
    msg[strcspn(msg, "\n")] = '\0';
    return rc;
}

typedef struct {
    double d;
    size_t z;
    uint64_t u;
    int i, flag, choice, w, h, given;
    size_t mem;
    double *vals;
    size_t nvals;
    double p1, p2;
    const char *in, *out, *log;
    const char **strs;
    size_t nstrs;
} target;

#define T(field) offsetof(target, field)
static const char *const colours[] = {"red", "green", "blue", NULL};
static const int colour_values[] = {10, 20, 30};

static const cli_option o_real = {.name = "real",
                                  .kind = CLI_DOUBLE,
                                  .range = CLI_GE(0),
                                  .off = T(d),
                                  .given = CLI_GIVEN(target, given)};
static const cli_option o_inf = {
    .name = "upper", .kind = CLI_DOUBLE, .range = CLI_GE_INF(0), .off = T(d)};
static const cli_option o_open = {
    .name = "frac", .kind = CLI_DOUBLE, .range = CLI_GT_LE(0, 1), .off = T(d)};
static const cli_option o_size = {
    .name = "count", .kind = CLI_SIZE, .range = CLI_BETWEEN(2, 1e9), .off = T(z)};
static const cli_option o_u64 = {.name = "seed", .kind = CLI_U64, .off = T(u)};
static const cli_option o_int = {
    .name = "threads", .kind = CLI_INT, .range = CLI_BETWEEN(0, 1024), .off = T(i)};
static const cli_option o_sint = {.name = "shift", .kind = CLI_INT, .off = T(i)};
static const cli_option o_mem = {
    .name = "max-memory", .kind = CLI_MEMORY, .range = CLI_GT(0), .off = T(mem)};
static const cli_option o_choice = {.name = "colour",
                                    .kind = CLI_CHOICE,
                                    .off = T(choice),
                                    .choices = colours,
                                    .choice_values = colour_values};
static const cli_option o_vals = {
    .name = "sigma", .kind = CLI_VALUES, .range = CLI_GE(0), .off = T(vals), .off2 = T(nvals)};
static const cli_option o_pair = {
    .name = "window", .kind = CLI_PAIR, .range = CLI_GE(0), .off = T(p1), .off2 = T(p2)};
static const cli_option o_geo = {.name = "size",
                                 .kind = CLI_GEOMETRY,
                                 .range = CLI_BETWEEN(64, 16384),
                                 .off = T(w),
                                 .off2 = T(h)};
static const cli_option o_out = {
    .name = "plot", .kind = CLI_OUTPUT, .off = T(out), .ext = ".png .svg .pdf"};
static const cli_option o_h5 = {.name = "output", .kind = CLI_OUTPUT, .off = T(out), .ext = ".h5"};

typedef struct {
    const cli_option *o;
    const char *text;
    const char *msg; /* NULL: accepted */
} vcase;

static const vcase cases[] = {
    /* real numbers: the grammar */
    {&o_real, "2.5", NULL},
    {&o_real, "+3", NULL},
    {&o_real, "1e3", NULL},
    {&o_real, ".5", NULL},
    {&o_real, "5.", NULL},
    {&o_real, "-0", NULL},
    {&o_real, "", "delayswarm: --real: expected a number, got an empty value"},
    {&o_real, "0x10", "delayswarm: --real: '0x10' is not a decimal number"},
    {&o_real, " 3", "delayswarm: --real: ' 3' is not a decimal number"},
    {&o_real, "3 ", "delayswarm: --real: '3 ' is not a decimal number"},
    {&o_real, "1e", "delayswarm: --real: '1e' is not a decimal number"},
    {&o_real, "1,5", "delayswarm: --real: '1,5' is not a decimal number"},
    {&o_real, "nan", "delayswarm: --real: 'nan' is not a finite number"},
    {&o_real, "inf", "delayswarm: --real: 'inf' is not a finite number"},
    {&o_real, "1e309", "delayswarm: --real: '1e309' is too large for a double"},
    {&o_real, "1e-400", "delayswarm: --real: '1e-400' is too small for a double (underflow)"},
    {&o_real, "1e-310", "delayswarm: --real: '1e-310' is too small for a double (underflow)"},
    {&o_real, "0e-400", NULL}, /* zero written small is zero, not an underflow */
    {&o_real, "-1", "delayswarm: --real: must be >= 0, got -1"},
    {&o_inf, "inf", NULL},
    {&o_inf, "+inf", NULL},
    {&o_inf, "Infinity", "delayswarm: --upper: 'Infinity' is not a finite number"},
    {&o_inf, "1e309", "delayswarm: --upper: '1e309' is too large for a double"},
    {&o_inf, "-inf", "delayswarm: --upper: must be >= 0, got -inf"},
    /* open and closed ends */
    {&o_open, "1", NULL},
    {&o_open, "1e-300", NULL},
    {&o_open, "0", "delayswarm: --frac: must be in (0, 1], got 0"},
    {&o_open, "1.0000001", "delayswarm: --frac: must be in (0, 1], got 1.0000001"},
    /* whole numbers */
    {&o_size, "2", NULL},
    {&o_size, "+3", NULL},
    {&o_size, "1000000000", NULL},
    {&o_size, "1", "delayswarm: --count: must be in [2, 1000000000], got 1"},
    {&o_size, "1000000001", "delayswarm: --count: must be in [2, 1000000000], got 1000000001"},
    {&o_size, "9223372036854775808",
     "delayswarm: --count: must be in [2, 1000000000], got 9223372036854775808"},
    {&o_size, "-3", "delayswarm: --count: must be in [2, 1000000000], got -3"},
    {&o_size, "1e3", "delayswarm: --count: '1e3' is not a whole number"},
    {&o_size, "0x10", "delayswarm: --count: '0x10' is not a whole number"},
    {&o_size, "2.0", "delayswarm: --count: '2.0' is not a whole number"},
    {&o_size, " 3", "delayswarm: --count: ' 3' is not a whole number"},
    {&o_size, "+", "delayswarm: --count: '+' is not a whole number"},
    {&o_size, "", "delayswarm: --count: expected a whole number, got an empty value"},
    {&o_u64, "18446744073709551615", NULL},
    {&o_u64, "+0", NULL},
    {&o_u64, "18446744073709551616",
     "delayswarm: --seed: '18446744073709551616' does not fit in 64 bits"},
    {&o_u64, "-1", "delayswarm: --seed: must be >= 0, got -1"},
    {&o_u64, "-0", NULL},
    {&o_int, "1024", NULL},
    {&o_int, "1025", "delayswarm: --threads: must be in [0, 1024], got 1025"},
    {&o_int, "-1", "delayswarm: --threads: must be in [0, 1024], got -1"},
    {&o_sint, "-2147483648", NULL},
    {&o_sint, "2147483648", "delayswarm: --shift: '2147483648' is too large"},
    {&o_sint, "9223372036854775808", "delayswarm: --shift: '9223372036854775808' is too large"},
    /* memory */
    {&o_mem, "0.5", NULL},
    {&o_mem, "0", "delayswarm: --max-memory: must be > 0, got 0"},
    {&o_mem, "1e-12", "delayswarm: --max-memory: 1e-12 GB is less than one byte"},
    {&o_mem, "1e300", "delayswarm: --max-memory: '1e300' GB is too large"},
    /* choices, lists, pairs, geometry, files */
    {&o_choice, "green", NULL},
    {&o_choice, "Green", "delayswarm: --colour: expected red, green or blue, got 'Green'"},
    {&o_vals, "0,0.1,0.2", NULL},
    {&o_vals, "0:1:5", NULL},
    {&o_vals, "0,-1", "delayswarm: --sigma: must be >= 0, got -1"},
    {&o_vals, "0,0x1", "delayswarm: --sigma: '0x1' is not a decimal number"},
    {&o_pair, "5:10", NULL},
    {&o_pair, "-1:5", "delayswarm: --window: must be >= 0, got -1"},
    {&o_pair, "5:1", "delayswarm: --window: the first value (5) exceeds the second (1)"},
    {&o_pair, "5", "delayswarm: --window: expected T1:T2, got '5'"},
    {&o_geo, "800x600", NULL},
    {&o_geo, "63x600", "delayswarm: --size: must be between 64 and 16384, got 63"},
    {&o_geo, "0x10x10", "delayswarm: --size: expected WxH in pixels, got '0x10x10'"},
    {&o_geo, "+800x600", "delayswarm: --size: expected WxH in pixels, got '+800x600'"},
    {&o_out, "fig.SVG", NULL},
    {&o_out, "fig.gif",
     "delayswarm: --plot: 'fig.gif': the format is taken from the extension: .png, .svg, .pdf"},
    {&o_h5, "x.csv", "delayswarm: --output: 'x.csv': the file name must end in .h5"},
    {&o_h5, "", "delayswarm: --output: expected a file name, got an empty value"},
};

static void test_values(void) {
    for (size_t q = 0; q < CLI_COUNT(cases); q++) {
        target t;
        memset(&t, 0, sizeof t);
        char msg[512];
        int rc = value_msg(cases[q].o, cases[q].text, &t, msg, sizeof msg);
        char name[200];
        snprintf(name, sizeof name, "--%s '%s' %s", cases[q].o->name, cases[q].text,
                 cases[q].msg ? "refused" : "accepted");
        if (cases[q].msg)
            tu_check(rc == DS_EXIT_USAGE && !strcmp(msg, cases[q].msg), name, "rc %d, '%s'", rc,
                     msg);
        else
            tu_check(rc == 0 && msg[0] == '\0', name, "rc %d, '%s'", rc, msg);
        free(t.vals);
    }
}

/* The values stored, not only the verdicts. */
static void test_stored(void) {
    target t;
    memset(&t, 0, sizeof t);
    char msg[256];
    value_msg(&o_real, "+3", &t, msg, sizeof msg);
    tu_check(t.d == 3.0 && t.given == 1, "'+3' stores 3 and sets given", "%g %d", t.d, t.given);
    value_msg(&o_size, "+3", &t, msg, sizeof msg);
    tu_check(t.z == 3, "'+3' as a count is 3 too", "%zu", t.z);
    value_msg(&o_inf, "inf", &t, msg, sizeof msg);
    tu_check(isinf(t.d) && t.d > 0, "inf stored as +infinity", "%g", t.d);
    value_msg(&o_choice, "blue", &t, msg, sizeof msg);
    tu_check(t.choice == 30, "a choice stores its value", "%d", t.choice);
    value_msg(&o_mem, "0.5", &t, msg, sizeof msg);
    tu_check(t.mem == 536870912u, "0.5 GB = 2^29 bytes", "%zu", t.mem);
    value_msg(&o_vals, "1:2:3", &t, msg, sizeof msg);
    tu_check(t.nvals == 3 && t.vals[0] == 1.0 && t.vals[1] == 1.5 && t.vals[2] == 2.0,
             "a range A:B:n", "%zu", t.nvals);
    value_msg(&o_vals, "7", &t, msg, sizeof msg); /* the second list frees the first */
    tu_check(t.nvals == 1 && t.vals[0] == 7.0, "a list given twice keeps the last", "%zu", t.nvals);
    free(t.vals);
    value_msg(&o_pair, "2:4", &t, msg, sizeof msg);
    value_msg(&o_geo, "640X480", &t, msg, sizeof msg);
    tu_check(t.p1 == 2.0 && t.p2 == 4.0 && t.w == 640 && t.h == 480, "pair and geometry",
             "%g %g %d %d", t.p1, t.p2, t.w, t.h);
    value_msg(&o_sint, "-7", &t, msg, sizeof msg);
    tu_check(t.i == -7, "a signed int", "%d", t.i);
}

/* ---------------------------------------------------------------- whole command lines */

static const cli_option own_opts[] = {
    {.name = "count",
     .letter = 'c',
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, 9),
     .off = T(z),
     .metavar = "K",
     .help = "how many"},
    {.name = "output", .kind = CLI_OUTPUT, .off = T(out), .metavar = "FILE", .help = "written"},
    {.name = "input",
     .kind = CLI_INPUT,
     .off = T(in),
     .metavar = "FILE",
     .help = "read",
     .may_rewrite = "output"},
    {.name = "json", .kind = CLI_FLAG, .off = T(flag), .help = "JSON"},
    {.name = "log", .kind = CLI_OUTPUT, .off = T(log), .metavar = "FILE", .help = "also written"},
    {.name = "tag",
     .letter = 't',
     .kind = CLI_STRINGS,
     .off = T(strs),
     .off2 = T(nstrs),
     .metavar = "S",
     .help = "a tag"},
};
static const cli_group own_group = {"own", own_opts, CLI_COUNT(own_opts)};
/* The command replaces the model group's --agents help and range by its own -N. */
static const cli_option repl_opts[] = {
    {.name = "agents",
     .letter = 'N',
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(2, 100),
     .off = offsetof(cli_run_opts, p.n),
     .given = CLI_GIVEN(cli_run_opts, n_given),
     .metavar = "N",
     .help = "replaced agents"},
};
static const cli_group repl_group = {"replaced", repl_opts, CLI_COUNT(repl_opts)};
static const cli_use test_uses[] = {
    {&cli_group_model, "agents,coupling,seed"},
    {&cli_group_window, NULL},
    {&repl_group, NULL},
    {&own_group, NULL},
};
static const cli_command test_cmd = {.name = "testcmd",
                                     .description = "A test command.",
                                     .uses = test_uses,
                                     .nuses = CLI_COUNT(test_uses),
                                     .args_role = "input file"};

static cli_given last_given; /* the options parse_line's command line gave */

static int parse_line(const char *line, cli_run_opts *r, target *t, cli_args *rest, char *msg,
                      size_t cap) {
    static char buf[2100];
    static char *argv[64];
    snprintf(buf, sizeof buf, "testcmd %s", line);
    int argc = 0;
    for (char *tok = strtok(buf, " "); tok && argc < 63; tok = strtok(NULL, " "))
        argv[argc++] = tok;
    argv[argc] = NULL;
    cli_run_opts_default(r);
    memset(t, 0, sizeof *t);
    void *bases[] = {r, r, r, t};
    char path[600];
    snprintf(path, sizeof path, "%s/stderr", tu_tmpdir());
    fflush(stderr);
    int fd = dup(2);
    FILE *f = freopen(path, "w", stderr);
    (void)f;
    int rc = cli_parse_given(&test_cmd, bases, argc, argv, rest, &last_given);
    if (!rc) /* the thresholds have no range in the parser: the library checks them */
        rc = cli_check_classify(&r->cp);
    fflush(stderr);
    dup2(fd, 2);
    close(fd);
    msg[0] = '\0';
    FILE *rd = fopen(path, "r");
    if (rd) {
        if (!fgets(msg, (int)cap, rd))
            msg[0] = '\0';
        fclose(rd);
    }
    msg[strcspn(msg, "\n")] = '\0';
    return rc;
}

static void test_command_lines(void) {
    cli_run_opts r;
    target t;
    cli_args rest;
    char msg[512], line[2048];
    const char *d = tu_tmpdir();
    int rc = parse_line("-N 7 -a 1.5 -c 3 --json --ring-fraction 0.25 a b", &r, &t, &rest, msg,
                        sizeof msg);
    tu_check(rc == 0 && r.p.n == 7 && r.n_given && r.p.a == 1.5 && t.z == 3 && t.flag &&
                 r.cp.ring_fraction == 0.25 && rest.nargs == 2 && !strcmp(rest.args[1], "b"),
             "a command line: groups, own options, positional arguments", "rc %d %s", rc, msg);
    rc = parse_line("-N 101", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --agents: must be in [2, 100], got 101"),
             "a replaced option has the command's range", "%s", msg);
    rc = parse_line("--mu 3", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --mu: unknown option (see delayswarm testcmd "
                                     "--help)"),
             "an option outside `only` is unknown", "%s", msg);
    rc = parse_line("--bogus", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --bogus: unknown option (see delayswarm "
                                     "testcmd --help)"),
             "an unknown option", "%s", msg);
    rc = parse_line("--ring-fraction", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --ring-fraction: needs a value"),
             "a missing value", "%s", msg);
    rc = parse_line("-c", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: -c: needs a value"), "a missing short value",
             "%s", msg);
    rc = parse_line("--alignment 1.01", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --alignment: must be in [0, 1], got 1.01"),
             "--alignment in [0, 1]", "%s", msg);
    rc = parse_line("--speed-tol -0.1", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --speed-tol: must be finite and >= 0, got -0.1"),
             "--speed-tol >= 0", "%s", msg);
    rc = parse_line("--ring-fraction 0", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --ring-fraction: must be finite and > 0, got 0"),
             "--ring-fraction > 0", "%s", msg);
    /* files: an output over a positional input, an input rewritten by its allowed output */
    snprintf(line, sizeof line, "--output %s/x.h5 %s/x.h5", d, d);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && strstr(msg, "--output") && strstr(msg, "input file"),
             "an output over a positional input refused", "%s", msg);
    char ckpt[600];
    snprintf(ckpt, sizeof ckpt, "%s/y.ckpt", d);
    FILE *f = fopen(ckpt, "w");
    if (f)
        fclose(f);
    snprintf(line, sizeof line, "--input %s --output %s", ckpt, ckpt);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 0, "an input its may_rewrite output replaces is allowed", "%s", msg);
    snprintf(line, sizeof line, "--output /nonexistent/dir/x");
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && strncmp(msg, "delayswarm: --output: cannot write", 34) == 0,
             "an output that cannot be created", "%s", msg);
}

/* CLI_STRINGS: every occurrence kept in order (long, short, attached forms), freed by
 * cli_release; cli_first_given in command-line order. */
static void test_repeatable(void) {
    cli_run_opts r;
    target t;
    cli_args rest;
    char msg[512];
    int rc = parse_line("--tag a -t b -N 5 --tag=c,d -tE --tag a", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 0 && t.nstrs == 5 && t.strs && !strcmp(t.strs[0], "a") &&
                 !strcmp(t.strs[1], "b") && !strcmp(t.strs[2], "c,d") && !strcmp(t.strs[3], "E") &&
                 !strcmp(t.strs[4], "a"),
             "a repeatable option keeps every occurrence in order, commas untouched", "rc %d n %zu",
             rc, t.nstrs);
    const cli_option *first = cli_first_given(&last_given, "seed,agents,tag");
    const cli_option *none = cli_first_given(&last_given, "seed,coupling");
    tu_check(first && !strcmp(first->name, "tag") && !none && last_given.n == 2,
             "cli_first_given: the first given in command-line order, each option once", "%s %zu",
             first ? first->name : "NULL", last_given.n);
    void *bases[] = {&r, &r, &r, &t};
    cli_release(&test_cmd, bases);
    tu_check(t.strs == NULL && t.nstrs == 0, "cli_release frees a repeatable list", "%zu", t.nstrs);
    rc = parse_line("--json", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 0 && t.strs == NULL && t.nstrs == 0 && last_given.n == 1,
             "a repeatable option not given: NULL, 0", "%zu", t.nstrs);
    rc = parse_line("--tag", &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && !strcmp(msg, "delayswarm: --tag: needs a value"),
             "a repeatable option without its value", "%s", msg);
}

/* The temporaries NAME.tmp of the outputs take part in the collision check. */
static void test_temporaries(void) {
    cli_run_opts r;
    target t;
    cli_args rest;
    char msg[1024], line[2048];
    const char *d = tu_tmpdir();
    snprintf(line, sizeof line, "--output %s/a.dat --log %s/a.dat.tmp", d, d);
    int rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    char want[1024];
    snprintf(want, sizeof want,
             "delayswarm: --log: '%s/a.dat.tmp' is the same file as --output's temporary "
             "'%s/a.dat.tmp' (two outputs in one file)",
             d, d);
    tu_check(rc == 2 && !strcmp(msg, want), "an output named like another output's temporary", "%s",
             msg);
    snprintf(line, sizeof line, "--log %s/b.dat.tmp --output %s/b.dat", d, d);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && strstr(msg, "delayswarm: --log: ") && strstr(msg, "--output's temporary"),
             "the same, the other way round", "%s", msg);
    snprintf(line, sizeof line, "--input %s/c.dat.tmp --output %s/c.dat", d, d);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    snprintf(want, sizeof want,
             "delayswarm: --output's temporary: '%s/c.dat.tmp' is the same file as --input "
             "'%s/c.dat.tmp' (an input would be overwritten)",
             d, d);
    tu_check(rc == 2 && !strcmp(msg, want), "an input named X.tmp for an output X", "%s", msg);
    snprintf(line, sizeof line, "--log %s/d.dat %s/d.dat.tmp", d, d);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 2 && strstr(msg, "--log's temporary") && strstr(msg, "input file"),
             "a positional input named like an output's temporary", "%s", msg);
    snprintf(line, sizeof line, "--log %s/e.dat --output %s/e.dat.tmp.x %s/e.tmp", d, d, d);
    rc = parse_line(line, &r, &t, &rest, msg, sizeof msg);
    tu_check(rc == 0, "names that only look alike are accepted", "%s", msg);
}

/* ---------------------------------------------------------------- help and the tables */

typedef struct {
    const char *help;
    int missing;
    char first_missing[96];
} help_ctx;

static int in_help(const cli_command *cmd, const char *title, const cli_option *o, void *vctx) {
    (void)cmd;
    help_ctx *c = vctx;
    char want[90];
    snprintf(want, sizeof want, "--%s", o->name);
    if (!strstr(c->help, want) || !strstr(c->help, title) || !o->help) {
        if (!c->missing++)
            snprintf(c->first_missing, sizeof c->first_missing, "%s", want);
    }
    return 0;
}

typedef struct {
    const cli_command *cmd;
    char names[128][40];
    char letters[128];
    size_t n;
    int dup;
    char which[64];
} dup_ctx;

static int no_dup(const cli_command *cmd, const char *title, const cli_option *o, void *vctx) {
    (void)title;
    dup_ctx *c = vctx;
    if (c->cmd != cmd) {
        c->cmd = cmd;
        c->n = 0;
    }
    for (size_t q = 0; q < c->n; q++)
        if (!strcmp(c->names[q], o->name) || (o->letter && c->letters[q] == o->letter) ||
            o->letter == 'h') {
            c->dup++;
            snprintf(c->which, sizeof c->which, "%s --%s", cmd->name, o->name);
        }
    if (c->n < 128) {
        snprintf(c->names[c->n], sizeof c->names[0], "%s", o->name);
        c->letters[c->n++] = o->letter;
    }
    return 0;
}

static void test_help(void) {
    for (const cli_command *const *c = cli_commands; *c; c++) {
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        cli_print_help(*c, NULL, f);
        fclose(f);
        help_ctx hc = {buf, 0, ""};
        cli_command_foreach(*c, in_help, &hc);
        char name[128];
        snprintf(name, sizeof name, "%s --help lists every option under its group", (*c)->name);
        tu_check(hc.missing == 0 && strstr(buf, "--help") && strstr(buf, "exit codes"), name,
                 "%d missing, first %s", hc.missing, hc.first_missing);
        free(buf);
    }
    dup_ctx dc;
    memset(&dc, 0, sizeof dc);
    cli_foreach_option(no_dup, &dc);
    tu_check(dc.dup == 0, "no command has two options of one name or letter", "%s", dc.which);
    /* help text: defaults from the initial values, aligned, continuation lines indented */
    cli_run_opts r;
    target t;
    cli_run_opts_default(&r);
    memset(&t, 0, sizeof t);
    t.z = 4;
    void *bases[] = {&r, &r, &r, &t};
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    cli_print_help(&test_cmd, bases, f);
    fclose(f);
    tu_check(strstr(buf, "  -c, --count K          how many (default 4)\n") &&
                 strstr(buf, "      --window T1:T2     averaging window of <dr> (default last "
                             "20% of the run)\n") &&
                 strstr(buf, "replaced:\n  -N, --agents N         replaced agents (default 50)") &&
                 !strstr(buf, "--mu"),
             "generated help: defaults, alignment, replacement, only", "%s", buf);
    free(buf);
}

/* Runs a registered command's entry point with argv {name, "--help"}, stdout captured into a
 * malloc'ed text (*out). Returns the exit code. */
static int run_help(const cli_command *cmd, char **out) {
    char path[600], *argv[] = {(char *)cmd->name, "--help", NULL};
    snprintf(path, sizeof path, "%s/stdout", tu_tmpdir());
    fflush(stdout);
    int fd = dup(1);
    FILE *f = freopen(path, "w", stdout);
    (void)f;
    int rc = cli_command_run(cmd)(2, argv);
    fflush(stdout);
    dup2(fd, 1);
    close(fd);
    *out = NULL;
    FILE *rd = fopen(path, "r");
    if (rd) {
        size_t cap = 1 << 16, n = 0;
        *out = calloc(cap, 1);
        if (*out)
            n = fread(*out, 1, cap - 1, rd);
        (void)n;
        fclose(rd);
    }
    return rc;
}

/* The one registry: every command of the CLI exactly once, with a summary and an entry point;
 * `delayswarm NAME --help` through that entry point exits 0 and lists every option of the
 * command's tables under its group, with the -h line of the generated help. */
static void test_registry(void) {
    static const char *const expected[] = {
        "simulate",  "sweep",         "merge", "continue",   "paper", "meanfield", "bifurcation",
        "stability", "stability-map", "movie", "attractors", "wave",  "view"};
    size_t n = 0;
    for (const cli_command *const *c = cli_commands; *c; c++)
        n++;
    int each_once = n == CLI_COUNT(expected);
    for (size_t q = 0; q < CLI_COUNT(expected); q++) {
        size_t times = 0;
        for (const cli_command *const *c = cli_commands; *c; c++)
            times += !strcmp((*c)->name, expected[q]);
        each_once &= times == 1 && cli_command_find(expected[q]) &&
                     !strcmp(cli_command_find(expected[q])->name, expected[q]);
    }
    tu_check(each_once && !cli_command_find("bogus") && !cli_command_find(NULL),
             "the registry has every command exactly once", "%zu commands", n);
    for (const cli_command *const *c = cli_commands; *c; c++) {
        char name[160], *out = NULL;
        snprintf(name, sizeof name, "%s: a summary and an entry point", (*c)->name);
        int entry = cli_command_run(*c) != NULL;
        tu_check(entry && (*c)->summary && (*c)->summary[0], name, "%s", "missing");
        if (!entry)
            continue;
        int rc = run_help(*c, &out);
        help_ctx hc = {out ? out : "", 0, ""};
        cli_command_foreach(*c, in_help, &hc);
        char usage[80];
        snprintf(usage, sizeof usage, "usage: delayswarm %s", (*c)->name);
        snprintf(name, sizeof name, "delayswarm %s --help: exit 0, every option of its tables",
                 (*c)->name);
        tu_check(rc == 0 && out && !strncmp(out, usage, strlen(usage)) && hc.missing == 0 &&
                     (*c)->nuses > 0 && strstr(out, "  -h, --help"),
                 name, "rc %d, %d missing, first %s", rc, hc.missing, hc.first_missing);
        free(out);
    }
}

/* Every command that writes a named output takes --force (the overwrite rule of cli_parse). */
typedef struct {
    int output, force;
} force_ctx;

static int note_output(const cli_command *cmd, const char *title, const cli_option *o, void *ctx) {
    (void)cmd;
    (void)title;
    force_ctx *f = ctx;
    f->output |= o->kind == CLI_OUTPUT;
    f->force |= o->kind == CLI_FLAG && !strcmp(o->name, "force");
    return 0;
}

static void test_force_everywhere(void) {
    for (const cli_command *const *c = cli_commands; *c; c++) {
        force_ctx f = {0, 0};
        cli_command_foreach(*c, note_output, &f);
        char name[120];
        snprintf(name, sizeof name, "%s: an output, so --force", (*c)->name);
        if (f.output)
            tu_check(f.force, name, "%s", "no --force");
    }
}

/* did-you-mean (cli/suggest.c): distances by hand (OSA: a swap of neighbours is 1), then the
 * suggestions of issue 26 and words too far from every name. */
static void test_suggest(void) {
    tu_check(cli_edit_distance("verison", "version") == 1 && cli_edit_distance("", "abc") == 3 &&
                 cli_edit_distance("tend", "t-end") == 1 && cli_edit_distance("abc", "abc") == 0 &&
                 cli_edit_distance("kitten", "sitting") == 3 && cli_edit_distance("ca", "abc") == 3,
             "edit distances as counted by hand", "verison %zu kitten %zu ca %zu",
             cli_edit_distance("verison", "version"), cli_edit_distance("kitten", "sitting"),
             cli_edit_distance("ca", "abc"));
    static const char *const opts[] = {"t-end", "sigma", "seed", "dt", "delay-min", "delay-max"};
    static const char *const cmds[] = {"simulate", "sweep", "stability", "stability-map"};
    const char *tend = cli_suggest("tend", opts, CLI_COUNT(opts));
    const char *sigm = cli_suggest("sigm", opts, CLI_COUNT(opts));
    const char *sim = cli_suggest("simulat", cmds, CLI_COUNT(cmds));
    tu_check(tend && !strcmp(tend, "t-end") && sigm && !strcmp(sigm, "sigma") && sim &&
                 !strcmp(sim, "simulate"),
             "suggestions: tend -> t-end, sigm -> sigma, simulat -> simulate", "%s %s %s",
             tend ? tend : "-", sigm ? sigm : "-", sim ? sim : "-");
    /* "delay-" prefixes two names and is 3 edits from each: nothing is near enough; "s" too. */
    tu_check(!cli_suggest("delay-", opts, CLI_COUNT(opts)) && !cli_suggest("s", opts, 6) &&
                 !cli_suggest("banana", opts, CLI_COUNT(opts)),
             "no suggestion for an ambiguous prefix or a far word", "%s", "");
}

static void test_param_ids(void) {
    for (int id = DS_PARAM_N; id < DS_PARAM_COUNT; id++) {
        char name[64];
        snprintf(name, sizeof name, "parameter %s has an option", ds_param_name((ds_param_id)id));
        tu_check(cli_param_option((ds_param_id)id) != NULL, name, "%d", id);
    }
    tu_check(cli_param_option(DS_PARAM_NONE) == NULL, "no option for DS_PARAM_NONE", "%s", "");
}

int main(void) {
    test_values();
    test_stored();
    test_command_lines();
    test_repeatable();
    test_temporaries();
    test_help();
    test_registry();
    test_param_ids();
    test_force_everywhere();
    test_suggest();
    return tu_finish();
}
