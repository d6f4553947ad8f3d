/*
 * fuzz_input.h - what every harness in fuzz/ shares: the readers take paths, so each input is
 * written to one file that is rewritten for every input. It lies in $TMPDIR (scripts/fuzz.sh
 * points that at a scratch folder on /dev/shm, in memory, and removes it afterwards), else in
 * /dev/shm, else in /tmp, and is unlinked at a normal exit (a crash leaves it to the script).
 * Not a memfd (/proc/self/fd/N): HDF5 resolves the path of a file it opens and fails on the
 * link target of a memfd ("/memfd:... (deleted)").
 *
 * A harness reports a broken contract (something a reader returned that its header says it
 * cannot) with fuzz_fail, which aborts: libFuzzer then saves the input as a crash.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_FUZZ_INPUT_H
#define DS_FUZZ_INPUT_H

#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fuzz_path[4096];
static int fuzz_fd = -1;

static void fuzz_unlink(void) {
    unlink(fuzz_path);
}

/* A directory for the harness's files: $TMPDIR, /dev/shm or /tmp. */
static const char *fuzz_dir(void) {
    const char *dir = getenv("TMPDIR");
    if (dir && *dir)
        return dir;
    return access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
}

static void fuzz_open(void) {
    snprintf(fuzz_path, sizeof fuzz_path, "%s/ds-fuzz-XXXXXX", fuzz_dir());
    fuzz_fd = mkstemp(fuzz_path);
    if (fuzz_fd < 0) {
        perror("fuzz: cannot create the input file");
        abort();
    }
    atexit(fuzz_unlink);
}

/* The path of a file that holds exactly data[0 .. size). */
__attribute__((unused)) static const char *fuzz_file(const uint8_t *data, size_t size) {
    if (fuzz_fd < 0)
        fuzz_open();
    if (ftruncate(fuzz_fd, 0) != 0 || (size && pwrite(fuzz_fd, data, size, 0) != (ssize_t)size)) {
        perror("fuzz: cannot write the input file");
        abort();
    }
    return fuzz_path;
}

static void fuzz_fail(const char *what) {
    fprintf(stderr, "fuzz: contract broken: %s\n", what);
    abort();
}

#endif
