/*
 * meanfield.c - the mean-field DDE of the centre of mass, Eq. (mean_field) of the paper,
 *
 *   R'' = (1 - |R'|^2) R' - a (R(t) - int rho(tau) R(t - tau) dtau),
 *
 * integrated by Heun's method, and its closed-form translating and rotating states.
 *
 * The distributed delay is a product quadrature on the step grid: R is taken piecewise linear
 * between grid points (second order, like Heun), so int rho(tau) R(t_k - tau) dtau =
 * sum_j w_j R_{k-j} with w_j = int rho(tau) hat_j(tau) dtau, computed once from the mass and
 * the first moment of the law on each cell (ds__delay_cell, for every law); a jump or a kink of
 * the density inside a cell (a truncation bound, the ends of a uniform law, an empirical law's
 * samples) is then integrated exactly. The weights are renormalised to sum
 * to 1 so that every constant R is an exact equilibrium of the discrete scheme, as of the DDE.
 * The j = 0 term at the predicted time uses the predicted position, so short delays need no
 * unwritten history.
 *
 * The stored trajectory is written to HDF5 by io/meanfield_h5.c.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "meanfield_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

ds_meanfield_params ds_meanfield_params_default(void) {
    ds_meanfield_params p = {.a = 2.0,
                             .delay = ds_delay_dist_default(),
                             .dt = 0.01,
                             .r0 = {0.0, 0.0},
                             .v0 = {0.1, 0.0},
                             .history = DS_HISTORY_CONSTANT,
                             .swirl = 0.0,
                             .tail = 1e-13,
                             .window_t1 = -1.0,
                             .window_t2 = -1.0,
                             .max_memory = (size_t)1 << 30};
    return p;
}

static ds_status make_weights(ds_meanfield *m) {
    const ds_delay_dist *d = &m->p.delay;
    double dt = m->p.dt, lo, hi;
    ds__support(d, m->p.tail, &lo, &hi);
    size_t jhi = (size_t)ceil(hi / dt) + 1;
    m->nw = jhi + 1;
    m->w = calloc(m->nw, sizeof *m->w);
    if (!m->w)
        return DS_ERR_NOMEM;
    if (lo == hi) {
        double x = lo / dt;
        size_t j = (size_t)floor(x);
        double f = x - (double)j;
        m->w[j] += 1.0 - f;
        m->w[j + 1] += f;
        return DS_OK;
    }
    double sum = 0.0;
    for (size_t j = (size_t)floor(lo / dt); j < jhi; j++) {
        double c = fmax((double)j * dt, lo), e = fmin((double)(j + 1) * dt, hi);
        if (!(e > c))
            continue;
        double mass, m1; /* int_c^e rho, int_c^e tau rho */
        ds__delay_cell(d, c, e, &mass, &m1);
        double t0 = (double)j * dt;
        m->w[j] += ((t0 + dt) * mass - m1) / dt;
        m->w[j + 1] += (m1 - t0 * mass) / dt;
    }
    for (size_t j = 0; j < m->nw; j++)
        sum += m->w[j];
    if (!(sum > 0.0))
        return DS_ERR_INVALID;
    for (size_t j = 0; j < m->nw; j++)
        m->w[j] /= sum;
    return DS_OK;
}

static ds_status mf_fail(ds_param_id *field, char *msg, size_t len, ds_param_id id, const char *fmt,
                         double v) {
    if (field)
        *field = id;
    if (msg && len)
        snprintf(msg, len, fmt, v);
    return DS_ERR_INVALID;
}

/* Bytes of the stored trajectory and of the weights, in doubles (nothing converted). */
static void mf_bytes(const ds_meanfield_params *p, double t_end, double *traj, double *weights) {
    double lo, hi;
    ds__support(&p->delay, p->tail, &lo, &hi);
    *traj = (floor(t_end / p->dt + 0.5) + 1.0) * 4.0 * sizeof(double);
    *weights = (hi / p->dt + 4.0) * sizeof(double);
}

