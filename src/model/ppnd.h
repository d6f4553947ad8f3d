/*
 * ppnd.h - the standard normal quantile that the delay draws use, owned end to end by the
 * library: Wichura's algorithm AS 241 (PPND16, Applied Statistics 37, 1988, 477-484; rational
 * approximations of degree 7/7, relative error about 1e-16), written from the published
 * coefficients, with the library's own logarithm for the tail branch and IEEE sqrt (exact). No
 * libm call and no fused multiply-add (CMake's DS_FP forbids contraction, and nothing here calls
 * fma()), so every compilation of these functions, scalar or in vector lanes of any instruction
 * set, gives the same bits: each value is a fixed sequence of correctly rounded +, -, *, /, sqrt.
 *
 * ds__ppnd(p) = Phi^-1(p) for p in (0, 1) (NaN outside, +-inf never: p is a draw's cdf value);
 * ds__ppnd_central(q) is the branch for |q| = |p - 1/2| <= 0.425, ds__ppnd_tail(pt) the branches
 * for pt, the smaller of p and 1 - p (pt <= 0.075), returning a positive value (the caller puts the
 * sign): ds__ppnd_near at r = sqrt(-log pt) <= 5, ds__ppnd_far beyond.
 * Error bound of ds__ppnd against the exact quantile of the double p: the approximation's 1e-16
 * plus the rounding of the evaluation, each Horner sum of 8 positive terms at a positive argument
 * (r in [0, 0.180625] centrally, r - 1.6 in [0.009, 3.4] and r - 5 in [0, 22] in the tails) within
 * gamma_16 = 16 u relative (u = 2^-53), two of them, a division, a product, and in the tails the
 * logarithm (ds__log_pos: 4 u, below) halved by the square root: 40 u in all; tests/test_draws.c
 * checks 48 u (plus the oracle's own error) over (0, 1) from 2^-1074 to 1 - 2^-53.
 *
 * ds__exp(y) = exp y (the log-normal's draws), below at its definition with its error bound.
 *
 * ds__log_pos(x) = log x for finite x > 0 (subnormal included, scaled by 2^54 first): x = 2^e m,
 * m in [sqrt(1/2), sqrt 2) from the bits (what frexp gives, without the call or a branch),
 * s = (m - 1) / (m + 1) (m - 1 exact), |s| <= 3 - 2 sqrt 2, log m = 2 atanh s = 2 (s + s^3/3 + ...
 * + s^19/19); the first term left out is below s^20 / 21 / (1 - s^2) of log m (s^2 <= 0.02944:
 * 2.4e-17 relative). e log 2 is e LN2_HI (exact: LN2_HI has 32 trailing zero bits) + e LN2_LO
 * (fdlibm's split). s carries 2 roundings, the series a few u of its small correction, and |log m|
 * <= log(2)/2 <= |e log 2| for e != 0, so the sum cancels at most one bit: within 4 u relative.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_PPND_H
#define DS_PPND_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* log x for normal x > 0, branch-free (it vectorises): x = 2^e m with m in [sqrt(1/2), sqrt 2)
 * taken from the bits, t = bits(x) + 2^63 - bits(sqrt(1/2)) has e + bias / 2^52... in its top 12
 * bits (bias = 2048 for a normal x; ds__log_pos passes 2048 + 54 for a subnormal scaled by 2^54),
 * and e becomes a double exactly as (2^52 + (e + bias)) - 2^52 - bias. */
static inline double ds__log_core(double x, double bias) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    uint64_t t = b + (0x8000000000000000ull - 0x3fe6a09e667f3bcdull);
    uint64_t eb = (t >> 52) | 0x4330000000000000ull, mb;
    mb = b - ((t & 0xfff0000000000000ull) - 0x8000000000000000ull);
    double de, m;
    memcpy(&de, &eb, sizeof de);
    memcpy(&m, &mb, sizeof m);
    de = de - 0x1p52 - bias;
    double f = m - 1.0; /* exact (Sterbenz) */
    double s = f / (2.0 + f), s2 = s * s;
    double u = 2.0 / 19.0;
    u = u * s2 + 2.0 / 17.0;
    u = u * s2 + 2.0 / 15.0;
    u = u * s2 + 2.0 / 13.0;
    u = u * s2 + 2.0 / 11.0;
    u = u * s2 + 2.0 / 9.0;
    u = u * s2 + 2.0 / 7.0;
    u = u * s2 + 2.0 / 5.0;
    u = u * s2 + 2.0 / 3.0;
    double lm = 2.0 * s + s * (s2 * u);
    return de * 6.93147180369123816490e-01 + (lm + de * 1.90821492927058770002e-10);
}

