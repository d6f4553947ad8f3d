/*
 * signal_speed.h - delays that grow with the distance a signal travels (docs/model.md, "Finite
 * signal speed"): tau_ij(t) = tau0_ij + |r_i(t) - r_j(t - tau_ij(t))| / c, or with signal_explicit
 * tau0_ij + |r_i(t) - r_j(t)| / c. Internal to the model layer (signal_speed.c,
 * signal_speed_kernel.h).
 *
 * Every delay changes at every evaluation, and with the receiver's own position, so the
 * time-block kernel does not apply: the sum over every link is evaluated at every step, once, at
 * t_{k+1} with the receivers at the predicted positions, and serves both the corrector and the
 * next predictor, as the constant-delay sum does (swarm.c). The receiver's predicted position
 * differs from the committed one by O(dt^2), so the predictor's sum is off by O(dt^2) and the
 * step's local error stays O(dt^3): second order (tests/test_signal.c). A source's index k+1,
 * read by a delay below dt, is its predicted position in the ring, as in the constant-delay
 * corrector; it is not corrected afterwards. Each evaluation starts every link's iteration from
 * its delay at the previous evaluation (one step earlier: Newton then needs two or three passes
 * where the explicit start needs about five), kept per link in the swarm and saved in the
 * checkpoint, so that a restart iterates from the same starts and gives the same bits; the sum
 * is kept in D.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_SIGNAL_SPEED_H
#define DS_SIGNAL_SPEED_H

#include "internal.h"

typedef struct ds__signal ds__signal;

/* signal_speed, signal_explicit, signal_range of p: DS_PARAM_SIGNAL_SPEED or
 * DS_PARAM_SIGNAL_RANGE with a reason (range, time-varying delays, the delayed repulsion). */
ds_status ds__signal_check(const ds_params *p, ds_param_id *field, char *msg, size_t len);
/* The largest delay of a run whose delays without the distance term are at most bound:
 * bound + signal_range / c (bound itself at c = inf). */
double ds__signal_tau_bound(const ds_params *p, double bound);
/* Extra bytes (estimate): 12 per directed link and the per-receiver offsets. */
double ds__signal_bytes(const ds_params *p);

/* NULL in *out at c = inf. Otherwise the links (every ordered pair, or the graph's in-lists) with
 * tau0_ij / dt from tau(ctx, i, j) and their weights, and pp's ring widened to the largest delay
 * (max tau0 + signal_range / c). DS_ERR_NOMEM, DS_ERR_INVALID (a graph that cannot be built). */
ds_status ds__signal_create(const ds_params *p, ds__pairs *pp,
                            double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                            ds__signal **out);
void ds__signal_free(ds__signal *g);
/* out[2i..2i+1] = sum_j A_ij r_j(t_e - tau_ij) at the index e in ring slot head, with receiver i
 * at pos[2i..2i+1] and every delay solved (signal_speed.c). sin (ds__signal_links doubles, in
 * the links' order) holds each link's delay / dt of the previous evaluation, the start of this
 * one (cold: start from the explicit delay instead; sin is still read, its values unused, so it
 * must point at initialised memory); sout gets this one's. sout may be sin, but the driver keeps
 * them apart so that a refused step leaves its starts as they were. DS_ERR_RANGE when a signal
 * would travel farther than signal_range, or a delay's fixed point is not attracting (a source
 * moving towards the receiver as fast as the signal), or an iteration does not converge; out and
 * sout are then unspecified. Bits independent of the thread count and of the instruction-set path.
 */
ds_status ds__signal_sum(const ds__signal *g, const double *pos, const double *hist, size_t head,
                         double *out, const double *sin, double *sout, int cold, int threads);
/* The number of links (every ordered pair, or the graph's directed links). */
size_t ds__signal_links(const ds__signal *g);
/* Tests: the delay tau_ij / dt of link i <- j solved alone from the explicit start, at the index
 * in slot head with receiver i at (xi, yi); -1 for an absent link. */
double ds__signal_stencil(const ds__signal *g, const double *hist, size_t head, size_t i, size_t j,
                          double xi, double yi);
/* The instruction-set path the sum uses (ds__cpu_isa's, AVX-512 running the AVX2 body). */
int ds__signal_isa(void);

#endif /* DS_SIGNAL_SPEED_H */
