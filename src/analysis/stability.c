/*
 * stability.c - rightmost roots of the characteristic equation D(lambda) = a (1 - L(lambda)) -
 * lambda + lambda^2 of the mean field's stationary state.
 *
 * A root finder started from guesses can miss roots without noticing; the eigenvalues of a
 * discretised infinitesimal generator cannot, because every root of D in a disc of radius
 * ~ nodes / tau_max is approximated by an eigenvalue (Breda, Maset, Vermiglio). The linearised
 * mean field x'' = x' - a (x - int rho(tau) x(t - tau) dtau), as a first-order system for
 * (x, v), acts on histories on [-T, 0]; its generator is d/dtheta inside, and at theta = 0 the
 * right-hand side of the DDE. Collocation at M + 1 Chebyshev points gives a 2(M+1) matrix whose
 * eigenvalues (LAPACK dgeev) are refined by Newton on the exact D. The distributed delay is a
 * Gauss-Legendre rule over the density's support cut at quantiles (tail, 1 - tail) for the
 * Gaussian (smooth inside its truncation), and for every other law a rule of one node per cell
 * at the cell's centroid with the cell's mass (ds__delay_cell: exact for linear functions, and
 * indifferent to jumps, kinks and integrable singularities of the density, which a polynomial
 * rule is not); weights renormalised to 1 so that lambda = 0 stays an exact eigenvalue
 * (translation invariance). The whole computation is repeated with more nodes; the refined roots
 * must agree.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "analysis.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DS_PI 3.14159265358979323846

ds_stability_params ds_stability_params_default(void) {
    ds_stability_params p = {
        .a = 1.0, .delay = ds_delay_dist_default(), .shift = 0.0, .nodes = 0, .tail = 1e-13};
    return p;
}

/* Builds the collocation matrix (n = 2(M+1), row-major) for history length T. */
static ds_status build_generator(double a, size_t M, double T, size_t nq, const double *tq,
                                 const double *wq, double *A) {
    size_t n = 2 * (M + 1);
    memset(A, 0, n * n * sizeof *A);
    double *x = malloc((M + 1) * sizeof *x), *bw = malloc((M + 1) * sizeof *bw);
    double *row = calloc(M + 1, sizeof *row);
    ds_status st = DS_OK;
    if (!x || !bw || !row) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    for (size_t j = 0; j <= M; j++) {
        x[j] = M ? cos(DS_PI * (double)j / (double)M) : 1.0;
        bw[j] = (j % 2 ? -1.0 : 1.0) * ((j == 0 || j == M) ? 0.5 : 1.0);
    }
    /* Rows 1..M: the Chebyshev differentiation matrix, scaled from [-1, 1] to [-T, 0]. */
    for (size_t i = 1; i <= M; i++) {
        double diag = 0.0;
        for (size_t j = 0; j <= M; j++) {
            if (j == i)
                continue;
            double ci = (i == M) ? 2.0 : 1.0, cj = (j == 0 || j == M) ? 2.0 : 1.0;
            double sgn = ((i + j) % 2) ? -1.0 : 1.0;
            double dij = (ci / cj) * sgn / (x[i] - x[j]) * (2.0 / T);
            diag -= dij; /* rows of a differentiation matrix sum to 0 */
            for (size_t c = 0; c < 2; c++)
                A[(2 * i + c) * n + 2 * j + c] = dij;
        }
        for (size_t c = 0; c < 2; c++)
            A[(2 * i + c) * n + 2 * i + c] = diag;
    }
    /* Row 0: x' = v, v' = -a x + v + a int rho(tau) x(-tau), x(-tau) by barycentric
     * interpolation of the nodal values. */
    for (size_t q = 0; q < nq; q++) {
        double xs = M ? 1.0 - 2.0 * tq[q] / T : 1.0, den = 0.0;
        size_t hit = M + 1;
        for (size_t j = 0; j <= M; j++) {
            if (xs == x[j]) {
                hit = j;
                break;
            }
            den += bw[j] / (xs - x[j]);
        }
        for (size_t j = 0; j <= M; j++) {
            double lj = hit <= M ? (j == hit ? 1.0 : 0.0) : bw[j] / (xs - x[j]) / den;
            row[j] += wq[q] * lj;
        }
    }
    A[0 * n + 1] = 1.0;
    A[1 * n + 0] = -a;
    A[1 * n + 1] = 1.0;
    for (size_t j = 0; j <= M; j++)
        A[1 * n + 2 * j] += a * row[j];
cleanup:
    free(x);
    free(bw);
    free(row);
    return st;
}

