/*
 * hopf.c - bifurcations of the mean field's stationary state in the (a, mu) plane, mu = tau_0:
 * pitchfork a E[tau] = 1, the Hopf family of the paper's Eq. (hopf), the same family for the
 * exact transform by pseudo-arclength continuation of D(i omega) = 0, the ZFH points, and the
 * global-bifurcation curve a E[tau^2] = 2 where the rotating state's radius diverges.
 *
 * The exact curves are continued in (a, mu, omega) rather than at fixed omega because the two
 * branches of each Hopf curve meet at a fold in omega (omega_max), which a fixed-omega Newton
 * cannot pass.
 *
 * A law other than the truncated Gaussian (and the fixed delay) moves along its shift family,
 * mu = E[tau] (analysis.h). There the shift changes only the phase of L(i omega), so the Hopf
 * equation is solved in closed form at every omega (law_hopf below): Eq. (hopf) with
 * q = |L(i omega)|^2 and the phase of the centred transform added; the ZFH points are the
 * approximate formula with sigma^2 = Var[tau], exactly; the approximate curves are the paper's
 * formulas with sigma the law's standard deviation (its first two cumulants).
 */
#include "analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DS_PI 3.14159265358979323846

const char *ds_curve_kind_name(ds_curve_kind kind) {
    switch (kind) {
    case DS_CURVE_PITCHFORK:
        return "pitchfork";
    case DS_CURVE_PITCHFORK_APPROX:
        return "pitchfork_approx";
    case DS_CURVE_HOPF:
        return "hopf";
    case DS_CURVE_HOPF_EXACT:
        return "hopf_exact";
    case DS_CURVE_GLOBAL:
        return "global";
    case DS_CURVE_GLOBAL_APPROX:
        return "global_approx";
    }
    return "unknown";
}

/* ---------------------------------------------------------------- ZFH points */

ds_status ds_zfh_approx(double sigma, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!isfinite(sigma) || sigma < 0.0)
        return DS_ERR_INVALID;
    if (sigma >= 1.0)
        return DS_ERR_NOT_FOUND;
    if (sigma == 0.0) {
        out->count = 1;
        out->a[0] = 0.5;
        out->mu[0] = 2.0;
        return DS_OK;
    }
    double r = sqrt(1.0 - sigma * sigma);
    out->count = 2;
    /* (1 - r)/sigma^2 rewritten as 1/(1 + r): no cancellation for small sigma. */
    out->a[0] = 1.0 / (1.0 + r);
    out->a[1] = (1.0 + r) / (sigma * sigma);
    out->mu[0] = 1.0 / out->a[0];
    out->mu[1] = 1.0 / out->a[1];
    return DS_OK;
}

/* E[tau^2] - 2 E[tau] at location t0: zero at a ZFH point (with a = 1/E[tau]). */
static double zfh_gap(double t0, double sigma, double lower, double upper) {
    ds_delay_dist d = ds__gauss(t0, sigma, lower, upper);
    if (ds_delay_dist_check(&d) != DS_OK)
        return NAN;
    return ds__moment2(&d) - 2.0 * ds_delay_dist_mean(&d);
}

ds_status ds_zfh_exact(double sigma, double lower, double upper, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!isfinite(sigma) || sigma < 0.0 || !isfinite(lower) || lower < 0.0 || isnan(upper) ||
        upper <= lower)
        return DS_ERR_INVALID;
    if (sigma == 0.0) {
        if (!(2.0 >= lower && 2.0 <= upper))
            return DS_ERR_NOT_FOUND;
        out->count = 1;
        out->a[0] = 0.5;
        out->mu[0] = 2.0;
        return DS_OK;
    }
    /* A scan fine enough that two sign changes never share a cell at the scales of the model
     * (the gap is smooth on the scale sigma), then bisection to full precision. */
    double t_lo = lower - 10.0 * sigma, t_hi = lower + 10.0;
    const int cells = 4000;
    double prev_t = t_lo, prev_g = zfh_gap(t_lo, sigma, lower, upper);
    for (int k = 1; k <= cells && out->count < 2; k++) {
        double t = t_lo + (t_hi - t_lo) * k / cells, g = zfh_gap(t, sigma, lower, upper);
        if (isfinite(prev_g) && isfinite(g) && (prev_g < 0.0) != (g < 0.0)) {
            double x0 = prev_t, x1 = t, g0 = prev_g;
            for (int it = 0; it < 200 && x1 - x0 > 1e-15 * (1.0 + fabs(x1)); it++) {
                double xm = 0.5 * (x0 + x1), gm = zfh_gap(xm, sigma, lower, upper);
                if ((gm < 0.0) == (g0 < 0.0)) {
                    x0 = xm;
                    g0 = gm;
                } else {
                    x1 = xm;
                }
            }
            double tz = 0.5 * (x0 + x1);
            ds_delay_dist d = ds__gauss(tz, sigma, lower, upper);
            out->a[out->count] = 1.0 / ds_delay_dist_mean(&d);
            out->mu[out->count] = tz;
            out->count++;
        }
        prev_t = t;
        prev_g = g;
    }
    if (out->count == 2 && out->a[0] > out->a[1]) {
        double ta = out->a[0], tm = out->mu[0];
        out->a[0] = out->a[1];
        out->mu[0] = out->mu[1];
        out->a[1] = ta;
        out->mu[1] = tm;
    }
    return out->count ? DS_OK : DS_ERR_NOT_FOUND;
}

