/*
 * sweep_open.c - a sweep's output before and after its runs: the shard, opening it fresh or
 * resumed (from its journal or from a finished results file), loading a results file back into a
 * ds_sweep (ds_sweep_load, also the merge's reader), and finishing (the journal removed).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int file_exists(const char *path) {
    struct stat sb;
    return stat(path, &sb) == 0;
}

ds_status ds_sweep_set_shard(ds_sweep *sw, uint64_t k, uint64_t K) {
    if (!sw || K < 1 || k >= K)
        return DS_ERR_INVALID;
    if (sw->opened)
        return DS_ERR_STATE;
    sw->shard_k = k;
    sw->shard_K = K;
    return DS_OK;
}

/* ---------------------------------------------------------------- loading a results file */

/* The extra axes of a results file: /sweep@axes "NAME,NAME", /sweep/axis_lengths (one count
 * each) and /sweep/axis_lists (the lists one after the other), into r. */
static ds_status read_axes(ds__sread *r, const ds__pvalue *names, const ds__pvalue *lengths,
                           const ds__pvalue *lists, char *msg, size_t len) {
    const uint64_t *n = lengths->values;
    const double *v = lists->values;
    size_t used = 0, k = 0;
    char *text = names->count ? strdup(names->values) : NULL, *save = NULL;
    if (names->count && !text)
        return DS_ERR_NOMEM;
    ds_status st = DS_OK;
    for (char *tok = text ? strtok_r(text, ",", &save) : NULL; tok && st == DS_OK;
         tok = strtok_r(NULL, ",", &save), k++) {
        ds__pvalue *slot = k < lengths->count ? ds__sread_slot(r, tok, 1) : NULL;
        if (!slot || n[k] > lists->count - used) {
            st = DS_ERR_FORMAT;
            break;
        }
        slot->values = malloc((n[k] ? n[k] : 1) * sizeof(double));
        if (!slot->values) {
            st = DS_ERR_NOMEM;
            break;
        }
        memcpy(slot->values, v + used, n[k] * sizeof(double));
        slot->count = n[k];
        used += n[k];
    }
    free(text);
    if (st == DS_OK && (k != lengths->count || used != lists->count))
        st = DS_ERR_FORMAT;
    if (st == DS_ERR_FORMAT)
        snprintf(msg, len, "its extra axes (/sweep: axes, axis_lengths, axis_lists) do not agree");
    return st;
}

/* Every parameter of /sweep a reader knows into r: the fixed ones (required), the model's rows
 * and samples (optional: a row absent is at its default), the extra axes. */
static ds_status read_sweep_params(const char *path, ds__sread *r, ds_run_record **runs,
                                   size_t *nruns, ds__results_meta *meta, char *msg, size_t len) {
    enum { NAX = 3 };
    size_t n = DS_SWEEP_P_COUNT + ds__nparam_fields + 1 + NAX, m = 0;
    ds__pvalue *pv = calloc(n, sizeof *pv);
    if (!pv)
        return DS_ERR_NOMEM;
    for (int k = 0; k < DS_SWEEP_P_COUNT; k++)
        pv[m++] = r->fixed[k];
    for (size_t q = 0; q < ds__nparam_fields; q++)
        if (!ds__sweep_spec_sets(&ds__param_fields[q]))
            pv[m++] = r->model[q];
    pv[m++] = r->samples;
    pv[m++] = (ds__pvalue){.name = "axes", .kind = DS__PV_STR, .optional = 1};
    pv[m++] = (ds__pvalue){.name = "axis_lengths", .kind = DS__PV_U64, .axis = 1, .optional = 1};
    pv[m++] = (ds__pvalue){.name = "axis_lists", .kind = DS__PV_F64, .axis = 1, .optional = 1};
    ds_status st = ds__results_read_params(path, runs, nruns, meta, pv, m, msg, len);
    if (st == DS_OK) {
        /* Back into r, by name (ds__sread_slot knows where each one goes). */
        for (size_t k = 0; k < m - NAX; k++) {
            ds__pvalue *slot = ds__sread_slot(r, pv[k].name, 0);
            slot->values = pv[k].values;
            slot->count = pv[k].count;
            pv[k].values = NULL;
        }
        st = read_axes(r, &pv[m - 3], &pv[m - 2], &pv[m - 1], msg, len);
        if (st != DS_OK) {
            free(*runs);
            *runs = NULL;
        }
    }
    for (size_t k = 0; k < m; k++)
        free(pv[k].values);
    free(pv);
    return st;
}

