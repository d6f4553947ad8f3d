/*
 * test_wave_spectrum.c - the spectrum of a rotating wave (ds_wave_spectrum, wave_*.c) against
 * four independent references (issue 25): the closed form of the collapsed state at sigma = 0
 * (permutation symmetry splits Delta into the centre-of-mass block and N - 1 identical blocks),
 * a dense Chebyshev collocation of the infinitesimal generator written here (N <= 6, random
 * delays, its convergence in M), direct simulation of the perturbed wave with the library's
 * integrator (rate and frequency of the perturbation, O(dt^2) as dt halves), and the limit of
 * large N (the centre-of-mass block tends to the mean field's rotating state, O(1/N)).
 *
 * The waves with distinct delays are collapsed states of circulant delay matrices,
 * tau_ij = t_{(j - i) mod N} with t_k drawn at random: every row holds the same delays, so all
 * agents at one point rotating together remain an exact wave, with
 *   omega^2 = (a/N) sum_k (1 - cos omega t_k),  beta omega^2 rho^2 = alpha - (a/N) sum_k
 *   sin(omega t_k) / omega
 * (docs/model.md's collapsed rotating state when every t_k = tau).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"
#include "wave_impl.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

typedef struct {
    size_t n;
    double a, alpha, beta, omega, r;
    double *W, *T, *rho;
    ds_wave_system sys;
} wave;

static void wave_free(wave *w) {
    free(w->W);
    free(w->T);
    free(w->rho);
}

static double omega_eq(const double *t, size_t n, double a, double w) {
    double f = w * w;
    for (size_t k = 1; k < n; k++)
        f -= a / (double)n * (1.0 - cos(w * t[k]));
    return f;
}

/* The collapsed wave of the circulant delays t[1..n-1] (t[0] unused): the smallest omega > 0.2
 * with omega_eq = 0, found by a scan and bisection to machine precision. 0 on success. */
static int collapsed(wave *w, size_t n, double a, double alpha, double beta, const double *t) {
    memset(w, 0, sizeof *w);
    w->n = n;
    w->a = a;
    w->alpha = alpha;
    w->beta = beta;
    double lo = 0.2, hi = 0.0;
    for (double x = 0.2; x < 2.0 * sqrt(2.0 * a) + 1.0; x += 1e-3) {
        if (omega_eq(t, n, a, x) <= 0.0 && omega_eq(t, n, a, x + 1e-3) > 0.0) {
            lo = x;
            hi = x + 1e-3;
            break;
        }
    }
    if (hi == 0.0)
        return -1;
    for (int it = 0; it < 200; it++) {
        double m = 0.5 * (lo + hi);
        if (omega_eq(t, n, a, m) > 0.0)
            hi = m;
        else
            lo = m;
    }
    double om = 0.5 * (lo + hi), s = 0.0;
    for (size_t k = 1; k < n; k++)
        s += a / (double)n * sin(om * t[k]);
    double r2 = (alpha - s / om) / (beta * om * om);
    if (!(r2 > 0.0))
        return -1;
    w->omega = om;
    w->r = sqrt(r2);
    w->W = calloc(n * n, sizeof *w->W);
    w->T = calloc(n * n, sizeof *w->T);
    w->rho = calloc(2 * n, sizeof *w->rho);
    for (size_t i = 0; i < n; i++) {
        w->rho[2 * i] = w->r;
        for (size_t j = 0; j < n; j++)
            if (j != i) {
                w->W[i * n + j] = a / (double)n;
                w->T[i * n + j] = t[(j + n - i) % n];
            }
    }
    w->sys = (ds_wave_system){.n = n, .alpha = alpha, .beta = beta, .weight = w->W, .tau = w->T};
    return 0;
}

static ds_wave_spectrum_result *spectrum(const wave *w, size_t K, double _Complex *vec,
                                         ds_status *st) {
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    ds_wave_spectrum_params p = ds_wave_spectrum_params_default();
    p.roots = K;
    char msg[256];
    *st = ds_wave_spectrum(&w->sys, w->rho, w->omega, &p, res, vec, NULL, NULL, NULL, msg,
                           sizeof msg);
    if (*st != DS_OK)
        printf("  ds_wave_spectrum: %s\n", msg);
    return res;
}

/* ---------------------------------------------------------------- sigma = 0: the blocks
 *
 * With every tau_ij = tau and W_ij = a/N, rho_i = (r, 0) for all i, Delta = I_N (x) P(lambda)
 * - (a/N) e^{-lambda tau} (11^T - I) (x) R(-omega tau); 11^T - I has the eigenvalue N - 1 on
 * (1, ..., 1) (the centre of mass) and -1 on its N - 1 dimensional complement, so
 * det Delta = det M_A (det M_{-a/N})^{N-1} with the 2 x 2 blocks, written out by hand from the
 * linearisation (docs/analysis.md), g = alpha - beta omega^2 r^2, h = g - 2 beta omega^2 r^2,
 * A = a (N - 1)/N, E = kappa e^{-lambda tau}, c, s = cos, sin(omega tau):
 *   M11 = lambda^2 - g lambda + A - omega^2 - E c,   M12 = -2 omega lambda + omega g - E s,
 *   M21 = 2 omega lambda - omega h + E s,            M22 = lambda^2 - h lambda + A - omega^2 - E c.
 */
typedef struct {
    double g, h, A, omega, tau, c, s;
} block;

