/*
 * plot_legend.c - the legend of a ds__fig figure (ds__fig_legend): its entries kept until the
 * figure is closed, then laid out in rows in a band below the panels and drawn with their keys.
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

/* ---------------------------------------------------------------- legend */

/* In character heights: key length, gap from key to label, gap between entries, row height,
 * padding of the band. */
#define KEY_LEN 2.6
#define KEY_GAP 0.6
#define ENTRY_GAP 1.8
#define LEGEND_ROW 1.9
#define LEGEND_PAD 0.5

/* Labels up to this long may break onto a second line (longer ones keep one line). */
#define LABEL_WRAP_MAX 256

/* Width of the text s[0..len) in NDC at character height ch_mm. */
static double text_ndc(const ds__fig *fig, const char *s, size_t len, double ch_mm) {
    char buf[LABEL_WRAP_MAX];
    int sup, sub;
    snprintf(buf, sizeof buf, "%.*s", (int)len, s);
    return ds__pl_text_width(buf, &sup, &sub) * ch_mm / fig->pw_mm;
}

/* Where entry k's label breaks onto a second line so that the entry fits avail (NDC): the
 * length of its first line, at a space, the rest (after the space) below; 0 for one line (it
 * fits, or no break makes it fit). The key and its gap stay before the first line only. */
static size_t label_break(const ds__fig *fig, size_t k, double ch_mm, double avail) {
    const char *l = fig->legend[k].label;
    size_t n = strlen(l);
    double key = (KEY_LEN + KEY_GAP) * ch_mm / fig->pw_mm;
    if (n >= LABEL_WRAP_MAX || key + text_ndc(fig, l, n, ch_mm) <= avail)
        return 0;
    for (size_t q = n; q-- > 1;) /* the longest first line that fits, if the rest fits too */
        if (l[q] == ' ' && key + text_ndc(fig, l, q, ch_mm) <= avail)
            return key + text_ndc(fig, l + q + 1, n - q - 1, ch_mm) <= avail ? q : 0;
    return 0;
}

/* Width of entry k in NDC, broken at brk (label_break). */
static double entry_width(const ds__fig *fig, size_t k, double ch_mm, size_t brk) {
    const char *l = fig->legend[k].label;
    size_t n = strlen(l);
    double t =
        brk ? fmax(text_ndc(fig, l, brk, ch_mm), text_ndc(fig, l + brk + 1, n - brk - 1, ch_mm))
            : text_ndc(fig, l, n, ch_mm);
    return (KEY_LEN + KEY_GAP) * ch_mm / fig->pw_mm + t;
}

/* Assigns entries to rows: row_start[r] is the first entry of row r, brk[k] entry k's break
 * (label_break; an entry broken in two has a row of its own, of two lines); returns the number
 * of rows. The rows' lines in all, in *lines. */
static size_t legend_rows(const ds__fig *fig, double ch_mm, size_t *row_start, size_t *brk,
                          size_t *lines) {
    const double avail = 1.0 - 2.0 * ENTRY_GAP * ch_mm / fig->pw_mm;
    const double gap = ENTRY_GAP * ch_mm / fig->pw_mm;
    size_t rows = 0;
    double used = 0.0;
    int prev_broken = 0;
    *lines = 0;
    for (size_t k = 0; k < fig->nlegend; k++) {
        brk[k] = label_break(fig, k, ch_mm, avail);
        double w = entry_width(fig, k, ch_mm, brk[k]);
        if (k == 0 || brk[k] || prev_broken || used + gap + w > avail) {
            row_start[rows++] = k;
            *lines += brk[k] ? 2 : 1;
            used = w;
        } else {
            used += gap + w;
        }
        prev_broken = brk[k] != 0;
    }
    row_start[rows] = fig->nlegend;
    return rows;
}

ds_status ds__fig_legend(ds__fig *fig, size_t n, const ds__legend_entry *entries) {
    size_t total = 0, row_start[DS__LEGEND_MAX + 1];
    if (fig == NULL || n == 0 || n > DS__LEGEND_MAX || entries == NULL)
        return DS_ERR_INVALID;
    for (size_t k = 0; k < n; k++) {
        if (entries[k].label == NULL || entries[k].kind < DS__KEY_LINE ||
            entries[k].kind > DS__KEY_SWATCH)
            return DS_ERR_INVALID;
        total += strlen(entries[k].label) + 1;
    }
    if (fig->failed != DS_OK || fig->used > 0 || fig->nlegend > 0)
        return DS_ERR_STATE;
    fig->legend_text = malloc(total);
    if (fig->legend_text == NULL)
        return DS_ERR_NOMEM;
    char *p = fig->legend_text;
    for (size_t k = 0; k < n; k++) {
        size_t len = strlen(entries[k].label) + 1;
        memcpy(p, entries[k].label, len);
        fig->legend[k] = entries[k];
        fig->legend[k].label = p;
        p += len;
    }
    fig->nlegend = n;
    /* The character height does not change between here and the panels unless the caller sets
     * a text scale first; ds__fig_text_scale keeps the band in step. */
    {
        PLINT prev = 0;
        PLFLT def, ht;
        plgstrm(&prev);
        plsstrm(fig->strm);
        plgchr(&def, &ht);
        plsstrm(prev);
        size_t brk[DS__LEGEND_MAX], lines;
        (void)legend_rows(fig, ht, row_start, brk, &lines);
        fig->band = (2.0 * LEGEND_PAD + LEGEND_ROW * (double)lines) * ht / fig->ph_mm;
        if (fig->band > 0.6)
            fig->band = 0.6;
    }
    return DS_OK;
}

