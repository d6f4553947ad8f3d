/*
 * main.c - entry point of the delayswarm command line: dispatches to the subcommands and lists
 * them, both from the one registry cli_commands (commands.h), where each command's name, summary
 * and entry point are declared once.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "docgen.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"
#include "suggest.h"

#include <hdf5.h>

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <unistd.h>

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

/* Standard output is an output like any other: a write error flagged while writing (a full disk,
 * /dev/full) or by the last flush fails the command with one line and exit 1, unless it has
 * failed already (issue 30). */
static int close_stdout(int rc) {
    errno = 0;
    int bad = fflush(stdout) != 0 || ferror(stdout);
    bad |= fclose(stdout) != 0;
    if (bad && rc == DS_EXIT_OK)
        return cli_runtime_error("cannot write the standard output: %s",
                                 errno ? strerror(errno) : "write error");
    return rc;
}

/* A child of `paper` (DS_DIE_WITH_PARENT holds the parent's pid) gets SIGTERM when the paper
 * dies, kill -9 included, and stops as on Ctrl-C: exit 1, nothing partial (issue 30). The
 * variable goes, so that what this child starts does not inherit it. */
static void die_with_parent(void) {
    const char *p = getenv("DS_DIE_WITH_PARENT");
    if (!p)
        return;
    long parent = strtol(p, NULL, 10);
    unsetenv("DS_DIE_WITH_PARENT");
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if ((long)getppid() != parent) /* it died before the prctl */
        raise(SIGTERM);
}

/* DS_CHECK_LAYOUT=FILE: every figure file this command (and, inherited, every child of
 * `paper`) writes gets the library's layout checks (ds_figure_check_set), one line appended to
 * FILE per figure: "ok PATH" or "FAIL PATH: the first problem". The command's output and exit
 * status are unchanged; tests/report_paper.sh reads FILE. A FILE that cannot be opened drops its
 * line, which that test sees as a figure unchecked. */
static void layout_check_line(void *ctx, const char *path, int passed, const char *why) {
    FILE *f = fopen((const char *)ctx, "a");
    if (f == NULL)
        return;
    fprintf(f, passed ? "ok %s\n" : "FAIL %s: %s\n", path, why);
    fclose(f);
}

static void layout_check_env(void) {
    const char *p = getenv("DS_CHECK_LAYOUT");
    if (p != NULL && *p)
        ds_figure_check_set(layout_check_line, (void *)p);
}

/* An unknown first word: the nearest command or top-level option, if one is near (suggest.h). */
static int unknown_command(const char *word) {
    static const char *const top[] = {"--help", "--version", "--man", "--bash-completion"};
    const char *names[64];
    size_t n = 0;
    for (size_t q = 0; q < CLI_COUNT(top); q++)
        names[n++] = top[q];
    for (const cli_command *const *c = cli_commands; *c && n < CLI_COUNT(names); c++)
        names[n++] = (*c)->name;
    const char *near = cli_suggest(word, names, n);
    const char *what = word[0] == '-' ? "unknown option" : "unknown command";
    if (near)
        return cli_usage_error(word, "%s; did you mean %s? (see delayswarm --help)", what, near);
    return cli_usage_error(word, "%s (see delayswarm --help)", what);
}

static int dispatch(int argc, char **argv) {
    /* First thing, for every command: SIGINT/SIGTERM set a flag that long loops poll
     * (cli_interrupted), so a signal at any moment ends a command with exit 1 and no partial
     * output. */
    cli_catch_signals();
    die_with_parent();
    layout_check_env();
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
        return unknown_command(argv[1]);
    return cli_command_run(cmd)(argc - 1, argv + 1);
}

int main(int argc, char **argv) {
    return close_stdout(dispatch(argc, argv));
}
