/*
 * cmd_bifurcation.c - `delayswarm bifurcation`: the pitchfork, Hopf (approximate and exact) and
 * global-bifurcation curves and the ZFH points in the (a, mu) plane, mu = tau_0, for one or more
 * sigma, as CSV (sigma,curve,n,omega,a,mu) and JSON, and the paper's figure (--plot). In steps:
 * parse (the option tables: --sigma with the model's rule CLI_R_SIGMA for every value), compute
 * the curves of each sigma (interruptible between them), write the CSV and the figure, print the
 * JSON. With --delay-law other than gauss and fixed, one panel: the law's shift family, mu its
 * mean (docs/analysis.md, "Other delay laws").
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

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void zfh_json(cli_json *j, const char *key, ds_status st, const ds_zfh *z, int law) {
    cli_json_object(j, key);
    cli_json_str(j, "status", st == DS_OK ? "ok" : st == DS_ERR_NOT_FOUND ? "none" : "invalid");
    if (st == DS_ERR_NOT_FOUND)
        cli_json_str(j, "message",
                     law ? "no ZFH point exists here (none for Var[tau] >= 1, and none at a mean "
                           "the shifted law cannot reach with delays >= 0)"
                         : "no ZFH point exists here (the approximation has none for sigma >= 1)");
    cli_json_array(j, "points");
    for (int k = 0; k < z->count; k++) {
        cli_json_object(j, NULL);
        cli_json_num(j, "a", z->a[k]);
        cli_json_num(j, "mu", z->mu[k]);
        cli_json_object_end(j);
    }
    cli_json_array_end(j);
    cli_json_object_end(j);
}

typedef struct {
    double *sigma; /* NULL: the default list */
    size_t ns;
    const char *csv, *plot;
    ds_bifurcation_params bp;
    int law;         /* 1: one panel of bp.delay's shift family (a law other than gauss, fixed) */
    double *samples; /* an empirical law's (cli_delay_law_load) */
    cli_figure_opts fig; /* --size */
    int width, height;   /* of the figure; 0: its default */
    int force;           /* --force, for --all-formats' siblings */
} bif_own;

/* The figure of --plot, for its other formats (--all-formats). */
typedef struct {
    const ds_bifurcation *const *bf;
    size_t ns;
} bif_figure;

static ds_status bif_draw(const char *path, int width, int height, const void *ctx) {
    const bif_figure *b = ctx;
    return ds_plot_bifurcation(path, b->bf, b->ns, width, height);
}

#define BIF(field) offsetof(bif_own, field)

static const cli_option bif_curve_opts[] = {
    {.name = CLI_PARAM(sigma),
     .kind = CLI_VALUES,
     .range = CLI_R_SIGMA,
     .off = BIF(sigma),
     .off2 = BIF(ns),
     .metavar = "S[,S...]",
     .def = "0,0.2,0.4,0.6",
     .help = "tau_1 of each panel (a list, or A:B:n)"},
    {.name = "n-max",
     .kind = CLI_INT,
     .range = CLI_BETWEEN(0, 100),
     .off = BIF(bp.n_max),
     .metavar = "K",
     .help = "Hopf branches n = 0..K"},
    {.name = "a-max",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = BIF(bp.a_max),
     .metavar = "A",
     .def = "",
     .help = "the box (0, A] x [0, M] of the curves; by default\n"
             "A = 5 at sigma = 0, 1.15 a+ of the ZFH formula for\n"
             "0 < sigma < 1, 10 otherwise"},
    {.name = "mu-max",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = BIF(bp.mu_max),
     .metavar = "M",
     .help = "its height, in tau_0"},
};
static const cli_group bif_curve_group = {"curves", bif_curve_opts, CLI_COUNT(bif_curve_opts)};

static const cli_option bif_output_opts[] = {
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = BIF(csv),
     .metavar = "FILE",
     .help = "the curves: sigma,curve,n,omega,a,mu"},
    {.name = "plot",
     .kind = CLI_OUTPUT,
     .off = BIF(plot),
     .metavar = "FILE",
     .ext = ".png .svg .pdf",
     .help = "the paper's figure, one panel per sigma"},
};
static const cli_group bif_output_group = {"output", bif_output_opts, CLI_COUNT(bif_output_opts)};

static const cli_use bif_uses[] = {
    {&bif_curve_group, NULL},        {&bif_output_group, NULL}, {&cli_group_output, "json,force"},
    {&cli_group_model, "delay-law"}, {&cli_group_figure, NULL},
};

