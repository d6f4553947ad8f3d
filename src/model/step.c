/*
 * step.c - Heun's step (ds_swarm_step: the predictor, the rest of the delayed sum, the
 * corrector, or the fused pass of both) and the integration to a time (ds_swarm_integrate).
 *
 * One Heun step needs the delayed sum at t_n (predictor) and at t_{n+1} (corrector). With the
 * stencil nodes k-m-2, k-m-1, k-m (see internal.h), a pair with m >= 1 (tau >= dt) reads only
 * committed history at t_{n+1}, so the corrector's sum is exactly the next predictor's sum and one
 * O(N^2) sum per step suffices. A pair with m = 0 (tau < dt) also reads index n+1: the predicted
 * positions are written there for the corrector, and after the step the node-0 term of those few
 * pairs is corrected to the committed positions, so no unwritten history is ever read.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "switching.h"
#include "signal_speed.h"

#include <math.h>

/* The long pairs' (or links') sums of the block starting in slot head0. */
static void long_sums(ds_swarm *s, size_t head0) {
    if (s->p.graph != DS_GRAPH_ALL)
        ds__links_long(&s->pairs, &s->links, s->hist, head0, s->p.threads);
    else
        ds__pairs_long(&s->pairs, s->hist, head0, s->p.threads);
}

/* D at t = 0: as ds__pairsum, through the kernel of the run's graph. */
void ds__swarm_initial_sum(ds_swarm *s) {
    if (s->p.graph == DS_GRAPH_ALL) {
        ds__pairsum(&s->pairs, s->hist, 0, s->D, s->p.threads);
        return;
    }
    long_sums(s, 0);
    for (size_t i = 0; i < s->n; i++) {
        s->D[2 * i] = s->pairs.block[2 * DS__BLOCK * i];
        s->D[2 * i + 1] = s->pairs.block[2 * DS__BLOCK * i + 1];
    }
    ds__pairs_short(&s->pairs, s->hist, 0, s->D, s->p.threads);
}

/* The repulsion F (s->frep) at the evaluation index in slot head, with the receivers at pos: the
 * current form from pos alone, the delayed one through the pairs' stencils from the ring (at the
 * corrector its m = 0 pairs read the predicted slot, as the attraction's do). */
static void repulsion_at(ds_swarm *s, const double *pos, const double *hist, size_t head) {
    if (s->p.repulsion_delayed)
        ds__repulsion_delayed(&s->rep, &s->pairs, hist, head, pos, s->frep, s->p.threads);
    else
        ds__repulsion_current(&s->rep, pos, s->frep, s->p.threads);
}

/* Noise in the step: none, sqrt(2 D) dW on the velocity (W: 2 per agent), or on the heading
 * (W: 1 per agent), docs/model.md "Noise". */
enum { NOISE_OFF, NOISE_VEL, NOISE_HEAD };

/* The predictor half of a Heun step over the agents (the O(N) work matters at the paper's
 * N = 50): acceleration at t_k, the predicted state, its history slot, and the long pairs' sum
 * at t_{k+1} from the block. uni: every agent has the coupling of agent 0 (c_self[0], c_d[0]);
 * F: the repulsion at t_k or NULL; nk, W: the noise and its increments. Inlined into each call
 * with its constants. Stochastic Heun: the predicted velocity gets the increment once,
 * v~ = v + dt a + sqrt(2D) dW (nothing for the heading, whose rotation follows the step). */
