/*
 * test_lyapunov.c - the Lyapunov exponents of a run (ds_swarm_lyapunov_start, ds_swarm_lyapunov;
 * src/model/lyapunov.c, docs/analysis.md "Lyapunov exponents").
 *
 *  1. free agents (a = 0), N = 2, alpha = 1.5, beta = 0.7, at the free speed: the spectrum is 3N
 *     zeros and N copies of the speed's relaxation. Derivation: with a = 0 an agent's tangent is
 *     dr' = dv, dv' = J(v) dv, J(v) = (alpha - beta |v|^2) I - 2 beta v v^T; at |v|^2 = alpha /
 *     beta, J = -2 alpha along v and 0 across it: dr (2 directions) and dv across v (dr then
 *     drifts linearly) are neutral, dv along v decays at -2 alpha. Heun's step multiplies that
 *     component by g = 1 - 2 alpha dt + 2 alpha^2 dt^2, so the discrete map's exponent is
 *     log(g) / dt (-2 alpha + O(dt^2)). Checked: the N decaying ones against log(g)/dt, the sum of
 *     all 4N (the volume rate, N log(g) / dt exactly once the ring holds only the run's own past),
 *     the zeros within the shear's bound, and the convergence as dt halves (the error against
 *     -2 alpha falls by 4);
 *  2. the largest exponent against the two-trajectory method written here (Benettin's original:
 *     a second swarm eps away, renormalised every interval in the same norm), N = 4, random
 *     delays, velocity noise and heading noise (the same realisation in both);
 *  3. the collapsed rotating state at sigma = 0 (fixed delay), N = 3: against the real parts of
 *     its characteristic roots, computed here from the closed form (permutation symmetry: the
 *     centre-of-mass block and N - 1 identical relative blocks, in the co-rotating frame) by
 *     Newton from a grid, completeness checked by the argument principle;
 *  4. bit-identical exponents for 1 and 2 threads (several chunks of rows), the swarm's own bits
 *     untouched by its tangents, the refusals;
 *  5. the fast paths against the portable ones, bit for bit (their contract: the same operations
 *     in the same order): the copies' fused step (AVX-512F, AVX2 and SSE2 forced), the
 *     Jacobians (AVX-512F, SSE2) and
 *     the QR's AVX2 passes
 *     against the two-pass step and the portable QR (ds__swarm_force_step, ds__cpu_force_isa),
 *     with and without short pairs, with pairs of m = 0 (where the fused step does not apply),
 *     velocity and heading noise, K = 5 (a group of four dot products and a remainder); the
 *     copies orthonormalised only where needed against at every QR, within the Cholesky
 *     factor's rounding, and a growing copy rescaled by the bound on log R;
 *  6. the copies' lag (lyapunov.h, DS__LYAP_LAG): lags 3, 7, 64 and the default, with and
 *     without extra syncs, against the step-by-step run (lag 1), bit for bit: exponents, and
 *     every copy's state and ring; with the float kernel and with the double ones;
 *  7. the float kernel (pairs_float.c) against the double kernel on the same runs, within the
 *     first-order bound derived at test_float; with a streamed fold, threads raised after the
 *     copies started.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "lyapunov.h"
#include "pairs_float.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ds_swarm *make(const ds_params *p) {
    ds_swarm *s = NULL;
    char msg[256];
    if (ds_params_check(p, msg, sizeof msg) != DS_OK) {
        printf("# params refused: %s\n", msg);
        return NULL;
    }
    return ds_swarm_create(p, &s) == DS_OK ? s : NULL;
}

static int start(ds_swarm *s, size_t k, double interval) {
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    lp.k = k;
    lp.interval = interval;
    char msg[256] = "";
    ds_status st = ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg);
    if (st != DS_OK)
        printf("# lyapunov_start: %s\n", msg);
    return st == DS_OK;
}

/* ---------------------------------------------------------------- 1. free agents */

/* Exponents of N = 2 free agents at the free speed, K = 4N, over the window [t1, t2]. */
static int free_run(double dt, double interval, double t1, double t2, double *e, double *se) {
    const size_t N = 2;
    const double al = 1.5, be = 0.7, sp = sqrt(al / be);
    double init[8];
    for (size_t i = 0; i < N; i++) {
        const double th = 0.7 + 2.1 * (double)i;
        init[4 * i] = (double)i;
        init[4 * i + 1] = -0.5 * (double)i;
        init[4 * i + 2] = sp * cos(th);
        init[4 * i + 3] = sp * sin(th);
    }
    ds_params p = ds_params_default();
    p.n = N;
    p.a = 0.0;
    p.alpha = al;
    p.beta = be;
    p.dt = dt;
    p.initial = init;
    p.delay.mu = 0.5;
    p.delay.sigma = 0.0;
    p.delay.kind = DS_DELAY_FIXED;
    ds_swarm *s = make(&p);
    if (!s || !start(s, 4 * N, interval) || ds_swarm_set_window(s, t1, t2) != DS_OK) {
        ds_swarm_free(s);
        return 0;
    }
    ds_stop_reason why;
    int ok = ds_swarm_integrate(s, t2, NULL, NULL, &why) == DS_OK && why == DS_STOP_FINISHED &&
             ds_swarm_lyapunov(s, e, se, NULL) == DS_OK;
    ds_swarm_free(s);
    return ok;
}

