/*
 * cmd_wave.c - `delayswarm wave`: the rotating wave of one delay realisation by Newton (the
 * library's ds_wave_find, docs/analysis.md "Rotating waves"), from the collapsed mean-field
 * start, the splay ring, a run's end state (--state FILE, the CSV of `simulate --final`) or a run
 * made here (--start run: the model from its initial condition to --t-end); and with
 * --continue PARAM its continuation from the model's value of PARAM to --to. Output: a summary
 * on stderr (or --json on stdout), the wave as a CSV (--output: x,y,vx,vy,omega of every agent
 * at t = 0 on the wave, c + rho_i, omega J rho_i and omega, for `simulate --history wave:FILE`;
 * or --output FILE.h5: the wave, its spectrum and its continuation, ds_wave_write_h5, an existing
 * file replaced only if it is a wave file of delayswarm), the continuation's points as a CSV
 * (--csv). A start that does not converge exits 1 with the last residual; bad input exits 2
 * naming the option. SIGINT/SIGTERM: exit 1 with one line within a poll of the library (Newton,
 * the spectrum, the continuation, the run of --start run), nothing written: the outputs are
 * all-or-none (docs/analysis.md).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delay_law.h"
#include "delayswarm_analysis.h"
#include "graph_spec.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "output_file.h"
#include "json_writer.h"
#include "progress.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int start;           /* ds_wave_start, or START_RUN */
    const char *state;   /* --state FILE */
    int cont;            /* -1: none, else ds_wave_cont_param */
    double to;           /* --to */
    size_t points;       /* --points */
    double tol;          /* --tol */
    size_t max_iter;     /* --max-iter */
    const char *out_csv; /* --output */
    const char *cont_csv;
    size_t roots; /* --roots: 0 no spectrum */
    size_t every; /* --stability-every */
} wave_own;

enum { START_RUN = 100 };

#define OWN(field) offsetof(wave_own, field)

static const char *const start_names[] = {"collapsed", "splay", "state", "run", NULL};
static const int start_values[] = {DS_WAVE_START_COLLAPSED, DS_WAVE_START_SPLAY,
                                   DS_WAVE_START_STATE, START_RUN};
static const char *const cont_names[] = {"none", "sigma", "a", "mu", "N", NULL};
static const int cont_values[] = {-1, DS_WAVE_CONT_SIGMA, DS_WAVE_CONT_A, DS_WAVE_CONT_MU,
                                  DS_WAVE_CONT_N};

static const cli_option wave_opts[] = {
    {.name = "start",
     .kind = CLI_CHOICE,
     .off = OWN(start),
     .metavar = "S",
     .choices = start_names,
     .choice_values = start_values,
     .help = "collapsed (the mean field's rotating solution), splay (one\n"
             "ring, one direction), state (--state FILE) or run (the model\n"
             "run to --t-end here, its end state)"},
    {.name = "state",
     .kind = CLI_INPUT,
     .off = OWN(state),
     .metavar = "FILE",
     .help = "a run's end state, x,y,vx,vy per agent (simulate --final);\n"
             "implies --start state"},
    {.name = "continue",
     .kind = CLI_CHOICE,
     .off = OWN(cont),
     .metavar = "P",
     .choices = cont_names,
     .choice_values = cont_values,
     .help = "continue the wave in sigma, a, mu or N from the model's value\n"
             "(--sigma, --coupling, --mu, --agents) to --to"},
    {.name = "to",
     .kind = CLI_DOUBLE,
     .range = CLI_GE(0),
     .off = OWN(to),
     .metavar = "X",
     .help = "the continuation's end"},
    {.name = "points",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(2, 1000000),
     .off = OWN(points),
     .metavar = "K",
     .help = "points over the range (the step is at most the range / (K - 1))"},
    {.name = "tol",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = OWN(tol),
     .metavar = "T",
     .help = "Newton's tolerance on max |residual|"},
    {.name = "max-iter",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, DS_WAVE_MAX_ITER),
     .off = OWN(max_iter),
     .metavar = "K",
     .help = "Newton's iterations at most"},
    {.name = "roots",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(0, DS_WAVE_SPECTRUM_MAX_ROOTS),
     .off = OWN(roots),
     .metavar = "K",
     .help = "the rightmost K roots of the linearisation and the certified\n"
             "count of unstable ones (ds_wave_spectrum), at the wave and at\n"
             "every point of a continuation (then its Hopf points and where\n"
             "the wave stops being stable); 0: none"},
    {.name = "stability-every",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, 1000000),
     .off = OWN(every),
     .metavar = "K",
     .help = "the spectrum at every K-th point of a continuation only (and at\n"
             "folds; a Hopf point is still refined by bisection)"},
    {.name = "output",
     .kind = CLI_OUTPUT,
     .off = OWN(out_csv),
     .metavar = "FILE",
     .ext = ".csv .h5",
     .help = "the wave: FILE.csv, x,y,vx,vy,omega of each agent at t = 0,\n"
             "for simulate --history wave:FILE; or FILE.h5, the wave, its\n"
             "spectrum and its continuation (an existing .h5 is replaced only\n"
             "if it is a wave file of delayswarm)"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = OWN(cont_csv),
     .metavar = "FILE.csv",
     .ext = ".csv",
     .help = "the continuation, one row per point: param,omega,com_radius,\n"
             "mean_distance,radius,residual,fold"},
};
static const cli_group wave_group = {"wave", wave_opts, CLI_COUNT(wave_opts)};
static const cli_use wave_uses[] = {
    {&cli_group_model,
     "agents,coupling,mu,sigma,delay-law,delay-min,delay-max,asymmetric-draws,delay-draws,alpha,"
     "beta,repulsion,repulsion-length,repulsion-delayed,graph,graph-seed,normalize,switch-rate,"
     "modulation,noise,signal-speed,signal-explicit,signal-range,box,initial-velocity,seed,"
     "delay-seed"},
    {&cli_group_integrator, "dt,t-end"},
    {&wave_group, NULL},
    {&cli_group_output, "json,quiet,force"},
};

