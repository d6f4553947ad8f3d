/*
 * run_lyapunov.c - simulate's --lyapunov K (see run_lyapunov.h): the start, with every refusal
 * naming its option, and the exponents in --json, the H5MD file and the line on stderr. The
 * exponents are averaged over the QR intervals inside the run's averaging window (--window,
 * default the last 20% of --t-end), their standard errors by batch means (ds_swarm_lyapunov).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "run_lyapunov.h"
#include "errors.h"
#include "options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int cli_lyapunov_start(ds_swarm *s, const run_options *o, double t1, double t2) {
    if (o->checkpoint_every > 0.0)
        return cli_usage_error("--checkpoint-every", "not with --lyapunov: the tangent copies "
                                                     "are not checkpointed");
    if (o->split)
        return cli_usage_error("--lyapunov", "not in a run split across MPI ranks; run it "
                                             "without mpirun");
    const size_t n = ds_swarm_n(s);
    if (o->lyap_k > 4 * n)
        return cli_usage_error("--lyapunov", "%zu exponents, more than 4N = %zu", o->lyap_k, 4 * n);
    const double from = fmax(t1, ds_swarm_time(s));
    if (!(t2 - from >= o->lyap_interval * (1.0 - 1e-12)))
        return cli_usage_error("--lyapunov-interval",
                               "%g is longer than the averaging window [%g, %g] after the "
                               "tangents' start at t = %g",
                               o->lyap_interval, t1, t2, ds_swarm_time(s));
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    lp.k = o->lyap_k;
    lp.interval = o->lyap_interval;
    ds_param_id field = DS_PARAM_NONE;
    char msg[256] = "";
    ds_status st = ds_swarm_lyapunov_start(s, &lp, &field, msg, sizeof msg);
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("--lyapunov: out of memory for %zu tangent copies", lp.k);
    if (st != DS_OK && field != DS_PARAM_NONE)
        return cli_usage_error(cli_param_option(field), "not with --lyapunov: %s", msg);
    if (st != DS_OK)
        return cli_usage_error("--lyapunov", "%s", msg);
    return 0;
}

/* The exponents, errors and info of s, or NULL (a malloc'd pair of K doubles each). */
static double *results(const ds_swarm *s, ds_lyapunov_info *in) {
    if (ds_swarm_lyapunov(s, NULL, NULL, in) != DS_OK)
        return NULL;
    double *e = malloc(2 * in->k * sizeof *e);
    if (e && ds_swarm_lyapunov(s, e, e + in->k, in) != DS_OK) {
        free(e);
        e = NULL;
    }
    return e;
}

void cli_lyapunov_json(cli_json *j, const ds_swarm *s) {
    ds_lyapunov_info in;
    double *e = results(s, &in);
    if (!e) {
        cli_json_num(j, "lyapunov", NAN); /* null */
        return;
    }
    cli_json_object(j, "lyapunov");
    cli_json_array(j, "exponents");
    for (size_t c = 0; c < in.k; c++)
        cli_json_num(j, NULL, e[c]);
    cli_json_array_end(j);
    cli_json_array(j, "stderr");
    for (size_t c = 0; c < in.k; c++)
        cli_json_num(j, NULL, e[in.k + c]);
    cli_json_array_end(j);
    cli_json_int(j, "intervals", (long long)in.intervals);
    cli_json_int(j, "batches", (long long)in.batches);
    cli_json_num(j, "interval", in.interval);
    cli_json_array(j, "window");
    cli_json_num(j, NULL, in.t1);
    cli_json_num(j, NULL, in.t2);
    cli_json_array_end(j);
    cli_json_object_end(j);
    free(e);
}

void cli_lyapunov_line(const ds_swarm *s) {
    ds_lyapunov_info in;
    double *e = results(s, &in);
    if (!e)
        return;
    fprintf(stderr, "Lyapunov exponents over [%g, %g] (QR every %g):", in.t1, in.t2, in.interval);
    for (size_t c = 0; c < in.k; c++)
        fprintf(stderr, "%s %.6g +- %.2g", c ? "," : "", e[c], e[in.k + c]);
    fputc('\n', stderr);
    free(e);
}

ds_status cli_lyapunov_h5(ds_h5md *h5, const ds_swarm *s) {
    ds_lyapunov_info in;
    if (!h5 || ds_swarm_lyapunov(s, NULL, NULL, &in) != DS_OK)
        return DS_OK;
    return ds_h5md_write_lyapunov(h5, s);
}
