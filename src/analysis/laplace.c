/*
 * laplace.c - the Laplace transform L(lambda) = int rho(tau) exp(-lambda tau) dtau of the delay
 * densities at complex lambda, its derivatives, and the characteristic function
 * D(lambda) = a (1 - L(lambda)) - lambda + lambda^2 of the mean field's stationary state.
 *
 * For the Gaussian (location m, scale s) truncated to standardised bounds al < be, completing the
 * square gives L Z = exp(E) [Phi(be + lambda s) - Phi(al + lambda s)], E = -lambda m +
 * lambda^2 s^2 / 2, Z the truncated mass. Neither factor is usable on its own at large |lambda|
 * (exp(E) overflows where Phi underflows), so each Phi(zeta) is written through the Faddeeva
 * function w, which is bounded in the upper half plane: for Re zeta <= 0,
 *   exp(E) Phi(zeta) = 1/2 exp(-gam^2/2 - lambda t) w(-i zeta / sqrt 2),
 * and for Re zeta > 0, exp(E) Phi(zeta) = exp(E) - 1/2 exp(-gam^2/2 - lambda t) w(i zeta / sqrt 2),
 * with gam the standardised bound and t = m + gam s the bound itself. The exp(E) terms of the two
 * bounds cancel exactly when both zetas lie on the same side, so they are counted, not summed.
 * Z is the same expression at lambda = 0, which makes L(0) = 1 to rounding. A common factor
 * exp(-g^2/2) (g the bound nearest 0 when both lie in one tail) is removed from numerator and
 * denominator so that far-tail truncations do not underflow.
 *
 * The other laws (docs/model.md, "Delay laws"): closed forms for the uniform (e^{-lambda lo}
 * times g(lambda (hi - lo)), g(z) = (1 - e^{-z}) / z by its series for |z| < 1), the gamma
 * ((1 + scale lambda)^-shape e^{-lambda shift}, principal branch), the exponential (shape 1), the
 * mixture (of the truncated Gaussian's transform above) and the empirical law (the sum of its
 * uniform pieces); the log-normal by adaptive Gauss-Kronrod quadrature in z = (log(tau - shift) -
 * m) / s (laplace_lognormal). DS_LAPLACE_APPROX of a non-Gaussian law is
 * exp(-lambda E[tau] + lambda^2 Var[tau] / 2), the Gaussian with the law's two moments.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "laws.h"

#include <cerf.h>
#include <math.h>
#include <stdatomic.h>

#define SQRT1_2 0.70710678118654752440
#define INV_SQRT_2PI 0.39894228040143267794
#define DS_PI 3.14159265358979323846

ds_delay_dist ds__gauss(double mu, double sigma, double lower, double upper) {
    ds_delay_dist d = {
        .kind = DS_DELAY_TRUNC_GAUSS, .mu = mu, .sigma = sigma, .lower = lower, .upper = upper};
    return d;
}

/* The fixed delay, or a Gaussian of scale 0 (a mixture component included). */
static int is_point(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_FIXED || (d->kind == DS_DELAY_TRUNC_GAUSS && d->sigma == 0.0);
}

/* Scaled pieces of one bound; returns the count c of exp(E) terms and adds the w term to *acc
 * with the sign of the bound (+1 upper, -1 lower). */
static int bound_piece(double gam, double t, double s, double g2, double _Complex lambda,
                       double sign, double _Complex *acc) {
    if (isinf(gam))
        return gam > 0 ? 1 : 0;
    double _Complex zeta = gam + lambda * s;
    double _Complex ex = cexp(-0.5 * (gam * gam - g2) - lambda * t);
    if (creal(zeta) <= 0.0) {
        *acc += sign * 0.5 * ex * w_of_z(-I * zeta * SQRT1_2);
        return 0;
    }
    *acc -= sign * 0.5 * ex * w_of_z(I * zeta * SQRT1_2);
    return 1;
}

/* L Z exp(g^2/2) for the truncated Gaussian. */
static double _Complex scaled_mass(const ds_delay_dist *d, double al, double be, double g2,
                                   double _Complex lambda) {
    double s = d->sigma;
    double _Complex acc = 0.0;
    int cb = bound_piece(be, d->upper, s, g2, lambda, 1.0, &acc);
    int ca = bound_piece(al, d->lower, s, g2, lambda, -1.0, &acc);
    if (cb != ca) {
        double _Complex E = -lambda * d->mu + 0.5 * lambda * lambda * s * s;
        acc += (double)(cb - ca) * cexp(E + 0.5 * g2);
    }
    return acc;
}

