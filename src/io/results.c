/*
 * results.c - results of sweeps: per-point aggregates with Wilson intervals, and the HDF5
 * results file (one compound record per run, one per point, the sweep's signature and its
 * resolved parameters) that shards, resumed sweeps and `delayswarm merge` all read and write.
 *
 * Every HDF5 object opened here is closed on every path (a failed write, a full disk), and HDF5's
 * own error printing is off for the duration of each call (h5util.h), so that a failure is one
 * status and nothing on stderr.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"

#include "h5util.h"
#include "atomic.h"
#include "records.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void ds_wilson_interval(uint64_t k, uint64_t n, double z, double *lo, double *hi) {
    if (n == 0) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    double nn = (double)n, p = (double)k / nn, z2 = z * z;
    double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
    double half = z * sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / (1.0 + z2 / nn);
    *lo = centre - half < 0.0 ? 0.0 : centre - half;
    *hi = centre + half > 1.0 ? 1.0 : centre + half;
    /* The interval contains p exactly at the ends, whatever the rounding. */
    if (k == 0)
        *lo = 0.0;
    if (k == n)
        *hi = 1.0;
}

static int cmp_run(const void *x, const void *y) {
    const ds_run_record *a = x, *b = y;
    return (a->run > b->run) - (a->run < b->run);
}

static int cmp_point(const void *x, const void *y) {
    const ds_run_record *a = x, *b = y;
    if (a->point != b->point)
        return (a->point > b->point) - (a->point < b->point);
    return (a->run > b->run) - (a->run < b->run);
}

/* The point's time in a regime over its exits from it, in run order (ds_point_summary). */
static double residence(const ds_run_record *r, size_t n, int ring) {
    double t = 0.0;
    uint64_t exits = 0;
    for (size_t q = 0; q < n; q++) {
        t += ring ? r[q].ring_time : r[q].compact_time;
        exits += ring ? r[q].ring_exits : r[q].compact_exits;
    }
    if (exits)
        return t / (double)exits;
    return t > 0.0 ? INFINITY : NAN;
}

ds_status ds_point_summaries(const ds_run_record *runs, size_t nruns, ds_point_summary **out,
                             size_t *npoints) {
    ds_status st = DS_ERR_NOMEM;
    ds_run_record *sorted = NULL;
    ds_point_summary *ps = NULL;
    *out = NULL;
    *npoints = 0;
    if (nruns == 0)
        return DS_OK;
    sorted = malloc(nruns * sizeof *sorted);
    ps = calloc(nruns, sizeof *ps);
    if (!sorted || !ps)
        goto cleanup;
    memcpy(sorted, runs, nruns * sizeof *sorted);
    qsort(sorted, nruns, sizeof *sorted, cmp_point);
    size_t np = 0;
    for (size_t q = 0; q < nruns;) {
        size_t e = q;
        while (e < nruns && sorted[e].point == sorted[q].point)
            e++;
        ds_point_summary *p = &ps[np++];
        p->point = sorted[q].point;
        p->n = sorted[q].n;
        p->a = sorted[q].a;
        p->mu = sorted[q].mu;
        p->sigma = sorted[q].sigma;
        p->runs = e - q;
        /* Two passes for the standard deviation, in run order, so the result is independent
         * of how the runs were produced. */
        double sum = 0.0;
        for (size_t r = q; r < e; r++) {
            int s = sorted[r].state;
            p->count[s >= 0 && s < 5 ? s : 0]++;
            sum += sorted[r].mean_distance;
        }
        p->md_mean = sum / (double)p->runs;
        double ss = 0.0;
        for (size_t r = q; r < e; r++)
            ss += (sorted[r].mean_distance - p->md_mean) * (sorted[r].mean_distance - p->md_mean);
        p->md_sd = p->runs > 1 ? sqrt(ss / (double)(p->runs - 1)) : 0.0;
        p->p_ring = (double)p->count[DS_STATE_RING] / (double)p->runs;
        ds_wilson_interval(p->count[DS_STATE_RING], p->runs, 1.959963984540054, &p->p_ring_lo,
                           &p->p_ring_hi);
        p->residence_ring = residence(sorted + q, e - q, 1);
        p->residence_compact = residence(sorted + q, e - q, 0);
        p->p_rot = (double)p->count[DS_STATE_ROTATING] / (double)p->runs;
        ds_wilson_interval(p->count[DS_STATE_ROTATING], p->runs, 1.959963984540054, &p->p_rot_lo,
                           &p->p_rot_hi);
        q = e;
    }
    *out = ps;
    *npoints = np;
    ps = NULL;
    st = DS_OK;
cleanup:
    free(sorted);
    free(ps);
    return st;
}

