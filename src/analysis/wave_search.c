/*
 * wave_search.c - the roots of a rotating wave's characteristic matrix Delta(lambda): their
 * starting values from local quadratic expansions and their refinement (docs/analysis.md,
 * "Rotating waves: the linearisation and its spectrum").
 *
 * At an expansion point z0 the delayed terms e^{-lambda tau} are replaced by their tangent
 * e^{-z0 tau}(1 - (lambda - z0) tau): Delta becomes the quadratic matrix polynomial
 * Q(lambda) = lambda^2 I + lambda B1 + C1 with B1 = Delta'(z0) - 2 z0 I and Q(z0) = Delta(z0).
 * The eigenvalues of Q nearest z0 are those of largest modulus of (A - z0 I)^{-1}, A the 4n x 4n
 * companion matrix of Q; Arnoldi on that operator needs one LU of the 2n x 2n Delta(z0) and a
 * solve per step, (A - z0 I)^{-1} (x1, x2) = (a, x1 + z0 a) with
 * Delta(z0) a = -(x2 + (Delta'(z0) - z0 I) x1). Its Ritz values within the trust radius 0.75 h of
 * z0 start nonlinear inverse iteration on Delta(lambda) v = 0,
 *   Delta(z) x = Delta'(z) v,  z <- z - (u^H v) / (u^H x),  v <- x / (u^H x),
 * quadratic at a simple root and at a semisimple multiple one, started from the Ritz vector.
 * The expansion points form a grid of spacing h = spacing / tau_max: the columns Re = 0 and -h
 * first, then Re = -2h, -3h, ... until K roots lie in the part already covered; in each column
 * Im = h (row + ROW_OFFSET), row = -1, 0, 1, ... up to the bound on |lambda| for Re >= the
 * column's left edge (roots come in conjugate pairs: Delta is real on the real axis, so a
 * candidate with Im < 0 is conjugated). Within a column the candidates are refined rightmost
 * first, and no further once K roots lie to the right of the next one by more than h / 2 and it
 * lies left of -1.5 h. The columns Re = h, 2h, ... are searched (every candidate refined) only
 * when the count holds more unstable roots than were found.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NEWTON_ITERS 60
/* Arnoldi steps of a first try; tripled (up to 4n) while more than a third of the Ritz values
 * fall within the trust radius (then the disc may hold more eigenvalues than were resolved).
 * 30, not 60: the Gram-Schmidt of 60 steps cost ~10 LUs per expansion point at N = 50, and the
 * roots came out the same (bench_wave_spectrum N = 50 0.44 -> 0.36 s CPU). */
#define ARNOLDI_FIRST 30
/* The rows of expansion points lie at Im = h (row + ROW_OFFSET), row = -1, 0, 1, ...: off the
 * real axis, so that no expansion point is the trivial root 0 (where Delta is singular). */
#define ROW_OFFSET 0.137
/* A Ritz value is kept only within its expansion point's square |Re|, |Im| <= CELL trust, and
 * within the disc of radius trust (0.75 h): with CELL = 1 the disc alone decides. A tighter
 * square (0.6 h: each root refined from fewer points) lost roots whose Ritz value, a tangent
 * expansion's eigenvalue 0.3 h - 0.4 h from the point, fell just outside the square of the
 * nearest point and outside the disc of the next (test_wave_spectrum's collocation_complete:
 * a pair right of the 20th root missing, about 1 draw in 20). */
#define CELL 1.0

int ds__wave_cancelled(ds__wave_ctx *c) {
    if (!c->stopped && c->cancel && c->cancel(c->cancel_ctx))
        c->stopped = 1;
    return c->stopped;
}

int ds__wave_factor(ds__wave_ctx *c, double _Complex z, int with_derivative) {
    ds__wave_char_matrix_rot(c->sys, c->rho, c->omega, c->rot, z, c->D,
                             with_derivative ? c->dD : NULL);
    /* The row-major Delta read column-major is Delta^T: same determinant, and Delta x = b is
     * solved as (Delta^T)^T x = b; the _work routines neither transpose nor scan for NaN. */
    lapack_int info = LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, (lapack_int)c->m, (lapack_int)c->m,
                                          c->D, (lapack_int)c->m, c->ipiv);
    return info < 0 ? -1 : info > 0 ? 1 : 0;
}

