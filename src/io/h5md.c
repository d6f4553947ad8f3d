/*
 * h5md.c - the HDF5 writer: a run's parameters, delay matrix, trajectory, observables and summary
 * in the H5MD 1.0 layout (https://www.nongnu.org/h5md/), under `path`.tmp until ds_h5md_close.
 *
 * Layout, for N agents and F frames:
 *
 *   /h5md                          version = int[2] {1, 0}
 *        author                    name
 *        creator                   name = "delayswarm", version
 *   /particles/swarm/box           dimension = 2, boundary = {"none", "none"} (no edges: open
 * space) /particles/swarm/position      step int64[F], time double[F], value double[F][N][2]
 *   /particles/swarm/velocity      step, time (hard links to position's), value double[F][N][2]
 *   /observables/<name>            step, time (hard links to position's), value double[F] or [F][2]
 *   /parameters                    one attribute per field of the resolved ds_params, the format
 *                                  and code versions, delays double[N][N]
 *   /summary                       attributes, written by ds_h5md_close
 *   /lyapunov                      exponents, stderr double[K], attributes intervals, batches,
 *                                  interval, window_t1, window_t2 (ds_h5md_write_lyapunov)
 *
 * Every element is sampled at the same instants, so one step and one time dataset serve them all
 * through hard links, as H5MD 1.0 allows ("Time-dependent data"); extending the one dataset
 * extends it under every name.
 *
 * HDF5 prints its error stack to stderr by default, and this library must never print. Switching
 * the printing off once for the process would also silence it for an application's own HDF5
 * calls, so each public function here saves the handler of the calling thread's default error
 * stack, clears it, and puts it back before returning. Debian's libhdf5 is built thread-safe,
 * where that stack and its handler belong to the calling thread only.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "h5util.h"
#include "internal.h"
#include "atomic.h"

#include <hdf5.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Frames per chunk of step, time and the observables: a chunk per frame would make the chunk
 * index outweigh the data of a long run. */
#define SERIES_CHUNK 64
/* Agents per chunk of position and velocity: the cap (1 MiB chunks of one frame) keeps huge
 * swarms inside HDF5's chunk size limit and chunk cache. */
#define AGENT_CHUNK 65536
/* Bytes of one chunk of position or velocity: as many whole frames as fit (at least one, at
 * most FRAME_CHUNK_MAX), so that deflate sees many frames at once and a reader's default chunk
 * cache (1 MiB) holds a chunk while it reads frame by frame. The writer gathers a chunk's frames
 * in memory and writes the chunk whole. */
#define FRAME_CHUNK_BYTES ((size_t)256 << 10)
#define FRAME_CHUNK_MAX 1024
/* Every dataset but the compact delay matrix is written with the shuffle filter and deflate at
 * this level (issue 26: N = 150 and 3001 frames, 15,196,062 bytes in one-frame chunks unfiltered,
 * are 12,179,847 with; level 9 saves under 1% more (h5repack): the mantissas of doubles
 * are nearly random, shuffle groups their exponent bytes). */
#define DEFLATE_LEVEL 1
/* Bytes of the delay matrix held in memory at once while it is written. */
#define DELAY_BLOCK_BYTES ((size_t)4 << 20)
/* Up to this size the delay matrix goes into the object header (compact layout), as the H5MD
 * implementation notes advise for small time-independent data. */
#define DELAY_COMPACT_BYTES ((size_t)16 << 10)

enum { N_OBS = 6 };

static const struct {
    const char *name;
    int dim; /* 1: scalar per frame, 2: 2-vector per frame */
} obs_table[N_OBS] = {{"center_of_mass", 2}, {"center_of_mass_velocity", 2}, {"mean_distance", 1},
                      {"polarization", 1},   {"angular_momentum", 1},        {"mean_speed", 1}};

struct ds_h5md {
    char *path;
    char *tmp;
    size_t n;
    size_t chunk_frames; /* frames per chunk of position and velocity */
    size_t pending;      /* frames gathered in pbuf and vbuf, not yet written */
    double *pbuf, *vbuf; /* chunk_frames * n * 2 each: the positions and velocities gathered */
    hid_t file;
    hid_t step, time; /* shared by every element */
    hid_t pos, vel;
    hid_t obs[N_OBS];
    hsize_t frames;
    uint64_t last_step; /* of the last frame, or of the swarm at create while frames == 0 */
    double last_time;
    int broken; /* a frame failed part-way: the datasets may disagree in length */
};

