/*
 * heun.c - the fused Heun step of step.c in vector registers: predictor and corrector of each
 * agent in one pass (step.c, "The fused step", says when it applies), with SSE2 (one agent per
 * 128-bit register, its (x, y)) on every x86-64 CPU, and AVX-512F (four agents per register) where
 * the CPU has it, AVX2 (two agents per register) where it has that but not AVX-512, chosen at
 * run time.
 *
 * The bits are those of the scalar predictor and corrector (step.c): each component is computed
 * by the same operations in the same order, IEEE addition and multiplication being correctly
 * rounded lane by lane. The two places where the scalar code mixes components are rebuilt from
 * swapped lanes: |v|^2 = vx vx + vy vy is (v v) + swap(v v), the same in both lanes because
 * addition commutes; the divergence test sums ((rx + ry) + vx) + vy in the even lane exactly as
 * the scalar code does. The heading noise's rotation (c x - s y, c y + s x) is c v plus s times
 * swap(v) with the x lane's sign flipped (c x - s y and c x + s (-y) are the same number). With
 * -ffp-contract=off (CMake) no multiply-add is fused in either version.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"

#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#define DS__AVX512 __attribute__((target("avx512f")))
#define DS__AVX2 __attribute__((target("avx2")))

/* One agent, q, with SSE2: the body of heun_fused (step.c) on (x, y) pairs; returns whether its
 * committed state is finite. */
static inline __attribute__((always_inline)) int agent_sse2(const ds__heun *hp, size_t q,
                                                            const int uni, const int nk) {
    const size_t L = hp->L, stride = 4 * L;
    const __m128d dt = _mm_set1_pd(hp->dt), hdt = _mm_set1_pd(0.5 * hp->dt);
    const __m128d alpha = _mm_set1_pd(hp->alpha), beta = _mm_set1_pd(hp->beta);
    const __m128d cs = _mm_set1_pd(uni ? hp->cs0 : hp->cs[q]);
    const __m128d cd = _mm_set1_pd(uni ? hp->cd0 : hp->cd[q]);
    const __m128d xsign = _mm_set_pd(0.0, -0.0);
    const __m128d r = _mm_loadu_pd(hp->r + 2 * q), v = _mm_loadu_pd(hp->v + 2 * q);
    __m128d dn;
    if (hp->blk) {
        dn = _mm_loadu_pd(hp->blk + 2 * DS__BLOCK * q);
        _mm_storeu_pd(hp->Dp + 2 * q, dn);
    } else {
        dn = _mm_loadu_pd(hp->Dp + 2 * q);
    }
    /* predictor */
    __m128d vv = _mm_mul_pd(v, v);
    __m128d prop = _mm_sub_pd(alpha, _mm_mul_pd(beta, _mm_add_pd(vv, _mm_shuffle_pd(vv, vv, 1))));
    const __m128d a = _mm_add_pd(_mm_sub_pd(_mm_mul_pd(prop, v), _mm_mul_pd(cs, r)),
                                 _mm_mul_pd(cd, _mm_loadu_pd(hp->D + 2 * q)));
    const __m128d p = _mm_add_pd(r, _mm_mul_pd(dt, v));
    __m128d pv = _mm_add_pd(v, _mm_mul_pd(dt, a));
    if (nk == DS__HEUN_NOISE_VEL)
        pv = _mm_add_pd(pv, _mm_loadu_pd(hp->W + 2 * q));
    /* corrector */
    vv = _mm_mul_pd(pv, pv);
    prop = _mm_sub_pd(alpha, _mm_mul_pd(beta, _mm_add_pd(vv, _mm_shuffle_pd(vv, vv, 1))));
    const __m128d b =
        _mm_add_pd(_mm_sub_pd(_mm_mul_pd(prop, pv), _mm_mul_pd(cs, p)), _mm_mul_pd(cd, dn));
    const __m128d nr = _mm_add_pd(r, _mm_mul_pd(hdt, _mm_add_pd(v, pv)));
    __m128d nv = _mm_add_pd(v, _mm_mul_pd(hdt, _mm_add_pd(a, b)));
    if (nk == DS__HEUN_NOISE_VEL) {
        nv = _mm_add_pd(nv, _mm_loadu_pd(hp->W + 2 * q));
    } else if (nk == DS__HEUN_NOISE_HEAD) { /* (c nvx + s (-nvy), c nvy + s nvx) */
        const __m128d w = _mm_loadu_pd(hp->W + 2 * q);
        nv = _mm_add_pd(
            _mm_mul_pd(_mm_unpacklo_pd(w, w), nv),
            _mm_mul_pd(_mm_unpackhi_pd(w, w), _mm_xor_pd(_mm_shuffle_pd(nv, nv, 1), xsign)));
    }
    _mm_storeu_pd(hp->r + 2 * q, nr);
    _mm_storeu_pd(hp->v + 2 * q, nv);
    double *h = hp->hist + q * stride;
    _mm_storeu_pd(h + 2 * hp->head, nr);
    _mm_storeu_pd(h + 2 * (hp->head + L), nr);
    /* ((rx + ry) + vx) + vy in lane 0, as isfinite(nrx + nry + nvx + nvy) */
    __m128d t = _mm_add_pd(_mm_add_pd(_mm_add_pd(nr, _mm_shuffle_pd(nr, nr, 1)), nv),
                           _mm_shuffle_pd(nv, nv, 1));
    return _mm_movemask_pd(_mm_cmpeq_pd(_mm_sub_pd(t, t), _mm_setzero_pd())) & 1;
}

