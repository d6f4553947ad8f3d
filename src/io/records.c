/*
 * records.c - the field tables of ds_run_record and ds_point_summary and the HDF5, journal and
 * CSV forms they drive (see records.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "records.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#define RUN(csv, member, type, fmt)                                                                \
    { csv, #member, -1, type, offsetof(ds_run_record, member), fmt }
static const ds__field run_fields[] = {
    RUN("run", run, DS__FT_I64, DS__CSV_INT),
    RUN("point", point, DS__FT_I64, DS__CSV_INT),
    RUN("realization", realization, DS__FT_I64, DS__CSV_INT),
    RUN("N", n, DS__FT_U64, DS__CSV_INT),
    RUN("a", a, DS__FT_F64, DS__CSV_G17),
    RUN("mu", mu, DS__FT_F64, DS__CSV_G17),
    RUN("sigma", sigma, DS__FT_F64, DS__CSV_G17),
    RUN("seed", seed, DS__FT_U64, DS__CSV_INT),
    RUN("delay_seed", delay_seed, DS__FT_U64, DS__CSV_INT),
    RUN("mean_distance", mean_distance, DS__FT_F64, DS__CSV_G17),
    RUN("state", state, DS__FT_I32, DS__CSV_STATE),
    RUN("com_speed", com_speed, DS__FT_F64, DS__CSV_G17),
    RUN("polarization", polarization, DS__FT_F64, DS__CSV_G17),
    RUN("angular_momentum", angular_momentum, DS__FT_F64, DS__CSV_G17),
    RUN("mean_speed", mean_speed, DS__FT_F64, DS__CSV_G17),
    RUN("final_time", final_time, DS__FT_F64, DS__CSV_G17),
    RUN("stop_reason", stop_reason, DS__FT_I32, DS__CSV_STOP),
    RUN("ring_time", ring_time, DS__FT_F64, DS__CSV_G17),
    RUN("compact_time", compact_time, DS__FT_F64, DS__CSV_G17),
    RUN("ring_exits", ring_exits, DS__FT_U64, DS__CSV_INT),
    RUN("compact_exits", compact_exits, DS__FT_U64, DS__CSV_INT),
    RUN("ic", ic, DS__FT_I64, DS__CSV_INT),
    RUN("wall_time", wall_time, DS__FT_F64, DS__CSV_F6),
};
#undef RUN

#define PT(csv, member, type, fmt)                                                                 \
    { csv, #member, -1, type, offsetof(ds_point_summary, member), fmt }
#define COUNT(csv, k)                                                                              \
    {                                                                                              \
        csv, "count", k, DS__FT_U64, offsetof(ds_point_summary, count) + (k) * sizeof(uint64_t),   \
            DS__CSV_INT                                                                            \
    }
static const ds__field point_fields[] = {
    PT("point", point, DS__FT_I64, DS__CSV_INT),
    PT("N", n, DS__FT_U64, DS__CSV_INT),
    PT("a", a, DS__FT_F64, DS__CSV_G17),
    PT("mu", mu, DS__FT_F64, DS__CSV_G17),
    PT("sigma", sigma, DS__FT_F64, DS__CSV_G17),
    PT("runs", runs, DS__FT_U64, DS__CSV_INT),
    COUNT("ring", DS_STATE_RING),
    COUNT("rotating", DS_STATE_ROTATING),
    COUNT("translating", DS_STATE_TRANSLATING),
    COUNT("stationary", DS_STATE_STATIONARY),
    COUNT("unclassified", DS_STATE_UNCLASSIFIED),
    PT("p_ring", p_ring, DS__FT_F64, DS__CSV_G17),
    PT("p_ring_lo", p_ring_lo, DS__FT_F64, DS__CSV_G17),
    PT("p_ring_hi", p_ring_hi, DS__FT_F64, DS__CSV_G17),
    PT("p_rotating", p_rot, DS__FT_F64, DS__CSV_G17),
    PT("p_rotating_lo", p_rot_lo, DS__FT_F64, DS__CSV_G17),
    PT("p_rotating_hi", p_rot_hi, DS__FT_F64, DS__CSV_G17),
    PT("mean_distance_mean", md_mean, DS__FT_F64, DS__CSV_G17),
    PT("mean_distance_sd", md_sd, DS__FT_F64, DS__CSV_G17),
    PT("residence_ring", residence_ring, DS__FT_F64, DS__CSV_G17),
    PT("residence_compact", residence_compact, DS__FT_F64, DS__CSV_G17),
};
#undef PT
#undef COUNT

#define FIT(csv, member, type, fmt)                                                                \
    { csv, #member, -1, type, offsetof(ds_ic_fit, member), fmt }
static const ds__field fit_fields[] = {
    FIT("point", point, DS__FT_I64, DS__CSV_INT),
    FIT("N", n, DS__FT_U64, DS__CSV_INT),
    FIT("a", a, DS__FT_F64, DS__CSV_G17),
    FIT("mu", mu, DS__FT_F64, DS__CSV_G17),
    FIT("ic", ic, DS__FT_I64, DS__CSV_INT),
    FIT("ic_seed", ic_seed, DS__FT_U64, DS__CSV_INT),
    FIT("sigma_half", sigma_half, DS__FT_F64, DS__CSV_G17),
    FIT("sigma_half_se", sigma_half_se, DS__FT_F64, DS__CSV_G17),
    FIT("method", method, DS__FT_I32, DS__CSV_METHOD),
    FIT("runs", runs, DS__FT_U64, DS__CSV_INT),
    FIT("ring", ring, DS__FT_U64, DS__CSV_INT),
};
#undef FIT

const char *ds_crossing_method_name(ds_crossing_method m) {
    switch (m) {
    case DS_CROSSING_NONE:
        return "none";
    case DS_CROSSING_LOGISTIC:
        return "logistic";
    case DS_CROSSING_INTERPOLATED:
        return "interpolated";
    }
    return "unknown";
}

const ds__record_type ds__run_record_type = {"run record", sizeof(ds_run_record), run_fields,
                                             sizeof run_fields / sizeof run_fields[0]};
const ds__record_type ds__ic_fit_type = {"initial-condition fit", sizeof(ds_ic_fit), fit_fields,
                                         sizeof fit_fields / sizeof fit_fields[0]};
const ds__record_type ds__point_record_type = {"point summary", sizeof(ds_point_summary),
                                               point_fields,
                                               sizeof point_fields / sizeof point_fields[0]};

#define MAX_FIELDS 64

/* The table's rows in struct order (by offset): the order of the HDF5 members and the journal. */
static size_t struct_order(const ds__record_type *t, size_t idx[MAX_FIELDS]) {
    size_t n = t->nfields < MAX_FIELDS ? t->nfields : MAX_FIELDS;
    for (size_t k = 0; k < n; k++) {
        size_t j = k;
        for (; j > 0 && t->fields[idx[j - 1]].offset > t->fields[k].offset; j--)
            idx[j] = idx[j - 1];
        idx[j] = k;
    }
    return n;
}