static void close_group(hid_t *g, ds_status *st) {
    if (*g >= 0 && H5Gclose(*g) < 0 && *st == DS_OK)
        *st = DS_ERR_EXTERNAL;
    *g = H5I_INVALID_HID;
}

/* ---------------------------------------------------------------- time series */

/* An extendible dataset of rank 1 + (rank - 1) item dimensions, empty at first. shape[0] and
 * chunk[0] are ignored and the frames per chunk respectively. The frames of positions and
 * velocities (one chunk each, written whole) bypass the chunk cache, so that a full disk fails
 * their H5Dwrite rather than the close (h5util.h); the small series keep the cache, since
 * without it every one-value append would read and rewrite its chunk (50% slower with a frame
 * per step), and their dirty chunks at close are a few kB. */
static hid_t series_create(hid_t loc, const char *name, hid_t ftype, int rank, const hsize_t *shape,
                           const hsize_t *chunk) {
    hsize_t dims[3], maxdims[3];
    hid_t space = H5I_INVALID_HID, dcpl = H5I_INVALID_HID, dset = H5I_INVALID_HID;
    hid_t dapl = H5I_INVALID_HID;
    for (int k = 0; k < rank; k++)
        dims[k] = maxdims[k] = shape[k];
    dims[0] = 0;
    maxdims[0] = H5S_UNLIMITED;
    space = H5Screate_simple(rank, dims, maxdims);
    dcpl = H5Pcreate(H5P_DATASET_CREATE);
    dapl = rank == 3 ? ds__h5_dataset_access() : H5Pcreate(H5P_DATASET_ACCESS);
    if (space < 0 || dcpl < 0 || dapl < 0 || H5Pset_chunk(dcpl, rank, chunk) < 0 ||
        H5Pset_shuffle(dcpl) < 0 || H5Pset_deflate(dcpl, DEFLATE_LEVEL) < 0)
        goto cleanup;
    dset = H5Dcreate2(loc, name, ftype, space, H5P_DEFAULT, dcpl, dapl);
cleanup:
    if (dapl >= 0)
        H5Pclose(dapl);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    return dset;
}

/* Writes buf as items frame .. frame + nframes - 1 of dset, growing it to frame + nframes. */
static ds_status series_append_n(hid_t dset, int rank, const hsize_t *shape, hsize_t frame,
                                 hsize_t nframes, hid_t mtype, const void *buf) {
    ds_status st = DS_ERR_EXTERNAL;
    hsize_t dims[3], start[3] = {0, 0, 0}, count[3];
    hid_t fspace = H5I_INVALID_HID, mspace = H5I_INVALID_HID;
    for (int k = 0; k < rank; k++)
        dims[k] = count[k] = shape[k];
    dims[0] = frame + nframes;
    count[0] = nframes;
    start[0] = frame;
    if (H5Dset_extent(dset, dims) < 0)
        goto cleanup;
    fspace = H5Dget_space(dset);
    mspace = H5Screate_simple(rank, count, NULL);
    if (fspace < 0 || mspace < 0 ||
        H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
        H5Dwrite(dset, mtype, mspace, fspace, H5P_DEFAULT, buf) < 0)
        goto cleanup;
    st = DS_OK;
cleanup:
    if (mspace >= 0)
        H5Sclose(mspace);
    if (fspace >= 0)
        H5Sclose(fspace);
    return st;
}

/* Writes buf as item number `frame` of dset, growing it to frame + 1 items. */
static ds_status series_append(hid_t dset, int rank, const hsize_t *shape, hsize_t frame,
                               hid_t mtype, const void *buf) {
    return series_append_n(dset, rank, shape, frame, 1, mtype, buf);
}

