/*
 * test_figures_layout.c - every figure at the journal sizes, checked from what the figure gave
 * PLplot (plot.h's layout record) rather than by guessing from pixels: the data inside the
 * plotted range of its panel, the legend's box crossed by no curve and no frame, no two text
 * boxes overlapping, no text box across a frame's edge or off the page; then the files
 * themselves: the PNG not blank, the PDF's fonts embedded. A deliberately broken layout (a legend
 * over the data, text over text) must be caught, so that the checks are known to fail.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "testutil.h"

#include "delayswarm.h"
#include "delayswarm_analysis.h"
#include "delayswarm_ensemble.h"
#include "delayswarm.h"
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Sizes: the journal's single column (3.4 in) and double column (7 in) at 300 dpi, and the same
 * in points for the vector formats. */
typedef struct {
    const char *name, *ext;
    int w, h;
} size_case;

static const size_case SIZES[] = {
    {"single png", "png", 1020, 765}, {"double png", "png", 2100, 1050},
    {"single pdf", "pdf", 245, 184},  {"double svg", "svg", 504, 252},
    {"default png", "png", 0, 0}, /* each figure's own default size */
};
#define NSIZES (sizeof SIZES / sizeof SIZES[0])

/* Overlaps smaller than this (NDC) are rounding, not collisions (plot_check.c's). */
#define EPS 1e-4

static char dir[64];
static char why[1024];

/* The font's em in character heights that ds__fig_text_points assumes (font_size_measured
 * measures it). */
#define FONT_EM_PER_CHAR (ds__fig_text_points(25.4 / 72.0))

/* The figures whose text is checked: those drawn at the column the paper's page prints them at,
 * by their file's name: "*" every one, else a list of names (fig2a fig2c ...), NULL none. */
static const char *print_names;
/* Every panel must be drawn with equal aspect (the spatial figures: Fig. 1, frames). */
static int spatial;

static int printed(const char *path) {
    if (print_names == NULL || strcmp(path, "rgb") == 0)
        return 0;
    if (strcmp(print_names, "*") == 0)
        return 1;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t n = strcspn(base, ".");
    for (const char *p = print_names; *p;) {
        size_t m = strcspn(p, " ");
        if (m == n && strncmp(p, base, n) == 0)
            return 1;
        p += m + (p[m] == ' ');
    }
    return 0;
}

/* The library's layout checks (ds__fig_check) of every figure in r, each printed one
 * (print_names) with its text sizes, all spatial ones (spatial) with equal aspect; 1 if all
 * pass, else 0 with the first problem in why. */
static int check_layout(const ds__fig_record *r) {
    if (r->figures == 0 || r->nomem)
        return ds__fig_check(r, -1, 0, why, sizeof why);
    for (int f = 0; f < r->figures; f++) {
        const char *path = "";
        for (size_t k = 0; k < r->nitem; k++)
            if (r->item[k].figure == f && r->item[k].kind == DS__REC_FIGURE)
                path = r->item[k].text;
        unsigned flags =
            (printed(path) ? DS__CHECK_PRINT : 0u) | (spatial ? DS__CHECK_SPATIAL : 0u);
        if (!ds__fig_check(r, f, flags, why, sizeof why))
            return 0;
    }
    return 1;
}

/* The layout checks of a figure drawn with status st into rec: check_layout's answer, or 0 with
 * st's message in why when the drawing failed (why cleared first). */
static int layout_ok(ds_status st, const ds__fig_record *rec) {
    why[0] = '\0';
    return st == DS_OK ? check_layout(rec) : (snprintf(why, sizeof why, "%s", ds_strerror(st)), 0);
}

/* ---------------------------------------------------------------- the files */

static int png_not_blank(const char *path) {
    int w = 0, h = 0;
    unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
    if (px == NULL)
        return 0;
    size_t dark = 0, n = (size_t)w * (size_t)h;
    for (size_t k = 0; k < n; k++)
        dark += px[3 * k] + px[3 * k + 1] + px[3 * k + 2] < 600;
    free(px);
    if (dark < n / 200)
        return snprintf(why, sizeof why, "only %zu of %zu pixels drawn", dark, n), 0;
    return 1;
}

/* Every font of a PDF embedded: pdffonts (poppler-utils, when use_tool) lists each with "emb"
 * yes; without it, as many /FontFile streams as font descriptors (and at least one). A PDF with
 * compressed object streams would need pdffonts (cairo writes none). */
static int pdf_fonts_check(const char *path, int use_tool) {
    char cmd[700], line[512];
    snprintf(cmd, sizeof cmd, "pdffonts '%s' 2>/dev/null", path);
    FILE *p = use_tool ? popen(cmd, "r") : NULL;
    int rows = 0, bad = 0, header = 0;
    long emb = -1; /* column of "emb" in pdffonts' header */
    if (p != NULL) {
        while (fgets(line, sizeof line, p)) {
            const char *e = strstr(line, " emb ");
            if (!header && e != NULL)
                emb = e - line + 1;
            if (strncmp(line, "----", 4) == 0) {
                header = 1;
                continue;
            }
            if (!header || emb < 0 || (long)strlen(line) < emb + 3)
                continue;
            rows++;
            bad += strncmp(line + emb, "yes", 3) != 0;
        }
        if (pclose(p) == 0 && header) {
            if (rows == 0)
                return snprintf(why, sizeof why, "no fonts in the PDF"), 0;
            if (bad)
                return snprintf(why, sizeof why, "%d of %d fonts not embedded", bad, rows), 0;
            return 1;
        }
    }
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return snprintf(why, sizeof why, "cannot open %s", path), 0;
    static char buf[1 << 22];
    size_t n = fread(buf, 1, sizeof buf - 1, fp), desc = 0, files = 0;
    fclose(fp);
    buf[n] = '\0';
    /* A descriptor is the dictionary "/Type /FontDescriptor", not the font's "/FontDescriptor
     * N 0 R" that refers to it. */
    for (size_t k = 0; k + 15 <= n; k++) {
        if (memcmp(buf + k, "/FontDescriptor", 15) == 0) {
            size_t b = k;
            while (b > 0 && (buf[b - 1] == ' ' || buf[b - 1] == '\n' || buf[b - 1] == '\r'))
                b--;
            desc += b >= 5 && memcmp(buf + b - 5, "/Type", 5) == 0;
        }
        files += memcmp(buf + k, "/FontFile", 9) == 0;
    }
    if (desc == 0 || files < desc)
        return snprintf(why, sizeof why, "%zu font descriptors, %zu embedded font files", desc,
                        files),
               0;
    return 1;
}

