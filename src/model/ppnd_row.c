/*
 * ppnd_row.c - AS 241's normal quantile (ppnd.h) along a row of draws, the hot loop of the delay
 * draws of the set-up and of the regenerated stencils: x[k] = sgn * ds__ppnd(a + x[k] * b) in place
 * for k < n, bit for bit the scalar function, on the path ds__cpu_isa() picks (scalar with SSE2's
 * two lanes, AVX2, AVX-512F: the same C compiled three times, contraction off and no fma(), so
 * every path performs the same correctly rounded operations per element and gives the same bits).
 *
 * In chunks: AS 241's central branch for every element (no branch), then the elements whose
 * |p - 1/2| > 0.425 (about 15% for a Gaussian around its mean) gathered into a list, their tail
 * branch for r <= 5 computed over the list (no branch either), the rare rest (p or 1 - p below
 * exp(-25), or subnormal) through ds__ppnd_tail, and all scattered back. Contract: every a + x[k] b
 * must lie in (0, 1) (a draw's cdf value); sgn is 1 or -1.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "ppnd.h"

#define CHUNK 256

__attribute__((always_inline)) static inline void row_body(double *x, size_t n, double a, double b,
                                                           double sgn) {
    double c[CHUNK], pt[CHUNK], r[CHUNK], v[CHUNK];
    unsigned idx[CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += CHUNK) {
        size_t m = n - k0 < CHUNK ? n - k0 : CHUNK, nt = 0;
        double *y = x + k0;
        for (size_t k = 0; k < m; k++) {
            c[k] = a + y[k] * b;
            y[k] = sgn * ds__ppnd_central(c[k] - 0.5);
        }
        for (size_t k = 0; k < m; k++) {
            idx[nt] = (unsigned)k;
            nt += !(fabs(c[k] - 0.5) <= 0.425);
        }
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

static void row_scalar(double *x, size_t n, double a, double b, double sgn) {
    row_body(x, n, a, b, sgn);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) static void row_avx2(double *x, size_t n, double a, double b,
                                                     double sgn) {
    row_body(x, n, a, b, sgn);
}

__attribute__((target("avx512f"))) static void row_avx512(double *x, size_t n, double a, double b,
                                                          double sgn) {
    row_body(x, n, a, b, sgn);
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
