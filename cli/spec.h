/*
 * spec.h - the NAME[:key=value,...] specifications of the command line (--delay-law SPEC,
 * --graph SPEC): one table per option lists its names, each name's kind and keys, where each
 * key's number goes and whether the name takes a file instead of keys. One parser (cli_spec_parse)
 * reads them all with the number rules of every option (options.h) and names the option and the
 * key in its messages; one printer (cli_spec_describe) writes a resolved value back as a SPEC.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_SPEC_H
#define DS_CLI_SPEC_H

#include <stddef.h>

typedef enum { CLI_KEY_DOUBLE, CLI_KEY_SIZE } cli_key_type;

typedef struct {
    const char *key;
    size_t off; /* of the value in the target struct */
    cli_key_type type;
} cli_spec_key;

typedef struct {
    const char *name;     /* on the command line */
    int kind;             /* the enum value the name stands for */
    cli_spec_key keys[6]; /* terminated by a NULL key (or all six used) */
    const char *file;     /* NULL: keys; else the prefix before a path ("file=" for
                             empirical:file=PATH, "" for file:PATH): everything after it is the
                             path, commas and colons included */
} cli_spec_row;

typedef struct cli_spec_table {
    const char *what; /* "delay law", "graph": for messages */
    const cli_spec_row *rows;
    size_t nrows;
    size_t size;     /* of the target struct */
    size_t kind_off; /* of the int-sized enum in it */
    /* NULL, or the library's name of a kind, accepted as well as the row's (the delay law's
     * "truncated_gaussian" for "gauss"); the messages and the printer use the row's name. */
    const char *(*lib_name)(int kind);
} cli_spec_table;

/* Parses spec into target (its kind and the keys given; nothing changes on error), and points
 * *file at the path inside spec for a file form (else NULL). 0, or DS_EXIT_USAGE after one line
 * naming opt ("--graph: er has no key 'k' (keys: p)", "--delay-law shape: 'x' is not a decimal
 * number"). */
int cli_spec_parse(const char *opt, const cli_spec_table *t, const char *spec, void *target,
                   const char **file);
/* The row of an enum value, or NULL. */
const cli_spec_row *cli_spec_row_of(const cli_spec_table *t, int kind);
/* target's value as a SPEC ("uniform:lo=1,hi=3"; a file form as "NAME (file)"), the shortest
 * numbers that read back. */
void cli_spec_describe(const cli_spec_table *t, const void *target, char *buf, size_t cap);

#endif /* DS_CLI_SPEC_H */
