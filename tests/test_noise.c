/*
 * test_noise.c - the noise of the stochastic Heun step (docs/model.md, "Noise"; src/model/noise.c,
 * the predictor and corrector in src/model/swarm.c).
 *
 *  1. the generator ds__noise_normal2: mean, variance, Kolmogorov-Smirnov against Phi for both
 *     components and the Box-Muller radius against its exponential law, correlations between
 *     components, neighbouring steps, neighbouring agents and seeds; a pure function of its
 *     counters (high words included);
 *  2. D = 0 is the deterministic run bit for bit (whatever the kind and seed), D > 0 is not; the
 *     step uses sqrt(2 D dt) z with z = ds__noise_normal2(noise_seed, i, k) (a few steps against
 *     the test's own Heun, both kinds); agent i's path does not depend on N;
 *  3. strong order 1, velocity and heading noise, free agents and a coupled swarm with
 *     distributed delays, against the test's own Strang-splitting solution at a fine step driven
 *     by the test's own Brownian path (the coarse increments are sums of the fine ones);
 *  4. the stationary law of free agents with velocity noise, p(v) ~ exp((alpha |v|^2 / 2 -
 *     beta |v|^4 / 4) / D): closed form at alpha = 0, quadrature at alpha = beta = 1;
 *  5. heading noise: E cos(theta(t) - theta(0)) = exp(-D t), and the speed's O(dt) bias;
 *  6. the same bits for 1 and 2 threads, and across a checkpoint and restart.
 * Every statistical tolerance is derived from the sample size in a comment; seeds are fixed.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.141592653589793, TWO_PI = 6.283185307179586;

static ds_swarm *make(const ds_params *p) {
    ds_swarm *s = NULL;
    char msg[256];
    if (ds_params_check(p, msg, sizeof msg) != DS_OK) {
        printf("# params refused: %s\n", msg);
        return NULL;
    }
    if (ds_swarm_create(p, &s) != DS_OK)
        return NULL;
    return s;
}

/* k steps; 0 on an error or divergence. */
static int steps(ds_swarm *s, uint64_t k) {
    for (uint64_t q = 0; q < k; q++)
        if (ds_swarm_step(s) != DS_OK)
            return 0;
    return ds_swarm_stop_reason(s) != DS_STOP_DIVERGED;
}

/* Positions then velocities of a run of p over k steps into out (4 n doubles); 0 on failure. */
static int final_state(const ds_params *p, uint64_t k, double *out) {
    ds_swarm *s = make(p);
    int ok = s && steps(s, k);
    if (ok) {
        ds_swarm_positions(s, out);
        ds_swarm_velocities(s, out + 2 * p->n);
    }
    ds_swarm_free(s);
    return ok;
}