static hid_t native(ds__ftype type) {
    switch (type) {
    case DS__FT_I64:
        return H5T_NATIVE_INT64;
    case DS__FT_U64:
        return H5T_NATIVE_UINT64;
    case DS__FT_I32:
        return H5T_NATIVE_INT32;
    case DS__FT_F64:
        break;
    }
    return H5T_NATIVE_DOUBLE;
}

/* The number of elements of member f->member (1 for a scalar). */
static hsize_t member_elems(const ds__record_type *t, const ds__field *f) {
    hsize_t n = 0;
    if (f->elem < 0)
        return 1;
    for (size_t k = 0; k < t->nfields; k++)
        n += !strcmp(t->fields[k].member, f->member);
    return n;
}

hid_t ds__record_h5_type(const ds__record_type *t) {
    size_t idx[MAX_FIELDS], n = struct_order(t, idx);
    hid_t ct = H5Tcreate(H5T_COMPOUND, t->size);
    for (size_t q = 0; ct >= 0 && q < n; q++) {
        const ds__field *f = &t->fields[idx[q]];
        if (f->elem > 0)
            continue; /* inside the array member made at element 0 */
        herr_t rc;
        if (f->elem == 0) {
            hsize_t dim = member_elems(t, f);
            hid_t at = H5Tarray_create2(native(f->type), 1, &dim);
            rc = at >= 0 ? H5Tinsert(ct, f->member, f->offset, at) : -1;
            if (at >= 0)
                H5Tclose(at);
        } else {
            rc = H5Tinsert(ct, f->member, f->offset, native(f->type));
        }
        if (rc < 0) {
            H5Tclose(ct);
            ct = H5I_INVALID_HID;
        }
    }
    return ct;
}

