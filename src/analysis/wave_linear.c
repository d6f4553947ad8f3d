/*
 * wave_linear.c - the linearisation of the N-agent model about a rotating wave, in the
 * co-rotating frame (docs/analysis.md, "Rotating waves: the linearisation and its spectrum"):
 * the characteristic matrix Delta(lambda) and its derivative, the residual of the wave
 * equations, the checks of a ds_wave_system and the bound on the roots with Re lambda >= s.
 *
 * Conventions: rho is n*2 doubles (x, y); matrices are 2n x 2n complex, row-major, entry
 * (2i + a, 2j + b) for agent i's component a and agent j's component b; J = [[0, -1], [1, 0]]
 * and R(theta) the rotation by theta. Nothing here allocates.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* S_i = g I - 2 beta omega^2 (J rho)(J rho)^T, g = alpha - beta omega^2 |rho|^2, row-major. */
static void self_matrix(const ds_wave_system *sys, const double *r, double omega, double S[4]) {
    double w2 = omega * omega, q0 = -r[1], q1 = r[0]; /* J rho */
    double g = sys->alpha - sys->beta * w2 * (r[0] * r[0] + r[1] * r[1]);
    double c = 2.0 * sys->beta * w2;
    S[0] = g - c * q0 * q0;
    S[1] = -c * q0 * q1;
    S[2] = -c * q1 * q0;
    S[3] = g - c * q1 * q1;
}

void ds__wave_diag_parts(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                         double B[4], double C[4]) {
    const double Jm[4] = {0.0, -1.0, 1.0, 0.0};
    double S[4], d = 0.0;
    size_t n = sys->n;
    self_matrix(sys, rho + 2 * i, omega, S);
    for (size_t j = 0; j < n; j++)
        if (j != i)
            d += sys->weight[i * n + j];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            /* (S J)_ab = sum_k S_ak J_kb */
            double SJ = S[a * 2 + 0] * Jm[0 * 2 + b] + S[a * 2 + 1] * Jm[1 * 2 + b];
            B[a * 2 + b] = 2.0 * omega * Jm[a * 2 + b] - S[a * 2 + b];
            C[a * 2 + b] = (a == b ? d - omega * omega : 0.0) - omega * SJ;
        }
}

void ds__wave_rotations(const ds_wave_system *sys, double omega, double *rot) {
    size_t n = sys->n;
    for (size_t k = 0; k < n * n; k++) {
        rot[2 * k] = cos(omega * sys->tau[k]);
        rot[2 * k + 1] = sin(omega * sys->tau[k]);
    }
}

void ds__wave_char_matrix_rot(const ds_wave_system *sys, const double *rho, double omega,
                              const double *rot, double _Complex lambda, double _Complex *delta,
                              double _Complex *ddelta) {
    size_t n = sys->n, m = 2 * n;
    for (size_t i = 0; i < n; i++) {
        double B[4], C[4];
        ds__wave_diag_parts(sys, rho, omega, i, B, C);
        for (size_t j = 0; j < n; j++) {
            double _Complex e = 0.0, t = 0.0;
            double cs = 1.0, sn = 0.0;
            if (j != i) {
                double w = sys->weight[i * n + j], tau = sys->tau[i * n + j];
                e = -w * cexp(-lambda * tau);
                t = -tau * e;
                cs = rot ? rot[2 * (i * n + j)] : cos(omega * tau);
                sn = rot ? rot[2 * (i * n + j) + 1] : sin(omega * tau);
            }
            /* R(-omega tau) = [[cos, sin], [-sin, cos]] */
            const double Rm[4] = {cs, sn, -sn, cs};
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    size_t k = (2 * i + (size_t)a) * m + 2 * j + (size_t)b;
                    double _Complex v, dv;
                    if (j == i) {
                        double id = a == b ? 1.0 : 0.0;
                        v = lambda * lambda * id + lambda * B[a * 2 + b] + C[a * 2 + b];
                        dv = 2.0 * lambda * id + B[a * 2 + b];
                    } else {
                        v = e * Rm[a * 2 + b];
                        dv = t * Rm[a * 2 + b];
                    }
                    if (delta)
                        delta[k] = v;
                    if (ddelta)
                        ddelta[k] = dv;
                }
        }
    }
    if (sys->repulsion > 0.0) /* wave_repulsion.c */
        ds__wave_repulsion_add(sys, rho, omega, rot, lambda, delta, ddelta);
    if (ds__wave_signal_on(sys)) /* wave_signal.c: sys is the resolved system */
        ds__wave_signal_add(sys, rho, omega, rot, lambda, delta, ddelta);
}

