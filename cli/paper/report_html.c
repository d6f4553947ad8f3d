/*
 * report_html.c - step 3 of the report page (report.h): index.html from the measured values. The
 * page is self-contained (relative links only, inline style, no external script) and readable on
 * a phone; each stated result of the paper gets one table row with what this run measured and a
 * plain verdict. The verdict's class (ok, bad, mix, na) colours it.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include "delayswarm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char STYLE[] =
    "body{font-family:system-ui,sans-serif;max-width:1100px;margin:auto;padding:1em;"
    "line-height:1.45;color:#222}\nimg,video{max-width:100%;height:auto;border:1px "
    "solid #ddd}\nvideo{width:7in}\ncode,pre{background:#f4f4f4;padding:.15em .3em;"
    "border-radius:3px;overflow-x:auto}\n"
    /* Commands wrap at spaces; only a word longer than the line (a long path) is broken. */
    "pre{padding:.6em;white-space:pre-wrap;word-break:normal;overflow-wrap:anywhere}\n"
    ".nw{white-space:nowrap}\n"
    "table{border-collapse:collapse;width:100%;font-size:.95em;margin:.6em 0}\ntd,th{border:1px "
    "solid #ccc;padding:.35em .5em;vertical-align:top}\nth{background:#f0f0f0}\n"
    ".ok{color:#176117;font-weight:600}.bad{color:#a01818;font-weight:600}.na{color:#555}\n"
    ".mix{color:#8a5a00;font-weight:600}\n"
    /* Cells wrap at spaces only, never inside a number. */
    ".tw,.scroll{overflow-x:auto}td{overflow-wrap:normal;word-break:normal;hyphens:none}\n"
    "@media (max-width:640px){h1{font-size:1.35em}table{font-size:.9em}}\n"
    /* Every table on a phone (report_html_reflow gives each its class "cards" and its cells
     * data-label): each row a card of its cells, one under the other, each named by its column
     * (the header row hidden), so that it reflows instead of scrolling; a card is named by its
     * first cell, in bold (the verdict table's without its column's name, "item"). */
    "@media (max-width:640px){table.cards,table.cards tbody,table.cards tr,table.cards td"
    "{display:block}table.cards tr:first-child{display:none}table.cards tr{border:1px solid "
    "#ccc;margin:.5em 0}table.cards td{border:none;padding:.2em .5em}table.cards "
    "td:first-child{font-weight:600}table.cards td[data-label]::before{content:attr(data-label) "
    "': ';color:#555;font-weight:400}table.v td:first-child::before{content:none}}\n"
    /* A double-column figure on a phone: its size on paper (7 in, 672 CSS pixels, its text the
     * print's 8.7 pt) in a box that scrolls sideways, rather than shrunk to the screen's width
     * with its text at about half that; a tap opens the PDF. */
    "@media (max-width:640px){a.wide{display:block;overflow-x:auto;max-width:100%}"
    "a.wide img{max-width:none}a.wide::after{content:'\\2194  scroll sideways for the rest, "
    "or tap for the PDF';display:block;font-size:.8em;color:#555}}\n"
    /* Figures at their size on paper (report_figure), side by side where they fit. */
    ".fig2{display:flex;flex-wrap:wrap;gap:1em}.fig2 a{flex:0 1 auto;min-width:0}\n"
    "nav.toc{background:#f7f7f7;border:1px solid #ddd;padding:.4em 1em;margin:1em 0}"
    "nav.toc ol{margin:.3em 0}\n";

/* With ?check the page reports whether every image and the video loaded, and its layout at the
 * window's width (used by the test): the page's width against the window's (wider: the page
 * scrolls sideways), the tables wider than their box and the commands (pre) wider than theirs
 * (then they scroll or are cut), the widest video in CSS pixels and the page's height (for a
 * full-page screenshot); in a frame, to its parent too (headless Chromium's window is at least
 * 500 pixels wide: the test sets a phone's 390 as a frame's width). */
