/*
 * delayswarm_io.h - the io layer of delayswarm (src/io): checkpoints, CSV input, H5MD output
 * and its reader, the mean field to HDF5, sweep records and results files.
 *
 * Same conventions as delayswarm_model.h: status codes, nothing printed, exits or aborts.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_IO_H
#define DELAYSWARM_IO_H

#include "delayswarm_model.h"
#include "delayswarm_analysis.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- checkpoints */

/* Version of the checkpoint layout (ds_swarm_checkpoint_*); files of other versions are refused.
 * 3: one table of fields, the window's kind (given or automatic) through window_t1/t2.
 * 4: the delay laws' parameters and samples, asymmetric draws, self-propulsion, repulsion.
 * 5: communication graphs (and an adjacency file's matrix), time-varying delays.
 * 6: noise (strength, kind, seed) and the finite signal speed (speed, explicit, range).
 * 7: the delay draws' normal quantile (AS 241, issue 29): drawn delays are not stored, and a
 *    version-6 run's Gaussian and log-normal delays would be redrawn with other last bits.
 * 8: the log-normal's own exp, the gamma's interpolated quantile (issue 29): a version-7 run
 *    with those laws would be redrawn with other delays.
 * 9: the mixture's draws by composition, the log-normal's exp in Estrin's order (issue 29): a
 *    version-8 run with those laws would be redrawn with other delays.
 * 10: the switching delays' redraws through the static draws' mapping (the mixture's by
 *    composition, the gamma's by its interpolated quantile): a version-9 run with switching and
 *    those laws would continue with other delays. */
#define DS_CHECKPOINT_VERSION 10

/* Saves everything the run needs to continue: parameters, seeds, delay matrix (for explicit
 * matrices), state, the whole history ring, the delayed sums, the window (given, or automatic)
 * and its accumulators; not max_memory (the loader's limit applies). Written to path.tmp and
 * renamed; on failure (DS_ERR_IO) path.tmp is removed and path left as it was. Continuing a
 * loaded checkpoint gives the bit-identical result of the uninterrupted run. */
DS_API ds_status ds_swarm_checkpoint_save(const ds_swarm *s, const char *path);
/* Restores a checkpoint, checking before anything large is allocated that the file's length is
 * the one its header implies and that its checksum matches (a damaged header cannot drive an
 * allocation). A run saved with an automatic window gets it back automatic: the next
 * ds_swarm_integrate re-resolves it from its own t_end (the samples it needs must not lie
 * before the checkpoint's time; else that call returns DS_ERR_INVALID); call
 * ds_swarm_set_window for another window. The restored ds_params.max_memory is max_memory.
 * DS_ERR_IO if unreadable; DS_ERR_FORMAT if not a delayswarm checkpoint, of another version
 * (DS_CHECKPOINT_VERSION) or byte order, truncated, too long, corrupted (checksum) or holding
 * values out of range; DS_ERR_TOO_BIG if the restored run's memory estimate
 * (ds_params_memory_estimate) exceeds max_memory (0 = physical memory, as in ds_params);
 * DS_ERR_NOMEM. msg (if not NULL) gets a one-line reason on failure that does not name the
 * file ("checkpoint format version 2; this build reads version 3"). *out is NULL on failure. */
DS_API ds_status ds_swarm_checkpoint_read(const char *path, size_t max_memory, ds_swarm **out,
                                          char *msg, size_t msg_len);
/* ds_swarm_checkpoint_read with the stencils of the restored run chosen as ds_params.stencils
 * (ds_swarm_checkpoint_read: automatic); the mode is not part of the checkpoint, and the bits of
 * the continued run do not depend on it. */
DS_API ds_status ds_swarm_checkpoint_read_stencils(const char *path, size_t max_memory,
                                                   ds_stencils stencils, ds_swarm **out, char *msg,
                                                   size_t msg_len);
/* ds_swarm_checkpoint_read without the message. */
DS_API ds_status ds_swarm_checkpoint_load_limited(const char *path, size_t max_memory,
                                                  ds_swarm **out);
/* ds_swarm_checkpoint_load_limited with max_memory = 0 (physical memory). */
DS_API ds_status ds_swarm_checkpoint_load(const char *path, ds_swarm **out);

/* ---------------------------------------------------------------- CSV input */

