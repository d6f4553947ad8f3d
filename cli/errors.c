/*
 * errors.c - exit codes and one-line error messages of the command line (see errors.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "errors.h"

#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>

int cli_getopt_error(char *const argv[], int c, const char *command) {
    if (c == ':')
        return cli_usage_error(argv[optind - 1], "needs a value");
    return cli_usage_error(argv[optind - 1], "unknown option (see delayswarm %s --help)", command);
}

int cli_usage_error(const char *option, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    if (option)
        fprintf(stderr, "delayswarm: %s: ", option);
    else
        fprintf(stderr, "delayswarm: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return DS_EXIT_USAGE;
}

int cli_runtime_error(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "delayswarm: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return DS_EXIT_RUNTIME;
}

int cli_input_error(const char *option, ds_status st, const char *msg, size_t max_memory) {
    if (st == DS_ERR_NOMEM)
        return cli_runtime_error("%s: out of memory", option);
    if (st == DS_ERR_TOO_BIG)
        return cli_usage_error(option,
                               "%s (a text input may hold a quarter of the memory limit, %.4g GB: "
                               "--max-memory, by default the physical memory)",
                               msg, (double)ds_memory_limit(max_memory) / 1073741824.0);
    return cli_usage_error(option, "%s", msg);
}

const char *cli_strerror(ds_status st) {
    if (st == DS_ERR_RANGE)
        return "a signal would travel farther than --signal-range, or an agent moves as fast as "
               "the signal (--signal-speed)";
    return ds_strerror(st);
}

int cli_exit_code(ds_status st) {
    switch (st) {
    case DS_OK:
        return DS_EXIT_OK;
    case DS_ERR_INVALID:
    case DS_ERR_FORMAT:
    case DS_ERR_TOO_BIG:
        return DS_EXIT_USAGE;
    default:
        return DS_EXIT_RUNTIME;
    }
}
