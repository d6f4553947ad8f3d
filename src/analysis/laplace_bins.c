/*
 * laplace_bins.c - the empirical law's transform in work independent of its sample count: the
 * binned moments of docs/analysis.md, "The empirical law's transform in bounded work".
 *
 * The support [lo, hi] = [x_0, x_{M-1}] is cut into DS__LT_BINS equal bins of half-width r and
 * centres c_j; each bin keeps its scaled moments nu_{j,p} = int_bin ((tau - c_j) / r)^p dF for
 * p = 0 .. DS__LT_PMAX + 1, from one pass over the pieces (exact for the piecewise-uniform
 * density up to rounding). With z = -lambda r and t_p = z^p / p!,
 *   L = sum_j e^{-lambda c_j} sum_{p <= P} t_p nu_{j,p},
 *   L' = -sum_j e^{-lambda c_j} sum_{p <= P} t_p (c_j nu_{j,p} + r nu_{j,p+1}),
 * which leave out at most E rho^{P+1} e^rho / (P+1)! of L (and hi times that of L'), rho = |z|,
 * E = max(|e^{-lambda lo}|, |e^{-lambda hi}|). P is the smallest order that makes this bound at
 * most DS__LT_TOL E; where even DS__LT_PMAX does not (rho > 2: |lambda| > 4 DS__LT_BINS /
 * (hi - lo)), the exact sum over the pieces is used.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "laws.h"

#include <math.h>
#include <stdlib.h>

#define NMOM (DS__LT_PMAX + 2)

struct ds__lt_bins {
    double lo, r, h;
    double *nu; /* DS__LT_BINS * NMOM */
};

/* Adds the part [u, v] of bin j holding mass part: part times the mean of s^p over [su, sv],
 * (sv^{p+1} - su^{p+1}) / ((p + 1)(sv - su)), as the sum d_{p+1} / (p + 1) of
 * d_1 = 1, d_{k+1} = sv d_k + su^k (no cancellation between the ends). */
static void add_part(double *nu, double su, double sv, double part) {
    double d = 1.0, suk = 1.0;
    for (int p = 0; p < NMOM; p++) {
        nu[p] += part * d / (p + 1.0);
        suk *= su;
        d = sv * d + suk;
    }
}

/* Spreads the uniform piece [a, b] of mass m over the bins it meets. */
static void add_piece(ds__lt_bins *b, double a, double e, double m) {
    double w = e - a;
    long ja = (long)floor((a - b->lo) / b->h), je = (long)floor((e - b->lo) / b->h);
    ja = ja < 0 ? 0 : ja >= DS__LT_BINS ? DS__LT_BINS - 1 : ja;
    je = je < 0 ? 0 : je >= DS__LT_BINS ? DS__LT_BINS - 1 : je;
    for (long j = ja; j <= je; j++) {
        double l = b->lo + (double)j * b->h, c = l + b->r;
        double u = j == ja ? a : l, v = j == je ? e : l + b->h;
        if (!(v > u))
            continue;
        double su = fmax(-1.0, (u - c) / b->r), sv = fmin(1.0, (v - c) / b->r);
        add_part(b->nu + (size_t)j * NMOM, su, sv, m * ((v - u) / w));
    }
}

ds_status ds__lt_bins_create(const ds_delay_dist *d, ds__lt_bins **out) {
    *out = NULL;
    if (d->kind != DS_DELAY_EMPIRICAL || d->nsamples < DS__LT_BINS_MIN)
        return DS_OK;
    ds__lt_bins *b = malloc(sizeof *b);
    if (!b || !(b->nu = calloc((size_t)DS__LT_BINS * NMOM, sizeof *b->nu))) {
        free(b);
        return DS_ERR_NOMEM;
    }
    b->lo = d->samples[0];
    b->h = (d->samples[d->nsamples - 1] - b->lo) / DS__LT_BINS;
    b->r = 0.5 * b->h;
    size_t k = 0;
    double va, ra, vb, rb, scale = 1.0 / (double)(d->nsamples - 1);
    ds__emp_next(d, &k, &va, &ra);
    while (ds__emp_next(d, &k, &vb, &rb)) {
        add_piece(b, va, vb, (rb - ra) * scale);
        va = vb;
        ra = rb;
    }
    *out = b;
    return DS_OK;
}

void ds__lt_bins_free(ds__lt_bins *b) {
    if (b)
        free(b->nu);
    free(b);
}

/* The smallest order P <= DS__LT_PMAX whose bound rho^{P+1} e^rho / (P+1)! is <= DS__LT_TOL;
 * -1 if none. */
static int order_for(double rho) {
    double t = exp(rho); /* rho^{P+1} e^rho / (P+1)!, built up term by term */
    for (int p = 0; p <= DS__LT_PMAX; p++) {
        t *= rho / (p + 1.0);
        if (t <= DS__LT_TOL)
            return p;
    }
    return -1;
}

ds_status ds__laplace_binned(const ds_delay_dist *d, const ds__lt_bins *b, double _Complex lambda,
                             double _Complex *L, double _Complex *dL) {
    int P = b ? order_for(cabs(lambda) * b->r) : -1;
    if (P < 0)
        return ds__laplace_unchecked(d, lambda, L, dL);
    double _Complex t[DS__LT_PMAX + 1], z = -lambda * b->r, l = 0.0, dl = 0.0;
    t[0] = 1.0;
    for (int p = 1; p <= P; p++)
        t[p] = t[p - 1] * z / (double)p;
    for (size_t j = 0; j < DS__LT_BINS; j++) {
        const double *nu = b->nu + j * NMOM;
        if (nu[0] == 0.0)
            continue; /* no mass: every moment is 0 */
        double c = b->lo + ((double)j + 0.5) * b->h;
        double _Complex s0 = 0.0, s1 = 0.0;
        for (int p = 0; p <= P; p++) {
            s0 += t[p] * nu[p];
            s1 += t[p] * nu[p + 1];
        }
        double _Complex e = cexp(-lambda * c);
        l += e * s0;
        dl -= e * (c * s0 + b->r * s1);
    }
    ds__lt_count((unsigned long long)DS__LT_BINS * (unsigned long long)(P + 1));
    if (L)
        *L = l;
    if (dL)
        *dL = dl;
    return DS_OK;
}
