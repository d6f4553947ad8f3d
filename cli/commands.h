/*
 * commands.h - the subcommands of the delayswarm command line and their registry. Each command's
 * entry point takes the arguments after its name (argv[0] is the subcommand) and returns an exit
 * code (errors.h); its descriptor (options.h's cli_command, defined in its cmd_*.c) names it,
 * sums it up and lists its option groups. The registry cli_commands (commands.c) holds every
 * descriptor once; main.c dispatches from it, and docgen.c, the tests and the option fuzzer walk
 * it. The commands themselves never refer to the registry.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_COMMANDS_H
#define DS_CLI_COMMANDS_H

#include "options.h"

int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_continue(int argc, char **argv);
int cmd_paper(int argc, char **argv);
int cmd_meanfield(int argc, char **argv);
int cmd_bifurcation(int argc, char **argv);
int cmd_stability(int argc, char **argv);
int cmd_stability_map(int argc, char **argv);
int cmd_movie(int argc, char **argv);
int cmd_attractors(int argc, char **argv);
int cmd_view(int argc, char **argv);
int cmd_wave(int argc, char **argv);

/* The command descriptors, each defined in its cmd_*.c. */
extern const cli_command cli_cmd_simulate, cli_cmd_sweep, cli_cmd_merge, cli_cmd_continue,
    cli_cmd_paper, cli_cmd_meanfield, cli_cmd_bifurcation, cli_cmd_stability, cli_cmd_stability_map,
    cli_cmd_movie, cli_cmd_attractors, cli_cmd_view, cli_cmd_wave;

/* THE registry of commands, NULL-terminated, in the order of `delayswarm --help`: every command
 * exactly once, with its summary in its descriptor. main.c dispatches and lists from it; the
 * tests, the option fuzzer, a man page or bash completion iterate it. */
extern const cli_command *const cli_commands[];
/* The registered command of this name, or NULL. */
const cli_command *cli_command_find(const char *name);
/* The entry point of a registered command (cmd->run; every command of cli_commands sets it). */
int (*cli_command_run(const cli_command *cmd))(int argc, char **argv);
/* cli_command_foreach over every command of cli_commands. */
int cli_foreach_option(cli_option_fn fn, void *ctx);

#endif /* DS_CLI_COMMANDS_H */
