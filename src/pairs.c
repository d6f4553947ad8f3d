/*
 * pairs.c - the delayed pair sum, the hot loop of everything: per-pair stencils computed once,
 * the dispatch between the kernel's instruction-set paths, the portable path, and the plain
 * reference kernel that tests and benchmarks compare with.
 *
 * Production kernel: pairs are visited once each (j < i), row j outermost, so agent j's history
 * window stays in cache while the receivers' sums stream; the stencil (s = tau/dt) of the pair is
 * read once and serves both directions when delays are symmetric. Rows are grouped in chunks
 * fixed by n alone, each with its own partial sums reduced in chunk order, so the result is
 * bit-identical for any number of threads. Within a chunk the order of operations per output is
 * fixed too (see internal.h): the SIMD paths (pairs_avx2.c, pairs_avx512.c) and the portable path
 * below produce the same bits.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

size_t ds__ring_slots(double tau_max, double dt) {
    return (size_t)floor(tau_max / dt) + 3;
}

static size_t nchunks_for(size_t npairs) {
    /* Enough pairs per chunk that the reduction (nchunks * 2n per step) stays small, and enough
     * chunks that two threads balance to a few percent. */
    size_t c = npairs / 16384;
    if (c < 1)
        c = 1;
    if (c > 64)
        c = 64;
    return c;
}

static size_t pad8(size_t n) {
    return (n + 7) & ~(size_t)7;
}

size_t ds__pairs_bytes(size_t n, int symmetric) {
    size_t np = n * (n - 1) / 2;
    size_t b = (np + 80) * sizeof(double) * (symmetric ? 1 : 2);
    b += (n + 1) * sizeof(size_t) + 65 * sizeof(size_t);
    b += nchunks_for(np) * 2 * pad8(n) * sizeof(double);
    b += n * 32 * sizeof(double);
    return b;
}

void ds__pairs_release(ds__pairs *pp) {
    if (!pp)
        return;
    free(pp->s ? pp->s - 8 : NULL);
    free(pp->s_t ? pp->s_t - 8 : NULL);
    free(pp->row_start);
    free(pp->chunk_row);
    free(pp->partial);
    free(pp->lanes);
    free(pp->short_recv);
    free(pp->short_src);
    free(pp->short_w);
    free(pp->off_small);
    free(pp->off_small_t);
    free(pp->frac_small);
    free(pp->frac_small_t);
    memset(pp, 0, sizeof *pp);
}

/* The kernels decode stencils in blocks of 64 starting at 8-aligned receivers; zeros before and
 * after keep those reads inside the allocation. */
static double *alloc_stencils(size_t np) {
    double *b = calloc(np + 80, sizeof *b);
    return b ? b + 8 : NULL;
}

static ds_status add_short(ds__pairs *pp, size_t *cap, size_t recv, size_t src, double s) {
    if (pp->nshort == *cap) {
        size_t nc = *cap ? 2 * *cap : 16;
        uint32_t *a = realloc(pp->short_recv, nc * sizeof *a);
        if (!a)
            return DS_ERR_NOMEM;
        pp->short_recv = a;
        uint32_t *b = realloc(pp->short_src, nc * sizeof *b);
        if (!b)
            return DS_ERR_NOMEM;
        pp->short_src = b;
        double *w = realloc(pp->short_w, nc * sizeof *w);
        if (!w)
            return DS_ERR_NOMEM;
        pp->short_w = w;
        *cap = nc;
    }
    double w[3];
    ds__lagrange3(s, w); /* m = 0: the fraction is s itself */
    pp->short_recv[pp->nshort] = (uint32_t)recv;
    pp->short_src[pp->nshort] = (uint32_t)src;
    pp->short_w[pp->nshort] = w[2];
    pp->nshort++;
    return DS_OK;
}

