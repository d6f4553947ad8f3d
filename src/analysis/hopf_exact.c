/*
 * hopf_exact.c - the Hopf family of the truncated Gaussian's exact transform, by pseudo-arclength
 * continuation of D(i omega) = 0 in (a, mu, omega) from each approximate piece (or from the
 * exact ZFH point), with each curve's deviation from the approximate one and its parting point.
 *
 * The exact curves are continued in (a, mu, omega) rather than at fixed omega because the two
 * branches of each Hopf curve meet at a fold in omega (omega_max), which a fixed-omega Newton
 * cannot pass.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "hopf_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Solves the 3x3 system m x = r by Gaussian elimination with partial pivoting; -1 if singular. */
static int solve3(double m[3][3], double r[3], double x[3]) {
    for (int c = 0; c < 3; c++) {
        int p = c;
        for (int k = c + 1; k < 3; k++)
            if (fabs(m[k][c]) > fabs(m[p][c]))
                p = k;
        if (m[p][c] == 0.0)
            return -1;
        for (int k = 0; k < 3; k++) {
            double t = m[c][k];
            m[c][k] = m[p][k];
            m[p][k] = t;
        }
        double t = r[c];
        r[c] = r[p];
        r[p] = t;
        for (int k = c + 1; k < 3; k++) {
            double f = m[k][c] / m[c][c];
            for (int j = c; j < 3; j++)
                m[k][j] -= f * m[c][j];
            r[k] -= f * r[c];
        }
    }
    for (int c = 2; c >= 0; c--) {
        double s = r[c];
        for (int j = c + 1; j < 3; j++)
            s -= m[c][j] * x[j];
        x[c] = s / m[c][c];
    }
    return 0;
}

/* Unit tangent of the solution curve in scaled coordinates u = x / sc. */
static int tangent(const ds__hopf_shape *sh, const double x[3], const double sc[3], double t[3]) {
    double _Complex F, J[3];
    if (ds__hopf_residual(sh, x, &F, J))
        return -1;
    double r0[3], r1[3];
    for (int k = 0; k < 3; k++) {
        r0[k] = creal(J[k]) * sc[k];
        r1[k] = cimag(J[k]) * sc[k];
    }
    t[0] = r0[1] * r1[2] - r0[2] * r1[1];
    t[1] = r0[2] * r1[0] - r0[0] * r1[2];
    t[2] = r0[0] * r1[1] - r0[1] * r1[0];
    double nrm = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (!(nrm > 0.0))
        return -1;
    for (int k = 0; k < 3; k++)
        t[k] /= nrm;
    return 0;
}

/* Continues from x along +-t, appending points to b; stops at the box, omega -> 0 or failure. */
static ds_status continue_branch(const ds_bifurcation *bf, const ds__hopf_shape *sh,
                                 const double x0[3], const double sc[3], double dir, ds__ptbuf *b) {
    double x[3] = {x0[0], x0[1], x0[2]}, t[3];
    if (tangent(sh, x, sc, t))
        return DS_OK;
    for (int k = 0; k < 3; k++)
        t[k] *= dir;
    double h = 2e-3, hmax = 4e-3, hmin = 1e-9;
    for (size_t step = 0; step < 200000; step++) {
        double xp[3], xn[3];
        for (int k = 0; k < 3; k++)
            xp[k] = xn[k] = x[k] + h * t[k] * sc[k];
        int ok = 0, iters = 0;
        for (; iters < 10; iters++) {
            double _Complex F, J[3];
            if (ds__hopf_residual(sh, xn, &F, J))
                break;
            double m[3][3], r[3], du[3];
            for (int k = 0; k < 3; k++) {
                m[0][k] = creal(J[k]) * sc[k];
                m[1][k] = cimag(J[k]) * sc[k];
                m[2][k] = t[k];
            }
            r[0] = -creal(F);
            r[1] = -cimag(F);
            r[2] = 0.0;
            for (int k = 0; k < 3; k++)
                r[2] -= t[k] * (xn[k] - xp[k]) / sc[k];
            if (solve3(m, r, du))
                break;
            double nd = 0.0;
            for (int k = 0; k < 3; k++) {
                xn[k] += du[k] * sc[k];
                nd += fabs(du[k]);
            }
            if (nd < 1e-13) {
                ds__hopf_residual(sh, xn, &F, NULL);
                ok = cabs(F) < 1e-11 * ds__hopf_scale(xn);
                break;
            }
        }
        if (!ok) {
            h *= 0.5;
            if (h < hmin)
                return DS_OK; /* a singular point or the end of the model's domain */
            continue;
        }
        double tn[3];
        if (tangent(sh, xn, sc, tn))
            return DS_OK;
        double dot = tn[0] * t[0] + tn[1] * t[1] + tn[2] * t[2];
        if (dot < 0.0)
            for (int k = 0; k < 3; k++)
                tn[k] = -tn[k];
        if (fabs(dot) < 0.9) { /* the tangent turned too fast: retry shorter */
            h *= 0.5;
            if (h < hmin)
                return DS_OK;
            continue;
        }
        memcpy(x, xn, sizeof x);
        memcpy(t, tn, sizeof t);
        if (!(x[2] > 1e-6 * sc[2]) || !ds__hopf_in_box(bf, x[0], x[1]))
            return DS_OK;
        ds_status st = ds__hopf_push(b, x[2], x[0], x[1]);
        if (st != DS_OK)
            return st;
        if (iters <= 3)
            h = fmin(1.5 * h, hmax);
    }
    return DS_OK;
}

