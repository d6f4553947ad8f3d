/*
 * test_hopf.c - ZFH points, the Hopf family of Eq. (hopf) against its sigma = 0 closed form, and
 * D(i omega) = 0 on every point of every computed Hopf curve, approximate and exact (hopf.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---------------------------------------------------------------- laws other than the Gaussian
 *
 * The oracle: for a law whose transform on the imaginary axis is L(i w) = rho(w) e^{-i psi} with
 * psi = w mu + psi0(w) (rho real, possibly negative; the mean mu moves the law), D(i w) = 0 is
 * Re: a (1 - rho cos psi) = w^2, Im: a rho sin psi = w; eliminating a,
 * F(psi) = rho (w sin psi + cos psi) - 1 = 0, a sinusoid in psi whose top lies at
 * psi_top = pi/2 - atan2(1, w) (+ pi for rho < 0). Each half period around the top holds one root
 * (one branch), found here by bisection, then a = w / (rho sin psi). */
typedef struct {
    double rho, psi0; /* at the w of the point */
} law_iw;

/* The uniform law of half-width h: L(i w) = e^{-i w mu} sin(w h) / (w h). */
static law_iw uniform_iw(double w, double h) {
    law_iw r = {sin(w * h) / (w * h), 0.0};
    return r;
}

/* shift + Gamma(k, c) moved to mean mu: L(i w) = e^{-i w (mu - k c)} (1 + i w c)^{-k}. */
static law_iw gamma_iw(double w, double k, double c) {
    law_iw r = {pow(1.0 + w * w * c * c, -0.5 * k), k * atan(w * c) - w * k * c};
    return r;
}

static double hopf_F(double rho, double w, double psi) {
    return rho * (w * sin(psi) + cos(psi)) - 1.0;
}

/* The root of F in the half period from psi_top toward psi_top + dir * pi, bisected. */
static double hopf_root(double rho, double w, double dir) {
    double top = PI / 2 - atan2(1.0, w) + (rho < 0 ? PI : 0), x0 = top, x1 = top + dir * PI;
    for (int it = 0; it < 200; it++) {
        double xm = 0.5 * (x0 + x1);
        if (hopf_F(rho, w, xm) > 0)
            x0 = xm;
        else
            x1 = xm;
    }
    return 0.5 * (x0 + x1);
}

/* The oracle's (a, mu) nearest the computed point (both branches, psi moved by 2 pi k to the
 * point's): relative distance over its tolerance, or inf where F has no root (the top below 0).
 * The tolerance: 1e-10 for roundings of terms of size a and w mu, and near the fold, where the
 * two roots merge, an error in F of 1e-16 moves a root by 1e-16 / F' ~ 1e-16 / sqrt(2 F_top)
 * (relative to the unit curvature of the sinusoid): 1e-14 / sqrt(F_top) with a margin; an
 * error in psi is one of 1 / (w mu) relative in mu (large at small w). */
static double hopf_oracle_distance(law_iw L, double w, double a, double mu) {
    double top = PI / 2 - atan2(1.0, w) + (L.rho < 0 ? PI : 0), best = INFINITY;
    double ftop = hopf_F(L.rho, w, top);
    if (ftop < 0)
        return best;
    for (int dir = -1; dir <= 1; dir += 2) {
        double psi = hopf_root(L.rho, w, dir), target = w * mu + L.psi0;
        psi += 2 * PI * round((target - psi) / (2 * PI));
        double ao = w / (L.rho * sin(psi)), mo = (psi - L.psi0) / w;
        best = fmin(best, fabs(ao - a) / a + fabs(mo - mu) / mu);
    }
    return best / ((1e-10 + 1e-14 / sqrt(fmax(ftop, 1e-300))) * fmax(1.0, 1.0 / (w * mu)));
}

/* Every exact Hopf point of the law's plane against the oracle; *checked counts them, and the
 * members n seen (bit n of *members, n < 31). Worst distance over its tolerance. */