/* One computation: its parameters, the empirical law's bins (NULL for every other law) and the
 * caller's cancel callback; stopped once it returned nonzero. */
typedef struct {
    const ds_stability_params *p;
    const ds__lt_bins *bins;
    ds_cancel_fn cancel;
    void *cancel_ctx;
    int stopped;
    double re_min; /* the transform exists for Re lambda >= re_min (ds__laplace_re_min) */
} stab_ctx;

static int cancelled(stab_ctx *c) {
    if (!c->stopped && c->cancel && c->cancel(c->cancel_ctx))
        c->stopped = 1;
    return c->stopped;
}

/* D and D' of the law shifted by p->shift (the operations of ds_char_eq_eval at shift 0 and of
 * ds__plane_laplace otherwise, on the law checked once by ds_stability_check). */
static ds_status char_eq(const stab_ctx *c, double _Complex z, double _Complex *D,
                         double _Complex *dD) {
    const ds_stability_params *p = c->p;
    double _Complex l, dl;
    ds_status st = ds__laplace_binned(&p->delay, c->bins, z, &l, &dl);
    if (st != DS_OK)
        return st;
    if (p->shift != 0.0) {
        double _Complex e = cexp(-z * p->shift);
        dl = e * (dl - p->shift * l);
        l = e * l;
    }
    if (D)
        *D = p->a * (1.0 - l) - z + z * z;
    if (dD)
        *dD = -p->a * dl - 1.0 + 2.0 * z;
    return DS_OK;
}

static int newton_root(const stab_ctx *p, double _Complex *lam, double *res) {
    double _Complex z = *lam;
    for (int it = 0; it < 40; it++) {
        double _Complex D, dD;
        if (char_eq(p, z, &D, &dD) != DS_OK || dD == 0.0)
            return -1;
        double _Complex step = D / dD;
        z -= step;
        if (!isfinite(creal(z)) || !isfinite(cimag(z)))
            return -1;
        if (creal(z) < p->re_min) /* kept where D exists (docs/analysis.md, the log-normal) */
            z = p->re_min + I * cimag(z);
        if (cabs(step) <= 1e-14 * (1.0 + cabs(z))) {
            char_eq(p, z, &D, NULL);
            *lam = z;
            *res = cabs(D);
            return 0;
        }
    }
    return -1;
}

static int by_real_desc(const void *pa, const void *pb) {
    const double _Complex *x = pa, *y = pb;
    if (creal(*x) != creal(*y))
        return creal(*x) > creal(*y) ? -1 : 1;
    return cimag(*x) > cimag(*y) ? -1 : (cimag(*x) < cimag(*y) ? 1 : 0);
}

/* How far left of re_min an eigenvalue may lie and still start Newton, relative to 1 + |z|: far
 * above the eigenvalues' error where the rounds agree (1e-7). */
#define EDGE_WIDTH 1e-3

/* Eigenvalues at M nodes, refined; writes up to cap roots with Im >= 0 (deduplicated). */
static ds_status roots_at(stab_ctx *c, size_t M, double T, size_t nq, const double *tq,
                          const double *wq, double _Complex *out, size_t cap, size_t *count) {
    size_t n = 2 * (M + 1);
    double *A = malloc(n * n * sizeof *A), *wr = malloc(n * sizeof *wr),
           *wi = malloc(n * sizeof *wi);
    double _Complex *ev = malloc(n * sizeof *ev);
    ds_status st = DS_OK;
    *count = 0;
    if (!A || !wr || !wi || !ev) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    st = build_generator(c->p->a, M, T, nq, tq, wq, A);
    if (st != DS_OK)
        goto cleanup;
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)n, A, (lapack_int)n, wr, wi, NULL, 1,
                      NULL, 1) != 0) {
        st = DS_ERR_EXTERNAL;
        goto cleanup;
    }
    size_t ne = 0;
    for (size_t k = 0; k < n; k++)
        if (wi[k] >= 0.0)
            ev[ne++] = wr[k] + I * wi[k];
    qsort(ev, ne, sizeof *ev, by_real_desc);
    for (size_t k = 0; k < ne && *count < cap; k++) {
        double _Complex z = ev[k];
        double res;
        if (cancelled(c)) {
            st = DS_ERR_STATE;
            goto cleanup;
        }
        /* Where D exists only for Re >= re_min, an eigenvalue just left of it starts Newton on
         * the line (a root on or near it, lambda = 0 among them); one further left has no root
         * of D to approximate. */
        if (creal(z) < c->re_min) {
            if (creal(z) < c->re_min - EDGE_WIDTH * (1.0 + cabs(z)))
                continue;
            z = c->re_min + I * cimag(z);
        }
        if (newton_root(c, &z, &res))
            continue;
        if (cimag(z) < 0.0)
            z = conj(z);
        if (fabs(cimag(z)) < 1e-12 * (1.0 + cabs(z)))
            z = creal(z);
        int dup = 0;
        for (size_t j = 0; j < *count && !dup; j++)
            dup = cabs(out[j] - z) <= 1e-8 * (1.0 + cabs(z));
        if (!dup)
            out[(*count)++] = z;
    }
    qsort(out, *count, sizeof *out, by_real_desc);