/* Reads a numeric CSV with exactly `cols` values per row (cols == 0: as many as the first row
 * has). Lines end in "\n" or "\r\n" (the last may lack it); blank lines are skipped. The first
 * non-blank line is a header, and skipped, when none of its fields is a number; "nan", "inf"
 * and "infinity" (any case) are numbers here, so a first row of them is data. Fields are
 * strtod's numbers with blanks around them, separated by commas. On success *out is a
 * malloc'ed rows*cols array that the caller frees. DS_ERR_FORMAT, with msg (if not NULL)
 * holding "path:line: reason", for: a field that is not a number, a NaN or infinite value or
 * one that overflows a double ("non-finite value"), a row of another length, a carriage return
 * other than in a "\r\n" line end, a NUL byte, or no data rows at all ("path: no data rows").
 * A value that underflows reads as the nearest double. DS_ERR_IO if the file cannot be read,
 * DS_ERR_NOMEM if the values do not fit in memory; *out is NULL on every failure. */
DS_API ds_status ds_csv_read(const char *path, size_t cols, double **out, size_t *rows,
                             size_t *ncols, char *msg, size_t msg_len);
/* The bounds of every text input: a line of at most DS_CSV_MAX_LINE bytes (1 MiB), and at most
 * DS_CSV_MAX_BYTES (1 GiB) in all for ds_csv_read. */
#define DS_CSV_MAX_LINE 1048576
#define DS_CSV_MAX_BYTES ((size_t)1 << 30)
/* ds_csv_read with a file of at most max_bytes bytes (0: DS_CSV_MAX_BYTES), the same for a pipe,
 * a FIFO or a device (counted as read; a regular file's size is checked before reading), so
 * that its values take at most 4 max_bytes of memory (each takes 8 bytes and at least 2 of the
 * file). DS_ERR_TOO_BIG ("path: more than .. bytes") beyond it; DS_ERR_FORMAT
 * ("path:line: a line longer than 1048576 bytes") for a longer line: /dev/zero is refused after
 * 1 MiB. ds_csv_read(...) is ds_csv_read_max(..., 0, ...). */
DS_API ds_status ds_csv_read_max(const char *path, size_t cols, size_t max_bytes, double **out,
                                 size_t *rows, size_t *ncols, char *msg, size_t msg_len);
/* The most bytes that a text input may hold under a run's memory limit (max_memory as in
 * ds_params, 0: the physical memory): a quarter of ds_memory_limit(max_memory), since each value
 * read takes 8 bytes of memory and at least 2 of the file; at least 1. Every text input of the
 * CLI (--initial, --delays, --graph file:, empirical:file=, --history wave:) and every sweep
 * journal is read within it: the one check of the file-size cap. */
DS_API size_t ds_text_input_max(size_t max_memory);

/* ---------------------------------------------------------------- H5MD output */

typedef struct ds_h5md ds_h5md; /* opaque writer */

/* Every ds_h5md_* call switches HDF5's automatic error printing off for the calling thread and
 * restores the caller's handler before returning, and closes every HDF5 object it opened on
 * every path. A failed writer leaves nothing behind: neither `path`.tmp nor anything new under
 * `path` (an existing file there stays as it was). A full disk gives an error status from the
 * write or close that hit it, never a crash (the file is truncated before its last close, which
 * then has room for HDF5's metadata; HDF5 1.10 may still print one line at exit about blocks
 * its failed write leaked). */

/* Opens `path`.tmp for writing and records the resolved parameters, both seeds, the code
 * version and the delay matrix of s. Nothing appears under `path` until ds_h5md_close.
 * DS_ERR_INVALID for NULL or empty arguments, DS_ERR_IO if path.tmp cannot be created,
 * DS_ERR_EXTERNAL if HDF5 fails to write (disk full), DS_ERR_NOMEM; *out is NULL then. */
DS_API ds_status ds_h5md_create(const char *path, const ds_swarm *s, ds_h5md **out);
/* Appends the current positions, velocities and observables of s (non-finite ones as they are,
 * for a diverged run) as one frame; a frame at the step of the last one is skipped (DS_OK).
 * DS_ERR_INVALID for another swarm size, DS_ERR_STATE for an earlier step or after a failed
 * frame, DS_ERR_EXTERNAL if HDF5 fails (disk full: the writer is then broken, and
 * ds_h5md_close discards the file). */