static block block_of(const wave *w, double tau) {
    double om = w->omega, r2 = w->r * w->r;
    block b = {.g = w->alpha - w->beta * om * om * r2,
               .A = w->a * (double)(w->n - 1) / (double)w->n,
               .omega = om,
               .tau = tau,
               .c = cos(om * tau),
               .s = sin(om * tau)};
    b.h = b.g - 2.0 * w->beta * om * om * r2;
    return b;
}

/* det M_kappa(z) and its derivative; scale: s11 s22 + s12 s21 with s_ij the sum of the moduli of
 * the terms of M_ij (the size of the rounding of det, for a relative test). */
static double _Complex block_det(const block *b, double kappa, double _Complex z,
                                 double _Complex *dd, double *scale) {
    double _Complex E = kappa * cexp(-z * b->tau), dE = -b->tau * E;
    double _Complex m11 = z * z - b->g * z + b->A - b->omega * b->omega - E * b->c;
    double _Complex m22 = z * z - b->h * z + b->A - b->omega * b->omega - E * b->c;
    double _Complex m12 = -2.0 * b->omega * z + b->omega * b->g - E * b->s;
    double _Complex m21 = 2.0 * b->omega * z - b->omega * b->h + E * b->s;
    double _Complex d11 = 2.0 * z - b->g - dE * b->c, d22 = 2.0 * z - b->h - dE * b->c;
    double _Complex d12 = -2.0 * b->omega - dE * b->s, d21 = 2.0 * b->omega + dE * b->s;
    if (dd)
        *dd = d11 * m22 + m11 * d22 - d12 * m21 - m12 * d21;
    if (scale) {
        double az = cabs(z), ae = cabs(E), w0 = fabs(b->omega * b->omega - b->A);
        double s11 = az * az + fabs(b->g) * az + w0 + ae * fabs(b->c) + b->A;
        double s22 = az * az + fabs(b->h) * az + w0 + ae * fabs(b->c) + b->A;
        double s12 = 2.0 * fabs(b->omega) * az + fabs(b->omega * b->g) + ae * fabs(b->s);
        double s21 = 2.0 * fabs(b->omega) * az + fabs(b->omega * b->h) + ae * fabs(b->s);
        *scale = s11 * s22 + s12 * s21;
    }
    return m11 * m22 - m12 * m21;
}

/* The roots of det M_kappa with Im >= 0 in the box re_lo <= Re <= 2, 0 <= Im <= im_hi, by
 * Newton from a grid of spacing 0.125 (distinct within 1e-9). */
static size_t block_roots(const block *b, double kappa, double re_lo, double im_hi,
                          double _Complex *out, size_t cap) {
    size_t n = 0;
    for (double x = re_lo - 0.5; x <= 2.0; x += 0.125)
        for (double y = 0.0; y <= im_hi + 0.5; y += 0.125) {
            double _Complex z = x + I * y;
            int ok = 0;
            for (int it = 0; it < 80 && !ok; it++) {
                double _Complex d, dd;
                d = block_det(b, kappa, z, &dd, NULL);
                if (dd == 0.0)
                    break;
                double _Complex st = d / dd;
                z -= st;
                ok = cabs(st) < 1e-14 * (1.0 + cabs(z));
            }
            if (!ok || !isfinite(cabs(z)))
                continue;
            if (cimag(z) < 0.0)
                z = conj(z);
            if (fabs(cimag(z)) < 1e-12)
                z = creal(z);
            if (creal(z) < re_lo || creal(z) > 2.0 || cimag(z) > im_hi)
                continue;
            int dup = 0;
            for (size_t k = 0; k < n && !dup; k++)
                dup = cabs(out[k] - z) < 1e-9 * (1.0 + cabs(z));
            if (!dup && n < cap)
                out[n++] = z;
        }
    return n;
}

/* Every computed root is a root of one block, with multiplicity 1 (centre of mass) or N - 1;
 * every block root right of the last one listed is listed; the count is the blocks'. */

/* The certified count does not depend on what the contour's function is divided by
 * (wave_spectrum.c): recounted from scratch with no roots divided out, with and without the
 * reference poles (without them the argument turns by ~pi per root along the imaginary axis:
 * the old scheme), and with the listed non-trivial roots divided out and the reference. A
 * reference pole left inside the contour (one of prod_i det P_i's zeros in Re > 0 kept: the N = 5
 * unstable case and the collocation wave have such zeros) shifts the count by an integer. The
 * power of (z + c) only sets the cost: its zero -c lies outside. */
static void check_recount(const wave *w, const ds_wave_spectrum_result *res, const char *tag) {
    double _Complex z[DS_WAVE_SPECTRUM_MAX_ROOTS];
    int mult[DS_WAVE_SPECTRUM_MAX_ROOTS], c[3] = {-1, -1, -1};
    size_t nz = 0;
    for (size_t k = 0; k < res->count; k++)
        if (res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL && cimag(res->root[k].lambda) >= 0.0) {
            z[nz] = res->root[k].lambda;
            mult[nz++] = res->root[k].multiplicity;
        }
    ds_status s0 = ds__wave_count_from(&w->sys, w->rho, w->omega, NULL, NULL, 0, 1, &c[0]);
    ds_status s1 = ds__wave_count_from(&w->sys, w->rho, w->omega, NULL, NULL, 0, 0, &c[1]);
    ds_status s2 = ds__wave_count_from(&w->sys, w->rho, w->omega, z, mult, nz, 1, &c[2]);
    char name[160];
    snprintf(name, sizeof name, "recount_independent_of_deflation_%s", tag);
    tu_check(s0 == DS_OK && s1 == DS_OK && s2 == DS_OK && c[0] == res->unstable &&
                 c[1] == res->unstable && c[2] == res->unstable,
             name, "status %d %d %d, counts %d %d %d, certified %d", s0, s1, s2, c[0], c[1], c[2],
             res->unstable);
}