ds_status ds_meanfield_check(const ds_meanfield_params *p, double t_end, ds_param_id *field,
                             char *msg, size_t msg_len) {
    if (field)
        *field = DS_PARAM_NONE;
    if (msg && msg_len)
        msg[0] = '\0';
    if (!p)
        return mf_fail(field, msg, msg_len, DS_PARAM_NONE, "no parameters%.0f", 0.0);
    if (!isfinite(p->a) || p->a < 0.0)
        return mf_fail(field, msg, msg_len, DS_PARAM_A,
                       "the coupling must be finite and >= 0, got %g", p->a);
    if (!isfinite(p->dt) || !(p->dt > 0.0))
        return mf_fail(field, msg, msg_len, DS_PARAM_DT, "the step must be finite and > 0, got %g",
                       p->dt);
    if (p->delay.kind == DS_DELAY_MATRIX)
        return mf_fail(field, msg, msg_len, DS_PARAM_DELAY_KIND,
                       "a delay matrix has no mean field%.0f", 0.0);
    if (ds__plane_location(&p->delay) && ds_delay_dist_check(&p->delay) != DS_OK)
        return mf_fail(field, msg, msg_len, DS_PARAM_MU,
                       "mu = %g does not give a valid delay distribution with this sigma and "
                       "truncation",
                       p->delay.mu);
    if (ds_delay_dist_check_field(&p->delay, field, msg, msg_len) != DS_OK)
        return DS_ERR_INVALID;
    if (p->history != DS_HISTORY_CONSTANT && p->history != DS_HISTORY_LINEAR)
        return mf_fail(field, msg, msg_len, DS_PARAM_HISTORY, "must be constant or linear%.0f",
                       0.0);
    if (!isfinite(p->r0[0]) || !isfinite(p->r0[1]) || !isfinite(p->v0[0]) || !isfinite(p->v0[1]) ||
        !isfinite(p->swirl) || !(p->tail > 0.0 && p->tail < 0.01))
        return mf_fail(field, msg, msg_len, DS_PARAM_NONE,
                       "r0, v0 and swirl must be finite and tail in (0, 0.01), got tail %g",
                       p->tail);
    /* Between 1 and DS_MAX_STEPS steps, as for a swarm run: every count below converts. */
    double steps = isfinite(t_end) ? floor(t_end / p->dt + 0.5) : INFINITY;
    if (!(t_end > 0.0) || !(steps >= 1.0 && steps <= DS_MAX_STEPS))
        return mf_fail(field, msg, msg_len, DS_PARAM_T_END,
                       "must be > 0 and give between 1 and 2^52 steps of dt, got %g", t_end);
    if (isnan(p->window_t1) || isnan(p->window_t2) || p->window_t2 > t_end ||
        (p->window_t1 >= 0.0 && p->window_t2 >= 0.0 && !(p->window_t1 < p->window_t2)))
        return mf_fail(field, msg, msg_len, DS_PARAM_WINDOW, "needs 0 <= t1 < t2 <= t_end (%g)",
                       t_end);
    double traj, weights;
    mf_bytes(p, t_end, &traj, &weights);
    if (weights > (double)p->max_memory / 2.0) {
        /* The delay itself is too long for its weights at this step: blamed on the delay if it
         * would be even at the default dt 0.01, else on dt. */
        double at_default = weights * p->dt / 0.01;
        int gauss = ds__plane_location(&p->delay);
        ds_param_id id = at_default <= (double)p->max_memory / 2.0              ? DS_PARAM_DT
                         : !gauss                                               ? DS_PARAM_DELAY_LAW
                         : p->delay.sigma > 0.0 && p->delay.sigma > p->delay.mu ? DS_PARAM_SIGMA
                                                                                : DS_PARAM_MU;
        double v = id == DS_PARAM_DT      ? p->dt
                   : id == DS_PARAM_SIGMA ? p->delay.sigma
                   : id == DS_PARAM_MU    ? p->delay.mu
                                          : ds_delay_dist_mean(&p->delay);
        mf_fail(field, msg, msg_len, id,
                "%g makes the delay weights alone exceed half the memory limit", v);
        return DS_ERR_TOO_BIG;
    }
    if (traj + weights > (double)p->max_memory) {
        mf_fail(field, msg, msg_len, DS_PARAM_T_END,
                "%g: the trajectory would exceed the memory limit; raise dt or lower t_end", t_end);
        return DS_ERR_TOO_BIG;
    }
    return DS_OK;
}

