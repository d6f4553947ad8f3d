/*
 * analysis.h - internal declarations shared by the mean-field analysis files (laplace.c, hopf.c,
 * stability.c, meanfield.c). Hidden like everything in internal.h.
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

/* Second raw moment E[tau^2] = variance + mean^2. */
double ds__moment2(const ds_delay_dist *d);

/* The interval that holds all but 2 tail of the mass: [lo, hi] = quantiles (tail, 1 - tail),
 * clipped to the truncation; lo = hi = mu for a fixed delay. */
void ds__support(const ds_delay_dist *d, double tail, double *lo, double *hi);

/* n-point Gauss-Legendre nodes and weights on [lo, hi]. */
void ds__gauss_legendre(size_t n, double lo, double hi, double *x, double *w);

#endif /* DS_ANALYSIS_H */
