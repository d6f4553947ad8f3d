/*
 * wave_impl.h - internal declarations shared by the rotating-wave spectrum files
 * (wave_linear.c, wave_spectrum.c). Hidden like everything in internal.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_WAVE_IMPL_H
#define DS_WAVE_IMPL_H

#include "analysis.h"

/* The polynomial part of the diagonal block i of Delta: Delta_ii = lambda^2 I + lambda B + C
 * (2 x 2 row-major). */
void ds__wave_diag_parts(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                         double B[4], double C[4]);
/* DS_OK or DS_ERR_INVALID with a one-line reason (everything but the wave's residual). */
ds_status ds__wave_check(const ds_wave_system *sys, const double *rho, double omega, char *msg,
                         size_t len);
/* A bound on |lambda| for every root with Re lambda >= s (wave_linear.c derives it). */
double ds__wave_bound(const ds_wave_system *sys, const double *rho, double omega, double s);
/* The largest delay of a linked pair (W_ij > 0), 0 if none. */
double ds__wave_tau_max(const ds_wave_system *sys);

#endif /* DS_WAVE_IMPL_H */