static void gauss_bounds(const ds_delay_dist *d, double *al, double *be, double *g2) {
    *al = (d->lower - d->mu) / d->sigma;
    *be = isinf(d->upper) ? INFINITY : (d->upper - d->mu) / d->sigma;
    if (*al < 0.0 && *be > 0.0)
        *g2 = 0.0;
    else if (*al >= 0.0)
        *g2 = *al * *al;
    else
        *g2 = *be * *be;
}

/* ---------------------------------------------------------------- the other laws */

/* g(z) = (1 - e^-z) / z and g'(z) = ((1 + z) e^-z - 1) / z^2: their series sum (-z)^n / (n+1)!
 * and sum n (-1)^n z^(n-1) / (n+1)! for |z| < 1 (26 terms: the next is below 1e-26). */
static void g_uniform(double _Complex z, double _Complex *g, double _Complex *dg) {
    if (cabs(z) >= 1.0) {
        double _Complex e = cexp(-z);
        *g = (1.0 - e) / z;
        *dg = ((1.0 + z) * e - 1.0) / (z * z);
        return;
    }
    /* term = (-z)^n / (n+1)!; g' gains -n / (n+1) times the previous term. */
    double _Complex term = 1.0, sg = 1.0, sd = 0.0;
    for (int n = 1; n < 26; n++) {
        sd -= (double)n / (n + 1.0) * term;
        term *= -z / (n + 1.0);
        sg += term;
    }
    *g = sg;
    *dg = sd;
}

/* L and L' of mass * uniform on [a, b], added: e^{-lambda a} g(lambda w) and its derivative
 * -a L + w e^{-lambda a} g'(lambda w), w = b - a. */
static void add_uniform(double a, double b, double mass, double _Complex lambda, double _Complex *l,
                        double _Complex *dl) {
    double w = b - a;
    double _Complex g, dg, ea = cexp(-lambda * a);
    g_uniform(lambda * w, &g, &dg);
    *l += mass * ea * g;
    *dl += mass * (-a * ea * g + w * ea * dg);
}

/* (1 + scale lambda)^-shape e^{-lambda shift} (principal branch) and its derivative;
 * DS_ERR_INVALID at the branch point lambda = -1 / scale. */
static ds_status gamma_lt(double shape, double scale, double shift, double _Complex lambda,
                          double _Complex *l, double _Complex *dl) {
    double _Complex z = 1.0 + scale * lambda;
    if (z == 0.0)
        return DS_ERR_INVALID;
    *l = cexp(-shape * clog(z) - lambda * shift);
    *dl = (-shape * scale / z - shift) * *l;
    return DS_OK;
}

/* The empirical transforms' work (analysis.h, ds__lt_work). */
static _Atomic unsigned long long lt_evals, lt_terms;

void ds__lt_work(unsigned long long *evals, unsigned long long *terms) {
    *evals = atomic_load_explicit(&lt_evals, memory_order_relaxed);
    *terms = atomic_load_explicit(&lt_terms, memory_order_relaxed);
}

void ds__lt_count(unsigned long long terms) {
    atomic_fetch_add_explicit(&lt_evals, 1, memory_order_relaxed);
    atomic_fetch_add_explicit(&lt_terms, terms, memory_order_relaxed);
}

static ds_status empirical_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                              double _Complex *dl) {
    size_t k = 0;
    double va, ra, vb, rb, scale = 1.0 / (double)(d->nsamples - 1);
    *l = *dl = 0.0;
    ds__emp_next(d, &k, &va, &ra);
    while (ds__emp_next(d, &k, &vb, &rb)) {
        add_uniform(va, vb, (rb - ra) * scale, lambda, l, dl);
        va = vb;
        ra = rb;
    }
    ds__lt_count(d->nsamples - 1);
    return DS_OK;
}