static inline __attribute__((always_inline)) int run_sse2(const ds__heun *hp, size_t q0,
                                                          const int uni, const int nk) {
    const ds__heun h = *hp; /* a local copy, which no store through its pointers can alias */
    int finite = 1;
    for (size_t q = q0; q < h.n; q++)
        finite &= agent_sse2(&h, q, uni, nk);
    return finite;
}

/* Four agents per register: lanes (x0, y0, x1, y1, x2, y2, x3, y3). Per-agent scalars (the
 * coupling when it differs between agents, the heading's cosine and sine) are spread to both lanes
 * of their agent. The last group of fewer than four agents goes through the same loop with masked
 * loads and stores (an SSE2 loop for those few, whose chain of dependent operations nothing
 * overlaps, measured 1.7% of a Monte Carlo run for the two agents past 48). */
/* One group of cnt <= 4 agents from agent q (cnt is the constant 4 in the main loop, where the
 * masks fold away: masked loads and stores with a run-time mask measured slower on this CPU); the
 * divergence test's mask is and-ed into *ok. */
DS__AVX512 static inline __attribute__((always_inline)) void
group_avx512(const ds__heun *hp, size_t q, const size_t cnt, const int uni, const int unit,
             const int nk, __mmask8 *ok) {
    const size_t L = hp->L, stride = 4 * L, head = hp->head;
    const __m512d dt = _mm512_set1_pd(hp->dt), hdt = _mm512_set1_pd(0.5 * hp->dt);
    const __m512d alpha = _mm512_set1_pd(unit ? 1.0 : hp->alpha), beta = _mm512_set1_pd(hp->beta);
    const __m512d zero = _mm512_setzero_pd();
    const __m512i spread = _mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0);
    const __m512i xsign = _mm512_set_epi64(0, INT64_MIN, 0, INT64_MIN, 0, INT64_MIN, 0, INT64_MIN);
    __m512d cs = _mm512_set1_pd(hp->cs0), cd = _mm512_set1_pd(hp->cd0);
    const double *restrict cs_ = hp->cs, *restrict cd_ = hp->cd, *restrict D = hp->D;
    const double *restrict blk = hp->blk, *restrict W = hp->W;
    double *restrict rr = hp->r, *restrict vr = hp->v, *restrict Dp = hp->Dp;
    double *restrict hist = hp->hist;
    const __mmask8 m1 = (__mmask8)((1u << cnt) - 1);     /* their scalars */
    const __mmask8 m2 = (__mmask8)((1u << 2 * cnt) - 1); /* their (x, y) */
    if (!uni) {
        cs = _mm512_permutexvar_pd(spread, _mm512_maskz_loadu_pd(m1, cs_ + q));
        cd = _mm512_permutexvar_pd(spread, _mm512_maskz_loadu_pd(m1, cd_ + q));
    }
    const __m512d r = _mm512_maskz_loadu_pd(m2, rr + 2 * q);
    const __m512d v = _mm512_maskz_loadu_pd(m2, vr + 2 * q);
    __m512d dn;
    if (blk) { /* agents past the last read agent q's column again */
        const double *bq = blk + 2 * DS__BLOCK * q;
        const size_t o1 = cnt > 1 ? 2 * DS__BLOCK : 0, o2 = cnt > 2 ? 4 * DS__BLOCK : 0;
        const size_t o3 = cnt > 3 ? 6 * DS__BLOCK : 0;
        __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(bq)),
                                          _mm_loadu_pd(bq + o1), 1);
        __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(bq + o2)),
                                          _mm_loadu_pd(bq + o3), 1);
        dn = _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
        _mm512_mask_storeu_pd(Dp + 2 * q, m2, dn);
    } else {
        dn = _mm512_maskz_loadu_pd(m2, Dp + 2 * q);
    }
    __m512d w = zero;
    if (nk != DS__HEUN_NOISE_OFF) /* (dWx, dWy) or the heading's (cos, sin) per agent */
        w = _mm512_maskz_loadu_pd(m2, W + 2 * q);
    /* predictor */
    __m512d vv = _mm512_mul_pd(v, v);
    __m512d prop = _mm512_sub_pd(
        alpha, unit ? _mm512_add_pd(vv, _mm512_permute_pd(vv, 0x55))
                    : _mm512_mul_pd(beta, _mm512_add_pd(vv, _mm512_permute_pd(vv, 0x55))));
    const __m512d a = _mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(prop, v), _mm512_mul_pd(cs, r)),
                                    _mm512_mul_pd(cd, _mm512_maskz_loadu_pd(m2, D + 2 * q)));
    const __m512d p = _mm512_add_pd(r, _mm512_mul_pd(dt, v));
    __m512d pv = _mm512_add_pd(v, _mm512_mul_pd(dt, a));
    if (nk == DS__HEUN_NOISE_VEL)
        pv = _mm512_add_pd(pv, w);
    /* corrector */
    vv = _mm512_mul_pd(pv, pv);
    prop = _mm512_sub_pd(
        alpha, unit ? _mm512_add_pd(vv, _mm512_permute_pd(vv, 0x55))
                    : _mm512_mul_pd(beta, _mm512_add_pd(vv, _mm512_permute_pd(vv, 0x55))));
    const __m512d b = _mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(prop, pv), _mm512_mul_pd(cs, p)),
                                    _mm512_mul_pd(cd, dn));
    const __m512d nr = _mm512_add_pd(r, _mm512_mul_pd(hdt, _mm512_add_pd(v, pv)));
    __m512d nv = _mm512_add_pd(v, _mm512_mul_pd(hdt, _mm512_add_pd(a, b)));
    if (nk == DS__HEUN_NOISE_VEL) {
        nv = _mm512_add_pd(nv, w);
    } else if (nk == DS__HEUN_NOISE_HEAD) { /* (c nvx + s (-nvy), c nvy + s nvx) */
        const __m512d jv = _mm512_castsi512_pd(
            _mm512_xor_si512(_mm512_castpd_si512(_mm512_permute_pd(nv, 0x55)), xsign));
        nv = _mm512_add_pd(_mm512_mul_pd(_mm512_permute_pd(w, 0x00), nv),
                           _mm512_mul_pd(_mm512_permute_pd(w, 0xFF), jv));
    }
    _mm512_mask_storeu_pd(rr + 2 * q, m2, nr);
    _mm512_mask_storeu_pd(vr + 2 * q, m2, nv);
    double *h = hist + q * stride + 2 * head;
    const __m256d nlo = _mm512_castpd512_pd256(nr), nhi = _mm512_extractf64x4_pd(nr, 1);
    const __m128d r0 = _mm256_castpd256_pd128(nlo), r1 = _mm256_extractf128_pd(nlo, 1);
    const __m128d r2 = _mm256_castpd256_pd128(nhi), r3 = _mm256_extractf128_pd(nhi, 1);
    _mm_storeu_pd(h, r0);
    _mm_storeu_pd(h + 2 * L, r0);
    if (cnt > 1) {
        _mm_storeu_pd(h + stride, r1);
        _mm_storeu_pd(h + stride + 2 * L, r1);
    }
    if (cnt > 2) {
        _mm_storeu_pd(h + 2 * stride, r2);
        _mm_storeu_pd(h + 2 * stride + 2 * L, r2);
    }
    if (cnt > 3) {
        _mm_storeu_pd(h + 3 * stride, r3);
        _mm_storeu_pd(h + 3 * stride + 2 * L, r3);
    }
    /* ((rx + ry) + vx) + vy in the even lanes */
    __m512d t = _mm512_add_pd(_mm512_add_pd(nr, _mm512_permute_pd(nr, 0x55)), nv);
    t = _mm512_add_pd(t, _mm512_permute_pd(nv, 0x55));
    *ok &= (__mmask8)(_mm512_cmp_pd_mask(_mm512_sub_pd(t, t), zero, _CMP_EQ_OQ) | ~m2);
}