cleanup:
    free(A);
    free(wr);
    free(wi);
    free(ev);
    return st;
}

/* ---------------------------------------------------------------- the domain
 *
 * The cost is that of dgeev on the 2(M+1) matrix, ~ M^3, and M grows with R T (the disc that
 * holds the unstable roots times the history length): the node count is the one quantity that
 * must be bounded, and it is checked in doubles before anything is converted or allocated. */

static double root_bound(double a) {
    return 0.5 * (1.0 + sqrt(1.0 + 8.0 * fabs(a)));
}

/* The history length: the delays' support, at least DS_STABILITY_MIN_HISTORY unless every delay
 * is 0 (then the equation is an ODE and M = 0). */
static double history_length(double hi) {
    return hi > 0.0 ? fmax(hi, DS_STABILITY_MIN_HISTORY) : 0.0;
}

/* Nodes of the first, coarse discretisation (a double, so that nothing overflows). */
static double first_nodes(const ds_stability_params *p, double T) {
    if (T == 0.0)
        return 0.0;
    return p->nodes ? (double)p->nodes : 24.0 + ceil(1.5 * root_bound(p->a) * T);
}

/* The finer discretisation compared with M nodes: 1.5 M + 8. */
static size_t finer(size_t M) {
    return M == 0 ? 0 : M + M / 2 + 8;
}

static ds_status check_fail(ds_param_id *field, char *msg, size_t len, ds_param_id id,
                            const char *fmt, double v) {
    if (field)
        *field = id;
    if (msg && len)
        snprintf(msg, len, fmt, v);
    return DS_ERR_INVALID;
}

ds_status ds_stability_check(const ds_stability_params *p, ds_param_id *field, char *msg,
                             size_t msg_len) {
    if (field)
        *field = DS_PARAM_NONE;
    if (msg && msg_len)
        msg[0] = '\0';
    if (!p)
        return check_fail(field, msg, msg_len, DS_PARAM_NONE, "no parameters%.0f", 0.0);
    if (!isfinite(p->a) || p->a < 0.0)
        return check_fail(field, msg, msg_len, DS_PARAM_A,
                          "the coupling must be finite and >= 0, got %g", p->a);
    if (p->delay.kind == DS_DELAY_MATRIX)
        return check_fail(field, msg, msg_len, DS_PARAM_DELAY_KIND,
                          "a delay matrix has no characteristic equation%.0f", 0.0);
    if (ds__plane_location(&p->delay) && ds_delay_dist_check(&p->delay) != DS_OK)
        return check_fail(field, msg, msg_len, DS_PARAM_MU,
                          "mu = %g does not give a valid delay distribution with this sigma and "
                          "truncation",
                          p->delay.mu);
    if (ds_delay_dist_check_field(&p->delay, field, msg, msg_len) != DS_OK)
        return DS_ERR_INVALID;
    if (!isfinite(p->shift) || ds__plane_lower_end(&p->delay) + p->shift < 0.0)
        return check_fail(field, msg, msg_len, DS_PARAM_MU,
                          "the delay law moved to mean %g would draw negative delays (docs/"
                          "analysis.md, \"Other delay laws\")",
                          ds_delay_dist_mean(&p->delay) + p->shift);
    if (p->nodes < 0 || !(p->tail > 0.0 && p->tail < 0.01))
        return check_fail(field, msg, msg_len, DS_PARAM_NONE,
                          "nodes must be >= 0 and tail in (0, 0.01), got tail %g", p->tail);
    double lo, hi;
    ds__support(&p->delay, p->tail, &lo, &hi);
    hi += p->shift;
    double T = history_length(hi), M0 = first_nodes(p, T);
    if (M0 + floor(M0 / 2.0) + 8.0 <= DS_STABILITY_MAX_NODES)
        return DS_OK;
    if (p->nodes)
        return check_fail(field, msg, msg_len, DS_PARAM_NONE,
                          "nodes = %g: the finer discretisation would exceed "
                          "DS_STABILITY_MAX_NODES",
                          M0);
    /* Too many nodes for the product R T: blamed on the larger factor, and within T on the
     * larger of the location and the spread above it (the law's mean and its upper tail for a
     * law without a location parameter). */
    double R = root_bound(p->a), v;
    ds_param_id id;
    if (ds__plane_location(&p->delay)) {
        double spread = hi - p->delay.mu;
        id = R >= T ? DS_PARAM_A : spread > p->delay.mu ? DS_PARAM_SIGMA : DS_PARAM_MU;
        v = id == DS_PARAM_A ? p->a : id == DS_PARAM_SIGMA ? p->delay.sigma : p->delay.mu;
    } else {
        double mean = ds_delay_dist_mean(&p->delay) + p->shift;
        id = R >= T ? DS_PARAM_A : hi - mean > mean ? DS_PARAM_DELAY_LAW : DS_PARAM_MU;
        v = id == DS_PARAM_A ? p->a : id == DS_PARAM_MU ? mean : hi;
    }
    char fmt[200];
    snprintf(fmt, sizeof fmt,
             "%%g is out of range: root bound %.3g times history length %.3g needs %.3g nodes, "
             "more than the %d allowed (docs/analysis.md)",
             R, T, M0 + floor(M0 / 2.0) + 8.0, DS_STABILITY_MAX_NODES);
    return check_fail(field, msg, msg_len, id, fmt, v);
}

