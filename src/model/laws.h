/*
 * laws.h - the delay laws (fixed, truncated Gaussian, uniform, gamma, log-normal, exponential,
 * mixture, empirical): one table of functions per kind, and the special functions and helpers
 * that the analysis layer (Laplace transforms, quadrature cells) shares. Hidden like everything in
 * internal.h. docs/model.md, "Delay laws", defines every law.
 *
 * The public functions of distribution.c dispatch to these tables (law_registry.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_LAWS_H
#define DS_LAWS_H

#include "internal.h"

/* One law's functions. Every function assumes d passed its check. */
typedef struct {
    double (*pdf)(const ds_delay_dist *d, double tau);
    double (*cdf)(const ds_delay_dist *d, double tau);
    double (*quantile)(const ds_delay_dist *d, double u); /* u in (0, 1) */
    double (*mean)(const ds_delay_dist *d);
    double (*variance)(const ds_delay_dist *d);
    /* DS_OK, or DS_ERR_INVALID with *field (never NULL) and a reason in msg (if msg and len)
     * that starts with the parameter's key ("shape: ..."). */
    ds_status (*check)(const ds_delay_dist *d, ds_param_id *field, char *msg, size_t len);
    /* Mass and first moment int_c^e tau rho(tau) dtau over [c, e) (closed forms). */
    void (*cell)(const ds_delay_dist *d, double c, double e, double *mass, double *m1);
    /* ds__delay_upper_bound's value. */
    double (*upper_bound)(const ds_delay_dist *d, double draws);
    /* Optional: x[k] = the draw at u = x[k] (draw's where set, else quantile's) for k < n, bit
     * for bit, faster than one call each (ds__delay_row's rows of draws); NULL: quantile is
     * called per element (a law with a draw has a quantile_run). */
    void (*quantile_run)(const ds_delay_dist *d, double *x, size_t n);
    /* Optional: the delay draw at u (the sampler's, which quantile_run's rows match bit for
     * bit) where it is not the exact quantile (gamma: its interpolated table; mixture: by
     * composition); NULL: quantile. */
    double (*draw)(const ds_delay_dist *d, double u);
    /* Optional: the largest draw for u <= 1 - 2^-53 where draw is not monotone in u (mixture: at
     * each component's end); NULL: draw's (or quantile's) at 1 - 2^-53 (ds__delay_draw_max). */
    double (*draw_max)(const ds_delay_dist *d);
} ds__law;

/* The table of a kind (law_registry.c); NULL for DS_DELAY_MATRIX and unknown kinds. */
const ds__law *ds__law_of(ds_delay_kind kind);

/* The laws' tables (law_gauss.c, law_simple.c, law_gamma.c, law_mixture.c, law_empirical.c). */
extern const ds__law ds__law_fixed, ds__law_trunc_gauss, ds__law_uniform, ds__law_gamma,
    ds__law_lognormal, ds__law_exponential, ds__law_mixture, ds__law_empirical;

/* What the laws share (law_common.c). Records the failing parameter and formats the reason;
 * returns DS_ERR_INVALID. */
ds_status ds__law_fail(ds_param_id *field, char *msg, size_t len, ds_param_id id, const char *fmt,
                       ...) __attribute__((format(printf, 5, 6)));
/* The shared tail of every check: law's mean and variance of d finite, else blamed on key. */
ds_status ds__law_check_moments(const ds__law *law, const ds_delay_dist *d, ds_param_id *field,
                                char *msg, size_t len, const char *key);

/* law's quantile of d that `draws` independent draws all stay below with probability about
 * 0.999 (NaN where that probability rounds to 1). */
double ds__law_tail_bound(const ds__law *law, const ds_delay_dist *d, double draws);

/* ---------------------------------------------------------------- regularised incomplete gamma */

/* x^a e^-x / Gamma(a + 1) for a > 0, x >= 0, with full relative precision for large a (the
 * exponent is formed as -a (t - log(1 + t)) - stirlerr(a), t = (x - a) / a). */
double ds__gamma_dfactor(double a, double x);
/* P(a, x) and Q(a, x) = 1 - P for a > 0, x >= 0: the series of P below x = a + 1, the continued
 * fraction of Q above (modified Lentz), the other as the complement; the one computed directly
 * has relative precision of a few ulps times the conditioning of the prefactor. */
void ds__gamma_pq(double a, double x, double *p, double *q);

/* ---------------------------------------------------------------- mixture and empirical */

/* Component k (1 or 2) of a mixture as a truncated Gaussian on [lower, upper] (sigma = 0: the
 * point mass at its location). */
ds_delay_dist ds__mix_component(const ds_delay_dist *d, int k);

/* The truncated Gaussian's quantile is clamp(mu + sigma sgn Phi^-1(a + u b), lower, upper) with
 * Phi^-1 AS 241 (ppnd.h); its part that depends on the law only (law_gauss.c; sigma > 0):
 * g = {a, b, sgn}. */
void ds__gauss_prep(const ds_delay_dist *d, double g[3]);

