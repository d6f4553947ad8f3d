/*
 * cmd_merge.c - `delayswarm merge`: joins the results files of the shards of one sweep
 * (ds_sweep_merge). Files of another sweep are refused naming the first differing parameter, a
 * run present twice naming both files, and a missing run is reported (the result is partial).
 * Shards that miss runs of the sweep are refused (exit 2, nothing written) unless
 * --allow-partial. The shards are the positional arguments; cli_parse refuses an output that is one
 * of them, the other output, or a temporary of either. The inputs may repeat: that is refused by
 * the library as a duplicated run, naming it.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "options.h"
#include "errors.h"

#include <inttypes.h>
#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *output, *csv;
    int allow_partial, force;
} merge_opts;

static const cli_option merge_opt_table[] = {
    {.name = "output",
     .letter = 'o',
     .kind = CLI_OUTPUT,
     .off = offsetof(merge_opts, output),
     .metavar = "FILE.h5",
     .ext = ".h5",
     .def = "",
     .help = "the merged results file, required (written to FILE.h5.tmp,\n"
             "then renamed)"},
    {.name = "csv",
     .kind = CLI_OUTPUT,
     .off = offsetof(merge_opts, csv),
     .metavar = "FILE",
     .help = "one row per run, as sweep --csv writes it"},
    {.name = "allow-partial",
     .kind = CLI_FLAG,
     .off = offsetof(merge_opts, allow_partial),
     .help = "merge shards that miss runs of the sweep (without it: exit 2, nothing written)"},
    {.name = "force",
     .kind = CLI_FLAG,
     .off = offsetof(merge_opts, force),
     .help = "replace output files that exist (without it an existing output is refused)"},
};
static const cli_group merge_group = {"output", merge_opt_table, CLI_COUNT(merge_opt_table)};
static const cli_use merge_uses[] = {{&merge_group, NULL}};

const cli_command cli_cmd_merge = {
    .name = "merge",
    .summary = "join the results files of a sweep's shards",
    .usage = "SHARD.h5... --output FILE.h5 [--csv FILE]",
    .description = "Joins the results files of the shards of one sweep (sweep --shard k/K, the "
                   "same\nresolved parameters). A file of another sweep is refused naming the "
                   "first\ndiffering parameter, a run present twice naming both files. Shards that "
                   "miss runs\nare refused (exit 2, nothing written) unless --allow-partial: "
                   "then a partial result\n(exit 0, one line says how many runs are present).",
    .uses = merge_uses,
    .nuses = CLI_COUNT(merge_uses),
    .epilog = "exit codes: 0 success (a partial result with --allow-partial too), 1 run-time "
              "failure (I/O),\n2 bad usage or input (a file of another sweep or not a results "
              "file, a duplicated\nrun, missing runs without --allow-partial)",
    .args_role = "input file",
    .run = cmd_merge,
};

int cmd_merge(int argc, char **argv) {
    merge_opts o = {NULL, NULL, 0, 0};
    void *bases[] = {&o};
    cli_args in = {0, NULL};
    int rc = cli_parse(&cli_cmd_merge, bases, argc, argv, &in);
    if (rc)
        return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
    if (!o.output)
        return cli_usage_error("--output", "the merged results file is required");
    if (in.nargs < 1)
        return cli_usage_error(NULL, "merge: no shard files given");
    uint64_t present = 0, total = 0;
    size_t bad = 0, n = (size_t)in.nargs;
    char msg[1200];
    const char *const *inputs = (const char *const *)in.args;
    unsigned flags = o.allow_partial ? DS_SWEEP_MERGE_PARTIAL : 0u;
    ds_status st = ds_sweep_merge_flags(inputs, n, o.output, o.csv, flags, &present, &total, &bad,
                                        msg, sizeof msg);
    if (st == DS_ERR_INVALID && bad == n && present < total)
        return cli_usage_error(NULL,
                               "merge: %s; nothing written (give the missing shards, or "
                               "--allow-partial)",
                               msg);
    if (st != DS_OK) {
        if (bad < n && st == DS_ERR_EXTERNAL) /* the machine failed while reading it */
            return cli_runtime_error("%s: %s", inputs[bad], msg);
        if (bad < n && st != DS_ERR_NOMEM)
            return cli_usage_error(inputs[bad], "%s", msg); /* an input at fault: bad input */
        if (st == DS_ERR_NOMEM)
            return cli_runtime_error("out of memory");
        return cli_runtime_error("%s: %s", bad > n ? "--csv" : "--output", msg);
    }
    if (present < total)
        fprintf(stderr,
                "delayswarm: merge: %" PRIu64 " of %" PRIu64 " runs present; the result is "
                "partial\n",
                present, total);
    return 0;
}
