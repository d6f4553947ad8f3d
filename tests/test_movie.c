/*
 * test_movie.c - the library side of the movie and of Fig. 1 (src/figures/movie.c,
 * src/io/h5md_read.c): ds_frame_render draws non-blank, deterministic frames whose panels show
 * their own data and time, refuses bad input; the extent helpers; ds_plot_attractors writes a PNG
 * of the stated size that is not blank and has the snapshot colours; the H5MD reader gives back
 * exactly what ds_h5md_* wrote and refuses what is not a trajectory.
 *
 * Files go to a fresh temporary directory (tu_tmpdir). PNGs are decoded with libpng when the
 * build found it (DS_TEST_HAVE_PNG); otherwise the decoding case fails, saying why.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "delayswarm.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define W 320
#define H 200

/* Luminance variance of an RGB image (8-bit units squared). */
static double variance(const unsigned char *px, size_t w, size_t h, size_t x0, size_t x1) {
    double s = 0.0, s2 = 0.0, m;
    size_t cnt = 0;
    for (size_t y = 0; y < h; y++)
        for (size_t x = x0; x < x1; x++) {
            const unsigned char *p = px + 3 * (y * w + x);
            double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
            s += l;
            s2 += l * l;
            cnt++;
        }
    m = s / (double)cnt;
    return s2 / (double)cnt - m * m;
}

/* A small made-up configuration: n agents on a circle of radius r around (cx, cy). */
static void circle(size_t n, double r, double cx, double cy, double *pos, double *vel) {
    for (size_t i = 0; i < n; i++) {
        double th = 2.0 * 3.14159265358979323846 * (double)i / (double)n;
        pos[2 * i] = cx + r * cos(th);
        pos[2 * i + 1] = cy + r * sin(th);
        vel[2 * i] = -sin(th);
        vel[2 * i + 1] = cos(th);
    }
}

static void frame_panels(ds_frame_panel pl[2], const double *pos, const double *vel, size_t n) {
    for (int k = 0; k < 2; k++) {
        memset(&pl[k], 0, sizeof pl[k]);
        pl[k].n = n;
        pl[k].pos = pos + (size_t)k * n * 2;
        pl[k].vel = vel + (size_t)k * n * 2;
        pl[k].arrow_scale = 0.1;
        pl[k].title = k ? "#gs = 0.3" : "#gs = 0.1";
        ds_frame_extent_init(pl[k].extent);
        ds_frame_extent_add(pl[k].extent, n, pl[k].pos, pl[k].vel, pl[k].arrow_scale);
    }
}

static void case_frame(void) {
    enum { n = 12 };
    double pos[2 * n * 2], vel[2 * n * 2];
    unsigned char *a = malloc(W * H * 3), *b = malloc(W * H * 3), *c = malloc(W * H * 3);
    ds_frame_panel pl[2];
    ds_status s1, s2, s3;

    circle(n, 0.7, 0.5, 0.5, pos, vel);
    circle(n, 0.1, 3.0, -1.0, pos + n * 2, vel + n * 2);
    frame_panels(pl, pos, vel, n);
    s1 = ds_frame_render(a, W, H, pl, 2, 1.5);
    s2 = ds_frame_render(b, W, H, pl, 2, 1.5);
    s3 = ds_frame_render(c, W, H, pl, 2, 7.25);
    tu_check(s1 == DS_OK && s2 == DS_OK && s3 == DS_OK, "frame: renders", "%s",
             ds_strerror(s1 != DS_OK   ? s1
                         : s2 != DS_OK ? s2
                                       : s3));
    if (s1 == DS_OK) {
        double vl = variance(a, W, H, 0, W / 2), vr = variance(a, W, H, W / 2, W);
        tu_check(vl > 10.0 && vr > 10.0, "frame: both panels are not blank",
                 "variance left %g right %g", vl, vr);
        tu_check(memcmp(a, b, W * H * 3) == 0, "frame: the same input gives the same pixels",
                 "differs");
        tu_check(memcmp(a, c, W * H * 3) != 0,
                 "frame: the time is drawn (other time, other pixels)", "identical");
    }
    free(a);
    free(b);
    free(c);
}