static const char CHECK_SCRIPT[] =
    "<script>\n/* With ?check the page reports whether every image and the video "
    "loaded, and its layout (used by the test). */\nif (location.search.indexOf('check') >= 0) "
    "window.addEventListener('load', function () {\n  setTimeout(function () {\n    "
    "var bad = [];\n    document.querySelectorAll('img').forEach(function (i) { if "
    "(!i.complete || i.naturalWidth === 0) bad.push(i.src); });\n    "
    "document.querySelectorAll('video').forEach(function (v) { if (v.readyState < 1) "
    "bad.push(v.src); });\n    var d = document.createElement('p'); d.id = "
    "'check';\n    d.textContent = bad.length ? 'REPORT-BROKEN ' + bad.join(' ') : "
    "'REPORT-OK';\n    var wt = 0, wp = 0, vw = 0, e = document.documentElement;\n    "
    "document.querySelectorAll('table').forEach(function (t) { if "
    "(t.getBoundingClientRect().width > t.parentElement.clientWidth + 1) wt++; });\n    "
    "document.querySelectorAll('pre').forEach(function (p) { if (p.scrollWidth > "
    "p.clientWidth + 1) wp++; });\n    document.querySelectorAll('video').forEach(function "
    "(v) { vw = Math.max(vw, v.getBoundingClientRect().width); });\n    var l = "
    "document.createElement('p'); l.id = 'layout';\n    l.textContent = 'LAYOUT page ' + "
    "e.scrollWidth + ' window ' + window.innerWidth + ' tables-wider ' + wt + ' pre-wider ' + "
    "wp + ' video ' + Math.round(vw) + ' height ' + e.scrollHeight;\n    "
    "document.body.appendChild(d);\n    document.body.appendChild(l);\n    if (window.parent "
    "!== window) window.parent.postMessage(d.textContent + ' ' + l.textContent, '*');\n  }, "
    "1500);\n});\n"
    "</script>\n";

static void row(FILE *f, const char *item, const char *paper, const char *measured,
                const char *verdict) {
    int agrees = strstr(verdict, "agrees") != NULL, differs = strstr(verdict, "differs") != NULL;
    const char *cls = agrees && differs ? "mix" : agrees ? "ok" : differs ? "bad" : "na";
    fprintf(f, "<tr><td>%s</td><td>%s</td><td>%s</td><td class=\"%s\">%s</td></tr>\n", item, paper,
            measured, cls, verdict);
}

static void head(FILE *f, const report_values *v) {
    fprintf(f,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<title>delayswarm: the paper, reproduced</title>\n<style>\n%s"
            "</style></head><body>\n<h1>Randomly distributed delayed communication and coherent "
            "swarm patterns &mdash; reproduced</h1>\n",
            STYLE);
    fprintf(f,
            "<p>Lindley, Mier-y-Teran-Romero, Schwartz. Every figure below was made by the "
            "command shown under it, by <code>delayswarm %s</code>, in this run: <b>%s</b> "
            "(%.0f s on this machine).%s</p>\n",
            ds_version_string(), v->full ? "--full, the paper's scale" : "--quick", v->wall,
            v->full
                ? ""
                : " <b>Quick mode:</b> Fig. 2 uses 21 values of &sigma; &times; 10 delay "
                  "realisations (the paper: 100 &times; 100) and shorter continuation steps; "
                  "run <code class=\"nw\">delayswarm paper --full</code> for the paper's scale.");
}

