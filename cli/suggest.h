/*
 * suggest.h - "did you mean" for the command line: the nearest known name to a mistyped option or
 * command, and the check that every long option is spelled out in full (getopt_long would take
 * any unambiguous prefix: `--sigm 0.1` ran as `--sigma 0.1`; issue 26 item 7).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_SUGGEST_H
#define DS_CLI_SUGGEST_H

#include <getopt.h>
#include <stddef.h>

/* The optimal-string-alignment distance between a and b: insertions, deletions, substitutions
 * and transpositions of two adjacent characters, each costing 1 ("verison" -> "version" is 1).
 * Strings longer than 63 characters count as far from everything (SIZE_MAX). */
size_t cli_edit_distance(const char *a, const char *b);

/* The candidate nearest to word, or NULL when none is near: a candidate that starts with word
 * (when exactly one does), else the one at the smallest edit distance if that distance is at
 * most max(1, strlen(word) / 3) (ties: the first in the list). cands has n entries; NULL
 * entries are skipped. */
const char *cli_suggest(const char *word, const char *const *cands, size_t n);

/* Checks, before getopt_long runs, that every long option of argv (argv[0] is the command's
 * name, "--" ends the options) names an entry of lo (ended by a NULL name) in full, skipping
 * the values of the options that take one as getopt does ("--output x", "-o x", "-ox"). shorts
 * is getopt's short-option string. An unknown or abbreviated name is refused with one line
 * "delayswarm: --NAME: unknown option; did you mean --FULL? (see delayswarm COMMAND --help)"
 * (without the suggestion when nothing is near). Returns 0 or DS_EXIT_USAGE. */
int cli_check_long_names(int argc, char **argv, const struct option *lo, const char *shorts,
                         const char *command);

#endif /* DS_CLI_SUGGEST_H */
