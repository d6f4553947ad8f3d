/*
 * options_tables.c - what the option tables declare (see options.h): the shared option groups
 * (model, integrator, window/classification, output, parallelism) with their defaults, the one
 * registry of commands. The parser that reads the tables is options.c; the option of each
 * ds_params field is param_option.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delay_law.h"
#include "graph_spec.h"
#include "options.h"
#include "output_file.h"
#include "errors.h"
#include "spec.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
/* ---------------------------------------------------------------- the shared groups */

void cli_run_opts_default(cli_run_opts *r) {
    memset(r, 0, sizeof *r);
    r->p = ds_params_default();
    r->cp = ds_classify_params_default();
    r->t_end = 300.0;
    r->every = 10;
}

#define RUN(field) offsetof(cli_run_opts, field)

/* --history KIND: the kinds of ds_history_kind, and wave:FILE (cli/wave_history.h). */
static const cli_spec_row history_rows[] = {
    {"constant", DS_HISTORY_CONSTANT, {{NULL, 0, CLI_KEY_DOUBLE}}, NULL},
    {"linear", DS_HISTORY_LINEAR, {{NULL, 0, CLI_KEY_DOUBLE}}, NULL},
    {"zero", DS_HISTORY_ZERO, {{NULL, 0, CLI_KEY_DOUBLE}}, NULL},
    {"wave", DS_HISTORY_CALLBACK, {{NULL, 0, CLI_KEY_DOUBLE}}, ""},
};
static const cli_spec_table history_spec = {
    "history", history_rows, CLI_COUNT(history_rows), sizeof(ds_history_kind), 0, NULL};
static const char *const draws_names[] = {"pair", "ordered", "receiver", NULL};
static const int draws_values[] = {0, 1, 2}; /* ds_params.asymmetric_draws */

static const char *const normalize_names[] = {"n", "degree", NULL};
static const int normalize_values[] = {DS_NORMALIZE_N, DS_NORMALIZE_DEGREE};
static const char *const velocity_names[] = {"rest", "unit", "uniform", NULL};
static const int velocity_values[] = {DS_VELOCITY_REST, DS_VELOCITY_UNIT, DS_VELOCITY_UNIFORM};
static const char *const noise_kind_names[] = {"velocity", "heading", NULL};
static const int noise_kind_values[] = {DS_NOISE_VELOCITY, DS_NOISE_HEADING};