/* The ZFH rows: sigma = 0 against (1/2, 2), the others against the paper's formula. */
#define ZFH_AGREE 0.01
static void zfh_rows(FILE *f, const report_values *v) {
    char paper[256], meas[512], item[64], verdict[512];
    const report_zfh *z0 = &v->zfh[0];
    if (z0->found && z0->count >= 1 && z0->sigma == 0.0) {
        snprintf(meas, sizeof meas, "(%.6f, %.6f)", z0->a, z0->mu);
        /* The size of the difference, against the solve's tolerance (1e-6, as below). */
        double da = z0->a - 0.5, dm = z0->mu - 2.0;
        if (fabs(da) < 1e-6 && fabs(dm) < 1e-6)
            snprintf(verdict, sizeof verdict,
                     "agrees: a and &mu; equal to 1/2 and 2 within the solve's 1e-6");
        else
            snprintf(verdict, sizeof verdict, "differs by (%+.1e, %+.1e), beyond the solve's 1e-6",
                     da, dm);
        row(f, "ZFH point at &sigma; = 0", "(a, &mu;) = (1/2, 2)", meas, verdict);
    } else {
        row(f, "ZFH point at &sigma; = 0", "(1/2, 2)", "not computed", "not measured");
    }
    for (int q = 1; q < REPORT_ZFH_SIGMAS; q++) {
        const report_zfh *z = &v->zfh[q];
        double s2 = z->sigma * z->sigma;
        double am = (1.0 - sqrt(1.0 - s2)) / s2, ap = (1.0 + sqrt(1.0 - s2)) / s2;
        if (!z->found || z->count < 1 || !(z->sigma > 0.0 && z->sigma < 1.0))
            continue;
        snprintf(paper, sizeof paper, "(a&plusmn;, 1/a&plusmn;): (%.4f, %.4f) and (%.3f, %.4f)", am,
                 1.0 / am, ap, 1.0 / ap);
        snprintf(meas, sizeof meas, "exact transform (truncated at 0): %zu point%s, (%.4f, %.4f)",
                 z->count, z->count > 1 ? "s" : "", z->a, z->mu);
        /* The paper's formula is the untruncated Gaussian's: the truncation at tau = 0 moves the
         * exact point by the order of the mass cut off, Phi(-mu / sigma) = 1.3e-3 at the lower
         * point for sigma = 0.6 (docs/analysis.md measures 2e-3 there); the point itself is
         * solved to 1e-6. Agreement within 1%, which bounds that effect, the difference given; one
         * below the solve's 1e-6 (relative 1e-5 at a ~ 0.5) is stated as such ("-0.00%" before). */
        double rel = (z->a - am) / am;
        int agree_lo = fabs(rel) < ZFH_AGREE;
        char diff[64];
        if (fabs(rel) < 1e-5)
            snprintf(diff, sizeof diff, "equal to the formula's within the solve's 1e-6");
        else
            snprintf(diff, sizeof diff, "%+.2f%% from the formula", 100.0 * rel);
        snprintf(verdict, sizeof verdict,
                 "%s (lower point: a %s, within the %.0f%% the truncation "
                 "at &tau; = 0 may move it)%s",
                 agree_lo ? "agrees" : "differs", diff, 100.0 * ZFH_AGREE,
                 z->count < 2 ? "; the upper point does not exist once the Gaussian is "
                                "truncated at &tau; = 0 (not a disagreement: the paper's formula "
                                "neglects the truncation)"
                              : "");
        snprintf(item, sizeof item, "ZFH points at &sigma; = %.1f", z->sigma);
        row(f, item, paper, meas, verdict);
    }
}

/* Fig. 1: the ring's radius and the bistability. */
static void fig1_rows(FILE *f, const report_values *v) {
    char meas[512];
    const char *bist = "bistability at &sigma; = 0.15, N = 150";
    const char *bist_paper = "ring or rotating, depending on the delays";
    if (isfinite(v->ring_dr)) {
        snprintf(meas, sizeof meas,
                 "&lt;&delta;r&gt; = %.4f in the ring of Fig. 1b (1/&radic;a = "
                 "%.4f; finite-N ring of fixed delay: 0.7249 at N = 50)",
                 v->ring_dr, 1.0 / sqrt(2.0));
        /* The difference's size and its uncertainty: the batch-means standard error of the
         * run's window (report_read_ring_series), relative to 1/sqrt(a). */
        double rel = v->ring_dr * sqrt(2.0) - 1.0, se = v->ring_dr_se * sqrt(2.0);
        char verdict[200], unc[120] = "";
        if (isfinite(se))
            snprintf(unc, sizeof unc,
                     " &plusmn; %.2f%% (the standard error of the run's window, %d batch means)",
                     100.0 * se, REPORT_BATCHES);
        snprintf(verdict, sizeof verdict, "%s: %+.1f%%%s from 1/&radic;a (%s 5%%)",
                 fabs(rel) < 0.05 ? "agrees" : "differs", 100.0 * rel, unc,
                 fabs(rel) < 0.05 ? "within" : "beyond");
        row(f, "ring radius", "&sim; 1/&radic;a", meas, verdict);
    }
    if (isfinite(v->rot_dr) && isfinite(v->ring_dr)) {
        snprintf(meas, sizeof meas,
                 "both found: rotating at delay seed %.0f (&lt;&delta;r&gt; = "
                 "%.4f), ring at delay seed %.0f",
                 v->rot_seed, v->rot_dr, v->ring_seed);
        row(f, bist, bist_paper, meas, "agrees");
    } else {
        row(f, bist, bist_paper, "only one state found within the seed budget (see Fig. 1)",
            "differs");
    }
}

