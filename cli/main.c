/*
 * main.c - entry point of the delayswarm command line: dispatches to the subcommands and lists
 * them, both from the one registry cli_commands (commands.h), where each command's name, summary
 * and entry point are declared once.
 */
#include "commands.h"
#include "docgen.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"

#include <hdf5.h>

#include <stdio.h>
#include <string.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: delayswarm COMMAND [options]\n"
            "       delayswarm COMMAND --help\n"
            "       delayswarm --version\n"
            "       delayswarm --man | --bash-completion   (the man page, the completion "
            "script)\n\n"
            "%s\n\ncommands:\n",
            cli_about);
    for (const cli_command *const *c = cli_commands; *c; c++)
        fprintf(f, "  %-16s %s\n", (*c)->name, (*c)->summary);
    fprintf(
        f, "\nexit codes: 0 success, 1 run-time failure (divergence, I/O), 2 bad usage or input\n");
}

int main(int argc, char **argv) {
    /* First thing, for every command: SIGINT/SIGTERM set a flag that long loops poll
     * (cli_interrupted), so a signal at any moment ends a command with exit 1 and no partial
     * output. */
    cli_catch_signals();
    /* HDF5 1.10 keeps a few objects of a write that failed (a full disk) that nobody can close;
     * its exit handler then loops over them and prints "HDF5: infinite loop closing library" after
     * our one-line error. The process is ending anyway: let the OS take HDF5's memory instead.
     * Must precede every other HDF5 call. */
    H5dont_atexit();
    if (argc < 2) {
        usage(stderr);
        return DS_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return DS_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("delayswarm %s (H5MD output format %d)\n", ds_version_string(), DS_FORMAT_VERSION);
        return DS_EXIT_OK;
    }
    /* The generators of the installed man page and bash completion (docgen.h). */
    if (!strcmp(argv[1], "--man"))
        return cli_write_man();
    if (!strcmp(argv[1], "--bash-completion"))
        return cli_write_bash_completion(stdout);
    const cli_command *cmd = cli_command_find(argv[1]);
    if (!cmd)
        return cli_usage_error(argv[1], "unknown command (see delayswarm --help)");
    return cli_command_run(cmd)(argc - 1, argv + 1);
}
