/*
 * wave_spectrum.c - the rightmost roots of det Delta(lambda) = 0 of a rotating wave and the
 * guaranteed count of its unstable roots (docs/analysis.md, "Rotating waves: the linearisation
 * and its spectrum").
 *
 * Starting values: at an expansion point lambda0 the delayed terms e^{-lambda tau} are replaced
 * by their tangent e^{-lambda0 tau}(1 - (lambda - lambda0) tau), which turns Delta into the
 * quadratic matrix polynomial lambda^2 I + lambda (Delta'(lambda0) - 2 lambda0 I)
 * + (Delta(lambda0) - lambda0^2 I - lambda0 (Delta'(lambda0) - 2 lambda0 I)); the eigenvalues of
 * its 4n x 4n companion matrix (LAPACK zgeev) within the trust radius 0.75 h of lambda0 start
 * nonlinear inverse iteration on Delta(lambda) v = 0 (quadratic convergence, also at a semisimple
 * multiple root). The expansion points form a grid of spacing h = spacing / tau_max: column
 * Re = 0 first, then Re = -h, -2h, ... until K roots lie in the part already covered; in each
 * column Im = 0, h, 2h, ... up to the bound on |lambda| for Re >= the column's left edge (the
 * roots come in conjugate pairs: Delta is real on the real axis).
 *
 * The count: the winding number of g(lambda) = det Delta(lambda) / (lambda (lambda^2 + omega^2)
 * (lambda + c)^(4n - 3)) along the boundary of the right half-disc of radius 1.05 bound + 0.01
 * (c > 0: its factor has no zero there and makes g tend to 1 far away, so that g turns slowly);
 * det Delta from the LU factorisation (zgetrf), its argument summed from the pivots, sampled
 * with a step that is halved until the argument turns by less than 0.3 rad between samples.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DS_PI 3.14159265358979323846

/* Nonlinear inverse iteration: converged when the step is below NEWTON_TOL (1 + |lambda|). */
#define NEWTON_TOL 1e-13
#define NEWTON_ITERS 60
/* Two refined roots are the same root within SAME_TOL (1 + |lambda|): far above the refined
 * roots' error (~1e-13) and far below the spacing of distinct roots that the checks resolve. */
#define SAME_TOL 1e-8
/* A singular value <= KERNEL_TOL times the largest counts in the kernel of Delta. */
#define KERNEL_TOL 1e-9
/* The most roots kept during the search (distinct, Im >= 0). */
#define MAX_FOUND 4096
/* The most evaluations of det Delta along the contour. */
#define MAX_EVALS 400000L

ds_wave_spectrum_params ds_wave_spectrum_params_default(void) {
    ds_wave_spectrum_params p = {.roots = 20, .wave_tol = 1e-8, .spacing = 1.0};
    return p;
}

typedef struct {
    double _Complex z;
    int mult;     /* kernel dimension */
    int absorbed; /* candidates that converged to it (or were merged into it) */
    double residual;
} found_root;

typedef struct {
    const ds_wave_system *sys;
    const double *rho;
    double omega;
    size_t m; /* 2n */
    double _Complex *D, *dD, *x, *y, *v, *u, *big, *eig;
    double *sv;
    lapack_int *ipiv;
    found_root *found;
    size_t nfound;
    ds_cancel_fn cancel;
    void *cancel_ctx;
    int stopped;
    long evals;
} wave_ctx;

static int cancelled(wave_ctx *c) {
    if (!c->stopped && c->cancel && c->cancel(c->cancel_ctx))
        c->stopped = 1;
    return c->stopped;
}

/* LU of Delta(z) in c->D; 0, 1 if exactly singular, -1 on a LAPACK failure. */
static int factor(wave_ctx *c, double _Complex z, int with_derivative) {
    ds_wave_char_matrix(c->sys, c->rho, c->omega, z, c->D, with_derivative ? c->dD : NULL);
    lapack_int info = LAPACKE_zgetrf(LAPACK_ROW_MAJOR, (lapack_int)c->m, (lapack_int)c->m, c->D,
                                     (lapack_int)c->m, c->ipiv);
    return info < 0 ? -1 : info > 0 ? 1 : 0;
}

