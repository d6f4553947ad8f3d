/*
 * childproc.c - running child programs with an argument vector (childproc.h).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define _GNU_SOURCE /* pipe2 */
#include "childproc.h"
#include "run_simulation.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

/* How often cli_child_wait looks at the interruption flag while a child runs. Polling (rather than
 * a blocking waitpid woken by EINTR) cannot miss a signal that arrives just before the wait. */
#define WAIT_POLL_NS 10000000L

cli_spawn_io cli_spawn_io_default(void) {
    cli_spawn_io io;
    memset(&io, 0, sizeof io);
    io.stdout_fd = -1;
    io.stderr_fd = -1;
    return io;
}

/* The redirection of one output stream (fd 1 or 2). */
static int add_output(posix_spawn_file_actions_t *fa, int target, const char *path, int fd) {
    if (path)
        return posix_spawn_file_actions_addopen(fa, target, path, O_WRONLY | O_CREAT | O_TRUNC,
                                                0644);
    if (fd >= 0 && fd != target)
        return posix_spawn_file_actions_adddup2(fa, fd, target);
    return 0;
}

static int set_actions(posix_spawn_file_actions_t *fa, const cli_spawn_io *io, const int pfd[2]) {
    int e = 0;
    if (io->stdin_pipe)
        e = posix_spawn_file_actions_adddup2(fa, pfd[0], STDIN_FILENO);
    else if (io->stdin_path)
        e = posix_spawn_file_actions_addopen(fa, STDIN_FILENO, io->stdin_path, O_RDONLY, 0);
    if (!e)
        e = add_output(fa, STDOUT_FILENO, io->stdout_path, io->stdout_fd);
    if (!e)
        e = add_output(fa, STDERR_FILENO, io->stderr_path, io->stderr_fd);
    return e;
}

/* The child starts with the signals a shell would give it: default dispositions, none blocked. */
static int set_attrs(posix_spawnattr_t *at) {
    sigset_t def, none;
    sigemptyset(&def);
    sigaddset(&def, SIGPIPE);
    sigaddset(&def, SIGINT);
    sigaddset(&def, SIGTERM);
    sigemptyset(&none);
    int e = posix_spawnattr_setsigdefault(at, &def);
    if (!e)
        e = posix_spawnattr_setsigmask(at, &none);
    if (!e)
        e = posix_spawnattr_setflags(at, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    return e;
}

int cli_spawn(char *const argv[], const cli_spawn_io *io, cli_child *child, char *msg,
              size_t msg_len) {
    cli_spawn_io inherit = cli_spawn_io_default();
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t at;
    int pfd[2] = {-1, -1}, e;

    memset(child, 0, sizeof *child);
    child->in = -1;
    if (!io)
        io = &inherit;
    if (!argv || !argv[0]) {
        snprintf(msg, msg_len, "no program to run");
        return EINVAL;
    }
    if (io->stdin_pipe && pipe2(pfd, O_CLOEXEC) != 0) {
        e = errno;
        snprintf(msg, msg_len, "cannot make a pipe for '%s': %s", argv[0], strerror(e));
        return e;
    }
    posix_spawn_file_actions_init(&fa);
    posix_spawnattr_init(&at);
    e = set_actions(&fa, io, pfd);
    if (!e)
        e = set_attrs(&at);
    if (!e)
        e = posix_spawnp(&child->pid, argv[0], &fa, &at, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
    if (pfd[0] >= 0)
        close(pfd[0]);
    if (e) {
        if (pfd[1] >= 0)
            close(pfd[1]);
        child->pid = 0;
        snprintf(msg, msg_len, "cannot run '%s': %s", argv[0], strerror(e));
        return e;
    }
    if (io->stdin_pipe) {
        struct sigaction ign;
        memset(&ign, 0, sizeof ign);
        ign.sa_handler = SIG_IGN;
        sigemptyset(&ign.sa_mask);
        child->sigpipe_saved = sigaction(SIGPIPE, &ign, &child->old_sigpipe) == 0;
        child->in = pfd[1];
    }
    return 0;
}

int cli_child_write(cli_child *child, const void *buf, size_t len) {
    const char *p = buf;
    if (child->in < 0)
        return EBADF;
    while (len > 0) {
        ssize_t w = write(child->in, p, len);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        p += w;
        len -= (size_t)w;
    }
    return 0;
}

void cli_child_close_stdin(cli_child *child) {
    if (child->in >= 0)
        close(child->in);
    child->in = -1;
}

static int exit_code(int status) {
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return -1;
}

int cli_child_wait(cli_child *child, int forward_interrupt) {
    const struct timespec poll = {0, WAIT_POLL_NS};
    int status = 0, sent = 0, rc = -1;

    cli_child_close_stdin(child);
    while (child->pid > 0) {
        pid_t r = waitpid(child->pid, &status, forward_interrupt ? WNOHANG : 0);
        if (r == child->pid) {
            rc = exit_code(status);
            break;
        }
        if (r < 0 && errno != EINTR)
            break;
        if (forward_interrupt && !sent && cli_interrupted()) {
            kill(child->pid, SIGTERM);
            sent = 1;
        }
        if (forward_interrupt)
            nanosleep(&poll, NULL);
    }
    child->pid = 0;
    if (child->sigpipe_saved)
        sigaction(SIGPIPE, &child->old_sigpipe, NULL);
    child->sigpipe_saved = 0;
    return rc;
}

int cli_run(char *const argv[], const cli_spawn_io *io, int forward_interrupt, char *msg,
            size_t msg_len) {
    cli_child c;
    if (cli_spawn(argv, io, &c, msg, msg_len) != 0)
        return -1;
    return cli_child_wait(&c, forward_interrupt);
}

/* 1 if the word needs quotes to reach a shell as it is. */
static int needs_quotes(const char *w) {
    if (!*w)
        return 1;
    for (; *w; w++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./,:=+%", *w))
            return 1;
    return 0;
}

char *cli_argv_string(char *const argv[]) {
    size_t len = 1;
    for (size_t k = 0; argv[k]; k++)
        len += 4 * strlen(argv[k]) + 3; /* every ' becomes '\'' ; two quotes and a space */
    char *s = malloc(len), *p = s;
    if (!s)
        return NULL;
    for (size_t k = 0; argv[k]; k++) {
        const char *w = argv[k];
        if (k)
            *p++ = ' ';
        if (!needs_quotes(w)) {
            p = stpcpy(p, w);
            continue;
        }
        *p++ = '\'';
        for (; *w; w++)
            p = *w == '\'' ? stpcpy(p, "'\\''") : (*p = *w, p + 1);
        *p++ = '\'';
    }
    *p = '\0';
    return s;
}
