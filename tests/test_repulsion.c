/*
 * test_repulsion.c - self-propulsion (alpha - beta |v|^2) v and the Morse repulsion (docs/model.md,
 * "Self-propulsion" and "Repulsion"; src/model/repulsion.c).
 *
 *  - the kernel's exponential against expl (ulp error, bound 4 ulp);
 *  - the kernel against a plain double loop with libm's exp, for both forms, with coincident
 *    agents (no NaN, zero force between them), to a rounding bound derived per agent;
 *  - every instruction-set path bit for bit, and 1, 2, 3 threads bit for bit in whole runs;
 *  - momentum balance: sum_i F_i = 0 to rounding (bound derived below);
 *  - closed forms: the rotating and ring states with alpha, beta (and the collapsed state with
 *    repulsion: all |r_ij| = 0), the same-sense ring with repulsion, and two agents without
 *    self-propulsion settling where a d = (C_r / l_r) exp(-d / l_r);
 *  - the delayed form with zero delays equals the current form; second order of convergence
 *    with repulsion (both forms); a checkpoint and restart equals the uninterrupted run.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "repulsion.h"
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double U = DBL_EPSILON / 2.0; /* unit roundoff */

/* ---------------------------------------------------------------- the exponential */

static double ulp_err(double got, long double want) {
    long double w = fabsl(want);
    int e;
    frexpl(w, &e);
    long double ulp = ldexpl(1.0L, e - 53); /* of a double in [2^(e-1), 2^e) */
    return (double)(fabsl((long double)got - want) / ulp);
}

static void test_exp(void) {
    uint64_t rng = tu_seed() ^ 0x6578706eull;
    double worst = 0.0, at = 0.0;
    for (int q = 0; q < 2000000; q++) {
        /* Half uniform on [0, 40) (where forces are not negligible), half on [0, 708). */
        double x = (q & 1 ? 708.0 : 40.0) * tu_uniform(&rng);
        double e = ulp_err(ds__exp_neg(x), expl(-(long double)x));
        if (e > worst) {
            worst = e;
            at = x;
        }
    }
    printf("# exp(-x): max error %.3f ulp at x = %.17g\n", worst, at);
    tu_check(worst < 4.0, "ds__exp_neg within 4 ulp of exp(-x) on [0, 708)", "%.3f ulp at %.17g",
             worst, at);
    tu_check(ds__exp_neg(0.0) == 1.0 && ds__exp_neg(708.0) == 0.0 && ds__exp_neg(1e300) == 0.0 &&
                 ds__exp_neg(INFINITY) == 0.0 && ds__exp_neg(NAN) == 0.0,
             "ds__exp_neg: 1 at 0, 0 from 708 on, 0 for inf and NaN", "%g %g %g", ds__exp_neg(0.0),
             ds__exp_neg(708.0), ds__exp_neg(NAN));
}

/* ---------------------------------------------------------------- kernel against a loop */

typedef struct {
    size_t n;
    double cr, lr;
    const double *r;   /* receivers, n x 2 */
    const double *src; /* per ordered pair i * n + j: the source's position as i sees it, x2 */
} refcase;

/* F_i by the formula with libm's exp, and S_i = (1/N) sum_j |term| (for the bounds). */
static void reference(const refcase *c, double *F, double *S) {
    const size_t n = c->n;
    for (size_t i = 0; i < n; i++) {
        double fx = 0.0, fy = 0.0, s = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double dx = c->r[2 * i] - c->src[2 * (i * n + j)];
            double dy = c->r[2 * i + 1] - c->src[2 * (i * n + j) + 1];
            double d = hypot(dx, dy);
            if (d == 0.0)
                continue;
            double mag = c->cr / c->lr * exp(-d / c->lr);
            fx += mag * dx / d;
            fy += mag * dy / d;
            s += mag;
        }
        F[2 * i] = fx / (double)n;
        F[2 * i + 1] = fy / (double)n;
        S[i] = s / (double)n;
    }
}

/* A ring of L slots for n agents with random positions at every slot; tau[i * n + j] random in
 * [0, 0.3) at dt = 0.01 (short pairs, m from 0 to 29) or 0. */
