/*
 * wave_find.h - internal declarations shared by the files that find and continue a rotating wave
 * (wave.c: the system, the residual and its Jacobian; wave_newton.c: Newton; wave_start.c: the
 * starts; wave_cont.c: the continuation). Hidden like everything in internal.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_WAVE_FIND_H
#define DS_WAVE_FIND_H

#include "delayswarm_analysis.h"
#include "internal.h"

/* The delay with which i hears j in a swarm of p (p passed ds_params_check): the swarm's own
 * draw (swarm.c's tau_of), 0 for i == j. */
double ds__wave_tau_of(const ds_params *p, size_t i, size_t j);

/* The statistics of w's rho (com_radius, mean_distance, radius). */
void ds__wave_stats(ds_wave *w);

/* max_i |g_i| of (rho, omega), or +inf when not finite. */
double ds__wave_norm(const ds_wave_system *sys, const double *rho, double omega, double *g);

/* Allocates w->rho for n agents, the rest zeroed: DS_ERR_NOMEM. */
ds_status ds__wave_alloc(ds_wave *w, size_t n);

#endif /* DS_WAVE_FIND_H */
