/*
 * test_figures_curves.c - ds_plot_probability_curves: every curve is drawn in its own colour
 * (its pixels are found in the PNG), the picture has the stated size, the legend's band below
 * the panel holds every curve's key while the panel above it holds the points, bad input is
 * refused with nothing written, and the vector formats are written too. ds_plot_basins (Fig. 2c):
 * the ECDF's colour in the left half, the curves' in the right, the marks in the legend; refusals.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "testutil.h"

#include "delayswarm.h"
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Pixels of exactly colour c in rows [r0, r1) of an RGB image w wide. */
static size_t count_colour(const unsigned char *px, int w, int r0, int r1, ds__colour c) {
    size_t n = 0;
    for (int y = r0; y < r1; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *q = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
            n += q[0] == c.r && q[1] == c.g && q[2] == c.b;
        }
    return n;
}

enum { NC = 3, NP = 6 };
static double xs[NP] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
static double ps[NC][NP], los[NC][NP], his[NC][NP];

static ds_probability_plot three(ds_probability_curve cv[NC]) {
    static const char *labels[NC] = {"Gaussian", "uniform", "gamma"};
    for (int c = 0; c < NC; c++) {
        for (int q = 0; q < NP; q++) {
            ps[c][q] = (double)q / (NP - 1) * (0.5 + 0.2 * c);
            los[c][q] = ps[c][q] * 0.8;
            his[c][q] = ps[c][q] * 0.8 + 0.1;
        }
        cv[c] = (ds_probability_curve){labels[c], NP, xs, ps[c], los[c], his[c]};
    }
    return (ds_probability_plot){
        .curves = cv, .ncurves = NC, .title = "test", .width = 600, .height = 450};
}

static void png_case(const char *dir) {
    char path[512], why[200];
    snprintf(path, sizeof path, "%s/curves.png", dir);
    ds_probability_curve cv[NC];
    ds_probability_plot pp = three(cv);
    ds__fig_record rec = {0};
    ds__fig_record_set(&rec);
    ds_status st = ds_plot_probability_curves(path, &pp);
    ds__fig_record_set(NULL);
    tu_check(st == DS_OK, "three curves rendered", "status %d", (int)st);
    /* The legend's box (below the panel), in pixel rows. */
    int ly0 = 0, ly1 = 0;
    for (size_t k = 0; k < rec.nitem; k++)
        if (rec.item[k].kind == DS__REC_LEGEND) {
            ly0 = (int)((1.0 - rec.item[k].box.y1) * 450.0);
            ly1 = (int)((1.0 - rec.item[k].box.y0) * 450.0) + 1;
        }
    ds__fig_record_free(&rec);
    tu_check(ly1 > ly0 && ly0 > 450 / 2, "the legend in a band below the panel", "rows %d..%d", ly0,
             ly1);
    int w = 0, h = 0;
    unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
    tu_check(px && w == 600 && h == 450, "PNG of the stated size", "%s %dx%d", px ? "" : why, w, h);
    if (!px)
        return;
    for (int c = 0; c < NC; c++) {
        ds__colour col = ds__colour_series((size_t)c);
        size_t top = count_colour(px, w, ly0, ly1 < h ? ly1 : h, col),
               all = count_colour(px, w, 0, h, col);
        char name[80];
        snprintf(name, sizeof name, "curve %d: its colour in the legend band and above it", c);
        tu_check(top > 0 && all > top + 20, name, "legend band %zu pixels, whole %zu", top, all);
    }
    free(px);
    tu_check(access(path, F_OK) == 0 && access(strcat(path, ".tmp"), F_OK) != 0,
             "no temporary left", "%s exists", path);
}

static void vector_case(const char *dir) {
    const char *ext[] = {"svg", "pdf"};
    for (int k = 0; k < 2; k++) {
        char path[512];
        snprintf(path, sizeof path, "%s/curves.%s", dir, ext[k]);
        ds_probability_curve cv[NC];
        ds_probability_plot pp = three(cv);
        FILE *f = NULL;
        long size = -1;
        if (ds_plot_probability_curves(path, &pp) == DS_OK && (f = fopen(path, "rb"))) {
            fseek(f, 0, SEEK_END);
            size = ftell(f);
            fclose(f);
        }
        tu_check(size > 1000, ext[k], "size %ld", size);
    }
}

