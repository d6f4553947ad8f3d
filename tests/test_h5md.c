/*
 * test_h5md.c - checks of the H5MD writer (src/h5md.c): a small run is written, closed and read
 * back through the HDF5 C API, and the layout, the values, the parameters, the temporary-file
 * handling and the error paths are compared with what the swarm reported.
 *
 * Prints one line per case and finally "N passed, M failed"; exits nonzero on any failure.
 * With DS_H5MD_KEEP set, the main file is written to that path and left there, so that
 * test_h5md_py.sh can read it with h5py.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "delayswarm_analysis.h"
#include "delayswarm.h"

#include <hdf5.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

enum { N = 5, NFRAMES = 4, STRIDE = 3, N_OBS = 6, N_BIG = 1000 };

/* What the fixture run wrote, as the swarm reported it. */
static struct {
    char dir[64];
    char path[4096];
    int keep_env;
    ds_status create_st, write_st, dup_st, close_st;
    int tmp_during, final_during;
    ds_params params; /* resolved, as ds_swarm_params returned them */
    double delay_mean;
    double delays[N][N];
    double pos[NFRAMES][N][2], vel[NFRAMES][N][2];
    double time[NFRAMES];
    int64_t step[NFRAMES];
    ds_observables obs[NFRAMES];
    ds_summary sm;
    hid_t file; /* the closed file, reopened read-only */
} fx;

static char why[512];

/* Records the reason for a failing case; always returns 1 so that `return fail(...)` reads. */
static int fail(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    return 1;
}

static int exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

static void join(char *out, size_t cap, const char *dir, const char *name) {
    snprintf(out, cap, "%s/%s", dir, name);
}

static void tmp_of(char *out, size_t cap, const char *path) {
    snprintf(out, cap, "%s.tmp", path);
}

static ds_params small_params(void) {
    ds_params p = ds_params_default();
    p.n = N;
    p.dt = 0.05;
    /* Distinct delays per pair, so that the matrix check can tell entries apart. */
    p.delay.sigma = 0.3;
    return p;
}

/* The summary written by the fixture: made up, so that its check does not depend on swarm.c. */
static ds_summary made_up_summary(void) {
    ds_summary sm;
    memset(&sm, 0, sizeof sm);
    sm.t1 = 0.25;
    sm.t2 = 0.5;
    sm.samples = 6;
    sm.mean_distance = 0.375;
    sm.com_speed = 0.125;
    sm.com_vel_mean[0] = -0.5;
    sm.com_vel_mean[1] = 0.75;
    sm.polarization = 0.625;
    sm.angular_momentum = -0.0625;
    sm.mean_speed = 0.875;
    sm.state = DS_STATE_RING;
    return sm;
}

static int write_fixture(void) {
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    char tmp[4200];
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK)
        return fail("ds_swarm_create: %s", ds_strerror(st));
    fx.params = *ds_swarm_params(s);
    fx.delay_mean = ds_swarm_delay_mean(s);
    for (size_t i = 0; i < N; i++)
        for (size_t j = 0; j < N; j++)
            fx.delays[i][j] = ds_swarm_delay(s, i, j);
    fx.create_st = ds_h5md_create(fx.path, s, &w);
    fx.write_st = DS_OK;
    for (int f = 0; f < NFRAMES && fx.create_st == DS_OK && fx.write_st == DS_OK; f++) {
        for (int k = 0; f > 0 && k < STRIDE && fx.write_st == DS_OK; k++)
            fx.write_st = ds_swarm_step(s);
        if (fx.write_st != DS_OK)
            break;
        ds_swarm_positions(s, &fx.pos[f][0][0]);
        ds_swarm_velocities(s, &fx.vel[f][0][0]);
        fx.time[f] = ds_swarm_time(s);
        fx.step[f] = (int64_t)ds_swarm_step_count(s);
        ds_swarm_observe(s, &fx.obs[f]);
        fx.write_st = ds_h5md_write_frame(w, s);
    }
    /* A second frame at the same step must be skipped, not appended. */
    fx.dup_st = fx.create_st == DS_OK ? ds_h5md_write_frame(w, s) : DS_OK;
    tmp_of(tmp, sizeof tmp, fx.path);
    fx.tmp_during = exists(tmp);
    fx.final_during = exists(fx.path);
    fx.sm = made_up_summary();
    fx.close_st = fx.create_st == DS_OK ? ds_h5md_close(w, &fx.sm, DS_STOP_FINISHED, 1) : DS_OK;
    ds_swarm_free(s);
    fx.file = exists(fx.path) ? H5Fopen(fx.path, H5F_ACC_RDONLY, H5P_DEFAULT) : H5I_INVALID_HID;
    return 0;
}

/* ---------------------------------------------------------------- reading helpers */

/* Opens dataset `path` and checks its class, element size, rank and dimensions. */
static int check_dataset(const char *path, H5T_class_t cls, size_t size, int rank,
                         const hsize_t *dims) {
    hid_t d = H5Dopen2(fx.file, path, H5P_DEFAULT);
    hid_t t = H5I_INVALID_HID, sp = H5I_INVALID_HID;
    hsize_t got[4];
    int r = 0;
    if (d < 0)
        return fail("%s: missing", path);
    t = H5Dget_type(d);
    sp = H5Dget_space(d);
    if (H5Tget_class(t) != cls || H5Tget_size(t) != size)
        r = fail("%s: wrong type (class %d, size %zu)", path, (int)H5Tget_class(t), H5Tget_size(t));
    else if (H5Sget_simple_extent_ndims(sp) != rank)
        r = fail("%s: rank %d, expected %d", path, H5Sget_simple_extent_ndims(sp), rank);
    else {
        H5Sget_simple_extent_dims(sp, got, NULL);
        for (int k = 0; k < rank && !r; k++)
            if (got[k] != dims[k])
                r = fail("%s: dimension %d is %llu, expected %llu", path, k,
                         (unsigned long long)got[k], (unsigned long long)dims[k]);
    }
    H5Sclose(sp);
    H5Tclose(t);
    H5Dclose(d);
    return r;
}

