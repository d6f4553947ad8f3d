/*
 * delayswarm_analysis.h - mean-field analysis of the delayswarm model (paper items P3 to P9).
 *
 * The mean field of the centre of mass R(t) (Eq. (mean_field) of the paper),
 *
 *   R'' = (1 - |R'|^2) R' - a (R(t) - int rho(tau) R(t - tau) dtau),
 *
 * its characteristic equation D(lambda) = a (1 - L(lambda)) - lambda + lambda^2 with L the
 * Laplace transform of the delay density, the pitchfork, Hopf and global-bifurcation curves in
 * the (a, mu) plane, the zero-frequency-Hopf (ZFH) points, the rightmost roots of D, and a
 * Heun integrator of the mean field itself. docs/analysis.md derives every formula.
 *
 * For the truncated Gaussian, "mu" is tau_0, its location parameter (the paper's mu_tau ~ tau_0),
 * and "sigma" is tau_1; the exact mean E[tau] differs from mu by truncation. For the fixed delay mu
 * is the delay. Every other law (uniform, gamma, log-normal, exponential, mixture, empirical) is
 * moved in the (a, mu) plane along its shift family tau -> tau + (mu - E[tau]): there mu is the
 * law's mean, and a shift that would make delays negative is refused (docs/analysis.md, "Other
 * delay laws"). Every function returns a ds_status unless it cannot fail; nothing exits or prints.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_ANALYSIS_H
#define DELAYSWARM_ANALYSIS_H

#include "delayswarm_model.h"

#include <complex.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ds_cancel_fn: delayswarm_model.h. */

/* ---------------------------------------------------------------- Laplace transform */

typedef enum {
    DS_LAPLACE_EXACT = 0, /* the transform of the law's density: closed forms (the truncated
                             Gaussian through libcerf, uniform, gamma, exponential, mixture,
                             empirical), adaptive quadrature for the log-normal (docs/model.md,
                             "Delay laws": within 1e-12 of int |rho e^{-lambda tau}|) */
    DS_LAPLACE_APPROX     /* the paper's exp(-lambda mu + lambda^2 sigma^2 / 2); for a law other
                             than the Gaussian exp(-lambda E[tau] + lambda^2 Var[tau] / 2) */
} ds_laplace_kind;

/* L(lambda) = int rho(tau) exp(-lambda tau) dtau, exact. NaN for an invalid distribution or a
 * lambda where the transform does not exist (see ds_delay_dist_laplace_eval). The gamma's and the
 * exponential's are the analytic continuation (1 + scale lambda)^-shape e^{-lambda shift},
 * principal branch, also where the integral diverges (Re lambda <= -1 / scale). */
DS_API double _Complex ds_delay_dist_laplace(const ds_delay_dist *d, double _Complex lambda);
/* The paper's Gaussian approximation (equal to the exact transform for a fixed delay). */
DS_API double _Complex ds_delay_dist_laplace_approx(const ds_delay_dist *d, double _Complex lambda);
/* L and dL/dlambda (either pointer may be NULL). DS_ERR_INVALID for DS_DELAY_MATRIX, a
 * distribution that fails ds_delay_dist_check, a non-finite lambda, the log-normal at
 * Re lambda < 0 (its integral diverges there and has no continuation) and the gamma's or the
 * exponential's singular point lambda = -1 / scale (-1 / mean). */
DS_API ds_status ds_delay_dist_laplace_eval(const ds_delay_dist *d, ds_laplace_kind kind,
                                            double _Complex lambda, double _Complex *L,
                                            double _Complex *dL);
/* D(lambda) and D'(lambda) of the characteristic equation (either pointer may be NULL). */
DS_API ds_status ds_char_eq_eval(const ds_delay_dist *d, ds_laplace_kind kind, double a,
                                 double _Complex lambda, double _Complex *D, double _Complex *dD);

/* ---------------------------------------------------------------- ZFH points and Hopf formula */

typedef struct {
    int count;    /* 0, 1 or 2 points; index 0 has the smaller a */
    double a[2];  /* coupling */
    double mu[2]; /* tau_0 */
} ds_zfh;

/* (a±, 1/a±) with a± = (1 ± sqrt(1 - sigma^2)) / sigma^2; one point (1/2, 2) at sigma = 0. The
 * paper's Gaussian approximation; for the shift family of any other law it is exact with
 * sigma^2 = Var[tau] (ds_zfh_law).
 * DS_ERR_NOT_FOUND (count 0) for sigma >= 1, DS_ERR_INVALID for sigma < 0 or non-finite. */
DS_API ds_status ds_zfh_approx(double sigma, ds_zfh *out);
/* The exact ZFH points of a truncated Gaussian with scale sigma on [lower, upper]: where
 * a E[tau] = 1 and a E[tau^2] = 2, i.e. E[tau^2] = 2 E[tau], as a function of tau_0.
 * DS_ERR_NOT_FOUND when there is none in tau_0 in [lower - 10 sigma, lower + 10]. */
DS_API ds_status ds_zfh_exact(double sigma, double lower, double upper, ds_zfh *out);
/* The exact ZFH points of the (a, mu) plane of any law d (not DS_DELAY_MATRIX): ds_zfh_exact for
 * the truncated Gaussian (d's sigma, lower, upper) and the fixed delay; for every other law, whose
 * plane is its shift family (mu = E[tau]), mu = 1 ± sqrt(1 - Var[tau]) and a = 1 / mu, kept
 * where the shifted law draws no negative delay. DS_ERR_NOT_FOUND (count 0) where there is none
 * (Var[tau] >= 1, or both shifts inadmissible), DS_ERR_INVALID for an invalid law. */
DS_API ds_status ds_zfh_law(const ds_delay_dist *d, ds_zfh *out);

/* Largest Hopf frequency of the approximation: the positive root of log(1 + w^2) = sigma^2 w^2;
 * +inf at sigma = 0, NaN for sigma >= 1 (no Hopf curves). */
DS_API double ds_hopf_omega_max(double sigma);
/* Eq. (hopf) of the paper at frequency omega > 0, branch -1 (the one that ends at the ZFH point
 * with the smaller a) or +1, family member n >= 0, arctan branch in (0, pi).
 * DS_ERR_NOT_FOUND where the square root is imaginary (omega > omega_max) or, at sigma = 0,
 * for branch +1 (it lies at a = inf). */
