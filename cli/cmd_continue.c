/*
 * cmd_continue.c - `delayswarm continue`: the continuation runs of Fig. 2a. A swarm prepared near
 * the rotating state or near the ring state is carried through a sequence of sigma values, each
 * step starting from the previous step's final state and its whole stored history (ds_history).
 *
 * Preparation (documented in docs/sweeps.md): both states are the closed-form states of the
 * finite swarm with fixed delay tau = mu (docs/model.md), perturbed by 1% noise from --seed:
 *  - near rotating: all agents at the orbit point R(0) plus offsets of size 0.01, velocity
 *    i w R(0) plus 0.01 noise; history: the circular orbit shifted by each agent's offset;
 *  - near ring: N/2 agents equally spaced turning each way on the ring (phases of the second
 *    half shifted by half a spacing), each phase perturbed by 0.01 rad; history: the exact
 *    circles.
 */
#include "commands.h"
#include "runio.h"
#include "util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    size_t n;
    double w, rho;
    double *phase, *offset; /* n, 2n */
    int *sense;             /* n */
} prep_ctx;

static void prep_history(void *vctx, size_t i, double t, double out[2]) {
    const prep_ctx *c = vctx;
    double ph = c->phase[i] + c->sense[i] * c->w * t;
    out[0] = c->rho * cos(ph) + c->offset[2 * i];
    out[1] = c->rho * sin(ph) + c->offset[2 * i + 1];
}

/* Collapsed rotating state, fixed delay: w^2 = A (1 - cos w tau), w^2 rho^2 = 1 - A sin(w tau)/w.
 * The lowest root with rho^2 > 0, found by scanning for a sign change and bisecting. */
