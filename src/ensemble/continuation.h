/*
 * continuation.h - the closed-form states a continuation in sigma starts near (internal: the
 * public ds_continuation_* functions of delayswarm_ensemble.h use them; tests call them).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CONTINUATION_H
#define DS_CONTINUATION_H

#include "delayswarm_ensemble.h"

#include <stddef.h>
#include <stdint.h>

/* Collapsed rotating state, fixed delay tau, A = a (N - 1) / N, self-propulsion
 * (alpha - beta |v|^2) v:
 *   w^2 = A (1 - cos w tau),   beta w^2 rho^2 = alpha - A sin(w tau) / w.
 * The lowest root w in (0.02, 2 sqrt(2A) + 1) with rho^2 > 0 (a scan in steps of 0.01 for a
 * sign change, then 100 bisections). DS_ERR_NOT_FOUND if there is none (A = 0, for example). */
ds_status ds__rotating_state(double A, double tau, double alpha, double beta, double *w,
                             double *rho);

/* Ring state of n agents, fixed delay tau (half turning each way):
 *   w^2 = (a/N) (N - 1 + cos w tau),   beta w^2 rho^2 = alpha + (a/N) sin(w tau) / w,
 * by 500 fixed-point iterations from w = sqrt(a). DS_ERR_NOT_FOUND if rho^2 <= 0 or w is not
 * finite (a = 0). */
ds_status ds__ring_state(size_t n, double a, double tau, double alpha, double beta, double *w,
                         double *rho);

#endif /* DS_CONTINUATION_H */
