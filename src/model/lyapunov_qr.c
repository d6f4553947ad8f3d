/*
 * lyapunov_qr.c - the QR of the tangent copies (lyapunov.h): the Cholesky factor of their Gram
 * matrix in one pass over memory, Q = U R^-1 in a second only where the copies' conditioning asks
 * for it (ds__lyap_qr), modified Gram-Schmidt where Cholesky loses accuracy. Serial and in a fixed
 * order: the same bits for any thread count. The Gram matrix's and the transform's passes have
 * AVX2 versions (several dot products or columns' elements in registers at once) that perform the
 * portable loops' operations in their order per output, so the same bits (tests/test_lyapunov.c,
 * 5); taken where the CPU has AVX2 and the kernels' path is not forced to the portable one.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "lyapunov.h"

#include <math.h>
#include <string.h>

/* The inner product of two copies' discretised states (the header's). */
static double dot(const struct ds__lyap *ly, size_t a, size_t b) {
    const size_t n = ly->n, n2 = 2 * n, L = ly->L;
    const double *ra = ly->r + a * n2, *rb = ly->r + b * n2;
    const double *va = ly->v + a * n2, *vb = ly->v + b * n2;
    double now = 0.0, past = 0.0;
    for (size_t e = 0; e < n2; e++)
        now += ra[e] * rb[e] + va[e] * vb[e];
    for (size_t q = 0; q < n; q++) {
        const double *ha = ly->hist + a * ly->hlen + q * 4 * L;
        const double *hb = ly->hist + b * ly->hlen + q * 4 * L;
        for (size_t e = 0; e < 2 * L; e++) /* the L distinct slots (each is stored twice) */
            past += ha[e] * hb[e];
    }
    return now + past / (double)L;
}

/* Copy a += f copy b, every part of it. */
static void axpy(struct ds__lyap *ly, size_t a, double f, size_t b) {
    const size_t n2 = 2 * ly->n;
    double *pa[5] = {ly->hist + a * ly->hlen, ly->r + a * n2, ly->v + a * n2, ly->D + a * n2,
                     ly->block + a * ly->blen};
    const double *pb[5] = {ly->hist + b * ly->hlen, ly->r + b * n2, ly->v + b * n2, ly->D + b * n2,
                           ly->block + b * ly->blen};
    const size_t len[5] = {ly->hlen, n2, n2, n2, ly->blen};
    for (int p = 0; p < 5; p++)
        for (size_t e = 0; e < len[p]; e++)
            pa[p][e] += f * pb[p][e];
}

static void scale(struct ds__lyap *ly, size_t a, double f) {
    const size_t n2 = 2 * ly->n;
    double *pa[5] = {ly->hist + a * ly->hlen, ly->r + a * n2, ly->v + a * n2, ly->D + a * n2,
                     ly->block + a * ly->blen};
    const size_t len[5] = {ly->hlen, n2, n2, n2, ly->blen};
    for (int p = 0; p < 5; p++)
        for (size_t e = 0; e < len[p]; e++)
            pa[p][e] *= f;
}

/* Modified Gram-Schmidt of the copies; logn[c] = log of column c's norm before its scaling
 * (the diagonal of R). A column that vanished (norm 0 or not finite) gives -inf or NaN. */
void ds__lyap_mgs(struct ds__lyap *ly, double *logn) {
    for (size_t c = 0; c < ly->K; c++) {
        for (size_t b = 0; b < c; b++)
            axpy(ly, c, -dot(ly, c, b), b);
        const double nrm = sqrt(dot(ly, c, c));
        logn[c] = log(nrm);
        if (nrm > 0.0 && isfinite(nrm))
            scale(ly, c, 1.0 / nrm);
    }
}

/* ---------------------------------------------------------------- Cholesky QR */

/* Elements of one chunk of a pass: the K columns' chunks (K x 4 KB for the Gram's dot products
 * and the transform's updates) stay in the first-level cache. Fixed, so the bits are too. */
enum { CHUNK = 512 };

/* sum x[e] y[e], e < m, in four interleaved partial sums (vectorisable without reassociation). */
static double dot4(const double *x, const double *y, size_t m) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    size_t e = 0;
    for (; e + 4 <= m; e += 4)
        for (int l = 0; l < 4; l++)
            s[l] += x[e + l] * y[e + l];
    for (; e < m; e++)
        s[0] += x[e] * y[e];
    return (s[0] + s[1]) + (s[2] + s[3]);
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define QR_AVX2_BUILD 1
#define QR_AVX2 __attribute__((target("avx2")))