/* Fig. 2: small sigma and the transition (where P(ring) first reaches 1/2, interpolated), with
 * the basins' spread over starts (report_basins.c). */
static void fig2_rows(FILE *f, const report_values *v) {
    const report_point *pts = v->points;
    size_t npts = v->npoints;
    double cross = NAN;
    char meas[512];
    if (!npts)
        return;
    for (size_t q = 1; q < npts; q++)
        if (pts[q - 1].p_ring < 0.5 && pts[q].p_ring >= 0.5) {
            double t = (0.5 - pts[q - 1].p_ring) / (pts[q].p_ring - pts[q - 1].p_ring);
            cross = pts[q - 1].sigma + t * (pts[q].sigma - pts[q - 1].sigma);
            break;
        }
    if (pts[0].p_ring >= 0.5)
        cross = pts[0].sigma;
    snprintf(meas, sizeof meas, "P(ring) = %.2f [%.2f, %.2f] at &sigma; = 0", pts[0].p_ring,
             pts[0].p_lo, pts[0].p_hi);
    row(f, "small &sigma;, this initial condition", "converges to the rotating state", meas,
        pts[0].p_ring < 0.5 ? "agrees" : "differs");
    /* The crossing's bracket: from the last sigma whose 95% interval lies below 1/2 to the
     * first whose interval lies above it (the crossing cannot be outside, at that confidence
     * point by point). */
    double lo = pts[0].sigma, hi = NAN;
    for (size_t q = 0; q < npts && isnan(hi); q++) {
        if (pts[q].p_hi < 0.5)
            lo = pts[q].sigma;
        if (pts[q].p_lo > 0.5)
            hi = pts[q].sigma;
    }
    char verdict[700];
    report_basins_verdict(v, cross, lo, hi, meas, sizeof meas, verdict, sizeof verdict);
    row(f, "transition of Fig. 2b (N = 50)", "P(ring) rises to 1 near &sigma; &asymp; 0.2", meas,
        verdict);
    report_basins_finding(v, meas, sizeof meas, verdict, sizeof verdict);
    row(f, "the transition over many starts (extension A, ours)",
        "one start, not given; P(ring) crosses 1/2 near 0.2", meas, verdict);
}

static void branch_row(FILE *f, const char *item, const char *paper, const report_branch *b,
                       const char *want) {
    char meas[160];
    if (b->steps)
        snprintf(meas, sizeof meas, "%s at all %d steps up to &sigma; = %.3g",
                 b->same ? b->state : "changes", b->steps, b->last_sigma);
    else
        snprintf(meas, sizeof meas, "not run");
    row(f, item, paper, meas,
        b->steps && b->same && !strcmp(b->state, want) ? "agrees" : "differs");
}

