/*
 * cmd_stability.c - `delayswarm stability` (rightmost roots of the characteristic equation at
 * one (a, mu, sigma), with --verify an argument-principle count beside it) and `delayswarm
 * stability-map` (the number of unstable roots over a grid, as CSV and as a coloured map with
 * the Hopf and pitchfork curves over it). mu is tau_0, the location of the truncated Gaussian,
 * throughout.
 */
#include "commands.h"
#include "delayswarm_analysis.h"
#include "util.h"

#include <getopt.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_sigma(double s) {
    if (s < 0.0)
        return cli_usage_error("--sigma", "must be >= 0, got %g", s);
    return 0;
}

static ds_delay_dist make_dist(double mu, double sigma) {
    ds_delay_dist d = ds_delay_dist_default();
    d.mu = mu;
    d.sigma = sigma;
    return d;
}

int cmd_stability(int argc, char **argv) {
    static const struct option longopts[] = {{"coupling", required_argument, NULL, 'a'},
                                             {"mu", required_argument, NULL, 'm'},
                                             {"sigma", required_argument, NULL, 's'},
                                             {"json", no_argument, NULL, 'j'},
                                             {"verify", no_argument, NULL, 'V'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    double a = 2.0, mu = 2.0, sigma = 0.0;
    int json = 0, verify = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":a:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'a':
            if (cli_parse_double("--coupling", optarg, 0, &a))
                return DS_EXIT_USAGE;
            break;
        case 'm':
            if (cli_parse_double("--mu", optarg, 0, &mu))
                return DS_EXIT_USAGE;
            break;
        case 's':
            if (cli_parse_double("--sigma", optarg, 0, &sigma) || check_sigma(sigma))
                return DS_EXIT_USAGE;
            break;
        case 'j':
            json = 1;
            break;
        case 'V':
            verify = 1;
            break;
        case 'h':
            printf("usage: delayswarm stability [-a A] [--mu M] [--sigma S] [--verify] [--json]\n\n"
                   "Rightmost roots of D(lambda) = a (1 - L(lambda)) - lambda + lambda^2 for the\n"
                   "Gaussian delay (location mu = tau_0, scale sigma) truncated to tau >= 0; the\n"
                   "trivial root lambda = 0 is reported apart. Defaults a = 2, mu = 2, sigma = 0.\n"
                   "--verify also counts the zeros with Re > 1e-7 by the argument principle\n"
                   "(winding number of D around the rectangle that holds every unstable root)\n"
                   "and exits 1 if the two counts differ.\n");
            return DS_EXIT_OK;
        case ':':
        default:
            return cli_getopt_error(argv, c, "stability");
        }
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    ds_stability_params p = ds_stability_params_default();
    p.a = a;
    p.delay = make_dist(mu, sigma);
    if (ds_delay_dist_check(&p.delay) != DS_OK)
        return cli_usage_error("--mu", "mu = %g with sigma = %g is not a valid delay distribution",
                               mu, sigma);
    ds_stability_result r;
    ds_status st = ds_stability_compute(&p, &r);
    if (st != DS_OK) {
        cli_runtime_error("stability: %s", ds_strerror(st));
        return cli_exit_code(st);
    }
    int wound = -1, agree = 1;
    if (verify) {
        /* Every unstable root has |lambda| <= r.bound; 1e-7 keeps the trivial root outside. */
        st = ds_char_eq_count_zeros(&p.delay, a, 1e-7, r.bound + 1.0, r.bound + 1.0, &wound);
        if (st != DS_OK) {
            cli_runtime_error("stability --verify: %s",
                              st == DS_ERR_NOT_FOUND
                                  ? "a root lies on the contour Re = 1e-7 (on a bifurcation curve)"
                                  : ds_strerror(st));
            return cli_exit_code(st);
        }
        agree = wound == r.unstable;
    }
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_num(&j, "a", a);
        cli_json_num(&j, "mu", mu);
        cli_json_str(&j, "mu_is", "tau_0 (location of the truncated Gaussian)");
        cli_json_num(&j, "sigma", sigma);
        cli_json_num(&j, "mean_delay", ds_delay_dist_mean(&p.delay));
        cli_json_int(&j, "unstable_roots", r.unstable);
        cli_json_array(&j, "rightmost");
        for (size_t k = 0; k < r.count; k++) {
            cli_json_object(&j, NULL);
            cli_json_num(&j, "re", creal(r.root[k]));
            cli_json_num(&j, "im", cimag(r.root[k]));
            cli_json_num(&j, "residual", r.residual[k]);
            cli_json_object_end(&j);
        }
        cli_json_array_end(&j);
        cli_json_object(&j, "trivial_root");
        cli_json_num(&j, "re", creal(r.trivial));
        cli_json_num(&j, "im", cimag(r.trivial));
        cli_json_object_end(&j);
        cli_json_num(&j, "root_bound", r.bound);
        cli_json_int(&j, "nodes", r.nodes);
        if (verify) {
            cli_json_object(&j, "verify");
            cli_json_int(&j, "argument_principle_count", wound);
            cli_json_bool(&j, "agrees", agree);
            cli_json_object_end(&j);
        }
        cli_json_end(&j);
    } else {
        printf("a = %g, mu (tau_0) = %g, sigma = %g: %d unstable root(s)\n", a, mu, sigma,
               r.unstable);
        printf("trivial root removed: %.3g%+.3gi\n", creal(r.trivial), cimag(r.trivial));
        for (size_t k = 0; k < r.count; k++)
            printf("  %.12f %+.12fi\n", creal(r.root[k]), cimag(r.root[k]));
        if (verify)
            printf("argument principle: %d zero(s) with Re > 1e-7 (%s)\n", wound,
                   agree ? "agrees" : "DISAGREES");
    }
    if (!agree)
        return cli_runtime_error("stability --verify: %d unstable roots but the argument "
                                 "principle counts %d",
                                 r.unstable, wound);
    return DS_EXIT_OK;
}