static void case_frame_invalid(void) {
    enum { n = 4 };
    double pos[2 * n * 2], vel[2 * n * 2];
    unsigned char *a = malloc(W * H * 3);
    ds_frame_panel pl[2];
    int ok = 1;

    circle(n, 1.0, 0.0, 0.0, pos, vel);
    circle(n, 1.0, 0.0, 0.0, pos + n * 2, vel + n * 2);
    frame_panels(pl, pos, vel, n);
    ok &= ds_frame_render(NULL, W, H, pl, 2, 0.0) == DS_ERR_INVALID;
    ok &= ds_frame_render(a, W, H, pl, 0, 0.0) == DS_ERR_INVALID;
    ok &= ds_frame_render(a, 8, H, pl, 2, 0.0) == DS_ERR_INVALID;
    ok &= ds_frame_render(a, W, H, pl, 2, NAN) == DS_ERR_INVALID;
    pos[3] = NAN;
    ok &= ds_frame_render(a, W, H, pl, 2, 0.0) == DS_ERR_INVALID;
    pos[3] = 0.0;
    pl[1].arrow_scale = -1.0;
    ok &= ds_frame_render(a, W, H, pl, 2, 0.0) == DS_ERR_INVALID;
    tu_check(ok, "frame: bad input gives DS_ERR_INVALID", "a bad input was accepted");
    /* All agents in one place and no extent: still drawn (unit square around them). */
    pl[1].arrow_scale = 0.0;
    for (size_t i = 0; i < 2 * n; i++)
        pos[n * 2 + i] = 2.0;
    ds_frame_extent_init(pl[1].extent);
    pl[1].vel = NULL;
    tu_check(ds_frame_render(a, W, H, pl, 2, 0.0) == DS_OK,
             "frame: a collapsed swarm with an empty extent is drawn", "refused");
    free(a);
}

