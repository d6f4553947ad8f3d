/*
 * results.c - results of sweeps: per-point aggregates with Wilson intervals, and the HDF5
 * results file (one compound record per run, one per point, and the sweep's signature) that
 * shards, resumed sweeps and `delayswarm merge` all read and write.
 */
#include "delayswarm.h"

#include "h5util.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static hid_t run_type(void) {
    hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(ds_run_record));
    if (t < 0)
        return t;
#define F(name, type) H5Tinsert(t, #name, HOFFSET(ds_run_record, name), type)
    F(run, H5T_NATIVE_INT64);
    F(point, H5T_NATIVE_INT64);
    F(realization, H5T_NATIVE_INT64);
    F(n, H5T_NATIVE_UINT64);
    F(a, H5T_NATIVE_DOUBLE);
    F(mu, H5T_NATIVE_DOUBLE);
    F(sigma, H5T_NATIVE_DOUBLE);
    F(seed, H5T_NATIVE_UINT64);
    F(delay_seed, H5T_NATIVE_UINT64);
    F(mean_distance, H5T_NATIVE_DOUBLE);
    F(state, H5T_NATIVE_INT32);
    F(stop_reason, H5T_NATIVE_INT32);
    F(com_speed, H5T_NATIVE_DOUBLE);
    F(polarization, H5T_NATIVE_DOUBLE);
    F(angular_momentum, H5T_NATIVE_DOUBLE);
    F(mean_speed, H5T_NATIVE_DOUBLE);
    F(final_time, H5T_NATIVE_DOUBLE);
    F(wall_time, H5T_NATIVE_DOUBLE);
#undef F
    return t;
}

static hid_t point_type(void) {
    hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(ds_point_summary));
    if (t < 0)
        return t;
    hsize_t five = 5;
    hid_t counts = H5Tarray_create2(H5T_NATIVE_UINT64, 1, &five);
#define F(name, type) H5Tinsert(t, #name, HOFFSET(ds_point_summary, name), type)
    F(point, H5T_NATIVE_INT64);
    F(n, H5T_NATIVE_UINT64);
    F(a, H5T_NATIVE_DOUBLE);
    F(mu, H5T_NATIVE_DOUBLE);
    F(sigma, H5T_NATIVE_DOUBLE);
    F(runs, H5T_NATIVE_UINT64);
    F(count, counts);
    F(p_ring, H5T_NATIVE_DOUBLE);
    F(p_ring_lo, H5T_NATIVE_DOUBLE);
    F(p_ring_hi, H5T_NATIVE_DOUBLE);
    F(p_rot, H5T_NATIVE_DOUBLE);
    F(p_rot_lo, H5T_NATIVE_DOUBLE);
    F(p_rot_hi, H5T_NATIVE_DOUBLE);
    F(md_mean, H5T_NATIVE_DOUBLE);
    F(md_sd, H5T_NATIVE_DOUBLE);
#undef F
    H5Tclose(counts);
    return t;
}

