/*
 * cmd_attractors.c - `delayswarm attractors`: Fig. 1 of the paper. At a = 2, mu = 2,
 * sigma = 0.15, N = 150, t = 300 (one initial condition), runs delay seeds from a start until one
 * run has ended in each of the two attractors, rotating and ring, or the budget of seeds is spent;
 * reports the seeds (text or JSON) and draws the two panels of Fig. 1: (a) the rotating state with
 * snapshots at t = 297.6, 298.8, 300 in vermillion, green and blue, (b) the ring state. Runs go in
 * batches over OpenMP threads; the result is the same for any thread count, because a run only
 * depends on its seeds and the search stops at the first seed (in order) that completes the pair.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "delayswarm.h"
#include "run_simulation.h"
#include "options.h"
#include "errors.h"
#include "json_writer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NSNAP 3
#define SNAP_SPACING 1.2
#define MAX_THREADS 64

typedef struct {
    cli_run_opts r; /* -N -a --mu --sigma --seed --dt --t-end --plot --json --quiet */
    uint64_t start;
    size_t max_seeds;
    int threads;
    cli_figure_opts fig; /* --size */
    int width, height;   /* of the figure; 0: 800 per panel x 800 */
} att_options;

#define ATT(field) offsetof(att_options, field)

static const cli_option search_opts[] = {
    {.name = "delay-seed-start",
     .kind = CLI_U64,
     .off = ATT(start),
     .metavar = "K",
     .help = "first delay seed"},
    {.name = "max-seeds",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, 100000),
     .off = ATT(max_seeds),
     .metavar = "M",
     .help = "at most M runs"},
    /* Not the shared --threads (threads inside one run, 0 = all): here runs at once, 1 to 64. */
    {.name = "threads",
     .kind = CLI_INT,
     .range = CLI_BETWEEN(1, MAX_THREADS),
     .off = ATT(threads),
     .metavar = "K",
     .help = "runs at once; results do not depend on it"},
};
static const cli_option figure_opts[] = {
    {.name = "plot",
     .kind = CLI_OUTPUT,
     .off = ATT(r.plot),
     .metavar = "FILE",
     .ext = ".png .svg .pdf",
     .help = "the figure"},
};
static const cli_group search_group = {"search", search_opts, CLI_COUNT(search_opts)};
static const cli_group figure_group = {"output", figure_opts, CLI_COUNT(figure_opts)};
static const cli_use attractors_uses[] = {
    {&cli_group_model, "agents,coupling,mu,sigma,seed"},
    {&cli_group_integrator, NULL},
    {&search_group, NULL},
    {&figure_group, NULL},
    {&cli_group_output, "json,quiet,force"},
    {&cli_group_parallel, "stencils"},
    {&cli_group_figure, NULL},
};

const cli_command cli_cmd_attractors = {
    .run = cmd_attractors,
    .name = "attractors",
    .summary = "Fig. 1: search delay seeds for the rotating and ring states",
    .description =
        "Fig. 1 of the paper: runs delay seeds from --delay-seed-start until one run ends in\n"
        "the rotating state and one in the ring state (at most --max-seeds runs), reports the\n"
        "seeds and draws (a) the rotating state with snapshots at t_end - 2.4, t_end - 1.2,\n"
        "t_end in vermillion, green, blue and (b) the ring state. The initial condition\n"
        "(--seed) is the same in every run.",
    .epilog = "exit codes: 0 success (also when only one state appeared: then said on stderr and "
              "in\nthe JSON), 1 run-time failure, 2 bad usage or input",
    .uses = attractors_uses,
    .nuses = CLI_COUNT(attractors_uses),
};

typedef struct {
    uint64_t seed;
    ds_status st;
    ds_stop_reason reason;
    ds_summary sm;
    double wall;
    double *snap; /* NSNAP * n * 2 */
    double *vel;  /* n * 2 at the end */
    double times[NSNAP];
    uint64_t snap_k[NSNAP];
} att_run;

