/*
 * lyapunov.h - the tangent copies' object, shared by their step and results (lyapunov.c) and
 * their re-orthonormalisation (lyapunov_qr.c).
 *
 * Per copy c: its history ring hist + c hlen (the swarm's layout: per agent 4 L doubles, slots s
 * and s + L equal), its state r, v + 2 n c, its delayed sums D, Dp + 2 n c (at t_k and, in a
 * step, t_{k+1}), its long pairs' block sums block + c blen (64-byte aligned). Every part is
 * linear in the copy, so a linear combination of copies is applied to all of them.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_LYAPUNOV_H
#define DS_LYAPUNOV_H

#include "internal.h"

#include <stddef.h>
#include <stdint.h>

/* Fields of jac, each 2 n doubles, agent q's (x, y) lanes at 2 q (so a vector of any width loads
 * consecutive agents): J(v_k)'s diagonal (xx, yy) and off-diagonal (xy, xy), the same of J(v~),
 * then (c_self, c_self) and (c_d, c_d). */
enum { DS__LYAP_JAC = 6 };

struct ds__lyap {
    size_t K, n, L;
    size_t hlen; /* doubles of a copy's ring, n 4 L + 8 as the swarm's */
    size_t blen; /* doubles of a copy's block, npad 2 B */
    uint64_t k0; /* the swarm's step at the start */
    uint64_t every;
    size_t batches;
    uint64_t block_k; /* as the swarm's: the block in the copies' block buffers, or UINT64_MAX */
    double *hist, *r, *v, *D, *Dp, *block; /* per copy: hlen, 2n, 2n, 2n, 2n, blen */
    double *r0, *v0, *D0;                  /* the swarm at t_k before its step */
    double *jac;                           /* DS__LYAP_JAC fields of 2 n (above) */
    double *acc, *rp, *vp;                 /* one copy's predictor */
    double *logs, *tend;                   /* per interval: K logs of the norms, its end time */
    size_t nint, cap;
    double *gram;      /* K x K scratch of the QR */
    double *rlog;      /* K: log of R_cum's diagonal since the copies were last orthonormalised */
    size_t transforms; /* QRs that orthonormalised the copies (Q = U R^-1 or Gram-Schmidt) */
    int always;        /* tests: orthonormalise at every QR (0: only where needed) */
    int full_gram;     /* tests: the ring's Gram matrix in one pass at every QR (0: by blocks) */
    uint64_t nqr;      /* QRs done */
    uint64_t valid;    /* the first QR whose block Gram (below) holds the ring as it is now */
    size_t nbk;        /* block Grams kept: L / every + 2, or 0 where every >= L */
    double *gblk; /* nbk x K x K: QR j's the ring's slots written in its interval, at j % nbk */
    /* The four-copy long-pair kernel (pairs_multi.c): copies 0 .. 4 groups - 1 by groups of 4
     * (0: every copy through ds__pairs_long). mring: per group n ds__multi_stride(L) doubles, the
     * group's ring, kept equal to its copies' rings (every committed slot, and all of it after a
     * QR that changed the copies); mblock: one group's block sums (npad DS__MULTI_BLEN); mscratch:
     * the kernel's scratch. */
    size_t groups;
    double *mring, *mblock, *mscratch;
};

/* Tests: whether ds_swarm_lyapunov_start gives copies to the four-copy kernel: 1 (the default)
 * where it serves on AVX-512F (lyapunov_multi.c), 2 where it serves on any path, 0 never. */
void ds__lyap_allow_multi(int on);

/* lyapunov_multi.c: at the start (after the copies' rings are set), the groups, their rings and
 * buffers (DS_ERR_NOMEM; groups 0 where the kernel does not serve); the group rings again from the
 * copies' (after a QR changed them); the committed slot head of every copy of a group into its
 * group's ring; at a block start (ring slot head0), each group's long sums into its copies'
 * block buffers. */
ds_status ds__lyap_multi_start(const ds_swarm *s, struct ds__lyap *ly);
void ds__lyap_multi_sync(struct ds__lyap *ly);
void ds__lyap_multi_slot(struct ds__lyap *ly, size_t head);
void ds__lyap_multi_blocks(ds_swarm *s, struct ds__lyap *ly, size_t head0);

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
void ds__lyap_mgs(struct ds__lyap *ly, double *logn);

#endif /* DS_LYAPUNOV_H */
