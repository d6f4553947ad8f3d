/*
 * cmd_meanfield.c - `delayswarm meanfield`: integrates the mean-field DDE of the centre of mass
 * (Eq. (mean_field) of the paper), reports its asymptotic state beside the closed-form
 * translating and rotating states, and writes R(t) as CSV (--csv), HDF5 (--output) and a figure
 * (--plot). In three steps: parse (the option tables and ds_meanfield_check, every refusal one
 * line naming the option), run (interruptible), report (the outputs all or nothing, mf_files,
 * then the JSON or the line on stdout).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delay_law.h"
#include "delayswarm_analysis.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "numbers.h"
#include "output_file.h"
#include "json_writer.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    const char *r0, *v0, *csv;
    double swirl;
} mf_own;

static const cli_option mf_opts[] = {
    {.name = "r0",
     .kind = CLI_STRING,
     .off = offsetof(mf_own, r0),
     .metavar = "X,Y",
     .def = "0,0",
     .help = "R(0)"},
    {.name = "v0",
     .kind = CLI_STRING,
     .off = offsetof(mf_own, v0),
     .metavar = "X,Y",
     .def = "0.1,0",
     .help = "R'(0)"},
    {.name = "swirl",
     .kind = CLI_DOUBLE,
     .off = offsetof(mf_own, swirl),
     .metavar = "E",
     .help = "adds E (sin t, 1 - cos t) to the history, so that a rotation can develop"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = offsetof(mf_own, csv),
     .metavar = "FILE",
     .help = "R(t) and R'(t): t,x,y,vx,vy"},
};
static const cli_group mf_group = {"mean field", mf_opts, CLI_COUNT(mf_opts)};
/* The output group's --plot describes simulate's figure; this one says what meanfield draws. */
static const cli_option mf_plot_opt[] = {
    {.name = "plot",
     .kind = CLI_OUTPUT,
     .off = offsetof(cli_run_opts, plot),
     .metavar = "FILE",
     .ext = ".png .svg .pdf",
     .help = "R(t) in the plane and |R'(t)| against t"},
};
static const cli_group mf_plot_group = {"output", mf_plot_opt, CLI_COUNT(mf_plot_opt)};
static const cli_use mf_uses[] = {
    {&cli_group_model, "coupling,mu,sigma,delay-min,delay-max,delay-law,history"},
    {&cli_group_integrator, NULL},
    {&cli_group_window, "window"},
    {&mf_group, NULL},
    {&cli_group_output, "output,every,json,force"},
    {&mf_plot_group, NULL},
    {&cli_group_figure, "size,all-formats"},
};

const cli_command cli_cmd_meanfield = {
    .run = cmd_meanfield,
    .name = "meanfield",
    .summary = "integrate the mean-field DDE of the centre of mass",
    .description =
        "Heun integration of R'' = (1 - |R'|^2) R' - a (R - int rho(tau) R(t - tau) dtau) with "
        "the\n"
        "Gaussian delay (location mu = tau_0, scale sigma) truncated to [delay-min, delay-max],\n"
        "or the --delay-law as given (--mu and --sigma are the Gaussian's).\n"
        "History for t < 0: R = r0 (constant) or r0 + t v0 (linear), plus the swirl. The state\n"
        "is classified over the window. --output writes /meanfield/{time,position,velocity}\n"
        "(every K-th step and the last) with /parameters and /summary attributes; --plot draws\n"
        "R(t) in the plane and |R'(t)| against t.",
    .uses = mf_uses,
    .nuses = CLI_COUNT(mf_uses),
};

typedef struct {
    ds_meanfield_params p;
    double *samples; /* an empirical law's (cli_delay_law_load), freed by cmd_meanfield */
    double t_end;
    const char *csv, *plot, *output;
    size_t every;
    int json;
    int width, height;   /* of the figure (--size); 0: its default */
    cli_figure_opts fig; /* --size, --all-formats (its strings point into argv) */
    int force;           /* --force, for --all-formats' siblings */
} mf_job;

