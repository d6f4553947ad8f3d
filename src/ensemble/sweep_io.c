/*
 * sweep_io.c - a sweep's files: preparing the output (fresh or resumed), the results file with
 * the resolved parameters, the CSVs, the figures of Fig. 2, loading a results file, and merging
 * the results files of shards.
 */
#include "sweep_internal.h"
#include "atomic.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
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

static ds_status load_file(const char *path, ds_sweep **out, char *msg, size_t len) {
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
    return load_file(path, out, msg, msg_len);
}

/* ---------------------------------------------------------------- opening the output */

/* Resuming from a finished results file: its runs count as done (they are not journaled: the
 * file stays until the new one replaces it). */
static ds_status resume_from_results(ds_sweep *sw, const char *output, char *msg, size_t len) {
    ds_sweep *old = NULL;
    char why[512];
    ds_status st = load_file(output, &old, why, sizeof why);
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
    ds_status st = ds__journal_probe(sw->journal_path, &kind, msg, msg_len);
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

/* ---------------------------------------------------------------- outputs */

ds_status ds_sweep_records(const ds_sweep *sw, ds_run_record **runs, size_t *n) {
    *runs = malloc((sw->ndone ? sw->ndone : 1) * sizeof **runs);
    *n = 0;
    if (!*runs)
        return DS_ERR_NOMEM;
    for (uint64_t q = 0; q < sw->total; q++)
        if (sw->done[q])
            (*runs)[(*n)++] = sw->recs[q];
    return DS_OK;
}

ds_status ds_sweep_summaries(const ds_sweep *sw, ds_point_summary **points, size_t *n) {
    ds_run_record *runs = NULL;
    size_t nr = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds_point_summaries(runs, nr, points, n);
    free(runs);
    return st;
}

/* The names of the extra axes joined by commas (the /sweep@axes attribute and the "columns"
 * of /sweep/axis_values); malloc'ed. */
static char *axis_names(const ds_sweep_spec *s) {
    size_t len = 1;
    for (size_t k = 0; k < s->n_axes; k++)
        len += strlen(s->axes[k].param) + 1;
    char *t = malloc(len);
    if (!t)
        return NULL;
    t[0] = '\0';
    for (size_t k = 0; k < s->n_axes; k++) {
        if (k)
            strcat(t, ",");
        strcat(t, s->axes[k].param);
    }
    return t;
}

/* The extra axes as the results file stores them (read_axes reads them back), and the table
 * /sweep/axis_values (points x n_axes) of every point's values: pv[0..3], storage malloc'ed in
 * *store (lengths, lists, table one after the other) and *names. */
static ds_status axes_pvalues(const ds_sweep *sw, ds__pvalue pv[4], void **store, char **names) {
    const ds_sweep_spec *s = &sw->spec;
    size_t total = 0, na = s->n_axes;
    for (size_t k = 0; k < na; k++)
        total += s->axes[k].count;
    *names = axis_names(s);
    uint64_t *lengths = malloc((na + total + (size_t)sw->points * na + 1) * sizeof(uint64_t));
    *store = lengths;
    if (!*names || !lengths)
        return DS_ERR_NOMEM;
    double *lists = (double *)(lengths + na), *table = lists + total, *at = lists;
    for (size_t k = 0; k < na; k++) {
        lengths[k] = s->axes[k].count;
        memcpy(at, s->axes[k].values, s->axes[k].count * sizeof(double));
        at += s->axes[k].count;
    }
    for (uint64_t q = 0; q < sw->points; q++)
        ds_sweep_axis_values(sw, q, table + q * na);
    pv[0] =
        (ds__pvalue){.name = "axes", .kind = DS__PV_STR, .count = strlen(*names), .values = *names};
    pv[1] = (ds__pvalue){
        .name = "axis_lengths", .kind = DS__PV_U64, .axis = 1, .count = na, .values = lengths};
    pv[2] = (ds__pvalue){
        .name = "axis_lists", .kind = DS__PV_F64, .axis = 1, .count = total, .values = lists};
    pv[3] = (ds__pvalue){.name = "axis_values",
                         .kind = DS__PV_F64,
                         .axis = 1,
                         .count = (size_t)sw->points * na,
                         .values = table,
                         .cols = na,
                         .columns = *names};
    return DS_OK;
}

static ds_status write_results_as(const ds_sweep *sw, const char *path, const char *shard) {
    ds__sparam *e = NULL;
    ds__pvalue *pv = NULL;
    ds__results_meta meta;
    ds_run_record *runs = NULL;
    size_t nr = 0, ne = 0, np = 0;
    void *store = NULL;
    char *names = NULL;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds__sweep_serialise(&sw->spec, &e, &ne);
    if (st == DS_OK && !(pv = calloc(ne + 4, sizeof *pv)))
        st = DS_ERR_NOMEM;
    /* The fixed parameters, the model's rows and the samples by name; the extra axes as lists. */
    for (size_t k = 0; st == DS_OK && k < ne; k++)
        if (e[k].role != DS__PR_AXIS)
            pv[np++] = e[k].pv;
    if (st == DS_OK && sw->spec.n_axes > 0 &&
        (st = axes_pvalues(sw, pv + np, &store, &names)) == DS_OK)
        np += 4;
    if (st == DS_OK) {
        memset(&meta, 0, sizeof meta);
        snprintf(meta.signature, sizeof meta.signature, "%s", sw->signature);
        ds__sweep_describe(sw, meta.description, sizeof meta.description);
        snprintf(meta.shard, sizeof meta.shard, "%s", shard);
        meta.total_runs = sw->total;
        st = ds__results_write_params(path, runs, nr, &meta, pv, np);
    }
    free(store);
    free(names);
    free(pv);
    free(e);
    free(runs);
    return st;
}

ds_status ds_sweep_write_results(const ds_sweep *sw, const char *path) {
    char shard[64];
    snprintf(shard, sizeof shard, "%" PRIu64 "/%" PRIu64, sw->shard_k, sw->shard_K);
    return write_results_as(sw, path, shard);
}

/* path.tmp, written by fn, renamed when complete. */
static ds_status write_atomic(const char *path, int (*fn)(FILE *, const void *), const void *arg) {
    char *tmp = ds__tmp_name(path);
    if (!tmp)
        return DS_ERR_NOMEM;
    FILE *f = fopen(tmp, "w");
    int ok = f && fn(f, arg) == 0;
    if (f && fclose(f) != 0)
        ok = 0;
    ds_status st = ds__commit(tmp, path, ok ? DS_OK : DS_ERR_IO);
    free(tmp);
    return st;
}

/* The CSV header: the record's columns, then one per extra axis named after its parameter. */
static int csv_header(FILE *f, const ds__record_type *t, const ds_sweep *sw) {
    const char *names[DS__MAX_AXES];
    for (size_t k = 0; k < sw->spec.n_axes; k++)
        names[k] = sw->spec.axes[k].param;
    return ds__record_csv_header_extra(f, t, names, sw->spec.n_axes);
}

static int csv_row(FILE *f, const ds__record_type *t, const ds_sweep *sw, const void *rec,
                   int64_t point) {
    double v[DS__MAX_AXES];
    if (ds_sweep_axis_values(sw, (uint64_t)point, v) != DS_OK)
        return -1;
    return ds__record_csv_row_extra(f, t, rec, v, sw->spec.n_axes);
}

static int runs_csv(FILE *f, const void *arg) {
    const ds_sweep *sw = arg;
    if (csv_header(f, &ds__run_record_type, sw) != 0)
        return -1;
    for (uint64_t q = 0; q < sw->total; q++)
        if (sw->done[q] &&
            csv_row(f, &ds__run_record_type, sw, &sw->recs[q], sw->recs[q].point) != 0)
            return -1;
    return 0;
}

typedef struct {
    const ds_sweep *sw;
    const ds_point_summary *ps;
    size_t n;
} points_arg;

static int points_csv(FILE *f, const void *arg) {
    const points_arg *pa = arg;
    if (csv_header(f, &ds__point_record_type, pa->sw) != 0)
        return -1;
    for (size_t q = 0; q < pa->n; q++)
        if (csv_row(f, &ds__point_record_type, pa->sw, &pa->ps[q], pa->ps[q].point) != 0)
            return -1;
    return 0;
}

typedef struct {
    const ds_sweep *sw;
    const ds_ic_fit *fits;
    size_t n;
} fits_arg;

static int fits_csv(FILE *f, const void *arg) {
    const fits_arg *fa = arg;
    if (csv_header(f, &ds__ic_fit_type, fa->sw) != 0)
        return -1;
    for (size_t q = 0; q < fa->n; q++)
        if (csv_row(f, &ds__ic_fit_type, fa->sw, &fa->fits[q], fa->fits[q].point) != 0)
            return -1;
    return 0;
}

ds_status ds_sweep_write_ic_csv(const ds_sweep *sw, const char *path) {
    fits_arg fa = {sw, NULL, 0};
    ds_ic_fit *fits = NULL;
    ds_status st = ds_sweep_ic_fits(sw, &fits, &fa.n);
    fa.fits = fits;
    if (st == DS_OK)
        st = write_atomic(path, fits_csv, &fa);
    free(fits);
    return st;
}

ds_status ds_sweep_write_runs_csv(const ds_sweep *sw, const char *path) {
    return write_atomic(path, runs_csv, sw);
}

ds_status ds_sweep_write_points_csv(const ds_sweep *sw, const char *path) {
    points_arg pa = {sw, NULL, 0};
    ds_point_summary *ps = NULL;
    ds_status st = ds_sweep_summaries(sw, &ps, &pa.n);
    pa.ps = ps;
    if (st == DS_OK)
        st = write_atomic(path, points_csv, &pa);
    free(ps);
    return st;
}

/* ---------------------------------------------------------------- merge */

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

ds_status ds_sweep_merge(const char *const *inputs, size_t ninputs, const char *output,
                         const char *csv, uint64_t *present, uint64_t *total, size_t *bad,
                         char *msg, size_t msg_len) {
    ds_sweep *all = NULL, *one = NULL;
    size_t *origin = NULL;
    ds_status st = DS_OK;
    *bad = 0;
    if (!inputs || ninputs < 1 || !output)
        return DS_ERR_INVALID;
    for (size_t q = 0; q < ninputs && st == DS_OK; q++) {
        *bad = q;
        if ((st = load_file(inputs[q], q ? &one : &all, msg, msg_len)) != DS_OK)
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
        *bad = ninputs;
        *present = all->ndone;
        *total = all->total;
        st = write_results_as(all, output, "merged");
        if (st == DS_OK && csv)
            st = ds_sweep_write_runs_csv(all, csv);
        if (st != DS_OK)
            snprintf(msg, msg_len, "cannot write: %s", ds_strerror(st));
    }
    ds_sweep_free(all);
    free(origin);
    return st;
}

/* ---------------------------------------------------------------- Fig. 2 */

static int column_of(char *header, const char *name) {
    int col = 0;
    char *save = NULL;
    for (char *tok = strtok_r(header, ",\r\n", &save); tok;
         tok = strtok_r(NULL, ",\r\n", &save), col++)
        if (!strcmp(tok, name))
            return col;
    return -1;
}

/* One row: the curve of its branch gets the point (sigma, <dr>) if both are finite. */
static ds_status add_point(char *line, const int cols[3], ds_sweep_curve **curves, size_t *n) {
    double sg = NAN, md = NAN;
    char br[64] = "", *save = NULL;
    int col = 0;
    for (char *tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save)) {
        if (col == cols[0])
            sg = strtod(tok, NULL);
        if (col == cols[2])
            md = strtod(tok, NULL);
        if (col == cols[1])
            snprintf(br, sizeof br, "%s", tok);
        col++;
    }
    if (!isfinite(sg) || !isfinite(md))
        return DS_OK;
    size_t c = 0;
    while (c < *n && strcmp((*curves)[c].label, br) != 0)
        c++;
    if (c == *n) {
        ds_sweep_curve *nc = realloc(*curves, (*n + 1) * sizeof *nc);
        if (!nc)
            return DS_ERR_NOMEM;
        *curves = nc;
        memset(&nc[c], 0, sizeof nc[c]);
        snprintf(nc[c].label, sizeof nc[c].label, "%s", br);
        (*n)++;
    }
    ds_sweep_curve *cv = &(*curves)[c];
    if (cv->n < sizeof cv->x / sizeof cv->x[0]) {
        cv->x[cv->n] = sg;
        cv->y[cv->n] = md;
        cv->n++;
    }
    return DS_OK;
}