ds_status ds_zfh_law(const ds_delay_dist *d, ds_zfh *out) {
    memset(out, 0, sizeof *out);
    if (!d || d->kind == DS_DELAY_MATRIX || ds_delay_dist_check(d) != DS_OK)
        return DS_ERR_INVALID;
    if (d->kind == DS_DELAY_FIXED)
        return ds_zfh_exact(0.0, 0.0, INFINITY, out);
    if (d->kind == DS_DELAY_TRUNC_GAUSS)
        return ds_zfh_exact(d->sigma, d->lower, d->upper, out);
    /* a E = 1 and a (E^2 + V) = 2 in the shift family: E = 1 -+ sqrt(1 - V), a = 1 / E; only
     * means the family reaches with delays >= 0 count. */
    double v = ds_delay_dist_variance(d), lo = fmax(ds__plane_min_mean(d), 0.0);
    if (!(v < 1.0))
        return DS_ERR_NOT_FOUND;
    double r = sqrt(1.0 - v), mean[2] = {1.0 + r, v / (1.0 + r)}; /* 1 - r without cancellation */
    for (int k = 0; k < (r > 0.0 ? 2 : 1); k++)
        if (mean[k] >= lo && mean[k] > 0.0) {
            out->mu[out->count] = mean[k];
            out->a[out->count++] = 1.0 / mean[k];
        }
    return out->count ? DS_OK : DS_ERR_NOT_FOUND;
}

/* ---------------------------------------------------------------- the approximate Hopf family */

double ds_hopf_omega_max(double sigma) {
    if (!(sigma >= 0.0) || sigma >= 1.0)
        return NAN;
    if (sigma == 0.0)
        return INFINITY;
    /* f(u) = log(1+u) - s^2 u is concave with f(0) = 0 < f'(0): one positive root. */
    double s2 = sigma * sigma, lo = 0.0, hi = 1.0;
    while (log1p(hi) - s2 * hi > 0.0)
        hi *= 2.0;
    lo = hi / 2.0;
    if (hi == 1.0)
        lo = 0.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
        double m = 0.5 * (lo + hi);
        if (log1p(m) - s2 * m > 0.0)
            lo = m;
        else
            hi = m;
    }
    return sqrt(0.5 * (lo + hi));
}

ds_status ds_hopf_approx_point(double sigma, double omega, int branch, int n, double *a,
                               double *mu) {
    if (!isfinite(sigma) || sigma < 0.0 || !(omega > 0.0) || !isfinite(omega) || n < 0 ||
        (branch != -1 && branch != 1))
        return DS_ERR_INVALID;
    double w2 = omega * omega;
    double em1 = expm1(-sigma * sigma * w2); /* q - 1, q = exp(-sigma^2 omega^2) */
    double disc = w2 + (1.0 + w2) * em1;     /* q (1 + omega^2) - 1 */
    if (disc < 0.0)
        return DS_ERR_NOT_FOUND;
    double r = sqrt(disc), av;
    if (branch < 0) {
        /* omega (omega - r) / (1 - q), rationalised: exact at sigma = 0, no cancellation. */
        av = omega * (1.0 + w2) / (omega + r);
    } else {
        if (em1 == 0.0)
            return DS_ERR_NOT_FOUND;
        av = omega * (omega + r) / (-em1);
    }
    *a = av;
    *mu = (atan2(omega, av - w2) + 2.0 * DS_PI * n) / omega;
    return DS_OK;
}

/* ---------------------------------------------------------------- the exact Hopf equation */

typedef struct {
    double sigma, lower, upper;
} shape;

/* F = D(i omega) at (a, mu) and its partials in a, mu, omega. */
static int hopf_residual(const shape *sh, const double x[3], double _Complex *F,
                         double _Complex J[3]) {
    double a = x[0], mu = x[1], om = x[2];
    ds_delay_dist d = ds__gauss(mu, sh->sigma, sh->lower, sh->upper);
    if (sh->sigma == 0.0)
        d.kind = DS_DELAY_FIXED;
    double _Complex lam = I * om, L, dL;
    if (ds_delay_dist_laplace_eval(&d, DS_LAPLACE_EXACT, lam, &L, &dL) != DS_OK)
        return -1;
    *F = a * (1.0 - L) - lam + lam * lam;
    if (J) {
        J[0] = 1.0 - L;
        J[1] = -a * ds__laplace_dmu(&d, lam);
        J[2] = I * (-a * dL - 1.0 + 2.0 * lam);
    }
    if (!isfinite(creal(*F)) || !isfinite(cimag(*F)))
        return -1;
    return 0;
}

static double hopf_scale(const double x[3]) {
    return 1.0 + fabs(x[0]) + fabs(x[2]) + x[2] * x[2];
}

