/*
 * report_markup.c - the HTML helpers of the report page's writers (see report.h): escaped text,
 * a figure shown at its size on paper that links to its PDF, and the reflow of the page's tables
 * and inline code for a phone (report_html_reflow).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void report_html_escape(FILE *f, const char *s) {
    for (; s && *s; s++) {
        if (*s == '<')
            fputs("&lt;", f);
        else if (*s == '>')
            fputs("&gt;", f);
        else if (*s == '&')
            fputs("&amp;", f);
        else if (*s == '"')
            fputs("&quot;", f);
        else
            fputc(*s, f);
    }
}

void report_figure(FILE *f, const char *stem, const char *alt, double width_in) {
    /* Wider than a single column: on a phone it keeps its size on paper and scrolls sideways
     * (report_html.c's style for a.wide) instead of shrinking its text to half. */
    const char *cls = width_in > REPORT_SINGLE_IN + 0.5 ? "fig wide" : "fig";
    fprintf(f, "<a class=\"%s\" href=\"%s.pdf\"><img src=\"%s.png\" alt=\"", cls, stem, stem);
    report_html_escape(f, alt);
    fprintf(f, "\" style=\"width:%.2fin\"></a>\n", width_in);
}

/* ---------------------------------------------------------------- the phone's reflow */

/* The value of attribute name in the tag [t, end) ("" when absent) into out. */
static void tag_attr(const char *t, const char *end, const char *name, char *out, size_t cap) {
    size_t n = strlen(name);
    out[0] = '\0';
    for (const char *p = t + 1; p + n + 2 < end; p++)
        if (p[-1] == ' ' && !strncmp(p, name, n) && p[n] == '=' && p[n + 1] == '"') {
            const char *v = p + n + 2, *q = memchr(v, '"', (size_t)(end - v));
            size_t len = q ? (size_t)(q - v) : 0;
            len = len < cap - 1 ? len : cap - 1;
            memcpy(out, v, len);
            out[len] = '\0';
            return;
        }
}

static int tag_colspan(const char *t, const char *end) {
    char v[16];
    tag_attr(t, end, "colspan", v, sizeof v);
    int n = v[0] ? atoi(v) : 1;
    return n > 0 ? n : 1;
}

/* A header cell's text as an attribute value: its tags dropped, a quote as &quot;, blanks
 * collapsed (entities kept: they are valid in an attribute). */
static void header_label(const char *s, const char *end, char *out, size_t cap) {
    size_t k = 0;
    int in_tag = 0, blank = 0;
    for (; s < end && k + 7 < cap; s++) {
        if (*s == '<' || *s == '>') {
            in_tag = *s == '<';
            continue;
        }
        if (in_tag)
            continue;
        if (*s == ' ' || *s == '\n' || *s == '\t') {
            blank = k > 0;
            continue;
        }
        if (blank)
            out[k++] = ' ';
        blank = 0;
        if (*s == '"')
            k += (size_t)snprintf(out + k, cap - k, "&quot;");
        else
            out[k++] = *s;
    }
    out[k] = '\0';
}

#define REFLOW_COLS 16
#define REFLOW_LABEL 160

/* The labels of the header row at the table's first <tr>, when that row is of <th> cells:
 * their count (a header cell spanning columns names each of them), 0 otherwise. */
static int header_row(const char *t, const char *tend, char label[][REFLOW_LABEL]) {
    const char *tr = strstr(t, "<tr"), *trend = tr ? strstr(tr, "</tr>") : NULL;
    if (tr == NULL || trend == NULL || trend > tend)
        return 0;
    int n = 0;
    for (const char *c = tr; (c = strstr(c, "<t")) != NULL && c < trend; c++) {
        if ((c[2] != 'h' && c[2] != 'd') || (c[3] != '>' && c[3] != ' '))
            continue;
        if (c[2] == 'd')
            return 0;
        const char *open = strchr(c, '>'), *close = strstr(c, "</th>");
        if (open == NULL || close == NULL || close > trend)
            return 0;
        for (int k = tag_colspan(c, open); k > 0 && n < REFLOW_COLS; k--, n++)
            header_label(open + 1, close, label[n], REFLOW_LABEL);
    }
    return n;
}

