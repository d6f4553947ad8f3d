/*
 * wave_spectrum.c - the rightmost roots of det Delta(lambda) = 0 of a rotating wave, their
 * multiplicities and the guaranteed count of its unstable roots (docs/analysis.md, "Rotating
 * waves: the linearisation and its spectrum"). The roots come from wave_search.c.
 *
 * The count: the zeros of g(lambda) = det Delta(lambda) / (lambda (lambda^2 + omega^2)) in the
 * right half-disc of radius 1.05 bound + 0.01 (bound: ds__wave_bound at Re >= 0; the trivial
 * factors divided out analytically) are the winding number along its boundary of
 *   g(lambda) (lambda + c)^e / (prod_k (lambda - lambda_k)^{m_k} prod_p (lambda - p))
 * plus the roots lambda_k found inside (with the multiplicities m_k used; the function is real on
 * the real axis, so the upper half of the boundary, twice, gives the winding): dividing by the
 * roots found leaves the count exact whatever was found, and makes the function turn slowly next
 * to them. The reference poles p are the zeros of prod_i det P_i(lambda), P_i the polynomial
 * part of the diagonal block i (the roots not found cluster about them: the coupling of one pair
 * is W = a/N), less the one nearest each root found and each trivial root, and less any with
 * Re p >= 0, so none lies on the contour or inside; (lambda + c), its zero at -c < 0, outside,
 * to the power e that makes the function tend to a constant far away. Without the poles (the
 * power e = d + 3 - 4n, d the roots deflated) the argument turned by ~pi per root not found
 * along the imaginary axis: 546 / 1451 / 2865 evaluations at N = 50 / 100 / 150 in
 * bench_wave_spectrum, 151 / 152 / 155 with them. det Delta comes from the LU factorisation
 * (zgetrf), its argument summed from the pivots; the boundary is sampled with a step halved
 * until, between samples, the argument turns by less than 0.3 rad and the modulus changes by less
 * than a factor e^0.3 (as ds_char_eq_count_zeros): with the argument alone, a zero passing the
 * contour between two samples turned it by nearly 2 pi, read as a small turn (a count 2 short,
 * seen in test_wave_spectrum's recount). A count of the zeros not found that comes out negative
 * is such a missed turn and fails too.
 * A root on or within 1e-10 of the imaginary axis, or a contour that does not close on an
 * integer, fails with DS_ERR_NOT_FOUND: never a wrong count.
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

/* The most evaluations of det Delta along the contour. */
#define MAX_EVALS 400000L
/* A non-trivial root within AXIS_TOL (1 + |lambda|) of the imaginary axis cannot be counted as
 * stable or unstable: far above the refined roots' error, far below any growth rate measured. */
#define AXIS_TOL 1e-10
/* The reference keeps only poles with Re <= -POLE_TOL (1 + |z|): none on the contour or inside. */
#define POLE_TOL 1e-6

ds_wave_spectrum_params ds_wave_spectrum_params_default(void) {
    ds_wave_spectrum_params p = {.roots = 20, .wave_tol = 1e-8, .spacing = 1.0};
    return p;
}

/* ---------------------------------------------------------------- the count */

static ds_status wave_ctx_alloc(ds__wave_ctx *c, size_t n);
static void wave_ctx_free(ds__wave_ctx *c);

/* The contour's function: g(z) / prod_k (z - f_k)^{m_k} over the non-trivial roots found (both
 * members of a pair) times (z + cshift)^{deg} with deg = deflated + 3 - 4n (file comment). */
typedef struct {
    double cshift;
    double deg;
    const double _Complex *pole; /* the reference's poles (file comment), npole of them */
    size_t npole;
} contour_fn;

/* log of the contour's function at z, up to multiples of 2 pi i; z within 1e-7 (1 + |omega|) of
 * a trivial root is moved to that distance along the imaginary axis (the function is analytic
 * there, so its argument is continuous). 1 where Delta(z) is exactly singular, -1 on a LAPACK
 * failure. */
