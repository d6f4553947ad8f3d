/*
 * plot.c - figures: the ds__fig layer over PLplot (see plot.h) and ds_plot_snapshots on top of it.
 *
 * PLplot's error model shapes this file. plexit() calls the handler given to plsexit(), then
 * prints and calls exit() whatever the handler returned; the only way to keep the process alive
 * is a handler that does not return. So every PLplot call runs inside guarded(), which arms a
 * jmp_buf that the handler jumps to. plabort() (non-fatal errors) prints to stderr unless the
 * stream has an error buffer from plsError(), so every stream we make gets one. Both hooks point at
 * file-level state: PLplot itself is process-global and not thread-safe, so nothing is lost by
 * that.
 */
#include "plot.h"
#include "atomic.h"

#include <plplot.h>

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

/* cmap0 slots: 0 is PLplot's background, 1 the colour PLplot draws boxes and labels in, and
 * DRAW is rewritten before every coloured primitive. */
enum { IDX_BG = 0, IDX_AXES = 1, IDX_DRAW = 15, NCOL0 = 16 };

/* Smaller pages leave PLplot no room for ticks and labels. */
#define FIG_MIN_SIZE 32
/* Polygon corners of a disc: round at the symbol sizes used, cheap for thousands of agents. */
#define DISC_SEGMENTS 16
/* Entries plgDevs may return; Debian's build has about 30. */
#define MAX_DEVICES 256
/* Resolution of PNG files and frames (pixels per inch), and the height of text on paper. */
#define PNG_DPI 300.0
#define TEXT_MM DS__FIG_TEXT_MM
/* Text is smaller where a panel is narrower than this many character heights (unless
 * ds__fig_text_room says otherwise), or lower. */
#define TEXT_MIN_COLS 22.0
#define TEXT_MIN_ROWS 16.0
/* Line widths in points (1/72 in) on paper, in every format. */
#define LINE_WIDTH 0.9
#define ARROW_WIDTH 0.6
#define AXES_WIDTH 0.5
/* Arrow head: length as a fraction of the drawn arrow, capped at a fraction of the figure size so
 * that long arrows keep a small head; half-angle of the head. */
#define ARROW_HEAD_FRACTION 0.3
#define ARROW_HEAD_MAX 0.015
#define ARROW_HEAD_ANGLE 0.45

struct ds__fig {
    PLINT strm; /* PLplot stream; -1 until made */
    int ended;  /* stream released by plend1 */
    int width, height;
    int nx, ny;       /* panels */
    int used;         /* panels started */
    ds_status failed; /* first PLplot failure (DS_ERR_EXTERNAL), DS_OK if none */
    char *path;       /* final name; NULL for RGB figures */
    char *tmp;        /* path + ".tmp" */
    int tmp_made;     /* tmp was created by us and may be removed */
    int vector;       /* SVG or PDF: width and height are points */
    double lw;        /* device line width units per point: 1 (vector), PNG_DPI / 72 (PNG) */
    double mm;        /* PLplot's millimetres per millimetre on paper */
    double text_mm;   /* the text's character height on paper, mm */
    unsigned char *rgb;
    /* Current panel: its window and pixels per world unit, for shapes that must look the same
     * whatever the panel's aspect (discs, arrow heads). */
    double wx0, wx1, wy0, wy1;
    double kx, ky;
    /* Page size in PLplot's millimetres, the frame of the current panel in page NDC, and the
     * fraction of the page's height below the panels kept for the legend. */
    double pw_mm, ph_mm;
    double vx0, vx1, vy0, vy1;
    double band;
    double text_scale; /* of ds__fig_text_scale, 1 by default */
    size_t nlegend;    /* entries of the legend, drawn by ds__fig_close */
    ds__legend_entry legend[DS__LEGEND_MAX];
    char *legend_text; /* the labels' copies, one block */
    int rec_figure;    /* index in the record, -1 when not recording */
};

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

typedef ds_status (*pl_body)(ds__fig *fig, const void *args);

/* Runs body with fig's stream current and PLplot's fatal and non-fatal errors caught; restores the
 * caller's stream. A caught error spoils the figure (fig->failed). */
