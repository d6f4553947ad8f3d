/*
 * delayswarm_ensemble.h - ensembles of runs (sweeps): the records of one run and of one parameter
 * point, the HDF5 results file, and which figures of the Monte Carlo experiment (Fig. 2) a sweep
 * calls for (delayswarm_figures.h draws them).
 *
 * Included by delayswarm.h (its conventions hold here: every function returns a ds_status unless
 * it cannot fail; nothing prints, exits or aborts).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_ENSEMBLE_H
#define DELAYSWARM_ENSEMBLE_H

#include "delayswarm_model.h"
#include "delayswarm_analysis.h"
#include "delayswarm_io.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- the sweep engine */

/*
 * A sweep runs every combination of the axis values (N, a, mu, sigma, then the extra axes) times
 * K initial conditions times R delay realisations. The plan: run k has point k / (K R), initial
 * condition c = (k % (K R)) / R and realisation r = k % R; points enumerate the axes with sigma
 * fastest, then mu, a, N, then the extra axes in the order given (axes[0] just slower than N, the
 * last one slowest); realisation r uses delay seed delay_seed + r and initial condition c the
 * seed seed + c at every point (seed + k with per_run_initial, which needs K = 1). With K = 1 the
 * plan is that of format 3. Every run is a pure function of its parameters and seeds: a sweep's run
 * is bit for bit the ds_swarm run of the same ds_params (ds_sweep_run_params), whatever the
 * threads, shards or MPI ranks. Without extra axes the plan is that of format 2.
 *
 * The parameters of run k (ds_sweep_run_params), in this order:
 *   1. spec.model, every field (the delay law, asymmetric_draws, alpha, beta, repulsion, its
 *      length and delayed flag, history, allow_asymmetric, and whatever ds_params gains);
 *   2. from the spec itself, replacing model's: n, a (the N and a axes), delay.lower and
 *      delay.upper (delay_min, delay_max), dt, box, seed, delay_seed (+ r), window_t1/t2 (the
 *      resolved window), max_memory, threads = 1;
 *   3. the extra axes, each setting its ds_params field to the point's value;
 *   4. mu and sigma: for the Gaussian law delay.mu and delay.sigma; for any other law the law
 *      moved to mean mu and standard deviation sigma (ds_delay_dist_with_moments; an axis with
 *      no values keeps the law's own mean or sd, and one law with both axes empty is used as
 *      it is). The mu and sigma axes may be empty (count 0): the Gaussian then keeps
 *      model.delay.mu / sigma. The records' mu and sigma are the values used (the law's own
 *      mean and sd where the axis is empty and the law is not the Gaussian).
 * spec.model's pointers other than an empirical law's samples must be NULL (no delay matrix,
 * initial state or history callback: they belong to one N); the samples are copied.
 *
 * The signature (16 hex digits) is a hash of a canonical binary serialisation of every resolved
 * parameter, in the order of ds_sweep_param (each axis value, R, dt, t_end, the window, box,
 * delay bounds, both seeds, the initial mode, the classification thresholds and
 * DS_SWEEP_FORMAT_VERSION), then the extra axes (name and values), then every row of the
 * parameter table of ds_params (the one list behind the H5MD and JSON parameters) that
 * applies to the law and is not set by steps 2-4, by name, then an empirical law's samples.
 * The shard, max_memory and the model's stencils (stored or regenerated: the same bits) are
 * not in it: shards of one sweep merge. Results files (group
 * /sweep) and journals (header) store the parameters themselves, so that a mismatch is refused
 * naming the first differing parameter, not only a different hash.
 *
 * Durability: ds_sweep_open creates OUTPUT.journal atomically (header written to
 * OUTPUT.journal.tmp, fsync, rename), and ds_sweep_record appends one checksummed line per run
 * with fsync before returning, so a sweep killed at any moment loses only the runs in flight.
 * docs/sweeps.md describes the journal's format.
 *
 * Threads: a ds_sweep may be read from many threads at once (ds_sweep_run_params,
 * ds_sweep_run_one); the calls that change it (ds_sweep_open, ds_sweep_record, ds_sweep_run, the
 * writers) are for one thread at a time.
 */