ds_status ds_hopf_exact_point(double sigma, double lower, double upper, double omega, double *a,
                              double *mu) {
    if (!isfinite(sigma) || sigma < 0.0 || !(omega > 0.0) || !isfinite(*a) || !isfinite(*mu))
        return DS_ERR_INVALID;
    shape sh = {sigma, lower, upper};
    double x[3] = {*a, *mu, omega};
    for (int it = 0; it < 60; it++) {
        double _Complex F, J[3];
        if (hopf_residual(&sh, x, &F, J))
            return DS_ERR_NOT_FOUND;
        double m00 = creal(J[0]), m01 = creal(J[1]), m10 = cimag(J[0]), m11 = cimag(J[1]);
        double det = m00 * m11 - m01 * m10;
        if (det == 0.0 || !isfinite(det))
            return DS_ERR_NOT_FOUND;
        double da = -(m11 * creal(F) - m01 * cimag(F)) / det;
        double dm = -(-m10 * creal(F) + m00 * cimag(F)) / det;
        /* Damp steps that would move mu by more than a unit: outside the basin the Gaussian
         * tail terms change by orders of magnitude. */
        double lim = fabs(dm) > 1.0 ? 1.0 / fabs(dm) : 1.0;
        x[0] += lim * da;
        x[1] += lim * dm;
        if (fabs(da) + fabs(dm) < 1e-14 * (1.0 + fabs(x[0]) + fabs(x[1]))) {
            hopf_residual(&sh, x, &F, NULL);
            if (cabs(F) > 1e-10 * hopf_scale(x))
                return DS_ERR_NOT_FOUND;
            *a = x[0];
            *mu = x[1];
            return DS_OK;
        }
    }
    return DS_ERR_NOT_FOUND;
}

/* ---------------------------------------------------------------- curve storage */

struct ds_bifurcation {
    ds_bifurcation_params p;
    int shifted;     /* 1: the plane of p.delay's shift family (mu = E[tau]); 0: the Gaussian's */
    double var;      /* shifted: Var[tau] */
    double mu_lo;    /* the smallest mu of the plane: 0, or the shift family's smallest mean */
    double *samples; /* an empirical law's samples, copied (p.delay.samples points here) */
    size_t ncurves, cap;
    ds_curve *curves;
};

typedef struct {
    ds_curve_point *pts;
    size_t n, cap;
} ptbuf;

static ds_status buf_push(ptbuf *b, double om, double a, double mu) {
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 256;
        ds_curve_point *np = realloc(b->pts, nc * sizeof *np);
        if (!np)
            return DS_ERR_NOMEM;
        b->pts = np;
        b->cap = nc;
    }
    b->pts[b->n].omega = om;
    b->pts[b->n].a = a;
    b->pts[b->n].mu = mu;
    b->n++;
    return DS_OK;
}

/* Moves the buffer into a new curve (curves of fewer than 2 points are dropped). */
static ds_status add_curve(ds_bifurcation *bf, ds_curve_kind kind, int n, ptbuf *b) {
    if (b->n < 2) {
        b->n = 0;
        return DS_OK;
    }
    if (bf->ncurves == bf->cap) {
        size_t nc = bf->cap ? 2 * bf->cap : 16;
        ds_curve *c = realloc(bf->curves, nc * sizeof *c);
        if (!c)
            return DS_ERR_NOMEM;
        bf->curves = c;
        bf->cap = nc;
    }
    ds_curve *c = &bf->curves[bf->ncurves++];
    c->kind = kind;
    c->n = n;
    c->count = b->n;
    c->pts = b->pts;
    c->max_deviation = NAN;
    c->part.omega = c->part.a = c->part.mu = NAN;
    b->pts = NULL;
    b->n = b->cap = 0;
    return DS_OK;
}

static int in_box(const ds_bifurcation *bf, double a, double mu) {
    return a > 0.0 && a <= bf->p.a_max && mu >= bf->mu_lo && mu <= bf->p.mu_max && isfinite(a) &&
           isfinite(mu);
}

/* Appends a sampled point, splitting the curve where it leaves the box. */
static ds_status sample(ds_bifurcation *bf, ds_curve_kind kind, int n, ptbuf *b, double om,
                        double a, double mu) {
    if (in_box(bf, a, mu))
        return buf_push(b, om, a, mu);
    return add_curve(bf, kind, n, b);
}

/* ---------------------------------------------------------------- pitchfork and global curves */

static ds_status moment_curves(ds_bifurcation *bf) {
    ptbuf b = {0};
    ds_status st = DS_OK;
    size_t P = bf->p.points;
    for (int kind = 0; kind < 4 && st == DS_OK; kind++) {
        for (size_t k = 1; k <= P && st == DS_OK; k++) {
            /* Quadratic spacing: the pitchfork's a = 1/mu needs resolution at small mu. */
            double u = (double)k / (double)P, mu = bf->p.mu_max * u * u;
            ds_delay_dist d = ds__gauss(mu, bf->p.sigma, bf->p.lower, bf->p.upper);
            double m1 = mu, m2 = mu * mu + bf->p.sigma * bf->p.sigma, a = NAN;
            if (bf->shifted && (kind == 0 || kind == 2)) {
                m2 = mu * mu + bf->var; /* the shift keeps the variance */
            } else if (kind == 0 || kind == 2) {
                if (bf->p.sigma == 0.0)
                    d.kind = DS_DELAY_FIXED;
                if (ds_delay_dist_check(&d) != DS_OK)
                    continue;
                m1 = ds_delay_dist_mean(&d);
                m2 = ds__moment2(&d);
            }
            if (kind < 2)
                a = 1.0 / m1;
            else if (2.0 * m1 < m2) /* a E[tau] < 1 on the curve a E[tau^2] = 2 */
                a = 2.0 / m2;
            ds_curve_kind ck = kind == 0   ? DS_CURVE_PITCHFORK
                               : kind == 1 ? DS_CURVE_PITCHFORK_APPROX
                               : kind == 2 ? DS_CURVE_GLOBAL
                                           : DS_CURVE_GLOBAL_APPROX;
            st = sample(bf, ck, 0, &b, 0.0, a, mu);
        }
        if (st == DS_OK) {
            ds_curve_kind ck = kind == 0   ? DS_CURVE_PITCHFORK
                               : kind == 1 ? DS_CURVE_PITCHFORK_APPROX
                               : kind == 2 ? DS_CURVE_GLOBAL
                                           : DS_CURVE_GLOBAL_APPROX;
            st = add_curve(bf, ck, 0, &b);
        }
    }
    free(b.pts);
    return st;
}