static int pdf_fonts_embedded(const char *path) {
    return pdf_fonts_check(path, 1);
}

/* The check must be seen failing: a minimal one-page PDF written here whose only font is the
 * base-14 Helvetica, referenced and not embedded (no /FontDescriptor, no /FontFile), is reported
 * by pdffonts and by the fallback; a PDF that cairo wrote passes both. */
static void pdf_fonts_caught(void) {
    char path[300], good[300];
    snprintf(path, sizeof path, "%s/helvetica.pdf", dir);
    const char *obj[5] = {
        "<< /Type /Catalog /Pages 2 0 R >>", "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
        ("<< /Type /Page /Parent 2 0 R /MediaBox [0 0 200 100] /Contents 4 0 R "
         "/Resources << /Font << /F1 5 0 R >> >> >>"),
        "<< /Length 42 >>\nstream\nBT /F1 12 Tf 20 40 Td (not embedded) Tj ET\nendstream",
        "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica >>"};
    FILE *fp = fopen(path, "wb");
    long off[5];
    if (fp != NULL) {
        fputs("%PDF-1.4\n", fp);
        for (int k = 0; k < 5; k++) {
            off[k] = ftell(fp);
            fprintf(fp, "%d 0 obj\n%s\nendobj\n", k + 1, obj[k]);
        }
        long xref = ftell(fp);
        fprintf(fp, "xref\n0 6\n0000000000 65535 f \n");
        for (int k = 0; k < 5; k++)
            fprintf(fp, "%010ld 00000 n \n", off[k]);
        fprintf(fp, "trailer\n<< /Size 6 /Root 1 0 R >>\nstartxref\n%ld\n%%%%EOF\n", xref);
        fclose(fp);
    }
    for (int tool = 1; tool >= 0; tool--) {
        why[0] = '\0';
        int ok = pdf_fonts_check(path, tool);
        tu_check(fp != NULL && !ok &&
                     (strstr(why, "not embedded") != NULL || strstr(why, "embedded font") != NULL),
                 tool ? "PDF fonts: Helvetica not embedded is caught (pdffonts)"
                      : "PDF fonts: Helvetica not embedded is caught (fallback)",
                 "check returned %d: '%s'", ok, why);
    }
    remove(path);
    snprintf(good, sizeof good, "%s/embedded.pdf", dir);
    const double x[2] = {0.0, 1.0}, y[2] = {0.0, 1.0};
    ds__fig *fig = NULL;
    ds_status st = ds__fig_open(&fig, good, 300, 200, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, "x", "y", "a title", 0);
    if (st == DS_OK)
        st = ds__fig_line(fig, 2, x, y, DS__BLACK, 0);
    st = st == DS_OK ? ds__fig_close(fig, 1) : (ds__fig_close(fig, 0), st);
    for (int tool = 1; tool >= 0; tool--) {
        why[0] = '\0';
        int ok = st == DS_OK && pdf_fonts_check(good, tool);
        tu_check(ok,
                 tool ? "PDF fonts: cairo's PDF passes (pdffonts)"
                      : "PDF fonts: cairo's PDF passes (fallback)",
                 "%s %s", ds_strerror(st), why);
    }
    remove(good);
}

/* The PNG at path ww x wh pixels (its IHDR) and not blank; else 0 with why. */
static int png_sized(const char *path, int ww, int wh) {
    int w = 0, h = 0;
    unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
    free(px);
    int ok = px != NULL && w == ww && h == wh;
    if (px != NULL && !ok)
        snprintf(why, sizeof why, "%s: %d x %d pixels, want %d x %d", path, w, h, ww, wh);
    return ok && png_not_blank(path);
}

/* The PDF at path ww x wh points (its MediaBox) with every font embedded; else 0 with why. */
static int pdf_sized(const char *path, int ww, int wh) {
    char want[64], *buf = NULL;
    FILE *fp = fopen(path, "rb");
    long n = 0;
    if (fp && fseek(fp, 0, SEEK_END) == 0 && (n = ftell(fp)) > 0 && fseek(fp, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)n + 1)) != NULL)
        n = (long)fread(buf, 1, (size_t)n, fp);
    if (fp)
        fclose(fp);
    for (long q = 0; buf && q < n; q++) /* a string of the whole file */
        buf[q] = buf[q] ? buf[q] : ' ';
    if (buf)
        buf[n] = '\0';
    snprintf(want, sizeof want, "MediaBox [ 0 0 %d %d", ww, wh);
    int ok = buf != NULL && strstr(buf, want) != NULL;
    free(buf);
    if (!ok)
        snprintf(why, sizeof why, "%s: no '%s'", path, want);
    return ok && pdf_fonts_embedded(path);
}

/* ---------------------------------------------------------------- figures */

/* Fig. 2 as a sweep draws it (ds_sweep_draw_figures_sized) at a journal's single and double
 * column and at 1200 x 500 pixels: three small sweeps (sigma alone with two starts: Fig. 2a-c;
 * a and sigma: 2d; N and sigma: 2e). Every figure recorded has the layout checks; each file has
 * its size (PNG pixels at 300 dpi, PDF points from IHDR and MediaBox: the first figure's aspect
 * is 650/900, Fig. 2c's and 2d's 650/1500, stacked below 5 in 1400/900), the PNG not blank, the
 * PDF's fonts embedded. */
