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

static ds_status load_file(const char *path, ds_sweep **out, char *msg, size_t len) {
    ds__pvalue pv[DS_SWEEP_P_COUNT];
    ds__results_meta meta;
    ds_run_record *runs = NULL;
    size_t nruns = 0;
    ds_sweep_spec spec;
    char why[256] = "";
    *out = NULL;
    ds__sweep_pvalue_names(pv);
    ds_status st =
        ds__results_read_params(path, &runs, &nruns, &meta, pv, DS_SWEEP_P_COUNT, msg, len);
    if (st != DS_OK)
        return st;
    st = ds__sweep_spec_from_pvalues(pv, &spec, msg, len);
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
    ds__sweep_pvalues_free(pv);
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

static ds_status write_results_as(const ds_sweep *sw, const char *path, const char *shard) {
    ds__pvalue pv[DS_SWEEP_P_COUNT];
    uint64_t scratch[DS_SWEEP_P_COUNT];
    ds__results_meta meta;
    ds_run_record *runs = NULL;
    size_t nr = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st != DS_OK)
        return st;
    memset(&meta, 0, sizeof meta);
    snprintf(meta.signature, sizeof meta.signature, "%s", sw->signature);
    ds__sweep_describe(sw, meta.description, sizeof meta.description);
    snprintf(meta.shard, sizeof meta.shard, "%s", shard);
    meta.total_runs = sw->total;
    ds__sweep_pvalues(&sw->spec, pv, scratch);
    st = ds__results_write_params(path, runs, nr, &meta, pv, DS_SWEEP_P_COUNT);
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

static int runs_csv(FILE *f, const void *arg) {
    const ds_sweep *sw = arg;
    if (ds__record_csv_header(f, &ds__run_record_type) != 0)
        return -1;
    for (uint64_t q = 0; q < sw->total; q++)
        if (sw->done[q] && ds__record_csv_row(f, &ds__run_record_type, &sw->recs[q]) != 0)
            return -1;
    return 0;
}

typedef struct {
    const ds_point_summary *ps;
    size_t n;
} points_arg;

static int points_csv(FILE *f, const void *arg) {
    const points_arg *pa = arg;
    if (ds__record_csv_header(f, &ds__point_record_type) != 0)
        return -1;
    for (size_t q = 0; q < pa->n; q++)
        if (ds__record_csv_row(f, &ds__point_record_type, &pa->ps[q]) != 0)
            return -1;
    return 0;
}

ds_status ds_sweep_write_runs_csv(const ds_sweep *sw, const char *path) {
    return write_atomic(path, runs_csv, sw);
}

ds_status ds_sweep_write_points_csv(const ds_sweep *sw, const char *path) {
    points_arg pa = {NULL, 0};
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

ds_status ds_sweep_draw_figures(const ds_sweep *sw, const char *dir, const ds_sweep_curve *curves,
                                size_t ncurves) {
    const ds_sweep_spec *s = &sw->spec;
    if (s->n_agents * s->n_coupling * s->n_mu > 1)
        return DS_ERR_INVALID;
    ds_run_record *runs = NULL;
    ds_point_summary *ps = NULL;
    size_t nr = 0, np = 0;
    ds_status st = ds_sweep_records(sw, &runs, &nr);
    if (st == DS_OK)
        st = ds_point_summaries(runs, nr, &ps, &np);
    if (st == DS_OK && mkdir(dir, 0777) != 0 && errno != EEXIST)
        st = DS_ERR_IO;
    const char *ext[2] = {"png", "pdf"};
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
        if ((st = ds_plot_sweep_distance(pa, &sp)) == DS_OK)
            st = ds_plot_sweep_probability(pb, &sp);
    }
    free(pa);
    free(pb);
    free(runs);
    free(ps);
    return st;
}