/* Checks that dataset `path` is extendible along frames, chunked as given, and filtered by
 * shuffle then deflate (issue 26: the file's size; readers need nothing but zlib). */
static int check_series_storage(const char *path, int rank, const hsize_t *chunk) {
    hid_t d = H5Dopen2(fx.file, path, H5P_DEFAULT);
    hid_t sp, dcpl;
    hsize_t maxdims[4], got[4];
    int r = 0;
    if (d < 0)
        return fail("%s: missing", path);
    sp = H5Dget_space(d);
    dcpl = H5Dget_create_plist(d);
    H5Sget_simple_extent_dims(sp, NULL, maxdims);
    if (maxdims[0] != H5S_UNLIMITED)
        r = fail("%s: first dimension not unlimited", path);
    else if (H5Pget_layout(dcpl) != H5D_CHUNKED || H5Pget_chunk(dcpl, 4, got) != rank)
        r = fail("%s: not chunked with rank %d", path, rank);
    else if (H5Pget_nfilters(dcpl) != 2 ||
             H5Pget_filter2(dcpl, 0, NULL, NULL, NULL, 0, NULL, NULL) != H5Z_FILTER_SHUFFLE ||
             H5Pget_filter2(dcpl, 1, NULL, NULL, NULL, 0, NULL, NULL) != H5Z_FILTER_DEFLATE)
        r = fail("%s: not shuffle then deflate", path);
    else
        for (int k = 0; k < rank && !r; k++)
            if (got[k] != chunk[k])
                r = fail("%s: chunk dimension %d is %llu, expected %llu", path, k,
                         (unsigned long long)got[k], (unsigned long long)chunk[k]);
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Dclose(d);
    return r;
}