const cli_command cli_cmd_wave = {
    .run = cmd_wave,
    .name = "wave",
    .summary = "the rotating wave of one delay realisation, and its continuation",
    .description =
        "Newton on the co-rotating equations of a rotating wave r_i(t) = c + R(omega t) rho_i\n"
        "for the model's delay realisation (the simulator's delays and graph), with the exact\n"
        "Jacobian and a phase condition (docs/analysis.md, \"Rotating waves\"). Reports omega,\n"
        "the COM radius, the spread <dr>, the residual and the Newton history; with --continue\n"
        "the branch by pseudo-arclength, its folds and where it ceases. With --signal-speed the\n"
        "wave's delays tau0 + |rho_i - R(-omega tau) rho_j| / c are solved with it (refused\n"
        "where an agent moves as fast as the signal, or a signal travels farther than\n"
        "--signal-range). Switching delays, modulation and noise have no rotating wave: refused.",
    .uses = wave_uses,
    .nuses = CLI_COUNT(wave_uses),
};

/* The library's cancel callback (Newton, the spectrum, the continuation, the run's set-up): a
 * caught SIGINT or SIGTERM. */
static int wave_cancel(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

static int wave_step_cancel(void *ctx, const ds_swarm *s) {
    (void)s;
    return wave_cancel(ctx);
}

/* The start: a run of the model to t_end, or the --state file; into state (n*4, malloc'ed). */
static int start_state(const cli_run_opts *r, const wave_own *w, double **state) {
    if (w->start == START_RUN) {
        if (cli_check_params(&r->p, r->t_end, NULL))
            return DS_EXIT_USAGE;
        ds_swarm *s = NULL;
        ds_stop_reason why = DS_STOP_FINISHED;
        ds_status st = ds_swarm_create_cb(&r->p, wave_cancel, NULL, &s);
        if (st == DS_OK)
            st = ds_swarm_integrate(s, r->t_end, wave_step_cancel, NULL, &why);
        if (st == DS_OK && why == DS_STOP_INTERRUPTED)
            st = DS_ERR_INTERRUPTED;
        double *x = malloc(4 * r->p.n * sizeof *x), *rv = malloc(4 * r->p.n * sizeof *rv);
        if (st == DS_OK && x && rv) {
            ds_swarm_positions(s, rv);
            ds_swarm_velocities(s, rv + 2 * r->p.n);
            for (size_t i = 0; i < r->p.n; i++)
                for (int c = 0; c < 2; c++) {
                    x[4 * i + c] = rv[2 * i + c];
                    x[4 * i + 2 + c] = rv[2 * r->p.n + 2 * i + c];
                }
        }
        ds_swarm_free(s);
        free(rv);
        if (st != DS_OK || !x) {
            free(x);
            if (st == DS_ERR_INTERRUPTED)
                return cli_runtime_error("wave: interrupted during --start run; nothing was "
                                         "written");
            return cli_runtime_error("--start run: the run failed: %s", ds_strerror(st));
        }
        *state = x;
        return 0;
    }
    size_t rows = 0;
    char msg[512];
    ds_status st = ds_csv_read(w->state, 4, state, &rows, NULL, msg, sizeof msg);
    if (st != DS_OK)
        return cli_usage_error("--state", "%s", msg);
    if (rows != r->p.n) {
        free(*state);
        *state = NULL;
        return cli_usage_error("--state", "%s has %zu agents, the model %zu (--agents)", w->state,
                               rows, r->p.n);
    }
    return 0;
}

static int write_wave_csv(const char *path, const ds_wave *w) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--output", path, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "x,y,vx,vy,omega\n");
    for (size_t i = 0; i < w->n; i++) {
        const double x = w->rho[2 * i], y = w->rho[2 * i + 1];
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", w->center[0] + x, w->center[1] + y,
                -w->omega * y, w->omega * x, w->omega);
    }
    return cli_atomic_close(f, "--output", path, tmp, 1);
}