/* Four agents per register: lanes (x0, y0, x1, y1, x2, y2, x3, y3). Per-agent scalars (the
 * coupling when it differs between agents, the heading's cosine and sine) are spread to both lanes
 * of their agent. The last group of fewer than four agents goes through the same code with masked
 * loads and stores (an SSE2 loop for those few, whose chain of dependent operations nothing
 * overlaps, measured 1.7% of a Monte Carlo run for the two agents past 48). The parameters are
 * copied to a local, which no store through its pointers can alias (reloading the fields at every
 * iteration measured 10% of the pass). unit: alpha = beta = 1, the paper's, where beta |v|^2 is
 * |v|^2 exactly and the multiplication is left out of the chain of dependent operations that
 * bounds the pass (each group's chain is some 25 operations long, and the reorder buffer holds
 * only a few groups). */
DS__AVX512 static inline __attribute__((always_inline)) int
run_avx512(const ds__heun *hp, const int uni, const int unit, const int nk) {
    const ds__heun h = *hp;
    const size_t n4 = h.n & ~(size_t)3;
    __mmask8 ok = 0xff;
    for (size_t q = 0; q < n4; q += 4)
        group_avx512(&h, q, 4, uni, unit, nk, &ok);
    if (n4 < h.n)
        group_avx512(&h, n4, h.n - n4, uni, unit, nk, &ok);
    return (ok & 0x55) == 0x55;
}

