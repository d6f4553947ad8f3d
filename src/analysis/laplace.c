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
 */
#include "analysis.h"

#include <cerf.h>
#include <math.h>

#define SQRT1_2 0.70710678118654752440
#define INV_SQRT_2PI 0.39894228040143267794
#define DS_PI 3.14159265358979323846

ds_delay_dist ds__gauss(double mu, double sigma, double lower, double upper) {
    ds_delay_dist d = {
        .kind = DS_DELAY_TRUNC_GAUSS, .mu = mu, .sigma = sigma, .lower = lower, .upper = upper};
    return d;
}

static int is_point(const ds_delay_dist *d) {
    return d->kind == DS_DELAY_FIXED || d->sigma == 0.0;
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

ds_status ds_delay_dist_laplace_eval(const ds_delay_dist *d, ds_laplace_kind kind,
                                     double _Complex lambda, double _Complex *L,
                                     double _Complex *dL) {
    if (!d || d->kind == DS_DELAY_MATRIX || ds_delay_dist_check(d) != DS_OK ||
        !isfinite(creal(lambda)) || !isfinite(cimag(lambda)))
        return DS_ERR_INVALID;
    double _Complex l, dl;
    if (is_point(d)) {
        l = cexp(-lambda * d->mu);
        dl = -d->mu * l;
    } else if (kind == DS_LAPLACE_APPROX) {
        double s2 = d->sigma * d->sigma;
        l = cexp(-lambda * d->mu + 0.5 * lambda * lambda * s2);
        dl = (-d->mu + lambda * s2) * l;
    } else {
        double al, be, g2, s = d->sigma;
        gauss_bounds(d, &al, &be, &g2);
        double z = creal(scaled_mass(d, al, be, g2, 0.0));
        l = scaled_mass(d, al, be, g2, lambda) / z;
        /* d/dlambda of exp(E) Phi(gam + lambda s) is E' exp(E) Phi + s exp(E) phi(zeta), and
         * exp(E) phi(zeta) = exp(-gam^2/2 - lambda t) / sqrt(2 pi): no special functions. */
        double _Complex edge = 0.0;
        if (!isinf(be))
            edge += cexp(-0.5 * (be * be - g2) - lambda * d->upper);
        edge -= cexp(-0.5 * (al * al - g2) - lambda * d->lower);
        dl = (-d->mu + lambda * s * s) * l + s * INV_SQRT_2PI * edge / z;
    }
    if (L)
        *L = l;
    if (dL)
        *dL = dl;
    return DS_OK;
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

void ds__support(const ds_delay_dist *d, double tail, double *lo, double *hi) {
    if (is_point(d)) {
        *lo = *hi = d->mu;
        return;
    }
    *lo = ds_delay_dist_quantile(d, tail);
    *hi = ds_delay_dist_quantile(d, 1.0 - tail);
    if (*lo - d->lower < 1e-9 * (1.0 + d->sigma))
        *lo = d->lower; /* a cut that close to the edge would only add a tiny sliver */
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
