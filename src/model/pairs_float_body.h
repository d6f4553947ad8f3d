/*
 * pairs_float_body.h - the float kernel's loops (pairs_float.h's contract), included by
 * pairs_float.c once per path. The includer defines:
 *   PF_FN(name)   the path's name of a function (name with a suffix)
 *   PF_T, PF_TI   the path's function attributes: of the chunk's function, of the inlined ones
 *   PF_DECL(a)    a block's 32 float sums (16 steps of (x, y)) named a; PF_P their parameter type
 *   PF_ZERO(a), PF_LD(a, fp), PF_ST(fp, a)   zeroed, loaded from and stored to 32 floats at fp
 *   PF_WIN(p, w0, w1, w2, a)   a[l] = fma(w2, p[l + 4], fma(w1, p[l + 2], fma(w0, p[l], a[l])))
 *                              for l < 32 (float), the window of 36 floats at p
 *   PF_FLUSH(a, d)             d[l] += (double)a[l] for l < 32, then a zeroed
 *   PF_DECODE(s, ib, cnt, lm2, w0, w1, w2, o2)   pf_decode's floats and offsets (below)
 *   PF_PREFETCH(p)             a hint for the window at p, or nothing
 * Every path then makes the same roundings in the same order: the order is this file's.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */

/* Row j's pairs with receivers [i0, c1): each receiver's float sum in facc gets the pair's term
 * from j's window, row j's float sum rs the term from the receiver's, flushed into rowd after
 * every DS__FLOAT_FLUSH receivers of a decode batch and at its end. */
PF_TI void PF_FN(row)(const float *hj, const float *hh, size_t stride, const double *s, size_t i0,
                      size_t c1, int32_t lm2, float *facc, PF_P rs, double *rowd, int prefetch) {
    float w0[PF_DEC], w1[PF_DEC], w2[PF_DEC];
    int64_t o2[PF_DEC];
    for (size_t bb = i0; bb < c1; bb += PF_DEC) {
        const size_t cnt = c1 - bb < PF_DEC ? c1 - bb : PF_DEC;
        PF_DECODE(s, bb, cnt, lm2, w0, w1, w2, o2);
        for (size_t g0 = 0; g0 < cnt; g0 += DS__FLOAT_FLUSH) {
            const size_t g1 = g0 + DS__FLOAT_FLUSH < cnt ? g0 + DS__FLOAT_FLUSH : cnt;
            for (size_t q = g0; q < g1; q++) {
                const float *hi = hh + (bb + q) * stride;
                float *ai = facc + PF_BW * (bb + q);
                if (prefetch && q + 4 < cnt)
                    PF_PREFETCH(hi + 4 * stride + o2[q + 4]);
                PF_DECL(blk);
                PF_LD(blk, ai);
                PF_WIN(hj + o2[q], w0[q], w1[q], w2[q], blk);
                PF_ST(ai, blk);
                PF_WIN(hi + o2[q], w0[q], w1[q], w2[q], rs);
            }
            PF_FLUSH(rs, rowd);
        }
    }
}

/* Rows j and k = j + 1 with receivers [i0, c1), i0 > k: a receiver's float sum gets row j's
 * term, then row k's; the rows' float sums rj, rk (flushed as in row) the other direction's. */
PF_TI void PF_FN(row2)(const float *hj, const float *hk, const float *hh, size_t stride,
                       const double *sj, const double *sk, size_t i0, size_t c1, int32_t lm2,
                       float *facc, PF_P rj, PF_P rk, double *rowj, double *rowk, int prefetch) {
    float w0[PF_DEC], w1[PF_DEC], w2[PF_DEC], v0[PF_DEC], v1[PF_DEC], v2[PF_DEC];
    int64_t o2[PF_DEC], p2[PF_DEC];
    for (size_t bb = i0; bb < c1; bb += PF_DEC) {
        const size_t cnt = c1 - bb < PF_DEC ? c1 - bb : PF_DEC;
        PF_DECODE(sj, bb, cnt, lm2, w0, w1, w2, o2);
        PF_DECODE(sk, bb, cnt, lm2, v0, v1, v2, p2);
        for (size_t g0 = 0; g0 < cnt; g0 += DS__FLOAT_FLUSH) {
            const size_t g1 = g0 + DS__FLOAT_FLUSH < cnt ? g0 + DS__FLOAT_FLUSH : cnt;
            for (size_t q = g0; q < g1; q++) {
                const float *hi = hh + (bb + q) * stride;
                float *ai = facc + PF_BW * (bb + q);
                if (prefetch && q + 4 < cnt) {
                    PF_PREFETCH(hi + 4 * stride + o2[q + 4]);
                    PF_PREFETCH(hi + 4 * stride + p2[q + 4]);
                }
                PF_DECL(blk);
                PF_LD(blk, ai);
                PF_WIN(hj + o2[q], w0[q], w1[q], w2[q], blk);
                PF_WIN(hk + p2[q], v0[q], v1[q], v2[q], blk);
                PF_ST(ai, blk);
                PF_WIN(hi + o2[q], w0[q], w1[q], w2[q], rj);
                PF_WIN(hi + p2[q], v0[q], v1[q], v2[q], rk);
            }
            PF_FLUSH(rj, rowj);
            PF_FLUSH(rk, rowk);
        }
    }
}