/* dot4 of each of nx <= 2 arrays x[i] with each of up to four arrays y[j], j < nb, at once: pair
 * (i, j)'s four partial sums are the lanes of s[i][j] (lane l: the elements e = l mod 4, in
 * order), its tail in lane 0, then (s0 + s1) + (s2 + s3) into out[4 i + j]: dot4's operations, so
 * its bits. The eight independent sums hide the addition's latency that bounds one dot product
 * (one chain per lane), and each load serves up to four products. */
QR_AVX2 static void dot4_x8(const double *const *x, size_t nx, const double *const *y, size_t nb,
                            size_t m, double *out) {
    if (nx == 1 && nb == 1) { /* one product (K = 1, the last of an odd K): dot4 itself */
        out[0] = dot4(x[0], y[0], m);
        return;
    }
    __m256d s[2][4];
    const double *yy[4], *xx[2] = {x[0], x[nx > 1 ? 1 : 0]};
    for (size_t j = 0; j < 4; j++) {
        s[0][j] = s[1][j] = _mm256_setzero_pd();
        yy[j] = y[j < nb ? j : 0];
    }
    size_t e = 0;
    for (; e + 4 <= m; e += 4) {
        const __m256d x0 = _mm256_loadu_pd(xx[0] + e), x1 = _mm256_loadu_pd(xx[1] + e);
        for (int j = 0; j < 4; j++) {
            const __m256d yv = _mm256_loadu_pd(yy[j] + e);
            s[0][j] = _mm256_add_pd(s[0][j], _mm256_mul_pd(x0, yv));
            s[1][j] = _mm256_add_pd(s[1][j], _mm256_mul_pd(x1, yv));
        }
    }
    for (size_t i = 0; i < nx; i++)
        for (size_t j = 0; j < nb; j++) {
            double t[4];
            _mm256_storeu_pd(t, s[i][j]);
            for (size_t f = e; f < m; f++)
                t[0] += xx[i][f] * yy[j][f];
            out[4 * i + j] = (t[0] + t[1]) + (t[2] + t[3]);
        }
}

/* gram_part (below) with dot4_x8: columns a, a + 1 against the columns b >= a four at a time (the
 * pair (a + 1, a) computed and dropped). */
QR_AVX2 static void gram_part_avx2(double *G, size_t K, const double *base, size_t stride,
                                   size_t len) {
    for (size_t e0 = 0; e0 < len; e0 += CHUNK) {
        const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;
        for (size_t a = 0; a < K; a += 2) {
            const size_t nx = K - a < 2 ? K - a : 2;
            const double *x[2] = {base + a * stride + e0, base + (a + nx - 1) * stride + e0};
            for (size_t b0 = a; b0 < K; b0 += 4) {
                const size_t nb = K - b0 < 4 ? K - b0 : 4;
                const double *y[4];
                double out[8];
                for (size_t j = 0; j < nb; j++)
                    y[j] = base + (b0 + j) * stride + e0;
                dot4_x8(x, nx, y, nb, m, out);
                for (size_t i = 0; i < nx; i++)
                    for (size_t j = 0; j < nb; j++)
                        if (b0 + j >= a + i)
                            G[(a + i) * K + b0 + j] += out[4 * i + j];
            }
        }
    }
}

/* Column c of one chunk (m elements at y) of transform_part: each element minus f_b q_b for b < c
 * in increasing b, then times inv, kept in registers between the b (the same operations in the
 * same order per element, so the same bits), 16 elements (four independent chains) at a time;
 * stored at y and, dup > 0, at y + dup too. */
QR_AVX2 static void column_avx2(const double *R, size_t K, size_t c, double inv, double *y,
                                const double *const *q, size_t m, size_t dup) {
    const __m256d iv = _mm256_set1_pd(inv);
    size_t e = 0;
    for (; e + 16 <= m; e += 16) {
        __m256d t[4];
        for (int l = 0; l < 4; l++)
            t[l] = _mm256_loadu_pd(y + e + 4 * l);
        for (size_t b = 0; b < c; b++) {
            const __m256d f = _mm256_set1_pd(R[b * K + c]);
            for (int l = 0; l < 4; l++)
                t[l] = _mm256_sub_pd(t[l], _mm256_mul_pd(f, _mm256_loadu_pd(q[b] + e + 4 * l)));
        }
        for (int l = 0; l < 4; l++) {
            t[l] = _mm256_mul_pd(t[l], iv);
            _mm256_storeu_pd(y + e + 4 * l, t[l]);
            if (dup)
                _mm256_storeu_pd(y + dup + e + 4 * l, t[l]);
        }
    }
    for (; e < m; e++) {
        double t = y[e];
        for (size_t b = 0; b < c; b++)
            t -= R[b * K + c] * q[b][e];
        y[e] = t * inv;
        if (dup)
            y[dup + e] = y[e];
    }
}