ds_status ds_sweep_curves_read(const char *path, ds_sweep_curve **curves, size_t *n, char *msg,
                               size_t msg_len) {
    *curves = NULL;
    *n = 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(msg, msg_len, "cannot open '%s': %s", path, strerror(errno));
        return DS_ERR_IO;
    }
    char *line = NULL;
    size_t cap = 0;
    ds_status st = DS_OK;
    int cols[3] = {-1, -1, -1};
    const char *names[3] = {"sigma", "branch", "mean_distance"};
    if (getline(&line, &cap, f) < 0) {
        snprintf(msg, msg_len, "'%s' is empty", path);
        st = DS_ERR_FORMAT;
    }
    for (int k = 0; st == DS_OK && k < 3; k++) {
        char *copy = strdup(line);
        cols[k] = copy ? column_of(copy, names[k]) : -1;
        free(copy);
        if (cols[k] < 0) {
            snprintf(msg, msg_len, "'%s' needs columns sigma, branch and mean_distance", path);
            st = DS_ERR_FORMAT;
        }
    }
    while (st == DS_OK && getline(&line, &cap, f) > 0)
        st = add_point(line, cols, curves, n);
    if (st == DS_ERR_NOMEM)
        snprintf(msg, msg_len, "out of memory");
    if (st != DS_OK) {
        free(*curves);
        *curves = NULL;
        *n = 0;
    }
    free(line);
    fclose(f);
    return st;
}

