/*
 * lyapunov_multi.c - the tangent copies' long pairs four at a time (pairs_multi.c): which copies
 * take that kernel, the groups' rings kept equal to the copies' own, and the groups' block sums
 * handed to each copy's block buffer.
 *
 * Copies 0 .. 4 G - 1 (G = floor(K / 4) groups; the K mod 4 others keep ds__pairs_long) where the
 * four-copy kernel serves the swarm's pairs (all pairs coupled, stored stencils, one process, the
 * fold not streamed: ds__pairs_multi_ok), the pair path is AVX-512F and a group's window (the
 * ring a block's kernel reads, four copies' worth) fits half of a 1 MiB L2: only there was it
 * measured faster than four single-copy calls (docs/benchmarks.md, "The four-copy kernel"; out
 * of L2 it was not). Its portable and AVX2 paths give the same bits and serve the tests. A group's
 * ring mirrors its copies' rings: built whole at the start and after every QR that changed the
 * copies (ds__lyap_multi_sync), and slot by slot after each step (ds__lyap_multi_slot: the
 * committed slot and its second copy L on). The kernel reads only slots committed before a block
 * (internal.h's time blocks), so it sees what each copy's own ring holds, and each copy's block
 * gets ds__pairs_long's bits: the copies, hence the exponents, are those of the single-copy path
 * bit for bit (tests/test_pairs_multi.c). Errors: DS_ERR_NOMEM from ds__lyap_multi_start; nothing
 * else fails.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "lyapunov.h"
#include "pairs_float.h"
#include "pairs_multi.h"

#include <stdlib.h>
#include <string.h>

enum { NC = DS__MULTI_COPIES, NL = DS__MULTI_LANES, BW = 2 * DS__BLOCK };

/* The largest group window (window_bytes) that takes the four-copy kernel: half of a 1 MiB L2.
 * Measured (docs/benchmarks.md, "The four-copy kernel"): at N = 50 (0.38 MB) the kernel took
 * 0.76 - 0.87 of four single-copy calls and the run with 8 copies 0.96 - 0.98 of the single-copy
 * run's time; at N = 150 (1.1 MB, out of L2) 0.89 - 0.99 and 1.03 - 1.05. A group reads four
 * copies' windows: four times a copy's. */
#define MULTI_MAX ((size_t)512 << 10)

static int allow_multi = 1;

void ds__lyap_allow_multi(int on) {
    allow_multi = on;
}

void ds__lyap_multi_sync(struct ds__lyap *ly) {
    const size_t n = ly->n, L = ly->L, ms = ds__multi_stride(L);
    for (size_t g = 0; g < ly->groups; g++)
        for (size_t q = 0; q < n; q++) {
            const double *h[NC];
            for (size_t c = 0; c < NC; c++)
                h[c] = ly->hist + (NC * g + c) * ly->hlen + q * 4 * L;
            double *m = ly->mring + (g * n + q) * ms;
            for (size_t e = 0; e < 2 * L; e++)
                for (size_t c = 0; c < NC; c++) {
                    m[NL * e + 2 * c] = h[c][2 * e];
                    m[NL * e + 2 * c + 1] = h[c][2 * e + 1];
                }
        }
}

/* Agent q's slot in group g: the committed (dr) of its 4 copies, which their step wrote to r as to
 * their rings' slot head. */