static void test_free_agents(void) {
    const size_t N = 2;
    const double al = 1.5, t1 = 50.0, t2 = 150.0, dt = 0.01;
    const double ldg = log(1.0 - 2.0 * al * dt + 2.0 * al * al * dt * dt) / dt;
    double e[8], se[8], e2[8], se2[8];
    if (!tu_check(free_run(dt, 0.5, t1, t2, e, se), "free run", " "))
        return;
    /* The decaying directions converge exponentially (gap 2 alpha, e^-150 by t1): each is
     * log(g)/dt to the rounding of the per-interval logs (1e-15 relative, 200 intervals). */
    double worst = 0.0, sum = 0.0, zsum = 0.0, zmax = 0.0;
    for (size_t c = 3 * N; c < 4 * N; c++)
        worst = fmax(worst, fabs(e[c] - ldg));
    for (size_t c = 0; c < 4 * N; c++)
        sum += e[c];
    for (size_t c = 0; c < 3 * N; c++) {
        zsum += e[c];
        zmax = fmax(zmax, fabs(e[c]));
    }
    tu_check(worst < 1e-9, "free agents: N exponents log(g)/dt", "worst %.3g (%.12g)", worst, ldg);
    tu_check(fabs(sum - (double)N * ldg) < 1e-9, "free agents: the volume rate",
             "sum %.15g, N log(g)/dt %.15g", sum, (double)N * ldg);
    tu_check(fabs(zsum) < 1e-9, "free agents: the neutral block's volume", "%.3g", zsum);
    /* The shear dr += t dv: the leading singular value grows like t, so a window's rate is at
     * most log(t2/t1)/(t2 - t1) above 0 (the last as far below), plus the history weighting,
     * within a factor (1 + L dt)^2 of the Euclidean norm: log of it over the window. */
    const double L = floor(0.5 / dt) + 3 + DS__BLOCK;
    const double zb = (log(t2 / t1) + 2.0 * log(1.0 + L * dt)) / (t2 - t1);
    tu_check(zmax <= zb, "free agents: 3N zeros", "max |e| %.3g, bound %.3g", zmax, zb);
    /* QR every 5: the decaying columns shrink by g^500 = e^-15 against the neutral ones, their
     * Cholesky pivots by e^-30 = 1e-13 of their squared norms, below the 1e-8 of lyapunov_qr.c:
     * modified Gram-Schmidt instead, whose R is accurate to eps e^15 = 1e-9 relative. */
    if (tu_check(free_run(dt, 5.0, t1, t2, e2, se2), "free run, QR every 5", " ")) {
        double w5 = 0.0;
        for (size_t c = 3 * N; c < 4 * N; c++)
            w5 = fmax(w5, fabs(e2[c] - ldg));
        tu_check(w5 < 1e-8, "free agents: Gram-Schmidt's exponents", "worst %.3g", w5);
    }
    /* Convergence as dt halves: the error against -2 alpha is (4/3) alpha^3 dt^2 + O(dt^3). */
    if (!tu_check(free_run(dt / 2, 0.5, t1, t2, e2, se2), "free run dt/2", " "))
        return;
    const double r = fabs(e[3 * N] + 2.0 * al) / fabs(e2[3 * N] + 2.0 * al);
    const double h = dt / 2, ldg2 = log(1.0 - 2.0 * al * h + 2.0 * al * al * h * h) / h;
    const double rx = (ldg + 2.0 * al) / (ldg2 + 2.0 * al); /* 4 (1 + 1.5 alpha dt / 2) */
    tu_check(fabs(r - rx) < 1e-3 && fabs(rx - 4.0) < 0.1, "free agents: second order in dt",
             "error ratio %.4f, expected %.4f (errors %.3g, %.3g)", r, rx,
             fabs(e[3 * N] + 2.0 * al), fabs(e2[3 * N] + 2.0 * al));
}

/* ---------------------------------------------------------------- 2. two trajectories */

/* The norm of lyapunov.c's QR between swarms a and b: sum of dr.dr + dv.dv now plus 1/L times
 * the sum of dr.dr over the ring's L distinct slots. */
static double distance(const ds_swarm *a, const ds_swarm *b) {
    const size_t n = a->n, L = a->pairs.L;
    double now = 0.0, past = 0.0;
    for (size_t e = 0; e < 2 * n; e++) {
        const double dr = b->r[e] - a->r[e], dv = b->v[e] - a->v[e];
        now += dr * dr + dv * dv;
    }
    for (size_t q = 0; q < n; q++)
        for (size_t e = 0; e < 2 * L; e++) {
            const double d = b->hist[q * 4 * L + e] - a->hist[q * 4 * L + e];
            past += d * d;
        }
    return sqrt(now + past / (double)L);
}

/* b = a + f (b - a) in every part of the state the next steps read. */
static void pull(const ds_swarm *a, ds_swarm *b, double f) {
    const size_t n = a->n, L = a->pairs.L, nb = a->pairs.npad * 2 * DS__BLOCK;
    for (size_t e = 0; e < 2 * n; e++) {
        b->r[e] = a->r[e] + f * (b->r[e] - a->r[e]);
        b->v[e] = a->v[e] + f * (b->v[e] - a->v[e]);
        b->D[e] = a->D[e] + f * (b->D[e] - a->D[e]);
    }
    for (size_t e = 0; e < n * 4 * L; e++)
        b->hist[e] = a->hist[e] + f * (b->hist[e] - a->hist[e]);
    for (size_t e = 0; e < nb; e++)
        b->pairs.block[e] = a->pairs.block[e] + f * (b->pairs.block[e] - a->pairs.block[e]);
}

/* The tangent's first vector before its normalisation (lyapunov.c's initial_copy, copy 0, seed
 * 1): (dr, dv) of agent q from two Box-Muller pairs of Philox counters (0, q, h, 0). */
static void first_vector(size_t n, double *z) {
    for (size_t q = 0; q < n; q++)
        for (uint32_t h = 0; h < 2; h++) {
            const uint32_t ctr[4] = {0, (uint32_t)q, h, 0};
            double u[2];
            ds__uniform2(1, DS__TAG_LYAPUNOV, ctr, u);
            const double rad = sqrt(-2.0 * log(u[0])), ph = 6.283185307179586 * u[1];
            z[4 * q + 2 * h] = rad * cos(ph);
            z[4 * q + 2 * h + 1] = rad * sin(ph);
        }
}

static void test_two_trajectories(ds_noise_kind kind, int graph) {
    const size_t N = 4;
    const double dt = 0.01, T = 1.0, t1 = 20.0, t2 = 60.0, eps = 1e-7;
    ds_params p = ds_params_default();
    p.n = N;
    p.a = 1.0;
    p.dt = dt;
    p.delay.mu = 1.0;
    p.delay.sigma = 0.3;
    p.initial_velocity = DS_VELOCITY_UNIT;
    p.noise = 0.02;
    p.noise_kind = kind;
    if (graph) { /* the links' kernel: Erdos-Renyi, p = 0.7, without noise */
        p.graph = DS_GRAPH_ER;
        p.graph_p = 0.7;
        p.noise = 0.0;
    }
    ds_swarm *a = make(&p), *plain = make(&p);
    double x[16], z[16], zz = 0.0;
    if (a) {
        ds_swarm_positions(a, x + 8); /* x: positions then velocities, reordered below */
        ds_swarm_velocities(a, z);
    }
    double init[16];
    for (size_t q = 0; a && q < N; q++) {
        init[4 * q] = x[8 + 2 * q];
        init[4 * q + 1] = x[8 + 2 * q + 1];
        init[4 * q + 2] = z[2 * q];
        init[4 * q + 3] = z[2 * q + 1];
    }
    first_vector(N, z);
    for (size_t q = 0; q < N; q++) /* constant past: the ring adds |dr|^2 once more */
        zz += 2.0 * (z[4 * q] * z[4 * q] + z[4 * q + 1] * z[4 * q + 1]) +
              z[4 * q + 2] * z[4 * q + 2] + z[4 * q + 3] * z[4 * q + 3];
    for (size_t e = 0; e < 4 * N; e++)
        x[e] = (a ? init[e] : 0.0) + eps * z[e] / sqrt(zz);
    ds_params pb = p;
    pb.initial = x;
    ds_swarm *b = make(&pb);
    if (!tu_check(a && b && plain && start(a, 1, T) && ds_swarm_set_window(a, t1, t2) == DS_OK,
                  "two trajectories: set up", " ")) {
        ds_swarm_free(a);
        ds_swarm_free(b);
        ds_swarm_free(plain);
        return;
    }
    double sum = 0.0, bsum[4] = {0};
    size_t m = 0, same = 1;
    const uint64_t every = (uint64_t)(T / dt + 0.5), k2 = (uint64_t)(t2 / dt + 0.5);
    for (uint64_t k = 1; k <= k2; k++) {
        if (ds_swarm_step(a) != DS_OK || ds_swarm_step(b) != DS_OK || ds_swarm_step(plain))
            break;
        same &= !memcmp(a->r, plain->r, 2 * N * sizeof *a->r);
        if (k % every)
            continue;
        const double d = distance(a, b), lg = log(d / eps);
        pull(a, b, eps / d);
        if ((double)k * dt - T >= t1 - 0.5 * dt) { /* inside the window */
            sum += lg;
            bsum[m * 4 / 40] += lg; /* 40 intervals in 4 batches */
            m++;
        }
    }
    double e[1], se[1];
    ds_lyapunov_info info;
    int ok = ds_swarm_lyapunov(a, e, se, &info) == DS_OK;
    const double lam = sum / ((double)m * T);
    double bm = 0.0, bv = 0.0;
    for (int q = 0; q < 4; q++)
        bm += bsum[q] / (10.0 * T) / 4.0;
    for (int q = 0; q < 4; q++)
        bv += (bsum[q] / (10.0 * T) - bm) * (bsum[q] / (10.0 * T) - bm) / 3.0;
    const double se2 = sqrt(bv / 4.0);
    tu_check(same, "two trajectories: the tangents leave the swarm's bits", " ");
    tu_check(ok && info.intervals == m && m == 40, "two trajectories: the window's intervals",
             "%zu and %zu", ok ? info.intervals : 0, m);
    /* The two methods differ by the nonlinear remainder, eps times the second derivative over
     * the first (O(1) here): 1e-7 per interval, and by the rounding of a difference of states
     * O(1) apart by eps: 1e-16 / 1e-7 per step, 100 steps an interval: 1e-7. 1e-5 per unit time
     * leaves a factor 50; both must also lie within each other's standard errors. */
    tu_check(ok && fabs(e[0] - lam) < 1e-5 && fabs(e[0] - lam) <= fmin(se[0], se2),
             "two trajectories: the largest exponent",
             "%s noise, graph %d: tangent %.10g +- %.3g, two trajectories %.10g +- %.3g",
             ds_noise_kind_name(kind), graph, e[0], se[0], lam, se2);
    ds_swarm_free(a);
    ds_swarm_free(b);
    ds_swarm_free(plain);
}