DS_API ds_status ds_h5md_write_frame(ds_h5md *w, const ds_swarm *s);
/* The Lyapunov exponents of s (ds_swarm_lyapunov) as the group /lyapunov: datasets exponents
 * and stderr, double[K], attributes intervals, batches, interval (the QR's time), window_t1,
 * window_t2 (the span averaged). DS_ERR_STATE without tangents or averaged intervals, or when
 * the group exists already or the writer is broken; DS_ERR_NOMEM, DS_ERR_EXTERNAL. */
DS_API ds_status ds_h5md_write_lyapunov(ds_h5md *w, const ds_swarm *s);
/* Writes the summary and stop reason, closes and renames the file to its final name, and
 * releases w whatever it returns. The summary's final_time and steps are those of the last
 * frame written: a caller writes the final state with ds_h5md_write_frame first (it is skipped
 * when already the last frame); ds_swarm_integrate's callback is not called after a step that
 * diverged, so the state at divergence must be written after ds_swarm_integrate returns.
 * With keep == 0 the temporary file is removed instead (interrupted runs). DS_ERR_STATE after
 * a failed frame, DS_ERR_EXTERNAL if HDF5 fails, DS_ERR_IO if the rename fails; on any error
 * the temporary file is removed and `path` untouched. */
DS_API ds_status ds_h5md_close(ds_h5md *w, const ds_summary *sm, ds_stop_reason reason, int keep);
/* Frees the writer without renaming (leaves nothing under the final name). */
DS_API void ds_h5md_free(ds_h5md *w);

/* ---------------------------------------------------------------- reading trajectories */

typedef struct ds_trajectory ds_trajectory; /* opaque reader of an H5MD file */

/* Opens a file written by ds_h5md_* and reads its clock. DS_ERR_IO if it cannot be opened as
 * HDF5, DS_ERR_NOMEM if an allocation failed (HDF5's included), DS_ERR_FORMAT if
 * /particles/swarm/{position,velocity}/value and position/time are missing or disagree in shape, or
 * hold more than 2^32 - 1 agents or more frames * agents * 2 doubles than memory can address.
 * Frames are returned as stored: those of a diverged run (summary stop_reason "diverged") end with
 * NaN or infinite positions and velocities, which the caller must skip or stop at (ds_frame_render
 * refuses them). HDF5's error printing is off during every ds_trajectory_* call, and each returns
 * DS_ERR_NOMEM (rather than the status of a bad file) when an allocation failed, HDF5's own
 * included. */
DS_API ds_status ds_trajectory_open(const char *path, ds_trajectory **out);
DS_API void ds_trajectory_free(ds_trajectory *t);
DS_API size_t ds_trajectory_n(const ds_trajectory *t);      /* agents */
DS_API size_t ds_trajectory_frames(const ds_trajectory *t); /* stored frames */
/* Time of a frame; NaN when frame is out of range. */
DS_API double ds_trajectory_time(const ds_trajectory *t, size_t frame);
/* Positions and velocities (n*2 each; either may be NULL) of one frame. */
DS_API ds_status ds_trajectory_read(const ds_trajectory *t, size_t frame, double *pos, double *vel);
/* A numeric attribute of /parameters ("a", "mu", "sigma", "n", "seed", ...), converted to double.
 * DS_ERR_NOT_FOUND if there is no such scalar numeric attribute. */
DS_API ds_status ds_trajectory_param(const ds_trajectory *t, const char *name, double *out);
/* The observable series `name` of the file (/observables/NAME/value: "mean_distance",
 * "polarization", "center_of_mass_velocity", ..., one row per frame): its width per frame in *dim
 * (1 or 2), and with out not NULL the frames * dim values in out (max doubles of room).
 * DS_ERR_NOT_FOUND if the file has no such series, DS_ERR_FORMAT if its rows are not the frames,
 * DS_ERR_INVALID for a name with '/' or out too small. */
DS_API ds_status ds_trajectory_series(const ds_trajectory *t, const char *name, double *out,
                                      size_t max, size_t *dim);
/* Each agent's mean delay over the others, (1 / (n - 1)) sum_{j != i} tau_ij, from the delay
 * matrix /parameters/delays (read a row at a time); out has n doubles. DS_ERR_NOT_FOUND when the
 * file has none, DS_ERR_FORMAT when it is not n x n. */
DS_API ds_status ds_trajectory_delay_means(const ds_trajectory *t, double *out);

/* ---------------------------------------------------------------- the mean field to HDF5 */

