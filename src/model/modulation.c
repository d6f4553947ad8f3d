/*
 * modulation.c - the delayed sum with every delay modulated in time (switching.h, docs/model.md
 * "Time-varying delays"): tau_ij(t) = tau_ij (1 + eps sin(omega t + phi_ij)).
 *
 * Every delay changes at every step, so the time-block kernel (one stencil per pair for B steps)
 * does not apply: this is a per-step kernel over the pairs j < i, row j outermost as in pairs.c,
 * each pair's stencil evaluated at the exact delay of the step. The sine is not evaluated per
 * pair: with S = sin(omega t_e), C = cos(omega t_e) once per step and c = s0 eps cos(phi),
 * d = s0 eps sin(phi) once per pair, s(t_e) = s0 + (c S + d C) (s = tau / dt), the same number up
 * to rounding. Rows are grouped in ds__pairs' chunks (fixed by n alone), each with its own sums,
 * reduced in chunk order, so the bits do not depend on the thread count; the loop is one C body
 * on every instruction-set path (the -ffp-contract=off build never fuses), so nor on the path.
 * Pairs whose modulated delay falls below dt (m = 0) are written to pp's m = 0 list for the
 * driver's correction, chunk by chunk in chunk order, into room counted at create (the pairs
 * with s0 (1 - |eps|) < 2 can get there).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "switching.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ds__mod {
    double omega, dt, sb; /* sb: the largest stencil, smax (1 + |eps|); every stencil is clamped */
    double *c, *d;        /* per pair, direction i <- j (with s = pp->s) */
    double *ct, *dt_t;    /* direction j <- i with s = pp->s_t; NULL when symmetric */
    double *acc;          /* nchunks * npad * 2 */
    double *rows;         /* n * 2: the rows' own sums between column tiles */
    size_t *zoff;         /* nchunks + 1: each chunk's room in the m = 0 list */
    size_t *zcnt;         /* nchunks */
};

static double phase(uint64_t seed, uint32_t a, uint32_t b, uint32_t dir) {
    uint32_t ctr[4] = {a, b, 0, dir << 31};
    double u[2];
    ds__uniform2(seed, DS__TAG_MODULATION, ctr, u);
    return 6.283185307179586 * u[0]; /* 2 pi */
}

void ds__mod_free(ds__mod *m) {
    if (!m)
        return;
    free(m->c);
    free(m->d);
    free(m->ct);
    free(m->dt_t);
    free(m->acc);
    free(m->rows);
    free(m->zoff);
    free(m->zcnt);
    free(m);
}

double ds__mod_bytes(const ds_params *p) {
    double n = (double)p->n, pairs = n * (n - 1.0) / 2.0;
    double chunks = p->n >= 2 && p->n <= UINT32_MAX ? (double)ds__pairs_nchunks(p->n) : 32.0;
    return pairs * 16.0 * (p->asymmetric_draws ? 2.0 : 1.0) + chunks * (n + 8.0) * 16.0 +
           chunks * 16.0 + sizeof(struct ds__mod);
}

/* The room of each chunk in the m = 0 list, and the list's arrays grown to it. */
static ds_status zero_room(ds__mod *m, ds__pairs *pp, double eps) {
    const size_t nc = pp->nchunks;
    m->zoff = calloc(nc + 1, sizeof *m->zoff);
    m->zcnt = calloc(nc, sizeof *m->zcnt);
    if (!m->zoff || !m->zcnt)
        return DS_ERR_NOMEM;
    const double low = 1.0 - fabs(eps);
    for (size_t c = 0; c < nc; c++) {
        size_t cnt = 0;
        for (size_t q = pp->row_start[pp->chunk_row[c]]; q < pp->row_start[pp->chunk_row[c + 1]];
             q++)
            cnt += (pp->s[q] * low < 2.0) + ((pp->s_t ? pp->s_t[q] : pp->s[q]) * low < 2.0);
        m->zoff[c + 1] = m->zoff[c] + cnt;
    }
    size_t z = m->zoff[nc] ? m->zoff[nc] : 1;
    uint32_t *r = realloc(pp->zero_recv, z * sizeof *r);
    if (r)
        pp->zero_recv = r;
    uint32_t *s = realloc(pp->zero_src, z * sizeof *s);
    if (s)
        pp->zero_src = s;
    double *w = realloc(pp->zero_w, z * sizeof *w);
    if (w)
        pp->zero_w = w;
    return r && s && w ? DS_OK : DS_ERR_NOMEM;
}

