/*
 * internal.h - declarations shared between the library's translation units.
 *
 * Everything here has hidden visibility (the library is built with -fvisibility=hidden and only
 * DS_API symbols are exported); internal names carry the ds__ prefix so that a symbol's origin is
 * clear in a debugger. Tests link the static library and may call these directly.
 */
#ifndef DS_INTERNAL_H
#define DS_INTERNAL_H

#include "delayswarm.h"

#include <stdint.h>
#include <stddef.h>

/* ---------------------------------------------------------------- counter-based RNG */

/* Stream tags: different uses of one seed never share Philox keys. */
enum { DS__TAG_INITIAL = 0x49430001u, DS__TAG_DELAY = 0x444c0001u, DS__TAG_NOISE = 0x4e5a0001u };

/* Four 32-bit words of Philox4x32-10 for counter (c0, c1, c2, c3) under (seed, tag). */
void ds__philox(uint64_t seed, uint32_t tag, const uint32_t ctr[4], uint32_t out[4]);
/* Two uniforms in the open interval (0, 1) with 53 random bits each. */
void ds__uniform2(uint64_t seed, uint32_t tag, const uint32_t ctr[4], double u[2]);

/* ---------------------------------------------------------------- normal distribution */

double ds__norm_cdf(double x); /* Phi(x) */
double ds__norm_sf(double x);  /* 1 - Phi(x), accurate in the upper tail */
double ds__norm_pdf(double x);
double ds__norm_isf(double p); /* x with 1 - Phi(x) = p, p in (0, 1) */

/* ---------------------------------------------------------------- pair stencils and pair sum */

/*
 * The history of agent j is a ring of L slots of (x, y), stored twice (slots s and s + L hold the
 * same value), so the three consecutive slots a stencil reads never wrap. Index k of the step grid
 * lives in slot k mod L. A delay tau = (m + f) dt with m = floor(tau/dt) and f in [0, 1) is
 * interpolated through the indices k-m-2, k-m-1, k-m (nodes -2, -1, 0 relative to k-m), so the
 * stencil of evaluation index k starts at ring position head + off with head = k mod L and
 * off = L - 2 - m, always inside [0, 2L - 3].
 */
typedef struct {
    size_t n;       /* agents */
    size_t L;       /* ring slots */
    size_t npairs;  /* n (n - 1) / 2 */
    int32_t *off;   /* per pair (j < i, row j, i ascending): stencil offset for i <- j */
    double *frac;   /* fraction f for i <- j */
    int32_t *off_t; /* for j <- i when delays are asymmetric; NULL when symmetric */
    double *frac_t;
    size_t *row_start; /* n + 1: first pair index of row j */
    size_t nchunks;    /* fixed by n alone, so sums are grouped identically for any thread count */
    size_t *chunk_row; /* nchunks + 1: rows [chunk_row[c], chunk_row[c + 1]) */
    double *partial;   /* nchunks * n * 2 */
    /* Directed pairs with m = 0, whose stencil reads index k itself (see swarm.c). */
    size_t nshort;
    uint32_t *short_recv; /* receiver */
    uint32_t *short_src;  /* source */
    double *short_w;      /* weight of node 0 */
} ds__pairs;

/* Quadratic Lagrange weights for nodes -2, -1, 0 at position -f. */
static inline void ds__lagrange3(double f, double w[3]) {
    w[0] = -0.5 * f * (1.0 - f);
    w[1] = f * (2.0 - f);
    w[2] = 0.5 * (1.0 - f) * (2.0 - f);
}

/* Ring slots needed for a largest delay tau_max at step dt. */
size_t ds__ring_slots(double tau_max, double dt);
/* Fills pp from a delay function; tau(ctx, i, j) is the delay with which i receives from j.
 * Sets pp->L = ds__ring_slots(largest delay, dt). Delays must be finite and >= 0. */
ds_status ds__pairs_init(ds__pairs *pp, size_t n, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx);
void ds__pairs_release(ds__pairs *pp);
/* Bytes ds__pairs_init allocates. */
size_t ds__pairs_bytes(size_t n, int symmetric);

/* out[2i..2i+1] = sum_{j != i} r_j(t_k - tau_ij), from the ring hist (n * 4L doubles). */
void ds__pairsum(ds__pairs *pp, const double *hist, size_t head, double *out, int threads);

/* The plain reference: per pair, stencil from tau and modulo indexing of absolute index k. */
void ds__pairsum_ref(size_t n, const double *tau, double dt, const double *hist, size_t L,
                     uint64_t k, double *out);

#endif /* DS_INTERNAL_H */
