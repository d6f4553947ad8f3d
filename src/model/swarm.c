/*
 * swarm.c - the driver: parameters and their validation, the swarm object (state, history ring,
 * delays), Heun's step, integration to a time, observables and the window averages behind the
 * classification.
 *
 * One Heun step needs the delayed sum at t_n (predictor) and at t_{n+1} (corrector). With the
 * stencil nodes k-m-2, k-m-1, k-m (see internal.h), a pair with m >= 1 (tau >= dt) reads only
 * committed history at t_{n+1}, so the corrector's sum is exactly the next predictor's sum and one
 * O(N^2) sum per step suffices. A pair with m = 0 (tau < dt) also reads index n+1: the predicted
 * positions are written there for the corrector, and after the step the node-0 term of those few
 * pairs is corrected to the committed positions, so no unwritten history is ever read.
 */
#include "internal.h"
#include "swarm_internal.h"
#include "graph.h"
#include "switching.h"
#include "signal_speed.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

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

static int step_path = -1; /* ds__swarm_force_step (DS__STEP_*): -1 automatic */

/* One delay for every pair. */
static int d_kind_fixed(const ds_params *p) {
    return p->delay.kind == DS_DELAY_FIXED ||
           (p->delay.kind == DS_DELAY_TRUNC_GAUSS && p->delay.sigma == 0.0);
}

/* The delays drawn independently per direction (two per unordered pair). */
static int asymmetric(const ds_params *p) {
    return p->delay.kind == DS_DELAY_MATRIX ? p->allow_asymmetric : p->asymmetric_draws;
}

/* Largest delay the run can see, for the memory estimate (the run itself uses the sample's). */
static double static_tau_bound(const ds_params *p) {
    const ds_delay_dist *d = &p->delay;
    if (d->kind == DS_DELAY_MATRIX) {
        double mx = 0.0;
        if (p->delay_matrix)
            for (size_t q = 0; q < p->n * p->n; q++)
                mx = p->delay_matrix[q] > mx ? p->delay_matrix[q] : mx;
        return mx;
    }
    if (d_kind_fixed(p))
        return d->mu;
    if (d->kind != DS_DELAY_TRUNC_GAUSS) {
        double n = (double)p->n;
        return ds__delay_upper_bound(d, n * (n - 1.0) * (asymmetric(p) ? 1.0 : 0.5));
    }
    double hi = d->mu + 9.0 * d->sigma;
    return hi < d->upper ? hi : d->upper;
}

/* With time-varying or distance-dependent delays, the largest delay they can reach
 * (switching.c, signal_speed.c). */
static double tau_bound(const ds_params *p) {
    return ds__signal_tau_bound(p, ds__tv_tau_bound(p, static_tau_bound(p)));
}

/* The per-agent coupling and, with a graph, its links instead of every pair's stencil (`pairs`
 * bytes) and its share of the short list (`shorts` bytes for all pairs). */
static double graph_bytes(const ds_params *p, double pairs, double shorts) {
    double n = (double)p->n, bytes = 3.0 * n * sizeof(double);
    if (p->graph == DS_GRAPH_ALL)
        return bytes;
    double links = ds__graph_expected_links(p), frac = links / (n * (n - 1.0));
    int sym = !asymmetric(p) && !(p->graph == DS_GRAPH_MATRIX && p->allow_asymmetric);
    bytes += ds__links_bytes(p->n, links, sym) - pairs - (1.0 - frac) * shorts;
    if (p->graph == DS_GRAPH_MATRIX)
        bytes += n * n * sizeof(double);
    return bytes;
}

/* Whether the stencils may be regenerated: nothing but the pair sum reads the stored ones. */
static int regen_allowed(const ds_params *p) {
    return p->graph == DS_GRAPH_ALL && p->switch_rate == 0.0 && p->modulation_eps == 0.0 &&
           !(p->repulsion > 0.0 && p->repulsion_delayed) && isinf(p->signal_speed);
}

/* ds_params_memory_estimate with the stencils stored (regen 0) or regenerated (1), in bytes; n
 * between 2 and UINT32_MAX. */
static double estimate_bytes(const ds_params *p, int regen) {
    double n = (double)p->n;
    double L = floor(tau_bound(p) / p->dt) + 3.0 + DS__BLOCK;
    int sym = !asymmetric(p);
    /* The pair stencils (one double per pair and direction) and the pair sum's buffers (the
     * block, the lane buffer and, with several chunks, their partial sums), as ds__pairs_init
     * allocates them; in floating point so that an absurd n cannot overflow before it is
     * refused. */
    double np = n * (n - 1.0) / 2.0;
    double npad = n + 8.0, bw = 2.0 * DS__BLOCK;
    double partial = p->n <= UINT32_MAX ? ds__pairs_partial_bytes(p->n, p->threads)
                                        : 256.0 * npad * bw * sizeof(double);
    double stencils = regen ? ds__pairs_regen_bytes(p->n, sym, p->threads)
                            : np * sizeof(double) * (sym ? 1.0 : 2.0);
    double bytes = stencils + partial + 2.0 * npad * bw * sizeof(double);
    /* Short directed pairs (tau < B dt), listed with their weights: 52 bytes each at most, and
     * again as tiles for the vectorised kernel (205 bytes per tile of 8 receivers, built only
     * with at least 4 entries per tile: 52 bytes per entry at most; pairs.c). */
    double bdt = DS__BLOCK * p->dt, share = 0.0;
    if (d_kind_fixed(p))
        share = p->delay.mu < bdt ? 1.0 : 0.0;
    else if (p->delay.kind != DS_DELAY_MATRIX) {
        /* The short pairs' count is a sum of np independent draws with probability F: its mean
         * plus 10% and six standard deviations, and one pair (no floor of 0.1% any more, which
         * counted 1 GB of lists at N = 100,000 for a law with no mass below 16 steps). */
        const double F = ds_delay_dist_cdf(&p->delay, bdt);
        share = fmin(1.0, 1.1 * F + 6.0 * sqrt(F / np) + 1.0 / np);
    } else if (p->delay_matrix) {
        double cnt = 0.0;
        for (size_t q = 0; q < p->n * p->n; q++)
            cnt += p->delay_matrix[q] < bdt;
        share = cnt / (n * n);
    }
    bytes += 2.0 * np * share * 104.0;
    bytes += n * 4.0 * L * sizeof(double);   /* history ring */
    bytes += 8.0 * n * 2.0 * sizeof(double); /* state and scratch */
    if (p->delay.kind == DS_DELAY_MATRIX)
        bytes += n * n * sizeof(double);
    if (p->delay.kind == DS_DELAY_EMPIRICAL)
        bytes += (double)p->delay.nsamples * sizeof(double);
    if (p->repulsion > 0.0) /* the kernel's buffers and the force */
        bytes += ds__repulsion_bytes(p->n) + n * 2.0 * sizeof(double);
    bytes += graph_bytes(p, np * sizeof(double) * (sym ? 1.0 : 2.0), 2.0 * np * share * 104.0);
    bytes += ds__tv_bytes(p) + ds__signal_bytes(p);
    if (p->noise > 0.0) /* the increments of a step */
        bytes += n * 2.0 * sizeof(double);
    bytes += sizeof(struct ds_swarm) + 4096.0;
    return bytes;
}

/* The stencils regenerated: asked for, or automatic with stored ones above the limit and
 * regenerated ones within it. */
static int use_regen(const ds_params *p) {
    if (p->stencils == DS_STENCILS_REGENERATE)
        return 1;
    if (p->stencils != DS_STENCILS_AUTO || !regen_allowed(p))
        return 0;
    const double limit = (double)ds_memory_limit(p->max_memory);
    return !(estimate_bytes(p, 0) <= limit) && estimate_bytes(p, 1) <= limit;
}