static herr_t write_table(hid_t file, const char *name, hid_t type, const void *data,
                          size_t count) {
    hsize_t dim = count;
    hid_t sp = H5Screate_simple(1, &dim, NULL);
    hid_t d = H5Dcreate2(file, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t rc = d >= 0 ? (count ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0) : -1;
    if (d >= 0)
        H5Dclose(d);
    H5Sclose(sp);
    return rc;
}

ds_status ds_results_write(const char *path, const ds_run_record *runs, size_t nruns,
                           const char *signature, const char *description, uint64_t total_runs,
                           const char *shard) {
    ds_status st = DS_ERR_NOMEM;
    ds_run_record *sorted = NULL;
    ds_point_summary *ps = NULL;
    size_t np = 0;
    char *tmp = NULL;
    hid_t file = -1, rt = -1, pt = -1;
    ds__h5_quiet q;
    if (!path || (!runs && nruns) || !signature)
        return DS_ERR_INVALID;
    ds__h5_quiet_begin(&q);
    sorted = malloc((nruns ? nruns : 1) * sizeof *sorted);
    tmp = malloc(strlen(path) + 8);
    if (!sorted || !tmp)
        goto cleanup;
    if (nruns)
        memcpy(sorted, runs, nruns * sizeof *sorted);
    qsort(sorted, nruns, sizeof *sorted, cmp_run);
    if ((st = ds_point_summaries(sorted, nruns, &ps, &np)) != DS_OK)
        goto cleanup;
    sprintf(tmp, "%s.tmp", path);
    st = DS_ERR_IO;
    file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        goto cleanup;
    st = DS_ERR_EXTERNAL;
    rt = run_type();
    pt = point_type();
    if (rt < 0 || pt < 0 || write_table(file, "runs", rt, sorted, nruns) < 0 ||
        write_table(file, "points", pt, ps, np) < 0)
        goto cleanup;
    char states[128];
    snprintf(states, sizeof states, "0=%s 1=%s 2=%s 3=%s 4=%s", ds_state_name(0), ds_state_name(1),
             ds_state_name(2), ds_state_name(3), ds_state_name(4));
    char stops[128];
    snprintf(stops, sizeof stops, "0=%s 1=%s 2=%s 3=%s", ds_stop_reason_name(0),
             ds_stop_reason_name(1), ds_stop_reason_name(2), ds_stop_reason_name(3));
    ds_status ast = DS_OK;
    ds__h5_put_string(file, "signature", signature, &ast);
    ds__h5_put_string(file, "description", description ? description : "", &ast);
    ds__h5_put_string(file, "shard", shard ? shard : "0/1", &ast);
    ds__h5_put_string(file, "code_version", ds_version_string(), &ast);
    ds__h5_put_string(file, "state_codes", states, &ast);
    ds__h5_put_string(file, "stop_codes", stops, &ast);
    ds__h5_put_u64(file, "format_version", DS_FORMAT_VERSION, &ast);
    ds__h5_put_u64(file, "total_runs", total_runs, &ast);
    ds__h5_put_u64(file, "runs_in_file", nruns, &ast);
    if (ast != DS_OK)
        goto cleanup;
    herr_t closed = H5Fclose(file);
    file = -1;
    if (closed < 0)
        goto cleanup;
    st = DS_ERR_IO;
    if (rename(tmp, path) != 0)
        goto cleanup;
    st = DS_OK;
cleanup:
    if (rt >= 0)
        H5Tclose(rt);
    if (pt >= 0)
        H5Tclose(pt);
    if (file >= 0)
        H5Fclose(file);
    if (st != DS_OK && tmp)
        remove(tmp);
    ds__h5_quiet_end(&q);
    free(tmp);
    free(sorted);
    free(ps);
    return st;
}

static int read_str_attr(hid_t obj, const char *name, char *out, size_t len) {
    if (!out || !len)
        return 0;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    hid_t ft = H5Aget_type(a);
    size_t sz = H5Tget_size(ft);
    char *buf = calloc(sz + 1, 1);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, sz);
    int rc = (buf && H5Aread(a, mt, buf) >= 0) ? 0 : -1;
    if (!rc)
        snprintf(out, len, "%s", buf);
    free(buf);
    H5Tclose(mt);
    H5Tclose(ft);
    H5Aclose(a);
    return rc;
}

ds_status ds_results_read(const char *path, ds_run_record **runs, size_t *nruns, char *signature,
                          size_t sig_len, char *description, size_t desc_len,
                          uint64_t *total_runs) {
    ds_status st = DS_ERR_IO;
    hid_t file = -1, d = -1, sp = -1, rt = -1;
    ds_run_record *buf = NULL;
    ds__h5_quiet q;
    if (!path || !runs || !nruns)
        return DS_ERR_INVALID;
    *runs = NULL;
    *nruns = 0;
    ds__h5_quiet_begin(&q);
    if (H5Fis_hdf5(path) <= 0)
        goto cleanup;
    file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
        goto cleanup;
    st = DS_ERR_FORMAT;
    d = H5Dopen2(file, "runs", H5P_DEFAULT);
    if (d < 0 || read_str_attr(file, "signature", signature, sig_len) < 0 ||
        read_str_attr(file, "description", description, desc_len) < 0)
        goto cleanup;
    if (total_runs) {
        hid_t a = H5Aopen(file, "total_runs", H5P_DEFAULT);
        if (a < 0 || H5Aread(a, H5T_NATIVE_UINT64, total_runs) < 0) {
            if (a >= 0)
                H5Aclose(a);
            goto cleanup;
        }
        H5Aclose(a);
    }
    sp = H5Dget_space(d);
    hssize_t count = H5Sget_simple_extent_npoints(sp);
    if (count < 0)
        goto cleanup;
    rt = run_type();
    buf = malloc(((size_t)count ? (size_t)count : 1) * sizeof *buf);
    if (!buf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    if (count && H5Dread(d, rt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
        goto cleanup;
    *runs = buf;
    *nruns = (size_t)count;
    buf = NULL;
    st = DS_OK;
cleanup:
    if (rt >= 0)
        H5Tclose(rt);
    if (sp >= 0)
        H5Sclose(sp);
    if (d >= 0)
        H5Dclose(d);
    if (file >= 0)
        H5Fclose(file);
    ds__h5_quiet_end(&q);
    free(buf);
    return st;
}