static ds_status mixture_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                            double _Complex *dl) {
    *l = *dl = 0.0;
    for (int k = 1; k <= 2; k++) {
        double wk = k == 1 ? d->w : 1.0 - d->w;
        if (!(wk > 0.0))
            continue;
        ds_delay_dist c = ds__mix_component(d, k);
        double _Complex lk, dlk;
        ds_status st = ds_delay_dist_laplace_eval(&c, DS_LAPLACE_EXACT, lambda, &lk, &dlk);
        if (st != DS_OK)
            return st;
        *l += wk * lk;
        *dl += wk * dlk;
    }
    return DS_OK;
}

/*
 * The log-normal: L = e^{-lambda shift} int phi(z) exp(-lambda e^{m + s z}) dz and
 * L' = -shift L - e^{-lambda shift} int phi(z) e^{m + s z} exp(-lambda e^{m + s z}) dz over
 * z in [-8.7, 8.7 + s] (the second integrand is e^{m + s^2/2} phi(z - s): both tails beyond hold
 * less than 1e-17 of their mass, and |exp(-lambda tau)| <= 1 for Re lambda >= 0). Adaptive
 * Gauss-Kronrod (7-15) with a tolerance of 1e-14 of int |integrand| (measured on a first pass),
 * spread over the pieces by length, starting from enough pieces for the oscillation of
 * exp(-i Im(lambda) tau) (about 8 per period over the range). For Re lambda < 0 the integral
 * diverges (e^{|Re lambda| tau} beats the log-normal tail): DS_ERR_INVALID.
 */
static const double gk_x[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double gk_wk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double gk_wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* phi(z) exp(-lambda tau) and tau times it, tau = e^{m + s z} (without the shift). */
static void ln_integrand(const ds_delay_dist *d, double _Complex lambda, double z,
                         double _Complex f[2]) {
    double tau = exp(d->m + d->s * z);
    f[0] = ds__norm_pdf(z) * cexp(-lambda * tau);
    f[1] = tau * f[0];
}

/* One G7-K15 panel on [a, b]: Kronrod values, the larger Gauss-Kronrod difference, int |f|. */
static void ln_panel(const ds_delay_dist *d, double _Complex lambda, double a, double b,
                     double _Complex v[2], double *err, double *absint) {
    double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double _Complex k[2] = {0.0, 0.0}, g[2] = {0.0, 0.0}, f1[2], f2[2];
    double ab = 0.0;
    ln_integrand(d, lambda, c, f1);
    for (int q = 0; q < 2; q++) {
        k[q] = gk_wk[7] * f1[q];
        g[q] = gk_wg[3] * f1[q];
    }
    ab += gk_wk[7] * (cabs(f1[0]) + cabs(f1[1]));
    for (int j = 0; j < 7; j++) {
        ln_integrand(d, lambda, c - h * gk_x[j], f1);
        ln_integrand(d, lambda, c + h * gk_x[j], f2);
        for (int q = 0; q < 2; q++) {
            k[q] += gk_wk[j] * (f1[q] + f2[q]);
            if (j % 2 == 1)
                g[q] += gk_wg[j / 2] * (f1[q] + f2[q]);
        }
        ab += gk_wk[j] * (cabs(f1[0]) + cabs(f1[1]) + cabs(f2[0]) + cabs(f2[1]));
    }
    *err = fmax(cabs(k[0] - g[0]), cabs(k[1] - g[1])) * h;
    *absint = ab * h;
    v[0] = k[0] * h;
    v[1] = k[1] * h;
}

/* Bisects [a, b] until its error estimate is below tol (its share of the range's tolerance) or
 * below the rounding floor (the piece's int |f| times floor), within a budget of panels. */
typedef struct {
    const ds_delay_dist *d;
    double _Complex lambda;
    double floor;
    long budget;
    double _Complex acc[2];
} ln_quad;

static void ln_adapt(ln_quad *q, double a, double b, double tol) {
    double err, ab;
    double _Complex v[2];
    ln_panel(q->d, q->lambda, a, b, v, &err, &ab);
    q->budget--;
    if (err <= tol || err <= q->floor * ab || q->budget <= 0) {
        q->acc[0] += v[0];
        q->acc[1] += v[1];
        return;
    }
    double mid = 0.5 * (a + b);
    ln_adapt(q, a, mid, 0.5 * tol);
    ln_adapt(q, mid, b, 0.5 * tol);
}

static ds_status laplace_lognormal(const ds_delay_dist *d, double _Complex lambda,
                                   double _Complex *l, double _Complex *dl) {
    if (creal(lambda) < 0.0)
        return DS_ERR_INVALID;
    double za = -8.7, zb = 8.7 + d->s;
    /* Pieces: the phase range |Im lambda| (tau(zb) - tau(za)) / 2 pi periods, 8 per period. */
    double periods =
        fabs(cimag(lambda)) * (exp(d->m + d->s * zb) - exp(d->m + d->s * za)) / (2.0 * DS_PI);
    double np = fmin(fmax(32.0, ceil(8.0 * periods)), 65536.0);
    size_t n = (size_t)np;
    double h = (zb - za) / np, scale = 0.0;
    for (size_t q = 0; q < n; q++) {
        double err, ab;
        double _Complex v[2];
        ln_panel(d, lambda, za + h * (double)q, za + h * (double)(q + 1), v, &err, &ab);
        scale += ab;
    }
    /* exp(-lambda tau) is rounded to about |lambda| tau eps in its phase: error estimates below
     * that are noise, not truncation. */
    double tau_hi = exp(d->m + d->s * zb);
    ln_quad qd = {d, lambda, fmax(1e-15, 8.0 * 2.2e-16 * cabs(lambda) * tau_hi), 4000000, {0, 0}};
    for (size_t q = 0; q < n; q++)
        ln_adapt(&qd, za + h * (double)q, za + h * (double)(q + 1), 1e-14 * scale / np);
    double _Complex *acc = qd.acc;
    double _Complex es = cexp(-lambda * d->shift);
    *l = es * acc[0];
    *dl = -d->shift * *l - es * acc[1];
    return DS_OK;
}

/* One law's transform L and its derivative at lambda (finite), for a law already checked. */
typedef ds_status lt_fn(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                        double _Complex *dl);

/* The fixed delay (and a Gaussian of scale 0): exp(-lambda mu), the same for both kinds. */
static ds_status point_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                          double _Complex *dl) {
    *l = cexp(-lambda * d->mu);
    *dl = -d->mu * *l;
    return DS_OK;
}

