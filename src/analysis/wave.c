/*
 * wave.c - the rotating wave's system of one delay realisation (docs/analysis.md, "Rotating
 * waves"): its weights and delays built from ds_params or a swarm exactly as the simulator
 * couples, and the co-rotating residual with its exact Jacobian.
 *
 * Conventions: rho is n*2 (x, y) row-major, J the rotation by +pi/2 (J (x, y) = (-y, x)), R(t)
 * the rotation by t. The residual of agent i is
 *   g_i = omega^2 rho_i + (alpha - beta omega^2 |rho_i|^2) omega J rho_i
 *         - sum_j W_ij (rho_i - Q_ij rho_j) + (1/N) sum_j h(d_ij),   Q_ij = R(-omega tau_ij),
 * h(d) = f(|d|) d / |d|, f(s) = (C_r / l_r) e^(-s / l_r), h(0) = 0, d_ij = rho_i - rho_j or
 * rho_i - Q_ij rho_j (delayed repulsion). Its derivative: d g_i / d rho_i = (omega^2 - S_i) I +
 * omega (alpha - beta omega^2 |rho_i|^2) J - 2 beta omega^3 (J rho_i) rho_i^T + sum_j Dh_ij,
 * d g_i / d rho_j = W_ij Q_ij - Dh_ij P_ij (P = I or Q), d g_i / d omega = 2 omega rho_i +
 * (alpha - 3 beta omega^2 |rho_i|^2) J rho_i - sum_j W_ij tau_ij J Q_ij rho_j (+ the delayed
 * repulsion's Dh_ij tau_ij J Q_ij rho_j), with Dh = f/s (I - u u^T) + f'(s) u u^T, u = d / s.
 * With a finite signal speed tau_ij is solved per link from tau0_ij = sys->tau (wave_signal.c)
 * and signal_rows adds its derivatives.
 * Errors: DS_ERR_INVALID for NULL arguments or a system without agents; the library never
 * prints.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_find.h"
#include "wave_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- the system of a realisation */

/* What has no rotating wave, or is not solved here: DS_OK or the field and a reason. */
static ds_status refuse(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    ds_param_id id = DS_PARAM_NONE;
    const char *why = NULL;
    if (p->switch_rate > 0.0) {
        id = DS_PARAM_SWITCH_RATE;
        why = "switching delays have no rotating wave (the delays change in time)";
    } else if (p->modulation_eps != 0.0) {
        id = DS_PARAM_MODULATION;
        why = "modulated delays have no rotating wave (the delays change in time)";
    } else if (p->noise > 0.0) {
        id = DS_PARAM_NOISE;
        why = "a noisy run has no rotating wave";
    }
    if (!why)
        return DS_OK;
    if (field)
        *field = id;
    return ds__say(msg, len, DS_ERR_INVALID, "%s", why);
}

/* The delay with which i hears j, as the swarm's tau_of (swarm.c) draws it. */
double ds__wave_tau_of(const ds_params *p, size_t i, size_t j) {
    if (i == j)
        return 0.0;
    if (p->delay.kind == DS_DELAY_MATRIX)
        return p->delay_matrix[i * p->n + j];
    if (p->asymmetric_draws == 2)
        return ds_delay_dist_sample_receiver(&p->delay, p->delay_seed, i);
    if (p->asymmetric_draws)
        return ds_delay_dist_sample_directed(&p->delay, p->delay_seed, i, j);
    return ds_delay_dist_sample_pair(&p->delay, p->delay_seed, i, j);
}

/* Weights from the adjacency (in W) and the normalisation, in place. */
static void normalise(const ds_params *p, double *W) {
    const size_t n = p->n;
    for (size_t i = 0; i < n; i++) {
        double k = 0.0;
        W[i * n + i] = 0.0;
        for (size_t j = 0; j < n; j++)
            k += W[i * n + j];
        double c =
            p->normalize == DS_NORMALIZE_DEGREE ? (k > 0.0 ? p->a / k : 0.0) : p->a / (double)n;
        for (size_t j = 0; j < n; j++)
            W[i * n + j] *= c;
    }
}