static int rotating_state(double A, double tau, double *w, double *rho) {
    double prev = 0.02, gp = prev * prev - A * (1.0 - cos(prev * tau));
    for (double x = 0.03; x < 2.0 * sqrt(2.0 * A) + 1.0; x += 0.01) {
        double g = x * x - A * (1.0 - cos(x * tau));
        if ((g < 0) != (gp < 0)) {
            double lo = prev, hi = x, glo = gp;
            for (int it = 0; it < 100; it++) {
                double mid = 0.5 * (lo + hi), gm = mid * mid - A * (1.0 - cos(mid * tau));
                if ((gm < 0) == (glo < 0)) {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
            }
            double r2 = (1.0 - A * sin(lo * tau) / lo) / (lo * lo);
            if (r2 > 0.0) {
                *w = lo;
                *rho = sqrt(r2);
                return 0;
            }
        }
        prev = x;
        gp = g;
    }
    return -1;
}

/* Ring state, fixed delay: w^2 = (a/N)(N - 1 + cos w tau), w^2 rho^2 = 1 + (a/N) sin(w tau)/w. */
static int ring_state(size_t n, double a, double tau, double *w, double *rho) {
    double x = sqrt(a);
    for (int it = 0; it < 500; it++)
        x = sqrt(a / (double)n * ((double)n - 1.0 + cos(x * tau)));
    double r2 = (1.0 + a / (double)n * sin(x * tau) / x) / (x * x);
    if (!(r2 > 0.0) || !isfinite(x))
        return -1;
    *w = x;
    *rho = sqrt(r2);
    return 0;
}

static double noise(uint64_t *s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53 - 0.5;
}

static int prepare(int ring, size_t n, double a, double mu, uint64_t seed, prep_ctx *c,
                   double *init) {
    const double A = a * (double)(n - 1) / (double)n;
    if ((ring ? ring_state(n, a, mu, &c->w, &c->rho) : rotating_state(A, mu, &c->w, &c->rho)))
        return -1;
    uint64_t s = seed * 0x2545f4914f6cdd1dull + (ring ? 77 : 13);
    size_t half = n / 2;
    for (size_t i = 0; i < n; i++) {
        if (ring) {
            int second = i >= half;
            size_t m = second ? n - half : half, k = second ? i - half : i;
            c->sense[i] = second ? -1 : 1;
            c->phase[i] = 6.283185307179586 * ((double)k + (second ? 0.5 : 0.0)) / (double)m +
                          0.01 * noise(&s);
            c->offset[2 * i] = c->offset[2 * i + 1] = 0.0;
        } else {
            c->sense[i] = 1;
            c->phase[i] = 0.0;
            c->offset[2 * i] = 0.01 * noise(&s);
            c->offset[2 * i + 1] = 0.01 * noise(&s);
        }
        double ph = c->phase[i];
        init[4 * i] = c->rho * cos(ph) + c->offset[2 * i];
        init[4 * i + 1] = c->rho * sin(ph) + c->offset[2 * i + 1];
        init[4 * i + 2] = -c->sense[i] * c->rho * c->w * sin(ph) + (ring ? 0.0 : 0.01 * noise(&s));
        init[4 * i + 3] = c->sense[i] * c->rho * c->w * cos(ph) + (ring ? 0.0 : 0.01 * noise(&s));
    }
    return 0;
}

static void help(FILE *f) {
    fprintf(f,
            "usage: delayswarm continue [options]\n\n"
            "Continuation in sigma (the dashed lines of Fig. 2a): start near the rotating or the\n"
            "ring state and step sigma, each step from the previous step's final state and\n"
            "whole history. The delays of every step use the same delay seed.\n\n"
            "  -N, --agents N        (default 50)\n"
            "  -a, --coupling A      (default 2)\n"
            "      --mu M            (default 2)\n"
            "      --sigma LIST      values in order (default 0:0.5:26)\n"
            "      --start S         rotating, ring or both (default both)\n"
            "      --direction D     up, down or both: down retraces from the last value\n"
            "                        (default up)\n"
            "      --t-step T        time per sigma value (default 100)\n"
            "      --window-fraction F  average over the last F of each step (default 0.2)\n"
            "      --dt H            (default 0.01)\n"
            "      --seed K          perturbation of the prepared state (default 1)\n"
            "      --delay-seed K    (default 1)\n"
            "      --csv FILE        one row per step: branch,direction,step,sigma,\n"
            "                        mean_distance,state,com_speed,polarization\n"
            "      --json            the same as JSON on stdout\n"
            "  -q, --quiet\n");
}

typedef struct {
    char branch[32];
    char direction[8];
    size_t step;
    double sigma;
    ds_summary sm;
} cont_row;

int cmd_continue(int argc, char **argv) {
    size_t n = 50;
    double a = 2.0, mu = 2.0, t_step = 100.0, frac = 0.2, dt = 0.01;
    double *sig = NULL;
    size_t nsig = 0;
    uint64_t seed = 1, dseed = 1;
    int starts = 3, dirs = 1, json = 0, quiet = 0, rc = DS_EXIT_USAGE;
    const char *csv = NULL;
    cont_row *rows = NULL;
    size_t nrows = 0;
    prep_ctx pc = {0};
    double *init = NULL;
    static const struct option lo[] = {{"agents", required_argument, NULL, 'N'},
                                       {"coupling", required_argument, NULL, 'a'},
                                       {"mu", required_argument, NULL, 'm'},
                                       {"sigma", required_argument, NULL, 's'},
                                       {"start", required_argument, NULL, 'S'},
                                       {"direction", required_argument, NULL, 'D'},
                                       {"t-step", required_argument, NULL, 'T'},
                                       {"window-fraction", required_argument, NULL, 'F'},
                                       {"dt", required_argument, NULL, 'd'},
                                       {"seed", required_argument, NULL, 'e'},
                                       {"delay-seed", required_argument, NULL, 'E'},
                                       {"csv", required_argument, NULL, 'c'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"quiet", no_argument, NULL, 'q'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    int c, e = 0;
    optind = 1;
    opterr = 0;
    while (!e && (c = getopt_long(argc, argv, ":N:a:qh", lo, NULL)) != -1) {
        switch (c) {
        case 'N':
            e = cli_parse_size("--agents", optarg, 2, &n);
            break;
        case 'a':
            e = cli_parse_double("--coupling", optarg, 0, &a);
            if (!e && a <= 0.0)
                e = cli_usage_error("--coupling", "must be > 0, got %s", optarg);
            break;
        case 'm':
            e = cli_parse_double("--mu", optarg, 0, &mu);
            if (!e && mu < 0.0)
                e = cli_usage_error("--mu", "must be >= 0, got %s", optarg);
            break;
        case 's':
            free(sig);
            e = cli_parse_values("--sigma", optarg, &sig, &nsig);
            for (size_t q = 0; !e && q < nsig; q++)
                if (sig[q] < 0.0)
                    e = cli_usage_error("--sigma", "value %g is negative", sig[q]);
            break;
        case 'S':
            starts = !strcmp(optarg, "rotating") ? 1
                     : !strcmp(optarg, "ring")   ? 2
                     : !strcmp(optarg, "both")   ? 3
                                                 : 0;
            if (!starts)
                e = cli_usage_error("--start", "expected rotating, ring or both, got '%s'", optarg);
            break;
        case 'D':
            dirs = !strcmp(optarg, "up")     ? 1
                   : !strcmp(optarg, "down") ? 2
                   : !strcmp(optarg, "both") ? 3
                                             : 0;
            if (!dirs)
                e = cli_usage_error("--direction", "expected up, down or both, got '%s'", optarg);
            break;
        case 'T':
            e = cli_parse_double("--t-step", optarg, 0, &t_step);
            if (!e && t_step <= 0.0)
                e = cli_usage_error("--t-step", "must be > 0, got %s", optarg);
            break;
        case 'F':
            e = cli_parse_double("--window-fraction", optarg, 0, &frac);
            if (!e && !(frac > 0.0 && frac <= 1.0))
                e = cli_usage_error("--window-fraction", "must be in (0, 1], got %s", optarg);
            break;
        case 'd':
            e = cli_parse_double("--dt", optarg, 0, &dt);
            if (!e && dt <= 0.0)
                e = cli_usage_error("--dt", "must be > 0, got %s", optarg);
            break;
        case 'e':
            e = cli_parse_u64("--seed", optarg, &seed);
            break;
        case 'E':
            e = cli_parse_u64("--delay-seed", optarg, &dseed);
            break;
        case 'c':
            csv = optarg;
            break;
        case 'j':
            json = 1;
            break;
        case 'q':
            quiet = 1;
            break;
        case 'h':
            help(stdout);
            free(sig);
            return 0;
        case ':':
        default:
            e = cli_getopt_error(argv, c, "continue");
        }
    }
    if (e)
        goto cleanup;
    if (optind < argc) {
        cli_usage_error(argv[optind], "unexpected argument");
        goto cleanup;
    }
    if (!sig && cli_parse_values("--sigma", "0:0.5:26", &sig, &nsig))
        goto cleanup;
    if (csv && cli_check_writable("--csv", csv))
        goto cleanup;
    rc = DS_EXIT_RUNTIME;
    pc.n = n;
    pc.phase = malloc(n * sizeof *pc.phase);
    pc.offset = malloc(2 * n * sizeof *pc.offset);
    pc.sense = malloc(n * sizeof *pc.sense);
    init = malloc(4 * n * sizeof *init);
    size_t maxrows = 2 * 2 * nsig;
    rows = calloc(maxrows, sizeof *rows);
    if (!pc.phase || !pc.offset || !pc.sense || !init || !rows) {
        cli_runtime_error("out of memory");
        goto cleanup;
    }
    cli_catch_signals();
    for (int start = 0; start < 2; start++) {
        if (!(starts & (1 << start)))
            continue;
        int ring = start == 1;
        if (prepare(ring, n, a, mu, seed, &pc, init)) {
            rc = cli_usage_error("--mu", "no %s state of the fixed-delay swarm at a = %g, mu = %g",
                                 ring ? "ring" : "rotating", a, mu);
            goto cleanup;
        }
        ds_history *h = NULL;
        int first = 1;
        for (int dir = 0; dir < 2; dir++) {
            if (!(dirs & (1 << dir)))
                continue;
            for (size_t q = 0; q < nsig; q++) {
                size_t idx = dir == 0 ? q : nsig - 1 - q;
                if (dir == 1 && (dirs & 1) && q == 0)
                    continue; /* down after up starts from the last up step */
                ds_params p = ds_params_default();
                p.n = n;
                p.a = a;
                p.delay.mu = mu;
                p.delay.sigma = sig[idx];
                p.delay_seed = dseed;
                p.dt = dt;
                p.window_t1 = (1.0 - frac) * t_step;
                p.window_t2 = t_step;
                p.history = DS_HISTORY_CALLBACK;
                if (first) {
                    p.initial = init;
                    p.history_fn = prep_history;
                    p.history_ctx = &pc;
                } else {
                    p.initial = ds_history_state(h);
                    p.history_fn = ds_history_eval;
                    p.history_ctx = h;
                }
                ds_swarm *s = NULL;
                ds_status st = ds_swarm_create(&p, &s);
                if (st != DS_OK) {
                    ds_history_free(h);
                    rc = cli_exit_code(st);
                    cli_runtime_error("sigma = %g: %s", sig[idx], ds_strerror(st));
                    goto cleanup;
                }
                ds_stop_reason why;
                ds_swarm_integrate(s, t_step, NULL, NULL, &why);
                cont_row *row = &rows[nrows++];
                snprintf(row->branch, sizeof row->branch, "%s-%s", ring ? "ring" : "rotating",
                         dir == 0 ? "up" : "down");
                snprintf(row->direction, sizeof row->direction, "%s", dir == 0 ? "up" : "down");
                row->step = q;
                row->sigma = sig[idx];
                ds_swarm_summary(s, NULL, &row->sm);
                ds_history_free(h);
                h = NULL;
                st = ds_history_create(s, &h);
                ds_swarm_free(s);
                first = 0;
                if (st != DS_OK) {
                    cli_runtime_error("out of memory");
                    goto cleanup;
                }
                if (!quiet)
                    fprintf(stderr, "continue %s: sigma = %.4g: %s, <dr> = %.4f\n", row->branch,
                            row->sigma, ds_state_name(row->sm.state), row->sm.mean_distance);
                if (why != DS_STOP_FINISHED || cli_interrupted()) {
                    ds_history_free(h);
                    cli_runtime_error("stopped at sigma = %g (%s)", sig[idx],
                                      cli_interrupted() ? "interrupted" : ds_stop_reason_name(why));
                    goto cleanup;
                }
            }
        }
        ds_history_free(h);
    }
    if (csv) {
        char *tmp = NULL;
        FILE *f = cli_atomic_open("--csv", csv, &tmp);
        if (!f)
            goto cleanup;
        fprintf(f, "branch,direction,step,sigma,mean_distance,state,com_speed,polarization\n");
        for (size_t q = 0; q < nrows; q++)
            fprintf(f, "%s,%s,%zu,%.17g,%.17g,%s,%.17g,%.17g\n", rows[q].branch, rows[q].direction,
                    rows[q].step, rows[q].sigma, rows[q].sm.mean_distance,
                    ds_state_name(rows[q].sm.state), rows[q].sm.com_speed, rows[q].sm.polarization);
        if (cli_atomic_close(f, "--csv", csv, tmp, 1) != 0)
            goto cleanup;
    }
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_int(&j, "N", (long long)n);
        cli_json_num(&j, "a", a);
        cli_json_num(&j, "mu", mu);
        cli_json_num(&j, "t_step", t_step);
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
    rc = 0;
cleanup:
    free(sig);
    free(rows);
    free(init);
    free(pc.phase);
    free(pc.offset);
    free(pc.sense);
    return rc;
}
