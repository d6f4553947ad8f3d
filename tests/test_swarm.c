/*
 * test_swarm.c - the simulator against closed-form states of the finite-N swarm, its measured
 * order of convergence, and reproducibility (threads, seeds).
 *
 * Closed forms (derived in docs/model.md, "Exact states of the finite swarm"):
 *  - collapsed rotating state, fixed delay tau, A = a(N-1)/N: R = rho e^{i w t} with
 *    w^2 = A (1 - cos w tau) and w^2 rho^2 = 1 - A sin(w tau) / w;
 *  - ring state, fixed delay, COM at rest, each half of the agents equally spaced turning one
 *    way: w^2 = (a/N)(N - 1 + cos w tau), w^2 rho^2 = 1 + (a/N) sin(w tau) / w;
 *  - translating state, any symmetric delays: all v_i = V with |V|^2 = 1 - a (N-1)/N tbar
 *    (tbar the sample mean over pairs), offsets r_i - V t = V [(1-|V|^2)/a - T_i/N],
 *    T_i = sum_{j != i} tau_ij. It is linear in t, which Heun's method and quadratic
 *    interpolation reproduce exactly, so it is held to rounding.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    double w, rho;
    size_t n;
    const double *phase; /* per agent, NULL: all at phase 0 */
    const int *sense;    /* +1 / -1 per agent, NULL: all +1 */
} circle_ctx;

static void circle_history(void *vctx, size_t i, double t, double out[2]) {
    const circle_ctx *c = vctx;
    double ph = (c->phase ? c->phase[i] : 0.0) + (c->sense ? c->sense[i] : 1) * c->w * t;
    out[0] = c->rho * cos(ph);
    out[1] = c->rho * sin(ph);
}

/* Root of g on [lo, hi] by bisection (g(lo), g(hi) of opposite signs). */
static double bisect(double (*g)(double, const double *), const double *par, double lo, double hi) {
    double glo = g(lo, par);
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), gm = g(mid, par);
        if ((gm < 0) == (glo < 0)) {
            lo = mid;
            glo = gm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static double rot_g(double w, const double *par) { /* par: A, tau */
    return w * w - par[0] * (1.0 - cos(w * par[1]));
}

/* Speed and angular velocity of agent i from its velocity over the last step. */
static void measure_rotation(const ds_swarm *s, size_t i, const double *vprev, double dt,
                             double *speed, double *omega) {
    double v[2 * 200];
    ds_swarm_velocities(s, v);
    *speed = hypot(v[2 * i], v[2 * i + 1]);
    double cross = vprev[2 * i] * v[2 * i + 1] - vprev[2 * i + 1] * v[2 * i];
    double dot = vprev[2 * i] * v[2 * i] + vprev[2 * i + 1] * v[2 * i + 1];
    *omega = atan2(cross, dot) / dt;
}

static void test_rotating(double dt, double tol) {
    const size_t n = 50;
    const double a = 2.0, tau = 2.0, A = a * (double)(n - 1) / (double)n;
    double par[2] = {A, tau};
    double w = bisect(rot_g, par, 1.0, 1.98);
    double rho = sqrt((1.0 - A * sin(w * tau) / w) / (w * w));
    circle_ctx cc = {.w = w, .rho = rho, .n = n};
    ds_params p = ds_params_default();
    p.n = n;
    p.a = a;
    p.delay.mu = tau;
    p.dt = dt;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = circle_history;
    p.history_ctx = &cc;
    double init[4 * 50];
    for (size_t i = 0; i < n; i++) {
        init[4 * i] = rho;
        init[4 * i + 1] = 0.0;
        init[4 * i + 2] = 0.0;
        init[4 * i + 3] = rho * w;
    }
    p.initial = init;
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    char name[128];
    snprintf(name, sizeof name, "rotating state N=50 dt=%g", dt);
    if (!tu_check(st == DS_OK, name, "create: %s", ds_strerror(st)))
        return;
    ds_swarm_integrate(s, 20.0 - dt, NULL, NULL, NULL);
    double vprev[100];
    ds_swarm_velocities(s, vprev);
    ds_swarm_step(s);
    double speed, omega;
    measure_rotation(s, 7, vprev, dt, &speed, &omega);
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    double e_speed = fabs(speed - w * rho) / (w * rho), e_w = fabs(omega - w) / w;
    printf("# %s: relative errors speed %.3g omega %.3g\n", name, e_speed, e_w);
    tu_check(e_speed < tol && e_w < tol && ob.mean_distance < 1e-9, name,
             "speed %.9f vs %.9f, omega %.9f vs %.9f, spread %g (tol %g)", speed, w * rho, omega, w,
             ob.mean_distance, tol);
    ds_swarm_free(s);
}

/* sigma = 0, a = 2, mu = 2, N = 50 from a spread cluster: the agents collapse and the centre of
 * mass settles on the closed-form rotating orbit. */
static void test_collapse(void) {
    const size_t n = 50;
    const double a = 2.0, tau = 2.0, A = a * (double)(n - 1) / (double)n;
    double par[2] = {A, tau};
    double w = bisect(rot_g, par, 1.0, 1.98);
    double rho = sqrt((1.0 - A * sin(w * tau) / w) / (w * w));
    circle_ctx cc = {.w = w, .rho = rho, .n = n};
    ds_params p = ds_params_default();
    p.n = n;
    p.dt = 0.01;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = circle_history;
    p.history_ctx = &cc;
    p.window_t1 = 150.0;
    p.window_t2 = 200.0;
    double init[4 * 50];
    uint64_t rng = tu_seed() ^ 0x636f6c6cull;
    for (size_t i = 0; i < n; i++) {
        init[4 * i] = rho + 0.1 * (tu_uniform(&rng) - 0.5);
        init[4 * i + 1] = 0.1 * (tu_uniform(&rng) - 0.5);
        init[4 * i + 2] = 0.1 * (tu_uniform(&rng) - 0.5);
        init[4 * i + 3] = rho * w + 0.1 * (tu_uniform(&rng) - 0.5);
    }
    p.initial = init;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 200.0, NULL, NULL, NULL);
    ds_summary sm;
    ds_swarm_summary(s, NULL, &sm);
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    /* The COM speed of the collapsed state is w rho; the spread decays to rounding. */
    double e = fabs(sm.com_speed - w * rho) / (w * rho);
    printf("# collapse: final spread %.3g, COM speed %.9f vs %.9f\n", ob.mean_distance,
           sm.com_speed, w * rho);
    tu_check(ob.mean_distance < 1e-6 && e < 1e-4 && sm.state == DS_STATE_ROTATING,
             "sigma=0 a=2 mu=2 N=50: collapse onto the rotating state",
             "spread %.3g, speed error %.3g, state %s", ob.mean_distance, e,
             ds_state_name(sm.state));
    ds_swarm_free(s);
}

