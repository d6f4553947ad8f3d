/*
 * cmd_simulate.c - `delayswarm simulate`: one run of the swarm DDE with its diagnostics, HDF5
 * trajectory, final-state CSV, JSON summary and snapshot figure.
 */
#include "commands.h"
#include "runio.h"
#include "util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *f) {
    fprintf(f,
            "usage: delayswarm simulate [options]\n\n"
            "Integrates Eq. (1) of the paper: N agents, self-propulsion (1-|v|^2)v, attraction\n"
            "a/N sum_j (r_i(t) - r_j(t - tau_ij)), one symmetric delay per pair, by Heun's method\n"
            "with quadratic Lagrange interpolation of the history.\n\n"
            "model:\n"
            "  -N, --agents N         agents (default 50)\n"
            "  -a, --coupling A       coupling a (default 2)\n"
            "      --mu M             tau_0, location of the delay Gaussian (default 2)\n"
            "      --sigma S          tau_1, its scale; 0 = every pair has tau = mu (default 0)\n"
            "      --delay-min T      truncation of the delays, lower bound (default 0)\n"
            "      --delay-max T      upper bound (default inf)\n"
            "      --delays FILE.csv  explicit N x N delay matrix (symmetric, zero diagonal)\n"
            "      --allow-asymmetric accept a matrix with tau_ij != tau_ji\n"
            "      --initial FILE.csv initial state, one agent per line: x,y or x,y,vx,vy\n"
            "      --box L            initial positions uniform in [0,L]^2 at rest (default 1)\n"
            "      --history KIND     t < 0: constant (r(0), default) or linear (r(0) + t v(0))\n"
            "      --seed K           initial-condition seed (default 1)\n"
            "      --delay-seed K     delay seed (default 1)\n"
            "numerics:\n"
            "      --dt H             step (default 0.01)\n"
            "      --t-end T          final time (default 300)\n"
            "      --threads K        OpenMP threads inside the run (default 1; 0 = all)\n"
            "      --max-memory GB    refuse runs estimated above this (default: physical memory)\n"
            "diagnostics:\n"
            "      --window T1:T2     averaging window of <dr> (default: last 20%% of the run)\n"
            "      --ring-fraction F  ring if <dr> >= F/sqrt(a) (default 0.5)\n"
            "      --speed-tol V      speeds below V count as rest (default 0.05)\n"
            "      --alignment X      translating if |<V>|/<|V|> >= X (default 0.9)\n"
            "output:\n"
            "      --output FILE.h5   H5MD trajectory (positions, velocities, observables)\n"
            "      --every K          write a frame every K steps (default 10)\n"
            "      --final FILE.csv   final state x,y,vx,vy per agent (%%.17g)\n"
            "      --json             one JSON object with the results on stdout\n"
            "      --plot FILE        final positions, velocity arrows, last snapshots (.png .svg "
            ".pdf)\n"
            "      --snapshots K      snapshots in the plot (default 3)\n"
            "      --snapshot-spacing T  time between them (default 1.2: t = 297.6, 298.8, 300)\n"
            "      --checkpoint FILE  save the whole state at the end (history included)\n"
            "      --restart FILE     continue a checkpoint to --t-end; the model comes from the\n"
            "                         file (model options are ignored); bit-identical to one run\n"
            "  -q, --quiet            no progress on stderr\n"
            "  -h, --help             this text\n\n"
            "exit codes: 0 success, 1 run-time failure (divergence, I/O), 2 bad usage or input\n");
}

enum {
    OPT_MU = 256,
    OPT_SIGMA,
    OPT_DMIN,
    OPT_DMAX,
    OPT_DELAYS,
    OPT_ASYM,
    OPT_INITIAL,
    OPT_BOX,
    OPT_HISTORY,
    OPT_SEED,
    OPT_DSEED,
    OPT_DT,
    OPT_TEND,
    OPT_THREADS,
    OPT_MAXMEM,
    OPT_WINDOW,
    OPT_RINGF,
    OPT_STOL,
    OPT_ALIGN,
    OPT_OUTPUT,
    OPT_EVERY,
    OPT_FINAL,
    OPT_JSON,
    OPT_PLOT,
    OPT_NSNAP,
    OPT_SSPACE,
    OPT_CKPT,
    OPT_RESTART
};

