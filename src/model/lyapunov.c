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
 * kernel": up to 7% less time at N = 50, a loss beyond L2). The copy is stepped by the Heun
 * scheme of step.c after the swarm's step from t_k to t_{k+1}: the predictor with J at v_k, the
 * corrector with J at the swarm's predicted velocity v~ = v_k + dt a_k (+ the velocity noise's
 * increment), the same stencils, the same m = 0 correction; so a copy is the derivative of the
 * swarm's discrete step (the heading noise's rotation applied to dv as to v). The predicted
 * velocity is recomputed here from v_k, r_k and D_k (saved by ds__lyap_before).
 *
 * The step's fast path (where no pair has m = 0): the Jacobians once per step for all copies
 * (SSE2), then each copy's predictor and corrector in one pass (tangent_fused, two agents per AVX2
 * register), the same operations as the two passes, so the same bits (tests/test_lyapunov.c, 5).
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
    free(ly->r0);
    free(ly->v0);
    free(ly->D0);
    free(ly->acc);
    free(ly->rp);
    free(ly->vp);
    free(ly->logs);
    free(ly->tend);
    free(ly->jac);
    free(ly->gram);
    free(ly->rlog);
    free(ly->gblk);
    free(ly->mring);
    free(ly->mblock);
    free(ly->mscratch);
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

/* The predictor of copy c from t_k (slot head = k + 1 mod L): acc, rp, vp, the predicted slot,
 * and Dp from the block column blk (the long pairs' sums at t_{k+1}). */
static void tangent_predict(const ds_swarm *s, struct ds__lyap *ly, size_t c, const double *blk,
                            size_t head) {
    const size_t n = ly->n, n2 = 2 * n, L = ly->L;
    const double dt = s->p.dt, *restrict J = ly->jac;
    const double *restrict r = ly->r + c * n2, *restrict v = ly->v + c * n2;
    const double *restrict D = ly->D + c * n2;
    double *restrict hist = ly->hist + c * ly->hlen, *restrict Dp = ly->Dp + c * n2;
    double *restrict acc = ly->acc, *restrict rp = ly->rp, *restrict vp = ly->vp;
    for (size_t q = 0; q < n; q++) {
        const double *j = J + 2 * q; /* field f of agent q at j + f 2n (the header's) */
        const double dvx = v[2 * q], dvy = v[2 * q + 1];
        const double ax = j[0] * dvx + j[n2] * dvy - j[4 * n2] * r[2 * q] + j[5 * n2] * D[2 * q];
        const double ay =
            j[n2] * dvx + j[1] * dvy - j[4 * n2] * r[2 * q + 1] + j[5 * n2] * D[2 * q + 1];
        acc[2 * q] = ax;
        acc[2 * q + 1] = ay;
        const double px = r[2 * q] + dt * dvx, py = r[2 * q + 1] + dt * dvy;
        rp[2 * q] = px;
        rp[2 * q + 1] = py;
        vp[2 * q] = dvx + dt * ax;
        vp[2 * q + 1] = dvy + dt * ay;
        double *h = hist + q * 4 * L;
        h[2 * head] = h[2 * (head + L)] = px;
        h[2 * head + 1] = h[2 * (head + L) + 1] = py;
        Dp[2 * q] = blk[2 * DS__BLOCK * q];
        Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
    }
}

/* The swarm's predicted velocity of agent q (step.c's predictor, recomputed from t_k). */
static void base_predicted(const ds_swarm *s, const struct ds__lyap *ly, size_t q, double w[2]) {
    const double cs = s->uniform ? s->c_self[0] : s->c_self[q];
    const double cd = s->uniform ? s->c_d[0] : s->c_d[q];
    const double vx = ly->v0[2 * q], vy = ly->v0[2 * q + 1];
    const double prop = s->p.alpha - s->p.beta * (vx * vx + vy * vy);
    const double ax = prop * vx - cs * ly->r0[2 * q] + cd * ly->D0[2 * q];
    const double ay = prop * vy - cs * ly->r0[2 * q + 1] + cd * ly->D0[2 * q + 1];
    w[0] = vx + s->p.dt * ax;
    w[1] = vy + s->p.dt * ay;
    if (s->dw && s->p.noise_kind != DS_NOISE_HEADING) {
        w[0] += s->dw[2 * q];
        w[1] += s->dw[2 * q + 1];
    }
}