static double ring_w(size_t n, double a, double tau) {
    double w = sqrt(a);
    for (int it = 0; it < 200; it++)
        w = sqrt(a / (double)n * ((double)n - 1.0 + cos(w * tau)));
    return w;
}

static void test_ring(double dt, double tol) {
    const size_t n = 50, half = 25;
    const double a = 2.0, tau = 2.0;
    double w = ring_w(n, a, tau);
    double rho = sqrt((1.0 + a / (double)n * sin(w * tau) / w) / (w * w));
    double phase[50];
    int sense[50];
    for (size_t i = 0; i < n; i++) {
        sense[i] = i < half ? 1 : -1;
        phase[i] = 6.283185307179586 * (double)(i % half) / (double)half + (i < half ? 0.0 : 0.1);
    }
    circle_ctx cc = {.w = w, .rho = rho, .n = n, .phase = phase, .sense = sense};
    ds_params p = ds_params_default();
    p.n = n;
    p.a = a;
    p.delay.mu = tau;
    p.dt = dt;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = circle_history;
    p.history_ctx = &cc;
    double init[4 * 50];
    for (size_t i = 0; i < n; i++) {
        init[4 * i] = rho * cos(phase[i]);
        init[4 * i + 1] = rho * sin(phase[i]);
        init[4 * i + 2] = -sense[i] * rho * w * sin(phase[i]);
        init[4 * i + 3] = sense[i] * rho * w * cos(phase[i]);
    }
    p.initial = init;
    ds_swarm *s = NULL;
    char name[128];
    snprintf(name, sizeof name, "ring state N=50 dt=%g", dt);
    if (!tu_check(ds_swarm_create(&p, &s) == DS_OK, name, "create failed"))
        return;
    ds_swarm_integrate(s, 20.0 - dt, NULL, NULL, NULL);
    double vprev[100], r[100];
    ds_swarm_velocities(s, vprev);
    ds_swarm_step(s);
    ds_swarm_positions(s, r);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double speed, omega;
        measure_rotation(s, i, vprev, dt, &speed, &omega);
        double rad = hypot(r[2 * i], r[2 * i + 1]);
        worst = fmax(worst, fabs(rad - rho) / rho);
        worst = fmax(worst, fabs(speed - w * rho) / (w * rho));
        worst = fmax(worst, fabs(fabs(omega) - w) / w);
    }
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    printf("# %s: worst relative deviation %.3g\n", name, worst);
    tu_check(worst < tol && ob.n_ccw == half && ob.n_cw == half, name,
             "worst relative deviation %.3g (tol %g); radius %.6f speed %.6f omega %.6f; ccw %zu",
             worst, tol, rho, w * rho, w, ob.n_ccw);
    ds_swarm_free(s);
}

static void test_translating_exact(void) {
    enum { n = 60 };
    ds_params p = ds_params_default();
    p.n = n;
    p.a = 0.5;
    p.delay.mu = 1.0;
    p.delay.sigma = 0.3;
    p.delay_seed = 77;
    p.dt = 0.01;
    p.history = DS_HISTORY_LINEAR;
    /* First a swarm only to read the sampled delays (a pure function of the delay seed). */
    ds_swarm *probe = NULL;
    ds_swarm_create(&p, &probe);
    double tbar = ds_swarm_delay_mean(probe);
    double A = p.a * (double)(n - 1) / (double)n;
    double speed = sqrt(1.0 - A * tbar);
    double V[2] = {speed * 0.6, speed * 0.8};
    double init[4 * n];
    for (size_t i = 0; i < n; i++) {
        double Ti = 0.0;
        for (size_t j = 0; j < n; j++)
            Ti += ds_swarm_delay(probe, i, j);
        double c = (1.0 - speed * speed) / p.a - Ti / (double)n;
        init[4 * i] = V[0] * c;
        init[4 * i + 1] = V[1] * c;
        init[4 * i + 2] = V[0];
        init[4 * i + 3] = V[1];
    }
    ds_swarm_free(probe);
    p.initial = init;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 30.0, NULL, NULL, NULL);
    double v[2 * n], r[2 * n];
    ds_swarm_velocities(s, v);
    ds_swarm_positions(s, r);
    double worst = 0.0, t = ds_swarm_time(s);
    for (size_t i = 0; i < n; i++) {
        worst = fmax(worst, fabs(v[2 * i] - V[0]) + fabs(v[2 * i + 1] - V[1]));
        worst = fmax(worst, fabs(r[2 * i] - init[4 * i] - V[0] * t) / t);
    }
    /* Rounding only: 3000 steps, each adding O(N eps) relative error to O(1) quantities. */
    tu_check(worst < 1e-10, "translating state exact (random delays, linear history)",
             "deviation %.3g", worst);
    /* The same speed against the distribution's exact truncated mean: tbar differs from E[tau]
     * by sampling noise of sd sigma_tau / sqrt(pairs) (pairs are independent draws), which moves
     * the speed by A sd / (2 speed); allow five of those. */
    double et = ds_delay_dist_mean(&p.delay), sd = sqrt(ds_delay_dist_variance(&p.delay));
    double pairs = (double)n * (double)(n - 1) / 2.0;
    double expect = sqrt(1.0 - A * et);
    double allowed = 5.0 * A * sd / sqrt(pairs) / (2.0 * expect);
    double measured = hypot(v[0], v[1]);
    tu_check(fabs(measured - expect) < allowed, "translating speed vs sqrt(1 - a(N-1)/N E[tau])",
             "speed %.6f, closed form with E[tau] %.6f, allowed %.3g", measured, expect, allowed);
    ds_swarm_free(s);
}

