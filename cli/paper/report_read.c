/*
 * report_read.c - step 2 of the report page (report.h): the values' set-up and the readers of the
 * paper's five steps (the bifurcation and attractors JSON, the continuation CSV, the sweep's
 * results file, the movie CSV), from the files the child commands wrote. CSV columns are found
 * by their header names (the column order of a command may change without breaking the page);
 * JSON values by their path in the document.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include "delayswarm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void report_values_init(report_values *v) {
    memset(v, 0, sizeof *v);
    v->rot_seed = v->ring_seed = v->rot_dr = v->ring_dr = v->ring_dr_se = NAN;
    v->movie_dr[0] = v->movie_dr[1] = NAN;
    v->br_rot.last_sigma = v->br_ring.last_sigma = NAN;
    for (int k = 0; k < REPORT_ZFH_SIGMAS; k++)
        v->zfh[k].sigma = v->zfh[k].a = v->zfh[k].mu = NAN;
}

void report_values_free(report_values *v) {
    for (size_t k = 0; k < v->nsteps; k++)
        free(v->steps[k].cmdline);
    free(v->points);
    v->points = NULL;
    v->npoints = 0;
}

/* The whole file, NUL-terminated (malloc'ed), or NULL: also for a file beyond REPORT_MAX_FILE
 * bytes, or one that cannot seek (a pipe or a device under the child's output name). */
static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && n <= REPORT_MAX_FILE &&
        fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1)) != NULL)
        buf[fread(buf, 1, (size_t)n, f)] = '\0';
    fclose(f);
    return buf;
}

static json *read_json(const char *path) {
    char *text = slurp(path);
    json *j = json_parse(text, NULL, 0);
    free(text);
    return j;
}

/* ---------------------------------------------------------------- JSON results */

void report_read_zfh(const char *path, report_values *v) {
    json *doc = read_json(path);
    const json *panels = json_get(doc, "panels");
    for (size_t k = 0; k < REPORT_ZFH_SIGMAS; k++) {
        const json *p = json_at(panels, k);
        const json *exact = json_get(json_get(p, "zfh"), "exact");
        const json *pts = json_get(exact, "points");
        report_zfh *z = &v->zfh[k];
        if (!p)
            break;
        z->sigma = json_num(json_get(p, "sigma"));
        z->found =
            !strcmp(json_str(json_get(exact, "status")), "ok") && pts && pts->type == JSON_ARRAY;
        z->count = z->found ? pts->n : 0;
        z->a = json_num(json_get(json_at(pts, 0), "a"));
        z->mu = json_num(json_get(json_at(pts, 0), "mu"));
    }
    json_free(doc);
}

/* <dr> of the run with this seed in attractors' runs[] (NAN when absent). */
static double run_distance(const json *runs, double seed) {
    for (size_t k = 0; runs && k < runs->n; k++)
        if (json_num(json_get(json_at(runs, k), "seed")) == seed)
            return json_num(json_get(json_at(runs, k), "mean_distance"));
    return NAN;
}

void report_read_attractors(const char *path, report_values *v) {
    json *doc = read_json(path);
    const json *runs = json_get(doc, "runs");
    v->rot_seed = json_num(json_get(doc, "rotating_seed"));
    v->ring_seed = json_num(json_get(doc, "ring_seed"));
    v->rot_dr = run_distance(runs, v->rot_seed);
    v->ring_dr = run_distance(runs, v->ring_seed);
    json_free(doc);
}

/* The batch-means standard error of the mean of x[0 .. n) (n >= 2 REPORT_BATCHES). */
static double batch_se(const double *x, size_t n) {
    double m[REPORT_BATCHES], mean = 0.0, ss = 0.0;
    size_t b = n / REPORT_BATCHES;
    for (size_t k = 0; k < REPORT_BATCHES; k++) {
        m[k] = 0.0;
        for (size_t q = 0; q < b; q++)
            m[k] += x[n - (REPORT_BATCHES - k) * b + q];
        m[k] /= (double)b;
        mean += m[k] / REPORT_BATCHES;
    }
    for (size_t k = 0; k < REPORT_BATCHES; k++)
        ss += (m[k] - mean) * (m[k] - mean);
    return sqrt(ss / (REPORT_BATCHES - 1) / REPORT_BATCHES);
}

