/*
 * delayswarm_model.h - the model layer of delayswarm (src/model): status codes, delay laws,
 * graphs, parameters, the swarm and its step, runs split across processes, history snapshots.
 * Part of the public API; delayswarm.h includes it with every other layer's header.
 *
 * The model:
 *
 * Simulates N self-propelled agents in 2D with linear attraction through one symmetric random
 * delay per pair (Lindley, Mier-y-Teran-Romero, Schwartz, Eq. (1)):
 *
 *   r_i' = v_i
 *   v_i' = (1 - |v_i|^2) v_i - (a/N) sum_{j != i} (r_i(t) - r_j(t - tau_ij))
 *
 * integrated by Heun's method with quadratic Lagrange interpolation of the stored history.
 *
 * Conventions: every function returns a ds_status (DS_OK on success) unless it cannot fail;
 * nothing here exits, aborts or prints. Heap objects are made by *_create and released by *_free;
 * *_free(NULL) does nothing. Pointers passed in are borrowed for the call only unless a field
 * says otherwise; the library copies what it keeps. No function keeps global mutable state, so
 * distinct objects may be used from distinct threads at once (the plotting functions excepted:
 * PLplot itself is not thread-safe).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_MODEL_H
#define DELAYSWARM_MODEL_H

#include "delayswarm_params.h"
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define DS_API __attribute__((visibility("default")))
#else
#define DS_API
#endif

#define DS_VERSION_MAJOR 0
#define DS_VERSION_MINOR 1
#define DS_VERSION_PATCH 0
/* Version of the HDF5 layout written by ds_h5md_*; bumped on any incompatible change. */
#define DS_FORMAT_VERSION 1

/* ---------------------------------------------------------------- status codes */

typedef enum {
    DS_OK = 0,
    DS_ERR_INVALID,    /* a parameter is out of range or inconsistent */
    DS_ERR_NOMEM,      /* an allocation failed */
    DS_ERR_TOO_BIG,    /* the run would need more memory than allowed (see ds_params.max_memory) */
    DS_ERR_IO,         /* a file could not be opened, written or renamed */
    DS_ERR_FORMAT,     /* an input file is malformed */
    DS_ERR_STATE,      /* the object is not in a state that allows the call */
    DS_ERR_EXTERNAL,   /* a dependency (HDF5, PLplot, LAPACK) reported a failure */
    DS_ERR_NOT_FOUND,  /* a requested item does not exist (no root, no such dataset) */
    DS_ERR_RANGE,      /* a run left the range it was sized for: a signal travelling farther than
                          signal_range, or a signal-speed iteration that does not contract (an
                          agent as fast as the signal); the state is that before the step */
    DS_ERR_INTERRUPTED /* the caller's cancel callback asked to stop (ds_swarm_create_cb) */
} ds_status;

/* A caller's request to stop a long computation, polled between units of work (steps, grid
 * cells, rows of pairs): nonzero stops it. ctx is the caller's. */
typedef int (*ds_cancel_fn)(void *ctx);

/* A static English sentence for a status code; never NULL. */
DS_API const char *ds_strerror(ds_status status);

/* Why a run stopped. Separate from ds_status: a diverged run is a result, not an error. */
typedef enum {
    DS_STOP_NONE = 0,   /* still running, or never started */
    DS_STOP_FINISHED,   /* reached the requested time */
    DS_STOP_DIVERGED,   /* a position or velocity became NaN or infinite */
    DS_STOP_INTERRUPTED /* the caller's callback asked to stop */
} ds_stop_reason;

/* "none", "finished", "diverged", "interrupted". */
DS_API const char *ds_stop_reason_name(ds_stop_reason reason);

DS_API const char *ds_version_string(void);

/* ---------------------------------------------------------------- delay distributions */

typedef enum {
    DS_DELAY_FIXED = 0,   /* every pair has tau = mu */
    DS_DELAY_TRUNC_GAUSS, /* Gaussian (mu = tau_0, sigma = tau_1) truncated to [lower, upper] */
    DS_DELAY_MATRIX,      /* an explicit N x N matrix (ds_params.delay_matrix) */
    DS_DELAY_UNIFORM,     /* uniform on [lo, hi] */
    DS_DELAY_GAMMA,       /* shift + Gamma(shape, scale): density x^(shape-1) e^(-x/scale) */
    DS_DELAY_LOGNORMAL,   /* shift + exp(X), X ~ N(m, s^2): m, s are parameters of log tau */
    DS_DELAY_EXPONENTIAL, /* shift + Exp with the given mean (rate 1 / mean) */
    DS_DELAY_MIXTURE,     /* w N(mu1, sigma1^2) + (1 - w) N(mu2, sigma2^2), each component
                             truncated to [lower, upper] on its own (a bimodal law: a local link
                             and a relayed link) */
    DS_DELAY_EMPIRICAL,   /* measured delays: the continuous empirical law, whose cdf rises
                             linearly from each sorted sample to the next (docs/model.md) */
    DS_DELAY_KIND_COUNT
} ds_delay_kind;

/* A delay law. Only the fields of its kind are read; the others keep their defaults. */
typedef struct {
    ds_delay_kind kind; /* default DS_DELAY_TRUNC_GAUSS */
    double mu;          /* tau_0, location of the Gaussian (and the fixed delay); default 2 */
    double sigma;       /* tau_1, scale of the Gaussian; default 0 (then tau = mu exactly) */
    double lower;       /* truncation interval [lower, upper] of the Gaussian and of both */
    double upper;       /* mixture components; default [0, +inf) */
    double lo, hi;      /* uniform: 0 <= lo < hi < inf; default 1, 3 */
    double shape;       /* gamma: shape > 0, default 4 */
    double scale;       /* gamma: scale > 0, default 0.5 */
    double m, s;        /* log-normal: log(tau - shift) ~ N(m, s^2), s > 0; default log 2, 0.25 */
    double mean;        /* exponential: mean > 0 of tau - shift; default 2 */
    double shift;       /* gamma, log-normal, exponential: >= 0, added to every draw; default 0 */
    double w;           /* mixture: weight in [0, 1] of component 1; default 0.5 */
    double mu1, sigma1; /* mixture component 1 (location, scale >= 0); default 1, 0.1 */
    double mu2, sigma2; /* mixture component 2; default 3, 0.1 */
    const double *samples; /* empirical: nsamples >= 2 finite delays >= 0, not all equal,
                              sorted ascending (unsorted samples are refused); the law's cdf is
                              linear between them, through (x_k, k / (nsamples - 1)) at every
                              untied sample (ties: docs/model.md); borrowed for the duration of
                              a call, copied by whatever keeps the law (a swarm, a sweep) */
    size_t nsamples;
} ds_delay_dist;

