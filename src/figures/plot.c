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
#define LINE_WIDTH 1.5
#define ARROW_WIDTH 1.2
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
    unsigned char *rgb;
    /* Current panel: its window and pixels per world unit, for shapes that must look the same
     * whatever the panel's aspect (discs, arrow heads). */
    double wx0, wx1, wy0, wy1;
    double kx, ky;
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

/* ---------------------------------------------------------------- colours */

ds__colour ds__colour_series(size_t i) {
    /* Pure enough red, green and blue that a reader (and the tests) can tell them apart at once,
     * then a qualitative palette readable on white. */
    static const ds__colour fixed[] = {
        {220, 0, 0},   {0, 160, 0},   {0, 0, 220},     {200, 0, 200}, {255, 140, 0},
        {0, 170, 200}, {140, 80, 20}, {110, 110, 110}, {150, 150, 0}, {100, 40, 170},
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
    plssub(fig->nx, fig->ny);
    plinit();
    return DS_OK;
}

static ds_status close_body(ds__fig *fig, const void *args) {
    (void)args;
    plend1();
    fig->ended = 1;
    return DS_OK;
}

/* The device for path's extension, or NULL. */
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
    st = guarded(fig, open_body, dev);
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
    if (st != DS_OK)
        goto cleanup;
    *out = fig;
    fig = NULL;
cleanup:
    (void)ds__fig_close(fig, 0);
    return st;
}

ds_status ds__fig_close(ds__fig *fig, int keep) {
    struct stat sb;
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
        /* cairo reports no write errors through PLplot; an empty file is the sign of one. */
        if (st == DS_OK && keep && (stat(fig->tmp, &sb) != 0 || sb.st_size == 0))
            st = DS_ERR_IO;
        if (keep)
            st = ds__commit(fig->tmp, fig->path, st);
        else
            (void)unlink(fig->tmp);
    }
    free(fig->path);
    free(fig->tmp);
    free(fig);
    return st;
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
    PLFLT vx0, vx1, vy0, vy1;

    /* An explicit subpage rather than plenv()'s "next one": selecting it twice (after
     * ds__fig_next_panel_size) must not move on, let alone start a new page. */
    pladv(fig->used + 1);
    plcol0(IDX_AXES);
    pllsty(1);
    plwidth(1.0);
    if (a->equal_aspect)
        plvasp((a->ymax - a->ymin) / (a->xmax - a->xmin));
    else
        plvsta();
    plwind(a->xmin, a->xmax, a->ymin, a->ymax);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(a->xlabel ? a->xlabel : "", a->ylabel ? a->ylabel : "", a->title ? a->title : "");
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgvpw(&fig->wx0, &fig->wx1, &fig->wy0, &fig->wy1);
    fig->kx = (vx1 - vx0) * fig->width / (fig->wx1 - fig->wx0);
    fig->ky = (vy1 - vy0) * fig->height / (fig->wy1 - fig->wy0);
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
    (void)fig;
    plschr(0.0, *(const double *)args);
    return DS_OK;
}

ds_status ds__fig_text_scale(ds__fig *fig, double factor) {
    if (fig == NULL || !isfinite(factor) || !(factor > 0.0))
        return DS_ERR_INVALID;
    if (fig->failed != DS_OK)
        return DS_ERR_STATE;
    return guarded(fig, text_scale_body, &factor);
}

struct size_args {
    double *box_w, *box_h, *line_h;
};

static ds_status size_body(ds__fig *fig, const void *args) {
    const struct size_args *a = args;
    PLFLT sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1, def, ht;

    pladv(fig->used + 1);
    plvsta();
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgchr(&def, &ht);
    if (!(sx1 > sx0))
        return DS_ERR_EXTERNAL;
    *a->box_w = (vx1 - vx0) * fig->width;
    *a->box_h = (vy1 - vy0) * fig->height;
    /* PLplot sizes text in mm; the subpage gives mm per pixel without assuming a device DPI. */
    *a->line_h = ht * ((double)fig->width / fig->nx) / (sx1 - sx0);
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
    int dashed;
};

static ds_status line_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    (void)fig;
    set_colour(a->c);
    plwidth(LINE_WIDTH);
    pllsty(a->dashed ? 2 : 1);
    plline((PLINT)a->n, a->x, a->y);
    pllsty(1);
    return DS_OK;
}

ds_status ds__fig_line(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                       int dashed) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, dashed};
    ds_status st = check_drawable(fig);

    if (st == DS_OK)
        st = check_points(n, x, y);
    if (st == DS_OK)
        st = guarded(fig, line_body, &a);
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
    double rx = 0.5 * a->size / fig->kx, ry = 0.5 * a->size / fig->ky;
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

    (void)fig;
    set_colour(a->c);
    plwidth(LINE_WIDTH);
    plerry((PLINT)a->n, a->x, a->u, a->v);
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
    plwidth(ARROW_WIDTH);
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

    (void)fig;
    set_colour(a->c);
    plptex(a->x, a->y, 1.0, 0.0, a->just, a->text);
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