static void check_blocks(size_t n, double a, double tau, int expect_unstable) {
    char name[160];
    double *t = malloc(n * sizeof *t);
    for (size_t k = 0; k < n; k++)
        t[k] = tau;
    wave w;
    int made = collapsed(&w, n, a, 1.0, 1.0, t);
    free(t);
    snprintf(name, sizeof name, "sigma0_wave_N%zu_a%g_tau%g", n, a, tau);
    if (!tu_check(made == 0, name, "no collapsed state"))
        return;
    ds_status st;
    size_t m = 2 * n;
    double _Complex *vec = malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * m * sizeof *vec);
    ds_wave_spectrum_result *res = spectrum(&w, 20, vec, &st);
    block b = block_of(&w, tau);
    /* Root error ~1e-13 (1 + |lambda|) (Newton's stopping step), so |det M| / scale ~ |det'|
     * 1e-13 / scale: 1e-9 leaves four orders for the blocks' conditioning. */
    int ok = st == DS_OK, mult_ok = 1, kinds_ok = 1;
    double re_edge = 0.0;
    for (size_t k = 0; k < res->count && ok; k++) {
        double _Complex z = res->root[k].lambda;
        double s1, s2;
        double r1 = cabs(block_det(&b, b.A, z, NULL, &s1)) / s1;
        double r2 = cabs(block_det(&b, -a / (double)n, z, NULL, &s2)) / s2;
        ok &= fmin(r1, r2) < 1e-9;
        int want = r1 < 1e-9 ? (r2 < 1e-9 ? (int)n : 1) : (int)n - 1;
        mult_ok &= res->root[k].multiplicity == want;
        int triv = cabs(z) < 1e-7 ? DS_WAVE_ROOT_ROTATION
                   : fabs(cabs(z) - w.omega) < 1e-7 && fabs(creal(z)) < 1e-7
                       ? DS_WAVE_ROOT_TRANSLATION
                       : DS_WAVE_ROOT_NONTRIVIAL;
        kinds_ok &= (int)res->root[k].kind == triv && (!triv || r1 < 1e-9);
        re_edge = fmin(re_edge, creal(z));
    }
    /* The eigenvectors, the exactly singular trivial root 0 of the collapsed wave included:
     * |Delta(lambda) v| / |Delta(lambda)|_F against the roots' error ~1e-13 (1 + |lambda|) times
     * |Delta'| / |Delta| = O(1) here: 1e-9 leaves the conditioning four orders. */
    double worst_v = 0.0;
    double _Complex *D = malloc(m * m * sizeof *D);
    for (size_t k = 0; k < res->count && st == DS_OK; k++) {
        ds_wave_char_matrix(&w.sys, w.rho, w.omega, res->root[k].lambda, D, NULL);
        double nd = 0.0, nr = 0.0;
        for (size_t r = 0; r < m; r++) {
            double _Complex y = 0.0;
            for (size_t q = 0; q < m; q++) {
                y += D[r * m + q] * vec[k * m + q];
                nd += creal(D[r * m + q] * conj(D[r * m + q]));
            }
            nr += creal(y * conj(y));
        }
        worst_v = fmax(worst_v, sqrt(nr / nd));
    }
    free(D);
    free(vec);
    snprintf(name, sizeof name, "sigma0_eigenvectors_N%zu_a%g_tau%g", n, a, tau);
    tu_check(st == DS_OK && worst_v < 1e-9, name, "status %d, worst |Delta v| / |Delta| %.3g", st,
             worst_v);
    snprintf(name, sizeof name, "sigma0_roots_are_block_roots_N%zu_a%g_tau%g", n, a, tau);
    tu_check(ok && res->count >= 20, name, "status %d, %zu roots", st, res->count);
    snprintf(name, sizeof name, "sigma0_multiplicity_N%zu_a%g_tau%g", n, a, tau);
    tu_check(mult_ok, name, "a block root with the wrong multiplicity");
    snprintf(name, sizeof name, "sigma0_trivial_roots_flagged_N%zu_a%g_tau%g", n, a, tau);
    tu_check(kinds_ok, name, "trivial roots 0, +-i omega not identified (in the COM block)");
    /* Completeness: every block root with Re > the listing's last (by 1e-6: the listing may end
     * inside a cluster of equal real parts) is listed, and the count matches the blocks'. */
    double _Complex br[2][400];
    size_t nb[2];
    nb[0] = block_roots(&b, b.A, re_edge, res->bound + 1.0, br[0], 400);
    nb[1] = block_roots(&b, -a / (double)n, re_edge, res->bound + 1.0, br[1], 400);
    int missing = 0, unstable = 0;
    for (int q = 0; q < 2; q++)
        for (size_t k = 0; k < nb[q]; k++) {
            double _Complex z = br[q][k];
            int triv = cabs(z) < 1e-7 || cabs(z - I * w.omega) < 1e-7;
            if (creal(z) > 0.0 && !triv)
                unstable += (q ? (int)n - 1 : 1) * (cimag(z) > 0.0 ? 2 : 1);
            if (creal(z) <= re_edge + 1e-6)
                continue;
            int f = 0;
            for (size_t j = 0; j < res->count && !f; j++)
                f = cabs(res->root[j].lambda - z) < 1e-8 * (1.0 + cabs(z));
            missing += !f;
        }
    snprintf(name, sizeof name, "sigma0_complete_N%zu_a%g_tau%g", n, a, tau);
    tu_check(missing == 0, name, "%d block roots right of Re = %g not listed", missing, re_edge);
    snprintf(name, sizeof name, "sigma0_count_N%zu_a%g_tau%g", n, a, tau);
    tu_check(res->unstable == unstable && unstable == expect_unstable &&
                 res->listed_unstable == unstable,
             name, "count %d, listed %d, blocks %d, expected %d", res->unstable,
             res->listed_unstable, unstable, expect_unstable);
    snprintf(name, sizeof name, "N%zu_a%g_tau%g", n, a, tau);
    check_recount(&w, res, name);
    size_t first = 0;
    while (first + 1 < res->count && res->root[first].kind != DS_WAVE_ROOT_NONTRIVIAL)
        first++;
    printf("  N %zu a %g tau %g: omega %.10f, %zu roots, rightmost non-trivial %.10f%+.10fi, "
           "unstable %d, %ld contour evaluations\n",
           n, a, tau, w.omega, res->count, creal(res->root[first].lambda),
           cimag(res->root[first].lambda), res->unstable, res->evaluations);
    free(res);
    wave_free(&w);
}

