/*
 * json_writer.c - the minimal JSON writer of the command line (see json_writer.h).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "json_writer.h"

#include <math.h>

static void json_sep(cli_json *j, const char *key) {
    if (!j->first[j->depth])
        fputc(',', j->f);
    j->first[j->depth] = 0;
    if (key) {
        fputc('"', j->f);
        for (const char *c = key; *c; c++) {
            if (*c == '"' || *c == '\\')
                fputc('\\', j->f);
            fputc(*c, j->f);
        }
        fputs("\":", j->f);
    }
}

static void json_push(cli_json *j, char c) {
    fputc(c, j->f);
    if (j->depth < 15)
        j->depth++;
    j->first[j->depth] = 1;
}

void cli_json_begin(cli_json *j, FILE *f) {
    j->f = f;
    j->depth = 0;
    j->first[0] = 1;
    json_push(j, '{');
}

void cli_json_end(cli_json *j) {
    fputs("}\n", j->f);
    j->depth = 0;
    fflush(j->f);
}

void cli_json_object(cli_json *j, const char *key) {
    json_sep(j, key);
    json_push(j, '{');
}

void cli_json_object_end(cli_json *j) {
    fputc('}', j->f);
    if (j->depth > 0)
        j->depth--;
}

void cli_json_array(cli_json *j, const char *key) {
    json_sep(j, key);
    json_push(j, '[');
}

void cli_json_array_end(cli_json *j) {
    fputc(']', j->f);
    if (j->depth > 0)
        j->depth--;
}

void cli_json_num(cli_json *j, const char *key, double v) {
    json_sep(j, key);
    if (isfinite(v))
        fprintf(j->f, "%.17g", v);
    else
        fputs("null", j->f);
}

void cli_json_int(cli_json *j, const char *key, long long v) {
    json_sep(j, key);
    fprintf(j->f, "%lld", v);
}

void cli_json_str(cli_json *j, const char *key, const char *v) {
    json_sep(j, key);
    fputc('"', j->f);
    for (const unsigned char *c = (const unsigned char *)v; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(j->f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(j->f, "\\u%04x", *c);
        else
            fputc(*c, j->f);
    }
    fputc('"', j->f);
}

void cli_json_bool(cli_json *j, const char *key, int v) {
    json_sep(j, key);
    fputs(v ? "true" : "false", j->f);
}