static ds_status guarded(ds__fig *fig, pl_body body, const void *args) {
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

static void set_colour(ds__colour c) {
    plscol0(IDX_DRAW, c.r, c.g, c.b);
    plcol0(IDX_DRAW);
}

/* ---------------------------------------------------------------- layout record */

static ds__fig_record *recorder;

void ds__fig_record_set(ds__fig_record *rec) {
    recorder = rec;
}

void ds__fig_record_free(ds__fig_record *rec) {
    if (rec == NULL)
        return;
    free(rec->item);
    free(rec->xy);
    memset(rec, 0, sizeof *rec);
}

static ds__rec_item *rec_add(const ds__fig *fig, ds__rec_kind kind, int panel) {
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

static void rec_text(const ds__fig *fig, int panel, ds__box box, const char *text) {
    ds__rec_item *it = rec_add(fig, DS__REC_TEXT, panel);
    if (it == NULL)
        return;
    it->box = box;
    snprintf(it->text, sizeof it->text, "%s", text);
}

static void rec_box(const ds__fig *fig, ds__rec_kind kind, int panel, ds__box box) {
    ds__rec_item *it = rec_add(fig, kind, panel);
    if (it != NULL)
        it->box = box;
}

/* A figure just opened: its number in the record, and the whole-page item with its size, text
 * height and name (the file's path, or "rgb" for a frame drawn into memory). */
static void rec_figure(ds__fig *fig, int width, int height, const char *name) {
    ds__rec_item *it;
    fig->rec_figure = recorder ? recorder->figures++ : -1;
    if ((it = rec_add(fig, DS__REC_FIGURE, -1)) != NULL) {
        it->box = (ds__box){0.0, 1.0, 0.0, 1.0};
        it->width = width;
        it->height = height;
        it->text_mm = fig->text_mm;
        snprintf(it->text, sizeof it->text, "%s", name);
    }
}

static double ndc_x(const ds__fig *fig, double x) {
    return fig->vx0 + (x - fig->wx0) / (fig->wx1 - fig->wx0) * (fig->vx1 - fig->vx0);
}

static double ndc_y(const ds__fig *fig, double y) {
    return fig->vy0 + (y - fig->wy0) / (fig->wy1 - fig->wy0) * (fig->vy1 - fig->vy0);
}

/* Vertices (world coordinates of the current panel) of a line or of points, in NDC. */
static void rec_vertices(const ds__fig *fig, ds__rec_kind kind, size_t n, const double *x,
                         const double *y) {
    ds__fig_record *r = recorder;
    ds__rec_item *it = rec_add(fig, kind, fig->used - 1);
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
        double u = ndc_x(fig, x[i]), v = ndc_y(fig, y[i]);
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

/* Estimated width of a glyph and height of a line, in character heights (PLplot's plgchr
 * height), for the cairo drivers' sans-serif font; superscripts and subscripts are smaller and
 * raise the box. Measured once on rendered PNGs (tests/test_figures_layout.c checks the estimate
 * against the pixels of a rendered string). */
#define GLYPH_W 0.72
#define TEXT_ASCENT 0.62
#define TEXT_DESCENT 0.7
#define SCRIPT_EXTRA 0.45
#define SCRIPT_SCALE 0.75

/* The text's width in character heights and whether it has super/subscripts. PLplot escapes:
 * "##" a '#', "#g?" a Greek letter, "#[0x....]" one glyph, "#u" "#d" script level, "#f?" a font
 * change (no glyph); other bytes count as a glyph per UTF-8 character. */
static double text_width(const char *s, int *sup, int *sub) {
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
static double char_mm(void) {
    PLFLT def, ht;
    plgchr(&def, &ht);
    return ht;
}

/* Box of horizontal text whose reference point (NDC) is at fraction just of its length. */
static ds__box text_box(const ds__fig *fig, double x, double y, double just, const char *text) {
    int sup, sub;
    double h = char_mm(), w = text_width(text, &sup, &sub) * h / fig->pw_mm;
    double up = (TEXT_ASCENT + (sup ? SCRIPT_EXTRA : 0.0)) * h / fig->ph_mm;
    double dn = (TEXT_DESCENT + (sub ? SCRIPT_EXTRA : 0.0)) * h / fig->ph_mm;
    return (ds__box){x - just * w, x + (1.0 - just) * w, y - dn, y + up};
}

/* Writes text horizontally with its reference point at (x, y) in page NDC, outside or inside
 * the current viewport, and records its box. */
static void put_text(const ds__fig *fig, int panel, double x, double y, double just,
                     const char *text) {
    double h = char_mm();
    /* plmtex("b") puts the reference point disp character heights below the frame, at fraction
     * pos along it. */
    double disp = (fig->vy0 - y) * fig->ph_mm / h, pos = (x - fig->vx0) / (fig->vx1 - fig->vx0);
    plmtex("b", disp, pos, just, text);
    rec_text(fig, panel, text_box(fig, x, y, just, text), text);
}

/* Writes text vertically (reading upwards) centred on (x, y) in page NDC left of the frame. */
static void put_text_vertical(const ds__fig *fig, int panel, double x, double y, const char *text) {
    int sup, sub;
    double h = char_mm(), len = text_width(text, &sup, &sub) * h / fig->ph_mm;
    double disp = (fig->vx0 - x) * fig->pw_mm / h, pos = (y - fig->vy0) / (fig->vy1 - fig->vy0);
    double up = (TEXT_ASCENT + (sup ? SCRIPT_EXTRA : 0.0)) * h / fig->pw_mm;
    double dn = (TEXT_DESCENT + (sub ? SCRIPT_EXTRA : 0.0)) * h / fig->pw_mm;
    plmtex("l", disp, pos, 0.5, text);
    /* Rotated: the glyphs' tops point left. */
    rec_text(fig, panel, (ds__box){x - up, x + dn, y - 0.5 * len, y + 0.5 * len}, text);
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
    plsError(&pl_errcode, pl_errmsg);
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

static void draw_legend(ds__fig *fig);

static ds_status close_body(ds__fig *fig, const void *args) {
    (void)args;
    if (fig->nlegend > 0 && fig->failed == DS_OK)
        draw_legend(fig);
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
    st = guarded(fig, open_body, dev);
    if (st == DS_OK)
        rec_figure(fig, width, height, path);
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
    st = guarded(fig, open_body, "memcairo");
    if (st == DS_OK)
        rec_figure(fig, width, height, "rgb");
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
        st = guarded(fig, close_body, NULL);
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
                need = fmax(need, text_width(buf, &sup, &sub));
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
        w = fmax(w, text_width(buf, &sup, &sub));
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
    const double h = char_mm(), hx = h / fig->pw_mm, hy = h / fig->ph_mm;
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

/* ---------------------------------------------------------------- panels and primitives */

/* The common precondition of the drawing calls. */
static ds_status check_drawable(const ds__fig *fig) {
    if (fig == NULL)
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used == 0)
        return DS_ERR_STATE;
    return DS_OK;
}

static ds_status check_points(size_t n, const double *x, const double *y) {
    if (n == 0 || n > INT32_MAX || x == NULL || y == NULL)
        return DS_ERR_INVALID;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i]))
            return DS_ERR_INVALID;
    return DS_OK;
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
    const double h = char_mm(), hx = h / fig->pw_mm, hy = h / fig->ph_mm;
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
    rec_box(fig, DS__REC_FRAME, i, f);
    for (long k = tx.k0; k <= tx.k1; k++) {
        tick_label(&tx, k, buf, sizeof buf);
        put_text(fig, i, ndc_x(fig, (double)k * tx.step), f.y0 - TICK_DISP_X * hy, 0.5, buf);
    }
    double ylw = widest_label(&ty) * hx;
    for (long k = ty.k0; k <= ty.k1; k++) {
        tick_label(&ty, k, buf, sizeof buf);
        put_text(fig, i, f.x0 - (TICK_DISP - 0.3) * hx, ndc_y(fig, (double)k * ty.step), 1.0, buf);
    }
    if (a->xlabel && a->xlabel[0]) {
        /* A label wider than its frame is set smaller (down to 0.7) to fit it, and what is still
         * too wide starts at the frame's left edge (clear of the vertical label beside it), moved
         * back left only as far as the subpage's right edge needs. */
        ds__box sp = subpage_of(fig, i);
        int sup, sub;
        double w = text_width(a->xlabel, &sup, &sub) * hx, room = f.x1 - f.x0;
        double shrink = w > room ? fmax(0.7, room / w) : 1.0;
        double cx = 0.5 * (f.x0 + f.x1), half = 0.5 * shrink * w;
        cx = fmin(fmax(cx, f.x0 + half), sp.x1 - hx - half);
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        put_text(fig, i, cx, f.y0 - XLABEL_DISP * hy, 0.5, a->xlabel);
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
        double len = text_width(a->ylabel, &sup, &sub) * hy, room = top - (sp.y0 + hy);
        double shrink = len > room ? fmax(0.5, room / len) : 1.0;
        double cy = 0.5 * (f.y0 + f.y1), half = 0.5 * shrink * len;
        cy = fmax(sp.y0 + hy + half, fmin(cy, top - half));
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        put_text_vertical(fig, i, f.x0 - (TICK_DISP - 0.3) * hx - ylw - YLABEL_GAP * hx, cy,
                          a->ylabel);
        if (shrink < 1.0)
            plschr(0.0, fig->text_scale);
    }
    if (a->title && a->title[0]) {
        /* A title wider than its subpage is set smaller (down to 0.7) to fit it. */
        ds__box sp = subpage_of(fig, i);
        int sup, sub;
        double w = text_width(a->title, &sup, &sub) * hx, room = (sp.x1 - sp.x0) - 2.0 * hx;
        double shrink = w > room ? fmax(0.7, room / w) : 1.0;
        double cx = 0.5 * (f.x0 + f.x1), half = 0.5 * shrink * w;
        cx = fmax(sp.x0 + hx + half, fmin(cx, sp.x1 - hx - half));
        if (shrink < 1.0)
            plschr(0.0, shrink * fig->text_scale);
        put_text(fig, i, cx, f.y1 + TITLE_DISP * hy, 0.5, a->title);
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
    st = guarded(fig, panel_body, &a);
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
    return guarded(fig, text_scale_body, &factor);
}

static ds_status text_room_body(ds__fig *fig, const void *args) {
    set_text_height(fig, *(const double *)args);
    for (size_t k = 0; recorder != NULL && fig->rec_figure >= 0 && k < recorder->nitem; k++)
        if (recorder->item[k].kind == DS__REC_FIGURE && recorder->item[k].figure == fig->rec_figure)
            recorder->item[k].text_mm = fig->text_mm;
    return DS_OK;
}

ds_status ds__fig_text_room(ds__fig *fig, double min_cols) {
    if (fig == NULL || !isfinite(min_cols) || !(min_cols >= 8.0))
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used > 0)
        return DS_ERR_STATE;
    return guarded(fig, text_room_body, &min_cols);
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
    *a->line_h = char_mm() / fig->ph_mm * fig->height;
    return DS_OK;
}

ds_status ds__fig_next_panel_size(ds__fig *fig, double *box_w, double *box_h, double *line_h) {
    struct size_args a = {box_w, box_h, line_h};

    if (fig == NULL || box_w == NULL || box_h == NULL || line_h == NULL)
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK || fig->used >= fig->nx * fig->ny)
        return DS_ERR_STATE;
    return guarded(fig, size_body, &a);
}

struct series_args {
    size_t n;
    const double *x, *y, *u, *v;
    double size;
    ds__colour c;
    int style;
};

/* Styles 0 (solid), 1 (dashed), 2 (dotted), 3 (dash-dotted): marks and spaces in micrometres on
 * paper, scaled to PLplot's micrometres of this page. */
static void set_style(const ds__fig *fig, int style) {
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

static ds_status line_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    set_colour(a->c);
    plwidth(LINE_WIDTH * fig->lw);
    set_style(fig, a->style);
    plline((PLINT)a->n, a->x, a->y);
    plstyl(0, NULL, NULL);
    rec_vertices(fig, DS__REC_LINE, a->n, a->x, a->y);
    return DS_OK;
}

ds_status ds__fig_line(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                       int style) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, style};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, y);
    if (st == DS_OK)
        st = guarded(fig, line_body, &a);
    return st;
}

