/*
 * test_meanfield.c - the mean-field integrator (meanfield.c) against the closed-form translating
 * and rotating states, and the growth rate of small perturbations against the rightmost root.
 */
#include "analysis.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>

static ds_meanfield *run(double a, double mu, double sigma, double dt, double t_end,
                         const double v0[2], double swirl) {
    ds_meanfield_params p = ds_meanfield_params_default();
    p.a = a;
    p.delay.mu = mu;
    p.delay.sigma = sigma;
    p.dt = dt;
    p.v0[0] = v0[0];
    p.v0[1] = v0[1];
    p.swirl = swirl;
    ds_meanfield *m = NULL;
    if (ds_meanfield_create(&p, t_end, &m) != DS_OK)
        return NULL;
    ds_stop_reason why;
    ds_meanfield_integrate(m, &why);
    return m;
}

/* max |V| over [t - len, t]. */
static double envelope(const ds_meanfield *m, double t, double len) {
    const double *V;
    size_t n = ds_meanfield_samples(m, NULL, &V);
    double dt = ds_meanfield_dt(m), best = 0;
    for (size_t k = (size_t)((t - len) / dt); k <= (size_t)(t / dt) && k < n; k++)
        best = fmax(best, hypot(V[2 * k], V[2 * k + 1]));
    return best;
}

int main(void) {
    char name[160];
    /* Rotating state: Heun with linear history interpolation is second order, so the error is
     * C dt^2 with C of the size of the solution's third derivative (W^3 r ~ 5): at dt = 0.01,
     * 5e-4 relative; halving dt must reduce it. */
    {
        const double v0[2] = {0.1, 0};
        double e[2];
        int ok = 1;
        for (int h = 0; h < 2; h++) {
            ds_meanfield *m = run(2, 2, 0.2, h ? 0.005 : 0.01, 300, v0, 0.01);
            ds_meanfield_summary s;
            ds_meanfield_summarize(m, &s);
            ds_delay_dist d = ds__gauss(2, 0.2, 0, INFINITY);
            double W[4], r[4];
            size_t n;
            ds_meanfield_rotating_states(2, &d, 4, W, r, &n);
            ok &= s.state == DS_STATE_ROTATING && n == 1;
            e[h] = fabs(s.radius - r[0]) / r[0] + fabs(fabs(s.frequency) - W[0]) / W[0];
            printf("  dt %g: radius %.9f (closed %.9f) frequency %.9f (closed %.9f)\n",
                   h ? 0.005 : 0.01, s.radius, r[0], s.frequency, W[0]);
            ds_meanfield_free(m);
        }
        tu_check(ok && e[0] < 5e-4 && e[1] < e[0],
                 "rotating state a=2 mu=2 sigma=0.2 vs closed form, second order",
                 "errors %.3g %.3g", e[0], e[1]);
    }
    /* Translating: linear R is reproduced exactly by the scheme (hats integrate linear functions
     * exactly, Heun is exact for constant V), so only the decay of the transient remains. */
    {
        const double v0[2] = {0.3, 0.2};
        ds_meanfield *m = run(0.3, 1, 0.2, 0.01, 300, v0, 0);
        ds_meanfield_summary s;
        ds_meanfield_summarize(m, &s);
        ds_delay_dist d = ds__gauss(1, 0.2, 0, INFINITY);
        double v = ds_meanfield_translating_speed(0.3, &d);
        tu_check(s.state == DS_STATE_TRANSLATING && fabs(s.speed - v) < 1e-8,
                 "translating state a=0.3 mu=1 sigma=0.2 vs sqrt(1 - a E[tau])",
                 "speed %.12f vs %.12f", s.speed, v);
        ds_meanfield_free(m);
    }
    /* Growth rates: a perturbation of 1e-9 stays linear (|V|^2 < 1e-6) until it reaches 1e-3;
     * the windows end before that. The window maximum of an oscillation is off by at most
     * (W dt)^2 / 8 ~ 1e-4 and Heun shifts lambda by O(dt^2 |lambda|^3) ~ 1e-4: a tolerance of
     * 2e-3 on the rate over a window of 10 to 20 units covers these with room. */
    const double pts[][3] = {{2, 2, 0.2}, {1, 1.5, 0.6}, {2, 1, 0},
                             {1, 1.2, 0}, {1, 1.2, 0.4}, {0.8, 1, 0}};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        ds_stability_params sp = ds_stability_params_default();
        sp.a = pts[i][0];
        sp.delay = ds__gauss(pts[i][1], pts[i][2], 0, INFINITY);
        ds_stability_result r;
        ds_stability_compute(&sp, &r);
        double re = creal(r.root[0]), w = fabs(cimag(r.root[0]));
        /* Growth from t = 0 at most e^13, so |V| stays below ~1e-3 * 1e-9 * e^13 / 1e-9 (linear).
         */
        double t2 = re > 0 ? fmin(60, 13.0 / re) : 60;
        /* t2 - t1 a whole number of periods, so the window maxima sit at the same phase; t1 >= 8
         * keeps the next root (at least 1.5 further left here) below e^-12 of the first. */
        double per = w > 0 ? 2 * 3.14159265358979 / w : 0.5;
        double len = fmin(20, t2 - 8), t1 = t2 - (w > 0 ? per * fmax(1.0, floor(len / per)) : len);
        const double v0[2] = {1e-9, 0};
        ds_meanfield *m = run(sp.a, pts[i][1], pts[i][2], 0.005, t2, v0, 0);
        double rate = log(envelope(m, t2, per) / envelope(m, t1, per)) / (t2 - t1);
        snprintf(name, sizeof name, "growth rate a=%g mu=%g sigma=%g: measured %.5f, root %.5f",
                 sp.a, pts[i][1], pts[i][2], rate, re);
        tu_check(fabs(rate - re) < 2e-3, name, "difference %.3g", rate - re);
        ds_meanfield_free(m);
    }
    {
        ds_meanfield_params p = ds_meanfield_params_default();
        ds_meanfield *m = (ds_meanfield *)&p;
        p.dt = -1;
        int ok = ds_meanfield_create(&p, 10, &m) == DS_ERR_INVALID && m == NULL;
        p = ds_meanfield_params_default();
        p.max_memory = 1000;
        ok &= ds_meanfield_create(&p, 10, &m) == DS_ERR_TOO_BIG;
        ds_meanfield_free(NULL);
        tu_check(ok, "bad parameters rejected", "accepted");
    }
    return tu_finish();
}