/* Final positions of a short run. */
static void final_state(ds_params p, double t_end, double *out) {
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, t_end, NULL, NULL, NULL);
    size_t n = ds_swarm_n(s);
    ds_swarm_positions(s, out);
    ds_swarm_velocities(s, out + 2 * n);
    ds_swarm_free(s);
}

static double maxdiff(const double *x, const double *y, size_t m) {
    double d = 0.0;
    for (size_t q = 0; q < m; q++)
        d = fmax(d, fabs(x[q] - y[q]));
    return d;
}

static void test_convergence(const char *name, ds_params p, double h0, double tol) {
    const size_t n = p.n, m = 4 * n;
    double *y[5];
    for (int lev = 0; lev < 5; lev++) {
        y[lev] = malloc(m * sizeof(double));
        p.dt = h0 / (double)(1 << lev);
        final_state(p, 6.0, y[lev]);
    }
    double e[4], ratio[3];
    for (int lev = 0; lev < 4; lev++)
        e[lev] = maxdiff(y[lev], y[lev + 1], m);
    for (int lev = 0; lev < 3; lev++)
        ratio[lev] = e[lev] / e[lev + 1];
    /* Second order: e(h) = C h^2 (3/4) + O(h^3), so e(h)/e(h/2) = 4 (1 + O(h)); the O(h) term
     * must shrink by halves along the sequence, and the finest ratio lies within tol of 4. */
    tu_check(fabs(ratio[2] - 4.0) < tol && fabs(ratio[2] - 4.0) <= fabs(ratio[0] - 4.0) + 0.05,
             name, "ratios %.4f %.4f %.4f (errors %.3g %.3g %.3g %.3g)", ratio[0], ratio[1],
             ratio[2], e[0], e[1], e[2], e[3]);
    for (int lev = 0; lev < 5; lev++)
        free(y[lev]);
}

static void test_reproducible(void) {
    ds_params p = ds_params_default();
    p.n = 400;
    p.delay.sigma = 0.3;
    p.threads = 1;
    const size_t m = 4 * p.n;
    double *a = malloc(m * sizeof *a), *b = malloc(m * sizeof *b), *c = malloc(m * sizeof *c);
    final_state(p, 1.0, a);
    p.threads = 2;
    final_state(p, 1.0, b);
    tu_check(memcmp(a, b, m * sizeof *a) == 0, "N=400: 1 and 2 threads bit-identical",
             "max difference %g", maxdiff(a, b, m));
    p.delay_seed = 2;
    final_state(p, 1.0, c);
    tu_check(maxdiff(a, c, m) > 1e-6, "different delay seed gives a different run", "difference %g",
             maxdiff(a, c, m));
    p.delay_seed = 1;
    p.seed = 2;
    final_state(p, 1.0, c);
    tu_check(maxdiff(a, c, m) > 1e-3, "different initial seed gives a different run",
             "difference %g", maxdiff(a, c, m));
    free(a);
    free(b);
    free(c);
}

/* ds_params_check_field names the failing field by id, and ds_params_check prefixes its name;
 * an absurd delay is blamed on the delay, an absurd step on the step. */
static void test_run_check(void) {
    static const struct {
        double dt, t_end;
        ds_param_id id;
    } cases[] = {{0.01, 300.0, DS_PARAM_NONE},  {0.01, 1e308, DS_PARAM_T_END},
                 {0.01, 0.004, DS_PARAM_T_END}, {0.01, 0.006, DS_PARAM_NONE},
                 {0.5, 0.1, DS_PARAM_T_END},    {0.01, -1.0, DS_PARAM_T_END},
                 {0.01, 0.0, DS_PARAM_T_END},   {1e-300, 1e-250, DS_PARAM_DT}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = ds_params_default();
        p.dt = cases[c].dt;
        ds_param_id id = DS_PARAM_COUNT;
        char msg[256];
        ds_status st = ds_params_check_run(&p, cases[c].t_end, &id, msg, sizeof msg);
        tu_check((st == DS_OK) == (cases[c].id == DS_PARAM_NONE) && id == cases[c].id,
                 "run check: step count in range", "dt %g t_end %g: id %d (want %d) '%s'",
                 cases[c].dt, cases[c].t_end, (int)id, (int)cases[c].id, msg);
    }
    ds_params p = ds_params_default();
    p.window_t1 = 10.0;
    p.window_t2 = 20.0;
    ds_param_id id = DS_PARAM_NONE;
    tu_check(ds_params_check_run(&p, 15.0, &id, NULL, 0) == DS_ERR_INVALID && id == DS_PARAM_WINDOW,
             "run check: window after t_end", "id %d", (int)id);
}

/* The rule for a t_end that is not a multiple of dt (issue 30, item 16; docs/model.md "Step
 * counts"): the run ends at the step nearest t_end, k_end = round(t_end / dt), so its time lies
 * within dt / 2 of t_end, before or after it, a tie (1 / 0.4 = 2.5) going up; the CLI and Python
 * take the same count (python/tests/test_swarm.py, bit-identical with the CLI). The oracle: the
 * count worked out by hand for each case. The distance's bound adds the rounding of k * dt and
 * of the difference (one unit in the last place of t each). */
