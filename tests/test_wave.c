/*
 * test_wave.c - the rotating wave of one delay realisation (wave.c, wave_newton.c,
 * wave_start.c, wave_cont.c): the system against the swarm's own delays and graph; at sigma = 0
 * the closed forms of docs/model.md (collapsed rotating state and splay ring), reached by Newton
 * from perturbed starts; the exact Jacobian against central differences; a random-delay wave
 * against a long simulation started near it, at two steps (Heun's O(dt^2)); refusals and
 * non-convergence; the continuation.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_find.h"
#include "testutil.h"
#include "wave_fd.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The scalar root of f(w) = 0 near w0 by Newton with a numerical slope (an oracle independent of
 * the library's bisection: another method, another starting point). */
static double scalar_root(double (*f)(double, const double *), const double *c, double w0) {
    double w = w0;
    for (int k = 0; k < 100; k++) {
        const double h = 1e-7 * fmax(1.0, fabs(w));
        const double d = (f(w + h, c) - f(w - h, c)) / (2 * h);
        const double step = f(w, c) / d;
        w -= step;
        if (fabs(step) < 1e-15 * fabs(w))
            break;
    }
    return w;
}

/* c = {A, tau}: w^2 - A (1 - cos w tau). */
static double collapsed_eq(double w, const double *c) {
    return w * w - c[0] * (1 - cos(w * c[1]));
}

/* c = {a/N, N, tau}: w^2 - (a/N)(N - 1 + cos w tau). */
static double ring_eq(double w, const double *c) {
    return w * w - c[0] * (c[1] - 1 + cos(w * c[2]));
}

static ds_params base(size_t n, double sigma) {
    ds_params p = ds_params_default();
    p.n = n;
    p.a = 2;
    p.alpha = 1.5;
    p.beta = 0.7;
    p.delay.mu = 2;
    p.delay.sigma = sigma;
    p.delay_seed = 7;
    return p;
}

static void perturb(ds_wave *w, double eps, uint64_t *rng) {
    for (size_t k = 0; k < 2 * w->n; k++)
        w->rho[k] += eps * (2 * tu_uniform(rng) - 1);
    w->omega *= 1 + eps;
}

