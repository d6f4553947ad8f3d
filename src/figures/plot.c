/*
 * plot.c - the ds__fig layer over PLplot (see plot.h, plot_impl.h): opening a figure (a file or
 * an RGB buffer) and closing it (the legend drawn, the file renamed), the axes' ticks and the
 * panels' frames, the text's size. The guard and the record: plot_core.c; the primitives:
 * plot_draw.c; the legend: plot_legend.c.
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

/* ---------------------------------------------------------------- open and close */

static int device_available(const char *dev) {
    const char *menu[MAX_DEVICES], *names[MAX_DEVICES];
    const char **pm = menu, **pn = names;
    int nd = MAX_DEVICES;

    plgDevs(&pm, &pn, &nd);
    for (int i = 0; i < nd; i++)
        if (strcmp(names[i], dev) == 0)
            return 1;
    return 0;
}

/* The text's height: TEXT_MM on paper, less where a panel is narrower than min_cols character
 * heights or lower than TEXT_MIN_ROWS (a small panel keeps room for its plot box: smaller text
 * rather than none). */
static void set_text_height(ds__fig *fig, double min_cols) {
    double ht = TEXT_MM * fig->mm;
    ht = fmin(ht, fmin(fig->pw_mm / fig->nx / min_cols, fig->ph_mm / fig->ny / TEXT_MIN_ROWS));
    fig->text_mm = ht / fig->mm;
    plschr(ht, fig->text_scale);
}

static ds_status open_body(ds__fig *fig, const void *args) {
    const char *dev = args;
    PLINT s = -1;

    /* plinit() with an unknown device prompts on stdout and reads stdin. */
    if (!device_available(dev))
        return DS_ERR_EXTERNAL;
    plmkstrm(&s);
    if (s < 0)
        return DS_ERR_EXTERNAL;
    fig->strm = s;
    ds__pl_error_buffers();
    plsdev(dev);
    if (fig->rgb != NULL) {
        plsmem(fig->width, fig->height, fig->rgb);
    } else {
        /* A file name set here also keeps plinit() from asking for one on stdout. */
        plsfnam(fig->tmp);
        plspage(0.0, 0.0, fig->width, fig->height, 0, 0);
    }
    plscmap0n(NCOL0);
    plscol0(IDX_BG, 255, 255, 255);
    plscol0(IDX_AXES, 0, 0, 0);
    /* One PLplot subpage, the whole page: the panels are viewports placed in page NDC here
     * (subpage_of), and PLplot clips text to its subpage, which with PLplot's own even split
     * would cut a lower row's title where the legend band moves the rows up. */
    plssub(1, 1);
    plinit();
    /* The page in PLplot's millimetres. */
    {
        PLFLT sx0, sx1, sy0, sy1;
        pladv(1);
        plgspa(&sx0, &sx1, &sy0, &sy1);
        fig->pw_mm = sx1 - sx0;
        fig->ph_mm = sy1 - sy0;
    }
    if (!(fig->pw_mm > 0.0) || !(fig->ph_mm > 0.0))
        return DS_ERR_EXTERNAL;
    /* Text of one physical size whatever the format: PNG and frames are taken at PNG_DPI, SVG
     * and PDF sizes are points; PLplot's millimetres differ by format, so the height asked for
     * is scaled by PLplot's page over the physical page. */
    {
        double phys_mm = fig->width * 25.4 / (fig->vector ? 72.0 : PNG_DPI);
        fig->lw = fig->vector ? 1.0 : PNG_DPI / 72.0;
        fig->mm = fig->pw_mm / phys_mm;
        set_text_height(fig, TEXT_MIN_COLS);
    }
    return DS_OK;
}

static ds_status close_body(ds__fig *fig, const void *args) {
    (void)args;
    if (fig->nlegend > 0 && fig->failed == DS_OK)
        ds__pl_draw_legend(fig);
    plend1();
    fig->ended = 1;
    return DS_OK;
}

/* The device for path's extension, or NULL. */
static const char *device_for(const char *path);

double ds__fig_width_in(const char *path, int width) {
    const char *dev = path ? device_for(path) : NULL;
    return width / (dev != NULL && strcmp(dev, "pngcairo") != 0 ? 72.0 : PNG_DPI);
}

