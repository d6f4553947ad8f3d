/*
 * ppnd_row.c - AS 241's normal quantile (ppnd.h) along a row of draws, the hot loop of the delay
 * draws of the set-up and of the regenerated stencils: x[k] = sgn * ds__ppnd(a + x[k] * b) in place
 * for k < n, bit for bit the scalar function, on the path ds__cpu_isa() picks (scalar with SSE2's
 * two lanes, AVX2, AVX-512F: the same C compiled three times, contraction off and no fma(), so
 * every path performs the same correctly rounded operations per element and gives the same bits).
 *
 * In chunks: AS 241's central branch for every element (no branch), then the elements whose
 * |p - 1/2| > 0.425 (about 15% for a Gaussian around its mean) gathered into a list (on AVX-512F
 * by compress; the list is only data movement), their tail branch for r <= 5 computed over the
 * list (no branch either), the rare rest (p or 1 - p below exp(-25), or subnormal) through
 * ds__ppnd_tail, and all scattered back. When every p of the row lies in one tail (the law's
 * interval in a tail: the ends a and a + b tell), the tail branches alone, without the central one
 * or the list. Contract: every a + x[k] b must lie in (0, 1) (a draw's cdf value); sgn is 1 or -1.
 *
 * The same way, the own exp along a row (ds__exp_row, the log-normal's draws: the branch-free core
 * for every element, |y| > 708 again through ds__exp), c - b log(1 - u) (ds__log1m_row, the
 * exponential's: Kahan's log1p's main branch for every element, 1 - u = 1 again) and the
 * mixture's draws by composition (ds__mix_row: the Gaussian's loop with each element's constants
 * those of its component).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "laws.h"
#include "ppnd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#define CHUNK 256

/* The list of a chunk's elements for the tail branches: the indices k < m with
 * !(|c[k] - 1/2| <= 0.425), in order, into idx; their count. Only data movement (the same
 * elements on every path): a scalar loop here, AVX-512F's compress below (the loop cost 0.4 ns a
 * draw, a store and a count per element). */
typedef size_t compact_fn(const double *c, size_t m, unsigned *idx);

static size_t compact_scalar(const double *c, size_t m, unsigned *idx) {
    size_t nt = 0;
    for (size_t k = 0; k < m; k++) {
        idx[nt] = (unsigned)k;
        nt += !(fabs(c[k] - 0.5) <= 0.425);
    }
    return nt;
}

#if defined(__x86_64__) && defined(__GNUC__)
/* 16 elements a step: |c - 1/2| of each half against 0.425 (not-less-or-equal, unordered: true
 * for NaN, as the scalar test), the 16-bit mask compresses the indices k .. k + 15. */
__attribute__((target("avx512f"))) static size_t compact_avx512(const double *c, size_t m,
                                                                unsigned *idx) {
    const __m512d half = _mm512_set1_pd(0.5), lim = _mm512_set1_pd(0.425);
    const __m512i step = _mm512_set1_epi32(16);
    __m512i ks = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    size_t nt = 0, k = 0;
    for (; k + 16 <= m; k += 16) {
        __m512d q0 = _mm512_abs_pd(_mm512_sub_pd(_mm512_loadu_pd(c + k), half));
        __m512d q1 = _mm512_abs_pd(_mm512_sub_pd(_mm512_loadu_pd(c + k + 8), half));
        unsigned m0 = _mm512_cmp_pd_mask(q0, lim, _CMP_NLE_UQ);
        unsigned m1 = _mm512_cmp_pd_mask(q1, lim, _CMP_NLE_UQ);
        __mmask16 mk = (__mmask16)(m0 | m1 << 8);
        _mm512_mask_compressstoreu_epi32(idx + nt, mk, ks);
        nt += (size_t)__builtin_popcount(mk);
        ks = _mm512_add_epi32(ks, step);
    }
    for (; k < m; k++) {
        idx[nt] = (unsigned)k;
        nt += !(fabs(c[k] - 0.5) <= 0.425);
    }
    return nt;
}
#endif

/* Whether every p = a + u b with u in [0, 1] takes AS 241's tail branches on one side: p, and
 * p - 1/2, are monotone in u (each a correctly rounded operation), so the ends u = 0 and 1 bound
 * them. (The interval of the law in one tail: [3, inf) at mu 2 sigma 0.5.) */
static int row_all_tail(double a, double b) {
    double q0 = a - 0.5, q1 = (a + b) - 0.5;
    return (q0 < -0.425 && q1 < -0.425) || (q0 > 0.425 && q1 > 0.425);
}

/* row_body's loop when every element takes the tail branches: no central branch and no list,
 * the same operations per element. AS 241's two tail branches by the chunk's r: the near one
 * (r <= 5) or the far one for all when every r is on one side (an interval 6.7 sigma out has
 * every r > 5), both and a selection otherwise (ds__ppnd_tail's choice per element); a subnormal
 * pt (its log taken here as if normal) again through ds__ppnd_tail. */