/* 1 if (a, mu) lies on an exact curve of member n already computed. */
static int known_exact(const ds_bifurcation *bf, int n, double a, double mu) {
    for (size_t i = 0; i < bf->ncurves; i++) {
        const ds_curve *c = &bf->curves[i];
        if (c->kind != DS_CURVE_HOPF_EXACT || c->n != n)
            continue;
        for (size_t k = 0; k < c->count; k++)
            if (fabs(c->pts[k].a / a - 1.0) + fabs(c->pts[k].mu / mu - 1.0) < 1e-2)
                return 1;
    }
    return 0;
}

/* Continues the exact curve through the exact point nearest the approximate piece `best` (or,
 * with best NULL, from the exact ZFH point). */
static ds_status exact_piece(ds_bifurcation *bf, int n, const ds_curve *best) {
    size_t first = bf->ncurves;
    ds__hopf_shape sh = {bf->p.sigma, bf->p.lower, bf->p.upper};
    double wscale = 1.0, x[3];
    int found = 0;
    if (!best) {
        /* No approximate curve (sigma >= 1): the exact n = 0 curve may still leave the exact
         * ZFH point, with omega growing from 0 along it. */
        ds_zfh z;
        if (n != 0 || ds_zfh_exact(sh.sigma, sh.lower, sh.upper, &z) != DS_OK)
            return DS_OK;
        x[0] = z.a[0];
        x[1] = z.mu[0];
        x[2] = 1e-2;
        found = ds_hopf_exact_point(sh.sigma, sh.lower, sh.upper, x[2], &x[0], &x[1]) == DS_OK &&
                ds__hopf_in_box(bf, x[0], x[1]);
        if (!found)
            return DS_OK;
    }
    for (size_t k = 0; best && k < best->count; k++)
        wscale = fmax(wscale, best->pts[k].omega);
    double sc[3] = {bf->p.a_max, bf->p.mu_max, wscale};
    static const double where[] = {0.5, 0.25, 0.75, 0.1, 0.9};
    for (size_t w = 0; best && w < sizeof where / sizeof where[0] && !found; w++) {
        const ds_curve_point *p0 = &best->pts[(size_t)(where[w] * (double)(best->count - 1))];
        x[0] = p0->a;
        x[1] = p0->mu;
        x[2] = p0->omega;
        found = ds_hopf_exact_point(sh.sigma, sh.lower, sh.upper, x[2], &x[0], &x[1]) == DS_OK &&
                ds__hopf_in_box(bf, x[0], x[1]);
    }
    if (!found || known_exact(bf, n, x[0], x[1]))
        return DS_OK;
    ds__ptbuf back = {0}, fwd = {0};
    ds_status st = continue_branch(bf, &sh, x, sc, -1.0, &back);
    if (st == DS_OK)
        st = continue_branch(bf, &sh, x, sc, 1.0, &fwd);
    ds__ptbuf all = {0};
    for (size_t k = back.n; k-- > 0 && st == DS_OK;)
        st = ds__hopf_push(&all, back.pts[k].omega, back.pts[k].a, back.pts[k].mu);
    if (st == DS_OK)
        st = ds__hopf_push(&all, x[2], x[0], x[1]);
    for (size_t k = 0; k < fwd.n && st == DS_OK; k++)
        st = ds__hopf_push(&all, fwd.pts[k].omega, fwd.pts[k].a, fwd.pts[k].mu);
    free(back.pts);
    free(fwd.pts);
    if (st == DS_OK)
        st = ds__hopf_add_curve(bf, DS_CURVE_HOPF_EXACT, n, &all);
    free(all.pts);
    if (st != DS_OK || bf->ncurves == first)
        return st;
    ds_curve *ex = &bf->curves[bf->ncurves - 1];
    ex->max_deviation = 0.0;
    for (size_t k = 0; k < ex->count; k++) {
        double dmin =
            ds__hopf_approx_distance(bf->p.sigma, n, ex->pts[k].omega, ex->pts[k].a, ex->pts[k].mu);
        if (dmin > ex->max_deviation)
            ex->max_deviation = dmin;
        if (dmin > bf->p.part_tol && !(ex->pts[k].mu <= ex->part.mu))
            ex->part = ex->pts[k];
    }
    return DS_OK;
}

ds_status ds__hopf_exact_curves(ds_bifurcation *bf, int n) {
    /* Every approximate piece seeds a continuation (pieces of one exact curve are skipped);
     * the approximate curves were all added before any exact one, so indices stay valid. */
    size_t napprox = bf->ncurves, seeded = 0;
    ds_status st = DS_OK;
    for (size_t i = 0; i < napprox && st == DS_OK; i++) {
        if (bf->curves[i].kind != DS_CURVE_HOPF || bf->curves[i].n != n)
            continue;
        seeded++;
        ds_curve copy = bf->curves[i]; /* the array may move while curves are added */
        st = exact_piece(bf, n, &copy);
    }
    if (st == DS_OK && !seeded)
        st = exact_piece(bf, n, NULL);
    return st;
}
