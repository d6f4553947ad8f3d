/*
 * graph_spec.c - the --graph SPEC table and the adjacency file (see graph_spec.h). The values of
 * a graph are checked by the library (ds_params_check_field, DS_PARAM_GRAPH -> --graph).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "graph_spec.h"

#include "options.h"
#include "spec.h"
#include "errors.h"

#include <stdlib.h>

#define PAR(field) offsetof(ds_params, field)

static const cli_spec_row graph_rows[] = {
    {"all", DS_GRAPH_ALL, {{NULL, 0, CLI_KEY_DOUBLE}}, NULL},
    {"er", DS_GRAPH_ER, {{"p", PAR(graph_p), CLI_KEY_DOUBLE}}, NULL},
    {"ws",
     DS_GRAPH_WS,
     {{"k", PAR(graph_k), CLI_KEY_SIZE}, {"beta", PAR(graph_beta), CLI_KEY_DOUBLE}},
     NULL},
    {"regular", DS_GRAPH_REGULAR, {{"k", PAR(graph_k), CLI_KEY_SIZE}}, NULL},
    {"file", DS_GRAPH_MATRIX, {{NULL, 0, CLI_KEY_DOUBLE}}, ""},
};
_Static_assert(sizeof(ds_graph_kind) == sizeof(int), "the kind is read as an int");
const cli_spec_table cli_graph_spec = {
    "graph", graph_rows, CLI_COUNT(graph_rows), sizeof(ds_params), offsetof(ds_params, graph),
    NULL /* file:PATH has no library name */};

int cli_graph_load(ds_params *p, const char *file, int n_fixed, double **owned) {
    *owned = NULL;
    if (p->graph != DS_GRAPH_MATRIX)
        return 0;
    char msg[512];
    size_t rows, cols;
    ds_status st = ds_csv_read_max(file, 0, ds_text_input_max(p->max_memory), owned, &rows, &cols,
                                   msg, sizeof msg);
    if (st != DS_OK)
        return cli_input_error("--graph", st, msg, p->max_memory);
    if (rows != cols)
        return cli_usage_error("--graph", "%s: the adjacency is %zu x %zu, not square", file, rows,
                               cols);
    if (n_fixed && rows != p->n)
        return cli_usage_error("--graph", "%s: %zu x %zu adjacency for %zu agents", file, rows,
                               cols, p->n);
    p->n = rows;
    p->graph_matrix = *owned;
    return 0;
}
