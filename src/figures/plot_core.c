/*
 * plot_core.c - the ds__fig layer over PLplot (see plot.h, plot_impl.h): the guard around every
 * PLplot call, the layout record, text extents, colours and line styles, grids.
 *
 * PLplot's error model shapes this file. plexit() calls the handler given to plsexit(), then
 * prints and calls exit() whatever the handler returned; the only way to keep the process alive
 * is a handler that does not return. So every PLplot call runs inside guarded(), which arms a
 * jmp_buf that the handler jumps to. plabort() (non-fatal errors) prints to stderr unless the
 * stream has an error buffer from plsError(), so every stream we make gets one. Both hooks point at
 * file-level state: PLplot itself is process-global and not thread-safe, so nothing is lost by
 * that.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "plot_impl.h"
#include "atomic.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---------------------------------------------------------------- PLplot guard */

static PLINT pl_errcode;
static char pl_errmsg[1024]; /* plabort sprintf()s at most about 300 characters into it */
static jmp_buf *pl_guard;    /* non-NULL while a call of ours is inside PLplot */

static int on_plexit(const char *msg) {
    (void)msg;
    if (pl_guard != NULL)
        longjmp(*pl_guard, 1);
    /* Someone else's PLplot call: PLplot goes on to exit as it always would. */
    return 1;
}

/* Runs body with fig's stream current and PLplot's fatal and non-fatal errors caught; restores the
 * caller's stream. A caught error spoils the figure (fig->failed). */
ds_status ds__pl_guarded(ds__fig *fig, ds__pl_body body, const void *args) {
    jmp_buf env;
    jmp_buf *const outer = pl_guard;
    PLINT prev = 0;
    volatile ds_status st = DS_OK;

    plgstrm(&prev);
    if (fig->strm >= 0)
        plsstrm(fig->strm);
    pl_errcode = 0;
    pl_errmsg[0] = '\0';
    /* Re-armed on every call: another library in the process may have replaced the handler. */
    plsexit(on_plexit);
    pl_guard = &env;
    if (setjmp(env) == 0) {
        st = body(fig, args);
        if (st == DS_OK && pl_errcode != 0)
            st = DS_ERR_EXTERNAL;
    } else {
        st = DS_ERR_EXTERNAL;
    }
    pl_guard = outer;
    /* plsstrm() on a released stream number would quietly make a new stream. */
    if (!(fig->ended && prev == fig->strm))
        plsstrm(prev);
    if (st == DS_ERR_EXTERNAL && fig->failed == DS_OK)
        fig->failed = DS_ERR_EXTERNAL;
    return st;
}

void ds__pl_set_colour(ds__colour c) {
    plscol0(IDX_DRAW, c.r, c.g, c.b);
    plcol0(IDX_DRAW);
}

/* The current stream collects PLplot's non-fatal errors here instead of printing them. */
void ds__pl_error_buffers(void) {
    plsError(&pl_errcode, pl_errmsg);
}

/* ---------------------------------------------------------------- layout record */

/* The caller's record (ds__fig_record_set), or while a check callback is set
 * (ds_figure_check_set) and the caller records nothing, check_rec: each file figure recorded,
 * checked when closed, and the record emptied once no figure is open. recorder is the one in
 * use. */
static ds__fig_record *user_rec, *recorder;
static ds__fig_record check_rec;
static ds_figure_check_fn check_fn;
static void *check_ctx;
static int check_open; /* figures open that write to check_rec */

static void recorder_update(void) {
    recorder = user_rec ? user_rec : check_fn ? &check_rec : NULL;
}

void ds__fig_record_set(ds__fig_record *rec) {
    user_rec = rec;
    recorder_update();
}

void ds_figure_check_set(ds_figure_check_fn fn, void *ctx) {
    check_fn = fn;
    check_ctx = ctx;
    if (fn == NULL && check_open == 0)
        ds__fig_record_free(&check_rec);
    recorder_update();
}

void ds__fig_spatial(ds__fig *fig) {
    for (size_t k = recorder && fig && fig->rec_figure >= 0 ? recorder->nitem : 0; k-- > 0;)
        if (recorder->item[k].kind == DS__REC_FIGURE &&
            recorder->item[k].figure == fig->rec_figure) {
            recorder->item[k].equal_aspect = 1;
            break;
        }
}