static inline __attribute__((always_inline)) void
predictor(ds_swarm *s, const double *blk, size_t head, const int uni, const double alpha,
          const double beta, const double *F, const int nk, const double *W) {
    const size_t n = s->n, L = s->pairs.L, stride = 4 * L;
    const double dt = s->p.dt, cs0 = s->c_self[0], cd0 = s->c_d[0];
    const double *restrict cs = s->c_self, *restrict cd = s->c_d;
    double *restrict r = s->r, *restrict v = s->v, *restrict acc = s->acc;
    double *restrict rp = s->rp, *restrict vp = s->vp, *restrict Dp = s->Dp;
    const double *restrict D = s->D;
    double *restrict hist = s->hist;
    for (size_t q = 0; q < n; q++) {
        const double csq = uni ? cs0 : cs[q], cdq = uni ? cd0 : cd[q];
        double vx = v[2 * q], vy = v[2 * q + 1];
        double prop = alpha - beta * (vx * vx + vy * vy); /* alpha = beta = 1: 1 - |v|^2 */
        double ax = prop * vx - csq * r[2 * q] + cdq * D[2 * q];
        double ay = prop * vy - csq * r[2 * q + 1] + cdq * D[2 * q + 1];
        if (F) {
            ax += F[2 * q];
            ay += F[2 * q + 1];
        }
        acc[2 * q] = ax;
        acc[2 * q + 1] = ay;
        double px = r[2 * q] + dt * vx, py = r[2 * q + 1] + dt * vy;
        rp[2 * q] = px;
        rp[2 * q + 1] = py;
        double nvx = vx + dt * ax, nvy = vy + dt * ay;
        if (nk == NOISE_VEL) {
            nvx += W[2 * q];
            nvy += W[2 * q + 1];
        } /* the heading's rotation comes after the drift's step (corrector) */
        vp[2 * q] = nvx;
        vp[2 * q + 1] = nvy;
        double *h = hist + q * stride;
        h[2 * head] = h[2 * (head + L)] = px;
        h[2 * head + 1] = h[2 * (head + L) + 1] = py;
        Dp[2 * q] = blk[2 * DS__BLOCK * q];
        Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
    }
}

/* The corrector half: the committed state at t_{k+1} and its history slot; returns whether it
 * is finite. Parameters as predictor's (F: the repulsion at the predicted positions). The noise
 * enters with the same increment: v + dt/2 (a + a~) + sqrt(2D) dW, or for the heading that
 * velocity rotated by sqrt(2D) dW (the noise's exact flow after the drift's step: |v| kept). */
static inline __attribute__((always_inline)) int corrector(ds_swarm *s, size_t head, const int uni,
                                                           const double alpha, const double beta,
                                                           const double *F, const int nk,
                                                           const double *W) {
    const size_t n = s->n, L = s->pairs.L, stride = 4 * L;
    const double dt = s->p.dt, cs0 = s->c_self[0], cd0 = s->c_d[0];
    const double *restrict cs = s->c_self, *restrict cd = s->c_d;
    double *restrict r = s->r, *restrict v = s->v;
    const double *restrict acc = s->acc, *restrict rp = s->rp, *restrict vp = s->vp;
    const double *restrict Dp = s->Dp;
    double *restrict hist = s->hist;
    int finite = 1;
    for (size_t q = 0; q < n; q++) {
        const double csq = uni ? cs0 : cs[q], cdq = uni ? cd0 : cd[q];
        double vx = vp[2 * q], vy = vp[2 * q + 1];
        double prop = alpha - beta * (vx * vx + vy * vy); /* alpha = beta = 1: 1 - |v|^2 */
        double ax = prop * vx - csq * rp[2 * q] + cdq * Dp[2 * q];
        double ay = prop * vy - csq * rp[2 * q + 1] + cdq * Dp[2 * q + 1];
        if (F) {
            ax += F[2 * q];
            ay += F[2 * q + 1];
        }
        /* Locals, so nothing is reloaded from memory the compiler cannot prove unaliased. */
        const double nrx = r[2 * q] + 0.5 * dt * (v[2 * q] + vx);
        const double nry = r[2 * q + 1] + 0.5 * dt * (v[2 * q + 1] + vy);
        double nvx = v[2 * q] + 0.5 * dt * (acc[2 * q] + ax);
        double nvy = v[2 * q + 1] + 0.5 * dt * (acc[2 * q + 1] + ay);
        if (nk == NOISE_VEL) {
            nvx += W[2 * q];
            nvy += W[2 * q + 1];
        } else if (nk == NOISE_HEAD) { /* v rotated by the angle whose cosine and sine are W */
            const double c = W[2 * q], sn = W[2 * q + 1], ux = nvx, uy = nvy;
            nvx = c * ux - sn * uy;
            nvy = c * uy + sn * ux;
        }
        r[2 * q] = nrx;
        r[2 * q + 1] = nry;
        v[2 * q] = nvx;
        v[2 * q + 1] = nvy;
        double *h = hist + q * stride;
        h[2 * head] = h[2 * (head + L)] = nrx;
        h[2 * head + 1] = h[2 * (head + L) + 1] = nry;
        finite &= isfinite(nrx + nry + nvx + nvy);
    }
    return finite;
}