static ds_status approx_hopf(ds_bifurcation *bf, int n) {
    double s = bf->p.sigma, wmax = ds_hopf_omega_max(s);
    if (isnan(wmax))
        return DS_OK;
    ptbuf b = {0};
    ds_status st = DS_OK;
    size_t P = bf->p.points;
    if (isinf(wmax)) {
        /* sigma = 0: a = (1 + omega^2)/2 reaches a_max at omega = sqrt(2 a_max - 1). */
        double wt = sqrt(fmax(2.0 * bf->p.a_max - 1.0, 1e-6)) * 1.0001;
        for (size_t k = 1; k <= P && st == DS_OK; k++) {
            double om = wt * (double)k / (double)P, a, mu;
            if (ds_hopf_approx_point(s, om, -1, n, &a, &mu) == DS_OK)
                st = sample(bf, DS_CURVE_HOPF, n, &b, om, a, mu);
        }
    } else {
        /* Sine spacing concentrates samples at the fold omega_max where the branches meet. */
        for (int br = -1; br <= 1 && st == DS_OK; br += 2) {
            for (size_t k = 1; k <= P && st == DS_OK; k++) {
                size_t kk = br < 0 ? k : P + 1 - k;
                double om = wmax * sin(0.5 * DS_PI * (double)kk / (double)P), a, mu;
                if (kk == P)
                    om = wmax;
                if (ds_hopf_approx_point(s, om, br, n, &a, &mu) == DS_OK)
                    st = sample(bf, DS_CURVE_HOPF, n, &b, om, a, mu);
            }
        }
    }
    if (st == DS_OK)
        st = add_curve(bf, DS_CURVE_HOPF, n, &b);
    free(b.pts);
    return st;
}

/* ---------------------------------------------------------------- exact Hopf by continuation */

/* Solves the 3x3 system m x = r by Gaussian elimination with partial pivoting; -1 if singular. */
static int solve3(double m[3][3], double r[3], double x[3]) {
    for (int c = 0; c < 3; c++) {
        int p = c;
        for (int k = c + 1; k < 3; k++)
            if (fabs(m[k][c]) > fabs(m[p][c]))
                p = k;
        if (m[p][c] == 0.0)
            return -1;
        for (int k = 0; k < 3; k++) {
            double t = m[c][k];
            m[c][k] = m[p][k];
            m[p][k] = t;
        }
        double t = r[c];
        r[c] = r[p];
        r[p] = t;
        for (int k = c + 1; k < 3; k++) {
            double f = m[k][c] / m[c][c];
            for (int j = c; j < 3; j++)
                m[k][j] -= f * m[c][j];
            r[k] -= f * r[c];
        }
    }
    for (int c = 2; c >= 0; c--) {
        double s = r[c];
        for (int j = c + 1; j < 3; j++)
            s -= m[c][j] * x[j];
        x[c] = s / m[c][c];
    }
    return 0;
}

/* Unit tangent of the solution curve in scaled coordinates u = x / sc. */
static int tangent(const shape *sh, const double x[3], const double sc[3], double t[3]) {
    double _Complex F, J[3];
    if (hopf_residual(sh, x, &F, J))
        return -1;
    double r0[3], r1[3];
    for (int k = 0; k < 3; k++) {
        r0[k] = creal(J[k]) * sc[k];
        r1[k] = cimag(J[k]) * sc[k];
    }
    t[0] = r0[1] * r1[2] - r0[2] * r1[1];
    t[1] = r0[2] * r1[0] - r0[0] * r1[2];
    t[2] = r0[0] * r1[1] - r0[1] * r1[0];
    double nrm = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (!(nrm > 0.0))
        return -1;
    for (int k = 0; k < 3; k++)
        t[k] /= nrm;
    return 0;
}