/* The parts of the polyline inside the current window, each drawn as its own line: segments are
 * cut where they leave and enter the window (Liang-Barsky). */
static ds_status clipped_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;
    PLFLT *bx = malloc(2 * (a->n + 1) * sizeof *bx);
    if (bx == NULL)
        return DS_ERR_NOMEM;
    PLFLT *by = bx + a->n + 1;
    size_t m = 0;
    struct series_args part = *a;
    ds_status st = DS_OK;
    for (size_t i = 0; i + 1 < a->n && st == DS_OK; i++) {
        double px = a->x[i], py = a->y[i], dx = a->x[i + 1] - px, dy = a->y[i + 1] - py;
        double t0 = 0.0, t1 = 1.0;
        const double p[4] = {-dx, dx, -dy, dy};
        const double q[4] = {px - fig->wx0, fig->wx1 - px, py - fig->wy0, fig->wy1 - py};
        int in = 1;
        for (int k = 0; k < 4 && in; k++) {
            if (p[k] == 0.0) {
                in = q[k] >= 0.0;
            } else {
                double t = q[k] / p[k];
                if (p[k] < 0.0)
                    t0 = fmax(t0, t);
                else
                    t1 = fmin(t1, t);
            }
        }
        in = in && t0 <= t1;
        if (in) {
            if (m == 0 || t0 > 0.0) {
                if (m >= 2) {
                    part.n = m;
                    part.x = bx;
                    part.y = by;
                    st = line_body(fig, &part);
                }
                bx[0] = px + t0 * dx;
                by[0] = py + t0 * dy;
                m = 1;
            }
            bx[m] = px + t1 * dx;
            by[m] = py + t1 * dy;
            m++;
        }
        if (!in || t1 < 1.0) {
            if (m >= 2 && st == DS_OK) {
                part.n = m;
                part.x = bx;
                part.y = by;
                st = line_body(fig, &part);
            }
            m = 0;
        }
    }
    if (m >= 2 && st == DS_OK) {
        part.n = m;
        part.x = bx;
        part.y = by;
        st = line_body(fig, &part);
    }
    free(bx);
    return st;
}

