/*
 * options.h - the option tables of the delayswarm command line. Every option is declared ONCE, in
 * a table, with its long and short name, its kind, its range, where its value goes, its metavar,
 * help and default text. One parser (cli_parse) builds getopt_long's table from it, parses,
 * range-checks every value the same way, refuses colliding file names, and prints --help
 * generated from the same tables. Options shared by several commands live in shared groups
 * (model, integrator, window/classification, output, parallelism) declared here once; a command
 * lists the groups it takes plus a group of its own.
 *
 * Example (a command with the model and integrator groups and one option of its own):
 *
 *     typedef struct { cli_run_opts run; size_t max_seeds; } my_opts;
 *     static const cli_option my_own[] = {
 *         {.name = "max-seeds", .kind = CLI_SIZE, .range = CLI_BETWEEN(1, 100000),
 *          .off = offsetof(my_opts, max_seeds), .metavar = "M", .help = "at most M runs"},
 *     };
 *     static const cli_group my_group = {"search", my_own, CLI_COUNT(my_own)};
 *     static const cli_use my_uses[] = {
 *         {&cli_group_model, "agents,coupling,mu,sigma,seed"}, // NULL: every option of the group
 *         {&cli_group_integrator, NULL},
 *         {&my_group, NULL},
 *     };
 *     const cli_command cli_cmd_mine = {.name = "mine", .summary = "...", .description = "...",
 *                                       .uses = my_uses, .nuses = CLI_COUNT(my_uses),
 *                                       .run = cmd_mine};  // and &cli_cmd_mine in cli_commands
 * (commands.c)
 *     ...
 *     my_opts o = {.max_seeds = 20};
 *     cli_run_opts_default(&o.run);
 *     void *bases[] = {&o.run, &o.run, &o};  // one per use: the struct its offsets point into
 *     int rc = cli_parse(&cli_cmd_mine, bases, argc, argv, NULL);
 *     if (rc) return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
 *
 * Conventions
 *  - The shared groups' offsets point into a cli_run_opts (below); a command's own group points
 *    into whatever struct the command passes as that use's base.
 *  - A command's own option with the long name of a group option replaces it (sweep's lists of
 *    -a values, a command-specific help text); replacements should use the same CLI_R_* range,
 *    so that one parameter has one rule everywhere (a VALUES option checks every element).
 *  - Defaults: the value in the struct before cli_parse is the default; --help prints it
 *    ("(default 50)") unless .def gives a text ("" prints none).
 *  - Errors: one line "delayswarm: --option: message" on stderr, return DS_EXIT_USAGE (2).
 *    Unknown options, missing values, unexpected positional arguments the same way.
 *  - A given option sets the int at .given (CLI_GIVEN(type, field)), if any. Repeating an option
 *    keeps the last value (a VALUES list given twice frees the first), except CLI_STRINGS,
 *    which keeps every occurrence in order.
 *  - Overwriting: an output (CLI_OUTPUT) that exists as a regular file is refused, "--output:
 *    'x.h5' exists; pass --force to overwrite it", unless the command's CLI_FLAG option named
 *    "force" was given (the shared one of cli_group_output or a command's own). Every command
 *    with an output takes --force (tests/test_cli_options.c checks it). An output that an input
 *    may rewrite (may_rewrite) and that is the same file is not refused, nor one whose .kept_by
 *    flag was given.
 *  - Collisions: every output's temporary sibling NAME.tmp (cli_atomic_open, the library's
 *    writers) is checked as an output of its own, so no output or input may be named like
 *    another output's temporary.
 *
 * Number rules (every numeric kind, every command; tested in tests/test_cli_options.c):
 *  - decimal only: [+-]digits[.digits][e[+-]digits] for real kinds, [+-]digits for whole
 *    numbers; no hex (0x10), no spaces before or after, no "nan"; "inf" (or "+inf") only where
 *    the range has CLI_INF, and nothing else that overflows;
 *  - a leading '+' is accepted by every numeric kind and means the same as no sign ("+3" = 3);
 *    a '-' is accepted and the range then decides ("-0" = 0 for a size);
 *  - a real value too large for a double (1e309) or too small for a normal double (1e-400, also
 *    denormals such as 1e-310) is refused, never rounded to inf, 0 or a denormal;
 *  - a whole number beyond its C type (size_t, uint64_t, int) is refused before the range check.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_OPTIONS_H
#define DS_CLI_OPTIONS_H

#include "delayswarm.h"
#include "paths.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define CLI_COUNT(a) (sizeof(a) / sizeof((a)[0]))

typedef enum {
    CLI_FLAG,     /* no value; int set to 1 */
    CLI_DOUBLE,   /* double */
    CLI_SIZE,     /* size_t (counts) */
    CLI_U64,      /* uint64_t (seeds) */
    CLI_INT,      /* int */
    CLI_MEMORY,   /* a decimal number of GB (2^30 bytes) stored as size_t bytes: at least 1 byte,
                     at most SIZE_MAX; the range applies to the GB value */
    CLI_STRING,   /* const char * (borrowed from argv) */
    CLI_STRINGS,  /* repeatable: each occurrence appended to a const char ** (malloc'ed, NULL
                     before parsing; the strings are borrowed from argv) at off, size_t count at
                     off2; freed by cli_release. Help says "(repeatable)". */
    CLI_CHOICE,   /* int: choice_values[i] (or i) for the name choices[i] */
    CLI_VALUES,   /* "x[,y...]" or "A:B:n": double * (malloc'ed; NULL before parsing) at off,
                     size_t count at off2; the range applies to every value */
    CLI_PAIR,     /* "T1:T2": double at off, double at off2, T1 <= T2, range on both */
    CLI_TWO,      /* "X:Y": two numbers in any order (double at off, double at off2); the range
                     applies to both; for parameters whose library check has the rules */
    CLI_GEOMETRY, /* "WxH": int at off, int at off2, range on both */
    CLI_INPUT,    /* const char *: a file that is read */
    CLI_SPEC,     /* "NAME[:key=value,...]" read by the table at .spec (spec.h) into the struct
                     at off; a file form's path (an input, collision-checked) at off2 */
    CLI_OUTPUT    /* const char *: a file that is written (writable, no collision, .ext) */
} cli_kind;

