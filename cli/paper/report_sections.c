/*
 * report_sections.c - the sections of the report page as one table (see report.h): each row
 * names a step of `delayswarm paper`, the reader of its result files and the writer of its part
 * of the page. report_read and report_sections_html walk it, so the page's readers and writers
 * (report_read.c, report_basins.c, report_transition.c, report_beyond.c) never call each other.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where a row's part goes on the page. */
typedef enum {
    AT_STEP,  /* a section per step: title, text, the part, its commands and time */
    AT_FIRST, /* the whole section once, at the place of the row's first step */
    AT_END,   /* the whole section after every step's, whether or not it ran */
    NOWHERE   /* no section: its command is shown in another row's (also) */
} place;

typedef struct {
    const char *name;                                /* the step's id */
    void (*read)(const char *dir, report_values *v); /* NULL: nothing to read */
    void (*html)(FILE *f, const report_values *v, const report_step *s);
    place at;
    const char *also[2]; /* steps whose commands this section shows after its own */
} report_section;

/* ---------------------------------------------------------------- readers */

/* fn(dir/name, v), skipped when out of memory. */
static void read_at(const char *dir, const char *name, void (*fn)(const char *, report_values *),
                    report_values *v) {
    size_t len = strlen(dir) + strlen(name) + 2;
    char *path = malloc(len);
    if (!path)
        return;
    snprintf(path, len, "%s/%s", dir, name);
    fn(path, v);
    free(path);
}

static void read_bifurcation(const char *dir, report_values *v) {
    read_at(dir, REPORT_BIFURCATION_JSON, report_read_zfh, v);
}

static void read_fig1(const char *dir, report_values *v) {
    read_at(dir, REPORT_ATTRACTORS_JSON, report_read_attractors, v);
    read_at(dir, REPORT_RING_H5, report_read_ring_series, v);
}

static void read_branches(const char *path, report_values *v) {
    report_read_branch(path, "rotating-up", &v->br_rot);
    report_read_branch(path, "ring-up", &v->br_ring);
}

static void read_continuation(const char *dir, report_values *v) {
    read_at(dir, REPORT_CONTINUATION_CSV, read_branches, v);
}

static void read_fig2(const char *dir, report_values *v) {
    read_at(dir, REPORT_SWEEP_H5, report_read_sweep, v);
}

static void read_movie(const char *dir, report_values *v) {
    read_at(dir, REPORT_MOVIE_CSV, report_read_movie, v);
}

static void read_basins(const char *dir, report_values *v) {
    read_at(dir, REPORT_BASINS_CSV, report_basins_read, v);
}

static void read_plane_csv(const char *path, report_values *v) {
    report_crossings_read(path, "a", &v->plane);
}

static void read_plane(const char *dir, report_values *v) {
    read_at(dir, REPORT_PLANE_CSV, read_plane_csv, v);
}

static void read_sizes_csv(const char *path, report_values *v) {
    report_crossings_read(path, "N", &v->sizes);
}

static void read_sizes(const char *dir, report_values *v) {
    read_at(dir, REPORT_SIZES_CSV, read_sizes_csv, v);
}

/* ---------------------------------------------------------------- writers */

/* The default part: the step's figure, DIR/ID.png. */
static void html_image(FILE *f, const report_values *v, const report_step *s) {
    (void)v;
    report_figure(f, s->id, s->title, REPORT_DOUBLE_IN);
}

static void html_fig1(FILE *f, const report_values *v, const report_step *s) {
    report_figure(f, "fig1", s->title, REPORT_DOUBLE_IN);
    for (size_t q = 0; q < v->nsteps; q++)
        if (!strcmp(v->steps[q].id, "fig1view") && v->steps[q].rc == 0)
            fprintf(f,
                    "<p><a href=\"%s\">Both runs, interactive</a>: the trajectories "
                    "(t = 0 - 300, a frame every 0.1) side by side in the browser, with "
                    "<code>delayswarm view</code> (play, a time slider, zoom, colour by "
                    "speed or mean delay, &lt;&delta;r&gt; against time).</p>\n",
                    REPORT_FIG1_VIEW);
}

static void html_fig2(FILE *f, const report_values *v, const report_step *s) {
    (void)v;
    (void)s;
    fprintf(f, "<div class=\"fig2\">\n");
    report_figure(f, "fig2a", "Fig. 2a", REPORT_SINGLE_IN);
    report_figure(f, "fig2b", "Fig. 2b", REPORT_SINGLE_IN);
    fprintf(f, "</div>\n<p>Data: <a href=\"fig2.h5\">fig2.h5</a>, "
               "<a href=\"fig2_runs.csv\">fig2_runs.csv</a>, <a "
               "href=\"fig2_points.csv\">fig2_points.csv</a>, <a "
               "href=\"continuation.csv\">continuation.csv</a>.</p>\n");
}

static void html_movie(FILE *f, const report_values *v, const report_step *s) {
    (void)v;
    (void)s;
    fprintf(f, "<video controls muted loop playsinline src=\"movie.mp4\"></video>\n");
}

