/*
 * test_figures_waves.c - ds_plot_waves (src/figures/figures_waves.c), the figure of the report's
 * "What the stable solutions are": drawn from synthetic inputs (no simulation), checked from the
 * layout record (plot.h): three panels, every line and disc inside its panel's frame (so a sigma_c
 * or an exponent is never clipped away), no two text boxes overlapping, no data under the legend;
 * the discs it draws are those of the inputs (one per sigma_c, one per checked point of a wave,
 * one per exponent and per P(ring) point); the PNG not blank; bad inputs refused.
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

static int inside(ds__box a, ds__box b) {
    const double e = 1e-9;
    return a.x0 >= b.x0 - e && a.x1 <= b.x1 + e && a.y0 >= b.y0 - e && a.y1 <= b.y1 + e;
}

static int overlap(ds__box a, ds__box b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/* Layout problems of the recorded figure into why; 1 when none. */
static int layout_ok(const ds__fig_record *r, char *why, size_t len, size_t *frames,
                     size_t *discs) {
    *frames = *discs = 0;
    for (size_t k = 0; k < r->nitem; k++) {
        const ds__rec_item *a = &r->item[k];
        *frames += a->kind == DS__REC_FRAME;
        if (a->kind == DS__REC_POINTS)
            *discs += a->n;
        if (a->kind == DS__REC_LINE || a->kind == DS__REC_POINTS) {
            const ds__rec_item *f = NULL;
            for (size_t j = 0; j < r->nitem; j++)
                if (r->item[j].kind == DS__REC_FRAME && r->item[j].panel == a->panel)
                    f = &r->item[j];
            if (!f || !inside(a->box, f->box))
                return snprintf(why, len, "data of panel %d outside its frame", a->panel), 0;
            for (size_t j = 0; j < r->nitem; j++)
                if (r->item[j].kind == DS__REC_LEGEND && overlap(a->box, r->item[j].box))
                    return snprintf(why, len, "data of panel %d under the legend", a->panel), 0;
        }
        for (size_t j = k + 1; a->kind == DS__REC_TEXT && j < r->nitem; j++)
            if (r->item[j].kind == DS__REC_TEXT && overlap(a->box, r->item[j].box))
                return snprintf(why, len, "\"%s\" overlaps \"%s\"", a->text, r->item[j].text), 0;
    }
    return 1;
}

int main(void) {
    /* Three realisations: lost at 0.31 (Hopf) and 0.42, stable to 0.49; ring exponents at five
     * sigma; P(ring) at 21. */
    double sx[3][6], sy[3][6];
    int un[3][6] = {{0, -1, 0, -1, 2, -1}, {0, -1, 0, -1, 0, 2}, {0, -1, 0, -1, 0, 0}};
    ds_wave_branch_curve w[3];
    for (int k = 0; k < 3; k++) {
        for (int q = 0; q < 6; q++) {
            sx[k][q] = 0.098 * q;
            sy[k][q] = 0.02 * q * (1 + 0.1 * k);
        }
        w[k] = (ds_wave_branch_curve){6, sx[k], sy[k], un[k]};
    }
    double stable_to[3] = {0.31, 0.42, 0.49}, sc[3] = {0.31, 0.42, NAN};
    double ex[5] = {0.1, 0.2, 0.3, 0.4, 0.5}, ey[5] = {0.004, -0.002, 0.007, 0.001, 0.003},
           ese[5] = {0.001, 0.001, 0.0008, 0.002, 0.0046};
    double px[21], pp[21], lo[21], hi[21], cx[2][11], cy[2][11];
    for (int q = 0; q < 21; q++) {
        px[q] = 0.025 * q;
        pp[q] = q < 2 ? 0 : q < 3 ? 0.9 : 1;
        lo[q] = fmax(0, pp[q] - 0.3);
        hi[q] = fmin(1, pp[q] + 0.3);
    }
    for (int q = 0; q < 11; q++)
        for (int b = 0; b < 2; b++) {
            cx[b][q] = 0.05 * q;
            cy[b][q] = b ? 0.72 + 0.002 * q : 0.009 * q;
        }
    ds_probability_curve pr = {"P(ring)", 21, px, pp, lo, hi};
    ds_plot_line cont[2] = {{"rotating-up", 11, cx[0], cy[0]}, {"ring-up", 11, cx[1], cy[1]}};
    ds_wave_plot wp = {.xmax = 0.5,
                       .p_ring = &pr,
                       .nwaves = 3,
                       .stable_to = stable_to,
                       .sigma_c = sc,
                       .waves = w,
                       .nexp = 5,
                       .exp_x = ex,
                       .exp_y = ey,
                       .exp_se = ese,
                       .neutral = log(3.0) / 200.0,
                       .cont = cont,
                       .ncont = 2};
    char path[512], why[256] = "";
    snprintf(path, sizeof path, "%s/waves.png", tu_tmpdir());
    ds__fig_record rec;
    memset(&rec, 0, sizeof rec);
    ds__fig_record_set(&rec);
    ds_status st = ds_plot_waves(path, &wp);
    ds__fig_record_set(NULL);
    size_t frames = 0, discs = 0;
    int ok = st == DS_OK && layout_ok(&rec, why, sizeof why, &frames, &discs);
    tu_check(ok && frames == 3, "three panels, data inside them, no text overlap, legend clear",
             "%s: %s, %zu frames", ds_strerror(st), why, frames);
    /* discs: 2 sigma_c + 11 checked wave points (3, 4, 4) + 5 exponents + 21 P(ring) */
    tu_check(discs == 2 + 11 + 5 + 21, "a disc per sigma_c, checked point, exponent, P(ring)",
             "%zu discs", discs);
    ds__fig_record_free(&rec);
    int w_px = 0, h_px = 0;
    unsigned char *px_rgb = tu_png_read(path, &w_px, &h_px, why, sizeof why);
    size_t dark = 0;
    for (size_t k = 0; px_rgb && k < (size_t)w_px * (size_t)h_px; k++)
        dark += px_rgb[3 * k] + px_rgb[3 * k + 1] + px_rgb[3 * k + 2] < 600;
    tu_check(!px_rgb ? strstr(why, "without libpng") != NULL
                     : w_px == 1800 && h_px == 2000 && dark > (size_t)w_px * (size_t)h_px / 200,
             "the PNG: its default size, not blank", "%dx%d, %zu dark pixels %s", w_px, h_px, dark,
             why);
    free(px_rgb);
    ds_wave_plot bad = wp;
    bad.xmax = 0;
    tu_check(ds_plot_waves(path, &bad) == DS_ERR_INVALID, "xmax 0 refused", "%s", "");
    bad = wp;
    bad.sigma_c = NULL;
    tu_check(ds_plot_waves(path, &bad) == DS_ERR_INVALID, "a NULL array with a count refused", "%s",
             "");
    bad = wp;
    bad.nexp = 257;
    tu_check(ds_plot_waves(path, &bad) == DS_ERR_INVALID, "too many exponents refused", "%s", "");
    tu_check(ds_plot_waves(path, NULL) == DS_ERR_INVALID &&
                 ds_plot_waves(NULL, &wp) == DS_ERR_INVALID,
             "NULL refused", "%s", "");
    return tu_finish();
}