typedef struct {
    size_t n, L;
    double *tau, *hist;
    ds__pairs pp;
} ringcase;

static double tau_mat(const void *ctx, size_t i, size_t j) {
    const ringcase *rc = ctx;
    return rc->tau[i * rc->n + j];
}

static void ring_make(ringcase *rc, size_t n, int zero, int asym, uint64_t *rng) {
    rc->n = n;
    rc->tau = calloc(n * n, sizeof *rc->tau);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            rc->tau[i * n + j] = zero ? 0.0 : 0.3 * tu_uniform(rng);
            rc->tau[j * n + i] = asym ? 0.3 * tu_uniform(rng) : rc->tau[i * n + j];
        }
    ds__pairs_init(&rc->pp, n, 0.01, !asym, tau_mat, rc, NULL);
    rc->L = rc->pp.L;
    rc->hist = calloc(n * 4 * rc->L + 8, sizeof *rc->hist);
    for (size_t i = 0; i < n; i++)
        for (size_t sl = 0; sl < rc->L; sl++)
            for (int c = 0; c < 2; c++) {
                double v = 2.0 * tu_uniform(rng);
                rc->hist[i * 4 * rc->L + 2 * sl + c] = v;
                rc->hist[i * 4 * rc->L + 2 * (sl + rc->L) + c] = v;
            }
}

static void ring_free(ringcase *rc) {
    ds__pairs_release(&rc->pp);
    free(rc->tau);
    free(rc->hist);
}

/* The delayed source positions of the ring at absolute index k (slot k mod L), by the plain
 * stencil of ds__pairsum_ref: m = floor(tau / dt), Lagrange weights of f, modulo indexing. */
static void ring_sources(const ringcase *rc, uint64_t k, double *src) {
    const size_t n = rc->n, L = rc->L;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            if (i == j)
                continue;
            double s = rc->tau[i * n + j] / 0.01, m = floor(s), w[3];
            ds__lagrange3(s - m, w);
            double p[2] = {0.0, 0.0};
            for (int node = 0; node < 3; node++) {
                int64_t idx = (int64_t)k - (int64_t)m - 2 + node;
                int64_t sl = ((idx % (int64_t)L) + (int64_t)L) % (int64_t)L;
                const double *h = rc->hist + j * 4 * L + 2 * (size_t)sl;
                p[0] += w[node] * h[0];
                p[1] += w[node] * h[1];
            }
            src[2 * (i * n + j)] = p[0];
            src[2 * (i * n + j) + 1] = p[1];
        }
}

/* Both forms at n agents (agents 0 and 1, and 2 and 3, coincident) against the reference. Each
 * computed term has relative error below 8u (sqrt, the exponential's 4 ulp and its argument's
 * rounding amplified by d / l_r <= 40 here, where terms are not negligible: below 60u together),
 * and F_i adds n - 1 + (lanes and chunks) <= n + 40 terms: |F - F_ref| <= (n + 100) u S_i, with
 * the reference's own error included. */
