/*
 * short_tiles.c - window tiles: the short pairs (m < B) of a block of 8 receivers whose delay
 * steps differ within the block, summed 8 lanes at a time with a ring offset per lane.
 *
 * The tiles of pairs.c hold the lanes of one (source, ring offset); when the receivers of a block
 * hear a source through different delay steps m (delays of 4 to 7 steps: about 2.6 lanes per
 * such tile), those tiles are too sparse to pay and the list served. A window tile holds the
 * lanes of one source whose m lie within 5 of each other (pairs.c builds them there, and on
 * AVX-512F also where its one-step tiles would exceed 1 MiB): the source's ring is read as one
 * window of 16 doubles (8 slots of x, y) at the tile's doubled offset `base`, and lane l takes
 * its six values (x, y at nodes -2, -1, 0) at window positions idx_l + 0 .. 5, idx_l = 2 (L - 2 -
 * m_l) - base (even, 0 .. 10). AVX-512F picks them with `permutex2var` from two zmm registers;
 * AVX2 loads each lane's (x, y) pairs and unpacks them (its gathers measured slower than the list).
 * The weights are not stored: each lane keeps its stencil s = tau/dt (8 bytes instead of 24) and
 * the kernel recomputes the Lagrange weights with ds__lagrange3's operations in its order, f = s -
 * floor(s), w = ((-0.5 f)(1 - f), f (2 - f), (0.5 (1 - f))(2 - f)), as `simd_decode` of the long
 * kernel does, so they are the list's weights bit for bit; ds__wtiles_build checks that against the
 * list's stored weights and offsets entry by entry and builds no tiles otherwise. Each lane then
 * performs the list's operations, (w0 h0 + w1 h1) + w2 h2 added to its sum, sources ascending, so
 * the sum is the list's on every path (the portable path keeps the list). Lanes outside a tile's
 * mask keep their sum.
 *
 * Window placement: base = 2 L - 14 - 2 m_lo with m_lo the tile's smallest step, so the window
 * ends at the last value lane m_lo reads (its node 0, y) and never reads past the agent's doubled
 * ring (4 L doubles from hist + 2 head, head < L: at most 2 (L - 1) + 2 L + 1); nor before it, as
 * L = floor(s_max) + 3 + B >= m_lo + 19 makes base >= 24; every lane's first value,
 * 2 (L - 2 - m_hi) >= base, lies inside since m_hi - m_lo <= 5.
 *
 * Memory: 85 bytes per tile (8 stencils, 8 indices, source, base, mask) against 205 for a tile of
 * pairs.c; built only at 4 or more entries per tile (22 bytes per entry at most, within
 * budget.c's 52). Errors: DS_ERR_NOMEM from ds__wtiles_build; everything else cannot fail.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#ifdef _OPENMP
#include <omp.h>
#endif

enum { WSPAN = 5 /* largest m_hi - m_lo in a tile: 2 WSPAN + 6 = 16 doubles */ };

struct ds__wtiles {
    size_t ntiles;
    size_t *start; /* npad / 8 + 1: block q's tiles [start[q], start[q + 1]) */
    int64_t *off;  /* the window's first double from hist + 2 head: source * 4 L + base */
    uint8_t *mask; /* lanes (receivers 8 q + l) in the tile */
    uint8_t *idx;  /* 8 per tile: lane l's first value in the window (0 outside the mask) */
    double *f;     /* 8 per tile, 64-byte aligned: lane l's s - m (0 outside the mask) */
};

/* The stencil through which receiver r hears source c (pairs.c's short_pass: s of pair (j, i),
 * j < i, for receiver i; s_t, or s when symmetric, for receiver j). */
static double stencil(const ds__pairs *pp, size_t r, size_t c) {
    if (c < r)
        return pp->s[pp->row_start[c] + (r - c - 1)];
    const size_t q = pp->row_start[r] + (c - r - 1);
    return pp->s_t ? pp->s_t[q] : pp->s[q];
}

/* Entry e of the list is receiver r's stencil s, bit for bit (weights and offset). */
static int entry_matches(const ds__pairs *pp, size_t e, double s) {
    double w[3];
    const int32_t m = (int32_t)s;
    ds__lagrange3(s - (double)m, w);
    return pp->short_off[e] == 2 * (int64_t)((int32_t)pp->L - 2 - m) &&
           memcmp(w, pp->short_w + 3 * e, sizeof w) == 0;
}

typedef struct {
    size_t cur[8], end[8];
} cursors;

/* One block's tiles from g on (fill: written into wt); returns the next tile, or SIZE_MAX when an
 * entry is not its stencil's (then no tiles). */
