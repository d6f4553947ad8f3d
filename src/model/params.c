/*
 * params.c - the model's parameters: their defaults (ds_params_default,
 * ds_classify_params_default), the names of their ids, and their checks (ds_params_check*), each
 * failure naming the field: the scalars, the forces, the delays, every coupling's own check
 * (coupling.h), the start, the history ring's length and the stencils' mode.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "coupling.h"

#include <math.h>
#include <stdio.h>
#include <stdint.h>

ds_params ds_params_default(void) {
    ds_params p = {
        .n = 50,
        .a = 2.0,
        .delay = ds_delay_dist_default(),
        .delay_matrix = NULL,
        .allow_asymmetric = 0,
        .asymmetric_draws = 0,
        .alpha = 1.0,
        .beta = 1.0,
        .repulsion = 0.0,
        .repulsion_length = 0.5,
        .repulsion_delayed = 0,
        .graph = DS_GRAPH_ALL,
        .graph_p = 0.1,
        .graph_k = 4,
        .graph_beta = 0.1,
        .graph_matrix = NULL,
        .graph_seed = 1,
        .normalize = DS_NORMALIZE_N,
        .dt = 0.01,
        .seed = 1,
        .delay_seed = 1,
        .box = 1.0,
        .initial_velocity = DS_VELOCITY_REST,
        .initial = NULL,
        .history = DS_HISTORY_CONSTANT,
        .history_fn = NULL,
        .history_ctx = NULL,
        .window_t1 = -1.0,
        .window_t2 = -1.0,
        .threads = 1,
        .max_memory = 0,
        .switch_rate = 0.0,
        .modulation_eps = 0.0,
        .modulation_omega = 0.0,
        .noise = 0.0,
        .noise_kind = DS_NOISE_VELOCITY,
        .noise_seed = 1,
        .signal_speed = INFINITY,
        .signal_explicit = 0,
        .signal_range = 10.0,
    };
    return p;
}

ds_classify_params ds_classify_params_default(void) {
    ds_classify_params c = {.ring_fraction = 0.5, .speed_tol = 0.05, .alignment = 0.9};
    return c;
}

/* The names of ds_param_id, the prefixes of ds_params_check's messages: the dashed NAME of each
 * id's row of DS_PARAM_REGISTRY. */
#define NAME_ROW(tag, id, name, ...) DS__PARAM_ID_##tag([DS_PARAM_##id] = DS__PARAM_DASHED name, )
static const char *const param_names[DS_PARAM_COUNT] = {DS_PARAM_REGISTRY(NAME_ROW)};
#undef NAME_ROW

const char *ds_param_name(ds_param_id id) {
    return id >= 0 && id < DS_PARAM_COUNT ? param_names[id] : "parameters";
}

/* Records the failing field and its reason (fmt has one double conversion). */
static ds_status fail(ds_param_id *field, char *msg, size_t len, ds_param_id id, const char *fmt,
                      double v) {
    *field = id;
    if (msg && len)
        snprintf(msg, len, fmt, v);
    return DS_ERR_INVALID;
}

/* fail with a reason that has no number in it. */
static ds_status fail_text(ds_param_id *field, char *msg, size_t len, ds_param_id id,
                           const char *text) {
    *field = id;
    return ds__say(msg, len, DS_ERR_INVALID, "%s", text);
}

/* A check's start: its field (dummy where the caller wants none) cleared, its message empty. */
static ds_param_id *check_begin(ds_param_id *field, ds_param_id *dummy, char *msg, size_t len) {
    if (!field)
        field = dummy;
    *field = DS_PARAM_NONE;
    if (msg && len)
        msg[0] = '\0';
    return field;
}

ds_status ds_classify_params_check(const ds_classify_params *cp, ds_param_id *field, char *msg,
                                   size_t len) {
    ds_param_id dummy;
    field = check_begin(field, &dummy, msg, len);
    if (!cp)
        return fail_text(field, msg, len, DS_PARAM_NONE, "no thresholds given");
    if (!isfinite(cp->ring_fraction) || cp->ring_fraction <= 0.0)
        return fail(field, msg, len, DS_PARAM_RING_FRACTION, "must be finite and > 0, got %g",
                    cp->ring_fraction);
    if (!isfinite(cp->speed_tol) || cp->speed_tol < 0.0)
        return fail(field, msg, len, DS_PARAM_SPEED_TOL, "must be finite and >= 0, got %g",
                    cp->speed_tol);
    if (!(cp->alignment >= 0.0 && cp->alignment <= 1.0))
        return fail(field, msg, len, DS_PARAM_ALIGNMENT, "must be in [0, 1], got %g",
                    cp->alignment);
    return DS_OK;
}