static void test_against_reference(size_t n, int asym) {
    uint64_t rng = tu_seed() ^ (0x72656600ull + n);
    ringcase rc;
    ring_make(&rc, n, 0, asym, &rng);
    const uint64_t k = 1000;
    const size_t head = (size_t)(k % rc.L);
    double *r = malloc(2 * n * sizeof *r), *src = malloc(2 * n * n * sizeof *src);
    double *F = malloc(2 * n * sizeof *F), *G = malloc(2 * n * sizeof *G);
    double *S = malloc(n * sizeof *S);
    for (size_t q = 0; q < 2 * n; q++)
        r[q] = 2.0 * tu_uniform(&rng);
    r[2] = r[0], r[3] = r[1], r[6] = r[4], r[7] = r[5];
    ds__repulsion rp;
    const double cr = 0.7, lr = 0.3;
    ds__repulsion_init(&rp, n, cr, lr);
    for (int form = 0; form < 2; form++) {
        if (form == 0) {
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++)
                    memcpy(src + 2 * (i * n + j), r + 2 * j, 2 * sizeof *r);
            ds__repulsion_current(&rp, r, F, 1);
        } else {
            ring_sources(&rc, k, src);
            ds__repulsion_delayed(&rp, &rc.pp, rc.hist, head, r, F, 1);
        }
        refcase c = {.n = n, .cr = cr, .lr = lr, .r = r, .src = src};
        reference(&c, G, S);
        double worst = 0.0;
        int finite = 1;
        for (size_t i = 0; i < n; i++) {
            double err = fmax(fabs(F[2 * i] - G[2 * i]), fabs(F[2 * i + 1] - G[2 * i + 1]));
            worst = fmax(worst, err / (((double)n + 100.0) * U * S[i]));
            finite &= isfinite(F[2 * i]) && isfinite(F[2 * i + 1]);
        }
        char name[160];
        snprintf(name, sizeof name, "%s form, N = %zu%s: kernel = double loop to rounding",
                 form ? "delayed" : "current", n, asym ? ", asymmetric delays" : "");
        printf("# %s: worst error / bound %.3g\n", name, worst);
        tu_check(finite && worst <= 1.0, name, "error %.3g of the bound", worst);
    }
    ds__repulsion_release(&rp);
    ring_free(&rc);
    free(r), free(src), free(F), free(G), free(S);
}

/* Every instruction-set path, both forms, the same bits (several chunks: n = 400). */
static void test_paths(void) {
    const size_t n = 400;
    uint64_t rng = tu_seed() ^ 0x70617468ull;
    ringcase rc;
    ring_make(&rc, n, 0, 0, &rng);
    double *r = malloc(2 * n * sizeof *r), *F[DS__ISA_COUNT][2];
    for (size_t q = 0; q < 2 * n; q++)
        r[q] = 3.0 * tu_uniform(&rng);
    ds__repulsion rp;
    ds__repulsion_init(&rp, n, 1.0, 0.5);
    int same = 1, tried = 0;
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        F[isa][0] = F[isa][1] = NULL;
        if (!ds__cpu_force_isa(isa))
            continue;
        tried++;
        for (int form = 0; form < 2; form++) {
            F[isa][form] = malloc(2 * n * sizeof(double));
            if (form)
                ds__repulsion_delayed(&rp, &rc.pp, rc.hist, 5, r, F[isa][form], 2);
            else
                ds__repulsion_current(&rp, r, F[isa][form], 2);
            same &= memcmp(F[isa][form], F[0][form], 2 * n * sizeof(double)) == 0;
        }
    }
    ds__cpu_force_isa(-1);
    printf("# %d instruction-set paths compared, %zu chunks\n", tried, rp.nchunks);
    tu_check(same && rp.nchunks > 1, "repulsion: every instruction-set path the same bits",
             "%d paths, %zu chunks", tried, rp.nchunks);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++)
        free(F[isa][0]), free(F[isa][1]);
    ds__repulsion_release(&rp);
    ring_free(&rc);
    free(r);
}

/* sum_i F_i = 0: the computed terms are exactly antisymmetric (F_ji = -F_ij bit for bit), so
 * the sum is only the rounding of the additions: each F_i adds at most n - 1 + nchunks + 3
 * terms, and the final sum n more, so |sum_i F_i| <= (2n + nchunks + 3) u sum_i S_i to first
 * order. */