static int on_step(void *ctx, const ds_swarm *s) {
    att_run *r = ctx;
    uint64_t k = ds_swarm_step_count(s);
    for (int q = 0; q < NSNAP; q++)
        if (k == r->snap_k[q]) {
            ds_swarm_positions(s, r->snap + (size_t)q * ds_swarm_n(s) * 2);
            r->times[q] = ds_swarm_time(s);
        }
    return cli_interrupted();
}

/* The set-up's cancel callback (ds_swarm_create_cb): a caught SIGINT or SIGTERM. */
static int cancel_on_signal(void *ctx) {
    (void)ctx;
    return cli_interrupted();
}

/* One run; fills r (st != DS_OK on failure). Thread-safe: one swarm per call. */
static void do_run(const att_options *o, att_run *r) {
    ds_params p = o->r.p;
    ds_swarm *s = NULL;
    const size_t n = p.n;
    uint64_t k_end = (uint64_t)floor(o->r.t_end / p.dt + 0.5);
    double t0 = cli_wall_time();

    p.delay_seed = r->seed;
    p.threads = 1;
    r->snap = malloc(NSNAP * n * 2 * sizeof *r->snap);
    r->vel = malloc(n * 2 * sizeof *r->vel);
    if (!r->snap || !r->vel) {
        r->st = DS_ERR_NOMEM;
        goto cleanup;
    }
    r->st = ds_swarm_create_cb(&p, cancel_on_signal, NULL, &s);
    if (r->st != DS_OK)
        goto cleanup;
    for (int q = 0; q < NSNAP; q++) {
        uint64_t back = (uint64_t)floor((double)(NSNAP - 1 - q) * SNAP_SPACING / p.dt + 0.5);
        r->snap_k[q] = back > k_end ? 0 : k_end - back;
        if (r->snap_k[q] == 0) {
            ds_swarm_positions(s, r->snap + (size_t)q * n * 2);
            r->times[q] = 0.0;
        }
    }
    r->st = ds_swarm_integrate(s, o->r.t_end, on_step, r, &r->reason);
    if (r->st == DS_OK && r->reason == DS_STOP_FINISHED)
        r->st = ds_swarm_summary(s, NULL, &r->sm);
    if (r->st == DS_OK)
        ds_swarm_velocities(s, r->vel);
cleanup:
    r->wall = cli_wall_time() - t0;
    ds_swarm_free(s);
}

static void run_release(att_run *r) {
    free(r->snap);
    free(r->vel);
    r->snap = r->vel = NULL;
}

/* Every parameter (naming its option), and the memory of the runs at once. */
static int check_options(const att_options *o) {
    int rc = cli_check_params(&o->r.p, o->r.t_end, NULL);
    if (rc)
        return rc;
    if (o->start > UINT64_MAX - o->max_seeds)
        return cli_usage_error("--delay-seed-start", "start + max-seeds overflows 64 bits");
    size_t need = ds_params_memory_estimate(&o->r.p);
    if ((double)need * (double)o->threads > (double)ds_memory_limit(0))
        return cli_usage_error("--agents",
                               "%d runs at once need an estimated %.2f GB, more than the "
                               "physical memory (fewer --threads, or fewer agents)",
                               o->threads, (double)need * o->threads / 1073741824.0);
    return 0;
}

static void panel_title(char *buf, size_t cap, const char *tag, const att_options *o,
                        const att_run *r) {
    (void)o;
    snprintf(buf, cap, "(%s) %s: delay seed %llu, <#gdr> = %.3f", tag, ds_state_name(r->sm.state),
             (unsigned long long)r->seed, r->sm.mean_distance);
}

/* The figure of --plot, for its other formats (--all-formats). */
typedef struct {
    const ds_snapshot_plot *panels;
    size_t np;
} att_figure;

static ds_status att_draw(const char *path, int width, int height, const void *ctx) {
    const att_figure *a = ctx;
    return ds_plot_attractors(path, a->panels, a->np, width, height);
}