const cli_command cli_cmd_bifurcation = {
    .name = "bifurcation",
    .summary = "pitchfork, Hopf and global curves and ZFH points",
    .description =
        "Curves in the (a, mu) plane, mu = tau_0 (the location of the truncated Gaussian; the\n"
        "paper's mu_tau ~ tau_0). CSV columns sigma,curve,n,omega,a,mu with curve in pitchfork\n"
        "(a E[tau] = 1), pitchfork_approx (a mu = 1), hopf (the paper's Gaussian\n"
        "approximation), hopf_exact (D(i omega) = 0, exact transform), global\n"
        "(a E[tau^2] = 2) and global_approx. The JSON\n"
        "(--json, or when neither --csv nor --plot is given) has the ZFH points per sigma.\n"
        "--plot draws the paper's figure, one panel per sigma: Hopf blue (exact dashed),\n"
        "pitchfork vermillion, global green, ZFH points as discs, the legend below.\n"
        "--delay-law other than gauss and fixed: one panel, mu = E[tau] with the law shifted\n"
        "(from its smallest mean with delays >= 0), the exact curves in closed form,\n"
        "'approximate' the Gaussian of the law's mean and variance; --sigma is then refused.",
    .uses = bif_uses,
    .nuses = CLI_COUNT(bif_uses),
    .run = cmd_bifurcation,
};

/* A law other than the Gaussian: one panel, its sigma column the law's standard deviation;
 * --sigma refused; an empirical law's file loaded. */
static int bif_parse_law(bif_own *own, cli_run_opts *o) {
    if (own->sigma)
        return cli_usage_error("--sigma",
                               "applies to the Gaussian only; --delay-law %s gives one "
                               "panel of its own",
                               ds_delay_kind_name(o->p.delay.kind));
    int rc = cli_delay_law_load("--delay-law", &o->p.delay, o->delay_law_file, &own->samples, 0);
    if (rc)
        return rc;
    ds_param_id field;
    char msg[400];
    if (ds_delay_dist_check_field(&o->p.delay, &field, msg, sizeof msg) != DS_OK) {
        const char *opt = cli_param_option(field);
        return cli_usage_error(opt ? opt : "--delay-law", "%s", msg);
    }
    if (!(own->sigma = malloc(sizeof *own->sigma)))
        return cli_runtime_error("out of memory");
    own->sigma[0] = sqrt(ds_delay_dist_variance(&o->p.delay));
    own->ns = 1;
    own->law = 1;
    own->bp.delay = o->p.delay;
    return 0;
}

/* Options into own and *json; 0, CLI_HELP_SHOWN or DS_EXIT_USAGE. The default sigma list is
 * set here, so that own->sigma is always malloc'ed (cli_release frees it). */
static int bif_parse_law(bif_own *own, cli_run_opts *o);

static int bif_parse(int argc, char **argv, bif_own *own, int *json) {
    static const double def_sigma[] = {0.0, 0.2, 0.4, 0.6};
    cli_run_opts o;
    cli_run_opts_default(&o);
    *own = (bif_own){.bp = ds_bifurcation_params_default()};
    void *bases[] = {own, own, &o, &o, &own->fig};
    int rc = cli_parse(&cli_cmd_bifurcation, bases, argc, argv, NULL);
    *json = o.json;
    own->force = o.force;
    if (rc)
        return rc;
    /* single and double: the width only, the height from the library's layout (a single column
     * puts four panels in two rows); WxH as given. */
    double w_in, h_in;
    if ((rc = cli_figure_size(&own->fig, own->plot, 0.45, &own->width, &own->height)) ||
        (rc = cli_figure_inches(&own->fig, &w_in, &h_in)))
        return rc;
    if (h_in == 0.0)
        own->height = 0;
    if (o.p.delay.kind != DS_DELAY_TRUNC_GAUSS && o.p.delay.kind != DS_DELAY_FIXED)
        return bif_parse_law(own, &o);
    own->bp.delay = o.p.delay; /* the Gaussian plane, or the fixed delay's: sigma 0 */
    if (o.p.delay.kind == DS_DELAY_FIXED && own->sigma)
        return cli_usage_error("--sigma", "does not apply to --delay-law fixed (its plane is "
                                          "sigma = 0)");
    if (own->sigma)
        return rc;
    if (o.p.delay.kind == DS_DELAY_FIXED) {
        if (!(own->sigma = calloc(1, sizeof *own->sigma)))
            return cli_runtime_error("out of memory");
        own->ns = 1;
        return 0;
    }
    if (!(own->sigma = malloc(sizeof def_sigma)))
        return cli_runtime_error("out of memory");
    memcpy(own->sigma, def_sigma, sizeof def_sigma);
    own->ns = CLI_COUNT(def_sigma);
    return 0;
}

/* The curves of every sigma into bf[0..ns-1]; 0 or an exit code with its line. */
static int bif_compute(bif_own *own, ds_bifurcation **bf) {
    cli_test_point("bifurcation:curves");
    for (size_t i = 0; i < own->ns; i++) {
        /* The curves of one sigma take under a second (tests/cli_analysis.sh): polled between
         * them; nothing has been written yet. */
        if (cli_interrupted())
            return cli_runtime_error("bifurcation: interrupted; no output files were written");
        own->bp.sigma = own->sigma[i];
        ds_status st = ds_bifurcation_create(&own->bp, &bf[i]);
        if (st != DS_OK)
            return cli_runtime_error("bifurcation at sigma = %g: %s", own->sigma[i],
                                     ds_strerror(st));
    }
    return 0;
}

