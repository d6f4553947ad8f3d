/*
 * signal_speed.c - the delayed sum with distance-dependent delays (signal_speed.h;
 * docs/model.md "Finite signal speed").
 *
 * Receiver i's delay from j solves tau = tau0 + |r_i(t) - r_j(t - tau)| / c, where r_j(t - tau)
 * is the quadratic Lagrange interpolant of the ring (the same stencil as every other delay,
 * internal.h). In steps, s = tau / dt solves s = g(s) = s0 + |r_i - P_j(e - s)| / (c dt), and
 * |g'(s)| <= |dP_j/dt| / c: a contraction while the sources move slower than the signal, with
 * that rate. The root lies in [s0, s0 + span], span = R / (c dt) (a travel of at most R): Newton
 * steps inside that bracket, bisecting where a step would leave it (signal_speed_kernel.h), from
 * the link's delay at the previous evaluation (at create, from the explicit delay, the distance to
 * the source's current position), until no link of the tile changes by more than tol = 2^-33
 * (1 + s_max) steps (the delayed position then moves by less than that times dt |v|). A travel
 * beyond R, g' >= 1 at the solution, or SIG_MAXIT iterations without convergence: DS_ERR_RANGE.
 * The delayed position used is the interpolant at the last iterate, within tol of the root.
 *
 * Links are held as in-lists (the all-to-all graph as every j != i ascending, a communication
 * graph as its own lists with weights A_ij), each with its tau0 / dt. Receivers are independent
 * (one per OpenMP iteration), each summing its tiles' terms in list order, so the bits do not
 * depend on the thread count; tiles are fixed by the lists alone.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "signal_speed.h"
#include "graph.h"
#include "coupling.h"
#include "swarm_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

enum { SIG_TILE = 64, SIG_MAXIT = 200 };

struct ds__signal {
    size_t n;
    ds__graph links; /* in-lists; w NULL for the all-to-all graph (every weight 1) */
    double *s0;      /* per link: tau0_ij / dt */
    double inv;      /* 1 / (c dt): steps per unit of distance */
    double span;     /* R / (c dt): the most a delay exceeds its tau0 / dt */
    double sb;       /* the largest stencil the ring holds: max s0 + span */
    double tol;
    int explicit_;
    size_t L; /* the ring's slots (pp->L after create) */
};

typedef struct {
    const double *hh;      /* hist + 2 head */
    size_t stride;         /* 4 L */
    int32_t lm2;           /* L - 2 */
    double inv, span, tol; /* span: signal_range / (c dt), the most a link's delay exceeds s0 */
    int explicit_, maxit;
} sig_ctx;

#define DS__SIG_NAME tile_portable
#define DS__SIG_ATTR
#include "signal_speed_kernel.h"
#undef DS__SIG_NAME
#undef DS__SIG_ATTR
#if defined(__x86_64__) && defined(__GNUC__)
#define DS__SIG_NAME tile_avx2
#define DS__SIG_ATTR __attribute__((target("avx2")))
#include "signal_speed_kernel.h"
#define DS__SIG_HAVE_AVX2 1
#endif

typedef int tile_fn(const sig_ctx *, double, double, const uint32_t *, const double *, size_t,
                    double *, double *, const double *, double *, int);

int ds__signal_isa(void) {
#ifdef DS__SIG_HAVE_AVX2
    return ds__cpu_isa() >= DS__ISA_AVX2 ? DS__ISA_AVX2 : DS__ISA_SCALAR;
#else
    return DS__ISA_SCALAR;
#endif
}

static tile_fn *tile_for(int isa) {
#ifdef DS__SIG_HAVE_AVX2
    if (isa == DS__ISA_AVX2)
        return tile_avx2;
#endif
    (void)isa;
    return tile_portable;
}