/* ---------------------------------------------------------------- 3. the rotating state */

/* The collapsed rotating state r_i = rho (cos w t, sin w t) of N agents, fixed delay tau: in the
 * co-rotating frame x = R(w t) xi, the tangent of one block is the autonomous DDE
 *     xi'' + 2 w J xi' - w^2 xi = P (xi' + w J xi) - A xi + c R(-w tau) xi(t - tau),
 * P = (alpha - beta w^2 rho^2) I - 2 beta w^2 rho^2 e_y e_y^T (J(v) at v = w rho e_y), A =
 * a (N - 1) / N; c = A for the centre of mass (sum_j x_j(t - tau) = (N - 1) X), c = -a / N for
 * each of the N - 1 relative modes (sum_{j != i} x_j = -x_i when sum_j x_j = 0). Its roots solve
 * det Delta(lambda) = 0 with Delta = (lambda^2 - w^2 + A) I + 2 w lambda J - P (lambda I + w J)
 * - c e^{-lambda tau} R(-w tau); R(w t) is orthogonal, so the exponents are their real parts. */
typedef struct {
    double w, rho, A, c, tau, alpha, beta;
} block;

static double complex det_delta(const block *b, double complex l, double complex *dd) {
    const double w = b->w, q = b->beta * w * w * b->rho * b->rho, p = b->alpha - q;
    const double ct = cos(w * b->tau), st = sin(w * b->tau);
    const double complex ex = b->c * cexp(-l * b->tau);
    /* P = diag(p, p - 2q); J = [[0, -1], [1, 0]]; R(-w tau) = [[ct, st], [-st, ct]]. */
    const double complex d11 = l * l - w * w + b->A - p * l - ex * ct;
    const double complex d12 = -2.0 * w * l + p * w - ex * st;
    const double complex d21 = 2.0 * w * l - (p - 2.0 * q) * w + ex * st;
    const double complex d22 = l * l - w * w + b->A - (p - 2.0 * q) * l - ex * ct;
    const double complex e1 = 2.0 * l - p + b->tau * ex * ct, e2 = -2.0 * w + b->tau * ex * st;
    const double complex e3 = 2.0 * w - b->tau * ex * st;
    const double complex e4 = 2.0 * l - (p - 2.0 * q) + b->tau * ex * ct;
    *dd = e1 * d22 + d11 * e4 - e2 * d21 - d12 * e3;
    return d11 * d22 - d12 * d21;
}

/* Distinct roots with Re > re_min found by Newton from a grid; returns their count (<= cap). */
static size_t block_roots(const block *b, double re_min, double complex *out, size_t cap) {
    size_t m = 0;
    for (int ix = 0; ix <= 24; ix++)
        for (int iy = -40; iy <= 40; iy++) {
            double complex z = (-2.0 + 0.125 * ix) + I * (0.2 * iy), d;
            for (int it = 0; it < 100; it++) {
                const double complex f = det_delta(b, z, &d), dz = f / d;
                z -= dz;
                if (!(cabs(dz) > 1e-14 * (1.0 + cabs(z))))
                    break;
            }
            if (!(creal(z) > re_min) || !(cabs(det_delta(b, z, &d)) < 1e-9 * (1.0 + cabs(d))))
                continue;
            size_t k = 0;
            while (k < m && cabs(out[k] - z) > 1e-7)
                k++;
            if (k == m && m < cap)
                out[m++] = z;
        }
    return m;
}

/* The argument principle: roots of det Delta inside the rectangle [x0, x1] x [-y, y]. */
static double roots_inside(const block *b, double x0, double x1, double y) {
    const double complex c[5] = {x0 - I * y, x1 - I * y, x1 + I * y, x0 + I * y, x0 - I * y};
    double complex acc = 0.0;
    const int M = 20000; /* per side, Simpson: the integrand is smooth at this distance */
    for (int s = 0; s < 4; s++)
        for (int k = 0; k <= M; k++) {
            const double complex z = c[s] + (c[s + 1] - c[s]) * ((double)k / M);
            double complex d;
            const double complex f = det_delta(b, z, &d);
            const double wgt = (k == 0 || k == M) ? 1.0 : (k % 2 ? 4.0 : 2.0);
            acc += wgt * d / f * (c[s + 1] - c[s]) / (3.0 * M);
        }
    return creal(acc / (2.0 * I * 3.141592653589793));
}

static double rot_w, rot_rho;
static void rot_history(void *ctx, size_t i, double t, double out[2]) {
    (void)ctx;
    (void)i;
    out[0] = rot_rho * cos(rot_w * t);
    out[1] = rot_rho * sin(rot_w * t);
}

static int cmp_desc(const void *x, const void *y) {
    const double a = *(const double *)x, b = *(const double *)y;
    return (a < b) - (a > b);
}