void ds__pl_rec_figure_close(const ds__fig *fig, ds_status st, int keep) {
    if (fig->rec_figure < 0 || !fig->check)
        return;
    if (check_fn != NULL && st == DS_OK && keep && fig->path != NULL) {
        char why[512];
        int ok = ds__fig_check(&check_rec, fig->rec_figure, DS__CHECK_PRINT, why, sizeof why);
        check_fn(check_ctx, fig->path, ok, ok ? "" : why);
    }
    if (--check_open == 0)
        ds__fig_record_free(&check_rec);
}

void ds__fig_record_free(ds__fig_record *rec) {
    if (rec == NULL)
        return;
    free(rec->item);
    free(rec->xy);
    memset(rec, 0, sizeof *rec);
}

void ds__pl_rec_look(int style, double size, ds__colour c, int decor) {
    ds__fig_record *r = recorder;
    if (r == NULL || r->nitem == 0)
        return;
    ds__rec_item *it = &r->item[r->nitem - 1];
    if (it->kind == DS__REC_LINE || it->kind == DS__REC_POINTS) {
        it->style = style;
        it->size = size;
        it->colour = c;
        it->decor = decor;
    }
}

ds__rec_item *ds__pl_rec_add(const ds__fig *fig, ds__rec_kind kind, int panel) {
    ds__fig_record *r = recorder;
    ds__rec_item *it;

    if (r == NULL || fig->rec_figure < 0 || r->nomem)
        return NULL;
    if (r->nitem == r->item_cap) {
        size_t cap = r->item_cap ? 2 * r->item_cap : 256;
        ds__rec_item *p = realloc(r->item, cap * sizeof *p);
        if (p == NULL) {
            r->nomem = 1;
            return NULL;
        }
        r->item = p;
        r->item_cap = cap;
    }
    it = &r->item[r->nitem++];
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->figure = fig->rec_figure;
    it->panel = panel;
    return it;
}

void ds__pl_rec_text(const ds__fig *fig, int panel, ds__box box, const char *text) {
    ds__rec_item *it = ds__pl_rec_add(fig, DS__REC_TEXT, panel);
    if (it == NULL)
        return;
    it->box = box;
    it->text_mm = ds__pl_char_mm() / fig->mm;
    snprintf(it->text, sizeof it->text, "%s", text);
}

void ds__pl_rec_box(const ds__fig *fig, ds__rec_kind kind, int panel, ds__box box) {
    ds__rec_item *it = ds__pl_rec_add(fig, kind, panel);
    if (it != NULL)
        it->box = box;
}

/* A figure just opened: its number in the record, and the whole-page item with its size, text
 * height and name (the file's path, or "rgb" for a frame drawn into memory). */
void ds__pl_rec_figure_open(ds__fig *fig, int width, int height, const char *name) {
    ds__rec_item *it;
    /* The checks' own record takes file figures only (a movie's frames are never printed). */
    int take = recorder != NULL && (recorder != &check_rec || strcmp(name, "rgb") != 0);
    fig->rec_figure = take ? recorder->figures++ : -1;
    fig->check = take && recorder == &check_rec;
    check_open += fig->check;
    if ((it = ds__pl_rec_add(fig, DS__REC_FIGURE, -1)) != NULL) {
        it->box = (ds__box){0.0, 1.0, 0.0, 1.0};
        it->width = width;
        it->height = height;
        it->text_mm = fig->text_mm;
        snprintf(it->text, sizeof it->text, "%s", name);
    }
}

double ds__pl_ndc_x(const ds__fig *fig, double x) {
    return fig->vx0 + (x - fig->wx0) / (fig->wx1 - fig->wx0) * (fig->vx1 - fig->vx0);
}

double ds__pl_ndc_y(const ds__fig *fig, double y) {
    return fig->vy0 + (y - fig->wy0) / (fig->wy1 - fig->wy0) * (fig->vy1 - fig->vy0);
}

/* Vertices (world coordinates of the current panel) of a line or of points, in NDC. */
void ds__pl_rec_vertices(const ds__fig *fig, ds__rec_kind kind, size_t n, const double *x,
                         const double *y) {
    ds__fig_record *r = recorder;
    ds__rec_item *it = ds__pl_rec_add(fig, kind, fig->used - 1);
    if (it == NULL)
        return;
    if (r->nxy + n > r->xy_cap) {
        size_t cap = r->xy_cap ? r->xy_cap : 4096;
        while (cap < r->nxy + n)
            cap *= 2;
        double *p = realloc(r->xy, 2 * cap * sizeof *p);
        if (p == NULL) {
            r->nomem = 1;
            r->nitem--;
            return;
        }
        r->xy = p;
        r->xy_cap = cap;
    }
    it->first = r->nxy;
    it->n = n;
    it->box = (ds__box){HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < n; i++) {
        double u = ds__pl_ndc_x(fig, x[i]), v = ds__pl_ndc_y(fig, y[i]);
        r->xy[2 * (r->nxy + i)] = u;
        r->xy[2 * (r->nxy + i) + 1] = v;
        it->box.x0 = fmin(it->box.x0, u);
        it->box.x1 = fmax(it->box.x1, u);
        it->box.y0 = fmin(it->box.y0, v);
        it->box.y1 = fmax(it->box.y1, v);
    }
    r->nxy += n;
}