static const char *device_for(const char *path) {
    static const struct {
        const char *ext, *dev;
    } table[] = {{"png", "pngcairo"}, {"svg", "svgcairo"}, {"pdf", "pdfcairo"}};
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    char ext[4];
    size_t i;

    if (dot == NULL || (slash != NULL && dot < slash) || dot == path || dot[-1] == '/' ||
        strlen(dot + 1) != 3)
        return NULL;
    for (i = 0; i < 3; i++)
        ext[i] = (char)tolower((unsigned char)dot[1 + i]);
    ext[3] = '\0';
    for (i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(ext, table[i].ext) == 0)
            return table[i].dev;
    return NULL;
}

static ds_status fig_new(ds__fig **out, int width, int height, int nx, int ny) {
    ds__fig *fig;

    *out = NULL;
    if (width < FIG_MIN_SIZE || width > DS__FIG_MAX_SIZE || height < FIG_MIN_SIZE ||
        height > DS__FIG_MAX_SIZE || nx < 1 || nx > DS__FIG_MAX_PANELS || ny < 1 ||
        ny > DS__FIG_MAX_PANELS)
        return DS_ERR_INVALID;
    fig = calloc(1, sizeof *fig);
    if (fig == NULL)
        return DS_ERR_NOMEM;
    fig->strm = -1;
    fig->width = width;
    fig->height = height;
    fig->nx = nx;
    fig->ny = ny;
    fig->failed = DS_OK;
    fig->rec_figure = -1;
    fig->text_scale = 1.0;
    *out = fig;
    return DS_OK;
}