/* The long pairs' sums of the block holding index k + 1, computed at its start from committed
 * history (internal.h); after a restart inside a block they are recomputed from the same ring
 * slots, so the bits are those of an uninterrupted run. Not with a finite signal speed, whose
 * kernel sums every link at every step. */
static ds_status block_start(ds_swarm *s, uint64_t kb) {
    if (s->block_k == kb || s->sig)
        return DS_OK;
    int skip = 0; /* time-varying delays: the links that switch in this block (switching.h) */
    ds_status st = s->tv ? ds__tv_block(s->tv, &s->pairs, s->k, s->p.threads, &skip) : DS_OK;
    if (st != DS_OK)
        return st;
    if (!skip)
        long_sums(s, (size_t)((kb + 1) % s->pairs.L));
    if (s->pairs.split && (st = s->pairs.split->status) != DS_OK) {
        s->pairs.split->status = DS_OK; /* reported once; the next step computes the block again */
        return st;
    }
    s->block_k = kb;
    return DS_OK;
}

/* The two half steps with their constants: the paper's model (one coupling for every agent,
 * (1 - |v|^2) v, no repulsion, no noise) gets loops compiled for it, with its constants in
 * registers: the same values, so the same bits as the general loops, about 10% less time per
 * step at N = 50; the general loops once per noise kind. */
static void predict(ds_swarm *s, const double *blk, size_t head, int paper, const double *F,
                    int nk) {
    const double *W = s->dw, al = s->p.alpha, be = s->p.beta;
    if (paper)
        predictor(s, blk, head, 1, 1.0, 1.0, NULL, NOISE_OFF, NULL);
    else if (nk == NOISE_VEL)
        predictor(s, blk, head, 0, al, be, F, NOISE_VEL, W);
    else if (nk == NOISE_HEAD)
        predictor(s, blk, head, 0, al, be, F, NOISE_HEAD, W);
    else
        predictor(s, blk, head, 0, al, be, F, NOISE_OFF, NULL);
}

static int correct(ds_swarm *s, size_t head, int paper, const double *F, int nk) {
    const double *W = s->dw, al = s->p.alpha, be = s->p.beta;
    if (paper)
        return corrector(s, head, 1, 1.0, 1.0, NULL, NOISE_OFF, NULL);
    if (nk == NOISE_VEL)
        return corrector(s, head, 0, al, be, F, NOISE_VEL, W);
    if (nk == NOISE_HEAD)
        return corrector(s, head, 0, al, be, F, NOISE_HEAD, W);
    return corrector(s, head, 0, al, be, F, NOISE_OFF, NULL);
}

/*
 * The fused step: predictor and corrector of each agent in one pass, its predicted state in
 * registers (no acc, rp, vp arrays and no predicted ring write). Valid when the corrector's sum
 * Dp needs no predicted position: no pair with m = 0 (whose node 0 reads index k + 1), no
 * time-varying delays, no finite signal speed and no repulsion (which couples the predicted
 * positions of all agents). Then Dp is the block's long sums plus the short pairs' terms, which
 * read only committed indices and so are summed before the pass, exactly as sum_next would after
 * the predictor. heun.c computes every value by the same operations, in the same order, as
 * predictor and corrector, in vector registers, so the bits are those of the two passes
 * (test_swarm compares them). A build without a vector path for it keeps the two passes (a
 * plain C loop of both halves measured slower than they are: the compiler keeps it scalar).
 */