/* Continues from x along +-t, appending points to b; stops at the box, omega -> 0 or failure. */
static ds_status continue_branch(const ds_bifurcation *bf, const shape *sh, const double x0[3],
                                 const double sc[3], double dir, ptbuf *b) {
    double x[3] = {x0[0], x0[1], x0[2]}, t[3];
    if (tangent(sh, x, sc, t))
        return DS_OK;
    for (int k = 0; k < 3; k++)
        t[k] *= dir;
    double h = 2e-3, hmax = 4e-3, hmin = 1e-9;
    for (size_t step = 0; step < 200000; step++) {
        double xp[3], xn[3];
        for (int k = 0; k < 3; k++)
            xp[k] = xn[k] = x[k] + h * t[k] * sc[k];
        int ok = 0, iters = 0;
        for (; iters < 10; iters++) {
            double _Complex F, J[3];
            if (hopf_residual(sh, xn, &F, J))
                break;
            double m[3][3], r[3], du[3];
            for (int k = 0; k < 3; k++) {
                m[0][k] = creal(J[k]) * sc[k];
                m[1][k] = cimag(J[k]) * sc[k];
                m[2][k] = t[k];
            }
            r[0] = -creal(F);
            r[1] = -cimag(F);
            r[2] = 0.0;
            for (int k = 0; k < 3; k++)
                r[2] -= t[k] * (xn[k] - xp[k]) / sc[k];
            if (solve3(m, r, du))
                break;
            double nd = 0.0;
            for (int k = 0; k < 3; k++) {
                xn[k] += du[k] * sc[k];
                nd += fabs(du[k]);
            }
            if (nd < 1e-13) {
                hopf_residual(sh, xn, &F, NULL);
                ok = cabs(F) < 1e-11 * hopf_scale(xn);
                break;
            }
        }
        if (!ok) {
            h *= 0.5;
            if (h < hmin)
                return DS_OK; /* a singular point or the end of the model's domain */
            continue;
        }
        double tn[3];
        if (tangent(sh, xn, sc, tn))
            return DS_OK;
        double dot = tn[0] * t[0] + tn[1] * t[1] + tn[2] * t[2];
        if (dot < 0.0)
            for (int k = 0; k < 3; k++)
                tn[k] = -tn[k];
        if (fabs(dot) < 0.9) { /* the tangent turned too fast: retry shorter */
            h *= 0.5;
            if (h < hmin)
                return DS_OK;
            continue;
        }
        memcpy(x, xn, sizeof x);
        memcpy(t, tn, sizeof t);
        if (!(x[2] > 1e-6 * sc[2]) || !in_box(bf, x[0], x[1]))
            return DS_OK;
        ds_status st = buf_push(b, x[2], x[0], x[1]);
        if (st != DS_OK)
            return st;
        if (iters <= 3)
            h = fmin(1.5 * h, hmax);
    }
    return DS_OK;
}

/* Relative distance of (a, mu) to the approximate curve n: the analytic curve is minimised over
 * omega near the exact point's omega on both branches (a scan, then golden section), so that
 * neither the sampling of a polyline nor the box clipping enters the deviation. */
static double approx_rel(double sigma, int n, int br, double om, double a, double mu) {
    double aa, mm;
    if (ds_hopf_approx_point(sigma, om, br, n, &aa, &mm) != DS_OK)
        return INFINITY;
    double x = aa / a - 1.0, y = mm / mu - 1.0;
    return sqrt(x * x + y * y);
}

static double approx_distance(double sigma, int n, double om, double a, double mu) {
    double wmax = ds_hopf_omega_max(sigma), best = INFINITY;
    if (isnan(wmax))
        return best;
    double lo = 0.25 * om, hi = fmin(4.0 * om, wmax);
    if (!(hi > lo))
        return best;
    for (int br = -1; br <= 1; br += 2) {
        const int K = 200;
        int kb = -1;
        double db = INFINITY;
        for (int k = 0; k <= K; k++) {
            double w = lo + (hi - lo) * k / K, dv = approx_rel(sigma, n, br, w, a, mu);
            if (dv < db) {
                db = dv;
                kb = k;
            }
        }
        if (kb < 0)
            continue;
        double x0 = lo + (hi - lo) * (kb > 0 ? kb - 1 : 0) / K;
        double x1 = lo + (hi - lo) * (kb < K ? kb + 1 : K) / K;
        const double g = 0.61803398874989484820;
        for (int it = 0; it < 80; it++) {
            double c = x1 - g * (x1 - x0), d = x0 + g * (x1 - x0);
            if (approx_rel(sigma, n, br, c, a, mu) < approx_rel(sigma, n, br, d, a, mu))
                x1 = d;
            else
                x0 = c;
        }
        db = fmin(db, approx_rel(sigma, n, br, 0.5 * (x0 + x1), a, mu));
        best = fmin(best, db);
    }
    return best;
}

/* 1 if (a, mu) lies on an exact curve of member n already computed. */
static int known_exact(const ds_bifurcation *bf, int n, double a, double mu) {
    for (size_t i = 0; i < bf->ncurves; i++) {
        const ds_curve *c = &bf->curves[i];
        if (c->kind != DS_CURVE_HOPF_EXACT || c->n != n)
            continue;
        for (size_t k = 0; k < c->count; k++)
            if (fabs(c->pts[k].a / a - 1.0) + fabs(c->pts[k].mu / mu - 1.0) < 1e-2)
                return 1;
    }
    return 0;
}

/* Continues the exact curve through the exact point nearest the approximate piece `best` (or,
 * with best NULL, from the exact ZFH point). */