ds_status ds_meanfield_create(const ds_meanfield_params *p, double t_end, ds_meanfield **out) {
    ds_status st = DS_OK;
    ds_meanfield *m = NULL;
    if (!out || !p) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    st = ds_meanfield_check(p, t_end, NULL, NULL, 0);
    if (st != DS_OK) {
        goto cleanup;
    }
    double steps = floor(t_end / p->dt + 0.5); /* in [1, DS_MAX_STEPS]: checked */
    m = calloc(1, sizeof *m);
    if (!m) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    m->p = *p;
    if (p->delay.kind == DS_DELAY_EMPIRICAL) {
        /* nsamples >= 2 finite values: ds_delay_dist_check; the law outlives the caller's. */
        m->samples = malloc(p->delay.nsamples * sizeof *m->samples);
        if (!m->samples) {
            st = DS_ERR_NOMEM;
            goto cleanup;
        }
        memcpy(m->samples, p->delay.samples, p->delay.nsamples * sizeof *m->samples);
        m->p.delay.samples = m->samples;
    }
    m->cap = (size_t)steps + 1;
    m->R = malloc(2 * m->cap * sizeof *m->R);
    m->V = malloc(2 * m->cap * sizeof *m->V);
    if (!m->R || !m->V) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    st = make_weights(m);
    if (st != DS_OK)
        goto cleanup;
    m->R[0] = p->r0[0];
    m->R[1] = p->r0[1];
    m->V[0] = p->v0[0];
    m->V[1] = p->v0[1];
    m->count = 1;
cleanup:
    if (st != DS_OK) {
        ds_meanfield_free(m);
        m = NULL;
    }
    if (out)
        *out = m;
    return st;
}

void ds_meanfield_free(ds_meanfield *m) {
    if (!m)
        return;
    free(m->w);
    free(m->samples);
    free(m->R);
    free(m->V);
    free(m);
}

/* R at grid index k (negative: the history). */
static void position(const ds_meanfield *m, long long k, double out[2]) {
    if (k >= 0) {
        out[0] = m->R[2 * k];
        out[1] = m->R[2 * k + 1];
        return;
    }
    double t = (double)k * m->p.dt, lin = m->p.history == DS_HISTORY_LINEAR ? t : 0.0;
    out[0] = m->p.r0[0] + lin * m->p.v0[0] + m->p.swirl * sin(t);
    out[1] = m->p.r0[1] + lin * m->p.v0[1] + m->p.swirl * (1.0 - cos(t));
}

/* sum_{j >= 1} w_j R_{k - j}: the part of the delay integral at t_k known before step k. */
static void delayed_sum(const ds_meanfield *m, long long k, double out[2]) {
    out[0] = out[1] = 0.0;
    for (size_t j = 1; j < m->nw; j++) {
        if (m->w[j] == 0.0)
            continue;
        double r[2];
        position(m, k - (long long)j, r);
        out[0] += m->w[j] * r[0];
        out[1] += m->w[j] * r[1];
    }
}

static void accel(const ds_meanfield *m, const double R[2], const double V[2], const double Iq[2],
                  double out[2]) {
    double s = 1.0 - (V[0] * V[0] + V[1] * V[1]);
    for (int c = 0; c < 2; c++)
        out[c] = s * V[c] - m->p.a * (R[c] - Iq[c]);
}

ds_status ds_meanfield_integrate(ds_meanfield *m, ds_stop_reason *reason) {
    return ds_meanfield_integrate_cb(m, NULL, NULL, reason);
}