/* ---------------------------------------------------------------- text extents */

/* The text's width in character heights and whether it has super/subscripts. PLplot escapes:
 * "##" a '#', "#g?" a Greek letter, "#[0x....]" one glyph, "#u" "#d" script level, "#f?" a font
 * change (no glyph); other bytes count as a glyph per UTF-8 character. */
double ds__pl_text_width(const char *s, int *sup, int *sub) {
    double w = 0.0;
    int level = 0;

    *sup = *sub = 0;
    while (*s) {
        double g = level != 0 ? SCRIPT_SCALE : 1.0;
        if (s[0] == '#' && s[1] != '\0') {
            switch (s[1]) {
            case '#':
                w += g;
                s += 2;
                continue;
            case 'g':
                w += g;
                s += s[2] ? 3 : 2;
                continue;
            case 'u':
                level++;
                if (level > 0)
                    *sup = 1;
                else if (level < 0)
                    *sub = 1;
                s += 2;
                continue;
            case 'd':
                level--;
                if (level < 0)
                    *sub = 1;
                else if (level > 0)
                    *sup = 1;
                s += 2;
                continue;
            case 'f':
                s += s[2] ? 3 : 2;
                continue;
            case '[': {
                const char *e = strchr(s, ']');
                w += g;
                s = e ? e + 1 : s + 2;
                continue;
            }
            default:
                break;
            }
        }
        if (((unsigned char)*s & 0xC0) != 0x80)
            w += g;
        s++;
    }
    return w * GLYPH_W;
}

/* The current character height in mm (PLplot's). */
double ds__pl_char_mm(void) {
    PLFLT def, ht;
    plgchr(&def, &ht);
    return ht;
}

/* Box of horizontal text whose reference point (NDC) is at fraction just of its length. */
ds__box ds__pl_text_box(const ds__fig *fig, double x, double y, double just, const char *text) {
    int sup, sub;
    double h = ds__pl_char_mm(), w = ds__pl_text_width(text, &sup, &sub) * h / fig->pw_mm;
    double up = (TEXT_ASCENT + (sup ? SCRIPT_EXTRA : 0.0)) * h / fig->ph_mm;
    double dn = (TEXT_DESCENT + (sub ? SCRIPT_EXTRA : 0.0)) * h / fig->ph_mm;
    return (ds__box){x - just * w, x + (1.0 - just) * w, y - dn, y + up};
}

/* Writes text horizontally with its reference point at (x, y) in page NDC, outside or inside
 * the current viewport, and records its box. */
void ds__pl_put_text(const ds__fig *fig, int panel, double x, double y, double just,
                     const char *text) {
    double h = ds__pl_char_mm();
    /* plmtex("b") puts the reference point disp character heights below the frame, at fraction
     * pos along it. */
    double disp = (fig->vy0 - y) * fig->ph_mm / h, pos = (x - fig->vx0) / (fig->vx1 - fig->vx0);
    plmtex("b", disp, pos, just, text);
    ds__pl_rec_text(fig, panel, ds__pl_text_box(fig, x, y, just, text), text);
}

/* Writes text vertically (reading upwards) centred on (x, y) in page NDC left of the frame. */
void ds__pl_put_text_vertical(const ds__fig *fig, int panel, double x, double y, const char *text) {
    int sup, sub;
    double h = ds__pl_char_mm(), len = ds__pl_text_width(text, &sup, &sub) * h / fig->ph_mm;
    double disp = (fig->vx0 - x) * fig->pw_mm / h, pos = (y - fig->vy0) / (fig->vy1 - fig->vy0);
    double up = (TEXT_ASCENT + (sup ? SCRIPT_EXTRA : 0.0)) * h / fig->pw_mm;
    double dn = (TEXT_DESCENT + (sub ? SCRIPT_EXTRA : 0.0)) * h / fig->pw_mm;
    plmtex("l", disp, pos, 0.5, text);
    /* Rotated: the glyphs' tops point left. */
    ds__pl_rec_text(fig, panel, (ds__box){x - up, x + dn, y - 0.5 * len, y + 0.5 * len}, text);
}