ds_status ds__mod_create(const ds_params *p, ds__pairs *pp, ds__mod **out) {
    ds__mod *m = calloc(1, sizeof *m);
    *out = NULL;
    if (!m)
        return DS_ERR_NOMEM;
    const size_t np = pp->npairs, n = pp->n;
    const double eps = p->modulation_eps;
    m->omega = p->modulation_omega;
    m->dt = p->dt;
    m->c = malloc(np * sizeof *m->c);
    m->d = malloc(np * sizeof *m->d);
    m->acc = malloc(pp->nchunks * pp->npad * 2 * sizeof *m->acc);
    m->rows = malloc(n * 2 * sizeof *m->rows);
    ds_status st = DS_ERR_NOMEM;
    if (!m->c || !m->d || !m->acc || !m->rows)
        goto fail;
    if (pp->s_t &&
        (!(m->ct = malloc(np * sizeof *m->ct)) || !(m->dt_t = malloc(np * sizeof *m->dt_t))))
        goto fail;
    double smax = 0.0;
    for (size_t j = 0, q = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++, q++) {
            double ph = phase(p->delay_seed, (uint32_t)(pp->s_t ? i : j),
                              (uint32_t)(pp->s_t ? j : i), pp->s_t != NULL);
            m->c[q] = pp->s[q] * eps * cos(ph);
            m->d[q] = pp->s[q] * eps * sin(ph);
            smax = pp->s[q] > smax ? pp->s[q] : smax;
            if (pp->s_t) {
                ph = phase(p->delay_seed, (uint32_t)j, (uint32_t)i, 1);
                m->ct[q] = pp->s_t[q] * eps * cos(ph);
                m->dt_t[q] = pp->s_t[q] * eps * sin(ph);
                smax = pp->s_t[q] > smax ? pp->s_t[q] : smax;
            }
        }
    m->sb = smax * (1.0 + fabs(eps));
    if (!(m->sb <= (double)(INT32_MAX - 4 - DS__BLOCK))) {
        st = DS_ERR_INVALID;
        goto fail;
    }
    if ((st = zero_room(m, pp, eps)) != DS_OK)
        goto fail;
    size_t L = (size_t)(int32_t)m->sb + 3 + DS__BLOCK;
    pp->L = L > pp->L ? L : pp->L;
    pp->nshort = 0; /* every pair is summed here, at every step */
    memset(pp->short_start, 0, (n + 1) * sizeof *pp->short_start);
    pp->nzero = 0;
    *out = m;
    return DS_OK;
fail:
    ds__mod_free(m);
    return st;
}

/* The stencil at one step, clamped into [0, sb] (rounding could leave it a hair outside). */
static inline double stencil(double s0, double c, double d, double S, double C, double sb) {
    double s = s0 + (c * S + d * C);
    s = s > 0.0 ? s : 0.0;
    return s < sb ? s : sb;
}

double ds__mod_stencil(const ds__mod *m, const ds__pairs *pp, size_t link, uint64_t e) {
    const double t = (double)e * m->dt, S = sin(m->omega * t), C = cos(m->omega * t);
    if (link < pp->npairs)
        return stencil(pp->s[link], m->c[link], m->d[link], S, C, m->sb);
    size_t q = link - pp->npairs;
    return stencil(pp->s_t[q], m->ct[q], m->dt_t[q], S, C, m->sb);
}

/* One pair's term: the stencil at this step, its weights, the three nodes of the window at
 * h + offset; *mm gets m. */
static inline void pair_term(double s, int32_t lm2, const double *h, double t[2], double w[3],
                             int32_t *mm) {
    int32_t m = (int32_t)s;
    ds__lagrange3(s - (double)m, w);
    h += 2 * (int64_t)(lm2 - m);
    t[0] = (w[0] * h[0] + w[1] * h[2]) + w[2] * h[4];
    t[1] = (w[0] * h[1] + w[1] * h[3]) + w[2] * h[5];
    *mm = m;
}

/* Receivers per column tile: their history windows stay in L2 while the chunk's rows pass over
 * them (as in pairs.c); tiling changes no output's order of operations. */
enum { TILE = 128 };

/* One chunk of rows [r0, r1) into acc (n * 2, zeroed here), the rows' own sums in rows (their
 * slots); its m = 0 entries from z on. Per receiver i: the rows j < i in increasing j, then its
 * own row's sum over i' > i in increasing i', as in pairs.c. */