ds_status ds__fig_line_clipped(ds__fig *fig, size_t n, const double *x, const double *y,
                               ds__colour c, int style) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, style};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, y);
    if (st == DS_OK)
        st = guarded(fig, clipped_body, &a);
    return st;
}

struct shades_args {
    size_t nx, ny;
    const double *x, *y, *z;
    size_t nregion;
    const double *levels;
    const ds__colour *colours;
};

static ds_status shades_body(ds__fig *fig, const void *args) {
    const struct shades_args *a = args;
    PLINT r[DS__SHADES_MAX], g[DS__SHADES_MAX], b[DS__SHADES_MAX];
    PLFLT *cell = malloc(a->nx * a->ny * sizeof *cell);
    const PLFLT **col = malloc(a->nx * sizeof *col);
    PLFLT *xg = malloc((a->nx + a->ny) * sizeof *xg);
    ds_status st = DS_OK;

    (void)fig;
    if (cell == NULL || col == NULL || xg == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    /* PLplot's matrix is z[ix][iy]. */
    for (size_t ix = 0; ix < a->nx; ix++) {
        for (size_t iy = 0; iy < a->ny; iy++)
            cell[ix * a->ny + iy] = a->z[iy * a->nx + ix];
        col[ix] = cell + ix * a->ny;
        xg[ix] = a->x[ix];
    }
    for (size_t iy = 0; iy < a->ny; iy++)
        xg[a->nx + iy] = a->y[iy];
    for (size_t k = 0; k < a->nregion; k++) {
        r[k] = a->colours[k].r;
        g[k] = a->colours[k].g;
        b[k] = a->colours[k].b;
    }
    /* Region k is filled with cmap1 at k / (nregion - 1): a map of exactly those colours. */
    plscmap1(r, g, b, (PLINT)a->nregion);
    {
        PLcGrid grid = {xg, xg + a->nx, NULL, (PLINT)a->nx, (PLINT)a->ny, 0};
        plshades(col, (PLINT)a->nx, (PLINT)a->ny, NULL, a->x[0], a->x[a->nx - 1], a->y[0],
                 a->y[a->ny - 1], a->levels, (PLINT)(a->nregion + 1), 1.0, 0, 0.0, plfill, 1, pltr1,
                 &grid);
    }
cleanup:
    free(cell);
    free(col);
    free(xg);
    return st;
}

ds_status ds__fig_shades(ds__fig *fig, size_t nx, size_t ny, const double *x, const double *y,
                         const double *z, size_t nregion, const double *levels,
                         const ds__colour *colours) {
    struct shades_args a = {nx, ny, x, y, z, nregion, levels, colours};
    ds_status st = check_drawable(fig);

    /* One region would make PLplot divide 0 by 0 for its colour (and print about it). */
    if (st == DS_OK && (nx < 2 || ny < 2 || nx > 100000 || ny > 100000 || !x || !y || !z ||
                        nregion < 2 || nregion > DS__SHADES_MAX || !levels || !colours))
        st = DS_ERR_INVALID;
    for (size_t k = 1; st == DS_OK && k < nx; k++)
        if (!(x[k] > x[k - 1]))
            st = DS_ERR_INVALID;
    for (size_t k = 1; st == DS_OK && k < ny; k++)
        if (!(y[k] > y[k - 1]))
            st = DS_ERR_INVALID;
    for (size_t k = 1; st == DS_OK && k <= nregion; k++)
        if (!(levels[k] > levels[k - 1]))
            st = DS_ERR_INVALID;
    for (size_t k = 0; st == DS_OK && k < nx * ny; k++)
        if (!isfinite(z[k]))
            st = DS_ERR_INVALID;
    if (st == DS_OK)
        st = guarded(fig, shades_body, &a);
    return st;
}

static ds_status fill_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    (void)fig;
    set_colour(a->c);
    plfill((PLINT)a->n, a->x, a->y);
    return DS_OK;
}