static void test_t_end_rounding(void) {
    static const struct {
        double dt, t_end;
        uint64_t steps;
    } cases[] = {{0.6, 1.0, 2}, {0.3, 1.0, 3}, {0.4, 1.0, 3}, {0.25, 1.0, 4}, {0.7, 1.0, 1}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = ds_params_default();
        p.n = 4;
        p.dt = cases[c].dt;
        p.delay.mu = 0.2;
        p.delay.sigma = 0.0;
        ds_swarm *s = NULL;
        ds_stop_reason why = DS_STOP_NONE;
        ds_status st = ds_params_check_run(&p, cases[c].t_end, NULL, NULL, 0);
        if (st == DS_OK)
            st = ds_swarm_create(&p, &s);
        if (st == DS_OK)
            st = ds_swarm_integrate(s, cases[c].t_end, NULL, NULL, &why);
        uint64_t k = s ? ds_swarm_step_count(s) : 0;
        double t = s ? ds_swarm_time(s) : -1.0;
        tu_check(st == DS_OK && k == cases[c].steps && t == (double)k * p.dt &&
                     fabs(t - cases[c].t_end) <= 0.5 * p.dt + 2.0 * DBL_EPSILON * t,
                 "t_end not a multiple of dt: the nearest step",
                 "dt %g t_end %g: status %d, %llu steps (want %llu), time %.17g", cases[c].dt,
                 cases[c].t_end, (int)st, (unsigned long long)k, (unsigned long long)cases[c].steps,
                 t);
        ds_swarm_free(s);
    }
}

static void test_param_fields(void) {
    static const struct {
        const char *what;
        ds_param_id id;
    } cases[] = {{"n = 1", DS_PARAM_N},           {"a = -1", DS_PARAM_A},
                 {"dt = 0", DS_PARAM_DT},         {"sigma = -0.1", DS_PARAM_SIGMA},
                 {"mu = 1e19", DS_PARAM_MU},      {"dt = 1e-12", DS_PARAM_DT},
                 {"window 5:1", DS_PARAM_WINDOW}, {"box = 0", DS_PARAM_BOX}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = ds_params_default();
        switch (c) {
        case 0:
            p.n = 1;
            break;
        case 1:
            p.a = -1.0;
            break;
        case 2:
            p.dt = 0.0;
            break;
        case 3:
            p.delay.sigma = -0.1;
            break;
        case 4:
            p.delay.mu = 1e19;
            break;
        case 5:
            p.dt = 1e-12;
            break;
        case 6:
            p.window_t1 = 5.0;
            p.window_t2 = 1.0;
            break;
        default:
            p.box = 0.0;
            break;
        }
        ds_param_id id = DS_PARAM_COUNT;
        char reason[256], msg[256], want[64];
        ds_status st = ds_params_check_field(&p, &id, reason, sizeof reason);
        ds_params_check(&p, msg, sizeof msg);
        snprintf(want, sizeof want, "%s: ", ds_param_name(cases[c].id));
        tu_check(st == DS_ERR_INVALID && id == cases[c].id && reason[0] &&
                     strncmp(msg, want, strlen(want)) == 0 && strstr(msg, reason),
                 "params check names the field", "%s: id %d (want %d), '%s'", cases[c].what,
                 (int)id, (int)cases[c].id, msg);
    }
    ds_params many = ds_params_default();
    many.threads =
        DS_MAX_THREADS + 1; /* a checkpoint asking for 100,000 threads ran out of memory */
    ds_param_id tid = DS_PARAM_NONE;
    tu_check(ds_params_check_field(&many, &tid, NULL, 0) == DS_ERR_INVALID &&
                 tid == DS_PARAM_THREADS,
             "params check: threads bounded", "id %d", (int)tid);
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    tu_check(ds_memory_limit(12345) == 12345 && ds_memory_limit(0) == (size_t)pages * (size_t)page,
             "memory limit: max_memory, or the physical memory for 0", "%zu", ds_memory_limit(0));
    ds_params ok = ds_params_default();
    ds_param_id id = DS_PARAM_COUNT;
    tu_check(ds_params_check_field(&ok, &id, NULL, 0) == DS_OK && id == DS_PARAM_NONE,
             "params check: defaults pass", "id %d", (int)id);
}

/* Step counts: zero-step runs, absurd or past times refused before any conversion; memory
 * estimates saturate rather than wrap, and a saturated estimate is never "within the limit". */
static void test_limits(void) {
    ds_params p = ds_params_default();
    p.n = 5;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    ds_stop_reason why = DS_STOP_NONE;
    ds_status st = ds_swarm_integrate(s, 0.004, NULL, NULL, &why);
    tu_check(st == DS_OK && why == DS_STOP_FINISHED && ds_swarm_step_count(s) == 0,
             "t_end below dt/2: no step, finished", "status %s steps %llu", ds_strerror(st),
             (unsigned long long)ds_swarm_step_count(s));
    const double absurd[] = {1e308, INFINITY, NAN, -1.0, 4.6e13};
    int refused = 1;
    for (size_t q = 0; q < sizeof absurd / sizeof absurd[0]; q++)
        refused &= ds_swarm_integrate(s, absurd[q], NULL, NULL, NULL) == DS_ERR_INVALID &&
                   ds_swarm_step_count(s) == 0;
    tu_check(refused, "t_end 1e308, inf, NaN, -1, 4.6e15 steps: DS_ERR_INVALID, no step",
             "accepted one");
    ds_swarm_integrate(s, 1.0, NULL, NULL, NULL);
    st = ds_swarm_integrate(s, 0.996, NULL, NULL, &why);
    tu_check(st == DS_OK && why == DS_STOP_FINISHED && ds_swarm_step_count(s) == 100,
             "t_end within dt/2 before now: nothing to do", "status %s", ds_strerror(st));
    st = ds_swarm_integrate(s, 0.5, NULL, NULL, NULL);
    tu_check(st == DS_ERR_INVALID && ds_swarm_step_count(s) == 100,
             "t_end before now: DS_ERR_INVALID", "status %s", ds_strerror(st));
    ds_swarm_free(s);

    ds_params q = ds_params_default();
    q.delay.mu = NAN;
    size_t e_nan = ds_params_memory_estimate(&q);
    q = ds_params_default();
    q.delay.mu = 1e300;
    size_t e_huge = ds_params_memory_estimate(&q);
    q = ds_params_default();
    q.n = (size_t)1 << 40;
    size_t e_n = ds_params_memory_estimate(&q);
    tu_check(e_nan == SIZE_MAX && e_huge == SIZE_MAX && e_n == SIZE_MAX,
             "memory estimate saturates (NaN delay, mu 1e300, n 2^40)", "%zu %zu %zu", e_nan,
             e_huge, e_n);
    /* 4e9 agents pass the agent check; the pair count would wrap an allocation's size. */
    q = ds_params_default();
    q.n = 4000000000u;
    q.max_memory = SIZE_MAX;
    q.stencils = DS_STENCILS_STORED; /* (auto would regenerate them: O(N) memory, no wrap) */
    s = NULL;
    st = ds_swarm_create(&q, &s);
    tu_check(st == DS_ERR_TOO_BIG && s == NULL, "4e9 agents with no memory limit: DS_ERR_TOO_BIG",
             "status %s", ds_strerror(st));
}