static void sweep_figures_sized(void) {
    static const double N1[1] = {8}, N2[2] = {8, 10}, a1[1] = {2}, a2[2] = {1.5, 2.5}, mu[1] = {2},
                        sig[3] = {0.0, 0.2, 0.4};
    const struct {
        const char *name, *files[3];
        const double *N, *a;
        size_t nN, na;
        int wide[3]; /* 1500 x 650 by default */
    } sweeps[3] = {{"sigma", {"fig2a", "fig2b", "fig2c"}, N1, a1, 1, 1, {0, 0, 1}},
                   {"a x sigma", {"fig2d", NULL, NULL}, N1, a2, 1, 2, {1, 0, 0}},
                   {"N x sigma", {"fig2e", NULL, NULL}, N2, a1, 2, 1, {0, 0, 0}}};
    const struct {
        const char *name;
        ds_figure_size size;
    } sizes[3] = {{"single", {3.4, 0.0}}, {"double", {7.0, 0.0}}, {"1200x500", {4.0, 5.0 / 3.0}}};
    for (int k = 0; k < 3; k++) {
        ds_sweep_spec s = ds_sweep_spec_default();
        s.agents = sweeps[k].N;
        s.n_agents = sweeps[k].nN;
        s.coupling = sweeps[k].a;
        s.n_coupling = sweeps[k].na;
        s.mu = mu;
        s.n_mu = 1;
        s.sigma = sig;
        s.n_sigma = 3;
        s.realizations = 2;
        s.ics = 2;
        s.t_end = 3;
        s.dt = 0.05;
        ds_sweep *sw = NULL;
        ds_status st = ds_sweep_create(&s, &sw, NULL, NULL, 0);
        if (st == DS_OK)
            st = ds_sweep_run(sw, NULL);
        tu_check(st == DS_OK, "sweep for its figures", "%s: %s", sweeps[k].name, ds_strerror(st));
        if (st != DS_OK) {
            ds_sweep_free(sw);
            continue;
        }
        for (int z = 0; z < 3; z++) {
            char sub[128], label[200], path[300];
            ds__fig_record rec = {0};
            snprintf(sub, sizeof sub, "%s/sweep_%d_%d", dir, k, z);
            snprintf(label, sizeof label, "sweep over %s, figures at %s", sweeps[k].name,
                     sizes[z].name);
            ds__fig_record_set(&rec);
            st = ds_sweep_draw_figures_sized(sw, sub, NULL, 0, &sizes[z].size);
            ds__fig_record_set(NULL);
            /* The page prints Fig. 2a, 2b, 2e at a single column, 2c and 2d at a double. */
            print_names = z == 0 ? "fig2a fig2b fig2e" : z == 1 ? "fig2c fig2d" : NULL;
            int ok = layout_ok(st, &rec);
            print_names = NULL;
            for (int f = 0; ok && f < 3 && sweeps[k].files[f]; f++)
                for (int e = 0; ok && e < 2; e++) {
                    const ds_figure_size *fz = &sizes[z].size;
                    double per_in = e == 0 ? 300.0 : 72.0;
                    double aspect = !sweeps[k].wide[f]   ? 650.0 / 900.0
                                    : fz->width_in < 5.0 ? 1400.0 / 900.0
                                                         : 650.0 / 1500.0;
                    double h_in = fz->height_in > 0.0 ? fz->height_in : fz->width_in * aspect;
                    int ww = (int)(fz->width_in * per_in + 0.5), wh = (int)(h_in * per_in + 0.5);
                    snprintf(path, sizeof path, "%s/%s.%s", sub, sweeps[k].files[f],
                             e == 0 ? "png" : "pdf");
                    ok = e == 0 ? png_sized(path, ww, wh) : pdf_sized(path, ww, wh);
                    remove(path);
                    /* The SVG beside them (its size is the PDF's: the same cairo surface). */
                    snprintf(path, sizeof path, "%s/%s.svg", sub, sweeps[k].files[f]);
                    if (e == 1 && ok && access(path, F_OK) != 0)
                        ok = 0, snprintf(why, sizeof why, "%s missing", path);
                    if (e == 1)
                        remove(path);
                }
            tu_check(ok, label, "%s", why);
            ds__fig_record_free(&rec);
            remove(sub);
        }
        /* A size refused before anything is drawn. */
        ds_figure_size bad = {-1.0, 0.0};
        char bad_dir[300];
        snprintf(bad_dir, sizeof bad_dir, "%s/sweep_bad", dir);
        st = ds_sweep_draw_figures_sized(sw, bad_dir, NULL, 0, &bad);
        int made = access(bad_dir, F_OK) == 0;
        tu_check(st == DS_ERR_INVALID && !made, "a negative figure width refused, nothing drawn",
                 "%s over %s%s", ds_strerror(st), sweeps[k].name, made ? ", directory made" : "");
        remove(bad_dir);
        ds_sweep_free(sw);
    }
}

typedef ds_status (*draw_fn)(const char *path, int w, int h, const void *ctx);

/* A draw_fn for a plotter that takes its figure as a struct with width and height: ctx is that
 * struct, copied and given the size asked for. */
#define DRAW_SIZED(name, type, plot)                                                               \
    static ds_status name(const char *path, int w, int h, const void *ctx) {                       \
        type p = *(const type *)ctx;                                                               \
        p.width = w;                                                                               \
        p.height = h;                                                                              \
        return plot(path, &p);                                                                     \
    }

/* Draws fig at every size and checks it: the record, then the file (a movie frame is drawn into
 * memory: no file). */
static void check_figure(const char *name, draw_fn draw, const void *ctx) {
    /* The column the page prints each at (README's tour: the stability map and the mean field at
     * a double column), and the figures whose every panel is a plane of positions. */
    static const char *const doubles[] = {"bifurcation",    "stability_map", "meanfield",
                                          "attractors",     "fig2c",         "fig2d",
                                          "fig2d_identical"};
    const char *column = "single";
    for (size_t k = 0; k < sizeof doubles / sizeof doubles[0]; k++)
        if (strcmp(name, doubles[k]) == 0)
            column = "double";
    const int is_spatial =
        !strcmp(name, "fig1") || !strcmp(name, "attractors") || !strcmp(name, "movie_frame");
    const int file = strcmp(name, "movie_frame") != 0;
    for (size_t s = 0; s < NSIZES; s++) {
        char path[300], label[200];
        ds__fig_record rec = {0};
        snprintf(path, sizeof path, "%s/%s_%zu.%s", dir, name, s, SIZES[s].ext);
        snprintf(label, sizeof label, "%s, %s %d x %d", name, SIZES[s].name, SIZES[s].w,
                 SIZES[s].h);
        if (!file && SIZES[s].w == 0)
            continue; /* a frame has no default size */
        ds__fig_record_set(&rec);
        ds_status st = draw(path, SIZES[s].w, SIZES[s].h, ctx);
        ds__fig_record_set(NULL);
        print_names = SIZES[s].w && !strncmp(SIZES[s].name, column, 6) ? "*" : NULL;
        spatial = is_spatial;
        int ok = layout_ok(st, &rec);
        print_names = NULL;
        spatial = 0;
        if (ok && file && strcmp(SIZES[s].ext, "png") == 0)
            ok = png_not_blank(path);
        if (ok && file && strcmp(SIZES[s].ext, "pdf") == 0)
            ok = pdf_fonts_embedded(path);
        tu_check(ok, label, "%s", why);
        ds__fig_record_free(&rec);
        remove(path);
    }
}

