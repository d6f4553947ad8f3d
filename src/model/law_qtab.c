/*
 * law_qtab.c - interpolated quantile tables for the laws whose exact quantile is an iteration
 * (now the gamma law: Newton on the incomplete gamma, 0.6 us a draw), so that a delay draw costs a
 * piece lookup and one polynomial, the same bits on every instruction-set path (laws.h,
 * ds__qtab_*; issue 29). The mixture has none: between two separated modes its quantile
 * climbs through the gap like a Gaussian tail at an interior u (e.g. near u = 1/2 for
 * 0.5 N(1, 0.1) + 0.5 N(3, 0.1)), which equal pieces of a binade of min(u, 1 - u) cannot follow
 * (tried: 128 pieces of binade [1/4, 1/2] miss the bound by 70x); its draws are by composition
 * instead (law_mixture.c).
 *
 * The table. A draw's u is measured from the nearer end, s = u (u < 1/2, the lower side) or
 * s = 1 - u (exact; the upper side), and s in [2^-(j+2), 2^-(j+1)] is binade j of its side
 * (j = 0 ... QT_BINADES - 1; s = 1/2 counts as the right end of binade 0), so a power-law or
 * logarithmic tail is smooth on every binade. Binade j is cut into 2^m equal pieces in s, m chosen
 * per binade (adaptively: m = 1, 2, ... until every piece passes its check, at most QT_MAXBITS);
 * on each piece the exact quantile is interpolated at the QT_DEG + 1 Chebyshev points of the
 * piece's variable x in [-1, 1] and stored as the monomial coefficients in x. The check: at the
 * QT_DEG + 2 extrema of T_{QT_DEG + 1} (both ends included), where an interpolant's error peaks,
 * the stored polynomial, evaluated by the draws' own code, is within QT_BUILD_TOL relative of the
 * exact quantile. A binade that does not pass at QT_MAXBITS, or a failed allocation, leaves the law
 * without a table: its draws are then the exact quantile (ds__qtab_acquire returns NULL).
 *
 * The evaluation (qt_eval): s, its exponent from the bits, t = s 2^-e - 1 in [0, 1] (exact), the
 * piece floor(t 2^m) and x = 2 (t 2^m - piece) - 1 (exact), then Horner in x: a fixed sequence of
 * correctly rounded operations (no fma(), contraction off, CMake's DS_FP), so the scalar draw and
 * the rows (compiled for SSE2, AVX2, AVX-512F) give the same bits. An s below 2^-(QT_BINADES + 1)
 * (no draw: u >= 2^-54) takes the exact quantile.
 *
 * The cache. The law struct carries no state, so the tables live in a process-wide cache of
 * QT_SLOTS entries keyed by the law's kind and the parameters the exact quantile reads (the bits
 * of up to QT_KEYS doubles), guarded by a POSIX mutex: ds__qtab_acquire finds or
 * builds (inside the section: a second thread waits for the first's table instead of building its
 * own) and counts a reference, ds__qtab_release drops it; an entry is replaced (least recently
 * used) only without references, and when every slot is in use the table is built for the caller
 * alone and freed on release. The build is deterministic (the same exact quantile at the same
 * points), so which thread builds, and when, changes no bit.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define QT_NC (QT_DEG + 1)
#if QT_DEG != 7
#error "qt_eval's Estrin sum is written out for QT_DEG = 7"
#endif
#define QT_PI 3.14159265358979323846
#define QT_MAXBITS 9
#define QT_SLOTS 4
/* The build's bound, a quarter of the one test_draws checks between the check points
 * (QT_TOL = 1e-13 relative, ~450 u): Chebyshev interpolation's error at the extrema bounds it
 * within a small factor elsewhere on the piece. QT_DEG = 7 and up to 2^9 pieces a binade: 600 -
 * 900 pieces (40 - 60 KB) for gamma shapes 0.5 - 1000, built in 9 - 26 ms; degree 11 needed a
 * third of the pieces but its 12 gathers a draw cost 0.7 ns more. */
#define QT_BUILD_TOL 2.5e-14

struct ds__qtab {
    /* Each side's binade (lower side first): base << 4 | m, m its bits (2^m pieces) and base
     * the index of its first piece (one word: one lookup a draw). */
    int32_t pk[2 * QT_BINADES];
    double *coef; /* QT_NC per piece, 64-byte aligned: a piece's row is one cache line */
    size_t npieces;
};

/* ---------------------------------------------------------------- evaluation */

