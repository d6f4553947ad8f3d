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
 *
 * Per pair only s = tau/dt is stored (8 bytes): m = (int32)s and f = s - m are recovered exactly
 * (s >= 0, so truncation is floor and the subtraction is exact), the same bits as storing them.
 */
/* Below this many agents the pair sum uses a plain row kernel (see pairs.c). */
#define DS__SMALL_N 128

typedef struct {
    size_t n;      /* agents */
    size_t npad;   /* n rounded up to a multiple of 8: the SoA accumulators' length */
    size_t L;      /* ring slots */
    size_t npairs; /* n (n - 1) / 2 */
    double *s;     /* per pair (j < i, row j, i ascending): tau_ij / dt; zero padding either side */
    double *s_t;   /* tau_ji / dt when delays are asymmetric; NULL when symmetric */
    size_t *row_start; /* n + 1: first pair index of row j */
    size_t nchunks;    /* fixed by n alone, so sums are grouped identically for any thread count */
    size_t *chunk_row; /* nchunks + 1: rows [chunk_row[c], chunk_row[c + 1]) */
    double *partial;   /* nchunks * 2 * npad: per chunk interleaved (x, y) sums */
    double *lanes;     /* n * 32, 32-byte aligned: the SIMD kernels' row lane sums between tiles */
    /* Small swarms only (n < DS__SMALL_N): the stencils decoded once, ring offset L - 2 - m and
     * fraction f per pair (and for j <- i when asymmetric), for the plain row kernel. */
    int32_t *off_small, *off_small_t;
    double *frac_small, *frac_small_t;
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
 * Sets pp->L = ds__ring_slots(largest delay, dt). Delays must be finite and >= 0. tau is called
 * from several OpenMP threads at once and must be safe for that (a pure function of i, j). */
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

/*
 * Instruction-set paths of the kernel. Every path performs the same floating-point operations in
 * the same order for every output (receiver sums lane-parallel, row sums in 8 lanes i mod 8
 * reduced by a fixed tree), so all paths give identical bits.
 */
enum { DS__ISA_SCALAR = 0, DS__ISA_AVX2 = 1, DS__ISA_AVX512 = 2, DS__ISA_COUNT = 3 };
/* The best path this CPU supports, or the forced one. */
int ds__pairs_isa(void);
/* Tests and benchmarks: force a path (-1: automatic). Returns 0 if the CPU lacks it. */
int ds__pairs_force_isa(int isa);
int ds__pairs_isa_supported(int isa);
const char *ds__pairs_isa_name(int isa);
/* One chunk of rows [r0, r1) into acc (2 * npad, interleaved (x, y), zeroed by the kernel). */
void ds__rows_scalar(const ds__pairs *pp, const double *hist, size_t head, size_t r0, size_t r1,
                     double *acc);
void ds__rows_avx2(const ds__pairs *pp, const double *hist, size_t head, size_t r0, size_t r1,
                   double *acc);
void ds__rows_avx512(const ds__pairs *pp, const double *hist, size_t head, size_t r0, size_t r1,
                     double *acc);

#endif /* DS_INTERNAL_H */