static int parse_vec(const char *opt, const char *text, double v[2]) {
    double *vals = NULL;
    size_t n = 0;
    if (!text)
        return 0;
    int rc = cli_parse_values(opt, text, &vals, &n);
    if (rc)
        return rc; /* 2 for a bad value, 1 when out of memory */
    if (n != 2 || strchr(text, ':'))
        rc = cli_usage_error(opt, "expected X,Y, got '%s'", text);
    else
        v[0] = vals[0], v[1] = vals[1];
    free(vals);
    return rc;
}

/* Options into the job, then the library's own check; 0, CLI_HELP_SHOWN or DS_EXIT_USAGE. */
static int mf_parse(int argc, char **argv, mf_job *job) {
    cli_run_opts o;
    mf_own own = {.swirl = 0.01}; /* off the line of r0 and v0, so that a rotation can develop */
    cli_run_opts_default(&o);
    o.every = 1;
    cli_figure_opts fig = {0};
    void *bases[] = {&o, &o, &o, &own, &o, &o, &fig};
    int rc = cli_parse(&cli_cmd_meanfield, bases, argc, argv, NULL);
    if (rc)
        return rc;
    /* Two panels side by side. */
    int width, height;
    if ((rc = cli_figure_size(&fig, o.plot, 0.45, &width, &height)))
        return rc;
    ds_meanfield_params *p = &job->p;
    *p = ds_meanfield_params_default();
    p->a = o.p.a;
    p->delay = o.p.delay;
    p->dt = o.p.dt;
    p->history = o.p.history;
    p->swirl = own.swirl;
    if (o.window_given)
        p->window_t1 = o.p.window_t1, p->window_t2 = o.p.window_t2;
    if ((rc = parse_vec("--r0", own.r0, p->r0)) || (rc = parse_vec("--v0", own.v0, p->v0)))
        return rc;
    double *samples = NULL;
    if ((rc = cli_delay_law_load("--delay-law", &p->delay, o.delay_law_file, &samples, o.quiet)))
        return rc;
    *job = (mf_job){.p = *p,
                    .samples = samples,
                    .t_end = o.t_end,
                    .csv = own.csv,
                    .plot = o.plot,
                    .output = o.output,
                    .every = o.every,
                    .width = width,
                    .height = height,
                    .fig = fig,
                    .force = o.force,
                    .json = o.json};
    ds_param_id field;
    char msg[400];
    if (ds_meanfield_check(&job->p, job->t_end, &field, msg, sizeof msg) == DS_OK)
        return 0;
    const char *opt = field == DS_PARAM_NONE ? "--swirl" : cli_param_option(field);
    return cli_usage_error(opt ? opt : "--coupling", "%s", msg);
}

