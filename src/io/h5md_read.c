/*
 * h5md_read.c - the reader of the H5MD trajectories that h5md.c writes (ds_trajectory_*, see
 * delayswarm_io.h), through the HDF5 C API with HDF5's error printing off.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "h5util.h"

#include <hdf5.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- reading trajectories */

struct ds_trajectory {
    hid_t file, pos, vel;
    size_t n, frames;
    double *times;
};

/* Opens a rank-`rank` dataset and reads its dimensions; -1 if missing or of another rank. */
static hid_t open_series(hid_t file, const char *name, int rank, hsize_t *dims) {
    hid_t d, sp;
    int ok;

    if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
        return -1;
    d = H5Dopen2(file, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    sp = H5Dget_space(d);
    ok = sp >= 0 && H5Sget_simple_extent_ndims(sp) == rank &&
         H5Sget_simple_extent_dims(sp, dims, NULL) == rank;
    if (sp >= 0)
        H5Sclose(sp);
    if (!ok) {
        H5Dclose(d);
        return -1;
    }
    return d;
}

void ds_trajectory_free(ds_trajectory *t) {
    ds__h5_quiet g;

    if (t == NULL)
        return;
    ds__h5_quiet_begin(&g);
    if (t->pos >= 0)
        H5Dclose(t->pos);
    if (t->vel >= 0)
        H5Dclose(t->vel);
    if (t->file >= 0)
        H5Fclose(t->file);
    ds__h5_quiet_end(&g);
    free(t->times);
    free(t);
}

ds_status ds_trajectory_open(const char *path, ds_trajectory **out) {
    ds_trajectory *t = NULL;
    hsize_t dp[3], dv[3], dt[1];
    hid_t time = -1;
    ds__h5_quiet g;
    ds_status st = DS_OK;

    if (out == NULL || path == NULL)
        return DS_ERR_INVALID;
    *out = NULL;
    ds__h5_quiet_begin(&g);
    t = calloc(1, sizeof *t);
    if (t == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    t->file = t->pos = t->vel = -1;
    if ((st = ds__h5_open_read(path, &t->file)) != DS_OK) {
        st = st == DS_ERR_NOMEM ? st : DS_ERR_IO; /* "cannot be opened as HDF5", as before */
        goto cleanup;
    }
    t->pos = open_series(t->file, "/particles/swarm/position/value", 3, dp);
    t->vel = open_series(t->file, "/particles/swarm/velocity/value", 3, dv);
    time = open_series(t->file, "/particles/swarm/position/time", 1, dt);
    if (t->pos < 0 || t->vel < 0 || time < 0 || dp[2] != 2 || dp[0] != dv[0] || dp[1] != dv[1] ||
        dv[2] != 2 || dt[0] != dp[0] || dp[1] == 0 || dp[0] == 0) {
        st = DS_ERR_FORMAT;
        goto cleanup;
    }
    /* Counts from the file size allocations here and in the callers (frames * n * 2 doubles):
     * agents as the model allows them, frames as a double array can hold them. */
    if (dp[1] > UINT32_MAX || dp[0] > SIZE_MAX / (2 * sizeof(double)) / dp[1]) {
        st = DS_ERR_FORMAT;
        goto cleanup;
    }
    t->n = (size_t)dp[1];
    t->frames = (size_t)dp[0];
    t->times = malloc(t->frames * sizeof *t->times);
    if (t->times == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    if (H5Dread(time, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t->times) < 0) {
        st = DS_ERR_FORMAT;
        goto cleanup;
    }
    *out = t;
    t = NULL;
cleanup:
    if (time >= 0)
        H5Dclose(time);
    st = ds__h5_nomem(&g, st);
    ds__h5_quiet_end(&g);
    ds_trajectory_free(t);
    return st;
}

size_t ds_trajectory_n(const ds_trajectory *t) {
    return t ? t->n : 0;
}

size_t ds_trajectory_frames(const ds_trajectory *t) {
    return t ? t->frames : 0;
}

double ds_trajectory_time(const ds_trajectory *t, size_t frame) {
    return t && frame < t->frames ? t->times[frame] : NAN;
}

static ds_status read_frame(hid_t d, size_t frame, size_t n, double *out) {
    const hsize_t start[3] = {frame, 0, 0}, count[3] = {1, n, 2}, mdims[1] = {2 * n};
    hid_t fs = -1, ms = -1;
    ds_status st = DS_OK;

    fs = H5Dget_space(d);
    ms = H5Screate_simple(1, mdims, NULL);
    if (fs < 0 || ms < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, out) < 0)
        st = DS_ERR_FORMAT;
    if (fs >= 0)
        H5Sclose(fs);
    if (ms >= 0)
        H5Sclose(ms);
    return st;
}

ds_status ds_trajectory_read(const ds_trajectory *t, size_t frame, double *pos, double *vel) {
    ds__h5_quiet g;
    ds_status st = DS_OK;

    if (t == NULL || frame >= t->frames)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&g);
    if (pos != NULL)
        st = read_frame(t->pos, frame, t->n, pos);
    if (st == DS_OK && vel != NULL)
        st = read_frame(t->vel, frame, t->n, vel);
    st = ds__h5_nomem(&g, st);
    ds__h5_quiet_end(&g);
    return st;
}

ds_status ds_trajectory_param(const ds_trajectory *t, const char *name, double *out) {
    hid_t g = -1;
    ds__h5_quiet q;
    ds_status st = DS_ERR_NOT_FOUND;

    if (t == NULL || name == NULL || out == NULL)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&q);
    if (H5Lexists(t->file, "/parameters", H5P_DEFAULT) > 0 &&
        (g = H5Oopen(t->file, "/parameters", H5P_DEFAULT)) >= 0)
        st = ds__h5_get_number(g, name, H5T_NATIVE_DOUBLE, 1, out);
    if (g >= 0)
        H5Oclose(g);
    st = ds__h5_nomem(&q, st == DS_ERR_INVALID ? DS_ERR_NOT_FOUND : st); /* not one number */
    ds__h5_quiet_end(&q);
    return st;
}

