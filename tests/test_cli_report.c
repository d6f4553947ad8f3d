/*
 * test_cli_report.c - the report page's readers and renderer (cli/paper/report_*.c): the JSON
 * parser on valid and invalid documents (escapes, nesting, numbers, trailing text), values found by
 * their path and not by text (a decoy key earlier in the text), CSV columns found by header name in
 * any order, the rendered table (rows, verdict classes, "not run" for what is missing, its cells
 * named for a phone's cards) and the phone's reflow of tables and inline code.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "paper/report.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void check_json(void) {
    char msg[128] = "";
    json *j = json_parse(" {\"a\": [1, -2.5e3, true, null, \"x\\\"y\\u0041\\n\"], \"b\": {}} ", msg,
                         sizeof msg);
    const json *a = json_get(j, "a");
    tu_check(j && a && a->n == 5 && json_num(json_at(a, 0)) == 1.0 &&
                 json_num(json_at(a, 1)) == -2500.0 && json_at(a, 2)->type == JSON_BOOL &&
                 json_at(a, 3)->type == JSON_NULL && !strcmp(json_str(json_at(a, 4)), "x\"yA\n") &&
                 json_get(j, "b")->type == JSON_OBJECT && json_get(j, "b")->n == 0,
             "JSON: every kind of value", "%s", msg);
    tu_check(isnan(json_num(json_get(j, "b"))) && !strcmp(json_str(json_at(a, 0)), "") &&
                 !json_get(j, "none") && !json_at(a, 5) && !json_get(a, "a"),
             "JSON: absent or mistyped values are NAN, \"\", NULL", "%s", "");
    json_free(j);
    const char *bad[] = {"",        "{",       "[1,]",       "{\"a\" 1}", "[1] x",
                         "\"\\q\"", "01x",     "[\"a\nb\"]", "{\"a\":-}", "tru",
                         "0x1A",    "[1e5e5]", "-inf"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        j = json_parse(bad[k], msg, sizeof msg);
        tu_check(!j && strstr(msg, "not valid JSON"), "JSON: invalid document refused", "'%s'",
                 bad[k]);
        json_free(j);
    }
    char deep[200];
    memset(deep, '[', 100);
    memset(deep + 100, ']', 99);
    deep[199] = '\0';
    tu_check(!json_parse(deep, NULL, 0), "JSON: nesting deeper than 64 refused", "%s", "");
}

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

#define MOVIE_ROW "<tr><td data-label=\"item\">movie</td>"

static void check_readers(const char *dir) {
    char path[512];
    report_values v;
    report_values_init(&v);
    /* A decoy: "seed":3 with a ring state appears in a message before the runs. */
    snprintf(path, sizeof path, "%s/att.json", dir);
    write_file(path,
               "{\"message\":\"{\\\"seed\\\":3,\\\"state\\\":\\\"ring\\\",\\\"mean_distance\\\""
               ":9}\",\"rotating_seed\":1,\"ring_seed\":3,\"runs\":[{\"seed\":1,"
               "\"mean_distance\":0.01},{\"seed\":3,\"mean_distance\":0.717}]}");
    report_read_attractors(path, &v);
    tu_check(v.rot_seed == 1 && v.ring_seed == 3 && v.rot_dr == 0.01 && v.ring_dr == 0.717,
             "attractors JSON: values by path, not by text", "%g %g %g %g", v.rot_seed, v.ring_seed,
             v.rot_dr, v.ring_dr);
    snprintf(path, sizeof path, "%s/bif.json", dir);
    write_file(path, "{\"panels\":[{\"sigma\":0,\"zfh\":{\"exact\":{\"status\":\"ok\",\"points\":"
                     "[{\"a\":0.5,\"mu\":2}]}}},{\"sigma\":0.2,\"zfh\":{\"exact\":{\"status\":"
                     "\"none\",\"points\":[]}}}]}");
    report_read_zfh(path, &v);
    tu_check(v.zfh[0].found && v.zfh[0].count == 1 && v.zfh[0].a == 0.5 && v.zfh[0].mu == 2 &&
                 !v.zfh[1].found && v.zfh[1].sigma == 0.2 && isnan(v.zfh[2].sigma),
             "bifurcation JSON: the exact ZFH points per panel", "%s", "");
    /* Columns in another order than continue writes them, and another branch between. */
    snprintf(path, sizeof path, "%s/c.csv", dir);
    write_file(path, "state,sigma,branch\nrotating,0,rotating-up\nring,0,ring-up\n"
                     "rotating,0.25,rotating-up\nring,0.5,rotating-up\n");
    report_read_branch(path, "rotating-up", &v.br_rot);
    report_read_branch(path, "ring-up", &v.br_ring);
    tu_check(v.br_rot.steps == 3 && !v.br_rot.same && v.br_rot.last_sigma == 0.5 &&
                 v.br_ring.steps == 1 && v.br_ring.same && !strcmp(v.br_ring.state, "ring"),
             "continuation CSV: columns by header name", "%d %d %g", v.br_rot.steps, v.br_rot.same,
             v.br_rot.last_sigma);
    snprintf(path, sizeof path, "%s/m.csv", dir);
    write_file(path, "panel,sigma,mu,a,n,state,mean_distance,com_speed\n"
                     "1,0.1,2,2,50,rotating,0.01,1.2\n2,0.3,2,2,50,ring,0.73,0.01\n");
    report_read_movie(path, &v);
    tu_check(!strcmp(v.movie_state[0], "rotating") && !strcmp(v.movie_state[1], "ring") &&
                 v.movie_dr[1] == 0.73,
             "movie CSV: state and <dr> per panel", "%s", "");
    /* A line longer than the readers' 2048 bytes is skipped whole: its tail, which reads as a
     * row of panel 2, must not be taken for one (it was, split by fgets, before issue 30). */
    char longline[2300];
    memset(longline, 'x', sizeof longline);
    longline[0] = '9';
    snprintf(longline + 2047, sizeof longline - 2047, "2,0.3,2,2,50,translating,0.5,0.1\n");
    char body[3000];
    snprintf(body, sizeof body,
             "panel,sigma,mu,a,n,state,mean_distance,com_speed\n"
             "2,0.3,2,2,50,ring,0.73,0.01\n%s",
             longline);
    write_file(path, body);
    report_read_movie(path, &v);
    tu_check(!strcmp(v.movie_state[1], "ring") && v.movie_dr[1] == 0.73,
             "movie CSV: an over-long line skipped whole, not split into rows", "%s %g",
             v.movie_state[1], v.movie_dr[1]);
    /* An endless input under the name (/dev/zero): the readers end, with nothing read. */
    report_values z;
    report_values_init(&z);
    report_read_movie("/dev/zero", &z);
    report_read_attractors("/dev/zero", &z);
    tu_check(!z.movie_state[0][0] && isnan(z.movie_dr[0]) && isnan(z.rot_dr),
             "report readers: /dev/zero ends with nothing read", "%s", "");
    report_values_free(&z);

    snprintf(path, sizeof path, "%s/page.html", dir);
    FILE *f = fopen(path, "w");
    int rc = f ? report_html_write(f, &v) : -1;
    if (f)
        fclose(f);
    f = fopen(path, "r");
    char line[4096];
    int rows = 0, not_run = 0, movie_ok = 0, cards = 0, unlabelled = 0, radius = 0;
    /* The ring radius's verdict gives the size of its difference: 0.717 against 1/sqrt(2). */
    char want_radius[64];
    snprintf(want_radius, sizeof want_radius, "agrees: %+.1f%% from",
             100.0 * (0.717 / (1.0 / sqrt(2.0)) - 1.0));
    while (f && fgets(line, sizeof line, f)) {
        int is_row = !strncmp(line, "<tr><td", 7);
        rows += is_row;
        not_run += is_row && strstr(line, "not run") != NULL;
        movie_ok += !strncmp(line, MOVIE_ROW, strlen(MOVIE_ROW)) && strstr(line, "class=\"ok\"");
        cards += strstr(line, "<table class=\"v cards\">") != NULL;
        radius += is_row && strstr(line, ">ring radius</td>") && strstr(line, want_radius);
        for (const char *c = line; is_row && (c = strstr(c, "<td")) != NULL; c++)
            unlabelled += strncmp(c, "<td data-label=\"", 16) != 0;
    }
    if (f)
        fclose(f);
    /* ZFH at 0, ring radius, bistability, two branches, movie: 6 rows (no sweep points given). */
    tu_check(rc == 0 && rows == 6 && not_run == 0 && movie_ok == 1 && radius == 1,
             "page: one row per measured result, verdict classes",
             "rc %d rows %d not_run %d "
             "movie_ok %d radius %d (want '%s')",
             rc, rows, not_run, movie_ok, radius, want_radius);
    tu_check(cards == 1 && unlabelled == 0,
             "page: the verdict table reflows as cards, every cell named", "cards %d unlabelled %d",
             cards, unlabelled);
    report_values_free(&v);
}

