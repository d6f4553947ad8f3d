/*
 * h5util.c - the HDF5 helpers shared by the library's writers and readers (see h5util.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "h5util.h"
#include "atomic.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---------------------------------------------------------------- error printing */

static herr_t note_alloc(unsigned n, const H5E_error2_t *e, void *data) {
    (void)n;
    if (e->maj_num == H5E_RESOURCE || e->min_num == H5E_CANTALLOC || e->min_num == H5E_NOSPACE)
        *(int *)data |= 1;
    return 0;
}

/* An I/O failure of the system below HDF5 (a read, write, seek or close that failed: what the
 * sec2 driver reports with these minors). Other low-level I/O errors, "Out of range" above all
 * (an address of a corrupt file beyond its end: fuzz_results), are the file's fault, not the
 * machine's. */
static herr_t note_io(unsigned n, const H5E_error2_t *e, void *data) {
    (void)n;
    if (e->maj_num == H5E_IO && (e->min_num == H5E_READERROR || e->min_num == H5E_WRITEERROR ||
                                 e->min_num == H5E_SEEKERROR || e->min_num == H5E_CLOSEERROR))
        *(int *)data = 1;
    return 0;
}

/* A read of a corrupt file that claims an address beyond its end: HDF5 reports it as a failed
 * read ("Read failed", which note_io takes for the machine's) caused by "Address overflowed"
 * (addr + size > eoa), the file's fault (fuzz_results). */
static herr_t note_overflow(unsigned n, const H5E_error2_t *e, void *data) {
    (void)n;
    if (e->min_num == H5E_OVERFLOW)
        *(int *)data = 1;
    return 0;
}

/* The automatic handler while quiet: called by HDF5 as a failing API call returns. */
static herr_t note_stack(hid_t stack, void *data) {
    ds__h5_quiet *g = data;
    int io = 0, overflow = 0;
    H5Ewalk2(stack, H5E_WALK_DOWNWARD, note_alloc, &g->nomem);
    H5Ewalk2(stack, H5E_WALK_DOWNWARD, note_io, &io);
    H5Ewalk2(stack, H5E_WALK_DOWNWARD, note_overflow, &overflow);
    g->io |= io && !overflow;
    return 0;
}

void ds__h5_quiet_begin(ds__h5_quiet *g) {
    /* H5Eget_auto2 fails only when the application installed an old-style (H5Eset_auto1)
     * handler, which cannot be put back through this API; that handler is then left alone. */
    g->nomem = g->io = 0;
    g->saved = H5Eget_auto2(H5E_DEFAULT, &g->fn, &g->data) >= 0;
    if (g->saved)
        H5Eset_auto2(H5E_DEFAULT, note_stack, g);
}

ds_status ds__h5_nomem(const ds__h5_quiet *g, ds_status st) {
    return st == DS_OK ? st : g->nomem ? DS_ERR_NOMEM : g->io ? DS_ERR_EXTERNAL : st;
}

void ds__h5_quiet_end(const ds__h5_quiet *g) {
    if (g->saved)
        H5Eset_auto2(H5E_DEFAULT, g->fn, g->data);
}

/* ---------------------------------------------------------------- reading */

/* Whether the calling thread's HDF5 error stack holds an allocation failure. */
static int failed_for_memory(void) {
    int alloc = 0;
    if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, note_alloc, &alloc) < 0)
        return 0;
    return alloc;
}

ds_status ds__h5_open_read(const char *path, hid_t *file) {
    *file = H5I_INVALID_HID;
    /* A directory is the caller's path at fault: refused before HDF5 fails reading it for an I/O
     * error (EISDIR), which would read as the machine's failure (ds__h5_nomem). */
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
        return DS_ERR_IO;
    htri_t is = H5Fis_hdf5(path);
    if (is < 0 && !failed_for_memory())
        is = H5Fis_hdf5(path); /* a failed close of the probe: once more */
    if (is < 0 && failed_for_memory())
        return DS_ERR_NOMEM;
    if (is <= 0) {
        FILE *f = fopen(path, "rb");
        if (f)
            fclose(f);
        return f ? DS_ERR_FORMAT : DS_ERR_IO;
    }
    *file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (*file >= 0)
        return DS_OK;
    return failed_for_memory() ? DS_ERR_NOMEM : DS_ERR_IO;
}

