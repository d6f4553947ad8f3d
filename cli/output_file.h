/*
 * output_file.h - the files that the command line writes: they appear only when complete (written
 * under PATH.tmp, renamed at the end), and a figure's format is taken from its extension.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_OUTPUT_FILE_H
#define DS_CLI_OUTPUT_FILE_H

#include "errors.h"

#include <stdio.h>

/* Output files appear only when complete: cli_atomic_open opens path.tmp (*tmp gets its
 * malloc'ed name; NULL and a one-line error naming option on failure); cli_atomic_close closes it
 * and, with ok (the caller's content is complete), renames it to path, otherwise removes it. A
 * write error of the stream (ferror) or of its fclose fails it too, with a one-line error naming
 * option and path; the caller need not check ferror. Returns 0 or a runtime exit code. */
FILE *cli_atomic_open(const char *option, const char *path, char **tmp);
int cli_atomic_close(FILE *f, const char *option, const char *path, char *tmp, int ok);
/* The last step of both, for a temporary written by someone else (ffmpeg): with ok renames tmp
 * to path (a one-line error naming option if that fails), otherwise or then unlinks tmp.
 * Returns 0 or a runtime exit code; tmp is not freed. */
int cli_atomic_commit(const char *option, const char *path, const char *tmp, int ok);

/* 0 if path names a figure format (.png, .svg, .pdf), else the usage error naming option. */
int cli_check_figure_path(const char *option, const char *path);

/* 1 if `path` ends with `ext` (case-insensitive, ext includes the dot). */
int cli_has_ext(const char *path, const char *ext);

#endif /* DS_CLI_OUTPUT_FILE_H */