/* ---------------------------------------------------------------- a dense collocation
 *
 * The linearised DDE (docs/analysis.md) as a first-order system for y_i = (x_i, x_i'):
 *   x_i'' = (S_i - 2 omega J) x_i' + (omega^2 I + omega S_i J - d_i I) x_i
 *           + sum_j W_ij R(-omega tau_ij) x_j(t - tau_ij),
 * its infinitesimal generator on histories over [-tau_max, 0] collocated at the M + 1 Chebyshev
 * points theta_k = tau_max (cos(pi k / M) - 1) / 2 (Breda, Maset, Vermiglio): rows k >= 1 the
 * differentiation matrix, row 0 the right-hand side, x_j(-tau) by barycentric interpolation.
 * The eigenvalues of the 4N (M + 1) matrix (dgeev) converge spectrally to the roots in a disc
 * that grows with M. */
static size_t collocation(const wave *w, size_t M, double _Complex *ev) {
    size_t n = w->n, q = 4 * n, sz = q * (M + 1);
    double tmax = 0.0;
    for (size_t k = 0; k < n * n; k++)
        tmax = fmax(tmax, w->T[k]);
    double *G = calloc(sz * sz, sizeof *G), *x = malloc((M + 1) * sizeof *x);
    double *bw = malloc((M + 1) * sizeof *bw), *wr = malloc(sz * sizeof *wr),
           *wi = malloc(sz * sizeof *wi);
    for (size_t k = 0; k <= M; k++) {
        x[k] = cos(PI * (double)k / (double)M);
        bw[k] = (k % 2 ? -1.0 : 1.0) * ((k == 0 || k == M) ? 0.5 : 1.0);
    }
    for (size_t i = 1; i <= M; i++) {
        double diag = 0.0;
        for (size_t j = 0; j <= M; j++) {
            if (j == i)
                continue;
            double ci = (i == M) ? 2.0 : 1.0, cj = (j == 0 || j == M) ? 2.0 : 1.0;
            double dij = (ci / cj) * (((i + j) % 2) ? -1.0 : 1.0) / (x[i] - x[j]) * (2.0 / tmax);
            diag -= dij;
            for (size_t c = 0; c < q; c++)
                G[(i * q + c) * sz + j * q + c] = dij;
        }
        for (size_t c = 0; c < q; c++)
            G[(i * q + c) * sz + i * q + c] = diag;
    }
    double om = w->omega, r2 = w->r * w->r;
    for (size_t i = 0; i < n; i++) {
        const double *rh = w->rho + 2 * i;
        double g = w->alpha - w->beta * om * om * r2, qv[2] = {-rh[1], rh[0]}, S[2][2], d = 0.0;
        for (int u = 0; u < 2; u++)
            for (int v = 0; v < 2; v++)
                S[u][v] = (u == v ? g : 0.0) - 2.0 * w->beta * om * om * qv[u] * qv[v];
        for (size_t j = 0; j < n; j++)
            d += j != i ? w->W[i * n + j] : 0.0;
        const double Jm[2][2] = {{0, -1}, {1, 0}};
        size_t xi = 4 * i, vi = 4 * i + 2; /* rows of x_i and v_i at theta = 0 */
        for (int u = 0; u < 2; u++) {
            G[(xi + u) * sz + vi + u] = 1.0;
            for (int v = 0; v < 2; v++) {
                double SJ = S[u][0] * Jm[0][v] + S[u][1] * Jm[1][v];
                G[(vi + u) * sz + vi + v] = S[u][v] - 2.0 * om * Jm[u][v];
                G[(vi + u) * sz + xi + v] = (u == v ? om * om - d : 0.0) + om * SJ;
            }
        }
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double tau = w->T[i * n + j], wt = w->W[i * n + j], cs = cos(om * tau),
                   sn = sin(om * tau);
            double Rm[2][2] = {{cs, sn}, {-sn, cs}};
            double xs = 1.0 - 2.0 * tau / tmax, den = 0.0;
            size_t hit = M + 1;
            for (size_t k = 0; k <= M && hit > M; k++)
                if (xs == x[k])
                    hit = k;
            for (size_t k = 0; k <= M && hit > M; k++)
                den += bw[k] / (xs - x[k]);
            for (size_t k = 0; k <= M; k++) {
                double lk = hit <= M ? (k == hit) : bw[k] / (xs - x[k]) / den;
                for (int u = 0; u < 2; u++)
                    for (int v = 0; v < 2; v++)
                        G[(vi + u) * sz + k * q + 4 * j + v] += wt * Rm[u][v] * lk;
            }
        }
    }
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)sz, G, (lapack_int)sz,
                                    wr, wi, NULL, 1, NULL, 1);
    for (size_t k = 0; k < sz; k++)
        ev[k] = info == 0 ? wr[k] + I * wi[k] : NAN;
    free(G);
    free(x);
    free(bw);
    free(wr);
    free(wi);
    return info == 0 ? sz : 0;
}

