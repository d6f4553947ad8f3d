/*
 * wave_cont.c - pseudo-arclength continuation of a rotating wave in sigma, mu or a (and natural
 * steps in N), with step control, fold detection and refinement, the end where the wave ceases,
 * and per-point stability through the caller's callback (Hopf points refined by bisection)
 * (docs/analysis.md, "Rotating waves"). The unknowns X = (rho, omega, p), M = 2N + 2 of them; the
 * equations: the 2N residuals at p, the phase condition against the previous point's rho, and
 * the arclength <t, X - X_prev>_W = ds with <u, v>_W = (1/m) sum_{k<m} u_k v_k + u_p v_p,
 * m = 2N + 1. Contract: ds_wave_continue's (delayswarm_analysis.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_find.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { CORRECTOR_ITER = 12, FOLD_ITER = 40, HOPF_ITER = 40 };

const char *ds_wave_cont_param_name(ds_wave_cont_param param) {
    static const char *names[] = {"sigma", "a", "mu", "N"};
    return (unsigned)param < 4 ? names[param] : "unknown";
}

double ds_wave_cont_value(const ds_params *p, ds_wave_cont_param param) {
    switch (param) {
    case DS_WAVE_CONT_SIGMA:
        return p->delay.kind == DS_DELAY_TRUNC_GAUSS ? p->delay.sigma
                                                     : sqrt(ds_delay_dist_variance(&p->delay));
    case DS_WAVE_CONT_MU:
        return p->delay.kind == DS_DELAY_TRUNC_GAUSS || p->delay.kind == DS_DELAY_FIXED
                   ? p->delay.mu
                   : ds_delay_dist_mean(&p->delay);
    case DS_WAVE_CONT_A:
        return p->a;
    default:
        return (double)p->n;
    }
}

const char *ds_wave_cont_end_name(ds_wave_cont_end end) {
    static const char *names[] = {"range", "ceases", "points", "interrupted"};
    return (unsigned)end < 4 ? names[end] : "unknown";
}

const char *ds_wave_loss_name(ds_wave_loss loss) {
    static const char *names[] = {"none", "fold", "hopf", "real", "ceases", "start"};
    return (unsigned)loss < 6 ? names[loss] : "unknown";
}

ds_wave_cont_options ds_wave_cont_options_default(void) {
    return (ds_wave_cont_options){.param = DS_WAVE_CONT_SIGMA,
                                  .from = 0.0,
                                  .to = 0.5,
                                  .points = 100,
                                  .step_min = 1e-6,
                                  .newton = ds_wave_options_default()};
}

void ds_wave_cont_result_release(ds_wave_cont_result *r) {
    if (!r)
        return;
    free(r->points);
    ds_wave_release(&r->last);
    memset(r, 0, sizeof *r);
}

/* ---------------------------------------------------------------- the parameter */

typedef struct {
    const ds_params *base;
    const ds_wave_cont_options *o;
    size_t n, m, M;      /* agents, 2n + 1, 2n + 2 */
    double lower;        /* the parameter's lower bound (0) */
    double *X, *Xp, *t;  /* the point, the previous one, the tangent (M each) */
    double *A, *b, *jac; /* M*M, M, 2n*m */
    double *g, *gp, *gm; /* 2n each */
    double *ref;         /* 2n: the phase condition's rho */
    lapack_int *ipiv;
    ds_wave_system sys; /* at the current parameter */
    char *msg;
    size_t len;
    ds_wave_options newton; /* o->newton, polling o->cancel unless it has its own */
    int stopped;            /* the cancel callback asked to stop */
} cont;

/* Polls the caller's cancel callback (once it said stop, it stays stopped). */
static int cancelled(cont *c) {
    if (!c->stopped && c->o->cancel && c->o->cancel(c->o->cancel_ctx))
        c->stopped = 1;
    return c->stopped;
}