static double law_hopf_worst(const ds_delay_dist *d, law_iw (*iw)(double, const double *),
                             const double *par, size_t *checked, unsigned *members) {
    ds_bifurcation_params p = ds_bifurcation_params_default();
    p.delay = *d;
    ds_bifurcation *b = NULL;
    double worst = 0;
    *checked = 0;
    *members = 0;
    if (ds_bifurcation_create(&p, &b) != DS_OK)
        return INFINITY;
    for (size_t k = 0; k < ds_bifurcation_curve_count(b); k++) {
        const ds_curve *c = ds_bifurcation_curve(b, k);
        if (c->kind != DS_CURVE_HOPF_EXACT)
            continue;
        if (c->n >= 0 && c->n < 31)
            *members |= 1u << c->n;
        for (size_t q = 0; q < c->count; q++) {
            const ds_curve_point *pt = &c->pts[q];
            worst = fmax(worst, hopf_oracle_distance(iw(pt->omega, par), pt->omega, pt->a, pt->mu));
            (*checked)++;
        }
    }
    ds_bifurcation_free(b);
    return worst;
}

static law_iw uniform_iw_p(double w, const double *par) {
    return uniform_iw(w, par[0]);
}
static law_iw gamma_iw_p(double w, const double *par) {
    return gamma_iw(w, par[0], par[1]);
}