/* --output FILE.h5: the wave, the spectrum (NULL: none) and the continuation (NULL: none). */
static int write_wave_h5(const char *path, const ds_params *p, const ds_wave *w, const char *start,
                         const ds_wave_spectrum_result *spec, const ds_wave_cont_result *cr,
                         const char *param) {
    char msg[512] = "";
    ds_status st = ds_wave_write_h5(path, p, w, start, spec, cr, param, msg, sizeof msg);
    if (st == DS_ERR_FORMAT)
        return cli_usage_error("--output", "%s", msg);
    return st == DS_OK ? 0 : cli_runtime_error("--output: %s", msg);
}

static void wave_json_body(cli_json *j, const ds_wave *w) {
    cli_json_num(j, "omega", w->omega);
    cli_json_num(j, "com_radius", w->com_radius);
    cli_json_num(j, "mean_distance", w->mean_distance);
    cli_json_num(j, "radius", w->radius);
    cli_json_num(j, "speed", fabs(w->omega) * w->radius);
    cli_json_num(j, "residual", w->residual);
    cli_json_int(j, "iterations", (long long)w->iterations);
    cli_json_array(j, "history");
    for (size_t k = 0; k <= w->iterations; k++)
        cli_json_num(j, NULL, w->history[k]);
    cli_json_array_end(j);
    cli_json_array(j, "center");
    cli_json_num(j, NULL, w->center[0]);
    cli_json_num(j, NULL, w->center[1]);
    cli_json_array_end(j);
}

/* The spectrum of a wave: res (heap) filled; DS_OK, DS_ERR_INTERRUPTED (a signal) or the
 * library's status. */
static ds_status spectrum_of(const ds_wave_system *sys, const ds_wave *w, size_t roots,
                             ds_wave_spectrum_result *res, char *msg, size_t len) {
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = roots;
    ds_stop_reason why = DS_STOP_FINISHED;
    ds_status st =
        ds_wave_spectrum(sys, w->rho, w->omega, &sp, res, NULL, wave_cancel, NULL, &why, msg, len);
    return st == DS_OK && why == DS_STOP_INTERRUPTED ? DS_ERR_INTERRUPTED : st;
}

typedef struct {
    size_t roots;
    ds_wave_spectrum_result *res;
} stab_ctx;

/* The continuation's stability callback: the certified count and the rightmost non-trivial
 * root. */
static ds_status stability_cb(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                              ds_wave_stability *out) {
    const stab_ctx *sc = ctx;
    ds_status st = spectrum_of(sys, w, sc->roots, sc->res, NULL, 0);
    if (st != DS_OK)
        return st;
    out->unstable = sc->res->unstable;
    out->re = out->im = NAN;
    for (size_t k = 0; k < sc->res->count; k++)
        if (sc->res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL) {
            out->re = creal(sc->res->root[k].lambda);
            out->im = fabs(cimag(sc->res->root[k].lambda));
            break;
        }
    return DS_OK;
}