/* p with the parameter at v, into *q: DS_OK or DS_ERR_INVALID (the law refuses v). */
static ds_status param_set(const cont *c, double v, ds_params *q) {
    *q = *c->base;
    switch (c->o->param) {
    case DS_WAVE_CONT_SIGMA:
        return ds_delay_dist_apply_moments(&q->delay, 0, 0.0, 1, v, NULL, NULL, 0);
    case DS_WAVE_CONT_MU:
        return ds_delay_dist_apply_moments(&q->delay, 1, v, 0, 0.0, NULL, NULL, 0);
    case DS_WAVE_CONT_A:
        q->a = v;
        return DS_OK;
    default:
        return DS_ERR_INVALID;
    }
}

static ds_status system_at(const cont *c, double v, ds_wave_system *sys) {
    ds_params q;
    ds_status st = param_set(c, v, &q);
    return st == DS_OK ? ds_wave_system_from_params(&q, sys, NULL, NULL, 0) : st;
}

/* d g / d p at (x, v) into c->gp by central differences (one-sided at the lower bound). */
static ds_status g_param(cont *c, const double *x, double v) {
    const double h = 1e-6 * (1.0 + fabs(v)), lo = fmax(v - h, c->lower), hi = v + h;
    ds_wave_system a, b;
    ds_status st = system_at(c, lo, &a);
    if (st != DS_OK)
        return st;
    if ((st = system_at(c, hi, &b)) != DS_OK) {
        ds_wave_system_release(&a);
        return st;
    }
    ds_wave_equations(&a, x, x[c->m - 1], c->gm);
    ds_wave_equations(&b, x, x[c->m - 1], c->gp);
    for (size_t k = 0; k < 2 * c->n; k++)
        c->gp[k] = (c->gp[k] - c->gm[k]) / (hi - lo);
    ds_wave_system_release(&a);
    ds_wave_system_release(&b);
    return DS_OK;
}

/* ---------------------------------------------------------------- the extended system */

static double wdot(const cont *c, const double *u, const double *v) {
    double s = 0.0;
    for (size_t k = 0; k < c->m; k++)
        s += u[k] * v[k];
    return s / (double)c->m + u[c->M - 1] * v[c->M - 1];
}

/* The M x M matrix at X (c->sys at X's parameter) with last row the weighted `row`. */
static ds_status assemble(cont *c, const double *X, const double *row) {
    const size_t n = c->n, m = c->m, M = c->M;
    ds_status st = g_param(c, X, X[M - 1]);
    if (st != DS_OK)
        return st;
    ds_wave_jacobian(&c->sys, X, X[m - 1], c->jac);
    memset(c->A, 0, M * M * sizeof *c->A);
    for (size_t r = 0; r < 2 * n; r++) {
        memcpy(c->A + r * M, c->jac + r * m, m * sizeof *c->A);
        c->A[r * M + m] = c->gp[r];
    }
    for (size_t i = 0; i < n; i++) {
        c->A[2 * n * M + 2 * i] = -c->ref[2 * i + 1];
        c->A[2 * n * M + 2 * i + 1] = c->ref[2 * i];
    }
    for (size_t k = 0; k < M; k++)
        c->A[(M - 1) * M + k] = row[k] * (k < m ? 1.0 / (double)m : 1.0);
    return DS_OK;
}

static int solve(cont *c) {
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)c->M, 1, c->A, (lapack_int)c->M, c->ipiv,
                         c->b, 1) == 0;
}

/* The tangent at c->X (c->sys there), oriented along prev, into c->t. */
static ds_status tangent(cont *c, const double *prev) {
    ds_status st = assemble(c, c->X, prev);
    if (st != DS_OK)
        return st;
    memset(c->b, 0, c->M * sizeof *c->b);
    c->b[c->M - 1] = 1.0;
    if (!solve(c))
        return DS_ERR_NOT_FOUND;
    const double norm = sqrt(wdot(c, c->b, c->b));
    for (size_t k = 0; k < c->M; k++)
        c->t[k] = c->b[k] / norm;
    return DS_OK;
}

