/*
 * test_graph.c - communication graphs: the generators' degree statistics and structure (no loop,
 * no double link, symmetric, sorted), their independence of the thread count, the parameter
 * checks and their messages; the link kernel against a plain weighted reference loop on every
 * instruction-set path and thread count; whole runs: a graph with every link present equals the
 * all-to-all run bit for bit, two disconnected components each equal their own run bit for bit,
 * an agent without links feels nothing, and a graph run is bit-identical for 1, 2 and 3 threads.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "graph.h"
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static ds_params base(size_t n) {
    ds_params p = ds_params_default();
    p.n = n;
    return p;
}

/* Sorted, no self-loop, no double link, weights > 0, symmetric when it says so. */
static int valid_graph(const ds__graph *g, char *why, size_t len) {
    for (size_t i = 0; i < g->n; i++)
        for (size_t e = g->start[i]; e < g->start[i + 1]; e++) {
            size_t j = g->src[e];
            if (j == i || j >= g->n || !(g->w[e] > 0.0))
                return snprintf(why, len, "bad link %zu <- %zu", i, j), 0;
            if (e > g->start[i] && g->src[e - 1] >= j)
                return snprintf(why, len, "list of %zu not strictly ascending", i), 0;
            if (g->symmetric) {
                int back = 0;
                for (size_t f = g->start[j]; f < g->start[j + 1]; f++)
                    back |= g->src[f] == i && g->w[f] == g->w[e];
                if (!back)
                    return snprintf(why, len, "link %zu <- %zu has no reverse", i, j), 0;
            }
        }
    return 1;
}

static void degree_stats(const ds__graph *g, double *mean, double *var) {
    double s = 0.0, s2 = 0.0, n = (double)g->n;
    for (size_t i = 0; i < g->n; i++) {
        double k = (double)(g->start[i + 1] - g->start[i]);
        s += k;
        s2 += k * k;
    }
    *mean = s / n;
    *var = (s2 - s * s / n) / (n - 1.0);
}

static int same_graph(const ds__graph *a, const ds__graph *b) {
    return a->n == b->n && !memcmp(a->start, b->start, (a->n + 1) * sizeof *a->start) &&
           !memcmp(a->src, b->src, a->start[a->n] * sizeof *a->src) &&
           !memcmp(a->w, b->w, a->start[a->n] * sizeof *a->w);
}

/* G(n, p): 2E / n has mean p (n - 1) and standard deviation 2 sqrt(M p (1 - p)) / n with
 * M = n (n - 1) / 2 pairs; the degrees' sample variance is near p (1 - p) (n - 1), within about
 * sqrt(2 / n) of it relatively (nearly independent binomial degrees). Both at 5 sigma. */
static void test_er(void) {
    const size_t n = 400;
    const double ps[] = {0.0, 0.05, 0.3, 1.0};
    for (int q = 0; q < 4; q++) {
        ds_params p = base(n);
        p.graph = DS_GRAPH_ER;
        p.graph_p = ps[q];
        p.graph_seed = 7 + (uint64_t)q;
        ds__graph g;
        char name[120], why[200] = "";
        ds_status st = ds__graph_build(&p, &g, NULL, 0);
        snprintf(name, sizeof name, "er p=%g: built, a valid symmetric graph", ps[q]);
        if (!tu_check(st == DS_OK && valid_graph(&g, why, sizeof why) && g.symmetric, name, "%s %s",
                      ds_strerror(st), why))
            continue;
        double mean, var, M = n * (n - 1) / 2.0, pp = ps[q];
        degree_stats(&g, &mean, &var);
        double sd = 2.0 * sqrt(M * pp * (1.0 - pp)) / (double)n, want = pp * (double)(n - 1);
        snprintf(name, sizeof name, "er p=%g: mean degree p (n - 1) = %g", pp, want);
        tu_check(fabs(mean - want) <= 5.0 * sd, name, "got %g (5 sd = %g)", mean, 5.0 * sd);
        double vwant = pp * (1.0 - pp) * (double)(n - 1);
        double vtol = 5.0 * vwant * sqrt(2.0 / (double)n) + 5.0 * sd * sd;
        snprintf(name, sizeof name, "er p=%g: degree variance p (1 - p) (n - 1) = %g", pp, vwant);
        tu_check(fabs(var - vwant) <= vtol, name, "got %g (tolerance %g)", var, vtol);
#ifdef _OPENMP
        /* The same graph whatever the number of threads that draw it. */
        ds__graph h;
        int before = omp_get_max_threads();
        omp_set_num_threads(3);
        st = ds__graph_build(&p, &h, NULL, 0);
        omp_set_num_threads(before);
        snprintf(name, sizeof name, "er p=%g: the same graph with 3 threads", pp);
        tu_check(st == DS_OK && same_graph(&g, &h), name, "graphs differ");
        ds__graph_release(&h);
#endif
        ds__graph_release(&g);
    }
}