ds_status ds_meanfield_integrate_cb(ds_meanfield *m, ds_cancel_fn cancel, void *ctx,
                                    ds_stop_reason *reason) {
    if (!m)
        return DS_ERR_INVALID;
    if (m->diverged)
        return DS_ERR_STATE;
    double dt = m->p.dt, w0 = m->w[0];
    while (m->count < m->cap) {
        if (cancel && m->count % DS_MEANFIELD_POLL_STEPS == 0 && cancel(ctx)) {
            if (reason)
                *reason = DS_STOP_INTERRUPTED;
            return DS_OK;
        }
        long long k = (long long)m->count - 1;
        const double *R = &m->R[2 * k], *V = &m->V[2 * k];
        double S[2], Iq[2], a1[2], Rp[2], Vp[2], a2[2];
        delayed_sum(m, k, S);
        for (int c = 0; c < 2; c++)
            Iq[c] = S[c] + w0 * R[c];
        accel(m, R, V, Iq, a1);
        for (int c = 0; c < 2; c++) {
            Rp[c] = R[c] + dt * V[c];
            Vp[c] = V[c] + dt * a1[c];
        }
        delayed_sum(m, k + 1, S);
        for (int c = 0; c < 2; c++)
            Iq[c] = S[c] + w0 * Rp[c];
        accel(m, Rp, Vp, Iq, a2);
        double *Rn = &m->R[2 * (k + 1)], *Vn = &m->V[2 * (k + 1)];
        for (int c = 0; c < 2; c++) {
            Rn[c] = R[c] + 0.5 * dt * (V[c] + Vp[c]);
            Vn[c] = V[c] + 0.5 * dt * (a1[c] + a2[c]);
        }
        if (!isfinite(Rn[0] + Rn[1] + Vn[0] + Vn[1])) {
            m->diverged = 1;
            if (reason)
                *reason = DS_STOP_DIVERGED;
            return DS_OK;
        }
        m->count++;
    }
    if (reason)
        *reason = DS_STOP_FINISHED;
    return DS_OK;
}

size_t ds_meanfield_samples(const ds_meanfield *m, const double **R, const double **V) {
    if (R)
        *R = m->R;
    if (V)
        *V = m->V;
    return m->count;
}

double ds_meanfield_dt(const ds_meanfield *m) {
    return m->p.dt;
}

ds_status ds_meanfield_summarize(const ds_meanfield *m, ds_meanfield_summary *out) {
    if (!m || !out)
        return DS_ERR_INVALID;
    memset(out, 0, sizeof *out);
    double dt = m->p.dt, t_last = (double)(m->count - 1) * dt;
    /* Clamped to the stored run, so that the conversions below are defined. */
    double t1 = m->p.window_t1 >= 0.0 ? fmin(m->p.window_t1, t_last) : 0.8 * t_last;
    double t2 = m->p.window_t2 >= 0.0 ? fmin(m->p.window_t2, t_last) : t_last;
    size_t k1 = (size_t)ceil(t1 / dt - 1e-9), k2 = (size_t)floor(t2 / dt + 1e-9);
    if (k2 >= m->count)
        k2 = m->count - 1;
    if (k1 >= k2)
        return DS_ERR_STATE;
    out->t1 = (double)k1 * dt;
    out->t2 = (double)k2 * dt;
    double n = (double)(k2 - k1 + 1), c[2] = {0, 0}, v[2] = {0, 0}, sp = 0.0;
    for (size_t k = k1; k <= k2; k++) {
        for (int i = 0; i < 2; i++) {
            c[i] += m->R[2 * k + i] / n;
            v[i] += m->V[2 * k + i] / n;
        }
        sp += hypot(m->V[2 * k], m->V[2 * k + 1]) / n;
    }
    /* The spread of |R - Rc| decides whether the orbit is a circle. The frequency is the mean
     * turning rate of the heading of R' (unwrapped), and for a circle the radius is speed /
     * |frequency|: both exact on a circle whatever fraction of a turn the window holds, whereas
     * averages about the window's mean position Rc carry an error of the order of
     * (1 / turns in the window)^2 that no step size removes. */
    double rad = 0.0, rad2 = 0.0, turn = 0.0;
    for (size_t k = k1; k <= k2; k++) {
        double dx = m->R[2 * k] - c[0], dy = m->R[2 * k + 1] - c[1], r = hypot(dx, dy);
        rad += r / n;
        rad2 += r * r / n;
        if (k > k1) {
            const double *v0 = &m->V[2 * (k - 1)], *v1 = &m->V[2 * k];
            turn += atan2(v0[0] * v1[1] - v0[1] * v1[0], v0[0] * v1[0] + v0[1] * v1[1]);
        }
    }
    double freq = turn / (out->t2 - out->t1);
    memcpy(out->center, c, sizeof c);
    memcpy(out->velocity, v, sizeof v);
    out->speed = sp;
    out->radius = rad;
    out->frequency = freq;
    /* Thresholds: at rest means below 1e-3 of the unit self-propulsion speed; translating means
     * the mean velocity carries 99% of the mean speed; rotating means no net drift (10%) and a
     * circle (radius spread under 5%). Anything else is left unclassified. */
    double spread = sqrt(fmax(rad2 - rad * rad, 0.0));
    if (m->diverged)
        out->state = DS_STATE_UNCLASSIFIED;
    else if (sp < 1e-3)
        out->state = DS_STATE_STATIONARY;
    else if (hypot(v[0], v[1]) >= 0.99 * sp)
        out->state = DS_STATE_TRANSLATING;
    else if (hypot(v[0], v[1]) < 0.1 * sp && spread < 0.05 * rad)
        out->state = DS_STATE_ROTATING;
    else
        out->state = DS_STATE_UNCLASSIFIED;
    /* A radius and an angular velocity only describe a rotation. */
    if (out->state == DS_STATE_TRANSLATING || out->state == DS_STATE_STATIONARY)
        out->radius = out->frequency = NAN;
    else if (out->state == DS_STATE_ROTATING && freq != 0.0)
        out->radius = sp / fabs(freq);
    return DS_OK;
}