static void test_momentum(void) {
    const size_t n = 400;
    uint64_t rng = tu_seed() ^ 0x6d6f6d65ull;
    double *r = malloc(2 * n * sizeof *r), *F = malloc(2 * n * sizeof *F);
    double *src = malloc(2 * n * n * sizeof *src), *G = malloc(2 * n * sizeof *G);
    double *S = malloc(n * sizeof *S);
    for (size_t q = 0; q < 2 * n; q++)
        r[q] = 1.5 * tu_uniform(&rng);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            memcpy(src + 2 * (i * n + j), r + 2 * j, 2 * sizeof *r);
    ds__repulsion rp;
    ds__repulsion_init(&rp, n, 0.9, 0.2);
    ds__repulsion_current(&rp, r, F, 2);
    refcase c = {.n = n, .cr = 0.9, .lr = 0.2, .r = r, .src = src};
    reference(&c, G, S);
    double sx = 0.0, sy = 0.0, tot = 0.0, mag = 0.0;
    for (size_t i = 0; i < n; i++) {
        sx += F[2 * i];
        sy += F[2 * i + 1];
        tot += S[i];
        mag = fmax(mag, hypot(F[2 * i], F[2 * i + 1]));
    }
    double bound = (2.0 * (double)n + (double)rp.nchunks + 3.0) * U * tot;
    printf("# momentum balance N = 400: |sum F| = %.3g, bound %.3g, largest |F_i| %.3g\n",
           hypot(sx, sy), bound, mag);
    tu_check(fabs(sx) <= bound && fabs(sy) <= bound && mag > 1e3 * bound,
             "momentum balance: the repulsion sums to zero over the swarm",
             "sum (%.3g, %.3g), bound %.3g", sx, sy, bound);
    ds__repulsion_release(&rp);
    free(r), free(F), free(src), free(G), free(S);
}

/* ---------------------------------------------------------------- runs */

typedef struct {
    double w, rho;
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

/* Runs p on the circle state cc (initial state and history) to t_end and returns the worst
 * relative deviation of radius, speed and angular velocity over the agents (about the origin
 * when centred, else about the centre of mass), and the final spread. */
static double circle_run(ds_params p, circle_ctx *cc, double t_end, double *spread) {
    const size_t n = p.n;
    double *init = malloc(4 * n * sizeof *init), *vprev = malloc(2 * n * sizeof *vprev);
    double *v = malloc(2 * n * sizeof *v), *r = malloc(2 * n * sizeof *r);
    for (size_t i = 0; i < n; i++) {
        double ph = cc->phase ? cc->phase[i] : 0.0, sg = cc->sense ? cc->sense[i] : 1.0;
        init[4 * i] = cc->rho * cos(ph);
        init[4 * i + 1] = cc->rho * sin(ph);
        init[4 * i + 2] = -sg * cc->rho * cc->w * sin(ph);
        init[4 * i + 3] = sg * cc->rho * cc->w * cos(ph);
    }
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = circle_history;
    p.history_ctx = cc;
    ds_swarm *s = NULL;
    double worst = INFINITY;
    if (ds_swarm_create(&p, &s) != DS_OK)
        goto done;
    ds_swarm_integrate(s, t_end - p.dt, NULL, NULL, NULL);
    ds_swarm_velocities(s, vprev);
    ds_swarm_step(s);
    ds_swarm_velocities(s, v);
    ds_swarm_positions(s, r);
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    *spread = ob.mean_distance;
    worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double sp = hypot(v[2 * i], v[2 * i + 1]);
        double cross = vprev[2 * i] * v[2 * i + 1] - vprev[2 * i + 1] * v[2 * i];
        double dot = vprev[2 * i] * v[2 * i] + vprev[2 * i + 1] * v[2 * i + 1];
        double om = fabs(atan2(cross, dot) / p.dt);
        worst = fmax(worst, fabs(hypot(r[2 * i], r[2 * i + 1]) - cc->rho) / cc->rho);
        worst = fmax(worst, fabs(sp - cc->w * cc->rho) / (cc->w * cc->rho));
        worst = fmax(worst, fabs(om - cc->w) / cc->w);
    }
done:
    ds_swarm_free(s);
    free(init), free(vprev), free(v), free(r);
    return worst;
}

/* Collapsed rotating state with alpha, beta: w^2 = A (1 - cos w tau) (no alpha, beta in it) and
 * beta w^2 rho^2 = alpha - A sin(w tau) / w. With repulsion, at N = 2: both agents compute the
 * same bits, every |r_ij| is exactly 0 and the convention F = 0 keeps the state exact. (At larger
 * N the delayed sums differ by rounding between agents, and the repulsion, of finite magnitude
 * C_r / (N l_r) at any small distance, blows the collapsed state apart: it is unstable.) */
