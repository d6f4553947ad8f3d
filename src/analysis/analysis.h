/*
 * analysis.h - internal declarations shared by the mean-field analysis files (laplace.c, hopf.c,
 * stability.c, meanfield.c). Hidden like everything in internal.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_ANALYSIS_H
#define DS_ANALYSIS_H

#include "delayswarm_analysis.h"
#include "internal.h"

#include <complex.h>

/* A truncated Gaussian with scale sigma on [lower, upper] and location mu. */
ds_delay_dist ds__gauss(double mu, double sigma, double lower, double upper);

/* dL/dmu: the derivative of the exact transform with respect to the location tau_0 at fixed
 * scale and truncation (used by Newton on the Hopf equations). */
double _Complex ds__laplace_dmu(const ds_delay_dist *d, double _Complex lambda);

/* The exact transform and its derivative of a law that passed ds_delay_dist_check (not
 * checked again: the check walks an empirical law's samples). */
ds_status ds__laplace_unchecked(const ds_delay_dist *d, double _Complex lambda, double _Complex *L,
                                double _Complex *dL);

/* The abscissa of convergence of d's transform: E[e^{-lambda tau}] exists for Re lambda >= it.
 * 0 for the log-normal (its tail beats no exponential), -INFINITY for every other law (the
 * gamma's and exponential's branch point aside, where the principal branch is used). */
double ds__laplace_re_min(const ds_delay_dist *d);

/* ---------------------------------------------------------------- the empirical law's bins
 *
 * laplace_bins.c: the binned moments that give an empirical law's transform in work independent
 * of its sample count (docs/analysis.md, "The empirical law's transform in bounded work"). */
#define DS__LT_BINS 4096     /* equal bins over [x_0, x_{M-1}] */
#define DS__LT_BINS_MIN 8192 /* fewer samples: the exact sum over the pieces (as cheap) */
#define DS__LT_PMAX 28       /* the highest order of a bin's Taylor sum */
#define DS__LT_TOL 1e-17     /* the truncation allowed, relative to max |e^{-lambda tau}| */
typedef struct ds__lt_bins ds__lt_bins;
/* The bins of d, one pass over its pieces; *out NULL (and DS_OK) for any other law or fewer than
 * DS__LT_BINS_MIN samples. DS_ERR_NOMEM. */
ds_status ds__lt_bins_create(const ds_delay_dist *d, ds__lt_bins **out);
void ds__lt_bins_free(ds__lt_bins *b);
/* L and L' of checked d from its bins b (from ds__lt_bins_create(d)): within DS__LT_TOL
 * max(|e^{-lambda lo}|, |e^{-lambda hi}|) of the exact sum (hi times that for L'), or the exact
 * transform (ds__laplace_unchecked) where b is NULL or |lambda| is beyond the bins' reach
 * (|lambda| > 4 DS__LT_BINS / (hi - lo)). */
ds_status ds__laplace_binned(const ds_delay_dist *d, const ds__lt_bins *b, double _Complex lambda,
                             double _Complex *L, double _Complex *dL);
/* The work of the empirical transforms since the start of the process, over all threads: the
 * evaluations and the terms summed (pieces of the exact sum, bins times orders of the binned). */
void ds__lt_work(unsigned long long *evals, unsigned long long *terms);
void ds__lt_count(unsigned long long terms);

/* Second raw moment E[tau^2] = variance + mean^2. */
double ds__moment2(const ds_delay_dist *d);

/* The interval that holds all but 2 tail of the mass: [lo, hi] = quantiles (tail, 1 - tail),
 * clipped to the truncation; lo = hi = mu for a fixed delay. Every law: the exact support of the
 * uniform and the empirical law, the shift as lo when the tail's quantile lies within 1e-9 sd of
 * it (gamma, log-normal, exponential), the union of the components' intervals for a mixture, hi
 * just above a point mass at the top so that [lo, hi) holds it (lo = hi for a single point). */
void ds__support(const ds_delay_dist *d, double tail, double *lo, double *hi);

/* The mass and first moment of d on the cell [c, e): *mass = int_c^e rho, *m1 = int_c^e tau rho,
 * closed forms for every law (a point mass counts in the cell [c, e) that holds it, so cells that
 * partition [lo, hi) of ds__support count it once). For the Gaussian, inside its truncation,
 * exactly mass = cdf(e) - cdf(c), m1 = mu mass + sigma^2 (pdf(c) - pdf(e)). */
void ds__delay_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1);

/* n-point Gauss-Legendre nodes and weights on [lo, hi]. */
void ds__gauss_legendre(size_t n, double lo, double hi, double *x, double *w);

/* ---------------------------------------------------------------- the (a, mu) plane of a law
 *
 * The truncated Gaussian and the fixed delay have their own plane: mu is the location tau_0 (the
 * fixed delay itself), the scale and truncation stay. Every other law is moved along its shift
 * family, tau -> tau + shift: mu is the shifted law's mean E[tau] + shift, the variance and every
 * other cumulant stay, L_shift(lambda) = exp(-lambda shift) L(lambda), dL/dmu = -lambda L
 * (docs/analysis.md, "Other delay laws"). A shift that moves the support below 0 is refused. */

/* 1 for DS_DELAY_TRUNC_GAUSS and DS_DELAY_FIXED (mu is the law's location field). */
int ds__plane_location(const ds_delay_dist *d);
/* The left end of the law's support: the smallest delay it can draw (lower for the Gaussian and
 * the mixture, lo for the uniform, shift for gamma, log-normal and exponential, the smallest
 * sample of an empirical law, mu for a fixed delay). */
double ds__plane_lower_end(const ds_delay_dist *d);
/* The smallest mean the shift family of d reaches with delays >= 0: E[tau] - lower end. */
double ds__plane_min_mean(const ds_delay_dist *d);
/* L and dL/dlambda of d shifted by shift (either pointer may be NULL); at shift = 0 exactly
 * ds_delay_dist_laplace_eval's exact transform. */
ds_status ds__plane_laplace(const ds_delay_dist *d, double shift, double _Complex lambda,
                            double _Complex *L, double _Complex *dL);

#endif /* DS_ANALYSIS_H */
