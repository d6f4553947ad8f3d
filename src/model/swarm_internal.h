/*
 * swarm_internal.h - the layout of the swarm object, shared by its creation (swarm.c), the step
 * (step.c), the observables (observe.c), the couplings' entries (coupling.h) and the checkpoint
 * and history-snapshot code (checkpoint.c), which must save and restore all of it; and what
 * those files call of each other.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_SWARM_INTERNAL_H
#define DS_SWARM_INTERNAL_H

#include "internal.h"
#include "graph.h"
#include "repulsion.h"
#include "switching.h"

/* The Wiener increment dW (variance dt) of agent i, component c, over step k: a test's own
 * Brownian path in place of the noise seed's (ds__swarm_set_noise_source). */
typedef double (*ds__noise_fn)(void *ctx, size_t agent, uint64_t k, int comp);

enum { DS__REGIME_NONE, DS__REGIME_COMPACT, DS__REGIME_RING };

enum { OBS_DIST, OBS_SPEED, OBS_VX, OBS_VY, OBS_POL, OBS_ANG, OBS_MSPEED, NOBS };

/* The delay function's context and the function (swarm.c's tau_of): the swarm's own, since
 * regenerated stencils (pairs_regen.c) call it at every block. */
struct ds__tau_ctx {
    const ds_params *p;
    const double *matrix;
    double (*of)(const void *ctx, size_t i, size_t j);
};

/* The delays drawn independently per direction (two per unordered pair). */
static inline int ds__delays_asymmetric(const ds_params *p) {
    return p->delay.kind == DS_DELAY_MATRIX ? p->allow_asymmetric : p->asymmetric_draws;
}

struct ds_swarm {
    ds_params p; /* resolved copy; its pointer fields are NULL */
    size_t n;
    double a_n;            /* a / N */
    double a_self;         /* a (N - 1) / N: the sum skips j = i */
    double *delay_matrix;  /* n * n, owned, only for DS_DELAY_MATRIX */
    double *delay_samples; /* p.delay.nsamples, owned, only for DS_DELAY_EMPIRICAL (p.delay.samples
                              points here) */
    double delay_mean;
    ds__pairs pairs;
    struct ds__tau_ctx tc; /* &p and delay_matrix, for the delay function */
    /* Communication graph (p.graph != DS_GRAPH_ALL): the link kernel's entries (pairs then holds
     * only the block buffers, chunks and short lists, no per-pair stencils: pairs.s is NULL),
     * the owned adjacency of DS_GRAPH_MATRIX (p.graph_matrix points nowhere) and every agent's
     * weighted in-degree (NULL for the all-to-all graph: n - 1 each). */
    ds__links links;
    double *graph_matrix;
    double *degree;
    size_t nlinks; /* directed links */
    /* Agent i's coupling -c_self[i] r_i + c_d[i] D_i (all-to-all with a/N: a_self and a_n) */
    double *c_self, *c_d;
    int uniform;                /* every agent has c_self[0] and c_d[0] (the step's fast loops) */
    double *hist;               /* n * 4L */
    double *r, *v, *D;          /* state at t_k and the delayed sum at t_k, n * 2 each */
    double *acc, *rp, *vp, *Dp; /* scratch of one step */
    /* Repulsion (only with p.repulsion > 0; recomputed from the state at every half step, so a
     * checkpoint needs nothing of it): the kernel's buffers and the force F_i, n * 2. */
    ds__repulsion rep;
    double *frep;
    /* Time-varying delays (switching.h): NULL when off. Its state is a pure function of the
     * parameters and k, rebuilt after a restart, so a checkpoint needs nothing of it. */
    ds__tv *tv;
    /* Noise (p.noise > 0): sqrt(2 D) dW of the current step (n * 2 for velocity noise, n for the
     * heading's), from noise.c; noise_fn replaces the seed's increments (tests). */
    double *dw;
    ds__noise_fn noise_fn;
    void *noise_ctx;
    /* Distance-dependent delays (signal_speed.h): NULL at c = inf. Pure function of the state and
     * the ring, so a checkpoint needs nothing of it. */
    struct ds__signal *sig;
    size_t sig_links; /* its links, 0 without it */
    double *sig_s;    /* per link the delay / dt of the last evaluation: the next one's start */
    double *sig_s2;   /* the evaluation in progress, swapped in when the step succeeds */
    uint64_t k;
    uint64_t block_k; /* start kb of the block in pairs.block (indices kb+1 ..), or UINT64_MAX */
    ds_stop_reason stop;
    /* window averages */
    int window_resolved; /* w1, w2 hold a window */
    int window_pending;  /* automatic: re-resolved from the next ds_swarm_integrate's t_end */
    double w1, w2;
    int have_prev;
    double prev_t, prev[NOBS];
    double integral[NOBS], covered;
    size_t samples;
    /* residence count in the window (observe.c, regime_update): regime (DS__REGIME_*), time in and
     * exits from compact [0] and ring [1] */
    int regime;
    double regime_time[2];
    uint64_t regime_exits[2];
    /* Tangent copies (lyapunov.c, ds_swarm_lyapunov_start): NULL when none; not checkpointed. */
    struct ds__lyap *lyap;
};