static void html_basins(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_figure(f, "basins/fig2c", "Extension A: the basins", REPORT_DOUBLE_IN);
    report_basins_html(f, v);
    fprintf(f,
            "<p>Data: <a href=\"%s\">%s</a> (one row per start), <a "
            "href=\"basins_points.csv\">basins_points.csv</a> (the basin stability per "
            "&sigma;).</p>\n",
            REPORT_BASINS_CSV, REPORT_BASINS_CSV);
}

static void html_plane(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_plane_html(f, v);
}

static void html_sizes(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_sizes_html(f, v);
}

static void html_paperlike(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_paperlike_html(f, v);
}

static void html_conventions(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_conventions_html(f, v);
}

/* "Beyond the paper", then the commands of its sweeps. */
static void html_beyond(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_beyond_html(f, v);
    fprintf(f, "<p>The commands of this section:</p>\n<pre>");
    for (size_t q = 0; q < v->nsteps; q++)
        if (!strcmp(v->steps[q].id, "beyond")) {
            report_html_escape(f, v->steps[q].cmdline);
            fprintf(f, "%s\n", v->steps[q].rc ? "   (failed)" : "");
        }
    fprintf(f, "</pre>\n");
}

static void html_waves(FILE *f, const report_values *v, const report_step *s) {
    (void)s;
    report_waves_html(f, v);
}

/* ---------------------------------------------------------------- the table */

/* One row per step id, in the order the files are read. */
static const report_section sections[] = {
    {"bifurcation", read_bifurcation, html_image, AT_STEP, {NULL, NULL}},
    {"fig1", read_fig1, html_fig1, AT_STEP, {"fig1run", "fig1view"}},
    {"fig1run", NULL, NULL, NOWHERE, {NULL, NULL}},
    {"fig1view", NULL, NULL, NOWHERE, {NULL, NULL}},
    {"continuation", read_continuation, NULL, NOWHERE, {NULL, NULL}},
    {"fig2", read_fig2, html_fig2, AT_STEP, {"continuation", NULL}},
    {"movie", read_movie, html_movie, AT_STEP, {NULL, NULL}},
    {"basins", read_basins, html_basins, AT_STEP, {NULL, NULL}},
    {"paperlike", NULL, html_paperlike, AT_STEP, {NULL, NULL}},
    {"plane", read_plane, html_plane, AT_STEP, {NULL, NULL}},
    {"sizes", read_sizes, html_sizes, AT_STEP, {NULL, NULL}},
    {"conventions", report_conventions_read, html_conventions, AT_FIRST, {NULL, NULL}},
    {"waves", report_waves_read, html_waves, AT_FIRST, {NULL, NULL}},
    {"lyap", NULL, NULL, NOWHERE, {NULL, NULL}},
    {"beyond", report_beyond_read, html_beyond, AT_END, {NULL, NULL}},
};
#define NSECTIONS (sizeof sections / sizeof sections[0])

/* The row of step id; a step of no row is a section with its figure (html_image). */
static const report_section *section_of(const char *id) {
    static const report_section other = {NULL, NULL, html_image, AT_STEP, {NULL, NULL}};
    for (size_t k = 0; k < NSECTIONS; k++)
        if (!strcmp(sections[k].name, id))
            return &sections[k];
    return &other;
}

void report_read(const char *dir, report_values *v) {
    for (size_t k = 0; k < NSECTIONS; k++)
        if (sections[k].read)
            sections[k].read(dir, v);
}

/* The section of step s: its title and text, a failure or its part, its commands and time. */
static void step_section(FILE *f, const report_values *v, const report_step *s,
                         const report_section *row) {
    fprintf(f, "<h2>%s</h2>\n<p>%s</p>\n", s->title, s->what);
    if (s->rc != 0)
        fprintf(f, "<p class=\"bad\">This step failed (exit code %d); see the command.</p>\n",
                s->rc);
    else
        row->html(f, v, s);
    fprintf(f, "<pre>");
    report_html_escape(f, s->cmdline);
    for (size_t q = 0; q < v->nsteps; q++)
        if ((row->also[0] && !strcmp(v->steps[q].id, row->also[0])) ||
            (row->also[1] && !strcmp(v->steps[q].id, row->also[1]))) {
            fprintf(f, "\n");
            report_html_escape(f, v->steps[q].cmdline);
        }
    fprintf(f, "</pre>\n<p class=\"na\">%.1f s.</p>\n", s->seconds);
}

void report_sections_html(FILE *f, const report_values *v) {
    int done[NSECTIONS] = {0}; /* AT_FIRST rows written */
    for (size_t q = 0; q < v->nsteps; q++) {
        const report_section *row = section_of(v->steps[q].id);
        if (row->at == AT_STEP)
            step_section(f, v, &v->steps[q], row);
        else if (row->at == AT_FIRST && !done[row - sections]++)
            row->html(f, v, &v->steps[q]);
    }
    for (size_t k = 0; k < NSECTIONS; k++)
        if (sections[k].at == AT_END)
            sections[k].html(f, v, NULL);
}