static void spectrum_json(cli_json *j, const ds_wave_spectrum_result *res) {
    cli_json_object(j, "spectrum");
    cli_json_int(j, "unstable", res->unstable);
    cli_json_array(j, "roots");
    for (size_t k = 0; k < res->count; k++) {
        cli_json_object(j, NULL);
        cli_json_num(j, "re", creal(res->root[k].lambda));
        cli_json_num(j, "im", cimag(res->root[k].lambda));
        cli_json_int(j, "multiplicity", res->root[k].multiplicity);
        cli_json_str(j, "kind",
                     res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL ? "nontrivial"
                     : res->root[k].kind == DS_WAVE_ROOT_ROTATION ? "rotation"
                                                                  : "translation");
        cli_json_object_end(j);
    }
    cli_json_array_end(j);
    cli_json_object_end(j);
}

static void print_spectrum(const ds_wave_spectrum_result *res) {
    fprintf(stderr, "spectrum: %d unstable non-trivial roots (certified)", res->unstable);
    for (size_t k = 0, shown = 0; k < res->count && shown < 4; k++)
        if (res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL)
            fprintf(stderr, "%s%.6g%+.6gi", shown++ ? ", " : "; rightmost ",
                    creal(res->root[k].lambda), cimag(res->root[k].lambda));
    fprintf(stderr, "\n");
}

static int write_cont_csv(const char *path, const ds_wave_cont_result *r) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--csv", path, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "param,omega,com_radius,mean_distance,radius,residual,fold,unstable,re,im\n");
    for (size_t k = 0; k < r->npoints; k++) {
        const ds_wave_cont_point *p = &r->points[k];
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.3g,%d,%d,%.17g,%.17g\n", p->param, p->omega,
                p->com_radius, p->mean_distance, p->radius, p->residual, p->fold,
                p->has_stability ? p->unstable : -1, p->has_stability ? p->re : NAN,
                p->has_stability ? p->im : NAN);
    }
    return cli_atomic_close(f, "--csv", path, tmp, 1);
}

static void print_summary(const ds_wave *w, const char *start) {
    fprintf(stderr,
            "wave from the %s start: omega = %.10g, COM radius %.6g, <dr> = %.6g, radius %.6g, "
            "residual %.2g after %zu Newton iterations\n",
            start, w->omega, w->com_radius, w->mean_distance, w->radius, w->residual,
            w->iterations);
}

static void print_cont(const ds_wave_cont_result *r, const char *name) {
    fprintf(stderr, "continuation in %s: %zu points, %s at %s = %.6g", name, r->npoints,
            ds_wave_cont_end_name(r->end), name, r->points[r->npoints - 1].param);
    for (size_t k = 0; k < r->nfolds; k++)
        fprintf(stderr, "%s%.8g", k ? ", " : "; folds at ", r->folds[k]);
    for (size_t k = 0; k < r->nhopf; k++)
        fprintf(stderr, "%s%.8g", k ? ", " : "; Hopf points at ", r->hopf[k]);
    if (r->npoints && r->points[0].has_stability) {
        if (r->loss == DS_WAVE_LOSS_NONE)
            fprintf(stderr, "; stable at every point with a spectrum");
        else
            fprintf(stderr, "; stability lost (%s) at %s = %.8g", ds_wave_loss_name(r->loss), name,
                    r->param_c);
    }
    fprintf(stderr, "\n");
}

static void cont_json(cli_json *j, const ds_wave_cont_result *r, const char *name) {
    cli_json_object(j, "continuation");
    cli_json_str(j, "param", name);
    cli_json_str(j, "end", ds_wave_cont_end_name(r->end));
    cli_json_str(j, "loss", ds_wave_loss_name(r->loss));
    cli_json_num(j, "param_c", r->param_c);
    cli_json_array(j, "folds");
    for (size_t k = 0; k < r->nfolds; k++)
        cli_json_num(j, NULL, r->folds[k]);
    cli_json_array_end(j);
    cli_json_array(j, "hopf");
    for (size_t k = 0; k < r->nhopf; k++)
        cli_json_num(j, NULL, r->hopf[k]);
    cli_json_array_end(j);
    cli_json_array(j, "points");
    for (size_t k = 0; k < r->npoints; k++) {
        cli_json_object(j, NULL);
        cli_json_num(j, "param", r->points[k].param);
        cli_json_num(j, "omega", r->points[k].omega);
        cli_json_num(j, "com_radius", r->points[k].com_radius);
        cli_json_num(j, "mean_distance", r->points[k].mean_distance);
        cli_json_bool(j, "fold", r->points[k].fold);
        if (r->points[k].has_stability) {
            cli_json_int(j, "unstable", r->points[k].unstable);
            cli_json_num(j, "re", r->points[k].re);
            cli_json_num(j, "im", r->points[k].im);
        }
        cli_json_object_end(j);
    }
    cli_json_array_end(j);
    cli_json_object_end(j);
}