ds_status ds_params_check(const ds_params *p, char *msg, size_t len) {
    ds_param_id field = DS_PARAM_NONE;
    char reason[400];
    ds_status st = ds_params_check_field(p, &field, reason, sizeof reason);
    if (st != DS_OK && msg && len)
        snprintf(msg, len, "%s: %s", ds_param_name(field), reason);
    else if (msg && len)
        msg[0] = '\0';
    return st;
}

/* The scalars: n, a, dt, box, threads. */
static ds_status check_scalars(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (p->n < 2)
        return fail(field, msg, len, DS_PARAM_N, "at least 2 agents are needed, got %.0f",
                    (double)p->n);
    if (p->n > UINT32_MAX)
        return fail(field, msg, len, DS_PARAM_N, "at most 4294967295 agents, got %.0f",
                    (double)p->n);
    if (!isfinite(p->a) || p->a < 0.0)
        return fail(field, msg, len, DS_PARAM_A, "the coupling must be finite and >= 0, got %g",
                    p->a);
    if (!isfinite(p->dt) || p->dt <= 0.0)
        return fail(field, msg, len, DS_PARAM_DT, "the step must be finite and > 0, got %g", p->dt);
    if (!isfinite(p->box) || p->box <= 0.0)
        return fail(field, msg, len, DS_PARAM_BOX, "the box size must be finite and > 0, got %g",
                    p->box);
    if (p->threads < 0 || p->threads > DS_MAX_THREADS)
        return fail(field, msg, len, DS_PARAM_THREADS, "must be between 0 and 1024, got %g",
                    (double)p->threads);
    return DS_OK;
}

/* Self-propulsion and noise: alpha >= 0, beta > 0, D >= 0, all finite, and the noise kind (the
 * repulsion is a coupling of its own, repulsion.c). */
static ds_status check_forces(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(p->alpha) || p->alpha < 0.0)
        return fail(field, msg, len, DS_PARAM_ALPHA,
                    "the self-propulsion must be finite and >= 0, got %g", p->alpha);
    if (!isfinite(p->beta) || p->beta <= 0.0)
        return fail(field, msg, len, DS_PARAM_BETA,
                    "the speed saturation must be finite and > 0, got %g", p->beta);
    if (!isfinite(p->noise) || p->noise < 0.0)
        return fail(field, msg, len, DS_PARAM_NOISE,
                    "the noise strength must be finite and >= 0, got %g", p->noise);
    if (p->noise_kind != DS_NOISE_VELOCITY && p->noise_kind != DS_NOISE_HEADING)
        return fail(field, msg, len, DS_PARAM_NOISE, "unknown noise kind %g",
                    (double)p->noise_kind);
    return DS_OK;
}

/* The delay law (ds_delay_dist_check_field), or the explicit matrix. */
static ds_status check_delays(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    const ds_delay_dist *d = &p->delay;
    ds_status st = ds_delay_dist_check_field(d, field, msg, len);
    if (st != DS_OK)
        return st;
    if (p->asymmetric_draws < 0 || p->asymmetric_draws > 2)
        return fail(field, msg, len, DS_PARAM_ASYMMETRIC_DRAWS,
                    "must be 0 (one per pair), 1 (per ordered pair) or 2 (per receiver), got %g",
                    (double)p->asymmetric_draws);
    if (p->asymmetric_draws && d->kind == DS_DELAY_MATRIX)
        return fail_text(field, msg, len, DS_PARAM_ASYMMETRIC_DRAWS,
                         "draws from a law, not a matrix (use allow_asymmetric for a matrix)");
    if (d->kind == DS_DELAY_MATRIX) {
        if (!p->delay_matrix)
            return fail_text(field, msg, len, DS_PARAM_DELAY_MATRIX, "no delay matrix given");
        for (size_t i = 0; i < p->n; i++)
            for (size_t j = 0; j < p->n; j++) {
                double t = p->delay_matrix[i * p->n + j];
                if (i == j)
                    continue;
                if (!isfinite(t) || t < 0.0)
                    return fail(field, msg, len, DS_PARAM_DELAY_MATRIX,
                                "every delay must be finite and >= 0, got %g", t);
                if (!p->allow_asymmetric && t != p->delay_matrix[j * p->n + i])
                    return fail(field, msg, len, DS_PARAM_DELAY_MATRIX,
                                "the matrix is not symmetric (tau_ij = %g differs from "
                                "tau_ji); the model's delays are symmetric",
                                t);
            }
    }
    return DS_OK;
}