static void solve(ds__wave_ctx *c, double _Complex *b) {
    LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'T', (lapack_int)c->m, 1, c->D, (lapack_int)c->m, c->ipiv,
                        b, (lapack_int)c->m);
}

/* a^H b, in real arithmetic (C's complex product checks for infinities at every step). */
static double _Complex dot(const double _Complex *a, const double _Complex *b, size_t m) {
    double re = 0.0, im = 0.0;
    for (size_t k = 0; k < m; k++) {
        double ar = creal(a[k]), ai = cimag(a[k]), br = creal(b[k]), bi = cimag(b[k]);
        re += ar * br + ai * bi;
        im += ar * bi - ai * br;
    }
    return re + I * im;
}

/* w -= h v, in real arithmetic. */
static void axpy_minus(double _Complex h, const double _Complex *v, double _Complex *w, size_t m) {
    double hr = creal(h), hi = cimag(h);
    for (size_t k = 0; k < m; k++) {
        double vr = creal(v[k]), vi = cimag(v[k]);
        w[k] -= (hr * vr - hi * vi) + I * (hr * vi + hi * vr);
    }
}

static void normalise(double _Complex *v, size_t m) {
    double s = sqrt(creal(dot(v, v, m)));
    for (size_t k = 0; k < m; k++)
        v[k] /= s;
}

/* y = M x for the m x m row-major M, in real arithmetic. */
static void matvec(const double _Complex *M, const double _Complex *x, double _Complex *y,
                   size_t m) {
    for (size_t r = 0; r < m; r++) {
        double re = 0.0, im = 0.0;
        const double _Complex *row = M + r * m;
        for (size_t k = 0; k < m; k++) {
            double ar = creal(row[k]), ai = cimag(row[k]), br = creal(x[k]), bi = cimag(x[k]);
            re += ar * br - ai * bi;
            im += ar * bi + ai * br;
        }
        y[r] = re + I * im;
    }
}

int ds__wave_kernel(ds__wave_ctx *c, double _Complex z, double *residual, int *mult) {
    ds__wave_char_matrix_rot(c->sys, c->rho, c->omega, c->rot, z, c->D, NULL);
    lapack_int info = LAPACKE_zgesvd(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)c->m, (lapack_int)c->m,
                                     c->D, (lapack_int)c->m, c->sv, NULL, 1, NULL, 1, c->sv + c->m);
    if (info != 0)
        return -1;
    double top = c->sv[0];
    *residual = top > 0.0 ? c->sv[c->m - 1] / top : 0.0;
    *mult = 0;
    for (size_t k = 0; k < c->m; k++)
        *mult += c->sv[k] <= DS__WAVE_KERNEL_TOL * top;
    if (*mult == 0)
        *mult = 1; /* converged, yet not singular to the tolerance: a simple root */
    return 0;
}

int ds__wave_refine(ds__wave_ctx *c, double _Complex *zp, double limit, const double _Complex *v0) {
    double _Complex z = *zp;
    size_t m = c->m;
    int f = ds__wave_factor(c, z, 1);
    if (f < 0)
        return -1;
    if (v0)
        memcpy(c->v, v0, m * sizeof *c->v);
    else { /* a fixed generic right-hand side: one inverse step */
        for (size_t k = 0; k < m; k++)
            c->v[k] = 1.0 + 0.37 * sin(1.7 * (double)k + 0.3) + I * cos(2.3 * (double)k);
        if (f == 0)
            solve(c, c->v);
    }
    normalise(c->v, m);
    memcpy(c->u, c->v, m * sizeof *c->u);
    for (int it = 0; it < NEWTON_ITERS; it++) {
        if (f == 1) { /* exactly singular: z is a root */
            *zp = z;
            return 0;
        }
        matvec(c->dD, c->v, c->x, m);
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
        if (cabs(step) <= DS__WAVE_NEWTON_TOL * (1.0 + cabs(z))) {
            normalise(c->v, m);
            *zp = z;
            return 0;
        }
        f = ds__wave_factor(c, z, 1);
        if (f < 0)
            return -1;
    }
    return 1;
}