/* 1 if the file's member type mt has the class (and array length) field f needs. */
static int member_fits(const ds__record_type *t, const ds__field *f, hid_t mt) {
    H5T_class_t want = f->type == DS__FT_F64 ? H5T_FLOAT : H5T_INTEGER;
    if (f->elem < 0)
        return H5Tget_class(mt) == want;
    int ok = 0;
    if (H5Tget_class(mt) == H5T_ARRAY && H5Tget_array_ndims(mt) == 1) {
        hsize_t dim = 0;
        hid_t base = H5Tget_super(mt);
        ok = H5Tget_array_dims2(mt, &dim) == 1 && dim == member_elems(t, f) && base >= 0 &&
             H5Tget_class(base) == want;
        if (base >= 0)
            H5Tclose(base);
    }
    return ok;
}

ds_status ds__record_h5_check(const ds__record_type *t, hid_t ftype, char *msg, size_t len) {
    if (H5Tget_class(ftype) != H5T_COMPOUND) {
        snprintf(msg, len, "is not a table of %ss", t->name);
        return DS_ERR_FORMAT;
    }
    /* HDF5 1.10 does not check that a member lies inside its compound: a file claiming an offset
     * past the end makes H5Dread's conversion read out of bounds. Every member, ours or not. */
    size_t total = H5Tget_size(ftype);
    int nm = H5Tget_nmembers(ftype);
    for (int i = 0; i < nm; i++) {
        hid_t mt = H5Tget_member_type(ftype, (unsigned)i);
        size_t off = H5Tget_member_offset(ftype, (unsigned)i), sz = mt >= 0 ? H5Tget_size(mt) : 0;
        if (mt >= 0)
            H5Tclose(mt);
        if (mt < 0 || sz == 0 || off > total || sz > total - off) {
            snprintf(msg, len, "member %d of the %s table lies outside the record", i, t->name);
            return DS_ERR_FORMAT;
        }
    }
    for (size_t k = 0; k < t->nfields; k++) {
        const ds__field *f = &t->fields[k];
        if (f->elem > 0)
            continue;
        int i = H5Tget_member_index(ftype, f->member);
        if (i < 0) {
            snprintf(msg, len, "has no field '%s'", f->member);
            return DS_ERR_FORMAT;
        }
        hid_t mt = H5Tget_member_type(ftype, (unsigned)i);
        int fits = mt >= 0 && member_fits(t, f, mt);
        if (mt >= 0)
            H5Tclose(mt);
        if (!fits) {
            snprintf(msg, len, "field '%s' has the wrong type", f->member);
            return DS_ERR_FORMAT;
        }
    }
    return DS_OK;
}

/* ---------------------------------------------------------------- text forms */

static int put_value(char *buf, size_t len, const ds__field *f, const void *rec, int csv) {
    const char *p = (const char *)rec + f->offset;
    int64_t i64;
    uint64_t u64;
    int32_t i32;
    double d;
    switch (f->type) {
    case DS__FT_I64:
        memcpy(&i64, p, sizeof i64);
        return snprintf(buf, len, "%" PRId64, i64);
    case DS__FT_U64:
        memcpy(&u64, p, sizeof u64);
        return snprintf(buf, len, "%" PRIu64, u64);
    case DS__FT_I32:
        memcpy(&i32, p, sizeof i32);
        if (csv && f->fmt == DS__CSV_STATE)
            return snprintf(buf, len, "%s", ds_state_name((ds_state)i32));
        if (csv && f->fmt == DS__CSV_STOP)
            return snprintf(buf, len, "%s", ds_stop_reason_name((ds_stop_reason)i32));
        if (csv && f->fmt == DS__CSV_METHOD)
            return snprintf(buf, len, "%s", ds_crossing_method_name((ds_crossing_method)i32));
        return snprintf(buf, len, "%" PRId32, i32);
    case DS__FT_F64:
        break;
    }
    memcpy(&d, p, sizeof d);
    return snprintf(buf, len, csv && f->fmt == DS__CSV_F6 ? "%.6f" : "%.17g", d);
}

/* Parses one value of f from s (up to a comma, a line end or the end); returns the characters
 * used or -1. */
