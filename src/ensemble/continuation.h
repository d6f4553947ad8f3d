/*
 * continuation.h - the set-up and the steps of a continuation in sigma (the dashed lines of
 * Fig. 2a; `delayswarm continue`). Internal API (ds__), linked by the command line through the
 * static library.
 *
 * A swarm is prepared near one of the closed-form states of the finite swarm with a fixed delay
 * tau = mu (docs/model.md), perturbed by 1% noise from a seed:
 *  - near rotating: all agents at the orbit point R(0) = (rho, 0) plus offsets of size 0.01,
 *    velocity i w R(0) plus 0.01 noise; history: the circular orbit shifted by each agent's
 *    offset;
 *  - near ring: N/2 agents equally spaced turning each way on the ring (phases of the second
 *    half shifted by half a spacing), each phase perturbed by 0.01 rad; history: the exact
 *    circles.
 * Each step then runs one sigma value from the previous step's final state and whole stored
 * past (ds_history).
 */
#ifndef DS_CONTINUATION_H
#define DS_CONTINUATION_H

#include "delayswarm_ensemble.h"

#include <stddef.h>
#include <stdint.h>

/* Collapsed rotating state, fixed delay tau, A = a (N - 1) / N, self-propulsion
 * (alpha - beta |v|^2) v:
 *   w^2 = A (1 - cos w tau),   beta w^2 rho^2 = alpha - A sin(w tau) / w.
 * The lowest root w in (0.02, 2 sqrt(2A) + 1) with rho^2 > 0 (a scan in steps of 0.01 for a
 * sign change, then 100 bisections). DS_ERR_NOT_FOUND if there is none (A = 0, for example). */
ds_status ds__rotating_state(double A, double tau, double alpha, double beta, double *w,
                             double *rho);

/* Ring state of n agents, fixed delay tau (half turning each way):
 *   w^2 = (a/N) (N - 1 + cos w tau),   beta w^2 rho^2 = alpha + (a/N) sin(w tau) / w,
 * by 500 fixed-point iterations from w = sqrt(a). DS_ERR_NOT_FOUND if rho^2 <= 0 or w is not
 * finite (a = 0). */
ds_status ds__ring_state(size_t n, double a, double tau, double alpha, double beta, double *w,
                         double *rho);

typedef enum { DS__BRANCH_ROTATING = 0, DS__BRANCH_RING = 1 } ds__branch;

/* A prepared state: the initial state and the history function of the first step. */
typedef struct {
    size_t n;
    double w, rho;  /* the closed-form state's frequency and radius */
    double *phase;  /* n: phase of each agent at t = 0 */
    double *offset; /* 2n: constant offset of each agent's circle */
    int *sense;     /* n: +1 counter-clockwise, -1 clockwise */
    double *init;   /* 4n: x, y, vx, vy at t = 0 */
} ds__cont_prep;

/* Prepares the branch's state for the swarm of p (its n, a, alpha, beta; the all-to-all graph,
 * no repulsion: the closed forms' model) with the fixed delay tau (the law's mean), from the
 * perturbation seed; every
 * array allocated here (ds__cont_prep_free releases them, also after a failure).
 * DS_ERR_INVALID for n < 2 or n > 2^32 - 1 (the library's limit: the sizes cannot wrap),
 * DS_ERR_NOT_FOUND if the closed-form state does not exist, DS_ERR_NOMEM. */
ds_status ds__cont_prepare(ds__branch branch, const ds_params *p, double tau, uint64_t seed,
                           ds__cont_prep *out);
void ds__cont_prep_free(ds__cont_prep *p);

/* A ds_history_fn over a ds__cont_prep: agent i's circle at time t <= 0. */
void ds__cont_history(void *prep, size_t i, double t, double out[2]);

/* One step: a swarm with the parameters of base (n, a, delay, delay_seed, dt, window, threads;
 * its initial state and history are replaced), started from *h if not NULL, else from prep;
 * integrated to t_step with on_step (may be NULL); its summary in *sm, why it stopped in *why;
 * *h replaced by the new final state's history. On an error *h is freed and NULL. */
ds_status ds__cont_step(const ds_params *base, const ds__cont_prep *prep, ds_history **h,
                        double t_step, ds_step_fn on_step, void *ctx, ds_summary *sm,
                        ds_stop_reason *why);

#endif /* DS_CONTINUATION_H */
