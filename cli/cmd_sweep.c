/*
 * cmd_sweep.c - `delayswarm sweep`: the Monte Carlo experiment of Fig. 2 (parameter points times
 * delay realisations, on threads, across MPI ranks or in shards, resumable). The engine is the
 * library's (delayswarm_ensemble.h: the plan, the signature, the journal, the scheduling, the
 * outputs); this file declares the options (cli/options.h: the shared groups plus the sweep's
 * own), fills a ds_sweep_spec from them, checks the derived paths, reports progress and maps
 * statuses to exit codes and one-line messages. The MPI transport is in sweep_mpi.c; `merge` in
 * cmd_merge.c.
 *
 * The parse runs on every MPI rank (each needs the spec); only rank 0 speaks: the others' stdout
 * and stderr go to /dev/null before it.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delay_law.h"
#include "options.h"
#include "paths.h"
#include "run_simulation.h"
#include "mpi_run.h"
#include "sweep_mpi.h"
#include "errors.h"

#include <errno.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What the sweep's own groups fill; the shared groups fill r, copied into spec after parsing. */
typedef struct {
    cli_run_opts r;             /* --delay-min .. --box, --dt, --t-end, --window .., -q */
    double *N, *a, *mu, *sigma; /* the axes (owned), borrowed by spec */
    size_t nN, na, nmu, nsigma;
    ds_sweep_spec spec;     /* -R and --initial-mode go here directly */
    const char **axis_args; /* --axis NAME=VALUES, each occurrence */
    size_t naxis_args;
    ds_sweep_axis axes[64]; /* parsed from axis_args; values owned */
    char axis_names[64][64];
    size_t naxes;
    double *samples;        /* an empirical law's delays (owned) */
    ds_sweep_curve *curves; /* --continuation's, read before any run (owned), ncurves of them */
    size_t ncurves;
    const char *output, *csv, *points_csv, *ic_csv, *plot_dir, *continuation, *shard;
    cli_figure_opts fig;     /* --size of the --plot-dir figures */
    ds_figure_size fig_size; /* from fig; width_in 0: the figures' defaults */
    int threads, resume, force;
    uint64_t shard_k, shard_K;
} sweep_opts;

/* ---------------------------------------------------------------- the tables */

#define SW(field) offsetof(sweep_opts, field)

static const char *const initial_modes[] = {"fixed", "per-run", NULL}; /* per_run_initial 0, 1 */

/* --axis's help, with the accepted names from the library's parameter table (fill_axis_help;
 * the text before it is what a help printed without it shows). */
static char axis_help[1024] = "an extra axis over a model parameter (repeatable)";

/* The four axes: lists of the model group's options (the same names, letters and ranges), listed
 * in the model section instead of the group's scalars (sweep_uses takes the rest of the group).
 * The .def texts are also the values used when an axis is not given (default_axes). */
static const cli_option axis_opts[] = {
    {.name = "agents",
     .letter = 'N',
     .kind = CLI_VALUES,
     .range = CLI_R_AGENTS,
     .off = SW(N),
     .off2 = SW(nN),
     .metavar = "LIST",
     .def = "50",
     .help = "agents (whole numbers)"},
    {.name = "coupling",
     .letter = 'a',
     .kind = CLI_VALUES,
     .range = CLI_R_COUPLING,
     .off = SW(a),
     .off2 = SW(na),
     .metavar = "LIST",
     .def = "2",
     .help = "coupling a"},
    {.name = CLI_PARAM(mu),
     .kind = CLI_VALUES,
     .range = CLI_R_MU,
     .off = SW(mu),
     .off2 = SW(nmu),
     .metavar = "LIST",
     .def = "2",
     .help = "tau_0, location of the delay Gaussian"},
    {.name = CLI_PARAM(sigma),
     .kind = CLI_VALUES,
     .range = CLI_R_SIGMA,
     .off = SW(sigma),
     .off2 = SW(nsigma),
     .metavar = "LIST",
     .def = "0:0.5:100",
     .help = "tau_1, its scale"},
    {.name = "axis",
     .kind = CLI_STRINGS,
     .off = SW(axis_args),
     .off2 = SW(naxis_args),
     .metavar = "NAME=LIST",
     .help = axis_help},
    {.name = "realizations",
     .letter = 'R',
     .kind = CLI_U64,
     .range = CLI_GE(1),
     .off = SW(spec.realizations),
     .metavar = "R",
     .help = "delay realisations per point; realisation r uses\n"
             "delay seed DELAY_SEED + r at every point"},
    {.name = "ics",
     .kind = CLI_U64,
     .range = CLI_GE(1),
     .off = SW(spec.ics),
     .metavar = "K",
     .help = "initial conditions per point, seeds SEED .. SEED + K - 1,\n"
             "each paired with every realisation (basins of attraction)"},
    {.name = "initial-mode",
     .kind = CLI_CHOICE,
     .off = SW(spec.per_run_initial),
     .metavar = "M",
     .choices = initial_modes,
     .help = "fixed: one initial condition for all runs (the\n"
             "paper's); per-run: seed K + run index"},
};
static const cli_group axis_group = {"model", axis_opts, CLI_COUNT(axis_opts)};

