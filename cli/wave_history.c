/*
 * wave_history.c - `--history wave:FILE`: the past of a run that starts on a rotating wave (see
 * wave_history.h for the file and the formula).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "wave_history.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cli_wave_history_eval(void *ctx, size_t i, double t, double out[2]) {
    const cli_wave_history *h = ctx;
    const double *s = h->state + 4 * i, om = h->omega;
    const double cx = s[0] - s[3] / om, cy = s[1] + s[2] / om; /* r + J v / omega */
    const double c = cos(om * t), sn = sin(om * t), x = s[0] - cx, y = s[1] - cy;
    out[0] = cx + c * x - sn * y;
    out[1] = cy + sn * x + c * y;
}

void cli_wave_history_free(cli_wave_history *h) {
    free(h->state);
    memset(h, 0, sizeof *h);
}

int cli_wave_history_load(const char *path, ds_params *p, int n_fixed, int keep_initial,
                          cli_wave_history *h) {
    memset(h, 0, sizeof *h);
    double *raw = NULL;
    size_t rows = 0;
    char msg[512];
    ds_status st = ds_csv_read_max(path, 5, ds_text_input_max(p->max_memory), &raw, &rows, NULL,
                                   msg, sizeof msg);
    if (st != DS_OK)
        return cli_input_error("--history", st, msg, p->max_memory);
    if (n_fixed && rows != p->n) {
        free(raw);
        return cli_usage_error("--history", "wave: %s has %zu agents, the run %zu", path, rows,
                               p->n);
    }
    const double om = raw[4];
    for (size_t i = 0; i < rows; i++)
        if (raw[5 * i + 4] != om || om == 0.0) {
            free(raw);
            return cli_usage_error("--history",
                                   "wave: %s, row %zu: omega must be the same nonzero value "
                                   "in every row (delayswarm wave --output)",
                                   path, i + 1);
        }
    h->state = malloc(4 * rows * sizeof *h->state);
    if (!h->state) {
        free(raw);
        return cli_runtime_error("--history: out of memory");
    }
    for (size_t i = 0; i < rows; i++)
        memcpy(h->state + 4 * i, raw + 5 * i, 4 * sizeof *raw);
    free(raw);
    h->n = rows;
    h->omega = om;
    p->n = rows;
    if (!keep_initial)
        p->initial = h->state;
    p->history = DS_HISTORY_CALLBACK;
    p->history_fn = cli_wave_history_eval;
    p->history_ctx = h;
    return 0;
}