static void refusals(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/bad.png", dir);
    ds_probability_curve cv[NC];
    ds_probability_plot pp = three(cv), q;
    q = pp;
    q.ncurves = 0;
    tu_check(ds_plot_probability_curves(path, &q) == DS_ERR_INVALID, "no curves refused",
             "accepted");
    q = pp;
    cv[1].n = 0;
    tu_check(ds_plot_probability_curves(path, &q) == DS_ERR_INVALID, "an empty curve refused",
             "not refused");
    cv[1].n = NP;
    double bad[NP] = {0, 0.1, NAN, 0.3, 0.4, 0.5};
    cv[2].x = bad;
    tu_check(ds_plot_probability_curves(path, &q) == DS_ERR_INVALID, "a NaN abscissa refused",
             "not refused");
    cv[2].x = xs;
    cv[0].label = NULL;
    tu_check(ds_plot_probability_curves(path, &q) == DS_ERR_INVALID, "a NULL label refused",
             "not refused");
    cv[0].label = "x";
    tu_check(ds_plot_probability_curves(path, NULL) == DS_ERR_INVALID, "NULL plot refused",
             "not refused");
    snprintf(path, sizeof path, "%s/bad.bmp", dir);
    tu_check(ds_plot_probability_curves(path, &q) == DS_ERR_INVALID, "unknown format refused",
             "not refused");
    snprintf(path, sizeof path, "%s/bad.png", dir);
    tu_check(access(path, F_OK) != 0, "nothing written on refusal", "a file was left");
}

static void basins_case(const char *dir) {
    char path[512], why[200];
    snprintf(path, sizeof path, "%s/basins.png", dir);
    ds_probability_curve cv[NC];
    (void)three(cv); /* fills the three curves */
    const double sh[6] = {0.02, 0.05, NAN, 0.1, 0.25, 0.03}, marks[2] = {0.2, 0.05};
    const char *ml[2] = {"paper", "seed 1"};
    ds_basin_plot bp = {.nics = 6,
                        .sigma_half = sh,
                        .xmax = 0.3,
                        .nmarks = 2,
                        .marks = marks,
                        .mark_labels = ml,
                        .curves = cv,
                        .ncurves = NC,
                        .width = 1000,
                        .height = 400};
    ds__fig_record rec = {0};
    ds__fig_record_set(&rec);
    tu_check(ds_plot_basins(path, &bp) == DS_OK, "Fig. 2c rendered", "refused");
    ds__fig_record_set(NULL);
    /* The marks: vertical lines of the left panel, named in the legend. */
    size_t vertical = 0, named = 0;
    for (size_t k = 0; k < rec.nitem; k++) {
        const ds__rec_item *it = &rec.item[k];
        vertical += it->kind == DS__REC_LINE && it->panel == 0 && it->n == 2 &&
                    it->box.x0 == it->box.x1 && it->box.y1 > it->box.y0;
        named += it->kind == DS__REC_TEXT && it->panel == -1 &&
                 (!strcmp(it->text, "paper") || !strcmp(it->text, "seed 1"));
    }
    ds__fig_record_free(&rec);
    tu_check(vertical == 2 && named == 2, "Fig. 2c: both marks drawn and named in the legend",
             "%zu vertical lines, %zu legend labels", vertical, named);
    int w = 0, h = 0;
    unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
    tu_check(px && w == 1000 && h == 400, "Fig. 2c: PNG of the stated size", "%s", px ? "" : why);
    if (px) {
        /* the ECDF (series 2, blue) left of the middle, the third curve's blue on the right */
        size_t left = 0, right = 0;
        ds__colour blue = ds__colour_series(2);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                const unsigned char *q = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
                int is = q[0] == blue.r && q[1] == blue.g && q[2] == blue.b;
                left += is && x < w / 2;
                right += is && x >= w / 2;
            }
        tu_check(left > 50 && right > 50, "Fig. 2c: the ECDF left, the curves right",
                 "blue %zu / %zu", left, right);
        free(px);
    }
    ds_basin_plot q = bp;
    const double none[2] = {NAN, NAN};
    q.sigma_half = none;
    q.nics = 2;
    tu_check(ds_plot_basins(path, &q) == DS_OK, "Fig. 2c: no start crossing is drawn (flat)",
             "refused");
    q.nics = 0;
    tu_check(ds_plot_basins(path, &q) == DS_ERR_INVALID, "Fig. 2c: no starts refused", "accepted");
    q = bp;
    q.xmax = 0.0;
    tu_check(ds_plot_basins(path, &q) == DS_ERR_INVALID, "Fig. 2c: xmax 0 refused", "accepted");
    q = bp;
    q.mark_labels = NULL;
    tu_check(ds_plot_basins(path, &q) == DS_ERR_INVALID, "Fig. 2c: marks without labels refused",
             "accepted");
    q = bp;
    q.ncurves = 0;
    tu_check(ds_plot_basins(path, &q) == DS_ERR_INVALID, "Fig. 2c: no curves refused", "accepted");
}

/* Fig. 2d: ring (P = 1) at small a, none at large a: the blue shade of P = 1 fills the left of
 * the map and not its right, the mean-field line is drawn and named in the legend, the bad grids
 * are refused.
 */
static size_t count_in_columns(const unsigned char *px, int w, int x0, int x1, int h, int r, int g,
                               int b) {
    size_t n = 0;
    for (int y = 0; y < h; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *q = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
            n += q[0] == r && q[1] == g && q[2] == b;
        }
    return n;
}