/* A collapsed wave of n agents (a = alpha = beta = 1) with circulant delays t[1..n-1] drawn
 * uniformly from [1, 3]: up to 20 draws until one has a collapsed state; 0 (a failed check
 * NAME) if none has. */
static int drawn_collapsed(wave *w, size_t n, double *t, uint64_t *seed, const char *name) {
    int made = -1;
    for (int tries = 0; tries < 20 && made; tries++) {
        for (size_t k = 1; k < n; k++)
            t[k] = 1.0 + 2.0 * tu_uniform(seed);
        made = collapsed(w, n, 1.0, 1.0, 1.0, t);
    }
    return tu_check(made == 0, name, "no collapsed state in 20 draws");
}

static double nearest(const double _Complex *ev, size_t n, double _Complex z) {
    double best = INFINITY;
    for (size_t k = 0; k < n; k++)
        best = fmin(best, cabs(ev[k] - z));
    return best;
}

/* N = 4 with circulant delays drawn uniformly from [1, 3]: every listed root with |lambda| <= 4
 * is an eigenvalue of the collocation to 1e-8 at M = 48 and the error shrinks from M = 24 (or
 * is already at rounding), and every eigenvalue with |lambda| <= 4 right of the last listed
 * root is listed. */
static void check_collocation(uint64_t *seed) {
    const size_t n = 4;
    double t[4];
    wave w;
    if (!drawn_collapsed(&w, n, t, seed, "collocation_wave"))
        return;
    printf("  delays t_1..3 = %.6f %.6f %.6f, omega %.10f\n", t[1], t[2], t[3], w.omega);
    ds_status st;
    ds_wave_spectrum_result *res = spectrum(&w, 20, NULL, &st);
    size_t M1 = 24, M2 = 48;
    double _Complex *e1 = malloc(4 * n * (M1 + 1) * sizeof *e1),
                    *e2 = malloc(4 * n * (M2 + 1) * sizeof *e2);
    size_t n1 = collocation(&w, M1, e1), n2 = collocation(&w, M2, e2);
    int ok = st == DS_OK && n1 && n2, conv = 1, missing = 0;
    double worst = 0.0, edge = 0.0;
    for (size_t k = 0; k < res->count && ok; k++) {
        double _Complex z = res->root[k].lambda;
        edge = fmin(edge, creal(z));
        if (cabs(z) > 4.0)
            continue;
        double d1 = nearest(e1, n1, z), d2 = nearest(e2, n2, z);
        worst = fmax(worst, d2);
        conv &= d2 < d1 || d2 < 1e-10;
    }
    for (size_t k = 0; k < n2 && ok; k++)
        if (cabs(e2[k]) <= 4.0 && creal(e2[k]) > edge + 1e-6) {
            int f = 0;
            for (size_t j = 0; j < res->count && !f; j++)
                f = cabs(res->root[j].lambda - e2[k]) < 1e-6;
            missing += !f;
        }
    tu_check(ok && worst < 1e-8, "collocation_agrees", "status %d, worst distance %.3g", st, worst);
    tu_check(ok && conv, "collocation_converges", "the error did not shrink from M = 24 to 48");
    tu_check(ok && missing == 0, "collocation_complete", "%d eigenvalues right of %g unlisted",
             missing, edge);
    printf("  collocation M = %zu: worst distance to the listed roots %.3g\n", M2, worst);
    if (ok)
        check_recount(&w, res, "collocation");
    free(e1);
    free(e2);
    free(res);
    wave_free(&w);
}

/* ---------------------------------------------------------------- direct simulation */

typedef struct {
    const wave *w;
    double _Complex lambda;
    const double _Complex *v;
    double eps;
} perturbed;

/* r_i(t) = R(omega t)(rho_i + eps Re(e^{lambda t} v_i)) and its velocity. */
static void perturbed_state(const perturbed *p, size_t i, double t, double r[2], double v[2]) {
    double om = p->w->omega, c = cos(om * t), s = sin(om * t);
    double _Complex e = cexp(p->lambda * t);
    double y[2], dy[2];
    for (int k = 0; k < 2; k++) {
        y[k] = p->w->rho[2 * i + k] + p->eps * creal(e * p->v[2 * i + k]);
        dy[k] = p->eps * creal(p->lambda * e * p->v[2 * i + k]);
    }
    /* d/dt R(omega t) y = R(omega t)(omega J y + y') */
    double u[2] = {-om * y[1] + dy[0], om * y[0] + dy[1]};
    r[0] = c * y[0] - s * y[1];
    r[1] = s * y[0] + c * y[1];
    if (v) {
        v[0] = c * u[0] - s * u[1];
        v[1] = s * u[0] + c * u[1];
    }
}

