/*
 * test_csv.c - the strict CSV reader: well-formed files in several spellings, and every kind of
 * malformed file rejected with the line named.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct {
    const char *name;
    const char *text;
    size_t cols; /* requested, 0 = any */
    ds_status expect;
    size_t rows, ncols; /* on success */
    double last;        /* last value read, on success */
    const char *msg;    /* substring of the message, on failure */
} ccase;

static const ccase cases[] = {
    {"plain 2x2", "1,2\n3,4\n", 0, DS_OK, 2, 2, 4.0, NULL},
    {"header line skipped", "x,y\n1,2\n", 2, DS_OK, 1, 2, 2.0, NULL},
    {"spaces, CRLF, blank lines", " 1 , 2\r\n\n3,\t4\r\n\n", 0, DS_OK, 2, 2, 4.0, NULL},
    {"exponents and signs", "-1e-3,+2.5E2\n", 0, DS_OK, 1, 2, 250.0, NULL},
    {"no trailing newline", "1,2,3", 3, DS_OK, 1, 3, 3.0, NULL},
    {"ragged row", "1,2\n3\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: 1 values, expected 2"},
    {"wrong column count", "1,2,3\n", 2, DS_ERR_FORMAT, 0, 0, 0, "expected 2"},
    {"text field", "1,2\n3,abc\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: field 2 is not a number"},
    {"nan field", "1,nan\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: field 2: non-finite"},
    {"inf field", "inf,1\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: field 1: non-finite"},
    {"trailing garbage", "1,2x\n", 0, DS_ERR_FORMAT, 0, 0, 0, "unexpected character"},
    {"empty field", "1,,2\n", 0, DS_ERR_FORMAT, 0, 0, 0, "field 2"},
    {"empty file", "", 0, DS_ERR_FORMAT, 0, 0, 0, "no data rows"},
    {"header only", "x,y\n", 0, DS_ERR_FORMAT, 0, 0, 0, "no data rows"},
    /* A first row of NaN or Inf is data (and refused), not a header. */
    {"NaN first row", "NaN,1\n2,3\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: field 1: non-finite"},
    {"Inf first row", "Inf,1\n2,3\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: field 1: non-finite"},
    {"-infinity first row", " -infinity, 1\n", 0, DS_ERR_FORMAT, 0, 0, 0,
     ":1: field 1: non-finite"},
    {"nan in a later row", "1,2\n3,nan\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: field 2: non-finite"},
    {"overflow to inf", "1,2\n3,1e400\n", 0, DS_ERR_FORMAT, 0, 0, 0,
     ":2: field 2: non-finite value (overflows"},
    {"underflow reads as 0", "2,1e-400\n", 0, DS_OK, 1, 2, 0.0, NULL},
    {"header after blank lines", "\n  \nx,y\n1,2\n", 0, DS_OK, 1, 2, 2.0, NULL},
    {"header with a number", "x,1\n2,3\n", 0, DS_ERR_FORMAT, 0, 0, 0,
     ":1: field 1 is not a number"},
    {"second text line", "x,y\nz,w\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: field 1 is not a number"},
    /* Line ends: LF or CRLF; a carriage return anywhere else never ends a row. */
    {"CRLF, no final newline", "1,2\r\n3,4", 0, DS_OK, 2, 2, 4.0, NULL},
    {"bare CR between rows", "1,2\r3,4\n5,6\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: a carriage return"},
    {"CR line ends only", "1,2\r3,4\r", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: a carriage return"},
    {"CR before a field", "1,2\n1, \r5\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: a carriage return"},
    {"CR at the end of the file", "1,2\n3,4\r", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: a carriage return"},
    {"CR CR LF", "1,2\r\r\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: a carriage return"},
    {"longer row later", "1\n2,3\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":2: 2 values, expected 1"},
    {"blank lines only", "\n \n\t\r\n", 0, DS_ERR_FORMAT, 0, 0, 0, "no data rows"},
    {"comma at the end", "1,2,\n", 0, DS_ERR_FORMAT, 0, 0, 0, ":1: field 3 is not a number"},
};

/* Writes len bytes of text (len 0: all of it) to path. */
static void put_file(const char *path, const char *text, size_t len) {
    FILE *f = fopen(path, "wb");
    fwrite(text, 1, len ? len : strlen(text), f);
    fclose(f);
}

/* A NUL byte would have cut the line short: refused. A line of 200,000 values is read whole. */
static void odd_files(const char *path) {
    double *v = NULL;
    size_t rows = 0, ncols = 0;
    char msg[256];
    put_file(path, "1,2\n3\0,4\n", 9);
    ds_status st = ds_csv_read(path, 0, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && v == NULL && strstr(msg, ":2: a NUL byte"), "NUL byte",
             "status %s msg '%s'", ds_strerror(st), msg);
    free(v);
    enum { BIG = 200000 };
    char *text = malloc(BIG * 8 + 2), *c = text;
    for (size_t q = 0; q < BIG; q++)
        c += sprintf(c, "%s%zu", q ? "," : "", q % 1000);
    strcpy(c, "\n");
    put_file(path, text, 0);
    free(text);
    v = NULL;
    st = ds_csv_read(path, 0, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_OK && rows == 1 && ncols == BIG && v[BIG - 1] == (double)((BIG - 1) % 1000),
             "a line of 200000 values", "status %s rows %zu cols %zu", ds_strerror(st), rows,
             ncols);
    free(v);
}

/* A child writing "1\n" into the FIFO path without end (until the reader closes it). */
static pid_t endless_writer(const char *path) {
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGPIPE, SIG_DFL);
        FILE *f = fopen(path, "w");
        while (f && fputs("1\n", f) >= 0)
            ;
        _exit(0);
    }
    return pid;
}

/* The bounds (issue 30, item 11): before them getline grew the line of /dev/zero without end
 * (2 GB after 8 s) and read a pipe of endless rows until memory ran out. A line of
 * DS_CSV_MAX_LINE bytes is read, one byte more is refused; a regular file above max_bytes is
 * refused before reading; /dev/zero after its first MiB; a FIFO of endless rows at max_bytes. */
static void bounds(const char *dir, const char *path) {
    double *v = NULL;
    size_t rows = 0, ncols = 0;
    char msg[256];
    for (int extra = 0; extra < 2; extra++) {
        size_t len = DS_CSV_MAX_LINE + (size_t)extra; /* the newline included */
        char *text = malloc(len + 1);
        memset(text, ' ', len - 2);
        text[len - 2] = '7';
        text[len - 1] = '\n';
        text[len] = '\0';
        put_file(path, text, len);
        free(text);
        ds_status st = ds_csv_read(path, 0, &v, &rows, &ncols, msg, sizeof msg);
        if (!extra)
            tu_check(st == DS_OK && rows == 1 && v[0] == 7.0,
                     "a line of DS_CSV_MAX_LINE bytes read", "%s %s", ds_strerror(st), msg);
        else
            tu_check(st == DS_ERR_FORMAT && !v &&
                         strstr(msg, ":1: a line longer than 1048576 bytes"),
                     "a line of DS_CSV_MAX_LINE + 1 bytes refused, naming file and line", "%s '%s'",
                     ds_strerror(st), msg);
        free(v);
        v = NULL;
    }
    put_file(path, "1,2\n3,4\n", 0);
    ds_status st = ds_csv_read_max(path, 0, 7, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_ERR_TOO_BIG && !v && strstr(msg, "8 bytes, more than the 7 allowed"),
             "a regular file above max_bytes refused up front", "%s '%s'", ds_strerror(st), msg);
    st = ds_csv_read_max(path, 0, 8, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_OK && rows == 2, "a regular file of max_bytes read", "%s", ds_strerror(st));
    free(v);
    v = NULL;
    st = ds_csv_read("/dev/zero", 0, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && !v && strstr(msg, "/dev/zero:1: a line longer"),
             "/dev/zero refused after one line's bound", "%s '%s'", ds_strerror(st), msg);
    char fifo[700];
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    if (mkfifo(fifo, 0600) != 0) {
        tu_check(0, "mkfifo", "%s", fifo);
        return;
    }
    pid_t pid = endless_writer(fifo);
    st = ds_csv_read_max(fifo, 0, 1 << 20, &v, &rows, &ncols, msg, sizeof msg);
    tu_check(st == DS_ERR_TOO_BIG && !v && strstr(msg, "more than 1048576 bytes"),
             "a FIFO of endless rows refused at max_bytes", "%s '%s'", ds_strerror(st), msg);
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    remove(fifo);
}

/* The continuation curves' reader within the same bounds (issue 30): /dev/zero and a line of
 * DS_CSV_MAX_LINE + 1 bytes refused (getline grew them without end before), and more than
 * DS_SWEEP_MAX_CURVES branches refused (each takes 16 KiB); a good file still read. */
static void curve_bounds(const char *path) {
    ds_sweep_curve *c = NULL;
    size_t n = 0;
    char msg[256];
    ds_status st = ds_sweep_curves_read("/dev/zero", &c, &n, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && !c && strstr(msg, "/dev/zero:1: a line longer"),
             "curves: /dev/zero refused after one line's bound", "%s '%s'", ds_strerror(st), msg);
    size_t len = DS_CSV_MAX_LINE + 1;
    char *text = malloc(len + 64);
    int at = snprintf(text, 64, "sigma,branch,mean_distance\n");
    memset(text + at, ' ', len);
    text[at + len - 1] = '\n';
    put_file(path, text, (size_t)at + len);
    st = ds_sweep_curves_read(path, &c, &n, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && !c && strstr(msg, ":2: a line longer than 1048576 bytes"),
             "curves: a line of DS_CSV_MAX_LINE + 1 bytes refused", "%s '%s'", ds_strerror(st),
             msg);
    free(text);
    for (int extra = 0; extra < 2; extra++) {
        size_t cap = 64 + (DS_SWEEP_MAX_CURVES + 1) * 32, used = 0;
        char *body = malloc(cap);
        used += (size_t)snprintf(body, cap, "sigma,branch,mean_distance\n");
        for (int b = 0; b < DS_SWEEP_MAX_CURVES + extra; b++)
            used += (size_t)snprintf(body + used, cap - used, "0.1,b%d,0.5\n", b);
        put_file(path, body, used);
        free(body);
        st = ds_sweep_curves_read(path, &c, &n, msg, sizeof msg);
        if (!extra)
            tu_check(st == DS_OK && n == DS_SWEEP_MAX_CURVES && c[n - 1].n == 1 &&
                         c[n - 1].y[0] == 0.5,
                     "curves: DS_SWEEP_MAX_CURVES branches read", "%s '%s'", ds_strerror(st), msg);
        else
            tu_check(st == DS_ERR_TOO_BIG && !c && strstr(msg, "more than 64 branches"),
                     "curves: one branch more refused", "%s '%s'", ds_strerror(st), msg);
        free(c);
        c = NULL;
    }
}

int main(void) {
    const char *dir = tu_tmpdir();
    char path[600];
    snprintf(path, sizeof path, "%s/in.csv", dir);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const ccase *k = &cases[c];
        put_file(path, k->text, 0);
        double *v = NULL;
        size_t rows = 0, ncols = 0;
        char msg[256];
        ds_status st = ds_csv_read(path, k->cols, &v, &rows, &ncols, msg, sizeof msg);
        if (k->expect == DS_OK)
            tu_check(st == DS_OK && rows == k->rows && ncols == k->ncols &&
                         v[rows * ncols - 1] == k->last,
                     k->name, "status %s rows %zu cols %zu msg '%s'", ds_strerror(st), rows, ncols,
                     msg);
        else
            tu_check(st == k->expect && v == NULL && strstr(msg, k->msg) != NULL, k->name,
                     "status %s msg '%s' (wanted '%s')", ds_strerror(st), msg, k->msg);
        free(v);
    }
    odd_files(path);
    bounds(dir, path);
    curve_bounds(path);
    double *v = NULL;
    size_t rows;
    char msg[256];
    ds_status st = ds_csv_read("/nonexistent/none.csv", 0, &v, &rows, NULL, msg, sizeof msg);
    tu_check(st == DS_ERR_IO && strstr(msg, "cannot open"), "missing file", "status %s msg '%s'",
             ds_strerror(st), msg);
    remove(path);
    remove(dir);
    return tu_finish();
}
