/*
 * atomic.c - write-to-temporary-then-rename for every output of the library (see atomic.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "atomic.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

char *ds__tmp_name(const char *path) {
    if (!path || !*path)
        return NULL;
    size_t len = strlen(path);
    char *tmp = malloc(len + 5);
    if (tmp) {
        memcpy(tmp, path, len);
        memcpy(tmp + len, ".tmp", 5);
    }
    return tmp;
}

ds_status ds__commit(const char *tmp, const char *path, ds_status st) {
    if (!tmp)
        return st;
    if (st == DS_OK && rename(tmp, path) != 0)
        st = DS_ERR_IO;
    if (st != DS_OK)
        (void)unlink(tmp);
    return st;
}
