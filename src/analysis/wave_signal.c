/*
 * wave_signal.c - the finite signal speed of the rotating-wave analysis (docs/analysis.md,
 * "Rotating waves", "A finite signal speed"): on the wave r_i(t) = c + R(omega t) rho_i the
 * delay of the link i <- j is time-independent,
 *
 *   tau_ij = tau0_ij + |rho_i - R(-omega tau_ij) rho_j| / c     (reception-time model),
 *   tau_ij = tau0_ij + |rho_i - rho_j| / c                      (explicit model),
 *
 * tau0_ij = sys->tau. The reception-time delay is the root of F(t) = t - tau0 - |d(t)| / c,
 * d(t) = rho_i - R(-omega t) rho_j, with F'(t) = 1 - omega u.e / c >= 1 - |omega rho_j| / c
 * (u = d / |d|, e = J R(-omega t) rho_j): F increases while |omega rho_j| < c, and its root lies
 * in [tau0, tau0 + (|rho_i| + |rho_j|) / c]; Newton inside that bracket, bisecting where a step
 * would leave it. Implicit differentiation gives
 *
 *   d tau = kappa (u . d rho_i - (Q^T u) . d rho_j + tau (u . e) d omega),
 *   kappa = 1 / (c - omega u . e)   (explicit: kappa = 1 / c, u = (rho_i - rho_j) / |.|, and
 *                                    d tau = kappa u . (d rho_i - d rho_j), no d omega),
 *
 * and the linearisation about the wave, r_j(t - tau - delta tau) ~ r_j(t - tau) -
 * v_j(t - tau) delta tau with v_j(t - tau) = omega R(omega t) e, adds in the co-rotating frame
 * -W_ij omega e delta tau_ij, delta tau_ij = kappa (u . x_i(t) - u . Q x_j(t - tau)) (explicit:
 * kappa u . (x_i(t) - x_j(t))): with E_ij = W_ij omega kappa e u^T,
 *
 *   Delta_ii += sum_j E_ij,   Delta_ij -= E_ij Q_ij e^{-lambda tau_ij}   (explicit: -= E_ij),
 *
 * the delays of the linear DDE unchanged (0 and tau_ij), Delta(0) = -dg/drho as without.
 * A link at d = 0 contributes u = 0 (the simulator's delay there is tau0, |d| has no derivative:
 * the spectrum refuses such a wave). Nothing here allocates but ds__wave_signal_resolve.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_impl.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define SOLVE_ITERS 200

int ds__wave_signal_on(const ds_wave_system *sys) {
    return isfinite(sys->signal_speed) && sys->signal_speed > 0.0;
}

/* d(t) = rho_i - R(-omega t) rho_j into d, R(-omega t) rho_j into q; |d|. */
static double dist_at(const double *ri, const double *rj, double omega, double t, double d[2],
                      double q[2]) {
    const double cs = cos(omega * t), sn = sin(omega * t);
    q[0] = cs * rj[0] + sn * rj[1];
    q[1] = -sn * rj[0] + cs * rj[1];
    d[0] = ri[0] - q[0];
    d[1] = ri[1] - q[1];
    return hypot(d[0], d[1]);
}

double ds__wave_signal_solve(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                             size_t j) {
    const double tau0 = sys->tau[i * sys->n + j], c = sys->signal_speed;
    const double *ri = rho + 2 * i, *rj = rho + 2 * j;
    if (sys->signal_explicit)
        return tau0 + hypot(ri[0] - rj[0], ri[1] - rj[1]) / c;
    double lo = tau0, hi = tau0 + (hypot(ri[0], ri[1]) + hypot(rj[0], rj[1])) / c, d[2], q[2];
    double t = tau0 + dist_at(ri, rj, omega, tau0, d, q) / c; /* one fixed-point step */
    for (int k = 0; k < SOLVE_ITERS; k++) {
        const double r = dist_at(ri, rj, omega, t, d, q), F = t - tau0 - r / c;
        if (F == 0.0)
            return t;
        if (F > 0.0)
            hi = t;
        else
            lo = t;
        /* u . e with e = J q = (-q1, q0) */
        const double ue = r > 0.0 ? (-d[0] * q[1] + d[1] * q[0]) / r : 0.0;
        double tn = t - F / (1.0 - omega * ue / c);
        if (!(tn >= lo && tn <= hi))
            tn = 0.5 * (lo + hi);
        if (fabs(tn - t) <= 4.0 * DBL_EPSILON * (1.0 + fabs(t)) || hi - lo <= DBL_EPSILON * hi)
            return tn;
        t = tn;
    }
    return t;
}

void ds__wave_link_at(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                      size_t j, double tau, ds__wave_link *l) {
    const double *ri = rho + 2 * i, *rj = rho + 2 * j;
    double d[2];
    l->tau = tau;
    l->cs = cos(omega * tau);
    l->sn = sin(omega * tau);
    l->q[0] = l->cs * rj[0] + l->sn * rj[1];
    l->q[1] = -l->sn * rj[0] + l->cs * rj[1];
    l->e[0] = -l->q[1];
    l->e[1] = l->q[0];
    const int ex = sys->signal_explicit;
    d[0] = ri[0] - (ex ? rj[0] : l->q[0]);
    d[1] = ri[1] - (ex ? rj[1] : l->q[1]);
    l->dist = hypot(d[0], d[1]);
    l->u[0] = l->dist > 0.0 ? d[0] / l->dist : 0.0;
    l->u[1] = l->dist > 0.0 ? d[1] / l->dist : 0.0;
    const double c = sys->signal_speed;
    l->kappa = ex ? 1.0 / c : 1.0 / (c - omega * (l->u[0] * l->e[0] + l->u[1] * l->e[1]));
}