/*
 * The mixture's draws, by composition with the pair's one uniform u (law_mixture.c): u < w draws
 * component 1 at u' = u / w, u >= w component 2 at u' = (u - w) / (1 - w), each the truncated
 * Gaussian's quantile at u' (ds__mix_u: the divisions as products with the reciprocals 1 / w and
 * 1 / (1 - w), rounded once per law, 2.5 u relative in u' instead of 0.5 u and one division
 * less a draw; u' clamped to the uniforms' own range [2^-54, 1 - 2^-53], so the rounding near
 * u = w, and u = w itself, stay in the quantile's domain; w = 0 or 1 draws the one component at
 * u itself, the other's reciprocal, stored as 0, never used). ds__mix_rows holds what a row needs:
 * per component the ds__gauss_prep values (a point mass: a = 1/2, b = 0, sgn = 1, so its
 * normal value is 0 and the draw mu + 0 = mu, as its quantile), mu and sigma.
 */
typedef struct {
    double w, rw, rom;         /* w, 1 / w and 1 / (1 - w) */
    double a[2], b[2], sgn[2]; /* component 1 first */
    double mu[2], sigma[2];
    double lower, upper; /* the truncation, both components' */
} ds__mix_rows;

/* u' of the composition at u, and the component (0: the first, 1: the second) in *k. */
static inline double ds__mix_u(double u, double w, double rw, double rom, int *k) {
    int second = !(u < w);
    double v = (u - (second ? w : 0.0)) * (second ? rom : rw);
    v = v < 0x1p-54 ? 0x1p-54 : v;
    *k = second;
    return v > 0x1.fffffffffffffp-1 ? 0x1.fffffffffffffp-1 : v;
}

/* x[k] = the mixture's draw at u = x[k] for k < n, bit for bit the one-at-a-time draw (the
 * component's quantile at ds__mix_u), vectorised (ppnd_row.c). */
void ds__mix_row(double *x, size_t n, const ds__mix_rows *m);

/*
 * The empirical law's knots: the distinct sample values v_0 < ... < v_K with cdf F(v_g) = R_g /
 * (M - 1), where R_g is the rank of the group of tied samples at v_g: 0 for the smallest value,
 * M - 1 for the largest, the mean of the group's first and last index otherwise (a value seen
 * once has its own index). F is linear between knots, so the piece [v_g, v_{g+1}] carries mass
 * (R_{g+1} - R_g) / (M - 1), uniformly; tied samples form no zero-width piece, their mass goes
 * half to each neighbouring piece. Iterate with k = 0, then while (ds__emp_next(d, &k, &v, &r)).
 */
int ds__emp_next(const ds_delay_dist *d, size_t *k, double *v, double *rank);

/* ---------------------------------------------------------------- interpolated quantiles */

/* The quantile tables of law_qtab.c (its header comment: the pieces, the check, the cache).
 * QT_DEG: the polynomials' degree; QT_BINADES: the binades of s = min(u, 1 - u) in the table,
 * s in [2^-(QT_BINADES + 1), 1/2] (every draw: u in [2^-54, 1 - 2^-53]); QT_KEYS: the most
 * parameters of a cache key; QT_TOL: the relative error bound of a table's value against the
 * exact quantile that tests/test_draws.c checks. */
#define QT_DEG 7
#define QT_BINADES 53
#define QT_KEYS 8
#define QT_TOL 1e-13

typedef struct ds__qtab ds__qtab;
/* The exact quantile at u = s (upper = 0) or u = 1 - s (upper = 1), s in (0, 1/2]. */
typedef double (*ds__qtab_fn)(const ds_delay_dist *d, double s, int upper);
/* The table of fn for d, found in the cache by (d->kind, key[0 .. nkey - 1]) or built; NULL: no
 * table (its build did not meet the bound, or no memory): the law's draws are fn itself. A
 * non-NULL table is held until ds__qtab_release. */
const ds__qtab *ds__qtab_acquire(ds__qtab_fn fn, const ds_delay_dist *d, const double *key,
                                 int nkey);
void ds__qtab_release(const ds__qtab *t);
/* The law's exact quantile at u (a + b Q included). */
typedef double (*ds__qtab_exact)(const ds_delay_dist *d, double u);
/* a + b Q(u) with Q the table's value at u for u in (0, 1); exact(d, u) where s = min(u, 1 - u)
 * lies below the table (u < 2^-54: no draw). */
double ds__qtab_draw(const ds__qtab *t, double u, double a, double b, ds__qtab_exact exact,
                     const ds_delay_dist *d);
/* x[k] = ds__qtab_draw(t, x[k], a, b, exact, d) for k < n, bit for bit, vectorised. */
void ds__qtab_row(const ds__qtab *t, double *x, size_t n, double a, double b, ds__qtab_exact exact,
                  const ds_delay_dist *d);
/* The number of pieces of the cached table of (kind, key); 0 if none is cached (tests). */
size_t ds__qtab_cached_pieces(int kind, const double *key, int nkey);

#endif /* DS_LAWS_H */