static int draw(const att_options *o, const att_run *rot, const att_run *ring,
                const att_run *fallback) {
    ds_snapshot_plot panels[2];
    char titles[2][200];
    const att_run *show[2] = {rot, ring};
    const char *tags[2] = {"a", "b"};
    size_t np = 0;
    ds_status st;

    if (!rot && !ring) {
        show[0] = fallback;
        tags[0] = "a";
    }
    for (int k = 0; k < 2; k++) {
        if (!show[k])
            continue;
        panel_title(titles[np], sizeof titles[np], tags[np], o, show[k]);
        /* Fig. 1b shows the ring at the final time only: three snapshots of agents moving along
         * the ring would lie on top of each other. */
        size_t first = k == 1 ? NSNAP - 1 : 0;
        panels[np] = (ds_snapshot_plot){.n = o->r.p.n,
                                        .nsnap = NSNAP - first,
                                        .pos = show[k]->snap + first * o->r.p.n * 2,
                                        .vel = show[k]->vel,
                                        .times = show[k]->times + first,
                                        .title = titles[np],
                                        .width = 0,
                                        .height = 0};
        np++;
    }
    if (np == 0)
        return 0;
    st = ds_plot_attractors(o->r.plot, panels, np, o->width, o->height);
    if (st != DS_OK)
        return cli_runtime_error("--plot: cannot draw '%s': %s", o->r.plot, ds_strerror(st));
    att_figure af = {panels, np};
    return cli_figure_siblings(&o->fig, o->r.plot, 0.5, o->r.force, att_draw, &af);
}

/* The search: batches of o->threads runs in seed order until both states appeared; *nruns
 * counts the runs that are part of the result (up to the seed that completed the pair). */
static int search(const att_options *o, att_run *runs, att_run **rot, att_run **ring,
                  size_t *nruns) {
    size_t done = 0;
    while (done < o->max_seeds && !(*rot && *ring)) {
        size_t batch =
            o->max_seeds - done < (size_t)o->threads ? o->max_seeds - done : (size_t)o->threads;
        int nb = (int)batch;
        for (size_t i = 0; i < batch; i++)
            runs[done + i].seed = o->start + done + i;
#pragma omp parallel for num_threads(o->threads) schedule(static, 1)
        for (int i = 0; i < nb; i++)
            do_run(o, &runs[done + (size_t)i]);
        for (size_t i = 0; i < batch; i++) {
            att_run *r = &runs[done + i];
            if (*rot && *ring) {
                /* A run past the seed that completed the pair: not part of the result. */
                run_release(r);
                continue;
            }
            if (r->st == DS_ERR_INTERRUPTED)
                return cli_runtime_error("interrupted; nothing was written");
            if (r->st != DS_OK)
                return cli_runtime_error("delay seed %llu: %s", (unsigned long long)r->seed,
                                         ds_strerror(r->st));
            if (r->reason == DS_STOP_INTERRUPTED || cli_interrupted())
                return cli_runtime_error("interrupted; nothing was written");
            *nruns = done + i + 1;
            if (r->reason == DS_STOP_DIVERGED)
                r->sm.state = DS_STATE_UNCLASSIFIED;
            if (!o->r.quiet)
                fprintf(stderr, "attractors: delay seed %llu: %s, <dr> = %.4f (%.1f s)\n",
                        (unsigned long long)r->seed,
                        r->reason == DS_STOP_DIVERGED ? "diverged" : ds_state_name(r->sm.state),
                        r->sm.mean_distance, r->wall);
            if (!*rot && r->sm.state == DS_STATE_ROTATING && r->reason == DS_STOP_FINISHED)
                *rot = r;
            else if (!*ring && r->sm.state == DS_STATE_RING && r->reason == DS_STOP_FINISHED)
                *ring = r;
            else if (*nruns > 1)
                run_release(r);
        }
        done += batch;
    }
    return 0;
}

static void report(const att_options *o, const att_run *rot, const att_run *ring, size_t nruns) {
    if (rot && ring && !o->r.quiet)
        fprintf(stderr,
                "attractors: rotating state at delay seed %llu, ring state at delay seed %llu "
                "(%zu runs)\n",
                (unsigned long long)rot->seed, (unsigned long long)ring->seed, nruns);
    else if (!(rot && ring))
        fprintf(stderr,
                "attractors: only %s appeared in %zu runs (delay seeds %llu to %llu); the "
                "figure shows what was found\n",
                rot    ? "the rotating state"
                : ring ? "the ring state"
                       : "neither the rotating nor the ring state",
                nruns, (unsigned long long)o->start, (unsigned long long)(o->start + nruns - 1));
}

