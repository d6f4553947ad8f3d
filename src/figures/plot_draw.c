/*
 * plot_draw.c - the drawing primitives of the ds__fig layer (plot.h): lines (clipped to the
 * window or not), shaded cells, filled polygons, discs, error bars, arrows and text, each
 * checked, run under the guard of plot_core.c and recorded.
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

struct series_args {
    size_t n;
    const double *x, *y, *u, *v;
    double size;
    ds__colour c;
    int style;
};

static ds_status line_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    ds__pl_set_colour(a->c);
    plwidth(LINE_WIDTH * fig->lw);
    ds__pl_set_style(fig, a->style);
    plline((PLINT)a->n, a->x, a->y);
    plstyl(0, NULL, NULL);
    ds__pl_rec_vertices(fig, DS__REC_LINE, a->n, a->x, a->y);
    ds__pl_rec_look(a->style, 0.0, a->c, 0);
    return DS_OK;
}

ds_status ds__fig_line(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                       int style) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, style};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = ds__pl_check_points(n, x, y);
    if (st == DS_OK)
        st = ds__pl_guarded(fig, line_body, &a);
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
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = ds__pl_check_points(n, x, y);
    if (st == DS_OK)
        st = ds__pl_guarded(fig, clipped_body, &a);
    return st;
}

struct shades_args {
    size_t nx, ny;
    const double *x, *y, *z;
    size_t nregion;
    const double *levels;
    const ds__colour *colours;
};

/* The record's MAP item of the current panel over the world box. */
static void rec_map(const ds__fig *fig, double x0, double x1, double y0, double y1) {
    ds__rec_item *it = ds__pl_rec_add(fig, DS__REC_MAP, fig->used - 1);
    if (it != NULL)
        it->box = (ds__box){ds__pl_ndc_x(fig, x0), ds__pl_ndc_x(fig, x1), ds__pl_ndc_y(fig, y0),
                            ds__pl_ndc_y(fig, y1)};
}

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
    ds_status st = ds__pl_check_drawable(fig);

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
        st = ds__pl_guarded(fig, shades_body, &a);
    if (st == DS_OK)
        rec_map(fig, x[0], x[nx - 1], y[0], y[ny - 1]);
    return st;
}

ds_status ds__fig_note_map(ds__fig *fig, double x0, double x1, double y0, double y1) {
    if (fig == NULL || !isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1))
        return DS_ERR_INVALID;
    ds_status st = ds__pl_check_drawable(fig);
    if (st == DS_OK)
        rec_map(fig, x0, x1, y0, y1);
    return st;
}

static ds_status fill_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    (void)fig;
    ds__pl_set_colour(a->c);
    plfill((PLINT)a->n, a->x, a->y);
    return DS_OK;
}

ds_status ds__fig_fill(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c) {
    struct series_args a = {n, x, y, NULL, NULL, 0.0, c, 0};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = n >= 3 ? ds__pl_check_points(n, x, y) : DS_ERR_INVALID;
    if (st == DS_OK)
        st = ds__pl_guarded(fig, fill_body, &a);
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
    ds__pl_set_colour(a->c);
    for (size_t i = 0; i < a->n; i++) {
        for (int k = 0; k < DISC_SEGMENTS; k++) {
            px[k] = a->x[i] + rx * cs[k];
            py[k] = a->y[i] + ry * sn[k];
        }
        plfill(DISC_SEGMENTS, px, py);
    }
    ds__pl_rec_vertices(fig, DS__REC_POINTS, a->n, a->x, a->y);
    ds__pl_rec_look(0, a->size, a->c, 0);
    return DS_OK;
}

ds_status ds__fig_points(ds__fig *fig, size_t n, const double *x, const double *y, ds__colour c,
                         double symbol_size) {
    struct series_args a = {n, x, y, NULL, NULL, symbol_size, c, 0};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = ds__pl_check_points(n, x, y);
    if (st == DS_OK && !(symbol_size > 0.0 && symbol_size <= DS__FIG_MAX_SIZE))
        st = DS_ERR_INVALID;
    if (st == DS_OK)
        st = ds__pl_guarded(fig, points_body, &a);
    return st;
}