static ds_status build(const ds_params *p, const ds_swarm *s, ds_wave_system *out,
                       ds_param_id *field, char *msg, size_t len) {
    memset(out, 0, sizeof *out);
    ds_status st = ds_params_check_field(p, field, msg, len);
    if (st != DS_OK || (st = refuse(p, field, msg, len)) != DS_OK)
        return st;
    const size_t n = p->n;
    double *W = malloc(n * n * sizeof *W), *T = malloc(n * n * sizeof *T);
    if (!W || !T) {
        free(W);
        free(T);
        return ds__say(msg, len, DS_ERR_NOMEM, "no memory for the %zu x %zu wave system", n, n);
    }
    if ((st = ds_params_adjacency(p, W, msg, len)) != DS_OK) {
        free(W);
        free(T);
        if (field)
            *field = DS_PARAM_GRAPH;
        return st;
    }
    normalise(p, W);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            T[i * n + j] = s ? ds_swarm_delay(s, i, j) : ds__wave_tau_of(p, i, j);
    *out = (ds_wave_system){.n = n,
                            .alpha = p->alpha,
                            .beta = p->beta,
                            .weight = W,
                            .tau = T,
                            .repulsion = p->repulsion,
                            .repulsion_length = p->repulsion_length,
                            .repulsion_delayed = p->repulsion_delayed,
                            .signal_speed = p->signal_speed,
                            .signal_explicit = p->signal_explicit,
                            .signal_range = p->signal_range};
    return DS_OK;
}

ds_status ds_wave_system_from_params(const ds_params *p, ds_wave_system *out, ds_param_id *field,
                                     char *msg, size_t msg_len) {
    if (!p || !out)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no parameters or no output");
    return build(p, NULL, out, field, msg, msg_len);
}

ds_status ds_wave_system_from_swarm(const ds_swarm *s, ds_wave_system *out, char *msg,
                                    size_t msg_len) {
    if (!s || !out)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no swarm or no output");
    return build(ds_swarm_params(s), s, out, NULL, msg, msg_len);
}

void ds_wave_system_release(ds_wave_system *sys) {
    if (!sys)
        return;
    free((void *)sys->weight);
    free((void *)sys->tau);
    memset(sys, 0, sizeof *sys);
}

/* ---------------------------------------------------------------- residual and Jacobian */

ds_status ds_wave_equations(const ds_wave_system *sys, const double *rho, double omega, double *g) {
    if (!sys || !rho || !g || sys->n < 1 || !sys->weight || !sys->tau)
        return DS_ERR_INVALID;
    ds_status st = ds__wave_signal_check(sys, rho, omega, NULL, 0);
    if (st != DS_OK)
        return st;
    const size_t n = sys->n;
    const double w2 = omega * omega;
    for (size_t i = 0; i < n; i++) {
        const double x = rho[2 * i], y = rho[2 * i + 1];
        const double prop = (sys->alpha - sys->beta * w2 * (x * x + y * y)) * omega;
        double gx = w2 * x - prop * y, gy = w2 * y + prop * x;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            const double Wij = sys->weight[i * n + j], t = ds__wave_delay(sys, rho, omega, i, j);
            const double c = cos(omega * t), sn = sin(omega * t);
            const double xj = rho[2 * j], yj = rho[2 * j + 1];
            const double qx = c * xj + sn * yj, qy = -sn * xj + c * yj; /* R(-omega t) rho_j */
            gx -= Wij * (x - qx);
            gy -= Wij * (y - qy);
            if (sys->repulsion > 0.0) {
                const double d[2] = {x - (sys->repulsion_delayed ? qx : xj),
                                     y - (sys->repulsion_delayed ? qy : yj)};
                double h[2];
                ds__wave_morse(sys, d, h, NULL);
                gx += h[0];
                gy += h[1];
            }
        }
        g[2 * i] = gx;
        g[2 * i + 1] = gy;
    }
    return DS_OK;
}

/* The signal's terms of link i <- j at its delay t (wave_signal.c): g_i holds W_ij Q rho_j with
 * d(Q rho_j)/d tau = -omega e, e = J Q rho_j, and d tau = kappa (u . d rho_i - u^T Q d rho_j +
 * tau (u . e) d omega) (explicit: kappa u . (d rho_i - d rho_j)); so, with E = W_ij omega kappa
 * e u^T, d g_i / d rho_i -= E, d g_i / d rho_j += E Q (explicit: E), d g_i / d omega -=
 * W_ij omega kappa tau (u . e) e. Added to the row block after the rest. */
static void signal_rows(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                        size_t j, double t, double *r0, double *r1) {
    const size_t n = sys->n, m = 2 * n + 1;
    ds__wave_link l;
    ds__wave_link_at(sys, rho, omega, i, j, t, &l);
    const double k = sys->weight[i * n + j] * omega * l.kappa;
    const int ex = sys->signal_explicit;
    const double uq[2] = {ex ? l.u[0] : l.u[0] * l.cs - l.u[1] * l.sn,
                          ex ? l.u[1] : l.u[0] * l.sn + l.u[1] * l.cs}; /* u^T Q */
    double *row[2] = {r0, r1};
    for (int a = 0; a < 2; a++) {
        row[a][2 * i] -= k * l.e[a] * l.u[0];
        row[a][2 * i + 1] -= k * l.e[a] * l.u[1];
        row[a][2 * j] += k * l.e[a] * uq[0];
        row[a][2 * j + 1] += k * l.e[a] * uq[1];
        if (!ex)
            row[a][m - 1] -= k * t * (l.u[0] * l.e[0] + l.u[1] * l.e[1]) * l.e[a];
    }
}