static int log_g(ds__wave_ctx *c, const contour_fn *g, double _Complex z, double _Complex *lg) {
    double w = fabs(c->omega), d = 1e-7 * (1.0 + w);
    const double _Complex t[3] = {0.0, I * w, -I * w};
    for (int k = 0; k < 3; k++)
        if (cabs(z - t[k]) < d)
            z = t[k] + (cimag(z) >= cimag(t[k]) ? I * d : -I * d);
    c->evals++;
    int f = ds__wave_factor(c, z, 0);
    if (f)
        return f;
    double _Complex s = 0.0;
    size_t m = c->m;
    for (size_t k = 0; k < m; k++) {
        s += clog(c->D[k * m + k]);
        if (c->ipiv[k] != (lapack_int)(k + 1))
            s += I * DS_PI;
    }
    s -= clog(z) + clog(z - I * w) + clog(z + I * w);
    for (size_t k = 0; k < c->nfound; k++) {
        const ds__wave_found *r = &c->found[k];
        if (ds__wave_trivial_kind(c, r->z))
            continue;
        s -= r->mult * clog(z - r->z);
        if (cimag(r->z) > 0.0)
            s -= r->mult * clog(z - conj(r->z));
    }
    for (size_t k = 0; k < g->npole; k++)
        s -= clog(z - g->pole[k]);
    *lg = s + g->deg * clog(z + g->cshift);
    return 0;
}

static double wrap(double a) {
    return a - 2.0 * DS_PI * floor((a + DS_PI) / (2.0 * DS_PI));
}

/* The point at t in [0, 1] of segment seg: 0, the imaginary axis from i R down to 0; 1, the
 * quarter arc R e^{i pi t / 2} from R to i R. */
static double _Complex contour_at(int seg, double R, double t) {
    return seg == 0 ? I * R * (1.0 - t) : R * cexp(I * (0.5 * DS_PI * t));
}

/* The change of the argument along segment seg, in steps halved until, between samples, it
 * turns by less than 0.3 rad and the modulus changes by less than a factor e^0.3. */