ds_status ds__fig_fill(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, 0};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = n >= 3 ? check_points(n, x, y) : DS_ERR_INVALID;
    if (st == DS_OK)
        st = guarded(fig, fill_body, &a);
    return st;
}

static ds_status points_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;
    const double pi = 3.14159265358979323846;
    /* The size is in pixels at PNG_DPI: the same on paper in every format. */
    const double unit = fig->vector ? 72.0 / PNG_DPI : 1.0;
    double rx = 0.5 * a->size * unit / fig->kx, ry = 0.5 * a->size * unit / fig->ky;
    double cs[DISC_SEGMENTS], sn[DISC_SEGMENTS];
    PLFLT px[DISC_SEGMENTS], py[DISC_SEGMENTS];

    for (int k = 0; k < DISC_SEGMENTS; k++) {
        cs[k] = cos(2.0 * pi * k / DISC_SEGMENTS);
        sn[k] = sin(2.0 * pi * k / DISC_SEGMENTS);
    }
    set_colour(a->c);
    for (size_t i = 0; i < a->n; i++) {
        for (int k = 0; k < DISC_SEGMENTS; k++) {
            px[k] = a->x[i] + rx * cs[k];
            py[k] = a->y[i] + ry * sn[k];
        }
        plfill(DISC_SEGMENTS, px, py);
    }
    rec_vertices(fig, DS__REC_POINTS, a->n, a->x, a->y);
    return DS_OK;
}

ds_status ds__fig_points(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                         double symbol_size) {
    struct series_args a = {n, x, y, NULL, NULL, symbol_size, c, 0};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, y);
    if (st == DS_OK && !(symbol_size > 0.0 && symbol_size <= DS__FIG_MAX_SIZE))
        st = DS_ERR_INVALID;
    if (st == DS_OK)
        st = guarded(fig, points_body, &a);
    return st;
}

static ds_status errorbars_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    set_colour(a->c);
    plwidth(LINE_WIDTH * fig->lw);
    plerry((PLINT)a->n, a->x, a->u, a->v);
    for (size_t i = 0; i < a->n; i++) {
        const double bx[2] = {a->x[i], a->x[i]}, by[2] = {a->u[i], a->v[i]};
        rec_vertices(fig, DS__REC_LINE, 2, bx, by);
    }
    return DS_OK;
}

ds_status ds__fig_errorbars_y(ds__fig *fig, size_t n, const double *x, const double *ylo,
                              const double *yhi, ds__colour c) {
    struct series_args a = {n, x, NULL, ylo, yhi, 0.0, c, 0};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, ylo);
    if (st == DS_OK)
        st = check_points(n, x, yhi);
    if (st == DS_OK)
        st = guarded(fig, errorbars_body, &a);
    return st;
}