ds_status ds__signal_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    *field = DS_PARAM_SIGNAL_SPEED;
    if (isnan(p->signal_speed) || !(p->signal_speed > 0.0))
        return ds__say(msg, len, DS_ERR_INVALID, "the signal speed must be > 0 (inf: none), got %g",
                       p->signal_speed);
    if (p->signal_explicit != 0 && p->signal_explicit != 1)
        return ds__say(msg, len, DS_ERR_INVALID, "signal_explicit must be 0 or 1, got %d",
                       p->signal_explicit);
    if (!isfinite(p->signal_range) || !(p->signal_range > 0.0)) {
        *field = DS_PARAM_SIGNAL_RANGE;
        return ds__say(msg, len, DS_ERR_INVALID, "the signal range must be finite and > 0, got %g",
                       p->signal_range);
    }
    if (isinf(p->signal_speed)) {
        *field = DS_PARAM_NONE;
        return DS_OK;
    }
    if (p->switch_rate > 0.0 || p->modulation_eps != 0.0)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "a finite signal speed cannot be combined with time-varying delays");
    if (p->repulsion > 0.0 && p->repulsion_delayed)
        return ds__say(msg, len, DS_ERR_INVALID,
                       "a finite signal speed cannot be combined with the delayed repulsion");
    *field = DS_PARAM_NONE;
    return DS_OK;
}

double ds__signal_tau_bound(const ds_params *p, double bound) {
    return isfinite(p->signal_speed) && p->signal_speed > 0.0
               ? bound + p->signal_range / p->signal_speed
               : bound;
}

double ds__signal_bytes(const ds_params *p) {
    if (!(isfinite(p->signal_speed) && p->signal_speed > 0.0))
        return 0.0;
    double n = (double)p->n;
    return ds__graph_expected_links(p) * 20.0 + (n + 1.0) * sizeof(size_t) +
           sizeof(struct ds__signal);
}

void ds__signal_free(ds__signal *g) {
    if (!g)
        return;
    ds__graph_release(&g->links);
    free(g->s0);
    free(g);
}

/* The all-to-all graph's in-lists: every j != i, ascending. */
static ds_status all_links(ds__graph *g, size_t n) {
    memset(g, 0, sizeof *g);
    g->n = n;
    g->symmetric = 1;
    g->start = malloc((n + 1) * sizeof *g->start);
    g->src = malloc(n * (n - 1) * sizeof *g->src);
    if (!g->start || !g->src)
        return DS_ERR_NOMEM;
    for (size_t i = 0, e = 0; i < n; i++) {
        g->start[i] = e;
        for (size_t j = 0; j < n; j++)
            if (j != i)
                g->src[e++] = (uint32_t)j;
        g->start[i + 1] = e;
    }
    return DS_OK;
}

ds_status ds__signal_create(const ds_params *p, ds__pairs *pp,
                            double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                            ds__signal **out) {
    *out = NULL;
    if (!(isfinite(p->signal_speed) && p->signal_speed > 0.0))
        return DS_OK;
    ds__signal *g = calloc(1, sizeof *g);
    if (!g)
        return DS_ERR_NOMEM;
    const size_t n = p->n;
    g->n = n;
    ds_status st =
        p->graph == DS_GRAPH_ALL ? all_links(&g->links, n) : ds__graph_build(p, &g->links, NULL, 0);
    if (st == DS_OK && p->graph == DS_GRAPH_ALL)
        g->links.w = NULL;
    const size_t nl = st == DS_OK ? g->links.start[n] : 0;
    if (st == DS_OK && !(g->s0 = malloc((nl ? nl : 1) * sizeof *g->s0)))
        st = DS_ERR_NOMEM;
    if (st != DS_OK) {
        ds__signal_free(g);
        return st;
    }
    double smax = 0.0;
    for (size_t i = 0; i < n; i++)
        for (size_t e = g->links.start[i]; e < g->links.start[i + 1]; e++) {
            g->s0[e] = tau(ctx, i, g->links.src[e]) / p->dt;
            smax = g->s0[e] > smax ? g->s0[e] : smax;
        }
    g->inv = 1.0 / (p->signal_speed * p->dt);
    g->span = p->signal_range * g->inv;
    g->sb = smax + g->span;
    g->tol = 0x1p-33 * (1.0 + g->sb);
    g->explicit_ = p->signal_explicit;
    if (!(g->sb <= (double)(INT32_MAX - 4 - DS__BLOCK))) {
        ds__signal_free(g);
        return DS_ERR_INVALID;
    }
    size_t L = (size_t)(int32_t)g->sb + 3 + DS__BLOCK;
    pp->L = L > pp->L ? L : pp->L;
    g->L = pp->L;
    *out = g;
    return DS_OK;
}