/* The name stored in files and the JSON summary: "fixed", "truncated_gaussian", "matrix",
 * "uniform", "gamma", "lognormal", "exponential", "mixture", "empirical"; "unknown" otherwise. */
DS_API const char *ds_delay_kind_name(ds_delay_kind kind);
/* Statistics of measured delays x[0..n-1] (any order): out = {count, mean, sample standard
 * deviation (n - 1 in the denominator; 0 for n = 1), min, max}. DS_ERR_INVALID for NULL, n = 0
 * or a non-finite value. */
DS_API ds_status ds_delay_samples_stats(const double *x, size_t n, double out[5]);
/* The paper's law: DS_DELAY_TRUNC_GAUSS, mu = 2, sigma = 0 on [0, inf); every other kind's
 * fields at the defaults stated above. */
DS_API ds_delay_dist ds_delay_dist_default(void);
/* DS_OK if the law's own parameters are valid (every parameter finite where it must be, scales
 * > 0, weights in [0, 1], a support inside [0, inf) holding probability), else DS_ERR_INVALID;
 * ds_delay_dist_check_field also names the offending parameter and gives a reason. For the
 * Gaussian: sigma < 0, lower < 0, lower >= upper with sigma > 0, or mu outside [lower, upper]
 * with sigma = 0 are refused. DS_DELAY_MATRIX is valid here (the matrix is ds_params'). */
DS_API ds_status ds_delay_dist_check(const ds_delay_dist *d);
/* Exact moments of the law (closed forms for every kind). NaN for DS_DELAY_MATRIX. */
DS_API double ds_delay_dist_mean(const ds_delay_dist *d);
DS_API double ds_delay_dist_variance(const ds_delay_dist *d);
/* Density and distribution function at tau (0 density for DS_DELAY_FIXED except at mu). */
DS_API double ds_delay_dist_pdf(const ds_delay_dist *d, double tau);
DS_API double ds_delay_dist_cdf(const ds_delay_dist *d, double tau);
/* Quantile: the tau with cdf(tau) = u, for u in (0, 1). */
DS_API double ds_delay_dist_quantile(const ds_delay_dist *d, double u);
/* The delay of pair (i, j), i != j: a pure function of (seed, min(i,j), max(i,j)), by
 * inversion of one counter-based uniform (ds_delay_dist_quantile). */
DS_API double ds_delay_dist_sample_pair(const ds_delay_dist *d, uint64_t seed, size_t i, size_t j);
/* The delay with which i receives from j when the two directions are drawn independently
 * (ds_params.asymmetric_draws): a pure function of (seed, i, j), tau_ij and tau_ji from
 * distinct counters. */
DS_API double ds_delay_dist_sample_directed(const ds_delay_dist *d, uint64_t seed, size_t i,
                                            size_t j);
/* The one delay with which receiver i hears every other agent (ds_params.asymmetric_draws = 2):
 * a pure function of (seed, i), from the counter that ds_delay_dist_sample_directed would use
 * for (i, i), which no pair and no ordered pair uses. */
DS_API double ds_delay_dist_sample_receiver(const ds_delay_dist *d, uint64_t seed, size_t i);

/* ---------------------------------------------------------------- communication graphs */

/* Who hears whom (docs/model.md, "Communication graphs"). A_ij >= 0 is the weight with which
 * agent i hears agent j (A_ii is ignored); the delayed sum becomes sum_j A_ij r_j(t - tau_ij).
 * Every random graph is a pure function of (graph_seed, n, its parameters), drawn from the
 * counter-based generator (its own stream), whatever the thread count. */
typedef enum {
    DS_GRAPH_ALL = 0, /* every agent hears every other, A_ij = 1 (the paper; default) */
    DS_GRAPH_ER,      /* Erdos-Renyi G(n, p): each unordered pair linked with probability
                         graph_p, independently; the draw of pair {i, j} depends on
                         (graph_seed, min(i,j), max(i,j)) only, so the graph at p' < p (same
                         seed) is a subgraph of the one at p */
    DS_GRAPH_WS,      /* Watts-Strogatz: the ring lattice with graph_k neighbours (k/2 on each
                         side), then every lattice edge (i, i + d), d = 1 .. k/2 (outer loop) and
                         i = 0 .. n-1 (inner loop), rewired with probability graph_beta to
                         (i, w), w uniform among the agents not i and not yet linked to i (kept
                         when i is linked to all); n k / 2 links whatever beta */
    DS_GRAPH_REGULAR, /* uniform-ish random graph_k-regular graph by the pairing algorithm of
                         Steger and Wormald (as in NetworkX: the free half-edges shuffled and
                         paired in rounds, loops and double links put back), at most 100 fresh
                         tries; for k > (n-1)/2 the complement of a random (n-1-k)-regular
                         graph. Failure (no try completes; practically unseen) is reported by
                         ds_params_check_field, which draws the graph to know */
    DS_GRAPH_MATRIX,  /* graph_matrix: n x n, row-major, A_ij finite and >= 0 (0/1 or weighted),
                         symmetric unless allow_asymmetric */
    DS_GRAPH_KIND_COUNT
} ds_graph_kind;

/* How the coupling is normalised. */
typedef enum {
    DS_NORMALIZE_N = 0, /* (a/N) sum_j A_ij (r_i - r_j(t - tau_ij)): the paper's a/N (default) */
    DS_NORMALIZE_DEGREE /* (a/k_i) sum_j A_ij (...), k_i = sum_j A_ij agent i's weighted
                           in-degree; an agent with k_i = 0 feels no coupling at all */
} ds_normalize;

/* "all", "er", "ws", "regular", "matrix" ("unknown" otherwise): the names of files and JSON. */
DS_API const char *ds_graph_kind_name(ds_graph_kind kind);
/* "n", "degree" ("unknown" otherwise). */
DS_API const char *ds_normalize_name(ds_normalize norm);

/* ---------------------------------------------------------------- simulation parameters */