DS_API ds_status ds_hopf_approx_point(double sigma, double omega, int branch, int n, double *a,
                                      double *mu);
/* Newton on D(i omega) = 0 for (a, mu) at fixed omega and sigma, from (*a, *mu); the exact
 * transform of the Gaussian truncated to [lower, upper]. DS_ERR_NOT_FOUND without convergence.
 * (The Hopf curves of any other law are closed forms: ds_bifurcation_create.) */
DS_API ds_status ds_hopf_exact_point(double sigma, double lower, double upper, double omega,
                                     double *a, double *mu);

/* ---------------------------------------------------------------- bifurcation curves */

/* For a law other than the Gaussian (mu = E[tau], sigma its standard deviation) the _APPROX
 * moment curves coincide with the exact ones, and DS_CURVE_HOPF is Eq. (hopf) with that sigma:
 * the law replaced by the Gaussian of its first two cumulants. */
typedef enum {
    DS_CURVE_PITCHFORK = 0,    /* a E[tau] = 1, exact truncated mean */
    DS_CURVE_PITCHFORK_APPROX, /* a mu = 1 */
    DS_CURVE_HOPF,             /* Eq. (hopf), the Gaussian approximation */
    DS_CURVE_HOPF_EXACT,       /* D(i omega) = 0 with the exact transform */
    DS_CURVE_GLOBAL,           /* a E[tau^2] = 2 with a E[tau] < 1: rotating radius diverges */
    DS_CURVE_GLOBAL_APPROX     /* a (mu^2 + sigma^2) = 2 with a mu < 1 */
} ds_curve_kind;

/* "pitchfork", "pitchfork_approx", "hopf", "hopf_exact", "global", "global_approx". */
DS_API const char *ds_curve_kind_name(ds_curve_kind kind);

typedef struct {
    double omega; /* Hopf frequency; 0 on the pitchfork and global curves */
    double a;
    double mu; /* tau_0 */
} ds_curve_point;

typedef struct {
    ds_curve_kind kind;
    int n; /* Hopf family member; 0 for the other curves. For a law other than the Gaussian, n
              counts the turns of the phase in mu = (arg + Phi(omega) + 2 pi n) / omega, Phi the
              unwrapped phase of the law's centred transform, and may be negative for a skewed
              law whose Phi grows (docs/analysis.md) */
    size_t count;
    ds_curve_point *pts; /* owned by the ds_bifurcation */
    /* DS_CURVE_HOPF_EXACT only: largest relative distance to the approximate curve of the same
     * n, and the parting point: the exact point of largest mu whose relative distance to the
     * approximate curve exceeds part_tol (count 0 parting points: omega = a = mu = NaN). */
    double max_deviation;
    ds_curve_point part;
} ds_curve;

typedef struct {
    double sigma; /* tau_1 >= 0; default 0. Resolved (ds_bifurcation_get_params) to the law's
                     standard deviation for a law other than the Gaussian. */
    double lower; /* truncation interval of the Gaussian; default [0, inf) */
    double upper;
    ds_delay_dist delay; /* the law of the plane. DS_DELAY_TRUNC_GAUSS (the default): the
                            Gaussian of scale sigma on [lower, upper], located at mu = tau_0 (the
                            law's own mu, sigma, lower, upper are not read); DS_DELAY_FIXED: the
                            same at sigma = 0 on [0, inf); any other kind: its shift family, mu =
                            E[tau] from the smallest mean with delays >= 0 (sigma, lower, upper
                            not read). An empirical law's samples are copied by create. */
    int n_max;           /* Hopf members 0..n_max; default 3 */
    double a_max;    /* the box (0, a_max] x [0, mu_max]; a_max 0 = automatic: 5 at sigma = 0, */
    double mu_max;   /* 1.15 a+ of the ZFH formula for 0 < sigma < 1, 10 otherwise; mu_max 8 */
    size_t points;   /* samples per approximate curve; default 600 */
    double part_tol; /* relative distance for the parting point; default 1e-3 */
    int exact;       /* also compute the exact Hopf family; default 1 */
} ds_bifurcation_params;

DS_API ds_bifurcation_params ds_bifurcation_params_default(void);

typedef struct ds_bifurcation ds_bifurcation; /* opaque: the curves of one sigma */

/* DS_ERR_INVALID for parameters out of range, or a law that is DS_DELAY_MATRIX or fails
 * ds_delay_dist_check. */
DS_API ds_status ds_bifurcation_create(const ds_bifurcation_params *p, ds_bifurcation **out);
DS_API void ds_bifurcation_free(ds_bifurcation *b);
DS_API size_t ds_bifurcation_curve_count(const ds_bifurcation *b);
DS_API const ds_curve *ds_bifurcation_curve(const ds_bifurcation *b, size_t i);
/* The box actually used. */
DS_API void ds_bifurcation_box(const ds_bifurcation *b, double *a_max, double *mu_max);
/* The parameters as resolved (the automatic a_max filled in). */
DS_API void ds_bifurcation_get_params(const ds_bifurcation *b, ds_bifurcation_params *out);
/* The exact ZFH points of b's plane: ds_zfh_exact of its Gaussian, or ds_zfh_law of its law. */
DS_API ds_status ds_bifurcation_zfh(const ds_bifurcation *b, ds_zfh *out);
/* Where curve i of b crosses the line tau_0 = mu (a cut through the (a, mu) plane, e.g. the
 * (a, sigma) plane of Fig. 2d at the paper's mu = 2): the points (omega, a, mu) of every sign
 * change of its mu - mu along the curve, in curve order, linearly interpolated between samples
 * (so exact to the sampling: an eighth of the squared spacing times the curvature). Writes the
 * first max of them to out and their number to *count (which may exceed max). DS_ERR_INVALID
 * for i out of range, a non-finite mu, count NULL, or out NULL with max > 0. */
DS_API ds_status ds_bifurcation_crossings(const ds_bifurcation *b, size_t i, double mu,
                                          ds_curve_point *out, size_t max, size_t *count);

/* ---------------------------------------------------------------- stability of the stationary
 * state */

#define DS_STABILITY_MAX_ROOTS 24

/* The largest Chebyshev discretisation ds_stability_compute uses: a 2(M+1) square matrix, whose
 * eigenvalues (dgeev, ~ M^3) are the cost; at M = 600 one solve takes ~7 s on one core, and a
 * whole call at most ~10 s. docs/analysis.md says why this bounds every input. */