static void case_extent(void) {
    double e[4], pos[6] = {0.0, 1.0, NAN, 5.0, 2.0, -1.0}, vel[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    ds_frame_extent_init(e);
    ds_frame_extent_add(e, 3, pos, vel, 3.0);
    tu_check(e[0] == 0.0 && e[1] == 3.0 && e[2] == -1.0 && e[3] == 1.0,
             "extent: positions and arrow tips, NaN skipped", "[%g, %g] x [%g, %g]", e[0], e[1],
             e[2], e[3]);
}

static int png_stats(const char *path, int *w, int *h, double *var, size_t *red, size_t *blue) {
    char why[512];
    unsigned char *px = tu_png_read(path, w, h, why, sizeof why);
    if (!px)
        return 0;
    *var = variance(px, (size_t)*w, (size_t)*h, 0, (size_t)*w);
    *red = *blue = 0;
    for (size_t k = 0; k < (size_t)*w * (size_t)*h; k++) {
        const unsigned char *p = px + 3 * k;
        /* Okabe-Ito vermillion and blue (the snapshot series' first and last colours here). */
        *red += p[0] > 180 && p[1] > 60 && p[1] < 130 && p[2] < 40;
        *blue += p[2] > 150 && p[0] < 40 && p[1] > 80 && p[1] < 150;
    }
    free(px);
    return 1;
}

static void case_attractors_plot(void) {
    enum { n = 30 };
    double pos[3 * n * 2], vel[n * 2], tmpv[n * 2], times[3] = {297.6, 298.8, 300.0};
    ds_snapshot_plot pl[2];
    char path[600], bad[600];
    struct stat sb;
    int w = 0, h = 0;
    double var = 0.0;
    size_t red = 0, blue = 0;
    ds_status st;

    for (int s = 0; s < 3; s++)
        circle(n, 0.05, 0.5 * s, 0.3 * s, pos + (size_t)s * n * 2, s == 2 ? vel : tmpv);
    memset(pl, 0, sizeof pl);
    pl[0] = (ds_snapshot_plot){n, 3, pos, vel, times, "(a) rotating", 0, 0};
    pl[1] = (ds_snapshot_plot){n, 1, pos + 2 * n * 2, vel, times + 2, "(b) ring", 0, 0};
    snprintf(path, sizeof path, "%s/fig1.png", tu_tmpdir());
    st = ds_plot_attractors(path, pl, 2, 900, 450);
    tu_check(st == DS_OK, "attractors plot: written", "%s", ds_strerror(st));
    if (tu_check(png_stats(path, &w, &h, &var, &red, &blue), "attractors plot: decodes as PNG",
                 "libpng missing or cannot read %s", path)) {
        tu_check(w == 900 && h == 450, "attractors plot: stated size", "%d x %d", w, h);
        tu_check(var > 10.0 && red > 20 && blue > 20,
                 "attractors plot: not blank, red and blue snapshots",
                 "variance %g, red %zu, blue %zu pixels", var, red, blue);
    }
    snprintf(bad, sizeof bad, "%s/fig1.gif", tu_tmpdir());
    st = ds_plot_attractors(bad, pl, 2, 0, 0);
    tu_check(st == DS_ERR_INVALID && stat(bad, &sb) != 0,
             "attractors plot: unknown format refused, no file", "%s", ds_strerror(st));
    tu_check(ds_plot_attractors(path, pl, 0, 0, 0) == DS_ERR_INVALID,
             "attractors plot: no panels refused", "accepted");
    remove(path);
}

static void case_trajectory(void) {
    ds_params p = ds_params_default();
    ds_swarm *s = NULL;
    ds_h5md *w = NULL;
    ds_trajectory *t = NULL;
    ds_summary sm;
    char path[600], junk[600];
    double want[3][2 * 8], got[2 * 8], vel[2 * 8], wantv[2 * 8], sigma = 0.0, n = 0.0, x;
    double series[6], dmean[8], dgot[8];
    ds_observables obs[3];
    size_t dim = 0;
    ds_status st;
    int ok = 1;
    FILE *f;

    p.n = 8;
    p.delay.sigma = 0.25;
    p.window_t1 = 0.0;
    p.window_t2 = 0.3;
    snprintf(path, sizeof path, "%s/traj.h5", tu_tmpdir());
    st = ds_swarm_create(&p, &s);
    if (st == DS_OK)
        st = ds_h5md_create(path, s, &w);
    for (int k = 0; k < 3 && st == DS_OK; k++) {
        if (k > 0)
            for (int q = 0; q < 10 && st == DS_OK; q++)
                st = ds_swarm_step(s);
        if (st == DS_OK)
            st = ds_h5md_write_frame(w, s);
        ds_swarm_positions(s, want[k]);
        ds_swarm_observe(s, &obs[k]);
    }
    for (size_t i = 0; s && i < 8; i++) {
        double sum = 0.0;
        for (size_t j = 0; j < 8; j++)
            sum += j == i ? 0.0 : ds_swarm_delay(s, i, j);
        dmean[i] = sum / 7.0;
    }
    ds_swarm_velocities(s, wantv);
    if (st == DS_OK)
        st = ds_swarm_summary(s, NULL, &sm);
    if (st == DS_OK) {
        st = ds_h5md_close(w, &sm, DS_STOP_FINISHED, 1);
        w = NULL;
    }
    if (!tu_check(st == DS_OK, "trajectory: a run is written", "%s", ds_strerror(st)))
        goto cleanup;
    st = ds_trajectory_open(path, &t);
    if (!tu_check(st == DS_OK, "trajectory: opens", "%s", ds_strerror(st)))
        goto cleanup;
    tu_check(ds_trajectory_n(t) == 8 && ds_trajectory_frames(t) == 3,
             "trajectory: agents and frames", "n %zu frames %zu", ds_trajectory_n(t),
             ds_trajectory_frames(t));
    tu_check(ds_trajectory_time(t, 0) == 0.0 && fabs(ds_trajectory_time(t, 2) - 0.2) < 1e-12 &&
                 isnan(ds_trajectory_time(t, 3)),
             "trajectory: times", "%g %g", ds_trajectory_time(t, 0), ds_trajectory_time(t, 2));
    for (size_t k = 0; k < 3 && ok; k++) {
        ok = ds_trajectory_read(t, k, got, k == 2 ? vel : NULL) == DS_OK &&
             memcmp(got, want[k], sizeof got) == 0;
        if (ok && k == 2)
            ok = memcmp(vel, wantv, sizeof vel) == 0;
    }
    tu_check(ok, "trajectory: positions and velocities read back bit for bit", "differ");
    tu_check(ds_trajectory_read(t, 3, got, NULL) == DS_ERR_INVALID,
             "trajectory: frame out of range refused", "accepted");
    tu_check(ds_trajectory_param(t, "sigma", &sigma) == DS_OK && sigma == 0.25 &&
                 ds_trajectory_param(t, "n", &n) == DS_OK && n == 8.0,
             "trajectory: parameters", "sigma %g n %g", sigma, n);
    tu_check(ds_trajectory_param(t, "history", &x) == DS_ERR_NOT_FOUND &&
                 ds_trajectory_param(t, "nonexistent", &x) == DS_ERR_NOT_FOUND,
             "trajectory: string or missing parameter is DS_ERR_NOT_FOUND", "found");
    ok = ds_trajectory_series(t, "mean_distance", series, 6, &dim) == DS_OK && dim == 1;
    for (int k = 0; ok && k < 3; k++)
        ok = series[k] == obs[k].mean_distance;
    tu_check(ok, "trajectory: the <dr>(t) series read back bit for bit", "dim %zu", dim);
    ok = ds_trajectory_series(t, "center_of_mass_velocity", series, 6, &dim) == DS_OK && dim == 2;
    for (int k = 0; ok && k < 3; k++)
        ok = series[2 * k] == obs[k].com_vel[0] && series[2 * k + 1] == obs[k].com_vel[1];
    tu_check(ok, "trajectory: the COM velocity series (2 per frame)", "dim %zu", dim);
    tu_check(ds_trajectory_series(t, "nonexistent", series, 6, &dim) == DS_ERR_NOT_FOUND &&
                 ds_trajectory_series(t, "center_of_mass", series, 5, &dim) == DS_ERR_INVALID &&
                 ds_trajectory_series(t, "a/b", series, 6, &dim) == DS_ERR_INVALID &&
                 ds_trajectory_series(t, "polarization", NULL, 0, &dim) == DS_OK && dim == 1,
             "trajectory: series refusals (missing, too small, a path) and the width alone",
             "accepted");
    ok = ds_trajectory_delay_means(t, dgot) == DS_OK;
    for (int i = 0; ok && i < 8; i++)
        ok = fabs(dgot[i] - dmean[i]) <= 1e-15 * dmean[i];
    tu_check(ok, "trajectory: each agent's mean delay from the stored matrix", "differ");
    ds_trajectory_free(t);
    t = NULL;
    snprintf(junk, sizeof junk, "%s/junk.h5", tu_tmpdir());
    f = fopen(junk, "w");
    if (f) {
        fputs("not hdf5\n", f);
        fclose(f);
    }
    tu_check(ds_trajectory_open(junk, &t) == DS_ERR_IO && t == NULL &&
                 ds_trajectory_open("/nonexistent/x.h5", &t) == DS_ERR_IO,
             "trajectory: non-HDF5 and missing files are DS_ERR_IO", "accepted");
    remove(junk);
cleanup:
    ds_trajectory_free(t);
    ds_h5md_free(w);
    ds_swarm_free(s);
    remove(path);
}

int main(void) {
    case_extent();
    case_frame();
    case_frame_invalid();
    case_attractors_plot();
    case_trajectory();
    return tu_finish();
}
