/*
 * output_file.c - output files written whole or not at all, and figure extensions (see
 * output_file.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "output_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

FILE *cli_atomic_open(const char *option, const char *path, char **tmp) {
    size_t len = strlen(path) + 8;
    *tmp = malloc(len);
    if (!*tmp) {
        cli_runtime_error("out of memory");
        return NULL;
    }
    snprintf(*tmp, len, "%s.tmp", path);
    FILE *f = fopen(*tmp, "w");
    if (!f) {
        cli_runtime_error("%s: cannot write '%s': %s", option, path, strerror(errno));
        free(*tmp);
        *tmp = NULL;
    }
    return f;
}

int cli_atomic_commit(const char *option, const char *path, const char *tmp, int ok) {
    int rc = 0;
    if (ok && rename(tmp, path) != 0) {
        rc = cli_runtime_error("%s: cannot rename to '%s': %s", option, path, strerror(errno));
        ok = 0;
    }
    if (!ok)
        unlink(tmp);
    return rc;
}

int cli_atomic_close(FILE *f, const char *option, const char *path, char *tmp, int ok) {
    int rc = 0;
    if (!f) {
        free(tmp);
        return 0;
    }
    /* A write error flagged while writing (any output larger than the stdio buffer on a full
     * disk) or by the final flush of fclose fails the file here, with its message (issue 30). */
    int werr = ferror(f);
    errno = 0;
    int cerr = fclose(f) != 0;
    if ((werr || cerr) && ok) {
        rc = cli_runtime_error("%s: cannot write '%s': %s", option, path,
                               errno ? strerror(errno) : "write error");
        ok = 0;
    }
    int crc = cli_atomic_commit(option, path, tmp, ok);
    free(tmp);
    return rc ? rc : crc;
}

int cli_check_figure_path(const char *option, const char *path) {
    if (cli_has_ext(path, ".png") || cli_has_ext(path, ".svg") || cli_has_ext(path, ".pdf"))
        return 0;
    return cli_usage_error(
        option, "'%s': the format is taken from the extension: .png, .svg or .pdf", path);
}

int cli_has_ext(const char *path, const char *ext) {
    size_t lp = strlen(path), le = strlen(ext);
    return lp > le && strcasecmp(path + lp - le, ext) == 0;
}
