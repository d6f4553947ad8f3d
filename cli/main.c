/*
 * main.c - entry point of the delayswarm command line: dispatches to the subcommands.
 */
#include "commands.h"
#include "runio.h"
#include "util.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"simulate", cmd_simulate, "integrate the swarm DDE, Eq. (1), and report its state"},
    {"sweep", cmd_sweep, "Monte Carlo over parameters x delay realisations (Fig. 2)"},
    {"merge", cmd_merge, "join the results files of a sweep's shards"},
    {"continue", cmd_continue, "continuation in sigma from near the rotating / ring state"},
    {"paper", cmd_paper, "every figure of the paper and a report page, in one command"},
    {"meanfield", cmd_meanfield, "integrate the mean-field DDE of the centre of mass"},
    {"bifurcation", cmd_bifurcation, "pitchfork, Hopf and global curves and ZFH points"},
    {"stability", cmd_stability, "rightmost roots of the characteristic equation"},
    {"stability-map", cmd_stability_map, "unstable-root counts over an (a, mu) grid"},
    {"movie", cmd_movie, "the appendix movie: panels side by side, MP4 or GIF via ffmpeg"},
    {"attractors", cmd_attractors, "Fig. 1: search delay seeds for the rotating and ring states"},
};

static void usage(FILE *f) {
    fprintf(f, "usage: delayswarm COMMAND [options]\n"
               "       delayswarm COMMAND --help\n"
               "       delayswarm --version\n\n"
               "Swarms of self-propelled agents with randomly distributed delayed attraction\n"
               "(Lindley, Mier-y-Teran-Romero, Schwartz).\n\ncommands:\n");
    for (size_t c = 0; c < sizeof commands / sizeof commands[0]; c++)
        fprintf(f, "  %-16s %s\n", commands[c].name, commands[c].summary);
    fprintf(
        f, "\nexit codes: 0 success, 1 run-time failure (divergence, I/O), 2 bad usage or input\n");
}

int main(int argc, char **argv) {
    /* First thing, for every command: SIGINT/SIGTERM set a flag that long loops poll
     * (cli_interrupted), so a signal at any moment ends a command with exit 1 and no partial
     * output. */
    cli_catch_signals();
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
    for (size_t c = 0; c < sizeof commands / sizeof commands[0]; c++)
        if (!strcmp(argv[1], commands[c].name))
            return commands[c].run(argc - 1, argv + 1);
    return cli_usage_error(argv[1], "unknown command (see delayswarm --help)");
}