ds_status ds__pairs_init(ds__pairs *pp, size_t n, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx) {
    ds_status st = DS_ERR_NOMEM;
    size_t cap = 0;
    double smax = 0.0;
    memset(pp, 0, sizeof *pp);
    pp->n = n;
    pp->npad = pad8(n);
    pp->npairs = n * (n - 1) / 2;
    pp->s = alloc_stencils(pp->npairs);
    pp->row_start = malloc((n + 1) * sizeof *pp->row_start);
    if (!pp->s || !pp->row_start)
        goto cleanup;
    if (!symmetric && !(pp->s_t = alloc_stencils(pp->npairs)))
        goto cleanup;
    size_t p = 0;
    for (size_t j = 0; j < n; j++) {
        pp->row_start[j] = p;
        p += n - 1 - j;
    }
    /* Sampling a delay costs far more than a pair-step (about 0.3 us), so rows are filled in
     * parallel; each stencil depends only on its pair, and the short pairs are listed in a fixed
     * order afterwards. */
#pragma omp parallel for schedule(dynamic, 16)
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1, q = pp->row_start[j]; i < n; i++, q++) {
            pp->s[q] = tau(ctx, i, j) / dt;
            if (!symmetric)
                pp->s_t[q] = tau(ctx, j, i) / dt;
        }
    for (size_t j = 0, q = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++, q++) {
            double s = pp->s[q], s2 = symmetric ? s : pp->s_t[q];
            smax = s > smax ? s : smax;
            smax = s2 > smax ? s2 : smax;
            if (s < 1.0 && (st = add_short(pp, &cap, i, j, s)) != DS_OK)
                goto cleanup;
            if (s2 < 1.0 && (st = add_short(pp, &cap, j, i, s2)) != DS_OK)
                goto cleanup;
        }
    pp->row_start[n] = p;
    pp->L = (size_t)(int32_t)smax + 3;
    if (n < DS__SMALL_N) {
        size_t np1 = pp->npairs ? pp->npairs : 1;
        pp->off_small = malloc(np1 * sizeof *pp->off_small);
        pp->frac_small = malloc(np1 * sizeof *pp->frac_small);
        if (!symmetric) {
            pp->off_small_t = malloc(np1 * sizeof *pp->off_small_t);
            pp->frac_small_t = malloc(np1 * sizeof *pp->frac_small_t);
        }
        st = DS_ERR_NOMEM;
        if (!pp->off_small || !pp->frac_small ||
            (!symmetric && (!pp->off_small_t || !pp->frac_small_t)))
            goto cleanup;
        for (size_t q = 0; q < pp->npairs; q++) {
            int32_t m = (int32_t)pp->s[q];
            pp->off_small[q] = (int32_t)pp->L - 2 - m;
            pp->frac_small[q] = pp->s[q] - (double)m;
            if (!symmetric) {
                m = (int32_t)pp->s_t[q];
                pp->off_small_t[q] = (int32_t)pp->L - 2 - m;
                pp->frac_small_t[q] = pp->s_t[q] - (double)m;
            }
        }
    }
    st = DS_ERR_NOMEM;
    pp->nchunks = nchunks_for(pp->npairs);
    pp->chunk_row = malloc((pp->nchunks + 1) * sizeof *pp->chunk_row);
    pp->partial = malloc(pp->nchunks * 2 * pp->npad * sizeof *pp->partial);
    pp->lanes = aligned_alloc(32, (n * 32 + 4) * sizeof *pp->lanes);
    if (!pp->chunk_row || !pp->partial || !pp->lanes)
        goto cleanup;
    /* Chunk boundaries at equal shares of the pairs (row j holds n - 1 - j of them). */
    pp->chunk_row[0] = 0;
    size_t row = 0;
    for (size_t c = 1; c < pp->nchunks; c++) {
        size_t target = pp->npairs * c / pp->nchunks;
        while (row < n && pp->row_start[row] < target)
            row++;
        pp->chunk_row[c] = row;
    }
    pp->chunk_row[pp->nchunks] = n;
    return DS_OK;
cleanup:
    ds__pairs_release(pp);
    return st;
}

/* ---------------------------------------------------------------- dispatch */

static int forced_isa = -1;

int ds__pairs_isa_supported(int isa) {
    switch (isa) {
    case DS__ISA_SCALAR:
        return 1;
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX2:
        return __builtin_cpu_supports("avx2");
    case DS__ISA_AVX512:
        return __builtin_cpu_supports("avx512f");
#endif
    default:
        return 0;
    }
}

int ds__pairs_force_isa(int isa) {
    if (isa >= 0 && !ds__pairs_isa_supported(isa))
        return 0;
    forced_isa = isa;
    return 1;
}

