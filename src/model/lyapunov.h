/*
 * lyapunov.h - the tangent copies' object, shared by their step and results (lyapunov.c) and
 * their re-orthonormalisation (lyapunov_qr.c).
 *
 * Per copy c: its history ring hist + c hlen (the swarm's layout: per agent 4 L doubles, slots s
 * and s + L equal), its state r, v + 2 n c, its delayed sums D, Dp + 2 n c (at t_k and, in a
 * step, t_{k+1}), its long pairs' block sums block + c blen (64-byte aligned); where the float
 * kernel serves, its float ring fring + c fhlen too, or (fonly) instead of hist. Every part is
 * linear in the copy, so a linear combination of copies is applied to all of them.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_LYAPUNOV_H
#define DS_LYAPUNOV_H

#include "internal.h"

#include <stddef.h>
#include <stdint.h>

/* Fields of one step's Jacobians in jac, each 2 n doubles, agent q's (x, y) lanes at 2 q (so a
 * vector of any width loads consecutive agents): J(v_k)'s diagonal (xx, yy) and off-diagonal
 * (xy, xy), the same of J(v~). The constant fields jc: (c_self, c_self), then (c_d, c_d). */
enum { DS__LYAP_JAC = 4 };

/* The most steps the copies lag the swarm (ds__lyap_after): their steps wait, with each swarm
 * step's Jacobians (and heading noise), until this many are pending, a QR is due or something
 * reads them (ds__lyap_sync); then each copy (each group of four) takes all of them in turn, so
 * its ring stays in the caches from one of its blocks to the next (docs/benchmarks.md, "The
 * copies' steps deferred"). The same operations in the same order per copy: the same bits for
 * any lag (tests/test_lyapunov.c). Fewer where the buffered Jacobians would pass DS__LYAP_BUF. */
enum { DS__LYAP_LAG = 64 };
#define DS__LYAP_BUF ((size_t)4 << 20)

struct ds__lyap {
    size_t K, n, L;
    size_t hlen; /* doubles of a copy's ring, n 4 L + 8 as the swarm's */
    size_t blen; /* doubles of a copy's block, npad 2 B */
    uint64_t k0; /* the swarm's step at the start */
    uint64_t every;
    size_t batches;
    uint64_t block_k; /* as the swarm's: the block in the copies' block buffers, or UINT64_MAX */
    double *hist, *r, *v, *D, *Dp, *block; /* per copy: hlen, 2n, 2n, 2n, 2n, blen */
    double *jc;                            /* the constant fields (above), 2 x 2 n */
    double *jac;                           /* per pending step DS__LYAP_JAC fields of 2 n (above) */
    double *wbuf; /* per pending step the heading noise's (cos, sin) per agent; NULL without */
    size_t lag;   /* the most pending steps (DS__LYAP_LAG or fewer) */
    size_t pend;  /* steps the swarm took that the copies have not: swarm steps kfirst .. */
    uint64_t kfirst;
    double *acc, *rp, *vp; /* one copy's predictor */
    double *logs, *tend;   /* per interval: K logs of the norms, its end time */
    size_t nint, cap;
    double *gram;      /* K x K scratch of the QR */
    double *rlog;      /* K: log of R_cum's diagonal since the copies were last orthonormalised */
    size_t transforms; /* QRs that orthonormalised the copies (Q = U R^-1 or Gram-Schmidt) */
    int always;        /* tests: orthonormalise at every QR (0: only where needed) */
    int full_gram;     /* tests: the ring's Gram matrix in one pass at every QR (0: by blocks) */
    uint64_t nqr;      /* QRs done */
    uint64_t valid;    /* the first QR whose block Gram (below) holds the ring as it is now */
    size_t nbk;        /* intervals' block Grams kept: L / every + 2, or 0 where every >= L */
    double *gblk;      /* nbk x SUBS x K x K: the Gram of the ring's slots written in sub-block s of
                        * QR j's interval, at (j % nbk) SUBS + s */
    double *gscr;      /* the Gram's scratch: ds__lyap_gram_scratch(K, L) doubles */
    /* Where every < L: per copy (slen = 2 n every doubles), the positions its steps committed in
     * the current QR interval, slot-major (the interval's step p from 0 at slog + c slen + 2 n p)
     * and as its ring holds them (float-rounded where fonly): the Gram of the interval's slots
     * reads them contiguously instead of each agent's few slots in the ring. NULL otherwise. */
    double *slog;
    size_t slen;
    /* The four-copy long-pair kernel (pairs_multi.c): copies 0 .. 4 groups - 1 by groups of 4
     * (0: every copy through ds__pairs_long). mring: per group n ds__multi_stride(L) doubles, the
     * group's ring, kept equal to its copies' rings (every committed slot, and all of it after a
     * QR that changed the copies); mblock: one group's block sums (npad DS__MULTI_BLEN); mscratch:
     * the kernel's scratch. */
    size_t groups;
    double *mring, *mblock, *mscratch;
    /* The float kernel (pairs_float.c) for the copies outside the groups, where it serves:
     * fring, per copy fhlen floats, the copy's ring rounded to float, kept equal to it as mring
     * is; fscratch, the kernel's scratch. NULL: every copy's long pairs in double. */
    size_t fhlen, fbuf; /* fbuf: the scratch's buffers (ds__pairs_float_buffers at the start) */
    float *fring;
    double *fscratch;
    /* 1 where no pair is short (no kernel reads a copy's double ring): the float ring is the
     * copy's whole history, hist is NULL after the start, the steps write only the float slots,
     * and the QR's Gram matrix and transforms read and write the float rings (each transformed
     * value computed in double, then rounded). */
    int fonly;
};