static ds_status exact_piece(ds_bifurcation *bf, int n, const ds_curve *best) {
    size_t first = bf->ncurves;
    shape sh = {bf->p.sigma, bf->p.lower, bf->p.upper};
    double wscale = 1.0, x[3];
    int found = 0;
    if (!best) {
        /* No approximate curve (sigma >= 1): the exact n = 0 curve may still leave the exact
         * ZFH point, with omega growing from 0 along it. */
        ds_zfh z;
        if (n != 0 || ds_zfh_exact(sh.sigma, sh.lower, sh.upper, &z) != DS_OK)
            return DS_OK;
        x[0] = z.a[0];
        x[1] = z.mu[0];
        x[2] = 1e-2;
        found = ds_hopf_exact_point(sh.sigma, sh.lower, sh.upper, x[2], &x[0], &x[1]) == DS_OK &&
                in_box(bf, x[0], x[1]);
        if (!found)
            return DS_OK;
    }
    for (size_t k = 0; best && k < best->count; k++)
        wscale = fmax(wscale, best->pts[k].omega);
    double sc[3] = {bf->p.a_max, bf->p.mu_max, wscale};
    static const double where[] = {0.5, 0.25, 0.75, 0.1, 0.9};
    for (size_t w = 0; best && w < sizeof where / sizeof where[0] && !found; w++) {
        const ds_curve_point *p0 = &best->pts[(size_t)(where[w] * (double)(best->count - 1))];
        x[0] = p0->a;
        x[1] = p0->mu;
        x[2] = p0->omega;
        found = ds_hopf_exact_point(sh.sigma, sh.lower, sh.upper, x[2], &x[0], &x[1]) == DS_OK &&
                in_box(bf, x[0], x[1]);
    }
    if (!found || known_exact(bf, n, x[0], x[1]))
        return DS_OK;
    ptbuf back = {0}, fwd = {0};
    ds_status st = continue_branch(bf, &sh, x, sc, -1.0, &back);
    if (st == DS_OK)
        st = continue_branch(bf, &sh, x, sc, 1.0, &fwd);
    ptbuf all = {0};
    for (size_t k = back.n; k-- > 0 && st == DS_OK;)
        st = buf_push(&all, back.pts[k].omega, back.pts[k].a, back.pts[k].mu);
    if (st == DS_OK)
        st = buf_push(&all, x[2], x[0], x[1]);
    for (size_t k = 0; k < fwd.n && st == DS_OK; k++)
        st = buf_push(&all, fwd.pts[k].omega, fwd.pts[k].a, fwd.pts[k].mu);
    free(back.pts);
    free(fwd.pts);
    if (st == DS_OK)
        st = add_curve(bf, DS_CURVE_HOPF_EXACT, n, &all);
    free(all.pts);
    if (st != DS_OK || bf->ncurves == first)
        return st;
    ds_curve *ex = &bf->curves[bf->ncurves - 1];
    ex->max_deviation = 0.0;
    for (size_t k = 0; k < ex->count; k++) {
        double dmin =
            approx_distance(bf->p.sigma, n, ex->pts[k].omega, ex->pts[k].a, ex->pts[k].mu);
        if (dmin > ex->max_deviation)
            ex->max_deviation = dmin;
        if (dmin > bf->p.part_tol && !(ex->pts[k].mu <= ex->part.mu))
            ex->part = ex->pts[k];
    }
    return DS_OK;
}

static ds_status exact_hopf(ds_bifurcation *bf, int n) {
    /* Every approximate piece seeds a continuation (pieces of one exact curve are skipped);
     * the approximate curves were all added before any exact one, so indices stay valid. */
    size_t napprox = bf->ncurves, seeded = 0;
    ds_status st = DS_OK;
    for (size_t i = 0; i < napprox && st == DS_OK; i++) {
        if (bf->curves[i].kind != DS_CURVE_HOPF || bf->curves[i].n != n)
            continue;
        seeded++;
        ds_curve copy = bf->curves[i]; /* the array may move while curves are added */
        st = exact_piece(bf, n, &copy);
    }
    if (st == DS_OK && !seeded)
        st = exact_piece(bf, n, NULL);
    return st;
}

/* ---------------------------------------------------------------- exact Hopf of a shift family
 *
 * With L(i w) = exp(-i w mu) C(w), C the transform of the law centred on its mean, D(i w) = 0
 * reads a L = a - w^2 - i w. Its modulus gives a^2 (1 - q) - 2 a w^2 + w^2 (1 + w^2) = 0 with
 * q = |C|^2, i.e. Eq. (hopf)'s a = w (w -+ sqrt(q (1 + w^2) - 1)) / (1 - q) (the minus branch
 * rationalised as there); its phase gives mu = (atan2(w, a - w^2) + Phi(w) + 2 pi n) / w, Phi the
 * phase of C unwrapped along w from Phi(0) = 0. Both hold exactly; every a >= (1 + w^2) / 2, so
 * w <= sqrt(2 a_max - 1) bounds the box. */

typedef struct {
    double w, q, phi;
} law_sample;

/* a on branch br at w with q; NaN where the square root is imaginary. */
static double law_hopf_a(double w, double q, int br) {
    double w2 = w * w, disc = q * (1.0 + w2) - 1.0;
    if (disc < 0.0)
        return NAN;
    double r = sqrt(disc);
    if (br < 0)
        return w * (1.0 + w2) / (w + r);
    return q < 1.0 ? w * (w + r) / (1.0 - q) : NAN;
}

/* |C(w)|^2 and arg C(w) in (-pi, pi]. */
static int law_centred(const ds_delay_dist *d, double mean, double w, double *q, double *arg) {
    double _Complex l;
    if (ds_delay_dist_laplace_eval(d, DS_LAPLACE_EXACT, I * w, &l, NULL) != DS_OK)
        return -1;
    double _Complex c = cexp(I * w * mean) * l;
    *q = fmin(creal(c) * creal(c) + cimag(c) * cimag(c), 1.0);
    *arg = carg(c);
    return isfinite(*q) ? 0 : -1;
}

/* The sample at w continued from prev (its phase unwrapped from prev's). */
static int law_at(const ds_delay_dist *d, double mean, double w, const law_sample *prev,
                  law_sample *out) {
    double arg;
    if (law_centred(d, mean, w, &out->q, &arg))
        return -1;
    out->w = w;
    double step = remainder(arg - prev->phi, 2.0 * DS_PI);
    out->phi = prev->phi + step;
    return 0;
}

