/*
 * test_switching.c - time-varying delays (switching.h, docs/model.md "Time-varying delays"):
 *  - off (lambda = 0, eps = 0) is the static run bit for bit, and a switching run equals the
 *    static run bit for bit until the block of its first switch;
 *  - the delayed sum of every step against the plain reference kernel evaluated at that step's
 *    delays (switching: the delays in effect at t_k; modulation: tau(t_k)), with short delays and
 *    delays below dt, symmetric and asymmetric;
 *  - a switch schedule equals the piecewise static runs it is made of (explicit delay matrices,
 *    each piece continuing from the previous piece's ds_history);
 *  - the event process: switches per link over T against Poisson(lambda T) (chi-square), new
 *    delays against the law (Kolmogorov-Smirnov), every redraw within the ring's bound;
 *  - the modulation's order of convergence (2) by halving dt;
 *  - bits independent of threads (1, 2, 3) and of the instruction-set path, and a restart at a
 *    step inside a block (the swarm recreated, k, ring, state and D restored as the checkpoint
 *    reader does) equal to the uninterrupted run;
 *  - the parameter checks, their fields and messages.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double maxdiff(const double *x, const double *y, size_t m) {
    double d = 0.0;
    for (size_t q = 0; q < m; q++)
        d = fmax(d, fabs(x[q] - y[q]));
    return d;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void state_of(const ds_swarm *s, double *out) {
    ds_swarm_positions(s, out);
    ds_swarm_velocities(s, out + 2 * ds_swarm_n(s));
}

/* Final state after `steps` steps. */
static void run_steps(const ds_params *p, uint64_t steps, double *out) {
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(p, &s);
    if (st != DS_OK) {
        tu_check(0, "create", "%s", ds_strerror(st));
        return;
    }
    for (uint64_t k = 0; k < steps; k++)
        ds_swarm_step(s);
    state_of(s, out);
    ds_swarm_free(s);
}

static ds_params base(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.5;
    p.delay_seed = 7;
    return p;
}

/* ---------------------------------------------------------------- off = static */

static void test_off(void) {
    ds_params p = base(50), q = p;
    q.switch_rate = 0.0;
    q.modulation_eps = 0.0;
    q.modulation_omega = 3.0; /* ignored while eps = 0 */
    double a[200], b[200];
    run_steps(&p, 500, a);
    run_steps(&q, 500, b);
    tu_check(!memcmp(a, b, sizeof a), "lambda = 0, eps = 0: the static run bit for bit",
             "max difference %g", maxdiff(a, b, 200));
    /* With switching, every block before the first switch's block is the static kernel's. */
    q.switch_rate = 1e-4;
    q.modulation_omega = 0.0;
    ds_swarm *s = NULL;
    ds_swarm_create(&q, &s);
    uint64_t first = UINT64_MAX;
    for (size_t l = 0; l < ds__tv_links(s->tv); l++) {
        uint64_t e;
        double sv;
        ds__switch_next(s->tv, l, 0, &e, &sv);
        first = e < first ? e : first;
    }
    uint64_t steps = (first - 1) / DS__BLOCK * DS__BLOCK; /* before that block */
    for (uint64_t k = 0; k < steps; k++)
        ds_swarm_step(s);
    state_of(s, b);
    ds_swarm_free(s);
    run_steps(&p, steps, a);
    tu_check(steps > 100 && !memcmp(a, b, sizeof a),
             "switching run = static run bit for bit before its first switch",
             "%llu steps, max difference %g", (unsigned long long)steps, maxdiff(a, b, 200));
}

/* ---------------------------------------------------------------- every step's sum */

/* The delays of the run at step k as a matrix (seconds). */
static void delays_at(const ds_swarm *s, uint64_t k, double *tau) {
    const size_t n = s->n, np = n * (n - 1) / 2;
    const int sym = !s->p.asymmetric_draws;
    memset(tau, 0, n * n * sizeof *tau);
    for (size_t j = 0, q = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++, q++) {
            double a, b;
            if (s->p.modulation_eps != 0.0) {
                a = ds__mod_stencil(ds__tv_mod(s->tv), &s->pairs, q, k);
                b = sym ? a : ds__mod_stencil(ds__tv_mod(s->tv), &s->pairs, q + np, k);
            } else {
                a = ds__switch_stencil_at(s->tv, q, k);
                b = sym ? a : ds__switch_stencil_at(s->tv, q + np, k);
            }
            tau[i * n + j] = a * s->p.dt;
            tau[j * n + i] = b * s->p.dt;
        }
}