static double gnorm(const cont *c) {
    double r = 0.0;
    for (size_t k = 0; k < 2 * c->n; k++)
        r = isfinite(c->g[k]) ? fmax(r, fabs(c->g[k])) : INFINITY;
    return r;
}

/* A corrected point is kept when it is still a wave (its agents not all at the centre, a
 * stationary state for every omega) and the correction is smaller than the step (no jump to
 * another branch). */
static int accepted(const cont *c, double ds, const double *t0) {
    double r = 0.0, d = 0.0;
    for (size_t i = 0; i < c->n; i++)
        r = fmax(r, hypot(c->X[2 * i], c->X[2 * i + 1]));
    for (size_t k = 0; k < c->M; k++) {
        const double e = c->X[k] - (c->Xp[k] + ds * t0[k]);
        d += e * e * (k < c->m ? 1.0 / (double)c->m : 1.0);
    }
    return r > 1e-6 && sqrt(d) <= fabs(ds);
}

/* Corrector from the predictor X = Xp + ds t: Newton on the extended system. Returns the
 * iterations (>= 0) or -1; c->sys is the system at the final parameter. */
static int corrector(cont *c, double ds, const double *t0) {
    const size_t M = c->M, m = c->m;
    for (size_t k = 0; k < M; k++)
        c->X[k] = c->Xp[k] + ds * t0[k];
    memcpy(c->ref, c->Xp, 2 * c->n * sizeof *c->ref);
    for (int it = 0; it <= CORRECTOR_ITER; it++) {
        ds_wave_system_release(&c->sys);
        if (!(c->X[M - 1] >= c->lower) || system_at(c, c->X[M - 1], &c->sys) != DS_OK)
            return -1;
        ds_wave_equations(&c->sys, c->X, c->X[m - 1], c->g);
        const double r = gnorm(c);
        if (!isfinite(r) || fabs(c->X[m - 1]) < 1e-8)
            return -1;
        if (r <= c->o->newton.tol && it > 0)
            return accepted(c, ds, t0) ? it : -1;
        if (it == CORRECTOR_ITER || assemble(c, c->X, t0) != DS_OK)
            return -1;
        for (size_t k = 0; k < 2 * c->n; k++)
            c->b[k] = -c->g[k];
        double ph = 0.0, arc[1];
        for (size_t i = 0; i < c->n; i++)
            ph += -c->ref[2 * i + 1] * c->X[2 * i] + c->ref[2 * i] * c->X[2 * i + 1];
        c->b[2 * c->n] = -ph;
        arc[0] = 0.0;
        for (size_t k = 0; k < M; k++)
            arc[0] += (c->X[k] - c->Xp[k]) * t0[k] * (k < m ? 1.0 / (double)m : 1.0);
        c->b[M - 1] = -(arc[0] - ds);
        if (!solve(c))
            return -1;
        for (size_t k = 0; k < M; k++)
            c->X[k] += c->b[k];
    }
    return -1;
}

/* ---------------------------------------------------------------- points and events */

/* Appends the point (sys, rho, omega) at param to r (r->last resized to sys's n), with the
 * callback's stability. */