/* Ring lattice: at beta = 0 every agent has exactly its k nearest (k/2 each side); rewired, the
 * n k / 2 links are kept, with no loop or double link, and about beta n k / 2 of them are no longer
 * lattice links (between beta m minus the few rewired onto lattice places, and beta m; 5 sigma). */
static void test_ws(void) {
    const size_t n = 300, k = 6, m = n * k / 2;
    const double betas[] = {0.0, 0.2, 1.0};
    for (int q = 0; q < 3; q++) {
        ds_params p = base(n);
        p.graph = DS_GRAPH_WS;
        p.graph_k = k;
        p.graph_beta = betas[q];
        ds__graph g;
        char name[120], why[200] = "";
        ds_status st = ds__graph_build(&p, &g, NULL, 0);
        snprintf(name, sizeof name, "ws k=6 beta=%g: built, a valid symmetric graph", betas[q]);
        if (!tu_check(st == DS_OK && valid_graph(&g, why, sizeof why) && g.symmetric, name, "%s %s",
                      ds_strerror(st), why))
            continue;
        size_t lattice = 0, exact_k = 0;
        for (size_t i = 0; i < n; i++) {
            exact_k += g.start[i + 1] - g.start[i] == k;
            for (size_t e = g.start[i]; e < g.start[i + 1]; e++) {
                size_t d = (g.src[e] + n - i) % n;
                lattice += d >= 1 && (d <= k / 2 || d >= n - k / 2);
            }
        }
        snprintf(name, sizeof name, "ws k=6 beta=%g: n k / 2 = %zu links", betas[q], m);
        tu_check(g.start[n] == 2 * m, name, "got %zu directed links", g.start[n]);
        double moved = (double)m - (double)lattice / 2.0, b = betas[q];
        double sd = sqrt((double)m * b * (1.0 - b)), slack = 2.0 * (double)k / (double)n * b * m;
        snprintf(name, sizeof name, "ws k=6 beta=%g: about beta m links rewired", b);
        tu_check(moved <= b * m + 5.0 * sd + 1e-9 && moved >= b * m - 5.0 * sd - slack - 1e-9, name,
                 "%g rewired, beta m = %g", moved, b * m);
        if (b == 0.0)
            tu_check(exact_k == n && lattice == 2 * m,
                     "ws beta=0: every agent has its k lattice "
                     "neighbours",
                     "%zu agents of degree k, %zu lattice links", exact_k, lattice);
        ds__graph_release(&g);
    }
}

/* Random regular graphs: every degree k, sparse and dense (the complement path), k = n - 1. */
static void test_regular(void) {
    const size_t cases[][2] = {{100, 3}, {50, 7}, {50, 40}, {31, 30}, {64, 1}, {1000, 10}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = base(cases[c][0]);
        p.graph = DS_GRAPH_REGULAR;
        p.graph_k = cases[c][1];
        ds__graph g;
        char name[120], why[200] = "";
        ds_status st = ds__graph_build(&p, &g, why, sizeof why);
        snprintf(name, sizeof name, "regular n=%zu k=%zu: built, valid, every degree k",
                 cases[c][0], cases[c][1]);
        if (!tu_check(st == DS_OK, name, "%s: %s", ds_strerror(st), why))
            continue;
        size_t exact = 0;
        for (size_t i = 0; i < p.n; i++)
            exact += g.start[i + 1] - g.start[i] == p.graph_k;
        tu_check(valid_graph(&g, why, sizeof why) && exact == p.n, name, "%s; %zu of %zu agents",
                 why, exact, p.n);
        ds__graph_release(&g);
    }
}