/* Writes the gathered frames of positions and velocities (after frames - pending). */
static ds_status flush_frames(ds_h5md *w) {
    const hsize_t shape[3] = {0, w->n, 2};
    hsize_t first = w->frames - w->pending;
    ds_status st = DS_OK;
    if (w->pending == 0)
        return DS_OK;
    st = series_append_n(w->pos, 3, shape, first, w->pending, H5T_NATIVE_DOUBLE, w->pbuf);
    if (st == DS_OK)
        st = series_append_n(w->vel, 3, shape, first, w->pending, H5T_NATIVE_DOUBLE, w->vbuf);
    w->pending = 0;
    return st;
}

/* Hard links `name`/step and `name`/time of group g to the shared datasets. */
static void link_clock(const ds_h5md *w, hid_t g, ds_status *st) {
    if (*st != DS_OK)
        return;
    if (H5Lcreate_hard(w->step, ".", g, "step", H5P_DEFAULT, H5P_DEFAULT) < 0 ||
        H5Lcreate_hard(w->time, ".", g, "time", H5P_DEFAULT, H5P_DEFAULT) < 0)
        *st = DS_ERR_EXTERNAL;
}

/* ---------------------------------------------------------------- dimension scales */

/* The shared time dataset as the dimension scale of the frames axis of every value (HDF5's
 * Dimension Scale specification 1.0, as H5DSset_scale and H5DSattach_scale write it, without
 * the high-level library): CLASS "DIMENSION_SCALE" and NAME on the scale, REFERENCE_LIST
 * {dataset, dimension} of the datasets it is attached to, and on each of them DIMENSION_LIST
 * (per dimension, the scales attached) and DIMENSION_LABELS. xarray-style readers (netCDF4,
 * h5netcdf) and h5py's dims then find the axis. */
typedef struct {
    hobj_ref_t ref;
    unsigned int dim_idx;
} scale_ref;

static void put_fixed_string(hid_t loc, const char *name, const char *v, ds_status *st) {
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0 || H5Tset_size(t, strlen(v) + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0)
        *st = DS_ERR_EXTERNAL;
    ds__h5_put_attr(loc, name, t, t, 0, NULL, v, st);
    if (t >= 0)
        H5Tclose(t);
}

/* DIMENSION_LIST (the scale on dimension 0, none on the others) and the labels of dset. */
static void attach_one(hid_t dset, int rank, const hobj_ref_t *scale, ds_status *st) {
    static const char *const labels[3] = {"frame", "particle", "component"};
    const char *lab[3] = {labels[0], rank == 3 ? labels[1] : labels[2], labels[2]};
    hvl_t list[3] = {{1, (void *)scale}, {0, NULL}, {0, NULL}};
    const hsize_t dims[1] = {(hsize_t)rank};
    hid_t vt = H5Tvlen_create(H5T_STD_REF_OBJ), lt = H5Tcopy(H5T_C_S1);
    if (vt < 0 || lt < 0 || H5Tset_size(lt, H5T_VARIABLE) < 0)
        *st = DS_ERR_EXTERNAL;
    ds__h5_put_attr(dset, "DIMENSION_LIST", vt, vt, 1, dims, list, st);
    ds__h5_put_attr(dset, "DIMENSION_LABELS", lt, lt, 1, dims, lab, st);
    if (vt >= 0)
        H5Tclose(vt);
    if (lt >= 0)
        H5Tclose(lt);
}

/* Makes w->time the scale of dimension 0 of position, velocity and every observable. */
static ds_status attach_time(ds_h5md *w) {
    ds_status st = DS_OK;
    hid_t users[2 + N_OBS] = {w->pos, w->vel};
    int ranks[2 + N_OBS] = {3, 3};
    scale_ref refs[2 + N_OBS];
    hobj_ref_t time_ref;
    for (int k = 0; k < N_OBS; k++) {
        users[2 + k] = w->obs[k];
        ranks[2 + k] = obs_table[k].dim;
    }
    put_fixed_string(w->time, "CLASS", "DIMENSION_SCALE", &st);
    put_fixed_string(w->time, "NAME", "time", &st);
    if (st == DS_OK && H5Rcreate(&time_ref, w->time, ".", H5R_OBJECT, -1) < 0)
        st = DS_ERR_EXTERNAL;
    for (int k = 0; k < 2 + N_OBS && st == DS_OK; k++) {
        refs[k].dim_idx = 0;
        if (H5Rcreate(&refs[k].ref, users[k], ".", H5R_OBJECT, -1) < 0)
            st = DS_ERR_EXTERNAL;
        attach_one(users[k], ranks[k], &time_ref, &st);
    }
    hid_t ct = H5Tcreate(H5T_COMPOUND, sizeof(scale_ref));
    if (ct < 0 || H5Tinsert(ct, "dataset", HOFFSET(scale_ref, ref), H5T_STD_REF_OBJ) < 0 ||
        H5Tinsert(ct, "dimension", HOFFSET(scale_ref, dim_idx), H5T_NATIVE_INT) < 0)
        st = st == DS_OK ? DS_ERR_EXTERNAL : st;
    const hsize_t nref[1] = {2 + N_OBS};
    ds__h5_put_attr(w->time, "REFERENCE_LIST", ct, ct, 1, nref, refs, &st);
    if (ct >= 0)
        H5Tclose(ct);
    return st;
}