#define DS_STABILITY_MAX_NODES 600
/* The shortest history interval [-T, 0] of the discretisation: delays shorter than this (but not
 * 0) are collocated on [-1e-3, 0], since the differentiation matrix grows as M^2 / T and below
 * T ~ 1e-12 its rounding swamps the roots (mu = 1e-50 found no unstable root). */
#define DS_STABILITY_MIN_HISTORY 1e-3

typedef struct {
    double a;            /* coupling, finite and >= 0 (as in the model) */
    ds_delay_dist delay; /* any law but DS_DELAY_MATRIX */
    double shift;        /* added to every delay of the law: the (a, mu) plane of a law other
                            than the Gaussian (ds_stability_map_cell_params); finite, and the
                            shifted law must draw no negative delay; default 0 */
    int nodes;           /* Chebyshev nodes of the first discretisation; 0 = automatic */
    double tail;         /* support of the law cut at quantiles tail, 1 - tail; default 1e-13 */
} ds_stability_params;

DS_API ds_stability_params ds_stability_params_default(void);

/* The domain of ds_stability_compute, before any work: DS_OK, or DS_ERR_INVALID with the field
 * the failure is about in *field (if not NULL; DS_PARAM_A, DS_PARAM_MU, DS_PARAM_SIGMA,
 * DS_PARAM_DELAY_KIND, a field of ds_delay_dist_check_field for the law, DS_PARAM_MU for a
 * shift that makes delays negative, or DS_PARAM_NONE for nodes and tail) and a one-line reason
 * in msg that does not repeat the field's name. Besides the ranges of each field, the automatic
 * first discretisation M0 = 24 + ceil(1.5 R T) (R the root bound below, T the history length,
 * the 1 - tail quantile of the shifted delay) must leave its finer companion 1.5 M0 + 8 within
 * DS_STABILITY_MAX_NODES, i.e. R T <= ~246; that failure is blamed on a if R >= T, else on
 * sigma if the support reaches further above mu than mu itself, else on mu (for a law other
 * than the Gaussian: on DS_PARAM_DELAY_LAW if its upper tail reaches further above the mean
 * than the mean itself, else on DS_PARAM_MU). */
DS_API ds_status ds_stability_check(const ds_stability_params *p, ds_param_id *field, char *msg,
                                    size_t msg_len);

typedef struct {
    size_t count; /* roots stored, rightmost first (then Im >= 0) */
    double _Complex root[DS_STABILITY_MAX_ROOTS];
    double residual[DS_STABILITY_MAX_ROOTS]; /* |D(root)| of the exact D after Newton */
    int unstable;                            /* nontrivial roots with Re > 1e-10 (both members of a
                                                conjugate pair count) */
    double _Complex trivial;                 /* the removed root lambda = 0 as computed */
    double bound;                            /* every root with Re >= 0 has |lambda| <= bound */
    int nodes;                               /* Chebyshev nodes used (<= DS_STABILITY_MAX_NODES) */
    double re_min; /* the roots are those with Re >= re_min: 0 for the log-normal, whose
                      transform E[e^{-lambda tau}] diverges for Re lambda < 0 (so D has no root
                      there; count may then be 0), -INFINITY for every other law */
} ds_stability_result;

/* Rightmost roots of D(lambda) = 0 (scalar equation; each root is double for the 2D R):
 * eigenvalues of a Chebyshev collocation of the DDE's infinitesimal generator, each refined by
 * Newton on the exact D. The discretisation is repeated with 1.5 times more nodes, at most four
 * times and never beyond DS_STABILITY_MAX_NODES, until the roots in |lambda| <= bound agree.
 * DS_ERR_INVALID where ds_stability_check fails (nothing computed), DS_ERR_NOT_FOUND if the
 * roots never agree or no nontrivial root is refined, DS_ERR_EXTERNAL if LAPACK fails. */
DS_API ds_status ds_stability_compute(const ds_stability_params *p, ds_stability_result *out);
/* The same, calling cancel(ctx) before the computation, before each eigenvalue's Newton
 * refinement and thus between the rounds (cancel may be NULL; reason may be NULL only then). A
 * nonzero return stops it: DS_OK with *reason DS_STOP_INTERRUPTED and *out cleared (count 0:
 * nothing partial); otherwise *reason is DS_STOP_FINISHED and the status and *out are those of
 * ds_stability_compute. An empirical law of 8192 samples or more evaluates its
 * transform from binned moments, in work independent of the sample count (docs/analysis.md). */
DS_API ds_status ds_stability_compute_cb(const ds_stability_params *p, ds_cancel_fn cancel,
                                         void *ctx, ds_stability_result *out,
                                         ds_stop_reason *reason);

/* The most evaluations of D along one side of the rectangle of ds_char_eq_count_zeros (about a
 * second of work): a side that needs more is refused rather than sampled without end. */
#define DS_COUNT_ZEROS_MAX_EVALS 4000000L

/* An independent count of the zeros of D (exact transform) inside the rectangle
 * re_min < Re lambda < re_max, |Im lambda| < im_max, by the argument principle: the winding
 * number of D along the boundary, sampled with a step that is halved until the argument of D
 * turns by less than 0.3 rad between samples. With re_min a little above 0 (say 1e-7) and
 * re_max, im_max above ds_stability_result.bound it counts the unstable roots (the trivial root
 * lambda = 0 lies outside). DS_ERR_NOT_FOUND when a zero lies on (within 1e-12 of) the contour,
 * so that the count would be ambiguous; DS_ERR_TOO_BIG when a side needs more than
 * DS_COUNT_ZEROS_MAX_EVALS evaluations. */
DS_API ds_status ds_char_eq_count_zeros(const ds_delay_dist *d, double a, double re_min,
                                        double re_max, double im_max, int *count);

/* ---------------------------------------------------------------- closed-form mean-field states */

/* sqrt(1 - a E[tau]) of the translating state; NaN when a E[tau] >= 1 (none). */
DS_API double ds_meanfield_translating_speed(double a, const ds_delay_dist *d);
/* Rotating states R = r (cos W t, sin W t): W^2 = a (1 - C(W)), r^2 = (1 - a S(W) / W) / W^2 with
 * C - i S = L(i W). Writes up to max states with r^2 > 0, ascending W, and their number to
 * *count. */
