/*
 * history.c - snapshots of a run's state and stored past that start a new run where an old one
 * stopped (ds_history_*, see delayswarm.h): the continuation runs of the paper's Fig. 2a. The
 * past is read out of the swarm's history ring; times before the stored past get the oldest
 * stored positions.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ds_history {
    size_t n, L;
    double dt;
    double *state; /* n * 4 */
    double *past;  /* L * n * 2, past[back * n * 2 + 2 i + q]: back steps before the snapshot */
};

ds_status ds_history_create(const ds_swarm *s, ds_history **out) {
    if (!s || !out)
        return DS_ERR_INVALID;
    *out = NULL;
    ds_history *h = calloc(1, sizeof *h);
    if (!h)
        return DS_ERR_NOMEM;
    const size_t n = s->n, L = s->pairs.L;
    h->n = n;
    /* Between steps the ring holds the committed indices k - L + 1 .. k. */
    h->L = L;
    h->dt = s->p.dt;
    h->state = malloc(n * 4 * sizeof *h->state);
    h->past = malloc(h->L * n * 2 * sizeof *h->past);
    if (!h->state || !h->past) {
        ds_history_free(h);
        return DS_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        h->state[4 * i] = s->r[2 * i];
        h->state[4 * i + 1] = s->r[2 * i + 1];
        h->state[4 * i + 2] = s->v[2 * i];
        h->state[4 * i + 3] = s->v[2 * i + 1];
    }
    for (size_t back = 0; back < h->L; back++) {
        size_t slot = (size_t)((s->k + L - back % L) % L);
        for (size_t i = 0; i < n; i++) {
            const double *src = s->hist + i * 4 * L + 2 * slot;
            h->past[back * n * 2 + 2 * i] = src[0];
            h->past[back * n * 2 + 2 * i + 1] = src[1];
        }
    }
    *out = h;
    return DS_OK;
}

void ds_history_free(ds_history *h) {
    if (!h)
        return;
    free(h->state);
    free(h->past);
    free(h);
}

const double *ds_history_state(const ds_history *h) {
    return h->state;
}

size_t ds_history_n(const ds_history *h) {
    return h->n;
}

void ds_history_eval(void *vh, size_t i, double t, double out[2]) {
    const ds_history *h = vh;
    double s = -t / h->dt;
    /* -(k dt)/dt need not round to k: snap to the grid so on-grid requests return the stored
     * positions exactly (a continuation with the same dt then repeats the run bit for bit). */
    double sr = nearbyint(s);
    if (fabs(s - sr) <= 1e-9 * (1.0 + fabs(s)))
        s = sr;
    if (!(s > 0.0)) {
        out[0] = h->past[2 * i];
        out[1] = h->past[2 * i + 1];
        return;
    }
    double last = (double)(h->L - 1);
    if (s >= last) {
        out[0] = h->past[(h->L - 1) * h->n * 2 + 2 * i];
        out[1] = h->past[(h->L - 1) * h->n * 2 + 2 * i + 1];
        return;
    }
    /* The run's own stencil: nodes back = m+2, m+1, m for s = m + f, clamped to the stored
     * range; on the grid (f = 0) it returns the stored value exactly. */
    size_t b0 = (size_t)floor(s);
    if (b0 + 2 > h->L - 1)
        b0 = h->L - 3;
    double w[3];
    ds__lagrange3(s - (double)b0, w);
    for (int q = 0; q < 2; q++) {
        const double *p = h->past + 2 * i + (size_t)q;
        out[q] =
            w[0] * p[(b0 + 2) * h->n * 2] + w[1] * p[(b0 + 1) * h->n * 2] + w[2] * p[b0 * h->n * 2];
    }
}