/* Agent q's J(v) = (alpha - beta |v|^2) I - 2 beta v v^T at v_k and at the swarm's predicted
 * v~, and its coupling: in jac, the header's layout, shared by the copies. */
static void jacobians(const ds_swarm *s, struct ds__lyap *ly, size_t q) {
    const size_t f = 2 * ly->n;
    double b[2], *j = ly->jac + 2 * q;
    base_predicted(s, ly, q, b);
    const double al = s->p.alpha, be = s->p.beta;
    const double *u[2] = {ly->v0 + 2 * q, b};
    for (int h = 0; h < 2; h++) {
        const double x = u[h][0], y = u[h][1], prop = al - be * (x * x + y * y);
        j[2 * h * f] = prop - 2.0 * be * x * x;
        j[2 * h * f + 1] = prop - 2.0 * be * y * y;
        j[(2 * h + 1) * f] = j[(2 * h + 1) * f + 1] = -2.0 * be * x * y;
    }
    j[4 * f] = j[4 * f + 1] = s->uniform ? s->c_self[0] : s->c_self[q];
    j[5 * f] = j[5 * f + 1] = s->uniform ? s->c_d[0] : s->c_d[q];
}

/* The corrector of copy c: the committed (dr, dv) at t_{k+1} and its ring slot, then the m = 0
 * pairs' node-0 terms of Dp moved from the predicted to the committed positions. */
static void tangent_correct(const ds_swarm *s, struct ds__lyap *ly, size_t c, size_t head) {
    const size_t n = ly->n, n2 = 2 * n, L = ly->L;
    const double dt = s->p.dt;
    const int head_noise = s->dw && s->p.noise_kind == DS_NOISE_HEADING;
    double *r = ly->r + c * n2, *v = ly->v + c * n2, *Dp = ly->Dp + c * n2;
    double *hist = ly->hist + c * ly->hlen;
    for (size_t q = 0; q < n; q++) {
        const double *j = ly->jac + 2 * q; /* the header's layout */
        const double dvx = ly->vp[2 * q], dvy = ly->vp[2 * q + 1];
        const double ax =
            j[2 * n2] * dvx + j[3 * n2] * dvy - j[4 * n2] * ly->rp[2 * q] + j[5 * n2] * Dp[2 * q];
        const double ay = j[3 * n2] * dvx + j[2 * n2 + 1] * dvy - j[4 * n2] * ly->rp[2 * q + 1] +
                          j[5 * n2] * Dp[2 * q + 1];
        const double nrx = r[2 * q] + 0.5 * dt * (v[2 * q] + dvx);
        const double nry = r[2 * q + 1] + 0.5 * dt * (v[2 * q + 1] + dvy);
        double nvx = v[2 * q] + 0.5 * dt * (ly->acc[2 * q] + ax);
        double nvy = v[2 * q + 1] + 0.5 * dt * (ly->acc[2 * q + 1] + ay);
        if (head_noise) { /* the same rotation as the swarm's velocity */
            const double co = s->dw[2 * q], sn = s->dw[2 * q + 1], ux = nvx, uy = nvy;
            nvx = co * ux - sn * uy;
            nvy = co * uy + sn * ux;
        }
        r[2 * q] = nrx;
        r[2 * q + 1] = nry;
        v[2 * q] = nvx;
        v[2 * q + 1] = nvy;
        double *h = hist + q * 4 * L;
        h[2 * head] = h[2 * (head + L)] = nrx;
        h[2 * head + 1] = h[2 * (head + L) + 1] = nry;
    }
    for (size_t e = 0; e < s->pairs.nzero; e++) {
        const size_t i = s->pairs.zero_recv[e], j = s->pairs.zero_src[e];
        Dp[2 * i] += s->pairs.zero_w[e] * (r[2 * j] - ly->rp[2 * j]);
        Dp[2 * i + 1] += s->pairs.zero_w[e] * (r[2 * j + 1] - ly->rp[2 * j + 1]);
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define LYAP_FUSED 1

static inline __m128d swap2(__m128d a) {
    return _mm_shuffle_pd(a, a, 1);
}

/* Copy c's arrays for its fused step (tangent_fused). */
typedef struct {
    const double *J, *D, *blk, *W; /* W: the heading noise's (cos, sin) per agent, or NULL */
    double *r, *v, *Dp, *hist;
    size_t n2, L, head;
    double dt;
} fused_arg;

/* Agent q of tangent_fused with SSE2 (its (x, y) in one register). */
static inline void agent_sse2(const fused_arg *f, size_t q) {
    const size_t n2 = f->n2, e = 2 * q;
    const double *j = f->J + e;
    const __m128d dt = _mm_set1_pd(f->dt), hdt = _mm_set1_pd(0.5 * f->dt);
    const __m128d rq = _mm_loadu_pd(f->r + e), vq = _mm_loadu_pd(f->v + e);
    const __m128d cs = _mm_loadu_pd(j + 4 * n2), cd = _mm_loadu_pd(j + 5 * n2);
    __m128d dn;
    if (f->blk) {
        dn = _mm_loadu_pd(f->blk + 2 * DS__BLOCK * q);
        _mm_storeu_pd(f->Dp + e, dn);
    } else {
        dn = _mm_loadu_pd(f->Dp + e);
    }
    const __m128d a = _mm_add_pd(_mm_sub_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(j), vq),
                                                       _mm_mul_pd(_mm_loadu_pd(j + n2), swap2(vq))),
                                            _mm_mul_pd(cs, rq)),
                                 _mm_mul_pd(cd, _mm_loadu_pd(f->D + e)));
    const __m128d p = _mm_add_pd(rq, _mm_mul_pd(dt, vq));
    const __m128d pv = _mm_add_pd(vq, _mm_mul_pd(dt, a));
    const __m128d b =
        _mm_add_pd(_mm_sub_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(j + 2 * n2), pv),
                                         _mm_mul_pd(_mm_loadu_pd(j + 3 * n2), swap2(pv))),
                              _mm_mul_pd(cs, p)),
                   _mm_mul_pd(cd, dn));
    const __m128d nr = _mm_add_pd(rq, _mm_mul_pd(hdt, _mm_add_pd(vq, pv)));
    __m128d nv = _mm_add_pd(vq, _mm_mul_pd(hdt, _mm_add_pd(a, b)));
    if (f->W) /* the same rotation as the swarm's velocity */
        nv = _mm_add_pd(
            _mm_mul_pd(_mm_set1_pd(f->W[e]), nv),
            _mm_mul_pd(_mm_set1_pd(f->W[e + 1]), _mm_xor_pd(swap2(nv), _mm_set_pd(0.0, -0.0))));
    _mm_storeu_pd(f->r + e, nr);
    _mm_storeu_pd(f->v + e, nv);
    double *h = f->hist + q * 4 * f->L;
    _mm_storeu_pd(h + 2 * f->head, nr);
    _mm_storeu_pd(h + 2 * (f->head + f->L), nr);
}