static ds_bifurcation *bifs[4];

static ds_status draw_bif(const char *path, int w, int h, const void *ctx) {
    (void)ctx;
    return ds_plot_bifurcation(path, (const ds_bifurcation *const *)bifs, 4, w, h);
}

/* The four panels in a single column's width (3.4 in: 1020 pixels, 245 points), the height
 * left to the figure: two rows of two, text at the normal size (DS__FIG_TEXT_MM on paper), the
 * layout checks, and in the PNG every panel's title inked; at double (7 in) one row of four. */
static void bifurcation_single(void) {
    const struct {
        const char *ext;
        int w, rows;
    } cases[3] = {{"png", 1020, 2}, {"pdf", 245, 2}, {"png", 2100, 1}};
    for (int c = 0; c < 3; c++) {
        char path[300], label[160];
        ds__fig_record rec = {0};
        snprintf(path, sizeof path, "%s/bif_col_%d.%s", dir, c, cases[c].ext);
        snprintf(label, sizeof label, "bifurcation, 4 panels %d wide (%s): %d row(s), normal text",
                 cases[c].w, cases[c].ext, cases[c].rows);
        ds__fig_record_set(&rec);
        ds_status st =
            ds_plot_bifurcation(path, (const ds_bifurcation *const *)bifs, 4, cases[c].w, 0);
        ds__fig_record_set(NULL);
        int ok = layout_ok(st, &rec);
        double tops[4];
        int nframes = 0, rows = 0;
        for (size_t k = 0; ok && k < rec.nitem; k++) {
            const ds__rec_item *it = &rec.item[k];
            if (it->kind == DS__REC_FIGURE && it->text_mm < DS__FIG_TEXT_MM - 1e-6)
                ok = 0, snprintf(why, sizeof why, "text %.2f mm high, below the normal %.2f mm",
                                 it->text_mm, DS__FIG_TEXT_MM);
            if (it->kind == DS__REC_FRAME && nframes < 4) {
                int seen = 0;
                for (int q = 0; q < nframes; q++)
                    seen |= fabs(tops[q] - it->box.y1) < EPS;
                rows += !seen;
                tops[nframes++] = it->box.y1;
            }
        }
        if (ok && (nframes != 4 || rows != cases[c].rows))
            ok = 0, snprintf(why, sizeof why, "%d frames in %d rows", nframes, rows);
        /* Each panel's title inked where its box is (PLplot cut text at its own subpage's edge
         * once: the lower row's titles were missing). */
        if (ok && strcmp(cases[c].ext, "png") == 0) {
            int w = 0, h = 0;
            unsigned char *px = tu_png_read(path, &w, &h, why, sizeof why);
            ok = px != NULL;
            for (size_t k = 0; ok && k < rec.nitem; k++) {
                const ds__rec_item *it = &rec.item[k];
                if (it->kind != DS__REC_TEXT || it->text[0] != '(')
                    continue;
                size_t dark = 0;
                for (int y = (int)((1.0 - it->box.y1) * h); y < (int)((1.0 - it->box.y0) * h); y++)
                    for (int x = (int)(it->box.x0 * w); x < (int)(it->box.x1 * w); x++)
                        if (x >= 0 && y >= 0 && x < w && y < h) {
                            const unsigned char *q = px + 3 * ((size_t)y * w + x);
                            dark += q[0] + q[1] + q[2] < 300;
                        }
                if (dark < 20)
                    ok = 0, snprintf(why, sizeof why, "title \"%s\" not drawn (%zu dark pixels)",
                                     it->text, dark);
            }
            free(px);
        }
        tu_check(ok, label, "%s", why);
        ds__fig_record_free(&rec);
        remove(path);
    }
}

static ds_status draw_bif1(const char *path, int w, int h, const void *ctx) {
    (void)ctx;
    return ds_plot_bifurcation(path, (const ds_bifurcation *const *)bifs + 1, 1, w, h);
}

DRAW_SIZED(draw_map, ds_stability_map_plot, ds_plot_stability_map)

static ds_status draw_mf(const char *path, int w, int h, const void *ctx) {
    return ds_plot_meanfield(path, ctx, w, h);
}

DRAW_SIZED(draw_sweep_a, ds_sweep_plot, ds_plot_sweep_distance)

DRAW_SIZED(draw_sweep_b, ds_sweep_plot, ds_plot_sweep_probability)

DRAW_SIZED(draw_curves, ds_probability_plot, ds_plot_probability_curves)

DRAW_SIZED(draw_snap, ds_snapshot_plot, ds_plot_snapshots)

static ds_status draw_attractors(const char *path, int w, int h, const void *ctx) {
    const ds_snapshot_plot *sp = ctx;
    ds_snapshot_plot two[2] = {*sp, *sp};
    two[1].nsnap = 1;
    two[1].title = "(b) ring";
    return ds_plot_attractors(path, two, 2, w, h);
}

/* A movie frame: two panels rendered into memory (the record sees it like a file). */
static ds_status draw_frame(const char *path, int w, int h, const void *ctx) {
    const ds_snapshot_plot *sp = ctx;
    (void)path;
    if (w > 2000) /* frames are screen-sized: the double-column case at half size */
        w /= 2, h /= 2;
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    if (rgb == NULL)
        return DS_ERR_NOMEM;
    ds_frame_panel fp[2];
    for (int k = 0; k < 2; k++) {
        fp[k] = (ds_frame_panel){.n = sp->n,
                                 .pos = sp->pos + 2 * sp->n * (size_t)k,
                                 .vel = sp->vel,
                                 .arrow_scale = 0.2,
                                 .title = k ? "#gs#d#gt#u = 0.3" : "#gs#d#gt#u = 0.1"};
        ds_frame_extent_init(fp[k].extent);
        ds_frame_extent_add(fp[k].extent, fp[k].n, fp[k].pos, fp[k].vel, 0.2);
    }
    ds_status st = ds_frame_render(rgb, w, h, fp, 2, 12.5);
    free(rgb);
    return st;
}