__attribute__((always_inline)) static inline void tail_body(double *x, size_t n, double a, double b,
                                                            double sgn) {
    double c[CHUNK], pt[CHUNK], r[CHUNK], v[CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK;
        uint64_t nfar = 0;
        double *y = x + k0;
        for (size_t k = 0; k < m; k++) {
            c[k] = a + y[k] * b;
            pt[k] = c[k] - 0.5 < 0.0 ? c[k] : 1.0 - c[k];
        }
        for (size_t k = 0; k < m; k++) /* (apart from the above: then it vectorises on AVX2) */
            r[k] = sqrt(-ds__log_core(pt[k], 2048.0));
        for (size_t k = 0; k < m; k++)
            nfar += !(r[k] <= 5.0);
        if (nfar == 0)
            for (size_t k = 0; k < m; k++)
                v[k] = ds__ppnd_near(r[k]);
        else if (nfar == m)
            for (size_t k = 0; k < m; k++)
                v[k] = ds__ppnd_far(r[k]);
        else
            for (size_t k = 0; k < m; k++) {
                double vn = ds__ppnd_near(r[k]), vf = ds__ppnd_far(r[k]);
                v[k] = r[k] <= 5.0 ? vn : vf;
            }
        for (size_t k = 0; k < m; k++)
            if (!(pt[k] >= 0x1p-1022))
                v[k] = ds__ppnd_tail(pt[k]);
        for (size_t k = 0; k < m; k++)
            y[k] = sgn * (c[k] - 0.5 < 0.0 ? -v[k] : v[k]);
    }
}

__attribute__((always_inline)) static inline void row_body(double *x, size_t n, double a, double b,
                                                           double sgn, compact_fn *compact) {
    double c[CHUNK], pt[CHUNK], r[CHUNK], v[CHUNK];
    unsigned idx[CHUNK];
    if (row_all_tail(a, b)) {
        tail_body(x, n, a, b, sgn);
        return;
    }
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK, nt = 0;
        double *y = x + k0;
        for (size_t k = 0; k < m; k++) {
            c[k] = a + y[k] * b;
            y[k] = sgn * ds__ppnd_central(c[k] - 0.5);
        }
        nt = compact(c, m, idx);
        for (size_t t = 0; t < nt; t++) {
            double ck = c[idx[t]];
            pt[t] = ck - 0.5 < 0.0 ? ck : 1.0 - ck;
        }
        for (size_t t = 0; t < nt; t++) { /* ds__ppnd_tail for normal pt and r <= 5 */
            r[t] = sqrt(-ds__log_core(pt[t], 2048.0));
            v[t] = ds__ppnd_near(r[t]);
        }
        for (size_t t = 0; t < nt; t++) /* the rest: pt < exp(-25) */
            if (!(pt[t] >= 0x1p-1022 && r[t] <= 5.0))
                v[t] = ds__ppnd_tail(pt[t]);
        for (size_t t = 0; t < nt; t++) {
            double ck = c[idx[t]];
            y[idx[t]] = sgn * (ck - 0.5 < 0.0 ? -v[t] : v[t]);
        }
    }
}

/* ds__mix_row's loop: row_body's with each element's constants those of its component (selected
 * per element, no branch), u' first and the component's location, scale and the clamp last. */
__attribute__((always_inline)) static inline void
mix_body(double *x, size_t n, const ds__mix_rows *mr, compact_fn *compact) {
    double c[CHUNK], pt[CHUNK], r[CHUNK], v[CHUNK], sg[CHUNK];
    int sel[CHUNK];
    unsigned idx[CHUNK];
    const double w = mr->w, rw = mr->rw, rom = mr->rom, lo = mr->lower, hi = mr->upper;
    const double a0 = mr->a[0], a1 = mr->a[1], b0 = mr->b[0], b1 = mr->b[1];
    const double g0 = mr->sgn[0], g1 = mr->sgn[1], m0 = mr->mu[0], m1 = mr->mu[1];
    const double s0 = mr->sigma[0], s1 = mr->sigma[1];
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK, nt = 0;
        double *y = x + k0;
        for (size_t k = 0; k < m; k++) {
            int q;
            double u = ds__mix_u(y[k], w, rw, rom, &q);
            sel[k] = q;
            sg[k] = q ? g1 : g0;
            c[k] = (q ? a1 : a0) + u * (q ? b1 : b0);
            y[k] = sg[k] * ds__ppnd_central(c[k] - 0.5);
        }
        nt = compact(c, m, idx);
        for (size_t t = 0; t < nt; t++) {
            double ck = c[idx[t]];
            pt[t] = ck - 0.5 < 0.0 ? ck : 1.0 - ck;
        }
        for (size_t t = 0; t < nt; t++) {
            r[t] = sqrt(-ds__log_core(pt[t], 2048.0));
            v[t] = ds__ppnd_near(r[t]);
        }
        for (size_t t = 0; t < nt; t++)
            if (!(pt[t] >= 0x1p-1022 && r[t] <= 5.0))
                v[t] = ds__ppnd_tail(pt[t]);
        for (size_t t = 0; t < nt; t++) {
            double ck = c[idx[t]];
            y[idx[t]] = sg[idx[t]] * (ck - 0.5 < 0.0 ? -v[t] : v[t]);
        }
        for (size_t k = 0; k < m; k++) { /* law_gauss.c's clamp of mu + sigma x */
            double tau = (sel[k] ? m1 : m0) + (sel[k] ? s1 : s0) * y[k];
            tau = tau < lo ? lo : tau;
            y[k] = tau > hi ? hi : tau;
        }
    }
}