static void solve(wave_ctx *c, double _Complex *b) {
    LAPACKE_zgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)c->m, 1, c->D, (lapack_int)c->m, c->ipiv, b,
                   1);
}

static double _Complex dot(const double _Complex *a, const double _Complex *b, size_t m) {
    double _Complex s = 0.0;
    for (size_t k = 0; k < m; k++)
        s += conj(a[k]) * b[k];
    return s;
}

static void normalise(double _Complex *v, size_t m) {
    double s = sqrt(creal(dot(v, v, m)));
    for (size_t k = 0; k < m; k++)
        v[k] /= s;
}

/* Singular values of Delta(z): residual (smallest / largest) and the kernel's dimension. */
static int kernel(wave_ctx *c, double _Complex z, double *residual, int *mult) {
    ds_wave_char_matrix(c->sys, c->rho, c->omega, z, c->D, NULL);
    double *super = c->sv + c->m;
    lapack_int info = LAPACKE_zgesvd(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)c->m, (lapack_int)c->m,
                                     c->D, (lapack_int)c->m, c->sv, NULL, 1, NULL, 1, super);
    if (info != 0)
        return -1;
    double top = c->sv[0];
    *residual = top > 0.0 ? c->sv[c->m - 1] / top : 0.0;
    *mult = 0;
    for (size_t k = 0; k < c->m; k++)
        *mult += c->sv[k] <= KERNEL_TOL * top;
    if (*mult == 0)
        *mult = 1; /* converged yet not singular to KERNEL_TOL: a simple root */
    return 0;
}

/* Nonlinear inverse iteration from z (Delta(z) x = Delta'(z) v, z -= (u^H v) / (u^H x)); the
 * eigenvector (unit norm) in c->v. 0 on convergence within |z| <= limit, 1 otherwise, -1 on a
 * LAPACK failure. */
static int refine(wave_ctx *c, double _Complex *zp, double limit) {
    double _Complex z = *zp;
    size_t m = c->m;
    int f = factor(c, z, 1);
    if (f < 0)
        return -1;
    for (size_t k = 0; k < m; k++) /* a fixed generic right-hand side: one inverse step */
        c->v[k] = 1.0 + 0.37 * sin(1.7 * (double)k + 0.3) + I * cos(2.3 * (double)k);
    if (f == 0) {
        solve(c, c->v);
        normalise(c->v, m);
    }
    memcpy(c->u, c->v, m * sizeof *c->u);
    for (int it = 0; it < NEWTON_ITERS; it++) {
        if (f == 1) { /* exactly singular: z is a root */
            *zp = z;
            return 0;
        }
        for (size_t r = 0; r < m; r++) {
            double _Complex s = 0.0;
            for (size_t k = 0; k < m; k++)
                s += c->dD[r * m + k] * c->v[k];
            c->x[r] = s;
        }
        solve(c, c->x);
        double _Complex ux = dot(c->u, c->x, m), uv = dot(c->u, c->v, m);
        if (ux == 0.0 || !isfinite(cabs(ux)))
            return 1;
        double _Complex step = uv / ux;
        z -= step;
        for (size_t k = 0; k < m; k++)
            c->v[k] = c->x[k] / ux;
        if (!isfinite(creal(z)) || !isfinite(cimag(z)) || cabs(z) > limit)
            return 1;
        if (cabs(step) <= NEWTON_TOL * (1.0 + cabs(z))) {
            normalise(c->v, m);
            *zp = z;
            return 0;
        }
        f = factor(c, z, 1);
        if (f < 0)
            return -1;
    }
    return 1;
}

/* ---------------------------------------------------------------- the search */

static int trivial_kind(const wave_ctx *c, double _Complex z) {
    double tol = 1e-7 * (1.0 + fabs(c->omega));
    if (cabs(z) <= tol)
        return DS_WAVE_ROOT_ROTATION;
    if (cabs(z - I * fabs(c->omega)) <= tol || cabs(z + I * fabs(c->omega)) <= tol)
        return DS_WAVE_ROOT_TRANSLATION;
    return DS_WAVE_ROOT_NONTRIVIAL;
}

