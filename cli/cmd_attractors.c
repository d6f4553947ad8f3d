/*
 * cmd_attractors.c - `delayswarm attractors`: Fig. 1 of the paper. At a = 2, mu = 2,
 * sigma = 0.15, N = 150, t = 300 (one initial condition), runs delay seeds from a start until one
 * run has ended in each of the two attractors, rotating and ring, or the budget of seeds is spent;
 * reports the seeds (text or JSON) and draws the two panels of Fig. 1: (a) the rotating state with
 * snapshots at t = 297.6, 298.8, 300 in red, green and blue, (b) the ring state. Runs go in
 * batches over OpenMP threads; the result is the same for any thread count, because a run only
 * depends on its seeds and the search stops at the first seed (in order) that completes the pair.
 */
#include "commands.h"
#include "delayswarm_movie.h"
#include "runio.h"
#include "util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NSNAP 3
#define SNAP_SPACING 1.2
#define MAX_THREADS 64

static void help(FILE *f) {
    fprintf(
        f, "usage: delayswarm attractors [options]\n\n"
           "Fig. 1 of the paper: runs delay seeds from --delay-seed-start until one run ends in\n"
           "the rotating state and one in the ring state (at most --max-seeds runs), reports the\n"
           "seeds and draws (a) the rotating state with snapshots at t_end - 2.4, t_end - 1.2,\n"
           "t_end in red, green, blue and (b) the ring state.\n\n"
           "model:\n"
           "  -N, --agents N            agents (default 150)\n"
           "  -a, --coupling A          coupling a (default 2)\n"
           "      --mu M                tau_0 (default 2)\n"
           "      --sigma S             tau_1 (default 0.15)\n"
           "      --seed K              initial-condition seed, the same in every run (default 1)\n"
           "      --dt H                step (default 0.01)\n"
           "      --t-end T             final time (default 300)\n"
           "search:\n"
           "      --delay-seed-start K  first delay seed (default 1)\n"
           "      --max-seeds M         at most M runs (default 20)\n"
           "      --threads K           runs at once (default 2); results do not depend on it\n"
           "output:\n"
           "      --plot FILE           the figure (.png, .svg, .pdf)\n"
           "      --size WxH            its size in pixels (default 800 per panel x 800)\n"
           "      --json                one JSON object on stdout\n"
           "  -q, --quiet               no progress on stderr\n"
           "  -h, --help                this text\n\n"
           "exit codes: 0 success (also when only one state appeared: then said on stderr and in\n"
           "the JSON), 1 run-time failure, 2 bad usage or input\n");
}

enum {
    OPT_MU = 256,
    OPT_SIGMA,
    OPT_SEED,
    OPT_DT,
    OPT_TEND,
    OPT_START,
    OPT_MAX,
    OPT_THREADS,
    OPT_PLOT,
    OPT_SIZE,
    OPT_JSON
};

