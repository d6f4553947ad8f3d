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
#define AVX512 __attribute__((target("avx512f")))
#define INLINE static inline __attribute__((always_inline))

/* The three widths: the intrinsics' prefix, the swap of each agent's (x, y) and the broadcast of
 * its x lane. */
#define P128(op) _mm_##op
#define P256(op) _mm256_##op
#define P512(op) _mm512_##op
#define SWAP128(a) _mm_shuffle_pd(a, a, 1)
#define SWAP256(a) _mm256_permute_pd(a, 5)
#define SWAP512(a) _mm512_permute_pd(a, 0x55)
#define DUPX128(a) _mm_unpacklo_pd(a, a)
#define DUPX256(a) _mm256_movedup_pd(a)
#define DUPX512(a) _mm512_movedup_pd(a)

/* ------------------------------------------------------------------ the Jacobians */

/* The inputs of the Jacobians of one step: the swarm at t_k, its velocity noise's increment (or
 * NULL), the constant fields (c_self, c_d) and the output J (DS__LYAP_JAC fields of 2 n). */
typedef struct {
    const double *r, *v, *D, *W, *C;
    double *J;
    size_t n2;
    double al, be, dt;
} jac_arg;

/* The agents of one register from q on (VT, P, SWAP, DUPX: the width's): |u|^2 as (u u) +
 * swap(u u) (the same sum in both lanes), 2 beta x x and 2 beta y y as (2 beta u) u, the
 * off-diagonal -2 beta x y from the x lane of (-2 beta u) swap(u), broadcast; then u becomes the
 * swarm's predicted velocity (step.c's predictor). */
#define JAC_BODY(VT, P, SWAP, DUPX)                                                                \
    const size_t n2 = a->n2, e = 2 * q;                                                            \
    const VT al = P(set1_pd)(a->al), be = P(set1_pd)(a->be);                                       \
    const VT tb = P(set1_pd)(2.0 * a->be), ntb = P(set1_pd)(-2.0 * a->be);                         \
    const VT cs = P(loadu_pd)(a->C + e), cd = P(loadu_pd)(a->C + n2 + e);                          \
    VT u = P(loadu_pd)(a->v + e);                                                                  \
    for (int h = 0; h < 2; h++) {                                                                  \
        const VT uu = P(mul_pd)(u, u);                                                             \
        const VT prop = P(sub_pd)(al, P(mul_pd)(be, P(add_pd)(uu, SWAP(uu))));                     \
        const VT off = P(mul_pd)(P(mul_pd)(ntb, u), SWAP(u));                                      \
        P(storeu_pd)(a->J + 2 * h * n2 + e, P(sub_pd)(prop, P(mul_pd)(P(mul_pd)(tb, u), u)));      \
        P(storeu_pd)(a->J + (2 * h + 1) * n2 + e, DUPX(off));                                      \
        if (h == 0) {                                                                              \
            const VT acc =                                                                         \
                P(add_pd)(P(sub_pd)(P(mul_pd)(prop, u), P(mul_pd)(cs, P(loadu_pd)(a->r + e))),     \
                          P(mul_pd)(cd, P(loadu_pd)(a->D + e)));                                   \
            u = P(add_pd)(u, P(mul_pd)(P(set1_pd)(a->dt), acc));                                   \
            if (a->W)                                                                              \
                u = P(add_pd)(u, P(loadu_pd)(a->W + e));                                           \
        }                                                                                          \
    }

INLINE void jac_sse2(const jac_arg *a, size_t q){JAC_BODY(__m128d, P128, SWAP128, DUPX128)}

AVX512 INLINE void jac_avx512(const jac_arg *a, size_t q){JAC_BODY(__m512d, P512, SWAP512, DUPX512)}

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

/* Per width: the block column of the register's agents (each agent's row 2 B doubles apart), the
 * heading noise's rotation of nv by w = (cos, sin) per agent (c x + s (-y), c y + s x), and the
 * committed positions into each agent's ring slots head and head + L (and its float ring's). */