ds_status ds__sweep_load_file(const char *path, ds_sweep **out, char *msg, size_t len) {
    ds__sread r;
    ds__results_meta meta;
    ds_run_record *runs = NULL;
    size_t nruns = 0;
    ds_sweep_spec spec;
    char why[600] = "";
    *out = NULL;
    ds_status st = ds__sread_init(&r);
    if (st == DS_OK)
        st = read_sweep_params(path, &r, &runs, &nruns, &meta, msg, len);
    if (st != DS_OK) {
        ds__sread_free(&r);
        return st;
    }
    st = ds__sread_spec(&r, &spec, msg, len);
    spec.max_memory = SIZE_MAX; /* a stored sweep is read, not run: no memory check */
    if (st == DS_OK && (st = ds_sweep_create(&spec, out, NULL, why, sizeof why)) != DS_OK) {
        snprintf(msg, len, "holds invalid sweep parameters: %s", why);
        st = st == DS_ERR_NOMEM ? st : DS_ERR_FORMAT;
    }
    for (size_t q = 0; st == DS_OK && q < nruns; q++) {
        if (!ds__sweep_matches_plan(*out, &runs[q]) || runs[q].stop_reason == DS_STOP_INTERRUPTED) {
            snprintf(msg, len, "run %lld does not match the plan of its sweep",
                     (long long)runs[q].run);
            st = DS_ERR_FORMAT;
        } else if ((*out)->done[runs[q].run]) {
            snprintf(msg, len, "run %lld appears twice", (long long)runs[q].run);
            st = DS_ERR_FORMAT;
        } else {
            ds__sweep_store(*out, &runs[q]);
        }
    }
    if (st == DS_OK && meta.total_runs != (*out)->total) {
        snprintf(msg, len, "says %" PRIu64 " runs in all, its parameters give %" PRIu64,
                 meta.total_runs, (*out)->total);
        st = DS_ERR_FORMAT;
    }
    if (st == DS_OK)
        snprintf((*out)->file_shard, sizeof(*out)->file_shard, "%s", meta.shard);
    if (st != DS_OK) {
        ds_sweep_free(*out);
        *out = NULL;
    }
    ds__sread_free(&r);
    free(runs);
    return st;
}

ds_status ds_sweep_load(const char *path, ds_sweep **out, char *msg, size_t msg_len) {
    char scratch[8];
    if (!msg) {
        msg = scratch;
        msg_len = sizeof scratch;
    }
    if (!path || !out)
        return DS_ERR_INVALID;
    return ds__sweep_load_file(path, out, msg, msg_len);
}

/* ---------------------------------------------------------------- opening the output */

/* Resuming from a finished results file: its runs count as done (they are not journaled: the
 * file stays until the new one replaces it). */
static ds_status resume_from_results(ds_sweep *sw, const char *output, char *msg, size_t len) {
    ds_sweep *old = NULL;
    char why[512];
    ds_status st = ds__sweep_load_file(output, &old, why, sizeof why);
    if (st != DS_OK) {
        snprintf(msg, len, "'%s' is not a readable results file: %s", output, why);
        return st == DS_ERR_IO ? DS_ERR_FORMAT : st;
    }
    ds_sweep_difference d;
    char shard[64];
    snprintf(shard, sizeof shard, "%" PRIu64 "/%" PRIu64, sw->shard_k, sw->shard_K);
    if (ds_sweep_spec_diff(&sw->spec, &old->spec, &d)) {
        ds__sweep_diff_message(&d, "this sweep", why, sizeof why);
        snprintf(msg, len, "'%s' %s", output, why);
        st = DS_ERR_INVALID;
    } else if (strcmp(old->file_shard, shard) != 0 && strcmp(old->file_shard, "merged") != 0) {
        snprintf(msg, len, "'%s' holds shard %s, this is shard %s", output, old->file_shard, shard);
        st = DS_ERR_INVALID;
    } else {
        for (uint64_t q = sw->shard_k; q < sw->total; q += sw->shard_K)
            if (old->done[q])
                ds__sweep_store(sw, &old->recs[q]);
    }
    ds_sweep_free(old);
    return st;
}

ds_status ds_sweep_open(ds_sweep *sw, const char *output, unsigned flags, char *msg,
                        size_t msg_len) {
    char scratch[8];
    if (!msg) {
        msg = scratch;
        msg_len = sizeof scratch;
    }
    msg[0] = '\0';
    if (!sw || !output)
        return DS_ERR_INVALID;
    if (sw->opened)
        return DS_ERR_STATE;
    free(sw->journal_path);
    if (!(sw->journal_path = malloc(strlen(output) + 16)))
        return DS_ERR_NOMEM;
    sprintf(sw->journal_path, "%s.journal", output);
    ds__journal_kind kind;
    ds_status st = ds__journal_probe(sw->journal_path, sw->spec.max_memory, &kind, msg, msg_len);
    if (st != DS_OK)
        return st;
    int resume = (flags & DS_SWEEP_RESUME) != 0, have_out = file_exists(output);
    if (!resume && kind == DS__JOURNAL_VALID) {
        snprintf(msg, msg_len,
                 "'%s' exists: an unfinished sweep; pass --resume to continue it or delete it",
                 sw->journal_path);
        return DS_ERR_INVALID;
    }
    if (!resume && have_out && !(flags & DS_SWEEP_FORCE)) {
        snprintf(msg, msg_len, "'%s' exists; pass --force to overwrite it", output);
        return DS_ERR_INVALID;
    }
    if (resume && kind == DS__JOURNAL_VALID)
        st = ds__journal_resume(sw, msg, msg_len);
    else {
        if (resume && have_out)
            st = resume_from_results(sw, output, msg, msg_len);
        if (st == DS_OK)
            st = ds__journal_create(sw, msg, msg_len);
    }
    sw->opened = st == DS_OK;
    return st;
}

ds_status ds_sweep_finish(ds_sweep *sw) {
    if (!sw->journal)
        return DS_ERR_STATE;
    int bad = fclose(sw->journal) != 0;
    sw->journal = NULL;
    if (bad || unlink(sw->journal_path) != 0)
        return DS_ERR_IO;
    return DS_OK;
}
