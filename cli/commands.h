/*
 * commands.h - the entry points of the subcommands of the delayswarm command line. Each takes the
 * arguments after its name (argv[0] is the subcommand) and returns an exit code (errors.h). They
 * are registered, with their names and summaries, once: in cli_commands (options.h), from which
 * main.c dispatches.
 */
#ifndef DS_CLI_COMMANDS_H
#define DS_CLI_COMMANDS_H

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

#endif /* DS_CLI_COMMANDS_H */
