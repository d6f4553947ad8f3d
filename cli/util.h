/*
 * util.h - helpers shared by the subcommands of the delayswarm command line: strict number
 * parsing with messages that name the option, ranges and lists, a minimal JSON writer, exit codes.
 */
#ifndef DS_CLI_UTIL_H
#define DS_CLI_UTIL_H

#include "delayswarm.h"

#include <stdio.h>
#include <stddef.h>
#include <stdint.h>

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
/* Exit code for a library status: bad input -> 2, anything else -> 1. */
int cli_exit_code(ds_status st);

/* Each returns 0 on success; on failure it prints the one-line error naming `option` and
 * returns DS_EXIT_USAGE. The number rules of options.h apply (decimal only, no spaces, '+'
 * accepted, no overflow or underflow); values must be finite unless allow_inf ("inf" only). */
int cli_parse_double(const char *option, const char *text, int allow_inf, double *out);
/* [+-]digits into a sign and a 64-bit magnitude (-0 is 0); the caller checks its type's range. */
int cli_parse_whole(const char *option, const char *text, int *negative, uint64_t *magnitude);
int cli_parse_size(const char *option, const char *text, size_t min, size_t *out);
int cli_parse_u64(const char *option, const char *text, uint64_t *out);
int cli_parse_int(const char *option, const char *text, int min, int max, int *out);
/* "A:B" -> two finite doubles with A <= B. */
int cli_parse_pair(const char *option, const char *text, double *a, double *b);
/* "A:B:n" (n evenly spaced values including both ends, n >= 1; n == 1 needs A == B) or
 * "x[,y...]" (a list). *out is malloc'ed. */
int cli_parse_values(const char *option, const char *text, double **out, size_t *count);

/* "WxH" in pixels with lo <= W, H <= hi. */
int cli_parse_geometry(const char *option, const char *text, int lo, int hi, int *w, int *h);

/* Output files appear only when complete: cli_atomic_open opens path.tmp (*tmp gets its
 * malloc'ed name; NULL and a one-line error naming option on failure); cli_atomic_close closes it
 * and, with ok, renames it to path, otherwise removes it. Returns 0 or a runtime exit code. */
FILE *cli_atomic_open(const char *option, const char *path, char **tmp);
int cli_atomic_close(FILE *f, const char *option, const char *path, char *tmp, int ok);
/* The last step of both, for a temporary written by someone else (ffmpeg): with ok renames tmp
 * to path (a one-line error naming option if that fails), otherwise or then unlinks tmp.
 * Returns 0 or a runtime exit code; tmp is not freed. */
int cli_atomic_commit(const char *option, const char *path, const char *tmp, int ok);

/* Minimal JSON writer for one flat or nested object on a stream. */
typedef struct {
    FILE *f;
    int depth;
    int first[16];
} cli_json;
void cli_json_begin(cli_json *j, FILE *f);
void cli_json_end(cli_json *j);
void cli_json_object(cli_json *j, const char *key); /* opens a nested object (key NULL in arrays) */
void cli_json_object_end(cli_json *j);
void cli_json_array(cli_json *j, const char *key);
void cli_json_array_end(cli_json *j);
void cli_json_num(cli_json *j, const char *key, double v); /* NaN/Inf written as null */
void cli_json_int(cli_json *j, const char *key, long long v);
void cli_json_str(cli_json *j, const char *key, const char *v);
void cli_json_bool(cli_json *j, const char *key, int v);

/* 0 if path names a figure format (.png, .svg, .pdf), else the usage error naming option. */
int cli_check_figure_path(const char *option, const char *path);

/* 1 if `path` ends with `ext` (case-insensitive, ext includes the dot). */
int cli_has_ext(const char *path, const char *ext);

#endif /* DS_CLI_UTIL_H */