/* ---------------------------------------------------------------- temporary files */

hid_t ds__h5_create_tmp(const char *tmp, ds_status *st) {
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS), file = H5I_INVALID_HID;
    /* File format version 2 as H5MD recommends, and nothing newer, so that HDF5 1.8 reads it.
     * A strong close degree makes H5Fclose release anything an error path left open. */
    if (fapl < 0 || H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0 ||
        H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0)
        *st = DS_ERR_EXTERNAL;
    else if ((file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) < 0) {
        *st = DS_ERR_IO;
        unlink(tmp); /* in case the failure came after the file was made */
    } else
        *st = DS_OK;
    if (fapl >= 0)
        H5Pclose(fapl);
    return file;
}

hid_t ds__h5_dataset_access(void) {
    hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    if (dapl >= 0 && H5Pset_chunk_cache(dapl, 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT) < 0) {
        H5Pclose(dapl);
        dapl = H5I_INVALID_HID;
    }
    return dapl;
}

/* Truncates the file under HDF5 (default sec2 driver: the handle is an int descriptor) so that
 * the metadata its close writes, at addresses inside the old length, has room again. */
static void truncate_under(hid_t file) {
    hid_t fapl = H5Fget_access_plist(file);
    void *handle = NULL;
    if (fapl >= 0 && H5Pget_driver(fapl) == H5FD_SEC2 &&
        H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle)
        (void)!ftruncate(*(int *)handle, 0);
    if (fapl >= 0)
        H5Pclose(fapl);
}

ds_status ds__h5_finish_tmp(hid_t *file, const char *tmp, const char *path, int keep,
                            ds_status st) {
    if (*file >= 0) {
        if (keep && st == DS_OK && H5Fflush(*file, H5F_SCOPE_GLOBAL) < 0)
            st = DS_ERR_EXTERNAL;
        if (!keep || st != DS_OK)
            truncate_under(*file);
        if (H5Fclose(*file) < 0 && st == DS_OK)
            st = DS_ERR_EXTERNAL;
        *file = H5I_INVALID_HID;
    }
    if (!keep) {
        unlink(tmp);
        return st;
    }
    return ds__commit(tmp, path, st);
}

/* ---------------------------------------------------------------- attributes */

/* Each put_* does nothing once *st holds an error, so that a run of them needs one check. */

void ds__h5_put_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                     const hsize_t *dims, const void *buf, ds_status *st) {
    hid_t space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
    if (*st != DS_OK)
        return;
    *st = DS_ERR_EXTERNAL;
    space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, NULL);
    if (space < 0)
        goto cleanup;
    attr = H5Acreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0 || H5Awrite(attr, mtype, buf) < 0)
        goto cleanup;
    *st = DS_OK;
cleanup:
    if (attr >= 0)
        H5Aclose(attr);
    if (space >= 0)
        H5Sclose(space);
}

void ds__h5_put_double(hid_t loc, const char *name, double v, ds_status *st) {
    ds__h5_put_attr(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0, NULL, &v, st);
}

void ds__h5_put_int(hid_t loc, const char *name, int v, ds_status *st) {
    ds__h5_put_attr(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT, 0, NULL, &v, st);
}

void ds__h5_put_u64(hid_t loc, const char *name, uint64_t v, ds_status *st) {
    ds__h5_put_attr(loc, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, 0, NULL, &v, st);
}

/* Results and mean-field files keep fixed-length strings (their C readers then need no HDF5
 * allocation, whose failure could not be told from a malformed file). Each is null-terminated
 * inside its fixed size, so that a C reader can use the stored bytes as they are. HDF5 converts no
 * string between character sets, so ASCII, which plain readers ask for, unless a string (such as
 * $USER) is not ASCII. */