/* Cells of the centroid rule per Gauss-Legendre node the Gaussian would get: a rule exact for
 * linear functions on cells of width h errs by ~ (|lambda| h)^2 / 24 on exp(-lambda tau), 1e-3
 * at the largest |lambda| T / cells the node counts allow. */
#define CELLS_PER_NODE 4

/* The delay integral of d (shifted by shift; [lo, hi] its shifted support), renormalised to 1:
 * for the Gaussian an n-point Gauss-Legendre rule with the density's weights; for every other
 * law one node per cell of n CELLS_PER_NODE equal cells, at the cell's centroid with its mass
 * (cells without mass dropped). *used: the nodes written. */
static ds_status delay_rule(const ds_delay_dist *d, double shift, double lo, double hi, size_t nq,
                            double *tq, double *wq, size_t *used) {
    *used = 1;
    if (lo == hi) {
        tq[0] = d->mu + shift;
        wq[0] = 1.0;
        return DS_OK;
    }
    double sum = 0.0;
    if (ds__plane_location(d)) {
        ds__gauss_legendre(nq, lo, hi, tq, wq);
        for (size_t q = 0; q < nq; q++) {
            wq[q] *= ds_delay_dist_pdf(d, tq[q]);
            sum += wq[q];
        }
        *used = nq;
    } else {
        size_t nc = nq * CELLS_PER_NODE, k = 0;
        double h = (hi - lo) / (double)nc, l0 = lo - shift;
        for (size_t c = 0; c < nc; c++) {
            double mass, m1;
            double e = c + 1 == nc ? hi - shift : l0 + (double)(c + 1) * h;
            ds__delay_cell(d, l0 + (double)c * h, e, &mass, &m1);
            if (!(mass > 0.0))
                continue;
            tq[k] = m1 / mass + shift;
            wq[k++] = mass;
            sum += mass;
        }
        *used = k;
    }
    if (!(sum > 0.0 && isfinite(sum)))
        return DS_ERR_INVALID;
    for (size_t q = 0; q < *used; q++)
        wq[q] /= sum;
    return DS_OK;
}

/* The result from the finer resolution's c2 refined roots r2: the root nearest 0 removed
 * (lambda = 0 solves D exactly), conjugates expanded, the unstable ones counted. */