static int read_dataset(const char *path, hid_t mtype, void *buf) {
    hid_t d = H5Dopen2(fx.file, path, H5P_DEFAULT);
    int r = 0;
    if (d < 0)
        return fail("%s: missing", path);
    if (H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
        r = fail("%s: read failed", path);
    H5Dclose(d);
    return r;
}

/* Reads attribute `name` of object `obj`, checking its class and element count (0: scalar). */
static int read_attr(const char *obj, const char *name, H5T_class_t cls, hsize_t count, hid_t mtype,
                     void *buf) {
    hid_t a = H5Aopen_by_name(fx.file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    hid_t t, sp;
    int r = 0;
    if (a < 0)
        return fail("%s@%s: missing", obj, name);
    t = H5Aget_type(a);
    sp = H5Aget_space(a);
    if (H5Tget_class(t) != cls)
        r = fail("%s@%s: class %d, expected %d", obj, name, (int)H5Tget_class(t), (int)cls);
    else if (count == 0 && H5Sget_simple_extent_type(sp) != H5S_SCALAR)
        r = fail("%s@%s: not scalar", obj, name);
    else if (count > 0 && (H5Sget_simple_extent_ndims(sp) != 1 ||
                           (hsize_t)H5Sget_simple_extent_npoints(sp) != count))
        r = fail("%s@%s: not a vector of %llu", obj, name, (unsigned long long)count);
    else if (H5Aread(a, mtype, buf) < 0)
        r = fail("%s@%s: read failed", obj, name);
    H5Sclose(sp);
    H5Tclose(t);
    H5Aclose(a);
    return r;
}

static int attr_double(const char *obj, const char *name, double want) {
    double v;
    if (read_attr(obj, name, H5T_FLOAT, 0, H5T_NATIVE_DOUBLE, &v))
        return 1;
    if (memcmp(&v, &want, sizeof v) != 0)
        return fail("%s@%s = %.17g, expected %.17g", obj, name, v, want);
    return 0;
}

static int attr_int(const char *obj, const char *name, long long want) {
    long long v;
    if (read_attr(obj, name, H5T_INTEGER, 0, H5T_NATIVE_LLONG, &v))
        return 1;
    if (v != want)
        return fail("%s@%s = %lld, expected %lld", obj, name, v, want);
    return 0;
}

static int attr_u64(const char *obj, const char *name, uint64_t want) {
    uint64_t v;
    if (read_attr(obj, name, H5T_INTEGER, 0, H5T_NATIVE_UINT64, &v))
        return 1;
    if (v != want)
        return fail("%s@%s = %llu, expected %llu", obj, name, (unsigned long long)v,
                    (unsigned long long)want);
    return 0;
}

/* A variable-length UTF-8 string attribute (h5py returns str for it, bytes for a fixed-length
 * one), element k of count (count 0: scalar). */
static int attr_string(const char *obj, const char *name, hsize_t count, hsize_t k,
                       const char *want) {
    hid_t a = H5Aopen_by_name(fx.file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0)
        return fail("%s@%s: missing", obj, name);
    hid_t t = H5Aget_type(a);
    int vlen = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 &&
               H5Tget_cset(t) == H5T_CSET_UTF8;
    H5Tclose(t);
    H5Aclose(a);
    if (!vlen)
        return fail("%s@%s: not a variable-length UTF-8 string", obj, name);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5T_CSET_UTF8);
    char *got[4] = {NULL, NULL, NULL, NULL};
    int r = 0;
    if (count > 4)
        r = fail("%s@%s: at most 4 strings here", obj, name);
    else if (read_attr(obj, name, H5T_STRING, count, mt, got))
        r = 1;
    else if (!got[k] || strcmp(got[k], want) != 0)
        r = fail("%s@%s[%llu] = \"%s\", expected \"%s\"", obj, name, (unsigned long long)k,
                 got[k] ? got[k] : "(null)", want);
    for (int q = 0; q < 4; q++)
        if (got[q])
            H5free_memory(got[q]);
    H5Tclose(mt);
    return r;
}

/* The object address behind a path, to tell hard links to one dataset apart from copies. */
static int object_id(const char *path, unsigned char out[16]) {
    memset(out, 0, 16);
#if H5_VERSION_GE(1, 12, 0)
    H5O_info2_t info;
    if (H5Oget_info_by_name3(fx.file, path, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
        return fail("%s: missing", path);
    memcpy(out, &info.token, sizeof info.token < 16 ? sizeof info.token : 16);
#else
    H5O_info_t info;
    if (H5Oget_info_by_name2(fx.file, path, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
        return fail("%s: missing", path);
    memcpy(out, &info.addr, sizeof info.addr);
#endif
    return 0;
}

/* ---------------------------------------------------------------- cases on the fixture file */

static int case_create_write(void) {
    if (fx.create_st != DS_OK)
        return fail("ds_h5md_create: %s", ds_strerror(fx.create_st));
    if (fx.write_st != DS_OK)
        return fail("stepping or ds_h5md_write_frame: %s", ds_strerror(fx.write_st));
    if (fx.dup_st != DS_OK)
        return fail("a frame at the same step: %s", ds_strerror(fx.dup_st));
    return 0;
}

static int case_tmp_while_open(void) {
    if (!fx.tmp_during)
        return fail("no .tmp file while writing");
    if (fx.final_during)
        return fail("the final name existed before close");
    return 0;
}

static int case_close_renames(void) {
    char tmp[4200];
    tmp_of(tmp, sizeof tmp, fx.path);
    if (fx.close_st != DS_OK)
        return fail("ds_h5md_close: %s", ds_strerror(fx.close_st));
    if (exists(tmp))
        return fail("%s left after close", tmp);
    if (fx.file < 0)
        return fail("cannot open %s", fx.path);
    return 0;
}

static int case_h5md_group(void) {
    int v[2] = {-1, -1};
    if (read_attr("/h5md", "version", H5T_INTEGER, 2, H5T_NATIVE_INT, v))
        return 1;
    if (v[0] != 1 || v[1] != 0)
        return fail("h5md version {%d, %d}", v[0], v[1]);
    const char *user = getenv("USER");
    if (attr_string("/h5md/author", "name", 0, 0, user && *user ? user : "delayswarm user") ||
        attr_string("/h5md/creator", "name", 0, 0, "delayswarm") ||
        attr_string("/h5md/creator", "version", 0, 0, ds_version_string()))
        return 1;
    return 0;
}

static int case_box(void) {
    if (attr_int("/particles/swarm/box", "dimension", 2) ||
        attr_string("/particles/swarm/box", "boundary", 2, 0, "none") ||
        attr_string("/particles/swarm/box", "boundary", 2, 1, "none"))
        return 1;
    return 0;
}

static int check_element(const char *group, int rank, const hsize_t *shape, const hsize_t *chunk) {
    char path[256];
    const hsize_t frames[1] = {NFRAMES}, clock_chunk[1] = {64};
    snprintf(path, sizeof path, "%s/step", group);
    if (check_dataset(path, H5T_INTEGER, 8, 1, frames) ||
        check_series_storage(path, 1, clock_chunk))
        return 1;
    hid_t d = H5Dopen2(fx.file, path, H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    int is_signed = H5Tget_sign(t) == H5T_SGN_2;
    H5Tclose(t);
    H5Dclose(d);
    if (!is_signed)
        return fail("%s: not signed", path);
    snprintf(path, sizeof path, "%s/time", group);
    if (check_dataset(path, H5T_FLOAT, 8, 1, frames) || check_series_storage(path, 1, clock_chunk))
        return 1;
    snprintf(path, sizeof path, "%s/value", group);
    return check_dataset(path, H5T_FLOAT, 8, rank, shape) ||
           check_series_storage(path, rank, chunk);
}

/* Chunks of position and velocity hold 256 KiB of whole frames (N x 2 doubles each), at most
 * 1024 frames: for N = 5, 1024 (3276 fit). */
static int case_trajectory_layout(void) {
    const hsize_t shape[3] = {NFRAMES, N, 2}, chunk[3] = {1024, N, 2};
    return check_element("/particles/swarm/position", 3, shape, chunk) ||
           check_element("/particles/swarm/velocity", 3, shape, chunk);
}

static int case_step_time_values(void) {
    int64_t step[NFRAMES];
    double time[NFRAMES];
    if (read_dataset("/particles/swarm/position/step", H5T_NATIVE_INT64, step) ||
        read_dataset("/particles/swarm/position/time", H5T_NATIVE_DOUBLE, time))
        return 1;
    for (int f = 0; f < NFRAMES; f++) {
        if (step[f] != fx.step[f])
            return fail("step[%d] = %lld, expected %lld", f, (long long)step[f],
                        (long long)fx.step[f]);
        if (memcmp(&time[f], &fx.time[f], sizeof(double)) != 0)
            return fail("time[%d] = %.17g, expected %.17g", f, time[f], fx.time[f]);
    }
    if (fx.step[1] != STRIDE)
        return fail("the swarm reported step %lld after %d steps", (long long)fx.step[1], STRIDE);
    return 0;
}

static int case_positions(void) {
    double v[NFRAMES][N][2];
    if (read_dataset("/particles/swarm/position/value", H5T_NATIVE_DOUBLE, v))
        return 1;
    if (memcmp(v, fx.pos, sizeof v) != 0)
        return fail("positions differ from ds_swarm_positions");
    if (memcmp(fx.pos[0], fx.pos[NFRAMES - 1], sizeof fx.pos[0]) == 0)
        return fail("the agents did not move, so the comparison proves little");
    return 0;
}

static int case_velocities(void) {
    double v[NFRAMES][N][2];
    if (read_dataset("/particles/swarm/velocity/value", H5T_NATIVE_DOUBLE, v))
        return 1;
    if (memcmp(v, fx.vel, sizeof v) != 0)
        return fail("velocities differ from ds_swarm_velocities");
    return 0;
}

static int case_observables(void) {
    static const char *const names[N_OBS] = {"center_of_mass",   "center_of_mass_velocity",
                                             "mean_distance",    "polarization",
                                             "angular_momentum", "mean_speed"};
    static const int dim[N_OBS] = {2, 2, 1, 1, 1, 1};
    for (int k = 0; k < N_OBS; k++) {
        char group[128], path[160];
        double v[NFRAMES][2];
        const hsize_t shape[2] = {NFRAMES, 2}, chunk[2] = {64, 2};
        snprintf(group, sizeof group, "/observables/%s", names[k]);
        if (check_element(group, dim[k], shape, chunk))
            return 1;
        snprintf(path, sizeof path, "%s/value", group);
        if (read_dataset(path, H5T_NATIVE_DOUBLE, v))
            return 1;
        for (int f = 0; f < NFRAMES; f++) {
            const ds_observables *o = &fx.obs[f];
            const double *want[N_OBS] = {o->com,           o->com_vel,           &o->mean_distance,
                                         &o->polarization, &o->angular_momentum, &o->mean_speed};
            const double *got = dim[k] == 2 ? v[f] : &v[0][0] + f;
            if (memcmp(got, want[k], (size_t)dim[k] * sizeof(double)) != 0)
                return fail("%s frame %d differs from ds_swarm_observe", names[k], f);
        }
    }
    return 0;
}

/* The stored mean distance must be the documented (1/N) sum |r_i - R| of the stored frame. */
static int case_observables_match_frames(void) {
    double pos[NFRAMES][N][2], md[NFRAMES], com[NFRAMES][2];
    if (read_dataset("/particles/swarm/position/value", H5T_NATIVE_DOUBLE, pos) ||
        read_dataset("/observables/mean_distance/value", H5T_NATIVE_DOUBLE, md) ||
        read_dataset("/observables/center_of_mass/value", H5T_NATIVE_DOUBLE, com))
        return 1;
    for (int f = 0; f < NFRAMES; f++) {
        double r[2] = {0, 0}, d = 0;
        for (int i = 0; i < N; i++)
            for (int c = 0; c < 2; c++)
                r[c] += pos[f][i][c] / N;
        for (int i = 0; i < N; i++)
            d += hypot(pos[f][i][0] - r[0], pos[f][i][1] - r[1]) / N;
        if (fabs(r[0] - com[f][0]) > 1e-12 || fabs(r[1] - com[f][1]) > 1e-12)
            return fail("frame %d: centre of mass (%g, %g), from positions (%g, %g)", f, com[f][0],
                        com[f][1], r[0], r[1]);
        if (fabs(d - md[f]) > 1e-12 * (1 + d))
            return fail("frame %d: mean_distance %.17g, from positions %.17g", f, md[f], d);
    }
    return 0;
}

static int case_shared_clock(void) {
    static const char *const groups[] = {"/particles/swarm/velocity",
                                         "/observables/center_of_mass",
                                         "/observables/center_of_mass_velocity",
                                         "/observables/mean_distance",
                                         "/observables/polarization",
                                         "/observables/angular_momentum",
                                         "/observables/mean_speed"};
    unsigned char step0[16], time0[16], id[16];
    if (object_id("/particles/swarm/position/step", step0) ||
        object_id("/particles/swarm/position/time", time0))
        return 1;
    for (size_t k = 0; k < sizeof groups / sizeof groups[0]; k++) {
        char path[160];
        snprintf(path, sizeof path, "%s/step", groups[k]);
        if (object_id(path, id))
            return 1;
        if (memcmp(id, step0, 16) != 0)
            return fail("%s is not a hard link to position/step", path);
        snprintf(path, sizeof path, "%s/time", groups[k]);
        if (object_id(path, id))
            return 1;
        if (memcmp(id, time0, 16) != 0)
            return fail("%s is not a hard link to position/time", path);
    }
    return 0;
}

static const char *kind_name(ds_delay_kind k) {
    return k == DS_DELAY_FIXED ? "fixed" : k == DS_DELAY_MATRIX ? "matrix" : "truncated_gaussian";
}

static const char *history_name(ds_history_kind k) {
    return k == DS_HISTORY_CONSTANT ? "constant" : k == DS_HISTORY_LINEAR ? "linear" : "callback";
}

/* The window as the summary used it, not the -1 of "automatic" (issue 26), and the flag that
 * says the rule chose it. The fixture leaves the window automatic. */
static int case_window(const char *g, const ds_params *p) {
    if (!(p->window_t1 < 0.0) || !(fx.sm.t1 >= 0.0) || !(fx.sm.t2 > fx.sm.t1))
        return fail("the fixture's window is not automatic (t1 %g), or its summary's is empty",
                    p->window_t1);
    return attr_double(g, "window_t1", fx.sm.t1) || attr_double(g, "window_t2", fx.sm.t2) ||
           attr_int(g, "window_automatic", 1);
}

static int case_parameters(void) {
    const ds_params *p = &fx.params;
    const char *g = "/parameters";
    if (p->n != N || p->dt != 0.05 || p->delay.sigma != 0.3)
        return fail("ds_swarm_params does not reflect the parameters given");
    return attr_u64(g, "n", p->n) || attr_double(g, "a", p->a) ||
           attr_string(g, "delay_kind", 0, 0, kind_name(p->delay.kind)) ||
           attr_double(g, "mu", p->delay.mu) || attr_double(g, "sigma", p->delay.sigma) ||
           attr_double(g, "delay_min", p->delay.lower) ||
           attr_double(g, "delay_max", p->delay.upper) ||
           attr_int(g, "allow_asymmetric", p->allow_asymmetric) || attr_double(g, "dt", p->dt) ||
           attr_u64(g, "seed", p->seed) || attr_u64(g, "delay_seed", p->delay_seed) ||
           attr_double(g, "box", p->box) ||
           attr_string(g, "history", 0, 0, history_name(p->history)) || case_window(g, p) ||
           attr_int(g, "threads", p->threads) || attr_u64(g, "max_memory", p->max_memory) ||
           attr_int(g, "format_version", DS_FORMAT_VERSION) ||
           attr_string(g, "code_version", 0, 0, ds_version_string()) ||
           attr_double(g, "delay_mean_sample", fx.delay_mean);
}

static int case_delays(void) {
    const hsize_t dims[2] = {N, N};
    double d[N][N];
    if (check_dataset("/parameters/delays", H5T_FLOAT, 8, 2, dims) ||
        read_dataset("/parameters/delays", H5T_NATIVE_DOUBLE, d))
        return 1;
    if (memcmp(d, fx.delays, sizeof d) != 0)
        return fail("delays differ from ds_swarm_delay");
    if (fx.delays[0][1] == fx.delays[0][2] && fx.delays[0][2] == fx.delays[1][2])
        return fail("the delays are all equal, so the comparison proves little");
    return 0;
}

static int case_summary(void) {
    const char *g = "/summary";
    const ds_summary *sm = &fx.sm;
    double cv[2];
    if (read_attr(g, "com_vel_mean", H5T_FLOAT, 2, H5T_NATIVE_DOUBLE, cv))
        return 1;
    if (cv[0] != sm->com_vel_mean[0] || cv[1] != sm->com_vel_mean[1])
        return fail("com_vel_mean (%g, %g)", cv[0], cv[1]);
    return attr_string(g, "stop_reason", 0, 0, "finished") ||
           attr_double(g, "final_time", fx.time[NFRAMES - 1]) ||
           attr_u64(g, "steps", (uint64_t)fx.step[NFRAMES - 1]) || attr_u64(g, "frames", NFRAMES) ||
           attr_double(g, "window_t1", sm->t1) || attr_double(g, "window_t2", sm->t2) ||
           attr_u64(g, "samples", sm->samples) ||
           attr_double(g, "mean_distance", sm->mean_distance) ||
           attr_double(g, "com_speed", sm->com_speed) ||
           attr_double(g, "polarization", sm->polarization) ||
           attr_double(g, "angular_momentum", sm->angular_momentum) ||
           attr_double(g, "mean_speed", sm->mean_speed) || attr_string(g, "state", 0, 0, "ring");
}

/* ---------------------------------------------------------------- cases with their own files */

static int case_keep_zero(void) {
    char path[128], tmp[160];
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    ds_status st;
    int r = 0;
    join(path, sizeof path, fx.dir, "dropped.h5");
    tmp_of(tmp, sizeof tmp, path);
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    st = ds_h5md_create(path, s, &w);
    if (st == DS_OK)
        st = ds_h5md_write_frame(w, s);
    if (st != DS_OK)
        r = fail("create or write: %s", ds_strerror(st));
    else if ((st = ds_h5md_close(w, NULL, DS_STOP_INTERRUPTED, 0)) != DS_OK)
        r = fail("ds_h5md_close(keep = 0): %s", ds_strerror(st));
    else if (exists(path) || exists(tmp))
        r = fail("a file is left after close with keep = 0");
    ds_swarm_free(s);
    return r;
}

static int case_free_live(void) {
    char path[128], tmp[160];
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    int r = 0;
    ds_h5md_free(NULL);
    join(path, sizeof path, fx.dir, "freed.h5");
    tmp_of(tmp, sizeof tmp, path);
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    if (ds_h5md_create(path, s, &w) != DS_OK || ds_h5md_write_frame(w, s) != DS_OK)
        r = fail("create or write failed");
    ds_h5md_free(w);
    if (!r && (exists(path) || exists(tmp)))
        r = fail("a file is left after ds_h5md_free");
    ds_swarm_free(s);
    return r;
}

static int case_unwritable(void) {
    const char *path = "/nonexistent/dir/x.h5";
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = (ds_h5md *)&p; /* must come back NULL */
    ds_status st;
    int r = 0;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    st = ds_h5md_create(path, s, &w);
    if (st != DS_ERR_IO)
        r = fail("returned %s, expected DS_ERR_IO", ds_strerror(st));
    else if (w != NULL)
        r = fail("*out not NULL after failure");
    else if (exists(path) || exists("/nonexistent/dir/x.h5.tmp"))
        r = fail("a file appeared");
    ds_swarm_free(s);
    return r;
}

static int case_invalid_arguments(void) {
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    char path[128];
    int r = 0;
    join(path, sizeof path, fx.dir, "invalid.h5");
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    if (ds_h5md_create(NULL, s, &w) != DS_ERR_INVALID ||
        ds_h5md_create(path, NULL, &w) != DS_ERR_INVALID ||
        ds_h5md_create(path, s, NULL) != DS_ERR_INVALID ||
        ds_h5md_create("", s, &w) != DS_ERR_INVALID)
        r = fail("ds_h5md_create accepted a NULL or empty argument");
    else if (ds_h5md_write_frame(NULL, s) != DS_ERR_INVALID)
        r = fail("ds_h5md_write_frame accepted NULL");
    else if (ds_h5md_close(NULL, NULL, DS_STOP_NONE, 1) != DS_ERR_INVALID)
        r = fail("ds_h5md_close accepted NULL");
    else if (exists(path))
        r = fail("a file appeared");
    ds_swarm_free(s);
    return r;
}

/* A swarm of another size cannot be appended to a writer, and an earlier step is refused. */
static int case_mismatched_swarm(void) {
    ds_params p = small_params(), q = small_params();
    ds_swarm *s = NULL, *t = NULL;
    ds_h5md *w = NULL;
    char path[128];
    int r = 0;
    join(path, sizeof path, fx.dir, "mismatch.h5");
    q.n = N + 1;
    if (ds_swarm_create(&p, &s) != DS_OK || ds_swarm_create(&q, &t) != DS_OK) {
        ds_swarm_free(s);
        return fail("ds_swarm_create");
    }
    if (ds_h5md_create(path, s, &w) != DS_OK)
        r = fail("ds_h5md_create");
    else if (ds_h5md_write_frame(w, t) != DS_ERR_INVALID)
        r = fail("accepted a swarm of another size");
    else if (ds_swarm_step(s) != DS_OK || ds_h5md_write_frame(w, s) != DS_OK)
        r = fail("a frame after one step failed");
    else if (ds_h5md_write_frame(w, t) != DS_ERR_INVALID)
        r = fail("accepted a swarm of another size after a frame");
    else {
        /* q differs only in n, so a fresh swarm of p is at step 0, before the written frame. */
        ds_swarm *u = NULL;
        if (ds_swarm_create(&p, &u) != DS_OK)
            r = fail("ds_swarm_create");
        else if (ds_h5md_write_frame(w, u) != DS_ERR_STATE)
            r = fail("accepted a frame at an earlier step");
        ds_swarm_free(u);
    }
    ds_h5md_free(w);
    if (exists(path))
        r = r ? r : fail("a file was left");
    ds_swarm_free(t);
    ds_swarm_free(s);
    return r;
}

static int handler_calls;

static herr_t counting_handler(hid_t estack, void *data) {
    (void)estack;
    (void)data;
    handler_calls++;
    return 0;
}

/* The writer's HDF5 failures must neither reach the caller's handler nor replace it. */
static int case_error_handler(void) {
    H5E_auto2_t prev_fn = NULL, fn = NULL;
    void *prev_data = NULL, *data = NULL;
    int marker = 0, r = 0;
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    H5Eget_auto2(H5E_DEFAULT, &prev_fn, &prev_data);
    H5Eset_auto2(H5E_DEFAULT, counting_handler, &marker);
    handler_calls = 0;
    if (ds_h5md_create("/nonexistent/dir/x.h5", s, &w) != DS_ERR_IO)
        r = fail("expected DS_ERR_IO");
    else if (handler_calls != 0)
        r = fail("the caller's error handler was called %d times", handler_calls);
    H5Eget_auto2(H5E_DEFAULT, &fn, &data);
    if (!r && (fn != counting_handler || data != &marker))
        r = fail("the caller's error handler was not restored");
    if (!r && H5Fopen("/nonexistent/dir/y.h5", H5F_ACC_RDONLY, H5P_DEFAULT) >= 0)
        r = fail("opening a missing file succeeded");
    if (!r && handler_calls == 0)
        r = fail("the handler is not called even by a direct failure; the check proves nothing");
    H5Eset_auto2(H5E_DEFAULT, prev_fn, prev_data);
    ds_swarm_free(s);
    return r;
}

/* A file already under the final name stays intact until close replaces it. */
static int case_replace_existing(void) {
    char path[128];
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    FILE *f;
    char buf[16] = {0};
    int r = 0;
    join(path, sizeof path, fx.dir, "existing.h5");
    f = fopen(path, "w");
    if (!f)
        return fail("cannot write %s", path);
    fputs("old contents", f);
    fclose(f);
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create");
    if (ds_h5md_create(path, s, &w) != DS_OK || ds_h5md_write_frame(w, s) != DS_OK) {
        ds_h5md_free(w);
        ds_swarm_free(s);
        return fail("create or write failed");
    }
    f = fopen(path, "r");
    if (!f || !fgets(buf, sizeof buf, f) || strcmp(buf, "old contents") != 0)
        r = fail("the old file changed before close");
    if (f)
        fclose(f);
    /* Without a summary the file must still be complete. */
    if (ds_h5md_close(w, NULL, DS_STOP_DIVERGED, 1) != DS_OK)
        r = r ? r : fail("ds_h5md_close failed");
    else if (!r && H5Fis_hdf5(path) <= 0)
        r = fail("the old file was not replaced");
    if (!r) {
        hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        hid_t saved = fx.file;
        fx.file = file;
        r = attr_string("/summary", "stop_reason", 0, 0, "diverged") ||
            attr_u64("/summary", "frames", 1);
        if (!r && H5Aexists_by_name(file, "/summary", "state", H5P_DEFAULT) != 0)
            r = fail("a state was written without a summary");
        fx.file = saved;
        H5Fclose(file);
    }
    remove(path);
    ds_swarm_free(s);
    return r;
}

/* Large enough that the delay matrix goes out in several row blocks. */
static int case_big_delays(void) {
    char path[128];
    ds_params p = small_params();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    double *d = NULL;
    hid_t file = H5I_INVALID_HID, ds = H5I_INVALID_HID;
    int r = 0;
    p.n = N_BIG;
    join(path, sizeof path, fx.dir, "big.h5");
    if (ds_swarm_create(&p, &s) != DS_OK)
        return fail("ds_swarm_create with n = %d", N_BIG);
    d = malloc(sizeof(double) * N_BIG * N_BIG);
    if (!d)
        r = fail("out of memory");
    else if (ds_h5md_create(path, s, &w) != DS_OK || ds_h5md_write_frame(w, s) != DS_OK ||
             ds_h5md_close(w, NULL, DS_STOP_FINISHED, 1) != DS_OK)
        r = fail("writing failed");
    else if ((file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0 ||
             (ds = H5Dopen2(file, "/parameters/delays", H5P_DEFAULT)) < 0 ||
             H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d) < 0)
        r = fail("reading /parameters/delays failed");
    for (size_t i = 0; !r && i < N_BIG; i++)
        for (size_t j = 0; !r && j < N_BIG; j++) {
            double want = ds_swarm_delay(s, i, j);
            if (memcmp(&d[i * N_BIG + j], &want, sizeof want) != 0)
                r = fail("delays[%zu][%zu] = %.17g, expected %.17g", i, j, d[i * N_BIG + j], want);
        }
    if (ds >= 0)
        H5Dclose(ds);
    if (file >= 0)
        H5Fclose(file);
    remove(path);
    free(d);
    ds_swarm_free(s);
    return r;
}

/* ---------------------------------------------------------------- diverged runs */

typedef struct {
    ds_h5md *w;
    uint64_t every;
    ds_status st;
} every_ctx;

/* A frame every `every` steps, as the command line writes them. */
static int every_frame(void *vctx, const ds_swarm *s) {
    every_ctx *c = vctx;
    if (ds_swarm_step_count(s) % c->every == 0)
        c->st = ds_h5md_write_frame(c->w, s);
    return c->st != DS_OK;
}

/* A run that diverges, written with a frame every `every` steps and then the final state: the
 * summary's time and steps are those of the divergence, whether or not `every` divides the
 * divergence step (the callback is not called after the diverging step, so the final frame is
 * the caller's to write), and the reader opens it, non-finite frames included. */
static int diverged_run(uint64_t every, uint64_t *k_div) {
    char path[128];
    join(path, sizeof path, fx.dir, "diverged.h5");
    ds_params p = small_params();
    p.a = 1e6; /* a step of 0.05 at this coupling overflows within a few dozen steps */
    ds_swarm *s = NULL;
    every_ctx c = {NULL, every, DS_OK};
    ds_stop_reason stop = DS_STOP_NONE;
    if (ds_swarm_create(&p, &s) != DS_OK || ds_h5md_create(path, s, &c.w) != DS_OK ||
        ds_h5md_write_frame(c.w, s) != DS_OK)
        return fail("set-up");
    ds_status st = ds_swarm_integrate(s, 100.0, every_frame, &c, &stop);
    ds_status fst = ds_h5md_write_frame(c.w, s); /* the state at divergence */
    ds_summary sm;
    ds_swarm_summary(s, NULL, &sm);
    ds_status cst = ds_h5md_close(c.w, &sm, stop, 1);
    *k_div = ds_swarm_step_count(s);
    double t_div = ds_swarm_time(s);
    ds_swarm_free(s);
    if (st != DS_OK || stop != DS_STOP_DIVERGED || c.st != DS_OK || fst != DS_OK || cst != DS_OK)
        return fail("integrate %s (%s), frames %s/%s, close %s", ds_strerror(st),
                    ds_stop_reason_name(stop), ds_strerror(c.st), ds_strerror(fst),
                    ds_strerror(cst));
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), a;
    double final_time = NAN;
    uint64_t steps = 0;
    if (f < 0)
        return fail("cannot reopen");
    a = H5Aopen_by_name(f, "/summary", "final_time", H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &final_time);
    H5Aclose(a);
    a = H5Aopen_by_name(f, "/summary", "steps", H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_UINT64, &steps);
    H5Aclose(a);
    H5Fclose(f);
    if (final_time != t_div || steps != *k_div)
        return fail("summary final_time %.17g steps %llu, diverged at %.17g step %llu", final_time,
                    (unsigned long long)steps, t_div, (unsigned long long)*k_div);
    ds_trajectory *t = NULL;
    st = ds_trajectory_open(path, &t);
    if (st != DS_OK)
        return fail("ds_trajectory_open: %s", ds_strerror(st));
    size_t nf = ds_trajectory_frames(t), n = ds_trajectory_n(t);
    double pos[2 * 50], vel[2 * 50];
    int finite = 1;
    st = ds_trajectory_read(t, nf - 1, pos, vel);
    for (size_t q = 0; q < 2 * n; q++)
        finite &= isfinite(pos[q]) && isfinite(vel[q]);
    double tl = ds_trajectory_time(t, nf - 1);
    ds_trajectory_free(t);
    remove(path);
    if (st != DS_OK || finite || tl != t_div || nf != *k_div / every + 1 + (*k_div % every != 0))
        return fail("last frame: %s, finite %d, time %g (want %g), %zu frames", ds_strerror(st),
                    finite, tl, t_div, nf);
    return 0;
}

static int case_diverged(void) {
    uint64_t k_div = 0;
    if (diverged_run(1000, &k_div)) /* every > the run: the final frame alone after the first */
        return 1;
    /* every = the divergence step itself, and a divisor of it: the cases the command line
     * got wrong. */
    if (k_div < 2 || diverged_run(k_div, &k_div) || diverged_run(1, &k_div))
        return 1;
    return 0;
}

/* ---------------------------------------------------------------- disk full */

/* One check of the disk-full child: prints its failure, counts it. */
static int child_check(int cond, const char *what, ds_status st) {
    if (!cond)
        printf("#   disk full: %s (status %s)\n", what, ds_strerror(st));
    return !cond;
}

/* Run in a child on a 1 MB tmpfs: writes that do not fit fail with a status, leave nothing
 * under the final or the temporary name, and the process still exits normally (HDF5 1.10
 * crashed in its exit handler on a file whose close had failed). Returns the failed checks. */
static int disk_full_child(const char *dir) {
    char path[256], tmp[300];
    int bad = 0;
    join(path, sizeof path, dir, "traj.h5");
    tmp_of(tmp, sizeof tmp, path);
    ds_params p = small_params();
    p.n = 50;
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    ds_swarm_create(&p, &s);
    ds_status st = ds_h5md_create(path, s, &w), wst = DS_OK;
    bad += child_check(st == DS_OK, "create on the empty disk", st);
    for (int f = 0; f < 100000 && st == DS_OK && wst == DS_OK; f++) /* 1.6 kB a frame */
        if ((wst = ds_swarm_step(s)) == DS_OK)
            wst = ds_h5md_write_frame(w, s);
    bad += child_check(wst != DS_OK, "a frame failed to write", wst);
    ds_summary sm = made_up_summary();
    st = w ? ds_h5md_close(w, &sm, DS_STOP_FINISHED, 1) : DS_ERR_STATE;
    bad += child_check(st != DS_OK, "close reports the failure", st);
    bad += child_check(!exists(path) && !exists(tmp), "nothing left after the trajectory", st);
    ds_swarm_free(s);
    /* A delay matrix of 2000^2 doubles (32 MB) cannot fit: create fails, nothing left. */
    p.n = 2000;
    ds_swarm_create(&p, &s);
    w = NULL;
    st = ds_h5md_create(path, s, &w);
    bad += child_check(st != DS_OK && w == NULL && !exists(path) && !exists(tmp),
                       "create with a 32 MB delay matrix fails, nothing left", st);
    ds_swarm_free(s);
    /* 50,000 mean-field samples, 2 MB. */
    ds_meanfield_params mp = ds_meanfield_params_default();
    ds_meanfield *m = NULL;
    ds_meanfield_create(&mp, 500.0, &m);
    ds_meanfield_integrate(m, NULL);
    join(path, sizeof path, dir, "mf.h5");
    tmp_of(tmp, sizeof tmp, path);
    st = ds_meanfield_write_h5(m, path, 1);
    bad += child_check(st != DS_OK && !exists(path) && !exists(tmp),
                       "mean-field file fails, nothing left", st);
    ds_meanfield_free(m);
    return bad;
}

/* argv[0], for the disk-full test to start itself again. */
static const char *self_path = "./test_h5md";

static int case_disk_full(void) {
    char dir[128];
    if (geteuid() != 0) {
        printf("#   disk full: skipped, needs root to mount a 1 MB tmpfs\n");
        return 0;
    }
    join(dir, sizeof dir, fx.dir, "full");
    if (mkdir(dir, 0700) != 0 || mount("tmpfs", dir, "tmpfs", 0, "size=1m") != 0) {
        printf("#   disk full: skipped, cannot mount a tmpfs on %s\n", dir);
        rmdir(dir);
        return 0;
    }
    /* A fresh process (libgomp's threads do not survive fork), which returns from main so that
     * HDF5's exit handler runs. */
    char cmd[600], supp[160];
    /* HDF5 1.10 leaks the blocks of a write that failed (its own mallocs, about 50 kB): not
     * ours to fix, so a sanitizer build's leak check is told to ignore them in the child. */
    join(supp, sizeof supp, fx.dir, "lsan.supp");
    FILE *sf = fopen(supp, "w");
    if (sf) {
        fputs("leak:libhdf5\n", sf);
        fclose(sf);
    }
    /* This program by the name it was started with (not /proc/self/exe, which under valgrind is
     * valgrind's tool); the child runs natively. */
    snprintf(cmd, sizeof cmd,
             "LSAN_OPTIONS=\"$LSAN_OPTIONS:suppressions=%s\" '%s' --disk-full-child %s", supp,
             self_path, dir);
    fflush(stdout);
    int ws = system(cmd), r = 0;
    if (ws == -1 || !WIFEXITED(ws))
        r = fail("the child did not exit normally (wait status %d)", ws);
    else if (WEXITSTATUS(ws) > 128)
        r = fail("the child was killed by signal %d", WEXITSTATUS(ws) - 128);
    else if (WEXITSTATUS(ws) != 0)
        r = fail("%d checks failed in the child (see above)", WEXITSTATUS(ws));
    umount2(dir, MNT_DETACH);
    rmdir(dir);
    remove(supp);
    return r;
}

/* ---------------------------------------------------------------- driver */

static const struct {
    const char *name;
    int (*fn)(void);
    int needs_file; /* reads the fixture file */
} cases[] = {
    {"create and write frames", case_create_write, 0},
    {"only path.tmp exists while writing", case_tmp_while_open, 0},
    {"close renames path.tmp to path", case_close_renames, 0},
    {"/h5md version, author, creator", case_h5md_group, 1},
    {"/particles/swarm/box attributes", case_box, 1},
    {"position and velocity layout", case_trajectory_layout, 1},
    {"step and time values", case_step_time_values, 1},
    {"positions bit for bit", case_positions, 1},
    {"velocities bit for bit", case_velocities, 1},
    {"observables layout and values", case_observables, 1},
    {"observables agree with stored positions", case_observables_match_frames, 1},
    {"step and time are shared hard links", case_shared_clock, 1},
    {"/parameters attributes", case_parameters, 1},
    {"/parameters/delays", case_delays, 1},
    {"/summary attributes", case_summary, 1},
    {"close with keep = 0 leaves nothing", case_keep_zero, 0},
    {"ds_h5md_free(NULL) and of a live writer", case_free_live, 0},
    {"unwritable path gives DS_ERR_IO", case_unwritable, 0},
    {"invalid arguments", case_invalid_arguments, 0},
    {"mismatched swarm or earlier step", case_mismatched_swarm, 0},
    {"caller's HDF5 error handler untouched", case_error_handler, 0},
    {"existing file replaced only at close", case_replace_existing, 0},
    {"delay matrix in row blocks (n = 1000)", case_big_delays, 0},
    {"diverged run: summary time, frames readable", case_diverged, 0},
    {"disk full: statuses, nothing left, normal exit", case_disk_full, 0},
};

int main(int argc, char **argv) {
    self_path = argv[0];
    if (argc == 3 && strcmp(argv[1], "--disk-full-child") == 0)
        return disk_full_child(argv[2]);
    const char *keep = getenv("DS_H5MD_KEEP");
    const char *const scratch[] = {"run.h5",      "dropped.h5",  "freed.h5", "invalid.h5",
                                   "mismatch.h5", "existing.h5", "big.h5"};
    int passed = 0, failed = 0;
    snprintf(fx.dir, sizeof fx.dir, "/tmp/test_h5md.XXXXXX");
    if (!mkdtemp(fx.dir)) {
        printf("FAIL cannot make a scratch directory\n0 passed, 1 failed\n");
        return 1;
    }
    fx.keep_env = keep && *keep;
    if (fx.keep_env) {
        snprintf(fx.path, sizeof fx.path, "%s", keep);
        remove(fx.path);
    } else
        join(fx.path, sizeof fx.path, fx.dir, "run.h5");
    fx.file = H5I_INVALID_HID;
    why[0] = '\0';
    if (write_fixture()) {
        printf("FAIL fixture: %s\n", why);
        failed++;
    }
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        why[0] = '\0';
        if (fx.file < 0 && cases[k].needs_file) {
            printf("FAIL %s: no file to read\n", cases[k].name);
            failed++;
        } else if (cases[k].fn()) {
            printf("FAIL %s: %s\n", cases[k].name, why);
            failed++;
        } else {
            printf("ok   %s\n", cases[k].name);
            passed++;
        }
    }
    if (fx.file >= 0)
        H5Fclose(fx.file);
    for (size_t k = 0; k < sizeof scratch / sizeof scratch[0]; k++) {
        char path[128], tmp[160];
        join(path, sizeof path, fx.dir, scratch[k]);
        tmp_of(tmp, sizeof tmp, path);
        remove(path);
        remove(tmp);
    }
    rmdir(fx.dir);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