static hid_t string_type(size_t len, int utf8) {
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return t;
    if (H5Tset_size(t, len + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
        H5Tset_cset(t, utf8 ? H5T_CSET_UTF8 : H5T_CSET_ASCII) < 0) {
        H5Tclose(t);
        return H5I_INVALID_HID;
    }
    return t;
}

/* count strings as one fixed-length string array (count == 0: a scalar attribute of v[0]). */
void ds__h5_put_strings(hid_t loc, const char *name, const char *const *v, size_t count,
                        ds_status *st) {
    size_t len = 0, k, nv = count ? count : 1;
    int utf8 = 0;
    char *buf = NULL;
    hid_t t = H5I_INVALID_HID;
    hsize_t dims[1] = {count};
    if (*st != DS_OK)
        return;
    for (k = 0; k < nv; k++) {
        if (strlen(v[k]) > len)
            len = strlen(v[k]);
        for (const unsigned char *c = (const unsigned char *)v[k]; *c; c++)
            utf8 |= *c >= 0x80;
    }
    buf = calloc(nv, len + 1);
    if (!buf) {
        *st = DS_ERR_NOMEM;
        goto cleanup;
    }
    for (k = 0; k < nv; k++)
        memcpy(buf + k * (len + 1), v[k], strlen(v[k]));
    t = string_type(len, utf8);
    if (t < 0) {
        *st = DS_ERR_EXTERNAL;
        goto cleanup;
    }
    ds__h5_put_attr(loc, name, t, t, count ? 1 : 0, dims, buf, st);
cleanup:
    if (t >= 0)
        H5Tclose(t);
    free(buf);
}

/* H5MD strings are variable-length UTF-8 (issue 26): h5py then returns str, not bytes (it reads
 * every fixed-length string as bytes), and any text fits. The readers here take fixed-length ones
 * of either character set too (files written before), reading each with its own set, since HDF5
 * converts no string between sets. */
static hid_t utf8_type(void) {
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return t;
    if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
        H5Tclose(t);
        return H5I_INVALID_HID;
    }
    return t;
}

/* count variable-length UTF-8 strings as one array (count == 0: a scalar attribute of v[0]). */
void ds__h5_put_utf8_strings(hid_t loc, const char *name, const char *const *v, size_t count,
                             ds_status *st) {
    hsize_t dims[1] = {count};
    if (*st != DS_OK)
        return;
    hid_t t = utf8_type();
    if (t < 0) {
        *st = DS_ERR_EXTERNAL;
        return;
    }
    ds__h5_put_attr(loc, name, t, t, count ? 1 : 0, dims, v, st);
    H5Tclose(t);
}

void ds__h5_put_string(hid_t loc, const char *name, const char *v, ds_status *st) {
    ds__h5_put_strings(loc, name, &v, 0, st);
}

void ds__h5_put_utf8(hid_t loc, const char *name, const char *v, ds_status *st) {
    ds__h5_put_utf8_strings(loc, name, &v, 0, st);
}

/* A group made (and closed) only to hold attributes. */
void ds__h5_put_group(hid_t loc, const char *name, hid_t *out, ds_status *st) {
    *out = H5I_INVALID_HID;
    if (*st != DS_OK)
        return;
    *out = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (*out < 0)
        *st = DS_ERR_EXTERNAL;
}

/* One row of the parameter table (src/model/param_table.c) as an attribute of g. */
void ds__h5_put_param(hid_t g, const ds__param_field *f, const ds_params *p, ds_status *st) {
    ds__h5_put_param_as(g, f, p, 0, st);
}

void ds__h5_put_param_as(hid_t g, const ds__param_field *f, const ds_params *p, int utf8,
                         ds_status *st) {
    const unsigned char *at = (const unsigned char *)p + f->off;
    switch (f->type) {
    case DS__PT_F64:
        ds__h5_put_double(g, f->name, *(const double *)at, st);
        break;
    case DS__PT_U64:
        ds__h5_put_u64(g, f->name, *(const uint64_t *)at, st);
        break;
    case DS__PT_SIZE:
        ds__h5_put_u64(g, f->name, *(const size_t *)at, st);
        break;
    case DS__PT_INT:
        ds__h5_put_int(g, f->name, *(const int *)at, st);
        break;
    default: /* the enums, by name */
        if (utf8)
            ds__h5_put_utf8(g, f->name, ds__param_text(f, p), st);
        else
            ds__h5_put_string(g, f->name, ds__param_text(f, p), st);
        break;
    }
}

