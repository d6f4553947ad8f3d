/*
 * plot_check.c - the layout checks of a recorded figure (plot.h's layout record; issue 27), for
 * the tests and for every figure a program draws while ds_figure_check_set holds a callback:
 *   - the data inside the frame of its panel (nothing clipped);
 *   - no text box off the page, across a frame's edge, or over another text box; no legend box
 *     off the page, across a frame, or crossed by a curve or a disc;
 *   - with DS__CHECK_PRINT (a figure drawn at the column it is printed at): every text at the
 *     page's one size DS__FIG_TEXT_MM, 7 to 9 pt;
 *   - every panel drawn with equal aspect where the figure is spatial (DS__CHECK_SPATIAL, or
 *     ds__fig_spatial), and the unit lengths along x and y equal in every such panel, measured
 *     from the frame and the window;
 *   - legend entries with different labels never sharing key and colour, nor two line keys a
 *     colour other than black or grey for lines drawn in different panels (a shared legend);
 *     a map explained by a key of swatches;
 *   - a curve (or discs) hidden under a later identical one only with a text saying "identical".
 * Conventions: boxes in page NDC (plot.h); EPS below, the tolerance of "overlap", is rounding.
 * Errors: none; a failed check is the return value 0 with the first problem in why (cut to
 * why_len, which may be 0).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* Overlaps smaller than this (NDC) are rounding, not collisions. */
#define EPS 1e-4
/* The font size in points of text whose PLplot character height is text_mm on paper: cairo
 * sets the font's em to FONT_EM_PER_CHAR character heights (measured by test_figures_layout's
 * font_size_measured from the rendered cap height of DejaVu Sans, 0.729 em). */
#define FONT_EM_PER_CHAR 1.34
/* Text sizes within this fraction are the same size (plschr's double arithmetic). */
#define FONT_SAME 1e-3
/* A spatial panel's unit lengths along x and y agree within this fraction: PLplot's viewport is
 * set in exact NDC, so only the pixel grid (1 in 200 for the smallest frames checked) spoils it. */
#define ASPECT_TOL 0.01

double ds__fig_text_points(double text_mm) {
    return text_mm * FONT_EM_PER_CHAR * 72.0 / 25.4;
}

typedef struct {
    const ds__fig_record *r;
    int figure;
    char *why;
    size_t len;
} check_ctx;

/* 0, with the message in c->why. */
static int fail(const check_ctx *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    if (c->len > 0)
        vsnprintf(c->why, c->len, fmt, ap);
    va_end(ap);
    return 0;
}

static int overlap(ds__box a, ds__box b) {
    return a.x0 < b.x1 - EPS && b.x0 < a.x1 - EPS && a.y0 < b.y1 - EPS && b.y0 < a.y1 - EPS;
}

static int inside(ds__box in, ds__box out) {
    return in.x0 >= out.x0 - EPS && in.x1 <= out.x1 + EPS && in.y0 >= out.y0 - EPS &&
           in.y1 <= out.y1 + EPS;
}

/* Whether segment p-q meets box b (Liang-Barsky clipping). */
static int segment_meets(double px, double py, double qx, double qy, ds__box b) {
    double t0 = 0.0, t1 = 1.0, dx = qx - px, dy = qy - py;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {px - b.x0, b.x1 - px, py - b.y0, b.y1 - py};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0)
                return 0;
        } else {
            double t = q[i] / p[i];
            if (p[i] < 0.0)
                t0 = fmax(t0, t);
            else
                t1 = fmin(t1, t);
        }
    }
    return t0 <= t1;
}

static const ds__rec_item *find(const ds__fig_record *r, int fig, ds__rec_kind kind, int panel) {
    for (size_t k = 0; k < r->nitem; k++)
        if (r->item[k].figure == fig && r->item[k].kind == kind &&
            (kind == DS__REC_FIGURE || r->item[k].panel == panel))
            return &r->item[k];
    return NULL;
}

static int same_colour(ds__colour a, ds__colour b) {
    return a.r == b.r && a.g == b.g && a.b == b.b;
}