ds_sweep_figures ds_sweep_figures_of(const ds_sweep_spec *s) {
    if (s->n_agents * s->n_coupling * s->n_mu <= 1)
        return DS_FIGURES_SIGMA;
    if (s->n_mu > 1 || s->n_axes > 0 || s->n_sigma < 2 ||
        (s->n_agents > 1) + (s->n_coupling > 1) != 1)
        return DS_FIGURES_NONE;
    return s->n_coupling > 1 ? DS_FIGURES_PLANE : DS_FIGURES_SIZES;
}

ds_status ds__figure_dims(const ds_figure_size *size, const char *ext, int def_w, int def_h, int *w,
                          int *h) {
    *w = *h = 0;
    if (size == NULL)
        return DS_OK;
    double w_in = size->width_in, h_in = size->height_in;
    if (!isfinite(w_in) || !isfinite(h_in) || !(w_in > 0.0) || h_in < 0.0 || def_w <= 0 ||
        def_h <= 0)
        return DS_ERR_INVALID;
    if (h_in == 0.0)
        h_in = w_in * (double)def_h / (double)def_w;
    double per_in = strcmp(ext, "png") == 0 ? DS_FIGURE_DPI : 72.0;
    double wd = w_in * per_in + 0.5, hd = h_in * per_in + 0.5;
    if (wd < 32.0 || hd < 32.0 || wd >= 16385.0 || hd >= 16385.0)
        return DS_ERR_INVALID;
    *w = (int)wd;
    *h = (int)hd;
    return DS_OK;
}

