/*
 * report_json.c - a small, strict JSON reader (report.h) for the two results of `paper` that
 * exist only as JSON. Recursive descent over the whole grammar, so a value is found by its path
 * in the document (panels[i].zfh.exact.points[0].a), never by searching the text.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define JSON_MAX_DEPTH 64

typedef struct {
    const char *s, *start;
    int depth;
} cursor;

static json *value(cursor *c);

static void skip_ws(cursor *c) {
    while (*c->s == ' ' || *c->s == '\t' || *c->s == '\n' || *c->s == '\r')
        c->s++;
}

static json *node(json_type t) {
    json *j = calloc(1, sizeof *j);
    if (j)
        j->type = t;
    return j;
}

static int hex4(const char *s) {
    int v = 0;
    for (int k = 0; k < 4; k++) {
        char h = s[k];
        int d = h >= '0' && h <= '9'   ? h - '0'
                : h >= 'a' && h <= 'f' ? h - 'a' + 10
                : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                       : -1;
        if (d < 0)
            return -1;
        v = v * 16 + d;
    }
    return v;
}

/* A string at c->s (on the opening quote); malloc'ed, NULL on error. */
static char *string(cursor *c) {
    const char *p = ++c->s;
    size_t len = 0;
    char *out = malloc(strlen(p) + 1);
    if (!out)
        return NULL;
    for (; *p != '"'; p++) {
        if ((unsigned char)*p < 0x20)
            goto bad; /* also the end of the text */
        if (*p != '\\') {
            out[len++] = *p;
            continue;
        }
        p++;
        const char *esc = strchr("\"\\/bfnrt", *p);
        if (*p && esc) {
            out[len++] = "\"\\/\b\f\n\r\t"[esc - "\"\\/bfnrt"];
        } else if (*p == 'u' && hex4(p + 1) >= 0) {
            int u = hex4(p + 1);
            out[len++] = u < 0x80 ? (char)u : '?';
            p += 4;
        } else {
            goto bad;
        }
    }
    out[len] = '\0';
    c->s = p + 1;
    return out;
bad:
    free(out);
    return NULL;
}

static json *number(cursor *c) {
    const char *p = c->s;
    if (*p == '-')
        p++;
    if (!(*p >= '0' && *p <= '9'))
        return NULL;
    /* The span of the JSON grammar's characters, so that strtod reads no hex, inf or nan. */
    size_t span = strspn(c->s, "0123456789+-.eE");
    char *end;
    double v = strtod(c->s, &end);
    json *j = end > c->s && (size_t)(end - c->s) == span ? node(JSON_NUMBER) : NULL;
    if (j) {
        j->num = v;
        c->s = end;
    }
    return j;
}

/* Appends (key, item) to an array or object. */
static int push(json *j, char *key, json *item) {
    json **items = realloc(j->item, (j->n + 1) * sizeof *items);
    if (items)
        j->item = items;
    char **keys = j->type == JSON_OBJECT ? realloc(j->key, (j->n + 1) * sizeof *keys) : NULL;
    if (keys)
        j->key = keys;
    if (!items || (j->type == JSON_OBJECT && !keys))
        return -1;
    if (keys)
        keys[j->n] = key;
    items[j->n++] = item;
    return 0;
}

/* An array or object at c->s (on '[' or '{'). */
static json *container(cursor *c, json_type t) {
    char close = t == JSON_ARRAY ? ']' : '}';
    json *j = node(t);
    if (!j || ++c->depth > JSON_MAX_DEPTH)
        goto bad;
    c->s++;
    skip_ws(c);
    if (*c->s == close) {
        c->s++;
        c->depth--;
        return j;
    }
    for (;;) {
        char *key = NULL;
        skip_ws(c);
        if (t == JSON_OBJECT) {
            if (*c->s != '"' || !(key = string(c)))
                goto bad;
            skip_ws(c);
            if (*c->s++ != ':') {
                free(key);
                goto bad;
            }
        }
        json *item = value(c);
        if (!item || push(j, key, item) != 0) {
            free(key);
            json_free(item);
            goto bad;
        }
        skip_ws(c);
        if (*c->s == ',') {
            c->s++;
            continue;
        }
        if (*c->s++ != close)
            goto bad;
        c->depth--;
        return j;
    }
bad:
    json_free(j);
    return NULL;
}

static json *literal(cursor *c, const char *word, json_type t, double num) {
    size_t len = strlen(word);
    if (strncmp(c->s, word, len) != 0)
        return NULL;
    json *j = node(t);
    if (j) {
        j->num = num;
        c->s += len;
    }
    return j;
}

static json *value(cursor *c) {
    skip_ws(c);
    switch (*c->s) {
    case '{':
        return container(c, JSON_OBJECT);
    case '[':
        return container(c, JSON_ARRAY);
    case '"': {
        char *s = string(c);
        json *j = s ? node(JSON_STRING) : NULL;
        if (j)
            j->str = s;
        else
            free(s);
        return j;
    }
    case 't':
        return literal(c, "true", JSON_BOOL, 1.0);
    case 'f':
        return literal(c, "false", JSON_BOOL, 0.0);
    case 'n':
        return literal(c, "null", JSON_NULL, 0.0);
    default:
        return number(c);
    }
}

json *json_parse(const char *text, char *msg, size_t msg_len) {
    cursor c = {text, text, 0};
    json *j = text ? value(&c) : NULL;
    if (j) {
        skip_ws(&c);
        if (*c.s == '\0')
            return j;
        json_free(j);
    }
    if (msg && msg_len)
        snprintf(msg, msg_len, "not valid JSON (at byte %ld)", text ? (long)(c.s - text) : 0L);
    return NULL;
}

void json_free(json *j) {
    if (!j)
        return;
    for (size_t k = 0; k < j->n; k++) {
        json_free(j->item[k]);
        if (j->key)
            free(j->key[k]);
    }
    free(j->item);
    free(j->key);
    free(j->str);
    free(j);
}

const json *json_get(const json *obj, const char *key) {
    if (!obj || obj->type != JSON_OBJECT)
        return NULL;
    for (size_t k = 0; k < obj->n; k++)
        if (!strcmp(obj->key[k], key))
            return obj->item[k];
    return NULL;
}

const json *json_at(const json *arr, size_t i) {
    return arr && arr->type == JSON_ARRAY && i < arr->n ? arr->item[i] : NULL;
}

double json_num(const json *j) {
    return j && j->type == JSON_NUMBER ? j->num : NAN;
}

const char *json_str(const json *j) {
    return j && j->type == JSON_STRING ? j->str : "";
}
