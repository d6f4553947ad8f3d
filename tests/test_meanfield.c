/*
 * test_meanfield.c - the mean-field integrator (meanfield.c) against the closed-form translating
 * and rotating states, and the growth rate of small perturbations against the rightmost root.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "testutil.h"

#include <hdf5.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static ds_meanfield *run(double a, double mu, double sigma, double dt, double t_end,
                         const double v0[2], double swirl) {
    ds_meanfield_params p = ds_meanfield_params_default();
    p.a = a;
    p.delay.mu = mu;
    p.delay.sigma = sigma;
    p.dt = dt;
    p.v0[0] = v0[0];
    p.v0[1] = v0[1];
    p.swirl = swirl;
    ds_meanfield *m = NULL;
    if (ds_meanfield_create(&p, t_end, &m) != DS_OK)
        return NULL;
    ds_stop_reason why;
    ds_meanfield_integrate(m, &why);
    return m;
}

/* max |V| over [t - len, t]. */
static double envelope(const ds_meanfield *m, double t, double len) {
    const double *V;
    size_t n = ds_meanfield_samples(m, NULL, &V);
    double dt = ds_meanfield_dt(m), best = 0;
    for (size_t k = (size_t)((t - len) / dt); k <= (size_t)(t / dt) && k < n; k++)
        best = fmax(best, hypot(V[2 * k], V[2 * k + 1]));
    return best;
}

#define PI 3.14159265358979323846

/* Unwrapped turning of the centre-of-mass velocity of a swarm from t1 on. */
typedef struct {
    double t1, turn, last[2];
    size_t steps;
    int have;
} heading_acc;

static int on_step(void *ctx, const ds_swarm *s) {
    heading_acc *h = ctx;
    ds_observables o;
    if (ds_swarm_time(s) < h->t1 - 1e-9)
        return 0;
    ds_swarm_observe(s, &o);
    if (h->have) {
        h->turn += atan2(h->last[0] * o.com_vel[1] - h->last[1] * o.com_vel[0],
                         h->last[0] * o.com_vel[0] + h->last[1] * o.com_vel[1]);
        h->steps++;
    }
    h->last[0] = o.com_vel[0];
    h->last[1] = o.com_vel[1];
    h->have = 1;
    return 0;
}

/* The collapsed rotating swarm at sigma = 0 (every pair tau = 2), N = 50, a = 2, from the
 * default initial condition: its centre-of-mass speed and frequency over [240, 300]. */
static int swarm_rotation(double dt, double *speed, double *freq, double *spread) {
    ds_params p = ds_params_default();
    ds_swarm *s = NULL;
    heading_acc h = {240.0, 0.0, {0, 0}, 0, 0};
    ds_summary sm;
    ds_stop_reason why;
    p.n = 50;
    p.a = 2.0;
    p.delay.mu = 2.0;
    p.delay.sigma = 0.0;
    p.dt = dt;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return 0;
    int ok = ds_swarm_integrate(s, 300.0, on_step, &h, &why) == DS_OK &&
             ds_swarm_summary(s, NULL, &sm) == DS_OK && sm.state == DS_STATE_ROTATING;
    *speed = sm.com_speed;
    *freq = fabs(h.turn) / ((double)h.steps * dt);
    *spread = sm.mean_distance;
    ds_swarm_free(s);
    return ok;
}

/* Reads dataset name (n doubles expected) of file into buf; 1 on success. */
static int read_doubles(hid_t file, const char *name, size_t n, double *buf) {
    hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
    if (set < 0)
        return 0;
    hid_t space = H5Dget_space(set);
    hssize_t got = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    int ok = got == (hssize_t)n &&
             H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0;
    if (space >= 0)
        H5Sclose(space);
    H5Dclose(set);
    return ok;
}

static double read_attr(hid_t file, const char *obj, const char *name) {
    double v = NAN;
    hid_t at = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (at >= 0) {
        if (H5Aread(at, H5T_NATIVE_DOUBLE, &v) < 0)
            v = NAN;
        H5Aclose(at);
    }
    return v;
}