/* Two agents per 256-bit register, lanes (x0, y0, x1, y1), for CPUs with AVX2 but not AVX-512 (the
 * SSE2 loop alone measured no faster than the two passes there: one agent's chain of dependent
 * operations per iteration leaves too little to overlap). An odd last agent goes through the
 * SSE2 code, which computes the same bits. */
DS__AVX2 static inline __attribute__((always_inline)) int
run_avx2(const ds__heun *hp, const int uni, const int unit, const int nk) {
    const ds__heun h = *hp;
    const size_t L = h.L, stride = 4 * L, head = h.head, n2 = h.n & ~(size_t)1;
    const __m256d dt = _mm256_set1_pd(h.dt), hdt = _mm256_set1_pd(0.5 * h.dt);
    const __m256d alpha = _mm256_set1_pd(unit ? 1.0 : h.alpha), beta = _mm256_set1_pd(h.beta);
    const __m256d zero = _mm256_setzero_pd();
    const __m256d xsign = _mm256_set_pd(0.0, -0.0, 0.0, -0.0);
    __m256d cs = _mm256_set1_pd(h.cs0), cd = _mm256_set1_pd(h.cd0);
    const double *restrict cs_ = h.cs, *restrict cd_ = h.cd, *restrict D = h.D;
    const double *restrict blk = h.blk, *restrict W = h.W;
    double *restrict rr = h.r, *restrict vr = h.v, *restrict Dp = h.Dp;
    double *restrict hist = h.hist;
    int ok = 0xf;
    for (size_t q = 0; q < n2; q += 2) {
        if (!uni) { /* (c_q, c_q, c_q+1, c_q+1) */
            cs = _mm256_permute4x64_pd(_mm256_castpd128_pd256(_mm_loadu_pd(cs_ + q)), 0x50);
            cd = _mm256_permute4x64_pd(_mm256_castpd128_pd256(_mm_loadu_pd(cd_ + q)), 0x50);
        }
        const __m256d r = _mm256_loadu_pd(rr + 2 * q), v = _mm256_loadu_pd(vr + 2 * q);
        __m256d dn;
        if (blk) {
            const double *bq = blk + 2 * DS__BLOCK * q;
            dn = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(bq)),
                                      _mm_loadu_pd(bq + 2 * DS__BLOCK), 1);
            _mm256_storeu_pd(Dp + 2 * q, dn);
        } else {
            dn = _mm256_loadu_pd(Dp + 2 * q);
        }
        __m256d w = zero;
        if (nk != DS__HEUN_NOISE_OFF) /* (dWx, dWy) or the heading's (cos, sin) per agent */
            w = _mm256_loadu_pd(W + 2 * q);
        /* predictor */
        __m256d vv = _mm256_mul_pd(v, v);
        __m256d s2 = _mm256_add_pd(vv, _mm256_permute_pd(vv, 0x5));
        __m256d prop = _mm256_sub_pd(alpha, unit ? s2 : _mm256_mul_pd(beta, s2));
        const __m256d a = _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(prop, v), _mm256_mul_pd(cs, r)),
                                        _mm256_mul_pd(cd, _mm256_loadu_pd(D + 2 * q)));
        const __m256d p = _mm256_add_pd(r, _mm256_mul_pd(dt, v));
        __m256d pv = _mm256_add_pd(v, _mm256_mul_pd(dt, a));
        if (nk == DS__HEUN_NOISE_VEL)
            pv = _mm256_add_pd(pv, w);
        /* corrector */
        vv = _mm256_mul_pd(pv, pv);
        s2 = _mm256_add_pd(vv, _mm256_permute_pd(vv, 0x5));
        prop = _mm256_sub_pd(alpha, unit ? s2 : _mm256_mul_pd(beta, s2));
        const __m256d b = _mm256_add_pd(
            _mm256_sub_pd(_mm256_mul_pd(prop, pv), _mm256_mul_pd(cs, p)), _mm256_mul_pd(cd, dn));
        const __m256d nr = _mm256_add_pd(r, _mm256_mul_pd(hdt, _mm256_add_pd(v, pv)));
        __m256d nv = _mm256_add_pd(v, _mm256_mul_pd(hdt, _mm256_add_pd(a, b)));
        if (nk == DS__HEUN_NOISE_VEL) {
            nv = _mm256_add_pd(nv, w);
        } else if (nk == DS__HEUN_NOISE_HEAD) { /* (c nvx + s (-nvy), c nvy + s nvx) */
            const __m256d jv = _mm256_xor_pd(_mm256_permute_pd(nv, 0x5), xsign);
            nv = _mm256_add_pd(_mm256_mul_pd(_mm256_permute_pd(w, 0x0), nv),
                               _mm256_mul_pd(_mm256_permute_pd(w, 0xF), jv));
        }
        _mm256_storeu_pd(rr + 2 * q, nr);
        _mm256_storeu_pd(vr + 2 * q, nv);
        double *hq = hist + q * stride + 2 * head;
        const __m128d r0 = _mm256_castpd256_pd128(nr), r1 = _mm256_extractf128_pd(nr, 1);
        _mm_storeu_pd(hq, r0);
        _mm_storeu_pd(hq + 2 * L, r0);
        _mm_storeu_pd(hq + stride, r1);
        _mm_storeu_pd(hq + stride + 2 * L, r1);
        /* ((rx + ry) + vx) + vy in the even lanes */
        __m256d t = _mm256_add_pd(_mm256_add_pd(nr, _mm256_permute_pd(nr, 0x5)), nv);
        t = _mm256_add_pd(t, _mm256_permute_pd(nv, 0x5));
        ok &= _mm256_movemask_pd(_mm256_cmp_pd(_mm256_sub_pd(t, t), zero, _CMP_EQ_OQ));
    }
    int finite = (ok & 0x5) == 0x5;
    if (n2 < h.n)
        finite &= agent_sse2(&h, n2, uni, nk);
    return finite;
}

