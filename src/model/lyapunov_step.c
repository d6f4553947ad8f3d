/*
 * lyapunov_step.c - the tangent copies' fast step (lyapunov.h): every agent's Jacobians of one
 * swarm step (ds__lyap_jacobians_fast) and one copy's predictor and corrector in one pass
 * (ds__lyap_fused_step), with SSE2 (one agent per register), AVX2 (two) or AVX-512F (four). Each
 * lane performs the portable step's operations (lyapunov.c: jacobians, tangent_predict,
 * tangent_correct) in their order, and the agents are independent, so every width gives the same
 * bits (tests/test_lyapunov.c, "fast paths"): the y lane's xy dx + yy dy is summed as yy dy + xy dx
 * (addition commutes), and the heading noise's rotation c x - s y is c x + s (-y), as in heun.c.
 * Built only for x86-64 with GCC or Clang (LYAP_FAST in lyapunov.h); nothing here fails.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "lyapunov.h"

#ifdef DS__LYAP_FAST
#include <immintrin.h>

#define AVX2 __attribute__((target("avx2")))
enum { PF = 4 };
#define AVX512 __attribute__((target("avx512f")))

static inline __m128d swap2(__m128d a) {
    return _mm_shuffle_pd(a, a, 1);
}

/* ------------------------------------------------------------------ the Jacobians */

/* The inputs of the Jacobians of one step: the swarm at t_k, its velocity noise's increment (or
 * NULL), the constant fields (c_self, c_d) and the output J (DS__LYAP_JAC fields of 2 n). */
typedef struct {
    const double *r, *v, *D, *W, *C;
    double *J;
    size_t n2;
    double al, be, dt;
} jac_arg;

/* Agent q with SSE2: |u|^2 as (u u) + swap(u u) (the same sum in both lanes), 2 beta x x and
 * 2 beta y y as (2 beta u) u, the off-diagonal -2 beta x y from the x lane of (-2 beta u)
 * swap(u), broadcast; then u becomes the swarm's predicted velocity (step.c's predictor). */
static inline void jac_sse2(const jac_arg *a, size_t q) {
    const size_t n2 = a->n2, e = 2 * q;
    const __m128d al = _mm_set1_pd(a->al), be = _mm_set1_pd(a->be);
    const __m128d tb = _mm_set1_pd(2.0 * a->be), ntb = _mm_set1_pd(-2.0 * a->be);
    const __m128d cs = _mm_loadu_pd(a->C + e), cd = _mm_loadu_pd(a->C + n2 + e);
    __m128d u = _mm_loadu_pd(a->v + e);
    for (int h = 0; h < 2; h++) {
        const __m128d uu = _mm_mul_pd(u, u);
        const __m128d prop = _mm_sub_pd(al, _mm_mul_pd(be, _mm_add_pd(uu, swap2(uu))));
        const __m128d off = _mm_mul_pd(_mm_mul_pd(ntb, u), swap2(u));
        _mm_storeu_pd(a->J + 2 * h * n2 + e, _mm_sub_pd(prop, _mm_mul_pd(_mm_mul_pd(tb, u), u)));
        _mm_storeu_pd(a->J + (2 * h + 1) * n2 + e, _mm_unpacklo_pd(off, off));
        if (h == 0) {
            const __m128d acc =
                _mm_add_pd(_mm_sub_pd(_mm_mul_pd(prop, u), _mm_mul_pd(cs, _mm_loadu_pd(a->r + e))),
                           _mm_mul_pd(cd, _mm_loadu_pd(a->D + e)));
            u = _mm_add_pd(u, _mm_mul_pd(_mm_set1_pd(a->dt), acc));
            if (a->W)
                u = _mm_add_pd(u, _mm_loadu_pd(a->W + e));
        }
    }
}

/* Agents q .. q + 3 with AVX-512F, jac_sse2's operations lane by lane (swap: permute 0x55;
 * the broadcast of the x lane: movedup). */
