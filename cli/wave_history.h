/*
 * wave_history.h - `--history wave:FILE` (wave_history.c): a run that starts on a rotating wave
 * written by `delayswarm wave --output FILE` (x,y,vx,vy,omega per agent, the wave at t = 0),
 * its past the wave itself, r_i(t) = c_i + R(omega t) (r_i(0) - c_i) with the centre
 * c_i = r_i(0) + J v_i(0) / omega (one point for an exact wave).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_WAVE_HISTORY_H
#define DS_CLI_WAVE_HISTORY_H

#include "delayswarm.h"

typedef struct {
    size_t n;
    double *state; /* n*4: x, y, vx, vy at t = 0 (owned) */
    double omega;
} cli_wave_history;

/* Reads path (5 columns, one row per agent, omega equal and nonzero in every row) into *h and
 * sets p's initial state (unless keep_initial), history = DS_HISTORY_CALLBACK, history_fn and
 * history_ctx = h. n_fixed: the agent count is p->n (else set from the file). 0, or
 * DS_EXIT_USAGE after one line naming --history. */
int cli_wave_history_load(const char *path, ds_params *p, int n_fixed, int keep_initial,
                          cli_wave_history *h);
void cli_wave_history_free(cli_wave_history *h);
/* The ds_history_fn of a loaded wave (ctx: the cli_wave_history). */
void cli_wave_history_eval(void *ctx, size_t i, double t, double out[2]);

#endif /* DS_CLI_WAVE_HISTORY_H */
