/*
 * observe.c - the observables of the state (ds_swarm_observe), their averages over the window
 * with the residence count of the regimes (the window's accumulator, ds_swarm_set_window), and the
 * summary and classification of a run (ds_swarm_summary, ds_classify).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"

#include <math.h>
#include <string.h>

static void observe_vec(const ds_swarm *s, double o[NOBS], ds_observables *full);

void ds__window_resolve(ds_swarm *s, double t1, double t2) {
    s->w1 = t1;
    s->w2 = t2;
    s->window_resolved = 1;
    s->window_pending = 0;
}

/*
 * The regimes of the residence count (docs/model.md, "Residence times"): hysteresis on the mean
 * distance to the centre of mass, in units of the ring state's radius R = sqrt(alpha / beta) /
 * sqrt(a). A swarm is in the ring regime from a sample with <dr> >= 2R/3 on until one with <dr>
 * <= R/3, then compact (rotating or translating) until <dr> >= 2R/3 again; the first sample in
 * the window starts it in the ring regime if <dr> >= R/2 (the classification's default
 * threshold). Each window segment counts for the regime at its start; a change counts as an exit
 * from the regime left. Nothing is counted without coupling (a = 0: no ring radius).
 */
static void regime_update(ds_swarm *s, double dist, double seg) {
    const double R = sqrt(s->p.alpha / s->p.beta) / sqrt(s->p.a);
    if (!(R > 0.0 && isfinite(R)))
        return;
    if (s->regime == DS__REGIME_NONE)
        s->regime = dist >= 0.5 * R ? DS__REGIME_RING : DS__REGIME_COMPACT;
    s->regime_time[s->regime - 1] += seg;
    if (s->regime == DS__REGIME_RING && dist <= R / 3.0) {
        s->regime_exits[DS__REGIME_RING - 1]++;
        s->regime = DS__REGIME_COMPACT;
    } else if (s->regime == DS__REGIME_COMPACT && dist >= 2.0 * R / 3.0) {
        s->regime_exits[DS__REGIME_COMPACT - 1]++;
        s->regime = DS__REGIME_RING;
    }
}

/* Accumulates the trapezoid integral of the observables over the window, segment by segment. */
void ds__window_update(ds_swarm *s) {
    if (!s->window_resolved)
        return;
    double t = (double)s->k * s->p.dt;
    if (t < s->w1 - 2.0 * s->p.dt || (s->have_prev && s->prev_t >= s->w2)) {
        s->have_prev = 0;
        return;
    }
    double o[NOBS];
    observe_vec(s, o, NULL);
    if (s->have_prev) {
        double ta = s->prev_t, tb = t;
        double lo = ta > s->w1 ? ta : s->w1, hi = tb < s->w2 ? tb : s->w2;
        if (hi > lo) {
            double fa = (lo - ta) / (tb - ta), fb = (hi - ta) / (tb - ta);
            for (int q = 0; q < NOBS; q++) {
                double ya = s->prev[q] + fa * (o[q] - s->prev[q]);
                double yb = s->prev[q] + fb * (o[q] - s->prev[q]);
                s->integral[q] += 0.5 * (hi - lo) * (ya + yb);
            }
            s->covered += hi - lo;
            s->samples++;
        }
        if (t >= s->w1 && hi >= lo)
            regime_update(s, o[OBS_DIST], hi > lo ? hi - lo : 0.0);
    }
    memcpy(s->prev, o, sizeof o);
    s->prev_t = t;
    s->have_prev = 1;
}

/*
 * A new window [t1, t2] from the current step on. The same window as now keeps what has been
 * accumulated. Another one starts afresh, which gives the bits of a run that had it from the
 * start only if nothing before now falls inside it: samples before t1 - 2 dt are never used
 * (window_update), and the segment ending now contributes nothing when now <= t1. Refused
 * (DS_ERR_INVALID) when t1 is before now, since those samples are gone.
 */
ds_status ds__window_change(ds_swarm *s, double t1, double t2) {
    if (s->window_resolved && t1 == s->w1 && t2 == s->w2) {
        s->window_pending = 0;
        return DS_OK;
    }
    if (t1 < (double)s->k * s->p.dt) /* ds_swarm_time */
        return DS_ERR_INVALID;
    ds__window_resolve(s, t1, t2);
    memset(s->integral, 0, sizeof s->integral);
    s->covered = 0.0;
    s->samples = 0;
    s->have_prev = 0;
    s->regime = DS__REGIME_NONE;
    memset(s->regime_time, 0, sizeof s->regime_time);
    memset(s->regime_exits, 0, sizeof s->regime_exits);
    ds__window_update(s); /* the sample now, if the window needs it */
    return DS_OK;
}

ds_status ds_swarm_set_window(ds_swarm *s, double t1, double t2) {
    if (!s || isnan(t1) || isnan(t2))
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    if (t1 < 0.0 && t2 < 0.0) {
        /* Automatic: resolved by the next ds_swarm_integrate from its t_end. */
        s->p.window_t1 = s->p.window_t2 = -1.0;
        s->window_pending = 1;
        return DS_OK;
    }
    if (!(t1 >= 0.0 && t1 <= t2 && isfinite(t2)))
        return DS_ERR_INVALID;
    ds_status st = ds__window_change(s, t1, t2);
    if (st == DS_OK) {
        s->p.window_t1 = t1;
        s->p.window_t2 = t2;
    }
    return st;
}