DS__AVX2 static int fused_avx2(const ds__heun *hp) {
    const int V = DS__HEUN_NOISE_VEL, H = DS__HEUN_NOISE_HEAD, O = DS__HEUN_NOISE_OFF;
    if (hp->nk == V)
        return hp->cs ? run_avx2(hp, 0, 0, V) : run_avx2(hp, 1, 0, V);
    if (hp->nk == H)
        return hp->cs ? run_avx2(hp, 0, 0, H) : run_avx2(hp, 1, 0, H);
    if (!hp->cs && hp->alpha == 1.0 && hp->beta == 1.0)
        return run_avx2(hp, 1, 1, O);
    return hp->cs ? run_avx2(hp, 0, 0, O) : run_avx2(hp, 1, 0, O);
}

/* The cases compiled apart, their constants folded (as step.c's predict and correct). */
DS__AVX512 static int fused_avx512(const ds__heun *hp) {
    const int V = DS__HEUN_NOISE_VEL, H = DS__HEUN_NOISE_HEAD, O = DS__HEUN_NOISE_OFF;
    if (hp->nk == V)
        return hp->cs ? run_avx512(hp, 0, 0, V) : run_avx512(hp, 1, 0, V);
    if (hp->nk == H)
        return hp->cs ? run_avx512(hp, 0, 0, H) : run_avx512(hp, 1, 0, H);
    if (!hp->cs && hp->alpha == 1.0 && hp->beta == 1.0)
        return run_avx512(hp, 1, 1, O); /* the paper's model */
    return hp->cs ? run_avx512(hp, 0, 0, O) : run_avx512(hp, 1, 0, O);
}