DS_API ds_status ds_meanfield_rotating_states(double a, const ds_delay_dist *d, size_t max,
                                              double *freq, double *radius, size_t *count);
/* The coupling 2 / E[tau^2] of the global bifurcation (radius -> inf); valid where a E[tau] < 1. */
DS_API double ds_meanfield_global_coupling(const ds_delay_dist *d);

/* ---------------------------------------------------------------- mean-field integrator */

typedef struct {
    double a;                /* default 2 */
    ds_delay_dist delay;     /* any law but DS_DELAY_MATRIX, as given (no shift); an empirical
                                law's samples are copied by create (ds_meanfield_get_params
                                returns the copy). Default: ds_delay_dist_default() */
    double dt;               /* default 0.01 */
    double r0[2], v0[2];     /* R(0), R'(0); default (0, 0) and (0.1, 0) */
    ds_history_kind history; /* DS_HISTORY_CONSTANT (R(t) = r0, the default) or DS_HISTORY_LINEAR
                                (R(t) = r0 + t v0) for t < 0 */
    double swirl;      /* adds swirl (sin t, 1 - cos t) to the history for t < 0, a perturbation
                          off the line of r0 and v0 (on which R would stay); default 0 */
    double tail;       /* the law's support cut at quantiles tail, 1 - tail; default 1e-13 */
    double window_t1;  /* window of the asymptotic-state report; default both negative: */
    double window_t2;  /* the last 20% of the run */
    size_t max_memory; /* bytes the stored trajectory may take; default 1 GiB */
} ds_meanfield_params;

DS_API ds_meanfield_params ds_meanfield_params_default(void);

typedef struct ds_meanfield ds_meanfield; /* opaque */

typedef struct {
    double t1, t2;      /* window used */
    ds_state state;     /* DS_STATE_STATIONARY, _TRANSLATING, _ROTATING or _UNCLASSIFIED */
    double speed;       /* window mean of |R'| */
    double radius;      /* rotating: speed / |frequency|; otherwise the window mean of
                           |R - Rc|, Rc the window mean of R; NaN when translating or at rest */
    double frequency;   /* mean turning rate of the heading of R' over the window (signed) */
    double center[2];   /* Rc */
    double velocity[2]; /* window mean of R' */
} ds_meanfield_summary;

/* The parameters and the run to t_end, before any work: DS_OK; DS_ERR_INVALID with the field in
 * *field (if not NULL: DS_PARAM_A for a not finite or < 0, as in the model; DS_PARAM_DT,
 * DS_PARAM_MU for an invalid distribution, DS_PARAM_DELAY_KIND, DS_PARAM_HISTORY, DS_PARAM_T_END
 * unless t_end gives 1 to DS_MAX_STEPS steps of dt, DS_PARAM_WINDOW unless t1 < t2 <= t_end
 * where both are given, DS_PARAM_NONE for r0, v0, swirl, tail) and a one-line reason in msg
 * that does not repeat the field's name; DS_ERR_TOO_BIG when the storage exceeds max_memory:
 * DS_PARAM_T_END for the trajectory, and for the delay weights alone (over half the limit)
 * DS_PARAM_DT if they would fit at dt = 0.01, else DS_PARAM_SIGMA (sigma > mu) or DS_PARAM_MU. */
DS_API ds_status ds_meanfield_check(const ds_meanfield_params *p, double t_end, ds_param_id *field,
                                    char *msg, size_t msg_len);
/* ds_meanfield_check's statuses (without the field), then the allocation. */
DS_API ds_status ds_meanfield_create(const ds_meanfield_params *p, double t_end,
                                     ds_meanfield **out);
DS_API void ds_meanfield_free(ds_meanfield *m);
/* Heun steps to t_end; *reason is DS_STOP_FINISHED or DS_STOP_DIVERGED. */
DS_API ds_status ds_meanfield_integrate(ds_meanfield *m, ds_stop_reason *reason);
/* The same, calling cancel(ctx) every DS_MEANFIELD_POLL_STEPS steps (cancel may be NULL); a
 * nonzero return stops with *reason DS_STOP_INTERRUPTED, the samples so far kept, and a later
 * call continues from there. */
#define DS_MEANFIELD_POLL_STEPS 4096
DS_API ds_status ds_meanfield_integrate_cb(ds_meanfield *m, ds_cancel_fn cancel, void *ctx,
                                           ds_stop_reason *reason);
/* The stored trajectory: count samples t_k = k dt, R and R' as count*2 doubles each. */
DS_API size_t ds_meanfield_samples(const ds_meanfield *m, const double **R, const double **V);
DS_API double ds_meanfield_dt(const ds_meanfield *m);
DS_API ds_status ds_meanfield_summarize(const ds_meanfield *m, ds_meanfield_summary *out);
/* The parameters the integrator was created with. */
DS_API void ds_meanfield_get_params(const ds_meanfield *m, ds_meanfield_params *out);

/* ---------------------------------------------------------------- rotating waves of the full
 * system */

/* One delay realisation of the N-agent model as the rotating-wave analysis sees it: the coupling
 * acceleration of agent i is
 *
 *   - sum_{j != i} W_ij ( r_i(t) - r_j(t - tau_ij) )  (+ the Morse repulsion when repulsion > 0)
 *
 * and its self-propulsion (alpha - beta |v_i|^2) v_i (docs/model.md). In a rotating wave
 * r_i(t) = c + R(omega t) rho_i; docs/analysis.md, "Rotating waves", derives the equations.
 * Fields (all owned by the caller unless made by ds_wave_system_from_swarm):
 *   n        the number of agents, >= 2;
 *   alpha, beta  the self-propulsion (alpha >= 0, beta > 0);
 *   weight   n*n row-major, weight[i*n + j] = W_ij = c_i A_ij >= 0, the coupling of i to j with
 *            its normalisation (a/N all-to-all: every off-diagonal entry a/N); the diagonal is
 *            ignored;
 *   tau      n*n row-major, tau[i*n + j] = tau_ij >= 0, the delay with which i hears j; the
 *            diagonal is ignored;
 *   repulsion, repulsion_length, repulsion_delayed  as ds_params (repulsion 0: none);
 *   signal_speed, signal_explicit, signal_range  as ds_params (docs/model.md, "Finite signal
 *            speed"): signal_speed c > 0 finite makes tau the base delays tau0_ij, and the wave's
 *            delays tau_ij = tau0_ij + |rho_i - R(-omega tau_ij) rho_j| / c (explicit:
 *            tau0_ij + |rho_i - rho_j| / c), solved per pair wherever a function reads tau;
 *            0 (a zeroed field) or inf: the delays are tau as given. signal_range R (0: no
 *            limit) is the longest travel ds_wave_newton accepts, as the simulator's. The
 *            reception-time model needs |omega rho_j| < c for every heard j (the delay's fixed
 *            point contracts): otherwise the functions below return DS_ERR_RANGE. Not with
 *            repulsion_delayed (DS_ERR_INVALID), as the simulator. */