/* ---------------------------------------------------------------- the budget (budget.c) */

/* The largest delay the run can see (the law's or matrix's bound, then every coupling's);
 * *travel (if not NULL): the part that is a signal's travel time. */
double ds__tau_bound(const ds_params *p, double *travel);
/* Whether the stencils may be regenerated (nothing but the pair sum reads the stored ones), and
 * whether they are: asked for, or automatic with stored ones above the limit and regenerated ones
 * within it. */
int ds__regen_allowed(const ds_params *p);
int ds__regen_use(const ds_params *p);

/* ---------------------------------------------------------------- step and window */

/* D at t = 0 through the kernel of the run's graph (step.c). */
void ds__swarm_initial_sum(ds_swarm *s);
/* The window (observe.c): set to [t1, t2]; the sample of the current step; a new window from now
 * (DS_ERR_INVALID when t1 is before now). */
void ds__window_resolve(ds_swarm *s, double t1, double t2);
void ds__window_update(ds_swarm *s);
ds_status ds__window_change(ds_swarm *s, double t1, double t2);
/* The forced step path (DS__STEP_*, -1 automatic) and the instruction set of the fused step and
 * the window's sums (step_path.c). */
int ds__step_path(void);
int ds__step_isa(void);

/* ---------------------------------------------------------------- the step's paths (step.c) */

/* The fused Heun step of the agents (heun.c): the state r, v at t_k and the delayed sums D at
 * t_k and Dp at t_{k+1} (copied into Dp from the block's column blk first, unless blk is NULL)
 * give r, v at t_{k+1}, written to the ring's slot head too. cs, cd: every agent's coupling, or
 * NULL when every agent has cs0, cd0; W: the noise increments of noise kind nk (DS__HEUN_NOISE_*,
 * NULL without noise). */
enum { DS__HEUN_NOISE_OFF, DS__HEUN_NOISE_VEL, DS__HEUN_NOISE_HEAD };
typedef struct {
    size_t n, L, head;
    double dt, alpha, beta, cs0, cd0;
    const double *cs, *cd, *D, *blk, *W;
    double *r, *v, *Dp, *hist;
    int nk;
} ds__heun;
/* Whether this build has a fused step (x86-64), the best instruction set of this CPU for it
 * (DS__ISA_AVX512, DS__ISA_AVX2 or DS__ISA_SCALAR, the last meaning SSE2), and whether the CPU
 * runs a given one. */
int ds__heun_available(void);
int ds__heun_isa(void);
int ds__heun_isa_supported(int isa);
/* One fused step with the given instruction set; returns whether the new state is finite. */
int ds__heun_fused(const ds__heun *hp, int isa);

/* The sums of the observables (observe.c's observe_vec, same bits) with the instruction set isa
 * (DS__ISA_AVX512: four agents per register; any other: SSE2, one agent): the centre of mass and
 * mean velocity (x, y each, divided by n), then the sums over agents of the distance to the centre,
 * speed, angular momentum and heading (x, y). Only where ds__heun_available. */
void ds__heun_observe(size_t n, const double *r, const double *v, int isa, double out[9]);

/* The two-pass step (predictor over all agents, the rest of the sum, corrector) or the fused
 * one (both halves per agent in one pass, where the sum allows it; step.c). Same bits. */
enum {
    DS__STEP_TWO_PASS = 0,
    DS__STEP_FUSED_SSE2 = 1,
    DS__STEP_FUSED_AVX2 = 2,
    DS__STEP_FUSED_AVX512 = 3
};
/* Tests: the path of every later step (-1: automatic, the fused one on the best instruction set
 * where it applies); 0 for a path this build or CPU does not have. */
int ds__swarm_force_step(int path);

/* ---------------------------------------------------------------- tangents (lyapunov.c) */

/* Around a step of a swarm with tangent copies (step.c): before (once the step's noise is drawn),
 * the step's Jacobians from the state at t_k; after the swarm's step (finite), the step counted as
 * pending for the copies, which take their pending steps when DS__LYAP_LAG are pending or a QR is
 * due, and then, every QR interval, their re-orthonormalisation (DS_ERR_NOMEM when its record
 * cannot grow). */
void ds__lyap_before(ds_swarm *s);
ds_status ds__lyap_after(ds_swarm *s);
void ds__lyap_free(struct ds__lyap *ly);

/* ---------------------------------------------------------------- noise (noise.c) */

/* Two standard normals of agent `agent` at step k from the noise seed (Box-Muller of one draw). */
void ds__noise_normal2(uint64_t seed, size_t agent, uint64_t k, double z[2]);
/* sqrt(2 D) dW of every agent over step k into w (2 per agent, or 1 for the heading noise). */
void ds__noise_fill(const ds_swarm *s, uint64_t k, double *w);
/* Tests: the increments from fn (NULL: the noise seed's again). */
void ds__swarm_set_noise_source(ds_swarm *s, ds__noise_fn fn, void *ctx);

#endif /* DS_SWARM_INTERNAL_H */