static const cli_option file_opts[] = {
    {.name = "output",
     .kind = CLI_OUTPUT,
     .off = SW(output),
     .metavar = "FILE.h5",
     .ext = ".h5",
     .kept_by = "resume",
     .help = "results; the journal is FILE.h5.journal"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = SW(csv),
     .kept_by = "resume",
     .metavar = "FILE",
     .help = "one row per run"},
    /* Not a CLI_OUTPUT: its writability is found when it is written, after the runs (exit 1, the
     * journal kept for --resume; tests/cli_sweep.sh leaves a journal that way). Its collisions
     * are checked by check_sweep_paths. */
    {.name = "points-csv",
     .kind = CLI_STRING,
     .off = SW(points_csv),
     .metavar = "FILE",
     .help = "per-point aggregates"},
    {.name = "per-ic-csv",
     .kind = CLI_STRING,
     .off = SW(ic_csv),
     .metavar = "FILE",
     .help = "per initial condition and point without sigma: its own\n"
             "sigma_1/2 of P(ring | sigma) (docs/sweeps.md, Basins)"},
    {.name = "plot-dir",
     .kind = CLI_STRING,
     .off = SW(plot_dir),
     .metavar = "DIR",
     .help = "figures (PNG, SVG, PDF): Fig. 2a, 2b (2c with --ics) when only sigma\n"
             "varies; Fig. 2d (basins over a, sigma) or 2e (over N, sigma) when -a or\n"
             "-N varies beside it; without --size each at its journal column\n"
             "(2a, 2b, 2e single, 2c, 2d double)"},
    {.name = "continuation",
     .kind = CLI_INPUT,
     .off = SW(continuation),
     .metavar = "FILE.csv",
     .help = "curves (sigma,branch,mean_distance) dashed in Fig. 2a"},
};
static const cli_group file_group = {"output", file_opts, CLI_COUNT(file_opts)};

static const cli_option run_opts[] = {
    /* Not the shared --threads (threads inside one run): here runs at once (threads go inside
     * the runs only when fewer runs are left than threads); the same range. */
    {.name = "threads",
     .kind = CLI_INT,
     .range = CLI_R_THREADS,
     .off = SW(threads),
     .metavar = "K",
     .help = "runs in parallel (0 = all cores)"},
    {.name = "shard",
     .kind = CLI_STRING,
     .off = SW(shard),
     .metavar = "k/K",
     .def = "0/1",
     .help = "only runs with index % K == k (job arrays); see merge"},
    {.name = "resume",
     .kind = CLI_FLAG,
     .off = SW(resume),
     .help = "continue an interrupted sweep from its journal"},
    {.name = "force",
     .kind = CLI_FLAG,
     .off = SW(force),
     .help = "replace output files that exist (without it an existing output is refused)"},
};
static const cli_group run_group = {"running", run_opts, CLI_COUNT(run_opts)};

/* The model group's options that are not axes; not --delays, --allow-asymmetric, --initial (a
 * matrix or an initial state belongs to one N). */