static void test_rotating_state(void) {
    const size_t N = 3, K = 11;
    const double a = 2.0, tau = 2.0, A = a * (double)(N - 1) / (double)N;
    /* w^2 = A (1 - cos w tau) (docs/model.md), the root near 1.63 by Newton; rho from the
     * imaginary part, beta w^2 rho^2 = alpha - A sin(w tau) / w. */
    double w = 1.6;
    for (int it = 0; it < 50; it++)
        w -= (w * w - A * (1.0 - cos(w * tau))) / (2.0 * w - A * tau * sin(w * tau));
    const double rho = sqrt((1.0 - A * sin(w * tau) / w) / (w * w));
    const block com = {w, rho, A, A, tau, 1.0, 1.0},
                rel = {w, rho, A, -a / (double)N, tau, 1.0, 1.0};
    double complex rc[64], rr[64];
    const size_t nc = block_roots(&com, -0.2, rc, 64), nr = block_roots(&rel, -0.2, rr, 64);
    /* Complete: the counts inside [-0.2, 0.5] x [-30, 30] (roots of a retarded DDE have real parts
     * going to -inf as |Im| grows, so none with Re > -0.2 lies beyond). */
    const double cc = roots_inside(&com, -0.2, 0.5, 30.0), cr = roots_inside(&rel, -0.2, 0.5, 30.0);
    tu_check(fabs(cc - (double)nc) < 1e-3 && fabs(cr - (double)nr) < 1e-3 && nc == 3,
             "rotating state: the roots with Re > -0.2 are all found",
             "COM %zu (count %.4f), relative %zu (count %.4f)", nc, cc, nr, cr);
    /* The centre of mass's three trivial roots: 0 (rotation) and +-i w (translations). */
    double triv = 0.0;
    for (size_t k = 0; k < nc; k++)
        triv = fmax(triv, fmin(cabs(rc[k]), fmin(cabs(rc[k] - I * w), cabs(rc[k] + I * w))));
    tu_check(triv < 1e-9, "rotating state: the trivial roots 0, +-i w", "%.3g", triv);
    /* Expected exponents: 0 three times, then each relative root N - 1 times, largest first. */
    double want[3 + 2 * 64];
    size_t nw = 0;
    for (size_t k = 0; k < 3; k++)
        want[nw++] = 0.0;
    for (size_t k = 0; k < nr; k++)
        for (size_t q = 0; q + 1 < N; q++)
            want[nw++] = creal(rr[k]);
    qsort(want, nw, sizeof *want, cmp_desc);
    /* Every root with Re > -0.2 is among the K (nw == K): the next exponent lies below -0.2, a
     * gap of 0.07 below the K-th, so the K columns' span converges. The run: on the state since
     * t = -inf (the history), K tangents. */
    rot_w = w;
    rot_rho = rho;
    double init[12];
    for (size_t i = 0; i < N; i++) {
        init[4 * i] = rho;
        init[4 * i + 1] = 0.0;
        init[4 * i + 2] = 0.0;
        init[4 * i + 3] = w * rho;
    }
    ds_params p = ds_params_default();
    p.n = N;
    p.a = a;
    p.delay.kind = DS_DELAY_FIXED;
    p.delay.mu = tau;
    p.delay.sigma = 0.0;
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = rot_history;
    const double t1 = 100.0, t2 = 400.0;
    ds_swarm *s = make(&p);
    double e[11], se[11];
    ds_stop_reason why;
    int ok = s && nw == K && start(s, K, 1.0) && ds_swarm_set_window(s, t1, t2) == DS_OK &&
             ds_swarm_integrate(s, t2, NULL, NULL, &why) == DS_OK &&
             ds_swarm_lyapunov(s, e, se, NULL) == DS_OK;
    if (tu_check(ok, "rotating state: run", "%zu roots", nw)) {
        /* Sums over groups of equal real part (within a group the QR columns share a rate only
         * on average): the first 3, then blocks of 4. The window's average differs from the
         * rate by the bounded oscillation of the complex pairs over t2 - t1, which the batch
         * means measure: 4 standard errors of the sum (independent errors add in quadrature),
         * plus Heun's O(dt^2) error, (w dt)^2 = 3e-4 relative. */
        size_t g0 = 0;
        for (size_t g = 0; g0 < K; g++) {
            const size_t g1 = g0 + (g == 0 ? 3 : 4);
            double got = 0.0, exp = 0.0, var = 0.0;
            for (size_t c = g0; c < g1 && c < K; c++) {
                got += e[c];
                exp += want[c];
                var += se[c] * se[c];
            }
            const double tol = 4.0 * sqrt(var) + 3e-4 * fabs(exp) + 1e-6;
            tu_check(fabs(got - exp) <= tol, "rotating state: exponents vs roots",
                     "columns %zu..%zu: %.6f against %.6f (tol %.3g)", g0, g1 - 1, got, exp, tol);
            g0 = g1;
        }
    }
    ds_swarm_free(s);
}

/* ---------------------------------------------------------------- 4. threads and refusals */

static int threads_run(int threads, ds_stencils st, double *e) {
    ds_params p = ds_params_default();
    p.n = 600; /* several chunks of rows (checked below) */
    p.a = 1.0;
    p.delay.mu = 0.3;
    p.delay.sigma = 0.2;
    p.threads = threads;
    p.stencils = st;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_swarm *s = make(&p);
    ds_stop_reason why;
    int ok = s && s->pairs.nchunks > 1 && (st != DS_STENCILS_REGENERATE || s->pairs.regen) &&
             s->pairs.nshort > 0 && start(s, 3, 0.1) && ds_swarm_set_window(s, 0.0, 1.0) == DS_OK &&
             ds_swarm_integrate(s, 1.0, NULL, NULL, &why) == DS_OK &&
             ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    ds_swarm_free(s);
    return ok;
}

static void test_threads(void) {
    double e1[3], e2[3], e3[3];
    int ok = threads_run(1, DS_STENCILS_STORED, e1) && threads_run(2, DS_STENCILS_STORED, e2);
    tu_check(ok && !memcmp(e1, e2, sizeof e1), "1 and 2 threads: the same bits",
             "%.17g %.17g / %.17g %.17g", e1[0], ok ? e2[0] : 0.0, e1[2], ok ? e2[2] : 0.0);
    /* Regenerated stencils keep the copies in double (pairs_float.h): the stored run's bits with
     * the double kernel; the float kernel's against them in test_float. */
    ds__lyap_allow_float(0);
    ok = threads_run(1, DS_STENCILS_STORED, e1) && threads_run(2, DS_STENCILS_REGENERATE, e3);
    ds__lyap_allow_float(1);
    tu_check(ok && !memcmp(e1, e3, sizeof e1), "regenerated stencils: the same bits",
             "%.17g / %.17g", e1[0], ok ? e3[0] : 0.0);
}