/* Row block of agent i (rows 2i, 2i + 1 of the 2n x (2n + 1) matrix, zeroed by the caller). */
static void jac_rows(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                     double *r0, double *r1) {
    const size_t n = sys->n, m = 2 * n + 1;
    const double w2 = omega * omega, x = rho[2 * i], y = rho[2 * i + 1], q2 = x * x + y * y;
    const double be = sys->beta, pr = omega * (sys->alpha - be * w2 * q2);
    double S = 0.0, dwx = 2.0 * omega * x, dwy = 2.0 * omega * y;
    const double pw = sys->alpha - 3.0 * be * w2 * q2; /* d (prop) / d omega */
    dwx += -pw * y;
    dwy += pw * x;
    /* Self-propulsion: pr J - 2 beta omega^3 (J rho) rho^T; J rho = (-y, x). */
    const double k = 2.0 * be * w2 * omega;
    double a00 = w2 + k * y * x, a01 = -pr + k * y * y, a10 = pr - k * x * x, a11 = w2 - k * x * y;
    for (size_t j = 0; j < n; j++) {
        if (j == i)
            continue;
        const double Wij = sys->weight[i * n + j], t = ds__wave_delay(sys, rho, omega, i, j);
        const double c = cos(omega * t), sn = sin(omega * t), xj = rho[2 * j], yj = rho[2 * j + 1];
        const double qx = c * xj + sn * yj, qy = -sn * xj + c * yj;
        S += Wij;
        /* W Q, Q = [[c, s], [-s, c]]; d(Q rho_j)/d omega = -t J Q rho_j = t (qy, -qx). */
        double b00 = Wij * c, b01 = Wij * sn, b10 = -Wij * sn, b11 = Wij * c;
        dwx += Wij * t * qy;
        dwy -= Wij * t * qx;
        if (sys->repulsion > 0.0) {
            const int del = sys->repulsion_delayed;
            const double d[2] = {x - (del ? qx : xj), y - (del ? qy : yj)};
            double h[2], D[4];
            ds__wave_morse(sys, d, h, D);
            a00 += D[0];
            a01 += D[1];
            a10 += D[2];
            a11 += D[3];
            if (del) { /* -D Q and D (-(dQ/dw) rho_j) = -D t (qy, -qx) */
                b00 -= D[0] * c - D[1] * sn;
                b01 -= D[0] * sn + D[1] * c;
                b10 -= D[2] * c - D[3] * sn;
                b11 -= D[2] * sn + D[3] * c;
                dwx -= t * (D[0] * qy - D[1] * qx);
                dwy -= t * (D[2] * qy - D[3] * qx);
            } else {
                b00 -= D[0];
                b01 -= D[1];
                b10 -= D[2];
                b11 -= D[3];
            }
        }
        r0[2 * j] = b00;
        r0[2 * j + 1] = b01;
        r1[2 * j] = b10;
        r1[2 * j + 1] = b11;
        if (ds__wave_signal_on(sys) && Wij != 0.0)
            signal_rows(sys, rho, omega, i, j, t, r0, r1);
    }
    r0[2 * i] += a00 - S; /* += the signal's terms */
    r0[2 * i + 1] += a01;
    r1[2 * i] += a10;
    r1[2 * i + 1] += a11 - S;
    r0[m - 1] += dwx;
    r1[m - 1] += dwy;
}

ds_status ds_wave_jacobian(const ds_wave_system *sys, const double *rho, double omega,
                           double *jac) {
    if (!sys || !rho || !jac || sys->n < 1 || !sys->weight || !sys->tau)
        return DS_ERR_INVALID;
    const size_t n = sys->n, m = 2 * n + 1;
    ds_status st = ds__wave_signal_check(sys, rho, omega, NULL, 0);
    if (st != DS_OK)
        return st;
    memset(jac, 0, 2 * n * m * sizeof *jac);
    for (size_t i = 0; i < n; i++)
        jac_rows(sys, rho, omega, i, jac + 2 * i * m, jac + (2 * i + 1) * m);
    return DS_OK;
}