/* Range flags. Without CLI_LO / CLI_HI the bound is not checked. */
enum {
    CLI_LO = 1,      /* value >= lo (> lo with CLI_LO_OPEN) */
    CLI_HI = 2,      /* value <= hi (< hi with CLI_HI_OPEN) */
    CLI_LO_OPEN = 4, /* exclusive lower bound */
    CLI_HI_OPEN = 8, /* exclusive upper bound */
    CLI_INF = 16     /* "inf" accepted (real kinds): +infinity, then range-checked */
};

typedef struct {
    double lo, hi;
    unsigned flags;
} cli_range;

#define CLI_ANY                                                                                    \
    { 0.0, 0.0, 0 }
#define CLI_GE(x)                                                                                  \
    { (x), 0.0, CLI_LO }
#define CLI_GT(x)                                                                                  \
    { (x), 0.0, CLI_LO | CLI_LO_OPEN }
#define CLI_GE_INF(x)                                                                              \
    { (x), 0.0, CLI_LO | CLI_INF }
#define CLI_GT_INF(x)                                                                              \
    { (x), 0.0, CLI_LO | CLI_LO_OPEN | CLI_INF }
#define CLI_BETWEEN(a, b)                                                                          \
    { (a), (b), CLI_LO | CLI_HI }
#define CLI_GT_LE(a, b)                                                                            \
    { (a), (b), CLI_LO | CLI_HI | CLI_LO_OPEN }

/* One rule per model or run parameter, used by every command that takes it (the library's own
 * rule where the library has one, include/delayswarm.h). */
#define CLI_R_AGENTS CLI_BETWEEN(2, 1e9) /* n*n*8 bytes must not wrap a size_t */
#define CLI_R_COUPLING CLI_GE(0)         /* a = 0: free agents (the library accepts it) */
#define CLI_R_MU CLI_GE(0)
#define CLI_R_SIGMA CLI_GE(0)
#define CLI_R_DELAY_MIN CLI_GE(0)
#define CLI_R_DELAY_MAX CLI_GE_INF(0)
#define CLI_R_BOX CLI_GT(0)
#define CLI_R_DT CLI_GT(0)
#define CLI_R_T_END CLI_GE(0) /* a positive end also needs >= 1 step (ds_params_check_run) */
#define CLI_R_WINDOW CLI_GE(0)
#define CLI_R_THREADS CLI_BETWEEN(0, 1024)
#define CLI_R_ALPHA CLI_GE(0)
#define CLI_R_BETA CLI_GT(0)
#define CLI_R_REPULSION CLI_GE(0)
#define CLI_R_REPULSION_LENGTH CLI_GT(0)
#define CLI_R_SWITCH_RATE CLI_GE(0)
#define CLI_R_NOISE CLI_GE(0)
#define CLI_R_SIGNAL_SPEED CLI_GT_INF(0) /* inf: delays independent of distance */
#define CLI_R_SIGNAL_RANGE CLI_GT(0)
#define CLI_R_MAX_MEMORY CLI_GT(0) /* GB; and at least one byte (CLI_MEMORY) */
/* The classification thresholds (--ring-fraction, --speed-tol, --alignment) have no range of
 * their own: the library checks them (ds_classify_params_check, through cli_check_classify). */