#define LYAP_AVX2 __attribute__((target("avx2")))

/* agent_sse2 on agents q, q + 1 at once with AVX2 (lanes as two SSE2 registers side by side: the
 * swap is within each 128-bit half, so each lane sees agent_sse2's operations). */
LYAP_AVX2 static inline void agents_avx2(const fused_arg *f, size_t q) {
    const size_t n2 = f->n2, e = 2 * q;
    const double *j = f->J + e;
    const __m256d dt = _mm256_set1_pd(f->dt), hdt = _mm256_set1_pd(0.5 * f->dt);
    const __m256d rq = _mm256_loadu_pd(f->r + e), vq = _mm256_loadu_pd(f->v + e);
    const __m256d cs = _mm256_loadu_pd(j + 4 * n2), cd = _mm256_loadu_pd(j + 5 * n2);
    __m256d dn;
    if (f->blk) {
        const double *bk = f->blk + 2 * DS__BLOCK * q;
        dn = _mm256_set_m128d(_mm_loadu_pd(bk + 2 * DS__BLOCK), _mm_loadu_pd(bk));
        _mm256_storeu_pd(f->Dp + e, dn);
    } else {
        dn = _mm256_loadu_pd(f->Dp + e);
    }
    const __m256d a =
        _mm256_add_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(j), vq),
                                                  _mm256_mul_pd(_mm256_loadu_pd(j + n2),
                                                                _mm256_permute_pd(vq, 5))),
                                    _mm256_mul_pd(cs, rq)),
                      _mm256_mul_pd(cd, _mm256_loadu_pd(f->D + e)));
    const __m256d p = _mm256_add_pd(rq, _mm256_mul_pd(dt, vq));
    const __m256d pv = _mm256_add_pd(vq, _mm256_mul_pd(dt, a));
    const __m256d b =
        _mm256_add_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(j + 2 * n2), pv),
                                                  _mm256_mul_pd(_mm256_loadu_pd(j + 3 * n2),
                                                                _mm256_permute_pd(pv, 5))),
                                    _mm256_mul_pd(cs, p)),
                      _mm256_mul_pd(cd, dn));
    const __m256d nr = _mm256_add_pd(rq, _mm256_mul_pd(hdt, _mm256_add_pd(vq, pv)));
    __m256d nv = _mm256_add_pd(vq, _mm256_mul_pd(hdt, _mm256_add_pd(a, b)));
    if (f->W) {
        const __m256d w = _mm256_loadu_pd(f->W + e);
        const __m256d xs = _mm256_set_pd(0.0, -0.0, 0.0, -0.0);
        nv = _mm256_add_pd(
            _mm256_mul_pd(_mm256_movedup_pd(w), nv),
            _mm256_mul_pd(_mm256_permute_pd(w, 15), _mm256_xor_pd(_mm256_permute_pd(nv, 5), xs)));
    }
    _mm256_storeu_pd(f->r + e, nr);
    _mm256_storeu_pd(f->v + e, nv);
    const size_t L = f->L, hd = f->head;
    double *h = f->hist + q * 4 * L;
    const __m128d lo = _mm256_castpd256_pd128(nr), hi = _mm256_extractf128_pd(nr, 1);
    _mm_storeu_pd(h + 2 * hd, lo);
    _mm_storeu_pd(h + 2 * (hd + L), lo);
    _mm_storeu_pd(h + 4 * L + 2 * hd, hi);
    _mm_storeu_pd(h + 4 * L + 2 * (hd + L), hi);
}

