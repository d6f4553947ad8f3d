/*
 * cmd_sweep.c - `delayswarm sweep`: the Monte Carlo experiment of Fig. 2 (parameter points times
 * delay realisations, on threads, across MPI ranks or in shards, resumable). The engine is the
 * library's (delayswarm_ensemble.h: the plan, the signature, the journal, the scheduling, the
 * outputs); this file parses the options into a ds_sweep_spec, checks the paths, reports
 * progress and maps statuses to exit codes and one-line messages. The MPI transport is in
 * sweep_mpi.c; `merge` in cmd_merge.c. About a fifth of the file is the help text and the getopt
 * table, which the declarative option tables (cli/options.h) are to replace.
 */
#include "commands.h"
#include "paths.h"
#include "runio.h"
#include "sweep_mpi.h"
#include "util.h"

#include <fcntl.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    double *N, *a, *mu, *sigma; /* the axes (owned), borrowed by spec */
    ds_sweep_spec spec;
    const char *output, *csv, *points_csv, *plot_dir, *continuation;
    int threads, resume, force, quiet, max_memory_given;
    uint64_t shard_k, shard_K;
} sweep_opts;

static void sweep_help(FILE *f) {
    fprintf(f,
            "usage: delayswarm sweep [options]\n\n"
            "Runs every combination of the parameter values, each with R delay realisations,\n"
            "and records per run <dr>, the state, COM speed, polarization, seeds and wall time.\n"
            "Values are a list x,y,... or a range A:B:n (n evenly spaced values, both ends).\n"
            "Defaults are the paper's Monte Carlo experiment (Fig. 2): 100 sigma in [0, 0.5] x\n"
            "100 realisations, N = 50, a = 2, mu = 2, one fixed initial condition.\n\n"
            "  -N, --agents LIST      (default 50)\n"
            "  -a, --coupling LIST    (default 2)\n"
            "      --mu LIST          tau_0 (default 2)\n"
            "      --sigma LIST       tau_1 (default 0:0.5:100)\n"
            "      --delay-min T, --delay-max T   truncation (default 0, inf)\n"
            "  -R, --realizations R   delay realisations per point (default 100); realisation r\n"
            "                         uses delay seed DELAY_SEED + r at every point\n"
            "      --seed K           initial-condition seed (default 1)\n"
            "      --delay-seed K     first delay seed (default 1)\n"
            "      --initial-mode M   fixed (one initial condition for all runs, the paper's;\n"
            "                         default) or per-run (seed K + run index)\n"
            "      --box L, --dt H, --t-end T   as for simulate (defaults 1, 0.01, 300)\n"
            "      --window T1:T2     averaging window (default: last 20%% of the run)\n"
            "      --ring-fraction F, --speed-tol V, --alignment X   classification\n"
            "      --output FILE.h5   results (default sweep.h5); journal FILE.h5.journal\n"
            "      --csv FILE         one row per run;  --points-csv FILE  per-point aggregates\n"
            "      --plot-dir DIR     Fig. 2a and 2b (PNG and PDF) when only sigma varies\n"
            "      --continuation FILE.csv  curves (sigma,branch,mean_distance) dashed in Fig. 2a\n"
            "      --threads K        runs in parallel (default: all cores)\n"
            "      --max-memory GB    refuse points whose runs are estimated above this\n"
            "                         (default: physical memory), before anything runs\n"
            "      --shard k/K        only runs with index %% K == k (job arrays); see merge\n"
            "      --resume           continue an interrupted sweep from its journal\n"
            "      --force            overwrite an existing results file\n"
            "  -q, --quiet            no progress\n\n"
            "With MPI: mpirun -n K delayswarm sweep ... (rank 0 distributes runs and writes).\n"
            "Results do not depend on threads, ranks or shards (except the wall times).\n");
}

/* ---------------------------------------------------------------- options */

enum {
    O_MU = 256,
    O_SIGMA,
    O_DMIN,
    O_DMAX,
    O_SEED,
    O_DSEED,
    O_IMODE,
    O_BOX,
    O_DT,
    O_TEND,
    O_WINDOW,
    O_RINGF,
    O_STOL,
    O_ALIGN,
    O_OUTPUT,
    O_CSV,
    O_PCSV,
    O_PLOTDIR,
    O_CONT,
    O_THREADS,
    O_SHARD,
    O_RESUME,
    O_FORCE,
    O_MAXMEM
};