/* Refines the candidate z0 and keeps the root if it is new (Im >= 0 stored). */
static ds_status try_candidate(wave_ctx *c, double _Complex z0, double limit) {
    double _Complex z = z0;
    int r = refine(c, &z, limit);
    if (r < 0)
        return DS_ERR_EXTERNAL;
    if (r > 0)
        return DS_OK; /* a starting value that leads nowhere: only a start */
    if (cimag(z) < 0.0)
        z = conj(z);
    if (fabs(cimag(z)) <= 1e-12 * (1.0 + cabs(z)))
        z = creal(z);
    for (size_t k = 0; k < c->nfound; k++)
        if (cabs(c->found[k].z - z) <= SAME_TOL * (1.0 + cabs(z))) {
            c->found[k].absorbed++;
            return DS_OK;
        }
    if (c->nfound == MAX_FOUND)
        return DS_OK;
    found_root f = {z, 1, 1, 0.0};
    if (kernel(c, z, &f.residual, &f.mult))
        return DS_ERR_EXTERNAL;
    c->found[c->nfound++] = f;
    return DS_OK;
}

static int by_re_desc(const void *pa, const void *pb) {
    const double _Complex *x = pa, *y = pb;
    if (creal(*x) != creal(*y))
        return creal(*x) > creal(*y) ? -1 : 1;
    return cimag(*x) > cimag(*y) ? -1 : (cimag(*x) < cimag(*y) ? 1 : 0);
}

/* The eigenvalues of the companion matrix of the quadratic expansion at z0, those within trust
 * of z0 with Im >= 0 (all of them for trust = INFINITY) in eig[0 .. *count). */
static ds_status expansion(wave_ctx *c, double _Complex z0, double trust, size_t *count) {
    size_t m = c->m, q = 2 * m;
    *count = 0;
    ds_wave_char_matrix(c->sys, c->rho, c->omega, z0, c->D, c->dD);
    double _Complex *A = c->big;
    memset(A, 0, q * q * sizeof *A);
    for (size_t r = 0; r < m; r++) {
        A[r * q + m + r] = 1.0;
        for (size_t k = 0; k < m; k++) {
            double _Complex b1 = c->dD[r * m + k] - (r == k ? 2.0 * z0 : 0.0);
            double _Complex c1 = c->D[r * m + k] - (r == k ? z0 * z0 : 0.0) - z0 * b1;
            A[(m + r) * q + k] = -c1;
            A[(m + r) * q + m + k] = -b1;
        }
    }
    if (LAPACKE_zgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)q, A, (lapack_int)q, c->eig, NULL, 1,
                      NULL, 1) != 0)
        return DS_ERR_EXTERNAL;
    for (size_t k = 0; k < q; k++) {
        double _Complex z = c->eig[k];
        if (cimag(z) < -1e-9 * (1.0 + cabs(z)) || !(cabs(z - z0) <= trust))
            continue;
        c->eig[(*count)++] = z;
    }
    qsort(c->eig, *count, sizeof *c->eig, by_re_desc);
    return DS_OK;
}

/* Non-trivial roots found with Re >= edge, a pair with Im > 0 counting twice. */
static size_t found_right_of(const wave_ctx *c, double edge) {
    size_t k = 0;
    for (size_t i = 0; i < c->nfound; i++)
        if (creal(c->found[i].z) >= edge && !trivial_kind(c, c->found[i].z))
            k += cimag(c->found[i].z) > 0.0 ? 2 : 1;
    return k;
}

/* One expansion point: its candidates refined, rightmost first. */
static ds_status expand_at(wave_ctx *c, double _Complex z0, double trust, double limit) {
    size_t nc;
    ds_status st = expansion(c, z0, trust, &nc);
    for (size_t k = 0; k < nc && st == DS_OK; k++) {
        if (cancelled(c))
            return DS_OK;
        st = try_candidate(c, c->eig[k], limit);
    }
    return st;
}

