/*
 * fuzz_checkpoint.c - libFuzzer harness of ds_swarm_checkpoint_read (the checkpoint reader with
 * a memory limit and a reason; ds_swarm_checkpoint_load is it without them).
 *
 * The input's first byte chooses the mode, the rest is the file:
 *   even  the file as it is: almost every mutation then fails the FNV-1a checksum, which the
 *         reader checks, with the length the header implies, before allocating anything large
 *         (what a damaged file reaches in real use);
 *   odd   the harness first rewrites the last 8 bytes with the checksum of the bytes before
 *         them, so that mutations of the header and the arrays get past the checksum and
 *         reach the checks behind it, and the loaded swarm is used.
 * A refusal is one of the documented statuses with a one-line reason that does not name the
 * file. A loaded swarm must be usable: it is summarised, snapshotted (ds_history), saved, loaded
 * again (a saved checkpoint always loads), and both copies take the same steps bit for bit.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "fuzz_input.h"

#include "delayswarm.h"

#include <math.h>

/* The reader's memory limit: a run estimated above it is DS_ERR_TOO_BIG before allocating, so
 * with scripts/fuzz.sh's -rss_limit_mb=1024 an estimate far below the real need shows as an
 * out-of-memory. */
#define MAX_MEMORY ((size_t)256 << 20)

/* FNV-1a 64, as checkpoint.c computes it over everything before the checksum. */
static void fix_checksum(uint8_t *b, size_t size) {
    if (size < 8)
        return;
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t q = 0; q < size - 8; q++) {
        h ^= b[q];
        h *= 0x100000001b3ull;
    }
    memcpy(b + size - 8, &h, 8);
}

static char saved_path[4096];

static void remove_saved(void) {
    remove(saved_path);
}

/* A second checkpoint file (save writes PATH.tmp and renames, so not a memfd). */
static const char *save_path(void) {
    if (!saved_path[0]) {
        snprintf(saved_path, sizeof saved_path, "%s/ds-fuzz-ckpt-%ld", fuzz_dir(), (long)getpid());
        atexit(remove_saved);
    }
    return saved_path;
}

static void use(ds_swarm *s) {
    ds_swarm_set_threads(s, 1);
    ds_summary sm;
    (void)ds_swarm_summary(s, NULL, &sm); /* DS_ERR_STATE without a window is fine */
    ds_history *h = NULL;
    if (ds_history_create(s, &h) == DS_OK) {
        double out[2];
        ds_history_eval(h, 0, -0.5 * ds_swarm_params(s)->dt, out);
        ds_history_eval(h, ds_swarm_n(s) - 1, -1e9, out);
        ds_history_free(h);
    }
    const char *path = save_path();
    if (ds_swarm_checkpoint_save(s, path) != DS_OK)
        fuzz_fail("a loaded checkpoint cannot be saved");
    ds_swarm *t = NULL;
    if (ds_swarm_checkpoint_read(path, MAX_MEMORY, &t, NULL, 0) != DS_OK)
        fuzz_fail("a saved checkpoint does not load");
    ds_swarm_set_threads(t, 1);
    size_t n = ds_swarm_n(s);
    double *a = malloc(n * 2 * sizeof *a), *b = malloc(n * 2 * sizeof *b);
    for (int k = 0; k < 3 && a && b; k++) {
        ds_status x = ds_swarm_step(s), y = ds_swarm_step(t);
        ds_swarm_positions(s, a);
        ds_swarm_positions(t, b);
        if (x != y || memcmp(a, b, n * 2 * sizeof *a) != 0)
            fuzz_fail("a saved and reloaded checkpoint steps differently");
    }
    free(a);
    free(b);
    ds_swarm_free(t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (size < 1)
        return 0;
    uint8_t *file = malloc(size);
    if (!file)
        return 0;
    memcpy(file, data + 1, size - 1);
    if (data[0] & 1)
        fix_checksum(file, size - 1);
    const char *path = fuzz_file(file, size - 1);
    free(file);
    ds_swarm *s = NULL;
    char msg[256] = "";
    ds_status st = ds_swarm_checkpoint_read(path, MAX_MEMORY, &s, msg, sizeof msg);
    if (st != DS_OK) {
        if (s)
            fuzz_fail("a refused checkpoint returns a swarm");
        if (st != DS_ERR_FORMAT && st != DS_ERR_NOMEM && st != DS_ERR_IO && st != DS_ERR_TOO_BIG)
            fuzz_fail("a refused checkpoint gives a status outside its contract");
        if (!msg[0] || strchr(msg, '\n') || strstr(msg, path))
            fuzz_fail("a refused checkpoint's reason is empty, not one line, or names the file");
        return 0;
    }
    use(s);
    ds_swarm_free(s);
    return 0;
}