static void write_json(const att_options *o, const att_run *runs, size_t nruns, const att_run *rot,
                       const att_run *ring, double wall) {
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_num(&j, "rotating_seed", rot ? (double)rot->seed : NAN);
    cli_json_num(&j, "ring_seed", ring ? (double)ring->seed : NAN);
    cli_json_bool(&j, "found_both", rot && ring);
    if (!(rot && ring))
        cli_json_str(&j, "message",
                     rot    ? "only the rotating state appeared within the budget of seeds"
                     : ring ? "only the ring state appeared within the budget of seeds"
                            : "neither state appeared within the budget of seeds");
    cli_json_int(&j, "max_seeds", (long long)o->max_seeds);
    cli_json_array(&j, "runs");
    for (size_t i = 0; i < nruns; i++) {
        cli_json_object(&j, NULL);
        cli_json_int(&j, "seed", (long long)runs[i].seed);
        cli_json_str(&j, "state",
                     runs[i].reason == DS_STOP_DIVERGED ? "diverged"
                                                        : ds_state_name(runs[i].sm.state));
        cli_json_num(&j, "mean_distance", runs[i].sm.mean_distance);
        cli_json_num(&j, "com_speed", runs[i].sm.com_speed);
        cli_json_object_end(&j);
    }
    cli_json_array_end(&j);
    cli_json_object(&j, "parameters");
    cli_json_int(&j, "N", (long long)o->r.p.n);
    cli_json_num(&j, "a", o->r.p.a);
    cli_json_num(&j, "mu", o->r.p.delay.mu);
    cli_json_num(&j, "sigma", o->r.p.delay.sigma);
    cli_json_num(&j, "dt", o->r.p.dt);
    cli_json_num(&j, "t_end", o->r.t_end);
    cli_json_int(&j, "seed", (long long)o->r.p.seed);
    cli_json_int(&j, "delay_seed_start", (long long)o->start);
    cli_json_object_end(&j);
    cli_json_str(&j, "plot", o->r.plot ? o->r.plot : "");
    cli_json_num(&j, "wall_time", wall);
    cli_json_str(&j, "version", ds_version_string());
    cli_json_end(&j);
}

int cmd_attractors(int argc, char **argv) {
    att_options o;
    att_run *runs = NULL, *rot = NULL, *ring = NULL;
    size_t nruns = 0;
    double t0 = cli_wall_time();

    memset(&o, 0, sizeof o);
    cli_run_opts_default(&o.r);
    o.r.p.n = 150;
    o.r.p.delay.sigma = 0.15;
    o.start = 1;
    o.max_seeds = 20;
    o.threads = 2;
    void *bases[] = {&o.r, &o.r, &o, &o, &o.r, &o.r, &o.fig};
    int rc = cli_parse(&cli_cmd_attractors, bases, argc, argv, NULL);
    if (rc)
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    if ((rc = check_options(&o)) != 0)
        return rc;
    /* Two panels side by side. */
    if ((rc = cli_figure_size(&o.fig, o.r.plot, 0.5, &o.width, &o.height)) != 0)
        return rc;
    runs = calloc(o.max_seeds, sizeof *runs);
    if (!runs)
        return cli_runtime_error("out of memory");
    rc = search(&o, runs, &rot, &ring, &nruns);
    if (!rc && o.r.plot)
        rc = draw(&o, rot, ring, &runs[0]);
    if (!rc && o.r.json)
        write_json(&o, runs, nruns, rot, ring, cli_wall_time() - t0);
    /* The outcome note after the outputs, and only when they were written: a standard output
     * that failed (/dev/full) is then the command's one line (main's close_stdout, issue 30). */
    if (!rc && fflush(stdout) == 0 && !ferror(stdout))
        report(&o, rot, ring, nruns);
    for (size_t i = 0; i < o.max_seeds; i++)
        run_release(&runs[i]);
    free(runs);
    return rc;
}