/* ---------------------------------------------------------------- attribute readers */

ds_status ds__h5_get_number(hid_t loc, const char *name, hid_t mtype, int scalar_only, void *out) {
    if (H5Aexists(loc, name) <= 0)
        return DS_ERR_NOT_FOUND;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return DS_ERR_NOT_FOUND;
    hid_t sp = H5Aget_space(a), ty = H5Aget_type(a);
    H5T_class_t cls = ty >= 0 ? H5Tget_class(ty) : H5T_NO_CLASS;
    ds_status st = DS_OK;
    if (sp < 0 || (cls != H5T_INTEGER && cls != H5T_FLOAT) ||
        (scalar_only ? H5Sget_simple_extent_type(sp) != H5S_SCALAR
                     : H5Sget_simple_extent_npoints(sp) != 1))
        st = DS_ERR_INVALID;
    else if (H5Aread(a, mtype, out) < 0)
        st = DS_ERR_FORMAT;
    if (ty >= 0)
        H5Tclose(ty);
    if (sp >= 0)
        H5Sclose(sp);
    H5Aclose(a);
    return st;
}

/* A scalar variable-length string attribute a of file type ft, copied into *out. */
static ds_status get_vlen_string(hid_t a, hid_t ft, size_t max, char **out) {
    ds_status st = DS_ERR_FORMAT;
    hid_t mt = H5Tcopy(H5T_C_S1), sp = H5Aget_space(a);
    char *text = NULL;
    if (mt >= 0 && sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1 &&
        H5Tset_size(mt, H5T_VARIABLE) >= 0 && H5Tset_cset(mt, H5Tget_cset(ft)) >= 0 &&
        H5Aread(a, mt, &text) >= 0 && text) {
        size_t len = strlen(text);
        if (max == 0 || len + 1 <= max) {
            *out = malloc(len + 1);
            st = *out ? DS_OK : DS_ERR_NOMEM;
            if (*out)
                memcpy(*out, text, len + 1);
        }
    }
    if (text)
        H5free_memory(text);
    if (sp >= 0)
        H5Sclose(sp);
    if (mt >= 0)
        H5Tclose(mt);
    return st;
}

ds_status ds__h5_get_string(hid_t loc, const char *name, size_t max, char **out) {
    *out = NULL;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return DS_ERR_NOT_FOUND;
    hid_t ft = H5Aget_type(a), mt = H5I_INVALID_HID;
    ds_status st = DS_ERR_FORMAT;
    size_t sz = ft >= 0 ? H5Tget_size(ft) : 0;
    if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0) {
        st = get_vlen_string(a, ft, max, out);
    } else if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) == 0 && sz > 0 &&
               (max == 0 || sz <= max)) {
        char *buf = calloc(sz + 1, 1);
        mt = H5Tcopy(H5T_C_S1);
        if (!buf)
            st = DS_ERR_NOMEM;
        else if (mt >= 0 && H5Tset_size(mt, sz) >= 0 && H5Tset_cset(mt, H5Tget_cset(ft)) >= 0 &&
                 H5Aread(a, mt, buf) >= 0) {
            *out = buf;
            buf = NULL;
            st = DS_OK;
        }
        free(buf);
    }
    if (mt >= 0)
        H5Tclose(mt);
    if (ft >= 0)
        H5Tclose(ft);
    H5Aclose(a);
    return st;
}

ds_status ds__h5_get_string_buf(hid_t loc, const char *name, char *out, size_t len) {
    char *s = NULL;
    ds_status st = ds__h5_get_string(loc, name, 0, &s);
    if (st == DS_OK)
        snprintf(out, len, "%s", s);
    free(s);
    return st;
}
