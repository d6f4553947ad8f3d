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
    for (size_t q = 0; q < n && ly->fonly; q++) { /* products of floats: exact in double */
        const float *ha = ly->fring + a * ly->fhlen + q * 4 * L;
        const float *hb = ly->fring + b * ly->fhlen + q * 4 * L;
        for (size_t e = 0; e < 2 * L; e++)
            past += (double)ha[e] * hb[e];
    }
    for (size_t q = 0; q < n && !ly->fonly; q++) {
        const double *ha = ly->hist + a * ly->hlen + q * 4 * L;
        const double *hb = ly->hist + b * ly->hlen + q * 4 * L;
        for (size_t e = 0; e < 2 * L; e++) /* the L distinct slots (each is stored twice) */
            past += ha[e] * hb[e];
    }
    return now + past / (double)L;
}

/* The float rings' part of axpy (f b, or nothing: b = K) and scale (times g): each value in
 * double, then rounded. */
static void ring_update(struct ds__lyap *ly, size_t a, double g, double f, size_t b) {
    float *pa = ly->fring + a * ly->fhlen;
    const float *pb = ly->fring + (b < ly->K ? b : a) * ly->fhlen;
    const size_t len = ly->n * 4 * ly->L;
    for (size_t e = 0; e < len; e++)
        pa[e] = (float)(b < ly->K ? pa[e] + f * pb[e] : pa[e] * g);
}

/* Copy a += f copy b, every part of it. */
static void axpy(struct ds__lyap *ly, size_t a, double f, size_t b) {
    const size_t n2 = 2 * ly->n;
    if (ly->fonly)
        ring_update(ly, a, 1.0, f, b);
    double *pa[5] = {ly->fonly ? NULL : ly->hist + a * ly->hlen, ly->r + a * n2, ly->v + a * n2,
                     ly->D + a * n2, ly->block + a * ly->blen};
    const double *pb[5] = {ly->fonly ? NULL : ly->hist + b * ly->hlen, ly->r + b * n2,
                           ly->v + b * n2, ly->D + b * n2, ly->block + b * ly->blen};
    const size_t len[5] = {ly->fonly ? 0 : ly->hlen, n2, n2, n2, ly->blen};
    for (int p = 0; p < 5; p++)
        for (size_t e = 0; e < len[p]; e++)
            pa[p][e] += f * pb[p][e];
}