AVX512 static inline __attribute__((always_inline)) void jac_avx512(const jac_arg *a, size_t q) {
    const size_t n2 = a->n2, e = 2 * q;
    const __m512d al = _mm512_set1_pd(a->al), be = _mm512_set1_pd(a->be);
    const __m512d tb = _mm512_set1_pd(2.0 * a->be), ntb = _mm512_set1_pd(-2.0 * a->be);
    const __m512d cs = _mm512_loadu_pd(a->C + e), cd = _mm512_loadu_pd(a->C + n2 + e);
    __m512d u = _mm512_loadu_pd(a->v + e);
    for (int h = 0; h < 2; h++) {
        const __m512d uu = _mm512_mul_pd(u, u);
        const __m512d prop =
            _mm512_sub_pd(al, _mm512_mul_pd(be, _mm512_add_pd(uu, _mm512_permute_pd(uu, 0x55))));
        const __m512d off = _mm512_mul_pd(_mm512_mul_pd(ntb, u), _mm512_permute_pd(u, 0x55));
        _mm512_storeu_pd(a->J + 2 * h * n2 + e,
                         _mm512_sub_pd(prop, _mm512_mul_pd(_mm512_mul_pd(tb, u), u)));
        _mm512_storeu_pd(a->J + (2 * h + 1) * n2 + e, _mm512_movedup_pd(off));
        if (h == 0) {
            const __m512d acc = _mm512_add_pd(
                _mm512_sub_pd(_mm512_mul_pd(prop, u), _mm512_mul_pd(cs, _mm512_loadu_pd(a->r + e))),
                _mm512_mul_pd(cd, _mm512_loadu_pd(a->D + e)));
            u = _mm512_add_pd(u, _mm512_mul_pd(_mm512_set1_pd(a->dt), acc));
            if (a->W)
                u = _mm512_add_pd(u, _mm512_loadu_pd(a->W + e));
        }
    }
}

/* The arguments copied to a local, which no store through their pointers can alias (as heun.c's
 * run_avx512: else every iteration reloads them). */
AVX512 static void jac_all_avx512(const jac_arg *ap, size_t n) {
    const jac_arg a = *ap;
    for (size_t q = 0; q + 4 <= n; q += 4)
        jac_avx512(&a, q);
}

void ds__lyap_jacobians_fast(const ds_swarm *s, const struct ds__lyap *ly, double *J, int isa) {
    const jac_arg a = {.r = s->r,
                       .v = s->v,
                       .D = s->D,
                       .W = s->dw && s->p.noise_kind != DS_NOISE_HEADING ? s->dw : NULL,
                       .C = ly->jc,
                       .J = J,
                       .n2 = 2 * ly->n,
                       .al = s->p.alpha,
                       .be = s->p.beta,
                       .dt = s->p.dt};
    size_t q = 0;
    if (isa == DS__ISA_AVX512 && ds__cpu_step_isa_supported(DS__ISA_AVX512)) {
        jac_all_avx512(&a, ly->n);
        q = ly->n - ly->n % 4;
    }
    for (; q < ly->n; q++)
        jac_sse2(&a, q);
}

/* ------------------------------------------------------------------ the copy's step */