/* Bumped on any change of the plan, the signature's serialisation or the journal's format, or of
 * the runs' results for the same signature.
 * 3: the model's parameters (spec.model), extra axes, empty mu/sigma axes.
 * 5: the delay draws' normal quantile (AS 241, issue 29): the Gaussian and log-normal delays of
 *    a version-4 journal or shard differ in their last bits, so they are not resumed or merged.
 * 6: the log-normal's draws through the library's own exp (up to 1 ulp from libm's), the gamma's
 *    through its interpolated quantile (within 1e-13 relative; issue 29): a version-5 journal or
 *    shard with those laws would continue with other delays.
 * 7: the mixture's draws by composition, the log-normal's exp summed in Estrin's order (issue 29):
 *    a version-6 journal or shard with those laws would continue with other delays.
 * 8: the switching delays' redraws through the static draws' mapping (the mixture's by
 *    composition, the gamma's by its interpolated quantile) instead of the exact quantile: a
 *    version-7 journal or shard with switching and those laws would continue with other delays. */
#define DS_SWEEP_FORMAT_VERSION 8
/* Largest number of runs of one sweep (the plan keeps one record per run in memory). */
#define DS_SWEEP_MAX_RUNS 1000000000ull

/* An extra axis: `param` names a numeric row of the parameter table of ds_params (a double,
 * or a size_t / int / uint64_t field whose values must then be whole numbers in its range):
 * "alpha", "beta", "repulsion", "repulsion_length", "repulsion_delayed", "asymmetric_draws",
 * a law's own parameter ("lo", "shape", "w", ...: only for that law), "dt", "box", "delay_min",
 * "delay_max", ... (ds_sweep_axis_param lists them). Refused: N, a, mu and sigma (they have
 * their own axes), the plan's own fields (seed, delay_seed, the window, threads, max_memory,
 * stencils),
 * nsamples, enumerations (delay_kind, history). Borrowed; copied by ds_sweep_create. */
typedef struct {
    const char *param;
    const double *values;
    size_t count; /* >= 1 */
} ds_sweep_axis;

/* The k-th name an extra axis may take (k = 0, 1, ... until NULL), with in *kinds (if not NULL)
 * the delay kinds it belongs to as bits 1 << ds_delay_kind (0: every law). */
DS_API const char *ds_sweep_axis_param(size_t k, unsigned *kinds);

typedef struct {
    const double *agents; /* N values: whole numbers >= 2 (borrowed; copied by ds_sweep_create) */
    size_t n_agents;
    const double *coupling; /* a values >= 0 */
    size_t n_coupling;
    const double *mu; /* tau_0 values (the mean for laws other than the Gaussian); count 0:
                         the model's own (see above) */
    size_t n_mu;
    const double *sigma; /* tau_1 values >= 0 (the standard deviation for other laws); count 0:
                            the model's own */
    size_t n_sigma;
    uint64_t realizations; /* R >= 1; default 100 */
    uint64_t ics;          /* K >= 1 initial conditions per point, each paired with every
                              realisation (seeds seed .. seed + K - 1); default 1 */
    uint64_t seed;         /* initial-condition seed; default 1 */
    uint64_t delay_seed;   /* delay seed of realisation 0; default 1 */
    int per_run_initial;   /* 0 (default): every run the initial condition of seed; 1: seed + k */
    double box, dt, t_end; /* defaults 1, 0.01, 300 */
    double window_t1, window_t2; /* default both negative: the last 20% of [0, t_end] */
    double delay_min, delay_max; /* truncation; default 0, +inf */
    ds_classify_params classify; /* default ds_classify_params_default() */
    size_t max_memory; /* bytes one run may use; 0 (default) = physical memory; not signed */
    ds_params model;   /* every run's model (the plan above says which fields the spec sets
                          instead); default ds_params_default(), the paper's model */
    const ds_sweep_axis *axes; /* extra axes, outermost; default none */
    size_t n_axes;
} ds_sweep_spec;

/* The defaults above, with every axis empty (ds_sweep_create needs at least one value of N and
 * a each). */
DS_API ds_sweep_spec ds_sweep_spec_default(void);

