/*
 * meanfield_h5.c - the mean-field trajectory to HDF5 (ds_meanfield_write_h5, see
 * delayswarm_analysis.h): /meanfield/{time,position,velocity}, /parameters, /summary; written to
 * path.tmp and renamed when complete, HDF5's error printing silenced for the calling thread
 * during the call, as in h5md.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "meanfield_impl.h"
#include "h5util.h"
#include "atomic.h"

#include <hdf5.h>
#include <math.h>
#include <stddef.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- HDF5 output */

static void h5_put_vec2(hid_t loc, const char *name, const double v[2], ds_status *st) {
    const hsize_t dims[1] = {2};
    ds__h5_put_attr(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, dims, v, st);
}

/* A dataset double[rows] (cols 0) or double[rows][cols]. */
static void h5_put_dataset(hid_t loc, const char *name, size_t rows, size_t cols, const double *v,
                           ds_status *st) {
    hid_t space = H5I_INVALID_HID, set = H5I_INVALID_HID;
    const hsize_t dims[2] = {rows, cols};
    if (*st != DS_OK)
        return;
    *st = DS_ERR_EXTERNAL;
    space = H5Screate_simple(cols ? 2 : 1, dims, NULL);
    if (space < 0)
        goto cleanup;
    set = H5Dcreate2(loc, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (set < 0 || H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
        goto cleanup;
    *st = DS_OK;
cleanup:
    if (set >= 0)
        H5Dclose(set);
    if (space >= 0)
        H5Sclose(space);
}

static void h5_group(hid_t file, const char *name, hid_t *g, ds_status *st) {
    if (*st != DS_OK)
        return;
    *g = H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (*g < 0)
        *st = DS_ERR_EXTERNAL;
}

static void h5_parameters(hid_t g, const ds_meanfield *m, ds_status *st) {
    const ds_meanfield_params *p = &m->p;
    ds__h5_put_double(g, "a", p->a, st);
    /* The law's rows of the parameter table: the Gaussian's mu (tau_0), sigma and truncation,
     * or the parameters of another law; then its exact mean and standard deviation. */
    ds_params law = ds_params_default();
    law.delay = p->delay;
    const size_t lo = offsetof(ds_params, delay), hi = lo + sizeof(ds_delay_dist);
    for (size_t q = 0; q < ds__nparam_fields; q++) {
        const ds__param_field *f = &ds__param_fields[q];
        if (f->off >= lo && f->off < hi && ds__param_applies(f, &law))
            ds__h5_put_param(g, f, &law, st);
    }
    if (p->delay.kind == DS_DELAY_TRUNC_GAUSS || p->delay.kind == DS_DELAY_FIXED)
        ds__h5_put_string(g, "mu_is", "tau_0 (location of the truncated Gaussian)", st);
    ds__h5_put_double(g, "mean_delay", ds_delay_dist_mean(&p->delay), st);
    ds__h5_put_double(g, "sd_delay", sqrt(ds_delay_dist_variance(&p->delay)), st);
    ds__h5_put_double(g, "dt", p->dt, st);
    ds__h5_put_double(g, "t_end", (double)(m->cap - 1) * p->dt, st);
    h5_put_vec2(g, "r0", p->r0, st);
    h5_put_vec2(g, "v0", p->v0, st);
    ds__h5_put_string(g, "history", ds_history_kind_name(p->history), st);
    ds__h5_put_double(g, "swirl", p->swirl, st);
    ds__h5_put_double(g, "tail", p->tail, st);
    ds__h5_put_int(g, "format_version", DS_FORMAT_VERSION, st);
    ds__h5_put_string(g, "code_version", ds_version_string(), st);
}

static void h5_summary(hid_t file, const ds_meanfield *m, ds_status *st) {
    ds_meanfield_summary sm;
    hid_t g = H5I_INVALID_HID;
    if (*st != DS_OK || ds_meanfield_summarize(m, &sm) != DS_OK)
        return; /* too short to summarise: no /summary */
    h5_group(file, "summary", &g, st);
    ds__h5_put_string(g, "state", ds_state_name(sm.state), st);
    ds__h5_put_double(g, "speed", sm.speed, st);
    ds__h5_put_double(g, "radius", sm.radius, st);
    ds__h5_put_double(g, "frequency", sm.frequency, st);
    ds__h5_put_double(g, "window_t1", sm.t1, st);
    ds__h5_put_double(g, "window_t2", sm.t2, st);
    if (g >= 0 && H5Gclose(g) < 0 && *st == DS_OK)
        *st = DS_ERR_EXTERNAL;
}

ds_status ds_meanfield_write_h5(const ds_meanfield *m, const char *path, size_t every) {
    ds_status st = DS_OK;
    ds__h5_quiet quiet = {.saved = 0};
    int made = 0;
    hid_t file = H5I_INVALID_HID, g = H5I_INVALID_HID;
    hid_t gp = H5I_INVALID_HID;
    char *tmp = NULL;
    double *buf = NULL;
    if (!m || !path || !*path || every < 1 || m->count < 1) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    ds__h5_quiet_begin(&quiet);
    size_t nf = (m->count - 1) / every + 1;
    /* The last sample is always written, after the regular ones if it is not one of them. */
    size_t frames = nf + ((m->count - 1) % every != 0);
    tmp = ds__tmp_name(path);
    buf = frames <= SIZE_MAX / (5 * sizeof *buf) ? malloc(frames * 5 * sizeof *buf) : NULL;
    if (!tmp || !buf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    double *t = buf, *R = buf + frames, *V = buf + 3 * frames;
    for (size_t f = 0; f < frames; f++) {
        size_t k = f < nf ? f * every : m->count - 1;
        t[f] = (double)k * m->p.dt;
        memcpy(&R[2 * f], &m->R[2 * k], 2 * sizeof *R);
        memcpy(&V[2 * f], &m->V[2 * k], 2 * sizeof *V);
    }
    file = ds__h5_create_tmp(tmp, &st);
    if (st != DS_OK)
        goto cleanup;
    made = 1;
    h5_group(file, "meanfield", &g, &st);
    h5_put_dataset(g, "time", frames, 0, t, &st);
    h5_put_dataset(g, "position", frames, 2, R, &st);
    h5_put_dataset(g, "velocity", frames, 2, V, &st);
    ds__h5_put_double(g, "dt", m->p.dt, &st);
    ds__h5_put_int(g, "every", every > 2147483647u ? 2147483647 : (int)every, &st);
    ds__h5_put_string(g, "stop_reason", m->diverged ? "diverged" : "finished", &st);
    h5_group(file, "parameters", &gp, &st);
    h5_parameters(gp, m, &st);
    h5_summary(file, m, &st);
cleanup:
    if (gp >= 0 && H5Gclose(gp) < 0 && st == DS_OK)
        st = DS_ERR_EXTERNAL;
    if (g >= 0 && H5Gclose(g) < 0 && st == DS_OK)
        st = DS_ERR_EXTERNAL;
    /* Flushed, closed and renamed, or truncated, closed and removed (h5util.h). */
    if (made)
        st = ds__h5_finish_tmp(&file, tmp, path, 1, st);
    ds__h5_quiet_end(&quiet);
    free(tmp);
    free(buf);
    return st;
}
