/*
 * json_writer.h - a minimal JSON writer for one flat or nested object on a stream (the --json
 * outputs of the command line).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_JSON_WRITER_H
#define DS_CLI_JSON_WRITER_H

#include <stdio.h>

typedef struct {
    FILE *f;
    int depth;
    int first[16];
} cli_json;
void cli_json_begin(cli_json *j, FILE *f);
void cli_json_end(cli_json *j);
void cli_json_object(cli_json *j, const char *key); /* opens a nested object (key NULL in arrays) */
void cli_json_object_end(cli_json *j);
void cli_json_array(cli_json *j, const char *key);
void cli_json_array_end(cli_json *j);
void cli_json_num(cli_json *j, const char *key, double v); /* NaN/Inf written as null */
void cli_json_int(cli_json *j, const char *key, long long v);
void cli_json_str(cli_json *j, const char *key, const char *v);
void cli_json_bool(cli_json *j, const char *key, int v);

#endif /* DS_CLI_JSON_WRITER_H */
