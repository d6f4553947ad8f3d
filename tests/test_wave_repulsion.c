/*
 * test_wave_repulsion.c - the spectrum of a rotating wave with Morse repulsion, current and
 * delayed (wave_repulsion.c), against two independent references: the characteristic matrix at
 * lambda = 0 is minus the state Jacobian of the wave equations, here by central differences of
 * ds_wave_equations (which wave_repulsion.c's terms do not enter); and direct simulation with the
 * library's integrator of the wave perturbed along a computed eigenvector (the perturbation's
 * rate and frequency, O(dt^2) as dt halves). Also: dDelta/dlambda against central differences in
 * lambda, the trivial roots found, and the refusal of a pair at distance 0 (no derivative).
 *
 * The waves: N = 5 agents of the Gaussian law (mu = 2, sigma = 0.3; the delay seed's own
 * realisation, not hard-coded) found without repulsion from the collapsed start, then by Newton
 * with the repulsion switched on: current C_r = 0.002, l_r = 0.2 (the agents' spread is about
 * 0.03, so Dh ~ f / |d| is of order 0.1 against the coupling a/N = 0.4), delayed C_r = 0.5,
 * l_r = 1 (d_ij = rho_i - Q_ij rho_j is of the wave's radius); either moves the chosen root by
 * more than 1e-2 from every root of the same realisation without repulsion (checked), far beyond
 * the simulation's tolerance.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { N = 5, M = 2 * N };

typedef struct {
    ds_params p;
    ds_wave_system sys;
    ds_wave w;
} rwave;

/* The wave of p (n, sigma, seed) with repulsion C, length l (delayed or not); 0 on success. */
static int make(rwave *r, double C, double l, int delayed) {
    memset(r, 0, sizeof *r);
    r->p = ds_params_default();
    r->p.n = N;
    r->p.delay.sigma = 0.3;
    r->p.delay_seed = 3;
    char msg[256] = "";
    ds_wave_system s0;
    if (ds_wave_system_from_params(&r->p, &s0, NULL, msg, sizeof msg) != DS_OK)
        return -1;
    ds_status st = ds_wave_find(&s0, DS_WAVE_START_COLLAPSED, NULL, NULL, &r->w, msg, sizeof msg);
    ds_wave_system_release(&s0);
    r->p.repulsion = C;
    r->p.repulsion_length = l;
    r->p.repulsion_delayed = delayed;
    if (st == DS_OK)
        st = ds_wave_system_from_params(&r->p, &r->sys, NULL, msg, sizeof msg);
    if (st == DS_OK)
        st = ds_wave_newton(&r->sys, NULL, &r->w, msg, sizeof msg);
    if (st != DS_OK)
        printf("  wave (C = %g, l = %g, delayed %d): %s\n", C, l, delayed, msg);
    return st == DS_OK ? 0 : -1;
}

static void release(rwave *r) {
    ds_wave_release(&r->w);
    ds_wave_system_release(&r->sys);
}

/* Delta(0) = -dg/drho: central differences at h and h/2; per entry the bound
 * 2 |FD(h) - FD(h/2)| (the truncation error of FD(h/2) is a third of their difference, Richardson)
 * + 4 eps max|g| / h (rounding). */
static void check_jacobian(const rwave *r, const char *name) {
    double _Complex D[M * M], dD[M * M];
    ds_wave_char_matrix(&r->sys, r->w.rho, r->w.omega, 0.0, D, NULL);
    double rho[M], gp[M], gm[M], f1[M * M], f2[M * M], gmax = 0.0;
    const double h = 1e-4;
    ds_wave_equations(&r->sys, r->w.rho, r->w.omega, gp);
    for (size_t k = 0; k < M; k++)
        gmax = fmax(gmax, fabs(gp[k]) + 1.0);
    for (int pass = 0; pass < 2; pass++) {
        const double hh = pass ? h / 2 : h;
        for (size_t c = 0; c < M; c++) {
            memcpy(rho, r->w.rho, sizeof rho);
            rho[c] += hh;
            ds_wave_equations(&r->sys, rho, r->w.omega, gp);
            rho[c] -= 2 * hh;
            ds_wave_equations(&r->sys, rho, r->w.omega, gm);
            for (size_t q = 0; q < M; q++)
                (pass ? f2 : f1)[q * M + c] = (gp[q] - gm[q]) / (2 * hh);
        }
    }
    double worst = 0.0, biggest = 0.0;
    for (size_t k = 0; k < M * M; k++) {
        const double tol = 2 * fabs(f1[k] - f2[k]) + 4 * DBL_EPSILON * gmax / (h / 2) + 1e-12;
        worst = fmax(worst, fabs(creal(D[k]) + f2[k]) / tol + fabs(cimag(D[k])));
        biggest = fmax(biggest, fabs(f2[k]));
    }
    tu_check(worst <= 1.0, name, "worst |Delta(0) + dg/drho| / bound %.3g (largest entry %.3g)",
             worst, biggest);
    /* dDelta/dlambda against central differences in lambda: error h^2/6 |Delta'''|, Delta'''
     * = -tau^3 e^{-lambda tau} terms: bound (h^2/6) (sum |W| + |Dh|) tau_max^3 e^{|Re| tau}
     * majorised by 1e-6 at h = 1e-4 for these delays (tau < 3.5) and weights (< 1). */
    const double _Complex z = 0.3 + 1.1 * I, hz = 1e-4;
    double _Complex Dp[M * M], Dm[M * M];
    ds_wave_char_matrix(&r->sys, r->w.rho, r->w.omega, z, NULL, dD);
    ds_wave_char_matrix(&r->sys, r->w.rho, r->w.omega, z + hz, Dp, NULL);
    ds_wave_char_matrix(&r->sys, r->w.rho, r->w.omega, z - hz, Dm, NULL);
    double dworst = 0.0;
    for (size_t k = 0; k < M * M; k++)
        dworst = fmax(dworst, cabs(dD[k] - (Dp[k] - Dm[k]) / (2 * hz)));
    tu_check(dworst < 1e-6, "derivative in lambda", "%s: worst %.3g", name, dworst);
}