/* Whether the step may fuse its two passes (the conditions above). */
static int can_fuse(const ds_swarm *s) {
    /* Automatic: with AVX2 or AVX-512 only; the SSE2 pass (one agent per iteration) measured 7%
     * slower than the two passes at N = 50, so it runs only when forced (the tests). */
    int fuse = ds__step_path() >= 0 ? ds__step_path() != DS__STEP_TWO_PASS
                                    : ds__heun_available() && ds__heun_isa() != DS__ISA_SCALAR;
    return fuse && !s->frep && !s->sig && !s->tv && !s->pairs.nzero;
}

/* The fused step (heun.c) on the swarm's arrays. */
static int fused(ds_swarm *s, const double *blk, size_t head, int nk) {
    ds__heun h = {.n = s->n,
                  .L = s->pairs.L,
                  .head = head,
                  .dt = s->p.dt,
                  .alpha = s->p.alpha,
                  .beta = s->p.beta,
                  .cs0 = s->c_self[0],
                  .cd0 = s->c_d[0],
                  .cs = s->uniform ? NULL : s->c_self,
                  .cd = s->uniform ? NULL : s->c_d,
                  .D = s->D,
                  .blk = blk,
                  .W = nk == NOISE_OFF ? NULL : s->dw,
                  .r = s->r,
                  .v = s->v,
                  .Dp = s->Dp,
                  .hist = s->hist,
                  .nk = nk == NOISE_VEL    ? DS__HEUN_NOISE_VEL
                        : nk == NOISE_HEAD ? DS__HEUN_NOISE_HEAD
                                           : DS__HEUN_NOISE_OFF};
    return ds__heun_fused(&h, ds__step_isa());
}

/* The rest of the delayed sum at t_{k+1} (slot head) into Dp after the predictor: the short
 * pairs' terms and the time-varying delays' (the long ones came from the block), or, with a
 * finite signal speed, the whole sum with the receivers at the predicted positions
 * (signal_speed.h; a failure leaves the state and the iterations' starts as they were). */
static ds_status sum_next(ds_swarm *s, size_t head) {
    if (s->sig) {
        ds_status st = ds__signal_sum(s->sig, s->rp, s->hist, head, s->Dp, s->sig_s, s->sig_s2, 0,
                                      s->p.threads);
        if (st != DS_OK)
            return st;
        double *t = s->sig_s; /* the solved delays become the next step's starts */
        s->sig_s = s->sig_s2;
        s->sig_s2 = t;
        return DS_OK;
    }
    ds__pairs_short(&s->pairs, s->hist, head, s->Dp, s->p.threads);
    if (s->tv)
        ds__tv_step(s->tv, &s->pairs, s->hist, head, s->k, s->Dp, s->p.threads);
    return DS_OK;
}

/* The pairs with m = 0 read index k + 1 in the sum at t_{k+1}, predicted then: their node-0 term
 * is corrected to the committed positions (swarm.c's header). The list is sorted by receiver:
 * each receiver's corrections are summed in registers and added once (a chain through memory
 * would cost a store-forwarding delay per entry). */
static void zero_correction(ds_swarm *s) {
    const double *restrict r = s->r, *restrict rp = s->rp;
    double *restrict Dp = s->Dp;
    for (size_t e = 0; e < s->pairs.nzero;) {
        const size_t i = s->pairs.zero_recv[e];
        double cx = 0.0, cy = 0.0;
        do {
            size_t j = s->pairs.zero_src[e];
            double w = s->pairs.zero_w[e];
            cx += w * (r[2 * j] - rp[2 * j]);
            cy += w * (r[2 * j + 1] - rp[2 * j + 1]);
        } while (++e < s->pairs.nzero && s->pairs.zero_recv[e] == i);
        Dp[2 * i] += cx;
        Dp[2 * i + 1] += cy;
    }
}

