/*
 * hopf_buffer.c - the growing point buffer of one curve of a ds_bifurcation and the curves it
 * moves into: a point appended, the curve split where it leaves the (a, mu) box.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "hopf_impl.h"

#include <math.h>
#include <stdlib.h>

ds_status ds__hopf_push(ds__ptbuf *b, double om, double a, double mu) {
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 256;
        ds_curve_point *np = realloc(b->pts, nc * sizeof *np);
        if (!np)
            return DS_ERR_NOMEM;
        b->pts = np;
        b->cap = nc;
    }
    b->pts[b->n].omega = om;
    b->pts[b->n].a = a;
    b->pts[b->n].mu = mu;
    b->n++;
    return DS_OK;
}

/* Moves the buffer into a new curve (curves of fewer than 2 points are dropped). */
ds_status ds__hopf_add_curve(ds_bifurcation *bf, ds_curve_kind kind, int n, ds__ptbuf *b) {
    if (b->n < 2) {
        b->n = 0;
        return DS_OK;
    }
    if (bf->ncurves == bf->cap) {
        size_t nc = bf->cap ? 2 * bf->cap : 16;
        ds_curve *c = realloc(bf->curves, nc * sizeof *c);
        if (!c)
            return DS_ERR_NOMEM;
        bf->curves = c;
        bf->cap = nc;
    }
    ds_curve *c = &bf->curves[bf->ncurves++];
    c->kind = kind;
    c->n = n;
    c->count = b->n;
    c->pts = b->pts;
    c->max_deviation = NAN;
    c->part.omega = c->part.a = c->part.mu = NAN;
    b->pts = NULL;
    b->n = b->cap = 0;
    return DS_OK;
}

int ds__hopf_in_box(const ds_bifurcation *bf, double a, double mu) {
    return a > 0.0 && a <= bf->p.a_max && mu >= bf->mu_lo && mu <= bf->p.mu_max && isfinite(a) &&
           isfinite(mu);
}

/* Appends a sampled point, splitting the curve where it leaves the box. */
ds_status ds__hopf_sample(ds_bifurcation *bf, ds_curve_kind kind, int n, ds__ptbuf *b, double om,
                          double a, double mu) {
    if (ds__hopf_in_box(bf, a, mu))
        return ds__hopf_push(b, om, a, mu);
    return ds__hopf_add_curve(bf, kind, n, b);
}