/* Without the counts of ds_observables, the window's sums in vector registers (heun.c). */
static void observe_fast(const ds_swarm *s, double o[NOBS]) {
    const double n = (double)s->n;
    double m[9];
    ds__heun_observe(s->n, s->r, s->v, ds__step_isa(), m);
    o[OBS_DIST] = m[4] / n;
    o[OBS_SPEED] = hypot(m[2], m[3]);
    o[OBS_VX] = m[2];
    o[OBS_VY] = m[3];
    o[OBS_POL] = hypot(m[7], m[8]) / n;
    o[OBS_ANG] = m[6] / n;
    o[OBS_MSPEED] = m[5] / n;
}

static void observe_vec(const ds_swarm *s, double o[NOBS], ds_observables *full) {
    const size_t n = s->n;
    const double *r = s->r, *v = s->v;
    if (!full && ds__step_path() != DS__STEP_TWO_PASS && ds__heun_available()) {
        observe_fast(s, o);
        return;
    }
    double cx = 0, cy = 0, vx = 0, vy = 0;
    for (size_t i = 0; i < n; i++) {
        cx += r[2 * i];
        cy += r[2 * i + 1];
        vx += v[2 * i];
        vy += v[2 * i + 1];
    }
    cx /= (double)n;
    cy /= (double)n;
    vx /= (double)n;
    vy /= (double)n;
    double dist = 0, ang = 0, speed = 0, hx = 0, hy = 0;
    size_t ccw = 0, cw = 0;
    for (size_t i = 0; i < n; i++) {
        double dx = r[2 * i] - cx, dy = r[2 * i + 1] - cy;
        double ux = v[2 * i] - vx, uy = v[2 * i + 1] - vy;
        double sp = sqrt(v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1]);
        double cross = dx * uy - dy * ux;
        dist += sqrt(dx * dx + dy * dy);
        ang += cross;
        speed += sp;
        if (sp > 0.0) {
            hx += v[2 * i] / sp;
            hy += v[2 * i + 1] / sp;
        }
        ccw += cross > 0.0;
        cw += cross < 0.0;
    }
    o[OBS_DIST] = dist / (double)n;
    o[OBS_SPEED] = hypot(vx, vy);
    o[OBS_VX] = vx;
    o[OBS_VY] = vy;
    o[OBS_POL] = hypot(hx, hy) / (double)n;
    o[OBS_ANG] = ang / (double)n;
    o[OBS_MSPEED] = speed / (double)n;
    if (full) {
        full->time = (double)s->k * s->p.dt; /* ds_swarm_time */
        full->com[0] = cx;
        full->com[1] = cy;
        full->com_vel[0] = vx;
        full->com_vel[1] = vy;
        full->mean_distance = o[OBS_DIST];
        full->polarization = o[OBS_POL];
        full->angular_momentum = o[OBS_ANG];
        full->mean_speed = o[OBS_MSPEED];
        full->n_ccw = ccw;
        full->n_cw = cw;
    }
}

void ds_swarm_observe(const ds_swarm *s, ds_observables *out) {
    double o[NOBS];
    observe_vec(s, o, out);
}

ds_state ds_classify(const ds_summary *sm, double a, const ds_classify_params *cp) {
    ds_classify_params def = ds_classify_params_default();
    if (!cp)
        cp = &def;
    if (!sm || !isfinite(sm->mean_distance) || !isfinite(sm->com_speed) || !(a > 0.0))
        return DS_STATE_UNCLASSIFIED;
    if (sm->mean_speed < cp->speed_tol)
        return DS_STATE_STATIONARY;
    double vbar = hypot(sm->com_vel_mean[0], sm->com_vel_mean[1]);
    if (sm->com_speed >= cp->speed_tol && vbar >= cp->alignment * sm->com_speed)
        return DS_STATE_TRANSLATING;
    if (sm->mean_distance >= cp->ring_fraction / sqrt(a))
        return DS_STATE_RING;
    if (sm->com_speed >= cp->speed_tol)
        return DS_STATE_ROTATING;
    return DS_STATE_UNCLASSIFIED;
}

ds_status ds_swarm_summary(const ds_swarm *s, const ds_classify_params *cp, ds_summary *out) {
    if (!s || !out)
        return DS_ERR_INVALID;
    if (!s->window_resolved)
        return DS_ERR_STATE;
    memset(out, 0, sizeof *out);
    out->t1 = s->w1;
    out->t2 = s->w2;
    out->samples = s->samples;
    double o[NOBS];
    if (s->covered > 0.0) {
        for (int q = 0; q < NOBS; q++)
            o[q] = s->integral[q] / s->covered;
    } else {
        /* Empty window (t1 == t2, or the run stopped before t1): the instantaneous values. */
        observe_vec(s, o, NULL);
    }
    out->mean_distance = o[OBS_DIST];
    out->com_speed = o[OBS_SPEED];
    out->com_vel_mean[0] = o[OBS_VX];
    out->com_vel_mean[1] = o[OBS_VY];
    out->polarization = o[OBS_POL];
    out->angular_momentum = o[OBS_ANG];
    out->mean_speed = o[OBS_MSPEED];
    out->ring_time = s->regime_time[DS__REGIME_RING - 1];
    out->compact_time = s->regime_time[DS__REGIME_COMPACT - 1];
    out->ring_exits = s->regime_exits[DS__REGIME_RING - 1];
    out->compact_exits = s->regime_exits[DS__REGIME_COMPACT - 1];
    out->state = s->stop == DS_STOP_DIVERGED ? DS_STATE_UNCLASSIFIED : ds_classify(out, s->p.a, cp);
    return DS_OK;
}