/* The point of member n on branch br at sample x into the curve buffer (split at the box). */
static ds_status law_point(ds_bifurcation *bf, int n, int br, const law_sample *x, ptbuf *b) {
    double a = law_hopf_a(x->w, x->q, br);
    if (isnan(a))
        return DS_OK;
    double mu = (atan2(x->w, a - x->w * x->w) + x->phi + 2.0 * DS_PI * n) / x->w;
    return sample(bf, DS_CURVE_HOPF_EXACT, n, b, x->w, a, mu);
}

/* The fold between a sample inside (disc >= 0) and one outside, by bisection. */
static law_sample law_fold(const ds_delay_dist *d, double mean, law_sample in, law_sample out) {
    for (int it = 0; it < 60; it++) {
        law_sample m;
        if (law_at(d, mean, 0.5 * (in.w + out.w), &in, &m))
            break;
        if (m.q * (1.0 + m.w * m.w) - 1.0 >= 0.0)
            in = m;
        else
            out = m;
    }
    return in;
}

/* One run xs[0..m-1] of samples with real branches: member n's minus branch up, plus branch
 * back down (the two meet at a fold), one curve. */
static ds_status law_run(ds_bifurcation *bf, const law_sample *xs, size_t m, int n) {
    ptbuf b = {0};
    ds_status st = DS_OK;
    for (size_t k = 0; k < m && st == DS_OK; k++)
        st = law_point(bf, n, -1, &xs[k], &b);
    for (size_t k = m; k-- > 0 && st == DS_OK;)
        st = law_point(bf, n, 1, &xs[k], &b);
    if (st == DS_OK)
        st = add_curve(bf, DS_CURVE_HOPF_EXACT, n, &b);
    free(b.pts);
    return st;
}

/* The lowest member that reaches mu >= mu_lo at any sample. */
static int law_lowest_member(const ds_bifurcation *bf, const law_sample *xs, size_t m) {
    double lowest = 0.0;
    for (size_t k = 0; k < m; k++)
        for (int br = -1; br <= 1; br += 2) {
            double a = law_hopf_a(xs[k].w, xs[k].q, br);
            if (isnan(a))
                continue;
            double th = atan2(xs[k].w, a - xs[k].w * xs[k].w) + xs[k].phi;
            lowest = fmin(lowest, ceil((xs[k].w * bf->mu_lo - th) / (2.0 * DS_PI)));
        }
    return (int)fmax(lowest, -1000.0);
}

/* Samples of w on (0, sqrt(2 a_max - 1)] (each a run's ends refined to its folds), and every
 * member n <= n_max of every run. */
static ds_status law_hopf(ds_bifurcation *bf) {
    const ds_delay_dist *d = &bf->p.delay;
    double mean = ds_delay_dist_mean(d), wcap = sqrt(fmax(2.0 * bf->p.a_max - 1.0, 0.0)) * 1.0001;
    size_t K = 4 * bf->p.points;
    law_sample *xs = malloc((K + 2) * sizeof *xs), prev = {0.0, 1.0, 0.0};
    ds_status st = xs ? DS_OK : DS_ERR_NOMEM;
    size_t m = 0;
    for (size_t k = 1; k <= K && st == DS_OK && wcap > 0.0; k++) {
        law_sample x;
        if (law_at(d, mean, wcap * (double)k / (double)K, &prev, &x))
            break; /* the transform failed: the curves end here */
        int inside = x.q * (1.0 + x.w * x.w) - 1.0 >= 0.0;
        if (inside && m == 0 && k > 1 && !(prev.q * (1.0 + prev.w * prev.w) - 1.0 >= 0.0))
            xs[m++] = law_fold(d, mean, x, prev);
        if (inside)
            xs[m++] = x;
        if ((!inside || k == K) && m > 0) {
            if (!inside) {
                law_sample f = law_fold(d, mean, xs[m - 1], x);
                xs[m++] = f;
            }
            for (int n = law_lowest_member(bf, xs, m); n <= bf->p.n_max && st == DS_OK; n++)
                st = law_run(bf, xs, m, n);
            m = 0;
        }
        prev = x;
    }
    free(xs);
    return st;
}

/* The deviation of every exact curve from the approximate one of the same n (the two-cumulant
 * formula with sigma the law's standard deviation), and its parting point, as exact_piece. */
static void law_deviation(ds_bifurcation *bf) {
    for (size_t i = 0; i < bf->ncurves; i++) {
        ds_curve *ex = &bf->curves[i];
        if (ex->kind != DS_CURVE_HOPF_EXACT)
            continue;
        ex->max_deviation = 0.0;
        for (size_t k = 0; k < ex->count; k++) {
            double dmin =
                approx_distance(bf->p.sigma, ex->n, ex->pts[k].omega, ex->pts[k].a, ex->pts[k].mu);
            if (dmin > ex->max_deviation)
                ex->max_deviation = dmin;
            if (dmin > bf->p.part_tol && !(ex->pts[k].mu <= ex->part.mu))
                ex->part = ex->pts[k];
        }
    }
}

/* ---------------------------------------------------------------- the object */

ds_bifurcation_params ds_bifurcation_params_default(void) {
    ds_bifurcation_params p = {.sigma = 0.0,
                               .lower = 0.0,
                               .upper = INFINITY,
                               .delay = ds_delay_dist_default(),
                               .n_max = 3,
                               .a_max = 0.0,
                               .mu_max = 8.0,
                               .points = 600,
                               .part_tol = 1e-3,
                               .exact = 1};
    return p;
}