/* Agent q with SSE2 (its (x, y) in one register). */
static inline void agent_sse2(const ds__lyap_fused *f, size_t q) {
    const size_t n2 = f->n2, e = 2 * q;
    const double *j = f->J + e;
    const __m128d dt = _mm_set1_pd(f->dt), hdt = _mm_set1_pd(0.5 * f->dt);
    const __m128d rq = _mm_loadu_pd(f->r + e), vq = _mm_loadu_pd(f->v + e);
    const __m128d cs = _mm_loadu_pd(f->C + e), cd = _mm_loadu_pd(f->C + n2 + e);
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

/* agent_sse2 on agents q, q + 1 at once with AVX2 (lanes as two SSE2 registers side by side: the
 * swap is within each 128-bit half, so each lane sees agent_sse2's operations). */
AVX2 static inline __attribute__((always_inline)) void agents_avx2(const ds__lyap_fused *f,
                                                                   size_t q) {
    const size_t n2 = f->n2, e = 2 * q;
    const double *j = f->J + e;
    const __m256d dt = _mm256_set1_pd(f->dt), hdt = _mm256_set1_pd(0.5 * f->dt);
    const __m256d rq = _mm256_loadu_pd(f->r + e), vq = _mm256_loadu_pd(f->v + e);
    const __m256d cs = _mm256_loadu_pd(f->C + e), cd = _mm256_loadu_pd(f->C + n2 + e);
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

/* Agent q + i's committed position (lane pair i of nr) into its ring's slot head and head + L. */
AVX512 static inline __attribute__((always_inline)) void ring_avx512(const ds__lyap_fused *f,
                                                                     size_t q, __m512d nr) {
    const size_t L = f->L, hd = f->head;
    const __m256d lo = _mm512_castpd512_pd256(nr), hi = _mm512_extractf64x4_pd(nr, 1);
    const __m128d x[4] = {_mm256_castpd256_pd128(lo), _mm256_extractf128_pd(lo, 1),
                          _mm256_castpd256_pd128(hi), _mm256_extractf128_pd(hi, 1)};
    for (size_t i = 0; i < 4; i++) {
        double *h = f->hist + (q + i) * 4 * L;
        _mm_storeu_pd(h + 2 * hd, x[i]);
        _mm_storeu_pd(h + 2 * (hd + L), x[i]);
    }
}

/* agent_sse2 on agents q .. q + 3 with AVX-512F (the swap is within each 128-bit quarter:
 * permute 0x55; the rotation's lanes: movedup and permute 0xff of (cos, sin)). */
AVX512 static inline __attribute__((always_inline)) void agents_avx512(const ds__lyap_fused *f,
                                                                       size_t q) {
    const size_t n2 = f->n2, e = 2 * q;
    const double *j = f->J + e;
    const __m512d dt = _mm512_set1_pd(f->dt), hdt = _mm512_set1_pd(0.5 * f->dt);
    const __m512d rq = _mm512_loadu_pd(f->r + e), vq = _mm512_loadu_pd(f->v + e);
    const __m512d cs = _mm512_loadu_pd(f->C + e), cd = _mm512_loadu_pd(f->C + n2 + e);
    __m512d dn;
    if (f->blk) {
        const double *bk = f->blk + 2 * DS__BLOCK * q;
        const __m256d lo = _mm256_set_m128d(_mm_loadu_pd(bk + 2 * DS__BLOCK), _mm_loadu_pd(bk));
        const __m256d hi =
            _mm256_set_m128d(_mm_loadu_pd(bk + 6 * DS__BLOCK), _mm_loadu_pd(bk + 4 * DS__BLOCK));
        dn = _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
        _mm512_storeu_pd(f->Dp + e, dn);
    } else {
        dn = _mm512_loadu_pd(f->Dp + e);
    }
    const __m512d a =
        _mm512_add_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_loadu_pd(j), vq),
                                                  _mm512_mul_pd(_mm512_loadu_pd(j + n2),
                                                                _mm512_permute_pd(vq, 0x55))),
                                    _mm512_mul_pd(cs, rq)),
                      _mm512_mul_pd(cd, _mm512_loadu_pd(f->D + e)));
    const __m512d p = _mm512_add_pd(rq, _mm512_mul_pd(dt, vq));
    const __m512d pv = _mm512_add_pd(vq, _mm512_mul_pd(dt, a));
    const __m512d b =
        _mm512_add_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_loadu_pd(j + 2 * n2), pv),
                                                  _mm512_mul_pd(_mm512_loadu_pd(j + 3 * n2),
                                                                _mm512_permute_pd(pv, 0x55))),
                                    _mm512_mul_pd(cs, p)),
                      _mm512_mul_pd(cd, dn));
    const __m512d nr = _mm512_add_pd(rq, _mm512_mul_pd(hdt, _mm512_add_pd(vq, pv)));
    __m512d nv = _mm512_add_pd(vq, _mm512_mul_pd(hdt, _mm512_add_pd(a, b)));
    if (f->W) {
        const __m512d w = _mm512_loadu_pd(f->W + e);
        const __m512i xs =
            _mm512_castpd_si512(_mm512_set_pd(0.0, -0.0, 0.0, -0.0, 0.0, -0.0, 0.0, -0.0));
        const __m512d sw = _mm512_castsi512_pd(
            _mm512_xor_si512(_mm512_castpd_si512(_mm512_permute_pd(nv, 0x55)), xs));
        nv = _mm512_add_pd(_mm512_mul_pd(_mm512_movedup_pd(w), nv),
                           _mm512_mul_pd(_mm512_permute_pd(w, 0xff), sw));
    }
    _mm512_storeu_pd(f->r + e, nr);
    _mm512_storeu_pd(f->v + e, nv);
    ring_avx512(f, q, nr);
}

/* The arguments copied to a local, as jac_all_avx512. */
AVX2 static void all_avx2(const ds__lyap_fused *fp, size_t q0, size_t n) {
    const ds__lyap_fused f = *fp;
    for (size_t q = q0; q + 2 <= n; q += 2)
        agents_avx2(&f, q);
}

AVX512 static void all_avx512(const ds__lyap_fused *fp, size_t n) {
    const ds__lyap_fused f = *fp;
    for (size_t q = 0; q + 4 <= n; q += 4) {
        if (q + 4 * PF < n) /* the Jacobians of PF groups ahead, from L3 at the lag's end */
            for (size_t h = 0; h < DS__LYAP_JAC; h++)
                _mm_prefetch((const char *)(f.J + h * f.n2 + 2 * (q + 4 * PF)), _MM_HINT_T0);
        agents_avx512(&f, q);
    }
}

void ds__lyap_fused_step(const ds__lyap_fused *f, size_t n, int isa) {
    size_t q = 0;
    if (isa == DS__ISA_AVX512 && ds__cpu_step_isa_supported(DS__ISA_AVX512)) {
        all_avx512(f, n);
        q = n - n % 4;
    }
    if (isa != DS__ISA_SCALAR && ds__cpu_step_isa_supported(DS__ISA_AVX2)) {
        all_avx2(f, q, n);
        q = n - n % 2 > q ? n - n % 2 : q;
    }
    for (; q < n; q++)
        agent_sse2(f, q);
}
#endif