/* After every step k, D (the predictor sum at t_k) against the reference kernel at the delays of
 * step k. Both add the same 3(n-1) products in other orders (and the reference recomputes s from
 * tau = s dt, an ulp away): within 8 n eps of sum |w h| <= 8 n eps 1.5 max|h| per component. */
static void test_sums(const char *name, ds_params p, uint64_t steps) {
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(&p, &s);
    if (st != DS_OK) {
        tu_check(0, name, "create: %s", ds_strerror(st));
        return;
    }
    const size_t n = p.n;
    double *tau = malloc(n * n * sizeof *tau), *ref = malloc(2 * n * sizeof *ref);
    double worst = 0.0, hmax = 0.0;
    uint64_t kw = 0;
    for (uint64_t k = 0; k < steps; k++) {
        ds_swarm_step(s);
        delays_at(s, s->k, tau);
        ds__pairsum_ref(n, tau, p.dt, s->hist, s->pairs.L, s->k, ref);
        for (size_t q = 0; q < 2 * n; q++) {
            if (fabs(ref[q] - s->D[q]) > worst)
                kw = s->k;
            worst = fmax(worst, fabs(ref[q] - s->D[q]));
            hmax = fmax(hmax, fabs(s->r[q]));
        }
    }
    double tol = 8.0 * (double)n * 2.2e-16 * 1.5 * (hmax + 1.0) * (double)n;
    tu_check(worst <= tol, name, "max |D - reference| %g (at k = %llu) over %llu steps (bound %g)",
             worst, (unsigned long long)kw, (unsigned long long)steps, tol);
    free(tau);
    free(ref);
    ds_swarm_free(s);
}

/* ---------------------------------------------------------------- piecewise runs */

typedef struct {
    ds_history *h;
} piece_ctx;

/* The switching run against static runs, one per interval between switch indices, each with the
 * explicit delays of its interval, continuing from the previous piece's state and past. */
static void test_piecewise(void) {
    ds_params p = ds_params_default();
    p.n = 5;
    p.dt = 0.02;
    p.delay.kind = DS_DELAY_UNIFORM; /* 0.3 < B dt = 0.32: a piece's ring covers the next's */
    p.delay.lo = 0.5;
    p.delay.hi = 0.8;
    p.switch_rate = 0.5;
    p.delay_seed = 3;
    const uint64_t K = 400; /* T = 8 */
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    /* Every switch index up to K, sorted, distinct. */
    uint64_t cuts[512];
    size_t nc = 0;
    for (size_t l = 0; l < ds__tv_links(s->tv); l++) {
        uint64_t e = 0, k = 0;
        double sv;
        for (;;) {
            ds__switch_next(s->tv, l, k, &e, &sv);
            if (e >= K || nc >= 500)
                break;
            cuts[nc++] = e;
            k = e;
        }
    }
    for (size_t a = 1; a < nc; a++) /* insertion sort */
        for (size_t b = a; b > 0 && cuts[b - 1] > cuts[b]; b--) {
            uint64_t t = cuts[b];
            cuts[b] = cuts[b - 1];
            cuts[b - 1] = t;
        }
    size_t u = 0;
    for (size_t a = 0; a < nc; a++)
        if (!u || cuts[a] != cuts[u - 1])
            cuts[u++] = cuts[a];
    nc = u;
    cuts[nc] = K;
    double tau[25], init[20], want[20], got[20];
    ds_params q = p;
    q.switch_rate = 0.0;
    q.delay.kind = DS_DELAY_MATRIX;
    q.delay_matrix = tau;
    ds_history *h = NULL;
    uint64_t a = 0;
    ds_status st = DS_OK;
    for (size_t c = 0; c <= nc && st == DS_OK; c++) {
        delays_at(s, a, tau);
        if (h) {
            memcpy(init, ds_history_state(h), sizeof init);
            q.initial = init;
            q.history = DS_HISTORY_CALLBACK;
            q.history_fn = ds_history_eval;
            q.history_ctx = h;
        }
        ds_swarm *piece = NULL;
        if ((st = ds_swarm_create(&q, &piece)) != DS_OK)
            break;
        for (uint64_t k = a; k < cuts[c]; k++)
            ds_swarm_step(piece);
        ds_history_free(h);
        h = NULL;
        st = ds_history_create(piece, &h);
        if (c == nc)
            state_of(piece, got);
        ds_swarm_free(piece);
        a = cuts[c];
    }
    ds_history_free(h);
    for (uint64_t k = 0; k < K; k++)
        ds_swarm_step(s);
    state_of(s, want);
    ds_swarm_free(s);
    /* The two differ by the order of additions in the delayed sums of the blocks with a switch
     * (and an ulp in s = tau/dt): about 1e-16 relative per step. Over T = 8 these runs contract
     * (a = 2, |v| -> 1, no unstable direction of growth above e^T, measured 1e-15), so 1e-11
     * leaves four orders for the amplification. */
    double d = maxdiff(want, got, 20);
    printf("     piecewise: %zu switch indices, max difference %g\n", nc, d);
    tu_check(st == DS_OK && nc >= 10 && d < 1e-11,
             "a switch schedule = the piecewise static runs it is made of",
             "%zu switches, max difference %g (%s)", nc, d, ds_strerror(st));
}