ds_status ds__fig_open(ds__fig **out, const char *path, int width, int height, int nx_panels,
                       int ny_panels) {
    ds__fig *fig = NULL;
    const char *dev;
    FILE *fp;
    size_t len;
    ds_status st;

    if (out == NULL)
        return DS_ERR_INVALID;
    *out = NULL;
    if (path == NULL || (dev = device_for(path)) == NULL) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    st = fig_new(&fig, width, height, nx_panels, ny_panels);
    if (st != DS_OK)
        goto cleanup;
    len = strlen(path);
    fig->path = malloc(len + 1);
    fig->tmp = ds__tmp_name(path);
    if (fig->path == NULL || fig->tmp == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    memcpy(fig->path, path, len + 1);
    /* PLplot retries a failing fopen() and then exits; find out here, where failing is cheap. */
    fp = fopen(fig->tmp, "wb");
    if (fp == NULL) {
        st = DS_ERR_IO;
        goto cleanup;
    }
    fig->tmp_made = 1;
    if (fclose(fp) != 0) {
        st = DS_ERR_IO;
        goto cleanup;
    }
    fig->vector = strcmp(dev, "pngcairo") != 0;
    st = ds__pl_guarded(fig, open_body, dev);
    if (st == DS_OK)
        ds__pl_rec_figure_open(fig, width, height, path);
    if (st != DS_OK)
        goto cleanup;
    *out = fig;
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    return st;
}

ds_status ds__fig_open_rgb(ds__fig **out, unsigned char *rgb, int width, int height, int nx_panels,
                           int ny_panels) {
    ds__fig *fig = NULL;
    ds_status st;

    if (out == NULL)
        return DS_ERR_INVALID;
    *out = NULL;
    if (rgb == NULL) {
        st = DS_ERR_INVALID;
        goto cleanup;
    }
    st = fig_new(&fig, width, height, nx_panels, ny_panels);
    if (st != DS_OK)
        goto cleanup;
    /* memcairo draws over whatever the buffer holds (it never paints the background). */
    memset(rgb, 255, (size_t)width * (size_t)height * 3);
    fig->rgb = rgb;
    st = ds__pl_guarded(fig, open_body, "memcairo");
    if (st == DS_OK)
        ds__pl_rec_figure_open(fig, width, height, "rgb");
    if (st != DS_OK)
        goto cleanup;
    *out = fig;
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    return st;
}

/* 1 when the file ends as its format must (PNG's IEND chunk, PDF's %%EOF, SVG's </svg>): cairo's
 * write errors do not reach PLplot, and PLplot neither checks its writes nor its fclose, so a
 * full disk shows only as a file cut short (issue 30). */
static int fig_file_complete(const char *path) {
    static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    unsigned char head[8] = {0}, tail[64] = {0};
    FILE *f = fopen(path, "rb");
    long n = -1;
    int ok = f && fread(head, 1, sizeof head, f) == sizeof head && fseek(f, 0, SEEK_END) == 0 &&
             (n = ftell(f)) >= (long)sizeof head &&
             fseek(f, n >= (long)sizeof tail ? n - (long)sizeof tail : 0, SEEK_SET) == 0;
    size_t got = ok ? fread(tail, 1, sizeof tail, f) : 0;
    if (f)
        fclose(f);
    if (!ok || got < sizeof iend)
        return 0;
    if (head[0] == 0x89 && !memcmp(head + 1, "PNG", 3))
        return !memcmp(tail + got - sizeof iend, iend, sizeof iend);
    const char *end = !memcmp(head, "%PDF", 4) ? "%%EOF" : "</svg>";
    for (size_t i = 0; i + strlen(end) <= got; i++)
        if (!memcmp(tail + i, end, strlen(end)))
            return 1;
    return 0;
}

ds_status ds__fig_close(ds__fig *fig, int keep) {
    ds_status st = DS_OK;

    if (fig == NULL)
        return DS_OK;
    /* A stream whose plend1() itself fails stays allocated inside PLplot; nothing else can be done
     * with it, and its error hooks point at file-level buffers, never at fig. */
    if (fig->strm >= 0 && !fig->ended)
        st = ds__pl_guarded(fig, close_body, NULL);
    if (fig->failed != DS_OK)
        st = fig->failed;
    if (fig->tmp_made) {
        if (st == DS_OK && keep && !fig_file_complete(fig->tmp))
            st = DS_ERR_IO;
        if (keep)
            st = ds__commit(fig->tmp, fig->path, st);
        else
            (void)unlink(fig->tmp);
    }
    ds__pl_rec_figure_close(fig, st, keep);
    free(fig->path);
    free(fig->tmp);
    free(fig->legend_text);
    free(fig);
    return st;
}

/* ---------------------------------------------------------------- axes */

/* Most tick labels on an axis; labels keep at least this gap between them (character heights). */
#define TICK_MAX 9
#define TICK_GAP_X 1.0
#define TICK_GAP_Y 0.6
/* Distances from the frame, in character heights: tick labels, axis labels, title. */
#define TICK_DISP 1.3
#define TICK_DISP_X 1.6
#define XLABEL_DISP 3.3
#define YLABEL_GAP 1.4
#define TITLE_DISP 1.6
#define TICKLABEL_CHARS 8

typedef struct {
    double step;
    int decimals, nsub;
    long k0, k1; /* labels at k step for k0 <= k <= k1 */
} ticks;

static void tick_label(const ticks *t, long k, char *buf, size_t len) {
    double v = (double)k * t->step;
    if (k == 0)
        v = 0.0; /* no "-0" */
    if (fabs(v) >= 1e6 || (v != 0.0 && fabs(t->step) < 1e-4))
        snprintf(buf, len, "%.3g", v);
    else
        snprintf(buf, len, "%.*f", t->decimals, v);
}

/* The step following s in 1, 2, 5, 10, 20, ... */
static double step_after(double s) {
    double e = pow(10.0, floor(log10(s) + 1e-9)), m = s / e;
    return m < 1.5 ? 2.0 * e : m < 3.5 ? 5.0 * e : 10.0 * e;
}

static void ticks_for(double lo, double hi, double step, ticks *t) {
    double e = floor(log10(step) + 1e-9), m = step / pow(10.0, e);
    const double eps = 1e-9 * step;
    t->step = step;
    t->decimals = e < 0 ? (int)(-e) : 0;
    t->nsub = m > 1.5 && m < 3.5 ? 4 : 5;
    t->k0 = (long)ceil((lo - eps) / step);
    t->k1 = (long)floor((hi + eps) / step);
}

/* The finest 1-2-5 ticks of [lo, hi] whose labels, on an axis of length len (NDC) along which a
 * character height is ch (NDC), keep a gap: horizontal labels side by side (along_w) or stacked. */
static void choose_ticks(const ds__fig *fig, double lo, double hi, double len, double ch,
                         int along_w, ticks *t) {
    double step = pow(10.0, floor(log10((hi - lo) / TICK_MAX)));
    char buf[48];
    for (int tries = 0; tries < 40; tries++, step = step_after(step)) {
        ticks_for(lo, hi, step, t);
        if (t->k1 - t->k0 + 1 > TICK_MAX)
            continue;
        double need = 0.0;
        if (along_w) {
            /* The widest label plus the gap must fit the spacing of two labels. */
            for (long k = t->k0; k <= t->k1; k++) {
                int sup, sub;
                tick_label(t, k, buf, sizeof buf);
                need = fmax(need, ds__pl_text_width(buf, &sup, &sub));
            }
            need = (need + TICK_GAP_X) * ch;
        } else {
            need = (TEXT_ASCENT + TEXT_DESCENT + TICK_GAP_Y) * ch;
        }
        if (step / (hi - lo) * len >= need || t->k1 <= t->k0)
            break;
    }
    (void)fig;
}

static double widest_label(const ticks *t) {
    char buf[48];
    double w = 0.0;
    for (long k = t->k0; k <= t->k1; k++) {
        int sup, sub;
        tick_label(t, k, buf, sizeof buf);
        w = fmax(w, ds__pl_text_width(buf, &sup, &sub));
    }
    return w;
}

/* Panel i's share of the page (NDC), above the legend band. */
static ds__box subpage_of(const ds__fig *fig, int i) {
    int col = i % fig->nx, row = i / fig->nx;
    double h = (1.0 - fig->band) / fig->ny;
    ds__box b = {(double)col / fig->nx, (double)(col + 1) / fig->nx, 0.0, 0.0};
    b.y1 = 1.0 - row * h;
    b.y0 = b.y1 - h;
    return b;
}

/* The frame of panel i in page NDC for a window of the given spans (0: unknown, with room for
 * TICKLABEL_CHARS-wide y labels), and the ticks chosen for it. */
static ds__box frame_of(const ds__fig *fig, int i, const double *win, int has_title, int has_ylabel,
                        int equal_aspect, ticks *tx, ticks *ty) {
    const ds__box sp = subpage_of(fig, i);
    const double h = ds__pl_char_mm(), hx = h / fig->pw_mm, hy = h / fig->ph_mm;
    double bottom = (XLABEL_DISP + TEXT_DESCENT + SCRIPT_EXTRA + 0.3) * hy;
    double top = (has_title ? TITLE_DISP + TEXT_ASCENT + SCRIPT_EXTRA + 0.4 : 1.0) * hy;
    double ylw = TICKLABEL_CHARS * GLYPH_W, right = 1.5 * hx;
    ds__box f;

    if (win != NULL) {
        choose_ticks(fig, win[2], win[3], (sp.y1 - sp.y0) - bottom - top, hy, 0, ty);
        ylw = widest_label(ty);
    }
    double left = (TICK_DISP - 0.3 + ylw + (has_ylabel ? YLABEL_GAP + 1.6 : 0.4)) * hx;
    f = (ds__box){sp.x0 + left, sp.x1 - right, sp.y0 + bottom, sp.y1 - top};
    /* Text scaled up by the caller may leave no box: keep the middle of the subpage. */
    if (!(f.x1 - f.x0 > 0.2 * (sp.x1 - sp.x0))) {
        f.x0 = sp.x0 + 0.4 * (sp.x1 - sp.x0);
        f.x1 = sp.x1 - 0.1 * (sp.x1 - sp.x0);
    }
    if (!(f.y1 - f.y0 > 0.2 * (sp.y1 - sp.y0))) {
        f.y0 = sp.y0 + 0.4 * (sp.y1 - sp.y0);
        f.y1 = sp.y1 - 0.1 * (sp.y1 - sp.y0);
    }
    if (win != NULL)
        choose_ticks(fig, win[0], win[1], f.x1 - f.x0, hx, 1, tx);
    if (win != NULL && equal_aspect) {
        /* Same length per unit along x and y, in millimetres. */
        double wmm = (f.x1 - f.x0) * fig->pw_mm, hmm = (f.y1 - f.y0) * fig->ph_mm;
        double want = (win[3] - win[2]) / (win[1] - win[0]);
        if (hmm / wmm > want) {
            double d = 0.5 * ((f.y1 - f.y0) - want * wmm / fig->ph_mm);
            f.y0 += d;
            f.y1 -= d;
        } else {
            double d = 0.5 * ((f.x1 - f.x0) - hmm / want / fig->pw_mm);
            f.x0 += d;
            f.x1 -= d;
        }
        choose_ticks(fig, win[0], win[1], f.x1 - f.x0, hx, 1, tx);
        choose_ticks(fig, win[2], win[3], f.y1 - f.y0, hy, 0, ty);
    }
    return f;
}

/* Sets the viewport of the current subpage (panel i) to the frame f (page NDC). */
static void set_frame(ds__fig *fig, int i, ds__box f) {
    (void)i;
    plvpor(f.x0, f.x1, f.y0, f.y1);
    fig->vx0 = f.x0;
    fig->vx1 = f.x1;
    fig->vy0 = f.y0;
    fig->vy1 = f.y1;
}

struct panel_args {
    double xmin, xmax, ymin, ymax;
    const char *xlabel, *ylabel, *title;
    int equal_aspect;
};

static ds_status panel_body(ds__fig *fig, const void *args) {
    const struct panel_args *a = args;
    const double win[4] = {a->xmin, a->xmax, a->ymin, a->ymax};
    const int i = fig->used;
    const double h = ds__pl_char_mm(), hx = h / fig->pw_mm, hy = h / fig->ph_mm;
    ticks tx, ty;
    char buf[48];

    /* The one subpage selected explicitly rather than plenv()'s "next one": selecting it again
     * (after ds__fig_next_panel_size, for the next panel) must not start a new page. */
    pladv(1);
    plcol0(IDX_AXES);
    pllsty(1);
    plwidth(AXES_WIDTH * fig->lw);
    ds__box f = frame_of(fig, i, win, a->title && a->title[0], a->ylabel && a->ylabel[0],
                         a->equal_aspect, &tx, &ty);
    set_frame(fig, i, f);
    plwind(a->xmin, a->xmax, a->ymin, a->ymax);
    plgvpw(&fig->wx0, &fig->wx1, &fig->wy0, &fig->wy1);
    /* Ticks from PLplot, their numbers from here: the same steps, and every box known. */
    plbox("bcst", tx.step, tx.nsub, "bcst", ty.step, ty.nsub);
    ds__rec_item *fr = ds__pl_rec_add(fig, DS__REC_FRAME, i);
    if (fr != NULL) {
        fr->box = f;
        fr->win = (ds__box){a->xmin, a->xmax, a->ymin, a->ymax};
        fr->equal_aspect = a->equal_aspect;
    }
    for (long k = tx.k0; k <= tx.k1; k++) {
        tick_label(&tx, k, buf, sizeof buf);
        ds__pl_put_text(fig, i, ds__pl_ndc_x(fig, (double)k * tx.step), f.y0 - TICK_DISP_X * hy,
                        0.5, buf);
    }
    double ylw = widest_label(&ty) * hx;
    for (long k = ty.k0; k <= ty.k1; k++) {
        tick_label(&ty, k, buf, sizeof buf);
        ds__pl_put_text(fig, i, f.x0 - (TICK_DISP - 0.3) * hx,
                        ds__pl_ndc_y(fig, (double)k * ty.step), 1.0, buf);
    }
    if (a->xlabel && a->xlabel[0]) {
        /* A label wider than its frame is set smaller (down to 0.7) to fit it, and what is still
         * too wide starts at the frame's left edge (clear of the vertical label beside it), moved
         * back left only as far as the subpage's right edge needs. */
        ds__box sp = subpage_of(fig, i);
        int sup, sub;
        double w = ds__pl_text_width(a->xlabel, &sup, &sub) * hx, room = f.x1 - f.x0;
        double shrink = w > room ? fmax(0.7, room / w) : 1.0;
        double cx = 0.5 * (f.x0 + f.x1), half = 0.5 * shrink * w;
        cx = fmin(fmax(cx, f.x0 + half), sp.x1 - hx - half);
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        ds__pl_put_text(fig, i, cx, f.y0 - XLABEL_DISP * hy, 0.5, a->xlabel);
        if (shrink < 1.0)
            plschr(0.0, fig->text_scale);
    }
    if (a->ylabel && a->ylabel[0]) {
        /* A label longer than its subpage is high (below the title's row, if any) is set
         * smaller (down to 0.5) to fit it, and moved along the frame to stay inside the subpage
         * and below the title. */
        ds__box sp = subpage_of(fig, i);
        int sup, sub;
        double top = a->title && a->title[0] ? fmin(f.y1, sp.y1 - hy) : sp.y1 - hy;
        double len = ds__pl_text_width(a->ylabel, &sup, &sub) * hy, room = top - (sp.y0 + hy);
        double shrink = len > room ? fmax(0.5, room / len) : 1.0;
        double cy = 0.5 * (f.y0 + f.y1), half = 0.5 * shrink * len;
        cy = fmax(sp.y0 + hy + half, fmin(cy, top - half));
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        /* A subscript reaches towards the tick numbers: the label keeps its gap from them. */
        double gap = YLABEL_GAP + (sub ? SCRIPT_EXTRA : 0.0);
        ds__pl_put_text_vertical(fig, i, f.x0 - (TICK_DISP - 0.3) * hx - ylw - gap * hx, cy,
                                 a->ylabel);
        if (shrink < 1.0)
            plschr(0.0, fig->text_scale);
    }
    if (a->title && a->title[0]) {
        /* A title wider than its subpage is set smaller (down to 0.7) to fit it. */
        ds__box sp = subpage_of(fig, i);
        int sup, sub;
        double w = ds__pl_text_width(a->title, &sup, &sub) * hx, room = (sp.x1 - sp.x0) - 2.0 * hx;
        double shrink = w > room ? fmax(0.7, room / w) : 1.0;
        double cx = 0.5 * (f.x0 + f.x1), half = 0.5 * shrink * w;
        cx = fmax(sp.x0 + hx + half, fmin(cx, sp.x1 - hx - half));
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        ds__pl_put_text(fig, i, cx, f.y1 + TITLE_DISP * hy, 0.5, a->title);
        if (shrink < 1.0)
            plschr(0.0, fig->text_scale);
    }
    fig->kx = (f.x1 - f.x0) * fig->width / (fig->wx1 - fig->wx0);
    fig->ky = (f.y1 - f.y0) * fig->height / (fig->wy1 - fig->wy0);
    return DS_OK;
}

ds_status ds__fig_panel(ds__fig *fig, double xmin, double xmax, double ymin, double ymax,
                        const char *xlabel, const char *ylabel, const char *title,
                        int equal_aspect) {
    struct panel_args a = {xmin, xmax, ymin, ymax, xlabel, ylabel, title, equal_aspect};
    ds_status st;

    if (fig == NULL || !isfinite(xmin) || !isfinite(xmax) || !isfinite(ymin) || !isfinite(ymax) ||
        !(xmin < xmax) || !(ymin < ymax) || !isfinite(xmax - xmin) || !isfinite(ymax - ymin))
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used >= fig->nx * fig->ny)
        return DS_ERR_STATE;
    st = ds__pl_guarded(fig, panel_body, &a);
    if (st == DS_OK)
        fig->used++;
    return st;
}