/* A one-dimensional dataset `name` of `count` elements of `type` under loc. */
static ds_status write_table(hid_t loc, const char *name, hid_t ftype, hid_t mtype,
                             const void *data, size_t count) {
    hsize_t dim = count;
    ds_status st = DS_ERR_EXTERNAL;
    hid_t sp = H5Screate_simple(1, &dim, NULL), d = H5I_INVALID_HID;
    if (sp >= 0)
        d = H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (d >= 0 && (count == 0 || H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0))
        st = DS_OK;
    if (d >= 0 && H5Dclose(d) < 0)
        st = DS_ERR_EXTERNAL;
    if (sp >= 0)
        H5Sclose(sp);
    return st;
}

static hid_t pv_type(ds__pv_kind kind, int file) {
    if (kind == DS__PV_U64)
        return file ? H5T_STD_U64LE : H5T_NATIVE_UINT64;
    return file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE;
}

/* A two-dimensional dataset rows x cols of doubles with a string attribute "columns". */
static ds_status write_matrix(hid_t loc, const ds__pvalue *p) {
    hsize_t dims[2] = {p->count / p->cols, p->cols};
    ds_status st = DS_ERR_EXTERNAL;
    hid_t sp = H5Screate_simple(2, dims, NULL), d = H5I_INVALID_HID;
    if (sp >= 0)
        d = H5Dcreate2(loc, p->name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (d >= 0 && (p->count == 0 ||
                   H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, p->values) >= 0))
        st = DS_OK;
    if (d >= 0 && p->columns)
        ds__h5_put_string(d, "columns", p->columns, &st);
    if (d >= 0 && H5Dclose(d) < 0)
        st = DS_ERR_EXTERNAL;
    if (sp >= 0)
        H5Sclose(sp);
    return st;
}

/* The group /sweep: each parameter as a dataset (axes, tables) or an attribute. */
static void write_params(hid_t file, const ds__pvalue *params, size_t nparams, ds_status *st) {
    hid_t g = H5I_INVALID_HID;
    if (nparams == 0)
        return;
    ds__h5_put_group(file, "sweep", &g, st);
    for (size_t k = 0; k < nparams && *st == DS_OK; k++) {
        const ds__pvalue *p = &params[k];
        hsize_t dim = p->count;
        if (p->kind == DS__PV_STR) {
            char *text = malloc(p->count + 1);
            if (!text) {
                *st = DS_ERR_NOMEM;
                break;
            }
            memcpy(text, p->values, p->count);
            text[p->count] = '\0';
            ds__h5_put_string(g, p->name, text, st);
            free(text);
        } else if (p->axis && p->cols > 0) {
            *st = write_matrix(g, p);
        } else if (p->axis) {
            *st = write_table(g, p->name, pv_type(p->kind, 1), pv_type(p->kind, 0), p->values,
                              p->count);
        } else {
            ds__h5_put_attr(g, p->name, pv_type(p->kind, 1), pv_type(p->kind, 0), 1, &dim,
                            p->values, st);
        }
    }
    if (g >= 0 && H5Gclose(g) < 0 && *st == DS_OK)
        *st = DS_ERR_EXTERNAL;
}

