/*
 * cmd_bifurcation.c - `delayswarm bifurcation`: the pitchfork, Hopf (approximate and exact) and
 * global-bifurcation curves and the ZFH points in the (a, mu) plane, mu = tau_0, for one or more
 * sigma, as CSV (sigma,curve,n,omega,a,mu) and JSON, and the paper's figure (--plot).
 */
#include "commands.h"
#include "delayswarm_analysis.h"
#include "runio.h"
#include "util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void zfh_json(cli_json *j, const char *key, ds_status st, const ds_zfh *z) {
    cli_json_object(j, key);
    cli_json_str(j, "status", st == DS_OK ? "ok" : st == DS_ERR_NOT_FOUND ? "none" : "invalid");
    if (st == DS_ERR_NOT_FOUND)
        cli_json_str(j, "message",
                     "no ZFH point exists here (the approximation has none for sigma >= 1)");
    cli_json_array(j, "points");
    for (int k = 0; k < z->count; k++) {
        cli_json_object(j, NULL);
        cli_json_num(j, "a", z->a[k]);
        cli_json_num(j, "mu", z->mu[k]);
        cli_json_object_end(j);
    }
    cli_json_array_end(j);
    cli_json_object_end(j);
}

int cmd_bifurcation(int argc, char **argv) {
    static const struct option longopts[] = {{"sigma", required_argument, NULL, 's'},
                                             {"csv", required_argument, NULL, 'c'},
                                             {"json", no_argument, NULL, 'j'},
                                             {"n-max", required_argument, NULL, 'n'},
                                             {"a-max", required_argument, NULL, 'A'},
                                             {"mu-max", required_argument, NULL, 'M'},
                                             {"plot", required_argument, NULL, 'p'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    static const double def_sigma[] = {0.0, 0.2, 0.4, 0.6};
    double *sig = NULL;
    size_t ns = 0;
    const char *csv = NULL, *plot = NULL;
    int json = 0, c, rc = DS_EXIT_OK;
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    FILE *f = NULL;
    char *csv_tmp = NULL;
    ds_bifurcation **bf = NULL;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        switch (c) {
        case 's':
            free(sig);
            if ((rc = cli_parse_values("--sigma", optarg, &sig, &ns)))
                goto cleanup;
            break;
        case 'c':
            csv = optarg;
            break;
        case 'j':
            json = 1;
            break;
        case 'p':
            if ((rc = cli_check_figure_path("--plot", optarg)))
                goto cleanup;
            plot = optarg;
            break;
        case 'n':
            if ((rc = cli_parse_int("--n-max", optarg, 0, 100, &bp.n_max)))
                goto cleanup;
            break;
        case 'A':
            if ((rc = cli_parse_double("--a-max", optarg, 0, &bp.a_max)))
                goto cleanup;
            if (!(bp.a_max > 0.0)) {
                rc = cli_usage_error("--a-max", "must be > 0, got %g", bp.a_max);
                goto cleanup;
            }
            break;
        case 'M':
            if ((rc = cli_parse_double("--mu-max", optarg, 0, &bp.mu_max)))
                goto cleanup;
            if (!(bp.mu_max > 0.0)) {
                rc = cli_usage_error("--mu-max", "must be > 0, got %g", bp.mu_max);
                goto cleanup;
            }
            break;
        case 'h':
            printf("usage: delayswarm bifurcation [--sigma S[,S...]] [--csv FILE] [--json]\n"
                   "                              [--plot FILE.png|svg|pdf]\n"
                   "                              [--n-max K] [--a-max A] [--mu-max M]\n\n"
                   "Curves in the (a, mu) plane, mu = tau_0 (the location of the truncated\n"
                   "Gaussian; the paper's mu_tau ~ tau_0). CSV columns sigma,curve,n,omega,a,mu\n"
                   "with curve in pitchfork (a E[tau] = 1), pitchfork_approx (a mu = 1), hopf\n"
                   "(Eq. (hopf)), hopf_exact (D(i omega) = 0, exact transform), global\n"
                   "(a E[tau^2] = 2) and global_approx. Default sigma 0,0.2,0.4,0.6.\n"
                   "--plot draws the paper's figure, one panel per sigma: Hopf blue (exact\n"
                   "dashed), pitchfork red, global green, ZFH points as discs.\n");
            goto cleanup;
        case ':':
        default:
            rc = cli_getopt_error(argv, c, "bifurcation");
            goto cleanup;
        }
    }
    if (optind < argc) {
        rc = cli_usage_error(argv[optind], "unexpected argument");
        goto cleanup;
    }
    if (!sig) {
        ns = 4;
        sig = malloc(sizeof def_sigma);
        if (!sig) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        memcpy(sig, def_sigma, sizeof def_sigma);
    }
    for (size_t i = 0; i < ns; i++)
        if (sig[i] < 0.0) {
            rc = cli_usage_error("--sigma", "must be >= 0, got %g", sig[i]);
            goto cleanup;
        }
    bf = calloc(ns, sizeof *bf);
    if (!bf) {
        rc = cli_runtime_error("out of memory");
        goto cleanup;
    }
    cli_test_point("bifurcation:curves");
    for (size_t i = 0; i < ns; i++) {
        /* The curves of one sigma take under a second (tests/cli_analysis.sh): polled between
         * them; nothing has been written yet. */
        if (cli_interrupted()) {
            rc = cli_runtime_error("bifurcation: interrupted; no output files were written");
            goto cleanup;
        }
        bp.sigma = sig[i];
        ds_status st = ds_bifurcation_create(&bp, &bf[i]);
        if (st != DS_OK) {
            rc = cli_runtime_error("bifurcation at sigma = %g: %s", sig[i], ds_strerror(st));
            goto cleanup;
        }
    }
    if (csv) {
        f = cli_atomic_open("--csv", csv, &csv_tmp);
        if (!f) {
            rc = DS_EXIT_RUNTIME;
            goto cleanup;
        }
        fprintf(f, "sigma,curve,n,omega,a,mu\n");
        for (size_t i = 0; i < ns; i++)
            for (size_t k = 0; k < ds_bifurcation_curve_count(bf[i]); k++) {
                const ds_curve *cv = ds_bifurcation_curve(bf[i], k);
                for (size_t q = 0; q < cv->count; q++)
                    fprintf(f, "%.17g,%s,%d,%.17g,%.17g,%.17g\n", sig[i],
                            ds_curve_kind_name(cv->kind), cv->n, cv->pts[q].omega, cv->pts[q].a,
                            cv->pts[q].mu);
            }
    }
    if (plot) {
        ds_status st = ds_plot_bifurcation(plot, (const ds_bifurcation *const *)bf, ns, 0, 0);
        if (st != DS_OK) {
            rc = cli_runtime_error("%s: %s", plot, ds_strerror(st));
            goto cleanup;
        }
    }
    if (json || (!csv && !plot)) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "mu_is",
                     "tau_0 (location of the truncated Gaussian, truncated to tau >= 0)");
        cli_json_array(&j, "panels");
        for (size_t i = 0; i < ns; i++) {
            ds_zfh za, ze;
            ds_status sa = ds_zfh_approx(sig[i], &za);
            ds_status se = ds_zfh_exact(sig[i], 0.0, INFINITY, &ze);
            double amax, mumax;
            ds_bifurcation_box(bf[i], &amax, &mumax);
            cli_json_object(&j, NULL);
            cli_json_num(&j, "sigma", sig[i]);
            cli_json_num(&j, "a_max", amax);
            cli_json_num(&j, "mu_max", mumax);
            cli_json_object(&j, "zfh");
            zfh_json(&j, "approximate", sa, &za);
            zfh_json(&j, "exact", se, &ze);
            cli_json_object_end(&j);
            cli_json_array(&j, "hopf_exact");
            for (size_t k = 0; k < ds_bifurcation_curve_count(bf[i]); k++) {
                const ds_curve *cv = ds_bifurcation_curve(bf[i], k);
                if (cv->kind != DS_CURVE_HOPF_EXACT)
                    continue;
                cli_json_object(&j, NULL);
                cli_json_int(&j, "n", cv->n);
                cli_json_int(&j, "points", (long long)cv->count);
                cli_json_num(&j, "max_deviation", cv->max_deviation);
                cli_json_object(&j, "parts_from_approximation_at");
                cli_json_num(&j, "omega", cv->part.omega);
                cli_json_num(&j, "a", cv->part.a);
                cli_json_num(&j, "mu", cv->part.mu);
                cli_json_object_end(&j);
                cli_json_object_end(&j);
            }
            cli_json_array_end(&j);
            cli_json_object_end(&j);
        }
        cli_json_array_end(&j);
        cli_json_end(&j);
    }
cleanup:
    if (f) {
        int crc = cli_atomic_close(f, "--csv", csv, csv_tmp, rc == DS_EXIT_OK);
        rc = rc ? rc : crc;
    }
    for (size_t i = 0; bf && i < ns; i++)
        ds_bifurcation_free(bf[i]);
    free(bf);
    free(sig);
    return rc;
}
