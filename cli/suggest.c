/*
 * suggest.c - did-you-mean and the full-name check of long options (see suggest.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "suggest.h"

#include "errors.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define MAX_WORD 64

size_t cli_edit_distance(const char *a, const char *b) {
    size_t na = strlen(a), nb = strlen(b);
    if (na >= MAX_WORD || nb >= MAX_WORD)
        return SIZE_MAX;
    size_t d[MAX_WORD + 1][MAX_WORD + 1];
    for (size_t i = 0; i <= na; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= na; i++)
        for (size_t j = 1; j <= nb; j++) {
            size_t cost = a[i - 1] != b[j - 1];
            size_t best = d[i - 1][j - 1] + cost;
            if (d[i - 1][j] + 1 < best)
                best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[na][nb];
}

const char *cli_suggest(const char *word, const char *const *cands, size_t n) {
    size_t len = strlen(word), prefixed = 0;
    const char *prefix_of = NULL, *nearest = NULL;
    size_t best = SIZE_MAX;
    for (size_t q = 0; q < n; q++) {
        if (!cands[q])
            continue;
        if (len > 0 && !strncmp(cands[q], word, len)) {
            prefixed++;
            prefix_of = cands[q];
        }
        size_t dist = cli_edit_distance(word, cands[q]);
        if (dist < best) {
            best = dist;
            nearest = cands[q];
        }
    }
    if (prefixed == 1)
        return prefix_of;
    size_t limit = len / 3 > 1 ? len / 3 : 1;
    return best <= limit ? nearest : NULL;
}

/* The entry of lo named exactly name (len characters), or NULL. */
static const struct option *long_named(const struct option *lo, const char *name, size_t len) {
    for (; lo->name; lo++)
        if (strlen(lo->name) == len && !strncmp(lo->name, name, len))
            return lo;
    return NULL;
}

static int unknown_long(const char *arg, size_t len, const struct option *lo, const char *command) {
    const char *names[256];
    size_t n = 0;
    for (; lo->name && n < 256; lo++)
        names[n++] = lo->name;
    char word[MAX_WORD];
    size_t wl = len < MAX_WORD - 1 ? len : MAX_WORD - 1;
    memcpy(word, arg + 2, wl);
    word[wl] = '\0';
    const char *near = cli_suggest(word, names, n);
    char shown[MAX_WORD + 2];
    snprintf(shown, sizeof shown, "--%s", word);
    if (near)
        return cli_usage_error(
            shown, "unknown option; did you mean --%s? (see delayswarm %s --help)", near, command);
    return cli_usage_error(shown, "unknown option (see delayswarm %s --help)", command);
}

/* How many of the following words a cluster of short options ("-qN", "-N") takes as a value:
 * 1 when its last letter takes one and nothing follows it in the word, else 0. */
static int cluster_takes_next(const char *word, const char *shorts) {
    for (const char *c = word + 1; *c; c++) {
        const char *s = strchr(shorts, *c);
        if (s && *c != ':' && s[1] == ':')
            return c[1] == '\0';
    }
    return 0;
}

int cli_check_long_names(int argc, char **argv, const struct option *lo, const char *shorts,
                         const char *command) {
    for (int q = 1; q < argc; q++) {
        const char *a = argv[q];
        if (!strcmp(a, "--"))
            return 0;
        if (a[0] != '-' || a[1] == '\0')
            continue; /* a positional argument (getopt permutes them) or "-" */
        if (a[1] != '-') {
            q += cluster_takes_next(a, shorts);
            continue;
        }
        const char *eq = strchr(a + 2, '=');
        size_t len = eq ? (size_t)(eq - a - 2) : strlen(a + 2);
        const struct option *o = long_named(lo, a + 2, len);
        if (!o)
            return unknown_long(a, len, lo, command);
        if (o->has_arg == required_argument && !eq)
            q++;
    }
    return 0;
}
