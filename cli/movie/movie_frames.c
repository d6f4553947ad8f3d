/*
 * movie_frames.c - the frames of `delayswarm movie` (movie.h): one run per panel, every frame
 * kept in memory (the axes of each panel are fixed from the whole run before the first frame is
 * drawn), or the frames of H5MD trajectories on a common clock.
 *
 * Divergence: a run stops at its divergence; the movie keeps the frames before it, in every
 * panel (they share the clock). A diverged H5MD file is used up to its last finite frame (the
 * run stopped there, so only the last stored frame can hold NaN or inf). Either way m->diverged
 * says so and the command exits 1 after writing the movie.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "delay_law.h"
#include "movie.h"
#include "run_simulation.h"
#include "errors.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void movie_frames_free(movie_frames *m) {
    for (size_t k = 0; k < MOVIE_MAX_PANELS; k++) {
        free(m->pos[k]);
        free(m->vel[k]);
    }
    free(m->times);
}

/* ---------------------------------------------------------------- frames from runs */

static void make_title(movie_frames *m, size_t k, double sigma, double mu, double a, size_t n) {
    m->sigma[k] = sigma;
    m->mu[k] = mu;
    m->a[k] = a;
    snprintf(m->title[k], sizeof m->title[k], "#gs = %g,  #gm = %g,  a = %g,  N = %zu", sigma, mu,
             a, n);
}

static int alloc_panel(movie_frames *m, size_t k, size_t n) {
    m->n[k] = n;
    m->pos[k] = malloc(m->nframes * n * 2 * sizeof(double));
    m->vel[k] = malloc(m->nframes * n * 2 * sizeof(double));
    if (!m->pos[k] || !m->vel[k])
        return cli_runtime_error("out of memory for %zu frames of %zu agents", m->nframes, n);
    return 0;
}

/* The parameters of panel k, checked with the run's length; the window is the last 20%. */
static int panel_params(const movie_options *o, size_t k, ds_params *p) {
    /* The run's length decides the window: its errors are --t-end's. */
    static const cli_param_rename rename[] = {
        {DS_PARAM_WINDOW, "--t-end"}, {DS_PARAM_T_END, "--t-end"}, {DS_PARAM_NONE, NULL}};
    *p = o->p;
    p->delay.sigma = o->sigma[k];
    p->window_t1 = 0.8 * o->t_end;
    p->window_t2 = o->t_end;
    /* Another law: the panel's sigma is its standard deviation at mean --mu. */
    int rc = cli_delay_law_moments(&p->delay, 1, o->p.delay.mu, 1, o->sigma[k]);
    return rc ? rc : cli_check_params(p, o->t_end, rename);
}

/* Steps s to `steps`: 0, 1 when it diverged (or failed, with the message printed: 2). */
static int advance(ds_swarm *s, uint64_t steps) {
    while (ds_swarm_step_count(s) < steps) {
        ds_status st = ds_swarm_step(s);
        if (ds_swarm_stop_reason(s) == DS_STOP_DIVERGED)
            return 1;
        if (st != DS_OK) {
            cli_runtime_error("the run failed at t = %g: %s", ds_swarm_time(s), cli_strerror(st));
            return 2;
        }
    }
    return 0;
}

/* Runs panel k and keeps its frames (m->nframes shrinks when it diverges). */
static int run_panel(const movie_options *o, movie_frames *m, size_t k, uint64_t fsteps,
                     cli_progress *pr) {
    ds_params p;
    ds_swarm *s = NULL;
    ds_summary sm;
    int rc = panel_params(o, k, &p);
    if (rc || (rc = alloc_panel(m, k, p.n)) != 0)
        return rc;
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK)
        return cli_runtime_error("cannot create the swarm: %s", cli_strerror(st));
    for (size_t f = 0; f < m->nframes; f++) {
        int a = advance(s, (uint64_t)f * fsteps);
        if (a == 2 || cli_interrupted()) {
            rc = a == 2 ? DS_EXIT_RUNTIME : cli_runtime_error("interrupted; no movie was written");
            break;
        }
        if (a == 1) { /* frames 0 .. f-1 stay; every panel stops there */
            m->diverged = 1;
            m->div_time = ds_swarm_time(s);
            m->div_sigma = p.delay.sigma;
            m->nframes = f;
            break;
        }
        ds_swarm_positions(s, m->pos[k] + f * p.n * 2);
        ds_swarm_velocities(s, m->vel[k] + f * p.n * 2);
        cli_progress_update(pr, ((double)k + (double)(f + 1) / (double)m->nframes) /
                                    (double)o->npanels);
    }
    make_title(m, k, p.delay.sigma, p.delay.mu, p.a, p.n);
    if (!rc && ds_swarm_summary(s, NULL, &sm) == DS_OK) {
        snprintf(m->state[k], sizeof m->state[k], "%s",
                 ds_swarm_stop_reason(s) == DS_STOP_DIVERGED ? "diverged"
                                                             : ds_state_name(sm.state));
        m->mean_distance[k] = sm.mean_distance;
        m->com_speed[k] = sm.com_speed;
    }
    ds_swarm_free(s);
    return rc;
}

