/*
 * childproc.h - the one way the command line runs another program: posix_spawnp with an argument
 * vector, never a shell and never a command line in a fixed buffer, so any file name (quotes,
 * dollars, semicolons, thousands of characters) reaches the child exactly as given.
 *
 * Conventions:
 *   - argv[0] is the program: searched on $PATH when it has no '/', as execvp does. The vector
 *     is passed as it is (argv[0] included) and must end with NULL.
 *   - The child's standard streams: each is inherited unless redirected. stdin can be a pipe
 *     whose write end the caller gets (cli_spawn_io.stdin_pipe), stdout and stderr a file opened
 *     for writing (created, truncated) or an already open descriptor.
 *   - Signals: the child starts with SIGPIPE, SIGINT and SIGTERM at their defaults (an ignored
 *     signal would otherwise be inherited through exec). While a stdin pipe is open, the parent
 *     ignores SIGPIPE, so a child that dies early makes cli_child_write fail with EPIPE instead of
 *     killing the caller; the previous disposition comes back in cli_child_wait.
 *   - Errors: cli_spawn returns 0 or an errno value, with a one-line reason in msg ("cannot run
 *     'ffmpeg': No such file or directory"); it never prints. A program that cannot be executed is
 *     reported by cli_spawn itself (glibc's posix_spawnp reports exec failures), not as exit 127.
 *
 * (Not named spawn.h: cli/ is on the include path, and the name would hide the system's
 * <spawn.h>.)
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_CHILDPROC_H
#define DS_CLI_CHILDPROC_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

typedef struct {
    int stdin_pipe;          /* 1: the child's stdin is a pipe; its write end in cli_child.in */
    const char *stdin_path;  /* else a file opened for reading (NULL: inherited) */
    const char *stdout_path; /* a file opened for writing (NULL: see stdout_fd) */
    int stdout_fd;           /* an open descriptor to use as stdout (-1: inherited) */
    const char *stderr_path; /* the same for stderr */
    int stderr_fd;
} cli_spawn_io;

/* The default: every stream inherited. */
cli_spawn_io cli_spawn_io_default(void);

typedef struct {
    pid_t pid;                    /* 0 when no child runs */
    int in;                       /* write end of the stdin pipe, or -1 */
    int sigpipe_saved;            /* old_sigpipe holds the disposition to restore */
    struct sigaction old_sigpipe; /* restored by cli_child_wait */
} cli_child;

/* Starts argv[0] with argv; returns 0 or an errno value (msg gets the reason). */
int cli_spawn(char *const argv[], const cli_spawn_io *io, cli_child *child, char *msg,
              size_t msg_len);
/* Writes all of buf to the child's stdin pipe; 0, or an errno value (EPIPE: the child stopped
 * reading). */
int cli_child_write(cli_child *child, const void *buf, size_t len);
/* Closes the stdin pipe (the child sees end of file); safe to call twice. */
void cli_child_close_stdin(cli_child *child);
/* Closes stdin, waits for the child and returns its exit code (0..255), 128 + N when signal N
 * killed it, or -1 when it cannot be waited for. With forward_interrupt, an interruption of this
 * process (cli_interrupted(), progress.h) is passed on to the child as SIGTERM once, and the wait
 * goes on until the child has exited: the caller never leaves a child running. */
int cli_child_wait(cli_child *child, int forward_interrupt);
/* cli_spawn then cli_child_wait; returns the exit code, or -1 with msg when it could not start. */
int cli_run(char *const argv[], const cli_spawn_io *io, int forward_interrupt, char *msg,
            size_t msg_len);

/* argv as one would type it into a shell (words with characters other than letters, digits and
 * -_./,:=+% in single quotes), malloc'ed (NULL when out of memory); for display only, never
 * executed. */
char *cli_argv_string(char *const argv[]);

#endif /* DS_CLI_CHILDPROC_H */