static int mf_interrupted(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

/* Creates and integrates; 0 (*m set) or an exit code with its one line (*m freed). */
static int mf_run(const mf_job *job, ds_meanfield **m, ds_meanfield_summary *sm) {
    ds_status st = ds_meanfield_create(&job->p, job->t_end, m);
    if (st != DS_OK)
        return cli_runtime_error("meanfield: %s", ds_strerror(st)), cli_exit_code(st);
    cli_test_point("meanfield:run");
    ds_stop_reason reason = DS_STOP_NONE;
    st = ds_meanfield_integrate_cb(*m, mf_interrupted, NULL, &reason);
    const double *R;
    double t = (double)(ds_meanfield_samples(*m, &R, NULL) - 1) * job->p.dt;
    int rc = 0;
    if (st != DS_OK)
        rc = cli_runtime_error("meanfield: %s", ds_strerror(st));
    else if (reason == DS_STOP_INTERRUPTED)
        rc = cli_runtime_error("meanfield: interrupted at t = %g; no output files were written", t);
    else if (reason == DS_STOP_DIVERGED)
        rc = cli_runtime_error("meanfield: the solution diverged at t = %g; no output files were "
                               "written",
                               t);
    else if ((st = ds_meanfield_summarize(*m, sm)) != DS_OK)
        rc = cli_runtime_error("meanfield: %s", ds_strerror(st));
    if (rc) {
        ds_meanfield_free(*m);
        *m = NULL;
    }
    return rc;
}

/* The outputs are all or nothing: --csv and --output are written to their temporaries
 * (NAME.tmp; the HDF5 writer stages its own NAME.tmp.tmp and renames it to NAME.tmp), then the
 * figure, which cannot be staged under another name (its format is taken from the extension),
 * is written last through the library's own temporary. Only when all three succeeded are the
 * temporaries renamed; if one fails, every temporary is removed and nothing appears under the
 * outputs' names; if a rename fails, the outputs already in place (the figure included) are
 * removed too, so no output of a failed run is left as if it had succeeded. */
typedef struct {
    const char *option, *path;
    char *tmp; /* NULL: not staged */
} mf_staged;

static int mf_stage_csv(const mf_job *job, const ds_meanfield *m, mf_staged *sf) {
    FILE *f = cli_atomic_open("--csv", job->csv, &sf->tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    const double *R, *V;
    size_t n = ds_meanfield_samples(m, &R, &V);
    fprintf(f, "t,x,y,vx,vy\n");
    for (size_t k = 0; k < n; k++)
        fprintf(f, "%.10g,%.17g,%.17g,%.17g,%.17g\n", (double)k * job->p.dt, R[2 * k], R[2 * k + 1],
                V[2 * k], V[2 * k + 1]);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return cli_runtime_error("--csv: writing '%s' failed", job->csv);
    return 0;
}

static int mf_stage_h5(const mf_job *job, const ds_meanfield *m, mf_staged *sf) {
    size_t len = strlen(job->output) + 5;
    if (!(sf->tmp = malloc(len)))
        return cli_runtime_error("out of memory");
    snprintf(sf->tmp, len, "%s.tmp", job->output);
    ds_status st = ds_meanfield_write_h5(m, sf->tmp, job->every);
    return st == DS_OK ? 0 : cli_runtime_error("%s: %s", job->output, ds_strerror(st));
}

/* Renames every staged file (ok) or removes them; 0 or the exit code of the first failure. */
static int mf_commit(mf_staged *sf, size_t n, const char *plot, int ok) {
    size_t done = 0;
    int rc = 0;
    for (; ok && done < n; done++)
        if (sf[done].tmp && rename(sf[done].tmp, sf[done].path) != 0) {
            rc = cli_runtime_error("%s: cannot rename to '%s': %s; no output of this run was "
                                   "kept",
                                   sf[done].option, sf[done].path, strerror(errno));
            break;
        }
    for (size_t q = 0; q < n; q++) {
        if (sf[q].tmp && (q >= done || rc))
            unlink(q < done ? sf[q].path : sf[q].tmp);
        free(sf[q].tmp);
    }
    if (rc && plot)
        unlink(plot);
    return rc;
}

/* The figure of --plot, for its other formats (--all-formats). */
static ds_status mf_draw(const char *path, int width, int height, const void *ctx) {
    return ds_plot_meanfield(path, ctx, width, height);
}

static int mf_files(const mf_job *job, const ds_meanfield *m) {
    mf_staged sf[2] = {{"--csv", job->csv, NULL}, {"--output", job->output, NULL}};
    int rc = 0;
    ds_status st;
    if (job->csv)
        rc = mf_stage_csv(job, m, &sf[0]);
    if (!rc && job->output)
        rc = mf_stage_h5(job, m, &sf[1]);
    cli_test_point("meanfield:staged");
    if (!rc && cli_interrupted())
        rc = cli_runtime_error("meanfield: interrupted; no output files were written");
    if (!rc && job->plot &&
        (st = ds_plot_meanfield(job->plot, m, job->width, job->height)) != DS_OK)
        rc = cli_runtime_error("%s: %s", job->plot, ds_strerror(st));
    if (!rc) /* a refused sibling takes the figure (cli_figure_siblings) and the other outputs */
        rc = cli_figure_siblings(&job->fig, job->plot, 0.45, job->force, mf_draw, m);
    int crc = mf_commit(sf, 2, rc ? NULL : job->plot, rc == 0);
    return rc ? rc : crc;
}

static void mf_json(const mf_job *job, const ds_meanfield_summary *sm) {
    const ds_meanfield_params *p = &job->p;
    double freq[8], rad[8];
    size_t nrot = 0;
    ds_meanfield_rotating_states(p->a, &p->delay, 8, freq, rad, &nrot);
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_num(&j, "a", p->a);
    if (p->delay.kind == DS_DELAY_TRUNC_GAUSS || p->delay.kind == DS_DELAY_FIXED) {
        cli_json_num(&j, "mu", p->delay.mu);
        cli_json_str(&j, "mu_is", "tau_0 (location of the truncated Gaussian)");
        cli_json_num(&j, "sigma", p->delay.sigma);
    } else {
        /* A law as given (no shift): its mean and standard deviation. */
        cli_json_num(&j, "mu", ds_delay_dist_mean(&p->delay));
        cli_json_str(&j, "mu_is", "E[tau] (the mean of the delay law)");
        cli_json_num(&j, "sigma", sqrt(ds_delay_dist_variance(&p->delay)));
    }
    char spec[256];
    cli_delay_law_describe(&p->delay, spec, sizeof spec);
    cli_json_str(&j, "delay_law", spec);
    cli_json_num(&j, "mean_delay", ds_delay_dist_mean(&p->delay));
    cli_json_num(&j, "dt", p->dt);
    cli_json_num(&j, "t_end", job->t_end);
    cli_json_str(&j, "stop_reason", "finished");
    cli_json_num(&j, "window_t1", sm->t1);
    cli_json_num(&j, "window_t2", sm->t2);
    cli_json_str(&j, "state", ds_state_name(sm->state));
    cli_json_num(&j, "speed", sm->speed);
    cli_json_num(&j, "radius", sm->radius);
    cli_json_num(&j, "frequency", sm->frequency);
    cli_json_object(&j, "closed_form");
    cli_json_num(&j, "translating_speed", ds_meanfield_translating_speed(p->a, &p->delay));
    cli_json_array(&j, "rotating");
    for (size_t k = 0; k < nrot; k++) {
        cli_json_object(&j, NULL);
        cli_json_num(&j, "frequency", freq[k]);
        cli_json_num(&j, "radius", rad[k]);
        cli_json_object_end(&j);
    }
    cli_json_array_end(&j);
    cli_json_num(&j, "global_bifurcation_a", ds_meanfield_global_coupling(&p->delay));
    cli_json_object_end(&j);
    cli_json_end(&j);
}

int cmd_meanfield(int argc, char **argv) {
    mf_job job = {.samples = NULL};
    int rc = mf_parse(argc, argv, &job);
    if (rc) {
        free(job.samples);
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    }
    ds_meanfield *m = NULL;
    ds_meanfield_summary sm;
    if ((rc = mf_run(&job, &m, &sm))) {
        free(job.samples);
        return rc;
    }
    rc = mf_files(&job, m);
    if (!rc && job.json)
        mf_json(&job, &sm);
    else if (!rc)
        printf("state %s: speed %.6g, radius %.6g, frequency %.6g (window %g..%g)\n",
               ds_state_name(sm.state), sm.speed, sm.radius, sm.frequency, sm.t1, sm.t2);
    ds_meanfield_free(m);
    free(job.samples);
    return rc;
}