/* ---------------------------------------------------------------- the event process */

/* The event process and the redraws of law (kind DS_DELAY_TRUNC_GAUSS: base's): Poisson counts,
 * the new delays' law (KS against its cdf: the redraws take the static draws' mapping, the
 * mixture's by composition, the gamma's by its table) and the ring's bound. */
static void test_poisson(const char *name, const ds_delay_dist *law) {
    ds_params p = base(200);
    if (law)
        p.delay = *law;
    printf("   %s\n", name);
    p.switch_rate = 0.5;
    p.delay_seed = 11;
    ds_swarm *s = NULL;
    ds_swarm_create(&p, &s);
    const double T = 10.0, mean = p.switch_rate * T;
    const size_t nl = ds__tv_links(s->tv);
    enum { NBIN = 14 };
    double obs[NBIN] = {0}, sum = 0.0;
    double *newd = malloc(nl * sizeof *newd), tmax = 0.0;
    /* The raw events (ds__switch_window) with time <= T, and each link's first new delay. */
    for (size_t l = 0; l < nl; l++) {
        double times[64], dl[64];
        int c = 0;
        newd[l] = NAN;
        for (uint64_t w = 0; (double)w / p.switch_rate <= T; w++) {
            int m = ds__switch_window(s->tv, l, w, times, dl);
            for (int r = 0; r < m; r++) {
                if (isnan(newd[l]))
                    newd[l] = dl[r];
                tmax = fmax(tmax, dl[r]);
                c += times[r] <= T;
            }
        }
        obs[c < NBIN - 1 ? c : NBIN - 1]++;
        sum += c;
    }
    /* Chi-square against Poisson(lambda T) with the last bin the tail: 13 degrees of freedom,
     * 34.5 is its 0.999 quantile (fixed seeds: the test is deterministic). */
    double chi = 0.0, pk = exp(-mean), tail = 1.0;
    for (int c = 0; c < NBIN; c++) {
        double pc = c < NBIN - 1 ? pk : tail;
        chi += (obs[c] - nl * pc) * (obs[c] - nl * pc) / (nl * pc);
        tail -= pk;
        pk *= mean / (c + 1);
    }
    printf("     chi2 %.2f (13 dof), mean switches per link %.4f (expected %g)\n", chi, sum / nl,
           mean);
    tu_check(chi < 34.5 && fabs(sum / nl - mean) < 4.0 * sqrt(mean / nl),
             "switches per link over T ~ Poisson(lambda T)",
             "chi2 %.2f (13 dof), mean %.4f (expected %g), %zu links", chi, sum / nl, mean, nl);
    /* KS of the first new delay of each link against the law: D_n < 1.95 / sqrt(n) at 0.001. */
    size_t nd = 0; /* the links with an event in [0, T] */
    for (size_t l = 0; l < nl; l++)
        if (!isnan(newd[l]))
            newd[nd++] = newd[l];
    qsort(newd, nd, sizeof *newd, cmp_double);
    double dks = 0.0;
    for (size_t l = 0; l < nd; l++) {
        double F = ds_delay_dist_cdf(&p.delay, newd[l]);
        dks = fmax(dks, fmax(fabs(F - (double)l / nd), fabs(F - (double)(l + 1) / nd)));
    }
    printf("     KS distance of %zu new delays: %.5f\n", nd, dks);
    tu_check(dks < 1.95 / sqrt((double)nd), "new delays follow the law (Kolmogorov-Smirnov)",
             "D = %.5f, bound %.5f for %zu draws", dks, 1.95 / sqrt((double)nd), nd);
    /* The ring holds the largest delay any redraw can give: the draws' largest at u = 1 - 2^-53
     * (ds__delay_draw_max), at least the quantile there; for a mixture, at least each weighted
     * component's quantile there, which the composition reaches (just below u = w for the first).
     */
    const double u1 = 1.0 - 0x1p-53, bound = ds__delay_draw_max(&p.delay);
    double need = ds_delay_dist_quantile(&p.delay, u1);
    for (int k = 1; p.delay.kind == DS_DELAY_MIXTURE && k <= 2; k++) {
        ds_delay_dist c = ds_delay_dist_default();
        c.mu = k == 1 ? p.delay.mu1 : p.delay.mu2;
        c.sigma = k == 1 ? p.delay.sigma1 : p.delay.sigma2;
        c.lower = p.delay.lower;
        c.upper = p.delay.upper;
        need = fmax(need, ds_delay_dist_quantile(&c, u1));
    }
    tu_check(tmax <= bound && bound >= need && s->pairs.L == (size_t)(bound / p.dt) + 3 + DS__BLOCK,
             "every redraw within the ring's bound", "largest %g, bound %g (at least %.17g), L %zu",
             tmax, bound, need, s->pairs.L);
    free(newd);
    ds_swarm_free(s);
}