int ds__pairs_isa(void) {
    if (forced_isa >= 0)
        return forced_isa;
    for (int isa = DS__ISA_COUNT - 1; isa > 0; isa--)
        if (ds__pairs_isa_supported(isa))
            return isa;
    return DS__ISA_SCALAR;
}

const char *ds__pairs_isa_name(int isa) {
    static const char *const names[] = {"portable C", "AVX2", "AVX-512F"};
    return isa >= 0 && isa < DS__ISA_COUNT ? names[isa] : "unknown";
}

/* ---------------------------------------------------------------- portable path */

/* One pair (j, i): both directions, lane l of the row sums. */
static inline void scalar_pair(const ds__pairs *pp, const double *hj, const double *hh,
                               size_t stride, int32_t lm2, const double *s, const double *st,
                               size_t i, double *acc, double *px, double *py) {
    double si = s[i];
    int32_t m = (int32_t)si; /* s >= 0: truncation is floor */
    double f = si - (double)m;
    size_t o = 2 * (size_t)(lm2 - m);
    double w0 = -0.5 * f * (1.0 - f), w1 = f * (2.0 - f), w2 = 0.5 * (1.0 - f) * (2.0 - f);
    const double *a = hj + o;
    acc[2 * i] += w0 * a[0] + w1 * a[2] + w2 * a[4];
    acc[2 * i + 1] += w0 * a[1] + w1 * a[3] + w2 * a[5];
    if (st) {
        si = st[i];
        m = (int32_t)si;
        f = si - (double)m;
        o = 2 * (size_t)(lm2 - m);
        w0 = -0.5 * f * (1.0 - f);
        w1 = f * (2.0 - f);
        w2 = 0.5 * (1.0 - f) * (2.0 - f);
    }
    const double *b = hh + i * stride + o;
    *px += w0 * b[0] + w1 * b[2] + w2 * b[4];
    *py += w0 * b[1] + w1 * b[3] + w2 * b[5];
    (void)pp;
}

void ds__rows_scalar(const ds__pairs *pp, const double *hist, size_t head, size_t r0, size_t r1,
                     double *acc) {
    const size_t n = pp->n, npad = pp->npad, stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    memset(acc, 0, 2 * npad * sizeof *acc);
    const double *hh = hist + 2 * head;
    for (size_t j = r0; j < r1; j++) {
        const double *hj = hh + j * stride;
        /* s[i] is the stencil of pair (j, i), i > j. */
        const double *s = pp->s + pp->row_start[j] - j - 1;
        const double *st = pp->s_t ? pp->s_t + pp->row_start[j] - j - 1 : NULL;
        double px[8] = {0}, py[8] = {0};
        size_t i = j + 1;
        /* Up to the next multiple of 8, then whole blocks whose lanes are compile-time
         * constants, so the eight partial sums stay in registers. */
        for (; i < n && (i & 7); i++)
            scalar_pair(pp, hj, hh, stride, lm2, s, st, i, acc, &px[i & 7], &py[i & 7]);
        for (; i + 8 <= n; i += 8)
            for (int l = 0; l < 8; l++)
                scalar_pair(pp, hj, hh, stride, lm2, s, st, i + (size_t)l, acc, &px[l], &py[l]);
        for (; i < n; i++)
            scalar_pair(pp, hj, hh, stride, lm2, s, st, i, acc, &px[i & 7], &py[i & 7]);
        /* The fixed tree every path reduces its 8 lanes with. */
        double qx[4], qy[4];
        for (int l = 0; l < 4; l++) {
            qx[l] = px[l] + px[l + 4];
            qy[l] = py[l] + py[l + 4];
        }
        acc[2 * j] += (qx[0] + qx[2]) + (qx[1] + qx[3]);
        acc[2 * j + 1] += (qy[0] + qy[2]) + (qy[1] + qy[3]);
    }
}

/*
 * Small swarms (the paper's N = 50 and ensembles of them): rows are too short for the lane
 * blocks and tiles to pay off, so a plain row-outer loop over pre-decoded stencils with one
 * running sum per row does better (measured in docs/benchmarks.md). Chosen by n alone, so the
 * bits still depend only on the input, never on the machine or the thread count.
 */