static ds_status push_point(cont *c, ds_wave_cont_result *r, const ds_wave_system *sys,
                            const double *rho, double omega, double param, int fold) {
    ds_wave_cont_point *pts = realloc(r->points, (r->npoints + 1) * sizeof *pts);
    if (!pts)
        return ds__say(c->msg, c->len, DS_ERR_NOMEM, "no memory for the continuation's points");
    r->points = pts;
    ds_wave *w = &r->last;
    if (w->n != sys->n) {
        ds_wave_release(w);
        if (ds__wave_alloc(w, sys->n) != DS_OK)
            return ds__say(c->msg, c->len, DS_ERR_NOMEM, "no memory for the wave");
    }
    memcpy(w->rho, rho, 2 * sys->n * sizeof *w->rho);
    w->omega = omega;
    w->residual = ds__wave_norm(sys, w->rho, omega, c->gm);
    ds__wave_stats(w);
    ds_wave_cont_point *pt = &pts[r->npoints++];
    *pt = (ds_wave_cont_point){.param = param,
                               .omega = omega,
                               .com_radius = w->com_radius,
                               .mean_distance = w->mean_distance,
                               .radius = w->radius,
                               .residual = w->residual,
                               .fold = fold};
    const size_t every = c->o->stability_every ? c->o->stability_every : 1;
    if (c->o->stability && ((r->npoints - 1) % every == 0 || fold)) {
        ds_wave_stability st_out;
        ds_status st = c->o->stability(c->o->stability_ctx, sys, w, &st_out);
        if (st == DS_ERR_INTERRUPTED)
            c->stopped = 1;
        if (st == DS_ERR_NOT_FOUND || st == DS_ERR_INTERRUPTED) /* no certified answer here */
            return DS_OK;
        if (st != DS_OK)
            return ds__say(c->msg, c->len, st, "the stability callback failed at %s = %.6g",
                           ds_wave_cont_param_name(c->o->param), param);
        pt->has_stability = 1;
        pt->unstable = st_out.unstable;
        pt->re = st_out.re;
        pt->im = st_out.im;
    }
    return DS_OK;
}

/* The fold between Xp (tangent tp, parameter component > 0 along the branch) and the step ds:
 * secant steps on the tangent's parameter component; leaves c->X at the fold. */
static void refine_fold(cont *c, double ds, const double *tp) {
    const size_t M = c->M;
    double s0 = 0.0, f0 = tp[M - 1], s1 = ds, f1 = c->t[M - 1];
    double *keep = malloc(2 * M * sizeof *keep); /* the last good point and its tangent */
    if (!keep)
        return; /* the point at ds stands for the fold */
    memcpy(keep, c->X, M * sizeof *keep);
    memcpy(keep + M, c->t, M * sizeof *keep);
    for (int k = 0; k < FOLD_ITER && fabs(s1 - s0) > 1e-12 * fabs(ds) && !cancelled(c); k++) {
        double s = s0 - f0 * (s1 - s0) / (f1 - f0);
        if (!(s > fmin(s0, s1) && s < fmax(s0, s1)))
            s = 0.5 * (s0 + s1);
        if (corrector(c, s, tp) < 0 || tangent(c, tp) != DS_OK) { /* back to the last good one */
            memcpy(c->X, keep, M * sizeof *keep);
            memcpy(c->t, keep + M, M * sizeof *keep);
            ds_wave_system_release(&c->sys);
            if (system_at(c, c->X[M - 1], &c->sys) != DS_OK)
                memset(&c->sys, 0, sizeof c->sys);
            break;
        }
        memcpy(keep, c->X, M * sizeof *keep);
        memcpy(keep + M, c->t, M * sizeof *keep);
        const double f = c->t[M - 1];
        if ((f > 0) == (f0 > 0)) {
            s0 = s;
            f0 = f;
        } else {
            s1 = s;
            f1 = f;
        }
        if (fabs(f) < 1e-12)
            break;
    }
    free(keep);
}

/* Bisection of a stability change between the parameters pa (stable) and pb (not), from the
 * wave rho/omega at pb (n agents): the refined parameter, or pb if a solve fails. */
static double refine_hopf(cont *c, double pa, double pb, const double *rho, double omega) {
    ds_wave w;
    if (ds__wave_alloc(&w, c->n) != DS_OK)
        return pb;
    memcpy(w.rho, rho, 2 * c->n * sizeof *w.rho);
    w.omega = omega;
    for (int k = 0; k < HOPF_ITER && fabs(pb - pa) > 1e-7 * (1.0 + fabs(pb)) && !cancelled(c);
         k++) {
        const double pm = 0.5 * (pa + pb);
        ds_wave_system sys;
        ds_wave_stability s;
        if (system_at(c, pm, &sys) != DS_OK)
            break;
        ds_status st = ds_wave_newton(&sys, &c->newton, &w, NULL, 0);
        if (st == DS_ERR_INTERRUPTED)
            c->stopped = 1;
        if (st == DS_OK)
            st = c->o->stability(c->o->stability_ctx, &sys, &w, &s);
        ds_wave_system_release(&sys);
        if (st != DS_OK)
            break;
        if (s.unstable > 0)
            pb = pm;
        else
            pa = pm;
    }
    ds_wave_release(&w);
    return 0.5 * (pa + pb);
}

