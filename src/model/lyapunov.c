/*
 * lyapunov.c - K tangent copies of the linearised DDE riding along a swarm, their Benettin QR and
 * the Lyapunov exponents with batch-means standard errors (ds_swarm_lyapunov_start,
 * ds_swarm_lyapunov; docs/analysis.md, "Lyapunov exponents").
 *
 * Tangent of agent i (no repulsion, static delays):
 *     d(dr_i)/dt = dv_i,
 *     d(dv_i)/dt = J(v_i) dv_i - c_self[i] dr_i + c_d[i] sum_j W_ij dr_j(t - tau_ij),
 *     J(v) = (alpha - beta |v|^2) I - 2 beta v v^T.
 * The delayed sum is linear in the positions, so a copy's is the swarm's own pair kernel
 * (ds__pairs_long, ds__pairs_short, ds__links_long) applied to the copy's history ring, through a
 * view of the swarm's pairs whose block buffer is the copy's; or, for copies 0 .. 4 G - 1 where
 * lyapunov_multi.c gives them groups of four (AVX-512F, a group's window within half of L2), the
 * four-copy kernel of pairs_multi.c on a ring interleaving the four, kept equal to theirs: the same
 * bits per copy, one pass over the stencils and no shifts (docs/benchmarks.md, "The four-copy
 * kernel": up to 7% less time at N = 50, a loss beyond L2); or, where the stencils are stored and
 * symmetric, the float kernel of pairs_float.c on a float copy of the copy's ring (lyapunov_multi.c
 * keeps it; docs/analysis.md, "The copies' long pairs in float"), which then serves every copy
 * and the groups are not formed. The copy is stepped by the Heun
 * scheme of step.c after the swarm's step from t_k to t_{k+1}: the predictor with J at v_k, the
 * corrector with J at the swarm's predicted velocity v~ = v_k + dt a_k (+ the velocity noise's
 * increment), the same stencils, the same m = 0 correction; so a copy is the derivative of the
 * swarm's discrete step (the heading noise's rotation applied to dv as to v). The Jacobians of a
 * step are computed from the swarm's state before it (ds__lyap_before) and kept, with the heading
 * noise, while the copies lag: they take their pending steps (up to DS__LYAP_LAG) copy by copy,
 * so each copy's ring stays in the caches across its blocks, when the lag is full or a QR is due
 * (lyapunov.h); the order of each copy's operations is that of a step-by-step run.
 *
 * The step's fast path (where no pair has m = 0): the Jacobians once per step for all copies
 * and each copy's predictor and corrector in one pass (lyapunov_step.c, up to four agents per
 * AVX-512F register), the same operations as the two passes, so the same bits
 * (tests/test_lyapunov.c, 5).
 *
 * QR: every `every` steps from the start, the K copies' R in the inner product of the discretised
 * state (the header's; lyapunov_qr.c: Cholesky QR, Gram-Schmidt where that loses accuracy), the
 * copies orthonormalised where their conditioning asks for it, applied to every part of a copy
 * (ring, r, v, delayed sum, block sums: all linear in the copy). The log of each column's norm
 * is recorded per
 * interval with the interval's end time; ds_swarm_lyapunov averages the intervals inside the
 * window. Everything is serial over the copies and agents and the pair kernels are
 * thread-count independent, so the exponents are too.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "lyapunov.h"
#include "pairs_float.h"
#include "pairs_multi.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ds_lyapunov_params_default(ds_lyapunov_params *lp) {
    if (!lp)
        return;
    lp->k = 1;
    lp->interval = 1.0;
    lp->seed = 1;
    lp->batches = 10;
}

void ds__lyap_free(struct ds__lyap *ly) {
    if (!ly)
        return;
    free(ly->hist);
    free(ly->r);
    free(ly->v);
    free(ly->D);
    free(ly->Dp);
    free(ly->block);
    free(ly->jc);
    free(ly->wbuf);
    free(ly->acc);
    free(ly->rp);
    free(ly->vp);
    free(ly->logs);
    free(ly->tend);
    free(ly->jac);
    free(ly->gram);
    free(ly->rlog);
    free(ly->gblk);
    free(ly->gscr);
    free(ly->slog);
    free(ly->mring);
    free(ly->mblock);
    free(ly->mscratch);
    free(ly->fring);
    free(ly->fscratch);
    free(ly);
}

/* The swarm's pairs with copy c's block buffer: the kernels write only block (and scratch). */
static ds__pairs view_of(const ds_swarm *s, const struct ds__lyap *ly, size_t c) {
    ds__pairs v = s->pairs;
    v.block = ly->block + c * ly->blen;
    return v;
}

