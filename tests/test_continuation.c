/*
 * test_continuation.c - the continuation set-up (src/ensemble/continuation.c): the closed-form
 * rotating and ring states solve their equations (docs/model.md), the ring radius is the one
 * tests/cli_continue.sh measures (0.72492 at a = 2, tau = 2, N = 50), the prepared states lie
 * on those orbits with the documented perturbation, the history continues them, and one step
 * from the prepared ring at sigma = 0 stays on the ring.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "continuation.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

static void test_closed_forms(void) {
    double w, rho;
    const size_t n = 50;
    const double a = 2.0, tau = 2.0, A = a * (double)(n - 1) / (double)n;
    tu_check(ds__rotating_state(A, tau, 1.0, 1.0, &w, &rho) == DS_OK, "rotating state found", "%g",
             A);
    double e1 = w * w - A * (1.0 - cos(w * tau)),
           e2 = w * w * rho * rho - (1.0 - A * sin(w * tau) / w);
    tu_check(fabs(e1) < 1e-12 && fabs(e2) < 1e-12 && rho > 0.0,
             "rotating: w^2 = A(1 - cos w tau), w^2 rho^2 = 1 - A sin(w tau)/w", "%g %g", e1, e2);
    tu_check(ds__ring_state(n, a, tau, 1.0, 1.0, &w, &rho) == DS_OK, "ring state found", "%zu", n);
    e1 = w * w - a / (double)n * ((double)n - 1.0 + cos(w * tau));
    e2 = w * w * rho * rho - (1.0 + a / (double)n * sin(w * tau) / w);
    tu_check(fabs(e1) < 1e-12 && fabs(e2) < 1e-12, "ring: both equations hold", "%g %g", e1, e2);
    tu_check(fabs(rho - 0.72492) < 5e-6, "ring radius 0.72492 (a = 2, tau = 2, N = 50)", "%.7f",
             rho);
    /* tau = 0: the ring is the undelayed one, w^2 = a, rho = 1/sqrt(a) */
    tu_check(ds__ring_state(n, a, 0.0, 1.0, 1.0, &w, &rho) == DS_OK && fabs(w - sqrt(a)) < 1e-12 &&
                 fabs(rho - 1.0 / sqrt(a)) < 1e-12,
             "ring at tau = 0: w = sqrt(a), rho = 1/sqrt(a)", "%g %g", w, rho);
    tu_check(ds__rotating_state(0.0, tau, 1.0, 1.0, &w, &rho) == DS_ERR_NOT_FOUND &&
                 ds__ring_state(n, 0.0, tau, 1.0, 1.0, &w, &rho) == DS_ERR_NOT_FOUND,
             "no state without coupling", "%s", "a = 0");
    /* Self-propulsion (alpha - beta |v|^2) v: the frequencies do not depend on it (the radial
     * balance), the radii do: beta w^2 rho^2 = alpha -/+ ... */
    const double al = 1.5, be = 0.7;
    double w1, rho1;
    tu_check(ds__rotating_state(A, tau, al, be, &w1, &rho1) == DS_OK &&
                 ds__rotating_state(A, tau, 1.0, 1.0, &w, &rho) == DS_OK && w1 == w &&
                 fabs(be * w1 * w1 * rho1 * rho1 - (al - A * sin(w1 * tau) / w1)) < 1e-12,
             "rotating with alpha = 1.5, beta = 0.7: same w, beta w^2 rho^2 = alpha - A sin/w",
             "w %g vs %g", w1, w);
    tu_check(
        ds__ring_state(n, a, tau, al, be, &w1, &rho1) == DS_OK &&
            fabs(be * w1 * w1 * rho1 * rho1 - (al + a / (double)n * sin(w1 * tau) / w1)) < 1e-12,
        "ring with alpha = 1.5, beta = 0.7: beta w^2 rho^2 = alpha + (a/N) sin/w", "rho %g", rho1);
}

/* The swarm of n agents at coupling a with the paper's self-propulsion. */
static ds_params model(size_t n, double a) {
    ds_params p = ds_params_default();
    p.n = n;
    p.a = a;
    return p;
}