ds_status ds_sweep_draw_figures(const ds_sweep *sw, const char *dir, const ds_sweep_curve *curves,
                                size_t ncurves) {
    return ds_sweep_draw_figures_sized(sw, dir, curves, ncurves, NULL);
}

ds_status ds_sweep_draw_figures_sized(const ds_sweep *sw, const char *dir,
                                      const ds_sweep_curve *curves, size_t ncurves,
                                      const ds_figure_size *size) {
    const ds_sweep_spec *s = &sw->spec;
    ds_sweep_figures which = ds_sweep_figures_of(s);
    const char *ext[2] = {"png", "pdf"};
    int w[2], h[2];
    if (which == DS_FIGURES_NONE)
        return DS_ERR_INVALID;
    for (int e = 0; e < 2; e++) /* refused before anything is drawn: each figure's aspect */
        if (ds__figure_dims(size, ext[e], 900, 650, &w[e], &h[e]) != DS_OK ||
            ds__figure_dims(size, ext[e], DS__TWO_PANEL_W(size), DS__TWO_PANEL_H(size), &w[e],
                            &h[e]) != DS_OK)
            return DS_ERR_INVALID;
    if (which != DS_FIGURES_SIGMA && mkdir(dir, 0777) != 0 && errno != EEXIST)
        return DS_ERR_IO;
    if (which == DS_FIGURES_PLANE)
        return ds__sweep_draw_plane(sw, dir, size);
    if (which == DS_FIGURES_SIZES)
        return ds__sweep_draw_sizes(sw, dir, size);
    ds_run_record *runs = NULL;
    ds_point_summary *ps = NULL;
    size_t nr = 0, np = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds_point_summaries(runs, nr, &ps, &np);
    if (st == DS_OK && mkdir(dir, 0777) != 0 && errno != EEXIST)
        st = DS_ERR_IO;
    size_t plen = strlen(dir) + 16;
    char *pa = malloc(plen), *pb = malloc(plen);
    if (st == DS_OK && (!pa || !pb))
        st = DS_ERR_NOMEM;
    for (int e = 0; st == DS_OK && e < 2; e++) {
        snprintf(pa, plen, "%s/fig2a.%s", dir, ext[e]);
        snprintf(pb, plen, "%s/fig2b.%s", dir, ext[e]);
        ds_sweep_plot sp = {.runs = runs,
                            .nruns = nr,
                            .points = ps,
                            .npoints = np,
                            .curves = curves,
                            .ncurves = ncurves,
                            .a = s->coupling[0],
                            .n = (size_t)s->agents[0],
                            .mu = s->mu[0]};
        (void)ds__figure_dims(size, ext[e], 900, 650, &sp.width, &sp.height);
        if ((st = ds_plot_sweep_distance(pa, &sp)) == DS_OK)
            st = ds_plot_sweep_probability(pb, &sp);
    }
    if (st == DS_OK && s->ics > 1) /* the basins: Fig. 2c */
        st = ds__sweep_draw_basins(sw, dir, size);
    free(pa);
    free(pb);
    free(runs);
    free(ps);
    return st;
}