/* After point k: a change of stability between points k - 1 and k (a fold at either is the
 * fold's), Hopf points refined; the first loss of stability recorded. */
static void stability_events(cont *c, ds_wave_cont_result *r) {
    const size_t k = r->npoints - 1;
    const ds_wave_cont_point *b = &r->points[k];
    if (!b->has_stability)
        return;
    if (k == 0) {
        if (b->unstable > 0) {
            r->loss = DS_WAVE_LOSS_START;
            r->param_c = b->param;
        }
        return;
    }
    size_t ka = k - 1; /* the last point before with a stability */
    while (ka > 0 && !r->points[ka].has_stability)
        ka--;
    const ds_wave_cont_point *a = &r->points[ka];
    if (!a->has_stability || a->unstable == b->unstable)
        return;
    const int fold = a->fold || b->fold;
    const int complex_pair = (b->unstable > a->unstable ? b->im : a->im) > 1e-8;
    double at = fold ? (b->fold ? b->param : a->param) : b->param;
    if (!fold && complex_pair && c->o->param != DS_WAVE_CONT_N) {
        at = b->unstable > a->unstable
                 ? refine_hopf(c, a->param, b->param, r->last.rho, r->last.omega)
                 : refine_hopf(c, b->param, a->param, r->last.rho, r->last.omega);
    }
    if (!fold && complex_pair && r->nhopf < DS_WAVE_MAX_EVENTS)
        r->hopf[r->nhopf++] = at;
    if (r->loss == DS_WAVE_LOSS_NONE && a->unstable == 0 && b->unstable > 0) {
        r->loss = fold ? DS_WAVE_LOSS_FOLD : complex_pair ? DS_WAVE_LOSS_HOPF : DS_WAVE_LOSS_REAL;
        r->param_c = at;
    }
}

/* The last point on the range's end `to`: Newton at fixed parameter from the interpolation of
 * Xp and X. */
static ds_status close_at_end(cont *c, ds_wave_cont_result *r) {
    const size_t M = c->M, m = c->m;
    const double to = c->o->to, f = (to - c->Xp[M - 1]) / (c->X[M - 1] - c->Xp[M - 1]);
    ds_wave w;
    ds_wave_system sys;
    if (ds__wave_alloc(&w, c->n) != DS_OK)
        return DS_ERR_NOMEM;
    for (size_t k = 0; k < 2 * c->n; k++)
        w.rho[k] = c->Xp[k] + f * (c->X[k] - c->Xp[k]);
    w.omega = c->Xp[m - 1] + f * (c->X[m - 1] - c->Xp[m - 1]);
    ds_status st = system_at(c, to, &sys);
    if (st == DS_OK && ds_wave_newton(&sys, &c->newton, &w, NULL, 0) == DS_OK)
        st = push_point(c, r, &sys, w.rho, w.omega, to, 0);
    else if (st == DS_OK) /* the end not reached: the last point stands */
        st = push_point(c, r, &c->sys, c->X, c->X[m - 1], c->X[M - 1], 0);
    ds_wave_system_release(&sys);
    ds_wave_release(&w);
    return st;
}

/* Where X stands against the range: 0 inside, 1 past `to`, -1 before `from`. */
static int outside(const cont *c, double p) {
    const double dir = c->o->to > c->o->from ? 1.0 : -1.0;
    if ((p - c->o->to) * dir > 0.0)
        return 1;
    if ((p - c->o->from) * dir < -1e-12 * (1.0 + fabs(c->o->from)))
        return -1;
    return 0;
}