/* The truncated Gaussian's exact transform (the header's completed square). */
static ds_status gauss_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                          double _Complex *dl) {
    if (d->sigma == 0.0)
        return point_lt(d, lambda, l, dl);
    double al, be, g2, s = d->sigma;
    gauss_bounds(d, &al, &be, &g2);
    double z = creal(scaled_mass(d, al, be, g2, 0.0));
    *l = scaled_mass(d, al, be, g2, lambda) / z;
    /* d/dlambda of exp(E) Phi(gam + lambda s) is E' exp(E) Phi + s exp(E) phi(zeta), and
     * exp(E) phi(zeta) = exp(-gam^2/2 - lambda t) / sqrt(2 pi): no special functions. */
    double _Complex edge = 0.0;
    if (!isinf(be))
        edge += cexp(-0.5 * (be * be - g2) - lambda * d->upper);
    edge -= cexp(-0.5 * (al * al - g2) - lambda * d->lower);
    *dl = (-d->mu + lambda * s * s) * *l + s * INV_SQRT_2PI * edge / z;
    return DS_OK;
}

/* The Gaussian's DS_LAPLACE_APPROX: the untruncated Gaussian of location mu and scale sigma. */
static ds_status gauss_approx_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                                 double _Complex *dl) {
    if (d->sigma == 0.0)
        return point_lt(d, lambda, l, dl);
    double s2 = d->sigma * d->sigma;
    *l = cexp(-lambda * d->mu + 0.5 * lambda * lambda * s2);
    *dl = (-d->mu + lambda * s2) * *l;
    return DS_OK;
}

/* Another law's DS_LAPLACE_APPROX: the Gaussian of its mean and variance. */
static ds_status moments_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                            double _Complex *dl) {
    double m = ds_delay_dist_mean(d), v = ds_delay_dist_variance(d);
    *l = cexp(-lambda * m + 0.5 * lambda * lambda * v);
    *dl = (-m + lambda * v) * *l;
    return DS_OK;
}

static ds_status uniform_law_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                                double _Complex *dl) {
    *l = *dl = 0.0;
    add_uniform(d->lo, d->hi, 1.0, lambda, l, dl);
    return DS_OK;
}

static ds_status gamma_law_lt(const ds_delay_dist *d, double _Complex lambda, double _Complex *l,
                              double _Complex *dl) {
    return gamma_lt(d->shape, d->scale, d->shift, lambda, l, dl);
}