static const cli_option model_opts[] = {
    {.name = "agents",
     .letter = 'N',
     .kind = CLI_SIZE,
     .range = CLI_R_AGENTS,
     .off = RUN(p.n),
     .given = CLI_GIVEN(cli_run_opts, n_given),
     .metavar = "N",
     .help = "agents"},
    {.name = "coupling",
     .letter = 'a',
     .kind = CLI_DOUBLE,
     .range = CLI_R_COUPLING,
     .off = RUN(p.a),
     .metavar = "A",
     .help = "coupling a"},
    {.name = CLI_PARAM(mu),
     .kind = CLI_DOUBLE,
     .range = CLI_R_MU,
     .off = RUN(p.delay.mu),
     .given = CLI_GIVEN(cli_run_opts, mu_given),
     .metavar = "M",
     .help = "tau_0, location of the delay Gaussian; another --delay-law: its mean"},
    {.name = CLI_PARAM(sigma),
     .kind = CLI_DOUBLE,
     .range = CLI_R_SIGMA,
     .off = RUN(p.delay.sigma),
     .given = CLI_GIVEN(cli_run_opts, sigma_given),
     .metavar = "S",
     .help = "tau_1, its scale; 0 = every pair has tau = mu;\n"
             "another --delay-law: its standard deviation"},
    {.name = CLI_PARAM(delay_min),
     .kind = CLI_DOUBLE,
     .range = CLI_R_DELAY_MIN,
     .off = RUN(p.delay.lower),
     .metavar = "T",
     .help = "truncation of the delays, lower bound"},
    {.name = CLI_PARAM(delay_max),
     .kind = CLI_DOUBLE,
     .range = CLI_R_DELAY_MAX,
     .off = RUN(p.delay.upper),
     .metavar = "T",
     .help = "upper bound"},
    {.name = CLI_PARAM(delay_law),
     .kind = CLI_SPEC,
     .spec = &cli_delay_law_spec,
     .off = RUN(p.delay),
     .off2 = RUN(delay_law_file),
     .given = CLI_GIVEN(cli_run_opts, delay_law_given),
     .metavar = "SPEC",
     .def = "gauss",
     .help = "law of the delays: gauss (with --mu, --sigma, --delay-min/max), fixed,\n"
             "uniform:lo=,hi=  gamma:shape=,scale=,shift=  lognormal:m=,s=,shift=\n"
             "exponential:mean=,shift=  mixture:w=,mu1=,sigma1=,mu2=,sigma2=\n"
             "empirical:file=PATH (measured delays, one per line)"},
    {.name = "delay-draws",
     .kind = CLI_CHOICE,
     .off = RUN(p.asymmetric_draws),
     .metavar = "HOW",
     .choices = draws_names,
     .choice_values = draws_values,
     .help = "pair: one delay per pair, tau_ij = tau_ji (the paper); ordered:\n"
             "tau_ij and tau_ji independent; receiver: one per receiver, tau_ij = tau_i\n"
             "for every j; with --asymmetric-draws the last one given wins"},
    {.name = CLI_PARAM(asymmetric_draws),
     .kind = CLI_FLAG,
     .off = RUN(p.asymmetric_draws),
     .help = "draw tau_ij and tau_ji independently (default: one per pair);\n"
             "--asymmetric-draws is --delay-draws ordered"},
    {.name = CLI_PARAM(graph),
     .kind = CLI_SPEC,
     .spec = &cli_graph_spec,
     .off = RUN(p),
     .off2 = RUN(graph_file),
     .metavar = "SPEC",
     .def = "all",
     .help = "who hears whom: all, er:p=P, ws:k=K,beta=B (Watts-Strogatz),\n"
             "regular:k=K, file:PATH (N x N adjacency, 0/1 or weighted)"},
    {.name = CLI_PARAM(graph_seed),
     .kind = CLI_U64,
     .off = RUN(p.graph_seed),
     .metavar = "K",
     .help = "the random graph's own seed"},
    {.name = CLI_PARAM(normalize),
     .kind = CLI_CHOICE,
     .off = RUN(p.normalize),
     .metavar = "HOW",
     .choices = normalize_names,
     .choice_values = normalize_values,
     .help = "coupling a/N (n, the paper) or a/k_i (degree: each agent's in-degree)"},
    {.name = CLI_PARAM(delays),
     .kind = CLI_INPUT,
     .off = RUN(delays_path),
     .metavar = "FILE.csv",
     .help = "explicit N x N delay matrix (symmetric, zero diagonal)"},
    {.name = CLI_PARAM(allow_asymmetric),
     .kind = CLI_FLAG,
     .off = RUN(p.allow_asymmetric),
     .help = "accept a matrix with tau_ij != tau_ji"},
    {.name = CLI_PARAM(initial),
     .kind = CLI_INPUT,
     .off = RUN(initial_path),
     .metavar = "FILE.csv",
     .help = "initial state, one agent per line: x,y or x,y,vx,vy"},
    {.name = CLI_PARAM(box),
     .kind = CLI_DOUBLE,
     .range = CLI_R_BOX,
     .off = RUN(p.box),
     .metavar = "L",
     .help = "initial positions uniform in [0,L]^2"},
    {.name = CLI_PARAM(initial_velocity),
     .kind = CLI_CHOICE,
     .off = RUN(p.initial_velocity),
     .metavar = "V",
     .choices = velocity_names,
     .choice_values = velocity_values,
     .help = "their velocities: rest (the paper), unit (speed 1, random\n"
             "heading) or uniform (components in [-1, 1])"},
    {.name = CLI_PARAM(history),
     .kind = CLI_SPEC,
     .spec = &history_spec,
     .off = RUN(p.history),
     .off2 = RUN(history_wave_file),
     .metavar = "KIND",
     .def = "constant",
     .help = "t < 0: constant (r(0)), linear (r(0) + t v(0)), zero (r = 0, an\n"
             "artefact of zeroed history arrays) or wave:FILE (a rotating wave\n"
             "of delayswarm wave --output, its state at t = 0 and its past)"},
    {.name = CLI_PARAM(alpha),
     .kind = CLI_DOUBLE,
     .range = CLI_R_ALPHA,
     .off = RUN(p.alpha),
     .metavar = "A",
     .help = "self-propulsion (alpha - beta |v|^2) v: alpha"},
    {.name = CLI_PARAM(beta),
     .kind = CLI_DOUBLE,
     .range = CLI_R_BETA,
     .off = RUN(p.beta),
     .metavar = "B",
     .help = "beta (free speed sqrt(alpha/beta))"},
    {.name = CLI_PARAM(repulsion),
     .kind = CLI_DOUBLE,
     .range = CLI_R_REPULSION,
     .off = RUN(p.repulsion),
     .metavar = "C_R",
     .help = "Morse repulsion strength C_r (0 = none)"},
    {.name = CLI_PARAM(repulsion_length),
     .kind = CLI_DOUBLE,
     .range = CLI_R_REPULSION_LENGTH,
     .off = RUN(p.repulsion_length),
     .metavar = "L_R",
     .help = "its length l_r"},
    {.name = CLI_PARAM(repulsion_delayed),
     .kind = CLI_FLAG,
     .off = RUN(p.repulsion_delayed),
     .help = "repel from the delayed positions r_j(t - tau_ij), not the current ones"},
    {.name = CLI_PARAM(switch_rate),
     .kind = CLI_DOUBLE,
     .range = CLI_R_SWITCH_RATE,
     .off = RUN(p.switch_rate),
     .metavar = "LAMBDA",
     .help = "each link redraws its delay at Poisson events of this rate (0 = static)"},
    {.name = CLI_PARAM(modulation),
     .kind = CLI_TWO,
     .off = RUN(p.modulation_eps),
     .off2 = RUN(p.modulation_omega),
     .metavar = "EPS:OMEGA",
     .def = "0:0",
     .help = "tau_ij(t) = tau_ij (1 + EPS sin(OMEGA t + phi_ij)), |EPS| < 1 (0 = static)"},
    {.name = CLI_PARAM(noise),
     .kind = CLI_DOUBLE,
     .range = CLI_R_NOISE,
     .off = RUN(p.noise),
     .metavar = "D",
     .help = "white noise dv = F dt + sqrt(2D) dW (0 = deterministic)"},
    {.name = CLI_PARAM(noise_kind),
     .kind = CLI_CHOICE,
     .off = RUN(p.noise_kind),
     .metavar = "KIND",
     .choices = noise_kind_names,
     .choice_values = noise_kind_values,
     .help = "on each velocity component (velocity) or on the heading only (heading:\n"
             "turns v at angular diffusion D, keeps |v|)"},
    {.name = CLI_PARAM(noise_seed),
     .kind = CLI_U64,
     .off = RUN(p.noise_seed),
     .metavar = "K",
     .help = "the noise's own seed"},
    {.name = CLI_PARAM(signal_speed),
     .kind = CLI_DOUBLE,
     .range = CLI_R_SIGNAL_SPEED,
     .off = RUN(p.signal_speed),
     .metavar = "C",
     .def = "inf",
     .help = "finite signal speed: tau_ij = tau0_ij + |r_i(t) - r_j(t - tau_ij)| / C\n"
             "(inf = delays independent of distance)"},
    {.name = CLI_PARAM(signal_explicit),
     .kind = CLI_FLAG,
     .off = RUN(p.signal_explicit),
     .help = "tau_ij = tau0_ij + |r_i(t) - r_j(t)| / C instead (no iteration)"},
    {.name = CLI_PARAM(signal_range),
     .kind = CLI_DOUBLE,
     .range = CLI_R_SIGNAL_RANGE,
     .off = RUN(p.signal_range),
     .metavar = "R",
     .help = "the farthest a signal may travel (sizes the history; a run that\n"
             "exceeds it stops with an error)"},
    {.name = CLI_PARAM(seed),
     .kind = CLI_U64,
     .off = RUN(p.seed),
     .metavar = "K",
     .help = "initial-condition seed"},
    {.name = CLI_PARAM(delay_seed),
     .kind = CLI_U64,
     .off = RUN(p.delay_seed),
     .metavar = "K",
     .help = "delay seed"},
};
const cli_group cli_group_model = {"model", model_opts, CLI_COUNT(model_opts)};

