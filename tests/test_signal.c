/*
 * test_signal.c - distance-dependent delays (signal_speed.h, docs/model.md "Finite signal
 * speed"): tau_ij(t) = tau0_ij + |r_i(t) - r_j(t - tau_ij)| / c (implicit) or tau0_ij + |r_i(t) -
 * r_j(t)| / c (signal_explicit).
 *  1. c = 1e12 against the constant-delay run (c = inf), implicit and explicit, all-to-all and an
 *     Erdos-Renyi graph, within a bound built from the measured sensitivity of the run;
 *  2. two agents against an independent solution written here (RK4 at a fine step, a dense
 *     cubic Hermite history, every delay solved by Newton on it), implicit and explicit;
 *  3. the order of convergence (2) by halving dt against that solution;
 *  4. the solved delays satisfy the implicit equation (an independent bisection on an
 *     independent interpolation of the ring), and the delayed sum is made of them;
 *  5. the errors: a start wider than signal_range, a run drifting beyond it (the state left as
 *     before the step), sources faster than the signal, and the parameter checks;
 *  6. bits independent of the thread count, of the instruction-set path and of a checkpoint and
 *     restart.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "signal_speed.h"
#include "swarm_internal.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double maxdiff(const double *x, const double *y, size_t m) {
    double d = 0.0;
    for (size_t q = 0; q < m; q++)
        d = fmax(d, fabs(x[q] - y[q]));
    return d;
}

/* Positions then velocities, 4 n doubles. */
static void state_of(const ds_swarm *s, double *out) {
    ds_swarm_positions(s, out);
    ds_swarm_velocities(s, out + 2 * ds_swarm_n(s));
}

static ds_swarm *make(const ds_params *p) {
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(p, &s);
    if (st != DS_OK) {
        tu_check(0, "create", "%s", ds_strerror(st));
        return NULL;
    }
    return s;
}