ds_status ds_swarm_step(ds_swarm *s) {
    if (!s)
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    const size_t L = s->pairs.L;
    const uint64_t kb = s->k - s->k % DS__BLOCK;
    ds_status st = block_start(s, kb);
    if (st != DS_OK)
        return st;
    const double *blk = s->pairs.block + 2 * (size_t)(s->k - kb);
    const size_t head = (size_t)((s->k + 1) % L);
    /* Without repulsion or noise nothing is computed or added (the paper's bits and cost). */
    const double *F = s->frep;
    if (F)
        repulsion_at(s, s->r, s->hist, (size_t)(s->k % L));
    const int nk = !s->dw                                ? NOISE_OFF
                   : s->p.noise_kind == DS_NOISE_HEADING ? NOISE_HEAD
                                                         : NOISE_VEL;
    if (s->dw)
        ds__noise_fill(s, s->k, s->dw);
    if (s->lyap) /* the step's Jacobians for the tangent copies, from t_k (lyapunov.c) */
        ds__lyap_before(s);
    const int paper = s->uniform && !F && !s->dw && s->p.alpha == 1.0 && s->p.beta == 1.0;
    int finite;
    if (can_fuse(s)) {
        if (s->pairs.nshort) { /* committed indices only (heun_fused) */
            for (size_t q = 0; q < s->n; q++) {
                s->Dp[2 * q] = blk[2 * DS__BLOCK * q];
                s->Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
            }
            ds__pairs_short(&s->pairs, s->hist, head, s->Dp, s->p.threads);
            blk = NULL;
        }
        finite = fused(s, blk, head, nk);
    } else {
        predict(s, blk, head, paper, F, nk);
        if ((st = sum_next(s, head)) != DS_OK)
            return st;
        if (F)
            repulsion_at(s, s->rp, s->hist, head);
        finite = correct(s, head, paper, F, nk);
        if (!s->sig)
            zero_correction(s);
    }
    if (s->tv) /* switches taking effect at index k + 1 (switching.h) */
        ds__tv_after(s->tv, &s->pairs, s->hist, head, s->k, s->Dp);
    double *Dp = s->Dp; /* the two sums swap roles: the corrector's becomes the next predictor's */
    s->Dp = s->D;
    s->D = Dp;
    s->k++;
    if (!finite) {
        s->stop = DS_STOP_DIVERGED;
        return DS_OK;
    }
    ds__window_update(s);
    return s->lyap ? ds__lyap_after(s) : DS_OK;
}

ds_status ds_swarm_integrate(ds_swarm *s, double t_end, ds_step_fn on_step, void *ctx,
                             ds_stop_reason *reason) {
    /* Compared in floating point before the conversion, which would be undefined for an
     * absurd ratio; DS_MAX_STEPS converts exactly. */
    if (!s || !isfinite(t_end) || t_end < 0.0 || !(floor(t_end / s->p.dt + 0.5) <= DS_MAX_STEPS))
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    const uint64_t k_end = (uint64_t)floor(t_end / s->p.dt + 0.5);
    if (k_end < s->k)
        return DS_ERR_INVALID; /* t_end lies before now by more than dt / 2 */
    if (!s->window_resolved || s->window_pending) {
        /* The automatic window; refused, with nothing changed, when it starts before now. */
        ds_status st = ds__window_change(s, 0.8 * t_end, t_end);
        if (st != DS_OK)
            return st;
    }
    s->stop = DS_STOP_NONE;
    while (s->k < k_end) {
        ds_status st = ds_swarm_step(s);
        if (st != DS_OK)
            return st;
        if (s->stop == DS_STOP_DIVERGED)
            break;
        if (on_step && on_step(ctx, s)) {
            s->stop = DS_STOP_INTERRUPTED;
            break;
        }
    }
    if (s->stop == DS_STOP_NONE)
        s->stop = DS_STOP_FINISHED;
    if (reason)
        *reason = s->stop;
    return DS_OK;
}