static double maxdiff(const double *a, const double *b, size_t n) {
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* ---------------------------------------------------------------- statistics helpers */

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double phi_cdf(double x) {
    return 0.5 * erfc(-x / sqrt(2.0));
}
static double exp2_cdf(double x) {
    return x <= 0.0 ? 0.0 : -expm1(-0.5 * x);
} /* chi^2_2 */

/* The Kolmogorov-Smirnov statistic sup |F_n - F| of x[0..n-1] (sorted in place). */
static double ks_stat(double *x, size_t n, double (*cdf)(double)) {
    qsort(x, n, sizeof *x, cmp_double);
    double d = 0.0;
    for (size_t i = 0; i < n; i++) {
        double f = cdf(x[i]);
        d = fmax(d, fmax(f - (double)i / (double)n, (double)(i + 1) / (double)n - f));
    }
    return d;
}

/* Sample correlation of x and y (n each). */
static double corr(const double *x, const double *y, size_t n) {
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (size_t i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / sqrt(sxx * syy);
}

/* Mean, variance (n - 1) and fourth central moment of x[0..n-1]. */
static void moments(const double *x, size_t n, double *mean, double *var, double *m4) {
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    double s2 = 0.0, s4 = 0.0;
    for (size_t i = 0; i < n; i++) {
        double d = (x[i] - m) * (x[i] - m);
        s2 += d;
        s4 += d * d;
    }
    *mean = m;
    *var = s2 / (double)(n - 1);
    if (m4)
        *m4 = s4 / (double)n;
}

/* ---------------------------------------------------------------- 1. the generator */

/* n = 1000 agents x 1000 steps. Tolerances, all from n:
 *  - mean of N(0,1): standard error 1/sqrt(n); 5 standard errors (two-sided p = 6e-7);
 *  - variance: the sample variance of n normals has standard error sqrt(2/n); 5 of them;
 *  - Kolmogorov-Smirnov: the critical value at alpha = 0.01 of the Kolmogorov distribution is
 *    1.6276 / sqrt(n) (asymptotic, accurate to < 1% at n = 1e6); 1.63 / sqrt(n);
 *  - correlations: the sample correlation of independent pairs has standard error 1/sqrt(m)
 *    (m pairs); 5 of them. */
static void test_generator(void) {
    enum { NA = 1000, NK = 1000 };
    const size_t n = (size_t)NA * NK;
    const uint64_t seed = 1;
    double *z0 = malloc(n * sizeof *z0), *z1 = malloc(n * sizeof *z1);
    double *r2 = malloc(n * sizeof *r2), *o0 = malloc(n * sizeof *o0);
    if (!z0 || !z1 || !r2 || !o0) {
        tu_check(0, "generator: memory", "malloc failed");
        free(z0), free(z1), free(r2), free(o0);
        return;
    }
    for (size_t i = 0; i < NA; i++)
        for (size_t k = 0; k < NK; k++) {
            double z[2], w[2];
            ds__noise_normal2(seed, i, k, z);
            ds__noise_normal2(seed + 1, i, k, w);
            z0[i * NK + k] = z[0];
            z1[i * NK + k] = z[1];
            r2[i * NK + k] = z[0] * z[0] + z[1] * z[1];
            o0[i * NK + k] = w[0];
        }
    const double sn = sqrt((double)n);
    double m0, v0, m1, v1;
    moments(z0, n, &m0, &v0, NULL);
    moments(z1, n, &m1, &v1, NULL);
    printf("# generator, n = %zu: means %.2e %.2e, variances %.6f %.6f\n", n, m0, m1, v0, v1);
    tu_check(fabs(m0) < 5.0 / sn && fabs(m1) < 5.0 / sn, "generator: means 0 within 5/sqrt(n)",
             "%g %g (tolerance %g)", m0, m1, 5.0 / sn);
    tu_check(fabs(v0 - 1.0) < 5.0 * sqrt(2.0 / (double)n) &&
                 fabs(v1 - 1.0) < 5.0 * sqrt(2.0 / (double)n),
             "generator: variances 1 within 5 sqrt(2/n)", "%g %g (tolerance %g)", v0, v1,
             5.0 * sqrt(2.0 / (double)n));

    /* Correlations (before the KS test sorts the arrays): components; step k with k + 1 of the
     * same agent; agent i with i + 1 at the same step; seed 1 with seed 2. */
    const double c01 = corr(z0, z1, n);
    const double cstep = corr(z0, z0 + 1, n - 1); /* crosses an agent boundary once per NK */
    const double cagent = corr(z1, z1 + NK, n - NK);
    const double cseed = corr(z0, o0, n);
    const double ctol = 5.0 / sqrt((double)(n - NK));
    printf("# generator: corr(z0, z1) %.2e, steps %.2e, agents %.2e, seeds %.2e (tolerance %.2e)\n",
           c01, cstep, cagent, cseed, ctol);
    tu_check(fabs(c01) < ctol && fabs(cstep) < ctol && fabs(cagent) < ctol && fabs(cseed) < ctol,
             "generator: components, neighbouring steps and agents, seeds uncorrelated",
             "%g %g %g %g (tolerance %g)", c01, cstep, cagent, cseed, ctol);

    const double ks0 = ks_stat(z0, n, phi_cdf), ks1 = ks_stat(z1, n, phi_cdf);
    const double ksr = ks_stat(r2, n, exp2_cdf), kcrit = 1.63 / sn;
    printf(
        "# generator: KS statistics %.2e %.2e (z), %.2e (z0^2 + z1^2 ~ chi^2_2), critical %.2e\n",
        ks0, ks1, ksr, kcrit);
    tu_check(ks0 < kcrit && ks1 < kcrit, "generator: both components pass KS against Phi (1%)",
             "D = %g %g, critical %g", ks0, ks1, kcrit);
    tu_check(ksr < kcrit, "generator: z0^2 + z1^2 passes KS against chi^2 with 2 dof (1%)",
             "D = %g, critical %g", ksr, kcrit);
    free(z0), free(z1), free(r2), free(o0);

    /* A pure function of (seed, agent, step): the same bits twice, and every counter word
     * matters (agent and step above 2^32, the seed). */
    double a[2], b[2], c[2], d[2], e[2];
    ds__noise_normal2(42, 7, 123456789, a);
    ds__noise_normal2(42, 7, 123456789, b);
    ds__noise_normal2(42, 7 + ((size_t)1 << 32), 123456789, c);
    ds__noise_normal2(42, 7, 123456789 + ((uint64_t)1 << 32), d);
    ds__noise_normal2(43, 7, 123456789, e);
    tu_check(memcmp(a, b, sizeof a) == 0 && a[0] != c[0] && a[0] != d[0] && a[0] != e[0] &&
                 c[0] != d[0] && isfinite(a[0] + a[1]),
             "generator: pure function of (seed, agent, step), high words included",
             "%.17g %.17g %.17g %.17g %.17g", a[0], b[0], c[0], d[0], e[0]);
}

/* ---------------------------------------------------------------- 2. D = 0, the increments */

/* D = 0 allocates no increments and takes the deterministic path: the bits of the run without
 * noise, whatever the kind and seed; D > 0 changes them. */
static void test_zero_noise(void) {
    ds_params p = ds_params_default();
    p.delay.sigma = 0.3;
    const uint64_t k = 500;
    double a[200], b[200], c[200], d[200];
    int ok = final_state(&p, k, a);
    ds_params q = p;
    q.noise_kind = DS_NOISE_HEADING;
    q.noise_seed = 7;
    ok &= final_state(&q, k, b);
    q.noise_kind = DS_NOISE_VELOCITY;
    ok &= final_state(&q, k, c);
    tu_check(ok && memcmp(a, b, sizeof a) == 0 && memcmp(a, c, sizeof a) == 0,
             "D = 0 (heading or velocity, seed 7) gives the deterministic run's bits",
             "max difference %g %g", maxdiff(a, b, 200), maxdiff(a, c, 200));
    q.noise = 0.01;
    ok = final_state(&q, k, c);
    q.noise_kind = DS_NOISE_HEADING;
    ok &= final_state(&q, k, d);
    /* sqrt(2 D) sqrt(t) = 0.32 at t = 5: the noise moves every agent by far more than rounding. */
    printf("# D = 0.01 against D = 0 after %d steps: max difference %.3g (velocity), %.3g "
           "(heading)\n",
           (int)k, maxdiff(a, c, 200), maxdiff(a, d, 200));
    tu_check(ok && maxdiff(a, c, 200) > 1e-3 && maxdiff(a, d, 200) > 1e-3,
             "D = 0.01 changes the run (velocity and heading noise)", "max difference %g %g",
             maxdiff(a, c, 200), maxdiff(a, d, 200));
}

/* The test's own Heun step of free agents (a = 0) with the generator's increments: sqrt(2 D dt) z,
 * z = ds__noise_normal2(seed, i, k), component 0 on x (or the heading's angle), 1 on y. */
static void own_free_heun(const ds_params *p, size_t n, uint64_t k, double *r, double *v) {
    const double dt = p->dt, g = sqrt(2.0 * p->noise) * sqrt(dt);
    for (size_t i = 0; i < n; i++) {
        double z[2];
        ds__noise_normal2(p->noise_seed, i, k, z);
        double x = r[2 * i], y = r[2 * i + 1], vx = v[2 * i], vy = v[2 * i + 1];
        double pr = p->alpha - p->beta * (vx * vx + vy * vy);
        double ax = pr * vx, ay = pr * vy;
        double wx = vx + dt * ax, wy = vy + dt * ay;
        if (p->noise_kind == DS_NOISE_VELOCITY) {
            wx += g * z[0];
            wy += g * z[1];
        }
        double pw = p->alpha - p->beta * (wx * wx + wy * wy);
        double nvx = vx + 0.5 * dt * (ax + pw * wx), nvy = vy + 0.5 * dt * (ay + pw * wy);
        if (p->noise_kind == DS_NOISE_VELOCITY) {
            nvx += g * z[0];
            nvy += g * z[1];
        } else { /* the drift's Heun step, then the rotation by g z[0] */
            double th = g * z[0], ux = nvx, uy = nvy;
            nvx = cos(th) * ux - sin(th) * uy;
            nvy = cos(th) * uy + sin(th) * ux;
        }
        r[2 * i] = x + 0.5 * dt * (vx + wx);
        r[2 * i + 1] = y + 0.5 * dt * (vy + wy);
        v[2 * i] = nvx;
        v[2 * i + 1] = nvy;
    }
}

/* Five steps of three free agents against own_free_heun. Tolerance: each step is ~30 flops on
 * values of order 1, so the two orders of evaluation differ by < 100 u per step relative; over
 * five steps with a contraction-free map below 1e-13 absolute. A wrong key (step k - 1, agent
 * swapped, components swapped, the rotation's sign) differs by O(sqrt(2 D dt)) = 0.1. */
static void test_increments(void) {
    enum { N = 3, K = 5 };
    for (int kind = 0; kind < 2; kind++) {
        ds_params p = ds_params_default();
        p.n = N;
        p.a = 0.0;
        p.alpha = 1.3;
        p.beta = 0.7;
        p.dt = 0.05;
        p.noise = 0.1;
        p.noise_kind = kind ? DS_NOISE_HEADING : DS_NOISE_VELOCITY;
        p.noise_seed = 11;
        double init[4 * N] = {0.1, 0.2, 0.9, -0.3, -0.4, 0.5, 0.2, 0.6, 1.0, 1.1, -0.7, -0.8};
        p.initial = init;
        double r[2 * N], v[2 * N], lr[2 * N], lv[2 * N];
        for (size_t i = 0; i < N; i++) {
            r[2 * i] = init[4 * i], r[2 * i + 1] = init[4 * i + 1];
            v[2 * i] = init[4 * i + 2], v[2 * i + 1] = init[4 * i + 3];
        }
        for (uint64_t k = 0; k < K; k++)
            own_free_heun(&p, N, k, r, v);
        ds_swarm *s = make(&p);
        int ok = s && steps(s, K);
        if (ok) {
            ds_swarm_positions(s, lr);
            ds_swarm_velocities(s, lv);
        }
        ds_swarm_free(s);
        double e = ok ? fmax(maxdiff(r, lr, 2 * N), maxdiff(v, lv, 2 * N)) : INFINITY;
        printf("# %s noise, %d steps: the library against the test's own step, max difference "
               "%.3g\n",
               kind ? "heading" : "velocity", K, e);
        tu_check(e < 1e-13,
                 kind ? "heading noise: the step is the drift's Heun step rotated by sqrt(2 D dt) "
                        "z(seed, i, k)"
                      : "velocity noise: the step is Heun with sqrt(2 D dt) z(seed, i, k)",
                 "max difference %g from the test's own step", e);
    }
}

/* With a = 0 the agents are independent and agent i's increments depend on (seed, i, k) only, so
 * the first 20 agents of a run with N = 20 and N = 45 have the same bits. */
static void test_n_independent(void) {
    ds_params p = ds_params_default();
    p.a = 0.0;
    p.noise = 0.2;
    p.noise_seed = 5;
    p.n = 20;
    double a[4 * 45], b[4 * 45];
    int ok = final_state(&p, 300, a);
    p.n = 45;
    ok &= final_state(&p, 300, b);
    tu_check(ok && memcmp(a, b, 40 * sizeof *a) == 0 && memcmp(a + 40, b + 90, 40 * sizeof *a) == 0,
             "an agent's noise does not depend on N (free agents, N = 20 and 45)",
             "max difference %g", fmax(maxdiff(a, b, 40), maxdiff(a + 40, b + 90, 40)));
}

/* ---------------------------------------------------------------- 3. strong order */

/* The test's own Brownian path: two standard normals per (path, fine step j), Box-Muller of two
 * splitmix64 hashes (independent of the library's Philox generator). */
static uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static void bm_normal2(uint64_t path, uint64_t j, double z[2]) {
    uint64_t h0 = mix64(mix64(path ^ 0x6e6f697365ull) ^ j), h1 = mix64(h0 ^ 0x5bd1e995ull);
    double u0 = ((double)(h0 >> 11) + 0.5) * 0x1p-53, u1 = ((double)(h1 >> 11) + 0.5) * 0x1p-53;
    double rr = sqrt(-2.0 * log(u0));
    z[0] = rr * cos(TWO_PI * u1);
    z[1] = rr * sin(TWO_PI * u1);
}

enum { SO_LB = 8, SO_LMIN = 4, SO_NLEV = 5 }; /* blocks of 2^-8; coarse dt = 2^-4 .. 2^-8 */

/* The reference: Strang splitting at the fine step dt, drift (Heun, local error O(dt^3)) over
 * dt/2, the noise's exact flow (v += sqrt(2D) dW, or v rotated by the angle sqrt(2D) dW, the
 * Stratonovich heading noise's flow), drift over dt/2: a different scheme from the library's,
 * converging to the Stratonovich solution. Its strong error is O(dt) (mean-zero terms
 * (I_(1,0) - dt dW / 2) times a commutator, as Heun's), at most 2^-5 of the finest coarse
 * step's (2^-6 for the free agents), and mostly the same random variable as the fine-scale part
 * of the coarse error, so it moves an observed order by less than log2(1 + 2^-5) = 0.04.
 * Delayed positions by linear interpolation of its own fine grid (error O(dt^1.5) per
 * evaluation: r is C^1 with a Hoelder-1/2 velocity). */
typedef struct {
    size_t n;
    double a, alpha, beta, g, dt;
    int heading;
    const double *tau;        /* n * n; NULL for a = 0 */
    double *hist;             /* positions on the fine grid, (K + 1) * n * 2, with a > 0 */
    double *k1, *k2, *x1, *d; /* scratch: 4 n, 4 n, 4 n, 3 * 2 n */
} ref_t;

/* D_i(t) = sum_{j != i} r_j(t - tau_ij) from the stored grid 0 .. jmax (constant before 0). */
static void ref_delayed(const ref_t *R, double t, size_t jmax, double *out) {
    const size_t n = R->n;
    for (size_t i = 0; i < n; i++) {
        double sx = 0.0, sy = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double s = (t - R->tau[i * n + j]) / R->dt;
            if (s <= 0.0) {
                sx += R->hist[2 * j];
                sy += R->hist[2 * j + 1];
                continue;
            }
            size_t m = (size_t)s;
            double f = s - (double)m;
            if (m + 1 > jmax) { /* not yet computed: a delay below the fine step */
                sx = sy = NAN;
                break;
            }
            const double *h0 = R->hist + m * 2 * n, *h1 = h0 + 2 * n;
            sx += (1.0 - f) * h0[2 * j] + f * h1[2 * j];
            sy += (1.0 - f) * h0[2 * j + 1] + f * h1[2 * j + 1];
        }
        out[2 * i] = sx;
        out[2 * i + 1] = sy;
    }
}

/* (r', v') of the model at x = (r, v) (4 n: r then v) with delayed sums D (NULL for a = 0). */
static void ref_field(const ref_t *R, const double *x, const double *D, double *f) {
    const size_t n = R->n;
    const double A = R->a * (double)(n - 1) / (double)n, an = R->a / (double)n;
    for (size_t q = 0; q < 2 * n; q += 2) {
        const double *r = x + q, *v = x + 2 * n + q;
        double pr = R->alpha - R->beta * (v[0] * v[0] + v[1] * v[1]);
        f[q] = v[0];
        f[q + 1] = v[1];
        f[2 * n + q] = pr * v[0] + (D ? -A * r[0] + an * D[q] : 0.0);
        f[2 * n + q + 1] = pr * v[1] + (D ? -A * r[1] + an * D[q + 1] : 0.0);
    }
}

/* Heun over h from x, with the delayed sums at both ends. */
static void ref_drift(const ref_t *R, double *x, const double *D0, const double *D1, double h) {
    const size_t m = 4 * R->n;
    ref_field(R, x, D0, R->k1);
    for (size_t q = 0; q < m; q++)
        R->x1[q] = x[q] + h * R->k1[q];
    ref_field(R, R->x1, D1, R->k2);
    for (size_t q = 0; q < m; q++)
        x[q] += 0.5 * h * (R->k1[q] + R->k2[q]);
}

/* One reference run of K fine steps from x (4 n, r then v), agent i on path path0 + i; adds the
 * fine increments into w8[(i * nb + b) * 2 + c], b = j / per_block the 2^-8 block of step j. */
static void ref_run(ref_t *R, double *x, uint64_t path0, size_t K, size_t per_block, size_t nb,
                    double *w8) {
    const size_t n = R->n;
    const double dt = R->dt, sdt = sqrt(dt);
    double *D0 = R->tau ? R->d : NULL, *Dh = R->tau ? R->d + 2 * n : NULL;
    double *D1 = R->tau ? R->d + 4 * n : NULL;
    if (R->tau) {
        memcpy(R->hist, x, 2 * n * sizeof *x);
        ref_delayed(R, 0.0, 0, D0);
    }
    for (size_t j = 0; j < K; j++) {
        const double t = (double)j * dt;
        if (R->tau) {
            ref_delayed(R, t + 0.5 * dt, j, Dh);
            ref_delayed(R, t + dt, j, D1);
        }
        ref_drift(R, x, D0, Dh, 0.5 * dt);
        for (size_t i = 0; i < n; i++) {
            double z[2];
            bm_normal2(path0 + i, j, z);
            const double w0 = sdt * z[0], w1 = sdt * z[1];
            double *v = x + 2 * n + 2 * i, *acc = w8 + (i * nb + j / per_block) * 2;
            acc[0] += w0;
            acc[1] += w1;
            if (R->heading) {
                const double c = cos(R->g * w0), s = sin(R->g * w0), vx = v[0];
                v[0] = c * vx - s * v[1];
                v[1] = s * vx + c * v[1];
            } else {
                v[0] += R->g * w0;
                v[1] += R->g * w1;
            }
        }
        ref_drift(R, x, Dh, D1, 0.5 * dt);
        if (R->tau) {
            memcpy(R->hist + (j + 1) * 2 * n, x, 2 * n * sizeof *x);
            double *tmp = D0;
            D0 = D1;
            D1 = tmp;
        }
    }
}

/* The coarse run's increments: agent i, step k of span blocks is the sum of its blocks. */
typedef struct {
    const double *w8;
    size_t nb, span;
} path_ctx;

static double path_dw(void *vctx, size_t agent, uint64_t k, int comp) {
    const path_ctx *c = vctx;
    if ((k + 1) * c->span > c->nb)
        return NAN; /* a step past the path: poisons the run */
    double s = 0.0;
    for (size_t q = 0; q < c->span; q++)
        s += c->w8[(agent * c->nb + k * c->span + q) * 2 + (size_t)comp];
    return s;
}

typedef struct {
    const char *name;
    size_t n, runs; /* agents per run, runs; free agents: each agent is a path */
    double a, D, T;
    ds_noise_kind kind;
    int lf; /* fine step 2^-lf */
} so_case;

/* The observed order log2(e1 / e2) of the means of M paired samples, and its standard error by
 * the delta method with the samples' own variances and covariance. */
static void order_stats(const double *e1, const double *e2, size_t M, double *order, double *se) {
    double m1 = 0.0, m2 = 0.0;
    for (size_t q = 0; q < M; q++) {
        m1 += e1[q];
        m2 += e2[q];
    }
    m1 /= (double)M;
    m2 /= (double)M;
    double v11 = 0.0, v22 = 0.0, v12 = 0.0;
    for (size_t q = 0; q < M; q++) {
        v11 += (e1[q] - m1) * (e1[q] - m1);
        v22 += (e2[q] - m2) * (e2[q] - m2);
        v12 += (e1[q] - m1) * (e2[q] - m2);
    }
    const double Md = (double)M;
    v11 /= Md - 1.0, v22 /= Md - 1.0, v12 /= Md - 1.0;
    double var = (v11 / (m1 * m1) + v22 / (m2 * m2) - 2.0 * v12 / (m1 * m2)) / Md;
    *order = log2(m1 / m2);
    *se = sqrt(fmax(var, 0.0)) / log(2.0);
}

static double mean_of(const double *x, size_t n) {
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += x[i];
    return s / (double)n;
}

/* Strong order of one case: the mean over the paths of the end-time errors |r - r_ref| and
 * |v - v_ref| at dt = 2^-4 .. 2^-8 against the reference at 2^-lf on the same Brownian path.
 * Expected order 1 (additive noise; scalar, hence commutative, heading noise). Tolerance: each
 * halving's observed order must not be significantly below 0.9, order + 3 se >= 0.9 with se
 * from order_stats, and se <= 0.1, so that an order-1/2 scheme fails (0.5 + 0.3 < 0.9), and so
 * does a scheme that converges to another equation (order ~ 0: a wrong amplitude, the Ito
 * reading of the heading noise, noise missing from the corrector). The 0.1 below 1 allows the
 * higher-order terms (dt^1.5 and dt^2) at the coarse steps and the reference's own error.
 * (Velocity noise dropped from the predictor alone is still strong order 1, the r error
 * g I_(1,0) instead of g (I_(1,0) - dt dW / 2): test_increments and the stationary law see it.) */
static void test_strong_case(const so_case *c) {
    const size_t n = c->n, M = c->a > 0.0 ? c->runs : c->runs * n;
    const size_t K = (size_t)(c->T * ldexp(1.0, c->lf)), nb = (size_t)(c->T * ldexp(1.0, SO_LB));
    const size_t per_block = (size_t)1 << (c->lf - SO_LB);
    double *er = calloc(SO_NLEV * M, sizeof *er), *ev = calloc(SO_NLEV * M, sizeof *ev);
    double *w8 = malloc(n * nb * 2 * sizeof *w8), *init = malloc(4 * n * sizeof *init);
    double *x = malloc(4 * n * sizeof *x), *lr = malloc(2 * n * sizeof *lr);
    double *lv = malloc(2 * n * sizeof *lv), *tau = NULL;
    ref_t R = {.n = n,
               .a = c->a,
               .alpha = 1.0,
               .beta = 1.0,
               .g = sqrt(2.0 * c->D),
               .dt = ldexp(1.0, -c->lf),
               .heading = c->kind == DS_NOISE_HEADING};
    R.k1 = malloc(4 * n * sizeof *R.k1), R.k2 = malloc(4 * n * sizeof *R.k2);
    R.x1 = malloc(4 * n * sizeof *R.x1), R.d = malloc(6 * n * sizeof *R.d);
    ds_params p = ds_params_default();
    p.n = n;
    p.a = c->a;
    p.noise = c->D;
    p.noise_kind = c->kind;
    p.initial = init;
    if (c->a > 0.0) { /* the Gaussian law with spread delays, none below 0.5 (> every dt) */
        p.delay.sigma = 0.5;
        p.delay.lower = 0.5;
        ds_swarm *s = make(&p);
        tau = malloc(n * n * sizeof *tau);
        R.hist = malloc((K + 1) * 2 * n * sizeof *R.hist);
        for (size_t i = 0; s && tau && i < n; i++)
            for (size_t j = 0; j < n; j++)
                tau[i * n + j] = ds_swarm_delay(s, i, j);
        ds_swarm_free(s);
        R.tau = tau;
    }
    int ok = er && ev && w8 && init && x && lr && lv && R.k1 && R.k2 && R.x1 && R.d &&
             (c->a == 0.0 || (tau && R.hist));
    uint64_t rng = 0x5eed0000ull + (uint64_t)c->kind + (c->a > 0.0 ? 2u : 0u);
    for (size_t run = 0; ok && run < c->runs; run++) {
        /* Positions in the unit box; speeds in (0.5, 1) (velocity noise) or 1 (heading). */
        for (size_t i = 0; i < n; i++) {
            double th = TWO_PI * tu_uniform(&rng);
            double sp = c->kind == DS_NOISE_HEADING ? 1.0 : 0.5 + 0.5 * tu_uniform(&rng);
            init[4 * i] = tu_uniform(&rng);
            init[4 * i + 1] = tu_uniform(&rng);
            init[4 * i + 2] = sp * cos(th);
            init[4 * i + 3] = sp * sin(th);
            x[2 * i] = init[4 * i], x[2 * i + 1] = init[4 * i + 1];
            x[2 * n + 2 * i] = init[4 * i + 2], x[2 * n + 2 * i + 1] = init[4 * i + 3];
        }
        memset(w8, 0, n * nb * 2 * sizeof *w8);
        ref_run(&R, x, (uint64_t)(run * n), K, per_block, nb, w8);
        for (int l = 0; ok && l < SO_NLEV; l++) {
            const int lc = SO_LMIN + l;
            p.dt = ldexp(1.0, -lc);
            path_ctx ctx = {w8, nb, (size_t)1 << (SO_LB - lc)};
            ds_swarm *s = make(&p);
            ok = s != NULL;
            if (ok) {
                ds__swarm_set_noise_source(s, path_dw, &ctx);
                ok = steps(s, (uint64_t)(c->T * ldexp(1.0, lc)));
            }
            if (ok) {
                ds_swarm_positions(s, lr);
                ds_swarm_velocities(s, lv);
                double sr = 0.0, sv = 0.0;
                for (size_t i = 0; i < n; i++) {
                    double dr = hypot(lr[2 * i] - x[2 * i], lr[2 * i + 1] - x[2 * i + 1]);
                    double dv =
                        hypot(lv[2 * i] - x[2 * n + 2 * i], lv[2 * i + 1] - x[2 * n + 2 * i + 1]);
                    if (c->a == 0.0) {
                        er[l * M + run * n + i] = dr;
                        ev[l * M + run * n + i] = dv;
                    }
                    sr += dr * dr;
                    sv += dv * dv;
                }
                if (c->a > 0.0) { /* one path per run: the RMS over its agents */
                    er[l * M + run] = sqrt(sr / (double)n);
                    ev[l * M + run] = sqrt(sv / (double)n);
                }
                ok = isfinite(sr + sv);
            }
            ds_swarm_free(s);
        }
    }
    int pass = ok;
    char detail[1024] = "";
    size_t len = 0;
    if (ok) {
        printf("# strong order, %s (%zu paths, reference dt = 2^-%d):\n", c->name, M, c->lf);
        for (int l = 0; l < SO_NLEV; l++) {
            printf("#   dt = 2^-%d: mean |r - r_ref| %.4e, |v - v_ref| %.4e", SO_LMIN + l,
                   mean_of(er + l * M, M), mean_of(ev + l * M, M));
            if (l + 1 < SO_NLEV) {
                double o[2], se[2];
                order_stats(er + l * M, er + (l + 1) * M, M, &o[0], &se[0]);
                order_stats(ev + l * M, ev + (l + 1) * M, M, &o[1], &se[1]);
                printf("; orders to the next %.3f +- %.3f (r), %.3f +- %.3f (v)", o[0], se[0], o[1],
                       se[1]);
                /* An error at the rounding floor at both levels is exact, not of order 0: the
                 * heading noise's rotation commutes with a free agent's drift, so its scheme and
                 * the reference both give v exactly up to rounding, at most 2^14 steps of a few
                 * eps (< 1e-10). */
                const double *lev[2] = {er, ev};
                for (int q = 0; q < 2; q++)
                    if (!(mean_of(lev[q] + l * M, M) < 1e-10 &&
                          mean_of(lev[q] + (l + 1) * M, M) < 1e-10) &&
                        !(o[q] + 3.0 * se[q] >= 0.9 && se[q] <= 0.1)) {
                        pass = 0;
                        len += (size_t)snprintf(detail + len,
                                                len < sizeof detail ? sizeof detail - len : 0,
                                                "%s order %.3f +- %.3f at 2^-%d; ", q ? "v" : "r",
                                                o[q], se[q], SO_LMIN + l);
                    }
            }
            printf("\n");
        }
    }
    char name[160];
    snprintf(name, sizeof name, "strong order 1: %s", c->name);
    tu_check(pass, name, "%s", ok ? detail : "a run failed");
    free(er), free(ev), free(w8), free(init), free(x), free(lr), free(lv), free(tau);
    free(R.k1), free(R.k2), free(R.x1), free(R.d), free(R.hist);
}

static void test_strong(void) {
    static const so_case cases[] = {
        {"velocity noise, free agents", 400, 1, 0.0, 0.1, 1.0, DS_NOISE_VELOCITY, 14},
        {"heading noise, free agents", 400, 1, 0.0, 0.1, 1.0, DS_NOISE_HEADING, 14},
        {"velocity noise, N = 5, a = 2, Gaussian delays", 5, 64, 2.0, 0.1, 3.0, DS_NOISE_VELOCITY,
         13},
        {"heading noise, N = 5, a = 2, Gaussian delays", 5, 64, 2.0, 0.1, 3.0, DS_NOISE_HEADING,
         13},
    };
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++)
        test_strong_case(&cases[q]);
}