typedef struct cli_option {
    const char *name; /* long name without "--" */
    char letter;      /* short option letter, 0 if none */
    cli_kind kind;
    cli_range range;     /* numeric kinds only */
    size_t off, off2;    /* where the value goes in the use's base struct (offsetof) */
    size_t given;        /* CLI_GIVEN(type, field): offset + 1 of an int set to 1; 0 = none */
    const char *metavar; /* "N", "FILE.h5"; NULL for flags */
    const char *help;    /* one line; '\n' starts a continuation line */
    const char *def;     /* default text; NULL: the initial value; "": none shown */
    const char *const *choices; /* CLI_CHOICE: NULL-terminated names */
    const int *choice_values;   /* CLI_CHOICE: stored value per name; NULL: the index */
    const char *ext;            /* CLI_OUTPUT/CLI_INPUT: accepted extensions ".png .svg .pdf" */
    const char *may_rewrite;    /* CLI_INPUT: long name of an output that may be the same file
                                   (read completely first, then replaced atomically) */
    const struct cli_spec_table *spec; /* CLI_SPEC: its names and keys */
    const char *kept_by; /* CLI_OUTPUT: long name of a flag under which an existing file is not
                            refused without --force (sweep's "resume": the sweep's own) */
} cli_option;

#define CLI_GIVEN(type, field) (offsetof(type, field) + 1)

typedef struct {
    const char *title; /* help section: "model", "numerics", ... */
    const cli_option *opts;
    size_t n;
} cli_group;

typedef struct {
    const cli_group *group;
    const char *only; /* comma-separated long names taken from the group; NULL: all */
} cli_use;

typedef struct cli_command {
    const char *name;        /* "simulate" */
    const char *summary;     /* one line for `delayswarm --help` */
    const char *usage;       /* after "usage: delayswarm NAME "; NULL: "[options]" */
    const char *description; /* paragraphs between the usage line and the options */
    const char *epilog;      /* after the options; NULL: the exit codes line */
    const cli_use *uses;
    size_t nuses;
    const char *args_role; /* positional arguments are input files of this role ("input file");
                              NULL: no positional arguments */
    /* The command's entry point: argv[0] is the command's name; returns an exit code (errors.h).
     * Every registered command sets it. */
    int (*run)(int argc, char **argv);
} cli_command;

/* What the shared groups fill. Defaults: cli_run_opts_default. */
typedef struct {
    ds_params p;           /* model (-N -a --mu ...), --dt, --window, --threads, --max-memory */
    ds_classify_params cp; /* --ring-fraction, --speed-tol, --alignment */
    double t_end;          /* --t-end; default 300 */
    const char *delays_path, *initial_path; /* --delays, --initial */
    const char *delay_law_file;             /* --delay-law empirical:file=PATH */
    const char *history_wave_file;          /* --history wave:FILE */
    const char *graph_file;                 /* --graph file:PATH */
    const char *output, *final_path, *plot; /* --output, --final, --plot */
    size_t every;                           /* --every; default 10 */
    int json, quiet, force; /* --json, -q --quiet, --force (replace existing outputs) */
    int n_given, window_given, max_memory_given, threads_given, delay_law_given;
    int mu_given, sigma_given; /* for a law other than the Gaussian: its mean and sd */
} cli_run_opts;

void cli_run_opts_default(cli_run_opts *r);

/* Model: -N --agents, -a --coupling, --mu, --sigma, --delay-min, --delay-max, --delays,
 * --allow-asymmetric, --initial, --box, --history, --seed, --delay-seed. */