static size_t block_pass(const ds__pairs *pp, struct ds__wtiles *wt, size_t q, size_t g, int fill) {
    cursors c;
    for (size_t l = 0; l < 8; l++) {
        const size_t r = 8 * q + l;
        c.cur[l] = r < pp->n ? pp->short_start[r] : 0;
        c.end[l] = r < pp->n ? pp->short_start[r + 1] : 0;
    }
    const int64_t l2 = 2 * (int64_t)pp->L;
    for (;;) {
        uint32_t src = UINT32_MAX;
        for (size_t l = 0; l < 8; l++)
            if (c.cur[l] < c.end[l] && pp->short_src[c.cur[l]] < src)
                src = pp->short_src[c.cur[l]];
        if (src == UINT32_MAX)
            return g;
        unsigned left = 0; /* lanes whose current entry has this source */
        int64_t m[8] = {0};
        for (size_t l = 0; l < 8; l++)
            if (c.cur[l] < c.end[l] && pp->short_src[c.cur[l]] == src) {
                left |= 1u << l;
                m[l] = (l2 - 4 - pp->short_off[c.cur[l]]) / 2;
            }
        while (left) {
            int64_t lo = INT64_MAX;
            for (size_t l = 0; l < 8; l++)
                if ((left >> l & 1) && m[l] < lo)
                    lo = m[l];
            unsigned mask = 0;
            for (size_t l = 0; l < 8; l++)
                if ((left >> l & 1) && m[l] <= lo + WSPAN)
                    mask |= 1u << l;
            left &= ~mask;
            if (fill) {
                const int64_t base = l2 - 14 - 2 * lo; /* >= 24: L >= m_hi + 19 */
                wt->off[g] = (int64_t)src * 2 * l2 + base;
                wt->mask[g] = (uint8_t)mask;
                for (size_t l = 0; l < 8; l++) {
                    const int in = mask >> l & 1;
                    const double s = in ? stencil(pp, 8 * q + l, src) : 0.0;
                    if (in && !entry_matches(pp, c.cur[l], s))
                        return SIZE_MAX;
                    wt->f[8 * g + l] = s - (double)(int32_t)s;
                    wt->idx[8 * g + l] = (uint8_t)(in ? pp->short_off[c.cur[l]] - base : 0);
                }
            }
            g++;
        }
        for (size_t l = 0; l < 8; l++)
            if (c.cur[l] < c.end[l] && pp->short_src[c.cur[l]] == src)
                c.cur[l]++;
    }
}

void ds__wtiles_free(ds__pairs *pp) {
    struct ds__wtiles *wt = pp->wtiles;
    if (!wt)
        return;
    free(wt->start);
    free(wt->off);
    free(wt->mask);
    free(wt->idx);
    free(wt->f);
    free(wt);
    pp->wtiles = NULL;
}

static size_t count(const ds__pairs *pp) {
    size_t g = 0;
    for (size_t q = 0; q < pp->npad / 8; q++)
        g = block_pass(pp, NULL, q, g, 0);
    return g;
}

ds_status ds__wtiles_build(ds__pairs *pp) {
    if (pp->fixed || !pp->nshort || !pp->s || pp->wtiles)
        return DS_OK;
    const size_t nt = count(pp), nq = pp->npad / 8;
    if (4 * nt > pp->nshort) /* under 4 entries per tile: the list (see ds__wtiles_short) */
        return DS_OK;
    struct ds__wtiles *wt = calloc(1, sizeof *wt);
    if (!wt)
        return DS_ERR_NOMEM;
    pp->wtiles = wt;
    wt->ntiles = nt;
    wt->start = malloc((nq + 1) * sizeof *wt->start);
    wt->off = malloc(nt * sizeof *wt->off);
    wt->mask = malloc(nt * sizeof *wt->mask);
    wt->idx = malloc(8 * nt * sizeof *wt->idx);
    wt->f = aligned_alloc(64, 64 * nt);
    if (!wt->start || !wt->off || !wt->mask || !wt->idx || !wt->f) {
        ds__wtiles_free(pp);
        return DS_ERR_NOMEM;
    }
    size_t g = 0;
    for (size_t q = 0; q < nq && g != SIZE_MAX; q++) {
        wt->start[q] = g;
        g = block_pass(pp, wt, q, g, 1);
    }
    wt->start[nq] = g;
    if (g != nt) /* an entry that is not its stencil's (cannot happen with pairs.c's list) */
        ds__wtiles_free(pp);
    return DS_OK;
}

size_t ds__wtiles_count(const ds__pairs *pp) {
    return pp->wtiles ? pp->wtiles->ntiles : 0;
}

