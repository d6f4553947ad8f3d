/*
 * stability_map.c - the number of unstable roots of the characteristic equation over a grid of
 * (a, mu) cells at one delay law (ds_stability_map_compute): one ds_stability_compute per cell,
 * cells solved in parallel on OpenMP threads and stored in grid order, so that the result does
 * not depend on the thread count; a caller's cancel callback is polled before every cell. A law
 * other than the Gaussian and the fixed delay is moved to each cell's mu as its mean (the shift
 * family, docs/analysis.md "Other delay laws").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm_ensemble.h"

#include <complex.h>
#include <math.h>
#include <stddef.h>
#ifdef _OPENMP
#include <omp.h>
#endif

ds_stability_map_params ds_stability_map_params_default(void) {
    ds_stability_map_params p = {.delay = ds_delay_dist_default()};
    return p;
}

ds_status ds_stability_map_cell_params(const ds_stability_map_params *p, size_t q,
                                       ds_stability_params *out) {
    if (!p || !out || !p->a || !p->mu || q >= p->na * p->nmu)
        return DS_ERR_INVALID;
    *out = ds_stability_params_default();
    out->a = p->a[q % p->na];
    out->delay = p->delay;
    double mu = p->mu[q / p->na];
    if (p->delay.kind == DS_DELAY_FIXED || p->delay.kind == DS_DELAY_TRUNC_GAUSS)
        out->delay.mu = mu;
    else
        out->shift = mu - ds_delay_dist_mean(&p->delay);
    return DS_OK;
}

ds_status ds_stability_map_check(const ds_stability_map_params *p, size_t *cell, ds_param_id *field,
                                 char *msg, size_t msg_len) {
    if (cell)
        *cell = 0;
    if (field)
        *field = DS_PARAM_NONE;
    if (!p || !p->a || !p->mu || p->na == 0 || p->nmu == 0 ||
        p->na > DS_STABILITY_MAP_MAX_CELLS / p->nmu || p->threads < 0)
        return DS_ERR_INVALID;
    for (size_t q = 0; q < p->na * p->nmu; q++) {
        ds_stability_params sp;
        ds_stability_map_cell_params(p, q, &sp);
        if (ds_stability_check(&sp, field, msg, msg_len) != DS_OK) {
            if (cell)
                *cell = q;
            return DS_ERR_INVALID;
        }
    }
    return DS_OK;
}

/* One cell: its status, count and rightmost real part (a computed cell has a nontrivial root:
 * ds_stability_compute refuses to return none). */
static void solve_cell(const ds_stability_map_params *p, size_t q, ds_stability_cell *c) {
    ds_stability_params sp;
    ds_stability_result r;
    ds_stability_map_cell_params(p, q, &sp);
    c->status = ds_stability_compute(&sp, &r);
    c->unstable = c->status == DS_OK ? r.unstable : 0;
    c->max_re = c->status == DS_OK ? creal(r.root[0]) : NAN;
    c->nodes = c->status == DS_OK ? r.nodes : 0;
}

ds_status ds_stability_map_compute(const ds_stability_map_params *p, ds_stability_cell *cells,
                                   size_t *failed, ds_stop_reason *reason) {
    if (failed)
        *failed = 0;
    if (reason)
        *reason = DS_STOP_NONE;
    if (!cells || ds_stability_map_check(p, failed, NULL, NULL, 0) != DS_OK)
        return DS_ERR_INVALID;
    size_t n = p->na * p->nmu;
    for (size_t q = 0; q < n; q++)
        cells[q] = (ds_stability_cell){.status = DS_ERR_STATE, .max_re = NAN};
    int stop = 0;
#ifdef _OPENMP
    int nt = p->threads > 0 ? p->threads : omp_get_max_threads();
#endif
    /* Cells are independent (one pseudospectral solve each, at most ~10 s:
     * DS_STABILITY_MAX_NODES); dynamic scheduling since their cost varies with R T. */
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (size_t q = 0; q < n; q++) {
        int s;
#pragma omp atomic read
        s = stop;
        if (s)
            continue;
        if (p->cancel && p->cancel(p->cancel_ctx)) {
#pragma omp atomic write
            stop = 1;
            continue;
        }
        solve_cell(p, q, &cells[q]);
    }
    if (stop) {
        if (reason)
            *reason = DS_STOP_INTERRUPTED;
        return DS_OK;
    }
    if (reason)
        *reason = DS_STOP_FINISHED;
    /* The first failed cell in grid order, whatever the threads did first. */
    for (size_t q = 0; q < n; q++)
        if (cells[q].status != DS_OK) {
            if (failed)
                *failed = q;
            return cells[q].status;
        }
    return DS_OK;
}