/* Steps s `steps` times; the first failing status (DS_OK if none). */
static ds_status steps_of(ds_swarm *s, uint64_t steps) {
    for (uint64_t k = 0; k < steps; k++) {
        ds_status st = ds_swarm_step(s);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* The final state (4 n doubles) of p after `steps` steps; the status of the run. */
static ds_status run_steps(const ds_params *p, uint64_t steps, double *out) {
    ds_swarm *s = make(p);
    if (!s)
        return DS_ERR_INVALID;
    ds_status st = steps_of(s, steps);
    state_of(s, out);
    ds_swarm_free(s);
    return st;
}

/* ---------------------------------------------------------------- 1. c = 1e12 = constant delay */

/*
 * The run at c = 1e12 is the constant-delay run with every delay lengthened by |d_ij| / c, d_ij
 * the distance the signal travels. That moves a delayed position by at most vmax diam / c (vmax
 * the largest speed, diam the swarm's largest extent, both measured along the run), and the sum
 * of the N - 1 terms by at most N - 1 times that. The two kernels also round differently (the
 * constant-delay one with fused multiply-adds, in another order): each interpolated position
 * carries at most 4 eps |r|max (three products and two sums of weights of total magnitude <= 1.25),
 * the sum of N - 1 of them at most (N - 1) (N + 4) eps |r|max in all. The acceleration (a/N times
 * the sum) is then perturbed, at every step, by at most
 *   delta = a (vmax diam / c + (N + 4) eps rmax).
 * By Duhamel's formula the state at T moves by at most int_0^T |Phi(T, s)| delta ds <= T K delta,
 * where K bounds the amplification of a velocity perturbation from any time s to T. K is measured
 * on the constant-delay run itself: a velocity perturbation of size 1e-7 (linear regime:
 * 1e-7 K stays far below the run's scales) in a random direction is injected at s = 0, T/4, T/2,
 * 3T/4 and its effect at T divided by 1e-7; K is their largest, times 10 for directions not
 * sampled. The check: |x(c = 1e12) - x(c = inf)| <= 10 K T delta.
 */
typedef struct {
    double vmax, diam, rmax;
} run_extent;

static void extent_update(const ds_swarm *s, run_extent *e) {
    const size_t n = ds_swarm_n(s);
    for (size_t i = 0; i < n; i++) {
        e->vmax = fmax(e->vmax, hypot(s->v[2 * i], s->v[2 * i + 1]));
        e->rmax = fmax(e->rmax, fmax(fabs(s->r[2 * i]), fabs(s->r[2 * i + 1])));
        for (size_t j = 0; j < i; j++)
            e->diam =
                fmax(e->diam, hypot(s->r[2 * i] - s->r[2 * j], s->r[2 * i + 1] - s->r[2 * j + 1]));
    }
}

/* The largest response at step `steps` to a velocity kick of size eps at step k0, over 4 kick
 * times, divided by eps; also the run's extent. */
static double amplification(const ds_params *p, uint64_t steps, run_extent *ext) {
    const size_t n = p->n, m = 4 * n;
    double *ref = malloc(m * sizeof *ref), *pert = malloc(m * sizeof *pert);
    ds_swarm *s = make(p);
    memset(ext, 0, sizeof *ext);
    for (uint64_t k = 0; s && k < steps; k++) {
        ds_swarm_step(s);
        extent_update(s, ext);
    }
    if (s)
        state_of(s, ref);
    ds_swarm_free(s);
    const double eps = 1e-7;
    double K = 0.0;
    uint64_t rng = 0x5eed5eedULL;
    for (int q = 0; q < 4; q++) {
        ds_swarm *t = make(p);
        if (!t)
            break;
        const uint64_t k0 = steps * (uint64_t)q / 4;
        steps_of(t, k0);
        double norm = 0.0, dir[2 * 1024];
        for (size_t c = 0; c < 2 * n && c < 2048; c++) {
            dir[c] = tu_uniform(&rng) - 0.5;
            norm = fmax(norm, fabs(dir[c]));
        }
        for (size_t c = 0; c < 2 * n && c < 2048; c++)
            t->v[c] += eps * dir[c] / norm; /* max-norm eps */
        steps_of(t, steps - k0);
        state_of(t, pert);
        K = fmax(K, maxdiff(ref, pert, m) / eps);
        ds_swarm_free(t);
    }
    free(ref);
    free(pert);
    return K;
}

static void check_fast_signal(const char *what, ds_params p, uint64_t steps) {
    const size_t n = p.n, m = 4 * n;
    double *a = malloc(m * sizeof *a), *b = malloc(m * sizeof *b), *c = malloc(m * sizeof *c);
    run_extent ext;
    const double K = amplification(&p, steps, &ext);
    const double T = (double)steps * p.dt, cs = 1e12, N = (double)n;
    const double delta = p.a * (ext.vmax * ext.diam / cs + (N + 4.0) * 0x1p-52 * ext.rmax);
    const double bound = 10.0 * K * T * delta;
    ds_status s0 = run_steps(&p, steps, a);
    p.signal_speed = cs;
    ds_status s1 = run_steps(&p, steps, b);
    p.signal_explicit = 1;
    ds_status s2 = run_steps(&p, steps, c);
    const double d1 = maxdiff(a, b, m), d2 = maxdiff(a, c, m);
    printf("# %s: K %.3g, vmax %.3g, diam %.3g, rmax %.3g, bound %.3g; implicit %.3g, explicit "
           "%.3g\n",
           what, K, ext.vmax, ext.diam, ext.rmax, bound, d1, d2);
    char name[160];
    snprintf(name, sizeof name, "%s: c = 1e12 (implicit) = constant delay within 10 K T delta",
             what);
    tu_check(s0 == DS_OK && s1 == DS_OK && d1 <= bound && isfinite(K), name,
             "difference %g, bound %g (K %g), status %d %d", d1, bound, K, s0, s1);
    snprintf(name, sizeof name, "%s: c = 1e12 (explicit) = constant delay within 10 K T delta",
             what);
    tu_check(s2 == DS_OK && d2 <= bound && isfinite(K), name, "difference %g, bound %g", d2, bound);
    free(a);
    free(b);
    free(c);
}

static void test_fast_signal(void) {
    ds_params p = ds_params_default();
    p.n = 20;
    p.delay.sigma = 0.1;
    p.delay_seed = 3;
    check_fast_signal("N = 20, sigma = 0.1, T = 50", p, 5000);
    p.n = 30;
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.3;
    check_fast_signal("ER graph p = 0.3, N = 30, T = 50", p, 5000);
}

/* ---------------------------------------------------------------- the independent solution */

/*
 * Two (or a few) agents, every delay tau0 + distance / c, solved here with nothing of the
 * library: classical RK4 at step h; the history of every agent stored at every step as (r, v),
 * read between steps by cubic Hermite interpolation (error O(h^4)); before t = 0 the given
 * history (constant, or linear with the initial velocity). Each delay solves
 * F(tau) = tau - tau0 - |r_i - P_j(t - tau)| / c = 0 by Newton from the explicit value, with
 * F' = 1 - (d . P_j'(t - tau)) / (c |d|), d = r_i - P_j (t - tau); the explicit variant evaluates
 * tau0 + |r_i(t) - r_j(t)| / c at the stage's own positions. Delays are >= tau0 = 1 > h, so every
 * stage reads only the stored past.
 */
typedef struct {
    size_t n;
    double a, tau0, c, h;
    int explicit_, linear;
    const double *init; /* n * 4: x, y, vx, vy */
    size_t steps;       /* stored steps so far */
    double vmax;        /* the largest speed along the run */
    double *R, *V;      /* (capacity) * n * 2 */
    int newton_fail;
} oracle;

static void orc_at(const oracle *o, size_t j, double s, double P[2], double Pd[2]) {
    const double *x0 = o->init + 4 * j;
    if (s <= 0.0) {
        const double lv = o->linear ? 1.0 : 0.0;
        P[0] = x0[0] + lv * s * x0[2];
        P[1] = x0[1] + lv * s * x0[3];
        Pd[0] = lv * x0[2];
        Pd[1] = lv * x0[3];
        return;
    }
    const double u = s / o->h;
    size_t m = (size_t)u;
    if (m + 1 > o->steps)
        m = o->steps - 1;
    const double th = u - (double)m, h = o->h;
    const double h00 = (1.0 + 2.0 * th) * (1.0 - th) * (1.0 - th),
                 h10 = th * (1.0 - th) * (1.0 - th);
    const double h01 = th * th * (3.0 - 2.0 * th), h11 = th * th * (th - 1.0);
    const double d00 = 6.0 * th * (th - 1.0), d10 = (1.0 - th) * (1.0 - 3.0 * th);
    const double d01 = -d00, d11 = th * (3.0 * th - 2.0);
    const size_t n2 = 2 * o->n;
    for (int c = 0; c < 2; c++) {
        const double r0 = o->R[m * n2 + 2 * j + (size_t)c],
                     r1 = o->R[(m + 1) * n2 + 2 * j + (size_t)c];
        const double v0 = o->V[m * n2 + 2 * j + (size_t)c],
                     v1 = o->V[(m + 1) * n2 + 2 * j + (size_t)c];
        P[c] = h00 * r0 + h10 * h * v0 + h01 * r1 + h11 * h * v1;
        Pd[c] = (d00 * r0 + d10 * h * v0 + d01 * r1 + d11 * h * v1) / h;
    }
}

/* The delay with which i at ri hears j at time t (rj: j's position at t). */
static double orc_delay(oracle *o, double t, size_t j, const double ri[2], const double rj[2]) {
    double tau = o->tau0 + hypot(ri[0] - rj[0], ri[1] - rj[1]) / o->c;
    if (o->explicit_)
        return tau;
    for (int it = 0; it < 60; it++) {
        double P[2], Pd[2];
        orc_at(o, j, t - tau, P, Pd);
        const double dx = ri[0] - P[0], dy = ri[1] - P[1], dist = hypot(dx, dy);
        const double F = tau - o->tau0 - dist / o->c;
        const double dF = dist > 0.0 ? 1.0 - (dx * Pd[0] + dy * Pd[1]) / (o->c * dist) : 1.0;
        const double step = F / dF;
        tau -= step;
        if (fabs(step) <= 1e-15 * tau)
            return tau;
    }
    o->newton_fail = 1;
    return tau;
}

/* y = (r (2n), v (2n)) at time t -> dy. */
static void orc_rhs(oracle *o, double t, const double *y, double *dy) {
    const size_t n = o->n;
    const double *r = y, *v = y + 2 * n;
    for (size_t i = 0; i < n; i++) {
        double sx = 0.0, sy = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double P[2], Pd[2];
            orc_at(o, j, t - orc_delay(o, t, j, r + 2 * i, r + 2 * j), P, Pd);
            sx += r[2 * i] - P[0];
            sy += r[2 * i + 1] - P[1];
        }
        const double vx = v[2 * i], vy = v[2 * i + 1], prop = 1.0 - (vx * vx + vy * vy);
        dy[2 * i] = vx;
        dy[2 * i + 1] = vy;
        dy[2 * n + 2 * i] = prop * vx - o->a / (double)n * sx;
        dy[2 * n + 2 * i + 1] = prop * vy - o->a / (double)n * sy;
    }
}

/* Integrates to T = steps h; out: the final (r, v), 4 n doubles; n <= 8. */
static void orc_run(oracle *o, size_t steps, double *out) {
    const size_t n = o->n, m = 4 * n;
    o->R = malloc((steps + 1) * 2 * n * sizeof *o->R);
    o->V = malloc((steps + 1) * 2 * n * sizeof *o->V);
    double y[4 * 8], k1[4 * 8], k2[4 * 8], k3[4 * 8], k4[4 * 8], z[4 * 8];
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) {
            y[2 * i + (size_t)c] = o->R[2 * i + (size_t)c] = o->init[4 * i + (size_t)c];
            y[2 * n + 2 * i + (size_t)c] = o->V[2 * i + (size_t)c] = o->init[4 * i + 2 + (size_t)c];
        }
    o->steps = 0;
    o->newton_fail = 0;
    o->vmax = 0.0;
    const double h = o->h;
    for (size_t k = 0; k < steps; k++) {
        const double t = (double)k * h;
        orc_rhs(o, t, y, k1);
        for (size_t q = 0; q < m; q++)
            z[q] = y[q] + 0.5 * h * k1[q];
        orc_rhs(o, t + 0.5 * h, z, k2);
        for (size_t q = 0; q < m; q++)
            z[q] = y[q] + 0.5 * h * k2[q];
        orc_rhs(o, t + 0.5 * h, z, k3);
        for (size_t q = 0; q < m; q++)
            z[q] = y[q] + h * k3[q];
        orc_rhs(o, t + h, z, k4);
        for (size_t q = 0; q < m; q++)
            y[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
        for (size_t i = 0; i < n; i++)
            o->vmax = fmax(o->vmax, hypot(y[2 * n + 2 * i], y[2 * n + 2 * i + 1]));
        memcpy(o->R + (k + 1) * 2 * n, y, 2 * n * sizeof *y);
        memcpy(o->V + (k + 1) * 2 * n, y + 2 * n, 2 * n * sizeof *y);
        o->steps = k + 1;
    }
    memcpy(out, y, m * sizeof *y);
    free(o->R);
    free(o->V);
    o->R = o->V = NULL;
}

/* ---------------------------------------------------------------- 2, 3. two agents, order 2 */

typedef struct {
    const char *name;
    double c;
    int explicit_, linear;
    double init[8];
} pair_case;

/*
 * The reference: the oracle at h = 2^-13 ~ 1.2e-4 and at h/2. Where the solution is smooth RK4's
 * error is O(h^4). The start is not smooth: with the linear history r'' jumps at t = 0, with the
 * constant history (and a moving start) r' does; the delayed term carries the jump to where
 * t - tau(t) crosses 0, and the one RK4 step across it costs O(h^3), or O(h^2) for the jump in r'
 * (measured: the runs at h and h/2 differ by <= 3e-11). The finer run's error is at most the two
 * runs' difference for any order p >= 1 (|e(h/2)| <= |e(h) - e(h/2)| / (2^p - 1)); it must be <=
 * 1e-9, far below the library's error at dt = 0.0025 (~1e-6, below).
 *
 * The library at dt = 0.01, 0.005, 0.0025 (T = 10 on every grid, as is T on the oracle's): Heun
 * with quadratic interpolation is second order, e(dt) = C dt^2 (1 + O(dt / t_c)), t_c ~ 1 the
 * time scale of the motion (unit speeds, a = 2, tau0 = 1). The observed order log2(e(dt) /
 * e(dt/2)) is then 2 + O(dt / ln 2) = 2 +- ~0.03 at dt = 0.01; the library's own passage across the
 * start's jump (O(dt) error in the interpolant over O(dt) of time: O(dt^2) again) and the
 * reference's error (<= 1e-9, 1e-3 of e(0.0025)) add less. Required: >= 1.8,
 * a margin 6 times that estimate. The Newton tolerance of the library (2^-33 (1 + s_max) steps,
 * below 1e-9 in time) is far below every error here.
 */
static void check_pair(const pair_case *pc) {
    const double T = 10.0, a = 1.0, tau0 = 1.0;
    oracle o = {.n = 2,
                .a = a,
                .tau0 = tau0,
                .c = pc->c,
                .explicit_ = pc->explicit_,
                .linear = pc->linear,
                .init = pc->init};
    double ref[8], ref2[8];
    o.h = 0x1p-13;
    orc_run(&o, (size_t)(T / o.h), ref2);
    int fail = o.newton_fail;
    o.h = 0x1p-14;
    orc_run(&o, (size_t)(T / o.h), ref);
    fail |= o.newton_fail;
    const double oerr = maxdiff(ref, ref2, 8);
    char name[200];
    snprintf(name, sizeof name, "%s: the independent solution is converged to 1e-9", pc->name);
    tu_check(!fail && oerr <= 1e-9, name, "h vs h/2: %g, Newton failed %d", oerr, fail);
    if (!pc->explicit_) { /* the case is inside the contraction: one root per link */
        snprintf(name, sizeof name, "%s: every speed below 0.95 c", pc->name);
        tu_check(o.vmax < 0.95 * pc->c, name, "largest speed %g, c = %g", o.vmax, pc->c);
    }

    double err[3];
    const double dts[3] = {0.01, 0.005, 0.0025};
    for (int q = 0; q < 3; q++) {
        ds_params p = ds_params_default();
        p.n = 2;
        p.a = a;
        p.delay.kind = DS_DELAY_FIXED;
        p.delay.mu = tau0;
        p.dt = dts[q];
        p.initial = pc->init;
        p.history = pc->linear ? DS_HISTORY_LINEAR : DS_HISTORY_CONSTANT;
        p.signal_speed = pc->c;
        p.signal_explicit = pc->explicit_;
        double x[8];
        ds_status st = run_steps(&p, (uint64_t)llround(T / p.dt), x);
        err[q] = st == DS_OK ? maxdiff(x, ref, 8) : INFINITY;
    }
    const double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
    printf("# %s: oracle h vs h/2 %.3g, speeds <= %.3f; errors at dt = 0.01, 0.005, 0.0025: %.4g "
           "%.4g %.4g; orders %.3f %.3f\n",
           pc->name, oerr, o.vmax, err[0], err[1], err[2], p1, p2);
    snprintf(name, sizeof name, "%s: second order (observed >= 1.8 at each halving)", pc->name);
    tu_check(p1 >= 1.8 && p2 >= 1.8 && p1 <= 2.2 && p2 <= 2.2, name,
             "errors %g %g %g, orders %g %g", err[0], err[1], err[2], p1, p2);
}

static void test_pairs_oracle(void) {
    /* A rotating pair, with the linear history (the past consistent with the initial velocities)
     * and with the constant one (the paper's past, here with a moving start: r' jumps at t = 0),
     * for c = 3 and 1.5, a = 1; the speeds stay below 1.35 (checked: < 0.95 c), so the implicit
     * equation contracts. (The
     * paper's start at rest is no good case for two agents: they fall through each other on a
     * line, where |r_i - r_j| is not differentiable, at speeds reaching 1.5.) */
    const pair_case cases[] = {
        {"2 agents c = 3 implicit, rotating", 3.0, 0, 1, {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
        {"2 agents c = 1.5 implicit, rotating", 1.5, 0, 1, {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
        {"2 agents c = 1.5 explicit, rotating", 1.5, 1, 1, {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
        {"2 agents c = 3 explicit, rotating", 3.0, 1, 1, {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
        {"2 agents c = 1.5 implicit, constant history",
         1.5,
         0,
         0,
         {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
        {"2 agents c = 1.5 explicit, constant history",
         1.5,
         1,
         0,
         {0, 0, 0.1, 0.6, 1.2, 0.3, -0.2, -0.7}},
    };
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++)
        check_pair(&cases[q]);
    /* The implicit and explicit delays differ by O(|v| tau / c): the two solutions differ (a test
     * that would not notice the variant swapped is no test). */
    double x[8], y[8];
    ds_params p = ds_params_default();
    p.n = 2;
    p.delay.kind = DS_DELAY_FIXED;
    p.delay.mu = 1.0;
    p.initial = cases[1].init;
    p.history = DS_HISTORY_LINEAR;
    p.signal_speed = 1.5;
    run_steps(&p, 1000, x);
    p.signal_explicit = 1;
    run_steps(&p, 1000, y);
    tu_check(maxdiff(x, y, 8) > 1e-3, "implicit and explicit differ (by >> the errors above)",
             "difference %g", maxdiff(x, y, 8));
}

/* ---------------------------------------------------------------- 4. the implicit equation */

/* The ring's value of agent j at step index e (slot e mod L), component c. */
static double ring_at(const ds_swarm *s, size_t j, uint64_t e, int c) {
    const size_t L = s->pairs.L;
    return s->hist[j * 4 * L + 2 * (size_t)(e % L) + (size_t)c];
}

/* The quadratic through the ring's indices e-m-2, e-m-1, e-m at the point e - sv (m = floor(sv)),
 * from the Lagrange basis written out (not the library's weights). */
static void interp(const ds_swarm *s, size_t j, uint64_t e, double sv, double P[2]) {
    const double m = floor(sv), x = -sv; /* nodes at -(m+2), -(m+1), -m */
    const double x0 = -(m + 2.0), x1 = -(m + 1.0), x2 = -m;
    const double l0 = (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2));
    const double l1 = (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2));
    const double l2 = (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1));
    const uint64_t im = (uint64_t)m;
    for (int c = 0; c < 2; c++)
        P[c] = l0 * ring_at(s, j, e - im - 2, c) + l1 * ring_at(s, j, e - im - 1, c) +
               l2 * ring_at(s, j, e - im, c);
}

/* The root of F(s) = s - s0 - |r_i - P_j(s)| inv on [s0, shi] by bisection (F increasing while
 * the sources are slower than the signal: F' >= 1 - vmax / c > 0), to 1e-12 steps. */
static double bisect(const ds_swarm *s, size_t j, uint64_t e, const double ri[2], double s0,
                     double inv, double shi) {
    double lo = s0, hi = shi;
    while (hi - lo > 1e-12 * (1.0 + hi)) {
        const double mid = 0.5 * (lo + hi);
        double P[2];
        interp(s, j, e, mid, P);
        const double F = mid - s0 - hypot(ri[0] - P[0], ri[1] - P[1]) * inv;
        if (F < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/*
 * After a step, the last evaluation was at index k (slot k mod L) with the receivers at the
 * predicted positions rp, and D holds its sums. For every link the library's delay
 * (ds__signal_stencil) against the root s* found here by bisection, and D_i against
 * sum_j P_j(s*_ij) from this file's interpolation.
 *
 * Tolerances. The library stops when a Newton step changes no delay of the tile by more than
 * tol = 2^-33 (1 + s_max) steps (signal_speed.c). With F' = 1 - g' in [1 - q, 1 + q], q = vmax / c,
 * the iterate s then has |F(s)| <= (1 + q) tol, so |s - s*| <= (1 + q) / (1 - q) tol, and the
 * value returned, g(s), is within q of that again: |g(s) - s*| <= 2 (1 + q) / (1 - q) tol; q <=
 * 0.75 here (speeds <= 1.5, c = 2), so 14 tol; plus the bisection's 1e-12 (1 + s). A delay off by
 * ds moves P by ds dt |v|, so D_i (N - 1 terms) by (N - 1) dt vmax (14 tol + 1e-12 (1 + s_max)),
 * plus rounding: two different evaluations of each term, each within 8 eps rmax (the basis
 * products), summed in another order ((N - 1) eps |D|).
 */
static void test_implicit_equation(void) {
    for (int ex = 0; ex < 2; ex++) {
        ds_params p = ds_params_default();
        p.n = 20;
        p.delay.sigma = 0.1;
        p.delay_seed = 5;
        p.signal_speed = 2.0;
        p.signal_explicit = ex;
        ds_swarm *s = make(&p);
        if (!s)
            return;
        run_extent ext = {0};
        ds_status st = DS_OK;
        for (int k = 0; k < 400 && st == DS_OK; k++) { /* t = 4 > tau: the history is read */
            st = ds_swarm_step(s);
            extent_update(s, &ext);
        }
        const size_t n = p.n;
        const uint64_t e = s->k;
        const double inv = 1.0 / (p.signal_speed * p.dt);
        double smax = 0.0;
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++)
                smax = fmax(smax, ds_swarm_delay(s, i, j) / p.dt);
        const double sb = smax + p.signal_range * inv, tol = 0x1p-33 * (1.0 + sb);
        const double q = fmin(ext.vmax / p.signal_speed, 0.99);
        const double dtol = 2.0 * (1.0 + q) / (1.0 - q) * tol + 1e-12 * (1.0 + sb);
        double worst = 0.0, worst_d = 0.0, dev_explicit = 0.0, dmax = 0.0;
        for (size_t i = 0; i < n; i++) {
            const double ri[2] = {s->rp[2 * i], s->rp[2 * i + 1]};
            double sum[2] = {0.0, 0.0};
            for (size_t j = 0; j < n; j++) {
                if (j == i)
                    continue;
                const double s0 = ds_swarm_delay(s, i, j) / p.dt;
                /* The evaluation read j's predicted position at index e (rp, since overwritten
                 * in the ring by the corrector); ds__signal_stencil reads the ring as it is now. */
                const double rj[2] = {s->rp[2 * j], s->rp[2 * j + 1]};
                const double rr[2] = {ring_at(s, j, e, 0), ring_at(s, j, e, 1)};
                const double se = s0 + hypot(ri[0] - rj[0], ri[1] - rj[1]) * inv;
                const double sr = s0 + hypot(ri[0] - rr[0], ri[1] - rr[1]) * inv;
                const double sstar = ex ? se : bisect(s, j, e, ri, s0, inv, sb);
                const double slib = ds__signal_stencil(s->sig, s->hist, (size_t)(e % s->pairs.L), i,
                                                       j, ri[0], ri[1]);
                worst = fmax(worst, fabs(slib - (ex ? sr : sstar)));
                dev_explicit = fmax(dev_explicit, fabs(sstar - se));
                double P[2];
                interp(s, j, e, sstar, P);
                sum[0] += P[0];
                sum[1] += P[1];
            }
            dmax = fmax(dmax, fmax(fabs(sum[0]), fabs(sum[1])));
            worst_d =
                fmax(worst_d, fmax(fabs(sum[0] - s->D[2 * i]), fabs(sum[1] - s->D[2 * i + 1])));
        }
        const double N = (double)n, eps = 0x1p-52;
        const double Dtol = (N - 1.0) * p.dt * ext.vmax * dtol + (N - 1.0) * 8.0 * eps * ext.rmax +
                            (N - 1.0) * eps * dmax;
        printf("# %s, c = 2, t = 4: delay vs root %.3g steps (tolerance %.3g), D vs sum %.3g "
               "(tolerance %.3g), largest implicit - explicit %.3g steps\n",
               ex ? "explicit" : "implicit", worst, dtol, worst_d, Dtol, dev_explicit);
        tu_check(
            st == DS_OK && worst <= dtol,
            ex ? "explicit: every delay is tau0 + |r_i(t) - r_j(t)| / c (380 links)"
               : "implicit: every delay solves tau = tau0 + |r_i - r_j(t - tau)| / c (380 links)",
            "status %d, worst %g steps, tolerance %g", st, worst, dtol);
        tu_check(st == DS_OK && worst_d <= Dtol,
                 ex ? "explicit: D_i is the sum at those delays"
                    : "implicit: D_i is the sum at those delays",
                 "worst %g, tolerance %g", worst_d, Dtol);
        if (!ex) /* the check discriminates: the explicit delay is far from the root */
            tu_check(dev_explicit > 1e3 * dtol,
                     "implicit: the root differs from the explicit delay",
                     "largest difference %g steps", dev_explicit);
        ds_swarm_free(s);
    }
}

/* ---------------------------------------------------------------- 5. errors */

/* The observable state (time, step, positions, velocities) before and after a refused step. */
typedef struct {
    double t;
    uint64_t k;
    double x[4 * 32];
} snapshot;

static void snap(const ds_swarm *s, snapshot *z) {
    z->t = ds_swarm_time(s);
    z->k = ds_swarm_step_count(s);
    state_of(s, z->x);
}

static int same_snap(const snapshot *a, const snapshot *b, size_t n) {
    return a->t == b->t && a->k == b->k && !memcmp(a->x, b->x, 4 * n * sizeof a->x[0]);
}

/* Steps until a step fails or `steps` are done; on failure checks that the state is that before
 * the step, also after a second try. Returns the failing status (DS_OK if none), *t_fail the time
 * of the state kept. */
static ds_status step_until_error(ds_swarm *s, uint64_t steps, const char *what, double *t_fail) {
    const size_t n = ds_swarm_n(s);
    snapshot before, after;
    for (uint64_t k = 0; k < steps; k++) {
        snap(s, &before);
        ds_status st = ds_swarm_step(s);
        if (st == DS_OK)
            continue;
        snap(s, &after);
        ds_status st2 = ds_swarm_step(s);
        snapshot again;
        snap(s, &again);
        char name[200];
        snprintf(name, sizeof name, "%s: the refused step leaves time and state as they were",
                 what);
        tu_check(same_snap(&before, &after, n) && st2 == st && same_snap(&before, &again, n), name,
                 "time %g -> %g, steps %llu -> %llu, retry status %d", before.t, after.t,
                 (unsigned long long)before.k, (unsigned long long)after.k, st2);
        *t_fail = before.t;
        return st;
    }
    *t_fail = ds_swarm_time(s);
    return DS_OK;
}

static void test_range_errors(void) {
    /* A start wider than the range: the box's diagonal 1.41 > 0.5 (every tau0 equal, sigma = 0). */
    ds_params p = ds_params_default();
    p.n = 20;
    p.signal_speed = 2.0;
    p.signal_range = 0.5;
    ds_swarm *s = (ds_swarm *)&p; /* not NULL: create must reset it */
    ds_status st = ds_swarm_create(&p, &s);
    tu_check(st == DS_ERR_RANGE && s == NULL, "a start wider than signal_range: DS_ERR_RANGE",
             "status %d, out %p", st, (void *)s);
    p.signal_range = 1.5; /* the diagonal fits */
    st = ds_swarm_create(&p, &s);
    tu_check(st == DS_OK, "the same start inside signal_range is accepted", "status %d", st);
    ds_swarm_free(s);
    /* The range is per link, not the ring's bound max tau0 + R / c: three agents with tau0 from
     * the uniform law on [1, 3] (delay seed 1: agents 0 and 1 have tau0 = 1.42, below the largest
     * 2.11), c = 1, R = 1. Their signals come to travel farther than R (a delay of 2.77, travel
     * 1.35, was accepted while the check was the ring's bound): every accepted step keeps every
     * link's travel (the delay solved again from the explicit start) within R, up to the
     * iteration's tolerance, and the run stops with DS_ERR_RANGE. */
    ds_params u = ds_params_default();
    u.n = 3;
    u.delay.kind = DS_DELAY_UNIFORM;
    u.delay.lo = 1.0;
    u.delay.hi = 3.0;
    u.signal_speed = 1.0;
    u.signal_range = 1.0;
    s = make(&u);
    if (s) {
        double worst = 0.0;
        st = DS_OK;
        while (st == DS_OK && ds_swarm_time(s) < 30.0) {
            st = ds_swarm_step(s);
            if (st != DS_OK)
                break;
            const size_t head = (size_t)(s->k % s->pairs.L);
            for (size_t i = 0; i < 3; i++)
                for (size_t j = 0; j < 3; j++)
                    if (i != j) {
                        double sl = ds__signal_stencil(s->sig, s->hist, head, i, j, s->rp[2 * i],
                                                       s->rp[2 * i + 1]);
                        worst = fmax(worst, sl * u.dt - ds_swarm_delay(s, i, j));
                    }
        }
        printf("# per-link range: status %d at t = %.2f, largest accepted travel %.6f (R = 1)\n",
               st, ds_swarm_time(s), worst * u.signal_speed);
        /* tolerance: the iteration's 2^-33 (1 + s_max) steps of dt, s_max <= 311 */
        tu_check(st == DS_ERR_RANGE && worst * u.signal_speed <= 1.0 + 1e-9,
                 "a link whose travel exceeds signal_range below the ring's bound: DS_ERR_RANGE",
                 "status %d, largest accepted travel %.9g", st, worst * u.signal_speed);
        ds_swarm_free(s);
    }

    /* Two agents flying apart at unit speed (weak coupling a = 0.1), tau0 = 0.5, c = 2, R = 4:
     * the signal from j reaching i at t left j at t - tau, so it travels
     * |r_i(t) - r_j(t - tau)|, growing by at most (|v_i| + |v_j|) dt per step. The step that
     * fails must be the first whose travel exceeds R: at the last accepted evaluation the travel
     * (tau - tau0) c lies in (R - 2 (2 vmax) dt, R] (two steps' growth, one for the prediction). */
    const double apart[8] = {0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0};
    ds_params q = ds_params_default();
    q.n = 2;
    q.a = 0.1;
    q.delay.kind = DS_DELAY_FIXED;
    q.delay.mu = 0.5;
    q.initial = apart;
    q.signal_speed = 2.0;
    q.signal_range = 4.0;
    s = make(&q);
    if (s) {
        snapshot before;
        double rp_keep[4] = {0}, travel = 0.0, t_fail = 0.0, vmax = 0.0;
        st = DS_OK;
        for (uint64_t k = 0; k < 1000 && st == DS_OK; k++) {
            snap(s, &before);
            st = ds_swarm_step(s);
            if (st == DS_OK) {
                memcpy(rp_keep, s->rp, sizeof rp_keep);
                vmax = fmax(vmax, fmax(hypot(s->v[0], s->v[1]), hypot(s->v[2], s->v[3])));
                const size_t head = (size_t)(s->k % s->pairs.L);
                const double sl =
                    ds__signal_stencil(s->sig, s->hist, head, 0, 1, rp_keep[0], rp_keep[1]);
                travel = (sl * q.dt - q.delay.mu) * q.signal_speed;
            }
        }
        snapshot after;
        snap(s, &after);
        t_fail = before.t;
        printf("# drifting apart: DS_ERR_RANGE at t = %.2f, last travel %.4f (R = 4)\n", t_fail,
               travel);
        tu_check(st == DS_ERR_RANGE && same_snap(&before, &after, 2),
                 "a run drifting beyond signal_range: DS_ERR_RANGE, the state before the step",
                 "status %d at t %g", st, t_fail);
        /* ... the iterations' starts included (they are state: the checkpoint saves them) */
        double keep[2] = {s->sig_s[0], s->sig_s[1]};
        st = ds_swarm_step(s);
        tu_check(st == DS_ERR_RANGE && keep[0] == s->sig_s[0] && keep[1] == s->sig_s[1],
                 "a refused step leaves the delays the next evaluation starts from",
                 "status %d, %.17g -> %.17g", st, keep[0], s->sig_s[0]);
        tu_check(travel <= q.signal_range && travel > q.signal_range - 4.0 * vmax * q.dt,
                 "... at the first step whose signal would travel farther than R",
                 "travel at the last accepted step %g", travel);
        /* ds_swarm_integrate passes it on, with the state of its last good step. */
        st = ds_swarm_integrate(s, 100.0, NULL, NULL, NULL);
        snapshot again;
        snap(s, &again);
        tu_check(st == DS_ERR_RANGE && same_snap(&before, &again, 2),
                 "ds_swarm_integrate returns DS_ERR_RANGE, the state unchanged", "status %d", st);
        ds_swarm_free(s);
    }

    /* Sources faster than the signal. Head-on at unit speed with a linear history (the past
     * already moving), c = 0.5: the source approaches at 2 c, F' = 1 - (d . v_j) / (c |d|) < 0,
     * no contraction: create refuses. */
    const double headon[8] = {0.0, 0.0, 1.0, 0.0, 3.0, 0.0, -1.0, 0.0};
    q.initial = headon;
    q.signal_speed = 0.5;
    q.history = DS_HISTORY_LINEAR;
    s = (ds_swarm *)&q;
    st = ds_swarm_create(&q, &s);
    tu_check(st == DS_ERR_RANGE && s == NULL,
             "sources approaching at 2 c (linear history): create returns DS_ERR_RANGE",
             "status %d", st);
    /* Explicit: the formula needs no iteration, and the same start is accepted. */
    q.signal_explicit = 1;
    st = ds_swarm_create(&q, &s);
    tu_check(st == DS_OK, "... explicit: accepted (no iteration)", "status %d", st);
    ds_swarm_free(s);
    /* A source receding at 2 c, in closed form: no coupling (a = 0), receiver 0 at rest at the
     * origin, source 1 leaving x = 3 at unit speed (|v| = 1 keeps its speed), constant history,
     * c = 0.5, tau0 = 0.5. Once the retarded time is positive (t >= 6.5) the signal left x = 3 +
     * t - tau: tau = tau0 + (3 + t - tau) / c, so tau = (6.5 + 2 t) / 3. There g' = (d . v_j) /
     * (c |d|) = -2: the fixed-point map expands, but F' = 1 - g' = 3 and the one root is found by
     * Newton. The positions are exact to rounding (linear motion, which Heun and the quadratic
     * interpolation reproduce), so the delay at T = 12 must be the closed form within the
     * library's stopping tolerance (|F| <= (1 + |g'|) tol at the last step, so |s - s*| <=
     * |F| / 3 <= tol) and rounding (1e-12 relative). R = 20: the other link's signal, from the
     * resting agent to the one leaving, travels 3 + t = 15. */
    const double recede[8] = {0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 1.0, 0.0};
    q.initial = recede;
    q.a = 0.0;
    q.signal_explicit = 0;
    q.history = DS_HISTORY_CONSTANT;
    q.signal_range = 20.0;
    s = make(&q);
    if (s) {
        double t_fail;
        st = step_until_error(s, 1200, "receding at 2 c", &t_fail);
        const uint64_t e = s->k;
        const double inv = 1.0 / (q.signal_speed * q.dt), s0 = q.delay.mu / q.dt;
        const double sb = s0 + q.signal_range * inv, tol = 0x1p-33 * (1.0 + sb);
        const double sl =
            ds__signal_stencil(s->sig, s->hist, (size_t)(e % s->pairs.L), 0, 1, s->rp[0], s->rp[1]);
        const double exact = (6.5 + 2.0 * t_fail) / 3.0 / q.dt;
        printf("# receding: status %d at t = %.2f, delay %.9f steps, closed form %.9f\n", st,
               t_fail, sl, exact);
        tu_check(st == DS_OK && fabs(sl - exact) <= tol + 1e-12 * exact,
                 "a source receding at 2 c (g' = -2): solved, the closed-form delay",
                 "status %d at t %g, delay %.12g, exact %.12g steps", st, t_fail, sl, exact);
        ds_swarm_free(s);
    }

    /* The paper's swarm (N = 20, from rest) with c = 0.5: the agents reach speeds near 1 = 2 c,
     * and an approaching source can make the iteration non-contracting: DS_ERR_RANGE before T =
     * 50, the state kept; the explicit variant runs to the end. Whether a run gets there is a
     * property of its trajectory (delay seed 1 did with libm's Gaussian quantile, not with AS
     * 241's, whose delays differ in their last bits; seed 2 does with both), so the first of
     * delay seeds 1 to 4 whose implicit run is refused is the case. */
    p = ds_params_default();
    p.n = 20;
    p.delay.sigma = 0.1;
    p.signal_speed = 0.5;
    int refused = 0;
    for (uint64_t seed = 1; seed <= 4 && !refused; seed++) {
        p.delay_seed = seed;
        for (int ex = 0; ex < 2; ex++) {
            p.signal_explicit = ex;
            s = make(&p);
            if (!s)
                continue;
            double t_fail;
            st = step_until_error(s, 5000, "N = 20, c = 0.5", &t_fail);
            printf("# N = 20, c = 0.5, delay seed %llu, %s: status %d at t = %.2f\n",
                   (unsigned long long)seed, ex ? "explicit" : "implicit", st, t_fail);
            ds_swarm_free(s);
            if (!ex && st != DS_ERR_RANGE)
                break; /* this trajectory stays contracting: the next seed */
            if (ex)
                tu_check(st == DS_OK, "N = 20, c = 0.5 explicit: runs to T = 50",
                         "status %d at t %g", st, t_fail);
            else
                refused = 1;
        }
    }
    tu_check(refused,
             "N = 20, c = 0.5 implicit: DS_ERR_RANGE (non-contraction) for one of delay "
             "seeds 1 to 4",
             "every run stayed contracting to T = 50");
}

/*
 * Sources slower than the signal: the implicit equation has exactly one root (F' >= 1 - vmax / c
 * > 0) and the fixed-point map contracts, so the run must not stop. N = 20, sigma = 0.2, c = 2:
 * every speed along the run stays below 0.8 c (checked), and T = 30. (A plain Newton iteration
 * restarted from the explicit delay at every evaluation cycled here, at t = 17.65 with speeds
 * <= 0.70 c, and stopped the run after 200 iterations.)
 */
static void test_slow_sources_solved(void) {
    ds_params p = ds_params_default();
    p.n = 20;
    p.delay.sigma = 0.2;
    p.seed = p.delay_seed = 3;
    p.signal_speed = 2.0;
    ds_swarm *s = make(&p);
    if (!s)
        return;
    double vmax = 0.0, t_fail = 0.0;
    ds_status st = DS_OK;
    for (int k = 0; k < 3000 && st == DS_OK; k++) {
        st = ds_swarm_step(s);
        t_fail = ds_swarm_time(s);
        for (size_t i = 0; i < p.n; i++)
            vmax = fmax(vmax, hypot(s->v[2 * i], s->v[2 * i + 1]));
    }
    printf("# N = 20, sigma = 0.2, c = 2: status %d at t = %.2f, largest speed %.3f\n", st, t_fail,
           vmax);
    tu_check(st == DS_OK && vmax < 0.8 * p.signal_speed,
             "sources at most 0.8 c: the implicit delays are solved to T = 30",
             "status %d at t %g with every speed <= %g (c = %g)", st, t_fail, vmax, p.signal_speed);
    ds_swarm_free(s);
}

typedef struct {
    const char *name;
    double c, range, switch_rate, modulation, repulsion;
    int explicit_, delayed;
    ds_param_id field; /* DS_PARAM_NONE: accepted */
} check_case;

static void test_param_checks(void) {
    const double inf = INFINITY, nan = NAN;
    const check_case cases[] = {
        {"c = 0", 0.0, 10.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"c = -1", -1.0, 10.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"c = -inf", -inf, 10.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"c = NaN", nan, 10.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"signal_explicit = 2", 2.0, 10.0, 0, 0, 0, 2, 0, DS_PARAM_SIGNAL_SPEED},
        {"range = 0", 2.0, 0.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_RANGE},
        {"range = -1", 2.0, -1.0, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_RANGE},
        {"range = inf", 2.0, inf, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_RANGE},
        {"range = NaN", 2.0, nan, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_RANGE},
        {"range = inf at c = inf", inf, inf, 0, 0, 0, 0, 0, DS_PARAM_SIGNAL_RANGE},
        {"c finite, switching", 2.0, 10.0, 0.1, 0, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"c finite, modulation", 2.0, 10.0, 0, 0.3, 0, 0, 0, DS_PARAM_SIGNAL_SPEED},
        {"c finite, delayed repulsion", 2.0, 10.0, 0, 0, 1.0, 0, 1, DS_PARAM_SIGNAL_SPEED},
        {"c finite, current repulsion", 2.0, 10.0, 0, 0, 1.0, 0, 0, DS_PARAM_NONE},
        {"c = inf, switching", inf, 10.0, 0.1, 0, 0, 0, 0, DS_PARAM_NONE},
        {"c = inf, delayed repulsion", inf, 10.0, 0, 0, 1.0, 0, 1, DS_PARAM_NONE},
        {"c = 1e-3, explicit", 1e-3, 10.0, 0, 0, 0, 1, 0, DS_PARAM_NONE},
    };
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++) {
        const check_case *cc = &cases[q];
        ds_params p = ds_params_default();
        p.n = 10;
        p.signal_speed = cc->c;
        p.signal_range = cc->range;
        p.signal_explicit = cc->explicit_;
        p.switch_rate = cc->switch_rate;
        p.modulation_eps = cc->modulation;
        p.modulation_omega = cc->modulation != 0.0 ? 1.0 : 0.0;
        p.repulsion = cc->repulsion;
        p.repulsion_delayed = cc->delayed;
        ds_param_id field = DS_PARAM_COUNT;
        char msg[256] = "";
        ds_status st = ds_params_check_field(&p, &field, msg, sizeof msg);
        char name[160];
        if (cc->field == DS_PARAM_NONE) {
            snprintf(name, sizeof name, "check: %s accepted", cc->name);
            tu_check(st == DS_OK, name, "status %d, field %d: %s", st, field, msg);
        } else {
            ds_swarm *s = NULL;
            ds_status cst = ds_swarm_create(&p, &s);
            snprintf(name, sizeof name, "check: %s refused (%s)", cc->name,
                     ds_param_name(cc->field));
            tu_check(st == DS_ERR_INVALID && field == cc->field && msg[0] &&
                         cst == DS_ERR_INVALID && !s,
                     name, "status %d, field %d, create %d: %s", st, field, cst, msg);
            ds_swarm_free(s);
        }
    }
}

/* ---------------------------------------------------------------- 6. invariance */

static int same_run(const ds_params *a, const ds_params *b, uint64_t steps, size_t m) {
    double *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
    ds_status s1 = run_steps(a, steps, x), s2 = run_steps(b, steps, y);
    const int same = s1 == DS_OK && s2 == DS_OK && !memcmp(x, y, m * sizeof *x);
    free(x);
    free(y);
    return same;
}

static void test_invariance(void) {
    for (int ex = 0; ex < 2; ex++) {
        ds_params p = ds_params_default();
        p.n = 200;
        p.delay.sigma = 0.1;
        p.signal_speed = 3.0;
        p.signal_explicit = ex;
        ds_params q = p;
        q.threads = 2;
        char name[120];
        snprintf(name, sizeof name, "N = 200, c = 3 %s: threads 1 and 2 give the same bits",
                 ex ? "explicit" : "implicit");
        tu_check(same_run(&p, &q, 300, 800), name, "differ");
    }
    /* The instruction-set paths (portable, AVX2), N = 100: one full tile of 64 and a tail. */
    ds_params p = ds_params_default();
    p.n = 100;
    p.delay.sigma = 0.1;
    p.signal_speed = 3.0;
    if (!ds__cpu_isa_supported(DS__ISA_AVX2)) {
        printf("# no AVX2 on this CPU: the path comparison is skipped\n");
    } else {
        for (int ex = 0; ex < 2; ex++) {
            p.signal_explicit = ex;
            double x[400], y[400];
            ds__cpu_force_isa(DS__ISA_SCALAR);
            const int isa0 = ds__signal_isa();
            ds_status s1 = run_steps(&p, 300, x);
            ds__cpu_force_isa(-1);
            const int isa1 = ds__signal_isa();
            ds_status s2 = run_steps(&p, 300, y);
            tu_check(isa0 == DS__ISA_SCALAR && isa1 == DS__ISA_AVX2 && s1 == DS_OK && s2 == DS_OK &&
                         !memcmp(x, y, sizeof x),
                     ex ? "explicit: the portable and AVX2 paths give the same bits"
                        : "implicit: the portable and AVX2 paths give the same bits",
                     "paths %d %d, status %d %d, max difference %g", isa0, isa1, s1, s2,
                     maxdiff(x, y, 400));
        }
    }
    /* Checkpoint at a step inside a block (k = 250), restart, continue: the bits of the
     * uninterrupted run. */
    p.n = 50;
    p.signal_explicit = 0;
    p.signal_speed = 2.5;
    char path[512];
    snprintf(path, sizeof path, "%s/signal.ckpt", tu_tmpdir());
    ds_swarm *s = make(&p), *r = NULL;
    if (s) {
        steps_of(s, 250);
        ds_status sv = ds_swarm_checkpoint_save(s, path);
        ds_status ld = ds_swarm_checkpoint_load_limited(path, 0, &r);
        ds_status a = steps_of(s, 250), b = r ? steps_of(r, 250) : DS_ERR_STATE;
        double x[200], y[200] = {0};
        state_of(s, x);
        if (r)
            state_of(r, y);
        tu_check(sv == DS_OK && ld == DS_OK && a == DS_OK && b == DS_OK &&
                     !memcmp(x, y, sizeof x) && r && ds_swarm_params(r)->signal_speed == 2.5 &&
                     ds_swarm_params(r)->signal_range == p.signal_range,
                 "checkpoint at k = 250 and restart: the uninterrupted run's bits",
                 "save %d load %d steps %d %d, max difference %g", sv, ld, a, b,
                 maxdiff(x, y, 200));
        ds_swarm_free(s);
        ds_swarm_free(r);
    }
    /* A communication graph at a finite speed: runs, thread count invariant. */
    p.n = 60;
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.3;
    p.signal_speed = 3.0;
    ds_params q = p;
    q.threads = 2;
    tu_check(same_run(&p, &q, 500, 240), "ER graph, c = 3: runs, threads 1 and 2 the same bits",
             "differ or failed");
}

int main(void) {
    test_fast_signal();
    test_pairs_oracle();
    test_implicit_equation();
    test_range_errors();
    test_slow_sources_solved();
    test_param_checks();
    test_invariance();
    return tu_finish();
}