INLINE __m128d blk_sse2(const double *bk) {
    return _mm_loadu_pd(bk);
}

INLINE __m128d rot_sse2(__m128d w, __m128d nv) {
    return _mm_add_pd(
        _mm_mul_pd(DUPX128(w), nv),
        _mm_mul_pd(_mm_unpackhi_pd(w, w), _mm_xor_pd(SWAP128(nv), _mm_set_pd(0.0, -0.0))));
}

INLINE void ring_sse2(const ds__lyap_fused *f, size_t q, __m128d nr) {
    if (f->hist) { /* NULL where the copies keep only their float rings */
        double *h = f->hist + q * 4 * f->L;
        _mm_storeu_pd(h + 2 * f->head, nr);
        _mm_storeu_pd(h + 2 * (f->head + f->L), nr);
    }
    if (f->fhist) { /* the float ring's slots: each value rounded, as the corrector's */
        float *g = f->fhist + q * 4 * f->L;
        const __m128 x = _mm_cvtpd_ps(nr);
        _mm_storel_pi((__m64 *)(void *)(g + 2 * f->head), x);
        _mm_storel_pi((__m64 *)(void *)(g + 2 * (f->head + f->L)), x);
        if (f->slog && !f->hist) /* the slot log as the ring holds the position */
            _mm_storeu_pd(f->slog + 2 * q, _mm_cvtps_pd(x));
    }
    if (f->slog && f->hist)
        _mm_storeu_pd(f->slog + 2 * q, nr);
}

AVX2 INLINE __m256d blk_avx2(const double *bk) {
    return _mm256_set_m128d(_mm_loadu_pd(bk + 2 * DS__BLOCK), _mm_loadu_pd(bk));
}

AVX2 INLINE __m256d rot_avx2(__m256d w, __m256d nv) {
    const __m256d xs = _mm256_set_pd(0.0, -0.0, 0.0, -0.0);
    return _mm256_add_pd(_mm256_mul_pd(DUPX256(w), nv),
                         _mm256_mul_pd(_mm256_permute_pd(w, 15), _mm256_xor_pd(SWAP256(nv), xs)));
}

AVX2 INLINE void ring_avx2(const ds__lyap_fused *f, size_t q, __m256d nr) {
    ring_sse2(f, q, _mm256_castpd256_pd128(nr));
    ring_sse2(f, q + 1, _mm256_extractf128_pd(nr, 1));
}

AVX512 INLINE __m512d blk_avx512(const double *bk) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(blk_avx2(bk)), blk_avx2(bk + 4 * DS__BLOCK),
                              1);
}

AVX512 INLINE __m512d rot_avx512(__m512d w, __m512d nv) {
    const __m512i xs =
        _mm512_castpd_si512(_mm512_set_pd(0.0, -0.0, 0.0, -0.0, 0.0, -0.0, 0.0, -0.0));
    const __m512d sw = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(SWAP512(nv)), xs));
    return _mm512_add_pd(_mm512_mul_pd(DUPX512(w), nv),
                         _mm512_mul_pd(_mm512_permute_pd(w, 0xff), sw));
}

AVX512 INLINE void ring_avx512(const ds__lyap_fused *f, size_t q, __m512d nr) {
    ring_avx2(f, q, _mm512_castpd512_pd256(nr));
    ring_avx2(f, q + 2, _mm512_extractf64x4_pd(nr, 1));
}

/* The agents of one register from q on (the width's VT, P, SWAP and its blk_, rot_ and ring_
 * functions as BLK, ROT, RING): predictor and corrector in lyapunov.c's order, lane by lane. */