static size_t mod_rows(const ds__mod *m, ds__pairs *pp, const double *hh, double S, double C,
                       size_t r0, size_t r1, double *acc, double *rows, size_t z) {
    const size_t n = pp->n, stride = 4 * pp->L;
    const int32_t lm2 = (int32_t)pp->L - 2;
    const size_t z0 = z;
    memset(acc, 0, n * 2 * sizeof *acc);
    memset(rows + 2 * r0, 0, (r1 - r0) * 2 * sizeof *rows);
    for (size_t c0 = r0 + 1; c0 < n; c0 += TILE) {
        const size_t c1 = c0 + TILE < n ? c0 + TILE : n;
        for (size_t j = r0; j < r1 && j + 1 < c1; j++) {
            const double *hj = hh + j * stride;
            const size_t i0 = j + 1 > c0 ? j + 1 : c0;
            double rx = rows[2 * j], ry = rows[2 * j + 1];
            for (size_t i = i0, q = pp->row_start[j] + (i0 - j - 1); i < c1; i++, q++) {
                double w[3], t[2];
                int32_t mm;
                pair_term(stencil(pp->s[q], m->c[q], m->d[q], S, C, m->sb), lm2, hj, t, w, &mm);
                acc[2 * i] += t[0];
                acc[2 * i + 1] += t[1];
                if (mm == 0) {
                    pp->zero_recv[z] = (uint32_t)i;
                    pp->zero_src[z] = (uint32_t)j;
                    pp->zero_w[z++] = w[2];
                }
                if (pp->s_t) {
                    pair_term(stencil(pp->s_t[q], m->ct[q], m->dt_t[q], S, C, m->sb), lm2,
                              hh + i * stride, t, w, &mm);
                } else { /* the same stencil and weights both ways */
                    const double *h = hh + i * stride + 2 * (int64_t)(lm2 - mm);
                    t[0] = (w[0] * h[0] + w[1] * h[2]) + w[2] * h[4];
                    t[1] = (w[0] * h[1] + w[1] * h[3]) + w[2] * h[5];
                }
                rx += t[0];
                ry += t[1];
                if (mm == 0) {
                    pp->zero_recv[z] = (uint32_t)j;
                    pp->zero_src[z] = (uint32_t)i;
                    pp->zero_w[z++] = w[2];
                }
            }
            rows[2 * j] = rx;
            rows[2 * j + 1] = ry;
        }
    }
    /* Row j's own sum after every earlier row of the chunk has added to receiver j. */
    for (size_t j = r0; j < r1; j++) {
        acc[2 * j] += rows[2 * j];
        acc[2 * j + 1] += rows[2 * j + 1];
    }
    return z - z0;
}

/* One step's chunks (ds__chunks_run's context). */
typedef struct {
    ds__mod *m;
    ds__pairs *pp;
    const double *hh;
    double S, C, *out;
} mod_ctx;

static void mod_chunk(void *ctx, size_t c, int t) {
    const mod_ctx *k = ctx;
    ds__mod *m = k->m;
    const ds__pairs *pp = k->pp;
    (void)t;
    m->zcnt[c] = mod_rows(m, k->pp, k->hh, k->S, k->C, pp->chunk_row[c], pp->chunk_row[c + 1],
                          m->acc + c * pp->npad * 2, m->rows, m->zoff[c]);
}

/* Outputs [i0, i1) of the 2n: chunk order per output. */
static void mod_fold(void *ctx, size_t i0, size_t i1) {
    const mod_ctx *k = ctx;
    const size_t nc = k->pp->nchunks, np2 = k->pp->npad * 2;
    const double *acc = k->m->acc;
    for (size_t i = i0; i < i1; i++) {
        double sum = acc[i];
        for (size_t c = 1; c < nc; c++)
            sum += acc[c * np2 + i];
        k->out[i] += sum;
    }
}

void ds__mod_sum(ds__mod *m, ds__pairs *pp, const double *hist, size_t head, uint64_t e,
                 double *out, int threads) {
    const size_t nc = pp->nchunks;
    const double t = (double)e * m->dt;
    mod_ctx k = {m, pp, hist + 2 * head, sin(m->omega * t), cos(m->omega * t), out};
    ds__chunks_run_fold(nc, threads, mod_chunk, mod_fold, 2 * pp->n, &k);
    size_t z = 0; /* the chunks' m = 0 entries, packed in chunk order */
    for (size_t c = 0; c < nc; c++) {
        memmove(pp->zero_recv + z, pp->zero_recv + m->zoff[c], m->zcnt[c] * sizeof *pp->zero_recv);
        memmove(pp->zero_src + z, pp->zero_src + m->zoff[c], m->zcnt[c] * sizeof *pp->zero_src);
        memmove(pp->zero_w + z, pp->zero_w + m->zoff[c], m->zcnt[c] * sizeof *pp->zero_w);
        z += m->zcnt[c];
    }
    pp->nzero = z;
}