/* Where the noise acts (docs/model.md, "Noise"). */
typedef enum {
    DS_NOISE_VELOCITY = 0, /* additive white noise on each velocity component: dv_i = F_i dt +
                              sqrt(2 D) dW_i, W_i a 2-d Wiener process (default) */
    DS_NOISE_HEADING       /* on the heading only (Vicsek-like): dv_i = F_i dt + sqrt(2 D) J v_i o
                              dW_i (Stratonovich), J the rotation by +90 degrees and W_i scalar:
                              the noise turns v_i at angular diffusion D and keeps |v_i| (an agent
                              at rest feels none) */
} ds_noise_kind;

/* "velocity", "heading" ("unknown" otherwise): the names of files and JSON. */
DS_API const char *ds_noise_kind_name(ds_noise_kind kind);

/* The initial velocities of a start drawn from the seed (without ds_params.initial). */
typedef enum {
    DS_VELOCITY_REST = 0, /* v_i(0) = 0: the paper's agents start at rest (default) */
    DS_VELOCITY_UNIT,     /* |v_i(0)| = 1 (the free speed of the paper's propulsion), heading
                             uniform in [0, 2 pi) */
    DS_VELOCITY_UNIFORM   /* each component uniform in [-1, 1] */
} ds_initial_velocity;

/* "rest", "unit", "uniform" ("unknown" otherwise): the names of files and JSON. */
DS_API const char *ds_initial_velocity_name(ds_initial_velocity v);

typedef enum {
    DS_HISTORY_CONSTANT = 0, /* r_i(t) = r_i(0) for t < 0: the paper's agents start at rest */
    DS_HISTORY_LINEAR,       /* r_i(t) = r_i(0) + t v_i(0) for t < 0 */
    DS_HISTORY_CALLBACK,     /* r_i(t) from ds_params.history_fn */
    DS_HISTORY_ZERO          /* r_i(t) = 0 for t < 0 (r_i(0) at t = 0): the artefact of an
                                integrator whose history array starts zeroed, for comparison;
                                the interpolation on (-dt, 0) blends 0 and r_i(0) */
} ds_history_kind;

/* "constant", "linear", "callback", "zero" ("unknown" otherwise): the name stored in files. */
DS_API const char *ds_history_kind_name(ds_history_kind kind);

/* Where the pair sum's stencils (tau_ij / dt, one per pair and direction) come from. Both modes
 * give the same bits (docs/benchmarks.md, "100,000 agents"). */
typedef enum {
    DS_STENCILS_AUTO = 0,  /* stored if the run fits ds_params.max_memory so, else regenerated
                              (where the run allows it); default */
    DS_STENCILS_STORED,    /* computed once and kept: 8 bytes per pair and direction */
    DS_STENCILS_REGENERATE /* no N^2 array: each one recomputed from the delay seed at every
                              block of 16 steps; only for the all-to-all graph without
                              time-varying or distance-dependent delays or the delayed
                              repulsion (which read the stored stencils) */
} ds_stencils;

/* "auto", "stored", "regenerate" ("unknown" otherwise): the names of files and JSON. */
DS_API const char *ds_stencils_name(ds_stencils mode);

/* Writes r_i(t) for t <= 0 into out[0..1]. Called at create time only. */
typedef void (*ds_history_fn)(void *ctx, size_t i, double t, double out[2]);

typedef struct {
    size_t n;                   /* number of agents, >= 2; default 50 */
    double a;                   /* coupling; default 2 */
    ds_delay_dist delay;        /* default: truncated Gaussian mu = 2, sigma = 0 on [0, inf) */
    const double *delay_matrix; /* n*n row-major, borrowed during create; only with
                                   delay.kind == DS_DELAY_MATRIX. Diagonal ignored. */
    int allow_asymmetric;       /* accept delay_matrix with tau_ij != tau_ji (and graph_matrix
                                   with A_ij != A_ji); default 0 */
    int asymmetric_draws;       /* how the delays are drawn from the law: 0, one draw per
                                   unordered pair, tau_ij = tau_ji as in the paper (default);
                                   1, tau_ij and tau_ji drawn independently
                                   (ds_delay_dist_sample_directed); 2, one draw per receiver,
                                   tau_ij = tau_i for every j != i, a processing delay of the
                                   receiver (ds_delay_dist_sample_receiver, a pure function of
                                   (delay_seed, i)); 2 is static: not with switch_rate > 0 nor
                                   modulation */
    double alpha, beta;         /* self-propulsion (alpha - beta |v|^2) v, free speed
                                   sqrt(alpha / beta); both finite, alpha >= 0, beta > 0;
                                   default 1, 1 (the paper) */
    double repulsion;           /* C_r >= 0: Morse repulsion (C_r / l_r) exp(-|r_ij| / l_r)
                                   r_ij / |r_ij| on i from j, summed over j and scaled by 1/N
                                   like the attraction (docs/model.md); default 0 (none) */
    double repulsion_length;    /* l_r > 0; default 0.5 */
    int repulsion_delayed;      /* 0: r_ij = r_i(t) - r_j(t), current positions (on-board
                                   sensing; default); 1: r_i(t) - r_j(t - tau_ij), the delayed
                                   position received through the same link */
    ds_graph_kind graph;        /* communication graph; default DS_GRAPH_ALL */
    double graph_p;             /* DS_GRAPH_ER: link probability in [0, 1]; default 0.1 */
    size_t graph_k;             /* DS_GRAPH_WS: even, 2 <= k <= n - 1; DS_GRAPH_REGULAR:
                                   1 <= k <= n - 1 with n k even; default 4 */
    double graph_beta;          /* DS_GRAPH_WS: rewiring probability in [0, 1]; default 0.1 */
    const double *graph_matrix; /* DS_GRAPH_MATRIX: n*n row-major A_ij (i hears j), borrowed
                                   during create; diagonal ignored */
    uint64_t graph_seed;        /* the random graphs' own seed; default 1 */
    ds_normalize normalize;     /* default DS_NORMALIZE_N */
    double dt;                  /* step; default 0.01 */
    uint64_t seed;              /* initial-condition seed; default 1 */
    uint64_t delay_seed;        /* delay seed; default 1 */
    double box;                 /* initial positions uniform in [0, box]^2; default 1 */
    ds_initial_velocity initial_velocity; /* the velocities of that start, drawn from the seed
                                             independently of the positions (the positions
                                             are the same for every choice); default rest */
    const double *initial;    /* n*4 (x, y, vx, vy) row-major, borrowed during create; NULL:
                                 uniform in the box at rest (default) */
    ds_history_kind history;  /* default DS_HISTORY_CONSTANT */
    ds_history_fn history_fn; /* with DS_HISTORY_CALLBACK */
    void *history_ctx;
    double window_t1;  /* averaging window for <dr> and the classification; */
    double window_t2;  /* default both negative: the last 20% of the run (see ds_swarm_summary) */
    int threads;       /* OpenMP threads inside one run, 0..DS_MAX_THREADS; default 1;
                          0 = OpenMP's default */
    size_t max_memory; /* bytes the run may use; default 0 = the machine's physical memory */
    ds_stencils stencils; /* the pair stencils stored or regenerated; default auto (the swarm's
                             resolved copy, ds_swarm_params, holds the mode chosen) */
    /* Time-varying delays (docs/model.md, "Time-varying delays"); both off by default, then the
     * run is the static one bit for bit. Only with delays drawn from a law (not DS_DELAY_MATRIX),
     * the all-to-all graph and repulsion_delayed = 0; the two cannot be combined. */
    double switch_rate;      /* lambda >= 0, finite, lambda dt <= 1: every link (unordered pair;
                                ordered pair with asymmetric_draws) redraws its delay from the law
                                at the events of its own Poisson process of rate lambda per time
                                unit. Events are a pure function of (delay_seed, link, time): in
                                the window [w, w + 1) / lambda the link has Poisson(1) events at
                                uniform times, each with its own uniform for the new delay (the
                                law's quantile, as ds_delay_dist_sample_pair). An event at time T
                                is in effect from the first step index k with k dt >= T: the step
                                from t_k to t_{k+1} uses, in both Heun stages, the delays in
                                effect at t_k. The delay at t = 0 is the static draw. Default 0 */
    double modulation_eps;   /* eps, |eps| < 1: tau_ij(t) = tau_ij (1 + eps sin(omega t +
                                phi_ij)), tau_ij the static draw, phi_ij uniform in [0, 2 pi) per
                                link from the delay seed; every delayed sum at t_k uses the
                                delays at t_k exactly (second order kept). Default 0 (off) */
    double modulation_omega; /* omega, finite when eps != 0; default 0 */
    /* Noise (docs/model.md, "Noise"): stochastic Heun with the Wiener increments of agent i,
     * step k, component c a pure function of (noise_seed, i, k, c); D = 0 is the deterministic
     * run bit for bit. */
    double noise;             /* D >= 0, finite; default 0 */
    ds_noise_kind noise_kind; /* default DS_NOISE_VELOCITY */
    uint64_t noise_seed;      /* default 1 */
    /* Distance-dependent delays (docs/model.md, "Finite signal speed"): the delay of link i <- j
     * at time t is tau_ij(t) = tau0_ij + |r_i(t) - r_j(t - tau_ij(t))| / c (implicit, solved at
     * every step by a bracketed Newton iteration on the interpolated history), or with
     * signal_explicit tau0_ij + |r_i(t) - r_j(t)| / c; tau0_ij from the delay law or the matrix
     * as always. Not with time-varying delays nor the delayed repulsion. A step whose signal
     * would travel farther than signal_range, or whose source moves towards its receiver as
     * fast as the signal, stops with DS_ERR_RANGE and leaves the state as it was. */
    double signal_speed; /* c > 0 (inf: delays independent of distance, the default) */
    int signal_explicit; /* 0: implicit (default); 1: explicit */
    double signal_range; /* R > 0, finite: the largest distance a signal may travel (per link:
                            tau_ij - tau0_ij <= R / c), which sizes the history ring; default 10 */
} ds_params;