/* The grid of expansion points (file comment) until K roots lie right of the covered edge. */
static ds_status search(wave_ctx *c, const ds_wave_spectrum_params *p, int *expansions) {
    double tmax = ds__wave_tau_max(c->sys);
    *expansions = 0;
    if (tmax == 0.0) { /* no delay: Delta is quadratic and its companion exact */
        (*expansions)++;
        return expand_at(c, 0.0, INFINITY, INFINITY);
    }
    double h = p->spacing / tmax, trust = 0.75 * h;
    for (int col = 0; col < 64; col++) {
        double x = -h * col, Y = ds__wave_bound(c->sys, c->rho, c->omega, x - trust);
        double limit = 4.0 * ds__wave_bound(c->sys, c->rho, c->omega, x - 4.0 * h) + 10.0;
        for (int row = 0; row * h <= Y + trust; row++) {
            if (cancelled(c))
                return DS_OK;
            (*expansions)++;
            ds_status st = expand_at(c, x + I * (h * row), trust, limit);
            if (st != DS_OK)
                return st;
        }
        if (found_right_of(c, x - 0.5 * h) >= p->roots)
            break;
    }
    return DS_OK;
}

/* ---------------------------------------------------------------- the count */

/* log g(z) (file comment) up to multiples of 2 pi i; z within 1e-7 (1 + |omega|) of a trivial
 * root is moved to that distance along the imaginary axis (g is analytic there, so its
 * argument is continuous). 1 where Delta(z) is exactly singular, -1 on a LAPACK failure. */
static int log_g(wave_ctx *c, double _Complex z, double cshift, double _Complex *lg) {
    double w = fabs(c->omega), d = 1e-7 * (1.0 + w);
    const double _Complex t[3] = {0.0, I * w, -I * w};
    for (int k = 0; k < 3; k++)
        if (cabs(z - t[k]) < d)
            z = t[k] + (cimag(z) >= cimag(t[k]) ? I * d : -I * d);
    c->evals++;
    int f = factor(c, z, 0);
    if (f)
        return f;
    double _Complex s = 0.0;
    size_t m = c->m;
    for (size_t k = 0; k < m; k++) {
        s += clog(c->D[k * m + k]);
        if (c->ipiv[k] != (lapack_int)(k + 1))
            s += I * DS_PI;
    }
    s -= clog(z) + clog(z - I * w) + clog(z + I * w) + (double)(2 * m - 3) * clog(z + cshift);
    *lg = s;
    return 0;
}

static double wrap(double a) {
    return a - 2.0 * DS_PI * floor((a + DS_PI) / (2.0 * DS_PI));
}

/* The change of arg g along z(t), t in [0, 1] (seg 0: the imaginary axis from i R down to
 * -i R; seg 1: the arc R e^{i(-pi/2 + pi t)}). */
static ds_status winding(wave_ctx *c, int seg, double R, double cshift, double *turn) {
    double t = 0.0, h = 1e-3, total = 0.0;
    double _Complex lp, ln;
#define ZT(s) (seg == 0 ? I * R * (1.0 - 2.0 * (s)) : R * cexp(I * (-0.5 * DS_PI + DS_PI * (s))))
    int f = log_g(c, ZT(0.0), cshift, &lp);
    while (f == 0 && t < 1.0) {
        if (c->evals >= MAX_EVALS)
            return DS_ERR_NOT_FOUND;
        if (c->evals % 64 == 0 && cancelled(c))
            return DS_OK;
        double tn = fmin(1.0, t + h);
        f = log_g(c, ZT(tn), cshift, &ln);
        if (f)
            break;
        double da = wrap(cimag(ln - lp));
        if (fabs(da) > 0.3) {
            h *= 0.5;
            if (h < 1e-12)
                return DS_ERR_NOT_FOUND;
            continue;
        }
        total += da;
        lp = ln;
        t = tn;
        h = fmin(1.5 * h, 0.02);
    }
#undef ZT
    *turn = total;
    return f < 0 ? DS_ERR_EXTERNAL : f > 0 ? DS_ERR_NOT_FOUND : DS_OK;
}

