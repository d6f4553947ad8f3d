/*
 * paths.c - collisions between the files of one command line (see paths.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
/* realpath() is XSI. */
#define _XOPEN_SOURCE 700

#include "paths.h"
#include "errors.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

/* The canonical name of path into out: realpath() if it exists, else the real path of its
 * directory (which must exist for the file to be written at all) plus its last component; as
 * given when neither resolves (the write then fails with its own message). */
static void canonical(const char *path, char *out, size_t len) {
    char buf[PATH_MAX];
    if (realpath(path, buf)) {
        snprintf(out, len, "%s", buf);
        return;
    }
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    char dir[PATH_MAX];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (realpath(dir, buf))
        snprintf(out, len, "%s/%s", strcmp(buf, "/") ? buf : "", base);
    else
        snprintf(out, len, "%s", path);
}

int cli_same_file(const char *a, const char *b) {
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    char ca[PATH_MAX + 256], cb[PATH_MAX + 256];
    canonical(a, ca, sizeof ca);
    canonical(b, cb, sizeof cb);
    return strcmp(ca, cb) == 0;
}

int cli_check_paths(const cli_path *paths, size_t n) {
    for (size_t i = 0; i < n; i++) {
        if (!paths[i].path || !*paths[i].path)
            continue;
        for (size_t j = i + 1; j < n; j++) {
            if (!paths[j].path || !*paths[j].path || (paths[i].is_input && paths[j].is_input))
                continue;
            if (!cli_same_file(paths[i].path, paths[j].path))
                continue;
            /* Name the output; with an input, say that it would be overwritten. */
            const cli_path *out = paths[i].is_input ? &paths[j] : &paths[i];
            const cli_path *other = out == &paths[i] ? &paths[j] : &paths[i];
            return cli_usage_error(out->option, "'%s' is the same file as %s '%s'%s", out->path,
                                   other->option, other->path,
                                   other->is_input ? " (an input would be overwritten)"
                                                   : " (two outputs in one file)");
        }
    }
    return 0;
}