DRAW_SIZED(draw_basins, ds_basin_plot, ds_plot_basins)

DRAW_SIZED(draw_plane, ds_basin_plane_plot, ds_plot_basin_plane)

/* ---------------------------------------------------------------- the checks can fail */

/* The figure of broken_layouts in path, recorded in rec: a legend, a panel and a line, broken
 * by mode: 0 text over text, 1 data outside the frame (the y range cut to 1), 2 text across the
 * frame; any other mode draws it unbroken. */
static ds_status draw_broken(const char *path, int mode, ds__fig_record *rec) {
    const double x[3] = {0.0, 0.5, 1.0}, y[3] = {0.0, 0.5, 1.2};
    /* mode 5: two entries alike; a swatch keys the map of mode 6 unless broken */
    const ds__legend_entry e[2] = {{DS__KEY_LINE, DS__BLACK, "a legend"},
                                   {mode == 5   ? DS__KEY_LINE
                                    : mode == 6 ? DS__KEY_DASHED
                                                : DS__KEY_SWATCH,
                                    DS__BLACK, "another entry"}};
    ds__fig *fig = NULL;
    ds__fig_record_set(rec);
    ds_status st = ds__fig_open(&fig, path, 1020, 765, 1, 1);
    if (st == DS_OK)
        st = ds__fig_legend(fig, 2, e);
    if (st == DS_OK && mode == 4) /* every text a tenth smaller than the page's */
        st = ds__fig_text_scale(fig, 0.9);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, mode == 1 ? 1.0 : 1.3, "x", "y", "title", mode != 3);
    if (st == DS_OK && mode != 5) /* a map under the data, explained by the swatch */
        st = ds__fig_note_map(fig, 0.0, 1.0, 0.0, 1.3);
    if (st == DS_OK)
        st = ds__fig_line(fig, 3, x, y, DS__BLACK, 0);
    if (st == DS_OK && mode == 8) /* a second solid curve on the first, in another colour */
        st = ds__fig_line(fig, 3, x, y, ds__colour_series(1), 0);
    if (st == DS_OK && mode == 0) {
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5, "one label", DS__BLACK);
        if (st == DS_OK)
            st = ds__fig_text(fig, DS__COORD_PANEL, 0.52, 0.51, 0.5, "another", DS__BLACK);
    }
    if (st == DS_OK && mode == 2)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.995, 0.5, "on the frame", DS__BLACK);
    st = ds__fig_close(fig, st == DS_OK);
    ds__fig_record_set(NULL);
    return st;
}

/* A figure broken in each way the checks look for: each check must object. Modes 3 to 6 are
 * the print checks (issue 27): a spatial panel drawn without equal aspect, text a tenth smaller
 * than the page's, two legend entries alike, a map without a colour key; mode 7 is the good
 * figure with its frame's record widened by 7% (what Fig. 1 showed), for the measurement of the
 * aspect itself. */
static void broken_layouts(void) {
    char path[300];
    snprintf(path, sizeof path, "%s/broken.png", dir);
    struct {
        const char *name, *expect;
        int mode;
    } cases[] = {{"broken: text over text is caught", "overlaps", 0},
                 {"broken: data outside the frame is caught", "outside its frame", 1},
                 {"broken: text across the frame is caught", "across the frame", 2},
                 {"broken: a spatial panel without equal aspect is caught", "without equal", 3},
                 {"broken: text smaller than the page's is caught", "not the page's", 4},
                 {"broken: two legend entries alike are caught", "share key and colour", 5},
                 {"broken: a map without a colour key is caught", "no colour key", 6},
                 {"broken: a spatial panel 7% wider than tall is caught", "aspect 1.07", 7},
                 {"broken: two coinciding curves without a note are caught", "coincide", 8}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds__fig_record rec = {0};
        ds_status st = draw_broken(path, cases[c].mode, &rec);
        for (size_t k = 0; cases[c].mode == 7 && k < rec.nitem; k++)
            if (rec.item[k].kind == DS__REC_FRAME) /* 7% wider about its centre */
                rec.item[k].box.x0 -= 0.035 * (rec.item[k].box.x1 - rec.item[k].box.x0),
                    rec.item[k].box.x1 += 0.035 / 1.035 * (rec.item[k].box.x1 - rec.item[k].box.x0);
        why[0] = '\0';
        print_names = "*";
        spatial = 1;
        int caught = st == DS_OK && !check_layout(&rec) && strstr(why, cases[c].expect) != NULL;
        print_names = NULL;
        spatial = 0;
        tu_check(caught, cases[c].name, "status %s, check said: %s", ds_strerror(st), why);
        ds__fig_record_free(&rec);
        remove(path);
    }
    /* The good version of the same figure passes. */
    ds__fig_record rec = {0};
    ds_status st = draw_broken(path, -1, &rec);
    why[0] = '\0';
    print_names = "*";
    spatial = 1;
    tu_check(st == DS_OK && check_layout(&rec), "broken: the good figure passes", "%s", why);
    print_names = NULL;
    spatial = 0;
    ds__fig_record_free(&rec);
    remove(path);
}

/* A figure of two panels under one legend: "a curve" solid in panel 0 and "another" dashed in
 * panel 1, both blue when share, else the second vermillion (what Fig. 2c's ECDF and its right
 * panel's third curve did); with long, a label longer than the page is wide. */
static ds_status draw_two_panels(const char *path, int share, int long_label, ds__fig_record *rec) {
    const double x[3] = {0.0, 0.5, 1.0}, y[3] = {0.1, 0.5, 0.9};
    const char *second = long_label ? "another curve whose label is longer than a single column "
                                      "is wide (identical to a curve)"
                                    : "another";
    const ds__colour c2 = share ? ds__colour_series(2) : ds__colour_series(0);
    const ds__legend_entry e[2] = {{DS__KEY_LINE, ds__colour_series(2), "a curve"},
                                   {DS__KEY_DASHED, c2, second}};
    ds__fig *fig = NULL;
    ds__fig_record_set(rec);
    ds_status st = ds__fig_open(&fig, path, 1020, 765, 2, 1);
    if (st == DS_OK)
        st = ds__fig_legend(fig, 2, e);
    for (int p = 0; p < 2 && st == DS_OK; p++) {
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, "x", "y", NULL, 0);
        if (st == DS_OK)
            st = ds__fig_line(fig, 3, x, y, p ? c2 : ds__colour_series(2), p);
    }
    st = ds__fig_close(fig, st == DS_OK);
    ds__fig_record_set(NULL);
    return st;
}