typedef struct {
    size_t n;
    double alpha, beta;
    const double *weight;
    const double *tau;
    double repulsion, repulsion_length;
    int repulsion_delayed;
    double signal_speed;
    int signal_explicit;
    double signal_range;
} ds_wave_system;

/* The system of one realisation of p, exactly as a swarm of p couples (the same delays, drawn by
 * ds_delay_dist_sample_pair / _directed / _receiver from delay_seed, or the delay matrix; the
 * graph of ds_params_adjacency with its normalisation: W_ij = (a/N) A_ij, or (a/k_i) A_ij with
 * k_i = sum_j A_ij and W_i. = 0 for k_i = 0): weight and tau are allocated here (release with
 * ds_wave_system_release). Refused with DS_ERR_INVALID, *field (if not NULL) and a reason in msg,
 * what has no rotating wave: switching delays (DS_PARAM_SWITCH_RATE), delay modulation
 * (DS_PARAM_MODULATION), noise (DS_PARAM_NOISE); parameters that fail ds_params_check_field.
 * A finite signal speed is taken into the system (tau holds the base delays tau0_ij, the
 * signal fields those of p). DS_ERR_NOMEM. */
DS_API ds_status ds_wave_system_from_params(const ds_params *p, ds_wave_system *out,
                                            ds_param_id *field, char *msg, size_t msg_len);
/* The same for a swarm's resolved parameters, its delays read by ds_swarm_delay. */
DS_API ds_status ds_wave_system_from_swarm(const ds_swarm *s, ds_wave_system *out, char *msg,
                                           size_t msg_len);
/* Frees the arrays of a system made by ds_wave_system_from_params/_swarm and zeroes it; NULL or a
 * zeroed system: nothing. */
DS_API void ds_wave_system_release(ds_wave_system *sys);

/* The co-rotating residual of (rho, omega), rho n*2 (x, y) about the centre c:
 *   g_i = omega^2 rho_i + (alpha - beta omega^2 |rho_i|^2) omega J rho_i
 *         - sum_j W_ij (rho_i - R(-omega tau_ij) rho_j) + (1/N) sum_j f(|d_ij|) d_ij / |d_ij|,
 * f(s) = (C_r / l_r) exp(-s / l_r), d_ij = rho_i - rho_j (current repulsion) or
 * rho_i - R(-omega tau_ij) rho_j (delayed), a pair at d = 0 exerting none; J the rotation by
 * +pi/2. g (2n doubles) vanishes exactly on a rotating wave r_i(t) = c + R(omega t) rho_i. With a
 * finite signal speed tau_ij is the wave's delay solved from tau0_ij (ds_wave_system):
 * DS_ERR_RANGE where a heard agent moves at |omega rho_j| >= c, DS_ERR_INVALID with the delayed
 * repulsion. */
DS_API ds_status ds_wave_equations(const ds_wave_system *sys, const double *rho, double omega,
                                   double *g);
/* Its exact derivative: jac is 2n x (2n + 1) row-major, column 2j + c the derivative by rho_j's
 * component c, column 2n the derivative by omega (a pair at d = 0 contributes no repulsion
 * term); with a finite signal speed the delays' own derivatives too (implicit differentiation,
 * docs/analysis.md "With a finite signal speed"; a link at d = 0 none), the errors of
 * ds_wave_equations. */
DS_API ds_status ds_wave_jacobian(const ds_wave_system *sys, const double *rho, double omega,
                                  double *jac);

/* Where Newton starts (docs/analysis.md, "Rotating waves"). */
typedef enum {
    DS_WAVE_START_STATE = 0, /* a run's state (x, y, vx, vy per agent): the centre
                                c = <r_i + J v_i / omega> and rho_i = r_i - c for the candidates
                                omega = +-omega_fit (the least-squares fit of v_i = omega J (r_i
                                - c)) and +-omega of the collapsed start, the one of smallest
                                residual kept (a snapshot of agents that move nearly alike does
                                not tell a wave from its mirror image by itself) */
    DS_WAVE_START_COLLAPSED, /* the mean field's rotating solution: every rho_i = (r, 0) with
                                omega^2 = S (1 - cos omega T), beta omega^2 r^2 = alpha -
                                S sin(omega T) / omega, S the mean row sum of W and T the
                                W-weighted mean delay; omega > 0 */
    DS_WAVE_START_SPLAY      /* the splay ring: rho_k = r (cos 2 pi k/N, sin 2 pi k/N), one
                                direction (omega > 0), omega^2 = S + w cos(omega T), beta omega^2
                                r^2 = alpha + w sin(omega T) / omega, w the mean off-diagonal W */
} ds_wave_start;

/* "state", "collapsed", "splay" ("unknown" otherwise). */
DS_API const char *ds_wave_start_name(ds_wave_start start);

#define DS_WAVE_MAX_ITER 60 /* the most Newton iterations ds_wave_options.max_iter allows */

typedef struct {
    double tol;          /* converged when max_i |g_i| <= tol (absolute); default 1e-10, > 0 */
    size_t max_iter;     /* 1 .. DS_WAVE_MAX_ITER; default 40 */
    ds_cancel_fn cancel; /* polled before each iteration (NULL, the default: never); nonzero
                            stops Newton with DS_ERR_INTERRUPTED */
    void *cancel_ctx;
} ds_wave_options;

DS_API ds_wave_options ds_wave_options_default(void);