static void write_meta(hid_t file, const ds__results_meta *m, size_t nruns, ds_status *st) {
    char states[128], stops[128];
    snprintf(states, sizeof states, "0=%s 1=%s 2=%s 3=%s 4=%s", ds_state_name(0), ds_state_name(1),
             ds_state_name(2), ds_state_name(3), ds_state_name(4));
    snprintf(stops, sizeof stops, "0=%s 1=%s 2=%s 3=%s", ds_stop_reason_name(0),
             ds_stop_reason_name(1), ds_stop_reason_name(2), ds_stop_reason_name(3));
    ds__h5_put_string(file, "signature", m->signature, st);
    ds__h5_put_string(file, "description", m->description, st);
    ds__h5_put_string(file, "shard", m->shard[0] ? m->shard : "0/1", st);
    ds__h5_put_string(file, "code_version", ds_version_string(), st);
    ds__h5_put_string(file, "state_codes", states, st);
    ds__h5_put_string(file, "stop_codes", stops, st);
    ds__h5_put_u64(file, "format_version", DS_FORMAT_VERSION, st);
    ds__h5_put_u64(file, "total_runs", m->total_runs, st);
    ds__h5_put_u64(file, "runs_in_file", nruns, st);
}

/* The file is built in memory (HDF5's core driver, no backing store) and its image written with
 * stdio: a full disk then fails an fwrite/fsync/fclose that we check, instead of an H5Fclose that
 * leaves the file open for HDF5's exit handler to flush again (which crashed the process). */