static void rows_small(const ds__pairs *pp, const double *hist, size_t head, double *out) {
    const size_t n = pp->n, stride = 4 * pp->L;
    memset(out, 0, 2 * n * sizeof *out);
    const double *hh = hist + 2 * head;
    for (size_t j = 0; j < n; j++) {
        const double *hj = hh + j * stride;
        const size_t p0 = pp->row_start[j];
        const int32_t *off = pp->off_small + p0;
        const double *frac = pp->frac_small + p0;
        const int32_t *offt = pp->off_small_t ? pp->off_small_t + p0 : off;
        const double *fract = pp->frac_small_t ? pp->frac_small_t + p0 : frac;
        double *ai = out + 2 * (j + 1);
        double sx = 0.0, sy = 0.0;
        const size_t cnt = n - 1 - j;
        for (size_t q = 0; q < cnt; q++) {
            double f = frac[q];
            double w0 = -0.5 * f * (1.0 - f), w1 = f * (2.0 - f), w2 = 0.5 * (1.0 - f) * (2.0 - f);
            const double *a = hj + 2 * off[q];
            ai[2 * q] += w0 * a[0] + w1 * a[2] + w2 * a[4];
            ai[2 * q + 1] += w0 * a[1] + w1 * a[3] + w2 * a[5];
            double g = fract[q];
            double v0 = -0.5 * g * (1.0 - g), v1 = g * (2.0 - g), v2 = 0.5 * (1.0 - g) * (2.0 - g);
            const double *b = hh + (j + 1 + q) * stride + 2 * offt[q];
            sx += v0 * b[0] + v1 * b[2] + v2 * b[4];
            sy += v0 * b[1] + v1 * b[3] + v2 * b[5];
        }
        out[2 * j] += sx;
        out[2 * j + 1] += sy;
    }
}

typedef void rows_fn(const ds__pairs *, const double *, size_t, size_t, size_t, double *);

static rows_fn *kernel_for(int isa) {
    switch (isa) {
#if defined(__x86_64__) && defined(__GNUC__)
    case DS__ISA_AVX512:
        return ds__rows_avx512;
    case DS__ISA_AVX2:
        return ds__rows_avx2;
#endif
    default:
        return ds__rows_scalar;
    }
}

void ds__pairsum(ds__pairs *pp, const double *hist, size_t head, double *out, int threads) {
    const size_t n = pp->n, nc = pp->nchunks, npad = pp->npad;
    if (n < DS__SMALL_N) {
        rows_small(pp, hist, head, out);
        return;
    }
    rows_fn *rows = kernel_for(ds__pairs_isa());
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > (int)nc)
        nt = (int)nc;
#else
    (void)threads;
#endif
#pragma omp parallel num_threads(nt) if (nt > 1)
    {
#pragma omp for schedule(dynamic, 1)
        for (size_t c = 0; c < nc; c++)
            rows(pp, hist, head, pp->chunk_row[c], pp->chunk_row[c + 1],
                 pp->partial + c * 2 * npad);
            /* Chunk order per output, whichever thread reduces it. */
#pragma omp for schedule(static)
        for (size_t i = 0; i < n; i++) {
            double sx = 0.0, sy = 0.0;
            for (size_t c = 0; c < nc; c++) {
                sx += pp->partial[c * 2 * npad + 2 * i];
                sy += pp->partial[c * 2 * npad + 2 * i + 1];
            }
            out[2 * i] = sx;
            out[2 * i + 1] = sy;
        }
    }
}

void ds__pairsum_ref(size_t n, const double *tau, double dt, const double *hist, size_t L,
                     uint64_t k, double *out) {
    const size_t stride = 4 * L;
    for (size_t i = 0; i < n; i++) {
        double sx = 0.0, sy = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double s = tau[i * n + j] / dt;
            double m = floor(s), f = s - m;
            double w[3];
            ds__lagrange3(f, w);
            for (int node = 0; node < 3; node++) {
                /* Absolute index k - m - 2 + node, taken modulo L in the first copy. */
                int64_t idx = (int64_t)k - (int64_t)m - 2 + node;
                int64_t slot = ((idx % (int64_t)L) + (int64_t)L) % (int64_t)L;
                const double *h = hist + j * stride + 2 * (size_t)slot;
                sx += w[node] * h[0];
                sy += w[node] * h[1];
            }
        }
        out[2 * i] = sx;
        out[2 * i + 1] = sy;
    }
}