static void long_sums(ds_swarm *s, ds__pairs *vw, const double *hist, size_t head0) {
    if (s->p.graph != DS_GRAPH_ALL)
        ds__links_long(vw, &s->links, hist, head0, s->p.threads);
    else
        ds__pairs_long(vw, hist, head0, s->p.threads);
}

/* Copy c's pending step p (the swarm's step kfirst + p): its Jacobians, the heading noise, the
 * copy's sums at t_k and t_{k+1} (D and Dp swap roles at every step), the ring slot of t_{k+1}
 * and the step's row of the copy's slot log (lyapunov.h; or NULL). */
typedef struct {
    const double *J, *W;
    double *D, *Dp, *slog;
    size_t head;
} tstep;

static tstep step_of(const struct ds__lyap *ly, size_t c, size_t p) {
    const size_t n2 = 2 * ly->n, row = (size_t)((ly->kfirst + p - ly->k0) % ly->every);
    double *a = ly->D, *b = ly->Dp;
    return (tstep){.J = ly->jac + p * DS__LYAP_JAC * n2,
                   .slog = ly->slog ? ly->slog + c * ly->slen + n2 * row : NULL,
                   .W = ly->wbuf ? ly->wbuf + p * n2 : NULL,
                   .D = (p % 2 ? b : a) + c * n2,
                   .Dp = (p % 2 ? a : b) + c * n2,
                   .head = (size_t)((ly->kfirst + p + 1) % ly->L)};
}

/* Whether pending step p starts a block for the copies (a new one since the step before). */
static int new_block(const struct ds__lyap *ly, size_t p) {
    const uint64_t k = ly->kfirst + p, kb = k - k % DS__BLOCK;
    return kb != (p ? (k - 1) - (k - 1) % DS__BLOCK : ly->block_k);
}

/* The predictor of copy c from t_k: acc, rp, vp, the predicted slot, and Dp from the block
 * column blk (the long pairs' sums at t_{k+1}). */
static void tangent_predict(const ds_swarm *s, struct ds__lyap *ly, size_t c, const double *blk,
                            const tstep *t) {
    const size_t n = ly->n, n2 = 2 * n, L = ly->L, head = t->head;
    const double dt = s->p.dt, *restrict J = t->J, *restrict C = ly->jc;
    const double *restrict r = ly->r + c * n2, *restrict v = ly->v + c * n2;
    const double *restrict D = t->D;
    double *restrict hist = ds__lyap_ring(ly, c), *restrict Dp = t->Dp;
    double *restrict acc = ly->acc, *restrict rp = ly->rp, *restrict vp = ly->vp;
    for (size_t q = 0; q < n; q++) {
        const double *j = J + 2 * q; /* field f of agent q at j + f 2n (the header's) */
        const double cs = C[2 * q], cd = C[n2 + 2 * q];
        const double dvx = v[2 * q], dvy = v[2 * q + 1];
        const double ax = j[0] * dvx + j[n2] * dvy - cs * r[2 * q] + cd * D[2 * q];
        const double ay = j[n2] * dvx + j[1] * dvy - cs * r[2 * q + 1] + cd * D[2 * q + 1];
        acc[2 * q] = ax;
        acc[2 * q + 1] = ay;
        const double px = r[2 * q] + dt * dvx, py = r[2 * q + 1] + dt * dvy;
        rp[2 * q] = px;
        rp[2 * q + 1] = py;
        vp[2 * q] = dvx + dt * ax;
        vp[2 * q + 1] = dvy + dt * ay;
        if (hist) { /* the predicted slot, for the short pairs */
            double *h = hist + q * 4 * L;
            h[2 * head] = h[2 * (head + L)] = px;
            h[2 * head + 1] = h[2 * (head + L) + 1] = py;
        }
        Dp[2 * q] = blk[2 * DS__BLOCK * q];
        Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
    }
}

/* The swarm's predicted velocity of agent q (step.c's predictor, from its state at t_k). */
static void base_predicted(const ds_swarm *s, size_t q, double w[2]) {
    const double cs = s->uniform ? s->c_self[0] : s->c_self[q];
    const double cd = s->uniform ? s->c_d[0] : s->c_d[q];
    const double vx = s->v[2 * q], vy = s->v[2 * q + 1];
    const double prop = s->p.alpha - s->p.beta * (vx * vx + vy * vy);
    const double ax = prop * vx - cs * s->r[2 * q] + cd * s->D[2 * q];
    const double ay = prop * vy - cs * s->r[2 * q + 1] + cd * s->D[2 * q + 1];
    w[0] = vx + s->p.dt * ax;
    w[1] = vy + s->p.dt * ay;
    if (s->dw && s->p.noise_kind != DS_NOISE_HEADING) {
        w[0] += s->dw[2 * q];
        w[1] += s->dw[2 * q + 1];
    }
}