#define MODEL_OPTS                                                                                 \
    "delay-min,delay-max,delay-law,asymmetric-draws,delay-draws,box,initial-velocity,history,"     \
    "alpha,beta,"                                                                                  \
    "repulsion,"                                                                                   \
    "repulsion-length,repulsion-delayed,graph,graph-seed,normalize,switch-rate,modulation,noise,"  \
    "noise-kind,noise-seed,signal-speed,signal-explicit,signal-range,seed,"                        \
    "delay-seed"

static const cli_use sweep_uses[] = {
    {&axis_group, NULL},           {&cli_group_model, MODEL_OPTS},
    {&cli_group_integrator, NULL}, {&cli_group_parallel, "max-memory,stencils"},
    {&cli_group_window, NULL},     {&file_group, NULL},
    {&cli_group_output, "quiet"},  {&run_group, NULL},
    {&cli_group_figure, "size"},
};
#define SWEEP_NUSES CLI_COUNT(sweep_uses)

const cli_command cli_cmd_sweep = {
    .name = "sweep",
    .summary = "Monte Carlo over parameters x delay realisations (Fig. 2)",
    .description =
        "Runs every combination of the parameter values, each with R delay realisations,\n"
        "and records per run <dr>, the state, COM speed, polarization, seeds and wall time.\n"
        "Values are a list x,y,... or a range A:B:n (n evenly spaced values, both ends).\n"
        "Defaults are the paper's Monte Carlo experiment (Fig. 2): 100 sigma in [0, 0.5] x\n"
        "100 realisations, N = 50, a = 2, mu = 2, one fixed initial condition.\n"
        "With a --delay-law other than gauss, --mu and --sigma are the law's mean and\n"
        "standard deviation (not given: the law's own). --axis NAME=LIST adds an axis over\n"
        "any numeric model parameter (outermost, in the order given), e.g.\n"
        "--axis repulsion=0,0.1,0.5 --axis alpha=0.5:2:4.",
    .epilog = "With MPI: mpirun -n K delayswarm sweep ... (rank 0 distributes runs and writes).\n"
              "Results do not depend on threads, ranks or shards (except the wall times).\n\n"
              "exit codes: 0 success, 1 run-time failure (I/O, interrupted), 2 bad usage or "
              "input",
    .uses = sweep_uses,
    .nuses = SWEEP_NUSES,
    .run = cmd_sweep,
};

/* ---------------------------------------------------------------- parsing */

static void bases_of(sweep_opts *o, void *bases[SWEEP_NUSES]) {
    for (size_t u = 0; u < SWEEP_NUSES; u++) {
        const cli_group *g = sweep_uses[u].group;
        int own = g == &axis_group || g == &file_group || g == &run_group;
        bases[u] = g == &cli_group_figure ? (void *)&o->fig : own ? (void *)o : (void *)&o->r;
    }
}

/* The shared groups' fields and the spec's: to_spec 0 shows the spec's defaults in r (and so in
 * --help), 1 copies what was parsed into the spec. The window only when given (the spec's
 * default is the last 20% of the run, resolved by the library). */
static void sync_spec(sweep_opts *o, int to_spec) {
    ds_sweep_spec *s = &o->spec;
    ds_params *p = &o->r.p;
    double *d[][2] = {{&p->delay.lower, &s->delay_min},
                      {&p->delay.upper, &s->delay_max},
                      {&p->box, &s->box},
                      {&p->dt, &s->dt},
                      {&o->r.t_end, &s->t_end}};
    uint64_t *u[][2] = {{&p->seed, &s->seed}, {&p->delay_seed, &s->delay_seed}};
    for (size_t k = 0; k < CLI_COUNT(d); k++)
        *d[k][to_spec] = *d[k][!to_spec];
    for (size_t k = 0; k < CLI_COUNT(u); k++)
        *u[k][to_spec] = *u[k][!to_spec];
    if (!to_spec) {
        o->r.cp = s->classify;
        return;
    }
    s->classify = o->r.cp;
    s->model = *p; /* the library takes from it what the spec does not set itself */
    if (o->r.window_given) {
        s->window_t1 = p->window_t1;
        s->window_t2 = p->window_t2;
    }
    if (o->r.max_memory_given)
        s->max_memory = p->max_memory;
}

