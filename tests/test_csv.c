/*
 * test_csv.c - the strict CSV reader: well-formed files in several spellings, and every kind of
 * malformed file rejected with the line named.
 */
#include "delayswarm.h"
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    {"nan field", "1,nan\n", 0, DS_ERR_FORMAT, 0, 0, 0, "not finite"},
    {"inf field", "inf,1\n", 0, DS_ERR_FORMAT, 0, 0, 0, "not finite"},
    {"trailing garbage", "1,2x\n", 0, DS_ERR_FORMAT, 0, 0, 0, "unexpected character"},
    {"empty field", "1,,2\n", 0, DS_ERR_FORMAT, 0, 0, 0, "field 2"},
    {"empty file", "", 0, DS_ERR_FORMAT, 0, 0, 0, "no data rows"},
    {"header only", "x,y\n", 0, DS_ERR_FORMAT, 0, 0, 0, "no data rows"},
};

int main(void) {
    const char *dir = tu_tmpdir();
    char path[600];
    snprintf(path, sizeof path, "%s/in.csv", dir);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const ccase *k = &cases[c];
        FILE *f = fopen(path, "w");
        fputs(k->text, f);
        fclose(f);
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