ds_status ds_wave_char_matrix(const ds_wave_system *sys, const double *rho, double omega,
                              double _Complex lambda, double _Complex *delta,
                              double _Complex *ddelta) {
    if (!sys || !rho || sys->n < 2 || !sys->weight || !sys->tau)
        return DS_ERR_INVALID;
    ds_wave_system eff;
    double *tau;
    ds_status st = ds__wave_signal_resolve(sys, rho, omega, &eff, &tau, NULL, 0);
    if (st == DS_OK)
        ds__wave_char_matrix_rot(&eff, rho, omega, NULL, lambda, delta, ddelta);
    free(tau);
    return st;
}

double ds_wave_residual(const ds_wave_system *sys, const double *rho, double omega) {
    if (!sys || !rho || sys->n < 2 || !sys->weight || !sys->tau ||
        ds__wave_signal_check(sys, rho, omega, NULL, 0) != DS_OK)
        return NAN;
    size_t n = sys->n;
    double worst = 0.0, scale = 0.0, w2 = omega * omega;
    for (size_t i = 0; i < n; i++) {
        const double *r = rho + 2 * i;
        double r2 = r[0] * r[0] + r[1] * r[1], nr = sqrt(r2);
        double g = sys->alpha - sys->beta * w2 * r2;
        /* -omega^2 rho - g omega J rho */
        double x = -w2 * r[0] + g * omega * r[1], y = -w2 * r[1] - g * omega * r[0];
        double sc = w2 * nr + fabs(g * omega) * nr;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double w = sys->weight[i * n + j], th = omega * ds__wave_delay(sys, rho, omega, i, j);
            const double *q = rho + 2 * j;
            double cs = cos(th), sn = sin(th);
            x += w * (r[0] - (cs * q[0] + sn * q[1]));
            y += w * (r[1] - (-sn * q[0] + cs * q[1]));
            sc += w * (nr + sqrt(q[0] * q[0] + q[1] * q[1]));
            if (sys->repulsion > 0.0) { /* - (1/N) h(d_ij), as g (wave.c) */
                const int del = sys->repulsion_delayed;
                const double d[2] = {r[0] - (del ? cs * q[0] + sn * q[1] : q[0]),
                                     r[1] - (del ? -sn * q[0] + cs * q[1] : q[1])};
                double h[2];
                ds__wave_morse(sys, d, h, NULL);
                x -= h[0];
                y -= h[1];
                sc += hypot(h[0], h[1]);
            }
        }
        worst = fmax(worst, hypot(x, y));
        scale = fmax(scale, sc);
    }
    return worst / (1.0 + scale);
}

static ds_status fail(char *msg, size_t len, const char *fmt, double v) {
    if (msg && len)
        snprintf(msg, len, fmt, v);
    return DS_ERR_INVALID;
}