static ds_status errorbars_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;

    ds__pl_set_colour(a->c);
    plwidth(LINE_WIDTH * fig->lw);
    plerry((PLINT)a->n, a->x, a->u, a->v);
    for (size_t i = 0; i < a->n; i++) {
        const double bx[2] = {a->x[i], a->x[i]}, by[2] = {a->u[i], a->v[i]};
        ds__pl_rec_vertices(fig, DS__REC_LINE, 2, bx, by);
        ds__pl_rec_look(0, 0.0, a->c, 1);
    }
    return DS_OK;
}

ds_status ds__fig_errorbars_y(ds__fig *fig, size_t n, const double *x, const double *ylo,
                              const double *yhi, ds__colour c) {
    struct series_args a = {n, x, NULL, ylo, yhi, 0.0, c, 0};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = ds__pl_check_points(n, x, ylo);
    if (st == DS_OK)
        st = ds__pl_check_points(n, x, yhi);
    if (st == DS_OK)
        st = ds__pl_guarded(fig, errorbars_body, &a);
    return st;
}

static ds_status arrows_body(ds__fig *fig, const void *args) {
    const struct series_args *a = args;
    const double ca = cos(ARROW_HEAD_ANGLE), sa = sin(ARROW_HEAD_ANGLE);
    const double head_max = ARROW_HEAD_MAX * (fig->width < fig->height ? fig->width : fig->height);

    ds__pl_set_colour(a->c);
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
            ds__pl_rec_vertices(fig, DS__REC_LINE, 2, sx, sy);
            ds__pl_rec_look(0, 0.0, a->c, 1);
        }
    }
    return DS_OK;
}

ds_status ds__fig_arrows(ds__fig *fig, size_t n, const double *x, const double *y, const double *u,
                         const double *v, double scale, ds__colour c) {
    struct series_args a = {n, x, y, u, v, scale, c, 0};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK)
        st = ds__pl_check_points(n, x, y);
    if (st == DS_OK)
        st = ds__pl_check_points(n, u, v);
    if (st == DS_OK && !(scale >= 0.0 && isfinite(scale)))
        st = DS_ERR_INVALID;
    for (size_t i = 0; st == DS_OK && i < n; i++)
        if (!isfinite(x[i] + scale * u[i]) || !isfinite(y[i] + scale * v[i]))
            st = DS_ERR_INVALID;
    if (st == DS_OK)
        st = ds__pl_guarded(fig, arrows_body, &a);
    return st;
}

struct text_args {
    double x, y, just;
    const char *text;
    ds__colour c;
};

static ds_status text_body(ds__fig *fig, const void *args) {
    const struct text_args *a = args;

    ds__pl_set_colour(a->c);
    plptex(a->x, a->y, 1.0, 0.0, a->just, a->text);
    ds__pl_rec_text(
        fig, fig->used - 1,
        ds__pl_text_box(fig, ds__pl_ndc_x(fig, a->x), ds__pl_ndc_y(fig, a->y), a->just, a->text),
        a->text);
    return DS_OK;
}

ds_status ds__fig_text(ds__fig *fig, ds__coord coord, double x, double y, double just,
                       const char *text, ds__colour c) {
    struct text_args a = {x, y, just, text, c};
    ds_status st = ds__pl_check_drawable(fig);

    if (st == DS_OK && (text == NULL || !isfinite(x) || !isfinite(y) || !(just >= 0.0) ||
                        !(just <= 1.0) || (coord != DS__COORD_WORLD && coord != DS__COORD_PANEL)))
        st = DS_ERR_INVALID;
    if (st != DS_OK)
        return st;
    if (coord == DS__COORD_PANEL) {
        a.x = fig->wx0 + x * (fig->wx1 - fig->wx0);
        a.y = fig->wy0 + y * (fig->wy1 - fig->wy0);
    }
    return ds__pl_guarded(fig, text_body, &a);
}
