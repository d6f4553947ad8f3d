/*
 * run_simulation.c - one simulation run as the command line performs it (see run_simulation.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "run_simulation.h"
#include "wave_history.h"
#include "delay_law.h"
#include "graph_spec.h"
#include "errors.h"
#include "output_file.h"
#include "json_writer.h"
#include "run_lyapunov.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_write_final_csv(const char *path, size_t n, const double *r, const double *v) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--final", path, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", r[2 * i], r[2 * i + 1], v[2 * i], v[2 * i + 1]);
    return cli_atomic_close(f, "--final", path, tmp, 1);
}

void run_options_default(run_options *o) {
    memset(o, 0, sizeof *o);
    cli_run_opts_default(&o->r);
    o->nsnap = 3;
    o->snap_spacing = 1.2;
    o->lyap_interval = 1.0;
}

/* Everything one run holds, released by run_free. */
typedef struct {
    const run_options *o;
    ds_params p;                      /* resolved: inputs loaded, or the checkpoint's */
    double *delays, *graph, *initial; /* --delays, --graph file:PATH, --initial */
    double *samples;                  /* --delay-law empirical's file */
    cli_wave_history wave;            /* --history wave:FILE */
    ds_swarm *s;
    ds_h5md *h5;
    ds_status h5_status;
    cli_progress pr;
    uint64_t k_end;
    uint64_t snap_k[16];
    double *snap_pos; /* nsnap * n * 2 */
    double snap_t[16];
    size_t nsnap_taken;
    ds_stop_reason reason;
    ds_summary sm;
    double wall;
    uint64_t ckpt_every; /* steps between --checkpoint-every saves; 0: none */
    double ckpt_t;       /* time of the last one saved, negative: none yet */
    ds_status ckpt_status;
} run_ctx;

static void run_free(run_ctx *c) {
    cli_wave_history_free(&c->wave);
    ds_h5md_free(c->h5);
    ds_swarm_free(c->s);
    free(c->snap_pos);
    free(c->delays);
    free(c->initial);
    free(c->samples);
    free(c->graph);
}

/* The outputs of step k; nonzero: stop the run. */
static int step_outputs(run_ctx *c, const ds_swarm *s) {
    uint64_t k = ds_swarm_step_count(s);
    if (c->h5 && (k % c->o->r.every == 0 || k == c->k_end)) {
        c->h5_status = ds_h5md_write_frame(c->h5, s);
        if (c->h5_status != DS_OK)
            return 1;
    }
    if (c->snap_pos)
        for (size_t q = 0; q < c->o->nsnap; q++)
            if (k == c->snap_k[q]) {
                ds_swarm_positions(s, c->snap_pos + q * ds_swarm_n(s) * 2);
                c->snap_t[q] = ds_swarm_time(s);
                c->nsnap_taken = q + 1;
            }
    if (c->ckpt_every && k % c->ckpt_every == 0 && k < c->k_end) {
        c->ckpt_status = ds_swarm_checkpoint_save(s, c->o->checkpoint);
        if (c->ckpt_status != DS_OK)
            return 1;
        c->ckpt_t = ds_swarm_time(s);
    }
    /* Large swarms take seconds per step: the bar moves at every one (it limits its own rate). */
    if (c->k_end > 0 && ((k & 63) == 0 || ds_swarm_n(s) >= 2048))
        cli_progress_update(&c->pr, (double)k / (double)c->k_end);
    cli_test_step(k);
    return cli_interrupted();
}

/* A split run stops after the same step in every rank: when any rank's outputs or signal say so. */
static int on_step(void *vctx, const ds_swarm *s) {
    run_ctx *c = vctx;
    int stop = step_outputs(c, s);
    return c->o->split ? c->o->split->any(stop) : stop;
}