/* One Heun step of N = 2 agents with coupling c = a/N, by hand: dr = v, dv = (1 - |v|^2) v
 * - c (r_i - d_i), with d_i (d1_i) agent i's partner delayed at t_k (t_{k+1}). x: r0, r1, v0,
 * v1 (8 doubles), replaced by the state at t_{k+1}. */
static void heun2(double *x, double c, double dt, const double d[4], const double d1[4]) {
    double a[4], rp[4], vp[4], ap[4];
    for (int i = 0; i < 2; i++) {
        const double *r = x + 2 * i, *v = x + 4 + 2 * i;
        double prop = 1.0 - (v[0] * v[0] + v[1] * v[1]);
        for (int c2 = 0; c2 < 2; c2++) {
            a[2 * i + c2] = prop * v[c2] - c * (r[c2] - d[2 * i + c2]);
            rp[2 * i + c2] = r[c2] + dt * v[c2];
            vp[2 * i + c2] = v[c2] + dt * a[2 * i + c2];
        }
    }
    for (int i = 0; i < 2; i++) {
        const double *v = vp + 2 * i;
        double prop = 1.0 - (v[0] * v[0] + v[1] * v[1]);
        for (int c2 = 0; c2 < 2; c2++)
            ap[2 * i + c2] = prop * v[c2] - c * (rp[2 * i + c2] - d1[2 * i + c2]);
    }
    for (int q = 0; q < 4; q++) {
        x[q] += 0.5 * dt * (x[4 + q] + vp[q]);
        x[4 + q] += 0.5 * dt * (a[q] + ap[q]);
    }
}

/* DS_HISTORY_ZERO: r_j(t) = 0 for t < 0. N = 2, a fixed delay tau = 5 dt (dt = 2^-4, so the
 * delayed times are history nodes): the first step sees its partner at 0 in both Heun stages,
 * which a hand-computed step reproduces; at t > tau the delayed terms read the trajectory (the
 * snapshot's past, ds_history_eval, as the hand step's partner positions), not zeros. */
static void test_history_zero(void) {
    const double dt = 0.0625, tau = 5.0 * dt, c = 1.0;            /* a = 2, N = 2 */
    double init[8] = {0.8, -0.3, 0.6, 0.4, -0.2, 0.9, 0.5, -0.7}; /* x, y, vx, vy per agent */
    ds_params p = ds_params_default();
    p.n = 2;
    p.delay.kind = DS_DELAY_FIXED;
    p.delay.mu = tau;
    p.dt = dt;
    p.initial = init;
    p.history = DS_HISTORY_ZERO;
    ds_swarm *s = NULL, *k = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    p.history = DS_HISTORY_CONSTANT;
    ds_status st2 = ds_swarm_create(&p, &k);
    if (!tu_check(st == DS_OK && st2 == DS_OK &&
                      !strcmp(ds_history_kind_name(DS_HISTORY_ZERO), "zero"),
                  "zero history: create", "%s %s", ds_strerror(st), ds_strerror(st2)))
        return;
    double x[8] = {init[0], init[1], init[4], init[5], init[2], init[3], init[6], init[7]};
    const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    heun2(x, c, dt, zero, zero);
    double got[8], other[8];
    ds_swarm_step(s);
    ds_swarm_positions(s, got);
    ds_swarm_velocities(s, got + 4);
    ds_swarm_step(k);
    ds_swarm_positions(k, other);
    ds_swarm_velocities(k, other + 4);
    double e = maxdiff(x, got, 8), e_const = maxdiff(other, got, 8);
    printf("# zero history, first step: |library - hand| = %.3g, |zero - constant| = %.3g\n", e,
           e_const);
    tu_check(e < 1e-15 && e_const > 1e-3, "zero history: first Heun step = the hand step",
             "difference %g (from the constant history %g)", e, e_const);
    ds_swarm_free(k);
    /* Steps 1 .. 19 (t = 1.25 > tau + dt), then one more by hand with the stored past. */
    for (int q = 1; q < 20; q++)
        ds_swarm_step(s);
    ds_history *h = NULL;
    if (!tu_check(ds_history_create(s, &h) == DS_OK, "zero history: snapshot", "%s", "failed")) {
        ds_swarm_free(s);
        return;
    }
    double d[4], d1[4], xy[2];
    for (int i = 0; i < 2; i++) {
        ds_history_eval(h, (size_t)(1 - i), -tau, xy);
        d[2 * i] = xy[0];
        d[2 * i + 1] = xy[1];
        ds_history_eval(h, (size_t)(1 - i), -tau + dt, xy);
        d1[2 * i] = xy[0];
        d1[2 * i + 1] = xy[1];
    }
    ds_swarm_positions(s, x);
    ds_swarm_velocities(s, x + 4);
    double y[8];
    memcpy(y, x, sizeof y);
    heun2(x, c, dt, d, d1);
    heun2(y, c, dt, zero, zero);
    ds_swarm_step(s);
    ds_swarm_positions(s, got);
    ds_swarm_velocities(s, got + 4);
    double past = fmin(fmin(hypot(d[0], d[1]), hypot(d[2], d[3])),
                       fmin(hypot(d1[0], d1[1]), hypot(d1[2], d1[3])));
    e = maxdiff(x, got, 8);
    double e_zero = maxdiff(y, got, 8);
    printf("# zero history, step 21 (t = 1.3125): |library - hand| = %.3g, smallest delayed "
           "|r| %.3g, |library - step with zeros| = %.3g\n",
           e, past, e_zero);
    tu_check(e < 1e-14 && past > 0.1 && e_zero > 1e-3,
             "zero history: at t > tau the delayed terms read the trajectory, not zeros",
             "difference %g, delayed |r| %g, from a step with zeros %g", e, past, e_zero);
    ds_history_free(h);
    ds_swarm_free(s);
}

