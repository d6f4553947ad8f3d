/*
 * hopf_impl.h - the bifurcation object, private to the library: shared by the object and its
 * formula curves (analysis/hopf.c), the points (hopf_points.c), the curve buffer
 * (hopf_buffer.c) and the exact Hopf curves of the Gaussian (hopf_exact.c) and of a shift family
 * (hopf_law.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_HOPF_IMPL_H
#define DS_HOPF_IMPL_H

#include "analysis.h"

#include <complex.h>

#define DS_PI 3.14159265358979323846

struct ds_bifurcation {
    ds_bifurcation_params p;
    int shifted;     /* 1: the plane of p.delay's shift family (mu = E[tau]); 0: the Gaussian's */
    double var;      /* shifted: Var[tau] */
    double mu_lo;    /* the smallest mu of the plane: 0, or the shift family's smallest mean */
    double *samples; /* an empirical law's samples, copied (p.delay.samples points here) */
    size_t ncurves, cap;
    ds_curve *curves;
};

/* ---------------------------------------------------------------- hopf_points.c */

/* The truncated Gaussian's parameters, its location mu one of the unknowns. */
typedef struct {
    double sigma, lower, upper;
} ds__hopf_shape;

/* F = D(i omega) at x = (a, mu, omega) and (J non-NULL) its partials in a, mu, omega; -1 where
 * the transform fails or F is not finite. */
int ds__hopf_residual(const ds__hopf_shape *sh, const double x[3], double _Complex *F,
                      double _Complex J[3]);
/* The scale of |F| at x: the tolerance of a converged residual is relative to it. */
double ds__hopf_scale(const double x[3]);
/* The relative distance of (a, mu) at omega om to the approximate curve of member n. */
double ds__hopf_approx_distance(double sigma, int n, double om, double a, double mu);

/* ---------------------------------------------------------------- hopf_buffer.c */

/* The points of a curve being built. */
typedef struct {
    ds_curve_point *pts;
    size_t n, cap;
} ds__ptbuf;

ds_status ds__hopf_push(ds__ptbuf *b, double om, double a, double mu);
/* Moves the buffer into a new curve of bf (curves of fewer than 2 points are dropped). */
ds_status ds__hopf_add_curve(ds_bifurcation *bf, ds_curve_kind kind, int n, ds__ptbuf *b);
/* 1 if (a, mu) lies in bf's box (a in (0, a_max], mu in [mu_lo, mu_max], both finite). */
int ds__hopf_in_box(const ds_bifurcation *bf, double a, double mu);
/* Appends a sampled point, splitting the curve where it leaves the box. */
ds_status ds__hopf_sample(ds_bifurcation *bf, ds_curve_kind kind, int n, ds__ptbuf *b, double om,
                          double a, double mu);

/* ---------------------------------------------------------------- the exact curves */

/* hopf_exact.c: the Gaussian's exact Hopf curves of member n, continued from each approximate
 * piece of member n already in bf. */
ds_status ds__hopf_exact_curves(ds_bifurcation *bf, int n);
/* hopf_law.c: every member n <= n_max of a shift family's exact Hopf family, and then each exact
 * curve's deviation from the approximate one and its parting point. */
ds_status ds__hopf_law_curves(ds_bifurcation *bf);
void ds__hopf_law_deviation(ds_bifurcation *bf);

#endif /* DS_HOPF_IMPL_H */