/* ds_params_check names the field and the key, with the value. */
static void test_checks(void) {
    struct {
        ds_graph_kind kind;
        double prob, beta;
        size_t n, k;
        ds_normalize norm;
        const char *want;
    } cases[] = {
        {DS_GRAPH_ER, 2.0, 0.1, 10, 4, DS_NORMALIZE_N, "graph: p: must be in [0, 1], got 2"},
        {DS_GRAPH_ER, NAN, 0.1, 10, 4, DS_NORMALIZE_N, "graph: p: must be in [0, 1], got nan"},
        {DS_GRAPH_WS, 0.1, 0.1, 10, 3, DS_NORMALIZE_N,
         "graph: k: the ring lattice needs an even k between 2 and n - 1 = 9, got 3"},
        {DS_GRAPH_WS, 0.1, 0.1, 10, 10, DS_NORMALIZE_N,
         "graph: k: the ring lattice needs an even k between 2 and n - 1 = 9, got 10"},
        {DS_GRAPH_WS, 0.1, -0.5, 10, 4, DS_NORMALIZE_N, "graph: beta: must be in [0, 1], got -0.5"},
        {DS_GRAPH_REGULAR, 0.1, 0.1, 9, 3, DS_NORMALIZE_N,
         "graph: k: no 3-regular graph on 9 agents exists (n k must be even)"},
        {DS_GRAPH_REGULAR, 0.1, 0.1, 9, 0, DS_NORMALIZE_N,
         "graph: k: must be between 1 and n - 1 = 8, got 0"},
        {(ds_graph_kind)9, 0.1, 0.1, 9, 2, DS_NORMALIZE_N, "graph: unknown graph kind 9"},
        {DS_GRAPH_ALL, 0.1, 0.1, 9, 2, (ds_normalize)5,
         "normalize: must be n (a/N) or degree (a/k_i), got 5"},
        {DS_GRAPH_ALL, 7.0, 7.0, 9, 1, DS_NORMALIZE_DEGREE, ""}, /* other kinds' fields unread */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_params p = base(cases[c].n);
        p.graph = cases[c].kind;
        p.graph_p = cases[c].prob;
        p.graph_beta = cases[c].beta;
        p.graph_k = cases[c].k;
        p.normalize = cases[c].norm;
        char msg[300];
        ds_status st = ds_params_check(&p, msg, sizeof msg);
        tu_check(strcmp(msg, cases[c].want) == 0 && (st == DS_OK) == (cases[c].want[0] == '\0'),
                 cases[c].want[0] ? cases[c].want : "check: a valid graph passes", "got '%s'", msg);
    }
    double A[9] = {0, 1, 2, 1, 0, 1, 2, 1, 0};
    ds_params p = base(3);
    p.graph = DS_GRAPH_MATRIX;
    char msg[300];
    ds_params_check(&p, msg, sizeof msg);
    tu_check(!strcmp(msg, "graph: no adjacency matrix given"), "check: matrix missing", "%s", msg);
    p.graph_matrix = A;
    tu_check(ds_params_check(&p, msg, sizeof msg) == DS_OK, "check: weighted symmetric matrix",
             "%s", msg);
    A[5] = 3.0;
    ds_params_check(&p, msg, sizeof msg);
    tu_check(!strcmp(msg, "graph: matrix: not symmetric (A_ij = 3 in row 2, column 3 differs from "
                          "A_ji = 1); allow_asymmetric accepts a directed graph"),
             "check: asymmetric matrix refused", "%s", msg);
    p.allow_asymmetric = 1;
    tu_check(ds_params_check(&p, msg, sizeof msg) == DS_OK, "check: allow_asymmetric accepts it",
             "%s", msg);
    A[1] = -1.0;
    ds_params_check(&p, msg, sizeof msg);
    tu_check(!strcmp(msg, "graph: matrix: every link weight must be finite and >= 0, got -1 in "
                          "row 1, column 2"),
             "check: negative weight refused", "%s", msg);
    p = base(5);
    p.graph = DS_GRAPH_ER;
    p.repulsion = 1.0;
    p.repulsion_delayed = 1;
    ds_params_check(&p, msg, sizeof msg);
    tu_check(!strcmp(msg, "graph: the delayed repulsion needs the all-to-all graph"),
             "check: delayed repulsion with a graph refused", "%s", msg);
    tu_check(!strcmp(ds_graph_kind_name(DS_GRAPH_WS), "ws") &&
                 !strcmp(ds_graph_kind_name(DS_GRAPH_KIND_COUNT), "unknown") &&
                 !strcmp(ds_normalize_name(DS_NORMALIZE_DEGREE), "degree") &&
                 !strcmp(ds_param_name(DS_PARAM_GRAPH), "graph") &&
                 !strcmp(ds_param_name(DS_PARAM_NORMALIZE), "normalize"),
             "names of kinds, normalisations and fields", "mismatch");
    ds_params d = ds_params_default();
    tu_check(d.graph == DS_GRAPH_ALL && d.normalize == DS_NORMALIZE_N && d.graph_seed == 1 &&
                 d.graph_p == 0.1 && d.graph_k == 4 && d.graph_beta == 0.1 && !d.graph_matrix,
             "defaults: all-to-all, a/N, seed 1, p 0.1, k 4, beta 0.1", "mismatch");
}