static inline void slot_line(const struct ds__lyap *ly, size_t g, size_t q, double line[NL]) {
    for (size_t c = 0; c < NC; c++) {
        const double *r = ly->r + (NC * g + c) * 2 * ly->n + 2 * q;
        line[2 * c] = r[0];
        line[2 * c + 1] = r[1];
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

/* The same with AVX-512F: one 64-byte store per agent and slot (streaming stores, which skip
 * reading the line, measured slower at N = 50, where the group ring stays in the caches). */
__attribute__((target("avx512f"))) static void slot_avx512(struct ds__lyap *ly, size_t g,
                                                           size_t head) {
    const size_t n = ly->n, L = ly->L, ms = ds__multi_stride(L), n2 = 2 * n;
    const double *r = ly->r + NC * g * n2;
    for (size_t q = 0; q < n; q++) {
        const __m256d lo = _mm256_set_m128d(_mm_loadu_pd(r + n2 + 2 * q), _mm_loadu_pd(r + 2 * q));
        const __m256d hi =
            _mm256_set_m128d(_mm_loadu_pd(r + 3 * n2 + 2 * q), _mm_loadu_pd(r + 2 * n2 + 2 * q));
        const __m512d v = _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
        double *m = ly->mring + (g * n + q) * ms;
        _mm512_store_pd(m + NL * head, v);
        _mm512_store_pd(m + NL * (head + L), v);
    }
}
#endif

void ds__lyap_multi_slot(struct ds__lyap *ly, size_t g, size_t head) {
    const size_t n = ly->n, L = ly->L, ms = ds__multi_stride(L);
#if defined(__x86_64__) && defined(__GNUC__)
    if (ds__cpu_isa_supported(DS__ISA_AVX512)) {
        slot_avx512(ly, g, head);
        return;
    }
#endif
    for (size_t q = 0; q < n; q++) {
        double *m = ly->mring + (g * n + q) * ms, line[NL];
        slot_line(ly, g, q, line);
        memcpy(m + NL * head, line, sizeof line);
        memcpy(m + NL * (head + L), line, sizeof line);
    }
}

void ds__lyap_multi_block(ds_swarm *s, struct ds__lyap *ly, size_t g, size_t head0) {
    const size_t n = ly->n, ms = n * ds__multi_stride(ly->L);
    ds__pairs_long_multi(&s->pairs, ly->mring + g * ms, head0, ly->mblock, ly->mscratch,
                         s->p.threads);
    for (size_t c = 0; c < NC; c++) { /* lanes 2 c, 2 c + 1 into copy 4 g + c's block */
        double *blk = ly->block + (NC * g + c) * ly->blen;
        for (size_t i = 0; i < n; i++)
            for (size_t t = 0; t < DS__BLOCK; t++) {
                const double *src = ly->mblock + i * DS__MULTI_BLEN + NL * t + 2 * c;
                blk[BW * i + 2 * t] = src[0];
                blk[BW * i + 2 * t + 1] = src[1];
            }
    }
}

/* Bytes of a group's ring that one block's kernel reads: per agent the slots from the shortest
 * long delay's window to the longest's (m_max - m_min + B + 2 slots of 64 bytes). */
static size_t window_bytes(const ds__pairs *pp) {
    int32_t lo = INT32_MAX, hi = -1;
    for (int d = 0; d < 2; d++) {
        const double *st = d ? pp->s_t : pp->s;
        for (size_t q = 0; st && q < pp->npairs; q++) {
            const int32_t m = (int32_t)st[q];
            if (m >= DS__BLOCK) {
                lo = m < lo ? m : lo;
                hi = m > hi ? m : hi;
            }
        }
    }
    return hi < 0 ? 0 : pp->n * (size_t)(hi - lo + DS__BLOCK + 2) * NL * sizeof(double);
}

static void *alloc64(size_t doubles) {
    return aligned_alloc(64, (doubles * sizeof(double) + 63) & ~(size_t)63);
}

ds_status ds__lyap_multi_start(const ds_swarm *s, struct ds__lyap *ly) {
    ly->groups = 0;
    if (ly->fring || !allow_multi || ly->K < NC || s->p.graph != DS_GRAPH_ALL ||
        !ds__pairs_multi_ok(&s->pairs))
        return DS_OK;
    if (allow_multi < 2 && (ds__cpu_isa() != DS__ISA_AVX512 || window_bytes(&s->pairs) > MULTI_MAX))
        return DS_OK;
    const size_t groups = ly->K / NC;
    ly->mring = alloc64(groups * ly->n * ds__multi_stride(ly->L));
    ly->mblock = alloc64(s->pairs.npad * DS__MULTI_BLEN);
    ly->mscratch = alloc64(ds__pairs_multi_scratch(&s->pairs));
    if (!ly->mring || !ly->mblock || !ly->mscratch)
        return DS_ERR_NOMEM;
    ly->groups = groups;
    ds__lyap_multi_sync(ly);
    return DS_OK;
}

/* ---------------------------------------------------------------- the float kernel */

static int allow_float = 1;

void ds__lyap_allow_float(int on) {
    allow_float = on;
}

void ds__lyap_float_sync(struct ds__lyap *ly) {
    if (ly->fonly) /* the float rings are the copies' history */
        return;
    for (size_t c = 0; c < ly->K; c++)
        ds__float_ring_put(ly->fring + c * ly->fhlen, ly->hist + c * ly->hlen, ly->n * 4 * ly->L);
}

int ds__lyap_float_serves(const ds_swarm *s) {
    return allow_float && s->p.graph == DS_GRAPH_ALL && ds__pairs_float_ok(&s->pairs);
}

ds_status ds__lyap_float_start(const ds_swarm *s, struct ds__lyap *ly) {
    if (!ds__lyap_float_serves(s))
        return DS_OK;
    ly->fhlen = ly->n * 4 * ly->L + 16; /* slack: every window lies inside its agent's 4 L */
    ly->fbuf = ds__pairs_float_buffers(&s->pairs, s->p.threads);
    ly->fring = calloc(ly->K * ly->fhlen, sizeof *ly->fring);
    ly->fscratch = alloc64(ds__pairs_float_scratch(&s->pairs, ly->fbuf));
    if (!ly->fring || !ly->fscratch)
        return DS_ERR_NOMEM;
    ds__lyap_float_sync(ly);
    if (allow_float == 1 && !s->pairs.nshort && !s->pairs.nzero) { /* no kernel reads hist */
        free(ly->hist);
        ly->hist = NULL;
        ly->fonly = 1;
    }
    return DS_OK;
}

void ds__lyap_float_block(const ds_swarm *s, struct ds__lyap *ly, size_t c, size_t head0) {
    ds__pairs_long_float(&s->pairs, ly->fring + c * ly->fhlen, head0, ly->block + c * ly->blen,
                         ly->fscratch, ly->fbuf, s->p.threads);
}