static int fused_sse2(const ds__heun *hp, size_t q0) {
    if (hp->nk == DS__HEUN_NOISE_VEL)
        return hp->cs ? run_sse2(hp, q0, 0, DS__HEUN_NOISE_VEL)
                      : run_sse2(hp, q0, 1, DS__HEUN_NOISE_VEL);
    if (hp->nk == DS__HEUN_NOISE_HEAD)
        return hp->cs ? run_sse2(hp, q0, 0, DS__HEUN_NOISE_HEAD)
                      : run_sse2(hp, q0, 1, DS__HEUN_NOISE_HEAD);
    return hp->cs ? run_sse2(hp, q0, 0, DS__HEUN_NOISE_OFF)
                  : run_sse2(hp, q0, 1, DS__HEUN_NOISE_OFF);
}

/*
 * The observables' sums (observe.c, observe_vec) of one agent with SSE2 and of four with AVX-512,
 * into 128-bit accumulators whose lanes are the scalar sums, each added to agent by agent in
 * order, so the bits are observe_vec's: (dist, speed), (ang, -) and (hx, hy). The heading terms
 * of an agent at rest (speed not > 0) are +0 in place of nothing, the same sums: a sum that
 * starts at +0 is never -0, and adding +0 to anything else leaves it unchanged.
 */
typedef struct {
    __m128d ds, ang, h;
} obs_acc;

static inline __attribute__((always_inline)) void obs_sse2(const double *r, const double *v,
                                                           __m128d c, __m128d u0, obs_acc *a) {
    const __m128d rq = _mm_loadu_pd(r), vq = _mm_loadu_pd(v);
    const __m128d d = _mm_sub_pd(rq, c), u = _mm_sub_pd(vq, u0);
    const __m128d d2 = _mm_mul_pd(d, d), vv = _mm_mul_pd(vq, vq);
    const __m128d sq = _mm_sqrt_pd(_mm_shuffle_pd(_mm_add_pd(d2, _mm_shuffle_pd(d2, d2, 1)),
                                                  _mm_add_pd(vv, _mm_shuffle_pd(vv, vv, 1)), 2));
    const __m128d t = _mm_mul_pd(d, _mm_shuffle_pd(u, u, 1));
    const __m128d sp = _mm_unpackhi_pd(sq, sq);
    const __m128d hq = _mm_and_pd(_mm_cmpgt_pd(sp, _mm_setzero_pd()), _mm_div_pd(vq, sp));
    a->ds = _mm_add_pd(a->ds, sq);
    a->ang = _mm_add_pd(a->ang, _mm_sub_pd(t, _mm_shuffle_pd(t, t, 1)));
    a->h = _mm_add_pd(a->h, hq);
}

DS__AVX512 static inline __attribute__((always_inline)) void add_lanes(__m128d *acc, __m512d x) {
    const __m256d lo = _mm512_castpd512_pd256(x), hi = _mm512_extractf64x4_pd(x, 1);
    *acc = _mm_add_pd(*acc, _mm256_castpd256_pd128(lo));
    *acc = _mm_add_pd(*acc, _mm256_extractf128_pd(lo, 1));
    *acc = _mm_add_pd(*acc, _mm256_castpd256_pd128(hi));
    *acc = _mm_add_pd(*acc, _mm256_extractf128_pd(hi, 1));
}