static int get_value(const char *s, const ds__field *f, void *rec, int csv) {
    char *p = (char *)rec + f->offset, *end = NULL;
    size_t n = strcspn(s, ",\r\n");
    if (n == 0)
        return -1;
    errno = 0;
    if (csv && (f->fmt == DS__CSV_STATE || f->fmt == DS__CSV_STOP || f->fmt == DS__CSV_METHOD)) {
        for (int32_t v = 0; v < 5; v++) {
            const char *name = f->fmt == DS__CSV_STATE ? ds_state_name((ds_state)v)
                               : f->fmt == DS__CSV_STOP
                                   ? ds_stop_reason_name((ds_stop_reason)v)
                                   : ds_crossing_method_name((ds_crossing_method)v);
            if (strlen(name) == n && !strncmp(s, name, n)) {
                memcpy(p, &v, sizeof v);
                return (int)n;
            }
        }
        return -1;
    }
    if (f->type == DS__FT_F64) {
        double d = strtod(s, &end);
        memcpy(p, &d, sizeof d);
    } else if (f->type == DS__FT_U64) {
        if (*s == '-')
            return -1;
        unsigned long long u = strtoull(s, &end, 10);
        uint64_t v = u;
        memcpy(p, &v, sizeof v);
    } else {
        long long v = strtoll(s, &end, 10);
        if (f->type == DS__FT_I32) {
            if (v < INT32_MIN || v > INT32_MAX)
                return -1;
            int32_t w = (int32_t)v;
            memcpy(p, &w, sizeof w);
        } else {
            int64_t w = v;
            memcpy(p, &w, sizeof w);
        }
    }
    return end == s + n && errno == 0 ? (int)n : -1;
}

int ds__record_csv_header_extra(FILE *f, const ds__record_type *t, const char *const *extra,
                                size_t nextra) {
    for (size_t k = 0; k < t->nfields; k++)
        if (fprintf(f, "%s%s", k ? "," : "", t->fields[k].csv) < 0)
            return -1;
    for (size_t k = 0; k < nextra; k++)
        if (fprintf(f, ",%s", extra[k]) < 0)
            return -1;
    return fputc('\n', f) == EOF ? -1 : 0;
}

int ds__record_csv_header(FILE *f, const ds__record_type *t) {
    return ds__record_csv_header_extra(f, t, NULL, 0);
}

int ds__record_csv_row_extra(FILE *f, const ds__record_type *t, const void *rec,
                             const double *extra, size_t nextra) {
    char v[64];
    for (size_t k = 0; k < t->nfields; k++) {
        put_value(v, sizeof v, &t->fields[k], rec, 1);
        if (fprintf(f, "%s%s", k ? "," : "", v) < 0)
            return -1;
    }
    for (size_t k = 0; k < nextra; k++)
        if (fprintf(f, ",%.17g", extra[k]) < 0)
            return -1;
    return fputc('\n', f) == EOF ? -1 : 0;
}

int ds__record_csv_row(FILE *f, const ds__record_type *t, const void *rec) {
    return ds__record_csv_row_extra(f, t, rec, NULL, 0);
}

ds_status ds__record_csv_parse(const ds__record_type *t, const char *line, void *rec, char *msg,
                               size_t len) {
    const char *s = line;
    memset(rec, 0, t->size);
    for (size_t k = 0; k < t->nfields; k++) {
        const char *col = t->fields[k].csv;
        if (k > 0 && *s++ != ',') {
            snprintf(msg, len, "column %s is missing", col);
            return DS_ERR_FORMAT;
        }
        int used = get_value(s, &t->fields[k], rec, 1);
        if (used < 0) {
            snprintf(msg, len, "column %s: malformed or missing value", col);
            return DS_ERR_FORMAT;
        }
        s += used;
    }
    if (strspn(s, "\r\n") != strlen(s)) {
        snprintf(msg, len, "more than %zu columns", t->nfields);
        return DS_ERR_FORMAT;
    }
    return DS_OK;
}

int ds__record_journal_format(const ds__record_type *t, const void *rec, char *buf, size_t len) {
    size_t idx[MAX_FIELDS], n = struct_order(t, idx), used = 0;
    for (size_t q = 0; q < n; q++) {
        if (q) {
            if (used + 1 >= len)
                return -1;
            buf[used++] = ',';
        }
        int w = put_value(buf + used, len - used, &t->fields[idx[q]], rec, 0);
        if (w < 0 || (size_t)w >= len - used)
            return -1;
        used += (size_t)w;
    }
    return (int)used;
}

int ds__record_journal_parse(const ds__record_type *t, const char *line, void *rec) {
    size_t idx[MAX_FIELDS], n = struct_order(t, idx);
    const char *s = line;
    memset(rec, 0, t->size);
    for (size_t q = 0; q < n; q++) {
        if (q && *s++ != ',')
            return -1;
        int used = get_value(s, &t->fields[idx[q]], rec, 0);
        if (used < 0)
            return -1;
        s += used;
    }
    return (int)(s - line);
}