static ds_status exponential_law_lt(const ds_delay_dist *d, double _Complex lambda,
                                    double _Complex *l, double _Complex *dl) {
    return gamma_lt(1.0, d->mean, d->shift, lambda, l, dl);
}

/* Every law's transforms by its kind (DS_LAPLACE_EXACT, DS_LAPLACE_APPROX); none for the
 * matrix. */
static const struct {
    lt_fn *exact, *approx;
} transforms[DS_DELAY_KIND_COUNT] = {
    [DS_DELAY_FIXED] = {point_lt, point_lt},
    [DS_DELAY_TRUNC_GAUSS] = {gauss_lt, gauss_approx_lt},
    [DS_DELAY_UNIFORM] = {uniform_law_lt, moments_lt},
    [DS_DELAY_GAMMA] = {gamma_law_lt, moments_lt},
    [DS_DELAY_LOGNORMAL] = {laplace_lognormal, moments_lt},
    [DS_DELAY_EXPONENTIAL] = {exponential_law_lt, moments_lt},
    [DS_DELAY_MIXTURE] = {mixture_lt, moments_lt},
    [DS_DELAY_EMPIRICAL] = {empirical_lt, moments_lt},
};

/* The transform of a law already checked (ds_delay_dist_laplace_eval without the check). */
static ds_status laplace_kind(const ds_delay_dist *d, ds_laplace_kind kind, double _Complex lambda,
                              double _Complex *L, double _Complex *dL) {
    if (!isfinite(creal(lambda)) || !isfinite(cimag(lambda)))
        return DS_ERR_INVALID;
    if (!((unsigned)d->kind < DS_DELAY_KIND_COUNT) || !transforms[d->kind].exact)
        return DS_ERR_INVALID;
    lt_fn *f = kind == DS_LAPLACE_APPROX ? transforms[d->kind].approx : transforms[d->kind].exact;
    double _Complex l, dl;
    ds_status st = f(d, lambda, &l, &dl);
    if (st != DS_OK)
        return st;
    if (L)
        *L = l;
    if (dL)
        *dL = dl;
    return DS_OK;
}

ds_status ds_delay_dist_laplace_eval(const ds_delay_dist *d, ds_laplace_kind kind,
                                     double _Complex lambda, double _Complex *L,
                                     double _Complex *dL) {
    if (!d || d->kind == DS_DELAY_MATRIX || ds_delay_dist_check(d) != DS_OK)
        return DS_ERR_INVALID;
    return laplace_kind(d, kind, lambda, L, dL);
}

double ds__laplace_re_min(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_LOGNORMAL ? 0.0 : -INFINITY;
}

ds_status ds__laplace_unchecked(const ds_delay_dist *d, double _Complex lambda, double _Complex *L,
                                double _Complex *dL) {
    return laplace_kind(d, DS_LAPLACE_EXACT, lambda, L, dL);
}

double _Complex ds_delay_dist_laplace(const ds_delay_dist *d, double _Complex lambda) {
    double _Complex l;
    if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lambda, &l, NULL) != DS_OK)
        return NAN;
    return l;
}

double _Complex ds_delay_dist_laplace_approx(const ds_delay_dist *d, double _Complex lambda) {
    double _Complex l;
    if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_APPROX, lambda, &l, NULL) != DS_OK)
        return NAN;
    return l;
}

ds_status ds_char_eq_eval(const ds_delay_dist *d, ds_laplace_kind kind, double a,
                          double _Complex lambda, double _Complex *D, double _Complex *dD) {
    if (!isfinite(a))
        return DS_ERR_INVALID;
    double _Complex l, dl;
    ds_status st = ds_delay_dist_laplace_eval(d, kind, lambda, &l, &dl);
    if (st != DS_OK)
        return st;
    if (D)
        *D = a * (1.0 - l) - lambda + lambda * lambda;
    if (dD)
        *dD = -a * dl - 1.0 + 2.0 * lambda;
    return DS_OK;
}