static void test_rotating(size_t n, double cr) {
    ds_params p = ds_params_default();
    p.n = n;
    p.alpha = 1.5;
    p.beta = 0.7;
    p.repulsion = cr;
    const double A = p.a * (double)(n - 1) / (double)n, tau = p.delay.mu;
    double par[2] = {A, tau};
    double w = bisect(rot_g, par, 1.0, 1.98);
    double rho = sqrt((p.alpha - A * sin(w * tau) / w) / p.beta) / w;
    circle_ctx cc = {.w = w, .rho = rho};
    double spread = INFINITY;
    double worst = circle_run(p, &cc, 20.0, &spread);
    char name[128];
    snprintf(name, sizeof name, "rotating state N = %zu, alpha 1.5 beta 0.7, C_r = %g (speed %.5f)",
             n, cr, w * rho);
    printf("# %s: worst relative deviation %.3g, spread %.3g\n", name, worst, spread);
    /* Heun's error at dt = 0.01 is ~1e-5 (test_swarm.c); with repulsion the spread stays 0. */
    tu_check(worst < 1e-4 && (cr > 0.0 ? spread == 0.0 : spread < 1e-12), name,
             "deviation %.3g, spread %.3g", worst, spread);
}

/* The ring states: agents on a circle about a resting centre of mass (each sense's phasors sum
 * to zero). Without repulsion, half turning each way: w^2 = (a/N)(N - 1 + cos w tau),
 * beta w^2 rho^2 = alpha + (a/N) sin(w tau) / w. With current-position repulsion, all turning
 * the same way (the configuration is a rotating regular N-gon): the repulsion on i is radial,
 * F_i = r_i G(rho) / rho with G(rho) = (1/N) sum_{k=1}^{N-1} (C_r / l_r) exp(-2 rho sin(pi k / N)
 * / l_r) sin(pi k / N) (the chord of k steps is 2 rho sin(pi k / N), its radial share
 * sin(pi k / N)), so w^2 = (a/N)(N - 1 + cos w tau) - G(rho) / rho and the same rho equation. */
static double ring_G(size_t n, double rho, double cr, double lr) {
    double g = 0.0;
    for (size_t k = 1; k < n; k++) {
        double sk = sin(3.141592653589793 * (double)k / (double)n);
        g += cr / lr * exp(-2.0 * rho * sk / lr) * sk;
    }
    return g / (double)n;
}

static void test_ring(double cr) {
    const size_t n = 50, half = 25;
    ds_params p = ds_params_default();
    p.n = n;
    p.alpha = 1.5;
    p.beta = 0.7;
    p.repulsion = cr;
    p.repulsion_length = 0.3;
    const double a = p.a, tau = p.delay.mu, N = (double)n;
    double w = sqrt(a), rho = 1.0 / sqrt(a);
    for (int it = 0; it < 500; it++) {
        double G = cr > 0.0 ? ring_G(n, rho, cr, p.repulsion_length) : 0.0;
        w = sqrt(a / N * (N - 1.0 + cos(w * tau)) - G / rho);
        rho = sqrt((p.alpha + a / N * sin(w * tau) / w) / p.beta) / w;
    }
    double phase[50];
    int sense[50];
    for (size_t i = 0; i < n; i++) {
        int same = cr > 0.0;
        sense[i] = same || i < half ? 1 : -1;
        phase[i] =
            same ? 6.283185307179586 * (double)i / N
                 : 6.283185307179586 * (double)(i % half) / (double)half + (i < half ? 0.0 : 0.1);
    }
    circle_ctx cc = {.w = w, .rho = rho, .phase = phase, .sense = sense};
    double spread = 0.0;
    double worst = circle_run(p, &cc, 20.0, &spread);
    char name[160];
    snprintf(name, sizeof name, "%s ring, alpha 1.5 beta 0.7, C_r = %g (radius %.5f, w %.5f)",
             cr > 0.0 ? "same-sense" : "two-sense", cr, rho, w);
    printf("# %s: worst relative deviation %.3g\n", name, worst);
    tu_check(worst < 1e-4, name, "deviation %.3g", worst);
}

static double ab_g(double d, const double *par) { /* par: a, C_r, l_r */
    return par[0] * d - par[1] / par[2] * exp(-d / par[2]);
}