static void plane_case(const char *dir) {
    char path[512], why[200];
    snprintf(path, sizeof path, "%s/plane.png", dir);
    ds_probability_curve cv[NC];
    (void)three(cv);
    const double a[4] = {1, 2, 3, 4}, sg[3] = {0, 0.1, 0.2};
    double p[12];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 4; k++)
            p[i * 4 + k] = k < 2 ? 1.0 : 0.0;
    const double mx[2] = {1.2, 1.3}, my[2] = {0.0, 0.2};
    ds_plot_line mf[1] = {{"pitchfork", 2, mx, my}};
    ds_basin_plane_plot bp = {.na = 4,
                              .nsigma = 3,
                              .a = a,
                              .sigma = sg,
                              .p = p,
                              .mean_field = mf,
                              .nmean_field = 1,
                              .curves = cv,
                              .ncurves = NC,
                              .width = 1000,
                              .height = 400};
    ds__fig_record rec = {0};
    ds__fig_record_set(&rec);
    tu_check(ds_plot_basin_plane(path, &bp) == DS_OK, "Fig. 2d rendered", "refused");
    ds__fig_record_set(NULL);
    /* The map's frame, from the layout record: its window runs over the cells a = 0.5 .. 4.5,
     * so the cell edge a = 2.5 is halfway across. The mean-field line: a line of two vertices
     * in the map's panel, named in the legend. */
    int fx0 = 0, fx1 = 0, fmid = 0, mf_line = 0, mf_named = 0;
    for (size_t k = 0; k < rec.nitem; k++) {
        const ds__rec_item *it = &rec.item[k];
        if (it->kind == DS__REC_FRAME && it->panel == 0) {
            fx0 = (int)(it->box.x0 * 1000.0) + 2;
            fx1 = (int)(it->box.x1 * 1000.0) - 2;
            fmid = (fx0 + fx1) / 2;
        }
        mf_line += it->kind == DS__REC_LINE && it->panel == 0 && it->n == 2 &&
                   it->box.x1 > it->box.x0 && it->box.y1 > it->box.y0;
        mf_named += it->kind == DS__REC_TEXT && it->panel == -1 && !strcmp(it->text, "pitchfork");
    }
    ds__fig_record_free(&rec);
    int w = 0, h = 0;
    unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
    tu_check(px && w == 1000 && h == 400, "Fig. 2d: PNG of the stated size", "%s", px ? "" : why);
    if (px) {
        /* the left half of the map's frame is a < 2.5 */
        size_t lb = count_in_columns(px, w, fx0, fmid - 5, h, 90, 160, 210),
               rb = count_in_columns(px, w, fmid + 5, fx1, h, 90, 160, 210);
        tu_check(lb > 5000 && rb < lb / 20 && mf_line >= 1 && mf_named == 1,
                 "Fig. 2d: P = 1 shaded where the ring is, the mean-field line drawn and named",
                 "blue %zu left, %zu right, %d mean-field lines, %d named", lb, rb, mf_line,
                 mf_named);
        free(px);
    }
    ds_basin_plane_plot q = bp;
    q.na = 1;
    tu_check(ds_plot_basin_plane(path, &q) == DS_ERR_INVALID, "Fig. 2d: a 1 x 3 grid refused",
             "accepted");
    const double down[4] = {1, 3, 2, 4};
    q = bp;
    q.a = down;
    tu_check(ds_plot_basin_plane(path, &q) == DS_ERR_INVALID, "Fig. 2d: unsorted a refused",
             "accepted");
    p[5] = 1.5;
    tu_check(ds_plot_basin_plane(path, &bp) == DS_ERR_INVALID, "Fig. 2d: P > 1 refused",
             "accepted");
    p[5] = NAN;
    tu_check(ds_plot_basin_plane(path, &bp) == DS_OK, "Fig. 2d: a cell without runs drawn grey",
             "refused");
    q = bp;
    q.nmean_field = 5;
    tu_check(ds_plot_basin_plane(path, &q) == DS_ERR_INVALID,
             "Fig. 2d: 5 mean-field curves refused", "accepted");
    mf[0].label = NULL;
    tu_check(ds_plot_basin_plane(path, &bp) == DS_ERR_INVALID,
             "Fig. 2d: a mean-field curve without label refused", "accepted");
    mf[0].label = "x";
    q = bp;
    q.ncurves = 0;
    tu_check(ds_plot_basin_plane(path, &q) == DS_ERR_INVALID, "Fig. 2d: no curves refused",
             "accepted");
}

int main(void) {
    const char *dir = tu_tmpdir();
    png_case(dir);
    vector_case(dir);
    refusals(dir);
    basins_case(dir);
    plane_case(dir);
    return tu_finish();
}