/* sigma = 0: Newton from a perturbed collapsed start lands on the closed form. */
static void test_collapsed_closed_form(uint64_t *rng) {
    const size_t n = 20;
    ds_params p = base(n, 0);
    ds_wave_system sys;
    char msg[256] = "";
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
    tu_check(st == DS_OK, "collapsed: system", "%s", msg);
    ds_wave w;
    st = ds_wave_start_make(&sys, DS_WAVE_START_COLLAPSED, NULL, &w, msg, sizeof msg);
    tu_check(st == DS_OK, "collapsed: start", "%s", msg);
    perturb(&w, 1e-3, rng);
    st = ds_wave_newton(&sys, NULL, &w, msg, sizeof msg);
    tu_check(st == DS_OK, "collapsed: newton converges", "%s (residual %g)", msg, w.residual);
    const double A = p.a * (n - 1) / (double)n, c[2] = {A, 2.0};
    const double om = scalar_root(collapsed_eq, c, sqrt(2 * A)); /* from the upper bound */
    const double r = sqrt((p.alpha - A * sin(om * 2) / om) / (p.beta * om * om));
    /* The closed form's root to 1e-14 relative, Newton's residual 1e-10 over a Jacobian of
     * order 1: both far below 1e-8. */
    tu_check(fabs(w.omega - om) < 1e-8 * om, "collapsed: omega = closed form", "%.15g vs %.15g",
             w.omega, om);
    tu_check(fabs(w.com_radius - r) < 1e-8 * r && w.mean_distance < 1e-8,
             "collapsed: radius = closed form, no spread", "%.15g vs %.15g, spread %g",
             w.com_radius, r, w.mean_distance);
    /* Quadratic convergence: the last residual at most C times the square of the one before. */
    const size_t k = w.iterations;
    tu_check(k >= 2 && w.history[k] <= 10 * w.history[k - 1] * w.history[k - 1] + 1e-13,
             "collapsed: quadratic convergence", "%zu iterations, %g after %g", k, w.history[k],
             k ? w.history[k - 1] : 0.0);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* sigma = 0: the splay ring, one direction, on a regular N-gon. */
static void test_splay_closed_form(uint64_t *rng) {
    const size_t n = 12;
    ds_params p = base(n, 0);
    ds_wave_system sys;
    char msg[256] = "";
    ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
    ds_wave w;
    ds_status st = ds_wave_start_make(&sys, DS_WAVE_START_SPLAY, NULL, &w, msg, sizeof msg);
    perturb(&w, 1e-3, rng);
    /* At sigma = 0 the splay ring is one member of a family of waves (below), so its Jacobian has
     * a kernel beyond the rotation's, and Newton's steps along it are fixed only by rounding:
     * the residual stalls near 1e-10 for some starts (DS_TEST_SEED=6: 1.4e-10), at the default
     * tolerance. 1e-9 still puts omega and the radius within the 1e-8 checked below (the
     * residual is an O(1)-scaled force, the family's directions leave omega and |rho_i| alone). */
    ds_wave_options o = ds_wave_options_default();
    o.tol = 1e-9;
    st = st == DS_OK ? ds_wave_newton(&sys, &o, &w, msg, sizeof msg) : st;
    tu_check(st == DS_OK, "splay: newton converges", "%s", msg);
    const double c[3] = {p.a / n, (double)n, 2.0};
    const double om = scalar_root(ring_eq, c, sqrt(p.a)); /* the large-N limit */
    const double r = sqrt((p.alpha + (p.a / n) * sin(om * 2) / om) / (p.beta * om * om));
    tu_check(fabs(w.omega - om) < 1e-8 * om && fabs(w.radius - r) < 1e-8 * r && w.com_radius < 1e-8,
             "splay: omega, radius = closed form, COM at the centre",
             "omega %.15g vs %.15g, radius %.15g vs %.15g, com %g", w.omega, om, w.radius, r,
             w.com_radius);
    /* At sigma = 0 agent i's coupling depends on rho_i and <rho> only, so every arrangement on
     * the circle with its centroid at the centre is a wave (a family, of which the N-gon is
     * one): each agent on the circle of radius r. */
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(hypot(w.rho[2 * i], w.rho[2 * i + 1]) - r));
    tu_check(worst < 1e-8, "splay: every agent on the circle", "max ||rho_i| - r| = %g", worst);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* The exact Jacobian against central differences, with every term on (graph, repulsion of both
 * kinds, random delays). The central difference's error is h^2/6 |g'''| (|g'''| of order 1 for
 * these O(1) states) plus the rounding eps |g| / h: with h = 1e-5 both are below 1e-10, so 1e-7
 * (relative to the column's scale, 1 + max |entry|) holds with margin and an error in any term
 * (a sign, a missing factor) shows at order 1. */
static void test_jacobian(uint64_t *rng) {
    for (int variant = 0; variant < 3; variant++) {
        const size_t n = 7;
        ds_params p = base(n, 0.4);
        if (variant >= 1) {
            p.repulsion = 0.8;
            p.repulsion_length = 0.4;
            p.repulsion_delayed = variant == 2;
        }
        if (variant == 1) {
            p.graph = DS_GRAPH_ER;
            p.graph_p = 0.6;
            p.normalize = DS_NORMALIZE_DEGREE;
        }
        ds_wave_system sys;
        char msg[256] = "";
        ds_status st = ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
        tu_check(st == DS_OK, "jacobian: system", "variant %d: %s", variant, msg);
        double x[15], jac[14 * 15], worst = 0;
        for (size_t k = 0; k < 2 * n; k++)
            x[k] = 2 * tu_uniform(rng) - 1;
        x[2 * n] = 0.7 + tu_uniform(rng);
        ds_wave_jacobian(&sys, x, x[2 * n], jac);
        /* Central differences at h and h/2: d(h) = J + c h^2 + O(h^4), so the error of d(h/2) is
         * about |d(h) - d(h/2)| / 3 (Richardson); the rounding error of a difference is at most
         * about 2 eps |g| / (2 h') per evaluation pair. The exact entry must lie within twice that
         * estimate plus the rounding bound; agents drawn close together (the Morse term's third
         * derivative grows as 1/d^3) widen the estimate, not the check. A wrong entry is off by
         * O(|J|), far outside. */
        worst = wave_fd_worst(&sys, x, n, jac);
        tu_check(worst <= 1, "jacobian: exact = central differences", "variant %d: %g of the bound",
                 variant, worst);
        ds_wave_system_release(&sys);
    }
}

/* The system is the swarm's: its delays bit for bit, its weights the graph's normalisation. */
static void test_system_matches_swarm(void) {
    ds_params p = base(9, 0.5);
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.5;
    p.normalize = DS_NORMALIZE_DEGREE;
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    ds_wave_system a, b;
    char msg[256] = "";
    st = st == DS_OK ? ds_wave_system_from_swarm(s, &a, msg, sizeof msg) : st;
    st = st == DS_OK ? ds_wave_system_from_params(&p, &b, NULL, msg, sizeof msg) : st;
    tu_check(st == DS_OK, "system: from swarm and params", "%s", msg);
    int same = 1, degree = 1;
    for (size_t i = 0; i < 9; i++) {
        double k = 0;
        for (size_t j = 0; j < 9; j++) {
            same &= i == j || a.tau[i * 9 + j] == b.tau[i * 9 + j];
            same &= i == j || a.tau[i * 9 + j] == ds_swarm_delay(s, i, j);
            k += a.weight[i * 9 + j] > 0;
        }
        /* a / k_i on each of the k_i links: the row sums to a (or 0 without links), and k_i is
         * the swarm's in-degree. */
        double row = 0;
        for (size_t j = 0; j < 9; j++)
            row += a.weight[i * 9 + j];
        degree &= k == ds_swarm_in_degree(s, i) && fabs(row - (k > 0 ? p.a : 0)) < 1e-14;
    }
    tu_check(same, "system: delays are the swarm's", "a difference");
    tu_check(degree, "system: weights a/k_i on the swarm's links", "a difference");
    ds_wave_system_release(&a);
    ds_wave_system_release(&b);
    ds_swarm_free(s);
}

static void test_refusals(void) {
    const struct {
        const char *name;
        ds_param_id field;
    } cases[] = {{"switch", DS_PARAM_SWITCH_RATE},
                 {"modulation", DS_PARAM_MODULATION},
                 {"noise", DS_PARAM_NOISE}};
    for (int k = 0; k < 3; k++) {
        ds_params p = base(5, 0.3);
        if (k == 0)
            p.switch_rate = 0.1;
        if (k == 1) {
            p.modulation_eps = 0.1;
            p.modulation_omega = 1;
        }
        if (k == 2)
            p.noise = 0.01;
        ds_wave_system sys;
        ds_param_id field = DS_PARAM_NONE;
        char msg[256] = "";
        ds_status st = ds_wave_system_from_params(&p, &sys, &field, msg, sizeof msg);
        tu_check(st == DS_ERR_INVALID && field == cases[k].field && msg[0],
                 "refused: no rotating wave", "%s: status %d field %d '%s'", cases[k].name, st,
                 field, msg);
    }
}

/* A start far from any wave: DS_ERR_NOT_FOUND with the last residual, not a wave. */
static void test_not_found(void) {
    ds_params p = base(6, 0.3);
    ds_wave_system sys;
    ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    ds_wave w;
    ds_wave_start_make(&sys, DS_WAVE_START_COLLAPSED, NULL, &w, NULL, 0);
    for (size_t i = 0; i < 6; i++) { /* a wild start */
        w.rho[2 * i] = 50.0 * cos(i * 2.1);
        w.rho[2 * i + 1] = -30.0 * sin(i * 1.3);
    }
    w.omega = 9;
    ds_wave_options o = ds_wave_options_default();
    o.max_iter = 3;
    char msg[256] = "";
    ds_status st = ds_wave_newton(&sys, &o, &w, msg, sizeof msg);
    double g[12];
    const double res = ds__wave_norm(&sys, w.rho, w.omega, g);
    tu_check(st == DS_ERR_NOT_FOUND && msg[0] && w.residual > o.tol && res == w.residual,
             "not found: error with the last residual", "status %d residual %g (%g) '%s'", st,
             w.residual, res, msg);
    o.tol = 0;
    tu_check(ds_wave_newton(&sys, &o, &w, NULL, 0) == DS_ERR_INVALID, "bad options refused",
             "tol 0 accepted");
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* The history of a wave: r_i(t) = c + R(omega t) rho_i. */
static void wave_history(void *ctx, size_t i, double t, double out[2]) {
    const ds_wave *w = ctx;
    const double c = cos(w->omega * t), s = sin(w->omega * t);
    out[0] = w->center[0] + c * w->rho[2 * i] - s * w->rho[2 * i + 1];
    out[1] = w->center[1] + s * w->rho[2 * i] + c * w->rho[2 * i + 1];
}

/* A run of p started on w (history and state at t = 0 on the wave) to t_end: the wave fitted to
 * its end state (omega and the spread, by the state start's least squares, exact on a wave). */
static ds_status run_on_wave(ds_params p, const ds_wave_system *sys, ds_wave *w, double t_end,
                             double *omega, double *spread) {
    const size_t n = p.n;
    double *init = malloc(4 * n * sizeof *init);
    for (size_t i = 0; i < n; i++) {
        wave_history(w, i, 0, init + 4 * i);
        init[4 * i + 2] = -w->omega * w->rho[2 * i + 1];
        init[4 * i + 3] = w->omega * w->rho[2 * i];
    }
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = wave_history;
    p.history_ctx = w;
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st == DS_OK)
        st = ds_swarm_integrate(s, t_end, NULL, NULL, NULL);
    if (st == DS_OK) {
        ds_swarm_positions(s, init);
        double *v = malloc(2 * n * sizeof *v), *state = malloc(4 * n * sizeof *state);
        ds_swarm_velocities(s, v);
        for (size_t i = 0; i < n; i++) {
            state[4 * i] = init[2 * i];
            state[4 * i + 1] = init[2 * i + 1];
            state[4 * i + 2] = v[2 * i];
            state[4 * i + 3] = v[2 * i + 1];
        }
        ds_wave fit;
        st = ds_wave_start_make(sys, DS_WAVE_START_STATE, state, &fit, NULL, 0);
        *omega = fit.omega;
        *spread = fit.mean_distance;
        ds_wave_release(&fit);
        free(v);
        free(state);
    }
    ds_swarm_free(s);
    free(init);
    return st;
}

/* A random-delay wave against the simulator: the run started on it stays on it, its frequency
 * and spread within Heun's O(dt^2) (the error shrinks by 4 when dt halves: ratio in [3, 5]). */
static void test_against_simulation(void) {
    ds_params p = ds_params_default();
    p.n = 8;
    p.delay.sigma = 0.15;
    p.delay_seed = 3;
    ds_wave_system sys;
    char msg[256] = "";
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
    ds_wave w;
    st = st == DS_OK ? ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg)
                     : st;
    tu_check(st == DS_OK && w.mean_distance > 1e-3, "simulation: a spread wave found",
             "%s, spread %g", msg, w.mean_distance);
    double om[2], sp[2], eo[2], es[2];
    for (int k = 0; k < 2; k++) {
        p.dt = k ? 0.01 : 0.02;
        st = run_on_wave(p, &sys, &w, 60, &om[k], &sp[k]);
        eo[k] = fabs(om[k] - w.omega);
        es[k] = fabs(sp[k] - w.mean_distance);
    }
    tu_check(st == DS_OK && eo[1] < 1e-3 * w.omega && es[1] < 1e-3 * w.mean_distance,
             "simulation: omega and spread agree", "omega %.10g vs %.10g, spread %.10g vs %.10g",
             om[1], w.omega, sp[1], w.mean_distance);
    printf("# omega errors %g %g spread errors %g %g\n", eo[0], eo[1], es[0], es[1]);
    tu_check(eo[0] / eo[1] > 3 && eo[0] / eo[1] < 5 && es[0] / es[1] > 3 && es[0] / es[1] < 5,
             "simulation: errors O(dt^2)", "omega errors %g, %g; spread errors %g, %g", eo[0],
             eo[1], es[0], es[1]);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* The a-continuation at sigma = 0 follows the collapsed state's known curve: omega(a) solves
 * w^2 = A (1 - cos w tau), A = a (N - 1) / N, at every point (to Newton's 1e-10 residual over an
 * O(1) Jacobian: 1e-8). */
static void test_continue_a(void) {
    const size_t n = 10;
    ds_params p = base(n, 0);
    p.a = 1;
    ds_wave_system sys;
    ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    ds_wave w;
    char msg[256] = "";
    ds_status st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg);
    ds_wave_cont_options o = ds_wave_cont_options_default();
    o.param = DS_WAVE_CONT_A;
    o.from = 1;
    o.to = 3;
    o.points = 20;
    ds_wave_cont_result r;
    st = st == DS_OK ? ds_wave_continue(&p, &w, &o, &r, msg, sizeof msg) : st;
    tu_check(st == DS_OK && r.end == DS_WAVE_END_RANGE && r.npoints >= 10,
             "continue a: reaches the end", "%s: end %s, %zu points", msg,
             st == DS_OK ? ds_wave_cont_end_name(r.end) : "-", st == DS_OK ? r.npoints : 0);
    double worst = 0;
    for (size_t k = 0; st == DS_OK && k < r.npoints; k++) {
        const double A = r.points[k].param * (n - 1) / (double)n, c[2] = {A, 2.0};
        const double om = scalar_root(collapsed_eq, c, r.points[k].omega);
        worst = fmax(worst, fabs(om - r.points[k].omega) + fabs(collapsed_eq(om, c)));
    }
    tu_check(st == DS_OK && worst < 1e-8 && fabs(r.points[r.npoints - 1].param - 3) < 1e-12,
             "continue a: the closed-form curve", "worst %g", worst);
    if (st == DS_OK)
        ds_wave_cont_result_release(&r);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* The second branch of collapsed states (omega tau = theta in (2 pi, 4 pi)) exists for
 * tau >= tau_min = 2x / (sqrt(2A) |sin x|), tan x = x, x in (pi, 3 pi / 2): a fold in mu. The
 * continuation from mu = 6 downwards passes it, refines it, and comes back up. */
static double tanx_eq(double x, const double *c) {
    (void)c;
    return sin(x) - x * cos(x);
}

static void test_continue_fold(void) {
    const size_t n = 6;
    ds_params p = base(n, 0);
    p.delay.mu = 6;
    const double A = p.a * (n - 1) / (double)n;
    /* the wave at mu = 6 on the branch's upper half: theta with tau(theta) = 6 */
    const double x = scalar_root(tanx_eq, NULL, 4.49);
    const double tau_min = 2 * x / (sqrt(2 * A) * fabs(sin(x)));
    double th = 2 * x + 1.0; /* theta above the fold's, solved for tau = 6 by Newton */
    for (int k = 0; k < 100; k++) {
        const double h = 1e-7, f = th / (sqrt(2 * A) * fabs(sin(th / 2))) - 6;
        const double fp =
            ((th + h) / fabs(sin((th + h) / 2)) - (th - h) / fabs(sin((th - h) / 2))) /
            (2 * h * sqrt(2 * A));
        th -= f / fp;
    }
    ds_wave w;
    ds__wave_alloc(&w, n);
    w.omega = th / 6;
    const double r0 = sqrt((p.alpha - A * sin(th) / w.omega) / (p.beta * w.omega * w.omega));
    for (size_t i = 0; i < n; i++)
        w.rho[2 * i] = r0;
    ds_wave_cont_options o = ds_wave_cont_options_default();
    o.param = DS_WAVE_CONT_MU;
    o.from = 6;
    o.to = 3;
    o.points = 30;
    ds_wave_cont_result r;
    char msg[256] = "";
    ds_status st = ds_wave_continue(&p, &w, &o, &r, msg, sizeof msg);
    tu_check(st == DS_OK && r.nfolds == 1, "continue mu: one fold", "%s: %zu folds, end %s", msg,
             st == DS_OK ? r.nfolds : 0, st == DS_OK ? ds_wave_cont_end_name(r.end) : "-");
    /* The fold refined to where the tangent's mu component vanishes: to 1e-6 (the secant's
     * stopping test, with the tangent's mu part quadratic in the distance to the fold). */
    tu_check(st == DS_OK && r.nfolds >= 1 && fabs(r.folds[0] - tau_min) < 1e-6,
             "continue mu: the fold at the closed form", "%.10g vs %.10g",
             r.nfolds ? r.folds[0] : NAN, tau_min);
    tu_check(st == DS_OK && r.end == DS_WAVE_END_RANGE && r.points[r.npoints - 1].param > 5.5,
             "continue mu: back up the other half", "last mu %g",
             r.npoints ? r.points[r.npoints - 1].param : NAN);
    if (st == DS_OK)
        ds_wave_cont_result_release(&r);
    ds_wave_release(&w);
}

/* A synthetic stability (an oracle for the bookkeeping): a complex pair unstable beyond
 * a = 2.2, read from the system's weights (a/N off the diagonal). */
static ds_status synthetic(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                           ds_wave_stability *out) {
    (void)w;
    int *calls = ctx;
    ++*calls;
    const double a = sys->weight[1] * (double)sys->n;
    out->unstable = a > 2.2 ? 2 : 0;
    out->re = a - 2.2;
    out->im = 1.0;
    return DS_OK;
}

/* The loss of stability found and refined (bisection to 1e-7 (1 + a)), with the callback at
 * every point or every third. */
static void test_continue_hopf(void) {
    for (int every = 1; every <= 3; every += 2) {
        const size_t n = 8;
        ds_params p = base(n, 0);
        p.a = 1.5;
        ds_wave_system sys;
        ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
        ds_wave w;
        ds_status st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, NULL, 0);
        ds_wave_cont_options o = ds_wave_cont_options_default();
        int calls = 0;
        o.param = DS_WAVE_CONT_A;
        o.from = 1.5;
        o.to = 3;
        o.points = 16;
        o.stability = synthetic;
        o.stability_ctx = &calls;
        o.stability_every = (size_t)every;
        ds_wave_cont_result r;
        char msg[256] = "";
        st = st == DS_OK ? ds_wave_continue(&p, &w, &o, &r, msg, sizeof msg) : st;
        tu_check(st == DS_OK && r.loss == DS_WAVE_LOSS_HOPF && r.nhopf == 1 &&
                     fabs(r.param_c - 2.2) < 1e-6 && fabs(r.hopf[0] - 2.2) < 1e-6,
                 "continue: a Hopf loss refined", "every %d: %s loss %s at %.10g, %zu Hopf points",
                 every, msg, st == DS_OK ? ds_wave_loss_name(r.loss) : "-",
                 st == DS_OK ? r.param_c : NAN, st == DS_OK ? r.nhopf : 0);
        size_t with = 0;
        for (size_t k = 0; st == DS_OK && k < r.npoints; k++)
            with += (size_t)r.points[k].has_stability;
        tu_check(st == DS_OK && with == (r.npoints + every - 1) / every,
                 "continue: the callback at every K-th point", "every %d: %zu of %zu", every, with,
                 st == DS_OK ? r.npoints : 0);
        if (st == DS_OK)
            ds_wave_cont_result_release(&r);
        ds_wave_release(&w);
        ds_wave_system_release(&sys);
    }
}

/* The cancel callbacks: Newton stops with DS_ERR_INTERRUPTED; a continuation stopped after k
 * polls ends DS_WAVE_END_INTERRUPTED with its finished points bit for bit the prefix of the
 * uninterrupted branch's (the callback changes no number); a stability callback returning
 * DS_ERR_INTERRUPTED stops it the same way. */
static int stop_after(void *ctx) {
    int *left = ctx;
    return --*left < 0;
}

static ds_status stab_stop(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                           ds_wave_stability *out) {
    (void)sys;
    (void)w;
    int *left = ctx;
    out->unstable = 0;
    out->re = -1;
    out->im = 0;
    return --*left < 0 ? DS_ERR_INTERRUPTED : DS_OK;
}

static void test_cancel(void) {
    const size_t n = 8;
    ds_params p = base(n, 0);
    ds_wave_system sys;
    ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    ds_wave w;
    char msg[256] = "";
    int left = 0;
    ds_wave_options no = ds_wave_options_default();
    no.cancel = stop_after;
    no.cancel_ctx = &left;
    ds_params q = base(n, 0.2); /* random delays: the collapsed start is not yet the wave */
    ds_wave_system rsys;
    ds_wave_system_from_params(&q, &rsys, NULL, NULL, 0);
    left = 1;
    ds_status st = ds_wave_find(&rsys, DS_WAVE_START_COLLAPSED, NULL, &no, &w, msg, sizeof msg);
    tu_check(st == DS_ERR_INTERRUPTED && w.iterations == 1, "cancel: Newton interrupted",
             "status %d after %zu iterations: %s", (int)st, w.iterations, msg);
    ds_wave_release(&w);
    ds_wave_system_release(&rsys);
    st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg);
    ds_wave_cont_options o = ds_wave_cont_options_default();
    o.param = DS_WAVE_CONT_A;
    o.from = 2;
    o.to = 3;
    o.points = 20;
    ds_wave_cont_result full, cut, cut2;
    st = st == DS_OK ? ds_wave_continue(&p, &w, &o, &full, msg, sizeof msg) : st;
    left = 6;
    o.cancel = stop_after;
    o.cancel_ctx = &left;
    ds_status st2 = st == DS_OK ? ds_wave_continue(&p, &w, &o, &cut, msg, sizeof msg) : st;
    int same = st2 == DS_OK && cut.npoints >= 1 && cut.npoints < full.npoints;
    for (size_t k = 0; same && k < cut.npoints; k++)
        same = !memcmp(&cut.points[k], &full.points[k], sizeof cut.points[k]);
    tu_check(st2 == DS_OK && cut.end == DS_WAVE_END_INTERRUPTED && same,
             "cancel: the continuation keeps its finished points", "%s: end %s, %zu of %zu", msg,
             st2 == DS_OK ? ds_wave_cont_end_name(cut.end) : "-", st2 == DS_OK ? cut.npoints : 0,
             st == DS_OK ? full.npoints : 0);
    o.cancel = NULL;
    left = 3;
    o.stability = stab_stop;
    o.stability_ctx = &left;
    ds_status st3 = st == DS_OK ? ds_wave_continue(&p, &w, &o, &cut2, msg, sizeof msg) : st;
    tu_check(st3 == DS_OK && cut2.end == DS_WAVE_END_INTERRUPTED && cut2.npoints == 4 &&
                 cut2.points[2].has_stability && !cut2.points[3].has_stability,
             "cancel: a stability callback's DS_ERR_INTERRUPTED stops the continuation",
             "%s: end %s, %zu points", msg, st3 == DS_OK ? ds_wave_cont_end_name(cut2.end) : "-",
             st3 == DS_OK ? cut2.npoints : 0);
    if (st == DS_OK)
        ds_wave_cont_result_release(&full);
    if (st2 == DS_OK)
        ds_wave_cont_result_release(&cut);
    if (st3 == DS_OK)
        ds_wave_cont_result_release(&cut2);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

int main(void) {
    uint64_t rng = tu_seed();
    test_collapsed_closed_form(&rng);
    test_splay_closed_form(&rng);
    test_jacobian(&rng);
    test_system_matches_swarm();
    test_refusals();
    test_not_found();
    test_against_simulation();
    test_continue_a();
    test_continue_fold();
    test_continue_hopf();
    test_cancel();
    return tu_finish();
}
