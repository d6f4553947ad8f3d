/*
 * fuzz_csv.c - libFuzzer harness of ds_csv_read (delay matrices, initial conditions).
 *
 * Beyond memory safety it checks the reader against its contract (include/delayswarm.h) with an
 * independent oracle that re-reads the same bytes by those rules: lines end in "\n" or "\r\n";
 * any other carriage return, or a NUL byte, refuses the file; blank lines are skipped; the first
 * non-blank line is a header when none of its comma-separated fields is a number (strtod's,
 * with blanks around it: "nan" and "inf" count); every other field is a finite number; every
 * row has the same length; at least one row. Reader and oracle must agree on accepting, and on
 * the rows, columns and values bit for bit. A refusal must say why on one line; cols = 0 and
 * cols = the count found read the same table, and one column more is refused.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "fuzz_input.h"

#include "delayswarm.h"

#include <ctype.h>
#include <math.h>

typedef struct {
    double *v;
    size_t n, cap, rows, cols;
} table;

enum { REFUSE = 0, ACCEPT = 1, ABSTAIN = -1 };

/* Field [b, e) as a number: strtod consumes it all but spaces/tabs after it (strtod itself
 * skips white space before). ACCEPT with *v, REFUSE, or ABSTAIN for fields too long to copy. */
static int number(const char *b, const char *e, double *v) {
    char buf[512];
    size_t len = (size_t)(e - b);
    if (len >= sizeof buf)
        return ABSTAIN;
    memcpy(buf, b, len);
    buf[len] = '\0';
    char *end = NULL;
    *v = strtod(buf, &end);
    if (end == buf)
        return REFUSE;
    while (*end == ' ' || *end == '\t')
        end++;
    return end == buf + len ? ACCEPT : REFUSE;
}

static int blank_range(const char *b, const char *e) {
    for (; b < e; b++)
        if (!isspace((unsigned char)*b))
            return 0;
    return 1;
}

/* The line [b, e) without its "\n" is a header: no field is a number. */
static int oracle_header(const char *b, const char *e) {
    for (const char *f = b;;) {
        const char *fe = memchr(f, ',', (size_t)(e - f));
        double v;
        int r = number(f, fe ? fe : e, &v);
        if (r != REFUSE)
            return r == ACCEPT ? 0 : ABSTAIN;
        if (!fe)
            return 1;
        f = fe + 1;
    }
}

static int push(table *t, double v) {
    if (t->n == t->cap) {
        size_t nc = t->cap ? 2 * t->cap : 64;
        double *nv = realloc(t->v, nc * sizeof *nv);
        if (!nv)
            return 0;
        t->v = nv;
        t->cap = nc;
    }
    t->v[t->n++] = v;
    return 1;
}

/* One data row [b, e): ACCEPT (values appended), REFUSE or ABSTAIN. */
static int oracle_row(const char *b, const char *e, table *t) {
    size_t fields = 0;
    for (const char *f = b;;) {
        const char *fe = memchr(f, ',', (size_t)(e - f));
        double v;
        int r = number(f, fe ? fe : e, &v);
        if (r != ACCEPT)
            return r;
        if (!isfinite(v) || !push(t, v))
            return REFUSE;
        fields++;
        if (!fe)
            break;
        f = fe + 1;
    }
    if (t->cols == 0)
        t->cols = fields;
    if (fields != t->cols)
        return REFUSE;
    t->rows++;
    return ACCEPT;
}

/* ACCEPT if the contract accepts text[0 .. size) with `cols` columns (0: any), filling t. */
static int oracle(const char *text, size_t size, size_t cols, table *t) {
    const char *p = text, *end = text + size;
    int seen_first = 0;
    t->cols = cols;
    if (memchr(text, '\0', size))
        return REFUSE;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const char *le = nl ? nl : end;
        if (nl && le > p && le[-1] == '\r') /* "\r\n"; a "\r" at the very end is refused */
            le--;
        if (memchr(p, '\r', (size_t)(le - p)))
            return REFUSE;
        if (!blank_range(p, le)) {
            int header = 0;
            if (!seen_first) {
                seen_first = 1;
                header = oracle_header(p, le);
                if (header == ABSTAIN)
                    return ABSTAIN;
            }
            if (!header) {
                int r = oracle_row(p, le, t);
                if (r != ACCEPT)
                    return r;
            }
        }
        p = nl ? nl + 1 : end;
    }
    return t->rows > 0 ? ACCEPT : REFUSE;
}

/* A refusal is DS_ERR_FORMAT with one line "path:line: reason" or "path: no data rows". */
static void check_refusal(ds_status st, const char *msg, const char *path) {
    if (st != DS_ERR_FORMAT)
        fuzz_fail("a refused CSV gives a status other than DS_ERR_FORMAT");
    size_t n = strlen(path);
    if (strncmp(msg, path, n) != 0 || msg[n] != ':' || strchr(msg, '\n'))
        fuzz_fail("a refused CSV's message is not one line naming the file");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file(data, size);
    double *vals = NULL;
    size_t rows = 0, cols = 0;
    char msg[256];
    ds_status st = ds_csv_read(path, 0, &vals, &rows, &cols, msg, sizeof msg);
    table t = {0};
    int verdict = oracle((const char *)data, size, 0, &t);
    if (st != DS_OK) {
        check_refusal(st, msg, path);
        if (vals || rows)
            fuzz_fail("a refused CSV leaves output behind");
        if (verdict == ACCEPT)
            fuzz_fail("the reader refused a CSV that the contract accepts");
        free(t.v);
        return 0;
    }
    if (verdict == REFUSE)
        fuzz_fail("the reader accepted a CSV that the contract refuses");
    if (verdict == ABSTAIN) { /* fields too long for the oracle: memory safety only */
        free(t.v);
        free(vals);
        return 0;
    }
    if (t.rows != rows || t.cols != cols || memcmp(t.v, vals, rows * cols * sizeof *vals) != 0)
        fuzz_fail("the reader's values differ from the oracle's (rows dropped or misread)");
    /* The same file read with the column count it was found to have gives the same table. */
    double *again = NULL;
    size_t rows2 = 0, cols2 = 0;
    st = ds_csv_read(path, cols, &again, &rows2, &cols2, msg, sizeof msg);
    if (st != DS_OK || rows2 != rows || cols2 != cols ||
        memcmp(again, vals, rows * cols * sizeof *vals) != 0)
        fuzz_fail("cols = 0 and cols = the found count read different tables");
    free(again);
    /* ... and with one column more it is refused, saying why. */
    again = NULL;
    st = ds_csv_read(path, cols + 1, &again, &rows2, &cols2, msg, sizeof msg);
    if (st == DS_OK)
        fuzz_fail("a CSV was accepted with one column more than it has");
    check_refusal(st, msg, path);
    free(again);
    free(t.v);
    free(vals);
    return 0;
}