/* One colour naming one curve in a panel and another in the next is caught, the same figure in
 * two colours passes; a legend label longer than the page breaks onto a second line and stays
 * on the page (before the break it ran off both sides: caught as "off the page"). */
static void shared_legend(void) {
    char path[300];
    snprintf(path, sizeof path, "%s/shared.png", dir);
    for (int share = 1; share >= 0; share--) {
        ds__fig_record rec = {0};
        ds_status st = draw_two_panels(path, share, 0, &rec);
        int ok = st == DS_OK && check_layout(&rec);
        if (share)
            tu_check(!ok && strstr(why, "two meanings") != NULL,
                     "broken: one colour for two curves in different panels is caught",
                     "status %s, check said: %s", ds_strerror(st), why);
        else
            tu_check(ok, "shared legend: two colours for two curves pass", "%s", why);
        ds__fig_record_free(&rec);
        remove(path);
    }
    ds__fig_record rec = {0};
    ds_status st = draw_two_panels(path, 0, 1, &rec);
    int ok = st == DS_OK && check_layout(&rec);
    int lines = 0;
    for (size_t k = 0; k < rec.nitem; k++)
        lines += rec.item[k].kind == DS__REC_TEXT && rec.item[k].panel == -1 &&
                 (strstr(rec.item[k].text, "another") || strstr(rec.item[k].text, "(identical"));
    tu_check(ok && lines == 2, "legend: a label longer than the page wraps onto two lines",
             "%d lines; %s", lines, why);
    ds__fig_record_free(&rec);
    remove(path);
}

/* What ds_figure_check_set's callback was told. */
typedef struct {
    int calls, passed;
    char path[300], why[512];
} verdicts;

static void on_verdict(void *ctx, const char *path, int passed, const char *reason) {
    verdicts *v = ctx;
    v->calls++;
    v->passed = passed;
    snprintf(v->path, sizeof v->path, "%s", path);
    snprintf(v->why, sizeof v->why, "%s", reason);
}

/* The checks on every figure a program writes (ds_figure_check_set, DS_CHECK_LAYOUT in the CLI):
 * the good figure of broken_layouts is reported passed, the one with text over text failed with
 * that reason, each once with its path; a figure not kept (an error) and a movie frame are not
 * reported; after NULL nothing is. */
static void check_callback(void) {
    char path[300];
    snprintf(path, sizeof path, "%s/checked.png", dir);
    verdicts v = {0};
    ds_figure_check_set(on_verdict, &v);
    ds_status st = draw_broken(path, -1, NULL);
    tu_check(st == DS_OK && v.calls == 1 && v.passed && !strcmp(v.path, path) && !v.why[0],
             "ds_figure_check_set: a good figure reported passed", "%s: %d calls, passed %d: %s",
             ds_strerror(st), v.calls, v.passed, v.why);
    v = (verdicts){0};
    st = draw_broken(path, 0, NULL);
    tu_check(st == DS_OK && v.calls == 1 && !v.passed && strstr(v.why, "overlaps") != NULL,
             "ds_figure_check_set: text over text reported failed", "%s: %d calls, passed %d: %s",
             ds_strerror(st), v.calls, v.passed, v.why);
    v = (verdicts){0};
    ds__fig *fig = NULL;
    st = ds__fig_open(&fig, path, 1020, 765, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, "x", "y", NULL, 0);
    ds_status cst = ds__fig_close(fig, 0);
    unsigned char rgb[64 * 64 * 3];
    const double pos[2] = {0.5, 0.5};
    ds_frame_panel fp = {.n = 1, .pos = pos, .extent = {0.0, 1.0, 0.0, 1.0}};
    ds_status fst = ds_frame_render(rgb, 64, 64, &fp, 1, 0.0);
    ds_figure_check_set(NULL, NULL);
    st = st == DS_OK ? draw_broken(path, 0, NULL) : st;
    tu_check(st == DS_OK && cst == DS_OK && fst == DS_OK && v.calls == 0,
             "ds_figure_check_set: a figure not kept, a frame, and after NULL: not reported",
             "%s %s %s: %d calls (%s)", ds_strerror(st), ds_strerror(cst), ds_strerror(fst),
             v.calls, v.path);
    remove(path);
}

/* The text box estimate holds the ink of the rendered string and is not much wider. */
static void text_estimate(void) {
    char path[300];
    snprintf(path, sizeof path, "%s/text.png", dir);
    const char *s = "Hopf, exact transform #gs#d#gt#u = 0.2";
    ds__fig_record rec = {0};
    ds__fig *fig = NULL;
    ds__fig_record_set(&rec);
    ds_status st = ds__fig_open(&fig, path, 1020, 400, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, NULL, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5, s, DS__BLACK);
    st = ds__fig_close(fig, st == DS_OK);
    ds__fig_record_set(NULL);
    ds__box b = {0}, f = {0};
    for (size_t k = 0; k < rec.nitem; k++) {
        if (rec.item[k].kind == DS__REC_TEXT && strcmp(rec.item[k].text, s) == 0)
            b = rec.item[k].box;
        if (rec.item[k].kind == DS__REC_FRAME)
            f = rec.item[k].box;
    }
    ds__fig_record_free(&rec);
    int w = 0, h = 0;
    unsigned char *px = st == DS_OK ? tu_png_read(path, &w, &h, why, sizeof why) : NULL;
    remove(path);
    if (px == NULL) {
        tu_check(0, "text estimate holds the ink", "%s", st == DS_OK ? why : ds_strerror(st));
        return;
    }
    /* Ink inside the frame only (the frame's own lines are a few pixels in from its edges). */
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    int fx0 = (int)(f.x0 * w) + 25, fx1 = (int)(f.x1 * w) - 25;
    int fy0 = (int)((1.0 - f.y1) * h) + 25, fy1 = (int)((1.0 - f.y0) * h) - 25;
    for (int y = fy0; y < fy1; y++)
        for (int x = fx0; x < fx1; x++) {
            const unsigned char *p = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
            if (p[0] + p[1] + p[2] < 384) {
                x0 = x < x0 ? x : x0;
                x1 = x > x1 ? x : x1;
                y0 = y < y0 ? y : y0;
                y1 = y > y1 ? y : y1;
            }
        }
    free(px);
    double bx0 = b.x0 * w, bx1 = b.x1 * w, by0 = (1.0 - b.y1) * h, by1 = (1.0 - b.y0) * h;
    int holds = x1 >= 0 && x0 >= bx0 - 1 && x1 <= bx1 + 1 && y0 >= by0 - 1 && y1 <= by1 + 1;
    int snug = (bx1 - bx0) <= 1.35 * (x1 - x0 + 1) && (by1 - by0) <= 2.2 * (y1 - y0 + 1);
    tu_check(holds && snug, "text estimate holds the ink, at most 35% wider",
             "ink x %d..%d y %d..%d, box x %.0f..%.0f y %.0f..%.0f", x0, x1, y0, y1, bx0, bx1, by0,
             by1);
}