static void scale(struct ds__lyap *ly, size_t a, double f) {
    const size_t n2 = 2 * ly->n;
    if (ly->fonly)
        ring_update(ly, a, f, 0.0, ly->K);
    double *pa[5] = {ly->fonly ? NULL : ly->hist + a * ly->hlen, ly->r + a * n2, ly->v + a * n2,
                     ly->D + a * n2, ly->block + a * ly->blen};
    const size_t len[5] = {ly->fonly ? 0 : ly->hlen, n2, n2, n2, ly->blen};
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

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define QR_AVX2_BUILD 1
#define QR_AVX2 __attribute__((target("avx2")))
#define QR_AI QR_AVX2 static inline __attribute__((always_inline))

/* Four elements at p as doubles; four doubles into p (rounded to float: as C's conversion). */
QR_AI __m256d ld4_d(const double *p) {
    return _mm256_loadu_pd(p);
}
QR_AI __m256d ld4_f(const float *p) {
    return _mm256_cvtps_pd(_mm_loadu_ps(p));
}
QR_AI void st4_d(double *p, __m256d v) {
    _mm256_storeu_pd(p, v);
}
QR_AI void st4_f(float *p, __m256d v) {
    _mm_storeu_ps(p, _mm256_cvtpd_ps(v));
}

/* The mask of the first r < 4 lanes (the tail's loads: the other lanes read as 0, and 0 x 0
 * added to a lane leaves it, which is never -0: a sum from +0 is -0 only if both terms are). */
QR_AI __m256i first_lanes(size_t r) {
    return _mm256_setr_epi64x(r > 0 ? -1 : 0, r > 1 ? -1 : 0, r > 2 ? -1 : 0, 0);
}

/* The ring's Gram (ring_part, below) on AVX2: one tile (columns xx[0], xx[1] against yy[j],
 * j < nb) over m elements of one agent's segment, element e into lane e mod 4 of its sum, the
 * eight sums' lanes kept in acc (acc[4 (4 i + j) + l]) from agent to agent. Inlined with a
 * constant nb (tile's switch), so that the sums stay in registers within the segment. */
QR_AI void tile_step(const double *const *xx, const double *const *yy, size_t nb, size_t e,
                     __m256i k, int masked, __m256d s[2][4]) {
    const __m256d x0 = masked ? _mm256_maskload_pd(xx[0] + e, k) : _mm256_loadu_pd(xx[0] + e);
    const __m256d x1 = masked ? _mm256_maskload_pd(xx[1] + e, k) : _mm256_loadu_pd(xx[1] + e);
    for (size_t j = 0; j < nb; j++) {
        const __m256d yv = masked ? _mm256_maskload_pd(yy[j] + e, k) : _mm256_loadu_pd(yy[j] + e);
        s[0][j] = _mm256_add_pd(s[0][j], _mm256_mul_pd(x0, yv));
        s[1][j] = _mm256_add_pd(s[1][j], _mm256_mul_pd(x1, yv));
    }
}

QR_AI void tile_body(const double *const *xx, const double *const *yy, size_t nb, size_t m,
                     double *acc) {
    __m256d s[2][4];
    for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < nb; j++)
            s[i][j] = _mm256_loadu_pd(acc + 4 * (4 * i + j));
    size_t e = 0;
    for (; e + 4 <= m; e += 4)
        tile_step(xx, yy, nb, e, _mm256_setzero_si256(), 0, s);
    if (e < m)
        tile_step(xx, yy, nb, e, first_lanes(m - e), 1, s);
    for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < nb; j++)
            _mm256_storeu_pd(acc + 4 * (4 * i + j), s[i][j]);
}

QR_AVX2 static void tile(const double *const *xx, const double *const *yy, size_t nb, size_t m,
                         double *acc) {
    if (nb == 1)
        tile_body(xx, yy, 1, m, acc);
    else if (nb == 2)
        tile_body(xx, yy, 2, m, acc);
    else if (nb == 3)
        tile_body(xx, yy, 3, m, acc);
    else
        tile_body(xx, yy, 4, m, acc);
}

/* K = 1: the copy's square over m elements, element e into lane e mod 16 (four independent
 * chains), the lanes kept in acc. */
QR_AVX2 static void lanes16(const double *x, size_t m, double *acc) {
    __m256d s[4];
    for (int v = 0; v < 4; v++)
        s[v] = _mm256_loadu_pd(acc + 4 * v);
    size_t e = 0;
    for (; e + 16 <= m; e += 16)
        for (int v = 0; v < 4; v++) {
            const __m256d xv = _mm256_loadu_pd(x + e + 4 * v);
            s[v] = _mm256_add_pd(s[v], _mm256_mul_pd(xv, xv));
        }
    for (size_t v = 0; e + 4 * v < m; v++) { /* the tail, by masked vectors */
        const size_t r = m - e - 4 * v;
        const __m256d xv = r >= 4 ? _mm256_loadu_pd(x + e + 4 * v)
                                  : _mm256_maskload_pd(x + e + 4 * v, first_lanes(r));
        s[v] = _mm256_add_pd(s[v], _mm256_mul_pd(xv, xv));
    }
    for (int v = 0; v < 4; v++)
        _mm256_storeu_pd(acc + 4 * v, s[v]);
}

/* The transforms are written once over the type T of the arrays they change, SUF naming its
 * functions: _d for double, _f for float (the float rings where they are the whole history,
 * ly->fonly: each value converted to double exactly, computed in double, rounded once). */

/* Column c of one chunk (m elements at y) of transform_part: each element minus f_b q_b for b < c
 * in increasing b, then times inv, kept in registers between the b (the same operations in the
 * same order per element, so the same bits), 16 elements (four independent chains) at a time;
 * stored at y and, dup > 0, at y + dup too. */
