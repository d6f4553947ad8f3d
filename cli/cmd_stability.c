/*
 * cmd_stability.c - `delayswarm stability` (rightmost roots of the characteristic equation at
 * one (a, mu, sigma), with --verify an argument-principle count beside it) and `delayswarm
 * stability-map` (the number of unstable roots over a grid, computed by the library's
 * ds_stability_map_compute, as CSV and as a coloured map with the Hopf and pitchfork curves over
 * it). mu is tau_0, the location of the truncated Gaussian; with --delay-law another law is used
 * as given (stability) or moved to each grid mu as its mean (stability-map; docs/analysis.md,
 * "Other delay laws"). Options come from the shared tables (cli/options.h): the model group's -a,
 * --mu, --sigma, --delay-min, --delay-max, --delay-law with the same ranges as simulate, and the
 * library's domain (ds_stability_check) on top.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delay_law.h"
#include "delayswarm_analysis.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "output_file.h"
#include "json_writer.h"
#include "progress.h"

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- stability */

typedef struct {
    int verify;
} stability_own;

static const cli_option stability_opts[] = {
    {.name = "verify",
     .kind = CLI_FLAG,
     .off = offsetof(stability_own, verify),
     .help = "also count the zeros with Re > 1e-7 by the argument principle\n"
             "and exit 1 if the two counts differ"},
};
static const cli_group stability_group = {"analysis", stability_opts, CLI_COUNT(stability_opts)};
static const cli_use stability_uses[] = {
    {&cli_group_model, "coupling,mu,sigma,delay-min,delay-max,delay-law"},
    {&cli_group_output, "json"},
    {&stability_group, NULL},
};

const cli_command cli_cmd_stability = {
    .run = cmd_stability,
    .name = "stability",
    .summary = "rightmost roots of the characteristic equation",
    .description =
        "Rightmost roots of D(lambda) = a (1 - L(lambda)) - lambda + lambda^2 for the Gaussian\n"
        "delay (location mu = tau_0, scale sigma) truncated to [delay-min, delay-max], or the\n"
        "--delay-law as given (--mu and --sigma are the Gaussian's); the\n"
        "trivial root lambda = 0 is reported apart. The discretisation has at most 600 nodes\n"
        "(docs/analysis.md): parameters whose root bound times delay support needs more are\n"
        "refused, naming the option that dominates.",
    .uses = stability_uses,
    .nuses = CLI_COUNT(stability_uses),
};

/* ds_stability_check's failure as one line naming the option; 0 when the point is computable. */
static int stability_usage(const ds_stability_params *sp, const char *where) {
    ds_param_id field;
    char msg[400];
    if (ds_stability_check(sp, &field, msg, sizeof msg) == DS_OK)
        return 0;
    const char *opt = cli_param_option(field);
    return cli_usage_error(opt ? opt : "--coupling", "%s%s", where, msg);
}

/* 1 for the laws whose mu is a location field (the Gaussian, the fixed delay). */
static int location_law(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_TRUNC_GAUSS || d->kind == DS_DELAY_FIXED;
}

/* The law's keys of a JSON summary: mu and sigma as the Gaussian's (tau_0, tau_1), or for
 * another law its mean (moved by shift) and standard deviation; the law as a SPEC. */
static void cli_law_json(cli_json *j, const ds_delay_dist *d, double shift) {
    char spec[256];
    if (location_law(d)) {
        cli_json_num(j, "mu", d->mu);
        cli_json_str(j, "mu_is", "tau_0 (location of the truncated Gaussian)");
        cli_json_num(j, "sigma", d->sigma);
    } else {
        cli_json_num(j, "mu", ds_delay_dist_mean(d) + shift);
        cli_json_str(j, "mu_is", "E[tau] (the mean of the delay law)");
        cli_json_num(j, "sigma", sqrt(ds_delay_dist_variance(d)));
    }
    cli_delay_law_describe(d, spec, sizeof spec);
    cli_json_str(j, "delay_law", spec);
    cli_json_num(j, "mean_delay", ds_delay_dist_mean(d) + shift);
}

