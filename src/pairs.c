/*
 * pairs.c - the delayed pair sum, the hot loop of everything: per-pair stencils computed once,
 * the production kernel, and the plain reference kernel that tests and benchmarks compare with.
 *
 * Production kernel: pairs are visited once each (j < i), row j outermost, so agent j's history
 * window stays in cache while the receivers' sums stream; the stencil (offset and fraction) of
 * the pair is read once and serves both directions when delays are symmetric. Rows are grouped
 * in chunks fixed by n alone, each with its own partial sums reduced in chunk order, so the
 * result is bit-identical for any number of threads.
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

static size_t nchunks_for(size_t n, size_t npairs) {
    /* Enough pairs per chunk that the reduction (nchunks * n per step) stays small. */
    size_t c = npairs / 32768;
    (void)n;
    if (c < 1)
        c = 1;
    if (c > 16)
        c = 16;
    return c;
}

size_t ds__pairs_bytes(size_t n, int symmetric) {
    size_t np = n * (n - 1) / 2;
    size_t per = sizeof(int32_t) + sizeof(double);
    size_t b = np * per * (symmetric ? 1 : 2);
    b += (n + 1) * sizeof(size_t) + 17 * sizeof(size_t);
    b += nchunks_for(n, np) * n * 2 * sizeof(double);
    return b;
}

void ds__pairs_release(ds__pairs *pp) {
    if (!pp)
        return;
    free(pp->off);
    free(pp->frac);
    free(pp->off_t);
    free(pp->frac_t);
    free(pp->row_start);
    free(pp->chunk_row);
    free(pp->partial);
    free(pp->short_recv);
    free(pp->short_src);
    free(pp->short_w);
    memset(pp, 0, sizeof *pp);
}

/* Integer part m = floor(tau/dt), kept in off until the ring length is known, and fraction. */
static void stencil(double tau, double dt, int32_t *m_out, double *frac, int *is_short) {
    double s = tau / dt;
    double m = floor(s);
    *frac = s - m;
    *m_out = (int32_t)m;
    *is_short = m == 0.0;
}

static ds_status add_short(ds__pairs *pp, size_t *cap, size_t recv, size_t src, double f) {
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
    ds__lagrange3(f, w);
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
    int32_t mmax = 0;
    memset(pp, 0, sizeof *pp);
    pp->n = n;
    pp->npairs = n * (n - 1) / 2;
    size_t np = pp->npairs ? pp->npairs : 1;
    pp->off = malloc(np * sizeof *pp->off);
    pp->frac = malloc(np * sizeof *pp->frac);
    pp->row_start = malloc((n + 1) * sizeof *pp->row_start);
    if (!pp->off || !pp->frac || !pp->row_start)
        goto cleanup;
    if (!symmetric) {
        pp->off_t = malloc(np * sizeof *pp->off_t);
        pp->frac_t = malloc(np * sizeof *pp->frac_t);
        if (!pp->off_t || !pp->frac_t)
            goto cleanup;
    }
    size_t p = 0;
    for (size_t j = 0; j < n; j++) {
        pp->row_start[j] = p;
        for (size_t i = j + 1; i < n; i++, p++) {
            int sh;
            stencil(tau(ctx, i, j), dt, &pp->off[p], &pp->frac[p], &sh);
            mmax = pp->off[p] > mmax ? pp->off[p] : mmax;
            if (sh && (st = add_short(pp, &cap, i, j, pp->frac[p])) != DS_OK)
                goto cleanup;
            if (!symmetric) {
                stencil(tau(ctx, j, i), dt, &pp->off_t[p], &pp->frac_t[p], &sh);
                mmax = pp->off_t[p] > mmax ? pp->off_t[p] : mmax;
                if (sh && (st = add_short(pp, &cap, j, i, pp->frac_t[p])) != DS_OK)
                    goto cleanup;
            } else if (sh && (st = add_short(pp, &cap, j, i, pp->frac[p])) != DS_OK) {
                goto cleanup;
            }
        }
    }
    pp->row_start[n] = p;
    /* Now that the largest delay is known, turn m into the ring offset L - 2 - m. */
    pp->L = (size_t)mmax + 3;
    for (size_t q = 0; q < pp->npairs; q++) {
        pp->off[q] = (int32_t)pp->L - 2 - pp->off[q];
        if (pp->off_t)
            pp->off_t[q] = (int32_t)pp->L - 2 - pp->off_t[q];
    }
    st = DS_ERR_NOMEM;
    pp->nchunks = nchunks_for(n, pp->npairs);
    pp->chunk_row = malloc((pp->nchunks + 1) * sizeof *pp->chunk_row);
    pp->partial = malloc(pp->nchunks * n * 2 * sizeof *pp->partial);
    if (!pp->chunk_row || !pp->partial)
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

/* Rows [r0, r1) into acc (n * 2, zeroed here). */
static void rows_sum(const ds__pairs *pp, const double *hist, size_t head, size_t r0, size_t r1,
                     double *acc) {
    const size_t n = pp->n, stride = 4 * pp->L;
    memset(acc, 0, n * 2 * sizeof *acc);
    for (size_t j = r0; j < r1; j++) {
        const double *hj = hist + j * stride + 2 * head;
        const size_t p0 = pp->row_start[j];
        const int32_t *off = pp->off + p0;
        const double *frac = pp->frac + p0;
        const int32_t *offt = pp->off_t ? pp->off_t + p0 : off;
        const double *fract = pp->frac_t ? pp->frac_t + p0 : frac;
        double *ai = acc + 2 * (j + 1);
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
            const double *b = hist + (j + 1 + q) * stride + 2 * head + 2 * offt[q];
            sx += v0 * b[0] + v1 * b[2] + v2 * b[4];
            sy += v0 * b[1] + v1 * b[3] + v2 * b[5];
        }
        acc[2 * j] += sx;
        acc[2 * j + 1] += sy;
    }
}

void ds__pairsum(ds__pairs *pp, const double *hist, size_t head, double *out, int threads) {
    const size_t n = pp->n, nc = pp->nchunks;
    if (nc == 1) {
        rows_sum(pp, hist, head, 0, n, out);
        return;
    }
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > (int)nc)
        nt = (int)nc;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1)
#else
    (void)threads;
#endif
    for (size_t c = 0; c < nc; c++)
        rows_sum(pp, hist, head, pp->chunk_row[c], pp->chunk_row[c + 1], pp->partial + c * n * 2);
    for (size_t q = 0; q < 2 * n; q++) {
        double s = 0.0;
        for (size_t c = 0; c < nc; c++)
            s += pp->partial[c * n * 2 + q];
        out[q] = s;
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