int cmd_stability_map(int argc, char **argv) {
    static const struct option longopts[] = {
        {"coupling", required_argument, NULL, 'a'}, {"mu", required_argument, NULL, 'm'},
        {"sigma", required_argument, NULL, 's'},    {"csv", required_argument, NULL, 'c'},
        {"plot", required_argument, NULL, 'p'},     {"threads", required_argument, NULL, 't'},
        {"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0}};
    double *av = NULL, *mv = NULL, sigma = 0.0, *maxre = NULL;
    size_t na = 0, nm = 0;
    const char *csv = NULL, *plot = NULL;
    int c, rc = DS_EXIT_OK, *counts = NULL, threads = 0;
    ds_status *cell_st = NULL;
    FILE *f = NULL;
    char *csv_tmp = NULL;
    ds_bifurcation *bif = NULL;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":a:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'a':
            free(av);
            if ((rc = cli_parse_values("--coupling", optarg, &av, &na)))
                goto cleanup;
            break;
        case 'm':
            free(mv);
            if ((rc = cli_parse_values("--mu", optarg, &mv, &nm)))
                goto cleanup;
            break;
        case 's':
            if ((rc = cli_parse_double("--sigma", optarg, 0, &sigma)) || (rc = check_sigma(sigma)))
                goto cleanup;
            break;
        case 'c':
            csv = optarg;
            break;
        case 'p':
            if ((rc = cli_check_figure_path("--plot", optarg)))
                goto cleanup;
            plot = optarg;
            break;
        case 't':
            if ((rc = cli_parse_int("--threads", optarg, 0, 1024, &threads)))
                goto cleanup;
            break;
        case 'h':
            printf(
                "usage: delayswarm stability-map --sigma S -a A0:A1:n --mu M0:M1:m [--csv FILE]\n"
                "                                [--plot FILE.png|svg|pdf] [--threads K]\n\n"
                "Number of unstable roots of the characteristic equation over the grid; mu is\n"
                "tau_0. CSV columns sigma,a,mu,unstable_roots,max_re (stdout without --csv\n"
                "and --plot). --plot: the counts as a coloured map with the exact Hopf (blue)\n"
                "and pitchfork (red) curves over it; the grid values must ascend. --threads:\n"
                "grid cells in parallel (default: all cores); the output does not depend on it.\n");
            goto cleanup;
        case ':':
        default:
            rc = cli_getopt_error(argv, c, "stability-map");
            goto cleanup;
        }
    }
    if (!av || !mv) {
        rc = cli_usage_error(!av ? "--coupling" : "--mu", "is required (A0:A1:n or a list)");
        goto cleanup;
    }
    if (na * nm > 4000000) {
        rc = cli_usage_error("--coupling", "a grid of %zu x %zu cells is too large (limit 4e6)", na,
                             nm);
        goto cleanup;
    }
    for (size_t i = 0; i < nm; i++) {
        ds_delay_dist d = make_dist(mv[i], sigma);
        if (ds_delay_dist_check(&d) != DS_OK) {
            rc = cli_usage_error(
                "--mu", "mu = %g with sigma = %g is not a valid delay distribution", mv[i], sigma);
            goto cleanup;
        }
    }
    if (plot) {
        for (size_t k = 1; k < na; k++)
            if (!(av[k] > av[k - 1])) {
                rc = cli_usage_error("--coupling", "--plot needs ascending values");
                goto cleanup;
            }
        for (size_t i = 1; i < nm; i++)
            if (!(mv[i] > mv[i - 1])) {
                rc = cli_usage_error("--mu", "--plot needs ascending values");
                goto cleanup;
            }
    }
    counts = malloc(na * nm * sizeof *counts);
    maxre = malloc(na * nm * sizeof *maxre);
    cell_st = malloc(na * nm * sizeof *cell_st);
    if (!counts || !maxre || !cell_st) {
        rc = cli_runtime_error("out of memory");
        goto cleanup;
    }
    f = csv ? cli_atomic_open("--csv", csv, &csv_tmp) : plot ? NULL : stdout;
    if (csv && !f) {
        rc = DS_EXIT_RUNTIME;
        goto cleanup;
    }
    /* Cells are independent (one pseudospectral solve each, the cost of this command): solved
     * in parallel, then written in grid order, so the output is the same for any --threads. */
    int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (size_t q = 0; q < na * nm; q++) {
        ds_stability_params p = ds_stability_params_default();
        p.a = av[q % na];
        p.delay = make_dist(mv[q / na], sigma);
        ds_stability_result r;
        cell_st[q] = ds_stability_compute(&p, &r);
        counts[q] = cell_st[q] == DS_OK ? r.unstable : 0;
        maxre[q] = cell_st[q] == DS_OK && r.count ? creal(r.root[0]) : NAN;
    }
    if (f)
        fprintf(f, "sigma,a,mu,unstable_roots,max_re\n");
    for (size_t i = 0; i < nm; i++)
        for (size_t k = 0; k < na; k++) {
            size_t q = i * na + k;
            if (cell_st[q] != DS_OK) {
                rc = cli_runtime_error("stability-map at a = %g, mu = %g: %s", av[k], mv[i],
                                       ds_strerror(cell_st[q]));
                goto cleanup;
            }
            if (f)
                fprintf(f, "%.17g,%.17g,%.17g,%d,%.17g\n", sigma, av[k], mv[i], counts[q],
                        maxre[q]);
        }
    if (plot) {
        /* The curves over the grid's box, every Hopf member that can reach it. */
        ds_bifurcation_params bp = ds_bifurcation_params_default();
        bp.sigma = sigma;
        bp.a_max = av[na - 1] > 0.0 ? av[na - 1] : 1.0;
        bp.mu_max = mv[nm - 1] > 0.0 ? mv[nm - 1] : 1.0;
        bp.n_max = 8;
        ds_status st = ds_bifurcation_create(&bp, &bif);
        if (st != DS_OK) {
            rc = cli_runtime_error("stability-map: curves: %s", ds_strerror(st));
            goto cleanup;
        }
        ds_stability_map_plot mp = {
            .sigma = sigma, .na = na, .nmu = nm, .a = av, .mu = mv, .unstable = counts, .bif = bif};
        st = ds_plot_stability_map(plot, &mp);
        if (st != DS_OK) {
            rc = cli_runtime_error("%s: %s", plot, ds_strerror(st));
            goto cleanup;
        }
    }
cleanup:
    if (f && f != stdout) {
        int crc = cli_atomic_close(f, "--csv", csv, csv_tmp, rc == DS_EXIT_OK);
        rc = rc ? rc : crc;
    }
    ds_bifurcation_free(bif);
    free(counts);
    free(maxre);
    free(cell_st);
    free(av);
    free(mv);
    return rc;
}