static void test_refusals(void) {
    struct {
        const char *name;
        ds_param_id field;
    } cases[] = {{"repulsion", DS_PARAM_REPULSION},
                 {"switching", DS_PARAM_SWITCH_RATE},
                 {"modulation", DS_PARAM_MODULATION},
                 {"signal speed", DS_PARAM_SIGNAL_SPEED}};
    for (int c = 0; c < 4; c++) {
        ds_params p = ds_params_default();
        p.n = 5;
        if (c == 0)
            p.repulsion = 0.1;
        else if (c == 1)
            p.switch_rate = 0.5;
        else if (c == 2) {
            p.modulation_eps = 0.1;
            p.modulation_omega = 1.0;
        } else
            p.signal_speed = 10.0;
        ds_swarm *s = make(&p);
        ds_lyapunov_params lp;
        ds_lyapunov_params_default(&lp);
        ds_param_id f = DS_PARAM_NONE;
        char msg[256] = "";
        ds_status st = s ? ds_swarm_lyapunov_start(s, &lp, &f, msg, sizeof msg) : DS_ERR_NOMEM;
        tu_check(st == DS_ERR_INVALID && f == cases[c].field && strstr(msg, "linearisation"),
                 "refused: not covered", "%s: status %d, field %d, '%s'", cases[c].name, st, f,
                 msg);
        ds_swarm_free(s);
    }
    ds_params p = ds_params_default();
    p.n = 5;
    ds_swarm *s = make(&p);
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    char msg[256];
    double e[1];
    int ok = s != NULL;
    lp.k = 0;
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_ERR_INVALID;
    lp.k = 21;
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_ERR_INVALID;
    lp.k = 20;
    lp.interval = 0.0;
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_ERR_INVALID;
    lp.interval = 1.0;
    lp.batches = 1;
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_ERR_INVALID;
    lp.batches = 10;
    ok &= s && ds_swarm_lyapunov(s, e, NULL, NULL) == DS_ERR_STATE;
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_OK;
    ok &= s && ds_swarm_lyapunov(s, e, NULL, NULL) == DS_ERR_STATE; /* no interval yet */
    ok &= s && ds_swarm_lyapunov_start(s, &lp, NULL, msg, sizeof msg) == DS_ERR_STATE;
    tu_check(ok, "refused: out of range, twice, nothing yet", " ");
    ds_swarm_free(s);
}

/* The copies' memory against the limit: N = 200, the limit just above the run's own estimate
 * (the copies, two rings of 200 x 4 L doubles each, about 5 MB, do not fit), then with room for
 * them (estimate + 64 MB: K = 4 fits). */
static void test_memory(void) {
    ds_params p = ds_params_default();
    p.n = 200;
    p.delay.sigma = 0.5;
    const size_t run = ds_params_memory_estimate(&p);
    p.max_memory = run + ((size_t)1 << 20);
    ds_swarm *s = make(&p);
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    lp.k = 4;
    char msg[256] = "";
    ds_param_id f = DS_PARAM_SIGMA;
    const ds_status st = s ? ds_swarm_lyapunov_start(s, &lp, &f, msg, sizeof msg) : DS_ERR_NOMEM;
    ds_swarm_free(s);
    p.max_memory = run + ((size_t)64 << 20);
    s = make(&p);
    const ds_status ok = s ? ds_swarm_lyapunov_start(s, &lp, NULL, NULL, 0) : DS_ERR_NOMEM;
    ds_swarm_free(s);
    tu_check(st == DS_ERR_TOO_BIG && f == DS_PARAM_NONE && strstr(msg, "4 tangent copies need") &&
                 ok == DS_OK,
             "refused: copies beyond the memory limit", "%s; with room: %s", msg, ds_strerror(ok));
}

/* ---------------------------------------------------------------- 5. fast paths */

/* K = 5 exponents of N = 9 agents, delays mu +- 0.05, noise kind nk, QR every 0.1, over [0, 1];
 * the pair counts of the run in nshort, nzero; paths_fonly: whether the copies' history was only
 * in float, paths_transforms: their orthonormalisations. */
static int paths_fonly;
static size_t paths_transforms;

static int paths_run(double mu, ds_noise_kind nk, double *e, size_t *nshort, size_t *nzero) {
    ds_params p = ds_params_default();
    p.n = 9;
    p.a = 1.0;
    p.delay.mu = mu;
    p.delay.sigma = 0.05;
    p.noise = 0.05;
    p.noise_kind = nk;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_swarm *s = make(&p);
    ds_stop_reason why;
    int ok = s && start(s, 5, 0.1);
    if (ok) /* mu > 0.5: a transform at every QR, so the float rings' transforms on every path */
        s->lyap->always = mu > 0.5;
    ok = ok && ds_swarm_set_window(s, 0.0, 1.0) == DS_OK &&
         ds_swarm_integrate(s, 1.0, NULL, NULL, &why) == DS_OK &&
         ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    *nshort = s ? s->pairs.nshort : 0;
    *nzero = s ? s->pairs.nzero : 0;
    paths_fonly = ok && s->lyap->fonly;
    paths_transforms = ok ? s->lyap->transforms : 0;
    ds_swarm_free(s);
    return ok;
}

/* The copies orthonormalised only where needed and the ring's Gram matrix by blocks against a QR
 * at every interval with the Gram matrix in one pass (lyapunov_qr.c): N = 9, K = 5, QR every 0.1
 * (10 steps, the ring's L about 80) over [0, 5]. The blocks' sums reorder the Gram matrix's, well
 * inside the bound below. Tolerance: each interval's log R_cc carries the Cholesky factor's
 * relative error, at most about 1e-16 / 1e-2 (the smallest pivot ratio kept) = 1e-14, and the
 * logs of an unorthonormalised stretch telescope, so an exponent (their sum over the window's
 * time, 5) moves by at most about 1e-14 per stretch; 2e-12 leaves a margin of 10 for up to 20
 * stretches. A wrong R_cum (each interval's log taken from R_cum without dividing by the last)
 * would move the rates by their own size, 1e-1. */
static int deferred_fonly; /* whether deferred_run's copies kept their history only in float */

/* N = 9 agents, a = 1, delays 0.6 +- 0.05: every pair long (m >= 16), unit initial speeds. */
static ds_params nine_long(void) {
    ds_params p = ds_params_default();
    p.n = 9;
    p.a = 1.0;
    p.delay.mu = 0.6;
    p.delay.sigma = 0.05;
    p.initial_velocity = DS_VELOCITY_UNIT;
    return p;
}

static int deferred_run(int always, double *e, size_t *transforms, size_t *intervals) {
    const ds_params p = nine_long();
    ds_swarm *s = make(&p);
    ds_stop_reason why;
    ds_lyapunov_info info;
    int ok = s && start(s, 5, 0.1);
    if (ok) /* the reference: a QR at every interval, the ring's Gram in one pass */
        s->lyap->always = s->lyap->full_gram = always;
    deferred_fonly = ok && s->lyap->fonly;
    ok = ok && ds_swarm_set_window(s, 0.0, 5.0) == DS_OK &&
         ds_swarm_integrate(s, 5.0, NULL, NULL, &why) == DS_OK &&
         ds_swarm_lyapunov(s, e, NULL, &info) == DS_OK;
    *transforms = ok ? s->lyap->transforms : 0;
    *intervals = ok ? info.intervals : 0;
    ds_swarm_free(s);
    return ok;
}