void ds_meanfield_get_params(const ds_meanfield *m, ds_meanfield_params *out) {
    *out = m->p;
}

/* ---------------------------------------------------------------- closed forms */

double ds_meanfield_translating_speed(double a, const ds_delay_dist *d) {
    if (!d || ds_delay_dist_check(d) != DS_OK || d->kind == DS_DELAY_MATRIX)
        return NAN;
    double s2 = 1.0 - a * ds_delay_dist_mean(d);
    return s2 > 0.0 ? sqrt(s2) : NAN;
}

double ds_meanfield_global_coupling(const ds_delay_dist *d) {
    if (!d || ds_delay_dist_check(d) != DS_OK || d->kind == DS_DELAY_MATRIX)
        return NAN;
    return 2.0 / ds__moment2(d);
}

/* W^2 - a (1 - C(W)): zero at a rotating frequency. */
static double rot_gap(double a, const ds_delay_dist *d, double W) {
    return W * W - a * (1.0 - creal(ds_delay_dist_laplace(d, I * W)));
}

ds_status ds_meanfield_rotating_states(double a, const ds_delay_dist *d, size_t max, double *freq,
                                       double *radius, size_t *count) {
    *count = 0;
    if (!d || !isfinite(a) || d->kind == DS_DELAY_MATRIX || ds_delay_dist_check(d) != DS_OK)
        return DS_ERR_INVALID;
    /* 1 - C <= 2 bounds every frequency by sqrt(2|a|); the scan cell is small against the
     * oscillation of C in W (period 2 pi / E[tau] at least for the delays of the model). */
    double Wmax = sqrt(2.0 * fabs(a)) * 1.001 + 1e-9;
    const int cells = 20000;
    double W0 = 1e-4, g0 = rot_gap(a, d, W0);
    for (int k = 1; k <= cells && *count < max; k++) {
        double W1 = W0 + (Wmax - 1e-4) / cells, g1 = rot_gap(a, d, W1);
        if ((g0 < 0.0) != (g1 < 0.0)) {
            double x0 = W0, x1 = W1, gx0 = g0;
            for (int it = 0; it < 200 && x1 - x0 > 1e-15 * x1; it++) {
                double xm = 0.5 * (x0 + x1), gm = rot_gap(a, d, xm);
                if ((gm < 0.0) == (gx0 < 0.0)) {
                    x0 = xm;
                    gx0 = gm;
                } else {
                    x1 = xm;
                }
            }
            double W = 0.5 * (x0 + x1);
            double S = -cimag(ds_delay_dist_laplace(d, I * W));
            double r2 = (1.0 - a * S / W) / (W * W);
            if (r2 > 0.0) {
                freq[*count] = W;
                radius[*count] = sqrt(r2);
                (*count)++;
            }
        }
        W0 = W1;
        g0 = g1;
    }
    return DS_OK;
}