static ds_status collect(const stab_ctx *c, const double _Complex *r2, size_t c2,
                         ds_stability_result *out) {
    size_t iz = 0;
    for (size_t i = 1; i < c2; i++)
        if (cabs(r2[i]) < cabs(r2[iz]))
            iz = i;
    out->trivial = c2 ? r2[iz] : 0.0;
    for (size_t i = 0; i < c2 && out->count < DS_STABILITY_MAX_ROOTS; i++) {
        if (i == iz)
            continue;
        double _Complex z = r2[i];
        double _Complex D;
        char_eq(c, z, &D, NULL);
        out->root[out->count] = z;
        out->residual[out->count++] = cabs(D);
        if (cimag(z) != 0.0 && out->count < DS_STABILITY_MAX_ROOTS) {
            out->root[out->count] = conj(z);
            out->residual[out->count++] = cabs(D);
        }
    }
    for (size_t i = 0; i < c2; i++)
        if (i != iz && creal(r2[i]) > 1e-10)
            out->unstable += cimag(r2[i]) != 0.0 ? 2 : 1;
    /* D always has nontrivial roots (a = 0: lambda = 1; a > 0: infinitely many); none refined
     * means the discretisation failed, not that the state is stable, unless D exists only for
     * Re >= re_min > -inf, where all of them may lie to the left (none is then reported). */
    return out->count == 0 && isinf(c->re_min) ? DS_ERR_NOT_FOUND : DS_OK;
}

/* Agreement: every refined root in the disc |lambda| <= R with Re >= -1 found at one resolution
 * is found at the other. */
static int agree(const double _Complex *r1, size_t c1, const double _Complex *r2, size_t c2,
                 double R) {
    for (int pass = 0; pass < 2; pass++) {
        const double _Complex *x = pass ? r2 : r1, *y = pass ? r1 : r2;
        size_t cx = pass ? c2 : c1, cy = pass ? c1 : c2;
        for (size_t i = 0; i < cx; i++) {
            if (cabs(x[i]) > R || creal(x[i]) < -1.0)
                continue;
            int f = 0;
            for (size_t j = 0; j < cy && !f; j++)
                f = cabs(x[i] - y[j]) <= 1e-7 * (1.0 + cabs(x[i]));
            if (!f)
                return 0;
        }
    }
    return 1;
}

/* The rounds of ds_stability_compute_cb on c's law, [lo, hi] its shifted support. */
static ds_status rounds(stab_ctx *c, double lo, double hi, double *tq, double *wq,
                        ds_stability_result *out) {
    const ds_stability_params *p = c->p;
    double T = history_length(hi), R = out->bound;
    int point = lo == hi;
    size_t M = (size_t)first_nodes(p, T); /* <= DS_STABILITY_MAX_NODES: checked */
    double _Complex r1[DS_STABILITY_MAX_ROOTS * 2], r2[DS_STABILITY_MAX_ROOTS * 2];
    size_t c1 = 0, c2 = 0;
    int agreed = 0;
    /* Up to four rounds, each comparing M with 1.5 M + 8 nodes, as long as the finer one stays
     * within DS_STABILITY_MAX_NODES (the first always does: ds_stability_check). */
    for (int round = 0; round < 4 && !agreed && finer(M) <= DS_STABILITY_MAX_NODES; round++) {
        size_t Mb = finer(M);
        /* The quadrature must integrate rho times a degree-Mb polynomial: Mb/2 + 32 nodes. */
        size_t nrule, nq = point ? 1 : Mb / 2 + 48;
        ds_status st = delay_rule(&p->delay, p->shift, lo, hi, nq, tq, wq, &nrule);
        if (st == DS_OK)
            st = roots_at(c, M, T, nrule, tq, wq, r1, DS_STABILITY_MAX_ROOTS * 2, &c1);
        if (st == DS_OK)
            st = roots_at(c, Mb, T, nrule, tq, wq, r2, DS_STABILITY_MAX_ROOTS * 2, &c2);
        if (st != DS_OK)
            return st;
        agreed = agree(r1, c1, r2, c2, R);
        out->nodes = (int)Mb;
        M = Mb + Mb / 2;
    }
    return agreed ? collect(c, r2, c2, out) : DS_ERR_NOT_FOUND;
}