/* ---------------------------------------------------------------- modulation order */

static void test_order(void) {
    ds_params p = ds_params_default();
    p.n = 6;
    p.a = 1.5;
    p.delay.mu = 0.7;
    p.delay.sigma = 0.3;
    p.delay_seed = 3;
    p.modulation_eps = 0.4;
    p.modulation_omega = 2.0;
    const size_t m = 4 * p.n;
    double y[5][24], e[4], ratio[3];
    for (int lev = 0; lev < 5; lev++) {
        p.dt = 0.04 / (double)(1 << lev);
        run_steps(&p, (uint64_t)llround(6.0 / p.dt), y[lev]);
    }
    for (int lev = 0; lev < 4; lev++)
        e[lev] = maxdiff(y[lev], y[lev + 1], m);
    for (int lev = 0; lev < 3; lev++)
        ratio[lev] = e[lev] / e[lev + 1];
    printf(
        "     modulation: error ratios per halving %.4f %.4f %.4f (errors %.3g %.3g %.3g %.3g)\n",
        ratio[0], ratio[1], ratio[2], e[0], e[1], e[2], e[3]);
    /* Second order: e(h) / e(h/2) = 4 (1 + O(h)), as tests/test_swarm.c for static delays. */
    tu_check(fabs(ratio[2] - 4.0) < 0.25 && fabs(ratio[2] - 4.0) <= fabs(ratio[0] - 4.0) + 0.05,
             "modulation: second order (error ratio 4 per halving of dt)", "ratios %.4f %.4f %.4f",
             ratio[0], ratio[1], ratio[2]);
}

/* ---------------------------------------------------------------- threads, paths, restart */