static const struct option sweep_longopts[] = {
    {"agents", required_argument, NULL, 'N'},
    {"coupling", required_argument, NULL, 'a'},
    {"mu", required_argument, NULL, O_MU},
    {"sigma", required_argument, NULL, O_SIGMA},
    {"delay-min", required_argument, NULL, O_DMIN},
    {"delay-max", required_argument, NULL, O_DMAX},
    {"realizations", required_argument, NULL, 'R'},
    {"seed", required_argument, NULL, O_SEED},
    {"delay-seed", required_argument, NULL, O_DSEED},
    {"initial-mode", required_argument, NULL, O_IMODE},
    {"box", required_argument, NULL, O_BOX},
    {"dt", required_argument, NULL, O_DT},
    {"t-end", required_argument, NULL, O_TEND},
    {"window", required_argument, NULL, O_WINDOW},
    {"ring-fraction", required_argument, NULL, O_RINGF},
    {"speed-tol", required_argument, NULL, O_STOL},
    {"alignment", required_argument, NULL, O_ALIGN},
    {"output", required_argument, NULL, O_OUTPUT},
    {"csv", required_argument, NULL, O_CSV},
    {"points-csv", required_argument, NULL, O_PCSV},
    {"plot-dir", required_argument, NULL, O_PLOTDIR},
    {"continuation", required_argument, NULL, O_CONT},
    {"threads", required_argument, NULL, O_THREADS},
    {"shard", required_argument, NULL, O_SHARD},
    {"resume", no_argument, NULL, O_RESUME},
    {"force", no_argument, NULL, O_FORCE},
    {"max-memory", required_argument, NULL, O_MAXMEM},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

static int check_values(const char *opt, const double *v, size_t n, double min, int integer) {
    for (size_t q = 0; q < n; q++) {
        if (v[q] < min)
            return cli_usage_error(opt, "value %g is below %g", v[q], min);
        if (integer && v[q] != floor(v[q]))
            return cli_usage_error(opt, "value %g is not a whole number", v[q]);
    }
    return 0;
}

static int parse_shard(const char *text, sweep_opts *o) {
    unsigned long long k, K;
    char extra;
    if (sscanf(text, "%llu/%llu%c", &k, &K, &extra) != 2 || K < 1)
        return cli_usage_error("--shard", "expected k/K with K >= 1, got '%s'", text);
    if (k >= K)
        return cli_usage_error("--shard", "k must be below K (0-based), got %llu/%llu", k, K);
    o->shard_k = k;
    o->shard_K = K;
    return 0;
}

static int parse_max_memory(const char *text, sweep_opts *o) {
    double gb;
    if (cli_parse_double("--max-memory", text, 0, &gb))
        return DS_EXIT_USAGE;
    if (!(gb * 1073741824.0 >= 1.0) || gb * 1073741824.0 >= (double)SIZE_MAX)
        return cli_usage_error("--max-memory", "must be at least one byte and finite (GB), got %s",
                               text);
    o->spec.max_memory = (size_t)(gb * 1073741824.0);
    o->max_memory_given = 1;
    return 0;
}

/* The axes not given: the paper's experiment (N = 50, a = 2, mu = 2, 100 sigma in [0, 0.5]). */
static int default_axes(sweep_opts *o) {
    const char *dflt[4] = {"50", "2", "2", "0:0.5:100"};
    const char *name[4] = {"--agents", "--coupling", "--mu", "--sigma"};
    double **v[4] = {&o->N, &o->a, &o->mu, &o->sigma};
    size_t *n[4] = {&o->spec.n_agents, &o->spec.n_coupling, &o->spec.n_mu, &o->spec.n_sigma};
    for (int k = 0; k < 4; k++)
        if (!*v[k] && cli_parse_values(name[k], dflt[k], v[k], n[k]))
            return DS_EXIT_RUNTIME;
    o->spec.agents = o->N;
    o->spec.coupling = o->a;
    o->spec.mu = o->mu;
    o->spec.sigma = o->sigma;
    return 0;
}

/* One option (getopt's c with optarg); 0 or an exit code. */
static int parse_one(int c, const char *arg, sweep_opts *o) {
    ds_sweep_spec *s = &o->spec;
    size_t R;
    switch (c) {
    case 'N':
        free(o->N);
        o->N = NULL;
        return cli_parse_values("--agents", arg, &o->N, &s->n_agents) ||
               check_values("--agents", o->N, s->n_agents, 2, 1);
    case 'a':
        free(o->a);
        o->a = NULL;
        return cli_parse_values("--coupling", arg, &o->a, &s->n_coupling) ||
               check_values("--coupling", o->a, s->n_coupling, 0, 0);
    case O_MU:
        free(o->mu);
        o->mu = NULL;
        return cli_parse_values("--mu", arg, &o->mu, &s->n_mu);
    case O_SIGMA:
        free(o->sigma);
        o->sigma = NULL;
        return cli_parse_values("--sigma", arg, &o->sigma, &s->n_sigma) ||
               check_values("--sigma", o->sigma, s->n_sigma, 0, 0);
    case O_DMIN:
        return cli_parse_double("--delay-min", arg, 0, &s->delay_min);
    case O_DMAX:
        return cli_parse_double("--delay-max", arg, 1, &s->delay_max);
    case 'R':
        if (cli_parse_size("--realizations", arg, 1, &R))
            return DS_EXIT_USAGE;
        s->realizations = R;
        return 0;
    case O_SEED:
        return cli_parse_u64("--seed", arg, &s->seed);
    case O_DSEED:
        return cli_parse_u64("--delay-seed", arg, &s->delay_seed);
    case O_IMODE:
        if (strcmp(arg, "fixed") && strcmp(arg, "per-run"))
            return cli_usage_error("--initial-mode", "expected fixed or per-run, got '%s'", arg);
        s->per_run_initial = !strcmp(arg, "per-run");
        return 0;
    case O_BOX:
        return cli_parse_double("--box", arg, 0, &s->box);
    case O_DT:
        return cli_parse_double("--dt", arg, 0, &s->dt);
    case O_TEND:
        return cli_parse_double("--t-end", arg, 0, &s->t_end);
    case O_WINDOW:
        if (cli_parse_pair("--window", arg, &s->window_t1, &s->window_t2))
            return DS_EXIT_USAGE;
        if (s->window_t1 < 0.0)
            return cli_usage_error("--window", "T1 must be >= 0, got %g", s->window_t1);
        return 0;
    case O_RINGF:
        return cli_parse_double("--ring-fraction", arg, 0, &s->classify.ring_fraction);
    case O_STOL:
        return cli_parse_double("--speed-tol", arg, 0, &s->classify.speed_tol);
    case O_ALIGN:
        return cli_parse_double("--alignment", arg, 0, &s->classify.alignment);
    case O_THREADS:
        return cli_parse_int("--threads", arg, 0, 1024, &o->threads);
    case O_SHARD:
        return parse_shard(arg, o);
    case O_MAXMEM:
        return parse_max_memory(arg, o);
    }
    return -1; /* not a value option */
}

/* Parses the command line into o (defaults: the paper's experiment). 0, or an exit code after
 * the one-line message; *help set for --help. */
static int parse_sweep(int argc, char **argv, sweep_opts *o, int *help) {
    memset(o, 0, sizeof *o);
    *help = 0;
    o->spec = ds_sweep_spec_default();
    o->output = "sweep.h5";
    o->shard_K = 1;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":N:a:R:qh", sweep_longopts, NULL)) != -1) {
        int e = parse_one(c, optarg, o);
        if (e > 0)
            return DS_EXIT_USAGE;
        if (e == 0)
            continue;
        switch (c) {
        case O_OUTPUT:
            o->output = optarg;
            break;
        case O_CSV:
            o->csv = optarg;
            break;
        case O_PCSV:
            o->points_csv = optarg;
            break;
        case O_PLOTDIR:
            o->plot_dir = optarg;
            break;
        case O_CONT:
            o->continuation = optarg;
            break;
        case O_RESUME:
            o->resume = 1;
            break;
        case O_FORCE:
            o->force = 1;
            break;
        case 'q':
            o->quiet = 1;
            break;
        case 'h':
            *help = 1;
            return 0;
        default:
            return cli_getopt_error(argv, c, "sweep");
        }
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    if (!cli_has_ext(o->output, ".h5"))
        return cli_usage_error("--output", "'%s': the results file must end in .h5", o->output);
    return default_axes(o);
}

