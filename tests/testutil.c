/*
 * testutil.c - the shared test harness (see testutil.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "testutil.h"

#ifdef DS_TEST_HAVE_PNG
#include <png.h>
#endif
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int passed, failed;

int tu_check(int cond, const char *name, const char *fmt, ...) {
    if (cond) {
        passed++;
        printf("ok   %s\n", name);
    } else {
        failed++;
        printf("FAIL %s: ", name);
        va_list ap;
        va_start(ap, fmt);
        vprintf(fmt, ap);
        va_end(ap);
        printf("\n");
    }
    fflush(stdout);
    return cond;
}

int tu_finish(void) {
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

uint64_t tu_seed(void) {
    static uint64_t seed;
    static int done;
    if (!done) {
        const char *e = getenv("DS_TEST_SEED");
        seed = e ? strtoull(e, NULL, 10) : (uint64_t)time(NULL) ^ ((uint64_t)clock() << 32);
        printf("# random inputs from DS_TEST_SEED=%llu\n", (unsigned long long)seed);
        done = 1;
    }
    return seed;
}

double tu_uniform(uint64_t *state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53;
}

const char *tu_tmpdir(void) {
    static char path[512];
    if (!path[0]) {
        const char *base = getenv("TMPDIR");
        snprintf(path, sizeof path, "%s/dstest-XXXXXX", base ? base : "/tmp");
        if (!mkdtemp(path))
            path[0] = '\0';
    }
    return path;
}

unsigned char *tu_png_read(const char *path, int *w, int *h, char *why, size_t len) {
#ifdef DS_TEST_HAVE_PNG
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path)) {
        snprintf(why, len, "libpng cannot read %s: %s", path, pi.message);
        return NULL;
    }
    pi.format = PNG_FORMAT_RGB;
    unsigned char *px = malloc(PNG_IMAGE_SIZE(pi));
    if (!px) {
        png_image_free(&pi);
        snprintf(why, len, "out of memory");
        return NULL;
    }
    if (!png_image_finish_read(&pi, NULL, px, 0, NULL)) {
        free(px);
        snprintf(why, len, "libpng cannot decode %s: %s", path, pi.message);
        return NULL;
    }
    *w = (int)pi.width;
    *h = (int)pi.height;
    return px;
#else
    (void)path, (void)w, (void)h;
    snprintf(why, len, "built without libpng (pkg-config libpng not found)");
    return NULL;
#endif
}