typedef struct {
    double t0, dmin, dmax;
} settle_ctx;

static int settle_step(void *vctx, const ds_swarm *s) {
    settle_ctx *c = vctx;
    if (ds_swarm_time(s) < c->t0)
        return 0;
    double r[4];
    ds_swarm_positions(s, r);
    double d = hypot(r[2] - r[0], r[3] - r[1]);
    c->dmin = fmin(c->dmin, d);
    c->dmax = fmax(c->dmax, d);
    return 0;
}

/* Two agents, alpha = 0 (no self-propulsion: the -beta |v|^2 v term only damps), zero delay.
 * At rest, attraction and repulsion balance where (a/N) d = (C_r / (N l_r)) exp(-d / l_r),
 * i.e. a d = (C_r / l_r) exp(-d / l_r) (d = l_r W(C_r / (a l_r^2))). The cubic damping leaves
 * a decaying oscillation of d about that root, so the root must lie between the smallest and
 * largest distance of the last periods, and that band must be narrow. */
static void test_two_agents(void) {
    ds_params p = ds_params_default();
    p.n = 2;
    p.a = 2.0;
    p.alpha = 0.0;
    p.beta = 2000.0;
    p.delay.mu = 0.0;
    p.repulsion = 1.0;
    p.repulsion_length = 0.5;
    double par[3] = {p.a, p.repulsion, p.repulsion_length};
    double dstar = bisect(ab_g, par, 1e-9, 10.0);
    double d0 = 1.3 * dstar;
    double init[8] = {-0.5 * d0, 0.0, 0.0, 0.0, 0.5 * d0, 0.0, 0.0, 0.0};
    p.initial = init;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    settle_ctx c = {.t0 = 290.0, .dmin = INFINITY, .dmax = 0.0};
    ds_swarm_integrate(s, 300.0, settle_step, &c, NULL);
    ds_swarm_free(s);
    printf("# two agents: root d* = %.9f, distance over t in [290, 300] in [%.9f, %.9f]\n", dstar,
           c.dmin, c.dmax);
    tu_check(c.dmin <= dstar && dstar <= c.dmax && c.dmax - c.dmin < 0.01 * dstar,
             "two agents without self-propulsion settle where a d = (C_r/l_r) exp(-d/l_r)",
             "root %.9f, band [%.9f, %.9f]", dstar, c.dmin, c.dmax);
}

/* Final positions and velocities of a run. */
static void final_state(ds_params p, double t_end, double *out) {
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, t_end, NULL, NULL, NULL);
    ds_swarm_positions(s, out);
    ds_swarm_velocities(s, out + 2 * p.n);
    ds_swarm_free(s);
}

static double maxdiff(const double *x, const double *y, size_t m) {
    double d = 0.0;
    for (size_t q = 0; q < m; q++)
        d = fmax(d, fabs(x[q] - y[q]));
    return d;
}

/* 1, 2 and 3 threads bit for bit (N = 400: 4 chunks), both forms; and C_r > 0 changes the run. */
static void test_threads(void) {
    ds_params p = ds_params_default();
    p.n = 400;
    p.box = 3.0;
    p.delay.sigma = 0.3;
    p.repulsion = 0.8;
    const size_t m = 4 * p.n;
    double *a = malloc(m * sizeof *a), *b = malloc(m * sizeof *b), *z = malloc(m * sizeof *z);
    for (int form = 0; form < 2; form++) {
        p.repulsion_delayed = form;
        int same = 1;
        p.threads = 1;
        final_state(p, 0.3, a);
        for (int th = 2; th <= 3; th++) {
            p.threads = th;
            final_state(p, 0.3, b);
            same &= memcmp(a, b, m * sizeof *a) == 0;
        }
        tu_check(same,
                 form ? "delayed repulsion: 1, 2, 3 threads bit-identical"
                      : "current repulsion: 1, 2, 3 threads bit-identical",
                 "max difference %g", maxdiff(a, b, m));
    }
    p.repulsion = 0.0;
    final_state(p, 0.3, z);
    tu_check(maxdiff(a, z, m) > 1e-6, "repulsion changes the run", "difference %g",
             maxdiff(a, z, m));
    free(a), free(b), free(z);
}