/* Draws (and records) a label at (tx, y), broken after brk characters (0: one line) onto a
 * second line dy below; the box of both lines. */
static ds__box legend_label(const ds__fig *fig, const char *label, size_t brk, double tx, double y,
                            double dy) {
    char buf[LABEL_WRAP_MAX];
    const char *line[2] = {label, NULL};
    if (brk) {
        snprintf(buf, sizeof buf, "%.*s", (int)brk, label);
        line[0] = buf;
        line[1] = label + brk + 1;
    }
    ds__box all = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (int q = 0; q < 2 && line[q]; q++) {
        plptex(tx, y - q * dy, 1.0, 0.0, 0.0, line[q]);
        ds__box tb = ds__pl_text_box(fig, tx, y - q * dy, 0.0, line[q]);
        ds__pl_rec_text(fig, -1, tb, line[q]);
        all.x0 = fmin(all.x0, tb.x0);
        all.x1 = fmax(all.x1, tb.x1);
        all.y0 = fmin(all.y0, tb.y0);
        all.y1 = fmax(all.y1, tb.y1);
    }
    return all;
}

/* Draws the legend into the band at the bottom of the page (from close_body). */
void ds__pl_draw_legend(ds__fig *fig) {
    const double ch = ds__pl_char_mm(), hx = ch / fig->pw_mm, hy = ch / fig->ph_mm;
    size_t row_start[DS__LEGEND_MAX + 1], brk[DS__LEGEND_MAX], lines;
    size_t rows = legend_rows(fig, ch, row_start, brk, &lines), line = 0;
    const double gap = ENTRY_GAP * hx;
    ds__box all = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};

    if (fig->used == 0)
        pladv(1);
    /* The whole page as viewport and window: world coordinates are page NDC here. */
    {
        plvpor(0.0, 1.0, 0.0, 1.0);
        plwind(0.0, 1.0, 0.0, 1.0);
        fig->vx0 = fig->wx0 = 0.0;
        fig->vx1 = fig->wx1 = 1.0;
        fig->vy0 = fig->wy0 = 0.0;
        fig->vy1 = fig->wy1 = 1.0;
    }
    for (size_t r = 0; r < rows; r++) {
        double w = 0.0;
        for (size_t k = row_start[r]; k < row_start[r + 1]; k++)
            w += entry_width(fig, k, ch, brk[k]) + (k > row_start[r] ? gap : 0.0);
        double x = 0.5 * (1.0 - w);
        double y = fig->band - (LEGEND_PAD + LEGEND_ROW * (0.5 + (double)line)) * hy;
        line += brk[row_start[r]] ? 2 : 1;
        for (size_t k = row_start[r]; k < row_start[r + 1]; k++) {
            const ds__legend_entry *e = &fig->legend[k];
            double kx0 = x, kx1 = x + KEY_LEN * hx, cx = 0.5 * (kx0 + kx1);
            ds__pl_set_colour(e->c);
            plwidth(LINE_WIDTH * fig->lw);
            if (e->kind <= DS__KEY_DASHDOT) {
                PLFLT lx[2] = {kx0, kx1}, ly[2] = {y, y};
                ds__pl_set_style(fig, (int)e->kind);
                plline(2, lx, ly);
                plstyl(0, NULL, NULL);
            } else if (e->kind == DS__KEY_DISC) {
                PLFLT px[DISC_SEGMENTS], py[DISC_SEGMENTS];
                double rx = 0.4 * hx, ry = 0.4 * hy;
                for (int q = 0; q < DISC_SEGMENTS; q++) {
                    px[q] = cx + rx * cos(2.0 * 3.14159265358979323846 * q / DISC_SEGMENTS);
                    py[q] = y + ry * sin(2.0 * 3.14159265358979323846 * q / DISC_SEGMENTS);
                }
                plfill(DISC_SEGMENTS, px, py);
            } else {
                double sx = 0.5 * hx, sy = 0.5 * hy;
                PLFLT bx[5] = {cx - sx, cx + sx, cx + sx, cx - sx, cx - sx};
                PLFLT by[5] = {y - sy, y - sy, y + sy, y + sy, y - sy};
                plfill(4, bx, by);
                plscol0(IDX_DRAW, 110, 110, 110);
                plcol0(IDX_DRAW);
                plwidth(AXES_WIDTH * fig->lw);
                plline(5, bx, by);
            }
            plcol0(IDX_AXES);
            double tx = kx1 + KEY_GAP * hx;
            ds__box tb = legend_label(fig, e->label, brk[k], tx, y, LEGEND_ROW * hy);
            ds__rec_item *key = ds__pl_rec_add(fig, DS__REC_KEY, -1);
            if (key != NULL) {
                key->box = (ds__box){kx0, kx1, y - 0.5 * hy, y + 0.5 * hy};
                key->key = e->kind;
                key->colour = e->c;
                snprintf(key->text, sizeof key->text, "%s", e->label);
            }
            all.x0 = fmin(all.x0, kx0);
            all.x1 = fmax(all.x1, tb.x1);
            all.y0 = fmin(all.y0, tb.y0);
            all.y1 = fmax(all.y1, tb.y1);
            x += entry_width(fig, k, ch, brk[k]) + gap;
        }
    }
    ds__pl_rec_box(fig, DS__REC_LEGEND, -1, all);
}