/* The resolved parameters, in the order the signature serialises them and merge compares them. */
typedef enum {
    DS_SWEEP_P_VERSION = 0,   /* "format_version" */
    DS_SWEEP_P_AGENTS,        /* "N" */
    DS_SWEEP_P_COUPLING,      /* "a" */
    DS_SWEEP_P_MU,            /* "mu" */
    DS_SWEEP_P_SIGMA,         /* "sigma" */
    DS_SWEEP_P_REALIZATIONS,  /* "R" */
    DS_SWEEP_P_DT,            /* "dt" */
    DS_SWEEP_P_T_END,         /* "t_end" */
    DS_SWEEP_P_WINDOW_T1,     /* "window_t1" */
    DS_SWEEP_P_WINDOW_T2,     /* "window_t2" */
    DS_SWEEP_P_BOX,           /* "box" */
    DS_SWEEP_P_DELAY_MIN,     /* "delay_min" */
    DS_SWEEP_P_DELAY_MAX,     /* "delay_max" */
    DS_SWEEP_P_SEED,          /* "seed" */
    DS_SWEEP_P_DELAY_SEED,    /* "delay_seed" */
    DS_SWEEP_P_INITIAL_MODE,  /* "initial_mode": 0 fixed, 1 per-run */
    DS_SWEEP_P_RING_FRACTION, /* "ring_fraction" */
    DS_SWEEP_P_SPEED_TOL,     /* "speed_tol" */
    DS_SWEEP_P_ALIGNMENT,     /* "alignment" */
    DS_SWEEP_P_ICS,           /* "ics": initial conditions per point */
    DS_SWEEP_P_COUNT,
    DS_SWEEP_P_MAX_MEMORY = DS_SWEEP_P_COUNT, /* a check's field only: not a signed parameter */
    DS_SWEEP_P_NONE,
    DS_SWEEP_P_AXIS, /* "axes": an extra axis (the message or difference names it) */
    DS_SWEEP_P_MODEL /* "model": a parameter of spec.model, named by the message or
                        difference (ds_sweep_error.model gives its ds_param_id) */
} ds_sweep_param;

/* The parameter's name in files and messages ("N", "dt", "axes", "model", ...; "parameters" if
 * unknown). */
DS_API const char *ds_sweep_param_name(ds_sweep_param p);

/* The first difference between two specs, both values formatted (%.17g, integers, a law's
 * name, a list element "sigma[3]" or "repulsion[2]", the list lengths "the length of sigma",
 * an extra axis's name "axis 1", their number "the number of axes"), in the order of the
 * signature. param is DS_SWEEP_P_AXIS for an extra axis, DS_SWEEP_P_MODEL for a model
 * parameter ("alpha", "delay_kind", "samples[3]"). */
typedef struct {
    ds_sweep_param param;
    char name[48]; /* "dt", "sigma[3]", "the length of sigma", "alpha", "repulsion[2]" */
    char a[64];    /* its value in the first spec */
    char b[64];    /* in the second */
} ds_sweep_difference;

/* 0 if the two specs resolve to the same sweep (every signed parameter equal; windows compared
 * resolved), else 1 with the first differing parameter in *d (if not NULL). */
DS_API int ds_sweep_spec_diff(const ds_sweep_spec *a, const ds_sweep_spec *b,
                              ds_sweep_difference *d);

typedef struct ds_sweep ds_sweep; /* opaque: a resolved spec, its plan and its finished runs */

/* Copies and resolves spec (the default window becomes explicit), then checks it: every axis
 * non-empty, the total number of runs (product of the axis lengths times R) at most
 * DS_SWEEP_MAX_RUNS, computed without overflow, every point a valid run (ds_params_check_run) and
 * its memory estimate within max_memory (or the physical memory). DS_ERR_INVALID (DS_ERR_TOO_BIG
 * for memory) with the parameter in *field and a reason in msg that does not repeat its name;
 * DS_ERR_NOMEM. */
DS_API ds_status ds_sweep_create(const ds_sweep_spec *spec, ds_sweep **out, ds_sweep_param *field,
                                 char *msg, size_t msg_len);
