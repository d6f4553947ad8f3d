/*
 * textin.c - the bounded reading of the library's text inputs (see textin.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "textin.h"
#include "internal.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

ds_status ds__textin_open(ds__textin *r, const char *path, size_t max, size_t line_max, char *msg,
                          size_t msg_len) {
    memset(r, 0, sizeof *r);
    r->max = max;
    r->line_max = line_max;
    r->f = fopen(path, "r");
    if (!r->f && errno == ENOMEM) /* the machine's failure (stdio's buffer), not the file's */
        return ds__say(msg, msg_len, DS_ERR_NOMEM, "out of memory");
    if (!r->f)
        return ds__say(msg, msg_len, DS_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(r->f), &sb) == 0 && S_ISREG(sb.st_mode) && (uintmax_t)sb.st_size > r->max)
        return ds__say(msg, msg_len, DS_ERR_TOO_BIG, "%s: %jd bytes, more than the %zu allowed",
                       path, (intmax_t)sb.st_size, r->max);
    return DS_OK;
}

void ds__textin_attach(ds__textin *r, FILE *f, size_t max, size_t line_max) {
    memset(r, 0, sizeof *r);
    r->f = f;
    r->max = max;
    r->line_max = line_max;
}

int ds__textin_next(ds__textin *r, size_t *got) {
    size_t n = 0;
    int c = EOF;
    while (n < r->line_max && (c = getc_unlocked(r->f)) != EOF) {
        if (r->total++ >= r->max)
            return DS__TEXT_BIG;
        if (n + 2 > r->cap) {
            size_t nc = r->cap ? 2 * r->cap : 256;
            char *nl = realloc(r->line, nc);
            if (!nl)
                return DS__TEXT_NOMEM;
            r->line = nl;
            r->cap = nc;
        }
        r->line[n++] = (char)c;
        if (c == '\n')
            break;
    }
    if (n == r->line_max && c != '\n')
        return DS__TEXT_LONG;
    if (n == 0)
        return DS__TEXT_EOF;
    r->line[n] = '\0';
    *got = n;
    return DS__TEXT_OK;
}

ds_status ds__textin_failure(int e, const ds__textin *r, const char *path, size_t lineno, char *msg,
                             size_t msg_len) {
    if (e == DS__TEXT_NOMEM)
        return ds__say(msg, msg_len, DS_ERR_NOMEM, "%s:%zu: out of memory", path, lineno);
    if (e == DS__TEXT_LONG)
        return ds__say(msg, msg_len, DS_ERR_FORMAT, "%s:%zu: a line longer than %zu bytes", path,
                       lineno, r->line_max);
    return ds__say(msg, msg_len, DS_ERR_TOO_BIG, "%s: more than %zu bytes, the most allowed", path,
                   r->max);
}

void ds__textin_close(ds__textin *r) {
    if (r->f)
        fclose(r->f);
    r->f = NULL;
    free(r->line);
    r->line = NULL;
    r->cap = 0;
}