/* ---------------------------------------------------------------- 4. the stationary law */

/* E u and Var u, u = |v|^2, under the stationary density of free agents with velocity noise,
 * p(v) ~ exp((alpha |v|^2 / 2 - beta |v|^4 / 4) / D) (the drift (alpha - beta |v|^2) v is the
 * gradient of alpha |v|^2 / 2 - beta |v|^4 / 4; dv = -grad U dt + sqrt(2 D) dW has the density
 * exp(-U / D)). In the plane d^2 v = pi du, so u has the density ~ exp((alpha u / 2 -
 * beta u^2 / 4) / D) on u >= 0: composite Simpson on [0, u* + sqrt(200 D / beta)] (the exponent
 * 50 below its maximum at u* = max(alpha / beta, 0) beyond), 20000 intervals. */
static void u_law_quadrature(double alpha, double beta, double D, double *mean, double *var) {
    const int m = 20000;
    const double us = alpha / beta, top = us + sqrt(200.0 * D / beta), h = top / m;
    const double emax = (alpha * us / 2.0 - beta * us * us / 4.0) / D;
    double z = 0.0, s1 = 0.0, s2 = 0.0;
    for (int q = 0; q <= m; q++) {
        const double u = q * h, w = (q == 0 || q == m) ? 1.0 : (q & 1) ? 4.0 : 2.0;
        const double f = w * exp((alpha * u / 2.0 - beta * u * u / 4.0) / D - emax);
        z += f;
        s1 += f * u;
        s2 += f * u * u;
    }
    *mean = s1 / z;
    *var = s2 / z - (*mean) * (*mean);
}