/* Agent q's J(v) = (alpha - beta |v|^2) I - 2 beta v v^T at v_k and at the swarm's predicted
 * v~: fields 0 - 3 of J (the header's layout), shared by the copies. */
static void jacobians(const ds_swarm *s, size_t n, size_t q, double *J) {
    const size_t f = 2 * n;
    double b[2], *j = J + 2 * q;
    base_predicted(s, q, b);
    const double al = s->p.alpha, be = s->p.beta;
    const double *u[2] = {s->v + 2 * q, b};
    for (int h = 0; h < 2; h++) {
        const double x = u[h][0], y = u[h][1], prop = al - be * (x * x + y * y);
        j[2 * h * f] = prop - 2.0 * be * x * x;
        j[2 * h * f + 1] = prop - 2.0 * be * y * y;
        j[(2 * h + 1) * f] = j[(2 * h + 1) * f + 1] = -2.0 * be * x * y;
    }
}

/* The corrector of copy c: the committed (dr, dv) at t_{k+1} and its ring slot (and its float
 * ring's), then the m = 0
 * pairs' node-0 terms of Dp moved from the predicted to the committed positions. */
static void tangent_correct(const ds_swarm *s, struct ds__lyap *ly, size_t c, const tstep *t) {
    const size_t n = ly->n, n2 = 2 * n, L = ly->L, head = t->head;
    const double dt = s->p.dt, *C = ly->jc, *W = t->W;
    double *r = ly->r + c * n2, *v = ly->v + c * n2, *Dp = t->Dp;
    double *hist = ds__lyap_ring(ly, c);
    float *fhist = ly->fring ? ly->fring + c * ly->fhlen : NULL;
    for (size_t q = 0; q < n; q++) {
        const double *j = t->J + 2 * q; /* the header's layout */
        const double cs = C[2 * q], cd = C[n2 + 2 * q];
        const double dvx = ly->vp[2 * q], dvy = ly->vp[2 * q + 1];
        const double ax = j[2 * n2] * dvx + j[3 * n2] * dvy - cs * ly->rp[2 * q] + cd * Dp[2 * q];
        const double ay =
            j[3 * n2] * dvx + j[2 * n2 + 1] * dvy - cs * ly->rp[2 * q + 1] + cd * Dp[2 * q + 1];
        const double nrx = r[2 * q] + 0.5 * dt * (v[2 * q] + dvx);
        const double nry = r[2 * q + 1] + 0.5 * dt * (v[2 * q + 1] + dvy);
        double nvx = v[2 * q] + 0.5 * dt * (ly->acc[2 * q] + ax);
        double nvy = v[2 * q + 1] + 0.5 * dt * (ly->acc[2 * q + 1] + ay);
        if (W) { /* the same rotation as the swarm's velocity */
            const double co = W[2 * q], sn = W[2 * q + 1], ux = nvx, uy = nvy;
            nvx = co * ux - sn * uy;
            nvy = co * uy + sn * ux;
        }
        r[2 * q] = nrx;
        r[2 * q + 1] = nry;
        v[2 * q] = nvx;
        v[2 * q + 1] = nvy;
        if (hist) {
            double *h = hist + q * 4 * L;
            h[2 * head] = h[2 * (head + L)] = nrx;
            h[2 * head + 1] = h[2 * (head + L) + 1] = nry;
        }
        if (fhist) { /* the float ring's slot, as the fused step writes it */
            float *g = fhist + q * 4 * L;
            g[2 * head] = g[2 * (head + L)] = (float)nrx;
            g[2 * head + 1] = g[2 * (head + L) + 1] = (float)nry;
        }
        if (t->slog) { /* the slot log's row, as the ring holds the position */
            t->slog[2 * q] = hist ? nrx : (double)(float)nrx;
            t->slog[2 * q + 1] = hist ? nry : (double)(float)nry;
        }
    }
    for (size_t e = 0; e < s->pairs.nzero; e++) {
        const size_t i = s->pairs.zero_recv[e], j = s->pairs.zero_src[e];
        Dp[2 * i] += s->pairs.zero_w[e] * (r[2 * j] - ly->rp[2 * j]);
        Dp[2 * i + 1] += s->pairs.zero_w[e] * (r[2 * j + 1] - ly->rp[2 * j + 1]);
    }
}

