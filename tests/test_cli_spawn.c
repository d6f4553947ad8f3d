/*
 * test_cli_childproc.c - the child-process helper (cli/paper/childproc.c). The child is this same
 * program started in a helper mode (argv[1] = "--child"), so every check sees exactly what the
 * child received: the argument vector byte for byte (quotes, dollars, semicolons, an empty word, a
 * newline, 3000 characters), exit codes and signals, a missing program as a clear error, stdin
 * as a pipe (more than a pipe buffer), a child that stops reading (EPIPE, not SIGPIPE), stdout and
 * stderr to files, and an interruption forwarded to the child.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "run_simulation.h"
#include "paper/childproc.h"
#include "testutil.h"

#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---------------------------------------------------------------- child modes */

static int child_main(int argc, char **argv) {
    const char *mode = argv[2];
    if (!strcmp(mode, "echo")) { /* every further argument, each ended by a NUL byte */
        for (int k = 3; k < argc; k++)
            fwrite(argv[k], 1, strlen(argv[k]) + 1, stdout);
        return 0;
    }
    if (!strcmp(mode, "exit"))
        return atoi(argv[3]);
    if (!strcmp(mode, "kill"))
        raise(SIGKILL);
    if (!strcmp(mode, "count")) { /* bytes on stdin and their sum */
        unsigned long long n = 0, sum = 0;
        int c;
        while ((c = getchar()) != EOF) {
            n++;
            sum += (unsigned)c;
        }
        printf("%llu %llu\n", n, sum);
        return 0;
    }
    if (!strcmp(mode, "stderr")) {
        fprintf(stderr, "%s\n", argv[3]);
        return 0;
    }
    if (!strcmp(mode, "sleep")) {
        sleep(30);
        return 0;
    }
    return 99;
}

/* ---------------------------------------------------------------- checks */

static char self[4096];

static char *slurp(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    char *buf = malloc(1 << 20);
    *len = 0;
    if (f && buf)
        *len = fread(buf, 1, 1 << 20, f);
    if (f)
        fclose(f);
    return buf;
}

static void check_argv(const char *dir) {
    static char longw[3001];
    for (int k = 0; k < 3000; k++)
        longw[k] = "'\"$;` \\"[k % 7];
    char *words[] = {"plain", "two words", "it's",      "\"dq\"", "$HOME",
                     "a;b",   "",          "new\nline", "*",      longw};
    size_t nw = sizeof words / sizeof words[0];
    char *argv[16] = {self, "--child", "echo"};
    for (size_t k = 0; k < nw; k++)
        argv[3 + k] = words[k];
    argv[3 + nw] = NULL;
    char out[512], msg[256];
    snprintf(out, sizeof out, "%s/echo.out", dir);
    cli_spawn_io io = cli_spawn_io_default();
    io.stdout_path = out;
    int rc = cli_run(argv, &io, 0, msg, sizeof msg);
    size_t len, at = 0, k = 0;
    char *got = slurp(out, &len);
    int same = 1;
    for (; k < nw && at < len; k++) {
        same &= strcmp(got + at, words[k]) == 0;
        at += strlen(got + at) + 1;
    }
    tu_check(rc == 0 && same && k == nw && at == len, "argument vector passed exactly",
             "rc %d, %zu of %zu words, %zu of %zu bytes", rc, k, nw, at, len);
    free(got);
}

static void check_exit_codes(void) {
    char msg[256];
    const int codes[] = {0, 1, 2, 3, 255};
    for (size_t k = 0; k < sizeof codes / sizeof codes[0]; k++) {
        char num[16];
        snprintf(num, sizeof num, "%d", codes[k]);
        char *argv[] = {self, "--child", "exit", num, NULL};
        int rc = cli_run(argv, NULL, 0, msg, sizeof msg);
        tu_check(rc == codes[k], "exit code passed back", "want %d got %d", codes[k], rc);
    }
    char *kill_argv[] = {self, "--child", "kill", NULL};
    int rc = cli_run(kill_argv, NULL, 0, msg, sizeof msg);
    tu_check(rc == 128 + SIGKILL, "killed child: 128 + signal", "got %d", rc);
    char *true_argv[] = {"true", NULL};
    rc = cli_run(true_argv, NULL, 0, msg, sizeof msg);
    tu_check(rc == 0, "a program without '/' is found on PATH", "rc %d: %s", rc, msg);
}

static void check_missing(void) {
    char msg[256] = "";
    char *argv[] = {"delayswarm-no-such-program", "x", NULL};
    cli_child c;
    int e = cli_spawn(argv, NULL, &c, msg, sizeof msg);
    tu_check(e == ENOENT && c.pid == 0 &&
                 !strcmp(msg, "cannot run 'delayswarm-no-such-program': No such file or directory"),
             "missing program: ENOENT and a clear message", "e %d msg '%s'", e, msg);
    char *argv2[] = {"/nonexistent/dir/prog", NULL};
    int rc = cli_run(argv2, NULL, 0, msg, sizeof msg);
    tu_check(rc == -1 && strstr(msg, "'/nonexistent/dir/prog'"), "missing path: -1 and message",
             "rc %d msg '%s'", rc, msg);
    char *none[] = {NULL};
    tu_check(cli_spawn(none, NULL, &c, msg, sizeof msg) == EINVAL, "empty vector refused", "%s",
             msg);
}