/* The initial state, the history before t = 0 and the averaging window. */
static ds_status check_start(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (p->initial)
        for (size_t q = 0; q < 4 * p->n; q++)
            if (!isfinite(p->initial[q]))
                return fail(field, msg, len, DS_PARAM_INITIAL, "non-finite value %g",
                            p->initial[q]);
    if (p->initial_velocity != DS_VELOCITY_REST && p->initial_velocity != DS_VELOCITY_UNIT &&
        p->initial_velocity != DS_VELOCITY_UNIFORM)
        return fail(field, msg, len, DS_PARAM_INITIAL_VELOCITY, "unknown kind %g",
                    (double)p->initial_velocity);
    if (p->history != DS_HISTORY_CONSTANT && p->history != DS_HISTORY_LINEAR &&
        p->history != DS_HISTORY_CALLBACK && p->history != DS_HISTORY_ZERO)
        return fail(field, msg, len, DS_PARAM_HISTORY, "unknown kind %g", (double)p->history);
    if (p->history == DS_HISTORY_CALLBACK && !p->history_fn)
        return fail_text(field, msg, len, DS_PARAM_HISTORY, "a callback history needs history_fn");
    int w1 = p->window_t1 >= 0.0, w2 = p->window_t2 >= 0.0;
    if (isnan(p->window_t1) || isnan(p->window_t2) || w1 != w2 ||
        (w1 && (!isfinite(p->window_t2) || p->window_t1 > p->window_t2)))
        return fail(field, msg, len, DS_PARAM_WINDOW,
                    "needs 0 <= t1 <= t2 (or both negative), got t1 = %g", p->window_t1);
    return DS_OK;
}

/* The history ring holds the largest delay in steps. Blamed on the delay when it would be too
 * long even at the default step 0.01 (--mu 1e19), on the step otherwise (--dt 1e-12). */
static ds_status check_ring(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    double travel; /* signal_range / c */
    double tmax = ds__tau_bound(p, &travel);
    if (tmax / p->dt > 1e9 && travel > 0.5 * tmax)
        return fail(field, msg, len, DS_PARAM_SIGNAL_SPEED,
                    "a signal crossing the signal range would be %g late, more than 1e9 history "
                    "steps",
                    travel);
    if (tmax / p->dt > 1e9) {
        if (tmax / 0.01 <= 1e9)
            return fail(field, msg, len, DS_PARAM_DT,
                        "the largest delay spans more than 1e9 steps of %g", p->dt);
        ds_param_id culprit =
            p->delay.kind == DS_DELAY_MATRIX ? DS_PARAM_DELAY_MATRIX
            : p->delay.kind != DS_DELAY_TRUNC_GAUSS && p->delay.kind != DS_DELAY_FIXED
                ? DS_PARAM_DELAY_LAW
            : isfinite(p->delay.upper) && p->delay.sigma > 0.0 &&
                    p->delay.upper < p->delay.mu + 9.0 * p->delay.sigma
                ? DS_PARAM_DELAY_MAX
            : p->delay.kind == DS_DELAY_TRUNC_GAUSS && 9.0 * p->delay.sigma > p->delay.mu
                ? DS_PARAM_SIGMA /* the spread, not the mean, makes it long (--sigma 1e308) */
                : DS_PARAM_MU;
        return fail(field, msg, len, culprit,
                    "the largest delay %g would need more than 1e9 history steps", tmax);
    }
    return DS_OK;
}