static void test_deferred(void) {
    double ed[5], ea[5], worst = 0.0;
    size_t td = 0, ta = 0, md = 0, ma = 0;
    ds__lyap_allow_float(0); /* the bound below is the double kernel's (test_float: float's) */
    int ok = deferred_run(0, ed, &td, &md) && deferred_run(1, ea, &ta, &ma);
    ds__lyap_allow_float(1);
    for (int c = 0; ok && c < 5; c++)
        worst = fmax(worst, fabs(ed[c] - ea[c]));
    tu_check(ok && worst < 2e-12 && md == 50 && ma == 50 && ta == 50 && td < ta,
             "QR only where needed: the exponents of a QR every interval",
             "worst %.3g, %zu / %zu orthonormalisations in %zu intervals", worst, td, ta, md);
}

/* The same with the copies' history only in float (no pair is short at mu = 0.6): both runs take
 * the float kernel's sums (the same ones: the steps are the same), so they differ only where
 * deferring changes the float rings, at an orthonormalisation: its results are rounded to float,
 * a perturbation of the just-orthonormalised frame by at most u = 2^-24 relative (the history is
 * part of the norm). To first order that moves the log-volume of the first i columns by at most
 * i u, so exponent i (the volumes' differences) by at most (2 i - 1) u per orthonormalisation of
 * either run over the window T = 5, plus the double bound above: (2 i - 1) u (t_d + t_a) / T +
 * 2e-12. A frame rounded wrongly (a value truncated to half precision, 1e-3) would leave it by a
 * factor of 1e4. */
static void test_deferred_float(void) {
    double ed[5], ea[5], worst = 0.0;
    size_t td = 0, ta = 0, md = 0, ma = 0;
    int ok = deferred_run(0, ed, &td, &md) && deferred_fonly && deferred_run(1, ea, &ta, &ma);
    for (int c = 0; ok && c < 5; c++)
        worst = fmax(worst, fabs(ed[c] - ea[c]) /
                                ((2.0 * c + 1.0) * 0x1p-24 * (double)(td + ta) / 5.0 + 2e-12));
    tu_check(ok && worst <= 1.0 && md == 50 && ma == 50 && ta == 50 && td < ta,
             "QR only where needed, the history only in float: the exponents of a QR every "
             "interval",
             "worst %.3g of the bound, %zu / %zu orthonormalisations in %zu intervals", worst, td,
             ta, md);
    printf("# deferred QR, the history only in float: worst %.3g of the bound\n", worst);
}

/* K = 1 along N = 2 free agents (a = 0) at rest: dv' = alpha dv, so the copy grows at
 * log(g) / dt, g = 1 + alpha dt + (alpha dt)^2 / 2 (Heun's step), 1.5 per time unit; with one
 * column the pivot ratio is 1, so only the bound on log R (50) orthonormalises: about every 33 time
 * units. The exponent over [20, 100] against log(g) / dt to 1e-9 (as in 1.), and against a QR at
 * every interval to 2e-12 (test_deferred's bound). */
static int growing_run(int always, double *e, size_t *transforms) {
    double init[8] = {0.0, 0.0, 0.0, 0.0, 1.0, -0.5, 0.0, 0.0};
    ds_params p = ds_params_default();
    p.n = 2;
    p.a = 0.0;
    p.alpha = 1.5;
    p.beta = 0.7;
    p.initial = init;
    p.delay.mu = 0.5;
    ds_swarm *s = make(&p);
    ds_stop_reason why;
    int ok = s && start(s, 1, 0.5);
    if (ok)
        s->lyap->always = always;
    ok = ok && ds_swarm_set_window(s, 20.0, 100.0) == DS_OK &&
         ds_swarm_integrate(s, 100.0, NULL, NULL, &why) == DS_OK &&
         ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    *transforms = ok ? s->lyap->transforms : 0;
    ds_swarm_free(s);
    return ok;
}

static void test_growing(void) {
    const double dt = 0.01, al = 1.5, g = 1.0 + al * dt + 0.5 * (al * dt) * (al * dt);
    double ed = 0.0, ea = 0.0;
    size_t td = 0, ta = 0;
    int ok = growing_run(0, &ed, &td) && growing_run(1, &ea, &ta);
    tu_check(ok && fabs(ed - log(g) / dt) < 1e-9 && fabs(ed - ea) < 2e-12 && td >= 2 && td <= 4 &&
                 ta == 200,
             "QR only where needed: a growing copy rescaled by the bound on log R",
             "%.17g / %.17g (log(g)/dt %.17g), %zu / %zu orthonormalisations", ed, ea, log(g) / dt,
             td, ta);
}

static void test_paths(void) {
    if (!ds__heun_available() || !ds__cpu_step_isa_supported(DS__ISA_AVX2)) {
        printf("# fast paths: not on this CPU, skipped\n");
        return;
    }
    const struct {
        double mu;
        ds_noise_kind nk;
        int zeros; /* whether the run has pairs of m = 0 */
    } cases[] = {{0.2, DS_NOISE_VELOCITY, 0},
                 {0.2, DS_NOISE_HEADING, 0},
                 {0.6, DS_NOISE_VELOCITY, 0},
                 {0.04, DS_NOISE_HEADING, 1}};
    const int w512 = ds__cpu_step_isa_supported(DS__ISA_AVX512);
    for (int c = 0; c < 4; c++) {
        double ef[5], ea[5], es[5], ep[5];
        size_t ns, nz, ns2, nz2;
        int ok = paths_run(cases[c].mu, cases[c].nk, ef, &ns, &nz); /* AVX-512F (or AVX2) */
        const int fonly = paths_fonly; /* mu = 0.6: the history only in float, transformed */
        ok &= fonly == (cases[c].mu > 0.5) && (!fonly || paths_transforms > 0);
        ok &= ds__swarm_force_step(DS__STEP_FUSED_AVX2); /* two agents per register */
        ok &= paths_run(cases[c].mu, cases[c].nk, ea, &ns2, &nz2);
        ok &= ds__swarm_force_step(DS__STEP_FUSED_SSE2); /* one agent per register */
        ok &= paths_run(cases[c].mu, cases[c].nk, es, &ns2, &nz2);
        ok &= ds__swarm_force_step(DS__STEP_TWO_PASS) && ds__cpu_force_isa(DS__ISA_SCALAR);
        ok &= paths_run(cases[c].mu, cases[c].nk, ep, &ns2, &nz2);
        ds__swarm_force_step(-1);
        ds__cpu_force_isa(-1);
        ok &= !memcmp(es, ep, sizeof es) && !memcmp(ea, ep, sizeof ea);
        /* mu = 0.2: short pairs (m < 16) but none of m = 0; 0.6: (almost) only long pairs */
        const int counts = cases[c].zeros ? nz > 0 : nz == 0 && (cases[c].mu > 0.5 || ns > 0);
        tu_check(ok && counts && !memcmp(ef, ep, sizeof ef), "fast paths: the portable paths' bits",
                 "mu %g (%s): %zu short, %zu of m = 0; %.17g / %.17g", cases[c].mu,
                 w512 ? "AVX-512F, AVX2, SSE2" : "AVX2, SSE2", ns, nz, ef[0], ok ? ep[0] : 0.0);
    }
}