extern const cli_group cli_group_model;
/* Integrator: --dt, --t-end. */
extern const cli_group cli_group_integrator;
/* Window and classification: --window, --ring-fraction, --speed-tol, --alignment. */
extern const cli_group cli_group_window;
/* Output: --output (.h5), --every, --final, --json, --plot, -q --quiet, --force. */
extern const cli_group cli_group_output;
/* Parallelism and limits: --threads, --max-memory. */
extern const cli_group cli_group_parallel;

/* What the figure group fills: --size single|double|WxH, --all-formats. */
typedef struct {
    const char *size; /* NULL: the figure's own default size */
    int all_formats;  /* 1: --plot FILE also writes FILE's other two formats beside it */
} cli_figure_opts;

/* Figure: --size, --all-formats. */
extern const cli_group cli_group_figure;

/* Journal figure sizes: the width of a single and of a double column, in inches; PNGs are drawn
 * at CLI_FIGURE_DPI, SVG and PDF in points (72 per inch). */
#define CLI_FIGURE_SINGLE_IN 3.4
#define CLI_FIGURE_DOUBLE_IN 7.0
#define CLI_FIGURE_DPI 300

/* The width and height (pixels for .png, points for .svg and .pdf) of a figure written to path
 * under --size: single or double (a column's width, height = width * aspect), or WxH pixels of
 * the PNG (64 to 16384 each; SVG and PDF get the same size at CLI_FIGURE_DPI in points). Without
 * --size, 0 x 0 (the figure's default). DS_EXIT_USAGE after a message naming --size for anything
 * else. */
int cli_figure_size(const cli_figure_opts *f, const char *path, double aspect, int *width,
                    int *height);
/* --size in inches: single or double give their column's width and *h_in 0 (the figure's own
 * aspect), WxH pixels W and H over CLI_FIGURE_DPI; without --size, 0 and 0. DS_EXIT_USAGE after
 * a message naming --size, as cli_figure_size. */
int cli_figure_inches(const cli_figure_opts *f, double *w_in, double *h_in);

/* Draws a figure to path at width x height (pixels for .png, points for .svg and .pdf; 0: the
 * figure's default). */
typedef ds_status (*cli_figure_draw)(const char *path, int width, int height, const void *ctx);

/* With --all-formats, the figure drawn to plot (.png, .svg or .pdf) again in the two other formats
 * beside it (the same name, its extension replaced: plot.png -> plot.svg, plot.pdf), each at the
 * size cli_figure_size gives for its format and aspect, so that all three have the same size on
 * paper; a negative aspect leaves the height to the figure (0) under single and double. Without
 * --all-formats, or plot NULL, 0 and nothing drawn. A sibling that exists without force:
 * DS_EXIT_USAGE naming --all-formats; a figure that cannot be drawn: DS_EXIT_RUNTIME naming its
 * file. On either, plot and the siblings this call drew are removed (all three or none; a sibling
 * that was there before is left). */
int cli_figure_siblings(const cli_figure_opts *f, const char *plot, double aspect, int force,
                        cli_figure_draw draw, const void *ctx);

/* cli_parse's result besides 0 and DS_EXIT_USAGE: --help was printed; exit 0. */
#define CLI_HELP_SHOWN (-1)

#define CLI_MAX_ENTRIES 128 /* options one command can take */

typedef struct {
    int nargs;   /* positional arguments (only with cmd->args_role) */
    char **args; /* into argv */
} cli_args;

/* The options given, each once, in the order of their first occurrence (cli_parse_given). */
typedef struct {
    const cli_option *opt[CLI_MAX_ENTRIES];
    size_t n;
} cli_given;

/* Parses argv (argv[0] is the command's name) into the bases (bases[i] for cmd->uses[i]), then
 * checks every given output: its extension, that it can be created, and that no two named files
 * collide (cli_check_paths: outputs against outputs and inputs, positional inputs included, and
 * every output's temporary NAME.tmp against all of them).
 * Returns 0, CLI_HELP_SHOWN after printing help on stdout, or DS_EXIT_USAGE after one line on
 * stderr. rest may be NULL when cmd->args_role is NULL. */
int cli_parse(const cli_command *cmd, void *const bases[], int argc, char **argv, cli_args *rest);
/* cli_parse that also records, in *given, which options were given in which order. */
int cli_parse_given(const cli_command *cmd, void *const bases[], int argc, char **argv,
                    cli_args *rest, cli_given *given);