static void check_stdin_pipe(const char *dir) {
    char out[512], msg[256], line[128] = "";
    snprintf(out, sizeof out, "%s/count.out", dir);
    char *argv[] = {self, "--child", "count", NULL};
    cli_spawn_io io = cli_spawn_io_default();
    io.stdin_pipe = 1;
    io.stdout_path = out;
    cli_child c;
    int e = cli_spawn(argv, &io, &c, msg, sizeof msg);
    /* 5 MB in 1 MB writes: far more than a pipe buffer, so the writes must wait for the reader. */
    static unsigned char buf[1 << 20];
    unsigned long long sum = 0, total = 0;
    for (size_t k = 0; k < sizeof buf; k++)
        buf[k] = (unsigned char)(k * 2654435761u >> 24);
    for (int rep = 0; rep < 5 && !e; rep++) {
        e = cli_child_write(&c, buf, sizeof buf);
        total += sizeof buf;
    }
    for (size_t k = 0; k < sizeof buf; k++)
        sum += 5ull * buf[k];
    int rc = cli_child_wait(&c, 0);
    FILE *f = fopen(out, "r");
    if (f) {
        if (!fgets(line, sizeof line, f))
            line[0] = '\0';
        fclose(f);
    }
    char want[128];
    snprintf(want, sizeof want, "%llu %llu\n", total, sum);
    tu_check(e == 0 && rc == 0 && !strcmp(line, want), "stdin pipe: 5 MB arrive intact",
             "e %d rc %d got '%s' want '%s'", e, rc, line, want);
    tu_check(c.in == -1 && c.pid == 0, "wait closes the pipe and forgets the child", "in %d", c.in);
}

static void check_epipe(void) {
    char msg[256];
    char *argv[] = {self, "--child", "exit", "0", NULL};
    cli_spawn_io io = cli_spawn_io_default();
    io.stdin_pipe = 1;
    cli_child c;
    int e = cli_spawn(argv, &io, &c, msg, sizeof msg);
    static unsigned char buf[1 << 20];
    /* The child exits without reading: the writes fail with EPIPE (SIGPIPE would kill us). */
    for (int rep = 0; rep < 8 && !e; rep++)
        e = cli_child_write(&c, buf, sizeof buf);
    struct sigaction during, after;
    sigaction(SIGPIPE, NULL, &during);
    int rc = cli_child_wait(&c, 0);
    sigaction(SIGPIPE, NULL, &after);
    tu_check(e == EPIPE && rc == 0, "child that stops reading: EPIPE, not SIGPIPE", "e %d rc %d", e,
             rc);
    tu_check(during.sa_handler == SIG_IGN && after.sa_handler == SIG_DFL,
             "SIGPIPE ignored only while the pipe is open", "during %p after %p",
             (void *)(intptr_t)during.sa_handler, (void *)(intptr_t)after.sa_handler);
}

static void check_stderr_and_quoting(const char *dir) {
    char err[512], msg[256];
    snprintf(err, sizeof err, "%s/err.log", dir);
    char *argv[] = {self, "--child", "stderr", "to the log", NULL};
    cli_spawn_io io = cli_spawn_io_default();
    io.stderr_path = err;
    int rc = cli_run(argv, &io, 0, msg, sizeof msg);
    size_t len;
    char *got = slurp(err, &len);
    tu_check(rc == 0 && len == 11 && !memcmp(got, "to the log\n", 11), "stderr to a file",
             "rc %d len %zu", rc, len);
    free(got);
    char *words[] = {"delayswarm", "--out", "a b", "it's", "$x", "", "x,y:z=1", NULL};
    char *s = cli_argv_string(words);
    const char *want = "delayswarm --out 'a b' 'it'\\''s' '$x' '' x,y:z=1";
    tu_check(s && !strcmp(s, want), "argv shown as typed", "got <%s> want <%s>", s ? s : "", want);
    free(s);
}

/* Last: the interruption flag stays set for the rest of the process. */
static void check_forward(void) {
    char msg[256];
    char *argv[] = {self, "--child", "sleep", NULL};
    cli_catch_signals();
    cli_child c;
    int e = cli_spawn(argv, NULL, &c, msg, sizeof msg);
    raise(SIGTERM); /* sets the flag through the handler */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int rc = e ? -2 : cli_child_wait(&c, 1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    tu_check(cli_interrupted() && rc == 128 + SIGTERM && secs < 5.0,
             "interruption forwarded to the child as SIGTERM", "rc %d after %.2f s", rc, secs);
}

int main(int argc, char **argv) {
    if (argc >= 3 && !strcmp(argv[1], "--child"))
        return child_main(argc, argv);
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return 1;
    self[n] = '\0';
    const char *dir = tu_tmpdir();
    check_argv(dir);
    check_exit_codes();
    check_missing();
    check_stdin_pipe(dir);
    check_epipe();
    check_stderr_and_quoting(dir);
    check_forward();
    return tu_finish();
}