/* Modified Gram-Schmidt (Cholesky's fallback) on copies whose history is only in float: N = 9,
 * K = 5, no pair short, 150 steps without a QR, then ds__lyap_mgs twice. Each axpy and scaling
 * rounds the history part (at most the whole norm) to float: at most 2 u (u = 2^-24) on a
 * column's squared norm or inner product per rounding, of which a column meets K + 1 in a pass
 * (K - 1 projections, its scaling, the next columns' products), so after the second pass (the
 * first left the frame orthonormal to that order, so its conditioning is 1) the test's own Gram
 * matrix (products of the float ring's values, exact in double) is within (2 K + 2) u of I and
 * the second pass's logs of R are within it of 0. A float ring left untouched by the projections
 * would leave the Gram O(1) from I. */
static void test_mgs_float(void) {
    const ds_params p = nine_long();
    ds_swarm *s = make(&p);
    int ok = s && start(s, 5, 100.0) && s->lyap->fonly && !s->lyap->hist;
    for (size_t q = 0; ok && q < 150; q++)
        ok = ds_swarm_step(s) == DS_OK;
    double l1[5], l2[5], worst = 0.0, lw = 0.0;
    if (ok) {
        struct ds__lyap *ly = s->lyap;
        ds__lyap_sync(s);
        ds__lyap_mgs(ly, l1);
        ds__lyap_mgs(ly, l2);
        const size_t n2 = 2 * ly->n, L = ly->L;
        for (size_t a = 0; a < 5; a++)
            for (size_t b = 0; b < 5; b++) {
                double now = 0.0, past = 0.0;
                for (size_t e = 0; e < n2; e++)
                    now += ly->r[a * n2 + e] * ly->r[b * n2 + e] +
                           ly->v[a * n2 + e] * ly->v[b * n2 + e];
                for (size_t q = 0; q < ly->n; q++)
                    for (size_t e = 0; e < 2 * L; e++)
                        past += (double)ly->fring[a * ly->fhlen + q * 4 * L + e] *
                                ly->fring[b * ly->fhlen + q * 4 * L + e];
                worst = fmax(worst, fabs(now + past / (double)L - (a == b ? 1.0 : 0.0)));
            }
        for (int c = 0; c < 5; c++)
            lw = fmax(lw, fabs(l2[c]));
    }
    const double bound = (2.0 * 5 + 2.0) * 0x1p-24;
    printf("# Gram-Schmidt in float: |G - I| %.3g, |log R| %.3g, bound %.3g\n", worst, lw, bound);
    tu_check(ok && worst <= bound && lw <= bound && fabs(l1[0]) > 1e-3,
             "Gram-Schmidt, the history only in float: an orthonormal frame",
             "|G - I| %.3g, |log R| of the second pass %.3g, bound %.3g; first pass log %.3g",
             worst, lw, bound, ok ? l1[0] : 0.0);
    ds_swarm_free(s);
}

/* ---------------------------------------------------------------- 6. the copies' lag */

/* K = 5 copies (a group of four on the four-copy kernel, on any path, and one alone) of N = 13
 * agents with heading noise and short pairs, QR every 0.37 (37 steps: neither a multiple of a
 * block nor of the lags) over [0, 2], the copies lagging by at most lag steps (0: the default);
 * sync_every > 0: ds__lyap_sync after every sync_every steps as well. The exponents and, after a
 * last sync, every copy's r, v and ring into state (len doubles, malloc'd). */
static int lag_run(size_t lag, size_t sync_every, int flt, double *e, double **state, size_t *len) {
    ds_params p = ds_params_default();
    p.n = 13;
    p.a = 1.0;
    p.delay.mu = flt == 2 ? 0.6 : 0.2; /* 2: no short pair, so the history only in float */
    p.delay.sigma = 0.1;
    p.noise = 0.05;
    p.noise_kind = DS_NOISE_HEADING;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_swarm *s = make(&p);
    ds__lyap_set_lag(lag);
    ds__lyap_allow_multi(2);
    ds__lyap_allow_float(flt > 0);
    int ok = s && start(s, 5, 0.37) && ds_swarm_set_window(s, 0.0, 2.0) == DS_OK;
    ds__lyap_set_lag(0);
    ds__lyap_allow_multi(1);
    ds__lyap_allow_float(1);
    ok = ok && s->lyap->groups == (flt ? 0u : 1u) && !s->lyap->fring == !flt &&
         s->lyap->fonly == (flt == 2) && !s->lyap->hist == (flt == 2) &&
         s->lyap->lag == (lag ? lag : DS__LYAP_LAG);
    for (size_t q = 0; ok && q < 200; q++) {
        ok = ds_swarm_step(s) == DS_OK;
        if (sync_every && (q + 1) % sync_every == 0)
            ds__lyap_sync(s);
    }
    ok = ok && ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    *state = NULL;
    if (ok) {
        ds__lyap_sync(s);
        const struct ds__lyap *ly = s->lyap;
        const size_t n2 = 2 * ly->n;
        *len = 5 * (2 * n2 + ly->hlen);
        ok = (*state = malloc(*len * sizeof **state)) != NULL && ly->pend == 0;
        if (ok) {
            memcpy(*state, ly->r, 5 * n2 * sizeof **state);
            memcpy(*state + 5 * n2, ly->v, 5 * n2 * sizeof **state);
            for (size_t x = 0; x < 5 * ly->hlen; x++) /* the float ring where it is the history */
                (*state)[10 * n2 + x] =
                    ly->hist ? ly->hist[x] : ly->fring[x / ly->hlen * ly->fhlen + x % ly->hlen];
        }
    }
    ds_swarm_free(s);
    return ok;
}

/* The lag only reorders independent work (each copy's operations keep their order), so every lag
 * and any extra syncs give the step-by-step run's bits (lag 1). A copy stepped twice, or not at
 * all, for a pending step would change them. */
static void test_lag(int flt) {
    const size_t lags[][2] = {{7, 0}, {0, 0}, {64, 5}, {3, 11}};
    double e1[5], *s1 = NULL;
    size_t len1 = 0;
    int ok = lag_run(1, 0, flt, e1, &s1, &len1);
    char what[120];
    snprintf(what, sizeof what, "the copies' lag (%s): the step-by-step run's bits",
             flt == 2 ? "history only in float"
             : flt    ? "float kernel"
                      : "four-copy and double kernels");
    for (int c = 0; c < 4; c++) {
        double e[5], *st = NULL;
        size_t len = 0;
        int same = ok && lag_run(lags[c][0], lags[c][1], flt, e, &st, &len) && len == len1 &&
                   !memcmp(e, e1, sizeof e) && !memcmp(st, s1, len * sizeof *st);
        tu_check(same, what, "lag %zu, a sync every %zu steps: %.17g against %.17g", lags[c][0],
                 lags[c][1], same ? e[0] : 0.0, ok ? e1[0] : 0.0);
        free(st);
    }
    free(s1);
}

/* ---------------------------------------------------------------- 7. the float kernel */