/* Uniform and gamma: every exact Hopf point, the ZFH points, the moment curves. */
static void other_laws(void) {
    char name[200];
    ds_delay_dist u = ds_delay_dist_default(), g = ds_delay_dist_default();
    u.kind = DS_DELAY_UNIFORM;
    u.lo = 1.5;
    u.hi = 2.5;
    g.kind = DS_DELAY_GAMMA;
    g.shape = 4;
    g.scale = 0.25;
    g.shift = 0.5;
    const double hu[] = {0.5}, pg[] = {4, 0.25};
    size_t nu, ng;
    unsigned mu_u, mu_g;
    /* D(i w) = 0 solved to rounding on both sides (hopf_oracle_distance's tolerance). */
    double wu = law_hopf_worst(&u, uniform_iw_p, hu, &nu, &mu_u);
    double wg = law_hopf_worst(&g, gamma_iw_p, pg, &ng, &mu_g);
    snprintf(name, sizeof name,
             "uniform [1.5, 2.5] moved: %zu exact Hopf points equal the test's bisection of the "
             "two real Hopf equations at their omega",
             nu);
    tu_check(nu > 1000 && (mu_u & 15u) == 15u && wu <= 1, name,
             "worst %.3g of the tolerance, members %#x", wu, mu_u);
    snprintf(name, sizeof name,
             "gamma(4, 0.25) + 0.5 moved: %zu exact Hopf points equal the test's bisection", ng);
    tu_check(ng > 1000 && (mu_g & 15u) == 15u && wg <= 1, name,
             "worst %.3g of the tolerance, members %#x", wg, mu_g);

    /* ZFH points of the shift family: a E = 1, a (E^2 + Var) = 2 with Var = 1/12 (uniform of
     * width 1): E = 1 +- sqrt(11/12); the smaller mean 0.043 would need delays < 0 (the
     * family's smallest mean is 0.5), so one point. */
    ds_zfh z;
    ds_status st = ds_zfh_law(&u, &z);
    double e = 1 + sqrt(11.0 / 12.0);
    tu_check(st == DS_OK && z.count == 1 && fabs(z.mu[0] - e) <= 1e-15 * e &&
                 fabs(z.a[0] * z.mu[0] - 1) <= 1e-15,
             "uniform: the one admissible ZFH point of its shift family", "st %d count %d mu %.17g",
             st, z.count, z.mu[0]);
    /* Moment curves: a mu = 1 and a (mu^2 + 1/12) = 2, all at mu >= 0.5. */
    ds_bifurcation_params p = ds_bifurcation_params_default();
    p.delay = u;
    ds_bifurcation *b = NULL;
    st = ds_bifurcation_create(&p, &b);
    double worst = 0, lowest = INFINITY;
    size_t seen = 0;
    for (size_t k = 0; st == DS_OK && k < ds_bifurcation_curve_count(b); k++) {
        const ds_curve *c = ds_bifurcation_curve(b, k);
        for (size_t q = 0; q < c->count; q++) {
            const ds_curve_point *pt = &c->pts[q];
            lowest = fmin(lowest, pt->mu);
            if (c->kind == DS_CURVE_PITCHFORK)
                worst = fmax(worst, fabs(pt->a * pt->mu - 1));
            else if (c->kind == DS_CURVE_GLOBAL)
                worst = fmax(worst, fabs(pt->a * (pt->mu * pt->mu + 1.0 / 12) - 2));
            else
                continue;
            seen++;
        }
    }
    ds_bifurcation_params got;
    if (b)
        ds_bifurcation_get_params(b, &got);
    tu_check(st == DS_OK && seen > 500 && worst <= 1e-14 && lowest >= 0.5 &&
                 fabs(got.sigma - sqrt(1.0 / 12)) <= 1e-15,
             "uniform: pitchfork a E = 1 and global a E[tau^2] = 2 in its plane, nothing below "
             "the smallest mean 0.5, sigma resolved to the standard deviation",
             "st %d seen %zu worst %.3g lowest %g", st, seen, worst, lowest);
    ds_bifurcation_free(b);

    /* The fixed delay's plane is the Gaussian's at sigma = 0: the same curves, bit for bit. */
    ds_bifurcation_params pf = ds_bifurcation_params_default(), pz = pf;
    pf.delay.kind = DS_DELAY_FIXED;
    pf.delay.mu = 7; /* not read: mu is the plane's coordinate */
    ds_bifurcation *bf = NULL, *bz = NULL;
    int same = ds_bifurcation_create(&pf, &bf) == DS_OK &&
               ds_bifurcation_create(&pz, &bz) == DS_OK &&
               ds_bifurcation_curve_count(bf) == ds_bifurcation_curve_count(bz);
    for (size_t k = 0; same && k < ds_bifurcation_curve_count(bf); k++) {
        const ds_curve *c1 = ds_bifurcation_curve(bf, k), *c2 = ds_bifurcation_curve(bz, k);
        same = c1->kind == c2->kind && c1->count == c2->count &&
               memcmp(c1->pts, c2->pts, c1->count * sizeof *c1->pts) == 0;
    }
    tu_check(same, "fixed delay: the curves of the Gaussian plane at sigma = 0", "differ");
    ds_bifurcation_free(bf);
    ds_bifurcation_free(bz);

    /* Invalid laws are refused before any work. */
    ds_delay_dist bad = u;
    bad.hi = 1.0; /* hi < lo */
    p.delay = bad;
    b = (ds_bifurcation *)&p;
    tu_check(ds_bifurcation_create(&p, &b) == DS_ERR_INVALID && b == NULL &&
                 ds_zfh_law(&bad, &z) == DS_ERR_INVALID,
             "an invalid uniform law is refused", "accepted");
}

/* ds_bifurcation_crossings at the line mu = 2 of the plane sigma = 0.3 (Fig. 2d's cut): the
 * pitchfork and global crossings against their closed forms a = 1 / E[tau], a = 2 / E[tau^2]
 * (moments of the truncated Gaussian), the Hopf crossings by D(i omega) = 0. The tolerance is the
 * chord error of linear interpolation between the two samples around the crossing, h^2 / 8 times
 * the curvature, taken as h^2 with h the segment's largest coordinate step (curvatures below 8
 * in these units, as the curves' samples show). */