/* Largest ds_params.threads (a checkpoint or caller asking for more is refused: each OpenMP
 * thread costs a stack). */
#define DS_MAX_THREADS 1024

DS_API ds_params ds_params_default(void);

/* The field of ds_params that a failed check is about (so that a caller maps it to its own
 * option name without reading the message): the ID and IDF rows of DS_PARAM_REGISTRY
 * (delayswarm_params.h), in row order; the rows give the fields of each. */
#define DS__PARAM_ENUM(tag, id, ...) DS__PARAM_ID_##tag(DS_PARAM_##id, )
typedef enum { DS_PARAM_REGISTRY(DS__PARAM_ENUM) DS_PARAM_COUNT } ds_param_id;
#undef DS__PARAM_ENUM

/* The id's name, the dashed form of its row's NAME ("n", "a", "delay-kind", "mu", ...,
 * "delay-min", ..., "alignment"; "parameters" for DS_PARAM_NONE or an unknown id). */
DS_API const char *ds_param_name(ds_param_id id);

/* The table of the resolved parameters (the one list behind the H5MD "parameters" group and the
 * JSON summary, in file order), for bindings that set or read ds_params fields by name. */
typedef enum {
    DS_PTYPE_DOUBLE = 0, /* double */
    DS_PTYPE_UINT64,     /* uint64_t (the seeds) */
    DS_PTYPE_SIZE,       /* size_t */
    DS_PTYPE_INT,        /* int (flags, asymmetric_draws, threads) */
    DS_PTYPE_ENUM        /* one of the enums of ds_params, stored as an int-sized C enum; its
                            values 0, 1, ... are named by ds_param_enum_name */
} ds_param_type;

typedef struct {
    const char *name;   /* "n", "a", "delay_kind", "mu", "sigma", "delay_min", ... "max_memory" */
    ds_param_type type; /* how the field is stored */
    size_t offset;      /* offsetof(ds_params, field) */
    unsigned kinds;     /* bit k: a parameter of ds_delay_kind k only; 0: of every run */
    const char *key;    /* the JSON summary's and the sweep signature's key: name, except "N"
                           for n (the key of every sweep file, CSV column and JSON summary) */
} ds_param_info;

/* Row k (0, 1, ...) of the table into *out: 1, or 0 (out untouched) past the last row. */
DS_API int ds_param_info_get(size_t k, ds_param_info *out);
/* The name of value v of the enum of row k ("truncated_gaussian" for delay_kind 1, "linear" for
 * history 1, ...; the names of ds_delay_kind_name and its siblings), "unknown" for a value out
 * of range, NULL when row k is not an enum or does not exist. Values are contiguous from 0. */
DS_API const char *ds_param_enum_name(size_t k, int v);

/* DS_OK, or DS_ERR_INVALID with the offending field in *field (if not NULL) and a one-line
 * reason in msg (if not NULL) that does not repeat the field's name ("at least 2 agents are
 * needed, got 1"). A delay so long that its history would exceed 1e9 steps is blamed on the
 * delay (mu, delay-max or the matrix) if it would even at dt = 0.01, else on dt. */
