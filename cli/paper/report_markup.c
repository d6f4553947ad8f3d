/*
 * report_markup.c - the HTML helpers of the report page's writers (see report.h): escaped text,
 * and a figure shown at its size on paper that links to its PDF.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <stdio.h>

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