static void test_invariance(const char *name, ds_params p, uint64_t steps) {
    const size_t m = 4 * p.n;
    double *a = malloc(m * sizeof *a), *b = malloc(m * sizeof *b);
    p.threads = 1;
    run_steps(&p, steps, a);
    for (int th = 2; th <= 3; th++) {
        p.threads = th;
        run_steps(&p, steps, b);
        char nm[200];
        snprintf(nm, sizeof nm, "%s: %d threads = 1 thread bit for bit", name, th);
        tu_check(!memcmp(a, b, m * sizeof *a), nm, "max difference %g", maxdiff(a, b, m));
    }
    p.threads = 2;
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        run_steps(&p, steps, b);
        char nm[200];
        snprintf(nm, sizeof nm, "%s: %s path = automatic bit for bit", name, ds__cpu_isa_name(isa));
        tu_check(!memcmp(a, b, m * sizeof *a), nm, "max difference %g", maxdiff(a, b, m));
    }
    ds__cpu_force_isa(-1);
    /* A restart inside a block, as the checkpoint reader makes it: the swarm recreated from the
     * parameters, then k, the ring, the state and D restored; nothing of the switching state. */
    ds_swarm *s = NULL, *r = NULL;
    ds_swarm_create(&p, &s);
    const uint64_t half = steps / 2 + 5; /* not a block start */
    for (uint64_t k = 0; k < half; k++)
        ds_swarm_step(s);
    ds_swarm_create(&p, &r);
    const size_t n = p.n, L = s->pairs.L;
    r->k = s->k;
    memcpy(r->hist, s->hist, n * 4 * L * sizeof *r->hist);
    memcpy(r->r, s->r, n * 2 * sizeof *r->r);
    memcpy(r->v, s->v, n * 2 * sizeof *r->v);
    memcpy(r->D, s->D, n * 2 * sizeof *r->D);
    ds_swarm_free(s);
    for (uint64_t k = half; k < steps; k++)
        ds_swarm_step(r);
    state_of(r, b);
    ds_swarm_free(r);
    char nm[200];
    snprintf(nm, sizeof nm, "%s: restart at step %llu = uninterrupted bit for bit", name,
             (unsigned long long)half);
    tu_check(half % DS__BLOCK && !memcmp(a, b, m * sizeof *a), nm, "max difference %g",
             maxdiff(a, b, m));
    free(a);
    free(b);
}

/* ---------------------------------------------------------------- checks */

static void expect(const char *name, ds_params p, ds_param_id want, const char *msg) {
    ds_param_id f = DS_PARAM_NONE;
    char m[300];
    ds_status st = ds_params_check_field(&p, &f, m, sizeof m);
    tu_check(st == DS_ERR_INVALID && f == want && !strcmp(m, msg), name,
             "status %s, field %s, message \"%s\"", ds_strerror(st), ds_param_name(f), m);
}