/* A run of free agents at O(N) per step: a = 0 and a graph without links (Erdos-Renyi, p = 0),
 * so no pair sum is spent on a coupling that is zero anyway. */
static ds_params free_params(size_t n, double D, ds_noise_kind kind, uint64_t seed, double dt) {
    ds_params p = ds_params_default();
    p.n = n;
    p.a = 0.0;
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.0;
    p.noise = D;
    p.noise_kind = kind;
    p.noise_seed = seed;
    p.dt = dt;
    return p;
}

/* Samples of u = |v_i|^2 of n free agents started at rest, at t_eq + m gap, m = 0 .. S - 1, into
 * u[m * n + i]. */
static int stationary_samples(const ds_params *p, double t_eq, double gap, size_t S, double *u) {
    const size_t n = p->n;
    double *v = malloc(2 * n * sizeof *v);
    ds_swarm *s = v ? make(p) : NULL;
    int ok = s != NULL;
    const uint64_t keq = (uint64_t)llround(t_eq / p->dt), kgap = (uint64_t)llround(gap / p->dt);
    for (size_t m = 0; ok && m < S; m++) {
        ok = steps(s, m ? kgap : keq);
        ds_swarm_velocities(s, v);
        for (size_t i = 0; ok && i < n; i++)
            u[m * n + i] = v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1];
    }
    ds_swarm_free(s);
    free(v);
    return ok;
}