/* ---------------------------------------------------------------- the file's sections */

static ds_status write_metadata(hid_t file) {
    ds_status st = DS_OK;
    hid_t h5md, g;
    const int version[2] = {1, 0};
    const hsize_t two[1] = {2};
    const char *user = getenv("USER");
    ds__h5_put_group(file, "h5md", &h5md, &st);
    ds__h5_put_attr(h5md, "version", H5T_STD_I32LE, H5T_NATIVE_INT, 1, two, version, &st);
    ds__h5_put_group(h5md, "author", &g, &st);
    ds__h5_put_utf8(g, "name", user && *user ? user : "delayswarm user", &st);
    close_group(&g, &st);
    ds__h5_put_group(h5md, "creator", &g, &st);
    ds__h5_put_utf8(g, "name", "delayswarm", &st);
    ds__h5_put_utf8(g, "version", ds_version_string(), &st);
    close_group(&g, &st);
    close_group(&h5md, &st);
    return st;
}

static ds_status write_particles(ds_h5md *w) {
    ds_status st = DS_OK;
    hid_t particles, swarm, box, g;
    const char *const boundary[2] = {"none", "none"};
    const hsize_t clock_shape[1] = {0}, clock_chunk[1] = {SERIES_CHUNK};
    const hsize_t shape[3] = {0, w->n, 2};
    const hsize_t chunk[3] = {w->chunk_frames, w->n < AGENT_CHUNK ? w->n : AGENT_CHUNK, 2};
    ds__h5_put_group(w->file, "particles", &particles, &st);
    ds__h5_put_group(particles, "swarm", &swarm, &st);
    ds__h5_put_group(swarm, "box", &box, &st);
    ds__h5_put_int(box, "dimension", 2, &st);
    ds__h5_put_utf8_strings(box, "boundary", boundary, 2, &st);
    close_group(&box, &st);

    ds__h5_put_group(swarm, "position", &g, &st);
    if (st == DS_OK) {
        w->step = series_create(g, "step", H5T_STD_I64LE, 1, clock_shape, clock_chunk);
        w->time = series_create(g, "time", H5T_IEEE_F64LE, 1, clock_shape, clock_chunk);
        w->pos = series_create(g, "value", H5T_IEEE_F64LE, 3, shape, chunk);
        if (w->step < 0 || w->time < 0 || w->pos < 0)
            st = DS_ERR_EXTERNAL;
    }
    close_group(&g, &st);

    ds__h5_put_group(swarm, "velocity", &g, &st);
    link_clock(w, g, &st);
    if (st == DS_OK) {
        w->vel = series_create(g, "value", H5T_IEEE_F64LE, 3, shape, chunk);
        if (w->vel < 0)
            st = DS_ERR_EXTERNAL;
    }
    close_group(&g, &st);
    close_group(&swarm, &st);
    close_group(&particles, &st);
    return st;
}

