/*
 * test_hopf.c - ZFH points, the Hopf family of Eq. (hopf) against its sigma = 0 closed form, and
 * D(i omega) = 0 on every point of every computed Hopf curve, approximate and exact (hopf.c).
 */
#include "analysis.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>

#define PI 3.14159265358979323846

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
    return tu_finish();
}