/* Free agents (independent) with velocity noise from rest, N = 2000, sampled at t = 6, 8, .., 36:
 * 32000 samples of u = |v|^2, against E u and Var u of the stationary law (closed form at
 * alpha = 0: u is half-normal with scale sqrt(2 D / beta); quadrature at alpha = beta = 1).
 *  - Decorrelation: the relaxation time of u is below 1 (a drift rate 2 alpha about |v|^2 =
 *    alpha / beta; 3 beta |v|^2 ~ 2.4 at alpha = 0); samples 2 apart. The measured lag-1
 *    correlation rho of an agent's consecutive samples inflates the standard errors by the
 *    AR(1) factor sqrt((1 + rho) / (1 - rho)) (rho < 0 counts as 0); t = 6 is 6 relaxation
 *    times after the start at rest (transient below e^-6).
 *  - Standard errors: sqrt(Var u / n) for the mean, sqrt((m4 - Var^2) / n) for the variance.
 *  - Weak bias: Heun with additive noise is weak order 2, so the stationary moments carry a bias
 *    c dt^2; with a second run at 2 dt, bias(dt) = (m(2 dt) - m(dt)) / 3, taken in absolute value
 *    (its own sampling noise, sqrt(2) se / 3, only widens the tolerance).
 * Tolerance: 4 inflated standard errors + that bias bound. */