/* What ds_sweep_create_ex reports about a refused spec. */
typedef struct {
    ds_sweep_param field; /* as ds_sweep_create's *field */
    ds_param_id model;    /* DS_SWEEP_P_MODEL: the ds_params field (ds_params_check_field's id);
                             DS_PARAM_NONE otherwise */
    size_t axis;          /* DS_SWEEP_P_AXIS: the index into spec->axes */
    char msg[512];        /* the reason; for an extra axis it starts with its name
                             ("alpha: value -1: must be ...") */
} ds_sweep_error;
/* ds_sweep_create with the refusal in *err (may be NULL). Extra axes are refused
 * (DS_SWEEP_P_AXIS) when the name is unknown, not numeric, given twice, N/a/mu/sigma, another
 * law's parameter or the plan's own, when a value is not finite or not a whole number of an
 * integer field, when a point is invalid because of the axis's value, and when the axis has no
 * effect (the mu and sigma axes set what it varies). */
DS_API ds_status ds_sweep_create_ex(const ds_sweep_spec *spec, ds_sweep **out, ds_sweep_error *err);
/* Closes the journal (leaving it on disk) and frees. */
DS_API void ds_sweep_free(ds_sweep *sw);
/* The resolved spec (pointers into sw, valid until ds_sweep_free). */
DS_API const ds_sweep_spec *ds_sweep_get_spec(const ds_sweep *sw);
DS_API uint64_t ds_sweep_total_runs(const ds_sweep *sw);
DS_API uint64_t ds_sweep_points(const ds_sweep *sw);
DS_API const char *ds_sweep_signature(const ds_sweep *sw); /* 16 lower-case hex digits */

/* The parameters of run `run` (threads 1) and its record with the plan's fields filled
 * (run, point, realization, n, a, mu, sigma, seed, delay_seed; the rest zero). DS_ERR_INVALID if
 * run >= total. */
DS_API ds_status ds_sweep_run_params(const ds_sweep *sw, uint64_t run, ds_params *p,
                                     ds_run_record *rec);
/* The extra axes' values of point `point` (spec order) into values[0 .. n_axes - 1]: what the
 * CSVs' last columns and /sweep/axis_values hold. DS_ERR_INVALID if point >= points. */
DS_API ds_status ds_sweep_axis_values(const ds_sweep *sw, uint64_t point, double *values);
/* Performs run `run` with `threads` threads inside it (results do not depend on it), stepping
 * with on_step (may be NULL; nonzero interrupts). DS_OK with *rec complete, whose stop_reason is
 * DS_STOP_FINISHED or DS_STOP_DIVERGED, or DS_STOP_INTERRUPTED (then not a result: do not record
 * it); ds_swarm_create's status otherwise. */
DS_API ds_status ds_sweep_run_one(const ds_sweep *sw, uint64_t run, int threads, ds_step_fn on_step,
                                  void *ctx, ds_run_record *rec);

/* Restricts the sweep to shard k of K (runs with index % K == k); default 0 of 1. Before
 * ds_sweep_open only (DS_ERR_STATE after); DS_ERR_INVALID unless k < K. */
DS_API ds_status ds_sweep_set_shard(ds_sweep *sw, uint64_t k, uint64_t K);

enum {
    DS_SWEEP_RESUME = 1, /* continue from OUTPUT.journal, or from a finished OUTPUT */
    DS_SWEEP_FORCE = 2   /* a fresh sweep may replace an existing OUTPUT */
};

/* Prepares the sweep's output: without DS_SWEEP_RESUME, refuses an existing OUTPUT.journal
 * (an unfinished sweep) and, without DS_SWEEP_FORCE, an existing OUTPUT, then creates the
 * journal; with DS_SWEEP_RESUME, loads OUTPUT.journal (dropping and truncating a torn last line)
 * or a finished OUTPUT, refusing another sweep (naming the first differing parameter), another
 * shard, a line whose checksum fails or a run that does not match the plan, and opens the journal
 * for appending. A journal with no complete header and no runs (left by a sweep killed while
 * creating it, or by an older version) counts as absent. Errors: DS_ERR_INVALID (a refusal),
 * DS_ERR_FORMAT (not a journal, not a results file), DS_ERR_IO; the reason in msg names the
 * file. */
