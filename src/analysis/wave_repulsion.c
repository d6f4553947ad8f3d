/*
 * wave_repulsion.c - the Morse repulsion of the rotating-wave analysis: the force and its
 * derivative (used by wave.c's equations and Jacobian), and its part of the linearisation about
 * a wave (docs/analysis.md, "Rotating waves: the linearisation and its spectrum"): with
 * h(d) = (1/N) (C_r / l_r) e^{-|d| / l_r} d / |d| and Dh_ij its derivative at d_ij,
 *
 *   Delta_ii -= sum_{j != i} Dh_ij,
 *   Delta_ij += Dh_ij                              (current: d_ij = rho_i - rho_j),
 *   Delta_ij += Dh_ij R(-omega tau_ij) e^{-lambda tau_ij}   (delayed: d_ij = rho_i - Q_ij rho_j),
 *
 * (Delta(0) = -dg/drho, the Jacobian's state block: tests/test_wave_repulsion.c), and the norms
 * the bound on the roots needs. A pair at d = 0 exerts no force and has Dh = 0, as the simulator.
 * Conventions: wave_linear.c's (row-major 2n x 2n, entry (2i + a, 2j + b)). Nothing allocates.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_impl.h"

#include <complex.h>
#include <math.h>

void ds__wave_morse(const ds_wave_system *s, const double d[2], double h[2], double *D) {
    const double r = hypot(d[0], d[1]), l = s->repulsion_length;
    const double scale = 1.0 / (double)s->n;
    if (r == 0.0) { /* no force at distance 0 (docs/model.md) */
        h[0] = h[1] = 0.0;
        if (D)
            D[0] = D[1] = D[2] = D[3] = 0.0;
        return;
    }
    const double f = scale * (s->repulsion / l) * exp(-r / l), u[2] = {d[0] / r, d[1] / r};
    h[0] = f * u[0];
    h[1] = f * u[1];
    if (!D)
        return;
    const double a = f / r, b = -f / l; /* f / s across, f'(s) along */
    D[0] = a + (b - a) * u[0] * u[0];
    D[1] = (b - a) * u[0] * u[1];
    D[2] = D[1];
    D[3] = a + (b - a) * u[1] * u[1];
}

/* Dh_ij, and into P the matrix it multiplies x_j by at lambda = 0 (I, or Q_ij delayed). */
static void pair(const ds_wave_system *sys, const double *rho, const double *rot, double omega,
                 size_t i, size_t j, double D[4], double P[4]) {
    const size_t k = i * sys->n + j;
    const double cs = rot ? rot[2 * k] : cos(omega * sys->tau[k]);
    const double sn = rot ? rot[2 * k + 1] : sin(omega * sys->tau[k]);
    const double *ri = rho + 2 * i, *rj = rho + 2 * j;
    const int del = sys->repulsion_delayed;
    P[0] = del ? cs : 1.0;
    P[1] = del ? sn : 0.0;
    P[2] = del ? -sn : 0.0;
    P[3] = del ? cs : 1.0;
    const double d[2] = {ri[0] - (P[0] * rj[0] + P[1] * rj[1]),
                         ri[1] - (P[2] * rj[0] + P[3] * rj[1])};
    double h[2];
    ds__wave_morse(sys, d, h, D);
}

void ds__wave_repulsion_add(const ds_wave_system *sys, const double *rho, double omega,
                            const double *rot, double _Complex lambda, double _Complex *delta,
                            double _Complex *ddelta) {
    const size_t n = sys->n, m = 2 * n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double D[4], P[4];
            pair(sys, rho, rot, omega, i, j, D, P);
            const double tau = sys->tau[i * n + j];
            const double _Complex e = sys->repulsion_delayed ? cexp(-lambda * tau) : 1.0;
            const double _Complex de = sys->repulsion_delayed ? -tau * e : 0.0;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    const double DP = D[2 * a] * P[b] + D[2 * a + 1] * P[2 + b];
                    const size_t ii = (2 * i + (size_t)a) * m + 2 * i + (size_t)b;
                    const size_t ij = (2 * i + (size_t)a) * m + 2 * j + (size_t)b;
                    if (delta) {
                        delta[ii] -= D[2 * a + b];
                        delta[ij] += DP * e;
                    }
                    if (ddelta)
                        ddelta[ij] += DP * de;
                }
        }
}

void ds__wave_repulsion_norms(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                              double s, double *diag, double *off) {
    double S[4] = {0.0, 0.0, 0.0, 0.0};
    *off = 0.0;
    for (size_t j = 0; j < sys->n; j++) {
        if (j == i)
            continue;
        double D[4], P[4];
        pair(sys, rho, NULL, omega, i, j, D, P);
        const double tau = sys->tau[i * sys->n + j];
        for (int k = 0; k < 4; k++)
            S[k] += D[k];
        /* |Dh P e^{-lambda tau}|_F <= |Dh|_F e^{-s tau} for Re lambda >= s (P orthogonal) */
        *off += sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2] + D[3] * D[3]) *
                (sys->repulsion_delayed ? exp(-s * tau) : 1.0);
    }
    *diag = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2] + S[3] * S[3]);
}

int ds__wave_repulsion_singular(const ds_wave_system *sys, const double *rho, double omega,
                                size_t *pi, size_t *pj) {
    for (size_t i = 0; i < sys->n; i++)
        for (size_t j = 0; j < sys->n; j++) {
            if (j == i)
                continue;
            const size_t k = i * sys->n + j;
            const double cs = cos(omega * sys->tau[k]), sn = sin(omega * sys->tau[k]);
            const double *ri = rho + 2 * i, *rj = rho + 2 * j;
            const int del = sys->repulsion_delayed;
            const double dx = ri[0] - (del ? cs * rj[0] + sn * rj[1] : rj[0]);
            const double dy = ri[1] - (del ? -sn * rj[0] + cs * rj[1] : rj[1]);
            if (hypot(dx, dy) <= 1e-9 * sys->repulsion_length) {
                *pi = i;
                *pj = j;
                return 1;
            }
        }
    return 0;
}