/* transform_part (below) with column_avx2. */
QR_AVX2 static void transform_part_avx2(const double *R, const double *inv, size_t K, double *base,
                                        size_t stride, size_t len, size_t dup) {
    enum { KMAX = 64 };
    const double *q[KMAX];
    for (size_t e0 = 0; e0 < len; e0 += CHUNK) {
        const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;
        for (size_t c = 0; c < K; c++) {
            if (c < KMAX)
                q[c] = base + c * stride + e0;
            column_avx2(R, K, c, inv[c], base + c * stride + e0, q, m, dup);
        }
    }
}

/* Whether the passes take their AVX2 versions (same bits): where the CPU has AVX2 and the
 * kernels' path is not forced to the portable one (K <= 64: transform_part_avx2's table). */
static int use_avx2(size_t K) {
    return K <= 64 && ds__cpu_step_isa_supported(DS__ISA_AVX2) && ds__cpu_isa() != DS__ISA_SCALAR;
}
#endif

/* G[a K + b] += the dot products (b >= a) of the K arrays base + c stride over [0, len). */
static void gram_part(double *G, size_t K, const double *base, size_t stride, size_t len) {
#ifdef QR_AVX2_BUILD
    if (use_avx2(K)) {
        gram_part_avx2(G, K, base, stride, len);
        return;
    }
#endif
    for (size_t e0 = 0; e0 < len; e0 += CHUNK) {
        const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;
        for (size_t a = 0; a < K; a++)
            for (size_t b = a; b < K; b++)
                G[a * K + b] += dot4(base + a * stride + e0, base + b * stride + e0, m);
    }
}

/* Q = U R^-1 on the K arrays base + c stride over [0, len): column c minus R[b][c] q_b for
 * b < c, times 1 / R[c][c] (inv), in place, chunk by chunk; dup > 0: each result stored at
 * dup past it too (the ring's second copy of a slot). */
static void transform_part(const double *R, const double *inv, size_t K, double *base,
                           size_t stride, size_t len, size_t dup) {
#ifdef QR_AVX2_BUILD
    if (use_avx2(K)) {
        transform_part_avx2(R, inv, K, base, stride, len, dup);
        return;
    }
#endif
    for (size_t e0 = 0; e0 < len; e0 += CHUNK) {
        const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;
        for (size_t c = 0; c < K; c++) {
            double *y = base + c * stride + e0;
            for (size_t b = 0; b < c; b++) {
                const double *q = base + b * stride + e0, f = R[b * K + c];
                for (size_t e = 0; e < m; e++)
                    y[e] -= f * q[e];
            }
            for (size_t e = 0; e < m; e++)
                y[e] *= inv[c];
            if (dup)
                memcpy(y + dup, y, m * sizeof *y);
        }
    }
}

/* Gh += the Gram matrix (upper triangle) of the ring's slots of the step indices (a, b], b - a <= L
 * (index i in slot i mod L; indices before the start are the ring's constant past). */
static void ring_part(const struct ds__lyap *ly, double *Gh, int64_t a, int64_t b) {
    const size_t L = ly->L, K = ly->K;
    if (b <= a)
        return;
    const size_t s0 = (size_t)(((a + 1) % (int64_t)L + (int64_t)L) % (int64_t)L);
    const size_t len = (size_t)(b - a), n1 = len < L - s0 ? len : L - s0;
    for (size_t q = 0; q < ly->n; q++) {
        const double *h = ly->hist + q * 4 * L;
        gram_part(Gh, K, h + 2 * s0, ly->hlen, 2 * n1);
        if (len > n1)
            gram_part(Gh, K, h, ly->hlen, 2 * (len - n1));
    }
}

/* The ring's Gram matrix at QR j (step k = k0 + j every; the ring holds the indices (k - L, k])
 * into Gh: where every < L, the block Gram of the slots written in QR j's interval is computed
 * and kept, and the ring's is the sum of the kept blocks that lie wholly in the ring and were
 * computed since the copies were last changed by a QR (ly->valid), plus the rest of the ring
 * directly: of the L slots about every to 2 every are read, not L. Else (or ly->full_gram) one
 * pass over the L slots. */
static void ring_gram(struct ds__lyap *ly, double *Gh, uint64_t j) {
    const size_t K = ly->K, L = ly->L, e = (size_t)ly->every;
    const int64_t k = (int64_t)(ly->k0 + j * ly->every);
    memset(Gh, 0, K * K * sizeof *Gh);
    if (!ly->nbk || ly->full_gram) {
        ring_part(ly, Gh, k - (int64_t)L, k);
        return;
    }
    double *B = ly->gblk + (size_t)(j % ly->nbk) * K * K;
    memset(B, 0, K * K * sizeof *B);
    ring_part(ly, B, k - (int64_t)e, k);
    const uint64_t fit = L / e; /* blocks wholly in the ring: j + 1 - fit .. j */
    uint64_t lo = j + 1 > fit ? j + 1 - fit : 1;
    if (lo < ly->valid)
        lo = ly->valid;
    ring_part(ly, Gh, k - (int64_t)L, (int64_t)(ly->k0 + (lo - 1) * ly->every));
    for (uint64_t b = lo; b <= j; b++) {
        const double *Bb = ly->gblk + (size_t)(b % ly->nbk) * K * K;
        for (size_t x = 0; x < K * K; x++)
            Gh[x] += Bb[x];
    }
}