static void test_stationary(void) {
    enum { N = 2000, S = 16 };
    const size_t ns = (size_t)N * S;
    const double dt = 0.02, ab[2][2] = {{0.0, 1.0}, {1.0, 1.0}}, Ds[2] = {0.5, 0.25};
    double *u = malloc(ns * sizeof *u);
    if (!u)
        return;
    for (int c = 0; c < 2; c++) {
        const double alpha = ab[c][0], beta = ab[c][1], D = Ds[c];
        double qm, qv;
        u_law_quadrature(alpha, beta, D, &qm, &qv);
        if (alpha == 0.0) { /* the quadrature against the half-normal's closed form */
            const double cm = 2.0 * sqrt(D / (PI * beta));
            const double cv = 2.0 * D / beta * (1.0 - 2.0 / PI);
            tu_check(fabs(qm - cm) < 1e-10 && fabs(qv - cv) < 1e-10,
                     "quadrature of the stationary law = closed form at alpha = 0",
                     "E u %.15g vs %.15g, Var u %.15g vs %.15g", qm, cm, qv, cv);
            qm = cm;
            qv = cv;
        }
        double mean[2] = {0}, var[2] = {0}, m4 = 0.0, rho = 0.0;
        int ok = 1;
        for (int d = 0; ok && d < 2; d++) {
            ds_params p = free_params(N, D, DS_NOISE_VELOCITY, 3, d ? 2.0 * dt : dt);
            p.alpha = alpha;
            p.beta = beta;
            ok = stationary_samples(&p, 6.0, 2.0, S, u);
            if (ok && d == 0) {
                moments(u, ns, &mean[d], &var[d], &m4);
                rho = corr(u, u + N, ns - N);
            } else if (ok) {
                moments(u, ns, &mean[d], &var[d], NULL);
            }
        }
        const double infl = sqrt((1.0 + fmax(rho, 0.0)) / (1.0 - fmax(rho, 0.0)));
        const double se_m = infl * sqrt(var[0] / (double)ns);
        const double se_v = infl * sqrt((m4 - var[0] * var[0]) / (double)ns);
        const double b_m = fabs(mean[1] - mean[0]) / 3.0, b_v = fabs(var[1] - var[0]) / 3.0;
        printf("# stationary law, alpha %g, beta %g, D %g, dt %g, %zu samples (lag-1 correlation "
               "%.4f): E u %.5f (se %.5f, bias bound %.5f) exact %.5f; Var u %.5f (se %.5f, bias "
               "bound %.5f) exact %.5f; at 2 dt: %.5f, %.5f\n",
               alpha, beta, D, dt, ns, rho, mean[0], se_m, b_m, qm, var[0], se_v, b_v, qv, mean[1],
               var[1]);
        char name[160];
        snprintf(name, sizeof name,
                 "velocity noise, free agents, alpha %g, beta %g: stationary E |v|^2 and "
                 "Var |v|^2 (%s)",
                 alpha, beta, alpha == 0.0 ? "closed form" : "quadrature");
        tu_check(ok && fabs(mean[0] - qm) <= 4.0 * se_m + b_m &&
                     fabs(var[0] - qv) <= 4.0 * se_v + b_v,
                 name, "E u %g vs %g (tolerance %g), Var u %g vs %g (tolerance %g)", mean[0], qm,
                 4.0 * se_m + b_m, var[0], qv, 4.0 * se_v + b_v);
    }
    free(u);
}

