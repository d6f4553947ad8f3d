/*
 * h5util.h - the HDF5 helpers every writer and reader of the library shares (trajectories,
 * mean-field output, sweep results, trajectory reading): silencing HDF5's error printing around
 * our calls, attributes written in the H5MD conventions (fixed-length null-terminated strings,
 * little-endian numbers) and read back. Each ds__h5_put_* does nothing once *st holds an error,
 * so that a run of them needs one check at the end.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_H5UTIL_H
#define DS_H5UTIL_H

#include "delayswarm.h"
#include "internal.h"

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

/* HDF5 prints its error stack by default and the library never prints: every public function
 * that calls HDF5 switches the calling thread's printing off and restores the caller's handler. */
/* While quiet, a failing HDF5 call's error stack is looked at instead of printed: nomem becomes 1
 * when it holds an allocation failure, io when it holds an I/O error, so that a reader can tell
 * the machine's failure (DS_ERR_NOMEM, DS_ERR_IO) from a bad file (ds__h5_nomem). */
typedef struct {
    H5E_auto2_t fn;
    void *data;
    int saved, nomem, io;
} ds__h5_quiet;

void ds__h5_quiet_begin(ds__h5_quiet *g);
void ds__h5_quiet_end(const ds__h5_quiet *g);
/* st, or DS_ERR_NOMEM when st is an error and an HDF5 call failed for memory since g began, or
 * DS_ERR_EXTERNAL when one failed for an I/O error of the system (HDF5's major class H5E_IO: a
 * read, write, seek or close that failed), the machine's failure too, not the file's (DS_ERR_IO
 * stays "cannot be opened", the caller's path at fault). */
ds_status ds__h5_nomem(const ds__h5_quiet *g, ds_status st);

/* Opens path read-only (printing off, as the caller's ds__h5_quiet leaves it). *file is the open
 * file on DS_OK, else H5I_INVALID_HID. Returns DS_ERR_NOMEM when HDF5's error stack says an
 * allocation failed (the machine's failure, not the file's), DS_ERR_FORMAT when the file opens
 * but is not HDF5, DS_ERR_IO when it cannot be opened. H5Fis_hdf5 reports an error when the
 * close of the descriptor it probed with fails (EIO); a read-only close loses nothing, so the
 * probe is then tried once more. */
ds_status ds__h5_open_read(const char *path, hid_t *file);

/*
 * Files under a temporary name. HDF5 1.10 leaves a file whose H5Fclose failed (its cached
 * metadata could not be written: disk full) half-closed, and its exit handler then crashes on
 * it (SIGSEGV in H5F__close_cb). So a file is never closed while its writes may fail unseen:
 *   - ds__h5_create_tmp makes the file with the access properties every writer uses (format of
 *     HDF5 1.8, strong close degree);
 *   - ds__h5_dataset_access gives the access list for datasets, without a raw-data chunk cache,
 *     so that a chunk that does not fit on the disk fails its H5Dwrite rather than the close;
 *   - ds__h5_finish_tmp flushes (the failure of which is reported) and then closes, or, on
 *     failure or when the caller discards the file, truncates it to nothing first (which
 *     frees the space the last flush needs) and closes; then renames path.tmp to path on
 *     success and removes path.tmp otherwise. *file is closed on every path.
 */
hid_t ds__h5_create_tmp(const char *tmp, ds_status *st);
hid_t ds__h5_dataset_access(void);
/* keep: rename on success; st: the caller's status so far (a failure discards the file).
 * Returns the final status: DS_ERR_EXTERNAL if the flush or close failed, DS_ERR_IO if the
 * rename failed. */
ds_status ds__h5_finish_tmp(hid_t *file, const char *tmp, const char *path, int keep, ds_status st);

void ds__h5_put_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                     const hsize_t *dims, const void *buf, ds_status *st);
void ds__h5_put_double(hid_t loc, const char *name, double v, ds_status *st);
void ds__h5_put_int(hid_t loc, const char *name, int v, ds_status *st);
void ds__h5_put_u64(hid_t loc, const char *name, uint64_t v, ds_status *st);
/* count strings as one fixed-length string array (count == 0: a scalar attribute of v[0]). */
void ds__h5_put_strings(hid_t loc, const char *name, const char *const *v, size_t count,
                        ds_status *st);
void ds__h5_put_string(hid_t loc, const char *name, const char *v, ds_status *st);
/* A group, left open in *out for the caller to fill and close. */
void ds__h5_put_group(hid_t loc, const char *name, hid_t *out, ds_status *st);
/* Row f of the parameter table (internal.h) of p as an attribute of g: a number, or an enum by
 * name. */
void ds__h5_put_param(hid_t g, const ds__param_field *f, const ds_params *p, ds_status *st);
/* The same, an enum's name as a variable-length UTF-8 string when utf8 (H5MD files). */
void ds__h5_put_param_as(hid_t g, const ds__param_field *f, const ds_params *p, int utf8,
                         ds_status *st);
/* Variable-length UTF-8 strings (H5MD files, issue 26: h5py returns str), as the two above. */
void ds__h5_put_utf8_strings(hid_t loc, const char *name, const char *const *v, size_t count,
                             ds_status *st);
void ds__h5_put_utf8(hid_t loc, const char *name, const char *v, ds_status *st);

/* Attribute `name` of loc as one number of memory type mtype (H5T_NATIVE_DOUBLE,
 * H5T_NATIVE_UINT64, ...; HDF5 converts) into out: DS_ERR_NOT_FOUND if absent, DS_ERR_INVALID if
 * it is not one integer or floating-point value (with scalar_only, a scalar; otherwise any
 * dataspace of one element), DS_ERR_FORMAT if it cannot be read. */
ds_status ds__h5_get_number(hid_t loc, const char *name, hid_t mtype, int scalar_only, void *out);
/* A fixed-length string attribute of at most max bytes (0: any) into *out, malloc'ed and
 * terminated: DS_ERR_NOT_FOUND if it cannot be opened, DS_ERR_FORMAT if it is no fixed-length
 * string, too long or unreadable, DS_ERR_NOMEM. */
ds_status ds__h5_get_string(hid_t loc, const char *name, size_t max, char **out);
/* ds__h5_get_string into out (len bytes, truncated). */
ds_status ds__h5_get_string_buf(hid_t loc, const char *name, char *out, size_t len);

#endif /* DS_H5UTIL_H */