DS_API ds_status ds_sweep_open(ds_sweep *sw, const char *output, unsigned flags, char *msg,
                               size_t msg_len);
/* Runs finished (loaded or recorded) and those of this shard still to do. */
DS_API uint64_t ds_sweep_done(const ds_sweep *sw);
DS_API uint64_t ds_sweep_remaining(const ds_sweep *sw);
/* This shard's runs not yet done, in run order (*runs malloc'ed; the caller frees). */
DS_API ds_status ds_sweep_todo(const ds_sweep *sw, uint64_t **runs, size_t *n);
/* Stores a finished run and appends it to the journal (fsync) when one is open. DS_ERR_INVALID
 * for a run outside the plan or this shard, one already done, or an interrupted one; DS_ERR_IO if
 * the journal cannot be written (the run is then not counted). */
DS_API ds_status ds_sweep_record(ds_sweep *sw, const ds_run_record *rec);

typedef struct {
    int threads; /* 0 = OpenMP's default. Fewer runs left than threads: the threads go inside
                    each run instead (a few large swarms) */
    /* Polled between steps of every run; nonzero stops the sweep (runs in flight are dropped). */
    int (*interrupted)(void *ctx);
    /* After each recorded run, one call at a time: done and total of this call's runs. */
    void (*progress)(void *ctx, uint64_t done, uint64_t total);
    void *ctx;
} ds_sweep_exec;

/* Performs this shard's remaining runs on OpenMP threads, recording each. DS_OK when all are
 * done; DS_ERR_STATE if interrupted (finished runs are kept in the journal); DS_ERR_IO (journal);
 * another status if a run could not be set up. */
DS_API ds_status ds_sweep_run(ds_sweep *sw, const ds_sweep_exec *ex);

/* The finished runs in run order (*runs malloc'ed) and their per-point aggregates. */
DS_API ds_status ds_sweep_records(const ds_sweep *sw, ds_run_record **runs, size_t *n);
DS_API ds_status ds_sweep_summaries(const ds_sweep *sw, ds_point_summary **points, size_t *n);

/* The outputs, each written to PATH.tmp and renamed: the results file (runs, points, signature,
 * shard "k/K", parameters under /sweep: the fixed ones, the model's rows by name, an empirical
 * law's samples, and with extra axes /sweep@axes (their names), axis_lengths, axis_lists and
 * axis_values, points x n_axes, row k for point k, its "columns" attribute the names; see
 * docs/sweeps.md), one CSV row per run (the columns of docs/sweeps.md, then one per extra axis
 * named after its parameter) and one per point (the same extra columns). DS_ERR_IO naming
 * nothing (the caller knows the path). */
DS_API ds_status ds_sweep_write_results(const ds_sweep *sw, const char *path);
DS_API ds_status ds_sweep_write_runs_csv(const ds_sweep *sw, const char *path);
DS_API ds_status ds_sweep_write_points_csv(const ds_sweep *sw, const char *path);
/* ---------------------------------------------------------------- basins (basins.c) */

/* How a crossing of 1/2 was found (ds_crossing_fit). */
typedef enum {
    DS_CROSSING_NONE = 0,    /* the curve does not cross 1/2 upwards within the data */
    DS_CROSSING_LOGISTIC,    /* the maximum-likelihood logistic fit */
    DS_CROSSING_INTERPOLATED /* the empirical curve's crossing, linearly interpolated */
} ds_crossing_method;

/* "none", "logistic", "interpolated" ("unknown" otherwise): the names of files. */
DS_API const char *ds_crossing_method_name(ds_crossing_method m);

/* Where a probability curve crosses 1/2: k[q] successes of n[q] trials at x[q] (any order;
 * points with n[q] = 0 are ignored). The maximum-likelihood logistic fit p(x) = 1 / (1 +
 * exp(-(b0 + b1 x))) gives x_half = -b0 / b1 and its standard error (inverse Fisher information,
 * delta method); separated data (no finite maximum), a fit that does not converge, a falling
 * curve or a crossing outside the data's range give instead the empirical curve's first upward
 * crossing, linearly interpolated, with se = its bracket's width / sqrt(12). No upward crossing:
 * NaN and DS_CROSSING_NONE. DS_ERR_INVALID for NULL, a non-finite x or k > n; DS_ERR_NOMEM. */
