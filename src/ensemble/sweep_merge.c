/*
 * sweep_merge.c - joining the results files of a sweep's shards (ds_sweep_merge): each loaded
 * and checked against the first, a run present twice refused naming the file it is also in, the
 * union written as one results file of shard "merged". The outputs are all or none: both are
 * written complete under their PATH.tmp, then renamed; a failure removes what was made.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"
#include "atomic.h"

#include <inttypes.h>
#include <stdlib.h>
#include <unistd.h>

/* Moves the runs of `from` (file q) into `into`; origin[run] is 1 + the file that gave it. */
static ds_status merge_into(ds_sweep *into, const ds_sweep *from, size_t q, size_t *origin,
                            const char *const *inputs, char *msg, size_t len) {
    for (uint64_t r = 0; r < from->total; r++) {
        if (!from->done[r])
            continue;
        if (into->done[r]) {
            snprintf(msg, len, "run %" PRIu64 " is also in '%s'", r, inputs[origin[r] - 1]);
            return DS_ERR_INVALID;
        }
        ds__sweep_store(into, &from->recs[r]);
        origin[r] = q + 1;
    }
    return DS_OK;
}

/* output and csv (NULL: none) all or none: the results into output.tmp and the CSV into
 * csv.tmp (each writer itself going through a temporary of its own), then renamed; when the
 * CSV's rename fails the results just renamed go too. *bad: ninputs for the results, ninputs + 1
 * for the CSV, at fault. */
static ds_status write_outputs(const ds_sweep *all, const char *output, const char *csv,
                               size_t ninputs, size_t *bad, char *msg, size_t len) {
    char *otmp = ds__tmp_name(output), *ctmp = csv ? ds__tmp_name(csv) : NULL;
    ds_status st = !otmp || (csv && !ctmp) ? DS_ERR_NOMEM : DS_OK;
    *bad = ninputs;
    if (st == DS_OK)
        st = ds__sweep_write_results_as(all, otmp, "merged");
    if (st == DS_OK && csv) {
        *bad = ninputs + 1;
        st = ds_sweep_write_runs_csv(all, ctmp);
    }
    if (st == DS_OK)
        *bad = ninputs;
    st = ds__commit(otmp, output, st);
    if (csv && st == DS_OK) {
        *bad = ninputs + 1;
        if ((st = ds__commit(ctmp, csv, st)) != DS_OK)
            (void)unlink(output); /* the CSV could not follow: none */
    } else if (ctmp) {
        (void)unlink(ctmp);
    }
    if (st != DS_OK)
        snprintf(msg, len, "cannot write '%s': %s", *bad == ninputs ? output : csv,
                 ds_strerror(st));
    free(otmp);
    free(ctmp);
    return st;
}

ds_status ds_sweep_merge(const char *const *inputs, size_t ninputs, const char *output,
                         const char *csv, uint64_t *present, uint64_t *total, size_t *bad,
                         char *msg, size_t msg_len) {
    return ds_sweep_merge_flags(inputs, ninputs, output, csv, DS_SWEEP_MERGE_PARTIAL, present,
                                total, bad, msg, msg_len);
}

ds_status ds_sweep_merge_flags(const char *const *inputs, size_t ninputs, const char *output,
                               const char *csv, unsigned flags, uint64_t *present, uint64_t *total,
                               size_t *bad, char *msg, size_t msg_len) {
    ds_sweep *all = NULL, *one = NULL;
    size_t *origin = NULL;
    ds_status st = DS_OK;
    *bad = 0;
    if (!inputs || ninputs < 1 || !output)
        return DS_ERR_INVALID;
    for (size_t q = 0; q < ninputs && st == DS_OK; q++) {
        *bad = q;
        if ((st = ds__sweep_load_file(inputs[q], q ? &one : &all, msg, msg_len)) != DS_OK)
            break;
        if (q == 0) {
            if (!(origin = calloc((size_t)all->total, sizeof *origin)))
                st = DS_ERR_NOMEM;
            for (uint64_t r = 0; st == DS_OK && r < all->total; r++)
                origin[r] = all->done[r] ? 1 : 0;
            continue;
        }
        ds_sweep_difference d;
        if (ds_sweep_spec_diff(&all->spec, &one->spec, &d)) {
            char where[4200];
            snprintf(where, sizeof where, "%s", inputs[0]);
            ds__sweep_diff_message(&d, where, msg, msg_len);
            st = DS_ERR_INVALID;
        } else {
            st = merge_into(all, one, q, origin, inputs, msg, msg_len);
        }
        ds_sweep_free(one);
        one = NULL;
    }
    if (st == DS_OK) {
        *present = all->ndone;
        *total = all->total;
        if (all->ndone < all->total && !(flags & DS_SWEEP_MERGE_PARTIAL)) {
            *bad = ninputs;
            snprintf(msg, msg_len, "only %" PRIu64 " of %" PRIu64 " runs are present",
                     (uint64_t)all->ndone, (uint64_t)all->total);
            st = DS_ERR_INVALID;
        } else {
            st = write_outputs(all, output, csv, ninputs, bad, msg, msg_len);
        }
    }
    ds_sweep_free(all);
    free(origin);
    return st;
}