ds_status ds__wave_signal_check(const ds_wave_system *sys, const double *rho, double omega,
                                char *msg, size_t len) {
    if (!ds__wave_signal_on(sys))
        return DS_OK;
    if (sys->repulsion > 0.0 && sys->repulsion_delayed) {
        if (msg && len)
            snprintf(msg, len,
                     "a finite signal speed cannot be combined with the delayed "
                     "repulsion");
        return DS_ERR_INVALID;
    }
    if (sys->signal_explicit)
        return DS_OK;
    const size_t n = sys->n;
    for (size_t j = 0; j < n; j++) {
        int heard = 0;
        for (size_t i = 0; i < n && !heard; i++)
            heard = i != j && sys->weight[i * n + j] > 0.0;
        const double v = fabs(omega) * hypot(rho[2 * j], rho[2 * j + 1]);
        if (heard && !(v < sys->signal_speed)) {
            if (msg && len)
                snprintf(msg, len,
                         "signal speed: agent %zu moves at |omega rho| = %.6g >= c = %.6g: the "
                         "delays it is heard with have no unique solution",
                         j, v, sys->signal_speed);
            return DS_ERR_RANGE;
        }
    }
    return DS_OK;
}

ds_status ds__wave_signal_resolve(const ds_wave_system *sys, const double *rho, double omega,
                                  ds_wave_system *eff, double **tau, char *msg, size_t len) {
    *eff = *sys;
    *tau = NULL;
    if (!ds__wave_signal_on(sys))
        return DS_OK;
    ds_status st = ds__wave_signal_check(sys, rho, omega, msg, len);
    if (st != DS_OK)
        return st;
    const size_t n = sys->n;
    double *T = malloc(n * n * sizeof *T);
    if (!T) {
        if (msg && len)
            snprintf(msg, len, "out of memory");
        return DS_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            T[i * n + j] = i == j ? 0.0 : ds__wave_signal_solve(sys, rho, omega, i, j);
    eff->tau = T;
    *tau = T;
    return DS_OK;
}

int ds__wave_signal_singular(const ds_wave_system *eff, const double *rho, double omega, size_t *pi,
                             size_t *pj) {
    const size_t n = eff->n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            if (j == i || !(eff->weight[i * n + j] > 0.0))
                continue;
            ds__wave_link l;
            ds__wave_link_at(eff, rho, omega, i, j, eff->tau[i * n + j], &l);
            const double scale =
                hypot(rho[2 * i], rho[2 * i + 1]) + hypot(rho[2 * j], rho[2 * j + 1]);
            if (l.dist <= 1e-12 * scale) {
                *pi = i;
                *pj = j;
                return 1;
            }
        }
    return 0;
}

void ds__wave_signal_add(const ds_wave_system *eff, const double *rho, double omega,
                         const double *rot, double _Complex lambda, double _Complex *delta,
                         double _Complex *ddelta) {
    const size_t n = eff->n, m = 2 * n;
    const int ex = eff->signal_explicit;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            const double w = eff->weight[i * n + j];
            if (j == i || w == 0.0)
                continue;
            const double tau = eff->tau[i * n + j];
            ds__wave_link l;
            ds__wave_link_at(eff, rho, omega, i, j, tau, &l);
            const double cs = rot ? rot[2 * (i * n + j)] : l.cs;
            const double sn = rot ? rot[2 * (i * n + j) + 1] : l.sn;
            /* E = w omega kappa e u^T; E Q with Q = [[cs, sn], [-sn, cs]]: u^T Q = (u0 cs - u1 sn,
             * u0 sn + u1 cs) */
            const double k = w * omega * l.kappa;
            const double uq[2] = {ex ? l.u[0] : l.u[0] * cs - l.u[1] * sn,
                                  ex ? l.u[1] : l.u[0] * sn + l.u[1] * cs};
            const double _Complex z = ex ? 1.0 : cexp(-lambda * tau), dz = ex ? 0.0 : -tau * z;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    const size_t ii = (2 * i + (size_t)a) * m + 2 * i + (size_t)b;
                    const size_t ij = (2 * i + (size_t)a) * m + 2 * j + (size_t)b;
                    const double E = k * l.e[a] * l.u[b], EQ = k * l.e[a] * uq[b];
                    if (delta) {
                        delta[ii] += E;
                        delta[ij] -= EQ * z;
                    }
                    if (ddelta)
                        ddelta[ij] -= EQ * dz;
                }
        }
}

void ds__wave_signal_norms(const ds_wave_system *eff, const double *rho, double omega, size_t i,
                           double s, double *diag, double *off) {
    const size_t n = eff->n;
    const int ex = eff->signal_explicit;
    double S[4] = {0.0, 0.0, 0.0, 0.0};
    *off = 0.0;
    for (size_t j = 0; j < n; j++) {
        const double w = eff->weight[i * n + j];
        if (j == i || w == 0.0)
            continue;
        ds__wave_link l;
        ds__wave_link_at(eff, rho, omega, i, j, eff->tau[i * n + j], &l);
        const double k = w * omega * l.kappa;
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++)
                S[2 * a + b] += k * l.e[a] * l.u[b];
        /* |E Q e^{-lambda tau}|_F = |k| |e| |u| e^{-Re lambda tau} <= |k| |e| e^{-s tau} */
        const double f = fabs(k) * hypot(l.e[0], l.e[1]) * hypot(l.u[0], l.u[1]);
        *off += ex ? f : f * exp(-s * l.tau);
    }
    *diag = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2] + S[3] * S[3]);
}

double ds__wave_delay(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                      size_t j) {
    return ds__wave_signal_on(sys) ? ds__wave_signal_solve(sys, rho, omega, i, j)
                                   : sys->tau[i * sys->n + j];
}