int movie_frames_from_runs(const movie_options *o, movie_frames *m) {
    double ratio = o->frame_every / o->p.dt;
    uint64_t fsteps = (uint64_t)floor(ratio + 0.5);
    size_t nframes;
    cli_progress pr;
    ds_params p;

    if (fsteps < 1 || fabs(ratio - (double)fsteps) > 1e-6 * ratio)
        return cli_usage_error("--frame-every", "%g is not a whole number of steps of --dt %g",
                               o->frame_every, o->p.dt);
    nframes = (size_t)floor(o->t_end / o->frame_every + 1e-9) + 1;
    if ((double)nframes * (double)o->npanels * (double)o->p.n * 32.0 > MOVIE_MAX_FRAME_BYTES)
        return cli_usage_error("--frame-every",
                               "%zu frames of %zu agents in %zu panels would need "
                               "more than 4 GB; use fewer frames",
                               nframes, o->p.n, o->npanels);
    for (size_t k = 0; k < o->npanels; k++)
        if (panel_params(o, k, &p))
            return DS_EXIT_USAGE;
    m->npanels = o->npanels;
    m->nframes = nframes;
    m->times = malloc(nframes * sizeof *m->times);
    if (!m->times)
        return cli_runtime_error("out of memory");
    for (size_t f = 0; f < nframes; f++)
        m->times[f] = (double)f * (double)fsteps * o->p.dt;
    cli_progress_begin(&pr, "movie: runs", o->quiet);
    for (size_t k = 0; k < o->npanels; k++) {
        int rc = run_panel(o, m, k, fsteps, &pr);
        if (rc)
            return rc;
    }
    cli_progress_end(&pr);
    return 0;
}

/* ---------------------------------------------------------------- frames from files */

/* The stored frame whose time is nearest t among the first `usable` (times ascending). */
static size_t nearest_frame(const ds_trajectory *t, size_t usable, double time) {
    size_t lo = 0, hi = usable - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (ds_trajectory_time(t, mid) <= time)
            lo = mid;
        else
            hi = mid;
    }
    return fabs(ds_trajectory_time(t, hi) - time) < fabs(ds_trajectory_time(t, lo) - time) ? hi
                                                                                           : lo;
}

static int all_finite(size_t n, const double *v) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Frames of t that can be drawn: all of them, or all but the last when the run diverged (a
 * diverged run stops, so only its last stored frame can hold NaN or inf). 0 on a read error. */
static size_t usable_frames(const ds_trajectory *t, movie_frames *m, const char *file) {
    size_t nf = ds_trajectory_frames(t), n = ds_trajectory_n(t);
    double *buf = malloc(4 * n * sizeof *buf);
    int finite =
        buf && ds_trajectory_read(t, nf - 1, buf, buf + 2 * n) == DS_OK && all_finite(4 * n, buf);
    int readable = buf != NULL;
    free(buf);
    if (!readable)
        return 0;
    if (finite)
        return nf;
    if (!m->diverged || ds_trajectory_time(t, nf - 1) < m->div_time) {
        m->diverged = 1;
        m->div_time = ds_trajectory_time(t, nf - 1);
        m->div_file = file;
    }
    return nf - 1;
}

/* The common clock of the files: every --frame-every, or every stored frame of the first file. */
static int file_times(const movie_options *o, movie_frames *m, const ds_trajectory *first,
                      size_t usable, double t_first, double t_last) {
    if (o->frame_every_given) {
        m->nframes = (size_t)floor((t_last - t_first) / o->frame_every + 1e-9) + 1;
        m->times = malloc(m->nframes * sizeof *m->times);
        if (!m->times)
            return cli_runtime_error("out of memory");
        for (size_t f = 0; f < m->nframes; f++)
            m->times[f] = t_first + (double)f * o->frame_every;
        return 0;
    }
    size_t c = 0;
    m->times = malloc(usable * sizeof *m->times);
    if (!m->times)
        return cli_runtime_error("out of memory");
    for (size_t f = 0; f < usable; f++) {
        double t = ds_trajectory_time(first, f);
        if (t >= t_first - 1e-9 && t <= t_last + 1e-9)
            m->times[c++] = t;
    }
    m->nframes = c;
    return 0;
}