static sig_ctx context(const ds__signal *g, const double *hist, size_t head) {
    sig_ctx c = {.hh = hist + 2 * head,
                 .stride = 4 * g->L,
                 .lm2 = (int32_t)g->L - 2,
                 .inv = g->inv,
                 .span = g->span,
                 .tol = g->tol,
                 .explicit_ = g->explicit_,
                 .maxit = SIG_MAXIT};
    return c;
}

/* Receiver i's sum over its links, tile by tile in list order; the tiles' flags. */
static int receiver_sum(const ds__signal *g, const sig_ctx *c, tile_fn *tile, size_t i, double xi,
                        double yi, double out[2], const double *sin, double *sout, int cold) {
    const size_t e1 = g->links.start[i + 1];
    const double *w = g->links.w;
    double px[SIG_TILE], py[SIG_TILE], sx = 0.0, sy = 0.0;
    int flags = 0;
    for (size_t e0 = g->links.start[i]; e0 < e1; e0 += SIG_TILE) {
        const size_t cnt = e1 - e0 < SIG_TILE ? e1 - e0 : SIG_TILE;
        flags |=
            tile(c, xi, yi, g->links.src + e0, g->s0 + e0, cnt, px, py, sin + e0, sout + e0, cold);
        for (size_t t = 0; t < cnt; t++) {
            sx += w ? w[e0 + t] * px[t] : px[t];
            sy += w ? w[e0 + t] * py[t] : py[t];
        }
    }
    out[0] = sx;
    out[1] = sy;
    return flags;
}

size_t ds__signal_links(const ds__signal *g) {
    return g->links.start[g->n];
}

ds_status ds__signal_sum(const ds__signal *g, const double *pos, const double *hist, size_t head,
                         double *out, const double *sin, double *sout, int cold, int threads) {
    const sig_ctx c = context(g, hist, head);
    tile_fn *tile = tile_for(ds__signal_isa());
    const size_t n = g->n;
    int flags = 0;
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if ((size_t)nt > n)
        nt = (int)n;
#else
    (void)threads;
#endif
#pragma omp parallel for num_threads(nt) if (nt > 1) schedule(dynamic, 4) reduction(| : flags)
    for (size_t i = 0; i < n; i++)
        flags |=
            receiver_sum(g, &c, tile, i, pos[2 * i], pos[2 * i + 1], out + 2 * i, sin, sout, cold);
    return flags ? DS_ERR_RANGE : DS_OK;
}

double ds__signal_stencil(const ds__signal *g, const double *hist, size_t head, size_t i, size_t j,
                          double xi, double yi) {
    const sig_ctx c = context(g, hist, head);
    for (size_t e = g->links.start[i]; e < g->links.start[i + 1]; e++) {
        if (g->links.src[e] != j)
            continue;
        double px, py, s;
        if (g->explicit_) { /* the distance to the source's position at the same index */
            px = c.hh[j * c.stride];
            py = c.hh[j * c.stride + 1];
        } else {
            tile_for(ds__signal_isa())(&c, xi, yi, g->links.src + e, g->s0 + e, 1, &px, &py, &s, &s,
                                       1);
        }
        const double dx = xi - px, dy = yi - py;
        return g->s0[e] + sqrt(dx * dx + dy * dy) * g->inv;
    }
    return -1.0;
}

/* ---------------------------------------------------------------- the coupling entry */

static double signal_bytes(const ds_params *p, double stencils, double shorts) {
    (void)stencils;
    (void)shorts;
    return ds__signal_bytes(p);
}

/* The links and their solver (nothing at c = inf); the first sum comes after the start. */
static ds_status signal_create(ds_swarm *s, const ds_params *p) {
    (void)p;
    return ds__signal_create(&s->p, &s->pairs, s->tc.of, &s->tc, &s->sig);
}

static void signal_free(ds_swarm *s) {
    ds__signal_free(s->sig);
    free(s->sig_s);
    free(s->sig_s2);
    s->sig = NULL;
    s->sig_s = s->sig_s2 = NULL;
}

const ds__coupling_ops ds__coupling_signal = {
    .name = "signal speed",
    .check = ds__signal_check,
    .tau_bound = ds__signal_tau_bound,
    .bytes = signal_bytes,
    .create = signal_create,
    .free = signal_free,
    .travel = 1,
};
