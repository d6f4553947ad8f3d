/*
 * report_csv.c - the CSV helpers of the report's readers (see report.h): a line split at commas,
 * a file opened with its columns found by their header names, lines read whole and bounded.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define _GNU_SOURCE /* strsep */
#include "report.h"

#include <stdio.h>
#include <string.h>

size_t report_csv_split(char *line, char **field, size_t max) {
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *tok; n < max && (tok = strsep(&line, ",")) != NULL;)
        field[n++] = tok;
    return n;
}

FILE *report_csv_open(const char *path, const char *const *names, size_t nnames, int *col) {
    FILE *f = fopen(path, "r");
    char line[2048], *field[REPORT_MAX_FIELDS];
    for (size_t k = 0; k < nnames; k++)
        col[k] = -1;
    if (!f)
        return NULL;
    if (!report_csv_line(f, line, sizeof line)) {
        fclose(f);
        return NULL;
    }
    size_t n = report_csv_split(line, field, REPORT_MAX_FIELDS);
    for (size_t k = 0; k < nnames; k++)
        for (size_t c = 0; c < n; c++)
            if (!strcmp(field[c], names[k]))
                col[k] = (int)c;
    return f;
}

int report_csv_line(FILE *f, char *line, size_t cap) {
    for (;;) {
        if (!fgets(line, (int)cap, f))
            return 0;
        size_t n = strlen(line);
        if (n > 0 && (line[n - 1] == '\n' || feof(f)))
            return 1;
        /* Too long: skipped to its end, at most REPORT_MAX_FILE bytes (a device never ends). */
        long skipped = 0;
        int c;
        while ((c = getc(f)) != EOF && c != '\n')
            if (++skipped > REPORT_MAX_FILE)
                return 0;
        if (c == EOF)
            return 0;
    }
}