/* ---------------------------------------------------------------- 5. heading noise */

/* Unit-speed free agents (a = 0, alpha = beta = 1: the propulsion (1 - |v|^2) v vanishes at
 * |v| = 1, so the speed dynamics is trivial), headings spread over the circle. */
static double *unit_start(size_t n) {
    double *init = malloc(4 * n * sizeof *init);
    for (size_t i = 0; init && i < n; i++) {
        const double th = TWO_PI * (double)i / (double)n;
        init[4 * i] = init[4 * i + 1] = 0.0;
        init[4 * i + 2] = cos(th);
        init[4 * i + 3] = sin(th);
    }
    return init;
}

/* |v| kept (issue 30, item 5: the trapezoid J (v + v~) / 2 grew |v|^2 by x^4 / 4 per step, mean
 * speed 1.44 at D = 10 and 2.05 at D = 20 with dt = 0.01, divergence from D ~ 30). Each step is
 * now the drift's Heun step (here v + 0: prop = 1 - |v|^2 is a few eps) and the rotation
 * (c x - s y, c y + s x): c and s within an ulp of cos and sin (eps each relative), two products
 * and a sum rounded (3 u = 1.5 eps): |v| changes by at most 4 eps relative per step, so after K
 * steps ||v| - 1| <= 4 K eps. */
static void test_heading_speed(void) {
    enum { N = 200, K = 1000 };
    const double Ds[3] = {10.0, 20.0, 50.0}, bound = 4.0 * K * DBL_EPSILON;
    double *init = unit_start(N), v[2 * N];
    for (int c = 0; c < 3; c++) {
        ds_params p = free_params(N, Ds[c], DS_NOISE_HEADING, 3, 0.01);
        p.initial = init;
        ds_swarm *s = init ? make(&p) : NULL;
        int ok = s && steps(s, K);
        double worst = ok ? 0.0 : INFINITY;
        if (ok)
            ds_swarm_velocities(s, v);
        for (size_t i = 0; ok && i < N; i++)
            worst = fmax(worst, fabs(hypot(v[2 * i], v[2 * i + 1]) - 1.0));
        ds_swarm_free(s);
        char name[160];
        snprintf(name, sizeof name,
                 "heading noise D = %g, dt 0.01, 1000 steps: ||v| - 1| = %.2g <= 4 K eps = %.2g",
                 Ds[c], worst, bound);
        tu_check(worst <= bound, name, "worst %.3g", worst);
    }
    free(init);
}

/* The heading's diffusion: after time T the angle turned (summed step by step from consecutive
 * velocities, each step's turn below pi) has variance 2 D T, and E cos = exp(-D T); no weak
 * bias is left (the rotation is the noise's exact flow, which commutes with this drift). For n
 * samples the sample variance's standard error is 2 D T sqrt(2 / (n - 1)) (normal angle), the
 * mean cosine's its own sample sd / sqrt(n): tolerance 4 standard errors each. */
