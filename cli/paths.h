/*
 * paths.h - the files named on one command line must not collide: two outputs that are the same
 * file (after resolving links), or an output that is one of the inputs, are refused up front,
 * before anything is computed or written, with exit 2 and one line naming both options.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_PATHS_H
#define DS_CLI_PATHS_H

#include <stddef.h>

/* One file named by an option. Derived files (a sweep's journal OUTPUT.journal, the temporary
 * PATH.tmp of every output) are listed by the command as outputs of their own, under the option
 * that names them. */
typedef struct {
    const char *option; /* "--output", or the positional argument's role ("input file") */
    const char *path;   /* NULL or "": not given, skipped */
    int is_input;       /* 1: read, never written */
} cli_path;

/* 1 if a and b name the same file: the same device and inode when both exist, otherwise the same
 * canonical name (the real path of the existing parent directory plus the last component). */
int cli_same_file(const char *a, const char *b);

/* 0 if no output coincides with another output or with an input; otherwise prints
 * "delayswarm: OPTION: 'PATH' is also OTHER (same file)" and returns DS_EXIT_USAGE. Two inputs
 * may be the same file. */
int cli_check_paths(const cli_path *paths, size_t n);

#endif /* DS_CLI_PATHS_H */