/* A rotating wave (or a start, before Newton): rho owned (n*2, freed by ds_wave_release). */
typedef struct {
    size_t n;
    double omega;         /* angular frequency (> 0: counter-clockwise) */
    double *rho;          /* n*2: the agents about the centre, in the co-rotating frame */
    double center[2];     /* c, for a start from a state (0, 0 otherwise) */
    double com_radius;    /* |(1/N) sum rho_i|: the radius of the centre of mass's circle */
    double mean_distance; /* (1/N) sum |rho_i - <rho>|: the spread of the agents (the
                             simulator's <dr>, constant on the wave) */
    double radius;        /* (1/N) sum |rho_i| */
    double residual;      /* max_i |g_i| at the last iterate */
    size_t iterations;    /* Newton iterations taken */
    double history[DS_WAVE_MAX_ITER + 1]; /* max |g| at iterate 0 (the start) .. iterations */
} ds_wave;

/* The start of that kind into *out (allocated; ds_wave_release): state is n*4 (x, y, vx, vy) for
 * DS_WAVE_START_STATE (ignored otherwise). DS_ERR_INVALID for a NULL or non-finite state, a state
 * at rest (no frequency to fit), DS_ERR_NOT_FOUND where the mean field's equations have no
 * solution (the collapsed state needs S T^2 > 2 and a positive r^2), DS_ERR_NOMEM; msg says
 * which. */
DS_API ds_status ds_wave_start_make(const ds_wave_system *sys, ds_wave_start start,
                                    const double *state, ds_wave *out, char *msg, size_t msg_len);

/* Newton on the 2n + 1 unknowns (rho, omega) of w (in: the start; out: the wave), the 2n
 * residuals and the phase condition sum_i (J rho0_i) . rho_i = 0 (rho0 the start: the rotation
 * angle fixed), with the exact Jacobian, LU (LAPACK dgesv) and a backtracking step (halved up to
 * 10 times while max |g| does not decrease). DS_OK when max |g| <= tol; DS_ERR_NOT_FOUND with the
 * last iterate's residual in w->residual (w->rho and omega are then that iterate's, not a wave)
 * when it does not converge in max_iter, the step fails, the Jacobian is singular, or the
 * iterate reaches omega = 0 (|omega| < 1e-8: a stationary state, not a rotating wave);
 * DS_ERR_INVALID for bad options or a mismatched n; DS_ERR_INTERRUPTED when opt->cancel asked to
 * stop (w holds the last iterate); msg says which. w->history and iterations
 * hold the record either way; com_radius, mean_distance and radius the last iterate's. */
DS_API ds_status ds_wave_newton(const ds_wave_system *sys, const ds_wave_options *opt, ds_wave *w,
                                char *msg, size_t msg_len);
/* ds_wave_start_make then ds_wave_newton (opt NULL: defaults). On failure *out still holds the
 * last iterate (release it). */
DS_API ds_status ds_wave_find(const ds_wave_system *sys, ds_wave_start start, const double *state,
                              const ds_wave_options *opt, ds_wave *out, char *msg, size_t msg_len);
DS_API void ds_wave_release(ds_wave *w);

/* ---------------------------------------------------------------- continuation of a wave */

/* The parameter a wave is continued in: sigma and mu by ds_delay_dist_apply_moments (for the
 * Gaussian its tau_1 and tau_0), so each pair keeps its uniform draw and tau_ij(sigma) is the
 * simulator's realisation at every sigma; a the coupling; N the number of agents (natural steps
 * of one agent, the new agent started at the centroid; agents 0 .. N-1 keep their delays). */
typedef enum {
    DS_WAVE_CONT_SIGMA = 0,
    DS_WAVE_CONT_A,
    DS_WAVE_CONT_MU,
    DS_WAVE_CONT_N
} ds_wave_cont_param;

/* "sigma", "a", "mu", "N" ("unknown" otherwise). */
DS_API const char *ds_wave_cont_param_name(ds_wave_cont_param param);

/* The model's value of param, where a continuation in it starts (ds_wave_cont_options.from):
 * sigma is the truncated Gaussian's sigma, for another law its standard deviation; mu the
 * Gaussian's or the fixed delay's mu, for another law its mean; a; N (as a double). */
DS_API double ds_wave_cont_value(const ds_params *p, ds_wave_cont_param param);

/* The stability of one wave, from a spectrum (docs/analysis.md): the count of roots of the
 * linearisation in Re lambda > 0 other than the trivial 0 and +-i omega, and the rightmost
 * non-trivial root re + i im (im >= 0). */
typedef struct {
    int unstable;
    double re, im;
} ds_wave_stability;

/* Called at every point of a continuation (and while a Hopf point is refined): DS_OK with *out
 * filled; DS_ERR_NOT_FOUND: no certified answer at this point (it is kept without stability);
 * any other status ends the continuation with it. */
typedef ds_status (*ds_wave_stability_fn)(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                                          ds_wave_stability *out);

typedef struct {
    ds_wave_cont_param param; /* default DS_WAVE_CONT_SIGMA */
    double from, to;          /* the range, from != to, both valid values of the parameter (N:
                                 integers >= 2); default 0, 0.5 */
    size_t points;            /* the points over the range, >= 2: the step never exceeds
                                 |to - from| / (points - 1) (the continuation takes at most
                                 4 points + 200; N: every integer); default 100 */
    double step_min;          /* the smallest step (relative to |to - from|) before the wave is
                                 declared to cease; default 1e-6 */
    ds_wave_options newton;   /* tolerance and iterations of the corrector (max_iter capped at 12
                                 per step); default ds_wave_options_default */
    ds_wave_stability_fn stability; /* NULL: no stability (no Hopf points, no loss) */
    void *stability_ctx;
    size_t stability_every; /* the callback at every K-th point (and at folds; a change of
                               stability is then located between the points that have one, a
                               Hopf point refined by bisection to 1e-7 (1 + |param|)); 0 or 1:
                               every point (default) */
    ds_cancel_fn cancel;    /* polled before every step, every fold or Hopf refinement step and
                               every Newton iteration (NULL, the default: never); nonzero ends
                               the continuation with DS_WAVE_END_INTERRUPTED, the points finished
                               so far kept; a stability callback returning DS_ERR_INTERRUPTED
                               does the same (its point kept without stability) */
    void *cancel_ctx;
} ds_wave_cont_options;

DS_API ds_wave_cont_options ds_wave_cont_options_default(void);