static void history_fn(void *ctx, size_t i, double t, double out[2]) {
    perturbed_state(ctx, i, t, out, NULL);
}

/* The rate measured from the run at step dt: z(t) = R(-omega t)(r_0 - r_1)(t) sampled every
 * 0.05 on [1, t_end] obeys z_{k+2} = p z_{k+1} + q z_k for a single mode (Prony: e^{lambda h} are
 * the roots of s^2 - p s - q); p, q by least squares over both components. */
static double _Complex measured_rate(const perturbed *pt, double dt) {
    const wave *w = pt->w;
    size_t n = w->n, every = (size_t)lround(0.05 / dt), ns = 0;
    double *init = malloc(4 * n * sizeof *init), *pos = malloc(2 * n * sizeof *pos);
    double(*z)[2] = malloc(400 * sizeof *z);
    for (size_t i = 0; i < n; i++)
        perturbed_state(pt, i, 0.0, init + 4 * i, init + 4 * i + 2);
    ds_params p = ds_params_default();
    p.n = n;
    p.a = w->a;
    p.alpha = w->alpha;
    p.beta = w->beta;
    p.dt = dt;
    p.delay.kind = DS_DELAY_MATRIX;
    p.delay_matrix = w->T;
    p.allow_asymmetric = 1;
    p.initial = init;
    p.history = DS_HISTORY_CALLBACK;
    p.history_fn = history_fn;
    p.history_ctx = (void *)pt;
    ds_swarm *s = NULL;
    double _Complex lam = NAN;
    if (ds_swarm_create(&p, &s) == DS_OK) {
        /* The window ends at 12, or where a growing mode has grown 100-fold (its nonlinear
         * terms, eps e^{Re lambda t}, stay below 1e-6). */
        double t_end =
            creal(pt->lambda) > 0.0 ? fmin(12.0, 1.0 + log(100.0) / creal(pt->lambda)) : 12.0;
        for (size_t k = 1; k <= (size_t)lround(t_end / dt) && ns < 400; k++) {
            if (ds_swarm_step(s) != DS_OK)
                break;
            if (k % every || (double)k * dt < 1.0 - 1e-9)
                continue;
            double t = (double)k * dt, c = cos(w->omega * t), sn = sin(w->omega * t);
            ds_swarm_positions(s, pos);
            double d0 = pos[0] - pos[2], d1 = pos[1] - pos[3];
            z[ns][0] = c * d0 + sn * d1;
            z[ns][1] = -sn * d0 + c * d1;
            ns++;
        }
        double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
        for (size_t k = 0; k + 2 < ns; k++)
            for (int c = 0; c < 2; c++) {
                double u = z[k + 1][c], v = z[k][c], y = z[k + 2][c];
                a11 += u * u;
                a12 += u * v;
                a22 += v * v;
                b1 += u * y;
                b2 += v * y;
            }
        double det = a11 * a22 - a12 * a12, pp = (b1 * a22 - b2 * a12) / det,
               qq = (a11 * b2 - a12 * b1) / det;
        double _Complex sr = csqrt(pp * pp + 4.0 * qq + 0.0 * I), s1 = 0.5 * (pp + sr);
        lam = clog(s1) / 0.05;
        if (cimag(lam) < 0.0)
            lam = conj(lam);
        ds_swarm_free(s);
    }
    free(init);
    free(pos);
    free(z);
    return lam;
}

/* N = 3, circulant delays from [1, 3]: the rightmost non-trivial root with Im > 0.3 (a nearly
 * real pair turns too little over the window for the fit) whose mode moves the agents apart
 * (v_0 != v_1); Heun's error is O(dt^2), so the error at dt = 0.01 is 4 times
 * that at 0.005 (within [3, 5]: the next order and the fit's O(eps) nonlinearity, eps = 1e-8,
 * are far smaller), and at 0.005 it is below 1e-3 (a wrong root, or a sign error in a term of
 * Delta, moves the rate by more than 1e-2). */