void report_read_ring_series(const char *path, report_values *v) {
    ds_trajectory *t = NULL;
    if (ds_trajectory_open(path, &t) != DS_OK)
        return;
    size_t nf = ds_trajectory_frames(t), dim = 0, first = nf;
    double *x = nf ? malloc(nf * sizeof *x) : NULL;
    if (x && ds_trajectory_series(t, "mean_distance", x, nf, &dim) == DS_OK && dim == 1) {
        double t1 = ds_trajectory_time(t, nf - 1), t0 = 0.8 * t1;
        while (first > 0 && ds_trajectory_time(t, first - 1) >= t0)
            first--;
        if (nf - first >= 2 * REPORT_BATCHES)
            v->ring_dr_se = batch_se(x + first, nf - first);
    }
    free(x);
    ds_trajectory_free(t);
}

void report_read_branch(const char *path, const char *branch, report_branch *b) {
    static const char *const names[] = {"branch", "sigma", "state"};
    int col[3];
    char line[2048], *field[REPORT_MAX_FIELDS];
    FILE *f = report_csv_open(path, names, 3, col);
    memset(b, 0, sizeof *b);
    b->last_sigma = NAN;
    if (!f)
        return;
    while (col[0] >= 0 && col[1] >= 0 && col[2] >= 0 && report_csv_line(f, line, sizeof line)) {
        size_t n = report_csv_split(line, field, REPORT_MAX_FIELDS);
        if (n <= (size_t)col[0] || n <= (size_t)col[1] || n <= (size_t)col[2] ||
            strcmp(field[col[0]], branch) != 0)
            continue;
        if (b->steps == 0) {
            snprintf(b->state, sizeof b->state, "%s", field[col[2]]);
            b->same = 1;
        } else if (strcmp(b->state, field[col[2]]) != 0) {
            b->same = 0;
        }
        b->steps++;
        b->last_sigma = strtod(field[col[1]], NULL);
    }
    fclose(f);
}

void report_read_movie(const char *path, report_values *v) {
    static const char *const names[] = {"panel", "state", "mean_distance"};
    int col[3];
    char line[2048], *field[REPORT_MAX_FIELDS];
    FILE *f = report_csv_open(path, names, 3, col);
    if (!f)
        return;
    while (col[0] >= 0 && col[1] >= 0 && col[2] >= 0 && report_csv_line(f, line, sizeof line)) {
        size_t n = report_csv_split(line, field, REPORT_MAX_FIELDS);
        long panel = n > (size_t)col[0] ? strtol(field[col[0]], NULL, 10) : 0;
        if (panel < 1 || panel > 2 || n <= (size_t)col[1] || n <= (size_t)col[2])
            continue;
        snprintf(v->movie_state[panel - 1], sizeof v->movie_state[0], "%s", field[col[1]]);
        v->movie_dr[panel - 1] = strtod(field[col[2]], NULL);
    }
    fclose(f);
}

/* ---------------------------------------------------------------- the sweep's results file */

void report_read_sweep(const char *path, report_values *v) {
    ds_run_record *runs = NULL;
    ds_point_summary *pts = NULL;
    size_t nruns = 0, npts = 0;
    if (ds_results_read(path, &runs, &nruns, NULL, 0, NULL, 0, NULL) == DS_OK &&
        ds_point_summaries(runs, nruns, &pts, &npts) == DS_OK && npts > 0) {
        v->points = malloc(npts * sizeof *v->points);
        for (size_t k = 0; v->points && k < npts; k++)
            v->points[k] =
                (report_point){pts[k].sigma, pts[k].p_ring, pts[k].p_ring_lo, pts[k].p_ring_hi};
        v->npoints = v->points ? npts : 0;
    }
    free(runs);
    free(pts);
}