static const cli_option integrator_opts[] = {
    {.name = CLI_PARAM(dt),
     .kind = CLI_DOUBLE,
     .range = CLI_R_DT,
     .off = RUN(p.dt),
     .metavar = "H",
     .help = "step"},
    {.name = CLI_PARAM(t_end),
     .kind = CLI_DOUBLE,
     .range = CLI_R_T_END,
     .off = RUN(t_end),
     .metavar = "T",
     .help = "final time"},
};
const cli_group cli_group_integrator = {"numerics", integrator_opts, CLI_COUNT(integrator_opts)};

static const char *const stencils_names[] = {"auto", "stored", "regenerate", NULL};
static const int stencils_values[] = {DS_STENCILS_AUTO, DS_STENCILS_STORED, DS_STENCILS_REGENERATE};

static const cli_option parallel_opts[] = {
    {.name = CLI_PARAM(threads),
     .kind = CLI_INT,
     .range = CLI_R_THREADS,
     .off = RUN(p.threads),
     .given = CLI_GIVEN(cli_run_opts, threads_given),
     .metavar = "K",
     .help = "OpenMP threads inside the run (0 = all)"},
    {.name = CLI_PARAM(max_memory),
     .kind = CLI_MEMORY,
     .range = CLI_R_MAX_MEMORY,
     .off = RUN(p.max_memory),
     .given = CLI_GIVEN(cli_run_opts, max_memory_given),
     .metavar = "GB",
     .def = "physical memory",
     .help = "refuse runs estimated above this"},
    {.name = CLI_PARAM(stencils),
     .kind = CLI_CHOICE,
     .off = RUN(p.stencils),
     .metavar = "MODE",
     .choices = stencils_names,
     .choice_values = stencils_values,
     .def = "auto",
     .help = "pair stencils stored (8 bytes per pair), regenerate (recomputed\n"
             "every 16 steps: memory O(N x history), same results) or auto\n"
             "(regenerate when stored ones exceed --max-memory)"},
};
const cli_group cli_group_parallel = {"numerics", parallel_opts, CLI_COUNT(parallel_opts)};

