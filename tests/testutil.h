/*
 * testutil.h - the tiny harness every test program shares: checks that count, a closing line
 * "N passed, M failed" that CI reads, and helpers for fresh random inputs, temp directories and
 * decoding the PNGs the figure tests write.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_TESTUTIL_H
#define DS_TESTUTIL_H

#include <stddef.h>
#include <stdint.h>

/* A delay law by its first five fields (kind, mu, sigma, lower, upper), the others zero. */
#define TU_DIST(k, m, s, lo, up)                                                                   \
    { .kind = (k), .mu = (m), .sigma = (s), .lower = (lo), .upper = (up) }

/* Records one case; prints "ok   name" or "FAIL name: detail". Returns cond. */
int tu_check(int cond, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Prints the closing line and returns the process exit code. */
int tu_finish(void);
/* A seed for fresh random inputs: $DS_TEST_SEED if set, else from the clock; printed once so a
 * failure can be replayed. */
uint64_t tu_seed(void);
/* Uniform in [0, 1) from a splitmix64 state (test inputs only, not the library's generator). */
double tu_uniform(uint64_t *state);
/* mkdtemp under $TMPDIR or /tmp; the path lives until exit. */
const char *tu_tmpdir(void);
/* The PNG at path as RGB rows, top to bottom (malloc'd; the caller frees), its size in *w, *h;
 * NULL with the reason in why when it cannot be read, or when the test was built without libpng
 * (targets that link it define DS_TEST_HAVE_PNG). */
unsigned char *tu_png_read(const char *path, int *w, int *h, char *why, size_t len);

#endif /* DS_TESTUTIL_H */