DS_API ds_status ds_params_check_field(const ds_params *p, ds_param_id *field, char *msg,
                                       size_t msg_len);
/* The delay law's part of that check (for callers with a law and no swarm: the analysis,
 * the sweep): DS_PARAM_DELAY_KIND, DS_PARAM_MU, DS_PARAM_SIGMA, DS_PARAM_DELAY_MIN,
 * DS_PARAM_DELAY_MAX or DS_PARAM_DELAY_LAW, and a reason that names a DS_PARAM_DELAY_LAW
 * parameter by its key ("shape: must be finite and > 0, got -1"). */
DS_API ds_status ds_delay_dist_check_field(const ds_delay_dist *d, ds_param_id *field, char *msg,
                                           size_t msg_len);
/* The law of d's kind with mean `mean` and standard deviation `sd` in *out, for comparing laws
 * at equal first two moments (a sweep's or a movie's mu and sigma for any law, docs/model.md):
 *   - Gaussian: mu = mean, sigma = sd, its parameters tau_0 and tau_1 as everywhere (the exact
 *     moments differ by the truncation, negligibly while mu >> sigma above delay-min);
 *   - sd = 0, any law: DS_DELAY_FIXED at mean (the common limit);
 *   - uniform: [mean - sqrt(3) sd, mean + sqrt(3) sd] (refused below 0);
 *   - gamma, log-normal: the shift kept, shape/scale or m/s set from mean - shift and sd;
 *   - exponential: mean = sd and shift = mean - sd (refused for sd > mean);
 *   - mixture: w kept, both components moved and scaled about the untruncated mixture's mean
 *     (so the separation and the width ratio are kept; the truncation to [lower, upper] is not
 *     part of the match);
 *   - fixed with sd > 0, matrix, empirical: refused.
 * DS_ERR_INVALID with DS_PARAM_MU, DS_PARAM_SIGMA or DS_PARAM_DELAY_KIND and a reason; *out is
 * written only on success. */
DS_API ds_status ds_delay_dist_with_moments(const ds_delay_dist *d, double mean, double sd,
                                            ds_delay_dist *out, ds_param_id *field, char *msg,
                                            size_t msg_len);
/* The rule of mu and sigma for every law, as runs, sweeps and the Python package apply it: for
 * the Gaussian they are its parameters tau_0 and tau_1; with another law they are its mean and
 * standard deviation (ds_delay_dist_with_moments moves the law to them).
 *   d:          the law, changed in place (only on success);
 *   mean_given: whether mean was given (else the law keeps its own mean);
 *   mean:       the mean delay mu (the Gaussian's tau_0; a fixed law's delay);
 *   sd_given:   whether sd was given (else the law keeps its own sd);
 *   sd:         the standard deviation sigma (the Gaussian's tau_1);
 *   field, msg, msg_len: as ds_delay_dist_with_moments (field may be NULL, msg NULL or 0).
 * Nothing given, a delay matrix, or a law that fails its own check (which then names its
 * parameter): d unchanged, DS_OK. A fixed law without sd: its delay set to mean. Otherwise
 * ds_delay_dist_with_moments with the law's own mean or sd where not given: DS_ERR_INVALID with
 * DS_PARAM_MU, DS_PARAM_SIGMA, DS_PARAM_DELAY_KIND (a measured law) or DS_PARAM_DELAY_LAW and
 * a reason where it refuses. Values are not checked here for the Gaussian (its check does). */
DS_API ds_status ds_delay_dist_apply_moments(ds_delay_dist *d, int mean_given, double mean,
                                             int sd_given, double sd, ds_param_id *field, char *msg,
                                             size_t msg_len);
/* The same check, with the reason prefixed by the field's name ("n: ...", "sigma: ...",
 * "delays: ..."). */
DS_API ds_status ds_params_check(const ds_params *p, char *msg, size_t msg_len);

/* Largest number of steps of one run: step counts and times k * dt stay exact integers and
 * correctly rounded products in a double, and every conversion to uint64_t is defined. */
#define DS_MAX_STEPS 4503599627370496.0 /* 2^52 */

/* ds_params_check_field, then the run from t = 0 to t_end: DS_PARAM_T_END unless t_end is
 * finite, > 0 and gives between 1 and DS_MAX_STEPS steps of dt (round(t_end / dt)), and
 * DS_PARAM_WINDOW if an explicit window ends after t_end. */
DS_API ds_status ds_params_check_run(const ds_params *p, double t_end, ds_param_id *field,
                                     char *msg, size_t msg_len);

/* The limit that a max_memory field means: itself, or for 0 the machine's physical memory
 * (SIZE_MAX where that is unknown). */
DS_API size_t ds_memory_limit(size_t max_memory);

/* Bytes a run with these parameters will allocate (an estimate within a few percent), with the
 * stencils as ds_params.stencils resolves: auto regenerates them when the stored ones would
 * exceed the memory limit and the regenerated ones would not. */
DS_API size_t ds_params_memory_estimate(const ds_params *p);

/* The communication graph of p as a dense matrix: A[i*n + j] = A_ij, the weight with which agent
 * i hears j (1 for every pair of the all-to-all graph, 0 for an absent link and on the
 * diagonal), the very links and weights a swarm of p couples through (a pure function of
 * graph_seed, n and the graph's parameters). A holds n*n doubles. DS_ERR_INVALID with a reason
 * in msg (the graph check's, naming the key) for graph parameters that fail their check,
 * DS_ERR_NOMEM. */
DS_API ds_status ds_params_adjacency(const ds_params *p, double *A, char *msg, size_t msg_len);

/* ---------------------------------------------------------------- the swarm */

typedef struct ds_swarm ds_swarm; /* opaque */

typedef struct {
    double time;
    double com[2];           /* centre of mass R */
    double com_vel[2];       /* its velocity */
    double mean_distance;    /* (1/N) sum |r_i - R| at this instant */
    double polarization;     /* |sum v_i / |v_i|| / N: alignment of headings, 1 = all parallel
                                (agents at rest count as 0); |sum v_i| / N is |com_vel| */
    double angular_momentum; /* (1/N) sum (r_i - R) x (v_i - V), z component */
    double mean_speed;       /* (1/N) sum |v_i| */
    size_t n_ccw;            /* agents with (r_i - R) x (v_i - V) > 0 */
    size_t n_cw;             /* ... < 0 */
} ds_observables;

typedef enum {
    DS_STATE_UNCLASSIFIED = 0,
    DS_STATE_RING,
    DS_STATE_ROTATING,
    DS_STATE_TRANSLATING,
    DS_STATE_STATIONARY
} ds_state;