DS_API ds_status ds_crossing_fit(const double *x, const uint64_t *k, const uint64_t *n, size_t m,
                                 double *x_half, double *se, ds_crossing_method *method);

/* One initial condition's own transition at one point without sigma (every parameter but sigma
 * fixed): P(ring | sigma) over its realisations and where it crosses 1/2. */
typedef struct {
    int64_t point; /* the point of sigma's first value (its N, a, mu and extra axes' values) */
    uint64_t n;
    double a, mu;
    int64_t ic;                       /* 0 .. ics - 1 */
    uint64_t ic_seed;                 /* its initial-condition seed */
    uint64_t runs;                    /* finished runs over every sigma and realisation */
    uint64_t ring;                    /* of them in the ring state */
    double sigma_half, sigma_half_se; /* ds_crossing_fit of its P(ring | sigma) */
    int32_t method;                   /* ds_crossing_method */
} ds_ic_fit;

/* One ds_ic_fit per (point without sigma, initial condition), points in order, initial
 * conditions fastest; *fits malloc'ed. Over the finished runs (a sweep in progress: what is
 * done). DS_ERR_NOMEM. */
DS_API ds_status ds_sweep_ic_fits(const ds_sweep *sw, ds_ic_fit **fits, size_t *n);
/* P(ring | sigma) of initial condition ic (0 .. ics - 1; -1: every start, the basin stability)
 * at the points from `point` (a ds_ic_fit's: sigma's first value) over sigma: x (the sigmas), p
 * and its 95% Wilson interval lo, hi, each with room for the sigma axis's length (*n gets it;
 * a sigma without finished runs is left out). DS_ERR_INVALID for a point that is not a sigma
 * axis's first or an ic out of range. */
DS_API ds_status ds_sweep_ic_curve(const ds_sweep *sw, int64_t point, int64_t ic, double *x,
                                   double *p, double *lo, double *hi, size_t *n);
/* Their CSV (docs/sweeps.md, "Basins"), one row per ds_ic_fit and the extra axes' columns,
 * written to PATH.tmp and renamed. */
DS_API ds_status ds_sweep_write_ic_csv(const ds_sweep *sw, const char *path);

/* Closes the journal and removes it (the sweep is complete and its results written). */
DS_API ds_status ds_sweep_finish(ds_sweep *sw);

/* Reads a results file of a sweep: a ds_sweep with its parameters and runs (every run checked
 * against the plan). DS_ERR_IO, DS_ERR_FORMAT (msg: "/runs has no field 'state'", "run 7 does
 * not match the plan", ...). */
DS_API ds_status ds_sweep_load(const char *path, ds_sweep **out, char *msg, size_t msg_len);

/* Joins the results files of shards of one sweep into output (and, if csv is not NULL, its runs
 * CSV). Refuses, with DS_ERR_INVALID / DS_ERR_FORMAT / DS_ERR_IO, *bad the index of the file at
 * fault and msg the reason: unreadable, "belongs to another sweep: dt is 0.005 there, 0.01 in
 * FIRST" (FIRST = inputs[0]), a run present twice ("run 3 is also in FIRST_FILE_WITH_IT").
 * *present and *total give the runs merged and the sweep's size (a partial merge is DS_OK).
 * The outputs are all or none: both are written complete under PATH.tmp and then renamed, and
 * on any failure neither is left (*bad is then ninputs when output failed, ninputs + 1 when the
 * CSV did; msg "cannot write 'PATH': ..."). DS_ERR_NOMEM when memory ran out. */
DS_API ds_status ds_sweep_merge(const char *const *inputs, size_t ninputs, const char *output,
                                const char *csv, uint64_t *present, uint64_t *total, size_t *bad,
                                char *msg, size_t msg_len);

/* Flag of ds_sweep_merge_flags: an incomplete set of shards is merged too (ds_sweep_merge). */
#define DS_SWEEP_MERGE_PARTIAL 1u
/* ds_sweep_merge with flags: without DS_SWEEP_MERGE_PARTIAL, shards that do not hold every run
 * of the sweep write nothing and return DS_ERR_INVALID, *bad = ninputs (no one file at fault),
 * *present and *total set, msg "only P of T runs are present". */