/* One accepted step and its consequences: 1 to go on, 0 to stop (r->end set), or -status. */
static int accept(cont *c, ds_wave_cont_result *r, const double *tp, double ds, double *tsign) {
    const size_t M = c->M, m = c->m;
    ds_status st = tangent(c, tp);
    if (st != DS_OK) {
        r->end = DS_WAVE_END_CEASES;
        return 0;
    }
    int fold = 0;
    if (c->t[M - 1] * *tsign < 0.0) {
        refine_fold(c, ds, tp);
        fold = 1;
        if (r->nfolds < DS_WAVE_MAX_EVENTS)
            r->folds[r->nfolds++] = c->X[M - 1];
        *tsign = -*tsign;
    }
    const int out = outside(c, c->X[M - 1]);
    if (out) {
        r->end = DS_WAVE_END_RANGE;
        st = out > 0 ? close_at_end(c, r) : DS_OK;
        if (st == DS_OK && out > 0)
            stability_events(c, r);
        return st == DS_OK ? 0 : -(int)st;
    }
    if ((st = push_point(c, r, &c->sys, c->X, c->X[m - 1], c->X[M - 1], fold)) != DS_OK)
        return -(int)st;
    stability_events(c, r);
    return 1;
}

/* The arclength loop from the converged first point in c->X (c->sys there). */
static ds_status arclength(cont *c, ds_wave_cont_result *r, double *tp) {
    const size_t M = c->M;
    const double range = fabs(c->o->to - c->o->from), ds0 = range / (double)(c->o->points - 1);
    const double ds_min = c->o->step_min * range, ds_max = ds0;
    const size_t budget = 4 * c->o->points + 200;
    double ds = ds0, tsign = c->o->to > c->o->from ? 1.0 : -1.0;
    memset(tp, 0, M * sizeof *tp);
    tp[M - 1] = tsign;
    memcpy(c->ref, c->X, 2 * c->n * sizeof *c->ref);
    ds_status st = tangent(c, tp);
    if (st != DS_OK) {
        r->end = DS_WAVE_END_CEASES;
        return DS_OK;
    }
    for (;;) {
        if (cancelled(c))
            return DS_OK; /* the end: ds_wave_continue */
        if (r->npoints >= budget) {
            r->end = DS_WAVE_END_POINTS;
            return DS_OK;
        }
        memcpy(c->Xp, c->X, M * sizeof *c->X);
        memcpy(tp, c->t, M * sizeof *tp);
        const int it = corrector(c, ds, tp);
        if (it < 0) {
            memcpy(c->X, c->Xp, M * sizeof *c->X);
            memcpy(c->t, tp, M * sizeof *tp);
            if ((ds *= 0.5) < ds_min) {
                r->end = DS_WAVE_END_CEASES;
                return DS_OK;
            }
            continue;
        }
        const int go = accept(c, r, tp, ds, &tsign);
        if (go <= 0)
            return go == 0 ? DS_OK : (ds_status)(-go);
        if (it <= 3)
            ds = fmin(1.5 * ds, ds_max);
    }
}

/* Natural steps in N: each next N from the last wave, a new agent at the centroid. */
static ds_status natural_n(cont *c, ds_wave_cont_result *r, ds_wave *w) {
    const long from = (long)c->o->from, to = (long)c->o->to, dir = to > from ? 1 : -1;
    for (long N = from + dir; N != to + dir; N += dir) {
        if (cancelled(c))
            return DS_OK;
        ds_params q = *c->base;
        q.n = (size_t)N;
        ds_wave_system sys;
        ds_wave next;
        ds_status st = ds_wave_system_from_params(&q, &sys, NULL, c->msg, c->len);
        if (st != DS_OK)
            return st;
        if ((st = ds__wave_alloc(&next, q.n)) != DS_OK) {
            ds_wave_system_release(&sys);
            return st;
        }
        for (size_t i = 0; i < q.n; i++) {
            const size_t src = i < w->n ? i : 0;
            next.rho[2 * i] = i < w->n ? w->rho[2 * src] : 0.0;
            next.rho[2 * i + 1] = i < w->n ? w->rho[2 * src + 1] : 0.0;
        }
        for (size_t i = w->n; i < q.n; i++) { /* the centroid of the old agents */
            for (size_t j = 0; j < w->n; j++) {
                next.rho[2 * i] += w->rho[2 * j] / (double)w->n;
                next.rho[2 * i + 1] += w->rho[2 * j + 1] / (double)w->n;
            }
        }
        next.omega = w->omega;
        st = ds_wave_newton(&sys, &c->newton, &next, NULL, 0);
        if (st == DS_ERR_INTERRUPTED) {
            c->stopped = 1;
            ds_wave_release(&next);
            ds_wave_system_release(&sys);
            return DS_OK;
        }
        if (st == DS_OK)
            st = push_point(c, r, &sys, next.rho, next.omega, (double)N, 0);
        ds_wave_system_release(&sys);
        ds_wave_release(w);
        *w = next;
        if (st == DS_ERR_NOT_FOUND) {
            r->end = DS_WAVE_END_CEASES;
            return DS_OK;
        }
        if (st != DS_OK)
            return st;
        stability_events(c, r);
    }
    r->end = DS_WAVE_END_RANGE;
    return DS_OK;
}