#define COLUMN_AVX2_OP(SUF, T)                                                                     \
    QR_AVX2 static void column_avx2##SUF(const double *R, size_t K, size_t c, double inv, T *y,    \
                                         const T *const *q, size_t m, size_t dup) {                \
        const __m256d iv = _mm256_set1_pd(inv);                                                    \
        size_t e = 0;                                                                              \
        for (; e + 16 <= m; e += 16) {                                                             \
            __m256d t[4];                                                                          \
            for (int l = 0; l < 4; l++)                                                            \
                t[l] = ld4##SUF(y + e + 4 * l);                                                    \
            for (size_t b = 0; b < c; b++) {                                                       \
                const __m256d f = _mm256_set1_pd(R[b * K + c]);                                    \
                for (int l = 0; l < 4; l++)                                                        \
                    t[l] = _mm256_sub_pd(t[l], _mm256_mul_pd(f, ld4##SUF(q[b] + e + 4 * l)));      \
            }                                                                                      \
            for (int l = 0; l < 4; l++) {                                                          \
                t[l] = _mm256_mul_pd(t[l], iv);                                                    \
                st4##SUF(y + e + 4 * l, t[l]);                                                     \
                if (dup)                                                                           \
                    st4##SUF(y + dup + e + 4 * l, t[l]);                                           \
            }                                                                                      \
        }                                                                                          \
        for (; e < m; e++) {                                                                       \
            double t = y[e];                                                                       \
            for (size_t b = 0; b < c; b++)                                                         \
                t -= R[b * K + c] * q[b][e];                                                       \
            y[e] = (T)(t * inv);                                                                   \
            if (dup)                                                                               \
                y[dup + e] = y[e];                                                                 \
        }                                                                                          \
    }
COLUMN_AVX2_OP(_d, double)
COLUMN_AVX2_OP(_f, float)

/* transform_part (below) with column_avx2. */
#define TRANSFORM_AVX2_OP(SUF, T)                                                                  \
    QR_AVX2 static void transform_avx2##SUF(const double *R, const double *inv, size_t K, T *base, \
                                            size_t stride, size_t len, size_t dup) {               \
        enum { KMAX = 64 };                                                                        \
        const T *q[KMAX];                                                                          \
        for (size_t e0 = 0; e0 < len; e0 += CHUNK) {                                               \
            const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;                                  \
            for (size_t c = 0; c < K; c++) {                                                       \
                if (c < KMAX)                                                                      \
                    q[c] = base + c * stride + e0;                                                 \
                column_avx2##SUF(R, K, c, inv[c], base + c * stride + e0, q, m, dup);              \
            }                                                                                      \
        }                                                                                          \
    }
TRANSFORM_AVX2_OP(_d, double)
TRANSFORM_AVX2_OP(_f, float)

/* Whether the passes take their AVX2 versions (same bits): where the CPU has AVX2 and the
 * kernels' path is not forced to the portable one (K <= 64: transform_avx2's table). */
static int use_avx2(size_t K) {
    return K <= 64 && ds__cpu_step_isa_supported(DS__ISA_AVX2) && ds__cpu_isa() != DS__ISA_SCALAR;
}
#define QR_TRY_AVX2(K, call)                                                                       \
    if (use_avx2(K)) {                                                                             \
        call;                                                                                      \
        return;                                                                                    \
    }
#else
#define QR_TRY_AVX2(K, call)
#endif

/* Q = U R^-1 on the K arrays base + c stride over [0, len): column c minus R[b][c] q_b for
 * b < c, times 1 / R[c][c] (inv), in place, chunk by chunk, each element in double until it is
 * stored; dup > 0: each result stored at dup past it too (the ring's second copy of a slot). */
#define TRANSFORM_OP(SUF, T)                                                                       \
    static void transform_part##SUF(const double *R, const double *inv, size_t K, T *base,         \
                                    size_t stride, size_t len, size_t dup) {                       \
        QR_TRY_AVX2(K, transform_avx2##SUF(R, inv, K, base, stride, len, dup))                     \
        for (size_t e0 = 0; e0 < len; e0 += CHUNK) {                                               \
            const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK;                                  \
            for (size_t c = 0; c < K; c++) {                                                       \
                T *y = base + c * stride + e0;                                                     \
                for (size_t e = 0; e < m; e++) {                                                   \
                    double t = y[e];                                                               \
                    for (size_t b = 0; b < c; b++)                                                 \
                        t -= R[b * K + c] * base[b * stride + e0 + e];                             \
                    y[e] = (T)(t * inv[c]);                                                        \
                    if (dup)                                                                       \
                        y[dup + e] = y[e];                                                         \
                }                                                                                  \
            }                                                                                      \
        }                                                                                          \
    }
TRANSFORM_OP(_d, double)
TRANSFORM_OP(_f, float)

/* The elements of the ring's slots (a, b], b - a <= L, in each agent's 4 L (index i in slot
 * i mod L; indices before the start are the ring's constant past): m1 from o1, then (past the
 * ring's end) m2 from 0. */
typedef struct {
    size_t o1, m1, m2;
} ring_span;

static ring_span span_of(size_t L, int64_t a, int64_t b) {
    const size_t s0 = (size_t)(((a + 1) % (int64_t)L + (int64_t)L) % (int64_t)L);
    const size_t len = (size_t)(b - a), n1 = len < L - s0 ? len : L - s0;
    return (ring_span){2 * s0, 2 * n1, 2 * (len - n1)};
}

/* The tiles of the AVX2 path: column pairs a = 0, 2, .. against columns b0 = a, a + 4, .. */
static size_t tiles_of(size_t K) {
    size_t t = 0;
    for (size_t a = 0; a < K; a += 2)
        t += (K - a + 3) / 4;
    return t;
}

size_t ds__lyap_gram_scratch(size_t K, size_t L) {
    (void)L;
    return K * CHUNK + 32 * tiles_of(K) + 16 * K * K;
}

/* Portable: x[e] y[e] over m elements into w lanes (lane e mod w). */
static void lanes_acc(const double *x, const double *y, size_t m, size_t w, double *acc) {
    for (size_t e = 0; e < m; e++)
        acc[e % w] += x[e] * y[e];
}

/* A product's w lanes folded: 16 to 4 as (s_l + s_(l+4)) + (s_(l+8) + s_(l+12)), then
 * (s0 + s1) + (s2 + s3). */
static double fold(const double *s, size_t w) {
    double t[4];
    for (size_t l = 0; l < 4; l++)
        t[l] = w == 16 ? (s[l] + s[4 + l]) + (s[8 + l] + s[12 + l]) : s[l];
    return (t[0] + t[1]) + (t[2] + t[3]);
}

/* One chunk (m elements of the K columns base + c stride) into the lanes acc: by tiles (AVX2,
 * K > 1: acc + 32 t per tile), lanes16 (AVX2, K = 1) or lanes_acc per pair (acc + w (a K + b)). */
static void chunk_acc(size_t K, size_t w, const double *base, size_t stride, size_t m, double *acc,
                      int avx2) {
#ifdef QR_AVX2_BUILD
    if (avx2 && K == 1) {
        lanes16(base, m, acc);
        return;
    }
    for (size_t a = 0, t = 0; avx2 && a < K; a += 2) {
        const double *x[2] = {base + a * stride, base + (a + (K - a > 1)) * stride};
        for (size_t b0 = a; b0 < K; b0 += 4, t++) {
            const double *y[4];
            const size_t nb = K - b0 < 4 ? K - b0 : 4;
            for (size_t j = 0; j < nb; j++)
                y[j] = base + (b0 + j) * stride;
            tile(x, y, nb, m, acc + 32 * t);
        }
    }
    if (avx2)
        return;
#else
    (void)avx2;
#endif
    for (size_t a = 0; a < K; a++)
        for (size_t b = a; b < K; b++)
            lanes_acc(base + a * stride, base + b * stride, m, w, acc + w * (a * K + b));
}

/* The lanes folded into Gh, in chunk_acc's layouts. */
static void lanes_fold(size_t K, size_t w, const double *acc, double *Gh, int avx2) {
    if (!avx2 || K == 1) {
        for (size_t a = 0; a < K; a++)
            for (size_t b = a; b < K; b++)
                Gh[a * K + b] += fold(acc + w * (a * K + b), w);
        return;
    }
    for (size_t a = 0, t = 0; a < K; a += 2)
        for (size_t b0 = a; b0 < K; b0 += 4, t++)
            for (size_t i = 0; i < 2 && a + i < K; i++)
                for (size_t j = 0; j < 4 && b0 + j < K; j++)
                    if (b0 + j >= a + i)
                        Gh[(a + i) * K + b0 + j] += fold(acc + 32 * t + 4 * (4 * i + j), 4);
}

/* Gh += the Gram matrix (upper triangle) of the ring's slots of the step indices (a, b] (span_of):
 * per pair of copies, w partial sums (lanes: w = 16 for K = 1, four independent chains; else 4)
 * across the agents in order and each agent's segments in order (an element's lane: its position
 * in the segment mod w), then folded and added: the same bits on every path and for any chunking
 * (CHUNK is a multiple of 16). A float ring is converted (exactly) chunk by chunk into the
 * scratch, each element once. */
/* The lanes of ring_part and array_part, zeroed (in the scratch, after the conversions'). */
static double *lanes_start(const struct ds__lyap *ly) {
    double *acc = ly->gscr + ly->K * CHUNK;
    memset(acc, 0, (32 * tiles_of(ly->K) + 16 * ly->K * ly->K) * sizeof *acc);
    return acc;
}

static int avx2_for(size_t K) {
#ifdef QR_AVX2_BUILD
    return use_avx2(K);
#else
    (void)K;
    return 0;
#endif
}

static void ring_part(const struct ds__lyap *ly, double *Gh, int64_t a, int64_t b) {
    if (b <= a)
        return;
    const ring_span sp = span_of(ly->L, a, b);
    const size_t K = ly->K, w = K == 1 ? 16 : 4;
    const int avx2 = avx2_for(K);
    double *conv = ly->gscr, *acc = lanes_start(ly);
    for (size_t q = 0; q < ly->n; q++)
        for (int g = 0; g < 2; g++)
            for (size_t e0 = 0, o = g ? 0 : sp.o1, len = g ? sp.m2 : sp.m1; e0 < len; e0 += CHUNK) {
                const size_t m = len - e0 < CHUNK ? len - e0 : CHUNK, at = q * 4 * ly->L + o + e0;
                for (size_t c = 0; ly->fonly && c < K; c++)
                    for (size_t e = 0; e < m; e++)
                        conv[c * CHUNK + e] = ly->fring[c * ly->fhlen + at + e];
                if (ly->fonly)
                    chunk_acc(K, w, conv, CHUNK, m, acc, avx2);
                else
                    chunk_acc(K, w, ly->hist + at, ly->hlen, m, acc, avx2);
            }
    lanes_fold(K, w, acc, Gh, avx2);
}

/* G += the Gram matrix of the K arrays base + c stride over [0, len), one segment in ring_part's
 * lanes: the slot log's rows of a sub-block, and the copies' current r and v. */
static void array_part(const struct ds__lyap *ly, double *G, const double *base, size_t stride,
                       size_t len) {
    const size_t K = ly->K, w = K == 1 ? 16 : 4;
    const int avx2 = avx2_for(K);
    double *acc = lanes_start(ly);
    for (size_t e0 = 0; e0 < len; e0 += CHUNK)
        chunk_acc(K, w, base + e0, stride, len - e0 < CHUNK ? len - e0 : CHUNK, acc, avx2);
    lanes_fold(K, w, acc, G, avx2);
}

/* Gh += the Gram matrix of the slot log's rows [p0, p1) (the current interval's steps p0 + 1 ..
 * p1 from its start). */
static void log_part(const struct ds__lyap *ly, double *Gh, size_t p0, size_t p1) {
    const size_t n2 = 2 * ly->n;
    if (p1 > p0)
        array_part(ly, Gh, ly->slog + n2 * p0, ly->slen, n2 * (p1 - p0));
}

/* Where sub-block s (0 .. DS__LYAP_SUBS) of QR interval b (from 1) starts: a step index. */
static int64_t sub_start(const struct ds__lyap *ly, uint64_t b, size_t s) {
    return (int64_t)(ly->k0 + (b - 1) * ly->every + s * ly->every / DS__LYAP_SUBS);
}

/* The ring's Gram matrix at QR j (step k = k0 + j every; the ring holds the indices (k - L, k])
 * into Gh: where every < L, the Gram matrices of QR j's interval's DS__LYAP_SUBS sub-blocks are
 * computed (from the slot log) and kept, and the ring's is the sum of the kept sub-blocks that lie
 * wholly in the ring and were computed since the copies were last changed by a QR (ly->valid),
 * after the rest of the ring computed directly: of the L slots about every (plus less than every /
 * SUBS) are read, not L. Else (or ly->full_gram) one pass over the L slots. */
static void ring_gram(struct ds__lyap *ly, double *Gh, uint64_t j) {
    const size_t KK = ly->K * ly->K, S = DS__LYAP_SUBS;
    const int64_t k = (int64_t)(ly->k0 + j * ly->every), start = k - (int64_t)ly->L;
    memset(Gh, 0, KK * sizeof *Gh);
    if (!ly->nbk || ly->full_gram) {
        ring_part(ly, Gh, start, k);
        return;
    }
    for (size_t s = 0; s < S; s++) { /* from the slot log: the interval's steps */
        double *B = ly->gblk + ((size_t)(j % ly->nbk) * S + s) * KK;
        memset(B, 0, KK * sizeof *B);
        log_part(ly, B, (size_t)(sub_start(ly, j, s) - sub_start(ly, j, 0)),
                 (size_t)(sub_start(ly, j, s + 1) - sub_start(ly, j, 0)));
    }
    const uint64_t fit = ly->L / ly->every; /* intervals wholly in the ring: j + 1 - fit .. j */
    uint64_t b = j > fit ? j - fit : 1;     /* and the later sub-blocks of j - fit */
    size_t s = 0;
    if (b < ly->valid)
        b = ly->valid;
    while (b <= j && sub_start(ly, b, s) < start)
        if (++s == S) {
            s = 0;
            b++;
        }
    ring_part(ly, Gh, start, b <= j ? sub_start(ly, b, s) : k);
    for (; b <= j; b++, s = 0)
        for (; s < S; s++) {
            const double *Bb = ly->gblk + ((size_t)(b % ly->nbk) * S + s) * KK;
            for (size_t x = 0; x < KK; x++)
                Gh[x] += Bb[x];
        }
}

/* The Gram matrix of the copies (upper triangle) at QR j into G, using Gh (K x K) for the ring's
 * part. */
static void gram(struct ds__lyap *ly, double *G, double *Gh, uint64_t j) {
    const size_t K = ly->K, n2 = 2 * ly->n, L = ly->L;
    memset(G, 0, K * K * sizeof *G);
    array_part(ly, G, ly->r, n2, n2);
    array_part(ly, G, ly->v, n2, n2);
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
    transform_part_d(G, inv, K, ly->r, n2, n2, 0);
    transform_part_d(G, inv, K, ly->v, n2, n2, 0);
    transform_part_d(G, inv, K, ly->D, n2, n2, 0);
    transform_part_d(G, inv, K, ly->block, ly->blen, ly->blen, 0);
    for (size_t q = 0; q < ly->n && ly->fonly; q++) /* each slot's second copy 2 L on */
        transform_part_f(G, inv, K, ly->fring + q * 4 * L, ly->fhlen, 2 * L, 2 * L);
    for (size_t q = 0; q < ly->n && !ly->fonly; q++)
        transform_part_d(G, inv, K, ly->hist + q * 4 * L, ly->hlen, 2 * L, 2 * L);
}