/* Data inside its frame; text and legends on the page and not across a frame. */
static int check_placed(const check_ctx *c, const ds__rec_item *a) {
    const ds__fig_record *r = c->r;
    const ds__box page = {0.0, 1.0, 0.0, 1.0};
    if (a->kind == DS__REC_LINE || a->kind == DS__REC_POINTS) {
        const ds__rec_item *f = find(r, a->figure, DS__REC_FRAME, a->panel);
        if (f == NULL)
            return fail(c, "data outside any panel");
        if (!inside(a->box, f->box))
            return fail(c,
                        "figure %d panel %d: data [%.4f, %.4f] x [%.4f, %.4f] outside its frame "
                        "[%.4f, %.4f] x [%.4f, %.4f] (clipped)",
                        a->figure, a->panel, a->box.x0, a->box.x1, a->box.y0, a->box.y1, f->box.x0,
                        f->box.x1, f->box.y0, f->box.y1);
    }
    if (a->kind != DS__REC_TEXT && a->kind != DS__REC_LEGEND)
        return 1;
    if (!inside(a->box, page))
        return fail(c, "figure %d: \"%s\" off the page", a->figure, a->text);
    for (size_t j = 0; j < r->nitem; j++) {
        const ds__rec_item *f = &r->item[j];
        if (f->kind == DS__REC_FRAME && f->figure == a->figure && overlap(a->box, f->box) &&
            !inside(a->box, f->box))
            return fail(c, "figure %d: %s \"%s\" across the frame of panel %d", a->figure,
                        a->kind == DS__REC_TEXT ? "text" : "legend", a->text, f->panel);
    }
    return 1;
}

/* No text over a later text; no curve or disc through a legend's box. */
static int check_clear(const check_ctx *c, size_t k) {
    const ds__fig_record *r = c->r;
    const ds__rec_item *a = &r->item[k];
    if (a->kind == DS__REC_TEXT)
        for (size_t j = k + 1; j < r->nitem; j++) {
            const ds__rec_item *b = &r->item[j];
            if (b->kind == DS__REC_TEXT && b->figure == a->figure && overlap(a->box, b->box))
                return fail(c,
                            "figure %d: text \"%s\" [%.3f, %.3f] x [%.3f, %.3f] overlaps \"%s\" "
                            "[%.3f, %.3f] x [%.3f, %.3f]",
                            a->figure, a->text, a->box.x0, a->box.x1, a->box.y0, a->box.y1, b->text,
                            b->box.x0, b->box.x1, b->box.y0, b->box.y1);
        }
    if (a->kind != DS__REC_LEGEND)
        return 1;
    for (size_t j = 0; j < r->nitem; j++) {
        const ds__rec_item *b = &r->item[j];
        if (b->figure != a->figure || (b->kind != DS__REC_LINE && b->kind != DS__REC_POINTS))
            continue;
        for (size_t q = 0; q < b->n; q++) {
            const double *p = r->xy + 2 * (b->first + q);
            int hit = b->kind == DS__REC_POINTS || b->n == 1
                          ? overlap((ds__box){p[0], p[0] + 2 * EPS, p[1], p[1] + 2 * EPS}, a->box)
                          : q + 1 < b->n && segment_meets(p[0], p[1], p[2], p[3], a->box);
            if (hit)
                return fail(c, "figure %d: the legend's box crosses data of panel %d", a->figure,
                            b->panel);
        }
    }
    return 1;
}

/* The text size of a printed figure; equal aspect where asked for and where drawn so. */
static int check_print(const check_ctx *c, const ds__rec_item *a, const ds__rec_item *fig,
                       unsigned flags) {
    int spatial = (flags & DS__CHECK_SPATIAL) || fig->equal_aspect;
    if (a->kind == DS__REC_FRAME && spatial && !a->equal_aspect)
        return fail(c, "figure %d panel %d: a spatial panel without equal aspect", a->figure,
                    a->panel);
    if (a->kind == DS__REC_TEXT && (flags & DS__CHECK_PRINT)) {
        double pt = ds__fig_text_points(a->text_mm);
        if (fabs(a->text_mm / DS__FIG_TEXT_MM - 1.0) > FONT_SAME || pt < DS__FIG_FONT_PT_MIN ||
            pt > DS__FIG_FONT_PT_MAX)
            return fail(c, "figure %d: text \"%s\" at %.2f pt, not the page's %.2f pt", a->figure,
                        a->text, pt, ds__fig_text_points(DS__FIG_TEXT_MM));
    }
    if (a->kind == DS__REC_FRAME && a->equal_aspect) {
        double ux = (a->box.x1 - a->box.x0) * fig->width / (a->win.x1 - a->win.x0);
        double uy = (a->box.y1 - a->box.y0) * fig->height / (a->win.y1 - a->win.y0);
        if (fabs(ux / uy - 1.0) > ASPECT_TOL)
            return fail(c, "figure %d panel %d: aspect %.4f, x drawn %.1f%% longer than y",
                        a->figure, a->panel, ux / uy, 100.0 * (ux / uy - 1.0));
    }
    return 1;
}

/* The panels (a bit each, panel % 64) where the curves or discs that key e names are drawn: its
 * colour, and a line key's style or a disc key's discs; error bars and arrows are not counted. */
static uint64_t key_panels(const ds__fig_record *r, const ds__rec_item *e) {
    uint64_t m = 0;
    for (size_t j = 0; j < r->nitem; j++) {
        const ds__rec_item *d = &r->item[j];
        if (d->figure != e->figure || d->panel < 0 || d->decor ||
            !same_colour(d->colour, e->colour))
            continue;
        if ((e->key <= DS__KEY_DASHDOT && d->kind == DS__REC_LINE && d->style == (int)e->key) ||
            (e->key == DS__KEY_DISC && d->kind == DS__REC_POINTS))
            m |= (uint64_t)1 << (d->panel % 64);
    }
    return m;
}