DS_API ds_status ds_sweep_merge_flags(const char *const *inputs, size_t ninputs, const char *output,
                                      const char *csv, unsigned flags, uint64_t *present,
                                      uint64_t *total, size_t *bad, char *msg, size_t msg_len);

/* ---------------------------------------------------------------- continuation in sigma
 *
 * The set-up and the steps of a continuation in sigma (the dashed lines of Fig. 2a; `delayswarm
 * continue`); src/ensemble/continuation.c. A swarm is prepared near one of the closed-form states
 * of the finite swarm with a fixed delay tau = mu (docs/model.md), perturbed by 1% noise from a
 * seed:
 *  - near rotating: all agents at the orbit point R(0) = (rho, 0) plus offsets of size 0.01,
 *    velocity i w R(0) plus 0.01 noise; history: the circular orbit shifted by each agent's
 *    offset;
 *  - near ring: N/2 agents equally spaced turning each way on the ring (phases of the second
 *    half shifted by half a spacing), each phase perturbed by 0.01 rad; history: the exact
 *    circles.
 * Each step then runs one sigma value from the previous step's final state and whole stored
 * past (ds_history).
 */

/* The closed-form state a continuation starts near. */
typedef enum {
    DS_CONTINUATION_ROTATING = 0, /* the collapsed rotating state */
    DS_CONTINUATION_RING = 1      /* the ring, half the agents turning each way */
} ds_continuation_branch;

/* A prepared state: the initial state and the history function of the first step. */
typedef struct {
    size_t n;       /* agents */
    double w, rho;  /* the closed-form state's frequency and radius */
    double *phase;  /* n: phase of each agent at t = 0 */
    double *offset; /* 2n: constant offset of each agent's circle */
    int *sense;     /* n: +1 counter-clockwise, -1 clockwise */
    double *init;   /* 4n: x, y, vx, vy at t = 0 */
} ds_continuation_prep;

/* Prepares a continuation's first state.
 *   branch  which closed-form state to start near;
 *   p       the swarm: its n, a, alpha and beta (the closed forms' model: the all-to-all graph,
 *           no repulsion);
 *   tau     the fixed delay of the closed form (the law's mean);
 *   seed    the seed of the 1% perturbation;
 *   out     the prepared state; every array allocated here (ds_continuation_prep_free releases
 *           them, also after a failure).
 * DS_ERR_INVALID for n < 2 or n > 2^32 - 1 (the library's limit: the sizes cannot wrap),
 * DS_ERR_NOT_FOUND if the closed-form state does not exist (a = 0, for example), DS_ERR_NOMEM. */
DS_API ds_status ds_continuation_prepare(ds_continuation_branch branch, const ds_params *p,
                                         double tau, uint64_t seed, ds_continuation_prep *out);
/* Releases the arrays of p (p itself is the caller's); safe on a zeroed or failed preparation. */
DS_API void ds_continuation_prep_free(ds_continuation_prep *p);

/* A ds_history_fn over a ds_continuation_prep (prep): agent i's circle at time t <= 0 into out. */
DS_API void ds_continuation_history(void *prep, size_t i, double t, double out[2]);

/* One step of a continuation.
 *   base     the parameters of the step's swarm (n, a, delay, delay_seed, dt, window, threads);
 *            its initial state and history are replaced;
 *   prep     the prepared state, used when *h is NULL (the first step);
 *   h        in: the previous step's final history, or NULL; out: the new final state's
 *            history (the previous one freed). On an error *h is freed and NULL;
 *   t_step   the model time each step integrates;
 *   on_step  called as in ds_swarm_integrate, with ctx (may be NULL);
 *   sm       the step's summary (ds_swarm_summary);
 *   why      why the integration stopped.
 * The statuses of ds_swarm_create, ds_swarm_integrate and ds_history_create. */
DS_API ds_status ds_continuation_step(const ds_params *base, const ds_continuation_prep *prep,
                                      ds_history **h, double t_step, ds_step_fn on_step, void *ctx,
                                      ds_summary *sm, ds_stop_reason *why);

