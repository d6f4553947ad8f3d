/*
 * classify_run.c - the library's basic scenario: the paper's Fig. 1 parameters, integrate to
 * t = 300, print <dr> and the state. Build tree: build/example_classify_run.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"

#include <math.h>
#include <stdio.h>

int main(void) {
    ds_params p = ds_params_default();
    p.n = 150;
    p.delay.sigma = 0.15; /* tau_0 = 2 (default), tau_1 = 0.15 */
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK) {
        fprintf(stderr, "create: %s\n", ds_strerror(st));
        return 1;
    }
    ds_stop_reason why;
    ds_swarm_integrate(s, 300.0, NULL, NULL, &why);
    ds_summary sm;
    ds_swarm_summary(s, NULL, &sm);
    printf("stop %s, <dr>_(%g,%g) = %.4f (ring ~ %.4f): %s\n", ds_stop_reason_name(why), sm.t1,
           sm.t2, sm.mean_distance, 1.0 / sqrt(p.a), ds_state_name(sm.state));
    ds_swarm_free(s);
    return 0;
}