static void test_heading(void) {
    enum { N = 4000 };
    const double Ds[2] = {0.25, 10.0}, dt = 0.01, T = 1.0;
    const uint64_t K = (uint64_t)llround(T / dt);
    double *init = unit_start(N), *prev = malloc(2 * N * sizeof *prev);
    double *v = malloc(2 * N * sizeof *v), *turn = calloc(N, sizeof *turn);
    for (int c = 0; c < 2; c++) {
        ds_params p = free_params(N, Ds[c], DS_NOISE_HEADING, 9, dt);
        p.initial = init;
        ds_swarm *s = init && prev && v && turn ? make(&p) : NULL;
        int ok = s != NULL;
        for (size_t i = 0; ok && i < N; i++) {
            prev[2 * i] = init[4 * i + 2];
            prev[2 * i + 1] = init[4 * i + 3];
            turn[i] = 0.0;
        }
        for (uint64_t k = 0; ok && k < K; k++) {
            ok = steps(s, 1);
            ds_swarm_velocities(s, v);
            for (size_t i = 0; i < N; i++) {
                const double x = prev[2 * i], y = prev[2 * i + 1], u = v[2 * i], w = v[2 * i + 1];
                turn[i] += atan2(x * w - y * u, x * u + y * w);
                prev[2 * i] = u;
                prev[2 * i + 1] = w;
            }
        }
        ds_swarm_free(s);
        double m = 0.0, m2 = 0.0, sc = 0.0, sc2 = 0.0;
        for (size_t i = 0; ok && i < N; i++) {
            m += turn[i];
            m2 += turn[i] * turn[i];
            sc += cos(turn[i]);
            sc2 += cos(turn[i]) * cos(turn[i]);
        }
        const double var = (m2 - m * m / N) / (N - 1), want = 2.0 * Ds[c] * T;
        const double tol_v = 4.0 * want * sqrt(2.0 / (N - 1)), mc = sc / N;
        const double tol_c = 4.0 * sqrt((sc2 / N - mc * mc) / N), ex = exp(-Ds[c] * T);
        char name[200];
        snprintf(name, sizeof name,
                 "heading noise D = %g: Var(angle at T = 1) %.4f = 2 D T %.4f within %.4f; E cos "
                 "%.4f = exp(-D T) %.4f within %.4f",
                 Ds[c], var, want, tol_v, mc, ex, tol_c);
        tu_check(ok && fabs(var - want) <= tol_v && fabs(mc - ex) <= tol_c, name, "%s",
                 ok ? "outside" : "a step failed");
    }
    free(init), free(prev), free(v), free(turn);
}

/* ---------------------------------------------------------------- 6. threads, checkpoints */

/* N = 300 with the coupling, spread delays and noise: the pair sum is split into chunks over the
 * threads, the increments are per agent; 1 and 2 threads give the same bits. */
static void test_threads(void) {
    enum { N = 300 };
    for (int kind = 0; kind < 2; kind++) {
        ds_params p = ds_params_default();
        p.n = N;
        p.delay.sigma = 0.5;
        p.noise = 0.05;
        p.noise_kind = kind ? DS_NOISE_HEADING : DS_NOISE_VELOCITY;
        p.noise_seed = 21;
        double *a = malloc(4 * N * sizeof *a), *b = malloc(4 * N * sizeof *b);
        int ok = a && b && final_state(&p, 250, a);
        p.threads = 2;
        ok = ok && final_state(&p, 250, b);
        tu_check(ok && memcmp(a, b, 4 * N * sizeof *a) == 0,
                 kind ? "heading noise, N = 300: 1 and 2 threads give the same bits"
                      : "velocity noise, N = 300: 1 and 2 threads give the same bits",
                 "max difference %g", ok ? maxdiff(a, b, 4 * N) : INFINITY);
        free(a), free(b);
    }
}

/* A checkpoint at step 137 (inside a time block of 16), loaded with a memory limit and continued
 * to step 400, gives the uninterrupted run's bits: the increments are a function of (seed, i, k),
 * with nothing to save but the seed, kind and strength (restored, checked). */
static void test_checkpoint(void) {
    enum { N = 50 };
    for (int kind = 0; kind < 2; kind++) {
        ds_params p = ds_params_default();
        p.n = N;
        p.delay.sigma = 0.4;
        p.noise = 0.07;
        p.noise_kind = kind ? DS_NOISE_HEADING : DS_NOISE_VELOCITY;
        p.noise_seed = 0x123456789abcull;
        double whole[4 * N], cont[4 * N];
        int ok = final_state(&p, 400, whole);
        char path[512];
        snprintf(path, sizeof path, "%s/noise%d.ckpt", tu_tmpdir(), kind);
        ds_swarm *s = make(&p), *t = NULL;
        ds_status st = s && steps(s, 137) ? ds_swarm_checkpoint_save(s, path) : DS_ERR_STATE;
        ds_swarm_free(s);
        if (st == DS_OK)
            st = ds_swarm_checkpoint_load_limited(path, (size_t)1 << 30, &t);
        int same_params = 0;
        if (st == DS_OK) {
            const ds_params *q = ds_swarm_params(t);
            same_params = q->noise == p.noise && q->noise_kind == p.noise_kind &&
                          q->noise_seed == p.noise_seed && ds_swarm_step_count(t) == 137;
            ok = ok && steps(t, 400 - 137);
            ds_swarm_positions(t, cont);
            ds_swarm_velocities(t, cont + 2 * N);
        }
        tu_check(ok && st == DS_OK && same_params && memcmp(whole, cont, sizeof whole) == 0,
                 kind ? "heading noise: checkpoint at step 137 + restart = uninterrupted run"
                      : "velocity noise: checkpoint at step 137 + restart = uninterrupted run",
                 "status %s, parameters restored %d, max difference %g", ds_strerror(st),
                 same_params, st == DS_OK ? maxdiff(whole, cont, 4 * N) : INFINITY);
        ds_swarm_free(t);
    }
}

/* All tests, or those named on the command line (test_noise strong stationary). */
int main(int argc, char **argv) {
    static const struct {
        const char *name;
        void (*fn)(void);
    } tests[] = {{"generator", test_generator},   {"zero", test_zero_noise},
                 {"increments", test_increments}, {"n", test_n_independent},
                 {"strong", test_strong},         {"stationary", test_stationary},
                 {"heading", test_heading},       {"speed", test_heading_speed},
                 {"threads", test_threads},       {"checkpoint", test_checkpoint}};
    for (size_t q = 0; q < sizeof tests / sizeof tests[0]; q++) {
        int run = argc < 2;
        for (int a = 1; a < argc; a++)
            run |= strcmp(argv[a], tests[q].name) == 0;
        if (run)
            tests[q].fn();
    }
    return tu_finish();
}
