/*
 * normal.c - the standard normal distribution that the laws build on: density, upper tail
 * function (accurate in the upper tail) and its inverse.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <math.h>

#define DS_SQRT1_2 0.70710678118654752440

double ds__norm_pdf(double x) {
    return 0.39894228040143267794 * exp(-0.5 * x * x);
}

double ds__norm_sf(double x) {
    return 0.5 * erfc(x * DS_SQRT1_2);
}

double ds__norm_isf(double p) {
    if (!(p > 0.0 && p < 1.0))
        return NAN;
    if (p > 0.5)
        return -ds__norm_isf(1.0 - p);
    /* Starting value: the rational approximation of Abramowitz & Stegun 26.2.23 (|error| <
     * 4.5e-4), then Halley steps on Q(x) - p, which converge cubically to full precision. */
    double t = sqrt(-2.0 * log(p));
    double x = t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                       (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308)));
    for (int it = 0; it < 6; it++) {
        double phi = ds__norm_pdf(x);
        if (phi == 0.0)
            break;
        double e = (ds__norm_sf(x) - p) / phi;
        double step = e / (1.0 - 0.5 * x * e);
        x += step;
        if (fabs(step) <= 1e-16 * (1.0 + fabs(x)))
            break;
    }
    return x;
}