/* agents_avx2 on the agents [0, n - n % 2), in one function (inlined, no call per pair). */
LYAP_AVX2 static void all_avx2(const fused_arg *f, size_t n) {
    for (size_t q = 0; q + 2 <= n; q += 2)
        agents_avx2(f, q);
}

/* Copy c's whole step, predictor and corrector of each agent in one pass (two agents at a time
 * with AVX2, else one with SSE2), where no pair has m = 0 (so nothing reads the predicted slot,
 * which is not written): Dp from the block column blk, or, blk NULL, as Dp holds it already. The
 * operations of tangent_predict and tangent_correct in their order, lane by lane, so the same
 * bits: the y lane's xy dx + yy dy is summed as yy dy + xy dx (addition commutes), and the
 * heading noise's rotation c x - s y is c x + s (-y), as in heun.c. */
static void tangent_fused(const ds_swarm *s, struct ds__lyap *ly, size_t c, const double *blk,
                          size_t head) {
    const size_t n = ly->n, n2 = 2 * n;
    const fused_arg f = {.J = ly->jac,
                         .D = ly->D + c * n2,
                         .blk = blk,
                         .W = s->dw && s->p.noise_kind == DS_NOISE_HEADING ? s->dw : NULL,
                         .r = ly->r + c * n2,
                         .v = ly->v + c * n2,
                         .Dp = ly->Dp + c * n2,
                         .hist = ly->hist + c * ly->hlen,
                         .n2 = n2,
                         .L = ly->L,
                         .head = head,
                         .dt = s->p.dt};
    size_t q = 0;
    if (ds__step_isa() != DS__ISA_SCALAR && ds__cpu_step_isa_supported(DS__ISA_AVX2)) {
        all_avx2(&f, n);
        q = n - n % 2;
    }
    for (; q < n; q++)
        agent_sse2(&f, q);
}

/* jacobians (above) of every agent with SSE2, the same operations lane by lane: |u|^2 as (u u) +
 * swap(u u) (the same sum in both lanes), 2 beta x x and 2 beta y y as (2 beta u) u, and the
 * off-diagonal -2 beta x y from the x lane of (-2 beta u) swap(u), broadcast. */