/* Whether the copies take the fused step (lyapunov_step.c): as the swarm's (step.c's can_fuse)
 * where no pair has m = 0; never when the tests force the two-pass step. */
static int can_fuse(const ds_swarm *s) {
#ifdef DS__LYAP_FAST
    return ds__heun_available() && ds__step_path() != DS__STEP_TWO_PASS && !s->pairs.nzero;
#else
    (void)s;
    return 0;
#endif
}

/* Copy c's long pairs' block sums where pending step p starts a block (the groups' come from
 * ds__lyap_multi_block): the float kernel's where it serves, else the double one's. */
static void copy_block(ds_swarm *s, struct ds__lyap *ly, size_t c, size_t p) {
    const uint64_t k = ly->kfirst + p, kb = k - k % DS__BLOCK;
    if (c < DS__MULTI_COPIES * ly->groups || !new_block(ly, p))
        return;
    if (ly->fring) {
        ds__lyap_float_block(s, ly, c, (size_t)((kb + 1) % ly->L));
        return;
    }
    ds__pairs vw = view_of(s, ly, c);
    long_sums(s, &vw, ds__lyap_ring(ly, c), (size_t)((kb + 1) % ly->L));
}

/* Copy c's block column of pending step p (its long sums at t_{k+1}). */
static const double *column_of(const struct ds__lyap *ly, size_t c, size_t p) {
    const uint64_t k = ly->kfirst + p;
    return ly->block + c * ly->blen + 2 * (size_t)(k % DS__BLOCK);
}

#ifdef DS__LYAP_FAST
/* Copy c's fused step's arguments for its step t from the block column blk (or NULL). */
static ds__lyap_fused fused_of(const ds_swarm *s, struct ds__lyap *ly, size_t c, const tstep *t,
                               const double *blk) {
    return (ds__lyap_fused){.J = t->J,
                            .C = ly->jc,
                            .D = t->D,
                            .blk = blk,
                            .W = t->W,
                            .r = ly->r + c * 2 * ly->n,
                            .v = ly->v + c * 2 * ly->n,
                            .Dp = t->Dp,
                            .hist = ds__lyap_ring(ly, c),
                            .fhist = ly->fring ? ly->fring + c * ly->fhlen : NULL,
                            .slog = t->slog,
                            .n2 = 2 * ly->n,
                            .L = ly->L,
                            .head = t->head,
                            .dt = s->p.dt};
}

#endif

/* Copy c's pending step p: its long pairs' block at a block start, then the fused step or the
 * predictor, the short pairs' sums and the corrector. */
static void tangent_step(ds_swarm *s, struct ds__lyap *ly, size_t c, size_t p, int fuse) {
    const tstep t = step_of(ly, c, p);
    const double *hist = ds__lyap_ring(ly, c), *blk = column_of(ly, c, p);
    copy_block(s, ly, c, p);
    ds__pairs vw; /* the copy's view of the pairs (296 bytes), made where a kernel needs it */
    if (s->pairs.nshort || !fuse)
        vw = view_of(s, ly, c);
#ifdef DS__LYAP_FAST
    if (fuse) {
        if (s->pairs.nshort) { /* committed slots only, without m = 0 */
            for (size_t q = 0; q < ly->n; q++) {
                t.Dp[2 * q] = blk[2 * DS__BLOCK * q];
                t.Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
            }
            ds__pairs_short(&vw, hist, t.head, t.Dp, s->p.threads);
            blk = NULL;
        }
        const ds__lyap_fused f = fused_of(s, ly, c, &t, blk);
        ds__lyap_fused_step(&f, ly->n, ds__step_isa());
        return;
    }
#else
    (void)fuse;
#endif
    tangent_predict(s, ly, c, blk, &t);
    if (hist) /* else no pair is short (ly->fonly) */
        ds__pairs_short(&vw, hist, t.head, t.Dp, s->p.threads);
    tangent_correct(s, ly, c, &t);
}

/* The swarm's step kfirst + pend about to be taken (step.c, after the noise is drawn): its
 * Jacobians and heading noise into the pending step's buffers. */
void ds__lyap_before(ds_swarm *s) {
    struct ds__lyap *ly = s->lyap;
    const size_t n2 = 2 * ly->n;
    if (!ly->pend)
        ly->kfirst = s->k;
    double *J = ly->jac + ly->pend * DS__LYAP_JAC * n2;
    if (ly->wbuf)
        memcpy(ly->wbuf + ly->pend * n2, s->dw, n2 * sizeof *s->dw);
#ifdef DS__LYAP_FAST
    if (can_fuse(s)) {
        ds__lyap_jacobians_fast(s, ly, J, ds__step_isa());
        return;
    }
#endif
    for (size_t q = 0; q < ly->n; q++)
        jacobians(s, ly->n, q, J);
}