static void crossings(void) {
    ds_bifurcation_params p = ds_bifurcation_params_default();
    p.sigma = 0.3;
    ds_bifurcation *b = NULL;
    ds_status st = ds_bifurcation_create(&p, &b);
    ds_delay_dist d = ds__gauss(2.0, 0.3, 0.0, INFINITY);
    size_t kinds[6] = {0}, bad = 0;
    double worst = 0.0;
    for (size_t i = 0; st == DS_OK && i < ds_bifurcation_curve_count(b); i++) {
        const ds_curve *c = ds_bifurcation_curve(b, i);
        ds_curve_point x[8];
        size_t n = 0, n0 = 0;
        st = ds_bifurcation_crossings(b, i, 2.0, x, 8, &n);
        if (st == DS_OK)
            st = ds_bifurcation_crossings(b, i, 2.0, NULL, 0, &n0);
        bad += n0 != n;
        for (size_t k = 0; k < n && k < 8; k++) {
            double h = 0.0; /* the step of the samples around the crossing */
            for (size_t q = 1; q < c->count; q++)
                if ((c->pts[q - 1].mu - 2.0) * (c->pts[q].mu - 2.0) <= 0.0)
                    h = fmax(h, fmax(fabs(c->pts[q].a - c->pts[q - 1].a),
                                     fmax(fabs(c->pts[q].mu - c->pts[q - 1].mu),
                                          fabs(c->pts[q].omega - c->pts[q - 1].omega))));
            double err;
            if (c->kind == DS_CURVE_PITCHFORK)
                err = fabs(x[k].a - 1.0 / ds_delay_dist_mean(&d));
            else if (c->kind == DS_CURVE_GLOBAL)
                err = fabs(x[k].a - 2.0 / ds__moment2(&d));
            else if (c->kind == DS_CURVE_HOPF_EXACT) {
                double _Complex D;
                ds_char_eq_eval(&d, DS_LAPLACE_EXACT, x[k].a, I * x[k].omega, &D, NULL);
                err = cabs(D) / (1.0 + x[k].a);
            } else
                continue;
            kinds[c->kind]++;
            worst = fmax(worst, err / (h * h + 1e-14));
            bad += x[k].mu != 2.0;
        }
    }
    tu_check(st == DS_OK && bad == 0 && kinds[DS_CURVE_PITCHFORK] == 1 &&
                 kinds[DS_CURVE_GLOBAL] == 1 && kinds[DS_CURVE_HOPF_EXACT] >= 1 && worst <= 1.0,
             "crossings of mu = 2 at sigma = 0.3: pitchfork, global, Hopf on their closed forms",
             "st %d bad %zu counts %zu %zu %zu worst %.3g of the chord bound", st, bad,
             kinds[DS_CURVE_PITCHFORK], kinds[DS_CURVE_GLOBAL], kinds[DS_CURVE_HOPF_EXACT], worst);
    size_t n = 0;
    ds_curve_point x;
    tu_check(ds_bifurcation_crossings(b, 9999, 2.0, &x, 1, &n) == DS_ERR_INVALID &&
                 ds_bifurcation_crossings(b, 0, NAN, &x, 1, &n) == DS_ERR_INVALID &&
                 ds_bifurcation_crossings(b, 0, 2.0, NULL, 1, &n) == DS_ERR_INVALID &&
                 ds_bifurcation_crossings(NULL, 0, 2.0, &x, 1, &n) == DS_ERR_INVALID,
             "crossings: bad arguments refused", "accepted");
    ds_bifurcation_free(b);
}

/* A list of cases, each a few lines against its oracle, in the order the header documents them:
 * long as a whole, not split because each case reads alone. */