typedef struct {
    double param;                                              /* the parameter's value */
    double omega, com_radius, mean_distance, radius, residual; /* as ds_wave */
    int has_stability; /* whether unstable, re, im hold the callback's answer */
    int unstable;
    double re, im;
    int fold; /* 1: a fold lies between the previous point and this one (the
                 refined fold is then the point itself) */
} ds_wave_cont_point;

/* How a continuation ended. */
typedef enum {
    DS_WAVE_END_RANGE = 0,  /* reached the range's other end (or left the range after a fold) */
    DS_WAVE_END_CEASES,     /* the wave ceases to exist: no corrector step converges down to the
                               smallest step, omega tends to 0, or the delay law refuses the value */
    DS_WAVE_END_POINTS,     /* the point budget was spent */
    DS_WAVE_END_INTERRUPTED /* o->cancel (or the stability callback) asked to stop: the points
                               are those finished before; an event being refined then is its
                               bracket's midpoint */
} ds_wave_cont_end;

/* How the wave first stops being stable along the branch. */
typedef enum {
    DS_WAVE_LOSS_NONE = 0, /* stable at every point (or no stability callback) */
    DS_WAVE_LOSS_FOLD,     /* at a fold (a real root through 0) */
    DS_WAVE_LOSS_HOPF,     /* a complex pair crosses (refined by bisection in the parameter) */
    DS_WAVE_LOSS_REAL,     /* a real root crosses away from a fold (a branch point) */
    DS_WAVE_LOSS_CEASES,   /* stable up to where the wave ceases to exist */
    DS_WAVE_LOSS_START     /* already unstable at the start */
} ds_wave_loss;

/* "range", "ceases", "points", "interrupted"; "none", "fold", "hopf", "real", "ceases", "start". */
DS_API const char *ds_wave_cont_end_name(ds_wave_cont_end end);
DS_API const char *ds_wave_loss_name(ds_wave_loss loss);

#define DS_WAVE_MAX_EVENTS 32 /* folds and Hopf points kept */

typedef struct {
    size_t npoints;
    ds_wave_cont_point *points; /* owned: ds_wave_cont_result_release */
    size_t nfolds, nhopf;
    double folds[DS_WAVE_MAX_EVENTS]; /* refined parameter values (relative 1e-8) */
    double hopf[DS_WAVE_MAX_EVENTS];
    ds_wave_cont_end end;
    ds_wave_loss loss;
    double param_c; /* where the wave stops being stable (loss != NONE), else NaN */
    ds_wave last;   /* the wave at the last point (owned) */
} ds_wave_cont_result;

/* Continues the wave of p in o->param from o->from to o->to (p's own value of the parameter is
 * replaced by from): start is a guess at from (any ds_wave of p.n agents, converged or a start;
 * Newton polishes it first, and its failure is the call's DS_ERR_NOT_FOUND). Pseudo-arclength
 * steps in (rho, omega, param) with the state's part weighted by 1/(2N + 1) (so that a step is
 * about its change of the parameter), a predictor along the tangent, the corrector with the
 * exact Jacobian in (rho, omega) and the parameter's column by central differences of the
 * residual (step 1e-6 (1 + |param|), one-sided at the range's lower bound of the parameter;
 * the corrector converges to G = 0 whatever that column's O(h^2) error). Step control: x1.5
 * after a step of <= 3 iterations, halved after a failed one. A fold is a sign change of the
 * tangent's parameter component, refined by secant steps on it. DS_ERR_INVALID (msg) for bad
 * options or parameters (ds_wave_system_from_params's refusals), DS_ERR_NOMEM; a continuation
 * that stops early is DS_OK with its end. */
DS_API ds_status ds_wave_continue(const ds_params *p, const ds_wave *start,
                                  const ds_wave_cont_options *o, ds_wave_cont_result *out,
                                  char *msg, size_t msg_len);
DS_API void ds_wave_cont_result_release(ds_wave_cont_result *r);

/* ---------------------------------------------------------------- the spectrum of a rotating wave
 *
 * The linearisation about a rotating wave r_i(t) = c + R(omega t) rho_i, written in the co-rotating
 * frame r_i = c + R(omega t)(rho_i + x_i), is the autonomous linear DDE (docs/analysis.md,
 * "Rotating waves: the linearisation and its spectrum")
 *
 *   x_i'' + 2 omega J x_i' - omega^2 x_i = S_i (x_i' + omega J x_i)
 *                                        - sum_j W_ij (x_i - R(-omega tau_ij) x_j(t - tau_ij)),
 *   S_i = (alpha - beta omega^2 |rho_i|^2) I - 2 beta omega^2 (J rho_i)(J rho_i)^T,
 *
 * (with repulsion also + sum_j Dh_ij (x_i - x_j), or (x_i - R(-omega tau_ij) x_j(t - tau_ij))
 * delayed, Dh_ij the derivative of ds_wave_equations' Morse term at d_ij)
 *
 * whose characteristic matrix Delta(lambda) (2n x 2n, x = e^{lambda t} v) is
 *
 *   Delta_ii = lambda^2 I + lambda (2 omega J - S_i) - omega^2 I - omega S_i J + d_i I,
 *   Delta_ij = -W_ij e^{-lambda tau_ij} R(-omega tau_ij)  (j != i),   d_i = sum_{j != i} W_ij,
 *
 * with repulsion Delta_ii - sum_j Dh_ij and Delta_ij + Dh_ij (current) or
 * + Dh_ij R(-omega tau_ij) e^{-lambda tau_ij} (delayed).
 *
 * Its trivial roots are 0 (rotation: v_i = J rho_i) and +-i omega (translation: v_i = (1, -+i)).
 * Vectors v are 2n complex numbers, v[2i], v[2i + 1] the x and y components of agent i's
 * displacement in the co-rotating frame; the perturbed wave is
 * r_i(t) = c + R(omega t)(rho_i + eps Re(e^{lambda t} v_i)). rho is n*2 doubles (x, y). */