typedef void wtiles_fn(const struct ds__wtiles *, const ds__pairs *, const double *, size_t, size_t,
                       double *);

#if defined(__x86_64__) && defined(__GNUC__)

/* Receiver blocks [q0, q1): the 8 lanes' sums in one zmm per component. */
__attribute__((target("avx512f"))) static void tiles_avx512(const struct ds__wtiles *wt,
                                                            const ds__pairs *pp, const double *hh,
                                                            size_t q0, size_t q1, double *out) {
    const size_t n = pp->n;
    const __m512d half = _mm512_set1_pd(0.5), mhalf = _mm512_set1_pd(-0.5);
    const __m512d one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
    const __m512i c1 = _mm512_set1_epi64(1), c2 = _mm512_set1_epi64(2);
    for (size_t q = q0; q < q1; q++) {
        size_t g = wt->start[q];
        const size_t g1 = wt->start[q + 1];
        if (g == g1)
            continue;
        double bx[8] = {0}, by[8] = {0};
        const size_t r0 = 8 * q, nl = n - r0 < 8 ? n - r0 : 8;
        for (size_t l = 0; l < nl; l++) {
            bx[l] = out[2 * (r0 + l)];
            by[l] = out[2 * (r0 + l) + 1];
        }
        __m512d ax = _mm512_loadu_pd(bx), ay = _mm512_loadu_pd(by);
        for (; g < g1; g++) {
            const double *h = hh + wt->off[g];
            const __m512d lo = _mm512_loadu_pd(h), hi = _mm512_loadu_pd(h + 8);
            const __m512i i0 =
                _mm512_cvtepu8_epi64(_mm_loadl_epi64((const void *)(wt->idx + 8 * g)));
            const __m512i i2 = _mm512_add_epi64(i0, c2), i4 = _mm512_add_epi64(i2, c2);
            const __m512d f = _mm512_load_pd(wt->f + 8 * g);
            const __m512d a = _mm512_sub_pd(one, f), b = _mm512_sub_pd(two, f);
            const __m512d w0 = _mm512_mul_pd(_mm512_mul_pd(mhalf, f), a);
            const __m512d w1 = _mm512_mul_pd(f, b);
            const __m512d w2 = _mm512_mul_pd(_mm512_mul_pd(half, a), b);
            const __m512d x0 = _mm512_permutex2var_pd(lo, i0, hi);
            const __m512d x1 = _mm512_permutex2var_pd(lo, i2, hi);
            const __m512d x2 = _mm512_permutex2var_pd(lo, i4, hi);
            const __m512d y0 = _mm512_permutex2var_pd(lo, _mm512_add_epi64(i0, c1), hi);
            const __m512d y1 = _mm512_permutex2var_pd(lo, _mm512_add_epi64(i2, c1), hi);
            const __m512d y2 = _mm512_permutex2var_pd(lo, _mm512_add_epi64(i4, c1), hi);
            const __m512d tx = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(w0, x0), _mm512_mul_pd(w1, x1)), _mm512_mul_pd(w2, x2));
            const __m512d ty = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(w0, y0), _mm512_mul_pd(w1, y1)), _mm512_mul_pd(w2, y2));
            const __mmask8 k = (__mmask8)wt->mask[g];
            ax = _mm512_mask_add_pd(ax, k, ax, tx);
            ay = _mm512_mask_add_pd(ay, k, ay, ty);
        }
        _mm512_storeu_pd(bx, ax);
        _mm512_storeu_pd(by, ay);
        for (size_t l = 0; l < nl; l++) {
            out[2 * (r0 + l)] = bx[l];
            out[2 * (r0 + l) + 1] = by[l];
        }
    }
}

/* Lanes l0 .. l0 + 3's values of node c (x in *x, y in *y): the (x, y) pair of each lane loaded
 * at its own offset, lanes 0 and 2, then 1 and 3, in the halves of two ymm, then unpacked. */
__attribute__((target("avx2"))) static inline void node4(const double *h, const uint8_t *i, int c,
                                                         __m256d *x, __m256d *y) {
    const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(h + i[0] + 2 * c)),
                                           _mm_loadu_pd(h + i[2] + 2 * c), 1);
    const __m256d b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(h + i[1] + 2 * c)),
                                           _mm_loadu_pd(h + i[3] + 2 * c), 1);
    *x = _mm256_unpacklo_pd(a, b);
    *y = _mm256_unpackhi_pd(a, b);
}