/* ---------------------------------------------------------------- stability map (ensemble layer)
 *
 * ds_stability_compute over a grid of cells (a[k], mu[i]) at one delay law; src/ensemble/
 * stability_map.c. */

#define DS_STABILITY_MAP_MAX_CELLS 4000000 /* na * nmu at most */

typedef struct {
    ds_delay_dist delay;  /* the delay law (default: ds_delay_dist_default()). The Gaussian's
                             and the fixed delay's mu is replaced by each cell's; any other law
                             is shifted to the cell's mu as its mean (ds_stability_params.shift
                             = mu - E[tau]). An empirical law's samples are borrowed. */
    size_t na, nmu;       /* the grid: na couplings by nmu locations, both >= 1 */
    const double *a, *mu; /* na and nmu values (borrowed; any order) */
    int threads;          /* OpenMP threads; 0 = OpenMP's default; the result does not depend
                             on it */
    ds_cancel_fn cancel;  /* polled before each cell, possibly from several threads at once;
                             NULL: never */
    void *cancel_ctx;
} ds_stability_map_params;

DS_API ds_stability_map_params ds_stability_map_params_default(void);

typedef struct {
    ds_status status; /* of ds_stability_compute; DS_ERR_STATE for a cell not computed (after
                         an interruption) */
    int unstable;     /* ds_stability_result.unstable */
    double max_re;    /* real part of the rightmost nontrivial root; NaN unless status is DS_OK */
    int nodes;        /* ds_stability_result.nodes */
} ds_stability_cell;

/* The ds_stability_params of cell q = i * na + k (a[k], mu[i]), as ds_stability_map_compute
 * solves it. DS_ERR_INVALID for q >= na * nmu. */
DS_API ds_status ds_stability_map_cell_params(const ds_stability_map_params *p, size_t q,
                                              ds_stability_params *out);
/* Every cell through ds_stability_check before any work: DS_OK, or DS_ERR_INVALID with the first
 * bad cell in grid order in *cell and ds_stability_check's field and message (DS_PARAM_NONE and
 * no message for an empty or oversized grid or threads < 0). Any pointer may be NULL. */
DS_API ds_status ds_stability_map_check(const ds_stability_map_params *p, size_t *cell,
                                        ds_param_id *field, char *msg, size_t msg_len);
/* Fills cells[0 .. nmu * na - 1], row i for mu[i]: cells[i * na + k], the same for every thread
 * count. DS_ERR_INVALID (with *failed) where ds_stability_map_check fails, nothing computed. A
 * cancel that returns nonzero stops the grid: DS_OK with *reason DS_STOP_INTERRUPTED and the
 * cells not reached marked DS_ERR_STATE. Otherwise *reason is DS_STOP_FINISHED and the status
 * is that of the first failed cell in grid order, its index in *failed (a cell that cannot be
 * computed is an error, never a NaN row), or DS_OK. failed and reason may be NULL. */
DS_API ds_status ds_stability_map_compute(const ds_stability_map_params *p,
                                          ds_stability_cell *cells, size_t *failed,
                                          ds_stop_reason *reason);

/* Which figures of the finished runs a sweep's axes call for (ds_sweep_draw_figures_sized,
 * delayswarm_figures.h, draws them). When sigma is the only axis with more than one value: Fig.
 * 2a and 2b, and with several initial conditions (ics > 1) Fig. 2c. When sigma (at least 2
 * values) and one of N or a vary, without extra axes: over a, Fig. 2d; over N, Fig. 2e. None
 * otherwise. */
typedef enum {
    DS_FIGURES_NONE = 0, /* nothing to draw for this sweep's axes */
    DS_FIGURES_SIGMA,    /* Fig. 2a, 2b (and 2c with ics > 1): only sigma varies */
    DS_FIGURES_PLANE,    /* Fig. 2d: sigma and a */
    DS_FIGURES_SIZES     /* Fig. 2e: sigma and N */
} ds_sweep_figures;

/* What ds_sweep_draw_figures draws for a sweep of spec s (the rule above). */
DS_API ds_sweep_figures ds_sweep_figures_of(const ds_sweep_spec *s);

#ifdef __cplusplus
}
#endif
#endif /* DELAYSWARM_ENSEMBLE_H */