static void test_checks(void) {
    ds_params p = ds_params_default();
    tu_check(p.switch_rate == 0.0 && p.modulation_eps == 0.0 && p.modulation_omega == 0.0 &&
                 !strcmp(ds_param_name(DS_PARAM_SWITCH_RATE), "switch-rate") &&
                 !strcmp(ds_param_name(DS_PARAM_MODULATION), "modulation"),
             "defaults 0 and the names switch-rate, modulation", "%g %g %g", p.switch_rate,
             p.modulation_eps, p.modulation_omega);
    ds_params q = p;
    q.switch_rate = -1.0;
    expect("switch rate < 0 refused", q, DS_PARAM_SWITCH_RATE, "must be finite and >= 0, got -1");
    q.switch_rate = NAN;
    expect("switch rate NaN refused", q, DS_PARAM_SWITCH_RATE, "must be finite and >= 0, got nan");
    q.switch_rate = 200.0;
    expect("switch rate x dt > 1 refused", q, DS_PARAM_SWITCH_RATE,
           "more than one switch per link and step on average (rate x dt = 2 > 1): use a smaller "
           "dt");
    q = p;
    q.modulation_eps = 1.0;
    expect("|eps| = 1 refused", q, DS_PARAM_MODULATION, "eps must be finite with |eps| < 1, got 1");
    q.modulation_eps = 0.5;
    q.modulation_omega = INFINITY;
    expect("omega infinite refused", q, DS_PARAM_MODULATION, "omega must be finite, got inf");
    q.modulation_omega = 1.0;
    q.switch_rate = 0.1;
    expect("switching with modulation refused", q, DS_PARAM_SWITCH_RATE,
           "switching and modulation cannot be combined");
    double tau[4] = {0, 1, 1, 0};
    q = p;
    q.n = 2;
    q.delay.kind = DS_DELAY_MATRIX;
    q.delay_matrix = tau;
    q.modulation_eps = 0.1;
    expect("modulation of an explicit matrix refused", q, DS_PARAM_MODULATION,
           "an explicit delay matrix is static: time-varying delays need a delay law");
    q = p;
    q.switch_rate = 0.1;
    q.graph = DS_GRAPH_ER;
    expect("switching on a graph refused", q, DS_PARAM_SWITCH_RATE,
           "time-varying delays need the all-to-all graph");
    q = p;
    q.switch_rate = 0.1;
    q.repulsion = 0.1;
    q.repulsion_delayed = 1;
    expect("switching with the delayed repulsion refused", q, DS_PARAM_SWITCH_RATE,
           "the delayed repulsion reads the static stencils: not with time-varying delays");
    q = p;
    q.modulation_eps = -0.5;
    q.modulation_omega = 3.0;
    tu_check(ds_params_check(&q, NULL, 0) == DS_OK, "eps = -0.5, omega = 3 accepted", "refused");
}

int main(void) {
    test_off();
    ds_params p = ds_params_default();
    p.n = 12;
    p.dt = 0.01;
    p.delay.kind = DS_DELAY_UNIFORM; /* short delays (< 16 dt) and below dt (m = 0) */
    p.delay.lo = 0.0;
    p.delay.hi = 0.4;
    p.switch_rate = 1e-9;
    test_sums("switching, no switch: every step's sum = reference", p, 600);
    p.delay.lo = 0.2;
    p.switch_rate = 3.0;
    test_sums("switching, long delays: every step's sum = reference", p, 600);
    p.delay.lo = 0.0;
    test_sums("switching: every step's sum = reference at the step's delays", p, 600);
    p.asymmetric_draws = 1;
    test_sums("switching, asymmetric draws: every step's sum = reference", p, 600);
    p.asymmetric_draws = 0;
    p.switch_rate = 0.0;
    p.modulation_eps = 0.6;
    p.modulation_omega = 5.0;
    test_sums("modulation: every step's sum = reference at tau(t_k)", p, 600);
    p.asymmetric_draws = 1;
    test_sums("modulation, asymmetric draws: every step's sum = reference", p, 600);
    test_piecewise();
    test_poisson("the truncated Gaussian", NULL);
    ds_delay_dist mix = ds_delay_dist_default(); /* the first component the longer tail */
    mix.kind = DS_DELAY_MIXTURE;
    mix.w = 0.3;
    mix.mu1 = 2.5;
    mix.sigma1 = 0.4;
    mix.mu2 = 1.5;
    mix.sigma2 = 0.1;
    test_poisson("a mixture (by composition)", &mix);
    ds_delay_dist ga = ds_delay_dist_default();
    ga.kind = DS_DELAY_GAMMA;
    test_poisson("gamma (its interpolated quantile)", &ga);
    test_order();
    ds_params q = base(400); /* several chunks of rows */
    q.switch_rate = 1.0;
    test_invariance("switching N=400", q, 120);
    q.delay.lower = 0.0;
    q.delay.mu = 0.3; /* many short links and some below dt */
    q.delay.sigma = 0.2;
    q.asymmetric_draws = 1;
    test_invariance("switching N=400, short, asymmetric", q, 80);
    q = base(400);
    q.modulation_eps = 0.3;
    q.modulation_omega = 1.0;
    test_invariance("modulation N=400", q, 50);
    test_checks();
    return tu_finish();
}