/* k/K: two decimal numbers of digits only (no sign, no space: sscanf's %llu took "-1" and " 0"),
 * each within 64 bits (strtoull saturates silently otherwise). */
static int parse_shard(const char *text, sweep_opts *o) {
    unsigned long long v[2] = {0, 0};
    const char *c = text;
    for (int i = 0; i < 2; i++) {
        char *end = NULL;
        errno = 0;
        if (*c >= '0' && *c <= '9')
            v[i] = strtoull(c, &end, 10);
        if (!end || errno == ERANGE || *end != (i ? '\0' : '/'))
            return cli_usage_error("--shard", "expected k/K of whole numbers below 2^64, got '%s'",
                                   text);
        c = end + 1;
    }
    unsigned long long k = v[0], K = v[1];
    if (K < 1)
        return cli_usage_error("--shard", "expected k/K with K >= 1, got '%s'", text);
    if (k >= K)
        return cli_usage_error("--shard", "k must be below K (0-based), got %llu/%llu", k, K);
    o->shard_k = k;
    o->shard_K = K;
    return 0;
}

/* The axes not given take their .def (the paper's experiment), except mu and sigma of a law
 * other than the Gaussian: empty, the law's own mean and sd. spec borrows them. */
static int default_axes(sweep_opts *o) {
    double **v[4] = {&o->N, &o->a, &o->mu, &o->sigma};
    int gauss = o->spec.model.delay.kind == DS_DELAY_TRUNC_GAUSS;
    for (int k = 0; k < 4; k++)
        if (!*v[k] && (gauss || k < 2) && cli_parse_value(&axis_opts[k], axis_opts[k].def, o))
            return DS_EXIT_RUNTIME;
    o->spec.agents = o->N;
    o->spec.n_agents = o->nN;
    o->spec.coupling = o->a;
    o->spec.n_coupling = o->na;
    o->spec.mu = o->mu;
    o->spec.n_mu = o->nmu;
    o->spec.sigma = o->sigma;
    o->spec.n_sigma = o->nsigma;
    return 0;
}

/* --axis's help: what it takes and the names the library accepts (ds_sweep_axis_param), a
 * law's own parameters marked with their law. */
static void fill_axis_help(void) {
    static int done;
    const char *name;
    unsigned kinds;
    size_t used, line = 0;
    if (done)
        return;
    done = 1;
    snprintf(axis_help, sizeof axis_help,
             "an extra axis over a model parameter, LIST as -a's;\nNAME is one of:");
    used = strlen(axis_help);
    line = 15;
    for (size_t k = 0; (name = ds_sweep_axis_param(k, &kinds)) != NULL; k++) {
        char item[64], law[32] = "";
        for (int q = 0; kinds && q < DS_DELAY_KIND_COUNT; q++)
            if (kinds & (1u << q)) { /* the first law it belongs to names it */
                snprintf(law, sizeof law, " (%s)", ds_delay_kind_name((ds_delay_kind)q));
                break;
            }
        int w = snprintf(item, sizeof item, "%s%s%s", k ? "," : "", line ? " " : "", name);
        int wl = (int)strlen(law);
        if (w < 0 || used + (size_t)(w + wl) + 3 >= sizeof axis_help)
            break;
        if (line + (size_t)(w + wl) > 54) { /* wrap the help's column */
            snprintf(item, sizeof item, "%s%s", k ? ",\n" : "", name);
            w = (int)strlen(item);
            line = 0;
        }
        snprintf(axis_help + used, sizeof axis_help - used, "%s%s", item, law);
        used += (size_t)(w + wl);
        line += (size_t)(w + wl);
    }
}

typedef struct {
    double *v;
    size_t n;
} axis_list;

/* One --axis NAME=LIST: the name ('-' read as '_', as the options spell it) and its values,
 * read with -a's rules and, where the model group has an option of that name, its range. */
