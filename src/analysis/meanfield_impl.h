/*
 * meanfield_impl.h - the mean-field integrator's object, private to the library: shared by the
 * integrator (analysis/meanfield.c) and its HDF5 writer (io/meanfield_h5.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_MEANFIELD_IMPL_H
#define DS_MEANFIELD_IMPL_H

#include "analysis.h"

struct ds_meanfield {
    ds_meanfield_params p;
    size_t nw; /* weights w_0 .. w_{nw-1} */
    double *w;
    size_t cap;      /* samples allocated */
    size_t count;    /* samples written: t_k = k dt, k < count */
    double *R, *V;   /* 2 * cap each */
    double *samples; /* an empirical law's samples, copied (p.delay.samples points here) */
    int diverged;
};

#endif /* DS_MEANFIELD_IMPL_H */
