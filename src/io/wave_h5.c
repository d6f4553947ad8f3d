/*
 * wave_h5.c - a rotating wave, its spectrum and its continuation to HDF5 (ds_wave_write_h5,
 * delayswarm_io.h), in the H5MD 1.0 file conventions of h5md.c (the /h5md metadata group, one
 * /parameters group of the resolved ds_params) with the wave's own groups:
 *
 *   /h5md             version = int[2] {1, 0}; author/name; creator/name = "delayswarm", version
 *   /wave             attributes omega, center double[2], com_radius, mean_distance, radius,
 *                     residual, iterations, start; datasets rho double[N][2] (co-rotating frame,
 *                     about the centre), history double[iterations + 1] (max |g| per iterate)
 *   /wave/spectrum    (when given) datasets roots double[K][2] (re, im), multiplicity int[K],
 *                     kind int[K] (0 non-trivial, 1 rotation, 2 translation; attribute
 *                     kind_names), residual double[K]; attributes unstable (certified),
 *                     listed_unstable, bound, wave_residual
 *   /wave/branch      (when given) datasets param, omega, com_radius, mean_distance, radius,
 *                     residual, re, im double[P], fold, unstable int[P] (-1 and NaN: no
 *                     spectrum at that point), folds double[F], hopf double[H]; attributes
 *                     param (its name), end, loss, param_c (NaN: never lost)
 *   /parameters       one attribute per field of ds_params that applies, format_version,
 *                     code_version
 *
 * Written to path.tmp and renamed when complete; an existing file at path is replaced only if it
 * is such a wave file of delayswarm (ds_wave_h5_replaceable), never another program's. HDF5's
 * error printing is silenced for the calling thread during each call, as in h5md.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "h5util.h"
#include "internal.h"
#include "atomic.h"

#include <complex.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void close_group(hid_t *g, ds_status *st) {
    if (*g >= 0 && H5Gclose(*g) < 0 && *st == DS_OK)
        *st = DS_ERR_EXTERNAL;
    *g = H5I_INVALID_HID;
}

/* A dataset of rows (cols 0) or rows x cols numbers: mtype NATIVE_DOUBLE or NATIVE_INT. */
static void put_set(hid_t loc, const char *name, size_t rows, size_t cols, hid_t mtype,
                    const void *v, ds_status *st) {
    if (*st != DS_OK)
        return;
    const hsize_t dims[2] = {rows, cols};
    const hid_t ftype = mtype == H5T_NATIVE_INT ? H5T_STD_I32LE : H5T_IEEE_F64LE;
    hid_t space = H5Screate_simple(cols ? 2 : 1, dims, NULL), set = H5I_INVALID_HID;
    *st = DS_ERR_EXTERNAL;
    if (space >= 0)
        set = H5Dcreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (set >= 0 && (rows == 0 || H5Dwrite(set, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0))
        *st = DS_OK;
    if (set >= 0)
        H5Dclose(set);
    if (space >= 0)
        H5Sclose(space);
}

static void put_metadata(hid_t file, ds_status *st) {
    hid_t h5md = H5I_INVALID_HID, g = H5I_INVALID_HID;
    const int version[2] = {1, 0};
    const hsize_t two[1] = {2};
    const char *user = getenv("USER");
    ds__h5_put_group(file, "h5md", &h5md, st);
    ds__h5_put_attr(h5md, "version", H5T_STD_I32LE, H5T_NATIVE_INT, 1, two, version, st);
    ds__h5_put_group(h5md, "author", &g, st);
    ds__h5_put_utf8(g, "name", user && *user ? user : "delayswarm user", st);
    close_group(&g, st);
    ds__h5_put_group(h5md, "creator", &g, st);
    ds__h5_put_utf8(g, "name", "delayswarm", st);
    ds__h5_put_utf8(g, "version", ds_version_string(), st);
    close_group(&g, st);
    close_group(&h5md, st);
}

static void put_wave(hid_t g, const ds_wave *w, const char *start, ds_status *st) {
    const hsize_t two[1] = {2};
    ds__h5_put_double(g, "omega", w->omega, st);
    ds__h5_put_attr(g, "center", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, two, w->center, st);
    ds__h5_put_double(g, "com_radius", w->com_radius, st);
    ds__h5_put_double(g, "mean_distance", w->mean_distance, st);
    ds__h5_put_double(g, "radius", w->radius, st);
    ds__h5_put_double(g, "residual", w->residual, st);
    ds__h5_put_int(g, "iterations", (int)w->iterations, st);
    ds__h5_put_string(g, "start", start ? start : "", st);
    put_set(g, "rho", w->n, 2, H5T_NATIVE_DOUBLE, w->rho, st);
    put_set(g, "history", w->iterations + 1, 0, H5T_NATIVE_DOUBLE, w->history, st);
}

static void put_spectrum(hid_t wave, const ds_wave_spectrum_result *r, ds_status *st) {
    static const char *const kinds[3] = {"nontrivial", "rotation", "translation"};
    const size_t K = r->count;
    double roots[2 * (DS_WAVE_SPECTRUM_MAX_ROOTS + 3)], res[DS_WAVE_SPECTRUM_MAX_ROOTS + 3];
    int mult[DS_WAVE_SPECTRUM_MAX_ROOTS + 3], kind[DS_WAVE_SPECTRUM_MAX_ROOTS + 3];
    for (size_t k = 0; k < K; k++) {
        roots[2 * k] = creal(r->root[k].lambda);
        roots[2 * k + 1] = cimag(r->root[k].lambda);
        res[k] = r->root[k].residual;
        mult[k] = r->root[k].multiplicity;
        kind[k] = (int)r->root[k].kind;
    }
    hid_t g = H5I_INVALID_HID;
    ds__h5_put_group(wave, "spectrum", &g, st);
    put_set(g, "roots", K, 2, H5T_NATIVE_DOUBLE, roots, st);
    put_set(g, "multiplicity", K, 0, H5T_NATIVE_INT, mult, st);
    put_set(g, "kind", K, 0, H5T_NATIVE_INT, kind, st);
    put_set(g, "residual", K, 0, H5T_NATIVE_DOUBLE, res, st);
    ds__h5_put_strings(g, "kind_names", kinds, 3, st);
    ds__h5_put_int(g, "unstable", r->unstable, st);
    ds__h5_put_int(g, "listed_unstable", r->listed_unstable, st);
    ds__h5_put_double(g, "bound", r->bound, st);
    ds__h5_put_double(g, "wave_residual", r->wave_residual, st);
    close_group(&g, st);
}

/* The branch's columns: 8 doubles then 2 ints per point, in buf (10 P). */
static void put_branch(hid_t wave, const ds_wave_cont_result *r, const char *param, double *buf,
                       ds_status *st) {
    static const char *const names[8] = {"param",  "omega",    "com_radius", "mean_distance",
                                         "radius", "residual", "re",         "im"};
    const size_t P = r->npoints;
    int *ints = (int *)(buf + 8 * P);
    for (size_t k = 0; k < P; k++) {
        const ds_wave_cont_point *p = &r->points[k];
        const double v[8] = {p->param,
                             p->omega,
                             p->com_radius,
                             p->mean_distance,
                             p->radius,
                             p->residual,
                             p->has_stability ? p->re : NAN,
                             p->has_stability ? p->im : NAN};
        for (int c = 0; c < 8; c++)
            buf[c * P + k] = v[c];
        ints[k] = p->fold;
        ints[P + k] = p->has_stability ? p->unstable : -1;
    }
    hid_t g = H5I_INVALID_HID;
    ds__h5_put_group(wave, "branch", &g, st);
    for (int c = 0; c < 8; c++)
        put_set(g, names[c], P, 0, H5T_NATIVE_DOUBLE, buf + c * P, st);
    put_set(g, "fold", P, 0, H5T_NATIVE_INT, ints, st);
    put_set(g, "unstable", P, 0, H5T_NATIVE_INT, ints + P, st);
    put_set(g, "folds", r->nfolds, 0, H5T_NATIVE_DOUBLE, r->folds, st);
    put_set(g, "hopf", r->nhopf, 0, H5T_NATIVE_DOUBLE, r->hopf, st);
    ds__h5_put_string(g, "param", param ? param : "", st);
    ds__h5_put_string(g, "end", ds_wave_cont_end_name(r->end), st);
    ds__h5_put_string(g, "loss", ds_wave_loss_name(r->loss), st);
    ds__h5_put_double(g, "param_c", r->param_c, st);
    close_group(&g, st);
}

static void put_parameters(hid_t file, const ds_params *p, ds_status *st) {
    hid_t g = H5I_INVALID_HID;
    ds__h5_put_group(file, "parameters", &g, st);
    for (size_t q = 0; q < ds__nparam_fields; q++)
        if (ds__param_applies(&ds__param_fields[q], p))
            ds__h5_put_param_as(g, &ds__param_fields[q], p, 1, st);
    ds__h5_put_int(g, "format_version", DS_FORMAT_VERSION, st);
    ds__h5_put_utf8(g, "code_version", ds_version_string(), st);
    close_group(&g, st);
}

/* 1 if the open file is a wave file of delayswarm: /h5md/creator's name "delayswarm" and a
 * /wave group. */
static int is_wave_file(hid_t file) {
    char name[64] = "";
    if (H5Lexists(file, "h5md", H5P_DEFAULT) <= 0 || H5Lexists(file, "wave", H5P_DEFAULT) <= 0 ||
        H5Lexists(file, "h5md/creator", H5P_DEFAULT) <= 0)
        return 0;
    hid_t g = H5Gopen2(file, "h5md/creator", H5P_DEFAULT);
    if (g < 0)
        return 0;
    const int ok =
        ds__h5_get_string_buf(g, "name", name, sizeof name) == DS_OK && !strcmp(name, "delayswarm");
    H5Gclose(g);
    return ok;
}

ds_status ds_wave_h5_replaceable(const char *path, char *msg, size_t msg_len) {
    struct stat sb;
    if (!path || !*path)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no path");
    if (stat(path, &sb) != 0)
        return DS_OK; /* nothing there */
    ds__h5_quiet quiet = {.saved = 0};
    ds__h5_quiet_begin(&quiet);
    hid_t file = H5I_INVALID_HID;
    ds_status st = ds__h5_open_read(path, &file);
    const int ours = st == DS_OK && is_wave_file(file);
    if (file >= 0)
        H5Fclose(file);
    ds__h5_quiet_end(&quiet);
    if (st == DS_ERR_NOMEM)
        return ds__say(msg, msg_len, st, "out of memory reading %s", path);
    if (!ours)
        return ds__say(msg, msg_len, DS_ERR_FORMAT,
                       "%s exists and is not a wave file of delayswarm (another program's?): "
                       "not replaced",
                       path);
    return DS_OK;
}

ds_status ds_wave_write_h5(const char *path, const ds_params *p, const ds_wave *w,
                           const char *start, const ds_wave_spectrum_result *spec,
                           const ds_wave_cont_result *branch, const char *param, char *msg,
                           size_t msg_len) {
    if (!path || !*path || !p || !w || !w->rho || w->n < 1 || w->iterations > DS_WAVE_MAX_ITER ||
        (spec && spec->count > DS_WAVE_SPECTRUM_MAX_ROOTS + 3) || (branch && !branch->points))
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no path, parameters or wave");
    ds_status st = ds_wave_h5_replaceable(path, msg, msg_len);
    if (st != DS_OK)
        return st;
    ds__h5_quiet quiet = {.saved = 0};
    ds__h5_quiet_begin(&quiet);
    char *tmp = ds__tmp_name(path);
    double *buf = branch ? malloc((10 * branch->npoints + 1) * sizeof *buf) : NULL;
    hid_t file = H5I_INVALID_HID, g = H5I_INVALID_HID;
    int made = 0;
    if (!tmp || (branch && !buf))
        st = DS_ERR_NOMEM;
    if (st == DS_OK)
        file = ds__h5_create_tmp(tmp, &st);
    made = st == DS_OK;
    put_metadata(file, &st);
    ds__h5_put_group(file, "wave", &g, &st);
    put_wave(g, w, start, &st);
    if (spec)
        put_spectrum(g, spec, &st);
    if (branch)
        put_branch(g, branch, param, buf, &st);
    close_group(&g, &st);
    put_parameters(file, p, &st);
    if (made) /* flushed, closed and renamed, or truncated, closed and removed (h5util.h) */
        st = ds__h5_finish_tmp(&file, tmp, path, 1, st);
    ds__h5_quiet_end(&quiet);
    free(tmp);
    free(buf);
    if (st != DS_OK)
        ds__say(msg, msg_len, st, "cannot write %s: %s", path, ds_strerror(st));
    return st;
}