/* Loads and checks the delay matrix, the adjacency and initial state files into p. */
static int load_inputs(const cli_run_opts *o, ds_params *p, int n_given, double **delays,
                       double **graph, double **initial) {
    char msg[512];
    size_t rows, cols;
    if (o->delays_path) {
        ds_status st = ds_csv_read_max(o->delays_path, 0, ds_text_input_max(p->max_memory), delays,
                                       &rows, &cols, msg, sizeof msg);
        if (st != DS_OK)
            return cli_input_error("--delays", st, msg, p->max_memory);
        if (rows != cols)
            return cli_usage_error("--delays", "%s: the matrix is %zu x %zu, not square",
                                   o->delays_path, rows, cols);
        if (n_given && rows != p->n)
            return cli_usage_error("--delays", "%s: %zu x %zu matrix for %zu agents",
                                   o->delays_path, rows, cols, p->n);
        p->n = rows;
        for (size_t i = 0; i < rows; i++) {
            if ((*delays)[i * rows + i] != 0.0)
                return cli_usage_error("--delays", "%s: diagonal entry %zu is %g, not 0",
                                       o->delays_path, i + 1, (*delays)[i * rows + i]);
            for (size_t j = 0; j < rows; j++) {
                double t = (*delays)[i * rows + j];
                if (t < 0.0)
                    return cli_usage_error("--delays", "%s: row %zu, column %zu: negative delay %g",
                                           o->delays_path, i + 1, j + 1, t);
                if (!p->allow_asymmetric && t != (*delays)[j * rows + i])
                    return cli_usage_error(
                        "--delays",
                        "%s: not symmetric at row %zu, column %zu (%g vs %g); pass "
                        "--allow-asymmetric to accept it",
                        o->delays_path, i + 1, j + 1, t, (*delays)[j * rows + i]);
            }
        }
        p->delay.kind = DS_DELAY_MATRIX;
        p->delay_matrix = *delays;
    }
    int rc = cli_graph_load(p, o->graph_file, n_given || o->delays_path, graph);
    if (rc)
        return rc;
    if (o->initial_path) {
        double *raw = NULL;
        ds_status st = ds_csv_read_max(o->initial_path, 0, ds_text_input_max(p->max_memory), &raw,
                                       &rows, &cols, msg, sizeof msg);
        if (st != DS_OK)
            return cli_input_error("--initial", st, msg, p->max_memory);
        if (cols != 2 && cols != 4) {
            free(raw);
            return cli_usage_error("--initial", "%s: %zu columns; expected x,y or x,y,vx,vy",
                                   o->initial_path, cols);
        }
        if ((n_given || o->delays_path || *graph) && rows != p->n) {
            free(raw);
            return cli_usage_error("--initial", "%s: %zu agents, but the run has %zu",
                                   o->initial_path, rows, p->n);
        }
        p->n = rows;
        *initial = calloc(rows * 4, sizeof **initial);
        if (!*initial) {
            free(raw);
            return cli_runtime_error("out of memory");
        }
        for (size_t i = 0; i < rows; i++)
            for (size_t q = 0; q < cols; q++)
                (*initial)[4 * i + q] = raw[i * cols + q];
        free(raw);
        p->initial = *initial;
    }
    return 0;
}

/* Row f (number k of the table) of p as a JSON member: an enum by its name, a seed as a whole
 * number, a size or flag as the whole number its double value gives (exact below 2^53). */
static void write_json_param(cli_json *j, size_t k, const ds_param_info *f, const ds_params *p) {
    const void *at = (const unsigned char *)p + f->offset;
    const char *key = f->key;
    int iv = 0;
    switch (f->type) {
    case DS_PTYPE_DOUBLE:
        cli_json_num(j, key, *(const double *)at);
        break;
    case DS_PTYPE_UINT64:
        cli_json_int(j, key, (long long)*(const uint64_t *)at);
        break;
    case DS_PTYPE_SIZE:
        cli_json_int(j, key, (long long)(double)*(const size_t *)at);
        break;
    case DS_PTYPE_INT:
        cli_json_int(j, key, (long long)*(const int *)at);
        break;
    default: /* an enum, stored int-sized */
        memcpy(&iv, at, sizeof iv);
        cli_json_str(j, key, ds_param_enum_name(k, iv));
        break;
    }
}

/* The "parameters" object: every row of the parameter table that applies to the run (its law's
 * rows only), then what follows from them (the law as a SPEC, its exact moments, the sample's
 * mean). */