/* The winding number of g on the right half-disc of radius R. */
static ds_status count_unstable(wave_ctx *c, double R, int *count) {
    /* c: minus the mean of the 4n roots of det(lambda^2 I + lambda B + C) (their sum is -tr B),
     * at least 0.1 (it only has to be > 0). */
    double trB = 0.0;
    for (size_t i = 0; i < c->sys->n; i++) {
        double B[4], C[4];
        ds__wave_diag_parts(c->sys, c->rho, c->omega, i, B, C);
        trB += B[0] + B[3];
    }
    double cshift = fmax(0.1, trB / (double)(2 * c->m));
    double t0 = 0.0, t1 = 0.0;
    ds_status st = winding(c, 0, R, cshift, &t0);
    if (st == DS_OK && !c->stopped)
        st = winding(c, 1, R, cshift, &t1);
    if (st != DS_OK || c->stopped)
        return st;
    double k = (t0 + t1) / (2.0 * DS_PI);
    if (fabs(k - round(k)) > 0.05)
        return DS_ERR_NOT_FOUND;
    *count = (int)lround(k);
    return DS_OK;
}

/* ---------------------------------------------------------------- the result */

static void push(ds_wave_spectrum_result *out, double _Complex z, const found_root *f, int kind) {
    ds_wave_root r = {z, f->mult, (ds_wave_root_kind)kind, f->residual};
    out->root[out->count++] = r;
}

/* The listing: the trivial roots, then the K rightmost non-trivial (conjugates expanded), sorted
 * by Re descending; the count of the listed roots in Re > 0. */
static void assemble(wave_ctx *c, size_t K, ds_wave_spectrum_result *out) {
    /* insertion sort of the found roots, Re descending (then Im) */
    for (size_t i = 1; i < c->nfound; i++) {
        found_root f = c->found[i];
        size_t j = i;
        while (j > 0 && by_re_desc(&c->found[j - 1].z, &f.z) > 0) {
            c->found[j] = c->found[j - 1];
            j--;
        }
        c->found[j] = f;
    }
    size_t listed = 0;
    out->listed_unstable = 0;
    for (size_t i = 0; i < c->nfound; i++) {
        const found_root *f = &c->found[i];
        int kind = trivial_kind(c, f->z), pair = cimag(f->z) > 0.0;
        if (creal(f->z) > 0.0)
            out->listed_unstable += (kind ? f->mult - 1 : f->mult) * (pair ? 2 : 1);
        if (kind) {
            push(out, f->z, f, kind);
            if (pair)
                push(out, conj(f->z), f, kind);
            continue;
        }
        for (int s = 0; s <= pair && listed < K; s++, listed++)
            push(out, s ? conj(f->z) : f->z, f, kind);
    }
    qsort(out->root, out->count, sizeof *out->root, by_re_desc);
}

/* Eigenvectors of the listed roots (one inverse step at the root itself). */
static ds_status vectors_of(wave_ctx *c, const ds_wave_spectrum_result *out, double _Complex *vec) {
    size_t m = c->m;
    for (size_t k = 0; k < out->count; k++) {
        double _Complex z =
            cimag(out->root[k].lambda) < 0.0 ? conj(out->root[k].lambda) : out->root[k].lambda;
        if (refine(c, &z, INFINITY) < 0)
            return DS_ERR_EXTERNAL;
        int cj = cimag(out->root[k].lambda) < 0.0;
        for (size_t r = 0; r < m; r++)
            vec[k * m + r] = cj ? conj(c->v[r]) : c->v[r];
    }
    return DS_OK;
}

static ds_status check_all(const ds_wave_system *sys, const double *rho, double omega,
                           const ds_wave_spectrum_params *p, ds_wave_spectrum_result *out,
                           ds_cancel_fn cancel, ds_stop_reason *reason, char *msg, size_t len) {
    if (!out || (cancel && !reason)) {
        if (msg && len)
            snprintf(msg, len, "no result, or a cancel callback without a reason");
        return DS_ERR_INVALID;
    }
    ds_status st = ds__wave_check(sys, rho, omega, msg, len);
    if (st != DS_OK)
        return st;
    if (p->roots < 1 || p->roots > DS_WAVE_SPECTRUM_MAX_ROOTS || !isfinite(p->wave_tol) ||
        !(p->wave_tol > 0.0) || !isfinite(p->spacing) || p->spacing < 0.0) {
        if (msg && len)
            snprintf(msg, len, "roots must be in 1..%d, wave_tol > 0 and spacing >= 0",
                     DS_WAVE_SPECTRUM_MAX_ROOTS);
        return DS_ERR_INVALID;
    }
    double res = ds_wave_residual(sys, rho, omega);
    if (!(res <= p->wave_tol)) {
        if (msg && len)
            snprintf(msg, len, "the wave's residual %.3g exceeds wave_tol %.3g: not a wave", res,
                     p->wave_tol);
        return DS_ERR_INVALID;
    }
    return DS_OK;
}