static int parse_axis(const char *arg, ds_sweep_axis *ax, char *name, size_t cap) {
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg || !eq[1])
        return cli_usage_error("--axis", "expected NAME=LIST (e.g. repulsion=0,0.1,0.5), got '%s'",
                               arg);
    snprintf(name, cap, "%.*s", (int)(eq - arg), arg);
    char opt_name[96];
    for (char *c = name; *c; c++)
        if (*c == '-')
            *c = '_';
    snprintf(opt_name, sizeof opt_name, "axis %.60s", name); /* messages: "--axis NAME: ..." */
    axis_list got = {NULL, 0};
    cli_option o = {.name = opt_name,
                    .kind = CLI_VALUES,
                    .off = offsetof(axis_list, v),
                    .off2 = offsetof(axis_list, n)};
    for (size_t q = 0; q < cli_group_model.n; q++) {
        const cli_option *m = &cli_group_model.opts[q];
        char under[64];
        snprintf(under, sizeof under, "%s", m->name);
        for (char *c = under; *c; c++)
            if (*c == '-')
                *c = '_';
        if (!strcmp(under, name) && m->kind == CLI_DOUBLE)
            o.range = m->range;
    }
    int rc = cli_parse_value(&o, eq + 1, &got); /* 2 for a bad value, 1 when out of memory */
    *ax = (ds_sweep_axis){name, got.v, got.n};  /* {name, NULL, 0} when refused */
    return rc;
}

/* Every --axis into o->axes (spec borrows them). */
static int parse_axes(sweep_opts *o) {
    if (o->naxis_args > CLI_COUNT(o->axes))
        return cli_usage_error("--axis", "at most %zu axes", CLI_COUNT(o->axes));
    for (size_t k = 0; k < o->naxis_args; k++) {
        int rc =
            parse_axis(o->axis_args[k], &o->axes[k], o->axis_names[k], sizeof o->axis_names[k]);
        if (rc)
            return rc;
        o->naxes = k + 1;
    }
    o->spec.axes = o->axes;
    o->spec.n_axes = o->naxes;
    return 0;
}

/* Parses the command line into o (defaults: the paper's experiment). 0, CLI_HELP_SHOWN, or an
 * exit code after the one-line message. */
static int parse_sweep(int argc, char **argv, sweep_opts *o) {
    void *bases[SWEEP_NUSES];
    memset(o, 0, sizeof *o);
    cli_run_opts_default(&o->r);
    o->spec = ds_sweep_spec_default();
    sync_spec(o, 0);
    o->output = "sweep.h5";
    o->shard_K = 1;
    bases_of(o, bases);
    fill_axis_help();
    int rc = cli_parse(&cli_cmd_sweep, bases, argc, argv, NULL);
    if (rc || (o->shard && (rc = parse_shard(o->shard, o)) != 0))
        return rc;
    /* --size: checked before the runs, for the PNG and the PDF of the widest figures (the
     * library takes each figure's own aspect for single and double). */
    int w, h;
    if ((rc = cli_figure_inches(&o->fig, &o->fig_size.width_in, &o->fig_size.height_in)) ||
        (rc = cli_figure_size(&o->fig, "fig.png", 650.0 / 1500.0, &w, &h)) ||
        (rc = cli_figure_size(&o->fig, "fig.pdf", 650.0 / 1500.0, &w, &h)))
        return rc;
    sync_spec(o, 1);
    if ((rc = cli_delay_law_load_max("--delay-law", &o->spec.model.delay, o->r.delay_law_file,
                                     &o->samples, o->r.quiet, o->spec.max_memory)) != 0 ||
        (rc = parse_axes(o)) != 0)
        return rc;
    return default_axes(o);
}

static void free_opts(sweep_opts *o) {
    void *bases[SWEEP_NUSES];
    bases_of(o, bases);
    cli_release(&cli_cmd_sweep, bases);
    for (size_t k = 0; k < o->naxes; k++)
        free((void *)o->axes[k].values);
    free(o->samples);
    free(o->curves);
}