static const cli_option window_opts[] = {
    {.name = CLI_PARAM(window),
     .kind = CLI_PAIR,
     .range = CLI_R_WINDOW,
     .off = RUN(p.window_t1),
     .off2 = RUN(p.window_t2),
     .given = CLI_GIVEN(cli_run_opts, window_given),
     .metavar = "T1:T2",
     .def = "last 20% of the run",
     .help = "averaging window of <dr>"},
    /* The thresholds have no range here: the library's ds_classify_params_check is their one
     * check (cli_check_classify), as for Python and the sweep. */
    {.name = CLI_PARAM(ring_fraction),
     .kind = CLI_DOUBLE,
     .off = RUN(cp.ring_fraction),
     .metavar = "F",
     .help = "ring if <dr> >= F/sqrt(a), F > 0"},
    {.name = CLI_PARAM(speed_tol),
     .kind = CLI_DOUBLE,
     .off = RUN(cp.speed_tol),
     .metavar = "V",
     .help = "speeds below V count as rest, V >= 0"},
    {.name = CLI_PARAM(alignment),
     .kind = CLI_DOUBLE,
     .off = RUN(cp.alignment),
     .metavar = "X",
     .help = "translating if |<V>|/<|V|> >= X, X in [0, 1]"},
};
const cli_group cli_group_window = {"diagnostics", window_opts, CLI_COUNT(window_opts)};

static const cli_option output_opts[] = {
    {.name = "output",
     .kind = CLI_OUTPUT,
     .off = RUN(output),
     .metavar = "FILE.h5",
     .ext = ".h5",
     .help = "H5MD trajectory (positions, velocities, observables)"},
    {.name = "every",
     .kind = CLI_SIZE,
     .range = CLI_GE(1),
     .off = RUN(every),
     .metavar = "K",
     .help = "write a frame every K steps"},
    {.name = "final",
     .kind = CLI_OUTPUT,
     .off = RUN(final_path),
     .metavar = "FILE.csv",
     .help = "final state x,y,vx,vy per agent (%.17g)"},
    {.name = "json",
     .kind = CLI_FLAG,
     .off = RUN(json),
     .help = "one JSON object with the results on stdout"},
    {.name = "plot",
     .kind = CLI_OUTPUT,
     .off = RUN(plot),
     .metavar = "FILE",
     .ext = ".png .svg .pdf",
     .help = "final positions, velocity arrows, last snapshots"},
    {.name = "quiet",
     .letter = 'q',
     .kind = CLI_FLAG,
     .off = RUN(quiet),
     .help = "no progress on stderr"},
    {.name = "force",
     .kind = CLI_FLAG,
     .off = RUN(force),
     .help = "replace output files that exist (without it an existing output is refused)"},
};
const cli_group cli_group_output = {"output", output_opts, CLI_COUNT(output_opts)};

/* ---------------------------------------------------------------- figures */

static const cli_option figure_opts[] = {
    {.name = "size",
     .kind = CLI_STRING,
     .off = offsetof(cli_figure_opts, size),
     .metavar = "single|double|WxH",
     .help = "figure size: a journal's single (3.4 in) or double (7 in) column, or W x H\n"
             "pixels of the PNG; PNG at 300 dpi, SVG and PDF the same size in points",
     .def = ""},
    {.name = "all-formats",
     .kind = CLI_FLAG,
     .off = offsetof(cli_figure_opts, all_formats),
     .help = "with --plot FILE.png (.svg, .pdf): the other two formats too,\n"
             "beside it, the same size on paper"},
};
const cli_group cli_group_figure = {"figure", figure_opts, CLI_COUNT(figure_opts)};