static int read_panel(const movie_options *o, movie_frames *m, size_t k, const ds_trajectory *t,
                      size_t usable) {
    double a = NAN, mu = NAN, sigma = NAN;
    size_t n = ds_trajectory_n(t);
    if ((double)m->nframes * (double)n * 32.0 * (double)o->nfiles > MOVIE_MAX_FRAME_BYTES)
        return cli_usage_error("--frame-every", "the frames would need more than 4 GB");
    if (alloc_panel(m, k, n))
        return DS_EXIT_RUNTIME;
    for (size_t f = 0; f < m->nframes; f++) {
        size_t src = nearest_frame(t, usable, m->times[f]);
        if (ds_trajectory_read(t, src, m->pos[k] + f * n * 2, m->vel[k] + f * n * 2) != DS_OK)
            return cli_runtime_error("--from: cannot read frame %zu of '%s'", src, o->files[k]);
    }
    (void)ds_trajectory_param(t, "a", &a);
    (void)ds_trajectory_param(t, "mu", &mu);
    (void)ds_trajectory_param(t, "sigma", &sigma);
    make_title(m, k, sigma, mu, a, n);
    return 0;
}

/* The drawing's arithmetic (span, margins, the aspect's scaling: factors below 100) must stay
 * finite: positions beyond MOVIE_MAX_COORD in magnitude are the file's fault, refused (exit 2)
 * rather than failing in the renderer (issue 30: 1e308 gave "cannot render frame 0"). */
#define MOVIE_MAX_COORD 1e300
static int check_reach(const movie_frames *m, size_t k, const char *file) {
    const double *p = m->pos[k];
    for (size_t q = 0; q < 2 * m->n[k] * m->nframes; q++)
        if (fabs(p[q]) > MOVIE_MAX_COORD)
            return cli_usage_error("--from",
                                   "'%s': a position of %g is too far out to draw "
                                   "(at most %g)",
                                   file, p[q], MOVIE_MAX_COORD);
    return 0;
}

int movie_frames_from_files(const movie_options *o, movie_frames *m) {
    ds_trajectory *tr[MOVIE_MAX_PANELS] = {NULL};
    size_t usable[MOVIE_MAX_PANELS];
    double t_last = HUGE_VAL, t_first = -HUGE_VAL;
    int rc = DS_EXIT_USAGE;

    for (size_t k = 0; k < o->nfiles; k++) {
        ds_status st = ds_trajectory_open(o->files[k], &tr[k]);
        if (st == DS_ERR_NOMEM) {
            rc = cli_runtime_error("--from: '%s': out of memory", o->files[k]);
            goto cleanup;
        }
        if (st != DS_OK) {
            cli_usage_error("--from", "'%s': %s", o->files[k],
                            st == DS_ERR_FORMAT ? "not an H5MD trajectory of delayswarm"
                                                : "cannot be opened as an HDF5 file");
            goto cleanup;
        }
        usable[k] = usable_frames(tr[k], m, o->files[k]);
        if (usable[k] == 0) {
            rc = cli_runtime_error("--from: '%s' has no frame before its divergence", o->files[k]);
            goto cleanup;
        }
        t_first = fmax(t_first, ds_trajectory_time(tr[k], 0));
        t_last = fmin(t_last, ds_trajectory_time(tr[k], usable[k] - 1));
    }
    if (o->t_end_given)
        t_last = fmin(t_last, o->t_end);
    if (!(t_last >= t_first)) {
        cli_usage_error("--from", "the files share no time span");
        goto cleanup;
    }
    m->npanels = o->nfiles;
    if ((rc = file_times(o, m, tr[0], usable[0], t_first, t_last)) != 0)
        goto cleanup;
    rc = DS_EXIT_USAGE;
    if (m->nframes == 0) {
        cli_usage_error("--from", "no frames in the common time span");
        goto cleanup;
    }
    for (size_t k = 0; k < o->nfiles; k++)
        if ((rc = read_panel(o, m, k, tr[k], usable[k])) != 0 ||
            (rc = check_reach(m, k, o->files[k])) != 0)
            goto cleanup;
    rc = 0;
cleanup:
    for (size_t k = 0; k < MOVIE_MAX_PANELS; k++)
        ds_trajectory_free(tr[k]);
    return rc;
}