ds_status ds_bifurcation_create(const ds_bifurcation_params *p, ds_bifurcation **out) {
    ds_status st = DS_OK;
    ds_bifurcation *bf = NULL;
    if (!p || !out || !isfinite(p->sigma) || p->sigma < 0.0 || !isfinite(p->lower) ||
        p->lower < 0.0 || isnan(p->upper) || p->upper <= p->lower || p->n_max < 0 ||
        p->n_max > 1000 || !(p->a_max >= 0.0) || !isfinite(p->a_max) || !(p->mu_max > 0.0) ||
        !isfinite(p->mu_max) || p->points < 2 || p->points > 1000000 || !(p->part_tol > 0.0)) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    bf = calloc(1, sizeof *bf);
    if (!bf) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    bf->p = *p;
    /* The fixed delay's plane is the Gaussian's at sigma = 0 on [0, inf) (mu the delay). */
    if (p->delay.kind == DS_DELAY_FIXED) {
        bf->p.sigma = 0.0;
        bf->p.lower = 0.0;
        bf->p.upper = INFINITY;
    } else if (p->delay.kind != DS_DELAY_TRUNC_GAUSS) {
        if (p->delay.kind == DS_DELAY_MATRIX || ds_delay_dist_check(&p->delay) != DS_OK) {
            st = DS_ERR_INVALID;
            goto cleanup;
        }
        if (p->delay.kind == DS_DELAY_EMPIRICAL) {
            /* nsamples >= 2: ds_delay_dist_check; the curves outlive the caller's array. */
            if (!(bf->samples = malloc(p->delay.nsamples * sizeof *bf->samples))) {
                st = DS_ERR_NOMEM;
                goto cleanup;
            }
            memcpy(bf->samples, p->delay.samples, p->delay.nsamples * sizeof *bf->samples);
            bf->p.delay.samples = bf->samples;
        }
        bf->shifted = 1;
        bf->var = ds_delay_dist_variance(&p->delay);
        bf->mu_lo = fmax(ds__plane_min_mean(&p->delay), 0.0);
        bf->p.sigma = sqrt(bf->var);
    }
    if (bf->p.a_max == 0.0) {
        ds_zfh z;
        if (bf->p.sigma == 0.0)
            bf->p.a_max = 5.0;
        else if (ds_zfh_approx(bf->p.sigma, &z) == DS_OK)
            bf->p.a_max = 1.15 * z.a[1];
        else
            bf->p.a_max = 10.0;
    }
    st = moment_curves(bf);
    for (int n = 0; n <= p->n_max && st == DS_OK; n++)
        st = approx_hopf(bf, n);
    if (bf->shifted && p->exact && st == DS_OK) {
        st = law_hopf(bf);
        if (st == DS_OK)
            law_deviation(bf);
    }
    for (int n = 0; n <= p->n_max && st == DS_OK && p->exact && !bf->shifted; n++)
        st = exact_hopf(bf, n);
cleanup:
    if (st != DS_OK) {
        ds_bifurcation_free(bf);
        bf = NULL;
    }
    if (out)
        *out = bf;
    return st;
}

void ds_bifurcation_free(ds_bifurcation *b) {
    if (!b)
        return;
    for (size_t i = 0; i < b->ncurves; i++)
        free(b->curves[i].pts);
    free(b->curves);
    free(b->samples);
    free(b);
}

size_t ds_bifurcation_curve_count(const ds_bifurcation *b) {
    return b ? b->ncurves : 0;
}

const ds_curve *ds_bifurcation_curve(const ds_bifurcation *b, size_t i) {
    return b && i < b->ncurves ? &b->curves[i] : NULL;
}

void ds_bifurcation_box(const ds_bifurcation *b, double *a_max, double *mu_max) {
    *a_max = b->p.a_max;
    *mu_max = b->p.mu_max;
}

void ds_bifurcation_get_params(const ds_bifurcation *b, ds_bifurcation_params *out) {
    *out = b->p;
}

ds_status ds_bifurcation_zfh(const ds_bifurcation *b, ds_zfh *out) {
    if (!b || !out)
        return DS_ERR_INVALID;
    if (b->shifted)
        return ds_zfh_law(&b->p.delay, out);
    return ds_zfh_exact(b->p.sigma, b->p.lower, b->p.upper, out);
}

/* Linear interpolation between neighbouring samples: the error is that of the curve's sampling
 * (ds_bifurcation_params.points), an eighth of the squared spacing times the curvature. */
ds_status ds_bifurcation_crossings(const ds_bifurcation *b, size_t curve, double mu,
                                   ds_curve_point *out, size_t max, size_t *count) {
    const ds_curve *c = ds_bifurcation_curve(b, curve);
    if (!c || !count || !isfinite(mu) || (max && !out))
        return DS_ERR_INVALID;
    *count = 0;
    for (size_t q = 1; q < c->count; q++) {
        const ds_curve_point *p0 = &c->pts[q - 1], *p1 = &c->pts[q];
        double d0 = p0->mu - mu, d1 = p1->mu - mu;
        if (!(d0 <= 0.0 ? d1 > 0.0 : d1 <= 0.0))
            continue; /* no sign change (or a NaN) */
        double t = d0 / (d0 - d1);
        if (*count < max)
            out[*count] = (ds_curve_point){.omega = p0->omega + t * (p1->omega - p0->omega),
                                           .a = p0->a + t * (p1->a - p0->a),
                                           .mu = mu};
        (*count)++;
    }
    return DS_OK;
}