static void free_opts(sweep_opts *o) {
    free(o->N);
    free(o->a);
    free(o->mu);
    free(o->sigma);
}

/* The option that sets a sweep parameter. */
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
    };
    if (p == DS_SWEEP_P_MAX_MEMORY) /* as simulate: the agents, unless a limit was given */
        return o->max_memory_given ? "--max-memory" : "--agents";
    return (int)p >= 0 && p < DS_SWEEP_P_COUNT ? names[p] : NULL;
}

/* Every file this sweep reads or writes, derived ones included, must be distinct. */
static int check_sweep_paths(const sweep_opts *o) {
    char *d[5] = {NULL, NULL, NULL, NULL, NULL};
    const char *suffix[5] = {".tmp", ".journal", ".journal.tmp", ".tmp", ".tmp"};
    const char *base[5] = {o->output, o->output, o->output, o->csv, o->points_csv};
    int rc = 0;
    for (int k = 0; k < 5; k++) {
        if (!base[k])
            continue;
        if (!(d[k] = malloc(strlen(base[k]) + 16))) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        sprintf(d[k], "%s%s", base[k], suffix[k]);
    }
    const cli_path paths[] = {
        {"--csv", o->csv, 0},
        {"--csv", d[3], 0},
        {"--points-csv", o->points_csv, 0},
        {"--points-csv", d[4], 0},
        {"--output", o->output, 0},
        {"--output", d[0], 0},
        {"--output", d[1], 0},
        {"--output", d[2], 0},
        {"--continuation", o->continuation, 1},
    };
    rc = cli_check_paths(paths, sizeof paths / sizeof paths[0]);
cleanup:
    for (int k = 0; k < 5; k++)
        free(d[k]);
    return rc;
}