/* FONT_EM_PER_CHAR measured: a capital H drawn at 4 times the page's text, its ink height over
 * DejaVu Sans' cap height (0.729 em, fontconfig's "sans" on Debian) is the font's em, which over
 * the character height in pixels gives the ratio. The ink is about 105 pixels high, so a pixel of
 * antialiasing at either edge is 2%: 3% allowed. */
static void font_size_measured(void) {
    char path[300];
    snprintf(path, sizeof path, "%s/font.png", dir);
    ds__fig *fig = NULL;
    ds__fig_record rec = {0};
    ds__fig_record_set(&rec);
    ds_status st = ds__fig_open(&fig, path, 1020, 765, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, NULL, NULL, NULL, 0);
    if (st == DS_OK)
        st = ds__fig_text_scale(fig, 4.0);
    if (st == DS_OK)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 0.5, "H", DS__BLACK);
    st = ds__fig_close(fig, st == DS_OK);
    ds__fig_record_set(NULL);
    double char_mm = 0.0;
    ds__box hb = {0.4, 0.6, 0.4, 0.6};
    for (size_t k = 0; k < rec.nitem; k++)
        if (rec.item[k].kind == DS__REC_TEXT && strcmp(rec.item[k].text, "H") == 0)
            char_mm = rec.item[k].text_mm, hb = rec.item[k].box;
    ds__fig_record_free(&rec);
    int w = 0, h = 0, y0 = -1, y1 = -1;
    unsigned char *px = st == DS_OK ? tu_png_read(path, &w, &h, why, sizeof why) : NULL;
    remove(path);
    /* Only around the letter's estimated box (the frame's lines are outside it). */
    int ya = (int)((1.0 - hb.y1) * h) - 10, yb = (int)((1.0 - hb.y0) * h) + 10;
    int xa = (int)(hb.x0 * w) - 10, xb = (int)(hb.x1 * w) + 10;
    for (int y = ya > 0 ? ya : 0; px && y < h && y < yb; y++)
        for (int x = xa > 0 ? xa : 0; x < w && x < xb; x++) {
            const unsigned char *q = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
            if (q[0] + q[1] + q[2] < 384) {
                y0 = y0 < 0 ? y : y0;
                y1 = y;
            }
        }
    free(px);
    double em_px = (y1 - y0 + 1) / 0.729, char_px = char_mm / 25.4 * 300.0;
    double ratio = char_px > 0.0 ? em_px / char_px : 0.0;
    tu_check(y0 >= 0 && fabs(ratio / FONT_EM_PER_CHAR - 1.0) < 0.03,
             "font size: the em is FONT_EM_PER_CHAR character heights (measured)",
             "cap height %d px, character %.1f px: em / character %.3f, want %.2f", y1 - y0 + 1,
             char_px, ratio, FONT_EM_PER_CHAR);
}