/* asymmetric_draws = 2: one delay per receiver, tau_ij = tau_i for every j, the draw
 * ds_delay_dist_sample_receiver(seed, i) (no pair's nor ordered pair's counter); the run equals
 * bit for bit the one with those delays given as an asymmetric matrix, for 1 and 2 threads. */
static void test_receiver_draws(void) {
    enum { N = 40 };
    ds_params p = ds_params_default();
    p.n = N;
    p.delay.kind = DS_DELAY_UNIFORM; /* 2 to 100 steps: short and long pairs */
    p.delay.lo = 0.02;
    p.delay.hi = 1.0;
    p.delay_seed = 7;
    p.asymmetric_draws = 2;
    ds_swarm *s = NULL;
    if (!tu_check(ds_swarm_create(&p, &s) == DS_OK, "receiver draws: create", "%s", "failed"))
        return;
    static double tau[N * N];
    int same = 1, own = 1, distinct = 1, fresh = 1;
    double sum = 0.0;
    for (size_t i = 0; i < N; i++) {
        double ti = ds_delay_dist_sample_receiver(&p.delay, p.delay_seed, i);
        sum += ti;
        own &= ti == ds_swarm_delay(s, i, i == 0 ? 1 : 0) && ti >= 0.02 && ti <= 1.0;
        for (size_t j = 0; j < N; j++) {
            tau[i * N + j] = i == j ? 0.0 : ti;
            if (j == i)
                continue;
            same &= ds_swarm_delay(s, i, j) == ti;
            fresh &= ti != ds_delay_dist_sample_directed(&p.delay, p.delay_seed, i, j) &&
                     ti != ds_delay_dist_sample_pair(&p.delay, p.delay_seed, i, j);
            if (j < i)
                distinct &= ti != ds_delay_dist_sample_receiver(&p.delay, p.delay_seed, j);
        }
    }
    tu_check(same && own, "receiver draws: tau_ij = tau_ik = ds_delay_dist_sample_receiver(i)",
             "same %d own %d", same, own);
    tu_check(distinct && fresh, "receiver draws: distinct receivers, counters of no link",
             "distinct %d fresh %d", distinct, fresh);
    double mean = ds_swarm_delay_mean(s);
    tu_check(fabs(mean - sum / N) < 1e-14, "receiver draws: delay mean = mean of the tau_i",
             "%.17g vs %.17g", mean, sum / N);
    ds_swarm_free(s);
    const size_t m = 4 * N;
    double a[4 * N], b[4 * N], c[4 * N], d[4 * N];
    final_state(p, 3.0, a);
    p.threads = 2;
    final_state(p, 3.0, c);
    ds_params q = p;
    q.asymmetric_draws = 0;
    q.threads = 1;
    q.delay.kind = DS_DELAY_MATRIX;
    q.delay_matrix = tau;
    q.allow_asymmetric = 1;
    final_state(q, 3.0, b);
    q.asymmetric_draws = 0;
    q.delay.kind = DS_DELAY_UNIFORM;
    q.delay_matrix = NULL;
    q.allow_asymmetric = 0;
    final_state(q, 3.0, d);
    printf("# receiver draws N=40 t=3: |draws - matrix| = %.3g, |1 - 2 threads| = %.3g, "
           "|receiver - pair draws| = %.3g\n",
           maxdiff(a, b, m), maxdiff(a, c, m), maxdiff(a, d, m));
    tu_check(memcmp(a, b, sizeof a) == 0,
             "receiver draws = the same delays as an asymmetric matrix, bit for bit",
             "max difference %g", maxdiff(a, b, m));
    tu_check(memcmp(a, c, sizeof a) == 0, "receiver draws: 1 and 2 threads bit-identical",
             "max difference %g", maxdiff(a, c, m));
    tu_check(maxdiff(a, d, m) > 1e-6, "receiver draws differ from one draw per pair",
             "difference %g", maxdiff(a, d, m));
}

/* The checks of asymmetric_draws: 0, 1, 2 only; not 2 (nor 1) with a matrix; not 2 with
 * time-varying delays, blamed on the time-varying option. */
