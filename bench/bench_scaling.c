/*
 * bench_scaling.c - large swarms through the public API: time to create a swarm (delays sampled,
 * stencils built), time per Heun step and per pair-step, the library's memory estimate and the
 * process's resident memory, for N from 50 to 20,000; optionally a PNG of time and memory
 * against N. A benchmark, not a test: it asserts nothing.
 *
 * Usage: bench_scaling [-t threads] [-s steps] [-o plot.png] [N ...]
 *   (default N: 50 150 500 1000 2000 5000 10000 20000; steps: enough for about a second, at
 *   least 100 for N <= 10000 so that one time unit is covered, rounded up to whole time blocks
 *   of DS__BLOCK steps, at least two). Delays 2 +- 0.5, dt = 0.01.
 * For the peak memory of one size run it alone under /usr/bin/time -v.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Resident set size now, from /proc (the high-water mark is what /usr/bin/time reports). */
static double rss_mb(void) {
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, res = 0;
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &res) != 2)
            res = 0;
        fclose(f);
    }
    return (double)res * (double)sysconf(_SC_PAGE_SIZE) / 1048576.0;
}

typedef struct {
    double n, create_s, step_s, ns_pair, est_mb, rss_mb;
} row;

static int measure(size_t n, int threads, size_t steps, row *out) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.threads = threads;
    double rss0 = rss_mb(), t0 = now();
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK) {
        fprintf(stderr, "N = %zu: %s\n", n, ds_strerror(st));
        return -1;
    }
    double t1 = now();
    double pairs = (double)n * (double)(n - 1) / 2.0;
    if (!steps) {
        steps = (size_t)(1.5e9 / pairs) + 1;
        if (n <= 10000 && steps < 100)
            steps = 100;
        /* Whole time blocks (the long pairs are summed once per DS__BLOCK steps), at least 2. */
        steps = (steps + DS__BLOCK - 1) / DS__BLOCK * DS__BLOCK;
        if (steps < 2 * DS__BLOCK)
            steps = 2 * DS__BLOCK;
    }
    for (size_t q = 0; q < steps; q++)
        ds_swarm_step(s);
    double t2 = now();
    out->n = (double)n;
    out->create_s = t1 - t0;
    out->step_s = (t2 - t1) / (double)steps;
    out->ns_pair = out->step_s / pairs * 1e9;
    out->est_mb = (double)ds_params_memory_estimate(&p) / 1048576.0;
    out->rss_mb = rss_mb() - rss0;
    printf("%6zu  %9.3f  %12.6f  %7zu  %10.3f  %9.3f  %10.1f  %10.1f\n", n, out->create_s,
           out->step_s, steps, out->step_s * 100.0, out->ns_pair, out->est_mb, out->rss_mb);
    fflush(stdout);
    ds_swarm_free(s);
    return 0;
}

static void plot(const char *path, const row *r, size_t m, int threads) {
    char title[64];
    snprintf(title, sizeof title, "time, %d thread%s", threads, threads == 1 ? "" : "s");
    ds__fig *fig = NULL;
    if (ds__fig_open(&fig, path, 1200, 500, 2, 1) != DS_OK)
        return;
    double x[32], y1[32], y2[32], y3[32];
    double ymin = INFINITY, ymax = -INFINITY, mmin = INFINITY, mmax = -INFINITY;
    for (size_t q = 0; q < m; q++) {
        x[q] = log10(r[q].n);
        y1[q] = log10(r[q].step_s * 100.0); /* one time unit */
        y2[q] = log10(r[q].est_mb);
        y3[q] = log10(fmax(r[q].rss_mb, 0.01));
        ymin = fmin(ymin, y1[q]);
        ymax = fmax(ymax, y1[q]);
        mmin = fmin(mmin, fmin(y2[q], y3[q]));
        mmax = fmax(mmax, fmax(y2[q], y3[q]));
    }
    ds__fig_panel(fig, x[0] - 0.1, x[m - 1] + 0.1, ymin - 0.3, ymax + 0.3, "log#d10#u N",
                  "log#d10#u seconds per time unit (100 steps)", title, 0);
    ds__fig_line(fig, m, x, y1, ds__colour_series(0), 0);
    ds__fig_points(fig, m, x, y1, ds__colour_series(0), 6);
    ds__fig_text(fig, DS__COORD_PANEL, 0.05, 0.9, 0.0, "measured (slope 2 = O(N#u2#d))",
                 ds__colour_series(0));
    ds__fig_panel(fig, x[0] - 0.1, x[m - 1] + 0.1, mmin - 0.3, mmax + 0.3, "log#d10#u N",
                  "log#d10#u MB", "memory", 0);
    ds__fig_line(fig, m, x, y2, ds__colour_series(1), 0);
    ds__fig_points(fig, m, x, y2, ds__colour_series(1), 6);
    ds__fig_line(fig, m, x, y3, ds__colour_series(2), 1);
    ds__fig_points(fig, m, x, y3, ds__colour_series(2), 6);
    ds__fig_text(fig, DS__COORD_PANEL, 0.05, 0.9, 0.0, "library estimate", ds__colour_series(1));
    ds__fig_text(fig, DS__COORD_PANEL, 0.05, 0.82, 0.0, "resident (measured)",
                 ds__colour_series(2));
    if (ds__fig_close(fig, 1) != DS_OK)
        fprintf(stderr, "plot %s failed\n", path);
}

int main(int argc, char **argv) {
    int threads = 1;
    size_t steps = 0;
    const char *png = NULL;
    size_t ns[32], m = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "-t") && a + 1 < argc)
            threads = atoi(argv[++a]);
        else if (!strcmp(argv[a], "-s") && a + 1 < argc)
            steps = (size_t)strtoul(argv[++a], NULL, 10);
        else if (!strcmp(argv[a], "-o") && a + 1 < argc)
            png = argv[++a];
        else if (m < 32)
            ns[m++] = (size_t)strtoul(argv[a], NULL, 10);
    }
    if (!m) {
        static const size_t def[] = {50, 150, 500, 1000, 2000, 5000, 10000, 20000};
        m = sizeof def / sizeof def[0];
        memcpy(ns, def, sizeof def);
    }
    printf("# threads %d, kernel path %s, delays 2 +- 0.5, dt = 0.01\n", threads,
           ds__cpu_isa_name(ds__cpu_isa()));
    printf("#    N   create s        step s    steps  s per 100  ns/pair-step  estimate MB"
           "  resident MB\n");
    row r[32];
    size_t got = 0;
    for (size_t q = 0; q < m; q++)
        if (measure(ns[q], threads, steps, &r[got]) == 0)
            got++;
    if (png && got > 1)
        plot(png, r, got, threads);
    return 0;
}