static void movie_row(FILE *f, const report_values *v) {
    char meas[512];
    const char *s0 = v->movie_state[0][0] ? v->movie_state[0] : "not run";
    const char *s1 = v->movie_state[1][0] ? v->movie_state[1] : "not run";
    snprintf(meas, sizeof meas,
             "&sigma; = 0.1: %s (&lt;&delta;r&gt; = %.3f); &sigma; = 0.3: %s "
             "(%.3f), over t in (36, 45)",
             s0, v->movie_dr[0], s1, v->movie_dr[1]);
    row(f, "movie", "left (&sigma; = 0.1) rotating, right (&sigma; = 0.3) ring", meas,
        !strcmp(s0, "rotating") && !strcmp(s1, "ring")
            ? "agrees"
            : "differs: with our initial condition both panels form rings by t = 45");
}

static void table(FILE *f, const report_values *v) {
    fprintf(f, "<h2>The paper's results next to this run's</h2>\n<div "
               "class=\"tw\"><table class=\"v\">\n<tr><th>item</th><th>"
               "the paper</th><th>measured here</th><th>verdict</th></tr>\n");
    zfh_rows(f, v);
    fig1_rows(f, v);
    fig2_rows(f, v);
    branch_row(f, "continuation from the rotating state",
               "stays near the rotating state (lower dashed)", &v->br_rot, "rotating");
    branch_row(f, "continuation from the ring state", "stays near the ring state (upper dashed)",
               &v->br_ring, "ring");
    movie_row(f, v);
    fprintf(f, "</table></div>\n");
}

/* The page's sections as a numbered list of links, then body with each <h2> given its id
 * (s1, s2, ...): the contents are read from the headings written, so that a section added by any
 * writer is listed. The links' text is the heading's without its tags. */
static void contents_and_body(FILE *f, const char *body) {
    fprintf(f, "<nav class=\"toc\"><b>Contents</b><ol>\n");
    int k = 0;
    for (const char *p = body; (p = strstr(p, "<h2>")) != NULL; p += 4) {
        const char *e = strstr(p, "</h2>");
        if (e == NULL)
            break;
        fprintf(f, "<li><a href=\"#s%d\">", ++k);
        for (const char *q = p + 4, *t = NULL; q < e; q++) {
            if (*q == '<')
                t = q;
            else if (t == NULL)
                fputc(*q, f);
            else if (*q == '>')
                t = NULL;
        }
        fprintf(f, "</a></li>\n");
    }
    fprintf(f, "</ol></nav>\n");
    k = 0;
    for (const char *p = body, *h; *p; p = h + 4) {
        if ((h = strstr(p, "<h2>")) == NULL) {
            fputs(p, f);
            break;
        }
        fwrite(p, 1, (size_t)(h - p), f);
        fprintf(f, "<h2 id=\"s%d\">", ++k);
    }
}

int report_html_write(FILE *f, const report_values *v) {
    char *body = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&body, &len);
    if (m == NULL)
        return -1;
    table(m, v);
    report_sections_html(m, v);
    fprintf(m, "<h2>Parameters and seeds</h2>\n<p>Initial condition: uniform in the unit box at "
               "rest, seed 1 (Fig. 1, Fig. 2 and the movie); history for t &lt; 0: the initial "
               "positions held constant; dt = 0.01; delays: Gaussian (&tau;<sub>0</sub> = &mu;, "
               "&tau;<sub>1</sub> = &sigma;) truncated to &tau; &ge; 0; realisation r of Fig. 2 "
               "uses delay seed 1 + r; window of &lt;&delta;r&gt;: the last 20%% of each run. "
               "Definitions: README.md and docs/ of the repository.</p>\n");
    int bad = ferror(m);
    if (fclose(m) != 0 || bad || body == NULL) {
        free(body);
        return -1;
    }
    char *cards = NULL;
    size_t clen = 0;
    m = open_memstream(&cards, &clen);
    if (m != NULL)
        report_html_reflow(m, body);
    free(body);
    if (m == NULL || fclose(m) != 0 || cards == NULL) {
        free(cards);
        return -1;
    }
    head(f, v);
    contents_and_body(f, cards);
    free(cards);
    fputs(CHECK_SCRIPT, f);
    fprintf(f, "</body></html>\n");
    return ferror(f) ? -1 : 0;
}