/* One tile's four lanes [4 hf, 4 hf + 4) into (ax, ay). */
__attribute__((target("avx2"))) static inline void tile4_avx2(const struct ds__wtiles *wt,
                                                              const double *h, size_t g, int hf,
                                                              __m256d *ax, __m256d *ay) {
    const __m256d half = _mm256_set1_pd(0.5), mhalf = _mm256_set1_pd(-0.5);
    const __m256d one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0);
    const __m256i bits = _mm256_setr_epi64x(1, 2, 4, 8);
    const __m256i km = _mm256_set1_epi64x(wt->mask[g] >> (4 * hf));
    const __m256d k = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(km, bits), bits));
    const uint8_t *i = wt->idx + 8 * g + 4 * hf;
    const __m256d f = _mm256_load_pd(wt->f + 8 * g + 4 * hf);
    const __m256d a = _mm256_sub_pd(one, f), b = _mm256_sub_pd(two, f);
    const __m256d w0 = _mm256_mul_pd(_mm256_mul_pd(mhalf, f), a);
    const __m256d w1 = _mm256_mul_pd(f, b);
    const __m256d w2 = _mm256_mul_pd(_mm256_mul_pd(half, a), b);
    __m256d x0, y0, x1, y1, x2, y2;
    node4(h, i, 0, &x0, &y0);
    node4(h, i, 1, &x1, &y1);
    node4(h, i, 2, &x2, &y2);
    const __m256d tx = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(w0, x0), _mm256_mul_pd(w1, x1)),
                                     _mm256_mul_pd(w2, x2));
    const __m256d ty = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(w0, y0), _mm256_mul_pd(w1, y1)),
                                     _mm256_mul_pd(w2, y2));
    *ax = _mm256_blendv_pd(*ax, _mm256_add_pd(*ax, tx), k);
    *ay = _mm256_blendv_pd(*ay, _mm256_add_pd(*ay, ty), k);
}

/* Receiver blocks [q0, q1): the 8 lanes' sums in two ymm per component. */
__attribute__((target("avx2"))) static void tiles_avx2(const struct ds__wtiles *wt,
                                                       const ds__pairs *pp, const double *hh,
                                                       size_t q0, size_t q1, double *out) {
    const size_t n = pp->n;
    for (size_t q = q0; q < q1; q++) {
        size_t g = wt->start[q];
        const size_t g1 = wt->start[q + 1];
        if (g == g1)
            continue;
        double bx[8] = {0}, by[8] = {0};
        const size_t r0 = 8 * q, nl = n - r0 < 8 ? n - r0 : 8;
        for (size_t l = 0; l < nl; l++) {
            bx[l] = out[2 * (r0 + l)];
            by[l] = out[2 * (r0 + l) + 1];
        }
        __m256d ax0 = _mm256_loadu_pd(bx), ax1 = _mm256_loadu_pd(bx + 4);
        __m256d ay0 = _mm256_loadu_pd(by), ay1 = _mm256_loadu_pd(by + 4);
        for (; g < g1; g++) {
            const double *h = hh + wt->off[g];
            if (wt->mask[g] & 0x0f)
                tile4_avx2(wt, h, g, 0, &ax0, &ay0);
            if (wt->mask[g] & 0xf0)
                tile4_avx2(wt, h, g, 1, &ax1, &ay1);
        }
        _mm256_storeu_pd(bx, ax0);
        _mm256_storeu_pd(bx + 4, ax1);
        _mm256_storeu_pd(by, ay0);
        _mm256_storeu_pd(by + 4, ay1);
        for (size_t l = 0; l < nl; l++) {
            out[2 * (r0 + l)] = bx[l];
            out[2 * (r0 + l) + 1] = by[l];
        }
    }
}

static wtiles_fn *kernel_for(int isa) {
    switch (isa) {
    case DS__ISA_AVX512:
        return tiles_avx512;
    case DS__ISA_AVX2:
        return tiles_avx2;
    default:
        return NULL;
    }
}
#else
static wtiles_fn *kernel_for(int isa) {
    (void)isa;
    return NULL;
}
#endif

int ds__wtiles_short(const ds__pairs *pp, const double *hh, double *out, int threads) {
    wtiles_fn *k = pp->wtiles ? kernel_for(ds__cpu_isa()) : NULL;
    if (!k) /* no window tiles, or the portable path: the list, the same bits */
        return 0;
    const struct ds__wtiles *wt = pp->wtiles;
    const size_t nq = pp->npad / 8;
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > 1 && pp->nshort > 65536) { /* as the list: blocks are independent, bits fixed */
#pragma omp parallel for schedule(static) num_threads(nt)
        for (size_t q = 0; q < nq; q++)
            k(wt, pp, hh, q, q + 1, out);
        return 1;
    }
#else
    (void)threads;
#endif
    k(wt, pp, hh, 0, nq, out);
    return 1;
}
