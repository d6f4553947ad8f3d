/*
 * textin.h - the bounded reading of every text input of the library (CSV inputs, continuation
 * curves, sweep journals): a line of at most line_max bytes, a file of at most max bytes, a
 * regular file's size checked before anything is read, a pipe, FIFO or device counted as it is
 * read (so /dev/zero is refused after line_max bytes, never grown into memory).
 *
 * Conventions: ds__textin_open fills r (r->f NULL on failure); ds__textin_next gives the next
 * line, its end kept and NUL-terminated, in r->line; ds__textin_failure turns a failed next into
 * the one-line refusal naming the file and the line; ds__textin_close frees r (safe twice).
 * Errors: DS_ERR_NOMEM ("out of memory", also when fopen fails with ENOMEM), DS_ERR_IO ("cannot
 * open 'PATH': ..."), DS_ERR_TOO_BIG ("PATH: N bytes, more than the M allowed"), DS_ERR_FORMAT
 * ("PATH:LINE: a line longer than L bytes").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_TEXTIN_H
#define DS_TEXTIN_H

#include "delayswarm.h"

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    char *line;
    size_t cap, total;
    size_t max;      /* bytes of the whole file at most */
    size_t line_max; /* bytes of one line at most, its end included */
} ds__textin;

enum { DS__TEXT_EOF, DS__TEXT_OK, DS__TEXT_LONG, DS__TEXT_BIG, DS__TEXT_NOMEM };

/* Opens path for reading with the bounds max and line_max (both > 0). */
ds_status ds__textin_open(ds__textin *r, const char *path, size_t max, size_t line_max, char *msg,
                          size_t msg_len);
/* The bounds on a stream already open (not closed by ds__textin_close; r->f is the caller's). */
void ds__textin_attach(ds__textin *r, FILE *f, size_t max, size_t line_max);
/* DS__TEXT_OK with the line in r->line and its length in *got, DS__TEXT_EOF, or the bound hit
 * (DS__TEXT_LONG, DS__TEXT_BIG) or DS__TEXT_NOMEM. */
int ds__textin_next(ds__textin *r, size_t *got);
ds_status ds__textin_failure(int e, const ds__textin *r, const char *path, size_t lineno, char *msg,
                             size_t msg_len);
void ds__textin_close(ds__textin *r);

#endif /* DS_TEXTIN_H */