/* ---------------------------------------------------------------- the link kernel */

typedef struct {
    const double *tau;
    size_t n;
} tau_ctx;

static double tau_matrix(const void *ctx, size_t i, size_t j) {
    const tau_ctx *c = ctx;
    return c->tau[i * c->n + j];
}

/* out_i = sum_j A_ij r_j(t_e - tau_ij), plainly: every ordered pair, modulo indexing; mag_i the
 * sum of the terms' magnitudes (for the rounding bound). */
static void reference(size_t n, const double *A, const double *tau, double dt, const double *hist,
                      size_t L, uint64_t e, double *out, double *mag) {
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) {
            double s = 0.0, m = 0.0;
            for (size_t j = 0; j < n; j++) {
                if (j == i || A[i * n + j] == 0.0)
                    continue;
                double st = tau[i * n + j] / dt, fl = floor(st), w[3];
                ds__lagrange3(st - fl, w);
                for (int node = 0; node < 3; node++) {
                    int64_t idx = (int64_t)e - (int64_t)fl - 2 + node;
                    size_t slot = (size_t)(((idx % (int64_t)L) + (int64_t)L) % (int64_t)L);
                    double t = A[i * n + j] * w[node] * hist[j * 4 * L + 2 * slot + (size_t)c];
                    s += t;
                    m += fabs(t);
                }
            }
            out[2 * i + (size_t)c] = s;
            mag[2 * i + (size_t)c] = m;
        }
}

/* A random graph (ER-like, density `dens`, weighted or 0/1, directed or not) and delays with
 * short ones (below 16 dt, some below dt) through the link kernel at every step of a block, on
 * every path and for 1 to 3 threads, against the reference loop. */