ds_status ds__wave_check(const ds_wave_system *sys, const double *rho, double omega, char *msg,
                         size_t len) {
    if (!sys || !rho || !sys->weight || !sys->tau)
        return fail(msg, len, "no wave system, weights, delays or positions%.0f", 0.0);
    if (sys->n < 2)
        return fail(msg, len, "the wave needs n >= 2 agents, got %g", (double)sys->n);
    if (!isfinite(sys->alpha) || sys->alpha < 0.0)
        return fail(msg, len, "alpha must be finite and >= 0, got %g", sys->alpha);
    if (!isfinite(sys->beta) || !(sys->beta > 0.0))
        return fail(msg, len, "beta must be finite and > 0, got %g", sys->beta);
    if (!isfinite(sys->repulsion) || sys->repulsion < 0.0 ||
        (sys->repulsion > 0.0 && !(sys->repulsion_length > 0.0 && isfinite(sys->repulsion_length))))
        return fail(msg, len, "repulsion must be finite and >= 0 with a length > 0, got %g",
                    sys->repulsion);
    if (!isfinite(omega) || omega == 0.0)
        return fail(msg, len, "omega must be finite and nonzero, got %g", omega);
    size_t n = sys->n;
    for (size_t k = 0; k < 2 * n; k++)
        if (!isfinite(rho[k]))
            return fail(msg, len, "rho has a non-finite entry at agent %g", (double)(k / 2));
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double w = sys->weight[i * n + j], t = sys->tau[i * n + j];
            if (i != j && (!isfinite(w) || w < 0.0))
                return fail(msg, len, "weight of row %g is negative or not finite", (double)i);
            if (i != j && (!isfinite(t) || t < 0.0))
                return fail(msg, len, "delay of row %g is negative or not finite", (double)i);
        }
    size_t pi, pj;
    if (sys->repulsion > 0.0 && ds__wave_repulsion_singular(sys, rho, omega, &pi, &pj)) {
        if (msg && len)
            snprintf(msg, len,
                     "repulsion: agents %zu and %zu at distance 0, where the Morse force has no "
                     "derivative: no linearisation",
                     pi, pj);
        return DS_ERR_INVALID;
    }
    return ds__wave_signal_check(sys, rho, omega, msg, len);
}

/* For Re lambda >= s and Delta(lambda) v = 0, take i with |v_i| largest: the row gives
 * sigma_min(P_i(lambda)) |v_i| <= sum_j W_ij e^{-s tau_ij} |v_i|, and
 * sigma_min(P_i) >= |lambda|^2 - |B_i| |lambda| - |C_i| (Frobenius norms bound the spectral ones),
 * so |lambda| <= (|B_i| + sqrt(|B_i|^2 + 4 (|C_i| + e_i))) / 2 for some i. */
double ds__wave_bound(const ds_wave_system *sys, const double *rho, double omega, double s) {
    size_t n = sys->n;
    double R = 0.0;
    for (size_t i = 0; i < n; i++) {
        double B[4], C[4], nb = 0.0, nc = 0.0, e = 0.0;
        ds__wave_diag_parts(sys, rho, omega, i, B, C);
        for (int k = 0; k < 4; k++) {
            nb += B[k] * B[k];
            nc += C[k] * C[k];
        }
        nb = sqrt(nb);
        nc = sqrt(nc);
        if (sys->repulsion > 0.0) { /* |C_i - sum Dh_ij| <= |C_i| + rd; the pairs' ro */
            double rd, ro;
            ds__wave_repulsion_norms(sys, rho, omega, i, s, &rd, &ro);
            nc += rd;
            e += ro;
        }
        if (ds__wave_signal_on(sys)) { /* the same for the signal's terms */
            double sd, so;
            ds__wave_signal_norms(sys, rho, omega, i, s, &sd, &so);
            nc += sd;
            e += so;
        }
        for (size_t j = 0; j < n; j++)
            if (j != i)
                e += sys->weight[i * n + j] * exp(-s * sys->tau[i * n + j]);
        R = fmax(R, 0.5 * (nb + sqrt(nb * nb + 4.0 * (nc + e))));
    }
    return R;
}

double ds__wave_tau_max(const ds_wave_system *sys) {
    double t = 0.0;
    for (size_t i = 0; i < sys->n; i++)
        for (size_t j = 0; j < sys->n; j++)
            if (i != j && sys->weight[i * sys->n + j] > 0.0)
                t = fmax(t, sys->tau[i * sys->n + j]);
    return t;
}