static inline double ds__log_pos(double x) {
    return x < 0x1p-1022 ? ds__log_core(x * 0x1p54, 2048.0 + 54.0) : ds__log_core(x, 2048.0);
}

/* log(1 - u) for u in (0, 1) with relative precision as u -> 0 (Kahan's log1p): w = 1 - u
 * rounded, c = w - 1 exact (w in [1/2, 1]: Sterbenz; else w = 1 - u exactly, so c = -u), and
 * log(1 - u) = log(w) (-u / c), the factor correcting w's rounding; w = 1 (c = 0): -u itself.
 * Within about 6 u relative (the log's 4 u, the quotient and the product). */
static inline double ds__log1m_main(double u) {
    double w = 1.0 - u;
    return ds__log_core(w, 2048.0) * (-u / (w - 1.0));
}

static inline double ds__log1m(double u) {
    return 1.0 - u == 1.0 ? -u : ds__log1m_main(u);
}

/* exp y, the library's own (the log-normal's draws): k = round(y / log 2) by the 1.5 2^52 shift
 * (k's bits in the low bits of the sum), r = (y - k LN2_HI) - k LN2_LO (the first product exact,
 * |k| < 2^21; |r| <= log(2)/2 + 1e-16), e^r = 1 + (r + r^2 q(r)) with q the Taylor series of
 * (e^r - 1 - r) / r^2 to the term r^11 / 13! (the first term left out, r^14 / 14!, is below 6e-18
 * of e^r: 0.05 u), and 2^k from the bits. q is summed in Estrin's order (pairs c_2i + c_2i+1 r,
 * then combined with r^2, r^4, r^8: a depth of 4 products and sums instead of Horner's 12, so the
 * independent draws of a row overlap; Horner's chain kept every vector's 24 dependent operations
 * in the scheduler, 1.14 -> 0.89 ns a draw). Error: q at |r| <= 0.35 is dominated by its first
 * term (in each pair the second term is at most 0.12 of the first, each higher group at most
 * 0.12^2 of the one it joins: within 2 u at each of its 3 levels, 6 u), r^2 q at most 0.21 |r|
 * and within 8 u of itself (1.7 u |r|), so r + r^2 q within 4 u of itself, that is 4 u 0.414 of e^r
 * at most, plus the last addition's 0.5 u and r's rounding (u |r| <= 0.35 u of e^r): within 3 u
 * relative of e^y for the double y (tests/test_draws.c checks 4 u against libm's exp, itself within
 * 1 u). The core takes |y| <= 708 (k in [-1021, 1021]: 2^k and the result normal, no branch: it
 * vectorises); ds__exp everything (overflow to inf above 709.78, 0 below -745.14, a subnormal
 * result rounded once from p 2^k1 by 2^k2, k = k1 + k2, NaN through). */
static inline double ds__exp_poly(double y, uint64_t *kb) {
    double t = y * 1.44269504088896338700e+00 + 0x1.8p52;
    double kd = t - 0x1.8p52;
    uint64_t tb;
    memcpy(&tb, &t, sizeof tb);
    *kb = tb - 0x4338000000000000ull; /* k, two's complement (0x4338... = bits of 1.5 2^52) */
    double r = (y - kd * 6.93147180369123816490e-01) - kd * 1.90821492927058770002e-10;
    double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4; /* 1 / (j + 2)! for r^j, to 1 / 13! */
    double q01 = 0.5 + r * (1.0 / 6.0), q23 = 1.0 / 24.0 + r * (1.0 / 120.0);
    double q45 = 1.0 / 720.0 + r * (1.0 / 5040.0), q67 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
    double q89 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
    double qab = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
    double q03 = q01 + r2 * q23, q47 = q45 + r2 * q67, q8b = q89 + r2 * qab;
    double q = (q03 + r4 * q47) + r8 * q8b;
    return 1.0 + (r + r2 * q);
}