int main(void) {
    char name[160];
    const double sig[] = {0.0, 0.2, 0.4, 0.6};
    for (size_t i = 0; i < 4; i++) {
        double s = sig[i];
        ds_zfh z;
        ds_status st = ds_zfh_approx(s, &z);
        /* The paper's formula, evaluated directly; the defining conditions a mu = 1 and
         * a (mu^2 + sigma^2) = 2 are an independent check. Both are a few roundings: 1e-14. */
        int ok = st == DS_OK;
        if (s == 0.0)
            ok &= z.count == 1 && z.a[0] == 0.5 && z.mu[0] == 2.0;
        else {
            double ap = (1 + sqrt(1 - s * s)) / (s * s), am = (1 - sqrt(1 - s * s)) / (s * s);
            ok &=
                z.count == 2 && fabs(z.a[0] - am) <= 1e-12 * am && fabs(z.a[1] - ap) <= 1e-14 * ap;
            for (int k = 0; k < 2; k++)
                ok &= fabs(z.a[k] * z.mu[k] - 1) <= 1e-14 &&
                      fabs(z.a[k] * (z.mu[k] * z.mu[k] + s * s) - 2) <= 1e-13;
        }
        snprintf(name, sizeof name, "approximate ZFH points at sigma = %g", s);
        tu_check(ok, name, "st %d count %d a %.17g %.17g", st, z.count, z.a[0], z.a[1]);
        /* Exact points: a E[tau] = 1 and a E[tau^2] = 2 to the bisection's precision. */
        ds_zfh e;
        st = ds_zfh_exact(s, 0.0, INFINITY, &e);
        ok = st == DS_OK && e.count >= 1;
        for (int k = 0; k < e.count; k++) {
            ds_delay_dist d = ds__gauss(e.mu[k], s, 0.0, INFINITY);
            if (s == 0.0)
                d.kind = DS_DELAY_FIXED;
            ok &= fabs(e.a[k] * ds_delay_dist_mean(&d) - 1) <= 1e-12 &&
                  fabs(e.a[k] * ds__moment2(&d) - 2) <= 1e-9;
        }
        /* Near mu = 2 truncation at 0 is 2/sigma standard deviations away: the exact ZFH- equals
         * the approximate one to the missing mass Phi(-2/sigma) (<= 1e-3 at sigma = 0.6). */
        ok &= fabs(e.a[0] - z.a[0]) <= 2e-3 * z.a[0];
        snprintf(name, sizeof name, "exact ZFH points at sigma = %g (%d found)", s, e.count);
        tu_check(ok, name, "st %d a %.17g mu %.17g", st, e.a[0], e.mu[0]);
    }
    ds_zfh z;
    tu_check(ds_zfh_approx(1.0, &z) == DS_ERR_NOT_FOUND && z.count == 0 &&
                 ds_zfh_approx(1.5, &z) == DS_ERR_NOT_FOUND &&
                 ds_zfh_approx(-0.1, &z) == DS_ERR_INVALID &&
                 ds_zfh_approx(NAN, &z) == DS_ERR_INVALID,
             "no approximate ZFH for sigma >= 1; sigma < 0 invalid", "wrong status");

    /* sigma = 0: |a - w^2 - i w| = a gives a = (1 + w^2)/2, and arg(a - w^2 + i w) =
     * arg(1 - w^2 + 2 i w) = 2 arctan w, so mu_n = 2 (arctan w + n pi) / w. */
    {
        int ok = 1;
        double worst = 0;
        for (int n = 0; n <= 3; n++)
            for (double w = 0.05; w < 6; w *= 1.7) {
                double a, mu;
                ok &= ds_hopf_approx_point(0.0, w, -1, n, &a, &mu) == DS_OK;
                double ea = (1 + w * w) / 2, em = 2 * (atan(w) + n * PI) / w;
                worst = fmax(worst, fabs(a - ea) / ea + fabs(mu - em) / em);
                /* The exact equation at sigma = 0 is the same: Newton must stay there. */
                double xa = 1.02 * ea, xm = 0.995 * em;
                ok &= ds_hopf_exact_point(0.0, 0.0, INFINITY, w, &xa, &xm) == DS_OK;
                worst = fmax(worst, fabs(xa - ea) / ea + fabs(xm - em) / em);
            }
        tu_check(ok && worst <= 1e-13, "sigma = 0 Hopf family vs closed form", "worst %.3g", worst);
        double a, mu;
        tu_check(ds_hopf_approx_point(0.0, 1.0, 1, 0, &a, &mu) == DS_ERR_NOT_FOUND &&
                     ds_hopf_approx_point(0.6, 3.0, -1, 0, &a, &mu) == DS_ERR_NOT_FOUND,
                 "Hopf formula outside its domain", "found a point");
    }
    for (size_t i = 1; i < 4; i++) {
        double w = ds_hopf_omega_max(sig[i]);
        snprintf(name, sizeof name, "omega_max at sigma = %g solves log(1+w^2) = sigma^2 w^2",
                 sig[i]);
        tu_check(fabs(log1p(w * w) - sig[i] * sig[i] * w * w) <= 1e-13 * w * w, name, "w = %g", w);
    }

    /* D(i omega) = 0 at every computed point. Approximate curves: closed form, a few roundings of
     * terms of size a + omega + omega^2: 1e-12 of that. Exact curves: the corrector stops at
     * |D| < 1e-11 of the same scale. */
    for (size_t i = 0; i < 4; i++) {
        ds_bifurcation_params p = ds_bifurcation_params_default();
        p.sigma = sig[i];
        ds_bifurcation *b = NULL;
        ds_status st = ds_bifurcation_create(&p, &b);
        double worst_ap = 0, worst_ex = 0;
        size_t nap = 0, nex = 0;
        for (size_t k = 0; st == DS_OK && k < ds_bifurcation_curve_count(b); k++) {
            const ds_curve *c = ds_bifurcation_curve(b, k);
            if (c->kind != DS_CURVE_HOPF && c->kind != DS_CURVE_HOPF_EXACT)
                continue;
            for (size_t q = 0; q < c->count; q++) {
                const ds_curve_point *pt = &c->pts[q];
                ds_delay_dist d = ds__gauss(pt->mu, sig[i], 0.0, INFINITY);
                if (sig[i] == 0)
                    d.kind = DS_DELAY_FIXED;
                double _Complex D;
                int ex = c->kind == DS_CURVE_HOPF_EXACT;
                ds_char_eq_eval(&d, ex ? DS_LAPLACE_EXACT : DS_LAPLACE_APPROX, pt->a, I * pt->omega,
                                &D, NULL);
                double r = cabs(D) / (1 + pt->a + pt->omega + pt->omega * pt->omega);
                if (ex) {
                    worst_ex = fmax(worst_ex, r);
                    nex++;
                } else {
                    worst_ap = fmax(worst_ap, r);
                    nap++;
                }
            }
        }
        snprintf(name, sizeof name, "D(i omega) = 0 on %zu approximate Hopf points, sigma = %g",
                 nap, sig[i]);
        tu_check(st == DS_OK && nap > 100 && worst_ap <= 1e-12, name, "worst %.3g", worst_ap);
        snprintf(name, sizeof name, "D(i omega) = 0 on %zu exact Hopf points, sigma = %g", nex,
                 sig[i]);
        tu_check(st == DS_OK && nex > 100 && worst_ex <= 1e-11, name, "worst %.3g", worst_ex);
        ds_bifurcation_free(b);
    }
    ds_bifurcation_free(NULL);
    ds_bifurcation_params bad = ds_bifurcation_params_default();
    bad.sigma = -1;
    ds_bifurcation *b = (ds_bifurcation *)&bad;
    tu_check(ds_bifurcation_create(&bad, &b) == DS_ERR_INVALID && b == NULL, "sigma < 0 rejected",
             "accepted");
    other_laws();
    crossings();
    return tu_finish();
}