DS_API const char *ds_state_name(ds_state s); /* "ring", "rotating", ... */

/* Thresholds of the classification rule (docs/model.md, "Classification"). */
typedef struct {
    double ring_fraction; /* ring if <dr> >= ring_fraction / sqrt(a); default 0.5 */
    double speed_tol;     /* COM speed / agent speed below this counts as at rest; default 0.05 */
    double alignment;     /* translating if |<V>| / <|V|> >= alignment; default 0.9 */
} ds_classify_params;

DS_API ds_classify_params ds_classify_params_default(void);
/* DS_OK, or DS_ERR_INVALID with the threshold at fault in *field (DS_PARAM_RING_FRACTION: finite
 * and > 0; DS_PARAM_SPEED_TOL: finite and >= 0; DS_PARAM_ALIGNMENT: in [0, 1]) and a reason in
 * msg (ds_params_check_field's style). The one check of the CLI, Python and the sweep. */
DS_API ds_status ds_classify_params_check(const ds_classify_params *cp, ds_param_id *field,
                                          char *msg, size_t msg_len);

typedef struct {
    double t1, t2;           /* the window actually used */
    size_t samples;          /* steps inside the window */
    double mean_distance;    /* <dr>_(t1,t2): Eq. (time_avg_j) averaged over agents */
    double com_speed;        /* time average of |V| */
    double com_vel_mean[2];  /* time average of V */
    double polarization;     /* time average of |sum v| / N */
    double angular_momentum; /* time average */
    double mean_speed;       /* time average of (1/N) sum |v_i| */
    ds_state state;          /* from ds_classify */
    /* Residence in the window (docs/model.md, "Residence times"): hysteresis on <dr>(t) with
     * the ring radius R = sqrt(alpha/beta)/sqrt(a): ring from <dr> >= 2R/3 until <dr> <= R/3,
     * compact (rotating or translating) otherwise. Time spent in each regime and the number of
     * exits from it; the mean residence time in a regime is its time over its exits (the
     * estimate of an exponential residence with the last stay censored). All 0 when a = 0. */
    double ring_time, compact_time;
    uint64_t ring_exits, compact_exits;
} ds_summary;

DS_API ds_status ds_swarm_create(const ds_params *p, ds_swarm **out);
/* ds_swarm_create polling cancel(ctx) (NULL: never) at least every few milliseconds of its set-up
 * (the pass over the pairs that draws the delays and their stencils, from every thread):
 * DS_ERR_INTERRUPTED, with nothing allocated left, once it returns nonzero. The bits of a swarm
 * it completes are ds_swarm_create's. */
DS_API ds_status ds_swarm_create_cb(const ds_params *p, ds_cancel_fn cancel, void *ctx,
                                    ds_swarm **out);
DS_API void ds_swarm_free(ds_swarm *s);

/* One Heun step. DS_ERR_STATE after divergence. With switching delays (switch_rate > 0) a time
 * block whose switches need more buffer than the run holds allocates it, and DS_ERR_NOMEM
 * reports a failure with nothing changed (the step may be retried). */
DS_API ds_status ds_swarm_step(ds_swarm *s);

/* Called by ds_swarm_integrate after every step that left the state finite (not after the step
 * that diverged: a caller that records the final state, for example the last frame of an H5MD
 * file, writes it after ds_swarm_integrate returns); a nonzero return interrupts the run. */
typedef int (*ds_step_fn)(void *ctx, const ds_swarm *s);

/* Steps until the step count reaches k_end = round(t_end / dt) (the time t_end to within dt/2),
 * divergence or interruption; *reason (if not NULL) says which. k_end equal to the current step
 * count (t_end within dt/2 of now, t_end = 0 on a new swarm) takes no step and reports
 * DS_STOP_FINISHED. DS_ERR_INVALID, with nothing changed, for a t_end that is not finite, < 0,
 * more than DS_MAX_STEPS steps of dt, or before now by more than dt/2, and when an automatic
 * window to be resolved from this t_end (the last 20% of [0, t_end]) starts before now (its
 * samples are gone; see ds_swarm_set_window); DS_ERR_STATE after divergence. Use
 * ds_params_check_run up front to get these refusals with the field and a message. */
DS_API ds_status ds_swarm_integrate(ds_swarm *s, double t_end, ds_step_fn on_step, void *ctx,
                                    ds_stop_reason *reason);

DS_API size_t ds_swarm_n(const ds_swarm *s);
DS_API double ds_swarm_time(const ds_swarm *s);
DS_API uint64_t ds_swarm_step_count(const ds_swarm *s);
/* The resolved parameters. Their arrays point at the swarm's own copies (the delay matrix, the
 * adjacency, an empirical law's samples; valid while s lives), so they pass ds_params_check and
 * can create a like swarm; initial, history_fn and history_ctx are NULL. */
DS_API const ds_params *ds_swarm_params(const ds_swarm *s);
DS_API ds_stop_reason ds_swarm_stop_reason(const ds_swarm *s);
/* Positions / velocities now, n*2 doubles (x, y) each. */
DS_API void ds_swarm_positions(const ds_swarm *s, double *out);
DS_API void ds_swarm_velocities(const ds_swarm *s, double *out);
/* The delay tau_ij (0 for i == j); with time-varying delays the static draw, tau_ij at t = 0 of
 * a switching run and the centre of a modulated one. */
DS_API double ds_swarm_delay(const ds_swarm *s, size_t i, size_t j);
/* Sample mean of tau_ij over the pairs i != j; with a communication graph, over the present
 * links (each direction i <- j with A_ij > 0 once; NaN for a graph without links). */
DS_API double ds_swarm_delay_mean(const ds_swarm *s);
/* Agent i's weighted in-degree k_i = sum_j A_ij (n - 1 for the all-to-all graph); 0 for i >= n. */
DS_API double ds_swarm_in_degree(const ds_swarm *s, size_t i);
/* Directed links i <- j with A_ij > 0 (n (n - 1) for the all-to-all graph). */
DS_API size_t ds_swarm_links(const ds_swarm *s);
DS_API void ds_swarm_observe(const ds_swarm *s, ds_observables *out);
/* Window averages accumulated while stepping, classified with cp (NULL: defaults). A window
 * left negative in the params is resolved by the first ds_swarm_integrate call to the last 20%
 * of [0, t_end]; before that (stepping by hand without a window) this returns DS_ERR_STATE. */