/* ---------------------------------------------------------------- running */

typedef struct {
    cli_progress pr;
    int quiet;
    uint64_t before; /* runs done before this call (resumed) */
    double t0;
} progress_ctx;

static int on_interrupted(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

/* A bar on a terminal; otherwise a line every 100 runs and at the end. */
static void on_progress(void *ctx, uint64_t done, uint64_t total) {
    progress_ctx *p = ctx;
    double el = cli_wall_time() - p->t0;
    if (!p->quiet && !p->pr.tty && (done % 100 == 0 || done == total))
        fprintf(stderr,
                "sweep: %" PRIu64 "/%" PRIu64 " runs (%" PRIu64 " resumed), %.1f runs/s, "
                "%.0fs left\n",
                done + p->before, total + p->before, p->before, (double)done / el,
                (double)(total - done) * el / (double)done);
    else
        cli_progress_items(&p->pr, (size_t)done, (size_t)total, "runs");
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
    return cli_runtime_error("a run could not be set up: %s", ds_strerror(st));
}

static int run_local(ds_sweep *sw, const sweep_opts *o) {
    progress_ctx p = {.quiet = o->quiet, .before = ds_sweep_done(sw), .t0 = cli_wall_time()};
    uint64_t todo = ds_sweep_remaining(sw);
    cli_progress_begin(&p.pr, "sweep", o->quiet);
    ds_sweep_exec ex = {o->threads, on_interrupted, on_progress, &p};
    ds_status st = ds_sweep_run(sw, &ex);
    cli_progress_end(&p.pr);
    return run_status(st, sw, o, p.before, todo);
}

/* The results, the CSVs, the figures; then the journal goes. */
static int write_outputs(ds_sweep *sw, const sweep_opts *o) {
    ds_status st;
    if ((st = ds_sweep_write_results(sw, o->output)) != DS_OK)
        return cli_runtime_error("--output: cannot write '%s': %s", o->output, ds_strerror(st));
    if (o->csv && (st = ds_sweep_write_runs_csv(sw, o->csv)) != DS_OK)
        return cli_runtime_error("--csv: cannot write '%s': %s", o->csv, ds_strerror(st));
    if (o->points_csv && (st = ds_sweep_write_points_csv(sw, o->points_csv)) != DS_OK)
        return cli_runtime_error("--points-csv: cannot write '%s': %s", o->points_csv,
                                 ds_strerror(st));
    const ds_sweep_spec *s = ds_sweep_get_spec(sw);
    if (o->plot_dir && s->n_agents * s->n_coupling * s->n_mu > 1) {
        fprintf(stderr, "delayswarm: --plot-dir: Fig. 2 needs sigma as the only varied "
                        "parameter; no figures drawn\n");
    } else if (o->plot_dir) {
        ds_sweep_curve *curves = NULL;
        size_t nc = 0;
        char msg[600];
        if (o->continuation &&
            (st = ds_sweep_curves_read(o->continuation, &curves, &nc, msg, sizeof msg)) != DS_OK)
            return cli_usage_error("--continuation", "%s", msg);
        st = ds_sweep_draw_figures(sw, o->plot_dir, curves, nc);
        free(curves);
        if (st != DS_OK)
            return cli_runtime_error("--plot-dir: cannot draw in '%s': %s", o->plot_dir,
                                     ds_strerror(st));
    }
    if ((st = ds_sweep_finish(sw)) != DS_OK)
        return cli_runtime_error("--output: cannot remove the journal of '%s': %s", o->output,
                                 ds_strerror(st));
    return 0;
}

/* The closing line: the runs and, for a dozen points or fewer, P(ring) and <dr> per sigma. */
static void report(const ds_sweep *sw, const sweep_opts *o) {
    ds_point_summary *ps = NULL;
    size_t np = 0;
    if (o->quiet || ds_sweep_summaries(sw, &ps, &np) != DS_OK)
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
    ds_sweep_param field = DS_SWEEP_P_NONE;
    char msg[600];
    ds_status st = ds_sweep_create(&o->spec, sw, &field, msg, sizeof msg);
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("out of memory for the sweep's runs");
    if (st != DS_OK)
        return cli_usage_error(option_of(field, o), "%s", msg);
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
    if (st == DS_ERR_INVALID || st == DS_ERR_FORMAT)
        return cli_usage_error(o->resume ? "--resume" : "--output", "%s", msg);
    return cli_runtime_error("--output: %s", msg);
}

int cmd_sweep(int argc, char **argv) {
    sweep_opts o;
    ds_sweep *sw = NULL;
    int help = 0, rank = 0, size = 1, rc;
    sweep_mpi_begin(&argc, &argv, &rank, &size);
    if (rank != 0) { /* only rank 0 speaks */
        int nul = open("/dev/null", O_WRONLY);
        if (nul >= 0) {
            dup2(nul, STDERR_FILENO);
            close(nul);
        }
    }
    rc = parse_sweep(argc, argv, &o, &help);
    if (help && !rc && rank == 0)
        sweep_help(stdout);
    if (help || rc || (rc = make_sweep(&o, &sw)) != 0 || (rc = check_sweep_paths(&o)) != 0)
        goto cleanup;
    if (rank != 0)
        o.quiet = 1;
    cli_catch_signals();
    if (size > 1 && rank != 0) {
        sweep_mpi_worker(sw);
        goto cleanup;
    }
    if ((rc = open_output(sw, &o)) != 0) {
        sweep_mpi_release(size);
        goto cleanup;
    }
    if (size > 1) {
        progress_ctx p = {.quiet = o.quiet, .before = ds_sweep_done(sw), .t0 = cli_wall_time()};
        uint64_t todo = ds_sweep_remaining(sw);
        cli_progress_begin(&p.pr, "sweep", o.quiet);
        ds_status st = sweep_mpi_master(sw, size, on_interrupted, on_progress, &p);
        cli_progress_end(&p.pr);
        rc = run_status(st, sw, &o, p.before, todo);
    } else {
        rc = run_local(sw, &o);
    }
    if (!rc && !(rc = write_outputs(sw, &o)))
        report(sw, &o);
cleanup:
    ds_sweep_free(sw);
    free_opts(&o);
    sweep_mpi_end();
    return rc;
}
