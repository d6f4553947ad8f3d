/*
 * wave_impl.h - internal declarations shared by the rotating-wave spectrum files
 * (wave_linear.c, wave_search.c, wave_spectrum.c, wave_repulsion.c; wave.c for the Morse force).
 * Hidden like everything in internal.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_WAVE_IMPL_H
#define DS_WAVE_IMPL_H

#include "analysis.h"

/* The polynomial part of the diagonal block i of Delta: Delta_ii = lambda^2 I + lambda B + C
 * (2 x 2 row-major). */
void ds__wave_diag_parts(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                         double B[4], double C[4]);
/* rot[2k], rot[2k + 1] = cos, sin(omega tau_k) for the n*n delays (2 n^2 doubles). */
void ds__wave_rotations(const ds_wave_system *sys, double omega, double *rot);
/* ds_wave_char_matrix without its checks, with the rotations from ds__wave_rotations (rot may
 * be NULL: computed), the layout row-major or, transposed, column-major: both the same numbers. */
void ds__wave_char_matrix_rot(const ds_wave_system *sys, const double *rho, double omega,
                              const double *rot, double _Complex lambda, double _Complex *delta,
                              double _Complex *ddelta);
/* DS_OK or DS_ERR_INVALID with a one-line reason (everything but the wave's residual). */
ds_status ds__wave_check(const ds_wave_system *sys, const double *rho, double omega, char *msg,
                         size_t len);
/* A bound on |lambda| for every root with Re lambda >= s (wave_linear.c derives it). */
double ds__wave_bound(const ds_wave_system *sys, const double *rho, double omega, double s);
/* The largest delay of a linked pair (W_ij > 0), 0 if none. */
double ds__wave_tau_max(const ds_wave_system *sys);

/* The Morse repulsion (wave_repulsion.c): the force h(d) on a pair at d = rho_i - (rho_j or
 * Q_ij rho_j), (1/N) (C_r / l_r) e^{-|d| / l_r} d / |d| (0 at d = 0), and, if D is not NULL, its
 * derivative (2 x 2 row-major). */
void ds__wave_morse(const ds_wave_system *sys, const double d[2], double h[2], double *D);
/* Adds the linearised repulsion to Delta(lambda) and dDelta/dlambda (either may be NULL), as
 * ds__wave_char_matrix_rot lays them out (rot may be NULL). */
void ds__wave_repulsion_add(const ds_wave_system *sys, const double *rho, double omega,
                            const double *rot, double _Complex lambda, double _Complex *delta,
                            double _Complex *ddelta);
/* 1 (with the pair in *i, *j) when a pair's d_ij is within 1e-9 l_r of 0, where the Morse force
 * jumps (|h| -> C_r / (N l_r) in the direction of approach) and has no derivative: no
 * linearisation exists there (the simulator's h(0) = 0 only keeps a collapsed state in place). */
int ds__wave_repulsion_singular(const ds_wave_system *sys, const double *rho, double omega,
                                size_t *i, size_t *j);
/* Row i's repulsion in the bound for Re lambda >= s: *diag = |sum_j Dh_ij|_F (the diagonal
 * block's constant part) and *off = sum_j |Dh_ij|_F (times e^{-s tau_ij} when delayed). */
void ds__wave_repulsion_norms(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                              double s, double *diag, double *off);

/* The finite signal speed (wave_signal.c). The public functions take a system whose tau holds
 * the base delays tau0_ij; the spectrum's internal functions above and below (the rotations, the
 * characteristic matrix, the bound, the search, the count) take the resolved system of
 * ds__wave_signal_resolve, whose tau holds the wave's delays tau_ij, and add the signal's terms
 * wherever ds__wave_signal_on. */
typedef struct {
    double tau;        /* the link's delay */
    double cs, sn;     /* cos, sin (omega tau) */
    double q[2], e[2]; /* Q rho_j = R(-omega tau) rho_j and J Q rho_j */
    double u[2];       /* d / |d|, d = rho_i - Q rho_j (explicit: rho_i - rho_j); 0 at d = 0 */
    double dist;       /* |d| */
    double kappa;      /* 1 / (c - omega u . e) (explicit: 1 / c) */
} ds__wave_link;

/* 1 when the system has a finite signal speed c > 0. */
int ds__wave_signal_on(const ds_wave_system *sys);
/* The wave's delay of the link i <- j (i != j) solved from tau0 = sys->tau (signal on). */
double ds__wave_signal_solve(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                             size_t j);
/* ds__wave_signal_solve with the signal on, sys->tau[i n + j] without. */
double ds__wave_delay(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                      size_t j);
/* The link i <- j at the delay tau. */
void ds__wave_link_at(const ds_wave_system *sys, const double *rho, double omega, size_t i,
                      size_t j, double tau, ds__wave_link *l);
/* DS_OK (also without a signal), DS_ERR_INVALID with the delayed repulsion, DS_ERR_RANGE where a
 * heard agent moves at |omega rho_j| >= c (reception-time model), with a one-line reason. */
ds_status ds__wave_signal_check(const ds_wave_system *sys, const double *rho, double omega,
                                char *msg, size_t len);
/* *eff = *sys with tau the wave's delays (*tau allocated, free it; NULL and eff = sys without a
 * signal): ds__wave_signal_check's errors, DS_ERR_NOMEM. */