static ds_status arrows_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;
    const double ca = cos(ARROW_HEAD_ANGLE), sa = sin(ARROW_HEAD_ANGLE);
    const double head_max = ARROW_HEAD_MAX * (fig->width < fig->height ? fig->width : fig->height);

    set_colour(a->c);
    plwidth(ARROW_WIDTH * fig->lw);
    for (size_t i = 0; i < a->n; i++) {
        /* The head is built in pixels so that it keeps its shape in a panel of any aspect. */
        double dx = a->size * a->u[i], dy = a->size * a->v[i];
        double px = dx * fig->kx, py = dy * fig->ky, len = hypot(px, py), head, ex, ey;
        PLFLT hx[3], hy[3];

        if (!(len > 1e-9))
            continue;
        head = ARROW_HEAD_FRACTION * len;
        if (head > head_max)
            head = head_max;
        ex = px / len;
        ey = py / len;
        hx[1] = a->x[i] + dx;
        hy[1] = a->y[i] + dy;
        hx[0] = hx[1] - head * (ca * ex - sa * ey) / fig->kx;
        hy[0] = hy[1] - head * (sa * ex + ca * ey) / fig->ky;
        hx[2] = hx[1] - head * (ca * ex + sa * ey) / fig->kx;
        hy[2] = hy[1] - head * (-sa * ex + ca * ey) / fig->ky;
        pljoin(a->x[i], a->y[i], hx[1], hy[1]);
        plline(3, hx, hy);
        {
            const double sx[2] = {a->x[i], hx[1]}, sy[2] = {a->y[i], hy[1]};
            rec_vertices(fig, DS__REC_LINE, 2, sx, sy);
        }
    }
    return DS_OK;
}

ds_status ds__fig_arrows(ds__fig *fig, size_t n, const double *x, const double *y, const double *u,
                         const double *v, double scale, ds__colour c) {
    struct series_args a = {n, x, y, u, v, scale, c, 0};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, y);
    if (st == DS_OK)
        st = check_points(n, u, v);
    if (st == DS_OK && !(scale >= 0.0 && isfinite(scale)))
        st = DS_ERR_INVALID;
    for (size_t i = 0; st == DS_OK && i < n; i++)
        if (!isfinite(x[i] + scale * u[i]) || !isfinite(y[i] + scale * v[i]))
            st = DS_ERR_INVALID;
    if (st == DS_OK)
        st = guarded(fig, arrows_body, &a);
    return st;
}

struct text_args {
    double x, y, just;
    const char *text;
    ds__colour c;
};

static ds_status text_body(ds__fig *fig, const void *args) {
    const struct text_args *a = args;

    set_colour(a->c);
    plptex(a->x, a->y, 1.0, 0.0, a->just, a->text);
    rec_text(fig, fig->used - 1,
             text_box(fig, ndc_x(fig, a->x), ndc_y(fig, a->y), a->just, a->text), a->text);
    return DS_OK;
}

ds_status ds__fig_text(ds__fig *fig, ds__coord coord, double x, double y, double just,
                       const char *text, ds__colour c) {
    struct text_args a = {x, y, just, text, c};
    ds_status st = check_drawable(fig);

    if (st == DS_OK && (text == NULL || !isfinite(x) || !isfinite(y) || !(just >= 0.0) ||
                        !(just <= 1.0) || (coord != DS__COORD_WORLD && coord != DS__COORD_PANEL)))
        st = DS_ERR_INVALID;
    if (st != DS_OK)
        return st;
    if (coord == DS__COORD_PANEL) {
        a.x = fig->wx0 + x * (fig->wx1 - fig->wx0);
        a.y = fig->wy0 + y * (fig->wy1 - fig->wy0);
    }
    return guarded(fig, text_body, &a);
}

/* ---------------------------------------------------------------- legend */

/* In character heights: key length, gap from key to label, gap between entries, row height,
 * padding of the band. */
#define KEY_LEN 2.6
#define KEY_GAP 0.6
#define ENTRY_GAP 1.8
#define LEGEND_ROW 1.9
#define LEGEND_PAD 0.5

/* Width of entry k in NDC. */
static double entry_width(const ds__fig *fig, size_t k, double ch_mm) {
    int sup, sub;
    return (KEY_LEN + KEY_GAP + text_width(fig->legend[k].label, &sup, &sub)) * ch_mm / fig->pw_mm;
}

/* Assigns entries to rows: row_start[r] is the first entry of row r; returns the number of rows. */
static size_t legend_rows(const ds__fig *fig, double ch_mm, size_t *row_start) {
    const double avail = 1.0 - 2.0 * ENTRY_GAP * ch_mm / fig->pw_mm;
    const double gap = ENTRY_GAP * ch_mm / fig->pw_mm;
    size_t rows = 0;
    double used = 0.0;
    for (size_t k = 0; k < fig->nlegend; k++) {
        double w = entry_width(fig, k, ch_mm);
        if (k == 0 || used + gap + w > avail) {
            row_start[rows++] = k;
            used = w;
        } else {
            used += gap + w;
        }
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
        size_t rows = legend_rows(fig, ht, row_start);
        fig->band = (2.0 * LEGEND_PAD + LEGEND_ROW * (double)rows) * ht / fig->ph_mm;
        if (fig->band > 0.6)
            fig->band = 0.6;
    }
    return DS_OK;
}