/* The transition's readers (report_transition.c): the crossings per coupling of a points CSV,
 * the conventions' per-IC CSVs and their verdicts, the paper-like start. */
static void check_transition(const char *dir) {
    char path[600];
    report_values v;
    report_values_init(&v);
    snprintf(path, sizeof path, "%s/plane.csv", dir);
    /* a = 2 rises antisymmetrically about 0.15: the logistic MLE crosses at 0.15 exactly */
    write_file(path, "point,N,a,mu,sigma,runs,ring\n"
                     "0,50,1,2,0,10,10\n1,50,1,2,0.1,10,10\n"
                     "2,50,2,2,0,10,0\n3,50,2,2,0.1,10,2\n4,50,2,2,0.2,10,8\n5,50,2,2,0.3,10,10\n"
                     "6,50,3,2,0,10,0\n7,50,3,2,0.3,10,0\n");
    report_crossings_read(path, "a", &v.plane);
    const report_crossings *c = &v.plane;
    tu_check(c->n == 3 && c->x[0] == 1 && c->x[1] == 2 && c->x[2] == 3 &&
                 fabs(c->sigma_half[1] - 0.15) < 1e-9 && isnan(c->sigma_half[0]) &&
                 c->p_min[0] == 1.0 && isnan(c->sigma_half[2]) && c->p_max[2] == 0.0 &&
                 c->sigma_max[2] == 0.3,
             "plane CSV: one crossing per coupling, the flat ones marked",
             "n %zu x %g %g %g half %g %g %g", c->n, c->x[0], c->x[1], c->x[2], c->sigma_half[0],
             c->sigma_half[1], c->sigma_half[2]);
    /* ic_seed, sigma_half, se, runs, ring: seed 3 never crosses (rotating: above every
     * crossing); the velocity row is ring throughout (below every crossing) */
    const char *rows[4][2] = {
        {"paper", "1,0.05,0.01,8,4\n2,0.1,0.01,8,4\n3,nan,nan,8,0\n4,0.2,0.01,8,4\n"},
        {"history", "1,0.65,0.02,8,1\n2,0.6,0.02,8,1\n"},
        {"dt", "1,0.06,0.01,8,4\n"},
        {"velocity", "1,nan,nan,8,8\n2,nan,nan,8,8\n3,0.3,0.01,8,6\n"}};
    for (int k = 0; k < 4; k++) {
        char text[256];
        snprintf(path, sizeof path, "%s/conv_%s_ics.csv", dir, rows[k][0]);
        snprintf(text, sizeof text, "point,ic_seed,sigma_half,sigma_half_se,runs,ring\n%s",
                 rows[k][1]);
        /* the point column first: every data row gets a leading "0," */
        char body[256] = "", *line = strtok(text, "\n");
        for (int first = 1; line; line = strtok(NULL, "\n"), first = 0)
            snprintf(body + strlen(body), sizeof body - strlen(body), "%s%s\n", first ? "" : "0,",
                     line);
        write_file(path, body);
    }
    report_conventions_read(dir, &v);
    tu_check(v.conv[0].read && v.conv[0].seed1 == 0.05 && v.conv[0].seed1_se == 0.01 &&
                 fabs(v.conv[0].median - 0.15) < 1e-15 && v.conv[0].starts == 4 &&
                 v.conv[2].seed1 == 0.65 && !v.conv[1].read && v.conv[6].seed1 == -INFINITY &&
                 v.conv[6].median == -INFINITY,
             "conventions: seed 1, its se and the median (a start that never crosses is above)",
             "read %d seed1 %g se %g median %g starts %zu", v.conv[0].read, v.conv[0].seed1,
             v.conv[0].seed1_se, v.conv[0].median, v.conv[0].starts);
    snprintf(path, sizeof path, "%s/conv.html", dir);
    FILE *f = fopen(path, "w");
    if (f) {
        report_conventions_html(f, &v);
        fclose(f);
    }
    f = fopen(path, "r");
    char line[4096];
    int moves = 0, within = 0, full_only = 0, ring_all = 0;
    while (f && fgets(line, sizeof line, f)) {
        ring_all += strstr(line, "--initial-velocity unit") &&
                    strstr(line, "the ring at every &sigma;</td><td>the ring at every") &&
                    strstr(line, "<b>moves</b>");
        moves += strstr(line, "--history zero") && strstr(line, "<b>moves</b>");
        within += strstr(line, "--dt 0.02") && strstr(line, "within the error");
        full_only += strstr(line, "in --full only") != NULL;
    }
    if (f)
        fclose(f);
    tu_check(moves == 1 && within == 1 && full_only == 2 && ring_all == 1,
             "conventions table: 0.65 against 0.05 moves, 0.06 does not, the slow rows --full only",
             "moves %d within %d full-only %d", moves, within, full_only);
    v.basins.n = 3;
    const uint64_t seeds[3] = {1, 9, 12};
    const double sh[3] = {0.036, 0.16, 0.25};
    for (int k = 0; k < 3; k++) {
        v.basins.seed[k] = seeds[k];
        v.basins.sigma_half[k] = sh[k];
    }
    tu_check(report_paperlike_choose(&v) == 9, "the paper-like start: closest to 0.2", "%llu",
             (unsigned long long)report_paperlike_choose(&v));
    v.basins.sigma_half[1] = v.basins.sigma_half[2] = NAN;
    v.basins.sigma_half[0] = NAN;
    tu_check(report_paperlike_choose(&v) == 1, "no start crosses: seed 1", "%llu",
             (unsigned long long)report_paperlike_choose(&v));
    report_values_free(&v);
}