DS_API ds_status ds_swarm_summary(const ds_swarm *s, const ds_classify_params *cp, ds_summary *out);

/* Sets the averaging window from now on. t1, t2 both negative: automatic, the last 20% of the
 * t_end of the next ds_swarm_integrate call, as at creation (that call refuses a t_end whose
 * window starts before now). Otherwise 0 <= t1 <= t2 < inf. The current window (the same t1, t2)
 * keeps what it accumulated; another one resets the window accumulators and is refused with
 * DS_ERR_INVALID when it starts before the current time, because the samples before now are
 * gone. With either, the summary at the end is bit for bit that of a run that had the window
 * from the start. ds_swarm_params(s)->window_t1/t2 show the window given (-1 when automatic).
 * DS_ERR_INVALID for NaN or an inverted window, DS_ERR_STATE after divergence; on any error
 * nothing changes. */
DS_API ds_status ds_swarm_set_window(ds_swarm *s, double t1, double t2);

/* The classification rule on its own, so that users can re-classify stored numbers. */
DS_API ds_state ds_classify(const ds_summary *sm, double a, const ds_classify_params *cp);

/* Threads for the pair sum from now on (0 = OpenMP's default, at most DS_MAX_THREADS, else
 * DS_ERR_INVALID); results do not depend on it. With regenerated stencils each thread needs its
 * buffer (DS_ERR_NOMEM, the threads unchanged, if it cannot be had). */
DS_API ds_status ds_swarm_set_threads(ds_swarm *s, int threads);

/* ---------------------------------------------------------------- one run split across processes
 */

/*
 * The pair sum of the all-to-all graph is computed in chunks of rows of the pair triangle, a
 * number fixed by N alone (so that the sums are grouped alike for any thread count), each chunk
 * into partial sums for every receiver and the B = 16 steps of a time block, which are then
 * added in chunk order. A run can be split across processes the same way, with the same bits:
 * each process creates the same swarm, computes only its own chunks, and a transport the caller
 * provides (MPI in the command line; the library links none) combines them. Everything else of a
 * step (the O(N) agent update, the short pairs, the noise) is done by every process on the whole
 * state, which therefore stays identical in all of them.
 */
typedef struct {
    int rank, size; /* this process, of how many */
    size_t nchunks; /* the run's chunks (ds_split_first_chunk splits them) */
    size_t lo, hi;  /* this process's chunks [lo, hi): empty when rank is past nchunks */
    size_t count;   /* doubles in one chunk's partial sums, and in the combined sum */
} ds_split_info;

/* Called at every time block by every process: partial holds this process's hi - lo chunks'
 * partial sums, count doubles each, chunk lo first. On return sum (count doubles) must hold in
 * every process, element by element, the chunk-order fold over all nchunks chunks of all the
 * processes, ((p_0 + p_1) + p_2) + ...: ds_split_fold does a process's part of it, given the fold
 * of the chunks before lo. Any status other than DS_OK ends the step with that status. */
typedef ds_status (*ds_split_fn)(void *ctx, const ds_split_info *info, const double *partial,
                                 double *sum);

/* Splits the swarm's pair sums from now on as process rank of size (0 <= rank < size): the
 * results stay bit-identical to the unsplit run for any size, when every process makes the same
 * calls on a swarm created from the same parameters (or the same checkpoint) and fn folds as
 * stated. size 1 with fn NULL undoes a split. DS_ERR_INVALID for a bad rank or size, a NULL fn
 * with size > 1, and for a swarm whose sums are not those chunks: a communication graph other
 * than the complete one, a finite signal speed, repulsion or time-varying delays (their kernels
 * run whole; use one process); DS_ERR_STATE for a swarm with tangent copies
 * (ds_swarm_lyapunov_start), and for one created split with stored stencils
 * (ds_swarm_create_split) asked for chunks whose stencils it does not hold; DS_ERR_NOMEM when the
 * chunks' buffers cannot be had. A fixed delay (sigma = 0) takes the O(N) sum, which is not split:
 * nothing is exchanged then. */
DS_API ds_status ds_swarm_set_split(ds_swarm *s, int rank, int size, ds_split_fn fn, void *ctx);

/* Why a run of p cannot be split: the first of DS_PARAM_GRAPH (a graph other than the complete
 * one), DS_PARAM_SIGNAL_SPEED (finite), DS_PARAM_REPULSION, DS_PARAM_SWITCH_RATE and
 * DS_PARAM_MODULATION that the run uses; DS_PARAM_NONE when it can be (and for NULL). */
DS_API ds_param_id ds_params_split_field(const ds_params *p);

/* The exchange of a split creation, called once by every process (collective): every process
 * gives `bytes` bytes at mine; on DS_OK *all holds every process's bytes concatenated in rank
 * order, *total of them, in memory from malloc that the library frees. A status other than
 * DS_OK must be the same in every process (the creation fails with it everywhere). */
typedef ds_status (*ds_split_gather_fn)(void *ctx, const void *mine, size_t bytes, void **all,
                                        size_t *total);

/* ds_swarm_create and ds_swarm_set_split in one, collective: the set-up is split too. The sum at
 * t = 0, a full pass over the pairs, goes through fn (after ds_swarm_create every process
 * computes it whole); with gather not NULL, the pass over every pair at creation (one delay draw
 * each: the ring length, the short pairs, the delay mean) is split by rows and merged through
 * gather, and with stored stencils each process draws and stores only the stencils of its own
 * chunks' rows (its share of the memory, ds_params_memory_estimate_split): such a swarm keeps
 * that split (ds_swarm_set_split to another split, or back to one process, is DS_ERR_STATE). The
 * same results, bit for bit, as ds_swarm_create. The refusals of both (a model that is not
 * split, ds_params_split_field, before any set-up); *out is NULL on failure. */
DS_API ds_status ds_swarm_create_split(const ds_params *p, int rank, int size, ds_split_fn fn,
                                       ds_split_gather_fn gather, void *ctx, ds_swarm **out);

/* The first chunk of process rank of size: the chunks [first(rank), first(rank + 1)), contiguous
 * and in rank order, nchunks * rank / size. */
DS_API size_t ds_split_first_chunk(size_t nchunks, int rank, int size);