static ds_status check_options(const ds_params *p, const ds_wave *start,
                               const ds_wave_cont_options *o, char *msg, size_t len) {
    if ((unsigned)o->param > DS_WAVE_CONT_N)
        return ds__say(msg, len, DS_ERR_INVALID, "unknown continuation parameter %d",
                       (int)o->param);
    const char *name = ds_wave_cont_param_name(o->param);
    if (!isfinite(o->from) || !isfinite(o->to) || o->from == o->to || o->from < 0 || o->to < 0)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "%s: the range must be two distinct finite values >= 0, got %g .. %g", name,
                       o->from, o->to);
    if (o->param == DS_WAVE_CONT_N && (o->from != floor(o->from) || o->to != floor(o->to) ||
                                       o->from < 2 || o->to < 2 || o->from > 1e5 || o->to > 1e5))
        return ds__say(msg, len, DS_ERR_INVALID, "N: the range must be integers in 2 .. 100000");
    if (o->points < 2 || o->points > 1000000)
        return ds__say(msg, len, DS_ERR_INVALID, "points: must be in 2 .. 1000000, got %zu",
                       o->points);
    if (!(o->step_min > 0.0 && o->step_min < 1.0))
        return ds__say(msg, len, DS_ERR_INVALID, "step-min: must be in (0, 1), got %g",
                       o->step_min);
    if ((o->param == DS_WAVE_CONT_SIGMA || o->param == DS_WAVE_CONT_MU) &&
        (p->delay.kind == DS_DELAY_MATRIX || p->delay.kind == DS_DELAY_EMPIRICAL))
        return ds__say(msg, len, DS_ERR_INVALID,
                       "%s: a delay matrix or a measured law has no %s to continue in", name, name);
    const size_t n0 = o->param == DS_WAVE_CONT_N ? (size_t)o->from : p->n;
    if (!start || !start->rho || start->n != n0)
        return ds__say(msg, len, DS_ERR_INVALID, "the start must be a wave of %zu agents", n0);
    return DS_OK;
}

static ds_status cont_alloc(cont *c, size_t n) {
    c->n = n;
    c->m = 2 * n + 1;
    c->M = 2 * n + 2;
    const size_t M = c->M;
    c->X = malloc(M * sizeof(double));
    c->Xp = malloc(M * sizeof(double));
    c->t = malloc(M * sizeof(double));
    c->A = malloc(M * M * sizeof(double));
    c->b = malloc(M * sizeof(double));
    c->jac = malloc(2 * n * c->m * sizeof(double));
    c->g = malloc(2 * n * sizeof(double));
    c->gp = malloc(2 * n * sizeof(double));
    c->gm = malloc(2 * n * sizeof(double));
    c->ref = malloc(2 * n * sizeof(double));
    c->ipiv = malloc(M * sizeof(lapack_int));
    return c->X && c->Xp && c->t && c->A && c->b && c->jac && c->g && c->gp && c->gm && c->ref &&
                   c->ipiv
               ? DS_OK
               : DS_ERR_NOMEM;
}

