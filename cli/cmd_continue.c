/*
 * cmd_continue.c - `delayswarm continue`: the continuation runs of Fig. 2a. A swarm prepared near
 * the rotating state or near the ring state (src/ensemble/continuation.c, docs/sweeps.md) is
 * carried through a sequence of sigma values, each step starting from the previous step's final
 * state and its whole stored history. This file parses, checks every step's parameters up front
 * (naming the option), runs the branches and writes the CSV and JSON.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delay_law.h"
#include "graph_spec.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "output_file.h"
#include "json_writer.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    cli_run_opts r; /* -N -a --mu --seed --delay-seed --dt --json --quiet */
    double *sig;    /* --sigma */
    size_t nsig;
    int starts, dirs; /* bit 0: rotating / up, bit 1: ring / down */
    double t_step, frac;
    const char *csv;
} cont_opts;

#define CONT(field) offsetof(cont_opts, field)

static const char *const start_names[] = {"rotating", "ring", "both", NULL};
static const char *const dir_names[] = {"up", "down", "both", NULL};
static const int one_two_three[] = {1, 2, 3};

static const cli_option continue_opts[] = {
    {.name = CLI_PARAM(sigma),
     .kind = CLI_VALUES,
     .range = CLI_R_SIGMA,
     .off = CONT(sig),
     .off2 = CONT(nsig),
     .metavar = "LIST",
     .def = "0:0.5:26",
     .help = "values in order"},
    {.name = "start",
     .kind = CLI_CHOICE,
     .off = CONT(starts),
     .metavar = "S",
     .choices = start_names,
     .choice_values = one_two_three,
     .help = "rotating, ring or both"},
    {.name = "direction",
     .kind = CLI_CHOICE,
     .off = CONT(dirs),
     .metavar = "D",
     .choices = dir_names,
     .choice_values = one_two_three,
     .help = "up, down or both: down retraces from the last value"},
    {.name = "t-step",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = CONT(t_step),
     .metavar = "T",
     .help = "time per sigma value"},
    {.name = "window-fraction",
     .kind = CLI_DOUBLE,
     .range = CLI_GT_LE(0, 1),
     .off = CONT(frac),
     .metavar = "F",
     .help = "average over the last F of each step"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = CONT(csv),
     .metavar = "FILE",
     .help = "one row per step: branch,direction,step,sigma,\n"
             "mean_distance,state,com_speed,polarization"},
};
static const cli_group continue_group = {"continuation", continue_opts, CLI_COUNT(continue_opts)};
static const cli_use continue_uses[] = {
    {&cli_group_model,
     "agents,coupling,mu,delay-law,delay-min,delay-max,asymmetric-draws,delay-draws,alpha,beta,"
     "repulsion,repulsion-length,repulsion-delayed,graph,graph-seed,normalize,noise,noise-kind,"
     "noise-seed,signal-speed,signal-explicit,signal-range,"
     "seed,delay-seed"},
    {&cli_group_integrator, "dt"},
    {&continue_group, NULL},
    {&cli_group_output, "json,quiet,force"},
    {&cli_group_parallel, "stencils"},
};

const cli_command cli_cmd_continue = {
    .run = cmd_continue,
    .name = "continue",
    .summary = "continuation in sigma from near the rotating / ring state",
    .description =
        "Continuation in sigma (the dashed lines of Fig. 2a): start near the rotating or the\n"
        "ring state and step sigma, each step from the previous step's final state and\n"
        "whole history. The delays of every step use the same delay seed; --seed perturbs\n"
        "the prepared state.",
    .uses = continue_uses,
    .nuses = CLI_COUNT(continue_uses),
};

typedef struct {
    char branch[32];
    char direction[8];
    size_t step;
    double sigma;
    ds_summary sm;
} cont_row;

/* The parameters of the step at sigma: the model of the command line (another law moved to
 * mean --mu and standard deviation sigma), the window from frac. 0 or an exit code. */
static int step_params(const cont_opts *o, double sigma, ds_params *p) {
    *p = o->r.p;
    p->delay.sigma = sigma;
    p->window_t1 = (1.0 - o->frac) * o->t_step;
    p->window_t2 = o->t_step;
    p->threads = 1;
    return cli_delay_law_moments(&p->delay, 1, o->r.p.delay.mu, 1, sigma);
}

/* Every step's parameters and the memory of one step, before anything is allocated. */
static int check_steps(const cont_opts *o) {
    static const cli_param_rename rename[] = {{DS_PARAM_T_END, "--t-step"},
                                              {DS_PARAM_WINDOW, "--window-fraction"},
                                              {DS_PARAM_NONE, NULL}};
    ds_params p;
    for (size_t q = 0; q < o->nsig; q++) {
        int rc = step_params(o, o->sig[q], &p);
        if (rc || (rc = cli_check_params(&p, o->t_step, rename)) != 0)
            return rc;
    }
    step_params(o, o->sig[0], &p);
    size_t need = ds_params_memory_estimate(&p);
    if (need > ds_memory_limit(0))
        return cli_usage_error("--agents",
                               "a step needs an estimated %.2f GB, more than the "
                               "physical memory",
                               (double)need / 1073741824.0);
    return 0;
}

static int on_step(void *ctx, const ds_swarm *s) {
    (void)ctx;
    cli_test_step(ds_swarm_step_count(s));
    return cli_interrupted();
}