/* The phone's reflow (report_html_reflow) against the exact markup it must give: the header's
 * tags dropped and a quote escaped in the labels, a header cell spanning two columns naming
 * both, a cell spanning columns left unnamed, the class added beside one there, a table without
 * a header row and everything outside tables copied as they are; inline code kept on one line
 * (short: the code, long: each word), code with markup inside and <pre> untouched. */
static void check_reflow(void) {
    const char *body =
        "<p>a <code>--normalize degree</code> b</p>\n<table class=\"v\"><tr><th>&sigma;<sub>c"
        "</sub></th><th colspan=\"2\">say \"x\"</th></tr>\n<tr><td>1</td><td class=\"ok\">2"
        "</td><td>3</td></tr>\n<tr><td colspan=\"3\">none</td></tr></table>\n<table><tr><td>"
        "no header</td></tr></table>\n<pre>-R 2 --ics 4</pre><code>x<sub>1</sub></code>"
        "<code>sweep --sigma 0:0.3:16 -R 10 --seed 9 --t-end 200</code>";
    const char *want =
        "<p>a <code class=\"nw\">--normalize degree</code> b</p>\n<table class=\"v cards\"><tr>"
        "<th>&sigma;<sub>c</sub></th><th colspan=\"2\">say \"x\"</th></tr>\n<tr><td "
        "data-label=\"&sigma;c\">1</td><td data-label=\"say &quot;x&quot;\" class=\"ok\">2</td>"
        "<td data-label=\"say &quot;x&quot;\">3</td></tr>\n<tr><td colspan=\"3\">none</td></tr>"
        "</table>\n<table><tr><td>no header</td></tr></table>\n<pre>-R 2 --ics 4</pre><code>x"
        "<sub>1</sub></code><code><span class=\"nw\">sweep</span> <span class=\"nw\">--sigma"
        "</span> <span class=\"nw\">0:0.3:16</span> <span class=\"nw\">-R</span> <span "
        "class=\"nw\">10</span> <span class=\"nw\">--seed</span> <span class=\"nw\">9</span> "
        "<span class=\"nw\">--t-end</span> <span class=\"nw\">200</span></code>";
    char *got = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&got, &len);
    if (m) {
        report_html_reflow(m, body);
        fclose(m);
    }
    tu_check(got && !strcmp(got, want), "reflow: cards with labelled cells, code kept whole",
             "got\n%s\nwant\n%s", got ? got : "(null)", want);
    free(got);
}

int main(void) {
    check_reflow();
    check_json();
    check_readers(tu_tmpdir());
    check_transition(tu_tmpdir());
    return tu_finish();
}