static void jacobians_sse2(const ds_swarm *s, struct ds__lyap *ly) {
    const __m128d al = _mm_set1_pd(s->p.alpha), be = _mm_set1_pd(s->p.beta);
    const __m128d tb = _mm_set1_pd(2.0 * s->p.beta), ntb = _mm_set1_pd(-2.0 * s->p.beta);
    const __m128d dt = _mm_set1_pd(s->p.dt);
    const double *W = s->dw && s->p.noise_kind != DS_NOISE_HEADING ? s->dw : NULL;
    const size_t n2 = 2 * ly->n;
    for (size_t q = 0; q < ly->n; q++) {
        double *j = ly->jac + 2 * q; /* field h at j + h 2n */
        const __m128d cs = _mm_set1_pd(s->uniform ? s->c_self[0] : s->c_self[q]);
        const __m128d cd = _mm_set1_pd(s->uniform ? s->c_d[0] : s->c_d[q]);
        __m128d u = _mm_loadu_pd(ly->v0 + 2 * q);
        for (int h = 0; h < 2; h++) {
            const __m128d uu = _mm_mul_pd(u, u);
            const __m128d prop = _mm_sub_pd(al, _mm_mul_pd(be, _mm_add_pd(uu, swap2(uu))));
            const __m128d off = _mm_mul_pd(_mm_mul_pd(ntb, u), swap2(u));
            _mm_storeu_pd(j + 2 * h * n2, _mm_sub_pd(prop, _mm_mul_pd(_mm_mul_pd(tb, u), u)));
            _mm_storeu_pd(j + (2 * h + 1) * n2, _mm_unpacklo_pd(off, off));
            if (h == 0) { /* the swarm's predicted velocity, as base_predicted */
                const __m128d a = _mm_add_pd(
                    _mm_sub_pd(_mm_mul_pd(prop, u), _mm_mul_pd(cs, _mm_loadu_pd(ly->r0 + 2 * q))),
                    _mm_mul_pd(cd, _mm_loadu_pd(ly->D0 + 2 * q)));
                u = _mm_add_pd(u, _mm_mul_pd(dt, a));
                if (W)
                    u = _mm_add_pd(u, _mm_loadu_pd(W + 2 * q));
            }
        }
        _mm_storeu_pd(j + 4 * n2, cs);
        _mm_storeu_pd(j + 5 * n2, cd);
    }
}

/* Whether the copies take the fused step: as the swarm's (step.c's can_fuse) where no pair has
 * m = 0; never when the tests force the two-pass step. */
static int can_fuse(const ds_swarm *s) {
    return ds__heun_available() && ds__step_path() != DS__STEP_TWO_PASS && !s->pairs.nzero;
}
#else
static int can_fuse(const ds_swarm *s) { /* no fused step in this build: the two passes */
    (void)s;
    return 0;
}
#endif

/* Copy c's step from t_k: its long pairs' block at a block start, then the fused step or the
 * predictor, the short pairs' sums and the corrector. */
static void tangent_step(ds_swarm *s, struct ds__lyap *ly, size_t c, uint64_t k, int fuse) {
    const uint64_t kb = k - k % DS__BLOCK;
    const size_t head = (size_t)((k + 1) % ly->L), n2 = 2 * ly->n;
    ds__pairs vw = view_of(s, ly, c);
    const double *hist = ly->hist + c * ly->hlen;
    double *Dp = ly->Dp + c * n2;
    if (ly->block_k != kb && c >= DS__MULTI_COPIES * ly->groups) /* else ds__lyap_multi_blocks */
        long_sums(s, &vw, hist, (size_t)((kb + 1) % ly->L));
    const double *blk = vw.block + 2 * (size_t)(k - kb);
#ifdef LYAP_FUSED
    if (fuse) {
        if (s->pairs.nshort) { /* committed slots only, without m = 0 */
            for (size_t q = 0; q < ly->n; q++) {
                Dp[2 * q] = blk[2 * DS__BLOCK * q];
                Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
            }
            ds__pairs_short(&vw, hist, head, Dp, s->p.threads);
            blk = NULL;
        }
        tangent_fused(s, ly, c, blk, head);
        return;
    }
#else
    (void)fuse;
#endif
    tangent_predict(s, ly, c, blk, head);
    ds__pairs_short(&vw, hist, head, Dp, s->p.threads);
    tangent_correct(s, ly, c, head);
}