/* A run's K exponents with the copies' long pairs in float (flt 1: pairs_float.c, checked to
 * serve, the history only in float where no pair is short, *fonly; 2: the double rings kept) or
 * double (0), and the first-order bound eps on the perturbation of the tangent field (below). */
static int float_run(const ds_params *p, size_t k, int flt, double *e, double *eps, int *fonly) {
    ds__lyap_allow_float(flt);
    ds_swarm *s = make(p);
    ds_stop_reason why;
    int ok = s && start(s, k, 1.0);
    ds__lyap_allow_float(1);
    *fonly = ok && s->lyap->fonly && !s->lyap->hist;
    ok = ok && !s->lyap->fring == !flt && ds_swarm_set_window(s, 5.0, 30.0) == DS_OK &&
         ds_swarm_integrate(s, 30.0, NULL, NULL, &why) == DS_OK &&
         ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    double cd = 0.0;
    for (size_t q = 0; ok && q < (s->uniform ? 1 : s->n); q++)
        cd = fmax(cd, fabs(s->c_d[q]));
    if (ok)
        *eps = sqrt(2.0 * (double)s->n * (double)(s->n - 1)) * 1.25 * ds__pairs_float_bound() *
               0x1p-24 * cd * sqrt((double)s->pairs.L);
    ds_swarm_free(s);
    return ok;
}

/* The float kernel's exponents against the double kernel's, on the same run (the swarm's own
 * steps are the same; only the copies' long sums differ). Tolerance, derived to first order: the
 * float sums are exact sums of the terms each perturbed by at most gamma = c u relative
 * (pairs_float.h), so agent i's acceleration moves by at most |c_d| gamma A_i per coordinate,
 * A_i <= 1.25 sum_j |dr_j| at its window's nodes (1.25: the largest sum of the three weights'
 * magnitudes) <= 1.25 sqrt(N - 1) sqrt(sum_j |dr_j|^2) <= 1.25 sqrt(N - 1) sqrt(L) |delta|
 * (Cauchy-Schwarz; the slots weigh 1 / L in the copies' norm, so the squares of any one slot per
 * agent sum to at most L |delta|^2); over the 2 N coordinates, a perturbation of the tangent
 * field of norm at most eps = sqrt(2 N (N - 1)) 1.25 gamma |c_d| sqrt(L). The sum of the k largest
 * exponents is the k-volume's rate, the time average of the field's trace on the copies' frame,
 * which eps moves by at most k eps: so |d lambda_i| <= (2 i - 1) eps (i from 1). A window node
 * dropped or a wrong weight moves the exponents by their own size (1e-2 - 1), far outside
 * (test_pairs_float has the kernel's negative control). */
static void test_float(void) {
    ds_params p = ds_params_default();
    p.n = 20;
    p.delay.sigma = 0.5;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds_params q = ds_params_default(); /* short pairs, heading noise */
    q.n = 12;
    q.a = 1.0;
    q.delay.mu = 0.2;
    q.delay.sigma = 0.1;
    q.noise = 0.05;
    q.noise_kind = DS_NOISE_HEADING;
    q.initial_velocity = DS_VELOCITY_UNIT;
    const ds_params *cases[2] = {&p, &q};
    for (int c = 0; c < 2; c++) {
        double ef[4], ed[4], eb[4], eps = 0.0, worst = 0.0, wb = 0.0;
        int fo = 0, fb = 0, fd = 0;
        int ok = float_run(cases[c], 4, 1, ef, &eps, &fo) &&
                 float_run(cases[c], 4, 2, eb, &eps, &fb) &&
                 float_run(cases[c], 4, 0, ed, &eps, &fd);
        for (int i = 0; ok && i < 4; i++) {
            worst = fmax(worst, fabs(ef[i] - ed[i]) / ((2.0 * i + 1.0) * eps));
            wb = fmax(wb, fabs(eb[i] - ed[i]) / ((2.0 * i + 1.0) * eps));
        }
        /* case 0 has no short pair: its history only in float (1), both rings kept (2) */
        ok = ok && fo == !c && !fb && !fd && wb <= 1.0 && (c || memcmp(ef, eb, sizeof ef));
        double dfb = 0.0;
        for (int i = 0; ok && i < 4; i++)
            dfb = fmax(dfb, fabs(ef[i] - eb[i]));
        printf("# float kernel, both rings kept: worst |d lambda| %.3g of the bound; history only "
               "in float against both rings: %.3g\n",
               wb, dfb);
        tu_check(ok && worst <= 1.0 && memcmp(ef, ed, sizeof ef) != 0,
                 c ? "float kernel, short pairs and heading noise: the double kernel's exponents"
                   : "float kernel, N = 20, the paper's delays: the double kernel's exponents",
                 "worst %.3g of the bound (eps %.3g), lambda_1 %.17g / %.17g", worst, eps, ef[0],
                 ed[0]);
        printf("# float against double: worst |d lambda| %.3g of the bound, eps = %.3g\n", worst,
               eps);
    }
}

/* A streamed fold (ds__pairs_force_stream, N = 400: two chunks) whose copies started on one
 * thread, then run on two (ds_swarm_set_threads): the float kernel's scratch holds the buffers of
 * the start, so the threads are capped to them, and the exponents are those of a run on two
 * threads from the start, bit for bit (under the sanitizers, no write past the scratch). */
static int stream_run(int t0, double *e) {
    ds_params p = ds_params_default();
    p.n = 400;
    p.delay.mu = 0.5;
    p.delay.sigma = 0.2;
    p.threads = t0;
    p.initial_velocity = DS_VELOCITY_UNIT;
    ds__pairs_force_stream(1);
    ds_swarm *s = make(&p);
    ds__pairs_force_stream(0);
    ds_stop_reason why;
    int ok = s && s->pairs.stream && start(s, 2, 0.1) && s->lyap->fring &&
             ds_swarm_set_threads(s, 2) == DS_OK && ds_swarm_set_window(s, 0.0, 0.3) == DS_OK &&
             ds_swarm_integrate(s, 0.3, NULL, NULL, &why) == DS_OK &&
             ds_swarm_lyapunov(s, e, NULL, NULL) == DS_OK;
    ds_swarm_free(s);
    return ok;
}

static void test_stream_threads(void) {
    double e1[2], e2[2];
    int ok = stream_run(1, e1) && stream_run(2, e2);
    tu_check(ok && !memcmp(e1, e2, sizeof e1),
             "float kernel, streamed fold: threads raised after the start, the same bits",
             "%.17g / %.17g", e1[0], ok ? e2[0] : 0.0);
}

int main(void) {
    test_free_agents();
    test_two_trajectories(DS_NOISE_VELOCITY, 0);
    test_two_trajectories(DS_NOISE_HEADING, 0);
    test_two_trajectories(DS_NOISE_VELOCITY, 1);
    test_rotating_state();
    test_threads();
    test_refusals();
    test_memory();
    test_paths();
    test_deferred();
    test_deferred_float();
    test_mgs_float();
    test_growing();
    test_lag(0);
    test_lag(1);
    test_lag(2);
    test_float();
    test_stream_threads();
    return tu_finish();
}