/* The option that sets a sweep parameter: THE map of ds_sweep_param ids to options. */
static const char *option_of(ds_sweep_param p, const sweep_opts *o) {
    static const char *const names[DS_SWEEP_P_COUNT] = {
        [DS_SWEEP_P_AGENTS] = "--agents",
        [DS_SWEEP_P_COUPLING] = "--coupling",
        [DS_SWEEP_P_MU] = "--mu",
        [DS_SWEEP_P_SIGMA] = "--sigma",
        [DS_SWEEP_P_REALIZATIONS] = "--realizations",
        [DS_SWEEP_P_DT] = "--dt",
        [DS_SWEEP_P_T_END] = "--t-end",
        [DS_SWEEP_P_WINDOW_T1] = "--window",
        [DS_SWEEP_P_WINDOW_T2] = "--window",
        [DS_SWEEP_P_BOX] = "--box",
        [DS_SWEEP_P_DELAY_MIN] = "--delay-min",
        [DS_SWEEP_P_DELAY_MAX] = "--delay-max",
        [DS_SWEEP_P_SEED] = "--seed",
        [DS_SWEEP_P_DELAY_SEED] = "--delay-seed",
        [DS_SWEEP_P_INITIAL_MODE] = "--initial-mode",
        [DS_SWEEP_P_RING_FRACTION] = "--ring-fraction",
        [DS_SWEEP_P_SPEED_TOL] = "--speed-tol",
        [DS_SWEEP_P_ALIGNMENT] = "--alignment",
        [DS_SWEEP_P_ICS] = "--ics",
    };
    if (p == DS_SWEEP_P_MAX_MEMORY) /* as simulate: the agents, unless a limit was given */
        return o->r.max_memory_given ? "--max-memory" : "--agents";
    return (int)p >= 0 && p < DS_SWEEP_P_COUNT ? names[p] : NULL;
}

/* cli_parse checked the named files and their temporaries; here every file this sweep reads or
 * writes, the derived ones (the journal and its temporary), --points-csv and the --plot-dir
 * directory included, must be distinct, and --continuation is read (before any run: issue 30). */
static int check_sweep_paths(sweep_opts *o) {
    enum { NP = 12 };
    const char *opt[NP] = {"--csv",        "--csv",        "--points-csv", "--points-csv",
                           "--per-ic-csv", "--per-ic-csv", "--output",     "--output",
                           "--output",     "--output",     "--plot-dir",   "--continuation"};
    const char *base[NP] = {o->csv,    o->csv,    o->points_csv, o->points_csv,
                            o->ic_csv, o->ic_csv, o->output,     o->output,
                            o->output, o->output, o->plot_dir,   o->continuation};
    const char *suffix[NP] = {"", ".tmp", "",         ".tmp",         "", ".tmp",
                              "", ".tmp", ".journal", ".journal.tmp", "", ""};
    cli_path paths[NP];
    char *names[NP] = {NULL};
    int rc = 0;
    for (size_t k = 0; k < NP && !rc; k++) {
        size_t len = base[k] ? strlen(base[k]) + 16 : 0;
        if (len && !(names[k] = malloc(len)))
            rc = cli_runtime_error("out of memory");
        else if (len)
            snprintf(names[k], len, "%s%s", base[k], suffix[k]);
        paths[k] = (cli_path){opt[k], names[k], k == NP - 1};
    }
    if (!rc)
        rc = cli_check_paths(paths, NP);
    /* The overwrite rule of cli_parse for the two CSVs it does not see (--force; --resume: the
     * sweep's own outputs). */
    struct stat sb;
    for (size_t k = 2; !rc && !o->force && !o->resume && k < 6; k += 2)
        if (base[k] && stat(base[k], &sb) == 0 && S_ISREG(sb.st_mode))
            rc = cli_usage_error(opt[k], "'%s' exists; pass --force to overwrite it", base[k]);
    for (size_t k = 0; k < NP; k++)
        free(names[k]);
    char msg[600];
    if (!rc && o->continuation &&
        ds_sweep_curves_read(o->continuation, &o->curves, &o->ncurves, msg, sizeof msg) != DS_OK)
        rc = cli_usage_error("--continuation", "%s", msg);
    return rc;
}

/* ---------------------------------------------------------------- running */