void ds__lyap_before(ds_swarm *s) {
    struct ds__lyap *ly = s->lyap;
    const size_t n2 = 2 * s->n;
    memcpy(ly->r0, s->r, n2 * sizeof *ly->r0);
    memcpy(ly->v0, s->v, n2 * sizeof *ly->v0);
    memcpy(ly->D0, s->D, n2 * sizeof *ly->D0);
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
    const uint64_t k = s->k - 1; /* the step just taken: t_k -> t_{k+1} */
    const uint64_t kb = k - k % DS__BLOCK;
    const int fuse = can_fuse(s);
#ifdef LYAP_FUSED
    if (fuse)
        jacobians_sse2(s, ly);
    else
#endif
        for (size_t q = 0; q < ly->n; q++)
            jacobians(s, ly, q);
    if (ly->groups && ly->block_k != kb) /* the groups' long sums, four copies at a time */
        ds__lyap_multi_blocks(s, ly, (size_t)((kb + 1) % ly->L));
    for (size_t c = 0; c < ly->K; c++)
        tangent_step(s, ly, c, k, fuse);
    if (ly->groups)
        ds__lyap_multi_slot(ly, (size_t)((k + 1) % ly->L));
    ly->block_k = kb;
    double *t = ly->D; /* the corrector's sums become the next predictor's */
    ly->D = ly->Dp;
    ly->Dp = t;
    if ((s->k - ly->k0) % ly->every)
        return DS_OK;
    double logn[4 * 64], *lg = ly->K <= 4 * 64 ? logn : malloc(ly->K * sizeof *lg);
    if (!lg)
        return DS_ERR_NOMEM;
    const size_t transforms = ly->transforms;
    ds__lyap_qr(ly, lg);
    if (ly->groups && ly->transforms != transforms) /* the copies changed: their groups' rings */
        ds__lyap_multi_sync(ly);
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

static ds_status alloc_copies(struct ds__lyap *ly, size_t npad) {
    const size_t K = ly->K, n2 = 2 * ly->n;
    ly->hlen = ly->n * 4 * ly->L + 8;
    ly->blen = npad * 2 * DS__BLOCK;
    ly->hist = calloc(K * ly->hlen, sizeof *ly->hist);
    ly->block = aligned_alloc(64, K * ly->blen * sizeof *ly->block); /* a multiple of 64 bytes */
    double **arr[] = {&ly->r, &ly->v, &ly->D, &ly->Dp, &ly->r0, &ly->v0, &ly->D0};
    for (size_t q = 0; q < sizeof arr / sizeof arr[0]; q++)
        *arr[q] = calloc((q < 4 ? K : 1) * n2, sizeof **arr[q]);
    ly->acc = calloc(n2, sizeof *ly->acc);
    ly->jac = calloc(DS__LYAP_JAC * n2, sizeof *ly->jac);
    ly->gram = calloc(2 * K * K + K, sizeof *ly->gram);
    ly->rlog = calloc(K, sizeof *ly->rlog);
    ly->nbk = ly->every < ly->L ? ly->L / (size_t)ly->every + 2 : 0;
    ly->valid = 1;
    ly->gblk = calloc(ly->nbk ? ly->nbk * K * K : 1, sizeof *ly->gblk);
    ly->rp = calloc(n2, sizeof *ly->rp);
    ly->vp = calloc(n2, sizeof *ly->vp);
    if (!ly->hist || !ly->block || !ly->r || !ly->v || !ly->D || !ly->Dp || !ly->r0 || !ly->v0 ||
        !ly->D0 || !ly->acc || !ly->rp || !ly->vp || !ly->jac || !ly->gram || !ly->rlog ||
        !ly->gblk)
        return DS_ERR_NOMEM;
    memset(ly->block, 0, K * ly->blen * sizeof *ly->block);
    return DS_OK;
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
    if (st != DS_OK)
        return st;
    struct ds__lyap *ly = calloc(1, sizeof *ly);
    if (!ly)
        return DS_ERR_NOMEM;
    ly->K = lp->k;
    ly->n = s->n;
    ly->L = s->pairs.L;
    ly->k0 = s->k;
    const double every = floor(lp->interval / s->p.dt + 0.5);
    ly->every = every < 1.0 ? 1 : (uint64_t)every;
    ly->batches = lp->batches;
    ly->block_k = UINT64_MAX;
    if ((st = alloc_copies(ly, s->pairs.npad)) != DS_OK) {
        ds__lyap_free(ly);
        return st;
    }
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
    if ((st = ds__lyap_multi_start(s, ly)) != DS_OK) {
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