static int run_continuation(const cli_run_opts *r, const wave_own *o, const ds_wave *w,
                            ds_wave_spectrum_result *spec, ds_wave_cont_result *res) {
    ds_wave_cont_options co = ds_wave_cont_options_default();
    stab_ctx sc = {o->roots, spec};
    co.stability_every = o->every;
    if (o->roots > 0) {
        co.stability = stability_cb;
        co.stability_ctx = &sc;
    }
    co.param = (ds_wave_cont_param)o->cont;
    co.from = ds_wave_cont_value(&r->p, (ds_wave_cont_param)o->cont);
    co.to = o->to;
    co.points = o->points;
    co.newton.tol = o->tol;
    co.newton.max_iter = o->max_iter;
    co.cancel = wave_cancel;
    char msg[512] = "";
    ds_status st = ds_wave_continue(&r->p, w, &co, res, msg, sizeof msg);
    if (st == DS_ERR_INVALID)
        return cli_usage_error("--continue", "%s", msg);
    if (st == DS_OK && res->end == DS_WAVE_END_INTERRUPTED)
        return cli_runtime_error("wave: interrupted after %zu points of the continuation; "
                                 "nothing was written",
                                 res->npoints);
    if (st != DS_OK)
        return cli_runtime_error("--continue %s: %s", cont_names[o->cont + 1], msg);
    return 0;
}

/* Everything after parsing: the system, the start, Newton, the continuation, the outputs. */
static int wave_run(const cli_run_opts *r, const wave_own *o) {
    ds_wave_system sys;
    ds_param_id field = DS_PARAM_NONE;
    char msg[512] = "";
    ds_status st = ds_wave_system_from_params(&r->p, &sys, &field, msg, sizeof msg);
    if (st == DS_ERR_INVALID) {
        const char *opt = cli_param_option(field);
        return cli_usage_error(opt ? opt : "--agents", "%s", msg);
    }
    if (st != DS_OK)
        return cli_runtime_error("wave: %s", msg[0] ? msg : ds_strerror(st));
    double *state = NULL;
    int rc = 0;
    /* Another program's file under --output FILE.h5 is refused before any work (exit 2). */
    if (o->out_csv && cli_has_ext(o->out_csv, ".h5") &&
        ds_wave_h5_replaceable(o->out_csv, msg, sizeof msg) != DS_OK)
        rc = cli_usage_error("--output", "%s", msg);
    if (!rc && (o->start == START_RUN || o->start == DS_WAVE_START_STATE))
        rc = start_state(r, o, &state);
    ds_wave w = {0};
    ds_wave_cont_result cr = {0};
    const ds_wave_options opt = {.tol = o->tol, .max_iter = o->max_iter, .cancel = wave_cancel};
    const ds_wave_start kind =
        o->start == START_RUN ? DS_WAVE_START_STATE : (ds_wave_start)o->start;
    const char *start_name = o->start == START_RUN ? "run" : ds_wave_start_name(kind);
    if (!rc && (st = ds_wave_find(&sys, kind, state, &opt, &w, msg, sizeof msg)) != DS_OK)
        rc = st == DS_ERR_INVALID ? cli_usage_error("--start", "%s", msg)
             : st == DS_ERR_INTERRUPTED
                 ? cli_runtime_error("wave: %s; nothing was written", msg)
                 : cli_runtime_error("wave from the %s start: %s", start_name, msg);
    ds_wave_spectrum_result *spec = o->roots ? malloc(sizeof *spec) : NULL;
    int have_spec = 0;
    if (!rc && o->roots && !spec)
        rc = cli_runtime_error("out of memory");
    if (!rc && spec) {
        st = spectrum_of(&sys, &w, o->roots, spec, msg, sizeof msg);
        if (st == DS_ERR_INVALID)
            rc = cli_usage_error(strncmp(msg, "signal speed", 12) == 0 ? "--signal-speed"
                                 : r->p.repulsion > 0                  ? "--repulsion"
                                                                       : "--roots",
                                 "%s", msg);
        else if (st == DS_ERR_INTERRUPTED)
            rc = cli_runtime_error("wave: interrupted in the spectrum; nothing was written");
        else if (st != DS_OK && !r->quiet && !r->json)
            fprintf(stderr, "spectrum: not certified: %s\n", msg);
        have_spec = st == DS_OK;
    }
    ds_wave_spectrum_result *cspec = o->roots && o->cont >= 0 ? malloc(sizeof *cspec) : NULL;
    if (!rc && o->roots && o->cont >= 0 && !cspec)
        rc = cli_runtime_error("out of memory");
    if (!rc && o->cont >= 0)
        rc = run_continuation(r, o, &w, cspec, &cr);
    free(cspec);
    if (!rc && cli_interrupted()) /* a signal after the last poll: still nothing written */
        rc = cli_runtime_error("wave: interrupted; nothing was written");
    const int h5 = o->out_csv && cli_has_ext(o->out_csv, ".h5");
    if (!rc && o->out_csv && !h5)
        rc = write_wave_csv(o->out_csv, &w);
    else if (!rc && h5)
        rc =
            write_wave_h5(o->out_csv, &r->p, &w, start_name, have_spec ? spec : NULL,
                          o->cont >= 0 ? &cr : NULL, o->cont >= 0 ? cont_names[o->cont + 1] : NULL);
    if (!rc && o->cont_csv && o->cont >= 0)
        rc = write_cont_csv(o->cont_csv, &cr);
    if (!rc && r->json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_int(&j, "N", (long long)r->p.n);
        cli_json_str(&j, "start", start_name);
        wave_json_body(&j, &w);
        if (have_spec)
            spectrum_json(&j, spec);
        if (o->cont >= 0)
            cont_json(&j, &cr, cont_names[o->cont + 1]);
        cli_json_end(&j);
    } else if (!rc && !r->quiet) {
        print_summary(&w, start_name);
        if (have_spec)
            print_spectrum(spec);
        if (o->cont >= 0)
            print_cont(&cr, cont_names[o->cont + 1]);
    }
    free(spec);
    ds_wave_cont_result_release(&cr);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
    free(state);
    return rc;
}