ds_status ds_stability_compute_cb(const ds_stability_params *p, ds_cancel_fn cancel, void *ctx,
                                  ds_stability_result *out, ds_stop_reason *reason) {
    if (!out || (cancel && !reason) || ds_stability_check(p, NULL, NULL, 0) != DS_OK)
        return DS_ERR_INVALID;
    memset(out, 0, sizeof *out);
    if (reason)
        *reason = DS_STOP_FINISHED;
    double lo, hi;
    ds__support(&p->delay, p->tail, &lo, &hi);
    lo += p->shift;
    hi += p->shift;
    /* For Re lambda >= 0, |L| <= 1, so |lambda^2 - lambda| <= 2|a| bounds every unstable root. */
    out->bound = root_bound(p->a);
    /* Every rule has at most DS_STABILITY_MAX_NODES / 2 + 48 nodes (nq, Mb bounded). */
    size_t qmax = lo == hi ? 1 : (DS_STABILITY_MAX_NODES / 2 + 48) * CELLS_PER_NODE;
    double *tq = malloc(qmax * sizeof *tq), *wq = malloc(qmax * sizeof *wq);
    stab_ctx c = {p, NULL, cancel, ctx, 0, ds__laplace_re_min(&p->delay)};
    ds__lt_bins *bins = NULL;
    ds_status st = tq && wq ? ds__lt_bins_create(&p->delay, &bins) : DS_ERR_NOMEM;
    c.bins = bins;
    out->re_min = c.re_min;
    if (st == DS_OK && !cancelled(&c))
        st = rounds(&c, lo, hi, tq, wq, out);
    if (c.stopped) { /* nothing partial: the result is cleared */
        memset(out, 0, sizeof *out);
        *reason = DS_STOP_INTERRUPTED;
        st = DS_OK;
    }
    ds__lt_bins_free(bins);
    free(tq);
    free(wq);
    return st;
}

ds_status ds_stability_compute(const ds_stability_params *p, ds_stability_result *out) {
    return ds_stability_compute_cb(p, NULL, NULL, out, NULL);
}

/* ---------------------------------------------------------------- argument principle */

/* The change of arg D along the segment from z0 to z1, in steps that keep each change below
 * 0.3 rad and each change of |D| below a factor e^0.3 (halved until they do: with the argument
 * alone, a zero passing the contour between two samples can turn it by nearly 2 pi, read as a
 * small turn). DS_ERR_NOT_FOUND when |D| vanishes on the segment or the
 * step has to shrink below 1e-12 of the segment: a zero on or next to the contour;
 * DS_ERR_TOO_BIG after DS_COUNT_ZEROS_MAX_EVALS evaluations of D. */
static ds_status winding_segment(const ds_delay_dist *d, double a, double _Complex z0,
                                 double _Complex z1, double *turn) {
    double t = 0.0, h = 1e-3, total = 0.0;
    double _Complex Dp, Dn;
    ds_status st = ds_char_eq_eval(d, DS_LAPLACE_EXACT, a, z0, &Dp, NULL);
    for (long evals = 0; st == DS_OK && t < 1.0; evals++) {
        if (evals >= DS_COUNT_ZEROS_MAX_EVALS) {
            st = DS_ERR_TOO_BIG;
            break;
        }
        double tn = fmin(1.0, t + h);
        st = ds_char_eq_eval(d, DS_LAPLACE_EXACT, a, z0 + tn * (z1 - z0), &Dn, NULL);
        if (st != DS_OK)
            break;
        if (Dn == 0.0 || Dp == 0.0 || !isfinite(cabs(Dn))) {
            st = DS_ERR_NOT_FOUND;
            break;
        }
        double da = carg(Dn / Dp);
        if (fabs(da) > 0.3 || fabs(log(cabs(Dn) / cabs(Dp))) > 0.3) {
            h *= 0.5;
            if (h < 1e-12)
                st = DS_ERR_NOT_FOUND;
            continue;
        }
        total += da;
        Dp = Dn;
        t = tn;
        h = fmin(1.5 * h, 0.05);
    }
    *turn = total;
    return st;
}

ds_status ds_char_eq_count_zeros(const ds_delay_dist *d, double a, double re_min, double re_max,
                                 double im_max, int *count) {
    ds_status st = DS_OK;
    double total = 0.0;
    if (count)
        *count = 0;
    if (!d || !count || !isfinite(a) || !isfinite(re_min) || !isfinite(re_max) ||
        !isfinite(im_max) || !(re_min < re_max) || !(im_max > 0.0) || d->kind == DS_DELAY_MATRIX ||
        ds_delay_dist_check(d) != DS_OK) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    const double _Complex c[5] = {re_min - I * im_max, re_max - I * im_max, re_max + I * im_max,
                                  re_min + I * im_max, re_min - I * im_max};
    for (int s = 0; s < 4 && st == DS_OK; s++) {
        double turn = 0.0;
        st = winding_segment(d, a, c[s], c[s + 1], &turn);
        total += turn;
    }
    /* Each sample turns by at most 0.3 rad, so |total| < 0.3 * 4 DS_COUNT_ZEROS_MAX_EVALS: the
     * conversion is defined. */
    if (st == DS_OK)
        *count = (int)lround(total / (2.0 * DS_PI));
cleanup:
    return st;
}