static void check_simulation(uint64_t *seed) {
    const size_t n = 3;
    double t[3];
    wave w;
    if (!drawn_collapsed(&w, n, t, seed, "simulation_wave"))
        return;
    ds_status st;
    double _Complex *vec = malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * 2 * n * sizeof *vec);
    ds_wave_spectrum_result *res = spectrum(&w, 10, vec, &st);
    size_t pick = res->count;
    for (size_t k = 0; k < res->count && pick == res->count && st == DS_OK; k++) {
        const double _Complex *v = vec + k * 2 * n;
        if (res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL && cimag(res->root[k].lambda) > 0.3 &&
            cabs(v[0] - v[2]) + cabs(v[1] - v[3]) > 0.1)
            pick = k;
    }
    /* Every vector is a unit kernel vector: |Delta(lambda) v| below 1e-10 of the largest entry
     * of Delta (the root's error 1e-13 (1 + |lambda|) times |Delta'| leaves that margin). */
    double worst = 0.0;
    for (size_t k = 0; k < res->count && st == DS_OK; k++) {
        double _Complex Dm[36], *v = vec + k * 2 * n;
        double top = 0.0, nv = 0.0;
        ds_wave_char_matrix(&w.sys, w.rho, w.omega, res->root[k].lambda, Dm, NULL);
        for (size_t q = 0; q < 36; q++)
            top = fmax(top, cabs(Dm[q]));
        for (size_t r = 0; r < 6; r++) {
            double _Complex acc = 0.0;
            for (size_t q = 0; q < 6; q++)
                acc += Dm[r * 6 + q] * v[q];
            worst = fmax(worst, cabs(acc) / top);
            nv += creal(conj(v[r]) * v[r]);
        }
        worst = fmax(worst, fabs(nv - 1.0) * 1e-6);
    }
    tu_check(st == DS_OK && worst < 1e-10, "eigenvectors_are_kernel_vectors",
             "worst |Delta v| / max |Delta_ij| %.3g", worst);
    if (!tu_check(pick < res->count, "simulation_mode", "no separating complex mode")) {
        free(vec);
        free(res);
        wave_free(&w);
        return;
    }
    perturbed pt = {&w, res->root[pick].lambda, vec + pick * 2 * n, 1e-8};
    double _Complex l1 = measured_rate(&pt, 0.01), l2 = measured_rate(&pt, 0.005);
    double e1 = cabs(l1 - pt.lambda), e2 = cabs(l2 - pt.lambda);
    printf("  root %.10f%+.10fi; measured dt 0.01: %.10f%+.10fi (error %.3g), dt 0.005: "
           "%.10f%+.10fi (error %.3g), ratio %.3f\n",
           creal(pt.lambda), cimag(pt.lambda), creal(l1), cimag(l1), e1, creal(l2), cimag(l2), e2,
           e1 / e2);
    tu_check(e2 < 1e-3 && e1 / e2 > 3.0 && e1 / e2 < 5.0, "simulation_rate_and_frequency",
             "errors %.3g, %.3g", e1, e2);
    free(vec);
    free(res);
    wave_free(&w);
}

/* ---------------------------------------------------------------- large N: the mean field
 *
 * The collapsed state's centre-of-mass block is the mean field R'' = (1 - |R'|^2) R' -
 * A (R - R(t - tau)) linearised about its rotating state, with A = a (N - 1)/N: as N -> infinity
 * it tends to the mean field's own (ds_meanfield_rotating_states, coupling a), its roots by
 * O(1/N). (ds_stability_compute's D(lambda) is the mean field about its state at rest, which is
 * no rotating wave: omega = 0.) The limit's roots: Newton on the block with A = a, omega and r
 * of the mean field. */
static void check_large_n(void) {
    const double a = 2.0, tau = 2.0;
    ds_delay_dist d = ds_delay_dist_default();
    d.kind = DS_DELAY_FIXED;
    d.mu = tau;
    d.sigma = 0.0;
    double W[4], r[4];
    size_t nw = 0;
    int ok = ds_meanfield_rotating_states(a, &d, 4, W, r, &nw) == DS_OK && nw >= 1;
    double err[3], dom[3];
    const size_t ns[3] = {8, 16, 32};
    for (int q = 0; q < 3 && ok; q++) {
        double t[32];
        for (size_t k = 0; k < ns[q]; k++)
            t[k] = tau;
        wave w;
        ok &= collapsed(&w, ns[q], a, 1.0, 1.0, t) == 0;
        if (!ok)
            break;
        ds_status st;
        ds_wave_spectrum_result *res = spectrum(&w, 12, NULL, &st);
        ok &= st == DS_OK;
        double _Complex z = NAN; /* the rightmost non-trivial COM root (multiplicity 1) */
        for (size_t k = 0; k < res->count && ok && isnan(creal(z)); k++)
            if (res->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL && res->root[k].multiplicity == 1 &&
                cimag(res->root[k].lambda) >= 0.0)
                z = res->root[k].lambda;
        wave lim = w;
        lim.a = a * (double)ns[q] / (double)(ns[q] - 1); /* block_of's A = a exactly */
        lim.omega = W[0];
        lim.r = r[0];
        block b = block_of(&lim, tau);
        double _Complex y = z;
        for (int it = 0; it < 60; it++) {
            double _Complex dd, dv = block_det(&b, b.A, y, &dd, NULL);
            y -= dv / dd;
        }
        err[q] = cabs(z - y);
        dom[q] = fabs(w.omega - W[0]);
        printf("  N %zu: COM root %.10f%+.10fi, mean field %.10f%+.10fi, distance %.3g "
               "(omega off by %.3g)\n",
               ns[q], creal(z), cimag(z), creal(y), cimag(y), err[q], dom[q]);
        ok &= isfinite(err[q]);
        free(res);
        wave_free(&w);
    }
    /* O(1/N): the distance halves with each doubling of N, up to the O(1/N^2) term (1/8 of
     * the leading one at N = 8): ratios within [1.6, 2.4]. */
    tu_check(ok && err[0] / err[1] > 1.6 && err[0] / err[1] < 2.4 && err[1] / err[2] > 1.6 &&
                 err[1] / err[2] < 2.4 && err[2] < 0.1,
             "large_n_com_block_tends_to_mean_field", "distances %.3g %.3g %.3g", ok ? err[0] : NAN,
             ok ? err[1] : NAN, ok ? err[2] : NAN);
}

/* ---------------------------------------------------------------- inputs and cancel */

