/*
 * atomic.h - outputs appear only when complete: every file the library writes (H5MD
 * trajectories, checkpoints, results, mean-field files, figures) is written under PATH.tmp and
 * renamed to PATH by ds__commit once everything was written and closed without error; on any
 * failure the temporary is removed, so nothing partial is ever left under either name.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_ATOMIC_H
#define DS_ATOMIC_H

#include "delayswarm.h"

/* PATH.tmp, malloc'ed (the caller frees it, or ds__commit does); NULL if path is NULL or empty
 * or memory runs out. */
char *ds__tmp_name(const char *path);

/* Finishes an output written and closed under tmp: with st == DS_OK renames tmp to path
 * (DS_ERR_IO if the rename fails, for example across file systems); otherwise, or if the
 * rename failed, unlinks tmp (unlink, not remove: a directory of that name is never deleted).
 * Returns the final status (st unless the rename failed). Does not free tmp. A NULL tmp (never
 * created) returns st. */
ds_status ds__commit(const char *tmp, const char *path, ds_status st);

#endif /* DS_ATOMIC_H */