static void kernel_case(const char *label, size_t n, double dens, int weighted, int directed,
                        int sym_delays, uint64_t *rng) {
    const double dt = 0.01;
    double *A = calloc(n * n, sizeof *A), *tau = calloc(n * n, sizeof *tau);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            for (int dir = 0; dir < 2; dir++) {
                double a = tu_uniform(rng) < dens ? (weighted ? 0.1 + tu_uniform(rng) : 1.0) : 0.0;
                double u = tu_uniform(rng);
                double t = u < 0.1 ? 16 * dt * tu_uniform(rng) : 0.2 + 2.0 * tu_uniform(rng);
                if (dir == 0 || directed)
                    A[dir ? j * n + i : i * n + j] = a;
                if (dir == 0 || !sym_delays)
                    tau[dir ? j * n + i : i * n + j] = t;
                if (dir == 0) {
                    A[j * n + i] = a;
                    tau[j * n + i] = t;
                }
            }
    ds_params p = base(n);
    p.graph = DS_GRAPH_MATRIX;
    p.graph_matrix = A;
    ds__graph g;
    ds__pairs pp;
    ds__links lk;
    tau_ctx tc = {tau, n};
    double mean;
    ds_status st = ds__graph_build(&p, &g, NULL, 0);
    if (st == DS_OK)
        st = ds__links_init(&pp, &lk, &g, dt, sym_delays, tau_matrix, &tc, &mean);
    char name[200];
    snprintf(name, sizeof name, "link kernel %s: init", label);
    if (!tu_check(st == DS_OK, name, "%s", ds_strerror(st))) {
        free(A);
        free(tau);
        return;
    }
    const size_t L = pp.L, bw = 2 * DS__BLOCK;
    double *hist = calloc(n * 4 * L + 8, sizeof *hist);
    for (size_t i = 0; i < n; i++)
        for (size_t sl = 0; sl < L; sl++)
            for (int c = 0; c < 2; c++)
                hist[i * 4 * L + 2 * sl + (size_t)c] = hist[i * 4 * L + 2 * (sl + L) + (size_t)c] =
                    10.0 * (tu_uniform(rng) - 0.5);
    uint64_t k = 500009 + (uint64_t)(tu_uniform(rng) * 1e5);
    double *blk = malloc(n * bw * sizeof *blk), *blk0 = malloc(n * bw * sizeof *blk);
    double *fast = malloc(2 * n * sizeof *fast), *ref = malloc(2 * n * sizeof *ref);
    double *mag = malloc(2 * n * sizeof *mag);
    for (int isa = 0; isa < DS__ISA_COUNT; isa++) {
        if (!ds__cpu_force_isa(isa))
            continue;
        ds__links_long(&pp, &lk, hist, (size_t)(k % L), 1);
        memcpy(blk, pp.block, n * bw * sizeof *blk);
        if (isa == DS__ISA_SCALAR)
            memcpy(blk0, blk, n * bw * sizeof *blk);
        double worst = 0.0;
        for (size_t t = 0; t < DS__BLOCK; t++) {
            for (size_t i = 0; i < n; i++)
                for (int c = 0; c < 2; c++)
                    fast[2 * i + (size_t)c] = blk[bw * i + 2 * t + (size_t)c];
            ds__pairs_short(&pp, hist, (size_t)((k + t) % L), fast, 1);
            reference(n, A, tau, dt, hist, L, k + t, ref, mag);
            /* Same terms, other order: each within 3n eps sum|term| of the exact sum. */
            for (size_t q = 0; q < 2 * n; q++) {
                double bound = 6.0 * (double)n * DBL_EPSILON * mag[q];
                double err = fabs(fast[q] - ref[q]);
                worst = fmax(worst, bound > 0 ? err / bound : (err > 0 ? INFINITY : 0.0));
            }
        }
        snprintf(name, sizeof name, "link kernel %s [%s]: every step of a block = reference", label,
                 ds__cpu_isa_name(isa));
        tu_check(worst <= 1.0, name, "%.3g x the rounding bound", worst);
        snprintf(name, sizeof name, "link kernel %s [%s]: bits of the portable path", label,
                 ds__cpu_isa_name(isa));
        tu_check(!memcmp(blk, blk0, n * bw * sizeof *blk), name, "blocks differ");
        for (int th = 2; th <= 3; th++) {
            ds__links_long(&pp, &lk, hist, (size_t)(k % L), th);
            snprintf(name, sizeof name, "link kernel %s [%s]: %d threads, same bits", label,
                     ds__cpu_isa_name(isa), th);
            tu_check(!memcmp(pp.block, blk, n * bw * sizeof *blk), name, "blocks differ");
        }
    }
    ds__cpu_force_isa(-1);
    ds__links_release(&lk);
    ds__pairs_release(&pp);
    ds__graph_release(&g);
    free(blk);
    free(blk0);
    free(fast);
    free(ref);
    free(mag);
    free(hist);
    free(A);
    free(tau);
}

/* ---------------------------------------------------------------- whole runs */

/* Runs p for `steps` steps; positions and velocities into rv (4n). Returns the status. */
static ds_status run(const ds_params *p, size_t steps, double *rv) {
    ds_swarm *s = NULL;
    ds_status st = ds_swarm_create(p, &s);
    for (size_t q = 0; st == DS_OK && q < steps; q++)
        st = ds_swarm_step(s);
    if (st == DS_OK) {
        ds_swarm_positions(s, rv);
        ds_swarm_velocities(s, rv + 2 * p->n);
    }
    ds_swarm_free(s);
    return st;
}

/* A graph with every link present (ER p = 1, an all-ones matrix) is the all-to-all model, and
 * gives its bits: one chunk (n = 60) and several (n = 400), symmetric and asymmetric delays with
 * short ones, 1 and 3 threads. */