static void write_json_parameters(cli_json *j, const ds_swarm *s, double t_end) {
    const ds_params *p = ds_swarm_params(s);
    cli_json_object(j, "parameters");
    ds_param_info f;
    for (size_t k = 0; ds_param_info_get(k, &f); k++)
        if (f.kinds == 0 ||
            ((unsigned)p->delay.kind < 32u && (f.kinds >> (unsigned)p->delay.kind) & 1u))
            write_json_param(j, k, &f, p);
    char law[512];
    cli_delay_law_describe(&p->delay, law, sizeof law);
    cli_json_str(j, "delay_law", law);
    cli_json_num(j, "t_end", t_end);
    cli_json_num(j, "delay_mean_expected", ds_delay_dist_mean(&p->delay));
    cli_json_num(j, "delay_variance_expected", ds_delay_dist_variance(&p->delay));
    cli_json_num(j, "delay_mean_sample", ds_swarm_delay_mean(s));
    cli_json_object_end(j);
}

static void write_json(double t_end, const ds_swarm *s, const ds_summary *sm, ds_stop_reason reason,
                       double wall, int lyap) {
    const ds_params *p = ds_swarm_params(s);
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_num(&j, "mean_distance", sm->mean_distance);
    cli_json_num(&j, "mean_distance_ring", 1.0 / sqrt(p->a));
    cli_json_str(&j, "state", ds_state_name(sm->state));
    cli_json_num(&j, "com_speed", sm->com_speed);
    cli_json_num(&j, "polarization", sm->polarization);
    cli_json_num(&j, "angular_momentum", sm->angular_momentum);
    cli_json_num(&j, "mean_speed", sm->mean_speed);
    cli_json_num(&j, "ring_time", sm->ring_time);
    cli_json_num(&j, "compact_time", sm->compact_time);
    cli_json_int(&j, "ring_exits", (long long)sm->ring_exits);
    cli_json_int(&j, "compact_exits", (long long)sm->compact_exits);
    cli_json_num(&j, "final_time", ds_swarm_time(s));
    cli_json_int(&j, "steps", (long long)ds_swarm_step_count(s));
    cli_json_str(&j, "stop_reason", ds_stop_reason_name(reason));
    cli_json_array(&j, "window");
    cli_json_num(&j, NULL, sm->t1);
    cli_json_num(&j, NULL, sm->t2);
    cli_json_array_end(&j);
    cli_json_object(&j, "final");
    cli_json_num(&j, "mean_distance", ob.mean_distance);
    cli_json_num(&j, "com_speed", hypot(ob.com_vel[0], ob.com_vel[1]));
    cli_json_num(&j, "polarization", ob.polarization);
    cli_json_num(&j, "angular_momentum", ob.angular_momentum);
    cli_json_int(&j, "n_ccw", (long long)ob.n_ccw);
    cli_json_int(&j, "n_cw", (long long)ob.n_cw);
    cli_json_array(&j, "com");
    cli_json_num(&j, NULL, ob.com[0]);
    cli_json_num(&j, NULL, ob.com[1]);
    cli_json_array_end(&j);
    cli_json_object_end(&j);
    if (lyap)
        cli_lyapunov_json(&j, s);
    write_json_parameters(&j, s, t_end);
    cli_json_num(&j, "wall_time", wall);
    cli_json_str(&j, "version", ds_version_string());
    cli_json_end(&j);
}

/* The memory estimate of p (of this rank's part under mpirun) against --max-memory (default: the
 * physical memory). */
static int check_memory(const cli_run_opts *r, const ds_params *p, const cli_mpi_split *sp) {
    size_t need =
        sp ? ds_params_memory_estimate_split(p, sp->rank, sp->size) : ds_params_memory_estimate(p);
    size_t limit = ds_memory_limit(r->p.max_memory);
    if (need <= limit)
        return 0;
    return cli_usage_error(r->max_memory_given ? "--max-memory" : "--agents",
                           "the run needs an estimated %.2f GB, more than the %.2f GB allowed "
                           "(physical memory, or --max-memory)",
                           (double)need / 1073741824.0, (double)limit / 1073741824.0);
}

/* Under mpirun: each rank computes its chunks of the pair sums (ds_swarm_create_split, or
 * ds_swarm_set_split after a restart); the models whose sums are other kernels are refused. */
static int split_model(const run_options *o, const ds_params *p) {
    ds_param_id field = o->split ? ds_params_split_field(p) : DS_PARAM_NONE;
    if (field == DS_PARAM_NONE)
        return 0;
    return cli_usage_error(cli_param_option(field), "a run split across MPI ranks needs the "
                                                    "all-to-all pair sum of static delays; run "
                                                    "this model without mpirun");
}