/* The pending steps, copy by copy (group by group), each through all of them. */
static void take_pending(ds_swarm *s, struct ds__lyap *ly) {
    const int fuse = can_fuse(s);
    for (size_t g = 0; g < ly->groups; g++)
        for (size_t p = 0; p < ly->pend; p++) {
            const uint64_t k = ly->kfirst + p;
            if (new_block(ly, p)) /* the group's long sums, four copies at a time */
                ds__lyap_multi_block(s, ly, g, (size_t)((k - k % DS__BLOCK + 1) % ly->L));
            for (size_t c = DS__MULTI_COPIES * g; c < DS__MULTI_COPIES * (g + 1); c++)
                tangent_step(s, ly, c, p, fuse);
            ds__lyap_multi_slot(ly, g, (size_t)((k + 1) % ly->L));
        }
    for (size_t c = DS__MULTI_COPIES * ly->groups; c < ly->K; c++)
        for (size_t p = 0; p < ly->pend; p++)
            tangent_step(s, ly, c, p, fuse);
    if (!ly->pend)
        return;
    const uint64_t last = ly->kfirst + ly->pend - 1;
    ly->block_k = last - last % DS__BLOCK;
    if (ly->pend % 2) { /* the corrector's sums become the next predictor's */
        double *t = ly->D;
        ly->D = ly->Dp;
        ly->Dp = t;
    }
    ly->kfirst += ly->pend;
    ly->pend = 0;
}

void ds__lyap_sync(ds_swarm *s) {
    if (s && s->lyap)
        take_pending(s, s->lyap);
}

/* Records the interval ending now: K logs and the time. */
static ds_status record(struct ds__lyap *ly, const double *logn, double t) {
    if (ly->nint == ly->cap) {
        size_t cap = ly->cap ? 2 * ly->cap : 64;
        double *lg = realloc(ly->logs, cap * ly->K * sizeof *lg);
        if (!lg)
            return DS_ERR_NOMEM;
        ly->logs = lg;
        double *te = realloc(ly->tend, cap * sizeof *te);
        if (!te)
            return DS_ERR_NOMEM;
        ly->tend = te;
        ly->cap = cap;
    }
    memcpy(ly->logs + ly->nint * ly->K, logn, ly->K * sizeof *logn);
    ly->tend[ly->nint++] = t;
    return DS_OK;
}

ds_status ds__lyap_after(ds_swarm *s) {
    struct ds__lyap *ly = s->lyap;
    ly->pend++;
    const int due = (s->k - ly->k0) % ly->every == 0;
    if (ly->pend < ly->lag && !due)
        return DS_OK;
    take_pending(s, ly);
    if (!due)
        return DS_OK;
    double logn[4 * 64], *lg = ly->K <= 4 * 64 ? logn : malloc(ly->K * sizeof *lg);
    if (!lg)
        return DS_ERR_NOMEM;
    const size_t transforms = ly->transforms;
    ds__lyap_qr(ly, lg);
    if (ly->groups && ly->transforms != transforms) /* the copies changed: their groups' rings */
        ds__lyap_multi_sync(ly);
    if (ly->fring && ly->transforms != transforms) /* and their float rings */
        ds__lyap_float_sync(ly);
    ds_status st = record(ly, lg, (double)s->k * s->p.dt);
    if (lg != logn)
        free(lg);
    return st;
}

/* The refusals of ds_swarm_lyapunov_start for the model and lp (DS_PARAM_NONE: lp's). */
static ds_status check_start(const ds_swarm *s, const ds_lyapunov_params *lp, ds_param_id *field,
                             char *msg, size_t len) {
    *field = DS_PARAM_NONE;
    if (s->lyap || s->stop == DS_STOP_DIVERGED || s->pairs.split)
        return ds__say(msg, len, DS_ERR_STATE,
                       s->lyap          ? "the swarm has tangent copies already"
                       : s->pairs.split ? "a run split across processes has no tangent copies"
                                        : "the run diverged");
    const char *what = NULL;
    if (s->p.repulsion > 0.0)
        *field = DS_PARAM_REPULSION, what = "the repulsion's";
    else if (s->p.switch_rate > 0.0)
        *field = DS_PARAM_SWITCH_RATE, what = "switching delays'";
    else if (s->p.modulation_eps != 0.0)
        *field = DS_PARAM_MODULATION, what = "modulated delays'";
    else if (s->sig)
        *field = DS_PARAM_SIGNAL_SPEED, what = "a finite signal speed's";
    if (what)
        return ds__say(msg, len, DS_ERR_INVALID, "Lyapunov exponents do not cover %s linearisation",
                       what);
    if (lp->k < 1 || lp->k > 4 * s->n)
        return ds__say(msg, len, DS_ERR_INVALID, "%zu exponents: between 1 and 4N = %zu", lp->k,
                       4 * s->n);
    if (!(lp->interval > 0.0) || !(lp->interval / s->p.dt < 1e15))
        return ds__say(msg, len, DS_ERR_INVALID, "QR interval %g: must be > 0 and finite",
                       lp->interval);
    if (lp->batches < 2)
        return ds__say(msg, len, DS_ERR_INVALID, "%zu batches: at least 2", lp->batches);
    return DS_OK;
}

