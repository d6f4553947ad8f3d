/*
 * custom_delays.c - delays from the caller (here: growing with the initial distance between
 * agents, a first look at distance-dependent delays) and an H5MD trajectory written while
 * stepping by hand.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(void) {
    enum { n = 40 };
    double init[4 * n], *tau = malloc(n * n * sizeof *tau);
    for (int i = 0; i < n; i++) {
        init[4 * i] = cos(0.3 * i) * (1.0 + 0.01 * i);
        init[4 * i + 1] = sin(0.3 * i) * (1.0 + 0.01 * i);
        init[4 * i + 2] = init[4 * i + 3] = 0.0;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            tau[i * n + j] =
                i == j ? 0.0
                       : 1.5 + hypot(init[4 * i] - init[4 * j], init[4 * i + 1] - init[4 * j + 1]);
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.kind = DS_DELAY_MATRIX;
    p.delay_matrix = tau;
    p.initial = init;
    p.window_t1 = 80.0;
    p.window_t2 = 100.0;
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    int rc = 1;
    if (ds_swarm_create(&p, &s) != DS_OK || ds_h5md_create("custom_delays.h5", s, &w) != DS_OK)
        goto cleanup;
    for (int k = 1; k <= 10000; k++) {
        if (ds_swarm_step(s) != DS_OK)
            goto cleanup;
        if (k % 100 == 0 && ds_h5md_write_frame(w, s) != DS_OK)
            goto cleanup;
    }
    ds_summary sm;
    ds_swarm_summary(s, NULL, &sm);
    ds_status st = ds_h5md_close(w, &sm, ds_swarm_stop_reason(s), 1);
    w = NULL;
    if (st != DS_OK)
        goto cleanup;
    printf("mean delay %.3f, <dr> = %.4f, state %s; trajectory in custom_delays.h5\n",
           ds_swarm_delay_mean(s), sm.mean_distance, ds_state_name(sm.state));
    rc = 0;
cleanup:
    ds_h5md_free(w);
    ds_swarm_free(s);
    free(tau);
    return rc;
}