int ds__wave_null_vector(ds__wave_ctx *c, double _Complex z) {
    int f = ds__wave_factor(c, z, 0);
    /* an exactly zero pivot: a few rounding units off the root, then more (the exact trivial
     * root 0 of a collapsed wave stays exactly singular one unit off); inverse iteration
     * converges the faster the nearer the root */
    for (double off = 2e-16; f > 0 && off < 1e-9; off *= 100.0)
        f = ds__wave_factor(c, z + off * (1.0 + cabs(z)), 0);
    if (f)
        return -1;
    for (size_t k = 0; k < c->m; k++)
        c->v[k] = 1.0 + 0.37 * sin(1.7 * (double)k + 0.3) + I * cos(2.3 * (double)k);
    for (int it = 0; it < 3; it++) {
        solve(c, c->v);
        normalise(c->v, c->m);
    }
    return isfinite(creal(c->v[0])) && isfinite(cimag(c->v[0])) ? 0 : -1;
}

int ds__wave_trivial_kind(const ds__wave_ctx *c, double _Complex z) {
    double tol = 1e-7 * (1.0 + fabs(c->omega));
    if (cabs(z) <= tol)
        return DS_WAVE_ROOT_ROTATION;
    if (cabs(z - I * fabs(c->omega)) <= tol || cabs(z + I * fabs(c->omega)) <= tol)
        return DS_WAVE_ROOT_TRANSLATION;
    return DS_WAVE_ROOT_NONTRIVIAL;
}

/* Refines the candidate z0 and keeps the root if it is new (stored with Im >= 0). */
static ds_status try_candidate(ds__wave_ctx *c, double _Complex z0, const double _Complex *v0,
                               double limit) {
    double _Complex z = z0;
    int r = ds__wave_refine(c, &z, limit, v0);
    if (r < 0)
        return DS_ERR_EXTERNAL;
    if (r > 0)
        return DS_OK; /* a starting value that leads nowhere: it was only a start */
    if (cimag(z) < 0.0)
        z = conj(z);
    if (fabs(cimag(z)) <= 1e-12 * (1.0 + cabs(z)))
        z = creal(z);
    for (size_t k = 0; k < c->nfound; k++)
        if (cabs(c->found[k].z - z) <= DS__WAVE_SAME_TOL * (1.0 + cabs(z)))
            return DS_OK;
    if (c->nfound < DS__WAVE_MAX_FOUND)
        c->found[c->nfound++] = (ds__wave_found){z, 1, 0.0};
    return DS_OK;
}

/* ---------------------------------------------------------------- the expansions */

/* A starting value and the index of its starting vector. */
typedef struct {
    double _Complex z;
    size_t vec;
} candidate;

typedef struct {
    size_t kmax, q;             /* Arnoldi steps at most, 4n */
    double _Complex *V, *H;     /* (kmax + 1) x q basis, (kmax + 1) x kmax Hessenberg (row-major) */
    double _Complex *Hs, *ritz; /* kmax x kmax copy, kmax values */
    double _Complex *theta; /* kmax eigenvalues of the Hessenberg matrix (ritz = z0 + 1/theta) */
    double _Complex *S;     /* kmax x kmax: the selected eigenvectors of H (columns) */
    lapack_logical *sel;    /* kmax: which are selected */
    lapack_int *ifail;      /* kmax: zhsein's failures per selected vector */
    candidate *cand;        /* the column's candidates */
    double _Complex *cvec;  /* their starting vectors, m each */
    size_t ncand, capcand;
} arnoldi_ws;

/* y = (A - z0 I)^{-1} x (file comment), with Delta(z0) factored in c->D and Delta'(z0) in c->dD. */
static void apply(ds__wave_ctx *c, double _Complex z0, const double _Complex *x,
                  double _Complex *y) {
    size_t m = c->m;
    const double _Complex *x1 = x, *x2 = x + m;
    matvec(c->dD, x1, c->w, m);
    for (size_t k = 0; k < m; k++)
        c->w[k] = -(x2[k] + c->w[k] - z0 * x1[k]);
    solve(c, c->w);
    for (size_t k = 0; k < m; k++) {
        y[k] = c->w[k];
        y[m + k] = x1[k] + z0 * c->w[k];
    }
}