int main(void) {
    snprintf(dir, sizeof dir, "test_figures_layout.XXXXXX");
    if (mkdtemp(dir) == NULL) {
        tu_check(0, "mkdtemp", "cannot create %s", dir);
        return tu_finish();
    }
    broken_layouts();
    shared_legend();
    check_callback();
    text_estimate();
    font_size_measured();
    pdf_fonts_caught();
    sweep_figures_sized();

    /* The bifurcation figure of the paper (sigma 0, 0.2, 0.4, 0.6) and one panel alone. */
    const double sig[4] = {0.0, 0.2, 0.4, 0.6};
    for (int i = 0; i < 4; i++) {
        ds_bifurcation_params bp = ds_bifurcation_params_default();
        bp.sigma = sig[i];
        if (ds_bifurcation_create(&bp, &bifs[i]) != DS_OK) {
            tu_check(0, "bifurcations computed", "sigma %g refused", sig[i]);
            return tu_finish();
        }
    }
    check_figure("bifurcation", draw_bif, NULL);
    check_figure("bifurcation_1", draw_bif1, NULL);
    bifurcation_single();

    /* The stability map: counts 0, 1, 2 in bands, the exact curves over it. */
    enum { NA = 40, NM = 30 };
    double a[NA], mu[NM];
    int counts[NA * NM];
    for (int k = 0; k < NA; k++)
        a[k] = 0.1 * (k + 1);
    for (int i = 0; i < NM; i++)
        mu[i] = 0.1 * (i + 1);
    for (int i = 0; i < NM; i++)
        for (int k = 0; k < NA; k++)
            counts[i * NA + k] = a[k] * mu[i] > 1.0 ? 1 + (a[k] * mu[i] > 3.0) : 0;
    ds_stability_map_plot mp = {
        .sigma = 0.0, .na = NA, .nmu = NM, .a = a, .mu = mu, .unstable = counts, .bif = bifs[0]};
    check_figure("stability_map", draw_map, &mp);

    /* A mean-field run. */
    ds_meanfield_params mfp = ds_meanfield_params_default();
    ds_meanfield *m = NULL;
    ds_stop_reason stop;
    mfp.delay.sigma = 0.2;
    mfp.swirl = 0.01;
    if (ds_meanfield_create(&mfp, 100, &m) == DS_OK && ds_meanfield_integrate(m, &stop) == DS_OK)
        check_figure("meanfield", draw_mf, m);
    else
        tu_check(0, "mean-field run", "failed");
    ds_meanfield_free(m);

    /* Fig. 2a and 2b: two branches of <dr> and a rising P(ring). */
    enum { NR = 40, NP = 10 };
    ds_run_record runs[NR];
    ds_point_summary pts[NP];
    memset(runs, 0, sizeof runs);
    memset(pts, 0, sizeof pts);
    for (int q = 0; q < NR; q++) {
        runs[q].sigma = 0.05 * (q % NP);
        runs[q].mean_distance = q % 2 && q % NP > 2 ? 0.72 + 0.002 * q : 0.01 * (q % NP);
    }
    for (int q = 0; q < NP; q++) {
        double p = q < 3 ? 0.0 : q < 5 ? 0.5 : 1.0;
        pts[q] = (ds_point_summary){.sigma = 0.05 * q, .runs = 4, .p_ring = p};
        pts[q].p_ring_lo = fmax(0.0, p - 0.3);
        pts[q].p_ring_hi = fmin(1.0, p + 0.3);
    }
    static ds_sweep_curve cur[1];
    snprintf(cur[0].label, sizeof cur[0].label, "ring branch");
    cur[0].n = 50;
    for (int q = 0; q < 50; q++) {
        cur[0].x[q] = 0.45 * q / 49.0;
        cur[0].y[q] = 0.72 + 0.05 * cur[0].x[q];
    }
    ds_sweep_plot sp = {.runs = runs,
                        .nruns = NR,
                        .points = pts,
                        .npoints = NP,
                        .curves = cur,
                        .ncurves = 1,
                        .a = 2.0,
                        .n = 50,
                        .mu = 2.0};
    check_figure("fig2a", draw_sweep_a, &sp);
    check_figure("fig2b", draw_sweep_b, &sp);

    /* P(ring) curves of three laws. */
    double cx[NP], cp[3][NP], clo[3][NP], chi[3][NP];
    ds_probability_curve cv[3];
    const char *labels[3] = {"Gaussian", "uniform", "gamma"};
    for (int c = 0; c < 3; c++) {
        for (int q = 0; q < NP; q++) {
            cx[q] = 0.02 * q;
            cp[c][q] = 1.0 / (1.0 + exp(-(q - 3.0 - c)));
            clo[c][q] = fmax(0.0, cp[c][q] - 0.2);
            chi[c][q] = fmin(1.0, cp[c][q] + 0.2);
        }
        cv[c] = (ds_probability_curve){labels[c], NP, cx, cp[c], clo[c], chi[c]};
    }
    /* The longest title and abscissa label of the report's "Beyond the paper" figures
     * (report_beyond.c). */
    ds_probability_plot pp = {.curves = cv,
                              .ncurves = 3,
                              .xlabel = "#gs#d#gt#u (standard deviation of the delays)",
                              .title = "Delay laws of equal mean and variance"};
    check_figure("probability_curves", draw_curves, &pp);
    /* Three identical curves (the laws at sigma = 0 are one fixed delay): noted in the legend. */
    ds_probability_curve same[3] = {cv[0], cv[0], cv[0]};
    same[1].label = "uniform";
    same[2].label = "gamma";
    ds_probability_plot pps = {.curves = same, .ncurves = 3, .title = "Identical curves"};
    check_figure("probability_curves_identical", draw_curves, &pps);

    /* Fig. 1: three snapshots of a ring. */
    enum { NAG = 30, NS = 3 };
    double pos[NS * NAG * 2], vel[NAG * 2], times[NS] = {0.0, 50.0, 100.0};
    for (int s = 0; s < NS; s++)
        for (int i = 0; i < NAG; i++) {
            double t = 6.283185307179586 * i / NAG;
            pos[(s * NAG + i) * 2] = (1.0 + 0.2 * s) * cos(t) + s;
            pos[(s * NAG + i) * 2 + 1] = (1.0 + 0.2 * s) * sin(t);
        }
    for (int i = 0; i < NAG; i++) {
        vel[2 * i] = -sin(6.283185307179586 * i / NAG);
        vel[2 * i + 1] = cos(6.283185307179586 * i / NAG);
    }
    ds_snapshot_plot snap = {.n = NAG,
                             .nsnap = NS,
                             .pos = pos,
                             .vel = vel,
                             .times = times,
                             .title = "Fig. 1: a = 2, #gm#d#gt#u = 2"};
    check_figure("fig1", draw_snap, &snap);
    check_figure("attractors", draw_attractors, &snap);
    check_figure("movie_frame", draw_frame, &snap);

    /* Fig. 2c: the starts' own crossings, two marks, the P(ring) curves. */
    double half[40];
    for (int q = 0; q < 40; q++)
        half[q] = q % 10 == 9 ? NAN : 0.05 + 0.01 * q;
    const double marks[2] = {0.2, 0.31};
    const char *mark_labels[2] = {"paper", "default start"};
    ds_basin_plot bas = {.nics = 40,
                         .sigma_half = half,
                         .xmax = 0.5,
                         .nmarks = 2,
                         .marks = marks,
                         .mark_labels = mark_labels,
                         .curves = cv,
                         .ncurves = 3,
                         .title = "P(ring | #gs#d#gt#u) of three starts"};
    check_figure("fig2c", draw_basins, &bas);

    /* Fig. 2d: the (a, sigma) plane with a mean-field line, and the curves. */
    const double pa[5] = {0.4, 1.1, 1.8, 2.5, 3.2}, ps[4] = {0.0, 0.2, 0.4, 0.6};
    double pp2[20];
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 5; k++)
            pp2[i * 5 + k] = k < 2 ? 1.0 : k == 2 ? 0.5 : 0.0;
    const double mx[2] = {0.5, 0.9}, my[2] = {0.0, 0.6};
    ds_plot_line mfl[1] = {{"pitchfork", 2, mx, my}};
    ds_basin_plane_plot plane = {.na = 5,
                                 .nsigma = 4,
                                 .a = pa,
                                 .sigma = ps,
                                 .p = pp2,
                                 .mean_field = mfl,
                                 .nmean_field = 1,
                                 .curves = cv,
                                 .ncurves = 3};
    check_figure("fig2d", draw_plane, &plane);
    /* Couplings whose curves are the same points (every run a ring): noted in the legend. */
    ds_basin_plane_plot plane_same = plane;
    plane_same.curves = same;
    check_figure("fig2d_identical", draw_plane, &plane_same);

    for (int i = 0; i < 4; i++)
        ds_bifurcation_free(bifs[i]);
    remove(dir);
    return tu_finish();
}