static ds_status winding(ds__wave_ctx *c, const contour_fn *g, int seg, double R, double *turn) {
    double t = 0.0, h = 1e-3, total = 0.0;
    double _Complex lp, ln;
    int f = log_g(c, g, contour_at(seg, R, 0.0), &lp);
    while (f == 0 && t < 1.0) {
        if (c->evals >= MAX_EVALS)
            return DS_ERR_NOT_FOUND;
        if (c->evals % 64 == 0 && ds__wave_cancelled(c))
            return DS_OK;
        double tn = fmin(1.0, t + h);
        f = log_g(c, g, contour_at(seg, R, tn), &ln);
        if (f)
            break;
        double da = wrap(cimag(ln - lp));
        if (fabs(da) > 0.3 || fabs(creal(ln - lp)) > 0.3) {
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
    *turn = total;
    return f < 0 ? DS_ERR_EXTERNAL : f > 0 ? DS_ERR_NOT_FOUND : DS_OK;
}

/* The 4n zeros of prod_i det P_i into pole, from the eigenvalues of the 4 x 4 companions
 * [[0, I], [-C_i, -B_i]] of P_i(z) = z^2 I + z B_i + C_i; -1 if LAPACK fails. */
static int diag_zeros(const ds__wave_ctx *c, double _Complex *pole) {
    for (size_t i = 0; i < c->sys->n; i++) {
        double B[4], C[4], A[16] = {0}, wr[4], wi[4], work[16];
        ds__wave_diag_parts(c->sys, c->rho, c->omega, i, B, C);
        A[2] = A[7] = 1.0;
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) {
                A[(2 + a) * 4 + b] = -C[a * 2 + b];
                A[(2 + a) * 4 + 2 + b] = -B[a * 2 + b];
            }
        if (LAPACKE_dgeev_work(LAPACK_ROW_MAJOR, 'N', 'N', 4, A, 4, wr, wi, NULL, 1, NULL, 1, work,
                               16) != 0)
            return -1;
        for (int k = 0; k < 4; k++)
            pole[4 * i + (size_t)k] = wr[k] + I * wi[k];
    }
    return 0;
}

/* Removes from pole[0 .. *np) the one nearest z (swapped to the end); 0 if none is left. */
static int match(double _Complex *pole, size_t *np, double _Complex z) {
    if (*np == 0)
        return 0;
    size_t best = 0;
    for (size_t k = 1; k < *np; k++)
        if (cabs(pole[k] - z) < cabs(pole[best] - z))
            best = k;
    double _Complex t = pole[best];
    pole[best] = pole[*np - 1];
    pole[--*np] = t;
    return 1;
}

/* The reference's poles: the zeros of prod_i det P_i less, for each trivial root and each root
 * found (conjugates and multiplicities expanded), the nearest one left, and less those with
 * Re >= -POLE_TOL (1 + |z|) (none inside the contour or on it); the roots that find no zero
 * (as zeros) and the zeros dropped (as poles) go to the power of (z + c). 0, or -1 where LAPACK
 * fails (then no poles and the power 3 + deflated - 4n, as without a reference). */
static int reference(ds__wave_ctx *c, double _Complex *pole, contour_fn *g) {
    size_t np = 4 * c->sys->n, unmatched = 0;
    if (diag_zeros(c, pole))
        return -1;
    const double _Complex triv[3] = {0.0, I * fabs(c->omega), -I * fabs(c->omega)};
    for (int k = 0; k < 3; k++)
        unmatched += !match(pole, &np, triv[k]);
    for (size_t k = 0; k < c->nfound; k++) {
        const ds__wave_found *r = &c->found[k];
        if (ds__wave_trivial_kind(c, r->z))
            continue;
        for (int q = 0; q < r->mult; q++) {
            unmatched += !match(pole, &np, r->z);
            if (cimag(r->z) > 0.0)
                unmatched += !match(pole, &np, conj(r->z));
        }
    }
    size_t kept = 0;
    for (size_t k = 0; k < np; k++)
        if (creal(pole[k]) < -POLE_TOL * (1.0 + cabs(pole[k])))
            pole[kept++] = pole[k];
    g->pole = pole;
    g->npole = kept;
    /* det Delta / (z (z^2 + w^2)) grows as z^{4n - 3}; divided by the deflated roots and the
     * poles kept, as z^{(np - kept) - unmatched} (np = 4n - 3 - deflated + unmatched): (z + c)
     * to the opposite power makes the function tend to a constant */
    g->deg = (double)unmatched - (double)(np - kept);
    return 0;
}

/* The zeros of det Delta / (lambda (lambda^2 + omega^2)) in the right half-disc of radius R:
 * the winding number of the deflated function plus the deflated roots inside. */
static ds_status count_unstable(ds__wave_ctx *c, double R, int with_reference, int *count) {
    /* cshift: minus the mean of the 4n roots of det(lambda^2 I + lambda B + C) (their sum is
     * -tr B), at least 0.1 (it only has to be > 0). */
    double trB = 0.0;
    for (size_t i = 0; i < c->sys->n; i++) {
        double B[4], C[4];
        ds__wave_diag_parts(c->sys, c->rho, c->omega, i, B, C);
        trB += B[0] + B[3];
    }
    int deflated = 0, inside = 0;
    for (size_t k = 0; k < c->nfound; k++) {
        const ds__wave_found *r = &c->found[k];
        if (ds__wave_trivial_kind(c, r->z))
            continue;
        int d = r->mult * (cimag(r->z) > 0.0 ? 2 : 1);
        deflated += d;
        if (creal(r->z) > 0.0 && cabs(r->z) < R)
            inside += d;
    }
    double _Complex *pole = malloc(4 * c->sys->n * sizeof *pole);
    if (!pole)
        return DS_ERR_NOMEM;
    contour_fn g = {fmax(0.1, trB / (double)(2 * c->m)), (double)deflated + 3.0 - 2.0 * c->m, NULL,
                    0};
    if (with_reference)
        reference(c, pole, &g);
    /* Delta(conj z) = conj Delta(z), and the deflation, the reference's poles and (z + c) are
     * symmetric too: the function is real on the real axis and its turning along the lower
     * half of the boundary equals that along the upper half, from R over the arc to i R and down
     * the axis to 0. */
    double t0 = 0.0, t1 = 0.0;
    ds_status st = winding(c, &g, 1, R, &t1);
    if (st == DS_OK && !c->stopped)
        st = winding(c, &g, 0, R, &t0);
    free(pole);
    if (st != DS_OK || c->stopped)
        return st;
    double k = 2.0 * (t0 + t1) / (2.0 * DS_PI);
    /* k counts the zeros inside less the deflated roots inside: the zeros not found, never
     * negative. A negative k is a turn the sampling missed: no count rather than a wrong one. */
    if (fabs(k - round(k)) > 0.05 || k < -0.5)
        return DS_ERR_NOT_FOUND;
    *count = (int)lround(k) + inside;
    return DS_OK;
}

ds_status ds__wave_count_from(const ds_wave_system *sys, const double *rho, double omega,
                              const double _Complex *roots, const int *mult, size_t nroots,
                              int with_reference, int *count) {
    ds__wave_ctx c = {.sys = sys, .rho = rho, .omega = omega};
    ds_status st = wave_ctx_alloc(&c, sys->n);
    for (size_t k = 0; st == DS_OK && k < nroots && k < DS__WAVE_MAX_FOUND; k++)
        c.found[c.nfound++] = (ds__wave_found){roots[k], mult[k], 0.0};
    if (st == DS_OK)
        st = count_unstable(&c, 1.05 * ds__wave_bound(sys, rho, omega, 0.0) + 0.01, with_reference,
                            count);
    wave_ctx_free(&c);
    return st;
}

/* ---------------------------------------------------------------- the result */

static int found_desc(const void *pa, const void *pb) {
    const ds__wave_found *x = pa, *y = pb;
    if (creal(x->z) != creal(y->z))
        return creal(x->z) > creal(y->z) ? -1 : 1;
    return cimag(x->z) > cimag(y->z) ? -1 : (cimag(x->z) < cimag(y->z) ? 1 : 0);
}

/* Sorts the found roots and computes the multiplicity of those listed and of those in Re > 0;
 * DS_ERR_NOT_FOUND for a non-trivial root on the imaginary axis (or a multiple trivial one). */
static ds_status multiplicities(ds__wave_ctx *c, size_t K, char *msg, size_t len) {
    qsort(c->found, c->nfound, sizeof *c->found, found_desc);
    size_t listed = 0;
    for (size_t i = 0; i < c->nfound; i++) {
        ds__wave_found *f = &c->found[i];
        int kind = ds__wave_trivial_kind(c, f->z);
        if (!kind && listed >= K && creal(f->z) <= 0.0)
            continue;
        if (ds__wave_kernel(c, f->z, &f->residual, &f->mult))
            return DS_ERR_EXTERNAL;
        if (!kind)
            listed += cimag(f->z) > 0.0 ? 2 : 1;
        if ((!kind && fabs(creal(f->z)) <= AXIS_TOL * (1.0 + cabs(f->z))) ||
            (kind && f->mult > 1)) {
            if (msg && len)
                snprintf(msg, len,
                         "a root lies on the imaginary axis at %.6g%+.6gi: the count of unstable "
                         "roots cannot be certified",
                         creal(f->z), cimag(f->z));
            return DS_ERR_NOT_FOUND;
        }
    }
    return DS_OK;
}

static void push(ds_wave_spectrum_result *out, double _Complex z, const ds__wave_found *f,
                 int kind) {
    ds_wave_root r = {z, f->mult, (ds_wave_root_kind)kind, f->residual};
    out->root[out->count++] = r;
}

static int root_desc(const void *pa, const void *pb) {
    const ds_wave_root *x = pa, *y = pb;
    if (creal(x->lambda) != creal(y->lambda))
        return creal(x->lambda) > creal(y->lambda) ? -1 : 1;
    return cimag(x->lambda) > cimag(y->lambda) ? -1 : (cimag(x->lambda) < cimag(y->lambda));
}

/* The listing (sorted found roots): the trivial roots, then the K rightmost non-trivial
 * (conjugates expanded), by Re descending; the count of the roots found in Re > 0. */
static void assemble(ds__wave_ctx *c, size_t K, ds_wave_spectrum_result *out) {
    size_t listed = 0;
    out->listed_unstable = 0;
    for (size_t i = 0; i < c->nfound; i++) {
        const ds__wave_found *f = &c->found[i];
        int kind = ds__wave_trivial_kind(c, f->z), pair = cimag(f->z) > 0.0;
        if (!kind && creal(f->z) > 0.0)
            out->listed_unstable += f->mult * (pair ? 2 : 1);
        if (kind) {
            push(out, f->z, f, kind);
            if (pair)
                push(out, conj(f->z), f, kind);
            continue;
        }
        for (int s = 0; s <= pair && listed < K; s++, listed++)
            push(out, s ? conj(f->z) : f->z, f, kind);
    }
    qsort(out->root, out->count, sizeof *out->root, root_desc);
}

/* Eigenvectors of the listed roots (inverse iteration at the root itself, which stays put). */
static ds_status vectors_of(ds__wave_ctx *c, const ds_wave_spectrum_result *out,
                            double _Complex *vec) {
    size_t m = c->m;
    for (size_t k = 0; k < out->count; k++) {
        int cj = cimag(out->root[k].lambda) < 0.0;
        double _Complex z = cj ? conj(out->root[k].lambda) : out->root[k].lambda;
        if (ds__wave_null_vector(c, z))
            return DS_ERR_EXTERNAL;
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

static ds_status wave_ctx_alloc(ds__wave_ctx *c, size_t n) {
    size_t m = 2 * n;
    c->m = m;
    c->D = malloc(m * m * sizeof *c->D);
    c->dD = malloc(m * m * sizeof *c->dD);
    c->x = malloc(4 * m * sizeof *c->x);
    c->v = c->x ? c->x + m : NULL;
    c->u = c->x ? c->x + 2 * m : NULL;
    c->w = c->x ? c->x + 3 * m : NULL;
    c->sv = malloc(2 * m * sizeof *c->sv);
    c->ipiv = malloc(m * sizeof *c->ipiv);
    c->found = malloc(DS__WAVE_MAX_FOUND * sizeof *c->found);
    c->rot = malloc(2 * n * n * sizeof *c->rot);
    if (c->rot)
        ds__wave_rotations(c->sys, c->omega, c->rot);
    return c->D && c->dD && c->x && c->sv && c->ipiv && c->found && c->rot ? DS_OK : DS_ERR_NOMEM;
}

static void wave_ctx_free(ds__wave_ctx *c) {
    free(c->D);
    free(c->dD);
    free(c->x);
    free(c->sv);
    free(c->ipiv);
    free(c->found);
    free(c->rot);
}

/* Search, multiplicities, count and listing; the status and message of ds_wave_spectrum. The
 * columns right of the axis are searched only when the count holds more roots than were found. */
static ds_status compute(ds__wave_ctx *c, const ds_wave_spectrum_params *p,
                         ds_wave_spectrum_result *out, char *msg, size_t len) {
    ds_status st = ds__wave_search(c, p, 0, &out->expansions);
    if (st == DS_OK && !c->stopped)
        st = multiplicities(c, p->roots, msg, len);
    if (st == DS_OK && !c->stopped) {
        st = count_unstable(c, 1.05 * out->bound + 0.01, 1, &out->unstable);
        if (st == DS_ERR_NOT_FOUND && msg && len)
            snprintf(msg, len,
                     "the argument principle did not close (a root next to the "
                     "imaginary axis): the count cannot be certified");
    }
    if (st == DS_OK && !c->stopped) {
        assemble(c, p->roots, out);
        if (out->listed_unstable != out->unstable) {
            st = ds__wave_search(c, p, 1, &out->expansions);
            if (st == DS_OK && !c->stopped)
                st = multiplicities(c, p->roots, msg, len);
            out->count = 0;
            if (st == DS_OK && !c->stopped)
                assemble(c, p->roots, out);
        }
    }
    out->evaluations = c->evals;
    if (st != DS_OK || c->stopped)
        return st;
    if (out->listed_unstable != out->unstable) {
        if (msg && len)
            snprintf(msg, len,
                     "the roots found in Re > 0 (%d) disagree with the argument principle's "
                     "count (%d)",
                     out->listed_unstable, out->unstable);
        return DS_ERR_NOT_FOUND;
    }
    return DS_OK;
}

/* The resolved system of a finite signal speed (or sys itself), refused where a link lies at
 * distance 0. */
static ds_status resolved(const ds_wave_system *sys, const double *rho, double omega,
                          ds_wave_system *eff, double **tau, char *msg, size_t len) {
    ds_status st = ds__wave_signal_resolve(sys, rho, omega, eff, tau, msg, len);
    size_t i, j;
    if (st == DS_OK && ds__wave_signal_on(sys) &&
        ds__wave_signal_singular(eff, rho, omega, &i, &j)) {
        if (msg && len)
            snprintf(msg, len,
                     "signal speed: agents %zu and %zu at distance 0, where the delay has no "
                     "derivative: no linearisation",
                     i, j);
        free(*tau);
        *tau = NULL;
        st = DS_ERR_INVALID;
    }
    return st;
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
    ds_wave_system eff; /* the delays solved with a finite signal speed (wave_signal.c) */
    double *tau;
    if ((st = resolved(sys, rho, omega, &eff, &tau, msg, msg_len)) != DS_OK)
        return st;
    memset(out, 0, sizeof *out);
    if (reason)
        *reason = DS_STOP_FINISHED;
    out->wave_residual = ds_wave_residual(sys, rho, omega);
    out->bound = ds__wave_bound(&eff, rho, omega, 0.0);
    ds__wave_ctx c = {.sys = &eff, .rho = rho, .omega = omega, .cancel = cancel, .cancel_ctx = ctx};
    st = wave_ctx_alloc(&c, sys->n);
    if (st == DS_OK && !ds__wave_cancelled(&c))
        st = compute(&c, &p, out, msg, msg_len);
    if (st == DS_OK && !c.stopped && vectors)
        st = vectors_of(&c, out, vectors);
    if (c.stopped) {
        memset(out, 0, sizeof *out);
        *reason = DS_STOP_INTERRUPTED;
        st = DS_OK;
    } else if (st == DS_ERR_EXTERNAL && msg && msg_len)
        snprintf(msg, msg_len, "LAPACK failed");
    else if (st == DS_ERR_NOMEM && msg && msg_len)
        snprintf(msg, msg_len, "out of memory");
    wave_ctx_free(&c);
    free(tau);
    return st;
}
