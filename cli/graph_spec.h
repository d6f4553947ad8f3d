/*
 * graph_spec.h - the communication graph on the command line: `--graph SPEC` with SPEC = all
 * (default) | er:p=P | ws:k=K,beta=B | regular:k=K | file:PATH (an N x N adjacency, 0/1 or
 * weighted, one row per line; symmetric unless --allow-asymmetric), with --graph-seed and
 * --normalize n|degree (docs/model.md, "Communication graphs").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_GRAPH_SPEC_H
#define DS_CLI_GRAPH_SPEC_H

#include "delayswarm.h"

/* The table of the graphs (spec.h): the `.spec` of --graph, whose target is a ds_params. */
extern const struct cli_spec_table cli_graph_spec;

/* For --graph file:PATH: reads the matrix into *owned (the caller frees) and points
 * p->graph_matrix at it; its size sets p->n unless n_fixed (then they must agree). Other graphs:
 * nothing. 0 or DS_EXIT_USAGE after one line naming --graph and the file. */
int cli_graph_load(ds_params *p, const char *file, int n_fixed, double **owned);

#endif /* DS_CLI_GRAPH_SPEC_H */