size_t ds_params_memory_estimate(const ds_params *p) {
    if (!p || p->n < 2 || !(p->dt > 0.0))
        return 0;
    /* More agents than the model allows, or a matrix too big to scan: saturated, not wrapped. */
    if (p->n > UINT32_MAX)
        return SIZE_MAX;
    double bytes = estimate_bytes(p, use_regen(p));
    /* Saturates (NaN from parameters that fail ds_params_check included), so that the
     * conversion is defined: (double)SIZE_MAX is 2^64, and anything below it converts. */
    return !(bytes < (double)SIZE_MAX) ? SIZE_MAX : (size_t)bytes;
}

size_t ds_memory_limit(size_t max_memory) {
    if (max_memory)
        return max_memory;
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 && (size_t)pages <= SIZE_MAX / (size_t)page
               ? (size_t)pages * (size_t)page
               : SIZE_MAX;
}

/* The names of ds_param_id, the prefixes of ds_params_check's messages. */
static const char *const param_names[DS_PARAM_COUNT] = {
    [DS_PARAM_NONE] = "parameters",
    [DS_PARAM_N] = "n",
    [DS_PARAM_A] = "a",
    [DS_PARAM_DT] = "dt",
    [DS_PARAM_BOX] = "box",
    [DS_PARAM_THREADS] = "threads",
    [DS_PARAM_DELAY_KIND] = "delay",
    [DS_PARAM_MU] = "mu",
    [DS_PARAM_SIGMA] = "sigma",
    [DS_PARAM_DELAY_MIN] = "delay-min",
    [DS_PARAM_DELAY_MAX] = "delay-max",
    [DS_PARAM_DELAY_MATRIX] = "delays",
    [DS_PARAM_INITIAL] = "initial",
    [DS_PARAM_HISTORY] = "history",
    [DS_PARAM_WINDOW] = "window",
    [DS_PARAM_T_END] = "t-end",
    [DS_PARAM_DELAY_LAW] = "delay-law",
    [DS_PARAM_ASYMMETRIC_DRAWS] = "asymmetric-draws",
    [DS_PARAM_ALPHA] = "alpha",
    [DS_PARAM_BETA] = "beta",
    [DS_PARAM_REPULSION] = "repulsion",
    [DS_PARAM_REPULSION_LENGTH] = "repulsion-length",
    [DS_PARAM_GRAPH] = "graph",
    [DS_PARAM_NORMALIZE] = "normalize",
    [DS_PARAM_SWITCH_RATE] = "switch-rate",
    [DS_PARAM_MODULATION] = "modulation",
    [DS_PARAM_NOISE] = "noise",
    [DS_PARAM_SIGNAL_SPEED] = "signal-speed",
    [DS_PARAM_SIGNAL_RANGE] = "signal-range",
    [DS_PARAM_INITIAL_VELOCITY] = "initial-velocity",
    [DS_PARAM_STENCILS] = "stencils"};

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