static ds_status write_observables(ds_h5md *w) {
    ds_status st = DS_OK;
    hid_t obs, g;
    ds__h5_put_group(w->file, "observables", &obs, &st);
    for (int k = 0; k < N_OBS && st == DS_OK; k++) {
        const hsize_t shape[2] = {0, 2}, chunk[2] = {SERIES_CHUNK, 2};
        ds__h5_put_group(obs, obs_table[k].name, &g, &st);
        link_clock(w, g, &st);
        if (st == DS_OK) {
            w->obs[k] = series_create(g, "value", H5T_IEEE_F64LE, obs_table[k].dim, shape, chunk);
            if (w->obs[k] < 0)
                st = DS_ERR_EXTERNAL;
        }
        close_group(&g, &st);
    }
    close_group(&obs, &st);
    return st;
}

/* A dataset of doubles from memory, rank 1 or 2 (contiguous: the caller's array). */
static ds_status write_array(hid_t loc, const char *name, const double *v, int rank,
                             const hsize_t *dims) {
    ds_status st = DS_ERR_EXTERNAL;
    hid_t space = H5Screate_simple(rank, dims, NULL), dset = H5I_INVALID_HID;
    if (space >= 0)
        dset = H5Dcreate2(loc, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (dset >= 0 && H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0)
        st = DS_OK;
    if (dset >= 0 && H5Dclose(dset) < 0)
        st = DS_ERR_EXTERNAL;
    if (space >= 0)
        H5Sclose(space);
    return st;
}

/* The matrix goes out in blocks of whole rows so that memory stays bounded for any N. */
static ds_status write_delays(hid_t loc, const ds_swarm *s, size_t n) {
    ds_status st = DS_ERR_EXTERNAL;
    const hsize_t dims[2] = {n, n};
    size_t rows = n ? DELAY_BLOCK_BYTES / (n * sizeof(double)) : 1;
    double *buf = NULL;
    hid_t space = H5I_INVALID_HID, dcpl = H5I_INVALID_HID, dset = H5I_INVALID_HID;
    hid_t mspace = H5I_INVALID_HID;
    if (rows < 1)
        rows = 1;
    if (rows > n)
        rows = n;
    buf = malloc(rows * n * sizeof(double));
    if (!buf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    space = H5Screate_simple(2, dims, NULL);
    dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (space < 0 || dcpl < 0)
        goto cleanup;
    if (n > 0 && n <= DELAY_COMPACT_BYTES / sizeof(double) / n &&
        H5Pset_layout(dcpl, H5D_COMPACT) < 0)
        goto cleanup;
    dset = H5Dcreate2(loc, "delays", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (dset < 0)
        goto cleanup;
    for (size_t r0 = 0; r0 < n; r0 += rows) {
        size_t nr = n - r0 < rows ? n - r0 : rows;
        const hsize_t start[2] = {r0, 0}, count[2] = {nr, n};
        for (size_t i = 0; i < nr; i++)
            for (size_t j = 0; j < n; j++)
                buf[i * n + j] = ds_swarm_delay(s, r0 + i, j);
        mspace = H5Screate_simple(2, count, NULL);
        if (mspace < 0 ||
            H5Sselect_hyperslab(space, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
            H5Dwrite(dset, H5T_NATIVE_DOUBLE, mspace, space, H5P_DEFAULT, buf) < 0)
            goto cleanup;
        H5Sclose(mspace);
        mspace = H5I_INVALID_HID;
    }
    st = DS_OK;
cleanup:
    if (mspace >= 0)
        H5Sclose(mspace);
    if (dset >= 0 && H5Dclose(dset) < 0 && st == DS_OK)
        st = DS_ERR_EXTERNAL;
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    free(buf);
    return st;
}

static ds_status write_parameters(hid_t file, const ds_swarm *s) {
    ds_status st = DS_OK;
    const ds_params *p = ds_swarm_params(s);
    hid_t g;
    ds__h5_put_group(file, "parameters", &g, &st);
    for (size_t q = 0; q < ds__nparam_fields; q++)
        if (ds__param_applies(&ds__param_fields[q], p))
            ds__h5_put_param_as(g, &ds__param_fields[q], p, 1, &st);
    ds__h5_put_int(g, "format_version", DS_FORMAT_VERSION, &st);
    ds__h5_put_utf8(g, "code_version", ds_version_string(), &st);
    ds__h5_put_double(g, "delay_mean_sample", ds_swarm_delay_mean(s), &st);
    if (st == DS_OK)
        st = write_delays(g, s, ds_swarm_n(s));
    /* The inputs behind the resolved parameters: an empirical law's sorted samples, an adjacency
     * file's matrix (a random graph is a function of its parameters and seed). */
    const hsize_t ns[1] = {p->delay.nsamples}, nn[2] = {p->n, p->n};
    if (st == DS_OK && p->delay.kind == DS_DELAY_EMPIRICAL && p->delay.samples)
        st = write_array(g, "delay_samples", p->delay.samples, 1, ns);
    if (st == DS_OK && p->graph == DS_GRAPH_MATRIX && p->graph_matrix)
        st = write_array(g, "graph_matrix", p->graph_matrix, 2, nn);
    close_group(&g, &st);
    return st;
}

/* The averaging window as it was used: /parameters' window_t1 and window_t2 (-1 at create for
 * the automatic window, which needs the end time) become the summary's t1 and t2, and
 * window_automatic says whether the rule chose them (1) or the caller (0). */
static void put_window(hid_t file, const ds_summary *sm, ds_status *st) {
    double t1 = 0.0;
    hid_t g = *st == DS_OK ? H5Gopen2(file, "parameters", H5P_DEFAULT) : H5I_INVALID_HID;
    if (*st != DS_OK)
        return;
    if (g < 0) {
        *st = DS_ERR_EXTERNAL;
        return;
    }
    int automatic = ds__h5_get_number(g, "window_t1", H5T_NATIVE_DOUBLE, 1, &t1) == DS_OK && t1 < 0;
    const char *const names[2] = {"window_t1", "window_t2"};
    for (int k = 0; k < 2; k++)
        if (H5Aexists(g, names[k]) > 0 && H5Adelete(g, names[k]) < 0)
            *st = DS_ERR_EXTERNAL;
    ds__h5_put_double(g, "window_t1", sm->t1, st);
    ds__h5_put_double(g, "window_t2", sm->t2, st);
    ds__h5_put_int(g, "window_automatic", automatic, st);
    close_group(&g, st);
}

static ds_status write_summary(const ds_h5md *w, const ds_summary *sm, ds_stop_reason reason) {
    ds_status st = DS_OK;
    hid_t g;
    const hsize_t two[1] = {2};
    ds__h5_put_group(w->file, "summary", &g, &st);
    ds__h5_put_utf8(g, "stop_reason", ds_stop_reason_name(reason), &st);
    ds__h5_put_double(g, "final_time", w->last_time, &st);
    ds__h5_put_u64(g, "steps", w->last_step, &st);
    ds__h5_put_u64(g, "frames", (uint64_t)w->frames, &st);
    if (sm) {
        put_window(w->file, sm, &st);
        ds__h5_put_double(g, "window_t1", sm->t1, &st);
        ds__h5_put_double(g, "window_t2", sm->t2, &st);
        ds__h5_put_u64(g, "samples", sm->samples, &st);
        ds__h5_put_double(g, "mean_distance", sm->mean_distance, &st);
        ds__h5_put_double(g, "com_speed", sm->com_speed, &st);
        ds__h5_put_attr(g, "com_vel_mean", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, two,
                        sm->com_vel_mean, &st);
        ds__h5_put_double(g, "polarization", sm->polarization, &st);
        ds__h5_put_double(g, "angular_momentum", sm->angular_momentum, &st);
        ds__h5_put_double(g, "mean_speed", sm->mean_speed, &st);
        ds__h5_put_utf8(g, "state", ds_state_name(sm->state), &st);
        ds__h5_put_double(g, "ring_time", sm->ring_time, &st);
        ds__h5_put_double(g, "compact_time", sm->compact_time, &st);
        ds__h5_put_u64(g, "ring_exits", sm->ring_exits, &st);
        ds__h5_put_u64(g, "compact_exits", sm->compact_exits, &st);
    }
    close_group(&g, &st);
    return st;
}

/* ---------------------------------------------------------------- writer lifetime */

static void close_id(hid_t *id, herr_t (*fn)(hid_t), ds_status *st) {
    if (*id >= 0 && fn(*id) < 0 && *st == DS_OK)
        *st = DS_ERR_EXTERNAL;
    *id = H5I_INVALID_HID;
}

/* Closes the datasets of w (the file stays open for ds__h5_finish_tmp). */
static void close_datasets(ds_h5md *w, ds_status *st) {
    close_id(&w->step, H5Dclose, st);
    close_id(&w->time, H5Dclose, st);
    close_id(&w->pos, H5Dclose, st);
    close_id(&w->vel, H5Dclose, st);
    for (int k = 0; k < N_OBS; k++)
        close_id(&w->obs[k], H5Dclose, st);
}

/* Closes every HDF5 id of w and renames (keep, st == DS_OK) or removes the temporary file
 * (h5util.h: a failed file is truncated before its close, which then cannot fail for want of
 * space), then releases w. */
static ds_status destroy(ds_h5md *w, int keep, ds_status st) {
    close_datasets(w, &st);
    st = ds__h5_finish_tmp(&w->file, w->tmp, w->path, keep, st);
    free(w->path);
    free(w->tmp);
    free(w->pbuf);
    free(w->vbuf);
    free(w);
    return st;
}

static char *dup_cat(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    char *r = malloc(la + lb + 1);
    if (r) {
        memcpy(r, a, la);
        memcpy(r + la, b, lb + 1);
    }
    return r;
}

ds_status ds_h5md_create(const char *path, const ds_swarm *s, ds_h5md **out) {
    ds_status st = DS_OK;
    ds__h5_quiet g;
    ds_h5md *w = NULL;
    if (out)
        *out = NULL;
    if (!path || !*path || !s || !out)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&g);
    w = calloc(1, sizeof *w);
    if (!w) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    w->file = w->step = w->time = w->pos = w->vel = H5I_INVALID_HID;
    for (int k = 0; k < N_OBS; k++)
        w->obs[k] = H5I_INVALID_HID;
    w->n = ds_swarm_n(s);
    w->last_step = ds_swarm_step_count(s);
    w->last_time = ds_swarm_time(s);
    w->path = dup_cat(path, "");
    w->tmp = ds__tmp_name(path);
    size_t frame_bytes = w->n <= SIZE_MAX / (2 * sizeof(double)) ? w->n * 2 * sizeof(double) : 0;
    w->chunk_frames = frame_bytes && w->n <= AGENT_CHUNK ? FRAME_CHUNK_BYTES / frame_bytes : 1;
    if (w->chunk_frames < 1)
        w->chunk_frames = 1;
    if (w->chunk_frames > FRAME_CHUNK_MAX)
        w->chunk_frames = FRAME_CHUNK_MAX;
    if (frame_bytes) {
        w->pbuf = malloc(w->chunk_frames * frame_bytes);
        w->vbuf = malloc(w->chunk_frames * frame_bytes);
    }
    if (!w->path || !w->tmp || !w->pbuf || !w->vbuf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    w->file = ds__h5_create_tmp(w->tmp, &st);
    if (st != DS_OK)
        goto cleanup;
    st = write_metadata(w->file);
    if (st == DS_OK)
        st = write_particles(w);
    if (st == DS_OK)
        st = write_observables(w);
    if (st == DS_OK)
        st = attach_time(w);
    if (st == DS_OK)
        st = write_parameters(w->file, s);
cleanup:
    if (st == DS_OK)
        *out = w;
    else if (w)
        destroy(w, 0, st);
    ds__h5_quiet_end(&g);
    return st;
}

/*
 * A frame at the step of the previous one is skipped: the state is a function of the step, and
 * H5MD's step datasets must increase, so a caller that writes a final frame right after a
 * periodic one needs no bookkeeping of its own.
 */
ds_status ds_h5md_write_frame(ds_h5md *w, const ds_swarm *s) {
    ds_status st = DS_OK;
    ds__h5_quiet g;
    ds_observables ob;
    uint64_t step;
    int64_t step64;
    double t;
    const double *obs_val[N_OBS];
    const hsize_t clock_shape[1] = {0};
    if (!w || !s || ds_swarm_n(s) != w->n)
        return DS_ERR_INVALID;
    if (w->broken)
        return DS_ERR_STATE;
    step = ds_swarm_step_count(s);
    if (w->frames > 0 && step <= w->last_step)
        return step == w->last_step ? DS_OK : DS_ERR_STATE;
    ds__h5_quiet_begin(&g);
    t = ds_swarm_time(s);
    step64 = (int64_t)step;
    ds_swarm_observe(s, &ob);
    obs_val[0] = ob.com;
    obs_val[1] = ob.com_vel;
    obs_val[2] = &ob.mean_distance;
    obs_val[3] = &ob.polarization;
    obs_val[4] = &ob.angular_momentum;
    obs_val[5] = &ob.mean_speed;
    st = series_append(w->step, 1, clock_shape, w->frames, H5T_NATIVE_INT64, &step64);
    if (st == DS_OK)
        st = series_append(w->time, 1, clock_shape, w->frames, H5T_NATIVE_DOUBLE, &t);
    ds_swarm_positions(s, w->pbuf + w->pending * w->n * 2);
    ds_swarm_velocities(s, w->vbuf + w->pending * w->n * 2);
    for (int k = 0; k < N_OBS && st == DS_OK; k++) {
        const hsize_t oshape[2] = {0, 2};
        st = series_append(w->obs[k], obs_table[k].dim, oshape, w->frames, H5T_NATIVE_DOUBLE,
                           obs_val[k]);
    }
    if (st != DS_OK) {
        w->broken = 1;
        goto cleanup;
    }
    w->frames++;
    w->pending++;
    w->last_step = step;
    w->last_time = t;
    if (w->pending == w->chunk_frames && (st = flush_frames(w)) != DS_OK)
        w->broken = 1;
cleanup:
    ds__h5_quiet_end(&g);
    return st;
}

static ds_status write_lyapunov(ds_h5md *w, const double *e, const double *se,
                                const ds_lyapunov_info *in) {
    ds_status st = DS_OK;
    hid_t g;
    const hsize_t k[1] = {in->k};
    ds__h5_put_group(w->file, "lyapunov", &g, &st);
    for (int q = 0; q < 2 && st == DS_OK; q++)
        st = write_array(g, q ? "stderr" : "exponents", q ? se : e, 1, k);
    ds__h5_put_u64(g, "intervals", in->intervals, &st);
    ds__h5_put_u64(g, "batches", in->batches, &st);
    ds__h5_put_double(g, "interval", in->interval, &st);
    ds__h5_put_double(g, "window_t1", in->t1, &st);
    ds__h5_put_double(g, "window_t2", in->t2, &st);
    close_group(&g, &st);
    return st;
}

ds_status ds_h5md_write_lyapunov(ds_h5md *w, const ds_swarm *s) {
    ds_lyapunov_info in;
    if (!w || !s)
        return DS_ERR_INVALID;
    if (w->broken || ds_swarm_lyapunov(s, NULL, NULL, &in) != DS_OK)
        return DS_ERR_STATE;
    double *e = malloc(2 * in.k * sizeof *e);
    ds_status st = e ? ds_swarm_lyapunov(s, e, e + in.k, &in) : DS_ERR_NOMEM;
    ds__h5_quiet g;
    ds__h5_quiet_begin(&g);
    if (st == DS_OK)
        st = H5Lexists(w->file, "lyapunov", H5P_DEFAULT) != 0 ? DS_ERR_STATE
                                                              : write_lyapunov(w, e, e + in.k, &in);
    ds__h5_quiet_end(&g);
    free(e);
    return st;
}

/* Always releases w, whatever it returns. On any failure the temporary file is removed, so that
 * the caller finds either a complete file under `path` or nothing new. */
ds_status ds_h5md_close(ds_h5md *w, const ds_summary *sm, ds_stop_reason reason, int keep) {
    ds_status st = DS_OK;
    ds__h5_quiet g;
    if (!w)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&g);
    if (keep && !w->broken && (st = flush_frames(w)) != DS_OK)
        w->broken = 1;
    if (keep && st == DS_OK)
        st = w->broken ? DS_ERR_STATE : write_summary(w, sm, reason);
    st = destroy(w, keep, st);
    ds__h5_quiet_end(&g);
    return st;
}

void ds_h5md_free(ds_h5md *w) {
    ds__h5_quiet g;
    if (!w)
        return;
    ds__h5_quiet_begin(&g);
    destroy(w, 0, DS_OK);
    ds__h5_quiet_end(&g);
}