static inline double qt_pow2(int e) { /* 2^e for e in [-1022, 1023], from the bits */
    uint64_t b = (uint64_t)(e + 1023) << 52;
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* The piece of s of the side (0 lower, 1 upper), s in [2^-(QT_BINADES + 1), 1/2]: the index of
 * its first coefficient, and its variable x in [-1, 1] in *x (exact); from the table's arrays
 * (passed apart, so a row's loop holds them in registers), integer selections only (no branch on
 * a double: the rows vectorise). */
__attribute__((always_inline)) static inline int32_t qt_piece(const int32_t *pk, double s,
                                                              int upper, double *x) {
    uint64_t b;
    memcpy(&b, &s, sizeof b);
    int e = (int)(b >> 52) - 1023; /* s > 0 */
    e = e > -2 ? -2 : e;           /* s = 1/2: t = 1 below */
    int slot = upper * QT_BINADES + (-2 - e);
    int m = pk[slot] & 15;
    double tm = (s * qt_pow2(-e) - 1.0) * qt_pow2(m);
    int top = (1 << m) - 1, piece = (int)tm;
    piece = piece > top ? top : piece;
    *x = 2.0 * (tm - (double)piece) - 1.0;
    return ((pk[slot] >> 4) + piece) * QT_NC;
}

/* The piece's polynomial with coefficients c[0 .. 7] at x: Estrin's scheme (QT_DEG = 7), a depth
 * of three products and sums instead of Horner's seven, so the independent draws of a row
 * overlap; a fixed order all the same. */
__attribute__((always_inline)) static inline double qt_sum(const double *c, double x) {
    double x2 = x * x, x4 = x2 * x2;
    double p01 = c[0] + c[1] * x, p23 = c[2] + c[3] * x;
    double p45 = c[4] + c[5] * x, p67 = c[6] + c[7] * x;
    return (p01 + p23 * x2) + (p45 + p67 * x2) * x4;
}

/* The polynomial at s of the side. */
__attribute__((always_inline)) static inline double qt_eval(const int32_t *pk, const double *coef,
                                                            double s, int upper) {
    double x;
    int32_t c = qt_piece(pk, s, upper, &x);
    return qt_sum(coef + c, x);
}

#define QT_EVAL(t, s, upper) qt_eval((t)->pk, (t)->coef, s, upper)

static int qt_in_range(double s) {
    return s >= 0x1p-54 && s <= 0.5; /* 2^-(QT_BINADES + 1) */
}

double ds__qtab_draw(const ds__qtab *t, double u, double a, double b, ds__qtab_exact exact,
                     const ds_delay_dist *d) {
    int upper = u >= 0.5;
    double s = upper ? 1.0 - u : u;
    return qt_in_range(s) ? a + b * QT_EVAL(t, s, upper) : exact(d, u);
}

/* The row in chunks of QT_CHUNK, in three passes: (1) every element's s, x and the index of its
 * piece (the rare s out of the table's range, no draw, takes the bits of 1/2 and is marked); (2)
 * each element's QT_NC coefficients, one piece's contiguous row (a cache line: the table is 64-byte
 * aligned), copied into rows[k] (one wide load and store, where a gather of each coefficient across
 * the lanes cost 8 scalar loads and inserts per coefficient and vector); (3) Estrin's sum over the
 * rows, whose stride-QT_NC accesses the vectoriser turns into loads and an in-register transpose.
 * The same operations on the same values as qt_eval: the same bits. Then the marked elements again
 * through the exact quantile. */
#define QT_CHUNK 128
__attribute__((always_inline)) static inline void qt_row_body(const ds__qtab *t, double *x,
                                                              size_t n, double a, double b,
                                                              ds__qtab_exact exact,
                                                              const ds_delay_dist *d) {
    const int32_t *pk = t->pk;
    const double *coef = t->coef;
    double r[QT_CHUNK], xs[QT_CHUNK], rows[QT_CHUNK * QT_NC];
    int32_t ci[QT_CHUNK];
    int bad[QT_CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += QT_CHUNK) {
        size_t m = n - k0 < QT_CHUNK ? n - k0 : QT_CHUNK;
        double *y = x + k0;
        int any = 0;
        for (size_t k = 0; k < m; k++) { /* s = u or 1 - u, 1/2 out of range: by bit masks */
            double uk = y[k], w = 1.0 - uk;
            uint64_t ub, wb, sb;
            memcpy(&ub, &uk, sizeof ub);
            memcpy(&wb, &w, sizeof wb);
            int upper = uk >= 0.5;
            uint64_t up = -(uint64_t)upper;
            sb = (ub & ~up) | (wb & up);
            uint64_t in =
                -(uint64_t)((sb >= 0x3c90000000000000ull) & (sb <= 0x3fe0000000000000ull));
            sb = (sb & in) | (0x3fe0000000000000ull & ~in); /* bits of 2^-54 and of 1/2 */
            double s;
            memcpy(&s, &sb, sizeof s);
            ci[k] = qt_piece(pk, s, upper, &xs[k]);
            bad[k] = (int)(~in & 1);
            any |= bad[k];
        }
        for (size_t k = 0; k < m; k++)
            memcpy(rows + k * QT_NC, coef + ci[k], QT_NC * sizeof *coef);
        for (size_t k = 0; k < m; k++)
            r[k] = a + b * qt_sum(rows + k * QT_NC, xs[k]);
        if (any) /* (the results stay local until here: no store may alias the table) */
            for (size_t k = 0; k < m; k++)
                if (bad[k])
                    r[k] = exact(d, y[k]);
        memcpy(y, r, m * sizeof *r);
    }
}

#define QT_ROW_PARAMS                                                                              \
    const ds__qtab *t, double *x, size_t n, double a, double b, ds__qtab_exact exact,              \
        const ds_delay_dist *d
static void qt_row_scalar(QT_ROW_PARAMS) {
    qt_row_body(t, x, n, a, b, exact, d);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) static void qt_row_avx2(QT_ROW_PARAMS) {
    qt_row_body(t, x, n, a, b, exact, d);
}

__attribute__((target("avx512f"))) static void qt_row_avx512(QT_ROW_PARAMS) {
    qt_row_body(t, x, n, a, b, exact, d);
}
#endif

void ds__qtab_row(QT_ROW_PARAMS) {
#if defined(__x86_64__) && defined(__GNUC__)
    int isa = ds__cpu_isa();
    if (isa == DS__ISA_AVX512) {
        qt_row_avx512(t, x, n, a, b, exact, d);
        return;
    }
    if (isa == DS__ISA_AVX2) {
        qt_row_avx2(t, x, n, a, b, exact, d);
        return;
    }
#endif
    qt_row_scalar(t, x, n, a, b, exact, d);
}

/* ---------------------------------------------------------------- the build */

/* s at x in [-1, 1] on piece p of 2^m of the binade of exponent e. */
static double qt_s(int e, int m, int p, double x) {
    return (1.0 + ((double)p + 0.5 * (x + 1.0)) / (double)(1 << m)) * ldexp(1.0, e);
}

/* Chebyshev coefficients of the values at the QT_NC Chebyshev points, then the monomials in x. */
static void qt_fit(const double f[QT_NC], double *c) {
    double a[QT_NC], T[QT_NC][QT_NC] = {{0}}; /* T[j]: T_j's monomial coefficients */
    for (int j = 0; j < QT_NC; j++) {
        double sum = 0.0;
        for (int k = 0; k < QT_NC; k++)
            sum += f[k] * cos(QT_PI * j * (k + 0.5) / QT_NC);
        a[j] = (j == 0 ? 1.0 : 2.0) * sum / QT_NC;
    }
    T[0][0] = 1.0;
    T[1][1] = 1.0;
    for (int j = 2; j < QT_NC; j++)
        for (int i = 0; i < QT_NC; i++)
            T[j][i] = (i > 0 ? 2.0 * T[j - 1][i - 1] : 0.0) - T[j - 2][i];
    for (int i = 0; i < QT_NC; i++) {
        c[i] = 0.0;
        for (int j = QT_NC - 1; j >= 0; j--)
            c[i] += a[j] * T[j][i];
    }
}

/* Binade j of the side with 2^m pieces into c (2^m QT_NC coefficients): 1 when every piece passes
 * its check. The check evaluates through qt_eval with a one-binade table, once every piece is
 * fitted (a piece's right end is its right neighbour's). */
static int qt_binade(ds__qtab_fn fn, const ds_delay_dist *d, int upper, int j, int m, double *c) {
    int e = -2 - j;
    ds__qtab one = {.coef = c};
    one.pk[upper * QT_BINADES + j] = m;
    for (int p = 0; p < (1 << m); p++) {
        double f[QT_NC];
        for (int k = 0; k < QT_NC; k++)
            f[k] = fn(d, qt_s(e, m, p, cos(QT_PI * (k + 0.5) / QT_NC)), upper);
        qt_fit(f, c + (size_t)p * QT_NC);
    }
    for (int p = 0; p < (1 << m); p++) {
        for (int k = 0; k <= QT_NC; k++) {
            double s = qt_s(e, m, p, cos(QT_PI * k / QT_NC)), q = fn(d, s, upper);
            if (!(s >= ldexp(1.0, e) && (s < ldexp(1.0, e + 1) || j == 0)))
                continue; /* the right end belongs to the next binade (but for s = 1/2) */
            double v = QT_EVAL(&one, s, upper);
            if (!(fabs(v - q) <= QT_BUILD_TOL * fabs(q)))
                return 0;
        }
    }
    return 1;
}

static void qt_free(ds__qtab *t) {
    if (t) {
        free(t->coef);
        free(t);
    }
}

static ds__qtab *qt_build(ds__qtab_fn fn, const ds_delay_dist *d) {
    size_t cap = 2 * QT_BINADES * ((size_t)1 << QT_MAXBITS) * QT_NC;
    double *work = malloc(((size_t)1 << QT_MAXBITS) * QT_NC * sizeof *work);
    ds__qtab *t = calloc(1, sizeof *t);
    if (t)
        t->coef = aligned_alloc(64, cap * sizeof *t->coef); /* QT_NC doubles: 64 bytes */
    int ok = work && t && t->coef;
    for (int side = 0; ok && side < 2; side++)
        for (int j = 0; ok && j < QT_BINADES; j++) {
            int m = 1;
            while (m <= QT_MAXBITS && !qt_binade(fn, d, side, j, m, work))
                m++;
            ok = m <= QT_MAXBITS;
            if (ok) {
                int slot = side * QT_BINADES + j;
                memcpy(t->coef + t->npieces * QT_NC, work, ((size_t)1 << m) * QT_NC * sizeof *work);
                t->pk[slot] = (int32_t)(t->npieces << 4) | m;
                t->npieces += (size_t)1 << m;
            }
        }
    free(work);
    if (!ok) {
        qt_free(t);
        return NULL;
    }
    double *fit = aligned_alloc(64, t->npieces * QT_NC * sizeof *fit); /* the size it needs */
    if (fit) {
        memcpy(fit, t->coef, t->npieces * QT_NC * sizeof *fit);
        free(t->coef);
        t->coef = fit;
    }
    return t;
}

/* ---------------------------------------------------------------- the cache */

typedef struct {
    int used, kind, nkey;
    double key[QT_KEYS];
    ds__qtab *tab; /* NULL: the law has no table (its build failed) */
    long refs;
    unsigned long last;
} qt_slot;

static qt_slot qt_cache[QT_SLOTS];
static unsigned long qt_clock;
/* A POSIX mutex, statically initialised: a named OpenMP critical section would be a global
 * symbol of the shared library, and an unnamed one is shared with every unnamed one of the
 * program (a caller inside one that draws would deadlock). */
static pthread_mutex_t qt_lock = PTHREAD_MUTEX_INITIALIZER;

static int qt_match(const qt_slot *e, int kind, const double *key, int nkey) {
    return e->used && e->kind == kind && e->nkey == nkey &&
           !memcmp(e->key, key, (size_t)nkey * sizeof *key);
}

/* The slot for a new entry: an unused one, else the least recently used without references. */
static qt_slot *qt_victim(void) {
    qt_slot *v = NULL;
    for (int k = 0; k < QT_SLOTS; k++) {
        qt_slot *e = &qt_cache[k];
        if (!e->used)
            return e;
        if (e->refs == 0 && (!v || e->last < v->last))
            v = e;
    }
    return v;
}

const ds__qtab *ds__qtab_acquire(ds__qtab_fn fn, const ds_delay_dist *d, const double *key,
                                 int nkey) {
    const ds__qtab *got = NULL;
    pthread_mutex_lock(&qt_lock);
    {
        qt_slot *hit = NULL;
        for (int k = 0; k < QT_SLOTS && !hit; k++)
            if (qt_match(&qt_cache[k], d->kind, key, nkey))
                hit = &qt_cache[k];
        if (!hit && (hit = qt_victim()) != NULL) {
            qt_free(hit->tab);
            *hit = (qt_slot){1, d->kind, nkey, {0}, qt_build(fn, d), 0, 0};
            memcpy(hit->key, key, (size_t)nkey * sizeof *key);
        }
        if (hit) {
            hit->refs += hit->tab != NULL; /* a law without a table holds nothing */
            hit->last = ++qt_clock;
            got = hit->tab;
        } else {
            got = qt_build(fn, d); /* every slot in use: the caller's own, freed on release */
        }
    }
    pthread_mutex_unlock(&qt_lock);
    return got;
}

void ds__qtab_release(const ds__qtab *t) {
    if (!t)
        return;
    pthread_mutex_lock(&qt_lock);
    {
        int cached = 0;
        for (int k = 0; k < QT_SLOTS && !cached; k++)
            if (qt_cache[k].used && qt_cache[k].tab == t) {
                qt_cache[k].refs--;
                cached = 1;
            }
        if (!cached)
            qt_free((ds__qtab *)t);
    }
    pthread_mutex_unlock(&qt_lock);
}

size_t ds__qtab_cached_pieces(int kind, const double *key, int nkey) {
    size_t n = 0;
    pthread_mutex_lock(&qt_lock);
    for (int k = 0; k < QT_SLOTS; k++)
        if (qt_match(&qt_cache[k], kind, key, nkey) && qt_cache[k].tab)
            n = qt_cache[k].tab->npieces;
    pthread_mutex_unlock(&qt_lock);
    return n;
}