/* The CSV under its temporary (*f, *tmp), renamed by the caller once every output is done. */
static int bif_csv(const bif_own *own, ds_bifurcation *const *bf, FILE **f, char **tmp) {
    if (!(*f = cli_atomic_open("--csv", own->csv, tmp)))
        return DS_EXIT_RUNTIME;
    fprintf(*f, "sigma,curve,n,omega,a,mu\n");
    for (size_t i = 0; i < own->ns; i++)
        for (size_t k = 0; k < ds_bifurcation_curve_count(bf[i]); k++) {
            const ds_curve *cv = ds_bifurcation_curve(bf[i], k);
            for (size_t q = 0; q < cv->count; q++)
                fprintf(*f, "%.17g,%s,%d,%.17g,%.17g,%.17g\n", own->sigma[i],
                        ds_curve_kind_name(cv->kind), cv->n, cv->pts[q].omega, cv->pts[q].a,
                        cv->pts[q].mu);
        }
    return 0;
}

static void bif_json(const bif_own *own, ds_bifurcation *const *bf) {
    cli_json j;
    cli_json_begin(&j, stdout);
    if (own->law) {
        char spec[256];
        cli_delay_law_describe(&own->bp.delay, spec, sizeof spec);
        cli_json_str(&j, "mu_is", "E[tau] (the mean of the delay law, moved by shifting it)");
        cli_json_str(&j, "delay_law", spec);
    } else {
        cli_json_str(&j, "mu_is",
                     "tau_0 (location of the truncated Gaussian, truncated to tau >= 0)");
    }
    cli_json_array(&j, "panels");
    for (size_t i = 0; i < own->ns; i++) {
        ds_zfh za, ze;
        ds_status sa = ds_zfh_approx(own->sigma[i], &za);
        ds_status se = ds_bifurcation_zfh(bf[i], &ze);
        double amax, mumax;
        ds_bifurcation_box(bf[i], &amax, &mumax);
        cli_json_object(&j, NULL);
        cli_json_num(&j, "sigma", own->sigma[i]);
        cli_json_num(&j, "a_max", amax);
        cli_json_num(&j, "mu_max", mumax);
        cli_json_object(&j, "zfh");
        zfh_json(&j, "approximate", sa, &za, own->law);
        zfh_json(&j, "exact", se, &ze, own->law);
        cli_json_object_end(&j);
        cli_json_array(&j, "hopf_exact");
        for (size_t k = 0; k < ds_bifurcation_curve_count(bf[i]); k++) {
            const ds_curve *cv = ds_bifurcation_curve(bf[i], k);
            if (cv->kind != DS_CURVE_HOPF_EXACT)
                continue;
            cli_json_object(&j, NULL);
            cli_json_int(&j, "n", cv->n);
            cli_json_int(&j, "points", (long long)cv->count);
            cli_json_num(&j, "max_deviation", cv->max_deviation);
            cli_json_object(&j, "parts_from_approximation_at");
            cli_json_num(&j, "omega", cv->part.omega);
            cli_json_num(&j, "a", cv->part.a);
            cli_json_num(&j, "mu", cv->part.mu);
            cli_json_object_end(&j);
            cli_json_object_end(&j);
        }
        cli_json_array_end(&j);
        cli_json_object_end(&j);
    }
    cli_json_array_end(&j);
    cli_json_end(&j);
}

int cmd_bifurcation(int argc, char **argv) {
    bif_own own;
    int json = 0;
    int rc = bif_parse(argc, argv, &own, &json);
    if (rc) {
        free(own.sigma);
        free(own.samples);
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    }
    FILE *f = NULL;
    char *csv_tmp = NULL;
    ds_bifurcation **bf = calloc(own.ns, sizeof *bf);
    if (!bf)
        rc = cli_runtime_error("out of memory");
    if (!rc)
        rc = bif_compute(&own, bf);
    if (!rc && own.csv)
        rc = bif_csv(&own, bf, &f, &csv_tmp);
    ds_status st;
    if (!rc && own.plot &&
        (st = ds_plot_bifurcation(own.plot, (const ds_bifurcation *const *)bf, own.ns, own.width,
                                  own.height)) != DS_OK)
        rc = cli_runtime_error("%s: %s", own.plot, ds_strerror(st));
    bif_figure bfig = {(const ds_bifurcation *const *)bf, own.ns};
    if (!rc)
        rc = cli_figure_siblings(&own.fig, own.plot, -1.0, own.force, bif_draw, &bfig);
    if (!rc && (json || (!own.csv && !own.plot)))
        bif_json(&own, bf);
    /* The CSV is renamed last, only when the figure was written too. */
    int crc = cli_atomic_close(f, "--csv", own.csv, csv_tmp, rc == DS_EXIT_OK);
    rc = rc ? rc : crc;
    for (size_t i = 0; bf && i < own.ns; i++)
        ds_bifurcation_free(bf[i]);
    free(bf);
    free(own.sigma);
    free(own.samples);
    return rc;
}