static size_t lag_req; /* ds__lyap_set_lag: 0, the default */

void ds__lyap_set_lag(size_t lag) {
    lag_req = lag;
}

/* The lag (lyapunov.h): the tests' or DS__LYAP_LAG, halved while the pending Jacobians would
 * pass DS__LYAP_BUF (64 steps up to N = 1024: 4 MiB; at N = 1000, bench_lyapunov --lag: 64 steps
 * 0.88 - 0.90 of the time of 16 with K = 4 and 8 in double; with the float kernel 128 steps were
 * not faster than 64 at N = 50, 150 or 1000: docs/benchmarks.md). */
static size_t lag_for(size_t n) {
    size_t lag = lag_req ? lag_req : DS__LYAP_LAG;
    while (!lag_req && lag > 1 && lag * DS__LYAP_JAC * 2 * n * sizeof(double) > DS__LYAP_BUF)
        lag /= 2;
    return lag;
}

/* A bound on the bytes of k copies (alloc_copies' buffers, the four-copy groups' rings, which
 * hold as much as their copies' own, or the float rings and their kernel's scratch, and the
 * lag's Jacobians) of s with a QR every `every` steps;
 * DS_ERR_TOO_BIG where they and the run's estimate pass the memory limit (max_memory), which a
 * kernel's overcommitted memory would otherwise meet only as the copies are written. */
static ds_status check_memory(const ds_swarm *s, size_t k, uint64_t every, char *msg, size_t len) {
    const double n = (double)s->n, L = (double)s->pairs.L, K = (double)k;
    const double nbk = every < s->pairs.L ? L / (double)every + 2.0 : 1.0;
    const int flt = ds__lyap_float_serves(s); /* a float ring a copy (half), and no groups */
    const double per = (flt ? 1.5 : 2.0) * (n * 4.0 * L + 16.0) +
                       (double)s->pairs.npad * 2.0 * DS__BLOCK + 8.0 * n;
    const double lag = (double)lag_for(s->n);
    const double fscr = flt ? (double)ds__pairs_float_scratch(
                                  &s->pairs, ds__pairs_float_buffers(&s->pairs, s->p.threads))
                            : 0.0;
    const double gscr = (double)ds__lyap_gram_scratch(k, s->pairs.L) +
                        (every < s->pairs.L ? K * 2.0 * n * (double)every : 0.0); /* slot logs */
    const double bytes = 8.0 * (K * per + lag * (DS__LYAP_JAC + 2.0) * 2.0 * n + 10.0 * n +
                                (3.0 + DS__LYAP_SUBS * nbk) * K * K + fscr + gscr);
    const double run = (double)ds_params_memory_estimate(&s->p);
    const double limit = (double)ds_memory_limit(s->p.max_memory), gb = 1073741824.0;
    if (run + bytes <= limit)
        return DS_OK;
    return ds__say(msg, len, DS_ERR_TOO_BIG,
                   "%zu tangent copies need %.3g GB besides the run's %.3g GB: above the memory "
                   "limit of %.3g GB (max_memory, by default the physical memory)",
                   k, bytes / gb, run / gb, limit / gb);
}