/* Draws the legend into the band at the bottom of the page (from close_body). */
static void draw_legend(ds__fig *fig) {
    const double ch = char_mm(), hx = ch / fig->pw_mm, hy = ch / fig->ph_mm;
    size_t row_start[DS__LEGEND_MAX + 1], rows = legend_rows(fig, ch, row_start);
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
            w += entry_width(fig, k, ch) + (k > row_start[r] ? gap : 0.0);
        double x = 0.5 * (1.0 - w);
        double y = fig->band - (LEGEND_PAD + LEGEND_ROW * (0.5 + (double)r)) * hy;
        for (size_t k = row_start[r]; k < row_start[r + 1]; k++) {
            const ds__legend_entry *e = &fig->legend[k];
            double kx0 = x, kx1 = x + KEY_LEN * hx, cx = 0.5 * (kx0 + kx1);
            set_colour(e->c);
            plwidth(LINE_WIDTH * fig->lw);
            if (e->kind <= DS__KEY_DASHDOT) {
                PLFLT lx[2] = {kx0, kx1}, ly[2] = {y, y};
                set_style(fig, (int)e->kind);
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
            plptex(tx, y, 1.0, 0.0, 0.0, e->label);
            ds__box tb = text_box(fig, tx, y, 0.0, e->label);
            rec_text(fig, -1, tb, e->label);
            all.x0 = fmin(all.x0, kx0);
            all.x1 = fmax(all.x1, tb.x1);
            all.y0 = fmin(all.y0, tb.y0);
            all.y1 = fmax(all.y1, tb.y1);
            x += entry_width(fig, k, ch) + gap;
        }
    }
    rec_box(fig, DS__REC_LEGEND, -1, all);
}

/* ---------------------------------------------------------------- ds_plot_snapshots */

#define SNAP_DEFAULT_SIZE 800
/* Velocity arrows: world length per unit speed, as a fraction of the span of the positions. */
#define SNAP_ARROW_FRACTION 0.15
/* Empty border around the data, as a fraction of its larger span. */
#define SNAP_MARGIN 0.08
/* Legend, in text line heights: gap above it and between rows, width of a column; rows per
 * column and most columns. It sits in a band of the box that the window keeps free of data. */
#define SNAP_LEGEND_PAD 0.9
#define SNAP_LEGEND_ROW 1.5
#define SNAP_LEGEND_COL 9.0
#define SNAP_LEGEND_ROWS 6
#define SNAP_LEGEND_MAX_COLS 5
/* The legend band never takes more than this fraction of the box. */
#define SNAP_LEGEND_MAX_BAND 0.5