static void stability_json(const ds_stability_params *sp, const ds_stability_result *r, int verify,
                           int wound, int agree) {
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_num(&j, "a", sp->a);
    cli_law_json(&j, &sp->delay, sp->shift);
    cli_json_int(&j, "unstable_roots", r->unstable);
    cli_json_array(&j, "rightmost");
    for (size_t k = 0; k < r->count; k++) {
        cli_json_object(&j, NULL);
        cli_json_num(&j, "re", creal(r->root[k]));
        cli_json_num(&j, "im", cimag(r->root[k]));
        cli_json_num(&j, "residual", r->residual[k]);
        cli_json_object_end(&j);
    }
    cli_json_array_end(&j);
    cli_json_object(&j, "trivial_root");
    cli_json_num(&j, "re", creal(r->trivial));
    cli_json_num(&j, "im", cimag(r->trivial));
    cli_json_object_end(&j);
    cli_json_num(&j, "root_bound", r->bound);
    cli_json_int(&j, "nodes", r->nodes);
    if (!isinf(r->re_min))
        cli_json_num(&j, "roots_re_min", r->re_min);
    if (verify) {
        cli_json_object(&j, "verify");
        cli_json_int(&j, "argument_principle_count", wound);
        cli_json_bool(&j, "agrees", agree);
        cli_json_object_end(&j);
    }
    cli_json_end(&j);
}

static const char *stability_failure(ds_status st) {
    return st == DS_ERR_NOT_FOUND ? "the roots did not converge within 600 nodes (docs/analysis.md)"
                                  : ds_strerror(st);
}

static int stability_run(const cli_run_opts *o, const stability_own *own);

