/*
 * wave_fd.h - the finite-difference check of a wave's Jacobian that test_wave.c and
 * test_wave_signal.c share (a header of static functions: each test is one executable).
 *
 * wave_fd_worst: central differences of ds_wave_equations at h = 1e-4 and h/2 in every one of
 * the 2n + 1 unknowns of x (rho, then omega); d(h) = J + c h^2 + O(h^4), so the error of d(h/2)
 * is about |d(h) - d(h/2)| / 3 (Richardson), and the rounding error of a difference is at most
 * about 2 eps |g| / (2 h') per evaluation pair. Returns the largest |d(h/2) - J| over twice that
 * estimate plus the rounding bound (an exact Jacobian gives at most 1; a wrong entry is off by
 * O(|J|), far outside); jac is row-major (2n) x (2n + 1). INFINITY if memory runs out.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_TESTS_WAVE_FD_H
#define DS_TESTS_WAVE_FD_H

#include <delayswarm_analysis.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static double wave_fd_worst(const ds_wave_system *sys, const double *x, size_t n,
                            const double *jac) {
    const size_t m = 2 * n + 1;
    const double h = 1e-4;
    double *buf = malloc((4 * m + 4 * n) * sizeof *buf), worst = 0;
    if (!buf)
        return INFINITY;
    double *xp = buf, *xm = xp + m, *gp = xm + m, *gm = gp + 2 * n, *d = gm + 2 * n;
    for (size_t c = 0; c < m; c++) {
        double gmax = 0;
        for (int q = 0; q < 2; q++) {
            double hq = q ? h / 2 : h;
            memcpy(xp, x, m * sizeof *x);
            memcpy(xm, x, m * sizeof *x);
            xp[c] += hq;
            xm[c] -= hq;
            ds_wave_equations(sys, xp, xp[2 * n], gp);
            ds_wave_equations(sys, xm, xm[2 * n], gm);
            for (size_t r = 0; r < 2 * n; r++) {
                d[q * m + r] = (gp[r] - gm[r]) / (2 * hq);
                gmax = fmax(gmax, fmax(fabs(gp[r]), fabs(gm[r])));
            }
        }
        const double rounding = 4 * DBL_EPSILON * (1 + gmax) / h;
        for (size_t r = 0; r < 2 * n; r++) {
            const double bound = 2 * fabs(d[r] - d[m + r]) / 3 + rounding;
            worst = fmax(worst, fabs(d[m + r] - jac[r * m + c]) / bound);
        }
    }
    free(buf);
    return worst;
}

#endif