int cli_figure_inches(const cli_figure_opts *f, double *w_in, double *h_in) {
    *w_in = *h_in = 0.0;
    if (f == NULL || f->size == NULL)
        return 0;
    if (!strcmp(f->size, "single") || !strcmp(f->size, "double")) {
        *w_in = !strcmp(f->size, "single") ? CLI_FIGURE_SINGLE_IN : CLI_FIGURE_DOUBLE_IN;
        return 0;
    }
    unsigned w, h;
    char tail;
    if (sscanf(f->size, "%ux%u%c", &w, &h, &tail) != 2 || w < 64 || h < 64 || w > 16384 ||
        h > 16384 || !(f->size[0] >= '0' && f->size[0] <= '9'))
        return cli_usage_error("--size",
                               "'%s': want single, double or WxH pixels, each 64 "
                               "to 16384 (1020x765)",
                               f->size);
    *w_in = w / (double)CLI_FIGURE_DPI;
    *h_in = h / (double)CLI_FIGURE_DPI;
    return 0;
}

int cli_figure_size(const cli_figure_opts *f, const char *path, double aspect, int *width,
                    int *height) {
    double w_in, h_in;
    int rc;
    *width = *height = 0;
    if ((rc = cli_figure_inches(f, &w_in, &h_in)) != 0 || w_in == 0.0)
        return rc;
    if (h_in == 0.0)
        h_in = w_in * aspect;
    const char *dot = path ? strrchr(path, '.') : NULL;
    int png = dot == NULL || (dot[1] != 's' && dot[1] != 'S' && dot[1] != 'p' && dot[1] != 'P') ||
              ((dot[1] == 'p' || dot[1] == 'P') && (dot[2] == 'n' || dot[2] == 'N'));
    double per_in = png ? CLI_FIGURE_DPI : 72.0;
    *width = (int)(w_in * per_in + 0.5);
    *height = (int)(h_in * per_in + 0.5);
    if (*width < 32 || *height < 32)
        return cli_usage_error("--size", "'%s' is too small for a figure", f->size);
    return 0;
}

int cli_figure_siblings(const cli_figure_opts *f, const char *plot, double aspect, int force,
                        cli_figure_draw draw, const void *ctx) {
    static const char *const ext[3] = {".png", ".svg", ".pdf"};
    if (f == NULL || !f->all_formats || plot == NULL)
        return 0;
    const char *dot = strrchr(plot, '.');
    size_t stem = dot ? (size_t)(dot - plot) : strlen(plot);
    char *path = malloc(stem + 5);
    if (path == NULL)
        return cli_runtime_error("out of memory");
    int rc = 0, drawn[3] = {0, 0, 0};
    for (int pass = 0; pass < 2 && rc == 0; pass++) /* 0: every sibling checked, 1: drawn */
        for (int e = 0; e < 3 && rc == 0; e++) {
            if (cli_has_ext(plot, ext[e]))
                continue;
            snprintf(path, stem + 5, "%.*s%s", (int)stem, plot, ext[e]);
            if (pass == 0) {
                if (!force && access(path, F_OK) == 0)
                    rc = cli_usage_error("--all-formats",
                                         "'%s' exists; pass --force to overwrite it", path);
                continue;
            }
            int w, h;
            double w_in, h_in;
            if ((rc = cli_figure_size(f, path, aspect < 0.0 ? 1.0 : aspect, &w, &h)) ||
                (rc = cli_figure_inches(f, &w_in, &h_in)))
                break;
            if (aspect < 0.0 && h_in == 0.0)
                h = 0;
            ds_status st = draw(path, w, h, ctx);
            drawn[e] = 1; /* a failed draw may leave a partial file: removed below */
            if (st != DS_OK)
                rc =
                    cli_runtime_error("--all-formats: cannot draw '%s': %s", path, ds_strerror(st));
        }
    /* All three or none: a refused or failed sibling takes the figure and the siblings drawn. */
    for (int e = 0; rc != 0 && e < 3; e++)
        if (drawn[e]) {
            snprintf(path, stem + 5, "%.*s%s", (int)stem, plot, ext[e]);
            unlink(path);
        }
    if (rc != 0)
        unlink(plot);
    free(path);
    return rc;
}