ds_status ds__wave_signal_resolve(const ds_wave_system *sys, const double *rho, double omega,
                                  ds_wave_system *eff, double **tau, char *msg, size_t len);
/* 1 (with the link in *i, *j) when a linked pair of the resolved system lies at |d| <= 1e-12
 * (|rho_i| + |rho_j|), where |d| / c has no derivative: no linearisation. */
int ds__wave_signal_singular(const ds_wave_system *eff, const double *rho, double omega, size_t *i,
                             size_t *j);
/* Adds the signal's terms to Delta(lambda) and dDelta/dlambda (either may be NULL) of the
 * resolved system, laid out as ds__wave_char_matrix_rot (rot may be NULL). */
void ds__wave_signal_add(const ds_wave_system *eff, const double *rho, double omega,
                         const double *rot, double _Complex lambda, double _Complex *delta,
                         double _Complex *ddelta);
/* Row i's signal terms in the bound for Re lambda >= s: *diag = |sum_j E_ij|_F and
 * *off = sum_j |E_ij|_F (times e^{-s tau_ij} in the reception-time model). */
void ds__wave_signal_norms(const ds_wave_system *eff, const double *rho, double omega, size_t i,
                           double s, double *diag, double *off);

/* ---------------------------------------------------------------- one computation (wave_search.c,
 * wave_spectrum.c) */

#include <lapacke.h>

/* Nonlinear inverse iteration: converged when the step is below DS__WAVE_NEWTON_TOL
 * (1 + |lambda|). */
#define DS__WAVE_NEWTON_TOL 1e-13
/* Two refined roots are the same root within DS__WAVE_SAME_TOL (1 + |lambda|): far above the
 * refined roots' error (~1e-13) and far below the spacing of the distinct roots resolved. */
#define DS__WAVE_SAME_TOL 1e-8
/* A singular value <= DS__WAVE_KERNEL_TOL times the largest counts in the kernel of Delta. */
#define DS__WAVE_KERNEL_TOL 1e-9
/* The most roots kept (distinct, Im >= 0). */
#define DS__WAVE_MAX_FOUND 4096

typedef struct {
    double _Complex z;
    int mult; /* kernel dimension (1 until ds__wave_kernel is asked) */
    double residual;
} ds__wave_found;

typedef struct {
    const ds_wave_system *sys;
    const double *rho;
    double omega;
    size_t m;                                /* 2n */
    double _Complex *D, *dD, *x, *v, *u, *w; /* m*m, m*m, then m each */
    double *sv;                              /* 2m */
    double *rot;                             /* ds__wave_rotations, 2 n^2 */
    lapack_int *ipiv;                        /* m */
    ds__wave_found *found;                   /* DS__WAVE_MAX_FOUND */
    size_t nfound;
    ds_cancel_fn cancel;
    void *cancel_ctx;
    int stopped;
    long evals;
} ds__wave_ctx;

int ds__wave_cancelled(ds__wave_ctx *c);
/* LU of Delta(z) in c->D (and Delta'(z) in c->dD if asked): 0, 1 if exactly singular, -1 on a
 * LAPACK failure. */
int ds__wave_factor(ds__wave_ctx *c, double _Complex z, int with_derivative);
/* Nonlinear inverse iteration from *z and the vector v0 (m entries; NULL: one inverse step from
 * a fixed generic vector); the unit eigenvector in c->v. 0 on convergence within |z| <= limit,
 * 1 otherwise, -1 on a LAPACK failure. */
int ds__wave_refine(ds__wave_ctx *c, double _Complex *z, double limit, const double _Complex *v0);
/* A unit vector of the kernel of Delta(z) at a root z in c->v (three steps of inverse iteration at
 * the fixed z); -1 on a LAPACK failure. */
int ds__wave_null_vector(ds__wave_ctx *c, double _Complex z);
/* Residual (smallest / largest singular value of Delta(z)) and kernel dimension; -1 on a LAPACK
 * failure. */
int ds__wave_kernel(ds__wave_ctx *c, double _Complex z, double *residual, int *mult);
/* DS_WAVE_ROOT_* of z (within 1e-7 (1 + |omega|)). */
int ds__wave_trivial_kind(const ds__wave_ctx *c, double _Complex z);
/* The starting values and their refinement (wave_search.c): right = 0, the columns Re <= 0 until
 * K roots are found; right = 1, the columns Re > 0 within the bound. Adds the expansion points
 * used to *expansions. */
ds_status ds__wave_search(ds__wave_ctx *c, const ds_wave_spectrum_params *p, int right,
                          int *expansions);

/* The certified count of ds_wave_spectrum (wave_spectrum.c) with the roots given (Im >= 0, each
 * with its multiplicity) divided out, with or without the reference poles: the count does not
 * depend on either (tests/test_wave_spectrum.c checks that). DS_ERR_NOT_FOUND where the contour
 * does not close, DS_ERR_NOMEM, DS_ERR_EXTERNAL. */
ds_status ds__wave_count_from(const ds_wave_system *sys, const double *rho, double omega,
                              const double _Complex *roots, const int *mult, size_t nroots,
                              int with_reference, int *count);

#endif /* DS_WAVE_IMPL_H */