/* With every delay 0 the delayed form reads r_j(t) itself (weights 0, 0, 1: exact), so it
 * equals the current form; the direction j <- i is then the exact negation of i <- j and the
 * sums run in the same order, so the runs agree bit for bit (to rounding is what the model
 * promises; this checks the stronger property, which a change of order would break first). */
static void test_zero_delay(void) {
    ds_params p = ds_params_default();
    p.n = 40;
    p.delay.mu = 0.0;
    p.repulsion = 0.6;
    p.repulsion_length = 0.2;
    const size_t m = 4 * p.n;
    double a[160], b[160];
    final_state(p, 3.0, a);
    p.repulsion_delayed = 1;
    final_state(p, 3.0, b);
    tu_check(memcmp(a, b, sizeof a) == 0, "delayed repulsion with zero delays = current form",
             "max difference %g", maxdiff(a, b, m));
}

/* Second order (error ratio 4 per halving of dt) with repulsion, both forms: the corrector
 * must evaluate the force at the predicted positions (the m = 0 pairs of the delayed form at
 * the predicted slot); the predictor's force there would give first order. The start is a
 * perturbed circle turning one way, whose agents never pass close to each other: the force has
 * magnitude C_r / (N l_r) at any small distance and flips direction through r = 0, so a close
 * pass is nearly a jump of the field, and started from the box at rest (head-on encounters)
 * the measured ratios wander between 2 and 10. */
static void test_convergence(int delayed, int tiny) {
    ds_params p = ds_params_default();
    p.n = 6;
    p.a = 1.5;
    p.delay.mu = tiny ? 0.001 : 0.7;
    p.delay.sigma = tiny ? 0.0 : 0.3;
    p.delay_seed = 3;
    p.repulsion = 0.8;
    p.repulsion_length = 0.4;
    p.repulsion_delayed = delayed;
    p.alpha = 1.2;
    p.beta = 0.8;
    const size_t m = 4 * p.n;
    double init[24];
    for (size_t i = 0; i < 6; i++) {
        double th = 6.283185307179586 * (double)i / 6.0 + 0.05 * (double)(i * i);
        double rad = 0.8 + 0.03 * (double)i;
        init[4 * i] = rad * cos(th);
        init[4 * i + 1] = rad * sin(th);
        init[4 * i + 2] = -sin(th);
        init[4 * i + 3] = cos(th);
    }
    p.initial = init;
    p.history = DS_HISTORY_LINEAR;
    double y[5][24], e[4], ratio[3];
    for (int lev = 0; lev < 5; lev++) {
        p.dt = (tiny ? 0.016 : 0.04) / (double)(1 << lev);
        final_state(p, 6.0, y[lev]);
    }
    for (int lev = 0; lev < 4; lev++)
        e[lev] = maxdiff(y[lev], y[lev + 1], m);
    for (int lev = 0; lev < 3; lev++)
        ratio[lev] = e[lev] / e[lev + 1];
    char name[128];
    snprintf(name, sizeof name, "second order with %s repulsion%s", delayed ? "delayed" : "current",
             tiny ? ", delays below dt" : "");
    tu_check(fabs(ratio[2] - 4.0) < 0.25, name,
             "ratios %.4f %.4f %.4f (errors %.3g %.3g %.3g %.3g)", ratio[0], ratio[1], ratio[2],
             e[0], e[1], e[2], e[3]);
}