/* k Arnoldi steps (classical Gram-Schmidt, twice); the Ritz values of the k' <= k steps done
 * (fewer at an invariant subspace) mapped back to lambda = z0 + 1/theta, written to a->ritz
 * (the eigenvalues theta of the Hessenberg matrix by zhseqr, no vectors: expansion asks zhsein
 * for those of the few selected; a dense zgeev with all vectors was ~30% of a spectrum at N = 50).
 */
static ds_status arnoldi(ds__wave_ctx *c, arnoldi_ws *a, double _Complex z0, size_t k,
                         size_t *nritz) {
    size_t q = a->q, done = k;
    double _Complex *V = a->V, *H = a->H;
    for (size_t r = 0; r < q; r++)
        V[r] = 1.0 + 0.5 * cos(0.9 * (double)r + 0.1) + I * sin(1.3 * (double)r);
    normalise(V, q);
    memset(H, 0, (k + 1) * k * sizeof *H);
    for (size_t j = 0; j < k; j++) {
        double _Complex *w = V + (j + 1) * q;
        apply(c, z0, V + j * q, w);
        for (int pass = 0; pass < 2; pass++)
            for (size_t i = 0; i <= j; i++) {
                double _Complex h = dot(V + i * q, w, q);
                H[i * k + j] += h;
                axpy_minus(h, V + i * q, w, q);
            }
        double nw = sqrt(creal(dot(w, w, q))), col = nw;
        for (size_t i = 0; i <= j; i++)
            col = fmax(col, cabs(H[i * k + j]));
        H[(j + 1) * k + j] = nw;
        if (!(nw > 1e-13 * col)) {
            done = j + 1; /* an invariant subspace: its Ritz values are exact */
            break;
        }
        for (size_t r = 0; r < q; r++)
            w[r] /= nw;
    }
    for (size_t i = 0; i < done; i++)
        for (size_t j = 0; j < done; j++)
            a->Hs[i * done + j] = H[i * k + j];
    if (LAPACKE_zhseqr(LAPACK_ROW_MAJOR, 'E', 'N', (lapack_int)done, 1, (lapack_int)done, a->Hs,
                       (lapack_int)done, a->theta, NULL, (lapack_int)done) != 0)
        return DS_ERR_EXTERNAL;
    for (size_t i = 0; i < done; i++)
        a->ritz[i] = a->theta[i] != 0.0 ? z0 + 1.0 / a->theta[i] : INFINITY;
    *nritz = done;
    return DS_OK;
}

/* Adds z with the position part of the Ritz vector of column j of a->S (ncol columns, over the
 * `done` Arnoldi vectors; j >= ncol: a generic start), conjugated with z when Im z < 0. */
static ds_status add_candidate(ds__wave_ctx *c, arnoldi_ws *a, double _Complex z, size_t j,
                               size_t ncol, size_t done) {
    size_t m = c->m;
    if (a->ncand == a->capcand) {
        size_t cap = a->capcand ? 2 * a->capcand : 256;
        candidate *p = realloc(a->cand, cap * sizeof *p);
        double _Complex *v = realloc(a->cvec, cap * m * sizeof *v);
        if (p)
            a->cand = p;
        if (v)
            a->cvec = v;
        if (!p || !v)
            return DS_ERR_NOMEM;
        a->capcand = cap;
    }
    int cj = cimag(z) < 0.0;
    double _Complex *v = a->cvec + a->ncand * m;
    for (size_t r = 0; r < m; r++) {
        double _Complex s = j < ncol ? 0.0 : 1.0;
        for (size_t i = 0; i < done && j < ncol; i++)
            s += a->V[i * a->q + r] * a->S[i * ncol + j];
        v[r] = cj ? conj(s) : s;
    }
    a->cand[a->ncand] = (candidate){cj ? conj(z) : z, a->ncand};
    a->ncand++;
    return DS_OK;
}

