/*
 * run_lyapunov.h - simulate's --lyapunov K: the tangent copies started on the run's swarm with
 * the library's refusals named by option, and the exponents in the outputs (--json's "lyapunov"
 * member, the H5MD file's /lyapunov group, a line on stderr).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_RUN_LYAPUNOV_H
#define DS_CLI_RUN_LYAPUNOV_H

#include "delayswarm.h"
#include "json_writer.h"
#include "run_simulation.h"

/* Starts o->lyap_k tangent copies (QR every o->lyap_interval) on s, which runs to o->r.t_end
 * with its averaging window [t1, t2]. 0, or a usage error (exit 2) naming the option: a model
 * the tangents do not cover (its option), K > 4N (--lyapunov), a window shorter than one
 * interval after the start (--lyapunov-interval), --checkpoint-every (the copies are not
 * checkpointed), mpirun (--lyapunov); out of memory is a runtime error (exit 1). */
int cli_lyapunov_start(ds_swarm *s, const run_options *o, double t1, double t2);
/* "lyapunov": {exponents, stderr, intervals, batches, interval, window} (null when none were
 * averaged, as after divergence). */
void cli_lyapunov_json(cli_json *j, const ds_swarm *s);
/* One line on stderr: "Lyapunov exponents over [t1, t2] (QR every T): e1 +- s1, ...". */
void cli_lyapunov_line(const ds_swarm *s);
/* The /lyapunov group of the trajectory file when exponents were averaged (DS_OK otherwise). */
ds_status cli_lyapunov_h5(ds_h5md *h5, const ds_swarm *s);

#endif /* DS_CLI_RUN_LYAPUNOV_H */