static int read_string(hid_t file, const char *obj, const char *name, char *out, size_t len) {
    hid_t at = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    int ok = 0;
    if (at >= 0) {
        hid_t t = H5Aget_type(at);
        size_t sz = t >= 0 ? H5Tget_size(t) : 0;
        char *text = NULL; /* a variable-length string (issue 26: h5py reads it as str) */
        if (t >= 0 && H5Tis_variable_str(t) > 0 && H5Aread(at, t, &text) >= 0 && text) {
            ok = strlen(text) < len;
            snprintf(out, len, "%s", text);
            H5free_memory(text);
        } else if (sz > 0 && sz <= len)
            ok = H5Aread(at, t, out) >= 0;
        if (t >= 0)
            H5Tclose(t);
        H5Aclose(at);
    }
    return ok;
}

/* ds_meanfield_write_h5 of a short run, every 7th sample plus the last, read back. */
static void h5_case(void) {
    const double v0[2] = {0.1, 0};
    ds_meanfield *m = run(2, 2, 0.2, 0.01, 20.5, v0, 0.01);
    const char *dir = tu_tmpdir();
    char path[600], tmp[640], kind[64] = "", code[64] = "", state[32] = "";
    snprintf(path, sizeof path, "%s/mf.h5", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    const double *R, *V;
    size_t n = m ? ds_meanfield_samples(m, &R, &V) : 0;
    size_t every = 7, frames = (n - 1) / every + 1 + ((n - 1) % every != 0);
    int ok = m && ds_meanfield_write_h5(m, path, every) == DS_OK;
    struct stat sb;
    ok &= stat(tmp, &sb) != 0;
    double *t = malloc(frames * sizeof *t), *pos = malloc(2 * frames * sizeof *pos);
    double *vel = malloc(2 * frames * sizeof *vel);
    double maxerr = ok ? 0 : 1;
    hid_t f = ok ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    if (f >= 0 && t && pos && vel) {
        ok &= read_doubles(f, "meanfield/time", frames, t) &&
              read_doubles(f, "meanfield/position", 2 * frames, pos) &&
              read_doubles(f, "meanfield/velocity", 2 * frames, vel);
        for (size_t q = 0; ok && q < frames; q++) {
            size_t k = q + 1 == frames ? n - 1 : q * every;
            maxerr = fmax(maxerr, fabs(t[q] - (double)k * 0.01));
            for (int c = 0; c < 2; c++)
                maxerr = fmax(maxerr, fmax(fabs(pos[2 * q + c] - R[2 * k + c]),
                                           fabs(vel[2 * q + c] - V[2 * k + c])));
        }
        ok &= read_attr(f, "parameters", "a") == 2 && read_attr(f, "parameters", "sigma") == 0.2 &&
              read_attr(f, "parameters", "mu") == 2 && read_attr(f, "parameters", "dt") == 0.01 &&
              read_attr(f, "meanfield", "dt") == 0.01;
        ok &= read_string(f, "parameters", "delay_kind", kind, sizeof kind) &&
              !strcmp(kind, "truncated_gaussian");
        ok &= read_string(f, "parameters", "code_version", code, sizeof code) &&
              !strcmp(code, ds_version_string());
        ok &= read_string(f, "summary", "state", state, sizeof state) && state[0] != '\0';
        hid_t at = H5Aopen_by_name(f, "parameters", "format_version", H5P_DEFAULT, H5P_DEFAULT);
        int fv = -1;
        ok &= at >= 0 && H5Aread(at, H5T_NATIVE_INT, &fv) >= 0 && fv == DS_FORMAT_VERSION;
        if (at >= 0)
            H5Aclose(at);
        H5Fclose(f);
    } else {
        ok = 0;
    }
    tu_check(ok && maxerr == 0.0,
             "HDF5 output: /meanfield time, position, velocity (every 7th + last), /parameters, "
             "/summary read back exactly",
             "ok %d, largest difference %.3g, kind '%s', code '%s', state '%s'", ok, maxerr, kind,
             code, state);
    /* A directory that does not exist: DS_ERR_IO, nothing left, and nothing printed by HDF5
     * (stderr is not captured here; the CLI test checks for one line). */
    snprintf(path, sizeof path, "%s/missing/mf.h5", dir);
    ds_status st = m ? ds_meanfield_write_h5(m, path, 1) : DS_ERR_INVALID;
    int bad_ok = st == DS_ERR_IO && stat(path, &sb) != 0;
    bad_ok &= m && ds_meanfield_write_h5(m, path, 0) == DS_ERR_INVALID;
    tu_check(bad_ok, "HDF5 output: unwritable path is DS_ERR_IO, every = 0 invalid", "status %s",
             ds_strerror(st));
    remove(path);
    snprintf(path, sizeof path, "%s/mf.h5", dir);
    remove(path);
    free(t);
    free(pos);
    free(vel);
    ds_meanfield_free(m);
}

/* A list of cases, each a few lines against its oracle, in the order the header documents them:
 * long as a whole, not split because each case reads alone. */

/* ---------------------------------------------------------------- laws other than the Gaussian
 *
 * Oracles written here: the uniform law on [m - h, m + h] has L(i W) = e^{-i W m} sin(W h)/(W h),
 * so C = cos(W m) s, S = sin(W m) s with s = sin(W h)/(W h); the rotating state solves
 * W^2 = a (1 - C(W)) (bisected here from a bracket that holds one sign change) and has
 * r^2 = (1 - a S / W) / W^2. The translating state of any law has speed sqrt(1 - a E[tau]). */
static double uni_gap(double a, double m, double h, double W) {
    return W * W - a * (1 - cos(W * m) * sin(W * h) / (W * h));
}

static void uni_rotation(double a, double m, double h, double lo, double hi, double *W, double *r) {
    double g0 = uni_gap(a, m, h, lo);
    for (int it = 0; it < 200; it++) {
        double x = 0.5 * (lo + hi), g = uni_gap(a, m, h, x);
        if ((g < 0) == (g0 < 0))
            lo = x;
        else
            hi = x;
    }
    *W = 0.5 * (lo + hi);
    double S = sin(*W * m) * sin(*W * h) / (*W * h);
    *r = sqrt((1 - a * S / *W) / (*W * *W));
}

static ds_meanfield *run_law(const ds_delay_dist *d, double a, double dt, double t_end) {
    ds_meanfield_params p = ds_meanfield_params_default();
    p.a = a;
    p.delay = *d;
    p.dt = dt;
    p.swirl = 0.01;
    ds_meanfield *m = NULL;
    if (ds_meanfield_create(&p, t_end, &m) != DS_OK)
        return NULL;
    ds_stop_reason why;
    if (ds_meanfield_integrate(m, &why) != DS_OK || why != DS_STOP_FINISHED) {
        ds_meanfield_free(m);
        return NULL;
    }
    return m;
}

/* The uniform law's rotating state at dt = 0.01 and 0.005 (second order: error ratio ~ 4, as
 * for the Gaussian, docs/analysis.md; the density's jumps at both ends lie inside cells and are
 * integrated exactly by the weights), the library's closed form equal to the test's, the
 * translating state of a gamma law, and an empirical law's samples owned by the mean field. */
static void other_laws(void) {
    char name[240];
    ds_delay_dist u = ds_delay_dist_default();
    u.kind = DS_DELAY_UNIFORM;
    u.lo = 1.5;
    u.hi = 2.5;
    double W, r, err[2][2] = {{0}};
    uni_rotation(2, 2, 0.5, 1.5, 2.0, &W, &r); /* the gap is < 0 at 1.5, > 0 at 2 */
    double fw[4], fr[4];
    size_t nrot = 0;
    ds_meanfield_rotating_states(2, &u, 4, fw, fr, &nrot);
    tu_check(nrot >= 1 && fabs(fw[0] - W) <= 1e-12 && fabs(fr[0] - r) <= 1e-12,
             "uniform: the library's rotating state equals the test's bisection",
             "%zu states, W %.17g vs %.17g", nrot, nrot ? fw[0] : NAN, W);
    int ok = 1;
    for (int k = 0; k < 2; k++) {
        ds_meanfield *m = run_law(&u, 2, k ? 0.005 : 0.01, 300);
        ds_meanfield_summary sm;
        ok &= m && ds_meanfield_summarize(m, &sm) == DS_OK && sm.state == DS_STATE_ROTATING;
        if (m) {
            err[k][0] = fabs(fabs(sm.frequency) - W);
            err[k][1] = fabs(sm.radius - r);
        }
        ds_meanfield_free(m);
    }
    double q0 = err[0][0] / err[1][0], q1 = err[0][1] / err[1][1];
    snprintf(name, sizeof name,
             "uniform [1.5, 2.5], a = 2: rotating W = %.7f r = %.7f; errors %.2g, %.2g at dt = "
             "0.01, ratio %.3f, %.3f to dt = 0.005",
             W, r, err[0][0], err[0][1], q0, q1);
    tu_check(ok && err[0][0] < 2e-4 && err[0][1] < 4e-4 && q0 > 3.6 && q0 < 4.4 && q1 > 3.6 &&
                 q1 < 4.4,
             name, "state or order wrong");

    /* shift 0.5 + Gamma(4, 0.25): E = 1.5; a = 0.3 translates at sqrt(1 - 0.45). The weights
     * reproduce the mean of a linear history exactly (to the 1e-13 tail), so the discrete
     * translating state is the closed form. */
    ds_delay_dist g = ds_delay_dist_default();
    g.kind = DS_DELAY_GAMMA;
    g.shape = 4;
    g.scale = 0.25;
    g.shift = 0.5;
    ds_meanfield *m = run_law(&g, 0.3, 0.01, 300);
    ds_meanfield_summary sm;
    double want = sqrt(1 - 0.3 * 1.5);
    ds_status st = m ? ds_meanfield_summarize(m, &sm) : DS_ERR_STATE;
    tu_check(st == DS_OK && sm.state == DS_STATE_TRANSLATING && fabs(sm.speed - want) < 1e-9 &&
                 fabs(ds_meanfield_translating_speed(0.3, &g) - want) < 1e-15,
             "gamma(4, 0.25) + 0.5, a = 0.3: translating at sqrt(1 - a E[tau])",
             "status %d state %d speed %.17g want %.17g", st, st == DS_OK ? (int)sm.state : -1,
             st == DS_OK ? sm.speed : NAN, want);
    ds_meanfield_free(m);

    /* An empirical law: the mean field keeps its own copy of the samples (the caller's array
     * is overwritten after create; the closed form from the kept parameters is unchanged). */
    double x[] = {1.2, 1.6, 1.9, 2.0, 2.4, 2.9};
    ds_delay_dist e = ds_delay_dist_default();
    e.kind = DS_DELAY_EMPIRICAL;
    e.samples = x;
    e.nsamples = 6;
    ds_meanfield_params p = ds_meanfield_params_default();
    p.a = 0.3;
    p.delay = e;
    double mean = ds_delay_dist_mean(&e);
    st = ds_meanfield_create(&p, 10, &m);
    for (int k = 0; k < 6; k++)
        x[k] = 100;
    ds_meanfield_params kept;
    if (st == DS_OK)
        ds_meanfield_get_params(m, &kept);
    tu_check(st == DS_OK && kept.delay.samples != x && ds_delay_dist_mean(&kept.delay) == mean,
             "empirical law: the mean field owns a copy of the samples", "status %d", st);
    ds_meanfield_free(m);
}

int main(void) {
    char name[160];
    /* Rotating state, second order. The discrete scheme's rotating orbit differs from the
     * closed form by C dt^2 + O(dt^3). Measured (frequency from the heading's turning rate,
     * radius = speed / frequency; both exact on a circle, so the window adds nothing): errors
     * 1.57e-4, 3.92e-5, 9.79e-6, 2.44e-6 in W at dt = 0.02 .. 0.0025, ratios 4.01, 4.007, 4.003.
     * The ratio is 4 (1 + c dt) with c dt ~ 1e-3 at dt = 0.01; [3.6, 4.4] leaves room for that,
     * while a first-order error (ratio 2) or a dt-independent bias of a tenth of the dt = 0.005
     * error (the window-centre estimate the summary used before gave one of 2.5e-5, ratio 2.8)
     * fails. The transient has decayed to 1e-15 in the speed by t = 240. */
    {
        const double v0[2] = {0.1, 0};
        const double dts[3] = {0.02, 0.01, 0.005};
        double eW[3], er[3];
        int ok = 1;
        ds_delay_dist d = ds__gauss(2, 0.2, 0, INFINITY);
        double W[4], r[4];
        size_t n;
        ds_meanfield_rotating_states(2, &d, 4, W, r, &n);
        ok &= n == 1;
        for (int h = 0; h < 3; h++) {
            ds_meanfield *m = run(2, 2, 0.2, dts[h], 300, v0, 0.01);
            ds_meanfield_summary s;
            ok &= m && ds_meanfield_summarize(m, &s) == DS_OK && s.state == DS_STATE_ROTATING;
            eW[h] = fabs(fabs(s.frequency) - W[0]);
            er[h] = fabs(s.radius - r[0]);
            printf("  dt %g: radius %.10f (closed %.10f) frequency %.10f (closed %.10f)\n", dts[h],
                   s.radius, r[0], s.frequency, W[0]);
            ds_meanfield_free(m);
        }
        for (int h = 0; h < 2; h++) {
            double qW = eW[h] / eW[h + 1], qr = er[h] / er[h + 1];
            snprintf(name, sizeof name,
                     "rotating a=2 mu=2 sigma=0.2: error ratio dt %g -> %g is 4 (W %.3f, r %.3f)",
                     dts[h], dts[h + 1], qW, qr);
            tu_check(ok && qW > 3.6 && qW < 4.4 && qr > 3.6 && qr < 4.4, name,
                     "errors W %.3g %.3g, r %.3g %.3g", eW[h], eW[h + 1], er[h], er[h + 1]);
        }
        /* The constant C: |C| dt^2 at dt = 0.01 is 4e-5 in W (measured); 1e-4 bounds it. */
        tu_check(ok && eW[1] < 1e-4 && er[1] < 1e-4,
                 "rotating state at dt = 0.01 within 1e-4 of the closed form", "errors %.3g %.3g",
                 eW[1], er[1]);
    }
    /* At sigma = 0 the full swarm collapses (mean distance 1e-15): every agent is at R and obeys
     * R'' = (1 - |R'|^2) R' - a (N-1)/N (R(t) - R(t - tau)), the mean field with coupling
     * a (N-1)/N. Measured: the swarm's speed and frequency differ from that closed form by
     * 9.6e-5 and 4.6e-5 at dt = 0.01 and by 2.4e-5 and 1.2e-5 at dt = 0.005 (ratios 4.0: the
     * swarm integrator's O(dt^2)), while the closed form at coupling a is 1.1e-2 away. So: at
     * dt = 0.01 within 3e-4 (relative) of a (N-1)/N, and the Richardson extrapolation
     * (4 e(dt/2) - e(dt)) / 3 within 3e-6; and farther than 5e-3 from coupling a. */
    {
        double sp[2], fr[2], spread[2];
        int ok = swarm_rotation(0.01, &sp[0], &fr[0], &spread[0]) &&
                 swarm_rotation(0.005, &sp[1], &fr[1], &spread[1]);
        ds_delay_dist d = ds_delay_dist_default();
        d.kind = DS_DELAY_FIXED;
        d.mu = 2.0;
        double Wn[4], rn[4], Wa[4], ra[4];
        size_t nn = 0, na = 0;
        ds_meanfield_rotating_states(2.0 * 49.0 / 50.0, &d, 4, Wn, rn, &nn);
        ds_meanfield_rotating_states(2.0, &d, 4, Wa, ra, &na);
        ok &= nn == 1 && na == 1 && spread[0] < 1e-9;
        double vN = Wn[0] * rn[0], vA = Wa[0] * ra[0];
        double xs = (4.0 * sp[1] - sp[0]) / 3.0, xf = (4.0 * fr[1] - fr[0]) / 3.0;
        snprintf(name, sizeof name,
                 "sigma=0 swarm N=50 a=2 tau=2 collapsed: speed %.6f freq %.6f vs mean field "
                 "a(N-1)/N %.6f %.6f",
                 sp[0], fr[0], vN, Wn[0]);
        tu_check(ok && fabs(sp[0] - vN) < 3e-4 * vN && fabs(fr[0] - Wn[0]) < 3e-4 * Wn[0] &&
                     fabs(xs - vN) < 3e-6 && fabs(xf - Wn[0]) < 3e-6,
                 name, "dt 0.01: %.3g %.3g; extrapolated %.3g %.3g", sp[0] - vN, fr[0] - Wn[0],
                 xs - vN, xf - Wn[0]);
        tu_check(ok && fabs(sp[0] - vA) > 5e-3 && fabs(fr[0] - Wa[0]) > 5e-3,
                 "the same swarm is not the mean field with coupling a (N-1)/N -> 1",
                 "speed %.6f vs %.6f, freq %.6f vs %.6f", sp[0], vA, fr[0], Wa[0]);
    }
    /* Translating: linear R is reproduced exactly by the scheme (hats integrate linear functions
     * exactly, Heun is exact for constant V), so only the decay of the transient remains. */
    {
        const double v0[2] = {0.3, 0.2};
        ds_meanfield *m = run(0.3, 1, 0.2, 0.01, 300, v0, 0);
        ds_meanfield_summary s;
        ds_meanfield_summarize(m, &s);
        ds_delay_dist d = ds__gauss(1, 0.2, 0, INFINITY);
        double v = ds_meanfield_translating_speed(0.3, &d);
        tu_check(s.state == DS_STATE_TRANSLATING && fabs(s.speed - v) < 1e-8,
                 "translating state a=0.3 mu=1 sigma=0.2 vs sqrt(1 - a E[tau])",
                 "speed %.12f vs %.12f", s.speed, v);
        ds_meanfield_free(m);
    }
    /* Growth rates: a perturbation of 1e-9 stays linear (|V|^2 < 1e-6) until it reaches 1e-3;
     * the windows end before that. The window maximum of an oscillation is off by at most
     * (W dt)^2 / 8 ~ 1e-4 and Heun shifts lambda by O(dt^2 |lambda|^3) ~ 1e-4: a tolerance of
     * 2e-3 on the rate over a window of 10 to 20 units covers these with room. */
    const double pts[][3] = {{2, 2, 0.2}, {1, 1.5, 0.6}, {2, 1, 0},
                             {1, 1.2, 0}, {1, 1.2, 0.4}, {0.8, 1, 0}};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        ds_stability_params sp = ds_stability_params_default();
        sp.a = pts[i][0];
        sp.delay = ds__gauss(pts[i][1], pts[i][2], 0, INFINITY);
        ds_stability_result r;
        ds_stability_compute(&sp, &r);
        double re = creal(r.root[0]), w = fabs(cimag(r.root[0]));
        /* Growth from t = 0 at most e^13, so |V| stays below ~1e-3 * 1e-9 * e^13 / 1e-9 (linear).
         */
        double t2 = re > 0 ? fmin(60, 13.0 / re) : 60;
        /* t2 - t1 a whole number of periods, so the window maxima sit at the same phase; t1 >= 8
         * keeps the next root (at least 1.5 further left here) below e^-12 of the first. */
        double per = w > 0 ? 2 * 3.14159265358979 / w : 0.5;
        double len = fmin(20, t2 - 8), t1 = t2 - (w > 0 ? per * fmax(1.0, floor(len / per)) : len);
        const double v0[2] = {1e-9, 0};
        ds_meanfield *m = run(sp.a, pts[i][1], pts[i][2], 0.005, t2, v0, 0);
        double rate = log(envelope(m, t2, per) / envelope(m, t1, per)) / (t2 - t1);
        snprintf(name, sizeof name, "growth rate a=%g mu=%g sigma=%g: measured %.5f, root %.5f",
                 sp.a, pts[i][1], pts[i][2], rate, re);
        tu_check(fabs(rate - re) < 2e-3, name, "difference %.3g", rate - re);
        ds_meanfield_free(m);
    }
    h5_case();
    {
        ds_meanfield_params p = ds_meanfield_params_default();
        ds_meanfield *m = (ds_meanfield *)&p;
        p.dt = -1;
        int ok = ds_meanfield_create(&p, 10, &m) == DS_ERR_INVALID && m == NULL;
        p = ds_meanfield_params_default();
        p.max_memory = 1000;
        ok &= ds_meanfield_create(&p, 10, &m) == DS_ERR_TOO_BIG;
        ds_meanfield_free(NULL);
        tu_check(ok, "bad parameters rejected", "accepted");
    }
    other_laws();
    return tu_finish();
}