static void test_draws_check(void) {
    static const struct {
        int draws, matrix;
        double rate, eps;
        ds_param_id id;
    } cases[] = {{2, 0, 0.0, 0.0, DS_PARAM_NONE},
                 {3, 0, 0.0, 0.0, DS_PARAM_ASYMMETRIC_DRAWS},
                 {-1, 0, 0.0, 0.0, DS_PARAM_ASYMMETRIC_DRAWS},
                 {2, 1, 0.0, 0.0, DS_PARAM_ASYMMETRIC_DRAWS},
                 {2, 0, 0.5, 0.0, DS_PARAM_SWITCH_RATE},
                 {2, 0, 0.0, 0.2, DS_PARAM_MODULATION},
                 {1, 0, 0.5, 0.0, DS_PARAM_NONE}};
    double tau[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ds_params p = ds_params_default();
        p.n = 3;
        p.delay.sigma = 0.2;
        p.asymmetric_draws = cases[k].draws;
        p.switch_rate = cases[k].rate;
        p.modulation_eps = cases[k].eps;
        p.modulation_omega = 1.0;
        if (cases[k].matrix) {
            p.delay.kind = DS_DELAY_MATRIX;
            p.delay_matrix = tau;
        }
        ds_param_id id = DS_PARAM_COUNT;
        char msg[256] = "";
        ds_status st = ds_params_check_field(&p, &id, msg, sizeof msg);
        int named = cases[k].draws != 2 || cases[k].matrix || cases[k].id == DS_PARAM_NONE ||
                    strstr(msg, "receiver") != NULL;
        tu_check((st == DS_OK) == (cases[k].id == DS_PARAM_NONE) && id == cases[k].id && named,
                 "asymmetric_draws check",
                 "draws %d matrix %d rate %g eps %g: id %d (want %d) '%s'", cases[k].draws,
                 cases[k].matrix, cases[k].rate, cases[k].eps, (int)id, (int)cases[k].id, msg);
    }
}

/* ds_param_info_get / ds_param_enum_name: the public view of the parameter table. */
static void test_param_table(void) {
    ds_param_info info;
    size_t k = 0, rows = 0;
    int seen_sigma = 0, seen_seed = 0, seen_kind = 0, offsets_ok = 1;
    for (; ds_param_info_get(k, &info); k++) {
        rows++;
        offsets_ok &= info.offset < sizeof(ds_params) && info.name && info.name[0];
        for (size_t j = 0; j < k; j++) {
            ds_param_info other;
            ds_param_info_get(j, &other);
            offsets_ok &= strcmp(other.name, info.name) != 0;
        }
        if (!strcmp(info.name, "sigma"))
            seen_sigma =
                info.type == DS_PTYPE_DOUBLE && info.offset == offsetof(ds_params, delay.sigma) &&
                info.kinds == (1u << DS_DELAY_TRUNC_GAUSS) && ds_param_enum_name(k, 0) == NULL;
        if (!strcmp(info.name, "seed"))
            seen_seed = info.type == DS_PTYPE_UINT64 && info.offset == offsetof(ds_params, seed);
        if (!strcmp(info.name, "delay_kind")) {
            const char *one = ds_param_enum_name(k, DS_DELAY_TRUNC_GAUSS);
            const char *past = ds_param_enum_name(k, DS_DELAY_KIND_COUNT);
            seen_kind = info.type == DS_PTYPE_ENUM && one && !strcmp(one, "truncated_gaussian") &&
                        past && !strcmp(past, "unknown") &&
                        !strcmp(ds_param_enum_name(k, -1), "unknown");
        }
    }
    tu_check(rows == ds__nparam_fields && offsets_ok, "parameter table: every row, unique names",
             "%zu rows of %zu", rows, ds__nparam_fields);
    tu_check(seen_sigma && seen_seed && seen_kind, "parameter table: types, offsets, enum names",
             "sigma %d seed %d delay_kind %d", seen_sigma, seen_seed, seen_kind);
    tu_check(!ds_param_info_get(k, &info) && !ds_param_enum_name(k, 0) &&
                 !ds_param_info_get(0, NULL),
             "parameter table: past the end", "row %zu", k);
}

/* One run on a forced step path (DS__STEP_*): the final state, summary, steps and stop reason. */
typedef struct {
    double state[4 * 64];
    ds_summary sm;
    uint64_t k;
    ds_stop_reason why;
} path_run;

static int run_on_path(ds_params p, int path, double t_end, path_run *out) {
    ds_swarm *s = NULL;
    memset(out, 0, sizeof *out);
    if (!ds__swarm_force_step(path) || ds_swarm_create(&p, &s) != DS_OK)
        return 0;
    int ok = ds_swarm_integrate(s, t_end, NULL, NULL, &out->why) == DS_OK &&
             ds_swarm_summary(s, NULL, &out->sm) == DS_OK;
    ds_swarm_positions(s, out->state);
    ds_swarm_velocities(s, out->state + 2 * p.n);
    out->k = ds_swarm_step_count(s);
    ds_swarm_free(s);
    ds__swarm_force_step(-1);
    return ok;
}

/* The summary's numbers, bit for bit (the struct's padding is not compared). */
static int same_summary(const ds_summary *a, const ds_summary *b) {
    const double x[] = {a->mean_distance,   a->com_speed,    a->com_vel_mean[0],
                        a->com_vel_mean[1], a->polarization, a->angular_momentum,
                        a->mean_speed,      a->ring_time,    a->compact_time};
    const double y[] = {b->mean_distance,   b->com_speed,    b->com_vel_mean[0],
                        b->com_vel_mean[1], b->polarization, b->angular_momentum,
                        b->mean_speed,      b->ring_time,    b->compact_time};
    return memcmp(x, y, sizeof x) == 0 && a->samples == b->samples && a->state == b->state &&
           a->ring_exits == b->ring_exits && a->compact_exits == b->compact_exits;
}

/* The fused step (heun.c: SSE2, AVX2 and AVX-512, those this CPU has) against the two passes of
 * swarm.c: the same bits of the state, the window's averages and the stop, for the cases the fused
 * step takes (the paper's, other self-propulsion constants, both noises, a graph with per-agent
 * couplings, short pairs summed before the pass, agents past a multiple of four, divergence) and
 * one it leaves to the two passes (a pair with a delay below dt). */