/* The candidates of the expansion at z0: Ritz values within trust with Im >= 0. */
static ds_status expansion(ds__wave_ctx *c, arnoldi_ws *a, double _Complex z0, double trust) {
    int f = ds__wave_factor(c, z0, 1);
    if (f < 0)
        return DS_ERR_EXTERNAL;
    if (f > 0) /* z0 itself is a root */
        return add_candidate(c, a, z0, 0, 0, 0);
    size_t k = a->q < ARNOLDI_FIRST || isinf(trust) ? a->q : ARNOLDI_FIRST, nr = 0, inside;
    for (;;) {
        ds_status st = arnoldi(c, a, z0, k, &nr);
        if (st != DS_OK)
            return st;
        inside = 0;
        for (size_t i = 0; i < nr; i++)
            inside += cabs(a->ritz[i] - z0) <= trust;
        if (3 * inside <= k || k == a->q || nr < k)
            break;
        k = 3 * k < a->q ? 3 * k : a->q;
    }
    lapack_int nsel = 0, got = 0;
    for (size_t i = 0; i < nr; i++) {
        double _Complex d = a->ritz[i] - z0;
        a->sel[i] =
            cabs(d) <= trust &&
            (isinf(trust) || (fabs(creal(d)) <= CELL * trust && fabs(cimag(d)) <= CELL * trust));
        nsel += a->sel[i] != 0;
    }
    /* The selected eigenvectors of the Hessenberg matrix (rows 0 .. nr of a->H, row stride k) by
     * inverse iteration; one that does not converge (ifail) starts from a generic vector. */
    /* LAPACKE's NaN check reads the output vectors too (even with initv 'N'): zeroed, so that
     * leftovers cannot fail the call (valgrind: an uninitialised read in zge_nancheck). */
    if (nsel)
        memset(a->S, 0, nr * (size_t)nsel * sizeof *a->S);
    if (nsel &&
        LAPACKE_zhsein(LAPACK_ROW_MAJOR, 'R', 'N', 'N', a->sel, (lapack_int)nr, a->H, (lapack_int)k,
                       a->theta, NULL, nsel, a->S, nsel, nsel, &got, NULL, a->ifail) < 0)
        return DS_ERR_EXTERNAL;
    for (size_t i = 0, col = 0; i < nr; i++) {
        if (!a->sel[i])
            continue;
        size_t j = col < (size_t)got && a->ifail[col] == 0 ? col : (size_t)nsel;
        ds_status st = add_candidate(c, a, a->ritz[i], j, (size_t)nsel, nr);
        col++;
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

static int by_re_desc(const void *pa, const void *pb) {
    const candidate *x = pa, *y = pb;
    if (creal(x->z) != creal(y->z))
        return creal(x->z) > creal(y->z) ? -1 : 1;
    return cimag(x->z) > cimag(y->z) ? -1 : (cimag(x->z) < cimag(y->z) ? 1 : 0);
}

/* Non-trivial roots found with Re >= edge, a pair with Im > 0 counting twice. */
static size_t found_right_of(const ds__wave_ctx *c, double edge) {
    size_t k = 0;
    for (size_t i = 0; i < c->nfound; i++)
        if (creal(c->found[i].z) >= edge && !ds__wave_trivial_kind(c, c->found[i].z))
            k += cimag(c->found[i].z) > 0.0 ? 2 : 1;
    return k;
}

/* The column's candidates refined rightmost first (file comment); one within 1e-9 of an
 * earlier one is the same eigenvalue of Q split by rounding, not refined again. */
static ds_status refine_column(ds__wave_ctx *c, arnoldi_ws *a, size_t K, double h, double limit) {
    qsort(a->cand, a->ncand, sizeof *a->cand, by_re_desc);
    for (size_t k = 0; k < a->ncand; k++) {
        double _Complex z = a->cand[k].z;
        if (creal(z) < -1.5 * h && found_right_of(c, creal(z) + 0.5 * h) >= K)
            break;
        int dup = 0;
        for (size_t j = k;
             j-- > 0 && !dup && creal(a->cand[j].z) - creal(z) <= 1e-9 * (1.0 + cabs(z));)
            dup = cabs(a->cand[j].z - z) <= 1e-9 * (1.0 + cabs(z));
        if (dup)
            continue;
        if (ds__wave_cancelled(c))
            return DS_OK;
        ds_status st = try_candidate(c, z, a->cvec + a->cand[k].vec * c->m, limit);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

static ds_status columns(ds__wave_ctx *c, arnoldi_ws *a, const ds_wave_spectrum_params *p,
                         int *expansions) {
    double tmax = ds__wave_tau_max(c->sys);
    if (tmax == 0.0) { /* no delay: Delta is quadratic and its companion exact */
        (*expansions)++;
        ds_status st = expansion(c, a, 0.0, INFINITY);
        return st == DS_OK ? refine_column(c, a, c->m * 4, INFINITY, INFINITY) : st;
    }
    double h = p->spacing / tmax, trust = 0.75 * h;
    for (int col = 0; col < 64; col++) {
        double x = -h * col, Y = ds__wave_bound(c->sys, c->rho, c->omega, x - trust);
        double limit = 4.0 * ds__wave_bound(c->sys, c->rho, c->omega, x - 4.0 * h) + 10.0;
        a->ncand = 0;
        for (int row = -1; row * h <= Y + trust; row++) {
            if (ds__wave_cancelled(c))
                return DS_OK;
            (*expansions)++;
            ds_status st = expansion(c, a, x + I * (h * (row + ROW_OFFSET)), trust);
            if (st != DS_OK)
                return st;
        }
        ds_status st = refine_column(c, a, p->roots, h, limit);
        if (st != DS_OK || c->stopped)
            return st;
        if (col >= 1 && found_right_of(c, x - 0.5 * h) >= p->roots)
            break;
    }
    return DS_OK;
}

/* The columns Re = h, 2h, ... right of the axis, up to the bound on |lambda| for Re >= 0 (every
 * candidate refined): asked for only when the count finds more unstable roots than the left
 * columns did. */
static ds_status right_columns(ds__wave_ctx *c, arnoldi_ws *a, const ds_wave_spectrum_params *p,
                               int *expansions) {
    double tmax = ds__wave_tau_max(c->sys);
    if (tmax == 0.0)
        return DS_OK; /* the companion was exact: nothing more to find */
    double h = p->spacing / tmax, trust = 0.75 * h;
    double R = ds__wave_bound(c->sys, c->rho, c->omega, 0.0), limit = 4.0 * R + 10.0;
    for (int col = 1; h * col - trust <= R; col++) {
        double x = h * col, e = fmax(0.0, x - trust), Y = sqrt(fmax(0.0, R * R - e * e));
        a->ncand = 0;
        for (int row = -1; row * h <= Y + trust; row++) {
            if (ds__wave_cancelled(c))
                return DS_OK;
            (*expansions)++;
            ds_status st = expansion(c, a, x + I * (h * (row + ROW_OFFSET)), trust);
            if (st != DS_OK)
                return st;
        }
        ds_status st = refine_column(c, a, (size_t)-1, h, limit);
        if (st != DS_OK || c->stopped)
            return st;
    }
    return DS_OK;
}

ds_status ds__wave_search(ds__wave_ctx *c, const ds_wave_spectrum_params *p, int right,
                          int *expansions) {
    arnoldi_ws a = {0};
    a.q = 2 * c->m;
    a.kmax = a.q;
    a.V = malloc((a.kmax + 1) * a.q * sizeof *a.V);
    a.H = malloc((a.kmax + 1) * a.kmax * sizeof *a.H);
    a.Hs = malloc(a.kmax * a.kmax * sizeof *a.Hs);
    a.ritz = malloc(a.kmax * sizeof *a.ritz);
    a.S = malloc(a.kmax * a.kmax * sizeof *a.S);
    a.theta = malloc(a.kmax * sizeof *a.theta);
    a.sel = malloc(a.kmax * sizeof *a.sel);
    a.ifail = malloc(a.kmax * sizeof *a.ifail);
    ds_status st = !(a.V && a.H && a.Hs && a.ritz && a.S && a.theta && a.sel && a.ifail)
                       ? DS_ERR_NOMEM
                   : right ? right_columns(c, &a, p, expansions)
                           : columns(c, &a, p, expansions);
    free(a.S);
    free(a.theta);
    free(a.sel);
    free(a.ifail);
    free(a.cvec);
    free(a.V);
    free(a.H);
    free(a.Hs);
    free(a.ritz);
    free(a.cand);
    return st;
}
