/*
 * cmd_meanfield.c - `delayswarm meanfield`: integrates the mean-field DDE of the centre of mass
 * (Eq. (mean_field) of the paper), reports its asymptotic state beside the closed-form
 * translating and rotating states, and writes R(t) as CSV (--csv), HDF5 (--output) and a figure
 * (--plot).
 */
#include "commands.h"
#include "delayswarm_analysis.h"
#include "util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int parse_vec(const char *opt, const char *text, double v[2]) {
    double *vals = NULL;
    size_t n = 0;
    if (cli_parse_values(opt, text, &vals, &n))
        return DS_EXIT_USAGE;
    int rc = 0;
    if (n != 2 || strchr(text, ':'))
        rc = cli_usage_error(opt, "expected X,Y, got '%s'", text);
    else {
        v[0] = vals[0];
        v[1] = vals[1];
    }
    free(vals);
    return rc;
}

int cmd_meanfield(int argc, char **argv) {
    static const struct option longopts[] = {{"coupling", required_argument, NULL, 'a'},
                                             {"mu", required_argument, NULL, 'm'},
                                             {"sigma", required_argument, NULL, 's'},
                                             {"dt", required_argument, NULL, 'd'},
                                             {"t-end", required_argument, NULL, 'T'},
                                             {"r0", required_argument, NULL, 'r'},
                                             {"v0", required_argument, NULL, 'v'},
                                             {"history", required_argument, NULL, 'H'},
                                             {"window", required_argument, NULL, 'w'},
                                             {"swirl", required_argument, NULL, 'S'},
                                             {"csv", required_argument, NULL, 'c'},
                                             {"json", no_argument, NULL, 'j'},
                                             {"plot", required_argument, NULL, 'p'},
                                             {"output", required_argument, NULL, 'o'},
                                             {"every", required_argument, NULL, 'e'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    ds_meanfield_params p = ds_meanfield_params_default();
    p.swirl = 0.01; /* off the line of r0 and v0, so that a rotation can develop */
    double t_end = 300.0;
    const char *csv = NULL, *plot = NULL, *output = NULL;
    size_t every = 1;
    int json = 0, c, rc = DS_EXIT_OK;
    ds_meanfield *m = NULL;
    FILE *f = NULL;
    char *csv_tmp = NULL;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":a:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'a':
            if (cli_parse_double("--coupling", optarg, 0, &p.a))
                return DS_EXIT_USAGE;
            break;
        case 'm':
            if (cli_parse_double("--mu", optarg, 0, &p.delay.mu))
                return DS_EXIT_USAGE;
            break;
        case 's':
            if (cli_parse_double("--sigma", optarg, 0, &p.delay.sigma))
                return DS_EXIT_USAGE;
            if (p.delay.sigma < 0.0)
                return cli_usage_error("--sigma", "must be >= 0, got %g", p.delay.sigma);
            break;
        case 'd':
            if (cli_parse_double("--dt", optarg, 0, &p.dt))
                return DS_EXIT_USAGE;
            if (!(p.dt > 0.0))
                return cli_usage_error("--dt", "must be > 0, got %g", p.dt);
            break;
        case 'T':
            if (cli_parse_double("--t-end", optarg, 0, &t_end))
                return DS_EXIT_USAGE;
            if (!(t_end > 0.0))
                return cli_usage_error("--t-end", "must be > 0, got %g", t_end);
            break;
        case 'r':
            if (parse_vec("--r0", optarg, p.r0))
                return DS_EXIT_USAGE;
            break;
        case 'v':
            if (parse_vec("--v0", optarg, p.v0))
                return DS_EXIT_USAGE;
            break;
        case 'H':
            if (!strcmp(optarg, "constant"))
                p.history = DS_HISTORY_CONSTANT;
            else if (!strcmp(optarg, "linear"))
                p.history = DS_HISTORY_LINEAR;
            else
                return cli_usage_error("--history", "expected constant or linear, got '%s'",
                                       optarg);
            break;
        case 'w':
            if (cli_parse_pair("--window", optarg, &p.window_t1, &p.window_t2))
                return DS_EXIT_USAGE;
            if (p.window_t1 < 0.0 || p.window_t1 >= p.window_t2)
                return cli_usage_error("--window", "needs 0 <= T1 < T2, got '%s'", optarg);
            break;
        case 'S':
            if (cli_parse_double("--swirl", optarg, 0, &p.swirl))
                return DS_EXIT_USAGE;
            break;
        case 'c':
            csv = optarg;
            break;
        case 'j':
            json = 1;
            break;
        case 'p':
            if (cli_check_figure_path("--plot", optarg))
                return DS_EXIT_USAGE;
            plot = optarg;
            break;
        case 'o':
            if (!cli_has_ext(optarg, ".h5") && !cli_has_ext(optarg, ".hdf5"))
                return cli_usage_error("--output", "'%s': expected a .h5 or .hdf5 file", optarg);
            output = optarg;
            break;
        case 'e':
            if (cli_parse_size("--every", optarg, 1, &every))
                return DS_EXIT_USAGE;
            break;
        case 'h':
            printf(
                "usage: delayswarm meanfield [-a A] [--mu M] [--sigma S] [--dt DT] [--t-end T]\n"
                "       [--r0 X,Y] [--v0 X,Y] [--history constant|linear] [--window T1:T2]\n"
                "       [--swirl E] [--csv FILE] [--output FILE.h5 [--every K]]\n"
                "       [--plot FILE.png|svg|pdf] [--json]\n\n"
                "Heun integration of R'' = (1 - |R'|^2) R' - a (R - int rho(tau) R(t - tau) dtau)\n"
                "with the Gaussian delay (location mu = tau_0, scale sigma) truncated to tau >= "
                "0.\n"
                "History for t < 0: R = r0 (constant, default) or r0 + t v0 (linear), plus\n"
                "E (sin t, 1 - cos t) (default E = 0.01). The state is\n"
                "classified over the window (default: the last 20%%). Defaults a = 2, mu = 2,\n"
                "sigma = 0, dt = 0.01, t-end = 300, r0 = 0,0, v0 = 0.1,0.\n"
                "--output writes /meanfield/{time,position,velocity} (every K-th step and the\n"
                "last) with /parameters and /summary attributes; --plot draws R(t) in the\n"
                "plane and |R'(t)| against t.\n");
            return DS_EXIT_OK;
        case ':':
        default:
            return cli_getopt_error(argv, c, "meanfield");
        }
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    if (ds_delay_dist_check(&p.delay) != DS_OK)
        return cli_usage_error("--mu", "mu = %g with sigma = %g is not a valid delay distribution",
                               p.delay.mu, p.delay.sigma);
    if (p.window_t2 > t_end)
        return cli_usage_error("--window", "ends after --t-end (%g)", t_end);
    ds_status st = ds_meanfield_create(&p, t_end, &m);
    if (st != DS_OK) {
        if (st == DS_ERR_TOO_BIG)
            rc = cli_usage_error(
                "--t-end",
                "the trajectory would need more than 1 GiB; raise --dt or lower --t-end");
        else
            rc = cli_exit_code(st), cli_runtime_error("meanfield: %s", ds_strerror(st));
        goto cleanup;
    }
    ds_stop_reason reason;
    st = ds_meanfield_integrate(m, &reason);
    ds_meanfield_summary sm;
    if (st == DS_OK)
        st = ds_meanfield_summarize(m, &sm);
    if (st != DS_OK) {
        rc = cli_runtime_error("meanfield: %s", ds_strerror(st));
        goto cleanup;
    }
    if (csv) {
        f = cli_atomic_open("--csv", csv, &csv_tmp);
        if (!f) {
            rc = DS_EXIT_RUNTIME;
            goto cleanup;
        }
        const double *R, *V;
        size_t n = ds_meanfield_samples(m, &R, &V);
        fprintf(f, "t,x,y,vx,vy\n");
        for (size_t k = 0; k < n; k++)
            fprintf(f, "%.10g,%.17g,%.17g,%.17g,%.17g\n", (double)k * p.dt, R[2 * k], R[2 * k + 1],
                    V[2 * k], V[2 * k + 1]);
    }
    if (output) {
        st = ds_meanfield_write_h5(m, output, every);
        if (st != DS_OK) {
            rc = cli_runtime_error("%s: %s", output, ds_strerror(st));
            goto cleanup;
        }
    }
    if (plot) {
        st = ds_plot_meanfield(plot, m, 0, 0);
        if (st != DS_OK) {
            rc = cli_runtime_error("%s: %s", plot, ds_strerror(st));
            goto cleanup;
        }
    }
    double freq[8], rad[8];
    size_t nrot = 0;
    ds_meanfield_rotating_states(p.a, &p.delay, 8, freq, rad, &nrot);
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_num(&j, "a", p.a);
        cli_json_num(&j, "mu", p.delay.mu);
        cli_json_str(&j, "mu_is", "tau_0 (location of the truncated Gaussian)");
        cli_json_num(&j, "sigma", p.delay.sigma);
        cli_json_num(&j, "mean_delay", ds_delay_dist_mean(&p.delay));
        cli_json_num(&j, "dt", p.dt);
        cli_json_num(&j, "t_end", t_end);
        cli_json_str(&j, "stop_reason", reason == DS_STOP_DIVERGED ? "diverged" : "finished");
        cli_json_num(&j, "window_t1", sm.t1);
        cli_json_num(&j, "window_t2", sm.t2);
        cli_json_str(&j, "state", ds_state_name(sm.state));
        cli_json_num(&j, "speed", sm.speed);
        cli_json_num(&j, "radius", sm.radius);
        cli_json_num(&j, "frequency", sm.frequency);
        cli_json_object(&j, "closed_form");
        cli_json_num(&j, "translating_speed", ds_meanfield_translating_speed(p.a, &p.delay));
        cli_json_array(&j, "rotating");
        for (size_t k = 0; k < nrot; k++) {
            cli_json_object(&j, NULL);
            cli_json_num(&j, "frequency", freq[k]);
            cli_json_num(&j, "radius", rad[k]);
            cli_json_object_end(&j);
        }
        cli_json_array_end(&j);
        cli_json_num(&j, "global_bifurcation_a", ds_meanfield_global_coupling(&p.delay));
        cli_json_object_end(&j);
        cli_json_end(&j);
    } else {
        printf("state %s: speed %.6g, radius %.6g, frequency %.6g (window %g..%g)\n",
               ds_state_name(sm.state), sm.speed, sm.radius, sm.frequency, sm.t1, sm.t2);
    }
    if (reason == DS_STOP_DIVERGED)
        rc = cli_runtime_error("meanfield: the solution diverged");
cleanup:
    if (f) {
        int crc = cli_atomic_close(f, "--csv", csv, csv_tmp, rc == DS_EXIT_OK);
        rc = rc ? rc : crc;
    }
    ds_meanfield_free(m);
    return rc;
}