double _Complex ds__laplace_dmu(const ds_delay_dist *d, double _Complex lambda) {
    double _Complex l, dl;
    if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, lambda, &l, &dl) != DS_OK)
        return NAN;
    if (is_point(d))
        return -lambda * l;
    /* rho_mu = (tau - m)/s^2 rho - (Z_mu / Z) rho, and int tau rho e^{-lambda tau} = -L', which
     * gives dL/dm = -(L' + E[tau] L) / s^2 (equal to -lambda L without truncation). */
    double s2 = d->sigma * d->sigma;
    return -(dl + ds_delay_dist_mean(d) * l) / s2;
}

double ds__moment2(const ds_delay_dist *d) {
    double m = ds_delay_dist_mean(d);
    return ds_delay_dist_variance(d) + m * m;
}

/* The Gaussian's (and a point's) interval, as the paper's code has always cut it. */
static void gauss_support(const ds_delay_dist *d, double tail, double *lo, double *hi) {
    if (is_point(d)) {
        *lo = *hi = d->mu;
        return;
    }
    *lo = ds_delay_dist_quantile(d, tail);
    *hi = ds_delay_dist_quantile(d, 1.0 - tail);
    if (*lo - d->lower < 1e-9 * (1.0 + d->sigma))
        *lo = d->lower; /* a cut that close to the edge would only add a tiny sliver */
}

/* A mixture: the union of its components' intervals; a point mass at the top end is moved just
 * inside [lo, hi) (cells are half open) unless the whole law is one point. */
static void mixture_support(const ds_delay_dist *d, double tail, double *lo, double *hi) {
    *lo = INFINITY;
    *hi = -INFINITY;
    int top_point = 0;
    for (int k = 1; k <= 2; k++) {
        double wk = k == 1 ? d->w : 1.0 - d->w, a, b;
        if (!(wk > 0.0))
            continue;
        ds_delay_dist c = ds__mix_component(d, k);
        gauss_support(&c, tail, &a, &b);
        *lo = fmin(*lo, a);
        if (b >= *hi) {
            top_point = b > *hi ? c.sigma == 0.0 : top_point || c.sigma == 0.0;
            *hi = b;
        }
    }
    if (top_point && *hi > *lo)
        *hi = nextafter(*hi, INFINITY);
}

void ds__support(const ds_delay_dist *d, double tail, double *lo, double *hi) {
    switch (d->kind) {
    case DS_DELAY_UNIFORM:
        *lo = d->lo;
        *hi = d->hi;
        return;
    case DS_DELAY_EMPIRICAL:
        *lo = d->samples[0];
        *hi = d->samples[d->nsamples - 1];
        return;
    case DS_DELAY_MIXTURE:
        mixture_support(d, tail, lo, hi);
        return;
    case DS_DELAY_GAMMA:
    case DS_DELAY_LOGNORMAL:
    case DS_DELAY_EXPONENTIAL:
        *lo = ds_delay_dist_quantile(d, tail);
        *hi = ds_delay_dist_quantile(d, 1.0 - tail);
        if (*lo - d->shift < 1e-9 * (1.0 + sqrt(ds_delay_dist_variance(d))))
            *lo = d->shift;
        return;
    default:
        gauss_support(d, tail, lo, hi);
    }
}

void ds__delay_cell(const ds_delay_dist *d, double c, double e, double *mass, double *m1) {
    const ds__law *law = ds__law_of(d->kind);
    if (!law) { /* the matrix: no law, no cells */
        *mass = *m1 = 0.0;
        return;
    }
    law->cell(d, c, e, mass, m1);
}

void ds__gauss_legendre(size_t n, double lo, double hi, double *x, double *w) {
    /* Newton on P_n from the Chebyshev-like initial guesses; the three-term recurrence gives
     * P_n and P_n' together, and 100 iterations are never reached in practice. */
    double c = 0.5 * (hi + lo), h = 0.5 * (hi - lo);
    for (size_t i = 0; i < (n + 1) / 2; i++) {
        double z = cos(DS_PI * ((double)i + 0.75) / ((double)n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (size_t k = 2; k <= n; k++) {
                double p2 = ((2.0 * (double)k - 1.0) * z * p1 - ((double)k - 1.0) * p0) / (double)k;
                p0 = p1;
                p1 = p2;
            }
            dp = (double)n * (z * p1 - p0) / (z * z - 1.0);
            double step = p1 / dp;
            z -= step;
            if (fabs(step) < 1e-16)
                break;
        }
        double wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = c - h * z;
        x[n - 1 - i] = c + h * z;
        w[i] = w[n - 1 - i] = h * wi;
    }
}