/* ---------------------------------------------------------------- direct simulation */

typedef struct {
    const rwave *r;
    double _Complex lambda;
    const double _Complex *v;
    double eps;
} perturbed;

/* r_i(t) = R(omega t)(rho_i + eps Re(e^{lambda t} v_i)) and its velocity. */
static void state_at(const perturbed *p, size_t i, double t, double r[2], double v[2]) {
    const double om = p->r->w.omega, c = cos(om * t), s = sin(om * t);
    const double _Complex e = cexp(p->lambda * t);
    double y[2], dy[2];
    for (int k = 0; k < 2; k++) {
        y[k] = p->r->w.rho[2 * i + k] + p->eps * creal(e * p->v[2 * i + k]);
        dy[k] = p->eps * creal(p->lambda * e * p->v[2 * i + k]);
    }
    const double u[2] = {-om * y[1] + dy[0], om * y[0] + dy[1]};
    r[0] = c * y[0] - s * y[1];
    r[1] = s * y[0] + c * y[1];
    if (v) {
        v[0] = c * u[0] - s * u[1];
        v[1] = s * u[0] + c * u[1];
    }
}

static void history_fn(void *ctx, size_t i, double t, double out[2]) {
    state_at(ctx, i, t, out, NULL);
}

/* Agent a's positions every 0.05 from t = 1 to 12 (220 samples) of the run started on pt. */
static int run(const perturbed *pt, double dt, size_t a, double (*xy)[2]) {
    double init[4 * N], pos[2 * N];
    for (size_t i = 0; i < N; i++)
        state_at(pt, i, 0.0, init + 4 * i, init + 4 * i + 2);
    ds_params p = pt->r->p;
    p.dt = dt;
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = history_fn;
    p.history_ctx = (void *)pt;
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return -1;
    const size_t every = (size_t)lround(0.05 / dt);
    size_t ns = 0;
    for (size_t k = 1; k <= (size_t)lround(12.0 / dt) && ds_swarm_step(s) == DS_OK; k++) {
        if (k % every || (double)k * dt < 1.0 - 1e-9)
            continue;
        ds_swarm_positions(s, pos);
        xy[ns][0] = pos[2 * a];
        xy[ns][1] = pos[2 * a + 1];
        ns++;
    }
    ds_swarm_free(s);
    return ns == 221 ? 0 : -1;
}

/* The rate of the perturbation: z(t) = R(-omega t)(B_a - A_a)(t), B the perturbed run and A the
 * run on the wave itself (the two share the discrete wave's O(dt^2) drift, which cancels), fitted
 * by Prony (z_{k+2} = p z_{k+1} + q z_k, e^{0.05 lambda} the roots of s^2 - p s - q). */
static double _Complex measured(const perturbed *pt, double dt, size_t a) {
    static double A[221][2], B[221][2];
    perturbed on = *pt;
    on.eps = 0.0;
    if (run(&on, dt, a, A) || run(pt, dt, a, B))
        return NAN;
    double z[221][2], a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (size_t k = 0; k < 221; k++) {
        const double t = 1.0 + 0.05 * (double)k, c = cos(pt->r->w.omega * t);
        const double s = sin(pt->r->w.omega * t);
        const double d0 = B[k][0] - A[k][0], d1 = B[k][1] - A[k][1];
        z[k][0] = c * d0 + s * d1;
        z[k][1] = -s * d0 + c * d1;
    }
    for (size_t k = 0; k + 2 < 221; k++)
        for (int c = 0; c < 2; c++) {
            const double u = z[k + 1][c], v = z[k][c], y = z[k + 2][c];
            a11 += u * u;
            a12 += u * v;
            a22 += v * v;
            b1 += u * y;
            b2 += v * y;
        }
    const double det = a11 * a22 - a12 * a12, pp = (b1 * a22 - b2 * a12) / det,
                 qq = (a11 * b2 - a12 * b1) / det;
    const double _Complex sr = csqrt(pp * pp + 4.0 * qq + 0.0 * I);
    double _Complex lam = clog(0.5 * (pp + sr)) / 0.05;
    return cimag(lam) < 0.0 ? conj(lam) : lam;
}

