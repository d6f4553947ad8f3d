/*
 * numbers.h - strict parsing of the numbers given on the command line: reals, whole numbers,
 * pairs "A:B", ranges "A:B:n" and lists "x,y,...", and geometries "WxH", each failure a one-line
 * message naming the option (the number rules of options.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_NUMBERS_H
#define DS_CLI_NUMBERS_H

#include "errors.h"

#include <stddef.h>
#include <stdint.h>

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

#endif /* DS_CLI_NUMBERS_H */