/* The library's cancel callback: the SIGINT/SIGTERM flag. */
static int cancel_on_signal(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

int cmd_stability(int argc, char **argv) {
    cli_run_opts o;
    stability_own own = {0};
    cli_run_opts_default(&o);
    void *bases[] = {&o, &o, &own};
    double *samples = NULL; /* an empirical law's, freed on every path */
    int rc = cli_parse(&cli_cmd_stability, bases, argc, argv, NULL);
    if (rc)
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    if ((rc = cli_delay_law_load("--delay-law", &o.p.delay, o.delay_law_file, &samples, 0)))
        return rc;
    rc = stability_run(&o, &own);
    free(samples);
    return rc;
}

/* The roots and, with --verify, the count beside them; the JSON or the text. */
static int stability_run(const cli_run_opts *o, const stability_own *own) {
    ds_stability_params p = ds_stability_params_default();
    p.a = o->p.a;
    p.delay = o->p.delay;
    int rc;
    if ((rc = stability_usage(&p, "")))
        return rc;
    ds_stability_result r;
    ds_stop_reason why;
    ds_status st = ds_stability_compute_cb(&p, cancel_on_signal, NULL, &r, &why);
    if (st == DS_OK && why == DS_STOP_INTERRUPTED)
        return cli_runtime_error("stability: interrupted; nothing was written");
    if (st != DS_OK)
        return cli_runtime_error("stability: %s", stability_failure(st)), cli_exit_code(st);
    int wound = -1, agree = 1;
    if (own->verify) {
        /* Every unstable root has |lambda| <= r.bound; 1e-7 keeps the trivial root outside. */
        st = ds_char_eq_count_zeros(&p.delay, p.a, 1e-7, r.bound + 1.0, r.bound + 1.0, &wound);
        if (st != DS_OK) {
            cli_runtime_error("stability --verify: %s",
                              st == DS_ERR_NOT_FOUND
                                  ? "a root lies on the contour Re = 1e-7 (on a bifurcation curve)"
                              : st == DS_ERR_TOO_BIG ? "the contour needs too many evaluations"
                                                     : ds_strerror(st));
            return cli_exit_code(st);
        }
        agree = wound == r.unstable;
    }
    if (o->json) {
        stability_json(&p, &r, own->verify, wound, agree);
    } else {
        if (location_law(&p.delay)) {
            printf("a = %g, mu (tau_0) = %g, sigma = %g: %d unstable root(s)\n", p.a, p.delay.mu,
                   p.delay.sigma, r.unstable);
        } else {
            char spec[256];
            cli_delay_law_describe(&p.delay, spec, sizeof spec);
            printf("a = %g, delay law %s (mean %g): %d unstable root(s)\n", p.a, spec,
                   ds_delay_dist_mean(&p.delay), r.unstable);
        }
        printf("trivial root removed: %.3g%+.3gi\n", creal(r.trivial), cimag(r.trivial));
        if (!isinf(r.re_min))
            printf("roots with Re >= %g only (the law's transform diverges to the left)\n",
                   r.re_min);
        for (size_t k = 0; k < r.count; k++)
            printf("  %.12f %+.12fi\n", creal(r.root[k]), cimag(r.root[k]));
        if (own->verify)
            printf("argument principle: %d zero(s) with Re > 1e-7 (%s)\n", wound,
                   agree ? "agrees" : "DISAGREES");
    }
    if (!agree)
        return cli_runtime_error("stability --verify: %d unstable roots but the argument "
                                 "principle counts %d",
                                 r.unstable, wound);
    return DS_EXIT_OK;
}

/* ---------------------------------------------------------------- stability-map */

typedef struct {
    double *a, *mu;
    size_t na, nmu;
    const char *csv;
    cli_figure_opts fig; /* --size */
    int width, height;   /* of the figure; 0: its default */
} map_own;

static const cli_option map_opts[] = {
    {.name = "coupling",
     .letter = 'a',
     .kind = CLI_VALUES,
     .range = CLI_R_COUPLING,
     .off = offsetof(map_own, a),
     .off2 = offsetof(map_own, na),
     .metavar = "A0:A1:n",
     .def = "",
     .help = "couplings of the grid (required; a list x,y,... also works)"},
    {.name = CLI_PARAM(mu),
     .kind = CLI_VALUES,
     .range = CLI_R_MU,
     .off = offsetof(map_own, mu),
     .off2 = offsetof(map_own, nmu),
     .metavar = "M0:M1:m",
     .def = "",
     .help = "tau_0 values of the grid (required); the mean E[tau] for a\n"
             "--delay-law other than gauss and fixed, which is shifted to it"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = offsetof(map_own, csv),
     .metavar = "FILE",
     .help = "sigma,a,mu,unstable_roots,max_re per cell (stdout without --csv and --plot;\n"
             "sigma is the law's standard deviation for a law other than gauss)"},
};
static const cli_group map_group = {"grid", map_opts, CLI_COUNT(map_opts)};
/* The output group's --plot describes simulate's figure; this one says what the map draws. */
static const cli_option map_plot_opt[] = {
    {.name = "plot",
     .kind = CLI_OUTPUT,
     .off = offsetof(cli_run_opts, plot),
     .metavar = "FILE",
     .ext = ".png .svg .pdf",
     .help = "the counts as a map with the Hopf and pitchfork curves"},
};
static const cli_group map_plot_group = {"output", map_plot_opt, CLI_COUNT(map_plot_opt)};
static const cli_use map_uses[] = {
    {&cli_group_model, "sigma,delay-min,delay-max,delay-law"},
    {&map_group, NULL},
    {&map_plot_group, NULL},
    {&cli_group_output, "quiet,force"},
    {&cli_group_parallel, "threads"},
    {&cli_group_figure, "size,all-formats"},
};

const cli_command cli_cmd_stability_map = {
    .run = cmd_stability_map,
    .name = "stability-map",
    .summary = "unstable-root counts over an (a, mu) grid",
    .usage = "--sigma S -a A0:A1:n --mu M0:M1:m [options]",
    .description =
        "Number of unstable roots of the characteristic equation over the grid; mu is tau_0,\n"
        "or for a --delay-law other than gauss and fixed the law's mean: the law is shifted\n"
        "to each mu (a shift to negative delays is refused, naming the cell).\n"
        "--plot: the counts as filled regions with the exact Hopf (blue) and pitchfork\n"
        "(vermillion) curves over them; the grid values must ascend. --threads: grid cells in\n"
        "parallel (0 = all cores); the output does not depend on it. Every cell is checked\n"
        "before any work; a cell that cannot be computed is an error (exit 1 naming it), never\n"
        "a NaN row. Progress (cells begun of all) goes to stderr unless --quiet.",
    .uses = map_uses,
    .nuses = CLI_COUNT(map_uses),
};

/* Progress of the grid, reported from the library's cancel callback, which every worker thread
 * calls before each cell: the count of cells begun is atomic, and whichever thread holds `busy`
 * prints (the others skip that report), so the reporter is one and lines do not interleave. */
typedef struct {
    cli_progress pr;
    size_t total;
    atomic_size_t begun;
    atomic_flag busy;
} map_progress;

static int map_cancel(void *ctx) {
    map_progress *mp = ctx;
    size_t begun = atomic_fetch_add(&mp->begun, 1) + 1;
    if (!atomic_flag_test_and_set(&mp->busy)) {
        cli_progress_items(&mp->pr, begun - 1, mp->total, "cells");
        atomic_flag_clear(&mp->busy);
    }
    return cli_interrupted();
}

/* Required values, size and (with --plot) ascending order; 0 or the usage exit code. */
static int map_validate(const map_own *g, const cli_run_opts *o, ds_stability_map_params *mp) {
    if (!g->a || !g->mu)
        return cli_usage_error(!g->a ? "--coupling" : "--mu", "is required (A0:A1:n or a list)");
    if (g->na > DS_STABILITY_MAP_MAX_CELLS / g->nmu)
        return cli_usage_error("--coupling", "a grid of %zu x %zu cells is too large (limit 4e6)",
                               g->na, g->nmu);
    for (size_t k = 1; o->plot && k < g->na; k++)
        if (!(g->a[k] > g->a[k - 1]))
            return cli_usage_error("--coupling", "--plot needs ascending values");
    for (size_t i = 1; o->plot && i < g->nmu; i++)
        if (!(g->mu[i] > g->mu[i - 1]))
            return cli_usage_error("--mu", "--plot needs ascending values");
    *mp = ds_stability_map_params_default();
    mp->delay = o->p.delay;
    mp->na = g->na;
    mp->nmu = g->nmu;
    mp->a = g->a;
    mp->mu = g->mu;
    mp->threads = o->p.threads;
    mp->cancel = map_cancel; /* cancel_ctx: map_run's progress */
    size_t cell;
    ds_param_id field;
    char msg[400];
    if (ds_stability_map_check(mp, &cell, &field, msg, sizeof msg) == DS_OK)
        return 0;
    const char *opt = cli_param_option(field);
    return cli_usage_error(opt ? opt : "--coupling", "cell a = %g, mu = %g: %s", g->a[cell % g->na],
                           g->mu[cell / g->na], msg);
}

/* The sigma of the CSV and the figure: tau_1, or another law's standard deviation. */
static double map_sigma(const ds_delay_dist *d) {
    return location_law(d) ? d->sigma : sqrt(ds_delay_dist_variance(d));
}

/* The figure of --plot, for its other formats (--all-formats). */
static ds_status map_draw(const char *path, int width, int height, const void *ctx) {
    ds_stability_map_plot pl = *(const ds_stability_map_plot *)ctx;
    pl.width = width;
    pl.height = height;
    return ds_plot_stability_map(path, &pl);
}

/* The map figure with the curves over the grid's box, every Hopf member that can reach it; with
 * --all-formats its two other formats beside it. */
static int map_plot(const char *plot, const ds_stability_map_params *mp, const int *counts,
                    const map_own *g, int force) {
    ds_bifurcation *bif = NULL;
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    bp.sigma = mp->delay.sigma;
    bp.delay = mp->delay;
    bp.a_max = mp->a[mp->na - 1] > 0.0 ? mp->a[mp->na - 1] : 1.0;
    bp.mu_max = mp->mu[mp->nmu - 1] > 0.0 ? mp->mu[mp->nmu - 1] : 1.0;
    bp.n_max = 8;
    ds_status st = ds_bifurcation_create(&bp, &bif);
    if (st != DS_OK)
        return cli_runtime_error("stability-map: curves: %s", ds_strerror(st));
    ds_stability_map_plot pl = {.sigma = map_sigma(&mp->delay),
                                .na = mp->na,
                                .nmu = mp->nmu,
                                .a = mp->a,
                                .mu = mp->mu,
                                .unstable = counts,
                                .bif = bif,
                                .width = g->width,
                                .height = g->height};
    st = ds_plot_stability_map(plot, &pl);
    int rc = st == DS_OK ? cli_figure_siblings(&g->fig, plot, 0.85, force, map_draw, &pl)
                         : cli_runtime_error("%s: %s", plot, ds_strerror(st));
    ds_bifurcation_free(bif);
    return rc;
}

/* The grid (library), then the CSV in grid order and the figure; 0 or an exit code. */
static int map_run(const ds_stability_map_params *mp, const cli_run_opts *o, const map_own *g,
                   FILE *f) {
    size_t n = mp->na * mp->nmu, failed = 0;
    ds_stability_cell *cells = malloc(n * sizeof *cells);
    int *counts = malloc(n * sizeof *counts), rc = 0;
    if (!cells || !counts) {
        free(cells);
        free(counts);
        return cli_runtime_error("out of memory");
    }
    ds_stop_reason reason;
    map_progress prog = {.total = n, .busy = ATOMIC_FLAG_INIT};
    atomic_init(&prog.begun, 0);
    cli_progress_begin(&prog.pr, "stability-map", o->quiet);
    ds_stability_map_params run = *mp;
    run.cancel_ctx = &prog;
    ds_status st = ds_stability_map_compute(&run, cells, &failed, &reason);
    if (st == DS_OK && reason == DS_STOP_FINISHED)
        cli_progress_items(&prog.pr, n, n, "cells");
    cli_progress_end(&prog.pr);
    if (reason == DS_STOP_INTERRUPTED)
        rc = cli_runtime_error("stability-map: interrupted; no output files were written");
    else if (st != DS_OK)
        rc = cli_runtime_error("stability-map: cell a = %g, mu = %g: %s", mp->a[failed % mp->na],
                               mp->mu[failed / mp->na], stability_failure(st));
    if (!rc && f) {
        fprintf(f, "sigma,a,mu,unstable_roots,max_re\n");
        for (size_t q = 0; q < n; q++)
            fprintf(f, "%.17g,%.17g,%.17g,%d,%.17g\n", map_sigma(&mp->delay), mp->a[q % mp->na],
                    mp->mu[q / mp->na], cells[q].unstable, cells[q].max_re);
    }
    for (size_t q = 0; q < n; q++)
        counts[q] = cells[q].unstable;
    if (!rc && o->plot)
        rc = map_plot(o->plot, mp, counts, g, o->force);
    free(cells);
    free(counts);
    return rc;
}

int cmd_stability_map(int argc, char **argv) {
    cli_run_opts o;
    map_own g = {0};
    cli_run_opts_default(&o);
    o.p.threads = 0; /* all cores */
    void *bases[] = {&o, &g, &o, &o, &o, &g.fig};
    int rc = cli_parse(&cli_cmd_stability_map, bases, argc, argv, NULL);
    /* Nearly square: a map and the legend below it. */
    if (!rc)
        rc = cli_figure_size(&g.fig, o.plot, 0.85, &g.width, &g.height);
    ds_stability_map_params mp;
    FILE *f = NULL;
    char *tmp = NULL;
    double *samples = NULL; /* an empirical law's */
    if (rc) {
        rc = rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
        goto cleanup;
    }
    if ((rc = cli_delay_law_load("--delay-law", &o.p.delay, o.delay_law_file, &samples, 0)))
        goto cleanup;
    if ((rc = map_validate(&g, &o, &mp)))
        goto cleanup;
    f = g.csv ? cli_atomic_open("--csv", g.csv, &tmp) : o.plot ? NULL : stdout;
    if (g.csv && !f) {
        rc = DS_EXIT_RUNTIME;
        goto cleanup;
    }
    cli_test_point("stability-map:grid");
    rc = map_run(&mp, &o, &g, f);
cleanup:
    if (f && f != stdout) {
        int crc = cli_atomic_close(f, "--csv", g.csv, tmp, rc == DS_EXIT_OK);
        rc = rc ? rc : crc;
    }
    cli_release(&cli_cmd_stability_map, bases);
    free(samples);
    return rc;
}