static ds_status wave_ctx_alloc(wave_ctx *c, size_t n) {
    size_t m = 2 * n, q = 2 * m;
    c->m = m;
    c->D = malloc(m * m * sizeof *c->D);
    c->dD = malloc(m * m * sizeof *c->dD);
    c->x = malloc(m * sizeof *c->x);
    c->v = malloc(m * sizeof *c->v);
    c->u = malloc(m * sizeof *c->u);
    c->y = NULL;
    c->big = malloc(q * q * sizeof *c->big);
    c->eig = malloc(q * sizeof *c->eig);
    c->sv = malloc(2 * m * sizeof *c->sv);
    c->ipiv = malloc(m * sizeof *c->ipiv);
    c->found = malloc(MAX_FOUND * sizeof *c->found);
    return c->D && c->dD && c->x && c->v && c->u && c->big && c->eig && c->sv && c->ipiv && c->found
               ? DS_OK
               : DS_ERR_NOMEM;
}

static void wave_ctx_free(wave_ctx *c) {
    free(c->D);
    free(c->dD);
    free(c->x);
    free(c->v);
    free(c->u);
    free(c->big);
    free(c->eig);
    free(c->sv);
    free(c->ipiv);
    free(c->found);
}

ds_status ds_wave_spectrum(const ds_wave_system *sys, const double *rho, double omega,
                           const ds_wave_spectrum_params *pp, ds_wave_spectrum_result *out,
                           double _Complex *vectors, ds_cancel_fn cancel, void *ctx,
                           ds_stop_reason *reason, char *msg, size_t msg_len) {
    ds_wave_spectrum_params p = pp ? *pp : ds_wave_spectrum_params_default();
    if (p.spacing == 0.0)
        p.spacing = 1.0;
    if (msg && msg_len)
        msg[0] = '\0';
    ds_status st = check_all(sys, rho, omega, &p, out, cancel, reason, msg, msg_len);
    if (st != DS_OK)
        return st;
    memset(out, 0, sizeof *out);
    if (reason)
        *reason = DS_STOP_FINISHED;
    out->wave_residual = ds_wave_residual(sys, rho, omega);
    out->bound = ds__wave_bound(sys, rho, omega, 0.0);
    wave_ctx c = {.sys = sys, .rho = rho, .omega = omega, .cancel = cancel, .cancel_ctx = ctx};
    st = wave_ctx_alloc(&c, sys->n);
    if (st == DS_OK && !cancelled(&c))
        st = search(&c, &p, &out->expansions);
    if (st == DS_OK && !c.stopped)
        st = count_unstable(&c, 1.05 * out->bound + 0.01, &out->unstable);
    out->evaluations = c.evals;
    if (st == DS_OK && !c.stopped) {
        assemble(&c, p.roots, out);
        if (out->listed_unstable != out->unstable) {
            if (msg && msg_len)
                snprintf(msg, msg_len,
                         "the roots found in Re > 0 (%d) disagree with the argument principle's "
                         "count (%d)",
                         out->listed_unstable, out->unstable);
            st = DS_ERR_NOT_FOUND;
        }
    } else if (st == DS_ERR_NOT_FOUND && msg && msg_len)
        snprintf(msg, msg_len,
                 "a root lies on or next to the imaginary axis: the count cannot be certified");
    if (st == DS_OK && !c.stopped && vectors)
        st = vectors_of(&c, out, vectors);
    if (c.stopped) {
        memset(out, 0, sizeof *out);
        *reason = DS_STOP_INTERRUPTED;
        st = DS_OK;
    } else if (st == DS_ERR_EXTERNAL && msg && msg_len)
        snprintf(msg, msg_len, "LAPACK failed");
    wave_ctx_free(&c);
    return st;
}