#define STEP_BODY(VT, P, SWAP, BLK, ROT, RING)                                                     \
    const size_t n2 = f->n2, e = 2 * q;                                                            \
    const double *j = f->J + e;                                                                    \
    const VT dt = P(set1_pd)(f->dt), hdt = P(set1_pd)(0.5 * f->dt);                                \
    const VT rq = P(loadu_pd)(f->r + e), vq = P(loadu_pd)(f->v + e);                               \
    const VT cs = P(loadu_pd)(f->C + e), cd = P(loadu_pd)(f->C + n2 + e);                          \
    VT dn;                                                                                         \
    if (f->blk) {                                                                                  \
        dn = BLK(f->blk + 2 * DS__BLOCK * q);                                                      \
        P(storeu_pd)(f->Dp + e, dn);                                                               \
    } else {                                                                                       \
        dn = P(loadu_pd)(f->Dp + e);                                                               \
    }                                                                                              \
    const VT a = P(add_pd)(P(sub_pd)(P(add_pd)(P(mul_pd)(P(loadu_pd)(j), vq),                      \
                                               P(mul_pd)(P(loadu_pd)(j + n2), SWAP(vq))),          \
                                     P(mul_pd)(cs, rq)),                                           \
                           P(mul_pd)(cd, P(loadu_pd)(f->D + e)));                                  \
    const VT p = P(add_pd)(rq, P(mul_pd)(dt, vq));                                                 \
    const VT pv = P(add_pd)(vq, P(mul_pd)(dt, a));                                                 \
    const VT b = P(add_pd)(P(sub_pd)(P(add_pd)(P(mul_pd)(P(loadu_pd)(j + 2 * n2), pv),             \
                                               P(mul_pd)(P(loadu_pd)(j + 3 * n2), SWAP(pv))),      \
                                     P(mul_pd)(cs, p)),                                            \
                           P(mul_pd)(cd, dn));                                                     \
    const VT nr = P(add_pd)(rq, P(mul_pd)(hdt, P(add_pd)(vq, pv)));                                \
    VT nv = P(add_pd)(vq, P(mul_pd)(hdt, P(add_pd)(a, b)));                                        \
    if (f->W) /* the same rotation as the swarm's velocity */                                      \
        nv = ROT(P(loadu_pd)(f->W + e), nv);                                                       \
    P(storeu_pd)(f->r + e, nr);                                                                    \
    P(storeu_pd)(f->v + e, nv);                                                                    \
    RING(f, q, nr);

INLINE void agent_sse2(const ds__lyap_fused *f,
                       size_t q){STEP_BODY(__m128d, P128, SWAP128, blk_sse2, rot_sse2, ring_sse2)}

AVX2 INLINE void agents_avx2(const ds__lyap_fused *f, size_t q){
    STEP_BODY(__m256d, P256, SWAP256, blk_avx2, rot_avx2, ring_avx2)}

AVX512 INLINE void agents_avx512(const ds__lyap_fused *f, size_t q){
    STEP_BODY(__m512d, P512, SWAP512, blk_avx512, rot_avx512, ring_avx512)}

/* The arguments copied to a local, as jac_all_avx512. */
AVX2 static void all_avx2(const ds__lyap_fused *fp, size_t q0, size_t n) {
    const ds__lyap_fused f = *fp;
    for (size_t q = q0; q + 2 <= n; q += 2)
        agents_avx2(&f, q);
}

/* The common case (the block column, no heading noise, the history only in float, a slot log)
 * in a loop of its own, where the compiler knows those pointers and drops their branches and
 * registers: 0.87 of the general loop's time at N = 50 (perf, K = 8); the same operations. */
AVX512 static void all_avx512(const ds__lyap_fused *fp, size_t n) {
    const ds__lyap_fused f = *fp;
    if (f.blk && !f.W && !f.hist && f.fhist && f.slog) {
        ds__lyap_fused g = f;
        g.W = NULL; /* constants the compiler sees */
        g.hist = NULL;
        for (size_t q = 0; q + 4 <= n; q += 4)
            agents_avx512(&g, q);
        return;
    }
    for (size_t q = 0; q + 4 <= n; q += 4)
        agents_avx512(&f, q);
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