/* The Gram matrix of the copies (upper triangle) at QR j into G, using Gh (K x K) for the ring's
 * part. */
static void gram(struct ds__lyap *ly, double *G, double *Gh, uint64_t j) {
    const size_t K = ly->K, n2 = 2 * ly->n, L = ly->L;
    memset(G, 0, K * K * sizeof *G);
    gram_part(G, K, ly->r, n2, n2);
    gram_part(G, K, ly->v, n2, n2);
    ring_gram(ly, Gh, j);
    for (size_t e = 0; e < K * K; e++)
        G[e] += Gh[e] / (double)L;
}

/* G's Cholesky factor R (upper, in place); 0 where a pivot falls below 1e-8 of its column's
 * squared norm: the pivot's relative rounding error is about 1e-16 times that ratio's inverse,
 * so R keeps at least 8 digits (1e-8 in a log of R per interval). *worst: the smallest ratio. */
static int cholesky(double *G, size_t K, double *worst) {
    *worst = 1.0;
    for (size_t c = 0; c < K; c++) {
        const double norm2 = G[c * K + c];
        double d = norm2;
        for (size_t b = 0; b < c; b++)
            d -= G[b * K + c] * G[b * K + c];
        if (!(d > 1e-8 * norm2) || !isfinite(d))
            return 0;
        *worst = fmin(*worst, d / norm2);
        const double rc = sqrt(d);
        G[c * K + c] = rc;
        for (size_t j = c + 1; j < K; j++) {
            double x = G[c * K + j];
            for (size_t b = 0; b < c; b++)
                x -= G[b * K + c] * G[b * K + j];
            G[c * K + j] = x / rc;
        }
    }
    return 1;
}

/* The smallest pivot ratio that leaves the copies as they are: R's relative rounding error is then
 * at most about 1e-16 / 1e-2 = 1e-14 (cholesky's); and the largest |log R_cc|: 50, so the copies'
 * norms stay within e^+-50 (about 1e+-22) of 1 and the Gram's entries, their products, within
 * 1e+-44, far from overflow and from the subnormals (1e-308). */
#define KEEP_RATIO 1e-2
#define KEEP_LOG 50.0

void ds__lyap_qr(struct ds__lyap *ly, double *logn) {
    const size_t K = ly->K, n2 = 2 * ly->n, L = ly->L;
    double *G = ly->gram, *Gh = G + K * K, *inv = Gh + K * K, worst;
    const uint64_t j = ++ly->nqr;
    gram(ly, G, Gh, j);
    if (!cholesky(G, K, &worst)) {
        ds__lyap_mgs(ly, logn); /* the logs of R since the last orthonormalisation */
        ly->transforms++;
        ly->valid = j + 1; /* every slot changed: no block Gram holds */
        for (size_t c = 0; c < K; c++) {
            logn[c] -= ly->rlog[c];
            ly->rlog[c] = 0.0;
        }
        return;
    }
    int keep = !ly->always && worst >= KEEP_RATIO;
    for (size_t c = 0; c < K; c++) {
        const double lr = log(G[c * K + c]);
        logn[c] = lr - ly->rlog[c]; /* R_i's diagonal: R_cum(i)'s over R_cum(i - 1)'s */
        keep &= fabs(lr) <= KEEP_LOG;
        inv[c] = 1.0 / G[c * K + c];
    }
    if (keep) { /* still well conditioned: the copies as they are, R_cum(i) remembered */
        for (size_t c = 0; c < K; c++)
            ly->rlog[c] = log(G[c * K + c]);
        return;
    }
    for (size_t c = 0; c < K; c++)
        ly->rlog[c] = 0.0;
    ly->transforms++;
    ly->valid = j + 1;
    transform_part(G, inv, K, ly->r, n2, n2, 0);
    transform_part(G, inv, K, ly->v, n2, n2, 0);
    transform_part(G, inv, K, ly->D, n2, n2, 0);
    transform_part(G, inv, K, ly->block, ly->blen, ly->blen, 0);
    for (size_t q = 0; q < ly->n; q++) /* each slot's second copy 2 L doubles on */
        transform_part(G, inv, K, ly->hist + q * 4 * L, ly->hlen, 2 * L, 2 * L);
}
