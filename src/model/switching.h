/*
 * switching.h - time-varying delays (docs/model.md, "Time-varying delays"): random switching
 * (switching.c) and deterministic modulation (modulation.c). Internal to the model layer.
 *
 * Both are driven from the Heun step (step.c) through four hooks, and both keep the static run's
 * data structures (ds__pairs) as the kernel sees them:
 *   - ds__tv_block at every time-block start (before the long pairs' block sums), which may ask
 *     the driver to skip those sums (modulation computes every pair at every step);
 *   - ds__tv_step after the short pairs' terms of the corrector's sum (modulation adds its whole
 *     per-step sum there and writes the m = 0 list of that step);
 *   - ds__tv_after after the m = 0 correction (switching applies the events that take effect at
 *     the new index: the next predictor's sum gets the new delays' terms in place of the old);
 *   - ds__tv_initial_sum at create (modulation's sum at t = 0).
 *
 * Link numbering: with symmetric delays link q is pair q of ds__pairs (row j, receivers i > j
 * ascending) and serves both directions; with asymmetric draws link q < npairs is the direction
 * i <- j of pair q (ds__pairs.s) and link npairs + q the direction j <- i (ds__pairs.s_t).
 *
 * Everything that decides a delay is a pure function of (delay_seed, link, step index), so a
 * restart from a checkpoint (which recreates the swarm and restores k, the ring and D) needs no
 * extra state: the first block after it rebuilds the switching state for its k from scratch,
 * with the same bits as the uninterrupted run.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_SWITCHING_H
#define DS_SWITCHING_H

#include "internal.h"

typedef struct ds__tv ds__tv;
typedef struct ds__mod ds__mod;

/* The checks, the delay bounds (for switching the largest value the law's inversion can return,
 * quantile(1 - 2^-53), to which every redraw is clamped; for modulation the static bound times
 * 1 + |eps|) and the bytes (33 per link for switching, 16 per directed pair and the per-chunk
 * sums for modulation) are the coupling entries ds__coupling_switching and
 * ds__coupling_modulation (coupling.h, timevarying.c). Their pieces from here: the largest
 * delay a redraw can give (the law's quantile at 1 - 2^-53), the switching's bytes. */
double ds__switch_tau_max(const ds_delay_dist *d);
double ds__switch_bytes(const ds_params *p);

/* NULL in *out when neither is on. Otherwise widens pp's ring to the bound (pp->L, and the short
 * list's offsets with it) and takes over pp's short and m = 0 lists (their arrays are reallocated
 * here, still freed by ds__pairs_release). DS_ERR_NOMEM, DS_ERR_INVALID. */
ds_status ds__tv_create(const ds_params *p, ds__pairs *pp, ds__tv **out);
void ds__tv_free(ds__tv *tv);
/* The delayed sum at t = 0 into D when the tv computes it (modulation): returns 1; else 0 and the
 * driver uses the static kernel (switching: the delays at t = 0 are the static ones). */
int ds__tv_initial_sum(ds__tv *tv, ds__pairs *pp, const double *hist, double *D, int threads);
/* At the start of the block holding step k (kb = k - k mod B), before the long sums. *skip: the
 * driver must not compute them (pp->block stays zero). DS_ERR_NOMEM with nothing changed. */
ds_status ds__tv_block(ds__tv *tv, ds__pairs *pp, uint64_t k, int threads, int *skip);
/* Step k, after the short pairs' terms were added to Dp (the sum at index k + 1 in slot head). */
void ds__tv_step(ds__tv *tv, ds__pairs *pp, const double *hist, size_t head, uint64_t k, double *Dp,
                 int threads);
/* Step k, after the corrector and the m = 0 correction (index k + 1 committed in slot head). */
void ds__tv_after(ds__tv *tv, ds__pairs *pp, const double *hist, size_t head, uint64_t k,
                  double *Dp);

/* ---------------------------------------------------------------- the switching process */

/* One link's delay process, for tests and benchmarks. The stencil s = tau / dt in effect at step
 * index k (the last event with index <= k, else the static draw). */
double ds__switch_stencil_at(const ds__tv *tv, size_t link, uint64_t k);
/* The first event of the link with index > k: its index and its new stencil. */
void ds__switch_next(const ds__tv *tv, size_t link, uint64_t k, uint64_t *index, double *s);
/* The events of window w of the link in time order: their count (at most 64 written), times
 * and new delays. */
int ds__switch_window(const ds__tv *tv, size_t link, uint64_t w, double *times, double *delays);
size_t ds__tv_links(const ds__tv *tv);
/* The modulation of a run (NULL for switching). */
const ds__mod *ds__tv_mod(const ds__tv *tv);

/* ---------------------------------------------------------------- modulation (modulation.c) */

ds_status ds__mod_create(const ds_params *p, ds__pairs *pp, ds__mod **out);
void ds__mod_free(ds__mod *m);
/* out[2i..] += sum_j r_j(t_e - tau_ij(t_e)) at index e in slot head, every pair at its exact
 * modulated delay; writes pp's m = 0 list for that index. Bits independent of threads. */
void ds__mod_sum(ds__mod *m, ds__pairs *pp, const double *hist, size_t head, uint64_t e,
                 double *out, int threads);
/* The stencil s = tau_ij(t_e) / dt of link q (numbering as above) at index e. */
double ds__mod_stencil(const ds__mod *m, const ds__pairs *pp, size_t link, uint64_t e);
double ds__mod_bytes(const ds_params *p);

#endif /* DS_SWITCHING_H */