/* The first option given on the command line (in command-line order) among the comma-separated
 * long names, or NULL: to refuse a group of options with another ("--sigma cannot be combined
 * with --from"). given as filled by cli_parse_given. */
const cli_option *cli_first_given(const cli_given *given, const char *names);

/* Frees every CLI_VALUES and CLI_STRINGS list of the command in the bases, sets it to NULL. */
void cli_release(const cli_command *cmd, void *const bases[]);

/* Parses one option's value into base, with every rule above; 0 or DS_EXIT_USAGE (message
 * printed, naming "--NAME"). What cli_parse does per option; for tests and replacements. */
int cli_parse_value(const cli_option *o, const char *text, void *base);

/* Writes the command's --help text (generated from its tables) to f. */
void cli_print_help(const cli_command *cmd, void *const bases[], FILE *f);

/* One option as --help shows it: its group's title, the option, the text after its help (the
 * extensions when the metavar does not name them, " (repeatable)") and its default ("" = none
 * shown; from .def or the base's value before parsing). */
typedef struct {
    const char *title;
    const cli_option *opt;
    const char *suffix;
    const char *def;
} cli_help_item;
typedef int (*cli_help_item_fn)(const cli_command *cmd, const cli_help_item *item, void *ctx);
/* What cli_print_help lists, item by item in help order (bases as for cli_parse; NULL: no
 * defaults but the .def texts), until fn returns nonzero; returns that value or 0. */
int cli_help_foreach(const cli_command *cmd, void *const bases[], cli_help_item_fn fn, void *ctx);
/* While set, cli_print_help calls fn instead of writing the text: the man page generator
 * (docgen.h) runs each command with --help, so the defaults are those the command sets before
 * parsing. NULL restores the text. */
typedef void (*cli_help_renderer)(const cli_command *cmd, void *const bases[], FILE *f);
void cli_set_help_renderer(cli_help_renderer fn);

/* The options a command takes, in help order, after `only` and replacements: calls fn for each
 * (with its group's title) until fn returns nonzero; returns that value or 0. --help is not in
 * the tables and not visited. */
typedef int (*cli_option_fn)(const cli_command *cmd, const char *group_title, const cli_option *opt,
                             void *ctx);
int cli_command_foreach(const cli_command *cmd, cli_option_fn fn, void *ctx);

/* The option that sets a ds_params field (ds_params_check_field's id): "--agents", "--dt", ...;
 * NULL for DS_PARAM_NONE / unknown ids. */
const char *cli_param_option(ds_param_id id);

/* The dashed NAME of every row of the registry (DS_PARAM_REGISTRY) as a member named by its
 * underscored form: CLI_PARAM(delay_min) is "delay-min". An address constant, so the option rows
 * and the --delay-law keys name their parameter through it in static tables (param_option.c):
 * a parameter's name is spelled once, in its registry row, and a name that is not a row's does
 * not compile. */
#define CLI_PARAM_MEMBER(tag, id, name, ...)                                                       \
    char DS__PARAM_IDENT name[sizeof DS__PARAM_DASHED name];
typedef struct {
    DS_PARAM_REGISTRY(CLI_PARAM_MEMBER)
} cli_param_words_t;
#undef CLI_PARAM_MEMBER
extern const cli_param_words_t cli_param_words;
#define CLI_PARAM(ident) (cli_param_words.ident)

/* A command's own name for a field ({DS_PARAM_T_END, "--t-step"}), in a list ended by
 * {DS_PARAM_NONE, NULL}. */
typedef struct {
    ds_param_id id;
    const char *option;
} cli_param_rename;

/* ds_params_check_run(p, t_end) with its message on one line naming the option of the failing
 * field (renamed by `rename`, may be NULL; otherwise cli_param_option); 0 or DS_EXIT_USAGE.
 * t_end < 0 checks the parameters only (ds_params_check_field). */
int cli_check_params(const ds_params *p, double t_end, const cli_param_rename *rename);
/* The classification thresholds checked by the library (ds_classify_params_check, the one check
 * of the CLI, Python and the sweep): 0, or the usage error naming the threshold's option. */
int cli_check_classify(const ds_classify_params *cp);

#endif /* DS_CLI_OPTIONS_H */