/* An inline <code> shorter than this many bytes fits a phone's line (390 CSS pixels hold about
 * 42 characters of the code's font) and is kept on one line whole. */
#define REFLOW_CODE_LINE 40

/* An inline <code>'s text [s, end) with no line break inside a word, so that an option or a
 * number is never broken at a hyphen: one shorter than a phone's line kept on one line (class
 * "nw"), a longer one (a whole command) each word in a span of class "nw", the line breaking
 * between words. Code with markup inside is copied as it is. */
static void reflow_code(FILE *f, const char *s, const char *end) {
    size_t len = (size_t)(end - s);
    if (memchr(s, '<', len) != NULL || len < REFLOW_CODE_LINE) {
        fprintf(f, memchr(s, '<', len) ? "<code>" : "<code class=\"nw\">");
        fwrite(s, 1, len, f);
        fprintf(f, "</code>");
        return;
    }
    fprintf(f, "<code>");
    while (s < end) {
        const char *w = s;
        while (w < end && *w != ' ')
            w++;
        if (w > s)
            fprintf(f, "<span class=\"nw\">%.*s</span>", (int)(w - s), s);
        for (s = w; s < end && *s == ' '; s++)
            fputc(' ', f);
    }
    fprintf(f, "</code>");
}

/* One table [t, tend) (t at "<table", tend at its "</table>"): when its first row is a header
 * row, the class "cards" added to the table and every later <td> of a single column given its
 * column's name as data-label; otherwise copied as it is. */
static void reflow_table(FILE *f, const char *t, const char *tend) {
    char label[REFLOW_COLS][REFLOW_LABEL], cls[64];
    int n = header_row(t, tend, label);
    const char *open = strchr(t, '>');
    if (n == 0 || open == NULL || open > tend) {
        fwrite(t, 1, (size_t)(tend - t), f);
        return;
    }
    tag_attr(t, open, "class", cls, sizeof cls);
    fprintf(f, "<table class=\"%s%scards\">", cls, cls[0] ? " " : "");
    int col = 0;
    for (const char *p = open + 1; p < tend; p++) {
        const char *ce = strncmp(p, "<code>", 6) ? NULL : strstr(p, "</code>");
        if (ce != NULL && ce < tend) {
            reflow_code(f, p + 6, ce);
            p = ce + 6;
            continue;
        }
        if (!strncmp(p, "<tr", 3) && (p[3] == '>' || p[3] == ' '))
            col = 0;
        if (strncmp(p, "<td", 3) || (p[3] != '>' && p[3] != ' ')) {
            fputc(*p, f);
            continue;
        }
        const char *e = strchr(p, '>');
        int span = e ? tag_colspan(p, e) : 1;
        fputs("<td", f);
        if (span == 1 && col < n && label[col][0])
            fprintf(f, " data-label=\"%s\"", label[col]);
        col += span;
        p += 2;
    }
}

void report_html_reflow(FILE *f, const char *body) {
    for (const char *p = body; *p;) {
        const char *t = strstr(p, "<table"), *c = strstr(p, "<code>");
        const char *next = t && (c == NULL || t < c) ? t : c;
        if (next == NULL) {
            fputs(p, f);
            return;
        }
        fwrite(p, 1, (size_t)(next - p), f);
        const char *end = strstr(next, next == t ? "</table>" : "</code>");
        if (end == NULL) {
            fputs(next, f);
            return;
        }
        if (next == t) {
            reflow_table(f, t, end);
            p = end;
        } else {
            reflow_code(f, c + 6, end);
            p = end + 7;
        }
    }
}