static ds_status alloc_copies(struct ds__lyap *ly, size_t npad, int heading) {
    const size_t K = ly->K, n2 = 2 * ly->n;
    ly->hlen = ly->n * 4 * ly->L + 8;
    ly->blen = npad * 2 * DS__BLOCK;
    ly->lag = lag_for(ly->n);
    ly->hist = calloc(K * ly->hlen, sizeof *ly->hist);
    ly->block = aligned_alloc(64, K * ly->blen * sizeof *ly->block); /* a multiple of 64 bytes */
    double **arr[] = {&ly->r, &ly->v, &ly->D, &ly->Dp};
    for (size_t q = 0; q < sizeof arr / sizeof arr[0]; q++)
        *arr[q] = calloc(K * n2, sizeof **arr[q]);
    ly->acc = calloc(n2, sizeof *ly->acc);
    ly->jc = calloc(2 * n2, sizeof *ly->jc);
    ly->jac = calloc(ly->lag * DS__LYAP_JAC * n2, sizeof *ly->jac);
    ly->wbuf = heading ? calloc(ly->lag * n2, sizeof *ly->wbuf) : NULL;
    ly->gram = calloc(2 * K * K + K, sizeof *ly->gram);
    ly->rlog = calloc(K, sizeof *ly->rlog);
    ly->nbk = ly->every < ly->L ? ly->L / (size_t)ly->every + 2 : 0;
    ly->valid = 1;
    ly->gblk = calloc(ly->nbk ? ly->nbk * DS__LYAP_SUBS * K * K : 1, sizeof *ly->gblk);
    ly->gscr = calloc(ds__lyap_gram_scratch(K, ly->L), sizeof *ly->gscr);
    ly->slen = ly->nbk ? n2 * (size_t)ly->every : 0;
    ly->slog = ly->nbk ? calloc(K * ly->slen, sizeof *ly->slog) : NULL;
    ly->rp = calloc(n2, sizeof *ly->rp);
    ly->vp = calloc(n2, sizeof *ly->vp);
    if (!ly->hist || !ly->block || !ly->r || !ly->v || !ly->D || !ly->Dp || !ly->acc || !ly->rp ||
        !ly->vp || !ly->jc || !ly->jac || (heading && !ly->wbuf) || !ly->gram || !ly->rlog ||
        !ly->gblk || !ly->gscr || (ly->nbk && !ly->slog))
        return DS_ERR_NOMEM;
    memset(ly->block, 0, K * ly->blen * sizeof *ly->block);
    return DS_OK;
}

/* The constant fields of the Jacobians (lyapunov.h): each agent's c_self and c_d, twice. */
static void constant_fields(const ds_swarm *s, struct ds__lyap *ly) {
    const size_t n2 = 2 * ly->n;
    for (size_t q = 0; q < ly->n; q++) {
        const double cs = s->uniform ? s->c_self[0] : s->c_self[q];
        const double cd = s->uniform ? s->c_d[0] : s->c_d[q];
        ly->jc[2 * q] = ly->jc[2 * q + 1] = cs;
        ly->jc[n2 + 2 * q] = ly->jc[n2 + 2 * q + 1] = cd;
    }
}

/* Copy c's start: (dr, dv) of agent q from the normals of counters (c, q, 0 or 1) under seed, dr
 * constant in the whole ring. */
static void initial_copy(struct ds__lyap *ly, uint64_t seed, size_t c) {
    const size_t n = ly->n, L = ly->L;
    for (size_t q = 0; q < n; q++) {
        double z[4];
        for (uint32_t h = 0; h < 2; h++) {
            const uint32_t ctr[4] = {(uint32_t)c, (uint32_t)q, h, (uint32_t)(q >> 32)};
            double u[2];
            ds__uniform2(seed, DS__TAG_LYAPUNOV, ctr, u);
            const double rad = sqrt(-2.0 * log(u[0])), ph = 6.283185307179586 * u[1];
            z[2 * h] = rad * cos(ph);
            z[2 * h + 1] = rad * sin(ph);
        }
        double *r = ly->r + 2 * n * c, *v = ly->v + 2 * n * c;
        r[2 * q] = z[0];
        r[2 * q + 1] = z[1];
        v[2 * q] = z[2];
        v[2 * q + 1] = z[3];
        double *h = ly->hist + c * ly->hlen + q * 4 * L;
        for (size_t e = 0; e < 2 * L; e++) {
            h[2 * e] = z[0];
            h[2 * e + 1] = z[1];
        }
    }
}