/* Reads a whole dataset of doubles of rank 1 (frames) or 2 (frames x dim) with frames rows. */
ds_status ds_trajectory_series(const ds_trajectory *t, const char *name, double *out, size_t max,
                               size_t *dim) {
    char path[160], group[160];
    hsize_t dims[2] = {0, 1};
    hid_t d = -1;
    ds__h5_quiet g;
    ds_status st = DS_OK;

    if (t == NULL || name == NULL || dim == NULL || strchr(name, '/') ||
        snprintf(path, sizeof path, "/observables/%s/value", name) >= (int)sizeof path)
        return DS_ERR_INVALID;
    snprintf(group, sizeof group, "/observables/%s", name);
    ds__h5_quiet_begin(&g);
    /* Each link of the path in turn: H5Lexists fails (< 0) on a path whose intermediate group is
     * absent, which is an absent series, not a failed read. */
    htri_t have = H5Lexists(t->file, "/observables", H5P_DEFAULT);
    if (have > 0)
        have = H5Lexists(t->file, group, H5P_DEFAULT);
    if (have > 0)
        have = H5Lexists(t->file, path, H5P_DEFAULT);
    if (have <= 0) { /* a failed look-up is not an absent series */
        st = have == 0 ? DS_ERR_NOT_FOUND : DS_ERR_FORMAT;
        goto cleanup;
    }
    d = open_series(t->file, path, 1, dims);
    if (d < 0)
        d = open_series(t->file, path, 2, dims);
    if (d < 0 || dims[0] != t->frames || dims[1] == 0 || dims[1] > 16) {
        st = DS_ERR_FORMAT;
        goto cleanup;
    }
    *dim = (size_t)dims[1];
    if (out && max < t->frames * *dim)
        st = DS_ERR_INVALID;
    else if (out && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
        st = DS_ERR_FORMAT;
cleanup:
    if (d >= 0)
        H5Dclose(d);
    st = ds__h5_nomem(&g, st);
    ds__h5_quiet_end(&g);
    return st;
}

/* Row by row, so that memory stays O(n) for any n. */
ds_status ds_trajectory_delay_means(const ds_trajectory *t, double *out) {
    hsize_t dims[2];
    hid_t d = -1, fs = -1, ms = -1;
    double *row = NULL;
    ds__h5_quiet g;
    ds_status st = DS_OK;

    if (t == NULL || out == NULL)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&g);
    if (H5Lexists(t->file, "/parameters", H5P_DEFAULT) <= 0 ||
        H5Lexists(t->file, "/parameters/delays", H5P_DEFAULT) <= 0) {
        st = DS_ERR_NOT_FOUND;
        goto cleanup;
    }
    d = open_series(t->file, "/parameters/delays", 2, dims);
    const hsize_t n = t->n, count[2] = {1, n};
    if (d < 0 || dims[0] != n || dims[1] != n || (fs = H5Dget_space(d)) < 0 ||
        (ms = H5Screate_simple(2, count, NULL)) < 0) {
        st = DS_ERR_FORMAT;
        goto cleanup;
    }
    if (!(row = malloc(t->n * sizeof *row))) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    for (size_t i = 0; i < t->n && st == DS_OK; i++) {
        const hsize_t start[2] = {i, 0};
        if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
            H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, row) < 0) {
            st = DS_ERR_FORMAT;
            break;
        }
        double sum = 0.0;
        for (size_t j = 0; j < t->n; j++)
            sum += j == i ? 0.0 : row[j];
        out[i] = t->n > 1 ? sum / (double)(t->n - 1) : 0.0;
    }
cleanup:
    free(row);
    if (ms >= 0)
        H5Sclose(ms);
    if (fs >= 0)
        H5Sclose(fs);
    if (d >= 0)
        H5Dclose(d);
    st = ds__h5_nomem(&g, st);
    ds__h5_quiet_end(&g);
    return st;
}