/* ds_params_memory_estimate of process rank of size in a split run (ds_swarm_create_split): plus
 * that process's chunks' partial sums, (its chunk count) x (N rounded up to 8) x 256 bytes
 * (at N = 100,000 on 2 ranks, 18 of the 36 chunks: 460 MB), which the one-process buffers make
 * way for once the split is set; with stored stencils less those of the other processes' rows
 * (8 bytes per pair and direction: at N = 10,000 on 2 ranks 200 of the 400 MB). size 1:
 * ds_params_memory_estimate. 0 for an invalid p, rank or size; SIZE_MAX where the estimate
 * saturates. */
DS_API size_t ds_params_memory_estimate_split(const ds_params *p, int rank, int size);

/* sum[e] = sum[e] + p_0[e] + p_1[e] + ... + p_{nlocal-1}[e] left to right, for e < len, where
 * p_c = partial + c stride (stride: the info's count; len <= stride, a segment); with add == 0
 * the fold starts from p_0[e] instead (the first chunk of all). */
DS_API void ds_split_fold(double *sum, const double *partial, size_t nlocal, size_t stride,
                          size_t len, int add);

/*
 * Lyapunov exponents of a run (docs/analysis.md, "Lyapunov exponents"). K tangent copies of the
 * linearised DDE ride along the swarm: every ds_swarm_step then also steps them with the same
 * Heun scheme and the same pair stencils (the delayed sum of a copy is the pair kernel applied to
 * its own history ring), and every `interval` they are re-orthonormalised (modified Gram-Schmidt,
 * Benettin's QR). The inner product of the QR is that of the discretised state: sum over agents
 * of dr.dr + dv.dv now plus (1/L) times the sum of dr.dr over the L slots of the history ring.
 * A copy's initial history is constant in the past: dr(t) = dr(t_0) for t <= t_0, (dr, dv)(t_0)
 * from standard normals of the counter RNG under seed (a pure function of seed, copy and agent),
 * orthonormalised; so the exponents do not depend on the thread count. Noise: the tangent of the
 * same realisation (additive velocity noise drops out, the heading's rotation rotates dv).
 * Precision: where the stencils are stored and symmetric (all-to-all, symmetric delays, one
 * process) a copy's long pairs are summed from its history rounded to float, by float fused
 * multiply-adds in chains of at most 16 pairs added in double; its state, step and QR arithmetic
 * stay in double, and so is each copy's first delayed sum at the start. Where moreover no pair is
 * short (every delay at least 16 steps), the float ring is the copy's whole history after the
 * start (its values read and written by the QR too, each rounded once). The exponents are then
 * the same bits on every instruction-set path and thread count, but not those of the double sums
 * (regenerated stencils, directed delays, graphs, a fixed delay): they differ from them within a
 * first-order bound of (2 i - 1) eps for exponent i, eps about 2e-4 at N = 20 with the paper's
 * delays (docs/analysis.md, "The copies' long pairs in float"). ds_params.stencils auto picks
 * stored or regenerated stencils by the memory limit: name one where exponents must agree bit
 * for bit across machines.
 */
typedef struct {
    size_t k;        /* exponents, 1 .. 4N; default 1. Memory: K history rings and block
                        buffers like the swarm's, K N (4 L + 32) doubles, K float rings of
                        N 4 L floats where the float sums serve (the double rings freed after
                        the start where no pair is short), K slot logs of 2 N doubles per step
                        of the interval where it is shorter than the ring, and
                        (3 + 4 (L / interval + 2)) K^2 more */
    double interval; /* time between re-orthonormalisations, > 0, rounded to whole steps (at
                        least 1); default 1.0 */
    uint64_t seed;   /* the copies' initial vectors; default 1 */
    size_t batches;  /* batch means of the standard error, >= 2; default 10 */
} ds_lyapunov_params;

/* The exponents: over the QR intervals that lie inside the run's averaging window (the whole
 * run since the start when the swarm has no window yet). */
typedef struct {
    size_t k;         /* exponents */
    size_t intervals; /* QR intervals averaged */
    size_t batches;   /* batches of the standard error (min(batches, intervals)) */
    double t1, t2;    /* the time they span */
    double interval;  /* the QR interval used (a whole number of steps) */
} ds_lyapunov_info;

DS_API void ds_lyapunov_params_default(ds_lyapunov_params *lp);
/* Attaches K tangent copies to s from its current step. DS_ERR_INVALID, with *field (if not NULL)
 * the parameter and a line in msg, for lp out of range (DS_PARAM_NONE) or a model whose
 * linearisation the tangents do not cover: repulsion (DS_PARAM_REPULSION), switching delays
 * (DS_PARAM_SWITCH_RATE), modulated delays (DS_PARAM_MODULATION), a finite signal speed
 * (DS_PARAM_SIGNAL_SPEED); DS_ERR_STATE for a swarm split across processes, a diverged one, or
 * one that has tangents already; DS_ERR_TOO_BIG (a line in msg) where the copies (each about two
 * of the run's history rings) and the run's own estimate pass s's memory limit (max_memory);
 * DS_ERR_NOMEM. A checkpoint of s does not hold the tangents. */
DS_API ds_status ds_swarm_lyapunov_start(ds_swarm *s, const ds_lyapunov_params *lp,
                                         ds_param_id *field, char *msg, size_t msg_len);
/* The K exponents (in the order of the QR's columns, largest first once converged) and their
 * standard errors by batch means (NaN with fewer than 2 intervals), each K doubles (either may
 * be NULL: info alone gives K); info may be NULL. DS_ERR_STATE without tangents or without an
 * interval averaged. */
DS_API ds_status ds_swarm_lyapunov(const ds_swarm *s, double *exponents, double *stderrs,
                                   ds_lyapunov_info *info);

/* A snapshot of a swarm's state and stored past, to start a new run (other delays, other
 * parameters, same N) where an old one stopped: set ds_params.initial = ds_history_state(h),
 * history = DS_HISTORY_CALLBACK, history_fn = ds_history_eval, history_ctx = h. Times before the
 * stored past (older than the old run's largest delay) get the oldest stored positions. */
typedef struct ds_history ds_history; /* opaque */
DS_API ds_status ds_history_create(const ds_swarm *s, ds_history **out);
DS_API void ds_history_free(ds_history *h);
DS_API const double *ds_history_state(const ds_history *h); /* n*4: x, y, vx, vy */
DS_API size_t ds_history_n(const ds_history *h);
/* A ds_history_fn: positions at snapshot time + t, t <= 0 (quadratic interpolation). */
DS_API void ds_history_eval(void *h, size_t i, double t, double out[2]);

#ifdef __cplusplus
}
#endif
#endif /* DELAYSWARM_MODEL_H */