/* 2^k for k (two's complement bits) in [-1022, 1023]. */
static inline double ds__exp2i(uint64_t kb) {
    uint64_t b = (kb + 1023u) << 52;
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static inline double ds__exp_core(double y) {
    uint64_t kb;
    double p = ds__exp_poly(y, &kb);
    return p * ds__exp2i(kb);
}

static inline double ds__exp(double y) {
    if (fabs(y) <= 708.0)
        return ds__exp_core(y);
    if (y != y)
        return y;
    if (y > 7.09782712893383973096e+02)
        return INFINITY;
    if (y < -7.45133219101941108420e+02)
        return 0.0;
    uint64_t kb;
    double p = ds__exp_poly(y, &kb);
    int64_t k;
    memcpy(&k, &kb, sizeof k);
    int64_t k1 = k / 2, k2 = k - k1;
    return p * ds__exp2i((uint64_t)k1) * ds__exp2i((uint64_t)k2);
}

/* AS 241's central branch: q = p - 1/2, |q| <= 0.425. */
static inline double ds__ppnd_central(double q) {
    double r = 0.180625 - q * q;
    double a = 2.5090809287301226727e+3;
    a = a * r + 3.3430575583588128105e+4;
    a = a * r + 6.7265770927008700853e+4;
    a = a * r + 4.5921953931549871457e+4;
    a = a * r + 1.3731693765509461125e+4;
    a = a * r + 1.9715909503065514427e+3;
    a = a * r + 1.3314166789178437745e+2;
    a = a * r + 3.3871328727963666080e+0;
    double b = 5.2264952788528545610e+3;
    b = b * r + 2.8729085735721942674e+4;
    b = b * r + 3.9307895800092710610e+4;
    b = b * r + 2.1213794301586595867e+4;
    b = b * r + 5.3941960214247511077e+3;
    b = b * r + 6.8718700749205790830e+2;
    b = b * r + 4.2313330701600911252e+1;
    b = b * r + 1.0;
    return q * a / b;
}

/* AS 241's tail branches at r = sqrt(-log pt): r <= 5 (pt >= exp(-25)) and beyond. */
static inline double ds__ppnd_near(double r) {
    r -= 1.6;
    double a = 7.74545014278341407640e-4;
    a = a * r + 2.27238449892691845833e-2;
    a = a * r + 2.41780725177450611770e-1;
    a = a * r + 1.27045825245236838258e+0;
    a = a * r + 3.64784832476320460504e+0;
    a = a * r + 5.76949722146069140550e+0;
    a = a * r + 4.63033784615654529590e+0;
    a = a * r + 1.42343711074968357734e+0;
    double b = 1.05075007164441684324e-9;
    b = b * r + 5.47593808499534494600e-4;
    b = b * r + 1.51986665636164571966e-2;
    b = b * r + 1.48103976427480074590e-1;
    b = b * r + 6.89767334985100004550e-1;
    b = b * r + 1.67638483018380384940e+0;
    b = b * r + 2.05319162663775882187e+0;
    b = b * r + 1.0;
    return a / b;
}

static inline double ds__ppnd_far(double r) {
    r -= 5.0;
    double a = 2.01033439929228813265e-7;
    a = a * r + 2.71155556874348757815e-5;
    a = a * r + 1.24266094738807843860e-3;
    a = a * r + 2.65321895265761230930e-2;
    a = a * r + 2.96560571828504891230e-1;
    a = a * r + 1.78482653991729133580e+0;
    a = a * r + 5.46378491116411436990e+0;
    a = a * r + 6.65790464350110377720e+0;
    double b = 2.04426310338993978564e-15;
    b = b * r + 1.42151175831644588870e-7;
    b = b * r + 1.84631831751005468180e-5;
    b = b * r + 7.86869131145613259100e-4;
    b = b * r + 1.48753612908506148525e-2;
    b = b * r + 1.36929880922735805310e-1;
    b = b * r + 5.99832206555887937690e-1;
    b = b * r + 1.0;
    return a / b;
}

/* |Phi^-1(p)| for pt = min(p, 1 - p) in (0, 0.075] (positive). */
static inline double ds__ppnd_tail(double pt) {
    double r = sqrt(-ds__log_pos(pt));
    return r <= 5.0 ? ds__ppnd_near(r) : ds__ppnd_far(r);
}

static inline double ds__ppnd(double p) {
    if (!(p > 0.0 && p < 1.0))
        return NAN;
    double q = p - 0.5;
    if (fabs(q) <= 0.425)
        return ds__ppnd_central(q);
    double v = ds__ppnd_tail(q < 0.0 ? p : 1.0 - p);
    return q < 0.0 ? -v : v;
}

/* x[k] = sgn * ds__ppnd(a + x[k] b) for k < n, bit for bit, vectorised (ppnd_row.c); every
 * a + x[k] b in (0, 1), sgn = 1 or -1. */
void ds__ppnd_row(double *x, size_t n, double a, double b, double sgn);
/* x[k] = c + ds__exp(a + b x[k]) for k < n, bit for bit, vectorised (ppnd_row.c). */
void ds__exp_row(double *x, size_t n, double a, double b, double c);
/* x[k] = c - b ds__log1m(x[k]) for k < n, bit for bit, vectorised (ppnd_row.c); every x[k] in
 * (0, 1). */
void ds__log1m_row(double *x, size_t n, double b, double c);

#endif /* DS_PPND_H */