/* One start (rotating or ring), up and/or down; appends its rows. */
static int run_branch(const cont_opts *o, int ring, cont_row *rows, size_t *nrows) {
    ds_continuation_prep prep;
    ds_status st = ds_continuation_prepare(ring ? DS_CONTINUATION_RING : DS_CONTINUATION_ROTATING,
                                           &o->r.p, o->r.p.delay.mu, o->r.p.seed, &prep);
    if (st == DS_ERR_NOT_FOUND)
        return cli_usage_error(o->r.p.a == 0.0 ? "--coupling" : "--mu",
                               "no %s state of the fixed-delay swarm at a = %g, mu = %g",
                               ring ? "ring" : "rotating", o->r.p.a, o->r.p.delay.mu);
    if (st != DS_OK)
        return cli_runtime_error("--agents: cannot prepare %zu agents: %s", o->r.p.n,
                                 ds_strerror(st));
    ds_history *h = NULL;
    int rc = 0;
    for (int dir = 0; dir < 2 && !rc; dir++) {
        if (!(o->dirs & (1 << dir)))
            continue;
        for (size_t q = 0; q < o->nsig && !rc; q++) {
            size_t idx = dir == 0 ? q : o->nsig - 1 - q;
            if (dir == 1 && (o->dirs & 1) && q == 0)
                continue; /* down after up starts from the last up step */
            ds_params p;
            step_params(o, o->sig[idx], &p); /* checked by check_steps */
            /* Each step is a new run from step index 0: its own noise path (the row's index
             * added to --noise-seed), not the previous step's again. */
            p.noise_seed += (uint64_t)*nrows;
            cont_row *row = &rows[(*nrows)++];
            ds_stop_reason why = DS_STOP_NONE;
            st = ds_continuation_step(&p, &prep, &h, o->t_step, on_step, NULL, &row->sm, &why);
            snprintf(row->branch, sizeof row->branch, "%s-%s", ring ? "ring" : "rotating",
                     dir == 0 ? "up" : "down");
            snprintf(row->direction, sizeof row->direction, "%s", dir == 0 ? "up" : "down");
            row->step = q;
            row->sigma = o->sig[idx];
            if (st != DS_OK) {
                rc = cli_runtime_error("--sigma %g: %s", o->sig[idx], ds_strerror(st));
                break;
            }
            if (!o->r.quiet)
                fprintf(stderr, "continue %s: sigma = %.4g: %s, <dr> = %.4f\n", row->branch,
                        row->sigma, ds_state_name(row->sm.state), row->sm.mean_distance);
            if (why != DS_STOP_FINISHED || cli_interrupted())
                rc = cli_runtime_error(
                    "stopped at --sigma %g (%s); nothing was written", o->sig[idx],
                    cli_interrupted() ? "interrupted" : ds_stop_reason_name(why));
        }
    }
    ds_history_free(h);
    ds_continuation_prep_free(&prep);
    return rc;
}

static int write_csv(const char *csv, const cont_row *rows, size_t nrows) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--csv", csv, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "branch,direction,step,sigma,mean_distance,state,com_speed,polarization\n");
    for (size_t q = 0; q < nrows; q++)
        fprintf(f, "%s,%s,%zu,%.17g,%.17g,%s,%.17g,%.17g\n", rows[q].branch, rows[q].direction,
                rows[q].step, rows[q].sigma, rows[q].sm.mean_distance,
                ds_state_name(rows[q].sm.state), rows[q].sm.com_speed, rows[q].sm.polarization);
    return cli_atomic_close(f, "--csv", csv, tmp, 1);
}

static void write_json(const cont_opts *o, const cont_row *rows, size_t nrows) {
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_int(&j, "N", (long long)o->r.p.n);
    cli_json_num(&j, "a", o->r.p.a);
    cli_json_num(&j, "mu", o->r.p.delay.mu);
    cli_json_num(&j, "t_step", o->t_step);
    cli_json_array(&j, "steps");
    for (size_t q = 0; q < nrows; q++) {
        cli_json_object(&j, NULL);
        cli_json_str(&j, "branch", rows[q].branch);
        cli_json_num(&j, "sigma", rows[q].sigma);
        cli_json_num(&j, "mean_distance", rows[q].sm.mean_distance);
        cli_json_str(&j, "state", ds_state_name(rows[q].sm.state));
        cli_json_num(&j, "com_speed", rows[q].sm.com_speed);
        cli_json_object_end(&j);
    }
    cli_json_array_end(&j);
    cli_json_end(&j);
}

static int run_continuation(const cont_opts *o) {
    int rc = check_steps(o);
    if (rc)
        return rc;
    cont_row *rows = calloc(2 * 2 * o->nsig, sizeof *rows); /* nsig <= 1e8: no wrap */
    if (!rows)
        return cli_runtime_error("out of memory");
    size_t nrows = 0;
    for (int start = 0; start < 2 && !rc; start++)
        if (o->starts & (1 << start))
            rc = run_branch(o, start == 1, rows, &nrows);
    if (!rc && o->csv)
        rc = write_csv(o->csv, rows, nrows);
    if (!rc && o->r.json)
        write_json(o, rows, nrows);
    free(rows);
    return rc;
}

int cmd_continue(int argc, char **argv) {
    cont_opts o;
    memset(&o, 0, sizeof o);
    cli_run_opts_default(&o.r);
    o.starts = 3;
    o.dirs = 1;
    o.t_step = 100.0;
    o.frac = 0.2;
    void *bases[] = {&o.r, &o.r, &o, &o.r, &o.r};
    int rc = cli_parse(&cli_cmd_continue, bases, argc, argv, NULL);
    if (!rc && !o.sig)
        rc = cli_parse_value(&continue_opts[0], "0:0.5:26", &o);
    double *graph = NULL; /* --graph file:PATH */
    if (!rc)
        rc = cli_graph_load(&o.r.p, o.r.graph_file, o.r.n_given, &graph);
    if (!rc)
        rc = run_continuation(&o);
    free(graph);
    cli_release(&cli_cmd_continue, bases);
    return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
}
