/*
 * delayswarm.h - the whole public API of the delayswarm library: one header per layer, in the
 * order of the layers (each may use only those before it).
 *
 *   delayswarm_model.h     status codes, delay laws, graphs, parameters, the swarm, its step
 *   delayswarm_analysis.h  Laplace transforms, bifurcation curves, stability, the mean field
 *   delayswarm_io.h        checkpoints, CSV input, H5MD output and reading, results files
 *   delayswarm_ensemble.h  sweeps, basins, the stability map
 *   delayswarm_figures.h   every figure and movie frame (PLplot)
 *
 * Conventions (delayswarm_model.h): every function returns a ds_status (DS_OK on success) unless
 * it cannot fail; nothing exits, aborts or prints.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_H
#define DELAYSWARM_H

#include "delayswarm_model.h"
#include "delayswarm_analysis.h"
#include "delayswarm_io.h"
#include "delayswarm_ensemble.h"
#include "delayswarm_figures.h"

#endif /* DELAYSWARM_H */
