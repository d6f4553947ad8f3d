/*
 * test_wave_signal.c - the rotating wave with a finite signal speed (wave_signal.c, wave.c,
 * wave_linear.c; docs/analysis.md "A finite signal speed"), against oracles written here:
 *   - the delay of a link against the test's own fixed-point iteration (a contraction);
 *   - the exact Jacobian against central differences (reception-time and explicit models, with
 *     a graph and the current repulsion);
 *   - c -> infinity: the wave tends to the constant-delay wave as 1/c (halving 1/c halves the
 *     difference);
 *   - at sigma = 0 the collapsed wave's three scalar equations (omega, r and the common delay),
 *     solved here, along a continuation in a;
 *   - the characteristic matrix against the model itself: the lab-frame residual of the full
 *     model (its delays solved here from the perturbed trajectory) along
 *     r_i(t) = R(omega t)(rho_i + eps Re(e^{lambda t} w_i)), differentiated in eps: its derivative
 *     at t = 0 is Re (Delta(lambda) w)_i; the listed roots' vectors are in the kernel of this
 *     oracle matrix;
 *   - direct simulation with the simulator's own state-dependent delays: a run started on the
 *     wave plus eps along an eigenvector grows/decays at the root's rate and frequency, and a run
 *     started on the wave keeps its omega and spread, both within Heun's O(dt^2) as dt halves;
 *   - the refusals (an agent as fast as the signal, a signal beyond the range, the delayed
 *     repulsion).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"
#include "wave_fd.h"
#include "wave_find.h"
#include "wave_impl.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ds_params base(size_t n, double sigma, double c, int explicit_) {
    ds_params p = ds_params_default();
    p.n = n;
    p.a = 2;
    p.alpha = 1.5;
    p.beta = 0.7;
    p.delay.mu = 2;
    p.delay.sigma = sigma;
    p.delay_seed = 7;
    p.signal_speed = c;
    p.signal_explicit = explicit_;
    return p;
}

/* The wave of p from the collapsed start (0 on success). */
static int wave_of(const ds_params *p, ds_wave_system *sys, ds_wave *w, const char *name) {
    char msg[256] = "";
    ds_status st = ds_wave_system_from_params(p, sys, NULL, msg, sizeof msg);
    if (st == DS_OK)
        st = ds_wave_find(sys, DS_WAVE_START_COLLAPSED, NULL, NULL, w, msg, sizeof msg);
    if (!tu_check(st == DS_OK, name, "%s", msg)) {
        if (sys->weight)
            ds_wave_system_release(sys);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- the delay and the Jacobian */

/* The reception-time delay by plain fixed-point iteration t <- tau0 + |r_i - R(-omega t) r_j| / c:
 * a contraction of factor <= |omega r_j| / c, so 400 steps reach rounding for factors <= 0.9. */
static double fixed_point(double tau0, const double *ri, const double *rj, double omega, double c) {
    double t = tau0;
    for (int k = 0; k < 400; k++) {
        const double cs = cos(omega * t), sn = sin(omega * t);
        t = tau0 + hypot(ri[0] - (cs * rj[0] + sn * rj[1]), ri[1] - (-sn * rj[0] + cs * rj[1])) / c;
    }
    return t;
}

static void test_delay(uint64_t *rng) {
    double worst = 0;
    for (int k = 0; k < 200; k++) {
        const double rho[4] = {2 * tu_uniform(rng) - 1, 2 * tu_uniform(rng) - 1,
                               2 * tu_uniform(rng) - 1, 2 * tu_uniform(rng) - 1};
        const double T[4] = {0, 3 * tu_uniform(rng), 3 * tu_uniform(rng), 0}, W[4] = {0, 1, 1, 0};
        const double omega = 0.5 + tu_uniform(rng);
        const ds_wave_system sys = {
            .n = 2, .alpha = 1, .beta = 1, .weight = W, .tau = T, .signal_speed = 2.0};
        const double t = ds__wave_signal_solve(&sys, rho, omega, 0, 1);
        const double o = fixed_point(T[1], rho, rho + 2, omega, 2.0);
        /* both at rounding: a few eps of tau, amplified by 1 / (1 - factor) <= 4 */
        worst = fmax(worst, fabs(t - o) / (16 * DBL_EPSILON * (1 + o)));
    }
    tu_check(worst <= 1, "delay: Newton = fixed point", "%g of the bound", worst);
}

/* Central differences at h and h / 2 (test_wave.c's test_jacobian): the exact entry within twice
 * the Richardson estimate of the h / 2 difference's error plus the rounding bound. */
static void test_jacobian(uint64_t *rng) {
    for (int variant = 0; variant < 3; variant++) {
        const size_t n = 6;
        ds_params p = base(n, 0.4, 3.0, variant == 1);
        if (variant == 2) {
            p.graph = DS_GRAPH_ER;
            p.graph_p = 0.6;
            p.normalize = DS_NORMALIZE_DEGREE;
            p.repulsion = 0.8;
            p.repulsion_length = 0.4;
        }
        ds_wave_system sys;
        char msg[256] = "";
        ds_status st = ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
        tu_check(st == DS_OK, "jacobian: system", "variant %d: %s", variant, msg);
        double x[13], jac[12 * 13], worst = 0;
        for (size_t k = 0; k < 2 * n; k++)
            x[k] = 2 * tu_uniform(rng) - 1;
        x[2 * n] = 0.7 + tu_uniform(rng); /* |omega rho| <= 1.7 sqrt 2 < c = 3 */
        st = ds_wave_jacobian(&sys, x, x[2 * n], jac);
        if (st == DS_OK)
            worst = wave_fd_worst(&sys, x, n, jac);
        tu_check(st == DS_OK && worst <= 1, "jacobian: exact = central differences",
                 "variant %d: status %d, %g of the bound", variant, st, worst);
        ds_wave_system_release(&sys);
    }
}

/* ---------------------------------------------------------------- c -> infinity, sigma = 0 */

/* The wave's delays move by |d| / c = O(1/c), so omega(c) - omega(inf) = k / c + O(1/c^2): at
 * c = 1e3 and 2e3 the ratio of the differences is 2 within O(1/c) ~ 1e-3 (2.2 .. 1.8 leaves
 * margin; a missing or doubled distance term shows at order 1). */
static void test_large_c(void) {
    ds_params p = base(6, 0.15, INFINITY, 0);
    ds_wave_system sys;
    ds_wave w0;
    if (wave_of(&p, &sys, &w0, "large c: the constant-delay wave"))
        return;
    ds_wave_system_release(&sys);
    double dom[2], dsp[2];
    ds_status st = DS_OK;
    for (int k = 0; k < 2 && st == DS_OK; k++) {
        p.signal_speed = k ? 2e3 : 1e3;
        ds_wave w;
        ds_wave_system_from_params(&p, &sys, NULL, NULL, 0);
        ds__wave_alloc(&w, 6);
        memcpy(w.rho, w0.rho, 12 * sizeof *w.rho);
        w.omega = w0.omega;
        st = ds_wave_newton(&sys, NULL, &w, NULL, 0);
        dom[k] = fabs(w.omega - w0.omega);
        dsp[k] = fabs(w.mean_distance - w0.mean_distance);
        ds_wave_release(&w);
        ds_wave_system_release(&sys);
    }
    printf("# large c: omega differences %.3g %.3g, spread differences %.3g %.3g\n", dom[0], dom[1],
           dsp[0], dsp[1]);
    tu_check(st == DS_OK && dom[0] / dom[1] > 1.8 && dom[0] / dom[1] < 2.2 && dom[0] < 1e-2 &&
                 dsp[0] / dsp[1] > 1.8 && dsp[0] / dsp[1] < 2.2,
             "large c: the constant-delay wave to O(1/c)", "status %d, ratios %g %g", st,
             dom[0] / dom[1], dsp[0] / dsp[1]);
    ds_wave_release(&w0);
}

/* sigma = 0, all rho_i = (r, 0): every delay is the same tau, and with A = a (N - 1) / N
 *   omega^2 = A (1 - cos omega tau),  beta omega^2 r^2 = alpha - A sin(omega tau) / omega,
 *   tau = mu + 2 r |sin(omega tau / 2)| / c      (x = omega, r, tau). */
static void collapsed_eqs(const double *x, const double *q, double *f) {
    const double A = q[0], al = q[1], be = q[2], mu = q[3], c = q[4];
    f[0] = x[0] * x[0] - A * (1 - cos(x[0] * x[2]));
    f[1] = be * x[0] * x[0] * x[1] * x[1] - al + A * sin(x[0] * x[2]) / x[0];
    f[2] = x[2] - mu - 2 * x[1] * fabs(sin(x[0] * x[2] / 2)) / c;
}

/* Newton with a central-difference Jacobian (3 x 3, Cramer): another method than the library's. */
static void collapsed_solve(double *x, const double *q) {
    for (int it = 0; it < 50; it++) {
        double f[3], J[3][3];
        collapsed_eqs(x, q, f);
        for (int c = 0; c < 3; c++) {
            double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, fp[3], fm[3];
            const double h = 1e-6 * fmax(1, fabs(x[c]));
            xp[c] += h;
            xm[c] -= h;
            collapsed_eqs(xp, q, fp);
            collapsed_eqs(xm, q, fm);
            for (int r = 0; r < 3; r++)
                J[r][c] = (fp[r] - fm[r]) / (2 * h);
        }
        const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                           J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
        double dx[3];
        for (int c = 0; c < 3; c++) {
            double M[3][3];
            memcpy(M, J, sizeof M);
            for (int r = 0; r < 3; r++)
                M[r][c] = f[r];
            dx[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                     M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                     M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
                    det;
        }
        for (int c = 0; c < 3; c++)
            x[c] -= dx[c];
    }
}

/* The a-continuation at sigma = 0 with c = 4: every point solves the three scalar equations
 * (the test's Newton from the point; Newton's 1e-10 residual over an O(1) Jacobian: 1e-8). */
static void test_continue_collapsed(void) {
    const size_t n = 5;
    ds_params p = base(n, 0, 4.0, 0);
    p.a = 1;
    ds_wave_system sys;
    ds_wave w;
    if (wave_of(&p, &sys, &w, "continue: the collapsed wave"))
        return;
    ds_wave_cont_options o = ds_wave_cont_options_default();
    o.param = DS_WAVE_CONT_A;
    o.from = 1;
    o.to = 2;
    o.points = 8;
    ds_wave_cont_result r;
    char msg[256] = "";
    ds_status st = ds_wave_continue(&p, &w, &o, &r, msg, sizeof msg);
    tu_check(st == DS_OK && r.end == DS_WAVE_END_RANGE && r.npoints >= 4,
             "continue: reaches the end", "%s: end %s, %zu points", msg,
             st == DS_OK ? ds_wave_cont_end_name(r.end) : "-", st == DS_OK ? r.npoints : 0);
    double worst = 0, shift = 0;
    for (size_t k = 0; st == DS_OK && k < r.npoints; k++) {
        const double q[5] = {r.points[k].param * (double)(n - 1) / (double)n, p.alpha, p.beta,
                             p.delay.mu, p.signal_speed};
        const double r0 = r.points[k].radius;
        double x[3] = {r.points[k].omega, r0, p.delay.mu + 2 * r0 / p.signal_speed};
        collapsed_solve(x, q);
        worst = fmax(worst, fabs(x[0] - r.points[k].omega) + fabs(x[1] - r.points[k].radius));
        shift = fmax(shift, x[2] - p.delay.mu);
    }
    printf("# continue: the delay exceeds mu by up to %.4g\n", shift);
    tu_check(st == DS_OK && worst < 1e-8 && shift > 1e-3, "continue: the collapsed equations",
             "worst %g, delay shift %g", worst, shift);
    if (st == DS_OK)
        ds_wave_cont_result_release(&r);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* ---------------------------------------------------------------- the linearisation */

typedef struct {
    const ds_wave_system *sys;
    const ds_wave *w;
    double _Complex lambda;
    const double _Complex *v; /* 2n */
    double eps;
} perturbed;

/* r_i(t) = R(omega t)(rho_i + eps Re(e^{lambda t} v_i)) (centre 0) with r' and r'' (NULL:
 * skipped). */
static void traj(const perturbed *p, size_t i, double t, double r[2], double v[2], double a[2]) {
    const double om = p->w->omega, c = cos(om * t), s = sin(om * t);
    const double _Complex e = cexp(p->lambda * t);
    double y[2], dy[2], ddy[2];
    for (int k = 0; k < 2; k++) {
        y[k] = p->w->rho[2 * i + k] + p->eps * creal(e * p->v[2 * i + k]);
        dy[k] = p->eps * creal(p->lambda * e * p->v[2 * i + k]);
        ddy[k] = p->eps * creal(p->lambda * p->lambda * e * p->v[2 * i + k]);
    }
    r[0] = c * y[0] - s * y[1];
    r[1] = s * y[0] + c * y[1];
    if (v) { /* R (omega J y + y') */
        const double u[2] = {-om * y[1] + dy[0], om * y[0] + dy[1]};
        v[0] = c * u[0] - s * u[1];
        v[1] = s * u[0] + c * u[1];
    }
    if (a) { /* R (-omega^2 y + 2 omega J y' + y'') */
        const double u[2] = {-om * om * y[0] - 2 * om * dy[1] + ddy[0],
                             -om * om * y[1] + 2 * om * dy[0] + ddy[1]};
        a[0] = c * u[0] - s * u[1];
        a[1] = s * u[0] + c * u[1];
    }
}

/* The full model's residual r_i'' - (alpha - beta |r_i'|^2) r_i' - sum_j W_ij (r_j(-tau_ij) -
 * r_i) at t = 0 along the trajectory, tau_ij solved by fixed-point iteration on it. */
static void model_residual(const perturbed *p, double *res) {
    const ds_wave_system *s = p->sys;
    const size_t n = s->n;
    for (size_t i = 0; i < n; i++) {
        double ri[2], vi[2], ai[2];
        traj(p, i, 0, ri, vi, ai);
        const double g = s->alpha - s->beta * (vi[0] * vi[0] + vi[1] * vi[1]);
        res[2 * i] = ai[0] - g * vi[0];
        res[2 * i + 1] = ai[1] - g * vi[1];
        for (size_t j = 0; j < n; j++) {
            const double W = s->weight[i * n + j], t0 = s->tau[i * n + j];
            if (j == i || W == 0)
                continue;
            double rj[2], t = t0;
            traj(p, j, 0, rj, NULL, NULL);
            if (s->signal_explicit)
                t = t0 + hypot(ri[0] - rj[0], ri[1] - rj[1]) / s->signal_speed;
            else
                for (int k = 0; k < 400; k++) {
                    traj(p, j, -t, rj, NULL, NULL);
                    t = t0 + hypot(ri[0] - rj[0], ri[1] - rj[1]) / s->signal_speed;
                }
            traj(p, j, -t, rj, NULL, NULL);
            res[2 * i] -= W * (rj[0] - ri[0]);
            res[2 * i + 1] -= W * (rj[1] - ri[1]);
        }
    }
}

/* Column k of the oracle Delta(lambda) (2n entries into col) and its error bound (as
 * test_jacobian: Richardson between eps = h and h / 2, plus rounding); w = e_k gives the real
 * part, w = -i e_k the imaginary part. */
static double oracle_column(const ds_wave_system *sys, const ds_wave *w, double _Complex lambda,
                            size_t k, double _Complex *col) {
    const size_t m = 2 * sys->n;
    double _Complex *v = calloc(m, sizeof *v);
    double *rp = malloc(m * sizeof *rp), *rm = malloc(m * sizeof *rm),
           *d = malloc(2 * m * sizeof *d);
    double err = 0, h = 1e-4;
    for (int part = 0; part < 2; part++) {
        v[k] = part ? -I : 1;
        double gmax = 0;
        for (int q = 0; q < 2; q++) {
            const double hq = q ? h / 2 : h;
            perturbed pp = {sys, w, lambda, v, hq}, pm = {sys, w, lambda, v, -hq};
            model_residual(&pp, rp);
            model_residual(&pm, rm);
            for (size_t r = 0; r < m; r++) {
                d[q * m + r] = (rp[r] - rm[r]) / (2 * hq);
                gmax = fmax(gmax, fmax(fabs(rp[r]), fabs(rm[r])));
            }
        }
        for (size_t r = 0; r < m; r++) {
            col[r] = part ? col[r] + I * d[m + r] : d[m + r];
            err = fmax(err, 2 * fabs(d[r] - d[m + r]) / 3 + 4 * DBL_EPSILON * (1 + gmax) / h);
        }
    }
    free(v);
    free(rp);
    free(rm);
    free(d);
    return err;
}

/* Delta(lambda) of the library against the model's own linearisation at a few lambda, and the
 * listed roots' vectors in the kernel of the oracle matrix (|Delta_oracle v| within the oracle's
 * error bound times sum |v_k| = its error on a unit v, plus the root's 1e-13 (1 + |lambda|)
 * times |Delta'|, far below). */
static void test_linearisation(int explicit_) {
    const size_t n = 4, m = 8;
    ds_params p = base(n, 0.4, 3.0, explicit_);
    ds_wave_system sys;
    ds_wave w;
    if (wave_of(&p, &sys, &w, explicit_ ? "linearisation: explicit wave" : "linearisation: wave"))
        return;
    const double _Complex lams[3] = {0.3 + 0.8 * I, -0.5 + 1.7 * I, 0.1};
    double worst = 0;
    double _Complex D[64], col[8];
    for (int L = 0; L < 3; L++) {
        ds_wave_char_matrix(&sys, w.rho, w.omega, lams[L], D, NULL);
        for (size_t k = 0; k < m; k++) {
            const double err = oracle_column(&sys, &w, lams[L], k, col);
            for (size_t r = 0; r < m; r++)
                worst = fmax(worst, cabs(D[r * m + k] - col[r]) / err);
        }
    }
    tu_check(worst <= 1,
             explicit_ ? "linearisation: explicit Delta = the model's"
                       : "linearisation: Delta = the model's",
             "%g of the bound", worst);
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = 6;
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    double _Complex *vec = malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * m * sizeof *vec);
    char msg[256] = "";
    ds_status st =
        ds_wave_spectrum(&sys, w.rho, w.omega, &sp, res, vec, NULL, NULL, NULL, msg, sizeof msg);
    double kern = 0;
    int trivial = 0;
    for (size_t q = 0; q < res->count && st == DS_OK; q++) {
        const double _Complex *v = vec + q * m, z = res->root[q].lambda;
        trivial += res->root[q].kind != DS_WAVE_ROOT_NONTRIVIAL;
        double _Complex acc[8] = {0};
        double err = 0, vs = 0;
        for (size_t k = 0; k < m; k++) {
            err = fmax(err, oracle_column(&sys, &w, z, k, col));
            vs += cabs(v[k]);
            for (size_t r = 0; r < m; r++)
                acc[r] += col[r] * v[k];
        }
        for (size_t r = 0; r < m; r++)
            kern = fmax(kern, cabs(acc[r]) / (err * vs));
    }
    tu_check(st == DS_OK && res->count >= 6 && trivial >= 3 && kern <= 1,
             explicit_ ? "linearisation: explicit roots in the oracle's kernel"
                       : "linearisation: roots in the oracle's kernel",
             "status %d '%s', %zu roots (%d trivial), %g of the bound", st, msg,
             st == DS_OK ? res->count : 0, trivial, kern);
    free(res);
    free(vec);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* ---------------------------------------------------------------- direct simulation */

static void history_fn(void *ctx, size_t i, double t, double out[2]) {
    traj(ctx, i, t, out, NULL, NULL);
}

/* A swarm of p (its own signal-speed delays) from the trajectory pt at step dt; init holds 4n. */
static ds_swarm *started(ds_params p, const perturbed *pt, double dt, double *init) {
    for (size_t i = 0; i < p.n; i++)
        traj(pt, i, 0.0, init + 4 * i, init + 4 * i + 2, NULL);
    p.dt = dt;
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = history_fn;
    p.history_ctx = (void *)pt;
    ds_swarm *s = NULL;
    return ds_swarm_create(&p, &s) == DS_OK ? s : NULL;
}

/* The rate by Prony on z(t) = R(-omega t)((r_0 - r_1)(t) - (r_0 - r_1)_wave(t)) sampled every 0.05
 * on [1, t_end] (test_wave_spectrum.c's measured_rate), the wave's part from a run started on the
 * unperturbed wave at the same dt (its own O(dt^2) drift cancels; agents 0 and 1 apart on the
 * wave, unlike a collapsed one). */
static double _Complex measured_rate(ds_params p, const perturbed *pt, double dt) {
    const ds_wave *w = pt->w;
    const size_t n = p.n, every = (size_t)lround(0.05 / dt);
    size_t ns = 0;
    double *init = malloc(4 * n * sizeof *init), *pos = malloc(2 * n * sizeof *pos);
    double *ref = malloc(2 * n * sizeof *ref);
    double(*z)[2] = malloc(400 * sizeof *z);
    perturbed flat = *pt;
    flat.eps = 0;
    ds_swarm *s = started(p, pt, dt, init), *s0 = started(p, &flat, dt, init);
    double _Complex lam = NAN;
    if (s && s0) {
        const double t_end =
            creal(pt->lambda) > 0.0 ? fmin(12.0, 1.0 + log(100.0) / creal(pt->lambda)) : 12.0;
        for (size_t k = 1; k <= (size_t)lround(t_end / dt) && ns < 400; k++) {
            if (ds_swarm_step(s) != DS_OK || ds_swarm_step(s0) != DS_OK)
                break;
            if (k % every || (double)k * dt < 1.0 - 1e-9)
                continue;
            const double t = (double)k * dt, c = cos(w->omega * t), sn = sin(w->omega * t);
            ds_swarm_positions(s, pos);
            ds_swarm_positions(s0, ref);
            const double d0 = pos[0] - pos[2] - (ref[0] - ref[2]);
            const double d1 = pos[1] - pos[3] - (ref[1] - ref[3]);
            z[ns][0] = c * d0 + sn * d1;
            z[ns][1] = -sn * d0 + c * d1;
            ns++;
        }
        double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
        for (size_t k = 0; k + 2 < ns; k++)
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
        const double _Complex sr = csqrt(pp * pp + 4.0 * qq + 0.0 * I), s1 = 0.5 * (pp + sr);
        lam = clog(s1) / 0.05;
        if (cimag(lam) < 0.0)
            lam = conj(lam);
    }
    ds_swarm_free(s);
    ds_swarm_free(s0);
    free(init);
    free(pos);
    free(ref);
    free(z);
    return lam;
}

/* The root nearest z of the same wave with its delays frozen (a constant-delay system with the
 * wave's tau_ij, no signal terms: the same wave, another linearisation). */
static double frozen_distance(const ds_wave_system *sys, const ds_wave *w, double _Complex z) {
    const size_t n = sys->n;
    double *T = calloc(n * n, sizeof *T), best = INFINITY;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            T[i * n + j] = i == j ? 0 : ds__wave_signal_solve(sys, w->rho, w->omega, i, j);
    ds_wave_system fz = *sys;
    fz.tau = T;
    fz.signal_speed = 0;
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = 10;
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    if (ds_wave_spectrum(&fz, w->rho, w->omega, &sp, res, NULL, NULL, NULL, NULL, NULL, 0) == DS_OK)
        for (size_t k = 0; k < res->count; k++)
            best = fmin(best, cabs(res->root[k].lambda - z));
    free(res);
    free(T);
    return best;
}

/* N = 3, c = 3: the rightmost non-trivial root with Im > 0.3 whose mode moves agents 0 and 1
 * apart, eps = 1e-4. The measured error is C dt^2 + b, b the O(eps) nonlinear floor (about 4e-6
 * here: the error stops shrinking below dt = 0.0025 and the floor grows tenfold at eps = 1e-3; a
 * smaller eps meets the simulator's delay-iteration tolerance, 2^-33 steps, relative to eps).
 * With b <= e2 / 2 the ratio e1 / e2 = (4 e2 - 3 b) / e2 lies in [2.5, 4] (5: the next order);
 * the error at 0.005 must be below a tenth of the distance to the frozen-delay root (the
 * linearisation without the signal's terms), so dropping or mis-signing them fails. */
static void test_simulation_rate(void) {
    const size_t n = 3, m = 6;
    ds_params p = base(n, 0.4, 3.0, 0);
    ds_wave_system sys;
    ds_wave w;
    if (wave_of(&p, &sys, &w, "simulation: the wave"))
        return;
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = 10;
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    double _Complex *vec = malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * m * sizeof *vec);
    char msg[256] = "";
    ds_status st =
        ds_wave_spectrum(&sys, w.rho, w.omega, &sp, res, vec, NULL, NULL, NULL, msg, sizeof msg);
    size_t pick = res->count;
    for (size_t k = 0; k < res->count && pick == res->count && st == DS_OK; k++) {
        const double _Complex *v = vec + k * m;
        if (res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL && cimag(res->root[k].lambda) > 0.3 &&
            cabs(v[0] - v[2]) + cabs(v[1] - v[3]) > 0.1)
            pick = k;
    }
    if (tu_check(st == DS_OK && pick < res->count && w.center[0] == 0 && w.center[1] == 0,
                 "simulation: a separating complex mode", "status %d '%s'", st, msg)) {
        perturbed pt = {&sys, &w, res->root[pick].lambda, vec + pick * m, 1e-4};
        const double _Complex l1 = measured_rate(p, &pt, 0.01), l2 = measured_rate(p, &pt, 0.005);
        const double e1 = cabs(l1 - pt.lambda), e2 = cabs(l2 - pt.lambda);
        printf("# root %.8f%+.8fi; measured dt 0.01: error %.3g, dt 0.005: error %.3g, ratio "
               "%.3f\n",
               creal(pt.lambda), cimag(pt.lambda), e1, e2, e1 / e2);
        const double fd = frozen_distance(&sys, &w, pt.lambda);
        printf("# the frozen-delay linearisation's nearest root lies %.3g away\n", fd);
        tu_check(e2 < 0.1 * fd && e1 / e2 > 2.5 && e1 / e2 < 5.0, "simulation: rate and frequency",
                 "errors %.3g, %.3g (frozen root %.3g away)", e1, e2, fd);
    }
    free(res);
    free(vec);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

static void wave_history(void *ctx, size_t i, double t, double out[2]) {
    const ds_wave *w = ctx;
    const double c = cos(w->omega * t), s = sin(w->omega * t);
    out[0] = w->center[0] + c * w->rho[2 * i] - s * w->rho[2 * i + 1];
    out[1] = w->center[1] + s * w->rho[2 * i] + c * w->rho[2 * i + 1];
}

/* A run started on a stable finite-c wave (N = 6, c = 3) to t = 40 keeps rotating with the wave's
 * omega and spread (the state start's fit, exact on a wave): the errors within 1e-3 and O(dt^2)
 * (ratio in [3, 5] as dt halves). */
static void test_simulation_wave(void) {
    const size_t n = 6;
    ds_params p = base(n, 0.15, 3.0, 0);
    ds_wave_system sys;
    ds_wave w;
    if (wave_of(&p, &sys, &w, "simulation: the wave of N = 6"))
        return;
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    ds_status st =
        ds_wave_spectrum(&sys, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, NULL, 0);
    tu_check(st == DS_OK && res->unstable == 0, "simulation: the wave is stable",
             "status %d, %d unstable", st, st == DS_OK ? res->unstable : -1);
    free(res);
    double eo[2], es[2], *init = malloc(4 * n * sizeof *init), v[12], state[24];
    for (int k = 0; k < 2 && st == DS_OK; k++) {
        p.dt = k ? 0.01 : 0.02;
        for (size_t i = 0; i < n; i++) {
            wave_history(&w, i, 0, init + 4 * i);
            init[4 * i + 2] = -w.omega * w.rho[2 * i + 1];
            init[4 * i + 3] = w.omega * w.rho[2 * i];
        }
        p.initial = init;
        p.history = DS_HISTORY_CALLBACK;
        p.history_fn = wave_history;
        p.history_ctx = &w;
        ds_swarm *s = NULL;
        st = ds_swarm_create(&p, &s);
        if (st == DS_OK)
            st = ds_swarm_integrate(s, 40, NULL, NULL, NULL);
        if (st == DS_OK) {
            double pos[12];
            ds_swarm_positions(s, pos);
            ds_swarm_velocities(s, v);
            for (size_t i = 0; i < n; i++) {
                state[4 * i] = pos[2 * i];
                state[4 * i + 1] = pos[2 * i + 1];
                state[4 * i + 2] = v[2 * i];
                state[4 * i + 3] = v[2 * i + 1];
            }
            ds_wave fit;
            st = ds_wave_start_make(&sys, DS_WAVE_START_STATE, state, &fit, NULL, 0);
            eo[k] = fabs(fit.omega - w.omega);
            es[k] = fabs(fit.mean_distance - w.mean_distance);
            ds_wave_release(&fit);
        }
        ds_swarm_free(s);
    }
    if (st == DS_OK)
        printf("# run on the wave: omega errors %.3g %.3g, spread errors %.3g %.3g\n", eo[0], eo[1],
               es[0], es[1]);
    tu_check(st == DS_OK && eo[1] < 1e-3 * w.omega && es[1] < 1e-3 * w.mean_distance &&
                 eo[0] / eo[1] > 3 && eo[0] / eo[1] < 5 && es[0] / es[1] > 3 && es[0] / es[1] < 5,
             "simulation: a run keeps the wave's omega and spread to O(dt^2)", "status %d", st);
    free(init);
    ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

/* ---------------------------------------------------------------- refusals */

static void test_refusals(void) {
    ds_params p = base(5, 0.3, 3.0, 0);
    ds_wave_system sys;
    ds_wave w;
    char msg[256] = "";
    ds_param_id field = DS_PARAM_NONE;
    ds_status st = ds_wave_system_from_params(&p, &sys, &field, msg, sizeof msg);
    tu_check(st == DS_OK, "refusals: a finite signal speed is taken", "%s", msg);
    if (st != DS_OK)
        return;
    st = ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg);
    double speed = 0;
    for (size_t i = 0; st == DS_OK && i < 5; i++)
        speed = fmax(speed, fabs(w.omega) * hypot(w.rho[2 * i], w.rho[2 * i + 1]));
    ds_wave_system slow = sys;
    slow.signal_speed = 0.9 * speed; /* slower than the fastest agent */
    double g[10];
    msg[0] = '\0';
    ds_status s1 = ds_wave_equations(&slow, w.rho, w.omega, g);
    ds_status s2 = ds_wave_newton(&slow, NULL, &w, msg, sizeof msg);
    tu_check(st == DS_OK && s1 == DS_ERR_RANGE && s2 == DS_ERR_RANGE && strstr(msg, "signal"),
             "refusals: an agent as fast as the signal", "%d %d '%s'", s1, s2, msg);
    ds_wave_system narrow = sys;
    narrow.signal_range = 0.5 * w.mean_distance; /* the wave's signals travel farther */
    ds_wave w2;
    msg[0] = '\0';
    s1 = ds_wave_find(&narrow, DS_WAVE_START_COLLAPSED, NULL, NULL, &w2, msg, sizeof msg);
    tu_check(s1 == DS_ERR_RANGE && strstr(msg, "signal range"),
             "refusals: a signal beyond the range", "%d '%s'", s1, msg);
    ds_wave_release(&w2);
    ds_wave_system del = sys;
    del.repulsion = 0.5;
    del.repulsion_length = 0.5;
    del.repulsion_delayed = 1;
    s1 = ds_wave_equations(&del, w.rho, w.omega, g);
    p.repulsion = 0.5;
    p.repulsion_delayed = 1;
    ds_wave_system other;
    s2 = ds_wave_system_from_params(&p, &other, &field, msg, sizeof msg);
    tu_check(s1 == DS_ERR_INVALID && s2 == DS_ERR_INVALID, "refusals: the delayed repulsion",
             "%d %d", s1, s2);
    if (st == DS_OK)
        ds_wave_release(&w);
    ds_wave_system_release(&sys);
}

int main(void) {
    uint64_t seed = tu_seed();
    test_delay(&seed);
    test_jacobian(&seed);
    test_large_c();
    test_continue_collapsed();
    test_linearisation(0);
    test_linearisation(1);
    test_simulation_rate();
    test_simulation_wave();
    test_refusals();
    return tu_finish();
}