typedef struct {
    cli_progress pr;
    uint64_t before; /* runs done before this call (resumed) */
} progress_ctx;

static int on_interrupted(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

static void on_progress(void *ctx, uint64_t done, uint64_t total) {
    progress_ctx *p = ctx;
    cli_progress_runs(&p->pr, done, total, p->before);
}

static int run_status(ds_status st, const ds_sweep *sw, const sweep_opts *o, uint64_t before,
                      uint64_t todo) {
    if (st == DS_OK)
        return 0;
    if (st == DS_ERR_STATE)
        return cli_runtime_error("interrupted after %" PRIu64 " of %" PRIu64 " runs; finished "
                                 "runs are kept in '%s.journal': continue with --resume",
                                 ds_sweep_done(sw), before + todo, o->output);
    if (st == DS_ERR_IO)
        return cli_runtime_error("cannot append to the journal '%s.journal': %s", o->output,
                                 ds_strerror(st));
    return cli_runtime_error("a run failed: %s", cli_strerror(st));
}

/* Rank 0: the shard's remaining runs, on threads (one process) or handed to the other ranks. */
static int run_all(ds_sweep *sw, const sweep_opts *o, int size) {
    progress_ctx p = {.before = ds_sweep_done(sw)};
    uint64_t todo = ds_sweep_remaining(sw);
    ds_sweep_exec ex = {o->threads, on_interrupted, on_progress, &p};
    cli_progress_begin(&p.pr, "sweep", o->r.quiet);
    ds_status st = size > 1 ? sweep_mpi_master(sw, size, on_interrupted, on_progress, &p)
                            : ds_sweep_run(sw, &ex);
    cli_progress_end(&p.pr);
    return run_status(st, sw, o, p.before, todo);
}

/* The results and the CSVs; *nd gets how many of them were written (their names in done). */
static int write_files(ds_sweep *sw, const sweep_opts *o, const char **done, size_t *nd) {
    ds_status (*const write[4])(const ds_sweep *,
                                const char *) = {ds_sweep_write_results, ds_sweep_write_runs_csv,
                                                 ds_sweep_write_points_csv, ds_sweep_write_ic_csv};
    const char *path[4] = {o->output, o->csv, o->points_csv, o->ic_csv};
    const char *opt[4] = {"--output", "--csv", "--points-csv", "--per-ic-csv"};
    for (size_t k = 0; k < 4; k++) {
        ds_status st = path[k] ? write[k](sw, path[k]) : DS_OK;
        if (st != DS_OK)
            return cli_runtime_error("%s: cannot write '%s': %s", opt[k], path[k], ds_strerror(st));
        if (path[k])
            done[(*nd)++] = path[k];
    }
    return 0;
}

static int draw_figures(ds_sweep *sw, const sweep_opts *o) {
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    if (o->plot_dir && ds_sweep_figures_of(s) == DS_FIGURES_NONE) {
        fprintf(stderr, "delayswarm: --plot-dir: the figures need sigma as the only varied "
                        "parameter (Fig. 2a-c), or beside it one of -a (Fig. 2d) or -N (Fig. 2e), "
                        "without --axis; no figures drawn\n");
    } else if (o->plot_dir) {
        ds_status st =
            ds_sweep_draw_figures_sized(sw, o->plot_dir, o->curves, o->ncurves,
                                        o->fig_size.width_in > 0.0 ? &o->fig_size : NULL);
        if (st != DS_OK)
            return cli_runtime_error("--plot-dir: cannot draw in '%s': %s", o->plot_dir,
                                     ds_strerror(st));
    }
    return 0;
}

/* The results, the CSVs, the figures, then the journal goes; all or none (issue 30): on a failure
 * the files written go, the journal stays, and --resume writes them all again. */
static int write_outputs(ds_sweep *sw, const sweep_opts *o) {
    const char *done[4];
    size_t nd = 0;
    int rc = write_files(sw, o, done, &nd);
    if (!rc)
        rc = draw_figures(sw, o);
    ds_status st = DS_OK;
    if (!rc && (st = ds_sweep_finish(sw)) != DS_OK)
        rc = cli_runtime_error("--output: cannot remove the journal of '%s': %s", o->output,
                               ds_strerror(st));
    size_t len = strlen(o->output) + 9;
    char *journal = rc ? malloc(len) : NULL;
    if (journal)
        snprintf(journal, len, "%s.journal", o->output);
    /* Without the journal (or its name), the written files are all there is: they stay. */
    for (size_t k = 0; journal && access(journal, F_OK) == 0 && k < nd; k++)
        (void)unlink(done[k]);
    free(journal);
    return rc;
}

/* The closing line: the runs and, for a dozen points or fewer, P(ring) and <dr> per sigma. */
static void report(const ds_sweep *sw, const sweep_opts *o) {
    ds_point_summary *ps = NULL;
    size_t np = 0;
    if (o->r.quiet || ds_sweep_summaries(sw, &ps, &np) != DS_OK)
        return;
    fprintf(stderr, "sweep: %" PRIu64 " runs in %s", ds_sweep_done(sw), o->output);
    if (np <= 12)
        for (size_t q = 0; q < np; q++)
            fprintf(stderr, "%s sigma=%.4g P(ring)=%.3f [%.3f, %.3f] <dr>=%.4f", q ? ";" : ":",
                    ps[q].sigma, ps[q].p_ring, ps[q].p_ring_lo, ps[q].p_ring_hi, ps[q].md_mean);
    fputc('\n', stderr);
    free(ps);
}

/* The sweep from options to a ready ds_sweep (checked, shard set); 0 or an exit code. */
static int make_sweep(const sweep_opts *o, ds_sweep **sw) {
    ds_sweep_error err;
    ds_status st = ds_sweep_create_ex(&o->spec, sw, &err);
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("out of memory for the sweep's runs");
    if (st != DS_OK && err.field == DS_SWEEP_P_AXIS) /* the message starts with the name */
        return cli_usage_error("--axis", "%s", err.msg);
    if (st != DS_OK && err.field == DS_SWEEP_P_MODEL) {
        const char *opt = cli_param_option(err.model);
        return cli_usage_error(opt ? opt : "--delay-law", "%s", err.msg);
    }
    if (st != DS_OK)
        return cli_usage_error(option_of(err.field, o), "%s", err.msg);
    if (ds_sweep_set_shard(*sw, o->shard_k, o->shard_K) != DS_OK)
        return cli_usage_error("--shard", "invalid shard");
    return 0;
}

static int open_output(ds_sweep *sw, const sweep_opts *o) {
    char msg[1200];
    unsigned flags = (o->resume ? DS_SWEEP_RESUME : 0u) | (o->force ? DS_SWEEP_FORCE : 0u);
    ds_status st = ds_sweep_open(sw, o->output, flags, msg, sizeof msg);
    if (st == DS_OK)
        return 0;
    if (st == DS_ERR_INVALID || st == DS_ERR_FORMAT || st == DS_ERR_TOO_BIG) /* TOO_BIG: journal */
        return cli_usage_error(o->resume ? "--resume" : "--output", "%s", msg);
    return cli_runtime_error("--output: %s", msg);
}

int cmd_sweep(int argc, char **argv) {
    sweep_opts o;
    ds_sweep *sw = NULL;
    int rank = 0, size = 1, rc;
    cli_mpi_begin(&argc, &argv, &rank, &size);
    cli_mpi_silence(rank);
    rc = parse_sweep(argc, argv, &o);
    if (rc || (rc = make_sweep(&o, &sw)) != 0 || (rc = check_sweep_paths(&o)) != 0)
        goto cleanup;
    if (rank != 0)
        o.r.quiet = 1;
    cli_catch_signals();
    if (size > 1 && rank != 0) {
        sweep_mpi_worker(sw);
        goto cleanup;
    }
    if ((rc = open_output(sw, &o)) != 0) {
        sweep_mpi_release(size);
        goto cleanup;
    }
    rc = run_all(sw, &o, size);
    if (!rc && !(rc = write_outputs(sw, &o)))
        report(sw, &o);
cleanup:
    ds_sweep_free(sw);
    free_opts(&o);
    cli_mpi_end();
    return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
}
