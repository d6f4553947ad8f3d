/*
 * errors.h - how every subcommand of the delayswarm command line fails: the exit codes, the
 * one-line messages on stderr that name the option or file, and library statuses mapped to both.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_ERRORS_H
#define DS_CLI_ERRORS_H

#include "delayswarm.h"

/* Exit codes of every subcommand. */
enum { DS_EXIT_OK = 0, DS_EXIT_RUNTIME = 1, DS_EXIT_USAGE = 2 };

/* Prints "delayswarm: OPTION: MESSAGE" on one line to stderr; returns DS_EXIT_USAGE. */
int cli_usage_error(const char *option, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The usage error for getopt_long's ':' (missing value) or '?' (unknown option) result c, for the
 * option at argv[optind - 1]; command names the --help to see. */
int cli_getopt_error(char *const argv[], int c, const char *command);
/* Prints "delayswarm: MESSAGE" to stderr; returns DS_EXIT_RUNTIME. */
int cli_runtime_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* ds_strerror, with the options named where a status is about them (DS_ERR_RANGE: --signal-range,
 * --signal-speed). */
const char *cli_strerror(ds_status st);
/* The failure st (msg: the library's line) of reading the text input of option, read within
 * ds_text_input_max(max_memory): "OPTION: MSG" and DS_EXIT_USAGE, DS_ERR_TOO_BIG with the limit
 * named ("(a text input may hold a quarter of the memory limit, G GB: --max-memory)");
 * DS_ERR_NOMEM is "OPTION: out of memory" and DS_EXIT_RUNTIME. */
int cli_input_error(const char *option, ds_status st, const char *msg, size_t max_memory);
/* Exit code for a library status: bad input -> 2, anything else -> 1. */
int cli_exit_code(ds_status st);

#endif /* DS_CLI_ERRORS_H */