/* A new run: inputs loaded, every parameter checked (naming its option); create_swarm then
 * creates it. */
static int check_run(run_ctx *c) {
    const cli_run_opts *r = &c->o->r;
    c->p = r->p;
    if (r->delays_path && r->delay_law_given)
        return cli_usage_error("--delay-law", "a law and a --delays matrix exclude each other");
    int rc = load_inputs(r, &c->p, r->n_given, &c->delays, &c->graph, &c->initial);
    if (!rc && r->history_wave_file)
        rc = cli_wave_history_load(r->history_wave_file, &c->p,
                                   r->n_given || r->delays_path || c->graph || c->initial,
                                   r->initial_path != NULL, &c->wave);
    if (!rc)
        rc = cli_delay_law_load_max("--delay-law", &c->p.delay, r->delay_law_file, &c->samples,
                                    r->quiet || r->json, c->p.max_memory);
    if (!rc)
        rc = cli_delay_law_moments(&c->p.delay, r->mu_given, r->p.delay.mu, r->sigma_given,
                                   r->p.delay.sigma);
    if (rc)
        return rc;
    /* --t-end 0 asks for the initial state without steps; any other end needs >= 1 step. */
    if ((rc = cli_check_params(&c->p, r->t_end > 0.0 ? r->t_end : -1.0, NULL)) != 0)
        return rc;
    if (r->window_given && c->p.window_t2 > r->t_end)
        return cli_usage_error("--window", "T2 = %g lies beyond --t-end %g", c->p.window_t2,
                               r->t_end);
    if ((rc = check_memory(r, &c->p, c->o->split)) != 0 || (rc = split_model(c->o, &c->p)) != 0)
        return rc;
    return 0;
}