static const struct option longopts[] = {
    {"agents", required_argument, NULL, 'N'},
    {"coupling", required_argument, NULL, 'a'},
    {"mu", required_argument, NULL, OPT_MU},
    {"sigma", required_argument, NULL, OPT_SIGMA},
    {"delay-min", required_argument, NULL, OPT_DMIN},
    {"delay-max", required_argument, NULL, OPT_DMAX},
    {"delays", required_argument, NULL, OPT_DELAYS},
    {"allow-asymmetric", no_argument, NULL, OPT_ASYM},
    {"initial", required_argument, NULL, OPT_INITIAL},
    {"box", required_argument, NULL, OPT_BOX},
    {"history", required_argument, NULL, OPT_HISTORY},
    {"seed", required_argument, NULL, OPT_SEED},
    {"delay-seed", required_argument, NULL, OPT_DSEED},
    {"dt", required_argument, NULL, OPT_DT},
    {"t-end", required_argument, NULL, OPT_TEND},
    {"threads", required_argument, NULL, OPT_THREADS},
    {"max-memory", required_argument, NULL, OPT_MAXMEM},
    {"window", required_argument, NULL, OPT_WINDOW},
    {"ring-fraction", required_argument, NULL, OPT_RINGF},
    {"speed-tol", required_argument, NULL, OPT_STOL},
    {"alignment", required_argument, NULL, OPT_ALIGN},
    {"output", required_argument, NULL, OPT_OUTPUT},
    {"every", required_argument, NULL, OPT_EVERY},
    {"final", required_argument, NULL, OPT_FINAL},
    {"json", no_argument, NULL, OPT_JSON},
    {"plot", required_argument, NULL, OPT_PLOT},
    {"snapshots", required_argument, NULL, OPT_NSNAP},
    {"snapshot-spacing", required_argument, NULL, OPT_SSPACE},
    {"checkpoint", required_argument, NULL, OPT_CKPT},
    {"restart", required_argument, NULL, OPT_RESTART},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

int cmd_simulate(int argc, char **argv) {
    run_options o;
    run_options_default(&o);
    int rc = DS_EXIT_USAGE, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":N:a:qh", longopts, NULL)) != -1) {
        int e = 0;
        switch (c) {
        case 'N':
            e = cli_parse_size("--agents", optarg, 0, &o.p.n);
            o.n_given = 1;
            break;
        case 'a':
            e = cli_parse_double("--coupling", optarg, 0, &o.p.a);
            break;
        case OPT_MU:
            e = cli_parse_double("--mu", optarg, 0, &o.p.delay.mu);
            break;
        case OPT_SIGMA:
            e = cli_parse_double("--sigma", optarg, 0, &o.p.delay.sigma);
            break;
        case OPT_DMIN:
            e = cli_parse_double("--delay-min", optarg, 0, &o.p.delay.lower);
            break;
        case OPT_DMAX:
            e = cli_parse_double("--delay-max", optarg, 1, &o.p.delay.upper);
            break;
        case OPT_DELAYS:
            o.delays_path = optarg;
            break;
        case OPT_ASYM:
            o.p.allow_asymmetric = 1;
            break;
        case OPT_INITIAL:
            o.initial_path = optarg;
            break;
        case OPT_BOX:
            e = cli_parse_double("--box", optarg, 0, &o.p.box);
            break;
        case OPT_HISTORY:
            if (!strcmp(optarg, "constant"))
                o.p.history = DS_HISTORY_CONSTANT;
            else if (!strcmp(optarg, "linear"))
                o.p.history = DS_HISTORY_LINEAR;
            else
                e = cli_usage_error("--history", "expected constant or linear, got '%s'", optarg);
            break;
        case OPT_SEED:
            e = cli_parse_u64("--seed", optarg, &o.p.seed);
            break;
        case OPT_DSEED:
            e = cli_parse_u64("--delay-seed", optarg, &o.p.delay_seed);
            break;
        case OPT_DT:
            e = cli_parse_double("--dt", optarg, 0, &o.p.dt);
            break;
        case OPT_TEND:
            e = cli_parse_double("--t-end", optarg, 0, &o.t_end);
            break;
        case OPT_THREADS:
            e = cli_parse_int("--threads", optarg, 0, 1024, &o.p.threads);
            break;
        case OPT_MAXMEM: {
            double gb;
            e = cli_parse_double("--max-memory", optarg, 0, &gb);
            if (!e && gb <= 0.0)
                e = cli_usage_error("--max-memory", "must be > 0 (GB), got %s", optarg);
            if (!e)
                o.p.max_memory = (size_t)(gb * 1073741824.0);
            break;
        }
        case OPT_WINDOW:
            e = cli_parse_pair("--window", optarg, &o.p.window_t1, &o.p.window_t2);
            if (!e && o.p.window_t1 < 0.0)
                e = cli_usage_error("--window", "T1 must be >= 0, got %g", o.p.window_t1);
            o.window_given = 1;
            break;
        case OPT_RINGF:
            e = cli_parse_double("--ring-fraction", optarg, 0, &o.cp.ring_fraction);
            break;
        case OPT_STOL:
            e = cli_parse_double("--speed-tol", optarg, 0, &o.cp.speed_tol);
            break;
        case OPT_ALIGN:
            e = cli_parse_double("--alignment", optarg, 0, &o.cp.alignment);
            break;
        case OPT_OUTPUT:
            o.output = optarg;
            break;
        case OPT_EVERY:
            e = cli_parse_size("--every", optarg, 1, &o.every);
            break;
        case OPT_FINAL:
            o.final_path = optarg;
            break;
        case OPT_JSON:
            o.json = 1;
            break;
        case OPT_PLOT:
            o.plot = optarg;
            break;
        case OPT_NSNAP:
            e = cli_parse_size("--snapshots", optarg, 1, &o.nsnap);
            if (!e && o.nsnap > 16)
                e = cli_usage_error("--snapshots", "at most 16, got %s", optarg);
            break;
        case OPT_SSPACE:
            e = cli_parse_double("--snapshot-spacing", optarg, 0, &o.snap_spacing);
            if (!e && o.snap_spacing <= 0.0)
                e = cli_usage_error("--snapshot-spacing", "must be > 0, got %s", optarg);
            break;
        case OPT_CKPT:
            o.checkpoint = optarg;
            break;
        case OPT_RESTART:
            o.restart = optarg;
            break;
        case 'q':
            o.quiet = 1;
            break;
        case 'h':
            help(stdout);
            return DS_EXIT_OK;
        case ':':
        default:
            return cli_getopt_error(argv, c, "simulate");
        }
        if (e)
            return e;
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    rc = run_simulation(&o);
    return rc;
}