/* A checkpoint inside a time block, loaded and continued, gives the uninterrupted run's bits. */
static void test_checkpoint(void) {
    for (int form = 0; form < 2; form++) {
        ds_params p = ds_params_default();
        p.n = 30;
        p.delay.sigma = 0.4;
        p.repulsion = 0.5;
        p.repulsion_delayed = form;
        p.alpha = 1.3;
        p.beta = 0.9;
        double whole[120], cont[120];
        final_state(p, 6.0, whole);
        char path[512];
        snprintf(path, sizeof path, "%s/rep%d.ckpt", tu_tmpdir(), form);
        ds_swarm *s = NULL, *t = NULL;
        ds_swarm_create(&p, &s);
        ds_swarm_integrate(s, 2.03, NULL, NULL, NULL);
        ds_status st = ds_swarm_checkpoint_save(s, path);
        ds_swarm_free(s);
        if (st == DS_OK)
            st = ds_swarm_checkpoint_load(path, &t);
        if (st == DS_OK) {
            ds_swarm_integrate(t, 6.0, NULL, NULL, NULL);
            ds_swarm_positions(t, cont);
            ds_swarm_velocities(t, cont + 60);
        }
        tu_check(st == DS_OK && memcmp(whole, cont, sizeof whole) == 0 &&
                     ds_swarm_params(t)->repulsion == 0.5 &&
                     ds_swarm_params(t)->repulsion_delayed == form,
                 form ? "checkpoint + restart of a delayed-repulsion run = uninterrupted run"
                      : "checkpoint + restart of a repulsion run = uninterrupted run",
                 "status %s, difference %g", ds_strerror(st), maxdiff(whole, cont, 120));
        ds_swarm_free(t);
    }
}

/* Each refused value names its field, with the reason. */
static void test_checks(void) {
    static const struct {
        const char *what;
        ds_param_id id;
        const char *reason;
    } cases[] = {
        {"alpha = -1", DS_PARAM_ALPHA,
         "alpha: the self-propulsion must be finite and >= 0, got -1"},
        {"alpha = inf", DS_PARAM_ALPHA,
         "alpha: the self-propulsion must be finite and >= 0, got inf"},
        {"beta = 0", DS_PARAM_BETA, "beta: the speed saturation must be finite and > 0, got 0"},
        {"beta = nan", DS_PARAM_BETA, "beta: the speed saturation must be finite and > 0, got nan"},
        {"repulsion = -0.5", DS_PARAM_REPULSION,
         "repulsion: the repulsion strength must be finite and >= 0, got -0.5"},
        {"repulsion_length = 0", DS_PARAM_REPULSION_LENGTH,
         "repulsion-length: the repulsion length must be finite and > 0, got 0"},
        {"repulsion_delayed = 2", DS_PARAM_REPULSION,
         "repulsion: repulsion_delayed must be 0 or 1, got 2"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = ds_params_default();
        switch (c) {
        case 0:
            p.alpha = -1.0;
            break;
        case 1:
            p.alpha = INFINITY;
            break;
        case 2:
            p.beta = 0.0;
            break;
        case 3:
            p.beta = NAN;
            break;
        case 4:
            p.repulsion = -0.5;
            break;
        case 5:
            p.repulsion_length = 0.0;
            break;
        default:
            p.repulsion_delayed = 2;
            break;
        }
        ds_param_id id = DS_PARAM_COUNT;
        char msg[256];
        ds_status st = ds_params_check_field(&p, &id, NULL, 0);
        ds_params_check(&p, msg, sizeof msg);
        ds_swarm *s = NULL;
        ds_status cs = ds_swarm_create(&p, &s);
        tu_check(st == DS_ERR_INVALID && id == cases[c].id && strcmp(msg, cases[c].reason) == 0 &&
                     cs == DS_ERR_INVALID && !s,
                 "params check names the field", "%s: id %d, '%s'", cases[c].what, (int)id, msg);
    }
    ds_params p = ds_params_default();
    p.alpha = 0.0;
    p.repulsion = 0.0;
    tu_check(ds_params_check(&p, NULL, 0) == DS_OK, "alpha = 0 and C_r = 0 are valid", "refused");
}

int main(void) {
    test_exp();
    test_against_reference(37, 0);
    test_against_reference(37, 1);
    test_against_reference(300, 0);
    test_paths();
    test_momentum();
    test_rotating(50, 0.0);
    test_rotating(2, 0.7);
    test_ring(0.0);
    test_ring(1.0);
    test_two_agents();
    test_threads();
    test_zero_delay();
    test_convergence(0, 0);
    test_convergence(1, 0);
    test_convergence(1, 1);
    test_checkpoint();
    test_checks();
    return tu_finish();
}