/* The record's figure of fig gets fig's text height (ds__fig_text_room). */
void ds__pl_rec_text_mm(const ds__fig *fig) {
    for (size_t k = 0; recorder != NULL && fig->rec_figure >= 0 && k < recorder->nitem; k++)
        if (recorder->item[k].kind == DS__REC_FIGURE && recorder->item[k].figure == fig->rec_figure)
            recorder->item[k].text_mm = fig->text_mm;
}

/* ---------------------------------------------------------------- colours */

ds__colour ds__colour_series(size_t i) {
    /* Okabe and Ito's palette for colour-blind readers (without its yellow, too light on white),
     * then further colours readable on white. */
    static const ds__colour fixed[] = {
        {213, 94, 0},   {0, 158, 115}, {0, 114, 178}, {204, 121, 167}, {230, 159, 0},
        {86, 180, 233}, {0, 0, 0},     {140, 80, 20}, {150, 150, 0},   {100, 40, 170},
    };
    const size_t nfixed = sizeof fixed / sizeof fixed[0];
    const double v = 0.8, s = 0.85;
    double h, f, p, q, t;
    int sector;

    if (i < nfixed)
        return fixed[i];
    /* Golden-ratio steps around the hue circle: any number of hues, each new one in one of the
     * widest gaps left by the others (HSV with fixed saturation and value). */
    h = fmod(0.11 + (double)(i - nfixed) * 0.6180339887498949, 1.0) * 6.0;
    sector = (int)h > 5 ? 5 : (int)h;
    f = h - sector;
    p = v * (1.0 - s);
    q = v * (1.0 - s * f);
    t = v * (1.0 - s * (1.0 - f));
    {
        const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
        return (ds__colour){(unsigned char)lround(255.0 * rgb[sector][0]),
                            (unsigned char)lround(255.0 * rgb[sector][1]),
                            (unsigned char)lround(255.0 * rgb[sector][2])};
    }
}

/* ---------------------------------------------------------------- panels and primitives */

/* The common precondition of the drawing calls. */
ds_status ds__pl_check_drawable(const ds__fig *fig) {
    if (fig == NULL)
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used == 0)
        return DS_ERR_STATE;
    return DS_OK;
}

ds_status ds__pl_check_points(size_t n, const double *x, const double *y) {
    if (n == 0 || n > INT32_MAX || x == NULL || y == NULL)
        return DS_ERR_INVALID;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i]))
            return DS_ERR_INVALID;
    return DS_OK;
}

/* Styles 0 (solid), 1 (dashed), 2 (dotted), 3 (dash-dotted): marks and spaces in micrometres on
 * paper, scaled to PLplot's micrometres of this page. */
void ds__pl_set_style(const ds__fig *fig, int style) {
    static const double pattern[4][4] = {
        {0, 0, 0, 0}, {1800, 1000, 0, 0}, {350, 700, 0, 0}, {1800, 700, 350, 700}};
    PLINT mark[2], space[2];
    int n = style == 1 || style == 2 ? 1 : style == 3 ? 2 : 0;
    for (int k = 0; k < n; k++) {
        mark[k] = (PLINT)lround(pattern[style][2 * k] * fig->mm);
        space[k] = (PLINT)lround(pattern[style][2 * k + 1] * fig->mm);
        if (mark[k] < 1)
            mark[k] = 1;
        if (space[k] < 1)
            space[k] = 1;
    }
    plstyl(n, mark, space);
}

/* ---------------------------------------------------------------- grids */

int ds__fig_all_finite(size_t n, const double *v) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Cell edges of grid values v[0..n-1] (ascending): halfway to each neighbour, and half a spacing
 * beyond the ends (a unit cell around a single value). */
void ds__fig_cell_edges(size_t n, const double *v, double *e) {
    for (size_t k = 1; k < n; k++)
        e[k] = 0.5 * (v[k - 1] + v[k]);
    if (n == 1) {
        double h = fabs(v[0]) > 0.0 ? 0.5 * fabs(v[0]) : 0.5;
        e[0] = v[0] - h;
        e[1] = v[0] + h;
        return;
    }
    e[0] = v[0] - 0.5 * (v[1] - v[0]);
    e[n] = v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]);
}