static const struct option longopts[] = {
    {"agents", required_argument, NULL, 'N'},
    {"coupling", required_argument, NULL, 'a'},
    {"mu", required_argument, NULL, OPT_MU},
    {"sigma", required_argument, NULL, OPT_SIGMA},
    {"seed", required_argument, NULL, OPT_SEED},
    {"dt", required_argument, NULL, OPT_DT},
    {"t-end", required_argument, NULL, OPT_TEND},
    {"delay-seed-start", required_argument, NULL, OPT_START},
    {"max-seeds", required_argument, NULL, OPT_MAX},
    {"threads", required_argument, NULL, OPT_THREADS},
    {"plot", required_argument, NULL, OPT_PLOT},
    {"size", required_argument, NULL, OPT_SIZE},
    {"json", no_argument, NULL, OPT_JSON},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

typedef struct {
    ds_params p;
    double t_end;
    uint64_t start;
    size_t max_seeds;
    int threads;
    const char *plot;
    int width, height;
    int json, quiet;
} att_options;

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

/* One run; fills r (st != DS_OK on failure). Thread-safe: one swarm per call. */
static void do_run(const att_options *o, att_run *r) {
    ds_params p = o->p;
    ds_swarm *s = NULL;
    const size_t n = p.n;
    uint64_t k_end = (uint64_t)floor(o->t_end / p.dt + 0.5);
    double t0 = cli_wall_time();

    p.delay_seed = r->seed;
    p.threads = 1;
    r->snap = malloc(NSNAP * n * 2 * sizeof *r->snap);
    r->vel = malloc(n * 2 * sizeof *r->vel);
    if (!r->snap || !r->vel) {
        r->st = DS_ERR_NOMEM;
        goto cleanup;
    }
    r->st = ds_swarm_create(&p, &s);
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
    r->st = ds_swarm_integrate(s, o->t_end, on_step, r, &r->reason);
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

static int parse_options(int argc, char **argv, att_options *o) {
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":N:a:qh", longopts, NULL)) != -1) {
        int e = 0;
        switch (c) {
        case 'N':
            e = cli_parse_size("--agents", optarg, 2, &o->p.n);
            break;
        case 'a':
            e = cli_parse_double("--coupling", optarg, 0, &o->p.a);
            break;
        case OPT_MU:
            e = cli_parse_double("--mu", optarg, 0, &o->p.delay.mu);
            break;
        case OPT_SIGMA:
            e = cli_parse_double("--sigma", optarg, 0, &o->p.delay.sigma);
            break;
        case OPT_SEED:
            e = cli_parse_u64("--seed", optarg, &o->p.seed);
            break;
        case OPT_DT:
            e = cli_parse_double("--dt", optarg, 0, &o->p.dt);
            break;
        case OPT_TEND:
            e = cli_parse_double("--t-end", optarg, 0, &o->t_end);
            if (!e && !(o->t_end > 0.0))
                e = cli_usage_error("--t-end", "must be > 0, got %s", optarg);
            break;
        case OPT_START:
            e = cli_parse_u64("--delay-seed-start", optarg, &o->start);
            break;
        case OPT_MAX:
            e = cli_parse_size("--max-seeds", optarg, 1, &o->max_seeds);
            if (!e && o->max_seeds > 100000)
                e = cli_usage_error("--max-seeds", "at most 100000, got %s", optarg);
            break;
        case OPT_THREADS:
            e = cli_parse_int("--threads", optarg, 1, MAX_THREADS, &o->threads);
            break;
        case OPT_PLOT:
            o->plot = optarg;
            e = cli_check_figure_path("--plot", optarg);
            break;
        case OPT_SIZE:
            e = cli_parse_geometry("--size", optarg, 64, 16384, &o->width, &o->height);
            break;
        case OPT_JSON:
            o->json = 1;
            break;
        case 'q':
            o->quiet = 1;
            break;
        case 'h':
            help(stdout);
            return -1;
        case ':':
        default:
            return cli_getopt_error(argv, c, "attractors");
        }
        if (e)
            return e;
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    return 0;
}

static int check_params(const att_options *o) {
    static const struct {
        const char *field, *option;
    } map[] = {{"n:", "--agents"},
               {"a:", "--coupling"},
               {"dt:", "--dt"},
               {"mu:", "--mu"},
               {"sigma:", "--sigma"}};
    char msg[512];
    if (ds_params_check(&o->p, msg, sizeof msg) == DS_OK)
        return 0;
    for (size_t q = 0; q < sizeof map / sizeof map[0]; q++)
        if (!strncmp(msg, map[q].field, strlen(map[q].field)))
            return cli_usage_error(map[q].option, "%s", msg + strlen(map[q].field) + 1);
    return cli_usage_error("--agents", "%s", msg);
}

static void panel_title(char *buf, size_t cap, const char *tag, const att_options *o,
                        const att_run *r) {
    (void)o;
    snprintf(buf, cap, "(%s) %s: delay seed %llu, <#gdr> = %.3f", tag, ds_state_name(r->sm.state),
             (unsigned long long)r->seed, r->sm.mean_distance);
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
        panels[np] = (ds_snapshot_plot){.n = o->p.n,
                                        .nsnap = NSNAP - first,
                                        .pos = show[k]->snap + first * o->p.n * 2,
                                        .vel = show[k]->vel,
                                        .times = show[k]->times + first,
                                        .title = titles[np],
                                        .width = 0,
                                        .height = 0};
        np++;
    }
    if (np == 0)
        return 0;
    st = ds_plot_attractors(o->plot, panels, np, o->width, o->height);
    if (st != DS_OK)
        return cli_runtime_error("--plot: cannot draw '%s': %s", o->plot, ds_strerror(st));
    return 0;
}