static int all_finite(size_t n, const double *v) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static ds_status check_snapshot_plot(const char *path, const ds_snapshot_plot *p) {
    if (path == NULL || p == NULL || p->n == 0 || p->nsnap == 0 || p->pos == NULL ||
        p->vel == NULL || p->times == NULL || p->width < 0 || p->height < 0 || p->n > INT32_MAX ||
        p->nsnap > SIZE_MAX / 2 / p->n)
        return DS_ERR_INVALID;
    if (!all_finite(p->nsnap * p->n * 2, p->pos) || !all_finite(p->n * 2, p->vel) ||
        !all_finite(p->nsnap, p->times))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* What the window must hold: every position and arrow tip, padded. The arrow scale comes from the
 * positions alone so that the arrows cannot feed back on it. */
typedef struct {
    double x0, x1, y0, y1; /* padded bounding box */
    double arrow_scale;
} snap_extent;

static ds_status snapshot_extent(const ds_snapshot_plot *p, snap_extent *e) {
    const size_t last = (p->nsnap - 1) * p->n * 2;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL, span, pad;

    for (size_t k = 0; k < p->nsnap * p->n; k++) {
        x0 = fmin(x0, p->pos[2 * k]);
        x1 = fmax(x1, p->pos[2 * k]);
        y0 = fmin(y0, p->pos[2 * k + 1]);
        y1 = fmax(y1, p->pos[2 * k + 1]);
    }
    span = fmax(x1 - x0, y1 - y0);
    /* A single point (or agents all in one place): a unit square around it. */
    if (!(span > 1e-12 * (1.0 + fmax(fmax(fabs(x0), fabs(x1)), fmax(fabs(y0), fabs(y1)))))) {
        span = 1.0;
        x0 -= 0.5;
        x1 += 0.5;
        y0 -= 0.5;
        y1 += 0.5;
    }
    e->arrow_scale = SNAP_ARROW_FRACTION * span;
    for (size_t i = 0; i < p->n; i++) {
        double tx = p->pos[last + 2 * i] + e->arrow_scale * p->vel[2 * i];
        double ty = p->pos[last + 2 * i + 1] + e->arrow_scale * p->vel[2 * i + 1];
        x0 = fmin(x0, tx);
        x1 = fmax(x1, tx);
        y0 = fmin(y0, ty);
        y1 = fmax(y1, ty);
    }
    pad = SNAP_MARGIN * fmax(span, fmax(x1 - x0, y1 - y0));
    e->x0 = x0 - pad;
    e->x1 = x1 + pad;
    e->y0 = y0 - pad;
    e->y1 = y1 + pad;
    /* Finite inputs near DBL_MAX can still overflow. */
    if (!isfinite(e->x1 - e->x0) || !isfinite(e->y1 - e->y0) || !isfinite(e->arrow_scale))
        return DS_ERR_INVALID;
    return DS_OK;
}

/* A window with the box's shape, so that equal aspect fills the box, holding the extent below a
 * free band of the given fraction at the top. */
static ds_status snapshot_window(const snap_extent *e, double box_w, double box_h, double band,
                                 double win[4]) {
    const double aspect = box_h / box_w;
    double ys = fmax((e->y1 - e->y0) / (1.0 - band), (e->x1 - e->x0) * aspect);
    double xs = ys / aspect, cx = 0.5 * (e->x0 + e->x1), cy = 0.5 * (e->y0 + e->y1);

    win[0] = cx - 0.5 * xs;
    win[1] = cx + 0.5 * xs;
    win[2] = cy - 0.5 * ys * (1.0 - band);
    win[3] = win[2] + ys;
    for (int k = 0; k < 4; k++)
        if (!isfinite(win[k]))
            return DS_ERR_INVALID;
    return win[0] < win[1] && win[2] < win[3] ? DS_OK : DS_ERR_INVALID;
}

/* Legend geometry in fractions of the box. */
typedef struct {
    size_t rows, cols;
    double top, row, col, band;
} snap_legend;

static void legend_layout(size_t nsnap, double box_w, double box_h, double line, snap_legend *lg) {
    size_t fit = (size_t)fmax(1.0, floor((box_w - 2.0 * line) / (SNAP_LEGEND_COL * line)));

    lg->rows = nsnap < SNAP_LEGEND_ROWS ? nsnap : SNAP_LEGEND_ROWS;
    lg->cols = (nsnap + SNAP_LEGEND_ROWS - 1) / SNAP_LEGEND_ROWS;
    if (lg->cols > SNAP_LEGEND_MAX_COLS)
        lg->cols = SNAP_LEGEND_MAX_COLS;
    if (lg->cols > fit)
        lg->cols = fit;
    lg->top = SNAP_LEGEND_PAD * line / box_h;
    lg->row = SNAP_LEGEND_ROW * line / box_h;
    lg->col = SNAP_LEGEND_COL * line / box_w;
    lg->band = fmin(SNAP_LEGEND_MAX_BAND, lg->top + lg->row * (double)lg->rows);
}

static ds_status snapshot_legend(ds__fig *fig, const ds_snapshot_plot *p, const snap_legend *lg) {
    const size_t slots = lg->rows * lg->cols;
    char label[64];
    ds_status st = DS_OK;

    for (size_t s = 0; s < p->nsnap && s < slots && st == DS_OK; s++) {
        int more = s == slots - 1 && p->nsnap > slots;
        double fx = 0.5 * lg->row + lg->col * (double)(s / lg->rows);
        double fy = 1.0 - lg->top - lg->row * (0.5 + (double)(s % lg->rows));
        if (more)
            snprintf(label, sizeof label, "(%zu more)", p->nsnap - s);
        else
            snprintf(label, sizeof label, "t = %.6g", p->times[s]);
        st = ds__fig_text(fig, DS__COORD_PANEL, fx, fy, 0.0, label,
                          more ? DS__BLACK : ds__colour_series(s));
    }
    return st;
}

ds_status ds_plot_snapshots(const char *path, const ds_snapshot_plot *plot) {
    ds__fig *fig = NULL;
    double *buf = NULL, *xs, *ys, *us, *vs, win[4], box_w, box_h, line, dot;
    snap_extent ext;
    snap_legend lg;
    size_t n;
    int width, height;
    ds_status st;

    st = check_snapshot_plot(path, plot);
    if (st == DS_OK)
        st = snapshot_extent(plot, &ext);
    if (st != DS_OK)
        goto cleanup;
    n = plot->n;
    width = plot->width ? plot->width : SNAP_DEFAULT_SIZE;
    height = plot->height ? plot->height : SNAP_DEFAULT_SIZE;
    buf = malloc(4 * n * sizeof *buf);
    if (buf == NULL) {
        st = DS_ERR_NOMEM;
        goto cleanup;
    }
    xs = buf;
    ys = buf + n;
    us = buf + 2 * n;
    vs = buf + 3 * n;
    st = ds__fig_open(&fig, path, width, height, 1, 1);
    if (st == DS_OK)
        st = ds__fig_next_panel_size(fig, &box_w, &box_h, &line);
    if (st != DS_OK)
        goto cleanup;
    legend_layout(plot->nsnap, box_w, box_h, line, &lg);
    st = snapshot_window(&ext, box_w, box_h, lg.band, win);
    if (st == DS_OK)
        st = ds__fig_panel(fig, win[0], win[1], win[2], win[3], "x", "y", plot->title, 1);
    dot = fmax(4.0, 0.012 * (width < height ? width : height));
    for (size_t s = 0; s < plot->nsnap && st == DS_OK; s++) {
        for (size_t i = 0; i < n; i++) {
            xs[i] = plot->pos[(s * n + i) * 2];
            ys[i] = plot->pos[(s * n + i) * 2 + 1];
        }
        st = ds__fig_points(fig, n, xs, ys, ds__colour_series(s), dot);
    }
    /* xs, ys still hold the last snapshot. */
    for (size_t i = 0; i < n; i++) {
        us[i] = plot->vel[2 * i];
        vs[i] = plot->vel[2 * i + 1];
    }
    if (st == DS_OK)
        st = ds__fig_arrows(fig, n, xs, ys, us, vs, ext.arrow_scale, DS__BLACK);
    if (st == DS_OK)
        st = snapshot_legend(fig, plot, &lg);
    if (st != DS_OK)
        goto cleanup;
    st = ds__fig_close(fig, 1);
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    free(buf);
    return st;
}

/* ---------------------------------------------------------------- grids */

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