/* ds__exp_row's loop: the core for every element (no branch), then |y| > 708 again. */
__attribute__((always_inline)) static inline void exp_body(double *x, size_t n, double a, double b,
                                                           double c) {
    double y[CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK;
        double *z = x + k0;
        for (size_t k = 0; k < m; k++) {
            y[k] = a + b * z[k];
            z[k] = c + ds__exp_core(y[k]);
        }
        for (size_t k = 0; k < m; k++)
            if (!(fabs(y[k]) <= 708.0))
                z[k] = c + ds__exp(y[k]);
    }
}

/* ds__log1m_row's loop: ds__log1m's main branch for every element, then the u with 1 - u = 1. */
__attribute__((always_inline)) static inline void log1m_body(double *x, size_t n, double b,
                                                             double c) {
    double u[CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK;
        double *z = x + k0;
        for (size_t k = 0; k < m; k++) {
            u[k] = z[k];
            z[k] = c - b * ds__log1m_main(u[k]);
        }
        for (size_t k = 0; k < m; k++)
            if (1.0 - u[k] == 1.0)
                z[k] = c - b * ds__log1m(u[k]);
    }
}

/* One row function per instruction set: NAME_scalar, NAME_avx2, NAME_avx512 around BODY. */
#if defined(__x86_64__) && defined(__GNUC__)
#define ROW_PATHS(name, body, params, args)                                                        \
    static void name##_scalar params {                                                             \
        body args;                                                                                 \
    }                                                                                              \
    __attribute__((target("avx2"))) static void name##_avx2 params {                               \
        body args;                                                                                 \
    }                                                                                              \
    __attribute__((target("avx512f"))) static void name##_avx512 params {                          \
        body args;                                                                                 \
    }
#define ROW_DISPATCH(name, args)                                                                   \
    do {                                                                                           \
        int isa_ = ds__cpu_isa();                                                                  \
        if (isa_ == DS__ISA_AVX512)                                                                \
            name##_avx512 args;                                                                    \
        else if (isa_ == DS__ISA_AVX2)                                                             \
            name##_avx2 args;                                                                      \
        else                                                                                       \
            name##_scalar args;                                                                    \
    } while (0)
#else
#define ROW_PATHS(name, body, params, args)                                                        \
    static void name##_scalar params {                                                             \
        body args;                                                                                 \
    }
#define ROW_DISPATCH(name, args) name##_scalar args
#endif

ROW_PATHS(exp_row, exp_body, (double *x, size_t n, double a, double b, double c), (x, n, a, b, c))
ROW_PATHS(log1m_row, log1m_body, (double *x, size_t n, double b, double c), (x, n, b, c))

#if defined(__x86_64__) && defined(__GNUC__)
#define COMPACT_AVX2 compact_scalar
#define COMPACT_AVX512 compact_avx512
#else
#define COMPACT_AVX2 compact_scalar
#define COMPACT_AVX512 compact_scalar
#endif
ROW_PATHS(mix_row, mix_body, (double *x, size_t n, const ds__mix_rows *m, compact_fn *f),
          (x, n, m, f))

void ds__mix_row(double *x, size_t n, const ds__mix_rows *m) {
    int isa = ds__cpu_isa();
    (void)isa;
    ROW_DISPATCH(mix_row, (x, n, m, isa == DS__ISA_AVX512 ? COMPACT_AVX512 : compact_scalar));
}

void ds__exp_row(double *x, size_t n, double a, double b, double c) {
    ROW_DISPATCH(exp_row, (x, n, a, b, c));
}

void ds__log1m_row(double *x, size_t n, double b, double c) {
    ROW_DISPATCH(log1m_row, (x, n, b, c));
}

static void row_scalar(double *x, size_t n, double a, double b, double sgn) {
    row_body(x, n, a, b, sgn, compact_scalar);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) static void row_avx2(double *x, size_t n, double a, double b,
                                                     double sgn) {
    row_body(x, n, a, b, sgn, compact_scalar);
}

__attribute__((target("avx512f"))) static void row_avx512(double *x, size_t n, double a, double b,
                                                          double sgn) {
    row_body(x, n, a, b, sgn, compact_avx512);
}
#endif

void ds__ppnd_row(double *x, size_t n, double a, double b, double sgn) {
#if defined(__x86_64__) && defined(__GNUC__)
    int isa = ds__cpu_isa();
    if (isa == DS__ISA_AVX512) {
        row_avx512(x, n, a, b, sgn);
        return;
    }
    if (isa == DS__ISA_AVX2) {
        row_avx2(x, n, a, b, sgn);
        return;
    }
#endif
    row_scalar(x, n, a, b, sgn);
}