/* The set-up's cancel callback (ds_swarm_create_cb): a SIGINT or SIGTERM caught so far. */
static int cancel_on_signal(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

/* The swarm of a checked new run (collective in a split run). */
static int create_swarm(run_ctx *c) {
    const cli_mpi_split *sp = c->o->split;
    ds_status st =
        sp ? ds_swarm_create_split(&c->p, sp->rank, sp->size, sp->fold, sp->gather, NULL, &c->s)
           : ds_swarm_create_cb(&c->p, cancel_on_signal, NULL, &c->s);
    if (st == DS_ERR_INTERRUPTED)
        return cli_runtime_error("interrupted before the run started; no output files were "
                                 "written");
    if (st == DS_ERR_RANGE && !sp) /* the input's fault: the start is wider than the range */
        return cli_usage_error("--signal-range",
                               "%g is shorter than the distances of the starting swarm (at "
                               "--signal-speed %g): its first signals cannot arrive",
                               c->p.signal_range, c->p.signal_speed);
    if (st != DS_OK) {
        fprintf(stderr, "delayswarm: cannot create the swarm: %s\n", cli_strerror(st));
        /* Out of memory is the one failure that may strike one rank alone, possibly while the
         * others wait in the creation's exchange: end them all (the others fail alike, in every
         * rank, and meet in agree_setup). */
        if (sp && st == DS_ERR_NOMEM)
            sp->abort_all(cli_exit_code(st));
        return cli_exit_code(st);
    }
    return 0;
}

/* A checkpoint continued to --t-end: its model, the command's threads, --max-memory (checked by
 * the loader before it allocates) and --window (ds_swarm_set_window; refused when it starts
 * before the checkpoint's time, whose samples are gone). */
static int restart_run(run_ctx *c) {
    const run_options *o = c->o;
    char msg[256];
    ds_status st = ds_swarm_checkpoint_read_stencils(o->restart, o->r.p.max_memory, o->r.p.stencils,
                                                     &c->s, msg, sizeof msg);
    if (st == DS_ERR_TOO_BIG)
        return cli_usage_error(o->r.max_memory_given ? "--max-memory" : "--restart", "'%s': %s",
                               o->restart, msg);
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("--restart: cannot continue from '%s': out of memory", o->restart);
    if (st != DS_OK)
        return cli_usage_error("--restart", "cannot continue from '%s': %s", o->restart,
                               st == DS_ERR_FORMAT || st == DS_ERR_IO ? msg : ds_strerror(st));
    c->p = *ds_swarm_params(c->s);
    if (ds_swarm_time(c->s) > o->r.t_end + 0.5 * c->p.dt)
        return cli_usage_error("--t-end", "%g is before the checkpoint's time %g", o->r.t_end,
                               ds_swarm_time(c->s));
    if (o->r.window_given && ds_swarm_set_window(c->s, o->r.p.window_t1, o->r.p.window_t2) != DS_OK)
        return cli_usage_error("--window", "%g:%g starts before the checkpoint's time %g",
                               o->r.p.window_t1, o->r.p.window_t2, ds_swarm_time(c->s));
    c->p = *ds_swarm_params(c->s);
    /* The library's rule (ds_swarm_set_window): the window may not start before now, unless it
     * is the checkpoint's own resolved window (a --checkpoint-every run killed in its last 20%,
     * continued to the same --t-end: ds_swarm_integrate keeps what it accumulated). */
    ds_summary sm;
    const int same = ds_swarm_summary(c->s, NULL, &sm) == DS_OK && sm.t1 == 0.8 * o->r.t_end &&
                     sm.t2 == o->r.t_end;
    if (c->p.window_t1 < 0.0 && !same && 0.8 * o->r.t_end < ds_swarm_time(c->s))
        return cli_usage_error("--window",
                               "the automatic window (the last 20%% of --t-end %g) "
                               "starts before the checkpoint's time %g; give one",
                               o->r.t_end, ds_swarm_time(c->s));
    int rc = cli_check_params(&c->p, o->r.t_end, NULL);
    if (!rc && ds_swarm_set_threads(c->s, o->r.p.threads) != DS_OK)
        rc = cli_usage_error("--threads", "cannot use %d threads", o->r.p.threads);
    c->p.threads = o->r.p.threads;
    return rc;
}

/* The steps of the --plot snapshots (the last one at the end), and the initial frame. */
static int open_outputs(run_ctx *c) {
    const run_options *o = c->o;
    const size_t n = c->p.n;
    c->k_end = (uint64_t)floor(o->r.t_end / c->p.dt + 0.5);
    if (o->r.plot) {
        c->snap_pos = calloc(o->nsnap * n * 2, sizeof *c->snap_pos);
        if (!c->snap_pos)
            return cli_runtime_error("out of memory");
        for (size_t q = 0; q < o->nsnap; q++) {
            /* Compared as doubles before the conversion: an absurd spacing means step 0. */
            double back = floor((double)(o->nsnap - 1 - q) * o->snap_spacing / c->p.dt + 0.5);
            c->snap_k[q] = !(back < (double)c->k_end) ? 0 : c->k_end - (uint64_t)back;
            if (c->snap_k[q] == 0) {
                ds_swarm_positions(c->s, c->snap_pos + q * n * 2);
                c->nsnap_taken = q + 1;
            }
        }
    }
    if (o->r.output) {
        ds_status st = ds_h5md_create(o->r.output, c->s, &c->h5);
        if (st == DS_OK)
            st = ds_h5md_write_frame(c->h5, c->s);
        if (st != DS_OK)
            return cli_runtime_error("--output: cannot write '%s': %s", o->r.output,
                                     ds_strerror(st));
    }
    return 0;
}

/* Integrates to --t-end, then the summary and the end of the trajectory file: the frame at
 * divergence (on_step never sees the diverging step), removal on interruption. */
static int integrate(run_ctx *c) {
    const run_options *o = c->o;
    cli_progress_begin(&c->pr, "simulate", o->r.quiet);
    double t0 = cli_wall_time();
    ds_status st = ds_swarm_integrate(c->s, o->r.t_end, on_step, c, &c->reason);
    c->wall = cli_wall_time() - t0;
    cli_progress_end(&c->pr);
    if (st != DS_OK)
        return cli_runtime_error("integration failed: %s", cli_strerror(st));
    if (c->ckpt_status != DS_OK)
        return cli_runtime_error("--checkpoint-every: cannot write '%s' at t = %g: %s",
                                 o->checkpoint, ds_swarm_time(c->s), ds_strerror(c->ckpt_status));
    if (c->h5_status != DS_OK)
        return cli_runtime_error("--output: writing '%s' failed: %s", o->r.output,
                                 ds_strerror(c->h5_status));
    if (cli_interrupted())
        c->reason = DS_STOP_INTERRUPTED; /* also a signal after the last step */
    if ((st = ds_swarm_summary(c->s, &o->r.cp, &c->sm)) != DS_OK)
        return cli_runtime_error("summary failed: %s", ds_strerror(st));
    if (c->h5) {
        int keep = c->reason != DS_STOP_INTERRUPTED;
        if (c->reason == DS_STOP_DIVERGED)
            st = ds_h5md_write_frame(c->h5, c->s);
        if (st == DS_OK && keep)
            st = cli_lyapunov_h5(c->h5, c->s);
        if (st == DS_OK)
            st = ds_h5md_close(c->h5, &c->sm, c->reason, keep);
        else
            ds_h5md_free(c->h5);
        c->h5 = NULL;
        if (st != DS_OK)
            return cli_runtime_error("--output: cannot finish '%s': %s", o->r.output,
                                     ds_strerror(st));
    }
    if (c->reason == DS_STOP_INTERRUPTED && c->ckpt_t >= 0.0)
        return cli_runtime_error("interrupted at t = %g; the checkpoint of t = %g is in '%s' "
                                 "(continue with --restart), no other output was written",
                                 ds_swarm_time(c->s), c->ckpt_t, o->checkpoint);
    if (c->reason == DS_STOP_INTERRUPTED)
        return cli_runtime_error("interrupted at t = %g; no output files were written",
                                 ds_swarm_time(c->s));
    return 0;
}

static int draw_plot(const run_ctx *c, double *pos_now, const double *vel) {
    const run_options *o = c->o;
    size_t taken = c->nsnap_taken ? c->nsnap_taken : 1;
    double t_now = ds_swarm_time(c->s);
    char title[256];
    snprintf(title, sizeof title, "N=%zu a=%g #gm=%g #gs=%g: %s (<#gdr>=%.3f)", c->p.n, c->p.a,
             c->p.delay.mu, c->p.delay.sigma, ds_state_name(c->sm.state), c->sm.mean_distance);
    ds_snapshot_plot pl = {.n = c->p.n,
                           .nsnap = taken,
                           .pos = c->nsnap_taken ? c->snap_pos : pos_now,
                           .vel = vel,
                           .times = c->nsnap_taken ? c->snap_t : &t_now,
                           .title = title};
    /* Fig. 1 is square; --size was checked when the options were read. */
    if (cli_figure_size(&o->fig, o->r.plot, 1.0, &pl.width, &pl.height))
        return DS_EXIT_USAGE;
    ds_status st = ds_plot_snapshots(o->r.plot, &pl);
    if (st != DS_OK)
        return cli_runtime_error("--plot: cannot draw '%s': %s", o->r.plot, ds_strerror(st));
    return 0;
}

/* --checkpoint, --final, --plot and --json of a finished run; a diverged run gets only --json
 * (and its trajectory file) and exit 1 with the divergence message. */
static int write_results(run_ctx *c) {
    const run_options *o = c->o;
    const size_t n = c->p.n;
    if (c->reason == DS_STOP_DIVERGED) {
        if (o->r.json)
            write_json(o->r.t_end, c->s, &c->sm, c->reason, c->wall, o->lyap_k > 0);
        return cli_runtime_error("the run diverged at t = %g (a position or velocity became "
                                 "NaN/inf)%s",
                                 ds_swarm_time(c->s),
                                 o->checkpoint || o->r.final_path || o->r.plot
                                     ? "; --checkpoint, --final and --plot are not written"
                                     : "");
    }
    ds_status st;
    if (o->checkpoint && (st = ds_swarm_checkpoint_save(c->s, o->checkpoint)) != DS_OK)
        return cli_runtime_error("--checkpoint: cannot write '%s': %s", o->checkpoint,
                                 ds_strerror(st));
    double *r = malloc(n * 2 * sizeof *r), *v = malloc(n * 2 * sizeof *v);
    int rc = r && v ? 0 : cli_runtime_error("out of memory");
    if (!rc) {
        ds_swarm_positions(c->s, r);
        ds_swarm_velocities(c->s, v);
    }
    if (!rc && o->r.final_path)
        rc = cli_write_final_csv(o->r.final_path, n, r, v);
    if (!rc && o->r.plot)
        rc = draw_plot(c, r, v);
    free(r);
    free(v);
    if (rc)
        return rc;
    if (o->r.json)
        write_json(o->r.t_end, c->s, &c->sm, c->reason, c->wall, o->lyap_k > 0);
    else if (!o->r.quiet)
        fprintf(stderr, "state %s, <dr> = %.6g (1/sqrt(a) = %.6g), COM speed %.6g, t = %g\n",
                ds_state_name(c->sm.state), c->sm.mean_distance, 1.0 / sqrt(c->p.a),
                c->sm.com_speed, ds_swarm_time(c->s));
    if (!o->r.json && !o->r.quiet && o->lyap_k)
        cli_lyapunov_line(c->s);
    return 0;
}

/* The start of the run's averaging window: --window's T1, the checkpoint's resolved window, or
 * the automatic last 20% of --t-end. */
static double window_from(const run_ctx *c) {
    ds_summary sm;
    if (c->p.window_t1 >= 0.0)
        return c->p.window_t1;
    if (c->o->restart && ds_swarm_summary(c->s, NULL, &sm) == DS_OK && sm.t2 == c->o->r.t_end)
        return sm.t1;
    return 0.8 * c->o->r.t_end;
}

/* A continued run split across the ranks: every rank read the same checkpoint. */
static int split_restarted(run_ctx *c) {
    const cli_mpi_split *sp = c->o->split;
    int rc = split_model(c->o, ds_swarm_params(c->s));
    ds_status st = rc ? DS_OK : ds_swarm_set_split(c->s, sp->rank, sp->size, sp->fold, NULL);
    if (st != DS_OK)
        return cli_runtime_error("cannot split the run across %d ranks: %s", sp->size,
                                 ds_strerror(st));
    return rc;
}

/* Every rank's result so far (collective): a rank that failed stops them all before the next
 * collective call (which would wait for it); rank 0 says which (the others' messages go to
 * /dev/null). */
static int agree_setup(const run_options *o, int rc) {
    int from = 0, worst = o->split->worst(rc, &from);
    if (worst && !rc && o->split->rank == 0)
        fprintf(stderr, "delayswarm: MPI rank %d of %d could not set up the run (exit %d)\n", from,
                o->split->size, worst);
    return rc ? rc : worst;
}

int run_simulation(const run_options *o) {
    run_ctx c;
    memset(&c, 0, sizeof c);
    c.o = o;
    c.ckpt_t = -1.0;
    int rc = o->checkpoint_every > 0.0 && !o->checkpoint
                 ? cli_usage_error("--checkpoint-every", "needs --checkpoint FILE to write to")
                 : 0;
    if (!rc)
        rc = cli_check_classify(&o->r.cp); /* the library's check, before any work */
    if (!rc)
        rc = o->restart ? restart_run(&c) : check_run(&c);
    /* A split run's ranks agree twice, each rank at the same two points: here, before the
     * creation's collective calls, and once set up, before the first step's. */
    if (o->split)
        rc = agree_setup(o, rc);
    if (!rc && !o->restart)
        rc = create_swarm(&c);
    if (!rc && o->checkpoint_every > 0.0) {
        /* Compared as doubles before the conversion: a spacing beyond the run saves none. */
        double every = floor(o->checkpoint_every / c.p.dt + 0.5);
        c.ckpt_every = every < 1.0 ? 1 : !(every < 1e15) ? 0 : (uint64_t)every;
    }
    if (!rc) {
        /* Set up, nothing written yet: a signal so far ends the run here (exit 1). */
        cli_test_point("setup");
        if (cli_interrupted())
            rc = cli_runtime_error("interrupted before the run started; no output files were "
                                   "written");
    }
    if (!rc && o->split && o->restart)
        rc = split_restarted(&c);
    if (!rc && o->lyap_k)
        rc = cli_lyapunov_start(c.s, o, window_from(&c), o->r.t_end);
    if (!rc)
        rc = open_outputs(&c);
    if (o->split)
        rc = agree_setup(o, rc);
    if (!rc)
        rc = integrate(&c);
    if (!rc)
        rc = write_results(&c);
    run_free(&c);
    return rc;
}