/* Distinct legend entries never share key and colour; nor two line keys a colour (other than
 * black and greys, which are for marks and references) between different panels: lines of one
 * colour in different styles are one family of curves (Hopf approximated and exact) seen side
 * by side, but one colour's line naming one thing in a panel and another in the next is one
 * colour of two meanings (Fig. 2c's blue, issue 27). A line and a disc of one colour differ in
 * shape and may share it (the waves figure's green: a stable range, a stable point). */
static int check_keys(const check_ctx *c, size_t k) {
    const ds__fig_record *r = c->r;
    const ds__rec_item *a = &r->item[k];
    if (a->kind != DS__REC_KEY)
        return 1;
    for (size_t j = k + 1; j < r->nitem; j++) {
        const ds__rec_item *b = &r->item[j];
        if (b->kind != DS__REC_KEY || b->figure != a->figure ||
            !same_colour(b->colour, a->colour) || strcmp(a->text, b->text) == 0)
            continue;
        if (b->key == a->key)
            return fail(c, "figure %d: legend entries \"%s\" and \"%s\" share key and colour",
                        a->figure, a->text, b->text);
        int lines = a->key <= DS__KEY_DASHDOT && b->key <= DS__KEY_DASHDOT;
        int skip = !lines || (a->colour.r == a->colour.g && a->colour.g == a->colour.b);
        uint64_t pa = skip ? 0 : key_panels(r, a), pb = skip ? 0 : key_panels(r, b);
        if (pa && pb && !(pa & pb))
            return fail(c,
                        "figure %d: legend entries \"%s\" and \"%s\" share a colour in different "
                        "panels (one colour, two meanings)",
                        a->figure, a->text, b->text);
    }
    return 1;
}

/* A curve hidden under a later one: the same vertices, and the later one solid (a dashed or
 * dotted one lets the earlier show in its gaps); discs at the same centres of the same size (a
 * smaller later one leaves a ring of the earlier). Else a note "identical". A map explained by
 * swatches. */
static int check_hidden(const check_ctx *c, size_t k) {
    const ds__fig_record *r = c->r;
    const ds__rec_item *a = &r->item[k];
    if ((a->kind == DS__REC_LINE && a->n > 2) || a->kind == DS__REC_POINTS)
        for (size_t j = k + 1; j < r->nitem; j++) {
            const ds__rec_item *b = &r->item[j];
            if (b->kind != a->kind || b->figure != a->figure || b->panel != a->panel ||
                b->n != a->n ||
                memcmp(r->xy + 2 * a->first, r->xy + 2 * b->first, 2 * a->n * sizeof *r->xy))
                continue;
            if (a->kind == DS__REC_LINE ? b->style != 0 : b->size < 0.8 * a->size)
                continue;
            int noted = 0;
            for (size_t q = 0; q < r->nitem; q++)
                noted |= r->item[q].kind == DS__REC_TEXT && r->item[q].figure == a->figure &&
                         strstr(r->item[q].text, "identical") != NULL;
            if (!noted)
                return fail(c,
                            "figure %d panel %d: two curves coincide, with no note "
                            "\"identical\"",
                            a->figure, a->panel);
        }
    if (a->kind == DS__REC_MAP) {
        int swatch = 0;
        for (size_t j = 0; j < r->nitem; j++)
            swatch |= r->item[j].kind == DS__REC_KEY && r->item[j].figure == a->figure &&
                      r->item[j].key == DS__KEY_SWATCH;
        if (!swatch)
            return fail(c, "figure %d panel %d: a map with no colour key", a->figure, a->panel);
    }
    return 1;
}

int ds__fig_check(const ds__fig_record *r, int figure, unsigned flags, char *why, size_t why_len) {
    check_ctx c = {r, figure, why, why_len};
    if (why_len > 0)
        why[0] = '\0';
    if (r->nomem)
        return fail(&c, "record incomplete (out of memory)");
    if (r->figures == 0)
        return fail(&c, "no figure recorded");
    for (size_t k = 0; k < r->nitem; k++) {
        const ds__rec_item *a = &r->item[k];
        if (figure >= 0 && a->figure != figure)
            continue;
        const ds__rec_item *fig = find(r, a->figure, DS__REC_FIGURE, -1);
        if (fig == NULL)
            return fail(&c, "item of no figure");
        if (!check_placed(&c, a) || !check_clear(&c, k) || !check_print(&c, a, fig, flags) ||
            !check_keys(&c, k) || !check_hidden(&c, k))
            return 0;
    }
    return 1;
}