static void test_complete(void) {
    const size_t ns[] = {60, 400};
    for (int q = 0; q < 2; q++)
        for (int asym = 0; asym < 2; asym++) {
            const size_t n = ns[q], steps = q ? 40 : 300;
            ds_params p = base(n);
            p.delay.mu = 0.3; /* 2 sigma below 16 dt: many short pairs, some below dt */
            p.delay.sigma = 0.15;
            p.asymmetric_draws = asym;
            p.threads = 1 + 2 * q;
            double *ref = malloc(4 * n * sizeof *ref), *got = malloc(4 * n * sizeof *got);
            double *ones = malloc(n * n * sizeof *ones);
            for (size_t e = 0; e < n * n; e++)
                ones[e] = 1.0;
            ds_status a = run(&p, steps, ref);
            p.graph = DS_GRAPH_ER;
            p.graph_p = 1.0;
            ds_status b = run(&p, steps, got);
            char name[160];
            snprintf(name, sizeof name, "ER p = 1, n = %zu, %s delays: the all-to-all bits", n,
                     asym ? "asymmetric" : "symmetric");
            tu_check(a == DS_OK && b == DS_OK && !memcmp(ref, got, 4 * n * sizeof *ref), name,
                     "%s %s, differ", ds_strerror(a), ds_strerror(b));
            p.graph = DS_GRAPH_MATRIX;
            p.graph_matrix = ones;
            b = run(&p, steps, got);
            snprintf(name, sizeof name, "all-ones matrix, n = %zu, %s delays: the all-to-all bits",
                     n, asym ? "asymmetric" : "symmetric");
            tu_check(b == DS_OK && !memcmp(ref, got, 4 * n * sizeof *ref), name, "%s, differ",
                     ds_strerror(b));
            free(ref);
            free(got);
            free(ones);
        }
}

/* Two components (a block-diagonal matrix, agents 0..15 and 16..63) each evolve as their own
 * all-to-all run, bit for bit: with a/k_i directly; with a/N the separate runs take a' = a n_c / N
 * (a = 2, N = 64: a' = 0.5 and 1.5, so a'/n_c = a/N and a'(n_c - 1)/n_c = a (n_c - 1)/N exactly).
 * Delays from one matrix (the blocks for the separate runs), some below 16 dt and below dt. */
static void test_components(uint64_t *rng) {
    const size_t N = 64, n1 = 16, sizes[2] = {16, 48}, offs[2] = {0, 16};
    double *A = calloc(N * N, sizeof *A), *tau = calloc(N * N, sizeof *tau);
    double *init = malloc(4 * N * sizeof *init);
    for (size_t i = 0; i < N; i++) {
        for (size_t j = 0; j < i; j++) {
            tau[i * N + j] = tau[j * N + i] =
                tu_uniform(rng) < 0.2 ? 0.2 * tu_uniform(rng) : 0.2 + tu_uniform(rng);
            A[i * N + j] = A[j * N + i] = (i < n1) == (j < n1);
        }
        for (int c = 0; c < 4; c++)
            init[4 * i + (size_t)c] = c < 2 ? tu_uniform(rng) : 0.5 * (tu_uniform(rng) - 0.5);
    }
    for (int norm = 0; norm < 2; norm++) {
        ds_params p = base(N);
        p.delay.kind = DS_DELAY_MATRIX;
        p.delay_matrix = tau;
        p.initial = init;
        p.graph = DS_GRAPH_MATRIX;
        p.graph_matrix = A;
        p.normalize = norm ? DS_NORMALIZE_DEGREE : DS_NORMALIZE_N;
        double *all = malloc(4 * N * sizeof *all);
        ds_status st = run(&p, 400, all);
        int same = st == DS_OK;
        for (int c = 0; c < 2; c++) {
            const size_t m = sizes[c], o = offs[c];
            double *sub = malloc(m * m * sizeof *sub), *in = malloc(4 * m * sizeof *in);
            double *rv = malloc(4 * m * sizeof *rv);
            for (size_t i = 0; i < m; i++) {
                for (size_t j = 0; j < m; j++)
                    sub[i * m + j] = tau[(i + o) * N + j + o];
                memcpy(in + 4 * i, init + 4 * (i + o), 4 * sizeof *in);
            }
            ds_params q = base(m);
            q.delay.kind = DS_DELAY_MATRIX;
            q.delay_matrix = sub;
            q.initial = in;
            q.normalize = p.normalize;
            q.a = norm ? p.a : p.a * (double)m / (double)N;
            same &= run(&q, 400, rv) == DS_OK;
            same &= !memcmp(rv, all + 2 * o, 2 * m * sizeof *rv) &&
                    !memcmp(rv + 2 * m, all + 2 * N + 2 * o, 2 * m * sizeof *rv);
            free(sub);
            free(in);
            free(rv);
        }
        tu_check(same,
                 norm ? "two components, a/k_i: each equals its own run bit for bit"
                      : "two components, a/N: each equals its own run bit for bit",
                 "differ (%s)", ds_strerror(st));
        free(all);
    }
    free(A);
    free(tau);
    free(init);
}