static void test_prepared(void) {
    ds_continuation_prep c;
    const size_t n = 50;
    ds_params m50 = model(n, 2.0), m1 = model(1, 2.0), mbig = model((size_t)1 << 63, 2.0);
    tu_check(ds_continuation_prepare(DS_CONTINUATION_RING, &m50, 2.0, 1, &c) == DS_OK,
             "ring prepared", "%zu", n);
    double worst_r = 0.0, worst_v = 0.0, worst_h = 0.0, cx = 0.0, cy = 0.0;
    int ccw = 0;
    for (size_t i = 0; i < n; i++) {
        const double *s = c.init + 4 * i;
        worst_r = fmax(worst_r, fabs(hypot(s[0], s[1]) - c.rho));
        worst_v = fmax(worst_v, fabs(hypot(s[2], s[3]) - c.rho * c.w));
        double h[2];
        ds_continuation_history(&c, i, 0.0, h);
        worst_h = fmax(worst_h, fabs(h[0] - s[0]) + fabs(h[1] - s[1]));
        cx += s[0] / (double)n;
        cy += s[1] / (double)n;
        ccw += (s[0] * s[3] - s[1] * s[2]) > 0.0;
    }
    tu_check(worst_r < 1e-14 && worst_v < 1e-14, "ring: every agent on the circle at speed rho w",
             "%g %g", worst_r, worst_v);
    tu_check(worst_h < 1e-15, "history at t = 0 is the initial state", "%g", worst_h);
    tu_check(ccw == 25 && hypot(cx, cy) < 0.01, "half turn each way, centred", "%d %g", ccw,
             hypot(cx, cy));
    /* half a period back along the circle of agent 0 */
    double h[2], ph = c.phase[0] - c.w * (PI / c.w);
    ds_continuation_history(&c, 0, -PI / c.w, h);
    tu_check(fabs(h[0] - c.rho * cos(ph)) < 1e-14 && fabs(h[1] - c.rho * sin(ph)) < 1e-14,
             "history: the exact circle in the past", "%g %g", h[0], h[1]);
    ds_continuation_prep_free(&c);

    tu_check(ds_continuation_prepare(DS_CONTINUATION_ROTATING, &m50, 2.0, 1, &c) == DS_OK,
             "rotating prepared", "%zu", n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *s = c.init + 4 * i;
        worst = fmax(worst, fmax(fabs(s[0] - c.rho), fabs(s[1])));
        worst = fmax(worst, fmax(fabs(s[2]), fabs(s[3] - c.rho * c.w)));
    }
    tu_check(worst <= 0.005 && worst > 0.0,
             "rotating: at R(0) = (rho, 0), velocity i w R(0), "
             "perturbed by at most 0.005",
             "%g", worst);
    ds_continuation_prep_free(&c);
    tu_check(ds_continuation_prepare(DS_CONTINUATION_RING, &m1, 2.0, 1, &c) == DS_ERR_INVALID &&
                 ds_continuation_prepare(DS_CONTINUATION_RING, &mbig, 2.0, 1, &c) == DS_ERR_INVALID,
             "counts that could wrap a size are refused", "%s", "n = 1, 2^63");
    ds_continuation_prep_free(&c);
}

static void test_step(void) {
    ds_continuation_prep c;
    ds_params p = ds_params_default();
    p.n = 20;
    p.window_t1 = 8.0;
    p.window_t2 = 10.0;
    ds_continuation_prepare(DS_CONTINUATION_RING, &p, p.delay.mu, 3, &c);
    ds_history *h = NULL;
    ds_summary sm;
    ds_stop_reason why;
    ds_status st = ds_continuation_step(&p, &c, &h, 10.0, NULL, NULL, &sm, &why);
    tu_check(st == DS_OK && why == DS_STOP_FINISHED && h != NULL, "one step runs", "%d", st);
    tu_check(sm.state == DS_STATE_RING && fabs(sm.mean_distance - c.rho) < 2e-3,
             "from the prepared ring at sigma = 0 the swarm stays on the ring", "%g vs %g",
             sm.mean_distance, c.rho);
    ds_history_free(h);
    ds_continuation_prep_free(&c);
}

int main(void) {
    test_closed_forms();
    test_prepared();
    test_step();
    return tu_finish();
}