/* Self-propulsion and repulsion: alpha >= 0, beta > 0, C_r >= 0, l_r > 0, all finite. */
static ds_status check_forces(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (!isfinite(p->alpha) || p->alpha < 0.0)
        return fail(field, msg, len, DS_PARAM_ALPHA,
                    "the self-propulsion must be finite and >= 0, got %g", p->alpha);
    if (!isfinite(p->beta) || p->beta <= 0.0)
        return fail(field, msg, len, DS_PARAM_BETA,
                    "the speed saturation must be finite and > 0, got %g", p->beta);
    if (!isfinite(p->repulsion) || p->repulsion < 0.0)
        return fail(field, msg, len, DS_PARAM_REPULSION,
                    "the repulsion strength must be finite and >= 0, got %g", p->repulsion);
    if (!isfinite(p->repulsion_length) || p->repulsion_length <= 0.0)
        return fail(field, msg, len, DS_PARAM_REPULSION_LENGTH,
                    "the repulsion length must be finite and > 0, got %g", p->repulsion_length);
    if (p->repulsion_delayed != 0 && p->repulsion_delayed != 1)
        return fail(field, msg, len, DS_PARAM_REPULSION, "repulsion_delayed must be 0 or 1, got %g",
                    (double)p->repulsion_delayed);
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

/* The communication graph (graph.c). The delayed repulsion reads every pair's stencil, which a
 * graph run does not keep. */
static ds_status check_graph(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    ds_status st = ds__graph_check(p, field, msg, len);
    if (st == DS_OK && p->graph != DS_GRAPH_ALL && p->repulsion > 0.0 && p->repulsion_delayed) {
        *field = DS_PARAM_GRAPH;
        return ds__say(msg, len, DS_ERR_INVALID,
                       "the delayed repulsion needs the all-to-all graph");
    }
    return st;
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
    double tmax = tau_bound(p);
    double travel = tmax - ds__tv_tau_bound(p, static_tau_bound(p)); /* signal_range / c */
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
    if (p->stencils == DS_STENCILS_REGENERATE && !regen_allowed(p))
        return fail_text(field, msg, len, DS_PARAM_STENCILS,
                         "regenerated stencils need the all-to-all graph without time-varying "
                         "or distance-dependent delays or the delayed repulsion");
    return DS_OK;
}

ds_status ds_params_check_field(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    ds_param_id dummy;
    if (!field)
        field = &dummy;
    *field = DS_PARAM_NONE;
    if (msg && len)
        msg[0] = '\0';
    if (!p)
        return fail_text(field, msg, len, DS_PARAM_NONE, "no parameters given");
    ds_status st = check_scalars(p, field, msg, len);
    if (st == DS_OK)
        st = check_forces(p, field, msg, len);
    if (st == DS_OK)
        st = check_delays(p, field, msg, len);
    if (st == DS_OK)
        st = check_graph(p, field, msg, len);
    if (st == DS_OK)
        st = check_start(p, field, msg, len);
    if (st == DS_OK)
        st = ds__tv_check(p, field, msg, len);
    if (st == DS_OK)
        st = ds__signal_check(p, field, msg, len);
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

typedef struct ds__tau_ctx tau_ctx;

static double tau_of(const void *vctx, size_t i, size_t j) {
    const tau_ctx *c = vctx;
    if (c->matrix)
        return c->matrix[i * c->p->n + j];
    if (c->p->asymmetric_draws == 2) /* one delay per receiver */
        return i == j ? 0.0 : ds_delay_dist_sample_receiver(&c->p->delay, c->p->delay_seed, i);
    if (c->p->asymmetric_draws)
        return ds_delay_dist_sample_directed(&c->p->delay, c->p->delay_seed, i, j);
    return ds_delay_dist_sample_pair(&c->p->delay, c->p->delay_seed, i, j);
}

/* tau_of along a row of links (ds__tau_row_fn): the drawn laws through ds__delay_row, the matrix
 * and the per-receiver draws (nothing to share along a row) link by link. */
static void tau_row_of(const void *vctx, size_t j, size_t i0, size_t n, int transposed,
                       double *out) {
    const tau_ctx *c = vctx;
    if (c->matrix || c->p->asymmetric_draws == 2) {
        for (size_t k = 0; k < n; k++)
            out[k] = transposed ? tau_of(c, j, i0 + k) : tau_of(c, i0 + k, j);
        return;
    }
    ds__delay_row(&c->p->delay, c->p->delay_seed, c->p->asymmetric_draws != 0, transposed, j, i0, n,
                  out);
}

void ds_swarm_free(ds_swarm *s) {
    if (!s)
        return;
    ds__pairs_release(&s->pairs);
    ds__links_release(&s->links);
    free(s->graph_matrix);
    free(s->degree);
    free(s->c_self);
    free(s->c_d);
    free(s->delay_matrix);
    free(s->delay_samples);
    free(s->hist);
    free(s->r);
    free(s->v);
    free(s->D);
    free(s->acc);
    free(s->rp);
    free(s->vp);
    free(s->Dp);
    ds__repulsion_release(&s->rep);
    ds__tv_free(s->tv);
    free(s->frep);
    free(s->dw);
    ds__signal_free(s->sig);
    free(s->sig_s);
    free(s->sig_s2);
    free(s);
}

static void observe_vec(const ds_swarm *s, double o[NOBS], ds_observables *full);

static void window_resolve(ds_swarm *s, double t1, double t2) {
    s->w1 = t1;
    s->w2 = t2;
    s->window_resolved = 1;
    s->window_pending = 0;
}

/*
 * The regimes of the residence count (docs/model.md, "Residence times"): hysteresis on the mean
 * distance to the centre of mass, in units of the ring state's radius R = sqrt(alpha / beta) /
 * sqrt(a). A swarm is in the ring regime from a sample with <dr> >= 2R/3 on until one with <dr>
 * <= R/3, then compact (rotating or translating) until <dr> >= 2R/3 again; the first sample in
 * the window starts it in the ring regime if <dr> >= R/2 (the classification's default
 * threshold). Each window segment counts for the regime at its start; a change counts as an exit
 * from the regime left. Nothing is counted without coupling (a = 0: no ring radius).
 */
static void regime_update(ds_swarm *s, double dist, double seg) {
    const double R = sqrt(s->p.alpha / s->p.beta) / sqrt(s->p.a);
    if (!(R > 0.0 && isfinite(R)))
        return;
    if (s->regime == DS__REGIME_NONE)
        s->regime = dist >= 0.5 * R ? DS__REGIME_RING : DS__REGIME_COMPACT;
    s->regime_time[s->regime - 1] += seg;
    if (s->regime == DS__REGIME_RING && dist <= R / 3.0) {
        s->regime_exits[DS__REGIME_RING - 1]++;
        s->regime = DS__REGIME_COMPACT;
    } else if (s->regime == DS__REGIME_COMPACT && dist >= 2.0 * R / 3.0) {
        s->regime_exits[DS__REGIME_COMPACT - 1]++;
        s->regime = DS__REGIME_RING;
    }
}

/* Accumulates the trapezoid integral of the observables over the window, segment by segment. */
static void window_update(ds_swarm *s) {
    if (!s->window_resolved)
        return;
    double t = (double)s->k * s->p.dt;
    if (t < s->w1 - 2.0 * s->p.dt || (s->have_prev && s->prev_t >= s->w2)) {
        s->have_prev = 0;
        return;
    }
    double o[NOBS];
    observe_vec(s, o, NULL);
    if (s->have_prev) {
        double ta = s->prev_t, tb = t;
        double lo = ta > s->w1 ? ta : s->w1, hi = tb < s->w2 ? tb : s->w2;
        if (hi > lo) {
            double fa = (lo - ta) / (tb - ta), fb = (hi - ta) / (tb - ta);
            for (int q = 0; q < NOBS; q++) {
                double ya = s->prev[q] + fa * (o[q] - s->prev[q]);
                double yb = s->prev[q] + fb * (o[q] - s->prev[q]);
                s->integral[q] += 0.5 * (hi - lo) * (ya + yb);
            }
            s->covered += hi - lo;
            s->samples++;
        }
        if (t >= s->w1 && hi >= lo)
            regime_update(s, o[OBS_DIST], hi > lo ? hi - lo : 0.0);
    }
    memcpy(s->prev, o, sizeof o);
    s->prev_t = t;
    s->have_prev = 1;
}

/*
 * A new window [t1, t2] from the current step on. The same window as now keeps what has been
 * accumulated. Another one starts afresh, which gives the bits of a run that had it from the
 * start only if nothing before now falls inside it: samples before t1 - 2 dt are never used
 * (window_update), and the segment ending now contributes nothing when now <= t1. Refused
 * (DS_ERR_INVALID) when t1 is before now, since those samples are gone.
 */
static ds_status window_change(ds_swarm *s, double t1, double t2) {
    if (s->window_resolved && t1 == s->w1 && t2 == s->w2) {
        s->window_pending = 0;
        return DS_OK;
    }
    if (t1 < ds_swarm_time(s))
        return DS_ERR_INVALID;
    window_resolve(s, t1, t2);
    memset(s->integral, 0, sizeof s->integral);
    s->covered = 0.0;
    s->samples = 0;
    s->have_prev = 0;
    s->regime = DS__REGIME_NONE;
    memset(s->regime_time, 0, sizeof s->regime_time);
    memset(s->regime_exits, 0, sizeof s->regime_exits);
    window_update(s); /* the sample now, if the window needs it */
    return DS_OK;
}

ds_status ds_swarm_set_window(ds_swarm *s, double t1, double t2) {
    if (!s || isnan(t1) || isnan(t2))
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    if (t1 < 0.0 && t2 < 0.0) {
        /* Automatic: resolved by the next ds_swarm_integrate from its t_end. */
        s->p.window_t1 = s->p.window_t2 = -1.0;
        s->window_pending = 1;
        return DS_OK;
    }
    if (!(t1 >= 0.0 && t1 <= t2 && isfinite(t2)))
        return DS_ERR_INVALID;
    ds_status st = window_change(s, t1, t2);
    if (st == DS_OK) {
        s->p.window_t1 = t1;
        s->p.window_t2 = t2;
    }
    return st;
}

static void fill_history(ds_swarm *s, const ds_params *p) {
    const size_t n = s->n, L = s->pairs.L, stride = 4 * L;
    for (size_t i = 0; i < n; i++) {
        double *h = s->hist + i * stride;
        for (size_t back = 0; back < L; back++) {
            /* Index -back lives in slot (-back) mod L. */
            size_t slot = (L - back % L) % L;
            double t = -(double)back * p->dt, xy[2];
            if (back == 0 || p->history == DS_HISTORY_CONSTANT) {
                xy[0] = s->r[2 * i];
                xy[1] = s->r[2 * i + 1];
            } else if (p->history == DS_HISTORY_LINEAR) {
                xy[0] = s->r[2 * i] + t * s->v[2 * i];
                xy[1] = s->r[2 * i + 1] + t * s->v[2 * i + 1];
            } else if (p->history == DS_HISTORY_ZERO) {
                xy[0] = xy[1] = 0.0;
            } else {
                p->history_fn(p->history_ctx, i, t, xy);
            }
            h[2 * slot] = h[2 * (slot + L)] = xy[0];
            h[2 * slot + 1] = h[2 * (slot + L) + 1] = xy[1];
        }
    }
}

/* The ring of n * 4L doubles (8 of slack: the AVX-512 kernel's masked loads span past the last
 * agent's ring; the masked lanes are never read, but a checker may count the whole vector) and
 * the per-agent state and scratch arrays. The ring's size is checked here too, so that no limit
 * (max_memory = SIZE_MAX) lets it wrap. */
static ds_status alloc_state(ds_swarm *s) {
    const size_t n = s->n, L = s->pairs.L;
    size_t ring;
    if (__builtin_mul_overflow(n, 4 * L, &ring) || ring > (SIZE_MAX - 64) / sizeof(double))
        return DS_ERR_TOO_BIG;
    s->hist = calloc(n * 4 * L + 8, sizeof *s->hist);
    s->r = malloc(n * 2 * sizeof *s->r);
    s->v = malloc(n * 2 * sizeof *s->v);
    s->D = malloc(n * 2 * sizeof *s->D);
    s->acc = malloc(n * 2 * sizeof *s->acc);
    s->rp = malloc(n * 2 * sizeof *s->rp);
    s->vp = malloc(n * 2 * sizeof *s->vp);
    s->Dp = malloc(n * 2 * sizeof *s->Dp);
    if (!s->hist || !s->r || !s->v || !s->D || !s->acc || !s->rp || !s->vp || !s->Dp)
        return DS_ERR_NOMEM;
    if (s->p.repulsion > 0.0) {
        ds_status st = ds__repulsion_init(&s->rep, n, s->p.repulsion, s->p.repulsion_length);
        if (st != DS_OK)
            return st;
        if (!(s->frep = malloc(n * 2 * sizeof *s->frep)))
            return DS_ERR_NOMEM;
    }
    if (s->p.noise > 0.0 && !(s->dw = malloc(n * 2 * sizeof *s->dw)))
        return DS_ERR_NOMEM;
    return DS_OK;
}

/* Sample mean of the delays: one partial sum per row, then the rows added in order, so the bits
 * do not depend on threads. Symmetric delays need each unordered pair once, and ds__pairs_init
 * summed those rows while sampling; asymmetric ones come from the matrix. */
static double delay_mean(const tau_ctx *tc, size_t n, int symmetric, double *rowsum) {
    if (!symmetric)
        for (size_t j = 0; j < n; j++) {
            double r = 0.0;
            for (size_t i = 0; i < n; i++)
                if (i != j)
                    r += tau_of(tc, i, j);
            rowsum[j] = r;
        }
    double sum = 0.0;
    for (size_t j = 0; j < n; j++)
        sum += rowsum[j];
    return sum / (symmetric ? 0.5 * (double)n * (double)(n - 1) : (double)n * (double)(n - 1));
}

/* v_i(0) of a start drawn from the seed: a second draw of agent i's counter (component 1), so the
 * positions (component 0) do not depend on the choice. */
static void initial_velocity(const ds_params *p, size_t i, double v[2]) {
    v[0] = v[1] = 0.0;
    if (p->initial_velocity == DS_VELOCITY_REST)
        return;
    uint32_t ctr[4] = {(uint32_t)i, (uint32_t)((uint64_t)i >> 32), 1, 0};
    double u[2];
    ds__uniform2(p->seed, DS__TAG_INITIAL, ctr, u);
    if (p->initial_velocity == DS_VELOCITY_UNIT) {
        v[0] = cos(6.283185307179586 * u[0]);
        v[1] = sin(6.283185307179586 * u[0]);
    } else {
        v[0] = 2.0 * u[0] - 1.0;
        v[1] = 2.0 * u[1] - 1.0;
    }
}

/* r(0), v(0): the given initial state, or uniform in the box from the seed with the velocities
 * of p->initial_velocity (at rest by default). */
static void initial_state(ds_swarm *s, const ds_params *p) {
    for (size_t i = 0; i < s->n; i++) {
        if (p->initial) {
            s->r[2 * i] = p->initial[4 * i];
            s->r[2 * i + 1] = p->initial[4 * i + 1];
            s->v[2 * i] = p->initial[4 * i + 2];
            s->v[2 * i + 1] = p->initial[4 * i + 3];
        } else {
            uint32_t ctr[4] = {(uint32_t)i, (uint32_t)((uint64_t)i >> 32), 0, 0};
            double u[2];
            ds__uniform2(p->seed, DS__TAG_INITIAL, ctr, u);
            s->r[2 * i] = p->box * u[0];
            s->r[2 * i + 1] = p->box * u[1];
            initial_velocity(p, i, s->v + 2 * i);
        }
    }
}

/* The resolved copy of the parameters (no borrowed pointers kept) and the explicit matrix. */
static ds_status copy_params(ds_swarm *s, const ds_params *p) {
    const size_t n = p->n;
    s->p = *p;
    s->p.delay_matrix = NULL;
    s->p.graph_matrix = NULL;
    s->p.initial = NULL;
    s->p.history_fn = NULL;
    s->p.history_ctx = NULL;
    s->n = n;
    s->a_n = p->a / (double)n;
    s->a_self = p->a * (double)(n - 1) / (double)n;
    s->block_k = UINT64_MAX;
    s->p.delay.samples = NULL;
    if (p->delay.kind == DS_DELAY_EMPIRICAL) {
        /* The swarm's own copy of the measured delays; the resolved law points at it. */
        const size_t ns = p->delay.nsamples;
        if (!(s->delay_samples = malloc(ns * sizeof *s->delay_samples)))
            return DS_ERR_NOMEM;
        memcpy(s->delay_samples, p->delay.samples, ns * sizeof *s->delay_samples);
        s->p.delay.samples = s->delay_samples;
    }
    if (p->delay.kind != DS_DELAY_MATRIX)
        return DS_OK;
    s->delay_matrix = malloc(n * n * sizeof *s->delay_matrix);
    if (!s->delay_matrix)
        return DS_ERR_NOMEM;
    memcpy(s->delay_matrix, p->delay_matrix, n * n * sizeof *s->delay_matrix);
    for (size_t i = 0; i < n; i++)
        s->delay_matrix[i * n + i] = 0.0;
    s->p.delay_matrix = s->delay_matrix; /* resolved: the swarm's own copy */
    return DS_OK;
}

/* A graph run's links (graph.h) in place of every pair's stencil: the owned adjacency, the graph,
 * the agents' in-degrees and the link kernel, and the delay mean over the links. */
static ds_status graph_init(ds_swarm *s, const ds_params *p, const tau_ctx *tc, int symmetric) {
    const size_t n = p->n;
    if (p->graph == DS_GRAPH_MATRIX) {
        if (!(s->graph_matrix = malloc(n * n * sizeof *s->graph_matrix)))
            return DS_ERR_NOMEM;
        memcpy(s->graph_matrix, p->graph_matrix, n * n * sizeof *s->graph_matrix);
        for (size_t i = 0; i < n; i++)
            s->graph_matrix[i * n + i] = 0.0;
        s->p.graph_matrix = s->graph_matrix; /* resolved: the swarm's own copy */
    }
    ds__graph g;
    ds_status st = ds__graph_build(p, &g, NULL, 0);
    if (st != DS_OK)
        return st;
    if ((s->degree = malloc(n * sizeof *s->degree))) {
        for (size_t i = 0; i < n; i++) {
            double k = 0.0;
            for (size_t e = g.start[i]; e < g.start[i + 1]; e++)
                k += g.w[e];
            s->degree[i] = k;
        }
        s->nlinks = g.start[n];
        st = ds__links_init(&s->pairs, &s->links, &g, p->dt, symmetric, tau_of, tc, &s->delay_mean);
    } else {
        st = DS_ERR_NOMEM;
    }
    ds__graph_release(&g);
    return st;
}

/* Every agent's coupling coefficients (struct ds_swarm): with a/N, a k_i / N and a / N, which
 * for the all-to-all graph (k_i = N - 1) are exactly a_self and a_n; with a/k_i, a and a / k_i,
 * or none at all for an agent without links. */
static ds_status coupling_init(ds_swarm *s) {
    const size_t n = s->n;
    const double a = s->p.a;
    s->c_self = malloc(n * sizeof *s->c_self);
    s->c_d = malloc(n * sizeof *s->c_d);
    if (!s->c_self || !s->c_d)
        return DS_ERR_NOMEM;
    for (size_t i = 0; i < n; i++) {
        double k = s->degree ? s->degree[i] : (double)(n - 1);
        if (s->p.normalize == DS_NORMALIZE_DEGREE) {
            s->c_self[i] = k > 0.0 ? a : 0.0;
            s->c_d[i] = k > 0.0 ? a / k : 0.0;
        } else {
            s->c_self[i] = a * k / (double)n;
            s->c_d[i] = s->a_n;
        }
    }
    s->uniform = 1; /* every agent the same coupling (the all-to-all graph, a regular one) */
    for (size_t i = 1; i < n; i++)
        s->uniform &= s->c_self[i] == s->c_self[0] && s->c_d[i] == s->c_d[0];
    return DS_OK;
}

/* The long pairs' (or links') sums of the block starting in slot head0. */
static void long_sums(ds_swarm *s, size_t head0) {
    if (s->p.graph != DS_GRAPH_ALL)
        ds__links_long(&s->pairs, &s->links, s->hist, head0, s->p.threads);
    else
        ds__pairs_long(&s->pairs, s->hist, head0, s->p.threads);
}

/* D at t = 0: as ds__pairsum, through the kernel of the run's graph. */
static void initial_sum(ds_swarm *s) {
    if (s->p.graph == DS_GRAPH_ALL) {
        ds__pairsum(&s->pairs, s->hist, 0, s->D, s->p.threads);
        return;
    }
    long_sums(s, 0);
    for (size_t i = 0; i < s->n; i++) {
        s->D[2 * i] = s->pairs.block[2 * DS__BLOCK * i];
        s->D[2 * i + 1] = s->pairs.block[2 * DS__BLOCK * i + 1];
    }
    ds__pairs_short(&s->pairs, s->hist, 0, s->D, s->p.threads);
}

/* The arguments of ds_swarm_create_split; NULL: one process. */
typedef struct {
    int rank, size;
    ds_split_fn fn;
    ds_split_gather_fn gather;
    void *ctx;
} split_req;

static ds_status create(const ds_params *p, const split_req *sr, ds_swarm **out) {
    ds_swarm *s = NULL;
    double *rowsum = NULL;
    if (!out)
        return DS_ERR_INVALID;
    *out = NULL;
    if (ds_params_check(p, NULL, 0) != DS_OK)
        return DS_ERR_INVALID;
    size_t limit = ds_memory_limit(p->max_memory);
    size_t need = sr && sr->size > 1 ? ds_params_memory_estimate_split(p, sr->rank, sr->size)
                                     : ds_params_memory_estimate(p);
    if (need > limit || need == SIZE_MAX) /* SIZE_MAX: saturated, not a real size */
        return DS_ERR_TOO_BIG;
    ds_status st = DS_ERR_NOMEM;
    s = calloc(1, sizeof *s);
    rowsum = malloc(p->n * sizeof *rowsum);
    if (!s || !rowsum || (st = copy_params(s, p)) != DS_OK)
        goto cleanup;
    int symmetric = !asymmetric(p);
    s->tc = (tau_ctx){.p = &s->p, .matrix = s->delay_matrix};
    const tau_ctx *tc = &s->tc;
    const int regen = use_regen(p); /* the resolved mode is the swarm's (pairs_regen.c) */
    /* A split creation's pass over the pairs (ds_swarm_create_split). */
    const ds__scan_split sc = {sr ? sr->rank : 0, sr ? sr->size : 1, sr ? sr->gather : NULL,
                               sr ? sr->ctx : NULL};
    s->p.stencils = regen ? DS_STENCILS_REGENERATE : DS_STENCILS_STORED;
    if ((st = p->graph != DS_GRAPH_ALL ? graph_init(s, p, tc, symmetric)
              : regen
                  ? ds__pairs_init_regen(&s->pairs, p->n, p->dt, symmetric, tau_of, tau_row_of, tc,
                                         rowsum, p->threads, sc.size > 1 && sc.gather ? &sc : NULL)
                  : ds__pairs_init_rows(&s->pairs, p->n, p->dt, symmetric, tau_of, tau_row_of, tc,
                                        rowsum)) != DS_OK ||
        (p->graph == DS_GRAPH_ALL &&
         (st = ds__pairs_partial_reserve(&s->pairs, p->threads)) != DS_OK) ||
        (st = coupling_init(s)) != DS_OK ||
        (st = ds__tv_create(&s->p, &s->pairs, &s->tv)) != DS_OK ||
        (st = ds__signal_create(&s->p, &s->pairs, tau_of, tc, &s->sig)) != DS_OK ||
        (st = alloc_state(s)) != DS_OK)
        goto cleanup;
    if (p->graph == DS_GRAPH_ALL)
        s->delay_mean = delay_mean(tc, p->n, symmetric, rowsum);
    initial_state(s, p);
    fill_history(s, p);
    /* A split swarm's first sum is split too (ds_swarm_create_split). */
    if (sr && (st = ds_swarm_set_split(s, sr->rank, sr->size, sr->fn, sr->ctx)) != DS_OK)
        goto cleanup;
    if (s->sig) { /* DS_ERR_RANGE: the start is already wider than the signal range */
        s->sig_links = ds__signal_links(s->sig);
        const size_t nl = s->sig_links ? s->sig_links : 1;
        if (!(s->sig_s = calloc(nl, sizeof *s->sig_s)) || /* zeros: the cold start reads none */
            !(s->sig_s2 = malloc(nl * sizeof *s->sig_s2))) {
            st = DS_ERR_NOMEM;
            goto cleanup;
        }
        if ((st = ds__signal_sum(s->sig, s->r, s->hist, 0, s->D, s->sig_s, s->sig_s, 1,
                                 p->threads)) != DS_OK)
            goto cleanup;
    } else if (!s->tv || !ds__tv_initial_sum(s->tv, &s->pairs, s->hist, s->D, p->threads)) {
        initial_sum(s);
        if (s->pairs.split && (st = s->pairs.split->status) != DS_OK)
            goto cleanup;
    }
    if (p->window_t1 >= 0.0)
        window_resolve(s, p->window_t1, p->window_t2);
    window_update(s);
    *out = s;
    s = NULL;
cleanup:
    free(rowsum);
    ds_swarm_free(s);
    return st;
}

/* The repulsion F (s->frep) at the evaluation index in slot head, with the receivers at pos: the
 * current form from pos alone, the delayed one through the pairs' stencils from the ring (at the
 * corrector its m = 0 pairs read the predicted slot, as the attraction's do). */
static void repulsion_at(ds_swarm *s, const double *pos, const double *hist, size_t head) {
    if (s->p.repulsion_delayed)
        ds__repulsion_delayed(&s->rep, &s->pairs, hist, head, pos, s->frep, s->p.threads);
    else
        ds__repulsion_current(&s->rep, pos, s->frep, s->p.threads);
}

/* Noise in the step: none, sqrt(2 D) dW on the velocity (W: 2 per agent), or on the heading
 * (W: 1 per agent), docs/model.md "Noise". */
enum { NOISE_OFF, NOISE_VEL, NOISE_HEAD };

/* The predictor half of a Heun step over the agents (the O(N) work matters at the paper's
 * N = 50): acceleration at t_k, the predicted state, its history slot, and the long pairs' sum
 * at t_{k+1} from the block. uni: every agent has the coupling of agent 0 (c_self[0], c_d[0]);
 * F: the repulsion at t_k or NULL; nk, W: the noise and its increments. Inlined into each call
 * with its constants. Stochastic Heun: the predicted velocity gets the increment once,
 * v~ = v + dt a + sqrt(2D) dW (or + sqrt(2D) dW J v for the heading). */
static inline __attribute__((always_inline)) void
predictor(ds_swarm *s, const double *blk, size_t head, const int uni, const double alpha,
          const double beta, const double *F, const int nk, const double *W) {
    const size_t n = s->n, L = s->pairs.L, stride = 4 * L;
    const double dt = s->p.dt, cs0 = s->c_self[0], cd0 = s->c_d[0];
    const double *restrict cs = s->c_self, *restrict cd = s->c_d;
    double *restrict r = s->r, *restrict v = s->v, *restrict acc = s->acc;
    double *restrict rp = s->rp, *restrict vp = s->vp, *restrict Dp = s->Dp;
    const double *restrict D = s->D;
    double *restrict hist = s->hist;
    for (size_t q = 0; q < n; q++) {
        const double csq = uni ? cs0 : cs[q], cdq = uni ? cd0 : cd[q];
        double vx = v[2 * q], vy = v[2 * q + 1];
        double prop = alpha - beta * (vx * vx + vy * vy); /* alpha = beta = 1: 1 - |v|^2 */
        double ax = prop * vx - csq * r[2 * q] + cdq * D[2 * q];
        double ay = prop * vy - csq * r[2 * q + 1] + cdq * D[2 * q + 1];
        if (F) {
            ax += F[2 * q];
            ay += F[2 * q + 1];
        }
        acc[2 * q] = ax;
        acc[2 * q + 1] = ay;
        double px = r[2 * q] + dt * vx, py = r[2 * q + 1] + dt * vy;
        rp[2 * q] = px;
        rp[2 * q + 1] = py;
        double nvx = vx + dt * ax, nvy = vy + dt * ay;
        if (nk == NOISE_VEL) {
            nvx += W[2 * q];
            nvy += W[2 * q + 1];
        } else if (nk == NOISE_HEAD) {
            nvx -= W[q] * vy;
            nvy += W[q] * vx;
        }
        vp[2 * q] = nvx;
        vp[2 * q + 1] = nvy;
        double *h = hist + q * stride;
        h[2 * head] = h[2 * (head + L)] = px;
        h[2 * head + 1] = h[2 * (head + L) + 1] = py;
        Dp[2 * q] = blk[2 * DS__BLOCK * q];
        Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
    }
}

/* The corrector half: the committed state at t_{k+1} and its history slot; returns whether it
 * is finite. Parameters as predictor's (F: the repulsion at the predicted positions). The noise
 * enters with the same increment: v + dt/2 (a + a~) + sqrt(2D) dW, or for the heading (the
 * Stratonovich trapezoid) + sqrt(2D) dW J (v + v~) / 2. */
static inline __attribute__((always_inline)) int corrector(ds_swarm *s, size_t head, const int uni,
                                                           const double alpha, const double beta,
                                                           const double *F, const int nk,
                                                           const double *W) {
    const size_t n = s->n, L = s->pairs.L, stride = 4 * L;
    const double dt = s->p.dt, cs0 = s->c_self[0], cd0 = s->c_d[0];
    const double *restrict cs = s->c_self, *restrict cd = s->c_d;
    double *restrict r = s->r, *restrict v = s->v;
    const double *restrict acc = s->acc, *restrict rp = s->rp, *restrict vp = s->vp;
    const double *restrict Dp = s->Dp;
    double *restrict hist = s->hist;
    int finite = 1;
    for (size_t q = 0; q < n; q++) {
        const double csq = uni ? cs0 : cs[q], cdq = uni ? cd0 : cd[q];
        double vx = vp[2 * q], vy = vp[2 * q + 1];
        double prop = alpha - beta * (vx * vx + vy * vy); /* alpha = beta = 1: 1 - |v|^2 */
        double ax = prop * vx - csq * rp[2 * q] + cdq * Dp[2 * q];
        double ay = prop * vy - csq * rp[2 * q + 1] + cdq * Dp[2 * q + 1];
        if (F) {
            ax += F[2 * q];
            ay += F[2 * q + 1];
        }
        /* Locals, so nothing is reloaded from memory the compiler cannot prove unaliased. */
        const double nrx = r[2 * q] + 0.5 * dt * (v[2 * q] + vx);
        const double nry = r[2 * q + 1] + 0.5 * dt * (v[2 * q + 1] + vy);
        double nvx = v[2 * q] + 0.5 * dt * (acc[2 * q] + ax);
        double nvy = v[2 * q + 1] + 0.5 * dt * (acc[2 * q + 1] + ay);
        if (nk == NOISE_VEL) {
            nvx += W[2 * q];
            nvy += W[2 * q + 1];
        } else if (nk == NOISE_HEAD) {
            nvx -= W[q] * (0.5 * (v[2 * q + 1] + vy));
            nvy += W[q] * (0.5 * (v[2 * q] + vx));
        }
        r[2 * q] = nrx;
        r[2 * q + 1] = nry;
        v[2 * q] = nvx;
        v[2 * q + 1] = nvy;
        double *h = hist + q * stride;
        h[2 * head] = h[2 * (head + L)] = nrx;
        h[2 * head + 1] = h[2 * (head + L) + 1] = nry;
        finite &= isfinite(nrx + nry + nvx + nvy);
    }
    return finite;
}

/* The long pairs' sums of the block holding index k + 1, computed at its start from committed
 * history (internal.h); after a restart inside a block they are recomputed from the same ring
 * slots, so the bits are those of an uninterrupted run. Not with a finite signal speed, whose
 * kernel sums every link at every step. */
static ds_status block_start(ds_swarm *s, uint64_t kb) {
    if (s->block_k == kb || s->sig)
        return DS_OK;
    int skip = 0; /* time-varying delays: the links that switch in this block (switching.h) */
    ds_status st = s->tv ? ds__tv_block(s->tv, &s->pairs, s->k, s->p.threads, &skip) : DS_OK;
    if (st != DS_OK)
        return st;
    if (!skip)
        long_sums(s, (size_t)((kb + 1) % s->pairs.L));
    if (s->pairs.split && (st = s->pairs.split->status) != DS_OK) {
        s->pairs.split->status = DS_OK; /* reported once; the next step computes the block again */
        return st;
    }
    s->block_k = kb;
    return DS_OK;
}

/* The two half steps with their constants: the paper's model (one coupling for every agent,
 * (1 - |v|^2) v, no repulsion, no noise) gets loops compiled for it, with its constants in
 * registers: the same values, so the same bits as the general loops, about 10% less time per
 * step at N = 50; the general loops once per noise kind. */
static void predict(ds_swarm *s, const double *blk, size_t head, int paper, const double *F,
                    int nk) {
    const double *W = s->dw, al = s->p.alpha, be = s->p.beta;
    if (paper)
        predictor(s, blk, head, 1, 1.0, 1.0, NULL, NOISE_OFF, NULL);
    else if (nk == NOISE_VEL)
        predictor(s, blk, head, 0, al, be, F, NOISE_VEL, W);
    else if (nk == NOISE_HEAD)
        predictor(s, blk, head, 0, al, be, F, NOISE_HEAD, W);
    else
        predictor(s, blk, head, 0, al, be, F, NOISE_OFF, NULL);
}

static int correct(ds_swarm *s, size_t head, int paper, const double *F, int nk) {
    const double *W = s->dw, al = s->p.alpha, be = s->p.beta;
    if (paper)
        return corrector(s, head, 1, 1.0, 1.0, NULL, NOISE_OFF, NULL);
    if (nk == NOISE_VEL)
        return corrector(s, head, 0, al, be, F, NOISE_VEL, W);
    if (nk == NOISE_HEAD)
        return corrector(s, head, 0, al, be, F, NOISE_HEAD, W);
    return corrector(s, head, 0, al, be, F, NOISE_OFF, NULL);
}

/*
 * The fused step: predictor and corrector of each agent in one pass, its predicted state in
 * registers (no acc, rp, vp arrays and no predicted ring write). Valid when the corrector's sum
 * Dp needs no predicted position: no pair with m = 0 (whose node 0 reads index k + 1), no
 * time-varying delays, no finite signal speed and no repulsion (which couples the predicted
 * positions of all agents). Then Dp is the block's long sums plus the short pairs' terms, which
 * read only committed indices and so are summed before the pass, exactly as sum_next would after
 * the predictor. heun.c computes every value by the same operations, in the same order, as
 * predictor and corrector, in vector registers, so the bits are those of the two passes
 * (test_swarm compares them). A build without a vector path for it keeps the two passes (a
 * plain C loop of both halves measured slower than they are: the compiler keeps it scalar).
 */

int ds__swarm_force_step(int path) {
    if (path < -1 || path > DS__STEP_FUSED_AVX512 ||
        (path > DS__STEP_TWO_PASS && !ds__heun_available()) ||
        (path == DS__STEP_FUSED_AVX2 && !ds__heun_isa_supported(DS__ISA_AVX2)) ||
        (path == DS__STEP_FUSED_AVX512 && !ds__heun_isa_supported(DS__ISA_AVX512)))
        return 0;
    step_path = path;
    return 1;
}

/* Whether the step may fuse its two passes (the conditions above). */
static int can_fuse(const ds_swarm *s) {
    /* Automatic: with AVX2 or AVX-512 only; the SSE2 pass (one agent per iteration) measured 7%
     * slower than the two passes at N = 50, so it runs only when forced (the tests). */
    int fuse = step_path >= 0 ? step_path != DS__STEP_TWO_PASS
                              : ds__heun_available() && ds__heun_isa() != DS__ISA_SCALAR;
    return fuse && !s->frep && !s->sig && !s->tv && !s->pairs.nzero;
}

/* The instruction set of the fused step and the window's sums: the forced path's, or the best. */
static int step_isa(void) {
    return step_path == DS__STEP_FUSED_SSE2     ? DS__ISA_SCALAR
           : step_path == DS__STEP_FUSED_AVX2   ? DS__ISA_AVX2
           : step_path == DS__STEP_FUSED_AVX512 ? DS__ISA_AVX512
                                                : ds__heun_isa();
}

/* The fused step (heun.c) on the swarm's arrays. */
static int fused(ds_swarm *s, const double *blk, size_t head, int nk) {
    ds__heun h = {.n = s->n,
                  .L = s->pairs.L,
                  .head = head,
                  .dt = s->p.dt,
                  .alpha = s->p.alpha,
                  .beta = s->p.beta,
                  .cs0 = s->c_self[0],
                  .cd0 = s->c_d[0],
                  .cs = s->uniform ? NULL : s->c_self,
                  .cd = s->uniform ? NULL : s->c_d,
                  .D = s->D,
                  .blk = blk,
                  .W = nk == NOISE_OFF ? NULL : s->dw,
                  .r = s->r,
                  .v = s->v,
                  .Dp = s->Dp,
                  .hist = s->hist,
                  .nk = nk == NOISE_VEL    ? DS__HEUN_NOISE_VEL
                        : nk == NOISE_HEAD ? DS__HEUN_NOISE_HEAD
                                           : DS__HEUN_NOISE_OFF};
    return ds__heun_fused(&h, step_isa());
}

/* The rest of the delayed sum at t_{k+1} (slot head) into Dp after the predictor: the short
 * pairs' terms and the time-varying delays' (the long ones came from the block), or, with a
 * finite signal speed, the whole sum with the receivers at the predicted positions
 * (signal_speed.h; a failure leaves the state and the iterations' starts as they were). */
static ds_status sum_next(ds_swarm *s, size_t head) {
    if (s->sig) {
        ds_status st = ds__signal_sum(s->sig, s->rp, s->hist, head, s->Dp, s->sig_s, s->sig_s2, 0,
                                      s->p.threads);
        if (st != DS_OK)
            return st;
        double *t = s->sig_s; /* the solved delays become the next step's starts */
        s->sig_s = s->sig_s2;
        s->sig_s2 = t;
        return DS_OK;
    }
    ds__pairs_short(&s->pairs, s->hist, head, s->Dp, s->p.threads);
    if (s->tv)
        ds__tv_step(s->tv, &s->pairs, s->hist, head, s->k, s->Dp, s->p.threads);
    return DS_OK;
}

/* The pairs with m = 0 read index k + 1 in the sum at t_{k+1}, predicted then: their node-0 term
 * is corrected to the committed positions (swarm.c's header). The list is sorted by receiver:
 * each receiver's corrections are summed in registers and added once (a chain through memory
 * would cost a store-forwarding delay per entry). */
static void zero_correction(ds_swarm *s) {
    const double *restrict r = s->r, *restrict rp = s->rp;
    double *restrict Dp = s->Dp;
    for (size_t e = 0; e < s->pairs.nzero;) {
        const size_t i = s->pairs.zero_recv[e];
        double cx = 0.0, cy = 0.0;
        do {
            size_t j = s->pairs.zero_src[e];
            double w = s->pairs.zero_w[e];
            cx += w * (r[2 * j] - rp[2 * j]);
            cy += w * (r[2 * j + 1] - rp[2 * j + 1]);
        } while (++e < s->pairs.nzero && s->pairs.zero_recv[e] == i);
        Dp[2 * i] += cx;
        Dp[2 * i + 1] += cy;
    }
}

ds_status ds_swarm_step(ds_swarm *s) {
    if (!s)
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    const size_t L = s->pairs.L;
    const uint64_t kb = s->k - s->k % DS__BLOCK;
    ds_status st = block_start(s, kb);
    if (st != DS_OK)
        return st;
    const double *blk = s->pairs.block + 2 * (size_t)(s->k - kb);
    const size_t head = (size_t)((s->k + 1) % L);
    /* Without repulsion or noise nothing is computed or added (the paper's bits and cost). */
    const double *F = s->frep;
    if (F)
        repulsion_at(s, s->r, s->hist, (size_t)(s->k % L));
    const int nk = !s->dw                                ? NOISE_OFF
                   : s->p.noise_kind == DS_NOISE_HEADING ? NOISE_HEAD
                                                         : NOISE_VEL;
    if (s->dw)
        ds__noise_fill(s, s->k, s->dw);
    const int paper = s->uniform && !F && !s->dw && s->p.alpha == 1.0 && s->p.beta == 1.0;
    int finite;
    if (can_fuse(s)) {
        if (s->pairs.nshort) { /* committed indices only (heun_fused) */
            for (size_t q = 0; q < s->n; q++) {
                s->Dp[2 * q] = blk[2 * DS__BLOCK * q];
                s->Dp[2 * q + 1] = blk[2 * DS__BLOCK * q + 1];
            }
            ds__pairs_short(&s->pairs, s->hist, head, s->Dp, s->p.threads);
            blk = NULL;
        }
        finite = fused(s, blk, head, nk);
    } else {
        predict(s, blk, head, paper, F, nk);
        if ((st = sum_next(s, head)) != DS_OK)
            return st;
        if (F)
            repulsion_at(s, s->rp, s->hist, head);
        finite = correct(s, head, paper, F, nk);
        if (!s->sig)
            zero_correction(s);
    }
    if (s->tv) /* switches taking effect at index k + 1 (switching.h) */
        ds__tv_after(s->tv, &s->pairs, s->hist, head, s->k, s->Dp);
    double *Dp = s->Dp; /* the two sums swap roles: the corrector's becomes the next predictor's */
    s->Dp = s->D;
    s->D = Dp;
    s->k++;
    if (!finite) {
        s->stop = DS_STOP_DIVERGED;
        return DS_OK;
    }
    window_update(s);
    return DS_OK;
}

ds_status ds_swarm_integrate(ds_swarm *s, double t_end, ds_step_fn on_step, void *ctx,
                             ds_stop_reason *reason) {
    /* Compared in floating point before the conversion, which would be undefined for an
     * absurd ratio; DS_MAX_STEPS converts exactly. */
    if (!s || !isfinite(t_end) || t_end < 0.0 || !(floor(t_end / s->p.dt + 0.5) <= DS_MAX_STEPS))
        return DS_ERR_INVALID;
    if (s->stop == DS_STOP_DIVERGED)
        return DS_ERR_STATE;
    const uint64_t k_end = (uint64_t)floor(t_end / s->p.dt + 0.5);
    if (k_end < s->k)
        return DS_ERR_INVALID; /* t_end lies before now by more than dt / 2 */
    if (!s->window_resolved || s->window_pending) {
        /* The automatic window; refused, with nothing changed, when it starts before now. */
        ds_status st = window_change(s, 0.8 * t_end, t_end);
        if (st != DS_OK)
            return st;
    }
    s->stop = DS_STOP_NONE;
    while (s->k < k_end) {
        ds_status st = ds_swarm_step(s);
        if (st != DS_OK)
            return st;
        if (s->stop == DS_STOP_DIVERGED)
            break;
        if (on_step && on_step(ctx, s)) {
            s->stop = DS_STOP_INTERRUPTED;
            break;
        }
    }
    if (s->stop == DS_STOP_NONE)
        s->stop = DS_STOP_FINISHED;
    if (reason)
        *reason = s->stop;
    return DS_OK;
}

size_t ds_swarm_n(const ds_swarm *s) {
    return s->n;
}

double ds_swarm_time(const ds_swarm *s) {
    return (double)s->k * s->p.dt;
}

uint64_t ds_swarm_step_count(const ds_swarm *s) {
    return s->k;
}

const ds_params *ds_swarm_params(const ds_swarm *s) {
    return &s->p;
}

ds_stop_reason ds_swarm_stop_reason(const ds_swarm *s) {
    return s->stop;
}

void ds_swarm_positions(const ds_swarm *s, double *out) {
    memcpy(out, s->r, s->n * 2 * sizeof *out);
}

void ds_swarm_velocities(const ds_swarm *s, double *out) {
    memcpy(out, s->v, s->n * 2 * sizeof *out);
}

double ds_swarm_delay(const ds_swarm *s, size_t i, size_t j) {
    if (i == j || i >= s->n || j >= s->n)
        return 0.0;
    tau_ctx tc = {.p = &s->p, .matrix = s->delay_matrix};
    return tau_of(&tc, i, j);
}

double ds_swarm_delay_mean(const ds_swarm *s) {
    return s->delay_mean;
}

double ds_swarm_in_degree(const ds_swarm *s, size_t i) {
    if (!s || i >= s->n)
        return 0.0;
    return s->degree ? s->degree[i] : (double)(s->n - 1);
}

size_t ds_swarm_links(const ds_swarm *s) {
    if (!s)
        return 0;
    return s->degree ? s->nlinks : s->n * (s->n - 1);
}

/* Without the counts of ds_observables, the window's sums in vector registers (heun.c). */
static void observe_fast(const ds_swarm *s, double o[NOBS]) {
    const double n = (double)s->n;
    double m[9];
    ds__heun_observe(s->n, s->r, s->v, step_isa(), m);
    o[OBS_DIST] = m[4] / n;
    o[OBS_SPEED] = hypot(m[2], m[3]);
    o[OBS_VX] = m[2];
    o[OBS_VY] = m[3];
    o[OBS_POL] = hypot(m[7], m[8]) / n;
    o[OBS_ANG] = m[6] / n;
    o[OBS_MSPEED] = m[5] / n;
}

static void observe_vec(const ds_swarm *s, double o[NOBS], ds_observables *full) {
    const size_t n = s->n;
    const double *r = s->r, *v = s->v;
    if (!full && step_path != DS__STEP_TWO_PASS && ds__heun_available()) {
        observe_fast(s, o);
        return;
    }
    double cx = 0, cy = 0, vx = 0, vy = 0;
    for (size_t i = 0; i < n; i++) {
        cx += r[2 * i];
        cy += r[2 * i + 1];
        vx += v[2 * i];
        vy += v[2 * i + 1];
    }
    cx /= (double)n;
    cy /= (double)n;
    vx /= (double)n;
    vy /= (double)n;
    double dist = 0, ang = 0, speed = 0, hx = 0, hy = 0;
    size_t ccw = 0, cw = 0;
    for (size_t i = 0; i < n; i++) {
        double dx = r[2 * i] - cx, dy = r[2 * i + 1] - cy;
        double ux = v[2 * i] - vx, uy = v[2 * i + 1] - vy;
        double sp = sqrt(v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1]);
        double cross = dx * uy - dy * ux;
        dist += sqrt(dx * dx + dy * dy);
        ang += cross;
        speed += sp;
        if (sp > 0.0) {
            hx += v[2 * i] / sp;
            hy += v[2 * i + 1] / sp;
        }
        ccw += cross > 0.0;
        cw += cross < 0.0;
    }
    o[OBS_DIST] = dist / (double)n;
    o[OBS_SPEED] = hypot(vx, vy);
    o[OBS_VX] = vx;
    o[OBS_VY] = vy;
    o[OBS_POL] = hypot(hx, hy) / (double)n;
    o[OBS_ANG] = ang / (double)n;
    o[OBS_MSPEED] = speed / (double)n;
    if (full) {
        full->time = ds_swarm_time(s);
        full->com[0] = cx;
        full->com[1] = cy;
        full->com_vel[0] = vx;
        full->com_vel[1] = vy;
        full->mean_distance = o[OBS_DIST];
        full->polarization = o[OBS_POL];
        full->angular_momentum = o[OBS_ANG];
        full->mean_speed = o[OBS_MSPEED];
        full->n_ccw = ccw;
        full->n_cw = cw;
    }
}

void ds_swarm_observe(const ds_swarm *s, ds_observables *out) {
    double o[NOBS];
    observe_vec(s, o, out);
}

ds_state ds_classify(const ds_summary *sm, double a, const ds_classify_params *cp) {
    ds_classify_params def = ds_classify_params_default();
    if (!cp)
        cp = &def;
    if (!sm || !isfinite(sm->mean_distance) || !isfinite(sm->com_speed) || !(a > 0.0))
        return DS_STATE_UNCLASSIFIED;
    if (sm->mean_speed < cp->speed_tol)
        return DS_STATE_STATIONARY;
    double vbar = hypot(sm->com_vel_mean[0], sm->com_vel_mean[1]);
    if (sm->com_speed >= cp->speed_tol && vbar >= cp->alignment * sm->com_speed)
        return DS_STATE_TRANSLATING;
    if (sm->mean_distance >= cp->ring_fraction / sqrt(a))
        return DS_STATE_RING;
    if (sm->com_speed >= cp->speed_tol)
        return DS_STATE_ROTATING;
    return DS_STATE_UNCLASSIFIED;
}

ds_status ds_swarm_summary(const ds_swarm *s, const ds_classify_params *cp, ds_summary *out) {
    if (!s || !out)
        return DS_ERR_INVALID;
    if (!s->window_resolved)
        return DS_ERR_STATE;
    memset(out, 0, sizeof *out);
    out->t1 = s->w1;
    out->t2 = s->w2;
    out->samples = s->samples;
    double o[NOBS];
    if (s->covered > 0.0) {
        for (int q = 0; q < NOBS; q++)
            o[q] = s->integral[q] / s->covered;
    } else {
        /* Empty window (t1 == t2, or the run stopped before t1): the instantaneous values. */
        observe_vec(s, o, NULL);
    }
    out->mean_distance = o[OBS_DIST];
    out->com_speed = o[OBS_SPEED];
    out->com_vel_mean[0] = o[OBS_VX];
    out->com_vel_mean[1] = o[OBS_VY];
    out->polarization = o[OBS_POL];
    out->angular_momentum = o[OBS_ANG];
    out->mean_speed = o[OBS_MSPEED];
    out->ring_time = s->regime_time[DS__REGIME_RING - 1];
    out->compact_time = s->regime_time[DS__REGIME_COMPACT - 1];
    out->ring_exits = s->regime_exits[DS__REGIME_RING - 1];
    out->compact_exits = s->regime_exits[DS__REGIME_COMPACT - 1];
    out->state = s->stop == DS_STOP_DIVERGED ? DS_STATE_UNCLASSIFIED : ds_classify(out, s->p.a, cp);
    return DS_OK;
}

ds_status ds_swarm_create(const ds_params *p, ds_swarm **out) {
    return create(p, NULL, out);
}

ds_status ds_swarm_create_split(const ds_params *p, int rank, int size, ds_split_fn fn,
                                ds_split_gather_fn gather, void *ctx, ds_swarm **out) {
    const split_req sr = {rank, size, fn, gather, ctx};
    if (!out)
        return DS_ERR_INVALID;
    *out = NULL;
    if (size < 1 || rank < 0 || rank >= size || (size > 1 && !fn))
        return DS_ERR_INVALID;
    return create(p, &sr, out);
}

ds_status ds_swarm_set_threads(ds_swarm *s, int threads) {
    if (!s || threads < 0 || threads > DS_MAX_THREADS)
        return DS_ERR_INVALID;
    /* Regenerated stencils' buffers, a streamed fold's. */
    ds_status st = ds__pairs_regen_reserve(&s->pairs, threads);
    if (st == DS_OK)
        st = ds__pairs_partial_reserve(&s->pairs, threads);
    if (st == DS_OK)
        s->p.threads = threads;
    return st;
}