/* The rightmost non-trivial root with Im > 0.3 (a nearly real pair turns too little over the
 * window for the fit), simulated at dt = 0.01 and 0.005: Heun's O(dt^2) makes the first error 4
 * times the second (within [3, 5]) and the second below 1e-3; the root moved by the repulsion
 * (against the same realisation's wave without it) by more than 1e-2, so that a missing or wrong
 * repulsion term fails. */
static void check_simulation(const rwave *r, const char *name, const rwave *plain) {
    double _Complex vec[(DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * M];
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = 10;
    char msg[256] = "";
    ds_status st = ds_wave_spectrum(&r->sys, r->w.rho, r->w.omega, &sp, res, vec, NULL, NULL, NULL,
                                    msg, sizeof msg);
    int trivial = 0;
    size_t pick = res->count;
    for (size_t k = 0; st == DS_OK && k < res->count; k++) {
        trivial += res->root[k].kind != DS_WAVE_ROOT_NONTRIVIAL;
        if (pick == res->count && res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL &&
            cimag(res->root[k].lambda) > 0.3)
            pick = k;
    }
    tu_check(st == DS_OK && trivial == 3 && pick < res->count, "spectrum with repulsion",
             "%s: %s, %d trivial roots", name, msg, trivial);
    if (st != DS_OK || pick == res->count) {
        free(res);
        return;
    }
    const double _Complex lam = res->root[pick].lambda, *v = vec + pick * M;
    double moved = INFINITY; /* to the nearest root of the same realisation without repulsion */
    ds_wave_spectrum_result *r0 = malloc(sizeof *r0);
    sp.roots = 40;
    if (ds_wave_spectrum(&plain->sys, plain->w.rho, plain->w.omega, &sp, r0, NULL, NULL, NULL, NULL,
                         msg, sizeof msg) == DS_OK)
        for (size_t k = 0; k < r0->count; k++)
            moved = fmin(moved, cabs(r0->root[k].lambda - lam));
    free(r0);
    tu_check(moved > 1e-2, "the repulsion moves the root", "%s: by %.3g", name, moved);
    size_t a = 0; /* the agent the mode moves most */
    for (size_t i = 1; i < N; i++)
        if (cabs(v[2 * i]) + cabs(v[2 * i + 1]) > cabs(v[2 * a]) + cabs(v[2 * a + 1]))
            a = i;
    perturbed pt = {r, lam, v, 1e-8};
    const double _Complex l1 = measured(&pt, 0.01, a), l2 = measured(&pt, 0.005, a);
    const double e1 = cabs(l1 - lam), e2 = cabs(l2 - lam);
    printf("  %s: root %.8f%+.8fi; measured dt 0.01: error %.3g, dt 0.005: error %.3g, ratio "
           "%.3f\n",
           name, creal(lam), cimag(lam), e1, e2, e1 / e2);
    tu_check(e2 < 1e-3 && e1 / e2 > 3.0 && e1 / e2 < 5.0, "simulation rate and frequency",
             "%s: errors %.3g, %.3g", name, e1, e2);
    free(res);
}

int main(void) {
    for (int delayed = 0; delayed < 2; delayed++) {
        const char *name = delayed ? "delayed repulsion" : "current repulsion";
        rwave plain, r;
        if (!tu_check(make(&plain, 0.0, 1.0, 0) == 0 &&
                          make(&r, delayed ? 0.5 : 0.002, delayed ? 1.0 : 0.2, delayed) == 0,
                      name, "no wave"))
            continue;
        printf("  %s: omega %.6f, spread %.4f (without: %.6f)\n", name, r.w.omega,
               r.w.mean_distance, plain.w.omega);
        check_jacobian(&r, name);
        check_simulation(&r, name, &plain);
        release(&plain);
        release(&r);
    }
    /* The collapsed wave with current repulsion: every pair at distance 0, no linearisation. */
    ds_params p = ds_params_default();
    p.n = N;
    p.repulsion = 0.5;
    ds_wave_system sys;
    ds_wave w;
    char msg[256] = "";
    ds_status st = ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg);
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    ds_status s2 = st == DS_OK ? ds_wave_spectrum(&sys, w.rho, w.omega, NULL, res, NULL, NULL, NULL,
                                                  NULL, msg, sizeof msg)
                               : st;
    tu_check(s2 == DS_ERR_INVALID && strstr(msg, "distance 0"), "refused at distance 0",
             "status %d: %s", (int)s2, msg);
    free(res);
    if (st == DS_OK)
        ds_wave_release(&w);
    ds_wave_system_release(&sys);
    return tu_finish();
}