/* Copy c's double ring, or NULL where the copies keep only their float rings (ly->fonly). */
static inline double *ds__lyap_ring(const struct ds__lyap *ly, size_t c) {
    return ly->hist ? ly->hist + c * ly->hlen : NULL;
}

/* The copies' pending steps taken now (lyapunov.c): before anything reads their state. */
void ds__lyap_sync(ds_swarm *s);
/* Tests: the lag of the next ds_swarm_lyapunov_start (0: the default, DS__LYAP_LAG). */
void ds__lyap_set_lag(size_t lag);

#if defined(__x86_64__) && defined(__GNUC__)
#define DS__LYAP_FAST 1
/* One copy's arrays for its fused step from t_k (lyapunov_step.c): the step's Jacobians J, the
 * constant fields C, the sums D at t_k, the long pairs' block column blk (or NULL: Dp holds the
 * sums at t_{k+1} already), the heading noise W (or NULL); r, v, Dp are updated, and the
 * committed slot head (head and head + L) of the ring hist and of the float ring fhist, each
 * unless NULL, and the step's row slog of the copy's slot log (unless NULL: as hist holds the
 * positions, or as fhist where hist is NULL). */
typedef struct {
    const double *J, *C, *D, *blk, *W;
    double *r, *v, *Dp, *hist, *slog;
    float *fhist;
    size_t n2, L, head;
    double dt;
} ds__lyap_fused;
/* The fused step of every agent, with the widest of SSE2, AVX2 (isa >= DS__ISA_AVX2) and AVX-512F
 * (isa DS__ISA_AVX512) that the CPU has; the same bits for every width. */
void ds__lyap_fused_step(const ds__lyap_fused *f, size_t n, int isa);
/* Every agent's Jacobians of the swarm's next step (from its state at t_k, before the step) into
 * J, with SSE2 or (isa DS__ISA_AVX512) AVX-512F: the same bits as lyapunov.c's portable loop. */
void ds__lyap_jacobians_fast(const ds_swarm *s, const struct ds__lyap *ly, double *J, int isa);
#endif

/* Tests: whether ds_swarm_lyapunov_start gives copies to the four-copy kernel: 1 (the default)
 * where it serves on AVX-512F (lyapunov_multi.c), 2 where it serves on any path, 0 never. */
void ds__lyap_allow_multi(int on);

/* Tests: whether ds_swarm_lyapunov_start gives the copies the float kernel where it serves
 * (1, the default: their history only in float where no pair is short, ly->fonly; 2: the float
 * kernel with the double rings kept) or keeps them in double (0). */
void ds__lyap_allow_float(int on);

/* lyapunov_multi.c, the float kernel: at the start (after the copies' rings are set; before
 * ds__lyap_multi_start, which then forms no groups), the float rings and scratch where the
 * kernel serves (ds__lyap_float_serves; DS_ERR_NOMEM); all float rings again from the copies'
 * (after a QR changed them; each step's slot is written with the double ring's, by the fused
 * step or the corrector); copy c's long sums at a block start (ring slot head0) into its block
 * buffer. */
int ds__lyap_float_serves(const ds_swarm *s);
ds_status ds__lyap_float_start(const ds_swarm *s, struct ds__lyap *ly);
void ds__lyap_float_sync(struct ds__lyap *ly);
void ds__lyap_float_block(const ds_swarm *s, struct ds__lyap *ly, size_t c, size_t head0);

/* lyapunov_multi.c: at the start (after the copies' rings are set), the groups, their rings and
 * buffers (DS_ERR_NOMEM; groups 0 where the kernel does not serve); the group rings again from the
 * copies' (after a QR changed them); the committed slot head of group g's four copies into its
 * ring; at a block start (ring slot head0), group g's long sums into its copies' block buffers. */
ds_status ds__lyap_multi_start(const ds_swarm *s, struct ds__lyap *ly);
void ds__lyap_multi_sync(struct ds__lyap *ly);
void ds__lyap_multi_slot(struct ds__lyap *ly, size_t g, size_t head);
void ds__lyap_multi_block(ds_swarm *s, struct ds__lyap *ly, size_t g, size_t head0);

/* The QR of the K copies in the inner product of the discretised state (the public header's:
 * dr.dr + dv.dv now plus 1/L times dr.dr over the ring's L slots); logn[c] = log of R's diagonal
 * entry c (the growth of column c since the last QR). ds__lyap_qr: the Gram matrix in one pass
 * over the copies and its Cholesky factor R_cum (the copies' growth since they were last
 * orthonormalised: logn is its log diagonal minus the last QR's, rlog); the copies are
 * orthonormalised, Q = U R_cum^-1 in a second pass, only where a pivot ratio falls below 1e-2 or
 * a log of R_cum leaves [-50, 50] (or always, ly->always); where the Cholesky factorisation
 * loses its accuracy (a pivot below 1e-8 of its column's squared norm: columns nearly dependent),
 * modified Gram-Schmidt instead, ds__lyap_mgs (K^2 / 2 passes), which always orthonormalises. A
 * column that vanished gives -inf or NaN. */
void ds__lyap_qr(struct ds__lyap *ly, double *logn);
/* The sub-blocks of a QR interval whose Gram matrices are kept (every / SUBS steps each, the
 * last ones empty where every < SUBS), and the doubles of the Gram's scratch (gscr). */
enum { DS__LYAP_SUBS = 4 };
size_t ds__lyap_gram_scratch(size_t K, size_t L);
void ds__lyap_mgs(struct ds__lyap *ly, double *logn);

#endif /* DS_LYAPUNOV_H */