int cmd_attractors(int argc, char **argv) {
    att_options o;
    att_run *runs = NULL, *rot = NULL, *ring = NULL;
    size_t done = 0, nruns = 0;
    int rc;
    double t0 = cli_wall_time();

    memset(&o, 0, sizeof o);
    o.p = ds_params_default();
    o.p.n = 150;
    o.p.a = 2.0;
    o.p.delay.mu = 2.0;
    o.p.delay.sigma = 0.15;
    o.t_end = 300.0;
    o.start = 1;
    o.max_seeds = 20;
    o.threads = 2;
    rc = parse_options(argc, argv, &o);
    if (rc == -1)
        return DS_EXIT_OK;
    if (rc)
        return rc;
    if ((rc = check_params(&o)) != 0)
        return rc;
    if (o.start > UINT64_MAX - o.max_seeds)
        return cli_usage_error("--delay-seed-start", "start + max-seeds overflows 64 bits");
    if (o.plot && (rc = cli_check_writable("--plot", o.plot)) != 0)
        return rc;
    runs = calloc(o.max_seeds, sizeof *runs);
    if (!runs)
        return cli_runtime_error("out of memory");
    cli_catch_signals();
    rc = DS_EXIT_RUNTIME;
    while (done < o.max_seeds && !(rot && ring)) {
        size_t batch =
            o.max_seeds - done < (size_t)o.threads ? o.max_seeds - done : (size_t)o.threads;
        int nb = (int)batch;
        for (size_t i = 0; i < batch; i++)
            runs[done + i].seed = o.start + done + i;
#pragma omp parallel for num_threads(o.threads) schedule(static, 1)
        for (int i = 0; i < nb; i++)
            do_run(&o, &runs[done + (size_t)i]);
        for (size_t i = 0; i < batch; i++) {
            att_run *r = &runs[done + i];
            if (rot && ring) {
                /* A run past the seed that completed the pair: not part of the result. */
                run_release(r);
                continue;
            }
            if (r->st != DS_OK) {
                cli_runtime_error("delay seed %llu: %s", (unsigned long long)r->seed,
                                  ds_strerror(r->st));
                goto cleanup;
            }
            if (r->reason == DS_STOP_INTERRUPTED) {
                cli_runtime_error("interrupted; nothing was written");
                goto cleanup;
            }
            nruns = done + i + 1;
            if (r->reason == DS_STOP_DIVERGED)
                r->sm.state = DS_STATE_UNCLASSIFIED;
            if (!o.quiet)
                fprintf(stderr, "attractors: delay seed %llu: %s, <dr> = %.4f (%.1f s)\n",
                        (unsigned long long)r->seed,
                        r->reason == DS_STOP_DIVERGED ? "diverged" : ds_state_name(r->sm.state),
                        r->sm.mean_distance, r->wall);
            if (!rot && r->sm.state == DS_STATE_ROTATING && r->reason == DS_STOP_FINISHED)
                rot = r;
            else if (!ring && r->sm.state == DS_STATE_RING && r->reason == DS_STOP_FINISHED)
                ring = r;
            else if (nruns > 1)
                run_release(r);
        }
        done += batch;
    }
    {
        if (rot && ring && !o.quiet)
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
                    nruns, (unsigned long long)o.start, (unsigned long long)(o.start + nruns - 1));
    }
    if (o.plot && (rc = draw(&o, rot, ring, &runs[0])) != 0)
        goto cleanup;
    if (o.json) {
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
        cli_json_int(&j, "max_seeds", (long long)o.max_seeds);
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
        cli_json_int(&j, "N", (long long)o.p.n);
        cli_json_num(&j, "a", o.p.a);
        cli_json_num(&j, "mu", o.p.delay.mu);
        cli_json_num(&j, "sigma", o.p.delay.sigma);
        cli_json_num(&j, "dt", o.p.dt);
        cli_json_num(&j, "t_end", o.t_end);
        cli_json_int(&j, "seed", (long long)o.p.seed);
        cli_json_int(&j, "delay_seed_start", (long long)o.start);
        cli_json_object_end(&j);
        cli_json_str(&j, "plot", o.plot ? o.plot : "");
        cli_json_num(&j, "wall_time", cli_wall_time() - t0);
        cli_json_str(&j, "version", ds_version_string());
        cli_json_end(&j);
    }
    rc = DS_EXIT_OK;
cleanup:
    for (size_t i = 0; i < o.max_seeds; i++)
        run_release(&runs[i]);
    free(runs);
    return rc;
}