static void cont_free(cont *c) {
    free(c->X);
    free(c->Xp);
    free(c->t);
    free(c->A);
    free(c->b);
    free(c->jac);
    free(c->g);
    free(c->gp);
    free(c->gm);
    free(c->ref);
    free(c->ipiv);
    ds_wave_system_release(&c->sys);
}

/* The first point: Newton on the start at `from`, then the branch. */
static ds_status run(cont *c, const ds_wave *start, ds_wave_cont_result *r, double *tp) {
    ds_params q = *c->base;
    ds_status st = DS_OK;
    if (c->o->param == DS_WAVE_CONT_N)
        q.n = (size_t)c->o->from;
    else if ((st = param_set(c, c->o->from, &q)) != DS_OK)
        return ds__say(c->msg, c->len, st, "%s: the delay law refuses %g",
                       ds_wave_cont_param_name(c->o->param), c->o->from);
    ds_wave w;
    if ((st = ds_wave_system_from_params(&q, &c->sys, NULL, c->msg, c->len)) != DS_OK ||
        (st = ds__wave_alloc(&w, start->n)) != DS_OK)
        return st;
    memcpy(w.rho, start->rho, 2 * start->n * sizeof *w.rho);
    w.omega = start->omega;
    st = ds_wave_newton(&c->sys, &c->newton, &w, c->msg, c->len);
    if (st == DS_ERR_INTERRUPTED) {
        c->stopped = 1;
        ds_wave_release(&w);
        return DS_OK;
    }
    if (st == DS_OK)
        st = push_point(c, r, &c->sys, w.rho, w.omega, c->o->from, 0);
    if (st == DS_OK)
        stability_events(c, r);
    if (st == DS_OK && c->o->param == DS_WAVE_CONT_N) {
        st = natural_n(c, r, &w);
    } else if (st == DS_OK) {
        memcpy(c->X, w.rho, 2 * c->n * sizeof *c->X);
        c->X[c->m - 1] = w.omega;
        c->X[c->M - 1] = c->o->from;
        st = arclength(c, r, tp);
    }
    ds_wave_release(&w);
    return st;
}

ds_status ds_wave_continue(const ds_params *p, const ds_wave *start, const ds_wave_cont_options *o,
                           ds_wave_cont_result *out, char *msg, size_t msg_len) {
    if (!out)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no output");
    memset(out, 0, sizeof *out);
    out->param_c = NAN;
    if (!p || !o)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no parameters or no options");
    ds_status st = check_options(p, start, o, msg, msg_len);
    if (st != DS_OK)
        return st;
    cont c = {.base = p, .o = o, .lower = 0.0, .msg = msg, .len = msg_len, .newton = o->newton};
    if (!c.newton.cancel) {
        c.newton.cancel = o->cancel;
        c.newton.cancel_ctx = o->cancel_ctx;
    }
    const size_t nmax = o->param == DS_WAVE_CONT_N ? (size_t)fmax(o->from, o->to) : p->n;
    double *tp = malloc((2 * nmax + 2) * sizeof *tp);
    st = tp ? cont_alloc(&c, o->param == DS_WAVE_CONT_N ? nmax : p->n) : DS_ERR_NOMEM;
    if (st == DS_OK)
        st = run(&c, start, out, tp);
    else
        ds__say(msg, msg_len, st, "no memory for the continuation");
    if (st == DS_OK && c.stopped)
        out->end = DS_WAVE_END_INTERRUPTED;
    if (st == DS_OK && out->loss == DS_WAVE_LOSS_NONE && out->end == DS_WAVE_END_CEASES &&
        out->npoints && o->stability) {
        out->loss = DS_WAVE_LOSS_CEASES;
        out->param_c = out->points[out->npoints - 1].param;
    }
    cont_free(&c);
    free(tp);
    if (st != DS_OK)
        ds_wave_cont_result_release(out);
    return st;
}