/* Writes the stored trajectory to an HDF5 file, every `every`-th sample (every >= 1) and always
 * the last one, under path.tmp, renamed to path when complete (on failure nothing new is left
 * under path). Layout:
 *   /meanfield   time double[F], position double[F][2] (R), velocity double[F][2] (R');
 *                attributes dt, every, stop_reason ("finished" or "diverged")
 *   /parameters  attributes a, mu (tau_0), mu_is, sigma, delay_kind, delay_min, delay_max,
 *                mean_delay, dt, t_end, r0[2], v0[2], history, swirl, tail, format_version
 *                (DS_FORMAT_VERSION), code_version
 *   /summary     attributes state, speed, radius, frequency, window_t1, window_t2 (when the
 *                trajectory can be summarised)
 * HDF5's own error printing is silenced for the calling thread during the call. */
DS_API ds_status ds_meanfield_write_h5(const ds_meanfield *m, const char *path, size_t every);

/* A rotating wave w (ds_wave_find) of the model p, found from the start named `start`, with its
 * spectrum (NULL: none) and its continuation in the parameter named `param` (branch NULL: none)
 * to HDF5 under path (src/io/wave_h5.c gives the layout: /h5md, /wave, /wave/spectrum,
 * /wave/branch, /parameters), written to path.tmp and renamed when complete. An existing file at
 * path is replaced only if it is a wave file of delayswarm: DS_ERR_FORMAT, nothing touched, for
 * any other (ds_wave_h5_replaceable). DS_ERR_INVALID (no path, p or wave), DS_ERR_NOMEM,
 * DS_ERR_IO or DS_ERR_EXTERNAL (the write; nothing new left under path); msg says which. */
DS_API ds_status ds_wave_write_h5(const char *path, const ds_params *p, const ds_wave *w,
                                  const char *start, const ds_wave_spectrum_result *spec,
                                  const ds_wave_cont_result *branch, const char *param, char *msg,
                                  size_t msg_len);
/* DS_OK if nothing is at path or it is a wave file of delayswarm (an HDF5 file whose
 * /h5md/creator name is "delayswarm", with a /wave group); DS_ERR_FORMAT with a reason in msg
 * otherwise (another program's file, or not HDF5); DS_ERR_INVALID for no path. */
DS_API ds_status ds_wave_h5_replaceable(const char *path, char *msg, size_t msg_len);

/* ---------------------------------------------------------------- records and results */

/* One run of a sweep, as stored in results files. */
typedef struct {
    int64_t run;         /* index in the sweep: point * realizations + realization */
    int64_t point;       /* index of the parameter point */
    int64_t realization; /* 0 .. realizations - 1 */
    int64_t ic;          /* the initial condition, 0 .. ics - 1 (its seed is `seed`) */
    uint64_t n;
    double a, mu, sigma;
    uint64_t seed, delay_seed;
    double mean_distance; /* <dr> over the window */
    int32_t state;        /* ds_state */
    int32_t stop_reason;  /* ds_stop_reason */
    double com_speed, polarization, angular_momentum, mean_speed;
    double final_time;
    double wall_time; /* seconds; the only field that differs between identical sweeps */
    /* Residence in the window (ds_summary): time in and exits from each regime */
    double ring_time, compact_time;
    uint64_t ring_exits, compact_exits;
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
    /* Mean residence times (docs/model.md, "Residence times"): the point's total time in a
     * regime over its total exits from it (+inf: time there and no exit; NaN: no time there) */
    double residence_ring, residence_compact;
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

/* ---------------------------------------------------------------- continuation curves */

/* A curve drawn dashed over Fig. 2a (continuation runs). */
typedef struct {
    char label[64];
    size_t n;
    double x[1024], y[1024];
} ds_sweep_curve;

/* Continuation curves for Fig. 2a from a CSV whose header names the columns sigma, branch and
 * mean_distance (any order, other columns ignored): one curve per branch label, in order of
 * appearance, at most 1024 points each (later ones dropped) and DS_SWEEP_MAX_CURVES branches.
 * Read within the bounds of every text input (DS_CSV_MAX_LINE, DS_CSV_MAX_BYTES; a pipe or a
 * device counted as read). DS_ERR_IO, DS_ERR_FORMAT (also a line too long), DS_ERR_TOO_BIG (a
 * file too large, too many branches), DS_ERR_NOMEM (msg). *curves malloc'ed. */
#define DS_SWEEP_MAX_CURVES 64
DS_API ds_status ds_sweep_curves_read(const char *path, ds_sweep_curve **curves, size_t *n,
                                      char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif

#endif /* DELAYSWARM_IO_H */