/* An agent without links feels no coupling under either normalisation: at rest it stays where it
 * started, exactly; the others move. Degrees and link counts are reported. */
static void test_isolated(void) {
    const size_t n = 6;
    double A[36] = {0};
    for (size_t i = 1; i < n; i++)
        for (size_t j = 1; j < n; j++)
            A[i * n + j] = i != j ? 0.5 : 0.0;
    for (int norm = 0; norm < 2; norm++) {
        ds_params p = base(n);
        p.graph = DS_GRAPH_MATRIX;
        p.graph_matrix = A;
        p.normalize = norm ? DS_NORMALIZE_DEGREE : DS_NORMALIZE_N;
        ds_swarm *s = NULL;
        ds_status st = ds_swarm_create(&p, &s);
        if (!tu_check(st == DS_OK, "isolated agent: create", "%s", ds_strerror(st)))
            return;
        double r0[12], r1[12];
        ds_swarm_positions(s, r0);
        ds_swarm_integrate(s, 5.0, NULL, NULL, NULL);
        ds_swarm_positions(s, r1);
        tu_check(r1[0] == r0[0] && r1[1] == r0[1] && r1[2] != r0[2],
                 norm ? "isolated agent, a/k_i: no coupling" : "isolated agent, a/N: no coupling",
                 "moved from (%g, %g) to (%g, %g)", r0[0], r0[1], r1[0], r1[1]);
        tu_check(ds_swarm_in_degree(s, 0) == 0.0 && ds_swarm_in_degree(s, 3) == 2.0 &&
                     ds_swarm_links(s) == 20 && ds_swarm_in_degree(s, 99) == 0.0,
                 "in-degrees and link count", "%g %g %zu", ds_swarm_in_degree(s, 0),
                 ds_swarm_in_degree(s, 3), ds_swarm_links(s));
        ds_swarm_free(s);
    }
}

/* A sparse run with several chunks (ER p = 0.5 at n = 600: about 90,000 linked pairs) is
 * bit-identical for 1, 2 and 3 threads, and for every generator at 1 and 3 threads. */
static void test_threads(void) {
    const ds_graph_kind kinds[] = {DS_GRAPH_ER, DS_GRAPH_WS, DS_GRAPH_REGULAR};
    for (int q = 0; q < 3; q++) {
        const size_t n = q ? 200 : 600;
        ds_params p = base(n);
        p.delay.sigma = 0.5;
        p.graph = kinds[q];
        p.graph_p = 0.5;
        p.graph_k = 6;
        p.graph_beta = 0.3;
        p.normalize = q == 1 ? DS_NORMALIZE_DEGREE : DS_NORMALIZE_N;
        double *ref = malloc(4 * n * sizeof *ref), *got = malloc(4 * n * sizeof *got);
        int same = 1;
        ds_status st = run(&p, 40, ref);
        for (int th = 2; th <= 3; th++) {
            p.threads = th;
            st = st == DS_OK ? run(&p, 40, got) : st;
            same &= st == DS_OK && !memcmp(ref, got, 4 * n * sizeof *ref);
        }
        char name[120];
        snprintf(name, sizeof name, "%s graph run: 1, 2 and 3 threads give the same bits",
                 ds_graph_kind_name(kinds[q]));
        tu_check(same, name, "differ (%s)", ds_strerror(st));
        free(ref);
        free(got);
    }
}

int main(void) {
    uint64_t rng = tu_seed();
    kernel_case("n=150 ER 0.3", 150, 0.3, 0, 0, 1, &rng);
    kernel_case("n=70 weighted directed, asymmetric delays", 70, 0.5, 1, 1, 0, &rng);
    kernel_case("n=300 weighted, symmetric delays (ragged tiles)", 300, 0.05, 1, 0, 1, &rng);
    kernel_case("n=500 directed 0/1, symmetric delays (2 chunks)", 500, 0.6, 0, 1, 1, &rng);
    test_complete();
    test_components(&rng);
    test_isolated();
    test_threads();
    test_er();
    test_ws();
    test_regular();
    test_checks();
    return tu_finish();
}