static void test_step_paths(void) {
    ds_params base = ds_params_default();
    base.delay.sigma = 0.3;
    base.threads = 1;
    base.window_t1 = 1.0;
    base.window_t2 = 3.0;
    double tau[7 * 7];
    for (size_t i = 0; i < 7; i++)
        for (size_t j = 0; j < 7; j++)
            tau[i * 7 + j] = i == j ? 0.0 : (i + j) % 4 == 0 ? 0.004 : 0.05 + 0.1 * (double)(i + j);
    struct {
        const char *name;
        ds_params p;
    } cases[12];
    int nc = 0;
    ds_params p = base;
    cases[nc].name = "paper, N = 50";
    cases[nc++].p = p;
    p.n = 23;
    cases[nc].name = "paper, N = 23 (three past a multiple of four)";
    cases[nc++].p = p;
    p.n = 9;
    p.alpha = 1.3;
    p.beta = 0.7;
    p.initial_velocity = DS_VELOCITY_UNIFORM;
    cases[nc].name = "alpha = 1.3, beta = 0.7, N = 9";
    cases[nc++].p = p;
    p = base;
    p.n = 14;
    p.noise = 0.05;
    cases[nc].name = "velocity noise, N = 14";
    cases[nc++].p = p;
    p.noise_kind = DS_NOISE_HEADING;
    p.initial_velocity = DS_VELOCITY_UNIT;
    p.n = 13;
    cases[nc].name = "heading noise, N = 13";
    cases[nc++].p = p;
    p = base;
    p.n = 21;
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.3;
    p.normalize = DS_NORMALIZE_DEGREE;
    cases[nc].name = "Erdos-Renyi graph, a / k_i, N = 21";
    cases[nc++].p = p;
    p.noise = 0.03;
    cases[nc].name = "Erdos-Renyi graph, a / k_i, velocity noise";
    cases[nc++].p = p;
    p = base;
    p.n = 11;
    p.delay.mu = 0.1;
    p.delay.sigma = 0.03;
    p.delay.lower = 0.02;
    cases[nc].name = "short pairs (2 to 16 steps), N = 11";
    cases[nc++].p = p;
    p = base;
    p.n = 10;
    p.asymmetric_draws = 1;
    cases[nc].name = "asymmetric draws, N = 10";
    cases[nc++].p = p;
    p = base;
    p.n = 7;
    p.delay.kind = DS_DELAY_MATRIX;
    p.delay_matrix = tau;
    cases[nc].name = "delays below dt (two passes on every path)";
    cases[nc++].p = p;
    p = base;
    p.n = 6;
    p.a = 5000.0;
    p.dt = 0.05;
    p.delay.sigma = 0.0;
    cases[nc].name = "diverging run";
    cases[nc++].p = p;
    static path_run ref, got;
    for (int c = 0; c < nc; c++) {
        const size_t m = 4 * cases[c].p.n;
        if (!tu_check(run_on_path(cases[c].p, DS__STEP_TWO_PASS, 3.0, &ref), cases[c].name,
                      "the two-pass run failed"))
            continue;
        for (int path = DS__STEP_FUSED_SSE2; path <= DS__STEP_FUSED_AVX512; path++) {
            if (!ds__swarm_force_step(path))
                continue; /* not in this build or on this CPU */
            ds__swarm_force_step(-1);
            char name[160];
            snprintf(name, sizeof name, "%s: fused %s = two passes", cases[c].name,
                     path == DS__STEP_FUSED_SSE2   ? "SSE2"
                     : path == DS__STEP_FUSED_AVX2 ? "AVX2"
                                                   : "AVX-512");
            int ok = run_on_path(cases[c].p, path, 3.0, &got);
            tu_check(ok && got.k == ref.k && got.why == ref.why &&
                         memcmp(got.state, ref.state, m * sizeof *ref.state) == 0 &&
                         same_summary(&got.sm, &ref.sm),
                     name, "steps %llu / %llu, stop %d / %d, max difference %g",
                     (unsigned long long)got.k, (unsigned long long)ref.k, (int)got.why,
                     (int)ref.why, maxdiff(got.state, ref.state, m));
        }
    }
    tu_check(ref.why == DS_STOP_DIVERGED, "the diverging case diverges", "stop %d", (int)ref.why);
    tu_check(!ds__swarm_force_step(DS__STEP_FUSED_AVX512 + 1) && !ds__swarm_force_step(-2),
             "unknown step paths refused", "accepted");
}

int main(void) {
    /* Heun's global error here is ~1e-5 at dt = 0.01 (measured ratio 4 per halving below);
     * 1e-4 leaves a factor of ten for the phase-independent quantities compared. */
    test_rotating(0.01, 1e-4);
    test_rotating(0.005, 2.5e-5);
    test_collapse();
    test_ring(0.01, 1e-4);
    test_ring(0.005, 2.5e-5);
    test_translating_exact();
    ds_params p = ds_params_default();
    p.n = 6;
    p.a = 1.5;
    p.delay.mu = 0.7;
    p.delay.sigma = 0.3;
    p.delay_seed = 3;
    test_convergence("second order, truncated Gaussian delays", p, 0.04, 0.25);
    /* Delays below dt at every level (all < 0.0025, the finest step), so that no pair changes
     * branch between levels: the predicted-state branch must keep second order. */
    double tau[36];
    for (size_t i = 0; i < 6; i++)
        for (size_t j = 0; j < 6; j++)
            tau[i * 6 + j] = i == j ? 0.0
                                    : ((i + j) % 3 == 0 ? 0.0002 * (double)(i + j)
                                                        : 0.37 + 0.1 * (double)(i + j));
    p.delay.kind = DS_DELAY_MATRIX;
    p.delay_matrix = tau;
    test_convergence("second order with delays < dt (predicted state used)", p, 0.04, 0.25);
    test_reproducible();
    test_step_paths();
    test_param_fields();
    test_param_table();
    test_run_check();
    test_t_end_rounding();
    test_limits();
    test_history_zero();
    test_receiver_draws();
    test_draws_check();
    return tu_finish();
}