/* Receivers [i0, i1): their float sums in facc added into acc and zeroed. */
PF_TI void PF_FN(flush_recv)(float *facc, double *acc, size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; i++) {
        PF_DECL(f);
        PF_LD(f, facc + PF_BW * i);
        PF_FLUSH(f, acc + PF_BW * i);
        PF_ST(facc + PF_BW * i, f);
    }
}

/* One column tile [c0, c1) of rows [r0, r1): rows two at a time where two have receivers in it;
 * the receivers' float sums flushed once 15 or 16 rows have added to them, and at the tile's
 * end. */
PF_TI void PF_FN(tile)(const ds__pairs *pp, const float *hh, size_t r0, size_t r1, size_t c0,
                       size_t c1, double *acc, float *facc, double *rows, int prefetch) {
    const size_t stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    size_t nrows = 0, jg = r0; /* rows since the last flush of the receivers, the first of them */
    for (size_t j = r0; j < r1 && j + 1 < c1;) {
        const size_t jr = j;
        const float *hj = hh + j * stride;
        const double *s = pp->s + pp->row_start[j] - j - 1; /* s[i]: pair (j, i), i > j */
        const size_t i0 = j + 1 > c0 ? j + 1 : c0;
        PF_DECL(rs);
        PF_ZERO(rs);
        if (j + 1 < r1 && j + 2 < c1) {
            const size_t k = j + 1, ik = k + 1 > c0 ? k + 1 : c0;
            if (i0 < ik)
                PF_FN(row)(hj, hh, stride, s, i0, ik, lm2, facc, rs, rows + PF_BW * j, 0);
            PF_DECL(rk);
            PF_ZERO(rk);
            PF_FN(row2)
            (hj, hj + stride, hh, stride, s, pp->s + pp->row_start[k] - k - 1, ik, c1, lm2, facc,
             rs, rk, rows + PF_BW * j, rows + PF_BW * k, prefetch);
            PF_FLUSH(rk, rows + PF_BW * k);
            nrows += 2;
            j += 2;
        } else {
            PF_FN(row)(hj, hh, stride, s, i0, c1, lm2, facc, rs, rows + PF_BW * j, prefetch);
            nrows++;
            j++;
        }
        PF_FLUSH(rs, rows + PF_BW * jr);
        if (nrows + 1 >= DS__FLOAT_FLUSH) {
            PF_FN(flush_recv)(facc, acc, jg + 1 > c0 ? jg + 1 : c0, c1);
            nrows = 0;
            jg = j;
        }
    }
    PF_FN(flush_recv)(facc, acc, jg + 1 > c0 ? jg + 1 : c0, c1);
}

/* Rows [r0, r1) of one chunk into acc (npad 2B, overwritten): the tiles, then each row's own
 * double sum added after the receivers' part (as the double kernel, pairs.c). facc: npad 2B
 * floats, zeroed here; rows: n 2B doubles. */
PF_T static void PF_FN(rows)(const ds__pairs *pp, const float *fring, size_t head0, size_t r0,
                             size_t r1, double *acc, float *facc, double *rows) {
    const size_t n = pp->n;
    memset(acc, 0, pp->npad * PF_BW * sizeof *acc);
    memset(facc, 0, pp->npad * PF_BW * sizeof *facc);
    memset(rows + PF_BW * r0, 0, (r1 - r0) * PF_BW * sizeof *rows);
    const float *hh = fring + 2 * head0;
    const int prefetch = n >= 128; /* the double kernel's rule */
    for (size_t c0 = r0 + 1; c0 < n; c0 += PF_TILE) {
        const size_t c1 = c0 + PF_TILE < n ? c0 + PF_TILE : n;
        if (prefetch) /* a constant in each inlined copy */
            PF_FN(tile)(pp, hh, r0, r1, c0, c1, acc, facc, rows, 1);
        else
            PF_FN(tile)(pp, hh, r0, r1, c0, c1, acc, facc, rows, 0);
    }
    for (size_t j = r0; j < r1; j++)
        for (int v = 0; v < PF_BW; v++)
            acc[PF_BW * j + v] += rows[PF_BW * j + v];
}