/* The stencils' mode; regenerated ones only where nothing else reads the stored ones. */
static ds_status check_stencils(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (p->stencils != DS_STENCILS_AUTO && p->stencils != DS_STENCILS_STORED &&
        p->stencils != DS_STENCILS_REGENERATE)
        return fail(field, msg, len, DS_PARAM_STENCILS, "unknown mode %g", (double)p->stencils);
    if (p->stencils == DS_STENCILS_REGENERATE && !ds__regen_allowed(p))
        return fail_text(field, msg, len, DS_PARAM_STENCILS,
                         "regenerated stencils need the all-to-all graph without time-varying "
                         "or distance-dependent delays or the delayed repulsion");
    return DS_OK;
}

ds_status ds_params_check_field(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    ds_param_id dummy;
    field = check_begin(field, &dummy, msg, len);
    if (!p)
        return fail_text(field, msg, len, DS_PARAM_NONE, "no parameters given");
    ds_status st = check_scalars(p, field, msg, len);
    if (st == DS_OK)
        st = check_forces(p, field, msg, len);
    if (st == DS_OK)
        st = check_delays(p, field, msg, len);
    if (st == DS_OK)
        st = ds__couplings_check(p, field, msg, len);
    if (st == DS_OK)
        st = check_start(p, field, msg, len);
    if (st == DS_OK)
        st = check_ring(p, field, msg, len);
    if (st == DS_OK)
        st = check_stencils(p, field, msg, len);
    return st;
}

ds_status ds_params_check_run(const ds_params *p, double t_end, ds_param_id *field, char *msg,
                              size_t len) {
    ds_param_id dummy;
    if (!field)
        field = &dummy;
    ds_status st = ds_params_check_field(p, field, msg, len);
    if (st != DS_OK)
        return st;
    if (!isfinite(t_end) || t_end <= 0.0)
        return fail(field, msg, len, DS_PARAM_T_END, "must be finite and > 0, got %g", t_end);
    /* Compared in floating point before any conversion to an integer (which would be undefined
     * for an absurd ratio). */
    double steps = floor(t_end / p->dt + 0.5);
    if (!(steps <= DS_MAX_STEPS))
        return fail(field, msg, len, DS_PARAM_T_END,
                    "the run would take more than 2^52 steps (t-end / dt = %g)", t_end / p->dt);
    if (steps < 1.0)
        return fail(field, msg, len, DS_PARAM_T_END,
                    "the run is shorter than half a step (t-end = %g is below dt / 2)", t_end);
    if (p->window_t1 >= 0.0 && p->window_t2 > t_end)
        return fail(field, msg, len, DS_PARAM_WINDOW, "the window ends at %g, after t-end",
                    p->window_t2);
    return DS_OK;
}

ds_status ds_delay_dist_apply_moments(ds_delay_dist *d, int mean_given, double mean, int sd_given,
                                      double sd, ds_param_id *field, char *msg, size_t len) {
    ds_param_id dummy;
    field = check_begin(field, &dummy, msg, len);
    if (!d)
        return fail_text(field, msg, len, DS_PARAM_NONE, "no delay law given");
    if (d->kind == DS_DELAY_TRUNC_GAUSS) { /* its parameters tau_0 and tau_1 */
        d->mu = mean_given ? mean : d->mu;
        d->sigma = sd_given ? sd : d->sigma;
        return DS_OK;
    }
    if (d->kind == DS_DELAY_MATRIX || (!mean_given && !sd_given))
        return DS_OK;
    if (d->kind == DS_DELAY_FIXED && !sd_given) {
        d->mu = mean; /* the mean of a fixed delay is the delay */
        return DS_OK;
    }
    if (ds_delay_dist_check_field(d, field, NULL, 0) != DS_OK) {
        *field = DS_PARAM_NONE; /* the run's own check names the law's parameter */
        return DS_OK;
    }
    const double m = mean_given ? mean : ds_delay_dist_mean(d);
    const double s = sd_given ? sd : sqrt(ds_delay_dist_variance(d));
    ds_delay_dist out;
    ds_status st = ds_delay_dist_with_moments(d, m, s, &out, field, msg, len);
    if (st == DS_OK)
        *d = out;
    return st;
}