static ds_status text_scale_body(ds__fig *fig, const void *args) {
    fig->text_scale = *(const double *)args;
    plschr(0.0, fig->text_scale);
    return DS_OK;
}

ds_status ds__fig_text_scale(ds__fig *fig, double factor) {
    if (fig == NULL || !isfinite(factor) || !(factor > 0.0))
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK)
        return DS_ERR_STATE;
    return ds__pl_guarded(fig, text_scale_body, &factor);
}

static ds_status text_room_body(ds__fig *fig, const void *args) {
    set_text_height(fig, *(const double *)args);
    ds__pl_rec_text_mm(fig);
    return DS_OK;
}

ds_status ds__fig_text_room(ds__fig *fig, double min_cols) {
    if (fig == NULL || !isfinite(min_cols) || !(min_cols >= 8.0))
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used > 0)
        return DS_ERR_STATE;
    return ds__pl_guarded(fig, text_room_body, &min_cols);
}

struct size_args {
    double *box_w, *box_h, *line_h;
};

static ds_status size_body(ds__fig *fig, const void *args) {
    const struct size_args *a = args;
    ticks tx, ty;

    pladv(1);
    /* Room for a title, a y label and tick labels of TICKLABEL_CHARS characters. */
    ds__box f = frame_of(fig, fig->used, NULL, 1, 1, 0, &tx, &ty);
    *a->box_w = (f.x1 - f.x0) * fig->width;
    *a->box_h = (f.y1 - f.y0) * fig->height;
    /* A line of text in pixels: PLplot's millimetres per page height. */
    *a->line_h = ds__pl_char_mm() / fig->ph_mm * fig->height;
    return DS_OK;
}

ds_status ds__fig_next_panel_size(ds__fig *fig, double *box_w, double *box_h, double *line_h) {
    struct size_args a = {box_w, box_h, line_h};

    if (fig == NULL || box_w == NULL || box_h == NULL || line_h == NULL)
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used >= fig->nx * fig->ny)
        return DS_ERR_STATE;
    return ds__pl_guarded(fig, size_body, &a);
}
