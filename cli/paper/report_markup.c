/*
 * report_markup.c - the HTML helpers of the report page's writers (see report.h).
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
        else
            fputc(*s, f);
    }
}