/* Delta(lambda) and dDelta/dlambda (either may be NULL), 2n x 2n row-major, entry
 * (2i + a, 2j + b). DS_ERR_INVALID for a NULL sys, rho or n < 2 (nothing checked beyond; see
 * ds_wave_spectrum for the full checks). With a finite signal speed the delays are solved first
 * (n^2 doubles allocated: DS_ERR_NOMEM; DS_ERR_RANGE as ds_wave_equations) and Delta takes the
 * signal's terms: Delta_ii += sum_j E_ij, Delta_ij -= E_ij R(-omega tau_ij) e^{-lambda tau_ij}
 * (explicit: -= E_ij), E_ij = W_ij omega kappa_ij (J R(-omega tau_ij) rho_j) u_ij^T
 * (docs/analysis.md "With a finite signal speed"). Cost O(n^2). */
DS_API ds_status ds_wave_char_matrix(const ds_wave_system *sys, const double *rho, double omega,
                                     double _Complex lambda, double _Complex *delta,
                                     double _Complex *ddelta);

/* The relative residual of the wave equations
 *   -omega^2 rho_i - (alpha - beta omega^2 |rho_i|^2) omega J rho_i
 *     + sum_j W_ij (rho_i - R(-omega tau_ij) rho_j) = 0:
 * max_i |res_i| / (1 + max_i (omega^2 |rho_i| + |alpha - beta omega^2 |rho_i|^2| |omega| |rho_i|
 * + sum_j W_ij (|rho_i| + |rho_j|))), tau_ij solved with a finite signal speed. Returns NaN for
 * invalid input (NULL, n < 2, an agent as fast as the signal, the signal with the delayed
 * repulsion). */
DS_API double ds_wave_residual(const ds_wave_system *sys, const double *rho, double omega);

#define DS_WAVE_SPECTRUM_MAX_ROOTS 200

typedef struct {
    size_t roots;    /* K, the non-trivial roots listed (distinct; a conjugate pair is two),
                        1 .. DS_WAVE_SPECTRUM_MAX_ROOTS; default 20 */
    double wave_tol; /* the largest accepted ds_wave_residual of the wave; default 1e-8 */
    double spacing;  /* the distance between the expansion points of the starting values, in
                        units of 1 / tau_max; 0 = default 1 (docs/analysis.md) */
} ds_wave_spectrum_params;

DS_API ds_wave_spectrum_params ds_wave_spectrum_params_default(void);

typedef enum {
    DS_WAVE_ROOT_NONTRIVIAL = 0,
    DS_WAVE_ROOT_ROTATION,   /* lambda = 0 */
    DS_WAVE_ROOT_TRANSLATION /* lambda = +-i omega */
} ds_wave_root_kind;

typedef struct {
    double _Complex lambda;
    int multiplicity;       /* the dimension of the kernel of Delta(lambda) (singular values
                               <= 1e-9 of the largest); a trivial root with multiplicity m > 1
                               coincides with m - 1 non-trivial roots */
    ds_wave_root_kind kind; /* trivial roots identified within 1e-7 (1 + |omega|) */
    double residual;        /* smallest over largest singular value of Delta(lambda) */
} ds_wave_root;

typedef struct {
    size_t count; /* roots stored: the trivial ones found, then the K rightmost
                     non-trivial, all sorted by Re descending (then Im descending) */
    ds_wave_root root[DS_WAVE_SPECTRUM_MAX_ROOTS + 3];
    int unstable;         /* GUARANTEED: the non-trivial roots with Re lambda > 0, counted with
                             multiplicity, by the argument principle on the right half-disc of
                             radius 1.05 bound + 0.01 (trivial factors divided out) */
    int listed_unstable;  /* the same count from the listed roots (equal to unstable: checked) */
    double bound;         /* every root with Re lambda >= 0 has |lambda| <= bound */
    double wave_residual; /* ds_wave_residual of the input wave */
    long evaluations;     /* LU factorisations of Delta on the contour */
    int expansions;       /* expansion points used for the starting values */
} ds_wave_spectrum_result;

/* The rightmost p->roots non-trivial roots of det Delta(lambda) = 0 with multiplicities, the
 * trivial roots flagged, and the guaranteed count of unstable roots. Starting values: the
 * eigenvalues nearest each expansion point of the local quadratic eigenproblem (e^{-lambda tau}
 * linearised about the point; shift-invert Arnoldi, one LU of Delta per point), the points on a
 * grid along the imaginary axis and, as far as needed for K roots, to its left (to its right too
 * when the count holds more unstable roots than were found), each refined by nonlinear inverse
 * iteration on Delta(lambda) v = 0 to full precision. The listing right of the axis is complete
 * (checked against the count); further left it rests on the grid (docs/analysis.md). Cost:
 * O(N^3) per LU of the 2N x 2N Delta, a few thousand LUs (docs/benchmarks.md).
 * vectors: NULL, or room for (DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * 2n complex numbers; row k (2n
 * entries, unit 2-norm) is an eigenvector of root k. p NULL: the defaults. msg (may be NULL)
 * gets a one-line reason on failure.
 * DS_ERR_INVALID: NULL sys, rho or out, n < 2, alpha < 0, beta <= 0, a negative or non-finite
 * repulsion, a pair at distance 0 under repulsion (the Morse force has no derivative there: the
 * collapsed state), a non-finite or negative weight or delay, omega zero or non-finite, a residual
 * of the wave above wave_tol, or p out of range. DS_ERR_NOT_FOUND: a root on or next to the
 * imaginary axis (the count cannot be certified), or the listed roots in Re > 0 disagree with the
 * argument principle's count (never wrong roots). DS_ERR_NOMEM, DS_ERR_EXTERNAL (LAPACK).
 * With a finite signal speed the delays are solved once, the roots are those of the
 * state-dependent delay's linearisation (ds_wave_char_matrix); DS_ERR_RANGE where an agent moves
 * as fast as the signal, DS_ERR_INVALID for a linked pair at distance 0 ("signal speed: ...",
 * no derivative: a collapsed wave of the explicit model) or with the delayed repulsion.
 * cancel (may be NULL; reason may be NULL only then) is polled before each expansion, each
 * refinement and every 64 evaluations of the contour: a nonzero return gives DS_OK with *reason
 * DS_STOP_INTERRUPTED and *out cleared. */
DS_API ds_status ds_wave_spectrum(const ds_wave_system *sys, const double *rho, double omega,
                                  const ds_wave_spectrum_params *p, ds_wave_spectrum_result *out,
                                  double _Complex *vectors, ds_cancel_fn cancel, void *ctx,
                                  ds_stop_reason *reason, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* DELAYSWARM_ANALYSIS_H */