static ds_status build_image(const ds_run_record *sorted, size_t nruns, const ds_point_summary *ps,
                             size_t np, const ds__results_meta *meta, const ds__pvalue *params,
                             size_t nparams, void **image, size_t *size) {
    ds_status st = DS_ERR_EXTERNAL;
    hid_t rt = H5I_INVALID_HID, pt = H5I_INVALID_HID, file = H5I_INVALID_HID;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    *image = NULL;
    if (fapl < 0 || H5Pset_fapl_core(fapl, (size_t)1 << 20, 0) < 0 ||
        (file = H5Fcreate("results.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) < 0)
        goto cleanup;
    rt = ds__record_h5_type(&ds__run_record_type);
    pt = ds__record_h5_type(&ds__point_record_type);
    if (rt < 0 || pt < 0)
        goto cleanup;
    st = write_table(file, "runs", rt, rt, sorted, nruns);
    if (st == DS_OK)
        st = write_table(file, "points", pt, pt, ps, np);
    write_meta(file, meta, nruns, &st);
    write_params(file, params, nparams, &st);
    ssize_t n = st == DS_OK && H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0
                    ? H5Fget_file_image(file, NULL, 0)
                    : -1;
    if (st == DS_OK && n <= 0)
        st = DS_ERR_EXTERNAL;
    if (st == DS_OK && !(*image = malloc((size_t)n)))
        st = DS_ERR_NOMEM;
    if (st == DS_OK && H5Fget_file_image(file, *image, (size_t)n) != n)
        st = DS_ERR_EXTERNAL;
    *size = st == DS_OK ? (size_t)n : 0;
cleanup:
    if (rt >= 0)
        H5Tclose(rt);
    if (pt >= 0)
        H5Tclose(pt);
    if (file >= 0 && H5Fclose(file) < 0 && st == DS_OK)
        st = DS_ERR_EXTERNAL;
    if (fapl >= 0)
        H5Pclose(fapl);
    if (st != DS_OK) {
        free(*image);
        *image = NULL;
    }
    return st;
}

static ds_status write_file(const char *tmp, const ds_run_record *sorted, size_t nruns,
                            const ds_point_summary *ps, size_t np, const ds__results_meta *meta,
                            const ds__pvalue *params, size_t nparams) {
    void *image = NULL;
    size_t size = 0;
    ds_status st = build_image(sorted, nruns, ps, np, meta, params, nparams, &image, &size);
    if (st != DS_OK)
        return st;
    FILE *f = fopen(tmp, "wb");
    int ok = f && fwrite(image, 1, size, f) == size && fflush(f) == 0 && fsync(fileno(f)) == 0;
    if (f && fclose(f) != 0)
        ok = 0;
    free(image);
    return ok ? DS_OK : DS_ERR_IO;
}

ds_status ds__results_write_params(const char *path, const ds_run_record *runs, size_t nruns,
                                   const ds__results_meta *meta, const ds__pvalue *params,
                                   size_t nparams) {
    ds_status st = DS_ERR_NOMEM;
    ds_run_record *sorted = NULL;
    ds_point_summary *ps = NULL;
    size_t np = 0;
    char *tmp = NULL;
    ds__h5_quiet q;
    if (!path || (!runs && nruns) || !meta || (!params && nparams))
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&q);
    sorted = malloc((nruns ? nruns : 1) * sizeof *sorted);
    tmp = ds__tmp_name(path);
    if (!sorted || !tmp)
        goto cleanup;
    if (nruns)
        memcpy(sorted, runs, nruns * sizeof *sorted);
    qsort(sorted, nruns, sizeof *sorted, cmp_run);
    if ((st = ds_point_summaries(sorted, nruns, &ps, &np)) != DS_OK)
        goto cleanup;
    st = write_file(tmp, sorted, nruns, ps, np, meta, params, nparams);
    st = ds__commit(tmp, path, st);
cleanup:
    ds__h5_quiet_end(&q);
    free(tmp);
    free(sorted);
    free(ps);
    return st;
}

ds_status ds_results_write(const char *path, const ds_run_record *runs, size_t nruns,
                           const char *signature, const char *description, uint64_t total_runs,
                           const char *shard) {
    ds__results_meta m;
    if (!signature)
        return DS_ERR_INVALID;
    memset(&m, 0, sizeof m);
    snprintf(m.signature, sizeof m.signature, "%s", signature);
    snprintf(m.description, sizeof m.description, "%s", description ? description : "");
    snprintf(m.shard, sizeof m.shard, "%s", shard ? shard : "0/1");
    m.total_runs = total_runs;
    return ds__results_write_params(path, runs, nruns, &m, NULL, 0);
}

/* ---------------------------------------------------------------- reading */

/* The runs of /runs after checking the dataset's rank and every field's presence and type. */
static ds_status read_runs(hid_t file, ds_run_record **runs, size_t *nruns, char *msg, size_t len) {
    ds_status st = DS_ERR_FORMAT;
    hid_t d = H5I_INVALID_HID, sp = H5I_INVALID_HID, ft = H5I_INVALID_HID, rt = H5I_INVALID_HID;
    ds_run_record *buf = NULL;
    char why[160] = "";
    if (H5Lexists(file, "runs", H5P_DEFAULT) <= 0 ||
        (d = H5Dopen2(file, "runs", H5P_DEFAULT)) < 0) {
        snprintf(msg, len, "has no dataset /runs");
        return DS_ERR_FORMAT;
    }
    sp = H5Dget_space(d);
    ft = H5Dget_type(d);
    if (sp < 0 || ft < 0 || H5Sget_simple_extent_ndims(sp) != 1) {
        snprintf(msg, len, "/runs is not a one-dimensional table");
        goto cleanup;
    }
    if (ds__record_h5_check(&ds__run_record_type, ft, why, sizeof why) != DS_OK) {
        snprintf(msg, len, "/runs %s", why);
        goto cleanup;
    }
    hssize_t count = H5Sget_simple_extent_npoints(sp);
    rt = ds__record_h5_type(&ds__run_record_type);
    if (count < 0 || rt < 0) {
        snprintf(msg, len, "/runs cannot be read");
        goto cleanup;
    }
    buf = calloc((size_t)count ? (size_t)count : 1, sizeof *buf);
    if (!buf) {
        st = DS_ERR_NOMEM;
        snprintf(msg, len, "out of memory for %lld runs", (long long)count);
        goto cleanup;
    }
    if (count && H5Dread(d, rt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        snprintf(msg, len, "/runs cannot be read");
        goto cleanup;
    }
    *runs = buf;
    *nruns = (size_t)count;
    buf = NULL;
    st = DS_OK;
cleanup:
    free(buf);
    if (rt >= 0)
        H5Tclose(rt);
    if (ft >= 0)
        H5Tclose(ft);
    if (sp >= 0)
        H5Sclose(sp);
    H5Dclose(d);
    return st;
}

/* A string attribute of /sweep into a malloc'ed, terminated p->values (below 16 MB). */
static ds_status read_string_param(hid_t g, ds__pvalue *p) {
    char *buf = NULL;
    ds_status st = ds__h5_get_string(g, p->name, ((size_t)1 << 24) - 1, &buf);
    if (st != DS_OK)
        return st == DS_ERR_NOMEM ? st : DS_ERR_FORMAT;
    p->values = buf;
    p->count = strlen(buf);
    return DS_OK;
}

/* One parameter of /sweep (g) into p->count and a malloc'ed p->values (a dataset may be empty,
 * an attribute not). An optional one that is absent is DS_OK with count 0. */
static ds_status read_param(hid_t g, ds__pvalue *p) {
    ds_status st = DS_ERR_FORMAT;
    int is_ds = H5Lexists(g, p->name, H5P_DEFAULT) > 0,
        is_attr = !is_ds && H5Aexists(g, p->name) > 0;
    p->count = 0;
    p->values = NULL;
    if (!is_ds && !is_attr)
        return p->optional ? DS_OK : DS_ERR_FORMAT;
    if (p->kind == DS__PV_STR)
        return is_attr ? read_string_param(g, p) : DS_ERR_FORMAT;
    hid_t obj = is_ds ? H5Dopen2(g, p->name, H5P_DEFAULT) : H5Aopen(g, p->name, H5P_DEFAULT);
    hid_t sp = H5I_INVALID_HID, ft = H5I_INVALID_HID;
    if (obj < 0)
        return DS_ERR_FORMAT;
    sp = is_ds ? H5Dget_space(obj) : H5Aget_space(obj);
    ft = is_ds ? H5Dget_type(obj) : H5Aget_type(obj);
    H5T_class_t want = p->kind == DS__PV_U64 ? H5T_INTEGER : H5T_FLOAT;
    hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    if (n < (is_ds ? 0 : 1) || ft < 0 || H5Tget_class(ft) != want ||
        H5Sget_simple_extent_ndims(sp) > 1)
        goto cleanup;
    size_t elem = p->kind == DS__PV_U64 ? sizeof(uint64_t) : sizeof(double);
    p->values = malloc((n ? (size_t)n : 1) * elem);
    if (!p->values) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    hid_t mt = pv_type(p->kind, 0);
    if (n > 0 && (is_ds ? H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, p->values)
                        : H5Aread(obj, mt, p->values)) < 0) {
        free(p->values);
        p->values = NULL;
        goto cleanup;
    }
    p->count = (size_t)n;
    st = DS_OK;
cleanup:
    if (ft >= 0)
        H5Tclose(ft);
    if (sp >= 0)
        H5Sclose(sp);
    if (is_ds)
        H5Dclose(obj);
    else
        H5Aclose(obj);
    return st;
}

static ds_status read_params(hid_t file, ds__pvalue *params, size_t nparams, char *msg,
                             size_t len) {
    if (nparams == 0)
        return DS_OK;
    const htri_t has = H5Lexists(file, "sweep", H5P_DEFAULT);
    if (has <= 0) { /* < 0: the root group's table cannot be read (a corrupt file) */
        snprintf(msg, len, "%s",
                 has < 0 ? "is malformed: its root group cannot be read"
                         : "holds no sweep parameters (/sweep): written by an older version");
        return DS_ERR_FORMAT;
    }
    hid_t g = H5Gopen2(file, "sweep", H5P_DEFAULT);
    ds_status st = g >= 0 ? DS_OK : DS_ERR_FORMAT;
    size_t k = 0;
    for (; k < nparams && st == DS_OK; k++)
        st = read_param(g, &params[k]);
    if (g >= 0)
        H5Gclose(g);
    if (st != DS_OK) {
        snprintf(msg, len, "the sweep parameter '%s' is missing or malformed (/sweep)",
                 g >= 0 ? params[k - 1].name : "sweep");
        for (size_t j = 0; j < nparams; j++) {
            free(params[j].values);
            params[j].values = NULL;
            params[j].count = 0;
        }
    }
    return st;
}

ds_status ds__results_read_params(const char *path, ds_run_record **runs, size_t *nruns,
                                  ds__results_meta *meta, ds__pvalue *params, size_t nparams,
                                  char *msg, size_t len) {
    ds_status st = DS_ERR_IO;
    hid_t file = H5I_INVALID_HID;
    ds__h5_quiet q;
    char scratch[8];
    if (!msg) {
        msg = scratch;
        len = sizeof scratch;
    }
    msg[0] = '\0';
    if (!path || !runs || !nruns || !meta || (!params && nparams))
        return DS_ERR_INVALID;
    *runs = NULL;
    *nruns = 0;
    memset(meta, 0, sizeof *meta);
    ds__h5_quiet_begin(&q);
    if ((st = ds__h5_open_read(path, &file)) != DS_OK) {
        snprintf(msg, len, "%s",
                 st == DS_ERR_NOMEM    ? "out of memory"
                 : st == DS_ERR_FORMAT ? "is not an HDF5 file"
                                       : "cannot be opened");
        goto cleanup;
    }
    st = DS_ERR_FORMAT;
    if (ds__h5_get_string_buf(file, "signature", meta->signature, sizeof meta->signature) !=
            DS_OK ||
        ds__h5_get_number(file, "total_runs", H5T_NATIVE_UINT64, 0, &meta->total_runs) != DS_OK) {
        snprintf(msg, len, "is not a sweep results file (no signature or total_runs)");
        goto cleanup;
    }
    if (ds__h5_get_string_buf(file, "description", meta->description, sizeof meta->description) !=
        DS_OK)
        meta->description[0] = '\0';
    if (ds__h5_get_string_buf(file, "shard", meta->shard, sizeof meta->shard) != DS_OK)
        meta->shard[0] = '\0';
    if ((st = read_params(file, params, nparams, msg, len)) != DS_OK)
        goto cleanup;
    if ((st = read_runs(file, runs, nruns, msg, len)) != DS_OK) {
        for (size_t j = 0; j < nparams; j++) {
            free(params[j].values);
            params[j].values = NULL;
        }
    }
cleanup:
    if (file >= 0)
        H5Fclose(file);
    ds_status why = ds__h5_nomem(&q, st);
    if (why != st) { /* an HDF5 call failed for memory or an I/O error: the machine's failure */
        st = why;
        snprintf(msg, len, "%s",
                 st == DS_ERR_NOMEM ? "out of memory"
                                    : "cannot be read (an HDF5 call failed for an I/O error)");
    }
    ds__h5_quiet_end(&q);
    return st;
}

ds_status ds_results_read(const char *path, ds_run_record **runs, size_t *nruns, char *signature,
                          size_t sig_len, char *description, size_t desc_len,
                          uint64_t *total_runs) {
    ds__results_meta m;
    ds_status st = ds__results_read_params(path, runs, nruns, &m, NULL, 0, NULL, 0);
    if (st != DS_OK)
        return st;
    if (signature && sig_len)
        snprintf(signature, sig_len, "%s", m.signature);
    if (description && desc_len)
        snprintf(description, desc_len, "%s", m.description);
    if (total_runs)
        *total_runs = m.total_runs;
    return DS_OK;
}