ds_status ds_swarm_lyapunov_start(ds_swarm *s, const ds_lyapunov_params *lp, ds_param_id *field,
                                  char *msg, size_t msg_len) {
    ds_param_id f = DS_PARAM_NONE;
    if (field)
        *field = DS_PARAM_NONE;
    if (!s || !lp)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no swarm or no parameters");
    ds_status st = check_start(s, lp, &f, msg, msg_len);
    if (field)
        *field = f;
    const double every = floor(lp->interval / s->p.dt + 0.5);
    if (st == DS_OK)
        st = check_memory(s, lp->k, every < 1.0 ? 1 : (uint64_t)every, msg, msg_len);
    if (st != DS_OK)
        return st;
    struct ds__lyap *ly = calloc(1, sizeof *ly);
    if (!ly)
        return DS_ERR_NOMEM;
    ly->K = lp->k;
    ly->n = s->n;
    ly->L = s->pairs.L;
    ly->k0 = s->k;
    ly->every = every < 1.0 ? 1 : (uint64_t)every;
    ly->batches = lp->batches;
    ly->block_k = UINT64_MAX;
    ly->kfirst = s->k;
    const int heading = s->dw && s->p.noise_kind == DS_NOISE_HEADING;
    if ((st = alloc_copies(ly, s->pairs.npad, heading)) != DS_OK) {
        ds__lyap_free(ly);
        return st;
    }
    constant_fields(s, ly);
    double *scratch = malloc(ly->K * sizeof *scratch);
    if (!scratch) {
        ds__lyap_free(ly);
        return DS_ERR_NOMEM;
    }
    for (size_t c = 0; c < ly->K; c++)
        initial_copy(ly, lp->seed, c);
    ds__lyap_mgs(ly, scratch);
    free(scratch);
    const size_t head = (size_t)(s->k % ly->L), n2 = 2 * s->n;
    for (size_t c = 0; c < ly->K; c++) { /* the delayed sum at t_0, as ds__swarm_initial_sum */
        ds__pairs vw = view_of(s, ly, c);
        long_sums(s, &vw, ly->hist + c * ly->hlen, head);
        for (size_t q = 0; q < s->n; q++) {
            ly->D[c * n2 + 2 * q] = vw.block[2 * DS__BLOCK * q];
            ly->D[c * n2 + 2 * q + 1] = vw.block[2 * DS__BLOCK * q + 1];
        }
        ds__pairs_short(&vw, ly->hist + c * ly->hlen, head, ly->D + c * n2, s->p.threads);
    }
    if ((st = ds__lyap_float_start(s, ly)) != DS_OK ||
        (st = ds__lyap_multi_start(s, ly)) != DS_OK) {
        ds__lyap_free(ly);
        return st;
    }
    s->lyap = ly;
    return DS_OK;
}

/* The batch-means standard error of the K rates of intervals [i0, i1) (length T each) in nb
 * contiguous batches, the first (i1 - i0) % nb of them one interval longer. */
static void batch_errors(const struct ds__lyap *ly, size_t i0, size_t i1, size_t nb, double T,
                         double *se) {
    const size_t K = ly->K, m = i1 - i0;
    for (size_t c = 0; c < K; c++) {
        double sum = 0.0, sum2 = 0.0;
        for (size_t b = 0, i = i0; b < nb; b++) {
            const size_t len = m / nb + (b < m % nb);
            double acc = 0.0;
            for (size_t e = 0; e < len; e++, i++)
                acc += ly->logs[i * K + c];
            const double rate = acc / ((double)len * T);
            sum += rate;
            sum2 += rate * rate;
        }
        const double mean = sum / (double)nb, var = (sum2 - sum * mean) / (double)(nb - 1);
        se[c] = nb < 2 ? NAN : sqrt((var > 0.0 ? var : 0.0) / (double)nb);
    }
}

ds_status ds_swarm_lyapunov(const ds_swarm *s, double *exponents, double *stderrs,
                            ds_lyapunov_info *info) {
    if (!s)
        return DS_ERR_INVALID;
    const struct ds__lyap *ly = s->lyap;
    if (!ly)
        return DS_ERR_STATE;
    const double T = (double)ly->every * s->p.dt, h = 0.5 * s->p.dt;
    const int win = s->window_resolved && !s->window_pending;
    size_t i0 = 0, i1 = 0;
    for (size_t i = 0; i < ly->nint; i++) { /* the intervals are in time order */
        const int in = !win || (ly->tend[i] - T >= s->w1 - h && ly->tend[i] <= s->w2 + h);
        if (in && i1 == i0)
            i0 = i, i1 = i + 1;
        else if (in)
            i1 = i + 1;
    }
    if (i1 == i0)
        return DS_ERR_STATE;
    const size_t m = i1 - i0, K = ly->K, nb = m < ly->batches ? m : ly->batches;
    for (size_t c = 0; exponents && c < K; c++) {
        double acc = 0.0;
        for (size_t i = i0; i < i1; i++)
            acc += ly->logs[i * K + c];
        exponents[c] = acc / ((double)m * T);
    }
    if (stderrs)
        batch_errors(ly, i0, i1, nb, T, stderrs);
    if (info)
        *info = (ds_lyapunov_info){.k = K,
                                   .intervals = m,
                                   .batches = nb,
                                   .t1 = ly->tend[i0] - T,
                                   .t2 = ly->tend[i1 - 1],
                                   .interval = T};
    return DS_OK;
}
