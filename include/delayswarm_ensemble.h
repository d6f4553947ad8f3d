/*
 * delayswarm_ensemble.h - ensembles of runs (sweeps): the records of one run and of one parameter
 * point, the HDF5 results file, and the figures of the Monte Carlo experiment (Fig. 2).
 *
 * Included by delayswarm.h (its conventions hold here: every function returns a ds_status unless
 * it cannot fail; nothing prints, exits or aborts).
 */
#ifndef DELAYSWARM_ENSEMBLE_H
#define DELAYSWARM_ENSEMBLE_H

#include "delayswarm.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- records and results */

/* One run of a sweep, as stored in results files. */
typedef struct {
    int64_t run;         /* index in the sweep: point * realizations + realization */
    int64_t point;       /* index of the parameter point */
    int64_t realization; /* 0 .. realizations - 1 */
    uint64_t n;
    double a, mu, sigma;
    uint64_t seed, delay_seed;
    double mean_distance; /* <dr> over the window */
    int32_t state;        /* ds_state */
    int32_t stop_reason;  /* ds_stop_reason */
    double com_speed, polarization, angular_momentum, mean_speed;
    double final_time;
    double wall_time; /* seconds; the only field that differs between identical sweeps */
} ds_run_record;

/* Per-point aggregates over the runs of one parameter point. */
typedef struct {
    int64_t point;
    uint64_t n;
    double a, mu, sigma;
    uint64_t runs;
    uint64_t count[5];                   /* per ds_state */
    double p_ring, p_ring_lo, p_ring_hi; /* fraction in the ring state, 95% Wilson interval */
    double p_rot, p_rot_lo, p_rot_hi;    /* ... rotating */
    double md_mean, md_sd;               /* mean and sample standard deviation of <dr> */
} ds_point_summary;

/* Wilson score interval for k successes in n trials at normal quantile z (1.959964 for 95%). */
DS_API void ds_wilson_interval(uint64_t k, uint64_t n, double z, double *lo, double *hi);
/* Aggregates runs (any order) by point; *out malloc'ed, sorted by point. */
DS_API ds_status ds_point_summaries(const ds_run_record *runs, size_t nruns, ds_point_summary **out,
                                    size_t *npoints);
/* Writes runs (sorted by run index here) and their aggregates to path.tmp, renames to path.
 * `signature` identifies the sweep (the same for all its shards); `description` is a
 * human-readable line of its parameters; total_runs is the sweep's size (all shards). */
DS_API ds_status ds_results_write(const char *path, const ds_run_record *runs, size_t nruns,
                                  const char *signature, const char *description,
                                  uint64_t total_runs, const char *shard);
/* Reads a results file; *runs malloc'ed. signature/description (may be NULL) get copies. */
DS_API ds_status ds_results_read(const char *path, ds_run_record **runs, size_t *nruns,
                                 char *signature, size_t sig_len, char *description,
                                 size_t desc_len, uint64_t *total_runs);

/* A curve drawn dashed over Fig. 2a (continuation runs). */
typedef struct {
    char label[64];
    size_t n;
    double x[1024], y[1024];
} ds_sweep_curve;

typedef struct {
    const ds_run_record *runs; /* every run: one point each in Fig. 2a */
    size_t nruns;
    const ds_point_summary *points; /* per sigma: P(ring) with its interval in Fig. 2b */
    size_t npoints;
    const ds_sweep_curve *curves; /* may be NULL */
    size_t ncurves;
    double a; /* for the 1/sqrt(a) line */
    size_t n; /* N, mu: written in the titles */
    double mu;
} ds_sweep_plot;

/* Fig. 2a: <dr> of every run against sigma, 1/sqrt(a) marked, continuation curves dashed. */
DS_API ds_status ds_plot_sweep_distance(const char *path, const ds_sweep_plot *sp);
/* Fig. 2b: P(ring | sigma) with 95% Wilson intervals. */
DS_API ds_status ds_plot_sweep_probability(const char *path, const ds_sweep_plot *sp);

#ifdef __cplusplus
}
#endif

#endif /* DELAYSWARM_ENSEMBLE_H */