static int stop_now(void *ctx) {
    (void)ctx;
    return 1;
}

static void check_inputs(void) {
    double t[5] = {0, 2, 2, 2, 2};
    wave w;
    if (!tu_check(collapsed(&w, 5, 2.0, 1.0, 1.0, t) == 0, "inputs_wave", "none"))
        return;
    ds_wave_spectrum_result *res = malloc(sizeof *res);
    char msg[256] = "";
    ds_status st =
        ds_wave_spectrum(NULL, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && msg[0], "inputs_null", "status %d", st);
    ds_wave_system s = w.sys;
    s.n = 1;
    st = ds_wave_spectrum(&s, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID, "inputs_n1", "status %d", st);
    w.rho[3] = NAN;
    st = ds_wave_spectrum(&w.sys, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, msg,
                          sizeof msg);
    tu_check(st == DS_ERR_INVALID, "inputs_nan", "status %d", st);
    w.rho[3] = 1e-3; /* no longer a wave: residual ~1e-3 */
    st = ds_wave_spectrum(&w.sys, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, msg,
                          sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "residual"), "inputs_not_a_wave", "%d %s", st,
             msg);
    printf("  %s\n", msg);
    w.rho[3] = 0.0;
    s = w.sys;
    s.repulsion = 1.0;
    st = ds_wave_spectrum(&s, w.rho, w.omega, NULL, res, NULL, NULL, NULL, NULL, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID, "inputs_repulsion", "status %d", st);
    st = ds_wave_spectrum(&w.sys, w.rho, 0.0, NULL, res, NULL, NULL, NULL, NULL, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID, "inputs_omega0", "status %d", st);
    ds_stop_reason why = DS_STOP_NONE;
    st = ds_wave_spectrum(&w.sys, w.rho, w.omega, NULL, res, NULL, stop_now, NULL, &why, msg,
                          sizeof msg);
    tu_check(st == DS_OK && why == DS_STOP_INTERRUPTED && res->count == 0, "cancel",
             "status %d reason %d count %zu", st, why, res->count);
    st = ds_wave_spectrum(&w.sys, w.rho, w.omega, NULL, res, NULL, stop_now, NULL, NULL, msg,
                          sizeof msg);
    tu_check(st == DS_ERR_INVALID, "cancel_without_reason", "status %d", st);
    free(res);
    wave_free(&w);
}

/* Delta' against a central difference of Delta (step 1e-5: error ~1e-10 |Delta'''|). */
static void check_derivative(void) {
    double t[4] = {0, 1.3, 2.1, 2.7};
    wave w;
    if (!tu_check(collapsed(&w, 4, 1.0, 1.0, 1.0, t) == 0, "derivative_wave", "none"))
        return;
    size_t m = 8;
    double _Complex D1[64], D2[64], dD[64], z = -0.3 + 1.1 * I, h = 1e-5;
    double worst = 0.0;
    ds_wave_char_matrix(&w.sys, w.rho, w.omega, z, NULL, dD);
    ds_wave_char_matrix(&w.sys, w.rho, w.omega, z + h, D1, NULL);
    ds_wave_char_matrix(&w.sys, w.rho, w.omega, z - h, D2, NULL);
    for (size_t k = 0; k < m * m; k++)
        worst = fmax(worst, cabs((D1[k] - D2[k]) / (2.0 * h) - dD[k]));
    tu_check(worst < 1e-8, "derivative_matches_difference", "worst %.3g", worst);
    wave_free(&w);
}

/* The eigenvectors at the paper's collapsed wave at sigma = 0 from ds_params (N = 12, 50): there
 * Delta(0) is exactly singular in floating point at the trivial root, and stayed so one rounding
 * unit off it (ds_wave_spectrum failed with DS_ERR_EXTERNAL when vectors were asked). */
static void check_vectors_collapsed(void) {
    const size_t ns[2] = {12, 50};
    for (int q = 0; q < 2; q++) {
        ds_params p = ds_params_default();
        p.n = ns[q];
        p.delay.sigma = 0.0;
        ds_wave_system sys;
        ds_wave w = {0};
        char msg[256] = "";
        ds_status st = ds_wave_system_from_params(&p, &sys, NULL, msg, sizeof msg);
        st = st == DS_OK
                 ? ds_wave_find(&sys, DS_WAVE_START_COLLAPSED, NULL, NULL, &w, msg, sizeof msg)
                 : st;
        ds_wave_spectrum_result *res = malloc(sizeof *res);
        double _Complex *vec = malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * 2 * p.n * sizeof *vec);
        st = st == DS_OK ? ds_wave_spectrum(&sys, w.rho, w.omega, NULL, res, vec, NULL, NULL, NULL,
                                            msg, sizeof msg)
                         : st;
        char name[64];
        snprintf(name, sizeof name, "vectors_at_collapsed_sigma0_N%zu", ns[q]);
        tu_check(st == DS_OK, name, "status %d: %s", st, msg);
        free(vec);
        free(res);
        ds_wave_release(&w);
        ds_wave_system_release(&sys);
    }
}

int main(void) {
    uint64_t seed = tu_seed();
    check_derivative();
    check_inputs();
    check_blocks(6, 2.0, 2.0, 0);
    check_blocks(5, 0.5, 3.0, 4);
    check_collocation(&seed);
    check_simulation(&seed);
    check_large_n();
    check_vectors_collapsed();
    return tu_finish();
}
