/*
 * commands.c - the registry of the subcommands (see commands.h): the one list that main.c
 * dispatches from and the man page, bash completion, tests and fuzzer walk. Only they refer to
 * it, so the commands, which use the shared option groups, never call back into it.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"

#include <string.h>

/* Every command once, in the order of `delayswarm --help`; add yours here (and to commands.h). */
const cli_command *const cli_commands[] = {&cli_cmd_simulate,      &cli_cmd_sweep,
                                           &cli_cmd_merge,         &cli_cmd_continue,
                                           &cli_cmd_paper,         &cli_cmd_meanfield,
                                           &cli_cmd_bifurcation,   &cli_cmd_stability,
                                           &cli_cmd_stability_map, &cli_cmd_movie,
                                           &cli_cmd_attractors,    &cli_cmd_wave,
                                           &cli_cmd_view,          NULL};

const cli_command *cli_command_find(const char *name) {
    for (const cli_command *const *c = cli_commands; name && *c; c++)
        if (!strcmp((*c)->name, name))
            return *c;
    return NULL;
}

int (*cli_command_run(const cli_command *cmd))(int argc, char **argv) {
    return cmd->run;
}

int cli_foreach_option(cli_option_fn fn, void *ctx) {
    for (const cli_command *const *c = cli_commands; *c; c++) {
        int r = cli_command_foreach(*c, fn, ctx);
        if (r)
            return r;
    }
    return 0;
}