int cmd_wave(int argc, char **argv) {
    cli_run_opts r;
    cli_run_opts_default(&r);
    r.t_end = 300.0;
    wave_own o = {.start = DS_WAVE_START_COLLAPSED,
                  .cont = -1,
                  .to = NAN,
                  .points = 100,
                  .roots = 20,
                  .every = 1};
    const ds_wave_options def = ds_wave_options_default();
    o.tol = def.tol;
    o.max_iter = def.max_iter;
    void *bases[] = {&r, &r, &o, &r};
    double *samples = NULL, *graph = NULL;
    int rc = cli_parse(&cli_cmd_wave, bases, argc, argv, NULL);
    if (rc)
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    if (o.state && o.start == DS_WAVE_START_COLLAPSED)
        o.start = DS_WAVE_START_STATE;
    if (o.start == DS_WAVE_START_STATE && !o.state)
        rc = cli_usage_error("--start", "state needs --state FILE");
    else if (o.state && o.start != DS_WAVE_START_STATE)
        rc = cli_usage_error("--state", "only with --start state");
    else if (o.cont >= 0 && isnan(o.to))
        rc = cli_usage_error("--continue", "needs --to, the continuation's end");
    else if (o.cont < 0 && !isnan(o.to))
        rc = cli_usage_error("--to", "only with --continue");
    if (!rc)
        rc = cli_delay_law_load("--delay-law", &r.p.delay, r.delay_law_file, &samples,
                                r.quiet || r.json);
    if (!rc)
        rc = cli_delay_law_moments(&r.p.delay, r.mu_given, r.p.delay.mu, r.sigma_given,
                                   r.p.delay.sigma);
    if (!rc)
        rc = cli_graph_load(&r.p, r.graph_file, r.n_given, &graph);
    if (!rc)
        rc = wave_run(&r, &o);
    free(samples);
    free(graph);
    cli_release(&cli_cmd_wave, bases);
    return rc;
}