DS__AVX512 static size_t obs_avx512(size_t n, const double *r, const double *v, __m128d c2,
                                    __m128d u2, obs_acc *a) {
    const size_t n4 = n & ~(size_t)3;
    const __m512d c =
        _mm512_broadcast_f64x4(_mm256_insertf128_pd(_mm256_castpd128_pd256(c2), c2, 1));
    const __m512d u0 =
        _mm512_broadcast_f64x4(_mm256_insertf128_pd(_mm256_castpd128_pd256(u2), u2, 1));
    for (size_t q = 0; q < n4; q += 4) {
        const __m512d rq = _mm512_loadu_pd(r + 2 * q), vq = _mm512_loadu_pd(v + 2 * q);
        const __m512d d = _mm512_sub_pd(rq, c), u = _mm512_sub_pd(vq, u0);
        const __m512d d2 = _mm512_mul_pd(d, d), vv = _mm512_mul_pd(vq, vq);
        const __m512d sq = _mm512_sqrt_pd(
            _mm512_mask_blend_pd(0xaa, _mm512_add_pd(d2, _mm512_permute_pd(d2, 0x55)),
                                 _mm512_add_pd(vv, _mm512_permute_pd(vv, 0x55))));
        const __m512d t = _mm512_mul_pd(d, _mm512_permute_pd(u, 0x55));
        const __m512d sp = _mm512_permute_pd(sq, 0xff);
        const __m512d hq =
            _mm512_maskz_div_pd(_mm512_cmp_pd_mask(sp, _mm512_setzero_pd(), _CMP_GT_OQ), vq, sp);
        add_lanes(&a->ds, sq);
        add_lanes(&a->ang, _mm512_sub_pd(t, _mm512_permute_pd(t, 0x55)));
        add_lanes(&a->h, hq);
    }
    return n4;
}

void ds__heun_observe(size_t n, const double *r, const double *v, int isa, double out[9]) {
    __m128d c = _mm_setzero_pd(), u = _mm_setzero_pd();
    for (size_t i = 0; i < n; i++) {
        c = _mm_add_pd(c, _mm_loadu_pd(r + 2 * i));
        u = _mm_add_pd(u, _mm_loadu_pd(v + 2 * i));
    }
    const __m128d nn = _mm_set1_pd((double)n);
    c = _mm_div_pd(c, nn);
    u = _mm_div_pd(u, nn);
    obs_acc a = {_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd()};
    size_t q = isa == DS__ISA_AVX512 ? obs_avx512(n, r, v, c, u, &a) : 0;
    for (; q < n; q++)
        obs_sse2(r + 2 * q, v + 2 * q, c, u, &a);
    _mm_storeu_pd(out, c);
    _mm_storeu_pd(out + 2, u);
    _mm_storeu_pd(out + 4, a.ds);
    _mm_storel_pd(out + 6, a.ang);
    _mm_storeu_pd(out + 7, a.h);
}

int ds__heun_isa(void) {
    return ds__cpu_step_isa();
}

int ds__heun_isa_supported(int isa) {
    return ds__cpu_step_isa_supported(isa);
}

int ds__heun_fused(const ds__heun *hp, int isa) {
    if (isa == DS__ISA_AVX512)
        return fused_avx512(hp);
    if (isa == DS__ISA_AVX2)
        return fused_avx2(hp);
    return fused_sse2(hp, 0);
}

int ds__heun_available(void) {
    return 1;
}

#else /* no vector path: step.c keeps its two passes */

int ds__heun_isa(void) {
    return DS__ISA_SCALAR;
}

int ds__heun_isa_supported(int isa) {
    (void)isa;
    return 0;
}

int ds__heun_fused(const ds__heun *hp, int isa) {
    (void)hp;
    (void)isa;
    return 0;
}

int ds__heun_available(void) {
    return 0;
}

void ds__heun_observe(size_t n, const double *r, const double *v, int isa, double out[9]) {
    (void)n;
    (void)r;
    (void)v;
    (void)isa;
    memset(out, 0, 9 * sizeof *out);
}

#endif
